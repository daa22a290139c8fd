//! Adapters: one per dataset kind, each turning a native layout into the
//! canonical sequence layout (docs/design.md), so runners never see a dataset quirk.
//!
//! ```text
//! <data_root>/<dataset>/<sequence>/
//!   rgb/…             images as shipped (grey or colour)
//!   rgb.txt           "timestamp path" per frame, seconds, sorted, no header lines
//!   depth/, depth.txt optional, same format
//!   groundtruth.txt   optional; TUM "timestamp tx ty tz qx qy qz qw", seconds, no header
//!   calibration.yaml  [`Calibration`]
//!   sequence.json     [`SequenceMeta`]
//! ```
//!
//! `calibration.yaml` (schema 1) is flat so any YAML reader (or a few lines of
//! shell) can use it:
//! `schema, camera_model (pinhole | equidistant), width, height, fx, fy, cx, cy,
//! distortion_model (radtan = OpenCV plumb_bob order k1 k2 p1 p2 k3 | equidistant =
//! Kannala–Brandt k1 k2 k3 k4 with p1 = p2 = 0 and a `k4` line), k1, k2, p1, p2, k3, [k4,]
//! fps, depth_factor (depth PNG units per metre, or null), color (rgb | gray)`.
//! Runners that only model pinhole + radtan refuse `equidistant` (runners/common).
//! Intrinsics are kept exactly as published — ICL-NUIM's negative fy included.
//!
//! `sequence.json` (schema 1): `dataset, sequence, kind, adapter_version, tags,
//! source_url, sha256` (the input's identity: the archive's digest, or a digest
//! over several), `sources` (each file with url, sha256, size), `frames,
//! duration, has_depth, has_groundtruth, groundtruth_frame` (`camera` or `body`),
//! `extrinsics` (e.g. EuRoC's T_BS), `conventions` (units, quaternion order,
//! frames and the conversions done), `notes`.
//!
//! The registry is [`adapt_sequence`]'s one `match` on [`DatasetKind`]
//! (KISS-ICP's `dataset_factory`, as an enum). To add a kind: a variant in
//! `manifest::datasets::DatasetKind`, a module here with
//! `fn adapt(&AdaptInput) -> Result<Adapted, AdaptError>`, one arm below and
//! one in [`adapter_version`].
//!
//! Files: [`canonical`] (the two files above), [`input`] (an adapter's input,
//! output and errors), [`files`] (their shared helpers) and `prelude` (what
//! every adapter imports); then one file per kind. This file runs them and
//! none of them uses it.

pub mod bonn;
pub mod canonical;
pub mod eth3d;
pub mod euroc;
pub mod files;
pub mod icl_nuim;
pub mod input;
pub mod kitti;
pub mod local;
mod prelude;
pub mod replica;
pub mod seven_scenes;
pub mod synth;
pub mod tartanair;
pub mod tum;
pub mod tum_vi;

use std::path::{Path, PathBuf};

pub use canonical::{adapter_version, Calibration, SequenceMeta, SourceInfo};
pub(crate) use files::copy_tree;
pub(crate) use input::io_err;
pub use input::{AdaptError, AdaptInput, Adapted};

use crate::manifest::datasets::{Dataset, DatasetKind, Sequence};

