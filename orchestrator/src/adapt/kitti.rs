//! KITTI odometry: `dataset/sequences/NN/{image_0/NNNNNN.png, times.txt, calib.txt}`
//! and `dataset/poses/NN.txt`.
//!
//! `times.txt` holds one time per frame (seconds from the sequence start);
//! `poses/NN.txt` one 3×4 row-major matrix per frame, the left camera's pose
//! in the first camera's frame (camera-to-world), which becomes TUM
//! `t tx ty tz qx qy qz qw` with t from times.txt of the same line. The
//! intrinsics are P0 of calib.txt (the rectified left grey camera):
//! fx = `P0[0]`, fy = `P0[5]`, cx = `P0[2]`, cy = `P0[6]`; images are rectified, so no
//! distortion. Sequences 11–21 have no poses.

use super::prelude::*;

/// P0 → (fx, fy, cx, cy) from a KITTI `calib.txt` (`P0: 12 numbers`).
pub fn intrinsics_from_calib(path: &Path) -> Result<(f64, f64, f64, f64), AdaptError> {
    for (line, cols) in read_rows(path)? {
        if cols.first().map(String::as_str) == Some("P0:") {
            if cols.len() != 13 {
                return Err(AdaptError::Format {
                    file: path.to_path_buf(),
                    line,
                    message: format!("P0 needs 12 numbers, found {}", cols.len() - 1),
                });
            }
            let p = |i: usize| parse_f64(path, line, &cols[i + 1], "P0 entry");
            return Ok((p(0)?, p(5)?, p(2)?, p(6)?));
        }
    }
    Err(AdaptError::Format {
        file: path.to_path_buf(),
        line: 0,
        message: "no `P0:` line".into(),
    })
}

/// Convert KITTI 3×4 poses + times to TUM rows.
pub fn poses_to_tum(poses: &Path, times: &[String]) -> Result<Vec<GtRow>, AdaptError> {
    let mut out = Vec::with_capacity(times.len());
    for_each_pose_row::<12>(
        poses,
        times.len(),
        &format!("times.txt has {} frames", times.len()),
        "(3x4 row-major)",
        "pose entry",
        |_, i, m| {
            let q = quat_from_rot([[m[0], m[1], m[2]], [m[4], m[5], m[6]], [m[8], m[9], m[10]]]);
            out.push((
                times[i].clone(),
                [m[3], m[7], m[11], q[0], q[1], q[2], q[3]],
            ));
            Ok(())
        },
    )?;
    Ok(out)
}

pub fn adapt(input: &AdaptInput) -> Result<Adapted, AdaptError> {
    let n = &input.sequence.name;
    let rel = format!("dataset/sequences/{n}");
    let hint = "data_odometry_gray.zip holds dataset/sequences/NN/{image_0/, times.txt, calib.txt}";
    let root = find_dir(input.raw, 2, &|d| d.join(&rel).join("times.txt").is_file())
        .ok_or_else(|| input.missing(&format!("{rel}/times.txt"), hint))?;
    let seq = root.join(&rel);
    let out = input.out;
    let times_path = seq.join("times.txt");
    let mut times = Vec::new();
    for (line, cols) in read_rows(&times_path)? {
        let t = parse_f64(&times_path, line, &cols[0], "time")?;
        times.push((format!("{t:.6}"), t));
    }
    let img = seq.join("image_0");
    if !img.is_dir() {
        return Err(input.missing(&format!("{rel}/image_0/"), hint));
    }
    let mut rgb = Vec::with_capacity(times.len());
    for (i, (text, t)) in times.iter().enumerate() {
        let name = format!("{i:06}.png");
        if !img.join(&name).is_file() {
            return Err(AdaptError::Format {
                file: times_path.clone(),
                line: i + 1,
                message: format!("frame {i}: expected image_0/{name}"),
            });
        }
        rgb.push(Frame {
            t: *t,
            t_text: text.clone(),
            path: format!("rgb/{name}"),
        });
    }
    if rgb.is_empty() {
        return Err(input.missing(&format!("frames in {rel}/times.txt"), hint));
    }
    move_dir(&img, &out.join("rgb"))?;
    write_frame_list(&out.join("rgb.txt"), &mut rgb)?;

    let calib = seq.join("calib.txt");
    if !calib.is_file() {
        return Err(input.missing(&format!("{rel}/calib.txt"), hint));
    }
    let (fx, fy, cx, cy) = intrinsics_from_calib(&calib)?;
    let size = png_size(&out.join(&rgb[0].path))?;
    let t_only: Vec<f64> = times.iter().map(|x| x.1).collect();
    let camera = Camera {
        fx,
        fy,
        cx,
        cy,
        fps: Some(10.0),
        ..Default::default()
    };
    let _ = fps_of(&t_only);
    let calibration =
        Calibration::from_camera(input.camera().unwrap_or(&camera), size, 10.0, "gray");

    let poses = find_dir(input.raw, 2, &|d| {
        d.join(format!("dataset/poses/{n}.txt")).is_file()
    })
    .map(|d| d.join(format!("dataset/poses/{n}.txt")));
    let mut notes = vec![
        "intrinsics from P0 of calib.txt (rectified left grey camera, no distortion)".to_string(),
    ];
    let has_groundtruth = match poses {
        Some(p) => {
            let texts: Vec<String> = times.iter().map(|x| x.0.clone()).collect();
            let mut rows = poses_to_tum(&p, &texts)?;
            write_groundtruth(&out.join("groundtruth.txt"), &mut rows)?;
            true
        }
        None => {
            notes.push(format!(
                "no dataset/poses/{n}.txt (KITTI publishes poses for 00-10 only)"
            ));
            false
        }
    };
    Ok(Adapted {
        calibration,
        frames: rgb.len(),
        duration: duration_of(&rgb),
        has_depth: false,
        has_groundtruth,
        groundtruth_frame: "camera".into(),
        extrinsics: None,
        conventions: None,
        notes,
        content_sha256: None,
    })
}
