//! A sequence page (`sequences/<dataset>--<sequence>.html`): the algorithms'
//! trajectories over the ground truth.
//!
//! Each analysed trial's `poses.txt` is mapped by the registration its analysis
//! found (`metrics.json` `registration`: `p_gt ≈ s·R·p_est + t`), so a track is
//! drawn exactly where its ATE was measured. The 2D figure (top and side view,
//! [`TracksFigure`], the figure of `evalctl plot --ref`) shows, per algorithm,
//! its **median-ATE trial**: the trials sorted by ATE rmse, the one at position
//! ⌊(n−1)/2⌋ (for an even count the lower of the two middle trials). The 3D
//! view ([`crate::report::view3d`]) carries every analysed trial, the median
//! ones shown, and per pose the translation error against the ground-truth pose
//! matched as the analysis matched it (one-to-one, 10 ms), for colouring by ATE.
//!
//! The ground truth is `groundtruth.txt` of the sequence folder named in the
//! runs' records; when it or a `poses.txt` cannot be read the page says so.

use std::fmt::Write as _;

use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};
use posetools::plot::tracks::TracksFigure;
use posetools::plot::Figure;
use posetools::sync::{associate, SyncMethod, SyncOptions};
use posetools::{Sim3, Track};

use super::parts::{head, png_img};
use super::paths::run_page;
use crate::report::collect::RunRow;
use crate::report::error::ReportError;
use crate::report::escape::html as esc;
use crate::report::model::Report;
use crate::report::table::Table;
use crate::report::view3d::{self, Track3d, View3d};
use crate::store::{self, Metrics, RunRecord};

/// The transform of a run's registration (identity when absent).
pub fn registration(m: &Metrics) -> Sim3 {
    let Some(r) = &m.registration else {
        return Sim3::identity();
    };
    let rot = Rotation3::from_matrix(&Matrix3::from_row_slice(&r.rotation));
    Sim3::new(
        UnitQuaternion::from_rotation_matrix(&rot),
        Vector3::from(r.translation),
        r.scale,
    )
}

/// The median-ATE trial of `runs` (analysed runs with an ATE): index into `runs`.
pub fn median_trial(runs: &[&RunRow]) -> Option<usize> {
    let mut with: Vec<(f64, usize)> = runs
        .iter()
        .enumerate()
        .filter_map(|(i, r)| Some((r.metrics.as_ref()?.ate?.rmse, i)))
        .filter(|(a, _)| a.is_finite())
        .collect();
    with.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    with.get(with.len().checked_sub(1)? / 2).map(|&(_, i)| i)
}

/// One algorithm's trials on the page.
struct Algo<'a> {
    name: &'a str,
    runs: Vec<&'a RunRow>,
    median: Option<usize>,
}

