//! The file helpers the adapters share: finding the native root, reading
//! whitespace tables and pose rows with located errors, writing the canonical
//! frame lists and ground truth, copying trees, and the conversions (time,
//! rotation, frame rate) every layout needs.

use std::io::Read;
use std::path::{Path, PathBuf};

use super::input::{io_err, AdaptError};

/// The shallowest directory under `root` (depth ≤ `max_depth`) for which
/// `pred(dir)` holds, in sorted order.
pub(crate) fn find_dir(
    root: &Path,
    max_depth: usize,
    pred: &dyn Fn(&Path) -> bool,
) -> Option<PathBuf> {
    let mut level = vec![root.to_path_buf()];
    for _ in 0..=max_depth {
        let mut next = Vec::new();
        for d in &level {
            if pred(d) {
                return Some(d.clone());
            }
            if let Ok(rd) = std::fs::read_dir(d) {
                let mut subs: Vec<PathBuf> = rd
                    .filter_map(Result::ok)
                    .filter(|e| e.file_type().map(|t| t.is_dir()).unwrap_or(false))
                    .map(|e| e.path())
                    .collect();
                subs.sort();
                next.extend(subs);
            }
        }
        level = next;
    }
    None
}

/// Width and height from a PNG's IHDR chunk (bytes 16..24).
pub(crate) fn png_size(path: &Path) -> Result<(u32, u32), AdaptError> {
    let mut head = [0u8; 24];
    let mut f = std::fs::File::open(path).map_err(io_err(path))?;
    f.read_exact(&mut head).map_err(io_err(path))?;
    if &head[..8] != b"\x89PNG\r\n\x1a\n" || &head[12..16] != b"IHDR" {
        return Err(AdaptError::Format {
            file: path.to_path_buf(),
            line: 0,
            message: "not a PNG file".into(),
        });
    }
    let w = u32::from_be_bytes([head[16], head[17], head[18], head[19]]);
    let h = u32::from_be_bytes([head[20], head[21], head[22], head[23]]);
    Ok((w, h))
}

/// PNG colour type (byte 25): 0 = grey, 4 = grey + alpha.
pub(crate) fn png_is_gray(path: &Path) -> bool {
    let mut head = [0u8; 26];
    std::fs::File::open(path)
        .and_then(|mut f| f.read_exact(&mut head))
        .map(|_| head[25] == 0 || head[25] == 4)
        .unwrap_or(false)
}

/// Data rows of a text file: `#` lines and blank lines skipped, split on
/// whitespace and commas; each with its 1-based line number.
pub(crate) fn read_rows(path: &Path) -> Result<Vec<(usize, Vec<String>)>, AdaptError> {
    let text = std::fs::read_to_string(path).map_err(io_err(path))?;
    Ok(text
        .lines()
        .enumerate()
        .filter(|(_, l)| {
            let t = l.trim();
            !t.is_empty() && !t.starts_with('#')
        })
        .map(|(i, l)| {
            (
                i + 1,
                l.split(|c: char| c.is_whitespace() || c == ',')
                    .filter(|s| !s.is_empty())
                    .map(str::to_string)
                    .collect(),
            )
        })
        .collect())
}

pub(crate) fn parse_f64(file: &Path, line: usize, s: &str, what: &str) -> Result<f64, AdaptError> {
    s.parse::<f64>()
        .ok()
        .filter(|v| v.is_finite())
        .ok_or_else(|| AdaptError::Format {
            file: file.to_path_buf(),
            line,
            message: format!("{what}: `{s}` is not a number"),
        })
}

