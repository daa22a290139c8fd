//! The arguments of a batch (`evalctl run`): what the CLI parses and what
//! `nightly` and `demo` fill in themselves. Plain data; the stages read it.

use std::path::PathBuf;

use crate::exec::ExecutorKind;

/// Options of `--executor slurm` (implemented in `exec::slurm`).
#[derive(Debug, Clone, Default, clap::Args)]
pub struct SlurmArgs {
    /// Slurm partition (`sbatch --partition`).
    #[arg(long, help_heading = "Slurm")]
    pub partition: Option<String>,
    /// Slurm account (`sbatch --account`).
    #[arg(long, help_heading = "Slurm")]
    pub account: Option<String>,
    /// At most this many array tasks at once (`--array=0-K%T`).
    #[arg(long, help_heading = "Slurm")]
    pub max_parallel: Option<u32>,
    /// Extra sbatch argument, passed verbatim (repeatable).
    #[arg(
        long = "sbatch-arg",
        help_heading = "Slurm",
        allow_hyphen_values = true
    )]
    pub sbatch_args: Vec<String>,
    /// Submit and return; follow later with `evalctl status`.
    #[arg(long, help_heading = "Slurm")]
    pub detach: bool,
}

/// Arguments of `evalctl run`.
#[derive(Debug, Clone, clap::Args)]
pub struct RunArgs {
    /// Algorithm name(s) from algorithms.yaml, comma-separated or repeated.
    #[arg(long, value_delimiter = ',', required = true)]
    pub algo: Vec<String>,
    /// Dataset name (a folder of the data root).
    #[arg(long)]
    pub dataset: String,
    /// Only sequences matching this glob (repeatable; any may match).
    #[arg(long = "sequence")]
    pub sequences: Vec<String>,
    /// Leave out sequences matching this glob (repeatable).
    #[arg(long)]
    pub exclude: Vec<String>,
    /// Only sequences carrying this tag (sequence.json `tags`; repeatable: all).
    #[arg(long = "tag")]
    pub tags: Vec<String>,
    /// Trials per algorithm and sequence.
    #[arg(long, default_value_t = 1)]
    pub trials: u32,
    /// Runs at once.
    #[arg(long, default_value_t = 1)]
    pub jobs: usize,
    /// Where runs execute (auto: on this machine, each algorithm on the first
    /// engine of its `executors`).
    #[arg(long, value_enum, default_value_t = ExecutorKind::Auto)]
    pub executor: ExecutorKind,
    /// Results root.
    #[arg(long, default_value = "results")]
    pub results: PathBuf,
    /// Data root holding `<dataset>/<sequence>/` in the canonical layout.
    #[arg(long, default_value = "data")]
    pub data_root: PathBuf,
    /// The algorithm manifest.
    #[arg(long, default_value = "algorithms.yaml")]
    pub manifest: PathBuf,
    /// Re-run every run, even those that succeeded (the nightly mode).
    #[arg(long, conflicts_with = "retry_failed")]
    pub force: bool,
    /// Re-run only the runs that failed (failed, timed_out, oom_killed,
    /// crashed, interrupted); start no new ones.
    #[arg(long)]
    pub retry_failed: bool,
    /// Print the planned matrix and what would happen to each run; run nothing.
    /// Nothing is fetched, copied, installed or written either: sequences not
    /// present yet are listed with "would fetch" (their run keys "(after
    /// fetch)" unless the manifest or lock knows their checksum).
    #[arg(long)]
    pub dry_run: bool,
    #[command(flatten)]
    pub slurm: SlurmArgs,
}
