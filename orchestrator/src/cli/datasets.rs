//! Dataset commands: `fetch`, `datasets list|show|verify|add` — argument
//! types and the calls into [`crate::catalog`].

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Duration;

use clap::{Args, Subcommand};

use crate::catalog::{self, add::AddRequest, fetching::Fetched};
use crate::fetch::{FetchOptions, SequenceSelection};
use crate::manifest::datasets::{DatasetKind, DatasetsManifest};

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
    /// The dataset manifest (its user manifest, datasets.local.yaml beside it, is read too).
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
        /// Print JSON (one object per dataset: name, kind, sequences, fetched, origin, …).
        #[arg(long)]
        json: bool,
    },
    /// Show a dataset's sequences, tags, sources and whether each is on disk.
    Show {
        #[command(flatten)]
        common: Common,
        /// Dataset name.
        name: String,
        /// Print JSON (the dataset with each sequence's `fetched` and `source`).
        #[arg(long)]
        json: bool,
    },
    /// Add your own sequence (a folder on disk) as a dataset: check the folder
    /// with the adapter of its layout, write the entry into the user manifest
    /// beside the shipped one (datasets.local.yaml), print the `evalctl run` line.
    Add(AddArgs),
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

/// Arguments of `evalctl datasets add`.
#[derive(Debug, Args)]
pub struct AddArgs {
    #[command(flatten)]
    pub common: Common,
    /// Name of the new dataset (a folder name; may not be one the manifests know).
    pub name: String,
    /// The sequence folder (read only; fetch copies it into the data root).
    #[arg(long)]
    pub path: PathBuf,
    /// Its layout: local (TUM-like rgb.txt + rgb/, the default), tum, euroc
    /// (mav0/cam0/…) or kitti (dataset/sequences/NN/…; give --sequence NN).
    #[arg(long, value_enum, default_value_t = AddKind::Local)]
    pub kind: AddKind,
    /// Sequence name (default: the folder's name).
    #[arg(long)]
    pub sequence: Option<String>,
    /// Intrinsics `fx,fy,cx,cy[,k1,k2,p1,p2,k3]` (default: from the folder:
    /// calibration.yaml or a KITTI calib.txt, EuRoC's sensor.yaml).
    #[arg(long, allow_hyphen_values = true)]
    pub camera: Option<String>,
    /// Frame rate in Hz (with --camera; default: from the timestamps).
    #[arg(long, requires = "camera")]
    pub fps: Option<f64>,
}

/// The layouts `datasets add` accepts (the adapters of folders on disk).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum AddKind {
    Local,
    Tum,
    Euroc,
    Kitti,
}

impl AddKind {
    fn kind(self) -> DatasetKind {
        match self {
            AddKind::Local => DatasetKind::Local,
            AddKind::Tum => DatasetKind::Tum,
            AddKind::Euroc => DatasetKind::Euroc,
            AddKind::Kitti => DatasetKind::Kitti,
        }
    }
}

/// The dataset manifest of a command: `--manifest`, else `datasets.yaml` of
/// the working directory, else evalctl's built-in one.
fn load(common: &Common) -> anyhow::Result<DatasetsManifest> {
    let path = crate::builtin::datasets_manifest(&common.manifest)?;
    Ok(DatasetsManifest::load(&path)?)
}

impl Command {
    pub fn run(self) -> anyhow::Result<ExitCode> {
        match self {
            Command::Fetch(a) => run_fetch(a),
            Command::Datasets { command } => match command {
                DatasetsCommand::List { common, json } => {
                    catalog::listing::list(&load(&common)?, &common.data_root, json)?;
                    Ok(ExitCode::SUCCESS)
                }
                DatasetsCommand::Show { common, name, json } => {
                    catalog::listing::show(&load(&common)?, &common.data_root, &name, json)?;
                    Ok(ExitCode::SUCCESS)
                }
                DatasetsCommand::Add(a) => {
                    catalog::add::add(&AddRequest {
                        manifest: a.common.manifest,
                        name: a.name,
                        path: a.path,
                        kind: a.kind.kind(),
                        sequence: a.sequence,
                        camera: a.camera,
                        fps: a.fps,
                    })?;
                    Ok(ExitCode::SUCCESS)
                }
                DatasetsCommand::Verify { common, dataset } => {
                    let m = load(&common)?;
                    let ok = catalog::verify::verify(
                        &m,
                        &common.data_root,
                        common.lock.clone(),
                        dataset.as_deref(),
                    )?;
                    Ok(if ok {
                        ExitCode::SUCCESS
                    } else {
                        ExitCode::from(1)
                    })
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
    let fetched =
        catalog::fetching::fetch(&manifest, &a.dataset, &selection, &opts, a.download_only)?;
    Ok(match fetched {
        Fetched::Done => ExitCode::SUCCESS,
        Fetched::Interrupted => ExitCode::from(130),
    })
}
