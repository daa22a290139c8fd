//! Bonn RGB-D Dynamic (Palazzolo et al., IROS 2019): `rgbd_bonn_<seq>.zip`
//! unpacks to `rgbd_bonn_<seq>/{rgb/, depth/, rgb.txt, depth.txt, groundtruth.txt}`,
//! the TUM RGB-D layout and formats: `#` header lines, times in seconds,
//! 16-bit depth PNGs at 5000 per metre registered to the colour image, ground
//! truth `timestamp tx ty tz qx qy qz qw` from an OptiTrack system (kept as
//! published, no frame conversion). The camera is the dataset's own ASUS Xtion
//! (640×480, 30 Hz), not a TUM one: the manifest's camera when the sequence
//! names one, else [`CAMERA`], the calibration published on the dataset page.

use super::prelude::*;
use super::tum::{copy_tum_layout, TumLayout};

/// The published colour calibration (fx fy cx cy, radtan k1 k2 p1 p2 k3).
pub const CAMERA: Camera = Camera {
    width: Some(640),
    height: Some(480),
    fx: 542.822841,
    fy: 542.576870,
    cx: 315.593520,
    cy: 237.756098,
    k1: 0.039903,
    k2: -0.099343,
    p1: -0.000730,
    p2: -0.000144,
    k3: 0.0,
    fps: Some(30.0),
    depth_factor: Some(5000.0),
};

/// What `sequence.json` states for the TUM-format datasets (TUM-like lists, TUM ground truth).
pub(crate) fn tum_conventions(depth: &str) -> serde_json::Value {
    serde_json::json!({
        "timestamps": "seconds, as published (rgb.txt, depth.txt, groundtruth.txt)",
        "groundtruth": "TUM `t tx ty tz qx qy qz qw`: metres, quaternion order x y z w, camera-to-world",
        "frame_conversion": "none (the published poses are already in TUM format)",
        "depth": depth,
    })
}

pub fn adapt(input: &AdaptInput) -> Result<Adapted, AdaptError> {
    let hint = "a Bonn RGB-D Dynamic zip unpacks to rgbd_bonn_<sequence>/rgb.txt, rgb/, depth.txt, depth/, groundtruth.txt";
    let root = find_dir(input.raw, 3, &|d| d.join("rgb.txt").is_file())
        .ok_or_else(|| input.missing("rgb.txt", hint))?;
    let TumLayout {
        rgb,
        has_depth,
        has_groundtruth,
    } = copy_tum_layout(input, &root, Some(hint))?;
    let camera = input.camera().unwrap_or(&CAMERA);
    let size = png_size(&input.out.join(&rgb[0].path))?;
    let times: Vec<f64> = rgb.iter().map(|f| f.t).collect();
    let mut calibration = Calibration::from_camera(camera, size, fps_of(&times), "rgb");
    if calibration.depth_factor.is_none() && has_depth {
        calibration.depth_factor = Some(5000.0);
    }
    Ok(Adapted {
        calibration,
        frames: rgb.len(),
        duration: duration_of(&rgb),
        has_depth,
        has_groundtruth,
        groundtruth_frame: "camera".into(),
        extrinsics: None,
        conventions: Some(tum_conventions(
            "16-bit PNG, 5000 per metre, registered to the colour camera",
        )),
        notes: vec![format!(
            "camera: {} (Bonn's own Xtion calibration, not a TUM camera)",
            if input.camera().is_some() {
                "the manifest's"
            } else {
                "the published one built into the adapter"
            }
        )],
        content_sha256: None,
    })
}
