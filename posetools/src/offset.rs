//! Automatic estimation of a constant time offset between an estimate and its
//! ground truth (`--offset auto`).
//!
//! The offset `o` is the one of [`crate::sync::SyncOptions::offset`]: it is
//! added to the estimate's stamps, so the estimate pose stamped `t` is matched
//! with the ground truth at `t + o`. The search runs over `|o| ≤ max`
//! (`--offset auto:MAX_S`, default [`DEFAULT_MAX`] = 1 s) in two stages:
//!
//! 1. **Coarse — angular-speed cross-correlation** (rotation only, needs no
//!    spatial alignment). Each track's orientation is sampled by slerp on a
//!    common absolute grid `t_k = k·h` (`h` = a quarter of the sparser track's
//!    median sampling interval, clamped to [2 ms, 20 ms]; never across a gap of
//!    more than 4 median intervals), and its angular speed is
//!    `ω(t_k) = ∠(q(t_{k−m})⁻¹ q(t_{k+m})) / (2mh)` with `2mh ≈ W`,
//!    `W = max(4 × the sparser track's median interval, 50 ms)` (the same
//!    smoothing for both). `ω` is invariant to the unknown world frame and
//!    camera-to-body rotation (a relative rotation's angle is invariant under
//!    `q ↦ A q B`). For each lag `j` (|j·h| ≤ max) the Pearson correlation
//!    `ρ(j) = corr_k(ω_est(t_k), ω_gt(t_{k+j}))` over the samples both define;
//!    the best lag is refined by a parabola through `ρ(j−1), ρ(j), ρ(j+1)`:
//!    `o_coarse = h·(j + (ρ₋ − ρ₊) / (2(ρ₋ − 2ρ₀ + ρ₊)))`.
//! 2. **Fine — aligned ATE.** `f(o)` = rmse of the translation APE with each
//!    window of the estimate (~[`FINE_WINDOW`] = 10 s, at least
//!    [`MIN_WINDOW_POSES`] poses, `fine_windows`) aligned on its own by
//!    Umeyama (Sim3, or SE3 when the evaluation aligns SE3), the
//!    ground truth *interpolated* at `t + o` ([`SyncMethod::Interpolate`]:
//!    re-associated at every `o`, so `f` is continuous in `o`, which nearest
//!    matching is not). The estimate poses used are fixed for the whole search
//!    (those inside the ground truth's span and outside its gaps — more than
//!    4 median intervals, where the association does not interpolate — for
//!    every `o` of the bracket), so `f` does not jump when a pose enters or
//!    leaves the overlap or a gap. `f` is
//!    scanned at 21 points over `o_coarse ± w` (`w = max(4h, 50 ms)`), then
//!    minimised by golden-section search in the bracket around the best point
//!    to 10 µs.
//!
//! **Refusal.** The offset is undecidable when the motion hardly rotates: the
//! search refuses ([`OffsetError::TooLittleRotation`]) when the standard
//! deviation of either track's angular speed is below [`MIN_OMEGA_STD`]
//! (0.5 °/s), or when the best correlation is below [`MIN_CORRELATION`]
//! (0.5), or when the best lag lies on the search bound (widen `auto:MAX_S`).
//! The fine stage refuses only when the aligned ATE is undefined over its
//! whole bracket (fewer than 3 poses stay matched there, or a window's poses
//! cannot be aligned: no spatial extent, collinear); its message names the
//! bracket and the reason.

use std::fmt;
use std::str::FromStr;

use nalgebra::UnitQuaternion;
use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::metrics::{rotation_angle, PrepareOptions};
use crate::register::align::AlignMode;
use crate::register::umeyama::umeyama;
use crate::sync::{associate, slerp, SyncMethod, SyncOptions};
use crate::track::Track;

/// The default search half-width of `--offset auto` (seconds).
pub const DEFAULT_MAX: f64 = 1.0;
/// Below this angular-speed standard deviation (rad/s, = 0.5 °/s) the coarse
/// stage has nothing to correlate.
pub const MIN_OMEGA_STD: f64 = 0.5 * std::f64::consts::PI / 180.0;
/// Below this peak correlation the angular-speed profiles do not match.
pub const MIN_CORRELATION: f64 = 0.5;

/// An offset as given on the command line or in algorithms.yaml: a number of
/// seconds, `auto` or `auto:MAX_S`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum OffsetSpec {
    Fixed(f64),
    Auto { max: f64 },
}

impl Default for OffsetSpec {
    fn default() -> Self {
        OffsetSpec::Fixed(0.0)
    }
}

impl FromStr for OffsetSpec {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        let s = s.trim();
        if s == "auto" {
            return Ok(OffsetSpec::Auto { max: DEFAULT_MAX });
        }
        if let Some(m) = s.strip_prefix("auto:") {
            let max: f64 = m.trim().parse().map_err(|_| {
                format!("offset `{s}`: auto:MAX_S needs a number of seconds after `auto:`")
            })?;
            if !(max.is_finite() && max > 0.0) {
                return Err(format!(
                    "offset `{s}`: the search bound must be a positive number of seconds"
                ));
            }
            return Ok(OffsetSpec::Auto { max });
        }
        let v: f64 = s.parse().map_err(|_| {
            format!("offset `{s}`: expected a number of seconds, `auto` or `auto:MAX_S`")
        })?;
        if !v.is_finite() {
            return Err(format!("offset `{s}` must be a finite number of seconds"));
        }
        Ok(OffsetSpec::Fixed(v))
    }
}

impl fmt::Display for OffsetSpec {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            OffsetSpec::Fixed(v) => write!(f, "{v}"),
            OffsetSpec::Auto { max } if *max == DEFAULT_MAX => write!(f, "auto"),
            OffsetSpec::Auto { max } => write!(f, "auto:{max}"),
        }
    }
}

impl Serialize for OffsetSpec {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            OffsetSpec::Fixed(v) => s.serialize_f64(*v),
            auto => s.serialize_str(&auto.to_string()),
        }
    }
}

impl<'de> Deserialize<'de> for OffsetSpec {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        #[derive(Deserialize)]
        #[serde(untagged)]
        enum Raw {
            Num(f64),
            Text(String),
        }
        match Raw::deserialize(d)? {
            Raw::Num(v) if v.is_finite() => Ok(OffsetSpec::Fixed(v)),
            Raw::Num(_) => Err(serde::de::Error::custom("offset must be finite")),
            Raw::Text(t) => t.parse().map_err(serde::de::Error::custom),
        }
    }
}

