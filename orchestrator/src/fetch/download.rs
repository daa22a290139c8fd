//! One file from a list of mirrors: resumable, checksummed, never half-visible.
//!
//! The data streams into `<name>.part`; beside it `<name>.part.json` holds the
//! validators of the response the part came from (URL, strong ETag,
//! Last-Modified, total length). A later attempt — after a cut connection, a
//! stall, a Ctrl-C or a SIGKILL — sends `Range: bytes=<len>-` with `If-Range:
//! <validator>` (RFC 9110 §13.1.5), so the server either continues the *same*
//! representation (206) or sends the whole new one (200), never a mix:
//!
//! | response | action |
//! |---|---|
//! | 206, Content-Range starts at our length | append |
//! | 206 starting elsewhere | truncate, restart |
//! | 200 while resuming (Range ignored, or validators changed) | truncate, restart cleanly |
//! | 416 | the part is complete if its length is the recorded total, else restart |
//! | 404 / other 4xx | next mirror |
//! | 5xx / 429 / connection error / stall (no byte for `stall_timeout`) | retry with exponential backoff and full jitter, then next mirror |
//!
//! Retries are counted only while no progress is made: an attempt that
//! delivered *new* bytes — the part grew beyond the longest prefix this mirror
//! had reached — resets the counter, so a link that keeps cutting but keeps
//! moving finishes (curl's `--retry` counts every failure; we do not on purpose).
//! A restart from byte 0 (a server that ignores Range answers a resumed request
//! with 200) that breaks again before that point is no progress. And every
//! mirror may send at most [`FetchOptions::max_transfer_factor`] (3) × the
//! file's size for it, over all attempts: a Range-ignoring mirror that cuts
//! later each time still ends, with an error naming it, and the next mirror is
//! tried. A mirror that answers a resumed request with the whole unchanged
//! file (same validators) is named in one warning line ("does not honour
//! Range").
//!
//! A mirror whose host name does not resolve or which refuses the connection
//! is not retried: the host is marked for the batch ([`super::hosts`]) and
//! the next mirror tried at once. A mirror that served wrong bytes (digest or
//! size mismatch) is named in one warning line with both digests, even when a
//! later mirror then serves the right ones.
//!
//! sha256 is computed while streaming ([`super::hash`]). When resuming, the
//! bytes already in the part are hashed first — from the in-memory hasher when
//! this process wrote them, from disk otherwise (after a restart). The
//! finished digest is checked against the manifest's `sha256`, else against
//! `datasets.lock` (trust on first use). A mismatch deletes the part — nothing
//! ever appears at the final path unverified — and the next mirror is tried;
//! the final error names the expected and the actual digest.
//!
//! **The pipeline** (figures: docs/benchmarks.md). Receiving (hyper, on the
//! download's own thread), hashing and writing cost similar CPU per byte, so
//! they run on three threads: the receive loop here, and the hashing and
//! writing threads of `super::sink::Sink`.

use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::Duration;

use futures_util::StreamExt;
use reqwest::header::{HeaderMap, CONTENT_RANGE, ETAG, IF_RANGE, LAST_MODIFIED, RANGE};
use reqwest::StatusCode;
use serde::{Deserialize, Serialize};

use super::error::{FetchError, MirrorFailure};
use super::hash::{hash_file, Sha256Stream};
use super::options::FetchOptions;
use super::pins::{Pin, Pins};
use super::progress::Progress;
use super::sink::Sink;
use crate::manifest::datasets::Download;

/// A file that is complete and verified at its final path.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Fetched {
    pub path: PathBuf,
    pub size: u64,
    pub sha256: String,
    /// The mirror it came from (`None` when it was already present).
    pub url: Option<String>,
}

/// The sidecar of a `.part`: what the partial bytes are a prefix of.
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize)]
struct PartMeta {
    url: String,
    etag: Option<String>,
    last_modified: Option<String>,
    total: Option<u64>,
}

/// An attempt's outcome on one mirror.
enum AttemptError {
    /// Give this mirror up.
    Mirror(String),
    /// Give this mirror up: its host cannot be reached (now marked for the batch).
    Unreachable(super::hosts::Unreachable, String),
    /// Stop everything (local I/O, no space).
    Fatal(FetchError),
}

