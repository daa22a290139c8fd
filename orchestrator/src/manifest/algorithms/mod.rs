//! The algorithm manifest, `algorithms.yaml` (repository root).
//!
//! One entry per algorithm, keyed by its name (the name used by `--algo` and in
//! the results tree `results/<dataset>/<sequence>/<algorithm>/`). An entry says
//! what the algorithm is (`description`, `sensor`), where it can run
//! (`executors`) and how it is invoked there (`local`, `docker`), what it is
//! given (`parameters`, written to the `params.yaml` handed to the runner), how
//! its output is analysed (`alignment`, default Sim3 for monocular, SE3 for
//! stereo and RGB-D, since a monocular track is only known up to scale;
//! `analysis: { offset: auto | "auto:MAX_S" | seconds }`, the time offset), and how
//! it is bounded (`timeout`, `ladder`, `watchdog`, `limits`) and on which
//! sequences it must or must not run (`sequences`).
//!
//! ```yaml
//! algorithms:
//!   orbslam3_mono:
//!     description: ORB-SLAM3 monocular through the pyorbslam3 wheel
//!     sensor: mono
//!     executors: [local, docker]
//!     local:  { command: [runners/orbslam3/run] }      # relative to this file
//!     docker: { image: orbslam3, runner: /opt/runner/run }
//!     parameters: { n_features: 1000 }
//!     timeout: { factor: 5, constant: 60 }            # seconds: 5 × duration + 60
//!     ladder: [ { signal: SIGINT, grace: 2 }, { signal: SIGTERM, grace: 5 }, { signal: SIGKILL } ]
//!     watchdog: { idle: 120 }                          # no output growth for 120 s
//!     limits: { memory: 4G, cpus: 2, pids: 512 }
//!     sequences: { include: ["rgbd_dataset_freiburg1_*"], exclude: ["*_validation"] }
//!     assets:                                          # files it needs besides its runner
//!       vocabulary:
//!         kind: orb_vocabulary
//!         urls: [https://example.org/ORBvoc.txt.tar.gz, https://mirror.example/ORBvoc.txt.tar.gz]
//!         member: ORBvoc.txt                           # the file inside the archive
//!         expect: { k: 10, levels: 6 }
//! ```
//!
//! An **asset** is fetched and verified like a dataset archive (mirrors in
//! order, resumable, sha256 from the manifest or else trust on first use in
//! `algorithms.lock` beside the manifest, see [`crate::fetch`]), extracted as
//! untrusted input and checked for its `kind` (for `orb_vocabulary`:
//! [`crate::algos::vocab`], which falls back to training one).
//!
//! Every struct is `deny_unknown_fields`, so a misspelled key is an error with
//! the file, line and column (see [`crate::manifest::load_yaml`]); cross-field
//! rules (an executor listed without its invocation, a ladder that does not end
//! in SIGKILL, a bad glob) are checked by [`AlgorithmsManifest::validate`] and
//! name the algorithm.

use std::collections::BTreeMap;
use std::fmt;
use std::path::{Path, PathBuf};
use std::str::FromStr;

use serde::{Deserialize, Deserializer, Serialize, Serializer};

use super::ManifestError;
use crate::signals::ladder::SignalLadder;

mod images;
mod validate;

pub use images::{ImageSpec, Source};

/// The whole `algorithms.yaml`.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AlgorithmsManifest {
    /// `extends: builtin`: a workspace's manifest, holding only its own
    /// entries; loading adds the built-in ones (see [`crate::manifest`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub extends: Option<super::Extends>,
    /// Algorithms by name (sorted, so plans are deterministic).
    pub algorithms: BTreeMap<String, Algorithm>,
    /// Names that stand for several algorithms: `--algo orb_slam2` runs
    /// every member (e.g. its mono and RGB-D variants).
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub groups: BTreeMap<String, Vec<String>>,
    /// Per build context (`dockerfiles/<name>/`): what evalctl fetches on the
    /// host and puts into the context (see [`ImageSpec`]).
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub images: BTreeMap<String, ImageSpec>,
    /// Where each algorithm came from when the manifest extends the built-in
    /// one (not part of the YAML; an absent name is [`super::Origin::Own`]).
    #[serde(skip)]
    pub origins: BTreeMap<String, super::Origin>,
}

/// The camera setup an algorithm consumes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Sensor {
    Mono,
    Stereo,
    Rgbd,
}

/// The engine that runs a runner process. `slurm` is not an engine: it
/// dispatches runs to nodes where one of these runs them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Engine {
    Local,
    Docker,
}

impl fmt::Display for Engine {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Engine::Local => "local",
            Engine::Docker => "docker",
        })
    }
}

/// Spatial registration used when analysing the algorithm's output.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Alignment {
    /// Rotation + translation + scale (monocular: scale unobservable).
    Sim3,
    /// Rotation + translation (metric sensors: stereo, RGB-D).
    Se3,
    /// No registration: compare in the estimate's own frame.
    None,
}

