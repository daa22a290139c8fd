//! Build contexts: which files make an image, their content hash, and the tar
//! sent to the engine.
//!
//! The context of image `<name>` is, with the paths it has in the tar:
//!
//! | source in the repository          | path in the context tar         |
//! |-----------------------------------|---------------------------------|
//! | `dockerfiles/<name>/Dockerfile`   | `Dockerfile`, fragments expanded |
//! | `dockerfiles/<name>/<other files>`| `<other files>`                 |
//! | `runners/<runner>/…`              | `runners/<runner>/…`            |
//! | `runners/common/…`                | `runners/common/…`              |
//! | wheels named in `context.yaml`    | `wheels/<file>` (sha256-checked) |
//! | sources of `images.<name>` in algorithms.yaml | `<into>/…` (`src/<S>/…`) |
//!
//! `<runner>` is `<name>` unless `dockerfiles/<name>/context.yaml` says
//! `runner: <other>` (the built-in ORB-SLAM3 image `orb_slam3_wheel` reuses
//! `runners/orb_slam3`). Shared Dockerfile parts live in
//! `dockerfiles/fragments/`, pulled in by `# evalctl-include: <file>` lines
//! ([`super::include`]) — the thesis's docker toolkit concatenated fragments
//! the same way.
//!
//! **The tag.** `evalctl/<name>:<h>` where `h` is the first 16 hex digits of a
//! SHA-256 over a version line, every context file (path, executable bit,
//! length, bytes; sorted by path; the *expanded* Dockerfile, so editing a
//! fragment changes every image using it) and the build arguments (sorted
//! `key=value`). Wheels enter through `context.yaml`, which pins their sha256,
//! not through their bytes: the tag is computable without downloading them,
//! which the docker executor does before every run. Upstream sources
//! ([`super::sources`]) enter the same way, as a line per source with its
//! name, commit, sha256 (the manifest's, else the one `algorithms.lock`
//! trusted on first use), `strip` and `into` — not their URLs, so moving to a
//! mirror rebuilds nothing, and any change of what lands in the context
//! changes the tag. File modification times,
//! owners and the order on disk do not enter, so a fresh clone gets the same
//! tags. The base image does not enter either (it is named in the Dockerfile's
//! `FROM` line, which does): re-bootstrapping the base under the same name
//! does not rebuild images — remove them (`docker rmi`) to force it.
//!
//! The tar is deterministic too (sorted entries, mtime 0, uid/gid 0, mode 0644
//! or 0755), so the engine's layer cache sees identical `COPY` sources.
//!
//! **`patches/` is always there.** Names starting with `.` never enter a
//! context, so an image folder whose `patches/` holds only a `.keep` would have
//! no `patches/` in its tar, and the apply-patches fragment's
//! `COPY patches/ /build/patches/` would fail ("file not found in build
//! context"). The tar therefore always holds a `patches/` folder, empty when
//! the image has no patch; an image with no patch needs no `patches/` folder
//! in the repository at all.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Deserialize;

use super::context_error::io_err;
pub use super::context_error::ContextError;
use super::include::{expand_dockerfile, FRAGMENTS_DIR};
use crate::fetch::hash::{sha256_hex, Sha256Stream};

/// The folder of an image's patches, present in every context tar (see the
/// module docs).
pub const PATCHES_DIR: &str = "patches/";

/// `dockerfiles/<name>/context.yaml` (optional).
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContextSpec {
    /// Runner folder under `runners/` copied into the context (default: the
    /// image name).
    #[serde(default)]
    pub runner: Option<String>,
    /// Python wheels downloaded on the host (`pip download`) and copied into
    /// the context under `wheels/`, each pinned by sha256.
    #[serde(default)]
    pub wheels: Vec<WheelPin>,
    /// Files made on the host by evalctl (e.g. the ORB vocabulary that
    /// `evalctl vocab train` writes), copied into the context; their bytes
    /// enter the hash like any context file.
    #[serde(default)]
    pub host_files: Vec<HostFile>,
}

/// A host file copied into the context.
#[derive(Debug, Clone, PartialEq, Eq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HostFile {
    /// Path relative to evalctl's cache root (`crate::cache::cache_root`).
    pub cache: String,
    /// Path inside the context.
    pub dest: String,
    /// What to do when it is missing, e.g. "run `evalctl vocab train`".
    #[serde(default)]
    pub hint: Option<String>,
}

/// One pinned wheel: the exact file name PyPI serves and its sha256.
#[derive(Debug, Clone, PartialEq, Eq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WheelPin {
    /// e.g. `pyorbslam3-0.1.1-cp311-cp311-manylinux_2_28_x86_64.whl`
    pub file: String,
    /// Requirement given to `pip download`, e.g. `pyorbslam3==0.1.1`.
    pub requirement: String,
    pub sha256: String,
}

/// One file of a context.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ContextFile {
    /// Path inside the tar (forward slashes, relative).
    pub path: String,
    pub executable: bool,
    pub bytes: Vec<u8>,
}

