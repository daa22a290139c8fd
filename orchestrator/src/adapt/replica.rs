//! Replica as rendered and distributed by NICE-SLAM (`Replica.zip`):
//! `Replica/<scene>/results/frameXXXXXX.jpg` (1200×680 colour),
//! `Replica/<scene>/results/depthXXXXXX.png` (16-bit, 6553.5 per metre),
//! `Replica/<scene>/traj.txt` (one 4×4 row-major camera-to-world matrix per
//! line, 16 numbers, OpenCV camera axes x right, y down, z forward — NICE-SLAM
//! flips y and z itself when it loads them) and `Replica/cam_params.json`
//! (`{"camera": {"w", "h", "fx", "fy", "cx", "cy", "scale"}}`).
//!
//! No timestamps: time = frame index / fps (the manifest camera's `fps`, else
//! 30 Hz), stated in `sequence.json`. Line i of traj.txt is frame i's pose; a
//! count that differs from the frames is an error. Intrinsics and depth scale
//! come from cam_params.json when the archive has it, else the manifest camera,
//! else [`CAMERA`] (the values of NICE-SLAM's configs).

use serde::Deserialize;

use super::prelude::*;
use super::seven_scenes::matrix_to_tum;

/// Assumed frame rate of the index-timed renderings.
pub const RATE_HZ: f64 = 30.0;

/// NICE-SLAM's Replica camera (configs/Replica/replica.yaml, cam_params.json).
pub const CAMERA: Camera = Camera {
    width: Some(1200),
    height: Some(680),
    fx: 600.0,
    fy: 600.0,
    cx: 599.5,
    cy: 339.5,
    k1: 0.0,
    k2: 0.0,
    p1: 0.0,
    p2: 0.0,
    k3: 0.0,
    fps: Some(RATE_HZ),
    depth_factor: Some(6553.5),
};

#[derive(Deserialize)]
struct CamParams {
    camera: CamParamsCamera,
}

#[derive(Deserialize)]
struct CamParamsCamera {
    w: u32,
    h: u32,
    fx: f64,
    fy: f64,
    cx: f64,
    cy: f64,
    scale: f64,
}

fn read_cam_params(path: &Path) -> Result<Camera, AdaptError> {
    let text = std::fs::read_to_string(path).map_err(io_err(path))?;
    let p: CamParams = serde_json::from_str(&text).map_err(|e| AdaptError::Format {
        file: path.to_path_buf(),
        line: e.line(),
        message: format!("{e} (expected {{\"camera\": {{\"w\", \"h\", \"fx\", \"fy\", \"cx\", \"cy\", \"scale\"}}}})"),
    })?;
    let c = p.camera;
    if ![c.fx, c.fy, c.cx, c.cy, c.scale]
        .iter()
        .all(|v| v.is_finite())
        || c.scale <= 0.0
    {
        return Err(AdaptError::Format {
            file: path.to_path_buf(),
            line: 0,
            message: "intrinsics must be finite and scale > 0".into(),
        });
    }
    Ok(Camera {
        width: Some(c.w),
        height: Some(c.h),
        fx: c.fx,
        fy: c.fy,
        cx: c.cx,
        cy: c.cy,
        depth_factor: Some(c.scale),
        ..Default::default()
    })
}

