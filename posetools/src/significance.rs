//! Confidence and significance for rankings: bootstrap confidence intervals
//! of a median, the Mann–Whitney U test, the Wilcoxon signed-rank test and
//! Holm's step-down correction. Pure functions on `f64` samples; each follows
//! scipy's definition (`scipy.stats`), against which the tests check it.
//!
//! ## Bootstrap CI of the median ([`bootstrap_median_ci`])
//! `B` resamples of size `n` drawn with replacement (ChaCha8 seeded with
//! `seed`: the same inputs and seed give the same interval), the median of
//! each (numpy semantics), and the percentile interval
//! `[q_{(1−level)/2}, q_{(1+level)/2}]` of the `B` medians, quantiles by
//! linear interpolation between order statistics (numpy's default
//! `percentile`: `q_p = v_⌊h⌋ + (h − ⌊h⌋)(v_⌊h⌋+1 − v_⌊h⌋)`, `h = p(B − 1)`).
//! (Efron & Tibshirani, *An Introduction to the Bootstrap*, 1993, ch. 13.)
//!
//! ## Mann–Whitney U ([`mann_whitney_u`], two-sided)
//! Ranks of the pooled sample (ties: mid-ranks), `U₁ = R₁ − n₁(n₁+1)/2`,
//! `U₂ = n₁n₂ − U₁`, `U = max(U₁, U₂)`.
//! - *exact* (no ties, and `n₁ ≤ 8` or `n₂ ≤ 8`, scipy's `method="auto"`
//!   rule): `p = min(1, 2·P(U′ ≥ U))` with the null distribution of `U′`
//!   counted by the recursion `c(m, n, u) = c(m−1, n, u−n) + c(m, n−1, u)`
//!   (Mann & Whitney 1947), divided by `C(n₁+n₂, n₁)`;
//! - *asymptotic* otherwise: `z = (U − n₁n₂/2 − ½) / σ`,
//!   `σ² = n₁n₂/12 · ((n+1) − Σ(t³−t)/(n(n−1)))` (t: sizes of tie groups,
//!   n = n₁ + n₂), `p = min(1, 2·(1 − Φ(z)))` — scipy's continuity-corrected
//!   normal approximation.
//!
//! ## Wilcoxon signed-rank ([`wilcoxon`], two-sided, paired)
//! Differences `d = x − y`, zeros dropped (scipy `zero_method="wilcox"`),
//! ranks of `|d|` (mid-ranks), `R⁺ = Σ_{d>0} rank`, `R⁻ = Σ_{d<0} rank`,
//! statistic `T = min(R⁺, R⁻)`.
//! - *exact* (no ties, no zeros, n ≤ 50, scipy's `method="auto"`):
//!   `p = min(1, 2·P(R′ ≤ T))`, the null distribution of `R′` counted over the
//!   `2ⁿ` sign patterns;
//! - *asymptotic* otherwise: `z = (T − n(n+1)/4) / σ`,
//!   `σ² = n(n+1)(2n+1)/24 − Σ(t³−t)/48`, `p = 2·Φ(z)` (no continuity
//!   correction, scipy's default).
//!
//! (Wilcoxon 1945; Hollander, Wolfe & Chicken, *Nonparametric Statistical
//! Methods*, 3rd ed., 2014, ch. 3–4.)
//!
//! ## What a rank test can reach ([`mann_whitney_min_p`], [`wilcoxon_min_p`])
//! The exact tests have a floor: the most extreme arrangement has probability
//! `1/C(n₁+n₂, n₁)` (U) or `2⁻ⁿ` (signed ranks), so the two-sided p is never
//! below `2/C(n₁+n₂, n₁)` or `2¹⁻ⁿ`. 3 trials against 3 give at best 0.1 and
//! 5 sequences at best 0.0625: such a test *cannot* reject at α = 0.05, and a
//! pair it does not separate is undecidable, not tied. Holm's adjusted p is
//! non-decreasing in every raw p, so the smallest adjusted p a pair can reach
//! is [`holm`] of the floors ([`mann_whitney_trials_needed`] and
//! [`wilcoxon_sequences_needed`] give the sizes that get below a level).
//!
//! ## Welch's t on log values ([`welch_log_ratio`], two-sided)
//! `a = ln x`, `b = ln y`, `d = ā − b̄`, `s² = v_a/n₁ + v_b/n₂` (sample
//! variances, ddof 1), `t = d/s`, Welch–Satterthwaite
//! `ν = s⁴ / ((v_a/n₁)²/(n₁−1) + (v_b/n₂)²/(n₂−1))`, `p = 2·P(T_ν ≥ |t|)`;
//! the effect is the ratio of geometric means `e^d` with the CI
//! `e^{d ± t_{ν,(1+level)/2}·s}` — scipy's `ttest_ind(ln x, ln y,
//! equal_var=False)` and its `confidence_interval`. Errors of repeated trials
//! are positive and spread multiplicatively, so the log scale is the natural
//! one, and unlike a rank or permutation test the p has no floor: 3 trials
//! against 3 separate two algorithms whose spreads are small beside their gap.
//! It needs n ≥ 2 on each side and some spread: one group without spread
//! (a deterministic algorithm) is fine (ν = n − 1 of the other), two are not
//! ([`NotApplicable::NoSpread`]). [`paired_log_ratio`] is the paired form
//! (scipy's `ttest_rel(ln x, ln y)`: `t = d̄/(s_d/√n)`, ν = n − 1) for
//! per-sequence medians. Student's t distribution: `P(T_ν ≥ t) =
//! ½·I_{ν/(ν+t²)}(ν/2, ½)`, the regularised incomplete beta by its continued
//! fraction (Lentz; Press et al., *Numerical Recipes*, 3rd ed., §6.4),
//! quantiles by bisection.
//!
//! ## Holm ([`holm`])
//! For `m` p-values sorted ascending `p₍₁₎ ≤ … ≤ p₍ₘ₎`, the adjusted values
//! `p̃₍ᵢ₎ = max_{j ≤ i} min(1, (m − j + 1) p₍ⱼ₎)`; reject where `p̃ < α`.
//! Controls the family-wise error rate (Holm, Scand. J. Statist. 6, 1979).

