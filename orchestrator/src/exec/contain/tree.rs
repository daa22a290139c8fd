//! A run's processes: its leader and every descendant, however they
//! detached. In a cgroup the members are `cgroup.procs`; without one
//! (subreaper) they are found in `/proc` scans (see the `contain` module
//! documentation). Here the run's memory and CPU are read, its adopted
//! orphans reaped and every member signalled.

use std::collections::{HashMap, HashSet};
use std::sync::Once;
use std::time::{Duration, Instant};

use nix::errno::Errno;
use nix::sys::signal::{kill, killpg, Signal};
use nix::unistd::Pid;

use super::cgroup::Cgroup;
use super::proc::{page_size, processes, read_proc, ProcInfo};
use crate::exec::accounting::{clock_ticks, rusage_times, CpuTimes};
use crate::store::Containment;

/// Make evalctl a child subreaper (once per process).
pub fn become_subreaper() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // SAFETY: prctl with integer arguments.
        unsafe { libc::prctl(libc::PR_SET_CHILD_SUBREAPER, 1, 0, 0, 0) };
    });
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
    adopted_cpu: CpuTimes,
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
            adopted_cpu: CpuTimes {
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
        m.cpu_s = Some(ticks as f64 / clock_ticks() + self.adopted_cpu.total_s);
        m
    }

    /// CPU times of the orphans evalctl reaped for this run (their rusage).
    pub fn adopted_cpu(&self) -> CpuTimes {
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
                        self.adopted_cpu = self.adopted_cpu + rusage_times(&usage);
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
