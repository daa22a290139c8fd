//! The analysis hand-off: after a successful run, analyse its `poses.txt`
//! against the sequence's `groundtruth.txt` with `posetools` and write
//! `analysis/metrics.json` (+ a human `metrics.txt`).
//!
//! All the mathematics is posetools' (reading, time association, registration
//! with the algorithm's default alignment — Sim3 for monocular, SE3 for
//! stereo/RGB-D — error statistics, thesis metrics); this module only wires it
//! to the results store. Metrics posetools does not provide yet are left out of
//! metrics.json (see [`crate::store::Metrics`]).
//!
//! A failure of the analysis (malformed or empty poses, no temporal overlap
//! with the ground truth, degenerate registration) moves the run to
//! `analysis_failed` with the reason in run.json `analysis_error`; it is never
//! an evalctl error.

use std::path::Path;

use chrono::Utc;

use crate::manifest::algorithms::Alignment;
use crate::store::{
    self, ErrorStats, KeyframeMetrics, Metrics, Registration, RunRecord, RunState, StoreError,
    ThesisCounts,
};
use posetools::offset::{OffsetReport, OffsetSpec};

/// Thesis thresholds u1 = 1 cm, u2 = 10 cm (docs/design.md "The thesis metrics M1–M6").
pub const U1: f64 = 0.01;
pub const U2: f64 = 0.10;

fn stats(s: posetools::stats::Statistics) -> ErrorStats {
    ErrorStats {
        n: s.n,
        rmse: s.rmse,
        mean: s.mean,
        median: s.median,
        std: s.std,
        min: s.min,
        max: s.max,
        sse: s.sse,
    }
}

/// The sequence's frame stamps (the first number of every rgb.txt line); `None`
/// without a readable rgb.txt (the thesis metrics then count ground-truth
/// samples). Lines that do not start with a number are skipped: the runner
/// read the same file, and the analysis must not fail on a comment.
fn frame_stamps(sequence_dir: &Path) -> Option<Vec<f64>> {
    let text = std::fs::read_to_string(sequence_dir.join("rgb.txt")).ok()?;
    let frames: Vec<f64> = text
        .lines()
        .filter(|l| !l.trim_start().starts_with('#'))
        .filter_map(|l| l.split_whitespace().next()?.parse::<f64>().ok())
        .filter(|t| t.is_finite())
        .collect();
    (!frames.is_empty()).then_some(frames)
}

/// What the analysis computed from the tracks (before it is laid out as
/// [`Metrics`]).
#[derive(Debug)]
struct Scored {
    thesis: posetools::metrics::thesis::ThesisMetrics,
    /// The association (estimate already registered); `None` for an empty estimate.
    association: Option<posetools::sync::Association>,
    alignment: Option<posetools::register::Sim3>,
    ate: Option<ErrorStats>,
    rpe: Option<ErrorStats>,
}

/// The run hand-off's association and registration: one-to-one within the
/// 10 ms tolerance, the algorithm's alignment, the estimate shifted by `offset` s
/// (algorithms.yaml `analysis: {offset: …}`). poses.txt and keyframes.txt use the same.
fn prepare_options(alignment: Alignment, offset: f64) -> posetools::metrics::PrepareOptions {
    use posetools::metrics::PrepareOptions;
    use posetools::register::align::AlignMode;
    use posetools::sync::{SyncMethod, SyncOptions, DEFAULT_MAX_DIFF};
    PrepareOptions {
        sync: SyncOptions {
            method: SyncMethod::OneToOne,
            max_diff: DEFAULT_MAX_DIFF,
            offset,
            ..SyncOptions::default()
        },
        align: match alignment {
            Alignment::Sim3 => AlignMode::Sim3,
            Alignment::Se3 => AlignMode::Se3,
            Alignment::None => AlignMode::None,
        },
        ..PrepareOptions::default()
    }
}

