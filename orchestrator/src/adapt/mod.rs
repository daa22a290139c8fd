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

pub mod bonn;
pub mod eth3d;
pub mod euroc;
pub mod icl_nuim;
pub mod kitti;
pub mod local;
pub mod replica;
pub mod seven_scenes;
pub mod synth;
pub mod tartanair;
pub mod tum;
pub mod tum_vi;

use std::io::Read;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::manifest::datasets::{Camera, Dataset, DatasetKind, Sequence};

/// Provenance of one downloaded file, recorded in `sequence.json`.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct SourceInfo {
    pub file: String,
    pub url: Option<String>,
    pub urls: Vec<String>,
    pub sha256: String,
    pub size: u64,
    #[serde(default)]
    pub members: Vec<String>,
}

/// Everything an adapter needs.
pub struct AdaptInput<'a> {
    pub dataset_name: &'a str,
    pub dataset: &'a Dataset,
    pub sequence: &'a Sequence,
    /// The extracted native layout (for `local`: the folder itself; read only).
    pub raw: &'a Path,
    /// An empty folder to fill with the canonical layout.
    pub out: &'a Path,
    /// The downloaded files this sequence came from.
    pub sources: &'a [SourceInfo],
}

/// What an adapter produced besides the files it wrote into `out`.
#[derive(Debug, Clone, PartialEq)]
pub struct Adapted {
    pub calibration: Calibration,
    pub frames: usize,
    pub duration: f64,
    pub has_depth: bool,
    pub has_groundtruth: bool,
    /// `camera` (camera-to-world, docs/design.md) or `body` (EuRoC: the IMU frame).
    pub groundtruth_frame: String,
    pub extrinsics: Option<serde_json::Value>,
    /// Units, quaternion order, frames and the conversions the adapter did
    /// (`sequence.json` `conventions`); the newer adapters state them.
    pub conventions: Option<serde_json::Value>,
    pub notes: Vec<String>,
    /// Identity of the input when there is no downloaded archive (local, synthetic).
    pub content_sha256: Option<String>,
}

/// An adapter that could not make sense of its input.
#[derive(Debug, Error)]
pub enum AdaptError {
    #[error(
        "{dataset}/{sequence}: expected {expected} in the extracted data under {root} ({hint})"
    )]
    Missing {
        dataset: String,
        sequence: String,
        expected: String,
        root: PathBuf,
        hint: String,
    },
    #[error("{file}:{line}: {message}")]
    Format {
        file: PathBuf,
        line: usize,
        message: String,
    },
    #[error("{0}")]
    Other(String),
    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
}

pub(crate) fn io_err(path: &Path) -> impl FnOnce(std::io::Error) -> AdaptError + '_ {
    move |source| AdaptError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// The canonical `calibration.yaml`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Calibration {
    pub schema: u32,
    pub camera_model: String,
    pub width: u32,
    pub height: u32,
    pub fx: f64,
    pub fy: f64,
    pub cx: f64,
    pub cy: f64,
    pub distortion_model: String,
    pub k1: f64,
    pub k2: f64,
    pub p1: f64,
    pub p2: f64,
    pub k3: f64,
    /// Kannala–Brandt's fourth coefficient; only with `distortion_model: equidistant`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub k4: Option<f64>,
    pub fps: f64,
    pub depth_factor: Option<f64>,
    pub color: String,
}

impl Calibration {
    /// Build from a manifest camera; size and rate fall back to the given values.
    pub fn from_camera(c: &Camera, size: (u32, u32), fps: f64, color: &str) -> Self {
        Self {
            schema: 1,
            camera_model: "pinhole".into(),
            width: c.width.unwrap_or(size.0),
            height: c.height.unwrap_or(size.1),
            fx: c.fx,
            fy: c.fy,
            cx: c.cx,
            cy: c.cy,
            distortion_model: "radtan".into(),
            k1: c.k1,
            k2: c.k2,
            p1: c.p1,
            p2: c.p2,
            k3: c.k3,
            k4: None,
            fps: c.fps.unwrap_or(fps),
            depth_factor: c.depth_factor,
            color: color.into(),
        }
    }

    /// Read a `calibration.yaml` (errors carry line and column).
    pub fn load(path: &Path) -> Result<Self, crate::manifest::ManifestError> {
        crate::manifest::load_yaml(path)
    }

