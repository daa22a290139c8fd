//! Time synchronisation of an estimate against a ground truth.
//!
//! Every method produces an [`Association`]: two tracks of equal length, pair
//! `k` being ground-truth pose `reference[k]` and estimate pose `estimate[k]`,
//! plus the indices they came from. An `offset` (seconds) is added to the
//! estimate's stamps *for matching only*; the returned estimate keeps its own
//! stamps (as evo does).
//!
//! ## Methods
//! - [`SyncMethod::Nearest`] — **exactly evo's `sync.associate_trajectories`**
//!   (`matching_time_indices`): take the track with fewer poses (the estimate
//!   when both have the same count); for each of its stamps `s`, the pose of the
//!   other track with the smallest `|t_other + off − s|` is its match if that
//!   difference is `≤ max_diff` (evo 1.38.1's binary-search path: ties between
//!   two neighbours go to the earlier stamp, among equal stamps to the last).
//!   Several poses of the shorter track may share one pose of the longer one.
//!   `off` is `+offset` on the estimate's side, `−offset` on the ground truth's,
//!   with the same floating-point operations as evo (the shifted array is
//!   computed first, then the difference), so match counts agree exactly.
//!   O((n + m) log m), like evo 1.38.1 for sorted stamps.
//! - [`SyncMethod::OneToOne`] — the TUM benchmark's `associate.py` (used by
//!   `evaluate_ate.py`): all pairs with `|t_gt − (t_est + offset)| < max_diff`
//!   (strict), sorted by `(|dt|, t_gt, t_est)`, taken greedily so that each
//!   pose is used at most once; pairs are returned in ground-truth order.
//!   Difference: associate.py keys poses by timestamp in a dict, so duplicate
//!   stamps collapse to the last row; we keep every row.
//! - [`SyncMethod::Interpolate`] — the estimate poses that evo's nearest rule
//!   would match (a ground-truth stamp within `max_diff`) are kept, and the
//!   ground truth is *interpolated* at `t_est + offset`: positions linearly,
//!   orientations by slerp — the same as evo's `--sync_method interpolation`
//!   when the ground truth is the denser track (the usual case; evo
//!   interpolates whichever track is denser, we always interpolate the ground
//!   truth, the thesis's choice, ch. 7.1). In addition, an estimate whose
//!   bracketing ground-truth poses are more than `max_gap` apart is dropped: we
//!   never interpolate across a gap in the ground truth (evo does). A stamp
//!   just outside the ground truth's span (by at most `max_diff`) takes the
//!   first/last pose, as evo's `interpolate(extrapolate=False)` clamps.

use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::par;
use crate::track::Track;
// Pose interpolation lives with the track model; re-exported for existing callers.
pub use crate::track::{interpolate_pose, slerp};

/// How to pair estimate poses with ground-truth poses (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum SyncMethod {
    /// evo's nearest-timestamp association (default).
    #[default]
    Nearest,
    /// TUM `associate.py`: greedy, each pose used once.
    OneToOne,
    /// Interpolate the ground truth at the estimate's stamps.
    Interpolate,
}

/// The default association tolerance, as evo's `--t_max_diff` (seconds).
pub const DEFAULT_MAX_DIFF: f64 = 0.01;

/// Options of [`associate`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SyncOptions {
    pub method: SyncMethod,
    /// Largest accepted |Δt| between matched stamps (seconds).
    pub max_diff: f64,
    /// Added to the estimate's stamps before matching (seconds).
    pub offset: f64,
    /// Interpolation only: largest ground-truth gap to interpolate across
    /// (seconds). `None`: 4 × the median ground-truth sampling interval.
    pub max_gap: Option<f64>,
}

impl Default for SyncOptions {
    fn default() -> Self {
        SyncOptions {
            method: SyncMethod::Nearest,
            max_diff: DEFAULT_MAX_DIFF,
            offset: 0.0,
            max_gap: None,
        }
    }
}

