//! End-to-end tests: docker (drive the real `evalctl` binary against the real
//! dockerd that `.ci/setup.d/20-docker.sh` starts, with images built FROM the
//! local base image `evalctl/base:bookworm`).
//!
//! Each test writes a throw-away repository (algorithms.yaml, dockerfiles/,
//! runners/) and a canonical dataset into a temporary folder. The test image
//! `misbehave` holds one shell runner whose behaviour is chosen by the
//! `mode` parameter: the misbehaviours of the local executor's tests, inside
//! containers. Under CI (`CI=true`) a missing engine fails the tests; elsewhere
//! they are skipped with a message.

use std::collections::BTreeMap;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use serde_json::Value;

use crate::support::bin::{evalctl_in, text};
use crate::support::burn::BURN_PY;
use crate::support::checkout;
use crate::support::docker::{base_image, docker_ready};
use crate::support::files::write_executable;
use crate::support::sequence::write_helix_sequence;

/// evalctl's cache for these tests (wheels, build logs, vocabulary): kept
/// between runs in cargo's test scratch folder.
fn test_cache() -> PathBuf {
    PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("docker-cache")
}

/// `evalctl` in `dir` with these tests' cache and no stdin.
fn cached_evalctl(dir: &Path) -> Command {
    let mut c = evalctl_in(dir);
    c.env("EVALCTL_CACHE", test_cache()).stdin(Stdio::null());
    c
}

/// [`cached_evalctl`] on `args`, run to its end.
fn run_cached(dir: &Path, args: &[&str]) -> Output {
    cached_evalctl(dir)
        .args(args)
        .output()
        .expect("run evalctl")
}

/// The misbehaving runner. POSIX sh (dash in the base image); the mode is the
/// `mode:` line of params.yaml (the fourth argument). Its `burn` mode runs
/// [`BURN_PY`], put in place of `@BURN_PY@` by [`runner`].
const RUNNER: &str = r##"#!/bin/sh
# Misbehaving runner for the docker executor's tests.
seq="$1"; out="$3"; params="$4"
# Allocates and touches 300 MiB, burns CPU until the process has used 2
# CPU-seconds in all, writes poses and unpaced frame times of i ms.
BURN_PY='@BURN_PY@'
mode=$(sed -n 's/^mode: *//p' "$params" | tr -d "\"'")
echo "runner: mode=$mode uid=$(id -u) gid=$(id -g)"
echo "runner: this goes to stderr" >&2
poses() { cp "$seq/groundtruth.txt" "$out/poses.txt"; }
case "$mode" in
  good) poses; exit 0 ;;
  exit3) echo "giving up" >&2; exit 3 ;;
  no_poses) exit 0 ;;
  crash) kill -SEGV $$ ;;
  hang_after_output) poses; trap '' INT; while :; do sleep 1; done ;;
  slow) while :; do sleep 1; done ;;
  ignore_term) trap '' INT TERM; : > "$out/trapped"; while :; do sleep 1; done ;;
  oom) exec python3 -c 'b = bytearray(1 << 30); print(len(b))' ;;
  burn) exec python3 -S -c "$BURN_PY" "$@" ;;
  paced)
    poses; mkdir -p "$out/extra"
    { echo "# paced: yes"; i=0; grep -v '^#' "$seq/rgb.txt" | while read t f; do i=$((i+1)); sleep 0.1; printf '%s 0.%03d\n' "$t" "$i"; done; } > "$out/extra/frame_times.txt"
    exit 0 ;;
  hang_first)
    if [ -e "$out/attempted" ]; then poses; exit 0; fi
    : > "$out/attempted"
    while :; do echo "runner: still here"; sleep 1; done ;;
  facts)
    mkdir -p "$out/extra"
    f="$out/extra/facts.txt"
    echo "uid $(id -u)" > "$f"
    echo "gid $(id -g)" >> "$f"
    grep -E '^(CapEff|NoNewPrivs):' /proc/self/status | tr -d '\t' | sed 's/:/ /' >> "$f"
    echo "interfaces $(tail -n +3 /proc/net/dev | cut -d: -f1 | tr -d ' ' | sort | tr '\n' ',')" >> "$f"
    if touch "$seq/written" 2>/dev/null; then echo "sequence_writable yes" >> "$f"; else echo "sequence_writable no" >> "$f"; fi
    echo "qt $QT_QPA_PLATFORM" >> "$f"
    echo "display ${DISPLAY:-unset}" >> "$f"
    echo "args $*" >> "$f"
    c=/sys/fs/cgroup
    echo "mem_limit $(cat $c/memory/memory.limit_in_bytes 2>/dev/null || cat $c/memory.max)" >> "$f"
    echo "memsw_limit $(cat $c/memory/memory.memsw.limit_in_bytes 2>/dev/null || echo none)" >> "$f"
    echo "pids_max $(cat $c/pids/pids.max 2>/dev/null || cat $c/pids.max)" >> "$f"
    echo "cpu_quota $(cat $c/cpu/cpu.cfs_quota_us 2>/dev/null || cut -d' ' -f1 $c/cpu.max)" >> "$f"
    echo "cpu_period $(cat $c/cpu/cpu.cfs_period_us 2>/dev/null || cut -d' ' -f2 $c/cpu.max)" >> "$f"
    poses; exit 0 ;;
  *) echo "unknown mode $mode" >&2; exit 2 ;;
