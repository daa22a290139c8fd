//! Command-line argument types and dispatch.
//!
//! Each pipeline area owns one file here with a `clap::Subcommand` enum and a
//! `run(self) -> anyhow::Result<ExitCode>` method; [`Command`] flattens them so
//! `main.rs` stays one parse and one call. To add an area: one variant in
//! [`Command`] and one arm in [`Command::run`].

use std::process::ExitCode;

use clap::{Parser, Subcommand};

pub mod analysis;
pub mod datasets;
pub mod demo;
pub mod images;
pub mod report;
pub mod runs;
pub mod scoring;

/// evalctl — evaluate visual SLAM algorithms on the international datasets.
#[derive(Debug, Parser)]
#[command(name = "evalctl", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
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
            Command::Report(c) => c.run(),
            Command::Runs(c) => c.run(),
            Command::Scoring(c) => c.run(),
        }
    }
}
