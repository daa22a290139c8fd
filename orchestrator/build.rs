//! Build-time facts evalctl prints or embeds.
//!
//! - Rebuild evalctl when the files it embeds change (`evalctl::builtin`):
//!   `include_dir!` reads the runners and Dockerfiles at compile time, but on
//!   stable Rust it cannot tell Cargo which files it read; without these lines
//!   an edited runner would not reach the binary until something else changed.
//! - `EVALCTL_COMMIT` and `EVALCTL_FEATURES` for `evalctl --version`: the
//!   commit of the source tree (git, when it is a checkout; else the
//!   `EVALCTL_COMMIT` of the build's environment, else "unknown") and the
//!   enabled cargo features.

use std::path::Path;
use std::process::Command;

fn git(args: &[&str]) -> Option<String> {
    let out = Command::new("git")
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .ok()?;
    if !out.status.success() {
        return None;
    }
    let s = String::from_utf8(out.stdout).ok()?.trim().to_string();
    (!s.is_empty()).then_some(s)
}

fn main() {
    for path in [
        "../algorithms.yaml",
        "../datasets.yaml",
        "../runners",
        "../dockerfiles",
    ] {
        println!("cargo:rerun-if-changed={path}");
    }

    println!("cargo:rerun-if-env-changed=EVALCTL_COMMIT");
    let commit = std::env::var("EVALCTL_COMMIT")
        .ok()
        .filter(|c| !c.is_empty())
        .or_else(|| git(&["rev-parse", "--short=12", "HEAD"]))
        .unwrap_or_else(|| "unknown".into());
    println!("cargo:rustc-env=EVALCTL_COMMIT={commit}");
    // A new commit re-runs this script: HEAD, the branch it names, packed refs.
    if let Some(git_dir) = git(&["rev-parse", "--absolute-git-dir"]) {
        let common = git(&["rev-parse", "--path-format=absolute", "--git-common-dir"])
            .unwrap_or_else(|| git_dir.clone());
        let mut watch = vec![Path::new(&git_dir).join("HEAD")];
        if let Some(r) = git(&["symbolic-ref", "-q", "HEAD"]) {
            watch.push(Path::new(&common).join(r));
        }
        watch.push(Path::new(&common).join("packed-refs"));
        for p in watch.iter().filter(|p| p.exists()) {
            println!("cargo:rerun-if-changed={}", p.display());
        }
    }

    let features: Vec<&str> = [
        ("docker", "CARGO_FEATURE_DOCKER"),
        ("recordings", "CARGO_FEATURE_RECORDINGS"),
    ]
    .into_iter()
    .filter(|(_, var)| std::env::var_os(var).is_some())
    .map(|(name, _)| name)
    .collect();
    let features = if features.is_empty() {
        "none".to_string()
    } else {
        features.join(", ")
    };
    println!("cargo:rustc-env=EVALCTL_FEATURES={features}");
}
