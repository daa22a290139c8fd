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
//!    manifest's invocation into a concrete
//!    [`Invocation`](crate::store::Invocation) (absolute command, image
//!    reference/digest) and its **build identity**, which enters the run key;
//! 2. [`Executor::execute`]s a [`RunJob`]: starts the runner with the four
//!    runner arguments (`<sequence_dir> <calibration.yaml> <output_dir>
//!    <params.yaml>`), stdout/stderr into `stdout.log`/`stderr.log` of the run
//!    directory, calls `job.on_start` once it is running, follows it with
//!    [`supervise`] (timeout, idle watchdog, cancellation, memory) which climbs
//!    the [`ladder::SignalLadder`], and returns a [`RunOutcome`].
//!
//! It never decides the run's state: [`classify`] turns an outcome into a
//! [`RunState`](crate::store::RunState) the same way for every engine, and
//! [`execute_run`] owns the record's life cycle (planned → running → final,
//! run.json saved atomically at each step, then the analysis hand-off in
//! [`crate::evaluate`]).
//!
//! A runner that cannot be started at all (missing file, engine error) is an
//! [`ExecError`] and becomes state `failed` with the message — never an evalctl
//! error. Exit codes, signals and OOM are outcomes, never errors.
//!
//! ## Where things are
//!
//! This file only names the parts and re-exports what callers use; no part
//! imports it, so the parts form no circle. From the bottom up:
//! [`accounting`] (CPU counters of processes and cgroups, in seconds),
//! [`contain`] (a local run's whole process tree: a cgroup, else subreaper
//! tracking), [`sample`] (the CPU/memory time series and what an engine
//! measured), [`provenance`], [`contract`] (the trait and the values that
//! cross it), [`supervision`], [`classification`], the engines [`local`],
//! `docker` and [`slurm`], [`engines`] (`--executor` and the per-run engine),
//! [`resources`] (run.json `resources`), [`lifecycle`] (one run's life
//! cycle), [`pool`] (a batch on worker threads), [`progress`] and
//! [`sampling_bench`].

pub mod accounting;
pub mod classification;
pub mod contain;
pub mod contract;
#[cfg(feature = "docker")]
pub mod docker;
pub mod engines;
pub mod lifecycle;
pub mod local;
pub mod pool;
pub mod progress;
pub mod provenance;
pub mod resources;
pub mod sample;
pub mod sampling_bench;
pub mod slurm;
pub mod supervision;

pub use classification::{classify, FORCED_STOP_SETTLE_S};
pub use contract::{
    CancelToken, ExecError, Executor, Prepared, RunJob, RunOutcome, RunnerPaths, StartInfo,
    StopPolicy,
};
pub use engines::{engine, ExecutorKind};
pub use lifecycle::{execute_run, prepare_run_dir};
pub use pool::{run_pool, Batch, BatchEnd, BatchRun};
pub use progress::Progress;
pub use supervision::{supervise, OutputWatch, Supervised, Supervision, WATCHED_OUTPUTS};
// Interrupt handling and the signal ladder live in `crate::signals`; re-exported
// here for the callers that name them through `exec`.
pub use crate::signals::ladder;
pub use crate::signals::{
    install_interrupt_handler, interrupted, restore_default_signals, Interrupted,
};