pub(crate) fn part_path(dest: &Path) -> PathBuf {
    let mut s = dest.as_os_str().to_owned();
    s.push(".part");
    PathBuf::from(s)
}

pub(crate) fn meta_path(dest: &Path) -> PathBuf {
    let mut s = dest.as_os_str().to_owned();
    s.push(".part.json");
    PathBuf::from(s)
}

/// Where the digest a file must have comes from.
#[derive(Debug, Clone)]
pub(crate) enum Expected {
    Manifest(String),
    Lock(Pin),
    /// Nothing known yet: trust on first use.
    None,
}

/// Fetch `dl` to `dest` (verified), trying its mirrors in order; `key`
/// identifies the file in `datasets.lock`. The free-space check counts
/// `extraction`, what extracting it will need. Callers go through
/// [`super::route::fetch_file_for`] (the `--mirror` hook) or
/// [`super::route::fetch_file`], which estimates the extraction.
#[allow(clippy::too_many_arguments)]
pub(crate) async fn fetch_file_for(
    client: &reqwest::Client,
    dl: &Download,
    key: &str,
    dest: &Path,
    opts: &FetchOptions,
    extraction: &super::space::Extraction,
    lock: &Mutex<Pins>,
    progress: &dyn Progress,
) -> Result<Fetched, FetchError> {
    let io = |path: &Path, e: std::io::Error| FetchError::Io {
        path: path.to_path_buf(),
        source: e,
    };
    if let Some(dir) = dest.parent() {
        std::fs::create_dir_all(dir).map_err(|e| io(dir, e))?;
    }
    let expected = {
        let l = lock.lock().map_err(|_| FetchError::Poisoned)?;
        match (&dl.sha256, l.get(key)) {
            (Some(s), _) => Expected::Manifest(s.to_ascii_lowercase()),
            (None, Some(e)) if !opts.update_lock => Expected::Lock(e.clone()),
            _ => Expected::None,
        }
    };

    // Already downloaded by an earlier run: re-verify rather than trust the name.
    if dest.exists() {
        progress.message("verifying");
        let (h, size) = hash_file(dest, None).map_err(|e| io(dest, e))?;
        let digest = h.finish_hex();
        if check(&expected, dl.size, size, &digest).is_ok() {
            if matches!(expected, Expected::None) {
                record_lock(lock, key, size, &digest, None)?;
            }
            progress.set_total(Some(size));
            progress.set_position(size);
            return Ok(Fetched {
                path: dest.to_path_buf(),
                size,
                sha256: digest,
                url: None,
            });
        }
        // A stale or foreign file: replace it by a verified download.
        std::fs::remove_file(dest).map_err(|e| io(dest, e))?;
    }

    let mut failures = Vec::new();
    // In-memory hash of the part's prefix, so resuming after a cut does not re-read the disk.
    let mut cached: Option<(Sha256Stream, u64)> = None;
    for url in &dl.urls {
        // A host found unreachable earlier in this batch is not asked again.
        if let Some(u) = opts.hosts.check(url) {
            failures.push(MirrorFailure {
                url: url.clone(),
                reason: format!("skipped: {u} (found earlier in this batch)"),
                unreachable: Some(u),
            });
            continue;
        }
        match fetch_from_mirror(client, url, dest, opts, extraction, progress, &mut cached).await {
            Ok((hasher, size)) => {
                let digest = hasher.finish_hex();
                cached = None;
                match check(&expected, dl.size, size, &digest) {
                    Ok(()) => {
                        let part = part_path(dest);
                        std::fs::rename(&part, dest).map_err(|e| io(&part, e))?;
                        let _ = std::fs::remove_file(meta_path(dest));
                        if !matches!(expected, Expected::Manifest(_)) {
                            record_lock(lock, key, size, &digest, Some(url))?;
                        }
                        return Ok(Fetched {
                            path: dest.to_path_buf(),
                            size,
                            sha256: digest,
                            url: Some(url.clone()),
                        });
                    }
                    Err(reason) => {
                        discard_part(dest);
                        // Said even when a later mirror serves the right bytes.
                        progress.warn(&format!("{url} served wrong bytes for {key}: {reason}"));
                        failures.push(MirrorFailure {
                            url: url.clone(),
                            reason,
                            unreachable: None,
                        });
                    }
                }
            }
            Err(AttemptError::Fatal(e)) => return Err(e),
            Err(AttemptError::Mirror(reason)) => {
                failures.push(MirrorFailure {
                    url: url.clone(),
                    reason,
                    unreachable: None,
                });
                cached = None;
            }
            Err(AttemptError::Unreachable(u, reason)) => {
                failures.push(MirrorFailure {
                    url: url.clone(),
                    reason,
                    unreachable: Some(u),
                });
                cached = None;
            }
        }
    }
    Err(FetchError::AllMirrorsFailed {
        key: key.to_string(),
        failures,
    })
}

