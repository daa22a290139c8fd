//! The cached vocabulary and its record: `<cache>/vocab/ORBvoc.txt` beside
//! `ORBvoc.json` ([`VocabRecord`]: k, L, node and word counts, sha256,
//! origin — official URL and archive sha256, or training parameters and
//! sources — and why the official one was not used).
//!
//! A cached file is used only when its sha256 and its parsed header match the
//! record ([`cached`]), so a truncated or edited file is replaced instead of
//! making ORB-SLAM3 `exit(-1)`; a file is installed before its record
//! ([`install`]), so a reader that finds the record finds the file it
//! describes. [`runner_vocabulary`] resolves the file a run will read exactly
//! as the runner does.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context};
use serde::{Deserialize, Serialize};

use super::format::VocabInfo;
use crate::cache::cache_root;
use crate::fetch::hash::{sha256_file_memoized, sha256_hex};

/// `ORBvoc.json` beside the cached vocabulary.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VocabRecord {
    /// sha256 of the vocabulary file itself.
    pub sha256: String,
    pub info: VocabInfo,
    /// `trained` or `official`.
    pub origin: String,
    /// What it was trained on, or where the official file came from.
    pub sources: Vec<String>,
    /// Official: the mirror it was downloaded from.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub url: Option<String>,
    /// Official: sha256 of the downloaded archive (as verified / locked).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub archive_sha256: Option<String>,
    /// Trained: the training parameters.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub training: Option<TrainParams>,
    /// Trained in `auto` mode: why the official vocabulary was not used.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fallback_reason: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub created_at: Option<String>,
}

/// The parameters a vocabulary was trained with (recorded in its record).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrainParams {
    pub k: usize,
    pub levels: usize,
    pub idf_floor: f64,
    pub synthetic_frames: usize,
    pub images: Vec<String>,
}

impl VocabRecord {
    /// One line for people: origin, where from / how, and the digests.
    pub fn describe(&self) -> String {
        let shape = format!(
            "k={} L={} {} words",
            self.info.k, self.info.levels, self.info.words
        );
        match self.origin.as_str() {
            "official" => format!(
                "official ORBvoc.txt ({shape}) from {}{}, sha256 {}",
                self.url
                    .clone()
                    .or_else(|| self.sources.first().cloned())
                    .unwrap_or_else(|| "?".into()),
                self.archive_sha256
                    .as_ref()
                    .map(|a| format!(" (archive sha256 {a})"))
                    .unwrap_or_default(),
                self.sha256
            ),
            _ => {
                let how = match &self.training {
                    Some(t) => format!(
                        "hierarchical k-majority, k={} L={} IDF floor {}, {} synthetic frames{}",
                        t.k,
                        t.levels,
                        t.idf_floor,
                        t.synthetic_frames,
                        if t.images.is_empty() {
                            String::new()
                        } else {
                            format!(" + {}", t.images.join(", "))
                        }
                    ),
                    None => self.sources.join("; "),
                };
                format!(
                    "trained ({shape}; {how}), sha256 {}{}",
                    self.sha256,
                    self.fallback_reason
                        .as_ref()
                        .map(|r| format!("; official not used: {r}"))
                        .unwrap_or_default()
                )
            }
        }
    }
}

/// The cached vocabulary the ORB-SLAM3 runner uses by default.
pub fn default_path() -> PathBuf {
    cache_root().join("vocab/ORBvoc.txt")
}

/// The vocabulary file the ORB-SLAM3 runner will read, resolved as the runner
/// resolves it (runners/orb_slam3/run): the `vocabulary` parameter, else
/// `EVALCTL_ORB_VOCAB` from the invocation's environment or else evalctl's own
/// (which the runner inherits), else [`default_path`].
pub fn runner_vocabulary(
    parameters: &std::collections::BTreeMap<String, serde_json::Value>,
    invocation_env: &std::collections::BTreeMap<String, String>,
) -> PathBuf {
    if let Some(p) = parameters
        .get("vocabulary")
        .and_then(|v| v.as_str())
        .filter(|s| !s.is_empty())
    {
        return PathBuf::from(p);
    }
    if let Some(p) = invocation_env
        .get("EVALCTL_ORB_VOCAB")
        .filter(|s| !s.is_empty())
    {
        return PathBuf::from(p);
    }
    match std::env::var_os("EVALCTL_ORB_VOCAB") {
        Some(p) if !p.is_empty() => PathBuf::from(p),
        _ => default_path(),
    }
}

pub(super) fn record_path(vocab: &Path) -> PathBuf {
    vocab.with_extension("json")
}

/// The cached vocabulary's record, if file, checksum and header agree.
pub fn cached(vocab: &Path) -> Option<VocabRecord> {
    let rec: VocabRecord =
        serde_json::from_str(&std::fs::read_to_string(record_path(vocab)).ok()?).ok()?;
    (sha256_file_memoized(vocab).ok()? == rec.sha256).then_some(rec)
}

