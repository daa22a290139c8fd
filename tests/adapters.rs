//! End-to-end tests of the adapters of TUM-VI, ETH3D SLAM,
//! Bonn RGB-D Dynamic, 7-Scenes, Replica/NICE-SLAM, TartanAir). Each builds a
//! small archive in the dataset's native layout (file names, headers, units,
//! quaternion order and frames as the real dataset has them), serves it from a
//! real HTTP server on 127.0.0.1 (tests/support/http_server.rs), runs the real
//! `evalctl fetch` and checks the canonical sequence number by number; and each
//! has one deliberately wrong layout that must fail naming the expected file.

use crate::support::archives::{tar_of_files, zip_of_files};
use crate::support::bin::{evalctl, text};
use crate::support::canonical::{calib, read, seq_json};
use crate::support::checkout;
use crate::support::frames::png;
use crate::support::http_server;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use http_server::{Resource, Server};

/// A temporary workspace: a manifest and a data root.
struct Work {
    dir: tempfile::TempDir,
}

impl Work {
    fn new(manifest: &str) -> Self {
        let w = Self {
            dir: tempfile::tempdir().expect("tempdir"),
        };
        std::fs::write(w.dir.path().join("datasets.yaml"), manifest).expect("manifest");
        w
    }
    fn data(&self) -> PathBuf {
        self.dir.path().join("data")
    }
    fn fetch(&self, dataset: &str) -> Output {
        evalctl()
            .args([
                "fetch",
                "--dataset",
                dataset,
                "--quiet",
                "--backoff-ms",
                "10",
            ])
            .args(["--stall-timeout", "2", "--manifest"])
            .arg(self.dir.path().join("datasets.yaml"))
            .arg("--data-root")
            .arg(self.data())
            .output()
            .expect("run evalctl")
    }
}

/// A fetch that must fail because the adapter did not find `expected`.
fn assert_expected_file(o: &Output, expected: &str) {
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        !o.status.success() && err.contains(&format!("expected {expected} in the extracted data")),
        "want `expected {expected}`: {}",
        text(o)
    );
}

fn lines(p: &Path) -> Vec<String> {
    read(p).lines().map(str::to_string).collect()
}

fn numbers(line: &str) -> Vec<f64> {
    line.split_whitespace()
        .map(|v| {
            v.parse()
                .unwrap_or_else(|_| panic!("number: {v} in {line}"))
        })
        .collect()
}

fn assert_close(got: &[f64], want: &[f64], tol: f64) {
    assert_eq!(got.len(), want.len(), "{got:?} vs {want:?}");
    for (g, w) in got.iter().zip(want) {
        assert!((g - w).abs() <= tol, "{got:?} vs {want:?}");
    }
}

/// Serve `bytes` at `path` and return a manifest `urls:` value for it.
fn serve(server: &Server, path: &str, bytes: Vec<u8>) -> String {
    server.put(path, Resource::bytes(bytes));
    format!("[\"{}\"]", server.url(path))
}

// ---------------------------------------------------------------------------
// ETH3D SLAM

/// An ETH3D `<seq>_rgbd.zip`: `<seq>/rgb/…, depth/…, rgb.txt, depth.txt,
/// groundtruth.txt, calibration.txt, associated.txt` (739×458 images).
fn eth3d_zip(seq: &str, with_calibration: bool, with_gt: bool) -> Vec<u8> {
    let stamps = [
        "1341848209.640587",
        "1341848209.674027",
        "1341848209.707539",
    ];
    let mut files = Vec::new();
    let mut rgb = String::new();
    let mut depth = String::new();
    let mut assoc = String::new();
    for (i, t) in stamps.iter().enumerate() {
        rgb.push_str(&format!("{t} rgb/{t}.png\n"));
        depth.push_str(&format!("{t} depth/{t}.png\n"));
        assoc.push_str(&format!("{t} rgb/{t}.png {t} depth/{t}.png\n"));
        files.push((
            format!("{seq}/rgb/{t}.png"),
            png(739, 458, false, false, i as u8),
        ));
        files.push((format!("{seq}/depth/{t}.png"), png(739, 458, true, true, 3)));
    }
    files.push((format!("{seq}/rgb.txt"), rgb.into_bytes()));
    files.push((format!("{seq}/depth.txt"), depth.into_bytes()));
    files.push((format!("{seq}/associated.txt"), assoc.into_bytes()));
    if with_gt {
        files.push((
            format!("{seq}/groundtruth.txt"),
            b"# timestamp tx ty tz qx qy qz qw\n\
              1341848209.640587 -0.6832 2.6909 1.7373 0.0003 0.8617 -0.5072 -0.0145\n\
              1341848209.707539 -0.6840 2.6912 1.7369 0.0004 0.8615 -0.5075 -0.0146\n"
                .to_vec(),
        ));
    }
    if with_calibration {
        files.push((
            format!("{seq}/calibration.txt"),
            b"726.28741455078 726.28741455078 354.6496887207 186.46566772461\n".to_vec(),
        ));
    }
    zip_of_files(&files)
}

