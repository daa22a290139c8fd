//! Stage 6 of a batch: its outcome, read from the records on disk (the
//! source of truth, whatever the executor reported) — the one-line summary
//! `evalctl run` prints and the verdict its exit code tells.
//!
//! Exit codes: 0 when every run ended `succeeded*` (analysed or not), 1 when
//! some run ended in a failure state or could not be made (`unavailable`), 130
//! when evalctl was interrupted.

use std::collections::BTreeMap;
use std::path::PathBuf;
use std::process::ExitCode;

use super::execute::{Ending, Executed};
use crate::store::{scan, RunState};

/// How a batch (or a single run) ended, as its exit code tells it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    /// Every run succeeded (or there was nothing to do, or it was a dry run
    /// or a detached submission): exit 0.
    Succeeded,
    /// Some run ended in a failure state or could not be made: exit 1.
    SomeFailed,
    /// evalctl was interrupted, or a run ended `interrupted`: exit 130.
    Interrupted,
}

impl Verdict {
    /// The verdict on runs that ended in `states`.
    pub fn of(states: &[RunState], interrupted: bool) -> Verdict {
        if interrupted || states.contains(&RunState::Interrupted) {
            Verdict::Interrupted
        } else if states.iter().any(|s| !s.is_success()) {
            Verdict::SomeFailed
        } else {
            Verdict::Succeeded
        }
    }

    pub fn exit_code(self) -> ExitCode {
        match self {
            Verdict::Succeeded => ExitCode::SUCCESS,
            Verdict::SomeFailed => ExitCode::from(1),
            Verdict::Interrupted => ExitCode::from(130),
        }
    }
}

/// The exit code of runs that ended in `states` ([`Verdict::of`]).
pub(crate) fn exit_for(states: &[RunState], interrupted: bool) -> ExitCode {
    Verdict::of(states, interrupted).exit_code()
}

/// What a batch ended with.
#[derive(Debug, Clone)]
pub struct Summary {
    pub verdict: Verdict,
    /// Every run directory this configuration plans (in plan order, executed
    /// or not), so callers such as `evalctl demo` and `evalctl nightly` can
    /// summarise exactly them and not runs an earlier configuration left.
    pub planned: Vec<PathBuf>,
}

impl Summary {
    pub fn exit_code(&self) -> ExitCode {
        self.verdict.exit_code()
    }
}

/// Read the outcome of `executed`, print its one-line summary on stderr and
/// give the verdict.
pub fn summarise(executed: Executed) -> Summary {
    let Executed {
        results,
        planned_dirs,
        unavailable,
        ending,
        _lock,
    } = executed;
    let unavailable_states = vec![RunState::Unavailable; unavailable];
    let verdict = match ending {
        Ending::NothingToDo if unavailable == 0 => {
            eprintln!("evalctl: nothing to do: every planned run already succeeded");
            Verdict::Succeeded
        }
        Ending::NothingToDo => {
            eprintln!(
                "evalctl: {unavailable} run(s): {unavailable} unavailable (their sequences could not be fetched) — results in {}",
                results.display()
            );
            Verdict::of(&unavailable_states, false)
        }
        Ending::Detached => Verdict::Succeeded,
        Ending::Ran { dirs, interrupted } => {
            let mut states: Vec<RunState> = scan::load_many(&dirs)
                .into_iter()
                .map(|r| match r {
                    Some(Ok(rec)) => rec.state,
                    _ => RunState::Failed,
                })
                .collect();
            states.extend(unavailable_states);
            let mut counts: BTreeMap<RunState, usize> = BTreeMap::new();
            for s in &states {
                *counts.entry(*s).or_default() += 1;
            }
            let summary: Vec<String> = counts.iter().map(|(s, n)| format!("{n} {s}")).collect();
            eprintln!(
                "evalctl: {} run(s): {} — results in {}",
                states.len(),
                summary.join(", "),
                results.display()
            );
            Verdict::of(&states, interrupted)
        }
    };
    Summary {
        verdict,
        planned: planned_dirs,
    }
}
