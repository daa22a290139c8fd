//! Tables of the registration study (cases B-I / B-II) and the appendix's findings.
//!
//! - **Case B-I** (noise-free, σ = 0) and **case B-II** (σ = 0.5 dm per axis):
//!   one row per method, one column per outlier fraction; the mean point error
//!   (metres) and the mean residual `‖T̂·T − I‖_F`, in Markdown and CSV.
//! - `cells.csv`: every cell of the grid with all summaries.
//! - [`findings`]: the three statements of the appendix, each checked on the
//!   computed table (used by `bench registration`'s summary and by its test).

use std::fmt::Write as _;

use posetools::register::presets::Preset;

use super::{Cell, StudyResult};

/// The noise level of case B-II (metres per axis).
pub const CASE_B2_NOISE: f64 = 0.05;

/// Which summary a table shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    PointErrorMean,
    PointErrorMedian,
    ResidualMean,
    ResidualMedian,
    FailureRate,
}

impl Quantity {
    pub fn label(self) -> &'static str {
        match self {
            Quantity::PointErrorMean => "mean point error (m)",
            Quantity::PointErrorMedian => "median point error (m)",
            Quantity::ResidualMean => "mean residual ‖T̂·T − I‖_F",
            Quantity::ResidualMedian => "median residual ‖T̂·T − I‖_F",
            Quantity::FailureRate => "failure rate (point error > 0.25 m)",
        }
    }

    /// The value of a cell (`None`: undefined, e.g. every trial failed).
    pub fn of(self, c: &Cell) -> Option<f64> {
        match self {
            Quantity::PointErrorMean => c.point_error.mean,
            Quantity::PointErrorMedian => Some(c.point_error.median),
            Quantity::ResidualMean => c.residual.mean,
            Quantity::ResidualMedian => Some(c.residual.median),
            Quantity::FailureRate => Some(c.failure_rate),
        }
    }
}

fn fmt_value(v: Option<f64>) -> String {
    match v {
        None => "–".into(),
        Some(x) if !x.is_finite() => "∞".into(),
        Some(0.0) => "0".into(),
        Some(x) if x.abs() < 1e-3 || x.abs() >= 1e4 => format!("{x:.2e}"),
        Some(x) => format!("{x:.4}"),
    }
}

fn csv_value(v: Option<f64>) -> String {
    match v {
        None => String::new(),
        Some(x) => format!("{x}"),
    }
}

/// A methods × outlier-fractions table at one noise level: `(markdown, csv)`.
pub fn case_table(r: &StudyResult, noise_std: f64, q: Quantity, title: &str) -> (String, String) {
    let pcts = &r.config.outlier_percents;
    let mut md = String::new();
    let _ = writeln!(
        md,
        "### {title}: {} at σ = {} dm per axis\n",
        q.label(),
        noise_std * 10.0
    );
    let _ = write!(md, "| method |");
    for p in pcts {
        let _ = write!(md, " {p}% |");
    }
    let _ = write!(md, "\n|---|");
    for _ in pcts {
        let _ = write!(md, "---:|");
    }
    md.push('\n');
    let mut csv = String::from("method,preset");
    for p in pcts {
        let _ = write!(csv, ",outliers_{p}pct");
    }
    csv.push('\n');
    for preset in &r.config.presets {
        let _ = write!(md, "| {} |", preset.thesis_name());
        let _ = write!(csv, "\"{}\",{}", preset.thesis_name(), preset.cli_name());
        for &p in pcts {
            let v = r.cell(*preset, noise_std, p).and_then(|c| q.of(c));
            let _ = write!(md, " {} |", fmt_value(v));
            let _ = write!(csv, ",{}", csv_value(v));
        }
        md.push('\n');
        csv.push('\n');
    }
    (md, csv)
}

/// Every cell with every summary, one CSV row per cell.
pub fn cells_csv(r: &StudyResult) -> String {
    let mut out = String::from(
        "preset,method,noise_std_m,outlier_percent,trials,errors,failure_rate,\
         point_error_mean,point_error_median,point_error_p90,\
         residual_mean,residual_median,residual_p90\n",
    );
    for c in &r.cells {
        let _ = writeln!(
            out,
            "{},\"{}\",{},{},{},{},{},{},{},{},{},{},{}",
            c.preset,
            c.method,
            c.noise_std,
            c.outlier_percent,
            c.trials,
            c.errors,
            c.failure_rate,
            csv_value(c.point_error.mean),
            c.point_error.median,
            c.point_error.p90,
            csv_value(c.residual.mean),
            c.residual.median,
            c.residual.p90,
        );
    }
    out
}

