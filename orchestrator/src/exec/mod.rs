//! Executors: the engines that run a runner (docs/design.md, "Executors").
//!
//! ## The contract
//!
//! An [`Executor`] runs **one run at a time, blocking**, on a worker thread;
//! `--jobs J` runs J worker threads ([`run_pool`]). Blocking was chosen over an
//! async trait because the engines are heterogeneous: `local` waits on a
//! process (`waitid`/`wait4`, no async API), `docker` talks to dockerd with
//! bollard — it keeps one tokio runtime and calls `handle.block_on(…)` inside
//! `execute` (worker threads are not runtime threads, so this is allowed) —
//! and `slurm` is not a per-run engine at all: it dispatches a whole batch
//! ([`slurm::run_batch`]) to nodes where `evalctl exec-run <run dir>` runs each
//! run with `local` or `docker` again.
//!
//! An executor:
//! 1. [`Executor::prepare`]s an algorithm at planning time: resolves the
//!    manifest's invocation into a concrete [`Invocation`] (absolute command,
//!    image reference/digest) and its **build identity**, which enters the run key;
//! 2. [`Executor::execute`]s a [`RunJob`]: starts the runner with the four
//!    runner arguments (`<sequence_dir> <calibration.yaml> <output_dir>
//!    <params.yaml>`), stdout/stderr into `stdout.log`/`stderr.log` of the run
//!    directory, calls `job.on_start` once it is running, follows it with
//!    [`supervise`] (timeout, idle watchdog, cancellation, memory) which climbs
//!    the [`ladder::SignalLadder`], and returns a [`RunOutcome`].
//!
//! It never decides the run's state: [`classify`] turns an outcome into a
//! [`RunState`] the same way for every engine, and [`execute_run`] owns the
//! record's life cycle (planned → running → final, run.json saved atomically
//! at each step, then the analysis hand-off in [`crate::evaluate`]).
//!
//! A runner that cannot be started at all (missing file, engine error) is an
//! [`ExecError`] and becomes state `failed` with the message — never an evalctl
//! error. Exit codes, signals and OOM are outcomes, never errors.

pub mod contain;
#[cfg(feature = "docker")]
pub mod docker;
pub mod local;
pub mod progress;
pub mod provenance;
pub mod sample;
pub mod slurm;

use std::collections::{BTreeMap, VecDeque};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use chrono::{DateTime, Utc};
use nix::sys::signal::Signal;
use thiserror::Error;

use crate::manifest::algorithms::{Algorithm, Engine};
use crate::store::{self, ExitStatus, Invocation, Owner, RunRecord, RunSpec, RunState, StopReason};
use ladder::{LadderTarget, SignalLadder, SignalSent};
pub use progress::Progress;
// Interrupt handling and the signal ladder live in `crate::signals`; re-exported
// here for the callers that name them through `exec`.
pub use crate::signals::ladder;
pub use crate::signals::{
    install_interrupt_handler, interrupted, restore_default_signals, Interrupted,
};

/// How `evalctl run` dispatches runs (`--executor`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ExecutorKind {
    /// On this machine, each algorithm on the engine it prefers: the first of
    /// its `executors` (local process groups or Docker containers).
    Auto,
    /// Process groups on this machine.
    Local,
    /// Containers through the Docker Engine API.
    Docker,
    /// `sbatch --array` on a Slurm cluster; each task runs `evalctl exec-run`.
    Slurm,
}

impl ExecutorKind {
    pub fn as_str(&self) -> &'static str {
        match self {
            ExecutorKind::Auto => "auto",
            ExecutorKind::Local => "local",
            ExecutorKind::Docker => "docker",
            ExecutorKind::Slurm => "slurm",
        }
    }

    /// The engine that runs the process for `algo`: local/docker themselves;
    /// on Slurm nodes, the first engine the algorithm lists.
    pub fn engine_for(&self, algo: &Algorithm) -> Engine {
        match self {
            ExecutorKind::Local => Engine::Local,
            ExecutorKind::Docker => Engine::Docker,
            ExecutorKind::Auto | ExecutorKind::Slurm => {
                algo.executors.first().copied().unwrap_or(Engine::Local)
            }
        }
    }
}

