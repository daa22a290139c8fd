//! End-to-end tests: image sources as assets — fetched on the host
//! with the datasets' downloader (resumable, locked, mirrored), patched in the
//! build, built on the local base with the shared build-dependency fragment,
//! run by the docker executor and analysed; the mirror's export and use; and
//! the offline failure of the real ORB-SLAM2 image.
//!
//! The upstream is a small C++/CMake project the test writes (it reads the
//! sequence's rgb.txt and writes the ground truth with ±NOISE metres on x,
//! alternating, as poses.txt), packed like a GitHub archive
//! (`toyslam-<commit>/…`, a pax global header with the commit) and served on
//! 127.0.0.1 by tests/support/http_server.rs with connection cuts. Under CI
//! (`CI=true`) a missing engine fails the tests; elsewhere they are skipped.

use crate::support::bin::{evalctl_in, text};
use crate::support::docker::{base_image, docker_ready};
use crate::support::files::write_executable;
use crate::support::http_server;
use crate::support::sequence::write_helix_sequence;
use crate::support::tum_fixture;
use crate::support::{checkout, shared};

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use http_server::{Resource, Server};
use serde_json::Value;

const COMMIT: &str = "5ca1ab1e0ddba11c0ffee0123456789abcdef012";

/// `evalctl ARGS` in `dir` with the cache `cache` and no mirror from the
/// environment, run to its end.
fn run_without_mirror(dir: &Path, cache: &Path, args: &[&str]) -> Output {
    evalctl_in(dir)
        .args(args)
        .env("EVALCTL_CACHE", cache)
        .env_remove("EVALCTL_MIRROR")
        .stdin(Stdio::null())
        .output()
        .expect("run evalctl")
}

fn sha256_hex(b: &[u8]) -> String {
    use sha2::Digest;
    hex::encode(sha2::Sha256::digest(b))
}

/// The toy upstream's main.cpp: `toyslam SEQ OUT`.
const MAIN_CPP: &str = r#"// toyslam: ground truth at every rgb.txt stamp with +-NOISE m on x, alternating.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>
#include <Eigen/Core>
#include <opencv2/core.hpp>

#define NOISE 0.02

struct Pose {
    double t;
    double v[7];
};

static std::vector<Pose> read_tum(const std::string& path) {
    std::vector<Pose> out;
    std::ifstream f(path);
    std::string line;
    while (std::getline(f, line)) {
        if (line.empty() || line[0] == '#') continue;
        std::istringstream s(line);
        Pose p;
        s >> p.t;
        for (double& x : p.v) s >> x;
        if (s) out.push_back(p);
    }
    return out;
}

int main(int argc, char** argv) {
    if (argc < 3) {
        std::fprintf(stderr, "usage: toyslam SEQUENCE_DIR OUTPUT_DIR\n");
        return 2;
    }
    const std::string seq = argv[1], out = argv[2];
    const std::vector<Pose> gt = read_tum(seq + "/groundtruth.txt");
    std::ifstream rgb(seq + "/rgb.txt");
    std::FILE* poses = std::fopen((out + "/poses.txt").c_str(), "w");
    if (!poses) {
        std::perror("poses.txt");
        return 1;
    }
    const cv::Mat unit = cv::Mat::eye(3, 3, CV_64F);  // OpenCV from the cv-dev layer
    const Eigen::Vector3d noise(NOISE * unit.at<double>(0, 0), 0.0, 0.0);
    std::string line;
    size_t n = 0;
    while (std::getline(rgb, line)) {
        if (line.empty() || line[0] == '#') continue;
        const double t = std::stod(line.substr(0, line.find(' ')));
        const Pose* best = nullptr;
        double gap = 1e9;
        for (const Pose& g : gt) {
            if (std::fabs(g.t - t) < gap) {
                gap = std::fabs(g.t - t);
                best = &g;
            }
        }
        if (!best || gap > 0.02) continue;
        const double sign = (n++ % 2 == 0) ? 1.0 : -1.0;
        const Eigen::Vector3d p = Eigen::Vector3d(best->v[0], best->v[1], best->v[2]) + sign * noise;
        std::fprintf(poses, "%.6f %.9f %.9f %.9f %.9f %.9f %.9f %.9f\n", t, p.x(), p.y(), p.z(),
                     best->v[3], best->v[4], best->v[5], best->v[6]);
    }
    std::fclose(poses);
    std::fprintf(stderr, "toyslam: %zu poses\n", n);
    return 0;
}
"#;

const CMAKELISTS: &str = "cmake_minimum_required(VERSION 3.16)\nproject(toyslam CXX)\n\
set(CMAKE_CXX_STANDARD 14)\nset(CMAKE_CXX_FLAGS \"${CMAKE_CXX_FLAGS} $ENV{EVALCTL_MARCH}\")\n\
find_package(Eigen3 REQUIRED NO_MODULE)\nfind_package(OpenCV REQUIRED COMPONENTS core)\n\
add_executable(toyslam main.cpp)\ntarget_link_libraries(toyslam Eigen3::Eigen ${OpenCV_LIBS})\n";

