//! A labelled scatter chart on linear or logarithmic axes, with an optional
//! front of highlighted points joined by a step line (a Pareto front: the
//! points no other point beats on both axes, minimising both).
//!
//! Axis ticks are chosen here rather than by plotters: its logarithmic axis
//! puts ticks at powers of ten only, so a range inside one decade (frame
//! latencies of 20–40 ms) would have none. A logarithmic axis is drawn as a
//! linear axis over log10 of the values with ticks at 1·10^k, else 1-2-5·10^k,
//! else 1…9·10^k, else evenly spaced round values — whichever first gives at
//! least three ticks in the range.

use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::run::de;
use super::{Figure, PlotError, Result};

/// One point of a [`ScatterFigure`].
#[derive(Debug, Clone, PartialEq)]
pub struct ScatterPoint {
    pub x: f64,
    pub y: f64,
    /// Drawn beside the point.
    pub label: String,
    /// On the front: drawn filled, in the front's colour, and joined by the step line.
    pub on_front: bool,
}

/// A labelled scatter chart (see the module documentation).
#[derive(Debug, Clone)]
pub struct ScatterFigure {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub log_x: bool,
    pub log_y: bool,
    pub points: Vec<ScatterPoint>,
    /// Lines of text under the plot (what the front is, what is not drawn).
    pub notes: Vec<String>,
}

/// The front's colour (Tableau red) and the other points' (Tableau blue).
const FRONT: RGBColor = RGBColor(214, 39, 40);
const OTHER: RGBColor = RGBColor(31, 119, 180);
const NOTE_LINE: u32 = 22;

impl ScatterFigure {
    /// A chart of `points`; points with a non-finite coordinate, or one ≤ 0 on
    /// a logarithmic axis, cannot be placed and are an error (the caller lists
    /// such entries in a note instead).
    pub fn new(
        title: &str,
        (x_label, log_x): (&str, bool),
        (y_label, log_y): (&str, bool),
        points: Vec<ScatterPoint>,
        notes: Vec<String>,
    ) -> Result<Self> {
        if points.is_empty() {
            return Err(PlotError::Empty(format!("{title}: no point")));
        }
        let placeable = |v: f64, log: bool| v.is_finite() && (!log || v > 0.0);
        if let Some(p) = points
            .iter()
            .find(|p| !placeable(p.x, log_x) || !placeable(p.y, log_y))
        {
            return Err(PlotError::Empty(format!(
                "{title}: point {:?} at ({}, {}) cannot be placed on the axes",
                p.label, p.x, p.y
            )));
        }
        Ok(ScatterFigure {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            log_x,
            log_y,
            points,
            notes,
        })
    }

    /// The front's step line, in data coordinates: the front points by
    /// increasing x, each joined to the next by a horizontal then a vertical
    /// segment (the border of the region the front dominates).
    pub fn front_path(&self) -> Vec<(f64, f64)> {
        let mut front: Vec<(f64, f64)> = self
            .points
            .iter()
            .filter(|p| p.on_front)
            .map(|p| (p.x, p.y))
            .collect();
        front.sort_by(|a, b| a.0.total_cmp(&b.0).then(b.1.total_cmp(&a.1)));
        let mut path = Vec::with_capacity(2 * front.len());
        for (i, &p) in front.iter().enumerate() {
            if i > 0 {
                path.push((p.0, path.last().map_or(p.1, |q: &(f64, f64)| q.1)));
            }
            path.push(p);
        }
        path
    }
}

/// A linear f64 axis with the given ticks (plotters' own `WithKeyPoints`
/// over f64 has no label formatter to start from).
struct Ticked {
    range: RangedCoordf64,
    ticks: Vec<f64>,
}

impl Ticked {
    fn new(range: std::ops::Range<f64>, ticks: Vec<f64>) -> Self {
        Ticked {
            range: range.into(),
            ticks,
        }
    }
}

impl Ranged for Ticked {
    type FormatOption = plotters::coord::ranged1d::DefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        self.range.map(value, limit)
    }

    fn key_points<H: plotters::coord::ranged1d::KeyPointHint>(&self, hint: H) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            Vec::new()
        } else {
            self.ticks.clone()
        }
    }

    fn range(&self) -> std::ops::Range<f64> {
        self.range.range()
    }
}

/// Plot coordinate of a value (log10 on a logarithmic axis).
fn to_axis(v: f64, log: bool) -> f64 {
    if log {
        v.log10()
    } else {
        v
    }
}

fn from_axis(v: f64, log: bool) -> f64 {
    if log {
        10f64.powf(v)
    } else {
        v
    }
}