fn record_lock(
    lock: &Mutex<Pins>,
    key: &str,
    size: u64,
    digest: &str,
    url: Option<&String>,
) -> Result<(), FetchError> {
    let mut l = lock.lock().map_err(|_| FetchError::Poisoned)?;
    let path = l.path().to_path_buf();
    l.record(
        key,
        Pin {
            size,
            sha256: digest.to_string(),
            url: url.cloned(),
        },
    )
    .map_err(|source| FetchError::Io { path, source })
}

/// Compare a finished download with what it must be; the error text names both digests.
fn check(
    expected: &Expected,
    manifest_size: Option<u64>,
    size: u64,
    digest: &str,
) -> Result<(), String> {
    if let Some(s) = manifest_size {
        if s != size {
            return Err(format!(
                "size mismatch: manifest says {s} bytes, got {size} (sha256 {digest})"
            ));
        }
    }
    match expected {
        Expected::Manifest(want) if want != digest => Err(format!(
            "sha256 mismatch: expected {want} (manifest), actual {digest}; the data was discarded"
        )),
        Expected::Lock(e) if e.sha256 != digest || e.size != size => Err(format!(
            "sha256 mismatch: expected {} ({} bytes, datasets.lock), actual {digest} ({size} bytes); \
             the data was discarded (pass --update-lock to accept a changed upstream)",
            e.sha256, e.size
        )),
        _ => Ok(()),
    }
}

fn discard_part(dest: &Path) {
    let _ = std::fs::remove_file(part_path(dest));
    let _ = std::fs::remove_file(meta_path(dest));
}

fn read_meta(dest: &Path) -> Option<PartMeta> {
    let text = std::fs::read_to_string(meta_path(dest)).ok()?;
    serde_json::from_str(&text).ok()
}

/// Exponential backoff with full jitter (AWS architecture blog, "Exponential
/// Backoff and Jitter"): sleep uniform in [0, min(cap, base·2^n)].
fn backoff(opts: &FetchOptions, n: u32) -> Duration {
    let base = opts.backoff_base.as_secs_f64();
    let cap = opts.backoff_cap.as_secs_f64().max(base);
    let ceiling = (base * 2f64.powi(n.min(20) as i32)).min(cap);
    let jitter: f64 = rand::random::<f64>();
    Duration::from_secs_f64(ceiling * (0.5 + 0.5 * jitter))
}

fn header_str(h: &HeaderMap, name: reqwest::header::HeaderName) -> Option<String> {
    h.get(name)
        .and_then(|v| v.to_str().ok())
        .map(str::to_string)
}

/// `Content-Range: bytes a-b/total` → (a, total).
fn parse_content_range(v: &str) -> Option<(u64, Option<u64>)> {
    let rest = v.trim().strip_prefix("bytes ")?;
    let (range, total) = rest.split_once('/')?;
    let (a, _b) = range.split_once('-')?;
    let total = if total.trim() == "*" {
        None
    } else {
        Some(total.trim().parse().ok()?)
    };
    Some((a.trim().parse().ok()?, total))
}