/// The upstream archive as GitHub serves one: `toyslam-<commit>/…` with a
/// pax global header, an executable script, a symlink and an incompressible
/// blob (so the download is long enough to be cut).
fn upstream_archive() -> Vec<u8> {
    let gz = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::default());
    let mut b = tar::Builder::new(gz);
    let top = format!("toyslam-{COMMIT}");
    let mut h = tar::Header::new_ustar();
    let pax = format!("52 comment={COMMIT}\n");
    h.set_entry_type(tar::EntryType::XGlobalHeader);
    h.set_size(pax.len() as u64);
    h.set_mode(0o644);
    b.append_data(&mut h, "pax_global_header", pax.as_bytes())
        .unwrap();
    let mut blob = vec![0u8; 300_000];
    http_server::fill(14, 0, &mut blob);
    let files: Vec<(String, u32, Vec<u8>)> = vec![
        (
            "CMakeLists.txt".into(),
            0o644,
            CMAKELISTS.as_bytes().to_vec(),
        ),
        ("main.cpp".into(), 0o644, MAIN_CPP.as_bytes().to_vec()),
        ("LICENSE.txt".into(), 0o644, b"toy licence\n".to_vec()),
        (
            "tools/check.sh".into(),
            0o755,
            b"#!/bin/sh\necho toyslam sources present\n".to_vec(),
        ),
        ("data/blob.bin".into(), 0o644, blob),
    ];
    for d in ["", "tools/", "data/"] {
        let mut h = tar::Header::new_gnu();
        h.set_entry_type(tar::EntryType::Directory);
        h.set_mode(0o775);
        h.set_size(0);
        b.append_data(&mut h, format!("{top}/{d}"), std::io::empty())
            .unwrap();
    }
    for (p, mode, bytes) in &files {
        let mut h = tar::Header::new_gnu();
        h.set_mode(*mode);
        h.set_size(bytes.len() as u64);
        b.append_data(&mut h, format!("{top}/{p}"), bytes.as_slice())
            .unwrap();
    }
    let mut h = tar::Header::new_gnu();
    h.set_entry_type(tar::EntryType::Symlink);
    h.set_size(0);
    h.set_mode(0o777);
    b.append_link(&mut h, format!("{top}/COPYING"), "LICENSE.txt")
        .unwrap();
    b.into_inner().unwrap().finish().unwrap()
}

/// A unified diff of main.cpp from `from` to `to` (made with diff(1)), with
/// the header the patch convention asks for.
fn patch_of(header: &str, from: &str, to: &str) -> String {
    let d = tempfile::tempdir().unwrap();
    std::fs::write(d.path().join("a"), from).unwrap();
    std::fs::write(d.path().join("b"), to).unwrap();
    let o = Command::new("diff")
        .args([
            "-u",
            "--label",
            "a/main.cpp",
            "--label",
            "b/main.cpp",
            "a",
            "b",
        ])
        .current_dir(d.path())
        .output()
        .expect("diff");
    assert_eq!(o.status.code(), Some(1), "diff found no difference");
    format!("{header}\n\n{}", String::from_utf8_lossy(&o.stdout))
}

/// The test repository: the toyslam algorithm and image (the real fragments),
/// its source served at `url`, one patch, and the sequence data/ds/seq1.
fn repository(url: &str) -> tempfile::TempDir {
    let d = tempfile::tempdir().expect("tempdir");
    let p = d.path();
    for dir in [
        "dockerfiles/fragments",
        "dockerfiles/toyslam/patches/toyslam",
        "runners/toyslam",
        "data/ds/seq1",
    ] {
        std::fs::create_dir_all(p.join(dir)).unwrap();
    }
    for f in ["cv-dev.dockerfile", "apply-patches.dockerfile"] {
        std::fs::copy(
            checkout::repo().join("dockerfiles/fragments").join(f),
            p.join("dockerfiles/fragments").join(f),
        )
        .unwrap();
    }
    std::fs::write(
        p.join("dockerfiles/toyslam/Dockerfile"),
        format!(
            "FROM {}\n# evalctl-include: cv-dev.dockerfile\n# evalctl-include: apply-patches.dockerfile\n\
             RUN /build/src/toyslam/tools/check.sh && test -L /build/src/toyslam/COPYING \\\n \
             && cmake -S /build/src/toyslam -B /build/out -DCMAKE_BUILD_TYPE=Release \\\n \
             && cmake --build /build/out -j2 && install -D /build/out/toyslam /opt/toyslam/bin/toyslam\n\
             COPY runners/toyslam/ /opt/runner/\n",
            base_image()
        ),
    )
    .unwrap();
    let good = patch_of(
        "Make the toy's noise 1 cm (upstream: 2 cm), so the results show that the patch applied.",
        MAIN_CPP,
        &MAIN_CPP.replace("#define NOISE 0.02", "#define NOISE 0.01"),
    );
    std::fs::write(
        p.join("dockerfiles/toyslam/patches/toyslam/0001-noise-1cm.patch"),
        good,
    )
    .unwrap();
    write_executable(
        &p.join("runners/toyslam/run"),
        "#!/bin/sh\n# runner API: run SEQUENCE CALIBRATION OUTPUT PARAMS\nexec /opt/toyslam/bin/toyslam \"$1\" \"$3\"\n",
    );
    std::fs::write(
        p.join("algorithms.yaml"),
        format!(
            "algorithms:\n  toyslam:\n    description: toy upstream built from a source asset\n    \
             sensor: mono\n    executors: [docker]\n    docker: {{ image: toyslam }}\n    alignment: se3\n\
             images:\n  toyslam:\n    sources:\n      - name: toyslam\n        urls: [{url}]\n        \
             commit: {COMMIT}\n        strip: toyslam-{COMMIT}\n        into: src/toyslam\n"
        ),
    )
    .unwrap();
    write_helix_sequence(&p.join("data/ds/seq1"), 40);
    d
}

fn remove_images(label: &str) {
    let o = Command::new("docker")
        .args([
            "images",
            "-q",
            "--filter",
            &format!("label=evalctl.image={label}"),
        ])
        .output()
        .expect("docker images");
    let ids: Vec<String> = String::from_utf8_lossy(&o.stdout)
        .lines()
        .map(str::to_string)
        .filter(|l| !l.is_empty())
        .collect();
    if !ids.is_empty() {
        let mut c = Command::new("docker");
        c.args(["rmi", "-f"]).args(&ids);
        let _ = c.output();
    }
}

