//! Test-only: every Markdown file the repository cites exists in the
//! repository, and every relative link of its Markdown pages resolves.
//!
//! A citation is a `*.md` file name or path in a comment of a Rust,
//! Python, shell, TOML, YAML or Dockerfile source, in a Python docstring, or
//! anywhere in a Markdown file. A path must exist relative to the citing file
//! or to the repository root; a bare name must be the name of some file in the
//! repository. Nothing outside the repository counts: a user of evalctl has
//! only the repository. The only names that need not exist are the Markdown
//! files evalctl itself writes (reports, summaries), listed in [`GENERATED`];
//! a test checks each of them is still written by the code.
//!
//! Links: every `[text](target)` in a Markdown file whose target is not a URL
//! must name an existing file or folder relative to that file, and a
//! `#anchor` into a Markdown file must be one of its headings (GitHub's
//! slugs: lower case, punctuation dropped, spaces to hyphens).

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

/// Markdown files evalctl writes at run time (cited by comments and guides as
/// outputs, not as documents).
const GENERATED: [&str; 2] = ["report.md", "summary.md"];

/// Folders never scanned: build output, VCS data, caches, fuzzing corpora,
/// and the data and results a user's runs create in a checkout.
const SKIP_DIRS: [&str; 8] = [
    "target",
    ".git",
    "__pycache__",
    "corpus",
    "artifacts",
    "coverage",
    "logs",
    "node_modules",
];

fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("the crate lives in the repository")
        .to_path_buf()
}

/// Every file of the repository (relative paths), without [`SKIP_DIRS`],
/// hidden folders other than `.ci`, and the contents of `data/` and
/// `results/` (where only `results/README.md` is tracked).
fn repo_files(root: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![PathBuf::new()];
    while let Some(rel) = stack.pop() {
        let entries = std::fs::read_dir(root.join(&rel)).expect("read_dir");
        for e in entries {
            let e = e.expect("dir entry");
            let name = e.file_name().to_string_lossy().into_owned();
            let path = rel.join(&name);
            let ty = e.file_type().expect("file type");
            if ty.is_dir() {
                let hidden = name.starts_with('.') && name != ".ci";
                let top_data = rel.as_os_str().is_empty() && name == "data";
                if !(hidden || top_data || SKIP_DIRS.contains(&name.as_str())) {
                    stack.push(path);
                }
            } else if ty.is_file() {
                let in_results =
                    path.starts_with("results") && path != Path::new("results/README.md");
                if !in_results {
                    out.push(path);
                }
            }
        }
    }
    out.sort();
    out
}

/// How citations are found in a file.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Kind {
    /// `//` and `/* */` comments (string and char literals skipped).
    Rust,
    /// `#` comments (shell, TOML, YAML, Dockerfile).
    Hash,
    /// The whole text: Markdown, and Python (comments and docstrings).
    Whole,
}

fn kind(root: &Path, rel: &Path) -> Option<Kind> {
    let name = rel.file_name()?.to_string_lossy();
    let ext = rel.extension().map(|e| e.to_string_lossy().into_owned());
    match ext.as_deref() {
        Some("rs") => return Some(Kind::Rust),
        Some("md") | Some("py") => return Some(Kind::Whole),
        Some("toml" | "yaml" | "yml" | "sh" | "dockerfile") => return Some(Kind::Hash),
        _ => {}
    }
    if name == "Dockerfile" {
        return Some(Kind::Hash);
    }
    if ext.is_some() {
        return None;
    }
    // Scripts without an extension (runners/*/run, .ci/run, scripts/setup-demo).
    let head = std::fs::read(root.join(rel)).ok()?;
    let first = head.split(|&b| b == b'\n').next()?;
    if first.starts_with(b"#!") {
        let python = first.windows(6).any(|w| w == b"python");
        return Some(if python { Kind::Whole } else { Kind::Hash });
    }
    None
}

