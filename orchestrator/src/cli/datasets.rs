//! Dataset commands: `fetch`, `datasets list|show|verify|add`.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Duration;

use anyhow::{bail, Context};
use clap::{Args, Subcommand};

use crate::fetch::{self, FetchOptions, SequenceSelection};
use crate::manifest::datasets::{
    user_manifest_path, Camera, Dataset, DatasetKind, DatasetsManifest, Sequence,
};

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

/// `fx,fy,cx,cy[,k1,k2,p1,p2,k3]` → a manifest camera.
fn parse_camera(text: &str, fps: Option<f64>) -> anyhow::Result<Camera> {
    let v: Vec<f64> = text
        .split(',')
        .map(|t| {
            let t = t.trim();
            t.parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| anyhow::anyhow!("--camera: `{t}` is not a finite number"))
        })
        .collect::<anyhow::Result<_>>()?;
    if v.len() != 4 && v.len() != 9 {
        bail!(
            "--camera takes fx,fy,cx,cy or fx,fy,cx,cy,k1,k2,p1,p2,k3 (4 or 9 numbers), got {}",
            v.len()
        );
    }
    if let Some(f) = fps {
        if !(f.is_finite() && f > 0.0) {
            bail!("--fps must be a positive number of frames per second, got {f}");
        }
    }
    let k = |i: usize| v.get(i).copied().unwrap_or(0.0);
    Ok(Camera {
        fx: v[0],
        fy: v[1],
        cx: v[2],
        cy: v[3],
        k1: k(4),
        k2: k(5),
        p1: k(6),
        p2: k(7),
        k3: k(8),
        fps,
        ..Camera::default()
    })
}

fn run_add(a: AddArgs) -> anyhow::Result<ExitCode> {
    let shipped = &a.common.manifest;
    let user_path = user_manifest_path(shipped);
    // The working directory's own manifest (never the built-in tree in the
    // cache: the user manifest is written beside it).
    let all = DatasetsManifest::load(shipped)?;
    if all.knows(&a.name) {
        let owner = match all.origin(&all.canonical_name(&a.name)) {
            crate::manifest::Origin::Builtin => "evalctl's built-in datasets.yaml".to_string(),
            crate::manifest::Origin::Local => user_path.display().to_string(),
            _ => shipped.display().to_string(),
        };
        bail!(
            "dataset `{}` already exists in {owner}: choose another name (names may not collide)",
            a.name,
        );
    }
    let folder =
        std::fs::canonicalize(&a.path).with_context(|| format!("--path {}", a.path.display()))?;
    if !folder.is_dir() {
        bail!("--path {}: not a folder", folder.display());
    }
    let seq_name = match &a.sequence {
        Some(s) => s.clone(),
        None => folder
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default(),
    };
    let camera = a
        .camera
        .as_deref()
        .map(|c| parse_camera(c, a.fps))
        .transpose()?;
    let mut cameras = std::collections::BTreeMap::new();
    if let Some(c) = camera {
        cameras.insert(a.name.clone(), c);
    }
    let dataset = Dataset {
        kind: a.kind.kind(),
        aliases: Vec::new(),
        description: Some(format!(
            "added by `evalctl datasets add` from {}",
            folder.display()
        )),
        licence: None,
        homepage: None,
        archives: Default::default(),
        sequences: vec![Sequence {
            name: seq_name.clone(),
            camera: (!cameras.is_empty()).then(|| a.name.clone()),
            tags: vec!["user".into()],
            path: Some(folder.clone()),
            ..Sequence::default()
        }],
        cameras,
    };
    // The user manifest as it is on disk (not merged), plus the new entry.
    let mut user = if user_path.is_file() {
        DatasetsManifest::load_one(&user_path)?
    } else {
        DatasetsManifest {
            extends: None,
            datasets: Default::default(),
            source_path: Some(user_path.clone()),
            origins: Default::default(),
        }
    };
    user.datasets.insert(a.name.clone(), dataset);
    user.validate(&user_path.display().to_string())?;
    let d = &user.datasets[&a.name];
    // The adapter of the layout checks the folder (into a throw-away output).
    let scratch = tempfile::tempdir().context("cannot create a temporary folder")?;
    let out = scratch.path().join("out");
    std::fs::create_dir_all(&out)?;
    let meta =
        crate::adapt::adapt_folder(&a.name, d, &d.sequences[0], &folder, scratch.path(), &out)
            .with_context(|| {
                format!(
                    "{} is not a usable `{}` sequence folder",
                    folder.display(),
                    d.kind.as_str()
                )
            })?;
    let text = format!(
        "# {}: your own sequences, written by `evalctl datasets add` (schema: the\n\
         # comments of {}), read together with it; names may not collide.\n{}",
        user_path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default(),
        shipped.display(),
        user.to_yaml()?
    );
    crate::fsutil::write_atomic(&user_path, text.as_bytes())
        .with_context(|| format!("cannot write {}", user_path.display()))?;
    println!(
        "added {}/{} ({} frames, {:.1} s, ground truth: {}, depth: {}) to {}",
        a.name,
        seq_name,
        meta.frames,
        meta.duration,
        if meta.has_groundtruth { "yes" } else { "no" },
        if meta.has_depth { "yes" } else { "no" },
        user_path.display()
    );
    let dir = shipped.parent().filter(|p| !p.as_os_str().is_empty());
    let manifest_arg = match dir {
        Some(d) => format!(" --manifest {}", d.join("algorithms.yaml").display()),
        None => String::new(),
    };
    println!(
        "run it with:\n  evalctl run --algo orb_slam3_mono --dataset {} --sequence {seq_name}{manifest_arg}",
        a.name
    );
    Ok(ExitCode::SUCCESS)
}