/// Render the page of a per-sequence table.
pub fn render(report: &Report, table: &Table) -> Result<String, ReportError> {
    let seq = table.sequence.as_deref().unwrap_or("");
    let title = format!("{} / {}", table.dataset, seq);
    let algos: Vec<Algo<'_>> = table
        .cells
        .iter()
        .map(|c| {
            let runs: Vec<&RunRow> = report
                .runs
                .iter()
                .filter(|r| r.dataset == table.dataset && r.sequence == seq)
                .filter(|r| r.algorithm == c.algorithm)
                .collect();
            let median = median_trial(&runs);
            Algo {
                name: &c.algorithm,
                runs,
                median,
            }
        })
        .collect();
    let mut notes: Vec<String> = Vec::new();
    let gt = load_groundtruth(report, &algos, &mut notes);

    let mut o = head(&format!("sequence {title}"));
    let _ = writeln!(
        o,
        "<nav><a href=\"../report.html#{}\">report {}</a></nav>\n<h1>{}</h1>",
        esc(&table.id()),
        esc(&report.name),
        esc(&title)
    );
    // Trials table: every run of the sequence, linked to its page.
    o.push_str(
        "<table class=\"trials\"><thead><tr><th>#</th><th>algorithm</th><th>trial</th><th>state</th>\
         <th>ATE rmse [m]</th><th>M3</th><th>run</th></tr></thead><tbody>\n",
    );
    for (k, a) in algos.iter().enumerate() {
        let rank = table.cells[k].rank.map_or("–".into(), |r| r.to_string());
        for (i, r) in a.runs.iter().enumerate() {
            let m = r.metrics.as_ref();
            let ate = m.and_then(|m| m.ate).map(|s| s.rmse);
            let _ = writeln!(
                o,
                "<tr class=\"{cls}\" data-algorithm=\"{algo}\" data-trial=\"{t}\"{med}><td>{rank}</td><td>{algo}</td>\
                 <td class=\"num\">{t}{star}</td><td>{state}</td><td class=\"num\">{ate}</td><td class=\"num\">{m3}</td>\
                 <td><a href=\"../{href}\"><code>{key}</code></a></td></tr>",
                cls = if m.is_none() { "failed" } else { "" },
                algo = esc(a.name),
                t = r.trial,
                med = if a.median == Some(i) { " data-median" } else { "" },
                star = if a.median == Some(i) { " (median ATE)" } else { "" },
                state = esc(&r.state),
                ate = ate.map_or("—".into(), |v| format!("{v:.4}")),
                m3 = m.and_then(|m| m.m3).map_or("—".into(), |v| format!("{v:.3}")),
                href = esc(&run_page(&r.run_key)),
                key = esc(&r.run_key),
            );
        }
    }
    o.push_str("</tbody></table>\n");

    let Some(gt) = gt else {
        for n in &notes {
            let _ = writeln!(o, "<p class=\"note\">{}</p>", esc(n));
        }
        o.push_str(
            "<p class=\"note\">No trajectory view without the ground truth.</p>\n</body></html>\n",
        );
        return Ok(o);
    };
    // Every analysed trial, registered.
    let mut tracks3d = Vec::new();
    let mut medians: Vec<(String, Track)> = Vec::new();
    for (k, a) in algos.iter().enumerate() {
        let colour = posetools::plot::color(k + 1);
        for (i, r) in a.runs.iter().enumerate() {
            let Some(m) = &r.metrics else { continue };
            let path = report.results.join(&r.dir).join(store::POSES_TXT);
            let est = match posetools::io::tum::read(&path) {
                Ok(l) => l.track.transformed(&registration(m)),
                Err(e) => {
                    notes.push(format!(
                        "{} trial {}: {} cannot be read: {e}",
                        a.name,
                        r.trial,
                        path.display()
                    ));
                    continue;
                }
            };
            if est.is_empty() {
                continue;
            }
            let errors = pose_errors(&gt, &est);
            let ate = m.ate.map(|s| s.rmse);
            if a.median == Some(i) {
                let label = format!(
                    "{} (trial {}, ATE {})",
                    a.name,
                    r.trial,
                    ate.map_or("—".into(), |v| format!("{v:.4} m"))
                );
                medians.push((label, est.clone()));
            }
            tracks3d.push(Track3d {
                algorithm: a.name.to_string(),
                trial: r.trial,
                run_key: r.run_key.clone(),
                ate,
                shown: a.median == Some(i),
                color: view3d::hex(colour),
                p: view3d::flat(est.positions.iter().copied()),
                e: errors,
            });
        }
    }
    o.push_str("<h2>Registered trajectories (median-ATE trial of each algorithm)</h2>\n");
    let mut labelled: Vec<(String, &Track)> = vec![("ground truth".into(), &gt)];
    labelled.extend(medians.iter().map(|(l, t)| (l.clone(), t)));
    let fig = TracksFigure::new(
        &format!("{title} — registered onto the ground truth"),
        labelled,
    )?;
    let png = fig.render_png()?;
    o.push_str(&png_img(
        &png,
        &format!("{title}: top and side view"),
        " class=\"plot\" data-plot=\"tracks\"",
    ));
    o.push('\n');
    o.push_str(
        "<h2>3D view</h2>\n<p class=\"note\">Every analysed trial; the median-ATE trial of each \
         algorithm is on. The view can be linked: <code>#az=30&amp;el=20&amp;zoom=1.5</code>, \
         <code>hide=algorithm,…</code>, <code>trials=all</code>, <code>color=ate</code>, \
         <code>gt=0</code>, <code>legend=0</code>, <code>full=1</code>.</p>\n",
    );
    o.push_str(&view3d::render(&View3d {
        title: title.clone(),
        groundtruth: view3d::flat(gt.positions.iter().copied()),
        gt_color: view3d::hex(posetools::plot::color(0)),
        tracks: tracks3d,
    }));
    for n in &notes {
        let _ = writeln!(o, "<p class=\"note\">{}</p>", esc(n));
    }
    o.push_str("</body></html>\n");
    Ok(o)
}