/// Build the per-run engine.
pub fn engine(engine: Engine) -> anyhow::Result<Box<dyn Executor>> {
    match engine {
        Engine::Local => Ok(Box::new(local::LocalExecutor::new())),
        #[cfg(feature = "docker")]
        Engine::Docker => docker::executor(),
        #[cfg(not(feature = "docker"))]
        Engine::Docker => Err(anyhow::anyhow!(
            "the docker executor needs the Docker engine client, and this evalctl was built \
             without the `docker` feature (the demo's `--no-default-features` build): rebuild \
             with `cargo build --release -p evalctl`, or run with `--executor local`"
        )),
    }
}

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
    /// [`supervise`] (or the same rules), leave nothing running.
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
    /// Bytes of memory (local: by the run's cgroup, else by [`supervise`] from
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

/// How a run ended, as the engine saw it. [`classify`] maps it to a state.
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
    pub measured: sample::Measured,
    /// The image the run executed in (docker), as the engine reports it.
    pub image: Option<provenance::EngineImage>,
    pub details: BTreeMap<String, serde_json::Value>,
}

// ---------------------------------------------------------------------------
// Cancellation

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

// ---------------------------------------------------------------------------
// Supervision: the loop every engine uses to follow a run.

/// A running run as [`supervise`] sees it.
pub trait Supervised: LadderTarget {
    /// Wait up to `timeout` for the run to end; `Some(status)` once it ended.
    fn poll_exit(&mut self, timeout: Duration) -> Option<ExitStatus>;
    /// Current resident memory of the whole run in bytes, when measurable.
    fn memory_bytes(&mut self) -> Option<u64> {
        None
    }
    /// True once the engine's own memory limit struck (local: the kernel's
    /// OOM killer in the run's cgroup): the run is then stopped at once.
    fn memory_limit_hit(&mut self) -> bool {
        false
    }
    /// Cumulative CPU seconds and current memory of the whole run, for the
    /// time series ([`sample::Series`]).
    fn usage(&mut self) -> sample::Usage {
        sample::Usage {
            cpu_s: None,
            memory_bytes: self.memory_bytes(),
        }
    }
}

/// The files whose growth means "the runner is alive" for the idle watchdog.
pub const WATCHED_OUTPUTS: [&str; 5] = [
    store::POSES_TXT,
    store::KEYFRAMES_TXT,
    store::TIMING_TXT,
    store::STDOUT_LOG,
    store::STDERR_LOG,
];

/// Watches the run directory's outputs for growth (size or mtime change).
#[derive(Debug)]
pub struct OutputWatch {
    dir: PathBuf,
    last: Vec<Option<(u64, std::time::SystemTime)>>,
    last_growth: Instant,
    poses_changed: Option<Instant>,
}

impl OutputWatch {
    pub fn new(run_dir: &Path) -> Self {
        let mut w = OutputWatch {
            dir: run_dir.to_path_buf(),
            last: vec![None; WATCHED_OUTPUTS.len()],
            last_growth: Instant::now(),
            poses_changed: None,
        };
        w.check();
        w.last_growth = Instant::now();
        w
    }

    /// Stat the outputs; record growth.
    pub fn check(&mut self) {
        let now = Instant::now();
        for (i, name) in WATCHED_OUTPUTS.iter().enumerate() {
            let cur = std::fs::metadata(self.dir.join(name))
                .ok()
                .map(|m| (m.len(), m.modified().unwrap_or(std::time::UNIX_EPOCH)));
            if cur != self.last[i] {
                if cur.is_some() {
                    self.last_growth = now;
                    if i == 0 {
                        self.poses_changed = Some(now);
                    }
                }
                self.last[i] = cur;
            }
        }
    }

    /// Time since any output last grew.
    pub fn idle(&self) -> Duration {
        self.last_growth.elapsed()
    }

    /// Time since poses.txt last changed (`None`: it does not exist).
    pub fn poses_idle(&self) -> Option<Duration> {
        self.last[0].map(|_| self.poses_changed.map(|t| t.elapsed()).unwrap_or_default())
    }
}

