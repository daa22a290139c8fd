//! End-to-end tests: the scoring commands (`kitti`, `metrics`, `register`,
//! `bench registration`) and the `bench` family's names through the real `evalctl` binary, on hand-built
//! tracks with known answers and on the real fixtures in `../shared/data`.

use crate::support::bin::{ok_json, run_evalctl};
use crate::support::shared;

use std::path::Path;

use nalgebra::{UnitQuaternion, Vector3};
use posetools::io::Format;
use posetools::register::Sim3;
use posetools::track::Track;
use serde_json::Value;

fn read(path: &Path) -> Track {
    posetools::io::read(path, Some(Format::Tum))
        .expect("fixture reads")
        .track
}

fn write(dir: &Path, name: &str, t: &Track) -> String {
    let p = dir.join(name);
    std::fs::write(&p, posetools::io::to_string(t, Format::Tum)).expect("write fixture");
    p.to_string_lossy().into_owned()
}

fn f(v: &Value, key: &str) -> f64 {
    v[key]
        .as_f64()
        .unwrap_or_else(|| panic!("{key} is not a number in {v}"))
}

fn s(p: &Path) -> &str {
    p.to_str().expect("utf-8 path")
}

// ---------------------------------------------------------------------------
// kitti

#[test]
fn kitti_on_the_first_160_frames_has_no_100m_segment() {
    let gt = shared::data_file("kitti07_first160/groundtruth.txt");
    let out = run_evalctl(&["kitti", s(&gt), s(&gt), "--json"]);
    assert!(out.status.success());
    let v: Value = serde_json::from_slice(&out.stdout).expect("json");
    assert_eq!(v["segments"], 0);
    assert!(v["t_err_percent"].is_null());
    assert!(v["r_err_deg_per_100m"].is_null());
    assert_eq!(v["n_matched"], 160);
    assert!((f(&v, "path_length") - 90.6).abs() < 0.1, "{v}");
    let note = v["note"].as_str().expect("note");
    assert!(
        note.contains("shorter") || note.contains("not longer"),
        "{note}"
    );
    assert!(String::from_utf8_lossy(&out.stderr).contains("no segment fits"));
    // Shorter segments do fit (the command's --lengths), and GT vs GT is exact.
    let v = ok_json(&["kitti", s(&gt), s(&gt), "--json", "--lengths", "10,20,40"]);
    assert!(f(&v, "segments") > 10.0);
    assert!(f(&v, "t_err_percent").abs() < 1e-9);
    // The devkit's acos form has a floor: acos(1 − ε) ≈ sqrt(2ε) ~ 1e-8 rad.
    assert!(f(&v, "r_err_deg_per_100m").abs() < 1e-3);
}

