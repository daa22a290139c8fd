//! The demo's summary, from the results store alone (run.json +
//! metrics.json of the runs the demo planned): per algorithm the median and
//! min–max over trials of M1–M6 and ATE, ranked by median M3 (ties: lower
//! ATE), as an aligned text table and as Markdown.

use std::collections::BTreeMap;
use std::path::PathBuf;

use crate::store::{self, Metrics, RunState};

/// Median, min and max of one metric over the analysed trials.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spread {
    pub n: usize,
    pub median: f64,
    pub min: f64,
    pub max: f64,
}

impl Spread {
    /// `None` for no finite value. The median of an even count is the mean of
    /// the two middle values (numpy's `median`).
    pub fn of(values: &[f64]) -> Option<Spread> {
        let mut v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
        if v.is_empty() {
            return None;
        }
        v.sort_by(f64::total_cmp);
        let n = v.len();
        let median = if n % 2 == 1 {
            v[n / 2]
        } else {
            0.5 * (v[n / 2 - 1] + v[n / 2])
        };
        Some(Spread {
            n,
            median,
            min: v[0],
            max: v[n - 1],
        })
    }
}

/// One algorithm's trials on the demo's sequence.
#[derive(Debug, Clone)]
pub struct Row {
    pub algorithm: String,
    pub rank: Option<usize>,
    pub runs: usize,
    pub analysed: usize,
    /// Run states with counts (`analysed`, `timed_out`, …).
    pub states: BTreeMap<String, usize>,
    /// By column key of [`COLUMNS`].
    pub metrics: BTreeMap<&'static str, Spread>,
}

/// A column of the summary: key, header, value, and whether it is a fraction shown in percent.
pub struct Column {
    pub key: &'static str,
    pub header: &'static str,
    pub value: fn(&Metrics) -> Option<f64>,
    pub percent: bool,
}

/// The summary's columns: the thesis metrics M1–M6 and the ATE rmse.
pub const COLUMNS: [Column; 9] = [
    Column {
        key: "m1",
        header: "M1 [%]",
        value: |m| m.m1,
        percent: true,
    },
    Column {
        key: "m2_u1",
        header: "M2(u1) [%]",
        value: |m| m.m2_u1,
        percent: true,
    },
    Column {
        key: "m2_u2",
        header: "M2(u2) [%]",
        value: |m| m.m2_u2,
        percent: true,
    },
    Column {
        key: "m3",
        header: "M3",
        value: |m| m.m3,
        percent: false,
    },
    Column {
        key: "m3_star",
        header: "M3*",
        value: |m| m.m3_star,
        percent: false,
    },
    Column {
        key: "m4",
        header: "M4 [m]",
        value: |m| m.m4,
        percent: false,
    },
    Column {
        key: "m5",
        header: "M5 [s]",
        value: |m| m.m5,
        percent: false,
    },
    Column {
        key: "m6",
        header: "M6 [s]",
        value: |m| m.m6.flatten(),
        percent: false,
    },
    Column {
        key: "ate_rmse",
        header: "ATE rmse [m]",
        value: |m| m.ate.map(|a| a.rmse),
        percent: false,
    },
];

fn show(c: &Column, v: f64) -> String {
    if c.percent {
        format!("{:.1}", 100.0 * v)
    } else if c.key.starts_with("m3") {
        format!("{v:.3}")
    } else if c.key == "m5" || c.key == "m6" {
        format!("{v:.2}")
    } else {
        format!("{v:.4}")
    }
}

/// Collect the runs in `run_dirs` (run.json + metrics.json) per algorithm of
/// `algorithms` and rank them by median M3 (higher first; ties: lower median ATE).
pub fn summarise(run_dirs: &[PathBuf], algorithms: &[String]) -> Vec<Row> {
    let mut rows: Vec<Row> = algorithms
        .iter()
        .map(|a| Row {
            algorithm: a.clone(),
            rank: None,
            runs: 0,
            analysed: 0,
            states: BTreeMap::new(),
            metrics: BTreeMap::new(),
        })
        .collect();
    let mut values: Vec<BTreeMap<&'static str, Vec<f64>>> = vec![BTreeMap::new(); rows.len()];
    for (dir, record) in run_dirs.iter().zip(store::scan::load_many(run_dirs)) {
        let Some(Ok(rec)) = &record else { continue };
        let Some(i) = rows.iter().position(|r| r.algorithm == rec.spec.algorithm) else {
            continue;
        };
        rows[i].runs += 1;
        *rows[i]
            .states
            .entry(rec.state.as_str().to_string())
            .or_default() += 1;
        if rec.state != RunState::Analysed {
            continue;
        }
        let Ok(m) = Metrics::load(dir) else {
            continue;
        };
        rows[i].analysed += 1;
        for c in &COLUMNS {
            if let Some(v) = (c.value)(&m) {
                values[i].entry(c.key).or_default().push(v);
            }
        }
    }
    for (row, vals) in rows.iter_mut().zip(values) {
        for (k, v) in vals {
            if let Some(s) = Spread::of(&v) {
                row.metrics.insert(k, s);
            }
        }
    }
    let key = |r: &Row| {
        (
            r.metrics.get("m3").map(|s| s.median),
            r.metrics.get("ate_rmse").map(|s| s.median),
        )
    };
    rows.sort_by(|a, b| {
        let ((ma, ea), (mb, eb)) = (key(a), key(b));
        match (ma, mb) {
            (Some(x), Some(y)) => y.total_cmp(&x).then(
                ea.unwrap_or(f64::INFINITY)
                    .total_cmp(&eb.unwrap_or(f64::INFINITY)),
            ),
            (Some(_), None) => std::cmp::Ordering::Less,
            (None, Some(_)) => std::cmp::Ordering::Greater,
            (None, None) => a.algorithm.cmp(&b.algorithm),
        }
    });
    let mut next = 1;
    for r in &mut rows {
        if r.metrics.contains_key("m3") {
            r.rank = Some(next);
            next += 1;
        }
    }
    rows
}

