//! Certifiable-style robust registration: graduated non-convexity with a
//! truncated least-squares cost (GNC-TLS), initialised by TEASER-style
//! decoupling (scale from pairwise distance ratios, then a maximum clique of
//! pairwise-consistent pairs).
//!
//! **Truncated least squares** (TLS): with a residual bound `c̄` (the largest
//! residual an inlier can have), find `T = (s, R, t)` minimising
//! `Σ_i min(r_i², c̄²)`, `r_i = ‖y_i − (s·R·x_i + t)‖`. A pair beyond `c̄`
//! costs the same whatever `T` does: outliers cannot pull the fit.
//!
//! **GNC** (Yang, Antonante, Tzoumas, Carlone, "Graduated non-convexity for
//! robust spatial perception", RA-L 2020) replaces the TLS cost by a family of
//! surrogates `ρ_μ` that is convex for `μ → 0` and TLS for `μ → ∞`, and
//! alternates (Black–Rangarajan duality) between
//!
//! 1. the variable update: weighted least squares `min Σ w_i r_i²` —
//!    [`weighted_umeyama`], the non-minimal solver;
//! 2. the weight update, for the current residuals:
//!    ```text
//!    w_i = 1                              if r_i² ≤ μ/(μ+1) · c̄²
//!    w_i = 0                              if r_i² ≥ (μ+1)/μ · c̄²
//!    w_i = c̄ · sqrt(μ(μ+1)) / r_i − μ     otherwise
//!    ```
//! 3. `μ ← 1.4 μ`, starting from `μ₀ = c̄² / (2 r²_max − c̄²)` (`r_max` the
//!    largest residual of the initial fit; if `2 r²_max ≤ c̄²` every pair is an
//!    inlier and the initial fit is the answer),
//!
//! until the weights are binary or the TLS cost `Σ w_i r_i² + c̄² Σ (1 − w_i)`
//! (weighted residual cost plus the cost of the rejected pairs) changes by
//! less than 1e-12 relative, at most [`GNC_MAX_ITERATIONS`] rounds. The
//! result is the weighted fit on the final weights; the inliers are the pairs
//! with `w_i > 0.5`.
//!
//! GNC alone breaks down at ~70–80 % outliers (the initial least-squares fit is
//! then too far off). **The initialisation** (Yang, Shi, Carlone, "TEASER:
//! fast and certifiable point cloud registration", T-RO 2020) makes it reach
//! far beyond, from quantities an outlier cannot fake consistently:
//!
//! - **scale** from translation- and rotation-invariant measurements: for every
//!   pair of pairs `(i, j)` the ratio `s_ij = ‖y_i − y_j‖ / ‖x_i − x_j‖` lies
//!   within `α_ij = 2c̄ / ‖x_i − x_j‖` of the true scale if `i` and `j` are both
//!   inliers (triangle inequality). Adaptive voting: the scale is the point
//!   covered by the most intervals `[s_ij − α_ij, s_ij + α_ij]` (the middle of
//!   the deepest overlap). The [`SCALE_CANDIDATES`] deepest separate overlaps
//!   (≥ 5 % apart in log scale) are candidates.
//! - **maximum cliques**: with a candidate scale `ŝ`, pairs `i` and `j` are
//!   consistent when `|‖y_i − y_j‖ − ŝ‖x_i − x_j‖| ≤ 2c̄`. All inliers are
//!   mutually consistent, so the inlier set lies in a clique of this graph.
//!   Per candidate the [`CLIQUES_PER_SCALE`] largest maximal cliques (exact,
//!   Bron–Kerbosch with pivoting on bitsets, pruned by the size of the k-th
//!   largest found) are inlier estimates. On sets of more than
//!   [`CLIQUE_MAX_POINTS`] pairs the cliques are searched on an evenly spaced
//!   subset of that size (the graph search is exponential in the worst case).
//!
//! **Multi-start.** The weighted Umeyama fit on each distinct inlier estimate is
//! a starting point; GNC runs from every one (re-admitting every pair whose
//! residual fits, also those the subset left out), and the result with the
//! lowest TLS cost `Σ_i min(r_i², c̄²)` over all pairs wins (the first, i.e.
//! the largest set, on a tie). At very high outlier rates the largest clique is
//! often one of chance-consistent outliers — pairwise consistency does not make
//! them one rigid motion — and its fit then keeps fewer pairs than the true
//! inliers'; the TLS cost, the objective GNC minimises, tells them apart, the
//! clique size does not. Without outliers and noise every residual vanishes,
//! all pairs form the one clique, and the result is exactly Umeyama's.
//! Deterministic (no random numbers).

