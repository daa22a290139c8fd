//! The nightly re-evaluation: verify, re-run everything, analyse, report, compare.
//!
//! `evalctl nightly --config nightly.yaml` does, in order:
//!
//! 1. **verify** the datasets (`evalctl datasets verify`), so a corrupted sequence
//!    is caught before it turns into a "regression" of every algorithm;
//! 2. **re-run** every entry of the configured matrix with `--force` (`evalctl run`
//!    — the analysis hand-off writes `metrics.json` after every run);
//! 3. **report** the runs the matrix planned tonight (runs an earlier
//!    configuration left in the tree have other run keys and stay out; with
//!    `run: false`, the whole results root) into `<results>/reports/<name>-<night>/`
//!    ([`crate::report`]), with a nightly section on top;
//! 4. **compare** with the previous night, per cell (dataset × sequence ×
//!    algorithm): the change of the median M3, ATE rmse and M1. A cell
//!    *regresses* when M3 drops by more than `m3_drop` (absolute, on the 0–5
//!    scale), when ATE rmse grows by more than `ate_increase` (relative) and by more
//!    than `ate_min_increase` metres (absolute, so millimetre noise on a
//!    near-perfect run is not an alarm), when M1 drops by more than `m1_drop`
//!    (absolute fraction), or when it had analysed trials and now has none;
//! 5. **keep history**: one JSON line per night in `<results>/nightly/history.jsonl`
//!    (the cells' medians and states), from which the report draws each cell's
//!    trend over the last `trend_nights` nights.
//!
//! The exit code is 0 without regression and [`EXIT_REGRESSION`] (3) with at least
//! one, else 1 when some runs could not be made (`unavailable`: their sequence
//! could not be fetched; the report lists those cells), and 2 stays "evalctl
//! itself failed", so cron or a systemd timer's `OnFailure=` can alert on it.
//!
//! Steps 1–2 go through a [`Pipeline`]: [`LibraryPipeline`] (what the command
//! uses) calls the runs pipeline's entry point in-process; [`ProcessPipeline`] runs
//! the `evalctl` binary itself with argument vectors (never a shell). An
//! interrupted run (Ctrl-C) stops the nightly before it reports or writes history.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::report::{self, MetricId, Report, ReportOptions};
// The comparison with the previous night and its renderers are part of the
// report (`report::compare`); re-exported for the nightly's callers.
pub use crate::report::compare::{
    render_html, render_markdown, trend_text, CellChange, CellSnapshot, Comparison, Thresholds,
    TrendPoint,
};

/// Exit code of a nightly that found at least one regression.
pub const EXIT_REGRESSION: u8 = 3;

/// One `evalctl run` of the nightly matrix.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MatrixEntry {
    pub algorithms: Vec<String>,
    pub dataset: String,
    #[serde(default)]
    pub sequences: Vec<String>,
    #[serde(default)]
    pub exclude: Vec<String>,
    #[serde(default)]
    pub trials: Option<u32>,
    #[serde(default)]
    pub executor: Option<String>,
    #[serde(default)]
    pub jobs: Option<u32>,
}

/// `nightly.yaml`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NightlyConfig {
    /// Results root (relative to the config file's directory).
    #[serde(default = "default_results")]
    pub results: PathBuf,
    /// Report name prefix: reports go to `<results>/reports/<name>-<night>/`.
    #[serde(default = "default_name")]
    pub name: String,
    /// Run `evalctl datasets verify` first.
    #[serde(default = "yes")]
    pub verify_datasets: bool,
    /// Re-run the matrix (false: only report and compare what is there).
    #[serde(default = "yes")]
    pub run: bool,
    /// The runs to re-execute, each with `--force`.
    #[serde(default)]
    pub matrix: Vec<MatrixEntry>,
    #[serde(default)]
    pub thresholds: Thresholds,
    /// How many nights the trend shows (including tonight).
    #[serde(default = "default_trend")]
    pub trend_nights: usize,
    /// Working directory of the evalctl commands (relative to the config file's
    /// directory; default: that directory), where the manifests are found.
    #[serde(default)]
    pub workdir: Option<PathBuf>,
    /// `--manifest` of `evalctl run` (default: its own, `algorithms.yaml`).
    #[serde(default)]
    pub algorithms_manifest: Option<PathBuf>,
    /// `--manifest` of `evalctl datasets verify` (default: `datasets.yaml`).
    #[serde(default)]
    pub datasets_manifest: Option<PathBuf>,
    /// `--data-root` of both (default: `data`).
    #[serde(default)]
    pub data_root: Option<PathBuf>,
}

