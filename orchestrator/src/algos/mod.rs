//! Algorithms installed locally: what a built-in algorithm needs before its
//! first run ([`prepare`]) — its managed Python environment ([`venv`]) and,
//! for ORB-SLAM3, the ORB vocabulary ([`vocab`]: the official file, an
//! `orb_vocabulary` asset of the algorithm in algorithms.yaml fetched and
//! verified like a dataset, or a trained one).
//! [`vocabulary_binding`] names the file a run will read by its sha256, for
//! the run key, and hands path and digest to the runner.
//!
//! This file uses [`venv`] and [`vocab`]; they never use it.

pub mod venv;
pub mod vocab;

use std::path::{Path, PathBuf};

use anyhow::Context;

use crate::manifest::algorithms::Algorithm;
use crate::store::Invocation;

pub use venv::{base_python, ensure_env, env_for_algorithm, env_for_runner_dir, PythonEnv};
// The cache root moved to `crate::cache`; re-exported for existing callers.
pub use crate::cache::cache_root;

/// Make the host files an image's build context copies from the cache
/// (`host_files` of `dockerfiles/IMAGE/context.yaml`) when evalctl can make
/// them: today the ORB vocabulary ([`vocab::default_path`]), made as
/// `evalctl vocab ensure` makes it — the official file through the first
/// algorithm of the manifest that declares an `orb_vocabulary` asset, else
/// (source `auto`, GitHub unreachable) one trained in that algorithm's
/// environment. `evalctl images build` and the docker executor call this
/// before they assemble the context, so building an image never asks for a
/// manual step first. Other missing host files are left to the context's own
/// error, which carries the file's hint.
pub fn ensure_image_host_files(
    manifest: &crate::manifest::algorithms::AlgorithmsManifest,
    manifest_dir: &Path,
    context: &str,
    say: &dyn Fn(&str),
) -> anyhow::Result<()> {
    let spec_path = crate::manifest::find(manifest_dir, &Path::new("dockerfiles").join(context))
        .join("context.yaml");
    if !spec_path.is_file() {
        return Ok(());
    }
    let spec: crate::images::context::ContextSpec = crate::manifest::load_yaml(&spec_path)?;
    let vocabulary = vocab::default_path();
    for hf in &spec.host_files {
        let path = crate::cache::cache_root().join(&hf.cache);
        if path != vocabulary || vocab::cached(&path).is_some() {
            continue;
        }
        let (name, algo) = manifest
            .algorithms
            .iter()
            .find(|(_, a)| a.vocabulary_asset().is_some())
            .with_context(|| {
                format!(
                    "image {context} needs the ORB vocabulary {} and no algorithm of the manifest                      declares an `orb_vocabulary` asset to make it from",
                    path.display()
                )
            })?;
        say(&format!(
            "image {context} needs the ORB vocabulary: making it as `evalctl vocab ensure --algo {name}` does"
        ));
        let source = vocab::source()?;
        let env = env_for_algorithm(algo, manifest_dir);
        if source != vocab::VocabSource::Official {
            if let Some(env) = &env {
                ensure_env(env, say)?;
            }
        }
        vocab::ensure_vocabulary(
            env.as_ref(),
            algo.vocabulary_asset(),
            &path,
            source,
            &vocab::FetchSettings::new(crate::manifest::algorithms::lock_path_for(manifest_dir)),
            &vocab::TrainOptions::default(),
            say,
        )
        .with_context(|| format!("making the ORB vocabulary image {context} needs"))?;
    }
    Ok(())
}

/// Does the algorithm read an ORB vocabulary? Those that declare an
/// `orb_vocabulary` asset, and those run by the ORB-SLAM3 runner
/// (`runners/orb_slam3/`, managed environment `orb_slam3`).
pub fn needs_vocabulary(algo: &Algorithm, manifest_dir: &Path) -> bool {
    algo.vocabulary_asset().is_some()
        || env_for_algorithm(algo, manifest_dir).is_some_and(|e| e.name == "orb_slam3")
}