esac
"##;

/// [`RUNNER`] with the burn program in place.
fn runner() -> String {
    RUNNER.replace("@BURN_PY@", BURN_PY)
}

/// Algorithm entries: name → (mode, extra YAML lines).
fn algorithms_yaml(entries: &[(&str, &str, &str)]) -> String {
    let mut s = String::from("algorithms:\n");
    for (name, mode, extra) in entries {
        s.push_str(&format!(
            "  {name}:\n    description: docker test runner ({mode})\n    sensor: mono\n    executors: [docker]\n    docker: {{ image: misbehave }}\n    parameters: {{ mode: {mode} }}\n    alignment: se3\n{extra}"
        ));
    }
    s
}

/// A repository with the `misbehave` image and a dataset `ds` with `seqs`.
fn fixture(entries: &[(&str, &str, &str)], seqs: &[&str]) -> tempfile::TempDir {
    let d = tempfile::tempdir().expect("tempdir");
    let p = d.path();
    std::fs::create_dir_all(p.join("dockerfiles/misbehave")).unwrap();
    std::fs::create_dir_all(p.join("runners/misbehave")).unwrap();
    std::fs::write(
        p.join("dockerfiles/misbehave/Dockerfile"),
        format!(
            "FROM {}\nCOPY runners/misbehave/ /opt/runner/\nRUN chmod 0755 /opt/runner/run\n",
            base_image()
        ),
    )
    .unwrap();
    write_executable(&p.join("runners/misbehave/run"), &runner());
    std::fs::write(p.join("algorithms.yaml"), algorithms_yaml(entries)).unwrap();
    for s in seqs {
        write_helix_sequence(&p.join("data/ds").join(s), 20);
    }
    d
}

/// Every run.json under `results`, by algorithm name.
fn records(results: &Path) -> BTreeMap<String, Vec<Value>> {
    let mut out: BTreeMap<String, Vec<Value>> = BTreeMap::new();
    let mut stack = vec![results.to_path_buf()];
    while let Some(d) = stack.pop() {
        let Ok(rd) = std::fs::read_dir(&d) else {
            continue;
        };
        for e in rd.flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else if p.file_name().is_some_and(|n| n == "run.json") {
                let Ok(t) = std::fs::read_to_string(&p) else {
                    continue;
                };
                let Ok(v) = serde_json::from_str::<Value>(&t) else {
                    continue;
                };
                let algo = v["spec"]["algorithm"].as_str().unwrap_or("").to_string();
                out.entry(algo).or_default().push(v);
            }
        }
    }
    out
}

fn run_dir_of(results: &Path, rec: &Value) -> PathBuf {
    results
        .join(rec["spec"]["dataset"].as_str().unwrap())
        .join(rec["spec"]["sequence"].as_str().unwrap())
        .join(rec["spec"]["algorithm"].as_str().unwrap())
        .join(rec["run_key"].as_str().unwrap())
}

fn secs_between(a: &Value, b: &Value) -> f64 {
    let pa = chrono::DateTime::parse_from_rfc3339(a.as_str().expect("time")).expect("rfc3339");
    let pb = chrono::DateTime::parse_from_rfc3339(b.as_str().expect("time")).expect("rfc3339");
    (pb - pa).num_milliseconds() as f64 / 1000.0
}

fn container_exists(id: &str) -> bool {
    Command::new("docker")
        .args(["container", "inspect", id])
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false)
}

fn containers_with_label(label: &str) -> Vec<String> {
    let o = Command::new("docker")
        .args([
            "ps",
            "-aq",
            "--no-trunc",
            "--filter",
            &format!("label={label}"),
        ])
        .output()
        .expect("docker ps");
    String::from_utf8_lossy(&o.stdout)
        .lines()
        .map(str::to_string)
        .filter(|l| !l.is_empty())
        .collect()
}

const LADDER: &str = "    ladder: [ { signal: SIGINT, grace: 1 }, { signal: SIGTERM, grace: 1 }, { signal: SIGKILL, grace: 1 } ]\n";

