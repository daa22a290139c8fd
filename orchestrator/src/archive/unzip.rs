//! Zip members written into the checked tree (symlinks stored as zip entries
//! with a Unix mode; device nodes, fifos and sockets refused).

use std::ffi::OsStr;
use std::fs::File;
use std::io::{BufReader, Read};
use std::os::unix::ffi::OsStrExt;
use std::path::Path;

use super::error::{io_err, ArchiveError};
use super::tree::{clean_path, selected, Extractor};

impl Extractor {
    pub(super) fn extract_zip(
        &mut self,
        file: &mut File,
        archive: &Path,
        into: &Path,
        members: &[String],
    ) -> Result<(), ArchiveError> {
        let mut z = zip::ZipArchive::new(BufReader::with_capacity(1 << 20, file))?;
        for i in 0..z.len() {
            let mut e = z.by_index(i)?;
            let raw = e.name().to_string();
            let Some(rel) = clean_path(&raw)? else {
                continue;
            };
            if !selected(&rel, members) {
                continue;
            }
            self.count_entry()?;
            let rel = into.join(rel);
            let mode = e.unix_mode().unwrap_or(0) & 0o170000;
            match mode {
                0o120000 => {
                    let mut t = Vec::new();
                    (&mut e)
                        .take(4096)
                        .read_to_end(&mut t)
                        .map_err(io_err(archive))?;
                    if t.contains(&0) {
                        return Err(Self::refuse(&raw, "NUL in symlink target".into()));
                    }
                    self.make_symlink(&rel, &raw, Path::new(OsStr::from_bytes(&t)))?
                }
                0o020000 | 0o060000 | 0o010000 | 0o140000 => {
                    return Err(ArchiveError::Refused {
                        entry: raw,
                        reason: "device node, fifo or socket".into(),
                    })
                }
                _ if e.is_dir() => self.make_dir(&rel, &raw)?,
                _ => {
                    if self.stats.bytes.saturating_add(e.size()) > self.budget {
                        return Err(ArchiveError::TooLarge { limit: self.budget });
                    }
                    let mode = e.unix_mode().unwrap_or(0);
                    self.write_file(&rel, &raw, &mut e, mode)?
                }
            }
        }
        Ok(())
    }
}
