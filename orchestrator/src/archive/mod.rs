//! Safe extraction of untrusted archives: `.tar`, `.tar.gz`/`.tgz`, `.zip`,
//! and zips inside the extracted tree (EuRoC ships `<room>.zip` holding
//! `<room>/<seq>/<seq>.zip`).
//!
//! Every archive is treated as hostile (the uv discipline):
//! - an entry with an absolute path, a `..` component or a drive prefix is
//!   refused — the whole archive fails, nothing is kept;
//! - a symlink is created only when its target, resolved from the link's own
//!   folder, stays inside the target; a hard link only to an entry already
//!   extracted inside it; nothing is ever written *through* a symlink (every
//!   ancestor of an entry is checked with `lstat`);
//! - device nodes and fifos are refused; permissions from the archive are
//!   ignored (files 0644, no setuid);
//! - the bytes actually written (not the sizes the headers claim — a sparse or
//!   deflate bomb lies) are bounded by [`Limits`]: an absolute cap, and a
//!   ratio to the archive's size with a floor, as is usual for zip-bomb
//!   detection; the entry count is bounded too;
//! - extraction goes to a temporary directory beside the target which is
//!   renamed into place only on success, so a failed or interrupted
//!   extraction leaves no partial tree at the target.
//!
//! `members` restricts extraction to entries under the given path prefixes
//! (KITTI's 22 GB zip holds all sequences; a sequence needs one folder).

use std::collections::HashSet;
use std::fs::File;
use std::io::{BufReader, Read};
use std::path::{Component, Path, PathBuf};

use thiserror::Error;

/// Bounds on one extraction (nested archives included).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// Absolute cap on bytes written.
    pub max_total_bytes: u64,
    /// Cap on the number of entries (files, folders, links).
    pub max_entries: u64,
    /// Bytes written may not exceed `max_ratio` × archive size ...
    pub max_ratio: f64,
    /// ... unless they stay below this floor.
    pub ratio_floor: u64,
}

impl Default for Limits {
    fn default() -> Self {
        // Image datasets barely compress (PNG inside tar/zip: ratio ≈ 1–2); a
        // ratio of 100 rejects bombs without ever touching real data.
        Self {
            max_total_bytes: 256 << 30,
            max_entries: 5_000_000,
            max_ratio: 100.0,
            ratio_floor: 1 << 30,
        }
    }
}

/// Why an archive was refused.
#[derive(Debug, Error)]
pub enum ArchiveError {
    #[error("refused entry `{entry}`: {reason}")]
    Refused { entry: String, reason: String },
    #[error("refused: extracting would exceed {limit} bytes (decompression bomb?)")]
    TooLarge { limit: u64 },
    #[error("refused: more than {limit} entries")]
    TooManyEntries { limit: u64 },
    #[error("target {0} already exists")]
    Exists(PathBuf),
    #[error("unknown archive format (expected .tar, .tar.gz/.tgz or .zip)")]
    UnknownFormat,
    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("zip: {0}")]
    Zip(#[from] zip::result::ZipError),
}

/// What an extraction wrote.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Stats {
    pub files: u64,
    pub bytes: u64,
    pub entries: u64,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Format {
    Tar,
    TarGz,
    Zip,
    /// Not an archive (e.g. ICL-NUIM's separate `*.gt.freiburg`): copied as one file.
    Plain,
}

fn io_err(path: &Path) -> impl FnOnce(std::io::Error) -> ArchiveError + '_ {
    move |source| ArchiveError::Io {
        path: path.to_path_buf(),
        source,
    }
}

fn detect(path: &Path) -> Result<Format, ArchiveError> {
    let mut head = [0u8; 512];
    let mut f = File::open(path).map_err(io_err(path))?;
    let mut n = 0;
    while n < head.len() {
        let k = f.read(&mut head[n..]).map_err(io_err(path))?;
        if k == 0 {
            break;
        }
        n += k;
    }
    if n >= 2 && head[0] == 0x1f && head[1] == 0x8b {
        return Ok(Format::TarGz);
    }
    if n >= 4 && &head[..2] == b"PK" && (head[2..4] == [3, 4] || head[2..4] == [5, 6]) {
        return Ok(Format::Zip);
    }
    if n >= 262 && &head[257..262] == b"ustar" {
        return Ok(Format::Tar);
    }
    let name = path.to_string_lossy().to_ascii_lowercase();
    if name.ends_with(".tar") {
        return Ok(Format::Tar);
    }
    if [".tgz", ".gz", ".zip", ".bz2", ".xz", ".7z", ".rar"]
        .iter()
        .any(|e| name.ends_with(e))
    {
        return Err(ArchiveError::UnknownFormat);
    }
    Ok(Format::Plain)
}

