//! Absolute pose error (APE), as evo's `metrics.APE`.
//!
//! For every matched pair `k` (estimate pose `P_k` already aligned, reference
//! pose `Q_k`), the error pose is `E_k = P_k⁻¹ · Q_k` (evo `ape_base(x_t = P,
//! x_t* = Q)`) and the error is a scalar of it chosen by the
//! [`PoseRelation`]:
//!
//! - `trans` / `point-distance`: ‖p_k − q_k‖ (= ‖t(E_k)‖; evo computes it directly
//!   from positions, so do we);
//! - `rot`: ‖R_Pᵀ R_Q − I‖_F; `full`: ‖E_k − I₄‖_F; `angle-*`: angle of R_Pᵀ R_Q;
//! - `x`/`y`/`z`: |p_k − q_k| along that world axis (our addition).
//!
//! The series is summarised by [`crate::stats::Statistics`].

use super::{ErrorSeries, MetricError, PoseRelation};
use crate::par;
use crate::sync::Association;

/// APE errors of an association (estimate already aligned).
pub fn ape_errors(assoc: &Association, relation: PoseRelation) -> Vec<f64> {
    let r = &assoc.reference;
    let e = &assoc.estimate;
    let n = r.len().min(e.len());
    // Every element on its own (par::fill: the same bits on any number of threads).
    let mut out = vec![0.0; n];
    crate::mem::advise_huge_pages(&out);
    match relation {
        PoseRelation::Trans | PoseRelation::PointDistance => {
            par::fill(&mut out, |k| (e.positions[k] - r.positions[k]).norm())
        }
        PoseRelation::X | PoseRelation::Y | PoseRelation::Z => {
            let axis = match relation {
                PoseRelation::X => 0,
                PoseRelation::Y => 1,
                _ => 2,
            };
            par::fill(&mut out, |k| {
                (e.positions[k][axis] - r.positions[k][axis]).abs()
            })
        }
        _ => par::fill(&mut out, |k| {
            let err = e.pose(k).isometry().inverse() * r.pose(k).isometry();
            relation.of_error_pose(&err)
        }),
    }
    out
}

/// APE errors and their statistics.
pub fn ape(assoc: &Association, relation: PoseRelation) -> Result<ErrorSeries, MetricError> {
    ErrorSeries::new(ape_errors(assoc, relation))
}