#[test]
fn eth3d_rgbd_zip_adapts_lists_groundtruth_and_calibration_txt() {
    let server = Server::start();
    let good = serve(
        &server,
        "/data/slam/datasets/sofa_1_rgbd.zip",
        eth3d_zip("sofa_1", true, true),
    );
    let test = serve(
        &server,
        "/data/slam/datasets/boxes_rgbd.zip",
        eth3d_zip("boxes", true, false),
    );
    let bad = serve(
        &server,
        "/data/slam/datasets/plant_1_rgbd.zip",
        eth3d_zip("plant_1", false, true),
    );
    let w = Work::new(&format!(
        "datasets:\n  eth3d:\n    kind: eth3d\n    sequences:\n\
         \x20     - {{name: sofa_1, tags: [training], urls: {good}}}\n\
         \x20     - {{name: boxes, tags: [test], urls: {test}}}\n"
    ));
    let out = w.fetch("eth3d");
    assert!(out.status.success(), "{}", text(&out));
    let dir = w.data().join("eth3d/sofa_1");
    assert_eq!(
        lines(&dir.join("rgb.txt"))[1],
        "1341848209.674027 rgb/1341848209.674027.png"
    );
    assert_eq!(lines(&dir.join("depth.txt")).len(), 3);
    let gt = lines(&dir.join("groundtruth.txt"));
    assert_eq!(gt.len(), 2, "header dropped: {gt:?}");
    assert_eq!(
        gt[0],
        "1341848209.640587 -0.683200000 2.690900000 1.737300000 0.000300000 0.861700000 -0.507200000 -0.014500000"
    );
    let c = calib(&dir);
    assert_eq!(
        (
            c.width,
            c.height,
            c.fx,
            c.fy,
            c.cx,
            c.cy,
            c.k1,
            c.depth_factor
        ),
        (
            739,
            458,
            726.28741455078,
            726.28741455078,
            354.6496887207,
            186.46566772461,
            0.0,
            Some(5000.0)
        )
    );
    assert_eq!((c.camera_model.as_str(), c.k4), ("pinhole", None));
    let m = seq_json(&dir);
    assert_eq!(
        (m["kind"].as_str(), m["frames"].as_u64()),
        (Some("eth3d"), Some(3))
    );
    assert!(m["conventions"]["groundtruth"]
        .as_str()
        .expect("conventions")
        .contains("x y z w"));
    // A test sequence has no ground truth, and says so.
    let m = seq_json(&w.data().join("eth3d/boxes"));
    assert_eq!(m["has_groundtruth"], false);
    assert!(m["notes"].to_string().contains("withheld"), "{m}");

    // Without calibration.txt the adapter names it.
    let w = Work::new(&format!(
        "datasets:\n  eth3d:\n    kind: eth3d\n    sequences:\n      - {{name: plant_1, urls: {bad}}}\n"
    ));
    assert_expected_file(&w.fetch("eth3d"), "calibration.txt");
}

// ---------------------------------------------------------------------------
// Bonn RGB-D Dynamic

fn bonn_zip(root: &str, with_gt: bool) -> Vec<u8> {
    let stamps = ["1548266469.14704", "1548266469.18094", "1548266469.21420"];
    let mut files = Vec::new();
    let mut rgb =
        String::from("# color images\n# file: 'rgbd_bonn_balloon.bag'\n# timestamp filename\n");
    let mut depth =
        String::from("# depth maps\n# file: 'rgbd_bonn_balloon.bag'\n# timestamp filename\n");
    for (i, t) in stamps.iter().enumerate() {
        rgb.push_str(&format!("{t} rgb/{t}.png\n"));
        depth.push_str(&format!("{t} depth/{t}.png\n"));
        files.push((
            format!("{root}/rgb/{t}.png"),
            png(640, 480, false, false, i as u8),
        ));
        files.push((
            format!("{root}/depth/{t}.png"),
            png(640, 480, true, true, 5),
        ));
    }
    files.push((format!("{root}/rgb.txt"), rgb.into_bytes()));
    files.push((format!("{root}/depth.txt"), depth.into_bytes()));
    if with_gt {
        files.push((
            format!("{root}/groundtruth.txt"),
            b"# ground truth trajectory\n# file: 'rgbd_bonn_balloon.bag'\n# timestamp tx ty tz qx qy qz qw\n\
              1548266469.1210 -0.4237 -0.2402 1.4315 -0.4926 0.5086 -0.5118 0.4861\n\
              1548266469.1310 -0.4238 -0.2401 1.4316 -0.4925 0.5087 -0.5117 0.4862\n"
                .to_vec(),
        ));
    }
    zip_of_files(&files)
}

