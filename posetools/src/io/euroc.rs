//! EuRoC MAV csv trajectories: `state_groundtruth_estimate0/data.csv`
//! (17 columns: `#timestamp [ns], p_RS_R_x [m], p_RS_R_y, p_RS_R_z,
//! q_RS_w [], q_RS_x, q_RS_y, q_RS_z, v_RS_R_x …, b_w_RS_S_x …, b_a_RS_S_x …`)
//! and its 8-column cousins (`leica0`-free estimate dumps, `vicon0` with a
//! quaternion): time in integer nanoseconds, quaternion in **`w x y z`** order.
//! Only the first 8 columns are used (the rest are velocities and IMU biases).
//!
//! Timestamps are parsed as integers and converted as `sec + nsec·1e-9` so that
//! the 19-digit stamps lose no more precision than an `f64` of seconds must.
//!
//! The reader is strict on purpose: a data row must contain commas and its
//! stamp must be an integer. Both TUM and EuRoC rows have 8 numbers, so a TUM
//! file read as EuRoC would otherwise parse "fine" — seconds taken for
//! nanoseconds and `x y z w` taken for `w x y z` — and give plausible but wrong
//! errors. Such rows are refused with file:line and the hint `--format tum`.

use std::fmt::Write as _;
use std::path::Path;

use nalgebra::{Quaternion, Vector3};

use super::builder::TrackBuilder;
use super::error::{ReadError, RowError};
use super::format::Format;
use super::loaded::Loaded;
use super::number::parse_f64;
use super::rows::{for_each_row_with_text, Input};
use crate::track::Track;

/// Read a EuRoC csv file.
pub fn read(path: &Path) -> Result<Loaded, ReadError> {
    parse_input(Input::File(path), &path.display().to_string())
}

/// Parse an integer nanosecond stamp into seconds. Anything else is refused:
/// a decimal stamp is what a TUM file (seconds) looks like.
fn parse_ns(tok: &str) -> Result<f64, RowError> {
    match tok.parse::<i64>() {
        Ok(ns) => {
            let sec = ns.div_euclid(1_000_000_000);
            let rem = ns.rem_euclid(1_000_000_000);
            Ok(sec as f64 + rem as f64 * 1e-9)
        }
        // Not a number at all: the ordinary "not a number" message.
        Err(_) if tok.parse::<f64>().is_err() => Err(RowError::NotANumber {
            column: 1,
            text: tok.to_string(),
        }),
        Err(_) => Err(RowError::StampNotInteger {
            text: tok.to_string(),
        }),
    }
}

/// Parse EuRoC csv text; `name` appears in error messages.
pub fn parse(text: &str, name: &str) -> Result<Loaded, ReadError> {
    parse_input(Input::Text(text), name)
}

fn parse_input(input: Input<'_>, name: &str) -> Result<Loaded, ReadError> {
    let mut b = TrackBuilder::with_capacity(input.estimate_rows(60));
    for_each_row_with_text(input, name, |line, text, f, n| {
        if !text.contains(',') {
            return Err(RowError::NotCsv);
        }
        if n != 8 && n != 17 {
            return Err(RowError::ColumnCount {
                expected: "8 or 17 (timestamp [ns], p x y z, q w x y z, ...)",
                found: n,
            });
        }
        let t = parse_ns(f[0])?;
        let mut v = [0.0f64; 8];
        for (i, slot) in v.iter_mut().enumerate().skip(1) {
            *slot = parse_f64(f[i], i + 1)?;
        }
        b.push(
            line,
            t,
            Vector3::new(v[1], v[2], v[3]),
            Quaternion::new(v[4], v[5], v[6], v[7]),
        )
    })?;
    Ok(b.finish(Format::Euroc))
}