pub fn adapt(input: &AdaptInput) -> Result<Adapted, AdaptError> {
    let hint = "NICE-SLAM's Replica.zip holds Replica/<scene>/traj.txt and Replica/<scene>/results/frame000000.jpg, depth000000.png";
    let root = find_dir(input.raw, 3, &|d| d.join("results").is_dir())
        .ok_or_else(|| input.missing("<scene>/results/", hint))?;
    let traj = root.join("traj.txt");
    if !traj.is_file() {
        return Err(input.missing("<scene>/traj.txt", hint));
    }
    let results = root.join("results");
    if !results.join("frame000000.jpg").is_file() {
        return Err(input.missing("<scene>/results/frame000000.jpg", hint));
    }
    let mut params = Vec::new();
    super::icl_nuim::find_files(input.raw, "cam_params.json", 3, &mut params);
    params.sort();
    let from_file = params.first().map(|p| read_cam_params(p)).transpose()?;
    let camera = from_file
        .as_ref()
        .or(input.camera())
        .unwrap_or(&CAMERA)
        .clone();
    let fps = input
        .camera()
        .and_then(|c| c.fps)
        .or(camera.fps)
        .unwrap_or(RATE_HZ);

    let out = input.out;
    for d in ["rgb", "depth"] {
        std::fs::create_dir_all(out.join(d)).map_err(io_err(out))?;
    }
    let (mut rgb, mut depth) = (Vec::new(), Vec::new());
    for i in 0.. {
        let name = format!("frame{i:06}.jpg");
        let src = results.join(&name);
        if !src.is_file() {
            break;
        }
        let t = i as f64 / fps;
        let t_text = format!("{t:.6}");
        std::fs::rename(&src, out.join("rgb").join(&name)).map_err(io_err(&src))?;
        rgb.push(Frame {
            t,
            t_text: t_text.clone(),
            path: format!("rgb/{name}"),
        });
        let dname = format!("depth{i:06}.png");
        let dsrc = results.join(&dname);
        if dsrc.is_file() {
            std::fs::rename(&dsrc, out.join("depth").join(&dname)).map_err(io_err(&dsrc))?;
            depth.push(Frame {
                t,
                t_text,
                path: format!("depth/{dname}"),
            });
        }
    }
    let has_depth = !depth.is_empty();
    if has_depth && depth.len() != rgb.len() {
        return Err(input.missing(
            &format!("<scene>/results/depth{:06}.png", depth.len()),
            "every frame has a depth image",
        ));
    }
    let mut gt = Vec::with_capacity(rgb.len());
    for_each_pose_row::<16>(
        &traj,
        rgb.len(),
        &format!(
            "results/ has {} frames (one 4x4 matrix per line, line i = frame i)",
            rgb.len()
        ),
        "(4x4 row-major)",
        "matrix entry",
        |_, i, m| {
            gt.push((rgb[i].t_text.clone(), matrix_to_tum(&traj, m)?));
            Ok(())
        },
    )?;
    write_frame_list(&out.join("rgb.txt"), &mut rgb)?;
    if has_depth {
        write_frame_list(&out.join("depth.txt"), &mut depth)?;
    } else {
        let _ = std::fs::remove_dir(out.join("depth"));
    }
    write_groundtruth(&out.join("groundtruth.txt"), &mut gt)?;
    // JPEG frames: the size is the camera's (no PNG header to read).
    let size = (camera.width.unwrap_or(1200), camera.height.unwrap_or(680));
    let calibration = Calibration::from_camera(&camera, size, fps, "rgb");
    let depth_note = format!(
        "16-bit PNG, {} per metre",
        calibration.depth_factor.unwrap_or(6553.5)
    );
    let source = if from_file.is_some() {
        "cam_params.json"
    } else if input.camera().is_some() {
        "the manifest camera"
    } else {
        "NICE-SLAM's published values (built in)"
    };
    Ok(Adapted {
        calibration,
        frames: rgb.len(),
        duration: duration_of(&rgb),
        has_depth,
        has_groundtruth: true,
        groundtruth_frame: "camera".into(),
        extrinsics: None,
        conventions: Some(serde_json::json!({
            "timestamps": format!("none published: t = frame index / {fps} Hz (assumed)"),
            "groundtruth": "traj.txt line i = frame i, 4x4 row-major camera-to-world (metres) -> TUM `t tx ty tz qx qy qz qw`, quaternion order x y z w",
            "frame_conversion": "none (OpenCV camera axes x right, y down, z forward, as in traj.txt; NICE-SLAM's own y/z flip is not applied)",
            "depth": depth_note,
        })),
        notes: vec![
            format!("timestamps = frame index / {fps} Hz (the NICE-SLAM renderings have none)"),
            format!("intrinsics and depth scale from {source}"),
        ],
        content_sha256: None,
    })
}
