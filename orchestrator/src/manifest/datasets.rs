//! The dataset manifest (`datasets.yaml`): which datasets exist, where their
//! archives live, and what each adapter needs to know about a sequence.
//!
//! ```yaml
//! datasets:
//!   tum_rgbd:                       # dataset name = folder under <data_root>
//!     kind: tum                     # adapter: tum | icl_nuim | euroc | kitti | local | synthetic |
//!                                   #   tum_vi | eth3d | bonn | seven_scenes | replica | tartanair
//!     description: TUM RGB-D benchmark
//!     licence: CC BY 4.0
//!     cameras:                      # named cameras, referenced by sequences
//!       freiburg1: {fx: 517.306408, fy: 516.469215, cx: 318.643040, cy: 255.313989,
//!                   k1: 0.262383, k2: -0.953104, p1: -0.005358, p2: 0.002628, k3: 1.163314,
//!                   fps: 30, depth_factor: 5000}
//!     archives:                     # archives shared by several sequences (KITTI, EuRoC)
//!       gray: {urls: [https://…/data_odometry_gray.zip], size: 23468000000}
//!     sequences:
//!       - name: rgbd_dataset_freiburg1_xyz
//!         camera: freiburg1
//!         tags: [testing, handheld]
//!         urls: [https://cvg.cit.tum.de/…/x.tgz, https://vision.in.tum.de/…/x.tgz]  # mirrors, in order
//!         sha256: null              # optional; else trust-on-first-use in datasets.lock
//!         size: null                # optional, bytes
//!         extracted_size: null      # optional, bytes the extraction writes (free-space check)
//!       - name: "00"
//!         from:                     # instead of urls: parts of shared archives
//!           - {archive: gray, members: [dataset/sequences/00/]}
//! ```
//!
//! A sequence gets its data from exactly one of: `urls` (its own archive),
//! `from` (members of dataset-level `archives`; a `.zip` among the extracted
//! members is unpacked in place — EuRoC's zip-in-zip), `path` (kind `local`: a
//! folder on disk, relative to the manifest's directory) or `params` (kind
//! `synthetic`: rendered, nothing downloaded). Every struct denies unknown
//! fields, so a typo is an error with its line and column (`manifest::load_yaml`).
//! Cross-field rules (one source per sequence, camera names that exist) are
//! checked by [`DatasetsManifest::validate`] and name the dataset and sequence.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::ManifestError;

/// The whole `datasets.yaml`.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct DatasetsManifest {
    /// `extends: builtin`: a workspace's manifest, holding only its own
    /// datasets; loading adds the built-in ones (see [`crate::manifest`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub extends: Option<super::Extends>,
    /// Datasets by name (the name is the folder under `<data_root>`).
    pub datasets: BTreeMap<String, Dataset>,
    /// Where the manifest was read from (not part of the YAML); relative
    /// `path`s of `local` sequences and the default lock file are resolved
    /// against its directory.
    #[serde(skip)]
    pub source_path: Option<PathBuf>,
    /// Where each dataset came from (not part of the YAML; an absent name is
    /// [`super::Origin::Own`]).
    #[serde(skip)]
    pub origins: BTreeMap<String, super::Origin>,
}

