//! The docker engine itself: one tokio runtime and one API client shared by
//! every worker thread; [`Executor::prepare`] resolves a run's image (built
//! from its context when missing), [`Executor::execute`] runs one container
//! from create to removal — the output folder lent to the container user,
//! the logs streamed, the end awaited under `supervise`, the outcome read
//! from the engine — and gives the folder back.

use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use bollard::models::ContainerCreateBody;
use bollard::query_parameters::{CreateContainerOptionsBuilder, RemoveContainerOptionsBuilder};
use bollard::Docker;
use chrono::Utc;

use super::cgroup::ProcessCgroup;
use super::labels::{self, instance_label};
use super::logs::stream_to_logs;
use super::running::{exit_from_code, wait_for_end, Running};
use super::spec::{abs, container_body, container_name};
use super::user::{container_user, lend_dir, reclaim_tree};
use crate::exec::contract::{ExecError, Executor, Prepared, RunJob, RunOutcome, StartInfo};
use crate::exec::provenance::EngineImage;
use crate::exec::sample::Measured;
use crate::exec::supervision::{supervise, OutputWatch};
use crate::images::{self, Images};
use crate::manifest::algorithms::{Algorithm, Engine};
use crate::store::{self, Invocation, Owner};

/// Build the engine (`exec::engine(Engine::Docker)`): connect, then remove
/// the containers orphaned by dead evalctl processes.
pub fn executor() -> anyhow::Result<Box<dyn Executor>> {
    let ex = DockerExecutor::connect()?;
    match ex.remove_orphans() {
        Ok(n) if n > 0 => eprintln!(
            "docker: removed {n} container(s) left by an evalctl that is no longer running"
        ),
        Ok(_) => {}
        Err(e) => eprintln!("docker: could not look for orphaned containers: {e}"),
    }
    Ok(Box::new(ex))
}

/// The docker engine: one tokio runtime, one API client, shared by every
/// worker thread (`--jobs`); each `execute` blocks its worker on the runtime.
pub struct DockerExecutor {
    pub(super) rt: tokio::runtime::Runtime,
    pub(super) docker: Docker,
    instance: String,
}

impl DockerExecutor {
    /// Connect to the engine (`DOCKER_HOST` or the local socket).
    pub fn connect() -> anyhow::Result<Self> {
        let rt = tokio::runtime::Builder::new_multi_thread()
            .worker_threads(2)
            .enable_all()
            .thread_name("evalctl-docker")
            .build()?;
        let docker = rt.block_on(images::connect())?;
        Ok(DockerExecutor {
            rt,
            docker,
            instance: instance_label(&Owner::current()),
        })
    }

    /// The API client (for tests and tools).
    pub fn docker(&self) -> &Docker {
        &self.docker
    }

    /// Remove (force: kill + remove) every evalctl container whose owning
    /// evalctl process is dead on this host. Returns how many were removed.
    pub fn remove_orphans(&self) -> Result<usize, ExecError> {
        self.rt.block_on(labels::remove_orphans(&self.docker))
    }

    /// The containers of this evalctl instance still present (for tests).
    pub fn own_containers(&self) -> Result<Vec<String>, ExecError> {
        self.rt
            .block_on(labels::own_containers(&self.docker, &self.instance))
    }
}

fn build_log_dir() -> PathBuf {
    if let Some(p) = std::env::var_os("EVALCTL_BUILD_LOGS") {
        return PathBuf::from(p);
    }
    crate::cache::cache_root().join("build-logs")
}

impl Executor for DockerExecutor {
    fn engine(&self) -> Engine {
        Engine::Docker
    }

