//! The report's file formats: one file per format, all from the same [`Report`].
//!
//! Human formats (Markdown, LaTeX, HTML text) print a cell as `median [min–max]`
//! (just the median for one trial, `—` when no trial has the metric) with
//! [`MetricId::display`](crate::report::metric::MetricId::display)'s
//! precision; machine formats (JSON, CSV, and the HTML
//! `data-*` attributes) carry the full `f64` (Rust's shortest round-trip form), so a
//! reader can check every number against the `metrics.json` it came from.

pub mod csv;
pub mod html;
pub mod latex;
pub mod markdown;
pub mod text;

use std::path::{Path, PathBuf};

use crate::fsutil::write_atomic;
use crate::report::column::Column;
use crate::report::error::ReportError;
use crate::report::model::Report;

/// Write `report.{md,csv,json,tex,html}` and `runs.csv` into `dir`; report.tex
/// with `tex_columns`.
pub fn write_all(
    report: &Report,
    dir: &Path,
    tex_columns: &[Column],
) -> Result<Vec<PathBuf>, ReportError> {
    // No escaping for report.json: serde_json writes every string as a JSON
    // string literal (quotes, backslashes and control characters escaped), so
    // a hostile name is data, never structure, and reads back exactly (test
    // `hostile_names::json_round_trips_them_exactly`). Whoever puts it into
    // HTML escapes it there, as report.html does.
    let json = serde_json::to_vec_pretty(report).map_err(|e| ReportError::Write {
        path: dir.join("report.json"),
        source: std::io::Error::other(e),
    })?;
    let outputs: Vec<(&str, Vec<u8>)> = vec![
        ("report.md", markdown::render(report).into_bytes()),
        ("report.csv", csv::render_cells(report).into_bytes()),
        ("runs.csv", csv::render_runs(report).into_bytes()),
        ("report.json", json),
        (
            "report.tex",
            latex::render(report, tex_columns).into_bytes(),
        ),
        ("report.html", html::render(report, dir)?.into_bytes()),
    ];
    let mut files = Vec::new();
    for (name, bytes) in outputs {
        let path = dir.join(name);
        write_atomic(&path, &bytes).map_err(|source| ReportError::Write {
            path: path.clone(),
            source,
        })?;
        files.push(path);
    }
    Ok(files)
}

#[cfg(test)]
mod hostile_names {
    //! Names from a results tree (sequence, algorithm, messages) are text to
    //! show, never markup: each format escapes them its own way.
    use super::*;
    use crate::report::collect::RunRow;

    /// Sequence and algorithm names a results tree may hold.
    const HOSTILE: &[&str] = &[
        "<img src=x onerror=alert(1)>",
        "</script><script>alert(1)</script>",
        "a|b",
        "x\ny",
        r"\ { } # % & _ ^ ~ $",
        r"\textbf{x}\input{/etc/passwd}",
        "=cmd|' /C calc'!A0",
        "+1",
        "-1",
        "@SUM(1)",
        "[link](javascript:alert(1))",
        "**bold** `code` ~~s~~",
        "fr1_xyz ünïcödé 日本 ✓",
    ];

    fn metrics(i: usize) -> crate::store::Metrics {
        serde_json::from_value(serde_json::json!({
            "algorithm": "a", "dataset": "d", "sequence": "s", "trial": 0,
            "run_key": format!("k{i}"), "alignment": "sim3", "u1": 0.01, "u2": 0.1,
            "n_groundtruth": 10, "n_estimate": 10, "n_matched": 10,
            "m3": -0.5 - i as f64,
        }))
        .expect("metrics")
    }

    fn report() -> Report {
        let runs = HOSTILE
            .iter()
            .enumerate()
            .map(|(i, h)| RunRow {
                dataset: "ds".into(),
                sequence: h.to_string(),
                algorithm: h.to_string(),
                trial: 0,
                run_key: format!("k{i}"),
                state: "analysed".into(),
                execution_state: None,
                message: Some(h.to_string()),
                dir: format!("ds/{i}"),
                metrics: Some(metrics(i)),
                configuration: String::new(),
                resources: None,
                peak_memory_bytes: None,
            })
            .collect();
        Report::build("hostile", Path::new("/results"), None, runs)
    }

    /// What a Markdown viewer shows of escaped text: backslash escapes and
    /// the entities undone.
    fn md_visible(s: &str) -> String {
        let mut o = String::new();
        let mut it = s.chars().peekable();
        while let Some(c) = it.next() {
            if c == '\\' && it.peek().is_some_and(|n| n.is_ascii_punctuation()) {
                o.push(it.next().expect("peeked"));
            } else {
                o.push(c);
            }
        }
        o.replace("&lt;", "<")
            .replace("&gt;", ">")
            .replace("&amp;", "&")
    }

    /// The cell separators of a table row: `|` not escaped by a backslash.
    fn separators(line: &str) -> usize {
        let (mut n, mut escaped) = (0, false);
        for c in line.chars() {
            match (c, escaped) {
                ('\\', false) => escaped = true,
                ('|', false) => n += 1,
                _ => escaped = false,
            }
        }
        n
    }