use rand::{Rng, SeedableRng};
use serde::{Deserialize, Serialize};

/// The default number of bootstrap resamples.
pub const BOOTSTRAP_RESAMPLES: usize = 10_000;
/// The default bootstrap seed (fixed: reports are reproducible).
pub const BOOTSTRAP_SEED: u64 = 20_260_101;

/// A two-sided confidence interval.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Interval {
    pub lo: f64,
    pub hi: f64,
}

/// numpy's `median` of a slice (NaN when empty).
fn median_of(v: &mut [f64]) -> f64 {
    let n = v.len();
    if n == 0 {
        return f64::NAN;
    }
    v.sort_unstable_by(f64::total_cmp);
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// numpy's default (`linear`) percentile of sorted values, `p` ∈ [0, 1].
pub fn quantile_sorted(sorted: &[f64], p: f64) -> f64 {
    let n = sorted.len();
    if n == 0 {
        return f64::NAN;
    }
    let h = p * (n - 1) as f64;
    let lo = h.floor() as usize;
    let hi = (lo + 1).min(n - 1);
    sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo])
}

/// Percentile bootstrap CI of the median (see the module docs); `None` for an
/// empty sample or `resamples == 0`.
pub fn bootstrap_median_ci(
    values: &[f64],
    level: f64,
    resamples: usize,
    seed: u64,
) -> Option<Interval> {
    let n = values.len();
    if n == 0 || resamples == 0 || !(level > 0.0 && level < 1.0) {
        return None;
    }
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut buf = vec![0.0; n];
    let mut medians = Vec::with_capacity(resamples);
    for _ in 0..resamples {
        for b in buf.iter_mut() {
            *b = values[rng.random_range(0..n)];
        }
        medians.push(median_of(&mut buf));
    }
    medians.sort_unstable_by(f64::total_cmp);
    Some(Interval {
        lo: quantile_sorted(&medians, (1.0 - level) / 2.0),
        hi: quantile_sorted(&medians, (1.0 + level) / 2.0),
    })
}

/// Mid-ranks (1-based) of `v` and the sizes of its tie groups.
fn ranks(v: &[f64]) -> (Vec<f64>, Vec<usize>) {
    let mut idx: Vec<usize> = (0..v.len()).collect();
    idx.sort_by(|&a, &b| v[a].total_cmp(&v[b]));
    let mut r = vec![0.0; v.len()];
    let mut ties = Vec::new();
    let mut i = 0;
    while i < idx.len() {
        let mut j = i;
        while j + 1 < idx.len() && v[idx[j + 1]] == v[idx[i]] {
            j += 1;
        }
        let mid = (i + j) as f64 / 2.0 + 1.0;
        for &k in &idx[i..=j] {
            r[k] = mid;
        }
        if j > i {
            ties.push(j - i + 1);
        }
        i = j + 1;
    }
    (r, ties)
}

/// Standard normal survival function 1 − Φ(z), accurate in the tails.
pub fn norm_sf(z: f64) -> f64 {
    0.5 * libm::erfc(z / std::f64::consts::SQRT_2)
}

/// Which distribution gave a p-value.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PMethod {
    Exact,
    Asymptotic,
    /// All 2ⁿ sign patterns of the (mid-)ranks (Wilcoxon with ties, n ≤ 13).
    Permutation,
}

/// A test's statistic and two-sided p-value.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TestResult {
    pub statistic: f64,
    pub p: f64,
    pub method: PMethod,
}

