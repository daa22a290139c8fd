//! The life cycle of one run, shared by `evalctl run` and `evalctl exec-run`:
//! its folder made ready for a new attempt, run.json saved atomically at each
//! step (planned → running → final), the engine's outcome classified and
//! recorded with what the run reported and cost (tracking, resources,
//! provenance), then successful runs handed to the analysis.

use std::path::Path;
use std::sync::Mutex;

use chrono::Utc;

use super::classification::classify;
use super::contract::{CancelToken, Executor, RunJob, RunnerPaths, StartInfo, StopPolicy};
use super::{provenance, resources};
use crate::store::{self, Owner, RunRecord, RunSpec, RunState};

/// Outputs of a previous attempt, removed before a key is re-run.
const ATTEMPT_OUTPUTS: [&str; 6] = [
    store::POSES_TXT,
    store::KEYFRAMES_TXT,
    store::TIMING_TXT,
    store::STDOUT_LOG,
    store::STDERR_LOG,
    store::PARAMS_YAML,
];

/// Prepare the run directory for a new attempt: remove the previous outputs,
/// write params.yaml.
pub fn prepare_run_dir(run_dir: &Path, spec: &RunSpec) -> std::io::Result<()> {
    std::fs::create_dir_all(run_dir)?;
    for name in ATTEMPT_OUTPUTS {
        match std::fs::remove_file(run_dir.join(name)) {
            Ok(()) => {}
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
            Err(e) => return Err(e),
        }
    }
    for d in [store::EXTRA_DIR, store::ANALYSIS_DIR] {
        match std::fs::remove_dir_all(run_dir.join(d)) {
            Ok(()) => {}
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
            Err(e) => return Err(e),
        }
    }
    let yaml = serde_saphyr::to_string(&spec.parameters).map_err(std::io::Error::other)?;
    crate::fsutil::write_atomic(&run_dir.join(store::PARAMS_YAML), yaml.as_bytes())
}

/// Execute the run whose `record` lives in `run_dir` from planned to a final
/// state, saving run.json at every change, then hand successful runs to the
/// analysis. Returns the final state. Errors are only store errors (run.json
/// cannot be written); runner problems are states.
pub fn execute_run(
    executor: &dyn Executor,
    run_dir: &Path,
    record: &mut RunRecord,
    cancel: &CancelToken,
) -> Result<RunState, store::StoreError> {
    record.attempt += 1;
    record.owner = Some(Owner::current());
    record.state = RunState::Planned;
    record.save(run_dir)?;
    if let Err(e) = prepare_run_dir(run_dir, &record.spec) {
        record.state = RunState::Failed;
        record.execution_state = Some(RunState::Failed);
        record.message = Some(format!("cannot prepare {}: {e}", run_dir.display()));
        record.owner = None;
        record.save(run_dir)?;
        return Ok(record.state);
    }
    if cancel.is_cancelled() {
        record.state = RunState::Interrupted;
        record.execution_state = Some(RunState::Interrupted);
        record.message = Some("evalctl was interrupted before the run started".into());
        record.owner = None;
        record.save(run_dir)?;
        return Ok(record.state);
    }
    let shared = Mutex::new((record.clone(), None::<store::StoreError>));
    let on_start = |info: StartInfo| {
        let mut guard = match shared.lock() {
            Ok(g) => g,
            Err(p) => p.into_inner(),
        };
        let (rec, err) = &mut *guard;
        rec.state = RunState::Running;
        rec.runner_pid = info.runner_pid;
        rec.timings.started_at = Some(Utc::now());
        rec.details.extend(info.details);
        if let Err(e) = rec.save(run_dir) {
            *err = Some(e);
        }
    };
    let spec = record.spec.clone();
    let job = RunJob {
        run_key: &record.run_key,
        spec: &spec,
        run_dir,
        paths: RunnerPaths::for_run(&spec, run_dir),
        policy: StopPolicy::for_spec(&spec),
        cancel,
        on_start: &on_start,
    };
    let result = executor.execute(&job);
    let (rec, save_err) = match shared.into_inner() {
        Ok(v) => v,
        Err(p) => p.into_inner(),
    };
    *record = rec;
    if let Some(e) = save_err {
        return Err(e);
    }
    match result {
        Ok(outcome) => {
            let (state, message) = classify(&outcome, run_dir);
            // What it cost (frame times: untrusted, never change the state).
            let (resources, cost_errors) = resources::resources(&outcome, &spec, run_dir);
            let image = outcome.image.clone();
            record.state = state;
            record.execution_state = Some(state);
            record.message = Some(message);
            record.exit = outcome.exit;
            record.stop_reason = outcome.stop_reason;
            record.signals_sent = outcome.signals_sent;
            record.peak_memory_bytes = outcome.peak_memory_bytes;
            record.oom_killed = state == RunState::OomKilled;
            record.containment = outcome.containment;
            if record.timings.started_at.is_none() {
                record.timings.started_at = Some(outcome.started_at);
            }
            record.timings.ended_at = Some(outcome.ended_at);
            record.timings.duration_s = Some(outcome.duration_s);
            record.timings.stop_requested_at = outcome.stop_requested_at;
            record.details.extend(outcome.details);
            // The runner's account of the tracking (untrusted; never changes the state).
            match store::tracking::read(run_dir) {
                Ok(t) => record.tracking = t,
                Err(e) => {
                    record.tracking = None;
                    record
                        .details
                        .insert("tracking_error".into(), serde_json::Value::String(e));
                }
            }
            record.resources = Some(resources);
            for (k, v) in cost_errors {
                record.details.insert(k, serde_json::Value::String(v));
            }
            record.provenance = Some(provenance::collect(&spec, image));
        }
        Err(e) => {
            record.state = RunState::Failed;
            record.execution_state = Some(RunState::Failed);
            record.message = Some(e.to_string());
            record.timings.ended_at = Some(Utc::now());
            record.provenance = Some(provenance::collect(&spec, None));
        }
    }
    record.owner = None;
    record.save(run_dir)?;
    if record.state.is_success() {
        crate::evaluate::analyse_and_record(run_dir, record)?;
    }
    Ok(record.state)
}
