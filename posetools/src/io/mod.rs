//! Trajectory file formats: one file per format, and detection by content.
//!
//! | format | file | rows | time | orientation |
//! |---|---|---|---|---|
//! | [`tum`] | `groundtruth.txt`, `poses.txt` | `t tx ty tz qx qy qz qw` (space, comma or tab separated, `#` comments) | seconds | Hamilton quaternion, `x y z w` |
//! | [`kitti`] | `poses/07.txt` | `r11 r12 r13 tx r21 r22 r23 ty r31 r32 r33 tz` (3×4, row-major) | `times.txt` if given, else the frame index | rotation matrix |
//! | [`euroc`] | `state_groundtruth_estimate0/data.csv` (17 columns) and its 8-column cousins | `t[ns], px, py, pz, qw, qx, qy, qz, …` | nanoseconds (integers) | quaternion, `w x y z` |
//! | `bag` ([`rosbag`]) | ROS 1 `.bag` | one topic's messages ([`rosmsg`]) | header stamp (or record time) | message quaternion |
//! | `bag2` ([`ros2`]) | ROS 2 bag folder (`metadata.yaml` + `.db3` or `.mcap`) | as above, CDR | as above | as above |
//! | `mcap` ([`mod@mcap`]) | standalone `.mcap` (`cdr` or `ros1` messages) | as above | as above | as above |
//!
//! The three recording formats are read through [`bag`] (topic selection, tf
//! chains, [`read_with`]); they are detected by magic bytes and layout.
//!
//! Every reader returns a [`Loaded`] track plus [`Warning`]s (the library never
//! prints), or a [`ReadError`] naming the file, the line and the reason:
//! wrong column count, a field that is not a number, NaN/inf, a zero-norm
//! quaternion, a timestamp earlier than the previous one. A non-unit quaternion
//! is normalised and reported as a warning; duplicate timestamps are kept and
//! reported. (evo silently accepts unsorted or duplicate stamps; we refuse the
//! first because every association below assumes sorted time.)
//!
//! ## Speed
//! Files are streamed in 4 MB chunks through one reused buffer (constant
//! memory), validated as UTF-8 per chunk and split into lines by hand (no
//! regex, no per-line allocation). TUM and KITTI rows are scanned once
//! (`fast_row_at`: split and parse in the same pass, the line's end found by
//! the same scan, plain decimals by Clinger's exact fast path); other tokens are parsed by `fast-float2`
//! (`parse_f64`); both are bit-for-bit what `str::parse::<f64>` gives, and
//! anything they do not take goes through `str::parse` itself, so refusals
//! are unchanged. Figures: docs/benchmarks.md, "Analysis speed against evo".

pub mod bag;
pub mod euroc;
pub mod kitti;
#[cfg(feature = "recordings")]
pub mod mcap;
#[cfg(feature = "recordings")]
pub mod ros2;
#[cfg(feature = "recordings")]
pub mod rosbag;
pub mod rosmsg;
pub mod tum;

use std::path::{Path, PathBuf};

use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::track::Track;

/// A trajectory file format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Format {
    Tum,
    Kitti,
    Euroc,
    /// ROS 1 bag.
    Bag,
    /// ROS 2 bag (folder, `.db3` or `.mcap` storage).
    Bag2,
    /// Standalone MCAP.
    Mcap,
}

impl Format {
    /// Lower-case name (`tum`, `kitti`, `euroc`).
    pub fn name(self) -> &'static str {
        match self {
            Format::Tum => "tum",
            Format::Kitti => "kitti",
            Format::Euroc => "euroc",
            Format::Bag => "bag",
            Format::Bag2 => "bag2",
            Format::Mcap => "mcap",
        }
    }

    /// A recording (bag, bag2, mcap) rather than a text track.
    pub fn is_recording(self) -> bool {
        matches!(self, Format::Bag | Format::Bag2 | Format::Mcap)
    }
}

impl std::fmt::Display for Format {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// A track read from a file, with what the reader noticed but accepted.
#[derive(Debug, Clone, PartialEq)]
pub struct Loaded {
    pub track: Track,
    pub format: Format,
    pub warnings: Vec<Warning>,
}

/// Something a reader accepted but the caller should hear about. Aggregated per
/// kind so a million-row file yields one warning, not a million.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Warning {
    /// Quaternions whose norm differs from 1 by more than [`QUAT_NORM_TOL`]; normalised.
    NonUnitQuaternions {
        count: usize,
        first_line: usize,
        max_deviation: f64,
    },
    /// Rows whose timestamp equals the previous row's; kept.
    DuplicateTimestamps {
        count: usize,
        first_line: usize,
        stamp: f64,
    },
}

