//! Reconciliation: Slurm's view of a task + the run directory → the run state.
//!
//! The run directory is the truth. `evalctl exec-run` on the node writes
//! run.json at every state change and a final state before it exits, so:
//!
//! - a **final** run.json is kept as it is, whatever Slurm says — a task that
//!   COMPLETED but whose run.json says `failed` is failed. One refinement:
//!   when Slurm itself stopped the task (time limit, memory limit, scancel),
//!   it signals every process of the task — exec-run and the runner alike —
//!   so exec-run recorded `interrupted` (it saw a SIGTERM) or `crashed` (the
//!   runner died of a signal exec-run did not send). Slurm knows the cause:
//!   TIMEOUT → `timed_out`, OUT_OF_MEMORY → `oom_killed`, CANCELLED or
//!   PREEMPTED → `interrupted`. Any other final record is kept;
//! - a **non-final** run.json (`planned`, `running`) of a task Slurm reports
//!   finished means exec-run never started (cancelled while pending) or was
//!   killed before it could write (time limit, node failure, SIGKILL after
//!   KillWait): evalctl marks it from the Slurm state
//!   ([`SlurmState::run_state_without_record`]);
//! - a non-final run.json whose job the controller no longer knows (it aged
//!   out after `MinJobAge`, or the controller lost its state) will never be
//!   finished by anybody: it is marked `interrupted`, so a resume runs it again.
//!
//! The Slurm state is read *before* run.json, and Slurm declares a task
//! finished only after its processes exited, so a final write by exec-run is
//! never missed. evalctl writes run.json only for tasks that have ended —
//! never while exec-run may still be writing it.

use std::path::Path;

use chrono::{DateTime, Utc};

use super::client::TaskInfo;
use super::state::SlurmState;
use crate::store::{RunRecord, RunState, StoreError};

/// What reconciliation decided for one run.
#[derive(Debug, Clone, PartialEq)]
pub struct Reconciled {
    /// The run's state now (after any mark).
    pub state: RunState,
    /// Slurm's state of the task (`None`: the job is no longer known).
    pub slurm: Option<SlurmState>,
    /// evalctl rewrote run.json.
    pub marked: bool,
    /// The task is over (Slurm finished it, or the job is gone).
    pub finished: bool,
}

/// Reconcile the run in `run_dir`, task `task_id` of array job `job_id`
/// submitted at `submitted_at`, with Slurm's record of it (`None` when the
/// controller does not know the job).
///
/// A record planned *after* the submission belongs to a newer attempt (a
/// resume re-planned it): a finished task of the older job says nothing
/// about it and never marks it. A task that is still pending or running is
/// reported as not finished in any case — it will start `exec-run` on the
/// directory, so the run must not be submitted again.
pub fn reconcile_run(
    run_dir: &Path,
    job_id: u64,
    task_id: u32,
    submitted_at: DateTime<Utc>,
    task: Option<&TaskInfo>,
) -> Result<Reconciled, StoreError> {
    let mut record = RunRecord::load(run_dir)?;
    let slurm = task.map(|t| t.state.clone());
    let superseded = record
        .timings
        .planned_at
        .is_some_and(|planned| planned > submitted_at);
    if superseded && task.is_none_or(|t| t.state.is_finished()) {
        return Ok(Reconciled {
            state: record.state,
            slurm,
            marked: false,
            finished: true,
        });
    }
    let Some(t) = task else {
        if record.state.is_final() {
            return Ok(Reconciled {
                state: record.state,
                slurm,
                marked: false,
                finished: true,
            });
        }
        let message = format!(
            "Slurm job {job_id}_{task_id} is no longer known to slurmctld and the run wrote no final state (was {})",
            record.state
        );
        mark(
            &mut record,
            run_dir,
            RunState::Interrupted,
            message,
            job_id,
            task_id,
            None,
        )?;
        return Ok(Reconciled {
            state: record.state,
            slurm,
            marked: true,
            finished: true,
        });
    };
    if !t.state.is_finished() {
        let state = if record.state.is_final() {
            record.state
        } else {
            t.state.run_state_without_record()
        };
        return Ok(Reconciled {
            state,
            slurm,
            marked: false,
            finished: false,
        });
    }
    let exit = match (t.exit_code, t.exit_signal) {
        (Some(c), Some(s)) => format!("ExitCode={c}:{s}"),
        _ => "ExitCode=?".to_string(),
    };
    let slurm_text = format!(
        "Slurm task {job_id}_{task_id} ended {} (Reason={}, {exit})",
        t.state, t.reason
    );
    let target = if record.state.is_final() {
        match (&record.state, &t.state) {
            (
                RunState::Interrupted | RunState::Crashed,
                SlurmState::Timeout | SlurmState::Deadline,
            ) => Some(RunState::TimedOut),
            (RunState::Interrupted | RunState::Crashed, SlurmState::OutOfMemory) => {
                Some(RunState::OomKilled)
            }
            // scancel signals the runner directly too: a runner "killed by
            // SIGTERM" that nobody in exec-run sent is the cancellation.
            (RunState::Crashed, SlurmState::Cancelled | SlurmState::Preempted) => {
                Some(RunState::Interrupted)
            }
            _ => None,
        }
    } else {
        Some(t.state.run_state_without_record())
    };
    let Some(target) = target else {
        return Ok(Reconciled {
            state: record.state,
            slurm,
            marked: false,
            finished: true,
        });
    };
    let message = if record.state.is_final() {
        format!("{slurm_text}; exec-run had recorded {}", record.state)
    } else {
        format!("{slurm_text} before exec-run wrote a final state")
    };
    mark(
        &mut record,
        run_dir,
        target,
        message,
        job_id,
        task_id,
        Some(t),
    )?;
    Ok(Reconciled {
        state: record.state,
        slurm,
        marked: true,
        finished: true,
    })
}

fn mark(
    record: &mut RunRecord,
    run_dir: &Path,
    state: RunState,
    message: String,
    job_id: u64,
    task_id: u32,
    task: Option<&TaskInfo>,
) -> Result<(), StoreError> {
    record.state = state;
    record.execution_state = Some(state);
    record.message = Some(message);
    record.owner = None;
    record.oom_killed = state == RunState::OomKilled;
    if record.timings.ended_at.is_none() {
        record.timings.ended_at = Some(Utc::now());
    }
    let d = &mut record.details;
    d.insert("slurm_job_id".into(), job_id.into());
    d.insert("slurm_task_id".into(), task_id.into());
    if let Some(t) = task {
        d.insert("slurm_state".into(), t.state.as_str().into());
        d.insert("slurm_reason".into(), t.reason.clone().into());
        if let Some(n) = &t.node {
            d.insert("slurm_node".into(), n.clone().into());
        }
    }
    record.save(run_dir)
}
