//! End-to-end tests: analysis (drive the real `evalctl` binary).
//!
//! A few rows of the fr1/xyz fixture's reference table (evo 1.38.1 and the
//! TUM scripts) through `evalctl ape|rpe --json`; the full table is covered by
//! posetools' unit tests (`metrics::reference_tests`).

use crate::support::bin::{evalctl_in, outcome};
use crate::support::shared;

use std::path::{Path, PathBuf};

/// The real TUM fr1/xyz fixture: ground truth, estimates and evo's reference table.
fn data() -> PathBuf {
    shared::data_file("tum_fr1_xyz")
}

/// `evalctl ARGS` run in the fixture's folder (so its files go by their names).
fn in_fixture(args: &[&str]) -> (bool, String, String) {
    outcome(evalctl_in(&data()).args(args))
}

fn json(args: &[&str]) -> serde_json::Value {
    let (ok, out, err) = in_fixture(args);
    assert!(ok, "evalctl {args:?} failed: {err}");
    serde_json::from_str(out.trim()).unwrap_or_else(|e| panic!("bad JSON {e}: {out}"))
}

fn close(v: &serde_json::Value, key: &str, want: f64) {
    let got = v[key].as_f64().unwrap_or_else(|| panic!("no {key} in {v}"));
    assert!(
        (got - want).abs() <= 1e-6 * want.abs(),
        "{key}: {got} vs reference {want}"
    );
}

#[test]
fn ape_sim3_matches_evo_including_the_alignment() {
    // ape_fr1drift_sim3: evo_ape tum groundtruth.txt rgbdslam_drift.txt -as
    let v = json(&[
        "ape",
        "groundtruth.txt",
        "rgbdslam_drift.txt",
        "--align",
        "sim3",
        "--json",
    ]);
    assert_eq!(v["n"], 785);
    assert_eq!(v["matched"], 785);
    close(&v, "rmse", 0.0133894162);
    close(&v, "mean", 0.0119869077);
    close(&v, "median", 0.0111337364);
    close(&v, "std", 0.00596577806);
    close(&v, "min", 0.000733196539);
    close(&v, "max", 0.034846486);
    close(&v, "sse", 0.140732025);
    let a = &v["alignment"];
    assert!((a["scale"].as_f64().expect("scale") - 1.00800134133).abs() < 1e-9);
    let t: Vec<f64> = a["translation"]
        .as_array()
        .expect("t")
        .iter()
        .map(|x| x.as_f64().expect("num"))
        .collect();
    for (got, want) in t.iter().zip([1.190106644, -0.394591524, -0.320449042]) {
        assert!((got - want).abs() < 2e-9, "t {got} vs {want}");
    }
    let r00 = a["rotation"][0][0].as_f64().expect("R");
    assert!((r00 - 0.791094295).abs() < 2e-9);
    let r21 = a["rotation"][2][1].as_f64().expect("R");
    assert!((r21 + 0.085960850).abs() < 2e-9);
}