fn cells(rows: &[Row]) -> Vec<Vec<String>> {
    let mut out = Vec::new();
    let mut header = vec![
        "rank".to_string(),
        "algorithm".to_string(),
        "trials".to_string(),
    ];
    header.extend(COLUMNS.iter().map(|c| c.header.to_string()));
    out.push(header);
    for r in rows {
        let mut line = vec![
            r.rank.map_or("–".into(), |k| k.to_string()),
            r.algorithm.clone(),
            format!("{}/{}", r.analysed, r.runs),
        ];
        for c in &COLUMNS {
            line.push(match r.metrics.get(c.key) {
                Some(s) if s.n > 1 && s.min != s.max => {
                    format!(
                        "{} [{}–{}]",
                        show(c, s.median),
                        show(c, s.min),
                        show(c, s.max)
                    )
                }
                Some(s) => show(c, s.median),
                None if c.key == "m6" && r.analysed > 0 => "never".into(),
                None => "–".into(),
            });
        }
        out.push(line);
    }
    out
}

/// The summary as a Markdown table.
/// `summary.md`: the table, and what the trials let the report's tests decide.
pub fn summary_markdown(
    dataset: &str,
    sequence: &str,
    algorithms: usize,
    trials: usize,
    rows: &[Row],
) -> String {
    let mut md = format!(
        "# evalctl demo: {} / {}\n\nMedian [min–max] over trials, ranked by \
         median M3 (u1 = 1 cm, u2 = 10 cm).\n\n{}",
        crate::report::escape::markdown(dataset),
        crate::report::escape::markdown(sequence),
        markdown_table(rows)
    );
    if let Some(d) = crate::report::confidence::decidability(algorithms, trials) {
        md.push_str(&format!(
            "\n{d} The report's \"Ranking with confidence\" says which test decided.\n"
        ));
    }
    md
}

pub fn markdown_table(rows: &[Row]) -> String {
    let c = cells(rows);
    let mut out = String::new();
    use crate::report::escape::markdown as esc;
    for (n, line) in c.iter().enumerate() {
        // Column 1 is the algorithm's name; the others are evalctl's own text.
        let line: Vec<String> = line
            .iter()
            .enumerate()
            .map(|(i, s)| if i == 1 { esc(s) } else { s.clone() })
            .collect();
        out.push_str(&format!("| {} |\n", line.join(" | ")));
        if n == 0 {
            out.push_str(&format!("|{}\n", "---|".repeat(line.len())));
        }
    }
    for r in rows {
        let states: Vec<String> = r.states.iter().map(|(s, n)| format!("{s} ×{n}")).collect();
        out.push_str(&format!(
            "\n{}: {}",
            esc(&r.algorithm),
            esc(&states.join(", "))
        ));
    }
    out.push('\n');
    out
}

/// The summary as an aligned text table (what `evalctl demo` prints).
pub fn summary_table(rows: &[Row]) -> String {
    let rows = cells(rows);
    let widths: Vec<usize> = (0..rows[0].len())
        .map(|i| rows.iter().map(|r| r[i].chars().count()).max().unwrap_or(0))
        .collect();
    let mut out = String::new();
    for (n, r) in rows.iter().enumerate() {
        let line: Vec<String> = r
            .iter()
            .zip(&widths)
            .map(|(s, w)| format!("{s:<w$}", w = *w))
            .collect();
        out.push_str(line.join("  ").trim_end());
        out.push('\n');
        if n == 0 {
            out.push_str(&"-".repeat(widths.iter().sum::<usize>() + 2 * (widths.len() - 1)));
            out.push('\n');
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spread_of_odd_even_and_non_finite() {
        let s = Spread::of(&[3.0, 1.0, 2.0]).expect("some");
        assert_eq!((s.n, s.median, s.min, s.max), (3, 2.0, 1.0, 3.0));
        let s = Spread::of(&[4.0, f64::NAN, 1.0, 2.0, 3.0]).expect("some");
        assert_eq!((s.n, s.median), (4, 2.5));
        assert!(Spread::of(&[f64::NAN]).is_none());
    }
}

#[cfg(test)]
mod hostile_names {
    use super::*;

    /// An algorithm's name is text in summary.md: no HTML, no extra cell.
    #[test]
    fn the_summary_escapes_algorithm_names() {
        let names = ["<img src=x onerror=alert(1)>", "a|b", "x\ny"];
        let rows: Vec<Row> = names
            .iter()
            .map(|n| Row {
                algorithm: n.to_string(),
                rank: Some(1),
                runs: 1,
                analysed: 1,
                states: BTreeMap::from([("analysed".to_string(), 1)]),
                metrics: BTreeMap::new(),
            })
            .collect();
        let md = markdown_table(&rows);
        assert!(!md.contains("<img") && !md.contains("a|b"), "{md}");
        assert!(md.contains("&lt;img src=x onerror=alert(1)&gt;") && md.contains("a\\|b"));
        assert!(md.contains("x y") && !md.contains("x\ny"), "{md}");
        let cells: Vec<usize> = md
            .lines()
            .filter(|l| l.starts_with('|'))
            .map(|l| l.replace("\\|", "").matches('|').count())
            .collect();
        assert!(cells.windows(2).all(|w| w[0] == w[1]), "{md}");
    }
}