/// One of the appendix's statements, checked on the computed table.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Finding {
    pub statement: String,
    pub holds: bool,
    /// The numbers the verdict rests on.
    pub evidence: String,
}

fn value(r: &StudyResult, p: Preset, s: f64, f: f64, q: Quantity) -> Option<f64> {
    r.cell(p, s, f).and_then(|c| q.of(c))
}

/// Check the appendix's three findings (see the module docs of [`super`]):
///
/// 1. *LS breaks with a few % of outliers*: without noise, at 4 % outliers LS's
///    median point error exceeds 5 cm and 100× that of LS** (which
///    is exact there), i.e. a handful of outliers already move LS by
///    centimetres to decimetres while a robust method is unaffected.
/// 2. *gRANSAC²\*(25 %) and gRANSAC\*(25 %) have the lowest errors at 50 %
///    outliers with σ = 0.5 dm*: they are the two smallest mean point errors of
///    the ten methods in that cell.
/// 3. *The adaptive 25 % methods fail above ~75 % outliers*: at σ = 0.5 dm the
///    median point error of each of them jumps between 65 % and 80 % outliers
///    (at 80 % it is ≥ 5× its 65 % value and above 10 cm), and at 95 % at
///    least 90 % of their trials fail. The mechanism: the threshold is the 25th
///    percentile of the LS residuals, which lies among the inliers' residuals
///    only while at least ~25 % of the points are inliers.
/// 4. (In [`gnc_goal`], not checked here.) Not the thesis's but our goal for GNC-TLS (`gnc-tls`): at
///    σ = 0.5 dm it fails in ≤ 2 % of the trials at 80 % outliers and ≤ 25 % at
///    95 %, and below 50 % outliers its mean point error is nowhere above
///    gRANSAC²\*(25%)'s. Checked only when `gnc-tls` is in the study.
///
/// A finding whose cells are not in the grid is reported as not holding.
pub fn findings(r: &StudyResult) -> Vec<Finding> {
    let mut out = Vec::new();
    let s2 = CASE_B2_NOISE;

    // 1.
    let ls4 = value(r, Preset::Ls, 0.0, 4.0, Quantity::PointErrorMedian);
    let robust4 = value(r, Preset::Ls2Star, 0.0, 4.0, Quantity::PointErrorMedian);
    let ls0 = value(r, Preset::Ls, 0.0, 0.0, Quantity::PointErrorMedian);
    let holds = matches!((ls4, robust4), (Some(a), Some(b)) if a > 0.05 && a > 100.0 * b);
    out.push(Finding {
        statement: "LS breaks with a few % of outliers".into(),
        holds,
        evidence: format!(
            "σ = 0: median point error of LS {} m at 0 %, {} m at 4 % (LS** {} m at 4 %)",
            fmt_value(ls0),
            fmt_value(ls4),
            fmt_value(robust4)
        ),
    });

    // 2.
    let mut ranked: Vec<(Preset, f64)> = r
        .config
        .presets
        .iter()
        .filter(|p| p.in_thesis())
        .filter_map(|&p| value(r, p, s2, 50.0, Quantity::PointErrorMean).map(|v| (p, v)))
        .collect();
    ranked.sort_by(|a, b| a.1.total_cmp(&b.1));
    let best_two: Vec<Preset> = ranked.iter().take(2).map(|x| x.0).collect();
    let holds = best_two.len() == 2
        && best_two.contains(&Preset::GRansac2Star25pct)
        && best_two.contains(&Preset::GRansacStar25pct);
    out.push(Finding {
        statement:
            "gRANSAC²*(25%) and gRANSAC*(25%) have the lowest errors at 50 % outliers, σ = 0.5 dm"
                .into(),
        holds,
        evidence: format!(
            "mean point error, ascending: {}",
            ranked
                .iter()
                .map(|(p, v)| format!("{} {}", p.thesis_name(), fmt_value(Some(*v))))
                .collect::<Vec<_>>()
                .join(", ")
        ),
    });

    // 3.
    let adaptive: Vec<Preset> = r
        .config
        .presets
        .iter()
        .copied()
        .filter(|p| p.is_adaptive())
        .collect();
    let mut holds = !adaptive.is_empty();
    let mut ev = Vec::new();
    for p in &adaptive {
        let med = |f| value(r, *p, s2, f, Quantity::PointErrorMedian);
        let fail95 = value(r, *p, s2, 95.0, Quantity::FailureRate);
        let ok = matches!((med(65.0), med(80.0), fail95),
            (Some(a), Some(b), Some(c)) if b >= 5.0 * a && b > 0.10 && c >= 0.9);
        holds &= ok;
        ev.push(format!(
            "{}: {} / {} m, {} failed at 95 %",
            p.thesis_name(),
            fmt_value(med(65.0)),
            fmt_value(med(80.0)),
            fmt_value(fail95)
        ));
    }
    let fixed80 = value(r, Preset::GRansac5cm, s2, 80.0, Quantity::PointErrorMedian);
    out.push(Finding {
        statement: "adaptive 25 % methods fail above ~75 % outliers".into(),
        holds,
        evidence: format!(
            "σ = 0.5 dm, median point error at 65 % / 80 %: {} (for contrast, the fixed-threshold \
             gRANSAC(5cm) at 80 %: {} m)",
            ev.join("; "),
            fmt_value(fixed80)
        ),
    });

    out
}

