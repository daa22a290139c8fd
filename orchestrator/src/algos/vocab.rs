//! The ORB vocabulary ORB-SLAM3 needs (DBoW2 text format), cached and checksummed.
//!
//! Where it comes from ([`VocabSource`], `EVALCTL_VOCAB_SOURCE` or `--vocab`):
//!
//! - **official** — the `orb_vocabulary` asset of the algorithm in
//!   `algorithms.yaml` (`ORBvoc.txt.tar.gz` of the ORB-SLAM3 repository, a
//!   mirror in ORB-SLAM2's), fetched like a dataset archive through
//!   [`crate::fetch::asset`] (the `--mirror` first, then the URLs in order, resumable, sha256 from the
//!   manifest or trust on first use in `algorithms.lock` beside it; a mismatch
//!   is discarded before anything reaches the cache), with a 5 s connect
//!   timeout so an offline machine gives up within seconds; extracted as
//!   untrusted input ([`crate::archive`]), checked with [`VocabInfo::parse`]
//!   against the asset's `expect` (k = 10, L = 6);
//! - **trained** — `runners/orb_slam3/train_vocabulary.py` inside the
//!   algorithm's own environment (numpy + OpenCV's ORB): hierarchical
//!   k-majority clustering with k = 10, L = 6 (L ≤ 4 degrades ORB-SLAM3 badly:
//!   it groups features 4 levels above the leaves), IDF weights floored at
//!   0.05, on synthetic frames of this crate's renderer plus any images the
//!   user points it at. On the real KITTI frames a vocabulary trained on
//!   synthetic indoor frames only tracks as well as KITTI-trained ones
//!   (docs/benchmarks.md, the demo on KITTI);
//! - **auto** (default) — a cached vocabulary of either origin; else the
//!   official one; if that cannot be fetched, one line says why and one is
//!   trained.
//!
//! Cache: `<cache>/vocab/ORBvoc.txt` + `ORBvoc.json` ([`VocabRecord`]: k, L,
//! node and word counts, sha256, origin — official URL and archive sha256, or
//! training parameters and sources — and why the official one was not used).
//! Downloads stay in `<cache>/vocab/downloads/` (re-verified when reused). A
//! cached file is used only when its sha256 and its parsed header match the
//! record, so a truncated or edited file is replaced instead of making
//! ORB-SLAM3 `exit(-1)`.
//!
//! Which file a run used is part of its identity: [`runner_vocabulary`]
//! resolves the file the runner will read exactly as the runner does, and the
//! planner folds its sha256 into the run's build identity (so into the run key
//! and `run.json`): results made with different vocabularies never share a
//! run directory.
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
use crate::adapt::synth::{self, SynthConfig};
use crate::manifest::algorithms::Asset;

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
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VocabRecord {
    /// sha256 of the vocabulary file itself.
    pub sha256: String,
    pub info: VocabInfo,
    /// `trained` or `official`.
    pub origin: String,
    /// What it was trained on, or where the official file came from.
    pub sources: Vec<String>,
    /// Official: the mirror it was downloaded from.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub url: Option<String>,
    /// Official: sha256 of the downloaded archive (as verified / locked).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub archive_sha256: Option<String>,
    /// Trained: the training parameters.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub training: Option<TrainParams>,
    /// Trained in `auto` mode: why the official vocabulary was not used.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fallback_reason: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub created_at: Option<String>,
}

/// The parameters a vocabulary was trained with (recorded in its record).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrainParams {
    pub k: usize,
    pub levels: usize,
    pub idf_floor: f64,
    pub synthetic_frames: usize,
    pub images: Vec<String>,
}

