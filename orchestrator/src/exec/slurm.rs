//! The `slurm` executor: a planned matrix as Slurm job arrays.
//!
//! Slurm is not a per-run engine: it dispatches a whole batch of planned runs
//! to the nodes of a cluster, where each array task runs
//! `evalctl exec-run <run dir>` — the same life cycle as `evalctl run
//! --executor local|docker` (same signal ladder, same states, same atomic
//! run.json, same analysis hand-off), on the node, with the engine the run's
//! spec names. The results root must be on a filesystem the nodes share.
//!
//! ```text
//! evalctl run --executor slurm      plan → run.json (planned) in every run dir
//!   │ submit::submit                 .slurm/<batch>/{runs.list, job.sh}; one
//!   │                                `sbatch --array=0-K%T --parsable` per resource shape
//!   ▼                                → batch.json (job id, run dirs by task index)
//! task i on a node                   job.sh: line i+1 of runs.list → `evalctl exec-run <dir>`
//!   ▼
//! follow (this module)               every second: `scontrol show job -o <id>`
//!                                    → per task: reconcile::reconcile_run
//!                                      (run.json is the truth; Slurm fills the gaps)
//! Ctrl-C                             `scancel <id>`; wait for the tasks to end;
//!                                    never-started runs are marked `interrupted`
//! --detach                           submit and return; `evalctl status` calls
//!                                    [`reconcile_root`] for the same picture later
//! ```
//!
//! Resume: a later `evalctl run` with the same arguments first reconciles the
//! results root ([`reconcile_root`]), then plans as usual — finished runs
//! (`succeeded*`, `analysed`) are not planned again — and [`run_batch`]
//! leaves out runs whose task is still pending or running in an earlier job
//! (it follows that task instead, and on Ctrl-C cancels just that task), so
//! nothing runs twice. Only failed, timed-out, cancelled or never-run
//! runs are submitted again.
//!
//! No accounting database is needed: finished tasks are read from the
//! controller's memory (`MinJobAge`, 300 s by default) and, after that, from
//! the run directories alone.
//!
//! How the same design maps to a Kubernetes Indexed Job: see `KUBERNETES.md`
//! next to this file.

pub mod batch;
pub mod client;
pub mod reconcile;
pub mod state;
pub mod submit;

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use anyhow::Context;

pub use batch::{list_batches, SlurmBatch};
pub use client::{SlurmClient, SlurmError, TaskInfo};
pub use reconcile::{reconcile_run, Reconciled};
pub use state::SlurmState;
pub use submit::{submit, SubmitItem, SubmitOptions};

use super::contract::CancelToken;
use super::pool::{Batch, BatchEnd};
use crate::store::RunState;

/// Options of `evalctl run --executor slurm`.
#[derive(Debug, Clone)]
pub struct SlurmOptions {
    pub submit: SubmitOptions,
    /// Submit and return without following (`--detach`).
    pub detach: bool,
    /// How often the follower asks the controller.
    pub poll: Duration,
    /// After `scancel`, how long to wait for running tasks to end (their
    /// exec-run climbs its ladder and writes `interrupted`).
    pub cancel_wait: Duration,
}

impl Default for SlurmOptions {
    fn default() -> Self {
        SlurmOptions {
            submit: SubmitOptions::default(),
            detach: false,
            poll: Duration::from_secs(1),
            cancel_wait: Duration::from_secs(120),
        }
    }
}

/// The task of a run directory: the latest batch that lists it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TaskRef {
    pub job_id: u64,
    /// The batch's Slurm job name (tells our job from a reused id).
    pub job_name: String,
    pub task_id: u32,
    pub submitted_at: chrono::DateTime<chrono::Utc>,
}

/// Map every run directory (absolute) to the task of the latest batch that lists it.
fn latest_tasks(root: &Path, batches: &[SlurmBatch]) -> BTreeMap<PathBuf, TaskRef> {
    let mut map = BTreeMap::new();
    for b in batches {
        for (i, r) in b.record.runs.iter().enumerate() {
            map.insert(
                root.join(r),
                TaskRef {
                    job_id: b.record.job_id,
                    job_name: b.job_name(),
                    task_id: i as u32,
                    submitted_at: b.record.submitted_at,
                },
            );
        }
    }
    map
}

