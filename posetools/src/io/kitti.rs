//! KITTI odometry pose format: one pose per line, the first three rows of the
//! 4×4 camera-to-world matrix, row-major:
//! `r11 r12 r13 tx r21 r22 r23 ty r31 r32 r33 tz`. The file has no time; the
//! KITTI devkit indexes poses by frame. We take times from an optional
//! `times.txt` (one number of seconds per line, as in the odometry dataset) and
//! otherwise use the frame index (t = 0, 1, 2, …), as evo does for KITTI files.
//!
//! Rotation blocks are printed with ~9 digits and are not exactly orthonormal;
//! we project each onto SO(3) (nearest rotation) before converting it to a
//! quaternion.

use std::fmt::Write as _;
use std::path::Path;

use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};

use super::builder::TrackBuilder;
use super::error::{ReadError, RowError};
use super::format::Format;
use super::loaded::Loaded;
use super::number::parse_f64;
use super::rows::{for_each_numeric_row, for_each_row, Input};
use crate::track::Track;

/// Read a KITTI poses file; time is the frame index.
pub fn read(path: &Path) -> Result<Loaded, ReadError> {
    parse_input(Input::File(path), &path.display().to_string(), None)
}

/// Read a KITTI poses file with its `times.txt` (seconds, one per line).
pub fn read_with_times(path: &Path, times: &Path) -> Result<Loaded, ReadError> {
    let tname = times.display().to_string();
    let mut stamps = Vec::new();
    for_each_row(Input::File(times), &tname, |_, f, n| {
        if n != 1 {
            return Err(RowError::ColumnCount {
                expected: "1 (seconds)",
                found: n,
            });
        }
        stamps.push(parse_f64(f[0], 1)?);
        Ok(())
    })?;
    parse_input(
        Input::File(path),
        &path.display().to_string(),
        Some(&stamps),
    )
}

/// Parse KITTI text; `stamps` gives one time per row (else the frame index).
pub fn parse(text: &str, name: &str, stamps: Option<&[f64]>) -> Result<Loaded, ReadError> {
    parse_input(Input::Text(text), name, stamps)
}

fn parse_input(input: Input<'_>, name: &str, stamps: Option<&[f64]>) -> Result<Loaded, ReadError> {
    let mut b = TrackBuilder::with_capacity(input.estimate_rows(80));
    let mut row = 0usize;
    let mut last_line = 0usize;
    for_each_numeric_row::<12, _>(input, name, "12 (3x4 row-major pose)", |line, v| {
        last_line = line;
        // A rotation's entries are at most 1 in magnitude (printed with ~9 digits: allow
        // rounding). Far larger ones make nalgebra's projection below loop forever (fuzzing).
        for i in [0, 1, 2, 4, 5, 6, 8, 9, 10] {
            if v[i].abs() > 1.5 {
                return Err(RowError::NotARotation {
                    column: i + 1,
                    value: v[i],
                });
            }
        }
        let m = Matrix3::new(v[0], v[1], v[2], v[4], v[5], v[6], v[8], v[9], v[10]);
        let rot = Rotation3::from_matrix_eps(&m, 1e-15, 100, Rotation3::identity());
        let q = UnitQuaternion::from_rotation_matrix(&rot);
        let t = match stamps {
            Some(s) => match s.get(row) {
                Some(&t) => t,
                None => {
                    return Err(RowError::TimesMismatch {
                        times: s.len(),
                        poses: row + 1,
                    })
                }
            },
            None => row as f64,
        };
        row += 1;
        b.push(line, t, Vector3::new(v[3], v[7], v[11]), *q.quaternion())
    })?;
    if let Some(s) = stamps {
        if s.len() != row {
            return Err(ReadError::Row {
                file: name.to_string(),
                line: last_line,
                kind: RowError::TimesMismatch {
                    times: s.len(),
                    poses: row,
                },
            });
        }
    }
    Ok(b.finish(Format::Kitti))
}

/// Serialise as KITTI poses (times are dropped: write them separately with
/// [`times_to_string`] if needed).
pub fn to_string(track: &Track) -> String {
    let mut s = String::with_capacity(track.len() * 160);
    for i in 0..track.len() {
        let r = track.orientations[i].to_rotation_matrix();
        let m = r.matrix();
        let p = &track.positions[i];
        let _ = writeln!(
            s,
            "{} {} {} {} {} {} {} {} {} {} {} {}",
            m[(0, 0)],
            m[(0, 1)],
            m[(0, 2)],
            p.x,
            m[(1, 0)],
            m[(1, 1)],
            m[(1, 2)],
            p.y,
            m[(2, 0)],
            m[(2, 1)],
            m[(2, 2)],
            p.z
        );
    }
    s
}

/// A `times.txt` for a track (one timestamp per line).
pub fn times_to_string(track: &Track) -> String {
    let mut s = String::with_capacity(track.len() * 20);
    for t in &track.stamps {
        let _ = writeln!(s, "{t}");
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A rotation entry of 3.3e59 (a case of the `trajectory_kitti` fuzz
    /// target) would make the projection onto SO(3) loop forever: it is a row
    /// error naming the column.
    #[test]
    fn a_huge_rotation_entry_is_an_error_not_a_hang() {
        let text = format!("1 0 0 0 0 1 0 0 0 {} 1 0\n", "3".repeat(60));
        let e = parse(&text, "poses.txt", None).expect_err("refused");
        let msg = e.to_string();
        assert!(
            msg.contains("column 10") && msg.contains("rotation"),
            "{msg}"
        );
        // Rounded entries just above 1 are still read.
        parse("1.0000001 0 0 0 0 1 0 0 0 0 1 0\n", "ok.txt", None).expect("read");
    }

    #[test]
    fn reads_the_shared_kitti_poses_against_its_tum_conversion() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shared/data/kitti07_first160");
        let k = read_with_times(
            &dir.join("raw/07_gt_poses_full.txt"),
            &dir.join("raw/times.txt"),
        )
        .expect("kitti parses");
        let t = crate::io::tum::read(&dir.join("groundtruth_full_seq07.txt")).expect("tum parses");
        assert_eq!(k.track.len(), 1101);
        assert_eq!(k.track.len(), t.track.len());
        for i in [0, 1, 500, 1100] {
            assert!((k.track.stamps[i] - t.track.stamps[i]).abs() < 1e-6);
            assert!((k.track.positions[i] - t.track.positions[i]).norm() < 1e-6);
            assert!(k.track.orientations[i].angle_to(&t.track.orientations[i]) < 1e-5);
        }
    }

    #[test]
    fn frame_index_time_and_round_trip() {
        let text = "1 0 0 1 0 1 0 2 0 0 1 3\n0 -1 0 4 1 0 0 5 0 0 1 6\n";
        let l = parse(text, "m", None).expect("valid");
        assert_eq!(l.track.stamps, vec![0.0, 1.0]);
        assert!((l.track.orientations[1].angle() - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        let back = parse(&to_string(&l.track), "b", None).expect("valid");
        assert!((back.track.positions[1] - l.track.positions[1]).norm() < 1e-15);
        assert!(back.track.orientations[1].angle_to(&l.track.orientations[1]) < 1e-12);
        let e = parse("1 0 0 1\n", "k.txt", None)
            .expect_err("short row")
            .to_string();
        assert!(e.contains("k.txt:1: found 4 columns, expected 12"));
        let e = parse(text, "k.txt", Some(&[0.0]))
            .expect_err("times")
            .to_string();
        assert!(e.contains("times file has 1 entries"));
    }
}