impl Alignment {
    pub fn as_str(&self) -> &'static str {
        match self {
            Alignment::Sim3 => "sim3",
            Alignment::Se3 => "se3",
            Alignment::None => "none",
        }
    }
}

/// One algorithm entry.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Algorithm {
    pub description: String,
    pub sensor: Sensor,
    /// Engines this algorithm can run on, in order of preference (the first is
    /// used on Slurm nodes).
    pub executors: Vec<Engine>,
    /// How to invoke it with the `local` engine.
    #[serde(default)]
    pub local: Option<LocalInvocation>,
    /// How to invoke it with the `docker` engine.
    #[serde(default)]
    pub docker: Option<DockerInvocation>,
    /// Free-form parameters, written to `params.yaml` and given to the runner
    /// as its fourth argument. They enter the run key.
    #[serde(default)]
    pub parameters: BTreeMap<String, serde_json::Value>,
    /// Registration for the analysis; default from `sensor`.
    #[serde(default)]
    pub alignment: Option<Alignment>,
    /// How the output is analysed beyond the alignment (`offset: auto`).
    #[serde(default)]
    pub analysis: AnalysisOptions,
    #[serde(default)]
    pub timeout: TimeoutPolicy,
    #[serde(default)]
    pub ladder: SignalLadder,
    #[serde(default)]
    pub watchdog: Option<Watchdog>,
    #[serde(default)]
    pub limits: Limits,
    #[serde(default)]
    pub sequences: SequenceFilter,
    /// Files the algorithm needs besides its runner, by role name.
    #[serde(default)]
    pub assets: BTreeMap<String, Asset>,
}

/// `analysis:` of an algorithm: `{ offset: auto }`, `{ offset: "auto:0.5" }`
/// or `{ offset: 0.02 }` (seconds added to the estimate's stamps; `auto`:
/// estimated per run by [`posetools::offset::estimate`]).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AnalysisOptions {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub offset: Option<posetools::offset::OffsetSpec>,
}

impl AnalysisOptions {
    pub fn is_default(&self) -> bool {
        *self == AnalysisOptions::default()
    }
}

/// What an asset is, so evalctl knows how to check it and what to do when it
/// cannot be fetched.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AssetKind {
    /// A DBoW2 text vocabulary for ORB-SLAM (`ORBvoc.txt`); when unreachable,
    /// evalctl trains one (`evalctl vocab train`).
    OrbVocabulary,
}

/// `expect:` of an `orb_vocabulary` asset: the shape the file must have.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VocabularyShape {
    /// Branching factor.
    pub k: usize,
    /// Depth.
    pub levels: usize,
    /// Nodes except the root, when known.
    #[serde(default)]
    pub nodes: Option<usize>,
}

/// One entry of `assets:` — a file fetched like a dataset archive.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Asset {
    pub kind: AssetKind,
    /// Mirrors, tried in order.
    pub urls: Vec<String>,
    /// sha256 of the download; without it the first complete download is
    /// recorded in `algorithms.lock` (trust on first use) and enforced after.
    #[serde(default)]
    pub sha256: Option<String>,
    /// Size of the download in bytes, when known.
    #[serde(default)]
    pub size: Option<u64>,
    /// Cache file name of the download (default: last segment of the first URL).
    #[serde(default)]
    pub file_name: Option<String>,
    /// Path of the file inside the archive; absent: the download is the file.
    #[serde(default)]
    pub member: Option<String>,
    /// For `orb_vocabulary`: the header and size the file must have.
    #[serde(default)]
    pub expect: Option<VocabularyShape>,
}

impl Asset {
    /// The download as the fetcher sees it.
    pub fn download(&self) -> crate::manifest::datasets::Download {
        crate::manifest::datasets::Download {
            urls: self.urls.clone(),
            sha256: self.sha256.clone(),
            size: self.size,
            file_name: self.file_name.clone(),
            extracted_size: None,
        }
    }

    /// Its key in `algorithms.lock`: `assets/<cache file name>`.
    pub fn pin_key(&self) -> String {
        format!("assets/{}", self.download().cache_name())
    }

    fn validate(&self) -> Result<(), String> {
        if self.urls.is_empty() {
            return Err("`urls` is empty; list at least one mirror".into());
        }
        for u in &self.urls {
            if !(u.starts_with("https://") || u.starts_with("http://")) {
                return Err(format!("url {u:?} must start with https:// or http://"));
            }
        }
        crate::manifest::datasets::check_sha(self.sha256.as_deref())?;
        if let Some(m) = &self.member {
            if crate::archive::clean_rel(m).is_none_or(|p| p.as_os_str().is_empty()) {
                return Err(format!(
                    "member {m:?} must be a relative path inside the archive"
                ));
            }
        }
        if let Some(e) = self.expect {
            if !(2..=20).contains(&e.k) || !(1..=10).contains(&e.levels) {
                return Err(format!(
                    "expect k = {}, levels = {} is outside DBoW2's limits (k 2..=20, levels 1..=10)",
                    e.k, e.levels
                ));
            }
        }
        Ok(())
    }
}

