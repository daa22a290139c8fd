//! The data rows of a text trajectory, in memory or streamed from a file.
//!
//! A file is read in 4 MB chunks through one reused buffer (constant memory),
//! validated as UTF-8 per chunk and split into lines by hand (no regex, no
//! per-line allocation). Blank lines and `#` comments are skipped but
//! counted, so every error names the file and the line it is on. Rows of a
//! fixed count of numbers (TUM, KITTI) are scanned once, split and parsed in
//! the same pass ([`super::number`]); a line that scan does not take whole goes
//! through the two-pass path, which words the refusal.

use std::path::Path;

use super::error::{ReadError, RowError};
use super::fields::{is_sep, split_fields, MAX_COLS};
use super::number::{fast_row_at, parse_f64};

/// Where a reader's rows come from: text in memory, or a file streamed in
/// chunks (so a 100 MB file never sits in memory whole).
#[derive(Debug, Clone, Copy)]
pub(crate) enum Input<'a> {
    Text(&'a str),
    File(&'a Path),
}

impl Input<'_> {
    /// A generous row count to pre-size vectors (untouched capacity costs no
    /// memory); a large input also settles whether its vectors get huge pages.
    pub fn estimate_rows(&self, bytes_per_row: usize) -> usize {
        let len = match self {
            Input::Text(t) => t.len() as u64,
            Input::File(p) => std::fs::metadata(p).map(|m| m.len()).unwrap_or(0),
        };
        crate::mem::expect_input(len);
        (len / bytes_per_row.max(1) as u64) as usize + 1
    }
}

/// Size of the chunks a file is streamed in.
const CHUNK: usize = 4 << 20;

