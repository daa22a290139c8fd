//! The results store: run directories, `run.json`, `analysis/metrics.json`.
//!
//! Layout (docs/design.md, "Results layout"):
//!
//! ```text
//! <results>/<dataset>/<sequence>/<algorithm>/<run-key>/
//!   run.json            RunRecord: spec, state, timings, exit, signals, peak memory, owner
//!   params.yaml         the algorithm's parameters, given to the runner
//!   poses.txt, keyframes.txt, timing.txt, extra/   written by the runner (docs/runner-api.md)
//!   stdout.log, stderr.log                         captured by the executor
//!   analysis/metrics.json, analysis/metrics.txt    written by the analysis hand-off
//! <results>/.evalctl.lock                          the results-root lock (see [`lock`])
//! ```
//!
//! `run.json` files are the source of truth: every index, status table or
//! report is rebuilt from them ([`scan`]). A record is rewritten atomically
//! ([`crate::fsutil::write_json_atomic`]) at every state change, so a reader —
//! `evalctl status`, a Slurm follower, a second machine on a shared filesystem —
//! never sees half a record. The record carries the full [`RunSpec`], so one
//! run can be executed from its directory alone (`evalctl exec-run <run dir>`,
//! what a Slurm array task calls).

pub mod lock;
pub mod resources;
pub mod scan;
pub mod tracking;

use std::collections::BTreeMap;
use std::fmt;
use std::path::{Path, PathBuf};

use chrono::{DateTime, Utc};
use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::manifest::algorithms::{Alignment, Engine, Limits};
use crate::signals::ladder::{SignalLadder, SignalSent};
pub use lock::{Liveness, Owner, ResultsLock};

/// File names inside a run directory.
pub const RUN_JSON: &str = "run.json";
pub const PARAMS_YAML: &str = "params.yaml";
pub const POSES_TXT: &str = "poses.txt";
pub const KEYFRAMES_TXT: &str = "keyframes.txt";
pub const TIMING_TXT: &str = "timing.txt";
pub const STDOUT_LOG: &str = "stdout.log";
pub const STDERR_LOG: &str = "stderr.log";
pub const EXTRA_DIR: &str = "extra";
pub const ANALYSIS_DIR: &str = "analysis";
pub const METRICS_JSON: &str = "metrics.json";
pub const METRICS_TXT: &str = "metrics.txt";

/// Version of the run.json schema written by this evalctl.
pub const RUN_SCHEMA: u32 = 1;

/// The directory of a run: `<results>/<dataset>/<sequence>/<algorithm>/<run-key>/`.
pub fn run_dir(
    results: &Path,
    dataset: &str,
    sequence: &str,
    algorithm: &str,
    key: &str,
) -> PathBuf {
    results
        .join(dataset)
        .join(sequence)
        .join(algorithm)
        .join(key)
}

/// The states of a run (docs/design.md, "Run states").
///
/// ```text
/// planned → running → succeeded | succeeded_forced_stop | failed | timed_out |
///                     oom_killed | crashed | interrupted
/// succeeded* → analysed | analysis_failed
/// unavailable      (its sequence could not be fetched; never started)
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RunState {
    /// Spec written, not started.
    Planned,
    /// A process/container is (or was, if stale) running it; see `owner`.
    Running,
    /// Exited 0 by itself and wrote `poses.txt`.
    Succeeded,
    /// Wrote `poses.txt`, stopped producing output and had to be stopped by the
    /// ladder (ORB-SLAM-style hang at shutdown). Counts as a success.
    SucceededForcedStop,
    /// Exited non-zero by itself, or exited 0 without `poses.txt`, or could not start.
    Failed,
    /// Stopped by the ladder on the wall-clock timeout or the idle watchdog
    /// without a settled `poses.txt`.
    TimedOut,
    /// Killed for exceeding its memory limit.
    OomKilled,
    /// Ended by a signal it did not get from the ladder (SIGSEGV, SIGABRT, …).
    Crashed,
    /// Stopped because evalctl was interrupted (Ctrl-C, SIGTERM, scancel).
    Interrupted,
    /// Succeeded and analysed: `analysis/metrics.json` exists.
    Analysed,
    /// Succeeded but the analysis failed (malformed poses, no overlap, …).
    AnalysisFailed,
    /// Its sequence could not be fetched (unreachable host, every mirror
    /// failed, refused archive): never started; `message` says why. The run
    /// key is a placeholder (the sequence's checksum is unknown): the next
    /// batch that has the sequence plans the real run and drops this record.
    Unavailable,
}

