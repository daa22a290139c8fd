//! A started container as `supervise` and the signal ladder see it: its end
//! (seen by a task waiting on the engine), the ladder's signals through the
//! kill API, and its cgroup's CPU and peak memory read at every tick while
//! it exists.

use std::path::PathBuf;
use std::sync::mpsc;
use std::time::{Duration, Instant};

use bollard::query_parameters::KillContainerOptionsBuilder;
use bollard::Docker;
use futures_util::StreamExt;
use nix::sys::signal::Signal;
use tokio::runtime::Runtime;

use super::cgroup::ProcessCgroup;
use crate::exec::accounting::CpuTimes;
use crate::exec::sample::Usage;
use crate::exec::supervision::Supervised;
use crate::signals::ladder::LadderTarget;
use crate::store::ExitStatus;

/// Exit status from a container exit code (see the module docs).
pub fn exit_from_code(code: i64) -> ExitStatus {
    if (129..=192).contains(&code) {
        let n = (code - 128) as i32;
        ExitStatus {
            code: None,
            signal: Some(n),
            signal_name: Signal::try_from(n).ok().map(|s| s.as_str().to_string()),
        }
    } else {
        ExitStatus {
            code: Some(code as i32),
            signal: None,
            signal_name: None,
        }
    }
}

/// The end of container `id`, seen by a task waiting on the engine: its exit
/// code, or why it could not be seen. Asked only after the start: the
/// default condition `not-running` answers at once (exit 0) for a container
/// that is merely created.
pub fn wait_for_end(
    rt: &Runtime,
    docker: &Docker,
    id: &str,
) -> mpsc::Receiver<Result<i64, String>> {
    let (tx, exit_rx) = mpsc::channel();
    let docker = docker.clone();
    let wid = id.to_string();
    rt.spawn(async move {
        let mut s = docker.wait_container(
            &wid,
            None::<bollard::query_parameters::WaitContainerOptions>,
        );
        let r = match s.next().await {
            Some(Ok(w)) => Ok(w.status_code),
            // bollard 0.21: a non-zero exit arrives as an error with the code.
            Some(Err(bollard::errors::Error::DockerContainerWaitError { code, .. })) => Ok(code),
            Some(Err(e)) => Err(e.to_string()),
            None => Err("the wait stream ended without a status".into()),
        };
        let _ = tx.send(r);
    });
    exit_rx
}

/// A started container as `supervise` and the ladder see it.
pub struct Running<'a> {
    rt: &'a Runtime,
    docker: &'a Docker,
    id: String,
    exit_rx: mpsc::Receiver<Result<i64, String>>,
    /// The exit code, or why it could not be seen (once the container ended).
    pub exit: Option<Result<i64, String>>,
    cgroup_peak: Vec<PathBuf>,
    peak: Option<u64>,
    /// The container's cgroup (from its init process), while it exists.
    pub cgroup: Option<ProcessCgroup>,
    /// The last CPU reading of the container's cgroup: the engine removes
    /// the cgroup when the container ends, so this is the total.
    pub cpu: Option<CpuTimes>,
    cpu_read: Instant,
}

impl<'a> Running<'a> {
    /// Container `id`, started, whose end `exit_rx` reports; `cgroup` from
    /// its init process.
    pub fn new(
        rt: &'a Runtime,
        docker: &'a Docker,
        id: &str,
        exit_rx: mpsc::Receiver<Result<i64, String>>,
        cgroup: Option<ProcessCgroup>,
    ) -> Running<'a> {
        let mut running = Running {
            rt,
            docker,
            id: id.to_string(),
            exit_rx,
            exit: None,
            cgroup_peak: vec![
                PathBuf::from(format!(
                    "/sys/fs/cgroup/memory/docker/{id}/memory.max_usage_in_bytes"
                )),
                PathBuf::from(format!(
                    "/sys/fs/cgroup/system.slice/docker-{id}.scope/memory.peak"
                )),
                PathBuf::from(format!("/sys/fs/cgroup/docker/{id}/memory.peak")),
            ],
            peak: None,
            cgroup,
            cpu: None,
            cpu_read: Instant::now(),
        };
        running.read_cpu();
        running
    }
}

