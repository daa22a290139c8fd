//! What the evaluations share between reading and scoring: the time offset
//! resolved, the tracks prepared (cropped, associated, aligned), and the
//! warning when few poses matched.

use posetools::metrics::{prepare_owned, PrepareOptions};
use posetools::offset::{OffsetReport, OffsetSpec};
use posetools::register::align::AlignMode;
use posetools::sync::{self, SyncOptions};
use posetools::Track;

use crate::error::{Fail, Res};
use crate::input::{Pair, Tracks};

/// `offset="auto"` resolved on the loaded tracks (the ground truth cropped to
/// t_start/t_end as the evaluation is), as evalctl's `resolve_offset`.
pub(crate) fn resolve_offset(
    spec: OffsetSpec,
    gt: &Track,
    est: &Track,
    opts: &mut PrepareOptions,
) -> Res<OffsetReport> {
    posetools::offset::resolve(spec, gt, est, opts).map_err(|e| Fail::Other(e.to_string()))
}

pub(crate) fn sparse_warning(
    warnings: &mut Vec<String>,
    matched: usize,
    n: usize,
    n_gt: usize,
    s: &SyncOptions,
) {
    if let Some(w) = sync::sparse_match_warning(matched, n, n_gt, s) {
        warnings.push(w);
    }
}

/// What ape, rpe and align share: loaded, offset resolved, prepared.
pub(crate) struct Prepared {
    pub(crate) p: posetools::metrics::Prepared,
    pub(crate) opts: PrepareOptions,
    pub(crate) offset: OffsetReport,
    pub(crate) n_gt: usize,
    pub(crate) n_est: usize,
    pub(crate) warnings: Vec<String>,
    /// The whole estimate before alignment (align only).
    pub(crate) whole: Option<Track>,
}

pub(crate) fn prepare(
    pair: Pair,
    mut opts: PrepareOptions,
    spec: OffsetSpec,
    keep: bool,
) -> Res<Prepared> {
    let label = pair.label();
    let Tracks {
        gt,
        est,
        mut warnings,
    } = pair.load()?;
    let offset = resolve_offset(spec, &gt, &est, &mut opts).map_err(|e| e.context(&label))?;
    let (n_gt, n_est, n_matchable) = (gt.len(), est.len(), opts.matchable(&est));
    let whole = keep.then(|| est.clone());
    let p = prepare_owned(gt, est, &opts).map_err(|e| Fail::from(e).context(&label))?;
    sparse_warning(
        &mut warnings,
        p.association.len(),
        n_matchable,
        n_gt,
        &opts.sync,
    );
    Ok(Prepared {
        p,
        opts,
        offset,
        n_gt,
        n_est,
        warnings,
        whole,
    })
}

/// The scoring commands' sync with the offset resolved (SE3 fine stage for se3, else Sim3).
pub(crate) fn score_sync(
    sync: SyncOptions,
    spec: OffsetSpec,
    gt: &Track,
    est: &Track,
    align: AlignMode,
) -> Res<(SyncOptions, OffsetReport)> {
    match spec {
        OffsetSpec::Fixed(v) => Ok((SyncOptions { offset: v, ..sync }, OffsetReport::fixed(v))),
        OffsetSpec::Auto { max } => {
            let e = posetools::offset::estimate(gt, est, max, align != AlignMode::Se3)
                .map_err(|e| Fail::Other(e.to_string()))?;
            Ok((
                SyncOptions {
                    offset: e.value,
                    ..sync
                },
                e.report(),
            ))
        }
    }
}