    /// The YAML text, with a comment naming the schema.
    pub fn to_yaml(&self) -> String {
        let depth = match self.depth_factor {
            Some(d) => format!("{d}"),
            None => "null".into(),
        };
        // k4 only exists for the equidistant model, so pinhole files stay byte-identical.
        let k4 = match self.k4 {
            Some(k) => format!("k4: {k}\n"),
            None => String::new(),
        };
        // Pinhole files keep their original header, byte for byte (run keys hash the file).
        let header = if self.k4.is_some() || self.camera_model == "equidistant" {
            "# evalctl canonical calibration (schema 1): intrinsics as published,\n\
             # equidistant (Kannala-Brandt) distortion k1 k2 k3 k4 (p1 = p2 = 0), depth_factor = depth PNG units per metre.\n"
        } else {
            "# evalctl canonical calibration (schema 1): pinhole intrinsics as published,\n\
             # radtan distortion in OpenCV order (k1 k2 p1 p2 k3), depth_factor = depth PNG units per metre.\n"
        };
        format!(
            "{header}schema: 1\ncamera_model: {}\nwidth: {}\nheight: {}\nfx: {}\nfy: {}\ncx: {}\ncy: {}\n\
             distortion_model: {}\nk1: {}\nk2: {}\np1: {}\np2: {}\nk3: {}\n{k4}fps: {}\ndepth_factor: {depth}\ncolor: {}\n",
            self.camera_model,
            self.width,
            self.height,
            self.fx,
            self.fy,
            self.cx,
            self.cy,
            self.distortion_model,
            self.k1,
            self.k2,
            self.p1,
            self.p2,
            self.k3,
            self.fps,
            self.color
        )
    }
}

/// The canonical `sequence.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SequenceMeta {
    pub schema: u32,
    pub dataset: String,
    pub sequence: String,
    pub kind: DatasetKind,
    pub adapter_version: u32,
    pub tags: Vec<String>,
    pub source_url: Option<String>,
    pub sha256: String,
    pub sources: Vec<SourceInfo>,
    pub frames: usize,
    pub duration: f64,
    pub has_depth: bool,
    pub has_groundtruth: bool,
    pub groundtruth_frame: String,
    #[serde(default)]
    pub extrinsics: Option<serde_json::Value>,
    /// What the adapter states about units, quaternion order, frames and
    /// the conversions it did (the newer adapters; absent for the others).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub conventions: Option<serde_json::Value>,
    pub notes: Vec<String>,
}

impl SequenceMeta {
    pub fn load(path: &Path) -> anyhow::Result<Self> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| anyhow::anyhow!("cannot read {}: {e}", path.display()))?;
        serde_json::from_str(&text)
            .map_err(|e| anyhow::anyhow!("{}:{}:{}: {e}", path.display(), e.line(), e.column()))
    }
}

/// Bumped when an adapter's output changes; a sequence written by another
/// version is re-adapted by `fetch`.
pub fn adapter_version(kind: DatasetKind) -> u32 {
    match kind {
        DatasetKind::Tum => 1,
        DatasetKind::IclNuim => 1,
        DatasetKind::Euroc => 1,
        DatasetKind::Kitti => 1,
        DatasetKind::Local => 1,
        DatasetKind::Synthetic => 1,
        DatasetKind::TumVi => 1,
        DatasetKind::Eth3d => 1,
        DatasetKind::Bonn => 1,
        DatasetKind::SevenScenes => 1,
        DatasetKind::Replica => 1,
        DatasetKind::TartanAir => 1,
    }
}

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

// ---------------------------------------------------------------------------
// Helpers shared by the adapters.

impl AdaptInput<'_> {
    pub(crate) fn missing(&self, expected: &str, hint: &str) -> AdaptError {
        AdaptError::Missing {
            dataset: self.dataset_name.to_string(),
            sequence: self.sequence.name.clone(),
            expected: expected.to_string(),
            root: self.raw.to_path_buf(),
            hint: hint.to_string(),
        }
    }

    /// The sequence's manifest camera, if it names one.
    pub(crate) fn camera(&self) -> Option<&Camera> {
        self.sequence
            .camera
            .as_ref()
            .and_then(|c| self.dataset.cameras.get(c))
    }
}

/// The shallowest directory under `root` (depth ≤ `max_depth`) for which
/// `pred(dir)` holds, in sorted order.
pub(crate) fn find_dir(
    root: &Path,
    max_depth: usize,
    pred: &dyn Fn(&Path) -> bool,
) -> Option<PathBuf> {
    let mut level = vec![root.to_path_buf()];
    for _ in 0..=max_depth {
        let mut next = Vec::new();
        for d in &level {
            if pred(d) {
                return Some(d.clone());
            }
            if let Ok(rd) = std::fs::read_dir(d) {
                let mut subs: Vec<PathBuf> = rd
                    .filter_map(Result::ok)
                    .filter(|e| e.file_type().map(|t| t.is_dir()).unwrap_or(false))
                    .map(|e| e.path())
                    .collect();
                subs.sort();
                next.extend(subs);
            }
        }
        level = next;
    }
    None
}