/// The analysis on tracks, no I/O (see [`analyse`]).
///
/// The thesis metrics count the *frames*: `m` = the frames inside the ground
/// truth's span, `n` = those frames with an estimate pose (paired one-to-one,
/// |Δt| < 10 ms, among the poses that matched the ground truth), so an estimate
/// reporting faster than the camera (a VIO at IMU rate, an interpolating
/// tracker, a runner writing the 100 Hz ground truth) tracks each frame once:
/// M1 ≤ 1 and M3 ∈ [0, 5]. The ATE and RPE keep every matched pose.
fn score(
    gt: &posetools::Track,
    frames: Option<&[f64]>,
    est: &posetools::Track,
    alignment: Alignment,
    offset: f64,
) -> Result<Scored, String> {
    use posetools::metrics::thesis::{thesis_metrics_on, Reference, Thresholds};
    use posetools::metrics::{ape, prepare, rpe, PoseRelation};
    use posetools::sync::DEFAULT_MAX_DIFF;
    if gt.is_empty() {
        return Err("the ground truth has no pose".into());
    }
    let tolerance = DEFAULT_MAX_DIFF;
    let reference = match frames {
        Some(f) => Reference::frames(f, gt, tolerance),
        None => Reference::groundtruth(gt),
    };
    let thresholds = Thresholds { u1: U1, u2: U2 };
    let gt0 = gt.stamps[0];
    if est.is_empty() {
        // Never initialised: a valid result (docs/runner-api.md), scored
        // n = 0 — M1 = M3 = 0, no error statistics, M6 never reached.
        let thesis = thesis_metrics_on(&reference, gt0, &[], &[], tolerance, &thresholds)
            .map_err(|e| format!("thesis metrics: {e}"))?;
        return Ok(Scored {
            thesis,
            association: None,
            alignment: None,
            ate: None,
            rpe: None,
        });
    }
    let opts = prepare_options(alignment, offset);
    let prepared = prepare(gt, est, &opts).map_err(|e| format!("time sync / registration: {e}"))?;
    let assoc = prepared.association;
    let ape_series = ape::ape(&assoc, PoseRelation::Trans).map_err(|e| format!("APE: {e}"))?;
    // RPE needs two poses; a one-pose estimate simply has none.
    let rpe = rpe::rpe(&assoc, &rpe::RpeOptions::default())
        .ok()
        .map(|(series, _)| stats(series.stats));
    let offset = assoc.options.offset;
    let stamps: Vec<f64> = assoc.estimate.stamps.iter().map(|t| t + offset).collect();
    let thesis = thesis_metrics_on(
        &reference,
        gt0,
        &stamps,
        &ape_series.errors,
        tolerance,
        &thresholds,
    )
    .map_err(|e| format!("thesis metrics: {e}"))?;
    Ok(Scored {
        thesis,
        ate: Some(stats(ape_series.stats)),
        rpe,
        alignment: Some(prepared.alignment),
        association: Some(assoc),
    })
}

