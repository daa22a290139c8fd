//! End-to-end tests of the built-in default (drive the real `evalctl` binary).
//!
//! - the renderer: a scene point of known colour lands at the pixel its
//!   ground-truth pose and the intrinsics project it to, with the right depth;
//! - the vocabulary trainer: a trained file loads back with its declared k, L
//!   and node count (parsed here independently of evalctl's own parser);
//! - `evalctl demo`: ORB-SLAM3 mono and RGB-D on the synthetic room, through
//!   the run pipeline, meet the demo's accuracy bounds;
//! - the same pipeline on the real KITTI frames of `../shared/data`;
//! - the official vocabulary asset against a real HTTP server on 127.0.0.1
//!   (tests/support/http_server.rs): fetched through a failing mirror,
//!   verified, extracted, checked and locked; corrupted bytes or the wrong
//!   shape rejected with nothing installed; an unreachable server falls back to
//!   training (auto) or fails (official); and the vocabulary's sha256 enters
//!   the run key. None of these runs ORB-SLAM3.
//!
//! The ORB-SLAM3 tests install the pinned wheel into evalctl's managed
//! environment on first use (the default cache, shared by the tests) and run
//! one at a time (every test here holds `HEAVY`): realtime pacing on 2 cores
//! must not compete with a renderer or another ORB-SLAM3.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::Mutex;

use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use sha2::{Digest, Sha256};

use crate::support::archives::tar_gz_of_files;
use crate::support::bin::{evalctl, evalctl_in, interrupt, outcome};
use crate::support::checkout::repo;
use crate::support::http_server;
use crate::support::results as results_fixture;
use crate::support::shared;
use http_server::{Resource, Server};

static HEAVY: Mutex<()> = Mutex::new(());

/// Every path under `dir` with its size (sorted), `None` when it does not exist:
/// the checkout's `results/` and `data/` before and after a command.
fn listing(dir: &Path) -> Option<Vec<(PathBuf, u64)>> {
    fn go(root: &Path, dir: &Path, out: &mut Vec<(PathBuf, u64)>) {
        for e in std::fs::read_dir(dir).expect("read_dir").flatten() {
            let m = e.metadata().expect("metadata");
            out.push((e.path().strip_prefix(root).unwrap().to_path_buf(), m.len()));
            if m.is_dir() {
                go(root, &e.path(), out);
            }
        }
    }
    dir.exists().then(|| {
        let mut v = Vec::new();
        go(dir, dir, &mut v);
        v.sort();
        v
    })
}

