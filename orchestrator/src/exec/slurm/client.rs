//! A thin client of the Slurm command-line tools: `sbatch`, `scontrol`, `scancel`.
//!
//! evalctl talks to Slurm only through its commands, spawned with argument
//! vectors (never a shell), so it works on any cluster where a user can
//! submit jobs — no REST daemon (`slurmrestd`) and no accounting database
//! (`sacct`) are needed. The controller keeps finished jobs in memory for
//! `MinJobAge` seconds (default 300); within that window
//! `scontrol show job -o <id>` gives the final state and exit code of every
//! array task, which is all the follower needs. After it, the run directories
//! are the only record (see reconcile.rs).
//!
//! Parsing `scontrol show job -o`: one line per job record, `Key=Value` pairs
//! separated by spaces. Values of some later keys (`Command=`, `WorkDir=`,
//! `StdOut=`) may contain spaces, so we read only the keys we need, all of
//! which precede those, and take the first occurrence of each. The pending
//! part of an array is one record whose `ArrayTaskId` is a range list
//! (`0-4,6-999%2`: tasks 0..4 and 6..999, throttle 2); started tasks have a
//! record each.

use std::collections::BTreeMap;
use std::ffi::OsString;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

use thiserror::Error;

use super::state::SlurmState;

/// Errors from the Slurm commands.
#[derive(Debug, Error)]
pub enum SlurmError {
    #[error("cannot run `{program}`: {source} (is Slurm's client installed and on PATH? On Debian: apt-get install slurm-client)")]
    Spawn {
        program: String,
        #[source]
        source: std::io::Error,
    },
    #[error("`{program} {args}` failed ({status}): {stderr}")]
    Failed {
        program: String,
        args: String,
        status: String,
        stderr: String,
    },
    #[error("`sbatch --parsable` printed {0:?}, not a job id")]
    BadJobId(String),
}

/// One array task as `scontrol show job -o` reports it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TaskInfo {
    /// The array job id (the id `sbatch` printed).
    pub array_job_id: u64,
    /// The task index (`$SLURM_ARRAY_TASK_ID`).
    pub task_id: u32,
    /// The task's own job id once it started (the array id while pending).
    pub job_id: u64,
    /// `JobName=`.
    pub job_name: String,
    pub state: SlurmState,
    /// `Reason=` (why pending, or why it ended: `NonZeroExitCode`, `TimeLimit`).
    pub reason: String,
    /// `ExitCode=code:signal` of the batch script.
    pub exit_code: Option<i32>,
    pub exit_signal: Option<i32>,
    /// `NodeList=` once started.
    pub node: Option<String>,
    pub start_time: Option<String>,
    pub end_time: Option<String>,
}

/// Where the Slurm commands are. By default they are found on `PATH` and read
/// `SLURM_CONF` from the environment, like any Slurm user's shell.
#[derive(Debug, Clone)]
pub struct SlurmClient {
    pub sbatch: PathBuf,
    pub scontrol: PathBuf,
    pub scancel: PathBuf,
}

impl Default for SlurmClient {
    fn default() -> Self {
        SlurmClient {
            sbatch: "sbatch".into(),
            scontrol: "scontrol".into(),
            scancel: "scancel".into(),
        }
    }
}

impl SlurmClient {
    /// Submit a batch script: `sbatch --parsable <args…>`; returns the job id.
    ///
    /// `args` are passed as one argv each (options, then the script path and
    /// its arguments) — nothing is interpreted by a shell.
    pub fn sbatch(&self, args: &[OsString]) -> Result<u64, SlurmError> {
        let mut full: Vec<OsString> = vec!["--parsable".into()];
        full.extend(args.iter().cloned());
        let out = run(&self.sbatch, &full)?;
        let text = String::from_utf8_lossy(&out.stdout);
        parse_parsable(&text)
    }

    /// All records of job `job_id` (an array: every task). `Ok(None)` when the
    /// controller no longer knows the job (aged out after `MinJobAge`, or
    /// never existed).
    pub fn show_job(&self, job_id: u64) -> Result<Option<Vec<TaskInfo>>, SlurmError> {
        let args: Vec<OsString> = vec![
            "show".into(),
            "job".into(),
            "-o".into(),
            job_id.to_string().into(),
        ];
        let out = spawn(&self.scontrol, &args)?;
        if !out.status.success() {
            let stderr = String::from_utf8_lossy(&out.stderr);
            if stderr.contains("Invalid job id") {
                return Ok(None);
            }
            return Err(failed(&self.scontrol, &args, &out));
        }
        let text = String::from_utf8_lossy(&out.stdout);
        Ok(Some(parse_show_job(&text)))
    }

