//! The real-data end-to-end test: real TUM frames, through
//! every stage a user's `evalctl run` goes through, with nothing stubbed.
//!
//! `../shared/data/tum_fr1_xyz_first150` (the first 150 frames of the official
//! TUM RGB-D `rgbd_dataset_freiburg1_xyz`, native layout) is packed as
//! `rgbd_dataset_freiburg1_xyz/` into a `.tgz`, served by the test's HTTP
//! server on 127.0.0.1, and
//! `evalctl run --algo orb_slam3 --dataset tum --sequence rgbd_dataset_freiburg1_xyz`
//! runs with a datasets manifest pointing there: the archive is fetched,
//! extracted, adapted to the canonical layout, both ORB-SLAM3 variants of the
//! repository's algorithms.yaml (the local pyorbslam3 entries) run on it and
//! are analysed. Bounds: ATE rmse ≤ 3 cm and ≥ 90 % of the frames tracked for
//! each (the fixture's runs give mono Sim3 12–15 mm, RGB-D SE3 ~10 mm).
//!
//! The ORB-SLAM3 environment and the ORB vocabulary come from evalctl's default
//! cache, as for tests/demo.rs (installed on first use: the pinned wheels from
//! PyPI; the official vocabulary, else a trained one).

use std::path::Path;
use std::time::Instant;

use crate::support::bin::evalctl;
use crate::support::checkout;
use crate::support::http_server;
use crate::support::tum_fixture;
use http_server::{Resource, Server};
use tum_fixture::{data_lines, pack_tum_tgz};

const SEQUENCE: &str = "rgbd_dataset_freiburg1_xyz";

fn metrics(results: &Path, dataset: &str, algorithm: &str) -> Vec<serde_json::Value> {
    let dir = results.join(dataset).join(SEQUENCE).join(algorithm);
    let mut out = Vec::new();
    for r in std::fs::read_dir(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display())) {
        let m = r.expect("run").path().join("analysis/metrics.json");
        if let Ok(text) = std::fs::read_to_string(&m) {
            out.push(serde_json::from_str(&text).expect("metrics.json"));
        }
    }
    out
}

#[test]
fn real_tum_frames_are_fetched_adapted_run_and_analysed_with_both_orb_slam3_variants() {
    let repo = checkout::repo().canonicalize().expect("repository root");
    let fixture = tum_fixture::first150();
    let frames = data_lines(&fixture.join("rgb.txt"));
    assert_eq!(frames, 150, "the fixture's rgb.txt");

    let tmp = tempfile::tempdir().expect("tempdir");
    let root = tmp.path();
    let (tgz, packed) = pack_tum_tgz(&fixture, SEQUENCE);
    assert_eq!(packed, 4 + 150 + 151, "files packed");
    let server = Server::start();
    let path = format!("/rgbd/dataset/freiburg1/{SEQUENCE}.tgz");
    let size = tgz.len();
    server.put(&path, Resource::bytes(tgz));

    // The repository's algorithm manifest as it is (its ORB-SLAM3 entries, the
    // `orb_slam3` group), its runners through a link, and beside it a datasets
    // manifest whose TUM entry points at the local server: the camera is the
    // published Freiburg 1 calibration, as in the repository's datasets.yaml.
    std::fs::copy(repo.join("algorithms.yaml"), root.join("algorithms.yaml"))
        .expect("copy algorithms.yaml");
    std::os::unix::fs::symlink(repo.join("runners"), root.join("runners")).expect("link runners");
    let url = server.url(&path);
    std::fs::write(
        root.join("datasets.yaml"),
        format!(
            "datasets:\n\
             \x20 tum_rgbd:\n    kind: tum\n    aliases: [tum]\n\
             \x20   description: TUM RGB-D, served on 127.0.0.1 by the test\n\
             \x20   cameras:\n\
             \x20     freiburg1: {{width: 640, height: 480, fx: 517.306408, fy: 516.469215, cx: 318.643040, cy: 255.313989,\n\
             \x20                 k1: 0.262383, k2: -0.953104, p1: -0.005358, p2: 0.002628, k3: 1.163314, fps: 30, depth_factor: 5000}}\n\
             \x20   sequences:\n\
             \x20     - name: {SEQUENCE}\n        camera: freiburg1\n        tags: [testing]\n\
             \x20       urls: [\"{url}\"]\n"
        ),
    )
    .expect("write datasets.yaml");

    let (data, results) = (root.join("data"), root.join("results"));
    let started = Instant::now();
    let out = evalctl()
        .args([
            "run",
            "--algo",
            "orb_slam3",
            "--dataset",
            "tum",
            "--sequence",
            SEQUENCE,
        ])
        .args(["--trials", "1", "--manifest"])
        .arg(root.join("algorithms.yaml"))
        .arg("--data-root")
        .arg(&data)
        .arg("--results")
        .arg(&results)
        .current_dir(root)
        .output()
        .expect("start evalctl");
    let (stdout, stderr) = (
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr),
    );
    eprintln!(
        "evalctl run took {:.1} s\nstdout:\n{stdout}\nstderr:\n{stderr}",
        started.elapsed().as_secs_f64()
    );
    assert!(out.status.success(), "evalctl run failed: {}", out.status);

    // Fetched from the server, whole.
    let served: u64 = server
        .log()
        .iter()
        .filter(|s| s.path == path && s.status / 100 == 2)
        .map(|s| s.end - s.start)
        .sum();
    assert_eq!(served, size as u64, "bytes of the archive served");

    // Adapted: the canonical sequence has every frame, depth and ground truth
    // under the dataset's own name (the alias only selects it).
    let seq = data.join("tum_rgbd").join(SEQUENCE);
    assert_eq!(data_lines(&seq.join("rgb.txt")), 150, "canonical rgb.txt");
    assert!(
        seq.join("calibration.yaml").is_file() && seq.join("groundtruth.txt").is_file(),
        "canonical layout in {}",
        seq.display()
    );

    for (algo, alignment) in [("orb_slam3_mono", "sim3"), ("orb_slam3_rgbd", "se3")] {
        let ms = metrics(&results, "tum_rgbd", algo);
        assert_eq!(ms.len(), 1, "{algo}: one analysed trial");
        let m = &ms[0];
        assert_eq!(m["alignment"], alignment, "{algo}: {m}");
        let m1 = m["m1"].as_f64().expect("m1");
        let ate = m["ate"]["rmse"].as_f64().expect("ate rmse");
        eprintln!(
            "{algo}: tracked {:.1} %, ATE rmse {:.1} mm",
            100.0 * m1,
            1000.0 * ate
        );
        assert!(
            m1 >= 0.90,
            "{algo}: tracked {m1} of the frames, want ≥ 0.90"
        );
        assert!(ate <= 0.03, "{algo}: ATE rmse {ate} m, want ≤ 0.03 m");
    }
}
