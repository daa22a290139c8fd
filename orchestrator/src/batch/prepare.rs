//! Stage 2 of a batch: make every algorithm ready to run on its engine —
//! install what evalctl installs itself (managed Python environments, the ORB
//! vocabulary) and let the engine resolve the invocation and its build
//! identity (the docker engine builds or finds the image here). Runs before
//! any run starts, so a missing image or a failed install stops the batch
//! with nothing half done.

use std::collections::BTreeMap;

use anyhow::Context;

use super::resolve::Resolved;
use crate::exec::{self, ExecError, Executor, Prepared};
use crate::manifest::algorithms::{Algorithm, Engine};

/// Each algorithm of a batch, prepared: its resolved invocation and build
/// identity (which enters the run keys), by name.
pub struct PreparedAlgorithms {
    pub by_name: BTreeMap<String, Prepared>,
}

/// Prepare every algorithm of `r` (see the module documentation). `say`
/// receives the installs' progress lines.
pub fn prepare(r: &Resolved, say: &dyn Fn(&str)) -> anyhow::Result<PreparedAlgorithms> {
    let mut executors: BTreeMap<Engine, Box<dyn Executor>> = BTreeMap::new();
    let mut by_name = BTreeMap::new();
    for (name, engine) in &r.engines {
        let algo = r.manifest.get(name).map_err(anyhow::Error::msg)?;
        let ex = match executors.entry(*engine) {
            std::collections::btree_map::Entry::Occupied(o) => o.into_mut(),
            std::collections::btree_map::Entry::Vacant(v) => v.insert(exec::engine(*engine)?),
        };
        // Algorithms evalctl installs itself (a runner with a pinned
        // requirements.txt: a managed venv, the ORB vocabulary) are installed on
        // first use, as `evalctl algorithms install` would; a no-op once done.
        if *engine == Engine::Local && !r.args.dry_run {
            crate::algos::prepare(name, algo, &r.manifest_dir, say)?;
        }
        let p = prepare_on_engine(r, ex.as_ref(), name, algo, say)?;
        by_name.insert(name.clone(), p);
    }
    Ok(PreparedAlgorithms { by_name })
}

/// `ex.prepare` for one algorithm. An image whose context copies a host file
/// evalctl makes (the ORB vocabulary) gets it when the context cannot be
/// assembled without it — after the image's sources were fetched, so an
/// offline run still fails at once naming the source — as `evalctl images
/// build` does; then the engine prepares it again. The engine's errors name
/// the algorithm; those of making the host file speak for themselves.
fn prepare_on_engine(
    r: &Resolved,
    ex: &dyn Executor,
    name: &str,
    algo: &Algorithm,
    say: &dyn Fn(&str),
) -> anyhow::Result<Prepared> {
    let preparing = || format!("preparing algorithm {name:?}");
    let p = ex.prepare(name, algo, &r.manifest_dir);
    let Some(d) = algo.docker.as_ref() else {
        return p.with_context(preparing);
    };
    let lacks_vocabulary = matches!(
        &p,
        Err(ExecError::MissingHostFile { file, .. })
            if *file == crate::algos::vocab::default_path()
    );
    if lacks_vocabulary
        && ex.engine() == Engine::Docker
        && !r.args.dry_run
        && crate::images::is_context_name(&d.image)
    {
        crate::algos::ensure_image_host_files(&r.manifest, &r.manifest_dir, &d.image, say)?;
        return ex
            .prepare(name, algo, &r.manifest_dir)
            .with_context(preparing);
    }
    p.with_context(preparing)
}
