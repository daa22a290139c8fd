//! A batch of runs (`evalctl run`): plan algorithms × sequences × trials, fetch
//! what is missing, execute the runs through an executor and analyse them.
//!
//! Used by the CLI (`cli::runs`), `demo` and `nightly`; it depends on `plan`,
//! `store`, `exec`, `fetch` and `manifest`, never on the CLI.
//!
//! Exit codes: 0 when every run ended `succeeded*` (analysed or not), 1 when
//! some run ended in a failure state or could not be made (`unavailable`), 130
//! when evalctl was interrupted, 2 for an evalctl error.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Duration;

use anyhow::Context;

use crate::exec::{self, Batch, BatchEnd, BatchRun, CancelToken, ExecutorKind, Prepared};
use crate::manifest::algorithms::AlgorithmsManifest;
use crate::plan::{self, Decision, Mode};
use crate::store::{self, scan, ResultsLock, RunRecord, RunState};

/// Options of `--executor slurm` (implemented in `exec::slurm`).
#[derive(Debug, Clone, Default, clap::Args)]
pub struct SlurmArgs {
    /// Slurm partition (`sbatch --partition`).
    #[arg(long, help_heading = "Slurm")]
    pub partition: Option<String>,
    /// Slurm account (`sbatch --account`).
    #[arg(long, help_heading = "Slurm")]
    pub account: Option<String>,
    /// At most this many array tasks at once (`--array=0-K%T`).
    #[arg(long, help_heading = "Slurm")]
    pub max_parallel: Option<u32>,
    /// Extra sbatch argument, passed verbatim (repeatable).
    #[arg(
        long = "sbatch-arg",
        help_heading = "Slurm",
        allow_hyphen_values = true
    )]
    pub sbatch_args: Vec<String>,
    /// Submit and return; follow later with `evalctl status`.
    #[arg(long, help_heading = "Slurm")]
    pub detach: bool,
}

/// Arguments of `evalctl run`.
#[derive(Debug, Clone, clap::Args)]
pub struct RunArgs {
    /// Algorithm name(s) from algorithms.yaml, comma-separated or repeated.
    #[arg(long, value_delimiter = ',', required = true)]
    pub algo: Vec<String>,
    /// Dataset name (a folder of the data root).
    #[arg(long)]
    pub dataset: String,
    /// Only sequences matching this glob (repeatable; any may match).
    #[arg(long = "sequence")]
    pub sequences: Vec<String>,
    /// Leave out sequences matching this glob (repeatable).
    #[arg(long)]
    pub exclude: Vec<String>,
    /// Only sequences carrying this tag (sequence.json `tags`; repeatable: all).
    #[arg(long = "tag")]
    pub tags: Vec<String>,
    /// Trials per algorithm and sequence.
    #[arg(long, default_value_t = 1)]
    pub trials: u32,
    /// Runs at once.
    #[arg(long, default_value_t = 1)]
    pub jobs: usize,
    /// Where runs execute (auto: on this machine, each algorithm on the first
    /// engine of its `executors`).
    #[arg(long, value_enum, default_value_t = ExecutorKind::Auto)]
    pub executor: ExecutorKind,
    /// Results root.
    #[arg(long, default_value = "results")]
    pub results: PathBuf,
    /// Data root holding `<dataset>/<sequence>/` in the canonical layout.
    #[arg(long, default_value = "data")]
    pub data_root: PathBuf,
    /// The algorithm manifest.
    #[arg(long, default_value = "algorithms.yaml")]
    pub manifest: PathBuf,
    /// Re-run every run, even those that succeeded (the nightly mode).
    #[arg(long, conflicts_with = "retry_failed")]
    pub force: bool,
    /// Re-run only the runs that failed (failed, timed_out, oom_killed,
    /// crashed, interrupted); start no new ones.
    #[arg(long)]
    pub retry_failed: bool,
    /// Print the planned matrix and what would happen to each run; run nothing.
    /// Nothing is fetched, copied, installed or written either: sequences not
    /// present yet are listed with "would fetch" (their run keys "(after
    /// fetch)" unless the manifest or lock knows their checksum).
    #[arg(long)]
    pub dry_run: bool,
    #[command(flatten)]
    pub slurm: SlurmArgs,
}

pub(crate) fn exit_for(states: &[RunState], interrupted: bool) -> ExitCode {
    if interrupted || states.contains(&RunState::Interrupted) {
        ExitCode::from(130)
    } else if states.iter().any(|s| !s.is_success()) {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    }
}

