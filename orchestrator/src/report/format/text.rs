//! The text of a cell for people, shared by the human formats (Markdown,
//! LaTeX, HTML text): `median [min–max]` of a metric or a cost, a run's own
//! value, the rank. Plain text: each format escapes it its own way.

use crate::report::column::Column;
use crate::report::cost::CostId;
use crate::report::metric::{never_converged, MetricId, Summary};
use crate::report::table::Cell;
use crate::store::Metrics;

/// `median [min–max]`, the median alone for one trial, `—` for none.
pub fn summary_text(id: MetricId, s: Option<&Summary>) -> String {
    match s {
        None => "—".into(),
        Some(s) if s.n == 1 || s.min == s.max => id.display(s.median),
        Some(s) => format!(
            "{} [{}–{}]",
            id.display(s.median),
            id.display(s.min),
            id.display(s.max)
        ),
    }
}

/// The text of one metric cell, with M6's never-converged count.
pub fn cell_text(cell: &Cell, id: MetricId) -> String {
    let base = summary_text(id, cell.get(id));
    if id == MetricId::M6 && cell.m6_never > 0 {
        let never = format!("never ×{}", cell.m6_never);
        if cell.get(id).is_some() {
            format!("{base}; {never}")
        } else {
            never
        }
    } else {
        base
    }
}

/// A run's own value of a metric for people (`—` when absent, `never` for M6 null).
pub fn run_value_text(m: Option<&Metrics>, id: MetricId) -> String {
    match m {
        None => "—".into(),
        Some(m) => match id.value(m) {
            Some(v) => id.display(v),
            None if id == MetricId::M6 && never_converged(m) => "never".into(),
            None => "—".into(),
        },
    }
}

/// `median [min–max]` of a summary, the value alone for one trial, `—` for none.
fn cost_summary_text(id: CostId, s: Option<&Summary>) -> String {
    match s {
        None => "—".into(),
        Some(s) if s.n == 1 || s.min == s.max => id.display(s.median),
        Some(s) => format!(
            "{} [{}–{}]",
            id.display(s.median),
            id.display(s.min),
            id.display(s.max)
        ),
    }
}

/// The text of a cost column of a cell; the real-time factor says "(paced)"
/// when its trials were paced ("(paced 2/3)" when some were).
pub fn cost_cell_text(cell: &Cell, id: CostId) -> String {
    let s = cell.cost.get(id.key());
    let base = cost_summary_text(id, s);
    match s {
        Some(s) if id == CostId::RealTimeFactor && cell.paced > 0 => {
            if cell.paced >= s.n {
                format!("{base} (paced)")
            } else {
                format!("{base} (paced {}/{})", cell.paced, s.n)
            }
        }
        _ => base,
    }
}

/// The text of a [`Column`] of a cell.
pub fn column_text(cell: &Cell, col: Column) -> String {
    match col {
        Column::Runs => format!("{}/{}", cell.analysed, cell.runs),
        Column::Metric(m) => cell_text(cell, m),
        Column::Cost(c) => cost_cell_text(cell, c),
        Column::States => cell.states_text(),
    }
}

/// The rank column: `1`, `2`, … or `–` for an unranked (failed) row.
pub fn rank_text(cell: &Cell) -> String {
    cell.rank.map_or("–".into(), |r| r.to_string())
}
