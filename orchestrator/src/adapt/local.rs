//! `local`: a folder already on disk in TUM-like layout (`rgb.txt`, `rgb/`,
//! optional `groundtruth.txt`, `depth.txt` + `depth/`), e.g. the shared
//! fixture `kitti07_first160`. The folder is only read; its files are copied
//! into the canonical layout with headers stripped.
//!
//! Calibration, first found of: the manifest camera; a canonical
//! `calibration.yaml` in the folder; KITTI's P0 from `calib.txt` or
//! `raw/calib.txt` (the `kitti_local` case). The sequence's identity
//! (`sha256` in sequence.json) is a digest over every file's path and content.

use sha2::Digest;

use super::prelude::*;

pub fn adapt(input: &AdaptInput) -> Result<Adapted, AdaptError> {
    let src = input.raw;
    if !src.is_dir() {
        return Err(AdaptError::Other(format!(
            "{}/{}: local folder {} does not exist (relative paths are relative to the manifest's folder)",
            input.dataset_name,
            input.sequence.name,
            src.display()
        )));
    }
    let list = src.join("rgb.txt");
    if !list.is_file() {
        return Err(input.missing(
            "rgb.txt",
            "a local sequence folder needs rgb.txt (`timestamp path`) and the images it lists",
        ));
    }
    let out = input.out;
    let mut rgb = read_frame_list(&list, src)?;
    if rgb.is_empty() {
        return Err(input.missing("frames in rgb.txt", "rgb.txt lists no image"));
    }
    let mut digest = sha2::Sha256::new();
    // Copy every listed image (keeping its relative path).
    for f in &rgb {
        let dst = out.join(&f.path);
        if let Some(p) = dst.parent() {
            std::fs::create_dir_all(p).map_err(io_err(p))?;
        }
        copy_tree(&src.join(&f.path), &dst)?;
        hash_file(&mut digest, &f.path, &dst)?;
    }
    write_frame_list(&out.join("rgb.txt"), &mut rgb)?;
    hash_file(&mut digest, "rgb.txt", &out.join("rgb.txt"))?;
    let has_depth = src.join("depth.txt").is_file();
    if has_depth {
        let mut depth = read_frame_list(&src.join("depth.txt"), src)?;
        for f in &depth {
            let dst = out.join(&f.path);
            if let Some(p) = dst.parent() {
                std::fs::create_dir_all(p).map_err(io_err(p))?;
            }
            copy_tree(&src.join(&f.path), &dst)?;
            hash_file(&mut digest, &f.path, &dst)?;
        }
        write_frame_list(&out.join("depth.txt"), &mut depth)?;
    }
    let gt = src.join("groundtruth.txt");
    let has_groundtruth = gt.is_file();
    if has_groundtruth {
        let mut rows = read_tum_groundtruth(&gt)?;
        write_groundtruth(&out.join("groundtruth.txt"), &mut rows)?;
        hash_file(&mut digest, "groundtruth.txt", &out.join("groundtruth.txt"))?;
    }

    let first = out.join(&rgb[0].path);
    let size = png_size(&first)?;
    let color = if png_is_gray(&first) { "gray" } else { "rgb" };
    let times: Vec<f64> = rgb.iter().map(|f| f.t).collect();
    let fps = fps_of(&times);
    let mut notes = Vec::new();
    let calibration = if let Some(c) = input.camera() {
        Calibration::from_camera(c, size, fps, color)
    } else if src.join("calibration.yaml").is_file() {
        notes.push("calibration.yaml taken from the folder".into());
        Calibration::load(&src.join("calibration.yaml"))
            .map_err(|e| AdaptError::Other(e.to_string()))?
    } else if let Some(calib) = [src.join("calib.txt"), src.join("raw/calib.txt")]
        .into_iter()
        .find(|p| p.is_file())
    {
        notes.push(format!("intrinsics from P0 of {}", calib.display()));
        let (fx, fy, cx, cy) = super::kitti::intrinsics_from_calib(&calib)?;
        Calibration::from_camera(
            &Camera {
                fx,
                fy,
                cx,
                cy,
                ..Default::default()
            },
            size,
            fps,
            color,
        )
    } else {
        return Err(input.missing(
            "a camera (manifest `camera:`, calibration.yaml or a KITTI calib.txt)",
            "a local sequence needs intrinsics from one of these",
        ));
    };
    hash_bytes(
        &mut digest,
        "calibration.yaml",
        calibration.to_yaml().as_bytes(),
    );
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
        content_sha256: Some(hex::encode(digest.finalize())),
    })
}

fn hash_bytes(h: &mut sha2::Sha256, name: &str, bytes: &[u8]) {
    h.update(name.as_bytes());
    h.update([0]);
    h.update((bytes.len() as u64).to_le_bytes());
    h.update(bytes);
}

fn hash_file(h: &mut sha2::Sha256, name: &str, path: &Path) -> Result<(), AdaptError> {
    let bytes = std::fs::read(path).map_err(io_err(path))?;
    hash_bytes(h, name, &bytes);
    Ok(())
}
