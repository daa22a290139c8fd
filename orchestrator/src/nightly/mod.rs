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
//! could not be fetched; the report lists those cells), 130 when it was
//! interrupted, and 2 stays "evalctl itself failed", so cron or a systemd
//! timer's `OnFailure=` can alert on it.
//!
//! Steps 1–2 go through a [`Pipeline`]: [`LibraryPipeline`] (what the command
//! uses) runs the batch stages of `evalctl run` ([`crate::batch`]) in-process;
//! [`ProcessPipeline`] runs the `evalctl` binary itself with argument vectors
//! (never a shell). An interrupted run (Ctrl-C) stops the nightly before it
//! reports or writes history: the error is [`crate::signals::Interrupted`],
//! so evalctl exits 130 as for any interrupted command.
//!
//! One file per idea: `config` (nightly.yaml), `pipeline` (steps 1–2),
//! `compare` (tonight against the previous night), `history`
//! (history.jsonl); this file runs them in order and reports.

mod compare;
mod config;
mod history;
mod pipeline;

use std::path::{Path, PathBuf};

pub use compare::{compare, snapshot_cells};
pub use config::{decidability_notes, MatrixEntry, NightlyConfig};
pub use history::{append_history, history_path, load_history, NightSnapshot};
pub use pipeline::{
    run_args, verify_args, EntryOutcome, LibraryPipeline, Pipeline, ProcessPipeline,
};

use crate::report::{self, Report, ReportOptions};
use crate::signals::Interrupted;
// The comparison with the previous night and its renderers are part of the
// report (`report::compare`); re-exported for the nightly's callers.
pub use crate::report::compare::{
    render_html, render_markdown, trend_text, CellChange, CellSnapshot, Comparison, Thresholds,
    TrendPoint,
};

/// Exit code of a nightly that found at least one regression.
pub const EXIT_REGRESSION: u8 = 3;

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

/// Steps 1–2: verify the datasets and re-run the matrix, recording what went
/// wrong in `step_errors` (the nightly goes on and reports it). Returns
/// tonight's run directories: those the matrix planned; `None` (the whole
/// tree) when the matrix is not re-run or a pipeline cannot tell. Only an
/// interrupt stops the nightly here.
fn run_steps(
    cfg: &NightlyConfig,
    pipeline: &mut dyn Pipeline,
    step_errors: &mut Vec<String>,
) -> anyhow::Result<Option<Vec<PathBuf>>> {
    if cfg.run && cfg.verify_datasets {
        if let Err(e) = pipeline.verify_datasets(cfg) {
            step_errors.push(format!("verify: {e:#}"));
        }
    }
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
    Ok(planned)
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
    let planned = run_steps(cfg, pipeline, &mut step_errors)?;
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

    /// Steps that end in an interrupt after one entry ran: the way the batch
    /// stages report Ctrl-C to the nightly.
    struct InterruptedAfterOne {
        entries: usize,
    }

    impl Pipeline for InterruptedAfterOne {
        fn verify_datasets(&mut self, _: &NightlyConfig) -> anyhow::Result<()> {
            Ok(())
        }
        fn run_entry(
            &mut self,
            _: &NightlyConfig,
            _: &MatrixEntry,
        ) -> anyhow::Result<EntryOutcome> {
            self.entries += 1;
            if self.entries == 1 {
                return Ok(EntryOutcome {
                    planned: Some(Vec::new()),
                    failed: true,
                });
            }
            Err(Interrupted(pipeline::NIGHTLY_STOPS.into()).into())
        }
    }

    /// An interrupted entry stops the nightly at once — no later entry, no
    /// report, no history — with evalctl's one interrupt error (exit 130).
    #[test]
    fn an_interrupt_stops_the_nightly_before_it_reports() {
        let d = tempfile::tempdir().expect("tempdir");
        let p = d.path().join("nightly.yaml");
        std::fs::write(
            &p,
            "matrix:\n  - { algorithms: [a], dataset: d }\n  - { algorithms: [b], dataset: d }\n  - { algorithms: [c], dataset: d }\n",
        )
        .expect("write");
        let cfg = NightlyConfig::load(&p).expect("config");
        let mut steps = InterruptedAfterOne { entries: 0 };
        let err = run_nightly(&cfg, &mut steps).expect_err("interrupted");
        assert!(err.downcast_ref::<Interrupted>().is_some(), "{err:#}");
        assert_eq!(
            err.to_string(),
            "interrupted: the nightly stops without a report (re-run it)"
        );
        assert_eq!(steps.entries, 2, "the third entry must not run");
        assert!(!history_path(&cfg.results).exists());
        assert!(!cfg.results.join("reports").exists());
    }
}
