//! Free space on the filesystem holding a directory (statvfs(3)).

use std::path::Path;

/// Bytes available to an unprivileged writer (`f_bavail · f_frsize`) on the
/// filesystem of `dir` (its nearest existing ancestor when it does not exist yet).
pub fn available_bytes(dir: &Path) -> std::io::Result<u64> {
    let mut probe = dir;
    while !probe.exists() {
        match probe.parent() {
            Some(p) if !p.as_os_str().is_empty() => probe = p,
            _ => {
                probe = Path::new(".");
                break;
            }
        }
    }
    let st = nix::sys::statvfs::statvfs(probe).map_err(std::io::Error::from)?;
    Ok((st.blocks_available() as u64).saturating_mul(st.fragment_size() as u64))
}

#[cfg(test)]
mod tests {
    #[test]
    fn reports_some_space_for_a_missing_dir() {
        let d = tempfile::tempdir().expect("tempdir");
        let n = super::available_bytes(&d.path().join("not/yet")).expect("statvfs");
        assert!(n > 0);
    }
}
