//! Containment of local runs: runners whose helpers leave
//! the process group — `setsid`, a double fork into a new session, with or
//! without the environment — are stopped as a whole by the ladder and the
//! straggler kill, and their memory is counted and limited. Each case runs
//! with every containment this machine offers: a cgroup (when evalctl runs
//! as root with the cgroup memory controller mounted) and the subreaper
//! fallback (forced with `EVALCTL_CONTAINMENT=subreaper`).
//!
//! "Survives" is checked without trusting evalctl: after evalctl has exited,
//! no process on the machine may carry the run's `EVALCTL_RUN_KEY` in its
//! environment, and the pids the helpers wrote must be gone.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

use evalctl::store::{self, Containment, RunRecord, RunState, StopReason};

use crate::support::bin::BIN;
use crate::support::files::write_executable;

/// SIGINT 0.3 s → SIGTERM 0.3 s → SIGKILL 0.5 s.
const LADDER: &str =
    "[ { signal: SIGINT, grace: 0.3 }, { signal: SIGTERM, grace: 0.3 }, { signal: SIGKILL, grace: 0.5 } ]";
const LADDER_TOTAL_S: f64 = 1.1;

struct Fx {
    _tmp: tempfile::TempDir,
    root: PathBuf,
}

impl Fx {
    fn new() -> Self {
        let tmp = tempfile::tempdir().expect("tempdir");
        let root = tmp.path().to_path_buf();
        std::fs::create_dir_all(root.join("runners")).expect("runners");
        // One tiny sequence: the runners below never read it.
        let seq = root.join("data/toy/seq");
        std::fs::create_dir_all(&seq).expect("sequence");
        std::fs::write(seq.join("rgb.txt"), "100.0 rgb/a.png\n100.1 rgb/b.png\n").expect("rgb");
        std::fs::write(
            seq.join("groundtruth.txt"),
            "100.0 0 0 0 0 0 0 1\n100.1 0.1 0 0 0 0 0 1\n",
        )
        .expect("gt");
        std::fs::write(
            seq.join("calibration.yaml"),
            "model: pinhole\nwidth: 64\nheight: 48\nfx: 50.0\nfy: 50.0\ncx: 32.0\ncy: 24.0\nfps: 10\n",
        )
        .expect("calibration");
        std::fs::write(
            seq.join("sequence.json"),
            serde_json::json!({"dataset": "toy", "sequence": "seq", "sha256": "0".repeat(64),
                               "adapter_version": 1, "tags": []})
            .to_string(),
        )
        .expect("sequence.json");
        Fx { _tmp: tmp, root }
    }

    /// `runners/<name>`: `/bin/sh` with `$3` = the run directory.
    fn runner(&self, name: &str, body: &str) {
        let path = self.root.join("runners").join(name);
        write_executable(&path, &format!("#!/bin/sh\nset -u\n{body}\n"));
    }

    fn manifest(&self, entries: &[(&str, &str)]) {
        let mut s = String::from("algorithms:\n");
        for (name, extra) in entries {
            s += &format!(
                "  {name}:\n    description: test\n    sensor: mono\n    executors: [local]\n    \
                 local: {{ command: [runners/{name}] }}\n    ladder: {LADDER}\n"
            );
            for line in extra.lines().filter(|l| !l.trim().is_empty()) {
                s += &format!("    {}\n", line.trim());
            }
        }
        std::fs::write(self.root.join("algorithms.yaml"), s).expect("manifest");
    }

    fn run(&self, algos: &str, containment: &str) -> Output {
        Command::new(BIN)
            .args(["run", "--algo", algos, "--dataset", "toy", "--jobs", "4"])
            .arg("--manifest")
            .arg(self.root.join("algorithms.yaml"))
            .arg("--data-root")
            .arg(self.root.join("data"))
            .arg("--results")
            .arg(self.root.join("results"))
            .env("EVALCTL_CONTAINMENT", containment)
            .current_dir(&self.root)
            .stdin(Stdio::null())
            .output()
            .expect("evalctl runs")
    }

    fn record(&self, algorithm: &str) -> (PathBuf, RunRecord) {
        let mut v: Vec<_> = store::scan::scan(&self.root.join("results"))
            .into_iter()
            .map(|r| (r.dir, r.record.expect("readable run.json")))
            .filter(|(_, r)| r.spec.algorithm == algorithm)
            .collect();
        assert_eq!(v.len(), 1, "one run of {algorithm}");
        v.remove(0)
    }
}

