//! Containment of a local run: every process a runner starts belongs to the
//! run, whatever session or process group it moves to (`setsid`, a double
//! fork), so the ladder, the straggler kill and the memory measure reach all
//! of them.
//!
//! Two ways, chosen per run by [`Containment::prepare`]:
//!
//! - **A cgroup of its own** (`cgroup-v2` where the unified hierarchy has the
//!   memory and pids controllers, else `cgroup-v1` where the v1 memory,
//!   pids and freezer hierarchies are mounted; both need the right to create
//!   cgroups, i.e. root or a delegated subtree). The cgroup is made under the
//!   cgroup evalctl itself is in (so a Slurm job's or a container's limits
//!   still bound the run), named `evalctl-<evalctl pid>-<its start time>-<n>`
//!   (the cgroups of an evalctl that died without removing them are emptied
//!   with SIGKILL and removed by the next evalctl); the runner joins
//!   it between fork and exec (it writes `0` to `cgroup.procs`), so its first
//!   instruction already runs inside, and everything it forks inherits it —
//!   no process can leave a cgroup on its own. The kernel enforces
//!   `limits.memory` (`memory.limit_in_bytes` + `memory.memsw.limit_in_bytes`
//!   / `memory.max` + `memory.swap.max = 0`: no escape into swap) and
//!   `limits.pids` (`pids.max`). The members are `cgroup.procs`; the ladder
//!   freezes the cgroup, signals every member and thaws it (v2's SIGKILL is
//!   one write to `cgroup.kill`), so nothing forks between listing and
//!   signalling. Memory is the cgroup's charge (`memory.usage_in_bytes` /
//!   `memory.current`: resident memory + page cache of the run), the peak is
//!   the kernel's (`memory.max_usage_in_bytes` / `memory.peak`), and an OOM
//!   kill by the kernel (`oom_kill` in `memory.oom_control` /
//!   `memory.events`) stops the whole run at once (v2 also sets
//!   `memory.oom.group`). The cgroup is removed when the run has ended.
//! - **`subreaper`** when no cgroup can be made (not root, no controller,
//!   v2 without delegation) or `EVALCTL_CONTAINMENT=subreaper`: evalctl and
//!   the runner both become child subreapers (`PR_SET_CHILD_SUBREAPER`;
//!   evalctl's is set once, the runner's between fork and exec, kept across
//!   exec), so an orphaned descendant re-parents to the runner while it lives
//!   and to evalctl after, never to init. The run's members are found in a
//!   `/proc` scan: the runner, its process group, every known member's
//!   children (by `ppid`, repeatedly; a member stays known by pid + start
//!   time wherever it moves), and every child of evalctl whose environment
//!   carries this run's `EVALCTL_RUN_KEY`. The ladder signals the group and
//!   every member; SIGKILL is repeated over fresh scans until no member is
//!   left. Memory is the sum of the members' RSS (sampled), and the limit is
//!   enforced by evalctl from those samples, as before. Limits: a process that
//!   clears its environment *and* is orphaned in the last scan interval before
//!   the runner exits is not seen; `limits.pids` is not enforced.
//!
//! **Reaping.** evalctl reaps only processes it knows are a run's members (by
//! pid and start time) and that are its own zombie children — never with
//! `waitpid(-1)` — so the statuses of children other code waits for
//! (`std::process::Child`, the runner leader's pidfd) are never taken.
//! An orphan adopted by evalctl that no run claims stays a zombie until
//! evalctl exits.

use std::collections::{BTreeMap, HashMap, HashSet};
use std::fs::File;
use std::io::Write;
use std::os::fd::AsRawFd;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex, Once};
use std::time::{Duration, Instant};

use nix::errno::Errno;
use nix::sys::signal::{kill, killpg, Signal};
use nix::unistd::Pid;

pub use crate::store::Containment;

