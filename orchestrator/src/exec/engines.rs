//! The engines this evalctl has: how `evalctl run` dispatches runs
//! (`--executor`, [`ExecutorKind`]) and the per-run engine built for each
//! ([`engine`]; docker only with the `docker` feature).

use super::contract::Executor;
#[cfg(feature = "docker")]
use super::docker;
use super::local;
use crate::manifest::algorithms::{Algorithm, Engine};

/// How `evalctl run` dispatches runs (`--executor`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ExecutorKind {
    /// On this machine, each algorithm on the engine it prefers: the first of
    /// its `executors` (local process groups or Docker containers).
    Auto,
    /// Process groups on this machine.
    Local,
    /// Containers through the Docker Engine API.
    Docker,
    /// `sbatch --array` on a Slurm cluster; each task runs `evalctl exec-run`.
    Slurm,
}

impl ExecutorKind {
    pub fn as_str(&self) -> &'static str {
        match self {
            ExecutorKind::Auto => "auto",
            ExecutorKind::Local => "local",
            ExecutorKind::Docker => "docker",
            ExecutorKind::Slurm => "slurm",
        }
    }

    /// The engine that runs the process for `algo`: local/docker themselves;
    /// on Slurm nodes, the first engine the algorithm lists.
    pub fn engine_for(&self, algo: &Algorithm) -> Engine {
        match self {
            ExecutorKind::Local => Engine::Local,
            ExecutorKind::Docker => Engine::Docker,
            ExecutorKind::Auto | ExecutorKind::Slurm => {
                algo.executors.first().copied().unwrap_or(Engine::Local)
            }
        }
    }
}

/// Build the per-run engine.
pub fn engine(engine: Engine) -> anyhow::Result<Box<dyn Executor>> {
    match engine {
        Engine::Local => Ok(Box::new(local::LocalExecutor::new())),
        #[cfg(feature = "docker")]
        Engine::Docker => docker::executor(),
        #[cfg(not(feature = "docker"))]
        Engine::Docker => Err(anyhow::anyhow!(
            "the docker executor needs the Docker engine client, and this evalctl was built \
             without the `docker` feature (the demo's `--no-default-features` build): rebuild \
             with `cargo build --release -p evalctl`, or run with `--executor local`"
        )),
    }
}
