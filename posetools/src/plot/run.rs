//! The per-run plots written by the analysis hand-off.
//!
//! Input: the full ground truth, the *registered* estimate (already mapped onto the
//! ground truth's frame by the registration) and the ground truth *matched* to it
//! one-to-one (`matched_gt.pose(i)` is the reference of `estimate.pose(i)`, as the
//! association of [`crate::sync`] produces). From these we draw:
//!
//! - `position_error.{png,svg}`: e_i = p_est,i − p_gt,i per axis (x, y, z) and its
//!   norm ‖e_i‖ (the APE translation error) over time since the first ground-truth
//!   stamp;
//! - `orientation_error.{png,svg}`: the angle of q_gt,i⁻¹ · q_est,i in degrees
//!   (the APE rotation error, as evo's `ape -r angle_deg`);
//! - `trajectory.{png,svg}`: top view (x–y) and side view (x–z) with equal axis
//!   scales, the full ground truth (grey), the matched ground truth (green), the
//!   registered estimate (blue), start ▷ and stop □ markers of the estimate and of
//!   the ground truth.
//!
//! Tracking gaps (estimate stamps that jump, see [`super::split_at_gaps`]) break
//! every line of the estimate and of the matched ground truth, so a loss is
//! visible instead of being bridged by a straight chord.

use std::ops::Range;
use std::path::{Path, PathBuf};

use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;

use super::{color, padded_range, split_at_gaps, Figure, PlotError, Result, GAP_FACTOR};
use crate::track::Track;

/// What the per-run plots are drawn from (see the module documentation).
#[derive(Debug, Clone, Copy)]
pub struct RunPlotInput<'a> {
    /// The full ground truth.
    pub groundtruth: &'a Track,
    /// The estimate after registration onto the ground truth.
    pub estimate: &'a Track,
    /// The ground truth matched one-to-one to `estimate` (same length, same order).
    pub matched_groundtruth: &'a Track,
    /// A title prefix, e.g. "orbslam3 · fr1_xyz · trial 0".
    pub title: &'a str,
}

/// Write the three per-run plots (PNG + SVG each) into `dir` and return the six
/// paths: `position_error`, `orientation_error`, `trajectory`.
///
/// Fails with [`PlotError::Empty`] when the estimate is empty or the matched
/// ground truth does not have the estimate's length (callers decide whether an
/// unplottable run is an analysis failure).
pub fn write_run_plots(dir: &Path, input: &RunPlotInput<'_>) -> Result<Vec<PathBuf>> {
    let est = input.estimate;
    let gt = input.matched_groundtruth;
    if est.is_empty() {
        return Err(PlotError::Empty("the estimate has no pose".into()));
    }
    if est.len() != gt.len() {
        return Err(PlotError::Empty(format!(
            "the matched ground truth has {} poses for {} estimated poses",
            gt.len(),
            est.len()
        )));
    }
    let t0 = input
        .groundtruth
        .stamps
        .first()
        .copied()
        .unwrap_or(est.stamps[0]);
    let time: Vec<f64> = est.stamps.iter().map(|t| t - t0).collect();
    let runs = split_at_gaps(&est.stamps, GAP_FACTOR);

    let err: Vec<_> = (0..est.len())
        .map(|i| est.positions[i] - gt.positions[i])
        .collect();
    let position = SeriesFigure {
        title: format!("{} — position error", input.title),
        y_label: "error [m]".into(),
        time: time.clone(),
        runs: runs.clone(),
        series: vec![
            ("x".into(), err.iter().map(|e| e.x).collect()),
            ("y".into(), err.iter().map(|e| e.y).collect()),
            ("z".into(), err.iter().map(|e| e.z).collect()),
            ("‖e‖".into(), err.iter().map(|e| e.norm()).collect()),
        ],
    };
    let angles: Vec<f64> = (0..est.len())
        .map(|i| {
            gt.orientations[i]
                .angle_to(&est.orientations[i])
                .to_degrees()
        })
        .collect();
    let orientation = SeriesFigure {
        title: format!("{} — orientation error", input.title),
        y_label: "error [°]".into(),
        time,
        runs: runs.clone(),
        series: vec![("angle".into(), angles)],
    };
    let trajectory = TrajectoryFigure {
        title: input.title.to_string(),
        groundtruth: input.groundtruth,
        estimate: est,
        matched: gt,
        runs,
    };
    let mut out = position.save(dir, "position_error")?;
    out.extend(orientation.save(dir, "orientation_error")?);
    out.extend(trajectory.save(dir, "trajectory")?);
    Ok(out)
}

/// Error map for plotters results, naming the figure.
pub(crate) fn de<E: std::fmt::Display>(what: &str) -> impl Fn(E) -> PlotError + '_ {
    move |e| PlotError::draw(what, e)
}