/// The one run.json under `results` and the ATE rmse of its analysis.
fn analysed_ate(results: &Path) -> (Value, f64) {
    let mut found = Vec::new();
    let mut stack = vec![results.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).into_iter().flatten().flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else if p.file_name().is_some_and(|n| n == "run.json") {
                found.push(p);
            }
        }
    }
    assert_eq!(found.len(), 1, "one run expected: {found:?}");
    let rec: Value = serde_json::from_str(&std::fs::read_to_string(&found[0]).unwrap()).unwrap();
    let dir = found[0].parent().unwrap();
    let m: Value = serde_json::from_str(
        &std::fs::read_to_string(dir.join("analysis/metrics.json")).expect("metrics.json"),
    )
    .unwrap();
    let ate = m["ate"]["rmse"].as_f64().expect("ate rmse");
    (rec, ate)
}

#[test]
fn sources_are_fetched_locked_patched_built_run_and_served_from_a_mirror() {
    if !docker_ready("image") {
        return;
    }
    remove_images("toyslam");
    let archive = upstream_archive();
    let digest = sha256_hex(&archive);
    let server = Server::start();
    let path = format!("/toy/toyslam/archive/{COMMIT}.tar.gz");
    let mut res = Resource::bytes(archive.clone());
    res.faults.cuts = vec![70_000, 210_000];
    server.put(&path, res);
    let url = server.url(&path);
    let repo = repository(&url);
    let p = repo.path();
    let cache = p.join("cache");
    let file = format!("toyslam-{COMMIT}.tar.gz");

    // 1. Fetched through two cuts (resumed), locked after a safe extraction,
    //    patched, built on the base with the cv-dev layer.
    let o = run_without_mirror(p, &cache, &["images", "build", "--algo", "toyslam"]);
    assert!(o.status.success(), "{}", text(&o));
    assert!(
        String::from_utf8_lossy(&o.stdout).contains("built"),
        "{}",
        text(&o)
    );
    let log = server.log();
    assert!(
        log.iter().any(|s| s.status == 206 && s.start > 0),
        "the cut download was not resumed: {} responses",
        log.len()
    );
    assert_eq!(
        std::fs::read(cache.join("sources").join(&file)).expect("cached archive"),
        archive
    );
    let lock = std::fs::read_to_string(p.join("algorithms.lock")).expect("algorithms.lock");
    assert!(
        lock.contains(&format!("sources/{file}")) && lock.contains(&digest),
        "lock: {lock}"
    );
    let tags = String::from_utf8_lossy(
        &Command::new("docker")
            .args([
                "images",
                "--format",
                "{{.Repository}}:{{.Tag}}",
                "evalctl/toyslam",
            ])
            .output()
            .unwrap()
            .stdout,
    )
    .to_string();
    let tag = tags
        .lines()
        .next()
        .expect("an evalctl/toyslam image")
        .to_string();
    // The same again: nothing fetched, nothing built.
    let served = server.log().len();
    let o = run_without_mirror(p, &cache, &["images", "build", "--algo", "toyslam"]);
    assert!(o.status.success(), "{}", text(&o));
    assert!(
        String::from_utf8_lossy(&o.stdout).contains("up to date"),
        "{}",
        text(&o)
    );
    assert_eq!(server.log().len(), served, "a cached image needs no source");

    // 2. Run by the docker executor and analysed: the patch made the noise 1 cm.
    let run = [
        "run",
        "--algo",
        "toyslam",
        "--dataset",
        "ds",
        "--data-root",
        "data",
    ];
    let mut a = run.to_vec();
    a.extend(["--results", "results"]);
    let o = run_without_mirror(p, &cache, &a);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let (rec, ate) = analysed_ate(&p.join("results"));
    assert_eq!(rec["state"], "analysed", "{rec}");
    assert_eq!(rec["executor"], "docker", "{rec}");
    assert!(
        (ate - 0.01).abs() < 5e-4,
        "ATE {ate} m, expected 0.010 (patched noise)"
    );

    // 3. A patch that does not apply fails the build, naming itself.
    let broken = patch_of(
        "A fix written against another version of main.cpp: must fail the build.",
        &MAIN_CPP.replace("#define NOISE 0.02", "#define NOISE 0.05"),
        &MAIN_CPP.replace("#define NOISE 0.02", "#define NOISE 0.03"),
    );
    let bad = p.join("dockerfiles/toyslam/patches/toyslam/0002-other-version.patch");
    std::fs::write(&bad, broken).unwrap();
    let o = run_without_mirror(p, &cache, &["images", "build", "--algo", "toyslam"]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("0002-other-version.patch") && err.contains("does not apply"),
        "{}",
        text(&o)
    );
    std::fs::remove_file(&bad).unwrap();

    // 4. Export a mirror: every cached asset + SHA256SUMS that sha256sum accepts.
    let mirror = p.join("mirror");
    let o = run_without_mirror(p, &cache, &["mirror", "export", mirror.to_str().unwrap()]);
    assert!(o.status.success(), "{}", text(&o));
    assert_eq!(std::fs::read(mirror.join(&file)).unwrap(), archive);
    let sums = std::fs::read_to_string(mirror.join("SHA256SUMS")).unwrap();
    assert!(sums.contains(&format!("{digest}  {file}\n")), "{sums}");
    let check = Command::new("sha256sum")
        .args(["-c", "SHA256SUMS"])
        .current_dir(&mirror)
        .output()
        .expect("sha256sum");
    assert!(check.status.success(), "{}", text(&check));

    // 5. The server gone, a fresh cache, the image removed: a tampered mirror
    //    copy is refused by the lock; the exported one builds and runs.
    drop(server);
    remove_images("toyslam");
    let cache2 = p.join("cache2");
    let m = mirror.to_str().unwrap();
    let mut tampered = archive.clone();
    tampered[1000] ^= 0xff;
    std::fs::write(mirror.join(&file), &tampered).unwrap();
    let o = run_without_mirror(
        p,
        &cache2,
        &["--mirror", m, "images", "build", "--algo", "toyslam"],
    );
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("does not match") && err.contains(&url) && err.contains(&digest),
        "{}",
        text(&o)
    );
    std::fs::write(mirror.join(&file), &archive).unwrap();
    // A server mirror (EVALCTL_MIRROR=URL) is tried first, under the same checks.
    let bad_mirror = Server::start();
    bad_mirror.put(&format!("/m/{file}"), Resource::bytes(tampered.clone()));
    let o = evalctl_in(p)
        .args(["images", "build", "--algo", "toyslam"])
        .env("EVALCTL_CACHE", &cache2)
        .env("EVALCTL_MIRROR", bad_mirror.url("/m"))
        .stdin(Stdio::null())
        .output()
        .expect("evalctl");
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains(&bad_mirror.url(&format!("/m/{file}"))) && err.contains("sha256 mismatch"),
        "{}",
        text(&o)
    );
    assert_eq!(
        bad_mirror.log().len(),
        1,
        "the server mirror was asked once"
    );
    drop(bad_mirror);
    let mut a = vec!["--mirror", m];
    a.extend(run);
    a.extend(["--results", "results2"]);
    let o = run_without_mirror(p, &cache2, &a);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    let (rec, ate) = analysed_ate(&p.join("results2"));
    assert_eq!(rec["state"], "analysed", "{rec}");
    assert!(
        (ate - 0.01).abs() < 5e-4,
        "ATE {ate} m from the mirror build"
    );
    assert_eq!(
        std::fs::read(cache2.join("sources").join(&file)).unwrap(),
        archive
    );
    assert_eq!(
        std::fs::read_to_string(p.join("algorithms.lock")).unwrap(),
        lock,
        "the mirror copy was checked against the lock, not re-trusted"
    );
    let _ = tag;
    remove_images("toyslam");
}