impl VocabRecord {
    /// One line for people: origin, where from / how, and the digests.
    pub fn describe(&self) -> String {
        let shape = format!(
            "k={} L={} {} words",
            self.info.k, self.info.levels, self.info.words
        );
        match self.origin.as_str() {
            "official" => format!(
                "official ORBvoc.txt ({shape}) from {}{}, sha256 {}",
                self.url
                    .clone()
                    .or_else(|| self.sources.first().cloned())
                    .unwrap_or_else(|| "?".into()),
                self.archive_sha256
                    .as_ref()
                    .map(|a| format!(" (archive sha256 {a})"))
                    .unwrap_or_default(),
                self.sha256
            ),
            _ => {
                let how = match &self.training {
                    Some(t) => format!(
                        "hierarchical k-majority, k={} L={} IDF floor {}, {} synthetic frames{}",
                        t.k,
                        t.levels,
                        t.idf_floor,
                        t.synthetic_frames,
                        if t.images.is_empty() {
                            String::new()
                        } else {
                            format!(" + {}", t.images.join(", "))
                        }
                    ),
                    None => self.sources.join("; "),
                };
                format!(
                    "trained ({shape}; {how}), sha256 {}{}",
                    self.sha256,
                    self.fallback_reason
                        .as_ref()
                        .map(|r| format!("; official not used: {r}"))
                        .unwrap_or_default()
                )
            }
        }
    }
}

/// Where the vocabulary comes from (`EVALCTL_VOCAB_SOURCE`, `--vocab`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum VocabSource {
    /// A cached one of either origin; else official; else trained.
    #[default]
    Auto,
    /// Only the official asset (fetched when the cached one is not official).
    Official,
    /// Only a trained one; the official asset is never fetched.
    Trained,
}

impl VocabSource {
    pub fn as_str(&self) -> &'static str {
        match self {
            VocabSource::Auto => "auto",
            VocabSource::Official => "official",
            VocabSource::Trained => "trained",
        }
    }

    /// Does a cached vocabulary of this origin satisfy the source?
    fn accepts(&self, origin: &str) -> bool {
        match self {
            VocabSource::Auto => true,
            VocabSource::Official => origin == "official",
            VocabSource::Trained => origin == "trained",
        }
    }
}

/// The environment variable's spelling: clap's (`--vocab`), and empty = auto.
impl std::str::FromStr for VocabSource {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s.trim() {
            "" => Ok(VocabSource::Auto),
            v => <Self as clap::ValueEnum>::from_str(v, false).map_err(|_| {
                format!("{v:?} is not a vocabulary source (auto, official or trained)")
            }),
        }
    }
}

static SOURCE_OVERRIDE: std::sync::OnceLock<VocabSource> = std::sync::OnceLock::new();

/// Set the source for this process (the CLI's `--vocab`); wins over the
/// environment. Only the first call counts.
pub fn set_source(s: VocabSource) {
    let _ = SOURCE_OVERRIDE.set(s);
}

/// The source in effect: `--vocab`, else `$EVALCTL_VOCAB_SOURCE`, else auto.
pub fn source() -> anyhow::Result<VocabSource> {
    if let Some(s) = SOURCE_OVERRIDE.get() {
        return Ok(*s);
    }
    match std::env::var("EVALCTL_VOCAB_SOURCE") {
        Ok(v) => v
            .parse()
            .map_err(|e| anyhow::anyhow!("EVALCTL_VOCAB_SOURCE: {e}")),
        Err(_) => Ok(VocabSource::Auto),
    }
}

/// The cached vocabulary the ORB-SLAM3 runner uses by default.
pub fn default_path() -> PathBuf {
    cache_root().join("vocab/ORBvoc.txt")
}

/// The vocabulary file the ORB-SLAM3 runner will read, resolved as the runner
/// resolves it (runners/orb_slam3/run): the `vocabulary` parameter, else
/// `EVALCTL_ORB_VOCAB` from the invocation's environment or else evalctl's own
/// (which the runner inherits), else [`default_path`].
pub fn runner_vocabulary(
    parameters: &std::collections::BTreeMap<String, serde_json::Value>,
    invocation_env: &std::collections::BTreeMap<String, String>,
) -> PathBuf {
    if let Some(p) = parameters
        .get("vocabulary")
        .and_then(|v| v.as_str())
        .filter(|s| !s.is_empty())
    {
        return PathBuf::from(p);
    }
    if let Some(p) = invocation_env
        .get("EVALCTL_ORB_VOCAB")
        .filter(|s| !s.is_empty())
    {
        return PathBuf::from(p);
    }
    match std::env::var_os("EVALCTL_ORB_VOCAB") {
        Some(p) if !p.is_empty() => PathBuf::from(p),
        _ => default_path(),
    }
}