#[test]
fn ape_options_offset_interpolation_and_tum_one_to_one() {
    // ape_fr1drift_se3_toffset-0.05_tmaxdiff0.02
    let v = json(&[
        "ape",
        "groundtruth.txt",
        "rgbdslam_drift.txt",
        "--align",
        "se3",
        "--offset",
        "-0.05",
        "--max-diff",
        "0.02",
        "--json",
    ]);
    assert_eq!(v["n"], 786);
    close(&v, "rmse", 0.0224883377);
    // ape_fr1drift_se3_interp
    let v = json(&[
        "ape",
        "groundtruth.txt",
        "rgbdslam_drift.txt",
        "--align",
        "se3",
        "--sync",
        "interpolate",
        "--json",
    ]);
    assert_eq!(v["n"], 785);
    close(&v, "rmse", 0.0134669893);
    close(&v, "max", 0.0352149674);
    // ape_fr1drift_se3_interp_tmaxdiff0.02: the ground truth has a 0.1101 s gap
    // at 1305031108.8357; evo interpolates across it, we do not by default
    // (--max-gap 4 × 0.01 s), so the row needs --max-gap ≥ 0.111 (D1).
    let row = |gap: Option<&str>| {
        let mut args = vec![
            "ape",
            "groundtruth.txt",
            "rgbdslam_drift.txt",
            "--align",
            "se3",
            "--sync",
            "interpolate",
            "--max-diff",
            "0.02",
            "--json",
        ];
        if let Some(g) = gap {
            args.extend_from_slice(&["--max-gap", g]);
        }
        json(&args)
    };
    for gap in ["0.111", "1"] {
        let v = row(Some(gap));
        assert_eq!(v["n"], 786, "--max-gap {gap}");
        close(&v, "rmse", 0.0134701747);
        close(&v, "max", 0.0351844362);
    }
    assert_eq!(row(None)["n"], 785);
    assert_eq!(row(Some("0.11"))["n"], 785);
    // ate_fr1drift_default: evaluate_ate.py (one-to-one, max_difference 0.02)
    let v = json(&[
        "ape",
        "groundtruth.txt",
        "rgbdslam.txt",
        "--align",
        "se3",
        "--sync",
        "one-to-one",
        "--max-diff",
        "0.02",
        "--json",
    ]);
    assert_eq!(v["n"], 786);
    close(&v, "rmse", 0.0134734678);
    // ape_fr1drift_none_r_angle_deg
    let v = json(&[
        "ape",
        "groundtruth.txt",
        "rgbdslam_drift.txt",
        "--relation",
        "angle-deg",
        "--json",
    ]);
    close(&v, "rmse", 36.1778971);
    close(&v, "median", 36.1672687);
}

#[test]
fn rpe_rows_through_the_binary() {
    // rpe_fr1drift_d10d_allpairs
    let v = json(&[
        "rpe",
        "groundtruth.txt",
        "rgbdslam_drift.txt",
        "--delta",
        "10",
        "--delta-unit",
        "deg",
        "--all-pairs",
        "--json",
    ]);
    assert_eq!(v["n"], 37550);
    close(&v, "rmse", 0.0214602086);
    close(&v, "sse", 17.2932977);
    // rpe_fr1drift_d10d, with evo's spelling `d` of the unit (D6).
    let v = json(&[
        "rpe",
        "groundtruth.txt",
        "rgbdslam_drift.txt",
        "--delta",
        "10",
        "--delta-unit",
        "d",
        "--json",
    ]);
    assert_eq!(v["n"], 44);
    assert_eq!(v["delta_unit"], "degrees", "{v}");
    close(&v, "rmse", 0.0179000205);
    // rpe_fr1drift_d1f: --delta 1 --delta-unit f are the defaults.
    let v = json(&["rpe", "groundtruth.txt", "rgbdslam_drift.txt", "--json"]);
    assert_eq!(v["n"], 784);
    assert_eq!(v["delta"], 1.0);
    close(&v, "rmse", 0.00576437883);
    // rpe_fr1drift_d1m_pairsfromref
    let v = json(&[
        "rpe",
        "groundtruth.txt",
        "rgbdslam_drift.txt",
        "--delta",
        "1",
        "--delta-unit",
        "m",
        "--pairs-from-reference",
        "--json",
    ]);
    assert_eq!(v["n"], 7);
    close(&v, "rmse", 0.0250159201);
    // rpe_fr1drift_fixed_10deg: evaluate_rpe.py --fixed_delta --delta 10 --delta_unit deg
    let v = json(&[
        "rpe",
        "groundtruth.txt",
        "rgbdslam_drift.txt",
        "--tum-fixed-delta",
        "--delta",
        "10",
        "--delta-unit",
        "deg",
        "--json",
    ]);
    assert_eq!(v["n"], 727);
    close(&v, "rmse", 0.0172072755);
    // The rotation error is in radians in JSON and says so (D8); the table
    // prints the same value in degrees.
    assert_eq!(v["rotation"]["unit"], "rad", "{v}");
    assert_eq!(v["unit"], "m", "{v}");
    let rot = v["rotation"]["rmse"].as_f64().expect("rot").to_degrees();
    assert!((rot - 0.824441961).abs() < 1e-6 * 0.82);
    let (ok, table, err) = in_fixture(&[
        "rpe",
        "groundtruth.txt",
        "rgbdslam_drift.txt",
        "--tum-fixed-delta",
        "--delta",
        "10",
        "--delta-unit",
        "deg",
    ]);
    assert!(ok, "{err}");
    assert!(
        table.contains("rotation error (deg): rmse 0.82444"),
        "{table}"
    );
}

