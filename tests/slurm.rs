//! End-to-end tests: slurm — against the real single-node Slurm cluster that
//! `.ci/setup.d/30-slurm.sh` starts (munge, slurmctld, slurmd).
//!
//! Without a reachable controller the tests are skipped locally and fail
//! under CI (`CI=true`), where a missing service is a defect.

use std::ffi::OsString;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

use evalctl::exec::slurm::{SlurmClient, SlurmState, TaskInfo};
use evalctl::store::RunState;

use crate::support::bin::{evalctl_in, text as output_text};
use crate::support::files::{walk, write_executable};
use crate::support::sequence::write_phased_helix_sequence;

/// True when a Slurm controller answers; panics under CI when none does.
fn cluster_up() -> bool {
    let ok = Command::new("scontrol")
        .arg("ping")
        .output()
        .map(|o| o.status.success() && String::from_utf8_lossy(&o.stdout).contains("is UP"))
        .unwrap_or(false);
    if !ok {
        if std::env::var("CI").is_ok_and(|v| v == "true") {
            panic!("no Slurm controller answers `scontrol ping` (CI: .ci/setup.d/30-slurm.sh must start one)");
        }
        eprintln!("skipping: no Slurm controller (source .ci/setup first)");
    }
    ok
}

/// Poll `scontrol show job` until every task of `job` has finished.
fn wait_finished(client: &SlurmClient, job: u64, n: usize, limit: Duration) -> Vec<TaskInfo> {
    let start = Instant::now();
    loop {
        let tasks = client.show_job(job).expect("scontrol").expect("job known");
        if tasks.len() == n && tasks.iter().all(|t| t.state.is_finished()) {
            return tasks;
        }
        assert!(
            start.elapsed() < limit,
            "job {job} not finished after {limit:?}: {tasks:?}"
        );
        std::thread::sleep(Duration::from_millis(500));
    }
}

fn wait_running(client: &SlurmClient, job: u64, task: u32, limit: Duration) {
    let start = Instant::now();
    loop {
        let tasks = client.show_job(job).expect("scontrol").expect("job known");
        if tasks
            .iter()
            .any(|t| t.task_id == task && t.state == SlurmState::Running)
        {
            return;
        }
        assert!(
            start.elapsed() < limit,
            "task {task} of {job} never ran: {tasks:?}"
        );
        std::thread::sleep(Duration::from_millis(300));
    }
}

fn write_script(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    write_executable(&p, text);
    p
}

/// A plain `sbatch --array` job (no evalctl inside): the client submits it,
/// parses every task's final state and exit code from `scontrol show job -o`,
/// and cancels a running and a pending task; the states map onto run states.
#[test]
fn plain_array_job_states_exit_codes_and_cancel() {
    if !cluster_up() {
        return;
    }
    let tmp = tempfile::tempdir().expect("tempdir");
    let script = write_script(
        tmp.path(),
        "job.sh",
        "#!/bin/sh\ncase \"$SLURM_ARRAY_TASK_ID\" in\n0) exit 0;;\n1) exit 3;;\n*) sleep 300;;\nesac\n",
    );
    let client = SlurmClient::default();
    let mut args: Vec<OsString> = vec![
        "--array=0-3%3".into(),
        "--time=5".into(),
        "--cpus-per-task=1".into(),
        "--output=/dev/null".into(),
        "--job-name=evalctl-test-plain".into(),
    ];
    args.push(script.into_os_string());
    let job = client.sbatch(&args).expect("sbatch");
    // Task 2 runs (throttle 3 lets 0, 1, 2 start); task 3 waits for a slot.
    wait_running(&client, job, 2, Duration::from_secs(60));
    client.cancel(job, Some(2)).expect("scancel running task");
    client.cancel(job, Some(3)).expect("scancel pending task");
    let tasks = wait_finished(&client, job, 4, Duration::from_secs(60));
    let by = |i: u32| tasks.iter().find(|t| t.task_id == i).expect("task");
    assert_eq!(by(0).state, SlurmState::Completed);
    assert_eq!(by(0).exit_code, Some(0));
    assert_eq!(by(1).state, SlurmState::Failed);
    assert_eq!(by(1).exit_code, Some(3));
    assert_eq!(by(1).reason, "NonZeroExitCode");
    assert_eq!(by(2).state, SlurmState::Cancelled);
    assert_eq!(by(3).state, SlurmState::Cancelled);
    assert!(tasks.iter().all(|t| t.array_job_id == job));
    assert!(by(0).node.is_some(), "a task that ran names its node");
    // A run whose task ended this way without writing run.json:
    assert_eq!(
        by(2).state.run_state_without_record(),
        RunState::Interrupted
    );
    assert_eq!(by(1).state.run_state_without_record(), RunState::Crashed);
    // Cancelling a finished job is not an error.
    client.cancel(job, None).expect("scancel finished job");
    // An unknown job is `None`, not an error.
    assert!(client.show_job(999_999_999).expect("scontrol").is_none());
}

