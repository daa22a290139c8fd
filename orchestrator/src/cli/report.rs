//! Commands that make results readable: `plot`, `report`, `nightly`.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Subcommand;

use crate::nightly::{self, LibraryPipeline, NightlyConfig};
use crate::report::{self, ReportOptions};

/// Plot, report and nightly subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Draw several trajectories together (top and side view); with --ref, each
    /// registered onto the reference as `ape` does, its ATE in the legend.
    Plot(super::plot::PlotArgs),
    /// Ranked tables and charts of a results tree → <results>/reports/<name>/.
    Report {
        /// Results root.
        #[arg(long, default_value = "results")]
        results: PathBuf,
        /// Only this dataset.
        #[arg(long)]
        dataset: Option<String>,
        /// Report name (folder under <results>/reports/).
        #[arg(long, default_value = "latest")]
        name: String,
        /// The columns of report.tex, comma separated: runs, m1, m2_u1, m2_u2, m3,
        /// m3_star, m4, m5, m6, ate, kf_ate, rpe, cpu, peak_mb, latency, latency_p95,
        /// rtf, states, or all (default: runs,m1,m3,ate —
        /// what a portrait A4 page has room for; wider tables are scaled to
        /// \linewidth). The other formats show every column.
        #[arg(long, value_name = "COL,…")]
        columns: Option<String>,
        /// Print the report's folder, files and run counts as JSON on stdout.
        #[arg(long)]
        json: bool,
    },
    /// Verify, re-run the configured matrix (--force), report and compare with the
    /// previous nightly. Exit code 3 when a cell regressed.
    Nightly {
        /// The nightly configuration (YAML).
        #[arg(long, default_value = "nightly.yaml")]
        config: PathBuf,
    },
}

impl Command {
    pub fn run(self) -> anyhow::Result<ExitCode> {
        match self {
            Command::Plot(a) => super::plot::run(a),
            Command::Report {
                results,
                dataset,
                name,
                columns,
                json,
            } => {
                let tex_columns = columns
                    .as_deref()
                    .map(report::Column::parse_list)
                    .transpose()
                    .map_err(|e| anyhow::anyhow!("--columns: {e}"))?;
                let out = report::generate(&ReportOptions {
                    results,
                    dataset,
                    name,
                    only: None,
                    tex_columns,
                })?;
                warn_mixed(
                    "report",
                    &report::collect::mixed_configurations(&out.report.runs),
                );
                let runs = out.report.runs.len();
                let analysed = out
                    .report
                    .runs
                    .iter()
                    .filter(|r| r.metrics.is_some())
                    .count();
                if json {
                    let mut files: Vec<String> = std::fs::read_dir(&out.dir)
                        .map(|rd| {
                            rd.flatten()
                                .filter(|e| e.path().is_file())
                                .filter_map(|e| e.file_name().to_str().map(str::to_string))
                                .collect()
                        })
                        .unwrap_or_default();
                    files.sort();
                    let v = serde_json::json!({
                        "dir": std::path::absolute(&out.dir).unwrap_or(out.dir.clone()),
                        "html": std::path::absolute(out.dir.join("report.html"))
                            .unwrap_or(out.dir.join("report.html")),
                        "files": files,
                        "runs": runs,
                        "analysed": analysed,
                    });
                    println!("{}", serde_json::to_string_pretty(&v)?);
                    return Ok(ExitCode::SUCCESS);
                }
                println!(
                    "report of {runs} runs ({analysed} analysed) → {}",
                    out.dir.join("report.html").display()
                );
                Ok(ExitCode::SUCCESS)
            }
            Command::Nightly { config } => {
                let cfg = NightlyConfig::load(&config)?;
                let mut pipeline = LibraryPipeline::current()?;
                let out = nightly::run_nightly(&cfg, &mut pipeline)?;
                let c = &out.comparison;
                warn_mixed("nightly", &out.mixed_configurations);
                for e in &c.step_errors {
                    eprintln!("evalctl nightly: {e}");
                }
                for x in c.cells.iter().filter(|x| !x.regressions.is_empty()) {
                    eprintln!(
                        "REGRESSION {}/{}/{}: {}",
                        x.dataset,
                        x.sequence,
                        x.algorithm,
                        x.regressions.join(", ")
                    );
                }
                if out.unavailable > 0 {
                    eprintln!(
                        "evalctl nightly: {} run(s) unavailable (their sequences could not be fetched; see the report)",
                        out.unavailable
                    );
                }
                println!(
                    "nightly {}: {} cells, {} regression(s) → {}",
                    out.night,
                    c.cells.len(),
                    c.regressions,
                    out.report_dir.join("report.html").display()
                );
                Ok(ExitCode::from(out.exit_code()))
            }
        }
    }
}

/// One warning line per (dataset, algorithm) whose runs in a report come from
/// more than one configuration.
fn warn_mixed(command: &str, mixed: &[(String, String, usize)]) {
    for (dataset, algo, n) in mixed {
        eprintln!(
            "evalctl {command}: warning: {algo} on {dataset} has runs of {n} configurations \
             (build identity or parameters differ); the report merges them — use one \
             --results root per configuration"
        );
    }
}
