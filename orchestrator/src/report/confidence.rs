//! Rankings with confidence: for every table, bootstrap confidence intervals of
//! each cell's median ATE rmse and median M3, pairwise tests between the
//! algorithms, and a ranking that gives indistinguishable algorithms the same
//! rank ("tied"). It is shown *beside* the thesis's ranking by median M3
//! ([`super::rank_cells`]), which stays as it is.
//!
//! - CI: percentile bootstrap of the median over the cell's analysed trials
//!   ([`posetools::significance::bootstrap_median_ci`], 95 %,
//!   [`BOOTSTRAP_RESAMPLES`] resamples, fixed seed [`BOOTSTRAP_SEED`]).
//! - Sequence tables: two-sided Mann–Whitney U on the two algorithms' trial
//!   ATE rmse values (exact p for small samples without ties).
//! - Dataset tables: two-sided Wilcoxon signed-rank on the per-sequence median
//!   ATE rmse of the sequences both algorithms have results for.
//! - Holm's correction over all pairs of the table; two algorithms differ when
//!   the adjusted p < [`ALPHA`].
//! - Test ranking: rows by median ATE rmse (lower first); a row takes a new
//!   rank when it differs from the first row of the current rank group, else it
//!   shares that rank and both are marked tied
//!   ([`posetools::significance::tied_ranks`]). Rows without an ATE are unranked.

use std::collections::BTreeMap;
use std::fmt::Write as _;

use posetools::significance::{
    bootstrap_median_ci, holm, mann_whitney_u, tied_ranks, wilcoxon, Interval, BOOTSTRAP_RESAMPLES,
    BOOTSTRAP_SEED,
};
use serde::{Deserialize, Serialize};

use super::{MetricId, Report, RunRow, Table};

/// Significance level of the ties.
pub const ALPHA: f64 = 0.05;
/// Confidence level of the intervals.
pub const LEVEL: f64 = 0.95;

/// One algorithm's row of a table's confidence section.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RowConfidence {
    pub algorithm: String,
    /// The thesis ranking (median M3) of the table, for reference.
    pub thesis_rank: Option<usize>,
    /// Rank by median ATE rmse with ties by the tests (None: no ATE).
    pub rank: Option<usize>,
    /// Shares its rank with another algorithm (not distinguishable at α).
    pub tied: bool,
    /// Trials with an ATE rmse.
    pub n: usize,
    pub ate_median: Option<f64>,
    pub ate_ci: Option<Interval>,
    pub m3_median: Option<f64>,
    pub m3_ci: Option<Interval>,
}

/// One pairwise test.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PairTest {
    pub a: String,
    pub b: String,
    /// Samples: trials (Mann–Whitney) or common sequences (Wilcoxon).
    pub n_a: usize,
    pub n_b: usize,
    pub p: f64,
    pub p_holm: f64,
    pub different: bool,
}

/// The confidence section of one table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TableConfidence {
    /// [`Table::id`] of the table it belongs to.
    pub table: String,
    /// `mann-whitney` (a sequence) or `wilcoxon` (a dataset).
    pub test: String,
    pub rows: Vec<RowConfidence>,
    pub pairs: Vec<PairTest>,
}

fn values<'a>(runs: impl Iterator<Item = &'a RunRow>, id: MetricId) -> Vec<f64> {
    runs.filter_map(|r| r.metrics.as_ref().and_then(|m| id.value(m)))
        .filter(|v| v.is_finite())
        .collect()
}

fn median(v: &[f64]) -> Option<f64> {
    super::Summary::of(v).map(|s| s.median)
}

fn ci(v: &[f64]) -> Option<Interval> {
    bootstrap_median_ci(v, LEVEL, BOOTSTRAP_RESAMPLES, BOOTSTRAP_SEED)
}

