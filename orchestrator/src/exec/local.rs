//! The `local` engine: the runner as a process group on this machine.
//!
//! - **Process group.** The runner is spawned with an argument vector (never a
//!   shell) in a new process group (`process_group(0)`, i.e. `setpgid(0, 0)`),
//!   so a terminal's Ctrl-C reaches only evalctl, which then stops the runs
//!   itself. stdin is `/dev/null`; stdout/stderr go to `stdout.log`/`stderr.log`.
//! - **Containment.** A process group is not a boundary: a helper that calls
//!   `setsid` or double-forks leaves it. So every run is contained as a whole
//!   process tree ([`super::contain`]): in a cgroup of its own where evalctl
//!   may make one (`cgroup-v2`, `cgroup-v1`: limits enforced by the kernel,
//!   freeze-then-kill), else by `subreaper` tracking (evalctl and the runner
//!   are child subreapers; members found by `/proc` scans). run.json's
//!   `containment` says which; `details.containment_fallback` says why no
//!   cgroup was made. `EVALCTL_CONTAINMENT=subreaper|cgroup|auto` forces one.
//! - **Following.** The leader's exit is watched with a pidfd (`pidfd_open` +
//!   `poll`, Linux ≥ 5.3; plain polling otherwise) and `waitid(WNOWAIT)`, so
//!   the exit is seen at once but the leader stays a zombie until the end: its
//!   pid — the group id — cannot be reused while evalctl still signals the run.
//!   When the leader has ended, stragglers left anywhere in the run get
//!   SIGKILL, then the leader is reaped with `wait4` for its resource usage.
//! - **Peak memory.** In a cgroup: the kernel's peak of the cgroup's charge
//!   (`memory.max_usage_in_bytes` / `memory.peak`; resident memory + page
//!   cache of every member). Without: max of (a) the sum of the resident set
//!   sizes of every member, sampled every 100 ms, and (b) `ru_maxrss` of the
//!   leader from `wait4`.
//! - **Memory limit.** In a cgroup the kernel enforces `limits.memory` (no
//!   swap either); its first OOM kill in the cgroup stops the whole run with
//!   SIGKILL, `oom_killed`, `stop_reason: memory_limit`. Without a cgroup,
//!   `RLIMIT_AS` would limit address space, not memory — it breaks runtimes
//!   that reserve large virtual areas (glibc arenas of 64 MB per thread,
//!   OpenBLAS buffers) and makes the failure look like any allocation error —
//!   so the limit is enforced like the kernel OOM killer does: when the run's
//!   sampled RSS exceeds it, every member is SIGKILLed at once (no grace). An
//!   allocation faster than the 100 ms sampling can overshoot the limit
//!   briefly. A SIGKILL that neither evalctl nor the run's cgroup caused (e.g.
//!   the machine's OOM killer) is reported as `crashed` with the signal named.
//! - `limits.pids` is enforced in a cgroup (`pids.max`), not by `subreaper`;
//!   `limits.cpus` is not enforced locally (docker enforces it; Slurm
//!   requests it).

use std::collections::BTreeMap;
use std::fs::File;
use std::os::fd::{AsRawFd, FromRawFd, OwnedFd};
use std::os::unix::process::CommandExt;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use chrono::Utc;
use nix::errno::Errno;
use nix::sys::signal::{killpg, Signal};
use nix::sys::wait::{waitid, Id, WaitPidFlag, WaitStatus};
use nix::unistd::Pid;
use sha2::{Digest, Sha256};

use super::accounting::{rusage_times, CpuTimes};
use super::contain;
use super::contract::{ExecError, Executor, Prepared, RunJob, RunOutcome, StartInfo};
use super::sample::{Measured, Usage};
use super::supervision::{supervise, OutputWatch, Supervised};
use crate::manifest::algorithms::{resolve_command, Algorithm, Engine};
use crate::signals::ladder::LadderTarget;
use crate::store::{self, ExitStatus, Invocation};

/// The local engine (stateless; one instance serves every worker thread).
#[derive(Debug, Default)]
pub struct LocalExecutor;

impl LocalExecutor {
    pub fn new() -> Self {
        LocalExecutor
    }
}