/// The offset an evaluation used (`--json` `offset`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OffsetReport {
    /// Seconds added to the estimate's stamps.
    pub value: f64,
    /// `fixed` (given) or `auto` (estimated here).
    pub method: String,
    /// The coarse (angular-speed correlation) estimate; `None` for `fixed`.
    pub coarse: Option<f64>,
    /// The search half-width (seconds); `None` for `fixed`.
    pub search: Option<f64>,
    /// The peak correlation of the coarse stage; `None` for `fixed`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub correlation: Option<f64>,
}

impl OffsetReport {
    pub fn fixed(value: f64) -> OffsetReport {
        OffsetReport {
            value,
            method: "fixed".into(),
            coarse: None,
            search: None,
            correlation: None,
        }
    }
}

/// Why no offset could be estimated.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum OffsetError {
    #[error(
        "cannot estimate the time offset: {0}; give it by hand (--offset S, or offset: S in \
         algorithms.yaml)"
    )]
    TooLittleRotation(String),
    #[error("cannot estimate the time offset: {0}")]
    Other(String),
}

/// The result of [`estimate`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OffsetEstimate {
    pub value: f64,
    pub coarse: f64,
    pub correlation: f64,
    pub search: f64,
    /// The aligned ATE rmse (interpolated ground truth) at `value`.
    pub fine_rmse: f64,
}

impl OffsetEstimate {
    pub fn report(&self) -> OffsetReport {
        OffsetReport {
            value: self.value,
            method: "auto".into(),
            coarse: Some(self.coarse),
            search: Some(self.search),
            correlation: Some(self.correlation),
        }
    }
}

fn median_interval(stamps: &[f64]) -> Option<f64> {
    let d: Vec<f64> = stamps
        .windows(2)
        .map(|w| w[1] - w[0])
        .filter(|d| *d > 0.0)
        .collect();
    (!d.is_empty()).then(|| crate::stats::median(&d))
}

/// Orientation on the grid `k·h`, k ∈ [k0, k0 + len); `None` inside gaps.
fn sample_orientations(t: &Track, h: f64, max_gap: f64) -> (i64, Vec<Option<UnitQuaternion<f64>>>) {
    let n = t.len();
    let k0 = (t.stamps[0] / h).ceil() as i64;
    let k1 = (t.stamps[n - 1] / h).floor() as i64;
    let mut out = Vec::with_capacity((k1 - k0 + 1).max(0) as usize);
    let mut i = 0;
    for k in k0..=k1 {
        let s = k as f64 * h;
        while i + 2 < n && t.stamps[i + 1] < s {
            i += 1;
        }
        let (a, b) = (t.stamps[i], t.stamps[(i + 1).min(n - 1)]);
        let dt = b - a;
        if dt > max_gap {
            out.push(None);
            continue;
        }
        let frac = if dt > 0.0 {
            ((s - a) / dt).clamp(0.0, 1.0)
        } else {
            0.0
        };
        out.push(Some(slerp(
            &t.orientations[i],
            &t.orientations[(i + 1).min(n - 1)],
            frac,
        )));
    }
    (k0, out)
}

/// Angular speed (rad/s) by a central difference over ±m grid steps.
fn angular_speed(q: &[Option<UnitQuaternion<f64>>], m: usize, h: f64) -> Vec<f64> {
    let mut w = vec![f64::NAN; q.len()];
    for k in m..q.len().saturating_sub(m) {
        if let (Some(a), Some(b)) = (q[k - m], q[k + m]) {
            w[k] = rotation_angle(&(a.inverse() * b)) / (2.0 * m as f64 * h);
        }
    }
    w
}

fn std_of(v: &[f64]) -> f64 {
    let x: Vec<f64> = v.iter().copied().filter(|x| x.is_finite()).collect();
    if x.len() < 2 {
        return 0.0;
    }
    let mean = x.iter().sum::<f64>() / x.len() as f64;
    (x.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / x.len() as f64).sqrt()
}

/// Pearson correlation of `a[k]` with `b[k + lag]` over the finite pairs.
fn correlation(a: &[f64], a0: i64, b: &[f64], b0: i64, lag: i64) -> Option<(f64, usize)> {
    let (mut n, mut sa, mut sb, mut saa, mut sbb, mut sab) = (0usize, 0.0, 0.0, 0.0, 0.0, 0.0);
    for (i, &x) in a.iter().enumerate() {
        let jb = a0 + i as i64 + lag - b0;
        if jb < 0 || jb as usize >= b.len() {
            continue;
        }
        let y = b[jb as usize];
        if !(x.is_finite() && y.is_finite()) {
            continue;
        }
        n += 1;
        sa += x;
        sb += y;
        saa += x * x;
        sbb += y * y;
        sab += x * y;
    }
    if n < 10 {
        return None;
    }
    let nf = n as f64;
    let cov = sab / nf - sa / nf * sb / nf;
    let va = saa / nf - (sa / nf).powi(2);
    let vb = sbb / nf - (sb / nf).powi(2);
    if va <= 0.0 || vb <= 0.0 {
        return None;
    }
    Some((cov / (va * vb).sqrt(), n))
}

