//! How the analysis commands read a track: the file format (`--format`) and,
//! for recordings (ROS 1 bag, ROS 2 bag, MCAP), the topic to take
//! (`--gt-topic`/`--est-topic`), the tf transform to follow (`--tf`) and the
//! stamp source (`--bag-time`). Shared by ape, rpe, kitti, metrics, register,
//! plot and convert; the readers are `posetools::io`.

use std::path::Path;

use anyhow::bail;
use clap::{Args, ValueEnum};
use posetools::io::bag::Selection;
use posetools::io::{self, Format, Loaded};

/// `--format`: a text track or a recording (auto: detect by magic bytes, layout, content).
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum FormatArg {
    Auto,
    Tum,
    Kitti,
    Euroc,
    /// ROS 1 bag (`.bag`)
    Bag,
    /// ROS 2 bag folder (`metadata.yaml` + `.db3` or `.mcap`), or one `.db3`
    Bag2,
    /// standalone MCAP file
    Mcap,
}

impl FormatArg {
    /// The posetools format (`None`: detect).
    pub fn format(self) -> Option<Format> {
        match self {
            FormatArg::Auto => None,
            FormatArg::Tum => Some(Format::Tum),
            FormatArg::Kitti => Some(Format::Kitti),
            FormatArg::Euroc => Some(Format::Euroc),
            FormatArg::Bag => Some(Format::Bag),
            FormatArg::Bag2 => Some(Format::Bag2),
            FormatArg::Mcap => Some(Format::Mcap),
        }
    }
}

/// `PARENT:CHILD` of `--tf`.
pub fn parse_tf(s: &str) -> Result<(String, String), String> {
    match s.split_once(':') {
        Some((p, c)) if !p.trim().is_empty() && !c.trim().is_empty() && !c.contains(':') => {
            Ok((p.trim().to_string(), c.trim().to_string()))
        }
        _ => Err(format!(
            "{s:?}: expected PARENT:CHILD, two frame names (e.g. world:base_link)"
        )),
    }
}

/// Topic options for ground truth and estimate read from recordings
/// (evo: `evo_ape bag FILE GT_TOPIC EST_TOPIC`; both files may be the same recording).
#[derive(Debug, Clone, Default, Args)]
pub struct BagArgs {
    /// Recording input: the ground truth's topic (e.g. /groundtruth; /tf with --tf).
    #[arg(long, value_name = "TOPIC")]
    pub gt_topic: Option<String>,
    /// Recording input: the estimate's topic (e.g. /orb_slam3/pose).
    #[arg(long, value_name = "TOPIC")]
    pub est_topic: Option<String>,
    /// tf2_msgs/TFMessage topics: the transform to follow, composed through the
    /// intermediate frames (static links from /tf_static); the topic defaults to /tf.
    #[arg(long, value_name = "PARENT:CHILD", value_parser = parse_tf)]
    pub tf: Option<(String, String)>,
    /// --tf for the ground truth only.
    #[arg(long, value_name = "PARENT:CHILD", value_parser = parse_tf)]
    pub gt_tf: Option<(String, String)>,
    /// --tf for the estimate only.
    #[arg(long, value_name = "PARENT:CHILD", value_parser = parse_tf)]
    pub est_tf: Option<(String, String)>,
    /// Recording input: stamps from the recorder's time instead of the message
    /// header (evo uses the header).
    #[arg(long)]
    pub bag_time: bool,
}

impl BagArgs {
    pub fn gt(&self) -> Selection {
        selection(
            &self.gt_topic,
            self.gt_tf.as_ref().or(self.tf.as_ref()),
            self.bag_time,
        )
    }

    pub fn est(&self) -> Selection {
        selection(
            &self.est_topic,
            self.est_tf.as_ref().or(self.tf.as_ref()),
            self.bag_time,
        )
    }
}

/// A selection: the topic, else /tf when a transform is asked for.
pub fn selection(
    topic: &Option<String>,
    tf: Option<&(String, String)>,
    bag_time: bool,
) -> Selection {
    Selection {
        topic: topic.clone().or_else(|| tf.map(|_| "/tf".to_string())),
        tf: tf.cloned(),
        record_time: bag_time,
    }
}

/// Read one track as the analysis commands do: the format (or detection), a
/// KITTI times file, a recording's topic; warnings go to stderr.
pub fn load(
    path: &Path,
    format: FormatArg,
    times: Option<&Path>,
    sel: &Selection,
) -> anyhow::Result<Loaded> {
    let f = format.format();
    let loaded = match times {
        Some(t) => {
            if matches!(f, Some(x) if x != Format::Kitti) {
                bail!("a times file (--gt-times/--est-times) only applies to KITTI poses");
            }
            io::kitti::read_with_times(path, t)?
        }
        None => io::read_with(path, f, sel)?,
    };
    for w in &loaded.warnings {
        eprintln!("evalctl: warning: {}: {w}", path.display());
    }
    Ok(loaded)
}