use nalgebra::Vector3;

use super::robust::{check_lengths, residual_norms, Registration};
use super::scale::Fit;
use super::umeyama::{weighted_umeyama, RegistrationError};
use super::Sim3;

/// Growth factor of μ per GNC round (the paper's 1.4).
pub const GNC_MU_FACTOR: f64 = 1.4;
/// Round limit of GNC.
pub const GNC_MAX_ITERATIONS: usize = 1000;
/// Scale candidates tried by the initialisation.
pub const SCALE_CANDIDATES: usize = 10;
/// Largest maximal cliques kept per scale candidate (each a GNC start).
pub const CLIQUES_PER_SCALE: usize = 5;
/// Largest set on which the maximum clique is searched.
pub const CLIQUE_MAX_POINTS: usize = 200;
/// Node-visit budget of one clique search (then the best clique so far is used).
pub const CLIQUE_BUDGET: usize = 2_000_000;

/// GNC-TLS with a residual bound `c̄` in metres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GncConfig {
    /// The TLS bound `c̄` (metres): the largest residual of an inlier.
    pub bound: f64,
    /// Initialise from the TEASER-style scale vote and maximum clique (else
    /// from least squares on all pairs, plain GNC).
    pub clique_init: bool,
}

impl GncConfig {
    /// GNC-TLS with bound `c̄` and the clique initialisation.
    pub fn new(bound: f64) -> Self {
        GncConfig {
            bound,
            clique_init: true,
        }
    }

    /// Register `src` (estimate) onto `dst` (ground truth).
    pub fn register(
        &self,
        src: &[Vector3<f64>],
        dst: &[Vector3<f64>],
        fit: &Fit,
    ) -> Result<Registration, RegistrationError> {
        check_lengths(src, dst)?;
        let n = src.len();
        let cbar = self.bound.max(f64::MIN_POSITIVE);
        let all = vec![1.0; n];
        let ls = weighted_umeyama(src, dst, &all, fit.with_scale)?;
        let mut starts: Vec<Sim3> = Vec::new();
        if self.clique_init {
            for set in initial_inlier_sets(src, dst, cbar, fit.with_scale) {
                let mut w = vec![0.0; n];
                for &i in &set {
                    w[i] = 1.0;
                }
                if let Ok(tf) = weighted_umeyama(src, dst, &w, fit.with_scale) {
                    starts.push(tf);
                }
            }
        }
        if starts.is_empty() {
            starts.push(ls);
        }
        // Multi-start: GNC from every start, the lowest TLS cost wins (the
        // first on a tie: starts come largest set first).
        let mut best: Option<(f64, Sim3, Vec<f64>)> = None;
        let mut iterations = 0; // GNC rounds, summed over the starts
        for init in starts {
            let (tf, weights, rounds) = gnc_tls(src, dst, init, cbar, fit.with_scale);
            iterations += rounds;
            let cost = tls_cost(&tf, src, dst, cbar);
            if best.as_ref().is_none_or(|b| cost < b.0) {
                best = Some((cost, tf, weights));
            }
        }
        let (_, transform, weights) = best.expect("at least one start");
        Ok(Registration {
            transform,
            inliers: (0..n).filter(|&i| weights[i] > 0.5).collect(),
            iterations,
            threshold: Some(cbar),
        })
    }
}

/// The truncated least-squares cost `Σ_i min(r_i², c̄²)` of `tf` on all pairs.
pub fn tls_cost(tf: &Sim3, src: &[Vector3<f64>], dst: &[Vector3<f64>], cbar: f64) -> f64 {
    let c2 = cbar * cbar;
    residual_norms(tf, src, dst)
        .iter()
        .map(|r| (r * r).min(c2))
        .sum()
}

/// The GNC weight of a residual `r` at `μ` (the module docs' formula).
pub fn tls_weight(r: f64, mu: f64, cbar: f64) -> f64 {
    let r2 = r * r;
    let c2 = cbar * cbar;
    if r2 <= mu / (mu + 1.0) * c2 {
        1.0
    } else if r2 >= (mu + 1.0) / mu * c2 {
        0.0
    } else {
        (cbar * (mu * (mu + 1.0)).sqrt() / r - mu).clamp(0.0, 1.0)
    }
}

