//! End-to-end tests of the built-in default (drive the real `evalctl` binary).
//!
//! - the renderer: a scene point of known colour lands at the pixel its
//!   ground-truth pose and the intrinsics project it to, with the right depth;
//! - the vocabulary trainer: a trained file loads back with its declared k, L
//!   and node count (parsed here independently of evalctl's own parser);
//! - `evalctl demo`: ORB-SLAM3 mono and RGB-D on the synthetic room, through
//!   the run pipeline, meet the accuracy bounds;
//! - the same pipeline on the real KITTI frames of `../shared/data`.
//!
//! The ORB-SLAM3 tests install the pinned wheel into evalctl's managed
//! environment on first use (the default cache, shared by the tests) and run
//! one at a time (every test here holds `HEAVY`): realtime pacing on 2 cores
//! must not compete with a renderer or another ORB-SLAM3.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::Mutex;

use nalgebra::{Quaternion, UnitQuaternion, Vector3};

static HEAVY: Mutex<()> = Mutex::new(());

fn evalctl() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_evalctl"));
    c.current_dir(repo());
    c
}

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn run_ok(c: &mut Command) -> String {
    let out = c.output().expect("start evalctl");
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(
        out.status.success(),
        "{c:?} failed: {}\nstdout:\n{stdout}\nstderr:\n{}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    stdout
}

fn read_png(path: &Path) -> (png::OutputInfo, Vec<u8>) {
    let dec = png::Decoder::new(std::fs::File::open(path).expect("open png"));
    let mut reader = dec.read_info().expect("png header");
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).expect("png data");
    buf.truncate(info.buffer_size());
    (info, buf)
}

#[test]
fn rendered_marker_lands_at_its_projected_pixel() {
    let _g = HEAVY.lock().unwrap_or_else(|e| e.into_inner());
    let tmp = tempfile::tempdir().expect("tempdir");
    let seq = tmp.path().join("room");
    run_ok(
        evalctl()
            .args([
                "synth", "--seed", "5", "--frames", "80", "--fps", "4", "--noise", "0", "--out",
            ])
            .arg(&seq),
    );
    let info: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(seq.join("synth.json")).expect("synth.json"))
            .expect("json");
    let calib = std::fs::read_to_string(seq.join("calibration.yaml")).expect("calibration");
    let get = |k: &str| -> f64 {
        calib
            .lines()
            .find_map(|l| l.strip_prefix(&format!("{k}: ")))
            .and_then(|v| v.trim().parse().ok())
            .unwrap_or_else(|| panic!("{k} in calibration.yaml"))
    };
    let (fx, fy, cx, cy, w, h, factor) = (
        get("fx"),
        get("fy"),
        get("cx"),
        get("cy"),
        get("width"),
        get("height"),
        get("depth_factor"),
    );
    let gt = std::fs::read_to_string(seq.join("groundtruth.txt")).expect("groundtruth");
    let markers = info["markers"].as_array().expect("markers");
    assert!(markers.len() >= 3);
    let mut checked = 0;
    for (k, line) in gt.lines().enumerate() {
        let v: Vec<f64> = line
            .split_whitespace()
            .map(|x| x.parse().expect("number"))
            .collect();
        let t = Vector3::new(v[1], v[2], v[3]);
        let q = UnitQuaternion::from_quaternion(Quaternion::new(v[7], v[4], v[5], v[6]));
        for m in markers {
            let c: Vec<f64> = m["centre"]
                .as_array()
                .expect("centre")
                .iter()
                .map(|x| x.as_f64().expect("f"))
                .collect();
            let colour: Vec<u8> = m["colour"]
                .as_array()
                .expect("colour")
                .iter()
                .map(|x| x.as_u64().expect("u") as u8)
                .collect();
            // camera-to-world pose: p_cam = R^T (p_world - t)
            let pc = q.inverse() * (Vector3::new(c[0], c[1], c[2]) - t);
            if pc.z < 0.3 {
                continue;
            }
            let (u, vv) = (fx * pc.x / pc.z + cx, fy * pc.y / pc.z + cy);
            if u < 3.0 || vv < 3.0 || u > w - 4.0 || vv > h - 4.0 {
                continue;
            }
            let (px, py) = (u.round() as usize, vv.round() as usize);
            let (ri, rgb) = read_png(&seq.join(format!("rgb/{k:06}.png")));
            let (_, depth) = read_png(&seq.join(format!("depth/{k:06}.png")));
            let at = (py * ri.width as usize + px) * 3;
            let got = &rgb[at..at + 3];
            for ch in 0..3 {
                assert!(
                    (got[ch] as i32 - colour[ch] as i32).abs() <= 40,
                    "frame {k}: marker {c:?} projects to ({u:.1}, {vv:.1}) whose colour is {got:?}, expected {colour:?}"
                );
            }
            let di = 2 * (py * ri.width as usize + px);
            let d = u16::from_be_bytes([depth[di], depth[di + 1]]) as f64 / factor;
            assert!(
                (d - pc.z).abs() < 0.01,
                "frame {k}: depth {d} at the marker's pixel, expected {}",
                pc.z
            );
            checked += 1;
        }
    }
    assert!(
        checked >= 5,
        "only {checked} marker sightings: the test checked too little"
    );
}

