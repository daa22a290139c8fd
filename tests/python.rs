//! posetools for Python (posetools-py/, docs/python.md): the wheel is built by
//! maturin from this checkout, installed into a folder of its own, and its
//! pytest suite (posetools-py/tests) is run by the test venv's Python — evo
//! 1.38.1 in the same process on the same inputs (equal to 1e-9), the numbers
//! of this build's `evalctl` for the metrics evo lacks, errors and warnings.
//!
//! The venv is the one of the bag tests (tests/support/bags-requirements.txt:
//! evo, rosbags, pytest, maturin, pinned; made by .ci/setup.d/60-bags.sh and
//! found through EVALCTL_BAGS_VENV). The wheel is a `dev`-profile build in the
//! workspace's target folder, so it reuses the dependencies the workspace's
//! build compiled (posetools-py/Cargo.toml pins their features): what it
//! compiles is PyO3, rust-numpy and the bindings.

use crate::support::bin::BIN;
use crate::support::venv::venv;
use crate::support::{checkout, shared};

use std::path::{Path, PathBuf};
use std::process::Command;

fn tail(bytes: &[u8], lines: usize) -> String {
    let s = String::from_utf8_lossy(bytes);
    let v: Vec<&str> = s.lines().collect();
    v[v.len().saturating_sub(lines)..].join("\n")
}

#[test]
fn the_wheel_builds_from_the_checkout_and_passes_its_evo_parity_tests() {
    let Some(venv) = venv(&["maturin", "pytest"]) else {
        return;
    };
    let root = checkout::repo();
    let tmp = Path::new(env!("CARGO_TARGET_TMPDIR")).join("python-wheel");
    let _ = std::fs::remove_dir_all(&tmp);
    let wheels = tmp.join("wheels");

    let out = Command::new(venv.join("bin/maturin"))
        .arg("build")
        .args(["--profile", "dev", "--manifest-path"])
        .arg(root.join("posetools-py/Cargo.toml"))
        .arg("--out")
        .arg(&wheels)
        .arg("--interpreter")
        .arg(venv.join("bin/python"))
        .output()
        .expect("run maturin");
    assert!(
        out.status.success(),
        "maturin build failed:\n{}\n{}",
        tail(&out.stdout, 20),
        tail(&out.stderr, 60)
    );
    let built: Vec<PathBuf> = std::fs::read_dir(&wheels)
        .expect("the wheel folder")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == "whl"))
        .collect();
    assert_eq!(built.len(), 1, "one wheel: {built:?}");
    let wheel = &built[0];
    let name = wheel.file_name().unwrap().to_string_lossy().to_string();
    // One wheel for every CPython ≥ 3.9 on any manylinux glibc at least the build's.
    assert!(name.starts_with("posetools-"), "{name}");
    assert!(name.contains("-cp39-abi3-"), "{name}");
    assert!(name.contains("manylinux"), "{name}");

    let list = Command::new(venv.join("bin/python"))
        .args([
            "-c",
            "import sys, zipfile; print('\\n'.join(zipfile.ZipFile(sys.argv[1]).namelist()))",
        ])
        .arg(wheel)
        .output()
        .expect("list the wheel");
    let files = String::from_utf8_lossy(&list.stdout).to_string();
    for want in [
        "posetools/__init__.py",
        "posetools/__init__.pyi",
        "posetools/py.typed",
    ] {
        assert!(files.lines().any(|l| l == want), "{want} not in {files}");
    }
    assert!(
        files
            .lines()
            .any(|l| l.starts_with("posetools/_posetools") && l.ends_with(".abi3.so")),
        "no abi3 extension module in {files}"
    );

    // Installed into a folder of its own: the shared venv stays as the setup made it.
    let site = tmp.join("site");
    let out = Command::new(venv.join("bin/python"))
        .args([
            "-m",
            "pip",
            "install",
            "-q",
            "--no-deps",
            "--no-index",
            "--disable-pip-version-check",
            "--target",
        ])
        .arg(&site)
        .arg(wheel)
        .output()
        .expect("run pip");
    assert!(
        out.status.success(),
        "pip install: {}",
        tail(&out.stderr, 20)
    );

    let out = Command::new(venv.join("bin/python"))
        .args(["-m", "pytest", "-q", "-p", "no:cacheprovider"])
        .arg(root.join("posetools-py/tests"))
        .env("PYTHONPATH", &site)
        .env("PYTHONDONTWRITEBYTECODE", "1")
        .env("EVALCTL_BIN", BIN)
        .env("POSETOOLS_TEST_DATA", shared::data())
        .current_dir(&tmp)
        .output()
        .expect("run pytest");
    let report = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "pytest failed:\n{report}\n{}",
        tail(&out.stderr, 40)
    );
    // Every test ran: none skipped for a missing fixture, venv package or binary.
    let summary = report.lines().last().unwrap_or_default();
    assert!(summary.contains(" passed"), "{summary}");
    assert!(!summary.contains("skipped"), "{summary}");
    eprintln!("{summary}");
}
