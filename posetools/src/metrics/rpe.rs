//! Relative pose error (RPE), as evo's `metrics.RPE`, and the TUM benchmark's
//! `evaluate_rpe.py --fixed_delta`.
//!
//! ## evo semantics ([`rpe`])
//! On the synchronised, aligned pairs, select index pairs `(i, j)` from the
//! estimate's poses (or the reference's with `pairs_from_reference`), then
//! `E = (Qᵢ⁻¹Qⱼ)⁻¹ (Pᵢ⁻¹Pⱼ)` and the error is the [`PoseRelation`] scalar of E
//! (`point-distance`: |‖qᵢ − qⱼ‖ − ‖pᵢ − pⱼ‖|). Pair selection, exactly
//! `evo.core.filters` with `tol = delta · rel_tol` (`--delta_tol`, default 0.1):
//!
//! | unit | consecutive | all pairs |
//! |---|---|---|
//! | frames | `ids = 0, d, 2d, …`, pairs of neighbours | `(i, i + d)` for every i |
//! | metres | `ids` = pose 0, then every pose where the path travelled since the previous id reaches `delta`; pairs of neighbours | for each i, the first j > i whose path distance `D_j − D_i` is closest to delta, kept if within tol |
//! | degrees / radians | accumulate the angle between consecutive poses from a start index; when it reaches delta, pair (start, current) and restart there | every (i, j>i) whose direct relative angle is within [delta − tol, delta + tol] |
//! | seconds (not in evo) | as metres, with time instead of path length | as metres, with time |
//!
//! evo's all-pairs searches are O(n²) numpy loops; here metres/seconds use a
//! binary search on the (monotone) cumulative series, and angles compare
//! `|qᵢ·qⱼ|` with `cos(bound/2)` (no trigonometry per pair), computing the exact
//! angle only near the bounds, so the accepted pairs are the same.
//!
//! ## TUM `evaluate_rpe.py --fixed_delta` ([`tum_fixed_delta`])
//! Works on the raw estimate (no association, no alignment): for every estimate
//! pose i, j = `find_closest_index(index, index[i] + delta)` on the estimate's
//! time / path length / accumulated angle / frame index (the script's own
//! binary search, reproduced), pairs with `j` = the last pose dropped; each
//! stamp is matched to the closest ground-truth stamp, the pair dropped if
//! either is more than 2 × the median GT interval away; the error
//! `(Eᵢ⁻¹Eⱼ)⁻¹(Gᵢ⁻¹Gⱼ)` gives a translation (‖t‖) and rotation
//! (arccos((tr R − 1)/2)) error per pair. `--max_pairs` sampling is random in
//! the script and not reproduced (every pair is used, as `--max_pairs 0`).

use nalgebra::Isometry3;
use serde::{Deserialize, Serialize};

use super::{rotation_angle, ErrorSeries, MetricError, PoseRelation};
use crate::sync::Association;
use crate::track::Track;

/// The unit of an RPE delta.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum DeltaUnit {
    Frames,
    Meters,
    Seconds,
    Degrees,
    Radians,
}

/// Options of [`rpe`] (evo defaults: delta 1 frame, consecutive, tol 0.1).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RpeOptions {
    pub delta: f64,
    pub unit: DeltaUnit,
    pub all_pairs: bool,
    pub pairs_from_reference: bool,
    /// Relative tolerance (evo `--delta_tol`): tol = delta · rel_tol.
    pub rel_tol: f64,
    pub relation: PoseRelation,
}

impl Default for RpeOptions {
    fn default() -> Self {
        RpeOptions {
            delta: 1.0,
            unit: DeltaUnit::Frames,
            all_pairs: false,
            pairs_from_reference: false,
            rel_tol: 0.1,
            relation: PoseRelation::Trans,
        }
    }
}

