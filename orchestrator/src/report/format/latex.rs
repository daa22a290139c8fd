//! `report.tex`: one booktabs `table` per report table, ready to `\input` into a
//! thesis (needs `\usepackage{booktabs}`; the file is a fragment, not a document).

use std::fmt::Write;

use super::{cell_text, rank_text};
use crate::report::{MetricId, Report};

/// Escape LaTeX's special characters.
pub fn esc(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '\\' => o.push_str("\\textbackslash{}"),
            '&' | '%' | '$' | '#' | '_' | '{' | '}' => {
                o.push('\\');
                o.push(c);
            }
            '~' => o.push_str("\\textasciitilde{}"),
            '^' => o.push_str("\\textasciicircum{}"),
            '–' => o.push_str("--"),
            '—' => o.push_str("---"),
            '×' => o.push_str("$\\times$"),
            _ => o.push(c),
        }
    }
    o
}

/// Render every table.
pub fn render(r: &Report) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "% evalctl report {} ({}); cells: median [min--max] over trials; ranked by M3.\n% \\usepackage{{booktabs}}",
        esc(&r.name),
        r.generated_at
    );
    for t in &r.tables {
        let cols = 3 + MetricId::ALL.len() + 1;
        let _ = writeln!(o, "\n\\begin{{table}}[htbp]\n\\centering\\scriptsize");
        let _ = writeln!(o, "\\caption{{{}}}", esc(&t.title()));
        let _ = writeln!(o, "\\label{{tab:{}}}", t.id());
        let _ = writeln!(o, "\\begin{{tabular}}{{rl{}}}", "r".repeat(cols - 2));
        let _ = writeln!(o, "\\toprule");
        let mut header = vec!["\\#".to_string(), "algorithm".into(), "runs".into()];
        header.extend(MetricId::ALL.iter().map(|m| esc(m.header())));
        header.push("states".into());
        let _ = writeln!(o, "{} \\\\\n\\midrule", header.join(" & "));
        for c in &t.cells {
            let mut row = vec![
                esc(&rank_text(c)),
                esc(&c.algorithm),
                format!("{}/{}", c.analysed, c.runs),
            ];
            row.extend(MetricId::ALL.iter().map(|&m| esc(&cell_text(c, m))));
            row.push(esc(&c.states_text()));
            let _ = writeln!(o, "{} \\\\", row.join(" & "));
        }
        let _ = writeln!(o, "\\bottomrule\n\\end{{tabular}}\n\\end{{table}}");
    }
    o
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escapes_specials() {
        assert_eq!(esc("fr1_xyz 50% & #1"), "fr1\\_xyz 50\\% \\& \\#1");
        assert_eq!(esc("1–2"), "1--2");
    }
}
