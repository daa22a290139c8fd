//! Manifests (`datasets.yaml`, `algorithms.yaml`): YAML loading with located errors.
//!
//! YAML is parsed with `serde-saphyr` (pure Rust, maintained, panic-free, reports
//! line and column of every error). Manifests derive `Deserialize` with
//! `#[serde(deny_unknown_fields)]`, so an unknown key, a wrong type or a missing
//! field is an error naming the file, the line and the column.

pub mod algorithms;
pub mod datasets;
pub mod glob;

use std::path::Path;

use serde::de::DeserializeOwned;
use thiserror::Error;

/// A manifest that could not be loaded.
#[derive(Debug, Error)]
pub enum ManifestError {
    #[error("cannot read manifest {path}: {source}")]
    Read {
        path: String,
        #[source]
        source: std::io::Error,
    },
    #[error("{path}: {message}\n  (fix the manifest entry named above; see the comments at the top of the file for the schema)")]
    Parse { path: String, message: String },
    #[error("{path}: {message}")]
    Invalid { path: String, message: String },
}

/// Parse YAML text into `T`; errors carry `label` (usually the file path) and
/// the line/column reported by the parser.
pub fn from_yaml_str<T: DeserializeOwned>(text: &str, label: &str) -> Result<T, ManifestError> {
    serde_saphyr::from_str::<T>(text).map_err(|e| ManifestError::Parse {
        path: label.to_string(),
        // The parser names its source `<input>` in the snippet (naming it is
        // test-only API in serde-saphyr 3); the file's name is what helps.
        message: e
            .to_string()
            .replace("--> <input>:", &format!("--> {label}:")),
    })
}

/// Read and parse a YAML manifest file.
pub fn load_yaml<T: DeserializeOwned>(path: &Path) -> Result<T, ManifestError> {
    let text = std::fs::read_to_string(path).map_err(|source| ManifestError::Read {
        path: path.display().to_string(),
        source,
    })?;
    from_yaml_str(&text, &path.display().to_string())
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde::Deserialize;

    #[derive(Debug, Deserialize)]
    #[serde(deny_unknown_fields)]
    #[allow(dead_code)]
    struct Entry {
        name: String,
        size: u64,
    }

    #[test]
    fn unknown_key_reports_line() {
        let text = "name: a\nsize: 3\ncolour: red\n";
        let err = from_yaml_str::<Entry>(text, "m.yaml").expect_err("unknown key");
        let msg = err.to_string();
        assert!(msg.contains("m.yaml"), "{msg}");
        assert!(msg.contains("colour"), "{msg}");
        assert!(msg.contains('3'), "line number expected: {msg}");
        assert!(
            msg.contains("--> m.yaml:3:1"),
            "snippet names the file: {msg}"
        );
        assert!(!msg.contains("<input>"), "{msg}");
    }

    #[test]
    fn wrong_type_is_an_error() {
        let text = "name: a\nsize: big\n";
        assert!(from_yaml_str::<Entry>(text, "m.yaml").is_err());
    }

    #[test]
    fn signal_ladder_parse_and_validate() {
        use crate::signals::ladder::{Rung, SignalLadder, SignalName};
        use nix::sys::signal::Signal;
        use std::time::Duration;
        let l: SignalLadder = from_yaml_str(
            "- { signal: INT, grace: 0.1 }\n- { signal: sigkill }\n",
            "t",
        )
        .expect("parse");
        assert_eq!(l.rungs[0].signal.0, Signal::SIGINT);
        assert_eq!(l.rungs[1].grace, 2.0);
        assert!(l.validate().is_ok());
        assert!((l.total_grace().as_secs_f64() - 2.1).abs() < 1e-9);
        let bad = SignalLadder {
            rungs: vec![Rung {
                signal: SignalName(Signal::SIGTERM),
                grace: 1.0,
            }],
        };
        assert!(bad.validate().unwrap_err().contains("SIGKILL"));
        assert!("SIGFOO".parse::<SignalName>().is_err());
        assert_eq!(
            SignalLadder::default().total_grace(),
            Duration::from_secs(9)
        );
    }
}
