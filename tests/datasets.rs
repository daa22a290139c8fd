//! End-to-end tests: datasets. They drive the real `evalctl` binary against a
//! real HTTP server on 127.0.0.1 (tests/support/http_server.rs) with
//! manifests written to a temporary folder, and the archive extractor against
//! hostile archives built on the fly.

use crate::support::archives::{stored_zip_of_files, tar_gz_of_files, zip_of_files};
use crate::support::bin::{evalctl, interrupt, text};
use crate::support::canonical::{calib, read, seq_json};
use crate::support::files::walk;
use crate::support::frames::png;
use crate::support::http_server;
use crate::support::{checkout, shared};

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use http_server::{seeded_sha256, Faults, Resource, Server, CHUNK};
use sha2::Digest;

fn sha256_of(path: &Path) -> String {
    let (h, _) = evalctl::fetch::hash::hash_file(path, None).expect("hash file");
    h.finish_hex()
}

/// A temporary workspace: a manifest, a data root, a lock file.
struct Work {
    dir: tempfile::TempDir,
}

impl Work {
    fn new() -> Self {
        Self {
            dir: tempfile::tempdir().expect("tempdir"),
        }
    }
    fn manifest(&self, yaml: &str) -> PathBuf {
        let p = self.dir.path().join("datasets.yaml");
        std::fs::write(&p, yaml).expect("write manifest");
        p
    }
    fn data(&self) -> PathBuf {
        self.dir.path().join("data")
    }
    fn lock(&self) -> PathBuf {
        self.dir.path().join("datasets.lock")
    }
    fn download(&self, dataset: &str, name: &str) -> PathBuf {
        self.data().join(dataset).join(".downloads").join(name)
    }
    /// `evalctl fetch` with fast retry settings for loopback.
    fn fetch_cmd(&self, dataset: &str, extra: &[&str]) -> Command {
        let mut c = evalctl();
        c.args([
            "fetch",
            "--dataset",
            dataset,
            "--quiet",
            "--backoff-ms",
            "10",
        ]);
        if !extra.contains(&"--stall-timeout") {
            c.args(["--stall-timeout", "2"]);
        }
        c.arg("--manifest")
            .arg(self.dir.path().join("datasets.yaml"))
            .arg("--data-root")
            .arg(self.data())
            .args(extra);
        c
    }
    fn fetch(&self, dataset: &str, extra: &[&str]) -> Output {
        self.fetch_cmd(dataset, extra)
            .output()
            .expect("run evalctl")
    }
}

/// A manifest with one dataset whose one sequence downloads `urls`.
fn single_file_manifest(urls: &[String], sha256: Option<&str>) -> String {
    let urls: Vec<String> = urls.iter().map(|u| format!("\"{u}\"")).collect();
    let sha = sha256
        .map(|s| format!("\n        sha256: {s}"))
        .unwrap_or_default();
    format!(
        "datasets:\n  blob:\n    kind: tum\n    sequences:\n      - name: s\n        file_name: blob.bin\n        urls: [{}]{sha}\n",
        urls.join(", ")
    )
}

/// Bytes served beyond one full copy of the final version, from the log.
fn duplicate_bytes(server: &Server, path: &str, size: u64) -> u64 {
    let served: u64 = server
        .log()
        .iter()
        .filter(|s| s.path == path)
        .map(|s| s.end - s.start)
        .sum();
    served.saturating_sub(size)
}

// ---------------------------------------------------------------------------
// Resumable download

#[test]
fn a_200_mb_file_survives_24_connection_cuts_and_a_sigkill() {
    const SIZE: u64 = 200 * 1000 * 1000;
    const SEED: u64 = 0x5eed_0001;
    let server = Server::start();
    // 24 cut points from a fixed seed, spread over the file.
    let mut cuts: Vec<u64> = (0..24u64)
        .map(|i| (http_server::splitmix64(SEED + i) % (SIZE - 2)) + 1)
        .collect();
    cuts.sort_unstable();
    let mut r = Resource::seeded(SEED, SIZE);
    r.faults = Faults {
        cuts: cuts.clone(),
        // One CHUNK-sized write every 30 ms until the kill (lifted after it):
        // the kill then lands between two writes or during one, never with
        // several writes queued in the kernel's socket buffers (see below).
        pause_per_write: Some(Duration::from_millis(30)),
        ..Faults::default()
    };
    server.put("/big.bin", r);
    let w = Work::new();
    w.manifest(&single_file_manifest(&[server.url("/big.bin")], None));
    let part = w.download("blob", "blob.bin.part");

    // Run 1: killed with SIGKILL once the server has sent 3 MB. (Triggered by
    // the server's counter, not by the part's growth, so the kill does not
    // land right after the client wrote: a client that buffered writes would
    // be caught with up to a buffer's worth missing from the part.)
    let mut child = w
        .fetch_cmd("blob", &["--download-only", "--retries", "3"])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("spawn evalctl");
    let t0 = Instant::now();
    loop {
        let sent = server.bytes_served();
        if sent >= 3_000_000 {
            break;
        }
        assert!(
            t0.elapsed() < Duration::from_secs(60),
            "no progress: the server sent {sent} bytes"
        );
        if let Ok(Some(st)) = child.try_wait() {
            panic!("evalctl ended before the kill: {st:?}");
        }
        std::thread::sleep(Duration::from_millis(2));
    }
    nix::sys::signal::kill(
        nix::unistd::Pid::from_raw(child.id() as i32),
        nix::sys::signal::Signal::SIGKILL,
    )
    .expect("SIGKILL");
    let st = child.wait().expect("wait");
    assert!(!st.success());
    let killed_at = std::fs::metadata(&part)
        .expect("part survives the kill")
        .len();
    assert!(
        (3_000_000 - CHUNK as u64..SIZE).contains(&killed_at),
        "{killed_at}"
    );
    assert!(
        !w.download("blob", "blob.bin").exists(),
        "no final file before completion"
    );
    // Let the server notice the dead connection.
    std::thread::sleep(Duration::from_millis(300));
    server.update("/big.bin", |r| r.faults.pause_per_write = None);

    // Run 2: resumes from the part and rides out the remaining cuts.
    let out = w.fetch("blob", &["--download-only", "--retries", "3"]);
    assert!(out.status.success(), "{}", text(&out));
    let final_path = w.download("blob", "blob.bin");
    assert_eq!(sha256_of(&final_path), seeded_sha256(SEED, SIZE));
    assert!(!part.exists(), "the part is renamed into place");

    let log = server.log();
    let cut_responses = log.iter().filter(|s| cuts.contains(&s.end)).count();
    assert!(
        cut_responses >= 20,
        "at least 20 cuts were hit: {cut_responses}"
    );
    // Every resumed request continued exactly where the previous one stopped ...
    let resumed: Vec<_> = log.iter().filter(|s| s.status == 206).collect();
    assert!(resumed.len() >= 20, "{} resumed requests", resumed.len());
    assert!(
        log.iter().all(|s| s.status == 206 || s.start == 0),
        "never a restart from 0 after the first request"
    );
    // ... so no completed range went over the wire twice. After a cut the
    // overlap is exactly 0 (the client keeps every byte it received). After the
    // SIGKILL the restart asks for exactly the byte after what the killed
    // process had written; the overlap is what the server had handed to the
    // kernel that never reached the `.part`.
    //
    // "±1 chunk": a chunk is the server's write unit (CHUNK = 64 KiB, one
    // write(2) per chunk). A write the kernel accepted just before the kill may
    // still sit in the socket buffers, or in the client between read and
    // write; no client can save bytes it has not been given. Everything else
    // must be on disk: the client writes each received buffer before taking the
    // next (no user-space write buffer), and the server stops writing once the
    // dead client's FIN or RST is there, so bytes sent into a closed
    // connection are not counted as served. With a 30 ms pause after each
    // write the client has ample time to persist each chunk before the next
    // even on a loaded machine (with 10 ms, 1 run in ~27 under a load of 4
    // on 2 cores exceeded one chunk), so the overlap is ≤ 1 chunk. (At full speed the kernel's socket buffers
    // hold several MB on loopback; that part of the loss is the kernel's, not
    // the client's, and no ±1-chunk bound can hold for it.)
    let after_kill = log.iter().find(|s| s.status == 206 && s.start == killed_at);
    assert!(
        after_kill.is_some(),
        "a request resumed exactly at the killed part's length {killed_at}: {log:?}"
    );
    let mut ranges: Vec<(u64, u64)> = log.iter().map(|s| (s.start, s.end)).collect();
    ranges.sort_unstable();
    let overlaps: Vec<u64> = ranges
        .windows(2)
        .map(|w| w[0].1.saturating_sub(w[1].0))
        .filter(|o| *o > 0)
        .collect();
    assert!(
        overlaps.len() <= 1,
        "only the killed transfer overlaps: {overlaps:?}"
    );
    let dup = duplicate_bytes(&server, "/big.bin", SIZE);
    assert_eq!(overlaps.iter().sum::<u64>(), dup);
    assert!(
        dup <= CHUNK as u64,
        "{dup} bytes served twice, more than one chunk ({CHUNK}): the client held received data back"
    );
    assert_eq!(server.bytes_served(), SIZE + dup);
    eprintln!(
        "200 MB: {} responses, {} cut, killed at byte {killed_at}, {dup} bytes served twice",
        log.len(),
        cut_responses
    );
}

#[test]
fn ctrl_c_exits_130_and_leaves_a_resumable_part() {
    const SIZE: u64 = 20_000_000;
    let server = Server::start();
    let mut r = Resource::seeded(61, SIZE);
    r.faults.bytes_per_sec = Some(10_000_000);
    server.put("/f", r);
    let w = Work::new();
    w.manifest(&single_file_manifest(&[server.url("/f")], None));
    let part = w.download("blob", "blob.bin.part");
    let child = w
        .fetch_cmd("blob", &["--download-only"])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn");
    let t0 = Instant::now();
    while std::fs::metadata(&part).map(|m| m.len()).unwrap_or(0) < 2_000_000 {
        assert!(t0.elapsed() < Duration::from_secs(30), "no progress");
        std::thread::sleep(Duration::from_millis(20));
    }
    interrupt(&child);
    let out = child.wait_with_output().expect("wait");
    assert_eq!(out.status.code(), Some(130), "{}", text(&out));
    assert!(String::from_utf8_lossy(&out.stderr).contains("resume"));
    let kept = std::fs::metadata(&part).expect("part kept").len();
    assert!((2_000_000..SIZE).contains(&kept), "{kept}");
    assert!(w.download("blob", "blob.bin.part.json").is_file());
    server.update("/f", |r| r.faults.bytes_per_sec = None);
    let out = w.fetch("blob", &["--download-only"]);
    assert!(out.status.success(), "{}", text(&out));
    assert_eq!(
        sha256_of(&w.download("blob", "blob.bin")),
        seeded_sha256(61, SIZE)
    );
    let log = server.log();
    assert!(
        log.iter().any(|s| s.status == 206 && s.start == kept),
        "resumed at {kept}: {log:?}"
    );
}