/// The whole of seq 07 (1101 poses, ~695 m) against itself with a known drift:
/// the estimate's world frame turns by ω = 0.2 mrad per frame about the
/// vertical (`E_k = Rz(kω)·G_k`). Then `P = ΔE⁻¹ΔG = G_l⁻¹ Rz(−(l−f)ω) G_l`
/// is a conjugate of a rotation by `(l−f)ω`, so every segment's
/// `r_err = (l − f)·ω / len` exactly; the segments themselves are checked
/// against an independent reading of the devkit's rules on the ground truth.
#[test]
fn kitti_on_full_seq07_with_known_rotation_drift() {
    let gt_path = shared::data_file("kitti07_first160/groundtruth_full_seq07.txt");
    let gt = read(&gt_path);
    assert_eq!(gt.len(), 1101);
    let w = 2e-4;
    let mut est = gt.clone();
    for k in 0..est.len() {
        // Camera frame: y points down in KITTI, so the vertical axis is y.
        let a = Sim3::new(
            UnitQuaternion::from_axis_angle(&Vector3::y_axis(), k as f64 * w),
            Vector3::zeros(),
            1.0,
        );
        est.positions[k] = a.apply_point(&gt.positions[k]);
        est.orientations[k] = a.rotation * gt.orientations[k];
    }
    let dir = tempfile::tempdir().expect("tempdir");
    let est_path = write(dir.path(), "est.txt", &est);
    let v = ok_json(&["kitti", s(&gt_path), &est_path, "--json"]);

    // Independent segment enumeration: distances on the ground truth, a start
    // every 10 frames, the first frame strictly beyond first + len.
    let dist = gt.cumulative_distances();
    let mut want = Vec::new();
    for first in (0..gt.len()).step_by(10) {
        for len in [100.0, 200.0, 300.0, 400.0, 500.0, 600.0, 700.0, 800.0] {
            if let Some(last) = (first..gt.len()).find(|&k| dist[k] > dist[first] + len) {
                want.push((first, last, len));
            }
        }
    }
    let segs = v["segment_errors"].as_array().expect("segments");
    assert_eq!(segs.len(), want.len());
    assert_eq!(f(&v, "segments") as usize, want.len());
    assert!(want.len() > 300, "{}", want.len());
    let mut sum_r = 0.0;
    for (seg, (first, last, len)) in segs.iter().zip(&want) {
        assert_eq!(seg["first_frame"].as_u64(), Some(*first as u64));
        assert_eq!(seg["last_frame"].as_u64(), Some(*last as u64));
        let r = f(seg, "r_err");
        let r_want = (last - first) as f64 * w / len;
        assert!((r - r_want).abs() < 1e-9, "{seg} vs {r_want}");
        sum_r += r_want;
    }
    let mean_deg_100 = (sum_r / want.len() as f64).to_degrees() * 100.0;
    assert!((f(&v, "r_err_deg_per_100m") - mean_deg_100).abs() < 1e-6);
    // The per-length table agrees with the enumeration (lengths without a
    // segment are null).
    for l in v["per_length"].as_array().expect("per length") {
        let len = f(l, "length");
        let n = want.iter().filter(|x| x.2 == len).count();
        assert_eq!(l["segments"].as_u64(), Some(n as u64));
        assert_eq!(l["t_err_percent"].is_null(), n == 0);
    }
}

#[test]
fn kitti_with_a_known_scale_drift_and_the_table_output() {
    // Scale drift of +2 %: E_k = 1.02·p(G_k), same orientation. P has no
    // rotation and ‖t(P)‖ = 0.02·‖p_l − p_f‖, so t_err ≤ 2 % · (len + one step)/len.
    let gt_path = shared::data_file("kitti07_first160/groundtruth_full_seq07.txt");
    let gt = read(&gt_path);
    let mut est = gt.clone();
    for p in est.positions.iter_mut() {
        *p *= 1.02;
    }
    let dir = tempfile::tempdir().expect("tempdir");
    let est_path = write(dir.path(), "est.txt", &est);
    let v = ok_json(&["kitti", s(&gt_path), &est_path, "--json"]);
    let mut mean = 0.0;
    let segs = v["segment_errors"].as_array().expect("segments");
    for seg in segs {
        let (a, b) = (
            seg["first_frame"].as_u64().expect("first") as usize,
            seg["last_frame"].as_u64().expect("last") as usize,
        );
        let chord = (gt.positions[b] - gt.positions[a]).norm();
        let t = 0.02 * chord / f(seg, "length");
        assert!((f(seg, "t_err") - t).abs() < 1e-9, "{seg}");
        assert!(f(seg, "r_err").abs() < 1e-7);
        mean += t;
    }
    mean /= segs.len() as f64;
    assert!((f(&v, "t_err_percent") - 100.0 * mean).abs() < 1e-7);
    assert!(f(&v, "t_err_percent") < 2.1 && f(&v, "t_err_percent") > 1.0);
    // With --align sim3 the scale drift is registered away.
    let v = ok_json(&["kitti", s(&gt_path), &est_path, "--json", "--align", "sim3"]);
    assert!(f(&v, "t_err_percent") < 1e-7, "{v}");
    // The readable table names the columns.
    let out = run_evalctl(&["kitti", s(&gt_path), &est_path]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success());
    assert!(text.contains("t_err") && text.contains("deg/100m") && text.contains("800"));
}

// ---------------------------------------------------------------------------
// metrics

