//! `evalctl convert IN OUT`: any track evalctl reads (TUM, KITTI, EuRoC csv,
//! a topic of a ROS 1 bag, ROS 2 bag or MCAP file) written as a text track
//! (TUM by default; KITTI keeps no stamps, EuRoC writes nanoseconds). The
//! output is written atomically (`fsutil`).

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use clap::{Args, ValueEnum};
use posetools::io::Format;

use super::input::{load, parse_tf, selection, FormatArg};
use crate::fsutil::write_atomic;

/// Options of `evalctl convert`.
#[derive(Debug, Args)]
pub struct ConvertArgs {
    /// Input track: a text file or a recording (with --topic).
    pub input: PathBuf,
    /// Output file (text).
    pub output: PathBuf,
    /// Output format.
    #[arg(long, value_enum, default_value_t = OutFormat::Tum)]
    pub format: OutFormat,
    /// Input format (auto: detect by magic bytes, layout, content).
    #[arg(long, value_enum, default_value_t = FormatArg::Auto)]
    pub input_format: FormatArg,
    /// KITTI input: its times.txt.
    #[arg(long, value_name = "FILE")]
    pub times: Option<PathBuf>,
    /// Recording input: the topic to convert (/tf with --tf).
    #[arg(long, value_name = "TOPIC")]
    pub topic: Option<String>,
    /// tf2_msgs/TFMessage topic: the transform to follow (as `ape --tf`).
    #[arg(long, value_name = "PARENT:CHILD", value_parser = parse_tf)]
    pub tf: Option<(String, String)>,
    /// Recording input: stamps from the recorder's time instead of the message header.
    #[arg(long)]
    pub bag_time: bool,
}

/// The text formats `convert` writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum OutFormat {
    Tum,
    Kitti,
    Euroc,
}

/// Run `evalctl convert`.
pub fn run(a: ConvertArgs) -> anyhow::Result<ExitCode> {
    let sel = selection(&a.topic, a.tf.as_ref(), a.bag_time);
    let loaded = load(&a.input, a.input_format, a.times.as_deref(), &sel)
        .with_context(|| format!("cannot read {}", a.input.display()))?;
    let format = match a.format {
        OutFormat::Tum => Format::Tum,
        OutFormat::Kitti => Format::Kitti,
        OutFormat::Euroc => Format::Euroc,
    };
    let text = posetools::io::to_string(&loaded.track, format);
    write_atomic(&a.output, text.as_bytes())
        .with_context(|| format!("cannot write {}", a.output.display()))?;
    println!(
        "wrote {} poses ({} → {}) to {}",
        loaded.track.len(),
        loaded.format,
        format,
        a.output.display()
    );
    Ok(ExitCode::SUCCESS)
}