/// Stop the runner a dead evalctl left behind (a stale `running` record, or
/// a `planned` one whose owner died: killed between the runner's spawn and
/// the record of its pid): its process group leader, if it is still the same
/// process, and — for the local engine — every process on this host that
/// carries the run's `EVALCTL_RUN_KEY` (the runner when no pid was recorded,
/// and helpers that left the group with `setsid`).
pub(crate) fn stop_orphan_runner(record: &RunRecord) {
    let same_host = record
        .details
        .get("runner_host")
        .and_then(|v| v.as_str())
        .is_none_or(|h| h == store::lock::hostname());
    if let (Some(pid), Some(ticks), true) = (
        record.runner_pid,
        record
            .details
            .get("runner_start_ticks")
            .and_then(|v| v.as_u64()),
        same_host,
    ) {
        if store::lock::process_start_ticks(pid) == Some(ticks) {
            let pg = nix::unistd::Pid::from_raw(pid as i32);
            let _ = nix::sys::signal::killpg(pg, nix::sys::signal::Signal::SIGKILL);
            for _ in 0..200 {
                if exec::local::group_members(pid).0.is_empty()
                    && store::lock::process_start_ticks(pid) != Some(ticks)
                {
                    break;
                }
                std::thread::sleep(Duration::from_millis(10));
            }
        }
    }
    let owner_here = record
        .owner
        .as_ref()
        .is_none_or(|o| o.host == store::lock::hostname());
    if record.executor != "local" || !owner_here {
        return;
    }
    for _ in 0..200 {
        let left = exec::contain::processes_with_run_key(&record.run_key);
        if left.is_empty() {
            break;
        }
        for p in left {
            // The start time names the process: a pid reused since the scan
            // is not signalled.
            if store::lock::process_start_ticks(p.pid) == Some(p.start) {
                let _ = nix::sys::signal::kill(
                    nix::unistd::Pid::from_raw(p.pid as i32),
                    nix::sys::signal::Signal::SIGKILL,
                );
            }
        }
        std::thread::sleep(Duration::from_millis(10));
    }
}

/// A record a dead evalctl left while it owned the run: `running`, or
/// `planned` with an owner (set right before the spawn, cleared when the
/// run ends), whose owner process is gone from this host.
pub(crate) fn left_by_dead_owner(record: &RunRecord) -> bool {
    match record.state {
        RunState::Running => true,
        RunState::Planned => record
            .owner
            .as_ref()
            .is_some_and(|o| o.liveness() == store::Liveness::Dead),
        _ => false,
    }
}

/// The sequences of `--dataset`: fetched and adapted first when the dataset
/// manifest (`datasets.yaml` beside the algorithm manifest) lists the dataset
/// (a no-op for sequences already present), else found on disk under the
/// data root as they are.
///
/// A dry run fetches nothing: a sequence not present yet comes back as a
/// [`plan::SequenceInfo::pending`] (its checksum known beforehand or
/// [`plan::AFTER_FETCH`]), together with what the fetch would do
/// ([`crate::fetch::plan_sequences`]), so the matrix is still listed.
/// Sequences that cannot be fetched come back apart ([`Sequences::unavailable`]),
/// summarised in one line per cause; the batch runs the others.
fn sequences_for(
    a: &RunArgs,
    datasets: Option<&crate::manifest::datasets::DatasetsManifest>,
) -> anyhow::Result<Sequences> {
    use crate::manifest::datasets::SequenceSelection;
    // Why the manifest does not know the dataset, for the error when the data
    // root has no folder of that name either.
    let mut unknown: Option<String> = None;
    if let Some(dm) = datasets {
        if let Err(e) = dm.dataset(&a.dataset) {
            unknown = Some(e.to_string());
        } else {
            let selection = SequenceSelection {
                globs: a.sequences.clone(),
                excludes: a.exclude.clone(),
                tags: a.tags.clone(),
            };
            let opts = crate::fetch::FetchOptions {
                data_root: a.data_root.clone(),
                ..crate::fetch::FetchOptions::default()
            };
            let read = |d: &crate::fetch::SequenceDir| -> anyhow::Result<plan::SequenceInfo> {
                let mut info = plan::read_sequence(&d.dataset, &d.path)?;
                for t in &d.tags {
                    if !info.tags.contains(t) {
                        info.tags.push(t.clone());
                    }
                }
                Ok(info)
            };
            let mut out = Vec::new();
            if a.dry_run {
                let mut pending = Vec::new();
                for p in crate::fetch::plan_sequences(dm, &a.dataset, &selection, &opts)
                    .with_context(|| format!("planning the fetch of dataset {:?}", a.dataset))?
                {
                    if p.missing {
                        let d = &p.dir;
                        out.push(plan::SequenceInfo::pending(
                            &d.dataset,
                            &d.sequence,
                            &d.path,
                            d.tags.clone(),
                            p.sha256.clone(),
                        ));
                        pending.push(p);
                    } else {
                        out.push(read(&p.dir)?);
                    }
                }
                return Ok(Sequences {
                    found: out,
                    pending,
                    unavailable: Vec::new(),
                });
            }
            let fetched = crate::fetch::fetch_available(dm, &a.dataset, &selection, &opts)
                .with_context(|| format!("fetching dataset {:?}", a.dataset))?;
            for d in &fetched.sequences {
                out.push(read(d)?);
            }
            for line in crate::fetch::unavailable_summary(&a.dataset, &fetched.unavailable) {
                eprintln!("evalctl: {line}");
            }
            return Ok(Sequences {
                found: out,
                pending: Vec::new(),
                unavailable: fetched.unavailable,
            });
        }
    }
    match plan::discover(&a.data_root, &a.dataset) {
        Err(plan::PlanError::DatasetMissing { data_root, .. }) if unknown.is_some() => {
            anyhow::bail!(
                "{}, and {} has no folder {:?} of canonical sequences either",
                unknown.unwrap_or_default(),
                data_root.display(),
                a.dataset
            )
        }
        found => Ok(Sequences {
            found: found?,
            pending: Vec::new(),
            unavailable: Vec::new(),
        }),
    }
}

