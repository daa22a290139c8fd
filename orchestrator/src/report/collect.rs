//! Collecting the runs of a results tree for the report.
//!
//! Uses the store's own scan and types ([`crate::store::scan`], [`RunRecord`],
//! [`Metrics`]), so the report reads exactly what the runs wrote. Metrics are
//! taken only from runs whose state is `analysed`: a `metrics.json` left over from
//! an earlier attempt of a run that now failed must not make the failure look
//! like a result. A record or a metrics file that cannot be read becomes a row
//! in state `unreadable` (with the error as message): shown, never dropped.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::store::resources::Resources;
use crate::store::{scan, Metrics, RunRecord, RunState};

/// One run as the report sees it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunRow {
    pub dataset: String,
    pub sequence: String,
    pub algorithm: String,
    pub trial: u32,
    pub run_key: String,
    /// The run's state (`analysed`, `timed_out`, …, or `unreadable`).
    pub state: String,
    /// The execution's own state when the analysis moved `state` on.
    pub execution_state: Option<String>,
    /// The record's explanation or the analysis/read error.
    pub message: Option<String>,
    /// The run directory relative to the results root.
    pub dir: String,
    /// `analysis/metrics.json` of an analysed run.
    pub metrics: Option<Metrics>,
    /// What the run key is made of besides dataset, sequence and trial: the
    /// build identity (image / runner digest, ORB vocabulary) and the parameters'
    /// hash. Empty for an unreadable record.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub configuration: String,
    /// run.json `resources`: what the run cost (absent: not measured).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub resources: Option<Resources>,
    /// run.json `peak_memory_bytes` (records from before `resources` carry
    /// only this).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub peak_memory_bytes: Option<u64>,
}

/// Algorithms with runs of more than one configuration in `runs`, per dataset:
/// (dataset, algorithm, number of configurations). Their report cells merge
/// those runs, which is rarely what one wants (see docs/results.md).
pub fn mixed_configurations(runs: &[RunRow]) -> Vec<(String, String, usize)> {
    let mut seen: std::collections::BTreeMap<(&str, &str), std::collections::BTreeSet<&str>> =
        Default::default();
    for r in runs.iter().filter(|r| !r.configuration.is_empty()) {
        seen.entry((&r.dataset, &r.algorithm))
            .or_default()
            .insert(&r.configuration);
    }
    seen.into_iter()
        .filter(|(_, c)| c.len() > 1)
        .map(|((d, a), c)| (d.to_string(), a.to_string(), c.len()))
        .collect()
}

/// Every run under `results` (only `dataset` when given).
pub fn collect_runs(results: &Path, dataset: Option<&str>) -> Vec<RunRow> {
    scan::scan(results)
        .into_iter()
        .filter_map(|s| {
            let rel = s.dir.strip_prefix(results).unwrap_or(&s.dir).to_path_buf();
            let row = match s.record {
                Ok(rec) => from_record(&s.dir, &rel, rec),
                Err(e) => unreadable(&rel, e.to_string()),
            };
            dataset.is_none_or(|d| d == row.dataset).then_some(row)
        })
        .collect()
}

fn from_record(dir: &Path, rel: &Path, rec: RunRecord) -> RunRow {
    let mut row = RunRow {
        dataset: rec.spec.dataset.clone(),
        sequence: rec.spec.sequence.clone(),
        algorithm: rec.spec.algorithm.clone(),
        trial: rec.spec.trial,
        run_key: rec.run_key.clone(),
        state: rec.state.as_str().to_string(),
        execution_state: rec.execution_state.map(|s| s.as_str().to_string()),
        message: rec.analysis_error.clone().or(rec.message.clone()),
        dir: rel.display().to_string(),
        metrics: None,
        configuration: format!(
            "{}+params:{}",
            rec.spec.build_identity, rec.spec.params_hash
        ),
        resources: rec.resources.clone(),
        peak_memory_bytes: rec.peak_memory_bytes,
    };
    if rec.state == RunState::Analysed {
        match Metrics::load(dir) {
            Ok(m) => row.metrics = Some(m),
            Err(e) => {
                row.state = "unreadable".into();
                row.message = Some(e.to_string());
            }
        }
    }
    row
}

/// A row for a run directory whose run.json cannot be read: names from the path
/// (`<dataset>/<sequence>/<algorithm>/<key>`).
fn unreadable(rel: &Path, error: String) -> RunRow {
    let parts: Vec<String> = rel
        .components()
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .collect();
    let part = |i: usize| parts.get(i).cloned().unwrap_or_else(|| "?".into());
    RunRow {
        dataset: part(0),
        sequence: part(1),
        algorithm: part(2),
        trial: 0,
        run_key: part(3),
        state: "unreadable".into(),
        execution_state: None,
        message: Some(error),
        dir: rel.display().to_string(),
        metrics: None,
        configuration: String::new(),
        resources: None,
        peak_memory_bytes: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(dataset: &str, algorithm: &str, configuration: &str) -> RunRow {
        RunRow {
            dataset: dataset.into(),
            sequence: "s".into(),
            algorithm: algorithm.into(),
            trial: 0,
            run_key: "k".into(),
            state: "analysed".into(),
            execution_state: None,
            message: None,
            dir: "d".into(),
            metrics: None,
            configuration: configuration.into(),
            resources: None,
            peak_memory_bytes: None,
        }
    }

    #[test]
    fn mixed_configurations_are_found_per_dataset_and_algorithm() {
        let runs = vec![
            row("tum", "orb", "local:a+params:1"),
            row("tum", "orb", "local:a+params:1"),
            row("tum", "orb", "local:a+vocabulary:sha256:x+params:1"),
            row("tum", "lsd", "docker:b+params:2"),
            row("kitti", "orb", "local:a+params:1"),
            // unreadable records carry no configuration and are not counted
            row("kitti", "orb", ""),
        ];
        assert_eq!(
            mixed_configurations(&runs),
            vec![("tum".to_string(), "orb".to_string(), 2)]
        );
    }
}
