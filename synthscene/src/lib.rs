//! The synthetic room: a textured indoor room of boxes rendered along a
//! hand-held path, RGB and depth, as a pure function of [`SynthConfig`].
//!
//! evalctl's `synthetic` dataset (`evalctl synth`, `evalctl demo`) is built on
//! it; the files, lists and metadata of the canonical sequence layout are
//! written by evalctl (`adapt::synth`). In the spirit of ICL-NUIM (Handa et
//! al., ICRA 2014) and VaFRIC (Handa et al., ECCV 2012): a closed room of
//! textured planes with a few boxes ([`scene`]), seen by a pinhole camera
//! ([`render::Pinhole`]) moving along a smooth trajectory with translation
//! ([`trajectory`]). Textures, trajectory phases and noise are drawn from
//! seeded ChaCha8 streams and the pixels do not depend on the number of
//! threads. Frame `k` is at `t_k = k / fps` seconds, its pose at the centre of
//! the exposure (motion blur is symmetric about it).

pub mod render;
pub mod scene;
pub mod texture;
pub mod trajectory;

use serde::{Deserialize, Serialize};

use render::{Exposure, Frame, Pinhole};
use scene::Scene;
use trajectory::Trajectory;

/// An option out of range: the message names it and what is allowed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct InvalidConfig(pub String);

macro_rules! bail {
    ($($t:tt)*) => { return Err(InvalidConfig(format!($($t)*))) };
}

/// Version of the generator; bump when the pixels for a given config change.
pub const GENERATOR_VERSION: &str = "1";

/// Depth image scale: stored value = metres × 5000 (TUM RGB-D convention).
pub const DEPTH_FACTOR: f64 = 5000.0;

/// Everything that determines a synthetic sequence.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct SynthConfig {
    pub seed: u64,
    pub frames: usize,
    /// Frame rate, Hz (VaFRIC's question: 20–200 Hz).
    pub fps: f64,
    pub width: usize,
    pub height: usize,
    /// Time scale of the trajectory (1 = ~0.5 m/s).
    pub speed: f64,
    /// Gaussian image noise, standard deviation in intensity levels (0–255).
    pub noise: f64,
    /// Fraction of the frame period the shutter is open (0 = no motion blur).
    pub motion_blur: f64,
    /// Sub-frames averaged for motion blur.
    pub blur_samples: usize,
}

impl Default for SynthConfig {
    fn default() -> Self {
        SynthConfig {
            seed: 1,
            frames: 300,
            fps: 30.0,
            width: 640,
            height: 480,
            speed: 1.0,
            noise: 1.0,
            motion_blur: 0.0,
            blur_samples: 5,
        }
    }
}

impl SynthConfig {
    /// Check option ranges; errors say which option and what is allowed.
    pub fn validate(&self) -> Result<(), InvalidConfig> {
        if self.frames == 0 {
            bail!("--frames must be at least 1");
        }
        if !(1.0..=1000.0).contains(&self.fps) {
            bail!(
                "--fps {} is out of range (1–1000 Hz; VaFRIC studies 20–200)",
                self.fps
            );
        }
        if self.width < 16 || self.height < 16 || self.width > 8192 || self.height > 8192 {
            bail!(
                "resolution {}x{} is out of range (16–8192 per side)",
                self.width,
                self.height
            );
        }
        if !(self.speed > 0.0 && self.speed <= 10.0) {
            bail!("--speed {} is out of range (0 < speed ≤ 10)", self.speed);
        }
        if !(0.0..=50.0).contains(&self.noise) {
            bail!(
                "--noise {} is out of range (0–50 intensity levels)",
                self.noise
            );
        }
        if !(0.0..=1.0).contains(&self.motion_blur) {
            bail!(
                "--motion-blur {} is out of range (0–1 of the frame period)",
                self.motion_blur
            );
        }
        if self.blur_samples == 0 || self.blur_samples > 64 {
            bail!("--blur-samples must be 1–64");
        }
        Ok(())
    }

    pub fn camera(&self) -> Pinhole {
        Pinhole::scaled(self.width, self.height)
    }

    pub fn exposure(&self) -> Exposure {
        Exposure {
            shutter: self.motion_blur / self.fps,
            samples: self.blur_samples,
            noise_sigma: self.noise,
        }
    }

    /// Timestamp of frame `k`, seconds.
    pub fn stamp(&self, k: usize) -> f64 {
        k as f64 / self.fps
    }
}

/// A renderer ready to produce frames of one configuration.
pub struct Synth {
    pub config: SynthConfig,
    pub scene: Scene,
    pub trajectory: Trajectory,
}

impl Synth {
    /// Build the scene (textures) and the trajectory for `config`.
    pub fn new(config: SynthConfig) -> Result<Synth, InvalidConfig> {
        config.validate()?;
        let scene = Scene::new(config.seed);
        let trajectory = Trajectory::new(config.seed, config.speed);
        Ok(Synth {
            config,
            scene,
            trajectory,
        })
    }

    /// Render frame `k`.
    pub fn frame(&self, k: usize) -> Frame {
        let tr = &self.trajectory;
        render::render_frame(
            &self.scene,
            &self.config.camera(),
            &|t| tr.pose(t),
            self.config.stamp(k),
            &self.config.exposure(),
            self.config.seed.wrapping_mul(0x2545_F491_4F6C_DD1D) ^ k as u64,
        )
    }
}

/// Encode 8-bit RGB as PNG with fast settings (speed over size: ~3× faster
/// than the default level, files ~25 % larger).
pub fn encode_rgb_png(
    width: usize,
    height: usize,
    rgb: &[u8],
) -> Result<Vec<u8>, png::EncodingError> {
    encode_png(
        width,
        height,
        png::ColorType::Rgb,
        png::BitDepth::Eight,
        rgb,
    )
}

/// Encode depth in metres as a 16-bit PNG (value = round(m × 5000), 0 = invalid).
pub fn encode_depth_png(
    width: usize,
    height: usize,
    depth: &[f32],
) -> Result<Vec<u8>, png::EncodingError> {
    let mut be = Vec::with_capacity(depth.len() * 2);
    for &d in depth {
        let v = (d as f64 * DEPTH_FACTOR).round().clamp(0.0, 65535.0) as u16;
        be.extend_from_slice(&v.to_be_bytes());
    }
    encode_png(
        width,
        height,
        png::ColorType::Grayscale,
        png::BitDepth::Sixteen,
        &be,
    )
}

fn encode_png(
    width: usize,
    height: usize,
    colour: png::ColorType,
    depth: png::BitDepth,
    data: &[u8],
) -> Result<Vec<u8>, png::EncodingError> {
    let mut out = Vec::with_capacity(data.len() / 2);
    {
        let mut enc = png::Encoder::new(&mut out, width as u32, height as u32);
        enc.set_color(colour);
        enc.set_depth(depth);
        enc.set_compression(png::Compression::Fast);
        enc.set_filter(png::FilterType::Sub);
        let mut w = enc.write_header()?;
        w.write_image_data(data)?;
        w.finish()?;
    }
    Ok(out)
}