/// The sequences of a batch.
struct Sequences {
    /// In the canonical layout (or, in a dry run, planned before the fetch).
    found: Vec<plan::SequenceInfo>,
    /// What a dry run would fetch first.
    pending: Vec<crate::fetch::PendingFetch>,
    /// Could not be fetched: their runs are recorded `unavailable`.
    unavailable: Vec<crate::fetch::Unavailable>,
}

/// The placeholder run directory an `unavailable` record of `spec`'s run
/// would have (its sequence's checksum replaced by [`plan::UNAVAILABLE`]).
fn unavailable_dir(results: &Path, spec: &store::RunSpec) -> PathBuf {
    let mut s = spec.clone();
    s.sequence_sha256 = plan::UNAVAILABLE.to_string();
    store::run_dir(
        results,
        &s.dataset,
        &s.sequence,
        &s.algorithm,
        &plan::run_key(&s),
    )
}

/// The `--dry-run` line of a sequence `evalctl run` would fetch first.
fn would_fetch_line(p: &crate::fetch::PendingFetch) -> String {
    let size = match p.bytes {
        Some(n) => format!("{} {n} bytes", p.action),
        None => format!("{}, size unknown", p.action),
    };
    let key = if p.sha256.is_some() {
        "run keys from the manifest's checksums"
    } else {
        "run keys known after the fetch"
    };
    format!(
        "would fetch {}/{} ({size}; {key}) into {}",
        p.dir.dataset,
        p.dir.sequence,
        p.dir.path.display()
    )
}

