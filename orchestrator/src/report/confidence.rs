//! Rankings with confidence: for every table, bootstrap confidence intervals of
//! each cell's median ATE rmse and median M3, pairwise tests between the
//! algorithms, and a ranking that gives indistinguishable algorithms the same
//! rank. It is shown *beside* the thesis's ranking by median M3
//! ([`super::rank_cells`]), which stays as it is.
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

use std::collections::BTreeMap;
use std::fmt::Write as _;

use posetools::significance::{
    bootstrap_median_ci, holm, mann_whitney_min_p, mann_whitney_trials_needed, mann_whitney_u,
    paired_log_ratio, welch_log_ratio, wilcoxon, wilcoxon_min_p, wilcoxon_sequences_needed,
    Interval, LogRatio, NotApplicable, BOOTSTRAP_RESAMPLES, BOOTSTRAP_SEED,
};
use serde::{Deserialize, Serialize};

use super::{MetricId, Report, RunRow, Table};

/// Significance level of the ties.
pub const ALPHA: f64 = 0.05;
/// Confidence level of the intervals.
pub const LEVEL: f64 = 0.95;
/// Tracked shares (M1, fraction) within this of a group's best are comparable.
pub const TRACKED_TOLERANCE: f64 = 0.10;

/// One algorithm's row of a table's confidence section.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RowConfidence {
    pub algorithm: String,
    /// The thesis ranking (median M3) of the table, for reference.
    pub thesis_rank: Option<usize>,
    /// Rank by tracked share, then median ATE rmse with ties by the tests
    /// (None: no ATE).
    pub rank: Option<usize>,
    /// Shares its rank with another algorithm that a test could have told
    /// apart and did not.
    pub tied: bool,
    /// Shares its rank with another algorithm that no test at hand could tell
    /// apart (too few trials or sequences).
    #[serde(default)]
    pub undecidable: bool,
    /// Trials with an ATE rmse.
    pub n: usize,
    /// Median tracked share (M1) over the trials.
    #[serde(default)]
    pub tracked: Option<f64>,
    /// The completeness group (0: the best-tracking).
    #[serde(default)]
    pub group: Option<usize>,
    pub ate_median: Option<f64>,
    pub ate_ci: Option<Interval>,
    pub m3_median: Option<f64>,
    pub m3_ci: Option<Interval>,
}

/// One pairwise comparison; `a` is ranked at or above `b`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PairTest {
    pub a: String,
    pub b: String,
    /// Samples: trials (Mann–Whitney) or common sequences (Wilcoxon).
    pub n_a: usize,
    pub n_b: usize,
    /// The rank test's p and Holm-adjusted p.
    pub p: f64,
    pub p_holm: f64,
    /// The smallest p the rank test can reach with these sizes, and through Holm.
    #[serde(default)]
    pub p_floor: f64,
    #[serde(default)]
    pub p_holm_floor: f64,
    /// The rank test could reject at α with these sizes.
    #[serde(default)]
    pub rank_decidable: bool,
    /// The small-n test: ratio of geometric mean ATE (a over b), its CI and p.
    #[serde(default)]
    pub log_ratio: Option<LogRatio>,
    #[serde(default)]
    pub log_ratio_p_holm: Option<f64>,
    /// Why the small-n test does not apply.
    #[serde(default)]
    pub log_ratio_not: Option<NotApplicable>,
    /// Both tracked comparable shares (same completeness group).
    #[serde(default)]
    pub comparable: bool,
    /// a and b are ranked apart.
    pub different: bool,
    /// What decided: `tracked`, `welch-log`, `paired-t-log`, `mann-whitney`,
    /// `wilcoxon`, or `undecidable`.
    #[serde(default)]
    pub decided_by: String,
}

/// The confidence section of one table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TableConfidence {
    /// [`Table::id`] of the table it belongs to.
    pub table: String,
    /// The rank test: `mann-whitney` (trials) or `wilcoxon` (sequences).
    pub test: String,
    /// The small-n test: `welch-log` (trials) or `paired-t-log` (sequences).
    #[serde(default)]
    pub small_n_test: String,
    /// Trials each (Mann–Whitney) or sequences (Wilcoxon) the rank test needs
    /// to decide with Holm over this table's pairs.
    #[serde(default)]
    pub rank_test_needs: usize,
    /// Sentences for people: what the rank test can reach, what is compared.
    #[serde(default)]
    pub notes: Vec<String>,
    pub rows: Vec<RowConfidence>,
    pub pairs: Vec<PairTest>,
}

fn values<'a>(runs: impl Iterator<Item = &'a RunRow>, id: MetricId) -> Vec<f64> {
    runs.filter_map(|r| r.metrics.as_ref().and_then(|m| id.value(m)))
        .filter(|v| v.is_finite())
        .collect()
}

fn median(v: &[f64]) -> Option<f64> {
    super::Summary::of(v).map(|s| s.median)
}

fn ci(v: &[f64]) -> Option<Interval> {
    bootstrap_median_ci(v, LEVEL, BOOTSTRAP_RESAMPLES, BOOTSTRAP_SEED)
}