/// Width and height from a PNG's IHDR chunk (bytes 16..24).
pub(crate) fn png_size(path: &Path) -> Result<(u32, u32), AdaptError> {
    let mut head = [0u8; 24];
    let mut f = std::fs::File::open(path).map_err(io_err(path))?;
    f.read_exact(&mut head).map_err(io_err(path))?;
    if &head[..8] != b"\x89PNG\r\n\x1a\n" || &head[12..16] != b"IHDR" {
        return Err(AdaptError::Format {
            file: path.to_path_buf(),
            line: 0,
            message: "not a PNG file".into(),
        });
    }
    let w = u32::from_be_bytes([head[16], head[17], head[18], head[19]]);
    let h = u32::from_be_bytes([head[20], head[21], head[22], head[23]]);
    Ok((w, h))
}

/// PNG colour type (byte 25): 0 = grey, 4 = grey + alpha.
pub(crate) fn png_is_gray(path: &Path) -> bool {
    let mut head = [0u8; 26];
    std::fs::File::open(path)
        .and_then(|mut f| f.read_exact(&mut head))
        .map(|_| head[25] == 0 || head[25] == 4)
        .unwrap_or(false)
}

/// Data rows of a text file: `#` lines and blank lines skipped, split on
/// whitespace and commas; each with its 1-based line number.
pub(crate) fn read_rows(path: &Path) -> Result<Vec<(usize, Vec<String>)>, AdaptError> {
    let text = std::fs::read_to_string(path).map_err(io_err(path))?;
    Ok(text
        .lines()
        .enumerate()
        .filter(|(_, l)| {
            let t = l.trim();
            !t.is_empty() && !t.starts_with('#')
        })
        .map(|(i, l)| {
            (
                i + 1,
                l.split(|c: char| c.is_whitespace() || c == ',')
                    .filter(|s| !s.is_empty())
                    .map(str::to_string)
                    .collect(),
            )
        })
        .collect())
}

pub(crate) fn parse_f64(file: &Path, line: usize, s: &str, what: &str) -> Result<f64, AdaptError> {
    s.parse::<f64>()
        .ok()
        .filter(|v| v.is_finite())
        .ok_or_else(|| AdaptError::Format {
            file: file.to_path_buf(),
            line,
            message: format!("{what}: `{s}` is not a number"),
        })
}

/// A pose file of one line per frame, `N` numbers per line (KITTI 3x4,
/// Replica 4x4, TartanAir `tx … qw`): checks that it has `frames` rows
/// (`"{rows} poses but {frames_desc}"`), then calls `f(line, frame index,
/// numbers)` row by row, each row checked to hold exactly `N` numbers
/// (`"expected N numbers {layout}, found k"`) that parse as finite (`what`).
pub(crate) fn for_each_pose_row<const N: usize>(
    path: &Path,
    frames: usize,
    frames_desc: &str,
    layout: &str,
    what: &str,
    mut f: impl FnMut(usize, usize, &[f64; N]) -> Result<(), AdaptError>,
) -> Result<(), AdaptError> {
    let rows = read_rows(path)?;
    if rows.len() != frames {
        return Err(AdaptError::Format {
            file: path.to_path_buf(),
            line: 0,
            message: format!("{} poses but {frames_desc}", rows.len()),
        });
    }
    for (i, (line, cols)) in rows.iter().enumerate() {
        if cols.len() != N {
            return Err(AdaptError::Format {
                file: path.to_path_buf(),
                line: *line,
                message: format!("expected {N} numbers {layout}, found {}", cols.len()),
            });
        }
        let mut v = [0.0; N];
        for (k, slot) in v.iter_mut().enumerate() {
            *slot = parse_f64(path, *line, &cols[k], what)?;
        }
        f(*line, i, &v)?;
    }
    Ok(())
}

/// A frame list entry: time in seconds (kept as text when it came as text) and relative path.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Frame {
    pub t: f64,
    pub t_text: String,
    pub path: String,
}

