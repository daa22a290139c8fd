//! The `docker` engine: one container per run, through the Docker Engine API
//! (bollard), behind the same [`Executor`] contract and signal ladder as
//! `local`.
//!
//! ## A run's container
//!
//! - **Image.** [`Executor::prepare`] turns the manifest's `docker.image` into
//!   a concrete tag: a build-context name (`orb_slam3_wheel`) is built if its
//!   content tag `evalctl/<name>:<hash>` is missing ([`crate::images`]); a full
//!   reference (`evalctl/x:1`, `ubuntu:20.04`) must exist. The image ID is the
//!   build identity that enters the run key.
//! - **Command.** `entrypoint = [runner]`, `cmd = [/data/sequence,
//!   /data/sequence/calibration.yaml, /data/output, /data/output/params.yaml]`
//!   (docs/runner-api.md). No shell.
//! - **Mounts.** The sequence folder read-only at `/data/sequence`, the run
//!   folder read-write at `/data/output` (bind mounts by `Mount` objects, so a
//!   `:` in a path cannot change their meaning).
//! - **Isolation.** Network `none` unless `docker.network: true`; `cap_drop:
//!   ALL`; `no-new-privileges`; memory (+ swap = memory, i.e. no swap), CPUs
//!   (`nano_cpus`) and pids limits from `limits`; `init: true`, so PID 1 is
//!   docker-init (tini) and the runner gets the ladder's SIGINT/SIGTERM with
//!   default dispositions — a runner that is PID 1 itself would silently
//!   ignore every signal it has no handler for, unlike under `local`.
//! - **User.** Never root. An unprivileged invoker's uid:gid is used as is,
//!   so output files belong to the user. When evalctl itself runs as root the
//!   container runs as `nobody` (65534:65534): the output folder is handed to
//!   nobody for the run and everything in it is handed back to the invoking
//!   uid:gid when the container has ended (whatever the outcome), so the
//!   files still belong to the invoking user. This works because evalctl's
//!   atomic writes create files 0666 minus umask (readable by nobody).
//! - **Headless.** `QT_QPA_PLATFORM=offscreen`, `MPLBACKEND=Agg`, no
//!   `DISPLAY`, `HOME=/tmp`, `PYTHONUNBUFFERED=1`, plus `docker.env`.
//! - **Labels.** `evalctl.run_key`, `evalctl.instance` (this evalctl process:
//!   host, pid, start ticks, boot id — see [`crate::store::Owner`]),
//!   `evalctl.run_dir`. When a docker executor starts it removes every
//!   container whose instance is a dead process on this host
//!   ([`remove_orphans`]): the containers of an evalctl that was SIGKILLed.
//!   Their runs are still `running` with a dead owner in run.json and are
//!   re-run by the resume logic of `evalctl run`.
//!
//! ## Following it
//!
//! Output is attached before the start and streamed to `stdout.log` /
//! `stderr.log` as it arrives. A background task waits for the end
//! (`wait_container`; bollard 0.21 reports any non-zero exit as
//! `DockerContainerWaitError { code }` — that is an outcome, not a failure).
//! [`super::supervise`] runs the timeout, idle watchdog and cancellation
//! exactly as for `local`; the ladder's signals go through the kill API.
//! Memory is enforced by the container's cgroup, so supervise gets no memory
//! limit here; OOM is read from the container state (`State.OOMKilled`). The
//! peak is the cgroup's `memory.max_usage_in_bytes` (v1) or `memory.peak` (v2),
//! sampled while the container runs. The container is removed at the end,
//! whatever happened.
//!
//! **Exit codes.** docker-init exits with 128 + N when the runner died of
//! signal N, the shell convention; codes 129–192 are therefore reported as
//! "killed by signal N", as `local` would see the process end. A runner that
//! literally calls `exit(137)` is indistinguishable from one killed by SIGKILL.

use std::collections::{BTreeMap, HashMap};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::mpsc;
use std::time::{Duration, Instant};

