//! Benchmarks of the execution core (`evalctl bench runs`), not tests.
//!
//! 1. **Planning + resume scan** of a synthetic results tree: `S` sequences ×
//!    `A` algorithms × `T` trials (default 50 × 10 × 20 = 10 000 runs), every
//!    run already `analysed` with a realistic run.json. Timed: discovering the
//!    sequences, preparing the algorithms, building the matrix with run keys,
//!    reading every run.json the plan names and deciding its fate (what
//!    `evalctl run` does before it starts anything), and the full tree scan of
//!    `evalctl status`.
//! 2. **Local executor overhead**: the same tiny runner (`/bin/sh` script,
//!    `exit 0`) started `N` times directly (`Command::status`) and `N` times
//!    through the executor — `execute` alone (spawn in a process group, pidfd
//!    follow, supervision, reap), and the whole life cycle `execute_run`
//!    (run dir preparation, params.yaml, three atomic run.json writes).
//!    Overhead = mean difference per run.

use std::collections::BTreeMap;
use std::path::Path;
use std::time::{Duration, Instant};

use anyhow::Context;

use crate::exec::{self, CancelToken, Executor, RunJob, RunnerPaths, StopPolicy};
use crate::manifest::algorithms::AlgorithmsManifest;
use crate::store::{RunRecord, RunState};

/// Sizes of the benchmark.
#[derive(Debug, Clone, Copy)]
pub struct BenchSizes {
    pub sequences: usize,
    pub algorithms: usize,
    pub trials: u32,
    /// Runner invocations for the executor overhead.
    pub executions: usize,
}

fn write_sequence(dir: &Path, i: usize) -> std::io::Result<()> {
    std::fs::create_dir_all(dir)?;
    let mut rgb = String::new();
    let mut gt = String::new();
    for k in 0..30 {
        let t = 1000.0 + k as f64 / 30.0;
        rgb += &format!("{t:.6} rgb/{k}.png\n");
        gt += &format!("{t:.6} {} 0 0 0 0 0 1\n", k as f64 * 0.01);
    }
    std::fs::write(dir.join("rgb.txt"), rgb)?;
    std::fs::write(dir.join("groundtruth.txt"), gt)?;
    std::fs::write(dir.join("calibration.yaml"), "fx: 500\n")?;
    std::fs::write(
        dir.join("sequence.json"),
        format!("{{\"sha256\": \"{i:064x}\", \"tags\": [\"bench\"]}}"),
    )
}

fn median(mut v: Vec<Duration>) -> Duration {
    v.sort();
    v[v.len() / 2]
}