/// Download from one mirror until complete; returns the hasher over the whole file and its size.
async fn fetch_from_mirror(
    client: &reqwest::Client,
    url: &str,
    dest: &Path,
    opts: &FetchOptions,
    extraction: &super::space::Extraction,
    progress: &dyn Progress,
    cached: &mut Option<(Sha256Stream, u64)>,
) -> Result<(Sha256Stream, u64), AttemptError> {
    let part = part_path(dest);
    let fatal_io = |path: &Path, e: std::io::Error| {
        AttemptError::Fatal(FetchError::Io {
            path: path.to_path_buf(),
            source: e,
        })
    };
    let mut failures_without_progress: u32 = 0;
    let mut last_error = String::new();
    // Progress means new bytes beyond the longest prefix reached so far: a
    // restart from byte 0 (Range ignored) that cuts again before that point
    // has delivered nothing new.
    let mut best: u64 = 0;
    // Body bytes received from this mirror for this file, over all attempts,
    // bounded by `max_transfer_factor` × the file's size.
    let mut transferred: u64 = 0;
    // Resumed requests this mirror answered with the whole file.
    let mut range_ignored: u32 = 0;
    let factor = opts.max_transfer_factor.max(1.0);
    let no_range = |n: u32| {
        if n > 0 {
            format!(
                "; {url} does not honour Range (it answered {n} resumed request(s) with the whole file)"
            )
        } else {
            String::new()
        }
    };
    loop {
        if failures_without_progress > opts.retries {
            return Err(AttemptError::Mirror(format!(
                "gave up after {} attempts without new bytes; last error: {last_error}{}",
                failures_without_progress,
                no_range(range_ignored)
            )));
        }
        if failures_without_progress > 0 {
            tokio::time::sleep(backoff(opts, failures_without_progress - 1)).await;
        }
        // What we have: the part's length on disk, and the validators it came with.
        let meta = read_meta(dest);
        let mut offset = match (&meta, std::fs::metadata(&part)) {
            (Some(_), Ok(m)) => m.len(),
            _ => 0,
        };
        let validator = meta
            .as_ref()
            .and_then(|m| m.etag.clone().or_else(|| m.last_modified.clone()));
        if offset > 0 && validator.is_none() {
            // Without a validator a resumed range could splice two versions: restart.
            offset = 0;
        }
        best = best.max(offset);
        let mut req = client.get(url);
        if offset > 0 {
            req = req.header(RANGE, format!("bytes={offset}-"));
            if let Some(v) = &validator {
                req = req.header(IF_RANGE, v.as_str());
            }
        }
        let resp = match tokio::time::timeout(opts.stall_timeout, req.send()).await {
            Err(_) => {
                last_error = format!("no response headers within {:?}", opts.stall_timeout);
                failures_without_progress += 1;
                continue;
            }
            Ok(Err(e)) => {
                let chain = error_chain(&e);
                if let Some(problem) = super::hosts::classify(&e) {
                    // Not transient: no retry here, and none for the batch's
                    // other files on this host.
                    let reason = format!("request failed: {chain}");
                    let u = match opts.hosts.mark(url, problem) {
                        Some(u) => {
                            progress.warn(&format!(
                                "{u} ({}); its other downloads in this batch are skipped",
                                root_cause(&e)
                            ));
                            u
                        }
                        None => match opts.hosts.check(url) {
                            Some(u) => u,
                            None => return Err(AttemptError::Mirror(reason)),
                        },
                    };
                    let reason = format!("{u}: {reason}");
                    return Err(AttemptError::Unreachable(u, reason));
                }
                last_error = format!("request failed: {chain}");
                failures_without_progress += 1;
                continue;
            }
            Ok(Ok(r)) => r,
        };
        let status = resp.status();
        let headers = resp.headers().clone();
        let etag = header_str(&headers, ETAG).filter(|e| !e.starts_with("W/"));
        let last_modified = header_str(&headers, LAST_MODIFIED);
        let total: Option<u64>;
        match status {
            StatusCode::PARTIAL_CONTENT if offset > 0 => {
                let cr = header_str(&headers, CONTENT_RANGE).and_then(|v| parse_content_range(&v));
                match cr {
                    Some((start, t)) if start == offset => total = t,
                    _ => {
                        // A range we did not ask for: start over cleanly.
                        discard_part(dest);
                        *cached = None;
                        last_error = "206 with an unexpected Content-Range".into();
                        failures_without_progress += 1;
                        continue;
                    }
                }
            }
            StatusCode::OK | StatusCode::PARTIAL_CONTENT => {
                // 200 while resuming: the server ignored Range or If-Range failed
                // (the representation changed). Either way the part is worthless.
                if offset > 0 {
                    progress.message("server restarted the transfer");
                    // Same validators as the part: the representation did not
                    // change, the server ignored our Range.
                    let same = meta.as_ref().is_some_and(|m| {
                        (m.etag.is_some() && m.etag == etag)
                            || (m.etag.is_none()
                                && m.last_modified.is_some()
                                && m.last_modified == last_modified)
                    });
                    if same {
                        range_ignored += 1;
                        if range_ignored == 1 {
                            progress.warn(&format!(
                                "{url} does not honour Range: a resumed download of {} restarts from byte 0 \
                                 (at most {factor}× its size is transferred from it)",
                                dest.file_name().map(|n| n.to_string_lossy()).unwrap_or_default()
                            ));
                        }
                    }
                }
                offset = 0;
                *cached = None;
                total = resp.content_length();
            }
            StatusCode::RANGE_NOT_SATISFIABLE => {
                // Our part already holds the whole representation (we were killed
                // between the last byte and the rename): finish it.
                if offset > 0 && meta.as_ref().and_then(|m| m.total) == Some(offset) {
                    return match cached.take() {
                        Some((h, n)) if n == offset => Ok((h, n)),
                        _ => hash_file(&part, None).map_err(|e| fatal_io(&part, e)),
                    };
                }
                discard_part(dest);
                *cached = None;
                last_error = "416 Range Not Satisfiable".into();
                failures_without_progress += 1;
                continue;
            }
            s if s.is_server_error()
                || s == StatusCode::TOO_MANY_REQUESTS
                || s == StatusCode::REQUEST_TIMEOUT =>
            {
                last_error = format!("HTTP {s}");
                failures_without_progress += 1;
                continue;
            }
            s => return Err(AttemptError::Mirror(format!("HTTP {s}"))),
        }

        // Free space for the rest of the file and its extraction, with a margin.
        if let Some(t) = total {
            let dir = dest.parent().unwrap_or(Path::new("."));
            super::space::check_download(dir, t.saturating_sub(offset), t, extraction)
                .map_err(AttemptError::Fatal)?;
        }

        let new_meta = PartMeta {
            url: url.to_string(),
            etag,
            last_modified,
            total,
        };
        // The validators go to disk before the first byte, so a SIGKILL leaves a resumable pair.
        if offset == 0 || meta.as_ref() != Some(&new_meta) {
            let mp = meta_path(dest);
            crate::fsutil::write_json_atomic(&mp, &new_meta).map_err(|e| fatal_io(&mp, e))?;
        }

        let hasher = match cached.take() {
            Some((h, n)) if n == offset => h,
            _ if offset == 0 => Sha256Stream::new(),
            _ => {
                progress.message("hashing the partial file");
                let (h, n) = hash_file(&part, Some(offset)).map_err(|e| fatal_io(&part, e))?;
                if n != offset {
                    discard_part(dest);
                    failures_without_progress += 1;
                    continue;
                }
                h
            }
        };
        let mut raw_file = std::fs::OpenOptions::new()
            .create(true)
            .write(true)
            .truncate(false)
            .open(&part)
            .map_err(|e| fatal_io(&part, e))?;
        raw_file.set_len(offset).map_err(|e| fatal_io(&part, e))?;
        use std::io::Seek;
        raw_file
            .seek(std::io::SeekFrom::Start(offset))
            .map_err(|e| fatal_io(&part, e))?;
        progress.set_total(total);
        progress.set_position(offset);
        progress.message("");

        let sink = Sink::start(raw_file, offset, hasher);
        let start_offset = offset;
        let mut received = offset;
        let budget = total.map(|t| (t as f64 * factor).ceil() as u64);
        let mut over_budget = false;
        let mut stream = resp.bytes_stream();
        let outcome: Result<(), String> = loop {
            match tokio::time::timeout(opts.stall_timeout, stream.next()).await {
                Err(_) => break Err(format!("stalled: no data for {:?}", opts.stall_timeout)),
                Ok(None) => break Ok(()),
                Ok(Some(Err(e))) => {
                    break Err(format!(
                        "connection broke at byte {received}: {}",
                        error_chain(&e)
                    ))
                }
                Ok(Some(Ok(chunk))) => {
                    if let Some(t) = total {
                        if received + chunk.len() as u64 > t {
                            break Err(format!("server sent more than the announced {t} bytes"));
                        }
                    }
                    if let Some(b) = budget {
                        if transferred + chunk.len() as u64 > b {
                            over_budget = true;
                            break Err(String::new());
                        }
                    }
                    transferred += chunk.len() as u64;
                    received += chunk.len() as u64;
                    if !sink.send(chunk).await {
                        break Ok(()); // the writer failed; its error is reported below
                    }
                    progress.set_position(received);
                }
            }
        };
        drop(stream);
        let (hasher, written) = sink.finish().await.map_err(|e| fatal_io(&part, e))?;
        if start_offset + written != received {
            return Err(fatal_io(
                &part,
                std::io::Error::other(format!(
                    "internal: received {} bytes but wrote {written}",
                    received - start_offset
                )),
            ));
        }
        offset = received;
        if over_budget {
            // The part stays (a later run may resume it from a better mirror).
            *cached = Some((hasher, offset));
            return Err(AttemptError::Mirror(format!(
                "transferred {transferred} bytes for a {}-byte file without finishing it, \
                 the limit of {factor}× its size (--max-transfer-factor){}",
                total.unwrap_or(0),
                no_range(range_ignored)
            )));
        }
        match outcome {
            Ok(()) => match total {
                Some(t) if offset != t => {
                    last_error = format!("connection closed at byte {offset} of {t}");
                }
                _ => return Ok((hasher, offset)),
            },
            Err(m) => last_error = m,
        }
        // Keep the hash of what is on disk for the next attempt.
        *cached = Some((hasher, offset));
        if offset > best {
            best = offset;
            failures_without_progress = 1; // new bytes: back to the shortest backoff
        } else {
            failures_without_progress += 1;
        }
    }
}

