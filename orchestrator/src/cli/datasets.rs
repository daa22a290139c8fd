//! Dataset commands: `fetch`, `datasets list|show|verify`.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Duration;

use anyhow::Context;
use clap::{Args, Subcommand};

use crate::fetch::{self, FetchOptions, SequenceSelection};
use crate::manifest::datasets::DatasetsManifest;

/// Dataset subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Download, verify, extract and adapt dataset sequences into the canonical layout.
    Fetch(FetchArgs),
    /// Inspect the dataset manifest and what is on disk.
    Datasets {
        #[command(subcommand)]
        command: DatasetsCommand,
    },
}

/// Options shared by the dataset commands.
#[derive(Debug, Args, Clone)]
pub struct Common {
    /// The dataset manifest.
    #[arg(long, default_value = "datasets.yaml")]
    pub manifest: PathBuf,
    /// Root of the canonical layout (<data-root>/<dataset>/<sequence>/).
    #[arg(long, default_value = "data")]
    pub data_root: PathBuf,
    /// The lock file (default: datasets.lock beside the manifest).
    #[arg(long)]
    pub lock: Option<PathBuf>,
}

#[derive(Debug, Args)]
pub struct FetchArgs {
    #[command(flatten)]
    pub common: Common,
    /// Dataset name in the manifest.
    #[arg(long)]
    pub dataset: String,
    /// Sequence name glob (repeatable; default: all).
    #[arg(long = "sequence")]
    pub sequences: Vec<String>,
    /// Exclude sequences matching this glob (repeatable).
    #[arg(long = "exclude")]
    pub excludes: Vec<String>,
    /// Only sequences carrying this tag (repeatable: all must match).
    #[arg(long = "tag")]
    pub tags: Vec<String>,
    /// Accept digests that differ from datasets.lock and record the new ones.
    #[arg(long)]
    pub update_lock: bool,
    /// Parallel downloads.
    #[arg(long, default_value_t = 2)]
    pub jobs: usize,
    /// Failed attempts without progress per mirror before the next one.
    #[arg(long, default_value_t = 5)]
    pub retries: u32,
    /// Seconds without a byte before a transfer counts as stalled.
    #[arg(long, default_value_t = 30.0)]
    pub stall_timeout: f64,
    /// First retry delay in milliseconds (doubles per failure, with jitter).
    #[arg(long, default_value_t = 500)]
    pub backoff_ms: u64,
    /// Refuse an extraction beyond this many bytes (default 256 GiB).
    #[arg(long)]
    pub max_extract_bytes: Option<u64>,
    /// Give a mirror up once it has sent this many times a file's size for
    /// it (a server that ignores Range restarts at byte 0 after every cut).
    #[arg(long, default_value_t = 3.0)]
    pub max_transfer_factor: f64,
    /// Only download and verify the archives; do not extract or adapt.
    #[arg(long)]
    pub download_only: bool,
    /// No progress bars.
    #[arg(long)]
    pub quiet: bool,
}

#[derive(Debug, Subcommand)]
pub enum DatasetsCommand {
    /// List the datasets of the manifest and their sequence counts.
    List {
        #[command(flatten)]
        common: Common,
    },
    /// Show a dataset's sequences, tags, sources and whether each is on disk.
    Show {
        #[command(flatten)]
        common: Common,
        /// Dataset name.
        name: String,
    },
    /// Re-hash downloaded archives against the manifest / datasets.lock and
    /// check that fetched sequences are complete.
    Verify {
        #[command(flatten)]
        common: Common,
        /// Only this dataset.
        #[arg(long)]
        dataset: Option<String>,
    },
}

fn load(common: &Common) -> anyhow::Result<DatasetsManifest> {
    Ok(DatasetsManifest::load(&common.manifest)?)
}