#[test]
fn bonn_zip_adapts_with_its_own_camera() {
    let server = Server::start();
    let good = serve(
        &server,
        "/html/projects/rgbd_dynamic2019/rgbd_bonn_balloon.zip",
        bonn_zip("rgbd_bonn_balloon", true),
    );
    let nogt = serve(
        &server,
        "/html/projects/rgbd_dynamic2019/rgbd_bonn_crowd.zip",
        bonn_zip("rgbd_bonn_crowd", false),
    );
    let w = Work::new(&format!(
        "datasets:\n  bonn_rgbd:\n    kind: bonn\n    sequences:\n\
         \x20     - {{name: rgbd_bonn_balloon, tags: [dynamic], urls: {good}}}\n"
    ));
    let out = w.fetch("bonn_rgbd");
    assert!(out.status.success(), "{}", text(&out));
    let dir = w.data().join("bonn_rgbd/rgbd_bonn_balloon");
    let rgb = lines(&dir.join("rgb.txt"));
    assert_eq!(rgb[0], "1548266469.14704 rgb/1548266469.14704.png");
    assert!(!read(&dir.join("depth.txt")).contains('#'));
    assert_eq!(
        lines(&dir.join("groundtruth.txt"))[1],
        "1548266469.1310 -0.423800000 -0.240100000 1.431600000 -0.492500000 0.508700000 -0.511700000 0.486200000"
    );
    // The dataset's own Xtion calibration, not a TUM camera.
    let c = calib(&dir);
    assert_eq!(
        (
            c.fx,
            c.fy,
            c.cx,
            c.cy,
            c.k1,
            c.k2,
            c.p1,
            c.p2,
            c.fps,
            c.depth_factor
        ),
        (
            542.822841,
            542.576870,
            315.593520,
            237.756098,
            0.039903,
            -0.099343,
            -0.000730,
            -0.000144,
            30.0,
            Some(5000.0)
        )
    );
    let m = seq_json(&dir);
    assert_eq!(m["kind"], "bonn");
    assert_eq!(
        m["conventions"]["frame_conversion"]
            .as_str()
            .map(|s| s.starts_with("none")),
        Some(true)
    );

    // Every Bonn sequence has ground truth: an archive without it is a wrong layout.
    let w = Work::new(&format!(
        "datasets:\n  bonn_rgbd:\n    kind: bonn\n    sequences:\n      - {{name: rgbd_bonn_crowd, urls: {nogt}}}\n"
    ));
    assert_expected_file(&w.fetch("bonn_rgbd"), "groundtruth.txt");
}

// ---------------------------------------------------------------------------
// 7-Scenes

/// 4×4 row-major camera-to-world as 7-Scenes writes it (tab-separated, `%.7e`-like).
fn pose_4x4(r: [[f64; 3]; 3], t: [f64; 3]) -> String {
    let mut s = String::new();
    for i in 0..3 {
        s.push_str(&format!(
            "{:.7e}\t{:.7e}\t{:.7e}\t{:.7e}\t\n",
            r[i][0], r[i][1], r[i][2], t[i]
        ));
    }
    s.push_str("0.0000000e+00\t0.0000000e+00\t0.0000000e+00\t1.0000000e+00\t\n");
    s
}

fn rot_x(a: f64) -> [[f64; 3]; 3] {
    [
        [1.0, 0.0, 0.0],
        [0.0, a.cos(), -a.sin()],
        [0.0, a.sin(), a.cos()],
    ]
}

/// `chess.zip` with `chess/seq-01.zip` (zip in zip), `TrainSplit.txt`, `TestSplit.txt`.
fn seven_scenes_zip(with_poses: bool) -> Vec<u8> {
    let mut inner = Vec::new();
    for i in 0..3u32 {
        inner.push((
            format!("seq-01/frame-{i:06}.color.png"),
            png(640, 480, false, false, i as u8),
        ));
        inner.push((
            format!("seq-01/frame-{i:06}.depth.png"),
            png(640, 480, true, true, 255),
        ));
        if with_poses {
            let a = 0.1 * i as f64;
            inner.push((
                format!("seq-01/frame-{i:06}.pose.txt"),
                pose_4x4(rot_x(a), [0.5 + i as f64, -0.25, 1.5]).into_bytes(),
            ));
        }
    }
    zip_of_files(&[
        ("chess/seq-01.zip".into(), zip_of_files(&inner)),
        ("chess/TrainSplit.txt".into(), b"sequence1\n".to_vec()),
        ("chess/TestSplit.txt".into(), b"sequence2\n".to_vec()),
    ])
}