impl Algorithm {
    /// The `orb_vocabulary` asset, if the algorithm declares one.
    pub fn vocabulary_asset(&self) -> Option<&Asset> {
        self.assets
            .values()
            .find(|a| a.kind == AssetKind::OrbVocabulary)
    }

    /// The alignment used for analysis: explicit, else Sim3 for mono and SE3
    /// for stereo / RGB-D.
    pub fn alignment(&self) -> Alignment {
        self.alignment.unwrap_or(match self.sensor {
            Sensor::Mono => Alignment::Sim3,
            Sensor::Stereo | Sensor::Rgbd => Alignment::Se3,
        })
    }

    /// Whether `engine` is listed in `executors`.
    pub fn supports(&self, engine: Engine) -> bool {
        self.executors.contains(&engine)
    }

    /// Does the `sequences` filter admit this sequence? Patterns match either
    /// the sequence name or `dataset/sequence`.
    pub fn admits(&self, dataset: &str, sequence: &str) -> Result<bool, String> {
        self.sequences.admits(dataset, sequence)
    }
}

/// `local:` — an argument vector; the runner arguments
/// `<sequence_dir> <calibration.yaml> <output_dir> <params.yaml>` are appended.
/// A first element containing `/` is a path relative to the manifest's folder;
/// a bare name is looked up on `PATH`. Never run through a shell.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LocalInvocation {
    pub command: Vec<String>,
    /// Extra environment variables for the runner.
    #[serde(default)]
    pub env: BTreeMap<String, String>,
}

/// `docker:` — the image and the runner inside it. The Docker engineer owns
/// the meaning of these fields (`images` module); new fields are added here.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DockerInvocation {
    /// Build context name under `dockerfiles/` (tag `evalctl/<image>:<hash>`)
    /// or a full image reference.
    pub image: String,
    /// Path of the runner inside the image.
    #[serde(default = "default_docker_runner")]
    pub runner: String,
    #[serde(default)]
    pub build_args: BTreeMap<String, String>,
    /// Give the container a network (default: none).
    #[serde(default)]
    pub network: bool,
    #[serde(default)]
    pub env: BTreeMap<String, String>,
    /// The `images.<image>.sources` of the manifest, bound at load (not a
    /// key of `docker:`), so whoever builds the image from this entry alone
    /// (the docker executor) fetches the same sources as `images build`.
    #[serde(skip)]
    pub sources: Vec<Source>,
}

fn default_docker_runner() -> String {
    "/opt/runner/run".to_string()
}

/// Wall-clock limit: `factor × sequence duration + constant` seconds, where
/// the duration is last − first timestamp of the sequence's `rgb.txt`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TimeoutPolicy {
    #[serde(default = "default_factor")]
    pub factor: f64,
    #[serde(default = "default_constant")]
    pub constant: f64,
}

fn default_factor() -> f64 {
    5.0
}
fn default_constant() -> f64 {
    60.0
}

impl Default for TimeoutPolicy {
    fn default() -> Self {
        TimeoutPolicy {
            factor: default_factor(),
            constant: default_constant(),
        }
    }
}

impl TimeoutPolicy {
    /// The limit in seconds for a sequence of `duration_s` seconds.
    pub fn limit_s(&self, duration_s: f64) -> f64 {
        self.factor * duration_s.max(0.0) + self.constant
    }
}

/// The idle watchdog: stop the run through the ladder when none of its outputs
/// (`poses.txt`, `keyframes.txt`, `timing.txt`, `stdout.log`, `stderr.log`)
/// grew for `idle` seconds.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Watchdog {
    pub idle: f64,
}

/// Resource limits. `local` enforces `memory` (see `exec::local`); `docker`
/// enforces all three; Slurm requests `cpus` and `memory` per task.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Limits {
    #[serde(default)]
    pub memory: Option<ByteSize>,
    #[serde(default)]
    pub cpus: Option<f64>,
    #[serde(default)]
    pub pids: Option<u64>,
}

/// A size in bytes; YAML accepts an integer or `512M`, `4G`, `1.5GiB`, `64k`
/// (binary multiples: k/K = 1024, M = 1024², G = 1024³, as Docker's `--memory`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub struct ByteSize(pub u64);

impl FromStr for ByteSize {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        let t = s.trim();
        let split = t
            .find(|c: char| !(c.is_ascii_digit() || c == '.'))
            .unwrap_or(t.len());
        let (num, unit) = t.split_at(split);
        let value: f64 = num.parse().map_err(|_| {
            format!("{s:?} is not a size (expected e.g. 512M, 4G or a number of bytes)")
        })?;
        let mult: f64 = match unit.trim().to_ascii_lowercase().as_str() {
            "" | "b" => 1.0,
            "k" | "kb" | "kib" => 1024.0,
            "m" | "mb" | "mib" => 1024.0 * 1024.0,
            "g" | "gb" | "gib" => 1024.0 * 1024.0 * 1024.0,
            "t" | "tb" | "tib" => 1024.0 * 1024.0 * 1024.0 * 1024.0,
            _ => return Err(format!("unknown size unit in {s:?} (use k, M, G or T)")),
        };
        let bytes = value * mult;
        if !bytes.is_finite() || bytes < 1.0 {
            return Err(format!("size {s:?} must be at least one byte"));
        }
        Ok(ByteSize(bytes as u64))
    }
}

