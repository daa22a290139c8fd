//! The steps of a nightly that do the work — verify the datasets, re-run each
//! matrix entry — behind [`Pipeline`]: in this process through the batch
//! stages ([`LibraryPipeline`]), or by running the `evalctl` binary with
//! argument vectors, never a shell ([`ProcessPipeline`]).

use std::path::PathBuf;

use super::config::{MatrixEntry, NightlyConfig};
use crate::batch::Verdict;
use crate::signals::Interrupted;

/// What an interrupted nightly says: it stops before it compares, reports or
/// writes history ([`Interrupted`]: evalctl exits 130).
pub const NIGHTLY_STOPS: &str = "the nightly stops without a report (re-run it)";

/// The datasets-verify and run steps of a nightly.
pub trait Pipeline {
    /// Verify the datasets the matrix uses; an error is recorded, not fatal.
    fn verify_datasets(&mut self, cfg: &NightlyConfig) -> anyhow::Result<()>;
    /// Re-run one matrix entry with `--force` (analysis included). An error
    /// means the entry could not be run at all (or was interrupted:
    /// [`Interrupted`]); runs that failed are an outcome, not an error.
    fn run_entry(
        &mut self,
        cfg: &NightlyConfig,
        entry: &MatrixEntry,
    ) -> anyhow::Result<EntryOutcome>;
}

/// How one matrix entry's run step ended.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct EntryOutcome {
    /// The run directories the entry planned (executed or not), so tonight's
    /// report holds exactly the runs of tonight's configuration and not runs an
    /// earlier configuration (another build or vocabulary: another run key)
    /// left in the tree. `None`: not known; the report then covers the tree.
    pub planned: Option<Vec<PathBuf>>,
    /// Some of its runs did not succeed (their states are in the report).
    pub failed: bool,
}

/// Runs the `evalctl` binary itself (argument vectors, no shell) in the
/// config's working directory.
#[derive(Debug, Clone)]
pub struct ProcessPipeline {
    pub evalctl: PathBuf,
}

impl ProcessPipeline {
    /// The binary that is running now.
    pub fn current() -> anyhow::Result<Self> {
        Ok(ProcessPipeline {
            evalctl: std::env::current_exe()
                .map_err(|e| anyhow::anyhow!("cannot locate the evalctl binary: {e}"))?,
        })
    }

    fn call(&self, cfg: &NightlyConfig, args: &[String]) -> anyhow::Result<()> {
        let mut cmd = std::process::Command::new(&self.evalctl);
        cmd.args(args);
        if let Some(w) = &cfg.workdir {
            cmd.current_dir(w);
        }
        let status = cmd
            .status()
            .map_err(|e| anyhow::anyhow!("cannot start {}: {e}", self.evalctl.display()))?;
        if status.success() {
            Ok(())
        } else {
            Err(anyhow::anyhow!(
                "`evalctl {}` ended with {status}",
                args.join(" ")
            ))
        }
    }
}

impl Pipeline for ProcessPipeline {
    fn verify_datasets(&mut self, cfg: &NightlyConfig) -> anyhow::Result<()> {
        let mut datasets: Vec<&str> = cfg.matrix.iter().map(|m| m.dataset.as_str()).collect();
        datasets.sort();
        datasets.dedup();
        for d in datasets {
            self.call(cfg, &verify_args(cfg, d))?;
        }
        Ok(())
    }

    /// The run directories stay unknown (`planned: None`): a child process
    /// does not report them.
    fn run_entry(&mut self, cfg: &NightlyConfig, e: &MatrixEntry) -> anyhow::Result<EntryOutcome> {
        let failed = self.call(cfg, &run_args(cfg, e)).is_err();
        Ok(EntryOutcome {
            planned: None,
            failed,
        })
    }
}

/// The run step through the batch stages in this process
/// ([`crate::batch::run_batch`], what `evalctl run` runs), so its progress
/// bars, Ctrl-C handling and results lock are the real ones, and the run
/// directories each entry planned are known. Dataset verification goes
/// through the `evalctl datasets verify` command ([`ProcessPipeline`]).
#[derive(Debug, Clone)]
pub struct LibraryPipeline {
    pub verify: ProcessPipeline,
}

impl LibraryPipeline {
    /// Verification by the running binary, runs in-process.
    pub fn current() -> anyhow::Result<Self> {
        Ok(LibraryPipeline {
            verify: ProcessPipeline::current()?,
        })
    }
}

impl Pipeline for LibraryPipeline {
    fn verify_datasets(&mut self, cfg: &NightlyConfig) -> anyhow::Result<()> {
        self.verify.verify_datasets(cfg)
    }

    fn run_entry(&mut self, cfg: &NightlyConfig, e: &MatrixEntry) -> anyhow::Result<EntryOutcome> {
        use clap::ValueEnum;
        let workdir = cfg.workdir.clone().unwrap_or_else(|| PathBuf::from("."));
        let executor = match &e.executor {
            Some(x) => crate::exec::ExecutorKind::from_str(x, true)
                .map_err(|err| anyhow::anyhow!("matrix executor {x:?}: {err}"))?,
            None => crate::exec::ExecutorKind::Auto,
        };
        let args = crate::batch::RunArgs {
            algo: e.algorithms.clone(),
            dataset: e.dataset.clone(),
            sequences: e.sequences.clone(),
            exclude: e.exclude.clone(),
            tags: Vec::new(),
            trials: e.trials.unwrap_or(1),
            jobs: e.jobs.unwrap_or(1) as usize,
            executor,
            results: cfg.results.clone(),
            data_root: cfg
                .data_root
                .clone()
                .unwrap_or_else(|| workdir.join("data")),
            manifest: cfg
                .algorithms_manifest
                .clone()
                .unwrap_or_else(|| workdir.join("algorithms.yaml")),
            force: true,
            retry_failed: false,
            dry_run: false,
            slurm: crate::batch::SlurmArgs::default(),
        };
        let summary = crate::batch::run_batch(args)?;
        // Failed runs are shown in the report; an interrupted batch stops the
        // nightly, which then compares nothing.
        if summary.verdict == Verdict::Interrupted {
            return Err(Interrupted(NIGHTLY_STOPS.into()).into());
        }
        Ok(EntryOutcome {
            planned: Some(summary.planned),
            failed: summary.verdict != Verdict::Succeeded,
        })
    }
}

