//! Files the tests write and trees they look through: executable scripts
//! (runners, job scripts) and every path below a folder.

use std::os::unix::fs::PermissionsExt;
use std::path::{Path, PathBuf};

/// Write `text` to `path` and make it executable (mode 0755).
pub fn write_executable(path: &Path, text: &str) {
    std::fs::write(path, text).unwrap_or_else(|e| panic!("write {}: {e}", path.display()));
    std::fs::set_permissions(path, std::fs::Permissions::from_mode(0o755))
        .unwrap_or_else(|e| panic!("chmod {}: {e}", path.display()));
}

/// Every path under `p`, never following links (a link is listed, not
/// entered); a folder comes before what it holds.
pub fn walk(p: &Path) -> Vec<PathBuf> {
    let mut v = Vec::new();
    if let Ok(rd) = std::fs::read_dir(p) {
        for e in rd.flatten() {
            v.push(e.path());
            if e.file_type().map(|t| t.is_dir()).unwrap_or(false) {
                v.extend(walk(&e.path()));
            }
        }
    }
    v
}