impl Running<'_> {
    /// Has the container ended? Waits up to `timeout` for its end.
    pub fn ended(&mut self, timeout: Duration) -> bool {
        if self.exit.is_some() {
            return true;
        }
        let r = if timeout.is_zero() {
            self.exit_rx.try_recv().ok()
        } else {
            self.exit_rx.recv_timeout(timeout).ok()
        };
        if let Some(r) = r {
            self.exit = Some(r);
        }
        self.exit.is_some()
    }

    /// Read the container's CPU times (cheap: one small file), at most every
    /// few milliseconds.
    pub fn read_cpu(&mut self) {
        if self.cpu.is_some() && self.cpu_read.elapsed() < CPU_READ {
            return;
        }
        self.cpu_read = Instant::now();
        if let Some(c) = self.cgroup.as_ref().and_then(|c| c.cpu_times()) {
            if self.cpu.is_none_or(|old| c.total_s >= old.total_s) {
                self.cpu = Some(c);
            }
        }
    }

    /// The container's peak memory so far: its cgroup's peak, else the
    /// first engine cgroup path that reads, never below an earlier peak.
    pub fn sample_peak(&mut self) -> Option<u64> {
        if let Some(v) = self.cgroup.as_ref().and_then(|c| c.memory_peak()) {
            self.peak = Some(self.peak.map_or(v, |q| q.max(v)));
            return self.peak;
        }
        for p in &self.cgroup_peak {
            if let Some(v) = std::fs::read_to_string(p)
                .ok()
                .and_then(|s| s.trim().parse::<u64>().ok())
            {
                self.peak = Some(self.peak.map_or(v, |q| q.max(v)));
                return self.peak;
            }
        }
        self.peak
    }
}

impl LadderTarget for Running<'_> {
    fn signal(&mut self, signal: Signal) -> std::io::Result<bool> {
        if self.ended(Duration::ZERO) {
            return Ok(false);
        }
        let opts = KillContainerOptionsBuilder::default()
            .signal(signal.as_str())
            .build();
        match self
            .rt
            .block_on(self.docker.kill_container(&self.id, Some(opts)))
        {
            Ok(()) => Ok(true),
            // 409: not running; 404: gone.
            Err(bollard::errors::Error::DockerResponseServerError {
                status_code: 404 | 409,
                ..
            }) => Ok(false),
            Err(e) => Err(std::io::Error::other(e.to_string())),
        }
    }

    fn wait_stopped(&mut self, timeout: Duration) -> bool {
        self.ended(timeout)
    }
}

/// How often the container's CPU counter is read at most (the total is the
/// last reading before the container ends).
const CPU_READ: Duration = Duration::from_millis(5);

impl Supervised for Running<'_> {
    fn poll_exit(&mut self, timeout: Duration) -> Option<ExitStatus> {
        self.read_cpu();
        if self.ended(timeout) {
            match &self.exit {
                Some(Ok(code)) => Some(exit_from_code(*code)),
                _ => Some(ExitStatus::default()),
            }
        } else {
            None
        }
    }

    fn memory_bytes(&mut self) -> Option<u64> {
        self.sample_peak()
    }

    fn usage(&mut self) -> Usage {
        self.read_cpu();
        let current = self.cgroup.as_ref().and_then(|c| c.memory_current());
        Usage {
            cpu_s: self.cpu.map(|c| c.total_s),
            memory_bytes: current.or_else(|| self.sample_peak()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exit_codes_above_128_are_signals() {
        let e = exit_from_code(137);
        assert_eq!(
            (e.code, e.signal, e.signal_name.as_deref()),
            (None, Some(9), Some("SIGKILL"))
        );
        let e = exit_from_code(3);
        assert_eq!((e.code, e.signal), (Some(3), None));
        let e = exit_from_code(255);
        assert_eq!((e.code, e.signal), (Some(255), None));
    }
}
