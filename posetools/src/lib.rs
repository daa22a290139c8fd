//! # posetools — trajectory analysis for visual SLAM
//!
//! `posetools` is the analysis pillar of evalctl, usable on its own: it reads
//! trajectories (TUM, KITTI, EuRoC; topics of ROS 1/ROS 2 bags and MCAP
//! files), brings an estimate and a ground truth into a common time frame, registers them in space (SE3, Sim3, robust variants), and
//! measures errors (APE, RPE, the KITTI segment metric, the thesis metrics M1–M6).
//!
//! It is a pure library: no async runtime, no containers, no network — computation
//! and file I/O only. The orchestrator (`evalctl`) calls it; it never calls back.
//!
//! ## Conventions
//! - A [`track::Track`] is a sequence of timestamped poses, camera-to-world,
//!   position + unit Hamilton quaternion (`qx qy qz qw` order in files, TUM convention).
//! - Times are seconds (`f64`). Lengths are metres.
//! - A registration maps the *estimate* onto the *ground truth*:
//!   `p_gt ≈ s · R · p_est + t`.
//!
//! ## Modules
//! - [`track`]: the track model and its transformations.
//! - [`io`]: one file per format, plus detection by content.
//! - [`sync`]: association by nearest timestamp, one-to-one, interpolation.
//! - [`offset`]: automatic time offset (angular-speed correlation + aligned ATE).
//! - [`register`]: closed-form and robust registration.
//! - [`metrics`]: APE, RPE, KITTI, thesis metrics.
//! - [`stats`]: summary statistics of an error series.
//! - [`significance`]: bootstrap CIs, Mann–Whitney U, Wilcoxon, Holm (rankings with confidence).
//! - [`plot`]: PNG/SVG plots of tracks and error series.
//! - `mem`: huge-page hints for the large vectors of million-pose tracks,
//!   where a once-per-process probe finds huge pages cheap.
//! - [`par`]: fork–join of the elementwise steps of large tracks (bit-identical to sequential).
//!
//! ## An evaluation in five lines (what `evalctl ape` does)
//! ```no_run
//! use posetools::{io, metrics, register::align::AlignMode};
//! let gt = io::read("groundtruth.txt".as_ref(), None)?.track;
//! let est = io::read("poses.txt".as_ref(), None)?.track;
//! let opts = metrics::PrepareOptions { align: AlignMode::Sim3, ..Default::default() };
//! let prepared = metrics::prepare_owned(gt, est, &opts)?;          // crop → sync → align
//! let ape = metrics::ape::ape(&prepared.association, metrics::PoseRelation::Trans)?;
//! println!("ATE rmse {:.4} m over {} pairs", ape.stats.rmse, ape.stats.n);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! ## evo compatibility
//! Association, alignment, APE and RPE follow evo 1.38.1 exactly (the same
//! floating-point order where it decides a match, e.g. the time association),
//! and the TUM benchmark scripts where asked (`SyncMethod::OneToOne`,
//! `metrics::rpe::tum_fixed_delta`): every expressible row of the shared
//! reference table is reproduced to 1e-6 (`metrics::reference_tests`). Where we
//! differ on purpose, the module says so: [`sync`] (interpolation never crosses
//! ground-truth gaps), [`register::align`] (scale-only reports the applied
//! transform), [`io`] (timestamps must not go backwards), [`metrics::rpe`]
//! (a seconds delta, which evo lacks).

pub mod io;
mod mem;
pub mod metrics;
pub mod offset;
pub mod par;
pub mod plot;
pub mod register;
pub mod significance;
pub mod stats;
pub mod sync;
pub mod track;
pub mod transform;

pub use register::Sim3;
pub use track::Track;
