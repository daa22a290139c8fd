//! The default manifests, runners and Dockerfiles, compiled into the binary.
//!
//! `evalctl demo` needs `algorithms.yaml`, `datasets.yaml`, the runners they
//! name and (for images) `dockerfiles/`. In a checkout they are in the working
//! directory; anywhere else evalctl uses its own copy: the files of the tree it
//! was built from, embedded at compile time and extracted on first use into
//! `<cache>/builtin/<hash of the embedded tree>/` ([`crate::cache::cache_root`]).
//! Nothing is ever read from or written to the source tree at run time: a
//! binary from `cargo install` has none, and a clone's belongs to another
//! project.
//!
//! - The extraction is atomic: the tree is written into a temporary sibling
//!   (`.<hash>.<random>`), synced (syncfs) and renamed into place, so a second evalctl running
//!   at the same time sees either no folder or a complete one, and a folder
//!   left half-written by a killed evalctl is never taken for the tree. An
//!   existing folder of that hash is reused as it is.
//! - `include_dir` keeps no file modes: every file that starts with `#!` (the
//!   runners' `run`, scripts) is extracted executable (0755), the rest 0644.
//! - Python's `__pycache__/` folders and `*.pyc` files of the source tree are
//!   neither hashed nor extracted (include_dir cannot filter what it embeds).
//!
//! Results and data never go here: they default to the working directory
//! ([`Repo`] only says where the manifests are).

use std::io::Write;
use std::os::unix::fs::OpenOptionsExt;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;
use std::time::{Duration, SystemTime};

use anyhow::Context;
use include_dir::{include_dir, Dir};
use sha2::{Digest, Sha256};

static RUNNERS: Dir<'static> = include_dir!("$CARGO_MANIFEST_DIR/../runners");
static DOCKERFILES: Dir<'static> = include_dir!("$CARGO_MANIFEST_DIR/../dockerfiles");
static ALGORITHMS_YAML: &[u8] = include_bytes!("../../algorithms.yaml");
static DATASETS_YAML: &[u8] = include_bytes!("../../datasets.yaml");

/// A temporary extraction folder older than this is a dead evalctl's and removed.
const STALE: Duration = Duration::from_secs(3600);

/// One embedded file: its path relative to the tree's root and its bytes.
#[derive(Debug, Clone, Copy)]
pub struct Entry {
    pub path: &'static Path,
    /// The top folder (`runners`, `dockerfiles`) or `""` for the manifests.
    pub top: &'static str,
    pub contents: &'static [u8],
}

impl Entry {
    /// The path inside the extracted tree.
    pub fn rel(&self) -> PathBuf {
        Path::new(self.top).join(self.path)
    }

    /// Whether it is extracted executable: a script (starts with `#!`).
    pub fn executable(&self) -> bool {
        self.contents.starts_with(b"#!")
    }
}

fn skipped(path: &Path) -> bool {
    path.components().any(|c| c.as_os_str() == "__pycache__")
        || path.extension().is_some_and(|e| e == "pyc")
}

fn walk(dir: &'static Dir<'static>, top: &'static str, out: &mut Vec<Entry>) {
    for f in dir.files() {
        if !skipped(f.path()) {
            out.push(Entry {
                path: f.path(),
                top,
                contents: f.contents(),
            });
        }
    }
    for d in dir.dirs() {
        if !skipped(d.path()) {
            walk(d, top, out);
        }
    }
}

/// Every embedded file, sorted by path.
pub fn entries() -> &'static [Entry] {
    static ENTRIES: OnceLock<Vec<Entry>> = OnceLock::new();
    ENTRIES.get_or_init(|| {
        let mut v = vec![
            Entry {
                path: Path::new("algorithms.yaml"),
                top: "",
                contents: ALGORITHMS_YAML,
            },
            Entry {
                path: Path::new("datasets.yaml"),
                top: "",
                contents: DATASETS_YAML,
            },
        ];
        walk(&RUNNERS, "runners", &mut v);
        walk(&DOCKERFILES, "dockerfiles", &mut v);
        v.sort_by_key(|e| e.rel());
        v
    })
}