/// The result of a synchronisation: matched pose pairs.
///
/// Invariant: `reference`, `estimate`, `reference_indices`, `estimate_indices`
/// have the same length, in pair order (see each method for the order).
#[derive(Debug, Clone, PartialEq)]
pub struct Association {
    /// Ground-truth pose of each pair (interpolated for [`SyncMethod::Interpolate`];
    /// its stamp is then `t_est + offset`).
    pub reference: Track,
    /// Estimate pose of each pair, with the estimate's own stamps.
    pub estimate: Track,
    /// Index into the ground truth of each pair (for interpolation: the pose at
    /// or before the interpolated stamp).
    pub reference_indices: Vec<usize>,
    /// Index into the estimate of each pair.
    pub estimate_indices: Vec<usize>,
    /// The options used.
    pub options: SyncOptions,
}

impl Association {
    /// Number of matched pairs.
    pub fn len(&self) -> usize {
        self.estimate_indices.len()
    }

    /// True when nothing matched (never returned by [`associate`], which errs instead).
    pub fn is_empty(&self) -> bool {
        self.estimate_indices.is_empty()
    }

    /// Keep only the pairs at the given positions (e.g. a time window or the
    /// first N), in that order.
    pub fn select(&self, keep: &[usize]) -> Association {
        Association {
            reference: self.reference.select(keep),
            estimate: self.estimate.select(keep),
            reference_indices: keep.iter().map(|&k| self.reference_indices[k]).collect(),
            estimate_indices: keep.iter().map(|&k| self.estimate_indices[k]).collect(),
            options: self.options,
        }
    }
}

/// Why two tracks could not be synchronised.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SyncError {
    #[error("the {which} track is empty")]
    EmptyTrack { which: &'static str },
    #[error(
        "found no matching timestamps between the ground truth ({gt_start} … {gt_end} s, \
         {gt_len} poses) and the estimate ({est_start} … {est_end} s, {est_len} poses) with \
         max. time difference {max_diff} s and offset {offset} s{hint}"
    )]
    NoMatches {
        gt_start: f64,
        gt_end: f64,
        gt_len: usize,
        est_start: f64,
        est_end: f64,
        est_len: usize,
        max_diff: f64,
        offset: f64,
        /// A diagnosis (e.g. nanoseconds vs seconds), starting with "; ".
        hint: String,
    },
}

/// Below this fraction of the estimate's poses matched, [`sparse_match_warning`]
/// warns. A normal evaluation matches nearly all of them (fr1/xyz: 785 of 788).
pub const SPARSE_MATCH_FRACTION: f64 = 0.5;

/// A warning when fewer than [`SPARSE_MATCH_FRACTION`] of the `n_estimate`
/// estimate poses that could match were matched (`matched` pairs), with the
/// likely causes; `None` otherwise. The library never prints: the commands
/// (`ape`, `rpe`, `kitti`, `metrics`, `register`) print it on stderr.
///
/// Why: a format or time-unit mix-up rarely matches *nothing* (that is a
/// [`SyncError::NoMatches`] with a diagnosis); it matches a few poses by
/// accident — a KITTI file without its times has time = frame index (0, 1, 2 …
/// "seconds"), and the whole seconds that fall near a TUM stamp match — and
/// then the error statistics silently describe a handful of random pairs,
/// with an rmse of metres and exit status 0. evo only prints the count.
pub fn sparse_match_warning(
    matched: usize,
    n_estimate: usize,
    n_groundtruth: usize,
    opts: &SyncOptions,
) -> Option<String> {
    if n_estimate == 0 || (matched as f64) >= SPARSE_MATCH_FRACTION * n_estimate as f64 {
        return None;
    }
    let sparse_gt = opts.method != SyncMethod::Interpolate
        && (n_groundtruth as f64) < SPARSE_MATCH_FRACTION * n_estimate as f64;
    Some(format!(
        "only {matched} of {n_estimate} estimate poses ({:.1} %) matched a ground-truth pose \
         (ground truth: {n_groundtruth} poses; --max-diff {} s, --offset {} s): the errors \
         describe a small part of the trajectory. Likely cause: the two files' time units or \
         bases differ — a KITTI poses file without --gt-times/--est-times has time = frame \
         index (0, 1, 2 … s), EuRoC stamps are nanoseconds (--format euroc) — or the wrong \
         --format; otherwise check --offset and --max-diff{}",
        100.0 * matched as f64 / n_estimate as f64,
        opts.max_diff,
        opts.offset,
        if sparse_gt {
            "; or the ground truth is much sparser than the estimate (each ground-truth pose \
             takes at most one estimate pose: --sync interpolate uses them all)"
        } else {
            ""
        }
    ))
}