/// A manifest with one dataset `many` of `n` sequences, sequence i downloading `/f{i}`.
fn many_files_manifest(server: &Server, n: usize) -> String {
    let mut y = String::from("datasets:\n  many:\n    kind: tum\n    sequences:\n");
    for i in 0..n {
        y.push_str(&format!(
            "      - name: s{i}\n        file_name: f{i}.bin\n        urls: [\"{}\"]\n",
            server.url(&format!("/f{i}"))
        ));
    }
    y
}

#[test]
fn parallel_downloads_are_bounded_by_jobs() {
    const N: usize = 6;
    const SIZE: u64 = 3_000_000;
    for jobs in [3u64, 1] {
        let server = Server::start();
        for i in 0..N {
            let mut r = Resource::seeded(700 + i as u64, SIZE);
            // ~0.3 s per file, so downloads that may overlap do.
            r.faults.bytes_per_sec = Some(10_000_000);
            server.put(&format!("/f{i}"), r);
        }
        let w = Work::new();
        w.manifest(&many_files_manifest(&server, N));
        let out = w.fetch("many", &["--download-only", "--jobs", &jobs.to_string()]);
        assert!(out.status.success(), "{}", text(&out));
        for i in 0..N {
            assert_eq!(
                sha256_of(&w.download("many", &format!("f{i}.bin"))),
                seeded_sha256(700 + i as u64, SIZE),
                "file {i}"
            );
        }
        let lock = std::fs::read_to_string(w.lock()).expect("lock file");
        assert_eq!(lock.matches("sha256").count(), N, "{lock}");
        let log = server.log();
        assert_eq!(log.len(), N, "one request per file: {log:?}");
        assert!(log
            .iter()
            .all(|s| s.status == 200 && s.end - s.start == SIZE));
        let max = server.max_concurrent();
        assert!(max <= jobs, "--jobs {jobs}: {max} connections at once");
        if jobs > 1 {
            assert!(max > 1, "--jobs {jobs}: downloads never overlapped");
        } else {
            assert_eq!(max, 1);
        }
        eprintln!("--jobs {jobs}: at most {max} connections at once");
    }
}

#[test]
fn a_server_that_ignores_range_restarts_the_file_cleanly() {
    const SIZE: u64 = 8_000_000;
    let server = Server::start();
    let mut r = Resource::seeded(7, SIZE);
    r.faults = Faults {
        ignore_range: true,
        cuts: vec![3_000_000],
        ..Faults::default()
    };
    server.put("/f", r);
    let w = Work::new();
    w.manifest(&single_file_manifest(
        &[server.url("/f")],
        Some(&seeded_sha256(7, SIZE)),
    ));
    let out = w.fetch("blob", &["--download-only"]);
    assert!(out.status.success(), "{}", text(&out));
    assert_eq!(
        sha256_of(&w.download("blob", "blob.bin")),
        seeded_sha256(7, SIZE)
    );
    let log = server.log();
    assert_eq!(log.len(), 2, "{log:?}");
    assert_eq!((log[0].status, log[0].end), (200, 3_000_000));
    assert!(
        log[1].range_header.as_deref() == Some("bytes=3000000-"),
        "the client asked to resume: {log:?}"
    );
    assert_eq!(
        (log[1].status, log[1].start, log[1].end),
        (200, 0, SIZE),
        "server sent it all again"
    );
}

#[test]
fn an_etag_change_midway_restarts_with_the_new_version() {
    const SIZE: u64 = 6_000_000;
    let server = Server::start();
    let mut r = Resource::seeded(11, SIZE);
    r.faults.change_at = Some(2_500_000);
    server.put("/f", r);
    let w = Work::new();
    w.manifest(&single_file_manifest(&[server.url("/f")], None));
    let out = w.fetch("blob", &["--download-only"]);
    assert!(out.status.success(), "{}", text(&out));
    // The new version (seed + 1), never a splice of v0's prefix and v1's tail.
    let new = seeded_sha256(12, SIZE);
    assert_eq!(sha256_of(&w.download("blob", "blob.bin")), new);
    let log = server.log();
    assert_eq!(log.len(), 2, "{log:?}");
    assert_eq!(
        log[1].if_range.as_deref(),
        Some("\"v0\""),
        "resumed against the old ETag"
    );
    assert_eq!((log[1].status, log[1].version, log[1].start), (200, 1, 0));
    // Trust on first use recorded the version that arrived.
    let lock = std::fs::read_to_string(w.lock()).expect("lock written");
    assert!(
        lock.contains(&new) && lock.contains("blob/blob.bin"),
        "{lock}"
    );
}

#[test]
fn a_mirror_serving_corrupted_bytes_is_discarded_and_the_next_mirror_used() {
    const SIZE: u64 = 3_000_000;
    let server = Server::start();
    let mut bad = Resource::seeded(21, SIZE);
    bad.faults.corrupt_at = Some(1_234_567);
    server.put("/bad/f", bad.clone());
    server.put("/good/f", Resource::seeded(21, SIZE));
    let want = seeded_sha256(21, SIZE);
    let w = Work::new();
    w.manifest(&single_file_manifest(
        &[server.url("/bad/f"), server.url("/good/f")],
        Some(&want),
    ));
    let out = w.fetch("blob", &["--download-only"]);
    assert!(out.status.success(), "{}", text(&out));
    assert_eq!(sha256_of(&w.download("blob", "blob.bin")), want);
    let paths: Vec<_> = server.log().iter().map(|s| s.path.clone()).collect();
    assert_eq!(paths, ["/bad/f", "/good/f"]);
    // The corrupted mirror is named, once, with both digests.
    let mut corrupted = vec![0u8; SIZE as usize];
    http_server::fill(21, 0, &mut corrupted);
    corrupted[1_234_567] ^= 0xFF;
    let actual = hex::encode(sha2::Sha256::digest(&corrupted));
    let err = String::from_utf8_lossy(&out.stderr);
    let warnings: Vec<&str> = err.lines().filter(|l| l.contains("warning")).collect();
    assert_eq!(warnings.len(), 1, "{err}");
    assert!(
        warnings[0].contains(&format!("{} served wrong bytes", server.url("/bad/f")))
            && warnings[0].contains(&format!("expected {want}"))
            && warnings[0].contains(&format!("actual {actual}")),
        "{err}"
    );

    // Every mirror corrupt: an error naming both digests, nothing at the final path.
    server.put("/bad2/f", bad);
    let w = Work::new();
    w.manifest(&single_file_manifest(
        &[server.url("/bad/f"), server.url("/bad2/f")],
        Some(&want),
    ));
    let out = w.fetch("blob", &["--download-only"]);
    assert!(!out.status.success(), "{}", text(&out));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains(&format!("expected {want}")) && err.contains(&format!("actual {actual}")),
        "{err}"
    );
    for u in ["/bad/f", "/bad2/f"] {
        let n = err
            .lines()
            .filter(|l| l.contains(&format!("warning: {} served wrong bytes", server.url(u))))
            .count();
        assert_eq!(n, 1, "one warning for {u}: {err}");
    }
    assert!(!w.download("blob", "blob.bin").exists());
    assert!(
        !w.download("blob", "blob.bin.part").exists(),
        "mismatching data is discarded"
    );
}

#[test]
fn all_mirrors_404_is_a_clear_error() {
    let server = Server::start();
    let w = Work::new();
    let urls = [server.url("/gone/a.tgz"), server.url("/also-gone/a.tgz")];
    w.manifest(&single_file_manifest(&urls, None));
    let out = w.fetch("blob", &[]);
    assert!(!out.status.success());
    assert_ne!(out.status.code(), Some(0));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("every mirror failed"), "{err}");
    for u in &urls {
        assert!(err.contains(&format!("{u}: HTTP 404")), "{err}");
    }
    assert_eq!(server.log().len(), 2, "404 is not retried");
    assert!(!w.data().join("blob/s").exists());
}

#[test]
fn a_closed_output_pipe_ends_quietly_and_missing_files_are_named_once() {
    // `evalctl datasets show tum_rgbd | head -1`: the reader is gone before
    // evalctl writes (the read end is closed here first, so no race).
    let (reader, writer) = std::io::pipe().expect("pipe");
    drop(reader);
    let manifest = checkout::repo().join("datasets.yaml");
    let out = evalctl()
        .args(["datasets", "show", "tum_rgbd", "--manifest"])
        .arg(&manifest)
        .stdout(writer)
        .stderr(Stdio::piped())
        .output()
        .expect("evalctl");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(141), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    // An error's causes are printed once, not the io error twice.
    let out = evalctl()
        .args([
            "datasets",
            "list",
            "--manifest",
            "/nonexistent/datasets.yaml",
        ])
        .output()
        .expect("evalctl");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("/nonexistent/datasets.yaml"), "{err}");
    assert_eq!(err.matches("No such file or directory").count(), 1, "{err}");
}

#[test]
fn server_errors_and_stalls_are_retried_and_resumed() {
    const SIZE: u64 = 4_000_000;
    let server = Server::start();
    let mut down = Resource::seeded(31, SIZE);
    down.faults.status = Some(503);
    server.put("/down/f", down);
    let mut stall = Resource::seeded(31, SIZE);
    stall.faults.stall = Some((1_000_000, Duration::from_millis(1500)));
    server.put("/stall/f", stall);
    let w = Work::new();
    w.manifest(&single_file_manifest(
        &[server.url("/down/f"), server.url("/stall/f")],
        Some(&seeded_sha256(31, SIZE)),
    ));
    let out = w.fetch(
        "blob",
        &[
            "--download-only",
            "--retries",
            "2",
            "--stall-timeout",
            "0.3",
        ],
    );
    assert!(out.status.success(), "{}", text(&out));
    assert_eq!(
        sha256_of(&w.download("blob", "blob.bin")),
        seeded_sha256(31, SIZE)
    );
    // The stalled response is logged when its handler wakes up.
    let t0 = Instant::now();
    while server.log().iter().filter(|s| s.path == "/stall/f").count() < 2
        && t0.elapsed() < Duration::from_secs(10)
    {
        std::thread::sleep(Duration::from_millis(50));
    }
    let log = server.log();
    let n503 = log.iter().filter(|s| s.status == 503).count();
    assert_eq!(
        n503, 3,
        "503 retried (retries = 2), then the next mirror: {log:?}"
    );
    let stalled: Vec<_> = log.iter().filter(|s| s.path == "/stall/f").collect();
    assert!(stalled.len() >= 2, "{stalled:?}");
    assert!(
        stalled.iter().any(|s| s.status == 200 && s.start == 0),
        "{stalled:?}"
    );
    assert!(
        stalled
            .iter()
            .any(|s| s.status == 206 && s.start == 1_000_000),
        "resumed after the stall: {stalled:?}"
    );
}

