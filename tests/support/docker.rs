//! The Docker engine the docker and image areas build and run on: the local
//! base image their test images start FROM, and whether the engine is there.

use std::process::Command;

/// The base image (`$EVALCTL_BASE_IMAGE`, else `evalctl/base:bookworm`).
pub fn base_image() -> String {
    std::env::var("EVALCTL_BASE_IMAGE").unwrap_or_else(|_| "evalctl/base:bookworm".into())
}

/// Is the engine there, with the base image? Under CI its absence is a
/// failure of the `area`'s tests; elsewhere they are skipped with a message.
pub fn docker_ready(area: &str) -> bool {
    let ok = |args: &[&str]| {
        Command::new("docker")
            .args(args)
            .output()
            .map(|o| o.status.success())
            .unwrap_or(false)
    };
    let engine = ok(&["info"]);
    if engine && ok(&["image", "inspect", &base_image()]) {
        return true;
    }
    let why = if engine {
        format!(
            "the base image {} is missing (source .ci/setup)",
            base_image()
        )
    } else {
        "no Docker engine (source .ci/setup)".to_string()
    };
    if std::env::var("CI").is_ok_and(|v| v == "true") {
        panic!("{area} tests need the engine under CI: {why}");
    }
    eprintln!("skipping {area} test: {why}");
    false
}
