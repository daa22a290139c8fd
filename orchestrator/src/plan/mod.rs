//! Planning: which runs a command means, their keys, and what resume does.
//!
//! A **run** is one algorithm on one sequence for one trial. Its **run key** is
//! a hash of exactly what determines its output (docs/design.md): the algorithm's
//! name and build identity (image digest / runner bytes), the hash of its
//! parameters, the dataset and sequence with the sequence's checksum, and the
//! trial index (for a local runner that reads an ORB vocabulary, the build
//! identity ends in `+vocabulary:sha256:<hex>` of that file,
//! [`crate::algos::VocabularyBinding::identity`]). Same inputs → same key → same directory
//! `results/<dataset>/<sequence>/<algorithm>/<run-key>/`, so a repeated
//! `evalctl run` finds its earlier work; change the parameters or the runner
//! and the key changes, so exactly the affected runs are re-run. Execution
//! limits (timeout, ladder, watchdog) are *not* in the key: they bound a run,
//! they do not define its result.
//!
//! Sequences are found on disk in the canonical layout
//! `<data_root>/<dataset>/<sequence>/` (a directory with `rgb.txt`); the
//! sequence's checksum is the `sha256` of its `sequence.json` when present,
//! else a hash of its `rgb.txt`, `groundtruth.txt` and `calibration.yaml`.
//! Its duration (for the timeout policy) is last − first timestamp of rgb.txt.
//! A dry run also plans sequences that are not fetched yet
//! ([`SequenceInfo::pending`]): with the checksum the manifest or lock gives
//! beforehand, else with the key [`AFTER_FETCH`] (unknown until the fetch).
//!
//! [`decide`] is the resume rule: skip `succeeded*` (re-analyse those without
//! metrics), re-run the rest; `--force` re-runs everything, `--retry-failed`
//! only the failed ones. A `running` record whose owner is dead (killed
//! evalctl) is stale and counts as failed; one whose owner is alive or on
//! another host is left alone.

pub mod bench;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Serialize;
use sha2::{Digest, Sha256};
use thiserror::Error;

use crate::exec::Prepared;
use crate::manifest::algorithms::{glob_set, AlgorithmsManifest};
use crate::store::{self, Liveness, RunRecord, RunSpec, RunState, StoreError};

/// Errors while planning.
#[derive(Debug, Error)]
pub enum PlanError {
    #[error("dataset {dataset:?} is not in {data_root} (fetch it first: `evalctl fetch --dataset {dataset}`)")]
    DatasetMissing { dataset: String, data_root: PathBuf },
    #[error("{path}: {message}")]
    Sequence { path: PathBuf, message: String },
    #[error("{0}")]
    Selection(String),
}

/// A canonical sequence found on disk.
#[derive(Debug, Clone, PartialEq)]
pub struct SequenceInfo {
    pub dataset: String,
    pub name: String,
    /// Absolute directory.
    pub dir: PathBuf,
    pub sha256: String,
    /// Last − first timestamp of rgb.txt, seconds.
    pub duration_s: f64,
    /// `tags` of sequence.json.
    pub tags: Vec<String>,
}

/// The `sha256` of a sequence that is not on disk yet and whose checksum only
/// the fetch will tell (`evalctl run --dry-run`), and the run key of its runs:
/// they are listed, but their keys are unknown until then and shown as this.
pub const AFTER_FETCH: &str = "(after fetch)";

/// The `sha256` planned for a sequence that could not be fetched: its runs
/// get placeholder keys from it (one `unavailable` record per algorithm and
/// trial, rewritten by every batch that still lacks the sequence).
pub const UNAVAILABLE: &str = "(unavailable)";

impl SequenceInfo {
    /// A sequence that `evalctl run` would fetch first: named and tagged from
    /// the dataset manifest, with the checksum the fetch will give it when
    /// that is known beforehand, else [`AFTER_FETCH`]. Only for
    /// planning a dry run; its duration is unknown (0).
    pub fn pending(
        dataset: &str,
        name: &str,
        dir: &Path,
        tags: Vec<String>,
        sha256: Option<String>,
    ) -> Self {
        SequenceInfo {
            dataset: dataset.to_string(),
            name: name.to_string(),
            dir: std::path::absolute(dir).unwrap_or_else(|_| dir.to_path_buf()),
            sha256: sha256.unwrap_or_else(|| AFTER_FETCH.to_string()),
            duration_s: 0.0,
            tags,
        }
    }

