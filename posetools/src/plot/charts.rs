//! Charts across runs: box plots and bar charts over categories.
//!
//! Both charts share one layout: *groups* along the x axis (e.g. sequences) and,
//! within every group, one box or bar per *series* (e.g. algorithm), coloured by
//! series with one legend entry each. Missing values (a series that has no value in
//! a group, e.g. every trial failed) leave an empty slot marked "×" so the absence
//! is visible rather than silently closing the gap.
//!
//! Box plots use Tukey's convention (as matplotlib): the box spans the first to
//! the third quartile (linear interpolation between order statistics, numpy's
//! default "type 7"), the line is the median, whiskers reach the most extreme
//! value within 1.5 × IQR of the box, values beyond are drawn as points.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::run::de;
use super::{color, Figure, PlotError, Result};

/// Quantile `q ∈ [0, 1]` of sorted values by linear interpolation (numpy type 7).
pub fn quantile_sorted(sorted: &[f64], q: f64) -> Option<f64> {
    if sorted.is_empty() {
        return None;
    }
    let h = (sorted.len() - 1) as f64 * q.clamp(0.0, 1.0);
    let lo = h.floor() as usize;
    let hi = h.ceil() as usize;
    Some(sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo]))
}

/// The five numbers of a Tukey box and the outliers beyond its whiskers.
#[derive(Debug, Clone, PartialEq)]
pub struct BoxStats {
    pub q1: f64,
    pub median: f64,
    pub q3: f64,
    pub whisker_low: f64,
    pub whisker_high: f64,
    pub outliers: Vec<f64>,
}

impl BoxStats {
    /// Box statistics of the finite values (None when there is none).
    pub fn of(values: &[f64]) -> Option<BoxStats> {
        let mut v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
        v.sort_by(|a, b| a.total_cmp(b));
        let q1 = quantile_sorted(&v, 0.25)?;
        let median = quantile_sorted(&v, 0.5)?;
        let q3 = quantile_sorted(&v, 0.75)?;
        let iqr = q3 - q1;
        let (lo_fence, hi_fence) = (q1 - 1.5 * iqr, q3 + 1.5 * iqr);
        let inside: Vec<f64> = v
            .iter()
            .copied()
            .filter(|x| (lo_fence..=hi_fence).contains(x))
            .collect();
        Some(BoxStats {
            q1,
            median,
            q3,
            whisker_low: inside.first().copied().unwrap_or(q1),
            whisker_high: inside.last().copied().unwrap_or(q3),
            outliers: v
                .into_iter()
                .filter(|x| !(lo_fence..=hi_fence).contains(x))
                .collect(),
        })
    }
}

/// What a category chart shows in one slot.
#[derive(Debug, Clone)]
enum Slot {
    Box(BoxStats),
    /// value, optional (min, max) whisker.
    Bar(f64, Option<(f64, f64)>),
    Missing,
}

/// One bar: its height and an optional (min, max) whisker; None: missing.
pub type BarValue = Option<(f64, Option<(f64, f64)>)>;

/// Legend layout right of the plot: gap to the plot, colour swatch + gap, the
/// longest label (measured with the embedded font), right padding.
const LEGEND_GAP: u32 = 16;
const LEGEND_SWATCH: u32 = 20;
const LEGEND_PAD: u32 = 14;
/// The legend's font size and line height (pixels).
const LEGEND_FONT: f64 = 15.0;
const LEGEND_LINE: u32 = 24;

/// A box plot or bar chart over groups × series (see the module documentation).
pub struct CategoryChart {
    pub title: String,
    pub y_label: String,
    pub groups: Vec<String>,
    pub series: Vec<String>,
    /// `slots[series][group]`.
    slots: Vec<Vec<Slot>>,
    /// Fixed y range (e.g. 0..5 for M3); None: from the data.
    pub y_range: Option<(f64, f64)>,
}

impl CategoryChart {
    /// A box plot: `values[series][group]` are the samples of one box (empty: missing).
    pub fn boxes(
        title: &str,
        y_label: &str,
        groups: Vec<String>,
        series: Vec<String>,
        values: &[Vec<Vec<f64>>],
    ) -> Result<Self> {
        let slots = values
            .iter()
            .map(|per_group| {
                per_group
                    .iter()
                    .map(|v| BoxStats::of(v).map_or(Slot::Missing, Slot::Box))
                    .collect()
            })
            .collect();
        Self::new(title, y_label, groups, series, slots)
    }

