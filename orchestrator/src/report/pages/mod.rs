//! The report's drill-down pages, beside `report.html` in the report folder:
//!
//! - `runs/<run key>.html`, one per run ([`run`]): the record (state, executor,
//!   attempt, timings, exit, stop reason and signals, peak memory), every field
//!   of `metrics.json`, the run's plots, the tails of its logs, its folder;
//! - `sequences/<dataset>--<sequence>.html`, one per sequence table
//!   ([`sequence`]): every algorithm's registered median-ATE trial over the
//!   ground truth (top and side views) and the interactive 3D view
//!   ([`super::view3d`]).
//!
//! Like `report.html`, every page is one self-contained file (images as `data:`
//! URIs, three.js inlined): it opens offline from `file://`. Everything a page
//! shows is read from the results store (run.json, metrics.json, poses.txt,
//! the logs, the analysis plots) and the sequence's ground truth; what cannot be
//! read is said on the page, never a failure of the report. Runner output is
//! hostile: it is shown HTML-escaped with control characters made visible.

pub mod run;
pub mod sequence;

use std::path::{Path, PathBuf};

use base64::Engine as _;

use super::{slug, Report, ReportError};
use crate::fsutil::write_atomic;

/// The run page of `run_key`, relative to the report folder.
pub fn run_page(run_key: &str) -> String {
    format!("runs/{}.html", slug(run_key))
}

/// The sequence page of `dataset`/`sequence`, relative to the report folder.
pub fn sequence_page(dataset: &str, sequence: &str) -> String {
    format!("sequences/{}.html", slug(&format!("{dataset}--{sequence}")))
}

/// Write every run page and every sequence page of `report` into `dir`.
pub fn write_pages(
    report: &Report,
    dir: &Path,
    files: &mut Vec<PathBuf>,
) -> Result<(), ReportError> {
    for r in &report.runs {
        let html = run::render(report, r);
        files.push(write(dir, &run_page(&r.run_key), &html)?);
    }
    for t in &report.tables {
        let Some(seq) = &t.sequence else { continue };
        let html = sequence::render(report, t)?;
        files.push(write(dir, &sequence_page(&t.dataset, seq), &html)?);
    }
    Ok(())
}

fn write(dir: &Path, rel: &str, html: &str) -> Result<PathBuf, ReportError> {
    let path = dir.join(rel);
    let mk = |source| ReportError::Write {
        path: path.clone(),
        source,
    };
    if let Some(parent) = path.parent() {
        std::fs::create_dir_all(parent).map_err(mk)?;
    }
    write_atomic(&path, html.as_bytes()).map_err(mk)?;
    Ok(path)
}

/// `<img>` of PNG bytes as a `data:` URI.
pub(crate) fn png_img(bytes: &[u8], alt: &str, attrs: &str) -> String {
    format!(
        "<img alt=\"{a}\" title=\"{a}\"{attrs} src=\"data:image/png;base64,{}\">",
        base64::engine::general_purpose::STANDARD.encode(bytes),
        a = super::format::html::esc(alt)
    )
}

/// The head and style shared by the pages.
pub(crate) fn head(title: &str) -> String {
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
         <title>{t}</title>\n<style>{STYLE}</style></head>\n<body>\n",
        t = super::format::html::esc(title)
    )
}

const STYLE: &str = r#"
body { font-family: sans-serif; margin: 1.5em; color: #222; }
h1 { font-size: 1.5em; } h2 { margin-top: 1.6em; border-bottom: 1px solid #ccc; font-size: 1.2em; }
table { border-collapse: collapse; margin: 0.6em 0; font-size: 0.85em; }
th, td { border: 1px solid #ccc; padding: 3px 7px; text-align: left; vertical-align: top; }
th { background: #f0f0f0; } td.num { text-align: right; font-variant-numeric: tabular-nums; }
table.metrics td, table.record td { max-width: 48em; overflow-wrap: anywhere; }
tr.failed td { color: #a33; background: #fff4f4; }
img.plot { max-width: 100%; border: 1px solid #ddd; margin: 0.4em 0; display: block; }
pre.log { background: #f6f6f6; border: 1px solid #ddd; padding: 6px; max-height: 32em; overflow: auto;
  font-size: 0.8em; white-space: pre-wrap; word-break: break-all; }
p.note { color: #555; font-size: 0.9em; } nav { font-size: 0.9em; margin-bottom: 1em; }
"#;

/// Runner text for a `<pre>`: HTML-escaped, control characters (ANSI escapes,
/// NUL, …) shown as their Unicode control pictures instead of being passed on.
pub(crate) fn esc_output(s: &str) -> String {
    let visible: String = s
        .chars()
        .map(|c| match c {
            '\n' | '\t' => c,
            c if (c as u32) < 0x20 => char::from_u32(0x2400 + c as u32).unwrap_or('?'),
            '\u{7f}' => '\u{2421}',
            c => c,
        })
        .collect();
    super::format::html::esc(&visible)
}

/// The last `n` lines of a file, reading at most its last `max_bytes` (a log
/// can be huge) and decoding invalid UTF-8 lossily. `Err`: a reason for people.
pub(crate) fn tail_lines(path: &Path, n: usize, max_bytes: u64) -> Result<String, String> {
    use std::io::{Read, Seek, SeekFrom};
    let mut f = std::fs::File::open(path).map_err(|e| format!("cannot read: {e}"))?;
    let len = f.metadata().map(|m| m.len()).unwrap_or(0);
    let start = len.saturating_sub(max_bytes);
    f.seek(SeekFrom::Start(start))
        .map_err(|e| format!("cannot read: {e}"))?;
    let mut buf = Vec::new();
    f.take(max_bytes)
        .read_to_end(&mut buf)
        .map_err(|e| format!("cannot read: {e}"))?;
    let text = String::from_utf8_lossy(&buf);
    let text = text.strip_suffix('\n').unwrap_or(&text);
    let mut lines: Vec<&str> = text.split('\n').collect();
    if start > 0 && lines.len() > 1 {
        lines.remove(0); // a partial first line
    }
    let from = lines.len().saturating_sub(n);
    Ok(lines[from..].join("\n"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn page_paths_are_file_safe() {
        assert_eq!(run_page("ab12/../x"), "runs/ab12____x.html");
        assert_eq!(
            sequence_page("tum_rgbd", "fr1 xyz"),
            "sequences/tum_rgbd--fr1_xyz.html"
        );
    }

    #[test]
    fn output_is_escaped_and_control_characters_shown() {
        assert_eq!(
            esc_output("\u{1b}[31m<script>\u{0}</script>\tok\n"),
            "\u{241b}[31m&lt;script&gt;\u{2400}&lt;/script&gt;\tok\n"
        );
    }

    #[test]
    fn tail_reads_the_last_lines_of_a_long_file() {
        let tmp = tempfile::tempdir().expect("tmp");
        let p = tmp.path().join("log");
        let text: String = (0..10_000).map(|i| format!("line {i}\n")).collect();
        std::fs::write(&p, text).expect("write");
        let t = tail_lines(&p, 40, 4096).expect("tail");
        let lines: Vec<&str> = t.lines().collect();
        assert_eq!(lines.len(), 40);
        assert_eq!((lines[0], lines[39]), ("line 9960", "line 9999"));
        std::fs::write(&p, b"a\xffb\nlast").expect("write");
        assert_eq!(tail_lines(&p, 40, 4096).expect("tail"), "a\u{fffd}b\nlast");
        assert!(tail_lines(&tmp.path().join("none"), 40, 4096).is_err());
    }
}