/// Index pairs of `track` for a delta (evo `id_pairs_from_delta`).
pub fn id_pairs(
    track: &Track,
    delta: f64,
    unit: DeltaUnit,
    rel_tol: f64,
    all_pairs: bool,
) -> Result<Vec<(usize, usize)>, MetricError> {
    if !(delta.is_finite() && delta >= 0.0) {
        return Err(MetricError::Pairs(format!(
            "delta must be a positive number, got {delta}"
        )));
    }
    let n = track.len();
    let pairs = match unit {
        DeltaUnit::Frames => {
            if delta.fract() != 0.0 || delta < 1.0 {
                return Err(MetricError::Pairs(format!(
                    "delta must be a positive integer for unit frames, got {delta}"
                )));
            }
            let d = delta as usize;
            if all_pairs {
                (0..n).filter(|i| i + d < n).map(|i| (i, i + d)).collect()
            } else {
                let ids: Vec<usize> = (0..n).step_by(d).collect();
                ids.windows(2).map(|w| (w[0], w[1])).collect()
            }
        }
        DeltaUnit::Meters => {
            let steps: Vec<f64> = track
                .positions
                .windows(2)
                .map(|w| (w[0] - w[1]).norm())
                .collect();
            accumulated_pairs(&steps, delta, delta * rel_tol, all_pairs)
        }
        DeltaUnit::Seconds => {
            let steps: Vec<f64> = track.stamps.windows(2).map(|w| w[1] - w[0]).collect();
            accumulated_pairs(&steps, delta, delta * rel_tol, all_pairs)
        }
        DeltaUnit::Degrees | DeltaUnit::Radians => {
            let degrees = unit == DeltaUnit::Degrees;
            let bound = if degrees { 180.0 } else { std::f64::consts::PI };
            if delta > bound {
                return Err(MetricError::Pairs(format!(
                    "delta angle must be within [0, {bound}]"
                )));
            }
            angle_pairs(track, delta, delta * rel_tol, degrees, all_pairs)
        }
    };
    if pairs.is_empty() {
        return Err(MetricError::Pairs(format!(
            "delta = {delta} ({unit:?}) produced an empty index list among {n} poses - \
             try lower values or a less strict tolerance"
        )));
    }
    Ok(pairs)
}

/// evo `filter_pairs_by_path` on a generic per-step increment (path length or time).
fn accumulated_pairs(steps: &[f64], delta: f64, tol: f64, all_pairs: bool) -> Vec<(usize, usize)> {
    let n = steps.len() + 1;
    if all_pairs {
        // geometry.accumulated_distances: [0, cumsum(steps)]
        let mut acc = Vec::with_capacity(n);
        let mut s = 0.0;
        acc.push(0.0);
        for d in steps {
            s += d;
            acc.push(s);
        }
        let mut out = Vec::new();
        for i in 0..n.saturating_sub(1) {
            let base = acc[i];
            let tail = &acc[i + 1..];
            // distances_from_here = acc[j] - acc[i]; argmin |x - delta| (first on ties).
            let k = tail.partition_point(|&x| (x - base) < delta);
            let v = |j: usize| ((tail[j] - base) - delta).abs();
            let mut best = if k == 0 {
                0
            } else if k == tail.len() || v(k - 1) <= v(k) {
                k - 1
            } else {
                k
            };
            while best > 0 && v(best - 1) == v(best) {
                best -= 1;
            }
            if v(best) > tol {
                continue;
            }
            out.push((i, best + i + 1));
        }
        out
    } else {
        // evo 1.38.1: the first pose is always an id; then every pose where the
        // path since the previous id reaches delta.
        let mut ids = vec![0];
        let mut current = 0.0;
        for (k, d) in steps.iter().enumerate() {
            current += d;
            if current >= delta {
                ids.push(k + 1);
                current = 0.0;
            }
        }
        ids.windows(2).map(|w| (w[0], w[1])).collect()
    }
}

/// evo `filter_pairs_by_angle`.
fn angle_pairs(
    track: &Track,
    delta: f64,
    tol: f64,
    degrees: bool,
    all_pairs: bool,
) -> Vec<(usize, usize)> {
    let q = &track.orientations;
    let n = q.len();
    if all_pairs {
        let (delta, tol) = if degrees {
            (delta.to_radians(), tol.to_radians())
        } else {
            (delta, tol)
        };
        let upper = delta + tol;
        let lower = delta - tol;
        // angle = 2·acos(|dot|) is decreasing in |dot|: lower ≤ angle ≤ upper ⇔
        // cos(upper/2) ≤ |dot| ≤ cos(lower/2). Near the bounds we compute the
        // angle exactly as evo does (rotation vector norm).
        let c_hi = if lower <= 0.0 {
            1.0
        } else {
            (lower / 2.0).cos()
        };
        let c_lo = if upper >= std::f64::consts::PI {
            0.0
        } else {
            (upper / 2.0).cos()
        };
        const MARGIN: f64 = 1e-9;
        let coords: Vec<[f64; 4]> = q
            .iter()
            .map(|u| {
                let c = u.quaternion().coords;
                [c[0], c[1], c[2], c[3]]
            })
            .collect();
        let mut out = Vec::new();
        for i in 0..n.saturating_sub(1) {
            let a = coords[i];
            for (off, b) in coords[i + 1..].iter().enumerate() {
                let dot = (a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]).abs();
                let inside = if dot > c_lo + MARGIN && dot < c_hi - MARGIN {
                    true
                } else if dot < c_lo - MARGIN || dot > c_hi + MARGIN {
                    false
                } else {
                    let j = i + 1 + off;
                    let ang = rotation_angle(&(q[i].inverse() * q[j]));
                    lower <= ang && ang <= upper
                };
                if inside {
                    out.push((i, i + 1 + off));
                }
            }
        }
        out
    } else {
        // evo accumulates the consecutive angles in radians and compares with
        // the delta converted to radians.
        let delta = if degrees { delta.to_radians() } else { delta };
        let mut out = Vec::new();
        let mut acc = 0.0;
        let mut start = 0;
        for i in 0..n.saturating_sub(1) {
            acc += rotation_angle(&(q[i].inverse() * q[i + 1]));
            if acc >= delta {
                out.push((start, i + 1));
                acc = 0.0;
                start = i + 1;
            }
        }
        out
    }
}