/// A pose file of one line per frame, `N` numbers per line (KITTI 3x4,
/// Replica 4x4, TartanAir `tx … qw`): checks that it has `frames` rows
/// (`"{rows} poses but {frames_desc}"`), then calls `f(line, frame index,
/// numbers)` row by row, each row checked to hold exactly `N` numbers
/// (`"expected N numbers {layout}, found k"`) that parse as finite (`what`).
pub(crate) fn for_each_pose_row<const N: usize>(
    path: &Path,
    frames: usize,
    frames_desc: &str,
    layout: &str,
    what: &str,
    mut f: impl FnMut(usize, usize, &[f64; N]) -> Result<(), AdaptError>,
) -> Result<(), AdaptError> {
    let rows = read_rows(path)?;
    if rows.len() != frames {
        return Err(AdaptError::Format {
            file: path.to_path_buf(),
            line: 0,
            message: format!("{} poses but {frames_desc}", rows.len()),
        });
    }
    for (i, (line, cols)) in rows.iter().enumerate() {
        if cols.len() != N {
            return Err(AdaptError::Format {
                file: path.to_path_buf(),
                line: *line,
                message: format!("expected {N} numbers {layout}, found {}", cols.len()),
            });
        }
        let mut v = [0.0; N];
        for (k, slot) in v.iter_mut().enumerate() {
            *slot = parse_f64(path, *line, &cols[k], what)?;
        }
        f(*line, i, &v)?;
    }
    Ok(())
}

/// A frame list entry: time in seconds (kept as text when it came as text) and relative path.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Frame {
    pub t: f64,
    pub t_text: String,
    pub path: String,
}

/// Read a TUM-style "timestamp path" list and check every file exists under `base`.
pub(crate) fn read_frame_list(path: &Path, base: &Path) -> Result<Vec<Frame>, AdaptError> {
    let mut frames = Vec::new();
    for (line, cols) in read_rows(path)? {
        if cols.len() < 2 {
            return Err(AdaptError::Format {
                file: path.to_path_buf(),
                line,
                message: "expected `timestamp path`".into(),
            });
        }
        let t = parse_f64(path, line, &cols[0], "timestamp")?;
        let rel = &cols[1];
        if crate::archive::clean_rel(rel).is_none() {
            return Err(AdaptError::Format {
                file: path.to_path_buf(),
                line,
                message: format!("path `{rel}` leaves the sequence folder"),
            });
        }
        if !base.join(rel).is_file() {
            return Err(AdaptError::Format {
                file: path.to_path_buf(),
                line,
                message: format!("image `{rel}` is listed but missing"),
            });
        }
        frames.push(Frame {
            t,
            t_text: cols[0].clone(),
            path: rel.clone(),
        });
    }
    Ok(frames)
}

/// Write a frame list, sorted by time, no header.
pub(crate) fn write_frame_list(path: &Path, frames: &mut [Frame]) -> Result<(), AdaptError> {
    frames.sort_by(|a, b| a.t.total_cmp(&b.t));
    let mut s = String::with_capacity(frames.len() * 32);
    for f in frames.iter() {
        s.push_str(&f.t_text);
        s.push(' ');
        s.push_str(&f.path);
        s.push('\n');
    }
    crate::fsutil::write_atomic(path, s.as_bytes()).map_err(io_err(path))
}

/// One ground-truth pose: t, position, quaternion x y z w.
pub(crate) type GtRow = (String, [f64; 7]);

/// Write TUM ground truth, sorted by time, no header.
pub(crate) fn write_groundtruth(path: &Path, rows: &mut [GtRow]) -> Result<(), AdaptError> {
    rows.sort_by(|a, b| {
        let ta: f64 = a.0.parse().unwrap_or(0.0);
        let tb: f64 = b.0.parse().unwrap_or(0.0);
        ta.total_cmp(&tb)
    });
    let mut s = String::with_capacity(rows.len() * 80);
    for (t, p) in rows.iter() {
        s.push_str(t);
        for v in p {
            s.push_str(&format!(" {v:.9}"));
        }
        s.push('\n');
    }
    crate::fsutil::write_atomic(path, s.as_bytes()).map_err(io_err(path))
}

/// Read TUM ground truth (`t tx ty tz qx qy qz qw`), keeping the timestamp text.
pub(crate) fn read_tum_groundtruth(path: &Path) -> Result<Vec<GtRow>, AdaptError> {
    let mut out = Vec::new();
    for (line, cols) in read_rows(path)? {
        if cols.len() != 8 {
            return Err(AdaptError::Format {
                file: path.to_path_buf(),
                line,
                message: format!(
                    "expected 8 columns `timestamp tx ty tz qx qy qz qw`, found {}",
                    cols.len()
                ),
            });
        }
        let mut p = [0.0; 7];
        for (k, v) in p.iter_mut().enumerate() {
            *v = parse_f64(path, line, &cols[k + 1], "pose value")?;
        }
        parse_f64(path, line, &cols[0], "timestamp")?;
        out.push((cols[0].clone(), p));
    }
    Ok(out)
}