#[test]
fn synthetic_sequences_are_deterministic_for_a_seed() {
    let _g = HEAVY.lock().unwrap_or_else(|e| e.into_inner());
    let tmp = tempfile::tempdir().expect("tempdir");
    for name in ["a", "b"] {
        run_ok(
            evalctl()
                .args([
                    "synth",
                    "--seed",
                    "9",
                    "--frames",
                    "3",
                    "--resolution",
                    "160x120",
                    "--motion-blur",
                    "0.5",
                    "--out",
                ])
                .arg(tmp.path().join(name)),
        );
    }
    for f in [
        "rgb/000002.png",
        "depth/000001.png",
        "groundtruth.txt",
        "rgb.txt",
    ] {
        let a = std::fs::read(tmp.path().join("a").join(f)).expect("a");
        let b = std::fs::read(tmp.path().join("b").join(f)).expect("b");
        assert!(a == b, "{f} differs between two renders of the same seed");
    }
}

/// An independent reading of the DBoW2 text format (ENVIRONMENT.md).
fn parse_vocabulary(path: &Path) -> (usize, usize, usize, usize, usize) {
    let text = std::fs::read_to_string(path).expect("vocabulary");
    let mut lines = text.split('\n');
    let head: Vec<usize> = lines
        .next()
        .expect("header")
        .split_whitespace()
        .map(|x| x.parse().expect("int"))
        .collect();
    let mut depth = vec![0usize];
    let (mut words, mut max_depth) = (0, 0);
    for line in lines {
        let f: Vec<&str> = line.split_whitespace().collect();
        assert_eq!(f.len(), 35, "node line {line:?}");
        let parent: usize = f[0].parse().expect("parent");
        assert!(
            parent < depth.len(),
            "parent {parent} after child {}",
            depth.len()
        );
        let d = depth[parent] + 1;
        depth.push(d);
        if f[1] == "1" {
            words += 1;
            max_depth = max_depth.max(d);
            assert!(
                f[34].parse::<f64>().expect("weight") > 0.0,
                "IDF floored above 0"
            );
        }
    }
    (head[0], head[1], depth.len() - 1, words, max_depth)
}

#[test]
fn trained_vocabulary_loads_back_with_declared_k_l_and_nodes() {
    let _g = HEAVY.lock().unwrap_or_else(|e| e.into_inner());
    let tmp = tempfile::tempdir().expect("tempdir");
    let out = tmp.path().join("voc.txt");
    let stdout = run_ok(
        evalctl()
            .args(["vocab", "train", "--synthetic-frames", "24", "--out"])
            .arg(&out),
    );
    let meta: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(tmp.path().join("voc.json")).expect("voc.json"),
    )
    .expect("json");
    let (k, l, nodes, words, depth) = parse_vocabulary(&out);
    assert_eq!((k, l), (10, 6));
    assert_eq!(meta["info"]["k"], 10);
    assert_eq!(meta["info"]["levels"], 6);
    assert_eq!(meta["info"]["nodes"].as_u64(), Some(nodes as u64));
    assert_eq!(meta["info"]["words"].as_u64(), Some(words as u64));
    assert_eq!(depth, 6, "a 24-frame training set fills the tree to L");
    assert!(words > 10_000, "{words} words");
    assert!(stdout.contains(&format!("nodes={nodes}")), "{stdout}");
}

fn metrics_of(results: &Path, dataset: &str, algorithm: &str) -> Vec<serde_json::Value> {
    let mut out = Vec::new();
    let base = results.join(dataset);
    for seq in std::fs::read_dir(&base).expect("results/dataset") {
        let dir = seq.expect("entry").path().join(algorithm);
        let Ok(runs) = std::fs::read_dir(&dir) else {
            continue;
        };
        for r in runs {
            let m = r.expect("run").path().join("analysis/metrics.json");
            if let Ok(text) = std::fs::read_to_string(&m) {
                out.push(serde_json::from_str(&text).expect("metrics.json"));
            }
        }
    }
    out
}