#[test]
fn save_registered_writes_the_aligned_estimate_and_table_output_reads() {
    let dir = tempfile::tempdir().expect("tempdir");
    let out = dir.path().join("registered.txt");
    let out_s = out.to_str().expect("utf-8 path");
    let (ok, table, err) = in_fixture(&[
        "ape",
        "groundtruth.txt",
        "rgbdslam_drift.txt",
        "--align",
        "se3",
        "--save-registered",
        out_s,
    ]);
    assert!(ok, "{err}");
    assert!(
        table.contains("rmse") && table.contains("0.013470119"),
        "{table}"
    );
    // The saved track, compared without alignment, gives the aligned error.
    let v = json(&["ape", "groundtruth.txt", out_s, "--json"]);
    close(&v, "rmse", 0.013470119);
    assert_eq!(v["n_estimate"], 788);
}

#[test]
fn bad_input_fails_with_file_line_and_reason() {
    let dir = tempfile::tempdir().expect("tempdir");
    let bad = dir.path().join("bad.txt");
    std::fs::write(
        &bad,
        "1305031102.16 1 2 3 0 0 0 1\n1305031102.20 1 2 x 0 0 0 1\n",
    )
    .expect("write");
    let bad_s = bad.to_str().expect("utf-8");
    let (ok, _, err) = in_fixture(&["ape", "groundtruth.txt", bad_s, "--format", "tum"]);
    assert!(!ok);
    assert!(
        err.contains("bad.txt:2: column 4: \"x\" is not a number"),
        "{err}"
    );
    // seconds vs nanoseconds is diagnosed
    let ns = dir.path().join("ns.txt");
    std::fs::write(
        &ns,
        "1305031102160407000 1 2 3 0 0 0 1\n1305031102194330000 1 2 3 0 0 0 1\n",
    )
    .expect("write");
    let (ok, _, err) = in_fixture(&[
        "ape",
        "groundtruth.txt",
        ns.to_str().expect("utf-8"),
        "--format",
        "tum",
    ]);
    assert!(!ok);
    assert!(err.contains("nanoseconds"), "{err}");
    // B2: TUM files read as EuRoC used to "match 788 of 788" with a wrong rmse
    // (seconds taken for nanoseconds, x y z w for w x y z); now refused.
    let (ok, out, err) = in_fixture(&[
        "ape",
        "groundtruth.txt",
        "rgbdslam_drift.txt",
        "--format",
        "euroc",
    ]);
    assert!(!ok, "{out}");
    assert!(out.is_empty(), "{out}");
    assert!(
        err.contains("groundtruth.txt:4: no comma")
            || err.contains("rgbdslam_drift.txt:1: no comma"),
        "{err}"
    );
    assert!(err.contains("use --format tum"), "{err}");
    let (ok, _, err) = in_fixture(&[
        "ape",
        "groundtruth.txt",
        "rgbdslam_drift.txt",
        "--robust",
        "nope",
        "--align",
        "se3",
    ]);
    assert!(!ok);
    assert!(err.contains("unknown registration method"), "{err}");
}

