//! Stage 3 of a batch: the sequences of `--dataset` — present, fetched now,
//! or unavailable (could not be fetched: their runs are recorded, not run).
//! The only stage that downloads data; it depends on the resolved arguments
//! alone, so a caller may run it beside the installs of stage 2 (`demo`).

use anyhow::Context;

use super::args::RunArgs;
use super::resolve::Resolved;
use crate::fetch::{self, FetchOptions, PendingFetch, SequenceDir, Unavailable};
use crate::manifest::datasets::{DatasetsManifest, SequenceSelection};
use crate::plan;

/// The sequences of a batch.
pub struct Sequences {
    /// In the canonical layout (or, in a dry run, planned before the fetch),
    /// `--sequence`/`--exclude`/`--tag` applied.
    pub found: Vec<plan::SequenceInfo>,
    /// The folders of the sequences this batch downloaded or adapted (the
    /// others were there already).
    pub fetched: Vec<std::path::PathBuf>,
    /// What a dry run would fetch first.
    pub pending: Vec<PendingFetch>,
    /// Could not be fetched: their runs are recorded `unavailable`.
    pub unavailable: Vec<Unavailable>,
}

/// The sequences of `--dataset`: fetched and adapted first when the dataset
/// manifest lists the dataset (a no-op for sequences already present), else
/// found on disk under the data root as they are.
///
/// A dry run fetches nothing: a sequence not present yet comes back as a
/// [`plan::SequenceInfo::pending`] (its checksum known beforehand or
/// [`plan::AFTER_FETCH`]), together with what the fetch would do
/// ([`fetch::plan_sequences`]), so the matrix is still listed.
/// Sequences that cannot be fetched come back apart ([`Sequences::unavailable`]),
/// summarised in one line per cause; the batch runs the others.
pub fn sequences(r: &Resolved) -> anyhow::Result<Sequences> {
    let a = &r.args;
    let mut s = sequences_of_dataset(a, r.datasets.as_ref())?;
    let selection = plan::Selection {
        include: a.sequences.clone(),
        exclude: a.exclude.clone(),
        tags: a.tags.clone(),
    };
    s.found = selection.apply(s.found)?;
    if s.found.is_empty() && s.unavailable.is_empty() {
        anyhow::bail!(
            "no sequence of dataset {:?} matches the selection (--sequence/--exclude/--tag)",
            a.dataset
        );
    }
    Ok(s)
}

/// The sequences from the dataset manifest when it knows the dataset, else
/// from the data root.
fn sequences_of_dataset(
    a: &RunArgs,
    datasets: Option<&DatasetsManifest>,
) -> anyhow::Result<Sequences> {
    // Why the manifest does not know the dataset, for the error when the data
    // root has no folder of that name either.
    let mut unknown: Option<String> = None;
    if let Some(dm) = datasets {
        match dm.dataset(&a.dataset) {
            Err(e) => unknown = Some(e.to_string()),
            Ok(_) => {
                let selection = SequenceSelection {
                    globs: a.sequences.clone(),
                    excludes: a.exclude.clone(),
                    tags: a.tags.clone(),
                };
                let opts = FetchOptions {
                    data_root: a.data_root.clone(),
                    ..FetchOptions::default()
                };
                return if a.dry_run {
                    planned_fetch(dm, &a.dataset, &selection, &opts)
                } else {
                    fetched(dm, &a.dataset, &selection, &opts)
                };
            }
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
            fetched: Vec::new(),
            pending: Vec::new(),
            unavailable: Vec::new(),
        }),
    }
}

/// A dry run's sequences: those present as they are, the others as they
/// will be planned once fetched.
fn planned_fetch(
    dm: &DatasetsManifest,
    dataset: &str,
    selection: &SequenceSelection,
    opts: &FetchOptions,
) -> anyhow::Result<Sequences> {
    let mut found = Vec::new();
    let mut pending = Vec::new();
    for p in fetch::plan_sequences(dm, dataset, selection, opts)
        .with_context(|| format!("planning the fetch of dataset {dataset:?}"))?
    {
        if p.missing {
            let d = &p.dir;
            found.push(plan::SequenceInfo::pending(
                &d.dataset,
                &d.sequence,
                &d.path,
                d.tags.clone(),
                p.sha256.clone(),
            ));
            pending.push(p);
        } else {
            found.push(read(&p.dir)?);
        }
    }
    Ok(Sequences {
        found,
        fetched: Vec::new(),
        pending,
        unavailable: Vec::new(),
    })
}

/// Fetch what is missing; what cannot be fetched comes back apart, named in
/// one line per cause.
fn fetched(
    dm: &DatasetsManifest,
    dataset: &str,
    selection: &SequenceSelection,
    opts: &FetchOptions,
) -> anyhow::Result<Sequences> {
    let fetched = fetch::fetch_available(dm, dataset, selection, opts)
        .with_context(|| format!("fetching dataset {dataset:?}"))?;
    let mut found = Vec::new();
    for d in &fetched.sequences {
        found.push(read(d)?);
    }
    for line in fetch::unavailable_summary(dataset, &fetched.unavailable) {
        eprintln!("evalctl: {line}");
    }
    Ok(Sequences {
        found,
        fetched: fetched
            .sequences
            .iter()
            .filter(|d| d.fetched)
            .map(|d| d.path.clone())
            .collect(),
        pending: Vec::new(),
        unavailable: fetched.unavailable,
    })
}

/// A fetched sequence as the planner sees it, with the manifest's tags added
/// to those of its sequence.json.
fn read(d: &SequenceDir) -> anyhow::Result<plan::SequenceInfo> {
    let mut info = plan::read_sequence(&d.dataset, &d.path)?;
    for t in &d.tags {
        if !info.tags.contains(t) {
            info.tags.push(t.clone());
        }
    }
    Ok(info)
}
