//! The nightly's comparison of tonight with the previous night, as the report
//! shows it: the data ([`Comparison`], per cell a [`CellChange`] with its trend)
//! and its Markdown and HTML renderers. Computed by `crate::nightly::compare`.

use std::collections::BTreeMap;
use std::fmt::Write as _;

use serde::{Deserialize, Serialize};

/// Regression thresholds (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Thresholds {
    /// Largest tolerated drop of the median M3 (points on the 0–5 scale).
    pub m3_drop: f64,
    /// Largest tolerated relative increase of the median ATE rmse (0.25 = +25 %).
    pub ate_increase: f64,
    /// An ATE increase below this many metres is never a regression.
    pub ate_min_increase: f64,
    /// Largest tolerated drop of the median M1 (fraction: 0.05 = 5 points of %).
    pub m1_drop: f64,
}

impl Default for Thresholds {
    fn default() -> Self {
        Thresholds {
            m3_drop: 0.25,
            ate_increase: 0.25,
            ate_min_increase: 0.001,
            m1_drop: 0.05,
        }
    }
}

/// The medians of one cell on one night.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CellSnapshot {
    pub dataset: String,
    pub sequence: String,
    pub algorithm: String,
    pub runs: usize,
    pub analysed: usize,
    pub states: BTreeMap<String, usize>,
    pub m3: Option<f64>,
    pub ate_rmse: Option<f64>,
    pub m1: Option<f64>,
}

impl CellSnapshot {
    pub(crate) fn key(&self) -> (String, String, String) {
        (
            self.dataset.clone(),
            self.sequence.clone(),
            self.algorithm.clone(),
        )
    }
}

/// A point of a cell's trend.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrendPoint {
    pub night: String,
    pub m3: Option<f64>,
    pub ate_rmse: Option<f64>,
    pub m1: Option<f64>,
}

/// One cell compared with the previous night.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CellChange {
    pub dataset: String,
    pub sequence: String,
    pub algorithm: String,
    pub now: CellSnapshot,
    /// None: the cell is new tonight.
    pub previous: Option<CellSnapshot>,
    /// now − previous (None when either is missing).
    pub delta_m3: Option<f64>,
    pub delta_ate_rmse: Option<f64>,
    pub delta_m1: Option<f64>,
    /// Why the cell regressed ("m3", "ate_rmse", "m1", "failed"); empty: no regression.
    pub regressions: Vec<String>,
    /// Oldest first, tonight last.
    pub trend: Vec<TrendPoint>,
}

/// Tonight against the previous night (the report's nightly section).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Comparison {
    pub night: String,
    pub previous_night: Option<String>,
    pub thresholds: Thresholds,
    pub cells: Vec<CellChange>,
    /// Cells of the previous night that are gone tonight.
    pub missing: Vec<String>,
    pub regressions: usize,
    pub step_errors: Vec<String>,
    /// What each matrix entry's trials let the report's tests decide.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub notes: Vec<String>,
}

fn opt(v: Option<f64>, digits: usize) -> String {
    v.map_or("—".into(), |x| format!("{x:.digits$}"))
}

fn signed(v: Option<f64>, digits: usize) -> String {
    v.map_or("—".into(), |x| format!("{x:+.digits$}"))
}

/// The M3 trend as text: "4.10 → 4.05 → 3.20".
pub fn trend_text(t: &[TrendPoint]) -> String {
    t.iter()
        .map(|p| opt(p.m3, 2))
        .collect::<Vec<_>>()
        .join(" → ")
}

