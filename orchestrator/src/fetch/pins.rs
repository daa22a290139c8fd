//! Checksum pins: trust on first use for files whose manifest entry has no
//! sha256, kept in `datasets.lock` (and `algorithms.lock` for algorithm
//! assets). The files keep their `.lock` names, as `Cargo.lock` does; in the
//! code "lock" means only the results mutex (`crate::store::lock`).
//!
//! No dataset publishes checksums, so the first complete download of a file
//! records its size and sha256 here, keyed `<dataset>/<cache file name>`; every
//! later download (from any mirror) must produce the same digest, or it is
//! discarded — a changed upstream is accepted only with `--update-lock`. The
//! file is JSON with sorted keys (stable diffs, so it can be committed beside
//! the manifest like `Cargo.lock`) and is rewritten atomically.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

/// One pinned file: the size and digest its first complete download had.
#[derive(Debug, Clone, PartialEq, Eq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Pin {
    pub size: u64,
    pub sha256: String,
    /// The mirror the locked copy came from (informational).
    #[serde(default)]
    pub url: Option<String>,
}

#[derive(Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct PinsDoc {
    version: u32,
    files: BTreeMap<String, Pin>,
}

/// The pins file in memory, with the path it is saved to.
#[derive(Debug)]
pub struct Pins {
    path: PathBuf,
    files: BTreeMap<String, Pin>,
}

impl Pins {
    /// Read `path`; a missing file pins nothing.
    pub fn load(path: &Path) -> anyhow::Result<Self> {
        let files = match std::fs::read_to_string(path) {
            Ok(text) => {
                let doc: PinsDoc = serde_json::from_str(&text).map_err(|e| {
                    anyhow::anyhow!(
                        "{}:{}:{}: cannot parse lock file: {e} (delete it to re-record checksums)",
                        path.display(),
                        e.line(),
                        e.column()
                    )
                })?;
                doc.files
            }
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => BTreeMap::new(),
            Err(e) => anyhow::bail!("cannot read lock file {}: {e}", path.display()),
        };
        Ok(Self {
            path: path.to_path_buf(),
            files,
        })
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    pub fn get(&self, key: &str) -> Option<&Pin> {
        self.files.get(key)
    }

    /// Record (or replace) a pin and save the file atomically.
    pub fn record(&mut self, key: &str, entry: Pin) -> std::io::Result<()> {
        self.files.insert(key.to_string(), entry);
        let doc = PinsDoc {
            version: 1,
            files: self.files.clone(),
        };
        crate::fsutil::write_json_atomic(&self.path, &doc)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn records_and_reloads() {
        let dir = tempfile::tempdir().expect("tempdir");
        let p = dir.path().join("datasets.lock");
        let mut l = Pins::load(&p).expect("missing is empty");
        assert!(l.get("a/b").is_none());
        let e = Pin {
            size: 3,
            sha256: "ab".repeat(32),
            url: None,
        };
        l.record("a/b", e.clone()).expect("save");
        assert_eq!(Pins::load(&p).expect("reload").get("a/b"), Some(&e));
        std::fs::write(&p, "{ nope").expect("write");
        let msg = Pins::load(&p).expect_err("bad json").to_string();
        assert!(msg.contains("datasets.lock:1:"), "{msg}");
    }
}