/// What [`reconcile_root`] saw.
#[derive(Debug, Clone, Default)]
pub struct RootReport {
    /// Jobs the controller still knows, with per-Slurm-state task counts.
    pub jobs: BTreeMap<u64, BTreeMap<String, usize>>,
    /// Jobs the controller no longer knows.
    pub gone: BTreeSet<u64>,
    /// Runs whose task is still pending or running (do not submit again).
    pub active: BTreeMap<PathBuf, TaskRef>,
    /// Runs evalctl marked from Slurm's state.
    pub marked: Vec<(PathBuf, RunState)>,
    pub warnings: Vec<String>,
}

impl RootReport {
    /// One line per job for `evalctl status`.
    pub fn lines(&self) -> Vec<String> {
        let mut out = Vec::new();
        for (job, counts) in &self.jobs {
            let parts: Vec<String> = counts.iter().map(|(s, n)| format!("{n} {s}")).collect();
            out.push(format!("slurm job {job}: {}", parts.join(", ")));
        }
        for job in &self.gone {
            out.push(format!(
                "slurm job {job}: no longer known to slurmctld (states from run.json)"
            ));
        }
        if !self.marked.is_empty() {
            let mut by_state: BTreeMap<RunState, usize> = BTreeMap::new();
            for (_, state) in &self.marked {
                *by_state.entry(*state).or_default() += 1;
            }
            let parts: Vec<String> = by_state.iter().map(|(s, n)| format!("{n} {s}")).collect();
            out.push(format!(
                "marked from Slurm's view (their tasks ended without a final run.json): {}",
                parts.join(", ")
            ));
        }
        out.extend(self.warnings.iter().cloned());
        out
    }
}

/// Reconcile every run of every batch under `root` with the controller: mark
/// runs whose task ended without a final run.json, report the ones still
/// queued or running. Used by `evalctl status` and before a resume.
pub fn reconcile_root(client: &SlurmClient, root: &Path) -> anyhow::Result<RootReport> {
    reconcile_root_with(client, root, true)
}

/// [`reconcile_root`] without writing anything: which runs are still queued
/// or running in a job, and what would be marked. Used right before a
/// submission, when the plan has just reset the records it will submit.
pub fn probe_root(client: &SlurmClient, root: &Path) -> anyhow::Result<RootReport> {
    reconcile_root_with(client, root, false)
}

fn reconcile_root_with(
    client: &SlurmClient,
    root: &Path,
    write: bool,
) -> anyhow::Result<RootReport> {
    let mut report = RootReport::default();
    let (batches, warnings) = list_batches(root);
    report.warnings = warnings;
    if batches.is_empty() {
        return Ok(report);
    }
    let latest = latest_tasks(root, &batches);
    let mut by_job: BTreeMap<u64, Vec<(PathBuf, TaskRef)>> = BTreeMap::new();
    for (dir, t) in latest {
        by_job.entry(t.job_id).or_default().push((dir, t));
    }
    for (job_id, runs) in by_job {
        let name = runs
            .first()
            .map(|(_, t)| t.job_name.clone())
            .unwrap_or_default();
        let tasks = match client.show_named_job(job_id, &name) {
            Ok(t) => t,
            Err(e) => {
                // Controller unreachable: say so, mark nothing.
                report.warnings.push(format!("slurm job {job_id}: {e}"));
                continue;
            }
        };
        let index: BTreeMap<u32, &TaskInfo> =
            tasks.iter().flatten().map(|t| (t.task_id, t)).collect();
        if tasks.is_none() {
            report.gone.insert(job_id);
        }
        for (dir, t) in runs {
            let task_id = t.task_id;
            if !dir.join(crate::store::RUN_JSON).is_file() {
                continue;
            }
            // A known job without this task is treated like a job gone.
            let info = index.get(&task_id).copied();
            if let Some(ti) = info {
                *report
                    .jobs
                    .entry(job_id)
                    .or_default()
                    .entry(ti.state.to_string())
                    .or_default() += 1;
            }
            match reconcile_run(&dir, job_id, task_id, info, write) {
                Ok(r) => {
                    if !r.finished {
                        report.active.insert(dir.clone(), t.clone());
                    }
                    if r.marked {
                        report.marked.push((dir, r.state));
                    }
                }
                Err(e) => report.warnings.push(e.to_string()),
            }
        }
    }
    Ok(report)
}

