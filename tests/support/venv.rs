//! The Python test venv (evo, rosbags, mcap, pytest, maturin; pinned in
//! tests/support/bags-requirements.txt, made by .ci/setup.d/60-bags.sh and
//! found through `EVALCTL_BAGS_VENV`), which the bag and Python areas share.

use std::path::PathBuf;

/// The venv when it holds every program of `tools` (in `bin/`); `None` (skip)
/// outside CI when it does not, a failure under CI.
pub fn venv(tools: &[&str]) -> Option<PathBuf> {
    let v = std::env::var_os("EVALCTL_BAGS_VENV")
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            let home = std::env::var_os("HOME")
                .map(PathBuf::from)
                .unwrap_or_default();
            std::env::var_os("XDG_CACHE_HOME")
                .map(PathBuf::from)
                .unwrap_or_else(|| home.join(".cache"))
                .join("evalctl-ci/venv-bags")
        });
    if tools.iter().all(|t| v.join("bin").join(t).is_file()) {
        return Some(v);
    }
    let with = tools.join(" and ");
    assert!(
        std::env::var("CI").is_err(),
        "the test venv with {with} is missing under CI (.ci/setup.d/60-bags.sh creates it): {}",
        v.display()
    );
    eprintln!(
        "skipping: no test venv with {with} at {} (source .ci/setup.d/60-bags.sh)",
        v.display()
    );
    None
}