/// The checkout's results and data folders, as [`listing`]s.
fn checkout_state() -> [Option<Vec<(PathBuf, u64)>>; 2] {
    [
        listing(&repo().join("results")),
        listing(&repo().join("data")),
    ]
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
        evalctl_in(&repo())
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
            evalctl_in(&repo())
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

/// An independent reading of the DBoW2 text format (the one algos/vocab.rs parses).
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
        evalctl_in(&repo())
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

/// (started, ended) of every run under `<results>/<dataset>`, from run.json.
fn run_spans(dataset_dir: &Path) -> Vec<(f64, f64)> {
    let stamp = |v: &serde_json::Value| {
        let s = v.as_str().expect("an RFC 3339 time");
        let t = chrono::DateTime::parse_from_rfc3339(s).expect("RFC 3339");
        t.timestamp() as f64 + f64::from(t.timestamp_subsec_nanos()) * 1e-9
    };
    let mut out = Vec::new();
    for seq in std::fs::read_dir(dataset_dir)
        .expect("dataset dir")
        .flatten()
    {
        for algo in std::fs::read_dir(seq.path())
            .expect("sequence dir")
            .flatten()
        {
            for run in std::fs::read_dir(algo.path())
                .expect("algorithm dir")
                .flatten()
            {
                let Ok(text) = std::fs::read_to_string(run.path().join("run.json")) else {
                    continue;
                };
                let j: serde_json::Value = serde_json::from_str(&text).expect("run.json");
                out.push((
                    stamp(&j["timings"]["started_at"]),
                    stamp(&j["timings"]["ended_at"]),
                ));
            }
        }
    }
    out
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

/// The demo's `report.html`: a run page per run and the
/// sequence page, each linked from it; the 95 % bootstrap CI of each
/// algorithm's median ATE rmse — recomputed here from the runs' metrics.json —
/// and the tie of the two algorithms, which three trials each cannot separate
/// (the smallest two-sided exact Mann–Whitney p of 3 vs 3 trials is 2/20 = 0.1
/// > α = 0.05).
fn demo_report_has_pages_confidence_and_ties(results: &Path) {
    use evalctl::report::{confidence, pages, MetricId};
    use posetools::significance::{bootstrap_median_ci, BOOTSTRAP_RESAMPLES, BOOTSTRAP_SEED};
    let dir = results.join("reports/demo");
    let html = std::fs::read_to_string(dir.join("report.html")).expect("report.html");
    let seq_page = pages::sequence_page("synthetic", "room_s1_300f_30hz");
    assert!(
        html.contains(&format!("data-sequence-page href=\"{seq_page}\"")),
        "report.html does not link {seq_page}"
    );
    let seq_html = std::fs::read_to_string(dir.join(&seq_page)).expect("the sequence page");
    for algo in ["orb_slam3_mono", "orb_slam3_rgbd"] {
        assert!(seq_html.contains(algo), "{seq_page} lacks {algo}");
        let ms = metrics_of(results, "synthetic", algo);
        assert_eq!(ms.len(), 3, "{algo}");
        for m in &ms {
            let key = m["run_key"].as_str().expect("run_key");
            let page = pages::run_page(key);
            assert!(
                html.contains(&format!("data-run-page href=\"{page}\"")),
                "report.html does not link {page}"
            );
            let run_html = std::fs::read_to_string(dir.join(&page)).expect("a run page");
            assert!(run_html.contains(key) && run_html.contains(algo), "{page}");
        }
        let ate: Vec<f64> = ms
            .iter()
            .map(|m| m["ate"]["rmse"].as_f64().expect("ate"))
            .collect();
        let median = posetools::stats::median(&ate);
        let ci = bootstrap_median_ci(&ate, 0.95, BOOTSTRAP_RESAMPLES, BOOTSTRAP_SEED).expect("ci");
        let (lo, hi) = ate
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                (a.min(v), b.max(v))
            });
        assert!(lo <= ci.lo && ci.lo <= median && median <= ci.hi && ci.hi <= hi);
        let ci_text = confidence::value_ci_text(MetricId::AteRmse, Some(median), Some(ci));
        // The sequence table's confidence row: a rank (Welch's t on log ATE decides with 3
        // trials each; rows it cannot separate share rank 1), the CI of the median ATE.
        let row = format!("<tr data-algorithm=\"{algo}\" data-tied=");
        let at = html
            .find(&row)
            .unwrap_or_else(|| panic!("no confidence row of {algo} in report.html"));
        let head = &html[at..at + html[at..].find("</td>").expect("rank cell")];
        let rank_ok = if head.contains("data-tied=\"true\"") {
            head.ends_with("<td>1 (tied)")
        } else if head.contains("data-undecidable=\"true\"") {
            head.ends_with("<td>1 (undecidable)")
        } else {
            head.ends_with("<td>1") || head.ends_with("<td>2")
        };
        assert!(rank_ok, "{algo}: {head}");
        let end = at + html[at..].find("</tr>").expect("row end");
        assert!(
            html[at..end].contains(&ci_text),
            "{algo}: the row {} lacks the median ATE with its CI {ci_text}",
            &html[at..end]
        );
    }
    assert!(html.contains("95 % bootstrap CI"), "no CI caption");
}

#[test]
fn demo_tracks_the_synthetic_room_with_orb_slam3_mono_and_rgbd() {
    let _g = HEAVY.lock().unwrap_or_else(|e| e.into_inner());
    // From an empty folder, as after `cargo install`: the manifests and
    // runners built into evalctl, results and data in the working directory,
    // nothing read from or written to the checkout.
    let tmp = tempfile::tempdir().expect("tempdir");
    let (results, data) = (tmp.path().join("results"), tmp.path().join("data"));
    let before = checkout_state();
    let out = evalctl_in(&repo())
        .arg("demo")
        .current_dir(tmp.path())
        .output()
        .expect("start evalctl");
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "stdout:\n{stdout}\nstderr:\n{stderr}");
    assert!(
        stderr.contains("manifests: built into evalctl "),
        "{stderr}"
    );
    assert_eq!(checkout_state(), before, "the demo wrote into the checkout");
    assert!(
        stdout.contains("orb_slam3_mono") && stdout.contains("orb_slam3_rgbd"),
        "{stdout}"
    );
    let report = results.join("reports/demo/report.html");
    assert!(
        stdout.contains(&format!("report: {}", report.display())),
        "{stdout}"
    );
    assert!(data.join("synthetic/room_s1_300f_30hz").is_dir());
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
    let summary = std::fs::read_to_string(results.join("reports/demo/summary.md")).expect("md");
    assert_eq!(summary.matches(" | 3/3 | ").count(), 2, "{summary}");
    demo_report_has_pages_confidence_and_ties(&results);
    // Two runs at a time where there are two cores (the demo's default --jobs).
    if evalctl::demo::default_jobs() >= 2 {
        let spans = run_spans(&results.join("synthetic"));
        assert_eq!(spans.len(), 6, "{spans:?}");
        let overlap = spans
            .iter()
            .enumerate()
            .any(|(i, a)| spans[i + 1..].iter().any(|b| a.0 < b.1 && b.0 < a.1));
        assert!(overlap, "no two runs ran at the same time: {spans:?}");
    }

    // A run of an earlier configuration (another build identity: e.g. another
    // vocabulary) left in the tree must not be mixed into the demo's figures.
    let algo_dir = results.join("synthetic/room_s1_300f_30hz/orb_slam3_mono");
    let first = std::fs::read_dir(&algo_dir)
        .expect("runs")
        .next()
        .expect("one run")
        .expect("entry")
        .path();
    results_fixture::plant_stale_run(&algo_dir, &first);
    let again = run_ok(evalctl_in(&repo()).arg("demo").current_dir(tmp.path()));
    let summary = std::fs::read_to_string(results.join("reports/demo/summary.md")).expect("md");
    assert_eq!(
        summary.matches(" | 3/3 | ").count(),
        2,
        "{summary}\n{again}"
    );
    let html = std::fs::read_to_string(results.join("reports/demo/report.html")).expect("html");
    assert!(
        !html.contains(results_fixture::STALE_KEY),
        "the stale run is in the report"
    );
}

