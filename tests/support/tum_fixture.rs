//! The real TUM fixture `../shared/data/tum_fr1_xyz_first150` as tests use it:
//! where it is, and packed as the TUM server's `.tgz` (shared by the real-data
//! tests of several areas).

#![allow(dead_code)]

use std::path::{Path, PathBuf};

use super::shared;

/// The first 150 real frames of TUM fr1/xyz in the dataset's native layout.
pub fn first150() -> PathBuf {
    shared::data_file("tum_fr1_xyz_first150")
        .canonicalize()
        .expect("the tum_fr1_xyz_first150 fixture in ../shared/data (or $EVALCTL_SHARED_DATA)")
}

/// The native files of the fixture, packed under `top/` as the TUM server's
/// `.tgz` holds them (the fixture's own README.md and SHA256SUMS left out).
pub fn pack_tum_tgz(fixture: &Path, top: &str) -> (Vec<u8>, usize) {
    let gz = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::fast());
    let mut t = tar::Builder::new(gz);
    t.follow_symlinks(false);
    let mut files = 0;
    for name in [
        "rgb.txt",
        "depth.txt",
        "groundtruth.txt",
        "accelerometer.txt",
    ] {
        t.append_path_with_name(fixture.join(name), format!("{top}/{name}"))
            .unwrap_or_else(|e| panic!("pack {name}: {e}"));
        files += 1;
    }
    for dir in ["rgb", "depth"] {
        let mut names: Vec<_> = std::fs::read_dir(fixture.join(dir))
            .unwrap_or_else(|e| panic!("{dir}/: {e}"))
            .map(|e| e.expect("entry").file_name())
            .collect();
        names.sort();
        for n in names {
            let n = n.to_string_lossy();
            t.append_path_with_name(fixture.join(dir).join(&*n), format!("{top}/{dir}/{n}"))
                .unwrap_or_else(|e| panic!("pack {dir}/{n}: {e}"));
            files += 1;
        }
    }
    (t.into_inner().expect("tar").finish().expect("gzip"), files)
}

/// Lines of a TUM list file that are not comments.
pub fn data_lines(path: &Path) -> usize {
    std::fs::read_to_string(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .lines()
        .filter(|l| !l.trim().is_empty() && !l.trim_start().starts_with('#'))
        .count()
}