fn default_results() -> PathBuf {
    PathBuf::from("results")
}
fn default_name() -> String {
    "nightly".into()
}
fn yes() -> bool {
    true
}
fn default_trend() -> usize {
    7
}

impl NightlyConfig {
    /// Load and validate a config; relative paths are resolved against its directory.
    pub fn load(path: &Path) -> anyhow::Result<Self> {
        let mut cfg: NightlyConfig = crate::manifest::load_yaml(path)?;
        let base = path
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or(Path::new("."))
            .to_path_buf();
        if cfg.results.is_relative() {
            cfg.results = base.join(&cfg.results);
        }
        for p in [
            &mut cfg.algorithms_manifest,
            &mut cfg.datasets_manifest,
            &mut cfg.data_root,
        ] {
            if let Some(x) = p.as_mut().filter(|x| x.is_relative()) {
                *x = base.join(&*x);
            }
        }
        cfg.workdir = Some(match cfg.workdir.take() {
            Some(w) if w.is_relative() => base.join(w),
            Some(w) => w,
            None => base,
        });
        cfg.validate()
            .map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?;
        Ok(cfg)
    }

    fn validate(&self) -> Result<(), String> {
        if self.run && self.matrix.is_empty() {
            return Err("`matrix` is empty: list at least one {algorithms, dataset} entry, or set `run: false`".into());
        }
        for (i, m) in self.matrix.iter().enumerate() {
            if m.algorithms.is_empty() || m.dataset.is_empty() {
                return Err(format!("matrix[{i}]: needs `algorithms` and `dataset`"));
            }
        }
        let t = &self.thresholds;
        for (name, v) in [
            ("m3_drop", t.m3_drop),
            ("ate_increase", t.ate_increase),
            ("ate_min_increase", t.ate_min_increase),
            ("m1_drop", t.m1_drop),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(format!("thresholds.{name} must be a number ≥ 0, got {v}"));
            }
        }
        if self.trend_nights == 0 {
            return Err("trend_nights must be ≥ 1".into());
        }
        if !self
            .name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "-_".contains(c))
        {
            return Err(format!(
                "name {:?}: use letters, digits, '-' or '_'",
                self.name
            ));
        }
        Ok(())
    }
}

/// One night: a line of `history.jsonl`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct NightSnapshot {
    /// `YYYYMMDDTHHMMSSZ` (UTC), with `-N` when two nights share a second.
    pub night: String,
    pub started_at: String,
    pub finished_at: String,
    pub report: String,
    /// Problems of the verify / run steps (they do not stop the nightly).
    pub step_errors: Vec<String>,
    pub cells: Vec<CellSnapshot>,
}

/// The cells of a report's per-sequence tables.
pub fn snapshot_cells(report: &Report) -> Vec<CellSnapshot> {
    report
        .tables
        .iter()
        .filter_map(|t| t.sequence.as_ref().map(|s| (t, s)))
        .flat_map(|(t, seq)| {
            t.cells.iter().map(move |c| CellSnapshot {
                dataset: t.dataset.clone(),
                sequence: seq.clone(),
                algorithm: c.algorithm.clone(),
                runs: c.runs,
                analysed: c.analysed,
                states: c.states.clone(),
                m3: c.get(MetricId::M3).map(|s| s.median),
                ate_rmse: c.get(MetricId::AteRmse).map(|s| s.median),
                m1: c.get(MetricId::M1).map(|s| s.median),
            })
        })
        .collect()
}

