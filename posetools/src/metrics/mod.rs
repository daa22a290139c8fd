//! Error metrics: each metric's exact definition is written next to its code.

pub mod kitti;
pub mod thesis;