impl Serialize for ByteSize {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_u64(self.0)
    }
}

impl<'de> Deserialize<'de> for ByteSize {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        #[derive(Deserialize)]
        #[serde(untagged)]
        enum Raw {
            Int(u64),
            Text(String),
        }
        match Raw::deserialize(d)? {
            Raw::Int(n) => Ok(ByteSize(n)),
            Raw::Text(t) => t.parse().map_err(serde::de::Error::custom),
        }
    }
}

/// `sequences:` — glob patterns over sequence names (or `dataset/sequence`).
/// With `include` empty every sequence is admitted; `exclude` always wins.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SequenceFilter {
    #[serde(default)]
    pub include: Vec<String>,
    #[serde(default)]
    pub exclude: Vec<String>,
}

/// Compile glob patterns (shell-like: `*`, `?`, `[…]`, `{a,b}`).
pub fn glob_set(patterns: &[String]) -> Result<super::glob::GlobSet, String> {
    super::glob::GlobSet::new(patterns)
}

impl SequenceFilter {
    pub fn admits(&self, dataset: &str, sequence: &str) -> Result<bool, String> {
        let full = format!("{dataset}/{sequence}");
        let inc = glob_set(&self.include)?;
        let exc = glob_set(&self.exclude)?;
        let hit = |g: &super::glob::GlobSet| g.is_match(sequence) || g.is_match(&full);
        Ok((self.include.is_empty() || hit(&inc)) && !hit(&exc))
    }
}

impl AlgorithmsManifest {
    /// Load and validate `algorithms.yaml`; one that says `extends: builtin`
    /// gets the built-in algorithms, groups and images it does not name itself
    /// ([`Self::merge_builtin`]).
    pub fn load(path: &Path) -> Result<Self, ManifestError> {
        let label = path.display().to_string();
        let mut m: AlgorithmsManifest = super::load_yaml(path)?;
        if m.extends == Some(super::Extends::Builtin) {
            // The workspace's own entries are checked alone first, so that an
            // error names them and their file.
            m.validate(&label)?;
            let root = super::builtin_root(&label)?;
            let base_path = root.join("algorithms.yaml");
            let base: AlgorithmsManifest = super::load_yaml(&base_path)?;
            let own_dir = path
                .parent()
                .filter(|d| !d.as_os_str().is_empty())
                .unwrap_or(Path::new("."));
            m.merge_builtin(base, &root, own_dir);
        }
        m.validate(&label)?;
        m.bind_sources();
        Ok(m)
    }

    /// Add the built-in manifest `base` (extracted at `base_dir`) under this
    /// one (in `own_dir`): an algorithm, group or image named here replaces
    /// the built-in one; a built-in group that names one of this manifest's
    /// algorithms is left out (the name is taken). A built-in algorithm's
    /// relative runner (`runners/…`) is the workspace's file when it has one,
    /// else the built-in tree's (made absolute).
    pub fn merge_builtin(&mut self, base: AlgorithmsManifest, base_dir: &Path, own_dir: &Path) {
        use super::Origin;
        for name in self.algorithms.keys() {
            let o = if base.algorithms.contains_key(name) {
                Origin::Replaces
            } else {
                Origin::Own
            };
            self.origins.insert(name.clone(), o);
        }
        for (name, mut algo) in base.algorithms {
            if self.algorithms.contains_key(&name) || self.groups.contains_key(&name) {
                continue;
            }
            if let Some(local) = algo.local.as_mut() {
                if let Some(first) = local.command.first_mut() {
                    let rel = Path::new(first.as_str());
                    if first.contains('/') && !rel.is_absolute() && !own_dir.join(rel).exists() {
                        *first = base_dir.join(rel).display().to_string();
                    }
                }
            }
            self.origins.insert(name.clone(), Origin::Builtin);
            self.algorithms.insert(name, algo);
        }
        for (name, members) in base.groups {
            let taken = self.groups.contains_key(&name) || self.algorithms.contains_key(&name);
            if !taken && members.iter().all(|m| self.algorithms.contains_key(m)) {
                self.groups.insert(name, members);
            }
        }
        for (name, spec) in base.images {
            self.images.entry(name).or_insert(spec);
        }
    }

    /// Where algorithm `name` came from (see [`Self::origins`]).
    pub fn origin(&self, name: &str) -> super::Origin {
        self.origins
            .get(name)
            .copied()
            .unwrap_or(super::Origin::Own)
    }

    /// Parse and validate manifest text (`label` names it in errors).
    pub fn from_str_labeled(text: &str, label: &str) -> Result<Self, ManifestError> {
        let mut m: AlgorithmsManifest = super::from_yaml_str(text, label)?;
        m.validate(label)?;
        m.bind_sources();
        Ok(m)
    }

