//! `evalctl plot`: several trajectories in one figure (top and side view).
//!
//! Without `--ref` every track is drawn as given, in its own frame. With
//! `--ref FILE` (evo_traj's option) the reference is drawn too and every track
//! is first registered onto it exactly as `evalctl ape` does
//! ([`posetools::plot::tracks::register_onto`]: time association, `--align`,
//! the APE of the translation part); the legend gives each track's ATE rmse.
//! The files are read like the analysis commands read them (TUM, KITTI, EuRoC
//! csv; `--format auto` detects by content).

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{bail, Context};
use clap::Args;
use posetools::metrics::PrepareOptions;
use posetools::plot::tracks::{register_onto, TracksFigure};
use posetools::plot::Figure;
use posetools::sync::SyncOptions;
use posetools::Track;

use super::analysis::{load_one, FormatArg};
use super::input::{parse_tf, selection, AlignArg, SyncArg};

/// Options of `evalctl plot`.
#[derive(Debug, Args)]
pub struct PlotArgs {
    /// Trajectory files (TUM, KITTI or EuRoC csv, see --format).
    #[arg(required = true)]
    pub tracks: Vec<PathBuf>,
    /// Reference trajectory (e.g. the ground truth): drawn, and every track is
    /// registered onto it as `evalctl ape` does, its ATE in the legend.
    #[arg(long = "ref", value_name = "FILE")]
    pub reference: Option<PathBuf>,
    /// Registration of each track onto --ref (as `ape --align`).
    #[arg(long, value_enum, default_value_t = AlignArg::None, requires = "reference")]
    pub align: AlignArg,
    /// Time association with --ref (as `ape --sync`).
    #[arg(long, value_enum, default_value_t = SyncArg::Nearest, requires = "reference")]
    pub sync: SyncArg,
    /// Largest time difference of an associated pair (seconds, as `ape --max-diff`).
    #[arg(long, default_value_t = posetools::sync::DEFAULT_MAX_DIFF, value_name = "S")]
    pub max_diff: f64,
    /// File format of every file (auto: detect by magic bytes, layout, content).
    #[arg(long, value_enum, default_value_t = FormatArg::Auto)]
    pub format: FormatArg,
    /// Recordings: the topic of each track, comma separated (one topic: for every track).
    #[arg(long, value_delimiter = ',', value_name = "TOPIC,…")]
    pub topic: Vec<String>,
    /// Recording: the topic of --ref.
    #[arg(long, value_name = "TOPIC")]
    pub ref_topic: Option<String>,
    /// tf2_msgs/TFMessage topics: the transform to follow (as `ape --tf`).
    #[arg(long, value_name = "PARENT:CHILD", value_parser = parse_tf)]
    pub tf: Option<(String, String)>,
    /// Recordings: stamps from the recorder's time instead of the message header.
    #[arg(long)]
    pub bag_time: bool,
    /// Draw the camera's viewing direction every K poses.
    #[arg(long, value_name = "K")]
    pub orientation_every: Option<usize>,
    /// Legend names, comma separated, one per track (default: file names).
    #[arg(long, value_delimiter = ',', value_name = "N,…")]
    pub names: Vec<String>,
    /// Output file; `.svg` writes SVG, anything else PNG.
    #[arg(long, default_value = "tracks.png")]
    pub out: PathBuf,
    /// Figure title.
    #[arg(long, default_value = "trajectories")]
    pub title: String,
}

fn file_name(p: &std::path::Path, i: usize) -> String {
    p.file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| format!("track {i}"))
}

/// Run `evalctl plot`.
pub fn run(a: PlotArgs) -> anyhow::Result<ExitCode> {
    if !a.names.is_empty() && a.names.len() != a.tracks.len() {
        bail!(
            "--names has {} names for {} tracks: give one name per track",
            a.names.len(),
            a.tracks.len()
        );
    }
    if !(a.max_diff.is_finite() && a.max_diff >= 0.0) {
        bail!("--max-diff must be a non-negative number of seconds");
    }
    if a.topic.len() > 1 && a.topic.len() != a.tracks.len() {
        bail!(
            "--topic has {} topics for {} tracks: give one per track, or one for all",
            a.topic.len(),
            a.tracks.len()
        );
    }
    let mut loaded: Vec<Track> = Vec::new();
    for (i, p) in a.tracks.iter().enumerate() {
        let topic = a.topic.get(i).or(a.topic.first()).cloned();
        let sel = selection(&topic, a.tf.as_ref(), a.bag_time);
        let l = load_one(p, a.format, None, &sel)
            .with_context(|| format!("cannot read {}", p.display()))?;
        loaded.push(l.track);
    }
    let names: Vec<String> = (0..a.tracks.len())
        .map(|i| {
            a.names
                .get(i)
                .cloned()
                .unwrap_or_else(|| file_name(&a.tracks[i], i))
        })
        .collect();
    let reference = match &a.reference {
        Some(p) => Some((
            load_one(
                p,
                a.format,
                None,
                &selection(&a.ref_topic, a.tf.as_ref(), a.bag_time),
            )
            .with_context(|| format!("cannot read {}", p.display()))?,
            p,
        )),
        None => None,
    };
    let mut drawn: Vec<(String, Track)> = Vec::new();
    match &reference {
        None => drawn.extend(names.into_iter().zip(loaded)),
        Some((r, path)) => {
            let opts = PrepareOptions {
                sync: SyncOptions {
                    method: a.sync.method(),
                    max_diff: a.max_diff,
                    ..SyncOptions::default()
                },
                align: a.align.mode(),
                ..PrepareOptions::default()
            };
            drawn.push((
                format!("{} (reference)", file_name(path, 0)),
                r.track.clone(),
            ));
            for ((name, est), p) in names.into_iter().zip(&loaded).zip(&a.tracks) {
                let reg = register_onto(&r.track, est, &opts).with_context(|| {
                    format!(
                        "{} cannot be registered onto {}",
                        p.display(),
                        path.display()
                    )
                })?;
                println!(
                    "{name}: ATE rmse {:.6} m over {} matched poses ({} alignment)",
                    reg.ate.rmse,
                    reg.matched,
                    opts.align.name()
                );
                drawn.push((format!("{name} (ATE {:.4} m)", reg.ate.rmse), reg.track));
            }
        }
    }
    let labelled = drawn.iter().map(|(n, t)| (n.clone(), t)).collect();
    let mut fig = TracksFigure::new(&a.title, labelled)?;
    fig.orientation_every = a.orientation_every;
    fig.save_as(&a.out)?;
    println!("wrote {}", a.out.display());
    Ok(ExitCode::SUCCESS)
}