/// Analyse one run directory; `Err` is a human reason for `analysis_failed`.
///
/// Steps (all posetools, `metrics::prepare` then the metrics): read both TUM
/// files and the frame stamps of rgb.txt; associate one-to-one by timestamp
/// (TUM `associate.py`, tolerance 10 ms); register with the algorithm's
/// alignment (Umeyama, Sim3 or SE3) on all pairs; then ATE = APE of the
/// translation part (evo `ape -a [-s]`), RPE = translation part over
/// consecutive pairs (evo `rpe --delta 1 --delta_unit f`), and M1–M6 from the
/// same per-pose errors d_i, counted per frame (see `score`; metrics.json
/// `counted` says what m and n counted).
pub fn analyse(run_dir: &Path, record: &RunRecord) -> Result<Metrics, String> {
    let spec = &record.spec;
    let gt_path = spec.sequence_dir.join("groundtruth.txt");
    let est_path = run_dir.join(store::POSES_TXT);
    let gt = posetools::io::tum::read(&gt_path)
        .map_err(|e| format!("ground truth: {e}"))?
        .track;
    let est = posetools::io::tum::read(&est_path)
        .map_err(|e| format!("poses.txt: {e}"))?
        .track;
    if gt.is_empty() {
        return Err(format!("{} has no pose", gt_path.display()));
    }
    // algorithms.yaml `analysis: {offset: …}`: a given or estimated time offset.
    let offset = match spec.analysis.offset {
        None => None,
        Some(OffsetSpec::Fixed(v)) => Some(OffsetReport::fixed(v)),
        Some(OffsetSpec::Auto { .. }) if est.is_empty() => None,
        Some(OffsetSpec::Auto { max }) => {
            let scale = spec.alignment != Alignment::Se3;
            let e = posetools::offset::estimate(&gt, &est, max, scale)
                .map_err(|e| format!("time offset (analysis: offset: auto): {e}"))?;
            Some(e.report())
        }
    };
    let offset_s = offset.as_ref().map_or(0.0, |o| o.value);
    let frames = frame_stamps(&spec.sequence_dir);
    let scored = score(&gt, frames.as_deref(), &est, spec.alignment, offset_s)?;
    if let Some(assoc) = &scored.association {
        // Per-run plots (posetools::plot::run): position / orientation error over
        // time and the trajectory views. Drawing is a convenience for people: a
        // plot that cannot be drawn or written never turns a computed analysis
        // into a failure.
        let title = format!(
            "{} · {}/{} · trial {}",
            spec.algorithm, spec.dataset, spec.sequence, spec.trial
        );
        let _ = posetools::plot::run::write_run_plots(
            &run_dir.join(store::ANALYSIS_DIR).join("plots"),
            &posetools::plot::run::RunPlotInput {
                groundtruth: &gt,
                estimate: &assoc.estimate,
                matched_groundtruth: &assoc.reference,
                title: &title,
            },
        );
    }
    let t = &scored.thesis;
    let registration = scored.alignment.as_ref().map(registration);
    let tolerance = posetools::sync::DEFAULT_MAX_DIFF;
    Ok(Metrics {
        algorithm: spec.algorithm.clone(),
        dataset: spec.dataset.clone(),
        sequence: spec.sequence.clone(),
        trial: spec.trial,
        run_key: record.run_key.clone(),
        alignment: spec.alignment.as_str().to_string(),
        u1: U1,
        u2: U2,
        n_groundtruth: gt.len(),
        n_estimate: est.len(),
        n_matched: scored.association.as_ref().map_or(0, |a| a.len()),
        counted: Some(counts(t, tolerance)),
        m1: Some(t.m1),
        m2_u1: Some(t.m2_u1),
        m2_u2: Some(t.m2_u2),
        m3: Some(t.m3),
        m3_star: Some(t.m3_star),
        m4: t.m4,
        m5: t.m5,
        m6: Some(t.m6),
        ate: scored.ate,
        rpe: scored.rpe,
        path_length: Some(gt.path_length()),
        registration,
        offset,
        keyframes: keyframes(run_dir, &gt, &prepare_options(spec.alignment, offset_s)),
    })
}

fn registration(tf: &posetools::Sim3) -> Registration {
    let r = tf.rotation_matrix();
    Registration {
        rotation: [
            r[(0, 0)],
            r[(0, 1)],
            r[(0, 2)],
            r[(1, 0)],
            r[(1, 1)],
            r[(1, 2)],
            r[(2, 0)],
            r[(2, 1)],
            r[(2, 2)],
        ],
        translation: [tf.translation.x, tf.translation.y, tf.translation.z],
        scale: tf.scale,
    }
}

/// metrics.json `keyframes`: keyframes.txt (docs/runner-api.md, optional)
/// through the same association, offset and alignment mode as poses.txt,
/// aligned on its own (as the ORB-SLAM papers' keyframe ATE). `None` without
/// the file; a file that cannot be evaluated is recorded with its `error`
/// (the all-frame analysis stands).
fn keyframes(
    run_dir: &Path,
    gt: &posetools::Track,
    opts: &posetools::metrics::PrepareOptions,
) -> Option<KeyframeMetrics> {
    let path = run_dir.join(store::KEYFRAMES_TXT);
    if !path.is_file() {
        return None;
    }
    let failed = |n: usize, e: String| KeyframeMetrics {
        n,
        n_matched: 0,
        ate: None,
        registration: None,
        error: Some(e),
    };
    let kf = match posetools::io::tum::read(&path) {
        Ok(l) => l.track,
        Err(e) => return Some(failed(0, format!("keyframes.txt: {e}"))),
    };
    if kf.is_empty() {
        return Some(failed(0, "keyframes.txt has no pose".into()));
    }
    let p = match posetools::metrics::prepare(gt, &kf, opts) {
        Ok(p) => p,
        Err(e) => return Some(failed(kf.len(), format!("time sync / registration: {e}"))),
    };
    let ate = posetools::metrics::ape::ape(&p.association, posetools::metrics::PoseRelation::Trans)
        .ok()
        .map(|s| stats(s.stats));
    Some(KeyframeMetrics {
        n: kf.len(),
        n_matched: p.association.len(),
        ate,
        registration: Some(registration(&p.alignment)),
        error: None,
    })
}

