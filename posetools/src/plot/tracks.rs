//! Several tracks drawn together: the thesis's trajectory visualiser.
//!
//! Top (x–y) and side (x–z) views with equal axis scales, one colour per track,
//! start ▷ / stop □ markers, lines broken at tracking gaps, and optionally the
//! camera's viewing direction every K poses: the optical axis is the camera
//! frame's +z (TUM / OpenCV convention), drawn as R·(0, 0, 1) from the position,
//! projected on the view, with a length of 4 % of the view's extent.
//!
//! Tracks are drawn as given (no registration): register them first if they are
//! in different frames.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::run::{de, draw_legend, line_glyph, start_marker, stop_marker, view_chart, View};
use super::{color, split_at_gaps, Figure, PlotError, Result, GAP_FACTOR};
use crate::track::Track;

/// Several named tracks in top and side view.
pub struct TracksFigure<'a> {
    pub title: String,
    /// (legend name, track).
    pub tracks: Vec<(String, &'a Track)>,
    /// Draw the viewing direction every K poses (None or 0: never).
    pub orientation_every: Option<usize>,
}

impl<'a> TracksFigure<'a> {
    /// A figure of `tracks`; fails when every track is empty.
    pub fn new(title: &str, tracks: Vec<(String, &'a Track)>) -> Result<Self> {
        if tracks.iter().all(|(_, t)| t.is_empty()) {
            return Err(PlotError::Empty("every track is empty".into()));
        }
        Ok(TracksFigure {
            title: title.to_string(),
            tracks,
            orientation_every: None,
        })
    }
}

impl Figure for TracksFigure<'_> {
    fn size(&self) -> (u32, u32) {
        (1300, 620)
    }

    fn name(&self) -> &str {
        &self.title
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()> {
        let name = self.name();
        let root = root
            .titled(&self.title, ("sans-serif", 22))
            .map_err(de(name))?;
        for (panel, view) in root
            .split_evenly((1, 2))
            .iter()
            .zip([View::Top, View::Side])
        {
            let all = self
                .tracks
                .iter()
                .flat_map(|(_, t)| t.positions.iter())
                .map(|p| view.project(p));
            let mut chart = view_chart(panel, view, all, name)?;
            let (x0, x1) = (chart.x_range().start, chart.x_range().end);
            let (y0, y1) = (chart.y_range().start, chart.y_range().end);
            let arrow_len = 0.04 * (x1 - x0).max(y1 - y0);
            for (k, (label, track)) in self.tracks.iter().enumerate() {
                if track.is_empty() {
                    continue;
                }
                let c = color(k);
                for (j, run) in split_at_gaps(&track.stamps, GAP_FACTOR)
                    .into_iter()
                    .enumerate()
                {
                    let pts = run.map(|i| view.project(&track.positions[i]));
                    let drawn = chart
                        .draw_series(LineSeries::new(pts, c.stroke_width(2)))
                        .map_err(de(name))?;
                    if j == 0 {
                        drawn.label(label.as_str()).legend(line_glyph(c));
                    }
                }
                if let Some(every) = self.orientation_every.filter(|&k| k > 0) {
                    let arrows = (0..track.len()).step_by(every).map(|i| {
                        let p = track.positions[i];
                        let axis = track.orientations[i] * nalgebra::Vector3::z();
                        let a = view.project(&p);
                        let d = view.project(&axis);
                        let n = (d.0 * d.0 + d.1 * d.1).sqrt().max(1e-12);
                        // Length proportional to the projected part of the axis, so
                        // an axis pointing out of the view plane shows short.
                        let s = arrow_len * n.min(1.0) / n;
                        PathElement::new(vec![a, (a.0 + s * d.0, a.1 + s * d.1)], c.stroke_width(1))
                    });
                    chart.draw_series(arrows).map_err(de(name))?;
                }
                let first = view.project(&track.positions[0]);
                let last = view.project(&track.positions[track.len() - 1]);
                chart
                    .draw_series(std::iter::once(start_marker!(first, c)))
                    .map_err(de(name))?;
                chart
                    .draw_series(std::iter::once(stop_marker!(last, c)))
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

    fn line(n: usize, y: f64) -> Track {
        let mut t = Track::new();
        for i in 0..n {
            t.push(
                i as f64 * 0.1,
                Vector3::new(i as f64 * 0.1, y, 0.0),
                UnitQuaternion::from_euler_angles(0.0, std::f64::consts::FRAC_PI_2, 0.0),
            );
        }
        t
    }

    #[test]
    fn several_tracks_with_orientation_arrows() {
        let a = line(50, 0.0);
        let b = line(30, 0.5);
        let mut fig =
            TracksFigure::new("two", vec![("a".into(), &a), ("b".into(), &b)]).expect("figure");
        let plain = fig.render_svg().expect("svg").matches("<polyline").count();
        fig.orientation_every = Some(10);
        let svg = fig.render_svg().expect("svg");
        // 5 + 3 arrows per view, each one more path element.
        let with = svg.matches("<polyline").count();
        assert_eq!(with - plain, 2 * (5 + 3), "{plain} → {with}");
        assert!(svg.contains("\na\n") && svg.contains("\nb\n"));
        let png = fig.render_png().expect("png");
        assert_eq!(&png[1..4], b"PNG");
    }

    #[test]
    fn all_empty_is_an_error() {
        let e = Track::new();
        assert!(TracksFigure::new("none", vec![("e".into(), &e)]).is_err());
    }
}