#[test]
fn kitti07_first160_tracks_in_at_least_9_of_10_trials() {
    let _g = HEAVY.lock().unwrap_or_else(|e| e.into_inner());
    let tmp = tempfile::tempdir().expect("tempdir");
    let (results, data) = (tmp.path().join("results"), tmp.path().join("data"));
    // docs/demo.md's pair: `datasets add` the shared fixture (outside the
    // repository, so not in the shipped manifest), then `demo` it. The
    // manifest is a copy of the shipped one so the repository stays untouched.
    let manifest = tmp.path().join("datasets.yaml");
    std::fs::copy(repo().join("datasets.yaml"), &manifest).expect("copy datasets.yaml");
    let fixture = shared::data_file("kitti07_first160");
    run_ok(
        evalctl_in(&repo())
            .args(["datasets", "add", "kitti_local", "--path"])
            .arg(&fixture)
            .args([
                "--camera",
                "707.0912,707.0912,601.8873,183.1104",
                "--fps",
                "10",
            ])
            .arg("--manifest")
            .arg(&manifest),
    );
    run_ok(
        evalctl_in(&repo())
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
                // One run at a time: starved of CPU, ORB-SLAM3's local mapping
                // falls behind and can lose the map at the first sharp turn (docs/demo.md).
                "--jobs",
                "1",
                "--report",
                "kitti",
            ])
            .arg("--results")
            .arg(&results)
            .arg("--data-root")
            .arg(&data)
            .arg("--manifest")
            .arg(&manifest),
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
        evalctl_in(&repo())
            .args([
                "synth", "--seed", "4", "--frames", "60", "--fps", "5", "--out",
            ])
            .arg(&seq),
    );
    run_ok(evalctl_in(&repo()).args(["algorithms", "install", "colmap_sfm"]));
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
        evalctl_in(&repo())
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

// ---------------------------------------------------------------- vocabulary assets

/// A small, valid DBoW2 text vocabulary: k = 10, L = `levels`, full tree, IDF
/// weights > 0, descriptor bytes from `seed` (splitmix64).
fn small_vocabulary(seed: u64, levels: u32) -> String {
    let mut lines = vec![format!("10 {levels}  0 0")];
    let mut word = 0u64;
    let (mut parents, mut next_id) = (vec![0usize], 1usize);
    for depth in 1..=levels {
        let mut level = Vec::new();
        for &p in &parents {
            for _ in 0..10 {
                let leaf = depth == levels;
                let bytes: Vec<String> = (0..32)
                    .map(|j| {
                        (http_server::splitmix64(seed * 1_000_003 + word * 32 + j) % 256)
                            .to_string()
                    })
                    .collect();
                word += 1;
                let w = if leaf {
                    0.5 + (word % 7) as f64 * 0.25
                } else {
                    0.0
                };
                lines.push(format!("{p} {} {} {w}", leaf as u8, bytes.join(" ")));
                level.push(next_id);
                next_id += 1;
            }
        }
        parents = level;
    }
    lines.join("\n")
}

fn sha256_hex(b: &[u8]) -> String {
    hex::encode(Sha256::digest(b))
}

/// An algorithms.yaml in `dir` with the ORB-SLAM3 runner of this repository
/// and an official-vocabulary asset at `urls`.
fn vocab_manifest(dir: &Path, urls: &[String], levels: u32, nodes: Option<usize>) -> PathBuf {
    std::fs::create_dir_all(dir).expect("manifest dir");
    let runner = repo().join("runners/orb_slam3/run");
    let runner = std::path::absolute(&runner).expect("absolute runner");
    let nodes = nodes.map(|n| format!(", nodes: {n}")).unwrap_or_default();
    let text = format!(
        "algorithms:\n  orb_slam3_mono:\n    description: test\n    sensor: mono\n    executors: [local]\n    \
         local: {{command: [{}]}}\n    parameters: {{sensor: mono}}\n    assets:\n      vocabulary:\n        \
         kind: orb_vocabulary\n        urls: [{}]\n        member: ORBvoc.txt\n        \
         expect: {{k: 10, levels: {levels}{nodes}}}\n",
        runner.display(),
        urls.join(", ")
    );
    let p = dir.join("algorithms.yaml");
    std::fs::write(&p, text).expect("write manifest");
    p
}