/// metrics.json `counted`: m, n and what they counted.
fn counts(t: &posetools::metrics::thesis::ThesisMetrics, tolerance: f64) -> ThesisCounts {
    use posetools::metrics::thesis::ReferenceKind;
    ThesisCounts {
        m: t.n_groundtruth,
        n: t.n_matched,
        reference: match t.reference {
            ReferenceKind::Frames => "frames",
            ReferenceKind::GroundTruth => "ground_truth",
        }
        .to_string(),
        tolerance,
        description: t.reference.describe(tolerance),
    }
}

/// A short human summary (analysis/metrics.txt).
pub fn metrics_text(m: &Metrics) -> String {
    let mut s = format!(
        "{} on {}/{} trial {} (run {})\nalignment {}  gt {}  estimate {}  matched {}\n",
        m.algorithm,
        m.dataset,
        m.sequence,
        m.trial,
        m.run_key,
        m.alignment,
        m.n_groundtruth,
        m.n_estimate,
        m.n_matched
    );
    if let Some(c) = &m.counted {
        s += &format!("M1 = n / m = {} / {}: {}\n", c.n, c.m, c.description);
    }
    let pct = |v: Option<f64>| v.map_or("–".to_string(), |v| format!("{:.1} %", v * 100.0));
    let num = |v: Option<f64>, unit: &str| v.map_or("–".to_string(), |v| format!("{v:.4}{unit}"));
    s += &format!(
        "M1 {}  M2(u1) {}  M2(u2) {}  M3 {}  M3* {}  M4 {}  M5 {}  M6 {}\n",
        pct(m.m1),
        pct(m.m2_u1),
        pct(m.m2_u2),
        num(m.m3, ""),
        num(m.m3_star, ""),
        num(m.m4, " m"),
        num(m.m5, " s"),
        match m.m6 {
            None => "–".to_string(),
            Some(None) => "never".to_string(),
            Some(Some(v)) => format!("{v:.3} s"),
        }
    );
    if let Some(a) = &m.ate {
        s += &format!(
            "ATE rmse {:.4} m  mean {:.4}  median {:.4}  max {:.4}  (n {})\n",
            a.rmse, a.mean, a.median, a.max, a.n
        );
    }
    if let Some(r) = &m.rpe {
        s += &format!("RPE rmse {:.4}  mean {:.4}  (n {})\n", r.rmse, r.mean, r.n);
    }
    if let Some(k) = &m.keyframes {
        match (&k.ate, &k.error) {
            (Some(a), _) => {
                s += &format!(
                    "keyframe ATE rmse {:.4} m  ({} of {} keyframes matched)\n",
                    a.rmse, k.n_matched, k.n
                )
            }
            (None, Some(e)) => s += &format!("keyframes: {e}\n"),
            (None, None) => {}
        }
    }
    if let Some(o) = &m.offset {
        s += &format!("time offset {} s ({})\n", o.value, o.method);
    }
    s
}