/// What of an upstream source enters the context hash (see the module docs).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SourcePin {
    pub name: String,
    pub commit: String,
    /// The archive's sha256 (manifest or lock).
    pub sha256: String,
    pub strip: Option<String>,
    /// Path inside the context, `src/…`.
    pub into: String,
}

/// An assembled build context (without the wheels' or sources' bytes; see [`BuildContext::tar`]).
#[derive(Debug, Clone)]
pub struct BuildContext {
    /// Image name (folder under `dockerfiles/`).
    pub name: String,
    /// Files, sorted by path; the first-level `Dockerfile` is expanded.
    pub files: Vec<ContextFile>,
    pub build_args: BTreeMap<String, String>,
    pub spec: ContextSpec,
    /// Upstream sources put into the context at their `into`.
    pub sources: Vec<SourcePin>,
    /// Hex SHA-256 of the context (see the module docs).
    pub hash: String,
}

/// Repository name of an image built by evalctl: `evalctl/<name>`.
pub fn repository(name: &str) -> String {
    format!("evalctl/{}", name.to_ascii_lowercase())
}

impl BuildContext {
    /// The pinned inputs of the image, for its `evalctl.sources` label:
    /// upstream sources (name, commit, archive sha256), wheels (file name,
    /// sha256) and host files (path in the context, sha256 of the bytes).
    pub fn pins(&self) -> Vec<crate::store::resources::Pinned> {
        use crate::store::resources::Pinned;
        let mut out: Vec<Pinned> = self
            .sources
            .iter()
            .map(|s| Pinned {
                name: s.name.clone(),
                commit: Some(s.commit.clone()),
                url: None,
                sha256: Some(s.sha256.clone()),
            })
            .collect();
        out.extend(self.spec.wheels.iter().map(|w| Pinned {
            name: w.file.clone(),
            commit: None,
            url: None,
            sha256: Some(w.sha256.clone()),
        }));
        for hf in &self.spec.host_files {
            if let Some(f) = self.files.iter().find(|f| f.path == hf.dest) {
                out.push(Pinned {
                    name: hf.dest.clone(),
                    commit: None,
                    url: None,
                    sha256: Some(sha256_hex(&f.bytes)),
                });
            }
        }
        out
    }

    /// The sha256 of the ORB vocabulary the context carries (a host file
    /// named `ORBvoc.txt`), when any.
    pub fn vocabulary_sha256(&self) -> Option<String> {
        let hf = self
            .spec
            .host_files
            .iter()
            .find(|h| h.dest.rsplit('/').next() == Some("ORBvoc.txt"))?;
        let f = self.files.iter().find(|f| f.path == hf.dest)?;
        Some(sha256_hex(&f.bytes))
    }

    /// Assemble the context of image `name` from the repository at `repo`
    /// (an image without upstream sources).
    pub fn assemble(
        repo: &Path,
        name: &str,
        build_args: &BTreeMap<String, String>,
    ) -> Result<BuildContext, ContextError> {
        Self::assemble_with(repo, name, build_args, &[])
    }

