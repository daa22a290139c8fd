//! Canonical sequences generated for the tests (docs/runner-api.md's layout:
//! `rgb.txt`, `groundtruth.txt`, `calibration.yaml`, optionally
//! `sequence.json`), each from a fixed seed or a closed formula so that every
//! metric of a run on them is a fixed number. The areas need different
//! trajectories, so each writer is named after the path it writes.

use std::ops::Range;
use std::path::{Path, PathBuf};

use posetools::Track;
use rand::{Rng, SeedableRng};

/// The pinhole camera of the helix sequences, in the full calibration schema.
#[cfg(feature = "docker")]
const HELIX_CALIBRATION: &str = "schema: 1\ncamera_model: pinhole\nwidth: 640\nheight: 480\nfx: 500\nfy: 500\ncx: 320\ncy: 240\ndistortion_model: radtan\nk1: 0\nk2: 0\np1: 0\np2: 0\nk3: 0\nfps: 10\ndepth_factor: null\ncolor: gray\n";

/// The small pinhole camera of the generated sequences that no runner images.
const TINY_CALIBRATION: &str = "model: pinhole\nwidth: 64\nheight: 48\nfx: 50.0\nfy: 50.0\ncx: 32.0\ncy: 24.0\ndistortion: [0, 0, 0, 0, 0]\nfps: 10\n";

/// A helix ground truth of `n` frames at 10 Hz from t = 1 s (not degenerate
/// for SE3/Sim3), without header lines.
#[cfg(feature = "docker")]
fn helix_groundtruth(n: usize) -> String {
    (0..n)
        .map(|i| {
            let t = 1.0 + i as f64 * 0.1;
            let a = i as f64 * 0.3;
            format!(
                "{t:.6} {:.6} {:.6} {:.6} 0 0 {:.6} {:.6}\n",
                a.cos(),
                a.sin(),
                0.05 * i as f64,
                (a / 2.0).sin(),
                (a / 2.0).cos()
            )
        })
        .collect()
}

/// The sequence folder `dir` on [`helix_groundtruth`] of `n` frames, with
/// an rgb.txt naming frames `rgb/000.png`… and [`HELIX_CALIBRATION`]; the
/// docker and image areas run their images on it.
#[cfg(feature = "docker")]
pub fn write_helix_sequence(dir: &Path, n: usize) {
    std::fs::create_dir_all(dir).expect("sequence dir");
    let gt = helix_groundtruth(n);
    let rgb: String = gt
        .lines()
        .enumerate()
        .map(|(i, l)| format!("{} rgb/{i:03}.png\n", l.split(' ').next().unwrap_or("0")))
        .collect();
    std::fs::write(dir.join("rgb.txt"), rgb).expect("rgb.txt");
    std::fs::write(dir.join("groundtruth.txt"), gt).expect("groundtruth.txt");
    std::fs::write(dir.join("calibration.yaml"), HELIX_CALIBRATION).expect("calibration.yaml");
}

/// The sequence folder `dir`: 60 frames at 10 Hz from t = 100 s on a helix
/// starting at angle `phase` (fixed, no randomness needed), with header lines,
/// and a short calibration.
pub fn write_phased_helix_sequence(dir: &Path, phase: f64) {
    std::fs::create_dir_all(dir.join("rgb")).expect("mkdir");
    let mut rgb = String::from("# timestamp filename\n");
    let mut gt = String::from("# timestamp tx ty tz qx qy qz qw\n");
    for i in 0..60 {
        let t = 100.0 + i as f64 * 0.1;
        let a = phase + i as f64 * 0.05;
        let half = a / 2.0;
        rgb.push_str(&format!("{t:.6} rgb/{t:.6}.png\n"));
        gt.push_str(&format!(
            "{t:.6} {:.6} {:.6} {:.6} 0 0 {:.9} {:.9}\n",
            a.cos(),
            a.sin(),
            0.02 * i as f64,
            half.sin(),
            half.cos()
        ));
    }
    std::fs::write(dir.join("rgb.txt"), rgb).expect("rgb.txt");
    std::fs::write(dir.join("groundtruth.txt"), gt).expect("groundtruth.txt");
    std::fs::write(
        dir.join("calibration.yaml"),
        "model: pinhole\nwidth: 640\nheight: 480\nfx: 500\nfy: 500\ncx: 320\ncy: 240\nfps: 10\n",
    )
    .expect("calibration.yaml");
}

