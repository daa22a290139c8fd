//! Procedural surface textures: high-frequency, non-repetitive, corner-rich.
//!
//! Feature-based SLAM (ORB: FAST corners + rotated BRIEF) needs many distinct
//! corners at several scales and no repetition (a repeated pattern makes
//! descriptors ambiguous). Each surface of the scene therefore gets its own
//! texture, generated from its own seed, baked once into a texel grid:
//!
//! 1. a base of multi-octave value noise (Perlin's "fractal sum", wavelengths
//!    from 1 m down to 1.5 cm, amplitude ×0.6 per octave) blending two random
//!    palette colours, plus an independent luminance noise;
//! 2. random filled and outlined rectangles (strong, well-localised corners);
//! 3. random discs (blobs);
//! 4. lines of "glyphs": random 5×7 bitmaps, like text on posters and books;
//! 5. baked Lambertian lighting from one ceiling light (view-independent, so
//!    brightness is constant across frames, as SLAM's photometric assumptions want).
//!
//! The texel size (4 mm) matches the pixel footprint of a 525 px focal length
//! at 2 m, and the finest detail is ≥ 2 texels wide, so bilinear sampling does
//! not alias badly at the distances the trajectory keeps.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Size of one texel, metres.
pub const TEXEL: f32 = 0.004;

/// An RGB texture covering `width_m × height_m` metres of a surface.
#[derive(Debug, Clone)]
pub struct Texture {
    pub w: usize,
    pub h: usize,
    /// Row-major RGB texels.
    pub data: Vec<[u8; 3]>,
}

impl Texture {
    /// Bilinear sample at texture coordinates in metres (`u` along the width).
    #[inline]
    pub fn sample(&self, u_m: f32, v_m: f32) -> [f32; 3] {
        let x = (u_m / TEXEL - 0.5).clamp(0.0, (self.w - 1) as f32);
        let y = (v_m / TEXEL - 0.5).clamp(0.0, (self.h - 1) as f32);
        let x0 = x as usize;
        let y0 = y as usize;
        let x1 = (x0 + 1).min(self.w - 1);
        let y1 = (y0 + 1).min(self.h - 1);
        let fx = x - x0 as f32;
        let fy = y - y0 as f32;
        let a = self.data[y0 * self.w + x0];
        let b = self.data[y0 * self.w + x1];
        let c = self.data[y1 * self.w + x0];
        let d = self.data[y1 * self.w + x1];
        let mut out = [0.0f32; 3];
        for k in 0..3 {
            let top = a[k] as f32 + (b[k] as f32 - a[k] as f32) * fx;
            let bot = c[k] as f32 + (d[k] as f32 - c[k] as f32) * fx;
            out[k] = top + (bot - top) * fy;
        }
        out
    }
}