/// The adapter that turns a dataset's native layout into the canonical one.
///
/// One variant per adapter module under `adapt/` and one `match` in
/// `adapt::adapt_sequence` — the KISS-ICP `dataset_factory` registry, made
/// explicit as an enum.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum DatasetKind {
    /// TUM RGB-D `.tgz` archives.
    Tum,
    /// ICL-NUIM `*_frei_png` archives (TUM-compatible, frame-indexed ground truth).
    IclNuim,
    /// EuRoC MAV ASL folders (`mav0/`), usually zips inside a room zip.
    Euroc,
    /// KITTI odometry (`dataset/sequences/NN`, `dataset/poses/NN.txt`).
    Kitti,
    /// A folder already on disk in TUM-like layout (rgb.txt, groundtruth.txt, rgb/).
    Local,
    /// Rendered by `synth` from the sequence's `params`; nothing is downloaded.
    Synthetic,
    /// TUM-VI exported in EuRoC format (`mav0/`, `dso/camchain.yaml`; equidistant fisheye).
    TumVi,
    /// ETH3D SLAM (`<seq>_rgbd.zip`: TUM-like lists + `calibration.txt`).
    Eth3d,
    /// Bonn RGB-D Dynamic (`rgbd_bonn_<seq>.zip`, TUM layout, its own camera).
    Bonn,
    /// 7-Scenes (`seq-XX/frame-XXXXXX.{color,depth}.png`, `.pose.txt` 4×4 camera-to-world).
    SevenScenes,
    /// Replica as distributed by NICE-SLAM (`results/`, `traj.txt`, `cam_params.json`).
    Replica,
    /// TartanAir (`image_left/`, `depth_left/*.npy`, `pose_left.txt` in NED).
    #[serde(rename = "tartanair")]
    TartanAir,
}

impl DatasetKind {
    /// The name used in the manifest.
    pub fn as_str(self) -> &'static str {
        match self {
            DatasetKind::Tum => "tum",
            DatasetKind::IclNuim => "icl_nuim",
            DatasetKind::Euroc => "euroc",
            DatasetKind::Kitti => "kitti",
            DatasetKind::Local => "local",
            DatasetKind::Synthetic => "synthetic",
            DatasetKind::TumVi => "tum_vi",
            DatasetKind::Eth3d => "eth3d",
            DatasetKind::Bonn => "bonn",
            DatasetKind::SevenScenes => "seven_scenes",
            DatasetKind::Replica => "replica",
            DatasetKind::TartanAir => "tartanair",
        }
    }
}

/// One dataset.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Dataset {
    pub kind: DatasetKind,
    /// Other names it answers to on the command line (`--dataset tum`); the
    /// folder and the results keep the dataset's own name.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub aliases: Vec<String>,
    #[serde(default)]
    pub description: Option<String>,
    #[serde(default)]
    pub licence: Option<String>,
    #[serde(default)]
    pub homepage: Option<String>,
    /// Named cameras (intrinsics as published); sequences refer to them by name.
    #[serde(default)]
    pub cameras: BTreeMap<String, Camera>,
    /// Archives shared by several sequences, by name.
    #[serde(default)]
    pub archives: BTreeMap<String, Download>,
    pub sequences: Vec<Sequence>,
}

/// A camera's published calibration. Anything left out is taken from the
/// data (image size from the first PNG, intrinsics from KITTI's P0 or
/// EuRoC's sensor.yaml) by the adapter.
#[derive(Debug, Clone, Default, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Camera {
    #[serde(default)]
    pub width: Option<u32>,
    #[serde(default)]
    pub height: Option<u32>,
    pub fx: f64,
    /// Kept with its published sign (ICL-NUIM publishes fy = −480).
    pub fy: f64,
    pub cx: f64,
    pub cy: f64,
    #[serde(default)]
    pub k1: f64,
    #[serde(default)]
    pub k2: f64,
    #[serde(default)]
    pub p1: f64,
    #[serde(default)]
    pub p2: f64,
    #[serde(default)]
    pub k3: f64,
    #[serde(default)]
    pub fps: Option<f64>,
    /// Depth PNG value per metre (TUM and ICL-NUIM: 5000).
    #[serde(default)]
    pub depth_factor: Option<f64>,
}

/// A file to download: mirrors tried in order, optional published size and digest.
#[derive(Debug, Clone, Default, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Download {
    pub urls: Vec<String>,
    #[serde(default)]
    pub sha256: Option<String>,
    #[serde(default)]
    pub size: Option<u64>,
    /// File name in the download cache; defaults to the last path segment of
    /// the first URL (ETH's `…/content` URLs need one).
    #[serde(default)]
    pub file_name: Option<String>,
    /// Bytes its extraction writes, when known: the free-space check before
    /// the download asks for this much besides the archive (without it, at
    /// least the archive's size; a zip's central directory is checked
    /// before extracting too).
    #[serde(default)]
    pub extracted_size: Option<u64>,
}