/// Offline (github.com does not resolve here), the real ORB-SLAM2 entry fails
/// within seconds, naming the source, its URL and the mirror option — from
/// `images build` and from `run` (the docker executor builds the image).
#[test]
fn offline_orb_slam2_fails_in_seconds_naming_the_source_its_urls_and_the_mirror() {
    if !docker_ready("image") {
        return;
    }
    let d = tempfile::tempdir().unwrap();
    let cache = d.path().join("cache");
    let manifest = checkout::repo().join("algorithms.yaml");
    let m = manifest.to_str().unwrap();
    let url = "https://github.com/raulmur/ORB_SLAM2/archive/f2e6f51cdc8d067655d90a78c06261378e07e8f3.tar.gz";
    let check = |o: &Output, code: i32, took: Duration| {
        assert_eq!(o.status.code(), Some(code), "{}", text(o));
        let err = String::from_utf8_lossy(&o.stderr);
        for want in [
            "ORB_SLAM2",
            "ORB_SLAM2-f2e6f51cdc8d067655d90a78c06261378e07e8f3.tar.gz",
            url,
            "--mirror",
            "EVALCTL_MIRROR",
        ] {
            assert!(err.contains(want), "{want:?} missing: {}", text(o));
        }
        assert!(took < Duration::from_secs(30), "took {took:?}: {}", text(o));
    };
    let t = Instant::now();
    let o = run_without_mirror(
        d.path(),
        &cache,
        &[
            "images",
            "build",
            "--algo",
            "orb_slam2_mono",
            "--manifest",
            m,
        ],
    );
    check(&o, 1, t.elapsed());
    let t = Instant::now();
    let o = run_without_mirror(
        d.path(),
        &cache,
        &[
            "run",
            "--algo",
            "orb_slam2",
            "--dataset",
            "tum",
            "--manifest",
            m,
            "--data-root",
            "data",
            "--results",
            "results",
        ],
    );
    check(&o, 2, t.elapsed());
    assert!(!cache
        .join("sources/ORB_SLAM2-f2e6f51cdc8d067655d90a78c06261378e07e8f3.tar.gz")
        .exists());
}

