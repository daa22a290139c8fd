//! `report.tex`: one booktabs `table` per report table, ready to `\input` into a
//! thesis (needs `\usepackage{booktabs}`, and `graphicx` for the fit below; the
//! file is a fragment, not a document).
//!
//! The columns are a choice (`evalctl report --columns m1,m3,ate,…`; default
//! [`Column::TEX_DEFAULT`], what a portrait A4 page has room for). Every tabular
//! is set in `\evalctlfit`, which scales it down to `\linewidth` only when it is
//! wider (and leaves it as is without graphicx), so no table overflows the text
//! block whatever the columns and names (checked by compiling with pdflatex in
//! tests/report.rs).

use std::fmt::Write;

use super::text::{column_text, rank_text};
use crate::report::column::Column;
use crate::report::escape::latex as esc;
use crate::report::model::Report;
use crate::report::table::{Cell, Table};

/// Defines `\evalctlfit{…}` once per document (the fragment may be `\input`
/// more than once).
const PREAMBLE: &str = r"\makeatletter
\@ifundefined{evalctlfit}{%
  \newsavebox\evalctl@box
  \newcommand\evalctlfit[1]{%
    \sbox\evalctl@box{#1}%
    \ifdim\wd\evalctl@box>\linewidth
      \@ifundefined{resizebox}{\usebox\evalctl@box}{\resizebox{\linewidth}{!}{\usebox\evalctl@box}}%
    \else\usebox\evalctl@box\fi}%
}{}
\makeatother
";

/// Render every table with `columns` (besides rank, algorithm and, in
/// dataset-wide tables, the coverage).
pub fn render(r: &Report, columns: &[Column]) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "% evalctl report {} ({}); cells: median [min--max] over trials; ranked by M3.\n\
         % \\usepackage{{booktabs}} \\usepackage{{graphicx}}",
        esc(&r.name),
        r.generated_at
    );
    o.push_str(PREAMBLE);
    for t in &r.tables {
        let _ = writeln!(o, "\n\\begin{{table}}[htbp]\n\\centering\\scriptsize");
        let _ = writeln!(o, "\\caption{{{}}}", esc(&t.title()));
        let _ = writeln!(o, "\\label{{tab:{}}}", t.id());
        if t.sequence.is_some() || !t.cells.is_empty() {
            tabular(&mut o, t, &t.cells, columns);
        }
        if let Some(note) = t.comparison_note() {
            let _ = writeln!(o, "\n\\par\\smallskip{{\\raggedright {}\\par}}", esc(&note));
        }
        if !t.apart.is_empty() {
            let _ = writeln!(o, "\\par\\smallskip");
            tabular(&mut o, t, &t.apart, columns);
        }
        let _ = writeln!(o, "\\end{{table}}");
    }
    o
}

fn tabular(o: &mut String, t: &Table, cells: &[Cell], columns: &[Column]) {
    let wide = t.sequence.is_none();
    let spec: String = columns
        .iter()
        .map(|c| if *c == Column::States { 'l' } else { 'r' })
        .collect();
    let _ = writeln!(
        o,
        "\\evalctlfit{{\\begin{{tabular}}{{rl{}{spec}}}",
        if wide { "r" } else { "" }
    );
    let _ = writeln!(o, "\\toprule");
    let mut header = vec!["\\#".to_string(), "algorithm".into()];
    if wide {
        header.push("seq.".into());
    }
    header.extend(columns.iter().map(|c| esc(c.header())));
    let _ = writeln!(o, "{} \\\\\n\\midrule", header.join(" & "));
    for c in cells {
        let mut row = vec![esc(&rank_text(c)), esc(&c.algorithm)];
        if let Some(cov) = t.coverage_text(&c.algorithm) {
            row.push(cov);
        }
        row.extend(columns.iter().map(|&col| esc(&column_text(c, col))));
        let _ = writeln!(o, "{} \\\\", row.join(" & "));
    }
    let _ = writeln!(o, "\\bottomrule\n\\end{{tabular}}}}");
    // Without the states column, failures stay visible below the table.
    if !columns.contains(&Column::States) {
        let failed: Vec<String> = cells
            .iter()
            .filter(|c| c.states.keys().any(|s| s != "analysed"))
            .map(|c| format!("{}: {}", esc(&c.algorithm), esc(&c.states_text())))
            .collect();
        if !failed.is_empty() {
            let _ = writeln!(
                o,
                "\n\\par\\smallskip{{\\raggedright Runs not analysed --- {}.\\par}}",
                failed.join("; ")
            );
        }
    }
}
