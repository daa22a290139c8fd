//! Submission: planned runs → one `sbatch --array=0-K%T` per resource shape.
//!
//! Slurm gives every task of an array the same request, so runs are grouped
//! by what they ask for per task — cpus (`limits.cpus`, rounded up, at
//! least one) and memory (`limits.memory`, MiB rounded up) from algorithms.yaml. A
//! matrix of one algorithm (or of algorithms with equal limits) is therefore
//! exactly one `sbatch` call, whatever its size. The time limit of a group is
//! the largest of its runs' limits, each being
//!
//! ```text
//! timeout_s (the run's wall-clock limit) + the ladder's total grace + 60 s margin
//! ```
//!
//! rounded up to whole minutes (Slurm's `--time` granularity: `--time=0:10`
//! becomes one minute). The margin covers exec-run's start-up, a container
//! start, and the final run.json write, so in normal operation `exec-run`'s
//! own timeout fires first and records `timed_out` with its ladder; Slurm's
//! TIMEOUT is the backstop for a node where that did not happen.
//!
//! `--sbatch-arg` values are appended after evalctl's own options, so they
//! win (sbatch takes the last occurrence of an option: `--time` from the user
//! overrides the derived one).

use std::collections::BTreeMap;
use std::ffi::OsString;
use std::path::{Path, PathBuf};

use anyhow::{bail, Context};
use chrono::Utc;

use super::batch::{
    new_batch_name, BatchRecord, SlurmBatch, BATCH_JSON, BATCH_SCHEMA, JOB_SCRIPT, LOGS_DIR,
    RUNS_LIST, SLURM_DIR,
};
use super::client::SlurmClient;
use crate::fsutil::{write_atomic, write_json_atomic};
use crate::store::RunSpec;

/// The array task script. Constant text: nothing from a manifest, a dataset
/// or a run is ever part of it. Its arguments are the evalctl binary (`$1`),
/// the run list (`$2`) and the log folder (`$3`); task i takes line i+1 of
/// the list and hands it, quoted, to `evalctl exec-run`.
pub const TASK_SCRIPT: &str = r#"#!/bin/sh
# evalctl Slurm array task (written by evalctl; the same text for every batch).
# $1 = evalctl binary, $2 = run list (line i+1 = run directory of task i),
# $3 = log folder. Paths are only ever used quoted.
set -u
task="${SLURM_ARRAY_TASK_ID:?evalctl: not a Slurm array task}"
exec >"$3/task-$task.log" 2>&1
run_dir="$(sed -n "$((task + 1))p" "$2")"
if [ -z "$run_dir" ]; then
    echo "evalctl: no run directory for task $task in $2" >&2
    exit 97
fi
echo "evalctl: slurm job ${SLURM_ARRAY_JOB_ID:-?} task $task on $(hostname) runs $run_dir"
exec "$1" exec-run "$run_dir"
"#;

/// Margin added to a run's own limit for Slurm's `--time` (seconds).
pub const TIME_MARGIN_S: f64 = 60.0;

/// What the user asked for on the command line.
#[derive(Debug, Clone, Default)]
pub struct SubmitOptions {
    pub partition: Option<String>,
    pub account: Option<String>,
    /// Throttle: at most this many tasks of the array run at once (`%T`).
    pub max_parallel: Option<u32>,
    /// Extra sbatch arguments, verbatim, one argv element each.
    pub sbatch_args: Vec<String>,
    /// The evalctl binary the tasks run; default: this executable.
    pub evalctl: Option<PathBuf>,
}

/// One run to submit: its directory (holding a `planned` run.json) and spec.
#[derive(Debug, Clone, Copy)]
pub struct SubmitItem<'a> {
    pub run_dir: &'a Path,
    pub spec: &'a RunSpec,
}

/// The per-task request of a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub struct TaskShape {
    pub cpus: u32,
    pub memory_mb: Option<u64>,
}

impl TaskShape {
    pub fn of(spec: &RunSpec) -> TaskShape {
        let cpus = spec
            .limits
            .cpus
            .filter(|c| c.is_finite() && *c > 0.0)
            .map(|c| c.ceil() as u32)
            .unwrap_or(1)
            .max(1);
        let memory_mb = spec.limits.memory.map(|b| b.0.div_ceil(1024 * 1024).max(1));
        TaskShape { cpus, memory_mb }
    }
}

/// Slurm `--time` in minutes for one run (see the module doc).
pub fn time_limit_min(spec: &RunSpec) -> u64 {
    let timeout = if spec.timeout_s.is_finite() && spec.timeout_s > 0.0 {
        spec.timeout_s
    } else {
        0.0
    };
    let total = timeout + spec.ladder.total_grace().as_secs_f64() + TIME_MARGIN_S;
    ((total / 60.0).ceil() as u64).max(1)
}