    /// A bar chart: `values[series][group]` = (bar height, optional min–max range).
    pub fn bars(
        title: &str,
        y_label: &str,
        groups: Vec<String>,
        series: Vec<String>,
        values: &[Vec<BarValue>],
    ) -> Result<Self> {
        let slots = values
            .iter()
            .map(|per_group| {
                per_group
                    .iter()
                    .map(|v| match v {
                        Some((h, r)) if h.is_finite() => Slot::Bar(*h, *r),
                        _ => Slot::Missing,
                    })
                    .collect()
            })
            .collect();
        Self::new(title, y_label, groups, series, slots)
    }

    fn new(
        title: &str,
        y_label: &str,
        groups: Vec<String>,
        series: Vec<String>,
        slots: Vec<Vec<Slot>>,
    ) -> Result<Self> {
        if groups.is_empty() || series.is_empty() {
            return Err(PlotError::Empty(format!("{title}: no group or no series")));
        }
        if slots.len() != series.len() || slots.iter().any(|s| s.len() != groups.len()) {
            return Err(PlotError::Empty(format!(
                "{title}: values must be {} series × {} groups",
                series.len(),
                groups.len()
            )));
        }
        Ok(CategoryChart {
            title: title.into(),
            y_label: y_label.into(),
            groups,
            series,
            slots,
            y_range: None,
        })
    }

    /// Pixels right of the plot for the legend: as wide as the longest series
    /// name in the legend font, so no name is cut (`orb_slam3_rgbd_docker_…`).
    pub fn legend_width(&self) -> u32 {
        super::ensure_fonts();
        let font = ("sans-serif", LEGEND_FONT).into_font();
        let text = self
            .series
            .iter()
            // Measured with the font; without glyph metrics, 0.62 em per char.
            .map(|l| {
                font.box_size(l)
                    .map(|(w, _)| w)
                    .unwrap_or((l.chars().count() as f64 * 0.62 * LEGEND_FONT) as u32)
            })
            .max()
            .unwrap_or(0);
        LEGEND_GAP + LEGEND_SWATCH + text + LEGEND_PAD
    }

    fn data_range(&self) -> (f64, f64) {
        let mut vals = vec![0.0];
        for s in self.slots.iter().flatten() {
            match s {
                Slot::Box(b) => {
                    vals.extend([b.whisker_low, b.whisker_high]);
                    vals.extend(b.outliers.iter().copied());
                }
                Slot::Bar(h, r) => {
                    vals.push(*h);
                    if let Some((lo, hi)) = r {
                        vals.extend([*lo, *hi]);
                    }
                }
                Slot::Missing => {}
            }
        }
        let lo = vals.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = vals.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let span = (hi - lo).max(1e-9);
        (lo.min(0.0), hi + 0.08 * span)
    }
}

impl Figure for CategoryChart {
    fn size(&self) -> (u32, u32) {
        // The plot's own width from the slots, plus the legend's (never squeezed).
        let plot = (300 + 60 * (self.groups.len() * self.series.len()) as u32).clamp(530, 2230);
        let legend_h = 80 + LEGEND_LINE * self.series.len() as u32;
        (plot + self.legend_width(), legend_h.max(480))
    }