#[test]
fn kitti_poses_with_times_against_their_tum_conversion() {
    let k = shared::data_file("kitti07_first160");
    let poses = k.join("raw/07_gt_poses_full.txt");
    let times = k.join("raw/times.txt");
    let tum = k.join("groundtruth_full_seq07.txt");
    let v = json(&[
        "ape",
        poses.to_str().expect("utf-8"),
        tum.to_str().expect("utf-8"),
        "--gt-times",
        times.to_str().expect("utf-8"),
        "--json",
    ]);
    // Same poses in two formats: all 1101 match and the error is rounding only.
    assert_eq!(v["n"], 1101);
    assert!(v["max"].as_f64().expect("max") < 1e-5, "{v}");
    // Without the times file the KITTI time is the frame index (0, 1, 2 … s):
    // only the few whole seconds that happen to fall near a frame time match.
    let v = json(&[
        "ape",
        poses.to_str().expect("utf-8"),
        tum.to_str().expect("utf-8"),
        "--json",
    ]);
    assert!(v["n"].as_u64().expect("n") < 200, "{v}");
}

/// D7: a format mix-up that matches few poses warns on stderr (with the counts
/// and the likely cause); a normal evaluation does not.
#[test]
fn few_matched_poses_warn_and_a_normal_evaluation_does_not() {
    let k = shared::data_file("kitti07_first160");
    let poses = k.join("raw/07_gt_poses_full.txt");
    let times = k.join("raw/times.txt");
    let tum = k.join("groundtruth_full_seq07.txt");
    let (p, t, e) = (
        poses.to_str().expect("utf-8"),
        tum.to_str().expect("utf-8"),
        times.to_str().expect("utf-8"),
    );
    for cmd in ["ape", "rpe"] {
        // KITTI ground truth without its times (time = frame index) vs TUM.
        let (ok, out, err) = in_fixture(&[cmd, p, t, "--json"]);
        assert!(ok, "{err}");
        let v: serde_json::Value = serde_json::from_str(out.trim()).expect("json");
        let matched = v["matched"].as_u64().expect("matched");
        assert!(matched < 1101 / 2, "{v}");
        let want = format!("evalctl: warning: only {matched} of 1101 estimate poses");
        assert!(err.contains(&want), "{cmd}: {err}");
        assert!(err.contains("--gt-times/--est-times"), "{err}");
        // With the times file everything matches: no warning.
        let (ok, _, err) = in_fixture(&[cmd, p, t, "--gt-times", e, "--json"]);
        assert!(ok, "{err}");
        assert!(!err.contains("warning"), "{cmd}: {err}");
    }
    // fr1/xyz: 785 of 788 matched, quiet; a deliberate --t-start/--t-end window
    // (292 matched) is not a poor match either.
    for extra in [
        &[][..],
        &["--t-start", "1305031105", "--t-end", "1305031115"][..],
    ] {
        let mut args = vec![
            "ape",
            "groundtruth.txt",
            "rgbdslam_drift.txt",
            "--align",
            "se3",
        ];
        args.extend_from_slice(extra);
        let (ok, out, err) = in_fixture(&args);
        assert!(ok, "{err}");
        assert!(out.contains("matched"), "{out}");
        assert!(!err.contains("warning"), "{args:?}: {err}");
    }
    // A too-tight --max-diff that drops most pairs (155 of 788) warns.
    let (ok, _, err) = in_fixture(&[
        "ape",
        "groundtruth.txt",
        "rgbdslam_drift.txt",
        "--max-diff",
        "0.001",
    ]);
    assert!(ok, "{err}");
    assert!(err.contains("only 155 of 788 estimate poses"), "{err}");
}

