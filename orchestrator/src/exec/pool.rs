//! A batch run in this process: `--jobs` worker threads, each taking the
//! next run, executing it with the engine of its spec and analysing it, with
//! the batch's progress line and Ctrl-C.

use std::collections::{BTreeMap, VecDeque};
use std::path::PathBuf;
use std::sync::Mutex;
use std::time::Duration;

use super::contract::{CancelToken, Executor};
use super::engines::engine;
use super::lifecycle::execute_run;
use super::progress::{self, Progress};
use crate::manifest::algorithms::Engine;
use crate::store::{RunRecord, RunState};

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
