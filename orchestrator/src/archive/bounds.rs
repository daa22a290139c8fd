//! What one extraction may write ([`Limits`]) and what it wrote ([`Stats`]).

/// Bounds on one extraction (nested archives included).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// Absolute cap on bytes written.
    pub max_total_bytes: u64,
    /// Cap on the number of entries (files, folders, links).
    pub max_entries: u64,
    /// Bytes written may not exceed `max_ratio` × archive size ...
    pub max_ratio: f64,
    /// ... unless they stay below this floor.
    pub ratio_floor: u64,
}

impl Default for Limits {
    fn default() -> Self {
        // Image datasets barely compress (PNG inside tar/zip: ratio ≈ 1–2); a
        // ratio of 100 rejects bombs without ever touching real data.
        Self {
            max_total_bytes: 256 << 30,
            max_entries: 5_000_000,
            max_ratio: 100.0,
            ratio_floor: 1 << 30,
        }
    }
}

/// What an extraction wrote.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Stats {
    pub files: u64,
    pub bytes: u64,
    pub entries: u64,
}

/// The bytes an archive of `archive_size` may expand to under `limits`.
pub(super) fn budget(limits: &Limits, archive_size: u64) -> u64 {
    let by_ratio = (archive_size as f64 * limits.max_ratio) as u64;
    by_ratio.max(limits.ratio_floor).min(limits.max_total_bytes)
}