impl RunState {
    pub fn as_str(&self) -> &'static str {
        match self {
            RunState::Planned => "planned",
            RunState::Running => "running",
            RunState::Succeeded => "succeeded",
            RunState::SucceededForcedStop => "succeeded_forced_stop",
            RunState::Failed => "failed",
            RunState::TimedOut => "timed_out",
            RunState::OomKilled => "oom_killed",
            RunState::Crashed => "crashed",
            RunState::Interrupted => "interrupted",
            RunState::Analysed => "analysed",
            RunState::AnalysisFailed => "analysis_failed",
            RunState::Unavailable => "unavailable",
        }
    }

    /// The execution produced a usable output (`succeeded*` and the analysis
    /// states that follow it): resume never re-executes these.
    pub fn is_success(&self) -> bool {
        matches!(
            self,
            RunState::Succeeded
                | RunState::SucceededForcedStop
                | RunState::Analysed
                | RunState::AnalysisFailed
        )
    }

    /// The execution ended without a usable output (what `--retry-failed` re-runs).
    pub fn is_failure(&self) -> bool {
        matches!(
            self,
            RunState::Failed
                | RunState::TimedOut
                | RunState::OomKilled
                | RunState::Crashed
                | RunState::Interrupted
        )
    }

    /// No further transition will happen without a new invocation.
    pub fn is_final(&self) -> bool {
        !matches!(self, RunState::Planned | RunState::Running)
    }
}

impl fmt::Display for RunState {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// How the runner is invoked (resolved at planning time, so `exec-run` needs
/// no manifest).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "engine", rename_all = "snake_case")]
pub enum Invocation {
    /// Argument vector; the four runner arguments are appended.
    Local {
        command: Vec<String>,
        #[serde(default)]
        env: BTreeMap<String, String>,
    },
    /// Image and the runner path inside it.
    Docker {
        /// Image reference (tag or digest) the docker engine runs.
        image: String,
        runner: String,
        #[serde(default)]
        network: bool,
        #[serde(default)]
        env: BTreeMap<String, String>,
    },
}

impl Invocation {
    pub fn engine(&self) -> Engine {
        match self {
            Invocation::Local { .. } => Engine::Local,
            Invocation::Docker { .. } => Engine::Docker,
        }
    }
}

/// Everything that determines a run and everything needed to execute it.
/// The fields marked *key* enter the run key (`plan::RunKey`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunSpec {
    /// *key* — algorithm name (from algorithms.yaml).
    pub algorithm: String,
    /// *key* — identity of the algorithm build: the image digest for docker,
    /// a hash of the command and the runner file's bytes for local.
    pub build_identity: String,
    /// *key* — sha256 of the canonical JSON of `parameters`.
    pub params_hash: String,
    pub parameters: BTreeMap<String, serde_json::Value>,
    pub dataset: String,
    pub sequence: String,
    /// *key* — checksum of the sequence (sequence.json `sha256`, else a hash of
    /// its text files, see `plan::sequence_checksum`).
    pub sequence_sha256: String,
    /// *key* — trial index, 0-based.
    pub trial: u32,
    /// Absolute path of the canonical sequence directory.
    pub sequence_dir: PathBuf,
    /// Seconds between the first and last frame of rgb.txt.
    pub sequence_duration_s: f64,
    pub invocation: Invocation,
    /// Wall-clock limit in seconds (timeout policy applied to the duration).
    pub timeout_s: f64,
    /// Idle watchdog in seconds, if any.
    pub idle_s: Option<f64>,
    pub ladder: SignalLadder,
    pub limits: Limits,
    /// Registration for the analysis.
    pub alignment: Alignment,
    /// Analysis options of the algorithm (algorithms.yaml `analysis:`).
    #[serde(
        default,
        skip_serializing_if = "crate::manifest::algorithms::AnalysisOptions::is_default"
    )]
    pub analysis: crate::manifest::algorithms::AnalysisOptions,
}

/// Start/end times of a run.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Timings {
    pub planned_at: Option<DateTime<Utc>>,
    pub started_at: Option<DateTime<Utc>>,
    pub ended_at: Option<DateTime<Utc>>,
    /// Wall-clock seconds of the runner (start to end of the process/container).
    pub duration_s: Option<f64>,
    /// When the ladder started (timeout, watchdog or interruption).
    pub stop_requested_at: Option<DateTime<Utc>>,
    pub analysed_at: Option<DateTime<Utc>>,
}

/// How the runner's process ended.
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct ExitStatus {
    /// Exit code when it exited by itself.
    pub code: Option<i32>,
    /// Signal number when a signal ended it.
    pub signal: Option<i32>,
    /// Signal name, e.g. "SIGKILL".
    pub signal_name: Option<String>,
}

