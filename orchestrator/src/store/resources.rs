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

use std::io::Read;
use std::path::Path;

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
    /// Wall time evalctl spent taking the samples, seconds (the sampler's
    /// own cost; `cost_s / wall_s` is its share of the run).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cost_s: Option<f64>,
}

/// Per-frame latency statistics, seconds.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Latency {
    /// Frames timed.
    pub frames: u64,
    pub median_s: f64,
    pub p95_s: f64,
    pub max_s: f64,
    /// The file the times came from, relative to the run folder
    /// (`extra/frame_times.txt`, else `timing.txt`).
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub file: String,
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

/// The largest frame_times.txt / timing.txt read (a line per frame, ~20
/// bytes: 16 MiB is ~800 000 frames, hours of video).
pub const MAX_FRAME_TIMES_BYTES: u64 = 16 * 1024 * 1024;

/// The per-frame times a runner wrote, as read and checked.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct FrameTimes {
    /// The file, relative to the run folder.
    pub file: String,
    /// `# paced: yes|no`, when the file says.
    pub paced: Option<bool>,
    /// Seconds spent on each frame, in file order.
    pub seconds: Vec<f64>,
}

/// Open `path` for reading without following a symlink in its last
/// component and without blocking on a FIFO; only a regular file is read.
fn open_plain(path: &Path) -> std::io::Result<std::fs::File> {
    use std::os::unix::fs::OpenOptionsExt;
    let f = std::fs::OpenOptions::new()
        .read(true)
        .custom_flags(libc::O_NOFOLLOW | libc::O_NONBLOCK)
        .open(path)?;
    let meta = f.metadata()?;
    if !meta.is_file() {
        return Err(std::io::Error::other(
            "not a regular file (a runner writes plain text files here)",
        ));
    }
    Ok(f)
}

/// Read the runner's per-frame times: `extra/frame_times.txt`, else
/// `timing.txt` (the runner API's older file, same two columns). `Ok(None)`
/// when the runner wrote neither; `Err` names the file and the line and what
/// to do. Untrusted (a container wrote it): bounded, a symlink or anything
/// but a plain file is refused, and the text of a bad line is not echoed.
pub fn read_frame_times(run_dir: &Path) -> Result<Option<FrameTimes>, String> {
    let extra = run_dir.join(super::EXTRA_DIR);
    let candidates = [
        (
            extra.join(FRAME_TIMES_TXT),
            format!("{}/{FRAME_TIMES_TXT}", super::EXTRA_DIR),
        ),
        (
            run_dir.join(super::TIMING_TXT),
            super::TIMING_TXT.to_string(),
        ),
    ];
    for (i, (path, rel)) in candidates.iter().enumerate() {
        if i == 0 {
            // `extra` itself must be a folder, not a link to elsewhere.
            match std::fs::symlink_metadata(&extra) {
                Ok(m) if m.file_type().is_symlink() => {
                    return Err(format!(
                        "{}: is a symbolic link; the runner must write a plain folder `extra/`",
                        extra.display()
                    ))
                }
                Ok(m) if !m.is_dir() => continue,
                Ok(_) => {}
                Err(_) => continue,
            }
        }
        let file = match open_plain(path) {
            Ok(f) => f,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => continue,
            Err(e) if e.raw_os_error() == Some(libc::ELOOP) => {
                return Err(format!(
                    "{}: is a symbolic link; the runner must write the file itself",
                    path.display()
                ))
            }
            Err(e) => return Err(format!("{}: {e}", path.display())),
        };
        let mut bytes = Vec::new();
        file.take(MAX_FRAME_TIMES_BYTES + 1)
            .read_to_end(&mut bytes)
            .map_err(|e| format!("{}: {e}", path.display()))?;
        if bytes.len() as u64 > MAX_FRAME_TIMES_BYTES {
            return Err(format!(
                "{}: larger than {} MiB; write one `<timestamp> <seconds>` line per frame",
                path.display(),
                MAX_FRAME_TIMES_BYTES >> 20
            ));
        }
        return parse_frame_times(&bytes, rel)
            .map(Some)
            .map_err(|e| format!("{}: {e}", path.display()));
    }
    Ok(None)
}

