//! TUM RGB-D: `<sequence>/{rgb/, depth/, rgb.txt, depth.txt, groundtruth.txt, accelerometer.txt}`.
//!
//! Already the canonical layout in all but details: the lists carry `#` header
//! lines (stripped), and `*_validation` archives (ground truth withheld for the
//! online benchmark) unpack into a folder named `*_secret` rather than the
//! archive's name, so the root is found by its `rgb.txt`, not by its name.
//! The camera comes from the manifest (`freiburg1/2/3`, the published
//! calibration; fr3 is undistorted). Depth: 16-bit PNG, 5000 per metre.

use super::prelude::*;

pub fn adapt(input: &AdaptInput) -> Result<Adapted, AdaptError> {
    let root = find_dir(input.raw, 4, &|d| d.join("rgb.txt").is_file()).ok_or_else(|| {
        input.missing(
            "rgb.txt",
            "a TUM archive unpacks to <sequence>/rgb.txt, rgb/, depth.txt, depth/, groundtruth.txt",
        )
    })?;
    let mut notes = Vec::new();
    let folder = root
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let validation = input.sequence.name.ends_with("_validation") || folder.ends_with("_secret");
    if folder.ends_with("_secret") {
        notes.push(format!(
            "validation archive: unpacked as `{folder}`; ground truth withheld by the benchmark"
        ));
    }

    let gt_hint = (!validation).then_some("only *_validation archives come without ground truth");
    let TumLayout {
        rgb,
        has_depth,
        has_groundtruth,
    } = copy_tum_layout(input, &root, gt_hint)?;
    let out = input.out;
    if root.join("accelerometer.txt").is_file() {
        let src = root.join("accelerometer.txt");
        std::fs::rename(&src, out.join("accelerometer.txt")).map_err(io_err(&src))?;
    }

    // The manifest names the camera; else the sequence name does (rgbd_dataset_freiburgN_…).
    let camera = input.camera().or_else(|| {
        ["freiburg1", "freiburg2", "freiburg3"]
            .iter()
            .find(|c| input.sequence.name.contains(*c))
            .and_then(|c| input.dataset.cameras.get(*c))
    });
    let camera = camera.ok_or_else(|| {
        AdaptError::Other(format!(
            "{}/{}: no camera: give the sequence `camera: freiburg1|2|3` with a matching entry in `cameras`",
            input.dataset_name, input.sequence.name
        ))
    })?;
    let first = out.join(&rgb[0].path);
    let size = png_size(&first)?;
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
        conventions: None,
        notes,
        content_sha256: None,
    })
}

/// What [`copy_tum_layout`] moved into the output.
pub(crate) struct TumLayout {
    pub rgb: Vec<Frame>,
    pub has_depth: bool,
    pub has_groundtruth: bool,
}

/// Move a TUM-layout folder (`rgb.txt`, `rgb/`, optional `depth.txt` + `depth/`,
/// `groundtruth.txt`) into the output: lists and ground truth rewritten sorted
/// and without `#` headers, every listed file checked. `gt_required` is the
/// hint of the error when `groundtruth.txt` is missing; `None` = optional.
/// Shared by the TUM-like datasets (TUM RGB-D, Bonn, ETH3D).
pub(crate) fn copy_tum_layout(
    input: &AdaptInput,
    root: &Path,
    gt_required: Option<&str>,
) -> Result<TumLayout, AdaptError> {
    let mut rgb = read_frame_list(&root.join("rgb.txt"), root)?;
    if rgb.is_empty() {
        return Err(input.missing("frames in rgb.txt", "rgb.txt lists no image"));
    }
    let out = input.out;
    move_dir(&root.join("rgb"), &out.join("rgb"))?;
    write_frame_list(&out.join("rgb.txt"), &mut rgb)?;

    let has_depth = root.join("depth.txt").is_file();
    if has_depth {
        let mut depth = read_frame_list(&root.join("depth.txt"), root)?;
        move_dir(&root.join("depth"), &out.join("depth"))?;
        write_frame_list(&out.join("depth.txt"), &mut depth)?;
    }
    let gt_path = root.join("groundtruth.txt");
    let has_groundtruth = gt_path.is_file();
    if has_groundtruth {
        let mut gt = read_tum_groundtruth(&gt_path)?;
        write_groundtruth(&out.join("groundtruth.txt"), &mut gt)?;
    } else if let Some(hint) = gt_required {
        return Err(input.missing("groundtruth.txt", hint));
    }
    Ok(TumLayout {
        rgb,
        has_depth,
        has_groundtruth,
    })
}