    /// [`SlurmClient::show_job`], but a job whose name is not `name` counts
    /// as unknown: the id was reused by another job after the controller
    /// lost its state.
    pub fn show_named_job(
        &self,
        job_id: u64,
        name: &str,
    ) -> Result<Option<Vec<TaskInfo>>, SlurmError> {
        Ok(self
            .show_job(job_id)?
            .filter(|tasks| tasks.iter().all(|t| t.job_name == name)))
    }

    /// `scancel <job_id>` (the whole array) or `scancel <job_id>_<task>`.
    /// Cancelling a job that already ended is not an error.
    pub fn cancel(&self, job_id: u64, task: Option<u32>) -> Result<(), SlurmError> {
        let target = match task {
            Some(t) => format!("{job_id}_{t}"),
            None => job_id.to_string(),
        };
        let args: Vec<OsString> = vec![target.into()];
        let out = spawn(&self.scancel, &args)?;
        if out.status.success() {
            return Ok(());
        }
        let stderr = String::from_utf8_lossy(&out.stderr);
        if stderr.contains("already completing or completed") || stderr.contains("Invalid job id") {
            return Ok(());
        }
        Err(failed(&self.scancel, &args, &out))
    }
}

fn spawn(program: &Path, args: &[OsString]) -> Result<Output, SlurmError> {
    Command::new(program)
        .args(args)
        .stdin(Stdio::null())
        .output()
        .map_err(|source| SlurmError::Spawn {
            program: program.display().to_string(),
            source,
        })
}

fn run(program: &Path, args: &[OsString]) -> Result<Output, SlurmError> {
    let out = spawn(program, args)?;
    if out.status.success() {
        Ok(out)
    } else {
        Err(failed(program, args, &out))
    }
}

fn failed(program: &Path, args: &[OsString], out: &Output) -> SlurmError {
    SlurmError::Failed {
        program: program.display().to_string(),
        args: args
            .iter()
            .map(|a| a.to_string_lossy().into_owned())
            .collect::<Vec<_>>()
            .join(" "),
        status: out.status.to_string(),
        stderr: String::from_utf8_lossy(&out.stderr).trim().to_string(),
    }
}

/// `sbatch --parsable` prints `jobid` or `jobid;cluster`.
pub fn parse_parsable(text: &str) -> Result<u64, SlurmError> {
    let t = text.trim();
    let id = t.split(';').next().unwrap_or("");
    id.parse().map_err(|_| SlurmError::BadJobId(t.to_string()))
}

/// The value of the first `Key=` field of a `scontrol -o` line.
fn field<'a>(line: &'a str, key: &str) -> Option<&'a str> {
    let mut search = 0;
    while let Some(pos) = line[search..].find(key) {
        let at = search + pos;
        let starts_token = at == 0 || line.as_bytes()[at - 1] == b' ';
        let rest = &line[at + key.len()..];
        if starts_token && rest.starts_with('=') {
            let value = &rest[1..];
            let end = value.find(' ').unwrap_or(value.len());
            return Some(&value[..end]);
        }
        search = at + key.len();
    }
    None
}

/// Expand an `ArrayTaskId` list: `3`, `0-4,6-999%2`, `1-9:2` (step).
pub fn expand_task_ids(text: &str) -> Vec<u32> {
    let list = text.split('%').next().unwrap_or("");
    let mut out = Vec::new();
    for part in list.split(',').filter(|p| !p.is_empty()) {
        let (range, step) = match part.split_once(':') {
            Some((r, s)) => (r, s.parse::<u32>().unwrap_or(1).max(1)),
            None => (part, 1),
        };
        match range.split_once('-') {
            Some((a, b)) => {
                if let (Ok(a), Ok(b)) = (a.parse::<u32>(), b.parse::<u32>()) {
                    out.extend((a..=b).step_by(step as usize));
                }
            }
            None => {
                if let Ok(a) = range.parse() {
                    out.push(a);
                }
            }
        }
    }
    out
}

fn time_field(line: &str, key: &str) -> Option<String> {
    field(line, key)
        .filter(|v| !v.is_empty() && *v != "Unknown" && *v != "None")
        .map(str::to_string)
}

