//! `evalctl bench analysis`: time `ape`/`rpe` of this evalctl (whole
//! processes) on generated 10k/100k/1M-pose TUM pairs beside evo 1.38.1, with
//! the peak RSS from `/usr/bin/time -v`, and posetools' TUM parse beside a
//! plain one. Meant for a release build; the table goes to stdout row by row.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{bail, Context};
use posetools::io;
use posetools::Track;

use crate::fsutil::write_atomic;

/// What `evalctl bench analysis` measures.
#[derive(Debug, Clone)]
pub struct AnalysisBench {
    /// Track sizes to generate.
    pub sizes: Vec<usize>,
    /// Working directory for the generated files.
    pub dir: PathBuf,
    /// Python virtual environment holding evo (created with evo==1.38.1 if missing).
    pub evo_venv: PathBuf,
    /// Skip evo (only time evalctl).
    pub no_evo: bool,
    /// Skip evo runs on tracks larger than this.
    pub evo_max_size: usize,
}

/// One timed process run.
struct Timing {
    wall: f64,
    rss_mb: Option<f64>,
}

/// Run `prog args` under `/usr/bin/time -v` (when present) for the peak RSS;
/// wall time is measured here. stdout is discarded.
fn time_process(prog: &Path, args: &[String]) -> anyhow::Result<Timing> {
    let gnu_time = Path::new("/usr/bin/time");
    let mut cmd = if gnu_time.exists() {
        let mut c = std::process::Command::new(gnu_time);
        c.arg("-v").arg(prog);
        c
    } else {
        std::process::Command::new(prog)
    };
    cmd.args(args).stdout(std::process::Stdio::null());
    let start = Instant::now();
    let out = cmd
        .output()
        .with_context(|| format!("cannot run {}", prog.display()))?;
    let wall = start.elapsed().as_secs_f64();
    let err = String::from_utf8_lossy(&out.stderr);
    if !out.status.success() {
        bail!("{} {:?} failed: {}", prog.display(), args, err.trim());
    }
    let rss_mb = err
        .lines()
        .find_map(|l| l.trim().strip_prefix("Maximum resident set size (kbytes):"))
        .and_then(|v| v.trim().parse::<f64>().ok())
        .map(|kb| kb / 1024.0);
    Ok(Timing { wall, rss_mb })
}

/// Make sure `venv/bin/evo_ape` exists: create the venv and install evo 1.38.1.
fn ensure_evo(venv: &Path) -> anyhow::Result<PathBuf> {
    let bin = venv.join("bin");
    if bin.join("evo_ape").exists() {
        return Ok(bin);
    }
    eprintln!("bench: installing evo==1.38.1 into {} …", venv.display());
    let st = std::process::Command::new("python3")
        .args(["-m", "venv"])
        .arg(venv)
        .status()
        .context("cannot run python3 -m venv")?;
    if !st.success() {
        bail!("python3 -m venv {} failed", venv.display());
    }
    let st = std::process::Command::new(bin.join("pip"))
        .args(["install", "-q", "evo==1.38.1"])
        .status()
        .context("cannot run pip")?;
    if !st.success() {
        bail!("pip install evo==1.38.1 failed");
    }
    Ok(bin)
}

/// Generate (or reuse) a ground truth / estimate pair of `n` poses: GT at 100 Hz,
/// the estimate a Sim3-transformed, noisy copy with stamps 2 ms later.
fn bench_pair(dir: &Path, n: usize) -> anyhow::Result<(PathBuf, PathBuf)> {
    use rand::{Rng, SeedableRng};
    let gt_path = dir.join(format!("gt_{n}.txt"));
    let est_path = dir.join(format!("est_{n}.txt"));
    if gt_path.exists() && est_path.exists() {
        return Ok((gt_path, est_path));
    }
    let gt = Track::synthetic(n, 100.0, 1.3e9, 42);
    let tf = posetools::Sim3::new(
        nalgebra::UnitQuaternion::from_euler_angles(0.1, -0.2, 0.6),
        nalgebra::Vector3::new(1.0, -2.0, 0.5),
        0.8,
    );
    let mut est = gt.transformed(&tf.inverse());
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    for (t, p) in est.stamps.iter_mut().zip(est.positions.iter_mut()) {
        *t += 0.002;
        *p += nalgebra::Vector3::new(
            rng.random_range(-0.005..0.005),
            rng.random_range(-0.005..0.005),
            rng.random_range(-0.005..0.005),
        );
    }
    write_atomic(&gt_path, io::tum::to_string_fixed(&gt, 6, 6).as_bytes())?;
    write_atomic(&est_path, io::tum::to_string_fixed(&est, 6, 6).as_bytes())?;
    Ok((gt_path, est_path))
}

/// The baseline of the parse target: the simplest correct single-thread parse
/// (lines, whitespace split, `str::parse::<f64>`, no validation).
fn plain_parse(text: &str) -> Vec<[f64; 8]> {
    let mut out = Vec::with_capacity(text.len() / 60);
    for line in text.lines() {
        if line.starts_with('#') || line.trim().is_empty() {
            continue;
        }
        let mut row = [0.0; 8];
        for (slot, tok) in row.iter_mut().zip(line.split_ascii_whitespace()) {
            *slot = tok.parse().unwrap_or(f64::NAN);
        }
        out.push(row);
    }
    out
}