/// The ground truth of the sequence, from the first readable record's
/// sequence folder.
fn load_groundtruth(report: &Report, algos: &[Algo<'_>], notes: &mut Vec<String>) -> Option<Track> {
    let mut tried = std::collections::BTreeSet::new();
    for r in algos.iter().flat_map(|a| a.runs.iter()) {
        let Ok(rec) = RunRecord::load(&report.results.join(&r.dir)) else {
            continue;
        };
        let path = rec.spec.sequence_dir.join("groundtruth.txt");
        if !tried.insert(path.clone()) {
            continue;
        }
        match posetools::io::tum::read(&path) {
            Ok(l) if !l.track.is_empty() => return Some(l.track),
            Ok(_) => notes.push(format!("{} has no pose", path.display())),
            Err(e) => notes.push(format!("ground truth {}: {e}", path.display())),
        }
    }
    if tried.is_empty() {
        notes.push("no run of this sequence has a readable run.json".into());
    }
    None
}

/// Per pose of `est`: its distance to the ground-truth pose matched one-to-one
/// (as the analysis matches), −1 when it has no match.
fn pose_errors(gt: &Track, est: &Track) -> Vec<f64> {
    let mut e = vec![-1.0; est.len()];
    let opts = SyncOptions {
        method: SyncMethod::OneToOne,
        ..SyncOptions::default()
    };
    if let Ok(a) = associate(gt, est, &opts) {
        for (k, &i) in a.estimate_indices.iter().enumerate() {
            let d = (est.positions[i] - a.reference.positions[k]).norm();
            e[i] = (d * 1e5).round() / 1e5;
        }
    }
    e
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(trial: u32, ate: Option<f64>) -> RunRow {
        let metrics = ate.map(|rmse| {
            let s = crate::store::ErrorStats {
                n: 1,
                rmse,
                mean: rmse,
                median: rmse,
                std: 0.0,
                min: rmse,
                max: rmse,
                sse: rmse * rmse,
            };
            serde_json::from_value::<Metrics>(serde_json::json!({
                "algorithm": "a", "dataset": "d", "sequence": "s", "trial": trial, "run_key": "k",
                "alignment": "se3", "u1": 0.01, "u2": 0.1, "n_groundtruth": 1, "n_estimate": 1,
                "n_matched": 1, "ate": s,
            }))
            .expect("metrics")
        });
        RunRow {
            dataset: "d".into(),
            sequence: "s".into(),
            algorithm: "a".into(),
            trial,
            run_key: format!("k{trial}"),
            state: if ate.is_some() { "analysed" } else { "failed" }.into(),
            execution_state: None,
            message: None,
            dir: "x".into(),
            metrics,
            configuration: String::new(),
            resources: None,
            peak_memory_bytes: None,
        }
    }

    #[test]
    fn median_trial_is_the_middle_ate_lower_for_even_counts() {
        let rs = [
            row(0, Some(0.3)),
            row(1, None),
            row(2, Some(0.1)),
            row(3, Some(0.2)),
        ];
        let refs: Vec<&RunRow> = rs.iter().collect();
        assert_eq!(median_trial(&refs), Some(3), "0.1 < [0.2] < 0.3");
        let refs: Vec<&RunRow> = [&rs[0], &rs[2]].into_iter().collect();
        assert_eq!(median_trial(&refs), Some(1), "the lower of 0.1, 0.3");
        assert_eq!(median_trial(&[&rs[1]]), None);
    }

    #[test]
    fn registration_round_trips_the_metrics_matrix() {
        let q = UnitQuaternion::from_euler_angles(0.3, -0.1, 1.2);
        let r = q.to_rotation_matrix();
        let mut m = row(0, Some(0.1)).metrics.expect("m");
        let mut rotation = [0.0; 9];
        for i in 0..3 {
            for j in 0..3 {
                rotation[3 * i + j] = r[(i, j)];
            }
        }
        m.registration = Some(crate::store::Registration {
            rotation,
            translation: [1.0, 2.0, 3.0],
            scale: 0.5,
        });
        let tf = registration(&m);
        let p = Vector3::new(0.4, -0.7, 2.0);
        let want = q * p * 0.5 + Vector3::new(1.0, 2.0, 3.0);
        assert!((tf.apply_point(&p) - want).norm() < 1e-12);
    }
}
