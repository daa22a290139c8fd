//! Safe extraction of untrusted archives: `.tar`, `.tar.gz`/`.tgz`, `.zip`,
//! and zips inside the extracted tree (EuRoC ships `<room>.zip` holding
//! `<room>/<seq>/<seq>.zip`).
//!
//! Every archive is treated as hostile (the uv discipline):
//! - an entry with an absolute path, a `..` component or a drive prefix is
//!   refused — the whole archive fails, nothing is kept;
//! - every entry is reached by descending from a directory fd of the staging
//!   root one component at a time with `openat(O_NOFOLLOW | O_DIRECTORY)`:
//!   a component that is a link or a file (whatever an earlier member made
//!   it) refuses the entry, so nothing is ever written *through* a link, and
//!   no path is cached between entries (a later member cannot invalidate a
//!   check made for an earlier one);
//! - an entry may replace an earlier regular file, but never a folder or a
//!   link, and a link never replaces anything: what a link target resolves
//!   through cannot change after the link was checked;
//! - a symlink is created only when its target, resolved *physically* from
//!   the link's own folder — following the links the archive created before
//!   it, as the kernel will — stays inside the target; `..` after a component
//!   that does not exist yet (whose meaning a later member could choose) is
//!   refused; after extraction every link is resolved once more by the
//!   kernel (`canonicalize`) and must land inside;
//! - a hard link only to a regular file already extracted, reached without
//!   links; device nodes and fifos are refused; permissions from the archive
//!   are ignored (files 0644, no setuid);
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
use std::ffi::{OsStr, OsString};
use std::fs::File;
use std::io::{BufReader, Read, Seek};
use std::os::fd::{AsFd, OwnedFd};
use std::os::unix::ffi::OsStrExt;
use std::path::{Component, Path, PathBuf};

use nix::errno::Errno;
use nix::fcntl::{AtFlags, OFlag};
use nix::sys::stat::Mode;
use nix::unistd::UnlinkatFlags;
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

/// The format of `f` (named `path`) from its first bytes, then its name; `f` is rewound.
fn detect(f: &mut File, path: &Path) -> Result<Format, ArchiveError> {
    let mut head = [0u8; 512];
    let mut n = 0;
    while n < head.len() {
        let k = f.read(&mut head[n..]).map_err(io_err(path))?;
        if k == 0 {
            break;
        }
        n += k;
    }
    f.rewind().map_err(io_err(path))?;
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
    let root = tmp.path().to_path_buf();
    let root_fd = nix::fcntl::open(
        &root,
        OFlag::O_RDONLY | OFlag::O_DIRECTORY | OFlag::O_NOFOLLOW | OFlag::O_CLOEXEC,
        Mode::empty(),
    )
    .map_err(|e| io_err(&root)(e.into()))?;
    let mut file = File::open(archive).map_err(io_err(archive))?;
    let size = file.metadata().map_err(io_err(archive))?.len();
    let mut x = Extractor {
        root,
        root_fd,
        limits: *limits,
        budget: budget(limits, size),
        stats: Stats::default(),
        written: Vec::new(),
        executable_bits: options.executable_bits,
        files: HashSet::new(),
        links: Vec::new(),
    };
    x.extract_any(&mut file, archive, Path::new(""), members)?;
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
        let mut inner = x.open_extracted(&rel)?;
        let inner_size = inner.metadata().map_err(io_err(&abs))?.len();
        x.budget = x
            .budget
            .max(x.stats.bytes + budget(limits, inner_size))
            .min(limits.max_total_bytes);
        let into = rel.parent().map(Path::to_path_buf).unwrap_or_default();
        x.extract_any(&mut inner, &abs, &into, &[])?;
        drop(inner);
        x.remove_extracted(&rel)?;
    }
    x.recheck_links()?;
    let stats = x.stats;
    drop(x);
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

/// Links followed while checking one symlink target (the kernel's `MAXSYMLINKS`).
const MAX_LINK_HOPS: u32 = 40;

struct Extractor {
    /// The staging root (for messages; every access goes through `root_fd`).
    root: PathBuf,
    root_fd: OwnedFd,
    limits: Limits,
    budget: u64,
    stats: Stats,
    /// Files written, relative to `root`, in order (nested zips are found here).
    written: Vec<PathBuf>,
    /// Keep executable bits ([`ExtractOptions::executable_bits`]).
    executable_bits: bool,
    /// The same, for hard-link checks.
    files: HashSet<PathBuf>,
    /// Symlinks created, relative to `root`.
    links: Vec<PathBuf>,
}

/// What an entry's name holds now, never following a link.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Existing {
    Nothing,
    Dir,
    File,
    Link,
    Other,
}

