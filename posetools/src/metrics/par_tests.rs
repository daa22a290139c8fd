//! The large-track path (par: threads from `par::PAR_MIN` poses) gives the
//! same bits as the sequential loops it replaced, written out here.

use nalgebra::{UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};

use super::*;
use crate::register::umeyama::umeyama;

fn tracks(n: usize, seed: u64) -> (Track, Track) {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let (mut gt, mut est) = (Track::new(), Track::new());
    let tf = Sim3::new(
        UnitQuaternion::from_euler_angles(0.3, -0.2, 1.1),
        Vector3::new(2.0, -1.0, 0.5),
        1.7,
    );
    for i in 0..n {
        let t = i as f64 * 0.01;
        let p = Vector3::new((t * 0.3).sin() * 3.0, (t * 0.2).cos() * 2.0, t * 0.001);
        let q = UnitQuaternion::from_euler_angles(t * 0.01, (t * 0.02).sin(), t * 0.003);
        gt.push(t, p, q);
        let noise = Vector3::new(
            rng.random_range(-0.01..0.01),
            rng.random_range(-0.01..0.01),
            rng.random_range(-0.01..0.01),
        );
        let dq = UnitQuaternion::from_euler_angles(
            rng.random_range(-0.01..0.01),
            rng.random_range(-0.01..0.01),
            0.0,
        );
        // The estimate in its own frame: tf⁻¹ applied, noise added, stamps
        // a little off so the association has work to do.
        let inv = tf.inverse();
        est.push(
            t + 0.002,
            inv.apply_point(&(p + noise)),
            inv.rotation * q * dq,
        );
    }
    (gt, est)
}

fn sequential_stats(e: &[f64]) -> Statistics {
    let nf = e.len() as f64;
    let (mut sum, mut sse, mut min, mut max) = (0.0, 0.0, f64::INFINITY, f64::NEG_INFINITY);
    for &x in e {
        sum += x;
        sse += x * x;
        min = min.min(x);
        max = max.max(x);
    }
    let mean = sum / nf;
    let var = e.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / nf;
    let mut s = e.to_vec();
    s.sort_by(f64::total_cmp);
    let m = s.len() / 2;
    let median = if s.len() % 2 == 1 {
        s[m]
    } else {
        (s[m - 1] + s[m]) / 2.0
    };
    Statistics {
        n: e.len(),
        rmse: (sse / nf).sqrt(),
        mean,
        median,
        std: var.sqrt(),
        min,
        max,
        sse,
    }
}

#[test]
fn a_large_evaluation_equals_the_sequential_loops_bit_for_bit() {
    let n = 3 * par::PAR_MIN + 11;
    let (gt, est) = tracks(n, 7);
    let opts = PrepareOptions {
        align: AlignMode::Sim3,
        ..Default::default()
    };
    let p = prepare_owned(gt.clone(), est.clone(), &opts).expect("prepare");
    // The association: every estimate pose matched its ground-truth pose.
    assert_eq!(p.association.len(), n);
    assert_eq!(p.association.estimate_indices, (0..n).collect::<Vec<_>>());
    // The registration and the shape, as alone.
    let tf = umeyama(&est.positions, &gt.positions, true).expect("umeyama");
    assert_eq!(p.alignment, tf);
    assert_eq!(p.geometry, Some(shape(&est.positions)));
    // The transform, pose by pose.
    for k in 0..n {
        assert_eq!(
            p.association.estimate.positions[k],
            tf.apply_point(&est.positions[k])
        );
        assert_eq!(
            p.association.estimate.orientations[k],
            tf.rotation * est.orientations[k]
        );
    }
    // The errors and their statistics.
    for rel in [PoseRelation::Trans, PoseRelation::AngleDeg, PoseRelation::Z] {
        let series = ape::ape(&p.association, rel).expect("ape");
        let a = &p.association;
        let want: Vec<f64> = (0..n)
            .map(|k| match rel {
                PoseRelation::Trans => (a.estimate.positions[k] - a.reference.positions[k]).norm(),
                PoseRelation::Z => (a.estimate.positions[k][2] - a.reference.positions[k][2]).abs(),
                _ => rel.of_error_pose(
                    &(a.estimate.pose(k).isometry().inverse() * a.reference.pose(k).isometry()),
                ),
            })
            .collect();
        assert!(
            series
                .errors
                .iter()
                .zip(&want)
                .all(|(x, y)| x.to_bits() == y.to_bits()),
            "{rel:?}: errors differ"
        );
        assert_eq!(series.stats, sequential_stats(&want), "{rel:?}");
    }
    // An even count too (the median's mean of two).
    let even = Statistics::from_errors(
        &(0..2 * par::PAR_MIN)
            .map(|k| (k % 977) as f64 * 0.1)
            .collect::<Vec<_>>(),
    )
    .expect("stats");
    assert_eq!(
        even,
        sequential_stats(
            &(0..2 * par::PAR_MIN)
                .map(|k| (k % 977) as f64 * 0.1)
                .collect::<Vec<_>>()
        )
    );
}