/// Iterate over the data rows: skips blank lines and `#` comments, calls
/// `f(line_number, fields, n_fields)`; the first error aborts with the file name
/// and line attached.
pub(crate) fn for_each_row<F>(input: Input<'_>, name: &str, mut f: F) -> Result<(), ReadError>
where
    F: FnMut(usize, &[&str; MAX_COLS], usize) -> Result<(), RowError>,
{
    for_each_row_with_text(input, name, |no, _line, toks, n| f(no, toks, n))
}

/// [`for_each_row`] that also hands the callback the raw line (for readers
/// whose format fixes the separator, as EuRoC's csv does).
pub(crate) fn for_each_row_with_text<F>(
    input: Input<'_>,
    name: &str,
    mut f: F,
) -> Result<(), ReadError>
where
    F: FnMut(usize, &str, &[&str; MAX_COLS], usize) -> Result<(), RowError>,
{
    for_each_chunk(input, name, |text, first| lines(text, first, name, &mut f))
}

/// Rows of exactly `N` numbers (TUM: 8, KITTI: 12): calls `f(line_number,
/// values)`. Each line is scanned once, splitting and parsing in the same pass
/// ([`fast_row_at`], which also finds the line's end); a line the scan does not take whole (a wrong column count, a
/// token that is not a plain finite number) goes through [`split_fields`] and
/// [`parse_f64`], so every value and every refusal is exactly what the
/// two-pass path gives (`ColumnCount` with `expected`, `NotANumber`, …).
pub(crate) fn for_each_numeric_row<const N: usize, F>(
    input: Input<'_>,
    name: &str,
    expected: &'static str,
    mut f: F,
) -> Result<(), ReadError>
where
    F: FnMut(usize, &[f64; N]) -> Result<(), RowError>,
{
    for_each_chunk(input, name, |text, first| {
        numeric_lines(text, first, name, expected, &mut f)
    })
}

/// Hand `text` (complete lines, numbered from `first + 1`) to `g` in one piece
/// (in memory) or in chunks of [`CHUNK`] bytes cut at line ends (a file, read
/// in constant memory); `g` returns the number of the last line it saw.
fn for_each_chunk<G>(input: Input<'_>, name: &str, mut g: G) -> Result<(), ReadError>
where
    G: FnMut(&str, usize) -> Result<usize, ReadError>,
{
    match input {
        Input::Text(text) => g(text, 0).map(|_| ()),
        Input::File(path) => {
            use std::io::Read;
            let io_err = |source| ReadError::Io {
                path: path.to_path_buf(),
                source,
            };
            let mut file = std::fs::File::open(path).map_err(io_err)?;
            // One buffer, zeroed once (by the allocator, lazily): `filled`
            // bytes are valid; the tail of an incomplete line moves to the front.
            let mut buf: Vec<u8> = vec![0; 2 * CHUNK];
            crate::mem::advise_huge_pages(&buf);
            let mut filled = 0usize;
            let mut line_no = 0usize;
            loop {
                if buf.len() - filled < CHUNK {
                    // A line longer than the buffer: grow it.
                    buf.resize(filled + CHUNK, 0);
                }
                let start = filled;
                let got = loop {
                    match file.read(&mut buf[start..start + CHUNK]) {
                        Ok(n) => break n,
                        Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
                        Err(e) => return Err(io_err(e)),
                    }
                };
                filled = start + got;
                let eof = got == 0;
                // Process every complete line; keep the tail for the next chunk.
                let end = if eof {
                    filled
                } else {
                    match buf[start..filled].iter().rposition(|&b| b == b'\n') {
                        Some(i) => start + i + 1,
                        None => continue, // a very long line: read more
                    }
                };
                let text = std::str::from_utf8(&buf[..end]).map_err(|e| {
                    let line = line_no
                        + 1
                        + buf[..e.valid_up_to()]
                            .iter()
                            .filter(|&&b| b == b'\n')
                            .count();
                    ReadError::Row {
                        file: name.to_string(),
                        line,
                        kind: RowError::NotUtf8,
                    }
                })?;
                line_no = g(text, line_no)?;
                buf.copy_within(end..filled, 0);
                filled -= end;
                if eof {
                    return Ok(());
                }
            }
        }
    }
}

/// [`lines`] for [`for_each_numeric_row`]: the same numbering, skipping
/// ([`is_data_line`]) and errors as [`data_lines`], but a well-formed data
/// line is scanned once, its newline found by the number scan itself; a line
/// [`fast_row_at`] does not take (blank, comment, malformed) goes through
/// [`slow_row`].
fn numeric_lines<const N: usize, F>(
    text: &str,
    first: usize,
    name: &str,
    expected: &'static str,
    f: &mut F,
) -> Result<usize, ReadError>
where
    F: FnMut(usize, &[f64; N]) -> Result<(), RowError>,
{
    let b = text.as_bytes();
    let mut no = first;
    let mut pos = 0;
    while pos < b.len() {
        if let Some((v, end)) = fast_row_at::<N>(b, pos) {
            no += 1;
            f(no, &v).map_err(|kind| ReadError::Row {
                file: name.to_string(),
                line: no,
                kind,
            })?;
            pos = end + 1;
            continue;
        }
        // Not a well-formed row: this one line through the general path.
        let end = b[pos..]
            .iter()
            .position(|&c| c == b'\n')
            .map_or(b.len(), |e| pos + e);
        // `pos` and `end` are at line starts/ends (ASCII `\n`), so char boundaries.
        let line = &text[pos..end];
        no += 1;
        if is_data_line(line.as_bytes()) {
            slow_row::<N>(line, expected)
                .and_then(|v| f(no, &v))
                .map_err(|kind| ReadError::Row {
                    file: name.to_string(),
                    line: no,
                    kind,
                })?;
        }
        pos = end + 1;
    }
    Ok(no)
}

/// Neither blank (separators only) nor a `#` comment.
#[inline]
fn is_data_line(b: &[u8]) -> bool {
    b.iter().find(|&&c| !is_sep(c)).is_some_and(|&c| c != b'#')
}

/// Call `g(line_number, line)` for every data line of `text` (numbered from
/// `first + 1`; blank and `#` lines are skipped but counted); returns the
/// number of the last line. A trailing newline does not start a new line. The
/// first error aborts, with the file name and line attached.
#[inline]
fn data_lines<'a, G>(text: &'a str, first: usize, name: &str, mut g: G) -> Result<usize, ReadError>
where
    G: FnMut(usize, &'a str) -> Result<(), RowError>,
{
    let mut no = first;
    if text.is_empty() {
        return Ok(no);
    }
    let body = text.strip_suffix('\n').unwrap_or(text);
    for line in body.split('\n') {
        no += 1;
        if !is_data_line(line.as_bytes()) {
            continue;
        }
        g(no, line).map_err(|kind| ReadError::Row {
            file: name.to_string(),
            line: no,
            kind,
        })?;
    }
    Ok(no)
}

/// The two-pass path of [`for_each_numeric_row`]: split, count, parse.
#[cold]
fn slow_row<const N: usize>(line: &str, expected: &'static str) -> Result<[f64; N], RowError> {
    let mut toks = [""; MAX_COLS];
    let n = split_fields(line, &mut toks);
    if n != N || N > MAX_COLS {
        return Err(RowError::ColumnCount { expected, found: n });
    }
    let mut v = [0.0f64; N];
    for (i, slot) in v.iter_mut().enumerate() {
        *slot = parse_f64(toks[i], i + 1)?;
    }
    Ok(v)
}

/// Process the lines of `text` (numbered from `first + 1`); returns the number
/// of the last line seen. A trailing newline does not start a new line.
fn lines<F>(text: &str, first: usize, name: &str, f: &mut F) -> Result<usize, ReadError>
where
    F: FnMut(usize, &str, &[&str; MAX_COLS], usize) -> Result<(), RowError>,
{
    let mut toks = [""; MAX_COLS];
    data_lines(text, first, name, |no, line| {
        let n = split_fields(line, &mut toks);
        f(no, line, &toks, n)
    })
}

#[cfg(test)]
mod tests {
    use super::super::number::fast_row;
    use super::*;

    /// The one-pass scanner and the two-pass path agree on whole rows: the same
    /// bits, or the scanner declines and the two-pass path words an error.
    #[test]
    fn fast_row_equals_split_and_parse() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(17);
        let seps = [" ", "  ", ",", ", ", "\t", " \t", "\r"];
        let toks = [
            "0",
            "-0",
            "1.",
            ".5",
            "-.5",
            "1e5",
            "1.25E-3",
            "x",
            "nan",
            "inf",
            "1,5",
            "--1",
            "1305031102.175304",
            "9007199254740993",
            "9007199254740992",
            "0.1",
            "00000000000000000000001.5",
            "1.0000000000000000000001",
            "4.9e-324",
            "1e400",
        ];
        for _ in 0..100_000 {
            let n = if rng.random_bool(0.9) {
                8
            } else {
                rng.random_range(0..12)
            };
            let mut line = String::new();
            if rng.random_bool(0.2) {
                line.push_str(seps[rng.random_range(0..seps.len())]);
            }
            for k in 0..n {
                if k > 0 {
                    line.push_str(seps[rng.random_range(0..seps.len())]);
                }
                if rng.random_bool(0.7) {
                    let v: f64 = rng.random_range(-1e4..1e4);
                    match rng.random_range(0..3) {
                        0 => line.push_str(&format!("{v}")),
                        1 => line.push_str(&format!("{v:.6}")),
                        _ => line.push_str(&format!("{v:.17}")),
                    }
                } else {
                    line.push_str(toks[rng.random_range(0..toks.len())]);
                }
            }
            if rng.random_bool(0.2) {
                line.push_str(seps[rng.random_range(0..seps.len())]);
            }
            let slow = slow_row::<8>(&line, "8");
            match (fast_row::<8>(line.as_bytes()), &slow) {
                (Some(a), Ok(b)) => {
                    for (x, y) in a.iter().zip(b) {
                        assert_eq!(x.to_bits(), y.to_bits(), "{line:?}");
                    }
                }
                (None, Err(_)) => {}
                (fast, _) => panic!("{line:?}: one-pass {fast:?}, two-pass {slow:?}"),
            }
        }
    }

    /// Whole texts: the fused line loop ([`numeric_lines`]) sees the same rows
    /// with the same line numbers, and stops at the same error, as the line
    /// split followed by the two-pass row parse. Lines: rows, blank and
    /// whitespace-only lines, comments, CRLF ends, bad rows; with and without
    /// a final newline, with empty lines at the start and the end.
    #[test]
    fn fused_line_loop_equals_split_lines_then_parse() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1217);
        let kinds = [
            "1 2 3 4 5 6 7 8",
            "1.5,2,3,4,5,6,7,0.25",
            "1 2 3 4 5 6 7 8\r",
            "  1\t2 3 4 5 6 7 8  ",
            "",
            "   ",
            "\r",
            "# comment 1 2 3 4 5 6 7 8",
            "  # indented comment",
            "1 2 3 4 5 6 7",
            "1 2 3 4 5 6 7 8 9",
            "1 2 3 x 5 6 7 8",
            "1 2 3 4 5 6 7 1e5",
            "1 2 3 4 5 6 7 inf",
            "#",
        ];
        type Seen = (Vec<(usize, [u64; 8])>, Result<usize, String>);
        let run = |text: &str, fused: bool| -> Seen {
            let mut rows = Vec::new();
            let mut f = |no: usize, v: &[f64; 8]| -> Result<(), RowError> {
                rows.push((no, v.map(f64::to_bits)));
                Ok(())
            };
            let r = if fused {
                numeric_lines::<8, _>(text, 3, "t", "8", &mut f)
            } else {
                data_lines(text, 3, "t", |no, line| {
                    slow_row::<8>(line, "8").and_then(|v| f(no, &v))
                })
            };
            (rows, r.map_err(|e| e.to_string()))
        };
        for case in 0..20_000 {
            let n = rng.random_range(0..12);
            let mut text = String::new();
            for k in 0..n {
                if k > 0 {
                    text.push('\n');
                }
                // Mostly good rows, so that errors come late as often as early.
                let kind = if rng.random_bool(0.6) {
                    rng.random_range(0..4)
                } else {
                    rng.random_range(0..kinds.len())
                };
                text.push_str(kinds[kind]);
            }
            if rng.random_bool(0.5) {
                text.push('\n');
            }
            assert_eq!(run(&text, true), run(&text, false), "case {case}: {text:?}");
        }
    }
}