#[test]
fn seven_scenes_frames_get_30_hz_times_and_4x4_poses_become_tum() {
    let server = Server::start();
    let url = "/download/2/8/5/28564B23-0828-408F-8631-23B1EFF1DAC8/chess.zip";
    let good = serve(&server, url, seven_scenes_zip(true));
    let manifest = |urls: &str| {
        format!(
            "datasets:\n  seven_scenes:\n    kind: seven_scenes\n    archives:\n      chess: {{urls: {urls}}}\n    sequences:\n\
             \x20     - {{name: chess_seq-01, tags: [chess], from: [{{archive: chess, members: [chess/seq-01.zip]}}]}}\n"
        )
    };
    let w = Work::new(&manifest(&good));
    let out = w.fetch("seven_scenes");
    assert!(out.status.success(), "{}", text(&out));
    let dir = w.data().join("seven_scenes/chess_seq-01");
    assert_eq!(
        lines(&dir.join("rgb.txt")),
        [
            "0.000000 rgb/frame-000000.color.png",
            "0.033333 rgb/frame-000001.color.png",
            "0.066667 rgb/frame-000002.color.png"
        ]
    );
    assert_eq!(
        lines(&dir.join("depth.txt"))[2],
        "0.066667 depth/frame-000002.depth.png"
    );
    // Frame 2: rotation about x by 0.2 rad → quaternion (sin 0.1, 0, 0, cos 0.1), x y z w.
    let gt = lines(&dir.join("groundtruth.txt"));
    assert_eq!(gt.len(), 3);
    assert!(gt[2].starts_with("0.066667 "), "{}", gt[2]);
    assert_close(
        &numbers(&gt[2])[1..],
        &[2.5, -0.25, 1.5, 0.1f64.sin(), 0.0, 0.0, 0.1f64.cos()],
        1e-7,
    );
    let c = calib(&dir);
    assert_eq!(
        (
            c.fx,
            c.fy,
            c.cx,
            c.cy,
            c.width,
            c.height,
            c.fps,
            c.depth_factor
        ),
        (585.0, 585.0, 320.0, 240.0, 640, 480, 30.0, Some(1000.0))
    );
    let m = seq_json(&dir);
    assert!(
        m["conventions"]["timestamps"]
            .as_str()
            .expect("ts")
            .contains("30 Hz (assumed)"),
        "{m}"
    );
    assert!(m["conventions"]["groundtruth"]
        .as_str()
        .expect("gt")
        .contains("camera-to-world"));

    // Frames without their .pose.txt: the adapter names the first one missing.
    let bad = serve(&server, "/bad/chess.zip", seven_scenes_zip(false));
    let w = Work::new(&manifest(&bad));
    assert_expected_file(&w.fetch("seven_scenes"), "frame-000000.pose.txt");
}

// ---------------------------------------------------------------------------
// Replica (NICE-SLAM distribution)

/// NICE-SLAM's traj.txt line: a 4×4 row-major camera-to-world, `%.18e` space-separated.
fn traj_line(r: [[f64; 3]; 3], t: [f64; 3]) -> String {
    let mut v = Vec::new();
    for i in 0..3 {
        v.extend([r[i][0], r[i][1], r[i][2], t[i]]);
    }
    v.extend([0.0, 0.0, 0.0, 1.0]);
    let s: Vec<String> = v.iter().map(|x| format!("{x:.18e}")).collect();
    s.join(" ") + "\n"
}

fn rot_z(a: f64) -> [[f64; 3]; 3] {
    [
        [a.cos(), -a.sin(), 0.0],
        [a.sin(), a.cos(), 0.0],
        [0.0, 0.0, 1.0],
    ]
}

/// `Replica.zip`: `Replica/{cam_params.json, office0/{results/, traj.txt}, office0_mesh.ply, room0/…}`.
fn replica_zip(with_traj: bool) -> Vec<u8> {
    // Stand-in JPEG bytes (SOI, APP0 "JFIF", EOI): the adapter never decodes them.
    let jpg =
        b"\xff\xd8\xff\xe0\x00\x10JFIF\x00\x01\x01\x00\x00\x01\x00\x01\x00\x00\xff\xd9".to_vec();
    let mut files = vec![(
        "Replica/cam_params.json".to_string(),
        br#"{"camera": {"w": 1200, "h": 680, "fx": 600.0, "fy": 600.0, "cx": 599.5, "cy": 339.5, "scale": 6553.5}}"#.to_vec(),
    )];
    for scene in ["office0", "room0"] {
        let mut traj = String::new();
        for i in 0..3 {
            files.push((
                format!("Replica/{scene}/results/frame{i:06}.jpg"),
                jpg.clone(),
            ));
            files.push((
                format!("Replica/{scene}/results/depth{i:06}.png"),
                png(1200, 680, true, true, 9),
            ));
            traj.push_str(&traj_line(
                rot_z(0.4 * i as f64),
                [1.0, 2.0 - i as f64, -0.5],
            ));
        }
        if with_traj {
            files.push((format!("Replica/{scene}/traj.txt"), traj.into_bytes()));
        }
        files.push((format!("Replica/{scene}_mesh.ply"), b"ply\n".to_vec()));
    }
    zip_of_files(&files)
}

