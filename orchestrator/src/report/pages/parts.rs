//! What every drill-down page is built from: the head and its style sheet,
//! images as `data:` URIs, runner output made safe to show, the tail of a log.

use std::path::Path;

use base64::Engine as _;

use crate::report::escape::html;

/// `<img>` of PNG bytes as a `data:` URI.
pub(super) fn png_img(bytes: &[u8], alt: &str, attrs: &str) -> String {
    format!(
        "<img alt=\"{a}\" title=\"{a}\"{attrs} src=\"data:image/png;base64,{}\">",
        base64::engine::general_purpose::STANDARD.encode(bytes),
        a = html(alt)
    )
}

/// The head and style shared by the pages.
pub(super) fn head(title: &str) -> String {
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
         <title>{t}</title>\n<style>{STYLE}</style></head>\n<body>\n",
        t = html(title)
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
pub(super) fn esc_output(s: &str) -> String {
    let visible: String = s
        .chars()
        .map(|c| match c {
            '\n' | '\t' => c,
            c if (c as u32) < 0x20 => char::from_u32(0x2400 + c as u32).unwrap_or('?'),
            '\u{7f}' => '\u{2421}',
            c => c,
        })
        .collect();
    html(&visible)
}

/// The last `n` lines of a file, reading at most its last `max_bytes` (a log
/// can be huge) and decoding invalid UTF-8 lossily. `Err`: a reason for people.
pub(super) fn tail_lines(path: &Path, n: usize, max_bytes: u64) -> Result<String, String> {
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
