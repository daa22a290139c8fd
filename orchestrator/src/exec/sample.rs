//! What a run costs while it runs: CPU and memory of its whole tree or
//! container, sampled by [`super::supervise`] every [`PERIOD`] into a
//! [`Series`] (written to `extra/resources.csv` by
//! [`super::execute_run`]), and the run's final CPU times, read by the engine
//! once every member has ended (docs/runner-api.md "Cost and provenance").
//!
//! Where the numbers come from, per engine:
//!
//! - **local in a cgroup**: the cgroup's own accounting — v2 `cpu.stat`
//!   (`usage_usec`, `user_usec`, `system_usec`), v1 `cpuacct.usage` (ns) and
//!   `cpuacct.stat` (user/system in clock ticks) of the run's cpuacct cgroup —
//!   read after the last member ended, before the cgroup is removed: every
//!   process of the run, however it detached, is counted exactly once.
//! - **local without a cgroup** (`subreaper`): `wait4`'s rusage of the leader
//!   (itself plus every descendant waited for inside the run) plus the rusage
//!   of every orphan evalctl reaped as subreaper. The series sums `utime +
//!   stime + cutime + cstime` of the live members from `/proc`, so it can
//!   step back when a member whose parent did not wait for it ends; it is
//!   kept monotone.
//! - **docker**: the container's cgroup (found from its init process's
//!   `/proc/<pid>/cgroup`), read at every supervision tick (≤ 25 ms) while
//!   the container exists: the engine removes the cgroup when the container
//!   ends, so the total is the last reading, at most one tick of CPU short.
//!
//! The sampler measures itself: the wall time spent taking samples is summed
//! ([`Series::cost`]) and recorded per run (`resources.samples.cost_s`), and
//! `evalctl bench sampling` ([`benchmark`]) measures what it costs a
//! CPU-bound runner.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// The sampling period of the time series (4 Hz).
pub const PERIOD: Duration = Duration::from_millis(250);

/// The most rows a series keeps; beyond, every second row is dropped and the
/// period doubles (a 250 ms series reaches this after ~35 hours).
pub const MAX_ROWS: usize = 1 << 19;

/// CPU time of a run's whole tree or container, seconds.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct CpuTimes {
    /// user + system.
    pub total_s: f64,
    pub user_s: Option<f64>,
    pub system_s: Option<f64>,
}

/// One look at a running run.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Usage {
    /// Cumulative CPU seconds so far.
    pub cpu_s: Option<f64>,
    /// Resident memory now, bytes.
    pub memory_bytes: Option<u64>,
}

/// One row of resources.csv.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Seconds since the runner started.
    pub elapsed_s: f64,
    pub cpu_s: Option<f64>,
    pub memory_bytes: Option<u64>,
}

/// The time series of one run.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    start: Instant,
    period: Duration,
    next: Instant,
    rows: Vec<Sample>,
    cost: Duration,
}

impl Series {
    pub fn new(start: Instant, period: Duration) -> Series {
        Series {
            start,
            period,
            next: start,
            rows: Vec::new(),
            cost: Duration::ZERO,
        }
    }

    /// Is a sample due at `now`?
    pub fn due(&self, now: Instant) -> bool {
        now >= self.next
    }

    /// Take one sample with `look` (timed: its cost is the sampler's).
    pub fn take(&mut self, look: impl FnOnce() -> Usage) {
        let t0 = Instant::now();
        let u = look();
        let cpu_s = match (u.cpu_s, self.rows.iter().rev().find_map(|r| r.cpu_s)) {
            // Cumulative: never below an earlier reading (see the module docs).
            (Some(c), Some(prev)) => Some(c.max(prev)),
            (c, _) => c,
        };
        self.rows.push(Sample {
            elapsed_s: t0.duration_since(self.start).as_secs_f64(),
            cpu_s,
            memory_bytes: u.memory_bytes,
        });
        if self.rows.len() >= MAX_ROWS {
            let kept: Vec<Sample> = self.rows.iter().step_by(2).copied().collect();
            self.rows = kept;
            self.period *= 2;
        }
        // The next sample is due one period after this one was due, so the
        // rows keep their rhythm; after a late tick they do not bunch up.
        self.next += self.period;
        if self.next <= t0 {
            self.next = t0 + self.period;
        }
        self.cost += t0.elapsed();
    }

