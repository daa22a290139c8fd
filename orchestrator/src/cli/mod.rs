//! Command-line argument types and dispatch.
//!
//! Each pipeline area owns one file here with a `clap::Subcommand` enum and a
//! `run(self) -> anyhow::Result<ExitCode>` method; [`Command`] flattens them so
//! `main.rs` stays one parse and one call. To add an area: one variant in
//! [`Command`] and one arm in [`Command::run`].

use std::process::ExitCode;

use clap::{Parser, Subcommand};

pub mod analysis;
pub mod bench;
pub mod convert;
pub mod datasets;
pub mod demo;
pub mod images;
pub mod input;
pub mod mirror;
pub mod plot;
pub mod report;
pub mod runs;
pub mod scoring;

/// evalctl — evaluate visual SLAM algorithms on the international datasets.
#[derive(Debug, Parser)]
#[command(name = "evalctl", version, about, long_about = None)]
pub struct Cli {
    /// A folder (DIR, file://DIR) or server (http(s)://…) holding assets by
    /// file name, tried before the manifests' URLs for every download:
    /// dataset archives, the ORB vocabulary, image sources (default:
    /// $EVALCTL_MIRROR). `evalctl mirror export DIR` makes one.
    #[arg(long, global = true, value_name = "DIR|URL")]
    pub mirror: Option<String>,
    #[command(subcommand)]
    pub command: Command,
}

impl Cli {
    /// Apply the global options, then run the subcommand.
    pub fn run(self) -> anyhow::Result<ExitCode> {
        if let Some(m) = &self.mirror {
            crate::fetch::mirror::set(crate::fetch::mirror::Mirror::parse(m));
        }
        self.command.run()
    }
}

/// Every subcommand of evalctl, grouped by pipeline area.
#[derive(Debug, Subcommand)]
pub enum Command {
    #[command(flatten)]
    Analysis(analysis::Command),
    #[command(flatten)]
    Datasets(datasets::Command),
    #[command(flatten)]
    Demo(demo::Command),
    #[command(flatten)]
    Images(images::Command),
    #[command(flatten)]
    Mirror(mirror::Command),
    #[command(flatten)]
    Report(report::Command),
    #[command(flatten)]
    Runs(runs::Command),
    #[command(flatten)]
    Scoring(scoring::Command),
}

impl Command {
    /// Run the chosen subcommand.
    pub fn run(self) -> anyhow::Result<ExitCode> {
        match self {
            Command::Analysis(c) => c.run(),
            Command::Datasets(c) => c.run(),
            Command::Demo(c) => c.run(),
            Command::Images(c) => c.run(),
            Command::Mirror(c) => c.run(),
            Command::Report(c) => c.run(),
            Command::Runs(c) => c.run(),
            Command::Scoring(c) => c.run(),
        }
    }
}

/// A broken output pipe (`evalctl datasets show … | head -1`) ends evalctl
/// quietly with status 141 (128 + SIGPIPE, what a shell reports for tools the
/// signal stops) instead of a panic. Rust ignores SIGPIPE so that sockets and
/// child pipes report `EPIPE` as an error — evalctl relies on that for Docker,
/// HTTP and runner pipes, so the signal stays ignored and only the standard
/// streams' `print!` failure is turned into this exit.
pub fn exit_quietly_on_broken_pipe() {
    let default = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let payload = info.payload();
        let msg = payload
            .downcast_ref::<String>()
            .map(String::as_str)
            .or_else(|| payload.downcast_ref::<&str>().copied())
            .unwrap_or("");
        if is_broken_std_pipe(msg) {
            std::process::exit(141);
        }
        default(info)
    }));
}

/// Is `panic_message` std's failure to print to a closed stdout/stderr?
fn is_broken_std_pipe(panic_message: &str) -> bool {
    (panic_message.starts_with("failed printing to stdout")
        || panic_message.starts_with("failed printing to stderr"))
        && panic_message.contains("Broken pipe")
}

/// An error and its causes as one line, each cause once: a message that
/// already ends with its cause's text (`cannot read F: No such file…` over the
/// io error itself) does not repeat it.
pub fn error_text(err: &anyhow::Error) -> String {
    let mut text = String::new();
    for cause in err.chain() {
        let c = cause.to_string();
        if c.is_empty() || text.contains(&c) {
            continue;
        }
        if !text.is_empty() {
            text.push_str(": ");
        }
        text.push_str(&c);
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn error_text_names_each_cause_once() {
        let io = std::io::Error::new(std::io::ErrorKind::NotFound, "No such file or directory");
        let err =
            anyhow::Error::new(io).context("cannot read missing.txt: No such file or directory");
        assert_eq!(
            error_text(&err),
            "cannot read missing.txt: No such file or directory"
        );
        let err = anyhow::anyhow!("connection refused")
            .context("fetching x")
            .context("preparing algorithm \"a\"");
        assert_eq!(
            error_text(&err),
            "preparing algorithm \"a\": fetching x: connection refused"
        );
    }

    #[test]
    fn only_broken_standard_streams_exit_quietly() {
        assert!(is_broken_std_pipe(
            "failed printing to stdout: Broken pipe (os error 32)"
        ));
        assert!(is_broken_std_pipe(
            "failed printing to stderr: Broken pipe (os error 32)"
        ));
        assert!(!is_broken_std_pipe(
            "failed printing to stdout: No space left on device (os error 28)"
        ));
        assert!(!is_broken_std_pipe("index out of bounds"));
    }
}