use bollard::models::{ContainerCreateBody, HostConfig, Mount, MountType};
use bollard::query_parameters::{
    AttachContainerOptionsBuilder, CreateContainerOptionsBuilder, KillContainerOptionsBuilder,
    ListContainersOptionsBuilder, RemoveContainerOptionsBuilder,
};
use bollard::Docker;
use chrono::Utc;
use futures_util::StreamExt;
use nix::sys::signal::Signal;

use super::{
    supervise, ExecError, Executor, OutputWatch, Prepared, RunJob, RunOutcome, StartInfo,
    Supervised,
};
use crate::exec::ladder::LadderTarget;
use crate::images::{self, Images};
use crate::manifest::algorithms::{Algorithm, Engine};
use crate::store::{self, ExitStatus, Invocation, Liveness, Owner};

/// Label: the run key of the container's run.
pub const LABEL_RUN_KEY: &str = "evalctl.run_key";
/// Label: the evalctl process that owns the container (see [`instance_label`]).
pub const LABEL_INSTANCE: &str = "evalctl.instance";
/// Label: the host path of the run folder.
pub const LABEL_RUN_DIR: &str = "evalctl.run_dir";

/// Mount points inside the container (docs/runner-api.md).
pub const SEQUENCE_MOUNT: &str = "/data/sequence";
pub const OUTPUT_MOUNT: &str = "/data/output";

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
    rt: tokio::runtime::Runtime,
    docker: Docker,
    instance: String,
}

/// `evalctl.instance` of this process: `host/pid/start_ticks/boot_id`.
pub fn instance_label(o: &Owner) -> String {
    format!("{}/{}/{}/{}", o.host, o.pid, o.start_ticks, o.boot_id)
}

/// Parse an `evalctl.instance` label back into an owner.
pub fn parse_instance(label: &str) -> Option<Owner> {
    let mut it = label.splitn(4, '/');
    let host = it.next()?.to_string();
    let pid = it.next()?.parse().ok()?;
    let start_ticks = it.next()?.parse().ok()?;
    let boot_id = it.next()?.to_string();
    Some(Owner {
        host,
        pid,
        start_ticks,
        boot_id,
        since: Utc::now(),
    })
}

fn engine_err(e: impl std::fmt::Display) -> ExecError {
    ExecError::Engine(format!("Docker engine: {e}"))
}

/// Exit status from a container exit code (see the module docs).
pub fn exit_from_code(code: i64) -> ExitStatus {
    if (129..=192).contains(&code) {
        let n = (code - 128) as i32;
        ExitStatus {
            code: None,
            signal: Some(n),
            signal_name: Signal::try_from(n).ok().map(|s| s.as_str().to_string()),
        }
    } else {
        ExitStatus {
            code: Some(code as i32),
            signal: None,
            signal_name: None,
        }
    }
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
        self.rt.block_on(async {
            let filters = HashMap::from([("label", vec![LABEL_INSTANCE])]);
            let opts = ListContainersOptionsBuilder::default()
                .all(true)
                .filters(&filters)
                .build();
            let list = self
                .docker
                .list_containers(Some(opts))
                .await
                .map_err(engine_err)?;
            let mut n = 0;
            for c in list {
                let (Some(id), Some(labels)) = (c.id, c.labels) else {
                    continue;
                };
                let Some(owner) = labels.get(LABEL_INSTANCE).and_then(|l| parse_instance(l)) else {
                    continue;
                };
                if owner.liveness() != Liveness::Dead {
                    continue;
                }
                let rm = RemoveContainerOptionsBuilder::default().force(true).build();
                match self.docker.remove_container(&id, Some(rm)).await {
                    Ok(()) => n += 1,
                    Err(bollard::errors::Error::DockerResponseServerError {
                        status_code: 404,
                        ..
                    }) => {}
                    Err(e) => return Err(engine_err(e)),
                }
            }
            Ok(n)
        })
    }

    /// The containers of this evalctl instance still present (for tests).
    pub fn own_containers(&self) -> Result<Vec<String>, ExecError> {
        self.rt.block_on(async {
            let label = format!("{LABEL_INSTANCE}={}", self.instance);
            let filters = HashMap::from([("label", vec![label.as_str()])]);
            let opts = ListContainersOptionsBuilder::default()
                .all(true)
                .filters(&filters)
                .build();
            let list = self
                .docker
                .list_containers(Some(opts))
                .await
                .map_err(engine_err)?;
            Ok(list.into_iter().filter_map(|c| c.id).collect())
        })
    }
}

