//! Process identity for stale detection, and the results-root lock.
//!
//! An [`Owner`] names a process across time: host name, pid, the process's
//! start time (field 22 of `/proc/<pid>/stat`, clock ticks since boot) and the
//! kernel boot id. A pid alone is not enough — pids are reused — but pid +
//! start time + boot id identifies one process uniquely on one host. An owner
//! on another host cannot be checked from here ([`Liveness::Unknown`]).
//!
//! [`ResultsLock`] stops two `evalctl run` processes from working on the same
//! results directory: `<results>/.evalctl.lock` holds the owner as JSON. It is
//! created atomically (complete temporary file, then `link(2)`, which fails if
//! the lock exists), and removed on drop. A lock whose owner is dead (same host,
//! pid gone or reused) is stale and taken over; a live or unknown owner is an
//! error that says who holds it.

use std::io::Write;
use std::path::{Path, PathBuf};

use chrono::{DateTime, Utc};
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Name of the lock file in the results root.
pub const LOCK_FILE: &str = ".evalctl.lock";

/// A process identity that survives pid reuse.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Owner {
    pub host: String,
    pub pid: u32,
    /// Start time of the process in clock ticks since boot (`/proc/<pid>/stat`).
    pub start_ticks: u64,
    /// `/proc/sys/kernel/random/boot_id`: a reboot makes every owner stale.
    pub boot_id: String,
    /// When the owner took the lock / the run (informational).
    pub since: DateTime<Utc>,
}

/// What can be said about an owner from this process.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Liveness {
    /// The same process is still running on this host.
    Alive,
    /// On this host, and that process is gone (or its pid was reused, or the
    /// machine rebooted).
    Dead,
    /// On another host: cannot be checked here.
    Unknown,
}

/// The host name (`/proc/sys/kernel/hostname`, else `uname`).
pub fn hostname() -> String {
    std::fs::read_to_string("/proc/sys/kernel/hostname")
        .map(|s| s.trim().to_string())
        .ok()
        .filter(|s| !s.is_empty())
        .unwrap_or_else(|| "unknown-host".to_string())
}

fn boot_id() -> String {
    std::fs::read_to_string("/proc/sys/kernel/random/boot_id")
        .map(|s| s.trim().to_string())
        .unwrap_or_default()
}

/// Start time (field 22) of a process, from `/proc/<pid>/stat`; `None` when
/// the process does not exist.
pub fn process_start_ticks(pid: u32) -> Option<u64> {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).ok()?;
    // The command name (field 2) is in parentheses and may contain spaces:
    // split after the last ')'. Fields after it start at field 3 (state).
    let rest = &stat[stat.rfind(')')? + 1..];
    rest.split_whitespace().nth(19)?.parse().ok()
}

impl Owner {
    /// The identity of this process.
    pub fn current() -> Self {
        let pid = std::process::id();
        Owner {
            host: hostname(),
            pid,
            start_ticks: process_start_ticks(pid).unwrap_or(0),
            boot_id: boot_id(),
            since: Utc::now(),
        }
    }

    /// Is this owner still running?
    pub fn liveness(&self) -> Liveness {
        if self.host != hostname() {
            return Liveness::Unknown;
        }
        if !self.boot_id.is_empty() && self.boot_id != boot_id() {
            return Liveness::Dead;
        }
        match process_start_ticks(self.pid) {
            Some(t) if t == self.start_ticks => Liveness::Alive,
            _ => Liveness::Dead,
        }
    }
}

/// Why the lock could not be taken.
#[derive(Debug, Error)]
pub enum LockError {
    #[error(
        "results directory {root} is in use by evalctl pid {pid} on {host} since {since} \
             (wait for it to finish; if you are sure it is gone, delete {lock})"
    )]
    Held {
        root: PathBuf,
        lock: PathBuf,
        pid: u32,
        host: String,
        since: DateTime<Utc>,
    },
    #[error("cannot create the lock {path}: {source}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
}

