//! Test-only: the import graph of this crate, `posetools` and `synthscene`
//! against the layering ARCHITECTURE.md states ("Layering"). Two graphs are read
//! from the sources (comments and string literals ignored, test code counted like
//! any other code):
//!
//! - between top-level modules: who names whose items through `crate::…` or
//!   `super::…`; every edge must go down the declared order;
//! - between files: a file names a module file through `crate::…`, `super::…`,
//!   `self::…` or a child module's name; no circle of files may exist. A file's uses
//!   of the `mod.rs` of a folder it lives in are not edges (that `mod.rs` is the
//!   folder's face; a folder's `mod.rs` naming its own files is an edge down).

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

/// At `mod` (`s[i..]`): an inline `mod name {` opens at brace depth `depth + 1`.
fn open_inline_mod(s: &[u8], i: usize, depth: usize, inline: &mut Vec<usize>) {
    let skip = |mut j: usize| {
        while j < s.len() && s[j].is_ascii_whitespace() {
            j += 1;
        }
        j
    };
    let j = skip(i + 3);
    let name = ident_at(s, j);
    let j = skip(j + name.len());
    if !name.is_empty() && s.get(j) == Some(&b'{') {
        inline.push(depth + 1);
    }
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
            _ if boundary && ident_at(s, i) == "mod" => open_inline_mod(s, i, depth, &mut inline),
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

/// A module path: `["report", "format", "html"]`; the crate root is `[]`.
type ModPath = Vec<String>;
/// Edges between module files.
pub type FileGraph = BTreeMap<ModPath, BTreeSet<ModPath>>;

fn module_path(src: &Path, f: &Path) -> ModPath {
    let rel = f.strip_prefix(src).expect("under src").with_extension("");
    let mut path: ModPath = rel
        .iter()
        .map(|c| c.to_string_lossy().into_owned())
        .collect();
    if path.last().is_some_and(|l| l == "mod") {
        path.pop();
    }
    if path == ["lib"] || path == ["main"] {
        path.clear();
    }
    path
}

/// Module files named by `src` (the file of module `path`), resolved to the deepest
/// module file each path reaches.
fn file_references(src: &str, path: &[String], mods: &BTreeSet<ModPath>) -> BTreeSet<ModPath> {
    let s = src.as_bytes();
    let deepest = |base: ModPath, mut j: usize| -> (ModPath, usize) {
        // Follow `a::b::c` from `base` while it names module files.
        let mut cur = base;
        loop {
            while j < s.len() && s[j].is_ascii_whitespace() {
                j += 1;
            }
            let id = ident_at(s, j);
            if id.is_empty() {
                return (cur, j);
            }
            let mut next = cur.clone();
            next.push(id.to_string());
            if !mods.contains(&next) {
                return (cur, j);
            }
            cur = next;
            j += id.len();
            if s[j..].starts_with(b"::") {
                j += 2;
            } else {
                return (cur, j);
            }
        }
    };
    let mut out = BTreeSet::new();
    let mut depth = 0usize;
    let mut inline: Vec<usize> = vec![];
    let mut i = 0;
    while i < s.len() {
        let boundary =
            i == 0 || !(s[i - 1].is_ascii_alphanumeric() || s[i - 1] == b'_' || s[i - 1] == b':');
        match s[i] {
            b'{' => depth += 1,
            b'}' => {
                if inline.last() == Some(&depth) {
                    inline.pop();
                }
                depth = depth.saturating_sub(1);
            }
            _ if boundary && ident_at(s, i) == "mod" => open_inline_mod(s, i, depth, &mut inline),
            _ if boundary && s[i].is_ascii_alphabetic() => {
                let id = ident_at(s, i);
                let after = i + id.len();
                if !s[after..].starts_with(b"::") {
                    i = after;
                    continue;
                }
                // Inside an inline module (`mod tests { … }`) `super::` first climbs
                // out of it, back to the file's own module.
                let base: Option<(ModPath, usize)> = match id {
                    "crate" => Some((vec![], after + 2)),
                    "self" if inline.is_empty() => Some((path.to_vec(), after + 2)),
                    "super" => {
                        let mut j = i;
                        let mut supers = 0usize;
                        while s[j..].starts_with(b"super::") {
                            supers += 1;
                            j += 7;
                        }
                        let up = supers.saturating_sub(inline.len());
                        if up > path.len() {
                            None
                        } else {
                            Some((path[..path.len() - up].to_vec(), j))
                        }
                    }
                    _ if inline.is_empty() => {
                        let mut child = path.to_vec();
                        child.push(id.to_string());
                        mods.contains(&child).then_some((path.to_vec(), i))
                    }
                    _ => None,
                };
                let Some((base, j)) = base else {
                    i = after;
                    continue;
                };
                let mut j = j;
                while j < s.len() && s[j].is_ascii_whitespace() {
                    j += 1;
                }
                if s.get(j) == Some(&b'{') {
                    for h in group_heads(s, j) {
                        let mut m = base.clone();
                        m.push(h);
                        if mods.contains(&m) {
                            out.insert(m);
                        }
                    }
                    out.insert(base);
                } else {
                    out.insert(deepest(base, j).0);
                }
                i = j.max(after);
                continue;
            }
            _ => {}
        }
        i += 1;
    }
    out
}

/// The graph between the module files of the crate whose sources are in `src`.
pub fn file_graph(src: &Path) -> FileGraph {
    let mut files = vec![];
    rs_files(src, &mut files);
    let paths: Vec<(std::path::PathBuf, ModPath)> = files
        .into_iter()
        .map(|f| {
            let m = module_path(src, &f);
            (f, m)
        })
        .collect();
    let mods: BTreeSet<ModPath> = paths.iter().map(|(_, m)| m.clone()).collect();
    let mut g: FileGraph = mods.iter().map(|m| (m.clone(), BTreeSet::new())).collect();
    for (f, m) in &paths {
        if m.is_empty() {
            continue;
        }
        let text = strip(&std::fs::read_to_string(f).expect("read source"));
        for r in file_references(&text, m, &mods) {
            // The crate root, the file itself and the faces of the folders it lives in
            // are not edges.
            if r.is_empty() || &r == m || m.starts_with(&r) {
                continue;
            }
            g.get_mut(m).expect("module").insert(r);
        }
    }
    g
}

/// The layering ARCHITECTURE.md states for `krate`: the line `krate: a b < c < …`
/// in the fenced block under its "Layering" heading, bottom up; a module may use
/// only modules of lower levels.
pub fn declared_layers(architecture: &str, krate: &str) -> Option<Vec<BTreeSet<String>>> {
    let mut in_section = false;
    let mut in_block = false;
    let mut line_text = String::new();
    for line in architecture.lines() {
        if line.starts_with("## ") {
            in_section = line.trim_start_matches('#').trim() == "Layering";
            continue;
        }
        if !in_section {
            continue;
        }
        if line.trim_start().starts_with("```") {
            in_block = !in_block;
            continue;
        }
        if !in_block {
            continue;
        }
        let t = line.trim();
        if let Some(rest) = t.strip_prefix(&format!("{krate}:")) {
            line_text = rest.to_string();
        } else if !line_text.is_empty() && !t.contains(':') && !t.is_empty() {
            // a continuation line of the same crate
            line_text.push(' ');
            line_text.push_str(t);
        } else if !line_text.is_empty() {
            break;
        }
    }
    if line_text.is_empty() {
        return None;
    }
    Some(
        line_text
            .split('<')
            .map(|level| {
                level
                    .split(|c: char| c.is_whitespace() || c == ',')
                    .filter(|m| !m.is_empty())
                    .map(str::to_string)
                    .collect()
            })
            .collect(),
    )
}

/// The edges that break the layering: a module using one of its own or a higher level.
pub fn layering_violations(g: &Graph, layers: &[BTreeSet<String>]) -> Vec<String> {
    let level = |m: &str| layers.iter().position(|l| l.contains(m));
    let mut out = vec![];
    for (a, uses) in g {
        for b in uses {
            match (level(a), level(b)) {
                (Some(la), Some(lb)) if lb < la => {}
                (Some(_), Some(_)) => out.push(format!("{a} -> {b}")),
                _ => {}
            }
        }
    }
    out
}

/// Strongly connected components of a file graph, as `a/b.rs`-like names.
pub fn file_cycles(g: &FileGraph) -> Vec<Vec<String>> {
    let name = |m: &ModPath| m.join("::");
    let named: Graph = g
        .iter()
        .map(|(k, v)| (name(k), v.iter().map(name).collect()))
        .collect();
    cycles(&named)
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
fn file_graph_resolves_paths_and_ignores_the_face_of_the_folder() {
    let d = tempfile::tempdir().expect("tempdir");
    let w = |p: &str, s: &str| {
        let f = d.path().join(p);
        std::fs::create_dir_all(f.parent().expect("parent")).expect("mkdir");
        std::fs::write(f, s).expect("write");
    };
    w("lib.rs", "pub mod r; pub mod u;");
    w(
        "r/mod.rs",
        "mod html; mod pages; pub struct Thing; pub fn x() { html::render(); }",
    );
    w(
        "r/html.rs",
        "use super::pages::run; use super::Thing;\nfn f() { crate::u::leaf::esc(); }",
    );
    w("r/pages/mod.rs", "pub mod run;");
    w(
        "r/pages/run.rs",
        "use crate::r::html::esc;\nmod tests { use super::*; use super::super::Q; }",
    );
    w("u/mod.rs", "pub mod leaf;");
    w(
        "u/leaf.rs",
        "// crate::r::html\nconst S: &str = \"crate::r\";",
    );
    let g = file_graph(d.path());
    let p = |s: &str| -> ModPath { s.split("::").map(str::to_string).collect() };
    let set = |v: &[&str]| -> BTreeSet<ModPath> { v.iter().map(|s| p(s)).collect() };
    assert_eq!(g[&p("r")], set(&["r::html"]), "{g:?}");
    assert_eq!(
        g[&p("r::html")],
        set(&["r::pages::run", "u::leaf"]),
        "{g:?}"
    );
    // a `mod` declaration alone names nothing
    assert!(g[&p("r::pages")].is_empty(), "{g:?}");
    assert_eq!(g[&p("r::pages::run")], set(&["r::html"]), "{g:?}");
    assert!(g[&p("u")].is_empty(), "{g:?}");
    assert!(g[&p("u::leaf")].is_empty(), "{g:?}");
    assert_eq!(
        file_cycles(&g),
        vec![vec!["r::html".to_string(), "r::pages::run".to_string()]]
    );
}

#[test]
fn declared_layers_are_read_from_the_layering_section_and_checked() {
    let doc = "# A\n```text\nevalctl: z < y\n```\n## Layering\nprose\n```text\n\
               evalctl:   fsutil cache < store\n           < cli\nposetools: a < b\n```\n";
    let layers = declared_layers(doc, "evalctl").expect("evalctl's layers");
    let names = |v: &[&str]| -> BTreeSet<String> { v.iter().map(|s| s.to_string()).collect() };
    assert_eq!(
        layers,
        vec![
            names(&["fsutil", "cache"]),
            names(&["store"]),
            names(&["cli"])
        ]
    );
    assert_eq!(
        declared_layers(doc, "posetools"),
        Some(vec![names(&["a"]), names(&["b"])])
    );
    assert_eq!(declared_layers(doc, "synthscene"), None);
    let mut g = Graph::new();
    g.insert("cli".into(), names(&["store", "fsutil"]));
    g.insert("store".into(), names(&["cache"]));
    g.insert("cache".into(), names(&["fsutil"]));
    g.insert("fsutil".into(), BTreeSet::new());
    assert_eq!(layering_violations(&g, &layers), vec!["cache -> fsutil"]);
}

fn crates() -> [(&'static str, std::path::PathBuf); 3] {
    let here = Path::new(env!("CARGO_MANIFEST_DIR"));
    [
        ("evalctl", here.join("src")),
        ("posetools", here.join("../posetools/src")),
        ("synthscene", here.join("../synthscene/src")),
    ]
}

#[test]
fn top_level_modules_follow_the_layering_architecture_md_states() {
    let here = Path::new(env!("CARGO_MANIFEST_DIR"));
    let doc = std::fs::read_to_string(here.join("../ARCHITECTURE.md")).expect("ARCHITECTURE.md");
    for (krate, src) in crates() {
        let g = graph(&src);
        let layers = declared_layers(&doc, krate)
            .unwrap_or_else(|| panic!("ARCHITECTURE.md, Layering: no line `{krate}: …`"));
        let listed: Vec<&String> = layers.iter().flatten().collect();
        let declared: BTreeSet<String> = listed.iter().map(|m| m.to_string()).collect();
        let actual: BTreeSet<String> = g.keys().cloned().collect();
        assert_eq!(
            listed.len(),
            declared.len(),
            "{krate}: a module is listed twice in ARCHITECTURE.md's Layering"
        );
        assert_eq!(
            declared, actual,
            "{krate}: ARCHITECTURE.md's Layering lists other modules than src/ holds"
        );
        let bad = layering_violations(&g, &layers);
        assert!(
            bad.is_empty(),
            "{krate}: uses against ARCHITECTURE.md's Layering (a module uses only lower levels): {bad:?}"
        );
        assert!(cycles(&g).is_empty(), "{krate}: {:?}", cycles(&g));
    }
}

#[test]
fn no_circle_between_files() {
    for (krate, src) in crates() {
        let g = file_graph(&src);
        assert!(g.len() > 3, "{krate}: {g:?}");
        let c = file_cycles(&g);
        let detail: Vec<String> = c
            .iter()
            .flat_map(|comp| {
                let g = &g;
                comp.iter().flat_map(move |a| {
                    let ka: ModPath = a.split("::").map(str::to_string).collect();
                    g[&ka]
                        .iter()
                        .map(|b| b.join("::"))
                        .filter(|b| comp.contains(b))
                        .map(move |b| format!("{a} -> {b}"))
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        assert!(c.is_empty(), "{krate}: circles of files {c:?}: {detail:?}");
    }
}
