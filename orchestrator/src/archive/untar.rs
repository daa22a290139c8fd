//! Tar members (plain or gzip-compressed tar) written into the checked tree.

use std::ffi::OsStr;
use std::io::Read;
use std::os::unix::ffi::OsStrExt;
use std::path::{Path, PathBuf};

use super::error::{io_err, ArchiveError};
use super::tree::{clean_path, selected, Extractor};

impl Extractor {
    pub(super) fn extract_tar<R: Read>(
        &mut self,
        r: R,
        into: &Path,
        members: &[String],
    ) -> Result<(), ArchiveError> {
        let mut ar = tar::Archive::new(r);
        let entries = ar.entries().map_err(io_err(&self.root))?;
        for e in entries {
            let mut e = e.map_err(io_err(&self.root))?;
            let raw = String::from_utf8_lossy(&e.path_bytes()).into_owned();
            let kind = e.header().entry_type();
            use tar::EntryType as T;
            if matches!(
                kind,
                T::XGlobalHeader | T::XHeader | T::GNULongName | T::GNULongLink
            ) {
                continue;
            }
            let Some(rel) = clean_path(&raw)? else {
                continue;
            };
            if !selected(&rel, members) {
                continue;
            }
            self.count_entry()?;
            let rel = into.join(rel);
            match kind {
                T::Regular | T::Continuous | T::GNUSparse => {
                    let declared = e.size(); // the real size, for GNU sparse entries too
                    if self.stats.bytes.saturating_add(declared) > self.budget {
                        return Err(ArchiveError::TooLarge { limit: self.budget });
                    }
                    let mode = e.header().mode().unwrap_or(0);
                    self.write_file(&rel, &raw, &mut e, mode)?
                }
                T::Directory => self.make_dir(&rel, &raw)?,
                T::Symlink => {
                    let target = e
                        .link_name_bytes()
                        .map(|b| PathBuf::from(OsStr::from_bytes(&b)))
                        .unwrap_or_default();
                    self.make_symlink(&rel, &raw, &target)?
                }
                T::Link => {
                    let target = e
                        .link_name_bytes()
                        .map(|b| String::from_utf8_lossy(&b).into_owned())
                        .unwrap_or_default();
                    // Hard-link targets are archive paths, relative to the archive root.
                    let target = into.join(target).to_string_lossy().into_owned();
                    self.make_hardlink(&rel, &raw, &target)?
                }
                T::Char | T::Block | T::Fifo => {
                    return Err(ArchiveError::Refused {
                        entry: raw,
                        reason: "device node or fifo".into(),
                    })
                }
                _ => {
                    return Err(ArchiveError::Refused {
                        entry: raw,
                        reason: format!("unsupported entry type {kind:?}"),
                    })
                }
            }
        }
        Ok(())
    }
}
