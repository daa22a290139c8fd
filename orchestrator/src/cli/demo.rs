//! The built-in default: `synth`, `demo`, `algorithms install|list`,
//! `vocab train|fetch|ensure|show` — argument types and the calls into
//! [`crate::demo`], [`crate::algo_setup`], [`crate::algos`] and
//! [`crate::adapt::synth`].

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, Subcommand};
use indicatif::{ProgressBar, ProgressStyle};

use crate::adapt::synth::{self, SynthConfig};
use crate::algo_setup;
use crate::algos::vocab::{self, VocabSource};

/// Options of `evalctl synth`.
#[derive(Debug, Args)]
pub struct SynthArgs {
    /// Output sequence directory (default: data/synthetic/<name>).
    #[arg(long, short)]
    pub out: Option<PathBuf>,
    /// Scene seed: the room's boxes, textures and trajectory (same seed, same sequence).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Number of frames to render.
    #[arg(long, default_value_t = 300)]
    pub frames: usize,
    /// Frame rate, Hz.
    #[arg(long, default_value_t = 30.0)]
    pub fps: f64,
    /// Resolution WIDTHxHEIGHT.
    #[arg(long, default_value = "640x480")]
    pub resolution: String,
    /// Trajectory time scale (1 = ~0.5 m/s).
    #[arg(long, default_value_t = 1.0)]
    pub speed: f64,
    /// Gaussian image noise (standard deviation, intensity levels).
    #[arg(long, default_value_t = 1.0)]
    pub noise: f64,
    /// Motion blur: fraction of the frame period the shutter is open (0 = off).
    #[arg(long, default_value_t = 0.0)]
    pub motion_blur: f64,
    /// Sub-frames averaged for motion blur.
    #[arg(long, default_value_t = 5)]
    pub blur_samples: usize,
    /// Replace an existing output directory.
    #[arg(long)]
    pub force: bool,
    /// Benchmark instead: time rendering and PNG encoding on one thread.
    #[arg(long)]
    pub bench: bool,
}

impl SynthArgs {
    pub fn config(&self) -> anyhow::Result<SynthConfig> {
        let (w, h) = parse_resolution(&self.resolution)?;
        let c = SynthConfig {
            seed: self.seed,
            frames: self.frames,
            fps: self.fps,
            width: w,
            height: h,
            speed: self.speed,
            noise: self.noise,
            motion_blur: self.motion_blur,
            blur_samples: self.blur_samples,
        };
        c.validate()?;
        Ok(c)
    }
}

fn parse_resolution(s: &str) -> anyhow::Result<(usize, usize)> {
    let bad = || anyhow::anyhow!("--resolution {s:?}: expected WIDTHxHEIGHT, e.g. 640x480");
    let (w, h) = s.split_once(['x', 'X']).ok_or_else(bad)?;
    Ok((
        w.trim().parse().map_err(|_| bad())?,
        h.trim().parse().map_err(|_| bad())?,
    ))
}

/// Options of `evalctl demo` (all optional: no argument is the built-in default).
#[derive(Debug, Args)]
pub struct DemoArgs {
    /// Dataset of datasets.yaml (default: the synthetic room).
    #[arg(long)]
    pub dataset: Option<String>,
    /// Sequence of that dataset.
    #[arg(long)]
    pub sequence: Option<String>,
    /// Algorithms (comma-separated; default: orb_slam3_mono,orb_slam3_rgbd).
    #[arg(long, value_delimiter = ',')]
    pub algo: Vec<String>,
    /// Trials per algorithm (default 3).
    #[arg(long)]
    pub trials: Option<u32>,
    /// Runs at a time (default: 2 on a machine with two cores or more, else 1).
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Results root (default: ./results, in the working directory).
    #[arg(long)]
    pub results: Option<PathBuf>,
    /// Data root (default: ./data, in the working directory).
    #[arg(long)]
    pub data_root: Option<PathBuf>,
    /// Report name under <results>/reports/ (default: demo).
    #[arg(long)]
    pub report: Option<String>,
    /// The dataset manifest (default: ./datasets.yaml, else evalctl's built-in one; the
    /// datasets.local.yaml of `evalctl datasets add` beside it is read too).
    #[arg(long)]
    pub manifest: Option<PathBuf>,
    /// Where the ORB vocabulary comes from (default: $EVALCTL_VOCAB_SOURCE, else auto:
    /// cached, else the official asset, else trained).
    #[arg(long, value_enum)]
    pub vocab: Option<VocabSource>,
}