/// The order of rows with an ATE: completeness groups by tracked share
/// (best first), then median ATE within a group; sets each row's group.
fn order_by_completeness(rows: &mut [RowConfidence]) {
    rows.sort_by(|a, b| {
        b.tracked
            .unwrap_or(0.0)
            .total_cmp(&a.tracked.unwrap_or(0.0))
            .then_with(|| a.algorithm.cmp(&b.algorithm))
    });
    let mut group = 0;
    let mut best = None::<f64>;
    for r in rows.iter_mut() {
        let t = r.tracked.unwrap_or(0.0);
        match best {
            Some(b) if b - t <= TRACKED_TOLERANCE + 1e-12 => {}
            Some(_) => {
                group += 1;
                best = Some(t);
            }
            None => best = Some(t),
        }
        r.group = Some(group);
    }
    rows.sort_by(|a, b| {
        a.group.cmp(&b.group).then_with(|| {
            a.ate_median
                .unwrap_or(f64::INFINITY)
                .total_cmp(&b.ate_median.unwrap_or(f64::INFINITY))
                .then_with(|| a.algorithm.cmp(&b.algorithm))
        })
    });
}

/// The confidence section of `table` from the report's runs.
pub fn for_table(table: &Table, runs: &[RunRow]) -> TableConfidence {
    // Dataset tables compare over the sequences every algorithm ran.
    let compared: Option<&Vec<String>> =
        table.compared.as_ref().filter(|_| table.sequence.is_none());
    let in_cell = |algo: &str| -> Vec<&RunRow> {
        runs.iter()
            .filter(|r| {
                r.dataset == table.dataset
                    && r.algorithm == algo
                    && table.sequence.as_ref().is_none_or(|s| &r.sequence == s)
                    && compared.is_none_or(|c| c.contains(&r.sequence))
            })
            .collect()
    };
    let rows: Vec<RowConfidence> = table
        .cells
        .iter()
        .map(|c| {
            let ate = values(in_cell(&c.algorithm).into_iter(), MetricId::AteRmse);
            let m3 = values(in_cell(&c.algorithm).into_iter(), MetricId::M3);
            let m1 = values(in_cell(&c.algorithm).into_iter(), MetricId::M1);
            RowConfidence {
                algorithm: c.algorithm.clone(),
                thesis_rank: c.rank,
                rank: None,
                tied: false,
                undecidable: false,
                n: ate.len(),
                tracked: median(&m1),
                group: None,
                ate_median: median(&ate),
                ate_ci: ci(&ate),
                m3_median: median(&m3),
                m3_ci: ci(&m3),
            }
        })
        .collect();
    let (mut rows, mut unranked): (Vec<_>, Vec<_>) =
        rows.into_iter().partition(|r| r.ate_median.is_some());
    order_by_completeness(&mut rows);
    unranked.sort_by(|a, b| a.algorithm.cmp(&b.algorithm));
    let ranked = rows.len();
    // Across sequences only with ≥ 2 of them; one sequence: its trials.
    let n_sequences = compared.map_or(1, Vec::len);
    let across = table.sequence.is_none() && n_sequences >= 2;
    let per_sequence = |algo: &str| -> BTreeMap<String, f64> {
        let mut by: BTreeMap<String, Vec<f64>> = BTreeMap::new();
        for r in in_cell(algo) {
            if let Some(v) = r.metrics.as_ref().and_then(|m| MetricId::AteRmse.value(m)) {
                by.entry(r.sequence.clone()).or_default().push(v);
            }
        }
        by.into_iter()
            .filter_map(|(s, v)| median(&v).map(|m| (s, m)))
            .collect()
    };
    struct Raw {
        i: usize,
        j: usize,
        n_a: usize,
        n_b: usize,
        p: f64,
        floor: f64,
        lr: Result<LogRatio, NotApplicable>,
    }
    let mut raw = Vec::new();
    for i in 0..ranked {
        for j in i + 1..ranked {
            let (a, b) = (&rows[i].algorithm, &rows[j].algorithm);
            let (x, y) = if across {
                let (ma, mb) = (per_sequence(a), per_sequence(b));
                ma.iter()
                    .filter_map(|(s, x)| mb.get(s).map(|y| (*x, *y)))
                    .unzip()
            } else {
                (
                    values(in_cell(a).into_iter(), MetricId::AteRmse),
                    values(in_cell(b).into_iter(), MetricId::AteRmse),
                )
            };
            let (p, floor, lr) = if across {
                (
                    wilcoxon(&x, &y).map_or(1.0, |t| t.p),
                    wilcoxon_min_p(x.len()),
                    paired_log_ratio(&x, &y, LEVEL),
                )
            } else {
                (
                    mann_whitney_u(&x, &y).map_or(1.0, |t| t.p),
                    mann_whitney_min_p(x.len(), y.len()),
                    welch_log_ratio(&x, &y, LEVEL),
                )
            };
            raw.push(Raw {
                i,
                j,
                n_a: x.len(),
                n_b: y.len(),
                p,
                floor,
                lr,
            });
        }
    }
    let m = raw.len();
    let p_holm = holm(&raw.iter().map(|r| r.p).collect::<Vec<_>>());
    let floor_holm = holm(&raw.iter().map(|r| r.floor).collect::<Vec<_>>());
    let lr_p: Vec<f64> = raw
        .iter()
        .filter_map(|r| r.lr.as_ref().ok().map(|l| l.p))
        .collect();
    let mut lr_holm = holm(&lr_p).into_iter();
    let (rank_test, small_test) = if across {
        ("wilcoxon", "paired-t-log")
    } else {
        ("mann-whitney", "welch-log")
    };
    let level_adj = ALPHA / m.max(1) as f64;
    let needs = if across {
        wilcoxon_sequences_needed(level_adj)
    } else {
        mann_whitney_trials_needed(level_adj)
    };
    let mut pairs = Vec::new();
    let mut by_pair = vec![vec![None::<usize>; ranked]; ranked];
    for (k, r) in raw.into_iter().enumerate() {
        let comparable = rows[r.i].group == rows[r.j].group;
        let rank_decidable = floor_holm[k] < ALPHA;
        let lr_ph = r.lr.as_ref().ok().and_then(|_| lr_holm.next());
        let (different, decided_by) = if !comparable {
            (true, "tracked")
        } else if let Some(ph) = lr_ph {
            (ph < ALPHA, small_test)
        } else if rank_decidable {
            (p_holm[k] < ALPHA, rank_test)
        } else {
            (false, "undecidable")
        };
        by_pair[r.i][r.j] = Some(pairs.len());
        pairs.push(PairTest {
            a: rows[r.i].algorithm.clone(),
            b: rows[r.j].algorithm.clone(),
            n_a: r.n_a,
            n_b: r.n_b,
            p: r.p,
            p_holm: p_holm[k],
            p_floor: r.floor,
            p_holm_floor: floor_holm[k],
            rank_decidable,
            log_ratio: r.lr.as_ref().ok().copied(),
            log_ratio_p_holm: lr_ph,
            log_ratio_not: r.lr.err(),
            comparable,
            different,
            decided_by: decided_by.into(),
        });
    }
    // Ranks: a row takes a new rank when it differs from the first row of the
    // current rank group; else it shares it, tied or undecidable.
    let mut leader = 0;
    for k in 0..ranked {
        let pair = (k > 0).then(|| &pairs[by_pair[leader][k].unwrap_or(0)]);
        match pair {
            None => rows[k].rank = Some(1),
            Some(p) if p.different => {
                leader = k;
                rows[k].rank = Some(k + 1);
            }
            Some(p) => {
                rows[k].rank = Some(leader + 1);
                if p.decided_by == "undecidable" {
                    rows[k].undecidable = true;
                } else {
                    rows[k].tied = true;
                }
                // The group's first row: tied if any member is, else undecidable.
                let any_tied = rows[k].tied || rows[leader].tied;
                rows[leader].tied = any_tied;
                rows[leader].undecidable = !any_tied;
            }
        }
    }
    let mut notes = Vec::new();
    if table.sequence.is_none() && n_sequences < 2 && ranked > 1 {
        notes.push(format!(
            "Over {n_sequences} sequence the Wilcoxon signed-rank test cannot decide \
             (its smallest p is 2^(1−n) = {}; ≥ {} sequences are needed to reach p < {ALPHA}, \
             ≥ {} with Holm over {m} pairs): this table compares that sequence's trials.",
            fmt_p(wilcoxon_min_p(n_sequences)),
            wilcoxon_sequences_needed(ALPHA),
            wilcoxon_sequences_needed(level_adj),
        ));
    }
    if let Some(p) = pairs.iter().find(|p| !p.rank_decidable) {
        notes.push(if across {
            format!(
                "The Wilcoxon signed-rank test over {} sequences cannot go below p = {} \
                 (2^(1−n)); with Holm over {m} pairs it needs ≥ {needs} sequences to decide.",
                p.n_a,
                fmt_p(p.p_floor)
            )
        } else {
            format!(
                "The Mann–Whitney U test with {} against {} trials cannot go below p = {} \
                 (2/C(n₁+n₂, n₁)); with Holm over {m} pairs it needs ≥ {needs} trials each \
                 to decide.",
                p.n_a,
                p.n_b,
                fmt_p(p.p_floor)
            )
        });
    }
    rows.extend(unranked);
    TableConfidence {
        table: table.id(),
        test: rank_test.into(),
        small_n_test: small_test.into(),
        rank_test_needs: needs,
        notes,
        rows,
        pairs,
    }
}

