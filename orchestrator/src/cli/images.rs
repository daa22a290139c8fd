//! Image commands: `evalctl images build | list | bootstrap` (see [`crate::images`]).

#[cfg(feature = "docker")]
use std::collections::BTreeMap;
#[cfg(feature = "docker")]
use std::path::Path;
use std::path::PathBuf;
use std::process::ExitCode;
#[cfg(feature = "docker")]
use std::time::Duration;

#[cfg(feature = "docker")]
use anyhow::Context;
use clap::Subcommand;

use crate::images;
#[cfg(feature = "docker")]
use crate::images::bootstrap::{self, BootstrapOptions};
#[cfg(feature = "docker")]
use crate::images::{BuildOutcome, Images};
#[cfg(feature = "docker")]
use crate::manifest::algorithms::{AlgorithmsManifest, Source};

/// Top-level `images` command.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Build, list and bootstrap the per-algorithm Docker images.
    Images {
        #[command(subcommand)]
        command: ImagesCommand,
    },
}

/// `evalctl images …`
#[derive(Debug, Subcommand)]
pub enum ImagesCommand {
    /// Build the images of algorithms (all with a `docker:` entry when no
    /// --algo is given). An image whose content tag exists is not rebuilt.
    /// Upstream sources (`images:` in algorithms.yaml) are fetched first on
    /// this host — the --mirror folder or server, then their URLs — verified
    /// (sha256 or algorithms.lock) and put into the build context.
    Build {
        /// Algorithm name from algorithms.yaml, or a build-context name under
        /// dockerfiles/ (repeatable).
        #[arg(long)]
        algo: Vec<String>,
        /// The algorithm manifest; its folder is the repository root holding
        /// dockerfiles/ and runners/.
        #[arg(long, default_value = "algorithms.yaml")]
        manifest: PathBuf,
        /// Where build logs go (default: ~/.cache/evalctl/build-logs).
        #[arg(long)]
        log_dir: Option<PathBuf>,
        /// Accept upstream source archives whose digest differs from
        /// algorithms.lock (fresh download) and record the new digest.
        #[arg(long)]
        update_lock: bool,
    },
    /// List the images evalctl built, marking those that match the
    /// repository's contexts now.
    List {
        #[arg(long, default_value = "algorithms.yaml")]
        manifest: PathBuf,
        /// Print JSON instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// Benchmark: overhead of the docker executor beyond `docker run` of the
    /// same image (a runner that sleeps --seconds), medians over --runs.
    Bench {
        /// How long the benchmark runner sleeps per run, seconds.
        #[arg(long, default_value_t = 2.0)]
        seconds: f64,
        /// Runs per side (the medians are over these).
        #[arg(long, default_value_t = 10)]
        runs: usize,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
    /// Create the base image from a debootstrap root filesystem (no registry
    /// needed; needs root and debootstrap).
    Bootstrap {
        /// Image to create.
        #[arg(long, default_value = images::BASE_IMAGE)]
        image: String,
        /// Debian suite.
        #[arg(long, default_value = "bookworm")]
        suite: String,
        /// Debian mirror (default: the one apt is configured with). Not
        /// evalctl's asset mirror (--mirror).
        #[arg(long)]
        debian_mirror: Option<String>,
        /// Re-create it even if it exists.
        #[arg(long)]
        force: bool,
    },
}

#[cfg(feature = "docker")]
/// The manifest `images` reads: as every command's, except that a working
/// directory with a `dockerfiles/` folder of its own is a repository of build
/// contexts even without an algorithms.yaml (`--algo NAME` builds
/// `dockerfiles/NAME/`), so the built-in manifest is read only where the
/// working directory has neither.
fn images_manifest(manifest: &Path) -> anyhow::Result<PathBuf> {
    if manifest == Path::new("algorithms.yaml") && Path::new("dockerfiles").is_dir() {
        return Ok(manifest.to_path_buf());
    }
    crate::builtin::algorithms_manifest(manifest)
}

#[cfg(feature = "docker")]
fn repo_of(manifest: &Path) -> PathBuf {
    match manifest.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

#[cfg(feature = "docker")]
/// An image to build.
struct Target {
    /// Build context name.
    context: String,
    build_args: BTreeMap<String, String>,
    /// The algorithm (or context) it was asked for by.
    label: String,
    /// Its upstream sources (`images.<context>.sources`).
    sources: Vec<Source>,
}

#[cfg(feature = "docker")]
/// The [`Target`] of each requested algorithm.
fn targets(manifest: &Path, algos: &[String]) -> anyhow::Result<Vec<Target>> {
    let repo = repo_of(manifest);
    let m = if manifest.is_file() {
        Some(AlgorithmsManifest::load(manifest)?)
    } else {
        None
    };
    let sources = |ctx: &str| m.as_ref().map(|m| m.sources_of(ctx)).unwrap_or_default();
    let mut out: Vec<Target> = Vec::new();
    let from_manifest = |name: &str| -> Option<Target> {
        let a = m.as_ref()?.algorithms.get(name)?;
        let d = a.docker.as_ref()?;
        images::is_context_name(&d.image).then(|| Target {
            context: d.image.clone(),
            build_args: d.build_args.clone(),
            label: name.to_string(),
            sources: d.sources.clone(),
        })
    };
    if algos.is_empty() {
        let m = m.as_ref().with_context(|| {
            format!(
                "no manifest {}; name images with --algo",
                manifest.display()
            )
        })?;
        for (name, a) in &m.algorithms {
            if let Some(d) = &a.docker {
                if images::is_context_name(&d.image) && !out.iter().any(|t| t.context == d.image) {
                    out.push(Target {
                        context: d.image.clone(),
                        build_args: d.build_args.clone(),
                        label: name.clone(),
                        sources: d.sources.clone(),
                    });
                }
            }
        }
    } else {
        for name in algos {
            if let Some(t) = from_manifest(name) {
                out.push(t);
            } else if repo
                .join("dockerfiles")
                .join(name)
                .join("Dockerfile")
                .is_file()
            {
                out.push(Target {
                    context: name.clone(),
                    build_args: BTreeMap::new(),
                    label: name.clone(),
                    sources: sources(name),
                });
            } else {
                anyhow::bail!(
                    "{name:?} is neither an algorithm with a docker: image in {} nor a folder dockerfiles/{name}/",
                    manifest.display()
                );
            }
        }
    }
    Ok(out)
}

#[cfg(feature = "docker")]
fn runtime() -> anyhow::Result<tokio::runtime::Runtime> {
    Ok(tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .build()?)
}

#[cfg(feature = "docker")]
impl Command {
    pub fn run(self) -> anyhow::Result<ExitCode> {
        let Command::Images { command } = self;
        match command {
            ImagesCommand::Build {
                algo,
                manifest,
                log_dir,
                update_lock,
            } => build(&images_manifest(&manifest)?, &algo, log_dir, update_lock),
            ImagesCommand::List { manifest, json } => list(&images_manifest(&manifest)?, json),
            ImagesCommand::Bench {
                seconds,
                runs,
                json,
            } => {
                let scratch = tempfile::tempdir()?;
                let r = crate::exec::docker::benchmark(
                    Path::new("."),
                    scratch.path(),
                    seconds,
                    runs.max(1),
                )?;
                if json {
                    println!("{}", serde_json::to_string_pretty(&r)?);
                } else {
                    println!(
                        "image {}: workload {:.2} s, {} runs each
  docker run     median {:.3} s
  docker executor median {:.3} s
  overhead       {:+.1} %",
                        r.image,
                        r.workload_s,
                        r.runs,
                        r.median_docker_run(),
                        r.median_executor(),
                        100.0 * r.overhead()
                    );
                }
                Ok(ExitCode::SUCCESS)
            }
            ImagesCommand::Bootstrap {
                image,
                suite,
                debian_mirror: mirror,
                force,
            } => {
                let rt = runtime()?;
                rt.block_on(async {
                    let imgs = Images::open(Path::new("."), Path::new(".")).await?;
                    let bar = indicatif::ProgressBar::new_spinner();
                    bar.enable_steady_tick(Duration::from_millis(200));
                    bar.set_message(format!("bootstrapping {image} (debootstrap {suite})"));
                    let opts = BootstrapOptions {
                        image: image.clone(),
                        suite,
                        mirror,
                        force,
                        ..BootstrapOptions::default()
                    };
                    let r = bootstrap::bootstrap(&imgs, &opts).await;
                    bar.finish_and_clear();
                    let id = r?;
                    println!("{image}  {id}");
                    Ok(ExitCode::SUCCESS)
                })
            }
        }
    }
}

#[cfg(feature = "docker")]
fn build(
    manifest: &Path,
    algos: &[String],
    log_dir: Option<PathBuf>,
    update_lock: bool,
) -> anyhow::Result<ExitCode> {
    let repo = repo_of(manifest);
    let list = targets(manifest, algos)?;
    // Host files evalctl makes itself (the ORB vocabulary) are made when a context cannot be
    // assembled without them — after its sources were fetched, so an offline build still fails
    // at once naming the source.
    let made = if manifest.is_file() {
        Some((
            AlgorithmsManifest::load(manifest)?,
            std::path::absolute(&repo).unwrap_or_else(|_| repo.clone()),
        ))
    } else {
        None
    };
    let log_dir = log_dir.unwrap_or_else(|| crate::algos::cache_root().join("build-logs"));
    let rt = runtime()?;
    rt.block_on(async {
        let mut imgs = Images::open(&repo, &log_dir).await?;
        imgs.fetch.update_lock = update_lock;
        let mut failed = 0;
        for t in &list {
            let (ctx, label) = (&t.context, &t.label);
            let bar = indicatif::ProgressBar::new_spinner();
            bar.enable_steady_tick(Duration::from_millis(200));
            bar.set_message(format!("{ctx}: checking"));
            let mut r = imgs
                .ensure(ctx, &t.build_args, &t.sources, Some(&bar))
                .await;
            if let (Err(images::ImageError::Context(_)), Some((m, root))) = (&r, &made) {
                crate::algos::ensure_image_host_files(m, root, ctx, &|s| bar.println(s))?;
                r = imgs
                    .ensure(ctx, &t.build_args, &t.sources, Some(&bar))
                    .await;
            }
            bar.finish_and_clear();
            match r {
                Ok(BuildOutcome::Cached { tag, .. }) => {
                    println!("{label}: {tag} up to date (no build)")
                }
                Ok(BuildOutcome::Built { tag, log, .. }) => {
                    println!("{label}: {tag} built (log {})", log.display())
                }
                Err(e) => {
                    failed += 1;
                    eprintln!("{label}: {e}");
                }
            }
        }
        Ok(if failed > 0 {
            ExitCode::from(1)
        } else {
            ExitCode::SUCCESS
        })
    })
}

#[cfg(feature = "docker")]
fn list(manifest: &Path, json: bool) -> anyhow::Result<ExitCode> {
    let repo = repo_of(manifest);
    let sources: BTreeMap<String, Vec<Source>> = if manifest.is_file() {
        let m = AlgorithmsManifest::load(manifest)?;
        m.images
            .keys()
            .map(|k| (k.clone(), m.sources_of(k)))
            .collect()
    } else {
        BTreeMap::new()
    };
    let rt = runtime()?;
    rt.block_on(async {
        let imgs = Images::open(&repo, &repo).await?;
        let rows = imgs.list(&sources).await?;
        if json {
            println!("{}", serde_json::to_string_pretty(&rows)?);
            return Ok(ExitCode::SUCCESS);
        }
        println!(
            "{:<20} {:<40} {:<14} {:>9}  current",
            "IMAGE", "TAG", "ID", "SIZE"
        );
        for r in &rows {
            let id = r.id.trim_start_matches("sha256:");
            println!(
                "{:<20} {:<40} {:<14} {:>7.1}MB  {}",
                r.name,
                r.tag,
                &id[..id.len().min(12)],
                r.size as f64 / 1e6,
                if r.current { "yes" } else { "no" }
            );
        }
        // Contexts in the repository that have no current image.
        // (a workspace's own contexts and, when it extends, the built-in ones)
        let mut names = std::collections::BTreeSet::new();
        for layer in crate::manifest::search_path(&repo) {
            if let Ok(rd) = std::fs::read_dir(layer.join("dockerfiles")) {
                names.extend(
                    rd.flatten()
                        .filter(|e| e.path().join("Dockerfile").is_file())
                        .filter_map(|e| e.file_name().to_str().map(str::to_string)),
                );
            }
        }
        {
            for n in names {
                let srcs = sources.get(&n).map(Vec::as_slice).unwrap_or(&[]);
                match imgs.tag_of(&n, &BTreeMap::new(), srcs) {
                    Ok(Some(tag)) if !rows.iter().any(|r| r.tag == tag) => {
                        println!("{n:<20} {tag:<40} {:<14} {:>9}  (not built)", "-", "-");
                    }
                    Ok(None) => {
                        let tag = format!("{}:?", images::context::repository(&n));
                        println!(
                            "{n:<20} {tag:<40} {:<14} {:>9}  (not built; sources not fetched yet)",
                            "-", "-"
                        );
                    }
                    _ => {}
                }
            }
        }
        Ok(ExitCode::SUCCESS)
    })
}

#[cfg(not(feature = "docker"))]
impl Command {
    pub fn run(self) -> anyhow::Result<ExitCode> {
        anyhow::bail!(
            "`evalctl images` needs the Docker engine client, and this evalctl was built \
             without the `docker` feature (the demo's `--no-default-features` build): rebuild \
             with `cargo build --release -p evalctl`"
        )
    }
}
