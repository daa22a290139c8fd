//! Where and with what a run was made: run.json `provenance`
//! ([`crate::store::resources::Provenance`], docs/runner-api.md "Cost and
//! provenance"), gathered by `execute_run` (lifecycle.rs) on the machine that
//! executes the run — the Slurm node for `exec-run` — so the host is the one
//! the numbers were measured on.
//!
//! - evalctl's version, the commit it was built from (`build.rs`; absent
//!   when built outside a git checkout) and its enabled features;
//! - the host: hostname, CPU model, the CPUs available to evalctl (affinity
//!   and cgroup quota), memory, kernel — from `/proc`;
//! - the image (docker): its tag, the id the container ran, and the pinned
//!   inputs evalctl built it from, read back from the image's own labels
//!   (`evalctl.sources`, `evalctl.vocabulary_sha256`, written at build time),
//!   so `exec-run` needs no manifest;
//! - the ORB vocabulary's sha256: the image's label, or for local runs the
//!   digest the planner bound (`EVALCTL_ORB_VOCAB_SHA256`);
//! - the dataset archives the sequence came from with their sha256, as
//!   `fetch` verified them against the manifest or datasets.lock and recorded
//!   them in the sequence's `sequence.json`;
//! - the runner's parameters (params.yaml).

use std::io::Read;
use std::path::Path;
use std::sync::OnceLock;

use crate::store::resources::{Host, ImageProvenance, Pinned, Provenance};
use crate::store::{Invocation, RunSpec};

use crate::images::{LABEL_SOURCES, LABEL_VOCABULARY};

/// The commit evalctl was built from (`build.rs`), when known.
pub const COMMIT: Option<&str> = option_env!("EVALCTL_GIT_COMMIT");

/// What the docker engine tells about the image a run executed in.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct EngineImage {
    pub image: ImageProvenance,
    pub vocabulary_sha256: Option<String>,
}

impl EngineImage {
    /// From the tag, the image id and its labels (unknown labels ignored; a
    /// malformed `evalctl.sources` gives no sources rather than an error: the
    /// run still ran).
    pub fn from_labels(
        tag: &str,
        id: Option<String>,
        labels: &std::collections::HashMap<String, String>,
    ) -> EngineImage {
        let sources = labels
            .get(LABEL_SOURCES)
            .and_then(|s| serde_json::from_str::<Vec<Pinned>>(s).ok())
            .unwrap_or_default();
        EngineImage {
            image: ImageProvenance {
                tag: tag.to_string(),
                id,
                sources,
            },
            vocabulary_sha256: labels
                .get(LABEL_VOCABULARY)
                .filter(|v| v.len() == 64 && v.bytes().all(|b| b.is_ascii_hexdigit()))
                .cloned(),
        }
    }
}

/// The cargo features this evalctl was built with.
pub fn features() -> Vec<String> {
    let mut f = Vec::new();
    if cfg!(feature = "docker") {
        f.push("docker".to_string());
    }
    if cfg!(feature = "recordings") {
        f.push("recordings".to_string());
    }
    f
}

/// "key : value" of the first line of `text` whose key is `key`.
fn proc_field<'a>(text: &'a str, key: &str) -> Option<&'a str> {
    text.lines().find_map(|l| {
        let (k, v) = l.split_once(':')?;
        (k.trim() == key).then(|| v.trim())
    })
}

/// Parse the host from the texts of `/proc/cpuinfo` and `/proc/meminfo`.
pub fn host_from(hostname: String, cpuinfo: &str, meminfo: &str, kernel: &str, cores: u32) -> Host {
    let cpu_model = ["model name", "Model", "Hardware", "cpu model"]
        .iter()
        .find_map(|k| proc_field(cpuinfo, k))
        .unwrap_or("")
        .to_string();
    let memory_bytes = proc_field(meminfo, "MemTotal")
        .and_then(|v| v.trim_end_matches("kB").trim().parse::<u64>().ok())
        .map_or(0, |kb| kb * 1024);
    Host {
        hostname,
        cpu_model,
        cores,
        memory_bytes,
        kernel: kernel.trim().to_string(),
    }
}

/// This machine (read once per process).
pub fn host() -> Host {
    static HOST: OnceLock<Host> = OnceLock::new();
    HOST.get_or_init(|| {
        let read = |p: &str| std::fs::read_to_string(p).unwrap_or_default();
        let cores = std::thread::available_parallelism().map_or(0, |n| n.get() as u32);
        host_from(
            crate::store::lock::hostname(),
            &read("/proc/cpuinfo"),
            &read("/proc/meminfo"),
            &read("/proc/sys/kernel/osrelease"),
            cores,
        )
    })
    .clone()
}

/// The largest sequence.json read for provenance.
const MAX_SEQUENCE_JSON: u64 = 4 * 1024 * 1024;

/// The archives of `sequence.json` `sources` (file, URL, sha256), when the
/// sequence came from a download (none for `path:` folders and generated
/// sequences).
pub fn dataset_archives(sequence_dir: &Path) -> Vec<Pinned> {
    let Ok(f) = std::fs::File::open(sequence_dir.join("sequence.json")) else {
        return Vec::new();
    };
    let mut bytes = Vec::new();
    if f.take(MAX_SEQUENCE_JSON).read_to_end(&mut bytes).is_err() {
        return Vec::new();
    }
    let Ok(v) = serde_json::from_slice::<serde_json::Value>(&bytes) else {
        return Vec::new();
    };
    let text =
        |x: &serde_json::Value, k: &str| x.get(k).and_then(|s| s.as_str()).map(str::to_string);
    v.get("sources")
        .and_then(|s| s.as_array())
        .map(|a| {
            a.iter()
                .filter_map(|s| {
                    Some(Pinned {
                        name: text(s, "file")?,
                        commit: None,
                        url: text(s, "url").or_else(|| {
                            s.get("urls")
                                .and_then(|u| u.get(0))
                                .and_then(|u| u.as_str())
                                .map(str::to_string)
                        }),
                        sha256: text(s, "sha256"),
                    })
                })
                .collect()
        })
        .unwrap_or_default()
}