fn delta(a: Option<f64>, b: Option<f64>) -> Option<f64> {
    Some(a? - b?)
}

/// Compare tonight's cells with the previous night (`history` oldest first, without
/// tonight) and attach each cell's trend over the last `trend_nights` nights.
pub fn compare(
    night: &str,
    now: &[CellSnapshot],
    history: &[NightSnapshot],
    thresholds: &Thresholds,
    trend_nights: usize,
) -> Comparison {
    let previous = history.last();
    let prev_cells: BTreeMap<_, _> = previous
        .map(|p| p.cells.iter().map(|c| (c.key(), c)).collect())
        .unwrap_or_default();
    let keep = trend_nights.saturating_sub(1);
    let recent = &history[history.len().saturating_sub(keep)..];
    let mut cells = Vec::new();
    for c in now {
        let prev = prev_cells.get(&c.key()).copied();
        let mut regressions = Vec::new();
        if let Some(p) = prev {
            if let (Some(a), Some(b)) = (c.m3, p.m3) {
                if b - a > thresholds.m3_drop {
                    regressions.push("m3".to_string());
                }
            }
            if let (Some(a), Some(b)) = (c.ate_rmse, p.ate_rmse) {
                let grew = a - b;
                if grew > thresholds.ate_min_increase && grew > thresholds.ate_increase * b.abs() {
                    regressions.push("ate_rmse".to_string());
                }
            }
            if let (Some(a), Some(b)) = (c.m1, p.m1) {
                if b - a > thresholds.m1_drop {
                    regressions.push("m1".to_string());
                }
            }
            if p.analysed > 0 && c.analysed == 0 {
                regressions.push("failed".to_string());
            }
        }
        let mut trend: Vec<TrendPoint> = recent
            .iter()
            .filter_map(|n| {
                n.cells
                    .iter()
                    .find(|x| x.key() == c.key())
                    .map(|x| TrendPoint {
                        night: n.night.clone(),
                        m3: x.m3,
                        ate_rmse: x.ate_rmse,
                        m1: x.m1,
                    })
            })
            .collect();
        trend.push(TrendPoint {
            night: night.to_string(),
            m3: c.m3,
            ate_rmse: c.ate_rmse,
            m1: c.m1,
        });
        cells.push(CellChange {
            dataset: c.dataset.clone(),
            sequence: c.sequence.clone(),
            algorithm: c.algorithm.clone(),
            now: c.clone(),
            previous: prev.cloned(),
            delta_m3: prev.and_then(|p| delta(c.m3, p.m3)),
            delta_ate_rmse: prev.and_then(|p| delta(c.ate_rmse, p.ate_rmse)),
            delta_m1: prev.and_then(|p| delta(c.m1, p.m1)),
            regressions,
            trend,
        });
    }
    let now_keys: std::collections::BTreeSet<_> = now.iter().map(|c| c.key()).collect();
    let missing = prev_cells
        .keys()
        .filter(|k| !now_keys.contains(*k))
        .map(|(d, s, a)| format!("{d}/{s}/{a}"))
        .collect();
    let regressions = cells.iter().filter(|c| !c.regressions.is_empty()).count();
    Comparison {
        night: night.to_string(),
        previous_night: previous.map(|p| p.night.clone()),
        thresholds: *thresholds,
        cells,
        missing,
        regressions,
        step_errors: Vec::new(),
        notes: Vec::new(),
    }
}

/// What each matrix entry's trials let the report's tests decide between its
/// algorithms (entries of one algorithm compare nothing and say nothing).
pub fn decidability_notes(cfg: &NightlyConfig) -> Vec<String> {
    cfg.matrix
        .iter()
        .enumerate()
        .filter_map(|(i, e)| {
            crate::report::confidence::decidability(
                e.algorithms.len(),
                e.trials.unwrap_or(1) as usize,
            )
            .map(|t| {
                format!(
                    "matrix[{i}] ({} on {}): {t}",
                    e.algorithms.join(", "),
                    e.dataset
                )
            })
        })
        .collect()
}