fn build_log_dir() -> PathBuf {
    if let Some(p) = std::env::var_os("EVALCTL_BUILD_LOGS") {
        return PathBuf::from(p);
    }
    crate::cache::cache_root().join("build-logs")
}

/// `nobody:nogroup` on Debian, the user a root invoker's containers run as.
pub const NOBODY: (u32, u32) = (65534, 65534);

/// The uid:gid the container runs as, for an invoking `(uid, gid)`: the same
/// for an unprivileged invoker, [`NOBODY`] for root (see the module docs).
pub fn container_user(uid: u32, gid: u32) -> (u32, u32) {
    if uid == 0 {
        NOBODY
    } else {
        (uid, gid)
    }
}

/// Hand `dir` (not recursively) to `owner` so a container running as that
/// user can create its outputs there.
fn lend_dir(dir: &Path, owner: (u32, u32)) -> Result<(), ExecError> {
    std::os::unix::fs::lchown(dir, Some(owner.0), Some(owner.1)).map_err(|e| {
        ExecError::Start(format!(
            "cannot hand {} to the container user: {e}",
            dir.display()
        ))
    })
}

/// Give everything under `dir` (and `dir` itself) back to `owner`; symlinks
/// are re-owned, never followed. Errors are collected, not fatal: a file the
/// runner made unreadable must not turn a finished run into an evalctl error.
fn reclaim_tree(dir: &Path, owner: (u32, u32)) -> Vec<String> {
    let mut errors = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        if let Err(e) = std::os::unix::fs::lchown(&d, Some(owner.0), Some(owner.1)) {
            errors.push(format!("{}: {e}", d.display()));
        }
        let Ok(entries) = std::fs::read_dir(&d) else {
            continue;
        };
        for entry in entries.flatten() {
            let path = entry.path();
            match entry.file_type() {
                Ok(t) if t.is_dir() => stack.push(path),
                _ => {
                    if let Err(e) = std::os::unix::fs::lchown(&path, Some(owner.0), Some(owner.1)) {
                        errors.push(format!("{}: {e}", path.display()));
                    }
                }
            }
        }
    }
    errors
}

fn abs(p: &Path) -> Result<String, ExecError> {
    let c = p
        .canonicalize()
        .map_err(|e| ExecError::Start(format!("{}: {e}", p.display())))?;
    c.to_str()
        .map(str::to_string)
        .ok_or_else(|| ExecError::Start(format!("{} is not a UTF-8 path", c.display())))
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
        let outcome = self.execute_container(job, image, runner, *network, env, &seq, &out, user);
        if lent {
            for e in reclaim_tree(&job.paths.output_dir, (uid, gid)) {
                eprintln!("evalctl: warning: cannot give back to uid {uid}: {e}");
            }
        }
        outcome
    }
}

/// A started container as [`supervise`] and the ladder see it.
struct Running<'a> {
    ex: &'a DockerExecutor,
    id: String,
    exit_rx: mpsc::Receiver<Result<i64, String>>,
    exit: Option<Result<i64, String>>,
    cgroup_peak: Vec<PathBuf>,
    peak: Option<u64>,
    /// The container's cgroup (from its init process), while it exists.
    cgroup: Option<super::sample::ProcessCgroup>,
    /// The last CPU reading of the container's cgroup: the engine removes
    /// the cgroup when the container ends, so this is the total.
    cpu: Option<super::sample::CpuTimes>,
    cpu_read: Instant,
}

