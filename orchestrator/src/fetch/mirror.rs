//! The mirror: one folder or server holding evalctl's assets by file name,
//! tried before the manifest's URLs for every file evalctl fetches (dataset
//! archives, the ORB vocabulary, image sources).
//!
//! Where it comes from: `--mirror DIR|URL` (a global flag; [`set`]) else
//! `EVALCTL_MIRROR`. `http://…` / `https://…` is a server; `file://PATH` or a
//! plain path is a folder read from the file system. The file looked up is
//! `<mirror>/<file name>` where the file name is the download's cache name
//! (`Download::cache_name`: a dataset archive's, `ORBvoc.txt.tar.gz`, a
//! source's `<name>-<commit>.tar.gz`).
//!
//! [`super::route`] puts the mirror first in a download's list of places: a
//! copy from it is verified like any download, against the manifest's sha256,
//! else the pins in `*.lock` (trust on first use); one that does not match is
//! discarded and the URLs are tried. When every place fails, the error lists
//! the mirror's failure with the URLs' and says how to set a mirror
//! ([`hint`]).
//!
//! [`export`] is `evalctl mirror export DIR`: every cached asset into one
//! folder with a `SHA256SUMS` (sha256sum format), for an offline cluster.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// The environment variable naming the mirror.
pub const ENV: &str = "EVALCTL_MIRROR";

/// A mirror: a folder or a server.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Mirror {
    Dir(PathBuf),
    Url(String),
}

impl Mirror {
    /// `http(s)://…` → server, `file://PATH` or a plain path → folder; empty → none.
    pub fn parse(s: &str) -> Option<Mirror> {
        let t = s.trim();
        if t.is_empty() {
            return None;
        }
        if t.starts_with("http://") || t.starts_with("https://") {
            return Some(Mirror::Url(t.trim_end_matches('/').to_string()));
        }
        let p = t.strip_prefix("file://").unwrap_or(t);
        Some(Mirror::Dir(PathBuf::from(p)))
    }

    /// Where `file` would be in this mirror.
    pub fn location(&self, file: &str) -> String {
        match self {
            Mirror::Dir(d) => d.join(file).display().to_string(),
            Mirror::Url(u) => format!("{u}/{file}"),
        }
    }
}

impl std::fmt::Display for Mirror {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Mirror::Dir(d) => write!(f, "{}", d.display()),
            Mirror::Url(u) => f.write_str(u),
        }
    }
}

static OVERRIDE: OnceLock<Option<Mirror>> = OnceLock::new();

/// Set the mirror for this process (the CLI's `--mirror`); wins over
/// `EVALCTL_MIRROR`. Only the first call counts.
pub fn set(m: Option<Mirror>) {
    let _ = OVERRIDE.set(m);
}

/// The mirror in effect: `--mirror`, else `$EVALCTL_MIRROR`, else none.
pub fn current() -> Option<Mirror> {
    if let Some(Some(m)) = OVERRIDE.get() {
        return Some(m.clone());
    }
    Mirror::parse(&std::env::var(ENV).unwrap_or_default())
}

/// The sentence an error ends with when `key` could not be fetched.
pub fn hint(key: &str) -> String {
    let file = key.rsplit('/').next().unwrap_or(key);
    match current() {
        None => format!(
            "\n  no mirror is set: where these URLs are unreachable, pass --mirror DIR|URL (or set \
             {ENV}) naming a folder or server that holds {file} (`evalctl mirror export DIR` on \
             a connected machine makes one)"
        ),
        Some(m) => format!(
            "\n  the mirror {m} (--mirror / {ENV}) was tried first; put a copy of {file} there \
             (`evalctl mirror export DIR` on a connected machine)"
        ),
    }
}

/// One file a mirror export found in a cache.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CachedAsset {
    pub path: PathBuf,
    /// What it is, for the report (`source`, `vocabulary`, `dataset tum`).
    pub what: String,
}

/// The complete downloads in `dir` (not `.part` files, sidecars, folders or
/// hidden temporaries).
pub fn cached_files(dir: &Path, what: &str) -> Vec<CachedAsset> {
    let Ok(rd) = std::fs::read_dir(dir) else {
        return Vec::new();
    };
    let mut out: Vec<CachedAsset> = rd
        .flatten()
        .filter(|e| e.file_type().is_ok_and(|t| t.is_file()))
        .filter_map(|e| {
            let n = e.file_name().to_str()?.to_string();
            let partial = n.ends_with(".part") || n.ends_with(".part.json");
            (!n.starts_with('.') && !partial).then(|| CachedAsset {
                path: e.path(),
                what: what.to_string(),
            })
        })
        .collect();
    out.sort_by(|a, b| a.path.cmp(&b.path));
    out
}

/// What [`export`] did with one file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Exported {
    pub file: String,
    pub what: String,
    pub sha256: String,
    pub size: u64,
    /// False when an identical copy was there already.
    pub copied: bool,
}

/// The name of the checksum file in a mirror folder.
pub const SUMS: &str = "SHA256SUMS";

