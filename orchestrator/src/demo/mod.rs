//! `evalctl demo`: the whole pipeline on the built-in default, in minutes.
//!
//! A new user with no datasets, no Docker and no GPU runs one command and sees
//! every stage work, through the stages of `evalctl run` itself
//! ([`crate::batch`], resolved once for the whole demo):
//!
//! 1. **datasets** — [`batch::sequences`] on the `synthetic` dataset of
//!    `datasets.yaml`: its adapter renders the sequence with
//!    [`crate::adapt::synth`] (once; later demos reuse it), while the
//!    algorithms' Python environments are installed beside it;
//! 2. **installation** — [`batch::prepare`] finishes the algorithms' Python
//!    environment (the pinned `pyorbslam3` wheel) and the ORB vocabulary,
//!    once;
//! 3. **execution + analysis** — [`batch::run_planned`]: plan algorithms ×
//!    sequence × trials with run keys, execute on the local executor bounded
//!    by timeout, watchdog and signal ladder, and hand every run to the
//!    analysis (metrics.json);
//! 4. **summary** ([`summarise`]) — from the results store alone (run.json +
//!    metrics.json): per algorithm the median and min–max over trials of M1–M6 and ATE,
//!    ranked by median M3 (ties: lower ATE), printed and written as Markdown
//!    to `<results>/reports/<name>/summary.md`, beside the full HTML report
//!    of [`crate::report::generate`](fn@crate::report::generate) (every metric, charts).
//!
//! Resumable like `evalctl run`: a second demo skips the runs that already
//! succeeded (their keys are unchanged) and only rebuilds the report.

mod prerequisites;
mod summary;

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use anyhow::{bail, Context};

pub use prerequisites::{
    check_prerequisites, prerequisites_error, Missing, Probe, WHEEL_LIBRARIES,
};
pub use summary::{
    markdown_table, summarise, summary_markdown, summary_table, Column, Row, Spread, COLUMNS,
};

use crate::batch::{self, DatasetsManifestAt, Resolved, RunArgs, SlurmArgs};
use crate::exec::ExecutorKind;

/// What to run. [`DemoOptions::default_in`] is `evalctl demo` without arguments.
#[derive(Debug, Clone)]
pub struct DemoOptions {
    /// Folder holding `datasets.yaml` and `algorithms.yaml`.
    pub repo: PathBuf,
    pub data_root: PathBuf,
    pub results: PathBuf,
    pub dataset: String,
    pub sequence: String,
    pub algorithms: Vec<String>,
    pub trials: u32,
    /// Runs at a time on the local executor ([`default_jobs`]).
    pub jobs: usize,
    /// Report folder name under `<results>/reports/`.
    pub report_name: String,
    /// The dataset manifest (default `<repo>/datasets.yaml`; its
    /// `datasets.local.yaml` from `evalctl datasets add` is read too).
    pub datasets_manifest: Option<PathBuf>,
}

impl DemoOptions {
    /// The no-argument demo: both ORB-SLAM3 variants × 3 trials on the
    /// synthetic room, with the manifests and runners of `repo` (a checkout or
    /// evalctl's built-in tree, [`crate::builtin::resolve`]) and data and
    /// results in `workdir` (`<workdir>/data`, `<workdir>/results`) — never
    /// in `repo`, which may be evalctl's cache.
    pub fn default_in(repo: &Path, workdir: &Path) -> DemoOptions {
        DemoOptions {
            repo: repo.to_path_buf(),
            data_root: workdir.join("data"),
            results: workdir.join("results"),
            dataset: "synthetic".into(),
            sequence: "room_s1_300f_30hz".into(),
            algorithms: vec!["orb_slam3_mono".into(), "orb_slam3_rgbd".into()],
            trials: 3,
            jobs: default_jobs(),
            report_name: "demo".into(),
            datasets_manifest: None,
        }
    }
}

/// The demo's runs at a time: two where the machine has two cores or more.
/// A run's figures do not depend on it — the runner feeds frame k at its
/// sequence time or, when the tracker lags, as soon as the previous one is
/// done, never dropping one, and every metric is computed from the
/// sequence's timestamps — but the demo takes half as long on two cores.
pub fn default_jobs() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get().min(2))
}

/// What the demo produced.
#[derive(Debug, Clone)]
pub struct DemoOutcome {
    /// One row per algorithm, ranked.
    pub rows: Vec<Row>,
    /// `<results>/reports/<name>/summary.md`.
    pub summary: PathBuf,
    /// `<results>/reports/<name>/report.html` (the reports area's HTML report).
    pub html: Option<PathBuf>,
    pub sequence_dir: PathBuf,
    /// Exit code of the run stage (0: every run succeeded).
    pub runs_exit: ExitCode,
    pub seconds: f64,
}

