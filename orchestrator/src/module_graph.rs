//! Test-only: the import graph between top-level modules (who names whose
//! items through `crate::…` or `super::…`) of this crate and of `posetools`
//! must have no cycle (ARCHITECTURE.md, "Layering"). Scans the sources; comments
//! and string literals are ignored, test code counts like any other code.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

type Graph = BTreeMap<String, BTreeSet<String>>;

fn ch(c: &[char], j: usize) -> char {
    c.get(j).copied().unwrap_or('\0')
}

/// Source without comments and string/char literals (replaced by spaces).
fn strip(src: &str) -> String {
    let c: Vec<char> = src.chars().collect();
    let mut out = String::with_capacity(src.len());
    let mut i = 0;
    while i < c.len() {
        if c[i] == '/' && ch(&c, i + 1) == '/' {
            while i < c.len() && c[i] != '\n' {
                i += 1;
            }
        } else if c[i] == '/' && ch(&c, i + 1) == '*' {
            let mut depth = 0;
            while i < c.len() {
                if c[i] == '/' && ch(&c, i + 1) == '*' {
                    depth += 1;
                    i += 2;
                } else if c[i] == '*' && ch(&c, i + 1) == '/' {
                    depth -= 1;
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    i += 1;
                }
            }
            out.push(' ');
        } else if c[i] == 'r'
            && (ch(&c, i + 1) == '"'
                || (ch(&c, i + 1) == '#' && (ch(&c, i + 2) == '"' || ch(&c, i + 2) == '#')))
            && (i == 0 || !(c[i - 1].is_alphanumeric() || c[i - 1] == '_'))
        {
            let mut j = i + 1;
            let mut hashes = 0;
            while c.get(j) == Some(&'#') {
                hashes += 1;
                j += 1;
            }
            j += 1; // opening quote
            loop {
                if j >= c.len() {
                    break;
                }
                if c[j] == '"' && (1..=hashes).all(|h| c.get(j + h) == Some(&'#')) {
                    j += 1 + hashes;
                    break;
                }
                j += 1;
            }
            i = j;
            out.push_str("\"\"");
        } else if c[i] == '"' {
            i += 1;
            while i < c.len() && c[i] != '"' {
                i += if c[i] == '\\' { 2 } else { 1 };
            }
            i += 1;
            out.push_str("\"\"");
        } else if c[i] == '\'' && (ch(&c, i + 2) == '\'' || ch(&c, i + 1) == '\\') {
            // a char literal ('x', '\n', '\u{…}'); otherwise a lifetime
            i += 1;
            while i < c.len() && c[i] != '\'' {
                i += if c[i] == '\\' { 2 } else { 1 };
            }
            i += 1;
            out.push_str("' '");
        } else {
            out.push(c[i]);
            i += 1;
        }
    }
    out
}

fn ident_at(s: &[u8], i: usize) -> &str {
    let mut j = i;
    while j < s.len() && (s[j].is_ascii_alphanumeric() || s[j] == b'_') {
        j += 1;
    }
    std::str::from_utf8(&s[i..j]).unwrap_or("")
}

/// First path segments of a `{a, b::c, self}` group starting at `s[i] == b'{'`.
fn group_heads(s: &[u8], mut i: usize) -> Vec<String> {
    let (mut depth, mut start, mut out) = (0, true, vec![]);
    while i < s.len() {
        match s[i] {
            b'{' => {
                depth += 1;
                start = depth == 1;
            }
            b'}' => {
                depth -= 1;
                if depth == 0 {
                    break;
                }
            }
            b',' if depth == 1 => start = true,
            b if depth == 1 && start && (b.is_ascii_alphabetic() || b == b'_') => {
                let id = ident_at(s, i);
                out.push(id.to_string());
                i += id.len();
                start = false;
                continue;
            }
            b if !b.is_ascii_whitespace() => start = false,
            _ => {}
        }
        i += 1;
    }
    out
}