/// The build identity of a local invocation: sha256 over the argument
/// vector, the environment, and the bytes of every argument that names an
/// existing file (the runner script, a Python entry point), so editing the
/// runner changes every run key that uses it.
pub fn local_identity(command: &[String], env: &BTreeMap<String, String>) -> String {
    let mut h = Sha256::new();
    h.update(b"evalctl-local-v1\0");
    for a in command {
        h.update(a.as_bytes());
        h.update([0u8]);
        let p = Path::new(a);
        if a.contains('/') && p.is_file() {
            if let Ok(bytes) = std::fs::read(p) {
                h.update(b"file\0");
                h.update(&bytes);
            }
        }
    }
    for (k, v) in env {
        h.update(k.as_bytes());
        h.update(b"=");
        h.update(v.as_bytes());
        h.update([0u8]);
    }
    format!("local:{}", hex::encode(h.finalize()))
}

impl Executor for LocalExecutor {
    fn engine(&self) -> Engine {
        Engine::Local
    }

    fn prepare(
        &self,
        name: &str,
        algo: &Algorithm,
        manifest_dir: &Path,
    ) -> Result<Prepared, ExecError> {
        let local = algo.local.as_ref().ok_or_else(|| {
            ExecError::Start(format!(
                "algorithm {name:?} has no `local:` invocation in algorithms.yaml"
            ))
        })?;
        let command = resolve_command(&local.command, manifest_dir);
        if command[0].contains('/') && !Path::new(&command[0]).is_file() {
            return Err(ExecError::Start(format!(
                "runner {} of algorithm {name:?} does not exist (local.command in algorithms.yaml)",
                command[0]
            )));
        }
        let build_identity = local_identity(&command, &local.env);
        Ok(Prepared {
            invocation: Invocation::Local {
                command,
                env: local.env.clone(),
            },
            build_identity,
        })
    }

