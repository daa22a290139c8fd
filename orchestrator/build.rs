//! Rebuild evalctl when the files it embeds change (`evalctl::builtin`).
//!
//! `include_dir!` reads the runners and Dockerfiles at compile time, but on
//! stable Rust it cannot tell Cargo which files it read: without these lines
//! an edited runner would not reach the binary until something else changed.

fn main() {
    for path in [
        "../algorithms.yaml",
        "../datasets.yaml",
        "../runners",
        "../dockerfiles",
    ] {
        println!("cargo:rerun-if-changed={path}");
    }
}
