//! TartanAir v1 (Wang et al., IROS 2020): per environment and difficulty,
//! `image_left.zip` and `depth_left.zip` hold `<env>/<Easy|Hard>/<Pnnn>/`
//! with `image_left/NNNNNN_left.png` (640×480 RGB), `depth_left/NNNNNN_left_depth.npy`
//! (float32 metres, C order, 480×640) and `pose_left.txt`: one line per frame,
//! `tx ty tz qx qy qz qw` (quaternion x y z w), the left camera's pose in a
//! **NED** world with NED body axes (x forward, y right, z down).
//!
//! Conversions:
//! - poses: to the camera convention of docs/design.md (x right, y down, z forward)
//!   by the change of axes `M = [[0,0,1],[1,0,0],[0,1,0]]` (columns: the camera
//!   axes in NED body axes) applied to both frames — `R' = Mᵀ·R·M`, `t' = Mᵀ·t`
//!   (the same as tartanair_tools' `ned2cam`) — so the world is re-expressed
//!   with x = NED east, y = NED down, z = NED north, and the identity pose looks
//!   along +z;
//! - time: none published, t = frame index / fps (the manifest camera's `fps`,
//!   else 10 Hz, assumed);
//! - depth: each `.npy` becomes a 16-bit PNG in millimetres (`depth_factor`
//!   1000); depths ≤ 0, non-finite or beyond 65.535 m (the sky, ~10 km) become 0
//!   (no depth).

use super::prelude::*;

/// Assumed frame rate (TartanAir publishes no timestamps).
pub const RATE_HZ: f64 = 10.0;

/// The published intrinsics of every TartanAir v1 camera.
pub const CAMERA: Camera = Camera {
    width: Some(640),
    height: Some(480),
    fx: 320.0,
    fy: 320.0,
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

/// Depth PNG units per metre of the converted depth maps.
pub const DEPTH_FACTOR: f64 = 1000.0;

/// NED pose (`tx ty tz qx qy qz qw`) → camera-convention pose (same layout).
pub fn ned_to_camera(p: [f64; 7]) -> [f64; 7] {
    let q = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
        p[6], p[3], p[4], p[5],
    ));
    let r = q.to_rotation_matrix().into_inner();
    #[rustfmt::skip]
    let m = nalgebra::Matrix3::new(
        0.0, 0.0, 1.0,
        1.0, 0.0, 0.0,
        0.0, 1.0, 0.0,
    );
    let r2 = m.transpose() * r * m;
    let t2 = m.transpose() * nalgebra::Vector3::new(p[0], p[1], p[2]);
    let q2 = quat_from_rot([
        [r2[(0, 0)], r2[(0, 1)], r2[(0, 2)]],
        [r2[(1, 0)], r2[(1, 1)], r2[(1, 2)]],
        [r2[(2, 0)], r2[(2, 1)], r2[(2, 2)]],
    ]);
    [t2[0], t2[1], t2[2], q2[0], q2[1], q2[2], q2[3]]
}

/// A 2-D little-endian float32/float64 C-order `.npy` → (height, width, values).
pub fn read_npy_f32(path: &Path) -> Result<(usize, usize, Vec<f32>), AdaptError> {
    let bad = |m: String| AdaptError::Format {
        file: path.to_path_buf(),
        line: 0,
        message: m,
    };
    let bytes = std::fs::read(path).map_err(io_err(path))?;
    if bytes.len() < 10 || &bytes[..6] != b"\x93NUMPY" {
        return Err(bad("not a .npy file (no \\x93NUMPY magic)".into()));
    }
    let (hlen, start): (usize, usize) = match bytes[6] {
        1 => (u16::from_le_bytes([bytes[8], bytes[9]]) as usize, 10),
        2 | 3 if bytes.len() >= 12 => (
            u32::from_le_bytes([bytes[8], bytes[9], bytes[10], bytes[11]]) as usize,
            12,
        ),
        v => return Err(bad(format!("unsupported .npy version {v}"))),
    };
    let header = bytes
        .get(start..start.saturating_add(hlen))
        .and_then(|h| std::str::from_utf8(h).ok())
        .ok_or_else(|| bad("truncated .npy header".into()))?;
    let descr = header
        .split("'descr':")
        .nth(1)
        .and_then(|s| s.split('\'').nth(1))
        .ok_or_else(|| bad(format!("no descr in header `{}`", header.trim())))?;
    let itemsize = match descr {
        "<f4" => 4,
        "<f8" => 8,
        other => return Err(bad(format!("dtype `{other}`: expected <f4 or <f8"))),
    };
    if header.contains("'fortran_order': True") {
        return Err(bad("Fortran-order arrays are not supported".into()));
    }
    let shape: Vec<usize> = header
        .split("'shape':")
        .nth(1)
        .and_then(|s| s.split('(').nth(1))
        .and_then(|s| s.split(')').next())
        .map(|s| {
            s.split(',')
                .map(str::trim)
                .filter(|x| !x.is_empty())
                .filter_map(|x| x.parse().ok())
                .collect()
        })
        .unwrap_or_default();
    let [h, w] = shape[..] else {
        return Err(bad(format!("shape {shape:?}: expected (height, width)")));
    };
    let data = &bytes[start + hlen..];
    let n = h
        .checked_mul(w)
        .ok_or_else(|| bad("shape overflows".into()))?;
    if data.len() != n.saturating_mul(itemsize) {
        return Err(bad(format!(
            "{} data bytes for shape ({h}, {w}) of {descr}",
            data.len()
        )));
    }
    let values = if itemsize == 4 {
        data.chunks_exact(4)
            .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
            .collect()
    } else {
        data.chunks_exact(8)
            .map(|c| f64::from_le_bytes(c.try_into().unwrap_or([0; 8])) as f32)
            .collect()
    };
    Ok((h, w, values))
}