#[test]
fn trust_on_first_use_locks_the_digest_and_update_lock_accepts_a_change() {
    const SIZE: u64 = 1_000_000;
    let server = Server::start();
    server.put("/f", Resource::seeded(41, SIZE));
    let w = Work::new();
    w.manifest(&single_file_manifest(&[server.url("/f")], None));
    assert!(w.fetch("blob", &["--download-only"]).status.success());
    let v0 = seeded_sha256(41, SIZE);
    let lock = std::fs::read_to_string(w.lock()).expect("lock");
    assert!(lock.contains(&v0), "{lock}");

    // Upstream changes; the cached copy is gone.
    server.update("/f", |r| r.version = 1);
    std::fs::remove_file(w.download("blob", "blob.bin")).expect("rm");
    let out = w.fetch("blob", &["--download-only"]);
    assert!(!out.status.success(), "{}", text(&out));
    let err = String::from_utf8_lossy(&out.stderr);
    let v1 = seeded_sha256(42, SIZE);
    assert!(
        err.contains(&format!("expected {v0}")) && err.contains(&format!("actual {v1}")),
        "{err}"
    );
    assert!(err.contains("--update-lock"), "{err}");
    assert!(!w.download("blob", "blob.bin").exists());

    let out = w.fetch("blob", &["--download-only", "--update-lock"]);
    assert!(out.status.success(), "{}", text(&out));
    assert_eq!(sha256_of(&w.download("blob", "blob.bin")), v1);
    assert!(std::fs::read_to_string(w.lock())
        .expect("lock")
        .contains(&v1));
    // And a present, verified file is not downloaded again.
    let before = server.log().len();
    assert!(w.fetch("blob", &["--download-only"]).status.success());
    assert_eq!(server.log().len(), before);
}

#[test]
fn a_complete_part_is_finished_after_416_without_downloading_again() {
    const SIZE: u64 = 500_000;
    let server = Server::start();
    server.put("/f", Resource::seeded(51, SIZE));
    let w = Work::new();
    w.manifest(&single_file_manifest(
        &[server.url("/f")],
        Some(&seeded_sha256(51, SIZE)),
    ));
    // As if killed between the last byte and the rename.
    let dest = w.download("blob", "blob.bin");
    std::fs::create_dir_all(dest.parent().expect("parent")).expect("mkdir");
    let mut bytes = vec![0u8; SIZE as usize];
    http_server::fill(51, 0, &mut bytes);
    std::fs::write(w.download("blob", "blob.bin.part"), &bytes).expect("part");
    let meta = format!(
        "{{\"url\":\"{}\",\"etag\":\"\\\"v0\\\"\",\"last_modified\":null,\"total\":{SIZE}}}",
        server.url("/f")
    );
    std::fs::write(w.download("blob", "blob.bin.part.json"), meta).expect("sidecar");
    let out = w.fetch("blob", &["--download-only"]);
    assert!(out.status.success(), "{}", text(&out));
    assert_eq!(sha256_of(&dest), seeded_sha256(51, SIZE));
    let log = server.log();
    assert_eq!((log.len(), log[0].status), (1, 416), "{log:?}");
    assert_eq!(server.bytes_served(), 0);
}

#[test]
fn free_space_is_checked_from_content_length() {
    let server = Server::start();
    server.put("/huge", Resource::seeded(1, 1 << 50)); // 1 PiB announced
    let w = Work::new();
    w.manifest(&single_file_manifest(&[server.url("/huge")], None));
    let out = w.fetch("blob", &["--download-only"]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    // Download-only: the need is the download and the margin, both stated.
    let need = (1u64 << 50) + (64 << 20);
    assert!(
        err.contains("not enough free space")
            && err.contains(&format!(
                "need {need} bytes in all ({} to download + 0 to extract (not extracted) + {} kept free)",
                1u64 << 50,
                64 << 20
            )),
        "{err}"
    );
    assert!(
        !w.download("blob", "blob.bin.part").exists()
            && !w.download("blob", "blob.bin.part.json").exists(),
        "nothing stored"
    );
}

/// Run `cmd` to its end, or kill it after `limit` and fail (a fetch that
/// never ends must not hang the test suite).
fn output_within(mut cmd: Command, limit: Duration) -> (Output, Duration) {
    let t0 = Instant::now();
    let mut child = cmd
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn evalctl");
    let mut so = child.stdout.take().expect("stdout");
    let mut se = child.stderr.take().expect("stderr");
    let ho = std::thread::spawn(move || {
        let mut v = Vec::new();
        let _ = std::io::Read::read_to_end(&mut so, &mut v);
        v
    });
    let he = std::thread::spawn(move || {
        let mut v = Vec::new();
        let _ = std::io::Read::read_to_end(&mut se, &mut v);
        v
    });
    let status = loop {
        if let Some(st) = child.try_wait().expect("wait") {
            break st;
        }
        if t0.elapsed() > limit {
            let _ = child.kill();
            let _ = child.wait();
            let err = he.join().unwrap_or_default();
            panic!(
                "still running after {limit:?}; stderr:\n{}",
                String::from_utf8_lossy(&err)
            );
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    let out = Output {
        status,
        stdout: ho.join().unwrap_or_default(),
        stderr: he.join().unwrap_or_default(),
    };
    (out, t0.elapsed())
}

/// Body bytes the server sent for `path`.
fn served(server: &Server, path: &str) -> u64 {
    server
        .log()
        .iter()
        .filter(|s| s.path == path)
        .map(|s| s.end - s.start)
        .sum()
}

/// A mirror that ignores Range and cuts every response at
/// 3 MB restarts from 0 each time; a restart that cuts at the same point is no
/// progress, so the mirror is given up after the retries — named as not
/// honouring Range — and the next mirror finishes the file. (Were every
/// restart counted as progress, the fetch would never end.)
#[test]
fn a_range_ignoring_mirror_that_cuts_every_response_is_left_for_the_next() {
    const SIZE: u64 = 12_000_000;
    let server = Server::start();
    let mut bad = Resource::seeded(31, SIZE);
    bad.faults = Faults {
        ignore_range: true,
        cut_each_response: Some((3_000_000, 0)),
        ..Faults::default()
    };
    server.put("/bad/f", bad);
    server.put("/good/f", Resource::seeded(31, SIZE));
    let want = seeded_sha256(31, SIZE);
    let w = Work::new();
    w.manifest(&single_file_manifest(
        &[server.url("/bad/f"), server.url("/good/f")],
        Some(&want),
    ));
    let (out, took) = output_within(
        w.fetch_cmd("blob", &["--download-only"]),
        Duration::from_secs(120),
    );
    assert!(out.status.success(), "{}", text(&out));
    assert_eq!(sha256_of(&w.download("blob", "blob.bin")), want);
    let err = String::from_utf8_lossy(&out.stderr);
    let named: Vec<&str> = err
        .lines()
        .filter(|l| l.contains(&format!("{} does not honour Range", server.url("/bad/f"))))
        .collect();
    assert_eq!(named.len(), 1, "{err}");
    // 1 + 5 retries of 3 MB each, nothing like the endless loop.
    let bad_bytes = served(&server, "/bad/f");
    assert!(bad_bytes <= 6 * 3_000_000, "{bad_bytes} bytes from /bad/f");
    assert!(
        served(&server, "/good/f") <= SIZE,
        "the good mirror resumed"
    );
    eprintln!("took {took:?}, {bad_bytes} bytes from the Range-ignoring mirror");
}

/// When each restart gets a little further (so every
/// attempt is progress), the transfer bound ends it: at most 3× the file's
/// size from the mirror, then a clear error naming the mirror (without the
/// bound, the 20 MB file finishes after ~209 MB).
#[test]
fn a_range_ignoring_mirror_is_bounded_by_the_transfer_factor() {
    const SIZE: u64 = 20_000_000;
    let server = Server::start();
    let mut r = Resource::seeded(32, SIZE);
    r.faults = Faults {
        ignore_range: true,
        cut_each_response: Some((2_000_000, 1_000_000)),
        ..Faults::default()
    };
    server.put("/f", r);
    let w = Work::new();
    w.manifest(&single_file_manifest(
        &[server.url("/f")],
        Some(&seeded_sha256(32, SIZE)),
    ));
    let (out, _) = output_within(
        w.fetch_cmd("blob", &["--download-only"]),
        Duration::from_secs(120),
    );
    assert!(!out.status.success(), "{}", text(&out));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains(&format!("{}: transferred ", server.url("/f")))
            && err.contains("the limit of 3× its size (--max-transfer-factor)")
            && err.contains("does not honour Range"),
        "{err}"
    );
    // The client stops at 3 × 20 MB; the server may have a few writes in flight.
    let bytes = served(&server, "/f");
    assert!(
        bytes <= 3 * SIZE + 8 * CHUNK as u64 * 16,
        "{bytes} bytes served"
    );
    assert!(
        bytes >= 2 * SIZE,
        "{bytes} bytes served: the bound was not what stopped it"
    );
    assert!(!w.download("blob", "blob.bin").exists());

    // A smaller factor stops it sooner.
    let w2 = Work::new();
    w2.manifest(&single_file_manifest(
        &[server.url("/f")],
        Some(&seeded_sha256(32, SIZE)),
    ));
    let before = served(&server, "/f");
    let (out, _) = output_within(
        w2.fetch_cmd("blob", &["--download-only", "--max-transfer-factor", "1.5"]),
        Duration::from_secs(120),
    );
    assert!(!out.status.success(), "{}", text(&out));
    let bytes = served(&server, "/f") - before;
    assert!(
        bytes <= 3 * SIZE / 2 + 8 * CHUNK as u64 * 16,
        "{bytes} bytes served"
    );
}

/// A small file on a Range-ignoring server still completes
/// by restarting, as long as the restarts get further.
#[test]
fn a_small_file_on_a_range_ignoring_server_completes_by_restarting() {
    const SIZE: u64 = 4_000_000;
    let server = Server::start();
    let mut r = Resource::seeded(33, SIZE);
    r.faults = Faults {
        ignore_range: true,
        cuts: vec![1_000_000, 2_500_000],
        ..Faults::default()
    };
    server.put("/f", r);
    let w = Work::new();
    w.manifest(&single_file_manifest(
        &[server.url("/f")],
        Some(&seeded_sha256(33, SIZE)),
    ));
    let (out, _) = output_within(
        w.fetch_cmd("blob", &["--download-only"]),
        Duration::from_secs(60),
    );
    assert!(out.status.success(), "{}", text(&out));
    assert_eq!(
        sha256_of(&w.download("blob", "blob.bin")),
        seeded_sha256(33, SIZE)
    );
    let ends: Vec<(u16, u64, u64)> = server
        .log()
        .iter()
        .map(|s| (s.status, s.start, s.end))
        .collect();
    assert_eq!(
        ends,
        [(200, 0, 1_000_000), (200, 0, 2_500_000), (200, 0, SIZE)]
    );
}

/// A tmpfs of `mib` MiB mounted on `dir`, unmounted when dropped (needs
/// root, as on CI).
struct Tmpfs {
    dir: PathBuf,
}

impl Tmpfs {
    fn mount(dir: &Path, mib: u64) -> Self {
        std::fs::create_dir_all(dir).expect("mount point");
        let st = Command::new("mount")
            .args(["-t", "tmpfs", "-o", &format!("size={mib}m"), "tmpfs"])
            .arg(dir)
            .status()
            .expect("run mount");
        assert!(
            st.success(),
            "cannot mount a tmpfs (the free-space tests need root)"
        );
        Tmpfs {
            dir: dir.to_path_buf(),
        }
    }
}

impl Drop for Tmpfs {
    fn drop(&mut self) {
        let _ = Command::new("umount").arg(&self.dir).status();
    }
}

/// On a 100 MiB tmpfs, the free-space check counts the
/// extraction too — the manifest's `extracted_size`, else at least the
/// archive's size — states the margin and the total, and refuses before
/// anything is stored; a zip is checked against its central directory
/// before it is extracted (rather than downloading and then hitting ENOSPC).
#[test]
fn free_space_counts_the_extraction_on_a_small_tmpfs() {
    let server = Server::start();
    let margin: u64 = 64 << 20;
    // Each case: a fresh workspace whose data root is a 100 MiB tmpfs.
    let fetch_into = |yaml: &str| {
        let w = Work::new();
        w.manifest(yaml);
        let fs = Tmpfs::mount(&w.data(), 100);
        let (out, _) = output_within(w.fetch_cmd("blob", &[]), Duration::from_secs(60));
        let data = w.data();
        let available = evalctl::fetch::space::available_bytes(&data).expect("statvfs");
        (out, data, available, w, fs)
    };

    // (a) tar.gz with extracted_size: 20 MB + 60 MB + 64 MiB > 100 MiB.
    server.put("/a.tgz", Resource::seeded(41, 20_000_000));
    let (out, data, available, _w, _fs) = fetch_into(&format!(
        "datasets:\n  blob:\n    kind: tum\n    sequences:\n      - name: s\n        urls: [\"{}\"]\n        extracted_size: 60000000\n",
        server.url("/a.tgz")
    ));
    assert!(!out.status.success(), "{}", text(&out));
    let err = String::from_utf8_lossy(&out.stderr);
    let need = 20_000_000 + 60_000_000 + margin;
    assert!(
        err.contains(&format!(
            "need {need} bytes in all (20000000 to download + 60000000 to extract (the manifest's extracted_size) + {margin} kept free), {available} available"
        )),
        "{err}"
    );
    assert!(
        !data.join("blob/.downloads/a.tgz.part").exists(),
        "nothing stored"
    );

    // (b) without extracted_size: at least the archive's size again
    // (30 + 30 MB + 64 MiB > 100 MiB; the download alone would fit).
    server.put("/b.tgz", Resource::seeded(42, 30_000_000));
    let (out, data, _, _w, _fs) = fetch_into(&format!(
        "datasets:\n  blob:\n    kind: tum\n    sequences:\n      - name: s\n        urls: [\"{}\"]\n",
        server.url("/b.tgz")
    ));
    assert!(!out.status.success(), "{}", text(&out));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains(&format!(
            "need {} bytes in all (30000000 to download + 30000000 to extract (at least the archive's size, no extracted_size in the manifest) + {margin} kept free)",
            60_000_000 + margin
        )),
        "{err}"
    );
    assert!(
        !data.join("blob/.downloads/b.tgz.part").exists(),
        "nothing stored"
    );

    // (c) a small zip holding 120 MB (zeros): the download fits, its central
    // directory does not; refused before extracting, the download kept.
    let zeros = vec![0u8; 120_000_000];
    let z = zip_of_files(&[("big/zeros.bin".to_string(), zeros)]);
    let zlen = z.len() as u64;
    server.put("/c.zip", Resource::bytes(z));
    let (out, data, _, _w, _fs) = fetch_into(&format!(
        "datasets:\n  blob:\n    kind: tum\n    sequences:\n      - name: s\n        urls: [\"{}\"]\n",
        server.url("/c.zip")
    ));
    assert!(!out.status.success(), "{}", text(&out));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains(&format!(
            "need {} bytes in all (120000000 to extract {} (its central directory's sizes) + {margin} kept free; the download is kept)",
            120_000_000 + margin,
            data.join("blob/.downloads/c.zip").display()
        )),
        "{err}"
    );
    assert_eq!(
        std::fs::metadata(data.join("blob/.downloads/c.zip"))
            .map(|m| m.len())
            .ok(),
        Some(zlen)
    );
    let left: Vec<_> = std::fs::read_dir(data.join("blob"))
        .expect("dataset dir")
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n != ".downloads")
        .collect();
    assert!(left.is_empty(), "no staging or sequence left: {left:?}");
}