/// Where a symlink target leads, as far as the tree can tell when it is checked.
struct Resolved {
    /// Physical path from the root (no links in it), then `tail` names not there yet.
    path: Vec<OsString>,
    /// Set once a component did not exist or was not a folder: the rest is names only.
    tail: bool,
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

fn dir_flags() -> OFlag {
    OFlag::O_RDONLY | OFlag::O_DIRECTORY | OFlag::O_NOFOLLOW | OFlag::O_CLOEXEC
}

fn show(parts: &[OsString]) -> String {
    let p: PathBuf = parts.iter().collect();
    p.display().to_string()
}

impl Extractor {
    fn refuse(entry: &str, reason: String) -> ArchiveError {
        ArchiveError::Refused {
            entry: entry.to_string(),
            reason,
        }
    }

    fn nix_err(&self, rel: &Path) -> impl FnOnce(Errno) -> ArchiveError + '_ {
        let path = self.root.join(rel);
        move |e| ArchiveError::Io {
            path,
            source: e.into(),
        }
    }

    /// Open the folder `parts` (relative to the root) by descending one component at a
    /// time, never following a link; missing folders are created when `create`.
    /// `Ok(None)`: a component is missing (and `create` is off).
    fn open_dir(
        &self,
        parts: &[&OsStr],
        create: bool,
        entry: &str,
    ) -> Result<Option<OwnedFd>, ArchiveError> {
        let mut fd = self.root_fd.try_clone().map_err(io_err(&self.root))?;
        for (i, name) in parts.iter().enumerate() {
            let here = || parts[..=i].iter().collect::<PathBuf>();
            let next = match nix::fcntl::openat(fd.as_fd(), *name, dir_flags(), Mode::empty()) {
                Ok(f) => f,
                Err(Errno::ENOENT) if create => {
                    match nix::sys::stat::mkdirat(
                        fd.as_fd(),
                        *name,
                        Mode::from_bits_truncate(0o755),
                    ) {
                        Ok(()) | Err(Errno::EEXIST) => {}
                        Err(e) => return Err(self.nix_err(&here())(e)),
                    }
                    nix::fcntl::openat(fd.as_fd(), *name, dir_flags(), Mode::empty())
                        .map_err(|e| self.not_a_folder(e, &here(), entry))?
                }
                Err(Errno::ENOENT) => return Ok(None),
                Err(e) => return Err(self.not_a_folder(e, &here(), entry)),
            };
            fd = next;
        }
        Ok(Some(fd))
    }

    fn not_a_folder(&self, e: Errno, rel: &Path, entry: &str) -> ArchiveError {
        match e {
            Errno::ELOOP | Errno::ENOTDIR => Self::refuse(
                entry,
                format!("`{}` is a link or file, not a folder", rel.display()),
            ),
            e => self.nix_err(rel)(e),
        }
    }