    /// Assemble the context of image `name` with its upstream `sources`.
    pub fn assemble_with(
        repo: &Path,
        name: &str,
        build_args: &BTreeMap<String, String>,
        sources: &[SourcePin],
    ) -> Result<BuildContext, ContextError> {
        if name.is_empty()
            || name == FRAGMENTS_DIR
            || !name.chars().all(|c| {
                c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_' || c == '-' || c == '.'
            })
            || name.starts_with('.')
        {
            return Err(ContextError::Missing {
                path: repo.join("dockerfiles").join(name),
            });
        }
        // A workspace's own context first, then the built-in one
        // (`extends: builtin`, crate::manifest::search_path).
        let layers = crate::manifest::search_path(repo);
        let dir = crate::manifest::find(repo, &Path::new("dockerfiles").join(name));
        let dockerfile = dir.join("Dockerfile");
        if !dockerfile.is_file() {
            return Err(ContextError::Missing { path: dir });
        }
        let spec_path = dir.join("context.yaml");
        let spec: ContextSpec = if spec_path.is_file() {
            crate::manifest::load_yaml(&spec_path).map_err(|e| ContextError::ContextYaml {
                path: spec_path.clone(),
                message: e.to_string(),
            })?
        } else {
            ContextSpec::default()
        };
        for w in &spec.wheels {
            let ok_name = !w.file.is_empty()
                && w.file.ends_with(".whl")
                && !w.file.contains('/')
                && !w.file.starts_with('.');
            let ok_sha = w.sha256.len() == 64 && w.sha256.chars().all(|c| c.is_ascii_hexdigit());
            if !ok_name || !ok_sha {
                return Err(ContextError::ContextYaml {
                    path: spec_path.clone(),
                    message: format!(
                        "wheel {:?}: needs a plain *.whl file name and a 64-hex-digit sha256",
                        w.file
                    ),
                });
            }
        }
        let runner = spec.runner.clone().unwrap_or_else(|| name.to_string());
        if runner.is_empty() || runner.contains('/') || runner.starts_with('.') {
            return Err(ContextError::ContextYaml {
                path: spec_path,
                message: format!("runner {runner:?} must be a folder name under runners/"),
            });
        }

        let mut files = Vec::new();
        let dockerfiles: Vec<PathBuf> = layers.iter().map(|l| l.join("dockerfiles")).collect();
        let expanded = expand_dockerfile(&dockerfiles, &dockerfile)?;
        files.push(ContextFile {
            path: "Dockerfile".into(),
            executable: false,
            bytes: expanded.into_bytes(),
        });
        collect(
            &dir,
            "",
            &mut files,
            &["Dockerfile", "context.yaml", "wheels"],
        )?;
        let runner_dir = crate::manifest::find(repo, &Path::new("runners").join(&runner));
        if runner_dir.is_dir() {
            collect(&runner_dir, &format!("runners/{runner}/"), &mut files, &[])?;
        }
        let common = crate::manifest::find(repo, Path::new("runners/common"));
        if common.is_dir() {
            collect(&common, "runners/common/", &mut files, &[])?;
        }
        for hf in &spec.host_files {
            let ok = |p: &str| {
                !p.is_empty()
                    && !p.starts_with('/')
                    && p.split('/').all(|c| !c.is_empty() && c != "." && c != "..")
            };
            if !ok(&hf.cache) || !ok(&hf.dest) {
                return Err(ContextError::ContextYaml {
                    path: spec_path.clone(),
                    message: format!(
                        "host file {:?} → {:?}: both must be plain relative paths",
                        hf.cache, hf.dest
                    ),
                });
            }
            let src = crate::cache::cache_root().join(&hf.cache);
            let bytes = std::fs::read(&src).map_err(|e| ContextError::HostFileMissing {
                path: spec_path.clone(),
                file: src.clone(),
                message: format!(
                    "needs {} ({e}); {}",
                    src.display(),
                    hf.hint.as_deref().unwrap_or("create it first")
                ),
            })?;
            files.push(ContextFile {
                path: hf.dest.clone(),
                executable: false,
                bytes,
            });
        }
        // context.yaml itself enters the hash (it pins the wheels) but is not
        // copied: Docker never needs it.
        let mut hashed_extra = Vec::new();
        if spec_path.is_file() {
            hashed_extra.push(ContextFile {
                path: ".evalctl/context.yaml".into(),
                executable: false,
                bytes: std::fs::read(&spec_path).map_err(io_err(&spec_path))?,
            });
        }
        files.sort_by(|a, b| a.path.cmp(&b.path));
        // A source's tree must not collide with the repository's files.
        for sp in sources {
            let prefix = format!("{}/", sp.into);
            if let Some(f) = files
                .iter()
                .find(|f| f.path == sp.into || f.path.starts_with(&prefix))
            {
                return Err(ContextError::Source {
                    name: sp.name.clone(),
                    message: format!(
                        "its `into` {:?} is also a path of the build context ({}); \
                         choose another `into`",
                        sp.into, f.path
                    ),
                });
            }
        }
        let hash = context_hash(files.iter().chain(hashed_extra.iter()), build_args, sources);
        Ok(BuildContext {
            name: name.to_string(),
            files,
            build_args: build_args.clone(),
            spec,
            sources: sources.to_vec(),
            hash,
        })
    }

    /// The image tag: `evalctl/<name>:<first 16 hex digits of the hash>`.
    pub fn tag(&self) -> String {
        format!("{}:{}", repository(&self.name), &self.hash[..16])
    }

    /// The context as a tar archive, with the wheels (already fetched into
    /// `wheel_dir`, see [`super::wheels`]) under `wheels/`.
    pub fn tar(&self, wheel_dir: Option<&Path>) -> Result<Vec<u8>, ContextError> {
        self.tar_with(wheel_dir, &BTreeMap::new())
    }