/// Synchronise `est` against `gt` (both sorted by time, as the readers ensure).
pub fn associate(gt: &Track, est: &Track, opts: &SyncOptions) -> Result<Association, SyncError> {
    let (reference, ri, ei) = parts(gt, est, opts)?;
    Ok(Association {
        reference,
        estimate: est.select(&ei),
        reference_indices: ri,
        estimate_indices: ei,
        options: *opts,
    })
}

/// [`associate`] consuming both tracks: each is compacted in place to its
/// matched poses (the ground truth is copied only where several estimate poses
/// share one of its poses), so a million-pose evaluation holds two tracks, not
/// four.
pub fn associate_owned(
    gt: Track,
    est: Track,
    opts: &SyncOptions,
) -> Result<Association, SyncError> {
    let (reference, ri, ei) = match pairs(&gt, &est, opts)? {
        Pairs::Indices(ri, ei) => (gt.into_selected(&ri), ri, ei),
        Pairs::Interpolated(reference, ri, ei) => (reference, ri, ei),
    };
    Ok(Association {
        reference,
        estimate: est.into_selected(&ei),
        reference_indices: ri,
        estimate_indices: ei,
        options: *opts,
    })
}

/// The matched reference track and the index pairs.
fn parts(
    gt: &Track,
    est: &Track,
    opts: &SyncOptions,
) -> Result<(Track, Vec<usize>, Vec<usize>), SyncError> {
    Ok(match pairs(gt, est, opts)? {
        Pairs::Indices(ri, ei) => (gt.select(&ri), ri, ei),
        Pairs::Interpolated(reference, ri, ei) => (reference, ri, ei),
    })
}

/// What an association matched: index pairs (reference, estimate), or, when
/// interpolating, the reference poses made at the estimate's stamps too.
enum Pairs {
    Indices(Vec<usize>, Vec<usize>),
    Interpolated(Track, Vec<usize>, Vec<usize>),
}

fn pairs(gt: &Track, est: &Track, opts: &SyncOptions) -> Result<Pairs, SyncError> {
    if gt.is_empty() {
        return Err(SyncError::EmptyTrack {
            which: "ground-truth",
        });
    }
    if est.is_empty() {
        return Err(SyncError::EmptyTrack { which: "estimate" });
    }
    let (ri, ei) = match opts.method {
        SyncMethod::Nearest => nearest_pairs(&gt.stamps, &est.stamps, opts.max_diff, opts.offset),
        SyncMethod::OneToOne => {
            one_to_one_pairs(&gt.stamps, &est.stamps, opts.max_diff, opts.offset)
        }
        SyncMethod::Interpolate => {
            let (reference, ri, ei) = interpolate(gt, est, opts)?;
            return Ok(Pairs::Interpolated(reference, ri, ei));
        }
    };
    if ei.is_empty() {
        return Err(no_matches(gt, est, opts));
    }
    Ok(Pairs::Indices(ri, ei))
}

fn no_matches(gt: &Track, est: &Track, opts: &SyncOptions) -> SyncError {
    let g0 = gt.stamps[0];
    let g1 = gt.stamps[gt.len() - 1];
    let e0 = est.stamps[0];
    let e1 = est.stamps[est.len() - 1];
    SyncError::NoMatches {
        gt_start: g0,
        gt_end: g1,
        gt_len: gt.len(),
        est_start: e0,
        est_end: e1,
        est_len: est.len(),
        max_diff: opts.max_diff,
        offset: opts.offset,
        hint: diagnose_units(g0, g1, e0 + opts.offset, e1 + opts.offset),
    }
}