// ---------------------------------------------------------------------------
// The manifest through the CLI

#[test]
fn manifest_errors_name_line_and_column() {
    let w = Work::new();
    w.manifest("datasets:\n  x:\n    kind: tum\n    sequences:\n      - name: a\n        urls: [http://127.0.0.1:9/a]\n        colour: red\n");
    let out = w.fetch("x", &[]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("colour") && err.contains("datasets.yaml"),
        "{err}"
    );
    assert!(err.contains("line 7") || err.contains(":7:"), "{err}");
    w.manifest("datasets:\n  x:\n    kind: tum\n    sequences:\n      - name: a\n        size: many\n        urls: [http://127.0.0.1:9/a]\n");
    let err = String::from_utf8_lossy(&w.fetch("x", &[]).stderr).into_owned();
    assert!(err.contains("line 6") || err.contains(":6:"), "{err}");
}

#[test]
fn the_shipped_manifest_lists_and_shows() {
    let manifest = checkout::repo().join("datasets.yaml");
    let out = evalctl()
        .args(["datasets", "list", "--manifest"])
        .arg(&manifest)
        .output()
        .expect("run");
    assert!(out.status.success(), "{}", text(&out));
    let s = String::from_utf8_lossy(&out.stdout);
    for d in ["tum_rgbd", "icl_nuim", "euroc", "kitti"] {
        assert!(s.contains(d), "{s}");
    }
    // Nothing outside the repository: the shared KITTI fixture is the tests' own.
    assert!(!s.contains("kitti_local"), "{s}");
    let out = evalctl()
        .args(["datasets", "show", "tum_rgbd", "--manifest"])
        .arg(&manifest)
        .output()
        .expect("run");
    let s = String::from_utf8_lossy(&out.stdout);
    assert!(
        s.contains("rgbd_dataset_freiburg1_xyz") && s.contains("testing"),
        "{s}"
    );
    assert!(s.contains("https://vision.in.tum.de/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_walking_xyz_validation.tgz"), "{s}");
}

// ---------------------------------------------------------------------------
// Hostile archives

mod hostile {
    use super::*;
    use crate::support::archives::{raw_header, tar_of_raw_headers};
    use evalctl::archive::{extract, ArchiveError, Limits};

    struct Case {
        root: tempfile::TempDir,
    }

    impl Case {
        fn new() -> Self {
            Self {
                root: tempfile::tempdir().expect("tempdir"),
            }
        }
        /// root/{archive, target/} — "outside" is everything in root but target.
        fn run(&self, name: &str, bytes: &[u8]) -> Result<evalctl::archive::Stats, ArchiveError> {
            let a = self.root.path().join(name);
            std::fs::write(&a, bytes).expect("write archive");
            extract(
                &a,
                &self.root.path().join("work/target"),
                &[],
                &Limits::default(),
            )
        }
        /// Nothing but the archive and an empty `work/` exists: no target, no temp dir, no escapee.
        fn assert_nothing_written(&self, archive: &str) {
            let mut all = Vec::new();
            for e in walk(self.root.path()) {
                all.push(
                    e.strip_prefix(self.root.path())
                        .expect("prefix")
                        .display()
                        .to_string(),
                );
            }
            all.sort();
            let mut want = vec![archive.to_string(), "work".to_string()];
            want.sort();
            assert_eq!(all, want, "left behind: {all:?}");
        }
    }

    fn refused(r: Result<evalctl::archive::Stats, ArchiveError>, what: &str) -> String {
        match r {
            Err(e @ (ArchiveError::Refused { .. } | ArchiveError::TooLarge { .. })) => {
                e.to_string()
            }
            other => panic!("{what}: expected a refusal, got {other:?}"),
        }
    }

    #[test]
    fn path_traversal_is_refused() {
        let c = Case::new();
        let t = tar_of_raw_headers(&[
            (raw_header("ok.txt", b'0', 2, ""), b"ok".to_vec()),
            (
                raw_header("a/../../../evil.txt", b'0', 4, ""),
                b"evil".to_vec(),
            ),
        ]);
        let msg = refused(c.run("t.tar", &t), "traversal");
        assert!(msg.contains("..") && msg.contains("evil.txt"), "{msg}");
        c.assert_nothing_written("t.tar");
    }

    #[test]
    fn absolute_paths_are_refused() {
        let c = Case::new();
        let outside = c.root.path().join("abs.txt");
        let t = tar_of_raw_headers(&[(
            raw_header(&outside.display().to_string(), b'0', 3, ""),
            b"abs".to_vec(),
        )]);
        let msg = refused(c.run("t.tar", &t), "absolute");
        assert!(msg.contains("absolute"), "{msg}");
        assert!(!outside.exists());
        c.assert_nothing_written("t.tar");
        // The same in a zip.
        let c = Case::new();
        let mut z = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
        z.start_file("/etc/evalctl-abs", zip::write::SimpleFileOptions::default())
            .expect("zip entry");
        std::io::Write::write_all(&mut z, b"x").expect("write");
        let bytes = z.finish().expect("finish").into_inner();
        refused(c.run("z.zip", &bytes), "absolute in zip");
        assert!(!Path::new("/etc/evalctl-abs").exists());
        c.assert_nothing_written("z.zip");
    }