/// Why a run was stopped through the ladder.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StopReason {
    /// Wall-clock limit (`timeout_s`) reached.
    Timeout,
    /// No output growth for `idle_s`.
    IdleWatchdog,
    /// evalctl was interrupted (or the run was cancelled).
    Cancelled,
    /// Memory above the limit (local engine: the kernel's OOM kill in the run's
    /// cgroup, or evalctl's RSS samples above the limit; the whole run is then
    /// killed with SIGKILL at once).
    MemoryLimit,
}

/// How a local run's processes were held together (run.json `containment`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Containment {
    /// A cgroup v1 per run (memory, pids, freezer): limits enforced by the kernel.
    #[serde(rename = "cgroup-v1")]
    CgroupV1,
    /// A cgroup v2 per run: limits enforced by the kernel.
    #[serde(rename = "cgroup-v2")]
    CgroupV2,
    /// No cgroup: evalctl and the runner are child subreapers and evalctl
    /// tracks the run's tree in /proc (memory limit sampled by evalctl).
    #[serde(rename = "subreaper")]
    Subreaper,
}

impl Containment {
    pub fn as_str(&self) -> &'static str {
        match self {
            Containment::CgroupV1 => "cgroup-v1",
            Containment::CgroupV2 => "cgroup-v2",
            Containment::Subreaper => "subreaper",
        }
    }
}

impl fmt::Display for Containment {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// The record of one run: `run.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunRecord {
    pub schema: u32,
    pub run_key: String,
    pub spec: RunSpec,
    pub state: RunState,
    /// The state execution ended in, kept when the analysis moves `state` on
    /// to `analysed` / `analysis_failed` (so `succeeded_forced_stop` is not lost).
    #[serde(default)]
    pub execution_state: Option<RunState>,
    /// How the run was dispatched: "local", "docker" or "slurm".
    pub executor: String,
    /// How many times execution was started for this key (resume adds one).
    #[serde(default)]
    pub attempt: u32,
    /// The evalctl process that owns the run while it is `running`: used to
    /// detect stale records left by a killed evalctl.
    #[serde(default)]
    pub owner: Option<Owner>,
    /// Pid of the runner's process group leader (local engine).
    #[serde(default)]
    pub runner_pid: Option<u32>,
    #[serde(default)]
    pub timings: Timings,
    #[serde(default)]
    pub exit: Option<ExitStatus>,
    #[serde(default)]
    pub stop_reason: Option<StopReason>,
    #[serde(default)]
    pub signals_sent: Vec<SignalSent>,
    /// Peak resident memory of the run in bytes, when measured.
    #[serde(default)]
    pub peak_memory_bytes: Option<u64>,
    #[serde(default)]
    pub oom_killed: bool,
    /// How the run's processes were contained (local engine; absent in
    /// records written before this field, and for docker/slurm runs).
    #[serde(default)]
    pub containment: Option<Containment>,
    /// A human explanation of the final state, one sentence ("the runner exited
    /// with code 3", …).
    #[serde(default)]
    pub message: Option<String>,
    /// Why the analysis failed, when `state` is `analysis_failed`.
    #[serde(default)]
    pub analysis_error: Option<String>,
    /// Engine-specific facts (container id, Slurm job/array id, node, …).
    #[serde(default)]
    pub details: BTreeMap<String, serde_json::Value>,
    /// How far the algorithm tracked, as its runner reported it
    /// (`extra/tracking.json`, [`tracking`]); absent when it wrote none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tracking: Option<tracking::TrackingReport>,
    /// What the run cost: CPU, memory, latency, real-time factor
    /// ([`resources::Resources`]); absent in records written before it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub resources: Option<resources::Resources>,
    /// Where and with what the run was made ([`resources::Provenance`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub provenance: Option<resources::Provenance>,
}

impl RunRecord {
    /// A fresh `planned` record.
    pub fn planned(run_key: String, spec: RunSpec, executor: &str) -> Self {
        RunRecord {
            schema: RUN_SCHEMA,
            run_key,
            spec,
            state: RunState::Planned,
            execution_state: None,
            executor: executor.to_string(),
            attempt: 0,
            owner: None,
            runner_pid: None,
            timings: Timings {
                planned_at: Some(Utc::now()),
                ..Timings::default()
            },
            exit: None,
            stop_reason: None,
            signals_sent: Vec::new(),
            peak_memory_bytes: None,
            oom_killed: false,
            containment: None,
            message: None,
            analysis_error: None,
            details: BTreeMap::new(),
            tracking: None,
            resources: None,
            provenance: None,
        }
    }

