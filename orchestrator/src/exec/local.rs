//! The `local` engine: the runner as a process group on this machine.
//!
//! - **Process group.** The runner is spawned with an argument vector (never a
//!   shell) in a new process group (`process_group(0)`, i.e. `setpgid(0, 0)`),
//!   so every signal of the ladder goes to the whole group (`killpg`) —
//!   helper processes a runner starts are stopped with it — and a terminal's
//!   Ctrl-C reaches only evalctl, which then stops the runs itself.
//!   stdin is `/dev/null`; stdout/stderr go to `stdout.log`/`stderr.log`.
//! - **Following.** The leader's exit is watched with a pidfd (`pidfd_open` +
//!   `poll`, Linux ≥ 5.3; plain polling otherwise) and `waitid(WNOWAIT)`, so
//!   the exit is seen at once but the leader stays a zombie until the end: its
//!   pid — the group id — cannot be reused while evalctl still signals the group.
//!   When the leader has ended, stragglers left in the group get SIGKILL, then
//!   the leader is reaped with `wait4` for its resource usage.
//! - **Peak memory** = max of (a) the sum of the resident set sizes of the
//!   group's processes, sampled every 100 ms from `/proc/<pid>/stat`, and (b)
//!   `ru_maxrss` of the leader from `wait4`.
//! - **Memory limit (local OOM).** There is no cgroup on the local engine (the
//!   machines run cgroup v1 without delegation), and `RLIMIT_AS` limits address
//!   space, not memory — it breaks runtimes that reserve large virtual areas
//!   (glibc arenas of 64 MB per thread, OpenBLAS buffers) and makes the failure
//!   look like any allocation error. So `limits.memory` is enforced like the
//!   kernel OOM killer does: when the group's sampled RSS exceeds the limit, the
//!   group is SIGKILLed at once (no grace) and the run is `oom_killed`, with
//!   `stop_reason: memory_limit`. An allocation faster than the 100 ms sampling
//!   can overshoot the limit briefly. A SIGKILL evalctl did not send (e.g. the
//!   kernel OOM killer when no limit is set) is reported as `crashed` with the
//!   signal named.
//! - `limits.cpus` and `limits.pids` are not enforced locally (docker enforces
//!   them; Slurm requests them).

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

use super::{
    supervise, ExecError, Executor, OutputWatch, Prepared, RunJob, RunOutcome, StartInfo,
    Supervised,
};
use crate::exec::ladder::LadderTarget;
use crate::manifest::algorithms::{resolve_command, Algorithm, Engine};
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
        let started_at = Utc::now();
        let t0 = Instant::now();
        let child = cmd
            .spawn()
            .map_err(|e| ExecError::Start(format!("{program}: {e}")))?;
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
        (job.on_start)(StartInfo {
            runner_pid: Some(pid),
            details: start_details,
        });
        let mut group = ProcessGroup::new(pid);
        let mut watch = OutputWatch::new(job.run_dir);
        let sup = supervise(&mut group, &job.policy, &mut watch, job.cancel);
        // Leader ended (or the ladder gave up): nothing of the group survives.
        let stragglers = group.kill_stragglers(Duration::from_secs(2));
        let maxrss = group.reap();
        let ended_at = Utc::now();
        let exit = sup.exit.clone().or_else(|| group.exit.clone());
        let peak = match (sup.peak_memory_bytes, maxrss) {
            (Some(a), Some(b)) => Some(a.max(b)),
            (a, b) => a.or(b),
        };
        let mut details = BTreeMap::new();
        if stragglers > 0 {
            details.insert(
                "stragglers_killed".to_string(),
                serde_json::json!(stragglers),
            );
        }
        Ok(RunOutcome {
            exit,
            oom_killed: sup.stop_reason == Some(store::StopReason::MemoryLimit),
            stop_reason: sup.stop_reason,
            signals_sent: sup.signals_sent,
            started_at,
            ended_at,
            duration_s: t0.elapsed().as_secs_f64(),
            stop_requested_at: sup.stop_requested_at,
            peak_memory_bytes: peak,
            poses_idle_at_stop_s: sup.poses_idle_at_stop_s,
            details,
        })
    }
}