    /// Is the run key of this sequence's runs unknown until it is fetched?
    pub fn key_after_fetch(&self) -> bool {
        self.sha256 == AFTER_FETCH
    }
}

/// First and last timestamp of a TUM-style list (`rgb.txt`): first column of
/// every non-comment line. Errors name the line.
pub fn list_time_span(text: &str) -> Result<Option<(f64, f64)>, String> {
    let mut first = None;
    let mut last = None;
    for (i, line) in text.lines().enumerate() {
        let l = line.trim();
        if l.is_empty() || l.starts_with('#') {
            continue;
        }
        let tok = l.split_whitespace().next().unwrap_or("");
        let t: f64 = tok
            .parse()
            .map_err(|_| format!("line {}: {tok:?} is not a timestamp", i + 1))?;
        if !t.is_finite() {
            return Err(format!("line {}: timestamp is not finite", i + 1));
        }
        first.get_or_insert(t);
        last = Some(t);
    }
    Ok(first.zip(last))
}

fn hex_sha256(parts: &[&[u8]]) -> String {
    let mut h = Sha256::new();
    for p in parts {
        h.update((p.len() as u64).to_le_bytes());
        h.update(p);
    }
    hex::encode(h.finalize())
}

/// Read one canonical sequence directory.
pub fn read_sequence(dataset: &str, dir: &Path) -> Result<SequenceInfo, PlanError> {
    let err = |path: PathBuf, message: String| PlanError::Sequence { path, message };
    let dir = std::path::absolute(dir).unwrap_or_else(|_| dir.to_path_buf());
    let name = dir
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let rgb_path = dir.join("rgb.txt");
    let rgb = std::fs::read(&rgb_path).map_err(|e| err(rgb_path.clone(), e.to_string()))?;
    let rgb_text = String::from_utf8_lossy(&rgb);
    let span = list_time_span(&rgb_text).map_err(|m| err(rgb_path.clone(), m))?;
    let duration_s = span.map_or(0.0, |(a, b)| (b - a).max(0.0));
    let meta_path = dir.join("sequence.json");
    let meta: Option<serde_json::Value> = match std::fs::read(&meta_path) {
        Ok(b) => {
            Some(serde_json::from_slice(&b).map_err(|e| err(meta_path.clone(), e.to_string()))?)
        }
        Err(_) => None,
    };
    let tags = meta
        .as_ref()
        .and_then(|m| m.get("tags"))
        .and_then(|t| t.as_array())
        .map(|a| {
            a.iter()
                .filter_map(|v| v.as_str().map(str::to_string))
                .collect()
        })
        .unwrap_or_default();
    let sha256 = match meta
        .as_ref()
        .and_then(|m| m.get("sha256"))
        .and_then(|v| v.as_str())
    {
        Some(s) if !s.is_empty() => s.to_string(),
        _ => {
            let gt = std::fs::read(dir.join("groundtruth.txt")).unwrap_or_default();
            let cal = std::fs::read(dir.join("calibration.yaml")).unwrap_or_default();
            format!("content:{}", hex_sha256(&[&rgb, &gt, &cal]))
        }
    };
    Ok(SequenceInfo {
        dataset: dataset.to_string(),
        name,
        dir,
        sha256,
        duration_s,
        tags,
    })
}

/// Every sequence of `dataset` under `data_root` (directories with rgb.txt), sorted.
pub fn discover(data_root: &Path, dataset: &str) -> Result<Vec<SequenceInfo>, PlanError> {
    let root = data_root.join(dataset);
    let missing = || PlanError::DatasetMissing {
        dataset: dataset.to_string(),
        data_root: data_root.to_path_buf(),
    };
    let rd = std::fs::read_dir(&root).map_err(|_| missing())?;
    let mut dirs: Vec<PathBuf> = rd
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.join("rgb.txt").is_file())
        .collect();
    dirs.sort();
    if dirs.is_empty() {
        return Err(missing());
    }
    dirs.iter().map(|d| read_sequence(dataset, d)).collect()
}

/// Command-line selection of sequences.
#[derive(Debug, Clone, Default)]
pub struct Selection {
    /// `--sequence GLOB…`: any must match (none given: all).
    pub include: Vec<String>,
    /// `--exclude GLOB…`: none may match.
    pub exclude: Vec<String>,
    /// `--tag T…`: the sequence must carry every tag.
    pub tags: Vec<String>,
}