/// Run the demo pipeline. `say` receives one line per stage.
pub fn run(o: &DemoOptions, say: &(dyn Fn(&str) + Sync)) -> anyhow::Result<DemoOutcome> {
    let start = Instant::now();
    // `--dataset tum`, `--algo orb_slam3`: the dataset's own name and the
    // group's members from here on.
    let resolved = batch::resolve(run_args(o), DatasetsManifestAt::File(datasets_yaml(o)))?;
    let o = &DemoOptions {
        dataset: resolved.args.dataset.clone(),
        algorithms: resolved.args.algo.clone(),
        ..o.clone()
    };
    let sequences = dataset_stage(o, &resolved, say)?;
    let Some(seq) = sequences.found.first() else {
        bail!("dataset {} has no sequence {}", o.dataset, o.sequence);
    };
    let sequence_dir = seq.dir.clone();

    say("[2/4] algorithms: Python environment and ORB vocabulary");
    let prepared = batch::prepare(&resolved, &|m| say(&format!("      {m}")))?;

    say(&format!(
        "[3/4] running {} × {} trial(s) on the local executor, analysing each run",
        o.algorithms.join(", "),
        o.trials
    ));
    // `planned`: exactly the runs this configuration plans. Runs of an earlier
    // one (another vocabulary, other parameters, more trials) stay in the tree
    // but are not mixed into the figures.
    let batch = batch::run_planned(&resolved, &prepared, &sequences)?;
    let runs_exit = batch.exit_code();

    say("[4/4] summary");
    let (rows, summary, html) = summary_stage(o, batch.planned, say)?;
    Ok(DemoOutcome {
        rows,
        summary,
        html,
        sequence_dir,
        runs_exit,
        seconds: start.elapsed().as_secs_f64(),
    })
}

/// The dataset manifest: `--manifest`, else the repository's `datasets.yaml`.
fn datasets_yaml(o: &DemoOptions) -> PathBuf {
    o.datasets_manifest
        .clone()
        .unwrap_or_else(|| o.repo.join("datasets.yaml"))
}

/// `evalctl run` as the demo runs it: its algorithms on its one sequence, on
/// the local executor, resuming what already succeeded.
fn run_args(o: &DemoOptions) -> RunArgs {
    RunArgs {
        algo: o.algorithms.clone(),
        dataset: o.dataset.clone(),
        sequences: vec![o.sequence.clone()],
        exclude: Vec::new(),
        tags: Vec::new(),
        trials: o.trials,
        jobs: o.jobs.max(1),
        executor: ExecutorKind::Local,
        results: o.results.clone(),
        data_root: o.data_root.clone(),
        manifest: o.repo.join("algorithms.yaml"),
        force: false,
        retry_failed: false,
        dry_run: false,
        slurm: SlurmArgs::default(),
    }
}

/// Stage 1: the prerequisites, then the sequence (rendered or fetched once)
/// while the algorithms' Python environments are installed beside it.
fn dataset_stage(
    o: &DemoOptions,
    resolved: &Resolved,
    say: &(dyn Fn(&str) + Sync),
) -> anyhow::Result<batch::Sequences> {
    let am = &resolved.manifest;
    // Prerequisites first: a missing library must not surface as a failed
    // install after the sequence was rendered.
    let needs_python = o.algorithms.iter().any(|name| {
        am.get(name)
            .is_ok_and(|a| crate::algos::env_for_algorithm(a, &o.repo).is_some())
    });
    if needs_python {
        let missing = check_prerequisites(&Probe::from_env());
        if !missing.is_empty() {
            bail!("{}", prerequisites_error(&missing));
        }
    }
    // The algorithms' Python environments (venv + pip: mostly waiting on the
    // index and unpacking wheels) are made while the sequence is prepared
    // (rendering: CPU); stage 2 then finds them installed.
    let mut envs: Vec<(String, crate::algos::PythonEnv)> = Vec::new();
    for name in &o.algorithms {
        let algo = am.get(name).map_err(anyhow::Error::msg)?;
        if let Some(env) = crate::algos::env_for_algorithm(algo, &o.repo) {
            if !env.is_installed() && !envs.iter().any(|(_, e)| e.dir == env.dir) {
                envs.push((name.clone(), env));
            }
        }
    }
    say(&format!(
        "[1/4] dataset {}/{}{}",
        o.dataset,
        o.sequence,
        if envs.is_empty() {
            ""
        } else {
            " (the Python environment is installed meanwhile)"
        }
    ));
    let (seqs, installed) = std::thread::scope(|scope| {
        let installer = scope.spawn(|| -> anyhow::Result<()> {
            for (name, env) in &envs {
                crate::algos::ensure_env(env, &|m| say(&format!("      {m}")))
                    .with_context(|| format!("installing algorithm {name}"))?;
            }
            Ok(())
        });
        let seqs = batch::sequences(resolved);
        let installed = installer
            .join()
            .unwrap_or_else(|_| Err(anyhow::anyhow!("the environment installer panicked")));
        (seqs, installed)
    });
    let seqs = seqs?;
    installed?;
    // The demo is about its one sequence: without it there is nothing to show.
    if let Some(u) = seqs.unavailable.first() {
        bail!(
            "sequence {}/{} could not be fetched: {}",
            u.dir.dataset,
            u.dir.sequence,
            u.reason
        );
    }
    for p in &seqs.fetched {
        say(&format!("      prepared {}", p.display()));
    }
    Ok(seqs)
}

