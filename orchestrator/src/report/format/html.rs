//! `report.html`: one self-contained page.
//!
//! Everything is inside the file: the style sheet, a few lines of JavaScript that
//! sort a table by the clicked column, and the charts as `data:image/png;base64`
//! URIs. No fetch, no CDN, no external font — it opens offline and can be mailed.
//!
//! Machine-checkable attributes: every metric cell has `data-metric` (the metric
//! key) and, when it has a value, `data-v` (the median, full precision — also the
//! sort key), `data-min`, `data-max`, `data-n`; every row of a ranked table has
//! `data-dataset`, `data-sequence` (`*` for the dataset-wide table) and
//! its cost cells `data-cost` (the cost key) with the same `data-v`,
//! `data-min`, `data-max`, `data-n` in SI units (and `data-paced` on the
//! real-time factor); every row of a ranked table has
//! `data-algorithm`; every row of the "all runs" table has `data-run-key` and
//! `data-state`, and its metric cells carry the run's own value in `data-v`.
//! Links to the drill-down pages ([`crate::report::pages`]): the run key of
//! every "all runs" row (`data-run-page`) and a link after every sequence
//! table's title (`data-sequence-page`).

use std::fmt::Write;
use std::path::Path;

use base64::Engine as _;

use super::text::{cell_text, cost_cell_text, rank_text, run_value_text};
use crate::report::cost::{self, CostId};
use crate::report::error::ReportError;
use crate::report::escape::{html as esc, slug};
use crate::report::metric::MetricId;
use crate::report::model::Report;
use crate::report::pages::paths::{run_page, sequence_page};
use crate::report::pareto::Pareto;
use crate::report::table::{Cell, Table};
use crate::report::{compare, confidence};