/// Explain a failed association from the two time ranges: a ratio of ~1e9
/// between the stamps means one file is in nanoseconds (EuRoC) and the other in
/// seconds; ~1e3/1e6 milli/microseconds; otherwise report disjoint ranges.
pub fn diagnose_units(g0: f64, g1: f64, e0: f64, e1: f64) -> String {
    let mag = |a: f64, b: f64| a.abs().max(b.abs());
    let (mg, me) = (mag(g0, g1), mag(e0, e1));
    if mg > 0.0 && me > 0.0 {
        let r = (mg / me).log10();
        for (exp, unit) in [
            (9.0, "nanoseconds"),
            (6.0, "microseconds"),
            (3.0, "milliseconds"),
        ] {
            if (r.abs() - exp).abs() < 0.7 {
                let (big, small) = if r > 0.0 {
                    ("ground truth", "estimate")
                } else {
                    ("estimate", "ground truth")
                };
                return format!(
                    "; the {big}'s stamps are ~1e{exp} times larger than the {small}'s: \
                     one of them is probably in {unit} and the other in seconds \
                     (read EuRoC files with --format euroc, which converts ns to s)"
                );
            }
        }
    }
    if e1 < g0 || e0 > g1 {
        return format!(
            "; the time ranges do not overlap (estimate starts {:.3} s {} the ground truth): \
             check --offset or that both files belong to the same sequence",
            if e0 > g1 { e0 - g1 } else { g0 - e1 },
            if e0 > g1 {
                "after the end of"
            } else {
                "before the start of"
            }
        );
    }
    "; the ranges overlap but no stamps are close enough: try a larger --max-diff".into()
}

/// evo 1.38.1's `matching_time_indices(short, long + off)` for sorted stamps:
/// the shifted array is computed first (`stamps_2 += offset_2`); a stamp more
/// than `max_diff` outside the shifted range is skipped; otherwise
/// `idx = searchsorted(shifted, s, side="right")` (clamped to the last index),
/// `ub = shifted[idx] − s`, `lb = s − shifted[idx−1]`, and the upper neighbour
/// wins if `ub ≤ max_diff && ub < lb`, else the lower one if `lb ≤ max_diff &&
/// lb ≤ ub` (ties go to the earlier stamp; among equal stamps, the last one).
/// Returns (short indices, long indices).
fn evo_matching(short: &[f64], long: &[f64], max_diff: f64, off: f64) -> (Vec<usize>, Vec<usize>) {
    // Each stamp is matched on its own, so contiguous ranges of `short` are
    // matched on separate threads (par::for_each_range), each writing its
    // pairs at the start of its own part of the output; the parts are then
    // closed up in order — the same pairs as one pass, and no second copy
    // when every stamp matched.
    let n = short.len();
    let mut si = vec![0usize; n];
    let mut li = vec![0usize; n];
    crate::mem::advise_huge_pages(&si);
    crate::mem::advise_huge_pages(&li);
    let parts = par::for_each_range(&mut si, &mut li, |r, s_out, l_out| {
        let start = r.start;
        (
            start,
            evo_matching_range(short, r, long, max_diff, off, s_out, l_out),
        )
    });
    let mut w = 0;
    for (start, count) in parts {
        if start != w {
            si.copy_within(start..start + count, w);
            li.copy_within(start..start + count, w);
        }
        w += count;
    }
    si.truncate(w);
    li.truncate(w);
    (si, li)
}

