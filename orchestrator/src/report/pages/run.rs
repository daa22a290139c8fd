//! A run page (`runs/<run key>.html`): everything about one run on one page.
//!
//! From `run.json`: state (and the execution's own state), executor, attempt,
//! timings, exit code or signal, stop reason and the signals sent, peak memory,
//! the message or analysis error. From `analysis/metrics.json`: every field, as
//! a flat table (nested objects as `ate.rmse`, arrays in one cell). What the
//! run cost (run.json `resources`: CPU, memory, frame latency, real-time
//! factor) and its resident memory and CPU use over time from
//! `extra/resources.csv` ([`crate::report::series`]; a file that cannot be
//! drawn is named with its line and fault). The analysis plots
//! (`analysis/plots/{trajectory,position_error,orientation_error}.png`)
//! inline, the last [`LOG_LINES`] lines of `stdout.log` and `stderr.log`
//! (escaped), and the run's folder.

use std::fmt::Write as _;
use std::path::Path;

use posetools::plot::run::SeriesFigure;
use posetools::plot::Figure;

use super::parts::{esc_output, head, png_img, tail_lines};
use super::paths::sequence_page;
use crate::report::collect::RunRow;
use crate::report::cost;
use crate::report::escape::html as esc;
use crate::report::model::Report;
use crate::report::series::Series;
use crate::store::resources::Resources;
use crate::store::{self, RunRecord};

/// At most this many points of the resource series are drawn.
pub const SERIES_POINTS: usize = 2000;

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
    o.push_str("<h2>Resources over time</h2>\n");
    series_section(&mut o, &dir);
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
    let res = rec.resources.as_ref();
    row(
        o,
        "peak memory",
        &res.and_then(|r| r.peak_memory_bytes)
            .or(rec.peak_memory_bytes)
            .map_or("not measured".into(), |b| {
                format!(
                    "{} MB, {:.1} MiB ({b} bytes)",
                    cost::sig3(b as f64 / 1e6),
                    b as f64 / (1u64 << 20) as f64
                )
            }),
    );
    resource_rows(o, res);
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

/// The record's `resources` besides peak memory; "not measured" for what a
/// run without them lacks.
fn resource_rows(o: &mut String, res: Option<&Resources>) {
    const NOT: &str = "not measured";
    let Some(r) = res else {
        row(o, "CPU time", NOT);
        row(o, "frame latency", NOT);
        row(o, "real-time factor", NOT);
        return;
    };
    row(o, "wall time", &format!("{:.3} s", r.wall_s));
    let cpu = match (r.cpu_s, r.cpu_user_s, r.cpu_system_s) {
        (Some(t), Some(u), Some(s)) => format!("{t:.3} s (user {u:.3} s, system {s:.3} s)"),
        (Some(t), _, _) => format!("{t:.3} s"),
        _ => NOT.into(),
    };
    row(o, "CPU time", &cpu);
    let cores = match (r.cpu_mean_cores, r.cpu_peak_cores) {
        (Some(m), Some(p)) => format!("mean {m:.2}, peak {p:.2} (over one sampling period)"),
        (Some(m), None) => format!("mean {m:.2}"),
        (None, Some(p)) => format!("peak {p:.2}"),
        (None, None) => NOT.into(),
    };
    row(o, "CPU cores", &cores);
    if let Some(src) = &r.source {
        row(o, "measured by", src);
    }
    let lat = r.latency.as_ref().map_or(NOT.into(), |l| {
        format!(
            "median {} ms, p95 {} ms, max {} ms over {} frames",
            cost::sig3(l.median_s * 1e3),
            cost::sig3(l.p95_s * 1e3),
            cost::sig3(l.max_s * 1e3),
            l.frames
        )
    });
    row(o, "frame latency", &lat);
    let rtf = match (r.real_time_factor, r.paced) {
        (Some(f), Some(true)) => format!(
            "{} (paced: frames fed at the sequence's rate, so this says nothing about speed)",
            cost::CostId::RealTimeFactor.display(f)
        ),
        (Some(f), _) => cost::CostId::RealTimeFactor.display(f),
        (None, _) => NOT.into(),
    };
    row(o, "real-time factor", &rtf);
    if let Some(s) = &r.samples {
        row(
            o,
            "samples",
            &format!("{} every {} s ({})", s.count, s.period_s, s.file),
        );
    }
}

