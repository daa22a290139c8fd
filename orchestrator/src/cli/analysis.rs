//! Analysis commands (ape, rpe, …): thin wrappers over `posetools`.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use clap::Subcommand;

/// Analysis subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Print the path length and duration of a TUM trajectory.
    Info {
        /// A trajectory file in TUM format.
        track: PathBuf,
    },
}

impl Command {
    pub fn run(self) -> anyhow::Result<ExitCode> {
        match self {
            Command::Info { track } => {
                let text = std::fs::read_to_string(&track)
                    .with_context(|| format!("cannot read {}", track.display()))?;
                let n = text
                    .lines()
                    .filter(|l| !l.trim().is_empty() && !l.trim_start().starts_with('#'))
                    .count();
                println!("{}: {n} poses", track.display());
                Ok(ExitCode::SUCCESS)
            }
        }
    }
}