fn json(p: &Path) -> serde_json::Value {
    serde_json::from_str(
        &std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display())),
    )
    .expect("json")
}

#[test]
fn official_vocabulary_asset_is_fetched_verified_extracted_and_locked() {
    let _g = HEAVY.lock().unwrap_or_else(|e| e.into_inner());
    let tmp = tempfile::tempdir().expect("tempdir");
    let text = small_vocabulary(1, 2);
    let tgz = tar_gz_of_files(&[
        ("README.txt".into(), b"not the vocabulary".to_vec()),
        ("ORBvoc.txt".into(), text.clone().into_bytes()),
    ]);
    let server = Server::start();
    server.put("/uz/ORBvoc.txt.tar.gz", Resource::bytes(tgz.clone()));
    // The first mirror answers 404: the second one must be used.
    let urls = [
        server.url("/gone/ORBvoc.txt.tar.gz"),
        server.url("/uz/ORBvoc.txt.tar.gz"),
    ];
    let mdir = tmp.path().join("m");
    let manifest = vocab_manifest(&mdir, &urls, 2, Some(110));
    let out = tmp.path().join("a/ORBvoc.txt");
    let stdout = run_ok(
        evalctl_in(&repo())
            .args(["vocab", "fetch", "--manifest"])
            .arg(&manifest)
            .arg("--out")
            .arg(&out),
    );
    assert_eq!(std::fs::read_to_string(&out).expect("installed"), text);
    let rec = json(&tmp.path().join("a/ORBvoc.json"));
    assert_eq!(rec["origin"], "official");
    assert_eq!(rec["url"], urls[1].as_str());
    assert_eq!(rec["sha256"], sha256_hex(text.as_bytes()).as_str());
    assert_eq!(rec["archive_sha256"], sha256_hex(&tgz).as_str());
    assert_eq!(
        (
            &rec["info"]["k"],
            &rec["info"]["levels"],
            &rec["info"]["nodes"],
            &rec["info"]["words"]
        ),
        (
            &serde_json::json!(10),
            &serde_json::json!(2),
            &serde_json::json!(110),
            &serde_json::json!(100)
        )
    );
    assert!(
        stdout.contains("official") && stdout.contains(&sha256_hex(text.as_bytes())),
        "{stdout}"
    );
    // Trust on first use: size and sha256 of the archive recorded beside the manifest.
    let lock = json(&mdir.join("algorithms.lock"));
    let entry = &lock["files"]["assets/ORBvoc.txt.tar.gz"];
    assert_eq!(entry["size"].as_u64(), Some(tgz.len() as u64));
    assert_eq!(entry["sha256"], sha256_hex(&tgz).as_str());
    let served = server.log();
    assert_eq!(
        served.iter().map(|s| s.status).collect::<Vec<_>>(),
        vec![404, 200],
        "{served:?}"
    );

    // A cached official vocabulary is used as it is, without a request.
    for source in ["auto", "official"] {
        let stdout = run_ok(
            evalctl_in(&repo())
                .args(["vocab", "ensure", "--source", source, "--manifest"])
                .arg(&manifest)
                .arg("--out")
                .arg(&out),
        );
        assert!(stdout.contains("official ORBvoc.txt"), "{stdout}");
    }
    assert_eq!(
        server.log().len(),
        2,
        "no new request for a cached vocabulary"
    );

    // The wrong shape (the manifest expects L = 6) is refused; nothing is installed.
    let m2 = vocab_manifest(&tmp.path().join("m2"), &urls[1..], 6, None);
    let bad = tmp.path().join("c/ORBvoc.txt");
    let (ok, _, stderr) = outcome(
        evalctl_in(&repo())
            .args(["vocab", "fetch", "--manifest"])
            .arg(&m2)
            .arg("--out")
            .arg(&bad),
    );
    assert!(
        !ok && stderr.contains("k=10 L=2") && stderr.contains("expects k=10 L=6"),
        "{stderr}"
    );
    assert!(!bad.exists() && !bad.with_extension("json").exists());
    // ... and a download that fails the checks is not what trust on first use records.
    assert!(
        !tmp.path().join("m2/algorithms.lock").exists(),
        "no digest recorded for a rejected download"
    );
    assert!(!tmp.path().join("c/downloads/ORBvoc.txt.tar.gz").exists());

    // Corrupted bytes differ from the locked digest: discarded, nothing at
    // the final path, no partial download left, the lock unchanged — and with
    // source `official` no training happens either.
    server.update("/uz/ORBvoc.txt.tar.gz", |r| r.faults.corrupt_at = Some(100));
    let out2 = tmp.path().join("b/ORBvoc.txt");
    for args in [
        vec!["vocab", "fetch"],
        vec!["vocab", "ensure", "--source", "official"],
    ] {
        let (ok, _, stderr) = outcome(
            evalctl_in(&repo())
                .args(&args)
                .arg("--manifest")
                .arg(&manifest)
                .arg("--out")
                .arg(&out2),
        );
        assert!(!ok, "{args:?} must fail on corrupted bytes");
        assert!(
            stderr.contains("sha256 mismatch") && stderr.contains(&sha256_hex(&tgz)),
            "{stderr}"
        );
        assert!(!out2.exists() && !out2.with_extension("json").exists());
        let leftovers: Vec<_> = std::fs::read_dir(tmp.path().join("b/downloads"))
            .map(|d| d.flatten().map(|e| e.file_name()).collect())
            .unwrap_or_default();
        assert!(leftovers.is_empty(), "{leftovers:?}");
    }
    assert_eq!(
        json(&mdir.join("algorithms.lock")),
        lock,
        "the lock keeps the first digest"
    );
    // Even --update-lock does not record bytes that fail the checks ...
    let fetch_update = |out: &Path| {
        outcome(
            evalctl_in(&repo())
                .args(["vocab", "fetch", "--update-lock", "--manifest"])
                .arg(&manifest)
                .arg("--out")
                .arg(out),
        )
    };
    let (ok, _, stderr) = fetch_update(&out2);
    assert!(!ok && !out2.exists(), "{stderr}");
    assert_eq!(json(&mdir.join("algorithms.lock")), lock);
    // ... but accepts a changed upstream that passes them.
    let text3 = small_vocabulary(3, 2);
    let tgz3 = tar_gz_of_files(&[("ORBvoc.txt".into(), text3.clone().into_bytes())]);
    server.put("/uz/ORBvoc.txt.tar.gz", Resource::bytes(tgz3.clone()));
    let (ok, _, stderr) = outcome(
        evalctl_in(&repo())
            .args(["vocab", "fetch", "--manifest"])
            .arg(&manifest)
            .arg("--out")
            .arg(&out2),
    );
    assert!(!ok && stderr.contains("--update-lock"), "{stderr}");
    let (ok, _, stderr) = fetch_update(&out2);
    assert!(ok, "{stderr}");
    assert_eq!(std::fs::read_to_string(&out2).expect("new"), text3);
    let lock3 = json(&mdir.join("algorithms.lock"));
    assert_eq!(
        lock3["files"]["assets/ORBvoc.txt.tar.gz"]["sha256"],
        sha256_hex(&tgz3).as_str()
    );

    // Source `trained` never asks the server, even with an asset declared.
    let requests = server.log().len();
    let trained = tmp.path().join("t/ORBvoc.txt");
    let stdout = run_ok(
        evalctl_in(&repo())
            .args([
                "vocab",
                "ensure",
                "--source",
                "trained",
                "--synthetic-frames",
                "6",
            ])
            .args(["--levels", "2", "--manifest"])
            .arg(&manifest)
            .arg("--out")
            .arg(&trained),
    );
    assert!(stdout.contains("trained (k=10 L=2"), "{stdout}");
    let rec = json(&trained.with_extension("json"));
    assert_eq!(rec["origin"], "trained");
    assert_eq!(rec["fallback_reason"], "the vocabulary source is `trained`");
    assert_eq!(
        server.log().len(),
        requests,
        "no request with source trained"
    );

    // A bad source name is an error naming the variable.
    let (ok, _, stderr) = outcome(
        evalctl_in(&repo())
            .args(["vocab", "ensure", "--manifest"])
            .arg(&manifest)
            .arg("--out")
            .arg(&out2)
            .env("EVALCTL_VOCAB_SOURCE", "internet"),
    );
    assert!(!ok && stderr.contains("EVALCTL_VOCAB_SOURCE"), "{stderr}");
}

