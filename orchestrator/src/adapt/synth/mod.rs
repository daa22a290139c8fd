//! Synthetic sequences: the room of the `synthscene` crate, written as a sequence.
//!
//! The built-in default dataset and the fixture factory for tests. In the
//! spirit of ICL-NUIM (Handa et al., ICRA 2014) and VaFRIC (Handa et al.,
//! ECCV 2012: "is a higher frame rate always better?"), we render, in Rust, a
//! closed room of textured planes with a few boxes ([`scene`]), seen by a
//! pinhole camera ([`render::Pinhole`]) moving along a smooth trajectory with
//! translation ([`trajectory`]), and write the canonical sequence layout
//! (docs/design.md) that every runner reads:
//!
//! ```text
//! rgb/000000.png …   8-bit RGB        rgb.txt      "timestamp rgb/000000.png"
//! depth/000000.png … 16-bit, 5000/m   depth.txt    "timestamp depth/000000.png"
//! groundtruth.txt    TUM, camera-to-world, same clock as the frames (exact)
//! calibration.yaml   pinhole intrinsics, fps, depth factor
//! sequence.json      provenance: generator, version, seed, every option
//! ```
//!
//! Output is a pure function of [`SynthConfig`] (seed included): textures,
//! trajectory phases and noise are drawn from seeded ChaCha8 streams and the
//! pixels do not depend on the number of threads. The sequence is written to
//! `<out>.partial/` and renamed into place when complete, so an interrupted
//! run (Ctrl-C) never leaves a sequence that looks finished.
//!
//! Frame `k` is at `t_k = k / fps` seconds. Ground truth is sampled at the same
//! timestamps, at the centre of the exposure (motion blur is symmetric about it).

pub use synthscene::{
    encode_depth_png, encode_rgb_png, render, scene, texture, trajectory, InvalidConfig, Synth,
    SynthConfig, DEPTH_FACTOR, GENERATOR_VERSION,
};

use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{bail, Context};
use rayon::prelude::*;
use serde::Serialize;

use crate::adapt::canonical::{adapter_version, Calibration, SequenceMeta};
use crate::adapt::input::{AdaptError, AdaptInput, Adapted};
use crate::fsutil::{write_atomic, write_json_atomic};
use crate::manifest::datasets::DatasetKind;
use sha2::{Digest, Sha256};

/// The canonical calibration of a configuration (schema of [`Calibration`]).
pub fn calibration(config: &SynthConfig) -> Calibration {
    let cam = config.camera();
    Calibration {
        schema: 1,
        camera_model: "pinhole".into(),
        width: cam.width as u32,
        height: cam.height as u32,
        fx: cam.fx,
        fy: cam.fy,
        cx: cam.cx,
        cy: cam.cy,
        distortion_model: "radtan".into(),
        k1: 0.0,
        k2: 0.0,
        p1: 0.0,
        p2: 0.0,
        k3: 0.0,
        k4: None,
        fps: config.fps,
        depth_factor: Some(DEPTH_FACTOR),
        color: "rgb".into(),
    }
}

/// What the renderer wrote, besides the files.
#[derive(Debug, Clone, Serialize)]
pub struct Rendered {
    pub frames: usize,
    /// Last − first frame timestamp, seconds.
    pub duration: f64,
    /// Length of the ground-truth path, metres.
    pub path_length: f64,
    /// sha256 of the generator version and configuration: the sequence's identity.
    pub content_sha256: String,
    pub seconds: f64,
}

/// `synth.json`: the generator, its configuration and the scene's markers
/// (3D points of known colour, for geometric tests).
#[derive(Debug, Serialize)]
struct SynthInfo<'a> {
    generator: &'a str,
    generator_version: &'a str,
    config: &'a SynthConfig,
    markers: &'a [scene::Marker],
    path_length: f64,
}

/// sha256 of generator version + configuration (the output is a function of both).
pub fn content_sha256(config: &SynthConfig) -> String {
    let json = serde_json::to_string(config).unwrap_or_default();
    hex::encode(Sha256::digest(
        format!("evalctl synth {GENERATOR_VERSION}\n{json}").as_bytes(),
    ))
}

