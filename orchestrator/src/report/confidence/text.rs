//! The confidence section for people: the caption, the table of ranks and
//! intervals, and the sentences saying what each rank rests on, as Markdown
//! and HTML. The text is plain until the caller's `esc` makes it safe for the
//! document it goes into.

use std::fmt::Write as _;

use posetools::significance::{Interval, BOOTSTRAP_RESAMPLES};

use super::ranking::{fmt_p, PairTest, RowConfidence, TableConfidence, ALPHA, TRACKED_TOLERANCE};
use crate::report::metric::MetricId;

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
