//! The study as `evalctl bench registration` runs it: the grid checked, Ctrl-C
//! stopping it after the trials in flight (the partial result still written,
//! marked interrupted), a progress bar, the outputs written, the summary
//! printed and the outcome the exit status reports.

use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};

use anyhow::bail;
use indicatif::{ProgressBar, ProgressStyle};

use super::{tables, StudyConfig};

/// How a study ended (the command's exit status: 0, 1, 130).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Outcome {
    /// Every trial ran (and with `check`, every finding holds).
    Complete,
    /// `check` was asked and at least one finding of the appendix does not hold.
    FindingFailed,
    /// Ctrl-C / SIGTERM: the tables cover the trials finished so far.
    Interrupted,
}

static STOP: AtomicBool = AtomicBool::new(false);

extern "C" fn on_sigint(_: libc::c_int) {
    // Only an atomic store: async-signal-safe.
    STOP.store(true, Ordering::SeqCst);
}

/// Ctrl-C stops the study after the trials in flight; the partial result is
/// still written, marked interrupted.
fn install_stop_handler() {
    use nix::sys::signal::{sigaction, SaFlags, SigAction, SigHandler, SigSet, Signal};
    let action = SigAction::new(
        SigHandler::Handler(on_sigint),
        SaFlags::SA_RESTART,
        SigSet::empty(),
    );
    for sig in [Signal::SIGINT, Signal::SIGTERM] {
        // SAFETY: the handler only stores to an atomic.
        let _ = unsafe { sigaction(sig, &action) };
    }
}

/// Run the study of `cfg`, write its outputs to `out`, print the summary
/// (stdout) and what was done (stderr). `check`: a finding that does not hold
/// is [`Outcome::FindingFailed`].
pub fn run(cfg: StudyConfig, out: &Path, check: bool) -> anyhow::Result<Outcome> {
    if cfg.tracks == 0 || cfg.transforms == 0 {
        bail!("--tracks and --transforms must be at least 1");
    }
    if cfg.noise_stds.iter().any(|s| !(s.is_finite() && *s >= 0.0)) {
        bail!("--noise values must be non-negative numbers of metres");
    }
    if cfg
        .outlier_percents
        .iter()
        .any(|p| !(p.is_finite() && (0.0..=100.0).contains(p)))
    {
        bail!("--outliers values must be percentages in [0, 100]");
    }
    install_stop_handler();
    let total = (cfg.tracks * cfg.transforms) as u64;
    let bar = ProgressBar::new(total);
    bar.set_style(
        ProgressStyle::with_template(
            "{prefix} [{elapsed_precise}] {wide_bar} {pos}/{len} trials (eta {eta})",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    bar.set_prefix("bench-registration");
    let started = std::time::Instant::now();
    let result = super::run(&cfg, &|| bar.inc(1), &STOP);
    bar.finish_and_clear();
    let secs = started.elapsed().as_secs_f64();

    let files = super::write_outputs(&result, out)?;
    let summary = tables::summary_markdown(&result);
    println!("{summary}");
    eprintln!(
        "evalctl: {} trials × {} cells in {secs:.1} s on {} threads; wrote {} files to {}",
        result.cells.first().map(|c| c.trials).unwrap_or(0),
        result.cells.len(),
        rayon::current_num_threads(),
        files.len(),
        out.display()
    );
    if result.interrupted {
        eprintln!("evalctl: interrupted — the tables cover the trials finished so far");
        return Ok(Outcome::Interrupted);
    }
    if check && tables::findings(&result).iter().any(|f| !f.holds) {
        eprintln!("evalctl: at least one finding of the appendix does not hold (see summary.md)");
        return Ok(Outcome::FindingFailed);
    }
    Ok(Outcome::Complete)
}