/// The mirror serves every kind of asset, not only image sources: a dataset
/// archive (`fetch --download-only`) and the ORB vocabulary (`vocab fetch`)
/// come from `--mirror DIR` when their URLs are dead, verified as usual (a
/// wrong copy is refused), and `mirror export` collects both back.
#[test]
fn dataset_archives_and_the_vocabulary_come_from_the_mirror_too() {
    let d = tempfile::tempdir().unwrap();
    let p = d.path();
    let cache = p.join("cache");
    let mirror = p.join("mirror");
    std::fs::create_dir_all(&mirror).unwrap();
    // Port 9 (discard) on loopback: refused at once, like an unreachable host.
    let dead = "http://127.0.0.1:9/files";
    let mut blob = vec![0u8; 100_000];
    http_server::fill(77, 0, &mut blob);
    let blob_sha = sha256_hex(&blob);
    std::fs::write(mirror.join("blob.bin"), &blob).unwrap();
    std::fs::write(
        p.join("datasets.yaml"),
        format!(
            "datasets:\n  blob:\n    kind: tum\n    sequences:\n      - name: s\n        \
             file_name: blob.bin\n        urls: [\"{dead}/blob.bin\"]\n        sha256: {blob_sha}\n"
        ),
    )
    .unwrap();
    let m = mirror.to_str().unwrap();
    let fetch = ["fetch", "--dataset", "blob", "--download-only"];
    let o = run_without_mirror(p, &cache, &fetch);
    assert_ne!(o.status.code(), Some(0), "{}", text(&o));
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("--mirror"),
        "{}",
        text(&o)
    );
    let mut a = vec!["--mirror", m];
    a.extend(fetch);
    let o = run_without_mirror(p, &cache, &a);
    assert!(o.status.success(), "{}", text(&o));
    assert_eq!(
        std::fs::read(p.join("data/blob/.downloads/blob.bin")).unwrap(),
        blob
    );

    // The vocabulary: a small DBoW2 tree (k=3, L=2) packed as ORBvoc.txt.tar.gz.
    let node = |parent: usize, leaf: bool, w: f64| {
        format!("{parent} {} {} {w}", leaf as u8, vec!["7"; 32].join(" "))
    };
    let voc = [
        "3 2  0 0".to_string(),
        node(0, false, 0.0),
        node(0, false, 0.0),
        node(1, true, 0.5),
        node(1, true, 0.2),
        node(2, true, 1.0),
    ]
    .join("\n");
    let gz = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::default());
    let mut b = tar::Builder::new(gz);
    let mut h = tar::Header::new_gnu();
    h.set_mode(0o644);
    h.set_size(voc.len() as u64);
    b.append_data(&mut h, "ORBvoc.txt", voc.as_bytes()).unwrap();
    let voc_tgz = b.into_inner().unwrap().finish().unwrap();
    std::fs::write(
        p.join("algorithms.yaml"),
        format!(
            "algorithms:\n  orb_slam3_mono:\n    description: vocabulary holder\n    sensor: mono\n    \
             executors: [local]\n    local: {{command: [runners/orb/run]}}\n    assets:\n      vocabulary:\n        \
             kind: orb_vocabulary\n        urls: [\"{dead}/ORBvoc.txt.tar.gz\"]\n        \
             member: ORBvoc.txt\n        expect: {{k: 3, levels: 2}}\n"
        ),
    )
    .unwrap();
    // The runner folder with its pinned environment (never installed here:
    // fetching needs none).
    std::fs::create_dir_all(p.join("runners/orb")).unwrap();
    std::fs::write(p.join("runners/orb/requirements.txt"), "numpy\n").unwrap();
    std::fs::write(p.join("runners/orb/run"), "#!/bin/sh\n").unwrap();
    // A wrong copy first: trust on first use still needs a vocabulary inside.
    std::fs::write(
        mirror.join("ORBvoc.txt.tar.gz"),
        b"<html>captive portal</html>",
    )
    .unwrap();
    let out = cache.join("vocab/ORBvoc.txt");
    let vf = ["vocab", "fetch"];
    let mut a = vec!["--mirror", m];
    a.extend(vf);
    let o = run_without_mirror(p, &cache, &a);
    assert_ne!(o.status.code(), Some(0), "{}", text(&o));
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("ORBvoc.txt"),
        "{}",
        text(&o)
    );
    assert!(!out.exists());
    assert!(
        !p.join("algorithms.lock").exists()
            || !std::fs::read_to_string(p.join("algorithms.lock"))
                .unwrap()
                .contains("ORBvoc"),
        "a refused download must not be trusted"
    );
    std::fs::write(mirror.join("ORBvoc.txt.tar.gz"), &voc_tgz).unwrap();
    let o = run_without_mirror(p, &cache, &a);
    assert!(o.status.success(), "{}", text(&o));
    assert_eq!(std::fs::read_to_string(&out).unwrap(), voc);
    let lock = std::fs::read_to_string(p.join("algorithms.lock")).unwrap();
    assert!(
        lock.contains("assets/ORBvoc.txt.tar.gz") && lock.contains(&sha256_hex(&voc_tgz)),
        "{lock}"
    );

    // Export collects both from the caches.
    let again = p.join("again");
    let o = run_without_mirror(p, &cache, &["mirror", "export", again.to_str().unwrap()]);
    assert!(o.status.success(), "{}", text(&o));
    let sums = std::fs::read_to_string(again.join("SHA256SUMS")).unwrap();
    let voc_sha = sha256_hex(&voc_tgz);
    assert_eq!(
        sums,
        format!("{voc_sha}  ORBvoc.txt.tar.gz\n{blob_sha}  blob.bin\n")
    );
}