/// Top-level modules named by `src` (the file of module path `path`).
fn references(src: &str, path: &[String], tops: &BTreeSet<String>) -> BTreeSet<String> {
    let s = src.as_bytes();
    let mut out = BTreeSet::new();
    let mut depth = 0usize;
    let mut inline: Vec<usize> = vec![]; // brace depths of open inline `mod x {`
    let mut i = 0;
    while i < s.len() {
        let boundary = i == 0 || !(s[i - 1].is_ascii_alphanumeric() || s[i - 1] == b'_');
        match s[i] {
            b'{' => depth += 1,
            b'}' => {
                if inline.last() == Some(&depth) {
                    inline.pop();
                }
                depth = depth.saturating_sub(1);
            }
            _ if boundary && ident_at(s, i) == "mod" => {
                let mut j = i + 3;
                while j < s.len() && s[j].is_ascii_whitespace() {
                    j += 1;
                }
                let name = ident_at(s, j);
                j += name.len();
                while j < s.len() && s[j].is_ascii_whitespace() {
                    j += 1;
                }
                if !name.is_empty() && s.get(j) == Some(&b'{') {
                    inline.push(depth + 1);
                }
            }
            _ if boundary && (s[i..].starts_with(b"crate::") || s[i..].starts_with(b"super::")) => {
                let mut j = i;
                let mut supers = 0;
                let is_crate = s[i..].starts_with(b"crate::");
                if is_crate {
                    j += 7;
                } else {
                    while s[j..].starts_with(b"super::") {
                        supers += 1;
                        j += 7;
                    }
                }
                let mut cur: Vec<String> = path.to_vec();
                cur.extend(inline.iter().map(|_| "<inline>".to_string()));
                if !is_crate {
                    if supers > cur.len() {
                        i = j;
                        continue;
                    }
                    cur.truncate(cur.len() - supers);
                    if let Some(top) = cur.first() {
                        out.insert(top.clone());
                        i = j;
                        continue;
                    }
                }
                while j < s.len() && s[j].is_ascii_whitespace() {
                    j += 1;
                }
                let heads = if s.get(j) == Some(&b'{') {
                    group_heads(s, j)
                } else {
                    vec![ident_at(s, j).to_string()]
                };
                out.extend(heads.into_iter().filter(|h| tops.contains(h)));
                i = j;
                continue;
            }
            _ => {}
        }
        i += 1;
    }
    out
}

