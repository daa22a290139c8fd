//! Building a track row by row with the rules every reader shares: time
//! never goes backwards, a quaternion has a norm; non-unit quaternions and
//! duplicate stamps are accepted and reported once per kind.

use nalgebra::{Quaternion, UnitQuaternion, Vector3};

use super::error::RowError;
use super::format::Format;
use super::loaded::{Loaded, Warning, QUAT_NORM_TOL};
use crate::track::Track;

/// Builds a [`Track`] row by row, enforcing the shared rules (time order,
/// quaternion validity) and collecting warnings.
pub(crate) struct TrackBuilder {
    pub track: Track,
    prev_stamp: f64,
    prev_line: usize,
    non_unit: Option<(usize, usize, f64)>,
    duplicates: Option<(usize, usize, f64)>,
}

impl TrackBuilder {
    pub fn with_capacity(n: usize) -> Self {
        TrackBuilder {
            track: Track::with_capacity(n),
            prev_stamp: f64::NEG_INFINITY,
            prev_line: 0,
            non_unit: None,
            duplicates: None,
        }
    }

    /// Append a row; `q` is `(w, x, y, z)` as read (any norm).
    #[inline]
    pub fn push(
        &mut self,
        line: usize,
        stamp: f64,
        p: Vector3<f64>,
        q: Quaternion<f64>,
    ) -> Result<(), RowError> {
        if stamp < self.prev_stamp {
            return Err(RowError::TimeBackwards {
                stamp,
                previous: self.prev_stamp,
                previous_line: self.prev_line,
            });
        }
        if stamp == self.prev_stamp {
            let d = self.duplicates.get_or_insert((0, line, stamp));
            d.0 += 1;
        }
        let norm = q.norm();
        if norm <= 1e-12 {
            return Err(RowError::ZeroQuaternion);
        }
        let dev = (norm - 1.0).abs();
        if dev > QUAT_NORM_TOL {
            let w = self.non_unit.get_or_insert((0, line, 0.0));
            w.0 += 1;
            w.2 = w.2.max(dev);
        }
        self.prev_stamp = stamp;
        self.prev_line = line;
        self.track
            .push(stamp, p, UnitQuaternion::new_unchecked(q / norm));
        Ok(())
    }

    pub fn finish(self, format: Format) -> Loaded {
        let mut warnings = Vec::new();
        if let Some((count, first_line, max_deviation)) = self.non_unit {
            warnings.push(Warning::NonUnitQuaternions {
                count,
                first_line,
                max_deviation,
            });
        }
        if let Some((count, first_line, stamp)) = self.duplicates {
            warnings.push(Warning::DuplicateTimestamps {
                count,
                first_line,
                stamp,
            });
        }
        Loaded {
            track: self.track,
            format,
            warnings,
        }
    }
}