#[test]
fn misbehaving_runners_end_in_the_right_state_inside_containers() {
    if !docker_ready("docker") {
        return;
    }
    let t3 = format!("    timeout: {{ factor: 0, constant: 3 }}\n{LADDER}");
    let t4 = format!("    timeout: {{ factor: 0, constant: 4 }}\n{LADDER}");
    let oom = "    limits: { memory: 64M, pids: 64, cpus: 1 }\n    timeout: { factor: 0, constant: 60 }\n".to_string();
    let entries = [
        ("good", "good", String::new()),
        ("exit3", "exit3", String::new()),
        ("no_poses", "no_poses", String::new()),
        ("crash", "crash", String::new()),
        ("hang_after_output", "hang_after_output", t4.clone()),
        ("slow", "slow", t3.clone()),
        ("ignore_term", "ignore_term", t3.clone()),
        ("oom", "oom", oom),
        (
            "facts",
            "facts",
            "    limits: { memory: 256M, pids: 100, cpus: 0.5 }\n".to_string(),
        ),
    ];
    let e: Vec<(&str, &str, &str)> = entries
        .iter()
        .map(|(a, b, c)| (*a, *b, c.as_str()))
        .collect();
    let repo = fixture(&e, &["seq1"]);
    let p = repo.path();
    let names: Vec<&str> = entries.iter().map(|e| e.0).collect();
    // No --executor: the default (auto) runs each algorithm on the first engine
    // it lists, docker for these.
    let o = run_cached(
        p,
        &[
            "run",
            "--jobs",
            "4",
            "--algo",
            &names.join(","),
            "--dataset",
            "ds",
            "--data-root",
            "data",
            "--results",
            "results",
        ],
    );
    // Some runs fail on purpose: exit code 1, not an evalctl error (2).
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    let results = p.join("results");
    let recs = records(&results);
    let expect = [
        ("good", "succeeded"),
        ("exit3", "failed"),
        ("no_poses", "failed"),
        ("crash", "crashed"),
        ("hang_after_output", "succeeded_forced_stop"),
        ("slow", "timed_out"),
        ("ignore_term", "timed_out"),
        ("oom", "oom_killed"),
        ("facts", "succeeded"),
    ];
    for (algo, state) in expect {
        let r = &recs
            .get(algo)
            .unwrap_or_else(|| panic!("no run.json for {algo}: {}", text(&o)))[0];
        assert_eq!(r["executor"], "docker", "{algo}: {r}");
        let got = r["execution_state"]
            .as_str()
            .or(r["state"].as_str())
            .unwrap_or("");
        assert_eq!(
            got,
            state,
            "{algo}: {}\n{}",
            serde_json::to_string_pretty(r).unwrap(),
            text(&o)
        );
        assert_eq!(r["executor"], "docker", "{algo}");
        // Every run carries its cost and provenance.
        assert!(r["resources"]["wall_s"].as_f64().is_some(), "{algo}: {r}");
        // The container's cgroup is read while it exists: a runner that ends
        // at once may be gone before the first reading; one stopped by the
        // ladder is there for seconds.
        if ["hang_after_output", "slow", "ignore_term"].contains(&algo) {
            let res = &r["resources"];
            assert!(res["peak_memory_bytes"].as_u64().is_some(), "{algo}: {r}");
            assert!(res["cpu_s"].as_f64().is_some(), "{algo}: {r}");
        }
        assert!(
            r["provenance"]["image"]["id"].as_str().is_some(),
            "{algo}: {r}"
        );
        assert!(
            r["provenance"]["host"]["kernel"].as_str().is_some(),
            "{algo}: {r}"
        );
        // Every container is removed afterwards.
        let id = r["details"]["container_id"]
            .as_str()
            .unwrap_or_else(|| panic!("{algo}: no container id"));
        assert!(!container_exists(id), "{algo}: container {id} left behind");
        // Logs were captured from the container.
        let dir = run_dir_of(&results, r);
        let out = std::fs::read_to_string(dir.join("stdout.log")).unwrap_or_default();
        let err = std::fs::read_to_string(dir.join("stderr.log")).unwrap_or_default();
        if algo != "oom" {
            assert!(
                out.contains(&format!("mode={algo}")),
                "{algo} stdout.log: {out:?}"
            );
            assert!(
                err.contains("this goes to stderr"),
                "{algo} stderr.log: {err:?}"
            );
            assert!(
                !out.contains("this goes to stderr"),
                "{algo}: streams mixed"
            );
        }
    }
    let exit3 = &recs["exit3"][0];
    assert_eq!(exit3["exit"]["code"], 3);
    assert_eq!(recs["crash"][0]["exit"]["signal_name"], "SIGSEGV");
    assert_eq!(recs["oom"][0]["oom_killed"], true);
    // Successful runs reached the analysis.
    assert_eq!(recs["good"][0]["state"], "analysed", "{}", recs["good"][0]);

    // The container that ignores SIGINT and SIGTERM: the whole ladder was
    // climbed and it was gone within the ladder's total grace (3 s) + 2 s.
    let it = &recs["ignore_term"][0];
    let sent: Vec<&str> = it["signals_sent"]
        .as_array()
        .expect("signals")
        .iter()
        .map(|s| s["signal"].as_str().unwrap_or(""))
        .collect();
    assert_eq!(sent, ["SIGINT", "SIGTERM", "SIGKILL"], "{it}");
    assert_eq!(it["exit"]["signal_name"], "SIGKILL", "{it}");
    let stop = secs_between(
        &it["timings"]["stop_requested_at"],
        &it["timings"]["ended_at"],
    );
    assert!(stop <= 3.0 + 2.0, "stopped {stop} s after the ladder began");
    // SIGTERM was enough for the one that only ignores SIGINT.
    let hang = &recs["hang_after_output"][0];
    let sent: Vec<&str> = hang["signals_sent"]
        .as_array()
        .expect("signals")
        .iter()
        .map(|s| s["signal"].as_str().unwrap_or(""))
        .collect();
    assert_eq!(sent, ["SIGINT", "SIGTERM"], "{hang}");

    // Isolation, as the runner saw it.
    let facts_dir = run_dir_of(&results, &recs["facts"][0]);
    let facts = std::fs::read_to_string(facts_dir.join("extra/facts.txt")).expect("facts.txt");
    let fact = |k: &str| {
        facts
            .lines()
            .find_map(|l| l.strip_prefix(&format!("{k} ")))
            .unwrap_or_else(|| panic!("no {k} in {facts}"))
            .trim()
            .to_string()
    };
    // SAFETY: getuid/getgid have no preconditions.
    let (uid, gid) = unsafe { (libc::getuid(), libc::getgid()) };
    // Never root inside: root's containers run as nobody, others as themselves.
    let (cuid, cgid) = evalctl::exec::docker::container_user(uid, gid);
    assert_ne!(fact("uid"), "0", "{facts}");
    assert_eq!(fact("uid"), cuid.to_string(), "{facts}");
    assert_eq!(fact("gid"), cgid.to_string(), "{facts}");
    assert_eq!(fact("CapEff"), "0000000000000000", "{facts}");
    assert_eq!(fact("NoNewPrivs"), "1", "{facts}");
    assert_eq!(fact("interfaces"), "lo,", "network none: {facts}");
    assert_eq!(fact("sequence_writable"), "no", "{facts}");
    assert_eq!(fact("qt"), "offscreen");
    assert_eq!(fact("display"), "unset");
    assert_eq!(
        fact("args"),
        "/data/sequence /data/sequence/calibration.yaml /data/output /data/output/params.yaml"
    );
    // The limits of algorithms.yaml, as the container's cgroup enforces them
    // (memory without swap: memsw = memory on cgroup v1).
    assert_eq!(fact("mem_limit"), (256u64 << 20).to_string(), "{facts}");
    let memsw = fact("memsw_limit");
    assert!(
        memsw == "none" || memsw == (256u64 << 20).to_string(),
        "{facts}"
    );
    assert_eq!(fact("pids_max"), "100", "{facts}");
    let quota: f64 = fact("cpu_quota").parse().expect("quota");
    let period: f64 = fact("cpu_period").parse().expect("period");
    assert!((quota / period - 0.5).abs() < 1e-9, "{facts}");
    // Output files belong to the invoking user.
    use std::os::unix::fs::MetadataExt;
    for f in ["poses.txt", "extra/facts.txt", "extra"] {
        let m = std::fs::metadata(facts_dir.join(f)).expect(f);
        assert_eq!((m.uid(), m.gid()), (uid, gid), "{f} owner");
    }
}