/// What [`supervise`] observed.
#[derive(Debug, Clone, PartialEq)]
pub struct Supervision {
    pub exit: Option<ExitStatus>,
    pub stop_reason: Option<StopReason>,
    pub signals_sent: Vec<SignalSent>,
    pub stop_requested_at: Option<DateTime<Utc>>,
    /// Highest memory sample.
    pub peak_memory_bytes: Option<u64>,
    pub poses_idle_at_stop_s: Option<f64>,
    /// The CPU/memory time series (when `policy.sample_period` asks for one).
    pub series: Option<sample::Series>,
}

/// Memory is sampled this often (a /proc scan costs ~1 ms).
const MEMORY_SAMPLE: Duration = Duration::from_millis(100);
/// Outputs are stat'ed this often for the idle watchdog.
const WATCH_SAMPLE: Duration = Duration::from_millis(100);
/// The longest poll tick; ticks start at 1 ms and double, so a short runner's
/// end is seen within a few ms (per-run overhead) without busy-waiting.
const MAX_TICK: Duration = Duration::from_millis(25);

/// Follow a started run until it ends; on timeout, idle watchdog or
/// cancellation climb `policy.ladder`; above the memory limit send SIGKILL at
/// once (what the kernel's OOM killer does — no grace for a process that is
/// eating the machine).
pub fn supervise(
    target: &mut dyn Supervised,
    policy: &StopPolicy,
    watch: &mut OutputWatch,
    cancel: &CancelToken,
) -> Supervision {
    let start = Instant::now();
    let mut tick = Duration::from_millis(1);
    let mut next_mem = start;
    let mut next_watch = start + WATCH_SAMPLE;
    let mut peak: Option<u64> = None;
    let mut series = policy.sample_period.map(|p| sample::Series::new(start, p));
    let sample = |target: &mut dyn Supervised, peak: &mut Option<u64>| {
        if let Some(m) = target.memory_bytes() {
            *peak = Some(peak.map_or(m, |p| p.max(m)));
            Some(m)
        } else {
            None
        }
    };
    loop {
        if let Some(s) = series.as_mut() {
            if s.due(Instant::now()) {
                s.take(|| target.usage());
                if let Some(m) = s.rows().last().and_then(|r| r.memory_bytes) {
                    peak = Some(peak.map_or(m, |p| p.max(m)));
                }
            }
        }
        if let Some(exit) = target.poll_exit(tick) {
            return Supervision {
                exit: Some(exit),
                stop_reason: None,
                signals_sent: Vec::new(),
                stop_requested_at: None,
                peak_memory_bytes: peak,
                poses_idle_at_stop_s: None,
                series,
            };
        }
        tick = (tick * 2).min(MAX_TICK);
        let now = Instant::now();
        let mut reason = None;
        if now >= next_mem {
            next_mem = now + MEMORY_SAMPLE;
            if let (Some(m), Some(limit)) = (sample(target, &mut peak), policy.memory_limit) {
                if m > limit {
                    reason = Some(StopReason::MemoryLimit);
                }
            }
            if target.memory_limit_hit() {
                reason = Some(StopReason::MemoryLimit);
            }
        }
        if now >= next_watch {
            next_watch = now + WATCH_SAMPLE;
            watch.check();
        }
        if reason.is_none() {
            if cancel.is_cancelled() {
                reason = Some(StopReason::Cancelled);
            } else if now.duration_since(start) >= policy.timeout {
                reason = Some(StopReason::Timeout);
            } else if policy.idle.is_some_and(|idle| watch.idle() >= idle) {
                reason = Some(StopReason::IdleWatchdog);
            }
        }
        let Some(reason) = reason else { continue };
        watch.check();
        let poses_idle = watch.poses_idle().map(|d| d.as_secs_f64());
        let stop_requested_at = Some(Utc::now());
        let climb = if reason == StopReason::MemoryLimit {
            let kill_only = SignalLadder {
                rungs: vec![ladder::Rung {
                    signal: ladder::SignalName(Signal::SIGKILL),
                    grace: policy.ladder.rungs.last().map_or(2.0, |r| r.grace.max(1.0)),
                }],
            };
            kill_only.climb(target)
        } else {
            policy.ladder.climb(target)
        };
        let exit = target.poll_exit(Duration::ZERO);
        return Supervision {
            exit,
            stop_reason: Some(reason),
            signals_sent: climb.sent,
            stop_requested_at,
            peak_memory_bytes: peak,
            poses_idle_at_stop_s: poses_idle,
            series,
        };
    }
}