/// The confidence section of `table` from the report's runs.
pub fn for_table(table: &Table, runs: &[RunRow]) -> TableConfidence {
    let in_cell = |algo: &str| -> Vec<&RunRow> {
        runs.iter()
            .filter(|r| {
                r.dataset == table.dataset
                    && r.algorithm == algo
                    && table.sequence.as_ref().is_none_or(|s| &r.sequence == s)
            })
            .collect()
    };
    let mut rows: Vec<RowConfidence> = table
        .cells
        .iter()
        .map(|c| {
            let ate = values(in_cell(&c.algorithm).into_iter(), MetricId::AteRmse);
            let m3 = values(in_cell(&c.algorithm).into_iter(), MetricId::M3);
            RowConfidence {
                algorithm: c.algorithm.clone(),
                thesis_rank: c.rank,
                rank: None,
                tied: false,
                n: ate.len(),
                ate_median: median(&ate),
                ate_ci: ci(&ate),
                m3_median: median(&m3),
                m3_ci: ci(&m3),
            }
        })
        .collect();
    rows.sort_by(|a, b| match (a.ate_median, b.ate_median) {
        (Some(x), Some(y)) => x.total_cmp(&y).then_with(|| a.algorithm.cmp(&b.algorithm)),
        (Some(_), None) => std::cmp::Ordering::Less,
        (None, Some(_)) => std::cmp::Ordering::Greater,
        (None, None) => a.algorithm.cmp(&b.algorithm),
    });
    let ranked = rows.iter().filter(|r| r.ate_median.is_some()).count();
    // Pairwise tests among the ranked rows.
    let dataset_wide = table.sequence.is_none();
    let per_sequence = |algo: &str| -> BTreeMap<String, f64> {
        let mut by: BTreeMap<String, Vec<f64>> = BTreeMap::new();
        for r in in_cell(algo) {
            if let Some(v) = r.metrics.as_ref().and_then(|m| MetricId::AteRmse.value(m)) {
                by.entry(r.sequence.clone()).or_default().push(v);
            }
        }
        by.into_iter()
            .filter_map(|(s, v)| median(&v).map(|m| (s, m)))
            .collect()
    };
    let mut raw = Vec::new();
    let mut idx = Vec::new();
    for i in 0..ranked {
        for j in i + 1..ranked {
            let (a, b) = (&rows[i].algorithm, &rows[j].algorithm);
            let (p, na, nb) = if dataset_wide {
                let (ma, mb) = (per_sequence(a), per_sequence(b));
                let common: Vec<(f64, f64)> = ma
                    .iter()
                    .filter_map(|(s, x)| mb.get(s).map(|y| (*x, *y)))
                    .collect();
                let (x, y): (Vec<f64>, Vec<f64>) = common.iter().copied().unzip();
                let p = wilcoxon(&x, &y).map_or(1.0, |t| t.p);
                (p, x.len(), y.len())
            } else {
                let x = values(in_cell(a).into_iter(), MetricId::AteRmse);
                let y = values(in_cell(b).into_iter(), MetricId::AteRmse);
                let p = mann_whitney_u(&x, &y).map_or(1.0, |t| t.p);
                (p, x.len(), y.len())
            };
            raw.push(p);
            idx.push((i, j, na, nb));
        }
    }
    let adj = holm(&raw);
    let mut different = vec![vec![false; ranked]; ranked];
    let mut pairs = Vec::new();
    for ((&(i, j, n_a, n_b), &p), &p_holm) in idx.iter().zip(&raw).zip(&adj) {
        let d = p_holm < ALPHA;
        different[i][j] = d;
        different[j][i] = d;
        pairs.push(PairTest {
            a: rows[i].algorithm.clone(),
            b: rows[j].algorithm.clone(),
            n_a,
            n_b,
            p,
            p_holm,
            different: d,
        });
    }
    for (k, (rank, tied)) in tied_ranks(ranked, |a, b| different[a][b])
        .into_iter()
        .enumerate()
    {
        rows[k].rank = Some(rank);
        rows[k].tied = tied;
    }
    TableConfidence {
        table: table.id(),
        test: if dataset_wide {
            "wilcoxon"
        } else {
            "mann-whitney"
        }
        .into(),
        rows,
        pairs,
    }
}

/// The confidence sections of every table of the report.
pub fn compute(report: &Report) -> Vec<TableConfidence> {
    report
        .tables
        .iter()
        .map(|t| for_table(t, &report.runs))
        .collect()
}