/// Extract `archive` into `dest` (which must not exist), keeping only entries
/// under `members` (all when empty), then unpack any `.zip` among them in place.
pub fn extract(
    archive: &Path,
    dest: &Path,
    members: &[String],
    limits: &Limits,
) -> Result<Stats, ArchiveError> {
    extract_with(archive, dest, members, limits, &ExtractOptions::default())
}

/// How a tree is laid out after extraction.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ExtractOptions {
    /// Unpack `.zip` files found in the tree (datasets: EuRoC) and drop them.
    pub nested_zips: bool,
    /// Keep the executable bit of files (as 0755; never setuid): source trees
    /// hold scripts. Off for datasets (files 0644).
    pub executable_bits: bool,
}

impl Default for ExtractOptions {
    fn default() -> Self {
        ExtractOptions {
            nested_zips: true,
            executable_bits: false,
        }
    }
}

impl ExtractOptions {
    /// A source tree: every entry as archived, nested archives kept as files.
    pub const SOURCE_TREE: ExtractOptions = ExtractOptions {
        nested_zips: false,
        executable_bits: true,
    };
}

/// [`extract`] with explicit [`ExtractOptions`].
pub fn extract_with(
    archive: &Path,
    dest: &Path,
    members: &[String],
    limits: &Limits,
    options: &ExtractOptions,
) -> Result<Stats, ArchiveError> {
    if dest.exists() {
        return Err(ArchiveError::Exists(dest.to_path_buf()));
    }
    let parent = match dest.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    std::fs::create_dir_all(parent).map_err(io_err(parent))?;
    let tmp = tempfile::Builder::new()
        .prefix(".extract-")
        .tempdir_in(parent)
        .map_err(io_err(parent))?;
    let size = std::fs::metadata(archive).map_err(io_err(archive))?.len();
    let mut x = Extractor {
        root: tmp.path().to_path_buf(),
        limits: *limits,
        budget: budget(limits, size),
        stats: Stats::default(),
        dirs: HashSet::new(),
        written: Vec::new(),
        executable_bits: options.executable_bits,
    };
    x.extract_any(archive, Path::new(""), members)?;
    // Zip in zip: unpack each extracted .zip beside itself, then drop it.
    let mut i = 0;
    while options.nested_zips && i < x.written.len() {
        let rel = x.written[i].clone();
        i += 1;
        if rel
            .extension()
            .and_then(|e| e.to_str())
            .map(|e| e.eq_ignore_ascii_case("zip"))
            != Some(true)
        {
            continue;
        }
        let abs = x.root.join(&rel);
        let inner_size = std::fs::metadata(&abs).map_err(io_err(&abs))?.len();
        x.budget = x
            .budget
            .max(x.stats.bytes + budget(limits, inner_size))
            .min(limits.max_total_bytes);
        let into = rel.parent().map(Path::to_path_buf).unwrap_or_default();
        x.extract_any(&abs, &into, &[])?;
        std::fs::remove_file(&abs).map_err(io_err(&abs))?;
    }
    let stats = x.stats;
    let kept = tmp.keep();
    std::fs::rename(&kept, dest).map_err(|e| {
        let _ = std::fs::remove_dir_all(&kept);
        io_err(dest)(e)
    })?;
    Ok(stats)
}

fn budget(limits: &Limits, archive_size: u64) -> u64 {
    let by_ratio = (archive_size as f64 * limits.max_ratio) as u64;
    by_ratio.max(limits.ratio_floor).min(limits.max_total_bytes)
}

struct Extractor {
    root: PathBuf,
    limits: Limits,
    budget: u64,
    stats: Stats,
    /// Folders known to be real directories inside `root`.
    dirs: HashSet<PathBuf>,
    /// Files written, relative to `root`, in order.
    written: Vec<PathBuf>,
    /// Keep executable bits ([`ExtractOptions::executable_bits`]).
    executable_bits: bool,
}

