//! The `docker` engine: one container per run, through the Docker Engine API
//! (bollard), behind the same
//! [`Executor`](crate::exec::contract::Executor) contract and signal ladder
//! as `local`.
//!
//! ## A run's container
//!
//! - **Image.** [`Executor::prepare`](crate::exec::contract::Executor::prepare)
//!   turns the manifest's `docker.image` into a concrete tag: a build-context
//!   name (`orb_slam3_wheel`) is built if its content tag
//!   `evalctl/<name>:<hash>` is missing ([`crate::images`]); a full reference
//!   (`evalctl/x:1`, `ubuntu:20.04`) must exist. The image ID is the build
//!   identity that enters the run key.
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
//!   ([`labels::remove_orphans`]): the containers of an evalctl that was SIGKILLed.
//!   Their runs are still `running` with a dead owner in run.json and are
//!   re-run by the resume logic of `evalctl run`.
//!
//! ## Following it
//!
//! Output is attached before the start and streamed to `stdout.log` /
//! `stderr.log` as it arrives. A background task waits for the end
//! (`wait_container`; bollard 0.21 reports any non-zero exit as
//! `DockerContainerWaitError { code }` — that is an outcome, not a failure).
//! [`supervise`](crate::exec::supervision::supervise) runs the timeout, idle
//! watchdog and cancellation exactly as for `local`; the ladder's signals go
//! through the kill API.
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
//!
//! ## Where things are
//!
//! [`executor`](mod@executor) (the engine: connect, prepare an image, run one container
//! from create to removal), [`spec`] (what a run's container is: mounts,
//! isolation, environment, labels), [`user`] (who the container runs as and
//! the output folder's hand-over), [`labels`] (the instance label and the
//! orphan sweep), [`logs`] (output streamed to the log files), [`running`]
//! (a started container as supervise and the ladder see it), [`cgroup`] (a
//! container's cgroup: its CPU and memory) and [`bench`](mod@bench) (`evalctl images
//! bench`). This file only names them; none of them imports it.

pub mod bench;
pub mod cgroup;
pub mod executor;
pub mod labels;
pub mod logs;
pub mod running;
pub mod spec;
pub mod user;

pub use bench::{benchmark, BenchReport};
pub use executor::{executor, DockerExecutor};
pub use labels::{instance_label, parse_instance, LABEL_INSTANCE, LABEL_RUN_DIR, LABEL_RUN_KEY};
pub use running::exit_from_code;
pub use spec::{OUTPUT_MOUNT, SEQUENCE_MOUNT};
pub use user::{container_user, NOBODY};
