//! What a run cost and where it ran: run.json `resources` and `provenance`
//! (docs/runner-api.md "Cost and provenance").
//!
//! `resources` is measured by the executor around the run (the whole process
//! tree or container: cgroup `cpu.stat` / `memory.peak`, docker's cgroup, the
//! reaped tree's rusage), by a sampler writing `extra/resources.csv`, and from
//! the runner's `extra/frame_times.txt` (per-frame latency from the
//! algorithm's own timing). `provenance` is what tells two result trees from
//! two machines apart: evalctl's build, the host, the image and its sources,
//! the vocabulary, the dataset archive and the exact parameters.
//!
//! Every field is optional where a path cannot measure it: a missing value is
//! "not measured", never zero.

use serde::{Deserialize, Serialize};

/// File name of the sampled time series under the run's `extra/` folder.
pub const RESOURCES_CSV: &str = "resources.csv";

/// File name of the per-frame latencies under the run's `extra/` folder.
pub const FRAME_TIMES_TXT: &str = "frame_times.txt";

/// What one run cost (run.json `resources`).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Resources {
    /// Wall time of the run, seconds (start of the runner to its end).
    pub wall_s: f64,
    /// CPU time in user mode of the whole tree / container, seconds.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cpu_user_s: Option<f64>,
    /// CPU time in kernel mode, seconds.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cpu_system_s: Option<f64>,
    /// user + system, seconds.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cpu_s: Option<f64>,
    /// `cpu_s / wall_s`: the mean number of cores busy.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cpu_mean_cores: Option<f64>,
    /// The largest CPU use over one sampling period, in cores.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cpu_peak_cores: Option<f64>,
    /// Peak resident memory of the whole tree / container, bytes.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub peak_memory_bytes: Option<u64>,
    /// Where the CPU and memory figures come from ("cgroup v2", "docker
    /// cgroup", "rusage of the reaped tree", …).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub source: Option<String>,
    /// The sampled time series (`extra/resources.csv`), when sampled.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub samples: Option<Sampling>,
    /// Per-frame latency from the algorithm's own timing
    /// (`extra/frame_times.txt`), when the runner wrote it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub latency: Option<Latency>,
    /// Duration of the sequence (last frame stamp − first), seconds.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sequence_duration_s: Option<f64>,
    /// `sequence_duration_s / wall_s`. Says nothing about speed when
    /// `paced`: then the latency does.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub real_time_factor: Option<f64>,
    /// Whether the runner fed frames at the sequence's rate (from
    /// frame_times.txt's `# paced:` line); absent when it did not say.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub paced: Option<bool>,
}

/// The sampler's account of itself.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Sampling {
    /// Sampling period, seconds (≤ 0.5).
    pub period_s: f64,
    /// Number of rows in resources.csv.
    pub count: u64,
    /// The file, relative to the run folder (`extra/resources.csv`).
    pub file: String,
}

/// Per-frame latency statistics, seconds.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Latency {
    /// Frames timed.
    pub frames: u64,
    pub median_s: f64,
    pub p95_s: f64,
    pub max_s: f64,
}

/// Where and with what a run was made (run.json `provenance`).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Provenance {
    /// evalctl's version (`CARGO_PKG_VERSION`).
    pub evalctl_version: String,
    /// The git commit evalctl was built from, when known.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub evalctl_commit: Option<String>,
    /// Enabled cargo features.
    #[serde(default)]
    pub features: Vec<String>,
    /// The machine that executed the run (the Slurm node for slurm runs).
    pub host: Host,
    /// The container image, for docker (and docker-on-slurm) runs.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub image: Option<ImageProvenance>,
    /// sha256 of the vocabulary file the image holds (ORB-SLAM), when any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vocabulary_sha256: Option<String>,
    /// The dataset archive(s) the sequence came from, with their locked sha256.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub dataset_archives: Vec<Pinned>,
    /// The exact parameters the runner was given (params.yaml as a value).
    #[serde(default)]
    pub parameters: serde_json::Value,
}

/// The host a run executed on.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Host {
    pub hostname: String,
    /// `/proc/cpuinfo` "model name".
    pub cpu_model: String,
    /// CPUs available to the run (affinity / cgroup quota).
    pub cores: u32,
    /// `/proc/meminfo` MemTotal, bytes.
    pub memory_bytes: u64,
    /// `uname -r`.
    pub kernel: String,
}

/// The image a run executed in.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct ImageProvenance {
    /// The tag evalctl built (`evalctl/orb_slam2:<hash>`).
    pub tag: String,
    /// Docker's image id (`sha256:…`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub id: Option<String>,
    /// The pinned sources the image was built from.
    #[serde(default)]
    pub sources: Vec<Pinned>,
}

/// One pinned input: name, commit or URL, sha256.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Pinned {
    pub name: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub commit: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub url: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sha256: Option<String>,
}
