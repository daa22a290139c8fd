//! Stage 5 of a batch: carry out the decisions — record the runs that cannot
//! be made (`unavailable`), reset the records of the runs to execute, and hand
//! the batch to its executor (the local pool, or Slurm).
//!
//! Execution and analysis are one step per run: the executor hands every run
//! to the analysis as soon as it ends (`exec::execute_run` →
//! `evaluate::analyse_and_record`), so runs are analysed while others still
//! run, and a resumed run that only lacks its analysis is analysed here too.
//! What is left afterwards is reading the outcome (`summary`).

use std::path::{Path, PathBuf};

use anyhow::Context;

use super::args::RunArgs;
use super::matrix::{self, Planned};
use super::orphans::{left_by_dead_owner, stop_orphan_runner};
use super::resolve::Resolved;
use super::sequences::Sequences;
use crate::exec::{self, Batch, BatchEnd, BatchRun, CancelToken, ExecutorKind};
use crate::plan::{self, Decision, PlannedRun};
use crate::store::{self, ResultsLock, RunRecord, RunState};

/// What the execution did.
pub struct Executed {
    /// The absolute results root.
    pub results: PathBuf,
    /// Every run directory the batch planned, executed or not: the runs of
    /// the sequences at hand in plan order, then the `unavailable` ones.
    pub planned_dirs: Vec<PathBuf>,
    /// How many runs were recorded `unavailable`.
    pub unavailable: usize,
    pub ending: Ending,
    /// The results lock of the plan, held until the outcome is read.
    pub(super) _lock: Option<ResultsLock>,
}

/// How the execution ended.
pub enum Ending {
    /// Nothing was left to execute or analyse.
    NothingToDo,
    /// Submitted to Slurm and returned (`--detach`).
    Detached,
    /// These runs were executed (or analysed) to a final state, or stopped
    /// because evalctl was interrupted.
    Ran {
        dirs: Vec<PathBuf>,
        interrupted: bool,
    },
}

/// Execute the planned batch (see the module documentation). Not for a dry
/// run, which plans runs of sequences it has not fetched.
pub fn execute(r: &Resolved, planned: Planned, sequences: &Sequences) -> anyhow::Result<Executed> {
    if let Some(p) = planned.runs.iter().find(|p| matrix::waits_for_fetch(p)) {
        anyhow::bail!(
            "internal error: {}/{} was planned without being fetched",
            p.spec.dataset,
            p.spec.sequence
        );
    }
    let Planned {
        runs: planned_runs,
        existing,
        decisions,
        unavailable,
        dirs: mut planned_dirs,
        lock,
    } = planned;
    drop_stale_placeholders(&r.results, &planned_runs)?;
    let unavailable = record_unavailable(&r.args, unavailable, sequences)?;
    let n_unavailable = unavailable.len();
    planned_dirs.extend(unavailable);
    let runs = batch_runs(&r.args, planned_runs, decisions, existing)?;
    if runs.iter().any(|r| !r.analyse_only) {
        crate::fsutil::sync_filesystem(&r.results)
            .with_context(|| format!("cannot sync the results root {}", r.results.display()))?;
    }
    let ending = if runs.is_empty() {
        Ending::NothingToDo
    } else {
        run(&r.args, &r.results, runs)?
    };
    Ok(Executed {
        results: r.results.clone(),
        planned_dirs,
        unavailable: n_unavailable,
        ending,
        _lock: lock,
    })
}

/// The placeholder run directory an `unavailable` record of `spec`'s run
/// would have (its sequence's checksum replaced by [`plan::UNAVAILABLE`]).
fn unavailable_dir(results: &Path, spec: &store::RunSpec) -> PathBuf {
    let mut s = spec.clone();
    s.sequence_sha256 = plan::UNAVAILABLE.to_string();
    store::run_dir(
        results,
        &s.dataset,
        &s.sequence,
        &s.algorithm,
        &plan::run_key(&s),
    )
}

/// A placeholder record of a run whose sequence is here now is dropped (the
/// real run has its own key).
fn drop_stale_placeholders(results: &Path, runs: &[PlannedRun]) -> anyhow::Result<()> {
    for p in runs {
        let old = unavailable_dir(results, &p.spec);
        if RunRecord::load(&old).is_ok_and(|r| r.state == RunState::Unavailable) {
            std::fs::remove_dir_all(&old)
                .with_context(|| format!("cannot remove {}", old.display()))?;
        }
    }
    Ok(())
}

