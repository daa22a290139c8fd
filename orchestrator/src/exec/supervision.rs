//! Supervision: the loop every engine uses to follow a started run
//! ([`supervise`]) — the timeout, the idle watchdog on the run's outputs
//! ([`OutputWatch`]), cancellation, the memory limit, the CPU/memory time
//! series — and the signal ladder it climbs on a [`Supervised`] run.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use chrono::{DateTime, Utc};
use nix::sys::signal::Signal;

use super::contract::{CancelToken, StopPolicy};
use super::sample;
use crate::signals::ladder::{self, LadderTarget, SignalLadder, SignalSent};
use crate::store::{self, ExitStatus, StopReason};

/// A running run as [`supervise`] sees it.
pub trait Supervised: LadderTarget {
    /// Wait up to `timeout` for the run to end; `Some(status)` once it ended.
    fn poll_exit(&mut self, timeout: Duration) -> Option<ExitStatus>;
    /// Current resident memory of the whole run in bytes, when measurable.
    fn memory_bytes(&mut self) -> Option<u64> {
        None
    }
    /// True once the engine's own memory limit struck (local: the kernel's
    /// OOM killer in the run's cgroup): the run is then stopped at once.
    fn memory_limit_hit(&mut self) -> bool {
        false
    }
    /// Cumulative CPU seconds and current memory of the whole run, for the
    /// time series ([`sample::Series`]).
    fn usage(&mut self) -> sample::Usage {
        sample::Usage {
            cpu_s: None,
            memory_bytes: self.memory_bytes(),
        }
    }
}

/// The files whose growth means "the runner is alive" for the idle watchdog.
pub const WATCHED_OUTPUTS: [&str; 5] = [
    store::POSES_TXT,
    store::KEYFRAMES_TXT,
    store::TIMING_TXT,
    store::STDOUT_LOG,
    store::STDERR_LOG,
];

/// Watches the run directory's outputs for growth (size or mtime change).
#[derive(Debug)]
pub struct OutputWatch {
    dir: PathBuf,
    last: Vec<Option<(u64, std::time::SystemTime)>>,
    last_growth: Instant,
    poses_changed: Option<Instant>,
}

impl OutputWatch {
    pub fn new(run_dir: &Path) -> Self {
        let mut w = OutputWatch {
            dir: run_dir.to_path_buf(),
            last: vec![None; WATCHED_OUTPUTS.len()],
            last_growth: Instant::now(),
            poses_changed: None,
        };
        w.check();
        w.last_growth = Instant::now();
        w
    }

    /// Stat the outputs; record growth.
    pub fn check(&mut self) {
        let now = Instant::now();
        for (i, name) in WATCHED_OUTPUTS.iter().enumerate() {
            let cur = std::fs::metadata(self.dir.join(name))
                .ok()
                .map(|m| (m.len(), m.modified().unwrap_or(std::time::UNIX_EPOCH)));
            if cur != self.last[i] {
                if cur.is_some() {
                    self.last_growth = now;
                    if i == 0 {
                        self.poses_changed = Some(now);
                    }
                }
                self.last[i] = cur;
            }
        }
    }

    /// Time since any output last grew.
    pub fn idle(&self) -> Duration {
        self.last_growth.elapsed()
    }

    /// Time since poses.txt last changed (`None`: it does not exist).
    pub fn poses_idle(&self) -> Option<Duration> {
        self.last[0].map(|_| self.poses_changed.map(|t| t.elapsed()).unwrap_or_default())
    }
}

/// What [`supervise`] observed.
#[derive(Debug, Clone, PartialEq)]
pub struct Supervision {
    pub exit: Option<ExitStatus>,
    pub stop_reason: Option<StopReason>,
    pub signals_sent: Vec<SignalSent>,
    pub stop_requested_at: Option<DateTime<Utc>>,
    /// Highest memory sample.
    pub peak_memory_bytes: Option<u64>,
    pub poses_idle_at_stop_s: Option<f64>,
    /// The CPU/memory time series (when `policy.sample_period` asks for one).
    pub series: Option<sample::Series>,
}

