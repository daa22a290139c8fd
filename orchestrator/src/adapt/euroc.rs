//! EuRoC MAV, ASL layout: `mav0/cam0/data/<ns>.png`, `mav0/cam0/data.csv`
//! (`#timestamp [ns],filename`), `mav0/cam0/sensor.yaml` (intrinsics, radtan
//! distortion, rate_hz, resolution, T_BS), `mav0/state_groundtruth_estimate0/data.csv`
//! (`#timestamp, p_RS_R_x [m], …, q_RS_w [], q_RS_x [], q_RS_y [], q_RS_z [], v…, b…`).
//!
//! Conversions: nanoseconds → seconds (exactly, as text), quaternion
//! `w x y z` → `x y z w`, the cam0 list → rgb.txt. The ground truth is the
//! pose of the **body (IMU) frame**, not the camera, and starts after the first
//! images; we keep it as published (like evo and the EuRoC tools do) and say
//! so in sequence.json (`groundtruth_frame: body`, `extrinsics.T_BS` of cam0),
//! so an analysis can compose T_WB·T_BS when it needs the camera's trajectory.

use serde::Deserialize;

use super::prelude::*;

#[derive(Debug, Deserialize)]
struct Matrix {
    data: Vec<f64>,
}

#[derive(Debug, Deserialize)]
struct SensorYaml {
    #[serde(rename = "T_BS")]
    t_bs: Option<Matrix>,
    rate_hz: Option<f64>,
    resolution: Option<Vec<u32>>,
    camera_model: Option<String>,
    intrinsics: Vec<f64>,
    distortion_model: Option<String>,
    distortion_coefficients: Option<Vec<f64>>,
}

pub fn adapt(input: &AdaptInput) -> Result<Adapted, AdaptError> {
    let hint = "an EuRoC sequence zip unpacks to mav0/cam0/data.csv, mav0/cam0/data/<ns>.png, mav0/cam0/sensor.yaml";
    let root = find_dir(input.raw, 6, &|d| d.join("mav0/cam0/data.csv").is_file())
        .ok_or_else(|| input.missing("mav0/cam0/data.csv", hint))?;
    let cam = root.join("mav0/cam0");
    let out = input.out;

    // Images.
    let mut rgb = read_asl_camera(&cam)?;
    if rgb.is_empty() {
        return Err(input.missing("frames in mav0/cam0/data.csv", hint));
    }
    move_dir(&cam.join("data"), &out.join("rgb"))?;
    write_frame_list(&out.join("rgb.txt"), &mut rgb)?;

    // Calibration from sensor.yaml.
    let sensor_path = cam.join("sensor.yaml");
    if !sensor_path.is_file() {
        return Err(input.missing("mav0/cam0/sensor.yaml", hint));
    }
    let text = std::fs::read_to_string(&sensor_path).map_err(io_err(&sensor_path))?;
    let sensor: SensorYaml = serde_saphyr::from_str(&text).map_err(|e| AdaptError::Format {
        file: sensor_path.clone(),
        line: 0,
        message: e.to_string(),
    })?;
    let bad = |m: &str| AdaptError::Format {
        file: sensor_path.clone(),
        line: 0,
        message: m.to_string(),
    };
    if sensor
        .camera_model
        .as_deref()
        .is_some_and(|m| m != "pinhole")
    {
        return Err(bad("camera_model must be pinhole"));
    }
    if sensor
        .distortion_model
        .as_deref()
        .is_some_and(|m| m != "radial-tangential")
    {
        return Err(bad("distortion_model must be radial-tangential"));
    }
    let [fx, fy, cx, cy] = sensor.intrinsics[..] else {
        return Err(bad("intrinsics must be [fu, fv, cu, cv]"));
    };
    let d = sensor.distortion_coefficients.unwrap_or_default();
    let dk = |i: usize| d.get(i).copied().unwrap_or(0.0);
    let size = match sensor.resolution.as_deref() {
        Some([w, h]) => (*w, *h),
        _ => png_size(&out.join(&rgb[0].path))?,
    };
    let times: Vec<f64> = rgb.iter().map(|f| f.t).collect();
    let camera = Camera {
        width: Some(size.0),
        height: Some(size.1),
        fx,
        fy,
        cx,
        cy,
        k1: dk(0),
        k2: dk(1),
        p1: dk(2),
        p2: dk(3),
        k3: dk(4),
        fps: Some(sensor.rate_hz.unwrap_or_else(|| fps_of(&times))),
        depth_factor: None,
    };
    let calibration =
        Calibration::from_camera(input.camera().unwrap_or(&camera), size, 20.0, "gray");
    let extrinsics = match &sensor.t_bs {
        Some(m) if m.data.len() == 16 => Some(serde_json::json!({
            "T_BS": m.data,
            "meaning": "cam0 pose in the body (IMU) frame, 4x4 row-major (sensor.yaml)"
        })),
        Some(_) => return Err(bad("T_BS.data must have 16 numbers")),
        None => None,
    };

    // Ground truth: ns → s, w x y z → x y z w.
    let gt = root.join("mav0/state_groundtruth_estimate0/data.csv");
    let mut notes = vec!["groundtruth.txt is the body (IMU) frame from state_groundtruth_estimate0, not cam0 (compose with extrinsics.T_BS for the camera)".to_string()];
    let has_groundtruth = gt.is_file();
    if has_groundtruth {
        let mut rows = read_asl_poses(&gt)?;
        if let (Some(g), Some(f)) = (rows.first(), rgb.first()) {
            let g0: f64 = g.0.parse().unwrap_or(0.0);
            if g0 > f.t {
                notes.push(format!(
                    "ground truth starts {:.3} s after the first image",
                    g0 - f.t
                ));
            }
        }
        write_groundtruth(&out.join("groundtruth.txt"), &mut rows)?;
    } else {
        notes.push("no state_groundtruth_estimate0/data.csv: no ground truth".into());
    }
    Ok(Adapted {
        calibration,
        frames: rgb.len(),
        duration: duration_of(&rgb),
        has_depth: false,
        has_groundtruth,
        groundtruth_frame: "body".into(),
        extrinsics,
        conventions: None,
        notes,
        content_sha256: None,
    })
}

