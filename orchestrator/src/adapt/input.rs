//! What an adapter is given ([`AdaptInput`]), what it returns besides the
//! files it writes ([`Adapted`]), and how it fails ([`AdaptError`]).

use std::path::{Path, PathBuf};

use thiserror::Error;

use super::canonical::{Calibration, SourceInfo};
use crate::manifest::datasets::{Camera, Dataset, Sequence};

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
