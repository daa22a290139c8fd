//! Stage 1 of a batch: resolve what the arguments name — the manifests,
//! algorithm groups into their members, a dataset alias into the dataset's
//! own name, and the engine each algorithm runs on. Reads manifests only:
//! nothing is fetched, installed or written here, so a bad argument fails
//! before any work starts.

use std::path::{Path, PathBuf};

use super::args::RunArgs;
use crate::manifest::algorithms::{AlgorithmsManifest, Engine};
use crate::manifest::datasets::DatasetsManifest;

/// Where the dataset manifest of a batch is.
#[derive(Debug, Clone)]
pub enum DatasetsManifestAt {
    /// `datasets.yaml` beside the algorithm manifest, if there is one
    /// (`evalctl run`, `evalctl nightly`); without it, sequences are found
    /// on disk as they are.
    BesideAlgorithms,
    /// This file, which must exist (`evalctl demo`, which fetches its sequence).
    File(PathBuf),
}

/// A batch's arguments with every name resolved.
pub struct Resolved {
    /// The arguments, with `algo` holding each group's members (each
    /// algorithm once) and `dataset` the dataset's own name, which names its
    /// folder, its runs and its results.
    pub args: RunArgs,
    pub manifest: AlgorithmsManifest,
    /// The absolute folder of the algorithm manifest, against which the
    /// algorithms' relative paths resolve.
    pub manifest_dir: PathBuf,
    pub datasets: Option<DatasetsManifest>,
    /// The engine of each algorithm of `args.algo`, in that order, each one
    /// the algorithm supports.
    pub engines: Vec<(String, Engine)>,
    /// The absolute results root.
    pub results: PathBuf,
}

/// Resolve `a` (see the module documentation).
pub fn resolve(mut a: RunArgs, datasets_at: DatasetsManifestAt) -> anyhow::Result<Resolved> {
    let manifest = AlgorithmsManifest::load(&a.manifest)?;
    // Groups (`--algo orb_slam2`) become their members; `--algo a,a` must not
    // plan the same run directory twice.
    a.algo = manifest.expand(&a.algo).map_err(anyhow::Error::msg)?;
    let manifest_dir = a
        .manifest
        .parent()
        .map(|p| {
            if p.as_os_str().is_empty() {
                Path::new(".")
            } else {
                p
            }
        })
        .unwrap_or(Path::new("."));
    let manifest_dir =
        std::path::absolute(manifest_dir).unwrap_or_else(|_| manifest_dir.to_path_buf());
    // An alias (`--dataset tum`) becomes the dataset's own name.
    let datasets_yaml = match datasets_at {
        DatasetsManifestAt::BesideAlgorithms => {
            Some(manifest_dir.join("datasets.yaml")).filter(|p| p.is_file())
        }
        DatasetsManifestAt::File(p) => Some(p),
    };
    let datasets = match datasets_yaml {
        Some(p) => {
            let dm = DatasetsManifest::load(&p)?;
            a.dataset = dm.canonical_name(&a.dataset);
            Some(dm)
        }
        None => None,
    };
    if a.trials == 0 {
        anyhow::bail!("--trials must be at least 1");
    }
    let engines = engines(&a, &manifest)?;
    let results = std::path::absolute(&a.results).unwrap_or_else(|_| a.results.clone());
    Ok(Resolved {
        args: a,
        manifest,
        manifest_dir,
        datasets,
        engines,
        results,
    })
}