#[test]
fn replica_traj_rows_become_tum_at_assumed_30_hz_with_cam_params() {
    let server = Server::start();
    let manifest = |urls: &str| {
        format!(
            "datasets:\n  replica:\n    kind: replica\n    archives:\n      replica: {{urls: {urls}}}\n    sequences:\n\
             \x20     - {{name: office0, from: [{{archive: replica, members: [Replica/office0/, Replica/cam_params.json]}}]}}\n"
        )
    };
    let good = serve(&server, "/nice-slam/data/Replica.zip", replica_zip(true));
    let w = Work::new(&manifest(&good));
    let out = w.fetch("replica");
    assert!(out.status.success(), "{}", text(&out));
    let dir = w.data().join("replica/office0");
    assert_eq!(
        lines(&dir.join("rgb.txt")),
        [
            "0.000000 rgb/frame000000.jpg",
            "0.033333 rgb/frame000001.jpg",
            "0.066667 rgb/frame000002.jpg"
        ]
    );
    assert_eq!(
        lines(&dir.join("depth.txt"))[1],
        "0.033333 depth/depth000001.png"
    );
    assert!(
        !w.data().join("replica/room0").exists(),
        "only the selected scene"
    );
    // Line 3 of traj.txt: R_z(0.8), t = (1, 0, -0.5) → quaternion (0, 0, sin 0.4, cos 0.4).
    let gt = lines(&dir.join("groundtruth.txt"));
    assert!(gt[2].starts_with("0.066667 "), "{}", gt[2]);
    assert_close(
        &numbers(&gt[2])[1..],
        &[1.0, 0.0, -0.5, 0.0, 0.0, 0.4f64.sin(), 0.4f64.cos()],
        1e-9,
    );
    let c = calib(&dir);
    assert_eq!(
        (
            c.width,
            c.height,
            c.fx,
            c.fy,
            c.cx,
            c.cy,
            c.fps,
            c.depth_factor
        ),
        (1200, 680, 600.0, 600.0, 599.5, 339.5, 30.0, Some(6553.5))
    );
    let m = seq_json(&dir);
    assert!(
        m["notes"].to_string().contains("from cam_params.json"),
        "{m}"
    );
    assert!(m["conventions"]["groundtruth"]
        .as_str()
        .expect("gt")
        .contains("row-major camera-to-world"));

    // A scene folder without traj.txt.
    let bad = serve(&server, "/bad/Replica.zip", replica_zip(false));
    let w = Work::new(&manifest(&bad));
    assert_expected_file(&w.fetch("replica"), "<scene>/traj.txt");
}

// ---------------------------------------------------------------------------
// TartanAir

/// A `.npy` (format 1.0) of little-endian float32, C order, as numpy writes it.
fn npy_f32(h: usize, w: usize, v: &[f32]) -> Vec<u8> {
    let mut header = format!("{{'descr': '<f4', 'fortran_order': False, 'shape': ({h}, {w}), }}");
    while !(10 + header.len() + 1).is_multiple_of(64) {
        header.push(' ');
    }
    header.push('\n');
    let mut out = b"\x93NUMPY\x01\x00".to_vec();
    out.extend((header.len() as u16).to_le_bytes());
    out.extend(header.as_bytes());
    for x in v {
        out.extend(x.to_le_bytes());
    }
    out
}

#[test]
fn tartanair_ned_poses_become_camera_frame_tum_and_npy_depth_becomes_png() {
    let (env, diff, traj) = ("abandonedfactory", "Easy", "P000");
    let base = format!("{env}/{diff}/{traj}");
    let a = 0.6f64; // yaw about NED down
    let pose = |i: usize| {
        let b = a * i as f64;
        format!(
            "{:e} {:e} {:e} {:e} {:e} {:e} {:e}\n",
            1.0 + i as f64,
            2.0,
            -3.0,
            0.0,
            0.0,
            (b / 2.0).sin(),
            (b / 2.0).cos()
        )
    };
    let mut images = Vec::new();
    let mut depths = Vec::new();
    let mut poses = String::new();
    let (h, w) = (480, 640);
    for i in 0..3 {
        images.push((
            format!("{base}/image_left/{i:06}_left.png"),
            png(640, 480, false, false, i as u8),
        ));
        let mut d = vec![2.5f32; h * w];
        d[0] = 10000.0; // the sky
        d[1] = 1.2345;
        depths.push((
            format!("{base}/depth_left/{i:06}_left_depth.npy"),
            npy_f32(h, w, &d),
        ));
        poses.push_str(&pose(i));
    }
    let mut images_good = images.clone();
    images_good.push((format!("{base}/pose_left.txt"), poses.into_bytes()));
    let server = Server::start();
    let manifest = |img: &str, dep: &str| {
        format!(
            "datasets:\n  tartanair:\n    kind: tartanair\n    archives:\n\
             \x20     img: {{urls: {img}, file_name: {env}_{diff}_image_left.zip}}\n\
             \x20     dep: {{urls: {dep}, file_name: {env}_{diff}_depth_left.zip}}\n    sequences:\n\
             \x20     - {{name: {env}_{diff}_{traj}, from: [{{archive: img, members: [{base}/]}}, {{archive: dep, members: [{base}/]}}]}}\n"
        )
    };
    let img = serve(
        &server,
        &format!("/tartanair/{env}/{diff}/image_left.zip"),
        zip_of_files(&images_good),
    );
    let dep = serve(
        &server,
        &format!("/tartanair/{env}/{diff}/depth_left.zip"),
        zip_of_files(&depths),
    );
    let w = Work::new(&manifest(&img, &dep));
    let out = w.fetch("tartanair");
    assert!(out.status.success(), "{}", text(&out));
    let dir = w.data().join(format!("tartanair/{env}_{diff}_{traj}"));
    assert_eq!(
        lines(&dir.join("rgb.txt")),
        [
            "0.000000 rgb/000000_left.png",
            "0.100000 rgb/000001_left.png",
            "0.200000 rgb/000002_left.png"
        ]
    );
    // NED (north 3, east 2, down -3), yaw 1.2 → camera convention: t = (east, down, north),
    // rotation about the new y (down) by 1.2 → quaternion (0, sin 0.6, 0, cos 0.6).
    let gt = lines(&dir.join("groundtruth.txt"));
    assert!(gt[2].starts_with("0.200000 "), "{}", gt[2]);
    assert_close(
        &numbers(&gt[2])[1..],
        &[2.0, -3.0, 3.0, 0.0, 0.6f64.sin(), 0.0, 0.6f64.cos()],
        1e-9,
    );
    // Depth: 16-bit PNG in millimetres; the sky (10 km) is no depth.
    let depth = lines(&dir.join("depth.txt"));
    assert_eq!(depth[1], "0.100000 depth/000001_left_depth.png");
    let dec = png::Decoder::new(std::io::BufReader::new(
        std::fs::File::open(dir.join("depth/000001_left_depth.png")).expect("png"),
    ));
    let mut r = dec.read_info().expect("png info");
    let mut buf = vec![0; r.output_buffer_size()];
    let info = r.next_frame(&mut buf).expect("frame");
    assert_eq!(
        (info.width, info.height, info.bit_depth),
        (640, 480, png::BitDepth::Sixteen)
    );
    let px = |k: usize| u16::from_be_bytes([buf[2 * k], buf[2 * k + 1]]);
    assert_eq!((px(0), px(1), px(2)), (0, 1235, 2500));
    let c = calib(&dir);
    assert_eq!(
        (
            c.fx,
            c.fy,
            c.cx,
            c.cy,
            c.width,
            c.height,
            c.fps,
            c.depth_factor
        ),
        (320.0, 320.0, 320.0, 240.0, 640, 480, 10.0, Some(1000.0))
    );
    let m = seq_json(&dir);
    assert!(
        m["conventions"]["frame_conversion"]
            .as_str()
            .expect("conv")
            .starts_with("NED -> camera"),
        "{m}"
    );
    assert!(m["conventions"]["timestamps"]
        .as_str()
        .expect("ts")
        .contains("10 Hz (assumed)"));

    // One pose fewer than images, and a quaternion that is not unit: errors naming the file.
    for (poses, want) in [
        (pose(0) + &pose(1), "2 poses but image_left/ has 3 frames"),
        (
            pose(0) + &pose(1) + "1 2 3 0 0 0 2\n",
            "pose_left.txt:3: quaternion norm 2 is not 1",
        ),
    ] {
        let mut files = images.clone();
        files.push((format!("{base}/pose_left.txt"), poses.into_bytes()));
        let img = serve(&server, "/short/image_left.zip", zip_of_files(&files));
        let w = Work::new(&manifest(&img, &dep));
        let o = w.fetch("tartanair");
        assert!(
            !o.status.success() && String::from_utf8_lossy(&o.stderr).contains(want),
            "{want}: {}",
            text(&o)
        );
    }

    // An image archive without pose_left.txt (and a depth archive without one either).
    let img = serve(&server, "/bad/image_left.zip", zip_of_files(&images));
    let w = Work::new(&manifest(&img, &dep));
    assert_expected_file(&w.fetch("tartanair"), "Pnnn/pose_left.txt");
}