    fn prepare(
        &self,
        name: &str,
        algo: &Algorithm,
        manifest_dir: &Path,
    ) -> Result<Prepared, ExecError> {
        let inv = algo.docker.as_ref().ok_or_else(|| {
            ExecError::Start(format!(
                "algorithm {name:?} has no `docker:` invocation in algorithms.yaml"
            ))
        })?;
        let (tag, id) = self.rt.block_on(async {
            let imgs = Images::with(self.docker.clone(), manifest_dir, &build_log_dir());
            if images::is_context_name(&inv.image) {
                let bar = indicatif::ProgressBar::new_spinner();
                bar.enable_steady_tick(Duration::from_millis(200));
                bar.set_message(format!("image {}", inv.image));
                let r = imgs
                    .ensure(&inv.image, &inv.build_args, &inv.sources, Some(&bar))
                    .await;
                bar.finish_and_clear();
                let out = r.map_err(|e| match &e {
                    images::ImageError::Context(images::context::ContextError::HostFileMissing {
                        file,
                        ..
                    }) => ExecError::MissingHostFile {
                        file: file.clone(),
                        message: format!("image for {name:?}: {e}"),
                    },
                    _ => ExecError::Start(format!("image for {name:?}: {e}")),
                })?;
                Ok::<_, ExecError>((out.tag().to_string(), out.id().to_string()))
            } else {
                match imgs.image_id(&inv.image).await {
                    Ok(Some(id)) => Ok((inv.image.clone(), id)),
                    Ok(None) => Err(ExecError::Start(format!(
                        "image {} of algorithm {name:?} is not on this engine (no registry here: build or load it first)",
                        inv.image
                    ))),
                    Err(e) => Err(ExecError::Start(e.to_string())),
                }
            }
        })?;
        Ok(Prepared {
            invocation: Invocation::Docker {
                image: tag,
                runner: inv.runner.clone(),
                network: inv.network,
                env: inv.env.clone(),
            },
            build_identity: format!("docker:{id}"),
        })
    }

    fn execute(&self, job: &RunJob<'_>) -> Result<RunOutcome, ExecError> {
        let Invocation::Docker {
            image,
            runner,
            network,
            env,
        } = &job.spec.invocation
        else {
            return Err(ExecError::Start(
                "the docker engine got a non-docker invocation".into(),
            ));
        };
        let seq = abs(&job.paths.sequence_dir)?;
        let out = abs(&job.paths.output_dir)?;
        // SAFETY: getuid/getgid cannot fail and have no preconditions.
        let (uid, gid) = unsafe { (libc::getuid(), libc::getgid()) };
        let user = container_user(uid, gid);
        let lent = user != (uid, gid);
        if lent {
            lend_dir(&job.paths.output_dir, user)?;
        }
        let body = container_body(
            job,
            image,
            runner,
            *network,
            env,
            &seq,
            &out,
            user,
            &self.instance,
        );
        let outcome = self.execute_container(job, image, body);
        if lent {
            for e in reclaim_tree(&job.paths.output_dir, (uid, gid)) {
                eprintln!("evalctl: warning: cannot give back to uid {uid}: {e}");
            }
        }
        outcome
    }
}

impl DockerExecutor {
    /// Create the container `body` of `image`, follow it to its end, remove it.
    fn execute_container(
        &self,
        job: &RunJob<'_>,
        image: &str,
        body: ContainerCreateBody,
    ) -> Result<RunOutcome, ExecError> {
        let create_log = |name: &str| {
            std::fs::File::create(job.run_dir.join(name))
                .map_err(|e| ExecError::Start(format!("cannot create {name}: {e}")))
        };
        let mut stdout_f = create_log(store::STDOUT_LOG)?;
        let mut stderr_f = create_log(store::STDERR_LOG)?;
        let name = container_name(job.run_key);
        let opts = CreateContainerOptionsBuilder::default().name(&name).build();
        let created = self
            .rt
            .block_on(self.docker.create_container(Some(opts), body))
            .map_err(|e| {
                ExecError::Start(format!("cannot create a container from {image}: {e}"))
            })?;
        let id = created.id;
        // From here on the container exists: remove it whatever happens.
        let result = self.follow(job, &id, &mut stdout_f, &mut stderr_f);
        let rm = RemoveContainerOptionsBuilder::default().force(true).build();
        let _ = self
            .rt
            .block_on(self.docker.remove_container(&id, Some(rm)));
        result
    }

