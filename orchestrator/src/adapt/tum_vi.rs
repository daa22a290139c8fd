//! TUM-VI (Schubert et al., IROS 2018), exported in EuRoC format
//! (`dataset-<name>_512_16.tar`): `dataset-<name>_512_16/mav0/cam0/data/<ns>.png`
//! (512×512 16-bit grey), `mav0/cam0/data.csv` (`#timestamp [ns],filename`),
//! `mav0/mocap0/data.csv` (`#timestamp [ns],p_RS_R_x [m],p_RS_R_y [m],p_RS_R_z [m],
//! q_RS_w [],q_RS_x [],q_RS_y [],q_RS_z []`), `mav0/imu0/`, `mav0/cam1/`, and the
//! Kalibr calibration `dso/camchain.yaml` (`cam0: {T_cam_imu, camera_model: pinhole,
//! distortion_model: equidistant, distortion_coeffs: [k1 k2 k3 k4], intrinsics:
//! [fu fv pu pv], resolution}`; a `camchain-imucam*.yaml` anywhere is accepted too).
//!
//! Conversions as for EuRoC (shared code): ns → s exactly, quaternion w x y z →
//! x y z w. The calibration is `camera_model: equidistant` with Kannala–Brandt
//! k1..k4 (`k4` line), which pinhole-only runners refuse. The ground truth is
//! the motion-capture pose of the **IMU (body) frame**, kept as published
//! (`groundtruth_frame: body`; `extrinsics.T_BS` = cam0's pose in the body
//! frame = T_cam_imu⁻¹); outside the mocap room it covers only the start and
//! the end of a sequence.

use serde::Deserialize;

use super::euroc::{read_asl_camera, read_asl_poses};
use super::prelude::*;

#[derive(Debug, Deserialize)]
struct KalibrCam {
    #[serde(rename = "T_cam_imu")]
    t_cam_imu: Option<Vec<Vec<f64>>>,
    camera_model: String,
    distortion_model: String,
    distortion_coeffs: Vec<f64>,
    intrinsics: Vec<f64>,
    resolution: Vec<u32>,
}

#[derive(Debug, Deserialize)]
struct Camchain {
    cam0: KalibrCam,
}

/// The inverse of a rigid 4×4 (row-major rows).
fn invert_rigid(m: &[[f64; 4]; 4]) -> [[f64; 4]; 4] {
    let mut o = [[0.0; 4]; 4];
    for i in 0..3 {
        for j in 0..3 {
            o[i][j] = m[j][i];
        }
        o[i][3] = -(0..3).map(|k| m[k][i] * m[k][3]).sum::<f64>();
    }
    o[3][3] = 1.0;
    o
}

fn find_camchain(root: &Path, raw: &Path) -> Option<PathBuf> {
    let dso = root.join("dso/camchain.yaml");
    if dso.is_file() {
        return Some(dso);
    }
    let mut found = Vec::new();
    super::icl_nuim::find_files(raw, ".yaml", 5, &mut found);
    found.retain(|p| {
        p.file_name()
            .is_some_and(|n| n.to_string_lossy().starts_with("camchain"))
    });
    found.sort();
    found.into_iter().next()
}