/// The vocabulary's sha256: the image's label (docker), else the digest the
/// planner handed a local runner.
fn vocabulary(spec: &RunSpec, image: Option<&EngineImage>) -> Option<String> {
    if let Some(v) = image.and_then(|i| i.vocabulary_sha256.clone()) {
        return Some(v);
    }
    match &spec.invocation {
        Invocation::Local { env, .. } => env.get("EVALCTL_ORB_VOCAB_SHA256").cloned(),
        Invocation::Docker { .. } => None,
    }
}

/// The provenance of a run of `spec` executed here; `image` is what the
/// docker engine reported (docker runs).
pub fn collect(spec: &RunSpec, image: Option<EngineImage>) -> Provenance {
    let vocabulary_sha256 = vocabulary(spec, image.as_ref());
    let image = match (image, &spec.invocation) {
        (Some(i), _) => Some(i.image),
        // The engine could not be asked (the run failed to start): the tag
        // and the id the planner resolved.
        (None, Invocation::Docker { image, .. }) => Some(ImageProvenance {
            tag: image.clone(),
            id: spec
                .build_identity
                .strip_prefix("docker:")
                .map(|s| s.split('+').next().unwrap_or(s).to_string()),
            sources: Vec::new(),
        }),
        (None, Invocation::Local { .. }) => None,
    };
    Provenance {
        evalctl_version: env!("CARGO_PKG_VERSION").to_string(),
        evalctl_commit: COMMIT.map(str::to_string),
        features: features(),
        host: host(),
        image,
        vocabulary_sha256,
        dataset_archives: dataset_archives(&spec.sequence_dir),
        parameters: serde_json::to_value(&spec.parameters).unwrap_or_default(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn host_fields_from_proc_texts() {
        let cpuinfo = "processor\t: 0\nvendor_id\t: GenuineIntel\nmodel name\t: Intel(R) Xeon(R) CPU @ 2.20GHz\n\nprocessor\t: 1\nmodel name\t: Intel(R) Xeon(R) CPU @ 2.20GHz\n";
        let meminfo = "MemTotal:       24576000 kB\nMemFree:         1000 kB\n";
        let h = host_from("node1".into(), cpuinfo, meminfo, "6.1.0-18-amd64\n", 2);
        assert_eq!(h.cpu_model, "Intel(R) Xeon(R) CPU @ 2.20GHz");
        assert_eq!(h.memory_bytes, 24_576_000 * 1024);
        assert_eq!(h.kernel, "6.1.0-18-amd64");
        assert_eq!((h.hostname.as_str(), h.cores), ("node1", 2));
        let arm = host_from(
            "pi".into(),
            "processor : 0\nHardware : BCM2835\n",
            "",
            "",
            4,
        );
        assert_eq!((arm.cpu_model.as_str(), arm.memory_bytes), ("BCM2835", 0));
        // This machine: something real.
        let me = host();
        assert!(
            me.memory_bytes > 0 && me.cores > 0 && !me.kernel.is_empty(),
            "{me:?}"
        );
    }

    #[test]
    fn archives_from_sequence_json() {
        let d = tempfile::tempdir().unwrap();
        assert!(dataset_archives(d.path()).is_empty());
        std::fs::write(
            d.path().join("sequence.json"),
            r#"{"sources": [{"file": "a.tgz", "url": null, "urls": ["https://m/a.tgz"], "sha256": "ab", "size": 3},
                           {"file": "b.zip", "url": "https://x/b.zip", "urls": [], "sha256": "cd", "size": 4},
                           {"nofile": true}]}"#,
        )
        .unwrap();
        let a = dataset_archives(d.path());
        assert_eq!(a.len(), 2);
        assert_eq!(
            (
                a[0].name.as_str(),
                a[0].url.as_deref(),
                a[0].sha256.as_deref()
            ),
            ("a.tgz", Some("https://m/a.tgz"), Some("ab"))
        );
        assert_eq!(a[1].url.as_deref(), Some("https://x/b.zip"));
        std::fs::write(d.path().join("sequence.json"), "not json").unwrap();
        assert!(dataset_archives(d.path()).is_empty());
    }

    #[test]
    fn image_labels_give_sources_and_vocabulary() {
        let mut labels = std::collections::HashMap::new();
        labels.insert(
            LABEL_SOURCES.to_string(),
            r#"[{"name": "ORB_SLAM2", "commit": "f2e6f51", "sha256": "00ff"}]"#.to_string(),
        );
        labels.insert(LABEL_VOCABULARY.to_string(), "a".repeat(64));
        let i = EngineImage::from_labels("evalctl/x:1", Some("sha256:1".into()), &labels);
        assert_eq!(i.image.sources.len(), 1);
        assert_eq!(i.image.sources[0].commit.as_deref(), Some("f2e6f51"));
        assert_eq!(i.vocabulary_sha256, Some("a".repeat(64)));
        labels.insert(LABEL_SOURCES.to_string(), "[broken".into());
        labels.insert(LABEL_VOCABULARY.to_string(), "not hex".into());
        let i = EngineImage::from_labels("t", None, &labels);
        assert!(i.image.sources.is_empty());
        assert_eq!(i.vocabulary_sha256, None);
    }
}
