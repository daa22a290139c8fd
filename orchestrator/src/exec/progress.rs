//! The progress line of a batch: runs done / running / failed, the running
//! runs' frames, and an ETA.
//!
//! `evalctl run` executes runs that take as long as their sequence (runners feed
//! frames at the sequence's rate), so counting finished runs alone leaves the
//! line at `0/3 runs … ETA 0s` for the whole first run. Instead:
//!
//! - **frames**: a running run's frames done are read from the growth of its
//!   output (docs/runner-api.md): the lines of `timing.txt` (one per
//!   processed frame) or of `poses.txt` (one per tracked frame), whichever is
//!   further, counted incrementally (only the bytes appended since the last
//!   look). Frames of the run: the lines of the sequence's `rgb.txt`.
//! - **ETA**: each run is expected to take its sequence's duration
//!   (`sequence_duration_s`, realtime pacing) times a pace factor learnt from
//!   the runs that finished (their wall time over their duration; 1 before the
//!   first one ends). A running run with frames counted needs the rest of its
//!   frames at its measured frame rate; queued runs are spread over the
//!   `--jobs` workers as the pool takes them (earliest free worker first).
//!
//! indicatif draws the line on a terminal only (hidden otherwise); a ticker
//! thread of the pool refreshes it every half second.

use std::collections::BTreeMap;
use std::io::{Read, Seek, SeekFrom};
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::{Duration, Instant};

use crate::store::{RunRecord, RunState};

/// Counts the lines appended to a growing file, reading only new bytes.
#[derive(Debug, Default, Clone)]
pub struct LineCounter {
    offset: u64,
    lines: usize,
    /// Lines that start with '#' (comments) are not frames.
    at_line_start: bool,
    in_comment: bool,
    started: bool,
}

impl LineCounter {
    /// Complete non-comment lines of `path` so far (0 when it does not exist).
    /// A file that shrank (rewritten) is counted again from its start.
    pub fn poll(&mut self, path: &Path) -> usize {
        let Ok(mut f) = std::fs::File::open(path) else {
            return self.lines;
        };
        let len = f.metadata().map(|m| m.len()).unwrap_or(0);
        if len < self.offset {
            *self = LineCounter::default();
        }
        if !self.started {
            self.started = true;
            self.at_line_start = true;
        }
        if f.seek(SeekFrom::Start(self.offset)).is_err() {
            return self.lines;
        }
        let mut buf = Vec::new();
        if f.take(len - self.offset).read_to_end(&mut buf).is_err() {
            return self.lines;
        }
        for &b in &buf {
            if self.at_line_start {
                self.in_comment = b == b'#';
                self.at_line_start = false;
            }
            if b == b'\n' {
                if !self.in_comment {
                    self.lines += 1;
                }
                self.at_line_start = true;
            }
        }
        self.offset += buf.len() as u64;
        self.lines
    }
}

/// Frames of a sequence: the non-comment lines of its `rgb.txt`.
pub fn sequence_frames(sequence_dir: &Path) -> Option<usize> {
    let text = std::fs::read_to_string(sequence_dir.join("rgb.txt")).ok()?;
    let n = text
        .lines()
        .filter(|l| !l.trim().is_empty() && !l.trim_start().starts_with('#'))
        .count();
    (n > 0).then_some(n)
}

/// A run the pool is executing.
#[derive(Debug)]
struct Running {
    label: String,
    dir: PathBuf,
    frames: Option<usize>,
    expected_s: f64,
    started: Instant,
    timing: LineCounter,
    poses: LineCounter,
    done: usize,
    /// When the first frame was seen, and how many frames were done then.
    first_frame: Option<(Instant, usize)>,
}

impl Running {
    fn poll(&mut self, now: Instant) {
        let t = self.timing.poll(&self.dir.join("timing.txt"));
        let p = self.poses.poll(&self.dir.join(crate::store::POSES_TXT));
        self.done = t.max(p);
        if let Some(n) = self.frames {
            self.done = self.done.min(n);
        }
        if self.done > 0 && self.first_frame.is_none() {
            self.first_frame = Some((now, self.done));
        }
    }

    /// Seconds this run still needs.
    fn remaining_s(&self, now: Instant, pace: f64) -> f64 {
        let elapsed = now.duration_since(self.started).as_secs_f64();
        if let (Some(total), Some((t0, d0))) = (self.frames, self.first_frame) {
            let span = now.duration_since(t0).as_secs_f64();
            if self.done > d0 && span > 0.5 {
                let rate = (self.done - d0) as f64 / span;
                return (total - self.done) as f64 / rate;
            }
            // Frames started, rate not known yet: the rest at realtime pacing.
            let left = 1.0 - self.done as f64 / total.max(1) as f64;
            return self.expected_s * pace * left;
        }
        (self.expected_s * pace - elapsed).max(0.0)
    }
}