    fn execute(&self, job: &RunJob<'_>) -> Result<RunOutcome, ExecError> {
        let Invocation::Local { command, env } = &job.spec.invocation else {
            return Err(ExecError::Start(
                "the local engine got a non-local invocation".into(),
            ));
        };
        let (program, args) = command
            .split_first()
            .ok_or_else(|| ExecError::Start("empty command".into()))?;
        let log = |name: &str| {
            File::create(job.run_dir.join(name))
                .map_err(|e| ExecError::Start(format!("cannot create {name}: {e}")))
        };
        let stdout = log(store::STDOUT_LOG)?;
        let stderr = log(store::STDERR_LOG)?;
        let choice = contain::Choice::from_env().map_err(ExecError::Start)?;
        let limits = contain::CgroupLimits {
            memory_bytes: job.policy.memory_limit,
            pids: job.spec.limits.pids,
        };
        let (cgroup, fallback) =
            match contain::ContainmentDecision::decide(choice, limits).map_err(ExecError::Start)? {
                contain::ContainmentDecision::Cgroup(c) => (Some(c), None),
                contain::ContainmentDecision::Subreaper(why) => {
                    contain::become_subreaper();
                    (None, why)
                }
            };
        let procs_files = match &cgroup {
            Some(c) => c.procs_files().map_err(ExecError::Start)?,
            None => Vec::new(),
        };
        let join_fds = contain::raw_fds(&procs_files);
        let subreaper = cgroup.is_none();
        let mut cmd = Command::new(program);
        cmd.args(args)
            .arg(&job.paths.sequence_dir)
            .arg(&job.paths.calibration)
            .arg(&job.paths.output_dir)
            .arg(&job.paths.params)
            .envs(env)
            .env("EVALCTL_RUN_KEY", job.run_key)
            .current_dir(job.run_dir)
            .stdin(Stdio::null())
            .stdout(Stdio::from(stdout))
            .stderr(Stdio::from(stderr))
            .process_group(0);
        // SAFETY: the closure only calls write(2) and prctl(2) (async-signal-safe)
        // on fds opened above, which stay open until after the spawn.
        unsafe {
            cmd.pre_exec(move || contain::join_in_child(&join_fds, subreaper));
        }
        let started_at = Utc::now();
        let t0 = Instant::now();
        let child = cmd
            .spawn()
            .map_err(|e| ExecError::Start(format!("{program}: {e}")))?;
        drop(procs_files);
        let pid = child.id();
        // `child` is dropped without wait: the pid is reaped by `reap` below.
        drop(child);
        // Pid + start time + host identify the group leader for a later
        // evalctl that finds this record stale and must stop the orphan.
        let mut start_details = BTreeMap::new();
        if let Some(t) = store::lock::process_start_ticks(pid) {
            start_details.insert("runner_start_ticks".to_string(), serde_json::json!(t));
        }
        start_details.insert(
            "runner_host".to_string(),
            serde_json::json!(store::lock::hostname()),
        );
        if let Some(c) = &cgroup {
            start_details.insert("cgroup".to_string(), serde_json::json!(c.paths()));
        }
        if let Some(why) = &fallback {
            start_details.insert("containment_fallback".to_string(), serde_json::json!(why));
        }
        (job.on_start)(StartInfo {
            runner_pid: Some(pid),
            details: start_details,
        });
        let mut group = RunProcesses::new(pid, job.run_key, cgroup);
        let containment = group.tree.containment();
        let mut watch = OutputWatch::new(job.run_dir);
        let sup = supervise(&mut group, &job.policy, &mut watch, job.cancel);
        // Leader ended (or the ladder gave up): nothing of the run survives.
        let stragglers = group.kill_stragglers(Duration::from_secs(2));
        let (maxrss, leader_cpu) = group.reap().unzip();
        let ended_at = Utc::now();
        let exit = sup.exit.clone().or_else(|| group.exit.clone());
        let mut details = BTreeMap::new();
        let mut stop_reason = sup.stop_reason;
        let mut oom_killed = stop_reason == Some(store::StopReason::MemoryLimit);
        // The reaped tree's rusage: the leader's (with the descendants waited
        // for inside the run) plus the orphans evalctl reaped.
        let reaped_cpu = leader_cpu.map(|c| c + group.tree.adopted_cpu());
        let mut cpu = reaped_cpu;
        let mut source = format!(
            "{containment}: CPU from the rusage of the reaped tree, memory from the sampled RSS of the tree"
        );
        let peak = if let Some(cg) = group.tree.cgroup_mut() {
            // Every member has ended: the cgroup's totals are final.
            if let Some(c) = cg.cpu_times() {
                cpu = Some(c);
                source = match cg.version {
                    store::Containment::CgroupV2 => {
                        "cgroup-v2: CPU from cpu.stat, memory from memory.peak".to_string()
                    }
                    _ => "cgroup-v1: CPU from cpuacct, memory from memory.max_usage_in_bytes"
                        .to_string(),
                };
            } else {
                source = format!(
                    "{containment}: CPU from the rusage of the reaped tree (no cpuacct cgroup), memory from the cgroup's peak"
                );
            }
            let oom_kills = cg.oom_kills();
            if oom_kills > 0 {
                // The kernel enforced the limit: the run ended by it, whoever
                // signalled last.
                oom_killed = true;
                stop_reason.get_or_insert(store::StopReason::MemoryLimit);
                details.insert("cgroup_oom_kills".to_string(), serde_json::json!(oom_kills));
            }
            let hits = cg.pids_limit_hits();
            if hits > 0 {
                details.insert("pids_limit_hits".to_string(), serde_json::json!(hits));
            }
            let peak = max_opt(cg.memory_peak(), sup.peak_memory_bytes);
            if let Err(e) = cg.remove(Duration::from_secs(2)) {
                details.insert("cgroup_remove_error".to_string(), serde_json::json!(e));
            }
            peak
        } else {
            max_opt(sup.peak_memory_bytes, maxrss)
        };
        if stragglers > 0 {
            details.insert(
                "stragglers_killed".to_string(),
                serde_json::json!(stragglers),
            );
        }
        Ok(RunOutcome {
            exit,
            oom_killed,
            stop_reason,
            signals_sent: sup.signals_sent,
            started_at,
            ended_at,
            duration_s: t0.elapsed().as_secs_f64(),
            stop_requested_at: sup.stop_requested_at,
            peak_memory_bytes: peak,
            poses_idle_at_stop_s: sup.poses_idle_at_stop_s,
            containment: Some(containment),
            measured: Measured {
                cpu,
                source: Some(source),
                series: sup.series,
            },
            image: None,
            details,
        })
    }
}

fn max_opt(a: Option<u64>, b: Option<u64>) -> Option<u64> {
    match (a, b) {
        (Some(a), Some(b)) => Some(a.max(b)),
        (a, b) => a.or(b),
    }
}

/// A running run: its leader (pid = process group id) and its whole tree.
struct RunProcesses {
    pid: u32,
    pidfd: Option<OwnedFd>,
    exit: Option<ExitStatus>,
    reaped: bool,
    tree: contain::RunTree,
    /// The ladder's last signal: a SIGKILL is repeated while members remain.
    last_signal: Option<Signal>,
    last_scan: Instant,
}