    /// The folder holding `rel` (created as needed) and `rel`'s last name.
    fn parent_of<'a>(
        &self,
        rel: &'a Path,
        create: bool,
        entry: &str,
    ) -> Result<Option<(OwnedFd, &'a OsStr)>, ArchiveError> {
        let parts: Vec<&OsStr> = rel.iter().collect();
        let Some((name, dirs)) = parts.split_last() else {
            return Err(Self::refuse(entry, "empty path".into()));
        };
        Ok(self.open_dir(dirs, create, entry)?.map(|fd| (fd, *name)))
    }

    fn existing(&self, dir: &OwnedFd, name: &OsStr, rel: &Path) -> Result<Existing, ArchiveError> {
        match nix::sys::stat::fstatat(dir.as_fd(), name, AtFlags::AT_SYMLINK_NOFOLLOW) {
            Ok(st) => Ok(match st.st_mode & libc::S_IFMT {
                libc::S_IFDIR => Existing::Dir,
                libc::S_IFREG => Existing::File,
                libc::S_IFLNK => Existing::Link,
                _ => Existing::Other,
            }),
            Err(Errno::ENOENT) => Ok(Existing::Nothing),
            Err(e) => Err(self.nix_err(rel)(e)),
        }
    }

    /// Make room for a new file or hard link at `name`: only an earlier regular file
    /// may be replaced; a folder or a link may not.
    fn make_room(
        &self,
        dir: &OwnedFd,
        name: &OsStr,
        rel: &Path,
        entry: &str,
    ) -> Result<(), ArchiveError> {
        match self.existing(dir, name, rel)? {
            Existing::Nothing => Ok(()),
            Existing::File => nix::unistd::unlinkat(dir.as_fd(), name, UnlinkatFlags::NoRemoveDir)
                .map_err(self.nix_err(rel)),
            Existing::Dir => Err(Self::refuse(
                entry,
                format!("it would replace the folder `{}`", rel.display()),
            )),
            Existing::Link | Existing::Other => Err(Self::refuse(
                entry,
                format!("it would replace the link `{}`", rel.display()),
            )),
        }
    }

    fn extract_any(
        &mut self,
        file: &mut File,
        archive: &Path,
        into: &Path,
        members: &[String],
    ) -> Result<(), ArchiveError> {
        match detect(file, archive)? {
            Format::Tar => self.extract_tar(BufReader::with_capacity(1 << 20, file), into, members),
            Format::TarGz => {
                let gz = flate2::read::MultiGzDecoder::new(BufReader::with_capacity(1 << 20, file));
                self.extract_tar(gz, into, members)
            }
            Format::Zip => self.extract_zip(file, archive, into, members),
            Format::Plain => {
                let name = archive
                    .file_name()
                    .map(|n| n.to_string_lossy().into_owned())
                    .unwrap_or_else(|| "file".into());
                let Some(rel) = clean_path(&name)? else {
                    return Ok(());
                };
                self.count_entry()?;
                self.write_file(&into.join(rel), &name, file, 0)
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

    fn make_dir(&mut self, rel: &Path, entry: &str) -> Result<(), ArchiveError> {
        let parts: Vec<&OsStr> = rel.iter().collect();
        self.open_dir(&parts, true, entry)?;
        Ok(())
    }

    fn write_file(
        &mut self,
        rel: &Path,
        entry: &str,
        r: &mut dyn Read,
        mode: u32,
    ) -> Result<(), ArchiveError> {
        let Some((dir, name)) = self.parent_of(rel, true, entry)? else {
            unreachable!("parent_of creates folders")
        };
        self.make_room(&dir, name, rel, entry)?;
        let abs = self.root.join(rel);
        let fd = nix::fcntl::openat(
            dir.as_fd(),
            name,
            OFlag::O_WRONLY | OFlag::O_CREAT | OFlag::O_EXCL | OFlag::O_NOFOLLOW | OFlag::O_CLOEXEC,
            Mode::from_bits_truncate(0o644),
        )
        .map_err(self.nix_err(rel))?;
        let mut f = File::from(fd);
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
        self.files.insert(rel.to_path_buf());
        Ok(())
    }

    /// Resolve `target`, a link's contents, from the folder `from` the way the kernel
    /// will — following the links already in the tree — and refuse it if it leaves
    /// the root or depends on a name a later member could still define.
    fn resolve(
        &self,
        from: Vec<OsString>,
        target: &Path,
        hops: &mut u32,
        entry: &str,
    ) -> Result<Resolved, ArchiveError> {
        let t = target.display();
        if target.as_os_str().is_empty() {
            return Err(Self::refuse(entry, "symlink with an empty target".into()));
        }
        let mut cur = Resolved {
            path: from,
            tail: false,
        };
        for c in target.components() {
            match c {
                Component::CurDir => {}
                Component::RootDir | Component::Prefix(_) => {
                    return Err(Self::refuse(
                        entry,
                        format!("symlink to `{t}` points outside the target (absolute)"),
                    ))
                }
                Component::ParentDir => {
                    if cur.tail {
                        return Err(Self::refuse(
                            entry,
                            format!(
                                "symlink to `{t}`: `..` after `{}`, which is not a folder of the \
                                 archive (yet)",
                                show(&cur.path)
                            ),
                        ));
                    }
                    if cur.path.pop().is_none() {
                        return Err(Self::refuse(
                            entry,
                            format!(
                                "symlink to `{t}` points outside the target once the archive's \
                                 own links are followed"
                            ),
                        ));
                    }
                }
                Component::Normal(name) => {
                    if cur.tail {
                        cur.path.push(name.to_os_string());
                        continue;
                    }
                    let parts: Vec<&OsStr> = cur.path.iter().map(OsString::as_os_str).collect();
                    let here: PathBuf = parts.iter().chain([&name]).collect();
                    let dir = self.open_dir(&parts, false, entry)?;
                    let kind = match &dir {
                        Some(d) => self.existing(d, name, &here)?,
                        None => Existing::Nothing,
                    };
                    match (kind, dir) {
                        (Existing::Dir, _) => cur.path.push(name.to_os_string()),
                        (Existing::Link, Some(d)) => {
                            *hops += 1;
                            if *hops > MAX_LINK_HOPS {
                                return Err(Self::refuse(
                                    entry,
                                    format!("symlink to `{t}`: too many levels of links"),
                                ));
                            }
                            let next = nix::fcntl::readlinkat(d.as_fd(), name)
                                .map_err(self.nix_err(&here))?;
                            let r = self.resolve(
                                std::mem::take(&mut cur.path),
                                Path::new(&next),
                                hops,
                                entry,
                            )?;
                            cur = r;
                        }
                        _ => {
                            cur.tail = true;
                            cur.path.push(name.to_os_string());
                        }
                    }
                }
            }
        }
        Ok(cur)
    }

    fn make_symlink(&mut self, rel: &Path, entry: &str, target: &Path) -> Result<(), ArchiveError> {
        let Some((dir, name)) = self.parent_of(rel, true, entry)? else {
            unreachable!("parent_of creates folders")
        };
        let from: Vec<OsString> = rel
            .parent()
            .unwrap_or(Path::new(""))
            .iter()
            .map(OsStr::to_os_string)
            .collect();
        let mut hops = 0;
        self.resolve(from, target, &mut hops, entry)?;
        match self.existing(&dir, name, rel)? {
            Existing::Nothing => {}
            _ => {
                return Err(Self::refuse(
                    entry,
                    format!(
                        "`{}` exists already; a link may not replace it",
                        rel.display()
                    ),
                ))
            }
        }
        nix::unistd::symlinkat(target, dir.as_fd(), name).map_err(self.nix_err(rel))?;
        self.links.push(rel.to_path_buf());
        Ok(())
    }

    fn make_hardlink(
        &mut self,
        rel: &Path,
        entry: &str,
        target_raw: &str,
    ) -> Result<(), ArchiveError> {
        let outside = || {
            Self::refuse(
                entry,
                format!("hard link to `{target_raw}` points outside the target"),
            )
        };
        let target = match clean_path(target_raw) {
            Ok(Some(t)) => t,
            _ => return Err(outside()),
        };
        let not_extracted = || {
            Self::refuse(
                entry,
                format!("hard link to `{target_raw}`, which is not a file extracted before it"),
            )
        };
        // The source must be a regular file we extracted, reached without links.
        if !self.files.contains(&target) {
            return Err(not_extracted());
        }
        let Some((src_dir, src_name)) = self.parent_of(&target, false, entry)? else {
            return Err(not_extracted());
        };
        if self.existing(&src_dir, src_name, &target)? != Existing::File {
            return Err(not_extracted());
        }
        let Some((dir, name)) = self.parent_of(rel, true, entry)? else {
            unreachable!("parent_of creates folders")
        };
        if rel == target.as_path() {
            return Err(Self::refuse(entry, "hard link to itself".into()));
        }
        self.make_room(&dir, name, rel, entry)?;
        nix::unistd::linkat(
            src_dir.as_fd(),
            src_name,
            dir.as_fd(),
            name,
            AtFlags::empty(),
        )
        .map_err(self.nix_err(rel))?;
        self.written.push(rel.to_path_buf());
        self.files.insert(rel.to_path_buf());
        Ok(())
    }

    /// An extracted regular file, opened without following links.
    fn open_extracted(&self, rel: &Path) -> Result<File, ArchiveError> {
        let entry = rel.to_string_lossy();
        let missing = || Self::refuse(&entry, "extracted file vanished".into());
        let Some((dir, name)) = self.parent_of(rel, false, &entry)? else {
            return Err(missing());
        };
        let fd = nix::fcntl::openat(
            dir.as_fd(),
            name,
            OFlag::O_RDONLY | OFlag::O_NOFOLLOW | OFlag::O_CLOEXEC,
            Mode::empty(),
        )
        .map_err(|e| match e {
            Errno::ENOENT => missing(),
            Errno::ELOOP => Self::refuse(&entry, "replaced by a link".into()),
            e => self.nix_err(rel)(e),
        })?;
        Ok(File::from(fd))
    }

    fn remove_extracted(&mut self, rel: &Path) -> Result<(), ArchiveError> {
        let entry = rel.to_string_lossy();
        if let Some((dir, name)) = self.parent_of(rel, false, &entry)? {
            match nix::unistd::unlinkat(dir.as_fd(), name, UnlinkatFlags::NoRemoveDir) {
                Ok(()) | Err(Errno::ENOENT) => {}
                Err(e) => return Err(self.nix_err(rel)(e)),
            }
        }
        self.files.remove(rel);
        Ok(())
    }

    /// A second, independent check: the kernel resolves every link created and each
    /// must land inside the root (or nowhere: a dangling link cannot reach outside).
    fn recheck_links(&self) -> Result<(), ArchiveError> {
        if self.links.is_empty() {
            return Ok(());
        }
        let root = std::fs::canonicalize(&self.root).map_err(io_err(&self.root))?;
        for l in &self.links {
            if let Ok(p) = std::fs::canonicalize(self.root.join(l)) {
                if !p.starts_with(&root) {
                    return Err(Self::refuse(
                        &l.to_string_lossy(),
                        "symlink resolves outside the target".into(),
                    ));
                }
            }
        }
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

    fn extract_zip(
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