/// What the report's tests can decide for `algorithms` compared on one
/// sequence with `trials` each (for plans: the demo, the nightly matrix);
/// `None` with fewer than two algorithms.
pub fn decidability(algorithms: usize, trials: usize) -> Option<String> {
    if algorithms < 2 {
        return None;
    }
    let m = algorithms * (algorithms - 1) / 2;
    let needs = mann_whitney_trials_needed(ALPHA / m as f64);
    let floor = mann_whitney_min_p(trials, trials);
    let plural = |n: usize| if n == 1 { "" } else { "s" };
    let head = format!("{algorithms} algorithms × {trials} trial{}", plural(trials));
    Some(if trials < 2 {
        format!(
            "{head}: no test can separate them — Welch's t on log ATE needs ≥ 2 trials each,              the Mann–Whitney U test ≥ {needs} (Holm over {m} pair{}); the tested ranking              calls them undecidable.",
            plural(m)
        )
    } else if floor * m as f64 >= ALPHA {
        format!(
            "{head}: Welch's t on log ATE can separate them (when the trials spread); the              Mann–Whitney U test cannot (best p = {}; ≥ {needs} trials each with Holm over {m}              pair{}) and is reported as undecidable.",
            fmt_p(floor),
            plural(m)
        )
    } else {
        format!(
            "{head}: Welch's t on log ATE and the Mann–Whitney U test (best p = {}, Holm over              {m} pair{}) can both decide.",
            fmt_p(floor),
            plural(m)
        )
    })
}

/// The confidence sections of every table of the report.
pub fn compute(report: &Report) -> Vec<TableConfidence> {
    report
        .tables
        .iter()
        .map(|t| for_table(t, &report.runs))
        .collect()
}