/// Analyse a succeeded run and record the result in run.json:
/// `analysed` with analysis/metrics.json, or `analysis_failed` with the reason.
pub fn analyse_and_record(run_dir: &Path, record: &mut RunRecord) -> Result<(), StoreError> {
    if record.execution_state.is_none() {
        record.execution_state = Some(record.state);
    }
    let dir = run_dir.join(store::ANALYSIS_DIR);
    let outcome = analyse(run_dir, record).and_then(|m| {
        crate::fsutil::write_json_atomic(&dir.join(store::METRICS_JSON), &m)
            .and_then(|()| {
                crate::fsutil::write_atomic(
                    &dir.join(store::METRICS_TXT),
                    metrics_text(&m).as_bytes(),
                )
            })
            .map_err(|e| format!("cannot write {}: {e}", dir.display()))
    });
    match outcome {
        Ok(()) => {
            record.state = RunState::Analysed;
            record.analysis_error = None;
        }
        Err(reason) => {
            record.state = RunState::AnalysisFailed;
            record.analysis_error = Some(reason);
        }
    }
    record.timings.analysed_at = Some(Utc::now());
    record.save(run_dir)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{UnitQuaternion, Vector3};
    use posetools::Track;

    /// The ground truth at 100 Hz over 1.93 s (194 poses, a helix) and the
    /// sequence's 20 frames at 10 Hz — a toy sequence.
    fn sequence() -> (Track, Vec<f64>) {
        let mut gt = Track::new();
        for k in 0..194 {
            let t = 0.01 * k as f64;
            gt.push(
                100.0 + t,
                Vector3::new(t.cos(), t.sin(), 0.2 * t),
                UnitQuaternion::identity(),
            );
        }
        let frames = (0..20).map(|k| 100.0 + 0.1 * k as f64).collect();
        (gt, frames)
    }

    /// An exact estimate at `per_frame` × the frame rate (poses on the ground
    /// truth's own 100 Hz stamps, every `10 / per_frame`-th one).
    fn estimate(gt: &Track, per_frame: f64) -> Track {
        let step = (10.0 / per_frame).round() as usize;
        let keep: Vec<usize> = (0..gt.len()).step_by(step).collect();
        gt.select(&keep)
    }

    #[test]
    fn estimates_faster_than_the_camera_score_each_frame_once() {
        let (gt, frames) = sequence();
        // 10×: the runner wrote the ground truth itself (194 poses at 100 Hz).
        // Before the fix: m = 20 frames, n = 194 matched poses → M1 970 %.
        let s = score(
            &gt,
            Some(&frames),
            &estimate(&gt, 10.0),
            Alignment::Sim3,
            0.0,
        )
        .expect("10×");
        assert_eq!(s.association.as_ref().map(|a| a.len()), Some(194));
        assert_eq!((s.thesis.n_groundtruth, s.thesis.n_matched), (20, 20));
        assert!((s.thesis.m1 - 1.0).abs() < 1e-12, "{:?}", s.thesis);
        assert!((s.thesis.m3 - 5.0).abs() < 1e-3 && s.thesis.m3 <= 5.0);
        // 1×: one pose per frame.
        let s = score(
            &gt,
            Some(&frames),
            &estimate(&gt, 1.0),
            Alignment::Sim3,
            0.0,
        )
        .expect("1×");
        assert_eq!((s.thesis.n_groundtruth, s.thesis.n_matched), (20, 20));
        assert!((s.thesis.m1 - 1.0).abs() < 1e-12);
        // 0.5×: every other frame.
        let s = score(
            &gt,
            Some(&frames),
            &estimate(&gt, 0.5),
            Alignment::Sim3,
            0.0,
        )
        .expect("0.5×");
        assert_eq!((s.thesis.n_groundtruth, s.thesis.n_matched), (20, 10));
        assert!((s.thesis.m1 - 0.5).abs() < 1e-12);
        assert!((s.thesis.m3 - 2.5).abs() < 1e-3, "{:?}", s.thesis);
        assert!((s.thesis.m3_star - 5.0).abs() < 1e-3);
        // Without rgb.txt the ground-truth samples are the reference.
        let s = score(&gt, None, &estimate(&gt, 10.0), Alignment::Sim3, 0.0).expect("no frames");
        assert_eq!((s.thesis.n_groundtruth, s.thesis.n_matched), (194, 194));
        let c = counts(&s.thesis, 0.01);
        assert_eq!((c.m, c.n, c.reference.as_str()), (194, 194, "ground_truth"));
    }

    #[test]
    fn metrics_json_says_what_m_and_n_counted() {
        let (gt, frames) = sequence();
        let s = score(&gt, Some(&frames), &estimate(&gt, 0.5), Alignment::Se3, 0.0).expect("score");
        let c = counts(&s.thesis, 0.01);
        assert_eq!((c.m, c.n, c.reference.as_str()), (20, 10, "frames"));
        assert!(c.description.contains("frames"), "{}", c.description);
        let v = serde_json::to_value(&c).expect("json");
        assert_eq!(v["m"], 20);
        assert_eq!(v["n"], 10);
        assert_eq!(v["reference"], "frames");
    }
}

#[cfg(test)]
mod keyframe_and_offset_tests {
    //! Real tracks of `../shared/data/tum_fr1_xyz` (read-only; copied into a
    //! temporary run folder at test time): RGBD-SLAM's poses, ORB-SLAM's keyframes.
    use std::collections::BTreeMap;
    use std::path::{Path, PathBuf};

    use super::*;
    use crate::manifest::algorithms::{AnalysisOptions, Limits};
    use crate::store::{Invocation, RunSpec};