    /// [`Self::tar`] with each source's extracted tree (`trees`: source name
    /// → folder) under its `into`. Files keep their executable bit, symlinks
    /// stay symlinks (their targets were checked at extraction).
    pub fn tar_with(
        &self,
        wheel_dir: Option<&Path>,
        trees: &BTreeMap<String, PathBuf>,
    ) -> Result<Vec<u8>, ContextError> {
        let mut b = tar::Builder::new(Vec::new());
        let mut dirs = std::collections::BTreeSet::new();
        // `patches/` first, even when empty: the apply-patches fragment copies it.
        append_dir(&mut b, &mut dirs, PATCHES_DIR)?;
        let mut entries: Vec<(String, bool, Vec<u8>)> = self
            .files
            .iter()
            .map(|f| (f.path.clone(), f.executable, f.bytes.clone()))
            .collect();
        let mut links: Vec<(String, PathBuf)> = Vec::new();
        for sp in &self.sources {
            let root = trees.get(&sp.name).ok_or_else(|| ContextError::Source {
                name: sp.name.clone(),
                message: "not fetched; sources must be fetched before the context is packed".into(),
            })?;
            tree_entries(root, root, &sp.into, &mut entries, &mut links)?;
        }
        entries.sort_by(|a, b| a.0.cmp(&b.0));
        if !self.spec.wheels.is_empty() {
            let wd = wheel_dir.ok_or_else(|| ContextError::Wheel {
                file: self.spec.wheels[0].file.clone(),
                message: "no wheel folder given; wheels must be fetched first".into(),
            })?;
            for w in &self.spec.wheels {
                let p = wd.join(&w.file);
                let bytes = std::fs::read(&p).map_err(io_err(&p))?;
                let got = sha256_hex(&bytes);
                if !got.eq_ignore_ascii_case(&w.sha256) {
                    return Err(ContextError::Wheel {
                        file: w.file.clone(),
                        message: format!("sha256 is {got}, context.yaml pins {}", w.sha256),
                    });
                }
                entries.push((format!("wheels/{}", w.file), false, bytes));
            }
            entries.sort_by(|a, b| a.0.cmp(&b.0));
        }
        for (path, exec, bytes) in &entries {
            append_parents(&mut b, &mut dirs, path)?;
            let mut h = header(
                tar::EntryType::Regular,
                if *exec { 0o755 } else { 0o644 },
                bytes.len() as u64,
            );
            b.append_data(&mut h, path, bytes.as_slice())
                .map_err(io_err(Path::new(path)))?;
        }
        links.sort();
        for (path, target) in &links {
            append_parents(&mut b, &mut dirs, path)?;
            let mut h = header(tar::EntryType::Symlink, 0o777, 0);
            b.append_link(&mut h, path, target)
                .map_err(io_err(Path::new(path)))?;
        }
        b.into_inner().map_err(io_err(Path::new("<tar>")))
    }
}

/// A deterministic tar header: mtime 0, uid/gid 0 (see the module docs).
fn header(kind: tar::EntryType, mode: u32, size: u64) -> tar::Header {
    let mut h = tar::Header::new_gnu();
    h.set_entry_type(kind);
    h.set_mode(mode);
    h.set_size(size);
    h.set_mtime(0);
    h.set_uid(0);
    h.set_gid(0);
    h
}

/// Parent folders of `path` first, once each, so extraction order is fixed.
fn append_parents(
    b: &mut tar::Builder<Vec<u8>>,
    dirs: &mut std::collections::BTreeSet<String>,
    path: &str,
) -> Result<(), ContextError> {
    let mut acc = String::new();
    let parts: Vec<&str> = path.split('/').collect();
    for part in &parts[..parts.len() - 1] {
        acc.push_str(part);
        acc.push('/');
        append_dir(b, dirs, &acc)?;
    }
    Ok(())
}

/// One folder entry (`dir` ends in `/`), unless it is already in the tar.
fn append_dir(
    b: &mut tar::Builder<Vec<u8>>,
    dirs: &mut std::collections::BTreeSet<String>,
    dir: &str,
) -> Result<(), ContextError> {
    if dirs.insert(dir.to_string()) {
        let mut h = header(tar::EntryType::Directory, 0o755, 0);
        b.append_data(&mut h, dir, std::io::empty())
            .map_err(io_err(Path::new(dir)))?;
    }
    Ok(())
}

/// Every file and symlink under `dir` (a source's extracted tree rooted at
/// `root`) as context entries under `into`. Symlinks are kept as links.
fn tree_entries(
    root: &Path,
    dir: &Path,
    into: &str,
    entries: &mut Vec<(String, bool, Vec<u8>)>,
    links: &mut Vec<(String, PathBuf)>,
) -> Result<(), ContextError> {
    use std::os::unix::fs::PermissionsExt;
    let mut names: Vec<_> = std::fs::read_dir(dir)
        .map_err(io_err(dir))?
        .collect::<Result<Vec<_>, _>>()
        .map_err(io_err(dir))?;
    names.sort_by_key(|e| e.file_name());
    for e in names {
        let path = e.path();
        let rel = path.strip_prefix(root).unwrap_or(&path);
        let Some(rel) = rel.to_str() else {
            return Err(ContextError::Io {
                path: path.clone(),
                source: std::io::Error::other("file name is not UTF-8"),
            });
        };
        let full = format!("{into}/{rel}");
        let meta = std::fs::symlink_metadata(&path).map_err(io_err(&path))?;
        if meta.file_type().is_symlink() {
            let target = std::fs::read_link(&path).map_err(io_err(&path))?;
            links.push((full, target));
        } else if meta.is_dir() {
            tree_entries(root, &path, into, entries, links)?;
        } else if meta.is_file() {
            entries.push((
                full,
                meta.permissions().mode() & 0o111 != 0,
                std::fs::read(&path).map_err(io_err(&path))?,
            ));
        }
    }
    Ok(())
}