fn record_path(vocab: &Path) -> PathBuf {
    vocab.with_extension("json")
}

/// sha256 of a file, remembered per process by (path, length, mtime): a plan
/// of many runs, or `cached` after `prepare`, hashes a 145 MB official
/// vocabulary once, not once per call.
pub fn sha256_file(p: &Path) -> anyhow::Result<String> {
    use std::collections::HashMap;
    use std::sync::Mutex;
    type Key = (PathBuf, u64, Option<std::time::SystemTime>);
    static MEMO: Mutex<Option<HashMap<Key, String>>> = Mutex::new(None);
    let meta = std::fs::metadata(p).with_context(|| format!("cannot read {}", p.display()))?;
    let key: Key = (p.to_path_buf(), meta.len(), meta.modified().ok());
    if let Ok(m) = MEMO.lock() {
        if let Some(d) = m.as_ref().and_then(|m| m.get(&key)) {
            return Ok(d.clone());
        }
    }
    let digest = crate::fetch::hash::hash_file(p, None)
        .with_context(|| format!("cannot read {}", p.display()))?
        .0
        .finish_hex();
    if let Ok(mut m) = MEMO.lock() {
        m.get_or_insert_with(HashMap::new)
            .insert(key, digest.clone());
    }
    Ok(digest)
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
    // Ctrl-C / SIGTERM stop the training cleanly (temporary folder removed,
    // nothing installed, exit 130) instead of killing evalctl mid-way.
    crate::signals::install_interrupt_handler();
    let _restore = RestoreSignals;
    let stopped = || {
        crate::signals::Interrupted(
            "vocabulary training stopped, nothing installed; run the same command again".into(),
        )
    };
    let tmp = tempfile::tempdir().context("temporary folder for training frames")?;
    let mut inputs: Vec<PathBuf> = Vec::new();
    let mut sources = Vec::new();
    if opts.synthetic_frames > 0 {
        say(&format!(
            "rendering {} synthetic training frames",
            opts.synthetic_frames
        ));
        for (seed, per) in (101..104u64).zip(frames_per_room(opts.synthetic_frames)) {
            if per == 0 {
                continue;
            }
            let cfg = SynthConfig {
                seed,
                frames: per,
                fps: 3.0,
                noise: 1.0,
                ..SynthConfig::default()
            };
            let dir = tmp.path().join(format!("s{seed}"));
            synth::render_sequence(&cfg, &dir, &|_| {})?;
            if crate::signals::interrupted() {
                return Err(stopped().into());
            }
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
    let mut cmd = Command::new(env.python());
    cmd.arg(&trainer)
        .arg(&raw)
        .args(&inputs)
        .args([
            "--k",
            &opts.k.to_string(),
            "--levels",
            &opts.levels.to_string(),
        ])
        .args(["--idf-floor", &opts.idf_floor.to_string()]);
    let output = output_interruptible(&mut cmd, stopped)?;
    if !output.status.success() {
        bail!(
            "vocabulary training failed ({}):\n{}",
            output.status,
            String::from_utf8_lossy(&output.stderr)
        );
    }
    let mut rec = record_for(&raw, "trained", sources)?;
    rec.training = Some(TrainParams {
        k: opts.k,
        levels: opts.levels,
        idf_floor: opts.idf_floor,
        synthetic_frames: opts.synthetic_frames,
        images: opts
            .images
            .iter()
            .map(|i| i.display().to_string())
            .collect(),
    });
    put(&raw, out, &rec)?;
    Ok(rec)
}

/// Training frames of each of the three synthetic rooms: `n` in all, the
/// first rooms taking one more when `n` is not a multiple of 3.
fn frames_per_room(n: usize) -> [usize; 3] {
    [0, 1, 2].map(|i| n / 3 + usize::from(i < n % 3))
}

/// `cmd.output()` that honours Ctrl-C / SIGTERM once the caller installed
/// [`crate::signals::install_interrupt_handler`]: the child (in its own process
/// group, so the terminal's SIGINT reaches only evalctl) gets SIGTERM, then
/// SIGKILL after 2 s, and `stopped()` is returned — the callers' temporary
/// folders are removed on the way out and nothing is installed.
fn output_interruptible(
    cmd: &mut Command,
    stopped: impl Fn() -> crate::signals::Interrupted,
) -> anyhow::Result<std::process::Output> {
    use std::io::Read;
    use std::os::unix::process::CommandExt;
    use std::time::{Duration, Instant};

    let mut child = cmd
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .process_group(0)
        .spawn()
        .with_context(|| format!("cannot start {:?}", cmd.get_program()))?;
    // Drain both pipes on threads so a chatty child never blocks on a full pipe.
    let drain = |p: Option<Box<dyn Read + Send>>| {
        std::thread::spawn(move || {
            let mut buf = Vec::new();
            if let Some(mut p) = p {
                let _ = p.read_to_end(&mut buf);
            }
            buf
        })
    };
    let out = drain(
        child
            .stdout
            .take()
            .map(|p| Box::new(p) as Box<dyn Read + Send>),
    );
    let err = drain(
        child
            .stderr
            .take()
            .map(|p| Box::new(p) as Box<dyn Read + Send>),
    );
    let mut term_sent: Option<Instant> = None;
    let status = loop {
        if let Some(st) = child.try_wait()? {
            break st;
        }
        if crate::signals::interrupted() {
            let pgid = nix::unistd::Pid::from_raw(-(child.id() as i32));
            match term_sent {
                None => {
                    let _ = nix::sys::signal::kill(pgid, nix::sys::signal::Signal::SIGTERM);
                    term_sent = Some(Instant::now());
                }
                Some(t) if t.elapsed() > Duration::from_secs(2) => {
                    let _ = nix::sys::signal::kill(pgid, nix::sys::signal::Signal::SIGKILL);
                }
                Some(_) => {}
            }
        }
        std::thread::sleep(Duration::from_millis(50));
    };
    let (stdout, stderr) = (
        out.join().unwrap_or_default(),
        err.join().unwrap_or_default(),
    );
    if term_sent.is_some() {
        return Err(stopped().into());
    }
    Ok(std::process::Output {
        status,
        stdout,
        stderr,
    })
}

/// Restores the default SIGINT/SIGTERM dispositions when dropped.
struct RestoreSignals;

impl Drop for RestoreSignals {
    fn drop(&mut self) {
        crate::signals::restore_default_signals();
    }
}

/// Parse `src` and describe it (no copy yet).
fn record_for(src: &Path, origin: &str, sources: Vec<String>) -> anyhow::Result<VocabRecord> {
    let info = VocabInfo::parse(src)?;
    Ok(VocabRecord {
        sha256: sha256_file(src)?,
        info,
        origin: origin.into(),
        sources,
        url: None,
        archive_sha256: None,
        training: None,
        fallback_reason: None,
        created_at: Some(chrono::Utc::now().to_rfc3339()),
    })
}

/// Copy `src` into place as `out`, then its record (a reader that finds the
/// record finds the file it describes; a file without a matching record is
/// never used).
fn put(src: &Path, out: &Path, rec: &VocabRecord) -> anyhow::Result<()> {
    let bytes = std::fs::read(src).with_context(|| format!("cannot read {}", src.display()))?;
    if hex::encode(Sha256::digest(&bytes)) != rec.sha256 {
        bail!("{} changed while it was being installed", src.display());
    }
    let _ = std::fs::remove_file(record_path(out));
    crate::fsutil::write_atomic(out, &bytes)?;
    crate::fsutil::write_json_atomic(&record_path(out), rec)?;
    Ok(())
}

/// Check `src` and copy it into place as `out` with its record.
pub fn install(
    src: &Path,
    out: &Path,
    origin: &str,
    sources: Vec<String>,
) -> anyhow::Result<VocabRecord> {
    let rec = record_for(src, origin, sources)?;
    put(src, out, &rec)?;
    Ok(rec)
}

pub use crate::fetch::asset::FetchSettings;

// The lock file's place is the manifest's business; re-exported for existing callers.
pub use crate::manifest::algorithms::lock_path_for;

/// A short one-line reason from a fetch error: per mirror the last error
/// without the URL repeated, mirrors with the same reason grouped.
fn one_line(e: &anyhow::Error) -> String {
    if let Some(crate::fetch::FetchError::AllMirrorsFailed { failures, .. }) =
        e.downcast_ref::<crate::fetch::FetchError>()
    {
        if !failures.is_empty() {
            let mut groups: Vec<(String, Vec<&str>)> = Vec::new();
            for f in failures {
                let r = short_reason(&f.reason, &f.url);
                match groups.iter_mut().find(|(g, _)| *g == r) {
                    Some((_, urls)) => urls.push(&f.url),
                    None => groups.push((r, vec![&f.url])),
                }
            }
            return groups
                .iter()
                .map(|(r, urls)| format!("{}: {r}", urls.join(", ")))
                .collect::<Vec<_>>()
                .join("; ");
        }
    }
    format!("{e:#}").replace('\n', " ")
}

/// `gave up after 2 attempts …; last error: request failed: error sending
/// request for url (URL): client error (Connect): dns error: …` → `client
/// error (Connect): dns error: …`.
fn short_reason(reason: &str, url: &str) -> String {
    let r = reason.rsplit("last error: ").next().unwrap_or(reason);
    let r = r.strip_prefix("request failed: ").unwrap_or(r);
    let sending = format!("error sending request for url ({url}): ");
    r.strip_prefix(sending.as_str()).unwrap_or(r).to_string()
}

/// Download the official vocabulary `asset` (verified against the manifest or
/// the lock), extract its member safely, check it and install it as `out`.
/// Nothing reaches `out` unless every check passed.
pub fn fetch_official(
    asset: &Asset,
    out: &Path,
    settings: &FetchSettings,
    say: &dyn Fn(&str),
) -> anyhow::Result<VocabRecord> {
    let dl = asset.download();
    let dir = out.parent().unwrap_or(Path::new("."));
    let dest = dir.join("downloads").join(dl.cache_name());
    let key = asset.lock_key();
    say(&format!(
        "fetching the official ORB vocabulary ({})",
        dl.urls.join(", ")
    ));
    let describe = crate::fetch::asset::Describe {
        label: "ORBvoc.txt.tar.gz",
        update_hint: "evalctl vocab fetch --update-lock",
        what: "the official vocabulary download",
    };
    let (rec, _) =
        crate::fetch::asset::fetch_checked(&dl, &key, &dest, settings, &describe, |f, url| {
            check_official(asset, f, url, dir, out)
        })?;
    Ok(rec)
}

/// Extract, check and install a verified download of the official asset.
fn check_official(
    asset: &Asset,
    fetched: &crate::fetch::Fetched,
    url: Option<String>,
    dir: &Path,
    out: &Path,
) -> anyhow::Result<VocabRecord> {
    let dl = asset.download();
    // Extract the member into a scratch folder beside the cache.
    let scratch = tempfile::Builder::new()
        .prefix(".official-")
        .tempdir_in(dir)
        .with_context(|| format!("cannot create a folder in {}", dir.display()))?;
    let file = match &asset.member {
        Some(m) => {
            let x = scratch.path().join("x");
            crate::archive::extract(
                &fetched.path,
                &x,
                std::slice::from_ref(m),
                &crate::archive::Limits::default(),
            )
            .map_err(|e| anyhow::anyhow!("{}: {e}", fetched.path.display()))?;
            let f = x.join(m);
            if !f.is_file() {
                bail!(
                    "{} ({}) has no member {m:?}",
                    fetched.path.display(),
                    fetched.url.as_deref().unwrap_or("cached download")
                );
            }
            f
        }
        None => fetched.path.clone(),
    };
    let mut rec = record_for(&file, "official", dl.urls.clone())
        .with_context(|| format!("the official vocabulary from {}", fetched.path.display()))?;
    if let Some(e) = asset.expect {
        let i = &rec.info;
        if i.k != e.k || i.levels != e.levels || e.nodes.is_some_and(|n| n != i.nodes) {
            bail!(
                "the official vocabulary has k={} L={} and {} nodes, the manifest expects \
                 k={} L={}{}",
                i.k,
                i.levels,
                i.nodes,
                e.k,
                e.levels,
                e.nodes
                    .map(|n| format!(" and {n} nodes"))
                    .unwrap_or_default()
            );
        }
    }
    rec.url = url;
    rec.archive_sha256 = Some(fetched.sha256.clone());
    put(&file, out, &rec)?;
    Ok(rec)
}

/// What [`ensure_vocabulary`] will do, decided from the cache and the source.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Plan {
    /// The cached vocabulary satisfies the source.
    UseCached,
    /// Fetch the official asset; on failure train (`fallback`) or fail.
    Fetch { fallback: bool },
    /// Train, for this reason.
    Train { reason: String },
}

/// The decision, without side effects.
pub fn plan(cached: Option<&VocabRecord>, source: VocabSource, has_asset: bool) -> Plan {
    if cached.is_some_and(|r| source.accepts(&r.origin)) {
        return Plan::UseCached;
    }
    match (source, has_asset) {
        (VocabSource::Trained, _) => Plan::Train {
            reason: "the vocabulary source is `trained`".into(),
        },
        (_, true) => Plan::Fetch {
            fallback: source == VocabSource::Auto,
        },
        (VocabSource::Official, false) => Plan::Fetch { fallback: false },
        (VocabSource::Auto, false) => Plan::Train {
            reason: "the manifest declares no official vocabulary asset".into(),
        },
    }
}

/// Make sure `out` holds a vocabulary the source accepts: the cached one, the
/// official asset, or (source `trained`, or `auto` when the asset cannot be
/// fetched) one trained with `train_opts` in `env`. Serialised between
/// processes by a lock beside `out`.
pub fn ensure_vocabulary(
    env: Option<&PythonEnv>,
    asset: Option<&Asset>,
    out: &Path,
    source: VocabSource,
    settings: &FetchSettings,
    train_opts: &TrainOptions,
    say: &dyn Fn(&str),
) -> anyhow::Result<VocabRecord> {
    if let Some(r) = cached(out).filter(|r| source.accepts(&r.origin)) {
        return Ok(r);
    }
    let dir = out.parent().unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let name = out
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "ORBvoc.txt".into());
    let _lock = super::lock(&dir.join(format!("{name}.lock")))?;
    let current = cached(out);
    let train_now = |reason: String| -> anyhow::Result<VocabRecord> {
        let env = env.context(
            "training a vocabulary needs the ORB-SLAM3 environment (evalctl algorithms install orb_slam3_mono)",
        )?;
        let mut rec = train(env, out, train_opts, say)?;
        rec.fallback_reason = Some(reason);
        crate::fsutil::write_json_atomic(&record_path(out), &rec)?;
        Ok(rec)
    };
    match plan(current.as_ref(), source, asset.is_some()) {
        Plan::UseCached => current.context("the cached vocabulary vanished"),
        Plan::Train { reason } => {
            say(&format!("training an ORB vocabulary: {reason}"));
            train_now(reason)
        }
        Plan::Fetch { fallback } => {
            let asset = asset.context(
                "the vocabulary source is `official` but the algorithm declares no \
                 `orb_vocabulary` asset in algorithms.yaml",
            )?;
            match fetch_official(asset, out, settings, say) {
                Ok(r) => {
                    say(&format!("ORB vocabulary: {}", r.describe()));
                    Ok(r)
                }
                Err(e) if e.downcast_ref::<crate::signals::Interrupted>().is_some() => Err(e),
                Err(e) if fallback => {
                    let reason = one_line(&e);
                    say(&format!(
                        "official ORB vocabulary unavailable ({reason}): training one instead"
                    ));
                    train_now(reason)
                }
                Err(e) => Err(e.context(
                    "fetching the official ORB vocabulary (EVALCTL_VOCAB_SOURCE=auto \
                     trains one instead)",
                )),
            }
        }
    }
}