/// The first 16 hex digits of the SHA-256 of the embedded tree (every path,
/// size, mode and content): the name of its folder under `<cache>/builtin/`.
pub fn tree_hash() -> &'static str {
    static HASH: OnceLock<String> = OnceLock::new();
    HASH.get_or_init(|| {
        let mut h = Sha256::new();
        for e in entries() {
            h.update(e.rel().as_os_str().as_encoded_bytes());
            h.update([0, u8::from(e.executable())]);
            h.update((e.contents.len() as u64).to_le_bytes());
            h.update(e.contents);
        }
        hex::encode(h.finalize())[..16].to_string()
    })
}

/// Where [`extract`] puts the tree under the cache root `cache`.
pub fn extracted_dir(cache: &Path) -> PathBuf {
    cache.join("builtin").join(tree_hash())
}

/// The embedded tree, extracted under the cache root `cache` (once: an
/// existing folder is reused). Returns its folder.
pub fn extract(cache: &Path) -> anyhow::Result<PathBuf> {
    let dest = extracted_dir(cache);
    if dest.is_dir() {
        return Ok(dest);
    }
    let parent = dest.parent().unwrap_or(cache);
    std::fs::create_dir_all(parent).with_context(|| format!("creating {}", parent.display()))?;
    remove_stale_temporaries(parent);
    let tmp = tempfile::Builder::new()
        .prefix(&format!(".{}.", tree_hash()))
        .tempdir_in(parent)
        .with_context(|| format!("creating a temporary folder in {}", parent.display()))?;
    write_tree(tmp.path()).with_context(|| {
        format!(
            "extracting evalctl's built-in files into {}",
            tmp.path().display()
        )
    })?;
    // Durable before it is renamed into place: a crash must not leave the
    // final name on empty files.
    crate::fsutil::sync_filesystem(tmp.path())
        .with_context(|| format!("syncing {}", tmp.path().display()))?;
    match std::fs::rename(tmp.path(), &dest) {
        // Renamed: nothing left for the guard to remove.
        Ok(()) => drop(tmp.keep()),
        // Another evalctl renamed its complete copy first; ours is dropped.
        Err(_) if dest.is_dir() => {}
        Err(e) => {
            return Err(anyhow::Error::new(e).context(format!(
                "moving {} to {}",
                tmp.path().display(),
                dest.display()
            )))
        }
    }
    Ok(dest)
}

fn write_tree(root: &Path) -> std::io::Result<()> {
    use std::os::unix::fs::PermissionsExt;
    // The temporary folder is 0700; the tree is readable like any checkout.
    std::fs::set_permissions(root, std::fs::Permissions::from_mode(0o755))?;
    for e in entries() {
        let path = root.join(e.rel());
        if let Some(d) = path.parent() {
            std::fs::create_dir_all(d)?;
        }
        let mode = if e.executable() { 0o755 } else { 0o644 };
        let mut f = std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .mode(mode)
            .open(&path)?;
        f.write_all(e.contents)?;
        // The umask may have taken bits away.
        f.set_permissions(std::fs::Permissions::from_mode(mode))?;
    }
    Ok(())
}

/// Temporary folders of evalctls that died while extracting (best effort).
fn remove_stale_temporaries(parent: &Path) {
    let Ok(rd) = std::fs::read_dir(parent) else {
        return;
    };
    let now = SystemTime::now();
    for e in rd.flatten() {
        let name = e.file_name();
        if !name.to_string_lossy().starts_with('.') {
            continue;
        }
        let old = e
            .metadata()
            .and_then(|m| m.modified())
            .is_ok_and(|t| now.duration_since(t).unwrap_or_default() > STALE);
        if old {
            let _ = std::fs::remove_dir_all(e.path());
        }
    }
}

/// Where a command's manifests, runners and Dockerfiles come from.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Repo {
    /// The working directory holds `algorithms.yaml` and `datasets.yaml`.
    WorkingDir(PathBuf),
    /// evalctl's embedded copy, extracted to this folder.
    Builtin(PathBuf),
}