/// [`evo_matching`] of the stamps `short[range]`: the pairs (indices into
/// `short` and `long`) are written to the start of `si` and `li` (as long as
/// the range); returns how many.
fn evo_matching_range(
    short: &[f64],
    range: std::ops::Range<usize>,
    long: &[f64],
    max_diff: f64,
    off: f64,
    si: &mut [usize],
    li: &mut [usize],
) -> usize {
    // evo shifts the longer track's stamps by the offset; `long[k] + off` is
    // that same float operation, done where it is needed (no shifted copy).
    let at = |k: usize| long[k] + off;
    let mut count = 0;
    let n = long.len();
    if n == 0 || range.is_empty() {
        return count;
    }
    let (first, last) = (at(0), at(n - 1));
    // `idx` = the first k with `long[k] + off > s` (evo's searchsorted,
    // side="right"). It only grows while `s` does, so for sorted stamps one
    // forward walk over `long` finds every `idx` (O(n + m) instead of a binary
    // search per pose); a stamp that goes back searches afresh. A range that
    // does not start at 0 starts with a search for its first stamp (every
    // `long[k] + off` before `idx` is then ≤ that stamp, as the walk needs).
    let (mut idx, mut prev) = if range.start == 0 {
        (0usize, f64::NEG_INFINITY)
    } else {
        let s0 = short[range.start];
        (long.partition_point(|&t| t + off <= s0), s0)
    };
    for i in range {
        let s = short[i];
        if s < first - max_diff || s > last + max_diff {
            continue;
        }
        if s >= prev {
            while idx < n && at(idx) <= s {
                idx += 1;
            }
        } else {
            idx = long.partition_point(|&t| t + off <= s);
        }
        prev = s;
        let hi = idx.min(n - 1);
        let ub = at(hi) - s;
        let lb = if hi > 0 {
            s - at(hi - 1)
        } else {
            f64::INFINITY
        };
        let best = if ub <= max_diff && ub < lb {
            hi
        } else if lb <= max_diff && lb <= ub {
            hi - 1
        } else {
            continue;
        };
        si[count] = i;
        li[count] = best;
        count += 1;
    }
    count
}

/// evo's nearest association; returns (gt indices, est indices) in the order of
/// the shorter track.
fn nearest_pairs(gt: &[f64], est: &[f64], max_diff: f64, offset: f64) -> (Vec<usize>, Vec<usize>) {
    // evo: second_longer = len(est) > len(gt); the shorter one drives.
    if est.len() > gt.len() {
        let (g, e) = evo_matching(gt, est, max_diff, offset);
        (g, e)
    } else {
        let (e, g) = evo_matching(est, gt, max_diff, -offset);
        (g, e)
    }
}

/// TUM associate.py's greedy one-to-one association; pairs in GT order.
/// TUM `associate.py` on bare timestamps: pairs `(reference index, estimate
/// index)` with |Δt| < `max_diff`, greedy by |Δt|, each stamp used at most once,
/// sorted by reference index. `reference` must be sorted (the estimate need not).
/// The thesis metrics use it to find the camera frames that have an estimate.
pub fn one_to_one_stamps(
    reference: &[f64],
    estimate: &[f64],
    max_diff: f64,
) -> Vec<(usize, usize)> {
    let (ri, ei) = one_to_one_pairs(reference, estimate, max_diff, 0.0);
    ri.into_iter().zip(ei).collect()
}

fn one_to_one_pairs(
    gt: &[f64],
    est: &[f64],
    max_diff: f64,
    offset: f64,
) -> (Vec<usize>, Vec<usize>) {
    // Candidates (|a - (b + offset)|, a, b) with diff < max_diff, a = gt, b = est.
    let mut cand: Vec<(f64, usize, usize)> = Vec::new();
    for (j, &b) in est.iter().enumerate() {
        let bo = b + offset;
        // Window on the gt stamps (slightly widened; the exact test follows).
        let lo = gt.partition_point(|&a| a < bo - max_diff * 1.000_001 - 1e-12);
        let mut i = lo;
        while i < gt.len() && gt[i] <= bo + max_diff * 1.000_001 + 1e-12 {
            let d = (gt[i] - bo).abs();
            if d < max_diff {
                cand.push((d, i, j));
            }
            i += 1;
        }
    }
    // Python sorts the tuples (diff, a, b): by diff, then stamps; index as last tie-break.
    cand.sort_by(|x, y| {
        x.0.total_cmp(&y.0)
            .then(gt[x.1].total_cmp(&gt[y.1]))
            .then(est[x.2].total_cmp(&est[y.2]))
            .then(x.1.cmp(&y.1))
            .then(x.2.cmp(&y.2))
    });
    let mut gt_used = vec![false; gt.len()];
    let mut est_used = vec![false; est.len()];
    let mut pairs: Vec<(usize, usize)> = Vec::new();
    for (_, i, j) in cand {
        if !gt_used[i] && !est_used[j] {
            gt_used[i] = true;
            est_used[j] = true;
            pairs.push((i, j));
        }
    }
    // associate.py: matches.sort() — by gt stamp, then est stamp.
    pairs.sort_unstable();
    pairs.into_iter().unzip()
}

