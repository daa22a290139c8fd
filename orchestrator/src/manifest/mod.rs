//! Manifests (`datasets.yaml`, `algorithms.yaml`): YAML loading with located errors.
//!
//! YAML is parsed with `serde-saphyr` (pure Rust, maintained, panic-free, reports
//! line and column of every error). Manifests derive `Deserialize` with
//! `#[serde(deny_unknown_fields)]`, so an unknown key, a wrong type or a missing
//! field is an error naming the file, the line and the column.
//!
//! A workspace's manifest that starts with `extends: builtin` holds only its
//! own entries: loading it adds evalctl's built-in manifest of the same kind
//! ([`crate::builtin`]) entry by entry — an own entry of the same name replaces
//! the built-in one — and records where each entry came from ([`Origin`]).
//! Files the entries name (`runners/…`, `dockerfiles/…`) are looked up in the
//! workspace first, then in the built-in tree ([`search_path`]). A manifest
//! without `extends` is the full set, as a checkout's are.

pub mod algorithms;
pub mod datasets;
pub mod glob;

use std::path::{Path, PathBuf};

use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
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

/// `extends:` of a workspace manifest: the manifest it adds its entries to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Extends {
    /// evalctl's built-in manifest of the same kind.
    Builtin,
}

/// Where a manifest entry came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Origin {
    /// The manifest file itself (a checkout's, or a workspace's own entry).
    Own,
    /// The workspace's own entry, replacing the built-in one of that name.
    Replaces,
    /// evalctl's built-in manifest, which the workspace's extends.
    Builtin,
    /// The user manifest beside it (`datasets.local.yaml`, `evalctl datasets add`).
    Local,
}

impl Origin {
    /// For people: `own`, `own (replaces built-in)`, `built-in`, `local`.
    pub fn label(self) -> &'static str {
        match self {
            Origin::Own => "own",
            Origin::Replaces => "own (replaces built-in)",
            Origin::Builtin => "built-in",
            Origin::Local => "local",
        }
    }
}

/// evalctl's built-in tree, extracted into the cache (for `extends: builtin`).
pub fn builtin_root(label: &str) -> Result<PathBuf, ManifestError> {
    crate::builtin::extract(&crate::cache::cache_root()).map_err(|e| ManifestError::Invalid {
        path: label.to_string(),
        message: format!(
            "extends: builtin: cannot extract evalctl's built-in manifests: {e:#} \
             (check that the cache folder, $EVALCTL_CACHE or ~/.cache/evalctl, is writable)"
        ),
    })
}

/// Whether the manifest at `path` says `extends: builtin` (false when it is
/// absent or unreadable: loading it reports what is wrong).
pub fn extends_builtin(path: &Path) -> bool {
    #[derive(Deserialize)]
    struct Head {
        #[serde(default)]
        extends: Option<Extends>,
    }
    std::fs::read_to_string(path)
        .ok()
        .and_then(|t| serde_saphyr::from_str::<Head>(&t).ok())
        .is_some_and(|h| h.extends == Some(Extends::Builtin))
}

/// The folders a repository's `runners/…` and `dockerfiles/…` are looked up
/// in, in order: `repo`, then — when its `algorithms.yaml` extends the
/// built-in one — evalctl's built-in tree.
pub fn search_path(repo: &Path) -> Vec<PathBuf> {
    let mut v = vec![repo.to_path_buf()];
    if extends_builtin(&repo.join("algorithms.yaml")) {
        if let Ok(b) = builtin_root(&repo.join("algorithms.yaml").display().to_string()) {
            v.push(b);
        }
    }
    v
}

/// `rel` in the first folder of [`search_path`] that has it, else under
/// `repo` (so that an error names the workspace's path).
pub fn find(repo: &Path, rel: &Path) -> PathBuf {
    search_path(repo)
        .into_iter()
        .map(|d| d.join(rel))
        .find(|p| p.exists())
        .unwrap_or_else(|| repo.join(rel))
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
