//! Trajectory file formats: one file per format, and detection by content.
//!
//! | format | file | rows | time | orientation |
//! |---|---|---|---|---|
//! | [`tum`] | `groundtruth.txt`, `poses.txt` | `t tx ty tz qx qy qz qw` (space, comma or tab separated, `#` comments) | seconds | Hamilton quaternion, `x y z w` |
//! | [`kitti`] | `poses/07.txt` | `r11 r12 r13 tx r21 r22 r23 ty r31 r32 r33 tz` (3×4, row-major) | `times.txt` if given, else the frame index | rotation matrix |
//! | [`euroc`] | `state_groundtruth_estimate0/data.csv` (17 columns) and its 8-column cousins | `t[ns], px, py, pz, qw, qx, qy, qz, …` | nanoseconds (integers) | quaternion, `w x y z` |
//! | `bag` ([`bag::rosbag`]) | ROS 1 `.bag` | one topic's messages ([`bag::rosmsg`]) | header stamp (or record time) | message quaternion |
//! | `bag2` ([`bag::ros2`]) | ROS 2 bag folder (`metadata.yaml` + `.db3` or `.mcap`) | as above, CDR | as above | as above |
//! | `mcap` ([`mod@bag::mcap`]) | standalone `.mcap` (`cdr` or `ros1` messages) | as above | as above | as above |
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
//! ## Inside
//! This file is the read API (dispatch by format, detection by content). The
//! text readers share the private modules below them, and nothing there calls
//! back up: `rows` streams a file's data rows (4 MB chunks through one reused
//! buffer, constant memory, no per-line allocation), `number` parses their
//! numbers bit for bit as `str::parse::<f64>` does (a row of plain decimals
//! in one pass, SWAR digits, Clinger's exact fast path), `fields` splits a
//! row, `builder` enforces time order and quaternion validity and collects
//! the warnings; `format`, `loaded` and `error` hold what a read returns.
//! Figures: docs/benchmarks.md, "Analysis speed against evo".

pub mod bag;
mod builder;
mod error;
pub mod euroc;
mod fields;
mod format;
pub mod frames;
pub mod kitti;
mod loaded;
mod number;
mod rows;
pub mod tum;

use std::path::Path;

pub use error::{ReadError, RowError};
use fields::{split_fields, MAX_COLS};
pub use format::Format;
pub use loaded::{Loaded, Warning, QUAT_NORM_TOL};

use crate::track::Track;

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
}