impl std::fmt::Display for Warning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Warning::NonUnitQuaternions {
                count,
                first_line,
                max_deviation,
            } => write!(
                f,
                "{count} non-unit quaternion(s) normalised (first at line {first_line}, \
                 largest | |q| - 1 | = {max_deviation:.3e})"
            ),
            Warning::DuplicateTimestamps {
                count,
                first_line,
                stamp,
            } => write!(
                f,
                "{count} duplicate timestamp(s) kept (first at line {first_line}: {stamp})"
            ),
        }
    }
}

/// Quaternions with `| |q| − 1 | > QUAT_NORM_TOL` are reported as non-unit. Files
/// that print quaternions with 4 decimals (TUM ground truth) stay below it.
pub const QUAT_NORM_TOL: f64 = 1e-3;

/// Why one row of a file was refused.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum RowError {
    #[error("found {found} columns, expected {expected}")]
    ColumnCount {
        expected: &'static str,
        found: usize,
    },
    #[error("column {column}: {text:?} is not a number")]
    NotANumber { column: usize, text: String },
    #[error("column {column}: {text:?} is not finite (NaN or infinity are not allowed)")]
    NonFinite { column: usize, text: String },
    #[error("zero-norm quaternion: the orientation is undefined (fix or drop this row)")]
    ZeroQuaternion,
    #[error(
        "timestamp {stamp} is earlier than {previous} on line {previous_line}: \
         timestamps must not go backwards (sort the file by time)"
    )]
    TimeBackwards {
        stamp: f64,
        previous: f64,
        previous_line: usize,
    },
    #[error("the file is not UTF-8 text")]
    NotUtf8,
    #[error(
        "no comma in this row: EuRoC csv is comma-separated with integer nanosecond stamps; \
         this looks like a TUM trajectory (space-separated, seconds, `t x y z qx qy qz qw`): \
         use --format tum"
    )]
    NotCsv,
    #[error(
        "timestamp {text:?} is not an integer number of nanoseconds (EuRoC csv stamps are \
         integers, e.g. 1403636579758555392); a decimal stamp in seconds is a TUM trajectory: \
         use --format tum"
    )]
    StampNotInteger { text: String },
    #[error("KITTI times file has {times} entries but the poses file has {poses} rows")]
    TimesMismatch { times: usize, poses: usize },
    #[error(
        "column {column}: {value} cannot be a rotation matrix entry (|r| <= 1): \
         the 3x3 block of a KITTI pose is a rotation"
    )]
    NotARotation { column: usize, value: f64 },
}

/// Why a trajectory file could not be read.
#[derive(Debug, Error)]
pub enum ReadError {
    #[error("cannot read {}: {source}", path.display())]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("{file}:{line}: {kind}")]
    Row {
        file: String,
        line: usize,
        kind: RowError,
    },
    #[error("{file}: {reason}")]
    Format { file: String, reason: String },
    /// A damaged or truncated recording: where, and what was found there.
    #[error("{file}: at byte {offset}: {reason}")]
    Corrupt {
        file: String,
        offset: u64,
        reason: String,
    },
}

/// Read a trajectory in the given format (`None`: detect by content).
/// KITTI files are read without a times file (time = frame index); use
/// [`kitti::read_with_times`] to give one.
pub fn read(path: &Path, format: Option<Format>) -> Result<Loaded, ReadError> {
    read_with(path, format, &bag::Selection::default())
}

/// [`read`] with the topic (and tf transform, stamp source) to take from a
/// recording; `sel` is ignored for text formats.
pub fn read_with(
    path: &Path,
    format: Option<Format>,
    sel: &bag::Selection,
) -> Result<Loaded, ReadError> {
    let name = path.display().to_string();
    let format = match format.or_else(|| bag::detect(path)) {
        Some(f) => f,
        None => {
            let prefix = read_prefix(path, 64 << 10)?;
            if let Some(reason) = empty_reason(&prefix) {
                return Err(ReadError::Format {
                    file: name,
                    reason: reason.into(),
                });
            }
            detect(&prefix).ok_or_else(|| ReadError::Format {
                file: name.clone(),
                reason: "cannot detect the format: expected rows of 8 numbers (TUM), \
                         12 (KITTI) or a EuRoC csv (nanosecond stamps, 8 or 17 columns); \
                         pass --format"
                    .into(),
            })?
        }
    };
    match format {
        Format::Tum => tum::read(path),
        Format::Kitti => kitti::read(path),
        Format::Euroc => euroc::read(path),
        Format::Bag | Format::Bag2 | Format::Mcap => bag::read(path, format, sel),
    }
}

