//! The track model: timestamped camera-to-world poses.
//!
//! A [`Track`] stores its poses as parallel arrays (structure of arrays): one
//! `f64` timestamp, one position and one unit quaternion per pose. This keeps a
//! million-pose track compact (~64 B per pose) and lets the metrics stream over
//! positions without touching orientations.
//!
//! Orientation is a Hamilton unit quaternion (nalgebra's `UnitQuaternion`), the
//! rotation from the camera frame to the world frame; files store it in
//! `qx qy qz qw` order (TUM convention).

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

use crate::mem;

/// One pose of a track: where the camera is (`position`, world frame) and how it
/// is oriented (`orientation`, camera-to-world).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    pub position: Vector3<f64>,
    pub orientation: UnitQuaternion<f64>,
}

impl Pose {
    /// The pose as a rigid transform camera → world.
    pub fn isometry(&self) -> Isometry3<f64> {
        Isometry3::from_parts(Translation3::from(self.position), self.orientation)
    }

    /// Build a pose from a rigid transform camera → world.
    pub fn from_isometry(iso: &Isometry3<f64>) -> Self {
        Pose {
            position: iso.translation.vector,
            orientation: iso.rotation,
        }
    }
}

/// A sequence of timestamped poses (camera-to-world), in file order.
///
/// Invariant: the three vectors have the same length. Timestamps are expected
/// to be non-decreasing (the readers enforce it and report duplicates).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Track {
    pub stamps: Vec<f64>,
    pub positions: Vec<Vector3<f64>>,
    pub orientations: Vec<UnitQuaternion<f64>>,
}

impl Track {
    /// An empty track.
    pub fn new() -> Self {
        Self::default()
    }

    /// An empty track with room for `n` poses.
    pub fn with_capacity(n: usize) -> Self {
        let t = Track {
            stamps: Vec::with_capacity(n),
            positions: Vec::with_capacity(n),
            orientations: Vec::with_capacity(n),
        };
        mem::advise_huge_pages(&t.stamps);
        mem::advise_huge_pages(&t.positions);
        mem::advise_huge_pages(&t.orientations);
        t
    }

    /// Append one pose.
    pub fn push(&mut self, stamp: f64, position: Vector3<f64>, orientation: UnitQuaternion<f64>) {
        self.stamps.push(stamp);
        self.positions.push(position);
        self.orientations.push(orientation);
    }

    /// Number of poses.
    pub fn len(&self) -> usize {
        self.stamps.len()
    }

    /// True when the track has no pose.
    pub fn is_empty(&self) -> bool {
        self.stamps.is_empty()
    }

    /// Pose `i` (panics when out of range, like slice indexing).
    pub fn pose(&self, i: usize) -> Pose {
        Pose {
            position: self.positions[i],
            orientation: self.orientations[i],
        }
    }

    /// The poses at the given indices, in that order (a sub-track).
    pub fn select(&self, indices: &[usize]) -> Track {
        let mut out = Track::with_capacity(indices.len());
        for &i in indices {
            out.push(self.stamps[i], self.positions[i], self.orientations[i]);
        }
        out
    }

    /// [`Track::select`] consuming the track: when the indices are strictly
    /// increasing (the usual case after association) the poses are compacted
    /// in place, without a second allocation.
    pub fn into_selected(mut self, indices: &[usize]) -> Track {
        let increasing = indices.windows(2).all(|w| w[0] < w[1])
            && indices.last().is_none_or(|&l| l < self.len());
        if !increasing {
            return self.select(indices);
        }
        if indices.len() == self.len() {
            // Strictly increasing, in range and as many as the poses: 0, 1, … n−1.
            return self;
        }
        for (k, &i) in indices.iter().enumerate() {
            self.stamps[k] = self.stamps[i];
            self.positions[k] = self.positions[i];
            self.orientations[k] = self.orientations[i];
        }
        let n = indices.len();
        self.stamps.truncate(n);
        self.positions.truncate(n);
        self.orientations.truncate(n);
        self
    }

    /// Duration from the first to the last timestamp (0 for fewer than 2 poses).
    pub fn duration(&self) -> f64 {
        match (self.stamps.first(), self.stamps.last()) {
            (Some(a), Some(b)) => b - a,
            _ => 0.0,
        }
    }

