//! A run's cgroup: made under the cgroup evalctl itself is in (v2 where the
//! unified hierarchy offers memory and pids, else v1 memory + pids + freezer,
//! with cpuacct where mounted), the kernel's limits written into it, its
//! members, memory, CPU, OOM kills and pids-limit hits read from it, every
//! member signalled with the cgroup frozen, and the cgroup removed at the
//! end — also the cgroups a dead evalctl left (see the `contain` module
//! documentation).

use std::collections::HashSet;
use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Once;
use std::time::{Duration, Instant};

use nix::sys::signal::{kill, Signal};
use nix::unistd::Pid;

use super::mounts::CgroupMounts;
use super::proc::read_proc;
use crate::exec::accounting::{cpu_v1, cpu_v2, keyed_file, CpuTimes};
use crate::store::Containment;

/// The limits a run's cgroup enforces.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct CgroupLimits {
    pub memory_bytes: Option<u64>,
    pub pids: Option<u64>,
}

/// One run's cgroup (v1: one directory per controller; v2: one directory).
#[derive(Debug)]
pub struct Cgroup {
    pub version: Containment,
    /// v2: [dir]; v1: [memory, pids, freezer] and cpuacct where mounted.
    dirs: Vec<PathBuf>,
    removed: bool,
}

static CGROUP_SEQ: AtomicU64 = AtomicU64::new(0);

fn write_file(path: &Path, value: &str) -> Result<(), String> {
    std::fs::OpenOptions::new()
        .write(true)
        .open(path)
        .and_then(|mut f| f.write_all(value.as_bytes()))
        .map_err(|e| format!("cannot write {value:?} to {}: {e}", path.display()))
}

fn read_u64(path: &Path) -> Option<u64> {
    std::fs::read_to_string(path).ok()?.trim().parse().ok()
}

impl Cgroup {
    /// Create a cgroup for one run under evalctl's own cgroups: v2 when the
    /// unified hierarchy offers memory and pids, else v1 (memory, pids and
    /// freezer all needed). `Err` says why neither works.
    pub fn create(mounts: &CgroupMounts, limits: CgroupLimits) -> Result<Cgroup, String> {
        let me = std::process::id();
        let name = format!(
            "evalctl-{me}-{}-{}",
            read_proc(me).map_or(0, |p| p.start),
            CGROUP_SEQ.fetch_add(1, Ordering::SeqCst)
        );
        sweep_dead(mounts);
        let mut why = Vec::new();
        if let Some(parent) = &mounts.v2 {
            match Self::create_v2(parent, &name, limits) {
                Ok(c) => return Ok(c),
                Err(e) => why.push(format!("cgroup v2: {e}")),
            }
        } else {
            why.push("cgroup v2: not mounted".to_string());
        }
        let need = ["memory", "pids", "freezer"];
        let missing: Vec<&str> = need
            .iter()
            .copied()
            .filter(|c| !mounts.v1.contains_key(*c))
            .collect();
        if missing.is_empty() {
            match Self::create_v1(mounts, &name, limits) {
                Ok(c) => return Ok(c),
                Err(e) => why.push(format!("cgroup v1: {e}")),
            }
        } else {
            why.push(format!(
                "cgroup v1: no {} hierarchy mounted",
                missing.join(", ")
            ));
        }
        Err(why.join("; "))
    }