fn rs_files(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
    for e in std::fs::read_dir(dir).expect("read source dir") {
        let p = e.expect("dir entry").path();
        if p.is_dir() {
            rs_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// The graph between the top-level modules of the crate whose sources are in `src`.
pub fn graph(src: &Path) -> Graph {
    let mut tops = BTreeSet::new();
    for e in std::fs::read_dir(src).expect("read src") {
        let p = e.expect("dir entry").path();
        let stem = p
            .file_stem()
            .and_then(|x| x.to_str())
            .unwrap_or("")
            .to_string();
        if p.is_dir()
            || (p.extension().is_some_and(|x| x == "rs") && stem != "lib" && stem != "main")
        {
            tops.insert(stem);
        }
    }
    let mut g: Graph = tops.iter().map(|t| (t.clone(), BTreeSet::new())).collect();
    let mut files = vec![];
    rs_files(src, &mut files);
    for f in files {
        let rel = f.strip_prefix(src).expect("under src").with_extension("");
        let mut path: Vec<String> = rel
            .iter()
            .map(|c| c.to_string_lossy().into_owned())
            .collect();
        if path.last().is_some_and(|l| l == "mod") {
            path.pop();
        }
        if path.is_empty() || path == ["lib"] || path == ["main"] || !tops.contains(&path[0]) {
            continue;
        }
        let text = strip(&std::fs::read_to_string(&f).expect("read source"));
        for r in references(&text, &path, &tops) {
            if r != path[0] {
                g.get_mut(&path[0]).expect("top").insert(r);
            }
        }
    }
    g
}

/// Strongly connected components with more than one module (Tarjan).
pub fn cycles(g: &Graph) -> Vec<Vec<String>> {
    struct T<'a> {
        g: &'a Graph,
        index: BTreeMap<&'a str, usize>,
        low: BTreeMap<&'a str, usize>,
        stack: Vec<&'a str>,
        on: BTreeSet<&'a str>,
        out: Vec<Vec<String>>,
    }
    fn visit<'a>(t: &mut T<'a>, v: &'a str) {
        let n = t.index.len();
        t.index.insert(v, n);
        t.low.insert(v, n);
        t.stack.push(v);
        t.on.insert(v);
        for w in t.g[v].iter().map(String::as_str) {
            if !t.index.contains_key(w) {
                visit(t, w);
                let lw = t.low[w];
                let lv = t.low.get_mut(v).expect("low");
                *lv = (*lv).min(lw);
            } else if t.on.contains(w) {
                let iw = t.index[w];
                let lv = t.low.get_mut(v).expect("low");
                *lv = (*lv).min(iw);
            }
        }
        if t.low[v] == t.index[v] {
            let mut comp = vec![];
            while let Some(w) = t.stack.pop() {
                t.on.remove(w);
                comp.push(w.to_string());
                if w == v {
                    break;
                }
            }
            if comp.len() > 1 {
                comp.sort();
                t.out.push(comp);
            }
        }
    }
    let mut t = T {
        g,
        index: BTreeMap::new(),
        low: BTreeMap::new(),
        stack: vec![],
        on: BTreeSet::new(),
        out: vec![],
    };
    for v in g.keys() {
        if !t.index.contains_key(v.as_str()) {
            visit(&mut t, v);
        }
    }
    t.out
}

#[test]
fn finds_a_cycle_and_ignores_comments_strings_and_own_submodules() {
    let d = tempfile::tempdir().expect("tempdir");
    let w = |p: &str, s: &str| {
        let f = d.path().join(p);
        std::fs::create_dir_all(f.parent().expect("parent")).expect("mkdir");
        std::fs::write(f, s).expect("write");
    };
    w("lib.rs", "pub mod a; pub mod b; pub mod c;");
    w("a/mod.rs", "pub mod x; use crate::{b::B, fsutil};");
    w("a/x.rs", "use super::super::c::C; use super::Y;");
    w(
        "b.rs",
        "// crate::c::C\nconst S: &str = \"crate::c\"; fn f<'a>() { super::a::g(); }",
    );
    w(
        "c.rs",
        "mod tests { use super::*; fn t() { let _ = 'x'; } }",
    );
    let g = graph(d.path());
    assert_eq!(g["a"], ["b", "c"].iter().map(|s| s.to_string()).collect());
    assert_eq!(g["b"], ["a"].iter().map(|s| s.to_string()).collect());
    assert!(g["c"].is_empty(), "{g:?}");
    assert_eq!(cycles(&g), vec![vec!["a".to_string(), "b".to_string()]]);
}

#[test]
fn no_cycle_between_top_level_modules() {
    let here = Path::new(env!("CARGO_MANIFEST_DIR"));
    for (src, modules) in [
        (here.join("src"), 5),
        (here.join("../posetools/src"), 5),
        (here.join("../synthscene/src"), 3),
    ] {
        let g = graph(&src);
        assert!(g.len() > modules, "{}: {g:?}", src.display());
        let c = cycles(&g);
        let detail: Vec<String> = c
            .iter()
            .flat_map(|comp| {
                comp.iter().flat_map(|a| {
                    g[a].iter()
                        .filter(|b| comp.contains(b))
                        .map(move |b| format!("{a} -> {b}"))
                })
            })
            .collect();
        assert!(
            c.is_empty(),
            "{}: import cycles {c:?}: {detail:?}",
            src.display()
        );
    }
}
