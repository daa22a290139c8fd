//! A run page (`runs/<run key>.html`): everything about one run on one page.
//!
//! From `run.json`: state (and the execution's own state), executor, attempt,
//! timings, exit code or signal, stop reason and the signals sent, peak memory,
//! the message or analysis error. From `analysis/metrics.json`: every field, as
//! a flat table (nested objects as `ate.rmse`, arrays in one cell). The
//! analysis plots (`analysis/plots/{trajectory,position_error,orientation_error}.png`)
//! inline, the last [`LOG_LINES`] lines of `stdout.log` and `stderr.log`
//! (escaped), and the run's folder.

use std::fmt::Write as _;
use std::path::Path;

use super::{esc_output, head, png_img, sequence_page, tail_lines};
use crate::report::format::html::esc;
use crate::report::{Report, RunRow};
use crate::store::{self, RunRecord};

/// Lines of each log shown.
pub const LOG_LINES: usize = 40;
/// At most this much of a log's end is read.
const LOG_BYTES: u64 = 256 << 10;

/// The analysis plots shown, in page order: (file stem, caption).
pub const PLOTS: [(&str, &str); 3] = [
    ("trajectory", "trajectory (top and side view)"),
    ("position_error", "position error per axis"),
    ("orientation_error", "orientation error"),
];

/// Render the page of `run`.
pub fn render(report: &Report, run: &RunRow) -> String {
    let dir = report.results.join(&run.dir);
    let title = format!(
        "{} · {}/{} · trial {}",
        run.algorithm, run.dataset, run.sequence, run.trial
    );
    let mut o = head(&format!("run {title}"));
    let _ = writeln!(
        o,
        "<nav><a href=\"../report.html\">report {}</a> · <a href=\"../{}\">sequence {}/{}</a></nav>\n\
         <h1>{}</h1>\n<p class=\"note\">run key <code data-run-key=\"{k}\">{k}</code> · folder <code data-run-dir>{}</code></p>",
        esc(&report.name),
        esc(&sequence_page(&run.dataset, &run.sequence)),
        esc(&run.dataset),
        esc(&run.sequence),
        esc(&title),
        esc(&std::path::absolute(&dir).unwrap_or_else(|_| dir.clone()).display().to_string()),
        k = esc(&run.run_key),
    );
    o.push_str("<h2>Record</h2>\n");
    match RunRecord::load(&dir) {
        Ok(rec) => record_table(&mut o, &rec),
        Err(e) => {
            let _ = writeln!(
                o,
                "<p class=\"note\" data-unreadable>run.json cannot be read: {}</p>",
                esc(&e.to_string())
            );
        }
    }
    o.push_str("<h2>Metrics</h2>\n");
    metrics_table(&mut o, &dir, run);
    o.push_str("<h2>Plots</h2>\n");
    let plots = dir.join(store::ANALYSIS_DIR).join("plots");
    let mut any = false;
    for (stem, caption) in PLOTS {
        if let Ok(bytes) = std::fs::read(plots.join(format!("{stem}.png"))) {
            if bytes.starts_with(b"\x89PNG") {
                any = true;
                o.push_str(&png_img(
                    &bytes,
                    caption,
                    &format!(" class=\"plot\" data-plot=\"{stem}\""),
                ));
                o.push('\n');
            }
        }
    }
    if !any {
        o.push_str("<p class=\"note\">No analysis plot (the run was not analysed).</p>\n");
    }
    o.push_str("<h2>Output</h2>\n");
    for name in [store::STDOUT_LOG, store::STDERR_LOG] {
        let _ = write!(
            o,
            "<h3>{name} (last {LOG_LINES} lines)</h3>\n<pre class=\"log\" data-log=\"{name}\">"
        );
        match tail_lines(&dir.join(name), LOG_LINES, LOG_BYTES) {
            Ok(t) => o.push_str(&esc_output(&t)),
            Err(e) => o.push_str(&esc(&format!("({name}: {e})"))),
        }
        o.push_str("</pre>\n");
    }
    o.push_str("</body></html>\n");
    o
}

fn row(o: &mut String, key: &str, value: &str) {
    let _ = writeln!(
        o,
        "<tr data-field=\"{}\"><th>{}</th><td>{}</td></tr>",
        esc(key),
        esc(key),
        esc(value)
    );
}

fn json_text<T: serde::Serialize>(v: &T) -> String {
    match serde_json::to_value(v) {
        Ok(serde_json::Value::String(s)) => s,
        Ok(v) => v.to_string(),
        Err(_) => "?".into(),
    }
}