/// A ground robot's planar track is reported as planar (JSON `geometry`, a note
/// in the table) and still aligned exactly; the hand-held fr1/xyz is volumetric;
/// a straight line is refused as collinear.
#[test]
fn planar_tracks_are_reported_and_collinear_ones_refused() {
    let dir = tempfile::tempdir().expect("tempdir");
    let (mut gt, mut est, mut line) = (String::new(), String::new(), String::new());
    // Ground truth on the floor (z = 0); the estimate is it under a known Sim3:
    // scale 0.5, a 90° rotation about x (so the estimate's plane is y = 0), t = (1, 2, 3).
    for i in 0..200 {
        let t = i as f64 * 0.05;
        let (x, y) = (2.0 * (0.3 * t).cos(), (0.5 * t).sin() + 0.1 * t);
        gt.push_str(&format!("{t:.3} {x} {y} 0 0 0 0 1\n"));
        // R_x(90°)·(x, y, 0) = (x, 0, y); estimate = 0.5·R·p + t.
        est.push_str(&format!(
            "{t:.3} {} {} {} 0 0 0 1\n",
            0.5 * x + 1.0,
            2.0,
            0.5 * y + 3.0
        ));
        line.push_str(&format!("{t:.3} {t} {} 0 0 0 0 1\n", 2.0 * t));
    }
    for (name, text) in [("gt.txt", &gt), ("est.txt", &est), ("line.txt", &line)] {
        std::fs::write(dir.path().join(name), text).expect("write");
    }
    let p = |n: &str| dir.path().join(n).to_string_lossy().into_owned();
    let v = json(&[
        "ape",
        &p("gt.txt"),
        &p("est.txt"),
        "--align",
        "sim3",
        "--json",
    ]);
    assert_eq!(v["geometry"]["kind"], "planar", "{v}");
    assert!(v["geometry"]["spreads"][2].as_f64().expect("spread") < 1e-9);
    assert!(v["rmse"].as_f64().expect("rmse") < 1e-9, "{v}");
    assert!((v["alignment"]["scale"].as_f64().expect("scale") - 2.0).abs() < 1e-9);
    let (ok, table, err) = in_fixture(&["ape", &p("gt.txt"), &p("est.txt"), "--align", "se3"]);
    assert!(ok, "{err}");
    assert!(table.contains("planar"), "{table}");

    let v = json(&[
        "ape",
        "groundtruth.txt",
        "rgbdslam_drift.txt",
        "--align",
        "sim3",
        "--json",
    ]);
    assert_eq!(v["geometry"]["kind"], "volumetric", "{v}");

    let (ok, _, err) = in_fixture(&["ape", &p("gt.txt"), &p("line.txt"), "--align", "se3"]);
    assert!(!ok);
    assert!(err.contains("collinear"), "{err}");
}

/// Write `src` (TUM) with every stamp shifted by `delta` seconds into `dir`.
fn shifted_copy(src: &Path, delta: f64, dir: &Path) -> PathBuf {
    let text = std::fs::read_to_string(src).expect("read fixture");
    let mut out = String::new();
    for line in text.lines() {
        let mut it = line.split_whitespace();
        match it.next().and_then(|t| t.parse::<f64>().ok()) {
            Some(t) if !line.starts_with('#') => {
                out.push_str(&format!("{:.6}", t + delta));
                for f in it {
                    out.push(' ');
                    out.push_str(f);
                }
                out.push('\n');
            }
            _ => {}
        }
    }
    let p = dir.join(format!("shifted_{delta}.txt"));
    std::fs::write(&p, out).expect("write");
    p
}