#[derive(Debug, Default)]
struct State {
    done: u64,
    failed: u64,
    running: BTreeMap<u64, Running>,
    /// Expected seconds of the runs not started yet, in pool order.
    queued: Vec<f64>,
    /// (wall seconds, expected seconds) of the finished runs.
    finished: Vec<(f64, f64)>,
}

/// The batch's progress line (see the module docs).
pub struct Progress {
    bar: indicatif::ProgressBar,
    state: Mutex<State>,
    jobs: usize,
}

/// Expected seconds of a run: its sequence's duration (realtime pacing); a
/// run that only needs its analysis takes about none.
fn expected_s(record: &RunRecord, analyse_only: bool) -> f64 {
    if analyse_only {
        0.0
    } else {
        record.spec.sequence_duration_s.max(0.0)
    }
}

impl Progress {
    /// A progress line for `runs` (record, analyse only) on `jobs` workers.
    pub fn new<'a>(runs: impl IntoIterator<Item = (&'a RunRecord, bool)>, jobs: usize) -> Self {
        let queued: Vec<f64> = runs.into_iter().map(|(r, a)| expected_s(r, a)).collect();
        let bar = indicatif::ProgressBar::new(queued.len() as u64);
        if let Ok(style) = indicatif::ProgressStyle::with_template(
            "{spinner} [{elapsed_precise}] {bar:30} {pos}/{len} runs  {msg}",
        ) {
            bar.set_style(style);
        }
        bar.enable_steady_tick(Duration::from_millis(250));
        let p = Progress {
            bar,
            state: Mutex::new(State {
                queued,
                ..State::default()
            }),
            jobs: jobs.max(1),
        };
        p.refresh();
        p
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, State> {
        match self.state.lock() {
            Ok(g) => g,
            Err(p) => p.into_inner(),
        }
    }

    /// Run `id` (its position in the batch) started in `dir`.
    pub fn started(&self, id: u64, dir: &Path, record: &RunRecord, analyse_only: bool) {
        {
            let mut s = self.lock();
            if !s.queued.is_empty() {
                s.queued.remove(0);
            }
            s.running.insert(
                id,
                Running {
                    label: format!("{} {}", record.spec.algorithm, record.spec.sequence),
                    dir: dir.to_path_buf(),
                    frames: if analyse_only {
                        None
                    } else {
                        sequence_frames(&record.spec.sequence_dir)
                    },
                    expected_s: expected_s(record, analyse_only),
                    started: Instant::now(),
                    timing: LineCounter::default(),
                    poses: LineCounter::default(),
                    done: 0,
                    first_frame: None,
                },
            );
        }
        self.refresh();
    }

    /// Run `id` ended in `state`.
    pub fn finished(&self, id: u64, state: RunState) {
        {
            let mut s = self.lock();
            if let Some(r) = s.running.remove(&id) {
                if r.expected_s > 0.0 {
                    s.finished
                        .push((r.started.elapsed().as_secs_f64(), r.expected_s));
                }
            }
            s.done += 1;
            if !state.is_success() {
                s.failed += 1;
            }
        }
        self.bar.inc(1);
        self.refresh();
    }

    /// Re-read the running runs' frame counters and redraw (the pool's ticker).
    pub fn refresh(&self) {
        let msg = {
            let mut s = self.lock();
            let now = Instant::now();
            for r in s.running.values_mut() {
                r.poll(now);
            }
            message(&s, now, self.jobs)
        };
        self.bar.set_message(msg);
    }

    /// The current line's message (for tests and logs).
    pub fn message(&self) -> String {
        let s = self.lock();
        message(&s, Instant::now(), self.jobs)
    }

    /// Print a line above the bar; off a terminal (where the bar is hidden
    /// and indicatif drops its lines) on stderr.
    pub fn println(&self, line: impl AsRef<str>) {
        if self.bar.is_hidden() {
            eprintln!("{}", line.as_ref());
        } else {
            self.bar.println(line.as_ref());
        }
    }

    /// Whether the bar is drawn (stderr is a terminal). Off a terminal the
    /// pool prints one line when each run starts and one when it ends
    /// ([`start_line`], [`end_line`]) instead.
    pub fn is_hidden(&self) -> bool {
        self.bar.is_hidden()
    }

    pub fn finish(&self) {
        self.bar.finish_and_clear();
    }
}