/// Several series over a common time axis, each broken at the same gaps.
pub struct SeriesFigure {
    pub title: String,
    pub y_label: String,
    /// Seconds (the x axis).
    pub time: Vec<f64>,
    /// Index runs without gaps (lines are drawn per run).
    pub runs: Vec<Range<usize>>,
    /// (legend name, one value per time).
    pub series: Vec<(String, Vec<f64>)>,
}

impl Figure for SeriesFigure {
    fn size(&self) -> (u32, u32) {
        (1000, 450)
    }

    fn name(&self) -> &str {
        &self.title
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()> {
        let name = self.name();
        let (x0, x1) = padded_range(self.time.iter().copied(), 1e-3);
        let (y0, y1) = padded_range(
            self.series.iter().flat_map(|(_, v)| v.iter().copied()),
            1e-6,
        );
        let mut chart = xy_chart(
            root,
            (&self.title, 22),
            (x0..x1, y0..y1),
            ("time [s]", &self.y_label),
            name,
        )?;
        for (k, (label, values)) in self.series.iter().enumerate() {
            let style = color(k).stroke_width(2);
            for (j, run) in self.runs.iter().enumerate() {
                let pts = run.clone().map(|i| (self.time[i], values[i]));
                let drawn = if run.len() == 1 {
                    // A single isolated pose: a dot, a line would be invisible.
                    chart
                        .draw_series(pts.map(|p| Circle::new(p, 2, style.filled())))
                        .map_err(de(name))?
                } else {
                    chart
                        .draw_series(LineSeries::new(pts, style))
                        .map_err(de(name))?
                };
                if j == 0 {
                    drawn
                        .label(label.as_str())
                        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
                }
            }
        }
        // One series needs no legend (the y label names it), and a legend
        // box would hide the line where it ends high.
        if self.series.len() > 1 {
            chart
                .configure_series_labels()
                .label_font(("sans-serif", 15))
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .position(SeriesLabelPosition::UpperRight)
                .draw()
                .map_err(de(name))?;
        }
        Ok(())
    }
}

/// Top (x–y) and side (x–z) views of a run.
struct TrajectoryFigure<'a> {
    title: String,
    groundtruth: &'a Track,
    estimate: &'a Track,
    matched: &'a Track,
    runs: Vec<Range<usize>>,
}

const GT_GREY: RGBColor = RGBColor(150, 150, 150);
const MATCHED_GREEN: RGBColor = RGBColor(44, 160, 44);
const EST_BLUE: RGBColor = RGBColor(31, 119, 180);

/// Which two coordinates a view shows.
#[derive(Clone, Copy)]
pub(crate) enum View {
    Top,
    Side,
}

impl View {
    pub(crate) fn project(self, p: &nalgebra::Vector3<f64>) -> (f64, f64) {
        match self {
            View::Top => (p.x, p.y),
            View::Side => (p.x, p.z),
        }
    }

    pub(crate) fn labels(self) -> (&'static str, &'static str, &'static str) {
        match self {
            View::Top => ("top view (x–y)", "x [m]", "y [m]"),
            View::Side => ("side view (x–z)", "x [m]", "z [m]"),
        }
    }
}

/// Ranges with equal metres per pixel on both axes for a plot area of `w × h`
/// pixels, so a circle stays a circle (trajectories are otherwise misleading).
pub(crate) fn equal_aspect(
    points: impl Iterator<Item = (f64, f64)> + Clone,
    w: f64,
    h: f64,
) -> ((f64, f64), (f64, f64)) {
    let (x0, x1) = padded_range(points.clone().map(|p| p.0), 1e-3);
    let (y0, y1) = padded_range(points.map(|p| p.1), 1e-3);
    let per_px = ((x1 - x0) / w).max((y1 - y0) / h);
    let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
    let (hw, hh) = (0.5 * per_px * w, 0.5 * per_px * h);
    ((cx - hw, cx + hw), (cy - hh, cy + hh))
}

/// Metres-per-pixel-equal chart of one view on `panel`: caption, axis names and
/// mesh; the ranges cover `points` (see [`equal_aspect`]). The plot area is the
/// panel less the label areas (70 px left, 40 px below), the margins (2 × 12 px)
/// and the caption (30 px).
pub(crate) fn view_chart<'a, DB: DrawingBackend>(
    panel: &'a DrawingArea<DB, Shift>,
    view: View,
    points: impl Iterator<Item = (f64, f64)> + Clone,
    name: &str,
) -> Result<ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>> {
    let (caption, xd, yd) = view.labels();
    let (pw, ph) = panel.dim_in_pixel();
    let (aw, ah) = (pw as f64 - 70.0 - 24.0, ph as f64 - 40.0 - 24.0 - 30.0);
    let ((x0, x1), (y0, y1)) = equal_aspect(points, aw.max(10.0), ah.max(10.0));
    xy_chart(panel, (caption, 18), (x0..x1, y0..y1), (xd, yd), name)
}