/// A port on 127.0.0.1 nobody listens on (connections are refused).
fn closed_port() -> u16 {
    let l = std::net::TcpListener::bind("127.0.0.1:0").expect("bind");
    l.local_addr().expect("addr").port()
}

#[test]
fn unreachable_official_vocabulary_falls_back_to_training_only_when_allowed() {
    let _g = HEAVY.lock().unwrap_or_else(|e| e.into_inner());
    let tmp = tempfile::tempdir().expect("tempdir");
    let url = format!("http://127.0.0.1:{}/ORBvoc.txt.tar.gz", closed_port());
    let manifest = vocab_manifest(&tmp.path().join("m"), std::slice::from_ref(&url), 6, None);
    let out = tmp.path().join("v/ORBvoc.txt");
    let ensure = |source: &str| {
        outcome(
            evalctl_in(&repo())
                .args([
                    "vocab",
                    "ensure",
                    "--source",
                    source,
                    "--synthetic-frames",
                    "6",
                    "--levels",
                    "3",
                ])
                .arg("--manifest")
                .arg(&manifest)
                .arg("--out")
                .arg(&out),
        )
    };
    // official: fail, naming the mirror, nothing installed.
    let (ok, _, stderr) = ensure("official");
    assert!(!ok && stderr.contains(&url), "{stderr}");
    assert!(!out.exists());
    // auto: one line says why, then a vocabulary is trained (for real, tiny).
    let (ok, stdout, stderr) = ensure("auto");
    assert!(ok, "{stdout}\n{stderr}");
    let why = stderr
        .lines()
        .find(|l| l.contains("official ORB vocabulary unavailable"))
        .unwrap_or_else(|| panic!("no fallback reason in {stderr}"));
    assert!(
        why.contains(&url) && why.contains("training one instead"),
        "{why}"
    );
    let rec = json(&out.with_extension("json"));
    assert_eq!(rec["origin"], "trained");
    assert!(
        rec["fallback_reason"]
            .as_str()
            .is_some_and(|r| r.contains(&url)),
        "{rec}"
    );
    assert_eq!(
        (&rec["training"]["k"], &rec["training"]["levels"]),
        (&serde_json::json!(10), &serde_json::json!(3))
    );
    let (k, l, nodes, words, _) = parse_vocabulary(&out);
    assert_eq!((k, l), (10, 3));
    assert_eq!(rec["info"]["nodes"].as_u64(), Some(nodes as u64));
    assert_eq!(rec["info"]["words"].as_u64(), Some(words as u64));
    assert!(
        stdout.contains("trained") && stdout.contains("official not used"),
        "{stdout}"
    );
    // official still refuses the trained one (and still cannot fetch).
    let (ok, _, _) = ensure("official");
    assert!(!ok);
    assert_eq!(
        json(&out.with_extension("json"))["origin"],
        "trained",
        "the trained file stays"
    );

    // The runner refuses a vocabulary whose sha256 is not the planned one
    // (before ORB-SLAM3 starts): results never land under the wrong key.
    let seq = tmp.path().join("seq");
    run_ok(
        evalctl_in(&repo())
            .args(["synth", "--frames", "3", "--out"])
            .arg(&seq),
    );
    let o = Command::new(repo().join("runners/orb_slam3/run"))
        .arg(&seq)
        .arg(seq.join("calibration.yaml"))
        .arg(tmp.path().join("run-out"))
        .env("EVALCTL_ORB_VOCAB", &out)
        .env("EVALCTL_ORB_VOCAB_SHA256", "0".repeat(64))
        .output()
        .expect("start the runner");
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(4), "{stderr}");
    assert!(
        stderr.contains("changed since the run was planned"),
        "{stderr}"
    );
    assert!(
        stderr.contains(rec["sha256"].as_str().expect("sha")),
        "{stderr}"
    );
}

