//! Computing the ranking with confidence of one table: the intervals, the
//! pairwise tests with Holm's correction, the completeness groups and the
//! shared ranks (the method is in [`super`]).

use std::collections::BTreeMap;

use posetools::significance::{
    bootstrap_median_ci, holm, mann_whitney_min_p, mann_whitney_trials_needed, mann_whitney_u,
    paired_log_ratio, welch_log_ratio, wilcoxon, wilcoxon_min_p, wilcoxon_sequences_needed,
    Interval, LogRatio, NotApplicable, BOOTSTRAP_RESAMPLES, BOOTSTRAP_SEED,
};
use serde::{Deserialize, Serialize};

use crate::report::collect::RunRow;
use crate::report::metric::{MetricId, Summary};
use crate::report::table::Table;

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
    Summary::of(v).map(|s| s.median)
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

/// The confidence sections of every table of a report, from its runs.
pub fn compute(tables: &[Table], runs: &[RunRow]) -> Vec<TableConfidence> {
    tables.iter().map(|t| for_table(t, runs)).collect()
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