/// `evalctl run`: plan, resume, execute, analyse. Also returns the run
/// directories this configuration plans (in plan order, executed or not), so
/// callers such as `evalctl demo` can summarise exactly them.
pub fn run_batch(mut a: RunArgs) -> anyhow::Result<(ExitCode, Vec<PathBuf>)> {
    let manifest = AlgorithmsManifest::load(&a.manifest)?;
    // Groups (`--algo orb_slam2`) become their members; `--algo a,a` must not
    // plan the same run directory twice.
    a.algo = manifest.expand(&a.algo).map_err(anyhow::Error::msg)?;
    let manifest_dir = a
        .manifest
        .parent()
        .map(|p| {
            if p.as_os_str().is_empty() {
                Path::new(".")
            } else {
                p
            }
        })
        .unwrap_or(Path::new("."));
    let manifest_dir =
        std::path::absolute(manifest_dir).unwrap_or_else(|_| manifest_dir.to_path_buf());
    // The dataset manifest beside the algorithm manifest, if any. An alias
    // (`--dataset tum`) becomes the dataset's own name, which names its
    // folder, its runs and its results.
    let datasets_yaml = manifest_dir.join("datasets.yaml");
    let datasets = if datasets_yaml.is_file() {
        let dm = crate::manifest::datasets::DatasetsManifest::load(&datasets_yaml)?;
        a.dataset = dm.canonical_name(&a.dataset);
        Some(dm)
    } else {
        None
    };
    if a.trials == 0 {
        anyhow::bail!("--trials must be at least 1");
    }
    // Engines per algorithm, each checked against the manifest.
    let mut engines: BTreeMap<crate::manifest::algorithms::Engine, Box<dyn exec::Executor>> =
        BTreeMap::new();
    let mut prepared: BTreeMap<String, Prepared> = BTreeMap::new();
    for name in &a.algo {
        let algo = manifest.get(name).map_err(anyhow::Error::msg)?;
        let engine = a.executor.engine_for(algo);
        if !algo.supports(engine) {
            anyhow::bail!(
                "algorithm {name:?} does not support the {engine} executor (its executors: {}); \
                 choose --executor {}",
                algo.executors
                    .iter()
                    .map(|e| e.to_string())
                    .collect::<Vec<_>>()
                    .join(", "),
                algo.executors
                    .first()
                    .map_or("local".to_string(), |e| e.to_string())
            );
        }
        let ex = match engines.entry(engine) {
            std::collections::btree_map::Entry::Occupied(o) => o.into_mut(),
            std::collections::btree_map::Entry::Vacant(v) => v.insert(exec::engine(engine)?),
        };
        // Algorithms evalctl installs itself (a runner with a pinned
        // requirements.txt: a managed venv, the ORB vocabulary) are installed on
        // first use, as `evalctl algorithms install` would; a no-op once done.
        if engine == crate::manifest::algorithms::Engine::Local && !a.dry_run {
            crate::algos::prepare(name, algo, &manifest_dir, &|m| eprintln!("{m}"))?;
        }
        // An image whose context copies a host file evalctl makes (the ORB
        // vocabulary) gets it when the context cannot be assembled without it —
        // after the image's sources were fetched, so an offline run still fails
        // at once naming the source — as `evalctl images build` does.
        let mut p = ex.prepare(name, algo, &manifest_dir);
        if let (Err(e), Some(d)) = (&p, algo.docker.as_ref()) {
            let vocabulary = crate::algos::vocab::default_path();
            if engine == crate::manifest::algorithms::Engine::Docker
                && !a.dry_run
                && crate::images::is_context_name(&d.image)
                && e.to_string().contains(&vocabulary.display().to_string())
            {
                crate::algos::ensure_image_host_files(&manifest, &manifest_dir, &d.image, &|m| {
                    eprintln!("{m}")
                })?;
                p = ex.prepare(name, algo, &manifest_dir);
            }
        }
        let p = p.with_context(|| format!("preparing algorithm {name:?}"))?;
        prepared.insert(name.clone(), p);
    }
    let Sequences {
        found: sequences,
        pending,
        unavailable,
    } = sequences_for(&a, datasets.as_ref())?;
    let selection = plan::Selection {
        include: a.sequences.clone(),
        exclude: a.exclude.clone(),
        tags: a.tags.clone(),
    };
    let sequences = selection.apply(sequences)?;
    if sequences.is_empty() && unavailable.is_empty() {
        anyhow::bail!(
            "no sequence of dataset {:?} matches the selection (--sequence/--exclude/--tag)",
            a.dataset
        );
    }
    let results = std::path::absolute(&a.results).unwrap_or_else(|_| a.results.clone());
    let planned = plan::plan(
        &manifest, &a.algo, &sequences, a.trials, &prepared, &results,
    )?;
    // The runs of sequences that could not be fetched, with placeholder keys.
    let unavailable_infos: Vec<plan::SequenceInfo> = unavailable
        .iter()
        .map(|u| {
            plan::SequenceInfo::pending(
                &u.dir.dataset,
                &u.dir.sequence,
                &u.dir.path,
                u.dir.tags.clone(),
                Some(plan::UNAVAILABLE.to_string()),
            )
        })
        .collect();
    let planned_unavailable = plan::plan(
        &manifest,
        &a.algo,
        &unavailable_infos,
        a.trials,
        &prepared,
        &results,
    )?;
    let mode = if a.force {
        Mode::Force
    } else if a.retry_failed {
        Mode::RetryFailed
    } else {
        Mode::Resume
    };
    // The lock covers the resume scan and the execution (not a dry run).
    let _lock = if a.dry_run {
        None
    } else {
        Some(ResultsLock::acquire(&results)?)
    };
    if !a.dry_run && results.join(".slurm").is_dir() {
        // Runs of earlier Slurm jobs whose task ended without a final run.json
        // (cancelled while pending, time limit, node lost) are marked first, so
        // the decisions below see them as the failures they are.
        match exec::slurm::reconcile_root(&exec::slurm::SlurmClient::default(), &results) {
            Ok(report) => report
                .warnings
                .iter()
                .for_each(|w| eprintln!("evalctl: {w}")),
            Err(e) => eprintln!("evalctl: cannot ask Slurm about earlier jobs: {e:#}"),
        }
    }
    // A run whose key waits for the fetch has no directory yet (dry run only).
    let key_after_fetch = |p: &plan::PlannedRun| p.key == plan::AFTER_FETCH;
    let mut planned_dirs: Vec<PathBuf> = planned
        .iter()
        .filter(|p| !key_after_fetch(p))
        .map(|p| p.dir.clone())
        .collect();
    let mut found = scan::load_many(&planned_dirs).into_iter();
    let existing: Vec<_> = planned
        .iter()
        .map(|p| {
            if key_after_fetch(p) {
                None
            } else {
                found.next().flatten()
            }
        })
        .collect();
    let decisions: Vec<Decision> = existing
        .iter()
        .map(|e| plan::decide(e.as_ref(), mode))
        .collect();

    if a.dry_run {
        for p in &pending {
            println!("{}", would_fetch_line(p));
        }
        // The build identity is what the key hashes besides the sequence and
        // parameters: e.g. `+vocabulary:missing` before the first install.
        let mut shown = std::collections::BTreeSet::new();
        for p in &planned {
            if shown.insert(p.spec.algorithm.as_str()) {
                println!(
                    "build identity of {}: {}",
                    p.spec.algorithm, p.spec.build_identity
                );
            }
        }
        println!(
            "{:<24} {:<32} {:>5}  {:<16}  action",
            "algorithm", "sequence", "trial", "run key"
        );
        for (p, d) in planned.iter().zip(&decisions) {
            let mut action = match d {
                Decision::Execute => "run".to_string(),
                Decision::Analyse => "analyse".to_string(),
                Decision::Skip(why) => format!("skip: {why}"),
            };
            if pending
                .iter()
                .any(|f| f.dir.dataset == p.spec.dataset && f.dir.sequence == p.spec.sequence)
            {
                action = format!("fetch, then {action}");
            }
            println!(
                "{:<24} {:<32} {:>5}  {:<16}  {action}",
                p.spec.algorithm, p.spec.sequence, p.spec.trial, p.key
            );
        }
        let n_run = decisions
            .iter()
            .filter(|d| **d == Decision::Execute)
            .count();
        println!(
            "{} runs planned: {n_run} to run, {} to analyse, {} to skip",
            planned.len(),
            decisions
                .iter()
                .filter(|d| **d == Decision::Analyse)
                .count(),
            decisions
                .iter()
                .filter(|d| matches!(d, Decision::Skip(_)))
                .count()
        );
        if !pending.is_empty() {
            println!(
                "{} sequence(s) to fetch first (a dry run fetches nothing)",
                pending.len()
            );
        }
        return Ok((ExitCode::SUCCESS, planned_dirs));
    }

    // Only a dry run plans sequences that are not fetched yet.
    if let Some(p) = planned.iter().find(|p| key_after_fetch(p)) {
        anyhow::bail!(
            "internal error: {}/{} was planned without being fetched",
            p.spec.dataset,
            p.spec.sequence
        );
    }
    // Runs that cannot be made: recorded, never executed. A placeholder
    // record of a run whose sequence is here now is dropped (the real run
    // has its own key).
    for p in &planned {
        let old = unavailable_dir(&results, &p.spec);
        if RunRecord::load(&old).is_ok_and(|r| r.state == RunState::Unavailable) {
            std::fs::remove_dir_all(&old)
                .with_context(|| format!("cannot remove {}", old.display()))?;
        }
    }
    let mut unavailable_states = Vec::new();
    for p in planned_unavailable {
        let u = unavailable
            .iter()
            .find(|u| u.dir.dataset == p.spec.dataset && u.dir.sequence == p.spec.sequence);
        let executor = match a.executor {
            ExecutorKind::Auto => p.spec.invocation.engine().to_string(),
            k => k.as_str().to_string(),
        };
        let mut record = RunRecord::planned(p.key, p.spec, &executor);
        record.state = RunState::Unavailable;
        record.message = Some(format!(
            "sequence not fetched: {}",
            u.map_or("unknown reason", |u| u.reason.as_str())
        ));
        if let Some(u) = u.filter(|u| !u.hosts.is_empty()) {
            record.details.insert(
                "unreachable_hosts".into(),
                serde_json::json!(u.hosts.iter().map(|h| h.to_string()).collect::<Vec<_>>()),
            );
        }
        record.save(&p.dir)?;
        unavailable_states.push(RunState::Unavailable);
        planned_dirs.push(p.dir);
    }
    let mut runs = Vec::new();
    for ((p, d), e) in planned.into_iter().zip(decisions).zip(existing) {
        match d {
            Decision::Skip(_) => {}
            Decision::Analyse => {
                if let Some(Ok(mut rec)) = e {
                    // The data root may have moved since the run: analyse
                    // against the sequence as planned now (same checksum).
                    rec.spec.sequence_dir = p.spec.sequence_dir;
                    runs.push(BatchRun {
                        dir: p.dir,
                        record: rec,
                        analyse_only: true,
                    });
                }
            }
            Decision::Execute => {
                // The record names what runs it: auto resolves per algorithm.
                let executor = match a.executor {
                    ExecutorKind::Auto => p.spec.invocation.engine().to_string(),
                    k => k.as_str().to_string(),
                };
                let record = match e {
                    Some(Ok(mut rec)) => {
                        if left_by_dead_owner(&rec) {
                            stop_orphan_runner(&rec);
                        }
                        rec.spec = p.spec;
                        rec.reset_for_attempt(&executor);
                        rec
                    }
                    _ => RunRecord::planned(p.key, p.spec, &executor),
                };
                // One filesystem sync below instead of an fsync per record.
                record.save_deferred(&p.dir)?;
                runs.push(BatchRun {
                    dir: p.dir,
                    record,
                    analyse_only: false,
                });
            }
        }
    }
    if runs.iter().any(|r| !r.analyse_only) {
        crate::fsutil::sync_filesystem(&results)
            .with_context(|| format!("cannot sync the results root {}", results.display()))?;
    }
    if runs.is_empty() {
        if unavailable_states.is_empty() {
            eprintln!("evalctl: nothing to do: every planned run already succeeded");
            return Ok((ExitCode::SUCCESS, planned_dirs));
        }
        eprintln!(
            "evalctl: {} run(s): {} unavailable (their sequences could not be fetched) — results in {}",
            unavailable_states.len(),
            unavailable_states.len(),
            results.display()
        );
        return Ok((exit_for(&unavailable_states, false), planned_dirs));
    }
    let batch = Batch {
        results_root: results.clone(),
        runs,
        jobs: a.jobs.max(1),
    };
    exec::install_interrupt_handler();
    let cancel = CancelToken::new();
    let end = match a.executor {
        ExecutorKind::Auto | ExecutorKind::Local | ExecutorKind::Docker => {
            exec::run_pool(&batch, &cancel)
        }
        ExecutorKind::Slurm => {
            let opts = exec::slurm::SlurmOptions {
                submit: exec::slurm::SubmitOptions {
                    partition: a.slurm.partition.clone(),
                    account: a.slurm.account.clone(),
                    max_parallel: a.slurm.max_parallel,
                    sbatch_args: a.slurm.sbatch_args.clone(),
                    evalctl: None,
                },
                detach: a.slurm.detach,
                ..exec::slurm::SlurmOptions::default()
            };
            exec::slurm::run_batch(&batch, &opts, &cancel)
        }
    };
    exec::restore_default_signals();
    let end = end?;
    if end == BatchEnd::Detached {
        return Ok((ExitCode::SUCCESS, planned_dirs));
    }
    // Summarise from the records on disk (the source of truth).
    let dirs: Vec<PathBuf> = batch.runs.iter().map(|r| r.dir.clone()).collect();
    let mut states: Vec<RunState> = scan::load_many(&dirs)
        .into_iter()
        .map(|r| match r {
            Some(Ok(rec)) => rec.state,
            _ => RunState::Failed,
        })
        .collect();
    states.extend(unavailable_states);
    let mut counts: BTreeMap<RunState, usize> = BTreeMap::new();
    for s in &states {
        *counts.entry(*s).or_default() += 1;
    }
    let summary: Vec<String> = counts.iter().map(|(s, n)| format!("{n} {s}")).collect();
    eprintln!(
        "evalctl: {} run(s): {} — results in {}",
        states.len(),
        summary.join(", "),
        results.display()
    );
    Ok((
        exit_for(&states, end == BatchEnd::Interrupted),
        planned_dirs,
    ))
}