const STYLE: &str = r#"
body { font-family: sans-serif; margin: 1.5em; color: #222; }
h1 { font-size: 1.6em; } h2 { margin-top: 1.8em; border-bottom: 1px solid #ccc; }
table { border-collapse: collapse; margin: 0.8em 0; font-size: 0.85em; }
th, td { border: 1px solid #ccc; padding: 3px 7px; text-align: right; white-space: nowrap; }
td.name, th.name, td.state { text-align: left; }
th { background: #f0f0f0; cursor: pointer; user-select: none; }
th.sorted-asc::after { content: " ▲"; } th.sorted-desc::after { content: " ▼"; }
tr.failed td { color: #a33; background: #fff4f4; }
tr.regression td { background: #ffe0e0; font-weight: bold; }
td.state { color: #555; }
img.chart { max-width: 100%; border: 1px solid #ddd; margin: 0.5em 0; display: block; }
p.note { color: #555; font-size: 0.9em; }
"#;

/// Sort a table by the clicked header: numbers by `data-v`, else by text; rows
/// without a value always go last. Inline so the page needs no network.
const SCRIPT: &str = r#"
document.querySelectorAll('table.sortable').forEach(function (table) {
  table.querySelectorAll('th').forEach(function (th, col) {
    th.addEventListener('click', function () {
      var asc = !th.classList.contains('sorted-asc');
      table.querySelectorAll('th').forEach(function (h) { h.classList.remove('sorted-asc', 'sorted-desc'); });
      th.classList.add(asc ? 'sorted-asc' : 'sorted-desc');
      var body = table.tBodies[0];
      var rows = Array.prototype.slice.call(body.rows);
      function key(row) {
        var cell = row.cells[col];
        if (!cell) { return null; }
        var v = cell.getAttribute('data-v');
        if (v !== null && v !== '') { return parseFloat(v); }
        var t = cell.textContent.trim();
        return (t === '—' || t === '–' || t === '') ? null : t;
      }
      rows.sort(function (a, b) {
        var x = key(a), y = key(b);
        if (x === null && y === null) { return 0; }
        if (x === null) { return 1; }
        if (y === null) { return -1; }
        var c = (typeof x === 'number' && typeof y === 'number') ? x - y : String(x).localeCompare(String(y));
        return asc ? c : -c;
      });
      rows.forEach(function (r) { body.appendChild(r); });
    });
  });
});
"#;

/// Render the page; reads the chart PNGs from `dir` to embed them.
pub fn render(r: &Report, dir: &Path) -> Result<String, ReportError> {
    let mut o = String::new();
    let _ = write!(
        o,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
         <title>evalctl report {name}</title>\n<style>{STYLE}</style></head>\n<body>\n\
         <h1>evalctl report {name}</h1>\n\
         <p class=\"note\">Generated {gen} from <code>{res}</code>{filter}. \
         Cells: median [min–max] over trials (costs over the trials that ran to their end; \
         — not measured); rows ranked by median M3 (higher is better); \
         click a header to sort.</p>\n",
        name = esc(&r.name),
        gen = esc(&r.generated_at),
        res = esc(&r.results.display().to_string()),
        filter = r
            .dataset_filter
            .as_ref()
            .map(|d| format!(", dataset {}", esc(d)))
            .unwrap_or_default(),
    );
    if let Some(n) = &r.nightly {
        o.push_str(&compare::render_html(n));
    }
    for dataset in r.datasets() {
        let _ = writeln!(o, "<h2 id=\"ds-{}\">{}</h2>", slug(&dataset), esc(&dataset));
        for chart in r.charts.iter().filter(|c| c.dataset == dataset) {
            let path = dir.join(&chart.png);
            let bytes = std::fs::read(&path).map_err(|source| ReportError::Write {
                path: path.clone(),
                source,
            })?;
            let b64 = base64::engine::general_purpose::STANDARD.encode(bytes);
            let _ = writeln!(
                o,
                "<img class=\"chart\" data-chart=\"{kind}\" alt=\"{t}\" title=\"{t}\" src=\"data:image/png;base64,{b64}\">",
                kind = esc(&chart.kind),
                t = esc(&chart.title)
            );
            if chart.kind == "pareto" {
                pareto_notes(&mut o, r.pareto_of(&dataset));
            }
        }
        if let Some(p) = r.pareto_of(&dataset).filter(|p| p.points.is_empty()) {
            pareto_notes(&mut o, Some(p));
        }
        for t in r.tables.iter().filter(|t| t.dataset == dataset) {
            match &t.sequence {
                Some(seq) => {
                    let _ = writeln!(
                        o,
                        "<h3 id=\"{}\">{} <a class=\"page\" data-sequence-page href=\"{}\">sequence page →</a></h3>",
                        t.id(),
                        esc(&t.title()),
                        esc(&sequence_page(&t.dataset, seq))
                    );
                }
                None => {
                    let _ = writeln!(o, "<h3 id=\"{}\">{}</h3>", t.id(), esc(&t.title()));
                }
            }
            if let Some(note) = t.comparison_note() {
                let _ = writeln!(o, "<p class=\"note comparison\">{}</p>", esc(&note));
            }
            if t.sequence.is_some() || !t.cells.is_empty() {
                ranked_table(&mut o, t, &t.cells, false);
            }
            if !t.apart.is_empty() {
                let _ = writeln!(
                    o,
                    "<p class=\"note\">Not compared: each algorithm's runs on the sequences \
                     outside the comparison (unranked).</p>"
                );
                ranked_table(&mut o, t, &t.apart, true);
            }
            if let Some(c) = r.confidence_of(t) {
                o.push_str(&confidence::html(c, |s: &str| esc(s)));
            }
        }
    }
    o.push_str("<h2 id=\"runs\">All runs</h2>\n<table class=\"sortable runs\">\n<thead><tr>\
                <th class=\"name\">dataset</th><th class=\"name\">sequence</th><th class=\"name\">algorithm</th>\
                <th>trial</th><th class=\"name\">state</th>");
    for m in MetricId::ALL {
        let _ = write!(o, "<th>{}</th>", esc(m.header()));
    }
    for c in CostId::ALL {
        let _ = write!(o, "<th>{}</th>", esc(c.header()));
    }
    o.push_str(
        "<th class=\"name\">run key</th><th class=\"name\">message</th></tr></thead>\n<tbody>\n",
    );
    for run in &r.runs {
        let _ = write!(
            o,
            "<tr class=\"{cls}\" data-run-key=\"{key}\" data-state=\"{state}\">\
             <td class=\"name\">{ds}</td><td class=\"name\">{seq}</td><td class=\"name\">{algo}</td>\
             <td data-v=\"{trial}\">{trial}</td><td class=\"state\">{state}</td>",
            cls = if run.metrics.is_none() { "failed" } else { "" },
            key = esc(&run.run_key),
            state = esc(&run.state),
            ds = esc(&run.dataset),
            seq = esc(&run.sequence),
            algo = esc(&run.algorithm),
            trial = run.trial,
        );
        for m in MetricId::ALL {
            let v = run.metrics.as_ref().and_then(|x| m.value(x));
            let attr = v.map(|v| format!(" data-v=\"{v}\"")).unwrap_or_default();
            let _ = write!(
                o,
                "<td data-metric=\"{}\"{attr}>{}</td>",
                m.key(),
                esc(&run_value_text(run.metrics.as_ref(), m))
            );
        }
        for c in CostId::ALL {
            let attr = c
                .value(run)
                .map(|v| format!(" data-v=\"{v}\""))
                .unwrap_or_default();
            let _ = write!(
                o,
                "<td data-cost=\"{}\"{attr}>{}</td>",
                c.key(),
                esc(&cost::run_text(run, c))
            );
        }
        let _ = writeln!(
            o,
            "<td class=\"name\"><a data-run-page href=\"{}\"><code>{}</code></a></td><td class=\"name\">{}</td></tr>",
            esc(&run_page(&run.run_key)),
            esc(&run.run_key),
            esc(run.message.as_deref().unwrap_or(""))
        );
    }
    let _ = write!(
        o,
        "</tbody></table>\n<script>{SCRIPT}</script>\n</body></html>\n"
    );
    Ok(o)
}

/// One table of cells: a ranked table, or (`apart`) the unranked runs of a
/// dataset-wide table outside its comparison. Dataset-wide tables add the
/// coverage column (sequences ran / sequences in the table).
fn ranked_table(o: &mut String, t: &Table, cells: &[Cell], apart: bool) {
    let wide = t.sequence.is_none();
    let _ = write!(
        o,
        "<table class=\"sortable {kind}\" data-dataset=\"{ds}\" data-sequence=\"{seq}\">\n<thead><tr>\
         <th>#</th><th class=\"name\">algorithm</th><th>runs</th>{cov}",
        kind = if apart { "apart" } else { "ranked" },
        ds = esc(&t.dataset),
        seq = esc(t.sequence.as_deref().unwrap_or("*")),
        cov = if wide {
            "<th title=\"sequences ran / sequences in the table\">sequences</th>"
        } else {
            ""
        },
    );
    for m in MetricId::ALL {
        let _ = write!(o, "<th>{}</th>", esc(m.header()));
    }
    for c in CostId::ALL {
        let _ = write!(o, "<th>{}</th>", esc(c.header()));
    }
    o.push_str("<th class=\"name\">states</th></tr></thead>\n<tbody>\n");
    for c in cells {
        // Rows outside the comparison carry `data-apart` instead of
        // `data-sequence`: their numbers are not the dataset-wide cell's.
        let place = if apart {
            "data-apart=\"1\"".to_string()
        } else {
            format!(
                "data-sequence=\"{}\"",
                esc(t.sequence.as_deref().unwrap_or("*"))
            )
        };
        let _ = write!(
            o,
            "<tr class=\"{cls}\" data-dataset=\"{ds}\" {place} data-algorithm=\"{algo}\">\
             <td data-v=\"{rankv}\">{rank}</td><td class=\"name\">{algo}</td>\
             <td data-v=\"{an}\">{an}/{runs}</td>",
            cls = if c.analysed == 0 { "failed" } else { "" },
            ds = esc(&t.dataset),
            algo = esc(&c.algorithm),
            rankv = c.rank.map(|x| x.to_string()).unwrap_or_default(),
            rank = rank_text(c),
            an = c.analysed,
            runs = c.runs,
        );
        if let Some(cov) = t.coverage_text(&c.algorithm) {
            let _ = write!(
                o,
                "<td data-coverage=\"{cov}\" data-v=\"{n}\">{cov}</td>",
                n = t.coverage.get(&c.algorithm).map_or(0, Vec::len)
            );
        }
        for m in MetricId::ALL {
            let attrs = match c.get(m) {
                Some(s) => format!(
                    " data-v=\"{}\" data-min=\"{}\" data-max=\"{}\" data-n=\"{}\"",
                    s.median, s.min, s.max, s.n
                ),
                None => String::new(),
            };
            let _ = write!(
                o,
                "<td data-metric=\"{}\"{attrs}>{}</td>",
                m.key(),
                esc(&cell_text(c, m))
            );
        }
        for k in CostId::ALL {
            let mut attrs = match c.cost_of(k) {
                Some(s) => format!(
                    " data-v=\"{}\" data-min=\"{}\" data-max=\"{}\" data-n=\"{}\"",
                    s.median, s.min, s.max, s.n
                ),
                None => String::new(),
            };
            if k == CostId::RealTimeFactor && c.paced > 0 {
                attrs.push_str(&format!(" data-paced=\"{}\"", c.paced));
            }
            let _ = write!(
                o,
                "<td data-cost=\"{}\"{attrs}>{}</td>",
                k.key(),
                esc(&cost_cell_text(c, k))
            );
        }
        let _ = writeln!(o, "<td class=\"state\">{}</td></tr>", esc(&c.states_text()));
    }
    o.push_str("</tbody></table>\n");
}

/// The sentences under a dataset's Pareto chart (the front, what is not drawn).
fn pareto_notes(o: &mut String, p: Option<&Pareto>) {
    let Some(p) = p else { return };
    for note in p.notes() {
        let _ = writeln!(
            o,
            "<p class=\"note pareto\" data-pareto=\"{}\">{}</p>",
            esc(&p.dataset),
            esc(&note)
        );
    }
}