/// A p-value for people: 0.1, 0.0033, 2.6e-7.
pub fn fmt_p(p: f64) -> String {
    if p >= 0.001 {
        let s = format!("{p:.4}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        s.to_string()
    } else {
        format!("{p:.1e}")
    }
}

/// "1", "2 (tied)", "2 (undecidable)", "–".
pub fn rank_text(r: &RowConfidence) -> String {
    match (r.rank, r.tied, r.undecidable) {
        (Some(k), true, _) => format!("{k} (tied)"),
        (Some(k), false, true) => format!("{k} (undecidable)"),
        (Some(k), false, false) => k.to_string(),
        (None, _, _) => "–".into(),
    }
}

/// "0.0123 [0.0110–0.0131]" or "—".
pub fn value_ci_text(id: MetricId, median: Option<f64>, ci: Option<Interval>) -> String {
    match (median, ci) {
        (Some(m), Some(c)) => format!(
            "{} [{}–{}]",
            id.display(m),
            id.display(c.lo),
            id.display(c.hi)
        ),
        (Some(m), None) => id.display(m),
        _ => "—".into(),
    }
}

fn tracked_text(v: Option<f64>) -> String {
    v.map_or("—".into(), |t| format!("{:.1} %", 100.0 * t))
}

fn test_name(id: &str) -> &'static str {
    match id {
        "welch-log" => "Welch's t on log ATE",
        "paired-t-log" => "paired t on log per-sequence ATE",
        "mann-whitney" => "Mann–Whitney U",
        "wilcoxon" => "Wilcoxon signed-rank",
        _ => "no test",
    }
}

/// One pair for people: "orb_slam2_rgbd: 3.23× lower ATE than lsd_slam
/// [95 % CI 3.09–3.38], Welch's t on log ATE p = 2.6e-7 (Holm 1.5e-6);
/// Mann–Whitney U p = 0.1: undecidable with 3 against 3 trials (needs ≥ 5
/// trials each) — ranked apart."
pub fn pair_text(c: &TableConfidence, p: &PairTest, rows: &[RowConfidence]) -> String {
    let tracked = |n: &str| {
        rows.iter()
            .find(|r| r.algorithm == n)
            .and_then(|r| r.tracked)
    };
    let mut o = String::new();
    if !p.comparable {
        let _ = write!(
            o,
            "{} above {} by completeness: tracked {} against {} (more than {:.0} points \
             apart). ",
            p.a,
            p.b,
            tracked_text(tracked(&p.a)),
            tracked_text(tracked(&p.b)),
            100.0 * TRACKED_TOLERANCE
        );
    }
    match (&p.log_ratio, &p.log_ratio_not) {
        (Some(l), _) => {
            let (word, k, lo, hi) = if l.ratio <= 1.0 {
                ("lower", 1.0 / l.ratio, 1.0 / l.ci.hi, 1.0 / l.ci.lo)
            } else {
                ("higher", l.ratio, l.ci.lo, l.ci.hi)
            };
            let _ = write!(
                o,
                "{}: {k:.2}× {word} ATE than {} [95 % CI {lo:.2}–{hi:.2}], {} p = {} (Holm {})",
                p.a,
                p.b,
                test_name(&c.small_n_test),
                fmt_p(l.p),
                fmt_p(p.log_ratio_p_holm.unwrap_or(1.0))
            );
        }
        (None, why) => {
            let _ = write!(
                o,
                "{} against {}: {} does not apply ({})",
                p.a,
                p.b,
                test_name(&c.small_n_test),
                why.map_or("no data", |w| w.text())
            );
        }
    }
    let unit = if c.test == "wilcoxon" {
        format!("{} sequences", p.n_a)
    } else {
        format!("{} against {} trials", p.n_a, p.n_b)
    };
    if p.rank_decidable {
        let _ = write!(
            o,
            "; {} p = {} (Holm {}, {unit})",
            test_name(&c.test),
            fmt_p(p.p),
            fmt_p(p.p_holm)
        );
    } else {
        let _ = write!(
            o,
            "; {} p = {}: undecidable with {unit} (needs ≥ {} {})",
            test_name(&c.test),
            fmt_p(p.p),
            c.rank_test_needs,
            if c.test == "wilcoxon" {
                "sequences"
            } else {
                "trials each"
            }
        );
    }
    let verdict = match (p.different, p.decided_by.as_str()) {
        (_, "tracked") => String::new(),
        (true, by) => format!(" — ranked apart by {}", test_name(by)),
        (false, "undecidable") => " — no test can decide: same rank (undecidable)".into(),
        (false, _) => " — not separated: same rank (tied)".into(),
    };
    o.push_str(&verdict);
    o.push('.');
    o
}

/// What the ranks rest on, for people: each row against the next, and every
/// pair ranked by completeness against its ATE (the lower-tracking row had
/// the lower median ATE).
pub fn evidence(c: &TableConfidence) -> Vec<String> {
    let ranked: Vec<&RowConfidence> = c.rows.iter().filter(|r| r.rank.is_some()).collect();
    let pos = |n: &str| ranked.iter().position(|r| r.algorithm == n);
    let ate = |n: &str| {
        ranked
            .iter()
            .find(|r| r.algorithm == n)
            .and_then(|r| r.ate_median)
    };
    c.pairs
        .iter()
        .filter(|p| {
            let next = matches!((pos(&p.a), pos(&p.b)), (Some(i), Some(j)) if j == i + 1);
            let inverted =
                !p.comparable && matches!((ate(&p.a), ate(&p.b)), (Some(x), Some(y)) if y < x);
            next || inverted
        })
        .map(|p| pair_text(c, p, &c.rows))
        .collect()
}