/// A part of a shared archive used by a sequence.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SourceRef {
    /// Name in the dataset's `archives`.
    pub archive: String,
    /// Entry-path prefixes to extract (`dataset/sequences/00/`); empty = everything.
    #[serde(default)]
    pub members: Vec<String>,
}

/// One sequence of a dataset.
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Sequence {
    /// Folder name under `<data_root>/<dataset>/`.
    pub name: String,
    #[serde(default)]
    pub description: Option<String>,
    /// Categories for selection (`testing`, `handheld`, `robot`, `structure_texture`, `dynamic`, …).
    #[serde(default)]
    pub tags: Vec<String>,
    /// Name of a camera in the dataset's `cameras`.
    #[serde(default)]
    pub camera: Option<String>,
    /// Mirrors of this sequence's own archive, tried in order.
    #[serde(default)]
    pub urls: Vec<String>,
    #[serde(default)]
    pub sha256: Option<String>,
    #[serde(default)]
    pub size: Option<u64>,
    #[serde(default)]
    pub file_name: Option<String>,
    /// Bytes its archive's extraction writes (see [`Download::extracted_size`]).
    #[serde(default)]
    pub extracted_size: Option<u64>,
    /// Parts of shared archives (instead of `urls`).
    #[serde(default)]
    pub from: Vec<SourceRef>,
    /// Kind `local`: the folder (relative paths are relative to the manifest's directory).
    #[serde(default)]
    pub path: Option<PathBuf>,
    /// Kind `synthetic`: the generator's parameters, passed through untouched.
    #[serde(default)]
    pub params: Option<serde_json::Value>,
}

impl Sequence {
    /// This sequence's own archive as a [`Download`], when it has `urls`.
    pub fn own_download(&self) -> Option<Download> {
        if self.urls.is_empty() {
            return None;
        }
        Some(Download {
            urls: self.urls.clone(),
            sha256: self.sha256.clone(),
            size: self.size,
            file_name: self.file_name.clone(),
            extracted_size: self.extracted_size,
        })
    }
}

impl Download {
    /// The cache file name: `file_name`, else the last path segment of the first URL.
    pub fn cache_name(&self) -> String {
        if let Some(n) = &self.file_name {
            return n.clone();
        }
        let url = self.urls.first().map(String::as_str).unwrap_or("download");
        let no_query = url.split(['?', '#']).next().unwrap_or(url);
        let last = no_query
            .rsplit('/')
            .find(|s| !s.is_empty())
            .unwrap_or("download");
        sanitize_file_name(last)
    }
}

/// Keep a file name to one safe path component.
fn sanitize_file_name(s: &str) -> String {
    let cleaned: String = s
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || "._-".contains(c) {
                c
            } else {
                '_'
            }
        })
        .collect();
    if cleaned.is_empty() || cleaned.starts_with('.') {
        format!("download{cleaned}")
    } else {
        cleaned
    }
}

/// A manifest read from a file or from text.
impl DatasetsManifest {
    /// Load and validate `datasets.yaml` together with the user manifest
    /// beside it ([`user_manifest_path`], written by `evalctl datasets add`),
    /// when that exists. A name (or alias) in both is an error naming both files.
    ///
    /// One that says `extends: builtin` gets the built-in datasets it does not
    /// name itself first ([`Self::merge_builtin`]).
    pub fn load(path: &Path) -> Result<Self, ManifestError> {
        let mut m = Self::load_one(path)?;
        if m.extends == Some(super::Extends::Builtin) {
            let root = super::builtin_root(&path.display().to_string())?;
            let base = Self::load_one(&root.join("datasets.yaml"))?;
            m.merge_builtin(base, &root);
        }
        let user_path = user_manifest_path(path);
        if user_path.is_file() {
            let user = Self::load_one(&user_path)?;
            m.merge_user(user, &user_path)?;
        }
        Ok(m)
    }