fn exit_of(ws: WaitStatus) -> Option<ExitStatus> {
    match ws {
        WaitStatus::Exited(_, code) => Some(ExitStatus {
            code: Some(code),
            signal: None,
            signal_name: None,
        }),
        WaitStatus::Signaled(_, sig, _) => Some(ExitStatus {
            code: None,
            signal: Some(sig as i32),
            signal_name: Some(sig.as_str().to_string()),
        }),
        _ => None,
    }
}

/// How often the run's tree is scanned while it runs (so a member is known
/// before its parent dies and it re-parents).
const TREE_SCAN: Duration = Duration::from_millis(50);

impl RunProcesses {
    fn new(pid: u32, run_key: &str, cgroup: Option<contain::Cgroup>) -> Self {
        // SAFETY: pidfd_open takes (pid, flags) and returns a new fd or -1.
        let fd = unsafe { libc::syscall(libc::SYS_pidfd_open, pid as libc::pid_t, 0) };
        let pidfd = if fd >= 0 {
            // SAFETY: a fresh fd we own.
            Some(unsafe { OwnedFd::from_raw_fd(fd as i32) })
        } else {
            None
        };
        let mut tree = contain::RunTree::new(pid, run_key, cgroup);
        tree.members(true);
        RunProcesses {
            pid,
            pidfd,
            exit: None,
            reaped: false,
            tree,
            last_signal: None,
            last_scan: Instant::now(),
        }
    }

    /// Has the leader exited? (not reaped: WNOWAIT)
    fn check_leader(&mut self) -> bool {
        if self.exit.is_some() {
            return true;
        }
        let flags = WaitPidFlag::WEXITED | WaitPidFlag::WNOHANG | WaitPidFlag::WNOWAIT;
        match waitid(Id::Pid(Pid::from_raw(self.pid as i32)), flags) {
            Ok(ws) => {
                if let Some(e) = exit_of(ws) {
                    self.exit = Some(e);
                }
            }
            // ECHILD: already reaped (cannot happen before `reap`), treat as ended.
            Err(Errno::ECHILD) => {
                self.exit.get_or_insert(ExitStatus::default());
            }
            Err(_) => {}
        }
        self.exit.is_some()
    }

    /// Block up to `timeout` for the leader to exit.
    fn wait_leader(&mut self, timeout: Duration) -> bool {
        if self.check_leader() {
            return true;
        }
        if timeout.is_zero() {
            return false;
        }
        match &self.pidfd {
            Some(fd) => {
                let mut pfd = libc::pollfd {
                    fd: fd.as_raw_fd(),
                    events: libc::POLLIN,
                    revents: 0,
                };
                let ms = timeout.as_millis().clamp(1, i32::MAX as u128) as i32;
                // SAFETY: one valid pollfd.
                unsafe { libc::poll(&mut pfd, 1, ms) };
            }
            None => std::thread::sleep(timeout.min(Duration::from_millis(10))),
        }
        self.check_leader()
    }

    /// Live members other than the leader (and reap adopted zombies).
    fn others(&mut self, fresh: bool) -> Vec<u32> {
        self.last_scan = Instant::now();
        self.tree.reap_adopted();
        self.tree.members(fresh).others
    }

    fn run_gone(&mut self) -> bool {
        self.check_leader() && self.others(true).is_empty()
    }

    /// SIGKILL whatever is left of the run after the leader ended; wait up
    /// to `timeout` for it to go. Returns how many stragglers there were.
    fn kill_stragglers(&mut self, timeout: Duration) -> usize {
        let left = self.others(true);
        if left.is_empty() {
            return 0;
        }
        let deadline = Instant::now() + timeout;
        let _ = self
            .tree
            .signal(Signal::SIGKILL, Duration::from_millis(100));
        while Instant::now() < deadline && !self.others(true).is_empty() {
            let _ = self.tree.signal(Signal::SIGKILL, Duration::ZERO);
            std::thread::sleep(Duration::from_millis(5));
        }
        // If the leader somehow still runs (ladder exhausted), wait for it too.
        self.wait_leader(deadline.saturating_duration_since(Instant::now()));
        self.tree.reap_adopted();
        left.len()
    }

