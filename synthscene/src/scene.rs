//! The synthetic scene: a closed room of textured planes with a few boxes.
//!
//! World frame: metres, `z` up, the floor at `z = 0`, the room spanning
//! `[0, size.x] × [0, size.y] × [0, size.z]`. Every object is an axis-aligned
//! box, so a ray hits a face after one slab test per object (Kay & Kajiya 1986)
//! — cheap enough for one ray per pixel at video rate on one core. The room is
//! seen from inside (nearest exit face), the objects from outside (nearest
//! entry face). Each face carries its own texture ([`texture::generate`]).
//!
//! A few *markers* — unlit discs of pure colour at known 3D points — let tests
//! check that a scene point lands at the pixel its ground-truth pose projects to.

use nalgebra::Vector3;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::texture::{self, Texture, TEXEL};

pub type V3 = Vector3<f32>;

/// One axis-aligned face: the plane `coord[axis] = plane`, textured over the
/// rectangle `[u0, u0 + tex.w·TEXEL] × [v0, …]` of the two other axes (in
/// increasing axis order).
#[derive(Debug, Clone)]
pub struct Face {
    pub axis: usize,
    pub u_axis: usize,
    pub v_axis: usize,
    pub u0: f32,
    pub v0: f32,
    pub tex: Texture,
}

/// An axis-aligned box with six faces indexed `2·axis + (0 = min side, 1 = max side)`.
#[derive(Debug, Clone)]
pub struct Aabb {
    pub min: V3,
    pub max: V3,
    pub faces: Vec<Face>,
}

/// A disc of pure colour painted (unlit) on a face, for geometric tests.
#[derive(Debug, Clone, Copy, serde::Serialize)]
pub struct Marker {
    /// Centre in world coordinates.
    pub centre: [f32; 3],
    /// Radius in metres.
    pub radius: f32,
    pub colour: [u8; 3],
}

/// The whole scene.
#[derive(Debug, Clone)]
pub struct Scene {
    pub room: Aabb,
    pub objects: Vec<Aabb>,
    pub markers: Vec<Marker>,
    /// Position of the (single) ceiling light, used for baked lighting.
    pub light: V3,
}

/// Room dimensions (metres).
pub const ROOM: [f32; 3] = [7.0, 5.5, 2.8];

/// Where a ray hit the scene.
#[derive(Debug, Clone, Copy)]
pub struct Hit {
    /// Ray parameter: with camera-frame direction `(x, y, 1)` this is the depth.
    pub t: f32,
    /// Index of the object (`usize::MAX` = the room) and of its face.
    pub object: usize,
    pub face: usize,
}

fn other_axes(axis: usize) -> (usize, usize) {
    match axis {
        0 => (1, 2),
        1 => (0, 2),
        _ => (0, 1),
    }
}

/// Lambertian factor of one ceiling light with inverse-square-like falloff;
/// `normal` points into the free space the face is seen from.
fn lighting(light: V3, p: V3, normal: V3) -> f32 {
    let d = light - p;
    let dist2 = d.norm_squared().max(0.01);
    let cos = (d.dot(&normal) / dist2.sqrt()).max(0.0);
    (0.45 + 0.55 * cos / (1.0 + 0.04 * dist2)).min(1.0)
}

impl Aabb {
    fn build(min: V3, max: V3, interior: bool, seed: u64, light: V3, skip_bottom: bool) -> Aabb {
        let mut faces = Vec::with_capacity(6);
        for axis in 0..3 {
            for side in 0..2 {
                let (ua, va) = other_axes(axis);
                let plane = if side == 0 { min[axis] } else { max[axis] };
                // Normal towards the viewer: inwards for the room, outwards for objects.
                let mut normal = V3::zeros();
                normal[axis] = match (interior, side) {
                    (true, 0) | (false, 1) => 1.0,
                    _ => -1.0,
                };
                let (wu, wv) = (max[ua] - min[ua], max[va] - min[va]);
                let face_seed = seed.wrapping_mul(31).wrapping_add((axis * 2 + side) as u64);
                let tex = if skip_bottom && axis == 2 && side == 0 {
                    // Never visible (rests on the floor): a tiny placeholder.
                    Texture {
                        w: 2,
                        h: 2,
                        data: vec![[0; 3]; 4],
                    }
                } else {
                    let (u0, v0) = (min[ua], min[va]);
                    let light_fn = move |u: f32, v: f32| {
                        let mut p = V3::zeros();
                        p[axis] = plane;
                        p[ua] = u0 + u;
                        p[va] = v0 + v;
                        lighting(light, p, normal)
                    };
                    texture::generate(face_seed, wu, wv, &light_fn)
                };
                faces.push(Face {
                    axis,
                    u_axis: ua,
                    v_axis: va,
                    u0: min[ua],
                    v0: min[va],
                    tex,
                });
            }
        }
        Aabb { min, max, faces }
    }

