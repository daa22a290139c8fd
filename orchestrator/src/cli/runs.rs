//! Run commands: `evalctl run`, `evalctl status`, `evalctl exec-run`.
//!
//! Thin: argument types, then calls into `plan`, `store`, `exec`, `evaluate`.
//!
//! Exit codes of `run` and `exec-run`: 0 when every run ended `succeeded*`
//! (analysed or not), 1 when some run ended in a failure state or could not
//! be made (`unavailable`: its sequence could not be fetched), 130 when
//! evalctl was interrupted (runs stopped through their ladders and marked
//! `interrupted`), 2 for an evalctl error (bad manifest, lock held, …).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::Subcommand;

use crate::exec::{self, CancelToken};
use crate::store::{self, scan, Metrics, RunRecord, RunState};

// The batch itself (`evalctl run`) lives in `crate::batch`, so that `demo` and
// `nightly` can run one without depending on the CLI; re-exported here.
use crate::batch::{exit_for, stop_orphan_runner};
pub use crate::batch::{run_batch, RunArgs, SlurmArgs};

/// Run subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run algorithms on the sequences of a dataset: plan the matrix
    /// (algorithms × sequences × trials), skip what already succeeded, execute
    /// the rest bounded by timeout, idle watchdog and signal ladder, analyse.
    Run(Box<RunArgs>),
    /// Print the results matrix with run states and key metrics.
    Status(StatusArgs),
    /// Execute one planned run from its directory (`run.json` holds the full
    /// spec) — what each Slurm array task calls on its node.
    ExecRun {
        /// A run directory `<results>/<dataset>/<sequence>/<algorithm>/<key>/`.
        run_dir: PathBuf,
    },
}

/// Arguments of `evalctl status`.
#[derive(Debug, Clone, clap::Args)]
pub struct StatusArgs {
    /// Results root.
    #[arg(long, default_value = "results")]
    pub results: PathBuf,
    /// Print the records as a JSON array instead of a table.
    #[arg(long)]
    pub json: bool,
}

impl Command {
    pub fn run(self) -> anyhow::Result<ExitCode> {
        match self {
            Command::Run(mut a) => {
                a.manifest = crate::builtin::algorithms_manifest(&a.manifest)?;
                run_batch(*a).map(|s| s.exit_code())
            }
            Command::Status(a) => status(a),
            Command::ExecRun { run_dir } => exec_run(&run_dir),
        }
    }
}

fn exec_run(run_dir: &Path) -> anyhow::Result<ExitCode> {
    let mut record = RunRecord::load(run_dir)?;
    if record.state.is_success() {
        eprintln!(
            "evalctl: {} is already {}; nothing to do",
            run_dir.display(),
            record.state
        );
        return Ok(ExitCode::SUCCESS);
    }
    if record.state == RunState::Running {
        match record.owner.as_ref().map(|o| o.liveness()) {
            Some(store::Liveness::Alive) => anyhow::bail!(
                "{} is being run by evalctl pid {} on this host",
                run_dir.display(),
                record.owner.as_ref().map_or(0, |o| o.pid)
            ),
            _ => stop_orphan_runner(&record),
        }
    }
    if record.state != RunState::Planned {
        let executor = record.executor.clone();
        record.reset_for_attempt(&executor);
    }
    let engine = exec::engine(record.spec.invocation.engine())?;
    exec::install_interrupt_handler();
    let cancel = CancelToken::new();
    let state = exec::execute_run(engine.as_ref(), run_dir, &mut record, &cancel);
    exec::restore_default_signals();
    let state = state?;
    eprintln!(
        "evalctl: {} {}/{} trial {}: {}{}",
        record.spec.algorithm,
        record.spec.dataset,
        record.spec.sequence,
        record.spec.trial,
        state,
        record
            .message
            .as_deref()
            .map(|m| format!(" ({m})"))
            .unwrap_or_default()
    );
    Ok(exit_for(&[state], cancel.is_cancelled()))
}

fn status(a: StatusArgs) -> anyhow::Result<ExitCode> {
    let root = &a.results;
    if !root.is_dir() {
        anyhow::bail!(
            "no results directory {} (run `evalctl run` first, or pass --results)",
            root.display()
        );
    }
    if root.join(".slurm").is_dir() {
        // Runs dispatched to Slurm: bring their records up to date first.
        match exec::slurm::reconcile_root(&exec::slurm::SlurmClient::default(), root) {
            Ok(report) => {
                for line in report.lines() {
                    eprintln!("evalctl: {line}");
                }
            }
            Err(e) => eprintln!("evalctl: cannot ask Slurm about earlier jobs: {e:#}"),
        }
    }
    let runs = scan::scan(root);
    if a.json {
        let recs: Vec<&RunRecord> = runs.iter().filter_map(|r| r.record.as_ref().ok()).collect();
        println!("{}", serde_json::to_string_pretty(&recs)?);
        return Ok(ExitCode::SUCCESS);
    }
    println!(
        "{:<20} {:<30} {:<20} {:>5}  {:<16}  {:<22} {:>9} {:>10} {:>6}",
        "dataset", "sequence", "algorithm", "trial", "run key", "state", "time s", "ATE rmse", "M3"
    );
    let mut counts: BTreeMap<String, usize> = BTreeMap::new();
    for r in &runs {
        match &r.record {
            Ok(rec) => {
                let mut state = rec.state.to_string();
                if rec.state == RunState::Running
                    && rec
                        .owner
                        .as_ref()
                        .is_some_and(|o| o.liveness() == store::Liveness::Dead)
                {
                    state = "running (stale)".to_string();
                }
                if rec.state.is_success() && rec.execution_state() == RunState::SucceededForcedStop
                {
                    state = format!("{state}*");
                }
                *counts.entry(rec.state.to_string()).or_default() += 1;
                let metrics = if rec.state == RunState::Analysed {
                    Metrics::load(&r.dir).ok()
                } else {
                    None
                };
                let ate = metrics
                    .as_ref()
                    .and_then(|m| m.ate)
                    .map_or("–".to_string(), |s| format!("{:.4}", s.rmse));
                let m3 = metrics
                    .as_ref()
                    .and_then(|m| m.m3)
                    .map_or("–".to_string(), |v| format!("{v:.2}"));
                let time = rec
                    .timings
                    .duration_s
                    .map_or("–".to_string(), |d| format!("{d:.1}"));
                println!(
                    "{:<20} {:<30} {:<20} {:>5}  {:<16}  {:<22} {:>9} {:>10} {:>6}",
                    rec.spec.dataset,
                    rec.spec.sequence,
                    rec.spec.algorithm,
                    rec.spec.trial,
                    rec.run_key,
                    state,
                    time,
                    ate,
                    m3
                );
            }
            Err(e) => {
                *counts.entry("unreadable".into()).or_default() += 1;
                println!("{}: {e}", r.dir.display());
            }
        }
    }
    let summary: Vec<String> = counts.iter().map(|(s, n)| format!("{n} {s}")).collect();
    println!(
        "{} run(s): {}  (* = succeeded_forced_stop)",
        runs.len(),
        summary.join(", ")
    );
    if counts.contains_key(RunState::Unavailable.as_str()) {
        println!(
            "unavailable = the sequence could not be fetched; the reason is the run's `message` (`evalctl status --json`)"
        );
    }
    Ok(ExitCode::SUCCESS)
}