// ---------------------------------------------------------------------------
// Classification: one mapping from outcomes to states for every engine.

/// A timeout counts as `succeeded_forced_stop` (not `timed_out`) when
/// poses.txt existed, was non-empty and had not changed for at least this long
/// when the ladder began: the runner had finished writing and was hanging.
pub const FORCED_STOP_SETTLE_S: f64 = 1.0;

fn poses_nonempty(run_dir: &Path) -> bool {
    std::fs::metadata(run_dir.join(store::POSES_TXT)).is_ok_and(|m| m.len() > 0)
}

/// The run state of an outcome, with a human explanation.
///
/// - stopped because evalctl was interrupted → `interrupted`
/// - the engine saw an OOM kill, or the local memory limit → `oom_killed`
/// - stopped by the timeout or the idle watchdog: `succeeded_forced_stop` when
///   a non-empty poses.txt exists and the runner had gone quiet (idle watchdog,
///   or poses.txt unchanged for ≥ [`FORCED_STOP_SETTLE_S`] at a timeout) —
///   "writes its output then hangs"; else `timed_out`
/// - exited 0 → `succeeded` if poses.txt exists (it may be empty: never
///   initialised), else `failed`
/// - ended by a signal nobody sent → `crashed`; any other exit code → `failed`
pub fn classify(outcome: &RunOutcome, run_dir: &Path) -> (RunState, String) {
    // Every message is a sentence with "the runner" as its subject:
    // "the runner was killed by SIGKILL after evalctl sent SIGINT, then SIGTERM, then SIGKILL".
    let exit_text = match &outcome.exit {
        Some(ExitStatus {
            signal_name: Some(s),
            ..
        }) => format!("was killed by {s}"),
        Some(ExitStatus { code: Some(c), .. }) => format!("exited with code {c}"),
        _ if outcome.signals_sent.is_empty() => "was not seen to end".to_string(),
        _ => "had not ended".to_string(),
    };
    let signals: Vec<&str> = outcome
        .signals_sent
        .iter()
        .map(|s| s.signal.as_str())
        .collect();
    let ladder_text = if signals.is_empty() {
        String::new()
    } else {
        format!(" after evalctl sent {}", signals.join(", then "))
    };
    let runner = format!("the runner {exit_text}{ladder_text}");
    match outcome.stop_reason {
        Some(StopReason::Cancelled) => {
            return (
                RunState::Interrupted,
                format!("evalctl was interrupted; {runner}"),
            )
        }
        Some(StopReason::MemoryLimit) => {
            return (
                RunState::OomKilled,
                format!("the run's memory exceeded its limit; {runner}"),
            )
        }
        _ if outcome.oom_killed => {
            return (RunState::OomKilled, format!("out of memory: {runner}"))
        }
        Some(reason @ (StopReason::Timeout | StopReason::IdleWatchdog)) => {
            let why = if reason == StopReason::Timeout {
                "reached its timeout"
            } else {
                "produced no output for the idle watchdog period"
            };
            let it = format!("it {exit_text}{ladder_text}");
            let settled = reason == StopReason::IdleWatchdog
                || outcome
                    .poses_idle_at_stop_s
                    .is_some_and(|s| s >= FORCED_STOP_SETTLE_S);
            if settled && poses_nonempty(run_dir) {
                return (
                    RunState::SucceededForcedStop,
                    format!("the runner wrote poses.txt, then {why}; {it}"),
                );
            }
            return (RunState::TimedOut, format!("the runner {why}; {it}"));
        }
        None => {}
    }
    match &outcome.exit {
        Some(ExitStatus { code: Some(0), .. }) => {
            if run_dir.join(store::POSES_TXT).is_file() {
                (RunState::Succeeded, runner)
            } else {
                (RunState::Failed, format!("{runner} but wrote no poses.txt"))
            }
        }
        Some(ExitStatus {
            signal: Some(_), ..
        }) => (RunState::Crashed, runner),
        Some(_) => (RunState::Failed, runner),
        None => (RunState::Crashed, runner),
    }
}

