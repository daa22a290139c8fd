//! The staging tree an extraction writes into, and the checks every member
//! passes whatever its archive format (see the module docs of
//! [`super`]): clean relative paths, descent by directory fds without
//! following links, no replacing of folders or links, symlink targets
//! resolved through the tree's own links, hard links only to extracted
//! files, and the byte and entry bounds.

use std::collections::HashSet;
use std::ffi::{OsStr, OsString};
use std::fs::File;
use std::io::Read;
use std::os::fd::{AsFd, OwnedFd};
use std::path::{Component, Path, PathBuf};

use nix::errno::Errno;
use nix::fcntl::{AtFlags, OFlag};
use nix::sys::stat::Mode;
use nix::unistd::UnlinkatFlags;

use super::bounds::{Limits, Stats};
use super::error::{io_err, ArchiveError};

/// Links followed while checking one symlink target (the kernel's `MAXSYMLINKS`).
const MAX_LINK_HOPS: u32 = 40;

pub(super) struct Extractor {
    /// The staging root (for messages; every access goes through `root_fd`).
    pub(super) root: PathBuf,
    pub(super) root_fd: OwnedFd,
    pub(super) limits: Limits,
    pub(super) budget: u64,
    pub(super) stats: Stats,
    /// Files written, relative to `root`, in order (nested zips are found here).
    pub(super) written: Vec<PathBuf>,
    /// Keep executable bits ([`ExtractOptions::executable_bits`]).
    pub(super) executable_bits: bool,
    /// The same, for hard-link checks.
    pub(super) files: HashSet<PathBuf>,
    /// Symlinks created, relative to `root`.
    pub(super) links: Vec<PathBuf>,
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
pub(super) fn clean_path(raw: &str) -> Result<Option<PathBuf>, ArchiveError> {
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

pub(super) fn selected(rel: &Path, members: &[String]) -> bool {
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
    pub(super) fn refuse(entry: &str, reason: String) -> ArchiveError {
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

    pub(super) fn count_entry(&mut self) -> Result<(), ArchiveError> {
        self.stats.entries += 1;
        if self.stats.entries > self.limits.max_entries {
            return Err(ArchiveError::TooManyEntries {
                limit: self.limits.max_entries,
            });
        }
        Ok(())
    }

    pub(super) fn make_dir(&mut self, rel: &Path, entry: &str) -> Result<(), ArchiveError> {
        let parts: Vec<&OsStr> = rel.iter().collect();
        self.open_dir(&parts, true, entry)?;
        Ok(())
    }

    pub(super) fn write_file(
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

    pub(super) fn make_symlink(
        &mut self,
        rel: &Path,
        entry: &str,
        target: &Path,
    ) -> Result<(), ArchiveError> {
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

    pub(super) fn make_hardlink(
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
    pub(super) fn open_extracted(&self, rel: &Path) -> Result<File, ArchiveError> {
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

    pub(super) fn remove_extracted(&mut self, rel: &Path) -> Result<(), ArchiveError> {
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
    pub(super) fn recheck_links(&self) -> Result<(), ArchiveError> {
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
    fn members_select_prefixes_and_their_parents() {
        let m = vec!["dataset/sequences/00/".to_string()];
        assert!(selected(Path::new("dataset/sequences/00/times.txt"), &m));
        assert!(selected(Path::new("dataset/sequences"), &m));
        assert!(!selected(Path::new("dataset/sequences/01/times.txt"), &m));
        assert!(!selected(Path::new("dataset/sequences/000"), &m));
    }
}
