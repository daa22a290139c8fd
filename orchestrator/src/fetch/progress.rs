//! What a download shows while it runs: the [`Progress`] callbacks the
//! downloader reports to, and the indicatif bars of `evalctl fetch` (one per
//! file and one overall) that implement them.

use indicatif::{MultiProgress, ProgressBar, ProgressDrawTarget, ProgressStyle};

/// Per-file progress callbacks (indicatif bars in the CLI; nothing in tests).
pub trait Progress: Send + Sync {
    fn set_total(&self, _total: Option<u64>) {}
    fn set_position(&self, _pos: u64) {}
    fn message(&self, _msg: &str) {}
    /// A line the user must see even when the fetch succeeds (a corrupted
    /// mirror, a mirror that ignores Range, an unreachable host).
    fn warn(&self, msg: &str) {
        eprintln!("evalctl: warning: {msg}");
    }
}

/// No progress display.
pub struct NoProgress;
impl Progress for NoProgress {}

/// indicatif bars: one per file and one overall.
pub(super) struct Bars {
    multi: MultiProgress,
    overall: ProgressBar,
}

/// The per-file bar, feeding the overall bar with its deltas.
pub struct FileBar {
    multi: MultiProgress,
    bar: ProgressBar,
    overall: ProgressBar,
    last: std::sync::atomic::AtomicU64,
}

impl Bars {
    pub(super) fn new(enabled: bool) -> Self {
        let multi = if enabled {
            MultiProgress::with_draw_target(ProgressDrawTarget::stderr())
        } else {
            MultiProgress::with_draw_target(ProgressDrawTarget::hidden())
        };
        // Lengths are added as servers announce them (FileBar::set_total).
        let overall = multi.add(ProgressBar::new(0));
        overall.set_style(
            ProgressStyle::with_template(
                "total {bytes}/{total_bytes} {binary_bytes_per_sec} eta {eta} {wide_bar}",
            )
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        Self { multi, overall }
    }

    pub(super) fn file(&self, name: &str) -> FileBar {
        let bar = self.multi.insert_before(&self.overall, ProgressBar::new(0));
        bar.set_style(
            ProgressStyle::with_template(
                "{prefix:30!} {bytes}/{total_bytes} {binary_bytes_per_sec} eta {eta} {msg}",
            )
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        bar.set_prefix(name.to_string());
        FileBar {
            multi: self.multi.clone(),
            bar,
            overall: self.overall.clone(),
            last: std::sync::atomic::AtomicU64::new(0),
        }
    }

    pub(super) fn finish(&self) {
        self.overall.finish();
    }
}

impl FileBar {
    pub(super) fn finish(&self) {
        self.bar.finish();
    }
}

impl Progress for FileBar {
    fn set_total(&self, total: Option<u64>) {
        if let Some(t) = total {
            let old = self.bar.length().unwrap_or(0);
            self.bar.set_length(t);
            if old == 0 {
                self.overall.inc_length(t);
            }
        }
    }
    fn set_position(&self, pos: u64) {
        use std::sync::atomic::Ordering;
        self.bar.set_position(pos);
        let last = self.last.swap(pos, Ordering::Relaxed);
        let o = self.overall.position();
        self.overall.set_position((o + pos).saturating_sub(last));
    }
    fn message(&self, msg: &str) {
        self.bar.set_message(msg.to_string());
    }
    fn warn(&self, msg: &str) {
        self.multi.suspend(|| eprintln!("evalctl: warning: {msg}"));
    }
}