    fn data() -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shared/data/tum_fr1_xyz")
    }

    fn record(analysis: AnalysisOptions) -> RunRecord {
        let spec = RunSpec {
            algorithm: "a".into(),
            build_identity: "t".into(),
            params_hash: "0".into(),
            parameters: BTreeMap::new(),
            dataset: "tum".into(),
            sequence: "fr1_xyz".into(),
            sequence_sha256: "0".into(),
            trial: 0,
            sequence_dir: data(),
            sequence_duration_s: 30.0,
            invocation: Invocation::Local {
                command: vec!["true".into()],
                env: BTreeMap::new(),
            },
            timeout_s: 60.0,
            idle_s: None,
            ladder: Default::default(),
            limits: Limits::default(),
            alignment: Alignment::Sim3,
            analysis,
        };
        RunRecord::planned("k".into(), spec, "local")
    }

    /// Copy `name` into `dir/to` with every stamp shifted by `delta` s.
    fn put(dir: &Path, name: &str, to: &str, delta: f64) {
        let text = std::fs::read_to_string(data().join(name)).expect("fixture");
        let mut out = String::new();
        for line in text.lines().filter(|l| !l.starts_with('#')) {
            let mut it = line.split_whitespace();
            if let Some(t) = it.next().and_then(|t| t.parse::<f64>().ok()) {
                out += &format!("{:.6} {}\n", t + delta, it.collect::<Vec<_>>().join(" "));
            }
        }
        std::fs::write(dir.join(to), out).expect("write");
    }

    #[test]
    fn keyframes_are_evaluated_beside_the_frames() {
        let tmp = tempfile::tempdir().expect("tmp");
        put(tmp.path(), "rgbdslam.txt", store::POSES_TXT, 0.0);
        let m = analyse(tmp.path(), &record(AnalysisOptions::default())).expect("analysis");
        assert!(m.keyframes.is_none(), "no keyframes.txt, no entry");
        assert!(m.offset.is_none());
        put(tmp.path(), "orb_kf_mono.txt", store::KEYFRAMES_TXT, 0.0);
        let m = analyse(tmp.path(), &record(AnalysisOptions::default())).expect("analysis");
        let k = m.keyframes.expect("keyframes");
        assert_eq!((k.n, k.n_matched), (32, 32));
        // The fixture's evo reference row ape_fr1orbkf_sim3 (evo_ape -as): rmse 0.0097545819 over 32.
        let ate = k.ate.expect("ate");
        assert!((ate.rmse - 0.0097545819).abs() < 1e-9, "{ate:?}");
        assert!(k.registration.is_some() && k.error.is_none());
        // The all-frame ATE is unchanged by the keyframes.
        assert!((m.ate.expect("ate").rmse - 0.0134).abs() < 1e-3);
        // A broken keyframes.txt is recorded, the analysis stands.
        std::fs::write(tmp.path().join(store::KEYFRAMES_TXT), "1 2 3\n").expect("write");
        let m = analyse(tmp.path(), &record(AnalysisOptions::default())).expect("analysis");
        let k = m.keyframes.expect("keyframes");
        assert!(k.ate.is_none() && k.error.expect("error").contains("keyframes.txt"));
    }

    #[test]
    fn analysis_offset_auto_recovers_a_shifted_run() {
        let tmp = tempfile::tempdir().expect("tmp");
        put(tmp.path(), "rgbdslam.txt", store::POSES_TXT, 0.3);
        // Without an offset the pairs are 0.3 s apart in time.
        let plain = analyse(tmp.path(), &record(AnalysisOptions::default())).expect("analysis");
        assert!(plain.offset.is_none());
        let auto = AnalysisOptions {
            offset: Some(posetools::offset::OffsetSpec::Auto { max: 1.0 }),
        };
        let m = analyse(tmp.path(), &record(auto)).expect("analysis");
        let o = m.offset.expect("offset");
        assert_eq!(o.method, "auto");
        // The unshifted estimate's own offset is +5.6 ms (posetools::offset tests).
        assert!((o.value + 0.3 - 0.0056).abs() < 0.002, "{o:?}");
        let (with, without) = (m.ate.expect("ate").rmse, plain.ate.expect("ate").rmse);
        assert!(with < 0.015 && without > 2.0 * with, "{with} vs {without}");
        assert!(m.n_matched > 700, "{}", m.n_matched);
    }
}