// ---------------------------------------------------------------------------
// TUM-VI (EuRoC-format export, 512×512 16-bit)

const TUMVI_CAMCHAIN: &str = "cam0:
  T_cam_imu:
  - [-0.9995250378696743, 0.0075019185074052044, -0.02989013031643309, 0.045574835649698026]
  - [0.029615343885863205, -0.03439736061393144, -0.998969345370175, -0.071161801837997044]
  - [-0.008522328211654736, -0.9993800792498829, 0.03415885127385616, -0.044681254117144367]
  - [0.0, 0.0, 0.0, 1.0]
  camera_model: pinhole
  distortion_coeffs: [0.0034823894022493434, 0.0007150348452162257, -0.0020532361418706202,
    0.00020293673591811182]
  distortion_model: equidistant
  intrinsics: [190.97847715128717, 190.9733070521226, 254.93170605935475, 256.8974428996504]
  resolution: [512, 512]
  rostopic: /cam0/image_raw
cam1:
  T_cam_imu:
  - [-0.9995110484978581, 0.030299116376600627, -0.0077218830287333565, -0.053697434688869734]
  - [0.008104079263822521, 0.012511643720192351, -0.9998888851620987, -0.046131737923635924]
  - [-0.030199136245891378, -0.9994625667418545, -0.012751072573940885, -0.07149261284195751]
  - [0.0, 0.0, 0.0, 1.0]
  camera_model: pinhole
  distortion_coeffs: [0.0034003170790442797, 0.001766278153469831, -0.00266312569781606,
    0.0003299517423931039]
  distortion_model: equidistant
  intrinsics: [190.44236969414825, 190.4344384721956, 252.59949716835982, 254.91723064636983]
  resolution: [512, 512]
  rostopic: /cam1/image_raw
";