/// `<results>/nightly/history.jsonl`.
pub fn history_path(results: &Path) -> PathBuf {
    results.join("nightly").join("history.jsonl")
}

/// Read the history (oldest first). A malformed line is an error naming the line.
pub fn load_history(results: &Path) -> anyhow::Result<Vec<NightSnapshot>> {
    let path = history_path(results);
    let text = match std::fs::read_to_string(&path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(e) => return Err(anyhow::anyhow!("cannot read {}: {e}", path.display())),
    };
    text.lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty())
        .map(|(i, l)| {
            serde_json::from_str(l).map_err(|e| {
                anyhow::anyhow!(
                    "{}:{}: not a nightly record: {e} (remove or fix that line)",
                    path.display(),
                    i + 1
                )
            })
        })
        .collect()
}

/// Append one night to the history (rewritten atomically: never half a line).
pub fn append_history(results: &Path, night: &NightSnapshot) -> anyhow::Result<()> {
    let path = history_path(results);
    let mut text = match std::fs::read_to_string(&path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => String::new(),
        Err(e) => return Err(anyhow::anyhow!("cannot read {}: {e}", path.display())),
    };
    if !text.is_empty() && !text.ends_with('\n') {
        text.push('\n');
    }
    text.push_str(&serde_json::to_string(night)?);
    text.push('\n');
    crate::fsutil::write_atomic(&path, text.as_bytes())
        .map_err(|e| anyhow::anyhow!("cannot write {}: {e}", path.display()))
}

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

/// The run step through the runs engineer's library entry point (what `evalctl
/// run` calls: `cli::runs::Command::Run`), in this process, so its progress bars,
/// Ctrl-C handling and results lock are the real ones. Dataset verification goes
/// through the `evalctl datasets verify` command ([`ProcessPipeline`]).
#[derive(Debug, Clone)]
pub struct LibraryPipeline {
    pub verify: ProcessPipeline,
}