#[test]
fn offset_auto_recovers_a_shift_and_its_ate_equals_the_fixed_offset() {
    let tmp = tempfile::tempdir().expect("tmp");
    let gt = data().join("groundtruth.txt");
    for (delta, cmd) in [(0.3, "ape"), (-0.2, "rpe")] {
        let est = shifted_copy(&data().join("rgbdslam.txt"), delta, tmp.path());
        let (g, e) = (gt.to_str().expect("utf8"), est.to_str().expect("utf8"));
        let auto = json(&[cmd, g, e, "--align", "sim3", "--offset", "auto", "--json"]);
        let o = &auto["offset"];
        assert_eq!(o["method"], "auto", "{o}");
        assert_eq!(o["search"], 1.0, "{o}");
        let value = o["value"].as_f64().expect("value");
        // The unshifted estimate's own offset is +5.6 ms (posetools::offset tests).
        assert!((value + delta - 0.0056).abs() < 0.002, "{delta}: {o}");
        assert!(o["coarse"].as_f64().is_some(), "{o}");
        // The reported error is that of the fixed offset, to the last bit.
        let fixed = json(&[
            cmd,
            g,
            e,
            "--align",
            "sim3",
            "--offset",
            &value.to_string(),
            "--json",
        ]);
        assert_eq!(fixed["offset"]["method"], "fixed");
        assert_eq!(auto["rmse"], fixed["rmse"], "{cmd} {delta}");
        assert_eq!(auto["matched"], fixed["matched"]);
    }
    // The table says which offset was used.
    let est = shifted_copy(&data().join("rgbdslam.txt"), 0.3, tmp.path());
    let (ok, out, err) = in_fixture(&[
        "ape",
        gt.to_str().expect("utf8"),
        est.to_str().expect("utf8"),
        "--align",
        "sim3",
        "--offset",
        "auto:0.5",
    ]);
    assert!(ok, "{err}");
    assert!(
        out.contains("time offset: -0.29") && out.contains("±0.5 s"),
        "{out}"
    );
}

/// evo itself places the aligned ATE of the real RGBD-SLAM estimate lower a few
/// milliseconds *after* offset 0 — the reason `--offset auto` finds +5.6 ms on
/// the unshifted file (docs/analysis.md, "Why the real fr1/xyz estimate gives +5.6 ms").
/// Expected values: evo 1.38.1 from PyPI, `evo_ape tum groundtruth.txt
/// rgbdslam.txt -a --t_max_diff 0.02 --t_offset o` (the same numbers through
/// `evo.core.sync.associate_trajectories(max_diff=0.02, offset_2=o)`, SE3
/// `align`, APE translation rmse); 786 pairs at every o.
#[test]
fn the_real_estimates_ate_is_lower_after_zero_offset_as_evo_measures_it() {
    let evo = [
        (-0.001, 0.013564446125340707),
        (0.0, 0.01347346776990678),
        (0.001, 0.013487453759194133),
        (0.002, 0.013384890117025726),
        (0.006, 0.01338523543347166),
        (0.010, 0.013465998875679812),
        (0.011, 0.013553514637373712),
    ];
    let mut rmse = Vec::new();
    for (o, want) in evo {
        let v = json(&[
            "ape",
            "groundtruth.txt",
            "rgbdslam.txt",
            "--align",
            "se3",
            "--max-diff",
            "0.02",
            "--offset",
            &o.to_string(),
            "--json",
        ]);
        assert_eq!(v["n"], 786, "offset {o}");
        close(&v, "rmse", want);
        rmse.push(v["rmse"].as_f64().expect("rmse"));
    }
    // 0 is not the minimum: +2…+10 ms are all lower, −1 ms and +1 ms higher.
    let at0 = rmse[1];
    assert!(rmse[0] > at0 && rmse[2] > at0, "{rmse:?}");
    assert!(rmse[3..6].iter().all(|&r| r < at0), "{rmse:?}");
    assert!(rmse[6] > at0, "{rmse:?}");
}

#[test]
fn offset_auto_refuses_a_track_without_rotation() {
    let tmp = tempfile::tempdir().expect("tmp");
    let p = tmp.path().join("straight.txt");
    let mut s = String::new();
    for i in 0..600 {
        s.push_str(&format!(
            "{:.3} {} 0 0 0 0 0 1\n",
            i as f64 * 0.01,
            i as f64 * 0.01
        ));
    }
    std::fs::write(&p, &s).expect("write");
    let f = p.to_str().expect("utf8");
    let (ok, _, err) = in_fixture(&["ape", f, f, "--align", "sim3", "--offset", "auto"]);
    assert!(!ok);
    assert!(
        err.contains("too little rotation") && err.contains("--offset S"),
        "{err}"
    );
    let (ok, _, err) = in_fixture(&["ape", f, f, "--offset", "auto:zero"]);
    assert!(!ok && err.contains("auto:MAX_S"), "{err}");
}
