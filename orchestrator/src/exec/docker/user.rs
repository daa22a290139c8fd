//! Who a run's container runs as — never root: an unprivileged invoker's
//! uid:gid, else `nobody` — and the output folder's hand-over to that user
//! for the run and back to the invoker after it.

use std::path::Path;

use crate::exec::contract::ExecError;

/// `nobody:nogroup` on Debian, the user a root invoker's containers run as.
pub const NOBODY: (u32, u32) = (65534, 65534);

/// The uid:gid the container runs as, for an invoking `(uid, gid)`: the same
/// for an unprivileged invoker, [`NOBODY`] for root (see the module docs).
pub fn container_user(uid: u32, gid: u32) -> (u32, u32) {
    if uid == 0 {
        NOBODY
    } else {
        (uid, gid)
    }
}

/// Hand `dir` (not recursively) to `owner` so a container running as that
/// user can create its outputs there.
pub fn lend_dir(dir: &Path, owner: (u32, u32)) -> Result<(), ExecError> {
    std::os::unix::fs::lchown(dir, Some(owner.0), Some(owner.1)).map_err(|e| {
        ExecError::Start(format!(
            "cannot hand {} to the container user: {e}",
            dir.display()
        ))
    })
}

/// Give everything under `dir` (and `dir` itself) back to `owner`; symlinks
/// are re-owned, never followed. Errors are collected, not fatal: a file the
/// runner made unreadable must not turn a finished run into an evalctl error.
pub fn reclaim_tree(dir: &Path, owner: (u32, u32)) -> Vec<String> {
    let mut errors = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        if let Err(e) = std::os::unix::fs::lchown(&d, Some(owner.0), Some(owner.1)) {
            errors.push(format!("{}: {e}", d.display()));
        }
        let Ok(entries) = std::fs::read_dir(&d) else {
            continue;
        };
        for entry in entries.flatten() {
            let path = entry.path();
            match entry.file_type() {
                Ok(t) if t.is_dir() => stack.push(path),
                _ => {
                    if let Err(e) = std::os::unix::fs::lchown(&path, Some(owner.0), Some(owner.1)) {
                        errors.push(format!("{}: {e}", path.display()));
                    }
                }
            }
        }
    }
    errors
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn containers_run_as_the_invoking_user() {
        assert_eq!(container_user(1000, 100), (1000, 100));
        assert_eq!(container_user(0, 0), NOBODY, "never root");
    }
}