/// "2 (tied)", "1", "–".
pub fn rank_text(r: &RowConfidence) -> String {
    match (r.rank, r.tied) {
        (Some(k), true) => format!("{k} (tied)"),
        (Some(k), false) => k.to_string(),
        (None, _) => "–".into(),
    }
}

/// "0.0123 [0.0110–0.0131]" or "—".
pub fn value_ci_text(id: MetricId, median: Option<f64>, ci: Option<Interval>) -> String {
    match (median, ci) {
        (Some(m), Some(c)) => format!(
            "{} [{}–{}]",
            id.display(m),
            id.display(c.lo),
            id.display(c.hi)
        ),
        (Some(m), None) => id.display(m),
        _ => "—".into(),
    }
}

/// The header line explaining a section.
pub fn caption(c: &TableConfidence) -> String {
    format!(
        "Ranking with confidence: median [95 % bootstrap CI, {} resamples] over trials; \
         ranks by median ATE rmse, algorithms not distinguishable by {} with Holm's \
         correction (α = {ALPHA}) share a rank (tied). The thesis rank (median M3) is kept.",
        BOOTSTRAP_RESAMPLES,
        if c.test == "wilcoxon" {
            "the Wilcoxon signed-rank test on per-sequence medians"
        } else {
            "the Mann–Whitney U test on the trials"
        }
    )
}

/// The header and rows of a section as plain text cells.
pub fn rows_text(c: &TableConfidence) -> (Vec<&'static str>, Vec<Vec<String>>) {
    let header = vec![
        "rank (tests)",
        "algorithm",
        "thesis rank (M3)",
        "ATE rmse [m] median [95 % CI]",
        "M3 median [95 % CI]",
    ];
    let rows = c
        .rows
        .iter()
        .map(|r| {
            vec![
                rank_text(r),
                r.algorithm.clone(),
                r.thesis_rank.map_or("–".into(), |k| k.to_string()),
                value_ci_text(MetricId::AteRmse, r.ate_median, r.ate_ci),
                value_ci_text(MetricId::M3, r.m3_median, r.m3_ci),
            ]
        })
        .collect();
    (header, rows)
}

/// The Markdown of a section (caption + table), for `report.md`.
pub fn markdown(c: &TableConfidence, esc: impl Fn(&str) -> String) -> String {
    let mut o = String::new();
    let _ = writeln!(o, "{}\n", caption(c));
    let (header, rows) = rows_text(c);
    let _ = writeln!(o, "| {} |", header.join(" | "));
    let _ = writeln!(o, "|{}", "---|".repeat(header.len()));
    for r in rows {
        let cells: Vec<String> = r.iter().map(|s| esc(s)).collect();
        let _ = writeln!(o, "| {} |", cells.join(" | "));
    }
    o.push('\n');
    o
}