#[test]
fn unchanged_images_are_not_rebuilt_and_touched_runners_are() {
    if !docker_ready("docker") {
        return;
    }
    let repo = fixture(&[("good", "good", "")], &["seq1"]);
    let p = repo.path();
    let build = || {
        run_cached(
            p,
            &[
                "images",
                "build",
                "--algo",
                "good",
                "--manifest",
                "algorithms.yaml",
            ],
        )
    };
    let tag_of = |o: &Output| {
        let s = String::from_utf8_lossy(&o.stdout).to_string();
        s.split_whitespace()
            .find(|w| w.starts_with("evalctl/misbehave:"))
            .unwrap_or_else(|| panic!("no tag in {s}"))
            .to_string()
    };
    // First build (or cached from an earlier test run with the same content).
    let o1 = build();
    assert!(o1.status.success(), "{}", text(&o1));
    let tag1 = tag_of(&o1);
    let id1 = image_id(&tag1);
    // Unchanged: no build is invoked — the tag exists, same image, and no
    // build log is written.
    let logs = test_cache().join("build-logs");
    let log_count = || std::fs::read_dir(&logs).map(|r| r.count()).unwrap_or(0);
    let before = log_count();
    let o2 = build();
    assert!(o2.status.success(), "{}", text(&o2));
    let out2 = String::from_utf8_lossy(&o2.stdout);
    assert!(out2.contains("up to date (no build)"), "{}", text(&o2));
    assert_eq!(tag_of(&o2), tag1);
    assert_eq!(image_id(&tag1), id1);
    assert_eq!(log_count(), before, "a build log appeared: a build ran");
    // Touch the runner (a content change): a new tag, and a build.
    let runner = p.join("runners/misbehave/run");
    let mut s = std::fs::read_to_string(&runner).unwrap();
    s.push_str(&format!("# touched {:?}\n", std::time::SystemTime::now()));
    std::fs::write(&runner, s).unwrap();
    let o3 = build();
    assert!(o3.status.success(), "{}", text(&o3));
    let out3 = String::from_utf8_lossy(&o3.stdout);
    assert!(out3.contains(" built (log "), "{}", text(&o3));
    let tag3 = tag_of(&o3);
    assert_ne!(tag3, tag1);
    assert_ne!(image_id(&tag3), id1);
    // `images list` shows the new tag as current, the old one not.
    let l = run_cached(
        p,
        &["images", "list", "--manifest", "algorithms.yaml", "--json"],
    );
    assert!(l.status.success(), "{}", text(&l));
    let rows: Vec<Value> = serde_json::from_slice(&l.stdout).expect("json");
    let row = |t: &str| rows.iter().find(|r| r["tag"] == t).cloned();
    assert_eq!(row(&tag3).expect("new tag listed")["current"], true);
    if let Some(old) = row(&tag1) {
        assert_eq!(old["current"], false);
    }
    let _ = Command::new("docker").args(["rmi", &tag3]).output();
}