impl Repo {
    /// The folder holding `algorithms.yaml`, `datasets.yaml`, `runners/`, `dockerfiles/`.
    pub fn root(&self) -> &Path {
        match self {
            Repo::WorkingDir(p) | Repo::Builtin(p) => p,
        }
    }

    /// For people: "the working directory /x" or "built into evalctl 0.1.0 (extracted to …)".
    pub fn describe(&self) -> String {
        match self {
            Repo::WorkingDir(p) => format!("the working directory {}", p.display()),
            Repo::Builtin(p) => format!(
                "built into evalctl {} (extracted to {})",
                env!("CARGO_PKG_VERSION"),
                p.display()
            ),
        }
    }
}

/// The repository root for a command run in `cwd`: `cwd` when it holds both
/// manifests, else the embedded tree extracted under the cache root `cache`.
pub fn resolve(cwd: &Path, cache: &Path) -> anyhow::Result<Repo> {
    if cwd.join("algorithms.yaml").is_file() && cwd.join("datasets.yaml").is_file() {
        return Ok(Repo::WorkingDir(cwd.to_path_buf()));
    }
    Ok(Repo::Builtin(extract(cache)?))
}

/// [`resolve`] for this process: its working directory and evalctl's cache.
pub fn resolve_here() -> anyhow::Result<(Repo, PathBuf)> {
    let cwd = std::env::current_dir().context("the working directory")?;
    Ok((resolve(&cwd, &crate::cache::cache_root())?, cwd))
}

/// The algorithm manifest a command reads: `manifest` as given, except the
/// default (`algorithms.yaml`, the bare name) where the working directory has
/// none — then the built-in one, said on stderr. `cwd` and `cache` as in
/// [`resolve`].
pub fn algorithms_manifest_in(
    manifest: &Path,
    cwd: &Path,
    cache: &Path,
) -> anyhow::Result<PathBuf> {
    manifest_in(manifest, "algorithms.yaml", cwd, cache)
}

/// [`algorithms_manifest_in`] for any of the two manifests (`default` is its
/// bare file name).
pub fn manifest_in(
    manifest: &Path,
    default: &str,
    cwd: &Path,
    cache: &Path,
) -> anyhow::Result<PathBuf> {
    if manifest != Path::new(default) || cwd.join(manifest).is_file() {
        return Ok(manifest.to_path_buf());
    }
    let repo = Repo::Builtin(extract(cache)?);
    eprintln!("manifests: {}", repo.describe());
    Ok(repo.root().join(default))
}

/// [`algorithms_manifest_in`] for this process.
pub fn algorithms_manifest(manifest: &Path) -> anyhow::Result<PathBuf> {
    let cwd = std::env::current_dir().context("the working directory")?;
    algorithms_manifest_in(manifest, &cwd, &crate::cache::cache_root())
}

/// The dataset manifest a command reads: as [`algorithms_manifest`], for
/// `datasets.yaml`.
pub fn datasets_manifest(manifest: &Path) -> anyhow::Result<PathBuf> {
    let cwd = std::env::current_dir().context("the working directory")?;
    manifest_in(manifest, "datasets.yaml", &cwd, &crate::cache::cache_root())
}

/// The extracted tree under this process's cache root ([`extract`]).
pub fn extract_here() -> anyhow::Result<PathBuf> {
    extract(&crate::cache::cache_root())
}

#[cfg(test)]
mod tests {
    use std::os::unix::fs::PermissionsExt;

    use super::*;