/// GNC-TLS from `init`: returns the fit, the final weights and the rounds run.
pub fn gnc_tls(
    src: &[Vector3<f64>],
    dst: &[Vector3<f64>],
    init: Sim3,
    cbar: f64,
    with_scale: bool,
) -> (Sim3, Vec<f64>, usize) {
    let c2 = cbar * cbar;
    let mut tf = init;
    let mut res = residual_norms(&tf, src, dst);
    let r2max = res.iter().fold(0.0f64, |m, r| m.max(r * r));
    if 2.0 * r2max <= c2 {
        return (tf, vec![1.0; src.len()], 0);
    }
    let mut mu = c2 / (2.0 * r2max - c2);
    let mut weights = vec![1.0; src.len()];
    let mut prev_cost = f64::INFINITY;
    let mut rounds = 0;
    while rounds < GNC_MAX_ITERATIONS {
        rounds += 1;
        for (w, &r) in weights.iter_mut().zip(&res) {
            *w = tls_weight(r, mu, cbar);
        }
        match weighted_umeyama(src, dst, &weights, with_scale) {
            Ok(next) => tf = next,
            // Fewer than three pairs left: keep the last fit.
            Err(_) => break,
        }
        res = residual_norms(&tf, src, dst);
        let cost: f64 = weights
            .iter()
            .zip(&res)
            .map(|(w, r)| w * r * r + (1.0 - w) * c2)
            .sum();
        let binary = weights.iter().all(|&w| w == 0.0 || w == 1.0);
        let converged = (prev_cost - cost).abs() <= 1e-12 * cost.max(f64::MIN_POSITIVE);
        prev_cost = cost;
        if binary || converged {
            break;
        }
        mu *= GNC_MU_FACTOR;
    }
    // Final weights from the final fit at the TLS limit (binary).
    let final_w: Vec<f64> = res
        .iter()
        .map(|&r| if r <= cbar { 1.0 } else { 0.0 })
        .collect();
    (tf, final_w, rounds)
}

/// TEASER-style inlier estimates: scale candidates by adaptive voting on the
/// pairwise distance ratios, then for each the [`CLIQUES_PER_SCALE`] largest
/// maximal cliques of the consistency graph; returns the distinct sets
/// (indices into `src`, ascending), largest first.
pub fn initial_inlier_sets(
    src: &[Vector3<f64>],
    dst: &[Vector3<f64>],
    cbar: f64,
    with_scale: bool,
) -> Vec<Vec<usize>> {
    let n = src.len();
    let idx: Vec<usize> = if n > CLIQUE_MAX_POINTS {
        (0..CLIQUE_MAX_POINTS)
            .map(|k| k * n / CLIQUE_MAX_POINTS)
            .collect()
    } else {
        (0..n).collect()
    };
    let m = idx.len();
    let mut dx = vec![0.0; m * m];
    let mut dy = vec![0.0; m * m];
    for a in 0..m {
        for b in a + 1..m {
            let (i, j) = (idx[a], idx[b]);
            dx[a * m + b] = (src[i] - src[j]).norm();
            dy[a * m + b] = (dst[i] - dst[j]).norm();
        }
    }
    let scales = if with_scale {
        scale_candidates(&dx, &dy, m, cbar)
    } else {
        vec![1.0]
    };
    let mut sets: Vec<Vec<usize>> = Vec::new();
    for s in scales {
        let mut adj = vec![Bits::new(m); m];
        for a in 0..m {
            for b in a + 1..m {
                if (dy[a * m + b] - s * dx[a * m + b]).abs() <= 2.0 * cbar {
                    adj[a].set(b);
                    adj[b].set(a);
                }
            }
        }
        for clique in largest_cliques(&adj, CLIQUES_PER_SCALE) {
            let mut set: Vec<usize> = clique.into_iter().map(|a| idx[a]).collect();
            set.sort_unstable();
            if !sets.contains(&set) {
                sets.push(set);
            }
        }
    }
    // Stable: equal sizes keep the order of the scale candidates (deepest vote first).
    sets.sort_by_key(|s| std::cmp::Reverse(s.len()));
    sets
}