/// The vocabulary a local run will read, bound at planning time.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct VocabularyBinding {
    /// The file, as the runner resolves it ([`vocab::runner_vocabulary`]).
    pub path: PathBuf,
    /// Its sha256; `None` when it does not exist yet (a `--dry-run` before
    /// the first install).
    pub sha256: Option<String>,
}

impl VocabularyBinding {
    /// The part of the build identity: `vocabulary:sha256:<hex>` or
    /// `vocabulary:missing`.
    pub fn identity(&self) -> String {
        match &self.sha256 {
            Some(d) => format!("vocabulary:sha256:{d}"),
            None => "vocabulary:missing".to_string(),
        }
    }

    /// Hand the file to the runner explicitly: `EVALCTL_ORB_VOCAB` (the path)
    /// and `EVALCTL_ORB_VOCAB_SHA256` (checked by the runner before loading,
    /// so a vocabulary replaced between planning and execution fails the run
    /// instead of producing results under the wrong key). Not in the key:
    /// the path is machine-specific, the digest is in the build identity.
    pub fn apply(&self, invocation: &mut Invocation) {
        if let Invocation::Local { env, .. } = invocation {
            env.insert(
                "EVALCTL_ORB_VOCAB".into(),
                std::path::absolute(&self.path)
                    .unwrap_or_else(|_| self.path.clone())
                    .display()
                    .to_string(),
            );
            if let Some(d) = &self.sha256 {
                env.insert("EVALCTL_ORB_VOCAB_SHA256".into(), d.clone());
            }
        }
    }
}

/// The vocabulary a local run of `algo` with `parameters` will read, or
/// `None` for runs that read none and for docker runs (their image holds the
/// vocabulary, so the image digest covers it). `invocation` is the resolved
/// one of [`crate::exec::Executor::prepare`].
pub fn vocabulary_binding(
    algo: &Algorithm,
    parameters: &std::collections::BTreeMap<String, serde_json::Value>,
    invocation: &Invocation,
) -> Option<VocabularyBinding> {
    let Invocation::Local { command, env } = invocation else {
        return None;
    };
    // The command is resolved (absolute runner path): its folder is the runner's.
    let runner_dir = Path::new(command.first()?).parent()?;
    let orb_runner = env_for_runner_dir(runner_dir).is_some_and(|e| e.name == "orb_slam3");
    if !(orb_runner || algo.vocabulary_asset().is_some()) {
        return None;
    }
    let path = vocab::runner_vocabulary(parameters, env);
    let sha256 = crate::fetch::hash::sha256_file_memoized(&path).ok();
    Some(VocabularyBinding { path, sha256 })
}

/// Everything a built-in algorithm needs before its first run: its Python
/// environment and, for ORB-SLAM3, a vocabulary (official asset or trained,
/// by [`vocab::source`](mod@vocab::source)). A no-op for algorithms without a managed
/// environment. Safe to call from several processes.
pub fn prepare(
    name: &str,
    algo: &Algorithm,
    manifest_dir: &Path,
    say: &dyn Fn(&str),
) -> anyhow::Result<()> {
    let Some(env) = env_for_algorithm(algo, manifest_dir) else {
        return Ok(());
    };
    ensure_env(&env, say).with_context(|| format!("installing algorithm {name}"))?;
    if needs_vocabulary(algo, manifest_dir) {
        let env_map = algo
            .local
            .as_ref()
            .map(|l| l.env.clone())
            .unwrap_or_default();
        let path = vocab::runner_vocabulary(&algo.parameters, &env_map);
        if path != vocab::default_path() {
            // The user chose the file (parameter or EVALCTL_ORB_VOCAB): check it, keep it.
            let info = vocab::VocabInfo::parse(&path)
                .with_context(|| format!("the vocabulary of {name}"))?;
            say(&format!(
                "{name}: vocabulary {} (k={} L={}, chosen by the `vocabulary` parameter or EVALCTL_ORB_VOCAB)",
                path.display(),
                info.k,
                info.levels
            ));
            return Ok(());
        }
        vocab::ensure(&env, algo.vocabulary_asset(), manifest_dir, say)
            .with_context(|| format!("preparing the vocabulary of {name}"))?;
    }
    Ok(())
}
