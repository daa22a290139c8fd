//! `evalctl bench sampling`: what the resource sampler costs a CPU-bound
//! runner, measured through the local executor exactly as `evalctl run`
//! executes a run, with the time series on and off.

use std::path::Path;

/// Result of [`benchmark`].
#[derive(Debug, Clone, serde::Serialize)]
pub struct BenchReport {
    /// Busy-loop processes of the workload (one per core).
    pub workers: usize,
    /// Iterations of each worker's loop.
    pub iterations: u64,
    pub runs: usize,
    /// Wall seconds of each run with the sampler on / off (alternating).
    pub with_s: Vec<f64>,
    pub without_s: Vec<f64>,
    /// The sampler's own time per run (its `cost_s`), seconds.
    pub sampler_cost_s: Vec<f64>,
    /// Samples taken per run.
    pub samples: Vec<usize>,
    pub containment: String,
}

fn median(v: &[f64]) -> f64 {
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    match s.len() {
        0 => f64::NAN,
        n if n % 2 == 1 => s[n / 2],
        n => (s[n / 2 - 1] + s[n / 2]) / 2.0,
    }
}

impl BenchReport {
    pub fn median_with(&self) -> f64 {
        median(&self.with_s)
    }
    pub fn median_without(&self) -> f64 {
        median(&self.without_s)
    }
    /// Median wall time with the sampler over median without, minus one.
    pub fn overhead(&self) -> f64 {
        self.median_with() / self.median_without() - 1.0
    }
    /// The sampler's own time as a share of the run's wall time (median).
    pub fn cost_share(&self) -> f64 {
        let shares: Vec<f64> = self
            .sampler_cost_s
            .iter()
            .zip(&self.with_s)
            .map(|(c, w)| c / w)
            .collect();
        median(&shares)
    }
}

/// The sampler's cost to a CPU-bound runner: `runs` runs each way,
/// alternating, of a local runner that starts one busy `/bin/sh` loop of
/// `iterations` per core (so the sampler competes for every core), through
/// the local executor exactly as `evalctl run` executes it, with the time
/// series on and off. The final CPU totals are read either way.
pub fn benchmark(scratch: &Path, iterations: u64, runs: usize) -> anyhow::Result<BenchReport> {
    use super::contract::{CancelToken, Executor, RunJob, RunnerPaths, StartInfo, StopPolicy};
    use crate::store::{self, Invocation, RunSpec};
    use std::collections::BTreeMap;
    let workers = std::thread::available_parallelism().map_or(1, |n| n.get());
    let runner = scratch.join("busy.sh");
    std::fs::write(
        &runner,
        format!(
            "#!/bin/sh\nbusy() {{ i=0; while [ $i -lt {iterations} ]; do i=$((i+1)); done; }}\n\
             for w in $(seq {workers}); do busy & done\nwait\n\
             cp \"$1/groundtruth.txt\" \"$3/poses.txt\"\n"
        ),
    )?;
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(&runner, std::fs::Permissions::from_mode(0o755))?;
    let seq = scratch.join("seq");
    std::fs::create_dir_all(&seq)?;
    std::fs::write(seq.join("rgb.txt"), "1.0 rgb/0.png\n")?;
    std::fs::write(seq.join("groundtruth.txt"), "1.0 0 0 0 0 0 0 1\n")?;
    std::fs::write(seq.join("calibration.yaml"), "schema: 1\n")?;
    let spec = RunSpec {
        algorithm: "bench".into(),
        build_identity: "bench".into(),
        params_hash: String::new(),
        parameters: BTreeMap::new(),
        dataset: "bench".into(),
        sequence: "seq".into(),
        sequence_sha256: String::new(),
        trial: 0,
        sequence_dir: seq.clone(),
        sequence_duration_s: 0.0,
        invocation: Invocation::Local {
            command: vec![runner.display().to_string()],
            env: BTreeMap::new(),
        },
        timeout_s: 3600.0,
        idle_s: None,
        ladder: crate::signals::ladder::SignalLadder::default(),
        limits: crate::manifest::algorithms::Limits::default(),
        alignment: crate::manifest::algorithms::Alignment::Se3,
        analysis: Default::default(),
    };
    let ex = super::local::LocalExecutor::new();
    let cancel = CancelToken::new();
    let mut report = BenchReport {
        workers,
        iterations,
        runs,
        with_s: Vec::new(),
        without_s: Vec::new(),
        sampler_cost_s: Vec::new(),
        samples: Vec::new(),
        containment: String::new(),
    };
    let bar = indicatif::ProgressBar::new(2 * runs as u64);
    bar.set_style(
        indicatif::ProgressStyle::with_template("bench sampling {bar:30} {pos}/{len} runs")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    for i in 0..2 * runs {
        if crate::signals::interrupted() {
            anyhow::bail!("interrupted");
        }
        let sampled = i % 2 == 0;
        let dir = scratch.join(format!("run-{i}"));
        std::fs::create_dir_all(&dir)?;
        std::fs::write(dir.join(store::PARAMS_YAML), "{}\n")?;
        let on_start = |_: StartInfo| {};
        let mut policy = StopPolicy::for_spec(&spec);
        if !sampled {
            policy.sample_period = None;
        }
        let job = RunJob {
            run_key: "bench",
            spec: &spec,
            run_dir: &dir,
            paths: RunnerPaths::for_run(&spec, &dir),
            policy,
            cancel: &cancel,
            on_start: &on_start,
        };
        let o = ex.execute(&job)?;
        anyhow::ensure!(
            o.exit.as_ref().and_then(|e| e.code) == Some(0),
            "bench run did not exit 0: {:?}",
            o.exit
        );
        if let Some(c) = o.containment {
            report.containment = c.to_string();
        }
        if sampled {
            report.with_s.push(o.duration_s);
            let s = o.measured.series.as_ref();
            report
                .sampler_cost_s
                .push(s.map_or(0.0, |s| s.cost().as_secs_f64()));
            report.samples.push(s.map_or(0, |s| s.rows().len()));
        } else {
            report.without_s.push(o.duration_s);
        }
        bar.inc(1);
        let _ = std::fs::remove_dir_all(&dir);
    }
    bar.finish_and_clear();
    Ok(report)
}