/// Parse the text of a frame_times.txt (see docs/runner-api.md "Cost and
/// provenance"); the error names the line (1-based).
pub fn parse_frame_times(bytes: &[u8], file: &str) -> Result<FrameTimes, String> {
    let mut out = FrameTimes {
        file: file.to_string(),
        ..FrameTimes::default()
    };
    let mut paced_line = None;
    for (i, raw) in bytes.split(|&b| b == b'\n').enumerate() {
        let n = i + 1;
        let line = std::str::from_utf8(raw)
            .map_err(|_| format!("line {n}: not UTF-8 text"))?
            .trim();
        if line.is_empty() {
            continue;
        }
        if let Some(comment) = line.strip_prefix('#') {
            let c = comment.trim();
            if let Some(v) = c.strip_prefix("paced:") {
                if let Some(first) = paced_line {
                    return Err(format!(
                        "line {n}: a second `# paced:` line (the first is line {first}); write it once"
                    ));
                }
                out.paced = Some(match v.trim() {
                    "yes" => true,
                    "no" => false,
                    _ => {
                        return Err(format!(
                            "line {n}: `# paced:` must be followed by `yes` or `no`"
                        ))
                    }
                });
                paced_line = Some(n);
            }
            continue;
        }
        let fields: Vec<&str> = line.split_ascii_whitespace().collect();
        if fields.len() != 2 {
            return Err(format!(
                "line {n}: expected `<frame timestamp> <seconds spent>`, found {} field(s)",
                fields.len()
            ));
        }
        let number = |s: &str, what: &str| -> Result<f64, String> {
            match s.parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                _ => Err(format!("line {n}: the {what} field is not a finite number")),
            }
        };
        number(fields[0], "timestamp")?;
        let secs = number(fields[1], "seconds")?;
        if secs < 0.0 {
            return Err(format!("line {n}: the seconds field is negative"));
        }
        out.seconds.push(secs);
    }
    Ok(out)
}

/// Median (the mean of the two middle values for an even count), p95 and
/// max of `seconds`; `None` when empty. p95 is the nearest-rank percentile:
/// the smallest value that at least 95 % of the values do not exceed,
/// `sorted[ceil(0.95 n) - 1]` — always one of the measured values.
pub fn latency_stats(seconds: &[f64], file: &str) -> Option<Latency> {
    if seconds.is_empty() {
        return None;
    }
    let mut s = seconds.to_vec();
    s.sort_by(f64::total_cmp);
    let n = s.len();
    let median = if n % 2 == 1 {
        s[n / 2]
    } else {
        (s[n / 2 - 1] + s[n / 2]) / 2.0
    };
    // ceil(0.95 n) in integers: (95 n + 99) / 100.
    let rank = (95 * n).div_ceil(100).max(1);
    Some(Latency {
        frames: n as u64,
        median_s: median,
        p95_s: s[rank - 1],
        max_s: s[n - 1],
        file: file.to_string(),
    })
}