    fn create_v2(parent: &Path, name: &str, limits: CgroupLimits) -> Result<Cgroup, String> {
        let controllers =
            std::fs::read_to_string(parent.join("cgroup.controllers")).map_err(|e| {
                format!(
                    "cannot read {}: {e}",
                    parent.join("cgroup.controllers").display()
                )
            })?;
        let have: HashSet<&str> = controllers.split_whitespace().collect();
        for c in ["memory", "pids"] {
            if !have.contains(c) {
                return Err(format!(
                    "controller {c} not available in {} (it has: {})",
                    parent.display(),
                    controllers.trim()
                ));
            }
        }
        let subtree = parent.join("cgroup.subtree_control");
        let enabled = std::fs::read_to_string(&subtree).unwrap_or_default();
        let on: HashSet<&str> = enabled.split_whitespace().collect();
        if !(on.contains("memory") && on.contains("pids")) {
            // Fails (EBUSY) when evalctl's cgroup holds processes and is not
            // the root: v2 lets only leaves hold processes.
            write_file(&subtree, "+memory +pids").map_err(|e| {
                format!("{e} (evalctl's cgroup must be the root or delegated without processes)")
            })?;
        }
        let dir = parent.join(name);
        std::fs::create_dir(&dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
        let cg = Cgroup {
            version: Containment::CgroupV2,
            dirs: vec![dir.clone()],
            removed: false,
        };
        if let Some(m) = limits.memory_bytes {
            write_file(&dir.join("memory.max"), &m.to_string())?;
            if dir.join("memory.swap.max").exists() {
                write_file(&dir.join("memory.swap.max"), "0")?;
            }
        }
        // The whole run is the unit of an OOM kill, as with the v1 stop below.
        let _ = write_file(&dir.join("memory.oom.group"), "1");
        if let Some(p) = limits.pids {
            write_file(&dir.join("pids.max"), &p.to_string())?;
        }
        Ok(cg)
    }

    fn create_v1(
        mounts: &CgroupMounts,
        name: &str,
        limits: CgroupLimits,
    ) -> Result<Cgroup, String> {
        let mut cg = Cgroup {
            version: Containment::CgroupV1,
            dirs: Vec::new(),
            removed: false,
        };
        for c in ["memory", "pids", "freezer"] {
            let dir = mounts.v1[c].join(name);
            std::fs::create_dir(&dir)
                .map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
            cg.dirs.push(dir);
        }
        // CPU accounting where the hierarchy is there; the run goes without
        // a CPU total (not without containment) where it is not.
        if let Some(parent) = mounts.v1.get("cpuacct") {
            let dir = parent.join(name);
            if std::fs::create_dir(&dir).is_ok() {
                cg.dirs.push(dir);
            }
        }
        if let Some(m) = limits.memory_bytes {
            write_file(&cg.dirs[0].join("memory.limit_in_bytes"), &m.to_string())?;
            // memory+swap = memory: no escape into swap (absent without swap accounting).
            let memsw = cg.dirs[0].join("memory.memsw.limit_in_bytes");
            if memsw.exists() {
                write_file(&memsw, &m.to_string())?;
            }
        }
        if let Some(p) = limits.pids {
            write_file(&cg.dirs[1].join("pids.max"), &p.to_string())?;
        }
        Ok(cg)
    }

    /// The cgroup directory that lists members and memory (v1: memory).
    fn main_dir(&self) -> &Path {
        &self.dirs[0]
    }

    /// Display path(s), for run.json.
    pub fn paths(&self) -> Vec<String> {
        self.dirs.iter().map(|d| d.display().to_string()).collect()
    }

    /// Open every `cgroup.procs` to be written in the child between fork and
    /// exec ([`super::child::join_in_child`]).
    pub fn procs_files(&self) -> Result<Vec<File>, String> {
        self.dirs
            .iter()
            .map(|d| {
                let p = d.join("cgroup.procs");
                std::fs::OpenOptions::new()
                    .write(true)
                    .open(&p)
                    .map_err(|e| format!("cannot open {}: {e}", p.display()))
            })
            .collect()
    }

    /// Pids of the member processes (zombies are not listed).
    pub fn procs(&self) -> Vec<u32> {
        std::fs::read_to_string(self.main_dir().join("cgroup.procs"))
            .unwrap_or_default()
            .lines()
            .filter_map(|l| l.trim().parse().ok())
            .collect()
    }

    /// The run's current memory charge in bytes.
    pub fn memory_current(&self) -> Option<u64> {
        let file = match self.version {
            Containment::CgroupV2 => "memory.current",
            _ => "memory.usage_in_bytes",
        };
        read_u64(&self.main_dir().join(file))
    }

    /// CPU times of the run so far (v2 `cpu.stat`; v1 the cpuacct cgroup,
    /// `None` where that hierarchy is not mounted).
    pub fn cpu_times(&self) -> Option<CpuTimes> {
        match self.version {
            Containment::CgroupV2 => cpu_v2(&self.dirs[0]),
            _ => self.dirs.get(3).and_then(|d| cpu_v1(d)),
        }
    }

    /// The kernel's peak of the charge (v2 before Linux 5.19: none).
    pub fn memory_peak(&self) -> Option<u64> {
        let file = match self.version {
            Containment::CgroupV2 => "memory.peak",
            _ => "memory.max_usage_in_bytes",
        };
        read_u64(&self.main_dir().join(file))
    }

    /// How many processes the kernel's OOM killer has killed in the cgroup.
    pub fn oom_kills(&self) -> u64 {
        match self.version {
            Containment::CgroupV2 => keyed_file(&self.main_dir().join("memory.events"), "oom_kill"),
            _ => keyed_file(&self.main_dir().join("memory.oom_control"), "oom_kill"),
        }
        .unwrap_or(0)
    }

    /// How often a fork failed on `pids.max`.
    pub fn pids_limit_hits(&self) -> u64 {
        let dir = match self.version {
            Containment::CgroupV2 => &self.dirs[0],
            _ => &self.dirs[1],
        };
        keyed_file(&dir.join("pids.events"), "max").unwrap_or(0)
    }

    fn set_frozen(&self, frozen: bool) {
        match self.version {
            Containment::CgroupV2 => {
                let _ = write_file(
                    &self.dirs[0].join("cgroup.freeze"),
                    if frozen { "1" } else { "0" },
                );
            }
            _ => {
                let _ = write_file(
                    &self.dirs[2].join("freezer.state"),
                    if frozen { "FROZEN" } else { "THAWED" },
                );
            }
        }
    }

    fn is_frozen(&self) -> bool {
        match self.version {
            Containment::CgroupV2 => {
                keyed_file(&self.dirs[0].join("cgroup.events"), "frozen") == Some(1)
            }
            _ => std::fs::read_to_string(self.dirs[2].join("freezer.state"))
                .is_ok_and(|s| s.trim() == "FROZEN"),
        }
    }

    /// Send `signal` to every member: freeze (nothing forks meanwhile; up to
    /// 0.5 s for tasks in uninterruptible sleep), signal each, thaw. v2
    /// SIGKILL: `cgroup.kill`. Returns how many processes were signalled.
    pub fn signal(&self, signal: Signal) -> usize {
        if signal == Signal::SIGKILL
            && self.version == Containment::CgroupV2
            && self.dirs[0].join("cgroup.kill").exists()
        {
            let n = self.procs().len();
            if write_file(&self.dirs[0].join("cgroup.kill"), "1").is_ok() {
                return n;
            }
        }
        self.set_frozen(true);
        let until = Instant::now() + Duration::from_millis(500);
        while !self.is_frozen() && Instant::now() < until {
            std::thread::sleep(Duration::from_millis(1));
        }
        let mut n = 0;
        for pid in self.procs() {
            if kill(Pid::from_raw(pid as i32), signal).is_ok() {
                n += 1;
            }
        }
        self.set_frozen(false);
        n
    }

    /// Remove the cgroup (its members must be gone). Retries for up to
    /// `timeout`: the kernel frees a cgroup shortly after its last task.
    pub fn remove(&mut self, timeout: Duration) -> Result<(), String> {
        if self.removed {
            return Ok(());
        }
        let until = Instant::now() + timeout;
        for d in self.dirs.iter().rev() {
            loop {
                match std::fs::remove_dir(d) {
                    Ok(()) => break,
                    Err(e) if e.kind() == std::io::ErrorKind::NotFound => break,
                    Err(e) if Instant::now() >= until => {
                        return Err(format!("cannot remove cgroup {}: {e}", d.display()))
                    }
                    Err(_) => std::thread::sleep(Duration::from_millis(5)),
                }
            }
        }
        self.removed = true;
        Ok(())
    }
}

impl Drop for Cgroup {
    fn drop(&mut self) {
        if !self.removed {
            if !self.procs().is_empty() {
                self.signal(Signal::SIGKILL);
            }
            let _ = self.remove(Duration::from_secs(2));
        }
    }
}

/// The evalctl instance a run cgroup's name `evalctl-<pid>-<start>-<n>` names.
fn owner_of(name: &str) -> Option<(u32, u64)> {
    let mut it = name.strip_prefix("evalctl-")?.split('-');
    let pid = it.next()?.parse().ok()?;
    let start = it.next()?.parse().ok()?;
    it.next()?.parse::<u64>().ok()?;
    Some((pid, start))
}

/// Remove the run cgroups that an evalctl killed without cleaning up (SIGKILL,
/// a crash) left beside ours: every member is SIGKILLed (they are the runs of
/// a dead evalctl, which nothing else would ever stop — as the docker engine
/// removes a dead instance's containers), then the cgroup is removed. Once
/// per evalctl process.
fn sweep_dead(mounts: &CgroupMounts) {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        let parents: Vec<(Containment, Vec<PathBuf>)> = match &mounts.v2 {
            Some(v2) => vec![(Containment::CgroupV2, vec![v2.clone()])],
            None => vec![],
        }
        .into_iter()
        .chain(std::iter::once((
            Containment::CgroupV1,
            ["memory", "pids", "freezer", "cpuacct"]
                .iter()
                .filter_map(|c| mounts.v1.get(*c).cloned())
                .collect(),
        )))
        .collect();
        for (version, dirs) in parents {
            let v1_complete = ["memory", "pids", "freezer"]
                .iter()
                .all(|c| mounts.v1.contains_key(*c));
            if dirs.is_empty() || (version == Containment::CgroupV1 && !v1_complete) {
                continue;
            }
            let Ok(rd) = std::fs::read_dir(&dirs[0]) else {
                continue;
            };
            for e in rd.flatten() {
                let name = e.file_name().to_string_lossy().into_owned();
                let Some((pid, start)) = owner_of(&name) else {
                    continue;
                };
                if read_proc(pid).is_some_and(|p| p.start == start) {
                    continue;
                }
                let mut cg = Cgroup {
                    version,
                    dirs: dirs.iter().map(|d| d.join(&name)).collect(),
                    removed: false,
                };
                for _ in 0..20 {
                    if cg.procs().is_empty() {
                        break;
                    }
                    cg.signal(Signal::SIGKILL);
                    std::thread::sleep(Duration::from_millis(10));
                }
                if let Err(e) = cg.remove(Duration::from_millis(500)) {
                    eprintln!("evalctl: warning: a dead evalctl's run cgroup stays: {e}");
                }
                cg.removed = true;
            }
        }
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn run_cgroup_names_name_their_evalctl() {
        assert_eq!(owner_of("evalctl-4242-987654-3"), Some((4242, 987654)));
        assert_eq!(
            owner_of("evalctl-4242-3"),
            None,
            "older names are not ours to sweep"
        );
        assert_eq!(owner_of("docker"), None);
        assert_eq!(owner_of("evalctl-x-1-2"), None);
    }
}