    /// Add the built-in manifest `base` (extracted at `base_dir`) under this
    /// one: a dataset named here replaces the built-in one, and a built-in
    /// dataset whose name or alias this manifest uses is left out. A built-in
    /// sequence's relative `path` is made absolute in the built-in tree.
    pub fn merge_builtin(&mut self, base: DatasetsManifest, base_dir: &Path) {
        use super::Origin;
        for name in self.datasets.keys() {
            let o = if base.datasets.contains_key(name) {
                Origin::Replaces
            } else {
                Origin::Own
            };
            self.origins.insert(name.clone(), o);
        }
        for (name, mut d) in base.datasets {
            if std::iter::once(&name)
                .chain(&d.aliases)
                .any(|n| self.knows(n))
            {
                continue;
            }
            for s in &mut d.sequences {
                if let Some(p) = s.path.as_mut() {
                    if p.is_relative() {
                        *p = base_dir.join(&*p);
                    }
                }
            }
            self.origins.insert(name.clone(), Origin::Builtin);
            self.datasets.insert(name, d);
        }
    }

    /// Where dataset `name` came from (see [`Self::origins`]).
    pub fn origin(&self, name: &str) -> super::Origin {
        self.origins
            .get(name)
            .copied()
            .unwrap_or(super::Origin::Own)
    }

    /// Load and validate one manifest file, without its user manifest.
    pub fn load_one(path: &Path) -> Result<Self, ManifestError> {
        let mut m: DatasetsManifest = super::load_yaml(path)?;
        m.source_path = Some(path.to_path_buf());
        m.validate(&path.display().to_string())?;
        Ok(m)
    }

    /// Whether `name` is a dataset's name or alias here.
    pub fn knows(&self, name: &str) -> bool {
        self.datasets.contains_key(name)
            || self
                .datasets
                .values()
                .any(|d| d.aliases.iter().any(|a| a == name))
    }

    /// Add the user manifest's datasets; none may reuse a name or alias.
    fn merge_user(
        &mut self,
        user: DatasetsManifest,
        user_path: &Path,
    ) -> Result<(), ManifestError> {
        for (name, d) in user.datasets {
            for n in std::iter::once(&name).chain(&d.aliases) {
                if self.knows(n) {
                    return Err(ManifestError::Invalid {
                        path: user_path.display().to_string(),
                        message: format!(
                            "dataset `{n}` is also in {}: names may not collide; \
                             rename or remove the entry in {}",
                            self.label(),
                            user_path.display()
                        ),
                    });
                }
            }
            self.origins.insert(name.clone(), super::Origin::Local);
            self.datasets.insert(name, d);
        }
        Ok(())
    }

    /// The manifest as YAML text (`evalctl datasets add` writes the user
    /// manifest with it): empty lists and absent values are left out.
    pub fn to_yaml(&self) -> Result<String, ManifestError> {
        fn prune(v: &mut serde_json::Value) {
            if let serde_json::Value::Object(m) = v {
                m.values_mut().for_each(prune);
                // `sequences` is required, even when empty.
                m.retain(|k, x| {
                    k == "sequences"
                        || !(x.is_null()
                            || x.as_array().is_some_and(|a| a.is_empty())
                            || x.as_object().is_some_and(|o| o.is_empty()))
                });
            } else if let serde_json::Value::Array(a) = v {
                a.iter_mut().for_each(prune);
            }
        }
        let mut v = serde_json::to_value(self).map_err(|e| ManifestError::Invalid {
            path: self.label(),
            message: e.to_string(),
        })?;
        prune(&mut v);
        serde_saphyr::to_string(&v).map_err(|e| ManifestError::Invalid {
            path: self.label(),
            message: e.to_string(),
        })
    }

    /// Parse and validate manifest text; `label` names it in errors.
    pub fn from_str_labelled(text: &str, label: &str) -> Result<Self, ManifestError> {
        let m: DatasetsManifest = super::from_yaml_str(text, label)?;
        m.validate(label)?;
        Ok(m)
    }

