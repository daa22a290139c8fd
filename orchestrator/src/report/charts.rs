//! The report's charts, per dataset: a box plot of ATE rmse (one box per
//! algorithm and sequence, over its trials), a bar chart of the median M3 with
//! its min–max range, and — when a variant has a frame latency — the scatter
//! of ATE rmse against median frame latency on log axes with the Pareto front
//! ([`super::cost`]) as a step line, front points filled. Drawn by
//! `posetools::plot::{charts, scatter}`; written as PNG + SVG into
//! `<report>/charts/`.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use posetools::plot::charts::CategoryChart;
use posetools::plot::scatter::{ScatterFigure, ScatterPoint};
use posetools::plot::Figure;

use super::error::ReportError;
use super::escape::slug;
use super::metric::MetricId;
use super::model::{ChartFile, Report};

/// Write the charts of `report` under `dir/charts/`; appends the paths to `files`.
pub fn write_charts(
    report: &Report,
    dir: &Path,
    files: &mut Vec<PathBuf>,
) -> Result<Vec<ChartFile>, ReportError> {
    let mut out = Vec::new();
    let chart_dir = dir.join("charts");
    for dataset in report.datasets() {
        let tables: Vec<_> = report
            .tables
            .iter()
            .filter(|t| t.dataset == dataset && t.sequence.is_some())
            .collect();
        let groups: Vec<String> = tables.iter().filter_map(|t| t.sequence.clone()).collect();
        let series: Vec<String> = tables
            .iter()
            .flat_map(|t| t.cells.iter().map(|c| c.algorithm.clone()))
            .collect::<BTreeSet<_>>()
            .into_iter()
            .collect();
        if groups.is_empty() || series.is_empty() {
            continue;
        }
        let ate: Vec<Vec<Vec<f64>>> = series
            .iter()
            .map(|algo| {
                groups
                    .iter()
                    .map(|seq| {
                        report
                            .runs
                            .iter()
                            .filter(|r| {
                                r.dataset == dataset && &r.sequence == seq && &r.algorithm == algo
                            })
                            .filter_map(|r| r.metrics.as_ref())
                            .filter_map(|m| MetricId::AteRmse.value(m))
                            .collect()
                    })
                    .collect()
            })
            .collect();
        let m3: Vec<Vec<_>> = series
            .iter()
            .map(|algo| {
                tables
                    .iter()
                    .map(|t| {
                        t.cells
                            .iter()
                            .find(|c| &c.algorithm == algo)
                            .and_then(|c| c.get(MetricId::M3))
                            .map(|s| (s.median, Some((s.min, s.max))))
                    })
                    .collect()
            })
            .collect();
        let title = format!("{dataset}: ATE rmse per algorithm and sequence");
        let boxes =
            CategoryChart::boxes(&title, "ATE rmse [m]", groups.clone(), series.clone(), &ate)?;
        out.push(save(
            &boxes, &chart_dir, &dataset, "ate_box", &title, files,
        )?);
        let title = format!("{dataset}: M3 (median, min–max over trials)");
        let mut bars = CategoryChart::bars(&title, "M3 (0–5)", groups, series, &m3)?;
        bars.y_range = Some((0.0, 5.0));
        out.push(save(&bars, &chart_dir, &dataset, "m3_bar", &title, files)?);
        if let Some(p) = report.pareto_of(&dataset).filter(|p| !p.points.is_empty()) {
            let title = format!("{dataset}: ATE rmse vs median frame latency");
            // A zero median (a perfect synthetic run, a runner that timed
            // nothing) cannot sit on a log axis: named under the chart instead.
            let (drawn, zero): (Vec<_>, Vec<_>) = p
                .points
                .iter()
                .partition(|q| q.latency_median_s > 0.0 && q.ate_rmse > 0.0);
            let mut notes = p.notes();
            if !zero.is_empty() {
                let names: Vec<&str> = zero.iter().map(|q| q.algorithm.as_str()).collect();
                notes.push(format!(
                    "not drawn (a median of 0 has no place on a log axis): {}",
                    names.join(", ")
                ));
            }
            let points: Vec<ScatterPoint> = drawn
                .iter()
                .map(|q| ScatterPoint {
                    x: q.latency_median_s * 1e3,
                    y: q.ate_rmse,
                    label: q.algorithm.clone(),
                    on_front: q.on_front,
                })
                .collect();
            if !points.is_empty() {
                let fig = ScatterFigure::new(
                    &title,
                    ("median frame latency [ms]", true),
                    ("ATE rmse [m]", true),
                    points,
                    notes,
                )?;
                out.push(save(&fig, &chart_dir, &dataset, "pareto", &title, files)?);
            }
        }
    }
    Ok(out)
}

fn save(
    fig: &impl Figure,
    chart_dir: &Path,
    dataset: &str,
    kind: &str,
    title: &str,
    files: &mut Vec<PathBuf>,
) -> Result<ChartFile, ReportError> {
    let stem = format!("{}-{kind}", slug(dataset));
    files.extend(fig.save(chart_dir, &stem)?);
    Ok(ChartFile {
        dataset: dataset.to_string(),
        kind: kind.to_string(),
        title: title.to_string(),
        png: format!("charts/{stem}.png"),
        svg: format!("charts/{stem}.svg"),
    })
}