    fn follow(
        &self,
        job: &RunJob<'_>,
        id: &str,
        stdout_f: &mut std::fs::File,
        stderr_f: &mut std::fs::File,
    ) -> Result<RunOutcome, ExecError> {
        let copier = stream_to_logs(&self.rt, &self.docker, id, stdout_f, stderr_f)?;
        let started_at = Utc::now();
        let t0 = Instant::now();
        if let Err(e) = self.rt.block_on(self.docker.start_container(id, None)) {
            copier.abort();
            return Err(ExecError::Start(format!("cannot start the container: {e}")));
        }
        let exit_rx = wait_for_end(&self.rt, &self.docker, id);

        // The container's init process names its cgroup (CPU and memory
        // accounting), and the container names the image it runs.
        let inspected = self
            .rt
            .block_on(self.docker.inspect_container(id, None))
            .ok();
        let pid = inspected
            .as_ref()
            .and_then(|i| i.state.as_ref())
            .and_then(|s| s.pid)
            .filter(|p| *p > 0);
        let cgroup = pid.map(|p| ProcessCgroup::of_pid(p as u32));
        let image_id = inspected.as_ref().and_then(|i| i.image.clone());
        let full_id = id.to_string();
        (job.on_start)(StartInfo {
            runner_pid: None,
            details: BTreeMap::from([
                ("container_id".to_string(), serde_json::json!(full_id)),
                (
                    "image".to_string(),
                    serde_json::json!(match &job.spec.invocation {
                        Invocation::Docker { image, .. } => image.clone(),
                        _ => String::new(),
                    }),
                ),
            ]),
        });
        let mut running = Running::new(&self.rt, &self.docker, id, exit_rx, cgroup);
        let mut watch = OutputWatch::new(job.run_dir);
        // The cgroup enforces the memory limit; supervise must not second-guess it.
        let mut policy = job.policy.clone();
        policy.memory_limit = None;
        let sup = supervise(&mut running, &policy, &mut watch, job.cancel);
        let ended_at = Utc::now();
        let duration_s = t0.elapsed().as_secs_f64();
        // Still running after the whole ladder (engine trouble): force removal
        // happens in the caller; the exit stays unknown.
        running.ended(Duration::from_millis(200));
        let state = self
            .rt
            .block_on(self.docker.inspect_container(id, None))
            .ok()
            .and_then(|i| i.state);
        let oom_killed = state.as_ref().and_then(|s| s.oom_killed).unwrap_or(false);
        let exit = match (&running.exit, sup.exit.clone()) {
            (Some(Ok(code)), _) => Some(exit_from_code(*code)),
            (_, Some(e)) => Some(e),
            _ => state
                .as_ref()
                .filter(|s| s.running != Some(true))
                .and_then(|s| s.exit_code)
                .map(exit_from_code),
        };
        // Let the log copier drain what the container wrote before it ended.
        let _ = self
            .rt
            .block_on(async { tokio::time::timeout(Duration::from_secs(2), copier).await });
        let _ = stdout_f.flush();
        let _ = stderr_f.flush();
        let mut details = BTreeMap::new();
        if let Some(Err(e)) = &running.exit {
            details.insert("wait_error".to_string(), serde_json::json!(e));
        }
        if let Some(s) = &state {
            if let Some(err) = s.error.as_deref().filter(|e| !e.is_empty()) {
                details.insert("container_error".to_string(), serde_json::json!(err));
            }
        }
        let peak = running.sample_peak().or(sup.peak_memory_bytes);
        let image_tag = match &job.spec.invocation {
            Invocation::Docker { image, .. } => image.clone(),
            _ => String::new(),
        };
        let labels = self
            .rt
            .block_on(
                self.docker
                    .inspect_image(image_id.as_deref().unwrap_or(&image_tag)),
            )
            .ok()
            .and_then(|i| i.config)
            .and_then(|c| c.labels)
            .unwrap_or_default();
        let image = EngineImage::from_labels(&image_tag, image_id, &labels);
        let version = match running.cgroup.as_ref().and_then(|c| c.cpu.as_ref()) {
            Some((true, _)) => "v2",
            _ => "v1",
        };
        let source = if running.cpu.is_some() {
            format!(
                "docker cgroup {version}: CPU from {} (last reading while the container ran), memory from its peak",
                if version == "v2" { "cpu.stat" } else { "cpuacct" }
            )
        } else {
            "docker cgroup: memory from its peak; CPU not measured (the container's cgroup was gone before it could be read)".to_string()
        };
        Ok(RunOutcome {
            exit,
            stop_reason: sup.stop_reason,
            signals_sent: sup.signals_sent,
            started_at,
            ended_at,
            duration_s,
            stop_requested_at: sup.stop_requested_at,
            peak_memory_bytes: peak,
            oom_killed,
            poses_idle_at_stop_s: sup.poses_idle_at_stop_s,
            containment: None,
            measured: Measured {
                cpu: running.cpu,
                source: Some(source),
                series: sup.series,
            },
            image: Some(image),
            details,
        })
    }
}