/// The memory and CPU charts of `extra/resources.csv`, with a summary table
/// of the series (what the charts show, as numbers).
fn series_section(o: &mut String, dir: &Path) {
    let series = match Series::read(dir) {
        Ok(Some(s)) => s,
        Ok(None) => {
            o.push_str(
                "<p class=\"note\" data-series-none>No resource series (extra/resources.csv): \
                 the executor did not sample this run.</p>\n",
            );
            return;
        }
        Err(e) => {
            let _ = writeln!(
                o,
                "<p class=\"note\" data-series-error>The resource series is not shown: {}.</p>",
                esc(&e.to_string())
            );
            return;
        }
    };
    if series.len() < 2 {
        let _ = writeln!(
            o,
            "<p class=\"note\" data-series-error>The resource series has {} sample(s): \
             too few to draw.</p>",
            series.len()
        );
        return;
    }
    let n = series.len();
    let (t0, t1) = (series.elapsed_s[0], series.elapsed_s[n - 1]);
    o.push_str("<table class=\"record series\" data-series-summary>\n");
    let mut num = |key: &str, label: &str, v: Option<f64>, text: String| {
        let attr = v.map(|x| format!(" data-v=\"{x}\"")).unwrap_or_default();
        let _ = writeln!(
            o,
            "<tr data-series-field=\"{key}\"><th>{}</th><td class=\"num\"{attr}>{}</td></tr>",
            esc(label),
            esc(&text)
        );
    };
    num("samples", "samples", Some(n as f64), n.to_string());
    num(
        "duration_s",
        "sampled time",
        Some(t1 - t0),
        format!("{:.2} s", t1 - t0),
    );
    let peak = series.peak_memory_bytes();
    num(
        "peak_memory_bytes",
        "peak resident memory",
        peak,
        peak.map_or("—".into(), |b| format!("{} MB", cost::sig3(b / 1e6))),
    );
    let mean = series.mean_cores();
    num(
        "mean_cores",
        "mean CPU use",
        mean,
        mean.map_or("—".into(), |c| format!("{c:.2} cores")),
    );
    let top = series.peak_cores();
    num(
        "peak_cores",
        "peak CPU use (one sampling period)",
        top,
        top.map_or("—".into(), |c| format!("{c:.2} cores")),
    );
    o.push_str("</table>\n");
    let (drawn, k) = series.decimated(SERIES_POINTS);
    if k > 1 {
        let _ = writeln!(
            o,
            "<p class=\"note\">Drawn at one point per {k} samples (memory: the largest of \
             them, CPU: their mean).</p>"
        );
    }
    let memory = SeriesFigure {
        title: "resident memory of the run's processes".into(),
        y_label: "memory [MB]".into(),
        time: drawn.elapsed_s.clone(),
        runs: std::iter::once(0..drawn.len()).collect(),
        series: vec![(
            "resident memory".into(),
            drawn.memory_bytes.iter().map(|b| b / 1e6).collect(),
        )],
    };
    // CPU: the intervals with a rate, broken where the cumulative time fell.
    let rates = drawn.cpu_cores();
    let (mut time, mut cores, mut runs) = (Vec::new(), Vec::new(), Vec::new());
    let mut start = None;
    for (t, c) in rates {
        match c {
            Some(c) => {
                start.get_or_insert(time.len());
                time.push(t);
                cores.push(c);
            }
            None => {
                if let Some(s) = start.take() {
                    runs.push(s..time.len());
                }
            }
        }
    }
    if let Some(s) = start {
        runs.push(s..time.len());
    }
    let cpu = SeriesFigure {
        title: "CPU use of the run's processes (Δcpu_s / Δelapsed_s)".into(),
        y_label: "CPU [cores]".into(),
        time,
        runs,
        series: vec![("CPU".into(), cores)],
    };
    for (fig, kind, caption) in [
        (&memory, "memory", "resident memory over time"),
        (&cpu, "cpu", "CPU use over time"),
    ] {
        if kind == "cpu" && fig.time.is_empty() {
            o.push_str("<p class=\"note\">No CPU rate: the cumulative CPU time fell over every interval.</p>\n");
            continue;
        }
        match fig.render_png() {
            Ok(bytes) => {
                o.push_str(&png_img(
                    &bytes,
                    caption,
                    &format!(" class=\"plot\" data-series=\"{kind}\""),
                ));
                o.push('\n');
            }
            Err(e) => {
                let _ = writeln!(
                    o,
                    "<p class=\"note\" data-series-error>{} cannot be drawn: {}</p>",
                    esc(caption),
                    esc(&e.to_string())
                );
            }
        }
    }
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
