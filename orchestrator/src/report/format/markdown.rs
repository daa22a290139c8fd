//! `report.md`: the tables as GitHub-flavoured Markdown.

use std::fmt::Write;

use super::text::{cell_text, cost_cell_text, rank_text, run_value_text};
use crate::report::cost::{self, CostId};
use crate::report::escape::markdown as esc;
use crate::report::metric::MetricId;
use crate::report::model::Report;
use crate::report::table::{Cell, Table};
use crate::report::{compare, confidence};

/// A run key as a code span when it is plain (what evalctl writes), else as
/// escaped text (a code span would show escapes literally).
fn key_text(k: &str) -> String {
    if !k.is_empty()
        && k.chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.' | ':' | '/'))
    {
        format!("`{k}`")
    } else {
        esc(k)
    }
}

/// One table of cells; dataset-wide tables add the coverage column.
fn table(o: &mut String, t: &Table, cells: &[Cell]) {
    let mut header = vec!["#".to_string(), "algorithm".into(), "runs".into()];
    if t.sequence.is_none() {
        header.push("sequences".into());
    }
    header.extend(MetricId::ALL.iter().map(|m| m.header().to_string()));
    header.extend(CostId::ALL.iter().map(|c| c.header().to_string()));
    header.push("states".into());
    let _ = writeln!(o, "| {} |", header.join(" | "));
    let _ = writeln!(o, "|{}", "---|".repeat(header.len()));
    for c in cells {
        let mut row = vec![
            rank_text(c),
            esc(&c.algorithm),
            format!("{}/{}", c.analysed, c.runs),
        ];
        if let Some(cov) = t.coverage_text(&c.algorithm) {
            row.push(cov);
        }
        row.extend(MetricId::ALL.iter().map(|&m| cell_text(c, m)));
        row.extend(CostId::ALL.iter().map(|&k| cost_cell_text(c, k)));
        row.push(esc(&c.states_text()));
        let _ = writeln!(o, "| {} |", row.join(" | "));
    }
    o.push('\n');
}

/// Render the whole report.
pub fn render(r: &Report) -> String {
    let mut o = String::new();
    let _ = writeln!(o, "# Report {}\n", esc(&r.name));
    let _ = writeln!(
        o,
        "Generated {} from {}{}. Cells: median [min–max] over trials (costs over the trials that ran to their end; — not measured); rows ranked by median M3.\n",
        r.generated_at,
        key_text(&r.results.display().to_string()),
        r.dataset_filter
            .as_ref()
            .map(|d| format!(", dataset {}", esc(d)))
            .unwrap_or_default()
    );
    if let Some(n) = &r.nightly {
        o.push_str(&compare::render_markdown(n));
    }
    for t in &r.tables {
        let _ = writeln!(o, "## {}\n", esc(&t.title()));
        if let Some(note) = t.comparison_note() {
            let _ = writeln!(o, "{}\n", esc(&note));
        }
        if t.sequence.is_some() || !t.cells.is_empty() {
            table(&mut o, t, &t.cells);
        }
        if !t.apart.is_empty() {
            let _ = writeln!(o, "Not compared (unranked):\n");
            table(&mut o, t, &t.apart);
        }
        if let Some(c) = r.confidence_of(t) {
            o.push_str(&confidence::markdown(c, esc));
        }
    }
    for c in &r.charts {
        let _ = writeln!(o, "![{}]({})\n", esc(&c.title), c.png);
        if c.kind == "pareto" {
            if let Some(p) = r.pareto_of(&c.dataset) {
                for note in p.notes() {
                    let _ = writeln!(o, "{}\n", esc(&note));
                }
            }
        }
    }
    // Datasets where no variant has a latency have no chart, only the note.
    for p in r.pareto.iter().filter(|p| p.points.is_empty()) {
        for note in p.notes() {
            let _ = writeln!(o, "{}: ATE vs latency: {}\n", esc(&p.dataset), esc(&note));
        }
    }
    let _ = writeln!(o, "## All runs\n");
    let mut header = vec![
        "dataset",
        "sequence",
        "algorithm",
        "trial",
        "run key",
        "state",
    ];
    header.extend(MetricId::ALL.iter().map(|m| m.header()));
    header.extend(CostId::ALL.iter().map(|c| c.header()));
    let _ = writeln!(o, "| {} |", header.join(" | "));
    let _ = writeln!(o, "|{}", "---|".repeat(header.len()));
    for run in &r.runs {
        let mut row = vec![
            esc(&run.dataset),
            esc(&run.sequence),
            esc(&run.algorithm),
            run.trial.to_string(),
            key_text(&run.run_key),
            esc(&run.state),
        ];
        row.extend(
            MetricId::ALL
                .iter()
                .map(|&m| run_value_text(run.metrics.as_ref(), m)),
        );
        row.extend(CostId::ALL.iter().map(|&k| cost::run_text(run, k)));
        let _ = writeln!(o, "| {} |", row.join(" | "));
    }
    o
}