/// The RPE error of one pair (see the module docs).
#[inline]
fn pair_error(r: &Track, e: &Track, i: usize, j: usize, relation: PoseRelation) -> f64 {
    if relation == PoseRelation::PointDistance {
        let dr = (r.positions[i] - r.positions[j]).norm();
        let de = (e.positions[i] - e.positions[j]).norm();
        return (dr - de).abs();
    }
    let q_rel: Isometry3<f64> = r.pose(i).isometry().inverse() * r.pose(j).isometry();
    let p_rel: Isometry3<f64> = e.pose(i).isometry().inverse() * e.pose(j).isometry();
    let err = q_rel.inverse() * p_rel;
    relation.of_error_pose(&err)
}

/// RPE with evo's semantics on a synchronised, aligned association.
pub fn rpe(
    assoc: &Association,
    opts: &RpeOptions,
) -> Result<(ErrorSeries, Vec<(usize, usize)>), MetricError> {
    let r = &assoc.reference;
    let e = &assoc.estimate;
    let source = if opts.pairs_from_reference { r } else { e };
    let pairs = id_pairs(source, opts.delta, opts.unit, opts.rel_tol, opts.all_pairs)?;
    let errors: Vec<f64> = pairs
        .iter()
        .map(|&(i, j)| pair_error(r, e, i, j, opts.relation))
        .collect();
    Ok((ErrorSeries::new(errors)?, pairs))
}

/// Result of [`tum_fixed_delta`]: translation errors (m) and rotation errors (rad).
#[derive(Debug, Clone, PartialEq)]
pub struct TumRpe {
    pub trans: ErrorSeries,
    pub rot: ErrorSeries,
    /// (est i, est j, gt i, gt j) per compared pair.
    pub pairs: Vec<(usize, usize, usize, usize)>,
}

/// `evaluate_rpe.py`'s `find_closest_index` (a bisection that remembers the
/// best element it visited) — reproduced because it is what the script uses.
fn find_closest_index(l: &[f64], t: f64) -> usize {
    let mut beginning = 0usize;
    let mut difference = (l[0] - t).abs();
    let mut best = 0usize;
    let mut end = l.len();
    while beginning < end {
        let middle = (end + beginning) / 2;
        if (l[middle] - t).abs() < difference {
            difference = (l[middle] - t).abs();
            best = middle;
        }
        if t == l[middle] {
            return middle;
        } else if l[middle] > t {
            end = middle;
        } else {
            beginning = middle + 1;
        }
    }
    best
}

