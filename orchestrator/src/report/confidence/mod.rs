//! Rankings with confidence: for every table, bootstrap confidence intervals of
//! each cell's median ATE rmse and median M3, pairwise tests between the
//! algorithms, and a ranking that gives indistinguishable algorithms the same
//! rank. It is shown *beside* the thesis's ranking by median M3
//! ([`crate::report::table::rank_cells`]), which stays as it is.
//!
//! - CI: percentile bootstrap of the median over the cell's analysed trials
//!   ([`posetools::significance::bootstrap_median_ci`], 95 %,
//!   [`BOOTSTRAP_RESAMPLES`] resamples, fixed seed [`BOOTSTRAP_SEED`]).
//! - Completeness first: rows are grouped by tracked share (median M1); a row
//!   joins the group of the best-tracking row above it when its share is
//!   within [`TRACKED_TOLERANCE`] of that row's, else it starts a new group,
//!   ranked below. An algorithm that tracked 16 % never outranks one that
//!   tracked 99.7 %, and the pair's line says so.
//! - Within a group, rows by median ATE rmse (lower first). Two rows differ
//!   when the *small-n test* says so after Holm's correction over the table's
//!   pairs (adjusted p < [`ALPHA`]): Welch's t on the trials' log ATE
//!   (sequence tables) or the paired t on the log per-sequence medians
//!   (dataset tables with ≥ 2 sequences), both with the ratio of geometric
//!   means and its CI ([`posetools::significance::welch_log_ratio`],
//!   [`posetools::significance::paired_log_ratio`]). Where that test cannot
//!   apply (one trial, no spread on either side), the rank test decides.
//! - The rank test is shown beside it: two-sided Mann–Whitney U on the trials
//!   (sequence tables), Wilcoxon signed-rank on the per-sequence medians
//!   (dataset tables). Its smallest reachable p ([`mann_whitney_min_p`],
//!   [`wilcoxon_min_p`]) through Holm says whether it *could* decide; when not,
//!   the pair is "undecidable with n trials" and the table says how many would
//!   do. A dataset table over one sequence compares that sequence's trials.
//! - Rows that are not separated share a rank: "tied" when some test could
//!   have separated them, "undecidable" when none could. Rows without an ATE
//!   are unranked.
//!
//! [`BOOTSTRAP_RESAMPLES`]: posetools::significance::BOOTSTRAP_RESAMPLES
//! [`BOOTSTRAP_SEED`]: posetools::significance::BOOTSTRAP_SEED
//! [`mann_whitney_min_p`]: posetools::significance::mann_whitney_min_p
//! [`wilcoxon_min_p`]: posetools::significance::wilcoxon_min_p

pub mod ranking;
pub mod text;

pub use ranking::{
    compute, decidability, fmt_p, for_table, PairTest, RowConfidence, TableConfidence, ALPHA,
    LEVEL, TRACKED_TOLERANCE,
};
pub use text::{caption, evidence, html, markdown, pair_text, rank_text, rows_text, value_ci_text};

#[cfg(test)]
mod tests;
