//! The official vocabulary: the `orb_vocabulary` asset of the algorithm in
//! `algorithms.yaml` (`ORBvoc.txt.tar.gz` of the ORB-SLAM3 repository, a
//! mirror in ORB-SLAM2's), fetched like a dataset archive through
//! [`crate::fetch::asset`] (the `--mirror` first, then the URLs in order,
//! resumable, sha256 from the manifest or trust on first use in
//! `algorithms.lock` beside it; a mismatch is discarded before anything
//! reaches the cache), with a 5 s connect timeout so an offline machine gives
//! up within seconds; extracted as untrusted input ([`crate::archive`]),
//! checked with [`super::VocabInfo::parse`] against the asset's `expect`
//! (k = 10, L = 6). Downloads stay in `<cache>/vocab/downloads/` (re-verified
//! when reused).

use std::path::Path;

use anyhow::{bail, Context};

use super::record::{put, record_for, VocabRecord};
use crate::fetch::asset::FetchSettings;
use crate::manifest::algorithms::Asset;

/// A short one-line reason from a fetch error: per mirror the last error
/// without the URL repeated, mirrors with the same reason grouped.
pub(super) fn one_line(e: &anyhow::Error) -> String {
    if let Some(crate::fetch::FetchError::AllMirrorsFailed { failures, .. }) =
        e.downcast_ref::<crate::fetch::FetchError>()
    {
        if !failures.is_empty() {
            let mut groups: Vec<(String, Vec<&str>)> = Vec::new();
            for f in failures {
                let r = short_reason(&f.reason, &f.url);
                match groups.iter_mut().find(|(g, _)| *g == r) {
                    Some((_, urls)) => urls.push(&f.url),
                    None => groups.push((r, vec![&f.url])),
                }
            }
            return groups
                .iter()
                .map(|(r, urls)| format!("{}: {r}", urls.join(", ")))
                .collect::<Vec<_>>()
                .join("; ");
        }
    }
    format!("{e:#}").replace('\n', " ")
}

/// `gave up after 2 attempts …; last error: request failed: error sending
/// request for url (URL): client error (Connect): dns error: …` → `client
/// error (Connect): dns error: …`.
fn short_reason(reason: &str, url: &str) -> String {
    let r = reason.rsplit("last error: ").next().unwrap_or(reason);
    let r = r.strip_prefix("request failed: ").unwrap_or(r);
    let sending = format!("error sending request for url ({url}): ");
    r.strip_prefix(sending.as_str()).unwrap_or(r).to_string()
}

/// Download the official vocabulary `asset` (verified against the manifest or
/// the lock), extract its member safely, check it and install it as `out`.
/// Nothing reaches `out` unless every check passed.
pub fn fetch_official(
    asset: &Asset,
    out: &Path,
    settings: &FetchSettings,
    say: &dyn Fn(&str),
) -> anyhow::Result<VocabRecord> {
    let dl = asset.download();
    let dir = out.parent().unwrap_or(Path::new("."));
    let dest = dir.join("downloads").join(dl.cache_name());
    let key = asset.pin_key();
    say(&format!(
        "fetching the official ORB vocabulary ({})",
        dl.urls.join(", ")
    ));
    let describe = crate::fetch::asset::Describe {
        label: "ORBvoc.txt.tar.gz",
        update_hint: "evalctl vocab fetch --update-lock",
        what: "the official vocabulary download",
    };
    let (rec, _) =
        crate::fetch::asset::fetch_checked(&dl, &key, &dest, settings, &describe, |f, url| {
            check_official(asset, f, url, dir, out)
        })?;
    Ok(rec)
}

/// Extract, check and install a verified download of the official asset.
fn check_official(
    asset: &Asset,
    fetched: &crate::fetch::Fetched,
    url: Option<String>,
    dir: &Path,
    out: &Path,
) -> anyhow::Result<VocabRecord> {
    let dl = asset.download();
    // Extract the member into a scratch folder beside the cache.
    let scratch = tempfile::Builder::new()
        .prefix(".official-")
        .tempdir_in(dir)
        .with_context(|| format!("cannot create a folder in {}", dir.display()))?;
    let file = match &asset.member {
        Some(m) => {
            let x = scratch.path().join("x");
            crate::archive::extract(
                &fetched.path,
                &x,
                std::slice::from_ref(m),
                &crate::archive::Limits::default(),
            )
            .map_err(|e| anyhow::anyhow!("{}: {e}", fetched.path.display()))?;
            let f = x.join(m);
            if !f.is_file() {
                bail!(
                    "{} ({}) has no member {m:?}",
                    fetched.path.display(),
                    fetched.url.as_deref().unwrap_or("cached download")
                );
            }
            f
        }
        None => fetched.path.clone(),
    };
    let mut rec = record_for(&file, "official", dl.urls.clone())
        .with_context(|| format!("the official vocabulary from {}", fetched.path.display()))?;
    if let Some(e) = asset.expect {
        let i = &rec.info;
        if i.k != e.k || i.levels != e.levels || e.nodes.is_some_and(|n| n != i.nodes) {
            bail!(
                "the official vocabulary has k={} L={} and {} nodes, the manifest expects \
                 k={} L={}{}",
                i.k,
                i.levels,
                i.nodes,
                e.k,
                e.levels,
                e.nodes
                    .map(|n| format!(" and {n} nodes"))
                    .unwrap_or_default()
            );
        }
    }
    rec.url = url;
    rec.archive_sha256 = Some(fetched.sha256.clone());
    put(&file, out, &rec)?;
    Ok(rec)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fetch_failures_shrink_to_one_line() {
        let u = "https://github.com/x/ORBvoc.txt.tar.gz";
        let reason = format!(
            "gave up after 2 attempts without progress; last error: request failed: error \
             sending request for url ({u}): client error (Connect): dns error: no such host"
        );
        assert_eq!(
            short_reason(&reason, u),
            "client error (Connect): dns error: no such host"
        );
        let e = anyhow::Error::from(crate::fetch::FetchError::AllMirrorsFailed {
            key: "assets/x".into(),
            failures: vec![
                crate::fetch::MirrorFailure {
                    url: u.into(),
                    reason: reason.clone(),
                    unreachable: None,
                },
                crate::fetch::MirrorFailure {
                    url: "https://m/ORBvoc.txt.tar.gz".into(),
                    reason: "HTTP 404 Not Found".into(),
                    unreachable: None,
                },
            ],
        });
        assert_eq!(
            one_line(&e),
            format!("{u}: client error (Connect): dns error: no such host; https://m/ORBvoc.txt.tar.gz: HTTP 404 Not Found")
        );
    }
}