/// Parse `src` and describe it (no copy yet).
pub(super) fn record_for(
    src: &Path,
    origin: &str,
    sources: Vec<String>,
) -> anyhow::Result<VocabRecord> {
    let info = VocabInfo::parse(src)?;
    Ok(VocabRecord {
        sha256: sha256_file_memoized(src)
            .with_context(|| format!("cannot read {}", src.display()))?,
        info,
        origin: origin.into(),
        sources,
        url: None,
        archive_sha256: None,
        training: None,
        fallback_reason: None,
        created_at: Some(chrono::Utc::now().to_rfc3339()),
    })
}

/// Copy `src` into place as `out`, then its record (a reader that finds the
/// record finds the file it describes; a file without a matching record is
/// never used).
pub(super) fn put(src: &Path, out: &Path, rec: &VocabRecord) -> anyhow::Result<()> {
    let bytes = std::fs::read(src).with_context(|| format!("cannot read {}", src.display()))?;
    if sha256_hex(&bytes) != rec.sha256 {
        bail!("{} changed while it was being installed", src.display());
    }
    let _ = std::fs::remove_file(record_path(out));
    crate::fsutil::write_atomic(out, &bytes)?;
    crate::fsutil::write_json_atomic(&record_path(out), rec)?;
    Ok(())
}

/// Check `src` and copy it into place as `out` with its record.
pub fn install(
    src: &Path,
    out: &Path,
    origin: &str,
    sources: Vec<String>,
) -> anyhow::Result<VocabRecord> {
    let rec = record_for(src, origin, sources)?;
    put(src, out, &rec)?;
    Ok(rec)
}

#[cfg(test)]
pub(super) mod tests {
    use super::super::format::tests::node;
    use super::*;

    /// A record of `origin` with made-up digests and URLs.
    pub(in crate::algos::vocab) fn record(origin: &str) -> VocabRecord {
        VocabRecord {
            sha256: "ab".repeat(32),
            info: VocabInfo {
                k: 10,
                levels: 6,
                scoring: 0,
                weighting: 0,
                nodes: 100,
                words: 90,
                depth: 6,
                zero_weight_words: 0,
            },
            origin: origin.into(),
            sources: vec!["https://a/ORBvoc.txt.tar.gz".into()],
            url: Some("https://b/ORBvoc.txt.tar.gz".into()),
            archive_sha256: Some("cd".repeat(32)),
            training: None,
            fallback_reason: None,
            created_at: None,
        }
    }

    #[test]
    fn records_describe_their_origin() {
        let d = record("official").describe();
        assert!(
            d.starts_with("official ORBvoc.txt (k=10 L=6 90 words) from https://b/"),
            "{d}"
        );
        assert!(
            d.contains(&"cd".repeat(32)) && d.contains(&"ab".repeat(32)),
            "{d}"
        );
        let mut t = record("trained");
        t.training = Some(TrainParams {
            k: 10,
            levels: 6,
            idf_floor: 0.05,
            synthetic_frames: 60,
            images: vec![],
        });
        t.fallback_reason = Some("https://a: dns error".into());
        let d = t.describe();
        assert!(
            d.contains("k=10 L=6 IDF floor 0.05, 60 synthetic frames"),
            "{d}"
        );
        assert!(
            d.ends_with("official not used: https://a: dns error"),
            "{d}"
        );
        // Old records (no url, training, reason) still load.
        let old = r#"{"sha256":"x","info":{"k":10,"levels":6,"scoring":0,"weighting":0,"nodes":1,"words":1,"depth":1,"zero_weight_words":0},"origin":"trained","sources":["s"]}"#;
        let r: VocabRecord = serde_json::from_str(old).expect("old record");
        assert!(r.describe().contains("trained"));
    }

    #[test]
    fn cached_needs_a_matching_record_and_the_runner_path_is_resolved_like_the_runner() {
        let d = tempfile::tempdir().expect("tempdir");
        let src = d.path().join("src.txt");
        let text = [
            "3 2  0 0".to_string(),
            node(0, false, 0.0),
            node(1, true, 0.5),
        ]
        .join("\n");
        std::fs::write(&src, &text).expect("write");
        let out = d.path().join("cache/ORBvoc.txt");
        let rec = install(&src, &out, "official", vec!["x".into()]).expect("install");
        assert_eq!(cached(&out).as_ref(), Some(&rec));
        std::fs::write(&out, format!("{text} ")).expect("edit");
        assert!(cached(&out).is_none(), "an edited file has no valid record");

        let mut params = std::collections::BTreeMap::new();
        let mut env = std::collections::BTreeMap::new();
        env.insert("EVALCTL_ORB_VOCAB".to_string(), "/e/v.txt".to_string());
        assert_eq!(runner_vocabulary(&params, &env), PathBuf::from("/e/v.txt"));
        params.insert("vocabulary".to_string(), serde_json::json!("/p/v.txt"));
        assert_eq!(runner_vocabulary(&params, &env), PathBuf::from("/p/v.txt"));
    }
}