/// CPU, memory, latency, RTF and provenance of docker runs: a container that
/// touches 300 MiB and burns 2 CPU-seconds (peak and CPU within 10 %), and a
/// paced one; the image's pinned inputs (two host files, one of them an
/// `ORBvoc.txt`) come back from its labels.
#[test]
fn resources_and_provenance_inside_containers() {
    if !docker_ready("docker") {
        return;
    }
    let repo = fixture(&[("burn", "burn", ""), ("paced", "paced", "")], &["seq1"]);
    let p = repo.path();
    // Host files make the image's pinned inputs (their bytes enter the tag).
    let vocab = b"evalctl docker test: not a real vocabulary\n";
    let pin = b"a pinned input\n";
    let dir = test_cache().join("resources-test");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("ORBvoc.txt"), vocab).unwrap();
    std::fs::write(dir.join("pin.txt"), pin).unwrap();
    std::fs::write(
        p.join("dockerfiles/misbehave/context.yaml"),
        "host_files:\n  - { cache: resources-test/ORBvoc.txt, dest: vocab/ORBvoc.txt }\n  - { cache: resources-test/pin.txt, dest: pin.txt }\n",
    )
    .unwrap();
    let o = run_cached(
        p,
        &[
            "run",
            "--jobs",
            "2",
            "--algo",
            "burn,paced",
            "--dataset",
            "ds",
            "--data-root",
            "data",
            "--results",
            "results",
        ],
    );
    assert!(o.status.success(), "{}", text(&o));
    let recs = records(&p.join("results"));
    let sha = |b: &[u8]| {
        use sha2::Digest;
        hex::encode(sha2::Sha256::digest(b))
    };
    let mib300 = (300u64 << 20) as f64;
    let burn = &recs["burn"][0];
    assert_eq!(burn["state"], "analysed", "{burn}");
    let res = &burn["resources"];
    let peak = res["peak_memory_bytes"].as_f64().expect("peak");
    assert!(
        (peak / mib300 - 1.0).abs() <= 0.10,
        "peak {peak} vs 300 MiB: {res}"
    );
    let cpu = res["cpu_s"].as_f64().expect("cpu_s");
    assert!((cpu / 2.0 - 1.0).abs() <= 0.10, "cpu {cpu} s vs 2 s: {res}");
    assert!(
        res["source"]
            .as_str()
            .unwrap_or("")
            .starts_with("docker cgroup"),
        "{res}"
    );
    assert_eq!(res["latency"]["frames"], 20, "{res}");
    assert_eq!(res["latency"]["p95_s"], 0.019, "{res}");
    assert_eq!(res["paced"], false);
    let csv =
        std::fs::read_to_string(run_dir_of(&p.join("results"), burn).join("extra/resources.csv"))
            .expect("resources.csv");
    assert!(csv.starts_with("elapsed_s,cpu_s,memory_bytes\n"), "{csv}");
    assert_eq!(
        csv.lines().count() as u64 - 1,
        res["samples"]["count"].as_u64().expect("count")
    );
    let max_mem = csv
        .lines()
        .skip(1)
        .filter_map(|l| l.rsplit(',').next()?.parse::<f64>().ok())
        .fold(0.0, f64::max);
    assert!(max_mem >= 0.9 * mib300, "{csv}");
    // Provenance: the image by tag and id, its pinned inputs, the vocabulary.
    let prov = &burn["provenance"];
    let tag = burn["spec"]["invocation"]["image"].as_str().expect("tag");
    assert_eq!(prov["image"]["tag"], tag);
    assert_eq!(prov["image"]["id"].as_str(), Some(image_id(tag).as_str()));
    let sources = prov["image"]["sources"].as_array().expect("sources");
    let pinned = |name: &str| {
        sources
            .iter()
            .find(|s| s["name"] == name)
            .and_then(|s| s["sha256"].as_str())
            .map(str::to_string)
    };
    assert_eq!(pinned("vocab/ORBvoc.txt"), Some(sha(vocab)), "{prov}");
    assert_eq!(pinned("pin.txt"), Some(sha(pin)), "{prov}");
    assert_eq!(
        prov["vocabulary_sha256"].as_str(),
        Some(sha(vocab).as_str())
    );
    assert_eq!(prov["parameters"], serde_json::json!({"mode": "burn"}));
    assert_eq!(prov["evalctl_version"], env!("CARGO_PKG_VERSION"));
    assert!(prov["host"]["memory_bytes"].as_u64().is_some_and(|m| m > 0));
    // Paced: the file's latency; RTF = 1.9 s / wall, below 1 after 2 s of sleeps.
    let paced = &recs["paced"][0];
    assert_eq!(paced["state"], "analysed", "{paced}");
    let res = &paced["resources"];
    assert_eq!(res["paced"], true, "{res}");
    assert_eq!(res["latency"]["max_s"], 0.020, "{res}");
    let d = res["sequence_duration_s"].as_f64().expect("duration");
    assert!((d - 1.9).abs() < 1e-9, "{res}");
    let wall = res["wall_s"].as_f64().expect("wall");
    assert!(wall >= 2.0, "{res}");
    assert_eq!(res["real_time_factor"].as_f64(), Some(d / wall));
}