/// `EVALCTL_CONTAINMENT`: `auto` (default: a cgroup where possible, else
/// subreaper), `cgroup` (a cgroup or the run fails to start), `subreaper`.
pub const CONTAINMENT_ENV: &str = "EVALCTL_CONTAINMENT";

/// What `EVALCTL_CONTAINMENT` asks for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Choice {
    Auto,
    Cgroup,
    Subreaper,
}

impl Choice {
    pub fn from_env() -> Result<Choice, String> {
        match std::env::var(CONTAINMENT_ENV).as_deref().map(str::trim) {
            Err(_) | Ok("") | Ok("auto") => Ok(Choice::Auto),
            Ok("cgroup") => Ok(Choice::Cgroup),
            Ok("subreaper") => Ok(Choice::Subreaper),
            Ok(other) => Err(format!(
                "{CONTAINMENT_ENV}={other:?} is not one of auto, cgroup, subreaper"
            )),
        }
    }
}

// ---------------------------------------------------------------------------
// The process table

/// One process as `/proc/<pid>/stat` shows it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ProcInfo {
    pub pid: u32,
    pub ppid: u32,
    pub pgid: u32,
    /// Start time in clock ticks since boot: with the pid, it names one process.
    pub start: u64,
    pub zombie: bool,
    pub rss_pages: u64,
    /// utime + stime + cutime + cstime, clock ticks: the process and the
    /// children it waited for.
    pub cpu_ticks: u64,
}

/// Parse `/proc/<pid>/stat` (the command may contain spaces and parentheses:
/// fields are counted after the last `)`).
pub fn parse_stat(pid: u32, stat: &str) -> Option<ProcInfo> {
    let close = stat.rfind(')')?;
    let f: Vec<&str> = stat[close + 1..].split_whitespace().collect();
    if f.len() < 22 {
        return None;
    }
    Some(ProcInfo {
        pid,
        ppid: f[1].parse().ok()?,
        pgid: f[2].parse().ok()?,
        start: f[19].parse().ok()?,
        zombie: f[0] == "Z" || f[0] == "X",
        rss_pages: f[21].parse().unwrap_or(0),
        cpu_ticks: f[11..15]
            .iter()
            .map(|v| v.parse::<u64>().unwrap_or(0))
            .sum(),
    })
}

pub fn read_proc(pid: u32) -> Option<ProcInfo> {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).ok()?;
    parse_stat(pid, &stat)
}

/// Live processes of this machine (other than evalctl itself) whose
/// environment carries `EVALCTL_RUN_KEY=<run_key>` exactly — every process a
/// run's runner started inherits it unless it cleared its environment. Only
/// processes whose environment this user may read are seen (one's own, or
/// all as root). Used to find a run's orphans when no runner pid was
/// recorded (an evalctl killed between the spawn and the record).
pub fn processes_with_run_key(run_key: &str) -> Vec<ProcInfo> {
    let mut key_env = format!("EVALCTL_RUN_KEY={run_key}").into_bytes();
    key_env.push(0);
    let me = std::process::id();
    let mut found: Vec<ProcInfo> = processes(Duration::ZERO)
        .values()
        .filter(|p| p.pid != me && !p.zombie)
        .filter(|p| {
            std::fs::read(format!("/proc/{}/environ", p.pid)).is_ok_and(|env| {
                env.split_inclusive(|&b| b == 0)
                    .any(|kv| kv == key_env.as_slice())
            })
        })
        .cloned()
        .collect();
    found.sort_by_key(|p| p.pid);
    found
}

type Table = Arc<HashMap<u32, ProcInfo>>;

static TABLE: Mutex<Option<(Instant, Table)>> = Mutex::new(None);

