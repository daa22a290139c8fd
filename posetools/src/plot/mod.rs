//! Plots of tracks and error series (PNG and SVG, embedded font).
//!
//! Every plot is a [`Figure`]: a value that knows its pixel size and how to draw
//! itself on any plotters `DrawingBackend`. The same drawing code therefore
//! produces both a PNG (rasterised in memory, encoded with the `png` crate) and an
//! SVG (a string), and [`Figure::save`] writes `<stem>.png` and `<stem>.svg`
//! atomically (temporary name in the same directory, then rename), so a reader
//! never sees half an image.
//!
//! ## Fonts
//! plotters normally asks the operating system for fonts; CI machines have none.
//! We build plotters with its `ab_glyph` rasteriser and register DejaVu Sans (the
//! `dejavu` crate embeds the TTF files, MIT/Apache licensed) as `sans-serif` once
//! per process ([`ensure_fonts`]). DejaVu was chosen deliberately: it is the
//! de-facto free sans font, and it has the glyphs the legends use (▷ □ ° σ).
//! SVG files name the family `sans-serif`; a browser renders them with its own
//! sans font.
//!
//! ## The plots
//! - [`run`]: the per-run plots of the analysis hand-off — position error per
//!   axis over time, orientation error over time, and the trajectory in top and
//!   side view with the full ground truth, the registered estimate, the matched
//!   ground truth, start ▷ / stop □ markers and tracking gaps as breaks in the lines.
//! - [`tracks`]: several tracks together (the thesis's visualiser), optionally with
//!   an orientation arrow every K poses.
//! - [`charts`]: charts across runs — box plots and bar charts over categories
//!   (used by evalctl's batch report: ATE per algorithm and sequence, M3).
//! - [`scatter`]: a labelled scatter chart on linear or log axes with a front
//!   drawn as a step line (the report's ATE vs frame latency, Pareto front).

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Once;

use plotters::coord::Shift;
use plotters::prelude::*;

pub mod charts;
pub mod run;
pub mod scatter;
pub mod tracks;

/// An error while drawing or writing a plot.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// The drawing backend refused an operation (message from plotters).
    #[error("cannot draw {what}: {message}")]
    Draw { what: String, message: String },
    /// Nothing to draw (e.g. an empty track); names what was missing.
    #[error("nothing to plot: {0}")]
    Empty(String),
    /// Writing the image file failed.
    #[error("cannot write {path}: {source}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
}

impl PlotError {
    /// Wrap a plotters drawing error, naming the figure it came from.
    pub fn draw<E: std::fmt::Display>(what: &str, e: E) -> Self {
        PlotError::Draw {
            what: what.to_string(),
            message: e.to_string(),
        }
    }
}

/// The result type of this module.
pub type Result<T> = std::result::Result<T, PlotError>;

static FONTS: Once = Once::new();

/// Register the embedded DejaVu Sans as plotters' `sans-serif` family (idempotent,
/// thread-safe). Every render function calls it; callers never need to.
pub fn ensure_fonts() {
    FONTS.call_once(|| {
        // Both are valid TTF files shipped by the dejavu crate; a failure would be a
        // packaging bug of that crate, and text then falls back to no glyphs rather
        // than a panic.
        let _ = plotters::style::register_font(
            "sans-serif",
            FontStyle::Normal,
            dejavu::sans::regular(),
        );
        let _ = plotters::style::register_font("sans-serif", FontStyle::Bold, dejavu::sans::bold());
    });
}

/// A drawable figure of a fixed pixel size, rendered to PNG and SVG by the same code.
pub trait Figure {
    /// Width and height in pixels.
    fn size(&self) -> (u32, u32);

    /// Short name used in error messages ("position error", …).
    fn name(&self) -> &str;

    /// Draw on `root` (already sized to [`Figure::size`]).
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()>;

    /// Render as a PNG file's bytes.
    fn render_png(&self) -> Result<Vec<u8>> {
        ensure_fonts();
        let (w, h) = self.size();
        let mut rgb = vec![0u8; w as usize * h as usize * 3];
        {
            let backend = BitMapBackend::with_buffer(&mut rgb, (w, h));
            let root = backend.into_drawing_area();
            root.fill(&WHITE)
                .map_err(|e| PlotError::draw(self.name(), e))?;
            self.draw(&root)?;
            root.present()
                .map_err(|e| PlotError::draw(self.name(), e))?;
        }
        encode_png(&rgb, w, h).map_err(|e| PlotError::draw(self.name(), e))
    }

    /// Render as an SVG document.
    fn render_svg(&self) -> Result<String> {
        ensure_fonts();
        let mut out = String::new();
        {
            let backend = SVGBackend::with_string(&mut out, self.size());
            let root = backend.into_drawing_area();
            root.fill(&WHITE)
                .map_err(|e| PlotError::draw(self.name(), e))?;
            self.draw(&root)?;
            root.present()
                .map_err(|e| PlotError::draw(self.name(), e))?;
        }
        Ok(out)
    }

