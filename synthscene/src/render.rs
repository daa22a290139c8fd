//! Per-pixel ray casting of the scene through a pinhole camera.
//!
//! For pixel `(u, v)` the camera-frame ray is `((u − cx)/fx, (v − cy)/fy, 1)`
//! (pixel centres at integer coordinates, the OpenCV convention that
//! ORB-SLAM3 and the TUM tools use), rotated into the world frame. Because its
//! `z` component is 1, the hit parameter `t` *is* the depth along the optical
//! axis, which is what TUM-style depth images store. Rows are rendered in
//! parallel with rayon; the output does not depend on the number of threads.
//!
//! Motion blur is the average of `samples` sub-frame renders spread over the
//! exposure (a box shutter centred on the frame timestamp); depth comes from
//! the centre of the exposure (a depth camera does not blur that way).
//! Image noise is additive Gaussian per channel, seeded per frame.

use nalgebra::{Matrix3, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use rayon::prelude::*;

use super::scene::{Scene, V3};
use super::trajectory::CameraPose;

/// Pinhole intrinsics, pixels.
#[derive(Debug, Clone, Copy, serde::Serialize)]
pub struct Pinhole {
    pub width: usize,
    pub height: usize,
    pub fx: f64,
    pub fy: f64,
    pub cx: f64,
    pub cy: f64,
}

impl Pinhole {
    /// The TUM-like default (fx = fy = 525 at 640×480), scaled to `width × height`.
    pub fn scaled(width: usize, height: usize) -> Pinhole {
        let s = width as f64 / 640.0;
        Pinhole {
            width,
            height,
            fx: 525.0 * s,
            fy: 525.0 * s,
            cx: (width as f64 - 1.0) / 2.0,
            cy: (height as f64 - 1.0) / 2.0,
        }
    }

    /// Project a world point with a camera-to-world pose; `None` behind the camera.
    pub fn project(&self, pose: &CameraPose, p_world: &Vector3<f64>) -> Option<(f64, f64, f64)> {
        let pc = pose.rotation.transpose() * (p_world - pose.position);
        (pc.z > 1e-6).then(|| {
            (
                self.fx * pc.x / pc.z + self.cx,
                self.fy * pc.y / pc.z + self.cy,
                pc.z,
            )
        })
    }
}

/// One rendered frame.
#[derive(Debug, Clone)]
pub struct Frame {
    /// Row-major RGB.
    pub rgb: Vec<u8>,
    /// Row-major depth in metres along the optical axis (0 = no hit).
    pub depth: Vec<f32>,
}

/// Render colour (as f32 accumulators added into `acc`) and optionally depth.
fn render_into(
    scene: &Scene,
    cam: &Pinhole,
    pose: &CameraPose,
    acc: &mut [f32],
    depth: Option<&mut [f32]>,
) {
    let r: Matrix3<f32> = pose.rotation.cast::<f32>();
    let o: V3 = pose.position.cast::<f32>();
    let (fx, fy, cx, cy) = (cam.fx as f32, cam.fy as f32, cam.cx as f32, cam.cy as f32);
    let w = cam.width;
    let ahead = scene.objects_ahead(&o, &r.column(2).into());
    let row_job = |v: usize, acc_row: &mut [f32], depth_row: Option<&mut [f32]>| {
        let y = (v as f32 - cy) / fy;
        // d(u) = R·(x(u), y, 1) = base + x(u)·col0: one multiply-add per pixel.
        let base = r.column(1) * y + r.column(2);
        let col0: V3 = r.column(0).into();
        let mut drow = depth_row;
        for u in 0..w {
            let x = (u as f32 - cx) / fx;
            let d = base + col0 * x;
            let hit = scene.cast_among(&o, &d, &ahead);
            let c = scene.shade(&o, &d, &hit);
            let a = &mut acc_row[3 * u..3 * u + 3];
            a[0] += c[0];
            a[1] += c[1];
            a[2] += c[2];
            if let Some(dr) = drow.as_deref_mut() {
                dr[u] = if hit.t.is_finite() { hit.t } else { 0.0 };
            }
        }
    };
    match depth {
        Some(dep) => acc
            .par_chunks_mut(3 * w)
            .zip(dep.par_chunks_mut(w))
            .enumerate()
            .for_each(|(v, (a, d))| row_job(v, a, Some(d))),
        None => acc
            .par_chunks_mut(3 * w)
            .enumerate()
            .for_each(|(v, a)| row_job(v, a, None)),
    }
}

/// Rendering options that affect the pixels.
#[derive(Debug, Clone, Copy)]
pub struct Exposure {
    /// Shutter-open time, seconds (0 = no motion blur).
    pub shutter: f64,
    /// Sub-frames averaged when `shutter > 0`.
    pub samples: usize,
    /// Standard deviation of additive Gaussian noise, intensity levels (0–255).
    pub noise_sigma: f64,
}

/// Render the frame at time `t`; `pose_at(t)` gives the camera pose at any time.
pub fn render_frame(
    scene: &Scene,
    cam: &Pinhole,
    pose_at: &dyn Fn(f64) -> CameraPose,
    t: f64,
    exposure: &Exposure,
    noise_seed: u64,
) -> Frame {
    let n = cam.width * cam.height;
    let mut acc = vec![0.0f32; 3 * n];
    let mut depth = vec![0.0f32; n];
    let samples = if exposure.shutter > 0.0 {
        exposure.samples.max(1)
    } else {
        1
    };
    let centre = samples / 2;
    for s in 0..samples {
        let ts = if samples == 1 {
            t
        } else {
            t + exposure.shutter * ((s as f64 + 0.5) / samples as f64 - 0.5)
        };
        let pose = pose_at(ts);
        let d = (s == centre).then_some(depth.as_mut_slice());
        render_into(scene, cam, &pose, &mut acc, d);
    }
    if samples > 1 && samples % 2 == 0 {
        // Even count: the centre sample is off-centre; depth at the exact time.
        let mut scratch = vec![0.0f32; 3 * n];
        render_into(scene, cam, &pose_at(t), &mut scratch, Some(&mut depth));
    }
    let inv = 1.0 / samples as f32;
    let mut rgb = vec![0u8; 3 * n];
    if exposure.noise_sigma > 0.0 {
        let normal = Normal::new(0.0f32, exposure.noise_sigma as f32).ok();
        rgb.par_chunks_mut(3 * cam.width)
            .zip(acc.par_chunks(3 * cam.width))
            .enumerate()
            .for_each(|(v, (out, a))| {
                let mut rng =
                    ChaCha8Rng::seed_from_u64(noise_seed ^ (v as u64).wrapping_mul(0x9E37_79B9));
                for (o, x) in out.iter_mut().zip(a) {
                    let nz = normal.map_or(0.0, |nd| nd.sample(&mut rng));
                    *o = (x * inv + nz).round().clamp(0.0, 255.0) as u8;
                }
            });
    } else {
        for (o, x) in rgb.iter_mut().zip(&acc) {
            *o = (x * inv).round().clamp(0.0, 255.0) as u8;
        }
    }
    Frame { rgb, depth }
}
