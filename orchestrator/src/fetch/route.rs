//! The places one file is fetched from, in order: the mirror in effect
//! ([`super::mirror`]) first — a server mirror becomes the first URL, a folder
//! mirror's file is copied to the download's final path (temporary name, then
//! rename) and verified by the downloader like a file already downloaded —
//! then the manifest's URLs (`download::fetch_file_for`). Every download of
//! evalctl goes through here.

use std::path::Path;
use std::sync::Mutex;

use super::download::{self, Fetched};
use super::error::{FetchError, MirrorFailure};
use super::mirror::{current, Mirror};
use super::options::FetchOptions;
use super::pins::Pins;
use super::progress::Progress;
use super::space;
use crate::manifest::datasets::Download;

/// `download::fetch_file_for` with the mirror in effect tried first and the
/// extraction estimated from the manifest (`opts.extract`).
pub async fn fetch_file(
    client: &reqwest::Client,
    dl: &Download,
    key: &str,
    dest: &Path,
    opts: &FetchOptions,
    lock: &Mutex<Pins>,
    progress: &dyn Progress,
) -> Result<Fetched, FetchError> {
    let extraction = if opts.extract {
        space::extraction_estimate(dl)
    } else {
        space::Extraction::None
    };
    fetch_file_for(client, dl, key, dest, opts, &extraction, lock, progress).await
}

/// [`download::fetch_file_for`] (what extracting it will need, for the
/// free-space check) with the mirror in effect tried first: every download of
/// evalctl — dataset archives, vocabularies, image sources — goes through here.
#[allow(clippy::too_many_arguments)]
pub(crate) async fn fetch_file_for(
    client: &reqwest::Client,
    dl: &Download,
    key: &str,
    dest: &Path,
    opts: &FetchOptions,
    extraction: &space::Extraction,
    lock: &Mutex<Pins>,
    progress: &dyn Progress,
) -> Result<Fetched, FetchError> {
    let name = dl.cache_name();
    let mut with = dl.clone();
    // The cache name must not change when a mirror URL comes first.
    with.file_name = Some(name.clone());
    let dir = match current() {
        None => None,
        Some(Mirror::Url(_)) => {
            let m = current().map(|m| m.location(&name)).unwrap_or_default();
            with.urls.insert(0, m);
            None
        }
        Some(Mirror::Dir(d)) => Some(d.join(&name)),
    };
    let Some(src) = dir else {
        return download::fetch_file_for(
            client, &with, key, dest, opts, extraction, lock, progress,
        )
        .await;
    };
    let mut staged = false;
    if !dest.exists() && src.is_file() {
        progress.message("copying from the mirror");
        stage(&src, dest).await?;
        staged = true;
    }
    let mut r =
        download::fetch_file_for(client, &with, key, dest, opts, extraction, lock, progress).await;
    // A stale file at `dest` was discarded without the mirror being tried.
    if !staged && src.is_file() && !dest.exists() && r.is_err() {
        stage(&src, dest).await?;
        staged = true;
        r = download::fetch_file_for(client, &with, key, dest, opts, extraction, lock, progress)
            .await;
    }
    match r {
        Ok(mut f) => {
            if f.url.is_none() && staged {
                let abs = std::path::absolute(&src).unwrap_or(src);
                f.url = Some(format!("file://{}", abs.display()));
            }
            Ok(f)
        }
        Err(FetchError::AllMirrorsFailed { key, mut failures }) => {
            let reason = if staged {
                "its copy does not match the manifest's or the lock's size/sha256 (discarded)"
            } else {
                "no such file in the mirror folder"
            };
            failures.insert(
                0,
                MirrorFailure {
                    url: src.display().to_string(),
                    reason: reason.into(),
                    unreachable: None,
                },
            );
            Err(FetchError::AllMirrorsFailed { key, failures })
        }
        Err(e) => Err(e),
    }
}

/// Copy `src` to `dest` under a temporary name, then rename (never half-visible).
async fn stage(src: &Path, dest: &Path) -> Result<(), FetchError> {
    let (src, dest) = (src.to_path_buf(), dest.to_path_buf());
    let d2 = dest.clone();
    tokio::task::spawn_blocking(move || -> std::io::Result<()> {
        let parent = dest.parent().unwrap_or(Path::new("."));
        std::fs::create_dir_all(parent)?;
        let tmp = tempfile::Builder::new()
            .prefix(".mirror-")
            .tempfile_in(parent)?;
        std::fs::copy(&src, tmp.path())?;
        tmp.persist(&dest).map_err(|e| e.error)?;
        Ok(())
    })
    .await
    .map_err(|e| FetchError::Io {
        path: d2.clone(),
        source: std::io::Error::other(e.to_string()),
    })?
    .map_err(|source| FetchError::Io { path: d2, source })
}
