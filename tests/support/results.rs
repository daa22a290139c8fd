//! Results-tree fixtures shared by the end-to-end tests: run specs and runs
//! planted beside the ones a test made.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use evalctl::exec::ladder::SignalLadder;
use evalctl::manifest::algorithms::{Alignment, Limits};
use evalctl::store::{Invocation, RunSpec};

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

/// The spec of a fixture run of `algo` on `synth/<seq>` (its folder
/// `seq_dir`, `duration_s` long) through the local executor, with a fixed
/// build identity and parameters: what a results-tree fixture records when the
/// run itself is not the subject.
pub fn synth_run_spec(
    algo: &str,
    seq: &str,
    trial: u32,
    seq_dir: &Path,
    duration_s: f64,
    alignment: Alignment,
) -> RunSpec {
    RunSpec {
        algorithm: algo.into(),
        build_identity: "test".into(),
        params_hash: "0".into(),
        parameters: BTreeMap::new(),
        dataset: "synth".into(),
        sequence: seq.into(),
        sequence_sha256: "0".into(),
        trial,
        sequence_dir: seq_dir.to_path_buf(),
        sequence_duration_s: duration_s,
        invocation: Invocation::Local {
            command: vec!["true".into()],
            env: BTreeMap::new(),
        },
        timeout_s: 60.0,
        idle_s: None,
        ladder: SignalLadder::default(),
        limits: Limits::default(),
        alignment,
        analysis: Default::default(),
    }
}