impl Selection {
    pub fn apply(&self, seqs: Vec<SequenceInfo>) -> Result<Vec<SequenceInfo>, PlanError> {
        let inc = glob_set(&self.include).map_err(PlanError::Selection)?;
        let exc = glob_set(&self.exclude).map_err(PlanError::Selection)?;
        Ok(seqs
            .into_iter()
            .filter(|s| self.include.is_empty() || inc.is_match(&s.name))
            .filter(|s| !exc.is_match(&s.name))
            .filter(|s| self.tags.iter().all(|t| s.tags.contains(t)))
            .collect())
    }
}

/// sha256 of the canonical JSON of the parameters (keys sorted at every level).
pub fn params_hash(params: &BTreeMap<String, serde_json::Value>) -> String {
    fn canon(v: &serde_json::Value) -> serde_json::Value {
        match v {
            serde_json::Value::Object(m) => {
                let sorted: BTreeMap<&String, serde_json::Value> =
                    m.iter().map(|(k, v)| (k, canon(v))).collect();
                serde_json::to_value(sorted).unwrap_or(serde_json::Value::Null)
            }
            serde_json::Value::Array(a) => serde_json::Value::Array(a.iter().map(canon).collect()),
            other => other.clone(),
        }
    }
    let canonical: BTreeMap<&String, serde_json::Value> =
        params.iter().map(|(k, v)| (k, canon(v))).collect();
    let bytes = serde_json::to_vec(&canonical).unwrap_or_default();
    hex_sha256(&[&bytes])
}

/// The run key of a spec: 16 hex digits (64 bits) of sha256 over the key
/// fields of [`RunSpec`]. 64 bits make a collision among a lab's million runs
/// of one algorithm on one sequence (the scope of a directory) negligible.
pub fn run_key(spec: &RunSpec) -> String {
    #[derive(Serialize)]
    struct KeyFields<'a> {
        v: u32,
        algorithm: &'a str,
        build_identity: &'a str,
        params_hash: &'a str,
        dataset: &'a str,
        sequence: &'a str,
        sequence_sha256: &'a str,
        trial: u32,
    }
    let k = KeyFields {
        v: 1,
        algorithm: &spec.algorithm,
        build_identity: &spec.build_identity,
        params_hash: &spec.params_hash,
        dataset: &spec.dataset,
        sequence: &spec.sequence,
        sequence_sha256: &spec.sequence_sha256,
        trial: spec.trial,
    };
    let bytes = serde_json::to_vec(&k).unwrap_or_default();
    hex_sha256(&[&bytes])[..16].to_string()
}

/// One planned run.
#[derive(Debug, Clone)]
pub struct PlannedRun {
    pub key: String,
    pub dir: PathBuf,
    pub spec: RunSpec,
}

/// Build the matrix `algorithms × sequences × trials` (each algorithm only on
/// the sequences its manifest entry admits). `prepared` holds the resolved
/// invocation of every algorithm (from [`crate::exec::Executor::prepare`]).
pub fn plan(
    manifest: &AlgorithmsManifest,
    algorithms: &[String],
    sequences: &[SequenceInfo],
    trials: u32,
    prepared: &BTreeMap<String, Prepared>,
    results_root: &Path,
) -> Result<Vec<PlannedRun>, PlanError> {
    let mut out = Vec::new();
    for name in algorithms {
        let algo = manifest.get(name).map_err(PlanError::Selection)?;
        let prep = prepared
            .get(name)
            .ok_or_else(|| PlanError::Selection(format!("algorithm {name:?} was not prepared")))?;
        let phash = params_hash(&algo.parameters);
        // A runner that reads an ORB vocabulary is defined by it too: its
        // sha256 joins the build identity (so the run key and run.json).
        // The runner is handed that file and its digest (invocation env).
        let vocab = crate::algos::vocabulary_binding(algo, &algo.parameters, &prep.invocation);
        let build_identity = match &vocab {
            Some(v) => format!("{}+{}", prep.build_identity, v.identity()),
            None => prep.build_identity.clone(),
        };
        let mut invocation = prep.invocation.clone();
        if let Some(v) = &vocab {
            v.apply(&mut invocation);
        }
        for seq in sequences {
            if !algo
                .admits(&seq.dataset, &seq.name)
                .map_err(PlanError::Selection)?
            {
                continue;
            }
            for trial in 0..trials {
                let spec = RunSpec {
                    algorithm: name.clone(),
                    build_identity: build_identity.clone(),
                    params_hash: phash.clone(),
                    parameters: algo.parameters.clone(),
                    dataset: seq.dataset.clone(),
                    sequence: seq.name.clone(),
                    sequence_sha256: seq.sha256.clone(),
                    trial,
                    sequence_dir: seq.dir.clone(),
                    sequence_duration_s: seq.duration_s,
                    invocation: invocation.clone(),
                    timeout_s: algo.timeout.limit_s(seq.duration_s),
                    idle_s: algo.watchdog.map(|w| w.idle),
                    ladder: algo.ladder.clone(),
                    limits: algo.limits,
                    alignment: algo.alignment(),
                    analysis: algo.analysis,
                };
                // No key without the sequence's checksum (a dry run before the fetch).
                let key = if seq.key_after_fetch() {
                    AFTER_FETCH.to_string()
                } else {
                    run_key(&spec)
                };
                let dir = store::run_dir(results_root, &seq.dataset, &seq.name, name, &key);
                out.push(PlannedRun { key, dir, spec });
            }
        }
    }
    Ok(out)
}