/// `evalctl algorithms …`.
#[derive(Debug, Subcommand)]
pub enum AlgorithmsCommand {
    /// Install what an algorithm needs locally (its Python environment, the ORB vocabulary).
    Install {
        /// Algorithm names from algorithms.yaml.
        #[arg(required = true)]
        names: Vec<String>,
        /// The algorithm manifest.
        #[arg(long, default_value = "algorithms.yaml")]
        manifest: PathBuf,
        /// Where the ORB vocabulary comes from (default: $EVALCTL_VOCAB_SOURCE, else auto).
        #[arg(long, value_enum)]
        vocab: Option<VocabSource>,
    },
    /// List the algorithms of the manifest and whether their environment is installed.
    List {
        /// The algorithm manifest.
        #[arg(long, default_value = "algorithms.yaml")]
        manifest: PathBuf,
    },
}

/// `evalctl vocab …`.
#[derive(Debug, Subcommand)]
pub enum VocabCommand {
    /// Train an ORB vocabulary (DBoW2 text, k-majority) on synthetic frames plus your images.
    Train {
        /// Output file (default: the cached vocabulary the ORB-SLAM3 runner uses).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Images or folders of images to add to the synthetic frames (repeatable).
        #[arg(long = "images")]
        images: Vec<PathBuf>,
        /// Synthetic frames to render for training (0 = only your images).
        #[arg(long, default_value_t = 60)]
        synthetic_frames: usize,
        /// Branching factor of the vocabulary tree (ORB-SLAM's is 10).
        #[arg(long, default_value_t = crate::algos::vocab::K)]
        k: usize,
        /// Depth of the vocabulary tree (ORB-SLAM's is 6): up to k^L words.
        #[arg(long, default_value_t = crate::algos::vocab::L)]
        levels: usize,
        /// Install this existing vocabulary file (e.g. the official ORBvoc.txt) instead of training.
        #[arg(long)]
        official: Option<PathBuf>,
        /// The algorithm manifest (for the trainer's runner environment).
        #[arg(long, default_value = "algorithms.yaml")]
        manifest: PathBuf,
    },
    /// Fetch the official vocabulary (the algorithm's `orb_vocabulary` asset), verify it
    /// (sha256 from the manifest, else trust on first use in algorithms.lock), install it.
    Fetch {
        /// Output file (default: the cached vocabulary the ORB-SLAM3 runner uses).
        #[arg(long)]
        out: Option<PathBuf>,
        /// The algorithm whose asset to fetch.
        #[arg(long, default_value = "orb_slam3_mono")]
        algo: String,
        #[arg(long, default_value = "algorithms.yaml")]
        manifest: PathBuf,
        /// Accept a download whose digest differs from algorithms.lock and record it.
        #[arg(long)]
        update_lock: bool,
    },
    /// What `algorithms install` does for the vocabulary: keep a cached one the source
    /// accepts, else fetch the official one, else (auto, trained) train one with these options.
    Ensure {
        /// Vocabulary file (default: the cached vocabulary the ORB-SLAM3 runner uses).
        #[arg(long)]
        out: Option<PathBuf>,
        /// The algorithm whose official vocabulary asset to fetch.
        #[arg(long, default_value = "orb_slam3_mono")]
        algo: String,
        /// The algorithm manifest holding that asset.
        #[arg(long, default_value = "algorithms.yaml")]
        manifest: PathBuf,
        /// auto (default: $EVALCTL_VOCAB_SOURCE, else auto), official or trained.
        #[arg(long, value_enum)]
        source: Option<VocabSource>,
        /// Training (when it comes to that): synthetic frames to render.
        #[arg(long, default_value_t = 60)]
        synthetic_frames: usize,
        /// Training: branching factor of the vocabulary tree.
        #[arg(long, default_value_t = crate::algos::vocab::K)]
        k: usize,
        /// Training: depth of the vocabulary tree.
        #[arg(long, default_value_t = crate::algos::vocab::L)]
        levels: usize,
    },
    /// Describe a cached vocabulary (origin, source, digests) from its record.
    Show {
        /// Vocabulary file (default: the cached vocabulary the ORB-SLAM3 runner uses).
        #[arg(long)]
        out: Option<PathBuf>,
    },
}

