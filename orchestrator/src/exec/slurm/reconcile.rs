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

use chrono::Utc;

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

/// Reconcile the run in `run_dir`, task `task_id` of array job `job_id`,
/// with Slurm's record of it (`None` when the controller does not know the
/// job). With `write == false` nothing is saved: the result says what the
/// run's state is (or would be marked) — used right before a submission,
/// when the records were just re-planned and only "is a task still going to
/// run exec-run here?" matters.
///
/// The caller passes the task of the *latest* batch that lists the run
/// directory (`reconcile_root` in slurm.rs): a finished task of an older job
/// says nothing about a run that was submitted again since.
pub fn reconcile_run(
    run_dir: &Path,
    job_id: u64,
    task_id: u32,
    task: Option<&TaskInfo>,
    write: bool,
) -> Result<Reconciled, StoreError> {
    let mut record = RunRecord::load(run_dir)?;
    let slurm = task.map(|t| t.state.clone());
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
            write,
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
    // A shell runner whose child Slurm killed exits 128 + the signal before
    // the shell's own signal is delivered: exec-run saw an exit code, not a
    // signal, and recorded `failed`. It is the same stop as `crashed`.
    let signalled = record.state == RunState::Crashed
        || (record.state == RunState::Failed && shell_reported_slurm_signal(&record));
    let target = if record.state.is_final() {
        match (&record.state, &t.state) {
            (_, SlurmState::Timeout | SlurmState::Deadline)
                if signalled || record.state == RunState::Interrupted =>
            {
                Some(RunState::TimedOut)
            }
            (_, SlurmState::OutOfMemory) if signalled || record.state == RunState::Interrupted => {
                Some(RunState::OomKilled)
            }
            // scancel signals the runner directly too: a runner "killed by
            // SIGTERM" that nobody in exec-run sent is the cancellation.
            (_, SlurmState::Cancelled | SlurmState::Preempted) if signalled => {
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
        write,
    )?;
    Ok(Reconciled {
        state: record.state,
        slurm,
        marked: true,
        finished: true,
    })
}

/// The runner exited with 128 + SIGTERM or 128 + SIGKILL — the signals
/// Slurm sends a task it stops (time limit, memory limit, scancel), as a
/// shell reports a child they killed.
fn shell_reported_slurm_signal(record: &RunRecord) -> bool {
    record
        .exit
        .as_ref()
        .and_then(|e| e.code)
        .is_some_and(|c| c == 128 + libc::SIGTERM || c == 128 + libc::SIGKILL)
}

#[allow(clippy::too_many_arguments)]
fn mark(
    record: &mut RunRecord,
    run_dir: &Path,
    state: RunState,
    message: String,
    job_id: u64,
    task_id: u32,
    task: Option<&TaskInfo>,
    write: bool,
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
    if write {
        record.save(run_dir)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::manifest::algorithms::{Alignment, Limits};
    use crate::signals::ladder::SignalLadder;
    use crate::store::{Invocation, RunSpec};

    fn spec() -> RunSpec {
        RunSpec {
            algorithm: "a".into(),
            build_identity: "local:x".into(),
            params_hash: "p".into(),
            parameters: Default::default(),
            dataset: "d".into(),
            sequence: "s".into(),
            sequence_sha256: "h".into(),
            trial: 0,
            sequence_dir: "/nonexistent".into(),
            sequence_duration_s: 1.0,
            invocation: Invocation::Local {
                command: vec!["/bin/true".into()],
                env: Default::default(),
            },
            timeout_s: 60.0,
            idle_s: None,
            ladder: SignalLadder::default(),
            limits: Limits::default(),
            alignment: Alignment::Sim3,
            analysis: Default::default(),
        }
    }

    fn task(state: SlurmState, reason: &str) -> TaskInfo {
        TaskInfo {
            array_job_id: 7,
            task_id: 2,
            job_id: 9,
            job_name: "evalctl-b".into(),
            state,
            reason: reason.into(),
            exit_code: Some(0),
            exit_signal: Some(15),
            node: Some("n1".into()),
            start_time: None,
            end_time: None,
        }
    }

    /// A run dir holding a record in `state`.
    fn run_in(state: RunState) -> (tempfile::TempDir, ()) {
        let dir = tempfile::tempdir().expect("tempdir");
        let mut r = RunRecord::planned("k".into(), spec(), "slurm");
        r.state = state;
        r.save(dir.path()).expect("save");
        (dir, ())
    }

    fn after(dir: &Path) -> RunRecord {
        RunRecord::load(dir).expect("load")
    }

    #[test]
    fn final_record_wins_over_completed() {
        let (d, ()) = run_in(RunState::Failed);
        let r = reconcile_run(
            d.path(),
            7,
            2,
            Some(&task(SlurmState::Completed, "None")),
            true,
        )
        .expect("reconcile");
        assert_eq!(
            (r.state, r.marked, r.finished),
            (RunState::Failed, false, true)
        );
        assert_eq!(after(d.path()).state, RunState::Failed);
    }

    #[test]
    fn never_started_cancelled_task_is_interrupted() {
        let (d, ()) = run_in(RunState::Planned);
        let r = reconcile_run(
            d.path(),
            7,
            2,
            Some(&task(SlurmState::Cancelled, "None")),
            true,
        )
        .expect("reconcile");
        assert_eq!((r.state, r.marked), (RunState::Interrupted, true));
        let rec = after(d.path());
        assert_eq!(rec.state, RunState::Interrupted);
        assert_eq!(rec.execution_state, Some(RunState::Interrupted));
        assert_eq!(rec.details["slurm_job_id"], 7);
        assert_eq!(rec.details["slurm_state"], "CANCELLED");
        assert_eq!(rec.details["slurm_node"], "n1");
        assert!(rec.message.as_deref().is_some_and(|m| m.contains("7_2")));
    }

    #[test]
    fn slurm_time_limit_overrides_interrupted_and_crashed() {
        for before in [RunState::Interrupted, RunState::Crashed, RunState::Running] {
            let (d, ()) = run_in(before);
            let r = reconcile_run(
                d.path(),
                7,
                2,
                Some(&task(SlurmState::Timeout, "TimeLimit")),
                true,
            )
            .expect("reconcile");
            assert_eq!(r.state, RunState::TimedOut, "from {before}");
            assert_eq!(after(d.path()).state, RunState::TimedOut);
        }
        let (d, ()) = run_in(RunState::Crashed);
        let r = reconcile_run(
            d.path(),
            7,
            2,
            Some(&task(SlurmState::Cancelled, "None")),
            true,
        )
        .expect("reconcile");
        assert_eq!(r.state, RunState::Interrupted);
        let (d, ()) = run_in(RunState::Interrupted);
        let r = reconcile_run(
            d.path(),
            7,
            2,
            Some(&task(SlurmState::OutOfMemory, "OutOfMemory")),
            true,
        )
        .expect("reconcile");
        assert_eq!(r.state, RunState::OomKilled);
        assert!(after(d.path()).oom_killed);
    }

    /// `sh -c 'sleep 600'` under Slurm's time limit: Slurm signals the
    /// shell and `sleep`; when `sleep` dies first the shell exits 143 and
    /// exec-run records `failed`. A runner that failed by
    /// itself (exit 3) stays failed whatever Slurm says afterwards.
    #[test]
    fn shell_exit_128_plus_slurm_signal_is_the_slurm_stop() {
        let cases = [
            (143, SlurmState::Timeout, RunState::TimedOut),
            (137, SlurmState::Timeout, RunState::TimedOut),
            (143, SlurmState::Deadline, RunState::TimedOut),
            (137, SlurmState::OutOfMemory, RunState::OomKilled),
            (143, SlurmState::Cancelled, RunState::Interrupted),
            (3, SlurmState::Timeout, RunState::Failed),
            (3, SlurmState::Cancelled, RunState::Failed),
            (143, SlurmState::Completed, RunState::Failed),
            (143, SlurmState::Failed, RunState::Failed),
        ];
        for (code, slurm, want) in cases {
            let dir = tempfile::tempdir().expect("tempdir");
            let mut r = RunRecord::planned("k".into(), spec(), "slurm");
            r.state = RunState::Failed;
            r.exit = Some(crate::store::ExitStatus {
                code: Some(code),
                signal: None,
                signal_name: None,
            });
            r.save(dir.path()).expect("save");
            let got = reconcile_run(dir.path(), 7, 2, Some(&task(slurm.clone(), "x")), true)
                .expect("reconcile");
            assert_eq!(got.state, want, "exit {code}, Slurm {slurm}");
            assert_eq!(after(dir.path()).state, want, "exit {code}, Slurm {slurm}");
        }
    }

    #[test]
    fn active_task_changes_nothing() {
        let (d, ()) = run_in(RunState::Running);
        let r = reconcile_run(
            d.path(),
            7,
            2,
            Some(&task(SlurmState::Running, "None")),
            true,
        )
        .expect("reconcile");
        assert_eq!(
            (r.state, r.marked, r.finished),
            (RunState::Running, false, false)
        );
        let (d, ()) = run_in(RunState::Planned);
        let r = reconcile_run(
            d.path(),
            7,
            2,
            Some(&task(SlurmState::Pending, "Priority")),
            true,
        )
        .expect("reconcile");
        assert_eq!((r.state, r.finished), (RunState::Planned, false));
    }

    #[test]
    fn job_gone_marks_only_unfinished_records() {
        let (d, ()) = run_in(RunState::Running);
        let r = reconcile_run(d.path(), 7, 2, None, true).expect("reconcile");
        assert_eq!(
            (r.state, r.marked, r.finished),
            (RunState::Interrupted, true, true)
        );
        let (d, ()) = run_in(RunState::Analysed);
        let r = reconcile_run(d.path(), 7, 2, None, true).expect("reconcile");
        assert_eq!((r.state, r.marked), (RunState::Analysed, false));
    }

    #[test]
    fn probe_without_write_leaves_the_record() {
        let (d, ()) = run_in(RunState::Planned);
        let r = reconcile_run(
            d.path(),
            7,
            2,
            Some(&task(SlurmState::Cancelled, "None")),
            false,
        )
        .expect("reconcile");
        assert_eq!(
            (r.state, r.marked, r.finished),
            (RunState::Interrupted, true, true)
        );
        assert_eq!(after(d.path()).state, RunState::Planned);
    }
}