/// The header line explaining a section.
pub fn caption(c: &TableConfidence) -> String {
    let (small, rank, unit) = if c.test == "wilcoxon" {
        (
            "the paired t-test on the log per-sequence median ATE",
            "the Wilcoxon signed-rank test",
            "sequences",
        )
    } else {
        (
            "Welch's t-test on the log ATE of the trials",
            "the Mann–Whitney U test",
            "trials",
        )
    };
    format!(
        "Ranking with confidence: median [95 % bootstrap CI, {BOOTSTRAP_RESAMPLES} resamples] \
         over trials. Ranked by completeness first — an algorithm whose tracked share (median \
         M1) is more than {:.0} points below a better-tracking one ranks below it — then by \
         median ATE rmse; {small} (Holm, α = {ALPHA}) decides whether two rows differ, {rank} \
         is shown beside it. Rows not told apart share a rank: tied (a test could have \
         separated them) or undecidable (too few {unit} for any test). The thesis rank \
         (median M3) is kept.",
        100.0 * TRACKED_TOLERANCE
    )
}

/// The header and rows of a section as plain text cells.
pub fn rows_text(c: &TableConfidence) -> (Vec<&'static str>, Vec<Vec<String>>) {
    let header = vec![
        "rank (tests)",
        "algorithm",
        "thesis rank (M3)",
        "tracked (M1)",
        "ATE rmse [m] median [95 % CI]",
        "M3 median [95 % CI]",
    ];
    let rows = c
        .rows
        .iter()
        .map(|r| {
            vec![
                rank_text(r),
                r.algorithm.clone(),
                r.thesis_rank.map_or("–".into(), |k| k.to_string()),
                tracked_text(r.tracked),
                value_ci_text(MetricId::AteRmse, r.ate_median, r.ate_ci),
                value_ci_text(MetricId::M3, r.m3_median, r.m3_ci),
            ]
        })
        .collect();
    (header, rows)
}

/// The Markdown of a section (caption + table + evidence), for `report.md`.
pub fn markdown(c: &TableConfidence, esc: impl Fn(&str) -> String) -> String {
    let mut o = String::new();
    let _ = writeln!(o, "{}\n", caption(c));
    let (header, rows) = rows_text(c);
    let _ = writeln!(o, "| {} |", header.join(" | "));
    let _ = writeln!(o, "|{}", "---|".repeat(header.len()));
    for r in rows {
        let cells: Vec<String> = r.iter().map(|s| esc(s)).collect();
        let _ = writeln!(o, "| {} |", cells.join(" | "));
    }
    o.push('\n');
    for line in evidence(c).iter().chain(&c.notes) {
        let _ = writeln!(o, "- {}", esc(line));
    }
    if !c.notes.is_empty() || c.rows.len() > 1 {
        o.push('\n');
    }
    o
}