/// The TUM benchmark's `evaluate_rpe.py --fixed_delta --max_pairs 0` (see the module docs).
/// `scale` multiplies the estimate's relative translations (the script's `--scale`).
pub fn tum_fixed_delta(
    gt: &Track,
    est: &Track,
    delta: f64,
    unit: DeltaUnit,
    offset: f64,
    scale: f64,
) -> Result<TumRpe, MetricError> {
    let n = est.len();
    if n < 2 || gt.len() < 2 {
        return Err(MetricError::Pairs(
            "evaluate_rpe needs at least 2 poses in each track".into(),
        ));
    }
    let iso = |t: &Track, k: usize| t.pose(k).isometry();
    // The script's ominus(a, b) = inv(a)·b; motion_k = ominus(T_{k+1}, T_k).
    let index: Vec<f64> = match unit {
        DeltaUnit::Seconds => est.stamps.clone(),
        DeltaUnit::Frames => (0..n).map(|k| k as f64).collect(),
        DeltaUnit::Meters | DeltaUnit::Degrees | DeltaUnit::Radians => {
            let mut acc = vec![0.0];
            let mut sum = 0.0;
            for k in 0..n - 1 {
                let m = iso(est, k + 1).inverse() * iso(est, k);
                sum += match unit {
                    DeltaUnit::Meters => m.translation.vector.norm(),
                    DeltaUnit::Degrees => tum_angle(&m) * (180.0 / std::f64::consts::PI),
                    _ => tum_angle(&m),
                };
                acc.push(sum);
            }
            acc
        }
    };
    let mut pairs = Vec::new();
    for i in 0..n {
        let j = find_closest_index(&index, index[i] + delta);
        if j != n - 1 {
            pairs.push((i, j));
        }
    }
    let mut intervals: Vec<f64> = gt.stamps.windows(2).map(|w| w[1] - w[0]).collect();
    let gt_max_dt = 2.0 * crate::stats::median(&intervals);
    intervals.clear();
    let mut trans = Vec::new();
    let mut rot = Vec::new();
    let mut used = Vec::new();
    for (i, j) in pairs {
        let (s0, s1) = (est.stamps[i], est.stamps[j]);
        let g0 = find_closest_index(&gt.stamps, s0 + offset);
        let g1 = find_closest_index(&gt.stamps, s1 + offset);
        if (gt.stamps[g0] - (s0 + offset)).abs() > gt_max_dt
            || (gt.stamps[g1] - (s1 + offset)).abs() > gt_max_dt
        {
            continue;
        }
        let mut de = iso(est, j).inverse() * iso(est, i);
        de.translation.vector *= scale;
        let dg = iso(gt, g1).inverse() * iso(gt, g0);
        let err = de.inverse() * dg;
        trans.push(err.translation.vector.norm());
        rot.push(tum_angle(&err));
        used.push((i, j, g0, g1));
    }
    if trans.len() < 2 {
        return Err(MetricError::Pairs(
            "couldn't find matching timestamp pairs between ground truth and estimate".into(),
        ));
    }
    Ok(TumRpe {
        trans: ErrorSeries::new(trans)?,
        rot: ErrorSeries::new(rot)?,
        pairs: used,
    })
}

/// The script's `compute_angle`: arccos(clamp((trace(R) − 1) / 2)).
fn tum_angle(m: &Isometry3<f64>) -> f64 {
    let r = m.rotation.to_rotation_matrix();
    let tr = r.matrix().trace();
    ((tr - 1.0) / 2.0).clamp(-1.0, 1.0).acos()
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{UnitQuaternion, Vector3};

    fn line(n: usize) -> Track {
        let mut t = Track::new();
        for i in 0..n {
            t.push(
                i as f64,
                Vector3::new(i as f64 * 0.5, 0.0, 0.0),
                UnitQuaternion::from_euler_angles(0.0, 0.0, (i as f64 * 4.0).to_radians()),
            );
        }
        t
    }

    #[test]
    fn frame_pairs_consecutive_and_all() {
        let t = line(7);
        assert_eq!(
            id_pairs(&t, 2.0, DeltaUnit::Frames, 0.1, false).expect("pairs"),
            vec![(0, 2), (2, 4), (4, 6)]
        );
        assert_eq!(
            id_pairs(&t, 5.0, DeltaUnit::Frames, 0.1, true).expect("pairs"),
            vec![(0, 5), (1, 6)]
        );
        assert!(id_pairs(&t, 1.5, DeltaUnit::Frames, 0.1, false).is_err());
    }

    #[test]
    fn metre_pairs_follow_evo() {
        let t = line(9); // 0.5 m steps
                         // consecutive: 0, then ids where the accumulated path reaches 1 m: 2, 4, 6, 8
        assert_eq!(
            id_pairs(&t, 1.0, DeltaUnit::Meters, 0.1, false).expect("pairs"),
            vec![(0, 2), (2, 4), (4, 6), (6, 8)]
        );
        let all = id_pairs(&t, 1.0, DeltaUnit::Meters, 0.1, true).expect("pairs");
        assert_eq!(all.len(), 7);
        assert_eq!(all[0], (0, 2));
    }

    #[test]
    fn angle_pairs_follow_evo() {
        let t = line(10); // 4° per step
        assert_eq!(
            id_pairs(&t, 7.9, DeltaUnit::Degrees, 0.1, false).expect("pairs"),
            vec![(0, 2), (2, 4), (4, 6), (6, 8)]
        );
        let all = id_pairs(&t, 8.0, DeltaUnit::Degrees, 0.1, true).expect("pairs");
        assert_eq!(all, (0..8).map(|i| (i, i + 2)).collect::<Vec<_>>());
    }

    #[test]
    fn closest_index_like_the_script() {
        let l = [0.0, 1.0, 2.0, 3.0];
        assert_eq!(find_closest_index(&l, 1.4), 1);
        assert_eq!(find_closest_index(&l, 1.6), 2);
        assert_eq!(find_closest_index(&l, 9.0), 3);
        assert_eq!(find_closest_index(&l, -1.0), 0);
    }
}
