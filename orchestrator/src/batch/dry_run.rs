//! `evalctl run --dry-run`: the planned matrix and what would happen to each
//! run, printed instead of executed. Reads the plan only; writes nothing.

use std::collections::BTreeSet;

use super::matrix::Planned;
use super::sequences::Sequences;
use crate::fetch::PendingFetch;
use crate::plan::Decision;

/// Print what the batch would fetch, each algorithm's build identity, one
/// line per planned run with its action, and the counts.
pub fn print(planned: &Planned, sequences: &Sequences) {
    let pending = &sequences.pending;
    for p in pending {
        println!("{}", would_fetch_line(p));
    }
    // The build identity is what the key hashes besides the sequence and
    // parameters: e.g. `+vocabulary:missing` before the first install.
    let mut shown = BTreeSet::new();
    for p in &planned.runs {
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
    let decisions = &planned.decisions;
    for (p, d) in planned.runs.iter().zip(decisions) {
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
        planned.runs.len(),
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
}

/// The `--dry-run` line of a sequence `evalctl run` would fetch first.
fn would_fetch_line(p: &PendingFetch) -> String {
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