// ---------------------------------------------------------------------------
// evalctl run --executor slurm, end to end.

/// The test runner (runner API: `run <sequence_dir> <calibration.yaml>
/// <output_dir> <params.yaml>`): poses = ground truth + a deterministic
/// wobble of amplitude `amp` (params.yaml), so every metric is a fixed
/// number. Sequences named `*fail*` exit 3, `*slow*` and `*hang*` sleep —
/// unless `EVALCTL_TEST_HEALED` is set (the resume of the failure test).
const RUNNER: &str = r##"#!/bin/sh
set -eu
seq="$1"; out="$3"; params="$4"
amp="$(sed -n 's/^amp: *//p' "$params")"
if [ -z "${EVALCTL_TEST_HEALED:-}" ]; then
    case "$(basename "$seq")" in
        *fail*) echo "failing on purpose" >&2; exit 3 ;;
        *slow*|*hang*) sleep 600 ;;
    esac
fi
awk -v amp="$amp" '!/^#/ && NF == 8 {
    i++; printf "%s %.9f %.9f %.9f %s %s %s %s\n", $1, $2 + amp * sin(7 * i), $3 + amp * cos(5 * i), $4 + 0.5 * amp * sin(3 * i), $5, $6, $7, $8
}' "$seq/groundtruth.txt" > "$out/poses.txt.tmp"
mv "$out/poses.txt.tmp" "$out/poses.txt"
mkdir -p "$out/extra"
awk 'BEGIN { print "# paced: no" } !/^#/ && NF == 2 { i++; printf "%s 0.%03d\n", $1, i }' "$seq/rgb.txt" > "$out/extra/frame_times.txt"
"##;

/// A workspace: data root with `dataset` and `sequences`, a manifest with
/// `algos` (name, amp), the runner.
struct Workspace {
    _tmp: tempfile::TempDir,
    root: PathBuf,
}

impl Workspace {
    fn new(dataset: &str, sequences: &[&str], algos: &[(&str, f64)]) -> Self {
        let tmp = tempfile::tempdir().expect("tempdir");
        let root = tmp.path().to_path_buf();
        for (i, s) in sequences.iter().enumerate() {
            write_phased_helix_sequence(&root.join("data").join(dataset).join(s), i as f64 * 0.7);
        }
        write_script(&root, "runner.sh", RUNNER);
        let mut yaml = String::from("algorithms:\n");
        for (name, amp) in algos {
            yaml.push_str(&format!(
                "  {name}:\n    description: test runner (ground truth + wobble)\n    sensor: mono\n    executors: [local]\n    local: {{ command: [./runner.sh] }}\n    parameters: {{ amp: {amp} }}\n    timeout: {{ factor: 1, constant: 600 }}\n    ladder: [ {{ signal: SIGINT, grace: 1 }}, {{ signal: SIGTERM, grace: 1 }}, {{ signal: SIGKILL, grace: 1 }} ]\n"
            ));
        }
        std::fs::write(root.join("algorithms.yaml"), yaml).expect("manifest");
        Workspace { _tmp: tmp, root }
    }

    fn evalctl(&self) -> Command {
        let mut c = evalctl_in(&self.root);
        c.env_remove("EVALCTL_TEST_HEALED");
        c
    }

