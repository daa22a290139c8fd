//! Upstream sources of an image (`images.<name>.sources` in algorithms.yaml):
//! assets fetched on the host, never a `git clone` inside the build.
//!
//! Each source is one archive (`<name>-<commit>.tar.gz` by default), fetched
//! with the datasets' downloader through [`crate::fetch::asset`] — the mirror
//! of `--mirror` / `EVALCTL_MIRROR` first, then the URLs in order, resumable,
//! verified against the manifest's sha256 or else trusted on first use in
//! `algorithms.lock` (key `sources/<file name>`), recorded only after the
//! archive extracted safely — into `<cache>/sources/<file name>`. The archive
//! is extracted as untrusted input ([`crate::archive`], executable bits kept,
//! nested archives left alone) into a scratch folder beside the cache, `strip`
//! (the archive's top folder) is entered, and that tree goes into the build
//! context at `into` ([`super::BuildContext::tar_with`]). Its pin — name,
//! commit, sha256, strip, into — is part of the context hash
//! ([`super::context::SourcePin`]), so the tag is known before anything is
//! downloaded once the digest is known, and an image whose tag exists needs
//! no source at all.

use std::path::{Path, PathBuf};

use anyhow::Context;

use super::context::SourcePin;
use crate::fetch::asset::{Describe, FetchSettings};
use crate::fetch::Pins;
use crate::manifest::algorithms::Source;

/// Where source archives are cached: `<cache>/sources/`.
pub fn cache_dir() -> PathBuf {
    crate::cache::cache_root().join("sources")
}

/// The pin of `source` if its digest is known now (the manifest's sha256,
/// else the lock's entry); `None` before its first download.
pub fn pin(source: &Source, lock: &Pins) -> Option<SourcePin> {
    let sha = source
        .sha256
        .clone()
        .or_else(|| lock.get(&source.pin_key()).map(|e| e.sha256.clone()))?;
    Some(pin_with(source, sha))
}

fn pin_with(source: &Source, sha256: String) -> SourcePin {
    SourcePin {
        name: source.name.clone(),
        commit: source.commit.clone(),
        sha256: sha256.to_ascii_lowercase(),
        strip: source.strip.clone(),
        into: source.into.clone(),
    }
}

/// A fetched, verified and extracted source.
#[derive(Debug)]
pub struct SourceTree {
    pub pin: SourcePin,
    /// The cached archive.
    pub archive: PathBuf,
    /// The tree that goes to `into` (inside `_scratch`).
    pub root: PathBuf,
    _scratch: tempfile::TempDir,
}

/// Fetch `source` of image `image` into `cache`, verify it, extract it and
/// return its tree. Errors name the source, its file, its URLs and (through
/// the fetcher) the mirror option.
pub fn fetch(
    image: &str,
    source: &Source,
    cache: &Path,
    settings: &FetchSettings,
) -> anyhow::Result<SourceTree> {
    let file = source.file_name();
    let dest = cache.join(&file);
    let what = format!("the download of source {} of image {image}", source.name);
    let describe = Describe {
        label: &file,
        update_hint: "evalctl images build --update-lock",
        what: &what,
    };
    let ((scratch, root), fetched) = crate::fetch::asset::fetch_checked(
        &source.download(),
        &source.pin_key(),
        &dest,
        settings,
        &describe,
        |f, _url| extract(source, &f.path, cache),
    )
    .with_context(|| {
        format!(
            "source {} (commit {}) of image {image}: cannot get {file} from {}",
            source.name,
            source.commit,
            source.urls.join(", ")
        )
    })?;
    Ok(SourceTree {
        pin: pin_with(source, fetched.sha256.clone()),
        archive: fetched.path,
        root,
        _scratch: scratch,
    })
}

/// Extract `archive` safely into a scratch folder in `cache` and enter `strip`.
fn extract(
    source: &Source,
    archive: &Path,
    cache: &Path,
) -> anyhow::Result<(tempfile::TempDir, PathBuf)> {
    let scratch = tempfile::Builder::new()
        .prefix(".tree-")
        .tempdir_in(cache)
        .with_context(|| format!("cannot create a folder in {}", cache.display()))?;
    let x = scratch.path().join("x");
    crate::archive::extract_with(
        archive,
        &x,
        &[],
        &crate::archive::Limits::default(),
        &crate::archive::ExtractOptions::SOURCE_TREE,
    )
    .map_err(|e| anyhow::anyhow!("{}: {e}", archive.display()))?;
    let root = match &source.strip {
        None => x,
        Some(top) => {
            let r = x.join(top);
            let is_dir = std::fs::symlink_metadata(&r).is_ok_and(|m| m.is_dir());
            if !is_dir {
                let mut tops: Vec<String> = std::fs::read_dir(&x)
                    .map(|rd| {
                        rd.flatten()
                            .map(|e| e.file_name().to_string_lossy().into_owned())
                            .collect()
                    })
                    .unwrap_or_default();
                tops.sort();
                anyhow::bail!(
                    "{} has no top folder {top:?} (`strip`); its top level holds: {}",
                    archive.display(),
                    if tops.is_empty() {
                        "nothing".to_string()
                    } else {
                        tops.join(", ")
                    }
                );
            }
            r
        }
    };
    Ok((scratch, root))
}