/// Read a TUM-style "timestamp path" list and check every file exists under `base`.
pub(crate) fn read_frame_list(path: &Path, base: &Path) -> Result<Vec<Frame>, AdaptError> {
    let mut frames = Vec::new();
    for (line, cols) in read_rows(path)? {
        if cols.len() < 2 {
            return Err(AdaptError::Format {
                file: path.to_path_buf(),
                line,
                message: "expected `timestamp path`".into(),
            });
        }
        let t = parse_f64(path, line, &cols[0], "timestamp")?;
        let rel = &cols[1];
        if crate::archive::clean_rel(rel).is_none() {
            return Err(AdaptError::Format {
                file: path.to_path_buf(),
                line,
                message: format!("path `{rel}` leaves the sequence folder"),
            });
        }
        if !base.join(rel).is_file() {
            return Err(AdaptError::Format {
                file: path.to_path_buf(),
                line,
                message: format!("image `{rel}` is listed but missing"),
            });
        }
        frames.push(Frame {
            t,
            t_text: cols[0].clone(),
            path: rel.clone(),
        });
    }
    Ok(frames)
}

/// Write a frame list, sorted by time, no header.
pub(crate) fn write_frame_list(path: &Path, frames: &mut [Frame]) -> Result<(), AdaptError> {
    frames.sort_by(|a, b| a.t.total_cmp(&b.t));
    let mut s = String::with_capacity(frames.len() * 32);
    for f in frames.iter() {
        s.push_str(&f.t_text);
        s.push(' ');
        s.push_str(&f.path);
        s.push('\n');
    }
    crate::fsutil::write_atomic(path, s.as_bytes()).map_err(io_err(path))
}

/// One ground-truth pose: t, position, quaternion x y z w.
pub(crate) type GtRow = (String, [f64; 7]);

/// Write TUM ground truth, sorted by time, no header.
pub(crate) fn write_groundtruth(path: &Path, rows: &mut [GtRow]) -> Result<(), AdaptError> {
    rows.sort_by(|a, b| {
        let ta: f64 = a.0.parse().unwrap_or(0.0);
        let tb: f64 = b.0.parse().unwrap_or(0.0);
        ta.total_cmp(&tb)
    });
    let mut s = String::with_capacity(rows.len() * 80);
    for (t, p) in rows.iter() {
        s.push_str(t);
        for v in p {
            s.push_str(&format!(" {v:.9}"));
        }
        s.push('\n');
    }
    crate::fsutil::write_atomic(path, s.as_bytes()).map_err(io_err(path))
}

/// Read TUM ground truth (`t tx ty tz qx qy qz qw`), keeping the timestamp text.
pub(crate) fn read_tum_groundtruth(path: &Path) -> Result<Vec<GtRow>, AdaptError> {
    let mut out = Vec::new();
    for (line, cols) in read_rows(path)? {
        if cols.len() != 8 {
            return Err(AdaptError::Format {
                file: path.to_path_buf(),
                line,
                message: format!(
                    "expected 8 columns `timestamp tx ty tz qx qy qz qw`, found {}",
                    cols.len()
                ),
            });
        }
        let mut p = [0.0; 7];
        for (k, v) in p.iter_mut().enumerate() {
            *v = parse_f64(path, line, &cols[k + 1], "pose value")?;
        }
        parse_f64(path, line, &cols[0], "timestamp")?;
        out.push((cols[0].clone(), p));
    }
    Ok(out)
}

/// Move (rename) a directory from the extracted tree into the output.
pub(crate) fn move_dir(src: &Path, dst: &Path) -> Result<(), AdaptError> {
    std::fs::rename(src, dst).map_err(io_err(src))
}

/// Copy a file or a tree.
pub(crate) fn copy_tree(src: &Path, dst: &Path) -> Result<(), AdaptError> {
    let meta = std::fs::metadata(src).map_err(io_err(src))?;
    if meta.is_dir() {
        std::fs::create_dir_all(dst).map_err(io_err(dst))?;
        let mut entries: Vec<_> = std::fs::read_dir(src)
            .map_err(io_err(src))?
            .filter_map(Result::ok)
            .collect();
        entries.sort_by_key(|e| e.file_name());
        for e in entries {
            copy_tree(&e.path(), &dst.join(e.file_name()))?;
        }
        Ok(())
    } else {
        // A copy, not a hard link: a write into the sequence must never reach
        // the source (shared fixtures are read-only by contract, not by inode).
        std::fs::copy(src, dst).map_err(io_err(src))?;
        Ok(())
    }
}