/// A nightly step was interrupted (Ctrl-C / SIGTERM): stop, compare nothing.
#[derive(Debug, thiserror::Error)]
#[error("interrupted: the nightly stops without a report (re-run it)")]
pub struct Interrupted;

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
        let (code, planned) = crate::batch::run_batch(args)?;
        // `evalctl run` exit codes: 0 all succeeded, 1 some run failed (shown in
        // the report), 130 interrupted.
        if code == std::process::ExitCode::from(130) {
            return Err(Interrupted.into());
        }
        Ok(EntryOutcome {
            planned: Some(planned),
            failed: code != std::process::ExitCode::SUCCESS,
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

/// What a nightly produced.
#[derive(Debug, Clone)]
pub struct NightlyOutcome {
    pub night: String,
    pub report_dir: PathBuf,
    pub comparison: Comparison,
    /// (dataset, algorithm, configurations) with runs of more than one
    /// configuration in the report; only possible when it covers the whole tree.
    pub mixed_configurations: Vec<(String, String, usize)>,
    /// Runs in tonight's report that could not be made (`unavailable`).
    pub unavailable: usize,
}

impl NightlyOutcome {
    /// [`EXIT_REGRESSION`] with one or more regressions, else 1 when some
    /// runs are `unavailable`, else 0.
    pub fn exit_code(&self) -> u8 {
        if self.comparison.regressions > 0 {
            EXIT_REGRESSION
        } else if self.unavailable > 0 {
            1
        } else {
            0
        }
    }
}

fn night_id(results: &Path, history: &[NightSnapshot]) -> String {
    let base = chrono::Utc::now().format("%Y%m%dT%H%M%SZ").to_string();
    let taken = |id: &str| {
        history.iter().any(|n| n.night == id)
            || report::report_dir(results, &format!("nightly-{id}")).exists()
    };
    if !taken(&base) {
        return base;
    }
    (2..)
        .map(|i| format!("{base}-{i}"))
        .find(|id| !taken(id))
        .unwrap_or(base)
}

/// Run one nightly (see the module documentation).
pub fn run_nightly(
    cfg: &NightlyConfig,
    pipeline: &mut dyn Pipeline,
) -> anyhow::Result<NightlyOutcome> {
    let started_at = chrono::Utc::now().to_rfc3339_opts(chrono::SecondsFormat::Secs, true);
    let history = load_history(&cfg.results)?;
    let night = night_id(&cfg.results, &history);
    let mut step_errors = Vec::new();
    if cfg.run && cfg.verify_datasets {
        if let Err(e) = pipeline.verify_datasets(cfg) {
            step_errors.push(format!("verify: {e:#}"));
        }
    }
    // Tonight's runs: those the matrix planned; the whole tree when the matrix
    // is not re-run (or a pipeline cannot tell).
    let mut planned: Option<Vec<PathBuf>> = (cfg.run && !cfg.matrix.is_empty()).then(Vec::new);
    if cfg.run {
        for (i, entry) in cfg.matrix.iter().enumerate() {
            // Failed runs are in the report, so the nightly goes on; so does an
            // entry that could not be run at all (it is named in the report).
            match pipeline.run_entry(cfg, entry) {
                Ok(o) => {
                    if o.failed {
                        step_errors.push(format!(
                            "matrix[{i}]: some runs of {} on {} failed or could not be made (unavailable)",
                            entry.algorithms.join(","),
                            entry.dataset
                        ));
                    }
                    match (o.planned, planned.as_mut()) {
                        (Some(dirs), Some(all)) => all.extend(dirs),
                        (None, _) => planned = None,
                        (Some(_), None) => {}
                    }
                }
                Err(e) if e.downcast_ref::<Interrupted>().is_some() => return Err(e),
                Err(e) => step_errors.push(format!("matrix[{i}]: {e:#}")),
            }
        }
    }
    if planned.as_ref().is_some_and(|p| p.is_empty()) {
        anyhow::bail!(
            "no matrix entry could be run, so there is nothing to report: {}",
            step_errors.join("; ")
        );
    }
    let whole_tree = planned.is_none();
    let name = format!("{}-{night}", cfg.name);
    let opts = ReportOptions {
        results: cfg.results.clone(),
        dataset: None,
        name: name.clone(),
        only: planned,
        tex_columns: None,
    };
    // Build once to get tonight's cells, compare, then write with the section.
    let runs = report::select_runs(&opts);
    let draft = Report::build(&name, &cfg.results, None, runs);
    let cells = snapshot_cells(&draft);
    let unavailable = cells
        .iter()
        .map(|c| {
            c.states
                .get(crate::store::RunState::Unavailable.as_str())
                .copied()
                .unwrap_or(0)
        })
        .sum();
    let mut comparison = compare(&night, &cells, &history, &cfg.thresholds, cfg.trend_nights);
    comparison.step_errors = step_errors.clone();
    comparison.notes = decidability_notes(cfg);
    let out = report::generate_with(&opts, Some(comparison.clone()))?;
    let mixed_configurations = if whole_tree {
        report::collect::mixed_configurations(&out.report.runs)
    } else {
        Vec::new()
    };
    append_history(
        &cfg.results,
        &NightSnapshot {
            night: night.clone(),
            started_at,
            finished_at: chrono::Utc::now().to_rfc3339_opts(chrono::SecondsFormat::Secs, true),
            report: name,
            step_errors,
            cells,
        },
    )?;
    Ok(NightlyOutcome {
        night,
        report_dir: out.dir,
        comparison,
        mixed_configurations,
        unavailable,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cell(algo: &str, m3: f64, ate: f64, m1: f64, analysed: usize) -> CellSnapshot {
        CellSnapshot {
            dataset: "d".into(),
            sequence: "s".into(),
            algorithm: algo.into(),
            runs: 3,
            analysed,
            states: BTreeMap::new(),
            m3: (analysed > 0).then_some(m3),
            ate_rmse: (analysed > 0).then_some(ate),
            m1: (analysed > 0).then_some(m1),
        }
    }

    fn night(id: &str, cells: Vec<CellSnapshot>) -> NightSnapshot {
        NightSnapshot {
            night: id.into(),
            started_at: String::new(),
            finished_at: String::new(),
            report: String::new(),
            step_errors: vec![],
            cells,
        }
    }

    #[test]
    fn thresholds_flag_only_real_regressions() {
        let t = Thresholds::default();
        let prev = night(
            "n1",
            vec![
                cell("steady", 4.0, 0.010, 1.0, 3),
                cell("worse_m3", 4.0, 0.010, 1.0, 3),
                cell("worse_ate", 4.0, 0.100, 1.0, 3),
                cell("tiny_ate", 4.9, 0.0002, 1.0, 3),
                cell("worse_m1", 4.0, 0.010, 1.0, 3),
                cell("died", 4.0, 0.010, 1.0, 3),
            ],
        );
        let now = vec![
            cell("steady", 3.9, 0.011, 0.99, 3),
            cell("worse_m3", 3.5, 0.010, 1.0, 3),
            cell("worse_ate", 4.0, 0.130, 1.0, 3),
            cell("tiny_ate", 4.9, 0.0008, 1.0, 3),
            cell("worse_m1", 4.0, 0.010, 0.90, 3),
            cell("died", 0.0, 0.0, 0.0, 0),
            cell("new", 4.0, 0.010, 1.0, 3),
        ];
        let c = compare("n2", &now, &[prev], &t, 7);
        let flags: BTreeMap<&str, Vec<String>> = c
            .cells
            .iter()
            .map(|x| (x.algorithm.as_str(), x.regressions.clone()))
            .collect();
        assert!(flags["steady"].is_empty());
        assert_eq!(flags["worse_m3"], vec!["m3"]);
        assert_eq!(flags["worse_ate"], vec!["ate_rmse"]);
        assert!(
            flags["tiny_ate"].is_empty(),
            "sub-millimetre growth is noise"
        );
        assert_eq!(flags["worse_m1"], vec!["m1"]);
        assert_eq!(flags["died"], vec!["failed"]);
        assert!(flags["new"].is_empty());
        assert_eq!(c.regressions, 4);
        let steady = c
            .cells
            .iter()
            .find(|x| x.algorithm == "steady")
            .expect("cell");
        assert!((steady.delta_m3.expect("delta") + 0.1).abs() < 1e-12);
    }

    #[test]
    fn trend_keeps_the_last_n_nights() {
        let hist: Vec<_> = (0..10)
            .map(|i| {
                night(
                    &format!("n{i}"),
                    vec![cell("a", i as f64 * 0.5, 0.01, 1.0, 1)],
                )
            })
            .collect();
        let c = compare(
            "tonight",
            &[cell("a", 5.0, 0.01, 1.0, 1)],
            &hist,
            &Thresholds::default(),
            4,
        );
        let nights: Vec<_> = c.cells[0].trend.iter().map(|p| p.night.as_str()).collect();
        assert_eq!(nights, vec!["n7", "n8", "n9", "tonight"]);
        assert_eq!(c.previous_night.as_deref(), Some("n9"));
        assert_eq!(trend_text(&c.cells[0].trend), "3.50 → 4.00 → 4.50 → 5.00");
    }

    #[test]
    fn history_round_trips_and_names_bad_lines() {
        let dir = tempfile::tempdir().expect("tempdir");
        append_history(dir.path(), &night("n1", vec![cell("a", 4.0, 0.01, 1.0, 1)]))
            .expect("append");
        append_history(dir.path(), &night("n2", vec![])).expect("append");
        let h = load_history(dir.path()).expect("load");
        assert_eq!(
            h.iter().map(|n| n.night.as_str()).collect::<Vec<_>>(),
            ["n1", "n2"]
        );
        let p = history_path(dir.path());
        let mut text = std::fs::read_to_string(&p).expect("read");
        text.push_str("{not json\n");
        std::fs::write(&p, text).expect("write");
        let err = load_history(dir.path()).expect_err("bad line").to_string();
        assert!(err.contains("history.jsonl:3"), "{err}");
    }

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