// ---------------------------------------------------------------------------
// The life cycle of one run, shared by `evalctl run` and `evalctl exec-run`.

/// Outputs of a previous attempt, removed before a key is re-run.
const ATTEMPT_OUTPUTS: [&str; 6] = [
    store::POSES_TXT,
    store::KEYFRAMES_TXT,
    store::TIMING_TXT,
    store::STDOUT_LOG,
    store::STDERR_LOG,
    store::PARAMS_YAML,
];

/// Prepare the run directory for a new attempt: remove the previous outputs,
/// write params.yaml.
pub fn prepare_run_dir(run_dir: &Path, spec: &RunSpec) -> std::io::Result<()> {
    std::fs::create_dir_all(run_dir)?;
    for name in ATTEMPT_OUTPUTS {
        match std::fs::remove_file(run_dir.join(name)) {
            Ok(()) => {}
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
            Err(e) => return Err(e),
        }
    }
    for d in [store::EXTRA_DIR, store::ANALYSIS_DIR] {
        match std::fs::remove_dir_all(run_dir.join(d)) {
            Ok(()) => {}
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
            Err(e) => return Err(e),
        }
    }
    let yaml = serde_saphyr::to_string(&spec.parameters).map_err(std::io::Error::other)?;
    crate::fsutil::write_atomic(&run_dir.join(store::PARAMS_YAML), yaml.as_bytes())
}

/// Execute the run whose `record` lives in `run_dir` from planned to a final
/// state, saving run.json at every change, then hand successful runs to the
/// analysis. Returns the final state. Errors are only store errors (run.json
/// cannot be written); runner problems are states.
pub fn execute_run(
    executor: &dyn Executor,
    run_dir: &Path,
    record: &mut RunRecord,
    cancel: &CancelToken,
) -> Result<RunState, store::StoreError> {
    record.attempt += 1;
    record.owner = Some(Owner::current());
    record.state = RunState::Planned;
    record.save(run_dir)?;
    if let Err(e) = prepare_run_dir(run_dir, &record.spec) {
        record.state = RunState::Failed;
        record.execution_state = Some(RunState::Failed);
        record.message = Some(format!("cannot prepare {}: {e}", run_dir.display()));
        record.owner = None;
        record.save(run_dir)?;
        return Ok(record.state);
    }
    if cancel.is_cancelled() {
        record.state = RunState::Interrupted;
        record.execution_state = Some(RunState::Interrupted);
        record.message = Some("evalctl was interrupted before the run started".into());
        record.owner = None;
        record.save(run_dir)?;
        return Ok(record.state);
    }
    let shared = Mutex::new((record.clone(), None::<store::StoreError>));
    let on_start = |info: StartInfo| {
        let mut guard = match shared.lock() {
            Ok(g) => g,
            Err(p) => p.into_inner(),
        };
        let (rec, err) = &mut *guard;
        rec.state = RunState::Running;
        rec.runner_pid = info.runner_pid;
        rec.timings.started_at = Some(Utc::now());
        rec.details.extend(info.details);
        if let Err(e) = rec.save(run_dir) {
            *err = Some(e);
        }
    };
    let spec = record.spec.clone();
    let job = RunJob {
        run_key: &record.run_key,
        spec: &spec,
        run_dir,
        paths: RunnerPaths::for_run(&spec, run_dir),
        policy: StopPolicy::for_spec(&spec),
        cancel,
        on_start: &on_start,
    };
    let result = executor.execute(&job);
    let (rec, save_err) = match shared.into_inner() {
        Ok(v) => v,
        Err(p) => p.into_inner(),
    };
    *record = rec;
    if let Some(e) = save_err {
        return Err(e);
    }
    match result {
        Ok(outcome) => {
            let (state, message) = classify(&outcome, run_dir);
            // What it cost (frame times: untrusted, never change the state).
            let (resources, cost_errors) = sample::resources(&outcome, &spec, run_dir);
            let image = outcome.image.clone();
            record.state = state;
            record.execution_state = Some(state);
            record.message = Some(message);
            record.exit = outcome.exit;
            record.stop_reason = outcome.stop_reason;
            record.signals_sent = outcome.signals_sent;
            record.peak_memory_bytes = outcome.peak_memory_bytes;
            record.oom_killed = state == RunState::OomKilled;
            record.containment = outcome.containment;
            if record.timings.started_at.is_none() {
                record.timings.started_at = Some(outcome.started_at);
            }
            record.timings.ended_at = Some(outcome.ended_at);
            record.timings.duration_s = Some(outcome.duration_s);
            record.timings.stop_requested_at = outcome.stop_requested_at;
            record.details.extend(outcome.details);
            // The runner's account of the tracking (untrusted; never changes the state).
            match store::tracking::read(run_dir) {
                Ok(t) => record.tracking = t,
                Err(e) => {
                    record.tracking = None;
                    record
                        .details
                        .insert("tracking_error".into(), serde_json::Value::String(e));
                }
            }
            record.resources = Some(resources);
            for (k, v) in cost_errors {
                record.details.insert(k, serde_json::Value::String(v));
            }
            record.provenance = Some(provenance::collect(&spec, image));
        }
        Err(e) => {
            record.state = RunState::Failed;
            record.execution_state = Some(RunState::Failed);
            record.message = Some(e.to_string());
            record.timings.ended_at = Some(Utc::now());
            record.provenance = Some(provenance::collect(&spec, None));
        }
    }
    record.owner = None;
    record.save(run_dir)?;
    if record.state.is_success() {
        crate::evaluate::analyse_and_record(run_dir, record)?;
    }
    Ok(record.state)
}