/// Number of arrangements with U′ = u for sizes (m, n): `counts[u]`, u ∈ 0..=mn.
fn mwu_counts(m: usize, n: usize) -> Vec<f64> {
    // c[j][u] for the current m over n' = 0..=n; iterate m upwards.
    // c(0, n', u) = [u == 0]; c(m', 0, u) = [u == 0].
    let mn = m * n;
    let mut prev: Vec<Vec<f64>> = (0..=n)
        .map(|_| {
            let mut v = vec![0.0; mn + 1];
            v[0] = 1.0;
            v
        })
        .collect();
    for _mi in 1..=m {
        let mut cur: Vec<Vec<f64>> = Vec::with_capacity(n + 1);
        let mut z = vec![0.0; mn + 1];
        z[0] = 1.0;
        cur.push(z);
        for ni in 1..=n {
            let mut v = vec![0.0; mn + 1];
            for (u, slot) in v.iter_mut().enumerate() {
                let a = if u >= ni { prev[ni][u - ni] } else { 0.0 };
                *slot = a + cur[ni - 1][u];
            }
            cur.push(v);
        }
        prev = cur;
    }
    prev.pop().unwrap_or_default()
}

/// Two-sided Mann–Whitney U test of `x` against `y` (see the module docs);
/// `statistic` is scipy's: U₁ of `x`. `None` when a sample is empty.
pub fn mann_whitney_u(x: &[f64], y: &[f64]) -> Option<TestResult> {
    mann_whitney_u_with(x, y, None)
}

/// [`mann_whitney_u`] forcing the exact or asymptotic p (`None`: scipy's auto
/// rule; `Permutation` is the exact count here).
pub fn mann_whitney_u_with(x: &[f64], y: &[f64], method: Option<PMethod>) -> Option<TestResult> {
    let (n1, n2) = (x.len(), y.len());
    if n1 == 0 || n2 == 0 {
        return None;
    }
    let pooled: Vec<f64> = x.iter().chain(y).copied().collect();
    let (r, ties) = ranks(&pooled);
    let r1: f64 = r[..n1].iter().sum();
    let u1 = r1 - (n1 * (n1 + 1)) as f64 / 2.0;
    let u2 = (n1 * n2) as f64 - u1;
    let u = u1.max(u2);
    let method = method.unwrap_or(if (n1 > 8 && n2 > 8) || !ties.is_empty() {
        PMethod::Asymptotic
    } else {
        PMethod::Exact
    });
    let p = match method {
        PMethod::Exact | PMethod::Permutation => {
            let c = mwu_counts(n1.min(n2), n1.max(n2));
            let total: f64 = c.iter().sum();
            let k = u.ceil() as usize;
            let tail: f64 = c[k.min(c.len())..].iter().sum();
            2.0 * tail / total
        }
        PMethod::Asymptotic => {
            let n = (n1 + n2) as f64;
            let tie: f64 = ties.iter().map(|&t| (t * t * t - t) as f64).sum();
            let s = ((n1 * n2) as f64 / 12.0 * ((n + 1.0) - tie / (n * (n - 1.0)))).sqrt();
            if s == 0.0 {
                1.0
            } else {
                let z = (u - (n1 * n2) as f64 / 2.0 - 0.5) / s;
                2.0 * norm_sf(z)
            }
        }
    };
    Some(TestResult {
        statistic: u1,
        p: p.clamp(0.0, 1.0),
        method,
    })
}

/// Two-sided Wilcoxon signed-rank test of the pairs `(x[i], y[i])` (see the
/// module docs); `statistic` = min(R⁺, R⁻) (scipy's). `None` when the lengths
/// differ or every difference is zero.
pub fn wilcoxon(x: &[f64], y: &[f64]) -> Option<TestResult> {
    wilcoxon_with(x, y, None)
}