/// The held results-root lock; released (file removed) on drop.
#[derive(Debug)]
pub struct ResultsLock {
    path: PathBuf,
    owner: Owner,
}

impl ResultsLock {
    /// Take the lock of `root` (created if missing), taking over a stale one.
    pub fn acquire(root: &Path) -> Result<Self, LockError> {
        let path = root.join(LOCK_FILE);
        let io = |source| LockError::Io {
            path: path.clone(),
            source,
        };
        std::fs::create_dir_all(root).map_err(io)?;
        let owner = Owner::current();
        let mut body =
            serde_json::to_vec_pretty(&owner).map_err(|e| io(std::io::Error::other(e)))?;
        body.push(b'\n');
        // Two attempts: the second after removing a stale lock.
        for _ in 0..3 {
            let mut tmp = tempfile::Builder::new()
                .prefix(".evalctl-lock-")
                .tempfile_in(root)
                .map_err(io)?;
            tmp.write_all(&body).map_err(io)?;
            tmp.as_file().sync_all().map_err(io)?;
            match std::fs::hard_link(tmp.path(), &path) {
                Ok(()) => return Ok(ResultsLock { path, owner }),
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {}
                Err(e) => return Err(io(e)),
            }
            match read_owner(&path) {
                // Unreadable or empty: a crash while writing is impossible (we
                // link complete files), so this is foreign; treat as stale.
                None => {
                    let _ = std::fs::remove_file(&path);
                }
                Some(other) => match other.liveness() {
                    Liveness::Dead => {
                        let _ = std::fs::remove_file(&path);
                    }
                    Liveness::Alive | Liveness::Unknown => {
                        return Err(LockError::Held {
                            root: root.to_path_buf(),
                            lock: path.clone(),
                            pid: other.pid,
                            host: other.host,
                            since: other.since,
                        })
                    }
                },
            }
        }
        Err(io(std::io::Error::other("the lock keeps reappearing")))
    }

    /// The owner recorded in the lock (this process).
    pub fn owner(&self) -> &Owner {
        &self.owner
    }
}

fn read_owner(path: &Path) -> Option<Owner> {
    let bytes = std::fs::read(path).ok()?;
    serde_json::from_slice(&bytes).ok()
}

impl Drop for ResultsLock {
    fn drop(&mut self) {
        // Remove only our own lock (a stale takeover by someone else would
        // have replaced it).
        if read_owner(&self.path).as_ref() == Some(&self.owner) {
            let _ = std::fs::remove_file(&self.path);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn current_process_is_alive_and_a_dead_pid_is_not() {
        let me = Owner::current();
        assert!(me.start_ticks > 0);
        assert_eq!(me.liveness(), Liveness::Alive);
        let reused = Owner {
            start_ticks: me.start_ticks + 1,
            ..me.clone()
        };
        assert_eq!(reused.liveness(), Liveness::Dead);
        let elsewhere = Owner {
            host: "some-other-host.invalid".into(),
            ..me
        };
        assert_eq!(elsewhere.liveness(), Liveness::Unknown);
    }

    #[test]
    fn lock_excludes_and_stale_lock_is_taken_over() {
        let dir = tempfile::tempdir().expect("tempdir");
        let lock = ResultsLock::acquire(dir.path()).expect("first");
        let err = ResultsLock::acquire(dir.path()).expect_err("held");
        assert!(err.to_string().contains("in use"), "{err}");
        drop(lock);
        assert!(!dir.path().join(LOCK_FILE).exists());
        // A lock left by a dead process (pid start time that cannot match).
        let mut dead = Owner::current();
        dead.start_ticks = 1;
        crate::fsutil::write_json_atomic(&dir.path().join(LOCK_FILE), &dead).expect("write");
        let taken = ResultsLock::acquire(dir.path()).expect("stale lock taken over");
        assert_eq!(taken.owner().pid, std::process::id());
    }
}
