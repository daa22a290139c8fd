//! CPU accounting primitives: what the kernel counts of a process, a process
//! tree or a cgroup, turned into seconds. Every engine's final CPU totals and
//! every sample's CPU reading come from these readers; the module sits at the
//! bottom of `exec/` and imports nothing from it, so containment, sampling and
//! the engines can all use it.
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

use std::path::Path;

/// CPU time of a run's whole tree or container, seconds.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct CpuTimes {
    /// user + system.
    pub total_s: f64,
    pub user_s: Option<f64>,
    pub system_s: Option<f64>,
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

/// The text of a small kernel file (`None` when it cannot be read).
pub fn read_text(path: &Path) -> Option<String> {
    std::fs::read_to_string(path).ok()
}

/// The number after `key ` in `key value` lines (cpu.stat, cpuacct.stat,
/// memory.events, memory.oom_control, pids.events, cgroup.events).
pub fn keyed(text: &str, key: &str) -> Option<u64> {
    text.lines().find_map(|l| {
        let (k, v) = l.split_once(' ')?;
        (k == key).then(|| v.trim().parse().ok()).flatten()
    })
}

/// [`keyed`] of a file (`None` when it cannot be read).
pub fn keyed_file(path: &Path, key: &str) -> Option<u64> {
    keyed(&read_text(path)?, key)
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

#[cfg(test)]
mod tests {
    use super::*;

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

    #[test]
    fn keyed_files() {
        let dir = tempfile::tempdir().expect("tempdir");
        let f = dir.path().join("memory.oom_control");
        std::fs::write(&f, "oom_kill_disable 0\nunder_oom 0\noom_kill 3\n").expect("write");
        assert_eq!(keyed_file(&f, "oom_kill"), Some(3));
        assert_eq!(keyed_file(&f, "oom_kill_disable"), Some(0));
        assert_eq!(keyed_file(&f, "absent"), None);
        assert_eq!(keyed_file(&dir.path().join("absent"), "oom_kill"), None);
    }
}
