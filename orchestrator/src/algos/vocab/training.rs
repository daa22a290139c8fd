//! Training a vocabulary: `runners/orb_slam3/train_vocabulary.py` inside the
//! algorithm's own environment (numpy + OpenCV's ORB): hierarchical
//! k-majority clustering with k = 10, L = 6 (L ≤ 4 degrades ORB-SLAM3 badly:
//! it groups features 4 levels above the leaves), IDF weights floored at
//! 0.05, on synthetic frames of this crate's renderer plus any images the
//! user points it at. On the real KITTI frames a vocabulary trained on
//! synthetic indoor frames only tracks as well as KITTI-trained ones
//! (docs/benchmarks.md, the demo on KITTI).
//!
//! Ctrl-C stops the trainer through the signal ladder ([`crate::signals::ladder`]):
//! the trainer never outlives evalctl, and nothing half-trained is installed.

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use anyhow::{bail, Context};
use nix::sys::signal::Signal;
use nix::unistd::Pid;

use super::format::{K, L};
use super::record::{put, record_for, TrainParams, VocabRecord};
use crate::adapt::synth::{self, SynthConfig};
use crate::algos::venv::PythonEnv;
use crate::signals::ladder::{LadderTarget, Rung, SignalLadder, SignalName};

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

/// How a training run is stopped on Ctrl-C / SIGTERM: SIGTERM, then SIGKILL
/// after 2 s (the trainer holds nothing worth saving).
fn stop_ladder() -> SignalLadder {
    SignalLadder {
        rungs: vec![
            Rung {
                signal: SignalName(Signal::SIGTERM),
                grace: 2.0,
            },
            Rung {
                signal: SignalName(Signal::SIGKILL),
                grace: 2.0,
            },
        ],
    }
}

/// The trainer's process group, stopped through the [`SignalLadder`].
struct TrainerGroup<'a>(&'a mut Child);

impl LadderTarget for TrainerGroup<'_> {
    fn signal(&mut self, signal: Signal) -> std::io::Result<bool> {
        if self.0.try_wait()?.is_some() {
            return Ok(false);
        }
        let group = Pid::from_raw(-(self.0.id() as i32));
        match nix::sys::signal::kill(group, signal) {
            Ok(()) => Ok(true),
            Err(nix::errno::Errno::ESRCH) => Ok(false),
            Err(e) => Err(e.into()),
        }
    }

    fn wait_stopped(&mut self, timeout: Duration) -> bool {
        let deadline = Instant::now() + timeout;
        loop {
            if !matches!(self.0.try_wait(), Ok(None)) {
                return true;
            }
            if Instant::now() >= deadline {
                return false;
            }
            std::thread::sleep(Duration::from_millis(50));
        }
    }
}

/// `cmd.output()` that honours Ctrl-C / SIGTERM once the caller installed
/// [`crate::signals::install_interrupt_handler`]: the child (in its own process
/// group, so the terminal's SIGINT reaches only evalctl) is stopped through
/// [`stop_ladder`] and reaped before `stopped()` is returned — the callers'
/// temporary folders are removed on the way out and nothing is installed.
fn output_interruptible(
    cmd: &mut Command,
    stopped: impl Fn() -> crate::signals::Interrupted,
) -> anyhow::Result<std::process::Output> {
    use std::io::Read;
    use std::os::unix::process::CommandExt;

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
    let mut interrupted = false;
    let status = loop {
        if let Some(st) = child.try_wait()? {
            break st;
        }
        if crate::signals::interrupted() {
            interrupted = true;
            if !stop_ladder().climb(&mut TrainerGroup(&mut child)).stopped {
                // The ladder ends with SIGKILL: the child cannot outlive
                // evalctl, only the kernel may still be reaping it.
                let group = Pid::from_raw(-(child.id() as i32));
                let _ = nix::sys::signal::kill(group, Signal::SIGKILL);
            }
            break child.wait()?;
        }
        std::thread::sleep(Duration::from_millis(50));
    };
    let (stdout, stderr) = (
        out.join().unwrap_or_default(),
        err.join().unwrap_or_default(),
    );
    if interrupted {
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn synthetic_frames_are_split_exactly() {
        assert_eq!(frames_per_room(60), [20, 20, 20]);
        assert_eq!(frames_per_room(2), [1, 1, 0]);
        assert_eq!(frames_per_room(7), [3, 2, 2]);
        for n in 0..50 {
            assert_eq!(frames_per_room(n).iter().sum::<usize>(), n);
        }
    }

    /// A trainer in its own process group, as [`output_interruptible`] starts it.
    /// It says `ready` once its signal dispositions are set.
    fn group_child(script: &str) -> Child {
        use std::io::BufRead;
        use std::os::unix::process::CommandExt;
        let mut child = Command::new("sh")
            .args(["-c", &format!("{script}; echo ready; sleep 30; exit 0")])
            .stdout(Stdio::piped())
            .process_group(0)
            .spawn()
            .expect("sh");
        let mut line = String::new();
        let out = child.stdout.as_mut().expect("stdout");
        std::io::BufReader::new(out)
            .read_line(&mut line)
            .expect("read");
        assert_eq!(line, "ready\n");
        child
    }

    #[test]
    fn the_stop_ladder_ends_a_trainer_that_ignores_sigterm() {
        let mut polite = group_child("true");
        let c = stop_ladder().climb(&mut TrainerGroup(&mut polite));
        assert!(c.stopped);
        let sent: Vec<&str> = c.sent.iter().map(|s| s.signal.as_str()).collect();
        assert_eq!(sent, ["SIGTERM"]);
        assert!(polite.try_wait().expect("wait").is_some(), "reaped");

        // Ignores SIGTERM (and so does its own child): SIGKILL ends the group.
        let mut stubborn = group_child("trap '' TERM");
        let c = stop_ladder().climb(&mut TrainerGroup(&mut stubborn));
        assert!(c.stopped);
        let sent: Vec<&str> = c.sent.iter().map(|s| s.signal.as_str()).collect();
        assert_eq!(sent, ["SIGTERM", "SIGKILL"]);
        let status = stubborn.wait().expect("wait");
        use std::os::unix::process::ExitStatusExt;
        assert_eq!(status.signal(), Some(libc::SIGKILL));
        // Nothing is left to signal once the group ended.
        assert!(!TrainerGroup(&mut stubborn)
            .signal(Signal::SIGTERM)
            .expect("signal"));
    }
}