/// Render frames, lists and ground truth of `config` into the existing folder
/// `dir` (rgb/, depth/, rgb.txt, depth.txt, groundtruth.txt, synth.json).
/// `progress(done)` is called after each frame. Used by the `synthetic`
/// dataset adapter, which writes calibration.yaml and sequence.json itself.
pub fn render_sequence(
    config: &SynthConfig,
    dir: &Path,
    progress: &(dyn Fn(usize) + Sync),
) -> anyhow::Result<Rendered> {
    let start = Instant::now();
    for sub in ["rgb", "depth"] {
        std::fs::create_dir_all(dir.join(sub))
            .with_context(|| format!("cannot create {}", dir.join(sub).display()))?;
    }
    let synth = Synth::new(config.clone())?;
    let cam = config.camera();
    let done = std::sync::atomic::AtomicUsize::new(0);
    (0..config.frames)
        .into_par_iter()
        .try_for_each(|k| -> anyhow::Result<()> {
            let f = synth.frame(k);
            let name = format!("{k:06}.png");
            let rgb = encode_rgb_png(cam.width, cam.height, &f.rgb)?;
            let depth = encode_depth_png(cam.width, cam.height, &f.depth)?;
            for (sub, bytes) in [("rgb", rgb), ("depth", depth)] {
                let p = dir.join(sub).join(&name);
                write_atomic(&p, &bytes)
                    .with_context(|| format!("cannot write {}", p.display()))?;
            }
            let n = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
            progress(n);
            Ok(())
        })?;

    let mut rgb_txt = String::new();
    let mut depth_txt = String::new();
    let mut gt = String::new();
    let mut path_length = 0.0;
    let mut prev: Option<nalgebra::Vector3<f64>> = None;
    for k in 0..config.frames {
        let t = config.stamp(k);
        let pose = synth.trajectory.pose(t);
        let q = pose.quaternion();
        let p = pose.position;
        if let Some(pp) = prev {
            path_length += (p - pp).norm();
        }
        prev = Some(p);
        rgb_txt.push_str(&format!("{t:.6} rgb/{k:06}.png\n"));
        depth_txt.push_str(&format!("{t:.6} depth/{k:06}.png\n"));
        gt.push_str(&format!(
            "{t:.6} {:.9} {:.9} {:.9} {:.9} {:.9} {:.9} {:.9}\n",
            p.x, p.y, p.z, q.i, q.j, q.k, q.w
        ));
    }
    write_atomic(&dir.join("rgb.txt"), rgb_txt.as_bytes())?;
    write_atomic(&dir.join("depth.txt"), depth_txt.as_bytes())?;
    write_atomic(&dir.join("groundtruth.txt"), gt.as_bytes())?;
    write_json_atomic(
        &dir.join("synth.json"),
        &SynthInfo {
            generator: "evalctl synth",
            generator_version: GENERATOR_VERSION,
            config,
            markers: &synth.scene.markers,
            path_length,
        },
    )?;
    Ok(Rendered {
        frames: config.frames,
        duration: config.stamp(config.frames - 1),
        path_length,
        content_sha256: content_sha256(config),
        seconds: start.elapsed().as_secs_f64(),
    })
}

/// The `synthetic` dataset adapter: the sequence's `params` (a [`SynthConfig`]
/// mapping; omitted keys take their defaults) rendered into `input.out`.
pub fn adapt(input: &AdaptInput<'_>) -> Result<Adapted, AdaptError> {
    let name = format!("{}/{}", input.dataset_name, input.sequence.name);
    let params = input
        .sequence
        .params
        .clone()
        .unwrap_or(serde_json::Value::Null);
    let params = if params.is_null() {
        serde_json::json!({})
    } else {
        params
    };
    let config: SynthConfig = serde_json::from_value(params).map_err(|e| {
        AdaptError::Other(format!(
            "{name}: params: {e} (keys: see `evalctl synth --help`)"
        ))
    })?;
    config
        .validate()
        .map_err(|e| AdaptError::Other(format!("{name}: params: {e}")))?;
    let r = render_sequence(&config, input.out, &|_| {})
        .map_err(|e| AdaptError::Other(format!("{name}: rendering failed: {e:#}")))?;
    Ok(Adapted {
        calibration: calibration(&config),
        frames: r.frames,
        duration: r.duration,
        has_depth: true,
        has_groundtruth: true,
        groundtruth_frame: "camera".into(),
        extrinsics: None,
        conventions: None,
        notes: vec![format!(
            "rendered by evalctl synth {GENERATOR_VERSION} (seed {}, {} frames at {} Hz), path {:.3} m",
            config.seed, config.frames, config.fps, r.path_length
        )],
        content_sha256: Some(r.content_sha256),
    })
}

/// Canonical name of the sequence for a configuration, e.g. `room_s1_300f_30hz`.
pub fn sequence_name(c: &SynthConfig) -> String {
    format!("room_s{}_{}f_{}hz", c.seed, c.frames, c.fps)
}