/// An image whose `patches/` holds only a `.keep` (no patch) builds: the
/// build context always carries a `patches/` folder for the apply-patches
/// fragment's `COPY patches/` (without the dot file the folder would be left
/// out, and the build fail at once: "stat patches/: file does not exist").
#[test]
fn an_image_without_patches_builds_with_the_apply_patches_fragment() {
    if !docker_ready("image") {
        return;
    }
    let d = tempfile::tempdir().unwrap();
    let p = d.path();
    std::fs::create_dir_all(p.join("dockerfiles/nopatch/patches")).unwrap();
    std::fs::create_dir_all(p.join("dockerfiles/nopatch/src/up")).unwrap();
    std::fs::create_dir_all(p.join("dockerfiles/fragments")).unwrap();
    std::fs::write(p.join("dockerfiles/nopatch/patches/.keep"), "").unwrap();
    std::fs::copy(
        checkout::repo().join("dockerfiles/fragments/apply-patches.dockerfile"),
        p.join("dockerfiles/fragments/apply-patches.dockerfile"),
    )
    .unwrap();
    // A source tree in the context (what `images:` sources put under src/), no patch for it.
    std::fs::write(p.join("dockerfiles/nopatch/src/up/README"), "upstream\n").unwrap();
    std::fs::write(
        p.join("dockerfiles/nopatch/Dockerfile"),
        format!(
            "FROM {}\n# evalctl-include: apply-patches.dockerfile\n\
             RUN test -f /build/src/up/README && test -d /build/patches \\\n \
             && [ -z \"$(ls -A /build/patches)\" ]\n",
            base_image()
        ),
    )
    .unwrap();
    remove_images("nopatch");
    let cache = p.join("cache");
    let o = run_without_mirror(p, &cache, &["images", "build", "--algo", "nopatch"]);
    assert!(o.status.success(), "{}", text(&o));
    assert!(
        String::from_utf8_lossy(&o.stdout).contains("built"),
        "{}",
        text(&o)
    );
    // Off a terminal every Dockerfile step is one line on stderr.
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.lines()
            .any(|l| l.contains("nopatch: Step 2/") && l.contains("COPY src/")),
        "{}",
        text(&o)
    );
    remove_images("nopatch");
}

/// Every run.json below `results` with its run folder.
fn run_records(results: &Path) -> Vec<(PathBuf, Value)> {
    let mut found = Vec::new();
    let mut stack = vec![results.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).into_iter().flatten().flatten() {
            let p = e.path();
            let ft = e.file_type().unwrap();
            if ft.is_dir() {
                stack.push(p);
            } else if p.file_name().is_some_and(|n| n == "run.json") {
                let rec: Value =
                    serde_json::from_str(&std::fs::read_to_string(&p).unwrap()).unwrap();
                found.push((p.parent().unwrap().to_path_buf(), rec));
            }
        }
    }
    found.sort_by(|a, b| a.0.cmp(&b.0));
    found
}

/// Symlinks anywhere below `dir` (a results tree must copy with `cp -r`).
fn symlinks_below(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).into_iter().flatten().flatten() {
            let ft = e.file_type().unwrap();
            if ft.is_symlink() {
                out.push(e.path());
            } else if ft.is_dir() {
                stack.push(e.path());
            }
        }
    }
    out
}

/// A run's `extra/frame_times.txt` (docs/runner-api.md): the seconds of every frame line and
/// whether the `# paced:` line (exactly one) says yes. Every stamp is one of `rgb`'s, in
/// increasing order (frames are fed in rgb.txt order), every time finite and ≥ 0.
fn frame_times(path: &Path, rgb: &Path) -> (Vec<f64>, bool) {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let stamps: Vec<f64> = std::fs::read_to_string(rgb)
        .unwrap()
        .lines()
        .filter(|l| !l.trim().is_empty() && !l.starts_with('#'))
        .map(|l| l.split_whitespace().next().unwrap().parse().unwrap())
        .collect();
    let paced: Vec<&str> = text.lines().filter(|l| l.starts_with("# paced:")).collect();
    assert!(
        paced == ["# paced: yes"] || paced == ["# paced: no"],
        "{}: {paced:?}",
        path.display()
    );
    let mut last = f64::NEG_INFINITY;
    let mut secs = Vec::new();
    for l in text
        .lines()
        .filter(|l| !l.trim().is_empty() && !l.starts_with('#'))
    {
        let f: Vec<f64> = l
            .split_whitespace()
            .map(|x| {
                x.parse()
                    .unwrap_or_else(|e| panic!("{}: {l:?}: {e}", path.display()))
            })
            .collect();
        assert_eq!(f.len(), 2, "{}: {l:?}", path.display());
        assert!(
            stamps.contains(&f[0]) && f[0] > last,
            "{}: {l:?}",
            path.display()
        );
        assert!(f[1].is_finite() && f[1] >= 0.0, "{}: {l:?}", path.display());
        last = f[0];
        secs.push(f[1]);
    }
    (secs, paced[0] == "# paced: yes")
}

/// (median, p95, max) of frame times; p95 by nearest rank (the ⌈0.95 n⌉-th smallest).
fn latency(times: &[f64]) -> (f64, f64, f64) {
    let mut s = times.to_vec();
    s.sort_by(f64::total_cmp);
    let n = s.len();
    let median = if n % 2 == 1 {
        s[n / 2]
    } else {
        (s[n / 2 - 1] + s[n / 2]) / 2.0
    };
    let p95 = s[(0.95 * n as f64).ceil() as usize - 1];
    (median, p95, s[n - 1])
}