impl Command {
    pub fn run(self) -> anyhow::Result<ExitCode> {
        match self {
            Command::Fetch(a) => run_fetch(a),
            Command::Datasets { command } => match command {
                DatasetsCommand::List { common } => {
                    let m = load(&common)?;
                    for (name, d) in &m.datasets {
                        let present = d
                            .sequences
                            .iter()
                            .filter(|s| {
                                fetch::is_present(
                                    &common.data_root.join(name).join(&s.name),
                                    d.kind,
                                )
                            })
                            .count();
                        println!(
                            "{name:14} {:10} {:3} sequences ({present} fetched)  {}",
                            d.kind.as_str(),
                            d.sequences.len(),
                            d.description.as_deref().unwrap_or("")
                        );
                    }
                    Ok(ExitCode::SUCCESS)
                }
                DatasetsCommand::Show { common, name } => {
                    let m = load(&common)?;
                    let name = m.canonical_name(&name);
                    let d = m.dataset(&name)?;
                    println!("{name}: kind {}", d.kind.as_str());
                    for (k, v) in [
                        ("description", &d.description),
                        ("licence", &d.licence),
                        ("homepage", &d.homepage),
                    ] {
                        if let Some(v) = v {
                            println!("  {k}: {v}");
                        }
                    }
                    for s in &d.sequences {
                        let dir = common.data_root.join(&name).join(&s.name);
                        let state = if fetch::is_present(&dir, d.kind) {
                            "fetched"
                        } else {
                            "-"
                        };
                        let src = if !s.urls.is_empty() {
                            s.urls.join(" | ")
                        } else if !s.from.is_empty() {
                            s.from
                                .iter()
                                .map(|r| format!("{}{:?}", r.archive, r.members))
                                .collect::<Vec<_>>()
                                .join(" + ")
                        } else if let Some(p) = &s.path {
                            p.display().to_string()
                        } else {
                            "synthetic".into()
                        };
                        println!("  {:48} {:8} [{}] {src}", s.name, state, s.tags.join(","));
                    }
                    Ok(ExitCode::SUCCESS)
                }
                DatasetsCommand::Verify { common, dataset } => {
                    run_verify(&common, dataset.as_deref())
                }
            },
        }
    }
}

fn run_fetch(a: FetchArgs) -> anyhow::Result<ExitCode> {
    let manifest = load(&a.common)?;
    let mut limits = crate::archive::Limits::default();
    if let Some(m) = a.max_extract_bytes {
        limits.max_total_bytes = m;
        limits.ratio_floor = limits.ratio_floor.min(m);
    }
    let opts = FetchOptions {
        data_root: a.common.data_root.clone(),
        lock_path: a.common.lock.clone(),
        update_lock: a.update_lock,
        jobs: a.jobs.max(1),
        retries: a.retries,
        stall_timeout: Duration::from_secs_f64(a.stall_timeout.max(0.1)),
        backoff_base: Duration::from_millis(a.backoff_ms),
        progress: !a.quiet,
        limits,
        max_transfer_factor: a.max_transfer_factor.max(1.0),
        ..FetchOptions::default()
    };
    let selection = SequenceSelection {
        globs: a.sequences.clone(),
        excludes: a.excludes.clone(),
        tags: a.tags.clone(),
    };
    let dataset = manifest.canonical_name(&a.dataset);
    let rt = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .build()?;
    if a.download_only {
        let result = rt.block_on(async {
            tokio::select! {
                r = fetch::download_sequences_async(&manifest, &dataset, &selection, &opts) => Some(r),
                _ = tokio::signal::ctrl_c() => None,
            }
        });
        return match result {
            None => Ok(interrupted()),
            Some(r) => {
                for f in r? {
                    println!("downloaded {} {} {}", f.sha256, f.size, f.path.display());
                }
                Ok(ExitCode::SUCCESS)
            }
        };
    }
    let result = rt.block_on(async {
        tokio::select! {
            r = fetch::ensure_sequences_async(&manifest, &dataset, &selection, &opts) => Some(r),
            _ = tokio::signal::ctrl_c() => None,
        }
    });
    match result {
        None => Ok(interrupted()),
        Some(r) => {
            let dirs = r?;
            for d in dirs {
                println!(
                    "{} {}",
                    if d.fetched { "fetched" } else { "present" },
                    d.path.display()
                );
            }
            Ok(ExitCode::SUCCESS)
        }
    }
}