/// Render the whole sequence of `config` into `out` in the canonical layout,
/// calibration.yaml and sequence.json included (`evalctl synth`). `out` must
/// not exist, or is replaced when `force`. Written into `<out>.partial/` and
/// renamed into place when complete.
pub fn generate(
    config: &SynthConfig,
    out: &Path,
    force: bool,
    progress: &(dyn Fn(usize) + Sync),
) -> anyhow::Result<Rendered> {
    if out.exists() {
        if !force {
            bail!(
                "{} already exists (use --force to replace it)",
                out.display()
            );
        }
        std::fs::remove_dir_all(out).with_context(|| format!("cannot remove {}", out.display()))?;
    }
    let mut partial = out.as_os_str().to_owned();
    partial.push(".partial");
    let partial = PathBuf::from(partial);
    if partial.exists() {
        std::fs::remove_dir_all(&partial)
            .with_context(|| format!("cannot remove stale {}", partial.display()))?;
    }
    let r = render_sequence(config, &partial, progress)?;
    write_atomic(
        &partial.join("calibration.yaml"),
        calibration(config).to_yaml().as_bytes(),
    )?;
    let seq = out
        .file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| sequence_name(config));
    let meta = SequenceMeta {
        schema: 1,
        dataset: "synthetic".into(),
        sequence: seq,
        kind: DatasetKind::Synthetic,
        adapter_version: adapter_version(DatasetKind::Synthetic),
        tags: vec!["synthetic".into()],
        source_url: None,
        sha256: r.content_sha256.clone(),
        sources: Vec::new(),
        frames: r.frames,
        duration: r.duration,
        has_depth: true,
        has_groundtruth: true,
        groundtruth_frame: "camera".into(),
        extrinsics: None,
        conventions: None,
        notes: vec![format!(
            "rendered by evalctl synth {GENERATOR_VERSION}, path {:.3} m",
            r.path_length
        )],
    };
    write_json_atomic(&partial.join("sequence.json"), &meta)?;
    std::fs::rename(&partial, out)
        .with_context(|| format!("cannot move {} to {}", partial.display(), out.display()))?;
    Ok(r)
}

/// Benchmark figures, milliseconds per frame on one thread: wall clock and
/// the thread's own CPU time (the latter does not grow when other processes
/// share the cores, so it is the figure to compare with the 30 ms target).
#[derive(Debug, Clone, Copy)]
pub struct Bench {
    pub scene_build_s: f64,
    pub render_ms: f64,
    pub render_cpu_ms: f64,
    pub encode_ms: f64,
    pub encode_cpu_ms: f64,
}

/// CPU time consumed by the calling thread, seconds.
fn thread_cpu_s() -> f64 {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: clock_gettime writes into the timespec we own.
    let rc = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    if rc != 0 {
        return 0.0;
    }
    ts.tv_sec as f64 + ts.tv_nsec as f64 * 1e-9
}

/// Render `frames` frames of `config` on a one-thread pool and time render
/// and PNG encoding separately (the target: ≤ 30 ms per 640×480 frame).
pub fn bench(config: &SynthConfig, frames: usize) -> anyhow::Result<Bench> {
    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build()?;
    pool.install(|| {
        let t0 = Instant::now();
        let synth = Synth::new(config.clone())?;
        let scene_build_s = t0.elapsed().as_secs_f64();
        let cam = config.camera();
        let (mut render, mut encode, mut render_cpu, mut encode_cpu) = (0.0, 0.0, 0.0, 0.0);
        let mut sink = std::io::sink();
        for k in 0..frames.max(1) {
            let (t, c) = (Instant::now(), thread_cpu_s());
            let f = synth.frame(k);
            render += t.elapsed().as_secs_f64();
            render_cpu += thread_cpu_s() - c;
            let (t, c) = (Instant::now(), thread_cpu_s());
            sink.write_all(&encode_rgb_png(cam.width, cam.height, &f.rgb)?)?;
            sink.write_all(&encode_depth_png(cam.width, cam.height, &f.depth)?)?;
            encode += t.elapsed().as_secs_f64();
            encode_cpu += thread_cpu_s() - c;
        }
        let n = frames.max(1) as f64 / 1e3;
        Ok(Bench {
            scene_build_s,
            render_ms: render / n,
            render_cpu_ms: render_cpu / n,
            encode_ms: encode / n,
            encode_cpu_ms: encode_cpu / n,
        })
    })
}