/// Why a file's content has nothing to detect a format from: empty, or only
/// blank and comment lines (`None` when it has a data row). `prefix` is the
/// start of the file as [`read_prefix`] returns it; a prefix cut at 64 KiB that
/// holds only comments is reported the same way, since detection reads no further.
fn empty_reason(prefix: &str) -> Option<&'static str> {
    if prefix.is_empty() {
        return Some("the file is empty (0 bytes): it holds no trajectory");
    }
    let data = prefix
        .lines()
        .map(str::trim)
        .any(|t| !t.is_empty() && !t.starts_with('#') && !t.starts_with('%'));
    if data {
        None
    } else {
        Some(
            "the file holds no trajectory rows, only blank or comment lines: \
             there is nothing to read",
        )
    }
}

/// The first `max` bytes of a file, cut at the last complete line (lossy UTF-8).
fn read_prefix(path: &Path, max: usize) -> Result<String, ReadError> {
    use std::io::Read;
    let mut buf = Vec::with_capacity(max);
    std::fs::File::open(path)
        .and_then(|f| f.take(max as u64).read_to_end(&mut buf))
        .map_err(|source| ReadError::Io {
            path: path.to_path_buf(),
            source,
        })?;
    if buf.len() == max {
        if let Some(i) = buf.iter().rposition(|&b| b == b'\n') {
            buf.truncate(i + 1);
        }
    }
    Ok(String::from_utf8_lossy(&buf).into_owned())
}

/// Parse text in the given format; `name` is used in error messages.
/// Recordings are binary: [`read_with`] reads them.
pub fn parse(text: &str, name: &str, format: Format) -> Result<Loaded, ReadError> {
    match format {
        Format::Tum => tum::parse(text, name),
        Format::Kitti => kitti::parse(text, name, None),
        Format::Euroc => euroc::parse(text, name),
        Format::Bag | Format::Bag2 | Format::Mcap => Err(ReadError::Format {
            file: name.into(),
            reason: format!("{format} is a binary recording, not text"),
        }),
    }
}

/// Serialise a track in the given text format (a recording format writes TUM:
/// evalctl writes no recordings).
pub fn to_string(track: &Track, format: Format) -> String {
    match format {
        Format::Tum | Format::Bag | Format::Bag2 | Format::Mcap => tum::to_string(track),
        Format::Kitti => kitti::to_string(track),
        Format::Euroc => euroc::to_string(track),
    }
}

/// Detect the format from the first data row (and a EuRoC header if present):
/// 12 columns → KITTI; 17 columns, or 8 comma-separated columns with an integer
/// first field of at least 13 digits (nanoseconds since the epoch) → EuRoC;
/// 8 columns → TUM.
pub fn detect(text: &str) -> Option<Format> {
    let mut header_ns = false;
    for line in text.lines() {
        let t = line.trim();
        if t.is_empty() {
            continue;
        }
        if t.starts_with('#') || t.starts_with('%') {
            if t.contains("[ns]") {
                header_ns = true;
            }
            continue;
        }
        let mut toks = [""; MAX_COLS];
        let n = split_fields(t, &mut toks);
        // EuRoC is a csv: a space-separated row with a nanosecond stamp is a
        // TUM file written in nanoseconds (the association diagnoses it), not EuRoC.
        let first_is_ns =
            toks[0].len() >= 13 && toks[0].bytes().all(|b| b.is_ascii_digit()) && t.contains(',');
        return match n {
            12 => Some(Format::Kitti),
            17 => Some(Format::Euroc),
            8 if header_ns || first_is_ns => Some(Format::Euroc),
            8 => Some(Format::Tum),
            _ => None,
        };
    }
    None
}

/// Most columns any reader accepts (EuRoC ground truth has 17).
pub(crate) const MAX_COLS: usize = 17;

#[inline]
fn is_sep(b: u8) -> bool {
    b == b' ' || b == b',' || b == b'\t' || b == b'\r'
}

/// Split a line into fields separated by runs of space, comma or tab. Fills
/// `out` with up to `MAX_COLS` fields and returns the total count (which may
/// exceed `MAX_COLS`, for the error message).
#[inline]
pub(crate) fn split_fields<'a>(line: &'a str, out: &mut [&'a str; MAX_COLS]) -> usize {
    let bytes = line.as_bytes();
    let mut n = 0;
    let mut i = 0;
    let len = bytes.len();
    while i < len {
        while i < len && is_sep(bytes[i]) {
            i += 1;
        }
        if i >= len {
            break;
        }
        let start = i;
        while i < len && !is_sep(bytes[i]) {
            i += 1;
        }
        if n < MAX_COLS {
            // Separators are ASCII, so these are char boundaries.
            out[n] = &line[start..i];
        }
        n += 1;
    }
    n
}