/// The runner's process group (leader pid = group id).
struct ProcessGroup {
    pid: u32,
    pidfd: Option<OwnedFd>,
    exit: Option<ExitStatus>,
    reaped: bool,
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

impl ProcessGroup {
    fn new(pid: u32) -> Self {
        // SAFETY: pidfd_open takes (pid, flags) and returns a new fd or -1.
        let fd = unsafe { libc::syscall(libc::SYS_pidfd_open, pid as libc::pid_t, 0) };
        let pidfd = if fd >= 0 {
            // SAFETY: a fresh fd we own.
            Some(unsafe { OwnedFd::from_raw_fd(fd as i32) })
        } else {
            None
        };
        ProcessGroup {
            pid,
            pidfd,
            exit: None,
            reaped: false,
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

    /// Live (non-zombie) members of the group other than the leader, and the
    /// group's resident memory in bytes (all members).
    fn members(&self) -> (Vec<u32>, u64) {
        group_members(self.pid)
    }

    fn group_gone(&mut self) -> bool {
        self.check_leader() && self.members().0.is_empty()
    }

    /// SIGKILL whatever is left in the group after the leader ended; wait up
    /// to `timeout` for it to go. Returns how many stragglers there were.
    fn kill_stragglers(&mut self, timeout: Duration) -> usize {
        let (left, _) = self.members();
        if left.is_empty() {
            return 0;
        }
        let _ = killpg(Pid::from_raw(self.pid as i32), Signal::SIGKILL);
        let deadline = Instant::now() + timeout;
        while Instant::now() < deadline && !self.members().0.is_empty() {
            std::thread::sleep(Duration::from_millis(5));
        }
        // If the leader somehow still runs (ladder exhausted), wait for it too.
        self.wait_leader(deadline.saturating_duration_since(Instant::now()));
        left.len()
    }

    /// Reap the leader; returns its `ru_maxrss` in bytes.
    fn reap(&mut self) -> Option<u64> {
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
            Some((usage.ru_maxrss.max(0) as u64) * 1024)
        } else {
            None
        }
    }
}

impl Drop for ProcessGroup {
    fn drop(&mut self) {
        if !self.reaped {
            let _ = killpg(Pid::from_raw(self.pid as i32), Signal::SIGKILL);
            let mut status = 0;
            // SAFETY: reap our own child so no zombie is left.
            unsafe { libc::waitpid(self.pid as libc::pid_t, &mut status, 0) };
        }
    }
}

impl LadderTarget for ProcessGroup {
    fn signal(&mut self, signal: Signal) -> std::io::Result<bool> {
        if self.group_gone() {
            return Ok(false);
        }
        match killpg(Pid::from_raw(self.pid as i32), signal) {
            Ok(()) => Ok(true),
            Err(Errno::ESRCH) => Ok(false),
            Err(e) => Err(std::io::Error::from(e)),
        }
    }

    fn wait_stopped(&mut self, timeout: Duration) -> bool {
        let deadline = Instant::now() + timeout;
        loop {
            let left = deadline.saturating_duration_since(Instant::now());
            if self.wait_leader(left.min(Duration::from_millis(10))) && self.members().0.is_empty()
            {
                return true;
            }
            if Instant::now() >= deadline {
                return false;
            }
            if self.exit.is_some() {
                std::thread::sleep(Duration::from_millis(5));
            }
        }
    }
}

impl Supervised for ProcessGroup {
    fn poll_exit(&mut self, timeout: Duration) -> Option<ExitStatus> {
        if self.wait_leader(timeout) {
            self.exit.clone()
        } else {
            None
        }
    }

    fn memory_bytes(&mut self) -> Option<u64> {
        Some(self.members().1)
    }
}

fn page_size() -> u64 {
    // SAFETY: sysconf has no preconditions.
    let p = unsafe { libc::sysconf(libc::_SC_PAGESIZE) };
    if p > 0 {
        p as u64
    } else {
        4096
    }
}

/// Scan `/proc` for the processes of group `pgid`: the live members other
/// than the leader, and the resident memory of all members (bytes).
pub fn group_members(pgid: u32) -> (Vec<u32>, u64) {
    let mut others = Vec::new();
    let mut rss_pages = 0u64;
    let Ok(rd) = std::fs::read_dir("/proc") else {
        return (others, 0);
    };
    for e in rd.flatten() {
        let name = e.file_name();
        let Some(pid) = name.to_str().and_then(|s| s.parse::<u32>().ok()) else {
            continue;
        };
        let Ok(stat) = std::fs::read_to_string(format!("/proc/{pid}/stat")) else {
            continue;
        };
        let Some(close) = stat.rfind(')') else {
            continue;
        };
        // Fields after the command: state(3) ppid(4) pgrp(5) … rss(24).
        let f: Vec<&str> = stat[close + 1..].split_whitespace().collect();
        if f.len() < 22 {
            continue;
        }
        if f[2].parse::<u32>().ok() != Some(pgid) {
            continue;
        }
        let zombie = f[0] == "Z" || f[0] == "X";
        rss_pages += f[21].parse::<u64>().unwrap_or(0);
        if pid != pgid && !zombie {
            others.push(pid);
        }
    }
    (others, rss_pages * page_size())
}