    /// Reap the leader; returns its `ru_maxrss` in bytes and its CPU times
    /// (with those of the descendants it waited for).
    fn reap(&mut self) -> Option<(u64, CpuTimes)> {
        if self.reaped {
            return None;
        }
        let mut status: libc::c_int = 0;
        // SAFETY: zeroed rusage is a valid out-parameter.
        let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
        let flags = if self.exit.is_some() {
            0
        } else {
            libc::WNOHANG
        };
        // SAFETY: valid pointers; pid is our child.
        let r = unsafe { libc::wait4(self.pid as libc::pid_t, &mut status, flags, &mut usage) };
        if r == self.pid as libc::pid_t {
            self.reaped = true;
            if self.exit.is_none() {
                self.exit = if libc::WIFEXITED(status) {
                    Some(ExitStatus {
                        code: Some(libc::WEXITSTATUS(status)),
                        ..ExitStatus::default()
                    })
                } else if libc::WIFSIGNALED(status) {
                    let sig = libc::WTERMSIG(status);
                    Some(ExitStatus {
                        code: None,
                        signal: Some(sig),
                        signal_name: Signal::try_from(sig).ok().map(|s| s.as_str().to_string()),
                    })
                } else {
                    None
                };
            }
            // Linux reports ru_maxrss in kilobytes.
            Some(((usage.ru_maxrss.max(0) as u64) * 1024, rusage_times(&usage)))
        } else {
            None
        }
    }
}

impl Drop for RunProcesses {
    fn drop(&mut self) {
        if !self.reaped {
            let _ = self
                .tree
                .signal(Signal::SIGKILL, Duration::from_millis(200));
            let _ = killpg(Pid::from_raw(self.pid as i32), Signal::SIGKILL);
            let mut status = 0;
            // SAFETY: reap our own child so no zombie is left.
            unsafe { libc::waitpid(self.pid as libc::pid_t, &mut status, 0) };
            self.tree.reap_adopted();
        }
    }
}

impl LadderTarget for RunProcesses {
    fn signal(&mut self, signal: Signal) -> std::io::Result<bool> {
        if self.run_gone() {
            return Ok(false);
        }
        self.last_signal = Some(signal);
        self.tree.signal(signal, Duration::from_millis(50))
    }

    fn wait_stopped(&mut self, timeout: Duration) -> bool {
        let deadline = Instant::now() + timeout;
        loop {
            let left = deadline.saturating_duration_since(Instant::now());
            let leader_done = self.wait_leader(left.min(Duration::from_millis(10)));
            let others = self.others(false);
            if leader_done && others.is_empty() {
                return true;
            }
            if !others.is_empty() && self.last_signal == Some(Signal::SIGKILL) {
                // Forked after the SIGKILL was sent: kill those too.
                let _ = self.tree.signal(Signal::SIGKILL, Duration::ZERO);
            }
            if Instant::now() >= deadline {
                return false;
            }
            if leader_done {
                std::thread::sleep(Duration::from_millis(5));
            }
        }
    }
}

impl Supervised for RunProcesses {
    fn poll_exit(&mut self, timeout: Duration) -> Option<ExitStatus> {
        if self.last_scan.elapsed() >= TREE_SCAN {
            self.others(false);
        }
        if self.wait_leader(timeout) {
            self.exit.clone()
        } else {
            None
        }
    }

    fn memory_bytes(&mut self) -> Option<u64> {
        self.last_scan = Instant::now();
        self.tree.reap_adopted();
        Some(self.tree.members(false).memory_bytes)
    }

    fn memory_limit_hit(&mut self) -> bool {
        self.tree.cgroup().is_some_and(|c| c.oom_kills() > 0)
    }

    fn usage(&mut self) -> Usage {
        // The tree is scanned every TREE_SCAN anyway: a sample reuses that
        // scan (at most one period old) instead of paying for one.
        let m = self
            .tree
            .members_aged(TREE_SCAN + Duration::from_millis(10));
        Usage {
            cpu_s: m.cpu_s,
            memory_bytes: Some(m.memory_bytes),
        }
    }
}

/// Scan `/proc` for the processes of group `pgid`: the live members other
/// than the leader, and the resident memory of all members (bytes).
pub fn group_members(pgid: u32) -> (Vec<u32>, u64) {
    let table = contain::processes(Duration::ZERO);
    let mut others = Vec::new();
    let mut rss_pages = 0u64;
    for p in table.values().filter(|p| p.pgid == pgid) {
        rss_pages += p.rss_pages;
        if p.pid != pgid && !p.zombie {
            others.push(p.pid);
        }
    }
    // SAFETY: sysconf has no preconditions.
    let page = unsafe { libc::sysconf(libc::_SC_PAGESIZE) }.max(1) as u64;
    (others, rss_pages * page)
}
