//! `evalctl images bench`: what the docker executor adds beyond `docker run`
//! of the same image with the same isolation, measured on a one-frame
//! sequence with a runner that sleeps.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

use super::executor::DockerExecutor;
use super::spec::{abs, OUTPUT_MOUNT, SEQUENCE_MOUNT};
use super::user::{container_user, lend_dir};
use crate::exec::contract::{CancelToken, Executor, RunJob, RunnerPaths, StartInfo, StopPolicy};
use crate::images::{self, Images};
use crate::store::{self, Invocation};

/// Result of [`benchmark`]: wall-clock seconds per run of each way.
#[derive(Debug, Clone, serde::Serialize)]
pub struct BenchReport {
    pub image: String,
    pub workload_s: f64,
    pub runs: usize,
    /// `docker run --rm` of the same image, same mounts and isolation flags.
    pub docker_run_s: Vec<f64>,
    /// [`DockerExecutor::execute`] (create, attach, start, supervise, inspect, remove).
    pub executor_s: Vec<f64>,
}

impl BenchReport {
    fn median(v: &[f64]) -> f64 {
        let mut s = v.to_vec();
        s.sort_by(|a, b| a.total_cmp(b));
        if s.is_empty() {
            return f64::NAN;
        }
        let m = s.len() / 2;
        if s.len() % 2 == 1 {
            s[m]
        } else {
            (s[m - 1] + s[m]) / 2.0
        }
    }

    /// Median executor time over median `docker run` time, minus one.
    pub fn overhead(&self) -> f64 {
        Self::median(&self.executor_s) / Self::median(&self.docker_run_s) - 1.0
    }

    pub fn median_docker_run(&self) -> f64 {
        Self::median(&self.docker_run_s)
    }

    pub fn median_executor(&self) -> f64 {
        Self::median(&self.executor_s)
    }
}

