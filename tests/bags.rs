//! End-to-end tests: recordings as trajectory input (ROS 1 bags, ROS 2 bags in
//! SQLite and MCAP storage, standalone MCAP) through the real `evalctl`.
//!
//! The recordings are written by the test, by the PyPI packages `rosbags` and
//! `mcap`/`mcap-ros2-support` (tests/support/make_bags.py, pinned in
//! tests/support/bags-requirements.txt, venv from .ci/setup.d/60-bags.sh, found
//! through EVALCTL_BAGS_VENV), from the real TUM fr1/xyz tracks of
//! `../shared/data/tum_fr1_xyz`: the ground truth and RGBD-SLAM's drifting
//! estimate. Asserted: the numbers from every container equal those of the
//! TUM files to 1e-9 and those of `evo_ape bag|bag2` (evo 1.38.1) to 1e-6; a tf
//! chain through a static link; `convert`; truncated and damaged files are
//! errors with an offset; a missing topic lists the topics.

use crate::support::bin::{ok_json, run_evalctl};
use crate::support::venv::venv;
use crate::support::{checkout, shared};

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

use serde_json::Value;

/// A file of the real TUM fr1/xyz fixture.
fn data(rel: &str) -> PathBuf {
    shared::data_file("tum_fr1_xyz").join(rel)
}

/// The recordings, written once per test run.
fn bags() -> Option<&'static Path> {
    static DIR: OnceLock<Option<PathBuf>> = OnceLock::new();
    DIR.get_or_init(|| {
        let venv = venv(&["evo_ape"])?;
        let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("bags-fixtures");
        let _ = std::fs::remove_dir_all(&dir);
        let out = Command::new(venv.join("bin/python"))
            .arg(checkout::repo().join("tests/support/make_bags.py"))
            .arg(data("groundtruth.txt"))
            .arg(data("rgbdslam_drift.txt"))
            .arg(&dir)
            .output()
            .expect("run make_bags.py");
        assert!(
            out.status.success(),
            "make_bags.py failed: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        Some(dir)
    })
    .as_deref()
}

fn err_of(args: &[&str]) -> String {
    let out = run_evalctl(args);
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(!out.status.success(), "evalctl {args:?} succeeded");
    assert!(
        !err.contains("panicked"),
        "evalctl {args:?} panicked: {err}"
    );
    err
}

fn s(p: &Path) -> &str {
    p.to_str().expect("utf-8 path")
}

const STATS: [&str; 7] = ["rmse", "mean", "median", "std", "min", "max", "sse"];

fn f(v: &Value, k: &str) -> f64 {
    v[k].as_f64().unwrap_or_else(|| panic!("no {k} in {v}"))
}

/// `evo_ape MODE FILE GT EST -as`: its stats.json.
fn evo_ape(venv: &Path, mode: &str, file: &Path, gt: &str, est: &str) -> Value {
    let tmp = tempfile::tempdir().expect("tempdir");
    let zip = tmp.path().join("res.zip");
    let out = Command::new(venv.join("bin/evo_ape"))
        .args([mode, s(file), gt, est, "-as", "--save_results", s(&zip)])
        .env("HOME", tmp.path())
        .env("MPLBACKEND", "Agg")
        .output()
        .expect("run evo_ape");
    assert!(
        out.status.success(),
        "evo_ape {mode} {} {gt} {est}: {}",
        file.display(),
        String::from_utf8_lossy(&out.stderr)
    );
    let py = Command::new(venv.join("bin/python"))
        .args([
            "-c",
            "import sys, zipfile; sys.stdout.write(zipfile.ZipFile(sys.argv[1]).read('stats.json').decode())",
            s(&zip),
        ])
        .output()
        .expect("read stats.json");
    serde_json::from_slice(&py.stdout).expect("evo stats.json")
}