    pub fn rows(&self) -> &[Sample] {
        &self.rows
    }

    pub fn period(&self) -> Duration {
        self.period
    }

    /// Wall time spent taking samples.
    pub fn cost(&self) -> Duration {
        self.cost
    }

    /// The highest CPU use between two consecutive rows, in cores.
    pub fn cpu_peak_cores(&self) -> Option<f64> {
        let mut peak: Option<f64> = None;
        for w in self.rows.windows(2) {
            if let (Some(a), Some(b)) = (w[0].cpu_s, w[1].cpu_s) {
                let dt = w[1].elapsed_s - w[0].elapsed_s;
                if dt > 0.0 {
                    let c = (b - a) / dt;
                    peak = Some(peak.map_or(c, |p: f64| p.max(c)));
                }
            }
        }
        peak
    }

    /// resources.csv: `elapsed_s,cpu_s,memory_bytes`, an empty field where a
    /// value was not measured.
    pub fn csv(&self) -> String {
        let mut s = String::from("elapsed_s,cpu_s,memory_bytes\n");
        for r in &self.rows {
            s.push_str(&format!("{:.3},", r.elapsed_s));
            if let Some(c) = r.cpu_s {
                s.push_str(&format!("{c:.6}"));
            }
            s.push(',');
            if let Some(m) = r.memory_bytes {
                s.push_str(&m.to_string());
            }
            s.push('\n');
        }
        s
    }
}

fn read_text(path: &Path) -> Option<String> {
    std::fs::read_to_string(path).ok()
}

fn keyed(text: &str, key: &str) -> Option<u64> {
    text.lines().find_map(|l| {
        let (k, v) = l.split_once(' ')?;
        (k == key).then(|| v.trim().parse().ok()).flatten()
    })
}

/// Clock ticks per second (`/proc` and `cpuacct.stat` count in these).
pub fn clock_ticks() -> f64 {
    // SAFETY: sysconf has no preconditions.
    let t = unsafe { libc::sysconf(libc::_SC_CLK_TCK) };
    if t > 0 {
        t as f64
    } else {
        100.0
    }
}

/// CPU times of a cgroup v2 directory (`cpu.stat`, present in every v2
/// cgroup whether or not the cpu controller is enabled).
pub fn cpu_v2(dir: &Path) -> Option<CpuTimes> {
    let text = read_text(&dir.join("cpu.stat"))?;
    let usec = |k: &str| keyed(&text, k).map(|v| v as f64 / 1e6);
    Some(CpuTimes {
        total_s: usec("usage_usec")?,
        user_s: usec("user_usec"),
        system_s: usec("system_usec"),
    })
}

/// CPU times of a cgroup v1 cpuacct directory: the total from
/// `cpuacct.usage` (ns), the split from `cpuacct.stat` (clock ticks).
pub fn cpu_v1(dir: &Path) -> Option<CpuTimes> {
    let ns: u64 = read_text(&dir.join("cpuacct.usage"))?.trim().parse().ok()?;
    let stat = read_text(&dir.join("cpuacct.stat")).unwrap_or_default();
    let hz = clock_ticks();
    Some(CpuTimes {
        total_s: ns as f64 / 1e9,
        user_s: keyed(&stat, "user").map(|t| t as f64 / hz),
        system_s: keyed(&stat, "system").map(|t| t as f64 / hz),
    })
}

/// The cgroup directories of a process: where its CPU and memory are
/// accounted (v2: one directory; v1: the cpuacct and memory ones).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ProcessCgroup {
    pub cpu: Option<(bool, PathBuf)>,
    pub memory: Option<(bool, PathBuf)>,
}