    /// The directory relative paths are resolved against.
    pub fn base_dir(&self) -> PathBuf {
        match self.source_path.as_deref().and_then(Path::parent) {
            Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
            _ => PathBuf::from("."),
        }
    }

    /// The dataset's own name for `name`: itself, or the dataset one of whose
    /// `aliases` it is. Commands call this first, so folders, run keys and
    /// results always carry the dataset's own name.
    pub fn canonical_name(&self, name: &str) -> String {
        if self.datasets.contains_key(name) {
            return name.to_string();
        }
        self.datasets
            .iter()
            .find(|(_, d)| d.aliases.iter().any(|a| a == name))
            .map_or_else(|| name.to_string(), |(n, _)| n.clone())
    }

    /// Look a dataset up by name, with the known names in the error.
    pub fn dataset(&self, name: &str) -> Result<&Dataset, ManifestError> {
        self.datasets
            .get(name)
            .ok_or_else(|| ManifestError::Invalid {
                path: self.label(),
                message: format!(
                    "no dataset named `{name}` (known: {})",
                    self.datasets.keys().cloned().collect::<Vec<_>>().join(", ")
                ),
            })
    }

    fn label(&self) -> String {
        self.source_path
            .as_ref()
            .map(|p| p.display().to_string())
            .unwrap_or_else(|| "datasets manifest".into())
    }

    /// Cross-field rules serde cannot express.
    pub fn validate(&self, label: &str) -> Result<(), ManifestError> {
        let err = |message: String| ManifestError::Invalid {
            path: label.to_string(),
            message,
        };
        let mut aliases = std::collections::BTreeMap::new();
        for (dname, d) in &self.datasets {
            if !is_safe_component(dname) {
                return Err(err(format!(
                    "dataset name `{dname}` must be one folder name (letters, digits, `._-`)"
                )));
            }
            for a in &d.aliases {
                if self.datasets.contains_key(a) {
                    return Err(err(format!(
                        "datasets.{dname}.aliases: `{a}` is a dataset's own name"
                    )));
                }
                if let Some(other) = aliases.insert(a.as_str(), dname.as_str()) {
                    return Err(err(format!(
                        "datasets.{dname}.aliases: `{a}` is already an alias of `{other}`"
                    )));
                }
            }
            for (aname, a) in &d.archives {
                if a.urls.is_empty() {
                    return Err(err(format!(
                        "datasets.{dname}.archives.{aname}: `urls` is empty"
                    )));
                }
                check_sha(a.sha256.as_deref())
                    .map_err(|m| err(format!("datasets.{dname}.archives.{aname}: {m}")))?;
            }
            let mut seen = std::collections::BTreeSet::new();
            for s in &d.sequences {
                let at = format!("datasets.{dname}, sequence `{}`", s.name);
                if !is_safe_component(&s.name) {
                    return Err(err(format!(
                        "{at}: the name must be one folder name (letters, digits, `._-`)"
                    )));
                }
                if !seen.insert(s.name.as_str()) {
                    return Err(err(format!("{at}: duplicate sequence name")));
                }
                let sources = [
                    !s.urls.is_empty(),
                    !s.from.is_empty(),
                    s.path.is_some(),
                    s.params.is_some(),
                ]
                .iter()
                .filter(|b| **b)
                .count();
                // `path` on a downloadable kind: a folder already on disk in
                // that dataset's native layout (`evalctl datasets add --kind`).
                let wanted = match d.kind {
                    DatasetKind::Local => "`path`",
                    DatasetKind::Synthetic => "`params`",
                    _ => "`urls`, `from` or `path`",
                };
                let ok = match d.kind {
                    DatasetKind::Local => s.path.is_some() && sources == 1,
                    DatasetKind::Synthetic => s.params.is_some() && sources == 1,
                    _ => sources == 1 && s.params.is_none(),
                };
                if !ok {
                    return Err(err(format!(
                        "{at}: a `{}` sequence needs exactly one source: {wanted}",
                        d.kind.as_str()
                    )));
                }
                check_sha(s.sha256.as_deref()).map_err(|m| err(format!("{at}: {m}")))?;
                for r in &s.from {
                    if !d.archives.contains_key(&r.archive) {
                        return Err(err(format!(
                            "{at}: `from` names archive `{}` which is not in datasets.{dname}.archives",
                            r.archive
                        )));
                    }
                }
                if let Some(c) = &s.camera {
                    if !d.cameras.contains_key(c) {
                        return Err(err(format!(
                            "{at}: camera `{c}` is not in datasets.{dname}.cameras"
                        )));
                    }
                }
            }
        }
        Ok(())
    }
}