/// Serialise as an 8-column EuRoC csv (stamps rounded to whole nanoseconds).
pub fn to_string(track: &Track) -> String {
    let mut s = String::with_capacity(track.len() * 110 + 120);
    s.push_str(
        "#timestamp [ns],p_RS_R_x [m],p_RS_R_y [m],p_RS_R_z [m],q_RS_w [],q_RS_x [],q_RS_y [],q_RS_z []\n",
    );
    for i in 0..track.len() {
        let t = track.stamps[i];
        let sec = t.floor();
        let ns = (sec as i64) * 1_000_000_000 + ((t - sec) * 1e9).round() as i64;
        let p = &track.positions[i];
        let q = track.orientations[i].quaternion();
        let _ = writeln!(
            s,
            "{ns},{},{},{},{},{},{},{}",
            p.x, p.y, p.z, q.w, q.i, q.j, q.k
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_17_and_8_columns_with_wxyz() {
        let text = "#timestamp [ns],p_RS_R_x [m],p_RS_R_y [m],p_RS_R_z [m],q_RS_w [],q_RS_x [],q_RS_y [],q_RS_z [],v_RS_R_x [m s^-1],v_RS_R_y [m s^-1],v_RS_R_z [m s^-1],b_w_RS_S_x [rad s^-1],b_w_RS_S_y [rad s^-1],b_w_RS_S_z [rad s^-1],b_a_RS_S_x [m s^-2],b_a_RS_S_y [m s^-2],b_a_RS_S_z [m s^-2]\n\
1403636579758555392,4.688319,-1.786938,0.783338,0.534108,-0.153029,-0.827383,-0.082152,-0.027876,0.033207,0.800006,-0.003172,0.021267,0.078502,-0.025266,0.136696,0.075593\n\
1403636579763555584,4.688177,-1.786770,0.787350,0.534640,-0.152990,-0.826976,-0.082863,-0.029272,0.033992,0.804771,-0.003172,0.021267,0.078502,-0.025266,0.136696,0.075593\n";
        let l = parse(text, "data.csv").expect("valid");
        assert_eq!(l.track.len(), 2);
        assert!((l.track.stamps[0] - 1_403_636_579.758_555_4).abs() < 1e-6);
        assert!((l.track.stamps[1] - l.track.stamps[0] - 0.005000192).abs() < 1e-6);
        let q = l.track.orientations[0].quaternion();
        assert!((q.w - 0.534108).abs() < 1e-5 && (q.k + 0.082152).abs() < 1e-5);
        let back = parse(&to_string(&l.track), "b").expect("round trip");
        assert!((back.track.stamps[1] - l.track.stamps[1]).abs() < 1e-6);
        assert!(back.track.orientations[1].angle_to(&l.track.orientations[1]) < 1e-12);
        let e = parse("1403636579758555392,1,2\n", "d.csv")
            .expect_err("short")
            .to_string();
        assert!(e.contains("d.csv:1: found 3 columns, expected 8 or 17"));
    }

    /// A TUM file read with `--format euroc` would otherwise give "matched 788
    /// of 788" and a wrong rmse (seconds read as ns, `x y z w` as `w x y z`).
    #[test]
    fn refuses_space_separated_rows_naming_file_line_and_the_fix() {
        let e = parse(
            "#timestamp [ns],p x,p y,p z,q w,q x,q y,q z\n\
             1403636579758555392,0,0,0,1,0,0,0\n\
             1403636579763555584 0 0 0 1 0 0 0\n",
            "est.csv",
        )
        .expect_err("space-separated row")
        .to_string();
        assert!(e.starts_with("est.csv:3: no comma in this row"), "{e}");
        assert!(e.contains("use --format tum"), "{e}");
        // Tab-separated is not a csv either.
        let e = parse("1403636579758555392\t0\t0\t0\t1\t0\t0\t0\n", "t.csv")
            .expect_err("tabs")
            .to_string();
        assert!(e.starts_with("t.csv:1: no comma"), "{e}");
    }

    #[test]
    fn refuses_a_stamp_that_is_not_an_integer_number_of_nanoseconds() {
        let e = parse(
            "1403636579758555392,0,0,0,1,0,0,0\n1305031102.175304,1.34,0.62,1.65,0.65,0.61,-0.29,-0.32\n",
            "gt.csv",
        )
        .expect_err("decimal stamp")
        .to_string();
        assert!(
            e.starts_with("gt.csv:2: timestamp \"1305031102.175304\" is not an integer"),
            "{e}"
        );
        assert!(e.contains("use --format tum"), "{e}");
        // Exponent notation is a float too; garbage stays "not a number".
        assert!(parse("1.4e18,0,0,0,1,0,0,0\n", "x")
            .expect_err("float")
            .to_string()
            .contains("not an integer"));
        assert!(parse("abc,0,0,0,1,0,0,0\n", "x")
            .expect_err("text")
            .to_string()
            .contains("x:1: column 1: \"abc\" is not a number"));
    }

    /// The real TUM fixture: refused at its first data row, by either rule.
    #[test]
    fn refuses_the_tum_fixture() {
        let p = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../shared/data/tum_fr1_xyz/rgbdslam_drift.txt");
        let e = read(&p).expect_err("TUM is not EuRoC").to_string();
        assert!(e.contains("rgbdslam_drift.txt:"), "{e}");
        assert!(e.contains("use --format tum"), "{e}");
    }
}