/// `run 3/12 started: orb_slam2_rgbd tum/rgbd_dataset_freiburg1_xyz trial 1 (key 1a2b3c4d)`.
pub fn start_line(n: usize, total: usize, record: &RunRecord, analyse_only: bool) -> String {
    format!(
        "run {n}/{total} {}: {} {}/{} trial {} (key {})",
        if analyse_only { "analysing" } else { "started" },
        record.spec.algorithm,
        record.spec.dataset,
        record.spec.sequence,
        record.spec.trial,
        short_key(&record.run_key)
    )
}

/// `run 3/12 ended: orb_slam2_rgbd tum/… trial 1: analysed in 32.8 s, ATE rmse 0.0101 m,
/// tracked 96 %` — the ATE and tracked share from the run's analysis/metrics.json when
/// it has one; the runner's tracking reason when it gave one.
pub fn end_line(n: usize, total: usize, record: &RunRecord, dir: &Path) -> String {
    let mut s = format!(
        "run {n}/{total} ended: {} {}/{} trial {}: {}",
        record.spec.algorithm,
        record.spec.dataset,
        record.spec.sequence,
        record.spec.trial,
        record.state
    );
    if let Some(d) = record.timings.duration_s {
        s.push_str(&format!(" in {d:.1} s"));
    }
    let metrics = std::fs::read(
        dir.join(crate::store::ANALYSIS_DIR)
            .join(crate::store::METRICS_JSON),
    )
    .ok()
    .and_then(|b| serde_json::from_slice::<serde_json::Value>(&b).ok());
    if let Some(m) = metrics {
        match m["ate"]["rmse"].as_f64() {
            Some(a) => s.push_str(&format!(", ATE rmse {a:.4} m")),
            None => s.push_str(", no ATE (no pose)"),
        }
        if let Some(t) = m["m1"].as_f64() {
            s.push_str(&format!(", tracked {:.0} %", 100.0 * t));
        }
    }
    if let Some(t) = &record.tracking {
        if t.reason.is_some() {
            s.push_str(&format!(" ({})", t.summary()));
        }
    }
    if !record.state.is_success() {
        if let Some(m) = record
            .message
            .as_deref()
            .or(record.analysis_error.as_deref())
        {
            s.push_str(&format!(" — {m}"));
        }
    }
    s
}

fn short_key(key: &str) -> &str {
    key.get(..12).unwrap_or(key)
}

/// The pace factor: wall time over expected time of the finished runs (their
/// medians' ratio is too noisy for three runs; the sums' ratio), 1 before any.
fn pace(finished: &[(f64, f64)]) -> f64 {
    let (wall, expected) = finished
        .iter()
        .fold((0.0, 0.0), |(w, e), (a, b)| (w + a, e + b));
    if expected > 0.0 {
        (wall / expected).clamp(0.1, 100.0)
    } else {
        1.0
    }
}

/// Seconds until every run is done: the running runs' remaining times occupy
/// their workers, each queued run goes to the earliest free worker.
pub fn eta_s(running: &[f64], queued: &[f64], jobs: usize) -> f64 {
    let mut free: Vec<f64> = running.to_vec();
    free.resize(jobs.max(running.len()).max(1), 0.0);
    for &q in queued {
        let (i, _) = free
            .iter()
            .enumerate()
            .min_by(|a, b| a.1.total_cmp(b.1))
            .unwrap_or((0, &0.0));
        free[i] += q;
    }
    free.into_iter().fold(0.0, f64::max)
}

/// "1m 05s", "42s".
pub fn duration_text(s: f64) -> String {
    let s = s.max(0.0).round() as u64;
    if s >= 3600 {
        format!("{}h {:02}m", s / 3600, (s % 3600) / 60)
    } else if s >= 60 {
        format!("{}m {:02}s", s / 60, s % 60)
    } else {
        format!("{s}s")
    }
}