/// The seed's source images and DSO, built for real from the pinned upstream archives
/// (`../shared/sources`, used as the mirror folder, with a copy of the
/// manifest in a temporary folder so no digest of those repacks reaches the
/// repository's algorithms.lock), then run by the docker executor on the real
/// first 150 frames of TUM fr1/xyz (packed as the dataset's `.tgz` and fetched
/// from the same mirror folder), 3 trials each, analysed.
///
/// Bounds, from runs on these 150 frames (docs/benchmarks.md, "Docker images: builds and
/// results on fr1/xyz"; the figures in parentheses): ORB-SLAM2
/// RGB-D ≥ 90 % tracked and ATE ≤ 2 cm (96 %, 10.1–10.2 mm); LSD-SLAM
/// ≥ 95 % and ≤ 3 cm (100 %, 12.6–13.7 mm); SVO ≥ 50 % and ≤ 4 cm (70 %,
/// 17.9 mm); DSO ≥ 90 % and ≤ 2 cm (96 %, 8.9–10.1 mm; frames 1–6 feed its
/// initialiser). Monocular ORB-SLAM2 does not initialise within 150 frames on an idle
/// machine: each trial ends `analysed` with nothing tracked and the runner's reason "not
/// initialised" in run.json — a result, not a crash (with the cores shared it may
/// initialise late; the run still ends `analysed`). Every run leaves the algorithm's own
/// per-frame times (`extra/frame_times.txt`); their median and p95 per algorithm are printed.
#[test]
fn seed_images_build_from_the_pinned_sources_and_track_real_frames() {
    if !docker_ready("image") {
        return;
    }
    let repo = checkout::repo().canonicalize().unwrap();
    let sources = shared::sources();
    let fixture = tum_fixture::first150();
    let d = tempfile::tempdir().unwrap();
    let p = d.path();
    for f in ["algorithms.yaml", "datasets.yaml"] {
        std::fs::copy(repo.join(f), p.join(f)).unwrap();
    }
    for dir in ["dockerfiles", "runners"] {
        std::os::unix::fs::symlink(repo.join(dir), p.join(dir)).unwrap();
    }
    let mirror = p.join("mirror");
    std::fs::create_dir_all(&mirror).unwrap();
    let mut archives = 0;
    for e in std::fs::read_dir(&sources)
        .unwrap_or_else(|e| panic!("{}: {e} (the pinned sources)", sources.display()))
    {
        let e = e.unwrap();
        let name = e.file_name().to_string_lossy().into_owned();
        if name.ends_with(".tar.gz") {
            std::fs::copy(e.path(), mirror.join(&name)).unwrap();
            archives += 1;
        }
    }
    assert!(
        archives >= 7,
        "{archives} archives in {}",
        sources.display()
    );
    let (tgz, _) = tum_fixture::pack_tum_tgz(&fixture, "rgbd_dataset_freiburg1_xyz");
    std::fs::write(mirror.join("rgbd_dataset_freiburg1_xyz.tgz"), tgz).unwrap();
    let m = mirror.to_str().unwrap();
    let manifest = p.join("algorithms.yaml");
    let manifest = manifest.to_str().unwrap();
    let seed = ["orb_slam2", "lsd_slam", "svo", "dso"];

    // The default cache (like tests/realdata.rs): the ORB vocabulary and the
    // Python environment it may be trained in are shared with the other real-data tests.
    let run = |args: &[&str]| {
        let t0 = Instant::now();
        let o = evalctl_in(p)
            .args(args)
            .env_remove("EVALCTL_MIRROR")
            .stdin(Stdio::null())
            .output()
            .expect("run evalctl");
        eprintln!(
            "evalctl {} — {:.0} s\n{}",
            args.join(" "),
            t0.elapsed().as_secs_f64(),
            String::from_utf8_lossy(&o.stderr)
        );
        o
    };
    let mut build = vec!["--mirror", m, "images", "build", "--manifest", manifest];
    for a in seed {
        build.extend(["--algo", a]);
    }
    let o = run(&build);
    assert!(o.status.success(), "{}", text(&o));
    // The repository's lock holds no digest of the repacks (the copy's lock does).
    let repo_lock = std::fs::read_to_string(repo.join("algorithms.lock")).unwrap_or_default();
    for e in std::fs::read_dir(&sources).unwrap() {
        let e = e.unwrap();
        if e.file_name().to_string_lossy().ends_with(".tar.gz") {
            let digest = sha256_hex(&std::fs::read(e.path()).unwrap());
            assert!(
                !repo_lock.contains(&digest),
                "the committed algorithms.lock holds the repack digest of {:?}",
                e.file_name()
            );
        }
    }

    let results = p.join("results");
    let o = run(&[
        "--mirror",
        m,
        "run",
        "--algo",
        &seed.join(","),
        "--dataset",
        "tum",
        "--sequence",
        "rgbd_dataset_freiburg1_xyz",
        "--trials",
        "3",
        "--manifest",
        manifest,
        "--data-root",
        p.join("data").to_str().unwrap(),
        "--results",
        results.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o));
    // Off a terminal: one line when each run starts and one when it ends.
    let err = String::from_utf8_lossy(&o.stderr);
    let started = err
        .lines()
        .filter(|l| l.starts_with("run ") && l.contains(" started: "))
        .count();
    let ended = err
        .lines()
        .filter(|l| l.starts_with("run ") && l.contains(" ended: "))
        .count();
    assert_eq!((started, ended), (15, 15), "{}", text(&o));

    let recs = run_records(&results);
    assert_eq!(recs.len(), 15, "5 algorithms × 3 trials");
    let mut seen = std::collections::BTreeMap::<String, usize>::new();
    let mut latencies = std::collections::BTreeMap::<String, (Vec<f64>, bool)>::new();
    for (dir, rec) in &recs {
        let algo = rec["spec"]["algorithm"].as_str().unwrap().to_string();
        assert_eq!(rec["state"], "analysed", "{algo}: {rec}");
        // Per-frame latency from the algorithm's own timing: one line per frame it processed,
        // at least every tracked one (monocular ORB-SLAM2 processed all 150 without
        // initialising), stamps of rgb.txt in feed order, plausible seconds.
        let rgb = Path::new(rec["spec"]["sequence_dir"].as_str().unwrap()).join("rgb.txt");
        let (times, paced) = frame_times(&dir.join("extra/frame_times.txt"), &rgb);
        let tracked = rec["tracking"]["tracked_frames"]
            .as_u64()
            .unwrap_or_else(|| panic!("{algo}: {rec}"));
        if algo == "orb_slam2_mono" {
            assert_eq!(
                times.len(),
                150,
                "{algo}: every frame is processed and timed"
            );
        }
        assert!(
            times.len() as u64 >= tracked && !times.is_empty(),
            "{algo}: {} frame times, {tracked} frames tracked",
            times.len()
        );
        let pace_expected = algo.starts_with("orb_slam2");
        assert_eq!(
            paced, pace_expected,
            "{algo}: the examples pace, the others do not"
        );
        let (median, p95, max) = latency(&times);
        eprintln!(
            "{algo} trial {}: {} frame times, median {:.1} ms, p95 {:.1} ms, max {:.1} ms",
            rec["spec"]["trial"],
            times.len(),
            1000.0 * median,
            1000.0 * p95,
            1000.0 * max
        );
        assert!(median > 0.0 && median < 1.0, "{algo}: median {median} s");
        // evalctl read the same file into run.json, beside the run's cost and
        // the image it ran (docs/runner-api.md "Cost and provenance").
        let res = &rec["resources"];
        let lat = &res["latency"];
        assert_eq!(
            lat["frames"].as_u64(),
            Some(times.len() as u64),
            "{algo}: {res}"
        );
        for (k, v) in [("median_s", median), ("p95_s", p95), ("max_s", max)] {
            let got = lat[k].as_f64().unwrap_or_else(|| panic!("{algo}: {res}"));
            assert!(
                (got - v).abs() <= 1e-9 * v.max(1.0),
                "{algo}: {k} {got} vs {v}"
            );
        }
        assert_eq!(res["paced"].as_bool(), Some(paced), "{algo}: {res}");
        assert!(
            res["cpu_s"].as_f64().is_some_and(|c| c > 0.0),
            "{algo}: {res}"
        );
        assert!(
            res["peak_memory_bytes"]
                .as_u64()
                .is_some_and(|b| b > 1 << 20),
            "{algo}: {res}"
        );
        assert!(
            rec["provenance"]["image"]["id"]
                .as_str()
                .is_some_and(|i| i.starts_with("sha256:")),
            "{algo}: {}",
            rec["provenance"]
        );
        let e = latencies
            .entry(algo.clone())
            .or_insert_with(|| (Vec::new(), paced));
        e.0.extend(&times);
        let m: Value = serde_json::from_str(
            &std::fs::read_to_string(dir.join("analysis/metrics.json")).unwrap(),
        )
        .unwrap();
        let m1 = m["m1"].as_f64().unwrap();
        let ate = m["ate"]["rmse"].as_f64();
        eprintln!(
            "{algo} trial {}: tracked {:.1} %, ATE rmse {}, tracking {}",
            rec["spec"]["trial"],
            100.0 * m1,
            ate.map_or("none".into(), |a| format!("{:.1} mm", 1000.0 * a)),
            rec["tracking"]
        );
        let (min_tracked, max_ate) = match algo.as_str() {
            "orb_slam2_mono" => {
                // Its first initialisation on these frames always fails (89 map points,
                // fewer than the 100 it requires) and resets. Whether a later attempt
                // succeeds differs from run to run with the same input, on an idle machine
                // too: seen not initialised in 3 of 4 trials, and initialised at frame 91 in
                // the fourth (59 of 150 frames tracked, 16 mm). Either way the run ends
                // analysed with exit 0, never a crash, and with nothing tracked the runner
                // says why.
                assert_eq!(rec["tracking"]["frames"], 150, "{rec}");
                assert_eq!(rec["exit"]["code"], 0, "{rec}");
                if m1 == 0.0 {
                    assert!(ate.is_none(), "{algo}: {m}");
                    assert_eq!(rec["tracking"]["reason"], "not initialised", "{rec}");
                    assert_eq!(rec["tracking"]["initialised"], false, "{rec}");
                } else {
                    assert_eq!(rec["tracking"]["initialised"], true, "{rec}");
                    let first = rec["tracking"]["first_tracked_frame"].as_u64().unwrap();
                    assert!(first >= 60, "{algo}: initialised early: {rec}");
                    assert!(m1 < 0.9, "{algo}: {m}");
                    let ate = ate.unwrap_or_else(|| panic!("{algo}: tracked but no ATE: {m}"));
                    assert!(ate <= 0.03, "{algo}: ATE rmse {ate} m, want ≤ 0.03 m");
                }
                *seen.entry(algo).or_default() += 1;
                continue;
            }
            "orb_slam2_rgbd" => (0.90, 0.02),
            "lsd_slam" => (0.95, 0.03),
            "svo" => (0.50, 0.04),
            "dso" => (0.90, 0.02),
            other => panic!("unexpected algorithm {other}"),
        };
        let ate = ate.unwrap_or_else(|| panic!("{algo}: no ATE: {m}"));
        assert!(
            m1 >= min_tracked,
            "{algo}: tracked {m1}, want ≥ {min_tracked}"
        );
        assert!(
            ate <= max_ate,
            "{algo}: ATE rmse {ate} m, want ≤ {max_ate} m"
        );
        assert!(
            rec["tracking"]["frames"].as_u64().is_some(),
            "{algo}: {rec}"
        );
        *seen.entry(algo).or_default() += 1;
    }
    assert_eq!(
        seen.values().copied().collect::<Vec<_>>(),
        vec![3, 3, 3, 3, 3],
        "{seen:?}"
    );
    for (algo, (times, paced)) in &latencies {
        let (median, p95, max) = latency(times);
        eprintln!(
            "latency {algo} (3 trials, {} frames, paced {}): median {:.1} ms, p95 {:.1} ms, max {:.1} ms",
            times.len(),
            if *paced { "yes" } else { "no" },
            1000.0 * median,
            1000.0 * p95,
            1000.0 * max
        );
    }
    // Nothing in the results points into a container (no dangling links).
    let links = symlinks_below(&results);
    assert!(links.is_empty(), "{links:?}");
}