fn record_table(o: &mut String, rec: &RunRecord) {
    o.push_str("<table class=\"record\">\n");
    row(o, "state", rec.state.as_str());
    if let Some(s) = rec.execution_state {
        row(o, "execution state", s.as_str());
    }
    row(o, "executor", &rec.executor);
    row(o, "attempt", &rec.attempt.to_string());
    let t = &rec.timings;
    for (k, v) in [
        ("planned at", t.planned_at),
        ("started at", t.started_at),
        ("ended at", t.ended_at),
        ("stop requested at", t.stop_requested_at),
        ("analysed at", t.analysed_at),
    ] {
        if let Some(v) = v {
            row(o, k, &v.to_rfc3339());
        }
    }
    if let Some(d) = t.duration_s {
        row(o, "duration", &format!("{d:.3} s"));
    }
    row(
        o,
        "sequence duration",
        &format!("{:.3} s", rec.spec.sequence_duration_s),
    );
    row(o, "timeout", &format!("{:.1} s", rec.spec.timeout_s));
    match &rec.exit {
        Some(x) => {
            if let Some(c) = x.code {
                row(o, "exit code", &c.to_string());
            }
            if let Some(s) = x.signal {
                let name = x.signal_name.clone().unwrap_or_default();
                row(o, "exit signal", format!("{s} {name}").trim());
            }
        }
        None => row(o, "exit", "—"),
    }
    row(
        o,
        "stop reason",
        &rec.stop_reason.map_or("—".into(), |r| json_text(&r)),
    );
    let signals = rec
        .signals_sent
        .iter()
        .map(|s| format!("{} after {:.2} s", s.signal, s.after_s))
        .collect::<Vec<_>>()
        .join(", ");
    row(
        o,
        "signals sent",
        if signals.is_empty() { "none" } else { &signals },
    );
    row(
        o,
        "peak memory",
        &rec.peak_memory_bytes.map_or("not measured".into(), |b| {
            format!("{:.1} MiB ({b} bytes)", b as f64 / (1u64 << 20) as f64)
        }),
    );
    if rec.oom_killed {
        row(o, "oom killed", "yes");
    }
    if let Some(m) = &rec.message {
        row(o, "message", m);
    }
    if let Some(m) = &rec.analysis_error {
        row(o, "analysis error", m);
    }
    if let Some(t) = &rec.tracking {
        row(o, "tracking", &t.summary());
    }
    row(o, "alignment", rec.spec.alignment.as_str());
    row(o, "build identity", &rec.spec.build_identity);
    row(
        o,
        "sequence folder",
        &rec.spec.sequence_dir.display().to_string(),
    );
    for (k, v) in &rec.details {
        row(o, &format!("details.{k}"), &json_text(v));
    }
    o.push_str("</table>\n");
}

/// Flatten a JSON value to (dotted key, text) rows.
fn flatten(prefix: &str, v: &serde_json::Value, out: &mut Vec<(String, String, Option<f64>)>) {
    match v {
        serde_json::Value::Object(m) => {
            for (k, x) in m {
                let key = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                flatten(&key, x, out);
            }
        }
        serde_json::Value::Number(n) => out.push((prefix.into(), n.to_string(), n.as_f64())),
        serde_json::Value::String(s) => out.push((prefix.into(), s.clone(), None)),
        serde_json::Value::Null => out.push((prefix.into(), "null".into(), None)),
        serde_json::Value::Array(a) => {
            let items: Vec<String> = a.iter().map(|x| x.to_string()).collect();
            out.push((prefix.into(), format!("[{}]", items.join(", ")), None));
        }
        other => out.push((prefix.into(), other.to_string(), None)),
    }
}

fn metrics_table(o: &mut String, dir: &Path, run: &RunRow) {
    let path = dir.join(store::ANALYSIS_DIR).join(store::METRICS_JSON);
    if run.metrics.is_none() {
        let _ = writeln!(
            o,
            "<p class=\"note\">No metrics: the run is {}{}.</p>",
            esc(&run.state),
            run.message
                .as_deref()
                .map(|m| format!(" ({})", esc(m)))
                .unwrap_or_default()
        );
        return;
    }
    let value = std::fs::read(&path)
        .map_err(|e| e.to_string())
        .and_then(|b| serde_json::from_slice::<serde_json::Value>(&b).map_err(|e| e.to_string()));
    match value {
        Ok(v) => {
            let mut rows = Vec::new();
            flatten("", &v, &mut rows);
            o.push_str("<table class=\"metrics\">\n<thead><tr><th>field</th><th>value</th></tr></thead><tbody>\n");
            for (k, text, num) in rows {
                let attr = num.map(|x| format!(" data-v=\"{x}\"")).unwrap_or_default();
                let _ = writeln!(
                    o,
                    "<tr data-metric=\"{}\"><th>{}</th><td class=\"num\"{attr}>{}</td></tr>",
                    esc(&k),
                    esc(&k),
                    esc(&text)
                );
            }
            o.push_str("</tbody></table>\n");
        }
        Err(e) => {
            let _ = writeln!(
                o,
                "<p class=\"note\">{} cannot be read: {}</p>",
                esc(&path.display().to_string()),
                esc(&e)
            );
        }
    }
}
