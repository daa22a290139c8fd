//! The accuracy–latency comparison of the variants of one dataset: the Pareto
//! front of ATE rmse against the median frame latency.
//!
//! Among the algorithm variants of one dataset — the cells of its
//! dataset-wide table, i.e. over the sequences every variant ran — each
//! variant is a point (median frame latency, ATE rmse), both medians over its
//! trials. A point is on the front when no other point is at most as large
//! on both axes and smaller on one: the variants nothing beats on accuracy
//! and speed together. Equal points are all on the front (neither beats the
//! other). Variants without a latency, or without an ATE, are listed apart.

use serde::{Deserialize, Serialize};

use super::cost::CostId;
use super::metric::MetricId;
use super::table::Table;

/// Which of `points` (x, y) are on the Pareto front for minimising both: not
/// dominated by any other point (at most as large on both, smaller on one).
/// Points with a non-finite coordinate are never on it, nor do they dominate.
pub fn front(points: &[(f64, f64)]) -> Vec<bool> {
    let ok = |p: &(f64, f64)| p.0.is_finite() && p.1.is_finite();
    points
        .iter()
        .map(|p| {
            ok(p)
                && !points
                    .iter()
                    .any(|q| ok(q) && q.0 <= p.0 && q.1 <= p.1 && (q.0 < p.0 || q.1 < p.1))
        })
        .collect()
}

/// One variant of a dataset on the accuracy–latency plane.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ParetoPoint {
    pub algorithm: String,
    /// Median ATE rmse over the trials, metres.
    pub ate_rmse: f64,
    /// Median over the trials of the median frame latency, seconds.
    pub latency_median_s: f64,
    pub on_front: bool,
}

/// The accuracy–latency comparison of one dataset (report.json `pareto`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Pareto {
    pub dataset: String,
    /// The variants with both medians, by latency.
    pub points: Vec<ParetoPoint>,
    /// Variants with an ATE but no latency measured.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub no_latency: Vec<String>,
    /// Variants with a latency but no ATE (no analysed trial).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub no_ate: Vec<String>,
}

impl Pareto {
    /// The variants on the front, by latency.
    pub fn front_names(&self) -> Vec<&str> {
        self.points
            .iter()
            .filter(|p| p.on_front)
            .map(|p| p.algorithm.as_str())
            .collect()
    }

    /// Sentences for people under the chart: the front, and what is not drawn.
    pub fn notes(&self) -> Vec<String> {
        let mut n = Vec::new();
        if !self.points.is_empty() {
            n.push(format!(
                "Pareto front (filled, step line; no other variant is both more accurate and faster): {}",
                self.front_names().join(", ")
            ));
        }
        if !self.no_latency.is_empty() {
            n.push(format!(
                "no latency measured: {}",
                self.no_latency.join(", ")
            ));
        }
        if !self.no_ate.is_empty() {
            n.push(format!("no ATE (not analysed): {}", self.no_ate.join(", ")));
        }
        n
    }
}

/// The Pareto comparison of a dataset from its dataset-wide table (None when
/// it has no cell).
pub fn pareto(table: &Table) -> Option<Pareto> {
    if table.sequence.is_some() || table.cells.is_empty() {
        return None;
    }
    let mut points = Vec::new();
    let (mut no_latency, mut no_ate) = (Vec::new(), Vec::new());
    for c in &table.cells {
        let ate = c.get(MetricId::AteRmse).map(|s| s.median);
        let lat = c.cost.get(CostId::LatencyMedianS.key()).map(|s| s.median);
        match (ate, lat) {
            (Some(a), Some(l)) => points.push(ParetoPoint {
                algorithm: c.algorithm.clone(),
                ate_rmse: a,
                latency_median_s: l,
                on_front: false,
            }),
            (Some(_), None) => no_latency.push(c.algorithm.clone()),
            (None, Some(_)) => no_ate.push(c.algorithm.clone()),
            (None, None) => {}
        }
    }
    if points.is_empty() && no_latency.is_empty() && no_ate.is_empty() {
        return None;
    }
    let on = front(
        &points
            .iter()
            .map(|p| (p.latency_median_s, p.ate_rmse))
            .collect::<Vec<_>>(),
    );
    for (p, f) in points.iter_mut().zip(on) {
        p.on_front = f;
    }
    points.sort_by(|a, b| {
        a.latency_median_s
            .total_cmp(&b.latency_median_s)
            .then(a.ate_rmse.total_cmp(&b.ate_rmse))
            .then(a.algorithm.cmp(&b.algorithm))
    });
    Some(Pareto {
        dataset: table.dataset.clone(),
        points,
        no_latency,
        no_ate,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_front_keeps_exactly_the_non_dominated_points() {
        // a beats c on both; b is faster than a but less accurate; d equals a.
        let pts = [(10.0, 0.02), (5.0, 0.05), (20.0, 0.03), (10.0, 0.02)];
        assert_eq!(front(&pts), vec![true, true, false, true], "ties stay");
        // Same latency, worse accuracy: dominated; same accuracy, slower: too.
        assert_eq!(
            front(&[(10.0, 0.02), (10.0, 0.03), (11.0, 0.02)]),
            vec![true, false, false]
        );
        assert_eq!(front(&[(3.0, 7.0)]), vec![true], "a single point");
        assert_eq!(front(&[]), Vec::<bool>::new());
        // A strict trade-off: every point on the front.
        let line: Vec<(f64, f64)> = (1..=6).map(|i| (i as f64, 1.0 / i as f64)).collect();
        assert!(front(&line).iter().all(|&f| f));
        // A chain: only the best.
        let chain: Vec<(f64, f64)> = (1..=6).map(|i| (i as f64, i as f64)).collect();
        assert_eq!(front(&chain).iter().filter(|&&f| f).count(), 1);
        assert!(front(&chain)[0]);
        // NaN neither joins nor dominates.
        assert_eq!(front(&[(f64::NAN, 0.0), (1.0, 1.0)]), vec![false, true]);
    }
}