/// Run `batch` on Slurm: analyse-only runs here, submit the rest (one array
/// per resource shape), then follow until every task ended (or return at
/// once with `--detach`). Ctrl-C (`cancel`) cancels the arrays.
pub fn run_batch(
    batch: &Batch,
    opts: &SlurmOptions,
    cancel: &CancelToken,
) -> anyhow::Result<BatchEnd> {
    let client = SlurmClient::default();
    let root = std::path::absolute(&batch.results_root).with_context(|| {
        format!(
            "cannot resolve the results root {}",
            batch.results_root.display()
        )
    })?;

    // Runs still queued or running in an earlier job are not submitted twice.
    // Only a probe: `evalctl run` reconciled (and wrote) before planning, and
    // the plan has since reset the records it hands us — a finished task of
    // an older job must not mark them again.
    let before = probe_root(&client, &root)?;
    for w in &before.warnings {
        eprintln!("evalctl: {w}");
    }

    let mut items = Vec::new();
    // Runs left to a task of an earlier job: followed, not submitted.
    let mut earlier: Vec<Tracked> = Vec::new();
    for run in &batch.runs {
        if run.analyse_only {
            // Execution is done; the analysis is cheap and needs no node.
            let mut record = run.record.clone();
            crate::evaluate::analyse_and_record(&run.dir, &mut record)?;
            continue;
        }
        let abs = std::path::absolute(&run.dir).unwrap_or_else(|_| run.dir.clone());
        if let Some(t) = before.active.get(&abs) {
            earlier.push(Tracked {
                dir: abs,
                job_id: t.job_id,
                task_id: t.task_id,
                job_name: t.job_name.clone(),
            });
            continue;
        }
        // The run directory must hold the planned record exec-run will read.
        if run.record.state != RunState::Planned {
            let mut record = run.record.clone();
            record.reset_for_attempt("slurm");
            record.save(&run.dir)?;
        }
        items.push(SubmitItem {
            run_dir: &run.dir,
            spec: &run.record.spec,
        });
    }
    if !earlier.is_empty() {
        let jobs: BTreeSet<u64> = earlier.iter().map(|t| t.job_id).collect();
        eprintln!(
            "evalctl: {} run(s) are still queued or running in earlier Slurm job(s) {}; not submitted again",
            earlier.len(),
            jobs.iter().map(u64::to_string).collect::<Vec<_>>().join(", ")
        );
    }
    let batches = if items.is_empty() {
        Vec::new()
    } else {
        let submit_start = Instant::now();
        let batches = submit(&client, &root, &items, &opts.submit)?;
        let submit_s = submit_start.elapsed().as_secs_f64();
        eprintln!(
            "evalctl: {} run(s) submitted with {} sbatch call(s) in {submit_s:.3} s",
            items.len(),
            batches.len()
        );
        for b in &batches {
            eprintln!(
                "evalctl: submitted slurm job {} ({} runs, --time={} min, {} cpu(s){}) — {}",
                b.record.job_id,
                b.record.runs.len(),
                b.record.time_limit_min,
                b.record.cpus_per_task,
                b.record
                    .memory_mb
                    .map(|m| format!(", {m} MiB"))
                    .unwrap_or_default(),
                b.dir.display()
            );
        }
        batches
    };
    if batches.is_empty() && earlier.is_empty() {
        return Ok(BatchEnd::Completed);
    }
    if opts.detach {
        eprintln!(
            "evalctl: detached; follow with `evalctl status --results {}`",
            root.display()
        );
        return Ok(BatchEnd::Detached);
    }
    let mut tracked = Tracked::of_batches(&root, &batches);
    let mut targets: Vec<(u64, Option<u32>)> =
        batches.iter().map(|b| (b.record.job_id, None)).collect();
    targets.extend(earlier.iter().map(|t| (t.job_id, Some(t.task_id))));
    tracked.extend(earlier);
    follow(&client, &tracked, &targets, opts, cancel)
}

/// One array task the follower watches: the run in `dir` (absolute), task
/// `task_id` of job `job_id` named `job_name`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Tracked {
    pub dir: PathBuf,
    pub job_id: u64,
    pub task_id: u32,
    pub job_name: String,
}

impl Tracked {
    /// Every task of `batches`.
    pub fn of_batches(root: &Path, batches: &[SlurmBatch]) -> Vec<Tracked> {
        batches
            .iter()
            .flat_map(|b| {
                b.record.runs.iter().enumerate().map(|(i, r)| Tracked {
                    dir: root.join(r),
                    job_id: b.record.job_id,
                    task_id: i as u32,
                    job_name: b.job_name(),
                })
            })
            .collect()
    }
}