/// Every process of the machine, from one `/proc` scan no older than
/// `max_age` (one scan serves every run of a batch within that time).
pub fn processes(max_age: Duration) -> Table {
    let mut guard = match TABLE.lock() {
        Ok(g) => g,
        Err(p) => p.into_inner(),
    };
    if let Some((at, t)) = guard.as_ref() {
        if at.elapsed() <= max_age {
            return t.clone();
        }
    }
    let mut map = HashMap::new();
    if let Ok(rd) = std::fs::read_dir("/proc") {
        for e in rd.flatten() {
            let Some(pid) = e.file_name().to_str().and_then(|s| s.parse::<u32>().ok()) else {
                continue;
            };
            if let Some(p) = read_proc(pid) {
                map.insert(pid, p);
            }
        }
    }
    let t = Arc::new(map);
    *guard = Some((Instant::now(), t.clone()));
    t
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

/// Make evalctl a child subreaper (once per process).
pub fn become_subreaper() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // SAFETY: prctl with integer arguments.
        unsafe { libc::prctl(libc::PR_SET_CHILD_SUBREAPER, 1, 0, 0, 0) };
    });
}

// ---------------------------------------------------------------------------
// Cgroups

/// Where cgroup hierarchies are mounted and where evalctl sits in them.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CgroupMounts {
    /// The unified (v2) hierarchy: evalctl's own cgroup directory.
    pub v2: Option<PathBuf>,
    /// v1 controller name → evalctl's own cgroup directory in that hierarchy.
    pub v1: BTreeMap<String, PathBuf>,
}

impl CgroupMounts {
    /// From `/proc/self/mountinfo` and `/proc/self/cgroup`.
    pub fn of_self() -> CgroupMounts {
        let mountinfo = std::fs::read_to_string("/proc/self/mountinfo").unwrap_or_default();
        let cgroup = std::fs::read_to_string("/proc/self/cgroup").unwrap_or_default();
        CgroupMounts::parse(&mountinfo, &cgroup)
    }

    pub fn parse(mountinfo: &str, cgroup: &str) -> CgroupMounts {
        // Own path per hierarchy: "4:memory:/a/b", "0::/a" (v2).
        let mut own_v1: Vec<(Vec<String>, String)> = Vec::new();
        let mut own_v2: Option<String> = None;
        for line in cgroup.lines() {
            let mut it = line.splitn(3, ':');
            let (Some(id), Some(ctl), Some(path)) = (it.next(), it.next(), it.next()) else {
                continue;
            };
            if id == "0" && ctl.is_empty() {
                own_v2 = Some(path.to_string());
            } else {
                own_v1.push((
                    ctl.split(',').map(str::to_string).collect(),
                    path.to_string(),
                ));
            }
        }
        let mut out = CgroupMounts {
            v2: None,
            v1: BTreeMap::new(),
        };
        for line in mountinfo.lines() {
            // id parent maj:min root mountpoint opts [optional…] - fstype source superopts
            let Some((left, right)) = line.split_once(" - ") else {
                continue;
            };
            let l: Vec<&str> = left.split(' ').collect();
            let r: Vec<&str> = right.split(' ').collect();
            if l.len() < 5 || r.len() < 3 {
                continue;
            }
            let (root, mountpoint) = (l[3], unescape_mount(l[4]));
            let inside = |own: &str| -> Option<PathBuf> {
                let rel = if root == "/" {
                    own
                } else {
                    own.strip_prefix(root)?
                };
                Some(Path::new(&mountpoint).join(rel.trim_start_matches('/')))
            };
            match r[0] {
                "cgroup2" => {
                    if let Some(own) = &own_v2 {
                        out.v2 = inside(own).or(out.v2);
                    }
                }
                "cgroup" => {
                    for opt in r[2].split(',') {
                        if let Some((_, own)) = own_v1
                            .iter()
                            .find(|(ctls, _)| ctls.iter().any(|c| c == opt))
                        {
                            if let Some(dir) = inside(own) {
                                out.v1.insert(opt.to_string(), dir);
                            }
                        }
                    }
                }
                _ => {}
            }
        }
        out
    }
}

/// mountinfo escapes space, tab, newline and backslash as octal.
fn unescape_mount(s: &str) -> String {
    s.replace("\\040", " ")
        .replace("\\011", "\t")
        .replace("\\012", "\n")
        .replace("\\134", "\\")
}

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