/// Sequence duration over wall time; `None` without a positive wall time or
/// a known duration.
pub fn real_time_factor(sequence_duration_s: Option<f64>, wall_s: f64) -> Option<f64> {
    let d = sequence_duration_s?;
    (wall_s > 0.0 && d.is_finite() && d >= 0.0).then(|| d / wall_s)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dir_with(name: &str, text: &[u8]) -> tempfile::TempDir {
        let d = tempfile::tempdir().unwrap();
        let p = if name == "timing.txt" {
            d.path().join(name)
        } else {
            std::fs::create_dir_all(d.path().join("extra")).unwrap();
            d.path().join("extra").join(name)
        };
        std::fs::write(p, text).unwrap();
        d
    }

    #[test]
    fn frame_times_are_read_with_the_paced_line_and_comments() {
        let d = dir_with(
            FRAME_TIMES_TXT,
            b"# evalctl frame times\n# paced: yes\n100.0 0.020\n\n100.1 0.010\r\n  100.2\t0.030  \n",
        );
        let f = read_frame_times(d.path()).unwrap().unwrap();
        assert_eq!(f.paced, Some(true));
        assert_eq!(f.seconds, vec![0.020, 0.010, 0.030]);
        assert_eq!(f.file, "extra/frame_times.txt");
        let d = dir_with(FRAME_TIMES_TXT, b"# paced: no\n1 0\n");
        assert_eq!(
            read_frame_times(d.path()).unwrap().unwrap().paced,
            Some(false)
        );
        // No paced line: unknown.
        let d = dir_with(FRAME_TIMES_TXT, b"1 0.5\n");
        assert_eq!(read_frame_times(d.path()).unwrap().unwrap().paced, None);
    }

    #[test]
    fn timing_txt_is_the_fallback_and_frame_times_wins() {
        let d = tempfile::tempdir().unwrap();
        assert_eq!(read_frame_times(d.path()), Ok(None));
        let d = dir_with("timing.txt", b"1.0 0.25\n1.1 0.5\n");
        let f = read_frame_times(d.path()).unwrap().unwrap();
        assert_eq!((f.file.as_str(), f.seconds.len()), ("timing.txt", 2));
        std::fs::create_dir_all(d.path().join("extra")).unwrap();
        std::fs::write(d.path().join("extra/frame_times.txt"), "1.0 0.125\n").unwrap();
        let f = read_frame_times(d.path()).unwrap().unwrap();
        assert_eq!(
            (f.file.as_str(), f.seconds.as_slice()),
            ("extra/frame_times.txt", &[0.125][..])
        );
    }

    /// Broken or hostile files: each is refused naming the file and the line
    /// (where there is one), none panics, none echoes the file's text.
    #[test]
    fn hostile_frame_times_are_refused_naming_file_and_line() {
        let huge = vec![b'#'; (MAX_FRAME_TIMES_BYTES + 10) as usize];
        let cases: Vec<(Vec<u8>, &str)> = vec![
            (
                b"1.0 0.1\nSECRET\n".to_vec(),
                "line 2: expected `<frame timestamp> <seconds spent>`, found 1 field",
            ),
            (b"1.0 0.1 9\n".to_vec(), "line 1: expected"),
            (
                b"1.0 nan\n".to_vec(),
                "line 1: the seconds field is not a finite number",
            ),
            (b"1.0 inf\n".to_vec(), "line 1: the seconds field"),
            (b"1.0 1e400\n".to_vec(), "line 1: the seconds field"),
            (b"NaN 0.1\n".to_vec(), "line 1: the timestamp field"),
            (
                b"1.0 -0.5\n".to_vec(),
                "line 1: the seconds field is negative",
            ),
            (b"1.0 0x10\n".to_vec(), "line 1: the seconds field"),
            (
                b"# paced: yes\n1 0\n# paced: no\n".to_vec(),
                "line 3: a second `# paced:` line (the first is line 1)",
            ),
            (
                b"# paced: maybe\n".to_vec(),
                "line 1: `# paced:` must be followed by `yes` or `no`",
            ),
            (b"1 0\n\xff\xfe 0.1\n".to_vec(), "line 2: not UTF-8"),
            (huge, "larger than 16 MiB"),
        ];
        for (bytes, want) in cases {
            let d = dir_with(FRAME_TIMES_TXT, &bytes);
            let e = read_frame_times(d.path()).expect_err(want);
            assert!(e.contains("extra/frame_times.txt"), "{e}");
            assert!(e.contains(want), "{want:?} not in {e}");
            assert!(!e.contains("SECRET"), "echoed the line: {e}");
        }
        // The same rules for timing.txt, named as such.
        let d = dir_with("timing.txt", b"1.0\n");
        let e = read_frame_times(d.path()).unwrap_err();
        assert!(e.contains("timing.txt: line 1"), "{e}");
    }

    #[test]
    fn links_fifos_and_folders_are_refused_not_followed_or_waited_on() {
        // A link to a file outside the run: refused, not read.
        let d = tempfile::tempdir().unwrap();
        let secret = d.path().join("secret");
        std::fs::write(&secret, "1 2\n").unwrap();
        std::fs::create_dir_all(d.path().join("run/extra")).unwrap();
        std::os::unix::fs::symlink(&secret, d.path().join("run/extra/frame_times.txt")).unwrap();
        let e = read_frame_times(&d.path().join("run")).unwrap_err();
        assert!(e.contains("frame_times.txt: is a symbolic link"), "{e}");
        // `extra` itself a link.
        let d2 = tempfile::tempdir().unwrap();
        std::fs::create_dir_all(d2.path().join("elsewhere")).unwrap();
        std::fs::write(d2.path().join("elsewhere/frame_times.txt"), "1 2\n").unwrap();
        std::fs::create_dir_all(d2.path().join("run")).unwrap();
        std::os::unix::fs::symlink(d2.path().join("elsewhere"), d2.path().join("run/extra"))
            .unwrap();
        let e = read_frame_times(&d2.path().join("run")).unwrap_err();
        assert!(e.contains("extra: is a symbolic link"), "{e}");
        // A FIFO: refused at once (a blocking open would hang evalctl forever).
        let d3 = tempfile::tempdir().unwrap();
        std::fs::create_dir_all(d3.path().join("extra")).unwrap();
        let fifo = d3.path().join("extra/frame_times.txt");
        let c = std::ffi::CString::new(fifo.as_os_str().as_encoded_bytes()).unwrap();
        // SAFETY: a valid NUL-terminated path.
        assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o644) }, 0);
        let e = read_frame_times(d3.path()).unwrap_err();
        assert!(e.contains("not a regular file"), "{e}");
        // A folder in place of the file.
        let d4 = tempfile::tempdir().unwrap();
        std::fs::create_dir_all(d4.path().join("extra/frame_times.txt")).unwrap();
        let e = read_frame_times(d4.path()).unwrap_err();
        assert!(e.contains("frame_times.txt"), "{e}");
    }

    #[test]
    fn statistics_median_nearest_rank_p95_max() {
        assert_eq!(latency_stats(&[], "f"), None);
        let one = latency_stats(&[0.5], "f").unwrap();
        assert_eq!(
            (one.median_s, one.p95_s, one.max_s, one.frames),
            (0.5, 0.5, 0.5, 1)
        );
        // 1..=20 ms shuffled: median (10 + 11) / 2, p95 = ceil(19) = 19th = 19 ms.
        let v: Vec<f64> = [
            7, 3, 20, 1, 15, 9, 12, 18, 2, 11, 5, 14, 19, 4, 16, 6, 13, 8, 17, 10,
        ]
        .iter()
        .map(|&i| i as f64 / 1000.0)
        .collect();
        let l = latency_stats(&v, "extra/frame_times.txt").unwrap();
        assert_eq!(l.frames, 20);
        assert!((l.median_s - 0.0105).abs() < 1e-15, "{l:?}");
        assert_eq!(l.p95_s, 0.019);
        assert_eq!(l.max_s, 0.020);
        // 21 values 1..=21: median 11, p95 = ceil(19.95) = 20th.
        let v: Vec<f64> = (1..=21).map(f64::from).collect();
        let l = latency_stats(&v, "f").unwrap();
        assert_eq!((l.median_s, l.p95_s, l.max_s), (11.0, 20.0, 21.0));
        // 100 values: p95 is the 95th exactly.
        let v: Vec<f64> = (1..=100).map(f64::from).collect();
        assert_eq!(latency_stats(&v, "f").unwrap().p95_s, 95.0);
    }

    #[test]
    fn real_time_factor_is_duration_over_wall() {
        assert_eq!(real_time_factor(Some(3.0), 1.5), Some(2.0));
        assert_eq!(real_time_factor(Some(3.0), 0.0), None);
        assert_eq!(real_time_factor(None, 1.0), None);
    }
}
