//! Image commands: `evalctl images build | list | bench | bootstrap` —
//! argument types and the calls into [`crate::image_builds`] (see
//! [`crate::images`]).

#[cfg(feature = "docker")]
use std::path::Path;
use std::path::PathBuf;
use std::process::ExitCode;

use clap::Subcommand;

#[cfg(feature = "docker")]
use crate::image_builds::{self, images_manifest};
use crate::images;
#[cfg(feature = "docker")]
use crate::images::bootstrap::BootstrapOptions;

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
impl Command {
    pub fn run(self) -> anyhow::Result<ExitCode> {
        let Command::Images { command } = self;
        match command {
            ImagesCommand::Build {
                algo,
                manifest,
                log_dir,
                update_lock,
            } => image_builds::build(&images_manifest(&manifest)?, &algo, log_dir, update_lock),
            ImagesCommand::List { manifest, json } => {
                image_builds::list(&images_manifest(&manifest)?, json)
            }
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
            } => image_builds::bootstrap(BootstrapOptions {
                image,
                suite,
                mirror,
                force,
                ..BootstrapOptions::default()
            }),
        }
    }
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