/// The user manifest read beside `shipped` (`datasets.yaml` →
/// `datasets.local.yaml`): the researcher's own sequences, written by
/// `evalctl datasets add`, so the shipped file stays as published.
pub fn user_manifest_path(shipped: &Path) -> PathBuf {
    let stem = shipped
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "datasets".into());
    shipped.with_file_name(format!("{stem}.local.yaml"))
}

pub(crate) fn is_safe_component(s: &str) -> bool {
    !s.is_empty()
        && s != "."
        && s != ".."
        && !s.starts_with('.')
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || "._-".contains(c))
}

/// A manifest's optional `sha256`: 64 hexadecimal digits (datasets and
/// algorithm assets).
pub(crate) fn check_sha(s: Option<&str>) -> Result<(), String> {
    match s {
        None => Ok(()),
        Some(h) if h.len() == 64 && h.chars().all(|c| c.is_ascii_hexdigit()) => Ok(()),
        Some(h) => Err(format!("sha256 `{h}` is not 64 hexadecimal digits")),
    }
}

/// Which sequences of a dataset to use: name globs (any may match; empty =
/// all), exclusion globs, and tags (a sequence must carry every listed tag).
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct SequenceSelection {
    pub globs: Vec<String>,
    pub excludes: Vec<String>,
    pub tags: Vec<String>,
}

impl SequenceSelection {
    /// Everything.
    pub fn all() -> Self {
        Self::default()
    }

    /// The sequences of `dataset` this selection picks, in manifest order.
    /// A glob that is not valid, or a selection that picks nothing, is an error.
    pub fn select<'a>(&self, dataset: &'a Dataset) -> Result<Vec<&'a Sequence>, String> {
        let build = |pats: &[String]| -> Result<Option<super::glob::GlobSet>, String> {
            if pats.is_empty() {
                return Ok(None);
            }
            super::glob::GlobSet::with_error(pats, |p, e| format!("bad sequence glob `{p}`: {e}"))
                .map(Some)
        };
        let inc = build(&self.globs)?;
        let exc = build(&self.excludes)?;
        let picked: Vec<&Sequence> = dataset
            .sequences
            .iter()
            .filter(|s| inc.as_ref().is_none_or(|g| g.is_match(&s.name)))
            .filter(|s| exc.as_ref().is_none_or(|g| !g.is_match(&s.name)))
            .filter(|s| self.tags.iter().all(|t| s.tags.iter().any(|st| st == t)))
            .collect();
        if picked.is_empty() {
            let list = |v: &[String]| {
                if v.is_empty() {
                    "none".to_string()
                } else {
                    v.join(", ")
                }
            };
            return Err(format!(
                "no sequence matches (--sequence: {}; --exclude: {}; --tag: {}); \
                 `evalctl datasets show DATASET` lists the sequences and their tags",
                list(&self.globs),
                list(&self.excludes),
                list(&self.tags),
            ));
        }
        Ok(picked)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SMALL: &str = r#"