/// The innermost error of a chain ("Connection refused (os error 111)").
fn root_cause(e: &dyn std::error::Error) -> String {
    let mut cur = e;
    while let Some(c) = cur.source() {
        cur = c;
    }
    cur.to_string()
}

fn error_chain(e: &dyn std::error::Error) -> String {
    let mut s = e.to_string();
    let mut cur = e.source();
    while let Some(c) = cur {
        s.push_str(": ");
        s.push_str(&c.to_string());
        cur = c.source();
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn content_range_parses() {
        assert_eq!(
            parse_content_range("bytes 10-99/100"),
            Some((10, Some(100)))
        );
        assert_eq!(parse_content_range("bytes 10-99/*"), Some((10, None)));
        assert_eq!(parse_content_range("items 1-2/3"), None);
    }

    #[test]
    fn check_names_both_digests() {
        let e = check(&Expected::Manifest("aa".into()), None, 3, "bb").expect_err("mismatch");
        assert!(e.contains("expected aa") && e.contains("actual bb"), "{e}");
        assert!(check(&Expected::None, Some(4), 3, "bb").is_err());
        assert!(check(&Expected::None, Some(3), 3, "bb").is_ok());
    }

    #[test]
    fn backoff_grows_and_is_capped() {
        let o = FetchOptions {
            backoff_base: Duration::from_millis(100),
            backoff_cap: Duration::from_secs(1),
            ..FetchOptions::default()
        };
        for _ in 0..20 {
            let b0 = backoff(&o, 0);
            assert!(b0 >= Duration::from_millis(50) && b0 <= Duration::from_millis(100));
            assert!(backoff(&o, 10) <= Duration::from_secs(1));
            assert!(backoff(&o, 10) >= Duration::from_millis(500));
        }
    }
}
