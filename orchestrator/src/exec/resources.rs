//! run.json `resources` of a finished run: wall and CPU time, mean and peak
//! cores, peak memory, the time series (written to `extra/resources.csv`),
//! the latency from the runner's frame times and the real-time factor — the
//! outcome's numbers put into the form `crate::store::resources` defines.

use std::path::Path;

use super::contract::RunOutcome;
use super::sample::Series;

/// Write the series to `<run_dir>/extra/resources.csv` (atomically). The
/// runner had `extra/` before: a link or a file there is refused, not
/// followed.
fn write_csv(run_dir: &Path, series: &Series) -> Result<(), String> {
    let extra = run_dir.join(crate::store::EXTRA_DIR);
    match std::fs::symlink_metadata(&extra) {
        Ok(m) if m.file_type().is_symlink() || !m.is_dir() => {
            return Err(format!(
                "{}: not a plain folder (the runner made it a link or a file); resources.csv not written",
                extra.display()
            ))
        }
        Ok(_) => {}
        Err(_) => std::fs::create_dir(&extra).map_err(|e| format!("{}: {e}", extra.display()))?,
    }
    let path = extra.join(crate::store::resources::RESOURCES_CSV);
    crate::fsutil::write_atomic(&path, series.csv().as_bytes())
        .map_err(|e| format!("cannot write {}: {e}", path.display()))
}

/// run.json `resources` of an outcome: wall and CPU time, mean and peak
/// cores, peak memory, the series (written to extra/resources.csv), the
/// latency from the runner's frame times and the real-time factor. Returns
/// `details` entries for what could not be read or written (never a
/// failure of the run).
pub fn resources(
    outcome: &RunOutcome,
    spec: &crate::store::RunSpec,
    run_dir: &Path,
) -> (crate::store::resources::Resources, Vec<(String, String)>) {
    use crate::store::resources::{self as res, Resources, Sampling};
    let mut errors = Vec::new();
    let wall = outcome.duration_s;
    let m = &outcome.measured;
    let samples = match m.series.as_ref().filter(|s| !s.rows().is_empty()) {
        Some(s) => match write_csv(run_dir, s) {
            Ok(()) => Some(Sampling {
                period_s: s.period().as_secs_f64(),
                count: s.rows().len() as u64,
                file: format!("{}/{}", crate::store::EXTRA_DIR, res::RESOURCES_CSV),
                cost_s: Some(s.cost().as_secs_f64()),
            }),
            Err(e) => {
                errors.push(("resources_csv_error".to_string(), e));
                None
            }
        },
        None => None,
    };
    let (latency, paced) = match res::read_frame_times(run_dir) {
        Ok(Some(f)) => (res::latency_stats(&f.seconds, &f.file), f.paced),
        Ok(None) => (None, None),
        Err(e) => {
            errors.push(("frame_times_error".to_string(), e));
            (None, None)
        }
    };
    let duration = Some(spec.sequence_duration_s).filter(|d| d.is_finite() && *d > 0.0);
    let cpu = m.cpu;
    let r = Resources {
        wall_s: wall,
        cpu_user_s: cpu.and_then(|c| c.user_s),
        cpu_system_s: cpu.and_then(|c| c.system_s),
        cpu_s: cpu.map(|c| c.total_s),
        cpu_mean_cores: cpu.filter(|_| wall > 0.0).map(|c| c.total_s / wall),
        cpu_peak_cores: m.series.as_ref().and_then(Series::cpu_peak_cores),
        peak_memory_bytes: outcome.peak_memory_bytes,
        source: m.source.clone(),
        samples,
        latency,
        sequence_duration_s: duration,
        real_time_factor: res::real_time_factor(duration, wall),
        paced,
    };
    (r, errors)
}