/// Run the adapter of the dataset's kind, then write `calibration.yaml` and `sequence.json`.
pub fn adapt_sequence(input: &AdaptInput) -> Result<SequenceMeta, AdaptError> {
    let kind = input.dataset.kind;
    let adapted = match kind {
        DatasetKind::Tum => tum::adapt(input)?,
        DatasetKind::IclNuim => icl_nuim::adapt(input)?,
        DatasetKind::Euroc => euroc::adapt(input)?,
        DatasetKind::Kitti => kitti::adapt(input)?,
        DatasetKind::Local => local::adapt(input)?,
        // Rendered by the synth module from the sequence's `params`.
        DatasetKind::Synthetic => crate::adapt::synth::adapt(input)?,
        DatasetKind::TumVi => tum_vi::adapt(input)?,
        DatasetKind::Eth3d => eth3d::adapt(input)?,
        DatasetKind::Bonn => bonn::adapt(input)?,
        DatasetKind::SevenScenes => seven_scenes::adapt(input)?,
        DatasetKind::Replica => replica::adapt(input)?,
        DatasetKind::TartanAir => tartanair::adapt(input)?,
    };
    let calib_path = input.out.join("calibration.yaml");
    crate::fsutil::write_atomic(&calib_path, adapted.calibration.to_yaml().as_bytes())
        .map_err(io_err(&calib_path))?;
    let sha256 = match (&adapted.content_sha256, input.sources) {
        (Some(s), _) => s.clone(),
        (None, [one]) => one.sha256.clone(),
        // A folder on disk of a downloadable kind (`path`): the digest of
        // what the adapter made of it (calibration.yaml included).
        (None, []) => tree_digest(input.out)?,
        (None, many) => {
            // Several inputs (KITTI: images + poses): digest of "file sha256\n" lines.
            use sha2::Digest;
            let mut h = sha2::Sha256::new();
            for s in many {
                h.update(format!("{} {}\n", s.file, s.sha256).as_bytes());
            }
            hex::encode(h.finalize())
        }
    };
    let meta = SequenceMeta {
        schema: 1,
        dataset: input.dataset_name.to_string(),
        sequence: input.sequence.name.clone(),
        kind,
        adapter_version: adapter_version(kind),
        tags: input.sequence.tags.clone(),
        source_url: input.sources.first().and_then(|s| s.url.clone()),
        sha256,
        sources: input.sources.to_vec(),
        frames: adapted.frames,
        duration: adapted.duration,
        has_depth: adapted.has_depth,
        has_groundtruth: adapted.has_groundtruth,
        groundtruth_frame: adapted.groundtruth_frame.clone(),
        extrinsics: adapted.extrinsics.clone(),
        conventions: adapted.conventions.clone(),
        notes: adapted.notes.clone(),
    };
    let meta_path = input.out.join("sequence.json");
    crate::fsutil::write_json_atomic(&meta_path, &meta).map_err(io_err(&meta_path))?;
    Ok(meta)
}

/// SHA-256 over every file under `root`: relative path, length and bytes, in
/// sorted order.
fn tree_digest(root: &Path) -> Result<String, AdaptError> {
    use sha2::Digest;
    fn walk(dir: &Path, rel: &str, h: &mut sha2::Sha256) -> Result<(), AdaptError> {
        let mut entries: Vec<_> = std::fs::read_dir(dir)
            .map_err(io_err(dir))?
            .filter_map(Result::ok)
            .collect();
        entries.sort_by_key(|e| e.file_name());
        for e in entries {
            let name = format!("{rel}{}", e.file_name().to_string_lossy());
            let path = e.path();
            if path.is_dir() {
                walk(&path, &format!("{name}/"), h)?;
            } else {
                let bytes = std::fs::read(&path).map_err(io_err(&path))?;
                h.update(name.as_bytes());
                h.update([0]);
                h.update((bytes.len() as u64).to_le_bytes());
                h.update(&bytes);
            }
        }
        Ok(())
    }
    let mut h = sha2::Sha256::new();
    walk(root, "", &mut h)?;
    Ok(hex::encode(h.finalize()))
}

/// Adapt a sequence whose `path` is a folder on disk (read only): the `local`
/// adapter reads it in place; the others move files out of their input, so
/// they adapt a copy made under `scratch`. `fetch` uses this for every
/// `path` sequence and `evalctl datasets add` to check a folder (into a
/// temporary `out`), so both apply the adapters' own expectations — the first
/// file missing is named by the adapter's [`AdaptError::Missing`].
pub fn adapt_folder(
    dataset_name: &str,
    dataset: &Dataset,
    sequence: &Sequence,
    folder: &Path,
    scratch: &Path,
    out: &Path,
) -> Result<SequenceMeta, AdaptError> {
    if !folder.is_dir() {
        return Err(AdaptError::Other(format!(
            "{dataset_name}/{}: folder {} does not exist (relative paths are relative to the manifest's folder)",
            sequence.name,
            folder.display()
        )));
    }
    let raw = match dataset.kind {
        DatasetKind::Local => folder.to_path_buf(),
        _ => {
            let raw = scratch.join("raw");
            copy_tree(folder, &raw)?;
            raw
        }
    };
    // Errors name the folder, not the copy the adapter read.
    let mend = |p: PathBuf| match p.strip_prefix(&raw) {
        Ok(rel) if rel.as_os_str().is_empty() => folder.to_path_buf(),
        Ok(rel) => folder.join(rel),
        Err(_) => p,
    };
    adapt_sequence(&AdaptInput {
        dataset_name,
        dataset,
        sequence,
        raw: &raw,
        out,
        sources: &[],
    })
    .map_err(|e| match e {
        AdaptError::Missing {
            dataset,
            sequence,
            expected,
            root,
            hint,
        } => AdaptError::Missing {
            dataset,
            sequence,
            expected,
            root: mend(root),
            hint,
        },
        AdaptError::Format {
            file,
            line,
            message,
        } => AdaptError::Format {
            file: mend(file),
            line,
            message,
        },
        AdaptError::Io { path, source } => AdaptError::Io {
            path: mend(path),
            source,
        },
        other => other,
    })
}