impl ProcessCgroup {
    /// From `/proc/<pid>/cgroup` and evalctl's mount table; `v2` is true for
    /// a unified-hierarchy directory. On a hybrid host (v1 controllers plus an
    /// empty unified tree) the v1 directories are the ones with the numbers.
    pub fn of_pid(pid: u32) -> ProcessCgroup {
        let mountinfo = read_text(Path::new("/proc/self/mountinfo")).unwrap_or_default();
        let cgroup = read_text(Path::new(&format!("/proc/{pid}/cgroup"))).unwrap_or_default();
        let m = super::contain::CgroupMounts::parse(&mountinfo, &cgroup);
        let v1_cpu = m.v1.get("cpuacct").cloned();
        let v1_mem = m.v1.get("memory").cloned();
        ProcessCgroup {
            cpu: v1_cpu
                .map(|d| (false, d))
                .or_else(|| m.v2.clone().map(|d| (true, d))),
            memory: v1_mem
                .map(|d| (false, d))
                .or_else(|| m.v2.map(|d| (true, d))),
        }
    }

    pub fn cpu_times(&self) -> Option<CpuTimes> {
        match &self.cpu {
            Some((true, d)) => cpu_v2(d),
            Some((false, d)) => cpu_v1(d),
            None => None,
        }
    }

    /// Current memory charge, bytes.
    pub fn memory_current(&self) -> Option<u64> {
        let (v2, d) = self.memory.as_ref()?;
        let f = if *v2 {
            "memory.current"
        } else {
            "memory.usage_in_bytes"
        };
        read_text(&d.join(f))?.trim().parse().ok()
    }

    /// The kernel's peak of the charge, bytes.
    pub fn memory_peak(&self) -> Option<u64> {
        let (v2, d) = self.memory.as_ref()?;
        let f = if *v2 {
            "memory.peak"
        } else {
            "memory.max_usage_in_bytes"
        };
        read_text(&d.join(f))?.trim().parse().ok()
    }
}

/// CPU time in `rusage`, seconds.
pub fn rusage_times(u: &libc::rusage) -> CpuTimes {
    let tv = |t: libc::timeval| t.tv_sec as f64 + t.tv_usec as f64 / 1e6;
    let (user, system) = (tv(u.ru_utime), tv(u.ru_stime));
    CpuTimes {
        total_s: user + system,
        user_s: Some(user),
        system_s: Some(system),
    }
}

impl std::ops::Add for CpuTimes {
    type Output = CpuTimes;
    fn add(self, o: CpuTimes) -> CpuTimes {
        let add = |a: Option<f64>, b: Option<f64>| match (a, b) {
            (Some(a), Some(b)) => Some(a + b),
            _ => None,
        };
        CpuTimes {
            total_s: self.total_s + o.total_s,
            user_s: add(self.user_s, o.user_s),
            system_s: add(self.system_s, o.system_s),
        }
    }
}

/// What an engine measured of a run, beside the peak memory.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Measured {
    /// Final CPU times of the whole run (`None`: not measured).
    pub cpu: Option<CpuTimes>,
    /// Where `cpu` and the peak memory come from, in words.
    pub source: Option<String>,
    /// The time series, when sampled.
    pub series: Option<Series>,
}

// ---------------------------------------------------------------------------
// run.json `resources`

/// Write the series to `<run_dir>/extra/resources.csv` (atomically). The
/// runner had `extra/` before: a link or a file there is refused, not
/// followed.
fn write_csv(run_dir: &Path, series: &Series) -> Result<(), String> {
    let extra = run_dir.join(crate::store::EXTRA_DIR);
    match std::fs::symlink_metadata(&extra) {
        Ok(m) if m.file_type().is_symlink() || !m.is_dir() => {
            return Err(format!(
                "{}: not a plain folder (the runner made it a link or a file); resources.csv not written",
                extra.display()
            ))
        }
        Ok(_) => {}
        Err(_) => std::fs::create_dir(&extra).map_err(|e| format!("{}: {e}", extra.display()))?,
    }
    let path = extra.join(crate::store::resources::RESOURCES_CSV);
    crate::fsutil::write_atomic(&path, series.csv().as_bytes())
        .map_err(|e| format!("cannot write {}: {e}", path.display()))
}