/// The comment text of Rust source, with the 1-based line of each piece;
/// string and char literals are skipped.
fn rust_comments(src: &str) -> Vec<(usize, String)> {
    let c: Vec<char> = src.chars().collect();
    let at = |j: usize| c.get(j).copied().unwrap_or('\0');
    let mut out = Vec::new();
    let mut line = 1;
    let mut i = 0;
    while i < c.len() {
        if at(i) == '/' && at(i + 1) == '/' {
            let mut s = String::new();
            while i < c.len() && c[i] != '\n' {
                s.push(c[i]);
                i += 1;
            }
            out.push((line, s));
        } else if at(i) == '/' && at(i + 1) == '*' {
            let mut depth = 0;
            let mut s = String::new();
            while i < c.len() {
                if at(i) == '/' && at(i + 1) == '*' {
                    depth += 1;
                    i += 2;
                } else if at(i) == '*' && at(i + 1) == '/' {
                    depth -= 1;
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    if c[i] == '\n' {
                        out.push((line, std::mem::take(&mut s)));
                        line += 1;
                    } else {
                        s.push(c[i]);
                    }
                    i += 1;
                }
            }
            out.push((line, s));
        } else if at(i) == 'r'
            && (at(i + 1) == '"' || (at(i + 1) == '#' && matches!(at(i + 2), '"' | '#')))
            && (i == 0 || !(c[i - 1].is_alphanumeric() || c[i - 1] == '_'))
        {
            let mut j = i + 1;
            let mut hashes = 0;
            while at(j) == '#' {
                hashes += 1;
                j += 1;
            }
            j += 1;
            while j < c.len() {
                if c[j] == '"' && (1..=hashes).all(|h| at(j + h) == '#') {
                    j += 1 + hashes;
                    break;
                }
                if c[j] == '\n' {
                    line += 1;
                }
                j += 1;
            }
            i = j;
        } else if at(i) == '"' {
            i += 1;
            while i < c.len() && c[i] != '"' {
                if c[i] == '\\' {
                    i += 1;
                }
                if at(i) == '\n' {
                    line += 1;
                }
                i += 1;
            }
            i += 1;
        } else if at(i) == '\'' && (at(i + 2) == '\'' || at(i + 1) == '\\') {
            // A char literal ('x', '\n', '\''); a lifetime has no closing quote.
            i += 2;
            while i < c.len() && c[i] != '\'' {
                i += 1;
            }
            i += 1;
        } else {
            if c[i] == '\n' {
                line += 1;
            }
            i += 1;
        }
    }
    out
}

/// The text of `#` comments: from a `#` at the start of a line or after
/// whitespace to the end of the line.
fn hash_comments(src: &str) -> Vec<(usize, String)> {
    let mut out = Vec::new();
    for (n, l) in src.lines().enumerate() {
        let b = l.as_bytes();
        if let Some(p) =
            (0..b.len()).find(|&p| b[p] == b'#' && (p == 0 || b[p - 1].is_ascii_whitespace()))
        {
            out.push((n + 1, l[p..].to_string()));
        }
    }
    out
}

fn whole(src: &str) -> Vec<(usize, String)> {
    src.lines()
        .enumerate()
        .map(|(n, l)| (n + 1, l.to_string()))
        .collect()
}

fn is_path_char(c: char) -> bool {
    c.is_ascii_alphanumeric() || matches!(c, '_' | '.' | '/' | '-')
}

/// The `*.md` names cited in `text`: the longest run of path characters
/// ending in `.md` (not `.mdx`). Placeholders (`<name>.md`, `case_*.md`,
/// `{x}.md`) and URLs are not citations.
fn cited_md(text: &str) -> Vec<String> {
    let c: Vec<char> = text.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i + 3 <= c.len() {
        let is_md = c[i] == '.' && c[i + 1] == 'm' && c[i + 2] == 'd';
        let ends = c
            .get(i + 3)
            .is_none_or(|&n| !(n.is_ascii_alphanumeric() || n == '_'));
        if !(is_md && ends) {
            i += 1;
            continue;
        }
        let mut s = i;
        while s > 0 && is_path_char(c[s - 1]) {
            s -= 1;
        }
        let token: String = c[s..i + 3].iter().collect();
        let before = if s > 0 { c[s - 1] } else { ' ' };
        let placeholder = matches!(before, '*' | '>' | '}' | '$' | ':' | '@');
        let url = token.contains("//") || before == ':';
        let stem = token.rsplit('/').next().unwrap_or("");
        if !(placeholder || url || stem == ".md" || token.ends_with("/.md")) {
            out.push(token);
        }
        i += 3;
    }
    out
}