/// The containments to test here: the subreaper fallback always, a cgroup
/// when this process could make one (root and a cgroup memory controller).
fn containments() -> Vec<&'static str> {
    let mut v = vec!["subreaper"];
    // SAFETY: geteuid has no preconditions.
    let root = unsafe { libc::geteuid() } == 0;
    let v1 = Path::new("/sys/fs/cgroup/memory/cgroup.procs").exists();
    let v2 = std::fs::read_to_string("/sys/fs/cgroup/cgroup.controllers")
        .is_ok_and(|c| c.split_whitespace().any(|x| x == "memory"));
    if root && (v1 || v2) {
        v.push("cgroup");
    } else {
        eprintln!("no cgroup can be made here (root: {root}): only the subreaper path is tested");
    }
    v
}

/// Processes (not zombies) whose environment holds `EVALCTL_RUN_KEY=<key>`.
fn processes_of_run(key: &str) -> Vec<u32> {
    let needle = format!("EVALCTL_RUN_KEY={key}\0").into_bytes();
    let mut out = Vec::new();
    for e in std::fs::read_dir("/proc").expect("/proc").flatten() {
        let Some(pid) = e.file_name().to_str().and_then(|s| s.parse::<u32>().ok()) else {
            continue;
        };
        let zombie = std::fs::read_to_string(format!("/proc/{pid}/stat"))
            .ok()
            .and_then(|s| {
                s.rfind(')')
                    .map(|i| s[i + 1..].trim_start().starts_with('Z'))
            })
            .unwrap_or(true);
        if zombie {
            continue;
        }
        if let Ok(env) = std::fs::read(format!("/proc/{pid}/environ")) {
            if env.windows(needle.len()).any(|w| w == needle.as_slice()) {
                out.push(pid);
            }
        }
    }
    out
}

fn alive(pid: u32) -> bool {
    std::fs::read_to_string(format!("/proc/{pid}/stat"))
        .ok()
        .and_then(|s| {
            s.rfind(')')
                .map(|i| !s[i + 1..].trim_start().starts_with('Z'))
        })
        .unwrap_or(false)
}

/// The pid a helper wrote into `<run dir>/<name>` (waited for by the runner).
fn helper_pid(dir: &Path, name: &str) -> u32 {
    std::fs::read_to_string(dir.join(name))
        .unwrap_or_else(|e| panic!("{name} in {}: {e}", dir.display()))
        .trim()
        .parse()
        .expect("pid")
}

/// Nothing of the run is alive (evalctl has exited), and stopping took at
/// most the ladder's total grace + 1 s.
fn assert_nothing_survives(dir: &Path, r: &RunRecord, pid_files: &[&str], mode: &str) {
    let what = format!("{} ({mode})", r.spec.algorithm);
    let left = processes_of_run(&r.run_key);
    assert!(
        left.is_empty(),
        "{what}: processes of the run alive: {left:?}"
    );
    for f in pid_files {
        let pid = helper_pid(dir, f);
        assert!(!alive(pid), "{what}: helper {f} = {pid} survived");
    }
    let stop = r.timings.stop_requested_at.expect("stop requested");
    let end = r.timings.ended_at.expect("ended");
    let took = (end - stop).num_milliseconds() as f64 / 1000.0;
    assert!(
        took <= LADDER_TOTAL_S + 1.0,
        "{what}: stopping took {took} s (ladder {LADDER_TOTAL_S} s)"
    );
    let expected = if mode == "subreaper" {
        vec![Containment::Subreaper]
    } else {
        vec![Containment::CgroupV1, Containment::CgroupV2]
    };
    assert!(
        r.containment.is_some_and(|c| expected.contains(&c)),
        "{what}: containment {:?}",
        r.containment
    );
    if let Some(paths) = r.details.get("cgroup").and_then(|v| v.as_array()) {
        assert!(!paths.is_empty());
        for p in paths {
            let p = p.as_str().expect("cgroup path");
            assert!(!Path::new(p).exists(), "{what}: cgroup {p} not removed");
        }
    } else {
        assert_eq!(mode, "subreaper", "{what}: a cgroup run names its cgroup");
    }
}