/// run.json `resources` of an outcome: wall and CPU time, mean and peak
/// cores, peak memory, the series (written to extra/resources.csv), the
/// latency from the runner's frame times and the real-time factor. Returns
/// `details` entries for what could not be read or written (never a
/// failure of the run).
pub fn resources(
    outcome: &super::RunOutcome,
    spec: &crate::store::RunSpec,
    run_dir: &Path,
) -> (crate::store::resources::Resources, Vec<(String, String)>) {
    use crate::store::resources::{self as res, Resources, Sampling};
    let mut errors = Vec::new();
    let wall = outcome.duration_s;
    let m = &outcome.measured;
    let samples = match m.series.as_ref().filter(|s| !s.rows().is_empty()) {
        Some(s) => match write_csv(run_dir, s) {
            Ok(()) => Some(Sampling {
                period_s: s.period().as_secs_f64(),
                count: s.rows().len() as u64,
                file: format!("{}/{}", crate::store::EXTRA_DIR, res::RESOURCES_CSV),
                cost_s: Some(s.cost().as_secs_f64()),
            }),
            Err(e) => {
                errors.push(("resources_csv_error".to_string(), e));
                None
            }
        },
        None => None,
    };
    let (latency, paced) = match res::read_frame_times(run_dir) {
        Ok(Some(f)) => (res::latency_stats(&f.seconds, &f.file), f.paced),
        Ok(None) => (None, None),
        Err(e) => {
            errors.push(("frame_times_error".to_string(), e));
            (None, None)
        }
    };
    let duration = Some(spec.sequence_duration_s).filter(|d| d.is_finite() && *d > 0.0);
    let cpu = m.cpu;
    let r = Resources {
        wall_s: wall,
        cpu_user_s: cpu.and_then(|c| c.user_s),
        cpu_system_s: cpu.and_then(|c| c.system_s),
        cpu_s: cpu.map(|c| c.total_s),
        cpu_mean_cores: cpu.filter(|_| wall > 0.0).map(|c| c.total_s / wall),
        cpu_peak_cores: m.series.as_ref().and_then(Series::cpu_peak_cores),
        peak_memory_bytes: outcome.peak_memory_bytes,
        source: m.source.clone(),
        samples,
        latency,
        sequence_duration_s: duration,
        real_time_factor: res::real_time_factor(duration, wall),
        paced,
    };
    (r, errors)
}

// ---------------------------------------------------------------------------
// `evalctl bench sampling`

/// Result of [`benchmark`].
#[derive(Debug, Clone, serde::Serialize)]
pub struct BenchReport {
    /// Busy-loop processes of the workload (one per core).
    pub workers: usize,
    /// Iterations of each worker's loop.
    pub iterations: u64,
    pub runs: usize,
    /// Wall seconds of each run with the sampler on / off (alternating).
    pub with_s: Vec<f64>,
    pub without_s: Vec<f64>,
    /// The sampler's own time per run (its `cost_s`), seconds.
    pub sampler_cost_s: Vec<f64>,
    /// Samples taken per run.
    pub samples: Vec<usize>,
    pub containment: String,
}

fn median(v: &[f64]) -> f64 {
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    match s.len() {
        0 => f64::NAN,
        n if n % 2 == 1 => s[n / 2],
        n => (s[n / 2 - 1] + s[n / 2]) / 2.0,
    }
}

impl BenchReport {
    pub fn median_with(&self) -> f64 {
        median(&self.with_s)
    }
    pub fn median_without(&self) -> f64 {
        median(&self.without_s)
    }
    /// Median wall time with the sampler over median without, minus one.
    pub fn overhead(&self) -> f64 {
        self.median_with() / self.median_without() - 1.0
    }
    /// The sampler's own time as a share of the run's wall time (median).
    pub fn cost_share(&self) -> f64 {
        let shares: Vec<f64> = self
            .sampler_cost_s
            .iter()
            .zip(&self.with_s)
            .map(|(c, w)| c / w)
            .collect();
        median(&shares)
    }
}