/// The chart every per-run figure uses: caption (text, size), 12 px margin,
/// 40 px / 70 px label areas, the mesh with axis names (x, y).
fn xy_chart<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    caption: (&str, u32),
    (xr, yr): (Range<f64>, Range<f64>),
    (xd, yd): (&str, &str),
    name: &str,
) -> Result<ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>> {
    let mut chart = ChartBuilder::on(area)
        .caption(caption.0, ("sans-serif", caption.1))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(xr, yr)
        .map_err(de(name))?;
    chart
        .configure_mesh()
        .label_style(("sans-serif", 15))
        .axis_desc_style(("sans-serif", 16))
        .x_desc(xd)
        .y_desc(yd)
        .draw()
        .map_err(de(name))?;
    Ok(chart)
}

/// The legend box of a view chart (upper left, translucent white).
pub(crate) fn draw_legend<'a, DB: DrawingBackend + 'a>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    name: &str,
) -> Result<()> {
    chart
        .configure_series_labels()
        .label_font(("sans-serif", 15))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .position(SeriesLabelPosition::UpperLeft)
        .draw()
        .map_err(de(name))
}

/// The legend glyph of a line series: a 20 px stroke.
pub(crate) fn line_glyph(c: RGBColor) -> impl Fn((i32, i32)) -> PathElement<(i32, i32)> {
    move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2))
}

/// Start ▷ (a right-pointing triangle) at data point `$p`, sized in pixels.
macro_rules! start_marker {
    ($p:expr, $c:expr) => {
        EmptyElement::at($p) + Polygon::new(vec![(-6, -7), (-6, 7), (8, 0)], $c.filled())
    };
}
pub(crate) use start_marker;

/// Stop □ (a hollow square) at data point `$p`, sized in pixels.
macro_rules! stop_marker {
    ($p:expr, $c:expr) => {
        EmptyElement::at($p) + Rectangle::new([(-6, -6), (6, 6)], $c.stroke_width(2))
    };
}
pub(crate) use stop_marker;

