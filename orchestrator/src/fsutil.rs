//! Small filesystem disciplines shared by every stage: atomic writes.
//!
//! Every file evalctl produces (run.json, metrics, lock files, reports, cache
//! entries) is written to a temporary name in the same directory, flushed, and
//! renamed into place, so a reader never sees half a file and an interrupted
//! evalctl never leaves one (the same discipline as uv's cache).

use std::io::Write;
use std::os::unix::fs::PermissionsExt;
use std::path::Path;

/// The process umask, read once (by setting and restoring it: umask has no getter).
fn current_umask() -> u32 {
    static UMASK: std::sync::OnceLock<u32> = std::sync::OnceLock::new();
    *UMASK.get_or_init(|| {
        // SAFETY: umask only swaps the process file-mode mask; it cannot fail.
        let old = unsafe { libc::umask(0o022) };
        // SAFETY: as above, restores the previous mask.
        unsafe { libc::umask(old) };
        old as u32
    })
}

/// Write `bytes` to `path` atomically (temporary file in the same directory,
/// fsync, rename). Creates the parent directory when missing.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    write_via_temporary(path, bytes, true)
}

/// Like [`write_atomic`] but without the per-file fsync: the file is complete
/// or absent for every reader (rename), but durable only after a later
/// [`sync_filesystem`]. For writing many small records at once (planning a
/// batch of 1 000 runs), where one filesystem sync replaces 1 000 fsyncs.
pub fn write_atomic_deferred(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    write_via_temporary(path, bytes, false)
}

/// Temporary name in the target's directory, optional fsync, rename.
fn write_via_temporary(path: &Path, bytes: &[u8], fsync: bool) -> std::io::Result<()> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    std::fs::create_dir_all(dir)?;
    // tempfile creates 0600 files; the results are meant to be read by others
    // (containers running as a non-root uid, report readers), so give the
    // final file the mode a plain `File::create` would have: 0666 minus umask.
    let mut tmp = tempfile::Builder::new()
        .prefix(".evalctl-tmp-")
        .permissions(std::fs::Permissions::from_mode(0o666 & !current_umask()))
        .tempfile_in(dir)?;
    tmp.write_all(bytes)?;
    if fsync {
        tmp.as_file().sync_all()?;
    }
    tmp.persist(path).map_err(|e| e.error)?;
    Ok(())
}

/// Flush every pending write of the filesystem holding `path` (syncfs(2)):
/// makes the records written by [`write_atomic_deferred`] durable at once.
pub fn sync_filesystem(path: &Path) -> std::io::Result<()> {
    let f = std::fs::File::open(path)?;
    use std::os::fd::AsRawFd;
    // SAFETY: syncfs takes an open descriptor, which `f` keeps alive.
    if unsafe { libc::syncfs(f.as_raw_fd()) } != 0 {
        return Err(std::io::Error::last_os_error());
    }
    Ok(())
}

/// Serialize `value` as pretty JSON and write it atomically.
pub fn write_json_atomic<T: serde::Serialize>(path: &Path, value: &T) -> std::io::Result<()> {
    let mut bytes = serde_json::to_vec_pretty(value).map_err(std::io::Error::other)?;
    bytes.push(b'\n');
    write_atomic(path, &bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn atomic_write_replaces_and_leaves_no_temporary() {
        let dir = tempfile::tempdir().expect("tempdir");
        let p = dir.path().join("sub/run.json");
        write_atomic(&p, b"one").expect("first write");
        write_atomic(&p, b"two").expect("second write");
        assert_eq!(std::fs::read(&p).expect("read back"), b"two");
        let names: Vec<_> = std::fs::read_dir(p.parent().expect("parent"))
            .expect("list")
            .map(|e| e.expect("entry").file_name())
            .collect();
        assert_eq!(names.len(), 1, "only the final file remains: {names:?}");
        let mode = std::fs::metadata(&p).expect("stat").permissions().mode() & 0o777;
        assert_eq!(mode, 0o666 & !current_umask(), "mode {mode:o}");
        write_atomic_deferred(&p, b"three").expect("deferred write");
        sync_filesystem(dir.path()).expect("syncfs");
        assert_eq!(std::fs::read(&p).expect("read back"), b"three");
    }
}