/// The sampler's cost to a CPU-bound runner: `runs` runs each way,
/// alternating, of a local runner that starts one busy `/bin/sh` loop of
/// `iterations` per core (so the sampler competes for every core), through
/// the local executor exactly as `evalctl run` executes it, with the time
/// series on and off. The final CPU totals are read either way.
pub fn benchmark(scratch: &Path, iterations: u64, runs: usize) -> anyhow::Result<BenchReport> {
    use super::{CancelToken, Executor, RunJob, RunnerPaths, StartInfo, StopPolicy};
    use crate::store::{self, Invocation, RunSpec};
    use std::collections::BTreeMap;
    let workers = std::thread::available_parallelism().map_or(1, |n| n.get());
    let runner = scratch.join("busy.sh");
    std::fs::write(
        &runner,
        format!(
            "#!/bin/sh\nbusy() {{ i=0; while [ $i -lt {iterations} ]; do i=$((i+1)); done; }}\n\
             for w in $(seq {workers}); do busy & done\nwait\n\
             cp \"$1/groundtruth.txt\" \"$3/poses.txt\"\n"
        ),
    )?;
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(&runner, std::fs::Permissions::from_mode(0o755))?;
    let seq = scratch.join("seq");
    std::fs::create_dir_all(&seq)?;
    std::fs::write(seq.join("rgb.txt"), "1.0 rgb/0.png\n")?;
    std::fs::write(seq.join("groundtruth.txt"), "1.0 0 0 0 0 0 0 1\n")?;
    std::fs::write(seq.join("calibration.yaml"), "schema: 1\n")?;
    let spec = RunSpec {
        algorithm: "bench".into(),
        build_identity: "bench".into(),
        params_hash: String::new(),
        parameters: BTreeMap::new(),
        dataset: "bench".into(),
        sequence: "seq".into(),
        sequence_sha256: String::new(),
        trial: 0,
        sequence_dir: seq.clone(),
        sequence_duration_s: 0.0,
        invocation: Invocation::Local {
            command: vec![runner.display().to_string()],
            env: BTreeMap::new(),
        },
        timeout_s: 3600.0,
        idle_s: None,
        ladder: crate::exec::ladder::SignalLadder::default(),
        limits: crate::manifest::algorithms::Limits::default(),
        alignment: crate::manifest::algorithms::Alignment::Se3,
        analysis: Default::default(),
    };
    let ex = super::local::LocalExecutor::new();
    let cancel = CancelToken::new();
    let mut report = BenchReport {
        workers,
        iterations,
        runs,
        with_s: Vec::new(),
        without_s: Vec::new(),
        sampler_cost_s: Vec::new(),
        samples: Vec::new(),
        containment: String::new(),
    };
    let bar = indicatif::ProgressBar::new(2 * runs as u64);
    bar.set_style(
        indicatif::ProgressStyle::with_template("bench sampling {bar:30} {pos}/{len} runs")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    for i in 0..2 * runs {
        if super::interrupted() {
            anyhow::bail!("interrupted");
        }
        let sampled = i % 2 == 0;
        let dir = scratch.join(format!("run-{i}"));
        std::fs::create_dir_all(&dir)?;
        std::fs::write(dir.join(store::PARAMS_YAML), "{}\n")?;
        let on_start = |_: StartInfo| {};
        let mut policy = StopPolicy::for_spec(&spec);
        if !sampled {
            policy.sample_period = None;
        }
        let job = RunJob {
            run_key: "bench",
            spec: &spec,
            run_dir: &dir,
            paths: RunnerPaths::for_run(&spec, &dir),
            policy,
            cancel: &cancel,
            on_start: &on_start,
        };
        let o = ex.execute(&job)?;
        anyhow::ensure!(
            o.exit.as_ref().and_then(|e| e.code) == Some(0),
            "bench run did not exit 0: {:?}",
            o.exit
        );
        if let Some(c) = o.containment {
            report.containment = c.to_string();
        }
        if sampled {
            report.with_s.push(o.duration_s);
            let s = o.measured.series.as_ref();
            report
                .sampler_cost_s
                .push(s.map_or(0.0, |s| s.cost().as_secs_f64()));
            report.samples.push(s.map_or(0, |s| s.rows().len()));
        } else {
            report.without_s.push(o.duration_s);
        }
        bar.inc(1);
        let _ = std::fs::remove_dir_all(&dir);
    }
    bar.finish_and_clear();
    Ok(report)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn series_rows_csv_and_peak_cores() {
        let t0 = Instant::now();
        let mut s = Series::new(t0, PERIOD);
        assert!(s.due(t0));
        let looks = [
            Usage {
                cpu_s: Some(0.0),
                memory_bytes: Some(1000),
            },
            Usage {
                cpu_s: Some(0.5),
                memory_bytes: None,
            },
            // A reading below the last one (subreaper: a member ended) is held.
            Usage {
                cpu_s: Some(0.4),
                memory_bytes: Some(3000),
            },
        ];
        for u in looks {
            s.take(|| u);
        }
        let cpu: Vec<Option<f64>> = s.rows().iter().map(|r| r.cpu_s).collect();
        assert_eq!(cpu, [Some(0.0), Some(0.5), Some(0.5)]);
        let csv = s.csv();
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines[0], "elapsed_s,cpu_s,memory_bytes");
        assert_eq!(lines.len(), 4);
        assert!(lines[1].ends_with(",0.000000,1000"), "{csv}");
        assert!(lines[2].ends_with(",0.500000,"), "{csv}");
        // Peak cores from hand-made rows: 0.5 s of CPU in 0.25 s = 2 cores.
        let mut s = Series::new(t0, PERIOD);
        s.rows = vec![
            Sample {
                elapsed_s: 0.0,
                cpu_s: Some(0.0),
                memory_bytes: None,
            },
            Sample {
                elapsed_s: 0.25,
                cpu_s: Some(0.5),
                memory_bytes: None,
            },
            Sample {
                elapsed_s: 0.75,
                cpu_s: Some(1.0),
                memory_bytes: None,
            },
        ];
        assert_eq!(s.cpu_peak_cores(), Some(2.0));
        assert_eq!(Series::new(t0, PERIOD).cpu_peak_cores(), None);
    }

    #[test]
    fn a_long_series_halves_its_rate_instead_of_growing() {
        let t0 = Instant::now();
        let mut s = Series::new(t0, PERIOD);
        for _ in 0..MAX_ROWS {
            s.take(Usage::default);
        }
        assert_eq!(s.rows().len(), MAX_ROWS / 2);
        assert_eq!(s.period(), PERIOD * 2);
    }

    #[test]
    fn cgroup_cpu_files_are_read() {
        let d = tempfile::tempdir().unwrap();
        std::fs::write(
            d.path().join("cpu.stat"),
            "usage_usec 2500000\nuser_usec 2000000\nsystem_usec 500000\nnr_periods 0\n",
        )
        .unwrap();
        let c = cpu_v2(d.path()).unwrap();
        assert_eq!(
            (c.total_s, c.user_s, c.system_s),
            (2.5, Some(2.0), Some(0.5))
        );
        std::fs::write(d.path().join("cpuacct.usage"), "2000000000\n").unwrap();
        let hz = clock_ticks();
        std::fs::write(
            d.path().join("cpuacct.stat"),
            format!("user {}\nsystem {}\n", 1.5 * hz, 0.5 * hz),
        )
        .unwrap();
        let c = cpu_v1(d.path()).unwrap();
        assert_eq!(
            (c.total_s, c.user_s, c.system_s),
            (2.0, Some(1.5), Some(0.5))
        );
        assert_eq!(cpu_v1(&d.path().join("absent")), None);
    }
}
