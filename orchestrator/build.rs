//! Rebuild evalctl when the files it embeds change (`evalctl::builtin`), and
//! name the commit it is built from and its features (run.json
//! `provenance.evalctl_commit`, `evalctl --version`).
//!
//! `include_dir!` reads the runners and Dockerfiles at compile time, but on
//! stable Rust it cannot tell Cargo which files it read: without these lines
//! an edited runner would not reach the binary until something else changed.
//!
//! The commit is `git rev-parse HEAD` of the checkout, or
//! `EVALCTL_GIT_COMMIT` (or `EVALCTL_COMMIT`) when set (a packager building
//! from a tarball); a build without git or outside a checkout has none, and
//! still builds (`--version` then says `commit unknown`).

use std::path::Path;
use std::process::Command;

fn git(args: &[&str]) -> Option<String> {
    let out = Command::new("git")
        .args(args)
        .current_dir(std::env::var("CARGO_MANIFEST_DIR").unwrap_or_else(|_| ".".into()))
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
    println!("cargo:rerun-if-env-changed=EVALCTL_GIT_COMMIT");
    println!("cargo:rerun-if-env-changed=EVALCTL_COMMIT");
    let commit = std::env::var("EVALCTL_GIT_COMMIT")
        .ok()
        .or_else(|| std::env::var("EVALCTL_COMMIT").ok())
        .filter(|c| !c.trim().is_empty())
        .or_else(|| {
            let c = git(&["rev-parse", "HEAD"])?;
            // Rebuild when HEAD moves: HEAD itself, the branch it names, and
            // packed-refs (where a branch may live instead). Only existing
            // paths: Cargo reruns every build for a missing one.
            let mut watch = vec![git(&["rev-parse", "--git-path", "HEAD"])];
            if let Some(r) = git(&["symbolic-ref", "-q", "HEAD"]) {
                watch.push(git(&["rev-parse", "--git-path", &r]));
            }
            watch.push(git(&["rev-parse", "--git-path", "packed-refs"]));
            for p in watch.into_iter().flatten() {
                let dir = std::env::var("CARGO_MANIFEST_DIR").unwrap_or_else(|_| ".".into());
                let p = Path::new(&dir).join(p);
                if p.exists() {
                    println!("cargo:rerun-if-changed={}", p.display());
                }
            }
            c.bytes().all(|b| b.is_ascii_hexdigit()).then_some(c)
        });
    match &commit {
        Some(c) => {
            println!("cargo:rustc-env=EVALCTL_GIT_COMMIT={}", c.trim());
            let short: String = c.trim().chars().take(12).collect();
            println!("cargo:rustc-env=EVALCTL_COMMIT={short}");
        }
        None => println!("cargo:rustc-env=EVALCTL_COMMIT=unknown"),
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
