//! A *batch*: one `sbatch --array` submission and the files that describe it.
//!
//! ```text
//! <results>/.slurm/<batch-name>/
//!   job.sh        the array task script (the same constant text for every batch)
//!   runs.list     run directories, one per line: line i+1 is task i
//!   batch.json    BatchRecord: job id, resources, the run directories (relative)
//!   logs/task-<i>.log   stdout+stderr of task i (exec-run's own output; the
//!                       runner's logs are in the run directory)
//! ```
//!
//! The batch directory is hidden (`.slurm`), so the results scan
//! (`store::scan`) never mistakes it for a dataset. `batch.json` is how a
//! later `evalctl status` or `evalctl run` finds the Slurm job of a run
//! directory without asking anyone but the results tree: the latest batch
//! that lists a run directory is the one that owns it.
//!
//! Why a list file instead of one `sbatch` per run or run data in the script:
//! one submission for any number of runs (the controller's cost is one job
//! record until tasks start), and the task script never contains text from a
//! manifest or a run — task i reads line i+1 of `runs.list` and passes it,
//! quoted, as one argument to `evalctl exec-run`.

use std::path::{Path, PathBuf};

use chrono::{DateTime, Utc};
use serde::{Deserialize, Serialize};

/// Folder of the results root holding every batch.
pub const SLURM_DIR: &str = ".slurm";
pub const BATCH_JSON: &str = "batch.json";
pub const RUNS_LIST: &str = "runs.list";
pub const JOB_SCRIPT: &str = "job.sh";
pub const LOGS_DIR: &str = "logs";

/// Version of the batch.json schema.
pub const BATCH_SCHEMA: u32 = 1;

/// `batch.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BatchRecord {
    pub schema: u32,
    /// The array job id `sbatch --parsable` printed.
    pub job_id: u64,
    pub submitted_at: DateTime<Utc>,
    /// Run directories relative to the results root; index = array task id.
    pub runs: Vec<PathBuf>,
    pub partition: Option<String>,
    pub account: Option<String>,
    /// `%T` of `--array=0-K%T`, when throttled.
    pub max_parallel: Option<u32>,
    /// Per-task `--time` in minutes.
    pub time_limit_min: u64,
    pub cpus_per_task: u32,
    /// Per-task `--mem` in MiB, when the algorithm states a memory limit.
    pub memory_mb: Option<u64>,
    /// Extra `--sbatch-arg` arguments, verbatim.
    pub sbatch_args: Vec<String>,
    /// The evalctl binary the tasks run.
    pub evalctl: PathBuf,
}

/// A batch found on disk.
#[derive(Debug, Clone)]
pub struct SlurmBatch {
    pub dir: PathBuf,
    pub record: BatchRecord,
}

impl SlurmBatch {
    /// The absolute run directory of task `task`.
    pub fn run_dir(&self, root: &Path, task: usize) -> Option<PathBuf> {
        self.record.runs.get(task).map(|r| root.join(r))
    }
}

/// Every batch of the results root, oldest first (by submission time, then
/// name). Unreadable batch files are returned as warnings, not errors: a
/// half-created batch (evalctl killed between sbatch and batch.json) must not
/// stop `status`.
pub fn list_batches(root: &Path) -> (Vec<SlurmBatch>, Vec<String>) {
    let mut batches = Vec::new();
    let mut warnings = Vec::new();
    let Ok(rd) = std::fs::read_dir(root.join(SLURM_DIR)) else {
        return (batches, warnings);
    };
    let mut dirs: Vec<PathBuf> = rd.filter_map(|e| e.ok()).map(|e| e.path()).collect();
    dirs.sort();
    for dir in dirs {
        let path = dir.join(BATCH_JSON);
        if !path.is_file() {
            continue;
        }
        match std::fs::read(&path)
            .map_err(|e| e.to_string())
            .and_then(|b| serde_json::from_slice::<BatchRecord>(&b).map_err(|e| e.to_string()))
        {
            Ok(record) => batches.push(SlurmBatch { dir, record }),
            Err(e) => warnings.push(format!(
                "{}: not a readable batch record ({e}); delete the folder if the job is gone",
                path.display()
            )),
        }
    }
    batches.sort_by(|a, b| (a.record.submitted_at, &a.dir).cmp(&(b.record.submitted_at, &b.dir)));
    (batches, warnings)
}

/// The Slurm job name of the batch in `dir`: `evalctl-<batch folder name>`.
///
/// Job ids are unique only within one controller's life: a controller that
/// lost its state (`slurmctld -c`, a re-installed cluster) hands out the same
/// ids again. The name — unique per batch — tells our job from a stranger
/// with the same id, so an old batch.json never reads someone else's job.
pub fn job_name(dir: &Path) -> String {
    format!(
        "evalctl-{}",
        dir.file_name()
            .map(|n| n.to_string_lossy())
            .unwrap_or_default()
    )
}

impl SlurmBatch {
    /// This batch's Slurm job name (see [`job_name`]).
    pub fn job_name(&self) -> String {
        job_name(&self.dir)
    }
}

/// A fresh, unique batch directory name: `<UTC time>-<pid>-<n>`.
pub fn new_batch_name(n: usize) -> String {
    format!(
        "{}-{}-{n}",
        Utc::now().format("%Y%m%dT%H%M%S%.3fZ"),
        std::process::id()
    )
}
