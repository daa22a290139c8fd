//! The ORB vocabulary ORB-SLAM3 needs (DBoW2 text format), cached and checksummed.
//!
//! The official `ORBvoc.txt` (trained by ORB-SLAM's authors) is normally
//! downloaded from GitHub, which is not reachable from these machines. So
//! unless a vocabulary is already cached (e.g. an official one placed with
//! `evalctl vocab train --official FILE`), evalctl trains one
//! (`runners/orb_slam3/train_vocabulary.py`, inside the algorithm's own
//! environment: numpy + OpenCV's ORB): hierarchical k-majority clustering with
//! k = 10, L = 6 (L ≤ 4 degrades ORB-SLAM3 badly: it groups features 4 levels
//! above the leaves), IDF weights floored at 0.05, on synthetic frames of this
//! module's renderer plus any images the user points it at. On the real KITTI
//! frames a vocabulary trained on synthetic indoor frames only tracks as well
//! as KITTI-trained ones (ENVIRONMENT.md).
//!
//! Cache: `<cache>/vocab/ORBvoc.txt` + `ORBvoc.json` (k, L, node and word
//! counts, sha256, sources). A cached file is used only when its sha256 and
//! its parsed header match the JSON ([`VocabInfo::parse`]), so a truncated or
//! edited file is retrained instead of making ORB-SLAM3 `exit(-1)`.
//!
//! Format (ORB-SLAM3 `TemplatedVocabulary::loadFromTextFile`): line 1
//! `k L scoring weighting`; then one line per node except the root 0, the
//! node id being the line number, parents first: `parent is_leaf b0…b31 weight`.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use anyhow::{bail, Context};
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use super::{cache_root, PythonEnv};
use crate::synth::{self, SynthConfig};

/// Branching factor and depth of the default vocabulary (the official ones).
pub const K: usize = 10;
pub const L: usize = 6;

/// What a vocabulary file holds, read back from the file itself.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct VocabInfo {
    pub k: usize,
    pub levels: usize,
    pub scoring: u32,
    pub weighting: u32,
    /// Nodes except the implicit root.
    pub nodes: usize,
    /// Leaves (words).
    pub words: usize,
    /// Depth of the deepest leaf (root = 0).
    pub depth: usize,
    /// Leaves of weight 0 (ignored by ORB-SLAM3's matching).
    pub zero_weight_words: usize,
}

impl VocabInfo {
    /// Parse and check a DBoW2 text vocabulary: header limits as ORB-SLAM3's
    /// loader checks them, 35 fields per node, parents before children, at most
    /// k children per node, no leaf deeper than L. Errors name the line.
    pub fn parse(path: &Path) -> anyhow::Result<VocabInfo> {
        let text = std::fs::read_to_string(path)
            .with_context(|| format!("cannot read vocabulary {}", path.display()))?;
        let mut lines = text.split('\n');
        let head: Vec<&str> = lines.next().unwrap_or("").split_whitespace().collect();
        let num = |i: usize| -> anyhow::Result<u64> {
            head.get(i)
                .and_then(|s| s.parse().ok())
                .with_context(|| format!("{}:1: expected 'k L scoring weighting'", path.display()))
        };
        let (k, levels, scoring, weighting) = (
            num(0)? as usize,
            num(1)? as usize,
            num(2)? as u32,
            num(3)? as u32,
        );
        if !(2..=20).contains(&k) || !(1..=10).contains(&levels) || scoring > 5 || weighting > 3 {
            bail!(
                "{}:1: header {k} {levels} {scoring} {weighting} is outside DBoW2's limits",
                path.display()
            );
        }
        let mut depth = vec![0usize]; // depth of node id (root 0)
        let mut children = vec![0usize];
        let (mut words, mut zero, mut max_depth) = (0, 0, 0);
        for (i, line) in lines.enumerate() {
            let lineno = i + 2;
            if line.trim().is_empty() {
                bail!(
                    "{}:{lineno}: empty line (ORB-SLAM3 would read it as a node)",
                    path.display()
                );
            }
            let f: Vec<&str> = line.split_whitespace().collect();
            if f.len() != 35 {
                bail!(
                    "{}:{lineno}: {} fields, expected 35 (parent is_leaf 32 bytes weight)",
                    path.display(),
                    f.len()
                );
            }
            let bad = |what: &str| anyhow::anyhow!("{}:{lineno}: bad {what}", path.display());
            let parent: usize = f[0].parse().map_err(|_| bad("parent id"))?;
            let id = depth.len();
            if parent >= id {
                bail!(
                    "{}:{lineno}: parent {parent} is not an earlier node (id {id})",
                    path.display()
                );
            }
            let leaf: u32 = f[1].parse().map_err(|_| bad("leaf flag"))?;
            for b in &f[2..34] {
                b.parse::<u8>().map_err(|_| bad("descriptor byte"))?;
            }
            let w: f64 = f[34].parse().map_err(|_| bad("weight"))?;
            children[parent] += 1;
            if children[parent] > k {
                bail!(
                    "{}:{lineno}: node {parent} has more than k = {k} children",
                    path.display()
                );
            }
            let d = depth[parent] + 1;
            if d > levels {
                bail!(
                    "{}:{lineno}: node at depth {d} > L = {levels}",
                    path.display()
                );
            }
            depth.push(d);
            children.push(0);
            if leaf > 0 {
                words += 1;
                max_depth = max_depth.max(d);
                if w <= 0.0 {
                    zero += 1;
                }
            }
        }
        Ok(VocabInfo {
            k,
            levels,
            scoring,
            weighting,
            nodes: depth.len() - 1,
            words,
            depth: max_depth,
            zero_weight_words: zero,
        })
    }
}

