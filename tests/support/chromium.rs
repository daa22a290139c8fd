//! Headless Chromium for the tests that look at a rendered page: where it is,
//! and one bounded run of it with a fresh profile and no background networking.
//! A run page's 3D view needs WebGL, which headless Chromium without a GPU only
//! offers through SwiftShader; the report's pages draw without it.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Chromium from `$CHROMIUM` or the usual install paths; `None` (skip) outside
/// CI when it is not installed, a failure under CI.
pub fn find_or_skip() -> Option<PathBuf> {
    let found = std::env::var_os("CHROMIUM").map(PathBuf::from).or_else(|| {
        ["/usr/bin/chromium", "/usr/bin/chromium-browser"]
            .iter()
            .map(PathBuf::from)
            .find(|p| p.is_file())
    });
    if found.is_none() {
        assert!(
            std::env::var("CI").is_err(),
            "chromium is missing under CI (.ci/setup.d/40-chromium.sh installs it)"
        );
        eprintln!("skipping: no chromium (apt-get install chromium)");
    }
    found
}

/// Headless Chromium on `args`; killed after 90 s.
pub fn run(bin: &Path, args: &[&str], tmp: &Path) -> Output {
    run_with(bin, &[], args, tmp)
}

/// [`run`] with software WebGL (SwiftShader), for pages that draw with WebGL.
pub fn run_with_software_webgl(bin: &Path, args: &[&str], tmp: &Path) -> Output {
    run_with(
        bin,
        &["--use-angle=swiftshader", "--enable-unsafe-swiftshader"],
        args,
        tmp,
    )
}

fn run_with(bin: &Path, gl: &[&str], args: &[&str], tmp: &Path) -> Output {
    let profile = tempfile::tempdir_in(tmp).expect("profile dir");
    let mut cmd = Command::new(bin);
    cmd.args(["--headless", "--no-sandbox", "--disable-gpu"])
        .args(gl)
        .args([
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--hide-scrollbars",
        ])
        .arg(format!("--user-data-dir={}", profile.path().display()))
        .args(args)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped());
    let child = cmd.spawn().expect("start chromium");
    let pid = child.id();
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let _ = tx.send(child.wait_with_output());
    });
    match rx.recv_timeout(std::time::Duration::from_secs(90)) {
        Ok(out) => {
            let out = out.expect("chromium output");
            assert!(
                out.status.success(),
                "chromium failed: {}",
                String::from_utf8_lossy(&out.stderr)
            );
            out
        }
        Err(_) => {
            // Our own child only, by pid.
            let _ = Command::new("kill").args(["-9", &pid.to_string()]).status();
            panic!("chromium did not finish within 90 s");
        }
    }
}