/// Parse one field as a finite `f64` (`column` is 1-based, for messages).
///
/// The fast path is `fast-float2` (Eisel–Lemire with a big-decimal fallback:
/// correctly rounded, so bit-for-bit what `str::parse` gives — checked by
/// `parse_f64_equals_std_bit_for_bit`). Anything it does not turn into a
/// finite number (a typo, `nan`, `inf`, an overflow) goes to `str::parse`,
/// so what is accepted and how a refusal is worded are exactly as before.
#[inline]
pub(crate) fn parse_f64(tok: &str, column: usize) -> Result<f64, RowError> {
    if let Ok(v) = fast_float2::parse::<f64, _>(tok) {
        if v.is_finite() {
            return Ok(v);
        }
    }
    parse_f64_std(tok, column)
}

/// The reference (and the error path): `str::parse::<f64>`, finite only.
#[cold]
fn parse_f64_std(tok: &str, column: usize) -> Result<f64, RowError> {
    match tok.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(_) => Err(RowError::NonFinite {
            column,
            text: tok.to_string(),
        }),
        Err(_) => Err(RowError::NotANumber {
            column,
            text: tok.to_string(),
        }),
    }
}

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

/// Exact powers of ten as `f64` (10^22 is the largest that is exact).
const POW10: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
    1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
];

/// A plain decimal (`[+-]digits[.digits]`, no exponent) starting at `b[*i]`,
/// by Clinger's fast path: when the digits form an integer `m ≤ 2^53` and there
/// are `k ≤ 22` of them after the point, `m` and `10^k` are exact doubles and
/// one IEEE division rounds `m / 10^k` correctly — the same bits as
/// `str::parse`. Anything else (more digits, an exponent, no digit at all)
/// returns `None` with `*i` untouched. On success `*i` is past the number.
#[inline(always)]
fn plain_decimal(b: &[u8], i: &mut usize) -> Option<f64> {
    let mut j = *i;
    // Branch-free sign: signs of coordinates are as good as random, and a
    // mispredicted branch per number costs more than the rest of its parse.
    let first = b.get(j).copied().unwrap_or(0);
    let neg = first == b'-';
    j += usize::from(neg | (first == b'+'));
    // Digits accumulate with wrapping arithmetic and are counted afterwards:
    // more than 19 of them (where u64 could wrap) is refused as a whole.
    let int_start = j;
    let m = digit_run(b, &mut j, 0);
    let mut digits = j - int_start;
    let mut frac = 0usize;
    let m = if j < b.len() && b[j] == b'.' {
        j += 1;
        let frac_start = j;
        let m = digit_run(b, &mut j, m);
        frac = j - frac_start;
        digits += frac;
        m
    } else {
        m
    };
    if digits == 0 || digits > 19 || m > (1u64 << 53) || frac > 22 {
        return None;
    }
    let v = m as f64 / POW10[frac];
    *i = j;
    Some(f64::from_bits(v.to_bits() | (u64::from(neg) << 63)))
}

/// Accumulate the run of ASCII digits at `b[*j..]` onto `m` (wrapping; the
/// caller bounds the count), eight at a time while eight digits follow (SWAR),
/// then one at a time. (A shorter run is not ended in one SWAR step too — its
/// digits shifted to the top: on fixed-decimal files the short loop's exit is
/// well predicted, and the shifted step is slower.)
#[inline(always)]
fn digit_run(b: &[u8], j: &mut usize, mut m: u64) -> u64 {
    while let Some(chunk) = b.get(*j..*j + 8) {
        let x = u64::from_le_bytes(chunk.try_into().expect("8 bytes"));
        if leading_digits(x) != 8 {
            break;
        }
        m = m.wrapping_mul(100_000_000).wrapping_add(eight_digits(x));
        *j += 8;
    }
    while let Some(&c) = b.get(*j) {
        let d = c.wrapping_sub(b'0');
        if d > 9 {
            break;
        }
        m = m.wrapping_mul(10).wrapping_add(u64::from(d));
        *j += 1;
    }
    m
}