    #[test]
    fn escaping_symlinks_are_refused_and_inner_ones_kept() {
        let c = Case::new();
        let t = tar_of_raw_headers(&[
            (raw_header("seq/link", b'2', 0, "../../.."), Vec::new()),
            (
                raw_header("seq/link/evil.txt", b'0', 4, ""),
                b"evil".to_vec(),
            ),
        ]);
        let msg = refused(c.run("t.tar", &t), "symlink");
        assert!(msg.contains("symlink") && msg.contains("outside"), "{msg}");
        c.assert_nothing_written("t.tar");

        let c = Case::new();
        let t = tar_of_raw_headers(&[(raw_header("seq/abs", b'2', 0, "/etc"), Vec::new())]);
        refused(c.run("t.tar", &t), "absolute symlink");
        c.assert_nothing_written("t.tar");

        // A link that stays inside is fine, but nothing is written through it.
        let c = Case::new();
        let t = tar_of_raw_headers(&[
            (raw_header("seq/rgb/1.png", b'0', 1, ""), b"p".to_vec()),
            (raw_header("seq/latest", b'2', 0, "rgb/1.png"), Vec::new()),
        ]);
        c.run("t.tar", &t).expect("inner symlink accepted");
        let target = c.root.path().join("work/target");
        assert_eq!(
            std::fs::read(target.join("seq/latest")).expect("via link"),
            b"p"
        );
        let c = Case::new();
        let t = tar_of_raw_headers(&[
            (raw_header("seq/dir", b'2', 0, "."), Vec::new()),
            (raw_header("seq/dir/x", b'0', 1, ""), b"x".to_vec()),
        ]);
        let msg = refused(c.run("t.tar", &t), "write through link");
        assert!(msg.contains("not a folder"), "{msg}");
        c.assert_nothing_written("t.tar");
    }

    #[test]
    fn hard_links_outside_are_refused() {
        let c = Case::new();
        std::fs::write(c.root.path().join("secret"), b"s").expect("secret");
        let t = tar_of_raw_headers(&[(raw_header("seq/hl", b'1', 0, "../secret"), Vec::new())]);
        let msg = refused(c.run("t.tar", &t), "hard link ..");
        assert!(msg.contains("hard link"), "{msg}");
        let t = tar_of_raw_headers(&[(raw_header("seq/hl", b'1', 0, "/etc/passwd"), Vec::new())]);
        refused(c.run("t2.tar", &t), "hard link absolute");
        std::fs::remove_file(c.root.path().join("secret")).expect("rm");
        std::fs::remove_file(c.root.path().join("t.tar")).expect("rm");
        c.assert_nothing_written("t2.tar");
        // To an earlier entry inside: fine.
        let c = Case::new();
        let t = tar_of_raw_headers(&[
            (raw_header("a.txt", b'0', 1, ""), b"a".to_vec()),
            (raw_header("b.txt", b'1', 0, "a.txt"), Vec::new()),
        ]);
        c.run("t.tar", &t).expect("inner hard link");
        assert_eq!(
            std::fs::read(c.root.path().join("work/target/b.txt")).expect("b"),
            b"a"
        );
    }

    #[test]
    fn device_nodes_and_fifos_are_refused() {
        for (kind, name) in [(b'3', "char"), (b'4', "block"), (b'6', "fifo")] {
            let c = Case::new();
            let t = tar_of_raw_headers(&[(
                raw_header(&format!("dev/{name}"), kind, 0, ""),
                Vec::new(),
            )]);
            let msg = refused(c.run("t.tar", &t), name);
            assert!(msg.contains("device node or fifo"), "{msg}");
            c.assert_nothing_written("t.tar");
        }
    }

    /// A GNU sparse entry of 10 GB real size holding one data block: ~2 KB on disk.
    fn sparse_bomb() -> Vec<u8> {
        let real: u64 = 10 * 1000 * 1000 * 1000;
        let mut h = tar::Header::new_gnu();
        {
            let b = h.as_mut_bytes();
            b[..8].copy_from_slice(b"bomb.img");
        }
        h.set_mode(0o644);
        h.set_size(512); // one stored block
        h.set_entry_type(tar::EntryType::GNUSparse);
        {
            let g = h.as_gnu_mut().expect("gnu");
            // One data block of 512 bytes at the very end of the 10 GB file.
            // 12 octal digits fill the 12-byte fields (GNU allows no terminator).
            let off = format!("{:012o}", real - 512);
            let len = format!("{:012o}", 512);
            g.sparse[0].offset.copy_from_slice(off.as_bytes());
            g.sparse[0].numbytes.copy_from_slice(len.as_bytes());
            let rs = format!("{:012o}", real);
            g.realsize.copy_from_slice(rs.as_bytes());
        }
        h.set_cksum();
        tar_of_raw_headers(&[(*h.as_bytes(), vec![b'x'; 512])])
    }

    /// A gzip'd tar holding one 10 GB file of zeros, built by repeating one
    /// sync-flushed deflate segment (all-zero data makes every back-reference
    /// valid), with the true CRC-32 and length: ~10 MB on disk.
    fn gzip_bomb() -> Vec<u8> {
        use flate2::{Compress, Compression, Crc, FlushCompress};
        const SEG: usize = 8 << 20;
        let total: u64 = 10 * 1000 * 1000 * 1000 / SEG as u64 * SEG as u64;
        let head = raw_header("zeros.bin", b'0', total, "");
        let deflate = |data: &[u8]| -> Vec<u8> {
            let mut c = Compress::new(Compression::best(), false);
            let mut out = Vec::with_capacity(data.len() / 500 + 1024);
            c.compress_vec(data, &mut out, FlushCompress::Sync)
                .expect("deflate");
            while (c.total_in() as usize) < data.len() {
                out.reserve(1 << 16);
                c.compress_vec(
                    &data[c.total_in() as usize..],
                    &mut out,
                    FlushCompress::Sync,
                )
                .expect("deflate");
            }
            out
        };
        let zeros = vec![0u8; SEG];
        let seg = deflate(&zeros);
        let mut crc = Crc::new();
        crc.update(&head);
        let mut seg_crc = Crc::new();
        seg_crc.update(&zeros);
        let mut gz = vec![0x1f, 0x8b, 8, 0, 0, 0, 0, 0, 0, 255];
        gz.extend(deflate(&head));
        for _ in 0..(total / SEG as u64) {
            gz.extend_from_slice(&seg);
            crc.combine(&seg_crc);
        }
        // Trailer of the tar (two zero blocks) in the last block, then the final empty block.
        let tail = [0u8; 1024];
        gz.extend(deflate(&tail));
        crc.update(&tail);
        gz.extend_from_slice(&[0x03, 0x00]);
        gz.extend_from_slice(&crc.sum().to_le_bytes());
        gz.extend_from_slice(&((512 + total + 1024) as u32).to_le_bytes());
        gz
    }

    #[test]
    fn ten_gigabyte_bombs_are_refused_with_nothing_written() {
        let c = Case::new();
        let bomb = sparse_bomb();
        assert!(bomb.len() < 4096, "small on disk: {}", bomb.len());
        let msg = refused(c.run("sparse.tar", &bomb), "sparse bomb");
        assert!(msg.contains("exceed"), "{msg}");
        c.assert_nothing_written("sparse.tar");

        let c = Case::new();
        let bomb = gzip_bomb();
        assert!(bomb.len() < 20 << 20, "small on disk: {}", bomb.len());
        // The stream is a valid gzip of a 10 GB tar (checked on its first 64 MB).
        let mut d = flate2::read::GzDecoder::new(&bomb[..]);
        let mut first = vec![0u8; 64 << 20];
        std::io::Read::read_exact(&mut d, &mut first).expect("valid gzip");
        assert!(first[512..].iter().all(|b| *b == 0));
        let msg = refused(c.run("bomb.tar.gz", &bomb), "gzip bomb");
        assert!(msg.contains("exceed"), "{msg}");
        c.assert_nothing_written("bomb.tar.gz");

        // Header sizes can lie; the bytes actually written are bounded too.
        let c = Case::new();
        let a = c.root.path().join("z.zip");
        let mut z = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
        z.start_file("zeros.bin", zip::write::SimpleFileOptions::default())
            .expect("entry");
        std::io::Write::write_all(&mut z, &vec![0u8; 40 << 20]).expect("write");
        std::fs::write(&a, z.finish().expect("zip").into_inner()).expect("write");
        let limits = Limits {
            max_total_bytes: 16 << 20,
            ratio_floor: 1 << 20,
            ..Limits::default()
        };
        let r = extract(&a, &c.root.path().join("work/target"), &[], &limits);
        assert!(matches!(r, Err(ArchiveError::TooLarge { .. })), "{r:?}");
        c.assert_nothing_written("z.zip");
    }
}

// ---------------------------------------------------------------------------
// Adapters, each on an archive generated in the dataset's native layout,
// fetched over HTTP and adapted by `evalctl fetch`.