/// Whether a citation in `file` (relative) names a file of the repository.
fn resolves(root: &Path, file: &Path, token: &str, names: &BTreeSet<String>) -> bool {
    let name = token.rsplit('/').next().unwrap_or(token);
    if GENERATED.contains(&name) {
        return true;
    }
    if !token.contains('/') {
        return names.contains(token);
    }
    let dir = file.parent().unwrap_or(Path::new(""));
    let inside = |p: PathBuf| {
        // A path that leaves the repository (`../shared/…`) does not count,
        // even where it exists on this machine.
        let norm = normalise(&p);
        norm.is_some_and(|n| root.join(n).is_file())
    };
    inside(dir.join(token)) || inside(PathBuf::from(token.trim_start_matches('/')))
}

/// `a/./b/../c` → `a/c`; `None` when the path climbs above the root.
fn normalise(p: &Path) -> Option<PathBuf> {
    let mut out = PathBuf::new();
    for comp in p.components() {
        match comp {
            std::path::Component::CurDir => {}
            std::path::Component::ParentDir => {
                if !out.pop() {
                    return None;
                }
            }
            std::path::Component::Normal(s) => out.push(s),
            _ => return None,
        }
    }
    Some(out)
}

/// Every cited `*.md` of the repository that is not in it, as `file:line: name`.
fn missing_citations(root: &Path) -> Vec<String> {
    let files = repo_files(root);
    let names: BTreeSet<String> = files
        .iter()
        .filter_map(|f| f.file_name().map(|n| n.to_string_lossy().into_owned()))
        .collect();
    let mut bad = Vec::new();
    for f in &files {
        let Some(k) = kind(root, f) else { continue };
        let Ok(src) = std::fs::read_to_string(root.join(f)) else {
            continue;
        };
        let pieces = match k {
            Kind::Rust => rust_comments(&src),
            Kind::Hash => hash_comments(&src),
            Kind::Whole => whole(&src),
        };
        for (line, text) in pieces {
            for token in cited_md(&text) {
                if !resolves(root, f, &token, &names) {
                    bad.push(format!("{}:{line}: {token}", f.display()));
                }
            }
        }
    }
    bad
}

/// GitHub's anchor of a heading: lower case, letters, digits, `-` and `_`
/// kept, spaces to hyphens, everything else dropped.
fn slug(heading: &str) -> String {
    heading
        .trim()
        .to_lowercase()
        .chars()
        .filter(|c| c.is_alphanumeric() || matches!(c, ' ' | '-' | '_'))
        .map(|c| if c == ' ' { '-' } else { c })
        .collect()
}

/// Lines outside fenced code blocks, with their 1-based numbers.
fn prose_lines(src: &str) -> Vec<(usize, &str)> {
    let mut fenced = false;
    let mut out = Vec::new();
    for (n, l) in src.lines().enumerate() {
        if l.trim_start().starts_with("```") {
            fenced = !fenced;
            continue;
        }
        if !fenced {
            out.push((n + 1, l));
        }
    }
    out
}

/// The anchors of a Markdown file's headings (duplicates get `-1`, `-2`, …).
fn anchors(src: &str) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    for (_, l) in prose_lines(src) {
        let hashes = l.chars().take_while(|&c| c == '#').count();
        if (1..=6).contains(&hashes) && l[hashes..].starts_with(' ') {
            let base = slug(l[hashes..].trim_end_matches('#'));
            let mut s = base.clone();
            let mut n = 0;
            while out.contains(&s) {
                n += 1;
                s = format!("{base}-{n}");
            }
            out.insert(s);
        }
    }
    out
}

/// The targets of `[text](target)` links on a line (inline code skipped).
fn link_targets(line: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut in_code = false;
    let b: Vec<char> = line.chars().collect();
    let mut i = 0;
    while i < b.len() {
        if b[i] == '`' {
            in_code = !in_code;
        } else if !in_code && b[i] == ']' && b.get(i + 1) == Some(&'(') {
            let start = i + 2;
            if let Some(len) = b[start..].iter().position(|&c| c == ')') {
                let t: String = b[start..start + len].iter().collect();
                if !t.is_empty() && !t.contains(char::is_whitespace) {
                    out.push(t);
                }
                i = start + len;
            }
        }
        i += 1;
    }
    out
}