/// How many of the eight bytes of `x` (little endian: the first byte is the
/// lowest) are ASCII digits before the first byte that is not. A byte below
/// `'0'` sets its top bit in `x - 0x30…`, one above `'9'` in `x + 0x46…`; digit
/// bytes below the first non-digit carry and borrow nothing, so the lowest
/// flagged byte is exact (flags above it may be garbage and are not used).
#[inline(always)]
fn leading_digits(x: u64) -> usize {
    let flags = (x.wrapping_add(0x4646_4646_4646_4646) | x.wrapping_sub(0x3030_3030_3030_3030))
        & 0x8080_8080_8080_8080;
    (flags.trailing_zeros() / 8) as usize
}

/// The value of eight ASCII digits (little endian, first digit in the low byte).
#[inline(always)]
fn eight_digits(x: u64) -> u64 {
    const MASK: u64 = 0x0000_00FF_0000_00FF;
    const MUL1: u64 = 100 + (1_000_000 << 32);
    const MUL2: u64 = 1 + (10_000 << 32);
    let x = x.wrapping_sub(0x3030_3030_3030_3030);
    let x = x.wrapping_mul(10).wrapping_add(x >> 8);
    ((x & MASK)
        .wrapping_mul(MUL1)
        .wrapping_add(((x >> 16) & MASK).wrapping_mul(MUL2)))
        >> 32
}

/// One pass over a line of exactly `N` finite numbers: split and parse
/// together ([`plain_decimal`], then `fast-float2` on a token it does not
/// take). `None` for anything else (other column counts, a token that is not a
/// finite number): the caller then takes the two-pass path, which words the error.
#[cfg(test)]
fn fast_row<const N: usize>(b: &[u8]) -> Option<[f64; N]> {
    match fast_row_at::<N>(b, 0) {
        Some((v, end)) if end == b.len() => Some(v),
        _ => None,
    }
}