    fn name(&self) -> &str {
        &self.title
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()> {
        let name = self.name();
        let (y0, y1) = self.y_range.unwrap_or_else(|| self.data_range());
        let ng = self.groups.len() as f64;
        let ns = self.series.len();
        let mut chart = ChartBuilder::on(root)
            .caption(&self.title, ("sans-serif", 22))
            .margin(14)
            // Room on the right for the legend, so it never hides a box or a bar.
            .margin_right(self.legend_width())
            .x_label_area_size(45)
            .y_label_area_size(70)
            .build_cartesian_2d(0.0..ng, y0..y1)
            .map_err(de(name))?;
        chart
            .configure_mesh()
            .label_style(("sans-serif", 15))
            .axis_desc_style(("sans-serif", 16))
            .disable_x_mesh()
            .x_labels(0)
            .x_label_formatter(&|_| String::new())
            .y_desc(&self.y_label)
            .draw()
            .map_err(de(name))?;
        // Slot k of group g spans [g + 0.1 + 0.8·k/ns, g + 0.1 + 0.8·(k+1)/ns].
        let slot_w = 0.8 / ns as f64;
        for (k, per_group) in self.slots.iter().enumerate() {
            let c = color(k);
            for (g, slot) in per_group.iter().enumerate() {
                let left = g as f64 + 0.1 + slot_w * k as f64 + 0.15 * slot_w;
                let right = left + 0.7 * slot_w;
                let mid = 0.5 * (left + right);
                let mut shapes: Vec<DynElement<'static, DB, (f64, f64)>> = Vec::new();
                match slot {
                    Slot::Box(b) => {
                        shapes.push(
                            Rectangle::new([(left, b.q1), (right, b.q3)], c.mix(0.35).filled())
                                .into_dyn(),
                        );
                        shapes.push(
                            Rectangle::new([(left, b.q1), (right, b.q3)], c.stroke_width(2))
                                .into_dyn(),
                        );
                        shapes.push(
                            PathElement::new(
                                vec![(left, b.median), (right, b.median)],
                                BLACK.stroke_width(2),
                            )
                            .into_dyn(),
                        );
                        let cap = 0.25 * (right - left);
                        for (from, to) in [(b.q1, b.whisker_low), (b.q3, b.whisker_high)] {
                            shapes.push(
                                PathElement::new(vec![(mid, from), (mid, to)], c.stroke_width(2))
                                    .into_dyn(),
                            );
                            shapes.push(
                                PathElement::new(
                                    vec![(mid - cap, to), (mid + cap, to)],
                                    c.stroke_width(2),
                                )
                                .into_dyn(),
                            );
                        }
                        for &o in &b.outliers {
                            shapes.push(Circle::new((mid, o), 3, c.stroke_width(1)).into_dyn());
                        }
                    }
                    Slot::Bar(h, r) => {
                        shapes.push(
                            Rectangle::new([(left, 0.0), (right, *h)], c.filled()).into_dyn(),
                        );
                        if let Some((lo, hi)) = r {
                            let cap = 0.2 * (right - left);
                            shapes.push(
                                PathElement::new(
                                    vec![(mid, *lo), (mid, *hi)],
                                    BLACK.stroke_width(1),
                                )
                                .into_dyn(),
                            );
                            for v in [*lo, *hi] {
                                shapes.push(
                                    PathElement::new(
                                        vec![(mid - cap, v), (mid + cap, v)],
                                        BLACK.stroke_width(1),
                                    )
                                    .into_dyn(),
                                );
                            }
                        }
                    }
                    Slot::Missing => {
                        shapes.push(
                            Text::new(
                                "×",
                                (mid, y0 + 0.02 * (y1 - y0)),
                                ("sans-serif", 20).into_font().color(&c),
                            )
                            .into_dyn(),
                        );
                    }
                }
                chart.draw_series(shapes).map_err(de(name))?;
            }
        }
        // The legend right of the plot area (drawn on the root: the plot area clips).
        let (px0, py0) = chart.plotting_area().get_base_pixel();
        let plot_w = chart.plotting_area().dim_in_pixel().0 as i32;
        let lx = px0 + plot_w + LEGEND_GAP as i32;
        for (k, label) in self.series.iter().enumerate() {
            let y = py0 + 10 + (LEGEND_LINE * k as u32) as i32;
            root.draw(&Rectangle::new(
                [(lx, y), (lx + 14, y + 14)],
                color(k).filled(),
            ))
            .map_err(de(name))?;
            root.draw(&Text::new(
                label.as_str(),
                (lx + LEGEND_SWATCH as i32, y),
                ("sans-serif", LEGEND_FONT),
            ))
            .map_err(de(name))?;
        }
        // Group names centred under their groups (plotters' own x labels sit at
        // numeric ticks, not at category centres).
        let style = TextStyle::from(("sans-serif", 16).into_font()).pos(
            plotters::style::text_anchor::Pos::new(
                plotters::style::text_anchor::HPos::Center,
                plotters::style::text_anchor::VPos::Top,
            ),
        );
        for (g, gname) in self.groups.iter().enumerate() {
            let (px, py) = chart.backend_coord(&(g as f64 + 0.5, y0));
            root.draw(&Text::new(gname.as_str(), (px, py + 8), style.clone()))
                .map_err(de(name))?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn box_stats_follow_tukey_and_numpy_quantiles() {
        // numpy.percentile([1,2,3,4,100], [25,50,75]) = [2, 3, 4]; IQR 2, fences -1 and 7.
        let b = BoxStats::of(&[4.0, 1.0, 100.0, 3.0, 2.0]).expect("stats");
        assert_eq!((b.q1, b.median, b.q3), (2.0, 3.0, 4.0));
        assert_eq!((b.whisker_low, b.whisker_high), (1.0, 4.0));
        assert_eq!(b.outliers, vec![100.0]);
        assert_eq!(quantile_sorted(&[1.0, 2.0], 0.5), Some(1.5));
        assert!(BoxStats::of(&[f64::NAN]).is_none());
    }

    #[test]
    fn charts_render_groups_series_and_missing_slots() {
        let groups = vec!["seq_a".to_string(), "seq_b".to_string()];
        let series = vec!["algo1".to_string(), "algo2".to_string()];
        let values = vec![
            vec![vec![0.1, 0.12, 0.11], vec![0.2, 0.25, 0.22]],
            vec![vec![0.05, 0.07, 0.06], vec![]],
        ];
        let bp = CategoryChart::boxes(
            "ATE",
            "ATE rmse [m]",
            groups.clone(),
            series.clone(),
            &values,
        )
        .expect("box plot");
        let svg = bp.render_svg().expect("svg");
        for s in ["seq_a", "seq_b", "algo1", "algo2", "×"] {
            assert!(svg.contains(s), "missing {s}");
        }
        assert_eq!(&bp.render_png().expect("png")[1..4], b"PNG");
        let bars = vec![
            vec![Some((4.1, Some((3.9, 4.3)))), Some((3.0, None))],
            vec![None, Some((2.0, Some((1.0, 2.5))))],
        ];
        let mut bc = CategoryChart::bars("M3", "M3", groups, series, &bars).expect("bars");
        bc.y_range = Some((0.0, 5.0));
        assert!(bc.render_svg().expect("svg").contains("×"));
        assert!(CategoryChart::bars("bad", "", vec!["a".into()], vec!["s".into()], &[]).is_err());
    }

    #[test]
    fn legend_fits_long_names() {
        // The legend grows with the longest name; the right-most pixel column of
        // the PNG stays white (nothing cut at the edge).
        let groups = vec!["fr1_xyz".to_string()];
        let short = vec!["a".to_string(), "b".to_string()];
        let long = vec![
            "a".to_string(),
            "orb_slam3_rgbd_docker_with_a_very_long_variant_name".to_string(),
        ];
        let v = vec![vec![Some((3.0, None))], vec![Some((4.0, None))]];
        let s = CategoryChart::bars("M3", "M3", groups.clone(), short, &v).expect("short");
        let l = CategoryChart::bars("M3", "M3", groups, long, &v).expect("long");
        // Measured directly: the embedded font must be registered first
        // (whichever test of the process runs first).
        crate::plot::ensure_fonts();
        let font = ("sans-serif", LEGEND_FONT).into_font();
        let (text_w, _) = font
            .box_size("orb_slam3_rgbd_docker_with_a_very_long_variant_name")
            .expect("measure");
        assert!(text_w > 300, "{text_w}");
        assert_eq!(
            l.legend_width(),
            LEGEND_GAP + LEGEND_SWATCH + text_w + LEGEND_PAD
        );
        assert!(l.size().0 >= s.size().0 + text_w - 20);
        let png = l.render_png().expect("png");
        let mut reader = png::Decoder::new(std::io::Cursor::new(&png))
            .read_info()
            .expect("decode");
        let mut buf = vec![0; reader.output_buffer_size()];
        let info = reader.next_frame(&mut buf).expect("frame");
        let (w, h) = (info.width as usize, info.height as usize);
        let channels = info.color_type.samples();
        // The legend text's last columns: ink right of the plot, then white margin.
        let ink_in = |x0: usize, x1: usize| {
            (0..h).any(|y| {
                (x0..x1).any(|x| {
                    let p = &buf[y * info.line_size + x * channels..][..3];
                    p.iter().any(|&c| c < 128)
                })
            })
        };
        assert!(!ink_in(w - 6, w), "something is drawn at the right edge");
        assert!(
            ink_in(w - LEGEND_PAD as usize - 40, w - LEGEND_PAD as usize + 2),
            "the end of the long name is drawn"
        );
    }
}
