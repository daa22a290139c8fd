//! The benchmark family: `evalctl bench analysis|runs|registration|sampling`
//! — argument types and the calls into the library: [`crate::analysis_bench`]
//! (ape/rpe beside evo), [`crate::plan::bench`] (the execution core),
//! [`crate::study::session`] (the registration study),
//! [`crate::exec::sampling_bench::benchmark`] (what the resource sampler costs
//! a CPU-bound runner).
//!
//! `bench-runs` and `bench-registration`, the older top-level names that
//! scripts and notes still use, parse as hidden aliases of `bench runs` and
//! `bench registration` with the same arguments.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, Subcommand, ValueEnum};
use posetools::register::presets::Preset;

use super::scoring::parse_preset;
use crate::analysis_bench::AnalysisBench;
use crate::study::{self, session::Outcome, StudyConfig};

/// The top-level commands of the family.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Benchmarks (release build): analysis speed, the execution core, the
    /// registration study, the resource sampler.
    #[command(subcommand)]
    Bench(BenchCommand),
    /// Benchmark the execution core: planning + resume scan of a synthetic
    /// results tree, and the local executor's per-run overhead.
    #[command(hide = true)]
    BenchRuns(RunsArgs),
    /// The registration study of the thesis's appendix A (tables B-I/B-II, error surfaces).
    #[command(hide = true)]
    BenchRegistration(RegistrationArgs),
}

/// `evalctl bench …`.
#[derive(Debug, Subcommand)]
pub enum BenchCommand {
    /// Time ape/rpe on generated 10k/100k/1M-pose TUM pairs beside evo 1.38.1.
    Analysis(AnalysisArgs),
    /// Benchmark the execution core: planning + resume scan of a synthetic
    /// results tree, and the local executor's per-run overhead.
    Runs(RunsArgs),
    /// The registration study of the thesis's appendix A (tables B-I/B-II, error surfaces).
    Registration(RegistrationArgs),
    /// The cost of the resource sampler (run.json `resources`, resources.csv)
    /// to a CPU-bound local runner: runs with and without it, alternating.
    Sampling(SamplingArgs),
}

#[derive(Debug, Args)]
pub struct AnalysisArgs {
    /// Track sizes to generate.
    #[arg(long, value_delimiter = ',', default_value = "10000,100000,1000000")]
    pub sizes: Vec<usize>,
    /// Working directory for the generated files.
    #[arg(long, default_value = "target/bench-analysis")]
    pub dir: PathBuf,
    /// Python virtual environment holding evo (created with evo==1.38.1 if missing).
    #[arg(long, default_value = "/work/venv-evo")]
    pub evo_venv: PathBuf,
    /// Skip evo (only time evalctl).
    #[arg(long)]
    pub no_evo: bool,
    /// Skip evo runs on tracks larger than this (they take minutes).
    #[arg(long, default_value_t = 1_000_000)]
    pub evo_max_size: usize,
}

#[derive(Debug, Args)]
pub struct RunsArgs {
    #[arg(long, default_value_t = 50)]
    pub sequences: usize,
    #[arg(long, default_value_t = 10)]
    pub algorithms: usize,
    #[arg(long, default_value_t = 20)]
    pub trials: u32,
    /// Runner invocations for the overhead measurement.
    #[arg(long, default_value_t = 200)]
    pub executions: usize,
    /// Scratch directory (default: a temporary one, removed afterwards).
    #[arg(long)]
    pub dir: Option<PathBuf>,
}

