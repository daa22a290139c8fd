//! Results-tree fixtures shared by the end-to-end tests.

use std::path::{Path, PathBuf};

/// Plant, beside the runs in `algo_dir` (`<results>/<dataset>/<sequence>/<algo>`),
/// a run of an earlier configuration: a copy of the record of one of them with
/// run key `0000000000000000` and another build identity, analysed with the
/// metrics of run `metrics_from`. Returns its directory.
pub fn plant_stale_run(algo_dir: &Path, metrics_from: &Path) -> PathBuf {
    let first = std::fs::read_dir(algo_dir)
        .expect("runs")
        .next()
        .expect("one run")
        .expect("entry")
        .path();
    let stale = algo_dir.join(STALE_KEY);
    std::fs::create_dir_all(stale.join("analysis")).expect("mkdir");
    let mut rec: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(first.join("run.json")).expect("run.json"))
            .expect("json");
    rec["run_key"] = STALE_KEY.into();
    rec["spec"]["build_identity"] = "local:an-earlier-configuration".into();
    std::fs::write(stale.join("run.json"), rec.to_string()).expect("write");
    std::fs::copy(
        metrics_from.join("analysis/metrics.json"),
        stale.join("analysis/metrics.json"),
    )
    .expect("copy");
    stale
}

/// The run key of [`plant_stale_run`]'s run.
pub const STALE_KEY: &str = "0000000000000000";