fn image_id(tag: &str) -> String {
    let o = Command::new("docker")
        .args(["image", "inspect", "--format", "{{.Id}}", tag])
        .output()
        .expect("docker image inspect");
    assert!(o.status.success(), "no image {tag}");
    String::from_utf8_lossy(&o.stdout).trim().to_string()
}

#[test]
fn sigkill_of_evalctl_leaves_orphans_that_the_next_start_removes_and_resumes() {
    if !docker_ready("docker") {
        return;
    }
    let long = "    timeout: { factor: 0, constant: 120 }\n";
    let repo = fixture(
        &[
            ("first", "hang_first", long),
            ("second", "hang_first", long),
        ],
        &["seq1"],
    );
    let p = repo.path();
    let args = [
        "run",
        "--executor",
        "docker",
        "--jobs",
        "2",
        "--algo",
        "first,second",
        "--dataset",
        "ds",
        "--data-root",
        "data",
        "--results",
        "results",
    ];
    let mut child = cached_evalctl(p)
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn evalctl");
    let results = p.join("results");
    // Wait until both runs are running and their logs stream.
    let deadline = Instant::now() + Duration::from_secs(120);
    let ids: Vec<String> = loop {
        let recs = records(&results);
        let running: Vec<&Value> = recs
            .values()
            .flatten()
            .filter(|r| r["state"] == "running" && r["details"]["container_id"].is_string())
            .collect();
        let streaming = running.iter().all(|r| {
            std::fs::read_to_string(run_dir_of(&results, r).join("stdout.log"))
                .is_ok_and(|s| s.contains("still here"))
        });
        if running.len() == 2 && streaming {
            break running
                .iter()
                .map(|r| r["details"]["container_id"].as_str().unwrap().to_string())
                .collect();
        }
        if Instant::now() > deadline || child.try_wait().ok().flatten().is_some() {
            let _ = child.kill();
            let mut e = String::new();
            if let Some(mut s) = child.stderr.take() {
                let _ = s.read_to_string(&mut e);
            }
            panic!("the two runs never ran together: {recs:?}\n{e}");
        }
        std::thread::sleep(Duration::from_millis(100));
    };
    // SIGKILL: evalctl cannot clean up; its containers keep running.
    child.kill().expect("SIGKILL evalctl");
    let _ = child.wait();
    for id in &ids {
        assert!(
            container_exists(id),
            "container {id} should outlive a SIGKILLed evalctl"
        );
    }
    // The next start removes the orphans and resumes the two runs.
    let o = run_cached(p, &args);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    for id in &ids {
        assert!(!container_exists(id), "orphan {id} was not removed");
    }
    let recs = records(&results);
    for algo in ["first", "second"] {
        let r = &recs[algo][0];
        assert_eq!(r["execution_state"], "succeeded", "{r}");
        assert_eq!(r["attempt"], 2, "{r}");
        assert_ne!(r["details"]["container_id"].as_str(), None);
    }
    // Nothing of either evalctl is left.
    let left: Vec<String> = ids
        .iter()
        .filter(|id| containers_with_label("evalctl.run_key").contains(id))
        .cloned()
        .collect();
    assert!(left.is_empty(), "{left:?}");
}