#[test]
fn tum_archives_including_a_validation_one_adapt_to_the_canonical_layout() {
    let stamps = [
        "1305031102.175304",
        "1305031102.211214",
        "1305031102.243211",
    ];
    let dstamps = [
        "1305031102.160407",
        "1305031102.226738",
        "1305031102.262886",
    ];
    let mut files = Vec::new();
    let root = "rgbd_dataset_freiburg1_xyz";
    let mut rgb = String::from(
        "# color images\n# file: 'rgbd_dataset_freiburg1_xyz.bag'\n# timestamp filename\n",
    );
    let mut depth = String::from(
        "# depth maps\n# file: 'rgbd_dataset_freiburg1_xyz.bag'\n# timestamp filename\n",
    );
    for (i, (t, d)) in stamps.iter().zip(dstamps).enumerate() {
        rgb.push_str(&format!("{t} rgb/{t}.png\n"));
        depth.push_str(&format!("{d} depth/{d}.png\n"));
        files.push((
            format!("{root}/rgb/{t}.png"),
            png(640, 480, false, false, 10 * i as u8),
        ));
        files.push((
            format!("{root}/depth/{d}.png"),
            png(640, 480, true, true, 7),
        ));
    }
    let gt = "# ground truth trajectory\n# file: 'rgbd_dataset_freiburg1_xyz.bag'\n# timestamp tx ty tz qx qy qz qw\n\
              1305031098.6659 1.3563 0.6305 1.6380 0.6132 0.5962 -0.3311 -0.3986\n\
              1305031098.6758 1.3543 0.6306 1.6360 0.6129 0.5966 -0.3316 -0.3980\n";
    files.push((format!("{root}/rgb.txt"), rgb.into_bytes()));
    files.push((format!("{root}/depth.txt"), depth.clone().into_bytes()));
    files.push((format!("{root}/groundtruth.txt"), gt.as_bytes().to_vec()));
    files.push((format!("{root}/accelerometer.txt"), b"# accelerometer data\n# file: 'x.bag'\n# timestamp ax ay az\n1305031098.6688 -0.0862 7.2431 -6.4838\n".to_vec()));
    // The validation archive unpacks into *_secret and has no ground truth.
    let vroot = "rgbd_dataset_freiburg3_walking_xyz_secret";
    let vfiles = vec![
        (
            format!("{vroot}/rgb.txt"),
            format!(
                "# color images\n# timestamp filename\n{} rgb/{}.png\n",
                stamps[0], stamps[0]
            )
            .into_bytes(),
        ),
        (
            format!("{vroot}/rgb/{}.png", stamps[0]),
            png(640, 480, false, false, 3),
        ),
    ];
    let server = Server::start();
    server.put(
        "/rgbd/dataset/freiburg1/rgbd_dataset_freiburg1_xyz.tgz",
        Resource::bytes(tar_gz_of_files(&files)),
    );
    server.put(
        "/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_walking_xyz_validation.tgz",
        Resource::bytes(tar_gz_of_files(&vfiles)),
    );
    let w = Work::new();
    w.manifest(&format!(
        "datasets:\n  tum_rgbd:\n    kind: tum\n    cameras:\n\
         \x20     freiburg1: {{width: 640, height: 480, fx: 517.306408, fy: 516.469215, cx: 318.643040, cy: 255.313989, k1: 0.262383, k2: -0.953104, p1: -0.005358, p2: 0.002628, k3: 1.163314, fps: 30, depth_factor: 5000}}\n\
         \x20     freiburg3: {{fx: 535.4, fy: 539.2, cx: 320.1, cy: 247.6, fps: 30, depth_factor: 5000}}\n    sequences:\n\
         \x20     - name: rgbd_dataset_freiburg1_xyz\n        camera: freiburg1\n        tags: [testing, handheld]\n\
         \x20       urls: [\"{}\", \"{}\"]\n\
         \x20     - name: rgbd_dataset_freiburg3_walking_xyz_validation\n        camera: freiburg3\n        tags: [dynamic, validation]\n\
         \x20       urls: [\"{}\"]\n",
        server.url("/missing/rgbd_dataset_freiburg1_xyz.tgz"),
        server.url("/rgbd/dataset/freiburg1/rgbd_dataset_freiburg1_xyz.tgz"),
        server.url("/rgbd/dataset/freiburg3/rgbd_dataset_freiburg3_walking_xyz_validation.tgz"),
    ));
    // Selection by tag: only the testing sequence.
    let out = w.fetch("tum_rgbd", &["--tag", "testing"]);
    assert!(out.status.success(), "{}", text(&out));
    let dir = w.data().join("tum_rgbd/rgbd_dataset_freiburg1_xyz");
    assert!(!w
        .data()
        .join("tum_rgbd/rgbd_dataset_freiburg3_walking_xyz_validation")
        .exists());
    let rgb_txt = read(&dir.join("rgb.txt"));
    assert_eq!(rgb_txt.lines().count(), 3);
    assert!(!rgb_txt.contains('#'), "headers stripped: {rgb_txt}");
    assert_eq!(
        rgb_txt.lines().next(),
        Some("1305031102.175304 rgb/1305031102.175304.png")
    );
    for l in rgb_txt.lines().chain(read(&dir.join("depth.txt")).lines()) {
        let p = l.split_whitespace().nth(1).expect("path");
        assert!(dir.join(p).is_file(), "{p}");
    }
    let gt_txt = read(&dir.join("groundtruth.txt"));
    assert_eq!(gt_txt.lines().next(), Some("1305031098.6659 1.356300000 0.630500000 1.638000000 0.613200000 0.596200000 -0.331100000 -0.398600000"));
    assert!(dir.join("accelerometer.txt").is_file());
    let c = calib(&dir);
    assert_eq!(
        (c.width, c.height, c.fx, c.k3, c.fps, c.depth_factor),
        (640, 480, 517.306408, 1.163314, 30.0, Some(5000.0))
    );
    let m = seq_json(&dir);
    assert_eq!(m["dataset"], "tum_rgbd");
    assert_eq!(m["kind"], "tum");
    assert_eq!(m["frames"], 3);
    assert_eq!(m["tags"], serde_json::json!(["testing", "handheld"]));
    assert_eq!(
        m["source_url"],
        server.url("/rgbd/dataset/freiburg1/rgbd_dataset_freiburg1_xyz.tgz"),
        "second mirror used"
    );
    assert_eq!(
        m["sha256"],
        hex::encode(sha2::Sha256::digest(tar_gz_of_files(&files)))
    );
    // Nothing but the sequences and the download cache under the dataset folder.
    let names: Vec<String> = std::fs::read_dir(w.data().join("tum_rgbd"))
        .expect("ls")
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names.len(), 2, "{names:?}");

    let out = w.fetch("tum_rgbd", &["--sequence", "*validation"]);
    assert!(out.status.success(), "{}", text(&out));
    let vdir = w
        .data()
        .join("tum_rgbd/rgbd_dataset_freiburg3_walking_xyz_validation");
    assert_eq!(read(&vdir.join("rgb.txt")).lines().count(), 1);
    assert!(!vdir.join("groundtruth.txt").exists());
    let m = seq_json(&vdir);
    assert_eq!(m["has_groundtruth"], false);
    assert!(
        m["notes"][0].as_str().expect("note").contains("_secret"),
        "{m}"
    );
    assert_eq!((calib(&vdir).k1, calib(&vdir).width), (0.0, 640));

    // Present sequences are not fetched again; `datasets verify` passes.
    let before = server.log().len();
    let out = w.fetch("tum_rgbd", &[]);
    assert!(
        out.status.success()
            && String::from_utf8_lossy(&out.stdout)
                .matches("present")
                .count()
                == 2,
        "{}",
        text(&out)
    );
    assert_eq!(server.log().len(), before);
    let out = evalctl()
        .args(["datasets", "verify", "--manifest"])
        .arg(w.dir.path().join("datasets.yaml"))
        .arg("--data-root")
        .arg(w.data())
        .output()
        .expect("verify");
    assert!(out.status.success(), "{}", text(&out));
    assert!(
        String::from_utf8_lossy(&out.stdout).contains("4 checked, 0 failed"),
        "{}",
        text(&out)
    );
    // A missing image is found by verify.
    std::fs::remove_file(dir.join("rgb/1305031102.211214.png")).expect("rm");
    let out = evalctl()
        .args(["datasets", "verify", "--manifest"])
        .arg(w.dir.path().join("datasets.yaml"))
        .arg("--data-root")
        .arg(w.data())
        .output()
        .expect("verify");
    assert!(
        !out.status.success()
            && String::from_utf8_lossy(&out.stdout).contains("1305031102.211214.png is missing"),
        "{}",
        text(&out)
    );
}

#[test]
fn icl_nuim_frame_indices_become_30_hz_times_and_fy_stays_negative() {
    let mut files = vec![];
    let mut assoc = String::new();
    for i in 0..4 {
        files.push((format!("rgb/{i}.png"), png(640, 480, false, false, i as u8)));
        files.push((format!("depth/{i}.png"), png(640, 480, true, true, 9)));
        assoc.push_str(&format!("{i} depth/{i}.png {i} rgb/{i}.png\n"));
    }
    files.push(("associations.txt".into(), assoc.into_bytes()));
    let gt = "0 0 0 -2.25 0 0 0 1\n1 0.000790207 0.0205082 -2.24628 -0.000341 0.000905 0.000124 1\n2 0.00157 0.0410 -2.2425 -0.0007 0.0018 0.00025 1\n3 0.0024 0.0615 -2.2388 -0.001 0.0027 0.0004 1\n";
    let server = Server::start();
    server.put(
        "/~ahanda/living_room_traj0_frei_png.tar.gz",
        Resource::bytes(tar_gz_of_files(&files)),
    );
    server.put(
        "/~ahanda/VaFRIC/livingRoom0.gt.freiburg",
        Resource::bytes(gt.as_bytes().to_vec()),
    );
    let w = Work::new();
    w.manifest(&format!(
        "datasets:\n  icl_nuim:\n    kind: icl_nuim\n    cameras:\n      icl: {{width: 640, height: 480, fx: 481.20, fy: -480.00, cx: 319.5, cy: 239.5, fps: 30, depth_factor: 5000}}\n\
         \x20   archives:\n      lr0: {{urls: [\"{}\"]}}\n      lr0_gt: {{urls: [\"{}\"]}}\n    sequences:\n\
         \x20     - name: living_room_traj0_frei_png\n        camera: icl\n        from: [{{archive: lr0}}, {{archive: lr0_gt}}]\n",
        server.url("/~ahanda/living_room_traj0_frei_png.tar.gz"),
        server.url("/~ahanda/VaFRIC/livingRoom0.gt.freiburg")
    ));
    let out = w.fetch("icl_nuim", &[]);
    assert!(out.status.success(), "{}", text(&out));
    let dir = w.data().join("icl_nuim/living_room_traj0_frei_png");
    let rgb: Vec<String> = read(&dir.join("rgb.txt"))
        .lines()
        .map(str::to_string)
        .collect();
    assert_eq!(
        rgb,
        [
            "0.000000 rgb/0.png",
            "0.033333 rgb/1.png",
            "0.066667 rgb/2.png",
            "0.100000 rgb/3.png"
        ]
    );
    assert_eq!(
        read(&dir.join("depth.txt")).lines().nth(3),
        Some("0.100000 depth/3.png")
    );
    let gt: Vec<String> = read(&dir.join("groundtruth.txt"))
        .lines()
        .map(str::to_string)
        .collect();
    assert_eq!(gt.len(), 4);
    assert!(
        gt[1].starts_with("0.033333 0.000790207 0.020508200 -2.246280000"),
        "{}",
        gt[1]
    );
    let c = calib(&dir);
    assert_eq!(
        (c.fx, c.fy, c.cx, c.cy, c.depth_factor),
        (481.2, -480.0, 319.5, 239.5, Some(5000.0))
    );
    let m = seq_json(&dir);
    assert_eq!(m["sources"].as_array().expect("sources").len(), 2);
    assert!(m["notes"][0].as_str().expect("note").contains("30 Hz"));
}