/// Parse the output of `scontrol show job -o`: one [`TaskInfo`] per array
/// task (a pending range record expands into one entry per index). Lines
/// that are not array records (a plain job) get task id 0. Sorted by task id.
pub fn parse_show_job(text: &str) -> Vec<TaskInfo> {
    let mut by_task: BTreeMap<u32, TaskInfo> = BTreeMap::new();
    for line in text.lines() {
        let line = line.trim();
        let Some(job_id) = field(line, "JobId").and_then(|v| v.parse::<u64>().ok()) else {
            continue;
        };
        let array_job_id = field(line, "ArrayJobId")
            .and_then(|v| v.parse().ok())
            .unwrap_or(job_id);
        let tasks = field(line, "ArrayTaskId")
            .map(expand_task_ids)
            .unwrap_or_else(|| vec![0]);
        let state = SlurmState::parse(field(line, "JobState").unwrap_or(""));
        let (exit_code, exit_signal) = match field(line, "ExitCode").and_then(|v| v.split_once(':'))
        {
            Some((c, s)) => (c.parse().ok(), s.parse().ok()),
            None => (None, None),
        };
        let node = field(line, "NodeList")
            .filter(|v| !v.is_empty() && *v != "(null)")
            .map(str::to_string);
        for task_id in tasks {
            by_task.insert(
                task_id,
                TaskInfo {
                    array_job_id,
                    task_id,
                    job_id,
                    job_name: field(line, "JobName").unwrap_or("").to_string(),
                    state: state.clone(),
                    reason: field(line, "Reason").unwrap_or("").to_string(),
                    exit_code,
                    exit_signal,
                    node: node.clone(),
                    start_time: time_field(line, "StartTime"),
                    end_time: time_field(line, "EndTime"),
                },
            );
        }
    }
    by_task.into_values().collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    // Lines as printed by Slurm 22.05 (Debian 12) for `sbatch --array=0-3%2`,
    // trimmed after the fields we read.
    const SHOW: &str = "\
JobId=1 ArrayJobId=1 ArrayTaskId=2-3%2 ArrayTaskThrottle=2 JobName=j.sh UserId=root(0) JobState=PENDING Reason=JobArrayTaskLimit Dependency=(null) ExitCode=0:0 RunTime=00:00:00 TimeLimit=00:01:00 StartTime=Unknown EndTime=Unknown NodeList= Command=/tmp/a b/j.sh WorkDir=/tmp/a JobState=RUNNING
JobId=3 ArrayJobId=1 ArrayTaskId=1 ArrayTaskThrottle=2 JobName=j.sh JobState=FAILED Reason=NonZeroExitCode ExitCode=3:0 StartTime=2026-12-13T15:20:30 EndTime=2026-12-13T15:20:30 NodeList=vm BatchHost=vm
JobId=4 ArrayJobId=1 ArrayTaskId=0 ArrayTaskThrottle=2 JobName=j.sh JobState=TIMEOUT Reason=TimeLimit ExitCode=0:15 StartTime=2026-12-13T15:20:32 EndTime=2026-12-13T15:21:52 NodeList=vm
";

    #[test]
    fn parses_array_records_and_expands_pending_ranges() {
        let tasks = parse_show_job(SHOW);
        assert_eq!(tasks.len(), 4);
        let ids: Vec<u32> = tasks.iter().map(|t| t.task_id).collect();
        assert_eq!(ids, vec![0, 1, 2, 3]);
        assert_eq!(tasks[0].state, SlurmState::Timeout);
        assert_eq!(tasks[0].exit_signal, Some(15));
        assert_eq!(tasks[0].job_id, 4);
        assert_eq!(tasks[0].job_name, "j.sh");
        assert_eq!(tasks[1].state, SlurmState::Failed);
        assert_eq!(tasks[1].exit_code, Some(3));
        assert_eq!(tasks[1].reason, "NonZeroExitCode");
        assert_eq!(tasks[1].node.as_deref(), Some("vm"));
        // The pending record: first JobState wins over a later look-alike in a path.
        assert_eq!(tasks[2].state, SlurmState::Pending);
        assert_eq!(tasks[3].array_job_id, 1);
        assert_eq!(tasks[3].node, None);
        assert_eq!(tasks[3].start_time, None);
    }

    #[test]
    fn expands_task_id_lists() {
        assert_eq!(expand_task_ids("5"), vec![5]);
        assert_eq!(expand_task_ids("0-2,6-7%2"), vec![0, 1, 2, 6, 7]);
        assert_eq!(expand_task_ids("1-9:4"), vec![1, 5, 9]);
        assert_eq!(expand_task_ids("0-999%2").len(), 1000);
        assert!(expand_task_ids("garbage").is_empty());
    }

    #[test]
    fn parses_parsable_output() {
        assert_eq!(parse_parsable("123\n").expect("id"), 123);
        assert_eq!(parse_parsable("77;cluster\n").expect("id"), 77);
        assert!(parse_parsable("Submitted batch job 5").is_err());
    }

    #[test]
    fn field_needs_a_token_boundary() {
        let line = "JobId=9 ArrayJobId=8 XJobState=BAD JobState=RUNNING";
        assert_eq!(field(line, "JobId"), Some("9"));
        assert_eq!(field(line, "JobState"), Some("RUNNING"));
    }
}