pub fn adapt(input: &AdaptInput) -> Result<Adapted, AdaptError> {
    let hint = "a TUM-VI EuRoC-format tar unpacks to dataset-<name>_512_16/mav0/cam0/data.csv, mav0/cam0/data/<ns>.png, mav0/mocap0/data.csv, dso/camchain.yaml";
    let root = find_dir(input.raw, 4, &|d| d.join("mav0/cam0/data.csv").is_file())
        .ok_or_else(|| input.missing("mav0/cam0/data.csv", hint))?;
    let camchain =
        find_camchain(&root, input.raw).ok_or_else(|| input.missing("dso/camchain.yaml", hint))?;
    let text = std::fs::read_to_string(&camchain).map_err(io_err(&camchain))?;
    let chain: Camchain = serde_saphyr::from_str(&text).map_err(|e| AdaptError::Format {
        file: camchain.clone(),
        line: 0,
        message: format!("{e} (expected Kalibr `cam0: {{intrinsics, distortion_model, distortion_coeffs, resolution, T_cam_imu}}`)"),
    })?;
    let bad = |m: String| AdaptError::Format {
        file: camchain.clone(),
        line: 0,
        message: m,
    };
    let c = chain.cam0;
    if c.camera_model != "pinhole" {
        return Err(bad(format!(
            "cam0.camera_model `{}`: expected pinhole (with equidistant or radtan distortion)",
            c.camera_model
        )));
    }
    let [fx, fy, cx, cy] = c.intrinsics[..] else {
        return Err(bad("cam0.intrinsics must be [fu, fv, pu, pv]".into()));
    };
    let [width, height] = c.resolution[..] else {
        return Err(bad("cam0.resolution must be [width, height]".into()));
    };
    let d = |i: usize| c.distortion_coeffs.get(i).copied().unwrap_or(0.0);
    let (model, k1, k2, p1, p2, k3, k4) = match c.distortion_model.as_str() {
        "equidistant" if c.distortion_coeffs.len() == 4 => {
            ("equidistant", d(0), d(1), 0.0, 0.0, d(2), Some(d(3)))
        }
        "equidistant" => {
            return Err(bad(
                "cam0.distortion_coeffs: equidistant needs 4 (k1 k2 k3 k4)".into(),
            ))
        }
        "radtan" => ("radtan", d(0), d(1), d(2), d(3), 0.0, None),
        other => {
            return Err(bad(format!(
                "cam0.distortion_model `{other}`: expected equidistant or radtan"
            )))
        }
    };

    let cam = root.join("mav0/cam0");
    let mut rgb = read_asl_camera(&cam)?;
    if rgb.is_empty() {
        return Err(input.missing("frames in mav0/cam0/data.csv", hint));
    }
    let out = input.out;
    move_dir(&cam.join("data"), &out.join("rgb"))?;
    write_frame_list(&out.join("rgb.txt"), &mut rgb)?;
    let times: Vec<f64> = rgb.iter().map(|f| f.t).collect();
    let fps = input
        .camera()
        .and_then(|c| c.fps)
        .unwrap_or_else(|| fps_of(&times));
    let calibration = Calibration {
        schema: 1,
        camera_model: if model == "equidistant" {
            "equidistant"
        } else {
            "pinhole"
        }
        .into(),
        width,
        height,
        fx,
        fy,
        cx,
        cy,
        distortion_model: model.into(),
        k1,
        k2,
        p1,
        p2,
        k3,
        k4,
        fps,
        depth_factor: None,
        color: "gray".into(),
    };
    let extrinsics = match &c.t_cam_imu {
        Some(rows) if rows.len() == 4 && rows.iter().all(|r| r.len() == 4) => {
            let mut m = [[0.0; 4]; 4];
            for (i, r) in rows.iter().enumerate() {
                m[i].copy_from_slice(r);
            }
            let t_bs = invert_rigid(&m);
            Some(serde_json::json!({
                "T_BS": t_bs.iter().flatten().collect::<Vec<_>>(),
                "T_cam_imu": m.iter().flatten().collect::<Vec<_>>(),
                "meaning": "T_BS: cam0 pose in the body (IMU) frame, 4x4 row-major, = inverse of camchain's T_cam_imu"
            }))
        }
        Some(_) => return Err(bad("cam0.T_cam_imu must be 4 rows of 4 numbers".into())),
        None => None,
    };

    let gt = root.join("mav0/mocap0/data.csv");
    let mut notes = vec![
        "groundtruth.txt is the IMU (body) frame from mocap0, not cam0 (compose with extrinsics.T_BS for the camera)".to_string(),
        format!("calibration from {}", camchain.strip_prefix(input.raw).unwrap_or(&camchain).display()),
    ];
    let has_groundtruth = gt.is_file();
    if has_groundtruth {
        let mut rows = read_asl_poses(&gt)?;
        if let (Some(g), Some(f)) = (rows.last(), rgb.last()) {
            if g.0.parse::<f64>().unwrap_or(0.0) < f.t - 1.0 {
                notes.push(
                    "ground truth ends before the images (mocap covers only part of the sequence)"
                        .into(),
                );
            }
        }
        write_groundtruth(&out.join("groundtruth.txt"), &mut rows)?;
    } else {
        return Err(input.missing("mav0/mocap0/data.csv", hint));
    }
    Ok(Adapted {
        calibration,
        frames: rgb.len(),
        duration: duration_of(&rgb),
        has_depth: false,
        has_groundtruth,
        groundtruth_frame: "body".into(),
        extrinsics,
        conventions: Some(serde_json::json!({
            "timestamps": "integer nanoseconds -> seconds, exactly (text)",
            "groundtruth": "mocap0/data.csv `t[ns], p x y z [m], q w x y z` -> TUM `t tx ty tz qx qy qz qw` (quaternion order w x y z reordered to x y z w)",
            "frame_conversion": "none: the pose of the IMU (body) frame in the mocap world, as published; camera = body * extrinsics.T_BS",
            "camera_model": format!("{model} (Kannala-Brandt k1 k2 k3 k4 for equidistant) from Kalibr camchain cam0"),
        })),
        notes,
        content_sha256: None,
    })
}
