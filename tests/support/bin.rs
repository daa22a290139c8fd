//! The `evalctl` binary under test: how the areas start it and read what it
//! said. Every area drives the same binary cargo built for this test crate, so
//! the path and the common ways of running it live here once.

use std::path::Path;
use std::process::{Child, Command, Output};

/// The binary cargo built for these tests.
pub const BIN: &str = env!("CARGO_BIN_EXE_evalctl");

/// A command for the binary, in the test's own working directory.
pub fn evalctl() -> Command {
    Command::new(BIN)
}

/// A command for the binary, started in `dir`.
pub fn evalctl_in(dir: &Path) -> Command {
    let mut c = evalctl();
    c.current_dir(dir);
    c
}

/// `evalctl ARGS` run to its end.
pub fn run_evalctl(args: &[&str]) -> Output {
    evalctl().args(args).output().expect("start evalctl")
}

/// Whether `c` succeeded, with its stdout and stderr as text.
pub fn outcome(c: &mut Command) -> (bool, String, String) {
    let o = c.output().expect("start evalctl");
    (
        o.status.success(),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// A finished command's status and both streams, for an assertion's message.
pub fn text(o: &Output) -> String {
    format!(
        "status {:?}\nstdout:\n{}\nstderr:\n{}",
        o.status,
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

/// The JSON that a successful `evalctl ARGS` prints; a failure or other
/// output fails the test.
pub fn ok_json(args: &[&str]) -> serde_json::Value {
    let out = run_evalctl(args);
    assert!(
        out.status.success(),
        "evalctl {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap_or_else(|e| {
        panic!(
            "evalctl {args:?}: not JSON ({e}): {}",
            String::from_utf8_lossy(&out.stdout)
        )
    })
}

/// Ctrl-C to an `evalctl` the test started: SIGINT to its process, as a
/// terminal sends it.
pub fn interrupt(child: &Child) {
    nix::sys::signal::kill(
        nix::unistd::Pid::from_raw(child.id() as i32),
        nix::sys::signal::Signal::SIGINT,
    )
    .expect("SIGINT evalctl");
}

/// Poll `f` every 20 ms until it holds; fail naming `what` after `limit`.
pub fn wait_until(what: &str, limit: std::time::Duration, mut f: impl FnMut() -> bool) {
    let t0 = std::time::Instant::now();
    while !f() {
        assert!(t0.elapsed() < limit, "timed out waiting for {what}");
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
}
