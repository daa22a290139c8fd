//! ETH3D SLAM (Schöps et al., CVPR 2019): `<seq>_rgbd.zip` unpacks to
//! `<seq>/{rgb/, depth/, rgb.txt, depth.txt, groundtruth.txt, calibration.txt,
//! associated.txt}`. Lists and ground truth are TUM formats (seconds; `t tx ty tz
//! qx qy qz qw`, camera-to-world, kept as published); depth is 16-bit PNG at 5000
//! per metre, registered to the colour camera. `calibration.txt` is one line
//! `fx fy cx cy` of the (already undistorted) colour camera, so there is no
//! distortion. The test sequences (tag `test`) come without ground truth.

use super::bonn::tum_conventions;
use super::prelude::*;
use super::tum::{copy_tum_layout, TumLayout};

/// `fx fy cx cy` from ETH3D's `calibration.txt`.
pub fn read_calibration_txt(path: &Path) -> Result<(f64, f64, f64, f64), AdaptError> {
    let rows = read_rows(path)?;
    let Some((line, cols)) = rows.first() else {
        return Err(AdaptError::Format {
            file: path.to_path_buf(),
            line: 0,
            message: "empty: expected one line `fx fy cx cy`".into(),
        });
    };
    if cols.len() != 4 {
        return Err(AdaptError::Format {
            file: path.to_path_buf(),
            line: *line,
            message: format!("expected 4 numbers `fx fy cx cy`, found {}", cols.len()),
        });
    }
    let v = |i: usize| parse_f64(path, *line, &cols[i], "intrinsic");
    Ok((v(0)?, v(1)?, v(2)?, v(3)?))
}

pub fn adapt(input: &AdaptInput) -> Result<Adapted, AdaptError> {
    let hint = "an ETH3D SLAM <sequence>_rgbd.zip unpacks to <sequence>/rgb.txt, rgb/, depth.txt, depth/, groundtruth.txt, calibration.txt";
    let root = find_dir(input.raw, 3, &|d| d.join("rgb.txt").is_file())
        .ok_or_else(|| input.missing("rgb.txt", hint))?;
    let calib = root.join("calibration.txt");
    if !calib.is_file() {
        return Err(input.missing("calibration.txt", hint));
    }
    let (fx, fy, cx, cy) = read_calibration_txt(&calib)?;
    let test = input.sequence.tags.iter().any(|t| t == "test");
    let gt_required =
        (!test).then_some("only the test sequences (tag `test`) come without ground truth");
    let TumLayout {
        rgb,
        has_depth,
        has_groundtruth,
    } = copy_tum_layout(input, &root, gt_required)?;
    let size = png_size(&input.out.join(&rgb[0].path))?;
    let times: Vec<f64> = rgb.iter().map(|f| f.t).collect();
    let from_file = Camera {
        fx,
        fy,
        cx,
        cy,
        depth_factor: has_depth.then_some(5000.0),
        ..Default::default()
    };
    let calibration = Calibration::from_camera(
        input.camera().unwrap_or(&from_file),
        size,
        fps_of(&times),
        "rgb",
    );
    let mut notes =
        vec!["intrinsics from calibration.txt (`fx fy cx cy`, undistorted images)".to_string()];
    if !has_groundtruth {
        notes.push("test sequence: ground truth withheld by the benchmark".into());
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
        notes,
        content_sha256: None,
    })
}
