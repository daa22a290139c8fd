//! `evalctl completions SHELL` and `evalctl man DIR`: evalctl in the shell.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::Context;
use clap::Subcommand;

use super::complete::{self, Shell};

/// Shell integration subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Print the completion script of SHELL (bash, zsh, fish) on stdout:
    /// subcommands, flags, and algorithm, dataset and sequence names from the
    /// manifests. Install: docs/install.md (`source <(evalctl completions bash)`).
    Completions {
        #[arg(value_enum)]
        shell: Shell,
    },
    /// Write one man page per command (evalctl.1, evalctl-run.1, …) into DIR,
    /// e.g. `evalctl man ~/.local/share/man/man1`.
    Man {
        /// The folder (created when missing).
        dir: PathBuf,
    },
}

impl Command {
    pub fn run(self) -> anyhow::Result<ExitCode> {
        match self {
            Command::Completions { shell } => {
                // The script calls this very binary back, wherever it is installed.
                let exe = std::env::current_exe()
                    .context("cannot find the path of this evalctl")?
                    .display()
                    .to_string();
                let mut out = Vec::new();
                complete::write_registration(shell, &exe, &mut out)?;
                use std::io::Write;
                std::io::stdout().write_all(&out)?;
                Ok(ExitCode::SUCCESS)
            }
            Command::Man { dir } => {
                let pages = man_pages(super::command())?;
                std::fs::create_dir_all(&dir)
                    .with_context(|| format!("cannot create {}", dir.display()))?;
                for (name, text) in &pages {
                    let p = dir.join(name);
                    crate::fsutil::write_atomic(&p, text)
                        .with_context(|| format!("cannot write {}", p.display()))?;
                }
                println!("{} man pages → {}", pages.len(), dir.display());
                if let Some(hint) = manpath_hint(&dir) {
                    println!("{hint}");
                }
                Ok(ExitCode::SUCCESS)
            }
        }
    }
}

/// Every man page of `cmd` and its visible subcommands, as (file name, roff).
pub fn man_pages(cmd: clap::Command) -> anyhow::Result<Vec<(String, Vec<u8>)>> {
    fn walk(cmd: &clap::Command, out: &mut Vec<(String, Vec<u8>)>) -> anyhow::Result<()> {
        for sc in cmd.get_subcommands().filter(|s| !s.is_hide_set()) {
            walk(sc, out)?;
        }
        let man = clap_mangen::Man::new(cmd.clone());
        let mut buf = Vec::new();
        man.render(&mut buf)?;
        out.push((man.get_filename(), buf));
        Ok(())
    }
    let mut cmd = cmd.disable_help_subcommand(true);
    cmd.build();
    let mut out = Vec::new();
    walk(&cmd, &mut out)?;
    out.sort();
    Ok(out)
}

/// A hint when `dir` (…/man1) is not under a folder `man` searches by default.
fn manpath_hint(dir: &Path) -> Option<String> {
    let parent = dir.parent()?;
    if dir.file_name()? != "man1" {
        return Some(format!(
            "note: man looks for pages in a man1/ folder of its search path; read one with `man -l {}/evalctl.1`",
            dir.display()
        ));
    }
    let home = std::env::var_os("HOME").map(PathBuf::from)?;
    if parent == home.join(".local/share/man") {
        return None;
    }
    Some(format!(
        "if `man evalctl` does not find them: export MANPATH=\"{}:$MANPATH\"",
        parent.display()
    ))
}