/// Overhead of the docker executor beyond `docker run` of the same image: a
/// runner that works `workload_s` seconds (sleep) and writes poses.txt, run
/// `runs` times each way, alternating, on a one-frame sequence in `scratch`.
/// The `docker run` gets the same isolation (`--init`, network none, caps
/// dropped, no-new-privileges, user, read-only sequence mount), so the
/// difference is what the executor adds: attach + log streaming, the wait
/// task, supervision ticks, inspect, removal, run-directory bookkeeping.
pub fn benchmark(
    repo_root: &Path,
    scratch: &Path,
    workload_s: f64,
    runs: usize,
) -> anyhow::Result<BenchReport> {
    use std::process::Command;
    let ex = DockerExecutor::connect()?;
    // The bench image: FROM the local base, one POSIX-sh runner.
    let ctx_repo = scratch.join("repo");
    std::fs::create_dir_all(ctx_repo.join("dockerfiles/bench"))?;
    std::fs::create_dir_all(ctx_repo.join("runners/bench"))?;
    std::fs::write(
        ctx_repo.join("dockerfiles/bench/Dockerfile"),
        format!(
            "FROM {}\nCOPY runners/bench/ /opt/runner/\nRUN chmod 0755 /opt/runner/run\n",
            std::env::var("EVALCTL_BASE_IMAGE").unwrap_or_else(|_| images::BASE_IMAGE.to_string())
        ),
    )?;
    std::fs::write(
        ctx_repo.join("runners/bench/run"),
        format!("#!/bin/sh\nsleep {workload_s}\ncp \"$1/groundtruth.txt\" \"$3/poses.txt\"\n"),
    )?;
    let _ = repo_root;
    let tag = ex.rt.block_on(async {
        let imgs = Images::with(ex.docker.clone(), &ctx_repo, &scratch.join("logs"));
        imgs.ensure("bench", &BTreeMap::new(), &[], None)
            .await
            .map(|o| o.tag().to_string())
    })?;
    let seq = scratch.join("seq");
    std::fs::create_dir_all(&seq)?;
    std::fs::write(seq.join("rgb.txt"), "1.0 rgb/0.png\n")?;
    std::fs::write(seq.join("groundtruth.txt"), "1.0 0 0 0 0 0 0 1\n")?;
    std::fs::write(seq.join("calibration.yaml"), "schema: 1\n")?;
    // SAFETY: no preconditions.
    let (uid, gid) = unsafe { (libc::getuid(), libc::getgid()) };
    let spec = store::RunSpec {
        algorithm: "bench".into(),
        build_identity: "bench".into(),
        params_hash: String::new(),
        parameters: BTreeMap::new(),
        dataset: "bench".into(),
        sequence: "seq".into(),
        sequence_sha256: String::new(),
        trial: 0,
        sequence_dir: abs(&seq)
            .map(PathBuf::from)
            .map_err(|e| anyhow::anyhow!("{e}"))?,
        sequence_duration_s: 0.0,
        invocation: Invocation::Docker {
            image: tag.clone(),
            runner: "/opt/runner/run".into(),
            network: false,
            env: BTreeMap::new(),
        },
        timeout_s: workload_s * 10.0 + 60.0,
        idle_s: None,
        ladder: crate::signals::ladder::SignalLadder::default(),
        limits: crate::manifest::algorithms::Limits::default(),
        alignment: crate::manifest::algorithms::Alignment::Se3,
        analysis: Default::default(),
    };
    let cancel = CancelToken::new();
    let mut report = BenchReport {
        image: tag.clone(),
        workload_s,
        runs,
        docker_run_s: Vec::new(),
        executor_s: Vec::new(),
    };
    for i in 0..runs {
        // docker run, same flags.
        let out = scratch.join(format!("run-{i}"));
        std::fs::create_dir_all(&out)?;
        std::fs::write(out.join(store::PARAMS_YAML), "{}\n")?;
        let (cuid, cgid) = container_user(uid, gid);
        if (cuid, cgid) != (uid, gid) {
            lend_dir(&out, (cuid, cgid)).map_err(|e| anyhow::anyhow!("{e}"))?;
        }
        let (seq_s, out_s) = (
            abs(&seq).map_err(|e| anyhow::anyhow!("{e}"))?,
            abs(&out).map_err(|e| anyhow::anyhow!("{e}"))?,
        );
        let t0 = Instant::now();
        let st = Command::new("docker")
            .args([
                "run",
                "--rm",
                "--init",
                "--network",
                "none",
                "--cap-drop",
                "ALL",
            ])
            .args([
                "--security-opt",
                "no-new-privileges",
                "--user",
                &format!("{cuid}:{cgid}"),
            ])
            .args([
                "--mount",
                &format!("type=bind,source={seq_s},target={SEQUENCE_MOUNT},readonly"),
            ])
            .args([
                "--mount",
                &format!("type=bind,source={out_s},target={OUTPUT_MOUNT}"),
            ])
            .args(["--entrypoint", "/opt/runner/run", &tag])
            .args([
                SEQUENCE_MOUNT,
                "/data/sequence/calibration.yaml",
                OUTPUT_MOUNT,
                "/data/output/params.yaml",
            ])
            .stdout(std::process::Stdio::null())
            .status()?;
        report.docker_run_s.push(t0.elapsed().as_secs_f64());
        anyhow::ensure!(st.success(), "docker run failed: {st}");
        // The executor.
        let dir = scratch.join(format!("exec-{i}"));
        std::fs::create_dir_all(&dir)?;
        std::fs::write(dir.join(store::PARAMS_YAML), "{}\n")?;
        let on_start = |_: StartInfo| {};
        let job = RunJob {
            run_key: "bench",
            spec: &spec,
            run_dir: &dir,
            paths: RunnerPaths::for_run(&spec, &dir),
            policy: StopPolicy::for_spec(&spec),
            cancel: &cancel,
            on_start: &on_start,
        };
        let t0 = Instant::now();
        let o = ex.execute(&job)?;
        report.executor_s.push(t0.elapsed().as_secs_f64());
        anyhow::ensure!(
            o.exit.as_ref().and_then(|e| e.code) == Some(0),
            "bench run did not exit 0: {:?}",
            o.exit
        );
    }
    Ok(report)
}