    /// `evalctl run` arguments for `results` (relative to the workspace).
    fn run_args(&self, dataset: &str, algos: &str, results: &str) -> Vec<String> {
        [
            "run",
            "--algo",
            algos,
            "--dataset",
            dataset,
            "--data-root",
            "data",
            "--manifest",
            "algorithms.yaml",
            "--results",
            results,
        ]
        .iter()
        .map(|s| s.to_string())
        .collect()
    }
}

fn records(results: &Path) -> Vec<(PathBuf, serde_json::Value)> {
    let mut out = Vec::new();
    for d in evalctl::store::scan::run_dirs(results) {
        let text = std::fs::read_to_string(d.join("run.json")).expect("run.json");
        out.push((d, serde_json::from_str(&text).expect("run.json is JSON")));
    }
    out
}

fn batches(results: &Path) -> Vec<evalctl::exec::slurm::SlurmBatch> {
    let (b, warnings) = evalctl::exec::slurm::list_batches(results);
    assert!(warnings.is_empty(), "{warnings:?}");
    b
}

/// 2 algorithms × 4 sequences with `--max-parallel 2` through Slurm
/// (`--detach`, then `evalctl status` until done) give the same run keys,
/// states and metrics.json numbers as the local executor.
#[test]
fn matrix_through_slurm_matches_local_executor() {
    if !cluster_up() {
        return;
    }
    let ws = Workspace::new(
        "synth",
        // A hostile name: were it ever interpolated into a shell line, `touch`
        // would leave a file named PWNED behind.
        &["seq_a", "seq_b", "seq_c", "seq d $(touch PWNED)"],
        &[("wobble_small", 0.01), ("wobble_large", 0.04)],
    );
    let local = ws
        .evalctl()
        .args(ws.run_args("synth", "wobble_small,wobble_large", "res_local"))
        .args(["--executor", "local", "--jobs", "2"])
        .output()
        .expect("evalctl run local");
    assert!(local.status.success(), "{}", output_text(&local));

    let submit = ws
        .evalctl()
        .args(ws.run_args("synth", "wobble_small,wobble_large", "res_slurm"))
        .args(["--executor", "slurm", "--max-parallel", "2", "--detach"])
        .output()
        .expect("evalctl run slurm");
    assert!(submit.status.success(), "{}", output_text(&submit));
    let res_slurm = ws.root.join("res_slurm");
    let b = batches(&res_slurm);
    assert_eq!(b.len(), 1, "one sbatch for one resource shape");
    assert_eq!(b[0].record.runs.len(), 8);
    assert_eq!(b[0].record.max_parallel, Some(2));
    assert_eq!(
        b[0].record.time_limit_min, 12,
        "600 s + 3 s ladder + 60 s margin → 11 min 3 s → 12 min"
    );

    // Detached: `evalctl status` reconciles and shows the picture.
    let start = Instant::now();
    let status_text = loop {
        let st = ws
            .evalctl()
            .args(["status", "--results", "res_slurm"])
            .output()
            .expect("evalctl status");
        assert!(st.status.success(), "{}", output_text(&st));
        let text = String::from_utf8_lossy(&st.stdout).into_owned();
        if text.contains("8 run(s): 8 analysed") {
            break text;
        }
        assert!(
            start.elapsed() < Duration::from_secs(180),
            "slurm matrix not done after 180 s:\n{text}"
        );
        std::thread::sleep(Duration::from_secs(1));
    };
    assert!(status_text.contains("wobble_large"), "{status_text}");

    let mut local_recs = records(&ws.root.join("res_local"));
    let mut slurm_recs = records(&res_slurm);
    assert_eq!(local_recs.len(), 8);
    assert_eq!(slurm_recs.len(), 8);
    local_recs.sort_by(|a, b| a.1["run_key"].as_str().cmp(&b.1["run_key"].as_str()));
    slurm_recs.sort_by(|a, b| a.1["run_key"].as_str().cmp(&b.1["run_key"].as_str()));
    for ((ld, l), (sd, s)) in local_recs.iter().zip(&slurm_recs) {
        assert_eq!(l["run_key"], s["run_key"], "same plan, same keys");
        assert_eq!(l["state"], "analysed", "{}", ld.display());
        assert_eq!(s["state"], "analysed", "{}", sd.display());
        assert_eq!(l["execution_state"], s["execution_state"]);
        assert_eq!(l["exit"], s["exit"]);
        assert_eq!(s["executor"], "slurm");
        // The node filled the same cost and provenance fields as the local
        // executor: frame times of 1..=60 ms (median 30.5, nearest-rank p95
        // the 57th), RTF = 5.9 s / wall, the node's host.
        for (r, d) in [(l, ld), (s, sd)] {
            let res = &r["resources"];
            let lat = &res["latency"];
            assert_eq!(lat["frames"], 60, "{}: {res}", d.display());
            assert_eq!(
                (lat["p95_s"].as_f64(), lat["max_s"].as_f64()),
                (Some(0.057), Some(0.060))
            );
            assert!((lat["median_s"].as_f64().expect("median") - 0.0305).abs() < 1e-12);
            assert_eq!(res["paced"], false);
            let wall = res["wall_s"].as_f64().expect("wall");
            let dur = res["sequence_duration_s"].as_f64().expect("duration");
            assert!((dur - 5.9).abs() < 1e-9, "{res}");
            assert_eq!(res["real_time_factor"].as_f64(), Some(dur / wall));
            assert!(
                res["cpu_s"].as_f64().is_some() && res["peak_memory_bytes"].as_u64().is_some(),
                "{res}"
            );
            assert!(d.join("extra/resources.csv").is_file(), "{}", d.display());
            let prov = &r["provenance"];
            assert_eq!(
                prov["host"]["hostname"],
                evalctl::store::lock::hostname().as_str(),
                "{prov}"
            );
            assert_eq!(prov["evalctl_version"], env!("CARGO_PKG_VERSION"));
            assert_eq!(prov["parameters"], r["spec"]["parameters"]);
        }
        let lm: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(ld.join("analysis/metrics.json")).expect("local metrics"),
        )
        .expect("json");
        let sm: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(sd.join("analysis/metrics.json")).expect("slurm metrics"),
        )
        .expect("json");
        assert_eq!(lm, sm, "metrics.json of {} differ", sd.display());
        let rmse = sm["ate"]["rmse"].as_f64().expect("ate.rmse");
        assert!(
            rmse > 0.001 && rmse < 0.1,
            "wobble gives a real error: {rmse}"
        );
        assert_eq!(sm["n_matched"], 60);
    }
    // The larger wobble has the larger error (the numbers are real).
    let rmse_of = |algo: &str| -> f64 {
        slurm_recs
            .iter()
            .filter(|(_, r)| r["spec"]["algorithm"] == algo)
            .map(|(d, _)| {
                let m: serde_json::Value = serde_json::from_str(
                    &std::fs::read_to_string(d.join("analysis/metrics.json")).expect("metrics"),
                )
                .expect("json");
                m["ate"]["rmse"].as_f64().expect("rmse")
            })
            .sum::<f64>()
    };
    assert!(rmse_of("wobble_large") > 2.0 * rmse_of("wobble_small"));

    let pwned: Vec<PathBuf> = walk(&ws.root)
        .into_iter()
        .filter(|p| p.file_name().is_some_and(|n| n == "PWNED"))
        .collect();
    assert!(pwned.is_empty(), "a name reached a shell: {pwned:?}");

    // A second identical run submits nothing: everything is analysed.
    let again = ws
        .evalctl()
        .args(ws.run_args("synth", "wobble_small,wobble_large", "res_slurm"))
        .args(["--executor", "slurm", "--max-parallel", "2"])
        .output()
        .expect("evalctl run slurm again");
    assert!(again.status.success(), "{}", output_text(&again));
    assert_eq!(
        batches(&res_slurm).len(),
        1,
        "no new sbatch: {}",
        output_text(&again)
    );
}