/// The coarse stage: (offset, peak correlation, grid step).
pub fn coarse(gt: &Track, est: &Track, max: f64) -> Result<(f64, f64, f64), OffsetError> {
    if gt.len() < 3 || est.len() < 3 {
        return Err(OffsetError::Other(
            "each track needs at least 3 poses".into(),
        ));
    }
    let (Some(dg), Some(de)) = (median_interval(&gt.stamps), median_interval(&est.stamps)) else {
        return Err(OffsetError::Other("the stamps do not advance".into()));
    };
    let sparse = dg.max(de);
    let h = (sparse / 4.0).clamp(0.002, 0.02);
    let window = (4.0 * sparse).max(0.05);
    let m = ((window / (2.0 * h)).round() as usize).max(1);
    let (g0, qg) = sample_orientations(gt, h, 4.0 * dg);
    let (e0, qe) = sample_orientations(est, h, 4.0 * de);
    let wg = angular_speed(&qg, m, h);
    let we = angular_speed(&qe, m, h);
    let (sg, se) = (std_of(&wg), std_of(&we));
    if sg < MIN_OMEGA_STD || se < MIN_OMEGA_STD {
        return Err(OffsetError::TooLittleRotation(format!(
            "the motion has too little rotation to decide any offset within ±{max} s \
             (angular-speed standard deviation: ground truth {:.2} °/s, estimate {:.2} °/s; at \
             least {:.1} °/s needed)",
            sg.to_degrees(),
            se.to_degrees(),
            MIN_OMEGA_STD.to_degrees()
        )));
    }
    let jmax = (max / h).floor() as i64;
    let mut rho: Vec<Option<f64>> = Vec::with_capacity((2 * jmax + 1) as usize);
    for j in -jmax..=jmax {
        rho.push(correlation(&we, e0, &wg, g0, j).map(|(r, _)| r));
    }
    let (best, r0) = rho
        .iter()
        .enumerate()
        .filter_map(|(i, r)| r.map(|r| (i, r)))
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .ok_or_else(|| {
            OffsetError::Other(format!("the tracks do not overlap in time within ±{max} s"))
        })?;
    if r0 < MIN_CORRELATION {
        return Err(OffsetError::TooLittleRotation(format!(
            "the angular-speed profiles of the two tracks do not match at any offset within \
             ±{max} s (best correlation {r0:.2} < {MIN_CORRELATION}, at {:+.4} s): too little or \
             too different rotation to decide",
            (best as f64 - jmax as f64) * h
        )));
    }
    if best == 0 || best + 1 == rho.len() {
        return Err(OffsetError::Other(format!(
            "the best angular-speed match lies on the search bound ±{max} s: widen the search \
             (--offset auto:MAX_S)"
        )));
    }
    let mut sub = 0.0;
    if let (Some(a), Some(c)) = (rho[best - 1], rho[best + 1]) {
        let den = a - 2.0 * r0 + c;
        if den < 0.0 {
            sub = ((a - c) / (2.0 * den)).clamp(-0.5, 0.5);
        }
    }
    let j = best as i64 - jmax;
    Ok(((j as f64 + sub) * h, r0, h))
}

/// Window length of the fine stage's piecewise alignment (seconds).
pub const FINE_WINDOW: f64 = 10.0;

/// Fewest poses a window of the fine stage's piecewise alignment holds: a
/// shorter window (a ground-truth gap can leave a window nearly or wholly
/// empty) is merged into its neighbour (see `fine_windows`).
pub const MIN_WINDOW_POSES: usize = 10;

/// The windows of the fine stage's piecewise alignment, as index ranges of the
/// fixed estimate subset `est` (its poses are matched at every offset of the
/// search, so one partition serves every offset): `est`'s span cut into
/// `max(1, ⌊span / FINE_WINDOW⌋)` equal lengths of time, each consecutive run
/// of them closed into a window once it holds at least [`MIN_WINDOW_POSES`]
/// poses whose positions are not degenerate (not all coincident or
/// collinear, so Umeyama has a unique answer); a remainder that never gets
/// there joins the last window. Without the merge, a window inside a long
/// ground-truth gap (TUM fr2/desk has one of 12 s) would hold no pose, its
/// alignment would fail and the ATE would be undefined at every offset.
fn fine_windows(est: &Track, with_scale: bool) -> Vec<std::ops::Range<usize>> {
    let n = est.len();
    if n == 0 {
        return Vec::new();
    }
    let t0 = est.stamps[0];
    let span = est.stamps[n - 1] - t0;
    let pieces = ((span / FINE_WINDOW).floor() as usize).max(1);
    let usable = |r: &std::ops::Range<usize>| {
        r.len() >= MIN_WINDOW_POSES
            && umeyama(
                &est.positions[r.clone()],
                &est.positions[r.clone()],
                with_scale,
            )
            .is_ok()
    };
    let mut out: Vec<std::ops::Range<usize>> = Vec::new();
    let mut start = 0;
    for w in 0..pieces {
        let end = if w + 1 == pieces {
            n
        } else {
            let limit = t0 + (w + 1) as f64 * span / pieces as f64;
            est.stamps.partition_point(|&t| t < limit)
        };
        if usable(&(start..end)) {
            out.push(start..end);
            start = end;
        }
    }
    if start < n {
        match out.last_mut() {
            Some(last) => last.end = n,
            None => out.push(0..n),
        }
    }
    out
}

/// The fine stage's objective: the rmse of the ATE with each window of
/// [`fine_windows`] aligned on its own (Umeyama), the ground truth
/// interpolated at `t + o`, on the fixed estimate subset `est`. `Err`: why it
/// is undefined at `o`.
fn aligned_rmse(
    gt: &Track,
    est: &Track,
    windows: &[std::ops::Range<usize>],
    o: f64,
    with_scale: bool,
) -> Result<f64, String> {
    let opts = SyncOptions {
        method: SyncMethod::Interpolate,
        max_diff: 1e6,
        offset: o,
        max_gap: None,
    };
    let a = associate(gt, est, &opts).map_err(|e| e.to_string())?;
    if a.len() != est.len() {
        // Not reached for the subset of `fine_subset` (every pose matches).
        return Err(format!(
            "{} of the {} estimate poses match the ground truth",
            a.len(),
            est.len()
        ));
    }
    let mut sse = 0.0;
    for r in windows {
        let (src, dst) = (
            &a.estimate.positions[r.clone()],
            &a.reference.positions[r.clone()],
        );
        let tf = umeyama(src, dst, with_scale).map_err(|e| {
            format!(
                "the alignment of the {} poses from {:.3} to {:.3} s fails: {e}",
                r.len(),
                est.stamps[r.start],
                est.stamps[r.end - 1]
            )
        })?;
        sse += src
            .iter()
            .zip(dst)
            .map(|(p, q)| (tf.apply_point(p) - q).norm_squared())
            .sum::<f64>();
    }
    Ok((sse / est.len() as f64).sqrt())
}