/// The axis range (in plot coordinates) of values: padded by 8 % of the
/// span on each side and by `right_room` more on the right; a linear axis of
/// non-negative values starts at 0.
fn axis_range(values: impl Iterator<Item = f64>, log: bool, right_room: f64) -> (f64, f64) {
    let v: Vec<f64> = values.map(|x| to_axis(x, log)).collect();
    let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let span = hi - lo;
    let span = if span > 1e-12 {
        span
    } else if log {
        0.2
    } else {
        (hi.abs() * 0.2).max(1e-9)
    };
    let mut lo = lo - 0.08 * span;
    let hi = hi + (0.08 + right_room) * span;
    if !log && lo < 0.0 && v.iter().all(|&x| x >= 0.0) {
        lo = 0.0;
    }
    (lo, hi)
}

/// Round tick values between `lo` and `hi` (values, not plot coordinates):
/// 1, 2 or 5 · 10^k steps, about five of them.
pub fn linear_ticks(lo: f64, hi: f64) -> Vec<f64> {
    let span = hi - lo;
    if !span.is_finite() || span <= 0.0 {
        return vec![lo];
    }
    let raw = span / 5.0;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * mag);
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    (first..=last).map(|k| k as f64 * step).collect()
}

/// Tick values of a logarithmic axis over plot coordinates `lo..hi` (log10),
/// returned as plot coordinates (see the module documentation).
pub fn log_ticks(lo: f64, hi: f64) -> Vec<f64> {
    let (k0, k1) = (lo.floor() as i32 - 1, hi.ceil() as i32 + 1);
    let all: &[f64] = &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0];
    for mults in [&[1.0][..], &[1.0, 2.0, 5.0], all] {
        let ticks: Vec<f64> = (k0..=k1)
            .flat_map(|k| mults.iter().map(move |m| (m * 10f64.powi(k)).log10()))
            .filter(|t| (lo..=hi).contains(t))
            .collect();
        if ticks.len() >= 3 {
            return ticks;
        }
    }
    linear_ticks(10f64.powf(lo), 10f64.powf(hi))
        .into_iter()
        .filter(|v| *v > 0.0)
        .map(f64::log10)
        .collect()
}