/// Our goal for GNC-TLS (finding 4 of the list above; not one of the
/// thesis's findings, so `--check` does not test it). `None` without `gnc-tls`.
pub fn gnc_goal(r: &StudyResult) -> Option<Finding> {
    let s2 = CASE_B2_NOISE;
    if !r.config.presets.contains(&Preset::GncTls) {
        return None;
    }
    {
        let fail = |f| value(r, Preset::GncTls, s2, f, Quantity::FailureRate);
        let below: Vec<f64> = r
            .config
            .outlier_percents
            .iter()
            .copied()
            .filter(|&f| f < 50.0)
            .collect();
        let mut worse = Vec::new();
        let mut compared = 0;
        for &f in &below {
            let g = value(r, Preset::GncTls, s2, f, Quantity::PointErrorMean);
            let b = value(
                r,
                Preset::GRansac2Star25pct,
                s2,
                f,
                Quantity::PointErrorMean,
            );
            if let (Some(g), Some(b)) = (g, b) {
                compared += 1;
                if g > b {
                    worse.push(format!(
                        "{f} %: {} vs {}",
                        fmt_value(Some(g)),
                        fmt_value(Some(b))
                    ));
                }
            }
        }
        let holds = matches!((fail(80.0), fail(95.0)), (Some(a), Some(b)) if a <= 0.02 && b <= 0.25)
            && compared > 0
            && worse.is_empty();
        Some(Finding {
            statement: "GNC-TLS (not in the thesis) fails ≤ 2 % at 80 % and ≤ 25 % at 95 % \
                        outliers, σ = 0.5 dm, with no larger error than gRANSAC²*(25%) below 50 %"
                .into(),
            holds,
            evidence: format!(
                "failure rate {} at 80 %, {} at 95 %; mean point error above gRANSAC²*(25%)'s \
                 below 50 %: {} (of {compared} compared cells)",
                fmt_value(fail(80.0)),
                fmt_value(fail(95.0)),
                if worse.is_empty() {
                    "none".to_string()
                } else {
                    worse.join(", ")
                }
            ),
        })
    }
}

/// The study's summary in Markdown: configuration, findings, case tables.
pub fn summary_markdown(r: &StudyResult) -> String {
    let c = &r.config;
    let mut md = String::new();
    let _ = writeln!(md, "# Registration study (thesis appendix A)\n");
    let _ = writeln!(
        md,
        "{} tracks × {} transforms = {} trials per cell, seed {}, {} points per track, \
         noise σ ∈ {:?} m per axis, outliers ∈ {:?} %.{}\n",
        c.tracks,
        c.transforms,
        c.tracks * c.transforms,
        c.seed,
        super::TRACK_POINTS,
        c.noise_stds,
        c.outlier_percents,
        if r.interrupted {
            " **Interrupted: cells cover fewer trials.**"
        } else {
            ""
        }
    );
    let _ = writeln!(md, "## Findings\n");
    for f in findings(r) {
        let _ = writeln!(
            md,
            "- [{}] {} — {}",
            if f.holds { "x" } else { " " },
            f.statement,
            f.evidence
        );
    }
    if let Some(g) = gnc_goal(r) {
        let _ = writeln!(md, "\n## Beyond the thesis\n");
        let _ = writeln!(
            md,
            "- [{}] {} — {}",
            if g.holds { "x" } else { " " },
            g.statement,
            g.evidence
        );
    }
    md.push('\n');
    for (title, noise) in [("Case B-I", 0.0), ("Case B-II", CASE_B2_NOISE)] {
        if !c.noise_stds.iter().any(|s| (s - noise).abs() < 1e-12) {
            continue;
        }
        for q in [
            Quantity::PointErrorMean,
            Quantity::ResidualMean,
            Quantity::FailureRate,
        ] {
            md.push_str(&case_table(r, noise, q, title).0);
            md.push('\n');
        }
    }
    md
}
