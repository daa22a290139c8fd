//! The process table: one process as `/proc/<pid>/stat` shows it, and one
//! shared scan of every process of the machine (the subreaper way finds a
//! run's members in it; the resume logic finds a dead run's orphans by the
//! run key in their environment).

use std::collections::HashMap;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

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

/// Bytes per page (`rss` in `/proc/<pid>/stat` counts pages).
pub fn page_size() -> u64 {
    // SAFETY: sysconf has no preconditions.
    let p = unsafe { libc::sysconf(libc::_SC_PAGESIZE) };
    if p > 0 {
        p as u64
    } else {
        4096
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
}
