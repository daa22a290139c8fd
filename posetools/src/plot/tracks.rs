//! Several tracks drawn together: the thesis's trajectory visualiser.
//!
//! Top (x–y) and side (x–z) views with equal axis scales, one colour per track,
//! start ▷ / stop □ markers, lines broken at tracking gaps (drawn segment by
//! segment, so a jittery track shows no mitre spikes), and optionally the
//! camera's viewing direction every K poses: the optical axis is the camera
//! frame's +z (TUM / OpenCV convention), drawn as R·(0, 0, 1) from the position,
//! projected on the view, with a length of 4 % of the view's extent.
//!
//! Tracks are drawn as given: register them first if they are in different
//! frames — [`register_onto`] does it with exactly the steps of `ape` (time
//! association, alignment, APE of the translation part), so the ATE it returns
//! for a legend is the number `evalctl ape` prints for the same options.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::run::{de, draw_legend, line_glyph, start_marker, stop_marker, view_chart, View};
use super::{color, split_at_gaps, Figure, PlotError, Result, GAP_FACTOR};
use crate::metrics::{ape, prepare, MetricError, PoseRelation, PrepareOptions};
use crate::register::Sim3;
use crate::stats::Statistics;
use crate::track::Track;

/// An estimate registered onto a reference (see [`register_onto`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Registered {
    /// The whole estimate (every pose, matched or not) mapped by `alignment`
    /// (and projected when the options project).
    pub track: Track,
    /// The transform applied: `p_ref ≈ alignment · p_est`.
    pub alignment: Sim3,
    /// APE of the translation part over the matched pairs (the ATE).
    pub ate: Statistics,
    /// Number of matched pairs.
    pub matched: usize,
}

/// Register `estimate` onto `reference` as `ape` does: [`prepare`] (crop,
/// associate, align, project) then the APE of the translation part. Returns the
/// whole estimate transformed, for drawing, and the ATE of the matched pairs.
pub fn register_onto(
    reference: &Track,
    estimate: &Track,
    opts: &PrepareOptions,
) -> std::result::Result<Registered, MetricError> {
    let p = prepare(reference, estimate, opts)?;
    let ate = ape::ape(&p.association, PoseRelation::Trans)?.stats;
    let mut track = estimate.transformed(&p.alignment);
    if let Some(plane) = opts.project {
        plane.project(&mut track);
    }
    Ok(Registered {
        track,
        alignment: p.alignment,
        ate,
        matched: p.association.len(),
    })
}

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
                    // One path per segment: plotters joins a wide polyline with
                    // mitred corners, which turn every sharp zig-zag of a jittery
                    // estimate into a long spike in the PNG.
                    let pts: Vec<(f64, f64)> =
                        run.map(|i| view.project(&track.positions[i])).collect();
                    let style = c.stroke_width(2);
                    let drawn = if pts.len() < 2 {
                        chart.draw_series(LineSeries::new(pts, style))
                    } else {
                        chart.draw_series(
                            pts.windows(2)
                                .map(|w| PathElement::new(vec![w[0], w[1]], style)),
                        )
                    }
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
    fn register_onto_undoes_a_similarity_and_reports_the_ate() {
        use crate::register::align::AlignMode;
        let gt = Track::synthetic(200, 30.0, 10.0, 7);
        let tf = Sim3::new(
            UnitQuaternion::from_euler_angles(0.1, -0.2, 0.7),
            Vector3::new(1.3, -0.4, 2.0),
            0.5,
        );
        let est = gt.transformed(&tf);
        let opts = |align| PrepareOptions {
            align,
            ..PrepareOptions::default()
        };
        let r = register_onto(&gt, &est, &opts(AlignMode::Sim3)).expect("sim3");
        assert_eq!(r.matched, 200);
        assert!(r.ate.rmse < 1e-9, "ate {}", r.ate.rmse);
        assert!((r.alignment.scale - 2.0).abs() < 1e-9);
        for i in [0, 99, 199] {
            assert!((r.track.positions[i] - gt.positions[i]).norm() < 1e-9);
        }
        // No alignment: the estimate stays where it is and the ATE says how far.
        let none = register_onto(&gt, &est, &opts(AlignMode::None)).expect("none");
        assert_eq!(none.track, est);
        let by_hand = (0..200)
            .map(|i| (est.positions[i] - gt.positions[i]).norm_squared())
            .sum::<f64>()
            / 200.0;
        assert!((none.ate.rmse - by_hand.sqrt()).abs() < 1e-12);
    }

    /// A jittery track (white noise on a slow path: sharp reversals) stays
    /// inside its own band in the PNG: no mitre spike leaves it.
    #[test]
    fn a_jittery_track_draws_no_spikes() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        let mut t = Track::new();
        for i in 0..240 {
            let x = i as f64 * 0.005 + rng.random_range(-0.03..0.03);
            let y = 0.15 + rng.random_range(-0.03..0.03);
            t.push(
                i as f64 * 0.1,
                Vector3::new(x, y, y),
                UnitQuaternion::identity(),
            );
        }
        let flat = line(2, 2.0); // widens the y range so the track sits mid-panel
        let fig = TracksFigure::new("zig", vec![("flat".into(), &flat), ("zig".into(), &t)])
            .expect("figure");
        let png = fig.render_png().expect("png");
        let mut reader = png::Decoder::new(std::io::Cursor::new(&png))
            .read_info()
            .expect("decode");
        let mut buf = vec![0; reader.output_buffer_size()];
        let info = reader.next_frame(&mut buf).expect("frame");
        let n = info.color_type.samples();
        let c = color(1);
        // Rows (in the left panel) holding the zig-zag's colour.
        let mut rows = Vec::new();
        for y in 0..info.height as usize {
            let row = &buf[y * info.line_size..];
            let hit = (0..info.width as usize / 2).any(|x| {
                let p = &row[x * n..x * n + 3];
                p[0] == c.0 && p[1] == c.1 && p[2] == c.2
            });
            if hit {
                rows.push(y);
            }
        }
        // Clusters of rows (the legend's glyph is one of its own); the largest
        // is the track: y ∈ [0.12, 0.18] of a ~[0, 2] range over ~500 px, ~22 px
        // with its markers (measured); mitred joins spike to ~78 px.
        let mut clusters: Vec<Vec<usize>> = Vec::new();
        for y in rows {
            match clusters.last_mut() {
                Some(c) if y - c[c.len() - 1] <= 5 => c.push(y),
                _ => clusters.push(vec![y]),
            }
        }
        let zig = clusters.iter().max_by_key(|c| c.len()).expect("drawn");
        let span = zig[zig.len() - 1] - zig[0];
        assert!(span < 45, "the jittery track spans {span} px rows");
    }

    #[test]
    fn all_empty_is_an_error() {
        let e = Track::new();
        assert!(TracksFigure::new("none", vec![("e".into(), &e)]).is_err());
    }
}
