//! Making sure a vocabulary is there: [`decide`] picks the cached one, the
//! official asset or training from the cache and the [`VocabSource`], without
//! side effects; [`ensure_vocabulary`] carries it out, serialised between
//! processes by a lock file beside the vocabulary.

use std::path::{Path, PathBuf};

use anyhow::Context;

use super::official::{fetch_official, one_line};
use super::record::{cached, default_path, record_path, VocabRecord};
use super::source::{source, VocabSource};
use super::training::{train, TrainOptions};
use crate::algos::venv::{install_lock, PythonEnv};
use crate::fetch::asset::FetchSettings;
use crate::manifest::algorithms::{lock_path_for, Asset};

/// What [`ensure_vocabulary`] will do, decided from the cache and the source.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum VocabAction {
    /// The cached vocabulary satisfies the source.
    UseCached,
    /// Fetch the official asset; on failure train (`fallback`) or fail.
    Fetch { fallback: bool },
    /// Train, for this reason.
    Train { reason: String },
}

/// The decision, without side effects.
pub fn decide(cached: Option<&VocabRecord>, source: VocabSource, has_asset: bool) -> VocabAction {
    if cached.is_some_and(|r| source.accepts(&r.origin)) {
        return VocabAction::UseCached;
    }
    match (source, has_asset) {
        (VocabSource::Trained, _) => VocabAction::Train {
            reason: "the vocabulary source is `trained`".into(),
        },
        (_, true) => VocabAction::Fetch {
            fallback: source == VocabSource::Auto,
        },
        (VocabSource::Official, false) => VocabAction::Fetch { fallback: false },
        (VocabSource::Auto, false) => VocabAction::Train {
            reason: "the manifest declares no official vocabulary asset".into(),
        },
    }
}

/// Make sure `out` holds a vocabulary the source accepts: the cached one, the
/// official asset, or (source `trained`, or `auto` when the asset cannot be
/// fetched) one trained with `train_opts` in `env`. Serialised between
/// processes by a lock beside `out`.
pub fn ensure_vocabulary(
    env: Option<&PythonEnv>,
    asset: Option<&Asset>,
    out: &Path,
    source: VocabSource,
    settings: &FetchSettings,
    train_opts: &TrainOptions,
    say: &dyn Fn(&str),
) -> anyhow::Result<VocabRecord> {
    if let Some(r) = cached(out).filter(|r| source.accepts(&r.origin)) {
        return Ok(r);
    }
    let dir = out.parent().unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let name = out
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "ORBvoc.txt".into());
    let _lock = install_lock(&dir.join(format!("{name}.lock")))?;
    let current = cached(out);
    let train_now = |reason: String| -> anyhow::Result<VocabRecord> {
        let env = env.context(
            "training a vocabulary needs the ORB-SLAM3 environment (evalctl algorithms install orb_slam3_mono)",
        )?;
        let mut rec = train(env, out, train_opts, say)?;
        rec.fallback_reason = Some(reason);
        crate::fsutil::write_json_atomic(&record_path(out), &rec)?;
        Ok(rec)
    };
    match decide(current.as_ref(), source, asset.is_some()) {
        VocabAction::UseCached => current.context("the cached vocabulary vanished"),
        VocabAction::Train { reason } => {
            say(&format!("training an ORB vocabulary: {reason}"));
            train_now(reason)
        }
        VocabAction::Fetch { fallback } => {
            let asset = asset.context(
                "the vocabulary source is `official` but the algorithm declares no \
                 `orb_vocabulary` asset in algorithms.yaml",
            )?;
            match fetch_official(asset, out, settings, say) {
                Ok(r) => {
                    say(&format!("ORB vocabulary: {}", r.describe()));
                    Ok(r)
                }
                Err(e) if e.downcast_ref::<crate::signals::Interrupted>().is_some() => Err(e),
                Err(e) if fallback => {
                    let reason = one_line(&e);
                    say(&format!(
                        "official ORB vocabulary unavailable ({reason}): training one instead"
                    ));
                    train_now(reason)
                }
                Err(e) => Err(e.context(
                    "fetching the official ORB vocabulary (EVALCTL_VOCAB_SOURCE=auto \
                     trains one instead)",
                )),
            }
        }
    }
}

/// Make sure the default vocabulary exists and is intact for an algorithm
/// with environment `env` and (optionally) an official asset, by the source
/// in effect ([`source()`]).
pub fn ensure(
    env: &PythonEnv,
    asset: Option<&Asset>,
    manifest_dir: &Path,
    say: &dyn Fn(&str),
) -> anyhow::Result<PathBuf> {
    let path = default_path();
    ensure_vocabulary(
        Some(env),
        asset,
        &path,
        source()?,
        &FetchSettings::new(lock_path_for(manifest_dir)),
        &TrainOptions::default(),
        say,
    )?;
    Ok(path)
}

#[cfg(test)]
mod tests {
    use super::super::record::tests::record;
    use super::*;

    #[test]
    fn the_source_decides_between_cache_fetch_and_training() {
        let (off, tr) = (record("official"), record("trained"));
        use VocabSource::*;
        // auto: anything cached; else official when declared; else train.
        assert_eq!(decide(Some(&tr), Auto, true), VocabAction::UseCached);
        assert_eq!(
            decide(None, Auto, true),
            VocabAction::Fetch { fallback: true }
        );
        assert!(
            matches!(decide(None, Auto, false), VocabAction::Train { reason } if reason.contains("no official"))
        );
        // official: only an official cached file; never falls back.
        assert_eq!(decide(Some(&off), Official, true), VocabAction::UseCached);
        assert_eq!(
            decide(Some(&tr), Official, true),
            VocabAction::Fetch { fallback: false }
        );
        assert_eq!(
            decide(None, Official, false),
            VocabAction::Fetch { fallback: false }
        );
        // trained: never fetches.
        assert_eq!(decide(Some(&tr), Trained, true), VocabAction::UseCached);
        assert!(matches!(
            decide(Some(&off), Trained, true),
            VocabAction::Train { .. }
        ));
        assert!(matches!(
            decide(None, Trained, true),
            VocabAction::Train { .. }
        ));
        assert_eq!("trained".parse::<VocabSource>(), Ok(Trained));
        assert_eq!(" official\n".parse::<VocabSource>(), Ok(Official));
        assert_eq!("".parse::<VocabSource>(), Ok(Auto));
        for v in [Auto, Official, Trained] {
            assert_eq!(v.as_str().parse::<VocabSource>(), Ok(v));
        }
        assert!("web"
            .parse::<VocabSource>()
            .unwrap_err()
            .contains("auto, official or trained"));
    }
}