#[derive(Debug, Args)]
pub struct RegistrationArgs {
    /// Random tracks.
    #[arg(long, default_value_t = 100)]
    pub tracks: usize,
    /// Random Sim3 transforms per track.
    #[arg(long, default_value_t = 20)]
    pub transforms: usize,
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Output directory.
    #[arg(long, default_value = "results/reports/registration-study")]
    pub out: PathBuf,
    /// Noise standard deviations in metres per axis, comma-separated
    /// (default 0, 0.025, 0.05, 0.1, 0.15, 0.2).
    #[arg(long, value_delimiter = ',')]
    pub noise: Option<Vec<f64>>,
    /// Outlier fractions in percent, comma-separated (default: the appendix's grid).
    #[arg(long, value_delimiter = ',')]
    pub outliers: Option<Vec<f64>>,
    /// Methods, comma-separated (default: all eleven — the thesis's ten and gnc-tls).
    #[arg(long, value_delimiter = ',', value_parser = parse_preset)]
    pub methods: Option<Vec<Preset>>,
    /// Which side of the registration carries noise and outliers: `target`
    /// (the points registered onto; reproduces the appendix) or `source`.
    #[arg(long, value_enum, default_value_t = PerturbArg::Target)]
    pub perturb: PerturbArg,
    /// Exit with status 1 when one of the appendix's findings does not hold.
    #[arg(long)]
    pub check: bool,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum PerturbArg {
    Target,
    Source,
}

#[derive(Debug, Args)]
pub struct SamplingArgs {
    /// Runs with the sampler and as many without (alternating).
    #[arg(long, default_value_t = 5)]
    pub runs: usize,
    /// Iterations of each busy loop (one per core); 3 000 000 is ~4 s here.
    #[arg(long, default_value_t = 3_000_000)]
    pub iterations: u64,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

impl Command {
    pub fn run(self) -> anyhow::Result<ExitCode> {
        match self {
            Command::Bench(BenchCommand::Analysis(a)) => run_analysis(a),
            Command::Bench(BenchCommand::Runs(a)) | Command::BenchRuns(a) => run_runs(a),
            Command::Bench(BenchCommand::Registration(a)) | Command::BenchRegistration(a) => {
                run_registration(a)
            }
            Command::Bench(BenchCommand::Sampling(a)) => run_sampling(a),
        }
    }
}

fn run_analysis(a: AnalysisArgs) -> anyhow::Result<ExitCode> {
    crate::analysis_bench::run(&AnalysisBench {
        sizes: a.sizes,
        dir: a.dir,
        evo_venv: a.evo_venv,
        no_evo: a.no_evo,
        evo_max_size: a.evo_max_size,
    })?;
    Ok(ExitCode::SUCCESS)
}

fn run_runs(a: RunsArgs) -> anyhow::Result<ExitCode> {
    let sizes = crate::plan::bench::BenchSizes {
        sequences: a.sequences,
        algorithms: a.algorithms,
        trials: a.trials,
        executions: a.executions,
    };
    match a.dir {
        Some(d) => crate::plan::bench::run(&d, sizes)?,
        None => {
            let tmp = tempfile::tempdir()?;
            crate::plan::bench::run(tmp.path(), sizes)?;
        }
    }
    Ok(ExitCode::SUCCESS)
}

fn run_registration(a: RegistrationArgs) -> anyhow::Result<ExitCode> {
    let cfg = StudyConfig {
        tracks: a.tracks,
        transforms: a.transforms,
        seed: a.seed,
        outlier_percents: a
            .outliers
            .unwrap_or_else(|| study::OUTLIER_PERCENTS.to_vec()),
        noise_stds: a.noise.unwrap_or_else(|| study::NOISE_STDS.to_vec()),
        presets: a.methods.unwrap_or_else(|| Preset::ALL.to_vec()),
        perturb: match a.perturb {
            PerturbArg::Target => study::Perturb::Target,
            PerturbArg::Source => study::Perturb::Source,
        },
    };
    Ok(match study::session::run(cfg, &a.out, a.check)? {
        Outcome::Complete => ExitCode::SUCCESS,
        Outcome::FindingFailed => ExitCode::FAILURE,
        Outcome::Interrupted => ExitCode::from(130),
    })
}

/// `evalctl bench sampling`.
fn run_sampling(a: SamplingArgs) -> anyhow::Result<ExitCode> {
    crate::exec::install_interrupt_handler();
    let scratch = tempfile::tempdir()?;
    let r = crate::exec::sampling_bench::benchmark(scratch.path(), a.iterations, a.runs.max(1))?;
    if a.json {
        println!("{}", serde_json::to_string_pretty(&r)?);
    } else {
        println!(
            "sampling bench: {} busy loop(s) of {} iterations, {} runs each way ({})\n  \
             without the sampler  median {:.3} s\n  with the sampler     median {:.3} s ({:.0} samples)\n  \
             wall-time overhead   {:+.2} %\n  sampler's own time   {:.3} % of the run (median)",
            r.workers,
            r.iterations,
            r.runs,
            r.containment,
            r.median_without(),
            r.median_with(),
            r.samples.iter().sum::<usize>() as f64 / r.samples.len().max(1) as f64,
            100.0 * r.overhead(),
            100.0 * r.cost_share()
        );
    }
    Ok(ExitCode::SUCCESS)
}
