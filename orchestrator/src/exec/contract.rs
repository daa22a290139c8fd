//! The contract every engine implements ([`Executor`]: prepare an algorithm,
//! execute one run, blocking) and the values that cross it: what a run is
//! given ([`RunJob`]: its spec, folder, runner paths, [`StopPolicy`],
//! [`CancelToken`], start callback) and what it returns ([`RunOutcome`], or
//! an [`ExecError`] when the runner could not be started or followed). See
//! the `exec` module documentation for the rules.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Duration;

use chrono::{DateTime, Utc};
use thiserror::Error;

use super::provenance::EngineImage;
use super::sample::{self, Measured};
use crate::manifest::algorithms::{Algorithm, Engine};
use crate::signals::interrupted;
use crate::signals::ladder::{SignalLadder, SignalSent};
use crate::store::{self, ExitStatus, Invocation, RunSpec, StopReason};

/// A runner could not be started or followed (not a run outcome).
#[derive(Debug, Error)]
pub enum ExecError {
    #[error("cannot start the runner: {0}")]
    Start(String),
    #[error("{0}")]
    Engine(String),
    /// The image's build context lacks a host file (`file`) evalctl may
    /// make; `evalctl run` makes the ORB vocabulary and prepares again.
    #[error("cannot start the runner: {message}")]
    MissingHostFile {
        file: std::path::PathBuf,
        message: String,
    },
}

/// What [`Executor::prepare`] resolves for an algorithm.
#[derive(Debug, Clone, PartialEq)]
pub struct Prepared {
    pub invocation: Invocation,
    /// Enters the run key: image digest (docker), hash of command + runner
    /// file bytes (local).
    pub build_identity: String,
}

/// The contract every engine implements. See the module documentation.
pub trait Executor: Send + Sync {
    /// Which engine this is.
    fn engine(&self) -> Engine;

    /// Resolve `algo`'s invocation (relative paths against `manifest_dir`) and
    /// compute its build identity. Called once per algorithm per `evalctl run`,
    /// before any run starts (docker may build the image here).
    fn prepare(
        &self,
        name: &str,
        algo: &Algorithm,
        manifest_dir: &Path,
    ) -> Result<Prepared, ExecError>;

    /// Run one job to its end (blocking). Must: start the runner with the
    /// runner API arguments, send stdout/stderr to `stdout.log`/`stderr.log`
    /// in `job.run_dir`, call `job.on_start` once, follow it with
    /// `supervise` (or the same rules), leave nothing running.
    fn execute(&self, job: &RunJob<'_>) -> Result<RunOutcome, ExecError>;
}

/// Host paths handed to the runner (docker maps them to `/data/sequence`,
/// `/data/output`).
#[derive(Debug, Clone, PartialEq)]
pub struct RunnerPaths {
    pub sequence_dir: PathBuf,
    pub calibration: PathBuf,
    /// The run directory: the runner writes poses.txt here.
    pub output_dir: PathBuf,
    pub params: PathBuf,
}

impl RunnerPaths {
    pub fn for_run(spec: &RunSpec, run_dir: &Path) -> Self {
        RunnerPaths {
            sequence_dir: spec.sequence_dir.clone(),
            calibration: spec.sequence_dir.join("calibration.yaml"),
            output_dir: run_dir.to_path_buf(),
            params: run_dir.join(store::PARAMS_YAML),
        }
    }
}

/// When to stop a run, and how.
#[derive(Debug, Clone, PartialEq)]
pub struct StopPolicy {
    pub timeout: Duration,
    pub idle: Option<Duration>,
    pub ladder: SignalLadder,
    /// Bytes of memory (local: by the run's cgroup, else by `supervise` from
    /// RSS samples; docker: by the container's cgroup).
    pub memory_limit: Option<u64>,
    /// The period of the CPU/memory time series (`None`: no series; the
    /// final totals are measured either way).
    pub sample_period: Option<Duration>,
}

impl StopPolicy {
    pub fn for_spec(spec: &RunSpec) -> Self {
        StopPolicy {
            timeout: Duration::from_secs_f64(spec.timeout_s.max(0.0)),
            idle: spec.idle_s.map(|s| Duration::from_secs_f64(s.max(0.0))),
            ladder: spec.ladder.clone(),
            memory_limit: spec.limits.memory.map(|m| m.0),
            sample_period: Some(sample::PERIOD),
        }
    }
}

/// Facts an engine reports once the runner is running (written to run.json).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct StartInfo {
    /// Process group leader (local).
    pub runner_pid: Option<u32>,
    /// Engine facts: `container_id`, …
    pub details: BTreeMap<String, serde_json::Value>,
}

/// One run to execute.
pub struct RunJob<'a> {
    pub run_key: &'a str,
    pub spec: &'a RunSpec,
    pub run_dir: &'a Path,
    pub paths: RunnerPaths,
    pub policy: StopPolicy,
    pub cancel: &'a CancelToken,
    /// Call once the runner is running.
    pub on_start: &'a (dyn Fn(StartInfo) + Sync),
}

/// How a run ended, as the engine saw it. `classify` maps it to a state.
#[derive(Debug, Clone, PartialEq)]
pub struct RunOutcome {
    /// `None` when the run could not be confirmed ended (ladder exhausted).
    pub exit: Option<ExitStatus>,
    pub stop_reason: Option<StopReason>,
    pub signals_sent: Vec<SignalSent>,
    pub started_at: DateTime<Utc>,
    pub ended_at: DateTime<Utc>,
    pub duration_s: f64,
    pub stop_requested_at: Option<DateTime<Utc>>,
    pub peak_memory_bytes: Option<u64>,
    /// The engine knows the run was OOM-killed (docker state, local memory limit).
    pub oom_killed: bool,
    /// Seconds poses.txt had not changed when the ladder began (`None`: no
    /// poses.txt then, or no ladder).
    pub poses_idle_at_stop_s: Option<f64>,
    /// How the run's processes were contained (local engine; `None` elsewhere).
    pub containment: Option<store::Containment>,
    /// CPU times and the time series of the whole run.
    pub measured: Measured,
    /// The image the run executed in (docker), as the engine reports it.
    pub image: Option<EngineImage>,
    pub details: BTreeMap<String, serde_json::Value>,
}

/// Cancellation shared by all runs of a batch; also set by the interrupt handler.
#[derive(Debug, Clone, Default)]
pub struct CancelToken(Arc<AtomicBool>);

impl CancelToken {
    pub fn new() -> Self {
        Self::default()
    }
    pub fn cancel(&self) {
        self.0.store(true, Ordering::SeqCst);
    }
    pub fn is_cancelled(&self) -> bool {
        self.0.load(Ordering::SeqCst) || interrupted()
    }
}