/// [`wilcoxon`] forcing the exact or asymptotic p (`None`: scipy's auto rule).
pub fn wilcoxon_with(x: &[f64], y: &[f64], method: Option<PMethod>) -> Option<TestResult> {
    if x.len() != y.len() {
        return None;
    }
    let d_all: Vec<f64> = x.iter().zip(y).map(|(a, b)| a - b).collect();
    let n_all = d_all.len();
    let had_zeros = d_all.contains(&0.0);
    let d: Vec<f64> = d_all.into_iter().filter(|v| *v != 0.0).collect();
    let n = d.len();
    if n == 0 {
        return None;
    }
    let abs: Vec<f64> = d.iter().map(|v| v.abs()).collect();
    let (r, ties) = ranks(&abs);
    let r_plus: f64 = d
        .iter()
        .zip(&r)
        .filter(|(v, _)| **v > 0.0)
        .map(|(_, r)| r)
        .sum();
    let r_minus: f64 = d
        .iter()
        .zip(&r)
        .filter(|(v, _)| **v < 0.0)
        .map(|(_, r)| r)
        .sum();
    let t = r_plus.min(r_minus);
    let method = method.unwrap_or(if n_all > 50 {
        PMethod::Asymptotic
    } else if ties.is_empty() && !had_zeros {
        PMethod::Exact
    } else if n_all <= 13 {
        PMethod::Permutation
    } else {
        PMethod::Asymptotic
    });
    let p = match method {
        PMethod::Exact => {
            // counts[s] = number of sign patterns with R⁺ = s (ranks 1..n).
            let max = n * (n + 1) / 2;
            let mut c = vec![0.0; max + 1];
            c[0] = 1.0;
            for k in 1..=n {
                for s in (k..=max).rev() {
                    c[s] += c[s - k];
                }
            }
            let total = 2f64.powi(n as i32);
            let k = t.floor() as usize;
            let lower: f64 = c[..=k.min(max)].iter().sum();
            2.0 * lower / total
        }
        PMethod::Permutation => {
            // scipy permutation_test(permutation_type="samples") on R⁺, with
            // its relative tolerance for equal statistics.
            let tol = 1e-14 * r_plus.abs().max(1.0);
            let (mut le, mut ge) = (0u64, 0u64);
            for mask in 0u64..(1u64 << n) {
                let s: f64 = (0..n).filter(|k| mask >> k & 1 == 1).map(|k| r[k]).sum();
                if s <= r_plus + tol {
                    le += 1;
                }
                if s >= r_plus - tol {
                    ge += 1;
                }
            }
            2.0 * le.min(ge) as f64 / (1u64 << n) as f64
        }
        PMethod::Asymptotic => {
            let nf = n as f64;
            let tie: f64 = ties.iter().map(|&t| (t * t * t - t) as f64).sum();
            let var = nf * (nf + 1.0) * (2.0 * nf + 1.0) / 24.0 - tie / 48.0;
            if var <= 0.0 {
                1.0
            } else {
                let z = (t - nf * (nf + 1.0) / 4.0) / var.sqrt();
                2.0 * norm_sf(-z)
            }
        }
    };
    Some(TestResult {
        statistic: t,
        p: p.clamp(0.0, 1.0),
        method,
    })
}

/// C(n, k) as a float (exact up to 2⁵³).
fn binomial(n: usize, k: usize) -> f64 {
    let k = k.min(n - k);
    (0..k).fold(1.0, |acc, i| acc * (n - i) as f64 / (i + 1) as f64)
}

/// The smallest two-sided p the exact Mann–Whitney U test can give for
/// samples of `n1` and `n2`: `2/C(n1+n2, n1)` (1 when a sample is empty).
pub fn mann_whitney_min_p(n1: usize, n2: usize) -> f64 {
    if n1 == 0 || n2 == 0 {
        return 1.0;
    }
    (2.0 / binomial(n1 + n2, n1)).min(1.0)
}

/// The smallest two-sided p the exact Wilcoxon signed-rank test can give for
/// `n` pairs: `2¹⁻ⁿ` (1 when `n` ≤ 1).
pub fn wilcoxon_min_p(n: usize) -> f64 {
    if n == 0 {
        return 1.0;
    }
    2f64.powi(1 - n as i32).min(1.0)
}

/// The fewest trials `n` (the same for both samples) for which the exact U
/// test can reach p < `level`.
pub fn mann_whitney_trials_needed(level: f64) -> usize {
    (1..64)
        .find(|&n| mann_whitney_min_p(n, n) < level)
        .unwrap_or(64)
}

/// The fewest pairs for which the exact signed-rank test can reach p < `level`.
pub fn wilcoxon_sequences_needed(level: f64) -> usize {
    (1..1100)
        .find(|&n| wilcoxon_min_p(n) < level)
        .unwrap_or(1100)
}

/// Why a t-test on log values does not apply.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum NotApplicable {
    /// Fewer than 2 values on a side (no variance).
    TooFew,
    /// No spread at all (every value the same in both samples, or every
    /// paired difference the same): the t statistic is undefined.
    NoSpread,
    /// A value ≤ 0 or not finite (no logarithm).
    NotPositive,
}

impl NotApplicable {
    /// For people.
    pub fn text(self) -> &'static str {
        match self {
            NotApplicable::TooFew => "fewer than 2 values",
            NotApplicable::NoSpread => "no spread (every value identical)",
            NotApplicable::NotPositive => "a value ≤ 0",
        }
    }
}

/// A t-test on log values: `x` against `y` as the ratio of their geometric
/// means.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LogRatio {
    /// t statistic of `ln x − ln y`.
    pub statistic: f64,
    /// Degrees of freedom (Welch–Satterthwaite, or n − 1 paired).
    pub df: f64,
    /// Two-sided p.
    pub p: f64,
    /// Geometric mean of `x` over that of `y` (`e^(mean ln x − mean ln y)`).
    pub ratio: f64,
    /// CI of `ratio` at the level asked for.
    pub ci: Interval,
}

fn logs(v: &[f64]) -> Result<Vec<f64>, NotApplicable> {
    if v.iter().any(|x| !(x.is_finite() && *x > 0.0)) {
        return Err(NotApplicable::NotPositive);
    }
    Ok(v.iter().map(|x| x.ln()).collect())
}

