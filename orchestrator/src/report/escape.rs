//! Text made safe for where it goes: HTML, Markdown, LaTeX, file names.
//!
//! Names, messages and paths in a results tree come from runners and users:
//! every document writer and every page shows them through one of these, so
//! that text is always shown as text and never becomes markup. This module
//! imports nothing from the report: the content (pages, sections) and the
//! document writers both use it, and it calls back into neither.

/// Text as HTML that shows it literally, in element content and in quoted
/// attribute values alike.
pub fn html(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            '\'' => o.push_str("&#39;"),
            _ => o.push(c),
        }
    }
    o
}

/// Text (a name, a path, a message) as Markdown that shows it literally, also
/// in a table cell: HTML's specials become entities (`<img …>` and
/// `</script>` show as text in a viewer that renders HTML), the characters of
/// Markdown's inline syntax and the cell separator `|` are backslash-escaped
/// (so a name cannot open a link, emphasis, strike-through or a code span,
/// nor split a cell), and line breaks become spaces (a table row is one
/// line). `_` stays: GFM does not emphasise inside a word, and names like
/// `fr1_xyz` stay readable in the file.
pub fn markdown(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '\\' | '|' | '`' | '*' | '[' | ']' | '~' => {
                o.push('\\');
                o.push(c);
            }
            '\r' | '\n' => o.push(' '),
            _ => o.push(c),
        }
    }
    o
}

/// Text (a name, a message) as LaTeX that typesets it literally: the ten
/// specials by their commands (`\textbackslash{}`, `\textasciitilde{}`,
/// `\textasciicircum{}`, `\&` `\%` `\$` `\#` `\_` `\{` `\}`), `<` `>` `|` by
/// `\textless{}` `\textgreater{}` `\textbar{}` (in the default OT1 encoding
/// they would print as ¡ ¿ —), and line breaks as spaces (a blank line would
/// end the paragraph inside a tabular, and a newline would end the `%` comment
/// the report's name is written in, turning the rest into LaTeX).
pub fn latex(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '\\' => o.push_str("\\textbackslash{}"),
            '&' | '%' | '$' | '#' | '_' | '{' | '}' => {
                o.push('\\');
                o.push(c);
            }
            '~' => o.push_str("\\textasciitilde{}"),
            '<' => o.push_str("\\textless{}"),
            '>' => o.push_str("\\textgreater{}"),
            '|' => o.push_str("\\textbar{}"),
            '\n' | '\r' => o.push(' '),
            '^' => o.push_str("\\textasciicircum{}"),
            '–' => o.push_str("--"),
            '—' => o.push_str("---"),
            '×' => o.push_str("$\\times$"),
            _ => o.push(c),
        }
    }
    o
}

/// Lower-case letters, digits, `-` and `_` only (file names, HTML ids).
pub fn slug(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c.to_ascii_lowercase()
            } else {
                '_'
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn html_escapes_markup() {
        assert_eq!(
            html("<a href=\"x\">&'"),
            "&lt;a href=&quot;x&quot;&gt;&amp;&#39;"
        );
    }

    #[test]
    fn latex_escapes_specials() {
        assert_eq!(latex("fr1_xyz 50% & #1"), "fr1\\_xyz 50\\% \\& \\#1");
        assert_eq!(latex("1–2"), "1--2");
    }

    #[test]
    fn slugs_are_file_safe() {
        assert_eq!(slug("TUM/fr1 xyz"), "tum_fr1_xyz");
    }
}