/// Subcommands of the built-in default.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Render a synthetic indoor sequence in the canonical layout.
    Synth(SynthArgs),
    /// Run the whole pipeline on the built-in default: synthesise a sequence,
    /// install ORB-SLAM3, run mono and RGB-D × 3 trials, analyse, rank, report.
    Demo(DemoArgs),
    /// Locally installed algorithms (managed Python environments).
    #[command(subcommand)]
    Algorithms(AlgorithmsCommand),
    /// ORB vocabularies for ORB-SLAM3.
    #[command(subcommand)]
    Vocab(VocabCommand),
}

/// A frame progress bar on stderr.
pub fn frame_bar(len: u64, what: &str) -> ProgressBar {
    let bar = ProgressBar::new(len);
    if let Ok(style) =
        ProgressStyle::with_template("{prefix:>12} [{bar:40}] {pos}/{len} {per_sec} eta {eta}")
    {
        bar.set_style(style.progress_chars("=> "));
    }
    bar.set_prefix(what.to_string());
    bar
}

impl Command {
    pub fn run(self) -> anyhow::Result<ExitCode> {
        match self {
            Command::Demo(a) => {
                if let Some(v) = a.vocab {
                    vocab::set_source(v);
                }
                let (repo, cwd) = crate::builtin::resolve_here()?;
                let mut o = crate::demo::DemoOptions::default_in(repo.root(), &cwd);
                if let Some(d) = a.dataset {
                    o.dataset = d;
                }
                if let Some(s) = a.sequence {
                    o.sequence = s;
                }
                if !a.algo.is_empty() {
                    o.algorithms = a.algo;
                }
                if let Some(t) = a.trials {
                    o.trials = t;
                }
                if let Some(j) = a.jobs {
                    o.jobs = j;
                }
                if let Some(r) = a.results {
                    o.results = r;
                }
                if let Some(d) = a.data_root {
                    o.data_root = d;
                }
                if let Some(r) = a.report {
                    o.report_name = r;
                }
                o.datasets_manifest = a.manifest;
                let bar = algo_setup::spinner();
                algo_setup::say(&bar)(&format!("manifests: {}", repo.describe()));
                let out = crate::demo::run(&o, &algo_setup::say(&bar))?;
                bar.finish_and_clear();
                println!(
                    "\n{} / {} — median [min–max] over trials, ranked by M3:\n",
                    o.dataset, o.sequence
                );
                print!("{}", crate::demo::summary_table(&out.rows));
                if let Some(v) = algo_setup::vocabulary_line(&o) {
                    println!("\nORB vocabulary: {v}");
                    algo_setup::record_vocabulary(&out.summary, &v)?;
                }
                match &out.html {
                    Some(h) => println!(
                        "\nreport: {} (summary: {})",
                        h.display(),
                        out.summary.display()
                    ),
                    None => println!("\nreport: {}", out.summary.display()),
                }
                println!("demo finished in {:.0} s", out.seconds);
                Ok(out.runs_exit)
            }
            Command::Algorithms(AlgorithmsCommand::Install {
                names,
                manifest,
                vocab: source,
            }) => {
                let manifest = crate::builtin::algorithms_manifest(&manifest)?;
                if let Some(v) = source {
                    vocab::set_source(v);
                }
                algo_setup::install(&manifest, &names)?;
                Ok(ExitCode::SUCCESS)
            }
            Command::Algorithms(AlgorithmsCommand::List { manifest }) => {
                let manifest = crate::builtin::algorithms_manifest(&manifest)?;
                algo_setup::list(&manifest)?;
                Ok(ExitCode::SUCCESS)
            }
            Command::Vocab(VocabCommand::Train {
                out,
                images,
                synthetic_frames,
                k,
                levels,
                official,
                manifest,
            }) => {
                let manifest = crate::builtin::algorithms_manifest(&manifest)?;
                let out = out.unwrap_or_else(vocab::default_path);
                let rec = if let Some(src) = official {
                    crate::algos::vocab::install(
                        &src,
                        &out,
                        "official",
                        vec![src.display().to_string()],
                    )?
                } else {
                    let (env, _) = algo_setup::orb_parts(&manifest, "orb_slam3_mono")?;
                    let bar = algo_setup::spinner();
                    crate::algos::ensure_env(&env, &algo_setup::say(&bar))?;
                    let opts = crate::algos::vocab::TrainOptions {
                        synthetic_frames,
                        images,
                        k,
                        levels,
                        ..Default::default()
                    };
                    let r = crate::algos::vocab::train(&env, &out, &opts, &algo_setup::say(&bar))?;
                    bar.finish_and_clear();
                    r
                };
                println!(
                    "{}: k={} L={} nodes={} words={} sha256={}",
                    out.display(),
                    rec.info.k,
                    rec.info.levels,
                    rec.info.nodes,
                    rec.info.words,
                    rec.sha256
                );
                Ok(ExitCode::SUCCESS)
            }
            Command::Vocab(VocabCommand::Fetch {
                out,
                algo,
                manifest,
                update_lock,
            }) => {
                let manifest = crate::builtin::algorithms_manifest(&manifest)?;
                let out = out.unwrap_or_else(vocab::default_path);
                let (_, asset) = algo_setup::orb_parts(&manifest, &algo)?;
                let asset = asset.ok_or_else(|| {
                    anyhow::anyhow!(
                        "{algo} declares no `orb_vocabulary` asset in {}",
                        manifest.display()
                    )
                })?;
                let mut settings = vocab::FetchSettings::new(vocab::lock_path_for(
                    &algo_setup::manifest_dir(&manifest),
                ));
                settings.update_lock = update_lock;
                let rec = vocab::fetch_official(&asset, &out, &settings, &|m| eprintln!("{m}"))?;
                println!("{}: {}", out.display(), rec.describe());
                Ok(ExitCode::SUCCESS)
            }
            Command::Vocab(VocabCommand::Ensure {
                out,
                algo,
                manifest,
                source,
                synthetic_frames,
                k,
                levels,
            }) => {
                let manifest = crate::builtin::algorithms_manifest(&manifest)?;
                let out = out.unwrap_or_else(vocab::default_path);
                let source = match source {
                    Some(s) => s,
                    None => vocab::source()?,
                };
                let (env, asset) = algo_setup::orb_parts(&manifest, &algo)?;
                let bar = algo_setup::spinner();
                if source != VocabSource::Official {
                    // Training (a possible fallback) runs in the algorithm's environment.
                    crate::algos::ensure_env(&env, &algo_setup::say(&bar))?;
                }
                let opts = vocab::TrainOptions {
                    synthetic_frames,
                    k,
                    levels,
                    ..Default::default()
                };
                let rec = vocab::ensure_vocabulary(
                    Some(&env),
                    asset.as_ref(),
                    &out,
                    source,
                    &vocab::FetchSettings::new(vocab::lock_path_for(&algo_setup::manifest_dir(
                        &manifest,
                    ))),
                    &opts,
                    &algo_setup::say(&bar),
                )?;
                bar.finish_and_clear();
                println!("{}: {}", out.display(), rec.describe());
                Ok(ExitCode::SUCCESS)
            }
            Command::Vocab(VocabCommand::Show { out }) => {
                let out = out.unwrap_or_else(vocab::default_path);
                match vocab::cached(&out) {
                    Some(r) => {
                        println!("{}: {}", out.display(), r.describe());
                        Ok(ExitCode::SUCCESS)
                    }
                    None => anyhow::bail!(
                        "{}: no intact vocabulary with a record (evalctl vocab ensure makes one)",
                        out.display()
                    ),
                }
            }
            Command::Synth(a) => {
                let config = a.config()?;
                if a.bench {
                    let frames = config.frames.min(30);
                    let b = synth::bench(&config, frames)?;
                    println!(
                        "synth bench {}x{} on 1 thread, {frames} frames: scene build {:.2} s; \
                         per frame: render {:.1} ms ({:.1} ms CPU), PNG encode rgb + depth \
                         {:.1} ms ({:.1} ms CPU), total {:.1} ms ({:.1} ms CPU)",
                        config.width,
                        config.height,
                        b.scene_build_s,
                        b.render_ms,
                        b.render_cpu_ms,
                        b.encode_ms,
                        b.encode_cpu_ms,
                        b.render_ms + b.encode_ms,
                        b.render_cpu_ms + b.encode_cpu_ms
                    );
                    return Ok(ExitCode::SUCCESS);
                }
                let out = a.out.clone().unwrap_or_else(|| {
                    PathBuf::from("data/synthetic").join(synth::sequence_name(&config))
                });
                let bar = frame_bar(config.frames as u64, "rendering");
                let g = synth::generate(&config, &out, a.force, &|n| bar.set_position(n as u64))?;
                bar.finish_and_clear();
                println!(
                    "{}: {} frames, path {:.2} m, rendered in {:.1} s",
                    out.display(),
                    g.frames,
                    g.path_length,
                    g.seconds
                );
                Ok(ExitCode::SUCCESS)
            }
        }
    }
}