/// The estimate poses the fine stage uses for every offset of `[lo, hi]`: those
/// whose shifted stamps `t + o` stay inside the ground truth's span and out of
/// its gaps for every such `o`. A gap is an interval of more than 4 median
/// intervals, across which [`SyncMethod::Interpolate`] (with its default
/// `max_gap`) does not interpolate: a pose that could fall into one would drop
/// out of the association at some offsets and `f` would jump there.
fn fine_subset(gt: &Track, est: &Track, lo: f64, hi: f64) -> Vec<usize> {
    let (g0, g1) = (gt.stamps[0], gt.stamps[gt.len() - 1]);
    let max_gap = median_interval(&gt.stamps).map_or(f64::INFINITY, |m| 4.0 * m);
    let gaps: Vec<(f64, f64)> = gt
        .stamps
        .windows(2)
        .filter(|p| p[1] - p[0] > max_gap)
        .map(|p| (p[0], p[1]))
        .collect();
    (0..est.len())
        .filter(|&i| {
            let (a, b) = (est.stamps[i] + lo, est.stamps[i] + hi);
            a >= g0 && b <= g1 && gaps.iter().all(|&(ga, gb)| b <= ga || a >= gb)
        })
        .collect()
}

/// Estimate the offset (see the module docs). `with_scale`: Sim3 (true) or
/// SE3 alignment in the fine stage.
pub fn estimate(
    gt: &Track,
    est: &Track,
    max: f64,
    with_scale: bool,
) -> Result<OffsetEstimate, OffsetError> {
    if !(max.is_finite() && max > 0.0) {
        return Err(OffsetError::Other(
            "the search bound must be a positive number of seconds".into(),
        ));
    }
    let (c, correlation, h) = coarse(gt, est, max)?;
    let w = (4.0 * h).max(0.05);
    let (lo, hi) = (c - w, c + w);
    let keep = fine_subset(gt, est, lo, hi);
    if keep.len() < 3 {
        return Err(OffsetError::Other(format!(
            "the aligned ATE is undefined over the offsets {lo:+.4} … {hi:+.4} s (around the \
             coarse offset {c:+.4} s): only {} estimate poses stay inside the ground truth's \
             span and out of its gaps (> 4 median intervals) at every offset of that range, 3 \
             needed",
            keep.len()
        )));
    }
    let sub = est.select(&keep);
    let windows = fine_windows(&sub, with_scale);
    let f = |o: f64| aligned_rmse(gt, &sub, &windows, o, with_scale).unwrap_or(f64::INFINITY);
    const SCAN: usize = 21;
    let xs: Vec<f64> = (0..SCAN)
        .map(|i| lo + 2.0 * w * i as f64 / (SCAN - 1) as f64)
        .collect();
    let fs: Vec<f64> = xs.iter().map(|&x| f(x)).collect();
    let best = (0..SCAN)
        .min_by(|&a, &b| fs[a].total_cmp(&fs[b]))
        .unwrap_or(SCAN / 2);
    if !fs[best].is_finite() {
        let why = aligned_rmse(gt, &sub, &windows, c, with_scale)
            .err()
            .unwrap_or_else(|| "the alignment fails".into());
        return Err(OffsetError::Other(format!(
            "the aligned ATE is undefined over the offsets {lo:+.4} … {hi:+.4} s (around the \
             coarse offset {c:+.4} s): {why}"
        )));
    }
    let (mut a, mut b) = (xs[best.saturating_sub(1)], xs[(best + 1).min(SCAN - 1)]);
    // Golden-section search on [a, b].
    let g = (5f64.sqrt() - 1.0) / 2.0;
    let mut x1 = b - g * (b - a);
    let mut x2 = a + g * (b - a);
    let (mut f1, mut f2) = (f(x1), f(x2));
    while b - a > 1e-5 {
        if f1 <= f2 {
            b = x2;
            x2 = x1;
            f2 = f1;
            x1 = b - g * (b - a);
            f1 = f(x1);
        } else {
            a = x1;
            x1 = x2;
            f1 = f2;
            x2 = a + g * (b - a);
            f2 = f(x2);
        }
    }
    let value = 0.5 * (a + b);
    Ok(OffsetEstimate {
        value,
        coarse: c,
        correlation,
        search: max,
        fine_rmse: f(value),
    })
}