fn tumvi_tar(root: &str, with_camchain: bool) -> Vec<u8> {
    let t0: u64 = 1520530308199447626;
    let mut files = Vec::new();
    let mut cam = String::from("#timestamp [ns],filename\n");
    for i in 0..3u64 {
        let t = t0 + i * 50_000_000;
        cam.push_str(&format!("{t},{t}.png\n"));
        files.push((
            format!("{root}/mav0/cam0/data/{t}.png"),
            png(512, 512, true, true, i as u8),
        ));
        files.push((
            format!("{root}/mav0/cam1/data/{t}.png"),
            png(512, 512, true, true, 1),
        ));
    }
    files.push((
        format!("{root}/mav0/cam0/data.csv"),
        cam.clone().into_bytes(),
    ));
    files.push((format!("{root}/mav0/cam1/data.csv"), cam.into_bytes()));
    files.push((
        format!("{root}/mav0/imu0/data.csv"),
        format!("#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]\n{t0},-0.0387,0.0105,0.0129,9.5612,0.1287,-1.9163\n").into_bytes(),
    ));
    files.push((
        format!("{root}/mav0/mocap0/data.csv"),
        format!(
            "#timestamp [ns],p_RS_R_x [m],p_RS_R_y [m],p_RS_R_z [m],q_RS_w [],q_RS_x [],q_RS_y [],q_RS_z []\n\
             {},0.9572,-0.4215,1.3624,0.0178,-0.3659,0.9303,0.0212\n\
             {},0.9573,-0.4214,1.3625,0.0179,-0.3658,0.9304,0.0211\n",
            t0 - 1_000_000,
            t0 + 7_333_333
        )
        .into_bytes(),
    ));
    if with_camchain {
        files.push((
            format!("{root}/dso/camchain.yaml"),
            TUMVI_CAMCHAIN.as_bytes().to_vec(),
        ));
        files.push((
            format!("{root}/dso/imu_config.yaml"),
            b"accelerometer_noise_density: 0.0028\n".to_vec(),
        ));
    }
    tar_of_files(&files)
}

// The camchain's published digits, parsed like the adapter parses them.
#[allow(clippy::excessive_precision)]
#[test]
fn tum_vi_tar_adapts_ns_wxyz_and_an_equidistant_calibration() {
    let server = Server::start();
    let url = "/tumvi/exported/euroc/512_16/dataset-room1_512_16.tar";
    let good = serve(&server, url, tumvi_tar("dataset-room1_512_16", true));
    let manifest = |urls: &str| {
        format!(
            "datasets:\n  tum_vi:\n    kind: tum_vi\n    sequences:\n\
             \x20     - {{name: dataset-room1_512_16, tags: [room], urls: {urls}}}\n"
        )
    };
    let w = Work::new(&manifest(&good));
    let out = w.fetch("tum_vi");
    assert!(out.status.success(), "{}", text(&out));
    let dir = w.data().join("tum_vi/dataset-room1_512_16");
    let rgb = lines(&dir.join("rgb.txt"));
    assert_eq!(rgb[0], "1520530308.199447626 rgb/1520530308199447626.png");
    assert_eq!(rgb[2], "1520530308.299447626 rgb/1520530308299447626.png");
    // ns → s exactly, w x y z → x y z w.
    assert_eq!(
        lines(&dir.join("groundtruth.txt")),
        [
            "1520530308.198447626 0.957200000 -0.421500000 1.362400000 -0.365900000 0.930300000 0.021200000 0.017800000",
            "1520530308.206780959 0.957300000 -0.421400000 1.362500000 -0.365800000 0.930400000 0.021100000 0.017900000"
        ]
    );
    let c = calib(&dir);
    assert_eq!(
        (
            c.camera_model.as_str(),
            c.distortion_model.as_str(),
            c.width,
            c.height,
            c.color.as_str()
        ),
        ("equidistant", "equidistant", 512, 512, "gray")
    );
    assert_eq!(
        (c.fx, c.fy, c.cx, c.cy),
        (
            190.97847715128717,
            190.9733070521226,
            254.93170605935475,
            256.8974428996504
        )
    );
    assert_eq!(
        (c.k1, c.k2, c.k3, c.k4, c.p1, c.p2),
        (
            0.0034823894022493434,
            0.0007150348452162257,
            -0.0020532361418706202,
            Some(0.00020293673591811182),
            0.0,
            0.0
        )
    );
    assert_eq!((c.fps, c.depth_factor), (20.0, None));
    assert!(read(&dir.join("calibration.yaml")).contains("\nk4: 0.00020293673591811182\n"));
    let m = seq_json(&dir);
    assert_eq!(
        (m["groundtruth_frame"].as_str(), m["has_depth"].as_bool()),
        (Some("body"), Some(false))
    );
    // T_BS = T_cam_imu⁻¹: its translation is −Rᵀ t of the camchain's row.
    let t_bs: Vec<f64> = m["extrinsics"]["T_BS"]
        .as_array()
        .expect("T_BS")
        .iter()
        .map(|v| v.as_f64().expect("number"))
        .collect();
    let r = [
        [
            -0.9995250378696743,
            0.0075019185074052044,
            -0.02989013031643309,
        ],
        [
            0.029615343885863205,
            -0.03439736061393144,
            -0.998969345370175,
        ],
        [
            -0.008522328211654736,
            -0.9993800792498829,
            0.03415885127385616,
        ],
    ];
    let t = [
        0.045574835649698026,
        -0.071161801837997044,
        -0.044681254117144367,
    ];
    for i in 0..3 {
        let want = -(0..3).map(|k| r[k][i] * t[k]).sum::<f64>();
        assert!((t_bs[4 * i + 3] - want).abs() < 1e-12, "{t_bs:?}");
        assert!((t_bs[4 * i] - r[0][i]).abs() < 1e-15);
    }
    assert!(m["conventions"]["groundtruth"]
        .as_str()
        .expect("gt")
        .contains("w x y z"));

    // Without the Kalibr camchain there is no calibration: named.
    let bad = serve(
        &server,
        "/bad/dataset-room2_512_16.tar",
        tumvi_tar("dataset-room2_512_16", false),
    );
    let w = Work::new(&manifest(&bad));
    assert_expected_file(&w.fetch("tum_vi"), "dso/camchain.yaml");
}