/// The run key printed by `evalctl run --dry-run` for one planned run.
fn dry_run_key(manifest: &Path, data: &Path, results: &Path, vocab: Option<&Path>) -> String {
    let mut c = evalctl_in(&repo());
    c.args([
        "run",
        "--algo",
        "orb_slam3_mono",
        "--dataset",
        "vk",
        "--dry-run",
        "--manifest",
    ])
    .arg(manifest)
    .arg("--data-root")
    .arg(data)
    .arg("--results")
    .arg(results);
    match vocab {
        Some(v) => c.env("EVALCTL_ORB_VOCAB", v),
        None => c.env(
            "EVALCTL_ORB_VOCAB",
            tempfile::tempdir().expect("t").path().join("none.txt"),
        ),
    };
    let stdout = run_ok(&mut c);
    let line = stdout
        .lines()
        .find(|l| l.starts_with("orb_slam3_mono"))
        .unwrap_or_else(|| panic!("no planned run in {stdout}"));
    line.split_whitespace()
        .nth(3)
        .expect("run key column")
        .to_string()
}

#[test]
fn the_vocabulary_digest_enters_the_run_key() {
    let _g = HEAVY.lock().unwrap_or_else(|e| e.into_inner());
    let tmp = tempfile::tempdir().expect("tempdir");
    let data = tmp.path().join("data");
    run_ok(
        evalctl_in(&repo())
            .args(["synth", "--frames", "3", "--out"])
            .arg(data.join("vk/room")),
    );
    let manifest = vocab_manifest(
        &tmp.path().join("m"),
        &["http://127.0.0.1:9/ORBvoc.txt.tar.gz".to_string()],
        2,
        None,
    );
    let (a, b) = (tmp.path().join("a.txt"), tmp.path().join("b.txt"));
    std::fs::write(&a, small_vocabulary(1, 2)).expect("a");
    std::fs::write(&b, small_vocabulary(2, 2)).expect("b");
    let results = tmp.path().join("results");
    let ka = dry_run_key(&manifest, &data, &results, Some(&a));
    let kb = dry_run_key(&manifest, &data, &results, Some(&b));
    let missing = dry_run_key(&manifest, &data, &results, None);
    assert_eq!(ka.len(), 16);
    assert_ne!(ka, kb, "two vocabularies, two run keys");
    assert_ne!(ka, missing);
    // The key follows the content, not the file name.
    let a2 = tmp.path().join("copy-of-a.txt");
    std::fs::copy(&a, &a2).expect("copy");
    assert_eq!(dry_run_key(&manifest, &data, &results, Some(&a2)), ka);
}

