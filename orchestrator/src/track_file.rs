//! Reading one track the way every analysis command does (`ape`, `rpe`,
//! `kitti`, `metrics`, `register`, `plot`, `convert`): a text track or a topic
//! of a recording (`posetools::io`), or KITTI poses with their `times.txt`.
//! The readers' warnings about the file go to stderr, named by the file.

use std::path::Path;

use anyhow::bail;
use posetools::io::bag::Selection;
use posetools::io::{self, Format, Loaded};

/// Read one track: the format (`None`: detect), a KITTI times file, a
/// recording's topic; warnings go to stderr.
pub fn load(
    path: &Path,
    format: Option<Format>,
    times: Option<&Path>,
    sel: &Selection,
) -> anyhow::Result<Loaded> {
    let f = format;
    let loaded = match times {
        Some(t) => {
            if matches!(f, Some(x) if x != Format::Kitti) {
                bail!("a times file (--gt-times/--est-times) only applies to KITTI poses");
            }
            io::kitti::read_with_times(path, t)?
        }
        None => io::read_with(path, f, sel)?,
    };
    for w in &loaded.warnings {
        eprintln!("evalctl: warning: {}: {w}", path.display());
    }
    Ok(loaded)
}