/// The z amplitudes [`write_sinusoid_sequence`] draws from: as wide as x and y,
/// or a flatter path.
pub const Z_LIKE_XY: Range<f64> = 0.5..2.0;
pub const Z_FLAT: Range<f64> = 0.1..0.5;

/// `data/<dataset>/<name>`: `n` frames at 10 Hz from t = 100 s, the ground
/// truth a seeded smooth trajectory (a sinusoid per axis, amplitudes of x and
/// y from 0.5..2.0 and of z from `z_amplitude`, plus a yaw), calibration.yaml
/// and a sequence.json with the seed as checksum and `tags`.
pub fn write_sinusoid_sequence(
    data: &Path,
    dataset: &str,
    name: &str,
    n: usize,
    seed: u64,
    z_amplitude: Range<f64>,
    tags: &[&str],
) {
    let dir = data.join(dataset).join(name);
    std::fs::create_dir_all(dir.join("rgb")).expect("sequence dir");
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let amp: [f64; 3] = [
        rng.random_range(0.5..2.0),
        rng.random_range(0.5..2.0),
        rng.random_range(z_amplitude),
    ];
    let freq: [f64; 3] = [
        rng.random_range(0.2..0.8),
        rng.random_range(0.2..0.8),
        rng.random_range(0.2..0.8),
    ];
    let mut rgb = String::from("# timestamp filename\n");
    let mut gt = String::from("# timestamp tx ty tz qx qy qz qw\n");
    for i in 0..n {
        let t = 100.0 + i as f64 * 0.1;
        rgb += &format!("{t:.6} rgb/{t:.6}.png\n");
        let p: Vec<f64> = (0..3).map(|k| amp[k] * (freq[k] * t).sin()).collect();
        let yaw: f64 = 0.3 * (0.5 * t).sin();
        gt += &format!(
            "{t:.6} {:.6} {:.6} {:.6} 0 0 {:.9} {:.9}\n",
            p[0],
            p[1],
            p[2],
            (yaw / 2.0).sin(),
            (yaw / 2.0).cos()
        );
    }
    std::fs::write(dir.join("rgb.txt"), rgb).expect("rgb.txt");
    std::fs::write(dir.join("groundtruth.txt"), gt).expect("groundtruth.txt");
    std::fs::write(dir.join("calibration.yaml"), TINY_CALIBRATION).expect("calibration.yaml");
    let meta = serde_json::json!({
        "dataset": dataset, "sequence": name, "sha256": format!("{seed:064x}"),
        "adapter_version": 1, "tags": tags,
    });
    std::fs::write(dir.join("sequence.json"), meta.to_string()).expect("sequence.json");
}

/// `root/data/synth/loop`: 240 frames at 10 Hz on posetools' seeded
/// synthetic smooth 3D path, rgb.txt and groundtruth.txt only. Returns
/// (sequence folder, ground truth).
pub fn write_synthetic_track_sequence(root: &Path) -> (PathBuf, Track) {
    let dir = root.join("data/synth/loop");
    std::fs::create_dir_all(&dir).expect("mkdir");
    let gt = Track::synthetic(240, 10.0, 100.0, 5);
    let rgb: String = gt
        .stamps
        .iter()
        .map(|t| format!("{t:.6} rgb/{t:.6}.png\n"))
        .collect();
    std::fs::write(dir.join("rgb.txt"), rgb).expect("rgb.txt");
    std::fs::write(
        dir.join("groundtruth.txt"),
        posetools::io::tum::to_string(&gt),
    )
    .expect("groundtruth.txt");
    (dir, gt)
}