impl Running<'_> {
    fn ended(&mut self, timeout: Duration) -> bool {
        if self.exit.is_some() {
            return true;
        }
        let r = if timeout.is_zero() {
            self.exit_rx.try_recv().ok()
        } else {
            self.exit_rx.recv_timeout(timeout).ok()
        };
        if let Some(r) = r {
            self.exit = Some(r);
        }
        self.exit.is_some()
    }

    /// Read the container's CPU times (cheap: one small file), at most every
    /// few milliseconds.
    fn read_cpu(&mut self) {
        if self.cpu.is_some() && self.cpu_read.elapsed() < CPU_READ {
            return;
        }
        self.cpu_read = Instant::now();
        if let Some(c) = self.cgroup.as_ref().and_then(|c| c.cpu_times()) {
            if self.cpu.is_none_or(|old| c.total_s >= old.total_s) {
                self.cpu = Some(c);
            }
        }
    }

    fn sample_peak(&mut self) -> Option<u64> {
        if let Some(v) = self.cgroup.as_ref().and_then(|c| c.memory_peak()) {
            self.peak = Some(self.peak.map_or(v, |q| q.max(v)));
            return self.peak;
        }
        for p in &self.cgroup_peak {
            if let Some(v) = std::fs::read_to_string(p)
                .ok()
                .and_then(|s| s.trim().parse::<u64>().ok())
            {
                self.peak = Some(self.peak.map_or(v, |q| q.max(v)));
                return self.peak;
            }
        }
        self.peak
    }
}

impl LadderTarget for Running<'_> {
    fn signal(&mut self, signal: Signal) -> std::io::Result<bool> {
        if self.ended(Duration::ZERO) {
            return Ok(false);
        }
        let opts = KillContainerOptionsBuilder::default()
            .signal(signal.as_str())
            .build();
        match self
            .ex
            .rt
            .block_on(self.ex.docker.kill_container(&self.id, Some(opts)))
        {
            Ok(()) => Ok(true),
            // 409: not running; 404: gone.
            Err(bollard::errors::Error::DockerResponseServerError {
                status_code: 404 | 409,
                ..
            }) => Ok(false),
            Err(e) => Err(std::io::Error::other(e.to_string())),
        }
    }

    fn wait_stopped(&mut self, timeout: Duration) -> bool {
        self.ended(timeout)
    }
}

/// How often the container's CPU counter is read at most (the total is the
/// last reading before the container ends).
const CPU_READ: Duration = Duration::from_millis(5);

impl Supervised for Running<'_> {
    fn poll_exit(&mut self, timeout: Duration) -> Option<ExitStatus> {
        self.read_cpu();
        if self.ended(timeout) {
            match &self.exit {
                Some(Ok(code)) => Some(exit_from_code(*code)),
                _ => Some(ExitStatus::default()),
            }
        } else {
            None
        }
    }

    fn memory_bytes(&mut self) -> Option<u64> {
        self.sample_peak()
    }

    fn usage(&mut self) -> super::sample::Usage {
        self.read_cpu();
        let current = self.cgroup.as_ref().and_then(|c| c.memory_current());
        super::sample::Usage {
            cpu_s: self.cpu.map(|c| c.total_s),
            memory_bytes: current.or_else(|| self.sample_peak()),
        }
    }
}