    /// Nearest hit from inside (exit point): always exists for an interior origin.
    #[inline]
    fn exit(&self, o: &V3, inv: &V3) -> (f32, usize) {
        let mut best = f32::INFINITY;
        let mut face = 0;
        for a in 0..3 {
            if inv[a].is_finite() {
                let (plane, side) = if inv[a] > 0.0 {
                    (self.max[a], 1)
                } else {
                    (self.min[a], 0)
                };
                let t = (plane - o[a]) * inv[a];
                if t < best {
                    best = t;
                    face = 2 * a + side;
                }
            }
        }
        (best, face)
    }

    /// Nearest hit from outside (entry point), if the ray meets the box ahead.
    #[inline]
    fn entry(&self, o: &V3, inv: &V3) -> Option<(f32, usize)> {
        let mut tmin = f32::NEG_INFINITY;
        let mut tmax = f32::INFINITY;
        let mut face = 0;
        for a in 0..3 {
            let t1 = (self.min[a] - o[a]) * inv[a];
            let t2 = (self.max[a] - o[a]) * inv[a];
            let (near, far, side) = if t1 < t2 { (t1, t2, 0) } else { (t2, t1, 1) };
            if near > tmin {
                tmin = near;
                face = 2 * a + side;
            }
            tmax = tmax.min(far);
        }
        (tmin <= tmax && tmin > 0.0).then_some((tmin, face))
    }
}