/// The trainer processes (train_vocabulary.py) whose command line mentions `marker`.
fn trainer_pids(marker: &str) -> Vec<i32> {
    let mut out = Vec::new();
    for e in std::fs::read_dir("/proc").expect("/proc").flatten() {
        let Ok(pid) = e.file_name().to_string_lossy().parse::<i32>() else {
            continue;
        };
        let Ok(cmd) = std::fs::read(e.path().join("cmdline")) else {
            continue;
        };
        let cmd = String::from_utf8_lossy(&cmd);
        if cmd.contains("train_vocabulary.py") && cmd.contains(marker) {
            out.push(pid);
        }
    }
    out
}

/// Ctrl-C during training: the trainer is stopped, evalctl exits 130 saying so,
/// nothing is installed and the temporary training folder is gone.
#[test]
fn ctrl_c_during_vocabulary_training_stops_cleanly() {
    let _g = HEAVY.lock().unwrap_or_else(|e| e.into_inner());
    let tmp = tempfile::tempdir().expect("tempdir");
    let scratch = tmp.path().join("scratch");
    std::fs::create_dir(&scratch).expect("mkdir");
    let out = tmp.path().join("voc.txt");
    let mut child = evalctl_in(&repo())
        .args(["vocab", "train", "--synthetic-frames", "24", "--out"])
        .arg(&out)
        .env("TMPDIR", &scratch)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("start evalctl");
    let marker = scratch.to_string_lossy().into_owned();
    let start = std::time::Instant::now();
    while trainer_pids(&marker).is_empty() {
        assert!(
            start.elapsed() < std::time::Duration::from_secs(300),
            "the trainer never started"
        );
        if let Some(st) = child.try_wait().expect("wait") {
            panic!("evalctl ended before training: {st}");
        }
        std::thread::sleep(std::time::Duration::from_millis(100));
    }
    interrupt(&child);
    let res = child.wait_with_output().expect("wait");
    let stderr = String::from_utf8_lossy(&res.stderr);
    assert_eq!(res.status.code(), Some(130), "{stderr}");
    assert!(
        stderr.contains("interrupted: vocabulary training stopped"),
        "{stderr}"
    );
    assert!(!out.exists(), "a vocabulary was installed");
    let left: Vec<_> = std::fs::read_dir(&scratch)
        .expect("scratch")
        .flatten()
        .map(|e| e.path())
        .collect();
    assert!(left.is_empty(), "left behind: {left:?}");
    assert!(trainer_pids(&marker).is_empty(), "the trainer still runs");
}