/// `ORBvoc.json` beside the cached vocabulary.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct VocabRecord {
    pub sha256: String,
    pub info: VocabInfo,
    /// `trained` or `official`.
    pub origin: String,
    /// What it was trained on.
    pub sources: Vec<String>,
}

/// The cached vocabulary the ORB-SLAM3 runner uses by default.
pub fn default_path() -> PathBuf {
    cache_root().join("vocab/ORBvoc.txt")
}

fn record_path(vocab: &Path) -> PathBuf {
    vocab.with_extension("json")
}

fn sha256_file(p: &Path) -> anyhow::Result<String> {
    let bytes = std::fs::read(p).with_context(|| format!("cannot read {}", p.display()))?;
    Ok(hex::encode(Sha256::digest(&bytes)))
}

/// The cached vocabulary's record, if file, checksum and header agree.
pub fn cached(vocab: &Path) -> Option<VocabRecord> {
    let rec: VocabRecord =
        serde_json::from_str(&std::fs::read_to_string(record_path(vocab)).ok()?).ok()?;
    (sha256_file(vocab).ok()? == rec.sha256).then_some(rec)
}

/// Training options.
#[derive(Debug, Clone)]
pub struct TrainOptions {
    /// Synthetic frames rendered for training (several seeds, spread in time).
    pub synthetic_frames: usize,
    /// Extra images or folders of images.
    pub images: Vec<PathBuf>,
    pub k: usize,
    pub levels: usize,
    pub idf_floor: f64,
}

impl Default for TrainOptions {
    fn default() -> Self {
        TrainOptions {
            synthetic_frames: 60,
            images: Vec::new(),
            k: K,
            levels: L,
            idf_floor: 0.05,
        }
    }
}