/// The sbatch argument vector of one batch (without `--parsable`, which the
/// client adds).
pub fn sbatch_args(record: &BatchRecord, batch_dir: &Path) -> Vec<OsString> {
    let k = record.runs.len().saturating_sub(1);
    let array = match record.max_parallel {
        Some(t) => format!("--array=0-{k}%{t}"),
        None => format!("--array=0-{k}"),
    };
    let mut args: Vec<OsString> = vec![
        format!("--job-name={}", super::batch::job_name(batch_dir)).into(),
        array.into(),
        format!("--time={}", record.time_limit_min).into(),
        "--nodes=1".into(),
        "--ntasks=1".into(),
        format!("--cpus-per-task={}", record.cpus_per_task).into(),
        // The task script redirects its own output into logs/: Slurm's
        // --output expands %-patterns in the whole path, which a results
        // root may contain.
        "--output=/dev/null".into(),
        "--error=/dev/null".into(),
    ];
    let mut chdir = OsString::from("--chdir=");
    chdir.push(batch_dir.as_os_str());
    args.push(chdir);
    if let Some(mb) = record.memory_mb {
        args.push(format!("--mem={mb}M").into());
    }
    if let Some(p) = &record.partition {
        args.push(format!("--partition={p}").into());
    }
    if let Some(a) = &record.account {
        args.push(format!("--account={a}").into());
    }
    args.extend(record.sbatch_args.iter().map(OsString::from));
    args.push(batch_dir.join(JOB_SCRIPT).into_os_string());
    args.push(record.evalctl.clone().into_os_string());
    args.push(batch_dir.join(RUNS_LIST).into_os_string());
    args.push(batch_dir.join(LOGS_DIR).into_os_string());
    args
}