/// Make sure the default vocabulary exists and is intact for an algorithm
/// with environment `env` and (optionally) an official asset, by the source
/// in effect ([`source`]).
pub fn ensure(
    env: &PythonEnv,
    asset: Option<&Asset>,
    manifest_dir: &Path,
    say: &dyn Fn(&str),
) -> anyhow::Result<PathBuf> {
    let path = default_path();
    ensure_vocabulary(
        Some(env),
        asset,
        &path,
        source()?,
        &FetchSettings::new(lock_path_for(manifest_dir)),
        &TrainOptions::default(),
        say,
    )?;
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

    fn record(origin: &str) -> VocabRecord {
        VocabRecord {
            sha256: "ab".repeat(32),
            info: VocabInfo {
                k: 10,
                levels: 6,
                scoring: 0,
                weighting: 0,
                nodes: 100,
                words: 90,
                depth: 6,
                zero_weight_words: 0,
            },
            origin: origin.into(),
            sources: vec!["https://a/ORBvoc.txt.tar.gz".into()],
            url: Some("https://b/ORBvoc.txt.tar.gz".into()),
            archive_sha256: Some("cd".repeat(32)),
            training: None,
            fallback_reason: None,
            created_at: None,
        }
    }

    #[test]
    fn the_source_decides_between_cache_fetch_and_training() {
        let (off, tr) = (record("official"), record("trained"));
        use VocabSource::*;
        // auto: anything cached; else official when declared; else train.
        assert_eq!(plan(Some(&tr), Auto, true), Plan::UseCached);
        assert_eq!(plan(None, Auto, true), Plan::Fetch { fallback: true });
        assert!(
            matches!(plan(None, Auto, false), Plan::Train { reason } if reason.contains("no official"))
        );
        // official: only an official cached file; never falls back.
        assert_eq!(plan(Some(&off), Official, true), Plan::UseCached);
        assert_eq!(
            plan(Some(&tr), Official, true),
            Plan::Fetch { fallback: false }
        );
        assert_eq!(plan(None, Official, false), Plan::Fetch { fallback: false });
        // trained: never fetches.
        assert_eq!(plan(Some(&tr), Trained, true), Plan::UseCached);
        assert!(matches!(
            plan(Some(&off), Trained, true),
            Plan::Train { .. }
        ));
        assert!(matches!(plan(None, Trained, true), Plan::Train { .. }));
        assert_eq!("trained".parse::<VocabSource>(), Ok(Trained));
        assert_eq!(" official\n".parse::<VocabSource>(), Ok(Official));
        assert_eq!("".parse::<VocabSource>(), Ok(Auto));
        for v in [Auto, Official, Trained] {
            assert_eq!(v.as_str().parse::<VocabSource>(), Ok(v));
        }
        assert!("web"
            .parse::<VocabSource>()
            .unwrap_err()
            .contains("auto, official or trained"));
    }

    #[test]
    fn synthetic_frames_are_split_exactly() {
        assert_eq!(frames_per_room(60), [20, 20, 20]);
        assert_eq!(frames_per_room(2), [1, 1, 0]);
        assert_eq!(frames_per_room(7), [3, 2, 2]);
        for n in 0..50 {
            assert_eq!(frames_per_room(n).iter().sum::<usize>(), n);
        }
    }

    #[test]
    fn fetch_failures_shrink_to_one_line() {
        let u = "https://github.com/x/ORBvoc.txt.tar.gz";
        let reason = format!(
            "gave up after 2 attempts without progress; last error: request failed: error \
             sending request for url ({u}): client error (Connect): dns error: no such host"
        );
        assert_eq!(
            short_reason(&reason, u),
            "client error (Connect): dns error: no such host"
        );
        let e = anyhow::Error::from(crate::fetch::FetchError::AllMirrorsFailed {
            key: "assets/x".into(),
            failures: vec![
                crate::fetch::MirrorFailure {
                    url: u.into(),
                    reason: reason.clone(),
                    unreachable: None,
                },
                crate::fetch::MirrorFailure {
                    url: "https://m/ORBvoc.txt.tar.gz".into(),
                    reason: "HTTP 404 Not Found".into(),
                    unreachable: None,
                },
            ],
        });
        assert_eq!(
            one_line(&e),
            format!("{u}: client error (Connect): dns error: no such host; https://m/ORBvoc.txt.tar.gz: HTTP 404 Not Found")
        );
    }

    #[test]
    fn records_describe_their_origin() {
        let d = record("official").describe();
        assert!(
            d.starts_with("official ORBvoc.txt (k=10 L=6 90 words) from https://b/"),
            "{d}"
        );
        assert!(
            d.contains(&"cd".repeat(32)) && d.contains(&"ab".repeat(32)),
            "{d}"
        );
        let mut t = record("trained");
        t.training = Some(TrainParams {
            k: 10,
            levels: 6,
            idf_floor: 0.05,
            synthetic_frames: 60,
            images: vec![],
        });
        t.fallback_reason = Some("https://a: dns error".into());
        let d = t.describe();
        assert!(
            d.contains("k=10 L=6 IDF floor 0.05, 60 synthetic frames"),
            "{d}"
        );
        assert!(
            d.ends_with("official not used: https://a: dns error"),
            "{d}"
        );
        // Old records (no url, training, reason) still load.
        let old = r#"{"sha256":"x","info":{"k":10,"levels":6,"scoring":0,"weighting":0,"nodes":1,"words":1,"depth":1,"zero_weight_words":0},"origin":"trained","sources":["s"]}"#;
        let r: VocabRecord = serde_json::from_str(old).expect("old record");
        assert!(r.describe().contains("trained"));
    }

    #[test]
    fn cached_needs_a_matching_record_and_the_runner_path_is_resolved_like_the_runner() {
        let d = tempfile::tempdir().expect("tempdir");
        let src = d.path().join("src.txt");
        let text = [
            "3 2  0 0".to_string(),
            node(0, false, 0.0),
            node(1, true, 0.5),
        ]
        .join("\n");
        std::fs::write(&src, &text).expect("write");
        let out = d.path().join("cache/ORBvoc.txt");
        let rec = install(&src, &out, "official", vec!["x".into()]).expect("install");
        assert_eq!(cached(&out).as_ref(), Some(&rec));
        std::fs::write(&out, format!("{text} ")).expect("edit");
        assert!(cached(&out).is_none(), "an edited file has no valid record");

        let mut params = std::collections::BTreeMap::new();
        let mut env = std::collections::BTreeMap::new();
        env.insert("EVALCTL_ORB_VOCAB".to_string(), "/e/v.txt".to_string());
        assert_eq!(runner_vocabulary(&params, &env), PathBuf::from("/e/v.txt"));
        params.insert("vocabulary".to_string(), serde_json::json!("/p/v.txt"));
        assert_eq!(runner_vocabulary(&params, &env), PathBuf::from("/p/v.txt"));
    }
}