#[test]
fn euroc_room_zip_with_inner_zips_adapts_ns_and_wxyz() {
    let t0: u64 = 1403636579763555584;
    let mut inner = Vec::new();
    let mut cam = String::from("#timestamp [ns],filename\n");
    for i in 0..3u64 {
        let t = t0 + i * 50_000_000;
        cam.push_str(&format!("{t},{t}.png\n"));
        inner.push((
            format!("mav0/cam0/data/{t}.png"),
            png(752, 480, true, false, i as u8),
        ));
    }
    inner.push(("mav0/cam0/data.csv".into(), cam.into_bytes()));
    inner.push(("mav0/cam0/sensor.yaml".into(), b"# General sensor definitions.\nsensor_type: camera\ncomment: VI-Sensor cam0 (MT9M034)\n\n# Sensor extrinsics wrt. the body-frame.\nT_BS:\n  cols: 4\n  rows: 4\n  data: [0.0148655429818, -0.999880929698, 0.00414029679422, -0.0216401454975,\n         0.999557249008, 0.0149672133247, 0.025715529948, -0.064676986768,\n        -0.0257744366974, 0.00375618835797, 0.999660727178, 0.00981073058949,\n         0.0, 0.0, 0.0, 1.0]\n\n# Camera specific definitions.\nrate_hz: 20\nresolution: [752, 480]\ncamera_model: pinhole\nintrinsics: [458.654, 457.296, 367.215, 248.375] #fu, fv, cu, cv\ndistortion_model: radial-tangential\ndistortion_coefficients: [-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05]\n".to_vec()));
    inner.push(("mav0/imu0/data.csv".into(), b"#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]\n1403636579758555392,-0.099134701513277898,0.14730578886832138,0.02722713633111154,8.1476917083333333,-0.37592158333333331,-2.4026292499999999\n".to_vec()));
    inner.push(("mav0/state_groundtruth_estimate0/data.csv".into(), format!("#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], q_RS_y [], q_RS_z [], v_RS_R_x [m s^-1], v_RS_R_y [m s^-1], v_RS_R_z [m s^-1], b_w_RS_S_x [rad s^-1], b_w_RS_S_y [rad s^-1], b_w_RS_S_z [rad s^-1], b_a_RS_S_x [m s^-2], b_a_RS_S_y [m s^-2], b_a_RS_S_z [m s^-2]\n{},4.688319,-1.786938,0.783338,0.534108,-0.153029,-0.827383,-0.082152,-0.027876,0.033207,0.800006,-0.003172,0.021267,0.078502,-0.025266,0.136696,0.075593\n", t0 + 20_000_000).into_bytes()));
    let inner_zip = stored_zip_of_files(&inner);
    let room = stored_zip_of_files(&[
        (
            "machine_hall/MH_01_easy/MH_01_easy.zip".into(),
            inner_zip.clone(),
        ),
        (
            "machine_hall/MH_01_easy/MH_01_easy.bag".into(),
            vec![1u8; 1000],
        ),
        ("machine_hall/MH_02_easy/MH_02_easy.zip".into(), inner_zip),
    ]);
    let server = Server::start();
    server.put(
        "/server/api/core/bitstreams/7b2419c1/content",
        Resource::bytes(room),
    );
    let w = Work::new();
    w.manifest(&format!(
        "datasets:\n  euroc:\n    kind: euroc\n    archives:\n      machine_hall: {{urls: [\"{}\"], file_name: machine_hall.zip}}\n    sequences:\n\
         \x20     - name: MH_01_easy\n        tags: [machine_hall, easy]\n        from: [{{archive: machine_hall, members: [machine_hall/MH_01_easy/MH_01_easy.zip]}}]\n",
        server.url("/server/api/core/bitstreams/7b2419c1/content")
    ));
    let out = w.fetch("euroc", &[]);
    assert!(out.status.success(), "{}", text(&out));
    assert!(
        w.download("euroc", "machine_hall.zip").is_file(),
        "file_name names the cached room zip"
    );
    let dir = w.data().join("euroc/MH_01_easy");
    let rgb: Vec<String> = read(&dir.join("rgb.txt"))
        .lines()
        .map(str::to_string)
        .collect();
    assert_eq!(rgb[0], "1403636579.763555584 rgb/1403636579763555584.png");
    assert_eq!(rgb[2], "1403636579.863555584 rgb/1403636579863555584.png");
    let gt = read(&dir.join("groundtruth.txt"));
    assert_eq!(gt.trim(), "1403636579.783555584 4.688319000 -1.786938000 0.783338000 -0.153029000 -0.827383000 -0.082152000 0.534108000");
    let c = calib(&dir);
    assert_eq!(
        (c.width, c.height, c.fx, c.fy, c.cx, c.cy, c.k1, c.p2, c.fps),
        (
            752,
            480,
            458.654,
            457.296,
            367.215,
            248.375,
            -0.28340811,
            1.76187114e-05,
            20.0
        )
    );
    assert_eq!(c.color, "gray");
    let m = seq_json(&dir);
    assert_eq!(m["groundtruth_frame"], "body");
    assert_eq!(m["extrinsics"]["T_BS"][3], -0.0216401454975);
    assert!(
        m["notes"]
            .to_string()
            .contains("0.020 s after the first image"),
        "{m}"
    );
    // Only the selected member was unpacked; no extraction leftovers.
    assert!(!w.data().join("euroc/MH_02_easy").exists());
    let leftovers: Vec<_> = std::fs::read_dir(w.data().join("euroc"))
        .expect("ls")
        .flatten()
        .map(|e| e.file_name())
        .collect();
    assert_eq!(leftovers.len(), 2, "{leftovers:?}");
}

#[test]
fn kitti_odometry_zips_adapt_times_poses_and_p0() {
    let mut gray = Vec::new();
    let calib_txt = "P0: 7.188560000000e+02 0.000000000000e+00 6.071928000000e+02 0.000000000000e+00 0.000000000000e+00 7.188560000000e+02 1.852157000000e+02 0.000000000000e+00 0.000000000000e+00 0.000000000000e+00 1.000000000000e+00 0.000000000000e+00\n\
                     P1: 7.188560000000e+02 0.000000000000e+00 6.071928000000e+02 -3.861448000000e+02 0.000000000000e+00 7.188560000000e+02 1.852157000000e+02 0.000000000000e+00 0.000000000000e+00 0.000000000000e+00 1.000000000000e+00 0.000000000000e+00\n";
    for seq in ["00", "01"] {
        for i in 0..3 {
            gray.push((
                format!("dataset/sequences/{seq}/image_0/{i:06}.png"),
                png(1241, 376, true, false, i as u8),
            ));
            gray.push((
                format!("dataset/sequences/{seq}/image_1/{i:06}.png"),
                png(1241, 376, true, false, 1),
            ));
        }
        gray.push((
            format!("dataset/sequences/{seq}/times.txt"),
            b"0.000000e+00\n1.036400e-01\n2.073480e-01\n".to_vec(),
        ));
        gray.push((
            format!("dataset/sequences/{seq}/calib.txt"),
            calib_txt.as_bytes().to_vec(),
        ));
    }
    let a = 0.2f64; // rotation about y (yaw of a car, KITTI camera frame)
    let pose_line = |tz: f64, ang: f64| {
        format!(
            "{:e} 0.000000e+00 {:e} 1.000000e-01 0.000000e+00 1.000000e+00 0.000000e+00 -2.000000e-02 {:e} 0.000000e+00 {:e} {:e}\n",
            ang.cos(), ang.sin(), -ang.sin(), ang.cos(), tz
        )
    };
    let poses00 = format!(
        "{}{}{}",
        pose_line(0.0, 0.0),
        pose_line(0.85, a / 2.0),
        pose_line(1.7, a)
    );
    let poses = zip_of_files(&[
        ("dataset/poses/00.txt".into(), poses00.into_bytes()),
        (
            "dataset/poses/01.txt".into(),
            pose_line(0.0, 0.0).repeat(3).into_bytes(),
        ),
    ]);
    let server = Server::start();
    server.put(
        "/avg-kitti/data_odometry_gray.zip",
        Resource::bytes(zip_of_files(&gray)),
    );
    server.put("/avg-kitti/data_odometry_poses.zip", Resource::bytes(poses));
    let w = Work::new();
    w.manifest(&format!(
        "datasets:\n  kitti:\n    kind: kitti\n    archives:\n      gray: {{urls: [\"{}\"]}}\n      poses: {{urls: [\"{}\"]}}\n    sequences:\n\
         \x20     - name: \"00\"\n        from: [{{archive: gray, members: [dataset/sequences/00/]}}, {{archive: poses, members: [dataset/poses/00.txt]}}]\n\
         \x20     - name: \"01\"\n        from: [{{archive: gray, members: [dataset/sequences/01/]}}]\n",
        server.url("/avg-kitti/data_odometry_gray.zip"),
        server.url("/avg-kitti/data_odometry_poses.zip")
    ));
    let out = w.fetch("kitti", &[]);
    assert!(out.status.success(), "{}", text(&out));
    // The shared gray zip was downloaded once for both sequences.
    assert_eq!(
        server
            .log()
            .iter()
            .filter(|s| s.path.ends_with("gray.zip"))
            .count(),
        1
    );
    let dir = w.data().join("kitti/00");
    let rgb: Vec<String> = read(&dir.join("rgb.txt"))
        .lines()
        .map(str::to_string)
        .collect();
    assert_eq!(
        rgb,
        [
            "0.000000 rgb/000000.png",
            "0.103640 rgb/000001.png",
            "0.207348 rgb/000002.png"
        ]
    );
    assert!(!dir.join("image_1").exists());
    let gt: Vec<Vec<f64>> = read(&dir.join("groundtruth.txt"))
        .lines()
        .map(|l| {
            l.split_whitespace()
                .map(|v| v.parse().expect("number"))
                .collect()
        })
        .collect();
    assert_eq!(gt.len(), 3);
    let last = &gt[2];
    assert!((last[0] - 0.207348).abs() < 1e-9);
    assert!(
        (last[1] - 0.1).abs() < 1e-9
            && (last[2] + 0.02).abs() < 1e-9
            && (last[3] - 1.7).abs() < 1e-9
    );
    // R_y(a) = quaternion (0, sin(a/2), 0, cos(a/2)).
    assert!(
        (last[4]).abs() < 1e-9
            && (last[5] - (a / 2.0).sin()).abs() < 1e-9
            && (last[7] - (a / 2.0).cos()).abs() < 1e-9,
        "{last:?}"
    );
    let c = calib(&dir);
    assert_eq!(
        (c.fx, c.fy, c.cx, c.cy, c.width, c.height, c.k1, c.fps),
        (718.856, 718.856, 607.1928, 185.2157, 1241, 376, 0.0, 10.0)
    );
    let m1 = seq_json(&w.data().join("kitti/01"));
    assert_eq!(m1["has_groundtruth"], false);
    assert!(!w.data().join("kitti/01/groundtruth.txt").exists());
    let m0 = seq_json(&dir);
    assert_ne!(
        m0["sha256"], m1["sha256"],
        "00 also depends on the poses zip"
    );
}

