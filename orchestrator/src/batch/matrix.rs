//! Stage 4 of a batch: plan the matrix algorithms × sequences × trials (run
//! keys, run directories) and decide for each run, from the record already
//! in the results tree, whether it runs, is only analysed or is skipped
//! (resume, `--force`, `--retry-failed`). Outside a dry run this stage takes
//! the results lock, held by [`Planned`] until the batch ends, so no other
//! evalctl changes the records between the decisions and the execution.

use std::path::PathBuf;

use super::prepare::PreparedAlgorithms;
use super::resolve::Resolved;
use super::sequences::Sequences;
use crate::exec;
use crate::plan::{self, Decision, Mode, PlannedRun};
use crate::store::{scan, ResultsLock, RunRecord, StoreError};

/// The record a planned run already has: none, or what reading it gave.
pub type ExistingRecord = Option<Result<RunRecord, StoreError>>;

/// The planned matrix and what happens to each of its runs.
pub struct Planned {
    /// The runs of the sequences at hand, in plan order.
    pub runs: Vec<PlannedRun>,
    /// The record each of `runs` already has (none for a run whose key waits
    /// for the fetch, [`plan::AFTER_FETCH`]).
    pub existing: Vec<ExistingRecord>,
    /// What happens to each of `runs`.
    pub decisions: Vec<Decision>,
    /// The runs of sequences that could not be fetched, with placeholder
    /// keys ([`plan::UNAVAILABLE`]).
    pub unavailable: Vec<PlannedRun>,
    /// The directories of `runs` that have one (all but those waiting for
    /// the fetch), in plan order.
    pub dirs: Vec<PathBuf>,
    /// Held from the resume scan to the end of the batch (not in a dry run).
    pub(super) lock: Option<ResultsLock>,
}

/// Plan the batch (see the module documentation).
pub fn plan(
    r: &Resolved,
    prepared: &PreparedAlgorithms,
    sequences: &Sequences,
) -> anyhow::Result<Planned> {
    let a = &r.args;
    let runs = plan::plan(
        &r.manifest,
        &a.algo,
        &sequences.found,
        a.trials,
        &prepared.by_name,
        &r.results,
    )?;
    let unavailable_infos: Vec<plan::SequenceInfo> = sequences
        .unavailable
        .iter()
        .map(|u| {
            plan::SequenceInfo::pending(
                &u.dir.dataset,
                &u.dir.sequence,
                &u.dir.path,
                u.dir.tags.clone(),
                Some(plan::UNAVAILABLE.to_string()),
            )
        })
        .collect();
    let unavailable = plan::plan(
        &r.manifest,
        &a.algo,
        &unavailable_infos,
        a.trials,
        &prepared.by_name,
        &r.results,
    )?;
    let lock = if a.dry_run {
        None
    } else {
        Some(ResultsLock::acquire(&r.results)?)
    };
    if !a.dry_run {
        reconcile_slurm(r);
    }
    let (dirs, existing) = existing_records(&runs);
    let mode = if a.force {
        Mode::Force
    } else if a.retry_failed {
        Mode::RetryFailed
    } else {
        Mode::Resume
    };
    let decisions = existing
        .iter()
        .map(|e| plan::decide(e.as_ref(), mode))
        .collect();
    Ok(Planned {
        runs,
        existing,
        decisions,
        unavailable,
        dirs,
        lock,
    })
}

/// Runs of earlier Slurm jobs whose task ended without a final run.json
/// (cancelled while pending, time limit, node lost) are marked first, so the
/// decisions see them as the failures they are.
fn reconcile_slurm(r: &Resolved) {
    if !r.results.join(".slurm").is_dir() {
        return;
    }
    match exec::slurm::reconcile_root(&exec::slurm::SlurmClient::default(), &r.results) {
        Ok(report) => report
            .warnings
            .iter()
            .for_each(|w| eprintln!("evalctl: {w}")),
        Err(e) => eprintln!("evalctl: cannot ask Slurm about earlier jobs: {e:#}"),
    }
}

/// The directories of `runs` that have one and the record each run already
/// has, read in one parallel scan.
fn existing_records(runs: &[PlannedRun]) -> (Vec<PathBuf>, Vec<ExistingRecord>) {
    // A run whose key waits for the fetch has no directory yet (dry run only).
    let dirs: Vec<PathBuf> = runs
        .iter()
        .filter(|p| !waits_for_fetch(p))
        .map(|p| p.dir.clone())
        .collect();
    let mut found = scan::load_many(&dirs).into_iter();
    let existing = runs
        .iter()
        .map(|p| {
            if waits_for_fetch(p) {
                None
            } else {
                found.next().flatten()
            }
        })
        .collect();
    (dirs, existing)
}

/// A run of a sequence a dry run has not fetched, whose key the fetch tells.
pub fn waits_for_fetch(p: &PlannedRun) -> bool {
    p.key == plan::AFTER_FETCH
}