/// Frame rate from timestamps: 1 / median spacing.
pub(crate) fn fps_of(times: &[f64]) -> f64 {
    let mut d: Vec<f64> = times
        .windows(2)
        .map(|w| w[1] - w[0])
        .filter(|d| *d > 0.0)
        .collect();
    if d.is_empty() {
        return 0.0;
    }
    d.sort_by(f64::total_cmp);
    let m = d[d.len() / 2];
    (1.0 / m * 1000.0).round() / 1000.0
}

pub(crate) fn duration_of(frames: &[Frame]) -> f64 {
    match (frames.first(), frames.last()) {
        (Some(a), Some(b)) => b.t - a.t,
        _ => 0.0,
    }
}

/// Seconds as text from integer nanoseconds, exactly (EuRoC): 1403636579763555584 → 1403636579.763555584.
pub(crate) fn ns_to_s_text(ns: u64) -> String {
    format!("{}.{:09}", ns / 1_000_000_000, ns % 1_000_000_000)
}

/// Unit quaternion (x y z w) of a rotation matrix (row-major 3×3), via nalgebra.
pub(crate) fn quat_from_rot(r: [[f64; 3]; 3]) -> [f64; 4] {
    let m = nalgebra::Matrix3::new(
        r[0][0], r[0][1], r[0][2], r[1][0], r[1][1], r[1][2], r[2][0], r[2][1], r[2][2],
    );
    let rot = nalgebra::Rotation3::from_matrix(&m);
    let q = nalgebra::UnitQuaternion::from_rotation_matrix(&rot);
    // Same sign convention as the TUM tools' outputs do not fix one; keep w ≥ 0 for stable diffs.
    let s = if q.w < 0.0 { -1.0 } else { 1.0 };
    [s * q.i, s * q.j, s * q.k, s * q.w]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nanoseconds_convert_exactly() {
        assert_eq!(ns_to_s_text(1403636579763555584), "1403636579.763555584");
        assert_eq!(ns_to_s_text(5), "0.000000005");
    }

    #[test]
    fn quaternion_of_a_z_rotation() {
        let a = 0.3f64;
        let q = quat_from_rot([
            [a.cos(), -a.sin(), 0.0],
            [a.sin(), a.cos(), 0.0],
            [0.0, 0.0, 1.0],
        ]);
        assert!((q[2] - (a / 2.0).sin()).abs() < 1e-12 && (q[3] - (a / 2.0).cos()).abs() < 1e-12);
    }

    #[test]
    fn calibration_round_trips_through_yaml() {
        let c = Calibration::from_camera(
            &Camera {
                fx: 481.2,
                fy: -480.0,
                cx: 319.5,
                cy: 239.5,
                depth_factor: Some(5000.0),
                ..Default::default()
            },
            (640, 480),
            30.0,
            "rgb",
        );
        let back: Calibration = crate::manifest::from_yaml_str(&c.to_yaml(), "c").expect("parse");
        assert_eq!(back, c);
        assert_eq!(back.fy, -480.0);
    }

    #[test]
    fn equidistant_calibration_carries_k4_and_pinhole_files_keep_their_bytes() {
        let pinhole = Calibration::from_camera(
            &Camera {
                fx: 500.0,
                fy: 500.0,
                cx: 320.0,
                cy: 240.0,
                ..Default::default()
            },
            (640, 480),
            30.0,
            "rgb",
        );
        let text = pinhole.to_yaml();
        assert!(!text.contains("k4"), "{text}");
        assert!(text.starts_with("# evalctl canonical calibration (schema 1): pinhole intrinsics as published,\n# radtan distortion in OpenCV order (k1 k2 p1 p2 k3)"));
        let fisheye = Calibration {
            camera_model: "equidistant".into(),
            distortion_model: "equidistant".into(),
            k1: 0.0034823894022493434,
            k2: 0.0007150348452162257,
            k3: -0.0020532361418706202,
            k4: Some(0.00020293673591811182),
            ..pinhole.clone()
        };
        let text = fisheye.to_yaml();
        assert!(
            text.contains("\nk3: -0.0020532361418706202\nk4: 0.00020293673591811182\nfps: 30\n"),
            "{text}"
        );
        let back: Calibration = crate::manifest::from_yaml_str(&text, "c").expect("parse");
        assert_eq!(back, fisheye);
        // A file without k4 (every calibration.yaml written before) still loads.
        let old: Calibration =
            crate::manifest::from_yaml_str(&pinhole.to_yaml(), "c").expect("parse");
        assert_eq!(old.k4, None);
    }

    #[test]
    fn fps_from_median_spacing() {
        assert_eq!(fps_of(&[0.0, 0.05, 0.1, 0.15, 0.5]), 20.0);
    }
}
