//! The nightly's memory: one JSON line per night in
//! `<results>/nightly/history.jsonl`, from which the next night compares and
//! the report draws each cell's trend. Appended atomically: never half a line.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::report::compare::CellSnapshot;

/// One night: a line of `history.jsonl`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct NightSnapshot {
    /// `YYYYMMDDTHHMMSSZ` (UTC), with `-N` when two nights share a second.
    pub night: String,
    pub started_at: String,
    pub finished_at: String,
    pub report: String,
    /// Problems of the verify / run steps (they do not stop the nightly).
    pub step_errors: Vec<String>,
    pub cells: Vec<CellSnapshot>,
}

/// `<results>/nightly/history.jsonl`.
pub fn history_path(results: &Path) -> PathBuf {
    results.join("nightly").join("history.jsonl")
}

/// Read the history (oldest first). A malformed line is an error naming the line.
pub fn load_history(results: &Path) -> anyhow::Result<Vec<NightSnapshot>> {
    let path = history_path(results);
    let text = match std::fs::read_to_string(&path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(e) => return Err(anyhow::anyhow!("cannot read {}: {e}", path.display())),
    };
    text.lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty())
        .map(|(i, l)| {
            serde_json::from_str(l).map_err(|e| {
                anyhow::anyhow!(
                    "{}:{}: not a nightly record: {e} (remove or fix that line)",
                    path.display(),
                    i + 1
                )
            })
        })
        .collect()
}

/// Append one night to the history (rewritten atomically: never half a line).
pub fn append_history(results: &Path, night: &NightSnapshot) -> anyhow::Result<()> {
    let path = history_path(results);
    let mut text = match std::fs::read_to_string(&path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => String::new(),
        Err(e) => return Err(anyhow::anyhow!("cannot read {}: {e}", path.display())),
    };
    if !text.is_empty() && !text.ends_with('\n') {
        text.push('\n');
    }
    text.push_str(&serde_json::to_string(night)?);
    text.push('\n');
    crate::fsutil::write_atomic(&path, text.as_bytes())
        .map_err(|e| anyhow::anyhow!("cannot write {}: {e}", path.display()))
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use std::collections::BTreeMap;

    pub(crate) fn cell(algo: &str, m3: f64, ate: f64, m1: f64, analysed: usize) -> CellSnapshot {
        CellSnapshot {
            dataset: "d".into(),
            sequence: "s".into(),
            algorithm: algo.into(),
            runs: 3,
            analysed,
            states: BTreeMap::new(),
            m3: (analysed > 0).then_some(m3),
            ate_rmse: (analysed > 0).then_some(ate),
            m1: (analysed > 0).then_some(m1),
        }
    }

    pub(crate) fn night(id: &str, cells: Vec<CellSnapshot>) -> NightSnapshot {
        NightSnapshot {
            night: id.into(),
            started_at: String::new(),
            finished_at: String::new(),
            report: String::new(),
            step_errors: vec![],
            cells,
        }
    }

    #[test]
    fn history_round_trips_and_names_bad_lines() {
        let dir = tempfile::tempdir().expect("tempdir");
        append_history(dir.path(), &night("n1", vec![cell("a", 4.0, 0.01, 1.0, 1)]))
            .expect("append");
        append_history(dir.path(), &night("n2", vec![])).expect("append");
        let h = load_history(dir.path()).expect("load");
        assert_eq!(
            h.iter().map(|n| n.night.as_str()).collect::<Vec<_>>(),
            ["n1", "n2"]
        );
        let p = history_path(dir.path());
        let mut text = std::fs::read_to_string(&p).expect("read");
        text.push_str("{not json\n");
        std::fs::write(&p, text).expect("write");
        let err = load_history(dir.path()).expect_err("bad line").to_string();
        assert!(err.contains("history.jsonl:3"), "{err}");
    }
}