/// Mean and sample variance (ddof 1); 0 when the values agree to rounding
/// (identical trials, or the logs of equal ratios: a rounded mean or log would
/// leave a spurious ~1e-33 variance and an infinite t).
fn mean_var(v: &[f64]) -> (f64, f64) {
    let (lo, hi) = v
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(*x), b.max(*x))
        });
    if hi - lo <= 1e-12 * hi.abs().max(lo.abs()).max(1.0) {
        return (v.iter().sum::<f64>() / v.len() as f64, 0.0);
    }
    let n = v.len() as f64;
    let m = v.iter().sum::<f64>() / n;
    let var = v.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / (n - 1.0);
    (m, var)
}

fn log_ratio(d: f64, se: f64, df: f64, level: f64) -> LogRatio {
    let t = d / se;
    let q = student_t_quantile((1.0 + level) / 2.0, df);
    LogRatio {
        statistic: t,
        df,
        p: (2.0 * student_t_sf(t.abs(), df)).min(1.0),
        ratio: d.exp(),
        ci: Interval {
            lo: (d - q * se).exp(),
            hi: (d + q * se).exp(),
        },
    }
}

/// Welch's t-test of `ln x` against `ln y` (see the module docs).
pub fn welch_log_ratio(x: &[f64], y: &[f64], level: f64) -> Result<LogRatio, NotApplicable> {
    if x.len() < 2 || y.len() < 2 {
        return Err(NotApplicable::TooFew);
    }
    let (a, b) = (logs(x)?, logs(y)?);
    let ((ma, va), (mb, vb)) = (mean_var(&a), mean_var(&b));
    let (na, nb) = (a.len() as f64, b.len() as f64);
    let (ea, eb) = (va / na, vb / nb);
    let s2 = ea + eb;
    if s2 <= 0.0 {
        return Err(NotApplicable::NoSpread);
    }
    let df = s2 * s2 / (ea * ea / (na - 1.0) + eb * eb / (nb - 1.0));
    Ok(log_ratio(ma - mb, s2.sqrt(), df, level))
}

/// The paired t-test of `ln x[i] − ln y[i]` (see the module docs).
pub fn paired_log_ratio(x: &[f64], y: &[f64], level: f64) -> Result<LogRatio, NotApplicable> {
    if x.len() != y.len() || x.len() < 2 {
        return Err(NotApplicable::TooFew);
    }
    let (a, b) = (logs(x)?, logs(y)?);
    let d: Vec<f64> = a.iter().zip(&b).map(|(p, q)| p - q).collect();
    let (m, v) = mean_var(&d);
    if v <= 0.0 {
        return Err(NotApplicable::NoSpread);
    }
    let n = d.len() as f64;
    Ok(log_ratio(m, (v / n).sqrt(), n - 1.0, level))
}

/// The regularised incomplete beta function `I_x(a, b)`.
fn inc_beta(x: f64, a: f64, b: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    if x >= 1.0 {
        return 1.0;
    }
    let ln_front =
        libm::lgamma(a + b) - libm::lgamma(a) - libm::lgamma(b) + a * x.ln() + b * (1.0 - x).ln();
    if x < (a + 1.0) / (a + b + 2.0) {
        ln_front.exp() * beta_cf(x, a, b) / a
    } else {
        1.0 - ln_front.exp() * beta_cf(1.0 - x, b, a) / b
    }
}

/// The continued fraction of `I_x(a, b)` (modified Lentz).
fn beta_cf(x: f64, a: f64, b: f64) -> f64 {
    const TINY: f64 = 1e-300;
    let (qab, qap, qam) = (a + b, a + 1.0, a - 1.0);
    let mut c = 1.0;
    let mut d = 1.0 - qab * x / qap;
    if d.abs() < TINY {
        d = TINY;
    }
    d = 1.0 / d;
    let mut h = d;
    for m in 1..10_000 {
        let m = m as f64;
        let m2 = 2.0 * m;
        let aa = m * (b - m) * x / ((qam + m2) * (a + m2));
        d = 1.0 + aa * d;
        if d.abs() < TINY {
            d = TINY;
        }
        c = 1.0 + aa / c;
        if c.abs() < TINY {
            c = TINY;
        }
        d = 1.0 / d;
        h *= d * c;
        let aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
        d = 1.0 + aa * d;
        if d.abs() < TINY {
            d = TINY;
        }
        c = 1.0 + aa / c;
        if c.abs() < TINY {
            c = TINY;
        }
        d = 1.0 / d;
        let del = d * c;
        h *= del;
        if (del - 1.0).abs() < 1e-16 {
            break;
        }
    }
    h
}

/// Student's t survival function `P(T_df ≥ t)`.
pub fn student_t_sf(t: f64, df: f64) -> f64 {
    let tail = 0.5 * inc_beta(df / (df + t * t), df / 2.0, 0.5);
    if t >= 0.0 {
        tail
    } else {
        1.0 - tail
    }
}