    /// Total path length: Σ ‖p_{i+1} − p_i‖ (metres).
    pub fn path_length(&self) -> f64 {
        self.positions
            .windows(2)
            .map(|w| (w[1] - w[0]).norm())
            .sum()
    }

    /// Cumulative distance travelled at every pose (starts at 0), as the KITTI
    /// devkit's `trajectoryDistances`.
    pub fn cumulative_distances(&self) -> Vec<f64> {
        let mut out = Vec::with_capacity(self.len());
        let mut acc = 0.0;
        for (i, p) in self.positions.iter().enumerate() {
            if i > 0 {
                acc += (p - self.positions[i - 1]).norm();
            }
            out.push(acc);
        }
        out
    }

    /// Add `offset` seconds to every timestamp.
    pub fn shift_time(&mut self, offset: f64) {
        for t in &mut self.stamps {
            *t += offset;
        }
    }

    /// Keep only the poses with `start <= t <= end` (either bound optional).
    pub fn crop(&self, start: Option<f64>, end: Option<f64>) -> Track {
        let keep: Vec<usize> = (0..self.len())
            .filter(|&i| {
                let t = self.stamps[i];
                start.is_none_or(|s| t >= s) && end.is_none_or(|e| t <= e)
            })
            .collect();
        self.select(&keep)
    }
}

impl Track {
    /// Resample at a constant `period` (seconds) from the first stamp to the
    /// last: positions linearly, orientations by slerp
    /// ([`interpolate_pose`]). Samples that fall inside a gap of
    /// more than `max_gap` seconds between two poses are skipped (never
    /// interpolate across a hole). Returns an empty track for `period <= 0`.
    pub fn resample(&self, period: f64, max_gap: Option<f64>) -> Track {
        let n = self.len();
        if n == 0 || !(period > 0.0 && period.is_finite()) {
            return Track::new();
        }
        let t0 = self.stamps[0];
        let t1 = self.stamps[n - 1];
        let count = ((t1 - t0) / period).floor() as usize + 1;
        let mut out = Track::with_capacity(count);
        let mut i = 0;
        for k in 0..count {
            // t0 + k·period (not an accumulated sum: no drift over long tracks).
            let t = t0 + k as f64 * period;
            while i + 1 < n && self.stamps[i + 1] < t {
                i += 1;
            }
            if i + 1 >= n {
                out.push(t, self.positions[n - 1], self.orientations[n - 1]);
                continue;
            }
            let dt = self.stamps[i + 1] - self.stamps[i];
            let frac = if dt > 0.0 {
                ((t - self.stamps[i]) / dt).clamp(0.0, 1.0)
            } else {
                0.0
            };
            if frac > 0.0 && frac < 1.0 && max_gap.is_some_and(|g| dt > g) {
                continue;
            }
            let (p, q) = interpolate_pose(self, i, frac);
            out.push(t, p, q);
        }
        out
    }

    /// A deterministic synthetic camera track for tests and benchmarks: `n`
    /// poses at `rate_hz`, starting at `t0`, a smooth Lissajous-like path
    /// (metres) with a slow random walk, and orientations turning smoothly
    /// (yaw following the motion, small roll/pitch wobble). Same seed, same track.
    pub fn synthetic(n: usize, rate_hz: f64, t0: f64, seed: u64) -> Track {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let (a, b, c) = (
            rng.random_range(1.0..3.0),
            rng.random_range(1.0..3.0),
            rng.random_range(0.2..0.6),
        );
        let mut walk = Vector3::zeros();
        let mut t = Track::with_capacity(n);
        for k in 0..n {
            let s = k as f64 / rate_hz;
            walk += Vector3::new(
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
            ) * 1e-4;
            let p = Vector3::new(
                a * (0.05 * s).sin(),
                b * (0.037 * s).cos(),
                1.5 + c * (0.021 * s).sin(),
            ) + walk;
            let q = UnitQuaternion::from_euler_angles(
                0.1 * (0.3 * s).sin(),
                0.08 * (0.23 * s).cos(),
                0.05 * s,
            );
            t.push(t0 + s, p, q);
        }
        t
    }
}

