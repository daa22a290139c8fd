//! What `evalctl images build|list|bootstrap` do with the engine (the
//! `docker` feature): the build targets of a request (algorithms of the
//! manifest or build contexts by folder name), the build loop with its
//! spinner and the host files a context needs, the listing of built images
//! beside the contexts without a current one, and the debootstrap base.
//! The images themselves (contexts, tags, builds) are [`crate::images`].

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Duration;

use anyhow::Context;

use crate::images::bootstrap::{self, BootstrapOptions};
use crate::images::{self, BuildOutcome, Images};
use crate::manifest::algorithms::{AlgorithmsManifest, Source};

/// The manifest `images` reads: as every command's, except that a working
/// directory with a `dockerfiles/` folder of its own is a repository of build
/// contexts even without an algorithms.yaml (`--algo NAME` builds
/// `dockerfiles/NAME/`), so the built-in manifest is read only where the
/// working directory has neither.
pub fn images_manifest(manifest: &Path) -> anyhow::Result<PathBuf> {
    if manifest == Path::new("algorithms.yaml") && Path::new("dockerfiles").is_dir() {
        return Ok(manifest.to_path_buf());
    }
    crate::builtin::algorithms_manifest(manifest)
}

fn repo_of(manifest: &Path) -> PathBuf {
    match manifest.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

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

fn runtime() -> anyhow::Result<tokio::runtime::Runtime> {
    Ok(tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .build()?)
}

/// Build (or find current) the image of each of `algos` (all with a `docker:`
/// entry when empty) and print one line each; exit 1 when one failed.
pub fn build(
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

/// Print the images evalctl built, marking those that match the contexts
/// now, then the contexts without a current image.
pub fn list(manifest: &Path, json: bool) -> anyhow::Result<ExitCode> {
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

/// Create the base image `opts.image` from a debootstrap root filesystem and
/// print its id.
pub fn bootstrap(opts: BootstrapOptions) -> anyhow::Result<ExitCode> {
    let rt = runtime()?;
    rt.block_on(async {
        let imgs = Images::open(Path::new("."), Path::new(".")).await?;
        let bar = indicatif::ProgressBar::new_spinner();
        bar.enable_steady_tick(Duration::from_millis(200));
        bar.set_message(format!(
            "bootstrapping {} (debootstrap {})",
            opts.image, opts.suite
        ));
        let r = bootstrap::bootstrap(&imgs, &opts).await;
        bar.finish_and_clear();
        let id = r?;
        println!("{}  {id}", opts.image);
        Ok(ExitCode::SUCCESS)
    })
}