    /// Forget the results of a previous attempt (before re-running the key).
    pub fn reset_for_attempt(&mut self, executor: &str) {
        self.state = RunState::Planned;
        self.execution_state = None;
        self.executor = executor.to_string();
        self.owner = None;
        self.runner_pid = None;
        self.timings = Timings {
            planned_at: Some(Utc::now()),
            ..Timings::default()
        };
        self.exit = None;
        self.stop_reason = None;
        self.signals_sent.clear();
        self.peak_memory_bytes = None;
        self.oom_killed = false;
        self.containment = None;
        self.message = None;
        self.analysis_error = None;
        self.details.clear();
        self.tracking = None;
        self.resources = None;
        self.provenance = None;
    }

    /// The run's execution state (the state before analysis).
    pub fn execution_state(&self) -> RunState {
        self.execution_state.unwrap_or(self.state)
    }

    /// Write `run.json` into `run_dir` atomically.
    pub fn save(&self, run_dir: &Path) -> Result<(), StoreError> {
        let path = run_dir.join(RUN_JSON);
        crate::fsutil::write_json_atomic(&path, self)
            .map_err(|source| StoreError::Write { path, source })
    }

    /// Write `run.json` atomically but leave durability to a later
    /// [`crate::fsutil::sync_filesystem`] (planning many runs at once). A
    /// record torn by a power loss before that sync reads as an error, and a
    /// run whose record is unreadable is planned again.
    pub fn save_deferred(&self, run_dir: &Path) -> Result<(), StoreError> {
        let path = run_dir.join(RUN_JSON);
        let mut bytes = serde_json::to_vec_pretty(self).map_err(|e| StoreError::Write {
            path: path.clone(),
            source: std::io::Error::other(e),
        })?;
        bytes.push(b'\n');
        crate::fsutil::write_atomic_deferred(&path, &bytes)
            .map_err(|source| StoreError::Write { path, source })
    }

    /// Read `run.json` from `run_dir`.
    pub fn load(run_dir: &Path) -> Result<Self, StoreError> {
        let path = run_dir.join(RUN_JSON);
        let bytes = std::fs::read(&path).map_err(|source| StoreError::Read {
            path: path.clone(),
            source,
        })?;
        serde_json::from_slice(&bytes).map_err(|e| StoreError::Parse {
            path,
            message: e.to_string(),
        })
    }
}

/// Errors of the results store.
#[derive(Debug, Error)]
pub enum StoreError {
    #[error("cannot read {path}: {source}")]
    Read {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("cannot write {path}: {source}")]
    Write {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("{path}: not a valid record: {message} (delete the run directory to re-plan it)")]
    Parse { path: PathBuf, message: String },
}

/// Summary statistics of an error series (metres), as in metrics.json `ate`/`rpe`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ErrorStats {
    pub n: usize,
    pub rmse: f64,
    pub mean: f64,
    pub median: f64,
    pub std: f64,
    pub min: f64,
    pub max: f64,
    pub sse: f64,
}

/// The registration found by the analysis: `p_gt ≈ scale · R · p_est + t`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Registration {
    /// 3×3 rotation, row-major.
    pub rotation: [f64; 9],
    pub translation: [f64; 3],
    pub scale: f64,
}

/// `analysis/metrics.json`: flat, snake_case (every field: docs/design.md "metrics.json").
///
/// Metrics the analysis could not compute yet are left out of the file
/// (`None`). `m6` is special: absent = not computed, `null` = computed but the
/// estimate never converged (no d ≤ u1). `m1`, `m2_*` are fractions in [0, 1].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Metrics {
    pub algorithm: String,
    pub dataset: String,
    pub sequence: String,
    pub trial: u32,
    pub run_key: String,
    /// "sim3", "se3", "none".
    pub alignment: String,
    /// Quality thresholds in metres (thesis defaults 0.01 and 0.10).
    pub u1: f64,
    pub u2: f64,
    /// Poses in groundtruth.txt.
    pub n_groundtruth: usize,
    /// Poses in poses.txt.
    pub n_estimate: usize,
    /// Estimate poses matched with a ground-truth pose (the ATE's pairs).
    pub n_matched: usize,
    /// What the thesis metrics' `m` and `n` counted (M1 = n / m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub counted: Option<ThesisCounts>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub m1: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub m2_u1: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub m2_u2: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub m3: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub m3_star: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub m4: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub m5: Option<f64>,
    /// Outer `None`: not computed (absent); `Some(None)`: never converged (`null`).
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        with = "present_nullable"
    )]
    pub m6: Option<Option<f64>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ate: Option<ErrorStats>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rpe: Option<ErrorStats>,
    /// Path length of the ground truth (metres).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub path_length: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub registration: Option<Registration>,
    /// The time offset used (`analysis: {offset: …}`; absent: 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub offset: Option<posetools::offset::OffsetReport>,
    /// The keyframe trajectory's evaluation, when the runner wrote keyframes.txt.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub keyframes: Option<KeyframeMetrics>,
}