/// Stage 4: the summary of the runs in `planned` (printed by the caller and
/// written as summary.md) beside the reports area's full HTML report.
fn summary_stage(
    o: &DemoOptions,
    planned: Vec<PathBuf>,
    say: &(dyn Fn(&str) + Sync),
) -> anyhow::Result<(Vec<Row>, PathBuf, Option<PathBuf>)> {
    let rows = summarise(&planned, &o.algorithms);
    let report_dir = o.results.join("reports").join(&o.report_name);
    let md = summary_markdown(
        &o.dataset,
        &o.sequence,
        o.algorithms.len(),
        o.trials as usize,
        &rows,
    );
    let summary = report_dir.join("summary.md");
    crate::fsutil::write_atomic(&summary, md.as_bytes())?;
    // The full report (tables of every metric, charts, HTML) of the reports area.
    let html = match crate::report::generate(&crate::report::ReportOptions {
        results: o.results.clone(),
        dataset: Some(o.dataset.clone()),
        name: o.report_name.clone(),
        only: Some(planned),
        tex_columns: None,
    }) {
        Ok(out) => Some(out.dir.join("report.html")).filter(|p| p.is_file()),
        Err(e) => {
            say(&format!("      the HTML report could not be written: {e}"));
            None
        }
    };
    Ok((rows, summary, html))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The extracted built-in tree is a usable repository: its manifests load,
    /// its runners resolve inside it, and the demo's results and data stay in
    /// the working directory.
    #[test]
    fn the_builtin_tree_loads_and_keeps_results_in_the_working_directory() {
        let work = tempfile::tempdir().expect("tempdir");
        let cache = tempfile::tempdir().expect("tempdir");
        let repo = crate::builtin::resolve(work.path(), cache.path()).expect("resolve");
        let root = repo.root().to_path_buf();
        let am =
            crate::manifest::algorithms::AlgorithmsManifest::load(&root.join("algorithms.yaml"))
                .expect("algorithms.yaml");
        let algo = am.get("orb_slam3_mono").expect("orb_slam3_mono");
        let env = crate::algos::env_for_algorithm(algo, &root).expect("managed env");
        assert!(
            env.requirements.starts_with(&root),
            "{:?}",
            env.requirements
        );
        crate::manifest::datasets::DatasetsManifest::load(&root.join("datasets.yaml"))
            .expect("datasets.yaml");
        let o = DemoOptions::default_in(&root, work.path());
        assert_eq!(o.repo, root);
        assert_eq!(o.results, work.path().join("results"));
        assert_eq!(o.data_root, work.path().join("data"));
        assert_eq!(std::fs::read_dir(work.path()).unwrap().count(), 0);
    }

    #[test]
    fn summary_says_what_the_demo_trials_can_decide() {
        // The demo's default: two ORB-SLAM3 variants × 3 trials.
        let d =
            DemoOptions::default_in(std::path::Path::new("/repo"), std::path::Path::new("/work"));
        let md = summary_markdown("synthetic", "s", d.algorithms.len(), d.trials as usize, &[]);
        let want = crate::report::confidence::decidability(d.algorithms.len(), d.trials as usize)
            .expect("two algorithms");
        assert!(md.contains(&want), "{md}");
        assert!(md.contains("U test cannot"), "{md}");
        let one = summary_markdown("synthetic", "s", 1, 3, &[]);
        assert!(!one.contains("Welch"), "{one}");
    }
}