/// A tick label: up to three significant digits, no trailing zeros.
pub fn tick_text(v: f64) -> String {
    let a = v.abs();
    if a < 1e-12 {
        return "0".into();
    }
    if !(1e-3..1e6).contains(&a) {
        return format!("{v:.0e}");
    }
    let decimals = (2 - a.log10().floor() as i32).max(0) as usize;
    let s = format!("{v:.decimals$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

impl Figure for ScatterFigure {
    fn size(&self) -> (u32, u32) {
        (1000, 600 + NOTE_LINE * self.notes.len() as u32)
    }

    fn name(&self) -> &str {
        &self.title
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()> {
        let name = self.name();
        let (lx, ly) = (self.log_x, self.log_y);
        // Room on the right of the right-most point for its label.
        let (x0, x1) = axis_range(self.points.iter().map(|p| p.x), lx, 0.12);
        let (y0, y1) = axis_range(self.points.iter().map(|p| p.y), ly, 0.0);
        let ticks = |lo: f64, hi: f64, log: bool| {
            if log {
                log_ticks(lo, hi)
            } else {
                linear_ticks(lo, hi)
            }
        };
        let notes_h = NOTE_LINE * self.notes.len() as u32;
        let mut chart = ChartBuilder::on(root)
            .caption(&self.title, ("sans-serif", 22))
            .margin(14)
            .margin_bottom(14 + notes_h)
            .x_label_area_size(50)
            .y_label_area_size(80)
            .build_cartesian_2d(
                Ticked::new(x0..x1, ticks(x0, x1, lx)),
                Ticked::new(y0..y1, ticks(y0, y1, ly)),
            )
            .map_err(de(name))?;
        let fx = move |v: &f64| tick_text(from_axis(*v, lx));
        let fy = move |v: &f64| tick_text(from_axis(*v, ly));
        let scale = |log: bool| if log { " (log scale)" } else { "" };
        let (xd, yd) = (
            format!("{}{}", self.x_label, scale(lx)),
            format!("{}{}", self.y_label, scale(ly)),
        );
        chart
            .configure_mesh()
            .label_style(("sans-serif", 15))
            .axis_desc_style(("sans-serif", 16))
            .x_label_formatter(&fx)
            .y_label_formatter(&fy)
            .x_desc(xd)
            .y_desc(yd)
            .draw()
            .map_err(de(name))?;
        let path: Vec<(f64, f64)> = self
            .front_path()
            .into_iter()
            .map(|(x, y)| (to_axis(x, lx), to_axis(y, ly)))
            .collect();
        if path.len() > 1 {
            chart
                .draw_series(LineSeries::new(path, FRONT.stroke_width(2)))
                .map_err(de(name))?;
        }
        // Labels right of their point, or left of it in the right quarter of
        // the plot (they would run off the edge).
        let right_quarter = x0 + 0.75 * (x1 - x0);
        for p in &self.points {
            let at = (to_axis(p.x, lx), to_axis(p.y, ly));
            let (marker, colour) = if p.on_front {
                (FRONT.filled(), FRONT)
            } else {
                (OTHER.stroke_width(2), OTHER)
            };
            let left = at.0 > right_quarter;
            let font = ("sans-serif", 15).into_font().color(&colour);
            let style = font.pos(Pos::new(
                if left { HPos::Right } else { HPos::Left },
                VPos::Bottom,
            ));
            let dx = if left { -8 } else { 8 };
            let el = EmptyElement::at(at)
                + Circle::new((0, 0), 5, marker)
                + Text::new(p.label.clone(), (dx, -4), style);
            chart.draw_series(std::iter::once(el)).map_err(de(name))?;
        }
        let (_, h) = self.size();
        for (i, note) in self.notes.iter().enumerate() {
            let y = (h - 10 - notes_h + NOTE_LINE * i as u32) as i32;
            root.draw(&Text::new(note.as_str(), (24, y), ("sans-serif", 15)))
                .map_err(de(name))?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pt(x: f64, y: f64, label: &str, on_front: bool) -> ScatterPoint {
        ScatterPoint {
            x,
            y,
            label: label.into(),
            on_front,
        }
    }

    #[test]
    fn log_ticks_exist_inside_one_decade() {
        // 19–41 ms: no power of ten inside and 1-2-5 gives 20 ms only, so
        // 1…9 steps: 20, 30, 40 ms.
        let t: Vec<f64> = log_ticks(0.019f64.log10(), 0.041f64.log10())
            .into_iter()
            .map(|t| 10f64.powf(t))
            .collect();
        assert_eq!(t.len(), 3, "{t:?}");
        for (got, want) in t.iter().zip([0.02, 0.03, 0.04]) {
            assert!((got - want).abs() < 1e-12, "{t:?}");
        }
        // Three decades: powers of ten only.
        let t = log_ticks(-3.0, 0.0);
        assert_eq!(t, vec![-3.0, -2.0, -1.0, 0.0]);
        // A very narrow range: round linear values.
        let t = log_ticks(0.0301f64.log10(), 0.0309f64.log10());
        assert!(t.len() >= 3, "{t:?}");
        assert_eq!(linear_ticks(0.0, 10.0), vec![0.0, 2.0, 4.0, 6.0, 8.0, 10.0]);
    }

    #[test]
    fn tick_labels_have_three_significant_digits() {
        assert_eq!(tick_text(0.02), "0.02");
        assert_eq!(tick_text(30.000000000000004), "30");
        assert_eq!(tick_text(123.456), "123");
        assert_eq!(tick_text(0.0123456), "0.0123");
        assert_eq!(tick_text(0.0), "0");
        assert_eq!(tick_text(1e-5), "1e-5");
    }

    #[test]
    fn the_front_is_a_step_line_through_its_points() {
        let f = ScatterFigure::new(
            "t",
            ("x", true),
            ("y", true),
            vec![
                pt(3.0, 1.0, "c", true),
                pt(1.0, 4.0, "a", true),
                pt(2.0, 2.0, "b", true),
                pt(3.0, 3.0, "d", false),
            ],
            vec!["note".into()],
        )
        .expect("figure");
        assert_eq!(
            f.front_path(),
            vec![(1.0, 4.0), (2.0, 4.0), (2.0, 2.0), (3.0, 2.0), (3.0, 1.0)]
        );
        let svg = f.render_svg().expect("svg");
        for s in ["a", "b", "c", "d", "note"] {
            assert!(svg.contains(&format!(">\n{s}\n</text>")), "{s} missing");
        }
        assert!(svg.contains("x (log scale)") && svg.contains("y (log scale)"));
        assert_eq!(&f.render_png().expect("png")[1..4], b"PNG");
    }

    #[test]
    fn points_that_cannot_be_placed_are_refused() {
        let bad = |x: f64, log: bool| {
            ScatterFigure::new(
                "t",
                ("x", log),
                ("y", false),
                vec![pt(x, 1.0, "p", false)],
                vec![],
            )
            .is_err()
        };
        assert!(bad(0.0, true) && bad(-1.0, true) && bad(f64::NAN, false));
        assert!(!bad(0.0, false));
        assert!(ScatterFigure::new("t", ("x", false), ("y", false), vec![], vec![]).is_err());
    }
}