    /// Write `<dir>/<stem>.png` and `<dir>/<stem>.svg` atomically; returns both paths.
    fn save(&self, dir: &Path, stem: &str) -> Result<Vec<PathBuf>> {
        let png = dir.join(format!("{stem}.png"));
        let svg = dir.join(format!("{stem}.svg"));
        write_atomic(&png, &self.render_png()?)?;
        write_atomic(&svg, self.render_svg()?.as_bytes())?;
        Ok(vec![png, svg])
    }

    /// Write one file whose format follows the extension of `path` (`.svg` → SVG,
    /// anything else → PNG).
    fn save_as(&self, path: &Path) -> Result<()> {
        let is_svg = path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("svg"));
        if is_svg {
            write_atomic(path, self.render_svg()?.as_bytes())
        } else {
            write_atomic(path, &self.render_png()?)
        }
    }
}

fn encode_png(rgb: &[u8], w: u32, h: u32) -> std::result::Result<Vec<u8>, png::EncodingError> {
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, w, h);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        // Plots are embedded as data: URIs in the report pages: a smaller file
        // matters more than the few milliseconds the better compression costs.
        enc.set_compression(png::Compression::Best);
        enc.set_adaptive_filter(png::AdaptiveFilterType::Adaptive);
        let mut writer = enc.write_header()?;
        writer.write_image_data(rgb)?;
    }
    Ok(out)
}

/// Atomic write without the orchestrator's helpers (posetools stays dependency-light):
/// a temporary file in the same directory, fsync, rename.
fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let io = |source| PlotError::Io {
        path: path.to_path_buf(),
        source,
    };
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    std::fs::create_dir_all(&dir).map_err(io)?;
    let file_name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "plot".into());
    let tmp = dir.join(format!(".{file_name}.tmp-{}", std::process::id()));
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result.map_err(io)
}

/// The colour cycle of every plot (Tableau 10, as matplotlib's default and evo's).
pub const PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

/// Colour `i` of the cycle.
pub fn color(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

/// Split a series of timestamps into contiguous runs, breaking where the step
/// jumps: a gap is a step larger than `factor` × the median step (default
/// [`GAP_FACTOR`]). Tracking losses of a SLAM system show as such jumps in the
/// estimate's timestamps (frames that produced no pose); lines are drawn per run
/// so the loss is visible as a break instead of a straight chord.
///
/// Returns index ranges covering `0..stamps.len()` in order.
pub fn split_at_gaps(stamps: &[f64], factor: f64) -> Vec<std::ops::Range<usize>> {
    if stamps.len() < 2 {
        // Zero or one pose: no step to judge, one (possibly empty) run.
        return (!stamps.is_empty()).then_some(0..1).into_iter().collect();
    }
    let mut steps: Vec<f64> = stamps.windows(2).map(|w| w[1] - w[0]).collect();
    steps.sort_by(|a, b| a.total_cmp(b));
    let median = steps[steps.len() / 2];
    let limit = if median > 0.0 {
        median * factor
    } else {
        f64::INFINITY
    };
    let mut out = Vec::new();
    let mut start = 0;
    for i in 1..stamps.len() {
        if stamps[i] - stamps[i - 1] > limit {
            out.push(start..i);
            start = i;
        }
    }
    out.push(start..stamps.len());
    out
}

/// The default gap factor of [`split_at_gaps`]: a step more than 3× the median
/// (at 30 Hz: a loss of 3 or more frames).
pub const GAP_FACTOR: f64 = 3.0;

/// A padded `[min, max]` of the finite values (at least `min_span` wide), for axes.
pub(crate) fn padded_range(values: impl Iterator<Item = f64>, min_span: f64) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let span = (hi - lo).max(min_span);
    let mid = 0.5 * (lo + hi);
    (mid - 0.55 * span, mid + 0.55 * span)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gaps_split_where_the_step_jumps() {
        let stamps = [0.0, 0.1, 0.2, 0.3, 1.0, 1.1, 1.2, 3.0];
        let runs = split_at_gaps(&stamps, GAP_FACTOR);
        assert_eq!(runs, vec![0..4, 4..7, 7..8]);
        assert_eq!(split_at_gaps(&[0.0, 0.1, 0.2], GAP_FACTOR), vec![0..3]);
        assert_eq!(split_at_gaps(&[5.0], GAP_FACTOR), vec![0..1]);
        assert!(split_at_gaps(&[], GAP_FACTOR).is_empty());
    }

    #[test]
    fn padded_range_ignores_non_finite_and_widens_flat_series() {
        let (lo, hi) = padded_range([1.0, f64::NAN, 1.0].into_iter(), 2.0);
        assert!(lo < 0.0 && hi > 2.0, "{lo} {hi}");
        assert_eq!(padded_range(std::iter::empty(), 1.0), (0.0, 1.0));
    }
}