    /// Give every `docker:` invocation the sources of its image.
    fn bind_sources(&mut self) {
        let images = std::mem::take(&mut self.images);
        for a in self.algorithms.values_mut() {
            if let Some(d) = a.docker.as_mut() {
                d.sources = images
                    .get(&d.image)
                    .map(|s| s.sources.iter().map(|x| x.value.clone()).collect())
                    .unwrap_or_default();
            }
        }
        self.images = images;
    }

    /// The sources of build context `image` (none when it has no `images:` entry).
    pub fn sources_of(&self, image: &str) -> Vec<Source> {
        self.images
            .get(image)
            .map(|s| s.sources.iter().map(|x| x.value.clone()).collect())
            .unwrap_or_default()
    }

    /// `--algo` names with groups replaced by their members, in order, each
    /// once; an unknown name is an error listing the known ones.
    pub fn expand(&self, names: &[String]) -> Result<Vec<String>, String> {
        let mut out: Vec<String> = Vec::new();
        for n in names {
            let members = match self.groups.get(n) {
                Some(m) => m.clone(),
                None => {
                    self.get(n)?;
                    vec![n.clone()]
                }
            };
            for m in members {
                if !out.contains(&m) {
                    out.push(m);
                }
            }
        }
        Ok(out)
    }

    /// Look an algorithm up, with an error listing the known names.
    pub fn get(&self, name: &str) -> Result<&Algorithm, String> {
        self.algorithms.get(name).ok_or_else(|| {
            let known: Vec<&str> = self.algorithms.keys().map(|s| s.as_str()).collect();
            let groups = if self.groups.is_empty() {
                String::new()
            } else {
                let g: Vec<&str> = self.groups.keys().map(|s| s.as_str()).collect();
                format!("; groups: {}", g.join(", "))
            };
            format!(
                "no algorithm {name:?} in algorithms.yaml (known: {}{groups})",
                known.join(", ")
            )
        })
    }
}

/// Resolve a `local.command` against the manifest folder: a first element with
/// a `/` that is not absolute is relative to `manifest_dir`; bare names stay
/// for `PATH` lookup. Later elements are passed unchanged.
pub fn resolve_command(command: &[String], manifest_dir: &Path) -> Vec<String> {
    let mut out = command.to_vec();
    if let Some(first) = out.first_mut() {
        if first.contains('/') && !Path::new(first.as_str()).is_absolute() {
            let p: PathBuf = manifest_dir.join(first.as_str());
            *first = p.display().to_string();
        }
    }
    out
}

