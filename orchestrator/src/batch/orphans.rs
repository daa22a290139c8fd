//! Runs a dead evalctl left behind: telling them apart from runs another
//! evalctl is running now, and stopping what is left of their runners before
//! the run is tried again (`evalctl run`, and `evalctl exec-run` on a Slurm
//! node). Nothing a run starts may outlive it, even when evalctl itself died.

use std::time::Duration;

use crate::exec;
use crate::store::{self, RunRecord, RunState};

/// Stop the runner a dead evalctl left behind (a stale `running` record, or
/// a `planned` one whose owner died: killed between the runner's spawn and
/// the record of its pid): its process group leader, if it is still the same
/// process, and — for the local engine — every process on this host that
/// carries the run's `EVALCTL_RUN_KEY` (the runner when no pid was recorded,
/// and helpers that left the group with `setsid`).
pub(crate) fn stop_orphan_runner(record: &RunRecord) {
    let same_host = record
        .details
        .get("runner_host")
        .and_then(|v| v.as_str())
        .is_none_or(|h| h == store::lock::hostname());
    if let (Some(pid), Some(ticks), true) = (
        record.runner_pid,
        record
            .details
            .get("runner_start_ticks")
            .and_then(|v| v.as_u64()),
        same_host,
    ) {
        if store::lock::process_start_ticks(pid) == Some(ticks) {
            let pg = nix::unistd::Pid::from_raw(pid as i32);
            let _ = nix::sys::signal::killpg(pg, nix::sys::signal::Signal::SIGKILL);
            for _ in 0..200 {
                if exec::local::group_members(pid).0.is_empty()
                    && store::lock::process_start_ticks(pid) != Some(ticks)
                {
                    break;
                }
                std::thread::sleep(Duration::from_millis(10));
            }
        }
    }
    let owner_here = record
        .owner
        .as_ref()
        .is_none_or(|o| o.host == store::lock::hostname());
    if record.executor != "local" || !owner_here {
        return;
    }
    for _ in 0..200 {
        let left = exec::contain::processes_with_run_key(&record.run_key);
        if left.is_empty() {
            break;
        }
        for p in left {
            // The start time names the process: a pid reused since the scan
            // is not signalled.
            if store::lock::process_start_ticks(p.pid) == Some(p.start) {
                let _ = nix::sys::signal::kill(
                    nix::unistd::Pid::from_raw(p.pid as i32),
                    nix::sys::signal::Signal::SIGKILL,
                );
            }
        }
        std::thread::sleep(Duration::from_millis(10));
    }
}

/// A record a dead evalctl left while it owned the run: `running`, or
/// `planned` with an owner (set right before the spawn, cleared when the
/// run ends), whose owner process is gone from this host.
pub(crate) fn left_by_dead_owner(record: &RunRecord) -> bool {
    match record.state {
        RunState::Running => true,
        RunState::Planned => record
            .owner
            .as_ref()
            .is_some_and(|o| o.liveness() == store::Liveness::Dead),
        _ => false,
    }
}