/// Student's t quantile: the `t` with `P(T_df ≤ t) = q`, `q` ∈ (0, 1).
pub fn student_t_quantile(q: f64, df: f64) -> f64 {
    if q == 0.5 {
        return 0.0;
    }
    if q < 0.5 {
        return -student_t_quantile(1.0 - q, df);
    }
    let tail = 1.0 - q;
    let mut hi = 1.0;
    while student_t_sf(hi, df) > tail && hi < 1e300 {
        hi *= 2.0;
    }
    let mut lo = 0.0;
    for _ in 0..2000 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if student_t_sf(mid, df) > tail {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Holm-adjusted p-values, in the input order (see the module docs).
pub fn holm(p: &[f64]) -> Vec<f64> {
    let m = p.len();
    let mut idx: Vec<usize> = (0..m).collect();
    idx.sort_by(|&a, &b| p[a].total_cmp(&p[b]));
    let mut out = vec![0.0; m];
    let mut running: f64 = 0.0;
    for (j, &i) in idx.iter().enumerate() {
        let adj = ((m - j) as f64 * p[i]).min(1.0);
        running = running.max(adj);
        out[i] = running;
    }
    out
}

/// Ranks with ties: `order` lists the items best first (by their medians);
/// `different(a, b)` says whether items `a` and `b` differ significantly
/// (after correction). An item takes a new rank when it differs from the first
/// item of the current rank group, else it shares that rank (tied). Returns
/// `(rank, tied)` per position of `order`, ranks 1-based and competition-style
/// (1, 1, 3 …).
pub fn tied_ranks(n: usize, different: impl Fn(usize, usize) -> bool) -> Vec<(usize, bool)> {
    let mut out: Vec<(usize, bool)> = Vec::with_capacity(n);
    let mut leader = 0;
    for i in 0..n {
        if i == 0 || different(leader, i) {
            leader = i;
            out.push((i + 1, false));
        } else {
            out.push((leader + 1, true));
            out[leader].1 = true;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Reference values: scipy 1.17.1 (numpy 2.4.6), `scipy.stats.mannwhitneyu(x,
    /// y, alternative="two-sided", method=…)` and `scipy.stats.wilcoxon(u, v,
    /// method=…)` (defaults otherwise: zero_method="wilcox", correction=False),
    /// printed with `repr(float(…))`, on exactly these inputs.
    const X: [f64; 5] = [0.0123, 0.0131, 0.0119, 0.0142, 0.0127];
    const Y: [f64; 6] = [0.0151, 0.0148, 0.0163, 0.0139, 0.0158, 0.0171];
    const A: [f64; 12] = [1., 2., 2., 3., 4., 5., 5., 5., 6., 7., 8., 9.];
    const B: [f64; 13] = [3., 4., 4., 5., 6., 7., 8., 8., 9., 10., 11., 12., 12.];
    const U: [f64; 7] = [0.012, 0.034, 0.021, 0.055, 0.018, 0.027, 0.041];
    const V: [f64; 7] = [0.015, 0.031, 0.029, 0.061, 0.025, 0.026, 0.052];
    const P: [f64; 10] = [1., 2., 3., 4., 5., 6., 7., 8., 9., 10.];
    const Q: [f64; 10] = [1.5, 1.0, 3.5, 4.5, 4.0, 7.0, 6.5, 9.5, 8.0, 11.0];

    fn near(got: f64, want: f64, what: &str) {
        assert!(
            (got - want).abs() <= 1e-9,
            "{what}: {got:.17} vs scipy {want:.17}"
        );
    }

    #[test]
    fn mann_whitney_equals_scipy() {
        // mwu exact 1.0 0.008658008658008658; asymptotic 1.0 0.01371083007813322
        let e = mann_whitney_u(&X, &Y).expect("test");
        assert_eq!(e.method, PMethod::Exact);
        near(e.statistic, 1.0, "U");
        near(e.p, 0.008658008658008658, "exact p");
        let a = mann_whitney_u_with(&X, &Y, Some(PMethod::Asymptotic)).expect("test");
        near(a.p, 0.01371083007813322, "asymptotic p");
        // ties → asymptotic (auto): 38.5 0.0330743687018991
        let t = mann_whitney_u(&A, &B).expect("test");
        assert_eq!(t.method, PMethod::Asymptotic);
        near(t.statistic, 38.5, "U ties");
        near(t.p, 0.0330743687018991, "p ties");
        // [1,2,3] vs [4,5,6]: 0.0 0.1 (the smallest exact p of 3 against 3)
        let s = mann_whitney_u(&[1., 2., 3.], &[4., 5., 6.]).expect("test");
        near(s.statistic, 0.0, "U 3v3");
        near(s.p, 0.1, "p 3v3");
    }

    #[test]
    fn wilcoxon_equals_scipy() {
        // wil exact 4.0 0.109375; asymptotic 4.0 0.09096894797535775
        let e = wilcoxon(&U, &V).expect("test");
        assert_eq!(e.method, PMethod::Exact);
        near(e.statistic, 4.0, "T");
        near(e.p, 0.109375, "exact p");
        let a = wilcoxon_with(&U, &V, Some(PMethod::Asymptotic)).expect("test");
        near(a.p, 0.09096894797535775, "asymptotic p");
        // ties, n = 10 → permutation (auto): 23.5 0.716796875; asymptotic 0.6774830361422965
        let t = wilcoxon(&P, &Q).expect("test");
        assert_eq!(t.method, PMethod::Permutation);
        near(t.statistic, 23.5, "T ties");
        near(t.p, 0.716796875, "p ties");
        let ta = wilcoxon_with(&P, &Q, Some(PMethod::Asymptotic)).expect("test");
        near(ta.p, 0.6774830361422965, "asymptotic p ties");
        assert!(wilcoxon(&[1.0], &[1.0]).is_none());
    }

    /// Reference values: scipy 1.17.1 (numpy 2.4.6), `r = scipy.stats.ttest_ind(
    /// np.log(x), np.log(y), equal_var=False)`: `r.statistic`, `r.pvalue`,
    /// `r.df`, `np.exp(mean(log x) − mean(log y))` and `np.exp` of
    /// `r.confidence_interval(0.95)`, printed with `repr(float(…))`. The inputs
    /// are the fr1_xyz trials of the report (ORB-SLAM2 RGB-D, LSD-SLAM, SVO).
    const RGBD: [f64; 3] = [0.0093, 0.0095, 0.0097];
    const LSD: [f64; 3] = [0.0301, 0.0307, 0.0313];
    const SVO: [f64; 3] = [0.0252; 3];

    fn check_log_ratio(r: &LogRatio, want: [f64; 6], what: &str) {
        near(r.statistic, want[0], &format!("{what} t"));
        near(r.p, want[1], &format!("{what} p"));
        // p relative too: tiny p-values are printed.
        assert!(
            ((r.p - want[1]) / want[1]).abs() < 1e-7,
            "{what}: {} vs {}",
            r.p,
            want[1]
        );
        near(r.df, want[2], &format!("{what} df"));
        near(r.ratio, want[3], &format!("{what} ratio"));
        near(r.ci.lo, want[4], &format!("{what} ci lo"));
        near(r.ci.hi, want[5], &format!("{what} ci hi"));
    }

    #[test]
    fn welch_on_logs_equals_scipy() {
        let r = welch_log_ratio(&RGBD, &LSD, 0.95).expect("welch");
        #[rustfmt::skip]
        check_log_ratio(&r, [-70.71530703423728, 2.569098141753766e-07, 3.9780717897082867,
            0.3094399340410735, 0.2954824309997697, 0.3240567381802087], "rgbd/lsd");
        // One side without spread (deterministic SVO): ν = n − 1 of the other.
        let r = welch_log_ratio(&SVO, &LSD, 0.95).expect("welch");
        #[rustfmt::skip]
        check_log_ratio(&r, [-17.482095942104856, 0.003256025909620166, 2.0,
            0.8209514442795439, 0.7820409360363308, 0.8617979479188788], "svo/lsd");
        // Unequal sizes (the Mann–Whitney inputs above).
        let r = welch_log_ratio(&X, &Y, 0.95).expect("welch");
        #[rustfmt::skip]
        check_log_ratio(&r, [-4.403061853023859, 0.0017683068323447054, 8.881886617731269,
            0.8287318740185898, 0.7523372658156663, 0.9128838224831987], "x/y");
        // Both without spread: scipy gives nan; here it is said.
        assert_eq!(
            welch_log_ratio(&SVO, &SVO, 0.95),
            Err(NotApplicable::NoSpread)
        );
        assert_eq!(
            welch_log_ratio(&[0.01], &LSD, 0.95),
            Err(NotApplicable::TooFew)
        );
        assert_eq!(
            welch_log_ratio(&[0.0, 0.1], &LSD, 0.95),
            Err(NotApplicable::NotPositive)
        );
    }

    #[test]
    fn paired_on_logs_equals_scipy() {
        // scipy 1.17.1: r = ttest_rel(np.log(U), np.log(V)); as above.
        let r = paired_log_ratio(&U, &V, 0.95).expect("paired");
        #[rustfmt::skip]
        check_log_ratio(&r, [-2.432326881457533, 0.05100082717132582, 6.0,
            0.8563515979595117, 0.7326564656092366, 1.0009303046524072], "u/v");
        let same = [0.5, 0.25, 0.125];
        let half: Vec<f64> = same.iter().map(|v| v / 2.0).collect();
        assert_eq!(
            paired_log_ratio(&same, &half, 0.95),
            Err(NotApplicable::NoSpread)
        );
        assert_eq!(
            paired_log_ratio(&[1.0], &[2.0], 0.95),
            Err(NotApplicable::TooFew)
        );
    }

    #[test]
    fn student_t_equals_scipy() {
        // scipy 1.17.1: scipy.stats.t.sf(t, df) and scipy.stats.t.ppf(q, df).
        for (t, df, want) in [
            (2.5, 3.7, 0.03591101145591339),
            (0.3, 1.0, 0.4072264209222577),
            (12.0, 2.2, 0.0023917069377587456),
            (40.0, 4.0, 1.1670081613006339e-06),
        ] {
            let got = student_t_sf(t, df);
            near(got, want, &format!("sf({t}, {df})"));
            assert!(((got - want) / want).abs() < 1e-9, "sf({t}, {df}) {got}");
        }
        for (q, df, want) in [
            (0.975, 2.0, 4.302652729749462),
            (0.975, 3.7, 2.8675207071911895),
            (0.975, 1.0, 12.706204736174694),
            (0.995, 25.3, 2.784741797862595),
        ] {
            near(student_t_quantile(q, df), want, &format!("ppf({q}, {df})"));
        }
    }

    #[test]
    fn rank_test_floors() {
        // The floor is what the exact test gives on fully separated samples.
        for (n1, n2) in [(3, 3), (5, 5), (4, 6), (2, 8)] {
            let x: Vec<f64> = (0..n1).map(|i| i as f64).collect();
            let y: Vec<f64> = (0..n2).map(|i| 100.0 + i as f64).collect();
            let p = mann_whitney_u(&x, &y).expect("test").p;
            assert!((mann_whitney_min_p(n1, n2) - p).abs() < 1e-15, "{n1} {n2}");
        }
        assert!((mann_whitney_min_p(3, 3) - 0.1).abs() < 1e-15);
        for n in 1..=9 {
            let x: Vec<f64> = (1..=n).map(|i| i as f64).collect();
            let y = vec![0.0; n];
            let p = wilcoxon(&x, &y).expect("test").p;
            assert!((wilcoxon_min_p(n) - p).abs() < 1e-15, "{n}");
        }
        // α = 0.05: 4 trials each (2/70), 6 sequences (1/32); with Holm over
        // 6 pairs (α/6): 5 trials each (2/252), 8 sequences (1/128).
        assert_eq!(mann_whitney_trials_needed(0.05), 4);
        assert_eq!(wilcoxon_sequences_needed(0.05), 6);
        assert_eq!(mann_whitney_trials_needed(0.05 / 6.0), 5);
        assert_eq!(wilcoxon_sequences_needed(0.05 / 6.0), 8);
    }

    #[test]
    fn quantiles_equal_numpy_percentile() {
        // numpy 2.4.6: np.percentile(v, [2.5, 50, 97.5]) → 0.405, 2.5, 11.274999999999999
        let v = [0.3, 1.0, 2.5, 2.5, 4.0, 10.0, 11.5];
        near(quantile_sorted(&v, 0.025), 0.405, "q2.5");
        near(quantile_sorted(&v, 0.5), 2.5, "q50");
        near(quantile_sorted(&v, 0.975), 11.274999999999999, "q97.5");
    }

    #[test]
    fn holm_by_hand() {
        // m = 4: sorted 0.01, 0.02, 0.03, 0.04 → 0.04, 0.06, 0.06, 0.06.
        let a = holm(&[0.03, 0.01, 0.04, 0.02]);
        let want = [0.06, 0.04, 0.06, 0.06];
        for (g, w) in a.iter().zip(want) {
            assert!((g - w).abs() < 1e-15, "{a:?}");
        }
        assert_eq!(holm(&[0.9, 0.8]), vec![1.0, 1.0]);
    }

    #[test]
    fn tied_ranks_group_by_leader() {
        // 0 ≈ 1, 0 ≠ 2, 2 ≈ 3.
        let r = tied_ranks(4, |a, b| !matches!((a, b), (0, 1) | (2, 3)));
        assert_eq!(r, vec![(1, true), (1, true), (3, true), (3, true)]);
        let r = tied_ranks(3, |_, _| true);
        assert_eq!(r, vec![(1, false), (2, false), (3, false)]);
    }

    #[test]
    fn bootstrap_is_deterministic_and_brackets_the_median() {
        let v: Vec<f64> = (0..25).map(|i| (i as f64 * 0.37).sin() + 2.0).collect();
        let a = bootstrap_median_ci(&v, 0.95, BOOTSTRAP_RESAMPLES, 7).expect("ci");
        let b = bootstrap_median_ci(&v, 0.95, BOOTSTRAP_RESAMPLES, 7).expect("ci");
        assert_eq!(a, b);
        let med = median_of(&mut v.clone());
        assert!(a.lo <= med && med <= a.hi, "{a:?} {med}");
        assert!(a.lo > v.iter().cloned().fold(f64::INFINITY, f64::min));
        // One value: a point interval.
        let c = bootstrap_median_ci(&[3.0], 0.95, 100, 1).expect("ci");
        assert_eq!((c.lo, c.hi), (3.0, 3.0));
        assert!(bootstrap_median_ci(&[], 0.95, 100, 1).is_none());
    }
}