fn best_of<F: FnMut() -> usize>(runs: usize, mut f: F) -> (f64, usize) {
    let mut best = f64::INFINITY;
    let mut n = 0;
    for _ in 0..runs {
        let t = Instant::now();
        n = f();
        best = best.min(t.elapsed().as_secs_f64());
    }
    (best, n)
}

fn fmt_rss(t: &Timing) -> String {
    t.rss_mb
        .map(|m| format!("{m:.0} MB"))
        .unwrap_or_else(|| "-".into())
}

/// Run the benchmark `b` and print its table.
pub fn run(b: &AnalysisBench) -> anyhow::Result<()> {
    if cfg!(debug_assertions) {
        eprintln!(
            "bench: warning: this evalctl is a debug build; run \
             `cargo run --release -p evalctl -- bench analysis` for meaningful figures"
        );
    }
    std::fs::create_dir_all(&b.dir)
        .with_context(|| format!("cannot create {}", b.dir.display()))?;
    let me = std::env::current_exe().context("cannot locate the evalctl binary")?;
    let evo_bin = if b.no_evo {
        None
    } else {
        Some(ensure_evo(&b.evo_venv)?)
    };
    let s = |v: &[&str]| v.iter().map(|x| x.to_string()).collect::<Vec<String>>();
    println!("| case | poses | evalctl wall | evalctl RSS | evo wall | evo RSS | ratio |");
    println!("|---|---|---|---|---|---|---|");
    for &n in &b.sizes {
        eprintln!("bench: generating {n}-pose pair …");
        let (gt, est) = bench_pair(&b.dir, n)?;
        let (g, e) = (gt.display().to_string(), est.display().to_string());
        let mut cases: Vec<(&str, Vec<String>, Vec<String>, &str)> = vec![
            (
                "ape --align sim3",
                s(&["ape", &g, &e, "--align", "sim3"]),
                s(&["tum", &g, &e, "-as", "--no_warnings"]),
                "evo_ape",
            ),
            (
                "rpe --delta 1 --delta-unit f",
                s(&["rpe", &g, &e, "--delta", "1", "--delta-unit", "f"]),
                s(&[
                    "tum",
                    &g,
                    &e,
                    "--delta",
                    "1",
                    "--delta_unit",
                    "f",
                    "--no_warnings",
                ]),
                "evo_rpe",
            ),
        ];
        if n <= 10_000 {
            cases.push((
                "rpe --all-pairs --delta 10 --delta-unit deg",
                s(&[
                    "rpe",
                    &g,
                    &e,
                    "--all-pairs",
                    "--delta",
                    "10",
                    "--delta-unit",
                    "deg",
                ]),
                s(&[
                    "tum",
                    &g,
                    &e,
                    "--all_pairs",
                    "--delta",
                    "10",
                    "--delta_unit",
                    "d",
                    "--no_warnings",
                ]),
                "evo_rpe",
            ));
        }
        for (name, ours, theirs, evo_cmd) in cases {
            eprintln!("bench: {name} on {n} poses …");
            // Best of 3 for ours (cheap); the file cache is warm for both.
            let mut mine = time_process(&me, &ours)?;
            for _ in 0..2 {
                let t = time_process(&me, &ours)?;
                if t.wall < mine.wall {
                    mine = t;
                }
            }
            let evo = match &evo_bin {
                Some(bin) if n <= b.evo_max_size => {
                    Some(time_process(&bin.join(evo_cmd), &theirs)?)
                }
                _ => None,
            };
            let (ew, er, ratio) = match &evo {
                Some(t) => (
                    format!("{:.3} s", t.wall),
                    fmt_rss(t),
                    format!("{:.1}×", t.wall / mine.wall),
                ),
                None => ("-".into(), "-".into(), "-".into()),
            };
            println!(
                "| {name} | {n} | {:.3} s | {} | {ew} | {er} | {ratio} |",
                mine.wall,
                fmt_rss(&mine)
            );
        }
    }
    // Parse speed against a plain parse of the largest file.
    if let Some(&n) = b.sizes.iter().max() {
        let (gt, _) = bench_pair(&b.dir, n)?;
        let text = std::fs::read_to_string(&gt)?;
        // Alternated, best of 7 each: a load that comes and goes hits both.
        let (mut ours, mut plain) = (f64::INFINITY, f64::INFINITY);
        let (mut rows, mut prow) = (0, 0);
        for _ in 0..7 {
            let (t, n) = best_of(1, || {
                io::tum::parse(&text, "bench")
                    .map(|l| l.track.len())
                    .unwrap_or(0)
            });
            (ours, rows) = (ours.min(t), n);
            let (t, n) = best_of(1, || plain_parse(&text).len());
            (plain, prow) = (plain.min(t), n);
        }
        if rows != prow {
            bail!("parse mismatch: {rows} vs {prow} rows");
        }
        println!();
        println!(
            "parse {n} poses ({:.0} MB, best of 7, alternated): posetools {:.3} s, plain \
             split+parse {:.3} s, ratio {:.2} ({:.2}× faster)",
            text.len() as f64 / 1e6,
            ours,
            plain,
            ours / plain,
            plain / ours
        );
    }
    Ok(())
}