/// Spherical linear interpolation on the shorter arc.
pub fn slerp(a: &UnitQuaternion<f64>, b: &UnitQuaternion<f64>, t: f64) -> UnitQuaternion<f64> {
    let qa = a.quaternion().coords;
    let mut qb = b.quaternion().coords;
    let mut dot = qa.dot(&qb);
    if dot < 0.0 {
        qb = -qb;
        dot = -dot;
    }
    let v = if dot > 0.999_999_999 {
        qa + (qb - qa) * t // nearly equal: linear, renormalised below
    } else {
        let theta = dot.min(1.0).acos();
        let s = theta.sin();
        qa * (((1.0 - t) * theta).sin() / s) + qb * ((t * theta).sin() / s)
    };
    UnitQuaternion::from_quaternion(nalgebra::Quaternion::from(v))
}

/// Interpolate `track` between poses `i` and `i+1` at fraction `frac` ∈ [0, 1]:
/// `p = p_i + frac·(p_{i+1} − p_i)` (evo's formula) and slerp for the orientation.
pub fn interpolate_pose(track: &Track, i: usize, frac: f64) -> (Vector3<f64>, UnitQuaternion<f64>) {
    let p0 = track.positions[i];
    let p1 = track.positions[i + 1];
    let p = p0 + (p1 - p0) * frac;
    (
        p,
        slerp(&track.orientations[i], &track.orientations[i + 1], frac),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line_track(n: usize, step: f64) -> Track {
        let mut t = Track::new();
        for i in 0..n {
            t.push(
                i as f64 * 0.1,
                Vector3::new(i as f64 * step, 0.0, 0.0),
                UnitQuaternion::identity(),
            );
        }
        t
    }

    #[test]
    fn path_length_and_cumulative_distances() {
        let t = line_track(5, 0.5);
        assert!((t.path_length() - 2.0).abs() < 1e-12);
        assert_eq!(t.cumulative_distances(), vec![0.0, 0.5, 1.0, 1.5, 2.0]);
        assert!((t.duration() - 0.4).abs() < 1e-12);
    }

    #[test]
    fn crop_keeps_inclusive_window() {
        let t = line_track(10, 1.0);
        let c = t.crop(Some(0.2), Some(0.5));
        assert_eq!(c.len(), 4);
        assert!((c.stamps[0] - 0.2).abs() < 1e-12);
    }

    #[test]
    fn resample_at_constant_period_skips_gaps() {
        let mut t = Track::new();
        for (s, x) in [
            (0.0, 0.0),
            (1.0, 1.0),
            (2.0, 2.0),
            (10.0, 10.0),
            (11.0, 11.0),
        ] {
            t.push(s, Vector3::new(x, 0.0, 0.0), UnitQuaternion::identity());
        }
        let r = t.resample(0.5, Some(2.0));
        // 0, 0.5, ..., 2.0 then 10.0, 10.5, 11.0; 2.5..9.5 lie in the 8 s gap.
        assert_eq!(r.stamps, vec![0.0, 0.5, 1.0, 1.5, 2.0, 10.0, 10.5, 11.0]);
        assert!((r.positions[1].x - 0.5).abs() < 1e-12);
        assert!((r.positions[6].x - 10.5).abs() < 1e-12);
        assert_eq!(t.resample(0.5, None).len(), 23);
        assert!(t.resample(0.0, None).is_empty());
    }

    #[test]
    fn into_selected_equals_select() {
        let t = Track::synthetic(50, 10.0, 0.0, 9);
        let all: Vec<usize> = (0..50).collect();
        let but_last: Vec<usize> = (0..49).collect();
        for idx in [
            vec![0, 3, 7, 49],
            vec![5, 5, 2],
            vec![],
            all,
            but_last,
            vec![1, 0],
        ] {
            assert_eq!(t.clone().into_selected(&idx), t.select(&idx));
        }
    }

    #[test]
    fn synthetic_is_deterministic() {
        let a = Track::synthetic(100, 30.0, 5.0, 1);
        assert_eq!(a, Track::synthetic(100, 30.0, 5.0, 1));
        assert_ne!(a, Track::synthetic(100, 30.0, 5.0, 2));
        assert!((a.stamps[99] - (5.0 + 99.0 / 30.0)).abs() < 1e-12);
    }
}