/// The nightly section of `report.md`.
pub fn render_markdown(c: &Comparison) -> String {
    use super::escape::markdown as esc;
    let mut o = String::new();
    let _ = writeln!(
        o,
        "## Nightly {} (previous: {})\n",
        c.night,
        c.previous_night.as_deref().unwrap_or("none")
    );
    let _ = writeln!(
        o,
        "**{} regression(s)**. Thresholds: M3 drop > {}, ATE rmse increase > {} % and > {} m, M1 drop > {} %.\n",
        c.regressions,
        c.thresholds.m3_drop,
        100.0 * c.thresholds.ate_increase,
        c.thresholds.ate_min_increase,
        100.0 * c.thresholds.m1_drop
    );
    for e in &c.step_errors {
        let _ = writeln!(o, "- step problem: {}", esc(e));
    }
    for n in &c.notes {
        let _ = writeln!(o, "- {n}");
    }
    if !c.missing.is_empty() {
        let _ = writeln!(
            o,
            "- cells gone since last night: {}",
            esc(&c.missing.join(", "))
        );
    }
    let _ = writeln!(
        o,
        "| cell | M3 | ΔM3 | ATE rmse [m] | ΔATE | M1 [%] | ΔM1 | regression | M3 trend |"
    );
    let _ = writeln!(o, "|---|---|---|---|---|---|---|---|---|");
    for x in &c.cells {
        let _ = writeln!(
            o,
            "| {}/{}/{} | {} | {} | {} | {} | {} | {} | {} | {} |",
            esc(&x.dataset),
            esc(&x.sequence),
            esc(&x.algorithm),
            opt(x.now.m3, 3),
            signed(x.delta_m3, 3),
            opt(x.now.ate_rmse, 4),
            signed(x.delta_ate_rmse, 4),
            opt(x.now.m1.map(|v| 100.0 * v), 1),
            signed(x.delta_m1.map(|v| 100.0 * v), 1),
            if x.regressions.is_empty() {
                "".to_string()
            } else {
                format!("**REGRESSION: {}**", x.regressions.join(", "))
            },
            trend_text(&x.trend)
        );
    }
    o.push('\n');
    o
}

/// A small inline SVG polyline of the M3 trend (0–5), no external resource.
fn sparkline(t: &[TrendPoint]) -> String {
    let pts: Vec<(usize, f64)> = t
        .iter()
        .enumerate()
        .filter_map(|(i, p)| p.m3.map(|m3| (i, m3)))
        .collect();
    let w = 100.0;
    let h = 20.0;
    let n = t.len().max(2) - 1;
    let coords: Vec<String> = pts
        .iter()
        .map(|(i, v)| {
            format!(
                "{:.1},{:.1}",
                w * *i as f64 / n as f64,
                h - h * (v.clamp(0.0, 5.0) / 5.0)
            )
        })
        .collect();
    format!(
        "<svg class=\"trend\" width=\"{w}\" height=\"{h}\" viewBox=\"-2 -2 {} {}\"><polyline fill=\"none\" stroke=\"#1f77b4\" stroke-width=\"1.5\" points=\"{}\"/></svg>",
        w + 4.0,
        h + 4.0,
        coords.join(" ")
    )
}

