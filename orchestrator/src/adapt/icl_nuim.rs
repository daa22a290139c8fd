//! ICL-NUIM, TUM-compatible `*_frei_png` archives: `rgb/<i>.png`, `depth/<i>.png`,
//! `associations.txt` (`<i> depth/<i>.png <i> rgb/<i>.png`), and the ground
//! truth `*.gt.freiburg` (published beside the archives) whose first column is
//! the **frame index**, not a time.
//!
//! Both are mapped to time = index / 30 Hz (the renderer's nominal rate), so
//! image i and pose i share a timestamp exactly. The intrinsics come from the
//! manifest as published, including the negative fy (−480: the renderer's image
//! y axis points up); we do not flip it, because flipping would silently change
//! the meaning of the ground truth — runners that need fy > 0 must handle it.

use super::prelude::*;

/// The ICL-NUIM renderer's frame rate.
pub const RATE_HZ: f64 = 30.0;

fn index_time(i: u64) -> String {
    format!("{:.6}", i as f64 / RATE_HZ)
}

pub fn adapt(input: &AdaptInput) -> Result<Adapted, AdaptError> {
    let root = find_dir(input.raw, 4, &|d| {
        d.join("rgb").is_dir() && d.join("associations.txt").is_file()
    })
    .or_else(|| find_dir(input.raw, 4, &|d| d.join("rgb").is_dir()))
    .ok_or_else(|| {
        input.missing(
            "rgb/ (and associations.txt)",
            "a *_frei_png archive holds rgb/<i>.png, depth/<i>.png, associations.txt",
        )
    })?;
    let out = input.out;
    let mut rgb = Vec::new();
    let mut depth = Vec::new();
    let assoc = root.join("associations.txt");
    if assoc.is_file() {
        for (line, cols) in read_rows(&assoc)? {
            // `<i> depth/<i>.png <i> rgb/<i>.png`
            if cols.len() < 4 {
                return Err(AdaptError::Format {
                    file: assoc.clone(),
                    line,
                    message: "expected `index depth/<i>.png index rgb/<i>.png`".into(),
                });
            }
            let idx = |s: &str| -> Result<u64, AdaptError> {
                s.parse::<f64>()
                    .ok()
                    .filter(|v| *v >= 0.0 && v.fract() == 0.0)
                    .map(|v| v as u64)
                    .ok_or_else(|| AdaptError::Format {
                        file: assoc.clone(),
                        line,
                        message: format!("frame index `{s}` is not a whole number"),
                    })
            };
            let (di, ri) = (idx(&cols[0])?, idx(&cols[2])?);
            for (i, p, list) in [(ri, &cols[3], &mut rgb), (di, &cols[1], &mut depth)] {
                if !root.join(p).is_file() {
                    return Err(AdaptError::Format {
                        file: assoc.clone(),
                        line,
                        message: format!("`{p}` is listed but missing"),
                    });
                }
                list.push(Frame {
                    t: i as f64 / RATE_HZ,
                    t_text: index_time(i),
                    path: p.clone(),
                });
            }
        }
    } else {
        // No associations: the images are named by index.
        let rd = std::fs::read_dir(root.join("rgb")).map_err(io_err(&root))?;
        for e in rd.filter_map(Result::ok) {
            let name = e.file_name().to_string_lossy().into_owned();
            if let Some(i) = name
                .strip_suffix(".png")
                .and_then(|s| s.parse::<u64>().ok())
            {
                rgb.push(Frame {
                    t: i as f64 / RATE_HZ,
                    t_text: index_time(i),
                    path: format!("rgb/{name}"),
                });
                if root.join("depth").join(&name).is_file() {
                    depth.push(Frame {
                        t: i as f64 / RATE_HZ,
                        t_text: index_time(i),
                        path: format!("depth/{name}"),
                    });
                }
            }
        }
    }
    if rgb.is_empty() {
        return Err(input.missing("frames (rgb/<i>.png)", "the rgb folder is empty"));
    }
    move_dir(&root.join("rgb"), &out.join("rgb"))?;
    write_frame_list(&out.join("rgb.txt"), &mut rgb)?;
    let has_depth = !depth.is_empty() && root.join("depth").is_dir();
    if has_depth {
        move_dir(&root.join("depth"), &out.join("depth"))?;
        write_frame_list(&out.join("depth.txt"), &mut depth)?;
    }

    // Ground truth: the one *.gt.freiburg anywhere in the extracted inputs.
    let mut gt_files = Vec::new();
    find_files(input.raw, ".gt.freiburg", 5, &mut gt_files);
    gt_files.sort();
    let mut notes = vec![format!(
        "timestamps = frame index / {RATE_HZ} Hz (ICL-NUIM indexes frames, not times)"
    )];
    let has_groundtruth = match gt_files.first() {
        Some(gt) => {
            let mut rows = Vec::new();
            for (line, cols) in read_rows(gt)? {
                if cols.len() != 8 {
                    return Err(AdaptError::Format {
                        file: gt.clone(),
                        line,
                        message: format!(
                            "expected 8 columns `index tx ty tz qx qy qz qw`, found {}",
                            cols.len()
                        ),
                    });
                }
                let i = parse_f64(gt, line, &cols[0], "frame index")?;
                if i < 0.0 || i.fract() != 0.0 {
                    return Err(AdaptError::Format {
                        file: gt.clone(),
                        line,
                        message: format!("frame index `{}` is not a whole number", cols[0]),
                    });
                }
                let mut p = [0.0; 7];
                for (k, v) in p.iter_mut().enumerate() {
                    *v = parse_f64(gt, line, &cols[k + 1], "pose value")?;
                }
                rows.push((index_time(i as u64), p));
            }
            write_groundtruth(&out.join("groundtruth.txt"), &mut rows)?;
            true
        }
        None => {
            notes.push("no *.gt.freiburg found: sequence has no ground truth".into());
            false
        }
    };
    let camera = input.camera().ok_or_else(|| {
        AdaptError::Other(format!("{}/{}: no camera: give the sequence `camera: icl` (fx 481.20, fy -480.00, cx 319.5, cy 239.5)", input.dataset_name, input.sequence.name))
    })?;
    let size = png_size(&out.join(&rgb[0].path))?;
    let mut calibration = Calibration::from_camera(camera, size, RATE_HZ, "rgb");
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

/// Files under `root` (depth ≤ `max_depth`) whose name ends with `suffix`.
pub(crate) fn find_files(root: &Path, suffix: &str, max_depth: usize, out: &mut Vec<PathBuf>) {
    let Ok(rd) = std::fs::read_dir(root) else {
        return;
    };
    for e in rd.filter_map(Result::ok) {
        let Ok(t) = e.file_type() else { continue };
        if t.is_dir() && max_depth > 0 {
            find_files(&e.path(), suffix, max_depth - 1, out);
        } else if t.is_file() && e.file_name().to_string_lossy().ends_with(suffix) {
            out.push(e.path());
        }
    }
}