/// Copy `assets` into `dir` (flat, by file name) and write `dir/SHA256SUMS`
/// (`<sha256>  <file>` lines, sorted; the entries of files already in `dir`
/// from an earlier export are kept). Two different files under one name are
/// an error.
pub fn export(assets: &[CachedAsset], dir: &Path) -> anyhow::Result<Vec<Exported>> {
    use anyhow::Context;
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let sums_path = dir.join(SUMS);
    let mut sums: std::collections::BTreeMap<String, String> = std::collections::BTreeMap::new();
    if let Ok(text) = std::fs::read_to_string(&sums_path) {
        for line in text.lines() {
            if let Some((h, f)) = line.split_once("  ") {
                let f = f.trim_start_matches('*').to_string();
                if dir.join(&f).is_file() {
                    sums.insert(f, h.to_string());
                }
            }
        }
    }
    let mut out: Vec<Exported> = Vec::new();
    for a in assets {
        let Some(name) = a
            .path
            .file_name()
            .and_then(|n| n.to_str())
            .map(str::to_string)
        else {
            continue;
        };
        let (h, size) = super::hash::hash_file(&a.path, None)
            .with_context(|| format!("cannot read {}", a.path.display()))?;
        let sha = h.finish_hex();
        if let Some(prev) = out.iter().find(|e| e.file == name) {
            if prev.sha256 != sha {
                anyhow::bail!(
                    "two different cached files are named {name} ({} and {}): a mirror holds one \
                     file per name; remove one from its cache",
                    prev.what,
                    a.what
                );
            }
            continue;
        }
        let target = dir.join(&name);
        let same = target.is_file()
            && std::fs::metadata(&target).is_ok_and(|m| m.len() == size)
            && super::hash::hash_file(&target, None).is_ok_and(|(t, _)| t.finish_hex() == sha);
        if !same {
            let tmp = tempfile::Builder::new()
                .prefix(".export-")
                .tempfile_in(dir)
                .with_context(|| format!("cannot write in {}", dir.display()))?;
            std::fs::copy(&a.path, tmp.path())
                .with_context(|| format!("cannot copy {}", a.path.display()))?;
            tmp.as_file().sync_all()?;
            tmp.persist(&target)
                .map_err(|e| e.error)
                .with_context(|| format!("cannot write {}", target.display()))?;
        }
        sums.insert(name.clone(), sha.clone());
        out.push(Exported {
            file: name,
            what: a.what.clone(),
            sha256: sha,
            size,
            copied: !same,
        });
    }
    let text: String = sums.iter().map(|(f, h)| format!("{h}  {f}\n")).collect();
    crate::fsutil::write_atomic(&sums_path, text.as_bytes())
        .with_context(|| format!("cannot write {}", sums_path.display()))?;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_folders_and_servers() {
        assert_eq!(
            Mirror::parse("https://m.example/evalctl/"),
            Some(Mirror::Url("https://m.example/evalctl".into()))
        );
        assert_eq!(
            Mirror::parse("file:///srv/mirror"),
            Some(Mirror::Dir("/srv/mirror".into()))
        );
        assert_eq!(Mirror::parse("mirror"), Some(Mirror::Dir("mirror".into())));
        assert_eq!(Mirror::parse("  "), None);
        assert_eq!(
            Mirror::Url("http://h:1/m".into()).location("a.tar.gz"),
            "http://h:1/m/a.tar.gz"
        );
    }

    #[test]
    fn export_writes_sha256sums_and_refuses_name_clashes() {
        let d = tempfile::tempdir().unwrap();
        let cache = d.path().join("cache");
        std::fs::create_dir_all(&cache).unwrap();
        std::fs::write(cache.join("a.tar.gz"), b"alpha").unwrap();
        std::fs::write(cache.join("b.zip"), b"beta").unwrap();
        std::fs::write(cache.join("c.zip.part"), b"partial").unwrap();
        std::fs::write(cache.join(".tmp"), b"hidden").unwrap();
        let files = cached_files(&cache, "test");
        assert_eq!(files.len(), 2, "{files:?}");
        let out_dir = d.path().join("mirror");
        let e = export(&files, &out_dir).unwrap();
        assert!(e.iter().all(|x| x.copied));
        let sums = std::fs::read_to_string(out_dir.join(SUMS)).unwrap();
        use sha2::Digest;
        let ha = hex::encode(sha2::Sha256::digest(b"alpha"));
        let hb = hex::encode(sha2::Sha256::digest(b"beta"));
        assert_eq!(sums, format!("{ha}  a.tar.gz\n{hb}  b.zip\n"));
        // Again: nothing copied, same sums.
        let e = export(&files, &out_dir).unwrap();
        assert!(e.iter().all(|x| !x.copied));
        assert_eq!(std::fs::read_to_string(out_dir.join(SUMS)).unwrap(), sums);
        // A second cache with another a.tar.gz: refused.
        let other = d.path().join("other");
        std::fs::create_dir_all(&other).unwrap();
        std::fs::write(other.join("a.tar.gz"), b"not alpha").unwrap();
        let mut both = files.clone();
        both.extend(cached_files(&other, "other"));
        let err = export(&both, &out_dir).unwrap_err().to_string();
        assert!(err.contains("a.tar.gz") && err.contains("other"), "{err}");
    }
}
