//! Signals: evalctl's own interrupt handling (Ctrl-C / SIGTERM to evalctl set a
//! flag that every batch, download and build polls; [`Interrupted`] is the error
//! that makes evalctl exit 130) and the [`ladder`] of signals that stops a run.
//!
//! A leaf module: used by `exec` (runs), `algos` (vocabulary downloads),
//! `images`, `fetch`, `manifest` and `store` (the ladder's schema), it uses
//! none of them.

pub mod ladder;

use std::sync::atomic::{AtomicBool, Ordering};

use nix::sys::signal::Signal;
use thiserror::Error;

static INTERRUPTED: AtomicBool = AtomicBool::new(false);

/// Work stopped by Ctrl-C / SIGTERM after cleaning up; `evalctl` exits 130.
/// The text says what was kept and how to resume.
#[derive(Debug, Error)]
#[error("interrupted: {0}")]
pub struct Interrupted(pub String);

extern "C" fn on_interrupt(_: libc::c_int) {
    // Only an atomic store: async-signal-safe.
    INTERRUPTED.store(true, Ordering::SeqCst);
}

/// Make SIGINT and SIGTERM to evalctl cancel every [`crate::exec::CancelToken`] (instead of
/// killing evalctl): runs are then stopped through their ladders and marked
/// `interrupted`. Runners live in their own process groups, so a terminal's
/// Ctrl-C reaches only evalctl.
pub fn install_interrupt_handler() {
    use nix::sys::signal::{sigaction, SaFlags, SigAction, SigHandler, SigSet};
    let action = SigAction::new(
        SigHandler::Handler(on_interrupt),
        SaFlags::SA_RESTART,
        SigSet::empty(),
    );
    for sig in [Signal::SIGINT, Signal::SIGTERM] {
        // SAFETY: the handler only stores to an atomic.
        let _ = unsafe { sigaction(sig, &action) };
    }
}

/// Give SIGINT and SIGTERM their default meaning again (after a batch, so a
/// library caller — `evalctl demo` — stays interruptible the usual way).
pub fn restore_default_signals() {
    use nix::sys::signal::{sigaction, SaFlags, SigAction, SigHandler, SigSet};
    let action = SigAction::new(SigHandler::SigDfl, SaFlags::empty(), SigSet::empty());
    for sig in [Signal::SIGINT, Signal::SIGTERM] {
        // SAFETY: restoring the default disposition.
        let _ = unsafe { sigaction(sig, &action) };
    }
}

/// True once evalctl received SIGINT/SIGTERM (after [`install_interrupt_handler`]).
pub fn interrupted() -> bool {
    INTERRUPTED.load(Ordering::SeqCst)
}