/// Move (rename) a directory from the extracted tree into the output.
pub(crate) fn move_dir(src: &Path, dst: &Path) -> Result<(), AdaptError> {
    std::fs::rename(src, dst).map_err(io_err(src))
}

/// Copy a file or a tree.
pub(crate) fn copy_tree(src: &Path, dst: &Path) -> Result<(), AdaptError> {
    let meta = std::fs::metadata(src).map_err(io_err(src))?;
    if meta.is_dir() {
        std::fs::create_dir_all(dst).map_err(io_err(dst))?;
        let mut entries: Vec<_> = std::fs::read_dir(src)
            .map_err(io_err(src))?
            .filter_map(Result::ok)
            .collect();
        entries.sort_by_key(|e| e.file_name());
        for e in entries {
            copy_tree(&e.path(), &dst.join(e.file_name()))?;
        }
        Ok(())
    } else {
        // A copy, not a hard link: a write into the sequence must never reach
        // the source (shared fixtures are read-only by contract, not by inode).
        std::fs::copy(src, dst).map_err(io_err(src))?;
        Ok(())
    }
}

/// Frame rate from timestamps: 1 / median spacing.
pub(crate) fn fps_of(times: &[f64]) -> f64 {
    let mut d: Vec<f64> = times
        .windows(2)
        .map(|w| w[1] - w[0])
        .filter(|d| *d > 0.0)
        .collect();
    if d.is_empty() {
        return 0.0;
    }
    d.sort_by(f64::total_cmp);
    let m = d[d.len() / 2];
    (1.0 / m * 1000.0).round() / 1000.0
}

pub(crate) fn duration_of(frames: &[Frame]) -> f64 {
    match (frames.first(), frames.last()) {
        (Some(a), Some(b)) => b.t - a.t,
        _ => 0.0,
    }
}

/// Seconds as text from integer nanoseconds, exactly (EuRoC): 1403636579763555584 → 1403636579.763555584.
pub(crate) fn ns_to_s_text(ns: u64) -> String {
    format!("{}.{:09}", ns / 1_000_000_000, ns % 1_000_000_000)
}

/// Unit quaternion (x y z w) of a rotation matrix (row-major 3×3), via nalgebra.
pub(crate) fn quat_from_rot(r: [[f64; 3]; 3]) -> [f64; 4] {
    let m = nalgebra::Matrix3::new(
        r[0][0], r[0][1], r[0][2], r[1][0], r[1][1], r[1][2], r[2][0], r[2][1], r[2][2],
    );
    let rot = nalgebra::Rotation3::from_matrix(&m);
    let q = nalgebra::UnitQuaternion::from_rotation_matrix(&rot);
    // Same sign convention as the TUM tools' outputs do not fix one; keep w ≥ 0 for stable diffs.
    let s = if q.w < 0.0 { -1.0 } else { 1.0 };
    [s * q.i, s * q.j, s * q.k, s * q.w]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nanoseconds_convert_exactly() {
        assert_eq!(ns_to_s_text(1403636579763555584), "1403636579.763555584");
        assert_eq!(ns_to_s_text(5), "0.000000005");
    }

    #[test]
    fn quaternion_of_a_z_rotation() {
        let a = 0.3f64;
        let q = quat_from_rot([
            [a.cos(), -a.sin(), 0.0],
            [a.sin(), a.cos(), 0.0],
            [0.0, 0.0, 1.0],
        ]);
        assert!((q[2] - (a / 2.0).sin()).abs() < 1e-12 && (q[3] - (a / 2.0).cos()).abs() < 1e-12);
    }

    #[test]
    fn fps_from_median_spacing() {
        assert_eq!(fps_of(&[0.0, 0.05, 0.1, 0.15, 0.5]), 20.0);
    }
}