/// What to do with existing records (`evalctl run` flags).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// Default: skip `succeeded*`, run the rest.
    Resume,
    /// `--force`: run everything again.
    Force,
    /// `--retry-failed`: run only runs that ended in a failure state.
    RetryFailed,
}

/// The decision for one planned run.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Decision {
    /// Execute (new, failed, stale, or forced).
    Execute,
    /// Execution succeeded but there are no metrics yet (or the analysis
    /// failed): run the analysis only.
    Analyse,
    /// Leave it; the reason is shown by `--dry-run`.
    Skip(String),
}

/// The resume rule for one run given its existing record.
pub fn decide(existing: Option<&Result<RunRecord, StoreError>>, mode: Mode) -> Decision {
    let rec = match existing {
        None => {
            return match mode {
                Mode::RetryFailed => Decision::Skip("never run (not a failure)".into()),
                _ => Decision::Execute,
            }
        }
        // An unreadable record is re-planned.
        Some(Err(_)) => return Decision::Execute,
        Some(Ok(r)) => r,
    };
    if rec.state == RunState::Running {
        let live = rec.owner.as_ref().map_or(Liveness::Dead, |o| o.liveness());
        return match live {
            Liveness::Dead => Decision::Execute,
            Liveness::Alive => Decision::Skip("running in another evalctl on this host".into()),
            Liveness::Unknown => Decision::Skip(format!(
                "running on {}",
                rec.owner.as_ref().map_or("?", |o| o.host.as_str())
            )),
        };
    }
    match mode {
        Mode::Force => Decision::Execute,
        Mode::Resume | Mode::RetryFailed => {
            if rec.state.is_success() {
                if matches!(rec.state, RunState::Analysed) {
                    Decision::Skip(format!("already {}", rec.execution_state()))
                } else {
                    Decision::Analyse
                }
            } else if rec.state.is_failure() {
                Decision::Execute
            } else if mode == Mode::RetryFailed {
                Decision::Skip(format!("{} (not a failure)", rec.state))
            } else {
                Decision::Execute
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::manifest::algorithms::{Alignment, Limits};
    use crate::signals::ladder::SignalLadder;
    use crate::store::{Invocation, Owner};

    fn spec() -> RunSpec {
        RunSpec {
            algorithm: "a".into(),
            build_identity: "local:x".into(),
            params_hash: params_hash(&BTreeMap::new()),
            parameters: BTreeMap::new(),
            dataset: "d".into(),
            sequence: "s".into(),
            sequence_sha256: "abc".into(),
            trial: 0,
            sequence_dir: "/data/d/s".into(),
            sequence_duration_s: 3.0,
            invocation: Invocation::Local {
                command: vec!["/bin/true".into()],
                env: BTreeMap::new(),
            },
            timeout_s: 10.0,
            idle_s: None,
            ladder: SignalLadder::default(),
            limits: Limits::default(),
            alignment: Alignment::Sim3,
            analysis: Default::default(),
        }
    }

    #[test]
    fn key_depends_on_what_determines_output_only() {
        let a = spec();
        let k = run_key(&a);
        assert_eq!(k.len(), 16);
        let mut b = a.clone();
        b.timeout_s = 99.0;
        b.ladder.rungs.truncate(1);
        assert_eq!(run_key(&b), k, "limits are not in the key");
        for change in [
            |s: &mut RunSpec| s.trial = 1,
            |s: &mut RunSpec| s.build_identity = "local:y".into(),
            |s: &mut RunSpec| s.sequence_sha256 = "abd".into(),
            |s: &mut RunSpec| s.params_hash = "p".into(),
        ] {
            let mut c = a.clone();
            change(&mut c);
            assert_ne!(run_key(&c), k);
        }
    }

    #[test]
    fn a_sequence_before_its_fetch_has_a_key_only_with_a_known_checksum() {
        let m = AlgorithmsManifest::from_str_labeled(
            "algorithms:\n  a:\n    description: x\n    sensor: mono\n    executors: [local]\n    \
             local: {command: [/bin/true]}\n",
            "a.yaml",
        )
        .expect("manifest");
        let prep = Prepared {
            invocation: Invocation::Local {
                command: vec!["/bin/true".into()],
                env: BTreeMap::new(),
            },
            build_identity: "local:x".into(),
        };
        let prepared: BTreeMap<String, Prepared> = [("a".to_string(), prep)].into();
        let dir = Path::new("/data/d/s");
        let seqs = [
            SequenceInfo::pending("d", "s", dir, vec!["t".into()], None),
            SequenceInfo::pending("d", "s", dir, Vec::new(), Some("abc".into())),
            SequenceInfo {
                sha256: "abc".into(),
                duration_s: 3.0,
                ..SequenceInfo::pending("d", "s", dir, Vec::new(), None)
            },
        ];
        assert!(seqs[0].key_after_fetch() && !seqs[1].key_after_fetch());
        assert_eq!(seqs[0].tags, vec!["t".to_string()]);
        let runs = plan(&m, &["a".into()], &seqs, 1, &prepared, Path::new("/r")).expect("plan");
        assert_eq!(runs.len(), 3);
        assert_eq!(runs[0].key, AFTER_FETCH);
        // A checksum known before the fetch gives the key the fetched sequence will have.
        assert_eq!(runs[1].key.len(), 16);
        assert_eq!(runs[1].key, runs[2].key);
    }

    #[test]
    fn params_hash_ignores_key_order() {
        let a: BTreeMap<String, serde_json::Value> =
            serde_json::from_str(r#"{"x":1,"y":{"b":2,"a":[1,2]}}"#).unwrap();
        let b: BTreeMap<String, serde_json::Value> =
            serde_json::from_str(r#"{"y":{"a":[1,2],"b":2},"x":1}"#).unwrap();
        assert_eq!(params_hash(&a), params_hash(&b));
        let c: BTreeMap<String, serde_json::Value> =
            serde_json::from_str(r#"{"y":{"a":[2,1],"b":2},"x":1}"#).unwrap();
        assert_ne!(params_hash(&a), params_hash(&c));
    }

    #[test]
    fn time_span_of_rgb_list() {
        let t = "# header\n1.5 rgb/1.png\n\n2.0 rgb/2.png\n4.25 rgb/3.png\n";
        assert_eq!(list_time_span(t).unwrap(), Some((1.5, 4.25)));
        assert!(list_time_span("x rgb/1.png\n")
            .unwrap_err()
            .contains("line 1"));
    }

    #[test]
    fn resume_rules() {
        let mk = |state: RunState| {
            let mut r = RunRecord::planned("k".into(), spec(), "local");
            r.state = state;
            Some(Ok(r))
        };
        assert_eq!(decide(None, Mode::Resume), Decision::Execute);
        assert!(matches!(decide(None, Mode::RetryFailed), Decision::Skip(_)));
        assert!(matches!(
            decide(mk(RunState::Analysed).as_ref(), Mode::Resume),
            Decision::Skip(_)
        ));
        assert_eq!(
            decide(mk(RunState::Analysed).as_ref(), Mode::Force),
            Decision::Execute
        );
        assert_eq!(
            decide(mk(RunState::SucceededForcedStop).as_ref(), Mode::Resume),
            Decision::Analyse
        );
        assert_eq!(
            decide(mk(RunState::TimedOut).as_ref(), Mode::Resume),
            Decision::Execute
        );
        assert_eq!(
            decide(mk(RunState::Crashed).as_ref(), Mode::RetryFailed),
            Decision::Execute
        );
        assert!(matches!(
            decide(mk(RunState::Planned).as_ref(), Mode::RetryFailed),
            Decision::Skip(_)
        ));
        assert_eq!(
            decide(mk(RunState::Planned).as_ref(), Mode::Resume),
            Decision::Execute
        );
        // A running record owned by a dead process is stale; by us, live.
        let mut dead = Owner::current();
        dead.start_ticks += 1;
        let mut r = RunRecord::planned("k".into(), spec(), "local");
        r.state = RunState::Running;
        r.owner = Some(dead);
        assert_eq!(
            decide(Some(&Ok(r.clone())), Mode::Resume),
            Decision::Execute
        );
        r.owner = Some(Owner::current());
        assert!(matches!(
            decide(Some(&Ok(r)), Mode::Force),
            Decision::Skip(_)
        ));
    }

    /// (Moved from `algos`: it plans runs, and `plan` depends on `algos`.)
    #[test]
    fn the_vocabulary_digest_is_part_of_the_run_key_and_build_identity() {
        use crate::algos::vocabulary_binding;
        use crate::manifest::algorithms::AlgorithmsManifest;
        use sha2::{Digest, Sha256};
        use std::path::{Path, PathBuf};
        let d = tempfile::tempdir().expect("tempdir");
        let runner = d.path().join("runners/orb_slam3");
        std::fs::create_dir_all(&runner).expect("mkdir");
        std::fs::write(runner.join("run"), "#!/bin/sh\n").expect("runner");
        std::fs::write(runner.join("requirements.txt"), "numpy==2\n").expect("reqs");
        let (a, b) = (d.path().join("a.txt"), d.path().join("b.txt"));
        std::fs::write(&a, "10 6  0 0\na").expect("a");
        std::fs::write(&b, "10 6  0 0\nb").expect("b");
        let text = |voc: &Path| {
            format!(
                "algorithms:\n  orb:\n    description: x\n    sensor: mono\n    executors: [local]\n    \
                 local: {{command: [runners/orb_slam3/run]}}\n    parameters: {{vocabulary: {}}}\n  \
                 other:\n    description: y\n    sensor: mono\n    executors: [local]\n    \
                 local: {{command: [runners/orb_slam3/run]}}\n",
                voc.display()
            )
        };
        let seq = crate::plan::SequenceInfo {
            dataset: "d".into(),
            name: "s".into(),
            dir: d.path().join("s"),
            sha256: "seq".into(),
            duration_s: 1.0,
            tags: vec![],
        };
        let plan_with = |voc: &Path| {
            let m = AlgorithmsManifest::from_str_labeled(&text(voc), "a.yaml").expect("manifest");
            let algo = m.get("orb").expect("orb");
            use crate::exec::Executor;
            let prep = crate::exec::local::LocalExecutor::new()
                .prepare("orb", algo, d.path())
                .expect("prepare");
            let prepared = [("orb".to_string(), prep)].into_iter().collect();
            let runs = crate::plan::plan(
                &m,
                &["orb".to_string()],
                std::slice::from_ref(&seq),
                1,
                &prepared,
                d.path(),
            )
            .expect("plan");
            if let Invocation::Local { env, .. } = &runs[0].spec.invocation {
                assert_eq!(
                    env.get("EVALCTL_ORB_VOCAB").map(PathBuf::from),
                    Some(std::path::absolute(voc).expect("abs"))
                );
                assert_eq!(
                    env.get("EVALCTL_ORB_VOCAB_SHA256").cloned(),
                    crate::fetch::hash::sha256_file_memoized(voc).ok()
                );
            }
            (runs[0].key.clone(), runs[0].spec.build_identity.clone())
        };
        let (ka, ia) = plan_with(&a);
        let (kb, ib) = plan_with(&b);
        let sha_a = hex::encode(Sha256::digest(std::fs::read(&a).expect("a")));
        assert!(ia.ends_with(&format!("+vocabulary:sha256:{sha_a}")), "{ia}");
        assert!(
            ib.contains("+vocabulary:sha256:") && !ib.contains(&sha_a),
            "{ib}"
        );
        assert_ne!(ka, kb);
        // The same path with other bytes: another key (the parameter, hence
        // the path, is in the key too; the content is what this adds).
        std::fs::write(&a, "10 6  0 0\nchanged").expect("rewrite a");
        assert_ne!(plan_with(&a).0, ka);
        let (km, im) = plan_with(&d.path().join("absent.txt"));
        assert!(im.ends_with("+vocabulary:missing") && km != ka, "{im}");
        // A runner without a vocabulary keeps its plain identity.
        let m = AlgorithmsManifest::from_str_labeled(
            &text(&a).replace(
                "runners/orb_slam3/run]}\n    parameters",
                "/bin/true]}\n    parameters",
            ),
            "a.yaml",
        )
        .expect("manifest");
        let algo = m.get("orb").expect("orb");
        let inv = Invocation::Local {
            command: vec!["/bin/true".into()],
            env: Default::default(),
        };
        assert_eq!(vocabulary_binding(algo, &algo.parameters, &inv), None);
    }
}