/// The HTML of a section, for `report.html` (a plain table after the ranked one).
pub fn html(c: &TableConfidence, esc: impl Fn(&str) -> String) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "<p class=\"confidence\">{}</p>\n<table class=\"confidence\" data-table=\"{}\">\n<thead><tr>",
        esc(&caption(c)),
        esc(&c.table)
    );
    let (header, rows) = rows_text(c);
    for h in header {
        let _ = write!(o, "<th>{}</th>", esc(h));
    }
    o.push_str("</tr></thead>\n<tbody>\n");
    for (r, cells) in c.rows.iter().zip(rows) {
        let _ = write!(
            o,
            "<tr data-algorithm=\"{}\" data-tied=\"{}\" data-undecidable=\"{}\">",
            esc(&r.algorithm),
            r.tied,
            r.undecidable
        );
        for cell in cells {
            let _ = write!(o, "<td>{}</td>", esc(&cell));
        }
        o.push_str("</tr>\n");
    }
    o.push_str("</tbody></table>\n");
    let lines: Vec<String> = evidence(c).into_iter().chain(c.notes.clone()).collect();
    if !lines.is_empty() {
        o.push_str("<ul class=\"evidence\">\n");
        for l in lines {
            let _ = writeln!(o, "<li>{}</li>", esc(&l));
        }
        o.push_str("</ul>\n");
    }
    o
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::Report;
    use rand::SeedableRng;
    use rand_distr::{Distribution, Normal};

    fn run(algo: &str, seq: &str, trial: u32, ate: f64, m3: f64) -> RunRow {
        run_tracked(algo, seq, trial, ate, m3, 1.0)
    }

    fn run_tracked(algo: &str, seq: &str, trial: u32, ate: f64, m3: f64, m1: f64) -> RunRow {
        let metrics: crate::store::Metrics = serde_json::from_value(serde_json::json!({
            "algorithm": algo, "dataset": "d", "sequence": seq, "trial": trial,
            "run_key": format!("{algo}-{seq}-{trial}"), "alignment": "sim3",
            "u1": 0.01, "u2": 0.1, "n_groundtruth": 100, "n_estimate": 100, "n_matched": 100,
            "m3": m3, "m1": m1,
            "ate": {"n": 100, "rmse": ate, "mean": ate, "median": ate, "std": 0.0,
                    "min": ate, "max": ate, "sse": ate * ate * 100.0}
        }))
        .expect("metrics");
        serde_json::from_value(serde_json::json!({
            "dataset": "d", "sequence": seq, "algorithm": algo, "trial": trial,
            "run_key": format!("{algo}-{seq}-{trial}"), "state": "analysed",
            "dir": format!("d/{seq}/{algo}/{trial}"), "metrics": metrics,
            "configuration": "c"
        }))
        .expect("run row")
    }

    /// `a` and `b`: 8 trials each from one distribution (ATE 5 cm ± 5 mm);
    /// `c`: clearly worse (20 cm ± 5 mm). Fixed seed.
    fn runs() -> Vec<RunRow> {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let noise = Normal::new(0.0, 0.005).expect("normal");
        let mut out = Vec::new();
        for (algo, mean) in [("a", 0.05), ("b", 0.05), ("c", 0.20)] {
            for seq in ["s1", "s2", "s3", "s4", "s5", "s6"] {
                for trial in 0..8 {
                    let ate = mean + noise.sample(&mut rng);
                    out.push(run(algo, seq, trial, ate, 5.0 - 20.0 * ate));
                }
            }
        }
        out
    }

    #[test]
    fn one_distribution_is_tied_and_a_separated_one_differs() {
        let r = Report::build("t", std::path::Path::new("."), None, runs());
        let seq = r
            .tables
            .iter()
            .find(|t| t.sequence.as_deref() == Some("s1"))
            .expect("table");
        let c = r.confidence_of(seq).expect("confidence");
        assert_eq!(c.test, "mann-whitney");
        let row = |n: &str| c.rows.iter().find(|x| x.algorithm == n).expect("row");
        let (a, b, cc) = (row("a"), row("b"), row("c"));
        assert_eq!(a.rank, b.rank, "{c:?}");
        assert!(a.tied && b.tied, "{c:?}");
        assert_eq!(cc.rank, Some(3));
        assert!(!cc.tied);
        let pair = |x: &str, y: &str| {
            c.pairs
                .iter()
                .find(|p| (p.a == x && p.b == y) || (p.a == y && p.b == x))
                .expect("pair")
        };
        assert!(!pair("a", "b").different && pair("a", "b").p_holm >= ALPHA);
        // 8 against 8, fully separated: exact p = 2/C(16,8) = 1.554e-4, ×3 (Holm).
        assert!(pair("a", "c").different);
        assert!((pair("a", "c").p - 2.0 / 12870.0).abs() < 1e-12);
        // The CI brackets the median and lies inside the trials' range.
        let ci = a.ate_ci.expect("ci");
        let med = a.ate_median.expect("median");
        assert!(ci.lo <= med && med <= ci.hi && ci.lo < ci.hi, "{ci:?}");
        // Dataset table: Wilcoxon on the six per-sequence medians; c is worse
        // on all six (exact p = 2/64 = 0.03125; ×2 with Holm → not < 0.05).
        let all = r
            .tables
            .iter()
            .find(|t| t.sequence.is_none())
            .expect("dataset table");
        let d = r.confidence_of(all).expect("confidence");
        assert_eq!(d.test, "wilcoxon");
        let p = d
            .pairs
            .iter()
            .find(|p| p.a == "a" && p.b == "c" || p.a == "c" && p.b == "a")
            .expect("pair");
        assert!((p.p - 0.03125).abs() < 1e-12, "{p:?}");
        // Through Holm over 3 pairs (α/3) the floor 1/32 is not enough: the
        // Wilcoxon test cannot decide with 6 sequences (7 would do); the
        // paired t on log medians does.
        assert!(!p.rank_decidable && d.rank_test_needs == 7, "{p:?}");
        assert!(p.different && p.decided_by == "paired-t-log", "{p:?}");
        // The markdown shows the section with the tie mark.
        let md = crate::report::format::markdown::render(&r);
        assert!(
            md.contains("Ranking with confidence") && md.contains("(tied)"),
            "{md}"
        );
        assert!(md.contains("95 % CI"));
    }

    /// A run whose M3 follows from its tracked share and ATE as the thesis's
    /// quality function would give for a constant error (u1 = 1 cm, u2 = 10 cm).
    fn run_m1(algo: &str, trial: u32, ate: f64, m1: f64) -> RunRow {
        let m3 = m1 * posetools::metrics::thesis::quality(ate, 0.01, 0.1);
        run_tracked(algo, "fr1_xyz", trial, ate, m3, m1)
    }

    /// The real TUM fr1_xyz report of the four seed algorithms, 3 trials each:
    /// the ATEs (the trials behind each median [CI] of the published table)
    /// and tracked shares.
    fn fr1_xyz() -> Vec<RunRow> {
        let cells: [(&str, [f64; 3], f64); 4] = [
            ("orb_slam2_mono", [0.0091, 0.0093, 0.0100], 0.77),
            ("orb_slam2_rgbd", [0.0093, 0.0095, 0.0097], 0.99),
            ("svo", [0.0252; 3], 0.16),
            ("lsd_slam", [0.0301, 0.0307, 0.0313], 0.997),
        ];
        let mut out = Vec::new();
        for (algo, ates, m1) in cells {
            for (t, ate) in ates.into_iter().enumerate() {
                out.push(run_m1(algo, t as u32, ate, m1));
            }
        }
        out
    }

    fn row<'a>(c: &'a TableConfidence, n: &str) -> &'a RowConfidence {
        c.rows.iter().find(|x| x.algorithm == n).expect("row")
    }

    fn pair<'a>(c: &'a TableConfidence, a: &str, b: &str) -> &'a PairTest {
        c.pairs
            .iter()
            .find(|p| p.a == a && p.b == b)
            .unwrap_or_else(|| panic!("no pair {a} above {b}: {:?}", c.pairs))
    }

    #[test]
    fn fr1_xyz_three_trials_is_ranked_by_the_small_n_test_and_completeness() {
        let r = Report::build("t", std::path::Path::new("."), None, fr1_xyz());
        let seq = r
            .tables
            .iter()
            .find(|t| t.sequence.is_some())
            .expect("table");
        let c = r.confidence_of(seq).expect("confidence");
        // The fixture is the published one: thesis ranks 3, 1, 4, 2.
        let thesis: Vec<Option<usize>> = ["orb_slam2_mono", "orb_slam2_rgbd", "svo", "lsd_slam"]
            .iter()
            .map(|a| row(c, a).thesis_rank)
            .collect();
        assert_eq!(thesis, vec![Some(3), Some(1), Some(4), Some(2)]);
        let ranks: Vec<(&str, Option<usize>, bool, bool)> = c
            .rows
            .iter()
            .map(|x| (x.algorithm.as_str(), x.rank, x.tied, x.undecidable))
            .collect();
        assert_eq!(
            ranks,
            vec![
                ("orb_slam2_rgbd", Some(1), false, false),
                ("lsd_slam", Some(2), false, false),
                ("orb_slam2_mono", Some(3), false, false),
                ("svo", Some(4), false, false),
            ],
            "{c:#?}"
        );
        // RGB-D against LSD-SLAM: the U test cannot decide (3 vs 3: p ≥ 0.1),
        // Welch's t on log ATE does — scipy's numbers (posetools's tests).
        let p = pair(c, "orb_slam2_rgbd", "lsd_slam");
        assert!(p.comparable && p.different, "{p:?}");
        assert_eq!(p.decided_by, "welch-log");
        assert!(!p.rank_decidable);
        assert!((p.p_floor - 0.1).abs() < 1e-15 && (p.p - 0.1).abs() < 1e-12);
        let l = p.log_ratio.expect("welch");
        // scipy 1.17.1: ttest_ind(log(rgbd), log(lsd), equal_var=False) on
        // [0.0093, 0.0095, 0.0097] and [0.0301, 0.0307, 0.0313].
        assert!((l.p - 2.569098141753766e-07).abs() < 1e-9, "{l:?}");
        assert!((l.ratio - 0.3094399340410735).abs() < 1e-9, "{l:?}");
        let holm_p = p.log_ratio_p_holm.expect("holm");
        assert!(holm_p >= l.p && holm_p < ALPHA);
        // With Holm over the 6 pairs the U test needs 5 trials each.
        assert_eq!(c.rank_test_needs, 5);
        // SVO (16 % tracked) below LSD-SLAM (99.7 %), for completeness.
        let s = pair(c, "lsd_slam", "svo");
        assert!(!s.comparable && s.different && s.decided_by == "tracked");
        // SVO is deterministic (no spread): Welch still applies against a group
        // with spread (ν = 2, scipy: p = 0.003256025909620166).
        let sl = s.log_ratio.expect("welch");
        assert!((sl.df - 2.0).abs() < 1e-9 && (sl.p - 0.003256025909620166).abs() < 1e-9);
        // Nothing is called tied, and the page says why the U test is silent.
        let md = crate::report::format::markdown::render(&r);
        assert!(
            !md.contains("(tied)") && !md.contains("(undecidable)"),
            "{md}"
        );
        // Markdown escapes the brackets (they render as brackets).
        let want = crate::report::format::markdown::esc(&format!(
            "orb_slam2_rgbd: {:.2}× lower ATE than lsd_slam [95 % CI {:.2}–{:.2}]",
            1.0 / l.ratio,
            1.0 / l.ci.hi,
            1.0 / l.ci.lo
        ));
        assert!(md.contains(&want), "{want} in {md}");
        assert!(
            md.contains("undecidable with 3 against 3 trials (needs ≥ 5 trials each)"),
            "{md}"
        );
        assert!(
            md.contains("lsd_slam above svo by completeness: tracked 99.7 % against 16.0 %"),
            "{md}"
        );
        let html = html(c, |s: &str| crate::report::format::html::esc(s));
        assert!(html.contains("<ul class=\"evidence\">") && html.contains("lower ATE"));
        // The table over the one sequence: Wilcoxon cannot decide over one
        // sequence and says so; the trials decide, as in the sequence table.
        let all = r
            .tables
            .iter()
            .find(|t| t.sequence.is_none())
            .expect("dataset table");
        let d = r.confidence_of(all).expect("confidence");
        assert_eq!(d.test, "mann-whitney");
        let ranks_all: Vec<_> = d.rows.iter().map(|x| (&x.algorithm, x.rank)).collect();
        let ranks_seq: Vec<_> = c.rows.iter().map(|x| (&x.algorithm, x.rank)).collect();
        assert_eq!(ranks_all, ranks_seq);
        let note = format!(
            "≥ {} sequences are needed",
            posetools::significance::wilcoxon_sequences_needed(ALPHA)
        );
        assert!(
            d.notes
                .iter()
                .any(|n| n.contains("Over 1 sequence") && n.contains(&note)),
            "{:?}",
            d.notes
        );
    }

    #[test]
    fn across_few_sequences_the_wilcoxon_test_is_undecidable_the_paired_t_decides() {
        // Two algorithms on 3 sequences, 3 trials each; q is ~2× worse on each.
        let mut runs = Vec::new();
        for (k, seq) in ["s1", "s2", "s3"].iter().enumerate() {
            for t in 0..3u32 {
                let base = 0.01 * (k + 1) as f64 + 0.0004 * t as f64;
                let wobble = [1.9, 2.1, 2.0][k];
                runs.push(run_tracked("p", seq, t, base, 4.0, 0.99));
                runs.push(run_tracked("q", seq, t, base * wobble, 3.0, 0.99));
            }
        }
        let r = Report::build("t", std::path::Path::new("."), None, runs);
        let all = r.tables.iter().find(|t| t.sequence.is_none()).expect("t");
        let c = r.confidence_of(all).expect("confidence");
        assert_eq!(
            (c.test.as_str(), c.small_n_test.as_str()),
            ("wilcoxon", "paired-t-log")
        );
        let p = pair(c, "p", "q");
        // 3 sequences: the signed-rank test cannot go below 2^(1−3) = 0.25.
        assert_eq!(p.n_a, 3);
        assert!(
            !p.rank_decidable && (p.p_floor - 0.25).abs() < 1e-15,
            "{p:?}"
        );
        assert!((p.p - 0.25).abs() < 1e-12, "{p:?}");
        assert_eq!(c.rank_test_needs, 6);
        assert!(p.different && p.decided_by == "paired-t-log", "{p:?}");
        assert!(p.log_ratio.expect("t").ratio < 1.0);
        assert_eq!((row(c, "p").rank, row(c, "q").rank), (Some(1), Some(2)));
        let md = markdown(c, |s| s.to_string());
        assert!(
            md.contains(
                "Wilcoxon signed-rank p = 0.25: undecidable with 3 sequences (needs ≥ 6 sequences)"
            ),
            "{md}"
        );
        assert!(md.contains("cannot go below p = 0.25"), "{md}");
        assert!(!md.contains("(tied)"), "{md}");
    }

    #[test]
    fn plans_say_what_their_trials_can_decide() {
        assert!(decidability(1, 3).is_none());
        // The demo: 2 algorithms × 3 trials (one pair, U floor 0.1, needs 4).
        let d = decidability(2, 3).expect("text");
        assert!(
            d.contains("U test cannot (best p = 0.1; ≥ 4 trials each"),
            "{d}"
        );
        let d = decidability(4, 1).expect("text");
        assert!(
            d.contains("no test can separate them") && d.contains("≥ 5"),
            "{d}"
        );
        let d = decidability(4, 5).expect("text");
        assert!(d.contains("can both decide"), "{d}");
    }

    #[test]
    fn five_trials_each_the_u_test_decides() {
        // Four algorithms tracking alike, 5 trials each, apart in ATE.
        let mut runs = Vec::new();
        for (k, algo) in ["a", "b", "c", "d"].iter().enumerate() {
            for t in 0..5 {
                let ate = 0.01 * (k + 1) as f64 + 0.0005 * t as f64;
                runs.push(run_m1(algo, t, ate, 0.98));
            }
        }
        let r = Report::build("t", std::path::Path::new("."), None, runs);
        let seq = r.tables.iter().find(|t| t.sequence.is_some()).expect("t");
        let c = r.confidence_of(seq).expect("confidence");
        for p in &c.pairs {
            // 2/C(10,5) = 2/252; ×6 (Holm) = 0.0476 < 0.05.
            assert!(p.rank_decidable, "{p:?}");
            assert!((p.p - 2.0 / 252.0).abs() < 1e-12, "{p:?}");
            assert!(p.p_holm < ALPHA && p.different, "{p:?}");
        }
        let ranks: Vec<_> = c.rows.iter().map(|x| x.rank).collect();
        assert_eq!(ranks, vec![Some(1), Some(2), Some(3), Some(4)]);
        let md = crate::report::format::markdown::render(&r);
        assert!(
            !md.contains("(undecidable)") && !md.contains("undecidable with"),
            "{md}"
        );
    }

    #[test]
    fn deterministic_algorithms_with_three_trials_are_undecidable_not_tied() {
        // Two deterministic algorithms (no spread): Welch's t is undefined, the
        // U test cannot reach 0.05 with 3 against 3 — undecidable, never tied.
        let mut runs = Vec::new();
        for t in 0..3 {
            runs.push(run_m1("p", t, 0.010, 0.99));
            runs.push(run_m1("q", t, 0.012, 0.99));
        }
        let r = Report::build("t", std::path::Path::new("."), None, runs.clone());
        let seq = r.tables.iter().find(|t| t.sequence.is_some()).expect("t");
        let c = r.confidence_of(seq).expect("confidence");
        let p = pair(c, "p", "q");
        assert_eq!(p.log_ratio_not, Some(NotApplicable::NoSpread));
        assert_eq!(p.decided_by, "undecidable");
        assert!(!p.different && !p.rank_decidable);
        assert!(row(c, "p").undecidable && row(c, "q").undecidable);
        assert!(!row(c, "p").tied && !row(c, "q").tied);
        assert_eq!(rank_text(row(c, "q")), "1 (undecidable)");
        // Two more trials each: the U test (ties → normal approximation) decides.
        for t in 3..5 {
            runs.push(run_m1("p", t, 0.010, 0.99));
            runs.push(run_m1("q", t, 0.012, 0.99));
        }
        let r = Report::build("t", std::path::Path::new("."), None, runs);
        let seq = r.tables.iter().find(|t| t.sequence.is_some()).expect("t");
        let c = r.confidence_of(seq).expect("confidence");
        let p = pair(c, "p", "q");
        assert_eq!(p.decided_by, "mann-whitney");
        assert!(p.different && p.rank_decidable, "{p:?}");
    }
}
