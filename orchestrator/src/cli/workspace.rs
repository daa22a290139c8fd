//! `evalctl init [DIR]` and `evalctl config show`.

use std::collections::BTreeMap;
use std::path::PathBuf;
use std::process::ExitCode;

use clap::Subcommand;

/// Workspace subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Make a workspace for your own study in DIR (default: here): manifests
    /// that extend the built-in ones, runners/, results/, data/, evalctl.toml,
    /// a README.
    Init {
        /// The workspace folder (created when missing).
        #[arg(default_value = ".")]
        dir: PathBuf,
        /// Keep fetched datasets in this folder instead of DIR/data (written
        /// into evalctl.toml).
        #[arg(long)]
        data_root: Option<PathBuf>,
        /// Print what was made as JSON.
        #[arg(long)]
        json: bool,
    },
    /// The settings people set once (evalctl.toml, ~/.config/evalctl/config.toml).
    Config {
        #[command(subcommand)]
        command: ConfigCommand,
    },
}

/// `evalctl config …`.
#[derive(Debug, Subcommand)]
pub enum ConfigCommand {
    /// Print every setting and where it came from (flag > env > workspace >
    /// user > default); give a flag to see it win.
    Show {
        #[arg(long)]
        data_root: Option<String>,
        #[arg(long)]
        results: Option<String>,
        #[arg(long)]
        executor: Option<String>,
        #[arg(long)]
        jobs: Option<String>,
        #[arg(long)]
        partition: Option<String>,
        #[arg(long)]
        account: Option<String>,
        /// Print JSON: {key: {value, source: {kind, …}}, files: […]}.
        #[arg(long)]
        json: bool,
    },
}

impl Command {
    /// `mirror_flag`: the global `--mirror` when it was given on the command line.
    pub fn run(self, mirror_flag: Option<String>) -> anyhow::Result<ExitCode> {
        match self {
            Command::Init {
                dir,
                data_root,
                json,
            } => {
                let c = crate::workspace::init(&dir, data_root.as_deref())?;
                if json {
                    println!("{}", serde_json::to_string_pretty(&c)?);
                    return Ok(ExitCode::SUCCESS);
                }
                println!("workspace {}:", c.dir.display());
                for p in c.files.iter().chain(&c.folders) {
                    let rel = p.strip_prefix(&c.dir).unwrap_or(p);
                    println!("  {}", rel.display());
                }
                println!(
                    "next: add your algorithm to algorithms.yaml (its runner under runners/) and \
                     your dataset to datasets.yaml, then\n  cd {} && evalctl run --algo NAME --dataset NAME",
                    c.dir.display()
                );
                Ok(ExitCode::SUCCESS)
            }
            Command::Config {
                command:
                    ConfigCommand::Show {
                        data_root,
                        results,
                        executor,
                        jobs,
                        partition,
                        account,
                        json,
                    },
            } => {
                let mut flags = BTreeMap::new();
                for (k, v) in [
                    ("data_root", data_root),
                    ("results", results),
                    ("mirror", mirror_flag),
                    ("executor", executor),
                    ("jobs", jobs),
                    ("slurm.partition", partition),
                    ("slurm.account", account),
                ] {
                    if let Some(v) = v {
                        flags.insert(k.to_string(), v);
                    }
                }
                let cwd = std::env::current_dir()?;
                let r = crate::config::resolve(&cwd, &flags, &crate::config::process_env)?;
                if json {
                    println!("{}", serde_json::to_string_pretty(&r)?);
                    return Ok(ExitCode::SUCCESS);
                }
                for k in crate::config::KEYS {
                    if let Some(v) = r.get(k.name) {
                        println!(
                            "{:<16} {:<40} {}",
                            k.name,
                            v.value.as_deref().unwrap_or("(unset)"),
                            v.source.describe()
                        );
                    }
                }
                if r.files.is_empty() {
                    println!(
                        "(no configuration file: evalctl.toml here, or {})",
                        crate::config::user_file(&crate::config::process_env)
                            .map(|p| p.display().to_string())
                            .unwrap_or_else(|| "~/.config/evalctl/config.toml".into())
                    );
                }
                Ok(ExitCode::SUCCESS)
            }
        }
    }
}
