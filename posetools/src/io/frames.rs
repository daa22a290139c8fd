//! Frame lists: a TUM sequence's `rgb.txt` and every file of its shape, a
//! timestamp first on each data line (`1305031102.175304 rgb/1305031102.175304.png`),
//! blank lines and `#` comments skipped. The thesis metric M1 counts a
//! sequence's frames from such a list, and a canonical sequence's span is its
//! first and last stamp.
//!
//! A frame list is input like any trajectory: a stamp that is not a finite
//! number (`x`, `nan`, `inf`) is refused with its line, and a file larger than
//! [`MAX_BYTES`] is refused before it is read.

use std::path::Path;

use super::error::{ReadError, RowError};

/// The largest frame list read: 256 MiB, some ten million frames, far beyond
/// any sequence (fr1/xyz has 798 lines, KITTI 00 4,541).
pub const MAX_BYTES: u64 = 256 << 20;

/// The stamps of a frame list's text, in file order; `file` names it in errors.
pub fn parse_stamps(text: &str, file: &str) -> Result<Vec<f64>, ReadError> {
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let first = line.split_whitespace().next().unwrap_or("");
        match first.parse::<f64>() {
            Ok(t) if t.is_finite() => out.push(t),
            _ => {
                return Err(ReadError::Row {
                    file: file.to_string(),
                    line: i + 1,
                    kind: RowError::NotAFrameStamp {
                        text: first.to_string(),
                    },
                })
            }
        }
    }
    Ok(out)
}

/// Read a frame list's stamps (see [`parse_stamps`]).
pub fn read_stamps(path: &Path) -> Result<Vec<f64>, ReadError> {
    let file = path.display().to_string();
    let io = |source| ReadError::Io {
        path: path.to_path_buf(),
        source,
    };
    let len = std::fs::metadata(path).map_err(io)?.len();
    if len > MAX_BYTES {
        return Err(ReadError::Format {
            file,
            reason: format!("{len} bytes is more than a frame list can be ({MAX_BYTES} bytes)"),
        });
    }
    let bytes = std::fs::read(path).map_err(io)?;
    let text = std::str::from_utf8(&bytes).map_err(|e| {
        let line = bytes[..e.valid_up_to()]
            .iter()
            .filter(|&&b| b == b'\n')
            .count();
        ReadError::Row {
            file: file.clone(),
            line: line + 1,
            kind: RowError::NotUtf8,
        }
    })?;
    parse_stamps(text, &file)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stamps_in_file_order_comments_and_blank_lines_skipped() {
        let t = "# timestamp filename\n1.5 rgb/1.png\n\n  2.0 rgb/2.png\n4.25\n# end\n";
        assert_eq!(parse_stamps(t, "rgb.txt").unwrap(), vec![1.5, 2.0, 4.25]);
        assert_eq!(parse_stamps("", "rgb.txt").unwrap(), Vec::<f64>::new());
    }

    #[test]
    fn a_stamp_that_is_not_a_finite_number_is_refused_with_its_line() {
        for bad in ["x", "nan", "NaN", "inf", "-inf", "infinity", "1e400", "1,5"] {
            let t = format!("# header\n1.0 rgb/a.png\n{bad} rgb/b.png\n");
            let e = parse_stamps(&t, "seq/rgb.txt").unwrap_err();
            match &e {
                ReadError::Row { file, line, kind } => {
                    assert_eq!((file.as_str(), *line), ("seq/rgb.txt", 3), "{bad}");
                    assert_eq!(
                        kind,
                        &RowError::NotAFrameStamp {
                            text: bad.to_string()
                        }
                    );
                }
                other => panic!("{bad}: {other}"),
            }
            let msg = e.to_string();
            assert!(msg.starts_with("seq/rgb.txt:3: "), "{msg}");
            assert!(msg.contains("is not a timestamp"), "{msg}");
        }
    }

    #[test]
    fn read_refuses_a_missing_file_a_huge_one_and_bytes_that_are_not_text() {
        let dir = tempfile::tempdir().unwrap();
        let missing = dir.path().join("none.txt");
        assert!(matches!(
            read_stamps(&missing).unwrap_err(),
            ReadError::Io { .. }
        ));

        let huge = dir.path().join("huge.txt");
        let f = std::fs::File::create(&huge).unwrap();
        f.set_len(MAX_BYTES + 1).unwrap();
        let e = read_stamps(&huge).unwrap_err();
        assert!(matches!(e, ReadError::Format { .. }), "{e}");
        assert!(e.to_string().contains("more than a frame list"), "{e}");

        let binary = dir.path().join("bin.txt");
        std::fs::write(&binary, b"1.0 a.png\n2.0 \xff\xfe.png\n").unwrap();
        match read_stamps(&binary).unwrap_err() {
            ReadError::Row { line, kind, .. } => assert_eq!((line, kind), (2, RowError::NotUtf8)),
            other => panic!("{other}"),
        }

        let ok = dir.path().join("rgb.txt");
        std::fs::write(&ok, "1305031102.175304 rgb/1305031102.175304.png\n").unwrap();
        assert_eq!(read_stamps(&ok).unwrap(), vec![1305031102.175304]);
    }
}