fn message(s: &State, now: Instant, jobs: usize) -> String {
    let pace = pace(&s.finished);
    let running: Vec<String> = s
        .running
        .values()
        .map(|r| match r.frames {
            Some(n) => format!("{} {}/{} frames", r.label, r.done, n),
            None => r.label.clone(),
        })
        .collect();
    let remaining: Vec<f64> = s
        .running
        .values()
        .map(|r| r.remaining_s(now, pace))
        .collect();
    let queued: Vec<f64> = s.queued.iter().map(|q| q * pace).collect();
    let eta = eta_s(&remaining, &queued, jobs);
    let mut m = format!("done {}  running {}", s.done, s.running.len());
    if !running.is_empty() {
        m += &format!(" ({})", running.join(", "));
    }
    m += &format!("  failed {}  ETA {}", s.failed, duration_text(eta));
    m
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Write;

    #[test]
    fn line_counter_reads_only_growth_and_skips_comments() {
        let tmp = tempfile::tempdir().expect("tempdir");
        let p = tmp.path().join("poses.txt");
        let mut c = LineCounter::default();
        assert_eq!(c.poll(&p), 0, "no file yet");
        let mut f = std::fs::File::create(&p).expect("create");
        f.write_all(b"# timestamp tx ty tz qx qy qz qw\n1 0 0 0 0 0 0 1\n2 0 0")
            .expect("write");
        f.flush().expect("flush");
        assert_eq!(c.poll(&p), 1, "the half line is not a frame yet");
        f.write_all(b" 0 0 0 0 1\n3 0 0 0 0 0 0 1\n")
            .expect("write");
        f.flush().expect("flush");
        assert_eq!(c.poll(&p), 3);
        // Rewritten shorter: counted again.
        std::fs::write(&p, "1 0 0 0 0 0 0 1\n").expect("rewrite");
        assert_eq!(c.poll(&p), 1);
    }

    #[test]
    fn eta_spreads_queued_runs_over_the_workers() {
        // One worker: 10 s left + 35 + 35.
        assert_eq!(eta_s(&[10.0], &[35.0, 35.0], 1), 80.0);
        // Two workers: 10 → 10+35 = 45; idle → 35.
        assert_eq!(eta_s(&[10.0], &[35.0, 35.0], 2), 45.0);
        assert_eq!(eta_s(&[], &[], 1), 0.0);
        assert_eq!(duration_text(65.2), "1m 05s");
        assert_eq!(duration_text(42.0), "42s");
        assert_eq!(pace(&[]), 1.0);
        assert_eq!(pace(&[(44.0, 40.0), (22.0, 20.0)]), 1.1);
    }

    #[test]
    fn the_line_moves_while_the_first_run_executes() {
        // A 3-run batch of 35 s sequences (the demo): before any run ends the
        // ETA is the three durations, then the running run's frames show.
        let tmp = tempfile::tempdir().expect("tempdir");
        let seq = tmp.path().join("seq");
        std::fs::create_dir_all(&seq).expect("seq");
        let rgb: String = (0..300).map(|k| format!("{k} rgb/{k}.png\n")).collect();
        std::fs::write(seq.join("rgb.txt"), format!("# frames\n{rgb}")).expect("rgb");
        let mut rec = crate::store::RunRecord::planned(
            "k".into(),
            crate::store::RunSpec {
                algorithm: "orb_slam3_mono".into(),
                build_identity: "t".into(),
                params_hash: "0".into(),
                parameters: Default::default(),
                dataset: "synthetic".into(),
                sequence: "room".into(),
                sequence_sha256: "0".into(),
                trial: 0,
                sequence_dir: seq.clone(),
                sequence_duration_s: 35.0,
                invocation: crate::store::Invocation::Local {
                    command: vec!["true".into()],
                    env: Default::default(),
                },
                timeout_s: 60.0,
                idle_s: None,
                ladder: Default::default(),
                limits: Default::default(),
                alignment: crate::manifest::algorithms::Alignment::Sim3,
                analysis: Default::default(),
            },
            "local",
        );
        rec.state = RunState::Planned;
        let p = Progress::new([(&rec, false), (&rec, false), (&rec, false)], 1);
        assert_eq!(p.message(), "done 0  running 0  failed 0  ETA 1m 45s");
        let out = tmp.path().join("run");
        std::fs::create_dir_all(&out).expect("out");
        p.started(0, &out, &rec, false);
        let m = p.message();
        assert!(
            m.contains("running 1 (orb_slam3_mono room 0/300 frames)"),
            "{m}"
        );
        // 120 frames processed (timing.txt), 100 tracked (poses.txt).
        let lines = |n: usize| -> String { (0..n).map(|k| format!("{k} 0.01\n")).collect() };
        std::fs::write(out.join("timing.txt"), lines(120)).expect("timing");
        std::fs::write(out.join("poses.txt"), lines(100)).expect("poses");
        p.refresh();
        let m = p.message();
        assert!(m.contains("120/300 frames"), "{m}");
        // The rest of this run at realtime (60 % of 35 s = 21 s) + 2 × 35 s.
        assert!(m.ends_with("ETA 1m 31s"), "{m}");
        p.finished(0, RunState::Analysed);
        let m = p.message();
        assert!(m.starts_with("done 1  running 0  failed 0"), "{m}");
        p.finish();
    }
}