/// A run that fails, one that exceeds its Slurm time limit and one cancelled
/// with `scancel` end failed / timed_out / interrupted (evalctl follows the
/// job); the resume re-submits exactly those three, which then succeed.
#[test]
fn failure_time_limit_scancel_and_resume() {
    if !cluster_up() {
        return;
    }
    let ws = Workspace::new(
        "flaky",
        &["a_ok", "b_fail", "c_slow", "d_hang"],
        &[("wobble", 0.01)],
    );
    let mut args = ws.run_args("flaky", "wobble", "res");
    // The run's own timeout is 600 s; Slurm's one minute hits first.
    args.extend(["--executor", "slurm", "--sbatch-arg=--time=1"].map(String::from));
    let child = ws
        .evalctl()
        .args(&args)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("evalctl run");
    let res = ws.root.join("res");
    let start = Instant::now();
    let batch = loop {
        if let Some(b) = batches(&res).into_iter().next() {
            break b;
        }
        assert!(start.elapsed() < Duration::from_secs(60), "no batch.json");
        std::thread::sleep(Duration::from_millis(200));
    };
    let hang = batch
        .record
        .runs
        .iter()
        .position(|r| r.starts_with("flaky/d_hang"))
        .expect("d_hang is in the batch") as u32;
    let client = SlurmClient::default();
    // Wait until exec-run started the runner, then scancel that one task.
    let hang_dir = res.join(&batch.record.runs[hang as usize]);
    let start = Instant::now();
    loop {
        let rec: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(hang_dir.join("run.json")).expect("run.json"),
        )
        .expect("json");
        if rec["state"] == "running" {
            break;
        }
        assert!(
            start.elapsed() < Duration::from_secs(90),
            "d_hang never ran: {rec}"
        );
        std::thread::sleep(Duration::from_millis(200));
    }
    client
        .cancel(batch.record.job_id, Some(hang))
        .expect("scancel task");
    let out = child.wait_with_output().expect("evalctl run ends");
    let text = output_text(&out);
    assert_eq!(
        out.status.code(),
        Some(130),
        "an interrupted run → 130\n{text}"
    );

    let state_of = |name: &str| -> String {
        let (_, r) = records(&res)
            .into_iter()
            .find(|(d, _)| d.starts_with(res.join("flaky").join(name)))
            .expect("record");
        r["state"].as_str().unwrap_or("?").to_string()
    };
    assert_eq!(state_of("a_ok"), "analysed", "{text}");
    assert_eq!(state_of("b_fail"), "failed", "{text}");
    assert_eq!(state_of("c_slow"), "timed_out", "{text}");
    assert_eq!(state_of("d_hang"), "interrupted", "{text}");
    let ok_before = std::fs::read(
        records(&res)
            .into_iter()
            .find(|(d, _)| d.starts_with(res.join("flaky/a_ok")))
            .expect("a_ok")
            .0
            .join("run.json"),
    )
    .expect("read");

    // Resume with the same arguments: exactly the three unfinished runs.
    let out = ws
        .evalctl()
        .args(&args)
        .env("EVALCTL_TEST_HEALED", "1")
        .output()
        .expect("evalctl run (resume)");
    assert!(out.status.success(), "{}", output_text(&out));
    let all = batches(&res);
    assert_eq!(all.len(), 2, "one new sbatch");
    let mut resubmitted: Vec<String> = all[1]
        .record
        .runs
        .iter()
        .map(|r| {
            r.components()
                .nth(1)
                .expect("sequence")
                .as_os_str()
                .to_string_lossy()
                .into_owned()
        })
        .collect();
    resubmitted.sort();
    assert_eq!(resubmitted, vec!["b_fail", "c_slow", "d_hang"]);
    for name in ["a_ok", "b_fail", "c_slow", "d_hang"] {
        assert_eq!(state_of(name), "analysed", "{name} after resume");
    }
    let ok_after = std::fs::read(
        records(&res)
            .into_iter()
            .find(|(d, _)| d.starts_with(res.join("flaky/a_ok")))
            .expect("a_ok")
            .0
            .join("run.json"),
    )
    .expect("read");
    assert_eq!(ok_before, ok_after, "the finished run was not touched");
}

