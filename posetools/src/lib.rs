//! # posetools — trajectory analysis for visual SLAM
//!
//! `posetools` is the analysis pillar of evalctl, usable on its own: it reads
//! trajectories (TUM, KITTI, EuRoC), brings an estimate and a ground truth into a
//! common time frame, registers them in space (SE3, Sim3, robust variants), and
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
//! - [`register`]: closed-form and robust registration.
//! - [`metrics`]: APE, RPE, KITTI, thesis metrics.
//! - [`stats`]: summary statistics of an error series.
//! - [`plot`]: PNG/SVG plots of tracks and error series.

pub mod io;
pub mod metrics;
pub mod plot;
pub mod register;
pub mod stats;
pub mod sync;
pub mod track;

pub use register::Sim3;
pub use track::Track;