datasets:
  tum:
    kind: tum
    cameras:
      freiburg1: {fx: 517.3, fy: 516.4, cx: 318.6, cy: 255.3, k1: 0.26}
    sequences:
      - name: rgbd_dataset_freiburg1_xyz
        camera: freiburg1
        tags: [testing, handheld]
        urls: [http://127.0.0.1:1/a.tgz, http://127.0.0.1:2/a.tgz]
      - name: rgbd_dataset_freiburg1_desk
        camera: freiburg1
        tags: [handheld]
        urls: [http://127.0.0.1:1/b.tgz]
"#;

    #[test]
    fn parses_and_selects_by_glob_and_tag() {
        let m = DatasetsManifest::from_str_labelled(SMALL, "m.yaml").expect("valid");
        let d = m.dataset("tum").expect("tum");
        assert_eq!(d.kind, DatasetKind::Tum);
        assert_eq!(d.cameras["freiburg1"].k2, 0.0);
        let sel = SequenceSelection {
            tags: vec!["testing".into()],
            ..Default::default()
        };
        let names: Vec<_> = sel
            .select(d)
            .expect("some")
            .iter()
            .map(|s| s.name.clone())
            .collect();
        assert_eq!(names, ["rgbd_dataset_freiburg1_xyz"]);
        let sel = SequenceSelection {
            globs: vec!["*desk*".into()],
            ..Default::default()
        };
        assert_eq!(
            sel.select(d).expect("some")[0].name,
            "rgbd_dataset_freiburg1_desk"
        );
        let sel = SequenceSelection {
            excludes: vec!["*".into()],
            ..Default::default()
        };
        assert!(sel.select(d).is_err());
        // A bad pattern is named in the selection's own words, include or exclude.
        for sel in [
            SequenceSelection {
                globs: vec!["*desk*".into(), "fr[1".into()],
                ..Default::default()
            },
            SequenceSelection {
                excludes: vec!["fr[1".into()],
                ..Default::default()
            },
        ] {
            let e = sel.select(d).expect_err("bad glob");
            assert!(
                e.starts_with("bad sequence glob `fr[1`: unclosed character class"),
                "{e}"
            );
        }
        assert_eq!(
            d.sequences[0].own_download().expect("urls").cache_name(),
            "a.tgz"
        );
    }

    #[test]
    fn unknown_key_names_line_and_column() {
        let text = SMALL.replace(
            "        camera: freiburg1\n        tags: [handheld]",
            "        camera: freiburg1\n        colour: red",
        );
        let err = DatasetsManifest::from_str_labelled(&text, "m.yaml").expect_err("unknown key");
        let msg = err.to_string();
        assert!(msg.contains("colour") && msg.contains("m.yaml"), "{msg}");
        assert!(msg.contains("line 14 column 9"), "line expected: {msg}");
    }

    #[test]
    fn wrong_type_and_missing_field_are_errors() {
        let text = SMALL.replace("fx: 517.3", "fx: wide");
        assert!(DatasetsManifest::from_str_labelled(&text, "m.yaml").is_err());
        let text = SMALL.replace("    kind: tum\n", "");
        let msg = DatasetsManifest::from_str_labelled(&text, "m.yaml")
            .expect_err("missing kind")
            .to_string();
        assert!(msg.contains("kind"), "{msg}");
    }

    #[test]
    fn cross_field_rules_name_the_sequence() {
        let text = SMALL.replace(
            "camera: freiburg1\n        tags: [handheld]",
            "camera: freiburg9\n        tags: [handheld]",
        );
        let msg = DatasetsManifest::from_str_labelled(&text, "m.yaml")
            .expect_err("unknown camera")
            .to_string();
        assert!(
            msg.contains("freiburg9") && msg.contains("rgbd_dataset_freiburg1_desk"),
            "{msg}"
        );
        let text = SMALL.replace("name: rgbd_dataset_freiburg1_desk", "name: ../escape");
        assert!(DatasetsManifest::from_str_labelled(&text, "m.yaml").is_err());
    }

    #[test]
    fn shipped_manifest_is_valid() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../datasets.yaml");
        let m = DatasetsManifest::load(&path).expect("datasets.yaml must load");
        let tum = m.dataset("tum_rgbd").expect("tum_rgbd");
        assert!(tum.sequences.len() >= 47, "{}", tum.sequences.len());
        for s in &tum.sequences {
            assert_eq!(s.urls.len(), 2, "{}: two mirrors", s.name);
            assert!(s.urls[0].starts_with("https://cvg.cit.tum.de/rgbd/dataset/freiburg"));
            assert!(s.urls[1].starts_with("https://vision.in.tum.de/rgbd/dataset/freiburg"));
        }
        for d in ["icl_nuim", "euroc", "kitti"] {
            assert!(!m.dataset(d).expect(d).sequences.is_empty(), "{d}");
        }
        assert_eq!(m.dataset("euroc").expect("euroc").sequences.len(), 11);
        assert_eq!(m.dataset("kitti").expect("kitti").sequences.len(), 22);
        // `evalctl run --dataset tum` (the usage the project is known by).
        assert_eq!(m.canonical_name("tum"), "tum_rgbd");
        assert_eq!(m.canonical_name("icl"), "icl_nuim");
        assert_eq!(m.canonical_name("kitti"), "kitti");
        assert_eq!(m.canonical_name("nope"), "nope");
    }

    #[test]
    fn aliases_may_not_shadow_names_or_each_other() {
        let base = "datasets:\n  a:\n    kind: tum\n    aliases: [X]\n    sequences: []\n  b:\n    kind: tum\n    aliases: [Y]\n    sequences: []\n";
        let load = |t: &str| -> Result<DatasetsManifest, String> {
            let m: DatasetsManifest =
                crate::manifest::from_yaml_str(t, "d.yaml").map_err(|e| e.to_string())?;
            m.validate("d.yaml").map_err(|e| e.to_string())?;
            Ok(m)
        };
        let m = load(base).expect("valid");
        assert_eq!(
            (m.canonical_name("X"), m.canonical_name("Y")),
            ("a".into(), "b".into())
        );
        let err = load(&base.replace("[Y]", "[X]")).unwrap_err();
        assert!(err.contains("`X` is already an alias of `a`"), "{err}");
        let err = load(&base.replace("[Y]", "[a]")).unwrap_err();
        assert!(err.contains("`a` is a dataset's own name"), "{err}");
    }

    #[test]
    fn a_workspace_manifest_extends_the_builtin_one_entry_by_entry() {
        use crate::manifest::Origin;
        let base = DatasetsManifest::from_str_labelled(
            "datasets:\n\
             \x20 tum: {kind: tum, aliases: [t], sequences: []}\n\
             \x20 lab: {kind: local, sequences: [{name: s, path: rel/s}]}\n\
             \x20 room: {kind: synthetic, sequences: [{name: r, params: {seed: 1}}]}\n\
             \x20 old: {kind: synthetic, aliases: [mine_alias], sequences: []}\n",
            "base",
        )
        .unwrap();
        let mut own = DatasetsManifest::from_str_labelled(
            "extends: builtin\ndatasets:\n\
             \x20 room: {kind: synthetic, sequences: [{name: mine, params: {seed: 9}}]}\n\
             \x20 new: {kind: synthetic, aliases: [mine_alias], sequences: []}\n",
            "own",
        )
        .unwrap();
        own.merge_builtin(base, Path::new("/builtin"));
        own.validate("merged").unwrap();
        let names: Vec<&str> = own.datasets.keys().map(String::as_str).collect();
        // `old` is left out: the workspace's `new` took its alias.
        assert_eq!(names, ["lab", "new", "room", "tum"]);
        assert_eq!(own.origin("room"), Origin::Replaces);
        assert_eq!(own.origin("new"), Origin::Own);
        assert_eq!(own.origin("tum"), Origin::Builtin);
        assert_eq!(own.datasets["room"].sequences[0].name, "mine");
        assert_eq!(own.canonical_name("t"), "tum");
        // A built-in relative path points into the built-in tree.
        assert_eq!(
            own.datasets["lab"].sequences[0].path.as_deref(),
            Some(Path::new("/builtin/rel/s"))
        );
    }
}