/// Every relative link of the repository's Markdown files that does not
/// resolve, as `file:line: target`.
fn broken_links(root: &Path) -> Vec<String> {
    let mut bad = Vec::new();
    for f in repo_files(root) {
        if f.extension().is_none_or(|e| e != "md") {
            continue;
        }
        let src = std::fs::read_to_string(root.join(&f)).expect("read markdown");
        for (line, text) in prose_lines(&src) {
            for t in link_targets(text) {
                let scheme = t.split_once(':').is_some_and(|(s, _)| {
                    !s.is_empty() && s.chars().all(|c| c.is_ascii_alphanumeric() || c == '+')
                });
                if scheme {
                    continue;
                }
                let (path, anchor) = t.split_once('#').unwrap_or((t.as_str(), ""));
                let dir = f.parent().unwrap_or(Path::new(""));
                let target = if path.is_empty() {
                    Some(f.clone())
                } else {
                    normalise(&dir.join(path))
                };
                let Some(target) = target.filter(|p| root.join(p).exists()) else {
                    bad.push(format!("{}:{line}: {t} (no such file)", f.display()));
                    continue;
                };
                if !anchor.is_empty() && target.extension().is_some_and(|e| e == "md") {
                    let to = std::fs::read_to_string(root.join(&target)).expect("read target");
                    if !anchors(&to).contains(anchor) {
                        bad.push(format!("{}:{line}: {t} (no such heading)", f.display()));
                    }
                }
            }
        }
    }
    bad
}

#[test]
fn every_markdown_file_the_repository_cites_exists_in_it() {
    let bad = missing_citations(&repo_root());
    assert!(
        bad.is_empty(),
        "cited Markdown files that are not in the repository:\n{}",
        bad.join("\n")
    );
}

#[test]
fn every_relative_markdown_link_resolves() {
    let bad = broken_links(&repo_root());
    assert!(bad.is_empty(), "broken links:\n{}", bad.join("\n"));
}

#[test]
fn the_generated_markdown_names_are_still_written_by_evalctl() {
    let src = repo_root().join("orchestrator/src");
    let mut text = String::new();
    for f in repo_files(&src) {
        if f.extension().is_some_and(|e| e == "rs") {
            text += &std::fs::read_to_string(src.join(f)).expect("read source");
        }
    }
    for name in GENERATED {
        assert!(
            text.contains(&format!("\"{name}\"")),
            "{name} is allowed as a generated file but no source writes it"
        );
    }
}

#[test]
fn citations_are_found_in_comments_and_checked_against_the_repository() {
    let d = tempfile::tempdir().expect("tempdir");
    let w = |p: &str, s: &str| {
        let f = d.path().join(p);
        std::fs::create_dir_all(f.parent().expect("parent")).expect("mkdir");
        std::fs::write(f, s).expect("write");
    };
    w(
        "docs/design.md",
        "# Design\n\n## Run states\n\nSee [the guide](guide.md#run-states).\n",
    );
    w(
        "docs/guide.md",
        "# Guide\n\n## Run states\n[up](../README.md) [x](design.md#nowhere)\n",
    );
    w(
        "README.md",
        "[d](docs/design.md) [gone](docs/gone.md) `report.md` <https://x.org/A.md>\n",
    );
    w(
        "src/lib.rs",
        "//! See docs/design.md and DESIGN.md.\nconst P: &str = \"REFERENCE.md\";\n/* ../shared/X.md */\nfn f<'a>(x: &'a str) {} // ok: design.md, results/<name>.md\n",
    );
    w("run", "#!/bin/sh\n# see HELPERS.md\necho notes.md\n");
    w("t.yaml", "a: 1 # docs/missing.md\n");
    let mut bad = missing_citations(d.path());
    bad.sort();
    assert_eq!(
        bad,
        [
            "README.md:1: docs/gone.md",
            "run:2: HELPERS.md",
            "src/lib.rs:1: DESIGN.md",
            "src/lib.rs:3: ../shared/X.md",
            "t.yaml:1: docs/missing.md",
        ]
    );
    let mut links = broken_links(d.path());
    links.sort();
    assert_eq!(
        links,
        [
            "README.md:1: docs/gone.md (no such file)",
            "docs/guide.md:4: design.md#nowhere (no such heading)",
        ]
    );
    assert_eq!(slug("The thesis metrics M1–M6"), "the-thesis-metrics-m1m6");
    assert_eq!(slug("`evalctl run` (states)"), "evalctl-run-states");
}