/// The offset of an evaluation with `opts`, set into `opts.sync.offset`, and
/// what was used: a fixed offset as given; `auto` [`estimate`]d on the ground
/// truth cropped to `opts.t_start`/`t_end` as the evaluation crops it, its
/// fine stage aligning SE3 when the evaluation does and Sim3 otherwise (an
/// offset needs an alignment, whatever the evaluation's). evalctl's `ape`/`rpe`
/// and the Python `ape`/`rpe`/`align`/`sync` resolve their offset here.
pub fn resolve(
    spec: OffsetSpec,
    gt: &Track,
    est: &Track,
    opts: &mut PrepareOptions,
) -> Result<OffsetReport, OffsetError> {
    match spec {
        OffsetSpec::Fixed(v) => {
            opts.sync.offset = v;
            Ok(OffsetReport::fixed(v))
        }
        OffsetSpec::Auto { max } => {
            let cropped;
            let g = if opts.t_start.is_some() || opts.t_end.is_some() {
                cropped = gt.crop(opts.t_start, opts.t_end);
                &cropped
            } else {
                gt
            };
            let e = estimate(g, est, max, opts.align != AlignMode::Se3)?;
            opts.sync.offset = e.value;
            Ok(e.report())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_the_spellings() {
        assert_eq!("auto".parse(), Ok(OffsetSpec::Auto { max: 1.0 }));
        assert_eq!("auto:0.25".parse(), Ok(OffsetSpec::Auto { max: 0.25 }));
        assert_eq!("-0.5".parse(), Ok(OffsetSpec::Fixed(-0.5)));
        assert!("auto:-1".parse::<OffsetSpec>().is_err());
        assert!("auto:x".parse::<OffsetSpec>().is_err());
        assert!("soon".parse::<OffsetSpec>().is_err());
        assert!("nan".parse::<OffsetSpec>().is_err());
    }

    #[test]
    fn refuses_a_track_without_rotation() {
        let mut gt = Track::new();
        for i in 0..500 {
            gt.push(
                i as f64 * 0.01,
                nalgebra::Vector3::new(i as f64 * 0.01, 0.0, 0.0),
                UnitQuaternion::identity(),
            );
        }
        let est = gt.clone();
        let e = estimate(&gt, &est, 1.0, true).expect_err("refuses");
        assert!(matches!(e, OffsetError::TooLittleRotation(_)), "{e}");
        assert!(e.to_string().contains("too little rotation"), "{e}");
        assert!(
            e.to_string().contains("within ±1 s"),
            "names the range: {e}"
        );
    }
}

#[cfg(test)]
mod data_tests {
    //! Real tracks: the RGBD-SLAM estimate of TUM fr1/xyz and KITTI seq 07's
    //! ground truth (both `../shared/data`, read-only), shifted by known offsets.
    use super::*;
    use nalgebra::Vector3;
    use rand::{Rng, SeedableRng};
    use std::path::Path;

    fn data(rel: &str) -> Track {
        let p = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../shared/data")
            .join(rel);
        crate::io::tum::read(&p)
            .unwrap_or_else(|e| panic!("fixture {rel}: {e}"))
            .track
    }

    fn shifted(t: &Track, delta: f64) -> Track {
        let mut s = t.clone();
        s.shift_time(delta);
        s
    }

    /// An estimate of KITTI 07 from its ground truth (fixed seed): a similarity
    /// away (s = 0.7, a rotation, a translation), a smooth drift (an
    /// integrated random walk, as odometry drifts: ~0.5 m over the 1101 poses)
    /// and per-pose noise (±5 cm, ±0.2°).
    fn kitti_estimate() -> (Track, Track) {
        let gt = data("kitti07_first160/groundtruth_full_seq07.txt");
        let tf = crate::Sim3::new(
            UnitQuaternion::from_euler_angles(0.2, -0.1, 1.0),
            Vector3::new(3.0, -1.0, 0.5),
            0.7,
        );
        let mut est = gt.transformed(&tf);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(16);
        let (mut drift, mut rate) = (Vector3::zeros(), Vector3::zeros());
        let mut n = || rng.random_range(-1.0..1.0);
        for (p, q) in est.positions.iter_mut().zip(est.orientations.iter_mut()) {
            rate += Vector3::new(n(), n(), n()) * 3e-5;
            drift += rate;
            *p += drift + Vector3::new(n(), n(), n()) * 0.05;
            let (a, b, c) = (n() * 0.0035, n() * 0.0035, n() * 0.0035);
            *q *= UnitQuaternion::from_euler_angles(a, b, c);
        }
        (gt, est)
    }

    const DELTAS: [f64; 7] = [-0.5, -0.3, -0.1, 0.0, 0.1, 0.3, 0.5];

    #[test]
    fn recovers_known_shifts_of_the_tum_estimate() {
        let gt = data("tum_fr1_xyz/groundtruth.txt");
        let est = data("tum_fr1_xyz/rgbdslam.txt");
        // Unshifted, this real estimate's ATE is smallest at +5.6 ms (evo
        // agrees in direction: the fixture's reference table has a lower ATE at --t_offset
        // 0.005 than at 0): less than a sixth of its 33 ms frame interval. The
        // data do not pin its offset down to 2 ms (docs/analysis.md, "Automatic time
        // offset": the minimiser is smooth and unique, but the halves of the
        // track give +0.5 and +13.1 ms and the rotation alone −15.8 ms; its poses
        // are stamped with the depth image's time, the colour image of each pair
        // is ~13 ms later: `the_real_estimate_is_stamped_with_depth_times_…`), so 0 is
        // checked on a track whose offset is known to be 0
        // (`recovers_zero_and_known_shifts_of_a_tum_estimate_with_zero_offset`).
        let base = estimate(&gt, &est, 1.0, true).expect("offset").value;
        assert!(base.abs() < 0.008, "unshifted: {base}");
        for d in DELTAS {
            let e = estimate(&gt, &shifted(&est, d), 1.0, true).expect("offset");
            assert!((e.value - (base - d)).abs() < 0.002, "shift {d}: {e:?}");
            assert!(e.correlation > 0.9, "{e:?}");
        }
    }

    /// Why the real estimate's offset is not known to be 0: RGBD-SLAM stamps
    /// each pose with the *depth* image's time, while the colour image of the
    /// same pair (whose features the pose is computed from) was taken about
    /// 13 ms later. Checked on the frames both fixtures share (the first 5 s
    /// of fr1/xyz, `tum_fr1_xyz_first150`, with the dataset's own rgb.txt and
    /// depth.txt): every estimate stamp there is a depth stamp, none a colour
    /// stamp, and the nearest colour frame is 8–17 ms later for 137 of the
    /// 144 poses (median 13.0 ms) and 15–23 ms earlier for the other 7.
    #[test]
    fn the_real_estimate_is_stamped_with_depth_times_not_colour_times() {
        let shared = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shared/data");
        // The first column of every non-comment line, as written.
        let stamps = |rel: &str| -> Vec<String> {
            let p = shared.join(rel);
            std::fs::read_to_string(&p)
                .unwrap_or_else(|e| panic!("fixture {}: {e}", p.display()))
                .lines()
                .filter(|l| !l.starts_with('#'))
                .filter_map(|l| l.split_whitespace().next().map(str::to_owned))
                .collect()
        };
        let rgb = stamps("tum_fr1_xyz_first150/rgb.txt");
        let depth = stamps("tum_fr1_xyz_first150/depth.txt");
        let value = |s: &String| s.parse::<f64>().expect("stamp");
        let last_depth = value(depth.last().expect("depth frames"));
        let est: Vec<String> = stamps("tum_fr1_xyz/rgbdslam.txt")
            .into_iter()
            .filter(|s| value(s) <= last_depth)
            .collect();
        assert_eq!(est.len(), 144);
        assert!(
            est.iter().all(|s| depth.contains(s)),
            "every stamp is a depth stamp"
        );
        assert!(
            !est.iter().any(|s| rgb.contains(s)),
            "no stamp is a colour stamp"
        );
        let rgb: Vec<f64> = rgb.iter().map(value).collect();
        let mut later = Vec::new();
        let mut earlier = 0;
        for t in est.iter().map(value) {
            let nearest = rgb
                .iter()
                .copied()
                .min_by(|a, b| (a - t).abs().total_cmp(&(b - t).abs()))
                .expect("colour frames");
            let d = (nearest - t) * 1e3;
            if d > 0.0 {
                assert!((7.9..17.3).contains(&d), "{d} ms");
                later.push(d);
            } else {
                assert!((-22.8..-15.1).contains(&d), "{d} ms");
                earlier += 1;
            }
        }
        assert_eq!((later.len(), earlier), (137, 7));
        later.sort_by(f64::total_cmp);
        let median = later[later.len() / 2];
        assert!((median - 13.0).abs() < 0.05, "median {median} ms");
    }

    /// The fine stage's pose set is fixed over its whole bracket: at every
    /// offset the interpolated association matches each of its poses. fr1/xyz's
    /// ground truth has one 110 ms gap (11 intervals), across which the
    /// association does not interpolate; without leaving out the poses that can
    /// fall into it, the matched count (and `f`) jumped with the offset.
    #[test]
    fn the_fine_stage_keeps_one_pose_set_across_its_bracket() {
        let gt = data("tum_fr1_xyz/groundtruth.txt");
        let est = data("tum_fr1_xyz/rgbdslam.txt");
        let (c, w) = (-0.0158, 0.05);
        let keep = fine_subset(&gt, &est, c - w, c + w);
        let sub = est.select(&keep);
        assert!(keep.len() > 700 && keep.len() < est.len(), "{}", keep.len());
        for k in 0..=400 {
            let o = c - w + 2.0 * w * k as f64 / 400.0;
            let opts = SyncOptions {
                method: SyncMethod::Interpolate,
                max_diff: 1e6,
                offset: o,
                max_gap: None,
            };
            let a = associate(&gt, &sub, &opts).expect("associate");
            assert_eq!(a.len(), keep.len(), "offset {o}");
        }
    }

    /// An estimate of fr1/xyz with a known zero offset: the ground truth
    /// interpolated at the real RGBD-SLAM estimate's stamps (30 Hz against the
    /// ground truth's 100 Hz, with its jitter and dropped frames), a similarity
    /// away, with a smooth drift (an integrated random walk, ~1 cm) and per-pose
    /// noise (±1 cm, ±0.3°), fixed seed.
    fn tum_estimate_with_zero_offset() -> (Track, Track) {
        let gt = data("tum_fr1_xyz/groundtruth.txt");
        let real = data("tum_fr1_xyz/rgbdslam.txt");
        let opts = SyncOptions {
            method: SyncMethod::Interpolate,
            max_diff: 1e6,
            offset: 0.0,
            max_gap: None,
        };
        let at_stamps = associate(&gt, &real, &opts).expect("associate").reference;
        let tf = crate::Sim3::new(
            UnitQuaternion::from_euler_angles(-0.4, 0.3, 2.0),
            Vector3::new(-1.0, 2.0, 0.3),
            1.3,
        );
        let mut est = at_stamps.transformed(&tf);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1616);
        let (mut drift, mut rate) = (Vector3::zeros(), Vector3::zeros());
        let mut n = || rng.random_range(-1.0..1.0);
        for (p, q) in est.positions.iter_mut().zip(est.orientations.iter_mut()) {
            rate += Vector3::new(n(), n(), n()) * 2e-6;
            drift += rate;
            *p += drift + Vector3::new(n(), n(), n()) * 0.01;
            let (a, b, c) = (n() * 0.005, n() * 0.005, n() * 0.005);
            *q *= UnitQuaternion::from_euler_angles(a, b, c);
        }
        (gt, est)
    }

    #[test]
    fn recovers_zero_and_known_shifts_of_a_tum_estimate_with_zero_offset() {
        let (gt, est) = tum_estimate_with_zero_offset();
        for d in DELTAS {
            let e = estimate(&gt, &shifted(&est, d), 1.0, true).expect("offset");
            assert!((e.value + d).abs() < 0.002, "shift {d}: {e:?}");
        }
    }

    #[test]
    fn recovers_known_shifts_of_a_kitti_track() {
        let (gt, est) = kitti_estimate();
        for d in DELTAS {
            let e = estimate(&gt, &shifted(&est, d), 1.0, true).expect("offset");
            assert!((e.value + d).abs() < 0.002, "shift {d}: {e:?}");
        }
    }
}

#[cfg(test)]
mod desk_tests {
    //! A track shaped like TUM fr2/desk with ORB-SLAM2 RGB-D (evo's test data
    //! `fr2_desk_groundtruth.txt` / `fr2_desk_ORB.txt`), generated from a fixed
    //! seed: 99 s of slow desk motion, mostly translational; the ground truth
    //! at 100 Hz with ~200 short gaps, a few long ones and one of 12 s (which,
    //! without the merge of [`fine_windows`], leaves a whole window of the fine
    //! stage's piecewise alignment empty and the aligned ATE undefined at
    //! every offset), one duplicate stamp; the
    //! estimate at 30 Hz with jitter and dropped frames, its last stamp after
    //! the ground truth's end, and a true offset of 0.
    use super::*;
    use nalgebra::Vector3;
    use rand::{Rng, SeedableRng};

    const T0: f64 = 1_311_868_163.87;
    const SPAN: f64 = 99.4;

    /// The true pose at `t` (seconds after T0): sums of slow sinusoids,
    /// ~0.1 m/s and a few °/s.
    fn truth(t: f64) -> (Vector3<f64>, UnitQuaternion<f64>) {
        let s = |a: f64, period: f64, phase: f64| {
            a * (std::f64::consts::TAU * t / period + phase).sin()
        };
        let p = Vector3::new(
            s(0.6, 41.0, 0.0) + s(0.08, 6.3, 1.0) + s(0.02, 2.1, 0.3),
            s(0.4, 29.0, 1.2) + s(0.06, 4.7, 2.0) + s(0.015, 1.7, 0.9),
            1.4 + s(0.1, 17.0, 0.4) + s(0.02, 3.1, 2.5),
        );
        let yaw = s(0.35, 37.0, 0.5) + s(0.04, 5.3, 1.1) + s(0.01, 1.9, 0.2);
        let pitch = s(0.06, 13.0, 2.2) + s(0.015, 3.7, 0.7);
        let roll = s(0.03, 9.0, 1.9) + s(0.01, 2.9, 0.1);
        (p, UnitQuaternion::from_euler_angles(roll, pitch, yaw))
    }

    fn desk() -> (Track, Track) {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(2026);
        // Ground truth: 100 Hz, ±0.3 ms jitter; gaps (dropped runs).
        let n = (SPAN / 0.01) as usize;
        let mut drop = vec![false; n + 1];
        for _ in 0..240 {
            let a = rng.random_range(0..n);
            let len = rng.random_range(3..7);
            drop[a..(a + len).min(n)].iter_mut().for_each(|d| *d = true);
        }
        for (start, secs) in [
            (8.0, 0.31),
            (21.0, 0.76),
            (33.5, 1.42),
            (47.0, 2.22),
            (55.0, 12.0),
        ] {
            let a = (start / 0.01) as usize;
            drop[a..a + (secs / 0.01) as usize]
                .iter_mut()
                .for_each(|d| *d = true);
        }
        let mut gt = Track::new();
        for (k, &dropped) in drop.iter().enumerate() {
            if dropped && k > 0 && k < n {
                continue;
            }
            let t = k as f64 * 0.01 + rng.random_range(-0.0003..0.0003);
            let (p, q) = truth(t);
            gt.push(T0 + t, p, q);
            if k == n / 2 + 37 {
                gt.push(T0 + t, p, q); // one duplicate stamp
            }
        }
        // Estimate: 30 Hz from 0.5 s in, ±3 ms jitter, 4 % dropped frames, the
        // last stamp 25 ms after the ground truth's end; an SE3 away, with a
        // smooth drift (~1 cm) and per-pose noise (±3 mm, ±0.2°).
        let tf = crate::Sim3::new(
            UnitQuaternion::from_euler_angles(0.3, -0.2, 1.7),
            Vector3::new(0.4, -1.2, 0.8),
            1.0,
        );
        let (mut drift, mut rate) = (Vector3::zeros(), Vector3::zeros());
        let mut est = Track::new();
        let frames = ((SPAN - 0.5) * 30.0) as usize;
        for k in 0..=frames {
            let last = k == frames;
            if !last && k > 0 && rng.random_range(0.0..1.0) < 0.04 {
                continue;
            }
            let t = if last {
                gt.stamps[gt.len() - 1] - T0 + 0.025
            } else {
                0.5 + k as f64 / 30.0 + rng.random_range(-0.003..0.003)
            };
            let (p, q) = truth(t);
            let mut n3 = |a: f64| {
                Vector3::new(
                    rng.random_range(-a..a),
                    rng.random_range(-a..a),
                    rng.random_range(-a..a),
                )
            };
            rate += n3(2e-7);
            drift += rate;
            let p = tf.apply_point(&p) + drift + n3(0.003);
            let e = n3(0.0035);
            let q = tf.rotation * q * UnitQuaternion::from_euler_angles(e.x, e.y, e.z);
            est.push(T0 + t, p, q);
        }
        (gt, est)
    }

    fn shifted(t: &Track, delta: f64) -> Track {
        let mut s = t.clone();
        s.shift_time(delta);
        s
    }

    #[test]
    fn the_generated_track_has_the_real_ones_shape() {
        let (gt, est) = desk();
        assert!((gt.stamps[gt.len() - 1] - gt.stamps[0] - SPAN).abs() < 0.01);
        assert_eq!(gt.stamps.windows(2).filter(|w| w[1] == w[0]).count(), 1);
        let gaps: Vec<f64> = gt
            .stamps
            .windows(2)
            .map(|w| w[1] - w[0])
            .filter(|d| *d > 0.04)
            .collect();
        assert!(gaps.len() > 150, "{} gaps", gaps.len());
        assert!(gaps.iter().any(|d| *d > 11.9), "a 12 s gap");
        assert!((2700..2900).contains(&est.len()), "{}", est.len());
        let outside = est
            .stamps
            .iter()
            .filter(|&&t| t < gt.stamps[0] || t > gt.stamps[gt.len() - 1])
            .count();
        assert_eq!(outside, 1);
    }

    /// `resolve` sets the offset it reports into the options: a fixed one as
    /// given; `auto` estimated on the ground truth cropped to the evaluation's
    /// window, Sim3 in the fine stage unless the evaluation aligns SE3.
    #[test]
    fn resolve_crops_the_ground_truth_and_picks_the_fine_alignment() {
        let (gt, est) = desk();
        let est = shifted(&est, 0.1);
        let mut opts = PrepareOptions::default();
        let r = resolve(OffsetSpec::Fixed(0.25), &gt, &est, &mut opts).expect("fixed");
        assert_eq!(opts.sync.offset, 0.25);
        assert_eq!(r.value, 0.25);
        assert_eq!(r.method, OffsetReport::fixed(0.25).method);
        let t_start = Some(T0 + 30.0);
        for (align, with_scale) in [(AlignMode::Se3, false), (AlignMode::Sim3, true)] {
            let mut opts = PrepareOptions {
                align,
                t_start,
                ..Default::default()
            };
            let r = resolve(OffsetSpec::Auto { max: 1.0 }, &gt, &est, &mut opts).expect("auto");
            let want = estimate(&gt.crop(t_start, None), &est, 1.0, with_scale).expect("offset");
            assert_eq!(r.value.to_bits(), want.value.to_bits(), "{align:?}");
            assert_eq!(opts.sync.offset.to_bits(), want.value.to_bits());
            assert_eq!(r.coarse.map(f64::to_bits), Some(want.coarse.to_bits()));
            let uncropped = estimate(&gt, &est, 1.0, with_scale).expect("offset");
            let other = estimate(&gt.crop(t_start, None), &est, 1.0, !with_scale).expect("offset");
            assert!(
                uncropped.value != want.value && other.value != want.value,
                "the crop and the fine alignment each change the value: {uncropped:?} {other:?}"
            );
            assert!((r.value + 0.1).abs() < 0.002, "{r:?}");
        }
    }

    #[test]
    fn recovers_known_shifts_of_a_desk_track() {
        let (gt, est) = desk();
        for scale in [false, true] {
            for d in [-0.5, -0.3, -0.1, -0.02, 0.0, 0.02, 0.1, 0.3, 0.5] {
                let e = estimate(&gt, &shifted(&est, d), 1.0, scale)
                    .unwrap_or_else(|e| panic!("shift {d}, sim3 {scale}: {e}"));
                assert!(
                    (e.value + d).abs() < 0.002,
                    "shift {d}, sim3 {scale}: {e:?}"
                );
            }
        }
    }

    /// Unshifted, the value found is (to 1 %) the minimum of the estimator's
    /// own criterion — the aligned ATE of its fixed pose set and windows —
    /// over a 1 ms grid spanning the fine stage's bracket.
    #[test]
    fn the_unshifted_desk_offset_minimises_the_aligned_ate_on_a_1_ms_grid() {
        let (gt, est) = desk();
        for scale in [false, true] {
            let e = estimate(&gt, &est, 1.0, scale).expect("offset");
            assert!(e.value.abs() < 0.002, "{e:?}");
            let (_, _, h) = coarse(&gt, &est, 1.0).expect("coarse");
            let w = (4.0 * h).max(0.05);
            let (lo, hi) = (e.coarse - w, e.coarse + w);
            let sub = est.select(&fine_subset(&gt, &est, lo, hi));
            let windows = fine_windows(&sub, scale);
            let f = |o: f64| aligned_rmse(&gt, &sub, &windows, o, scale).expect("defined");
            let steps = ((hi - lo) / 0.001).floor() as usize;
            let min = (0..=steps)
                .map(|k| f(lo + k as f64 * 0.001))
                .fold(f64::INFINITY, f64::min);
            assert!(e.fine_rmse <= 1.01 * min, "{e:?}, grid minimum {min}");
            assert!((f(e.value) - e.fine_rmse).abs() < 1e-12);
        }
    }

    /// The keyframes of a monocular run (as `fr2_desk_ORB_kf_mono.txt`: ~150
    /// poses, median 0.37 s apart, gaps up to 3 s, a scale away): Sim3 finds
    /// the shift from a few poses per window.
    #[test]
    fn recovers_known_shifts_of_desk_keyframes_with_sim3() {
        let (gt, est) = desk();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(157);
        let (mut keep, mut next) = (Vec::new(), est.stamps[0] + 6.0);
        for (i, &t) in est.stamps.iter().enumerate() {
            if t >= next {
                keep.push(i);
                let gap = if rng.random_range(0.0..1.0) < 0.08 {
                    rng.random_range(1.5..3.2)
                } else {
                    rng.random_range(0.03..0.6)
                };
                next = t + gap;
            }
        }
        let mut kf = est.select(&keep);
        kf.positions.iter_mut().for_each(|p| *p *= 0.45);
        assert!((120..220).contains(&kf.len()), "{}", kf.len());
        for d in [-0.5, -0.1, 0.0, 0.1, 0.5] {
            let e = estimate(&gt, &shifted(&kf, d), 1.0, true)
                .unwrap_or_else(|e| panic!("shift {d}: {e}"));
            assert!((e.value + d).abs() < 0.002, "shift {d}: {e:?}");
        }
    }

    /// evo's own fr2/desk files, when a directory holding them is given
    /// (`EVALCTL_EVO_DATA` = evo's source distribution's `test/data`; not
    /// downloaded by the test): both estimates get an offset whose aligned
    /// ATE is the minimum of the 1 ms grid over the bracket to 1 %.
    #[test]
    fn evos_fr2_desk_files_when_present() {
        let Some(dir) = std::env::var_os("EVALCTL_EVO_DATA") else {
            eprintln!("skipped: EVALCTL_EVO_DATA (evo's test/data directory) is not set");
            return;
        };
        let dir = std::path::PathBuf::from(dir);
        let read = |f: &str| {
            crate::io::tum::read(&dir.join(f))
                .unwrap_or_else(|e| panic!("{f}: {e}"))
                .track
        };
        let gt = read("fr2_desk_groundtruth.txt");
        for (f, scale) in [
            ("fr2_desk_ORB.txt", false),
            ("fr2_desk_ORB_kf_mono.txt", true),
        ] {
            let est = read(f);
            for max in [0.05, 0.2, 0.5, 1.0, 2.0] {
                let e = estimate(&gt, &est, max, scale).unwrap_or_else(|e| panic!("{f}: {e}"));
                assert!(e.value.abs() < 0.01, "{f}: {e:?}");
            }
            let e = estimate(&gt, &est, 1.0, scale).expect("offset");
            let (_, _, h) = coarse(&gt, &est, 1.0).expect("coarse");
            let w = (4.0 * h).max(0.05);
            let (lo, hi) = (e.coarse - w, e.coarse + w);
            let sub = est.select(&fine_subset(&gt, &est, lo, hi));
            let windows = fine_windows(&sub, scale);
            let f_at = |o: f64| aligned_rmse(&gt, &sub, &windows, o, scale).expect("defined");
            let min = (0..=((hi - lo) / 0.001).floor() as usize)
                .map(|k| f_at(lo + k as f64 * 0.001))
                .fold(f64::INFINITY, f64::min);
            eprintln!(
                "{f}: {:+.3} ms, {:.7} m (1 ms grid minimum {min:.7} m)",
                e.value * 1e3,
                e.fine_rmse
            );
            assert!(e.fine_rmse <= 1.01 * min, "{f}: {e:?}, grid minimum {min}");
        }
    }

    /// A refusal of the fine stage names the offsets it tried and why: an
    /// estimate that turns in place (the coarse stage has its rotation) but
    /// has no spatial extent cannot be aligned at any offset.
    #[test]
    fn a_fine_stage_refusal_names_the_range_and_the_reason() {
        let (gt, est) = desk();
        let mut still = est.clone();
        still
            .positions
            .iter_mut()
            .for_each(|p| *p = Vector3::zeros());
        let e = estimate(&gt, &still, 1.0, true).expect_err("refuses");
        let msg = e.to_string();
        assert!(
            msg.contains("over the offsets -0.0") && msg.contains(" … +0.0"),
            "{msg}"
        );
        assert!(msg.contains("coarse offset"), "{msg}");
        assert!(msg.contains("no spatial extent"), "{msg}");
    }

    /// Every window of the fine stage holds enough poses to be aligned, also
    /// where the 12 s gap of the ground truth leaves one of the equal time
    /// pieces empty.
    #[test]
    fn no_fine_window_is_empty_across_a_long_ground_truth_gap() {
        let (gt, est) = desk();
        let sub = est.select(&fine_subset(&gt, &est, -0.05, 0.05));
        let windows = fine_windows(&sub, false);
        assert!(windows.len() >= 6, "{windows:?}");
        assert_eq!(windows[0].start, 0);
        assert_eq!(windows[windows.len() - 1].end, sub.len());
        for w in windows.windows(2) {
            assert_eq!(w[0].end, w[1].start);
        }
        assert!(
            windows.iter().all(|r| r.len() >= MIN_WINDOW_POSES),
            "{windows:?}"
        );
    }
}