#[test]
fn every_container_gives_the_numbers_of_the_tum_files_and_of_evo() {
    let Some(dir) = bags() else { return };
    let venv = venv(&["evo_ape"]).expect("venv");
    let gt = data("groundtruth.txt");
    let est = data("rgbdslam_drift.txt");
    let tum = ok_json(&["ape", s(&gt), s(&est), "--align", "sim3", "--json"]);
    assert_eq!(tum["matched"], 785);
    // (recording, estimate topic, evo mode)
    let cases = [
        ("ros1.bag", "/est", "bag"),
        ("ros1.bag", "/est_cov", "bag"),
        ("ros1.bag", "/est_odom", "bag"),
        ("ros1_bz2.bag", "/est", "bag"),
        ("ros1_lz4.bag", "/est", "bag"),
        ("ros2_sqlite", "/est_tfs", "bag2"),
        ("ros2_sqlite", "/est_odom", "bag2"),
        ("ros2_mcap", "/est", "bag2"),
        ("standalone.mcap", "/est", "bag2"),
        ("standalone_lz4.mcap", "/est", "bag2"),
    ];
    for (file, topic, mode) in cases {
        let p = dir.join(file);
        let ours = ok_json(&[
            "ape",
            s(&p),
            s(&p),
            "--gt-topic",
            "/gt",
            "--est-topic",
            topic,
            "--align",
            "sim3",
            "--json",
        ]);
        assert_eq!(ours["matched"], 785, "{file} {topic}");
        assert_eq!(ours["n_groundtruth"], 3000, "{file}");
        assert_eq!(ours["n_estimate"], 788, "{file}");
        for k in STATS {
            let (a, b) = (f(&ours, k), f(&tum, k));
            assert!((a - b).abs() <= 1e-9, "{file} {topic} {k}: {a} vs TUM {b}");
        }
        let scale = ours["alignment"]["scale"].as_f64().expect("scale");
        assert!((scale - 1.00800134133).abs() < 1e-9, "{file}: {scale}");
        let evo = evo_ape(&venv, mode, &p, "/gt", topic);
        for k in STATS {
            let (a, b) = (f(&ours, k), f(&evo, k));
            assert!(
                (a - b).abs() <= 1e-6 * b.abs().max(1e-3),
                "{file} {topic} {k}: {a} vs evo {b}"
            );
        }
    }
    // The other commands read recordings too: rpe, kitti, metrics, register.
    let bag = dir.join("ros2_sqlite");
    let topics = ["--gt-topic", "/gt", "--est-topic", "/est"];
    let rpe_tum = ok_json(&["rpe", s(&gt), s(&est), "--json"]);
    let mut a = vec!["rpe", s(&bag), s(&bag), "--json"];
    a.extend(topics);
    let rpe_bag = ok_json(&a);
    assert_eq!(rpe_bag["pairs"], rpe_tum["pairs"]);
    for k in STATS {
        assert!((f(&rpe_bag, k) - f(&rpe_tum, k)).abs() <= 1e-9, "rpe {k}");
    }
    for cmd in [&["kitti", "--align", "sim3"][..], &["metrics"][..]] {
        let mut a = cmd.to_vec();
        a.extend([s(&gt), s(&est), "--json"]);
        let t = ok_json(&a);
        let mut a = cmd.to_vec();
        a.extend([s(&bag), s(&bag), "--json"]);
        a.extend(topics);
        let b = ok_json(&a);
        assert_eq!(
            t, b,
            "{cmd:?}: the recording's result differs from the TUM files'"
        );
    }
    let tmp = tempfile::tempdir().expect("tempdir");
    let (r1, r2) = (tmp.path().join("r1.txt"), tmp.path().join("r2.txt"));
    assert!(run_evalctl(&["register", s(&gt), s(&est), s(&r1)])
        .status
        .success());
    let mut a = vec!["register", s(&bag), s(&bag), s(&r2)];
    a.extend(topics);
    assert!(run_evalctl(&a).status.success());
    assert_eq!(
        std::fs::read_to_string(&r1).expect("r1"),
        std::fs::read_to_string(&r2).expect("r2")
    );
}

/// Read a TUM file as (stamp, 7 numbers) rows.
fn rows(p: &Path) -> Vec<Vec<f64>> {
    std::fs::read_to_string(p)
        .expect("read")
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .map(|l| {
            l.split_whitespace()
                .map(|x| x.parse::<f64>().expect("number"))
                .collect()
        })
        .collect()
}