/// Median of the positive sampling intervals of a sorted stamp series.
fn median_interval(stamps: &[f64]) -> Option<f64> {
    let d: Vec<f64> = stamps
        .windows(2)
        .map(|w| w[1] - w[0])
        .filter(|d| *d > 0.0)
        .collect();
    if d.is_empty() {
        None
    } else {
        Some(crate::stats::median(&d))
    }
}

fn interpolate(
    gt: &Track,
    est: &Track,
    opts: &SyncOptions,
) -> Result<(Track, Vec<usize>, Vec<usize>), SyncError> {
    let max_gap = opts
        .max_gap
        .or_else(|| median_interval(&gt.stamps).map(|m| 4.0 * m))
        .unwrap_or(f64::INFINITY);
    // Which estimates evo would keep (a gt stamp within max_diff).
    let (_, kept) = {
        let (e, g) = evo_matching(&est.stamps, &gt.stamps, opts.max_diff, -opts.offset);
        (g, e)
    };
    let n = gt.len();
    let mut reference = Track::with_capacity(kept.len());
    let mut ri = Vec::with_capacity(kept.len());
    let mut ei = Vec::with_capacity(kept.len());
    for j in kept {
        let t = est.stamps[j] + opts.offset;
        if n < 2 {
            reference.push(t, gt.positions[0], gt.orientations[0]);
            ri.push(0);
            ei.push(j);
            continue;
        }
        // evo: idx = clip(searchsorted(stamps, t, "left"), 1, n-1); the pair
        // (idx-1, idx) brackets t, and frac is clipped to [0, 1] (no extrapolation).
        let idx = gt.stamps.partition_point(|&g| g < t).clamp(1, n - 1);
        let i = idx - 1;
        let dt = gt.stamps[idx] - gt.stamps[i];
        let frac = if dt > 0.0 {
            ((t - gt.stamps[i]) / dt).clamp(0.0, 1.0)
        } else {
            0.0
        };
        if frac > 0.0 && frac < 1.0 && dt > max_gap {
            continue; // never interpolate across a ground-truth gap
        }
        let (p, q) = interpolate_pose(gt, i, frac);
        reference.push(t, p, q);
        ri.push(if frac >= 1.0 { idx } else { i });
        ei.push(j);
    }
    if ei.is_empty() {
        return Err(no_matches(gt, est, opts));
    }
    Ok((reference, ri, ei))
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{UnitQuaternion, Vector3};

    fn track(stamps: &[f64]) -> Track {
        let mut t = Track::new();
        for (i, &s) in stamps.iter().enumerate() {
            t.push(
                s,
                Vector3::new(i as f64, 0.0, 0.0),
                UnitQuaternion::from_euler_angles(0.0, 0.0, 0.1 * i as f64),
            );
        }
        t
    }

    /// The reference matching: a binary search per pose on a shifted copy,
    /// as evo's `searchsorted` does it.
    fn evo_matching_by_search(
        short: &[f64],
        long: &[f64],
        max_diff: f64,
        off: f64,
    ) -> (Vec<usize>, Vec<usize>) {
        let shifted: Vec<f64> = long.iter().map(|t| t + off).collect();
        let (mut si, mut li) = (Vec::new(), Vec::new());
        let n = shifted.len();
        if n == 0 {
            return (si, li);
        }
        for (i, &s) in short.iter().enumerate() {
            if s < shifted[0] - max_diff || s > shifted[n - 1] + max_diff {
                continue;
            }
            let idx = shifted.partition_point(|&t| t <= s).min(n - 1);
            let ub = shifted[idx] - s;
            let lb = if idx > 0 {
                s - shifted[idx - 1]
            } else {
                f64::INFINITY
            };
            let best = if ub <= max_diff && ub < lb {
                idx
            } else if lb <= max_diff && lb <= ub {
                idx - 1
            } else {
                continue;
            };
            si.push(i);
            li.push(best);
        }
        (si, li)
    }

    #[test]
    fn matching_in_parallel_ranges_equals_a_binary_search_per_pose() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(20261218);
        // Large enough to be cut into ranges (par::PAR_MIN); coarse stamps make
        // ties and duplicates common, and range boundaries fall among them.
        let n = 3 * par::PAR_MIN + 17;
        let mut long: Vec<f64> = (0..n)
            .map(|_| f64::from(rng.random_range(0..200_000u32)) * 0.005)
            .collect();
        long.sort_by(f64::total_cmp);
        for case in 0..6 {
            let mut short: Vec<f64> = (0..n + case * 1000)
                .map(|_| f64::from(rng.random_range(0..210_000u32)) * 0.005 - 20.0)
                .collect();
            if case % 3 != 2 {
                short.sort_by(f64::total_cmp);
            } else {
                // Goes back here and there, across range boundaries too.
                for k in (0..short.len()).step_by(5_000) {
                    short[k] = f64::from(rng.random_range(0..200_000u32)) * 0.005;
                }
            }
            let max_diff = [0.0025, 0.01, 0.3][case % 3];
            let off = [0.0, 0.005, -0.0125][case % 3];
            let got = evo_matching(&short, &long, max_diff, off);
            assert!(got.0.len() > n / 2, "case {case}: {} pairs", got.0.len());
            assert_eq!(
                got,
                evo_matching_by_search(&short, &long, max_diff, off),
                "case {case}"
            );
        }
    }

    #[test]
    fn forward_walk_matching_equals_a_binary_search_per_pose() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(20261217);
        // Stamps on a coarse grid make exact ties (equal distances, stamps
        // equal to a shifted stamp, duplicates) common.
        let stamps = |rng: &mut rand_chacha::ChaCha8Rng, n: usize, sorted: bool| {
            let mut v: Vec<f64> = (0..n)
                .map(|_| f64::from(rng.random_range(0..400u32)) * 0.005)
                .collect();
            if sorted {
                v.sort_by(f64::total_cmp);
            }
            v
        };
        for case in 0..4000 {
            let (nl, ns) = (rng.random_range(0..60), rng.random_range(0..60));
            let long = stamps(&mut rng, nl, true);
            // One case in eight: an estimate whose stamps go back somewhere.
            let short = stamps(&mut rng, ns, case % 8 != 0);
            let max_diff = [0.0, 0.0025, 0.005, 0.01, 0.3][rng.random_range(0..5)];
            let off = [0.0, 0.005, -0.0125, 0.1, -0.3][rng.random_range(0..5)];
            assert_eq!(
                evo_matching(&short, &long, max_diff, off),
                evo_matching_by_search(&short, &long, max_diff, off),
                "case {case}: short {short:?} long {long:?} max_diff {max_diff} off {off}"
            );
        }
    }

    #[test]
    fn nearest_lets_estimates_share_a_gt_pose() {
        let gt = track(&[0.0, 1.0, 2.0]);
        let est = track(&[0.995, 1.004]);
        let a = associate(&gt, &est, &SyncOptions::default()).expect("matches");
        assert_eq!(a.reference_indices, vec![1, 1]);
        assert_eq!(a.estimate_indices, vec![0, 1]);
    }

    #[test]
    fn nearest_with_longer_estimate_is_driven_by_gt() {
        let gt = track(&[1.0, 2.0]);
        let est = track(&[0.999, 1.0, 1.001, 1.5, 2.002]);
        let a = associate(&gt, &est, &SyncOptions::default()).expect("matches");
        // For each gt stamp, the nearest estimate (first on ties).
        assert_eq!(a.reference_indices, vec![0, 1]);
        assert_eq!(a.estimate_indices, vec![1, 4]);
    }

    #[test]
    fn ties_follow_evo_and_bound_is_inclusive() {
        let gt = track(&[0.0, 0.5, 0.5, 1.0]);
        let est = track(&[0.25, 0.5]);
        let o = SyncOptions {
            max_diff: 0.25,
            ..Default::default()
        };
        let a = associate(&gt, &est, &o).expect("matches");
        // 0.25: tie between 0.0 and 0.5 goes to the earlier; 0.5: the last of the equal stamps.
        assert_eq!(a.reference_indices, vec![0, 2]);
    }

    #[test]
    fn one_to_one_is_greedy_by_dt() {
        let gt = track(&[0.0, 0.010, 0.020]);
        let est = track(&[0.004, 0.009]);
        let o = SyncOptions {
            method: SyncMethod::OneToOne,
            max_diff: 0.02,
            ..Default::default()
        };
        let a = associate(&gt, &est, &o).expect("matches");
        // (0.001, gt1, est1) first, then est0 takes gt0 (0.004).
        assert_eq!(a.reference_indices, vec![0, 1]);
        assert_eq!(a.estimate_indices, vec![0, 1]);
    }

    #[test]
    fn interpolation_is_linear_and_respects_gaps() {
        let gt = track(&[0.0, 1.0, 5.0, 6.0]);
        let est = track(&[0.25, 3.0, 5.5]);
        let o = SyncOptions {
            method: SyncMethod::Interpolate,
            max_diff: 10.0,
            max_gap: Some(2.0),
            ..Default::default()
        };
        let a = associate(&gt, &est, &o).expect("matches");
        assert_eq!(a.estimate_indices, vec![0, 2]); // 3.0 lies in a 4 s gap
        assert!((a.reference.positions[0].x - 0.25).abs() < 1e-12);
        assert!((a.reference.positions[1].x - 2.5).abs() < 1e-12);
        let yaw = a.reference.orientations[1].euler_angles().2;
        assert!((yaw - 0.25).abs() < 1e-12);
    }

    #[test]
    fn warns_when_fewer_than_half_of_the_estimate_matched() {
        let o = SyncOptions::default();
        // fr1/xyz: 785 of 788 — quiet; exactly half — quiet.
        assert_eq!(sparse_match_warning(785, 788, 3000, &o), None);
        assert_eq!(sparse_match_warning(50, 100, 3000, &o), None);
        assert_eq!(sparse_match_warning(0, 0, 3000, &o), None);
        let w = sparse_match_warning(21, 1101, 1101, &o).expect("warns");
        assert!(
            w.starts_with("only 21 of 1101 estimate poses (1.9 %)"),
            "{w}"
        );
        assert!(
            w.contains("--gt-times/--est-times") && w.contains("--format"),
            "{w}"
        );
        assert!(!w.contains("sparser"), "{w}");
        // A 10 Hz ground truth against a 30 Hz estimate: say so.
        let w = sparse_match_warning(100, 300, 100, &o).expect("warns");
        assert!(w.contains("sparser"), "{w}");
    }

    #[test]
    fn diagnoses_nanoseconds() {
        let gt = track(&[1.4e9, 1.4e9 + 1.0]);
        let est = track(&[1.4e18, 1.4e18 + 1e9]);
        let e = associate(&gt, &est, &SyncOptions::default()).expect_err("no match");
        let msg = e.to_string();
        assert!(msg.contains("nanoseconds"), "{msg}");
        let est = track(&[10.0, 11.0]);
        let msg = associate(&track(&[100.0, 101.0]), &est, &SyncOptions::default())
            .expect_err("no match")
            .to_string();
        assert!(msg.contains("do not overlap"), "{msg}");
    }
}