/// Ctrl-C during the official vocabulary download: exit 130 saying the partial
/// download is kept, no fallback to training, and the next run resumes it.
#[test]
fn ctrl_c_during_the_official_download_keeps_a_resumable_part() {
    let _g = HEAVY.lock().unwrap_or_else(|e| e.into_inner());
    let tmp = tempfile::tempdir().expect("tempdir");
    let text = small_vocabulary(7, 2);
    // Incompressible padding makes the archive large enough to interrupt at 200 kB/s.
    let mut big = vec![0u8; 600_000];
    http_server::fill(7, 0, &mut big);
    let tgz = tar_gz_of_files(&[
        ("noise.bin".into(), big),
        ("ORBvoc.txt".into(), text.clone().into_bytes()),
    ]);
    let server = Server::start();
    let mut slow = Resource::bytes(tgz.clone());
    slow.faults.bytes_per_sec = Some(200_000);
    server.put("/v/ORBvoc.txt.tar.gz", slow);
    let urls = [server.url("/v/ORBvoc.txt.tar.gz")];
    let manifest = vocab_manifest(&tmp.path().join("m"), &urls, 2, None);
    let out = tmp.path().join("a/ORBvoc.txt");
    let mut child = evalctl_in(&repo())
        .args(["vocab", "ensure", "--source", "auto", "--manifest"])
        .arg(&manifest)
        .arg("--out")
        .arg(&out)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("start evalctl");
    let start = std::time::Instant::now();
    while server.bytes_served() < 100_000 {
        if start.elapsed() > std::time::Duration::from_secs(60) {
            let _ = child.kill();
            let o = child.wait_with_output().expect("wait");
            panic!(
                "no download ({} bytes served): {}",
                server.bytes_served(),
                String::from_utf8_lossy(&o.stderr)
            );
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    interrupt(&child);
    let res = child.wait_with_output().expect("wait");
    let stderr = String::from_utf8_lossy(&res.stderr);
    assert_eq!(res.status.code(), Some(130), "{stderr}");
    assert!(stderr.contains("partial download is kept"), "{stderr}");
    assert!(
        !stderr.contains("training"),
        "fell back to training: {stderr}"
    );
    assert!(!out.exists());
    let part = tmp.path().join("a/downloads/ORBvoc.txt.tar.gz.part");
    let kept = std::fs::metadata(&part).map(|m| m.len()).unwrap_or(0);
    assert!(kept > 0 && kept < tgz.len() as u64, "part of {kept} bytes");
    // Resume: the rest is fetched from where the part ends.
    server.update("/v/ORBvoc.txt.tar.gz", |r| r.faults.bytes_per_sec = None);
    run_ok(
        evalctl_in(&repo())
            .args(["vocab", "ensure", "--source", "auto", "--manifest"])
            .arg(&manifest)
            .arg("--out")
            .arg(&out),
    );
    assert_eq!(std::fs::read_to_string(&out).expect("installed"), text);
    let last = server.log().last().cloned().expect("a request");
    assert_eq!(
        (last.status, last.start),
        (206, kept),
        "not resumed: {last:?}"
    );
}

#[test]
fn demo_checks_its_prerequisites_first_and_names_the_missing_packages() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let empty = tmp.path().join("empty");
    std::fs::create_dir_all(&empty).expect("empty dir");
    let cache = tmp.path().join("cache");
    let (results, data) = (empty.join("results"), empty.join("data"));
    let before = checkout_state();
    // From a folder without manifests (the built-in ones, extracted into
    // EVALCTL_CACHE), a PATH without python3, and (through the library-folder
    // seam) none of the wheel's GL/X libraries.
    let out = evalctl()
        .arg("demo")
        .current_dir(&empty)
        .env("EVALCTL_CACHE", &cache)
        .env("PATH", &empty)
        .env_remove("EVALCTL_PYTHON")
        .env("EVALCTL_LIBRARY_DIRS", &empty)
        .output()
        .expect("start evalctl");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "{err}");
    assert!(
        err.contains("python3 (not on PATH) — Debian package python3"),
        "{err}"
    );
    assert!(
        err.contains("libGL.so.1") && err.contains("Debian package libgl1"),
        "{err}"
    );
    assert!(
        err.contains("sudo apt-get install -y python3 libgl1 libegl1 libopengl0 libsm6 libice6 libx11-6 libxext6"),
        "{err}"
    );
    assert!(err.contains("bash scripts/setup-demo"), "{err}");
    let builtin = cache.join("builtin");
    let line = err
        .lines()
        .find(|l| l.starts_with("manifests: "))
        .unwrap_or_else(|| panic!("no manifests line: {err}"));
    assert!(
        line.starts_with("manifests: built into evalctl ")
            && line.contains(&format!("(extracted to {}/", builtin.display())),
        "{line}"
    );
    let extracted: Vec<_> = std::fs::read_dir(&builtin)
        .expect("extracted tree")
        .flatten()
        .map(|e| e.path())
        .collect();
    assert_eq!(extracted.len(), 1, "{extracted:?}");
    assert!(extracted[0].join("runners/orb_slam3/run").is_file());
    // Checked before anything else: no sequence rendered, no run planned —
    // neither in the working directory nor in the checkout.
    assert!(!data.exists() && !results.exists());
    assert_eq!(checkout_state(), before);
    let (results, data) = (tmp.path().join("results"), tmp.path().join("data"));
    // With this machine's python3 (and its venv) only the libraries are missing.
    let out = evalctl_in(&repo())
        .arg("demo")
        .arg("--results")
        .arg(&results)
        .arg("--data-root")
        .arg(&data)
        .env("EVALCTL_LIBRARY_DIRS", &empty)
        .output()
        .expect("start evalctl");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "{err}");
    assert!(!err.contains("Debian package python3"), "{err}");
    // In the checkout, its own manifests.
    let cwd = std::fs::canonicalize(repo()).expect("checkout");
    assert!(
        err.contains(&format!(
            "manifests: the working directory {}\n",
            cwd.display()
        )),
        "{err}"
    );
    assert!(
        err.contains("sudo apt-get install -y libgl1 libegl1"),
        "{err}"
    );
}

#[test]
fn algorithms_list_outside_a_checkout_reads_the_builtin_manifest() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let (work, cache) = (tmp.path().join("work"), tmp.path().join("cache"));
    std::fs::create_dir_all(&work).expect("work dir");
    let before = checkout_state();
    let out = evalctl()
        .args(["algorithms", "list"])
        .current_dir(&work)
        .env("EVALCTL_CACHE", &cache)
        .output()
        .expect("start evalctl");
    let (stdout, stderr) = (
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr),
    );
    assert!(out.status.success(), "{stdout}\n{stderr}");
    assert!(stdout.contains("orb_slam3_mono"), "{stdout}");
    assert!(
        stderr.contains(&format!(
            "manifests: built into evalctl {} (extracted to {}/",
            env!("CARGO_PKG_VERSION"),
            cache.join("builtin").display()
        )),
        "{stderr}"
    );
    assert_eq!(checkout_state(), before);
    assert_eq!(std::fs::read_dir(&work).expect("work").count(), 0);
}
