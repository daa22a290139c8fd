//! One estimate scored against its ground truth, outside a batch: what the
//! commands `ape`, `rpe` ([`pose_error`]), `kitti` ([`kitti`]), `metrics`
//! ([`thesis_metrics`]) and `register` ([`register`]) compute and print. The
//! reading, association, registration and metrics themselves are `posetools`
//! ([`posetools::metrics`], [`posetools::register::presets`]); a batch's runs
//! are scored by [`crate::evaluate`] instead. Ground truth comes first, like evo.
//!
//! This module holds what the four share: how the two tracks are read and
//! associated ([`PairInput`]), the registration behind `--align`/`--robust`
//! ([`registration_method`]), the warning on a poor match ([`warn_sparse`]).
//! It depends on `posetools`, [`crate::track_file`] and [`crate::fsutil`],
//! never on the command line ([`crate::cli`] calls it).

use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{bail, Context};
use posetools::io::bag::Selection;
use posetools::io::Format;
use posetools::offset::{OffsetReport, OffsetSpec};
use posetools::register::presets::{Preset, RegistrationMethod};
use posetools::register::scale::Fit;
use posetools::sync::{SyncMethod, SyncOptions};
use posetools::track::Track;
use serde_json::json;

pub mod kitti;
pub mod pose_error;
pub mod register;
pub mod thesis_metrics;

/// How `kitti`, `metrics` and `register` read and associate the two tracks.
#[derive(Debug, Clone)]
pub struct PairInput {
    /// File format of both tracks (`None`: detect).
    pub format: Option<Format>,
    /// The ground truth's topic and transform in a recording.
    pub gt_selection: Selection,
    /// The estimate's topic and transform in a recording.
    pub est_selection: Selection,
    /// Time association.
    pub sync: SyncMethod,
    /// Largest time difference of a match (seconds).
    pub max_diff: f64,
    /// Added to the estimate's timestamps, or estimated.
    pub offset: OffsetSpec,
    /// KITTI ground truth: its times.txt.
    pub gt_times: Option<PathBuf>,
    /// KITTI estimate: its times.txt.
    pub est_times: Option<PathBuf>,
}

impl PairInput {
    /// The association options with the offset resolved on the two tracks
    /// (`auto`: [`posetools::offset::estimate`], Sim3 unless `fit` is SE3).
    pub fn sync_for(
        &self,
        gt: &Track,
        est: &Track,
        fit: Option<Fit>,
    ) -> anyhow::Result<(SyncOptions, OffsetReport)> {
        match self.offset {
            OffsetSpec::Fixed(v) => Ok((self.sync_with(v)?, OffsetReport::fixed(v))),
            OffsetSpec::Auto { max } => {
                let se3 = fit.is_some_and(|f| !f.with_scale);
                let e = posetools::offset::estimate(gt, est, max, !se3)?;
                Ok((self.sync_with(e.value)?, e.report()))
            }
        }
    }

    fn sync_with(&self, offset: f64) -> anyhow::Result<SyncOptions> {
        if !(self.max_diff.is_finite() && self.max_diff >= 0.0) {
            bail!("--max-diff must be a non-negative number of seconds");
        }
        Ok(SyncOptions {
            method: self.sync,
            max_diff: self.max_diff,
            offset,
            max_gap: None,
        })
    }

    /// Read the ground truth.
    pub fn read_gt(&self, path: &Path) -> anyhow::Result<Track> {
        crate::track_file::load(
            path,
            self.format,
            self.gt_times.as_deref(),
            &self.gt_selection,
        )
        .context("cannot read the ground-truth trajectory")
        .map(|l| l.track)
    }

    /// Read the estimate.
    pub fn read_est(&self, path: &Path) -> anyhow::Result<Track> {
        crate::track_file::load(
            path,
            self.format,
            self.est_times.as_deref(),
            &self.est_selection,
        )
        .context("cannot read the estimated trajectory")
        .map(|l| l.track)
    }
}

/// The registration behind `--align` (`fit`, `None` for `none`) and `--robust`
/// ([`RegistrationMethod::of`]).
pub fn registration_method(
    fit: Option<Fit>,
    robust: Option<Preset>,
    seed: u64,
) -> anyhow::Result<RegistrationMethod> {
    RegistrationMethod::of(fit, robust, seed)
        .context("--robust needs a registration: use --align se3 or sim3")
}

/// Print the association's warning when fewer than half of the estimate's
/// poses matched (a format or time-unit mix-up; see
/// [`posetools::sync::sparse_match_warning`]).
pub fn warn_sparse(matched: usize, n_matchable: usize, n_gt: usize, sync: &SyncOptions) {
    if let Some(w) = posetools::sync::sparse_match_warning(matched, n_matchable, n_gt, sync) {
        eprintln!("evalctl: warning: {w}");
    }
}

fn opt_json(v: Option<f64>) -> serde_json::Value {
    match v {
        Some(x) if x.is_finite() => json!(x),
        _ => serde_json::Value::Null,
    }
}

fn fmt_opt(v: Option<f64>, digits: usize) -> String {
    match v {
        Some(x) => format!("{x:.digits$}"),
        None => "–".into(),
    }
}

/// The table line of the time offset used (nothing for a given 0).
fn write_offset(out: &mut dyn Write, o: &OffsetReport) -> std::io::Result<()> {
    match (o.coarse, o.search) {
        (Some(c), Some(m)) => writeln!(
            out,
            "time offset {} s (auto within ±{m} s; coarse {c:.4} s by angular-speed correlation, \
             refined by the aligned ATE)",
            o.value
        ),
        _ if o.value != 0.0 => writeln!(out, "time offset {} s (given)", o.value),
        _ => Ok(()),
    }
}
