//! The sequences of a selection and where they live: [`SequenceDir`] (the
//! canonical layout a runner reads), whether one is already there
//! ([`is_present`]), and the downloads each one needs.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::manifest::datasets::{
    Dataset, DatasetKind, DatasetsManifest, Download, Sequence, SequenceSelection,
};

/// A sequence in the canonical layout, ready for runners.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SequenceDir {
    pub dataset: String,
    pub sequence: String,
    pub kind: DatasetKind,
    pub tags: Vec<String>,
    /// `<data_root>/<dataset>/<sequence>`
    pub path: PathBuf,
    /// True when this call downloaded or adapted it (false: it was already there).
    pub fetched: bool,
}

impl SequenceDir {
    pub fn calibration(&self) -> PathBuf {
        self.path.join("calibration.yaml")
    }
    pub fn sequence_json(&self) -> PathBuf {
        self.path.join("sequence.json")
    }
}

/// Is the canonical sequence at `dir` complete and written by the current adapter?
pub fn is_present(dir: &Path, kind: DatasetKind) -> bool {
    let Ok(text) = std::fs::read_to_string(dir.join("sequence.json")) else {
        return false;
    };
    let Ok(meta) = serde_json::from_str::<crate::adapt::SequenceMeta>(&text) else {
        return false;
    };
    meta.adapter_version == crate::adapt::adapter_version(kind) && dir.join("rgb.txt").is_file()
}

/// The dataset named `dataset_name` and the sequences `selection` picks of it.
pub(super) fn selected<'a>(
    manifest: &'a DatasetsManifest,
    dataset_name: &str,
    selection: &SequenceSelection,
) -> anyhow::Result<(&'a Dataset, Vec<&'a Sequence>)> {
    let dataset = manifest.dataset(dataset_name)?;
    let picked = selection
        .select(dataset)
        .map_err(|e| anyhow::anyhow!("dataset `{dataset_name}`: {e}"))?;
    Ok((dataset, picked))
}

/// The folder a `local` sequence is copied from: its `path`, relative to the
/// manifest's folder `base_dir` unless absolute.
pub(super) fn local_source(seq: &Sequence, base_dir: &Path) -> PathBuf {
    let p = seq.path.clone().unwrap_or_default();
    if p.is_absolute() {
        p
    } else {
        base_dir.join(p)
    }
}

pub(super) fn seq_dir(
    name: &str,
    d: &Dataset,
    s: &Sequence,
    path: PathBuf,
    fetched: bool,
) -> SequenceDir {
    SequenceDir {
        dataset: name.to_string(),
        sequence: s.name.clone(),
        kind: d.kind,
        tags: s.tags.clone(),
        path,
        fetched,
    }
}

/// The downloads a sequence needs, with the members to extract from each.
pub(super) fn downloads_of(d: &Dataset, s: &Sequence) -> Vec<(Vec<String>, Download)> {
    if let Some(dl) = s.own_download() {
        return vec![(Vec::new(), dl)];
    }
    s.from
        .iter()
        .filter_map(|r| {
            d.archives
                .get(&r.archive)
                .map(|a| (r.members.clone(), a.clone()))
        })
        .collect()
}
