//! The trajectory file formats posetools reads, by name.

use serde::{Deserialize, Serialize};

/// A trajectory file format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Format {
    Tum,
    Kitti,
    Euroc,
    /// ROS 1 bag.
    Bag,
    /// ROS 2 bag (folder, `.db3` or `.mcap` storage).
    Bag2,
    /// Standalone MCAP.
    Mcap,
}

impl Format {
    /// Lower-case name (`tum`, `kitti`, `euroc`).
    pub fn name(self) -> &'static str {
        match self {
            Format::Tum => "tum",
            Format::Kitti => "kitti",
            Format::Euroc => "euroc",
            Format::Bag => "bag",
            Format::Bag2 => "bag2",
            Format::Mcap => "mcap",
        }
    }

    /// A recording (bag, bag2, mcap) rather than a text track.
    pub fn is_recording(self) -> bool {
        matches!(self, Format::Bag | Format::Bag2 | Format::Mcap)
    }
}

impl std::fmt::Display for Format {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}