/// A 64-bit integer hash (splitmix64 finaliser): lattice values for value noise.
#[inline]
fn hash3(seed: u64, x: i64, y: i64, octave: u64) -> u64 {
    let mut z = seed
        ^ (x as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15)
        ^ (y as u64).wrapping_mul(0xC2B2_AE3D_27D4_EB4F)
        ^ octave.wrapping_mul(0x1656_67B1_9E37_79F9);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

#[inline]
fn lattice(seed: u64, x: i64, y: i64, octave: u64) -> f32 {
    (hash3(seed, x, y, octave) >> 40) as f32 / (1u64 << 24) as f32
}

/// Value noise in [0, 1] at (x, y) in lattice units, smoothstep-interpolated.
#[inline]
fn value_noise(seed: u64, x: f32, y: f32, octave: u64) -> f32 {
    let xi = x.floor();
    let yi = y.floor();
    let fx = x - xi;
    let fy = y - yi;
    let sx = fx * fx * (3.0 - 2.0 * fx);
    let sy = fy * fy * (3.0 - 2.0 * fy);
    let (xi, yi) = (xi as i64, yi as i64);
    let a = lattice(seed, xi, yi, octave);
    let b = lattice(seed, xi + 1, yi, octave);
    let c = lattice(seed, xi, yi + 1, octave);
    let d = lattice(seed, xi + 1, yi + 1, octave);
    let top = a + (b - a) * sx;
    let bot = c + (d - c) * sx;
    top + (bot - top) * sy
}

/// Fractal sum of value noise; wavelengths from `longest` metres, halving.
fn fractal(seed: u64, u: f32, v: f32, longest: f32, octaves: u32) -> f32 {
    let mut sum = 0.0;
    let mut norm = 0.0;
    let mut amp = 1.0;
    let mut wl = longest;
    for o in 0..octaves {
        sum += amp * value_noise(seed, u / wl, v / wl, o as u64);
        norm += amp;
        amp *= 0.6;
        wl *= 0.5;
    }
    sum / norm
}

fn random_colour(rng: &mut ChaCha8Rng) -> [f32; 3] {
    [
        rng.random_range(20.0..235.0),
        rng.random_range(20.0..235.0),
        rng.random_range(20.0..235.0),
    ]
}

/// Lighting of a texel: returns a multiplicative factor in (0, 1].
pub type LightFn<'a> = dyn Fn(f32, f32) -> f32 + Sync + 'a;

/// Generate the texture of one surface of `width_m × height_m` metres.
/// `light(u, v)` gives the baked lighting factor at surface coordinates.
pub fn generate(seed: u64, width_m: f32, height_m: f32, light: &LightFn<'_>) -> Texture {
    use rayon::prelude::*;
    let w = ((width_m / TEXEL).ceil() as usize).max(2);
    let h = ((height_m / TEXEL).ceil() as usize).max(2);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let c0 = random_colour(&mut rng);
    let c1 = random_colour(&mut rng);
    let noise_seed: u64 = rng.random();
    let lum_seed: u64 = rng.random();

    // 1. base: two-colour blend driven by fractal noise, modulated in luminance.
    let mut rgb: Vec<[f32; 3]> = vec![[0.0; 3]; w * h];
    rgb.par_chunks_mut(w).enumerate().for_each(|(y, row)| {
        let v = (y as f32 + 0.5) * TEXEL;
        for (x, px) in row.iter_mut().enumerate() {
            let u = (x as f32 + 0.5) * TEXEL;
            let t = fractal(noise_seed, u, v, 1.0, 7);
            // Stretch contrast: fractal sums concentrate around 0.5.
            let t = ((t - 0.5) * 2.2 + 0.5).clamp(0.0, 1.0);
            let l = 0.7 + 0.9 * (fractal(lum_seed, u, v, 0.12, 4) - 0.5);
            for k in 0..3 {
                px[k] = (c0[k] + (c1[k] - c0[k]) * t) * l;
            }
        }
    });

    let area = width_m * height_m;
    let fill = |rgb: &mut [[f32; 3]], x0: i64, y0: i64, x1: i64, y1: i64, c: [f32; 3]| {
        let (x0, x1) = (
            x0.clamp(0, w as i64) as usize,
            x1.clamp(0, w as i64) as usize,
        );
        let (y0, y1) = (
            y0.clamp(0, h as i64) as usize,
            y1.clamp(0, h as i64) as usize,
        );
        if x0 >= x1 {
            return;
        }
        for y in y0..y1 {
            for px in &mut rgb[y * w + x0..y * w + x1] {
                *px = c;
            }
        }
    };
    let texels = |m: f32| (m / TEXEL) as i64;

    // 2. rectangles, filled or outlined, 2–40 cm.
    let n_rect = (area * 5.0).ceil() as usize;
    for _ in 0..n_rect {
        let rw = texels(rng.random_range(0.02..0.40));
        let rh = texels(rng.random_range(0.02..0.40));
        let x0 = rng.random_range(0..w as i64);
        let y0 = rng.random_range(0..h as i64);
        let c = random_colour(&mut rng);
        if rng.random_bool(0.6) {
            fill(&mut rgb, x0, y0, x0 + rw, y0 + rh, c);
        } else {
            let t = texels(rng.random_range(0.006..0.02)).max(2);
            fill(&mut rgb, x0, y0, x0 + rw, y0 + t, c);
            fill(&mut rgb, x0, y0 + rh - t, x0 + rw, y0 + rh, c);
            fill(&mut rgb, x0, y0, x0 + t, y0 + rh, c);
            fill(&mut rgb, x0 + rw - t, y0, x0 + rw, y0 + rh, c);
        }
    }

    // 3. discs, 1–10 cm radius.
    let n_disc = (area * 4.0).ceil() as usize;
    for _ in 0..n_disc {
        let r = rng.random_range(0.01..0.10) / TEXEL;
        let cx = rng.random_range(0.0..w as f32);
        let cy = rng.random_range(0.0..h as f32);
        let c = random_colour(&mut rng);
        let (ya, yb) = ((cy - r).max(0.0) as usize, ((cy + r) as usize).min(h - 1));
        let (xa, xb) = ((cx - r).max(0.0) as usize, ((cx + r) as usize).min(w - 1));
        for y in ya..=yb {
            for x in xa..=xb {
                let (dx, dy) = (x as f32 + 0.5 - cx, y as f32 + 0.5 - cy);
                if dx * dx + dy * dy <= r * r {
                    rgb[y * w + x] = c;
                }
            }
        }
    }

    // 4. text-like lines of random 5×7 glyphs, 1.2–3 cm high.
    let n_lines = (area * 1.5).ceil() as usize;
    for _ in 0..n_lines {
        let gh = rng.random_range(0.012..0.03);
        let cell = (gh / 7.0 / TEXEL).max(1.0);
        let x_start = rng.random_range(0.0..w as f32);
        let y_start = rng.random_range(0.0..h as f32);
        let n_glyphs = rng.random_range(4..24);
        let ink = if rng.random_bool(0.5) {
            [15.0, 15.0, 20.0]
        } else {
            [240.0, 240.0, 230.0]
        };
        for g in 0..n_glyphs {
            let gx = x_start + g as f32 * cell * 6.0;
            let bits: u64 = rng.random();
            for by in 0..7 {
                for bx in 0..5 {
                    if (bits >> (by * 5 + bx)) & 1 == 1 && (bits >> (35 + by)) & 3 != 0 {
                        let x0 = (gx + bx as f32 * cell) as i64;
                        let y0 = (y_start + by as f32 * cell) as i64;
                        let s = cell.ceil() as i64;
                        fill(&mut rgb, x0, y0, x0 + s, y0 + s, ink);
                    }
                }
            }
        }
    }

    // 5. baked lighting, quantised to 8 bits.
    let mut data = vec![[0u8; 3]; w * h];
    data.par_chunks_mut(w).enumerate().for_each(|(y, row)| {
        let v = (y as f32 + 0.5) * TEXEL;
        for (x, px) in row.iter_mut().enumerate() {
            let u = (x as f32 + 0.5) * TEXEL;
            let f = light(u, v);
            let src = rgb[y * w + x];
            for k in 0..3 {
                px[k] = (src[k] * f).round().clamp(0.0, 255.0) as u8;
            }
        }
    });
    Texture { w, h, data }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn deterministic_for_a_seed_and_different_across_seeds() {
        let a = generate(7, 0.5, 0.4, &|_, _| 1.0);
        let b = generate(7, 0.5, 0.4, &|_, _| 1.0);
        let c = generate(8, 0.5, 0.4, &|_, _| 1.0);
        assert_eq!(a.w, 125);
        assert_eq!(a.h, 100);
        assert_eq!(a.data, b.data);
        let differing = a.data.iter().zip(&c.data).filter(|(p, q)| p != q).count();
        assert!(differing > a.data.len() / 2, "{differing}");
    }

    #[test]
    fn texture_has_high_frequency_content() {
        // Mean absolute difference between horizontal neighbours 2 cm apart:
        // a flat or blurry texture would give ~0.
        let t = generate(3, 1.0, 1.0, &|_, _| 1.0);
        let step = 5;
        let mut sum = 0.0;
        let mut n = 0.0;
        for y in 0..t.h {
            for x in 0..t.w - step {
                let a = t.data[y * t.w + x];
                let b = t.data[y * t.w + x + step];
                sum += (a[1] as f32 - b[1] as f32).abs();
                n += 1.0;
            }
        }
        assert!(sum / n > 6.0, "mean neighbour difference {}", sum / n);
    }
}