/// Memory is sampled this often (without a cgroup each sample is a `/proc`
/// scan; docs/benchmarks.md has its cost).
const MEMORY_SAMPLE: Duration = Duration::from_millis(100);
/// Outputs are stat'ed this often for the idle watchdog.
const WATCH_SAMPLE: Duration = Duration::from_millis(100);
/// The longest poll tick; ticks start at 1 ms and double, so a short runner's
/// end is seen within a few ms (per-run overhead) without busy-waiting.
const MAX_TICK: Duration = Duration::from_millis(25);

/// Follow a started run until it ends; on timeout, idle watchdog or
/// cancellation climb `policy.ladder`; above the memory limit send SIGKILL at
/// once (what the kernel's OOM killer does — no grace for a process that is
/// eating the machine).
pub fn supervise(
    target: &mut dyn Supervised,
    policy: &StopPolicy,
    watch: &mut OutputWatch,
    cancel: &CancelToken,
) -> Supervision {
    let start = Instant::now();
    let mut tick = Duration::from_millis(1);
    let mut next_mem = start;
    let mut next_watch = start + WATCH_SAMPLE;
    let mut peak: Option<u64> = None;
    let mut series = policy.sample_period.map(|p| sample::Series::new(start, p));
    let sample = |target: &mut dyn Supervised, peak: &mut Option<u64>| {
        if let Some(m) = target.memory_bytes() {
            *peak = Some(peak.map_or(m, |p| p.max(m)));
            Some(m)
        } else {
            None
        }
    };
    loop {
        if let Some(s) = series.as_mut() {
            if s.due(Instant::now()) {
                s.take(|| target.usage());
                if let Some(m) = s.rows().last().and_then(|r| r.memory_bytes) {
                    peak = Some(peak.map_or(m, |p| p.max(m)));
                }
            }
        }
        if let Some(exit) = target.poll_exit(tick) {
            return Supervision {
                exit: Some(exit),
                stop_reason: None,
                signals_sent: Vec::new(),
                stop_requested_at: None,
                peak_memory_bytes: peak,
                poses_idle_at_stop_s: None,
                series,
            };
        }
        tick = (tick * 2).min(MAX_TICK);
        let now = Instant::now();
        let mut reason = None;
        if now >= next_mem {
            next_mem = now + MEMORY_SAMPLE;
            if let (Some(m), Some(limit)) = (sample(target, &mut peak), policy.memory_limit) {
                if m > limit {
                    reason = Some(StopReason::MemoryLimit);
                }
            }
            if target.memory_limit_hit() {
                reason = Some(StopReason::MemoryLimit);
            }
        }
        if now >= next_watch {
            next_watch = now + WATCH_SAMPLE;
            watch.check();
        }
        if reason.is_none() {
            if cancel.is_cancelled() {
                reason = Some(StopReason::Cancelled);
            } else if now.duration_since(start) >= policy.timeout {
                reason = Some(StopReason::Timeout);
            } else if policy.idle.is_some_and(|idle| watch.idle() >= idle) {
                reason = Some(StopReason::IdleWatchdog);
            }
        }
        let Some(reason) = reason else { continue };
        watch.check();
        let poses_idle = watch.poses_idle().map(|d| d.as_secs_f64());
        let stop_requested_at = Some(Utc::now());
        let climb = if reason == StopReason::MemoryLimit {
            let kill_only = SignalLadder {
                rungs: vec![ladder::Rung {
                    signal: ladder::SignalName(Signal::SIGKILL),
                    grace: policy.ladder.rungs.last().map_or(2.0, |r| r.grace.max(1.0)),
                }],
            };
            kill_only.climb(target)
        } else {
            policy.ladder.climb(target)
        };
        let exit = target.poll_exit(Duration::ZERO);
        return Supervision {
            exit,
            stop_reason: Some(reason),
            signals_sent: climb.sent,
            stop_requested_at,
            peak_memory_bytes: peak,
            poses_idle_at_stop_s: poses_idle,
            series,
        };
    }
}
