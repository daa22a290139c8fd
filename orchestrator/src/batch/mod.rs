//! A batch of runs (`evalctl run`) as a pipeline of stages, each a function
//! taking the previous stages' typed results and returning its own:
//!
//! 1. [`resolve()`] → [`Resolved`]: the manifests, algorithm groups into their
//!    members, a dataset alias into its name, each algorithm's engine;
//! 2. [`prepare()`] → [`PreparedAlgorithms`]: installs (managed environments,
//!    the ORB vocabulary) and each engine's invocation and build identity;
//! 3. [`sequences()`] → [`Sequences`]: present, fetched now, or unavailable;
//! 4. [`plan()`] → [`Planned`]: the matrix algorithms × sequences × trials
//!    and the resume decision of each run (under the results lock);
//! 5. [`execute()`] → [`Executed`]: each run executed and analysed by its
//!    executor (the analysis is part of every run's execution: the executor
//!    hands each run to it as soon as the run ends, so there is no separate
//!    analysis stage to wait for), or, with `--dry-run`, [`print_dry_run`];
//! 6. [`summarise()`] → [`Summary`]: the outcome from the records on disk,
//!    with the exit code's [`Verdict`].
//!
//! [`run_batch`] composes them for `evalctl run` and `nightly`; `demo`
//! composes the same stages in its own order (the sequence first, beside the
//! installs) through [`run_planned`] for the stages from the plan on.
//!
//! Stages 2 and 3 depend on [`Resolved`] alone. The stages use `plan`,
//! `store`, `exec`, `fetch`, `manifest`, `algos` and `images`, never the CLI;
//! between the stage files, a file uses only the stages before it.
//!
//! Exit codes: 0 when every run ended `succeeded*` (analysed or not), 1 when
//! some run ended in a failure state or could not be made (`unavailable`), 130
//! when evalctl was interrupted, 2 for an evalctl error.

mod args;
mod dry_run;
mod execute;
mod matrix;
mod orphans;
mod prepare;
mod resolve;
mod sequences;
mod summary;

pub use args::{RunArgs, SlurmArgs};
pub use dry_run::print as print_dry_run;
pub use execute::{execute, Ending, Executed};
pub use matrix::{plan, Planned};
pub(crate) use orphans::stop_orphan_runner;
pub use prepare::{prepare, PreparedAlgorithms};
pub use resolve::{resolve, DatasetsManifestAt, Resolved};
pub use sequences::{sequences, Sequences};
pub(crate) use summary::exit_for;
pub use summary::{summarise, Summary, Verdict};

/// `evalctl run`: every stage in order, installs' lines on stderr.
pub fn run_batch(a: RunArgs) -> anyhow::Result<Summary> {
    let resolved = resolve(a, DatasetsManifestAt::BesideAlgorithms)?;
    let prepared = prepare(&resolved, &|m| eprintln!("{m}"))?;
    let sequences = sequences(&resolved)?;
    run_planned(&resolved, &prepared, &sequences)
}

/// The stages from the plan on: plan, then list it (`--dry-run`) or execute
/// it and summarise the outcome.
pub fn run_planned(
    resolved: &Resolved,
    prepared: &PreparedAlgorithms,
    sequences: &Sequences,
) -> anyhow::Result<Summary> {
    let planned = plan(resolved, prepared, sequences)?;
    if resolved.args.dry_run {
        print_dry_run(&planned, sequences);
        return Ok(Summary {
            verdict: Verdict::Succeeded,
            planned: planned.dirs,
        });
    }
    let executed = execute(resolved, planned, sequences)?;
    Ok(summarise(executed))
}