impl DockerExecutor {
    #[allow(clippy::too_many_arguments)]
    fn execute_container(
        &self,
        job: &RunJob<'_>,
        image: &str,
        runner: &str,
        network: bool,
        env: &BTreeMap<String, String>,
        seq: &str,
        out: &str,
        user: (u32, u32),
    ) -> Result<RunOutcome, ExecError> {
        let create_log = |name: &str| {
            std::fs::File::create(job.run_dir.join(name))
                .map_err(|e| ExecError::Start(format!("cannot create {name}: {e}")))
        };
        let mut stdout_f = create_log(store::STDOUT_LOG)?;
        let mut stderr_f = create_log(store::STDERR_LOG)?;

        let mut envs: Vec<String> = vec![
            "HOME=/tmp".into(),
            "QT_QPA_PLATFORM=offscreen".into(),
            "MPLBACKEND=Agg".into(),
            "PYTHONUNBUFFERED=1".into(),
            format!("EVALCTL_RUN_KEY={}", job.run_key),
        ];
        envs.extend(env.iter().map(|(k, v)| format!("{k}={v}")));
        let labels = HashMap::from([
            (LABEL_RUN_KEY.to_string(), job.run_key.to_string()),
            (LABEL_INSTANCE.to_string(), self.instance.clone()),
            (LABEL_RUN_DIR.to_string(), out.to_string()),
        ]);
        let limits = &job.spec.limits;
        let host = HostConfig {
            mounts: Some(vec![
                Mount {
                    target: Some(SEQUENCE_MOUNT.into()),
                    source: Some(seq.into()),
                    typ: Some(MountType::BIND),
                    read_only: Some(true),
                    ..Default::default()
                },
                Mount {
                    target: Some(OUTPUT_MOUNT.into()),
                    source: Some(out.into()),
                    typ: Some(MountType::BIND),
                    read_only: Some(false),
                    ..Default::default()
                },
            ]),
            network_mode: Some(if network {
                "bridge".into()
            } else {
                "none".into()
            }),
            cap_drop: Some(vec!["ALL".into()]),
            security_opt: Some(vec!["no-new-privileges".into()]),
            init: Some(true),
            memory: limits.memory.map(|m| m.0 as i64),
            // Swap = memory: no swap, so the limit is a real memory limit.
            memory_swap: limits.memory.map(|m| m.0 as i64),
            nano_cpus: limits.cpus.map(|c| (c * 1e9) as i64),
            pids_limit: limits.pids.map(|p| p as i64),
            ..Default::default()
        };
        let body = ContainerCreateBody {
            image: Some(image.to_string()),
            entrypoint: Some(vec![runner.to_string()]),
            cmd: Some(vec![
                SEQUENCE_MOUNT.to_string(),
                format!("{SEQUENCE_MOUNT}/calibration.yaml"),
                OUTPUT_MOUNT.to_string(),
                format!("{OUTPUT_MOUNT}/{}", store::PARAMS_YAML),
            ]),
            user: Some(format!("{}:{}", user.0, user.1)),
            env: Some(envs),
            working_dir: Some(OUTPUT_MOUNT.into()),
            labels: Some(labels),
            attach_stdout: Some(true),
            attach_stderr: Some(true),
            tty: Some(false),
            host_config: Some(host),
            ..Default::default()
        };
        // A readable, unique name: evalctl-<key prefix>-<random>.
        let key_part: String = job
            .run_key
            .chars()
            .filter(|c| c.is_ascii_alphanumeric())
            .take(16)
            .collect();
        let name = format!("evalctl-{key_part}-{:08x}", rand::random::<u32>());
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
        // Attach before start so no output is missed; a task copies it into
        // the log files as it arrives.
        let attach_opts = AttachContainerOptionsBuilder::default()
            .stream(true)
            .stdout(true)
            .stderr(true)
            .logs(true)
            .build();
        let attached = self
            .rt
            .block_on(self.docker.attach_container(id, Some(attach_opts)))
            .map_err(|e| ExecError::Start(format!("cannot attach to the container: {e}")))?;
        let mut so = stdout_f
            .try_clone()
            .map_err(|e| ExecError::Start(e.to_string()))?;
        let mut se = stderr_f
            .try_clone()
            .map_err(|e| ExecError::Start(e.to_string()))?;
        let mut output = attached.output;
        let copier = self.rt.spawn(async move {
            while let Some(item) = output.next().await {
                match item {
                    Ok(bollard::container::LogOutput::StdErr { message }) => {
                        let _ = se.write_all(&message);
                    }
                    Ok(bollard::container::LogOutput::StdOut { message })
                    | Ok(bollard::container::LogOutput::Console { message }) => {
                        let _ = so.write_all(&message);
                    }
                    Ok(_) => {}
                    Err(_) => break,
                }
            }
        });
        let started_at = Utc::now();
        let t0 = Instant::now();
        if let Err(e) = self.rt.block_on(self.docker.start_container(id, None)) {
            copier.abort();
            return Err(ExecError::Start(format!("cannot start the container: {e}")));
        }
        // The end of the container, seen by a waiting task. Asked only after
        // the start: the default condition `not-running` answers at once (exit
        // 0) for a container that is merely created.
        let (tx, exit_rx) = mpsc::channel();
        let docker = self.docker.clone();
        let wid = id.to_string();
        self.rt.spawn(async move {
            let mut s = docker.wait_container(
                &wid,
                None::<bollard::query_parameters::WaitContainerOptions>,
            );
            let r = match s.next().await {
                Some(Ok(w)) => Ok(w.status_code),
                // bollard 0.21: a non-zero exit arrives as an error with the code.
                Some(Err(bollard::errors::Error::DockerContainerWaitError { code, .. })) => {
                    Ok(code)
                }
                Some(Err(e)) => Err(e.to_string()),
                None => Err("the wait stream ended without a status".into()),
            };
            let _ = tx.send(r);
        });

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
        let cgroup = pid.map(|p| super::sample::ProcessCgroup::of_pid(p as u32));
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
        let mut running = Running {
            ex: self,
            id: id.to_string(),
            exit_rx,
            exit: None,
            cgroup_peak: vec![
                PathBuf::from(format!(
                    "/sys/fs/cgroup/memory/docker/{id}/memory.max_usage_in_bytes"
                )),
                PathBuf::from(format!(
                    "/sys/fs/cgroup/system.slice/docker-{id}.scope/memory.peak"
                )),
                PathBuf::from(format!("/sys/fs/cgroup/docker/{id}/memory.peak")),
            ],
            peak: None,
            cgroup,
            cpu: None,
            cpu_read: Instant::now(),
        };
        running.read_cpu();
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
        let image = super::provenance::EngineImage::from_labels(&image_tag, image_id, &labels);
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
            measured: super::sample::Measured {
                cpu: running.cpu,
                source: Some(source),
                series: sup.series,
            },
            image: Some(image),
            details,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn instance_labels_round_trip() {
        let o = Owner::current();
        let p = parse_instance(&instance_label(&o)).expect("parse");
        assert_eq!(
            (p.host, p.pid, p.start_ticks, p.boot_id),
            (o.host, o.pid, o.start_ticks, o.boot_id)
        );
        assert!(parse_instance("garbage").is_none());
        assert!(parse_instance("h/notanumber/1/b").is_none());
    }

    #[test]
    fn exit_codes_above_128_are_signals() {
        let e = exit_from_code(137);
        assert_eq!(
            (e.code, e.signal, e.signal_name.as_deref()),
            (None, Some(9), Some("SIGKILL"))
        );
        let e = exit_from_code(3);
        assert_eq!((e.code, e.signal), (Some(3), None));
        let e = exit_from_code(255);
        assert_eq!((e.code, e.signal), (Some(255), None));
    }

    #[test]
    fn containers_run_as_the_invoking_user() {
        assert_eq!(container_user(1000, 100), (1000, 100));
        assert_eq!(container_user(0, 0), NOBODY, "never root");
    }
}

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
        ladder: crate::exec::ladder::SignalLadder::default(),
        limits: crate::manifest::algorithms::Limits::default(),
        alignment: crate::manifest::algorithms::Alignment::Se3,
        analysis: Default::default(),
    };
    let cancel = super::CancelToken::new();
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
            paths: super::RunnerPaths::for_run(&spec, &dir),
            policy: super::StopPolicy::for_spec(&spec),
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