/// An ASL camera folder's `data.csv` (`#timestamp [ns],filename`) → frames
/// `rgb/<filename>` at exact seconds, each image checked under `data/`.
/// Shared with TUM-VI's EuRoC-format export.
pub(crate) fn read_asl_camera(cam: &Path) -> Result<Vec<Frame>, AdaptError> {
    let list = cam.join("data.csv");
    let mut rgb = Vec::new();
    for (line, cols) in read_rows(&list)? {
        if cols.len() < 2 {
            return Err(AdaptError::Format {
                file: list.clone(),
                line,
                message: "expected `timestamp [ns],filename`".into(),
            });
        }
        let ns: u64 = cols[0].parse().map_err(|_| AdaptError::Format {
            file: list.clone(),
            line,
            message: format!("timestamp `{}` is not integer nanoseconds", cols[0]),
        })?;
        let name = &cols[1];
        if crate::archive::clean_rel(name).is_none() || !cam.join("data").join(name).is_file() {
            return Err(AdaptError::Format {
                file: list.clone(),
                line,
                message: format!("image `data/{name}` is listed but missing"),
            });
        }
        let t_text = ns_to_s_text(ns);
        rgb.push(Frame {
            t: t_text.parse().unwrap_or(0.0),
            t_text,
            path: format!("rgb/{name}"),
        });
    }
    Ok(rgb)
}

/// ASL poses (`#timestamp [ns], p x y z [m], q w x y z, …`; EuRoC's
/// state_groundtruth_estimate0, TUM-VI's mocap0) → TUM rows: ns → s exactly,
/// quaternion w x y z → x y z w. Columns after the eighth are ignored.
pub(crate) fn read_asl_poses(gt: &Path) -> Result<Vec<GtRow>, AdaptError> {
    let mut rows = Vec::new();
    for (line, cols) in read_rows(gt)? {
        if cols.len() < 8 {
            return Err(AdaptError::Format {
                file: gt.to_path_buf(),
                line,
                message: format!(
                    "expected at least 8 columns `timestamp, p x y z, q w x y z`, found {}",
                    cols.len()
                ),
            });
        }
        let ns: u64 = cols[0].parse().map_err(|_| AdaptError::Format {
            file: gt.to_path_buf(),
            line,
            message: format!("timestamp `{}` is not integer nanoseconds", cols[0]),
        })?;
        let mut v = [0.0; 7];
        for (k, x) in v.iter_mut().enumerate() {
            *x = parse_f64(gt, line, &cols[k + 1], "pose value")?;
        }
        let [px, py, pz, qw, qx, qy, qz] = v;
        rows.push((ns_to_s_text(ns), [px, py, pz, qx, qy, qz, qw]));
    }
    Ok(rows)
}
