//! End-to-end tests of the execution core: they drive the real `evalctl`
//! binary on real processes (small `/bin/sh` runners written by the tests) over
//! tiny canonical sequences generated here from a fixed seed.
//!
//! Each runner appends one line to `<algorithm dir>/<run key>.count` when it
//! starts (outside the run directory, which a re-run cleans), so the tests can
//! tell exactly which runs were executed how often.

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

use evalctl::store::{self, Metrics, RunRecord, RunState, StopReason};
use http_server::{Resource, Server};

use crate::support::archives::tar_gz_of_files;
use crate::support::bin::{interrupt, wait_until, BIN};
use crate::support::burn::burn_runner_body;
use crate::support::files::write_executable;
use crate::support::frames::png;
use crate::support::http_server;
use crate::support::sequence::{write_sinusoid_sequence, Z_FLAT};
use crate::support::shared;

/// A scratch repository: data root, results root, runners, manifest.
struct Fx {
    _tmp: tempfile::TempDir,
    root: PathBuf,
    data: PathBuf,
    results: PathBuf,
    manifest: PathBuf,
}

/// The short ladder of the test manifests: SIGINT 0.3 s → SIGTERM 0.3 s → SIGKILL 0.5 s.
const LADDER: &str =
    "[ { signal: SIGINT, grace: 0.3 }, { signal: SIGTERM, grace: 0.3 }, { signal: SIGKILL, grace: 0.5 } ]";
const LADDER_TOTAL_S: f64 = 1.1;

impl Fx {
    fn new() -> Self {
        let tmp = tempfile::tempdir().expect("tempdir");
        let root = tmp.path().to_path_buf();
        let data = root.join("data");
        let results = root.join("results");
        std::fs::create_dir_all(root.join("runners")).expect("runners dir");
        Fx {
            manifest: root.join("algorithms.yaml"),
            _tmp: tmp,
            root,
            data,
            results,
        }
    }

    /// A runner script `runners/<name>` whose body follows a prelude that
    /// counts the invocation. `$1` sequence dir, `$3` output (run) dir.
    fn runner(&self, name: &str, body: &str) {
        let path = self.root.join("runners").join(name);
        let text = format!(
            "#!/bin/sh\nset -u\necho started >> \"$3/../$(basename \"$3\").count\"\n{body}\n"
        );
        write_executable(&path, &text);
    }

    /// Write algorithms.yaml with one entry per (name, runner, extra yaml lines).
    fn manifest(&self, entries: &[(&str, &str, &str)]) {
        let mut s = String::from("algorithms:\n");
        for (name, runner, extra) in entries {
            s += &format!(
                "  {name}:\n    description: test runner {runner}\n    sensor: mono\n    executors: [local]\n    \
                 local: {{ command: [runners/{runner}] }}\n    ladder: {LADDER}\n"
            );
            for line in extra.lines().filter(|l| !l.trim().is_empty()) {
                s += &format!("    {}\n", line.trim());
            }
        }
        std::fs::write(&self.manifest, s).expect("write manifest");
    }

    fn evalctl(&self, args: &[&str]) -> Command {
        let mut c = Command::new(BIN);
        c.args(args)
            .arg("--manifest")
            .arg(&self.manifest)
            .arg("--data-root")
            .arg(&self.data)
            .arg("--results")
            .arg(&self.results)
            .current_dir(&self.root)
            .stdin(Stdio::null());
        c
    }

    fn run(&self, args: &[&str]) -> Output {
        let mut full = vec!["run"];
        full.extend_from_slice(args);
        self.evalctl(&full).output().expect("evalctl runs")
    }

    fn spawn(&self, args: &[&str]) -> Child {
        let mut full = vec!["run"];
        full.extend_from_slice(args);
        self.evalctl(&full)
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .expect("spawn evalctl")
    }

    fn records(&self) -> Vec<(PathBuf, RunRecord)> {
        store::scan::scan(&self.results)
            .into_iter()
            .map(|r| (r.dir, r.record.expect("readable run.json")))
            .collect()
    }

    fn record(&self, algorithm: &str) -> (PathBuf, RunRecord) {
        let mut v: Vec<_> = self
            .records()
            .into_iter()
            .filter(|(_, r)| r.spec.algorithm == algorithm)
            .collect();
        assert_eq!(v.len(), 1, "one run of {algorithm}");
        v.remove(0)
    }
}

/// How many times the run in `dir` was invoked.
fn count(dir: &Path) -> usize {
    let key = dir.file_name().expect("key").to_string_lossy().into_owned();
    let f = dir.parent().expect("algo dir").join(format!("{key}.count"));
    std::fs::read_to_string(f).map_or(0, |s| s.lines().count())
}

/// Processes (not zombies) whose process group is `pgid`.
fn group_alive(pgid: u32) -> Vec<u32> {
    let mut out = Vec::new();
    for e in std::fs::read_dir("/proc").expect("/proc").flatten() {
        let Some(pid) = e.file_name().to_str().and_then(|s| s.parse::<u32>().ok()) else {
            continue;
        };
        let Ok(stat) = std::fs::read_to_string(format!("/proc/{pid}/stat")) else {
            continue;
        };
        let Some(close) = stat.rfind(')') else {
            continue;
        };
        let f: Vec<&str> = stat[close + 1..].split_whitespace().collect();
        if f.len() > 3 && f[2] == pgid.to_string() && f[0] != "Z" && f[0] != "X" {
            out.push(pid);
        }
    }
    out
}

/// The runner's process group is gone, and it went within the ladder's total
/// grace (+1 s) of the stop request.
fn assert_stopped_in_time(rec: &RunRecord) {
    let pid = rec.runner_pid.expect("runner pid recorded");
    assert!(
        group_alive(pid).is_empty(),
        "group {pid} of {} still alive",
        rec.spec.algorithm
    );
    if let Some(stop) = rec.timings.stop_requested_at {
        let end = rec.timings.ended_at.expect("ended_at");
        let took = (end - stop).num_milliseconds() as f64 / 1000.0;
        assert!(
            took <= LADDER_TOTAL_S + 1.0,
            "{}: stopping took {took} s (ladder {LADDER_TOTAL_S} s)",
            rec.spec.algorithm
        );
    }
}

fn signals(rec: &RunRecord) -> Vec<&'static str> {
    rec.signals_sent.iter().map(|s| s.signal.as_str()).collect()
}

