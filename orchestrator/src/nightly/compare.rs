//! Tonight against the previous night: each cell's (dataset × sequence ×
//! algorithm) medians from tonight's report, their changes, which changes are
//! regressions by the configured thresholds, and each cell's trend. Pure: the
//! history comes in, the comparison goes out (the report renders it).

use std::collections::BTreeMap;

use super::history::NightSnapshot;
use crate::report::compare::{CellChange, CellSnapshot, Comparison, Thresholds, TrendPoint};
use crate::report::{MetricId, Report};

/// The cells of a report's per-sequence tables.
pub fn snapshot_cells(report: &Report) -> Vec<CellSnapshot> {
    report
        .tables
        .iter()
        .filter_map(|t| t.sequence.as_ref().map(|s| (t, s)))
        .flat_map(|(t, seq)| {
            t.cells.iter().map(move |c| CellSnapshot {
                dataset: t.dataset.clone(),
                sequence: seq.clone(),
                algorithm: c.algorithm.clone(),
                runs: c.runs,
                analysed: c.analysed,
                states: c.states.clone(),
                m3: c.get(MetricId::M3).map(|s| s.median),
                ate_rmse: c.get(MetricId::AteRmse).map(|s| s.median),
                m1: c.get(MetricId::M1).map(|s| s.median),
            })
        })
        .collect()
}

fn delta(a: Option<f64>, b: Option<f64>) -> Option<f64> {
    Some(a? - b?)
}

/// What regressed from `p` (the previous night) to `c` (tonight), by the
/// thresholds (see the nightly's module documentation).
fn regressions(c: &CellSnapshot, p: &CellSnapshot, thresholds: &Thresholds) -> Vec<String> {
    let mut regressions = Vec::new();
    if let (Some(a), Some(b)) = (c.m3, p.m3) {
        if b - a > thresholds.m3_drop {
            regressions.push("m3".to_string());
        }
    }
    if let (Some(a), Some(b)) = (c.ate_rmse, p.ate_rmse) {
        let grew = a - b;
        if grew > thresholds.ate_min_increase && grew > thresholds.ate_increase * b.abs() {
            regressions.push("ate_rmse".to_string());
        }
    }
    if let (Some(a), Some(b)) = (c.m1, p.m1) {
        if b - a > thresholds.m1_drop {
            regressions.push("m1".to_string());
        }
    }
    if p.analysed > 0 && c.analysed == 0 {
        regressions.push("failed".to_string());
    }
    regressions
}

/// The cell's medians over the `recent` nights that have it, then tonight's.
fn trend(night: &str, c: &CellSnapshot, recent: &[NightSnapshot]) -> Vec<TrendPoint> {
    let mut trend: Vec<TrendPoint> = recent
        .iter()
        .filter_map(|n| {
            n.cells
                .iter()
                .find(|x| x.key() == c.key())
                .map(|x| TrendPoint {
                    night: n.night.clone(),
                    m3: x.m3,
                    ate_rmse: x.ate_rmse,
                    m1: x.m1,
                })
        })
        .collect();
    trend.push(TrendPoint {
        night: night.to_string(),
        m3: c.m3,
        ate_rmse: c.ate_rmse,
        m1: c.m1,
    });
    trend
}