/// Three runners whose helpers leave the process group, all at once:
/// - `setsid_stubborn`: a `setsid` helper that ignores SIGINT and SIGTERM
///   (the runner itself ignores them too): the whole ladder, SIGKILL ends both;
/// - `double_fork`: a grandchild in a new session, with a cleared
///   environment, its parent gone (an orphan the runner never waited for);
/// - `fork_and_leave`: the runner double-forks a stubborn grandchild into a new
///   session and exits at once: the straggler kill must find it.
#[test]
fn helpers_that_leave_the_group_do_not_outlive_the_run() {
    for mode in containments() {
        let fx = Fx::new();
        let helper = |file: &str| {
            format!("trap \"\" INT TERM; echo $$ > \"$0/{file}\"; while :; do sleep 0.05; done")
        };
        fx.runner(
            "setsid_stubborn",
            &format!(
                "trap '' INT TERM\nsetsid sh -c '{}' \"$3\" &\n\
                 while [ ! -s \"$3/helper.pid\" ]; do sleep 0.01; done\n\
                 while :; do sleep 0.05; done",
                helper("helper.pid")
            ),
        );
        fx.runner(
            "double_fork",
            &format!(
                "( env -i PATH=\"$PATH\" setsid sh -c '{}' \"$3\" & )\n\
                 while [ ! -s \"$3/grandchild.pid\" ]; do sleep 0.01; done\n\
                 sleep 600",
                helper("grandchild.pid")
            ),
        );
        fx.runner(
            "fork_and_leave",
            &format!(
                "( setsid sh -c '{}' \"$3\" & )\n\
                 while [ ! -s \"$3/left.pid\" ]; do sleep 0.01; done\n\
                 exit 0",
                helper("left.pid")
            ),
        );
        let t = "timeout: { factor: 0, constant: 1.5 }";
        fx.manifest(&[
            ("setsid_stubborn", t),
            ("double_fork", t),
            ("fork_and_leave", "timeout: { factor: 0, constant: 30 }"),
        ]);
        let out = fx.run("setsid_stubborn,double_fork,fork_and_leave", mode);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{mode}: {stderr}");

        let (dir, r) = fx.record("setsid_stubborn");
        assert_eq!(r.state, RunState::TimedOut, "{mode}: {r:?}");
        assert_eq!(r.stop_reason, Some(StopReason::Timeout));
        let sent: Vec<_> = r.signals_sent.iter().map(|s| s.signal.as_str()).collect();
        assert_eq!(sent, ["SIGINT", "SIGTERM", "SIGKILL"], "{mode}");
        assert_nothing_survives(&dir, &r, &["helper.pid"], mode);
        assert_eq!(
            r.message.as_deref(),
            Some(
                "the runner reached its timeout; it was killed by SIGKILL after evalctl sent \
                 SIGINT, then SIGTERM, then SIGKILL"
            )
        );

        // The runner's sh dies of SIGINT; its grandchild ignores it and
        // SIGTERM, so only the ladder's SIGKILL to every member ends the run.
        let (dir, r) = fx.record("double_fork");
        assert_eq!(r.state, RunState::TimedOut, "{mode}: {r:?}");
        let sent: Vec<_> = r.signals_sent.iter().map(|s| s.signal.as_str()).collect();
        assert_eq!(sent, ["SIGINT", "SIGTERM", "SIGKILL"], "{mode}: {r:?}");
        assert_nothing_survives(&dir, &r, &["grandchild.pid"], mode);

        // Exited 0 without poses.txt; its orphan was SIGKILLed as a straggler.
        let (dir, r) = fx.record("fork_and_leave");
        assert_eq!(r.state, RunState::Failed, "{mode}: {r:?}");
        assert_eq!(r.exit.as_ref().and_then(|e| e.code), Some(0));
        // The grandchild (with the `sleep` it may be running, and the subshell
        // that forked it if it has not finished exiting).
        assert!(
            r.details
                .get("stragglers_killed")
                .and_then(|v| v.as_u64())
                .is_some_and(|n| (1..=3).contains(&n)),
            "{mode}: {r:?}"
        );
        assert!(r.signals_sent.is_empty());
        let left = processes_of_run(&r.run_key);
        assert!(left.is_empty(), "{mode}: {left:?}");
        assert!(!alive(helper_pid(&dir, "left.pid")), "{mode}");
    }
}

/// A `setsid` helper allocates 256 MiB under `limits.memory: 64M`: the run is
/// `oom_killed`, its peak includes the helper's memory (≥ 90 % of the limit;
/// the runner's own shell is ~1 MiB), and nothing of it survives.
#[test]
fn a_setsid_helper_past_the_memory_limit_is_oom_killed_and_counted() {
    for mode in containments() {
        let fx = Fx::new();
        fx.runner(
            "setsid_hog",
            "setsid sh -c 'echo $$ > \"$0/hog.pid\"; exec dd if=/dev/zero of=/dev/null bs=256M count=100000' \"$3\" &\n\
             while [ ! -s \"$3/hog.pid\" ]; do sleep 0.01; done\n\
             sleep 600",
        );
        fx.manifest(&[(
            "setsid_hog",
            "timeout: { factor: 0, constant: 20 }\nlimits: { memory: 64M }",
        )]);
        let out = fx.run("setsid_hog", mode);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{mode}: {stderr}");
        let (dir, r) = fx.record("setsid_hog");
        assert_eq!(r.state, RunState::OomKilled, "{mode}: {r:?}");
        assert!(r.oom_killed);
        assert_eq!(r.stop_reason, Some(StopReason::MemoryLimit), "{mode}");
        let peak = r.peak_memory_bytes.expect("peak");
        assert!(
            peak >= (64 << 20) * 9 / 10,
            "{mode}: peak {peak} B does not hold the helper's memory"
        );
        if mode == "cgroup" {
            // The kernel enforced the limit: the charge never passed it.
            assert!(peak <= 64 << 20, "{mode}: peak {peak} B above the limit");
            assert!(r
                .details
                .get("cgroup_oom_kills")
                .and_then(|v| v.as_u64())
                .is_some_and(|n| n >= 1));
        }
        assert_nothing_survives(&dir, &r, &["hog.pid"], mode);
    }
}