/// The HTML of a section, for `report.html` (a plain table after the ranked one).
pub fn html(c: &TableConfidence, esc: impl Fn(&str) -> String) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "<p class=\"confidence\">{}</p>\n<table class=\"confidence\" data-table=\"{}\">\n<thead><tr>",
        esc(&caption(c)),
        esc(&c.table)
    );
    let (header, rows) = rows_text(c);
    for h in header {
        let _ = write!(o, "<th>{}</th>", esc(h));
    }
    o.push_str("</tr></thead>\n<tbody>\n");
    for (r, cells) in c.rows.iter().zip(rows) {
        let _ = write!(
            o,
            "<tr data-algorithm=\"{}\" data-tied=\"{}\">",
            esc(&r.algorithm),
            r.tied
        );
        for cell in cells {
            let _ = write!(o, "<td>{}</td>", esc(&cell));
        }
        o.push_str("</tr>\n");
    }
    o.push_str("</tbody></table>\n");
    o
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::Report;
    use rand::SeedableRng;
    use rand_distr::{Distribution, Normal};

    fn run(algo: &str, seq: &str, trial: u32, ate: f64, m3: f64) -> RunRow {
        let metrics: crate::store::Metrics = serde_json::from_value(serde_json::json!({
            "algorithm": algo, "dataset": "d", "sequence": seq, "trial": trial,
            "run_key": format!("{algo}-{seq}-{trial}"), "alignment": "sim3",
            "u1": 0.01, "u2": 0.1, "n_groundtruth": 100, "n_estimate": 100, "n_matched": 100,
            "m3": m3,
            "ate": {"n": 100, "rmse": ate, "mean": ate, "median": ate, "std": 0.0,
                    "min": ate, "max": ate, "sse": ate * ate * 100.0}
        }))
        .expect("metrics");
        serde_json::from_value(serde_json::json!({
            "dataset": "d", "sequence": seq, "algorithm": algo, "trial": trial,
            "run_key": format!("{algo}-{seq}-{trial}"), "state": "analysed",
            "dir": format!("d/{seq}/{algo}/{trial}"), "metrics": metrics,
            "configuration": "c"
        }))
        .expect("run row")
    }

    /// `a` and `b`: 8 trials each from one distribution (ATE 5 cm ± 5 mm);
    /// `c`: clearly worse (20 cm ± 5 mm). Fixed seed.
    fn runs() -> Vec<RunRow> {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let noise = Normal::new(0.0, 0.005).expect("normal");
        let mut out = Vec::new();
        for (algo, mean) in [("a", 0.05), ("b", 0.05), ("c", 0.20)] {
            for seq in ["s1", "s2", "s3", "s4", "s5", "s6"] {
                for trial in 0..8 {
                    let ate = mean + noise.sample(&mut rng);
                    out.push(run(algo, seq, trial, ate, 5.0 - 20.0 * ate));
                }
            }
        }
        out
    }

    #[test]
    fn one_distribution_is_tied_and_a_separated_one_differs() {
        let r = Report::build("t", std::path::Path::new("."), None, runs());
        let seq = r
            .tables
            .iter()
            .find(|t| t.sequence.as_deref() == Some("s1"))
            .expect("table");
        let c = r.confidence_of(seq).expect("confidence");
        assert_eq!(c.test, "mann-whitney");
        let row = |n: &str| c.rows.iter().find(|x| x.algorithm == n).expect("row");
        let (a, b, cc) = (row("a"), row("b"), row("c"));
        assert_eq!(a.rank, b.rank, "{c:?}");
        assert!(a.tied && b.tied, "{c:?}");
        assert_eq!(cc.rank, Some(3));
        assert!(!cc.tied);
        let pair = |x: &str, y: &str| {
            c.pairs
                .iter()
                .find(|p| (p.a == x && p.b == y) || (p.a == y && p.b == x))
                .expect("pair")
        };
        assert!(!pair("a", "b").different && pair("a", "b").p_holm >= ALPHA);
        // 8 against 8, fully separated: exact p = 2/C(16,8) = 1.554e-4, ×3 (Holm).
        assert!(pair("a", "c").different);
        assert!((pair("a", "c").p - 2.0 / 12870.0).abs() < 1e-12);
        // The CI brackets the median and lies inside the trials' range.
        let ci = a.ate_ci.expect("ci");
        let med = a.ate_median.expect("median");
        assert!(ci.lo <= med && med <= ci.hi && ci.lo < ci.hi, "{ci:?}");
        // Dataset table: Wilcoxon on the six per-sequence medians; c is worse
        // on all six (exact p = 2/64 = 0.03125; ×2 with Holm → not < 0.05).
        let all = r
            .tables
            .iter()
            .find(|t| t.sequence.is_none())
            .expect("dataset table");
        let d = r.confidence_of(all).expect("confidence");
        assert_eq!(d.test, "wilcoxon");
        let p = d
            .pairs
            .iter()
            .find(|p| p.a == "a" && p.b == "c" || p.a == "c" && p.b == "a")
            .expect("pair");
        assert!((p.p - 0.03125).abs() < 1e-12, "{p:?}");
        // The markdown shows the section with the tie mark.
        let md = crate::report::format::markdown::render(&r);
        assert!(
            md.contains("Ranking with confidence") && md.contains("(tied)"),
            "{md}"
        );
        assert!(md.contains("95 % CI"));
    }
}