/// SHA-256 over the context (see the module docs for what enters).
fn context_hash<'a>(
    files: impl Iterator<Item = &'a ContextFile>,
    build_args: &BTreeMap<String, String>,
    sources: &[SourcePin],
) -> String {
    let mut h = Sha256Stream::new();
    h.update(b"evalctl-image-context v1\n");
    let mut files: Vec<&ContextFile> = files.collect();
    files.sort_by(|a, b| a.path.cmp(&b.path));
    for f in files {
        h.update(
            format!(
                "file {} {} {}\n",
                f.path,
                u8::from(f.executable),
                f.bytes.len()
            )
            .as_bytes(),
        );
        h.update(&f.bytes);
        h.update(b"\n");
    }
    for (k, v) in build_args {
        h.update(format!("arg {}={}\n", k.len(), k).as_bytes());
        h.update(format!("{}:{}\n", v.len(), v).as_bytes());
    }
    // Sources: one line each, every field length-prefixed (no field can fake
    // another's boundary). Absent for an image without sources, so the tags
    // of such images are what they were before sources existed.
    for sp in sources {
        let strip = sp.strip.as_deref().unwrap_or("");
        h.update(b"source");
        for f in [
            &sp.name,
            &sp.commit,
            &sp.sha256.to_ascii_lowercase(),
            strip,
            &sp.into,
        ] {
            h.update(format!(" {}:{f}", f.len()).as_bytes());
        }
        h.update(b"\n");
    }
    h.finish_hex()
}

/// Names skipped everywhere: caches and editor/VCS droppings that must not
/// change an image.
fn ignored(name: &str) -> bool {
    name.starts_with('.') || name == "__pycache__" || name.ends_with(".pyc") || name.ends_with('~')
}

/// Add every regular file under `dir` (recursively) with `prefix`, skipping
/// first-level names in `skip_top`. Symlinks are followed only when they stay
/// inside `dir` (a context must not pull in the host's files).
fn collect(
    dir: &Path,
    prefix: &str,
    out: &mut Vec<ContextFile>,
    skip_top: &[&str],
) -> Result<(), ContextError> {
    let root = dir.canonicalize().map_err(io_err(dir))?;
    collect_inner(&root, &root, prefix, out, skip_top)
}