/// Metres → 16-bit millimetres (0 = no depth).
fn depth_png(path: &Path, h: usize, w: usize, metres: &[f32]) -> Result<Vec<u8>, AdaptError> {
    let mut data = Vec::with_capacity(metres.len() * 2);
    for &d in metres {
        let mm = f64::from(d) * DEPTH_FACTOR;
        let v = if mm.is_finite() && mm > 0.0 && mm <= 65535.0 {
            mm.round() as u16
        } else {
            0
        };
        data.extend_from_slice(&v.to_be_bytes());
    }
    let mut out = Vec::new();
    let enc_err = |e: png::EncodingError| AdaptError::Format {
        file: path.to_path_buf(),
        line: 0,
        message: format!("cannot encode depth PNG: {e}"),
    };
    {
        let mut e = png::Encoder::new(&mut out, w as u32, h as u32);
        e.set_color(png::ColorType::Grayscale);
        e.set_depth(png::BitDepth::Sixteen);
        let mut wr = e.write_header().map_err(enc_err)?;
        wr.write_image_data(&data).map_err(enc_err)?;
    }
    Ok(out)
}

pub fn adapt(input: &AdaptInput) -> Result<Adapted, AdaptError> {
    let hint = "TartanAir's <env>/<Easy|Hard>/image_left.zip holds <env>/<Easy|Hard>/Pnnn/image_left/000000_left.png and pose_left.txt";
    let root = find_dir(input.raw, 5, &|d| d.join("image_left").is_dir())
        .ok_or_else(|| input.missing("Pnnn/image_left/", hint))?;
    // pose_left.txt sits beside image_left/; else in the other archive's copy of Pnnn/.
    let poses = find_dir(input.raw, 5, &|d| d.join("pose_left.txt").is_file())
        .map(|d| d.join("pose_left.txt"));
    let poses = match (root.join("pose_left.txt"), poses) {
        (p, _) if p.is_file() => p,
        (_, Some(p)) => p,
        _ => return Err(input.missing("Pnnn/pose_left.txt", hint)),
    };
    // depth_left/ may come from the other archive, unpacked beside it in the same tree.
    let depth_dir =
        find_dir(input.raw, 5, &|d| d.join("depth_left").is_dir()).map(|d| d.join("depth_left"));
    let camera = input.camera().unwrap_or(&CAMERA);
    let fps = camera.fps.unwrap_or(RATE_HZ);
    let out = input.out;
    std::fs::create_dir_all(out.join("rgb")).map_err(io_err(out))?;
    let (mut rgb, mut depth) = (Vec::new(), Vec::new());
    for i in 0.. {
        let name = format!("{i:06}_left.png");
        let src = root.join("image_left").join(&name);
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
        if let Some(dd) = &depth_dir {
            let npy = dd.join(format!("{i:06}_left_depth.npy"));
            if npy.is_file() {
                let (h, w, v) = read_npy_f32(&npy)?;
                let png = depth_png(&npy, h, w, &v)?;
                std::fs::create_dir_all(out.join("depth")).map_err(io_err(out))?;
                let dname = format!("{i:06}_left_depth.png");
                let dst = out.join("depth").join(&dname);
                crate::fsutil::write_atomic(&dst, &png).map_err(io_err(&dst))?;
                depth.push(Frame {
                    t,
                    t_text,
                    path: format!("depth/{dname}"),
                });
            }
        }
    }
    if rgb.is_empty() {
        return Err(input.missing("Pnnn/image_left/000000_left.png", hint));
    }
    let has_depth = !depth.is_empty();
    if has_depth && depth.len() != rgb.len() {
        return Err(input.missing(
            &format!("Pnnn/depth_left/{:06}_left_depth.npy", depth.len()),
            "every image has a depth map",
        ));
    }
    let mut gt = Vec::with_capacity(rgb.len());
    for_each_pose_row::<7>(
        &poses,
        rgb.len(),
        &format!("image_left/ has {} frames (line i = frame i)", rgb.len()),
        "`tx ty tz qx qy qz qw`",
        "pose value",
        |line, i, p| {
            let norm = (p[3] * p[3] + p[4] * p[4] + p[5] * p[5] + p[6] * p[6]).sqrt();
            if (norm - 1.0).abs() > 1e-3 {
                return Err(AdaptError::Format {
                    file: poses.clone(),
                    line,
                    message: format!("quaternion norm {norm} is not 1"),
                });
            }
            gt.push((rgb[i].t_text.clone(), ned_to_camera(*p)));
            Ok(())
        },
    )?;
    write_frame_list(&out.join("rgb.txt"), &mut rgb)?;
    if has_depth {
        write_frame_list(&out.join("depth.txt"), &mut depth)?;
    }
    write_groundtruth(&out.join("groundtruth.txt"), &mut gt)?;
    let size = png_size(&out.join(&rgb[0].path))?;
    let mut calibration = Calibration::from_camera(camera, size, fps, "rgb");
    calibration.depth_factor = has_depth.then_some(DEPTH_FACTOR);
    let mut notes = vec![format!(
        "timestamps = frame index / {fps} Hz (TartanAir publishes none)"
    )];
    if !has_depth {
        notes.push("no depth_left/ (depth_left.zip not part of this sequence's sources)".into());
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
            "groundtruth": "from pose_left.txt `tx ty tz qx qy qz qw` (line i = frame i) -> TUM `t tx ty tz qx qy qz qw`, metres, quaternion order x y z w",
            "frame_conversion": "NED -> camera: R' = M^T R M, t' = M^T t with M = [[0,0,1],[1,0,0],[0,1,0]]; camera x right, y down, z forward; world x = NED east, y = NED down, z = NED north",
            "depth": "depth_left/*.npy float32 metres -> 16-bit PNG millimetres (depth_factor 1000); <= 0, non-finite or > 65.535 m -> 0",
        })),
        notes,
        content_sha256: None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ned_forward_is_camera_z_and_yaw_becomes_a_rotation_about_y() {
        // Identity NED pose at (1, 2, 3) north/east/down.
        let p = ned_to_camera([1.0, 2.0, 3.0, 0.0, 0.0, 0.0, 1.0]);
        let want = [2.0, 3.0, 1.0, 0.0, 0.0, 0.0, 1.0];
        assert!(
            p.iter().zip(want).all(|(a, b)| (a - b).abs() < 1e-12),
            "{p:?}"
        );
        // Yaw a about NED down = rotation a about the new world y.
        let a = 0.5f64;
        let p = ned_to_camera([0.0, 0.0, 0.0, 0.0, 0.0, (a / 2.0).sin(), (a / 2.0).cos()]);
        assert!(
            p[3].abs() < 1e-12
                && (p[4] - (a / 2.0).sin()).abs() < 1e-12
                && p[5].abs() < 1e-12
                && (p[6] - (a / 2.0).cos()).abs() < 1e-12,
            "{p:?}"
        );
    }

    #[test]
    fn npy_float32_is_read_and_bad_headers_are_errors() {
        let dir = tempfile::tempdir().expect("tmp");
        let p = dir.path().join("d.npy");
        let header = "{'descr': '<f4', 'fortran_order': False, 'shape': (2, 3), }";
        let mut h = header.to_string();
        while !(10 + h.len() + 1).is_multiple_of(64) {
            h.push(' ');
        }
        h.push('\n');
        let mut bytes = b"\x93NUMPY\x01\x00".to_vec();
        bytes.extend((h.len() as u16).to_le_bytes());
        bytes.extend(h.as_bytes());
        for v in [1.5f32, 2.0, 0.0, 10000.0, -1.0, 3.25] {
            bytes.extend(v.to_le_bytes());
        }
        std::fs::write(&p, &bytes).expect("write");
        let (hh, ww, v) = read_npy_f32(&p).expect("npy");
        assert_eq!((hh, ww, v[5]), (2, 3, 3.25));
        std::fs::write(&p, &bytes[..bytes.len() - 4]).expect("write");
        assert!(read_npy_f32(&p)
            .unwrap_err()
            .to_string()
            .contains("data bytes"));
        std::fs::write(&p, b"PK\x03\x04not npy").expect("write");
        assert!(read_npy_f32(&p).unwrap_err().to_string().contains("magic"));
    }
}