    /// The repository checkout this crate was compiled from.
    fn checkout() -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
    }

    /// Every path under `dir` (sorted), or `None` when it does not exist.
    fn listing(dir: &Path) -> Option<Vec<(PathBuf, u64)>> {
        fn go(root: &Path, dir: &Path, out: &mut Vec<(PathBuf, u64)>) {
            for e in std::fs::read_dir(dir).expect("read_dir").flatten() {
                let p = e.path();
                let m = e.metadata().expect("metadata");
                out.push((p.strip_prefix(root).unwrap().to_path_buf(), m.len()));
                if m.is_dir() {
                    go(root, &p, out);
                }
            }
        }
        if !dir.exists() {
            return None;
        }
        let mut v = Vec::new();
        go(dir, dir, &mut v);
        v.sort();
        Some(v)
    }

    fn mode(p: &Path) -> u32 {
        std::fs::metadata(p).expect("metadata").permissions().mode() & 0o777
    }

    #[test]
    fn an_empty_folder_resolves_to_the_extracted_builtin_tree() {
        let before = (
            listing(&checkout().join("results")),
            listing(&checkout().join("data")),
        );
        let work = tempfile::tempdir().expect("tempdir");
        let cache = tempfile::tempdir().expect("tempdir");
        let repo = resolve(work.path(), cache.path()).expect("resolve");
        let Repo::Builtin(root) = &repo else {
            panic!("not the builtin tree: {repo:?}");
        };
        assert!(root.starts_with(cache.path().join("builtin")), "{root:?}");
        assert!(repo.describe().starts_with("built into evalctl "));
        assert!(repo.describe().contains(&root.display().to_string()));
        for f in [
            "algorithms.yaml",
            "datasets.yaml",
            "runners/orb_slam3/run",
            "runners/orb_slam3/requirements.txt",
            "runners/common/evalctl_runner.py",
            "dockerfiles/orb_slam2/Dockerfile",
        ] {
            assert!(root.join(f).is_file(), "{f} missing in {root:?}");
        }
        // The same bytes as the checkout's (this test binary was built from it).
        for f in ["algorithms.yaml", "datasets.yaml", "runners/orb_slam3/run"] {
            assert_eq!(
                std::fs::read(root.join(f)).unwrap(),
                std::fs::read(checkout().join(f)).unwrap(),
                "{f}"
            );
        }
        assert_eq!(mode(&root.join("runners/orb_slam3/run")), 0o755);
        assert_eq!(mode(&root.join("runners/orb_slam2/run")), 0o755);
        assert_eq!(mode(&root.join("dockerfiles/orb_slam2/Dockerfile")), 0o644);
        assert_eq!(mode(&root.join("algorithms.yaml")), 0o644);
        // Nothing of Python's byte code.
        let all = listing(root).expect("tree");
        assert!(
            !all.iter()
                .any(|(p, _)| skipped(p) || p.to_string_lossy().contains("__pycache__")),
            "{all:?}"
        );

        // Nothing written into the checkout.
        let after = (
            listing(&checkout().join("results")),
            listing(&checkout().join("data")),
        );
        assert_eq!(before, after);
        assert!(listing(work.path()).expect("work").is_empty());
    }

    #[test]
    fn a_folder_with_both_manifests_is_used_as_it_is() {
        let work = tempfile::tempdir().expect("tempdir");
        let cache = tempfile::tempdir().expect("tempdir");
        std::fs::write(work.path().join("algorithms.yaml"), "algorithms: {}\n").unwrap();
        // One manifest is not a repository.
        let repo = resolve(work.path(), cache.path()).expect("resolve");
        assert!(matches!(repo, Repo::Builtin(_)), "{repo:?}");
        std::fs::write(work.path().join("datasets.yaml"), "datasets: {}\n").unwrap();
        let repo = resolve(work.path(), cache.path()).expect("resolve");
        assert_eq!(repo, Repo::WorkingDir(work.path().to_path_buf()));
        assert_eq!(
            repo.describe(),
            format!("the working directory {}", work.path().display())
        );
    }

    #[test]
    fn extraction_is_reused_and_ignores_a_partial_temporary() {
        let cache = tempfile::tempdir().expect("tempdir");
        let builtin = cache.path().join("builtin");
        // What a killed evalctl leaves: a temporary sibling with part of the tree.
        let partial = builtin.join(format!(".{}.dead", tree_hash()));
        std::fs::create_dir_all(partial.join("runners")).unwrap();
        std::fs::write(partial.join("algorithms.yaml"), "algorithms:").unwrap();

        let first = extract(cache.path()).expect("extract");
        assert_eq!(first, builtin.join(tree_hash()));
        let files: Vec<PathBuf> = listing(&first)
            .unwrap()
            .into_iter()
            .map(|(p, _)| p)
            .filter(|p| first.join(p).is_file())
            .collect();
        let want: Vec<PathBuf> = entries().iter().map(Entry::rel).collect();
        assert_eq!(files, want, "the complete tree, not the partial one");
        assert_eq!(
            std::fs::read(first.join("algorithms.yaml")).unwrap(),
            ALGORITHMS_YAML
        );
        // A fresh partial temporary is left alone (another evalctl may be writing it).
        assert!(partial.is_dir());

        // A second call reuses the folder: a file planted in it survives, an
        // edited file is not rewritten.
        std::fs::write(first.join("planted"), "x").unwrap();
        std::fs::write(first.join("datasets.yaml"), "edited").unwrap();
        let second = extract(cache.path()).expect("extract again");
        assert_eq!(second, first);
        assert!(second.join("planted").is_file());
        assert_eq!(
            std::fs::read(second.join("datasets.yaml")).unwrap(),
            b"edited"
        );
        // No temporary of ours is left beside it.
        let siblings: Vec<_> = std::fs::read_dir(&builtin)
            .unwrap()
            .flatten()
            .map(|e| e.file_name())
            .collect();
        assert_eq!(siblings.len(), 2, "{siblings:?}");
    }

    #[test]
    fn concurrent_extractions_all_see_the_complete_tree() {
        let cache = tempfile::tempdir().expect("tempdir");
        let n = entries().len();
        let dirs: Vec<PathBuf> = std::thread::scope(|s| {
            let hs: Vec<_> = (0..4)
                .map(|_| s.spawn(|| extract(cache.path()).expect("extract")))
                .collect();
            hs.into_iter()
                .map(|h| {
                    let d = h.join().expect("thread");
                    // Complete the moment extract returns.
                    let files = listing(&d)
                        .unwrap()
                        .into_iter()
                        .filter(|(p, _)| d.join(p).is_file())
                        .count();
                    assert_eq!(files, n);
                    d
                })
                .collect()
        });
        assert!(dirs.windows(2).all(|w| w[0] == w[1]), "{dirs:?}");
        let names: Vec<_> = std::fs::read_dir(cache.path().join("builtin"))
            .unwrap()
            .flatten()
            .map(|e| e.file_name())
            .collect();
        assert_eq!(names, vec![std::ffi::OsString::from(tree_hash())]);
    }

    #[test]
    fn the_default_algorithm_manifest_falls_back_to_the_builtin_one() {
        let work = tempfile::tempdir().expect("tempdir");
        let cache = tempfile::tempdir().expect("tempdir");
        let default = Path::new("algorithms.yaml");
        let m = algorithms_manifest_in(default, work.path(), cache.path()).expect("builtin");
        assert_eq!(m, extracted_dir(cache.path()).join("algorithms.yaml"));
        assert!(m.is_file());
        // A manifest named by the user is never replaced.
        let other = work.path().join("mine.yaml");
        assert_eq!(
            algorithms_manifest_in(&other, work.path(), cache.path()).unwrap(),
            other
        );
        // The working directory's own wins.
        std::fs::write(work.path().join("algorithms.yaml"), "algorithms: {}\n").unwrap();
        assert_eq!(
            algorithms_manifest_in(default, work.path(), cache.path()).unwrap(),
            default
        );
    }

    #[test]
    fn byte_code_is_not_embedded_and_scripts_are_executable() {
        assert!(skipped(Path::new(
            "orb_slam3/__pycache__/x.cpython-313.pyc"
        )));
        assert!(skipped(Path::new("common/x.pyc")));
        assert!(!skipped(Path::new("orb_slam3/run")));
        assert!(entries().iter().all(|e| !skipped(&e.rel())));
        let run = entries()
            .iter()
            .find(|e| e.rel() == Path::new("runners/orb_slam3/run"))
            .expect("orb_slam3 run");
        assert!(run.executable());
        assert_eq!(tree_hash().len(), 16);
    }
}