/// The lock file of the manifest in `manifest_dir`.
pub fn lock_path_for(manifest_dir: &Path) -> PathBuf {
    manifest_dir.join("algorithms.lock")
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str = r#"
algorithms:
  toy:
    description: a test runner
    sensor: mono
    executors: [local]
    local: { command: [runners/toy/run, --fast] }
    parameters: { n: 3, name: x }
    ladder: [ { signal: SIGINT, grace: 0.2 }, { signal: SIGKILL, grace: 0.5 } ]
    watchdog: { idle: 1.5 }
    limits: { memory: 64M }
    sequences: { exclude: ["*_b"] }
  depth:
    description: rgbd
    sensor: rgbd
    executors: [docker]
    docker: { image: depth }
"#;

    #[test]
    fn analysis_offset_parses_auto_seconds_and_refuses_nonsense() {
        let with = |v: &str| {
            GOOD.replace(
                "    docker: { image: depth }\n",
                &format!("    docker: {{ image: depth }}\n    analysis: {{ offset: {v} }}\n"),
            )
        };
        use posetools::offset::OffsetSpec;
        for (v, want) in [
            ("auto", OffsetSpec::Auto { max: 1.0 }),
            ("\"auto:0.5\"", OffsetSpec::Auto { max: 0.5 }),
            ("-0.02", OffsetSpec::Fixed(-0.02)),
        ] {
            let m = AlgorithmsManifest::from_str_labeled(&with(v), "a.yaml").expect(v);
            assert_eq!(m.get("depth").expect("depth").analysis.offset, Some(want));
        }
        let m = AlgorithmsManifest::from_str_labeled(GOOD, "a.yaml").expect("valid");
        assert_eq!(m.get("toy").expect("toy").analysis.offset, None);
        let e = AlgorithmsManifest::from_str_labeled(&with("soon"), "a.yaml")
            .expect_err("refused")
            .to_string();
        assert!(e.contains("auto:MAX_S") && e.contains("a.yaml"), "{e}");
    }

    #[test]
    fn parses_with_defaults() {
        let m = AlgorithmsManifest::from_str_labeled(GOOD, "a.yaml").expect("valid");
        let toy = m.get("toy").expect("toy");
        assert_eq!(toy.alignment(), Alignment::Sim3);
        assert_eq!(toy.limits.memory, Some(ByteSize(64 * 1024 * 1024)));
        assert_eq!(toy.parameters["n"], serde_json::json!(3));
        assert_eq!(toy.timeout.limit_s(10.0), 110.0);
        assert!(toy.admits("d", "seq_a").unwrap());
        assert!(!toy.admits("d", "seq_b").unwrap());
        let depth = m.get("depth").expect("depth");
        assert_eq!(depth.alignment(), Alignment::Se3);
        assert_eq!(depth.docker.as_ref().unwrap().runner, "/opt/runner/run");
        assert_eq!(depth.ladder, SignalLadder::default());
        assert!(m.get("nope").unwrap_err().contains("toy"));
    }

    #[test]
    fn groups_expand_to_their_members_once() {
        let text = format!("{GOOD}groups:\n  both: [toy, depth]\n");
        let m = AlgorithmsManifest::from_str_labeled(&text, "a.yaml").expect("valid");
        let names = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        assert_eq!(
            m.expand(&names(&["both"])).expect("expands"),
            names(&["toy", "depth"])
        );
        assert_eq!(
            m.expand(&names(&["depth", "both", "depth"]))
                .expect("expands"),
            names(&["depth", "toy"])
        );
        let err = m.expand(&names(&["nope"])).unwrap_err();
        assert!(err.contains("known: depth, toy; groups: both"), "{err}");
        for (bad, why) in [
            ("  toy: [depth]\n", "is also an algorithm's name"),
            ("  none: []\n", "has no member"),
            (
                "  some: [toy, ghost]\n",
                "member \"ghost\" is not an algorithm",
            ),
        ] {
            let text = format!("{GOOD}groups:\n{bad}");
            let err = AlgorithmsManifest::from_str_labeled(&text, "a.yaml")
                .unwrap_err()
                .to_string();
            assert!(err.contains(why), "{bad}: {err}");
        }
        // The shipped manifest: `--algo orb_slam2` is its two variants.
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../algorithms.yaml");
        let m = AlgorithmsManifest::load(&path).expect("algorithms.yaml");
        assert_eq!(
            m.expand(&names(&["orb_slam2"])).expect("group"),
            names(&["orb_slam2_mono", "orb_slam2_rgbd"])
        );
    }

    #[test]
    fn unknown_key_is_located() {
        let text = GOOD.replace(
            "watchdog: { idle: 1.5 }",
            "watchdog: { idle: 1.5 }\n    colour: red",
        );
        let err = AlgorithmsManifest::from_str_labeled(&text, "a.yaml")
            .unwrap_err()
            .to_string();
        assert!(err.contains("colour") && err.contains("a.yaml"), "{err}");
        assert!(err.contains("12"), "line expected: {err}");
    }

    #[test]
    fn cross_field_rules() {
        let text = GOOD.replace("executors: [docker]", "executors: [docker, local]");
        let err = AlgorithmsManifest::from_str_labeled(&text, "a.yaml")
            .unwrap_err()
            .to_string();
        assert!(err.contains("depth") && err.contains("local"), "{err}");
        let text = GOOD.replace("{ signal: SIGKILL, grace: 0.5 }", "{ signal: SIGTERM }");
        let err = AlgorithmsManifest::from_str_labeled(&text, "a.yaml")
            .unwrap_err()
            .to_string();
        assert!(err.contains("SIGKILL"), "{err}");
        let text = GOOD.replace("64M", "64Q");
        assert!(AlgorithmsManifest::from_str_labeled(&text, "a.yaml").is_err());
    }

    const ASSET: &str = r#"
    assets:
      vocabulary:
        kind: orb_vocabulary
        urls: [https://a.example/ORBvoc.txt.tar.gz, https://b.example/ORBvoc.txt.tar.gz]
        member: ORBvoc.txt
        expect: { k: 10, levels: 6 }
"#;

    fn with_asset(extra: &str) -> String {
        GOOD.replace(
            "    sequences: { exclude: [\"*_b\"] }\n",
            &format!(
                "    sequences: {{ exclude: [\"*_b\"] }}\n{}",
                extra.trim_start_matches('\n')
            ),
        )
    }

    #[test]
    fn assets_parse_and_are_validated() {
        let m = AlgorithmsManifest::from_str_labeled(&with_asset(ASSET), "a.yaml").expect("valid");
        let v = m.get("toy").unwrap().vocabulary_asset().expect("asset");
        assert_eq!(v.member.as_deref(), Some("ORBvoc.txt"));
        assert_eq!(
            v.expect.map(|e| (e.k, e.levels, e.nodes)),
            Some((10, 6, None))
        );
        assert_eq!(v.pin_key(), "assets/ORBvoc.txt.tar.gz");
        assert_eq!(v.download().urls.len(), 2);
        assert!(m.get("depth").unwrap().vocabulary_asset().is_none());

        // Unknown kinds and keys are located errors from serde.
        let err = AlgorithmsManifest::from_str_labeled(
            &with_asset(&ASSET.replace("orb_vocabulary", "weights")),
            "a.yaml",
        )
        .unwrap_err()
        .to_string();
        assert!(err.contains("a.yaml") && err.contains("weights"), "{err}");
        assert!(err.contains("15:15"), "line 15 expected: {err}");
        let err = AlgorithmsManifest::from_str_labeled(
            &with_asset(&ASSET.replace("member:", "memebr:")),
            "a.yaml",
        )
        .unwrap_err()
        .to_string();
        assert!(err.contains("memebr") && err.contains(":17:"), "{err}");

        for (from, to, what) in [
            ("https://a.example/", "ftp://a.example/", "ftp://"),
            (
                "member: ORBvoc.txt",
                "member: ../ORBvoc.txt",
                "relative path",
            ),
            ("k: 10", "k: 30", "DBoW2"),
            (
                "member: ORBvoc.txt",
                "member: ORBvoc.txt\n        sha256: abc",
                "64 hex",
            ),
        ] {
            let err = AlgorithmsManifest::from_str_labeled(
                &with_asset(&ASSET.replace(from, to)),
                "a.yaml",
            )
            .unwrap_err()
            .to_string();
            assert!(err.contains("toy") && err.contains(what), "{to}: {err}");
        }
    }

    #[test]
    fn one_download_name_has_one_definition() {
        let depth_asset = ASSET.replace("member: ORBvoc.txt", "member: other.txt");
        let text = format!(
            "{}{}",
            with_asset(ASSET),
            depth_asset.trim_start_matches('\n')
        );
        let err = AlgorithmsManifest::from_str_labeled(&text, "a.yaml")
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("assets/ORBvoc.txt.tar.gz") && err.contains("identical"),
            "{err}"
        );
        let same = format!("{}{}", with_asset(ASSET), ASSET.trim_start_matches('\n'));
        AlgorithmsManifest::from_str_labeled(&same, "a.yaml")
            .expect("identical definitions are fine");
    }

    const IMAGES: &str = r#"
images:
  depth:
    sources:
      - name: Up
        urls: [https://github.com/o/up/archive/0123456789abcdef0123456789abcdef01234567.tar.gz]
        commit: 0123456789abcdef0123456789abcdef01234567
        strip: up-0123456789abcdef0123456789abcdef01234567
        into: src/Up
      - name: Lib
        urls: [http://mirror.example/lib.tar.gz]
        commit: 89abcdef0123456789abcdef0123456789abcdef
        sha256: 9f86d081884c7d659a2feaa0c55ad015a3bf4f1b2b0b822cd15d6c15b0f00a08
        into: src/Lib
"#;

    #[test]
    fn image_sources_parse_bind_and_are_validated_with_locations() {
        let text = format!("{GOOD}{IMAGES}");
        let m = AlgorithmsManifest::from_str_labeled(&text, "a.yaml").expect("valid");
        let s = m.sources_of("depth");
        assert_eq!(s.len(), 2);
        assert_eq!(
            s[0].file_name(),
            "Up-0123456789abcdef0123456789abcdef01234567.tar.gz"
        );
        assert_eq!(
            s[0].pin_key(),
            "sources/Up-0123456789abcdef0123456789abcdef01234567.tar.gz"
        );
        assert_eq!(s[1].download().sha256.as_deref().map(str::len), Some(64));
        // The docker invocation of the image's algorithm carries them.
        assert_eq!(m.get("depth").unwrap().docker.as_ref().unwrap().sources, s);
        assert!(m.sources_of("toy").is_empty());

        // Each rule, with the entry's line (the second source starts on line 27).
        for (from, to, what) in [
            ("commit: 89abcdef", "commit: 89abcdeg", "40-hex-digit"),
            ("into: src/Lib", "into: Lib", "under src/"),
            ("into: src/Lib", "into: src/../Lib", "under src/"),
            ("into: src/Lib", "into: src/Up/x", "overlaps"),
            ("name: Lib", "name: Up", "has this name"),
            ("http://mirror", "ftp://mirror", "https://"),
            ("sha256: 9f86", "sha256: 9f8", "64 hexadecimal"),
        ] {
            let text = format!("{GOOD}{}", IMAGES.replace(from, to));
            let err = AlgorithmsManifest::from_str_labeled(&text, "a.yaml")
                .unwrap_err()
                .to_string();
            assert!(
                err.contains("a.yaml:27:") && err.contains("images.depth.sources[1]"),
                "{to}: {err}"
            );
            assert!(err.contains(what), "{to}: {err}");
        }
        let text = format!("{GOOD}{}", IMAGES.replace("strip: up-", "strip: a/up-"));
        let err = AlgorithmsManifest::from_str_labeled(&text, "a.yaml")
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("a.yaml:22:") && err.contains("top folder"),
            "{err}"
        );
        // One cached file name, one definition across images.
        let other = IMAGES
            .replace("images:\n  depth:", "  other:")
            .replace("sha256: 9f86", "sha256: 0f86");
        let text = format!("{GOOD}{IMAGES}{}", other.trim_start_matches('\n'));
        let err = AlgorithmsManifest::from_str_labeled(&text, "a.yaml")
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("also used by images.depth.sources[1]"),
            "{err}"
        );
        // An unknown key is serde's located error.
        let text = format!("{GOOD}{}", IMAGES.replace("strip:", "stirp:"));
        let err = AlgorithmsManifest::from_str_labeled(&text, "a.yaml")
            .unwrap_err()
            .to_string();
        assert!(err.contains("stirp") && err.contains("a.yaml:25"), "{err}");
    }

    #[test]
    fn sizes() {
        assert_eq!("4G".parse::<ByteSize>().unwrap().0, 4 << 30);
        assert_eq!("1.5k".parse::<ByteSize>().unwrap().0, 1536);
        assert_eq!("100".parse::<ByteSize>().unwrap().0, 100);
        assert!("-1M".parse::<ByteSize>().is_err());
    }

    #[test]
    fn resolves_relative_commands() {
        let c = resolve_command(&["runners/x/run".into(), "a/b".into()], Path::new("/repo"));
        assert_eq!(
            c,
            vec!["/repo/runners/x/run".to_string(), "a/b".to_string()]
        );
        let c = resolve_command(&["python3".into()], Path::new("/repo"));
        assert_eq!(c, vec!["python3".to_string()]);
    }

    #[test]
    fn a_workspace_manifest_extends_the_builtin_one_entry_by_entry() {
        use crate::manifest::Origin;
        let base = AlgorithmsManifest::from_str_labeled(
            "algorithms:\n\
             \x20 a: {description: d, sensor: mono, executors: [local], local: {command: [runners/a/run]}}\n\
             \x20 b: {description: d, sensor: mono, executors: [local], local: {command: [runners/b/run, x/y]}}\n\
             \x20 c: {description: d, sensor: rgbd, executors: [local], local: {command: [python3]}}\n\
             groups: {ab: [a, b], mine: [c]}\n",
            "base",
        )
        .unwrap();
        let mut own = AlgorithmsManifest::from_str_labeled(
            "extends: builtin\nalgorithms:\n\
             \x20 a: {description: d, sensor: rgbd, executors: [local], local: {command: [runners/mine/run]}}\n\
             \x20 mine: {description: d, sensor: mono, executors: [local], local: {command: [runners/mine/run]}}\n",
            "own",
        )
        .unwrap();
        assert_eq!(own.extends, Some(crate::manifest::Extends::Builtin));
        let tmp = tempfile::tempdir().unwrap();
        // The workspace has its own copy of b's runner, not of a's.
        std::fs::create_dir_all(tmp.path().join("runners/b")).unwrap();
        std::fs::write(tmp.path().join("runners/b/run"), "#!/bin/sh\n").unwrap();
        own.merge_builtin(base, Path::new("/builtin"), tmp.path());
        own.validate("merged").unwrap();
        let names: Vec<&str> = own.algorithms.keys().map(String::as_str).collect();
        assert_eq!(names, ["a", "b", "c", "mine"]);
        assert_eq!(own.origin("a"), Origin::Replaces);
        assert_eq!(own.origin("mine"), Origin::Own);
        assert_eq!(own.origin("b"), Origin::Builtin);
        assert_eq!(own.origin("c"), Origin::Builtin);
        // The built-in group `mine` is left out: the workspace's algorithm has the name.
        assert_eq!(own.groups.keys().collect::<Vec<_>>(), ["ab"]);
        // The own replacement is kept as written.
        assert_eq!(own.algorithms["a"].sensor, Sensor::Rgbd);
        let cmd = |n: &str| own.algorithms[n].local.as_ref().unwrap().command.clone();
        assert_eq!(cmd("a"), ["runners/mine/run"]);
        // A built-in runner the workspace has stays relative (resolved in the
        // workspace), the others point into the built-in tree; bare names stay.
        assert_eq!(cmd("b"), ["runners/b/run", "x/y"]);
        assert_eq!(cmd("c"), ["python3"]);
        let mut own2 = AlgorithmsManifest::from_str_labeled(
            "extends: builtin\nalgorithms:\n\
             \x20 mine: {description: d, sensor: mono, executors: [local], local: {command: [runners/mine/run]}}\n",
            "own2",
        )
        .unwrap();
        let base = AlgorithmsManifest::from_str_labeled(
            "algorithms:\n\
             \x20 a: {description: d, sensor: mono, executors: [local], local: {command: [runners/a/run]}}\n\
             \x20 mine: {description: d, sensor: mono, executors: [local], local: {command: [runners/a/run]}}\n\
             groups: {aa: [a], mine_too: [mine]}\n",
            "base",
        )
        .unwrap();
        own2.merge_builtin(base, Path::new("/builtin"), tmp.path());
        let cmd = |n: &str| own2.algorithms[n].local.as_ref().unwrap().command.clone();
        assert_eq!(cmd("a"), ["/builtin/runners/a/run"]);
        assert_eq!(cmd("mine"), ["runners/mine/run"]);
        assert_eq!(own2.groups.keys().collect::<Vec<_>>(), ["aa", "mine_too"]);
        own2.validate("merged").unwrap();
    }
}