/// Run both benchmarks in `work` (a scratch directory) and print the figures.
pub fn run(work: &Path, sizes: BenchSizes) -> anyhow::Result<()> {
    let data = work.join("data");
    let results = work.join("results");
    let runner = work.join("runner.sh");
    std::fs::create_dir_all(work)?;
    std::fs::write(&runner, "#!/bin/sh\nexit 0\n")?;
    let mut perm = std::fs::metadata(&runner)?.permissions();
    std::os::unix::fs::PermissionsExt::set_mode(&mut perm, 0o755);
    std::fs::set_permissions(&runner, perm)?;
    for i in 0..sizes.sequences {
        write_sequence(&data.join("bench").join(format!("seq_{i:04}")), i)?;
    }
    let mut yaml = String::from("algorithms:\n");
    for a in 0..sizes.algorithms {
        yaml += &format!(
            "  algo_{a:02}:\n    description: bench\n    sensor: mono\n    executors: [local]\n    \
             local: {{ command: [{}] }}\n    parameters: {{ n: {a} }}\n",
            runner.display()
        );
    }
    let manifest_path = work.join("algorithms.yaml");
    std::fs::write(&manifest_path, &yaml)?;
    let names: Vec<String> = (0..sizes.algorithms)
        .map(|a| format!("algo_{a:02}"))
        .collect();

    // The matrix, as `evalctl run` plans it.
    let plan_once = || -> anyhow::Result<Vec<super::PlannedRun>> {
        let manifest = AlgorithmsManifest::load(&manifest_path)?;
        let local = exec::local::LocalExecutor::new();
        let mut prepared = BTreeMap::new();
        for n in &names {
            let algo = manifest.get(n).map_err(anyhow::Error::msg)?;
            prepared.insert(n.clone(), local.prepare(n, algo, work)?);
        }
        let seqs = super::discover(&data, "bench")?;
        let seqs = super::Selection::default().apply(seqs)?;
        Ok(super::plan(
            &manifest,
            &names,
            &seqs,
            sizes.trials,
            &prepared,
            &results,
        )?)
    };
    let planned = plan_once()?;
    eprintln!("bench: writing {} analysed run records…", planned.len());
    for p in &planned {
        let mut r = RunRecord::planned(p.key.clone(), p.spec.clone(), "local");
        r.state = RunState::Analysed;
        r.execution_state = Some(RunState::Succeeded);
        r.attempt = 1;
        r.message = Some("the runner exited with code 0".into());
        r.save(&p.dir)?;
    }
    // Warm the page cache once, then time.
    let _ = crate::store::scan::scan(&results);
    let mut t_plan = Vec::new();
    let mut t_resume = Vec::new();
    let mut t_scan = Vec::new();
    for _ in 0..5 {
        let t0 = Instant::now();
        let planned = plan_once()?;
        let t1 = Instant::now();
        let dirs: Vec<_> = planned.iter().map(|p| p.dir.clone()).collect();
        let existing = crate::store::scan::load_many(&dirs);
        let decisions: Vec<_> = existing
            .iter()
            .map(|e| super::decide(e.as_ref(), super::Mode::Resume))
            .collect();
        let t2 = Instant::now();
        anyhow::ensure!(
            decisions
                .iter()
                .all(|d| matches!(d, super::Decision::Skip(_))),
            "every run should be skipped on resume"
        );
        let scanned = crate::store::scan::scan(&results);
        let t3 = Instant::now();
        anyhow::ensure!(scanned.len() == planned.len(), "scan found every run");
        t_plan.push(t1 - t0);
        t_resume.push(t2 - t1);
        t_scan.push(t3 - t2);
    }
    let (p, r, s) = (median(t_plan), median(t_resume), median(t_scan));
    println!(
        "planning + resume scan of {} runs: {:.0} ms (plan {:.0} ms, resume scan {:.0} ms); full results scan (status) {:.0} ms  [median of 5, {} threads]",
        planned.len(),
        (p + r).as_secs_f64() * 1e3,
        p.as_secs_f64() * 1e3,
        r.as_secs_f64() * 1e3,
        s.as_secs_f64() * 1e3,
        rayon::current_num_threads()
    );

    // Executor overhead.
    let one = planned.first().context("no run planned")?;
    let run_dir = work.join("exec-run");
    std::fs::create_dir_all(&run_dir)?;
    let paths = RunnerPaths::for_run(&one.spec, &run_dir);
    let n = sizes.executions.max(1);
    let t0 = Instant::now();
    for _ in 0..n {
        let st = std::process::Command::new(&runner)
            .arg(&paths.sequence_dir)
            .arg(&paths.calibration)
            .arg(&paths.output_dir)
            .arg(&paths.params)
            .stdin(std::process::Stdio::null())
            .status()?;
        anyhow::ensure!(st.success(), "runner failed");
    }
    let direct = t0.elapsed() / n as u32;
    let local = exec::local::LocalExecutor::new();
    let cancel = CancelToken::new();
    let on_start = |_: exec::StartInfo| {};
    let t0 = Instant::now();
    for _ in 0..n {
        let job = RunJob {
            run_key: &one.key,
            spec: &one.spec,
            run_dir: &run_dir,
            paths: paths.clone(),
            policy: StopPolicy::for_spec(&one.spec),
            cancel: &cancel,
            on_start: &on_start,
        };
        let out = local.execute(&job)?;
        anyhow::ensure!(out.exit.and_then(|e| e.code) == Some(0), "runner failed");
    }
    let executed = t0.elapsed() / n as u32;
    let t0 = Instant::now();
    for _ in 0..n {
        let mut rec = RunRecord::planned(one.key.clone(), one.spec.clone(), "local");
        exec::execute_run(&local, &run_dir, &mut rec, &cancel)?;
    }
    let lifecycle = t0.elapsed() / n as u32;
    let ms = |d: Duration| d.as_secs_f64() * 1e3;
    println!(
        "local executor, {n} runs of a `exit 0` runner: direct spawn+wait {:.2} ms/run; \
         execute {:.2} ms/run (overhead {:.2} ms); full life cycle incl. run.json writes {:.2} ms/run (overhead {:.2} ms)",
        ms(direct),
        ms(executed),
        ms(executed.saturating_sub(direct)),
        ms(lifecycle),
        ms(lifecycle.saturating_sub(direct))
    );
    Ok(())
}