/// `evalctl datasets verify --dataset D [--manifest F] [--data-root R]`.
pub fn verify_args(cfg: &NightlyConfig, dataset: &str) -> Vec<String> {
    let mut args = vec![
        "datasets".to_string(),
        "verify".into(),
        "--dataset".into(),
        dataset.into(),
    ];
    if let Some(m) = &cfg.datasets_manifest {
        args.extend(["--manifest".into(), m.display().to_string()]);
    }
    if let Some(d) = &cfg.data_root {
        args.extend(["--data-root".into(), d.display().to_string()]);
    }
    args
}

/// `evalctl run --algo A,B --dataset D --results R --force …` for one matrix entry.
pub fn run_args(cfg: &NightlyConfig, e: &MatrixEntry) -> Vec<String> {
    {
        let mut args = vec![
            "run".to_string(),
            "--algo".into(),
            e.algorithms.join(","),
            "--dataset".into(),
            e.dataset.clone(),
            "--results".into(),
            cfg.results.display().to_string(),
            "--force".into(),
        ];
        for s in &e.sequences {
            args.extend(["--sequence".into(), s.clone()]);
        }
        for s in &e.exclude {
            args.extend(["--exclude".into(), s.clone()]);
        }
        if let Some(t) = e.trials {
            args.extend(["--trials".into(), t.to_string()]);
        }
        if let Some(x) = &e.executor {
            args.extend(["--executor".into(), x.clone()]);
        }
        if let Some(j) = e.jobs {
            args.extend(["--jobs".into(), j.to_string()]);
        }
        if let Some(m) = &cfg.algorithms_manifest {
            args.extend(["--manifest".into(), m.display().to_string()]);
        }
        if let Some(d) = &cfg.data_root {
            args.extend(["--data-root".into(), d.display().to_string()]);
        }
        args
    }
}

#[cfg(test)]
mod tests {
    use super::super::compare::compare;
    use super::super::config::decidability_notes;
    use super::*;
    use crate::report::compare::{render_markdown, Comparison, Thresholds};

    #[test]
    fn config_resolves_paths_and_builds_argument_vectors() {
        let dir = tempfile::tempdir().expect("tempdir");
        let p = dir.path().join("nightly.yaml");
        std::fs::write(
            &p,
            "algorithms_manifest: algorithms.yaml\ndata_root: /abs/data\nmatrix:\n  - { algorithms: [a, b], dataset: tum, sequences: [fr1_*], trials: 3 }\nthresholds: { m3_drop: 0.5 }\n",
        )
        .expect("write");
        let cfg = NightlyConfig::load(&p).expect("config");
        assert_eq!(cfg.results, dir.path().join("results"));
        assert_eq!(cfg.thresholds.m3_drop, 0.5);
        assert_eq!(cfg.thresholds.m1_drop, Thresholds::default().m1_drop);
        let args = run_args(&cfg, &cfg.matrix[0]);
        let manifest = dir.path().join("algorithms.yaml").display().to_string();
        for want in [
            "run",
            "--force",
            "a,b",
            "tum",
            "fr1_*",
            "3",
            "/abs/data",
            manifest.as_str(),
        ] {
            assert!(
                args.iter().any(|a| a == want),
                "{want} missing from {args:?}"
            );
        }
        // Two algorithms × 3 trials: Welch's t decides, the U test cannot.
        let notes = decidability_notes(&cfg);
        assert_eq!(notes.len(), 1);
        assert!(
            notes[0].starts_with("matrix[0] (a, b on tum): 2 algorithms × 3 trials")
                && notes[0].contains("U test cannot"),
            "{notes:?}"
        );
        let md = render_markdown(&Comparison {
            notes,
            ..compare("n", &[], &[], &cfg.thresholds, 7)
        });
        assert!(md.contains("- matrix[0] (a, b on tum)"), "{md}");
        assert_eq!(
            verify_args(&cfg, "tum")[..4],
            ["datasets", "verify", "--dataset", "tum"]
        );

        std::fs::write(&p, "matrix: []\n").expect("write");
        let err = NightlyConfig::load(&p)
            .expect_err("empty matrix")
            .to_string();
        assert!(
            err.contains("nightly.yaml") && err.contains("matrix"),
            "{err}"
        );
        std::fs::write(&p, "run: false\nthresholds: { m3_drop: -1 }\n").expect("write");
        let err = NightlyConfig::load(&p).expect_err("negative").to_string();
        assert!(err.contains("m3_drop"), "{err}");
        std::fs::write(&p, "run: false\ncolour: red\n").expect("write");
        assert!(NightlyConfig::load(&p).is_err(), "unknown keys are refused");
    }
}
