//! The runner's side of containment, between fork and exec: join the run's
//! cgroup and/or become a child subreaper, with async-signal-safe calls only
//! (the files are opened by evalctl before the fork).

use std::fs::File;
use std::os::fd::AsRawFd;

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