impl Scene {
    /// Build the scene for `seed`: fixed layout (so trajectories stay clear of
    /// the furniture), textures and object sizes drawn from the seed.
    pub fn new(seed: u64) -> Scene {
        let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x5CE7E);
        let [sx, sy, sz] = ROOM;
        let light = V3::new(sx * 0.5, sy * 0.5, sz - 0.05);
        let room = Aabb::build(V3::zeros(), V3::new(sx, sy, sz), true, seed, light, false);
        // Furniture along the walls, at least ~1.2 m from the camera's region.
        let mut jitter = |base: f32, r: f32| base + rng.random_range(-r..r);
        let boxes = [
            // a table near the +x wall
            (
                [jitter(5.6, 0.1), jitter(1.6, 0.2), 0.0],
                [jitter(1.0, 0.1), jitter(1.4, 0.2), 0.75],
            ),
            // a tall cabinet in the -x/-y corner
            (
                [0.05, 0.3, 0.0],
                [jitter(0.6, 0.05), jitter(1.2, 0.1), jitter(1.9, 0.1)],
            ),
            // two crates on the floor along the +y wall
            ([jitter(2.0, 0.2), 4.6, 0.0], [0.55, 0.55, 0.55]),
            (
                [jitter(3.4, 0.2), 4.7, 0.0],
                [0.45, jitter(0.6, 0.05), jitter(0.8, 0.1)],
            ),
            // a shelf against the -y wall
            ([jitter(4.0, 0.3), 0.05, 0.0], [1.6, 0.4, jitter(1.4, 0.1)]),
            // a small box on the table
            ([5.8, 1.9, 0.75], [0.35, 0.3, 0.25]),
        ];
        let objects = boxes
            .iter()
            .enumerate()
            .map(|(i, (o, s))| {
                let min = V3::new(o[0], o[1], o[2]);
                let max = min + V3::new(s[0], s[1], s[2]);
                Aabb::build(
                    min,
                    max,
                    false,
                    seed.wrapping_add(1000 + i as u64),
                    light,
                    true,
                )
            })
            .collect();
        let mut scene = Scene {
            room,
            objects,
            markers: Vec::new(),
            light,
        };
        // Markers on each wall at eye height (where the camera looks).
        let markers = [
            ([sx, 2.2, 1.5], [255, 0, 0]),
            ([0.0, 3.0, 1.3], [0, 255, 0]),
            ([3.0, sy, 1.6], [0, 0, 255]),
            ([2.5, 0.0, 1.2], [255, 0, 255]),
        ];
        for (c, colour) in markers {
            scene.add_marker(Marker {
                centre: c,
                radius: 0.04,
                colour,
            });
        }
        scene
    }

    /// Paint a marker into the room face it lies on.
    fn add_marker(&mut self, m: Marker) {
        let c = V3::new(m.centre[0], m.centre[1], m.centre[2]);
        let eps = 1e-4;
        let Some(fi) = (0..6).find(|&f| {
            let a = f / 2;
            let plane = if f % 2 == 0 {
                self.room.min[a]
            } else {
                self.room.max[a]
            };
            (c[a] - plane).abs() < eps
        }) else {
            return;
        };
        let face = &mut self.room.faces[fi];
        let (cu, cv) = (
            (c[face.u_axis] - face.u0) / TEXEL,
            (c[face.v_axis] - face.v0) / TEXEL,
        );
        let r = m.radius / TEXEL;
        for y in ((cv - r).max(0.0) as usize)..((cv + r + 1.0) as usize).min(face.tex.h) {
            for x in ((cu - r).max(0.0) as usize)..((cu + r + 1.0) as usize).min(face.tex.w) {
                let (dx, dy) = (x as f32 + 0.5 - cu, y as f32 + 0.5 - cv);
                if dx * dx + dy * dy <= r * r {
                    face.tex.data[y * face.tex.w + x] = m.colour;
                }
            }
        }
        self.markers.push(m);
    }

    /// Cast one ray from `o` along `d` (any length; the returned `t` is in units of `d`).
    #[inline]
    pub fn cast(&self, o: &V3, d: &V3) -> Hit {
        let all: Vec<usize> = (0..self.objects.len()).collect();
        self.cast_among(o, d, &all)
    }

    /// [`Scene::cast`] testing only the objects listed (those in front of the
    /// camera, see [`Scene::objects_ahead`]).
    #[inline]
    pub fn cast_among(&self, o: &V3, d: &V3, objects: &[usize]) -> Hit {
        let inv = V3::new(1.0 / d.x, 1.0 / d.y, 1.0 / d.z);
        let (mut t, mut face) = self.room.exit(o, &inv);
        let mut object = usize::MAX;
        for &i in objects {
            if let Some((tb, fb)) = self.objects[i].entry(o, &inv) {
                if tb < t {
                    t = tb;
                    face = fb;
                    object = i;
                }
            }
        }
        Hit { t, object, face }
    }

    /// Objects with at least one corner in front of a camera at `o` looking
    /// along `forward` (a box entirely behind it cannot be hit by any pixel ray).
    pub fn objects_ahead(&self, o: &V3, forward: &V3) -> Vec<usize> {
        (0..self.objects.len())
            .filter(|&i| {
                let b = &self.objects[i];
                (0..8).any(|c| {
                    let p = V3::new(
                        if c & 1 == 0 { b.min.x } else { b.max.x },
                        if c & 2 == 0 { b.min.y } else { b.max.y },
                        if c & 4 == 0 { b.min.z } else { b.max.z },
                    );
                    (p - o).dot(forward) > 0.0
                })
            })
            .collect()
    }

    /// Colour at a hit (bilinear texture sample).
    #[inline]
    pub fn shade(&self, o: &V3, d: &V3, hit: &Hit) -> [f32; 3] {
        let body = if hit.object == usize::MAX {
            &self.room
        } else {
            &self.objects[hit.object]
        };
        let f = &body.faces[hit.face];
        let p = o + d * hit.t;
        f.tex.sample(p[f.u_axis] - f.u0, p[f.v_axis] - f.v0)
    }

    /// Whether `p` is inside the room and outside every object (with a margin).
    pub fn is_free(&self, p: &V3, margin: f32) -> bool {
        let inside_room = (0..3).all(|a| p[a] > margin && p[a] < ROOM[a] - margin);
        inside_room
            && self
                .objects
                .iter()
                .all(|b| (0..3).any(|a| p[a] < b.min[a] - margin || p[a] > b.max[a] + margin))
    }
}