/// The one-pass row scan on the line that starts at `b[start]` and ends at the next
/// `\n` (or the end of `b`): the values and the index of that `\n` (or
/// `b.len()`). The line's end is found by the scan itself, so a data line is
/// read once — no separate search for the newline.
#[inline]
fn fast_row_at<const N: usize>(b: &[u8], start: usize) -> Option<([f64; N], usize)> {
    let mut out = [0.0f64; N];
    let len = b.len();
    let ends = |i: usize| i == len || b[i] == b'\n';
    let mut i = start;
    let mut k = 0;
    loop {
        while i < len && is_sep(b[i]) {
            i += 1;
        }
        if ends(i) {
            break;
        }
        if k == N {
            return None;
        }
        let start = i;
        match plain_decimal(b, &mut i) {
            Some(v) if ends(i) || is_sep(b[i]) => out[k] = v,
            _ => {
                let mut j = start;
                while j < len && !is_sep(b[j]) && b[j] != b'\n' {
                    j += 1;
                }
                let v = fast_float2::parse::<f64, _>(&b[start..j]).ok()?;
                if !v.is_finite() {
                    return None;
                }
                out[k] = v;
                i = j;
            }
        }
        k += 1;
    }
    (k == N).then_some((out, i))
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

/// Builds a [`Track`] row by row, enforcing the shared rules (time order,
/// quaternion validity) and collecting warnings.
pub(crate) struct TrackBuilder {
    pub track: Track,
    prev_stamp: f64,
    prev_line: usize,
    non_unit: Option<(usize, usize, f64)>,
    duplicates: Option<(usize, usize, f64)>,
}

impl TrackBuilder {
    pub fn with_capacity(n: usize) -> Self {
        TrackBuilder {
            track: Track::with_capacity(n),
            prev_stamp: f64::NEG_INFINITY,
            prev_line: 0,
            non_unit: None,
            duplicates: None,
        }
    }

    /// Append a row; `q` is `(w, x, y, z)` as read (any norm).
    #[inline]
    pub fn push(
        &mut self,
        line: usize,
        stamp: f64,
        p: Vector3<f64>,
        q: Quaternion<f64>,
    ) -> Result<(), RowError> {
        if stamp < self.prev_stamp {
            return Err(RowError::TimeBackwards {
                stamp,
                previous: self.prev_stamp,
                previous_line: self.prev_line,
            });
        }
        if stamp == self.prev_stamp {
            let d = self.duplicates.get_or_insert((0, line, stamp));
            d.0 += 1;
        }
        let norm = q.norm();
        if norm <= 1e-12 {
            return Err(RowError::ZeroQuaternion);
        }
        let dev = (norm - 1.0).abs();
        if dev > QUAT_NORM_TOL {
            let w = self.non_unit.get_or_insert((0, line, 0.0));
            w.0 += 1;
            w.2 = w.2.max(dev);
        }
        self.prev_stamp = stamp;
        self.prev_line = line;
        self.track
            .push(stamp, p, UnitQuaternion::new_unchecked(q / norm));
        Ok(())
    }

    pub fn finish(self, format: Format) -> Loaded {
        let mut warnings = Vec::new();
        if let Some((count, first_line, max_deviation)) = self.non_unit {
            warnings.push(Warning::NonUnitQuaternions {
                count,
                first_line,
                max_deviation,
            });
        }
        if let Some((count, first_line, stamp)) = self.duplicates {
            warnings.push(Warning::DuplicateTimestamps {
                count,
                first_line,
                stamp,
            });
        }
        Loaded {
            track: self.track,
            format,
            warnings,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn detect_by_content() {
        assert_eq!(detect("# c\n1.0 0 0 0 0 0 0 1\n"), Some(Format::Tum));
        assert_eq!(detect("1 0 0 0 0 1 0 0 0 0 1 0\n"), Some(Format::Kitti));
        assert_eq!(
            detect(
                "#timestamp [ns],p_x,p_y,p_z,q_w,q_x,q_y,q_z\n1403636579758555392,0,0,0,1,0,0,0\n"
            ),
            Some(Format::Euroc)
        );
        // Space-separated with a nanosecond stamp: TUM in the wrong unit, not EuRoC.
        assert_eq!(
            detect("1403636579758555392 0 0 0 0 0 0 1\n"),
            Some(Format::Tum)
        );
        assert_eq!(
            detect("1403636579758555392,0,0,0,1,0,0,0\n"),
            Some(Format::Euroc)
        );
        assert_eq!(detect("1 2 3\n"), None);
        assert_eq!(detect(""), None);
    }

    #[test]
    fn an_empty_file_is_called_empty_not_undetectable() {
        let dir = tempfile::tempdir().expect("tempdir");
        let empty = dir.path().join("poses.txt");
        std::fs::write(&empty, "").expect("write");
        let e = read(&empty, None).expect_err("nothing to read").to_string();
        assert!(e.contains("poses.txt: the file is empty (0 bytes)"), "{e}");
        assert!(!e.contains("cannot detect"), "{e}");
        let comments = dir.path().join("gt.txt");
        std::fs::write(&comments, "# timestamp tx ty tz qx qy qz qw\n\n  \n").expect("write");
        let e = read(&comments, None)
            .expect_err("nothing to read")
            .to_string();
        assert!(
            e.contains("gt.txt: the file holds no trajectory rows"),
            "{e}"
        );
        // A file with rows of the wrong shape is still "cannot detect".
        let odd = dir.path().join("odd.txt");
        std::fs::write(&odd, "1 2 3\n").expect("write");
        let e = read(&odd, None).expect_err("undetectable").to_string();
        assert!(e.contains("cannot detect the format"), "{e}");
        // With a format given, an empty file is an empty track (a runner that
        // never initialised), as before.
        let l = read(&empty, Some(Format::Tum)).expect("empty TUM");
        assert_eq!(l.track.len(), 0);
    }

    #[test]
    fn streamed_file_equals_in_memory_parse_and_keeps_line_numbers() {
        // ~6 MB: more than one 4 MB chunk.
        let t = crate::track::Track::synthetic(70_000, 100.0, 1.3e9, 3);
        let mut text = tum::to_string_fixed(&t, 6, 6);
        let dir = tempfile::tempdir().expect("tempdir");
        let p = dir.path().join("big.txt");
        std::fs::write(&p, &text).expect("write");
        let streamed = read(&p, None).expect("streams");
        let memory = parse(&text, "m", Format::Tum).expect("parses");
        assert_eq!(streamed.track, memory.track);
        assert_eq!(streamed.format, Format::Tum);
        text.push_str("1400000000.0 1 2 3 0 0 0\n");
        std::fs::write(&p, &text).expect("write");
        let e = read(&p, Some(Format::Tum))
            .expect_err("bad last row")
            .to_string();
        assert!(
            e.ends_with(":70001: found 7 columns, expected 8 (timestamp tx ty tz qx qy qz qw)"),
            "{e}"
        );
    }

    /// A line longer than two chunks (a 9 MB comment) between rows read in
    /// chunks: the buffer grows, every row is read, line numbers stay right.
    #[test]
    fn a_line_longer_than_the_buffer_streams() {
        let t = crate::track::Track::synthetic(60_000, 100.0, 1.3e9, 5);
        let rows = tum::to_string_fixed(&t, 6, 6);
        let (a, b) = rows.split_at(rows[..rows.len() / 2].rfind('\n').unwrap() + 1);
        let comment = format!("# {}\n", "x".repeat(9 << 20));
        let text = format!("{a}{comment}{b}1400000000.0 1 2 3 0 0 0\n");
        let dir = tempfile::tempdir().expect("tempdir");
        let p = dir.path().join("long.txt");
        std::fs::write(&p, &text).expect("write");
        let e = read(&p, Some(Format::Tum))
            .expect_err("bad last row")
            .to_string();
        assert!(
            e.ends_with(":60002: found 7 columns, expected 8 (timestamp tx ty tz qx qy qz qw)"),
            "{e}"
        );
        std::fs::write(&p, format!("{a}{comment}{b}")).expect("write");
        let streamed = read(&p, Some(Format::Tum)).expect("streams");
        assert_eq!(
            streamed.track,
            parse(&rows, "m", Format::Tum).expect("parses").track
        );
    }

    /// `parse_f64` must give exactly what `str::parse` gives: the same bits
    /// for every number, the same refusal for everything else.
    fn assert_same_as_std(tok: &str) {
        let ours = parse_f64(tok, 3);
        let std = parse_f64_std(tok, 3);
        match (&ours, &std) {
            (Ok(a), Ok(b)) => assert_eq!(a.to_bits(), b.to_bits(), "{tok:?}: {a:e} vs {b:e}"),
            (Err(a), Err(b)) => assert_eq!(a.to_string(), b.to_string(), "{tok:?}"),
            _ => panic!("{tok:?}: fast parse {ours:?}, str::parse {std:?}"),
        }
        // The one-pass row scanner on the token as a one-column row: the same
        // bits when it takes it, and it takes every finite number std accepts.
        if !tok.bytes().any(is_sep) {
            match (fast_row::<1>(tok.as_bytes()), &std) {
                (Some([a]), Ok(b)) => assert_eq!(a.to_bits(), b.to_bits(), "row {tok:?}"),
                (None, Err(_)) => {}
                (Some([a]), Err(_)) if tok.is_empty() => panic!("empty token gave {a}"),
                (None, Ok(_)) if tok.is_empty() => {}
                (fast, _) => panic!("row {tok:?}: one-pass {fast:?}, str::parse {std:?}"),
            }
        }
    }

    #[test]
    fn eight_digit_swar_equals_the_digits() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(8);
        for _ in 0..100_000 {
            let n: u64 = rng.random_range(0..100_000_000);
            let text = format!("{n:08}");
            let x = u64::from_le_bytes(text.as_bytes().try_into().unwrap());
            assert_eq!(leading_digits(x), 8, "{text}");
            assert_eq!(eight_digits(x), n, "{text}");
            // One byte that is not a digit anywhere: refused.
            let mut bytes = text.into_bytes();
            let at = rng.random_range(0..8);
            bytes[at] = loop {
                let c: u8 = rng.random();
                if !c.is_ascii_digit() {
                    break c;
                }
            };
            let x = u64::from_le_bytes(bytes.try_into().unwrap());
            assert_eq!(leading_digits(x), at);
        }
    }

    /// `digit_run` equals the digit-by-digit loop for runs of every length
    /// followed by any byte, and stops at the first non-digit.
    #[test]
    fn digit_run_equals_one_digit_at_a_time() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(9);
        for _ in 0..200_000 {
            let run = rng.random_range(0..20);
            let mut bytes: Vec<u8> = (0..run).map(|_| b'0' + rng.random_range(0..10u8)).collect();
            let tail = rng.random_range(0..10);
            for _ in 0..tail {
                bytes.push(rng.random());
            }
            let x = bytes
                .get(..8)
                .map(|c| u64::from_le_bytes(c.try_into().unwrap()));
            let naive_len = bytes.iter().take_while(|c| c.is_ascii_digit()).count();
            if let Some(x) = x {
                assert_eq!(leading_digits(x), naive_len.min(8), "{bytes:?}");
            }
            let naive = bytes[..naive_len].iter().fold(0u64, |m, &c| {
                m.wrapping_mul(10).wrapping_add(u64::from(c - b'0'))
            });
            let mut j = 0;
            assert_eq!(digit_run(&bytes, &mut j, 0), naive, "{bytes:?}");
            assert_eq!(j, naive_len, "{bytes:?}");
        }
    }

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

    #[test]
    fn parse_f64_equals_std_bit_for_bit() {
        use rand::{Rng, SeedableRng};
        let edge = [
            "0",
            "-0",
            "+0",
            "0.0",
            "-0.0",
            "1",
            "+1",
            "-1",
            "+1.5",
            "1.",
            ".5",
            "-.5",
            "+.5",
            "1e5",
            "1E5",
            "1e+5",
            "1e-5",
            "1.e5",
            ".5e-3",
            "-1.25E+02",
            "1e308",
            "1.7976931348623157e308",
            "1.7976931348623158e308",
            "1.7976931348623159e308",
            "1e309",
            "-1e309",
            "4.9e-324",
            "2.4703282292062327e-324",
            "2.4703282292062328e-324",
            "1e-325",
            "1e-400",
            "2.2250738585072011e-308",
            "2.2250738585072014e-308",
            "9007199254740993",
            "9007199254740992.5",
            "0.1",
            "0.30000000000000004",
            "1403636579.758555392",
            "1305031102.175304",
            "00000000000000000000001.5",
            "1_0",
            "1,5",
            "1.5.",
            "1e",
            "e5",
            "1e+",
            "--1",
            "+-1",
            "++1",
            "+",
            "-",
            ".",
            "",
            " 1",
            "1 ",
            "0x10",
            "1d",
            "1f",
            "١",
            "inf",
            "-inf",
            "+inf",
            "Inf",
            "INF",
            "infinity",
            "-Infinity",
            "nan",
            "NaN",
            "-nan",
            "+nan",
            "NAN",
            "in",
            "na",
            "infx",
            "nanx",
        ];
        for tok in edge {
            assert_same_as_std(tok);
        }
        assert!(matches!(
            parse_f64("inf", 2),
            Err(RowError::NonFinite { column: 2, .. })
        ));
        assert!(matches!(
            parse_f64("nan", 2),
            Err(RowError::NonFinite { column: 2, .. })
        ));
        assert!(matches!(
            parse_f64("1e400", 2),
            Err(RowError::NonFinite { .. })
        ));
        assert!(matches!(
            parse_f64("1,5", 2),
            Err(RowError::NotANumber { .. })
        ));
        // Huge digit counts: the big-decimal slow path (a halfway case decided
        // by the 800th digit, and 5000 digits of a repeating fraction).
        let halfway = format!("9007199254740993{}", "0".repeat(800));
        assert_same_as_std(&halfway);
        assert_same_as_std(&format!("{halfway}1"));
        assert_same_as_std(&format!("0.{}e-300", "3".repeat(5000)));
        assert_same_as_std(&format!("{}.{}", "7".repeat(400), "1".repeat(400)));
        assert_same_as_std(&format!("1.{}1e-320", "0".repeat(760)));

        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(17);
        let digits = |rng: &mut rand_chacha::ChaCha8Rng, n: usize| -> String {
            (0..n)
                .map(|_| char::from(b'0' + rng.random_range(0..10u8)))
                .collect()
        };
        for _ in 0..200_000 {
            // Decimal text as files have it: sign, integer, fraction, exponent.
            let mut t = String::new();
            match rng.random_range(0..4) {
                0 => t.push('-'),
                1 => t.push('+'),
                _ => {}
            }
            let int_len = rng.random_range(0..22);
            t.push_str(&digits(&mut rng, int_len));
            if rng.random_bool(0.8) {
                t.push('.');
                let frac_len = rng.random_range(0..26);
                t.push_str(&digits(&mut rng, frac_len));
            }
            if rng.random_bool(0.3) {
                t.push(if rng.random_bool(0.5) { 'e' } else { 'E' });
                match rng.random_range(0..3) {
                    0 => t.push('-'),
                    1 => t.push('+'),
                    _ => {}
                }
                let exp_len = rng.random_range(1..4);
                t.push_str(&digits(&mut rng, exp_len));
            }
            assert_same_as_std(&t);
            // Any f64 (subnormals included), printed shortest, in full and in
            // the fixed notation of trajectory writers.
            let v = f64::from_bits(rng.random::<u64>());
            if v.is_finite() {
                assert_same_as_std(&format!("{v}"));
                assert_same_as_std(&format!("{v:e}"));
                assert_same_as_std(&format!("{v:.20e}"));
                assert_same_as_std(&format!("{:.9}", v.rem_euclid(1e10)));
            }
        }
    }

    #[test]
    fn split_handles_mixed_separators() {
        let mut t = [""; MAX_COLS];
        let n = split_fields(" 1,2\t 3  4\r", &mut t);
        assert_eq!(n, 4);
        assert_eq!(&t[..4], &["1", "2", "3", "4"]);
    }
}