    #[test]
    fn markdown_shows_them_as_text() {
        let md = markdown::render(&report());
        for raw in [
            "<img", "<script", "</script", "[link](", "**bold**", "`code`",
        ] {
            assert!(!md.contains(raw), "raw {raw:?} in:\n{md}");
        }
        for h in HOSTILE {
            if crate::report::escape::markdown(h) != *h {
                assert!(!md.contains(h), "raw {h:?}");
            }
            let shown = h.replace('\n', " ");
            assert!(md_visible(&md).contains(&shown), "{shown:?} not shown");
        }
        // Every row of a table has as many cells as its header.
        let mut want = None;
        for line in md.lines() {
            if !line.starts_with('|') {
                want = None;
                continue;
            }
            let n = separators(line);
            assert_eq!(*want.get_or_insert(n), n, "{line}");
        }
        assert!(md.contains("| `k0` |"), "plain run keys stay code spans");
    }

    /// What LaTeX typesets of escaped text.
    fn tex_visible(s: &str) -> String {
        let mut o = s
            .replace("\\textbackslash{}", "\u{1}")
            .replace("\\textasciitilde{}", "~")
            .replace("\\textasciicircum{}", "^")
            .replace("\\textless{}", "<")
            .replace("\\textgreater{}", ">")
            .replace("\\textbar{}", "|");
        for c in ["&", "%", "$", "#", "_", "{", "}"] {
            o = o.replace(&format!("\\{c}"), c);
        }
        o.replace('\u{1}', "\\")
    }

    #[test]
    fn latex_typesets_them_as_text() {
        let tex = latex::render(&report(), &Column::all());
        for h in HOSTILE {
            if crate::report::escape::latex(h) != *h {
                assert!(!tex.contains(h), "raw {h:?}");
            }
            let shown = h.replace('\n', " ");
            assert!(tex_visible(&tex).contains(&shown), "{shown:?} not typeset");
        }
        assert!(!tex.contains("\\input{/etc") && !tex.contains("\\textbf{x}"));
        // Outside the escapes, braces balance and every row of a tabular has
        // as many `&` as its header.
        let bare = tex
            .replace("\\{", "")
            .replace("\\}", "")
            .replace("\\&", "")
            .replace("\\textbackslash{}", "");
        assert_eq!(bare.matches('{').count(), bare.matches('}').count());
        let mut want = None;
        for line in bare.lines() {
            if line.starts_with("\\begin{tabular}") || line.starts_with("\\evalctlfit") {
                want = None;
            } else if line.ends_with("\\\\") {
                let n = line.matches('&').count();
                assert_eq!(*want.get_or_insert(n), n, "{line}");
            }
        }
        // No name ends a line: "x\ny" is one line of text.
        assert!(!tex.lines().any(|l| l.trim() == "y" || l.starts_with("y ")));
    }

    /// RFC 4180 records.
    fn parse_csv(s: &str) -> Vec<Vec<String>> {
        let (mut rows, mut row, mut f) = (Vec::new(), Vec::new(), String::new());
        let (mut quoted, mut chars) = (false, s.chars().peekable());
        while let Some(c) = chars.next() {
            match (c, quoted) {
                ('"', true) if chars.peek() == Some(&'"') => {
                    chars.next();
                    f.push('"');
                }
                ('"', true) => quoted = false,
                ('"', false) if f.is_empty() => quoted = true,
                (',', false) => row.push(std::mem::take(&mut f)),
                ('\n', false) => {
                    row.push(std::mem::take(&mut f));
                    rows.push(std::mem::take(&mut row));
                }
                _ => f.push(c),
            }
        }
        assert!(!quoted && f.is_empty() && row.is_empty(), "unterminated");
        rows
    }

    #[test]
    fn csv_quotes_them_and_defuses_formulas() {
        let r = report();
        for (name, text, cols) in [
            (
                "report.csv",
                csv::render_cells(&r),
                ["sequence", "algorithm"],
            ),
            ("runs.csv", csv::render_runs(&r), ["sequence", "algorithm"]),
        ] {
            let rows = parse_csv(&text);
            let header = &rows[0];
            assert!(rows.iter().all(|x| x.len() == header.len()), "{name}");
            let idx: Vec<usize> = cols
                .iter()
                .map(|c| header.iter().position(|h| h == c).expect("column"))
                .collect();
            for h in HOSTILE {
                let want = if h.starts_with(['=', '+', '-', '@']) {
                    format!("'{h}")
                } else {
                    h.to_string()
                };
                for &i in &idx {
                    assert!(rows.iter().any(|x| x[i] == want), "{name}: {want:?}");
                }
            }
            // No text cell starts a formula; numbers stay numbers.
            for x in &rows[1..] {
                for v in x {
                    if v.starts_with(['=', '+', '-', '@', '\t', '\r']) {
                        assert!(v.parse::<f64>().is_ok(), "{name}: formula cell {v:?}");
                    }
                }
            }
            assert!(rows.iter().any(|x| x.iter().any(|v| v == "-0.5")), "{name}");
        }
        let runs = parse_csv(&csv::render_runs(&r));
        let msg = runs[0]
            .iter()
            .position(|h| h == "message")
            .expect("message");
        assert!(
            runs.iter().any(|x| x[msg] == "x\ny"),
            "quoted, line break kept"
        );
    }

    #[test]
    fn json_round_trips_them_exactly() {
        let r = report();
        let json = serde_json::to_string_pretty(&r).expect("json");
        let back: Report = serde_json::from_str(&json).expect("parse");
        assert_eq!(back, r);
        for h in HOSTILE {
            assert!(back
                .runs
                .iter()
                .any(|x| x.sequence == *h && x.algorithm == *h));
        }
        assert!(
            json.contains(r#""x\ny""#),
            "line break escaped in the string"
        );
    }
}
