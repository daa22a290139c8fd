//! TUM RGB-D trajectory format: one pose per line,
//! `timestamp tx ty tz qx qy qz qw` (seconds, metres, Hamilton quaternion with
//! the scalar last), separated by spaces, commas or tabs; `#` starts a comment
//! line. This is what the TUM benchmark scripts, evo (`evo_ape tum`) and our
//! runners (`poses.txt`) use.

use std::fmt::Write as _;
use std::path::Path;

use nalgebra::{Quaternion, Vector3};

use super::builder::TrackBuilder;
use super::error::ReadError;
use super::format::Format;
use super::loaded::Loaded;
use super::rows::{for_each_numeric_row, Input};
use crate::track::Track;

/// Read a TUM file.
pub fn read(path: &Path) -> Result<Loaded, ReadError> {
    parse_input(Input::File(path), &path.display().to_string())
}

/// Parse TUM text; `name` appears in error messages (`name:line: reason`).
pub fn parse(text: &str, name: &str) -> Result<Loaded, ReadError> {
    parse_input(Input::Text(text), name)
}

fn parse_input(input: Input<'_>, name: &str) -> Result<Loaded, ReadError> {
    let mut b = TrackBuilder::with_capacity(input.estimate_rows(40));
    for_each_numeric_row::<8, _>(
        input,
        name,
        "8 (timestamp tx ty tz qx qy qz qw)",
        |line, v| {
            b.push(
                line,
                v[0],
                Vector3::new(v[1], v[2], v[3]),
                // nalgebra's Quaternion::new takes (w, i, j, k).
                Quaternion::new(v[7], v[4], v[5], v[6]),
            )
        },
    )?;
    Ok(b.finish(Format::Tum))
}

/// Serialise as TUM text. Numbers use Rust's shortest round-trip form, so
/// reading the output back gives bit-identical stamps and positions (the
/// quaternion is re-normalised on reading: equal to the last bit or two).
pub fn to_string(track: &Track) -> String {
    let mut s = String::with_capacity(track.len() * 96 + 40);
    s.push_str("# timestamp tx ty tz qx qy qz qw\n");
    for i in 0..track.len() {
        let p = &track.positions[i];
        let q = track.orientations[i].quaternion();
        let _ = writeln!(
            s,
            "{} {} {} {} {} {} {} {}",
            track.stamps[i], p.x, p.y, p.z, q.i, q.j, q.k, q.w
        );
    }
    s
}

/// Serialise as TUM text with fixed decimals (`stamp_digits` for the stamps,
/// `digits` for positions and quaternions), as SLAM systems usually write it.
pub fn to_string_fixed(track: &Track, stamp_digits: usize, digits: usize) -> String {
    let mut s = String::with_capacity(track.len() * (16 + 8 * (digits + 4)));
    for i in 0..track.len() {
        let p = &track.positions[i];
        let q = track.orientations[i].quaternion();
        let _ = writeln!(
            s,
            "{:.sd$} {:.d$} {:.d$} {:.d$} {:.d$} {:.d$} {:.d$} {:.d$}",
            track.stamps[i],
            p.x,
            p.y,
            p.z,
            q.i,
            q.j,
            q.k,
            q.w,
            sd = stamp_digits,
            d = digits
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::loaded::Warning;

    #[test]
    fn parses_separators_and_comments() {
        let t = "# header\n\n1.0 1 2 3 0 0 0 1\n2.0,4,5,6,0,0,0,1\n3.0\t7\t8\t9\t0\t0\t0\t1\r\n";
        let l = parse(t, "mem").expect("valid");
        assert_eq!(l.track.len(), 3);
        assert_eq!(l.track.positions[2], Vector3::new(7.0, 8.0, 9.0));
        assert!(l.warnings.is_empty());
    }

    #[test]
    fn errors_name_line_and_reason() {
        let err = |t: &str| parse(t, "f.txt").expect_err("must fail").to_string();
        assert!(err("1 2 3\n").contains("f.txt:1: found 3 columns, expected 8"));
        assert!(err("1 0 0 0 0 0 0 1\n2 x 0 0 0 0 0 1\n").contains("f.txt:2: column 2"));
        assert!(err("1 nan 0 0 0 0 0 1\n").contains("not finite"));
        assert!(err("1 0 0 0 0 0 0 inf\n").contains("not finite"));
        assert!(err("1 0 0 0 0 0 0 0\n").contains("zero-norm quaternion"));
        assert!(err("2 0 0 0 0 0 0 1\n1 0 0 0 0 0 0 1\n").contains("f.txt:2: timestamp 1"));
    }

    #[test]
    fn warns_non_unit_and_duplicates() {
        let l = parse("1 0 0 0 0 0 0 2\n1 0 0 0 0 0 0 1\n", "m").expect("valid");
        assert_eq!(l.track.len(), 2);
        assert!((l.track.orientations[0].quaternion().w - 1.0).abs() < 1e-15);
        assert!(matches!(
            l.warnings[0],
            Warning::NonUnitQuaternions {
                count: 1,
                first_line: 1,
                ..
            }
        ));
        assert!(matches!(
            l.warnings[1],
            Warning::DuplicateTimestamps {
                count: 1,
                first_line: 2,
                ..
            }
        ));
    }

    #[test]
    fn write_read_round_trip_is_exact() {
        let text = "1305031102.175304 1.3405 0.6266 1.6575 0.6574 0.6126 -0.2949 -0.3248\n";
        let a = parse(text, "a").expect("valid").track;
        let b = parse(&to_string(&a), "b").expect("valid").track;
        assert_eq!(a.stamps, b.stamps);
        assert_eq!(a.positions, b.positions);
        assert!(a.orientations[0].angle_to(&b.orientations[0]) < 1e-15);
    }

    #[test]
    fn reads_the_shared_fixture() {
        let p = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../shared/data/tum_fr1_xyz/groundtruth.txt");
        let l = read(&p).expect("fixture parses");
        assert_eq!(l.track.len(), 3000);
    }
}
