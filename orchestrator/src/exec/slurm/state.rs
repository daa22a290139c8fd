//! Slurm job states and how they map onto run states.
//!
//! Slurm reports a job's state as an upper-case word (`JobState=` in
//! `scontrol show job -o`, `%T` in `squeue`), see `man squeue`, "JOB STATE
//! CODES". A state can carry a suffix flag (`CANCELLED by 0`, `COMPLETING`),
//! and newer versions add states; unknown words are kept as
//! [`SlurmState::Other`] and treated as still active, so evalctl never marks a
//! run from a state it does not understand.
//!
//! The mapping ([`SlurmState::run_state_without_record`]) is only used for
//! what the run directory cannot say by itself: `run.json` is the truth
//! whenever `evalctl exec-run` managed to write a final state there (see
//! reconcile.rs).

use std::fmt;

use crate::store::RunState;

/// The state of one array task as Slurm reports it.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum SlurmState {
    Pending,
    Configuring,
    Running,
    Completing,
    Suspended,
    Requeued,
    Resizing,
    Completed,
    Failed,
    Cancelled,
    Timeout,
    NodeFail,
    OutOfMemory,
    Preempted,
    BootFail,
    Deadline,
    /// A word this evalctl does not know (kept verbatim).
    Other(String),
}

impl SlurmState {
    /// Parse `JobState=` / `%T` text; a trailing "by 0" (`CANCELLED by 0`) is ignored.
    pub fn parse(text: &str) -> SlurmState {
        let word = text.split_whitespace().next().unwrap_or("");
        match word.to_ascii_uppercase().as_str() {
            "PENDING" | "PD" => SlurmState::Pending,
            "CONFIGURING" | "CF" => SlurmState::Configuring,
            "RUNNING" | "R" => SlurmState::Running,
            "COMPLETING" | "CG" => SlurmState::Completing,
            "SUSPENDED" | "S" => SlurmState::Suspended,
            "REQUEUED" | "REQUEUE_HOLD" | "REQUEUE_FED" | "RQ" => SlurmState::Requeued,
            "RESIZING" | "RS" => SlurmState::Resizing,
            "COMPLETED" | "CD" => SlurmState::Completed,
            "FAILED" | "F" => SlurmState::Failed,
            "CANCELLED" | "CA" => SlurmState::Cancelled,
            "TIMEOUT" | "TO" => SlurmState::Timeout,
            "NODE_FAIL" | "NF" => SlurmState::NodeFail,
            "OUT_OF_MEMORY" | "OOM" => SlurmState::OutOfMemory,
            "PREEMPTED" | "PR" => SlurmState::Preempted,
            "BOOT_FAIL" | "BF" => SlurmState::BootFail,
            "DEADLINE" | "DL" => SlurmState::Deadline,
            _ => SlurmState::Other(word.to_string()),
        }
    }

    /// The task has ended; Slurm will not run it again by itself.
    pub fn is_finished(&self) -> bool {
        matches!(
            self,
            SlurmState::Completed
                | SlurmState::Failed
                | SlurmState::Cancelled
                | SlurmState::Timeout
                | SlurmState::NodeFail
                | SlurmState::OutOfMemory
                | SlurmState::Preempted
                | SlurmState::BootFail
                | SlurmState::Deadline
        )
    }

    /// The task holds (or is about to hold) a node.
    pub fn is_running(&self) -> bool {
        matches!(
            self,
            SlurmState::Running | SlurmState::Completing | SlurmState::Configuring
        )
    }