/// Ground truth: 15 poses at 10 Hz from t = 100 s on a planar curve. Estimate:
/// 5 poses at 101.0 … 101.4 s equal to the ground truth plus known offsets, so
/// with `--align none` the d_i are exactly the offsets.
/// D7: `kitti`, `metrics` and `register` take `--gt-times` like `ape`, and warn
/// when a KITTI file read without its times matches few poses.
#[test]
fn scoring_commands_take_times_files_and_warn_on_few_matches() {
    let dir = tempfile::tempdir().expect("tempdir");
    let poses = shared::data_file("kitti07_first160/raw/07_gt_poses_full.txt");
    let times = shared::data_file("kitti07_first160/raw/times.txt");
    let tum = shared::data_file("kitti07_first160/groundtruth_full_seq07.txt");
    let out = dir.path().join("reg.txt");
    for (cmd, extra) in [
        ("kitti", vec!["--json"]),
        ("metrics", vec!["--json"]),
        ("register", vec![s(&out)]),
    ] {
        let mut args = vec![cmd, s(&poses), s(&tum)];
        args.extend_from_slice(&extra);
        let o = run_evalctl(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(o.status.success(), "{cmd}: {err}");
        assert!(
            err.contains("evalctl: warning: only ") && err.contains("of 1101 estimate poses"),
            "{cmd}: {err}"
        );
        args.extend_from_slice(&["--gt-times", s(&times)]);
        let o = run_evalctl(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(o.status.success(), "{cmd}: {err}");
        assert!(!err.contains("warning"), "{cmd}: {err}");
        if cmd != "register" {
            let v: Value = serde_json::from_slice(&o.stdout).expect("json");
            assert_eq!(v["n_matched"], 1101, "{cmd}: {v}");
        } else {
            assert!(err.contains("1101 of 1101 matched pairs used"), "{err}");
        }
    }
    // A times file with --format tum is refused, not ignored.
    let o = run_evalctl(&[
        "kitti",
        s(&tum),
        s(&tum),
        "--format",
        "tum",
        "--est-times",
        s(&times),
    ]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("only applies to KITTI"));
}

/// D4/D5: `register --help` offers exactly the values it accepts.
#[test]
fn register_help_lists_the_accepted_align_and_scale_values() {
    let o = run_evalctl(&["register", "--help"]);
    assert!(o.status.success());
    let help = String::from_utf8_lossy(&o.stdout);
    let values = |flag: &str| -> String {
        let at = help
            .find(flag)
            .unwrap_or_else(|| panic!("{flag} in {help}"));
        let rest = &help[at..];
        let end = rest.find("\n  -").unwrap_or(rest.len());
        rest[..end].to_string()
    };
    let align = values("--align <ALIGN>");
    assert!(align.contains("se3") && align.contains("sim3"), "{align}");
    assert!(!align.contains("none"), "{align}");
    let scale = values("--scale <SCALE>");
    assert!(
        scale.contains("projection") && scale.contains("radial-ratio"),
        "{scale}"
    );
    // `none` is refused by the parser (exit 2, the valid values named).
    let gt = shared::data_file("tum_fr1_xyz/groundtruth.txt");
    let est = shared::data_file("tum_fr1_xyz/rgbdslam_drift.txt");
    let dir = tempfile::tempdir().expect("tempdir");
    let out = dir.path().join("r.txt");
    let o = run_evalctl(&["register", s(&gt), s(&est), s(&out), "--align", "none"]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("'none'") && err.contains("se3, sim3"), "{err}");
    assert!(!out.exists());
    // The scale estimators, by name and by an alias, give different scales.
    let scale_of = |name: &str| {
        let tf = dir.path().join(format!("{name}.json"));
        let o = run_evalctl(&[
            "register",
            s(&gt),
            s(&est),
            s(&out),
            "--scale",
            name,
            "--store-tf",
            s(&tf),
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let v: Value =
            serde_json::from_str(&std::fs::read_to_string(&tf).expect("tf")).expect("json");
        f(&v, "scale")
    };
    let proj = scale_of("projection");
    assert!((proj - 1.00800134133).abs() < 1e-9, "{proj}"); // evo -as on fr1/xyz
    assert_eq!(scale_of("umeyama"), proj);
    assert_ne!(scale_of("radial-ratio"), proj);
}

fn hand_tracks(offsets: &[f64]) -> (Track, Track) {
    let mut gt = Track::new();
    for k in 0..15 {
        let a = k as f64 * 0.4;
        gt.push(
            100.0 + 0.1 * k as f64,
            // Planar (z = 0): the z offsets below are then the exact errors.
            Vector3::new(a.cos(), a.sin(), 0.0),
            UnitQuaternion::identity(),
        );
    }
    let mut est = Track::new();
    for (i, d) in offsets.iter().enumerate() {
        let k = 10 + i;
        est.push(
            gt.stamps[k],
            gt.positions[k] + Vector3::new(0.0, 0.0, *d),
            UnitQuaternion::identity(),
        );
    }
    (gt, est)
}

#[test]
fn metrics_by_hand() {
    // d = 0.055 (f = 3), 0.02, 0.01 (f = 4, the first ≤ u1), 0.0025 (f = 4.5), 0.2 (f = 0)
    let d = [0.055, 0.02, 0.01, 0.0025, 0.2];
    let (gt, est) = hand_tracks(&d);
    let dir = tempfile::tempdir().expect("tempdir");
    let g = write(dir.path(), "gt.txt", &gt);
    let e = write(dir.path(), "est.txt", &est);
    let v = ok_json(&["metrics", &g, &e, "--align", "none", "--json"]);
    let f2 = 4.0 * (1.0 - (0.01f64 / 0.09).powi(2));
    let sum = 3.0 + f2 + 4.0 + 4.5;
    assert_eq!(v["n_groundtruth"], 15);
    assert_eq!(v["n_estimate"], 5);
    assert_eq!(v["n_matched"], 5);
    assert!((f(&v, "m1") - 5.0 / 15.0).abs() < 1e-12);
    assert!((f(&v, "m2_u1") - 0.4).abs() < 1e-12);
    assert!((f(&v, "m2_u2") - 0.8).abs() < 1e-12);
    assert!((f(&v, "m3") - sum / 15.0).abs() < 1e-6);
    assert!((f(&v, "m3_star") - sum / 5.0).abs() < 1e-6);
    assert!((f(&v, "m4") - d.iter().sum::<f64>() / 5.0).abs() < 1e-6);
    assert!((f(&v, "m5") - 1.0).abs() < 1e-9);
    assert!((f(&v, "m6") - 1.2).abs() < 1e-9);
    assert_eq!(v["alignment"], "none");
    assert_eq!(v["ate"]["n"], 5);
    assert!((f(&v["ate"], "max") - 0.2).abs() < 1e-6);
    // m from a frame list: 8 frames at 5 Hz inside the ground truth's span
    // (and two outside). The estimate runs at 10 Hz, twice the camera: only the
    // frames 101.0 (d = 0.055, f = 3), 101.2 (0.01, f = 4) and 101.4 (0.2, f = 0)
    // have an estimate → n = 3, M1 = 3/8, M3 = 7/8 (counting every estimate
    // pose gave 5/8, and 20/8 for an estimate at 4× the frame rate).
    let frames = dir.path().join("rgb.txt");
    let mut text = String::from("# timestamp filename\n99.0 rgb/a.png\n");
    for k in 0..8 {
        text.push_str(&format!("{} rgb/{k}.png\n", 100.0 + 0.2 * k as f64));
    }
    text.push_str("103.0 rgb/z.png\n");
    std::fs::write(&frames, text).expect("frames");
    let v = ok_json(&[
        "metrics",
        &g,
        &e,
        "--align",
        "none",
        "--json",
        "--frames",
        s(&frames),
    ]);
    assert_eq!(v["n_groundtruth"], 8);
    assert_eq!(v["n_matched"], 3);
    assert_eq!(v["ate"]["n"], 5, "the ATE keeps every matched pose");
    assert!((f(&v, "m1") - 3.0 / 8.0).abs() < 1e-12);
    assert!((f(&v, "m3") - 7.0 / 8.0).abs() < 1e-6);
    assert!(
        v["counted"].as_str().is_some_and(|c| c.contains("frames")),
        "{v}"
    );
    // The table labels m as the frame count, not as ground-truth poses (D9).
    let out = run_evalctl(&["metrics", &g, &e, "--align", "none", "--frames", s(&frames)]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("m = 8 frames of ") && text.contains("(ground truth 15 poses)"),
        "{text}"
    );
    assert!(!text.contains("ground truth 8 poses"), "{text}");
    // Configurable thresholds: with u1 = 1 mm nothing converges → m6 null.
    let v = ok_json(&[
        "metrics", &g, &e, "--align", "none", "--u1", "0.001", "--u2", "0.3", "--json",
    ]);
    assert!(v["m6"].is_null(), "{v}");
    assert_eq!(f(&v, "m2_u1"), 0.0);
    assert_eq!(f(&v, "m2_u2"), 1.0);
    // The readable form prints M1 as a percentage and "–" for M6.
    let out = run_evalctl(&["metrics", &g, &e, "--align", "none", "--u1", "0.001"]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("33.33 %"), "{text}");
    assert!(text.contains("m = ground truth 15 poses"), "{text}");
    assert!(text.contains("M6") && text.contains("– s"), "{text}");
}

#[test]
fn metrics_on_tum_fr1_xyz_match_evo_and_are_consistent() {
    let gt = shared::data_file("tum_fr1_xyz/groundtruth.txt");
    let est = shared::data_file("tum_fr1_xyz/rgbdslam_drift.txt");
    let v = ok_json(&["metrics", s(&gt), s(&est), "--json"]);
    // The fixture's evo reference row ape_fr1drift_sim3: evo_ape -as → 785 pairs, rmse 0.0133894162.
    assert_eq!(v["n_matched"], 785);
    let rmse = f(&v["ate"], "rmse");
    assert!((rmse / 0.0133894162 - 1.0).abs() < 1e-6, "{rmse}");
    assert!((f(&v, "m4") - f(&v["ate"], "mean")).abs() < 1e-12);
    assert!((f(&v, "m3") - f(&v, "m3_star") * f(&v, "m1")).abs() < 1e-12);
    assert!((f(&v, "m1") - 785.0 / f(&v, "n_groundtruth")).abs() < 1e-12);
    // A robust registration on clean data changes little.
    let r = ok_json(&[
        "metrics",
        s(&gt),
        s(&est),
        "--json",
        "--robust",
        "gransac2-star-25pct",
        "--seed",
        "3",
    ]);
    assert_eq!(r["alignment"], "sim3+gransac2-star-25pct");
    assert!(f(&r["ate"], "rmse") < 0.02);
}

#[test]
fn metrics_reports_bad_input_with_the_file() {
    let dir = tempfile::tempdir().expect("tempdir");
    let bad = dir.path().join("bad.txt");
    std::fs::write(&bad, "0 1 2 3 0 0 0 1\n0.1 1 2 nan 0 0 0 1\n").expect("write");
    let gt = shared::data_file("tum_fr1_xyz/groundtruth.txt");
    let out = run_evalctl(&["metrics", s(&gt), s(&bad)]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("bad.txt") && err.contains(":2"), "{err}");
    let out = run_evalctl(&["metrics", s(&gt), s(&gt), "--u1", "0.2", "--u2", "0.1"]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("u1 < u2"));
}

#[test]
fn metrics_refuses_a_frame_list_stamp_that_is_not_a_finite_number() {
    // `nan` and `inf` parse as f64: a frame list holding them was once taken,
    // and the NaN frame silently left out of m.
    let (gt, est) = hand_tracks(&[0.01, 0.02]);
    let dir = tempfile::tempdir().expect("tempdir");
    let g = write(dir.path(), "gt.txt", &gt);
    let e = write(dir.path(), "est.txt", &est);
    for bad in ["nan", "inf", "-infinity", "x"] {
        let frames = dir.path().join("rgb.txt");
        let text = format!("# timestamp filename\n101.0 rgb/a.png\n{bad} rgb/b.png\n");
        std::fs::write(&frames, text).expect("frames");
        let out = run_evalctl(&["metrics", &g, &e, "--align", "none", "--frames", s(&frames)]);
        assert_eq!(out.status.code(), Some(2), "{bad}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains(&format!("rgb.txt:3: \"{bad}\" is not a timestamp")),
            "{err}"
        );
        assert!(err.contains("frame list"), "{err}");
    }
}

// ---------------------------------------------------------------------------
// register

#[test]
fn register_recovers_a_transform_stores_and_reuses_it() {
    let gt = read(&shared::data_file("tum_fr1_xyz/groundtruth.txt"));
    // The estimate: every 3rd ground-truth pose through a known Sim3, with
    // 10 % gross outliers, which LS would follow but a robust preset must not.
    let keep: Vec<usize> = (0..gt.len()).step_by(3).collect();
    let tf = Sim3::new(
        UnitQuaternion::from_euler_angles(0.3, -1.0, 2.0),
        Vector3::new(4.0, -2.0, 1.0),
        0.4,
    );
    let mut est = gt.select(&keep).transformed(&tf);
    for (j, p) in est.positions.iter_mut().enumerate() {
        if j % 10 == 3 {
            *p += Vector3::new(1.0, 2.0, -1.5);
        }
    }
    let dir = tempfile::tempdir().expect("tempdir");
    let g = write(dir.path(), "gt.txt", &gt);
    let e = write(dir.path(), "est.txt", &est);
    let out1 = dir.path().join("reg.txt");
    let tf_file = dir.path().join("tf.json");
    let r = run_evalctl(&[
        "register",
        &g,
        &e,
        s(&out1),
        "--method",
        "gransac-5cm",
        "--seed",
        "7",
        "--store-tf",
        s(&tf_file),
    ]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let reg = read(&out1);
    assert_eq!(reg.len(), est.len());
    for (j, k) in keep.iter().enumerate() {
        if j % 10 != 3 {
            // 4-decimal ground truth: the registered inliers land on it.
            assert!((reg.positions[j] - gt.positions[*k]).norm() < 1e-6);
        }
    }
    let stored: Value =
        serde_json::from_str(&std::fs::read_to_string(&tf_file).expect("tf")).expect("json");
    assert!((f(&stored, "scale") - 2.5).abs() < 1e-6, "{stored}");
    assert_eq!(stored["method"], "sim3+gransac-5cm");
    // Reusing the stored transform gives the same file, without the GT.
    let out2 = dir.path().join("reg2.txt");
    let r = run_evalctl(&[
        "register",
        "/nonexistent",
        &e,
        s(&out2),
        "--use-tf",
        s(&tf_file),
    ]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    // Same poses up to the round trip of the rotation through its matrix form.
    let again = read(&out2);
    assert_eq!(again.len(), reg.len());
    for (a, b) in again.positions.iter().zip(&reg.positions) {
        assert!((a - b).norm() < 1e-9);
    }
    // Plain LS is pulled by the outliers.
    let out3 = dir.path().join("reg3.txt");
    assert!(run_evalctl(&["register", &g, &e, s(&out3)])
        .status
        .success());
    let ls = read(&out3);
    assert!((ls.positions[0] - gt.positions[0]).norm() > 1e-3);
}

#[test]
fn register_reports_degenerate_geometry() {
    // Both tracks on one straight line: the rotation about the line is free.
    let mut gt = Track::new();
    for k in 0..20 {
        gt.push(
            k as f64 * 0.1,
            Vector3::new(k as f64, 2.0 * k as f64, 0.0),
            UnitQuaternion::identity(),
        );
    }
    let dir = tempfile::tempdir().expect("tempdir");
    let g = write(dir.path(), "gt.txt", &gt);
    let out = dir.path().join("o.txt");
    for method in ["ls", "gransac-5cm"] {
        let r = run_evalctl(&["register", &g, &g, s(&out), "--method", method]);
        assert!(!r.status.success(), "{method}");
        let err = String::from_utf8_lossy(&r.stderr);
        assert!(
            err.contains("degenerate") && err.contains("collinear"),
            "{method}: {err}"
        );
        assert!(!out.exists());
    }
}

#[test]
fn register_refuses_a_transform_that_is_not_a_similarity() {
    let dir = tempfile::tempdir().expect("tempdir");
    let tf = dir.path().join("tf.json");
    std::fs::write(
        &tf,
        r#"{"rotation": [[2,0,0],[0,1,0],[0,0,1]], "translation": [0,0,0], "scale": 1}"#,
    )
    .expect("write");
    let est = shared::data_file("tum_fr1_xyz/rgbdslam.txt");
    let out = dir.path().join("o.txt");
    let r = run_evalctl(&["register", "gt", s(&est), s(&out), "--use-tf", s(&tf)]);
    assert!(!r.status.success());
    let err = String::from_utf8_lossy(&r.stderr);
    assert!(err.contains("tf.json") && err.contains("rotation"), "{err}");
    assert!(!out.exists(), "no output on error");
    std::fs::write(&tf, "{").expect("write");
    let r = run_evalctl(&["register", "gt", s(&est), s(&out), "--use-tf", s(&tf)]);
    assert!(!r.status.success());
    let r = run_evalctl(&["register", "gt", s(&est), s(&out), "--method", "nope"]);
    assert!(!r.status.success());
    assert!(String::from_utf8_lossy(&r.stderr).contains("gransac2-star-25pct"));
}

// ---------------------------------------------------------------------------
// bench registration (and its older name bench-registration)

/// The appendix's findings on a reduced study (the debug build; the default
/// 100 × 20 is a release-mode command): 10 × 10 trials per cell, the full
/// outlier grid, the two noise levels of cases B-I and B-II, all eleven methods (the
/// thesis's ten + GNC-TLS).
#[test]
fn bench_registration_reproduces_the_appendix_findings() {
    let dir = tempfile::tempdir().expect("tempdir");
    let out = dir.path().join("study");
    let r = run_evalctl(&[
        "bench",
        "registration",
        "--tracks",
        "10",
        "--transforms",
        "10",
        "--seed",
        "1",
        "--noise",
        "0,0.05",
        "--out",
        s(&out),
        "--check",
    ]);
    let stdout = String::from_utf8_lossy(&r.stdout);
    assert!(
        r.status.success(),
        "findings do not hold:\n{stdout}\n{}",
        String::from_utf8_lossy(&r.stderr)
    );
    let study: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("study.json")).expect("study.json"))
            .expect("json");
    let findings = study["findings"].as_array().expect("findings");
    assert_eq!(findings.len(), 3);
    assert!(findings.iter().all(|f| f["holds"] == true), "{findings:?}");
    assert_eq!(study["cells"].as_array().expect("cells").len(), 11 * 2 * 15);
    assert!(
        study.get("gnc_goal").is_some(),
        "the GNC-TLS goal is reported"
    );

    // The tables: B-I / B-II in Markdown and CSV, one row per method.
    let csv = std::fs::read_to_string(out.join("case_B-II_point_error.csv")).expect("csv");
    let rows: Vec<&str> = csv.lines().collect();
    assert_eq!(rows.len(), 12, "a header and one row per method");
    assert!(
        rows.iter().any(|r| r.split(',').nth(1) == Some("gnc-tls")),
        "{csv}"
    );
    assert_eq!(rows[0].split(',').count(), 2 + 15);
    let md = std::fs::read_to_string(out.join("case_B-I_point_error.md")).expect("md");
    assert!(md.contains("| gRANSAC²*(25%) |") && md.contains("95%"));
    // LS without outliers or noise is exact; with 4 % outliers it is not.
    let ls: Vec<&str> = rows[1].split(',').collect();
    assert_eq!(ls[1], "ls");
    let b1 = std::fs::read_to_string(out.join("case_B-I_point_error.csv")).expect("csv");
    let ls0: Vec<f64> = b1
        .lines()
        .nth(1)
        .expect("ls row")
        .split(',')
        .skip(2)
        .map(|x| x.parse().expect("number"))
        .collect();
    assert!(ls0[0] < 1e-9 && ls0[2] > 0.05, "{ls0:?}");

    // Error surfaces: real PNG and SVG files.
    for stem in ["surface_point_error", "surface_residual"] {
        let png = std::fs::read(out.join(format!("{stem}.png"))).expect("png");
        assert!(png.len() > 10_000 && png.starts_with(b"\x89PNG"), "{stem}");
        let svg = std::fs::read_to_string(out.join(format!("{stem}.svg"))).expect("svg");
        assert!(svg.contains("<svg") && svg.contains("gRANSAC"));
    }

    // Deterministic for a seed, and a cell does not depend on the rest of the
    // grid: a second run of two cells reproduces those rows exactly (under
    // the older name, which scripts still use).
    let out2 = dir.path().join("again");
    let r = run_evalctl(&[
        "bench-registration",
        "--tracks",
        "10",
        "--transforms",
        "10",
        "--seed",
        "1",
        "--noise",
        "0.05",
        "--outliers",
        "50,80",
        "--out",
        s(&out2),
    ]);
    assert!(r.status.success());
    let pick = |csv: String| -> Vec<String> {
        csv.lines()
            .filter(|l| {
                let c: Vec<&str> = l.split(',').collect();
                c.len() > 4 && c[2] == "0.05" && (c[3] == "50" || c[3] == "80")
            })
            .map(str::to_string)
            .collect()
    };
    let a = pick(std::fs::read_to_string(out.join("cells.csv")).expect("a"));
    let b = pick(std::fs::read_to_string(out2.join("cells.csv")).expect("b"));
    assert_eq!(a.len(), 2 * 11, "two outlier rates × eleven methods");
    assert_eq!(a, b);
}

#[test]
fn bench_registration_rejects_bad_grids() {
    let r = run_evalctl(&[
        "bench-registration",
        "--outliers",
        "120",
        "--out",
        "/tmp/unused",
    ]);
    assert!(!r.status.success());
    assert!(String::from_utf8_lossy(&r.stderr).contains("[0, 100]"));
    let r = run_evalctl(&["bench-registration", "--tracks", "0"]);
    assert!(!r.status.success());
    let r = run_evalctl(&["bench", "registration", "--outliers", "120"]);
    assert_eq!(r.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&r.stderr).contains("[0, 100]"));
}

/// One `bench` family: `bench runs` and its older name `bench-runs` run the
/// same benchmark (a tiny one: 2 sequences × 1 algorithm × 2 trials, 3 runner
/// starts); the older names are hidden from `--help` and still have theirs.
#[test]
fn bench_family_takes_the_new_and_the_old_names() {
    let dir = tempfile::tempdir().expect("tempdir");
    for (i, name) in [&["bench", "runs"][..], &["bench-runs"][..]]
        .iter()
        .enumerate()
    {
        let scratch = dir.path().join(format!("runs{i}"));
        let mut args = name.to_vec();
        args.extend([
            "--sequences",
            "2",
            "--algorithms",
            "1",
            "--trials",
            "2",
            "--executions",
            "3",
            "--dir",
            s(&scratch),
        ]);
        let r = run_evalctl(&args);
        let out = String::from_utf8_lossy(&r.stdout);
        assert!(
            r.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&r.stderr)
        );
        assert!(out.contains("planning + resume scan of 4 runs"), "{out}");
        assert!(out.contains("local executor, 3 runs"), "{out}");
    }
    let help = String::from_utf8_lossy(&run_evalctl(&["bench", "--help"]).stdout).to_string();
    for sub in ["analysis", "runs", "registration", "sampling"] {
        assert!(help.contains(&format!("\n  {sub} ")), "{sub}: {help}");
    }
    let top = String::from_utf8_lossy(&run_evalctl(&["--help"]).stdout).to_string();
    assert!(top.contains("\n  bench "), "{top}");
    assert!(
        !top.contains("bench-runs") && !top.contains("bench-registration"),
        "{top}"
    );
    for old in ["bench-runs", "bench-registration"] {
        let r = run_evalctl(&[old, "--help"]);
        assert!(r.status.success());
        assert!(
            String::from_utf8_lossy(&r.stdout).contains("--seed") == (old == "bench-registration")
        );
    }
}