/// The engine of each algorithm (`--executor`, or with `auto` the first of
/// its `executors`), checked against what its manifest entry supports.
fn engines(a: &RunArgs, manifest: &AlgorithmsManifest) -> anyhow::Result<Vec<(String, Engine)>> {
    let mut out = Vec::new();
    for name in &a.algo {
        let algo = manifest.get(name).map_err(anyhow::Error::msg)?;
        let engine = a.executor.engine_for(algo);
        if !algo.supports(engine) {
            anyhow::bail!(
                "algorithm {name:?} does not support the {engine} executor (its executors: {}); \
                 choose --executor {}",
                algo.executors
                    .iter()
                    .map(|e| e.to_string())
                    .collect::<Vec<_>>()
                    .join(", "),
                algo.executors
                    .first()
                    .map_or("local".to_string(), |e| e.to_string())
            );
        }
        out.push((name.clone(), engine));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::batch::args::SlurmArgs;
    use crate::exec::ExecutorKind;

    const ALGORITHMS: &str = "algorithms:\n  a:\n    description: x\n    sensor: mono\n    \
        executors: [local]\n    local: {command: [/bin/true]}\n  b:\n    description: y\n    \
        sensor: mono\n    executors: [docker, local]\n    local: {command: [/bin/true]}\n    \
        docker: {image: some/image}\ngroups:\n  both: [a, b]\n";

    fn args(dir: &Path, algo: &[&str], executor: ExecutorKind) -> RunArgs {
        RunArgs {
            algo: algo.iter().map(|s| s.to_string()).collect(),
            dataset: "tum".into(),
            sequences: Vec::new(),
            exclude: Vec::new(),
            tags: Vec::new(),
            trials: 2,
            jobs: 1,
            executor,
            results: dir.join("results"),
            data_root: dir.join("data"),
            manifest: dir.join("algorithms.yaml"),
            force: false,
            retry_failed: false,
            dry_run: false,
            slurm: SlurmArgs::default(),
        }
    }

    /// Groups become their members once each, an alias the dataset's own
    /// name, and each algorithm gets the engine `auto` picks for it; a bad
    /// argument is an error before any stage does work.
    #[test]
    fn names_resolve_and_bad_arguments_fail_first() {
        let d = tempfile::tempdir().expect("tempdir");
        let dir = d.path();
        std::fs::write(dir.join("algorithms.yaml"), ALGORITHMS).expect("write");
        std::fs::copy(
            Path::new(env!("CARGO_MANIFEST_DIR")).join("../datasets.yaml"),
            dir.join("datasets.yaml"),
        )
        .expect("datasets.yaml");
        let r = resolve(
            args(dir, &["both", "a"], ExecutorKind::Auto),
            DatasetsManifestAt::BesideAlgorithms,
        )
        .expect("resolve");
        assert_eq!(r.args.algo, ["a", "b"]);
        assert_eq!(r.args.dataset, "tum_rgbd");
        assert_eq!(
            r.engines,
            [
                ("a".to_string(), Engine::Local),
                ("b".to_string(), Engine::Docker)
            ]
        );
        assert_eq!(r.manifest_dir, std::path::absolute(dir).expect("absolute"));
        assert_eq!(
            r.results,
            std::path::absolute(dir.join("results")).expect("abs")
        );
        assert!(r.datasets.is_some());

        let err = resolve(
            args(dir, &["both"], ExecutorKind::Docker),
            DatasetsManifestAt::BesideAlgorithms,
        )
        .err()
        .expect("a has no docker invocation")
        .to_string();
        assert!(
            err.contains("\"a\" does not support the docker executor")
                && err.contains("choose --executor local"),
            "{err}"
        );
        let mut zero = args(dir, &["a"], ExecutorKind::Local);
        zero.trials = 0;
        let err = resolve(zero, DatasetsManifestAt::BesideAlgorithms)
            .err()
            .expect("no trials")
            .to_string();
        assert!(err.contains("--trials must be at least 1"), "{err}");
        // A dataset manifest named explicitly must be there.
        assert!(resolve(
            args(dir, &["a"], ExecutorKind::Local),
            DatasetsManifestAt::File(dir.join("missing.yaml")),
        )
        .is_err());
        // Nothing is written: not even the results root.
        assert!(!dir.join("results").exists() && !dir.join("data").exists());
    }
}