    /// The run state a task in this Slurm state implies when its `run.json`
    /// holds no final state (exec-run never started, or was killed before it
    /// could write one).
    ///
    /// - PENDING and friends → `planned`, RUNNING → `running` (nothing to mark yet);
    /// - TIMEOUT / DEADLINE → `timed_out` (Slurm's per-task limit hit);
    /// - OUT_OF_MEMORY → `oom_killed`;
    /// - CANCELLED (scancel, or Ctrl-C in evalctl), PREEMPTED, NODE_FAIL,
    ///   BOOT_FAIL → `interrupted`: the run itself did nothing wrong, so a
    ///   resume runs it again;
    /// - FAILED → `crashed`: the task script or exec-run died without a record
    ///   (e.g. evalctl missing on the node) — not the algorithm's exit status;
    /// - COMPLETED without a final record → `crashed` as well: exec-run always
    ///   writes one before exiting 0, so its absence is a fault.
    pub fn run_state_without_record(&self) -> RunState {
        match self {
            SlurmState::Pending
            | SlurmState::Configuring
            | SlurmState::Suspended
            | SlurmState::Requeued
            | SlurmState::Resizing => RunState::Planned,
            SlurmState::Running | SlurmState::Completing => RunState::Running,
            SlurmState::Timeout | SlurmState::Deadline => RunState::TimedOut,
            SlurmState::OutOfMemory => RunState::OomKilled,
            SlurmState::Cancelled
            | SlurmState::Preempted
            | SlurmState::NodeFail
            | SlurmState::BootFail => RunState::Interrupted,
            SlurmState::Failed | SlurmState::Completed => RunState::Crashed,
            SlurmState::Other(_) => RunState::Running,
        }
    }

    /// The Slurm spelling (`NODE_FAIL`).
    pub fn as_str(&self) -> &str {
        match self {
            SlurmState::Pending => "PENDING",
            SlurmState::Configuring => "CONFIGURING",
            SlurmState::Running => "RUNNING",
            SlurmState::Completing => "COMPLETING",
            SlurmState::Suspended => "SUSPENDED",
            SlurmState::Requeued => "REQUEUED",
            SlurmState::Resizing => "RESIZING",
            SlurmState::Completed => "COMPLETED",
            SlurmState::Failed => "FAILED",
            SlurmState::Cancelled => "CANCELLED",
            SlurmState::Timeout => "TIMEOUT",
            SlurmState::NodeFail => "NODE_FAIL",
            SlurmState::OutOfMemory => "OUT_OF_MEMORY",
            SlurmState::Preempted => "PREEMPTED",
            SlurmState::BootFail => "BOOT_FAIL",
            SlurmState::Deadline => "DEADLINE",
            SlurmState::Other(s) => s,
        }
    }
}

impl fmt::Display for SlurmState {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_every_documented_state_and_suffixes() {
        let cases = [
            ("PENDING", SlurmState::Pending),
            ("RUNNING", SlurmState::Running),
            ("COMPLETED", SlurmState::Completed),
            ("FAILED", SlurmState::Failed),
            ("CANCELLED by 0", SlurmState::Cancelled),
            ("TIMEOUT", SlurmState::Timeout),
            ("NODE_FAIL", SlurmState::NodeFail),
            ("OUT_OF_MEMORY", SlurmState::OutOfMemory),
            ("PREEMPTED", SlurmState::Preempted),
            ("CG", SlurmState::Completing),
        ];
        for (text, want) in cases {
            assert_eq!(SlurmState::parse(text), want, "{text}");
        }
        assert_eq!(
            SlurmState::parse("SPECIAL_EXIT"),
            SlurmState::Other("SPECIAL_EXIT".into())
        );
    }

    #[test]
    fn mapping_of_finished_states() {
        use RunState::*;
        let cases = [
            (SlurmState::Pending, Planned, false),
            (SlurmState::Running, Running, false),
            (SlurmState::Completed, Crashed, true),
            (SlurmState::Failed, Crashed, true),
            (SlurmState::Cancelled, Interrupted, true),
            (SlurmState::Timeout, TimedOut, true),
            (SlurmState::NodeFail, Interrupted, true),
            (SlurmState::OutOfMemory, OomKilled, true),
            (SlurmState::Preempted, Interrupted, true),
            (SlurmState::Other("X".into()), Running, false),
        ];
        for (s, want, finished) in cases {
            assert_eq!(s.run_state_without_record(), want, "{s}");
            assert_eq!(s.is_finished(), finished, "{s}");
        }
    }
}