/// `metrics` and `kitti` take `--offset auto` too: KITTI 07's ground truth
/// against a similarity-transformed copy 0.4 s late — the offset comes back,
/// and the scores equal those of `--offset <recovered value>`.
#[test]
fn metrics_and_kitti_estimate_the_offset() {
    let tmp = tempfile::tempdir().expect("tmp");
    let gt_path = shared::data_file("kitti07_first160/groundtruth_full_seq07.txt");
    let gt = read(&gt_path);
    let tf = Sim3::new(
        UnitQuaternion::from_euler_angles(0.1, 0.2, -0.7),
        Vector3::new(2.0, 1.0, -3.0),
        1.0,
    );
    let mut est = gt.transformed(&tf);
    est.shift_time(0.4);
    let est_path = tmp.path().join("est.txt");
    std::fs::write(&est_path, posetools::io::tum::to_string(&est)).expect("write");
    let (g, e) = (
        gt_path.to_str().expect("utf8"),
        est_path.to_str().expect("utf8"),
    );
    for cmd in ["metrics", "kitti"] {
        let auto = ok_json(&[cmd, g, e, "--align", "se3", "--offset", "auto", "--json"]);
        let o = &auto["offset"];
        assert_eq!(o["method"], "auto", "{cmd}: {o}");
        let v = o["value"].as_f64().expect("value");
        assert!((v + 0.4).abs() < 0.002, "{cmd}: {o}");
        let fixed = ok_json(&[
            cmd,
            g,
            e,
            "--align",
            "se3",
            "--offset",
            &v.to_string(),
            "--json",
        ]);
        assert_eq!(fixed["offset"]["method"], "fixed");
        let key = if cmd == "metrics" {
            "m3"
        } else {
            "t_err_percent"
        };
        assert_eq!(auto[key], fixed[key], "{cmd}");
    }
}