/// Compare tonight's cells with the previous night (`history` oldest first, without
/// tonight) and attach each cell's trend over the last `trend_nights` nights.
pub fn compare(
    night: &str,
    now: &[CellSnapshot],
    history: &[NightSnapshot],
    thresholds: &Thresholds,
    trend_nights: usize,
) -> Comparison {
    let previous = history.last();
    let prev_cells: BTreeMap<_, _> = previous
        .map(|p| p.cells.iter().map(|c| (c.key(), c)).collect())
        .unwrap_or_default();
    let keep = trend_nights.saturating_sub(1);
    let recent = &history[history.len().saturating_sub(keep)..];
    let mut cells = Vec::new();
    for c in now {
        let prev = prev_cells.get(&c.key()).copied();
        let regressions = prev.map_or_else(Vec::new, |p| regressions(c, p, thresholds));
        let trend = trend(night, c, recent);
        cells.push(CellChange {
            dataset: c.dataset.clone(),
            sequence: c.sequence.clone(),
            algorithm: c.algorithm.clone(),
            now: c.clone(),
            previous: prev.cloned(),
            delta_m3: prev.and_then(|p| delta(c.m3, p.m3)),
            delta_ate_rmse: prev.and_then(|p| delta(c.ate_rmse, p.ate_rmse)),
            delta_m1: prev.and_then(|p| delta(c.m1, p.m1)),
            regressions,
            trend,
        });
    }
    let now_keys: std::collections::BTreeSet<_> = now.iter().map(|c| c.key()).collect();
    let missing = prev_cells
        .keys()
        .filter(|k| !now_keys.contains(*k))
        .map(|(d, s, a)| format!("{d}/{s}/{a}"))
        .collect();
    let regressions = cells.iter().filter(|c| !c.regressions.is_empty()).count();
    Comparison {
        night: night.to_string(),
        previous_night: previous.map(|p| p.night.clone()),
        thresholds: *thresholds,
        cells,
        missing,
        regressions,
        step_errors: Vec::new(),
        notes: Vec::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::super::history::tests::{cell, night};
    use super::*;
    use crate::report::compare::trend_text;

    #[test]
    fn thresholds_flag_only_real_regressions() {
        let t = Thresholds::default();
        let prev = night(
            "n1",
            vec![
                cell("steady", 4.0, 0.010, 1.0, 3),
                cell("worse_m3", 4.0, 0.010, 1.0, 3),
                cell("worse_ate", 4.0, 0.100, 1.0, 3),
                cell("tiny_ate", 4.9, 0.0002, 1.0, 3),
                cell("worse_m1", 4.0, 0.010, 1.0, 3),
                cell("died", 4.0, 0.010, 1.0, 3),
            ],
        );
        let now = vec![
            cell("steady", 3.9, 0.011, 0.99, 3),
            cell("worse_m3", 3.5, 0.010, 1.0, 3),
            cell("worse_ate", 4.0, 0.130, 1.0, 3),
            cell("tiny_ate", 4.9, 0.0008, 1.0, 3),
            cell("worse_m1", 4.0, 0.010, 0.90, 3),
            cell("died", 0.0, 0.0, 0.0, 0),
            cell("new", 4.0, 0.010, 1.0, 3),
        ];
        let c = compare("n2", &now, &[prev], &t, 7);
        let flags: BTreeMap<&str, Vec<String>> = c
            .cells
            .iter()
            .map(|x| (x.algorithm.as_str(), x.regressions.clone()))
            .collect();
        assert!(flags["steady"].is_empty());
        assert_eq!(flags["worse_m3"], vec!["m3"]);
        assert_eq!(flags["worse_ate"], vec!["ate_rmse"]);
        assert!(
            flags["tiny_ate"].is_empty(),
            "sub-millimetre growth is noise"
        );
        assert_eq!(flags["worse_m1"], vec!["m1"]);
        assert_eq!(flags["died"], vec!["failed"]);
        assert!(flags["new"].is_empty());
        assert_eq!(c.regressions, 4);
        let steady = c
            .cells
            .iter()
            .find(|x| x.algorithm == "steady")
            .expect("cell");
        assert!((steady.delta_m3.expect("delta") + 0.1).abs() < 1e-12);
    }

    #[test]
    fn trend_keeps_the_last_n_nights() {
        let hist: Vec<_> = (0..10)
            .map(|i| {
                night(
                    &format!("n{i}"),
                    vec![cell("a", i as f64 * 0.5, 0.01, 1.0, 1)],
                )
            })
            .collect();
        let c = compare(
            "tonight",
            &[cell("a", 5.0, 0.01, 1.0, 1)],
            &hist,
            &Thresholds::default(),
            4,
        );
        let nights: Vec<_> = c.cells[0].trend.iter().map(|p| p.night.as_str()).collect();
        assert_eq!(nights, vec!["n7", "n8", "n9", "tonight"]);
        assert_eq!(c.previous_night.as_deref(), Some("n9"));
        assert_eq!(trend_text(&c.cells[0].trend), "3.50 → 4.00 → 4.50 → 5.00");
    }
}