/// The executor a run's record names: `auto` resolves per algorithm.
fn executor_name(a: &RunArgs, p: &PlannedRun) -> String {
    match a.executor {
        ExecutorKind::Auto => p.spec.invocation.engine().to_string(),
        k => k.as_str().to_string(),
    }
}

/// Runs that cannot be made: recorded `unavailable` with the reason their
/// sequence could not be fetched, never executed. Returns their directories.
fn record_unavailable(
    a: &RunArgs,
    runs: Vec<PlannedRun>,
    sequences: &Sequences,
) -> anyhow::Result<Vec<PathBuf>> {
    let mut dirs = Vec::new();
    for p in runs {
        let u = sequences
            .unavailable
            .iter()
            .find(|u| u.dir.dataset == p.spec.dataset && u.dir.sequence == p.spec.sequence);
        let executor = executor_name(a, &p);
        let mut record = RunRecord::planned(p.key, p.spec, &executor);
        record.state = RunState::Unavailable;
        record.message = Some(format!(
            "sequence not fetched: {}",
            u.map_or("unknown reason", |u| u.reason.as_str())
        ));
        if let Some(u) = u.filter(|u| !u.hosts.is_empty()) {
            record.details.insert(
                "unreachable_hosts".into(),
                serde_json::json!(u.hosts.iter().map(|h| h.to_string()).collect::<Vec<_>>()),
            );
        }
        record.save(&p.dir)?;
        dirs.push(p.dir);
    }
    Ok(dirs)
}

/// The runs to hand to the executor, each with its record saved as it starts
/// the attempt (or, analysed only, as it is).
fn batch_runs(
    a: &RunArgs,
    planned: Vec<PlannedRun>,
    decisions: Vec<Decision>,
    existing: Vec<matrix::ExistingRecord>,
) -> anyhow::Result<Vec<BatchRun>> {
    let mut runs = Vec::new();
    for ((p, d), e) in planned.into_iter().zip(decisions).zip(existing) {
        match d {
            Decision::Skip(_) => {}
            Decision::Analyse => {
                if let Some(Ok(mut rec)) = e {
                    // The data root may have moved since the run: analyse
                    // against the sequence as planned now (same checksum).
                    rec.spec.sequence_dir = p.spec.sequence_dir;
                    runs.push(BatchRun {
                        dir: p.dir,
                        record: rec,
                        analyse_only: true,
                    });
                }
            }
            Decision::Execute => {
                let executor = executor_name(a, &p);
                let record = match e {
                    Some(Ok(mut rec)) => {
                        if left_by_dead_owner(&rec) {
                            stop_orphan_runner(&rec);
                        }
                        rec.spec = p.spec;
                        rec.reset_for_attempt(&executor);
                        rec
                    }
                    _ => RunRecord::planned(p.key, p.spec, &executor),
                };
                // One filesystem sync afterwards instead of an fsync per record.
                record.save_deferred(&p.dir)?;
                runs.push(BatchRun {
                    dir: p.dir,
                    record,
                    analyse_only: false,
                });
            }
        }
    }
    Ok(runs)
}

/// Run `runs` on the executor of `--executor`, with Ctrl-C / SIGTERM
/// stopping them through their ladders instead of killing evalctl.
fn run(a: &RunArgs, results: &Path, runs: Vec<BatchRun>) -> anyhow::Result<Ending> {
    let batch = Batch {
        results_root: results.to_path_buf(),
        runs,
        jobs: a.jobs.max(1),
    };
    exec::install_interrupt_handler();
    let cancel = CancelToken::new();
    let end = match a.executor {
        ExecutorKind::Auto | ExecutorKind::Local | ExecutorKind::Docker => {
            exec::run_pool(&batch, &cancel)
        }
        ExecutorKind::Slurm => {
            let opts = exec::slurm::SlurmOptions {
                submit: exec::slurm::SubmitOptions {
                    partition: a.slurm.partition.clone(),
                    account: a.slurm.account.clone(),
                    max_parallel: a.slurm.max_parallel,
                    sbatch_args: a.slurm.sbatch_args.clone(),
                    evalctl: None,
                },
                detach: a.slurm.detach,
                ..exec::slurm::SlurmOptions::default()
            };
            exec::slurm::run_batch(&batch, &opts, &cancel)
        }
    };
    exec::restore_default_signals();
    Ok(match end? {
        BatchEnd::Detached => Ending::Detached,
        end => Ending::Ran {
            dirs: batch.runs.iter().map(|r| r.dir.clone()).collect(),
            interrupted: end == BatchEnd::Interrupted,
        },
    })
}