/// The centres of the [`SCALE_CANDIDATES`] deepest overlaps of the intervals
/// `[s_ij ± 2c̄/‖x_i − x_j‖]` (adaptive voting), deepest first.
fn scale_candidates(dx: &[f64], dy: &[f64], m: usize, cbar: f64) -> Vec<f64> {
    // Events: (position, +1 at an interval's start, −1 at its end).
    let mut events: Vec<(f64, i32)> = Vec::new();
    for a in 0..m {
        for b in a + 1..m {
            let x = dx[a * m + b];
            if x <= 2.0 * cbar {
                // The ratio of a short pair says little about the scale.
                continue;
            }
            let s = dy[a * m + b] / x;
            let alpha = 2.0 * cbar / x;
            events.push((s - alpha, 1));
            events.push((s + alpha, -1));
        }
    }
    // Starts before ends at equal positions (closed intervals).
    events.sort_by(|a, b| a.0.total_cmp(&b.0).then(b.1.cmp(&a.1)));
    // Depth over each elementary segment [events[k].0, events[k+1].0].
    let mut segments: Vec<(i32, f64, f64)> = Vec::new();
    let mut depth = 0;
    for k in 0..events.len() {
        depth += events[k].1;
        if k + 1 < events.len() && depth > 0 {
            segments.push((depth, events[k].0, events[k + 1].0));
        }
    }
    segments.sort_by(|a, b| b.0.cmp(&a.0).then(a.1.total_cmp(&b.1)));
    let mut out: Vec<f64> = Vec::new();
    for (_, lo, hi) in segments {
        let c = 0.5 * (lo + hi);
        if c <= 0.0 {
            continue;
        }
        // Separate candidates: at least 5 % apart in log scale.
        if out.iter().all(|&o: &f64| (c / o).ln().abs() > 0.05) {
            out.push(c);
        }
        if out.len() == SCALE_CANDIDATES {
            break;
        }
    }
    if out.is_empty() {
        out.push(1.0);
    }
    out
}

/// A fixed-size bitset.
#[derive(Clone)]
struct Bits(Vec<u64>);

impl Bits {
    fn new(n: usize) -> Self {
        Bits(vec![0; n.div_ceil(64)])
    }
    fn set(&mut self, i: usize) {
        self.0[i / 64] |= 1 << (i % 64);
    }
    fn count(&self) -> usize {
        self.0.iter().map(|w| w.count_ones() as usize).sum()
    }
    fn and(&self, o: &Bits) -> Bits {
        Bits(self.0.iter().zip(&o.0).map(|(a, b)| a & b).collect())
    }
    fn and_not(&self, o: &Bits) -> Bits {
        Bits(self.0.iter().zip(&o.0).map(|(a, b)| a & !b).collect())
    }
    fn is_empty(&self) -> bool {
        self.0.iter().all(|&w| w == 0)
    }
    fn ones(&self) -> Vec<usize> {
        let mut out = Vec::new();
        for (k, &w) in self.0.iter().enumerate() {
            let mut w = w;
            while w != 0 {
                let b = w.trailing_zeros() as usize;
                out.push(k * 64 + b);
                w &= w - 1;
            }
        }
        out
    }
    fn clear(&mut self, i: usize) {
        self.0[i / 64] &= !(1 << (i % 64));
    }
}

/// The `k` largest maximal cliques of a graph given by adjacency bitsets,
/// largest first (Bron–Kerbosch with Tomita pivoting, which enumerates every
/// maximal clique once, pruned by `|R| + |P| ≤` the size of the `k`-th largest
/// found so far), within [`CLIQUE_BUDGET`]. `k = 1`: the maximum clique.
fn largest_cliques(adj: &[Bits], k: usize) -> Vec<Vec<usize>> {
    let n = adj.len();
    let mut all = Bits::new(n);
    for i in 0..n {
        all.set(i);
    }
    let mut found = TopCliques {
        k: k.max(1),
        cliques: Vec::new(),
    };
    let mut budget = CLIQUE_BUDGET;
    let mut r = Vec::new();
    expand(adj, &mut r, all, Bits::new(n), &mut found, &mut budget);
    found.cliques
}

/// The largest cliques found so far, largest first.
struct TopCliques {
    k: usize,
    cliques: Vec<Vec<usize>>,
}

impl TopCliques {
    /// A branch that cannot exceed this size is pruned.
    fn bound(&self) -> usize {
        if self.cliques.len() < self.k {
            0
        } else {
            self.cliques.last().map_or(0, |c| c.len())
        }
    }
    fn offer(&mut self, c: &[usize]) {
        if c.len() <= self.bound() {
            return;
        }
        let at = self.cliques.partition_point(|x| x.len() >= c.len());
        self.cliques.insert(at, c.to_vec());
        self.cliques.truncate(self.k);
    }
}