#[test]
fn misbehaving_runners_end_in_the_right_state() {
    let fx = Fx::new();
    write_sinusoid_sequence(&fx.data, "toy", "seq_a", 20, 7, Z_FLAT, &[]);
    fx.runner(
        "behave",
        "cp \"$1/groundtruth.txt\" \"$3/poses.txt\"\necho done",
    );
    fx.runner(
        "ignore_signals",
        "trap '' INT TERM\nwhile :; do sleep 0.05; done",
    );
    fx.runner(
        "hang",
        "cp \"$1/groundtruth.txt\" \"$3/poses.txt\"\nsleep 600",
    );
    fx.runner("crash", "ulimit -c 0\nkill -SEGV $$\nsleep 5");
    fx.runner("exit_nonzero", "echo boom >&2\nexit 3");
    fx.runner(
        "memory_hog",
        "exec dd if=/dev/zero of=/dev/null bs=256M count=100000",
    );
    fx.runner("silent", "sleep 600");
    fx.runner(
        "malformed",
        "echo 'this is not a pose' > \"$3/poses.txt\"\nexit 0",
    );
    // A runner's tracking report that lies (more tracked frames than frames): refused, noted.
    fx.runner(
        "bad_tracking",
        "cp \"$1/groundtruth.txt\" \"$3/poses.txt\"\nmkdir -p \"$3/extra\"\n\
         printf '{\"frames\": 20, \"tracked_frames\": 99}' > \"$3/extra/tracking.json\"",
    );
    fx.runner("no_poses", "exit 0");
    fx.runner(
        "never_initialised",
        ": > \"$3/poses.txt\"\nmkdir -p \"$3/extra\"\n\
         printf '{\"frames\": 20, \"tracked_frames\": 0, \"initialised\": false, \"reason\": \"not initialised\"}' \
         > \"$3/extra/tracking.json\"",
    );
    let quick = "timeout: { factor: 0, constant: 20 }";
    fx.manifest(&[
        ("behave", "behave", quick),
        (
            "ignore_signals",
            "ignore_signals",
            "timeout: { factor: 0, constant: 1 }",
        ),
        (
            "hang_watchdog",
            "hang",
            &format!("{quick}\nwatchdog: {{ idle: 1 }}"),
        ),
        (
            "hang_timeout",
            "hang",
            "timeout: { factor: 0, constant: 2.5 }",
        ),
        ("crash", "crash", quick),
        ("exit_nonzero", "exit_nonzero", quick),
        (
            "memory_hog",
            "memory_hog",
            &format!("{quick}\nlimits: {{ memory: 64M }}"),
        ),
        (
            "silent",
            "silent",
            &format!("{quick}\nwatchdog: {{ idle: 1 }}"),
        ),
        ("malformed", "malformed", quick),
        ("no_poses", "no_poses", quick),
        ("never_initialised", "never_initialised", quick),
        ("bad_tracking", "bad_tracking", quick),
    ]);
    let algos = "behave,ignore_signals,hang_watchdog,hang_timeout,crash,exit_nonzero,memory_hog,silent,malformed,no_poses,never_initialised,bad_tracking";
    let out = fx.run(&["--algo", algos, "--dataset", "toy", "--jobs", "12"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(
        out.status.code(),
        Some(1),
        "some runs failed → exit 1: {stderr}"
    );
    // Off a terminal (the test's pipe) one line when each run starts and one when it ends.
    for algo in algos.split(',') {
        let start = format!(" started: {algo} toy/seq_a trial 0 (key ");
        assert_eq!(
            stderr
                .lines()
                .filter(|l| l.starts_with("run ") && l.contains(&start))
                .count(),
            1,
            "{algo}: {stderr}"
        );
        let end = format!(" ended: {algo} toy/seq_a trial 0: ");
        assert_eq!(
            stderr
                .lines()
                .filter(|l| l.starts_with("run ") && l.contains(&end))
                .count(),
            1,
            "{algo}: {stderr}"
        );
    }
    assert!(
        stderr.lines().any(
            |l| l.contains("ended: behave toy/seq_a trial 0: analysed in ")
                && l.contains(", ATE rmse 0.0000 m, tracked 100 %")
        ),
        "{stderr}"
    );
    assert!(
        stderr.lines().any(|l| l
            .contains("ended: never_initialised toy/seq_a trial 0: analysed in ")
            && l.contains("no ATE (no pose), tracked 0 % (not initialised (0 of 20 frames))")),
        "{stderr}"
    );
    assert!(
        stderr.lines().any(
            |l| l.contains("ended: crash toy/seq_a trial 0: crashed in ")
                && l.contains("the runner was killed by SIGSEGV")
        ),
        "{stderr}"
    );

    // behave: exits 0, analysed, perfect estimate.
    let (dir, r) = fx.record("behave");
    assert_eq!(r.state, RunState::Analysed, "{r:?}");
    assert_eq!(r.execution_state, Some(RunState::Succeeded));
    assert_eq!(r.exit.as_ref().and_then(|e| e.code), Some(0));
    assert!(r.signals_sent.is_empty());
    assert_eq!(
        std::fs::read_to_string(dir.join("stdout.log")).expect("stdout"),
        "done\n"
    );
    let m = Metrics::load(&dir).expect("metrics.json");
    assert_eq!((m.n_groundtruth, m.n_estimate, m.n_matched), (20, 20, 20));
    assert_eq!(m.alignment, "sim3");
    assert!(m.ate.expect("ate").rmse < 1e-5, "{m:?}");
    assert!((m.m1.expect("m1") - 1.0).abs() < 1e-12);
    assert!(m.m3.expect("m3") > 4.9);
    assert!(dir.join("analysis/metrics.txt").is_file());
    assert_eq!(m.run_key, r.run_key);
    assert!(r.peak_memory_bytes.is_some_and(|b| b > 0));
    assert_stopped_in_time(&r);

    // Ignores SIGINT and SIGTERM: the whole ladder, SIGKILL ends it.
    let (_, r) = fx.record("ignore_signals");
    assert_eq!(r.state, RunState::TimedOut, "{r:?}");
    assert_eq!(r.stop_reason, Some(StopReason::Timeout));
    assert_eq!(signals(&r), ["SIGINT", "SIGTERM", "SIGKILL"]);
    assert_eq!(
        r.exit
            .as_ref()
            .and_then(|e| e.signal_name.clone())
            .as_deref(),
        Some("SIGKILL")
    );
    assert_stopped_in_time(&r);

    // Writes its output then hangs: forced stop by the watchdog, then by the timeout.
    for (name, reason) in [
        ("hang_watchdog", StopReason::IdleWatchdog),
        ("hang_timeout", StopReason::Timeout),
    ] {
        let (_, r) = fx.record(name);
        assert_eq!(
            r.execution_state,
            Some(RunState::SucceededForcedStop),
            "{name}: {r:?}"
        );
        assert_eq!(r.state, RunState::Analysed, "{name}");
        assert_eq!(r.stop_reason, Some(reason), "{name}");
        assert_eq!(signals(&r)[0], "SIGINT", "{name}");
        assert_stopped_in_time(&r);
    }

    // Crashes with a signal nobody sent.
    let (_, r) = fx.record("crash");
    assert_eq!(r.state, RunState::Crashed, "{r:?}");
    assert_eq!(
        r.exit
            .as_ref()
            .and_then(|e| e.signal_name.clone())
            .as_deref(),
        Some("SIGSEGV")
    );
    assert!(r.signals_sent.is_empty());
    assert_stopped_in_time(&r);

    // Exits non-zero.
    let (dir, r) = fx.record("exit_nonzero");
    assert_eq!(r.state, RunState::Failed);
    assert_eq!(r.exit.as_ref().and_then(|e| e.code), Some(3));
    assert_eq!(
        std::fs::read_to_string(dir.join("stderr.log")).expect("stderr"),
        "boom\n"
    );
    assert_stopped_in_time(&r);

    // Allocates past its memory limit: killed at once with SIGKILL — by the
    // kernel in the run's cgroup (the charge never passes the limit), or by
    // evalctl from its samples (RSS seen above the limit).
    let (_, r) = fx.record("memory_hog");
    assert_eq!(r.state, RunState::OomKilled, "{r:?}");
    assert!(r.oom_killed);
    assert_eq!(r.stop_reason, Some(StopReason::MemoryLimit));
    let peak = r.peak_memory_bytes.expect("peak");
    if r.containment == Some(store::Containment::Subreaper) {
        assert_eq!(signals(&r), ["SIGKILL"]);
        assert!(peak > 64 << 20, "{r:?}");
    } else {
        assert!(signals(&r).iter().all(|s| *s == "SIGKILL"), "{r:?}");
        assert!(((64 << 20) * 9 / 10..=64 << 20).contains(&peak), "{r:?}");
    }
    assert_stopped_in_time(&r);

    // Prints nothing for longer than the watchdog, wrote no poses.
    let (_, r) = fx.record("silent");
    assert_eq!(r.state, RunState::TimedOut, "{r:?}");
    assert_eq!(r.stop_reason, Some(StopReason::IdleWatchdog));
    assert_stopped_in_time(&r);

    // Writes malformed poses: the run succeeded, its analysis failed.
    let (dir, r) = fx.record("malformed");
    assert_eq!(r.execution_state, Some(RunState::Succeeded));
    assert_eq!(r.state, RunState::AnalysisFailed);
    assert!(
        r.analysis_error
            .as_deref()
            .is_some_and(|e| e.contains("poses.txt")),
        "{r:?}"
    );
    assert!(!dir.join("analysis/metrics.json").exists());

    // Exits 0 without poses.txt.
    let (_, r) = fx.record("no_poses");
    assert_eq!(r.state, RunState::Failed);
    assert!(r
        .message
        .as_deref()
        .is_some_and(|m| m.contains("poses.txt")));

    // An empty poses.txt (never initialised) is scored, not an analysis failure.
    let (dir, r) = fx.record("never_initialised");
    assert_eq!(r.state, RunState::Analysed, "{r:?}");
    let m = Metrics::load(&dir).expect("metrics.json");
    assert_eq!((m.n_estimate, m.m1, m.m3), (0, Some(0.0), Some(0.0)));
    assert_eq!(m.m6, Some(None), "never converged");
    assert!(m.ate.is_none());
    // The runner's tracking report is in run.json.
    let t = r.tracking.as_ref().expect("tracking");
    assert_eq!(
        (
            t.frames,
            t.tracked_frames,
            t.initialised,
            t.reason.as_deref()
        ),
        (Some(20), Some(0), Some(false), Some("not initialised"))
    );
    assert!(!r.details.contains_key("tracking_error"), "{r:?}");

    // A report that contradicts itself is refused and named; the run is unaffected.
    let (_, r) = fx.record("bad_tracking");
    assert_eq!(r.state, RunState::Analysed, "{r:?}");
    assert!(r.tracking.is_none(), "{r:?}");
    let e = r.details["tracking_error"]
        .as_str()
        .expect("tracking_error");
    assert!(e.contains("tracking.json") && e.contains("exceeds"), "{e}");

    // Every run was invoked exactly once, and every one carries its cost and provenance.
    for (dir, r) in fx.records() {
        assert_eq!(count(&dir), 1, "{}", r.spec.algorithm);
        assert_eq!(r.attempt, 1);
        assert!(r.owner.is_none(), "owner cleared at the end");
        let res = r.resources.as_ref().expect("resources");
        assert_eq!(
            Some(res.wall_s),
            r.timings.duration_s,
            "{}",
            r.spec.algorithm
        );
        assert_eq!(res.peak_memory_bytes, r.peak_memory_bytes);
        assert!(res.cpu_s.is_some(), "{}: {res:?}", r.spec.algorithm);
        assert!(r.provenance.is_some(), "{}", r.spec.algorithm);
    }

    // status shows the matrix.
    let st = Command::new(BIN)
        .arg("status")
        .arg("--results")
        .arg(&fx.results)
        .output()
        .expect("status");
    assert!(
        st.status.success(),
        "{}",
        String::from_utf8_lossy(&st.stderr)
    );
    let text = String::from_utf8_lossy(&st.stdout);
    for s in [
        "analysed",
        "timed_out",
        "oom_killed",
        "crashed",
        "failed",
        "analysis_failed",
    ] {
        assert!(text.contains(s), "status lacks {s}:\n{text}");
    }
    assert!(text.contains("12 run(s)"), "{text}");
}

#[test]
fn sigkill_of_evalctl_resumes_exactly_the_unfinished_runs() {
    let fx = Fx::new();
    for (i, s) in ["s0", "s1", "s2", "s3"].iter().enumerate() {
        write_sinusoid_sequence(&fx.data, "toy", s, 12, 100 + i as u64, Z_FLAT, &[]);
    }
    fx.runner(
        "slow",
        "sleep 0.6\ncp \"$1/groundtruth.txt\" \"$3/poses.txt\"",
    );
    let quick = "timeout: { factor: 0, constant: 30 }";
    fx.manifest(&[
        ("a", "slow", quick),
        ("b", "slow", quick),
        ("c", "slow", quick),
    ]);
    let args = [
        "--algo",
        "a,b,c",
        "--dataset",
        "toy",
        "--trials",
        "2",
        "--jobs",
        "2",
    ];
    let mut child = fx.spawn(&args);
    wait_until("5 finished runs", Duration::from_secs(60), || {
        store::scan::scan(&fx.results)
            .iter()
            .filter(|r| {
                r.record
                    .as_ref()
                    .is_ok_and(|r| r.state == RunState::Analysed)
            })
            .count()
            >= 5
    });
    child.kill().expect("SIGKILL evalctl");
    let _ = child.wait();
    let before = fx.records();
    assert_eq!(before.len(), 24, "3 × 4 × 2 runs planned");
    let done_before = before.iter().filter(|(_, r)| r.state.is_success()).count();
    assert!(done_before < 24, "evalctl was killed mid-way");
    let running: Vec<_> = before
        .iter()
        .filter(|(_, r)| r.state == RunState::Running)
        .collect();
    // A runner the killed evalctl had forked just before the kill, while its
    // record still said `planned`, counts its own invocation a moment later (it
    // outlives its evalctl until the next one sweeps it): take the counts once
    // they have been stable for 200 ms (at most 3 s), so that invocation is
    // seen as "before" instead of racing the snapshot.
    let snapshot = || -> Vec<usize> { before.iter().map(|(d, _)| count(d)).collect() };
    let mut counts_before = snapshot();
    let settle = std::time::Instant::now();
    while settle.elapsed() < Duration::from_secs(3) {
        std::thread::sleep(Duration::from_millis(200));
        let now = snapshot();
        if now == counts_before {
            break;
        }
        counts_before = now;
    }

    // A lock left by the killed evalctl is stale and taken over.
    let out = fx.run(&args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let after = fx.records();
    assert_eq!(after.len(), 24);
    for (((dir, rb), (dir2, ra)), cb) in before.iter().zip(&after).zip(&counts_before) {
        assert_eq!(dir, dir2);
        assert_eq!(ra.state, RunState::Analysed, "{dir:?}");
        let expected = if rb.state.is_success() { *cb } else { cb + 1 };
        assert_eq!(count(dir), expected, "{dir:?} was {} before", rb.state);
        let attempts = if rb.state.is_success() {
            rb.attempt
        } else {
            rb.attempt + 1
        };
        assert_eq!(ra.attempt, attempts, "{dir:?}");
    }
    // The runners the killed evalctl left behind are gone.
    for (_, r) in running {
        if let Some(pid) = r.runner_pid {
            assert!(group_alive(pid).is_empty(), "orphan group {pid} left");
        }
    }

    // Nothing failed: --retry-failed runs nothing; a plain resume neither.
    for extra in [&["--retry-failed"][..], &[][..]] {
        let mut a = args.to_vec();
        a.extend_from_slice(extra);
        let out = fx.run(&a);
        assert!(out.status.success());
        assert!(String::from_utf8_lossy(&out.stderr).contains("nothing to do"));
    }
    let counts_now: Vec<usize> = after.iter().map(|(d, _)| count(d)).collect();
    // --force on one sequence re-runs exactly its 6 runs.
    let mut a = args.to_vec();
    a.extend_from_slice(&["--force", "--sequence", "s2"]);
    let out = fx.run(&a);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for ((dir, r), c) in fx.records().iter().zip(&counts_now) {
        let expected = if r.spec.sequence == "s2" { c + 1 } else { *c };
        assert_eq!(count(dir), expected, "{dir:?}");
        assert_eq!(r.state, RunState::Analysed);
    }
}

/// The window between the runner's spawn and the record of its pid: an
/// evalctl SIGKILLed there leaves a `planned` record that names it as owner
/// and no runner pid, while the runner goes on (here it even left its
/// process group). The state is made by hand — a real kill cannot hit that
/// window reliably: the record of a finished run is put back to `planned`
/// with an owner whose process is gone, and an orphan carrying the run's
/// `EVALCTL_RUN_KEY` sleeps in a group of its own. The resume must stop the
/// orphan (it would otherwise go on writing into the run folder while the
/// new attempt runs) and run the key again.
#[test]
fn resume_stops_the_runner_of_a_record_left_planned_by_a_killed_evalctl() {
    let fx = Fx::new();
    write_sinusoid_sequence(&fx.data, "toy", "s0", 12, 7, Z_FLAT, &[]);
    fx.runner("ok", "cp \"$1/groundtruth.txt\" \"$3/poses.txt\"");
    fx.manifest(&[("a", "ok", "timeout: { factor: 0, constant: 30 }")]);
    let args = ["--algo", "a", "--dataset", "toy"];
    let out = fx.run(&args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let (dir, mut rec) = fx.record("a");
    assert_eq!(rec.state, RunState::Analysed);

    // An owner on this host whose process is gone: a child that has exited.
    let mut gone = Command::new("true").spawn().expect("spawn true");
    let gone_pid = gone.id();
    gone.wait().expect("wait true");
    let mut owner = store::lock::Owner::current();
    owner.pid = gone_pid;
    owner.start_ticks = owner.start_ticks.wrapping_add(1);
    assert_eq!(owner.liveness(), store::lock::Liveness::Dead);
    rec.state = RunState::Planned;
    rec.execution_state = None;
    rec.owner = Some(owner);
    rec.runner_pid = None;
    rec.save(&dir).expect("save planned record");

    use std::os::unix::process::CommandExt;
    let mut orphan = Command::new("sleep")
        .arg("600")
        .env("EVALCTL_RUN_KEY", &rec.run_key)
        .process_group(0)
        .stdin(Stdio::null())
        .spawn()
        .expect("spawn orphan");
    // A bystander with another run's key is left alone.
    let mut bystander = Command::new("sleep")
        .arg("600")
        .env("EVALCTL_RUN_KEY", format!("{}x", rec.run_key))
        .process_group(0)
        .stdin(Stdio::null())
        .spawn()
        .expect("spawn bystander");

    let out = fx.run(&args);
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    let orphan_status = orphan.try_wait().expect("try_wait orphan");
    let bystander_status = bystander.try_wait().expect("try_wait bystander");
    let _ = orphan.kill();
    let _ = orphan.wait();
    let _ = bystander.kill();
    let _ = bystander.wait();
    assert!(out.status.success(), "{stderr}");
    use std::os::unix::process::ExitStatusExt;
    assert_eq!(
        orphan_status.and_then(|s| s.signal()),
        Some(9),
        "the orphan of the killed evalctl was not stopped: {stderr}"
    );
    assert!(
        bystander_status.is_none(),
        "another run's process was killed"
    );
    let (_, after) = fx.record("a");
    assert_eq!(after.state, RunState::Analysed);
    assert_eq!(after.attempt, rec.attempt + 1, "the key ran again");
}

#[test]
fn interrupt_stops_every_run_through_the_ladder_and_the_lock_excludes_a_second_evalctl() {
    let fx = Fx::new();
    write_sinusoid_sequence(&fx.data, "toy", "s0", 10, 1, Z_FLAT, &[]);
    write_sinusoid_sequence(&fx.data, "toy", "s1", 10, 2, Z_FLAT, &[]);
    write_sinusoid_sequence(&fx.data, "toy", "s2", 10, 3, Z_FLAT, &[]);
    fx.runner("sleeper", "sleep 600");
    // `trapped` in the output folder says the trap is installed: a SIGINT
    // that arrives before the shell reached `trap` ends it at the first rung.
    fx.runner(
        "stubborn",
        "trap '' INT TERM\n: > \"$3/trapped\"\nwhile :; do sleep 0.05; done",
    );
    let quick = "timeout: { factor: 0, constant: 60 }";
    fx.manifest(&[
        ("sleeper", "sleeper", quick),
        ("stubborn", "stubborn", quick),
    ]);
    let args = [
        "--algo",
        "sleeper,stubborn",
        "--dataset",
        "toy",
        "--jobs",
        "4",
    ];
    let mut child = fx.spawn(&args);
    wait_until(
        "4 running runs, the stubborn ones trapped",
        Duration::from_secs(30),
        || {
            let runs = store::scan::scan(&fx.results);
            let running: Vec<_> = runs
                .iter()
                .filter(|r| {
                    r.record
                        .as_ref()
                        .is_ok_and(|r| r.state == RunState::Running)
                })
                .collect();
            running.len() == 4
                && running.iter().all(|r| {
                    r.record
                        .as_ref()
                        .is_ok_and(|rec| rec.spec.algorithm != "stubborn")
                        || r.dir.join("trapped").exists()
                })
        },
    );
    // A second evalctl on the same results root is refused.
    let second = fx.run(&args);
    assert_eq!(second.status.code(), Some(2));
    let msg = String::from_utf8_lossy(&second.stderr);
    assert!(msg.contains("in use by evalctl pid"), "{msg}");

    interrupt(&child);
    let status = child.wait().expect("evalctl ends");
    assert_eq!(status.code(), Some(130), "interrupted → 130");
    let recs = fx.records();
    assert_eq!(recs.len(), 6, "2 algorithms × 3 sequences planned");
    let (started, waiting): (Vec<_>, Vec<_>) =
        recs.iter().partition(|(_, r)| r.state != RunState::Planned);
    assert_eq!(waiting.len(), 2, "runs never started stay planned");
    assert!(waiting.iter().all(|(d, r)| r.attempt == 0 && count(d) == 0));
    assert_eq!(started.len(), 4);
    for (dir, r) in started {
        assert_eq!(r.state, RunState::Interrupted, "{dir:?}");
        assert_eq!(r.stop_reason, Some(StopReason::Cancelled));
        let sig = signals(r);
        if r.spec.algorithm == "stubborn" {
            assert_eq!(sig, ["SIGINT", "SIGTERM", "SIGKILL"]);
        } else {
            assert_eq!(sig, ["SIGINT"]);
        }
        assert_stopped_in_time(r);
    }
    assert!(
        !fx.results.join(store::lock::LOCK_FILE).exists(),
        "lock released"
    );
}

#[test]
fn dry_run_tags_exec_run_and_status() {
    let fx = Fx::new();
    write_sinusoid_sequence(&fx.data, "toy", "seq_easy", 10, 11, Z_FLAT, &["easy"]);
    write_sinusoid_sequence(&fx.data, "toy", "seq_hard", 10, 12, Z_FLAT, &["hard"]);
    fx.runner("behave", "cp \"$1/groundtruth.txt\" \"$3/poses.txt\"");
    fx.runner("fail", "exit 4");
    fx.manifest(&[
        ("good", "behave", "sequences: { exclude: [\"*_hard\"] }"),
        ("bad", "fail", ""),
    ]);
    // Dry run: the matrix, nothing executed, nothing written.
    let out = fx.run(&["--algo", "good,bad", "--dataset", "toy", "--dry-run"]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("3 runs planned: 3 to run"), "{text}");
    assert!(!fx.results.exists() || fx.records().is_empty());
    let out = fx.run(&[
        "--algo",
        "good,bad",
        "--dataset",
        "toy",
        "--dry-run",
        "--tag",
        "hard",
    ]);
    assert!(String::from_utf8_lossy(&out.stdout).contains("1 runs planned"));

    let out = fx.run(&["--algo", "good,bad", "--dataset", "toy"]);
    assert_eq!(out.status.code(), Some(1));
    let (good_dir, good) = fx.record("good");
    assert_eq!(good.state, RunState::Analysed);
    let failed: Vec<_> = fx
        .records()
        .into_iter()
        .filter(|(_, r)| r.state == RunState::Failed)
        .collect();
    assert_eq!(failed.len(), 2);

    // exec-run: a finished run is left alone; a failed one runs again.
    let st = Command::new(BIN)
        .arg("exec-run")
        .arg(&good_dir)
        .output()
        .expect("exec-run");
    assert!(st.status.success());
    assert_eq!(count(&good_dir), 1);
    let (bad_dir, _) = &failed[0];
    let st = Command::new(BIN)
        .arg("exec-run")
        .arg(bad_dir)
        .output()
        .expect("exec-run");
    assert_eq!(st.status.code(), Some(1));
    assert_eq!(count(bad_dir), 2);
    let rec = RunRecord::load(bad_dir).expect("record");
    assert_eq!((rec.state, rec.attempt), (RunState::Failed, 2));
    assert_eq!(rec.exit.and_then(|e| e.code), Some(4));

    // The resume plan: skip the success, re-run the failures.
    let out = fx.run(&["--algo", "good,bad", "--dataset", "toy", "--dry-run"]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("2 to run, 0 to analyse, 1 to skip"), "{text}");
    assert!(text.contains("skip: already succeeded"), "{text}");

    // Bad manifest: located error, exit 2.
    std::fs::write(&fx.manifest, "algorithms:\n  x:\n    description: d\n    sensor: mono\n    executors: [local]\n    local: { command: [a/b] }\n    colour: red\n").expect("write");
    let out = fx.run(&["--algo", "x", "--dataset", "toy"]);
    assert_eq!(out.status.code(), Some(2));
    let msg = String::from_utf8_lossy(&out.stderr);
    assert!(
        msg.contains("colour") && msg.contains("algorithms.yaml"),
        "{msg}"
    );
}

/// Total size of the regular files under `dir`.
fn tree_bytes(dir: &Path) -> u64 {
    let mut total = 0;
    for e in std::fs::read_dir(dir).expect("read fixture dir").flatten() {
        let ft = e.file_type().expect("file type");
        if ft.is_dir() {
            total += tree_bytes(&e.path());
        } else if ft.is_file() {
            total += e.metadata().expect("metadata").len();
        }
    }
    total
}

/// Every file (not directory) under `dir`, if it exists.
fn files_under(dir: &Path) -> Vec<PathBuf> {
    let Ok(rd) = std::fs::read_dir(dir) else {
        return Vec::new();
    };
    let mut out = Vec::new();
    for e in rd.flatten() {
        if e.path().is_dir() {
            out.extend(files_under(&e.path()));
        } else {
            out.push(e.path());
        }
    }
    out
}

#[test]
fn dry_run_fetches_copies_and_writes_nothing() {
    use std::sync::atomic::{AtomicUsize, Ordering};
    let fx = Fx::new();
    // Every URL of the manifests points at this listener, which counts and
    // drops connections: a dry run must open none.
    let listener = std::net::TcpListener::bind("127.0.0.1:0").expect("bind");
    let port = listener.local_addr().expect("addr").port();
    let connections = std::sync::Arc::new(AtomicUsize::new(0));
    {
        let connections = connections.clone();
        std::thread::spawn(move || {
            for s in listener.incoming() {
                connections.fetch_add(1, Ordering::SeqCst);
                drop(s);
            }
        });
    }
    fx.runner("behave", "cp \"$1/groundtruth.txt\" \"$3/poses.txt\"");
    // An algorithm that reads an ORB vocabulary, with an empty cache.
    fx.manifest(&[(
        "good",
        "behave",
        &format!(
            "assets: {{ vocab: {{ kind: orb_vocabulary, urls: [\"http://127.0.0.1:{port}/ORBvoc.txt.tar.gz\"] }} }}"
        ),
    )]);
    let kitti = shared::data_file("kitti07_first160");
    let kitti = kitti.canonicalize().expect("the kitti07_first160 fixture");
    let digest = "ab".repeat(32);
    std::fs::write(
        fx.root.join("datasets.yaml"),
        format!(
            "datasets:\n\
             \x20 net:\n    kind: tum\n    aliases: [internet]\n\
             \x20   cameras:\n      c: {{width: 64, height: 48, fx: 50, fy: 50, cx: 32, cy: 24, fps: 10}}\n\
             \x20   sequences:\n\
             \x20     - name: seq_known\n        camera: c\n        size: 12345\n        sha256: \"{digest}\"\n\
             \x20       urls: [\"http://127.0.0.1:{port}/seq_known.tgz\"]\n\
             \x20     - name: seq_unknown\n        camera: c\n\
             \x20       urls: [\"http://127.0.0.1:{port}/seq_unknown.tgz\"]\n\
             \x20 kit:\n    kind: local\n\
             \x20   cameras:\n      kitti07: {{width: 1226, height: 370, fx: 707.0912, fy: 707.0912, cx: 601.8873, cy: 183.1104, fps: 10}}\n\
             \x20   sequences:\n\
             \x20     - name: kitti07_first160\n        camera: kitti07\n        path: \"{}\"\n",
            kitti.display()
        ),
    )
    .expect("write datasets.yaml");
    let cache = fx.root.join("cache");
    std::fs::create_dir_all(&cache).expect("cache dir");
    let dry = |dataset: &str| {
        let mut c = fx.evalctl(&["run", "--algo", "good", "--dataset", dataset, "--dry-run"]);
        c.env("EVALCTL_CACHE", &cache)
            .env_remove("EVALCTL_ORB_VOCAB");
        let out = c.output().expect("evalctl runs");
        let text = String::from_utf8_lossy(&out.stdout).into_owned();
        assert_eq!(
            out.status.code(),
            Some(0),
            "{text}\n{}",
            String::from_utf8_lossy(&out.stderr)
        );
        text
    };

    let text = dry("net");
    assert!(
        text.contains(&format!(
            "would fetch net/seq_known (download 12345 bytes; run keys from the manifest's checksums) into {}",
            fx.data.join("net").join("seq_known").display()
        )),
        "{text}"
    );
    assert!(
        text.contains(
            "would fetch net/seq_unknown (download, size unknown; run keys known after the fetch)"
        ),
        "{text}"
    );
    assert!(text.contains("2 sequence(s) to fetch first"), "{text}");
    assert!(text.contains("2 runs planned: 2 to run"), "{text}");
    // An alias plans the same runs under the dataset's own name.
    assert_eq!(dry("internet"), text);
    // The vocabulary part of the build identity (docs/demo.md, "The ORB vocabulary").
    let identity = text
        .lines()
        .find(|l| l.starts_with("build identity of good: local:"))
        .unwrap_or_else(|| panic!("no build identity line: {text}"));
    assert!(identity.ends_with("+vocabulary:missing"), "{identity}");
    // The known checksum gives the key the fetched sequence will have; the
    // other key waits for the fetch.
    let row = |seq: &str| -> Vec<String> {
        let line = text
            .lines()
            .find(|l| l.starts_with("good ") && l.contains(&format!(" {seq} ")))
            .unwrap_or_else(|| panic!("no row for {seq}: {text}"));
        line.split("  ")
            .map(str::trim)
            .filter(|s| !s.is_empty())
            .map(str::to_string)
            .collect()
    };
    let known = row("seq_known");
    assert!(
        known
            .iter()
            .any(|c| c.len() == 16 && c.chars().all(|ch| ch.is_ascii_hexdigit())),
        "{known:?}"
    );
    assert_eq!(known.last().map(String::as_str), Some("fetch, then run"));
    let unknown = row("seq_unknown");
    assert!(unknown.iter().any(|c| c == "(after fetch)"), "{unknown:?}");
    assert_eq!(unknown.last().map(String::as_str), Some("fetch, then run"));

    let text = dry("kit");
    assert!(
        text.contains(&format!(
            "would fetch kit/kitti07_first160 (copy {} bytes; run keys known after the fetch)",
            tree_bytes(&kitti)
        )),
        "{text}"
    );
    assert!(text.contains("1 runs planned: 1 to run"), "{text}");
    assert!(row_free(&text, "kitti07_first160"), "{text}");

    // Nothing was fetched, copied, installed or written.
    assert_eq!(connections.load(Ordering::SeqCst), 0, "connections opened");
    for root in [&fx.data, &fx.results, &cache] {
        assert_eq!(
            files_under(root),
            Vec::<PathBuf>::new(),
            "{}",
            root.display()
        );
    }
    assert!(!fx.data.exists(), "the data root was created");
    assert!(!fx.results.exists(), "the results root was created");

    // A name neither the manifest nor the data root knows: the known names,
    // not a `fetch` suggestion that would fail in turn.
    let out = fx
        .evalctl(&["run", "--algo", "good", "--dataset", "tum", "--dry-run"])
        .output()
        .expect("evalctl runs");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("no dataset named `tum` (known: kit, net)"),
        "{err}"
    );
    assert!(!err.contains("evalctl fetch --dataset tum"), "{err}");
}

/// The row of `seq` shows the key as unknown until the fetch.
fn row_free(text: &str, seq: &str) -> bool {
    text.lines()
        .any(|l| l.contains(&format!(" {seq} ")) && l.contains("(after fetch)"))
}

/// A TUM-layout `.tgz` of `n` tiny frames at 10 Hz with ground truth.
fn tum_targz(root: &str, n: usize) -> Vec<u8> {
    tar_gz_of_files(&tum_files(root, n))
}

/// The files of a TUM-layout sequence folder `root` (rgb.txt and
/// groundtruth.txt with TUM's header lines, `n` 64×48 PNGs at 10 Hz).
fn tum_files(root: &str, n: usize) -> Vec<(String, Vec<u8>)> {
    let mut files: Vec<(String, Vec<u8>)> = Vec::new();
    let mut rgb = String::from("# color images\n# timestamp filename\n");
    let mut gt = String::from("# ground truth trajectory\n# timestamp tx ty tz qx qy qz qw\n");
    for i in 0..n {
        let t = 1305031102.0 + i as f64 * 0.1;
        rgb += &format!("{t:.6} rgb/{t:.6}.png\n");
        let x = i as f64;
        // Not collinear: the Sim(3) alignment of the analysis needs 3-D spread.
        gt += &format!(
            "{t:.6} {:.4} {:.4} {:.4} 0 0 0 1\n",
            0.1 * x,
            0.03 * x * x,
            0.2 * x.sin()
        );
        files.push((
            format!("{root}/rgb/{t:.6}.png"),
            png(64, 48, false, false, (i * 20) as u8),
        ));
    }
    files.push((format!("{root}/rgb.txt"), rgb.into_bytes()));
    files.push((format!("{root}/groundtruth.txt"), gt.into_bytes()));
    files
}

/// `evalctl datasets add`: a researcher's own TUM-layout folder becomes a
/// dataset of the user manifest (`datasets.local.yaml` beside the shipped
/// `datasets.yaml`, which stays as it was); the TUM adapter checks the folder
/// and names the first missing file; names may not collide with the shipped
/// manifest's or with earlier additions; every command re-reads the user
/// manifest; and the printed `evalctl run` line runs the sequence.
#[test]
fn datasets_add_checks_the_folder_and_its_run_line_runs_it() {
    let fx = Fx::new();
    fx.runner("behave", "cp \"$1/groundtruth.txt\" \"$3/poses.txt\"");
    fx.manifest(&[("orb_slam3_mono", "behave", "")]);
    let shipped = fx.root.join("datasets.yaml");
    let shipped_text =
        "datasets:\n  taken:\n    kind: synthetic\n    aliases: [tk]\n    sequences:\n\
                        \x20     - name: s\n        params: {seed: 1, frames: 3}\n";
    std::fs::write(&shipped, shipped_text).expect("write datasets.yaml");
    let user = fx.root.join("datasets.local.yaml");
    let folder = fx.root.join("recordings/lab_walk");
    for (name, bytes) in tum_files("lab_walk", 6) {
        let p = fx.root.join("recordings").join(name);
        std::fs::create_dir_all(p.parent().expect("parent")).expect("mkdir");
        std::fs::write(p, bytes).expect("write");
    }
    let folder_s = folder.display().to_string();
    let evalctl = |args: &[&str]| -> Output {
        Command::new(BIN)
            .args(args)
            .arg("--manifest")
            .arg(&shipped)
            .current_dir(&fx.root)
            .output()
            .expect("evalctl runs")
    };
    let add = |name: &str| -> Output {
        evalctl(&[
            "datasets",
            "add",
            name,
            "--path",
            &folder_s,
            "--kind",
            "tum",
            "--camera",
            "50,50,32,24",
            "--fps",
            "10",
        ])
    };
    let stderr = |o: &Output| String::from_utf8_lossy(&o.stderr).into_owned();

    // The first missing file is named (by the TUM adapter), nothing is written.
    let gt = folder.join("groundtruth.txt");
    std::fs::rename(&gt, folder.join("gt.bak")).expect("hide gt");
    let out = add("lab");
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(
        stderr(&out).contains(&format!(
            "lab/lab_walk: expected groundtruth.txt in the extracted data under {} (",
            folder.display()
        )),
        "{}",
        stderr(&out)
    );
    std::fs::rename(folder.join("gt.bak"), &gt).expect("restore gt");
    let rgb = std::fs::read_to_string(folder.join("rgb.txt")).expect("rgb.txt");
    let img = rgb
        .lines()
        .nth(4)
        .expect("a frame")
        .split(' ')
        .nth(1)
        .expect("path")
        .to_string();
    std::fs::rename(folder.join(&img), folder.join("img.bak")).expect("hide image");
    let out = add("lab");
    assert!(
        stderr(&out).contains(&format!(
            "{}:5: image `{img}` is listed but missing",
            folder.join("rgb.txt").display()
        )),
        "{}",
        stderr(&out)
    );
    std::fs::rename(folder.join("img.bak"), folder.join(&img)).expect("restore image");
    std::fs::rename(folder.join("rgb.txt"), folder.join("rgb.bak")).expect("hide rgb.txt");
    assert!(stderr(&add("lab")).contains("expected rgb.txt"));
    std::fs::rename(folder.join("rgb.bak"), folder.join("rgb.txt")).expect("restore rgb.txt");
    assert!(!user.exists(), "a refused folder wrote the user manifest");

    // Added: the entry in the user manifest, the shipped one untouched.
    let out = add("lab");
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(out.status.success(), "{stdout}{}", stderr(&out));
    assert!(
        stdout.contains(&format!(
            "added lab/lab_walk (6 frames, 0.5 s, ground truth: yes, depth: no) to {}",
            user.display()
        )),
        "{stdout}"
    );
    assert_eq!(
        std::fs::read_to_string(&shipped).expect("shipped"),
        shipped_text
    );
    let entry = std::fs::read_to_string(&user).expect("user manifest");
    assert!(
        entry.contains("kind: tum") && entry.contains(&folder_s),
        "{entry}"
    );

    // Names may not collide: the shipped manifest's names and aliases, or an
    // earlier addition.
    for (name, owner) in [("taken", &shipped), ("tk", &shipped), ("lab", &user)] {
        let out = add(name);
        assert_eq!(out.status.code(), Some(2), "{name}");
        assert!(
            stderr(&out).contains(&format!(
                "dataset `{name}` already exists in {}",
                owner.display()
            )),
            "{}",
            stderr(&out)
        );
    }
    // Every command reads both manifests.
    let out = evalctl(&["datasets", "list"]);
    let list = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(list.contains("taken") && list.contains("lab "), "{list}");
    let out = evalctl(&["datasets", "show", "lab"]);
    assert!(
        String::from_utf8_lossy(&out.stdout).contains(&folder_s),
        "{}",
        stderr(&out)
    );
    // A collision written by hand is refused wherever the manifests load.
    std::fs::write(
        &user,
        format!("{entry}  taken:\n    kind: local\n    sequences: []\n"),
    )
    .expect("edit");
    let out = evalctl(&["datasets", "list"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains("dataset `taken` is also in")
            && stderr(&out).contains("may not collide"),
        "{}",
        stderr(&out)
    );
    std::fs::write(&user, &entry).expect("restore");

    // The printed run line runs it (fetch copies the folder first).
    let line = stdout
        .lines()
        .find(|l| l.trim_start().starts_with("evalctl run "))
        .unwrap_or_else(|| panic!("no run line: {stdout}"));
    assert!(line.contains("--dataset lab --sequence lab_walk"), "{line}");
    let args: Vec<&str> = line.split_whitespace().skip(1).collect();
    let out = Command::new(BIN)
        .args(&args)
        .arg("--data-root")
        .arg(&fx.data)
        .arg("--results")
        .arg(&fx.results)
        .current_dir(&fx.root)
        .stdin(Stdio::null())
        .output()
        .expect("evalctl run");
    assert!(out.status.success(), "{}", stderr(&out));
    let (_, r) = fx.record("orb_slam3_mono");
    assert_eq!(
        (r.spec.dataset.as_str(), r.spec.sequence.as_str()),
        ("lab", "lab_walk")
    );
    assert_eq!(r.execution_state, Some(RunState::Succeeded), "{r:?}");
    let meta: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(fx.data.join("lab/lab_walk/sequence.json")).expect("meta"),
    )
    .expect("json");
    assert_eq!(meta["kind"], "tum");
    assert_eq!(meta["frames"], 6);
    assert_eq!(meta["sha256"].as_str().map(str::len), Some(64));
    // The folder was only read: TUM's header lines are still in it.
    assert_eq!(
        std::fs::read_to_string(folder.join("rgb.txt")).expect("rgb.txt"),
        rgb
    );
}

/// The key a dry run predicts from the manifest's checksum is the key of the
/// run after the real fetch; once fetched, a dry run reads the sequence in
/// place and says nothing about fetching.
#[test]
fn dry_run_key_from_a_known_checksum_is_the_key_after_the_fetch() {
    use sha2::Digest;
    let fx = Fx::new();
    let archive = tum_targz("rgbd_dataset_toy", 5);
    let digest = hex::encode(sha2::Sha256::digest(&archive));
    let size = archive.len();
    let server = Server::start();
    server.put("/toy.tgz", Resource::bytes(archive));
    fx.runner("behave", "cp \"$1/groundtruth.txt\" \"$3/poses.txt\"");
    fx.manifest(&[("good", "behave", "")]);
    std::fs::write(
        fx.root.join("datasets.yaml"),
        format!(
            "datasets:\n  net:\n    kind: tum\n\
             \x20   cameras:\n      c: {{width: 64, height: 48, fx: 50, fy: 50, cx: 32, cy: 24, fps: 10}}\n\
             \x20   sequences:\n\
             \x20     - name: seq_toy\n        camera: c\n        size: {size}\n        sha256: \"{digest}\"\n\
             \x20       urls: [\"{}\"]\n",
            server.url("/toy.tgz")
        ),
    )
    .expect("write datasets.yaml");
    let args = ["--algo", "good", "--dataset", "net"];
    let dry = || {
        let out = fx.run(&[&args[..], &["--dry-run"]].concat());
        assert_eq!(out.status.code(), Some(0), "{out:?}");
        String::from_utf8_lossy(&out.stdout).into_owned()
    };
    let text = dry();
    assert!(
        text.contains(&format!(
            "would fetch net/seq_toy (download {size} bytes; run keys from the manifest's checksums)"
        )),
        "{text}"
    );
    assert_eq!(server.bytes_served(), 0, "the dry run downloaded");
    assert!(!fx.data.exists() && !fx.results.exists());
    let row = text
        .lines()
        .find(|l| l.starts_with("good ") && l.contains(" seq_toy "))
        .unwrap_or_else(|| panic!("no row: {text}"));
    assert!(row.ends_with("fetch, then run"), "{row}");
    let predicted = row
        .split_whitespace()
        .find(|c| c.len() == 16 && c.chars().all(|ch| ch.is_ascii_hexdigit()))
        .unwrap_or_else(|| panic!("no key in {row}"))
        .to_string();

    let out = fx.run(&args);
    assert_eq!(out.status.code(), Some(0), "{out:?}");
    assert_eq!(server.bytes_served(), size as u64);
    let (dir, rec) = fx.record("good");
    assert_eq!(rec.state, RunState::Analysed);
    assert_eq!(rec.spec.sequence_sha256, digest);
    assert_eq!(rec.run_key, predicted, "the dry run's key is the real one");
    assert_eq!(
        dir.file_name().map(|n| n.to_string_lossy().into_owned()),
        Some(predicted.clone())
    );

    let text = dry();
    assert!(!text.contains("would fetch"), "{text}");
    assert!(
        text.contains(&format!("{predicted}  skip: already succeeded")),
        "{text}"
    );
    assert_eq!(server.bytes_served(), size as u64);
}

/// Sequences that cannot be fetched do not sink the batch.
/// A data root holds one sequence; the manifest's others point at hosts
/// whose names do not resolve (`.invalid`) and at a closed port on
/// 127.0.0.1. `evalctl run` runs and analyses the present one, records the
/// others' runs `unavailable` with the reason, says once per host that it
/// is unreachable, summarises one line per cause, ends within seconds with
/// exit 1 (not 2); `status` and the nightly report show the unavailable
/// runs, and a sequence that becomes fetchable later replaces them.
#[test]
fn unreachable_sequences_become_unavailable_runs_and_the_rest_runs() {
    let fx = Fx::new();
    fx.runner("behave", "cp \"$1/groundtruth.txt\" \"$3/poses.txt\"");
    fx.manifest(&[("good", "behave", "")]);
    let server = Server::start();
    server.put(
        "/toy.tgz",
        Resource::bytes(tum_targz("rgbd_dataset_toy", 5)),
    );
    // A port with nothing listening: bound, then closed.
    let closed = {
        let l = std::net::TcpListener::bind("127.0.0.1:0").expect("bind");
        l.local_addr().expect("addr").port()
    };
    let datasets_yaml = |refused_a_url: &str| {
        format!(
            "datasets:\n  net:\n    kind: tum\n\
             \x20   cameras:\n      c: {{width: 64, height: 48, fx: 50, fy: 50, cx: 32, cy: 24, fps: 10}}\n\
             \x20   sequences:\n\
             \x20     - name: seq_toy\n        camera: c\n        urls: [\"{toy}\"]\n\
             {dns}{refused}",
            toy = server.url("/toy.tgz"),
            dns = ["a", "b", "c"]
                .map(|x| format!(
                    "      - name: seq_dns_{x}\n        camera: c\n        urls: [\"http://cvg.evalctl-test.invalid/dns_{x}.tgz\", \"https://vision.evalctl-test.invalid/dns_{x}.tgz\"]\n"
                ))
                .concat(),
            refused = ["a", "b", "c"]
                .map(|x| format!(
                    "      - name: seq_refused_{x}\n        camera: c\n        urls: [\"{}\"]\n",
                    if x == "a" {
                        refused_a_url.to_string()
                    } else {
                        format!("http://127.0.0.1:{closed}/refused_{x}.tgz")
                    }
                ))
                .concat(),
        )
    };
    std::fs::write(
        fx.root.join("datasets.yaml"),
        datasets_yaml(&format!("http://127.0.0.1:{closed}/refused_a.tgz")),
    )
    .expect("write datasets.yaml");
    // The present sequence, fetched earlier.
    let out = Command::new(BIN)
        .args([
            "fetch",
            "--dataset",
            "net",
            "--sequence",
            "seq_toy",
            "--quiet",
        ])
        .arg("--manifest")
        .arg(fx.root.join("datasets.yaml"))
        .arg("--data-root")
        .arg(&fx.data)
        .output()
        .expect("evalctl fetch");
    assert!(out.status.success(), "{out:?}");
    server.put("/toy.tgz", Resource::bytes(Vec::new())); // no second download

    let t0 = Instant::now();
    let out = fx.run(&["--algo", "good", "--dataset", "net", "--trials", "2"]);
    let took = t0.elapsed();
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(took < Duration::from_secs(30), "took {took:?}: {err}");
    // One line per unreachable host, one summary line per cause.
    for host in [
        "cvg.evalctl-test.invalid does not resolve (",
        "vision.evalctl-test.invalid does not resolve (",
        &format!("127.0.0.1:{closed} refuses connections ("),
    ] {
        assert_eq!(err.matches(host).count(), 1, "{host}: {err}");
    }
    assert!(
        err.contains(
            "evalctl: 3 sequences not fetched: cvg.evalctl-test.invalid, vision.evalctl-test.invalid do not resolve; \
             `evalctl datasets show net` lists them"
        ),
        "{err}"
    );
    assert!(
        err.contains(&format!(
            "evalctl: 3 sequences not fetched: 127.0.0.1:{closed} refuses connections; `evalctl datasets show net` lists them"
        )),
        "{err}"
    );
    assert!(
        err.contains("14 run(s): 2 analysed, 12 unavailable"),
        "{err}"
    );
    let records = fx.records();
    assert_eq!(records.len(), 14);
    for (dir, rec) in &records {
        if rec.spec.sequence == "seq_toy" {
            assert_eq!(rec.state, RunState::Analysed, "{}", dir.display());
            assert!(Metrics::load(dir).is_ok());
            continue;
        }
        assert_eq!(rec.state, RunState::Unavailable, "{}", dir.display());
        assert_eq!(count(dir), 0, "never started");
        let msg = rec.message.as_deref().unwrap_or("");
        let cause = if rec.spec.sequence.starts_with("seq_dns") {
            "does not resolve"
        } else {
            "refuses connections"
        };
        assert!(
            msg.starts_with("sequence not fetched: ") && msg.contains(cause),
            "{msg}"
        );
    }
    // The third file of each host was not tried: with 2 download workers it
    // starts only after one of the first two failed and marked the host.
    for seq in ["seq_dns_c", "seq_refused_c"] {
        for (_, r) in records.iter().filter(|(_, r)| r.spec.sequence == seq) {
            let m = r.message.as_deref().unwrap_or("");
            assert!(
                m.contains("skipped: ")
                    && m.contains("(found earlier in this batch)")
                    && !m.contains("request failed"),
                "{seq}: {m}"
            );
        }
    }

    // status shows them.
    let st = Command::new(BIN)
        .args(["status", "--results"])
        .arg(&fx.results)
        .output()
        .expect("status");
    let table = String::from_utf8_lossy(&st.stdout);
    assert_eq!(
        table
            .lines()
            .filter(|l| l.contains(" seq_dns_a ") && l.contains(" unavailable "))
            .count(),
        2,
        "{table}"
    );
    assert!(
        table.contains("14 run(s): 2 analysed, 12 unavailable"),
        "{table}"
    );

    // Again: the placeholders are rewritten, not multiplied.
    let out = fx.run(&["--algo", "good", "--dataset", "net", "--trials", "2"]);
    assert_eq!(out.status.code(), Some(1), "{out:?}");
    assert_eq!(fx.records().len(), 14);

    // Through nightly: the report lists the unavailable cells; exit 1.
    std::fs::write(
        fx.root.join("nightly.yaml"),
        format!(
            "results: {}\nalgorithms_manifest: algorithms.yaml\ndata_root: {}\n\
             matrix:\n  - algorithms: [good]\n    dataset: net\n    trials: 2\n",
            fx.results.display(),
            fx.data.display()
        ),
    )
    .expect("nightly.yaml");
    let t0 = Instant::now();
    let out = Command::new(BIN)
        .args(["nightly", "--config"])
        .arg(fx.root.join("nightly.yaml"))
        .current_dir(&fx.root)
        .stdin(Stdio::null())
        .output()
        .expect("evalctl nightly");
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(out.status.code(), Some(1), "{text}");
    assert!(t0.elapsed() < Duration::from_secs(60), "{text}");
    assert!(text.contains("12 run(s) unavailable"), "{text}");
    let reports: Vec<PathBuf> = std::fs::read_dir(fx.results.join("reports"))
        .expect("reports")
        .map(|e| e.expect("entry").path())
        .collect();
    assert_eq!(reports.len(), 1, "{text}");
    let md = std::fs::read_to_string(reports[0].join("report.md")).expect("report.md");
    for seq in ["dns", "refused"]
        .iter()
        .flat_map(|k| ["a", "b", "c"].map(|x| format!("seq_{k}_{x}")))
    {
        assert!(md.contains(&seq), "{seq} missing from the report:\n{md}");
    }
    assert!(md.matches("unavailable ×2").count() >= 6, "{md}");
    assert!(md.contains("analysed ×2"), "{md}");

    // A sequence that can be fetched now replaces its placeholder runs.
    server.put(
        "/toy.tgz",
        Resource::bytes(tum_targz("rgbd_dataset_toy", 5)),
    );
    server.put(
        "/refused_a.tgz",
        Resource::bytes(tum_targz("rgbd_dataset_a", 5)),
    );
    std::fs::write(
        fx.root.join("datasets.yaml"),
        datasets_yaml(&server.url("/refused_a.tgz")),
    )
    .expect("write datasets.yaml");
    let out = fx.run(&["--algo", "good", "--dataset", "net", "--trials", "2"]);
    assert_eq!(out.status.code(), Some(1), "{out:?}");
    let records = fx.records();
    let of = |seq: &str| -> Vec<RunState> {
        records
            .iter()
            .filter(|(_, r)| r.spec.sequence == seq)
            .map(|(_, r)| r.state)
            .collect()
    };
    assert_eq!(
        of("seq_refused_a"),
        [RunState::Analysed, RunState::Analysed]
    );
    assert_eq!(
        of("seq_refused_b"),
        [RunState::Unavailable, RunState::Unavailable]
    );
    assert_eq!(records.len(), 14);
}

/// Frame times of frame i (1-based) are i ms; `$PACE` sleeps per frame.
fn frame_runner(paced: bool, file: &str) -> String {
    let (sleep, mark) = if paced {
        ("sleep 0.1; ", "# paced: yes")
    } else {
        ("", "# paced: no")
    };
    format!(
        "mkdir -p \"$3/extra\"\ncp \"$1/groundtruth.txt\" \"$3/poses.txt\"\n\
         {{ echo '{mark}'; i=0; grep -v '^#' \"$1/rgb.txt\" | while read t f; do i=$((i+1)); {sleep}printf '%s 0.%03d\\n' \"$t\" \"$i\"; done; }} > \"$3/{file}\""
    )
}

#[test]
fn resources_latency_rtf_and_provenance_of_local_runs() {
    let fx = Fx::new();
    let sub = Fx::new();
    for f in [&fx, &sub] {
        write_sinusoid_sequence(&f.data, "toy", "seq_a", 20, 11, Z_FLAT, &[]);
        // The sequence came from a download: its archive is in sequence.json.
        let meta = serde_json::json!({
            "dataset": "toy", "sequence": "seq_a", "sha256": format!("{:064x}", 11),
            "adapter_version": 1, "tags": [],
            "sources": [{"file": "toy.tgz", "url": "https://example.org/toy.tgz", "urls": [],
                         "sha256": "ab".repeat(32), "size": 10}],
        });
        std::fs::write(f.data.join("toy/seq_a/sequence.json"), meta.to_string()).expect("meta");
        f.runner("burn", &burn_runner_body());
    }
    fx.runner("paced", &frame_runner(true, "extra/frame_times.txt"));
    fx.runner("unpaced", &frame_runner(false, "extra/frame_times.txt"));
    fx.runner(
        "timing_only",
        &frame_runner(false, "timing.txt").replace("echo '# paced: no'; ", ""),
    );
    fx.runner(
        "bad_times",
        "cp \"$1/groundtruth.txt\" \"$3/poses.txt\"\nmkdir -p \"$3/extra\"\n\
         printf '# paced: yes\\n100.0 0.01\\n100.1 -0.5\\n' > \"$3/extra/frame_times.txt\"",
    );
    let q = "timeout: { factor: 0, constant: 60 }\nparameters: { knob: 3, name: x }";
    fx.manifest(&[
        ("burn", "burn", q),
        ("paced", "paced", q),
        ("unpaced", "unpaced", q),
        ("timing_only", "timing_only", q),
        ("bad_times", "bad_times", q),
    ]);
    sub.manifest(&[("burn", "burn", q)]);
    // The same burn without a cgroup, at the same time.
    let subreaper = {
        let mut c = sub.evalctl(&["run", "--algo", "burn", "--dataset", "toy"]);
        c.env("EVALCTL_CONTAINMENT", "subreaper")
            .stdout(Stdio::null())
            .stderr(Stdio::piped());
        c.spawn().expect("spawn evalctl")
    };
    let out = fx.run(&[
        "--algo",
        "burn,paced,unpaced,timing_only,bad_times",
        "--dataset",
        "toy",
        "--jobs",
        "5",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let sub_out = subreaper.wait_with_output().expect("subreaper evalctl");
    assert!(
        sub_out.status.success(),
        "{}",
        String::from_utf8_lossy(&sub_out.stderr)
    );

    // 300 MiB touched, 2 CPU-seconds burnt: the peak and the CPU time within 10 %.
    let mib300 = (300u64 << 20) as f64;
    for (f, what) in [(&fx, "default containment"), (&sub, "subreaper")] {
        let (dir, r) = f.record("burn");
        assert_eq!(r.state, RunState::Analysed, "{what}: {r:?}");
        let res = r.resources.as_ref().expect("resources");
        let peak = res.peak_memory_bytes.expect("peak") as f64;
        assert!(
            (peak / mib300 - 1.0).abs() <= 0.10,
            "{what}: peak {peak} vs 300 MiB: {res:?}"
        );
        let cpu = res.cpu_s.expect("cpu_s");
        assert!(
            (cpu / 2.0 - 1.0).abs() <= 0.10,
            "{what}: cpu {cpu} s vs 2 s: {res:?}"
        );
        let (u, s) = (
            res.cpu_user_s.expect("user"),
            res.cpu_system_s.expect("system"),
        );
        assert!(
            (u + s - cpu).abs() <= 0.1,
            "{what}: user {u} + system {s} vs {cpu}"
        );
        assert_eq!(res.cpu_mean_cores, Some(cpu / res.wall_s));
        assert!(
            res.cpu_peak_cores.is_some_and(|c| c > 0.0),
            "{what}: {res:?}"
        );
        assert!(
            res.source
                .as_deref()
                .is_some_and(|s| s.starts_with(r.containment.expect("containment").as_str())),
            "{what}: {res:?}"
        );
        if what == "subreaper" {
            assert_eq!(r.containment, Some(store::Containment::Subreaper));
        }
        // The series: header, one row per sample, CPU never decreasing, the
        // 300 MiB seen while the burn ran.
        let sm = res.samples.as_ref().expect("samples");
        assert_eq!(
            (sm.period_s, sm.file.as_str()),
            (0.25, "extra/resources.csv")
        );
        let csv = std::fs::read_to_string(dir.join("extra/resources.csv")).expect("csv");
        let mut lines = csv.lines();
        assert_eq!(lines.next(), Some("elapsed_s,cpu_s,memory_bytes"));
        let rows: Vec<Vec<f64>> = lines
            .map(|l| l.split(',').map(|v| v.parse::<f64>().expect(l)).collect())
            .collect();
        assert_eq!(rows.len() as u64, sm.count);
        assert!(
            rows.windows(2)
                .all(|w| w[1][0] > w[0][0] && w[1][1] >= w[0][1]),
            "{csv}"
        );
        assert!(rows.last().expect("rows")[1] <= cpu + 0.02, "{csv}");
        let max_mem = rows.iter().map(|r| r[2]).fold(0.0, f64::max);
        assert!(max_mem >= 0.9 * mib300, "{what}: {csv}");
        assert!(sm.cost_s.is_some_and(|c| c >= 0.0 && c < res.wall_s));
        // Unpaced frame times: 1..=20 ms.
        let l = res.latency.as_ref().expect("latency");
        assert_eq!((l.frames, l.p95_s, l.max_s), (20, 0.019, 0.020), "{l:?}");
        assert_eq!(res.paced, Some(false));

        // Provenance: this build, this host, the parameters, the archive.
        let p = r.provenance.as_ref().expect("provenance");
        assert_eq!(p.evalctl_version, env!("CARGO_PKG_VERSION"));
        let head = Command::new("git")
            .args(["rev-parse", "HEAD"])
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .output()
            .ok()
            .filter(|o| o.status.success())
            .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string());
        if head.is_some() {
            assert_eq!(
                p.evalctl_commit, head,
                "the commit the binary was built from"
            );
        }
        assert_eq!(p.host.hostname, store::lock::hostname());
        let kernel = std::fs::read_to_string("/proc/sys/kernel/osrelease").expect("osrelease");
        assert_eq!(p.host.kernel, kernel.trim());
        assert!(p.host.cores >= 1 && p.host.memory_bytes > 0, "{p:?}");
        assert_eq!(p.parameters, serde_json::json!({"knob": 3, "name": "x"}));
        assert_eq!(p.dataset_archives.len(), 1);
        assert_eq!(p.dataset_archives[0].name, "toy.tgz");
        assert_eq!(p.dataset_archives[0].sha256, Some("ab".repeat(32)));
        assert!(p.image.is_none(), "a local run has no image");
    }

    // Paced and unpaced: the latency the file implies (1..=20 ms: median
    // 10.5 ms, nearest-rank p95 the 19th value), RTF = sequence duration
    // (last − first rgb.txt stamp, 1.9 s) / wall time. A paced run slept
    // 20 × 0.1 s, so its wall time exceeds the sequence's duration.
    for (algo, paced, file) in [
        ("paced", Some(true), "extra/frame_times.txt"),
        ("unpaced", Some(false), "extra/frame_times.txt"),
        ("timing_only", None, "timing.txt"),
    ] {
        let (_, r) = fx.record(algo);
        assert_eq!(r.state, RunState::Analysed, "{algo}: {r:?}");
        let res = r.resources.as_ref().expect("resources");
        let l = res.latency.as_ref().expect("latency");
        assert_eq!(l.frames, 20, "{algo}");
        assert!((l.median_s - 0.0105).abs() < 1e-12, "{algo}: {l:?}");
        assert_eq!(
            (l.p95_s, l.max_s, l.file.as_str()),
            (0.019, 0.020, file),
            "{algo}"
        );
        assert_eq!(res.paced, paced, "{algo}");
        let d = res.sequence_duration_s.expect("duration");
        assert!((d - 1.9).abs() < 1e-9, "{algo}: {d}");
        assert_eq!(res.real_time_factor, Some(d / res.wall_s), "{algo}");
        if paced == Some(true) {
            assert!(res.wall_s >= 2.0, "{algo}: slept 2 s in all: {res:?}");
            assert!(res.real_time_factor.expect("rtf") < 1.0);
        }
        assert!(!r.details.contains_key("frame_times_error"), "{algo}");
    }
    // A bad line: named in details, no latency, the run unaffected.
    let (_, r) = fx.record("bad_times");
    assert_eq!(r.state, RunState::Analysed, "{r:?}");
    let res = r.resources.as_ref().expect("resources");
    assert!(res.latency.is_none() && res.paced.is_none(), "{res:?}");
    let e = r.details["frame_times_error"]
        .as_str()
        .expect("frame_times_error");
    assert!(
        e.contains("extra/frame_times.txt: line 3: the seconds field is negative"),
        "{e}"
    );
}