/// Ctrl-C (SIGINT) to a following `evalctl run` cancels the array: the
/// running task's exec-run stops its runner through the ladder, the pending
/// one never starts; both end `interrupted` and evalctl exits 130.
#[test]
fn ctrl_c_cancels_the_array() {
    if !cluster_up() {
        return;
    }
    let ws = Workspace::new("stuck", &["a_hang", "b_hang"], &[("wobble", 0.01)]);
    let mut args = ws.run_args("stuck", "wobble", "res");
    args.extend(["--executor", "slurm", "--max-parallel", "1"].map(String::from));
    let child = ws
        .evalctl()
        .args(&args)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("evalctl run");
    let res = ws.root.join("res");
    let start = Instant::now();
    loop {
        let running = records(&res).iter().any(|(_, r)| r["state"] == "running");
        if running {
            break;
        }
        assert!(start.elapsed() < Duration::from_secs(90), "no run started");
        std::thread::sleep(Duration::from_millis(200));
    }
    let pid = nix::unistd::Pid::from_raw(child.id() as i32);
    nix::sys::signal::kill(pid, nix::sys::signal::Signal::SIGINT).expect("SIGINT");
    let out = child.wait_with_output().expect("evalctl ends");
    let text = output_text(&out);
    assert_eq!(out.status.code(), Some(130), "{text}");
    let recs = records(&res);
    assert_eq!(recs.len(), 2);
    for (d, r) in &recs {
        assert_eq!(r["state"], "interrupted", "{}: {text}", d.display());
    }
    let b = batches(&res);
    let tasks = SlurmClient::default()
        .show_job(b[0].record.job_id)
        .expect("scontrol")
        .expect("job known");
    assert!(
        tasks.iter().all(|t| t.state == SlurmState::Cancelled),
        "{tasks:?}"
    );
}