impl Figure for TrajectoryFigure<'_> {
    fn size(&self) -> (u32, u32) {
        (1300, 620)
    }

    fn name(&self) -> &str {
        &self.title
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()> {
        let name = self.name();
        let root = root
            .titled(&format!("{} — trajectory", self.title), ("sans-serif", 22))
            .map_err(de(name))?;
        let panels = root.split_evenly((1, 2));
        for (panel, view) in panels.iter().zip([View::Top, View::Side]) {
            let all = self
                .groundtruth
                .positions
                .iter()
                .chain(self.estimate.positions.iter())
                .map(|p| view.project(p));
            let mut chart = view_chart(panel, view, all, name)?;

            let gt_pts: Vec<_> = self
                .groundtruth
                .positions
                .iter()
                .map(|p| view.project(p))
                .collect();
            chart
                .draw_series(LineSeries::new(
                    gt_pts.iter().copied(),
                    GT_GREY.stroke_width(2),
                ))
                .map_err(de(name))?
                .label("ground truth")
                .legend(line_glyph(GT_GREY));
            for (track, c, label) in [
                (self.matched, MATCHED_GREEN, "matched ground truth"),
                (self.estimate, EST_BLUE, "registered estimate"),
            ] {
                for (j, run) in self.runs.iter().enumerate() {
                    let pts = run.clone().map(|i| view.project(&track.positions[i]));
                    let drawn = chart
                        .draw_series(LineSeries::new(pts, c.stroke_width(2)))
                        .map_err(de(name))?;
                    if j == 0 {
                        drawn.label(label).legend(line_glyph(c));
                    }
                }
            }
            // Markers: ▷ at the first pose, □ at the last, for estimate and ground truth.
            let est_first = view.project(&self.estimate.positions[0]);
            let est_last = view.project(&self.estimate.positions[self.estimate.len() - 1]);
            chart
                .draw_series(std::iter::once(start_marker!(est_first, EST_BLUE)))
                .map_err(de(name))?
                .label("start ▷")
                .legend(|(x, y)| {
                    Polygon::new(
                        vec![(x + 4, y - 6), (x + 4, y + 6), (x + 16, y)],
                        BLACK.filled(),
                    )
                });
            chart
                .draw_series(std::iter::once(stop_marker!(est_last, EST_BLUE)))
                .map_err(de(name))?
                .label("stop □")
                .legend(|(x, y)| {
                    Rectangle::new([(x + 4, y - 6), (x + 16, y + 6)], BLACK.stroke_width(2))
                });
            if let (Some(f), Some(l)) = (gt_pts.first(), gt_pts.last()) {
                chart
                    .draw_series(std::iter::once(start_marker!(*f, GT_GREY)))
                    .map_err(de(name))?;
                chart
                    .draw_series(std::iter::once(stop_marker!(*l, GT_GREY)))
                    .map_err(de(name))?;
            }
            draw_legend(&mut chart, name)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{UnitQuaternion, Vector3};

    /// A circle of radius 1 m at 30 Hz; the estimate is offset by (0.01, −0.02, 0.03)
    /// and rotated 2° about z, and misses frames 40..60 (a tracking gap).
    fn fixture() -> (Track, Track, Track) {
        let mut gt = Track::new();
        for i in 0..120 {
            let a = i as f64 * 0.05;
            gt.push(
                i as f64 / 30.0,
                Vector3::new(a.cos(), a.sin(), 0.1 * a),
                UnitQuaternion::from_euler_angles(0.0, 0.0, a),
            );
        }
        let keep: Vec<usize> = (0..120).filter(|i| !(40..60).contains(i)).collect();
        let matched = gt.select(&keep);
        let mut est = matched.clone();
        let dq = UnitQuaternion::from_euler_angles(0.0, 0.0, 2f64.to_radians());
        for (p, q) in est.positions.iter_mut().zip(est.orientations.iter_mut()) {
            *p += Vector3::new(0.01, -0.02, 0.03);
            *q *= dq;
        }
        (gt, est, matched)
    }

    #[test]
    fn run_plots_write_six_valid_files() {
        let (gt, est, matched) = fixture();
        let dir = tempfile::tempdir().expect("tempdir");
        let input = RunPlotInput {
            groundtruth: &gt,
            estimate: &est,
            matched_groundtruth: &matched,
            title: "test · circle",
        };
        let paths = write_run_plots(dir.path(), &input).expect("plots");
        assert_eq!(paths.len(), 6);
        for p in &paths {
            let bytes = std::fs::read(p).expect("read");
            if p.extension().is_some_and(|e| e == "png") {
                assert_eq!(&bytes[1..4], b"PNG", "{}", p.display());
                let dec = png::Decoder::new(std::io::Cursor::new(&bytes));
                let mut reader = dec.read_info().expect("png header");
                let mut buf = vec![0; reader.output_buffer_size()];
                let info = reader.next_frame(&mut buf).expect("png frame");
                // Not a blank canvas: a real plot has many non-white pixels.
                let ink = buf[..info.buffer_size()]
                    .chunks(3)
                    .filter(|px| px.iter().any(|&c| c < 200))
                    .count();
                assert!(ink > 2000, "{}: only {ink} dark pixels", p.display());
            } else {
                let svg = String::from_utf8(bytes).expect("utf8 svg");
                assert!(svg.starts_with("<svg"), "{}", p.display());
                assert!(svg.contains("</svg>"));
            }
        }
        let traj = std::fs::read_to_string(dir.path().join("trajectory.svg")).expect("svg");
        assert!(traj.contains("start ▷") && traj.contains("stop □"));
        assert!(traj.contains("matched ground truth") && traj.contains("registered estimate"));
        // The gap splits the estimate into two polylines per view (2 views × 2
        // tracks × 2 runs) plus one full-GT polyline per view; legends add paths.
        let polylines = traj.matches("<polyline").count();
        assert!(polylines >= 10, "{polylines} polylines");
        let pos = std::fs::read_to_string(dir.path().join("position_error.svg")).expect("svg");
        assert!(pos.contains("time [s]") && pos.contains("‖e‖"));
    }

    #[test]
    fn mismatched_or_empty_input_is_an_error_not_a_panic() {
        let (gt, est, matched) = fixture();
        let dir = tempfile::tempdir().expect("tempdir");
        let short = matched.select(&[0, 1]);
        let bad = RunPlotInput {
            groundtruth: &gt,
            estimate: &est,
            matched_groundtruth: &short,
            title: "bad",
        };
        assert!(matches!(
            write_run_plots(dir.path(), &bad),
            Err(PlotError::Empty(_))
        ));
        let empty = Track::new();
        let bad = RunPlotInput {
            groundtruth: &gt,
            estimate: &empty,
            matched_groundtruth: &empty,
            title: "empty",
        };
        assert!(write_run_plots(dir.path(), &bad).is_err());
    }

    #[test]
    fn equal_aspect_gives_equal_scale() {
        let pts = [(0.0, 0.0), (4.0, 1.0)];
        let ((x0, x1), (y0, y1)) = equal_aspect(pts.iter().copied(), 400.0, 200.0);
        let sx = (x1 - x0) / 400.0;
        let sy = (y1 - y0) / 200.0;
        assert!((sx - sy).abs() < 1e-12);
        assert!(x0 <= 0.0 && x1 >= 4.0 && y0 <= 0.0 && y1 >= 1.0);
    }
}