/// The runners' conversion logic, without the algorithms (pytest-free scripts), and the
/// helpers they share (runners/common).
#[test]
fn runner_conversions_are_right_without_the_algorithms() {
    let repo = checkout::repo();
    for (algo, file) in [
        ("common", "test_evalctl_runner.py"),
        ("orb_slam2", "test_convert.py"),
        ("lsd_slam", "test_convert.py"),
        ("svo", "test_convert.py"),
        ("dso", "test_convert.py"),
    ] {
        let script = repo.join("runners").join(algo).join(file);
        assert!(script.is_file(), "{} is missing", script.display());
        let o = Command::new("python3")
            .arg(&script)
            .output()
            .expect("python3");
        assert!(o.status.success(), "{algo}: {}", text(&o));
        assert!(
            String::from_utf8_lossy(&o.stdout).contains("passed"),
            "{algo}: {}",
            text(&o)
        );
    }
}

/// The built-in ORB-SLAM3 image (pinned wheels on the local base) runs a
/// synthetic sequence end to end; its analysed results have the same form as
/// the local executor's (same metrics.json keys, same run.json fields).
#[test]
fn builtin_orb_slam3_image_runs_a_synthetic_sequence_end_to_end() {
    if !docker_ready("docker") {
        return;
    }
    let repo = checkout::repo();
    let manifest = repo.join("algorithms.yaml");
    let d = tempfile::tempdir().expect("tempdir");
    let p = d.path();
    // The real cache (shared with the demo tests): the vocabulary and wheels.
    let run = |args: &[&str]| {
        evalctl_in(p)
            .args(args)
            .stdin(Stdio::null())
            .output()
            .expect("evalctl")
    };
    let m = manifest.to_str().unwrap();
    let o = run(&["vocab", "train", "--manifest", m]);
    assert!(o.status.success(), "{}", text(&o));
    let o = run(&[
        "synth",
        "--seed",
        "5",
        "--frames",
        "80",
        "--fps",
        "4",
        "--noise",
        "0",
        "--out",
        "data/synth/room",
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let common = [
        "--dataset",
        "synth",
        "--data-root",
        "data",
        "--results",
        "results",
        "--manifest",
        m,
    ];
    // Three trials, judged by their median as evalctl ranks them: monocular
    // ORB-SLAM3 is not deterministic (its threads, RANSAC in the initialiser),
    // and on a loaded machine a trial now and then initialises badly (seen in
    // CI with the other container tests beside it: one trial at 0.51 m).
    let mut a = vec![
        "run",
        "--executor",
        "docker",
        "--algo",
        "orb_slam3_mono_docker",
        "--trials",
        "3",
    ];
    a.extend(common);
    let o = run(&a);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let mut a = vec!["run", "--executor", "local", "--algo", "orb_slam3_mono"];
    a.extend(common);
    let o = run(&a);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let results = p.join("results");
    let recs = records(&results);
    let docks = &recs["orb_slam3_mono_docker"];
    assert_eq!(docks.len(), 3, "three docker trials");
    let dock = &docks[0];
    let local = &recs["orb_slam3_mono"][0];
    for r in docks.iter().chain([local]) {
        assert_eq!(r["state"], "analysed", "{r}");
    }
    assert_eq!(dock["executor"], "docker");
    assert!(dock["spec"]["build_identity"]
        .as_str()
        .unwrap()
        .starts_with("docker:sha256:"));
    let keys = |v: &Value| -> Vec<String> {
        let mut k: Vec<String> = v.as_object().expect("object").keys().cloned().collect();
        k.sort();
        k
    };
    assert_eq!(keys(dock), keys(local), "run.json fields differ");
    let metrics = |r: &Value| -> Value {
        let t = std::fs::read_to_string(run_dir_of(&results, r).join("analysis/metrics.json"))
            .expect("metrics.json");
        serde_json::from_str(&t).expect("json")
    };
    // Each frame's track call, timed by the runner around the wheel's call: one line per frame
    // of the 80 fed, in feed order (the stamps of rgb.txt), fed at the sequence's rate.
    let stamps: Vec<f64> = std::fs::read_to_string(p.join("data/synth/room/rgb.txt"))
        .expect("rgb.txt")
        .lines()
        .filter(|l| !l.trim().is_empty() && !l.starts_with('#'))
        .map(|l| l.split_whitespace().next().unwrap().parse().unwrap())
        .collect();
    assert_eq!(stamps.len(), 80);
    for r in docks.iter().chain([local]) {
        let path = run_dir_of(&results, r).join("extra/frame_times.txt");
        let t =
            std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let paced: Vec<&str> = t.lines().filter(|l| l.starts_with("# paced:")).collect();
        assert_eq!(paced, ["# paced: yes"], "{t}");
        let rows: Vec<(f64, f64)> = t
            .lines()
            .filter(|l| !l.trim().is_empty() && !l.starts_with('#'))
            .map(|l| {
                let f: Vec<f64> = l.split_whitespace().map(|x| x.parse().unwrap()).collect();
                assert_eq!(f.len(), 2, "{l}");
                (f[0], f[1])
            })
            .collect();
        assert_eq!(
            rows.iter().map(|r| r.0).collect::<Vec<_>>(),
            stamps,
            "{}",
            path.display()
        );
        assert!(rows.iter().all(|r| r.1.is_finite() && r.1 > 0.0), "{t}");
    }
    let mds: Vec<Value> = docks.iter().map(metrics).collect();
    let (md, ml) = (&mds[0], metrics(local));
    assert_eq!(keys(md), keys(&ml), "metrics.json fields differ");
    assert_eq!(md["alignment"], "sim3");
    // It really tracked: most frames in every trial, and a small median error
    // over the trials on the 80-frame room.
    let mut ates = Vec::new();
    for m in &mds {
        assert_eq!(m["algorithm"], "orb_slam3_mono_docker");
        let n = m["n_estimate"].as_u64().unwrap_or(0);
        assert!(n >= 40, "docker trial tracked only {n} frames: {m}");
        ates.push(m["ate"]["rmse"].as_f64().expect("ate rmse"));
    }
    ates.sort_by(f64::total_cmp);
    assert!(ates[1] < 0.1, "median ATE {} m of {ates:?}: {md}", ates[1]);
}

/// Ctrl-C (SIGINT) of evalctl while containers run: each is stopped through its
/// ladder, marked `interrupted`, removed, and evalctl exits 130.
#[test]
fn interrupting_evalctl_stops_and_removes_its_containers() {
    if !docker_ready("docker") {
        return;
    }
    let long = format!("    timeout: {{ factor: 0, constant: 120 }}\n{LADDER}");
    let repo = fixture(
        &[
            ("stubborn", "ignore_term", &long),
            ("patient", "slow", &long),
        ],
        &["seq1"],
    );
    let p = repo.path();
    let mut child = cached_evalctl(p)
        .args([
            "run",
            "--executor",
            "docker",
            "--jobs",
            "2",
            "--algo",
            "stubborn,patient",
            "--dataset",
            "ds",
            "--data-root",
            "data",
            "--results",
            "results",
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn evalctl");
    let results = p.join("results");
    let deadline = Instant::now() + Duration::from_secs(120);
    let ids: Vec<String> = loop {
        let recs = records(&results);
        let running: Vec<String> = recs
            .values()
            .flatten()
            .filter(|r| r["state"] == "running")
            .filter_map(|r| r["details"]["container_id"].as_str().map(str::to_string))
            .collect();
        // The stubborn runner must have installed its trap (it says so with
        // `trapped` in its output folder): a SIGINT that arrives before the
        // shell reached `trap` ends it at the first rung.
        let trapped = recs.get("stubborn").is_some_and(|v| {
            v.iter()
                .any(|r| run_dir_of(&results, r).join("trapped").exists())
        });
        if running.len() == 2 && trapped {
            break running;
        }
        assert!(
            Instant::now() < deadline && child.try_wait().ok().flatten().is_none(),
            "the runs never started: {recs:?}"
        );
        std::thread::sleep(Duration::from_millis(100));
    };
    // SAFETY: signalling our own child.
    unsafe { libc::kill(child.id() as i32, libc::SIGINT) };
    let status = child.wait().expect("wait evalctl");
    assert_eq!(status.code(), Some(130));
    for id in &ids {
        assert!(
            !container_exists(id),
            "container {id} left behind after Ctrl-C"
        );
    }
    let recs = records(&results);
    for algo in ["stubborn", "patient"] {
        let r = &recs[algo][0];
        assert_eq!(r["state"], "interrupted", "{r}");
        assert_eq!(r["stop_reason"], "cancelled", "{r}");
    }
    // The one ignoring SIGINT and SIGTERM needed SIGKILL; the other stopped at SIGINT.
    let sent = |algo: &str| -> Vec<String> {
        recs[algo][0]["signals_sent"]
            .as_array()
            .map(|a| {
                a.iter()
                    .filter_map(|s| s["signal"].as_str().map(str::to_string))
                    .collect()
            })
            .unwrap_or_default()
    };
    assert_eq!(sent("stubborn"), ["SIGINT", "SIGTERM", "SIGKILL"]);
    assert_eq!(sent("patient"), ["SIGINT"]);
}