/// Train a vocabulary into `out` (+ its JSON record) with the trainer run by
/// `env`'s interpreter. Synthetic frames come from three scenes (seeds
/// 101–103) sampled at 3 Hz, so views are diverse and never the demo's own.
pub fn train(
    env: &PythonEnv,
    out: &Path,
    opts: &TrainOptions,
    say: &dyn Fn(&str),
) -> anyhow::Result<VocabRecord> {
    let trainer = env
        .requirements
        .parent()
        .map(|d| d.join("train_vocabulary.py"))
        .context("runner folder of the environment")?;
    let tmp = tempfile::tempdir().context("temporary folder for training frames")?;
    let mut inputs: Vec<PathBuf> = Vec::new();
    let mut sources = Vec::new();
    if opts.synthetic_frames > 0 {
        let per = opts.synthetic_frames.div_ceil(3);
        say(&format!("rendering {} synthetic training frames", per * 3));
        for seed in 101..104u64 {
            let cfg = SynthConfig {
                seed,
                frames: per,
                fps: 3.0,
                noise: 1.0,
                ..SynthConfig::default()
            };
            let dir = tmp.path().join(format!("s{seed}"));
            synth::render_sequence(&cfg, &dir, &|_| {})?;
            inputs.push(dir.join("rgb"));
            sources.push(format!("synthetic seed {seed}, {per} frames at 3 Hz"));
        }
    }
    for i in &opts.images {
        if !i.exists() {
            bail!("{}: no such image or folder", i.display());
        }
        inputs.push(i.clone());
        sources.push(i.display().to_string());
    }
    if inputs.is_empty() {
        bail!("nothing to train on: give images or synthetic frames");
    }
    say(&format!(
        "training a k={} L={} vocabulary (hierarchical k-majority)",
        opts.k, opts.levels
    ));
    let raw = tmp.path().join("ORBvoc.txt");
    let output = Command::new(env.python())
        .arg(&trainer)
        .arg(&raw)
        .args(&inputs)
        .args([
            "--k",
            &opts.k.to_string(),
            "--levels",
            &opts.levels.to_string(),
        ])
        .args(["--idf-floor", &opts.idf_floor.to_string()])
        .stdin(Stdio::null())
        .output()
        .with_context(|| {
            format!(
                "cannot start {} {}",
                env.python().display(),
                trainer.display()
            )
        })?;
    if !output.status.success() {
        bail!(
            "vocabulary training failed ({}):\n{}",
            output.status,
            String::from_utf8_lossy(&output.stderr)
        );
    }
    install(&raw, out, "trained", sources)
}

/// Check `src` and copy it into place as `out` with its record.
pub fn install(
    src: &Path,
    out: &Path,
    origin: &str,
    sources: Vec<String>,
) -> anyhow::Result<VocabRecord> {
    let info = VocabInfo::parse(src)?;
    let bytes = std::fs::read(src).with_context(|| format!("cannot read {}", src.display()))?;
    let rec = VocabRecord {
        sha256: hex::encode(Sha256::digest(&bytes)),
        info,
        origin: origin.into(),
        sources,
    };
    crate::fsutil::write_atomic(out, &bytes)?;
    crate::fsutil::write_json_atomic(&record_path(out), &rec)?;
    Ok(rec)
}

/// Make sure the default vocabulary exists and is intact; train it if not.
pub fn ensure(env: &PythonEnv, say: &dyn Fn(&str)) -> anyhow::Result<PathBuf> {
    let path = default_path();
    if cached(&path).is_some() {
        return Ok(path);
    }
    let dir = path.parent().unwrap_or(Path::new("."));
    let _lock = super::lock(&dir.join("ORBvoc.lock"))?;
    if cached(&path).is_none() {
        say("no ORB vocabulary cached (the official one is not reachable): training one");
        train(env, &path, &TrainOptions::default(), say)?;
    }
    Ok(path)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn node(parent: usize, leaf: bool, w: f64) -> String {
        format!("{parent} {} {} {w}", leaf as u8, vec!["7"; 32].join(" "))
    }

    #[test]
    fn parses_a_small_tree_and_rejects_broken_ones() {
        let d = tempfile::tempdir().expect("tempdir");
        let p = d.path().join("v.txt");
        // root → 1, 2 (inner) → leaves 3, 4 under 1 and 5 under 2
        let text = [
            "3 2  0 0".to_string(),
            node(0, false, 0.0),
            node(0, false, 0.0),
            node(1, true, 0.5),
            node(1, true, 0.0),
            node(2, true, 1.0),
        ]
        .join("\n");
        std::fs::write(&p, &text).expect("write");
        let info = VocabInfo::parse(&p).expect("parse");
        assert_eq!(
            (info.k, info.levels, info.nodes, info.words, info.depth),
            (3, 2, 5, 3, 2)
        );
        assert_eq!(info.zero_weight_words, 1);
        std::fs::write(&p, format!("{text}\n")).expect("write");
        let e = VocabInfo::parse(&p).expect_err("trailing newline");
        assert!(e.to_string().contains(":7:"), "{e}");
        std::fs::write(&p, ["3 2  0 0".to_string(), node(1, true, 1.0)].join("\n")).expect("write");
        assert!(VocabInfo::parse(&p).is_err(), "forward parent");
        std::fs::write(&p, "30 2 0 0\n").expect("write");
        assert!(VocabInfo::parse(&p).is_err(), "k > 20");
    }
}
