//! How the analysis commands read a track: the file format (`--format`) and,
//! for recordings (ROS 1 bag, ROS 2 bag, MCAP), the topic to take
//! (`--gt-topic`/`--est-topic`), the tf transform to follow (`--tf`) and the
//! stamp source (`--bag-time`). Shared by ape, rpe, kitti, metrics, register,
//! plot and convert; the readers are `posetools::io` (through
//! [`crate::track_file`]).
//!
//! How the two tracks are brought together is here too, once for every
//! command: `--align` ([`AlignArg`]) and `--sync` ([`SyncArg`]).

use std::ffi::OsStr;
use std::path::Path;

use clap::builder::{PossibleValue, PossibleValuesParser, TypedValueParser};
use clap::{Args, ValueEnum};
use posetools::io::bag::Selection;
use posetools::io::{Format, Loaded};
use posetools::register::align::AlignMode;
use posetools::register::presets::fit_of;
use posetools::register::scale::{Fit, ScaleEstimator};
use posetools::sync::SyncMethod;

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

/// `--align`: what is fitted to bring the estimate onto the ground truth.
///
/// One type for every command; `ape`, `rpe` and `plot` accept every value,
/// `kitti` and `metrics` only the registrations and `none`
/// ([`AlignArg::REGISTRATIONS`]), `register` only the registrations
/// ([`AlignArg::ESTIMATED`]), each through [`AlignArg::among`] so that its
/// help and its errors name exactly the values it takes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum AlignArg {
    None,
    Origin,
    Se3,
    Sim3,
    Scale,
    Posyaw,
}

impl AlignArg {
    /// The values of `kitti --align` and `metrics --align`: they score after a
    /// registration (or none), and the other alignments are no registration.
    pub const REGISTRATIONS: &'static [AlignArg] = &[AlignArg::None, AlignArg::Se3, AlignArg::Sim3];

    /// The values of `register --align`: it always estimates a transform (or
    /// takes `--use-tf`), so `none` has no meaning there.
    pub const ESTIMATED: &'static [AlignArg] = &[AlignArg::Se3, AlignArg::Sim3];

    /// The posetools alignment of the option.
    pub fn mode(self) -> AlignMode {
        match self {
            AlignArg::None => AlignMode::None,
            AlignArg::Origin => AlignMode::Origin,
            AlignArg::Se3 => AlignMode::Se3,
            AlignArg::Sim3 => AlignMode::Sim3,
            AlignArg::Scale => AlignMode::Scale,
            AlignArg::Posyaw => AlignMode::PosYaw,
        }
    }

    /// The registration fit of one of [`AlignArg::REGISTRATIONS`] (`None` for
    /// `none`); the other alignments are refused (their parsers do not
    /// accept them, so this is a guard, not a path users reach).
    pub fn fit(self, scale: ScaleEstimator) -> anyhow::Result<Option<Fit>> {
        fit_of(self.mode(), scale).map_err(|mode| {
            anyhow::anyhow!(
                "--align {} is no registration: use none, se3 or sim3",
                mode.name()
            )
        })
    }

    /// The parser of an `--align` that accepts only `values`: clap's own
    /// parser of the enum, narrowed, so help, completion and the error of a
    /// refused value list exactly these.
    pub fn among(values: &'static [AlignArg]) -> AlignAmong {
        AlignAmong(values)
    }
}

/// The value parser of [`AlignArg::among`].
#[derive(Debug, Clone, Copy)]
pub struct AlignAmong(&'static [AlignArg]);

impl TypedValueParser for AlignAmong {
    type Value = AlignArg;

    fn parse_ref(
        &self,
        cmd: &clap::Command,
        arg: Option<&clap::Arg>,
        value: &OsStr,
    ) -> Result<AlignArg, clap::Error> {
        // clap's parser of these names checks the value and words the error;
        // the name it accepts is then one of ours.
        let names = PossibleValuesParser::new(self.possible_values().into_iter().flatten());
        let name = names.parse_ref(cmd, arg, value)?;
        let ignore_case = arg.is_some_and(|a| a.is_ignore_case_set());
        self.0
            .iter()
            .copied()
            .find(|v| {
                v.to_possible_value()
                    .is_some_and(|p| p.matches(&name, ignore_case))
            })
            .ok_or_else(|| clap::Error::new(clap::error::ErrorKind::InvalidValue).with_cmd(cmd))
    }

    fn possible_values(&self) -> Option<Box<dyn Iterator<Item = PossibleValue> + '_>> {
        Some(Box::new(
            self.0.iter().filter_map(|v| v.to_possible_value()),
        ))
    }
}

/// `--sync`: how the estimate's poses are matched to the ground truth's in time.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum SyncArg {
    Nearest,
    OneToOne,
    Interpolate,
}

impl SyncArg {
    /// The posetools association method of the option.
    pub fn method(self) -> SyncMethod {
        match self {
            SyncArg::Nearest => SyncMethod::Nearest,
            SyncArg::OneToOne => SyncMethod::OneToOne,
            SyncArg::Interpolate => SyncMethod::Interpolate,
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

/// Read one track as the analysis commands do ([`crate::track_file::load`]
/// with the format of `--format`).
pub fn load(
    path: &Path,
    format: FormatArg,
    times: Option<&Path>,
    sel: &Selection,
) -> anyhow::Result<Loaded> {
    crate::track_file::load(path, format.format(), times, sel)
}
