//! Free space (statvfs(3)): is there room for a download *and* its extraction?
//!
//! Before the first byte of a file is stored, [`check_download`] asks for the
//! rest of the download plus what extracting it will write, plus
//! [`MARGIN`] kept free for everything else. The extraction needs:
//!
//! - the manifest's `extracted_size` of the file, when given;
//! - otherwise at least the archive's own size (a ratio bound of 1: the
//!   images these datasets hold are already compressed, so their archives
//!   hardly shrink them);
//! - nothing for `--download-only`, nor (before the download) for a shared
//!   archive whose sequences take members of it.
//!
//! Once a zip is on disk, its central directory tells the exact sizes:
//! [`check_extraction`] sums them before anything is extracted (a tar.gz
//! has no index; the bound above stands for it).
//!
//! Every refusal states the parts of the need: "need 154476657 bytes in all
//! (87367793 to download + 0 to extract: … + 67108864 kept free), 136314880
//! available".

use std::path::{Path, PathBuf};

use super::error::FetchError;
use crate::manifest::datasets::Download;

/// Bytes kept free beyond what a fetch needs (64 MiB).
pub const MARGIN: u64 = 64 << 20;

/// What extracting a download will write, as known before downloading it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Extraction {
    /// Not extracted (`--download-only`).
    None,
    /// The manifest's `extracted_size`.
    Manifest(u64),
    /// Unknown: assume at least the archive's size.
    AtLeastArchive,
    /// Only members are extracted (a shared archive): unknown before the
    /// download; a zip's central directory is checked before extracting.
    Members,
}

/// The extraction estimate of `dl`, when it is extracted whole (a shared
/// archive whose sequences take members of it: [`Extraction::Members`]).
pub fn extraction_estimate(dl: &Download) -> Extraction {
    match dl.extracted_size {
        Some(n) => Extraction::Manifest(n),
        None => Extraction::AtLeastArchive,
    }
}

impl Extraction {
    /// Bytes, for an archive of `archive` bytes, and how that was found.
    fn bytes(&self, archive: u64) -> (u64, &'static str) {
        match self {
            Extraction::None => (0, "not extracted"),
            Extraction::Members => (0, "members only, checked before extracting"),
            Extraction::Manifest(n) => (*n, "the manifest's extracted_size"),
            Extraction::AtLeastArchive => (
                archive,
                "at least the archive's size, no extracted_size in the manifest",
            ),
        }
    }
}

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

/// Room in `dir` for the `remaining` bytes of a download of `total` bytes,
/// its extraction and [`MARGIN`]? (A statvfs failure is not a refusal.)
pub fn check_download(
    dir: &Path,
    remaining: u64,
    total: u64,
    extraction: &Extraction,
) -> Result<(), FetchError> {
    let Ok(available) = available_bytes(dir) else {
        return Ok(());
    };
    let (extract, how) = extraction.bytes(total);
    let need = remaining.saturating_add(extract).saturating_add(MARGIN);
    if available >= need {
        return Ok(());
    }
    Err(FetchError::NoSpace {
        dir: dir.to_path_buf(),
        need,
        available,
        detail: format!(
            "{remaining} to download + {extract} to extract ({how}) + {MARGIN} kept free"
        ),
    })
}

/// The sum of the uncompressed sizes in a zip's central directory of the
/// entries under `members` (entry-path prefixes; empty = all); `None` when
/// `archive` is no readable zip (the extractor then says why).
pub fn zip_extracted_size(archive: &Path, members: &[String]) -> Option<u64> {
    let f = std::fs::File::open(archive).ok()?;
    let mut z = zip::ZipArchive::new(std::io::BufReader::new(f)).ok()?;
    let mut total = 0u64;
    for i in 0..z.len() {
        let e = z.by_index_raw(i).ok()?;
        if members.is_empty() || members.iter().any(|m| e.name().starts_with(m.as_str())) {
            total = total.saturating_add(e.size());
        }
    }
    Some(total)
}

/// Before extracting `members` of the zip `archive` into `dir`: room for
/// what its central directory says they hold, plus [`MARGIN`]? Other
/// archives pass (their need was checked before the download).
pub fn check_extraction(archive: &Path, members: &[String], dir: &Path) -> Result<(), FetchError> {
    let Some(size) = zip_extracted_size(archive, members) else {
        return Ok(());
    };
    let Ok(available) = available_bytes(dir) else {
        return Ok(());
    };
    let need = size.saturating_add(MARGIN);
    if available >= need {
        return Ok(());
    }
    Err(FetchError::NoSpace {
        dir: PathBuf::from(dir),
        need,
        available,
        detail: format!(
            "{size} to extract {} (its central directory's sizes) + {MARGIN} kept free; \
             the download is kept",
            archive.display()
        ),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reports_some_space_for_a_missing_dir() {
        let d = tempfile::tempdir().expect("tempdir");
        let n = available_bytes(&d.path().join("not/yet")).expect("statvfs");
        assert!(n > 0);
    }

    #[test]
    fn a_refusal_states_every_part_of_the_need() {
        let d = tempfile::tempdir().expect("tempdir");
        let e = check_download(d.path(), 1 << 50, 1 << 50, &Extraction::Manifest(1 << 51))
            .expect_err("a petabyte does not fit");
        let text = e.to_string();
        let need = (1u64 << 50) + (1u64 << 51) + MARGIN;
        assert!(
            text.contains(&format!("need {need} bytes in all")),
            "{text}"
        );
        assert!(
            text.contains(&format!(
                "{} to download + {} to extract (the manifest's extracted_size) + {MARGIN} kept free",
                1u64 << 50,
                1u64 << 51
            )),
            "{text}"
        );
        assert!(check_download(d.path(), 10, 10, &Extraction::None).is_ok());
    }
}