/// The runners that only model pinhole + radtan refuse TUM-VI's equidistant
/// calibration with a clear message (exit 2), before starting any algorithm.
/// orb_slam3 and colmap_sfm run under the system python3 here (EVALCTL_VENV =
/// its prefix: PyYAML is all they import before the check).
#[test]
fn pinhole_only_runners_refuse_an_equidistant_calibration() {
    let dir = tempfile::tempdir().expect("tmp");
    let cal = evalctl::adapt::Calibration {
        schema: 1,
        camera_model: "equidistant".into(),
        width: 512,
        height: 512,
        fx: 190.97847715128717,
        fy: 190.9733070521226,
        cx: 254.93170605935475,
        cy: 256.8974428996504,
        distortion_model: "equidistant".into(),
        k1: 0.0034823894022493434,
        k2: 0.0007150348452162257,
        p1: 0.0,
        p2: 0.0,
        k3: -0.0020532361418706202,
        k4: Some(0.00020293673591811182),
        fps: 20.0,
        depth_factor: None,
        color: "gray".into(),
    };
    let calib = dir.path().join("calibration.yaml");
    std::fs::write(&calib, cal.to_yaml()).expect("write");
    assert_eq!(
        evalctl::adapt::Calibration::load(&calib).expect("load"),
        cal
    );
    let seq = dir.path().join("seq");
    std::fs::create_dir_all(&seq).expect("seq");
    std::fs::write(seq.join("rgb.txt"), "0.0 rgb/0.png\n").expect("rgb.txt");
    let prefix = Command::new("python3")
        .args(["-c", "import sys; print(sys.prefix)"])
        .output()
        .expect("python3");
    let prefix = String::from_utf8_lossy(&prefix.stdout).trim().to_string();
    let repo = checkout::repo();
    for runner in ["orb_slam2", "lsd_slam", "orb_slam3", "colmap_sfm"] {
        let out = dir.path().join(format!("out_{runner}"));
        std::fs::create_dir_all(&out).expect("out");
        let o = Command::new("python3")
            .arg(repo.join("runners").join(runner).join("run"))
            .arg(&seq)
            .arg(&calib)
            .arg(&out)
            .env("EVALCTL_VENV", &prefix)
            .output()
            .expect("runner");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            o.status.code() == Some(2)
                && err.contains("'equidistant'")
                && err.contains("not supported"),
            "{runner}: {}",
            text(&o)
        );
    }
}

/// The shipped manifest lists every sequence of the six datasets under its adapter.
#[test]
fn the_shipped_manifest_lists_the_six_new_datasets_with_every_sequence() {
    let manifest = checkout::repo().join("datasets.yaml");
    let o = evalctl()
        .args(["datasets", "list", "--manifest"])
        .arg(&manifest)
        .arg("--data-root")
        .arg(tempfile::tempdir().expect("tmp").path())
        .output()
        .expect("list");
    assert!(o.status.success(), "{}", text(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    for (name, kind, n) in [
        ("tum_vi", "tum_vi", 28),
        ("eth3d", "eth3d", 86),
        ("bonn_rgbd", "bonn", 26),
        ("seven_scenes", "seven_scenes", 46),
        ("replica", "replica", 8),
        ("tartanair", "tartanair", 369),
    ] {
        let line = out
            .lines()
            .find(|l| l.split_whitespace().next() == Some(name))
            .unwrap_or_else(|| panic!("{name} not listed: {out}"));
        let cols: Vec<&str> = line.split_whitespace().collect();
        assert_eq!((cols[1], cols[2]), (kind, n.to_string().as_str()), "{line}");
    }
    // The shipped entries point at the published hosts.
    let text = read(&manifest);
    for host in [
        "https://cdn3.vision.in.tum.de/tumvi/exported/euroc/512_16/dataset-corridor1_512_16.tar",
        "https://www.eth3d.net/data/slam/datasets/sofa_1_rgbd.zip",
        "https://www.ipb.uni-bonn.de/html/projects/rgbd_dynamic2019/rgbd_bonn_balloon.zip",
        "http://download.microsoft.com/download/2/8/5/28564B23-0828-408F-8631-23B1EFF1DAC8/chess.zip",
        "https://cvg-data.inf.ethz.ch/nice-slam/data/Replica.zip",
        "https://airlab-share.andrew.cmu.edu:8081/tartanair/westerndesert/Hard/depth_left.zip",
    ] {
        assert!(text.contains(host), "{host}");
    }
}