#[test]
fn demo_tracks_the_synthetic_room_with_orb_slam3_mono_and_rgbd() {
    let _g = HEAVY.lock().unwrap_or_else(|e| e.into_inner());
    let tmp = tempfile::tempdir().expect("tempdir");
    let (results, data) = (tmp.path().join("results"), tmp.path().join("data"));
    let stdout = run_ok(
        evalctl()
            .arg("demo")
            .arg("--results")
            .arg(&results)
            .arg("--data-root")
            .arg(&data),
    );
    assert!(
        stdout.contains("orb_slam3_mono") && stdout.contains("orb_slam3_rgbd"),
        "{stdout}"
    );
    assert!(stdout.contains("report: "), "{stdout}");
    assert!(results.join("reports/demo/summary.md").is_file());
    assert!(results.join("reports/demo/report.html").is_file());
    for (algo, alignment) in [("orb_slam3_mono", "sim3"), ("orb_slam3_rgbd", "se3")] {
        let ms = metrics_of(&results, "synthetic", algo);
        assert_eq!(ms.len(), 3, "{algo}: three analysed trials");
        for m in &ms {
            assert_eq!(m["alignment"], alignment);
            let m1 = m["m1"].as_f64().expect("m1");
            let ate = m["ate"]["rmse"].as_f64().expect("ate");
            let path = m["path_length"].as_f64().expect("path length");
            assert!(m1 >= 0.90, "{algo}: tracked {m1}");
            assert!(ate <= 0.01 * path, "{algo}: ATE {ate} m on a {path} m path");
            for k in ["m2_u1", "m2_u2", "m3", "m3_star", "m4", "m5"] {
                assert!(m[k].is_number(), "{algo}: {k} in {m}");
            }
        }
    }
}

#[test]
fn kitti07_first160_tracks_in_at_least_9_of_10_trials() {
    let _g = HEAVY.lock().unwrap_or_else(|e| e.into_inner());
    let tmp = tempfile::tempdir().expect("tempdir");
    let (results, data) = (tmp.path().join("results"), tmp.path().join("data"));
    run_ok(
        evalctl()
            .args([
                "demo",
                "--dataset",
                "kitti_local",
                "--sequence",
                "kitti07_first160",
            ])
            .args([
                "--algo",
                "orb_slam3_mono",
                "--trials",
                "10",
                "--report",
                "kitti",
            ])
            .arg("--results")
            .arg(&results)
            .arg("--data-root")
            .arg(&data),
    );
    let ms = metrics_of(&results, "kitti_local", "orb_slam3_mono");
    assert_eq!(ms.len(), 10, "ten analysed trials");
    let mut good = 0;
    for m in &ms {
        for k in ["m1", "m2_u1", "m2_u2", "m3", "m3_star", "m4", "m5"] {
            assert!(m[k].is_number(), "{k} in {m}");
        }
        assert!(
            m.get("m6").is_some(),
            "m6 reported (null = never converged)"
        );
        let (m1, ate) = (
            m["m1"].as_f64().expect("m1"),
            m["ate"]["rmse"].as_f64().expect("ate"),
        );
        if m1 >= 0.95 && ate <= 0.01 * 90.6 {
            good += 1;
        }
    }
    assert!(
        good >= 9,
        "{good}/10 trials tracked ≥ 95 % with ATE ≤ 0.906 m: {ms:?}"
    );
}

#[test]
fn colmap_sfm_registers_the_synthetic_room() {
    let _g = HEAVY.lock().unwrap_or_else(|e| e.into_inner());
    let tmp = tempfile::tempdir().expect("tempdir");
    let seq = tmp.path().join("room");
    let out = tmp.path().join("out");
    std::fs::create_dir_all(&out).expect("out dir");
    run_ok(
        evalctl()
            .args([
                "synth", "--seed", "4", "--frames", "60", "--fps", "5", "--out",
            ])
            .arg(&seq),
    );
    run_ok(evalctl().args(["algorithms", "install", "colmap_sfm"]));
    let params = tmp.path().join("params.yaml");
    std::fs::write(&params, "every: 3\nmax_images: 20\n").expect("params");
    // The runner API directly (the run pipeline is exercised by the ORB-SLAM3 tests).
    let runner = repo().join("runners/colmap_sfm/run");
    let run = Command::new(&runner)
        .arg(&seq)
        .arg(seq.join("calibration.yaml"))
        .arg(&out)
        .arg(&params)
        .output()
        .expect("start the colmap runner");
    assert!(
        run.status.success(),
        "colmap runner: {}\n{}",
        run.status,
        String::from_utf8_lossy(&run.stderr)
    );
    let ape = run_ok(
        evalctl()
            .arg("ape")
            .arg(seq.join("groundtruth.txt"))
            .arg(out.join("poses.txt"))
            .args(["--align", "sim3", "--json"]),
    );
    let ape: serde_json::Value = serde_json::from_str(&ape).expect("ape json");
    let info: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(seq.join("synth.json")).expect("synth.json"))
            .expect("json");
    let path = info["path_length"].as_f64().expect("path length");
    let (n, rmse) = (
        ape["n"].as_u64().expect("n"),
        ape["rmse"].as_f64().expect("rmse"),
    );
    assert!(n >= 18, "{n} of 20 images registered");
    assert!(rmse <= 0.01 * path, "ATE {rmse} m on a {path} m path");
}