#[test]
fn a_local_kitti_folder_becomes_a_canonical_sequence() {
    let fixture = shared::data_file("kitti07_first160");
    assert!(
        fixture.join("rgb.txt").is_file(),
        "fixture missing: {}",
        fixture.display()
    );
    let w = Work::new();
    // Once with the manifest camera, once from the folder's KITTI calib.txt alone.
    w.manifest(&format!(
        "datasets:\n  kitti_local:\n    kind: local\n    cameras:\n      kitti07: {{fx: 707.0912, fy: 707.0912, cx: 601.8873, cy: 183.1104, fps: 10}}\n    sequences:\n\
         \x20     - name: kitti07_first160\n        camera: kitti07\n        path: \"{}\"\n\
         \x20     - name: from_calib\n        path: \"{}\"\n",
        fixture.display(),
        fixture.display()
    ));
    let out = w.fetch("kitti_local", &[]);
    assert!(out.status.success(), "{}", text(&out));
    for name in ["kitti07_first160", "from_calib"] {
        let dir = w.data().join("kitti_local").join(name);
        let rgb = read(&dir.join("rgb.txt"));
        assert_eq!(rgb.lines().count(), 160);
        assert_eq!(rgb.lines().next(), Some("0.000000 rgb/000000.png"));
        assert!(dir.join("rgb/000159.png").is_file());
        assert_eq!(read(&dir.join("groundtruth.txt")).lines().count(), 160);
        let c = calib(&dir);
        assert_eq!(
            (c.fx, c.fy, c.cx, c.cy, c.width, c.height, c.color.as_str()),
            (707.0912, 707.0912, 601.8873, 183.1104, 1226, 370, "gray")
        );
        let m = seq_json(&dir);
        assert_eq!(
            (m["frames"].as_u64(), m["kind"].as_str()),
            (Some(160), Some("local"))
        );
        assert_eq!(m["sha256"].as_str().map(str::len), Some(64));
    }
    assert_eq!(
        calib(&w.data().join("kitti_local/kitti07_first160")).fps,
        10.0
    );
}

// ---------------------------------------------------------------------------
// Benchmark (a command, not a test; no timing is asserted):
//   cargo test -p evalctl --test datasets -- --ignored --nocapture bench_fetch
// EVALCTL_BENCH_ROUNDS (default 3) alternating curl / `evalctl fetch` rounds.

/// CPU seconds (user + system) of this process and of its waited-for children.
fn cpu_seconds() -> (f64, f64) {
    let get = |who| {
        // SAFETY: getrusage fills the zeroed struct it is given.
        let mut ru: libc::rusage = unsafe { std::mem::zeroed() };
        unsafe { libc::getrusage(who, &mut ru) };
        let t = |tv: libc::timeval| tv.tv_sec as f64 + tv.tv_usec as f64 * 1e-6;
        t(ru.ru_utime) + t(ru.ru_stime)
    };
    (get(libc::RUSAGE_SELF), get(libc::RUSAGE_CHILDREN))
}

/// Wall seconds and CPU seconds (this process + children) of `f`.
fn measure<T>(f: impl FnOnce() -> T) -> (T, f64, f64) {
    let (s0, c0) = cpu_seconds();
    let t = Instant::now();
    let r = f();
    let wall = t.elapsed().as_secs_f64();
    let (s1, c1) = cpu_seconds();
    (r, wall, (s1 - s0) + (c1 - c0))
}

#[test]
#[ignore]
fn bench_fetch_throughput_vs_curl() {
    const SIZE: u64 = 1000 * 1000 * 1000;
    let rounds: usize = std::env::var("EVALCTL_BENCH_ROUNDS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(3);
    let dir = tempfile::tempdir().expect("tempdir");
    // The server sends a pre-generated file with sendfile(2) in 1 MiB writes, so
    // it costs both clients as little CPU as a static-file server would (an
    // in-process generator would take a core of the two away from both).
    let server = Server::start();
    let mut r = Resource::seeded_file(99, SIZE, &dir.path().join("body"));
    r.faults.write_size = Some(1 << 20);
    server.put("/1g", r);
    let (h, _) = evalctl::fetch::hash::hash_file(&dir.path().join("body"), None).expect("hash");
    let want = h.finish_hex();
    let mb = SIZE as f64 / 1e6;
    // The real command: `evalctl fetch --download-only` of a manifest entry with
    // the sha256 (streamed, verified, renamed into place).
    let w = Work::new();
    w.manifest(&single_file_manifest(&[server.url("/1g")], Some(&want)));
    let dest = w.download("blob", "blob.bin");
    let opts = evalctl::fetch::FetchOptions {
        progress: false,
        ..Default::default()
    };
    let rt = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .build()
        .expect("rt");
    let client = evalctl::fetch::http_client(&opts).expect("client");
    println!(
        "load before: {}",
        std::fs::read_to_string("/proc/loadavg")
            .unwrap_or_default()
            .trim()
    );
    let mut ratios = Vec::new();
    for round in 0..rounds {
        let (st, curl, curl_cpu) = measure(|| {
            Command::new("curl")
                .args(["-s", "-o", "/dev/null"])
                .arg(server.url("/1g"))
                .status()
                .expect("curl")
        });
        assert!(st.success());
        let (out, ours, ours_cpu) = measure(|| w.fetch("blob", &["--download-only"]));
        assert!(out.status.success(), "{}", text(&out));
        assert!(
            String::from_utf8_lossy(&out.stdout).contains(&want),
            "{}",
            text(&out)
        );
        assert_eq!(std::fs::metadata(&dest).expect("fetched").len(), SIZE);
        std::fs::remove_file(&dest).expect("remove");
        ratios.push(curl / ours);
        println!(
            "round {round}: curl -o /dev/null {:.0} MB/s ({curl:.2} s, {curl_cpu:.2} CPU s incl. server); \
             evalctl fetch {:.0} MB/s ({ours:.2} s, {ours_cpu:.2} CPU s incl. server); ratio {:.0} %",
            mb / curl,
            mb / ours,
            100.0 * curl / ours
        );
        // What the stock C tools reach for the same work, in the same round:
        // the ceiling any implementation meets on this machine, not a target.
        for (label, script) in [
            (
                "curl | openssl dgst (hash, no file)",
                "curl -s \"$1\" | openssl dgst -sha256",
            ),
            ("curl -o file (file, no hash)", "curl -s -o \"$2\" \"$1\""),
            (
                "curl | tee file | openssl dgst (both)",
                "curl -s \"$1\" | tee \"$2\" | openssl dgst -sha256",
            ),
        ] {
            let tmp = dir.path().join("c-tools");
            let (out, t, cpu) = measure(|| {
                Command::new("sh")
                    .args(["-c", script, "sh"])
                    .arg(server.url("/1g"))
                    .arg(&tmp)
                    .output()
                    .expect("sh")
            });
            assert!(out.status.success(), "{}", text(&out));
            if script.contains("openssl") {
                assert!(String::from_utf8_lossy(&out.stdout).contains(&want));
            }
            let _ = std::fs::remove_file(&tmp);
            println!(
                "round {round}:   {label} {:.0} MB/s ({t:.2} s, {cpu:.2} CPU s incl. server); {:.0} % of curl",
                mb / t,
                100.0 * curl / t
            );
        }
    }
    // Where the CPU goes, one stage at a time (CPU seconds per GB).
    let (n, stream, stream_cpu) = measure(|| {
        rt.block_on(async {
            use futures_util::StreamExt;
            let mut s = client
                .get(server.url("/1g"))
                .send()
                .await
                .expect("get")
                .bytes_stream();
            let (mut n, mut chunks) = (0u64, 0u64);
            while let Some(c) = s.next().await {
                n += c.expect("chunk").len() as u64;
                chunks += 1;
            }
            (n, chunks)
        })
    });
    let buf = bytes::Bytes::from(vec![7u8; 1 << 20]);
    let blocks = SIZE >> 20;
    let (_, ring_t, _) = measure(|| {
        let mut h = evalctl::fetch::hash::Sha256Stream::new();
        for _ in 0..blocks {
            h.update(&buf);
        }
        h.finish_hex()
    });
    // The same over 1 GB of distinct memory: what a hasher on another core than
    // the socket reader sees (the data is no longer in a cache near it).
    let big: Vec<u8> = {
        let mut v = vec![0u8; SIZE as usize];
        http_server::fill(5, 0, &mut v);
        v
    };
    let (_, cold_t, _) = measure(|| {
        let mut h = evalctl::fetch::hash::Sha256Stream::new();
        for c in big.chunks(1 << 20) {
            h.update(c);
        }
        h.finish_hex()
    });
    drop(big);
    let (_, sha2_t, _) = measure(|| {
        let mut h = sha2::Sha256::new();
        for _ in 0..blocks {
            h.update(&buf);
        }
        h.finalize()
    });
    let wpath = dir.path().join("w");
    let (_, write_t, write_cpu) = measure(|| {
        use std::io::Write;
        let mut f = std::fs::File::create(&wpath).expect("create");
        for _ in 0..blocks {
            f.write_all(&buf).expect("write");
        }
    });
    std::fs::remove_file(&wpath).expect("remove");
    let per_gb = |s: f64| s * 1e9 / SIZE as f64;
    println!(
        "stages: reqwest stream alone {:.0} MB/s ({:.2} CPU s/GB incl. server, {} chunks of {:.0} KiB on average); \
         sha256 ring {:.0} MB/s (cache-cold data {:.0} MB/s), sha2 {:.0} MB/s; write to page cache {:.0} MB/s ({:.2} CPU s/GB)",
        mb / stream,
        per_gb(stream_cpu),
        n.1,
        n.0 as f64 / n.1 as f64 / 1024.0,
        mb / ring_t,
        mb / cold_t,
        mb / sha2_t,
        mb / write_t,
        per_gb(write_cpu)
    );
    ratios.sort_by(f64::total_cmp);
    println!(
        "ratio evalctl / curl over {rounds} rounds: {:.0}–{:.0} %; load after: {}",
        100.0 * ratios[0],
        100.0 * ratios[ratios.len() - 1],
        std::fs::read_to_string("/proc/loadavg")
            .unwrap_or_default()
            .trim()
    );
}
