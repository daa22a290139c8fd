//! `report.csv` (one line per table cell) and `runs.csv` (one line per run), full
//! precision, RFC 4180 quoting. The dataset-wide table has `sequence` = `*`.

use crate::report::cost::{self, CostId};
use crate::report::metric::MetricId;
use crate::report::model::Report;

/// A text field (a name, a path, a state, a message; never a number: those
/// are written by `num` as they are, `-0.5` included): quoted when it holds
/// a comma, a quote or a line break (RFC 4180), and prefixed with `'` when it
/// starts with `=`, `+`, `-`, `@`, a tab or a carriage return, which a
/// spreadsheet would read as the start of a formula (CSV injection, OWASP's
/// rule). The prefixed value shows in a spreadsheet as the text it was.
pub fn field(s: &str) -> String {
    let s = if s.starts_with(['=', '+', '-', '@', '\t', '\r']) {
        format!("'{s}")
    } else {
        s.to_string()
    };
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s
    }
}

fn num(v: Option<f64>) -> String {
    v.map(|x| x.to_string()).unwrap_or_default()
}

/// One line per cell: dataset, sequence, rank, algorithm, runs, analysed, then
/// `<metric>_median,_min,_max` for every metric, `<cost>_median,_min,_max`
/// for every cost (seconds, bytes, the factor), `paced` (trials of the RTF
/// that were paced), in dataset-wide rows `pareto_front` (`true`/`false`;
/// empty where the variant has no point), `m6_never`, `states`.
pub fn render_cells(r: &Report) -> String {
    let mut header: Vec<String> = [
        "dataset",
        "sequence",
        "rank",
        "algorithm",
        "runs",
        "analysed",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    for m in MetricId::ALL {
        for part in ["median", "min", "max"] {
            header.push(format!("{}_{part}", m.key()));
        }
    }
    for c in CostId::ALL {
        for part in ["median", "min", "max"] {
            header.push(format!("{}_{part}", c.key()));
        }
    }
    header.push("paced".into());
    header.push("pareto_front".into());
    header.push("m6_never".into());
    header.push("states".into());
    let mut o = header.join(",");
    o.push('\n');
    for t in &r.tables {
        for c in &t.cells {
            let mut row = vec![
                field(&t.dataset),
                field(t.sequence.as_deref().unwrap_or("*")),
                c.rank.map(|x| x.to_string()).unwrap_or_default(),
                field(&c.algorithm),
                c.runs.to_string(),
                c.analysed.to_string(),
            ];
            for m in MetricId::ALL {
                let s = c.get(m);
                row.push(num(s.map(|s| s.median)));
                row.push(num(s.map(|s| s.min)));
                row.push(num(s.map(|s| s.max)));
            }
            for k in CostId::ALL {
                let s = c.cost_of(k);
                row.push(num(s.map(|s| s.median)));
                row.push(num(s.map(|s| s.min)));
                row.push(num(s.map(|s| s.max)));
            }
            row.push(c.paced.to_string());
            let on_front = t
                .sequence
                .is_none()
                .then(|| r.pareto_of(&t.dataset))
                .flatten()
                .and_then(|p| p.points.iter().find(|p| p.algorithm == c.algorithm))
                .map(|p| p.on_front.to_string());
            row.push(on_front.unwrap_or_default());
            row.push(c.m6_never.to_string());
            row.push(field(&c.states_text()));
            o.push_str(&row.join(","));
            o.push('\n');
        }
    }
    o
}

/// One line per run with its state and every metric (empty when absent).
pub fn render_runs(r: &Report) -> String {
    let mut header: Vec<String> = [
        "dataset",
        "sequence",
        "algorithm",
        "trial",
        "run_key",
        "state",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    header.extend(MetricId::ALL.iter().map(|m| m.key().to_string()));
    header.extend(CostId::ALL.iter().map(|c| c.key().to_string()));
    header.push("paced".into());
    header.push("message".into());
    let mut o = header.join(",");
    o.push('\n');
    for run in &r.runs {
        let mut row = vec![
            field(&run.dataset),
            field(&run.sequence),
            field(&run.algorithm),
            run.trial.to_string(),
            field(&run.run_key),
            field(&run.state),
        ];
        for m in MetricId::ALL {
            row.push(num(run.metrics.as_ref().and_then(|x| m.value(x))));
        }
        for k in CostId::ALL {
            row.push(num(k.value(run)));
        }
        row.push(cost::paced(run).map(|p| p.to_string()).unwrap_or_default());
        row.push(field(run.message.as_deref().unwrap_or("")));
        o.push_str(&row.join(","));
        o.push('\n');
    }
    o
}