/// Follow `tracked` tasks until every one ended; reconcile each task once it
/// has. On cancellation `scancel` each of `cancel_targets` (a whole job, or
/// one task of an earlier job that also holds other runs). Shows an
/// indicatif bar (hidden when stderr is not a terminal).
pub fn follow(
    client: &SlurmClient,
    tracked: &[Tracked],
    cancel_targets: &[(u64, Option<u32>)],
    opts: &SlurmOptions,
    cancel: &CancelToken,
) -> anyhow::Result<BatchEnd> {
    let total = tracked.len();
    let bar = indicatif::ProgressBar::new(total as u64);
    if let Ok(style) = indicatif::ProgressStyle::with_template(
        "{spinner} [{elapsed_precise}] {bar:30} {pos}/{len} runs  {msg}",
    ) {
        bar.set_style(style);
    }
    bar.enable_steady_tick(Duration::from_millis(250));

    let mut by_job: BTreeMap<u64, Vec<&Tracked>> = BTreeMap::new();
    for t in tracked {
        by_job.entry(t.job_id).or_default().push(t);
    }
    let mut done: BTreeMap<(u64, u32), RunState> = BTreeMap::new();
    let mut cancelled_at: Option<Instant> = None;
    let poll = if total > 200 {
        opts.poll.max(Duration::from_secs(3))
    } else {
        opts.poll
    };
    loop {
        if cancel.is_cancelled() && cancelled_at.is_none() {
            bar.println("evalctl: interrupted — cancelling the Slurm job(s)");
            for (job, task) in cancel_targets {
                if let Err(e) = client.cancel(*job, *task) {
                    bar.println(format!("evalctl: {e}"));
                }
            }
            cancelled_at = Some(Instant::now());
        }
        let (mut pending, mut running) = (0usize, 0usize);
        for (job_id, runs) in &by_job {
            let job_id = *job_id;
            let name = runs.first().map(|t| t.job_name.as_str()).unwrap_or("");
            let tasks = match client.show_named_job(job_id, name) {
                Ok(t) => t,
                Err(e) => {
                    bar.println(format!("evalctl: slurm job {job_id}: {e} (retrying)"));
                    continue;
                }
            };
            let index: BTreeMap<u32, &TaskInfo> =
                tasks.iter().flatten().map(|t| (t.task_id, t)).collect();
            for t in runs {
                if done.contains_key(&(job_id, t.task_id)) {
                    continue;
                }
                let info = index.get(&t.task_id).copied();
                if info.is_some_and(|i| !i.state.is_finished()) {
                    match info.map(|i| i.state.is_running()) {
                        Some(true) => running += 1,
                        _ => pending += 1,
                    }
                    continue;
                }
                match reconcile_run(&t.dir, job_id, t.task_id, info, true) {
                    Ok(r) if r.finished => {
                        if !r.state.is_success() {
                            bar.println(format!(
                                "{}: {} ({})",
                                t.dir.display(),
                                r.state,
                                describe(info)
                            ));
                        }
                        done.insert((job_id, t.task_id), r.state);
                        bar.inc(1);
                    }
                    Ok(_) => running += 1,
                    Err(e) => {
                        bar.println(format!("evalctl: {e}"));
                        done.insert((job_id, t.task_id), RunState::Crashed);
                        bar.inc(1);
                    }
                }
            }
        }
        let failed = done.values().filter(|s| !s.is_success()).count();
        bar.set_message(format!(
            "pending {pending}  running {running}  done {}  not succeeded {failed}",
            done.len()
        ));
        if done.len() >= total {
            break;
        }
        if let Some(t) = cancelled_at {
            if t.elapsed() > opts.cancel_wait {
                bar.println(format!(
                    "evalctl: {} task(s) still running {} s after scancel; their run.json will be reconciled by `evalctl status`",
                    total - done.len(),
                    opts.cancel_wait.as_secs()
                ));
                break;
            }
        }
        std::thread::sleep(poll);
    }
    bar.finish_and_clear();
    let mut counts: BTreeMap<RunState, usize> = BTreeMap::new();
    for s in done.values() {
        *counts.entry(*s).or_default() += 1;
    }
    let summary: Vec<String> = counts.iter().map(|(s, n)| format!("{n} {s}")).collect();
    eprintln!("evalctl: slurm: {}", summary.join(", "));
    Ok(if cancelled_at.is_some() {
        BatchEnd::Interrupted
    } else {
        BatchEnd::Completed
    })
}

fn describe(info: Option<&TaskInfo>) -> String {
    match info {
        Some(t) => format!("slurm {} {}", t.state, t.reason),
        None => "slurm job no longer known".to_string(),
    }
}
