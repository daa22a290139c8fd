//! Microsoft 7-Scenes (Shotton et al., CVPR 2013): one zip per scene holding
//! `<scene>/seq-XX.zip` (unpacked in place by fetch), each `seq-XX/` with
//! `frame-XXXXXX.color.png` (640×480 RGB), `frame-XXXXXX.depth.png` (16-bit,
//! millimetres, 65535 = no depth; the raw Kinect depth, not registered to the
//! colour image) and `frame-XXXXXX.pose.txt`: a 4×4 row-major
//! camera-to-world matrix (KinectFusion), four lines of four numbers.
//!
//! There are no timestamps: time = frame index / fps (the manifest camera's
//! `fps`, else 30 Hz, the Kinect's rate), stated in `sequence.json`. Intrinsics
//! are the ones the dataset page gives for all scenes (fx = fy = 585, cx 320,
//! cy 240), from the manifest camera or built in. Each pose becomes TUM
//! `t tx ty tz qx qy qz qw` (rotation projected onto SO(3) by nalgebra).

use super::prelude::*;

/// The Kinect's frame rate, assumed for the index-timed frames.
pub const RATE_HZ: f64 = 30.0;

/// The published intrinsics (every scene).
pub const CAMERA: Camera = Camera {
    width: Some(640),
    height: Some(480),
    fx: 585.0,
    fy: 585.0,
    cx: 320.0,
    cy: 240.0,
    k1: 0.0,
    k2: 0.0,
    p1: 0.0,
    p2: 0.0,
    k3: 0.0,
    fps: Some(RATE_HZ),
    depth_factor: Some(1000.0),
};

/// A 4×4 row-major matrix file (7-Scenes `.pose.txt`) → TUM position + quaternion x y z w.
pub fn read_pose_4x4(path: &Path) -> Result<[f64; 7], AdaptError> {
    let mut m = Vec::with_capacity(16);
    for (line, cols) in read_rows(path)? {
        for c in &cols {
            m.push(parse_f64(path, line, c, "matrix entry")?);
        }
    }
    matrix_to_tum(path, &m)
}

/// 16 (or 12) row-major numbers of a rigid transform → `[tx ty tz qx qy qz qw]`.
pub(crate) fn matrix_to_tum(path: &Path, m: &[f64]) -> Result<[f64; 7], AdaptError> {
    if m.len() != 16 && m.len() != 12 {
        return Err(AdaptError::Format {
            file: path.to_path_buf(),
            line: 0,
            message: format!(
                "expected a 4x4 matrix (16 numbers, row-major), found {} numbers",
                m.len()
            ),
        });
    }
    let q = quat_from_rot([[m[0], m[1], m[2]], [m[4], m[5], m[6]], [m[8], m[9], m[10]]]);
    Ok([m[3], m[7], m[11], q[0], q[1], q[2], q[3]])
}

pub fn adapt(input: &AdaptInput) -> Result<Adapted, AdaptError> {
    let hint = "a 7-Scenes <scene>.zip holds <scene>/seq-XX.zip, which unpacks to seq-XX/frame-000000.color.png, .depth.png, .pose.txt";
    let first = "frame-000000.color.png";
    let root = find_dir(input.raw, 4, &|d| d.join(first).is_file())
        .ok_or_else(|| input.missing(&format!("seq-XX/{first}"), hint))?;
    let camera = input.camera().unwrap_or(&CAMERA);
    let fps = camera.fps.unwrap_or(RATE_HZ);
    let out = input.out;
    std::fs::create_dir_all(out.join("rgb")).map_err(io_err(out))?;
    std::fs::create_dir_all(out.join("depth")).map_err(io_err(out))?;
    let (mut rgb, mut depth, mut gt) = (Vec::new(), Vec::new(), Vec::new());
    for i in 0.. {
        let stem = format!("frame-{i:06}");
        let color = root.join(format!("{stem}.color.png"));
        if !color.is_file() {
            break;
        }
        let pose = root.join(format!("{stem}.pose.txt"));
        if !pose.is_file() {
            return Err(input.missing(&format!("{stem}.pose.txt"), hint));
        }
        let t_text = format!("{:.6}", i as f64 / fps);
        let t = i as f64 / fps;
        let name = format!("{stem}.color.png");
        std::fs::rename(&color, out.join("rgb").join(&name)).map_err(io_err(&color))?;
        rgb.push(Frame {
            t,
            t_text: t_text.clone(),
            path: format!("rgb/{name}"),
        });
        let d = root.join(format!("{stem}.depth.png"));
        if d.is_file() {
            let name = format!("{stem}.depth.png");
            std::fs::rename(&d, out.join("depth").join(&name)).map_err(io_err(&d))?;
            depth.push(Frame {
                t,
                t_text: t_text.clone(),
                path: format!("depth/{name}"),
            });
        }
        gt.push((t_text, read_pose_4x4(&pose)?));
    }
    let has_depth = !depth.is_empty();
    if has_depth && depth.len() != rgb.len() {
        return Err(input.missing(
            &format!("frame-{:06}.depth.png", depth.len()),
            "every colour frame has a depth frame",
        ));
    }
    write_frame_list(&out.join("rgb.txt"), &mut rgb)?;
    if has_depth {
        write_frame_list(&out.join("depth.txt"), &mut depth)?;
    } else {
        let _ = std::fs::remove_dir(out.join("depth"));
    }
    write_groundtruth(&out.join("groundtruth.txt"), &mut gt)?;
    let size = png_size(&out.join(&rgb[0].path))?;
    let mut calibration = Calibration::from_camera(camera, size, fps, "rgb");
    if calibration.depth_factor.is_none() && has_depth {
        calibration.depth_factor = Some(1000.0);
    }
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
            "groundtruth": "from frame-XXXXXX.pose.txt, 4x4 row-major camera-to-world (metres) -> TUM `t tx ty tz qx qy qz qw`, quaternion order x y z w",
            "frame_conversion": "none (KinectFusion world frame, camera x right, y down, z forward)",
            "depth": "16-bit PNG, millimetres (depth_factor 1000), 65535 = no depth; raw Kinect depth, not registered to the colour camera",
        })),
        notes: vec![format!(
            "timestamps = frame index / {fps} Hz (7-Scenes publishes none)"
        )],
        content_sha256: None,
    })
}