// ---------------------------------------------------------------------------
// Batches

/// One run of a batch: its directory and its planned record (already saved).
#[derive(Debug, Clone)]
pub struct BatchRun {
    pub dir: PathBuf,
    pub record: RunRecord,
    /// Only the analysis is missing (resume of `succeeded*` / `analysis_failed`).
    pub analyse_only: bool,
}

/// The runs `evalctl run` decided to execute.
#[derive(Debug, Clone)]
pub struct Batch {
    pub results_root: PathBuf,
    pub runs: Vec<BatchRun>,
    /// `--jobs`.
    pub jobs: usize,
}

/// How a batch ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BatchEnd {
    /// Every run reached a final state.
    Completed,
    /// Submitted and returned (`--detach`); `evalctl status` follows it.
    Detached,
    /// evalctl was interrupted; unfinished runs are `interrupted`.
    Interrupted,
}

/// Run a batch in this process with `--jobs` worker threads, each taking the
/// next run, executing it with the engine of its spec, and analysing it.
/// Returns [`BatchEnd::Interrupted`] when `cancel` fired.
pub fn run_pool(batch: &Batch, cancel: &CancelToken) -> anyhow::Result<BatchEnd> {
    let mut engines: BTreeMap<Engine, Box<dyn Executor>> = BTreeMap::new();
    for r in &batch.runs {
        let e = r.record.spec.invocation.engine();
        if let std::collections::btree_map::Entry::Vacant(v) = engines.entry(e) {
            v.insert(engine(e)?);
        }
    }
    let queue: Mutex<VecDeque<(u64, &BatchRun)>> =
        Mutex::new((0u64..).zip(batch.runs.iter()).collect());
    let errors: Mutex<Vec<String>> = Mutex::new(Vec::new());
    let jobs = batch.jobs.max(1).min(batch.runs.len().max(1));
    let progress = Progress::new(batch.runs.iter().map(|r| (&r.record, r.analyse_only)), jobs);
    std::thread::scope(|scope| {
        let mut workers = Vec::new();
        for _ in 0..jobs {
            workers.push(scope.spawn(|| loop {
                // After an interruption, runs not started stay `planned`
                // (resume runs them); only running ones become `interrupted`.
                if cancel.is_cancelled() {
                    break;
                }
                let next = match queue.lock() {
                    Ok(mut q) => q.pop_front(),
                    Err(p) => p.into_inner().pop_front(),
                };
                let Some((id, run)) = next else { break };
                let mut record = run.record.clone();
                progress.started(id, &run.dir, &record, run.analyse_only);
                let total = batch.runs.len();
                if progress.is_hidden() {
                    eprintln!(
                        "{}",
                        progress::start_line(id as usize + 1, total, &record, run.analyse_only)
                    );
                }
                let result = if run.analyse_only {
                    crate::evaluate::analyse_and_record(&run.dir, &mut record).map(|_| record.state)
                } else {
                    let Some(ex) = engines.get(&record.spec.invocation.engine()) else {
                        break;
                    };
                    execute_run(ex.as_ref(), &run.dir, &mut record, cancel)
                };
                match result {
                    Ok(state) => {
                        if progress.is_hidden() {
                            eprintln!(
                                "{}",
                                progress::end_line(id as usize + 1, total, &record, &run.dir)
                            );
                        } else if !state.is_success() && state != RunState::Interrupted {
                            progress.println(format!(
                                "{} {}/{} trial {}: {} — {}",
                                record.spec.algorithm,
                                record.spec.dataset,
                                record.spec.sequence,
                                record.spec.trial,
                                state,
                                record.message.as_deref().unwrap_or("")
                            ));
                        }
                        progress.finished(id, state);
                    }
                    Err(e) => {
                        progress.finished(id, RunState::Failed);
                        if let Ok(mut v) = errors.lock() {
                            v.push(e.to_string());
                        }
                    }
                }
            }));
        }
        // The ticker: the running runs' frames and the ETA move between runs.
        while !workers.iter().all(|w| w.is_finished()) {
            std::thread::sleep(Duration::from_millis(500));
            progress.refresh();
        }
    });
    progress.finish();
    let errors = errors.into_inner().unwrap_or_default();
    if let Some(first) = errors.first() {
        anyhow::bail!(
            "{} run(s) could not record their state; first: {first}",
            errors.len()
        );
    }
    Ok(if cancel.is_cancelled() {
        BatchEnd::Interrupted
    } else {
        BatchEnd::Completed
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn outcome(exit: ExitStatus, stop: Option<StopReason>, poses_idle: Option<f64>) -> RunOutcome {
        RunOutcome {
            exit: Some(exit),
            stop_reason: stop,
            signals_sent: Vec::new(),
            started_at: Utc::now(),
            ended_at: Utc::now(),
            duration_s: 1.0,
            stop_requested_at: None,
            peak_memory_bytes: None,
            oom_killed: false,
            poses_idle_at_stop_s: poses_idle,
            containment: None,
            measured: sample::Measured::default(),
            image: None,
            details: BTreeMap::new(),
        }
    }

    fn code(c: i32) -> ExitStatus {
        ExitStatus {
            code: Some(c),
            ..ExitStatus::default()
        }
    }

    fn signal(n: i32, name: &str) -> ExitStatus {
        ExitStatus {
            code: None,
            signal: Some(n),
            signal_name: Some(name.into()),
        }
    }

    fn sent(names: &[Signal]) -> Vec<SignalSent> {
        names
            .iter()
            .enumerate()
            .map(|(i, s)| SignalSent {
                signal: ladder::SignalName(*s),
                at: Utc::now(),
                after_s: i as f64,
            })
            .collect()
    }

    #[test]
    fn stop_messages_read_as_sentences() {
        let dir = tempfile::tempdir().expect("tempdir");
        let d = dir.path();
        let msg = |o: &RunOutcome| classify(o, d).1;
        let mut o = outcome(signal(2, "SIGINT"), Some(StopReason::Cancelled), None);
        o.signals_sent = sent(&[Signal::SIGINT]);
        assert_eq!(
            msg(&o),
            "evalctl was interrupted; the runner was killed by SIGINT after evalctl sent SIGINT"
        );
        let mut o = outcome(signal(9, "SIGKILL"), Some(StopReason::Timeout), None);
        o.signals_sent = sent(&[Signal::SIGINT, Signal::SIGTERM, Signal::SIGKILL]);
        assert_eq!(
            msg(&o),
            "the runner reached its timeout; it was killed by SIGKILL after evalctl sent \
             SIGINT, then SIGTERM, then SIGKILL"
        );
        o.exit = None;
        assert_eq!(
            msg(&o),
            "the runner reached its timeout; it had not ended after evalctl sent \
             SIGINT, then SIGTERM, then SIGKILL"
        );
        let mut o = outcome(signal(9, "SIGKILL"), Some(StopReason::MemoryLimit), None);
        o.signals_sent = sent(&[Signal::SIGKILL]);
        assert_eq!(
            msg(&o),
            "the run's memory exceeded its limit; the runner was killed by SIGKILL after \
             evalctl sent SIGKILL"
        );
        let mut o = outcome(signal(9, "SIGKILL"), None, None);
        o.oom_killed = true;
        assert_eq!(msg(&o), "out of memory: the runner was killed by SIGKILL");
        assert_eq!(
            msg(&outcome(signal(11, "SIGSEGV"), None, None)),
            "the runner was killed by SIGSEGV"
        );
        assert_eq!(
            msg(&outcome(code(0), None, None)),
            "the runner exited with code 0 but wrote no poses.txt"
        );
        assert_eq!(
            msg(&outcome(code(3), None, None)),
            "the runner exited with code 3"
        );
        std::fs::write(d.join(store::POSES_TXT), "1 0 0 0 0 0 0 1\n").expect("poses");
        let mut o = outcome(
            signal(2, "SIGINT"),
            Some(StopReason::IdleWatchdog),
            Some(2.0),
        );
        o.signals_sent = sent(&[Signal::SIGINT]);
        assert_eq!(
            msg(&o),
            "the runner wrote poses.txt, then produced no output for the idle watchdog period; \
             it was killed by SIGINT after evalctl sent SIGINT"
        );
    }

    #[test]
    fn outcomes_map_to_design_states() {
        let dir = tempfile::tempdir().expect("tempdir");
        let d = dir.path();
        let state = |o: &RunOutcome| classify(o, d).0;
        // No poses.txt yet.
        assert_eq!(state(&outcome(code(0), None, None)), RunState::Failed);
        assert_eq!(state(&outcome(code(2), None, None)), RunState::Failed);
        assert_eq!(
            state(&outcome(signal(11, "SIGSEGV"), None, None)),
            RunState::Crashed
        );
        let kill = signal(9, "SIGKILL");
        assert_eq!(
            state(&outcome(kill.clone(), Some(StopReason::Timeout), None)),
            RunState::TimedOut
        );
        assert_eq!(
            state(&outcome(kill.clone(), Some(StopReason::IdleWatchdog), None)),
            RunState::TimedOut
        );
        assert_eq!(
            state(&outcome(kill.clone(), Some(StopReason::Cancelled), None)),
            RunState::Interrupted
        );
        assert_eq!(
            state(&outcome(kill.clone(), Some(StopReason::MemoryLimit), None)),
            RunState::OomKilled
        );
        let mut docker_oom = outcome(signal(9, "SIGKILL"), None, None);
        docker_oom.oom_killed = true;
        assert_eq!(state(&docker_oom), RunState::OomKilled);
        // With a poses.txt.
        std::fs::write(d.join(store::POSES_TXT), "1 0 0 0 0 0 0 1\n").expect("poses");
        assert_eq!(state(&outcome(code(0), None, None)), RunState::Succeeded);
        assert_eq!(
            state(&outcome(
                kill.clone(),
                Some(StopReason::IdleWatchdog),
                Some(0.0)
            )),
            RunState::SucceededForcedStop
        );
        // Timeout while poses.txt was still growing: a slow run, not a hang.
        assert_eq!(
            state(&outcome(kill.clone(), Some(StopReason::Timeout), Some(0.2))),
            RunState::TimedOut
        );
        assert_eq!(
            state(&outcome(kill.clone(), Some(StopReason::Timeout), Some(3.0))),
            RunState::SucceededForcedStop
        );
        // Interruption wins over everything.
        assert_eq!(
            state(&outcome(code(0), Some(StopReason::Cancelled), Some(3.0))),
            RunState::Interrupted
        );
        // An empty poses.txt (never initialised) is a success on a clean exit,
        // but not a forced-stop success.
        std::fs::write(d.join(store::POSES_TXT), "").expect("poses");
        assert_eq!(state(&outcome(code(0), None, None)), RunState::Succeeded);
        assert_eq!(
            state(&outcome(kill, Some(StopReason::IdleWatchdog), Some(5.0))),
            RunState::TimedOut
        );
    }
}