fn interrupted() -> ExitCode {
    eprintln!("evalctl: interrupted; partial downloads are kept as .part files, run the same command to resume");
    ExitCode::from(130)
}

fn run_verify(common: &Common, only: Option<&str>) -> anyhow::Result<ExitCode> {
    let m = load(common)?;
    let only = only.map(|o| m.canonical_name(o));
    let only = only.as_deref();
    let opts = FetchOptions {
        lock_path: common.lock.clone(),
        ..FetchOptions::default()
    };
    let lock = fetch::LockFile::load(&fetch::lock_path(&m, &opts))?;
    let mut bad = 0usize;
    let mut checked = 0usize;
    for (name, d) in &m.datasets {
        if only.is_some_and(|o| o != name) {
            continue;
        }
        let downloads = common.data_root.join(name).join(".downloads");
        let mut dls: Vec<crate::manifest::datasets::Download> =
            d.archives.values().cloned().collect();
        dls.extend(d.sequences.iter().filter_map(|s| s.own_download()));
        for dl in dls {
            let file = downloads.join(dl.cache_name());
            if !file.is_file() {
                continue;
            }
            checked += 1;
            let key = format!("{name}/{}", dl.cache_name());
            let (h, size) = fetch::hash::hash_file(&file, None)
                .with_context(|| format!("cannot read {}", file.display()))?;
            let digest = h.finish_hex();
            let want = dl
                .sha256
                .clone()
                .map(|s| (s, "manifest"))
                .or_else(|| lock.get(&key).map(|e| (e.sha256.clone(), "datasets.lock")));
            match want {
                Some((w, _)) if w.eq_ignore_ascii_case(&digest) => {
                    println!("ok       {} ({size} bytes)", file.display())
                }
                Some((w, src)) => {
                    bad += 1;
                    println!(
                        "MISMATCH {}: expected {w} ({src}), actual {digest}",
                        file.display()
                    );
                }
                None => println!(
                    "unlocked {}: sha256 {digest} (not in manifest or lock)",
                    file.display()
                ),
            }
        }
        for s in &d.sequences {
            let dir = common.data_root.join(name).join(&s.name);
            if !dir.exists() {
                continue;
            }
            checked += 1;
            match check_sequence(&dir) {
                Ok(n) => println!("ok       {} ({n} frames)", dir.display()),
                Err(e) => {
                    bad += 1;
                    println!("BROKEN   {}: {e:#}", dir.display());
                }
            }
        }
    }
    println!("{checked} checked, {bad} failed");
    Ok(if bad == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

/// A canonical sequence folder is complete: sequence.json, calibration.yaml, and every listed image.
fn check_sequence(dir: &Path) -> anyhow::Result<usize> {
    let meta = crate::adapt::SequenceMeta::load(&dir.join("sequence.json"))?;
    crate::adapt::Calibration::load(&dir.join("calibration.yaml"))?;
    let list = dir.join("rgb.txt");
    let text = std::fs::read_to_string(&list)
        .with_context(|| format!("cannot read {}", list.display()))?;
    let mut n = 0;
    for (i, l) in text.lines().enumerate() {
        let mut it = l.split_whitespace();
        let (Some(_), Some(p)) = (it.next(), it.next()) else {
            continue;
        };
        if !dir.join(p).is_file() {
            anyhow::bail!("{}:{}: image {p} is missing", list.display(), i + 1);
        }
        n += 1;
    }
    if n != meta.frames {
        anyhow::bail!(
            "rgb.txt lists {n} frames, sequence.json says {}",
            meta.frames
        );
    }
    Ok(n)
}
