//! What a reader returns: the track, the format it was read as, and the
//! warnings about rows it accepted but the caller should hear about.

use serde::{Deserialize, Serialize};

use super::format::Format;
use crate::track::Track;

/// A track read from a file, with what the reader noticed but accepted.
#[derive(Debug, Clone, PartialEq)]
pub struct Loaded {
    pub track: Track,
    pub format: Format,
    pub warnings: Vec<Warning>,
}

/// Something a reader accepted but the caller should hear about. Aggregated per
/// kind so a million-row file yields one warning, not a million.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Warning {
    /// Quaternions whose norm differs from 1 by more than [`QUAT_NORM_TOL`]; normalised.
    NonUnitQuaternions {
        count: usize,
        first_line: usize,
        max_deviation: f64,
    },
    /// Rows whose timestamp equals the previous row's; kept.
    DuplicateTimestamps {
        count: usize,
        first_line: usize,
        stamp: f64,
    },
}

impl std::fmt::Display for Warning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Warning::NonUnitQuaternions {
                count,
                first_line,
                max_deviation,
            } => write!(
                f,
                "{count} non-unit quaternion(s) normalised (first at line {first_line}, \
                 largest | |q| - 1 | = {max_deviation:.3e})"
            ),
            Warning::DuplicateTimestamps {
                count,
                first_line,
                stamp,
            } => write!(
                f,
                "{count} duplicate timestamp(s) kept (first at line {first_line}: {stamp})"
            ),
        }
    }
}

/// Quaternions with `| |q| − 1 | > QUAT_NORM_TOL` are reported as non-unit. Files
/// that print quaternions with 4 decimals (TUM ground truth) stay below it.
pub const QUAT_NORM_TOL: f64 = 1e-3;