/// Check an entry's path and return it as a clean relative path.
fn clean_path(raw: &str) -> Result<Option<PathBuf>, ArchiveError> {
    let refuse = |reason: &str| ArchiveError::Refused {
        entry: raw.to_string(),
        reason: reason.to_string(),
    };
    if raw.starts_with('/') || raw.starts_with('\\') {
        return Err(refuse("absolute path"));
    }
    if raw.contains('\0') {
        return Err(refuse("NUL in path"));
    }
    let mut out = PathBuf::new();
    for c in Path::new(raw).components() {
        match c {
            Component::Normal(s) => {
                let s = s.to_string_lossy();
                if s.contains('\\') || (s.len() >= 2 && s.as_bytes()[1] == b':') {
                    return Err(refuse("Windows path"));
                }
                out.push(c.as_os_str())
            }
            Component::CurDir => {}
            Component::ParentDir => return Err(refuse("`..` in path")),
            Component::RootDir | Component::Prefix(_) => return Err(refuse("absolute path")),
        }
    }
    Ok(if out.as_os_str().is_empty() {
        None
    } else {
        Some(out)
    })
}

/// A relative path that stays inside its folder, cleaned; `None` when it escapes.
pub fn clean_rel(raw: &str) -> Option<PathBuf> {
    clean_path(raw).ok().flatten()
}

fn selected(rel: &Path, members: &[String]) -> bool {
    if members.is_empty() {
        return true;
    }
    let s = rel.to_string_lossy();
    members.iter().any(|m| {
        let m = m.trim_end_matches('/');
        s == m || s.starts_with(&format!("{m}/")) || m.starts_with(&format!("{s}/"))
    })
}

/// Does `target` (a symlink's contents) resolved from `link_dir` stay inside the root?
fn link_stays_inside(link_dir: &Path, target: &Path) -> bool {
    if target.is_absolute() {
        return false;
    }
    let mut depth: i64 = link_dir.components().count() as i64;
    for c in target.components() {
        match c {
            Component::Normal(_) => depth += 1,
            Component::CurDir => {}
            Component::ParentDir => {
                depth -= 1;
                if depth < 0 {
                    return false;
                }
            }
            _ => return false,
        }
    }
    true
}

impl Extractor {
    fn extract_any(
        &mut self,
        archive: &Path,
        into: &Path,
        members: &[String],
    ) -> Result<(), ArchiveError> {
        match detect(archive)? {
            Format::Tar => {
                let f = File::open(archive).map_err(io_err(archive))?;
                self.extract_tar(BufReader::with_capacity(1 << 20, f), into, members)
            }
            Format::TarGz => {
                let f = File::open(archive).map_err(io_err(archive))?;
                let gz = flate2::read::MultiGzDecoder::new(BufReader::with_capacity(1 << 20, f));
                self.extract_tar(gz, into, members)
            }
            Format::Zip => self.extract_zip(archive, into, members),
            Format::Plain => {
                let name = archive
                    .file_name()
                    .map(|n| n.to_string_lossy().into_owned())
                    .unwrap_or_else(|| "file".into());
                let Some(rel) = clean_path(&name)? else {
                    return Ok(());
                };
                self.count_entry()?;
                let mut f = File::open(archive).map_err(io_err(archive))?;
                self.write_file(&into.join(rel), &name, &mut f, 0)
            }
        }
    }

    fn count_entry(&mut self) -> Result<(), ArchiveError> {
        self.stats.entries += 1;
        if self.stats.entries > self.limits.max_entries {
            return Err(ArchiveError::TooManyEntries {
                limit: self.limits.max_entries,
            });
        }
        Ok(())
    }

    /// Create the parents of `rel`, refusing to pass through anything but real directories.
    fn make_parents(&mut self, rel: &Path, entry: &str) -> Result<(), ArchiveError> {
        let mut cur = PathBuf::new();
        let comps: Vec<_> = rel.components().collect();
        for c in comps.iter().take(comps.len().saturating_sub(1)) {
            cur.push(c.as_os_str());
            if self.dirs.contains(&cur) {
                continue;
            }
            self.make_dir(&cur, entry)?;
        }
        Ok(())
    }