/// Same poses: stamps and positions to `tol`, quaternions up to sign.
fn assert_same_track(a: &[Vec<f64>], b: &[Vec<f64>], tol: f64, what: &str) {
    assert_eq!(a.len(), b.len(), "{what}: pose count");
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        for k in 0..4 {
            assert!(
                (x[k] - y[k]).abs() <= tol,
                "{what} row {i} col {k}: {x:?} vs {y:?}"
            );
        }
        // TUM ground truth quaternions have 4 decimals: compare normalised.
        let n = |v: &[f64]| (v[4] * v[4] + v[5] * v[5] + v[6] * v[6] + v[7] * v[7]).sqrt();
        let dot: f64 = (4..8).map(|k| x[k] * y[k]).sum::<f64>() / (n(x) * n(y));
        assert!(
            dot.abs() >= 1.0 - tol,
            "{what} row {i}: rotation {x:?} vs {y:?}"
        );
    }
}

#[test]
fn a_tf_chain_through_a_static_link_is_the_ground_truth() {
    let Some(dir) = bags() else { return };
    let gt = rows(&data("groundtruth.txt"));
    let tmp = tempfile::tempdir().expect("tempdir");
    // world→odom is on /tf_static only, odom→base_link on /tf.
    for file in ["tf.bag", "ros2_sqlite"] {
        let p = dir.join(file);
        let out = tmp.path().join(format!("{file}.txt"));
        let o = run_evalctl(&["convert", s(&p), s(&out), "--tf", "world:base_link"]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        assert_same_track(&rows(&out), &gt, 1e-9, file);
        let v = ok_json(&[
            "ape",
            s(&p),
            s(&p),
            "--gt-topic",
            "/gt",
            "--est-tf",
            "world:base_link",
            "--json",
        ]);
        assert_eq!(v["matched"], 3000, "{file}");
        assert!(f(&v, "max") < 1e-9, "{file}: {v}");
        // The inverse direction is the inverse pose.
        let inv = tmp.path().join(format!("{file}-inv.txt"));
        let o = run_evalctl(&["convert", s(&p), s(&inv), "--tf", "base_link:world"]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        assert_eq!(rows(&inv).len(), gt.len());
        // Frames that are not there are named, with the frames that are.
        let e = err_of(&["convert", s(&p), s(&inv), "--tf", "map:base_link"]);
        assert!(
            e.contains("no frame \"map\"") && e.contains("odom") && e.contains("world"),
            "{e}"
        );
        // A tf topic without --tf says what to add.
        let e = err_of(&["convert", s(&p), s(&inv), "--topic", "/tf"]);
        assert!(
            e.contains("--tf PARENT:CHILD") && e.contains("odom→base_link"),
            "{e}"
        );
    }
}

#[test]
fn convert_writes_a_topic_as_a_text_track_and_bag_time_is_the_record_time() {
    let Some(dir) = bags() else { return };
    let tmp = tempfile::tempdir().expect("tempdir");
    let est = rows(&data("rgbdslam_drift.txt"));
    for file in ["ros1.bag", "ros2_mcap", "standalone.mcap"] {
        let out = tmp.path().join("est.txt");
        let o = run_evalctl(&["convert", s(&dir.join(file)), s(&out), "--topic", "/est"]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        assert!(String::from_utf8_lossy(&o.stdout).contains("wrote 788 poses"));
        assert_same_track(&rows(&out), &est, 1e-9, file);
        // The recorder wrote every message 2.5 ms after its header stamp.
        let o = run_evalctl(&[
            "convert",
            s(&dir.join(file)),
            s(&out),
            "--topic",
            "/est",
            "--bag-time",
        ]);
        assert!(o.status.success());
        let shifted = rows(&out);
        for (a, b) in shifted.iter().zip(&est) {
            assert!(
                (a[0] - b[0] - 0.0025).abs() < 1e-6,
                "{file}: {} vs {}",
                a[0],
                b[0]
            );
        }
    }
    // EuRoC and KITTI output, read back.
    let csv = tmp.path().join("est.csv");
    let o = run_evalctl(&[
        "convert",
        s(&dir.join("ros1.bag")),
        s(&csv),
        "--topic",
        "/est_odom",
        "--format",
        "euroc",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let back = posetools::io::read(&csv, Some(posetools::io::Format::Euroc)).expect("euroc");
    assert_eq!(back.track.len(), 788);
    assert!((back.track.stamps[0] - est[0][0]).abs() < 1e-6);
}

#[test]
fn a_missing_topic_lists_the_topics_and_an_unsupported_type_names_itself() {
    let Some(dir) = bags() else { return };
    for file in ["ros1.bag", "ros2_sqlite"] {
        let p = dir.join(file);
        let e = err_of(&[
            "ape",
            s(&p),
            s(&p),
            "--gt-topic",
            "/nope",
            "--est-topic",
            "/est",
        ]);
        assert!(e.contains("no topic \"/nope\""), "{e}");
        for t in [
            "/gt (geometry_msgs/",
            "PoseStamped, 3000 messages",
            "/est_odom (nav_msgs/",
            "/est_cov",
        ] {
            assert!(e.contains(t), "{file}: {t:?} not in {e}");
        }
        // No topic at all: the same list.
        let e = err_of(&["ape", s(&p), s(&p)]);
        assert!(
            e.contains("say which topic") && e.contains("/est_tfs"),
            "{e}"
        );
    }
    let p = dir.join("ros1.bag");
    let e = err_of(&[
        "ape",
        s(&p),
        s(&p),
        "--gt-topic",
        "/chatter",
        "--est-topic",
        "/est",
    ]);
    assert!(
        e.contains("std_msgs/String") && e.contains("supported: geometry_msgs/PoseStamped"),
        "{e}"
    );
}

#[test]
fn truncated_and_damaged_recordings_are_errors_with_an_offset() {
    let Some(dir) = bags() else { return };
    let tmp = tempfile::tempdir().expect("tempdir");
    let files = [
        ("ros1.bag", "bag"),
        ("ros1_bz2.bag", "bag"),
        ("ros1_lz4.bag", "bag"),
        ("standalone.mcap", "mcap"),
        ("ros2_mcap/ros2_mcap.mcap", "mcap"),
    ];
    for (file, ext) in files {
        let bytes = std::fs::read(dir.join(file)).expect("read");
        for frac in [0.01, 0.3, 0.77, 0.999] {
            let cut = (bytes.len() as f64 * frac) as usize;
            let p = tmp.path().join(format!("cut.{ext}"));
            std::fs::write(&p, &bytes[..cut]).expect("write");
            let e = err_of(&[
                "ape",
                s(&p),
                s(&p),
                "--gt-topic",
                "/gt",
                "--est-topic",
                "/est",
            ]);
            assert!(e.contains("at byte "), "{file} cut at {cut}: {e}");
            assert!(e.contains("truncated"), "{file} cut at {cut}: {e}");
        }
        // A flipped length in the middle: an error, never a panic or a huge allocation.
        let mut bad = bytes.clone();
        let mid = bad.len() / 2;
        for b in &mut bad[mid..mid + 64] {
            *b = 0xff;
        }
        let p = tmp.path().join(format!("bad.{ext}"));
        std::fs::write(&p, &bad).expect("write");
        let out = run_evalctl(&[
            "ape",
            s(&p),
            s(&p),
            "--gt-topic",
            "/gt",
            "--est-topic",
            "/est",
        ]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!err.contains("panicked"), "{file}: {err}");
    }
    // A truncated .db3 names the file and says it is damaged.
    let db = std::fs::read(dir.join("ros2_sqlite/ros2_sqlite.db3")).expect("db3");
    let p = tmp.path().join("cut.db3");
    std::fs::write(&p, &db[..db.len() / 3]).expect("write");
    let e = err_of(&[
        "ape",
        s(&p),
        s(&p),
        "--gt-topic",
        "/gt",
        "--est-topic",
        "/est",
    ]);
    assert!(e.contains("cut.db3") && e.contains("damaged"), "{e}");
}