/// metrics.json `keyframes`: keyframes.txt evaluated like poses.txt (same
/// association and offset), aligned on its own — the keyframe ATE the
/// ORB-SLAM papers report.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct KeyframeMetrics {
    /// Keyframes in keyframes.txt.
    pub n: usize,
    /// Keyframes matched with the ground truth.
    pub n_matched: usize,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ate: Option<ErrorStats>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub registration: Option<Registration>,
    /// Why it could not be evaluated (the run's analysis still stands).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
}

/// `m` and `n` of M1 = n / m and M3 = (1/m) Σ f(d_i), and what they counted.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ThesisCounts {
    /// The samples the algorithm could have tracked.
    pub m: usize,
    /// Those samples that have an estimate pose (each at most once), so n ≤ m.
    pub n: usize,
    /// What m counts: `frames` (rgb.txt frames inside the ground truth's time
    /// span) or `ground_truth` (its samples).
    pub reference: String,
    /// The pairing tolerance |Δt| (seconds).
    pub tolerance: f64,
    /// The same in words.
    pub description: String,
}

impl Metrics {
    /// Read `analysis/metrics.json` of a run directory.
    pub fn load(run_dir: &Path) -> Result<Self, StoreError> {
        let path = run_dir.join(ANALYSIS_DIR).join(METRICS_JSON);
        let bytes = std::fs::read(&path).map_err(|source| StoreError::Read {
            path: path.clone(),
            source,
        })?;
        serde_json::from_slice(&bytes).map_err(|e| StoreError::Parse {
            path,
            message: e.to_string(),
        })
    }
}

/// `Option<Option<T>>` where a present `null` is `Some(None)`.
mod present_nullable {
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    pub fn serialize<S: Serializer, T: Serialize>(
        v: &Option<Option<T>>,
        s: S,
    ) -> Result<S::Ok, S::Error> {
        match v {
            Some(inner) => inner.serialize(s),
            None => s.serialize_none(),
        }
    }

    pub fn deserialize<'de, D: Deserializer<'de>, T: Deserialize<'de>>(
        d: D,
    ) -> Result<Option<Option<T>>, D::Error> {
        Ok(Some(Option::<T>::deserialize(d)?))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn state_names_match_design() {
        let all = [
            RunState::Planned,
            RunState::Running,
            RunState::Succeeded,
            RunState::SucceededForcedStop,
            RunState::Failed,
            RunState::TimedOut,
            RunState::OomKilled,
            RunState::Crashed,
            RunState::Interrupted,
            RunState::Analysed,
            RunState::AnalysisFailed,
            RunState::Unavailable,
        ];
        for s in all {
            let j = serde_json::to_string(&s).expect("ser");
            assert_eq!(j, format!("\"{}\"", s.as_str()));
        }
        assert!(RunState::SucceededForcedStop.is_success());
        assert!(RunState::Interrupted.is_failure());
        assert!(!RunState::Running.is_final());
    }

    #[test]
    fn metrics_m6_absent_vs_null() {
        let mut m = Metrics {
            algorithm: "a".into(),
            dataset: "d".into(),
            sequence: "s".into(),
            trial: 0,
            run_key: "k".into(),
            alignment: "sim3".into(),
            u1: 0.01,
            u2: 0.1,
            n_groundtruth: 10,
            n_estimate: 9,
            n_matched: 9,
            counted: None,
            m1: Some(0.9),
            m2_u1: None,
            m2_u2: None,
            m3: None,
            m3_star: None,
            m4: None,
            m5: None,
            m6: None,
            ate: None,
            rpe: None,
            path_length: None,
            registration: None,
            offset: None,
            keyframes: None,
        };
        let j = serde_json::to_value(&m).expect("ser");
        assert!(j.get("m6").is_none());
        assert_eq!(j["m1"], serde_json::json!(0.9));
        m.m6 = Some(None);
        let j = serde_json::to_value(&m).expect("ser");
        assert!(j.get("m6").expect("present").is_null());
        let back: Metrics = serde_json::from_value(j).expect("de");
        assert_eq!(back.m6, Some(None));
        let absent: Metrics =
            serde_json::from_value(serde_json::to_value(Metrics { m6: None, ..m }).expect("ser"))
                .expect("de");
        assert_eq!(absent.m6, None);
    }
}