/// `key value` lines (memory.events, memory.oom_control, pids.events).
fn keyed(path: &Path, key: &str) -> Option<u64> {
    let text = std::fs::read_to_string(path).ok()?;
    text.lines().find_map(|l| {
        let (k, v) = l.split_once(' ')?;
        (k == key).then(|| v.trim().parse().ok()).flatten()
    })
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
    /// exec ([`join_in_child`]).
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
    pub fn cpu_times(&self) -> Option<super::sample::CpuTimes> {
        match self.version {
            Containment::CgroupV2 => super::sample::cpu_v2(&self.dirs[0]),
            _ => self.dirs.get(3).and_then(|d| super::sample::cpu_v1(d)),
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
            Containment::CgroupV2 => keyed(&self.main_dir().join("memory.events"), "oom_kill"),
            _ => keyed(&self.main_dir().join("memory.oom_control"), "oom_kill"),
        }
        .unwrap_or(0)
    }

    /// How often a fork failed on `pids.max`.
    pub fn pids_limit_hits(&self) -> u64 {
        let dir = match self.version {
            Containment::CgroupV2 => &self.dirs[0],
            _ => &self.dirs[1],
        };
        keyed(&dir.join("pids.events"), "max").unwrap_or(0)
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
                keyed(&self.dirs[0].join("cgroup.events"), "frozen") == Some(1)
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

/// Between fork and exec of the runner: join the cgroup (write "0", i.e.
/// "this process", to each `cgroup.procs`) and/or become a child subreaper.
/// Only async-signal-safe calls (write, prctl).
pub fn join_in_child(procs_fds: &[i32], subreaper: bool) -> std::io::Result<()> {
    for &fd in procs_fds {
        // SAFETY: writing one byte from a static buffer to an fd we own.
        let r = unsafe { libc::write(fd, b"0".as_ptr().cast(), 1) };
        if r != 1 {
            return Err(std::io::Error::last_os_error());
        }
    }
    if subreaper {
        // SAFETY: prctl with integer arguments.
        if unsafe { libc::prctl(libc::PR_SET_CHILD_SUBREAPER, 1, 0, 0, 0) } != 0 {
            return Err(std::io::Error::last_os_error());
        }
    }
    Ok(())
}

/// Raw fds of `files` (they must outlive the spawn).
pub fn raw_fds(files: &[File]) -> Vec<i32> {
    files.iter().map(|f| f.as_raw_fd()).collect()
}

// ---------------------------------------------------------------------------
// A run's process tree

/// How a run is contained, decided before its runner starts.
pub enum Plan {
    Cgroup(Cgroup),
    /// With why no cgroup was made (`None`: asked for by `EVALCTL_CONTAINMENT`).
    Subreaper(Option<String>),
}

impl Plan {
    /// Decide how to contain a run with these limits.
    pub fn prepare(choice: Choice, limits: CgroupLimits) -> Result<Plan, String> {
        if choice == Choice::Subreaper {
            return Ok(Plan::Subreaper(None));
        }
        match Cgroup::create(&CgroupMounts::of_self(), limits) {
            Ok(c) => Ok(Plan::Cgroup(c)),
            Err(e) if choice == Choice::Cgroup => Err(format!(
                "{CONTAINMENT_ENV}=cgroup but no cgroup can be made: {e}"
            )),
            Err(e) => Ok(Plan::Subreaper(Some(e))),
        }
    }

    pub fn containment(&self) -> Containment {
        match self {
            Plan::Cgroup(c) => c.version,
            Plan::Subreaper(_) => Containment::Subreaper,
        }
    }
}

/// The processes of one run: its leader and every descendant, however they
/// detached (see the module documentation).
pub struct RunTree {
    leader: u32,
    leader_start: Option<u64>,
    key_env: Vec<u8>,
    cgroup: Option<Cgroup>,
    /// Members ever seen: pid → start time (zombies included until reaped).
    known: HashMap<u32, u64>,
    /// Children of evalctl whose environment was read and is not this run's.
    not_ours: HashSet<(u32, u64)>,
    /// rusage of the orphans reaped by [`RunTree::reap_adopted`].
    adopted_cpu: super::sample::CpuTimes,
}

/// The live members of a run at one moment.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Members {
    /// Live (non-zombie) members other than the leader.
    pub others: Vec<u32>,
    pub leader_alive: bool,
    /// Sum of the live members' resident set sizes (subreaper), or the
    /// cgroup's charge.
    pub memory_bytes: u64,
    /// Cumulative CPU seconds of the run so far: the cgroup's, or (subreaper)
    /// the live members' own and waited-for children's plus the orphans
    /// evalctl reaped.
    pub cpu_s: Option<f64>,
}

/// How old a `/proc` scan may be for the supervision loop.
const SCAN_AGE: Duration = Duration::from_millis(10);

impl RunTree {
    pub fn new(leader: u32, run_key: &str, cgroup: Option<Cgroup>) -> RunTree {
        let leader_start = read_proc(leader).map(|p| p.start);
        let mut key_env = format!("EVALCTL_RUN_KEY={run_key}").into_bytes();
        key_env.push(0);
        RunTree {
            leader,
            leader_start,
            key_env,
            cgroup,
            known: HashMap::new(),
            not_ours: HashSet::new(),
            adopted_cpu: super::sample::CpuTimes {
                total_s: 0.0,
                user_s: Some(0.0),
                system_s: Some(0.0),
            },
        }
    }

    pub fn cgroup(&self) -> Option<&Cgroup> {
        self.cgroup.as_ref()
    }

    pub fn cgroup_mut(&mut self) -> Option<&mut Cgroup> {
        self.cgroup.as_mut()
    }

    pub fn containment(&self) -> Containment {
        self.cgroup
            .as_ref()
            .map_or(Containment::Subreaper, |c| c.version)
    }

    fn environ_is_ours(&self, pid: u32) -> bool {
        std::fs::read(format!("/proc/{pid}/environ")).is_ok_and(|env| {
            env.split_inclusive(|&b| b == 0)
                .any(|kv| kv == self.key_env.as_slice())
        })
    }

    /// Look at the run now (`fresh`: a new `/proc` scan, not a shared one).
    pub fn members(&mut self, fresh: bool) -> Members {
        self.members_aged(if fresh { Duration::ZERO } else { SCAN_AGE })
    }

    /// Look at the run through a `/proc` scan no older than `max_age` (the
    /// resource sampler takes the supervision's latest scan instead of a
    /// scan of its own).
    pub fn members_aged(&mut self, max_age: Duration) -> Members {
        if let Some(cg) = &self.cgroup {
            let mut m = Members::default();
            for pid in cg.procs() {
                let Some(p) = read_proc(pid) else { continue };
                self.known.insert(pid, p.start);
                if p.zombie {
                    continue;
                }
                if pid == self.leader {
                    m.leader_alive = true;
                } else {
                    m.others.push(pid);
                }
            }
            m.memory_bytes = cg.memory_current().unwrap_or(0);
            m.cpu_s = cg.cpu_times().map(|c| c.total_s);
            return m;
        }
        let table = processes(max_age);
        let me = std::process::id();
        let same = |p: &ProcInfo, start: u64| p.start == start;
        // Seeds: the leader, the known members still alive, its group,
        // evalctl's children carrying the run key.
        let mut members: HashSet<u32> = HashSet::new();
        if let (Some(p), Some(s)) = (table.get(&self.leader), self.leader_start) {
            if same(p, s) {
                members.insert(self.leader);
            }
        }
        self.known
            .retain(|pid, start| table.get(pid).is_some_and(|p| p.start == *start));
        members.extend(self.known.keys().copied());
        let mut children: HashMap<u32, Vec<u32>> = HashMap::new();
        for p in table.values() {
            children.entry(p.ppid).or_default().push(p.pid);
            if p.pgid == self.leader && self.leader_start.is_some() {
                members.insert(p.pid);
            }
        }
        for &pid in children.get(&me).map(Vec::as_slice).unwrap_or(&[]) {
            let Some(p) = table.get(&pid) else { continue };
            if pid == self.leader || members.contains(&pid) || p.zombie {
                continue;
            }
            if self.not_ours.contains(&(pid, p.start)) {
                continue;
            }
            if self.environ_is_ours(pid) {
                members.insert(pid);
            } else {
                self.not_ours.insert((pid, p.start));
            }
        }
        // Close over children.
        let mut stack: Vec<u32> = members.iter().copied().collect();
        while let Some(pid) = stack.pop() {
            for &c in children.get(&pid).map(Vec::as_slice).unwrap_or(&[]) {
                if members.insert(c) {
                    stack.push(c);
                }
            }
        }
        let mut m = Members::default();
        let mut rss = 0u64;
        let mut ticks = 0u64;
        for pid in members {
            let Some(p) = table.get(&pid) else { continue };
            self.known.insert(pid, p.start);
            ticks += p.cpu_ticks;
            if p.zombie {
                continue;
            }
            rss += p.rss_pages;
            if pid == self.leader {
                m.leader_alive = true;
            } else {
                m.others.push(pid);
            }
        }
        self.not_ours
            .retain(|(pid, start)| table.get(pid).is_some_and(|p| p.start == *start));
        m.memory_bytes = rss * page_size();
        m.cpu_s = Some(ticks as f64 / super::sample::clock_ticks() + self.adopted_cpu.total_s);
        m
    }

    /// CPU times of the orphans evalctl reaped for this run (their rusage).
    pub fn adopted_cpu(&self) -> super::sample::CpuTimes {
        self.adopted_cpu
    }

    /// Reap the known members that are evalctl's own zombie children (orphans
    /// it adopted as subreaper), never the leader (reaped by its owner) and
    /// never a process not known as this run's.
    pub fn reap_adopted(&mut self) {
        let me = std::process::id();
        let mut gone = Vec::new();
        for (&pid, &start) in &self.known {
            if pid == self.leader {
                continue;
            }
            match read_proc(pid) {
                Some(p) if p.start == start && p.zombie && p.ppid == me => {
                    let mut status = 0;
                    // SAFETY: zeroed rusage is a valid out-parameter.
                    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
                    // SAFETY: pid is our zombie child (checked by ppid and start time).
                    let r =
                        unsafe { libc::wait4(pid as i32, &mut status, libc::WNOHANG, &mut usage) };
                    if r == pid as i32 {
                        self.adopted_cpu = self.adopted_cpu + super::sample::rusage_times(&usage);
                        gone.push(pid);
                    }
                }
                Some(p) if p.start == start => {}
                _ => gone.push(pid),
            }
        }
        for pid in gone {
            self.known.remove(&pid);
        }
    }

    /// Send `signal` to every live member. Without a cgroup: once to the
    /// leader's process group, once to each member outside it; a SIGKILL is
    /// repeated over fresh scans (up to `kill_for`) until no member is left,
    /// so a process forked meanwhile is caught too. Returns whether anything
    /// was signalled.
    pub fn signal(&mut self, signal: Signal, kill_for: Duration) -> std::io::Result<bool> {
        let m = self.members(true);
        if !m.leader_alive && m.others.is_empty() {
            return Ok(false);
        }
        if let Some(cg) = &self.cgroup {
            return Ok(cg.signal(signal) > 0 || m.leader_alive);
        }
        let group_exists = self.leader_start.is_some();
        let mut sent = false;
        if group_exists {
            match killpg(Pid::from_raw(self.leader as i32), signal) {
                Ok(()) => sent = true,
                Err(Errno::ESRCH) => {}
                Err(e) => return Err(std::io::Error::from(e)),
            }
        }
        let until = Instant::now() + kill_for;
        let mut others = m.others;
        loop {
            for pid in &others {
                let Some(p) = read_proc(*pid) else { continue };
                // The group already got it (and pid reuse: the start time must match).
                if (group_exists && p.pgid == self.leader) || self.known.get(pid) != Some(&p.start)
                {
                    continue;
                }
                if kill(Pid::from_raw(*pid as i32), signal).is_ok() {
                    sent = true;
                }
            }
            if signal != Signal::SIGKILL || Instant::now() >= until {
                break;
            }
            self.reap_adopted();
            let m = self.members(true);
            if m.others.is_empty() && !m.leader_alive {
                break;
            }
            if group_exists {
                let _ = killpg(Pid::from_raw(self.leader as i32), signal);
            }
            others = m.others;
            std::thread::sleep(Duration::from_millis(2));
        }
        Ok(sent)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stat_fields_after_the_command() {
        let s = "4242 (a (weird) cmd) S 1 4242 4242 0 -1 4194560 1 0 0 0 0 0 0 0 20 0 1 0 987654 1000 321 18446744073709551615";
        let p = parse_stat(4242, s).expect("parse");
        assert_eq!(
            (p.ppid, p.pgid, p.start, p.rss_pages),
            (1, 4242, 987654, 321)
        );
        assert!(!p.zombie);
        let z = s.replace(") S ", ") Z ");
        assert!(parse_stat(4242, &z).expect("parse").zombie);
        assert_eq!(parse_stat(1, "1 (x) S 0"), None);
    }

    #[test]
    fn mounts_and_own_paths() {
        let mountinfo = "\
32 23 0:29 / /sys/fs/cgroup rw,relatime - tmpfs tmpfs rw,mode=755
36 32 0:33 / /sys/fs/cgroup/memory rw,relatime - cgroup cgroup rw,memory
38 32 0:35 / /sys/fs/cgroup/freezer rw,relatime - cgroup cgroup rw,freezer
40 32 0:37 /outer /sys/fs/cgroup/pids rw,relatime - cgroup cgroup rw,pids
33 32 0:30 / /sys/fs/cgroup/cpu,cpuacct rw,relatime - cgroup cgroup rw,cpu,cpuacct
42 32 0:39 / /sys/fs/cgroup/unified rw,relatime - cgroup2 cgroup2 rw
";
        let cgroup = "\
8:pids:/outer/job
6:freezer:/
4:memory:/process_api/f6af
1:cpu,cpuacct:/x
0::/
";
        let m = CgroupMounts::parse(mountinfo, cgroup);
        assert_eq!(m.v2.as_deref(), Some(Path::new("/sys/fs/cgroup/unified")));
        assert_eq!(
            m.v1["memory"],
            PathBuf::from("/sys/fs/cgroup/memory/process_api/f6af")
        );
        assert_eq!(m.v1["freezer"], PathBuf::from("/sys/fs/cgroup/freezer"));
        // The mount's root is stripped from the own path.
        assert_eq!(m.v1["pids"], PathBuf::from("/sys/fs/cgroup/pids/job"));
        assert_eq!(
            m.v1["cpuacct"],
            PathBuf::from("/sys/fs/cgroup/cpu,cpuacct/x")
        );
        // No cgroup2 line for us: no v2.
        let m = CgroupMounts::parse(mountinfo, "4:memory:/\n");
        assert_eq!(m.v2, None);
        assert!(!m.v1.contains_key("pids"));
    }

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

    #[test]
    fn keyed_files() {
        let dir = tempfile::tempdir().expect("tempdir");
        let f = dir.path().join("memory.oom_control");
        std::fs::write(&f, "oom_kill_disable 0\nunder_oom 0\noom_kill 3\n").expect("write");
        assert_eq!(keyed(&f, "oom_kill"), Some(3));
        assert_eq!(keyed(&f, "oom_kill_disable"), Some(0));
        assert_eq!(keyed(&f, "absent"), None);
    }
}