fn expand(
    adj: &[Bits],
    r: &mut Vec<usize>,
    mut p: Bits,
    mut x: Bits,
    found: &mut TopCliques,
    budget: &mut usize,
) {
    if *budget == 0 {
        return;
    }
    *budget -= 1;
    if p.is_empty() {
        if x.is_empty() {
            found.offer(r);
        }
        return;
    }
    if r.len() + p.count() <= found.bound() {
        return;
    }
    // Pivot: the vertex of P ∪ X with the most neighbours in P.
    let mut pivot = 0;
    let mut most = 0;
    let mut first = true;
    for u in p.ones().into_iter().chain(x.ones()) {
        let c = p.and(&adj[u]).count();
        if first || c > most {
            pivot = u;
            most = c;
            first = false;
        }
    }
    for v in p.and_not(&adj[pivot]).ones() {
        r.push(v);
        expand(adj, r, p.and(&adj[v]), x.and(&adj[v]), found, budget);
        r.pop();
        p.clear(v);
        x.set(v);
        if r.len() + p.count() <= found.bound() {
            return;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::UnitQuaternion;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;
    use rand_distr::{Distribution, StandardNormal, UnitSphere};

    fn walk(rng: &mut ChaCha8Rng, n: usize) -> Vec<Vector3<f64>> {
        let mut p = Vector3::zeros();
        let mut out = Vec::with_capacity(n);
        for _ in 0..n {
            out.push(p);
            let dir: [f64; 3] = UnitSphere.sample(rng);
            p += Vector3::from(dir) * rng.random_range(0.01..0.5);
        }
        out
    }

    fn truth() -> Sim3 {
        Sim3::new(
            UnitQuaternion::from_euler_angles(0.8, -0.3, 2.2),
            Vector3::new(4.0, -7.0, 1.5),
            0.42,
        )
    }

    /// The mean error of the registered clean track (the study's point error).
    fn point_error(est: &Sim3, tf: &Sim3, track: &[Vector3<f64>]) -> f64 {
        let both = est.compose(tf);
        track
            .iter()
            .map(|x| (both.apply_point(x) - x).norm())
            .sum::<f64>()
            / track.len() as f64
    }

    #[test]
    fn weights_follow_the_tls_surrogate() {
        let (mu, c) = (2.0, 0.1);
        // Inside sqrt(μ/(μ+1))·c̄ → 1, beyond sqrt((μ+1)/μ)·c̄ → 0.
        assert_eq!(tls_weight(0.08, mu, c), 1.0);
        assert_eq!(tls_weight(0.123, mu, c), 0.0);
        // In between: c̄·sqrt(μ(μ+1))/r − μ, at r = c̄: sqrt(6) − 2.
        assert!((tls_weight(0.1, mu, c) - (6f64.sqrt() - 2.0)).abs() < 1e-12);
    }

    #[test]
    fn recovers_a_known_sim3_exactly_without_outliers() {
        let mut rng = ChaCha8Rng::seed_from_u64(4);
        let x = walk(&mut rng, 100);
        let tf = truth();
        let y: Vec<_> = x.iter().map(|p| tf.apply_point(p)).collect();
        for clique_init in [true, false] {
            let cfg = GncConfig {
                bound: 0.2,
                clique_init,
            };
            let r = cfg.register(&x, &y, &Fit::SIM3).expect("register");
            assert!(r.transform.rotation.angle_to(&tf.rotation) < 1e-9);
            assert!((r.transform.scale - tf.scale).abs() < 1e-9);
            assert!((r.transform.translation - tf.translation).norm() < 1e-9);
            assert_eq!(r.inliers.len(), 100);
        }
    }

    /// The study's noise model at σ = 0.5 dm with 80 % gross outliers (1–10 m):
    /// the registration is at the noise level, plain LS is metres off.
    #[test]
    fn recovers_a_sim3_with_80_percent_outliers_to_the_noise_level() {
        let sigma = 0.05;
        for seed in 0..4u64 {
            let mut rng = ChaCha8Rng::seed_from_u64(100 + seed);
            let track = walk(&mut rng, 100);
            let tf = truth();
            // Source: the clean track through T; target: the corrupted track.
            let src: Vec<_> = track.iter().map(|p| tf.apply_point(p)).collect();
            let mut dst: Vec<_> = track
                .iter()
                .map(|p| {
                    p + Vector3::new(
                        rng.sample::<f64, _>(StandardNormal),
                        rng.sample(StandardNormal),
                        rng.sample(StandardNormal),
                    ) * sigma
                })
                .collect();
            let outliers = rand::seq::index::sample(&mut rng, 100, 80).into_vec();
            for &i in &outliers {
                let dir: [f64; 3] = UnitSphere.sample(&mut rng);
                dst[i] += Vector3::from(dir) * rng.random_range(1.0..10.0);
            }
            let r = GncConfig::new(4.0 * sigma)
                .register(&src, &dst, &Fit::SIM3)
                .expect("register");
            let e = point_error(&r.transform, &tf, &track);
            // The least-squares fit on exactly the 20 inliers is the noise level.
            let inl: Vec<usize> = (0..100).filter(|i| !outliers.contains(i)).collect();
            let oracle = Fit::SIM3.fit_subset(&src, &dst, &inl).expect("oracle");
            let e_oracle = point_error(&oracle, &tf, &track);
            assert!(
                e < 2.0 * e_oracle + 0.01,
                "seed {seed}: {e} vs oracle {e_oracle}"
            );
            assert!(e < 0.1, "seed {seed}: {e}");
            for i in &r.inliers {
                assert!(inl.contains(i), "seed {seed}: outlier {i} kept");
            }
            let ls = Fit::SIM3.fit(&src, &dst).expect("ls");
            // …while plain least squares fails (the study's failure threshold, 25 cm).
            assert!(point_error(&ls, &tf, &track) > 0.25);
        }
    }

    type Points = Vec<Vector3<f64>>;

    /// One trial of the study's noise model at σ = 0.5 dm: (clean track,
    /// source = T·track, target = the noisy track with `k` gross outliers).
    fn trial(seed: u64, k: usize) -> (Points, Points, Points) {
        let sigma = 0.05;
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let track = walk(&mut rng, 100);
        let src: Vec<_> = track.iter().map(|p| truth().apply_point(p)).collect();
        let mut dst: Vec<_> = track
            .iter()
            .map(|p| {
                p + Vector3::new(
                    rng.sample::<f64, _>(StandardNormal),
                    rng.sample(StandardNormal),
                    rng.sample(StandardNormal),
                ) * sigma
            })
            .collect();
        for i in rand::seq::index::sample(&mut rng, 100, k).into_vec() {
            let dir: [f64; 3] = UnitSphere.sample(&mut rng);
            dst[i] += Vector3::from(dir) * rng.random_range(1.0..10.0);
        }
        (track, src, dst)
    }

    /// At 95 % outliers (5 inliers) the largest clique is often one of
    /// chance-consistent outliers; GNC from it ends far off. Started from every
    /// candidate set, the lowest TLS cost picks the inliers' fit. (Seeds where
    /// the largest-clique start alone — the selection before — fails.)
    #[test]
    fn the_lowest_tls_cost_of_the_starts_wins_over_the_largest_clique() {
        let cbar = 0.2;
        for seed in [1021u64, 1044, 1063] {
            let (track, src, dst) = trial(seed, 95);
            let sets = initial_inlier_sets(&src, &dst, cbar, true);
            assert!(sets.len() > 1 && sets[0].len() >= sets[sets.len() - 1].len());
            let mut w = vec![0.0; 100];
            for &i in &sets[0] {
                w[i] = 1.0;
            }
            let init = weighted_umeyama(&src, &dst, &w, true).expect("fit");
            let (largest, _, _) = gnc_tls(&src, &dst, init, cbar, true);
            assert!(
                point_error(&largest, &truth(), &track) > 0.25,
                "seed {seed}"
            );
            let r = GncConfig::new(cbar)
                .register(&src, &dst, &Fit::SIM3)
                .expect("register");
            let e = point_error(&r.transform, &truth(), &track);
            assert!(e < 0.15, "seed {seed}: {e}");
            assert!(
                tls_cost(&r.transform, &src, &dst, cbar) < tls_cost(&largest, &src, &dst, cbar),
                "seed {seed}"
            );
        }
    }

    #[test]
    fn max_clique_of_a_small_graph() {
        // Triangle 0-1-2 plus 2-3, 3-4, and a 4-clique 4-5-6-7.
        let edges = [
            (0, 1),
            (1, 2),
            (0, 2),
            (2, 3),
            (3, 4),
            (4, 5),
            (4, 6),
            (4, 7),
            (5, 6),
            (5, 7),
            (6, 7),
        ];
        let mut adj = vec![Bits::new(8); 8];
        for (a, b) in edges {
            adj[a].set(b);
            adj[b].set(a);
        }
        let mut c = largest_cliques(&adj, 1).remove(0);
        c.sort_unstable();
        assert_eq!(c, vec![4, 5, 6, 7]);
    }
}
