//! The ranking with confidence checked on seeded trials, through the
//! sections people read.

use super::*;
use crate::report::collect::RunRow;
use crate::report::model::Report;
use posetools::significance::NotApplicable;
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
    let want = crate::report::escape::markdown(&format!(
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
    let html = html(c, |s: &str| crate::report::escape::html(s));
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