/// A run whose task is still queued in an earlier job is not submitted
/// again; once that job is cancelled, `evalctl status` marks the run
/// `interrupted` (it never started) and the next `evalctl run` submits it.
#[test]
fn queued_runs_are_not_submitted_twice() {
    if !cluster_up() {
        return;
    }
    let ws = Workspace::new("held", &["only"], &[("wobble", 0.01)]);
    let mut args = ws.run_args("held", "wobble", "res");
    args.extend(["--executor", "slurm", "--detach"].map(String::from));
    let first = ws
        .evalctl()
        .args(&args)
        .arg("--sbatch-arg=--hold")
        .output()
        .expect("evalctl run (held)");
    assert!(first.status.success(), "{}", output_text(&first));
    let res = ws.root.join("res");
    let job = batches(&res)[0].record.job_id;

    let second = ws
        .evalctl()
        .args(&args)
        .output()
        .expect("evalctl run again");
    assert!(second.status.success(), "{}", output_text(&second));
    assert_eq!(
        batches(&res).len(),
        1,
        "still queued: not submitted again\n{}",
        output_text(&second)
    );
    assert!(
        String::from_utf8_lossy(&second.stderr).contains("still queued or running"),
        "{}",
        output_text(&second)
    );

    SlurmClient::default().cancel(job, None).expect("scancel");
    let start = Instant::now();
    loop {
        let st = ws
            .evalctl()
            .args(["status", "--results", "res"])
            .output()
            .expect("evalctl status");
        let text = String::from_utf8_lossy(&st.stdout).into_owned();
        if text.contains("1 run(s): 1 interrupted") {
            break;
        }
        assert!(
            start.elapsed() < Duration::from_secs(30),
            "{}",
            output_text(&st)
        );
        std::thread::sleep(Duration::from_millis(500));
    }
    let rec = &records(&res)[0].1;
    assert_eq!(rec["details"]["slurm_state"], "CANCELLED", "{rec}");

    let third = ws
        .evalctl()
        .args(ws.run_args("held", "wobble", "res"))
        .args(["--executor", "slurm"])
        .output()
        .expect("evalctl run (resume)");
    assert!(third.status.success(), "{}", output_text(&third));
    assert_eq!(batches(&res).len(), 2);
    assert_eq!(records(&res)[0].1["state"], "analysed");
}