fn collect_inner(
    root: &Path,
    dir: &Path,
    prefix: &str,
    out: &mut Vec<ContextFile>,
    skip_top: &[&str],
) -> Result<(), ContextError> {
    let mut names: Vec<_> = std::fs::read_dir(dir)
        .map_err(io_err(dir))?
        .collect::<Result<Vec<_>, _>>()
        .map_err(io_err(dir))?;
    names.sort_by_key(|e| e.file_name());
    for e in names {
        let fname = e.file_name();
        let Some(fname) = fname.to_str() else {
            return Err(ContextError::Io {
                path: e.path(),
                source: std::io::Error::other("file name is not UTF-8; rename it"),
            });
        };
        if ignored(fname) || (dir == root && skip_top.contains(&fname)) {
            continue;
        }
        let path = e.path();
        let real = path.canonicalize().map_err(io_err(&path))?;
        if !real.starts_with(root) {
            return Err(ContextError::Io {
                path,
                source: std::io::Error::other("symlink points outside the build context"),
            });
        }
        let meta = std::fs::metadata(&real).map_err(io_err(&path))?;
        let rel = format!("{prefix}{fname}");
        if meta.is_dir() {
            collect_inner(root, &path, &format!("{rel}/"), out, &[])?;
        } else if meta.is_file() {
            use std::os::unix::fs::PermissionsExt;
            out.push(ContextFile {
                path: rel,
                executable: meta.permissions().mode() & 0o111 != 0,
                bytes: std::fs::read(&real).map_err(io_err(&path))?,
            });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::os::unix::fs::PermissionsExt;

    fn repo() -> tempfile::TempDir {
        let d = tempfile::tempdir().expect("tempdir");
        let p = d.path();
        std::fs::create_dir_all(p.join("dockerfiles/toy")).unwrap();
        std::fs::create_dir_all(p.join("dockerfiles/fragments")).unwrap();
        std::fs::create_dir_all(p.join("runners/toy/__pycache__")).unwrap();
        std::fs::create_dir_all(p.join("runners/common")).unwrap();
        std::fs::write(
            p.join("dockerfiles/toy/Dockerfile"),
            "FROM base\n# evalctl-include: tools.dockerfile\nCOPY runners/toy/ /opt/runner/\n",
        )
        .unwrap();
        std::fs::write(
            p.join("dockerfiles/fragments/tools.dockerfile"),
            "RUN echo tools\n",
        )
        .unwrap();
        std::fs::write(p.join("runners/toy/run"), "#!/bin/sh\necho hi\n").unwrap();
        std::fs::set_permissions(
            p.join("runners/toy/run"),
            std::fs::Permissions::from_mode(0o755),
        )
        .unwrap();
        std::fs::write(p.join("runners/toy/__pycache__/x.pyc"), "junk").unwrap();
        std::fs::write(p.join("runners/common/util.py"), "X = 1\n").unwrap();
        d
    }

    /// A host file not in the cache yet is its own error, naming the file, so
    /// a caller that can make it (the ORB vocabulary) tells it from any other.
    #[test]
    fn a_missing_host_file_is_named_by_a_typed_error() {
        let d = repo();
        let name = d.path().file_name().unwrap().to_string_lossy().to_string();
        let cache = format!("no-such-dir-{name}/ORBvoc.txt");
        std::fs::write(
            d.path().join("dockerfiles/toy/context.yaml"),
            format!(
                "host_files:\n  - {{ cache: {cache}, dest: ORBvoc.txt, hint: make it first }}\n"
            ),
        )
        .unwrap();
        let e = BuildContext::assemble(d.path(), "toy", &BTreeMap::new()).expect_err("missing");
        let want = crate::cache::cache_root().join(&cache);
        match &e {
            ContextError::HostFileMissing { file, .. } => assert_eq!(*file, want),
            other => panic!("not a missing host file: {other:?}"),
        }
        let text = e.to_string();
        assert!(
            text.contains("context.yaml: needs ")
                && text.contains(&want.display().to_string())
                && text.ends_with("; make it first"),
            "{text}"
        );
    }

    #[test]
    fn expands_fragments_and_lists_files() {
        let d = repo();
        let c = BuildContext::assemble(d.path(), "toy", &BTreeMap::new()).expect("assemble");
        let paths: Vec<&str> = c.files.iter().map(|f| f.path.as_str()).collect();
        assert_eq!(
            paths,
            ["Dockerfile", "runners/common/util.py", "runners/toy/run"]
        );
        let df = String::from_utf8(c.files[0].bytes.clone()).unwrap();
        assert!(df.contains("RUN echo tools\n"), "{df}");
        assert!(!df.contains("evalctl-include"), "{df}");
        assert!(c.files[2].executable && !c.files[1].executable);
        assert!(c.tag().starts_with("evalctl/toy:") && c.tag().len() == "evalctl/toy:".len() + 16);
    }

    #[test]
    fn hash_tracks_content_args_mode_and_fragments_not_mtime() {
        let d = repo();
        let p = d.path();
        let none = BTreeMap::new();
        let h0 = BuildContext::assemble(p, "toy", &none).unwrap().hash;
        // Same content rewritten (new mtime): same hash.
        std::fs::write(p.join("runners/common/util.py"), "X = 1\n").unwrap();
        assert_eq!(BuildContext::assemble(p, "toy", &none).unwrap().hash, h0);
        // Pycache junk does not count.
        std::fs::write(p.join("runners/toy/__pycache__/y.pyc"), "more junk").unwrap();
        assert_eq!(BuildContext::assemble(p, "toy", &none).unwrap().hash, h0);
        // Build args count.
        let args = BTreeMap::from([("OPENCV".to_string(), "4.6".to_string())]);
        let h1 = BuildContext::assemble(p, "toy", &args).unwrap().hash;
        assert_ne!(h1, h0);
        // A runner change counts.
        std::fs::write(p.join("runners/toy/run"), "#!/bin/sh\necho hello\n").unwrap();
        let h2 = BuildContext::assemble(p, "toy", &none).unwrap().hash;
        assert_ne!(h2, h0);
        // The executable bit counts.
        std::fs::set_permissions(
            p.join("runners/toy/run"),
            std::fs::Permissions::from_mode(0o644),
        )
        .unwrap();
        let h3 = BuildContext::assemble(p, "toy", &none).unwrap().hash;
        assert_ne!(h3, h2);
        // A fragment change counts.
        std::fs::write(
            p.join("dockerfiles/fragments/tools.dockerfile"),
            "RUN echo t2\n",
        )
        .unwrap();
        assert_ne!(BuildContext::assemble(p, "toy", &none).unwrap().hash, h3);
    }

    #[test]
    fn tar_is_deterministic_and_complete() {
        let d = repo();
        let c = BuildContext::assemble(d.path(), "toy", &BTreeMap::new()).unwrap();
        let a = c.tar(None).unwrap();
        let b = c.tar(None).unwrap();
        assert_eq!(a, b);
        let mut ar = tar::Archive::new(a.as_slice());
        let mut seen = Vec::new();
        for e in ar.entries().unwrap() {
            let e = e.unwrap();
            seen.push((
                e.path().unwrap().display().to_string(),
                e.header().mode().unwrap(),
                e.header().mtime().unwrap(),
            ));
        }
        assert!(
            seen.contains(&("runners/toy/run".into(), 0o755, 0)),
            "{seen:?}"
        );
        assert!(seen.contains(&("Dockerfile".into(), 0o644, 0)), "{seen:?}");
        assert!(seen.iter().any(|s| s.0 == "runners/"), "{seen:?}");
    }

    /// The entries of a context tar: (path, is a folder).
    fn tar_entries(tar: &[u8]) -> Vec<(String, bool)> {
        let mut ar = tar::Archive::new(tar);
        ar.entries()
            .unwrap()
            .map(|e| {
                let e = e.unwrap();
                (
                    e.path().unwrap().display().to_string(),
                    e.header().entry_type().is_dir(),
                )
            })
            .collect()
    }

    #[test]
    fn patches_folder_is_in_the_tar_when_it_holds_only_a_dot_file_or_is_absent() {
        let d = repo();
        let p = d.path();
        // Only `.keep` in patches/: dot files never enter, the folder must.
        std::fs::create_dir_all(p.join("dockerfiles/toy/patches")).unwrap();
        std::fs::write(p.join("dockerfiles/toy/patches/.keep"), "").unwrap();
        let c = BuildContext::assemble(p, "toy", &BTreeMap::new()).unwrap();
        let seen = tar_entries(&c.tar(None).unwrap());
        assert!(seen.contains(&("patches/".into(), true)), "{seen:?}");
        assert!(!seen.iter().any(|s| s.0.contains(".keep")), "{seen:?}");
        // No patches/ folder at all: the same.
        std::fs::remove_dir_all(p.join("dockerfiles/toy/patches")).unwrap();
        let c = BuildContext::assemble(p, "toy", &BTreeMap::new()).unwrap();
        let seen = tar_entries(&c.tar(None).unwrap());
        assert!(seen.contains(&("patches/".into(), true)), "{seen:?}");
        // With a patch: the folder once, then its file.
        std::fs::create_dir_all(p.join("dockerfiles/toy/patches/s")).unwrap();
        std::fs::write(p.join("dockerfiles/toy/patches/s/0001-x.patch"), "x").unwrap();
        let c = BuildContext::assemble(p, "toy", &BTreeMap::new()).unwrap();
        let seen = tar_entries(&c.tar(None).unwrap());
        assert_eq!(
            seen.iter().filter(|s| s.0 == "patches/").count(),
            1,
            "{seen:?}"
        );
        assert!(
            seen.contains(&("patches/s/0001-x.patch".into(), false)),
            "{seen:?}"
        );
    }

    #[test]
    fn bad_includes_and_names_are_errors() {
        let d = repo();
        let p = d.path();
        assert!(matches!(
            BuildContext::assemble(p, "nope", &BTreeMap::new()),
            Err(ContextError::Missing { .. })
        ));
        assert!(BuildContext::assemble(p, "../x", &BTreeMap::new()).is_err());
        std::fs::write(
            p.join("dockerfiles/toy/Dockerfile"),
            "FROM x\n# evalctl-include: missing\n",
        )
        .unwrap();
        let e = BuildContext::assemble(p, "toy", &BTreeMap::new())
            .unwrap_err()
            .to_string();
        assert!(e.contains("Dockerfile:2") && e.contains("missing"), "{e}");
        std::fs::write(
            p.join("dockerfiles/fragments/tools.dockerfile"),
            "# evalctl-include: tools.dockerfile\n",
        )
        .unwrap();
        std::fs::write(
            p.join("dockerfiles/toy/Dockerfile"),
            "# evalctl-include: tools.dockerfile\n",
        )
        .unwrap();
        let e = BuildContext::assemble(p, "toy", &BTreeMap::new())
            .unwrap_err()
            .to_string();
        assert!(e.contains("itself"), "{e}");
    }

    fn pin() -> SourcePin {
        SourcePin {
            name: "Up".into(),
            commit: "0123456789abcdef0123456789abcdef01234567".into(),
            sha256: "ab".repeat(32),
            strip: Some("up-0123".into()),
            into: "src/Up".into(),
        }
    }

    #[test]
    fn pins_name_every_pinned_input_for_the_image_label() {
        let d = repo();
        let p = d.path();
        let ctx = BuildContext::assemble_with(p, "toy", &BTreeMap::new(), &[pin()]).unwrap();
        let pins = ctx.pins();
        assert_eq!(pins.len(), 1, "{pins:?}");
        assert_eq!(
            (
                pins[0].name.as_str(),
                pins[0].commit.as_deref(),
                pins[0].sha256.clone()
            ),
            (
                "Up",
                Some("0123456789abcdef0123456789abcdef01234567"),
                Some("ab".repeat(32))
            )
        );
        assert_eq!(ctx.vocabulary_sha256(), None, "no ORBvoc.txt host file");
    }

    #[test]
    fn each_source_field_but_urls_enters_the_hash_and_trees_enter_the_tar() {
        let d = repo();
        let p = d.path();
        let none = BTreeMap::new();
        let plain = BuildContext::assemble(p, "toy", &none).unwrap().hash;
        // No sources: the hash is what it was before sources existed.
        assert_eq!(
            BuildContext::assemble_with(p, "toy", &none, &[])
                .unwrap()
                .hash,
            plain
        );
        let base = BuildContext::assemble_with(p, "toy", &none, &[pin()]).unwrap();
        assert_ne!(base.hash, plain);
        let variants: [fn(&mut SourcePin); 5] = [
            |s| s.name = "Up2".into(),
            |s| s.commit = "1123456789abcdef0123456789abcdef01234567".into(),
            |s| s.sha256 = "cd".repeat(32),
            |s| s.strip = None,
            |s| s.into = "src/Other".into(),
        ];
        let mut seen = vec![base.hash.clone()];
        for v in variants {
            let mut s = pin();
            v(&mut s);
            let h = BuildContext::assemble_with(p, "toy", &none, &[s])
                .unwrap()
                .hash;
            assert!(!seen.contains(&h), "a field change left the hash unchanged");
            seen.push(h);
        }
        // The digest's case does not matter.
        let mut upper = pin();
        upper.sha256 = upper.sha256.to_ascii_uppercase();
        assert_eq!(
            BuildContext::assemble_with(p, "toy", &none, &[upper])
                .unwrap()
                .hash,
            base.hash
        );
        // The tree goes under `into`, with its executable bits and symlinks.
        let tree = tempfile::tempdir().unwrap();
        std::fs::create_dir_all(tree.path().join("tools")).unwrap();
        std::fs::write(tree.path().join("CMakeLists.txt"), "project(up)\n").unwrap();
        std::fs::write(tree.path().join("tools/gen.sh"), "#!/bin/sh\n").unwrap();
        std::fs::set_permissions(
            tree.path().join("tools/gen.sh"),
            std::fs::Permissions::from_mode(0o755),
        )
        .unwrap();
        std::os::unix::fs::symlink("CMakeLists.txt", tree.path().join("link")).unwrap();
        assert!(base.tar(None).is_err(), "a source must be fetched first");
        let trees = BTreeMap::from([("Up".to_string(), tree.path().to_path_buf())]);
        let t = base.tar_with(None, &trees).unwrap();
        assert_eq!(t, base.tar_with(None, &trees).unwrap(), "deterministic");
        let mut ar = tar::Archive::new(t.as_slice());
        let mut seen = Vec::new();
        for e in ar.entries().unwrap() {
            let e = e.unwrap();
            let link = e.link_name().unwrap().map(|l| l.display().to_string());
            seen.push((
                e.path().unwrap().display().to_string(),
                e.header().mode().unwrap(),
                link,
            ));
        }
        for want in [
            ("src/Up/CMakeLists.txt".to_string(), 0o644, None),
            ("src/Up/tools/gen.sh".to_string(), 0o755, None),
            (
                "src/Up/link".to_string(),
                0o777,
                Some("CMakeLists.txt".to_string()),
            ),
        ] {
            assert!(seen.contains(&want), "{want:?} not in {seen:?}");
        }
        // A source may not land on the repository's own files.
        let mut clash = pin();
        clash.into = "runners/toy".into();
        let e = BuildContext::assemble_with(p, "toy", &none, &[clash])
            .unwrap_err()
            .to_string();
        assert!(e.contains("runners/toy/run"), "{e}");
    }

    #[test]
    fn wheels_are_checked_against_their_pin() {
        let d = repo();
        let p = d.path();
        let wheel = b"not really a wheel";
        let sha = sha256_hex(wheel);
        std::fs::write(
            p.join("dockerfiles/toy/context.yaml"),
            format!("runner: toy\nwheels:\n  - {{ file: a-1-py3-none-any.whl, requirement: a==1, sha256: {sha} }}\n"),
        )
        .unwrap();
        let c = BuildContext::assemble(p, "toy", &BTreeMap::new()).unwrap();
        let wd = tempfile::tempdir().unwrap();
        assert!(c.tar(Some(wd.path())).is_err(), "missing wheel");
        std::fs::write(wd.path().join("a-1-py3-none-any.whl"), b"tampered").unwrap();
        let e = c.tar(Some(wd.path())).unwrap_err().to_string();
        assert!(e.contains("sha256"), "{e}");
        std::fs::write(wd.path().join("a-1-py3-none-any.whl"), wheel).unwrap();
        let t = c.tar(Some(wd.path())).unwrap();
        let mut ar = tar::Archive::new(t.as_slice());
        let names: Vec<String> = ar
            .entries()
            .unwrap()
            .map(|e| e.unwrap().path().unwrap().display().to_string())
            .collect();
        assert!(
            names.contains(&"wheels/a-1-py3-none-any.whl".to_string()),
            "{names:?}"
        );
        // The pin (context.yaml) enters the hash.
        let h0 = c.hash.clone();
        std::fs::write(
            p.join("dockerfiles/toy/context.yaml"),
            format!("runner: toy\nwheels:\n  - {{ file: a-2-py3-none-any.whl, requirement: a==2, sha256: {sha} }}\n"),
        )
        .unwrap();
        assert_ne!(
            BuildContext::assemble(p, "toy", &BTreeMap::new())
                .unwrap()
                .hash,
            h0
        );
    }
}