/// The dataset manifest of a command: `--manifest`, else `datasets.yaml` of
/// the working directory, else evalctl's built-in one.
fn load(common: &Common) -> anyhow::Result<DatasetsManifest> {
    let path = crate::builtin::datasets_manifest(&common.manifest)?;
    Ok(DatasetsManifest::load(&path)?)
}

/// Where a sequence's data comes from, for people.
fn source_text(s: &Sequence) -> String {
    if !s.urls.is_empty() {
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
    }
}

/// One dataset of `datasets list --json`.
#[derive(serde::Serialize)]
struct ListRow<'a> {
    name: &'a str,
    kind: &'a str,
    sequences: usize,
    fetched: usize,
    origin: crate::manifest::Origin,
    aliases: &'a [String],
    description: Option<&'a str>,
}

/// One sequence of `datasets show --json`.
#[derive(serde::Serialize)]
struct ShowSequence<'a> {
    name: &'a str,
    fetched: bool,
    tags: &'a [String],
    source: String,
    path: PathBuf,
}

impl Command {
    pub fn run(self) -> anyhow::Result<ExitCode> {
        match self {
            Command::Fetch(a) => run_fetch(a),
            Command::Datasets { command } => match command {
                DatasetsCommand::List { common, json } => {
                    let m = load(&common)?;
                    let mut rows = Vec::new();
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
                        rows.push(ListRow {
                            name,
                            kind: d.kind.as_str(),
                            sequences: d.sequences.len(),
                            fetched: present,
                            origin: m.origin(name),
                            aliases: &d.aliases,
                            description: d.description.as_deref(),
                        });
                    }
                    if json {
                        println!("{}", serde_json::to_string_pretty(&rows)?);
                        return Ok(ExitCode::SUCCESS);
                    }
                    for r in &rows {
                        println!(
                            "{:14} {:10} {:3} sequences ({} fetched)  [{}]  {}",
                            r.name,
                            r.kind,
                            r.sequences,
                            r.fetched,
                            r.origin.label(),
                            r.description.unwrap_or("")
                        );
                    }
                    Ok(ExitCode::SUCCESS)
                }
                DatasetsCommand::Show { common, name, json } => {
                    let m = load(&common)?;
                    let name = m.canonical_name(&name);
                    let d = m.dataset(&name)?;
                    let seqs: Vec<ShowSequence> = d
                        .sequences
                        .iter()
                        .map(|s| {
                            let dir = common.data_root.join(&name).join(&s.name);
                            ShowSequence {
                                name: &s.name,
                                fetched: fetch::is_present(&dir, d.kind),
                                tags: &s.tags,
                                source: source_text(s),
                                path: dir,
                            }
                        })
                        .collect();
                    if json {
                        let v = serde_json::json!({
                            "name": name,
                            "kind": d.kind.as_str(),
                            "origin": m.origin(&name),
                            "aliases": d.aliases,
                            "description": d.description,
                            "licence": d.licence,
                            "homepage": d.homepage,
                            "sequences": seqs,
                        });
                        println!("{}", serde_json::to_string_pretty(&v)?);
                        return Ok(ExitCode::SUCCESS);
                    }
                    println!(
                        "{name}: kind {} [{}]",
                        d.kind.as_str(),
                        m.origin(&name).label()
                    );
                    for (k, v) in [
                        ("description", &d.description),
                        ("licence", &d.licence),
                        ("homepage", &d.homepage),
                    ] {
                        if let Some(v) = v {
                            println!("  {k}: {v}");
                        }
                    }
                    for s in &seqs {
                        let state = if s.fetched { "fetched" } else { "-" };
                        println!(
                            "  {:48} {:8} [{}] {}",
                            s.name,
                            state,
                            s.tags.join(","),
                            s.source
                        );
                    }
                    Ok(ExitCode::SUCCESS)
                }
                DatasetsCommand::Add(a) => run_add(a),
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
    let lock = fetch::Pins::load(&fetch::lock_path(&m, &opts))?;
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
