//! The built-in default: `synth`, `demo`, `algorithms install|list`, `vocab train`.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, Subcommand};
use indicatif::{ProgressBar, ProgressStyle};

use crate::synth::{self, SynthConfig};

/// Options of `evalctl synth`.
#[derive(Debug, Args)]
pub struct SynthArgs {
    /// Output sequence directory (default: data/synthetic/<name>).
    #[arg(long, short)]
    pub out: Option<PathBuf>,
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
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

/// Subcommands of the built-in default.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Render a synthetic indoor sequence in the canonical layout.
    Synth(SynthArgs),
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
            Command::Synth(a) => {
                let config = a.config()?;
                if a.bench {
                    let frames = config.frames.min(30);
                    let b = synth::bench(&config, frames)?;
                    println!(
                        "synth bench {}x{} on 1 thread, {frames} frames: scene build {:.2} s, \
                         render {:.1} ms/frame, PNG encode (rgb + depth) {:.1} ms/frame, \
                         total {:.1} ms/frame",
                        config.width,
                        config.height,
                        b.scene_build_s,
                        b.render_ms,
                        b.encode_ms,
                        b.render_ms + b.encode_ms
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