/// The nightly section of `report.html`.
pub fn render_html(c: &Comparison) -> String {
    use super::escape::html as esc;
    let mut o = String::new();
    let _ = writeln!(
        o,
        "<h2 id=\"nightly\">Nightly {} (previous: {})</h2>\n<p class=\"{}\" data-regressions=\"{}\"><b>{} regression(s)</b>. \
         Thresholds: M3 drop &gt; {}, ATE rmse increase &gt; {} % and &gt; {} m, M1 drop &gt; {} %.</p>",
        esc(&c.night),
        esc(c.previous_night.as_deref().unwrap_or("none")),
        if c.regressions > 0 { "regressions" } else { "ok" },
        c.regressions,
        c.regressions,
        c.thresholds.m3_drop,
        100.0 * c.thresholds.ate_increase,
        c.thresholds.ate_min_increase,
        100.0 * c.thresholds.m1_drop
    );
    for e in &c.step_errors {
        let _ = writeln!(o, "<p class=\"note\">step problem: {}</p>", esc(e));
    }
    for n in &c.notes {
        let _ = writeln!(o, "<p class=\"note decidability\">{}</p>", esc(n));
    }
    if !c.missing.is_empty() {
        let _ = writeln!(
            o,
            "<p class=\"note\">cells gone since last night: {}</p>",
            esc(&c.missing.join(", "))
        );
    }
    o.push_str(
        "<table class=\"sortable nightly\"><thead><tr><th class=\"name\">dataset</th><th class=\"name\">sequence</th>\
         <th class=\"name\">algorithm</th><th>M3</th><th>ΔM3</th><th>ATE rmse [m]</th><th>ΔATE</th><th>M1 [%]</th>\
         <th>ΔM1</th><th class=\"name\">regression</th><th class=\"name\">M3 trend</th></tr></thead><tbody>\n",
    );
    let v = |x: Option<f64>| x.map(|x| format!(" data-v=\"{x}\"")).unwrap_or_default();
    for x in &c.cells {
        let _ = writeln!(
            o,
            "<tr class=\"{cls}\" data-dataset=\"{}\" data-sequence=\"{}\" data-algorithm=\"{}\" data-regressions=\"{}\">\
             <td class=\"name\">{}</td><td class=\"name\">{}</td><td class=\"name\">{}</td>\
             <td{}>{}</td><td{}>{}</td><td{}>{}</td><td{}>{}</td><td{}>{}</td><td{}>{}</td>\
             <td class=\"name\">{}</td><td class=\"name\" title=\"{}\">{} {}</td></tr>",
            esc(&x.dataset),
            esc(&x.sequence),
            esc(&x.algorithm),
            esc(&x.regressions.join(",")),
            esc(&x.dataset),
            esc(&x.sequence),
            esc(&x.algorithm),
            v(x.now.m3),
            opt(x.now.m3, 3),
            v(x.delta_m3),
            signed(x.delta_m3, 3),
            v(x.now.ate_rmse),
            opt(x.now.ate_rmse, 4),
            v(x.delta_ate_rmse),
            signed(x.delta_ate_rmse, 4),
            v(x.now.m1),
            opt(x.now.m1.map(|v| 100.0 * v), 1),
            v(x.delta_m1),
            signed(x.delta_m1.map(|v| 100.0 * v), 1),
            if x.regressions.is_empty() {
                String::new()
            } else {
                format!("REGRESSION: {}", esc(&x.regressions.join(", ")))
            },
            esc(&x.trend.iter().map(|p| p.night.as_str()).collect::<Vec<_>>().join(" → ")),
            sparkline(&x.trend),
            esc(&trend_text(&x.trend)),
            cls = if x.regressions.is_empty() { "" } else { "regression" },
        );
    }
    o.push_str("</tbody></table>\n");
    o
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Names in the nightly section are text: no HTML, no extra cell.
    #[test]
    fn the_nightly_markdown_escapes_names() {
        let h = "<img src=x onerror=alert(1)>|x";
        let snap = CellSnapshot {
            dataset: h.into(),
            sequence: h.into(),
            algorithm: h.into(),
            runs: 1,
            analysed: 1,
            states: BTreeMap::new(),
            m3: Some(3.0),
            ate_rmse: Some(0.1),
            m1: Some(0.5),
        };
        let c = Comparison {
            night: "n2".into(),
            previous_night: Some("n1".into()),
            thresholds: Thresholds::default(),
            cells: vec![CellChange {
                dataset: h.into(),
                sequence: h.into(),
                algorithm: h.into(),
                now: snap,
                previous: None,
                delta_m3: None,
                delta_ate_rmse: None,
                delta_m1: None,
                regressions: vec![],
                trend: vec![],
            }],
            missing: vec![h.into()],
            regressions: 0,
            step_errors: vec![format!("run {h} failed")],
            notes: vec![],
        };
        let md = render_markdown(&c);
        assert!(!md.contains("<img"), "{md}");
        assert!(
            md.contains("&lt;img src=x onerror=alert(1)&gt;\\|x"),
            "{md}"
        );
        let row = md.lines().find(|l| l.contains("| 3.000 |")).expect("row");
        assert_eq!(row.replace("\\|", "").matches('|').count(), 10, "{row}");
    }
}