/// `limits.pids` is enforced by the cgroup: a runner that forks 40 sleepers
/// under `pids: 10` sees forks fail, and run.json counts the refusals.
#[test]
fn the_pids_limit_is_enforced_in_a_cgroup() {
    if !containments().contains(&"cgroup") {
        return;
    }
    let fx = Fx::new();
    fx.runner(
        "forker",
        "for i in $(seq 40); do sleep 2 & done 2>/dev/null\nwait\nexit 0",
    );
    fx.manifest(&[(
        "forker",
        "timeout: { factor: 0, constant: 20 }\nlimits: { pids: 10 }",
    )]);
    let out = fx.run("forker", "cgroup");
    assert_eq!(out.status.code(), Some(1));
    let (_, r) = fx.record("forker");
    let hits = r
        .details
        .get("pids_limit_hits")
        .and_then(|v| v.as_u64())
        .unwrap_or(0);
    assert!(hits >= 1, "{r:?}");
}

/// evalctl SIGKILLed mid-run cannot stop anything; the next evalctl on this
/// machine finds the dead instance's run cgroup, SIGKILLs what is in it (a
/// `setsid` helper the old process-group kill of a resume would miss) and
/// removes it.
#[test]
fn the_next_evalctl_empties_and_removes_a_dead_evalctls_cgroup() {
    if !containments().contains(&"cgroup") {
        return;
    }
    let fx = Fx::new();
    fx.runner(
        "orphaned",
        "trap '' INT TERM\nsetsid sh -c 'trap \"\" INT TERM; echo $$ > \"$0/helper.pid\"; \
         while :; do sleep 0.05; done' \"$3\" &\nsleep 600",
    );
    fx.runner("quick", "exit 0");
    fx.manifest(&[
        ("orphaned", "timeout: { factor: 0, constant: 60 }"),
        ("quick", ""),
    ]);
    let mut first = Command::new(BIN)
        .args(["run", "--algo", "orphaned", "--dataset", "toy"])
        .arg("--manifest")
        .arg(fx.root.join("algorithms.yaml"))
        .arg("--data-root")
        .arg(fx.root.join("data"))
        .arg("--results")
        .arg(fx.root.join("results"))
        .env("EVALCTL_CONTAINMENT", "cgroup")
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("spawn evalctl");
    let t0 = std::time::Instant::now();
    let helper = loop {
        assert!(
            t0.elapsed() < std::time::Duration::from_secs(30),
            "run never started"
        );
        let recs = store::scan::scan(&fx.root.join("results"));
        if let Some(r) = recs.iter().find(|r| r.dir.join("helper.pid").is_file()) {
            if let Ok(text) = std::fs::read_to_string(r.dir.join("helper.pid")) {
                if let Ok(pid) = text.trim().parse::<u32>() {
                    break pid;
                }
            }
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    };
    first.kill().expect("SIGKILL evalctl");
    first.wait().expect("reaped");
    let (_, r) = fx.record("orphaned");
    let cgroups: Vec<String> = r.details["cgroup"]
        .as_array()
        .expect("cgroup paths in run.json")
        .iter()
        .map(|v| v.as_str().expect("path").to_string())
        .collect();
    // The helper outlives the SIGKILLed evalctl (nothing can act then); not
    // asserted: an evalctl of a test running in parallel may sweep it first.

    let out = fx.run("quick", "cgroup");
    assert_eq!(out.status.code(), Some(1), "quick wrote no poses.txt");
    assert!(
        !alive(helper),
        "helper {helper} of the dead evalctl survived"
    );
    assert!(processes_of_run(&r.run_key).is_empty());
    for p in &cgroups {
        assert!(!Path::new(p).exists(), "{p} not removed");
    }
}
