//! Classification: one mapping from a run's outcome to its state, with the
//! sentence run.json's `message` gives, the same for every engine.

use std::path::Path;

use super::contract::RunOutcome;
use crate::store::{self, ExitStatus, RunState, StopReason};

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

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeMap;

    use chrono::Utc;
    use nix::sys::signal::Signal;

    use crate::exec::sample;
    use crate::signals::ladder::{self, SignalSent};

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
