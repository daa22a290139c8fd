//! `evalctl mirror export DIR`: every cached asset into one folder an offline
//! machine reads with `--mirror DIR` (see [`crate::fetch::mirror`]).

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Subcommand;

use crate::fetch::mirror::{self, CachedAsset};

/// Top-level `mirror` command.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Make and inspect mirror folders for machines without access to the
    /// upstream URLs (use them there with --mirror DIR or EVALCTL_MIRROR).
    Mirror {
        #[command(subcommand)]
        command: MirrorCommand,
    },
}

/// `evalctl mirror …`
#[derive(Debug, Subcommand)]
pub enum MirrorCommand {
    /// Copy every cached asset — image sources (<cache>/sources), the
    /// official ORB vocabulary archive (<cache>/vocab/downloads) and the
    /// dataset archives downloaded under --data-root — into DIR, flat by file
    /// name, with a SHA256SUMS file (`sha256sum -c SHA256SUMS` verifies it).
    Export {
        /// The mirror folder (created if missing; files already there are kept).
        dir: PathBuf,
        /// Root of the canonical dataset layout whose `<dataset>/.downloads/`
        /// archives are exported.
        #[arg(long, default_value = "data")]
        data_root: PathBuf,
    },
}

impl Command {
    pub fn run(self) -> anyhow::Result<ExitCode> {
        let Command::Mirror { command } = self;
        match command {
            MirrorCommand::Export { dir, data_root } => export(&dir, &data_root),
        }
    }
}

/// Every asset file in evalctl's caches and under `data_root`.
fn cached_assets(data_root: &std::path::Path) -> Vec<CachedAsset> {
    let cache = crate::algos::cache_root();
    let mut all = mirror::cached_files(&crate::images::sources::cache_dir(), "source");
    all.extend(mirror::cached_files(
        &cache.join("vocab/downloads"),
        "vocabulary",
    ));
    if let Ok(rd) = std::fs::read_dir(data_root) {
        let mut sets: Vec<_> = rd.flatten().collect();
        sets.sort_by_key(|e| e.file_name());
        for e in sets {
            let name = e.file_name().to_string_lossy().into_owned();
            all.extend(mirror::cached_files(
                &e.path().join(".downloads"),
                &format!("dataset {name}"),
            ));
        }
    }
    all
}

fn export(dir: &std::path::Path, data_root: &std::path::Path) -> anyhow::Result<ExitCode> {
    let assets = cached_assets(data_root);
    if assets.is_empty() {
        anyhow::bail!(
            "nothing cached to export (sources in {}, the vocabulary in {}, dataset archives in \
             {}/*/.downloads): run `evalctl images build`, `evalctl vocab fetch` or `evalctl \
             fetch` on this machine first",
            crate::images::sources::cache_dir().display(),
            crate::algos::cache_root().join("vocab/downloads").display(),
            data_root.display()
        );
    }
    let done = mirror::export(&assets, dir)?;
    for e in &done {
        println!(
            "{:<48} {:>12} bytes  {}  {}",
            e.file,
            e.size,
            e.what,
            if e.copied { "copied" } else { "up to date" }
        );
    }
    println!(
        "{} file(s) in {} (checksums in {}); on the offline machine: evalctl --mirror {} …",
        done.len(),
        dir.display(),
        dir.join(mirror::SUMS).display(),
        dir.display()
    );
    Ok(ExitCode::SUCCESS)
}