/// Submit `items` (each with a `planned` run.json in its directory) as one
/// array job per [`TaskShape`]. Returns the batches, in shape order.
pub fn submit(
    client: &SlurmClient,
    root: &Path,
    items: &[SubmitItem<'_>],
    opts: &SubmitOptions,
) -> anyhow::Result<Vec<SlurmBatch>> {
    if items.is_empty() {
        return Ok(Vec::new());
    }
    if opts.max_parallel == Some(0) {
        bail!("--max-parallel must be at least 1");
    }
    let root = std::path::absolute(root)
        .with_context(|| format!("cannot resolve the results root {}", root.display()))?;
    let evalctl = match &opts.evalctl {
        Some(p) => p.clone(),
        None => std::env::current_exe().context("cannot find the path of this evalctl binary")?,
    };

    let mut groups: BTreeMap<TaskShape, Vec<&SubmitItem<'_>>> = BTreeMap::new();
    for item in items {
        groups
            .entry(TaskShape::of(item.spec))
            .or_default()
            .push(item);
    }

    let mut batches = Vec::new();
    for (n, (shape, group)) in groups.into_iter().enumerate() {
        let mut list = Vec::with_capacity(group.len() * 100);
        let mut runs = Vec::with_capacity(group.len());
        for item in &group {
            let abs = std::path::absolute(item.run_dir).with_context(|| {
                format!(
                    "cannot resolve the run directory {}",
                    item.run_dir.display()
                )
            })?;
            let bytes = abs.as_os_str().as_encoded_bytes();
            // One line per task: a path with a newline cannot be listed.
            if bytes.contains(&b'\n') || bytes.contains(&b'\r') {
                bail!(
                    "run directory {:?} contains a line break; rename the dataset, sequence or algorithm",
                    abs
                );
            }
            list.extend_from_slice(bytes);
            list.push(b'\n');
            runs.push(
                abs.strip_prefix(&root)
                    .map(Path::to_path_buf)
                    .unwrap_or(abs),
            );
        }
        let time_limit_min = group
            .iter()
            .map(|i| time_limit_min(i.spec))
            .max()
            .unwrap_or(1);

        let dir = root.join(SLURM_DIR).join(new_batch_name(n));
        std::fs::create_dir_all(dir.join(LOGS_DIR))
            .with_context(|| format!("cannot create the batch folder {}", dir.display()))?;
        write_atomic(&dir.join(RUNS_LIST), &list)
            .with_context(|| format!("cannot write {}", dir.join(RUNS_LIST).display()))?;
        let script = dir.join(JOB_SCRIPT);
        write_atomic(&script, TASK_SCRIPT.as_bytes())
            .with_context(|| format!("cannot write {}", script.display()))?;
        {
            use std::os::unix::fs::PermissionsExt;
            std::fs::set_permissions(&script, std::fs::Permissions::from_mode(0o755))
                .with_context(|| format!("cannot make {} executable", script.display()))?;
        }

        let mut record = BatchRecord {
            schema: BATCH_SCHEMA,
            job_id: 0,
            submitted_at: Utc::now(),
            runs,
            partition: opts.partition.clone(),
            account: opts.account.clone(),
            max_parallel: opts.max_parallel,
            time_limit_min,
            cpus_per_task: shape.cpus,
            memory_mb: shape.memory_mb,
            sbatch_args: opts.sbatch_args.clone(),
            evalctl: evalctl.clone(),
        };
        let args = sbatch_args(&record, &dir);
        record.job_id = client.sbatch(&args).with_context(|| {
            format!("submitting {} runs (batch {})", group.len(), dir.display())
        })?;
        if let Err(e) = write_json_atomic(&dir.join(BATCH_JSON), &record) {
            // Without batch.json nobody could follow or reconcile the job:
            // take it back rather than leave work nobody watches.
            let _ = client.cancel(record.job_id, None);
            return Err(e).with_context(|| {
                format!(
                    "cannot write {} (job {} was cancelled)",
                    dir.join(BATCH_JSON).display(),
                    record.job_id
                )
            });
        }
        batches.push(SlurmBatch { dir, record });
    }
    Ok(batches)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::manifest::algorithms::{Alignment, ByteSize, Limits};
    use crate::signals::ladder::SignalLadder;
    use crate::store::Invocation;

    fn spec(timeout_s: f64, cpus: Option<f64>, memory: Option<u64>) -> RunSpec {
        RunSpec {
            algorithm: "a".into(),
            build_identity: "local:x".into(),
            params_hash: "p".into(),
            parameters: Default::default(),
            dataset: "d".into(),
            sequence: "s".into(),
            sequence_sha256: "h".into(),
            trial: 0,
            sequence_dir: "/nonexistent".into(),
            sequence_duration_s: 1.0,
            invocation: Invocation::Local {
                command: vec!["/bin/true".into()],
                env: Default::default(),
            },
            timeout_s,
            idle_s: None,
            ladder: SignalLadder::default(),
            limits: Limits {
                memory: memory.map(ByteSize),
                cpus,
                pids: None,
            },
            alignment: Alignment::Sim3,
            analysis: Default::default(),
        }
    }

    #[test]
    fn time_limit_is_timeout_plus_ladder_plus_margin_in_minutes() {
        // 600 + 9 (default ladder 2+5+2) + 60 = 669 s → 12 min.
        assert_eq!(time_limit_min(&spec(600.0, None, None)), 12);
        // 0 + 9 + 60 = 69 s → 2 min; a broken timeout never yields 0.
        assert_eq!(time_limit_min(&spec(0.0, None, None)), 2);
        assert_eq!(time_limit_min(&spec(f64::NAN, None, None)), 2);
        assert_eq!(time_limit_min(&spec(111.0, None, None)), 3);
    }

    #[test]
    fn shape_rounds_cpus_and_memory_up() {
        let s = TaskShape::of(&spec(1.0, Some(1.5), Some(4 * 1024 * 1024 * 1024 + 1)));
        assert_eq!(s.cpus, 2);
        assert_eq!(s.memory_mb, Some(4097));
        let s = TaskShape::of(&spec(1.0, Some(0.0), None));
        assert_eq!((s.cpus, s.memory_mb), (1, None));
    }

    #[test]
    fn sbatch_argv_orders_user_args_last_and_passes_paths_as_arguments() {
        let record = BatchRecord {
            schema: BATCH_SCHEMA,
            job_id: 0,
            submitted_at: Utc::now(),
            runs: vec!["a".into(), "b".into(), "c".into()],
            partition: Some("gpu".into()),
            account: None,
            max_parallel: Some(2),
            time_limit_min: 12,
            cpus_per_task: 2,
            memory_mb: Some(512),
            sbatch_args: vec!["--time=3".into()],
            evalctl: "/opt/evalctl $(x)".into(),
        };
        let dir = Path::new("/r/.slurm/b 1");
        let args: Vec<String> = sbatch_args(&record, dir)
            .iter()
            .map(|a| a.to_string_lossy().into_owned())
            .collect();
        assert!(args.contains(&"--array=0-2%2".to_string()), "{args:?}");
        assert!(
            args.contains(&"--job-name=evalctl-b 1".to_string()),
            "{args:?}"
        );
        assert!(args.contains(&"--cpus-per-task=2".to_string()));
        assert!(args.contains(&"--mem=512M".to_string()));
        assert!(args.contains(&"--partition=gpu".to_string()));
        assert!(args.contains(&"--chdir=/r/.slurm/b 1".to_string()));
        let own_time = args
            .iter()
            .position(|a| a == "--time=12")
            .expect("own --time");
        let user_time = args
            .iter()
            .position(|a| a == "--time=3")
            .expect("user --time");
        assert!(
            own_time < user_time,
            "the user's option comes later and wins"
        );
        let n = args.len();
        assert_eq!(
            &args[n - 4..],
            &[
                "/r/.slurm/b 1/job.sh".to_string(),
                "/opt/evalctl $(x)".to_string(),
                "/r/.slurm/b 1/runs.list".to_string(),
                "/r/.slurm/b 1/logs".to_string(),
            ]
        );
    }

    #[test]
    fn task_script_contains_no_run_data() {
        // The script is a constant: its only inputs are its arguments and
        // SLURM_ARRAY_TASK_ID, and every expansion of them is quoted.
        assert!(TASK_SCRIPT.contains(r#"exec "$1" exec-run "$run_dir""#));
        assert!(TASK_SCRIPT.contains(r#"sed -n "$((task + 1))p" "$2""#));
    }
}
