//! Error-surface plots of the registration study: one heat map per method.
//!
//! x: outlier fraction (one column per grid value, not to scale), y: noise σ,
//! colour: log₁₀ of the cell's mean point error (or mean residual), clipped to
//! [10⁻⁴, 10¹], on a viridis-like scale with a colour bar. The ten methods are
//! laid out 2 × 5 in one figure. Drawn through posetools' [`Figure`] trait, so
//! the PNG and the SVG come from the same code and share its embedded DejaVu
//! font (the `dejavu` crate, registered by `posetools::plot::ensure_fonts`).

use plotters::coord::Shift;
use plotters::prelude::*;
use posetools::plot::{Figure, PlotError, Result};

use super::tables::Quantity;
use super::StudyResult;

/// Lower and upper end of the colour scale (log₁₀).
const LOG_MIN: f64 = -4.0;
const LOG_MAX: f64 = 1.0;

/// Viridis anchors (matplotlib's, at 0, ¼, ½, ¾, 1).
const VIRIDIS: [(u8, u8, u8); 5] = [
    (68, 1, 84),
    (59, 82, 139),
    (33, 145, 140),
    (94, 201, 98),
    (253, 231, 37),
];

/// The colour of `t ∈ [0, 1]` on the viridis-like scale.
pub fn viridis(t: f64) -> RGBColor {
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        1.0
    };
    let x = t * (VIRIDIS.len() - 1) as f64;
    let i = (x.floor() as usize).min(VIRIDIS.len() - 2);
    let f = x - i as f64;
    let lerp = |a: u8, b: u8| (a as f64 + (b as f64 - a as f64) * f).round() as u8;
    let (a, b) = (VIRIDIS[i], VIRIDIS[i + 1]);
    RGBColor(lerp(a.0, b.0), lerp(a.1, b.1), lerp(a.2, b.2))
}

/// The position of a value on the colour scale.
fn scale_pos(v: Option<f64>) -> f64 {
    match v {
        Some(x) if x.is_finite() && x > 0.0 => (x.log10() - LOG_MIN) / (LOG_MAX - LOG_MIN),
        Some(x) if x.is_finite() => 0.0,
        _ => 1.0,
    }
}

/// The heat maps of every method for one quantity.
pub struct ErrorSurfaces<'a> {
    pub result: &'a StudyResult,
    pub quantity: Quantity,
}

impl Figure for ErrorSurfaces<'_> {
    fn size(&self) -> (u32, u32) {
        (1700, 820)
    }

    fn name(&self) -> &str {
        "registration error surfaces"
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()> {
        let err = |e| PlotError::draw(self.name(), e);
        let r = self.result;
        let pcts = &r.config.outlier_percents;
        let sigmas = &r.config.noise_stds;
        if pcts.is_empty() || sigmas.is_empty() || r.config.presets.is_empty() {
            return Err(PlotError::Empty("the study grid is empty".into()));
        }
        let title = format!(
            "{} — log10 colour scale [1e{LOG_MIN}, 1e{LOG_MAX}] ({}×{} trials per cell)",
            self.quantity.label(),
            r.config.tracks,
            r.config.transforms
        );
        let root = root.titled(&title, ("sans-serif", 22)).map_err(err)?;
        let (main, bar) = root.split_horizontally(1580);
        let cols = 5;
        let rows = r.config.presets.len().div_ceil(cols);
        let panels = main.split_evenly((rows, cols));
        for (panel, preset) in panels.iter().zip(&r.config.presets) {
            let mut chart = ChartBuilder::on(panel)
                .caption(preset.thesis_name(), ("sans-serif", 18))
                .margin(6)
                .x_label_area_size(34)
                .y_label_area_size(44)
                .build_cartesian_2d(
                    -0.5f64..pcts.len() as f64 - 0.5,
                    -0.5f64..sigmas.len() as f64 - 0.5,
                )
                .map_err(err)?;
            chart
                .configure_mesh()
                .disable_mesh()
                .x_labels(pcts.len())
                .y_labels(sigmas.len())
                .x_label_formatter(&|v| label_at(pcts, *v, |p| format!("{p}")))
                .y_label_formatter(&|v| label_at(sigmas, *v, |s| format!("{}", s * 10.0)))
                .x_desc("outliers %")
                .y_desc("σ dm")
                .label_style(("sans-serif", 11))
                .axis_desc_style(("sans-serif", 12))
                .draw()
                .map_err(err)?;
            let mut rects = Vec::with_capacity(pcts.len() * sigmas.len());
            for (si, &s) in sigmas.iter().enumerate() {
                for (fi, &f) in pcts.iter().enumerate() {
                    let v = r.cell(*preset, s, f).and_then(|c| self.quantity.of(c));
                    let (x, y) = (fi as f64, si as f64);
                    rects.push(Rectangle::new(
                        [(x - 0.5, y - 0.5), (x + 0.5, y + 0.5)],
                        viridis(scale_pos(v)).filled(),
                    ));
                }
            }
            chart.draw_series(rects).map_err(err)?;
        }
        // Colour bar.
        let mut cb = ChartBuilder::on(&bar)
            .margin_top(40)
            .margin_bottom(60)
            .margin_right(10)
            .y_label_area_size(60)
            .build_cartesian_2d(0f64..1.0, LOG_MIN..LOG_MAX)
            .map_err(err)?;
        cb.configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .y_labels(6)
            .y_label_formatter(&|v| format!("1e{v:.0}"))
            .label_style(("sans-serif", 12))
            .draw()
            .map_err(err)?;
        let steps = 100;
        cb.draw_series((0..steps).map(|k| {
            let lo = LOG_MIN + (LOG_MAX - LOG_MIN) * k as f64 / steps as f64;
            let hi = LOG_MIN + (LOG_MAX - LOG_MIN) * (k + 1) as f64 / steps as f64;
            Rectangle::new(
                [(0.0, lo), (1.0, hi)],
                viridis((k as f64 + 0.5) / steps as f64).filled(),
            )
        }))
        .map_err(err)?;
        Ok(())
    }
}

/// The grid label of the cell whose centre is at `v` (empty between cells).
fn label_at(values: &[f64], v: f64, f: impl Fn(f64) -> String) -> String {
    let i = v.round();
    if (v - i).abs() > 1e-6 || i < 0.0 {
        return String::new();
    }
    values.get(i as usize).map(|&x| f(x)).unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn colour_scale_ends_and_log_position() {
        assert_eq!(viridis(0.0), RGBColor(68, 1, 84));
        assert_eq!(viridis(1.0), RGBColor(253, 231, 37));
        assert_eq!(viridis(f64::NAN), RGBColor(253, 231, 37));
        assert!((scale_pos(Some(1e-4)) - 0.0).abs() < 1e-12);
        assert!((scale_pos(Some(10.0)) - 1.0).abs() < 1e-12);
        assert!((scale_pos(Some(1e-2)) - 0.4).abs() < 1e-12);
        assert_eq!(scale_pos(None), 1.0);
        assert_eq!(scale_pos(Some(0.0)), 0.0);
    }

    #[test]
    fn labels_sit_on_cell_centres() {
        let v = [0.0, 2.0, 4.0];
        assert_eq!(label_at(&v, 1.0, |x| format!("{x}")), "2");
        assert_eq!(label_at(&v, 1.5, |x| format!("{x}")), "");
        assert_eq!(label_at(&v, 5.0, |x| format!("{x}")), "");
    }
}