    fn make_dir(&mut self, rel: &Path, entry: &str) -> Result<(), ArchiveError> {
        let abs = self.root.join(rel);
        match std::fs::symlink_metadata(&abs) {
            Ok(m) if m.is_dir() => {}
            Ok(_) => {
                return Err(ArchiveError::Refused {
                    entry: entry.to_string(),
                    reason: format!("`{}` is a link or file, not a folder", rel.display()),
                })
            }
            Err(_) => std::fs::create_dir(&abs).map_err(io_err(&abs))?,
        }
        self.dirs.insert(rel.to_path_buf());
        Ok(())
    }

    /// Remove whatever is at `abs` (never following a link) so a new entry can take its place.
    fn clear(&mut self, abs: &Path) -> Result<(), ArchiveError> {
        match std::fs::symlink_metadata(abs) {
            Ok(m) if m.is_dir() => std::fs::remove_dir_all(abs).map_err(io_err(abs)),
            Ok(_) => std::fs::remove_file(abs).map_err(io_err(abs)),
            Err(_) => Ok(()),
        }
    }

    fn write_file(
        &mut self,
        rel: &Path,
        entry: &str,
        r: &mut dyn Read,
        mode: u32,
    ) -> Result<(), ArchiveError> {
        self.make_parents(rel, entry)?;
        let abs = self.root.join(rel);
        self.clear(&abs)?;
        self.dirs.remove(rel);
        let mut f = std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&abs)
            .map_err(io_err(&abs))?;
        // Copy at most the remaining budget + 1 byte: one byte over proves the bomb.
        let remaining = self.budget.saturating_sub(self.stats.bytes);
        let n = std::io::copy(&mut r.take(remaining + 1), &mut f).map_err(io_err(&abs))?;
        self.stats.bytes += n;
        if n > remaining {
            return Err(ArchiveError::TooLarge { limit: self.budget });
        }
        if self.executable_bits && mode & 0o111 != 0 {
            use std::os::unix::fs::PermissionsExt;
            f.set_permissions(std::fs::Permissions::from_mode(0o755))
                .map_err(io_err(&abs))?;
        }
        self.stats.files += 1;
        self.written.push(rel.to_path_buf());
        Ok(())
    }

    fn make_symlink(&mut self, rel: &Path, entry: &str, target: &Path) -> Result<(), ArchiveError> {
        let dir = rel.parent().unwrap_or(Path::new(""));
        if !link_stays_inside(dir, target) {
            return Err(ArchiveError::Refused {
                entry: entry.to_string(),
                reason: format!(
                    "symlink to `{}` points outside the target",
                    target.display()
                ),
            });
        }
        self.make_parents(rel, entry)?;
        let abs = self.root.join(rel);
        self.clear(&abs)?;
        std::os::unix::fs::symlink(target, &abs).map_err(io_err(&abs))
    }

    fn make_hardlink(
        &mut self,
        rel: &Path,
        entry: &str,
        target_raw: &str,
    ) -> Result<(), ArchiveError> {
        let refuse = |reason: String| ArchiveError::Refused {
            entry: entry.to_string(),
            reason,
        };
        let target = match clean_path(target_raw) {
            Ok(Some(t)) => t,
            _ => {
                return Err(refuse(format!(
                    "hard link to `{target_raw}` points outside the target"
                )))
            }
        };
        let src = self.root.join(&target);
        // The source must be a regular file we extracted, reached without links.
        let ok = self.written.contains(&target)
            && std::fs::symlink_metadata(&src)
                .map(|m| m.is_file())
                .unwrap_or(false);
        if !ok {
            return Err(refuse(format!(
                "hard link to `{target_raw}`, which is not a file extracted before it"
            )));
        }
        self.make_parents(rel, entry)?;
        let abs = self.root.join(rel);
        self.clear(&abs)?;
        std::fs::hard_link(&src, &abs).map_err(io_err(&abs))?;
        self.written.push(rel.to_path_buf());
        Ok(())
    }

    fn extract_tar<R: Read>(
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
                T::Directory => {
                    self.make_parents(&rel, &raw)?;
                    self.make_dir(&rel, &raw)?
                }
                T::Symlink => {
                    let target = e
                        .link_name()
                        .map_err(io_err(&self.root))?
                        .map(|c| c.into_owned())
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

    fn extract_zip(
        &mut self,
        archive: &Path,
        into: &Path,
        members: &[String],
    ) -> Result<(), ArchiveError> {
        let f = File::open(archive).map_err(io_err(archive))?;
        let mut z = zip::ZipArchive::new(BufReader::with_capacity(1 << 20, f))?;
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
                    let mut t = String::new();
                    (&mut e)
                        .take(4096)
                        .read_to_string(&mut t)
                        .map_err(io_err(archive))?;
                    self.make_symlink(&rel, &raw, Path::new(&t))?
                }
                0o020000 | 0o060000 | 0o010000 | 0o140000 => {
                    return Err(ArchiveError::Refused {
                        entry: raw,
                        reason: "device node, fifo or socket".into(),
                    })
                }
                _ if e.is_dir() => {
                    self.make_parents(&rel, &raw)?;
                    self.make_dir(&rel, &raw)?
                }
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clean_path_refuses_escapes() {
        assert!(clean_path("/etc/passwd").is_err());
        assert!(clean_path("a/../../b").is_err());
        assert!(clean_path("C:\\x").is_err());
        assert_eq!(clean_path("./a/b").expect("ok"), Some(PathBuf::from("a/b")));
        assert_eq!(clean_path("./").expect("ok"), None);
    }

    #[test]
    fn symlink_targets_are_resolved_from_the_link() {
        assert!(link_stays_inside(Path::new("a/b"), Path::new("../c")));
        assert!(link_stays_inside(Path::new("a"), Path::new("../c")));
        assert!(!link_stays_inside(Path::new("a"), Path::new("../../c")));
        assert!(!link_stays_inside(Path::new(""), Path::new("/etc")));
    }

    #[test]
    fn source_trees_keep_executable_bits_and_nested_archives() {
        use std::io::Write;
        use std::os::unix::fs::PermissionsExt;
        let mut zipped = Vec::new();
        {
            let mut z = zip::ZipWriter::new(std::io::Cursor::new(&mut zipped));
            z.start_file("inner.txt", zip::write::SimpleFileOptions::default())
                .unwrap();
            z.write_all(b"inner").unwrap();
            z.finish().unwrap();
        }
        let gz = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::fast());
        let mut b = tar::Builder::new(gz);
        for (name, mode, bytes) in [
            ("top/build.sh", 0o4755, b"#!/bin/sh\n".to_vec()),
            ("top/data.zip", 0o644, zipped),
        ] {
            let mut h = tar::Header::new_gnu();
            h.set_mode(mode);
            h.set_size(bytes.len() as u64);
            b.append_data(&mut h, name, bytes.as_slice()).unwrap();
        }
        let d = tempfile::tempdir().unwrap();
        let a = d.path().join("src.tar.gz");
        std::fs::write(&a, b.into_inner().unwrap().finish().unwrap()).unwrap();
        let mode = |p: &Path| std::fs::metadata(p).unwrap().permissions().mode() & 0o7777;
        let tree = d.path().join("tree");
        extract_with(
            &a,
            &tree,
            &[],
            &Limits::default(),
            &ExtractOptions::SOURCE_TREE,
        )
        .unwrap();
        assert_eq!(
            mode(&tree.join("top/build.sh")),
            0o755,
            "exec kept, setuid never"
        );
        assert!(
            tree.join("top/data.zip").is_file(),
            "a nested archive stays a file"
        );
        assert!(!tree.join("top/inner.txt").exists());
        let data = d.path().join("data");
        extract(&a, &data, &[], &Limits::default()).unwrap();
        assert_eq!(
            mode(&data.join("top/build.sh")) & 0o111,
            0,
            "datasets: no exec bits"
        );
        assert!(!data.join("top/data.zip").exists() && data.join("top/inner.txt").is_file());
    }

    #[test]
    fn members_select_prefixes_and_their_parents() {
        let m = vec!["dataset/sequences/00/".to_string()];
        assert!(selected(Path::new("dataset/sequences/00/times.txt"), &m));
        assert!(selected(Path::new("dataset/sequences"), &m));
        assert!(!selected(Path::new("dataset/sequences/01/times.txt"), &m));
        assert!(!selected(Path::new("dataset/sequences/000"), &m));
    }
}
