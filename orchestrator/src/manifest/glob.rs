//! Shell-style globs over sequence names: `*`, `?`, `[…]`, `{a,b}`.
//!
//! The manifests' sequence filters (`sequences: {include, exclude}`) and
//! `--sequence`/`--exclude` match names such as `fr1_xyz` or
//! `tum_rgbd/fr1_xyz` against a handful of short patterns. The syntax and
//! meaning are those of `globset`'s defaults (which evalctl used before; this
//! module replaces its regex engine, ~25 CPU-seconds of a fresh build):
//!
//! | pattern | matches |
//! |---|---|
//! | `*` | any run of characters, `/` included (`tum_rgbd/*` and `*xyz` both match `tum_rgbd/fr1_xyz`) |
//! | `?` | one character |
//! | `[abc]`, `[a-z]`, `[!a-z]` / `[^a-z]` | one character of (or not of) the set; a `]` first in the set is literal, a `-` first or last too |
//! | `{a,b,c}` | one of the alternatives, each a pattern itself (groups nest; an empty alternative is dropped) |
//! | `**/`, `/**`, `/**/` | path prefix (none, `/`, or anything ending in `/`), suffix (`/` and anything), middle (`/`, or `/` anything `/`); `**` elsewhere is `*` |
//! | `\x` | the character `x` |
//!
//! A pattern matches the whole name. Unclosed `[`/`{`, a `}` without `{`,
//! more than 32 nested groups or 4 096 alternatives, a reversed range and a
//! trailing `\` are errors.
//! Groups are expanded into flat alternatives when the pattern is parsed;
//! each is matched by the classic wildcard walk with one backtrack point per
//! `*` (no regex, no recursion): O(alternatives × pattern × name) at worst.

/// One step of a pattern without alternations.
#[derive(Debug, Clone, PartialEq)]
enum Tok {
    Lit(char),
    /// `?`
    One,
    /// `*`
    Star,
    /// `[…]`: inclusive ranges, negated or not.
    Class {
        negated: bool,
        ranges: Vec<(char, char)>,
    },
}

impl Tok {
    /// Does this single-character step take `c`?
    fn takes(&self, c: char) -> bool {
        match self {
            Tok::Lit(l) => *l == c,
            Tok::One => true,
            Tok::Star => false,
            Tok::Class { negated, ranges } => {
                ranges.iter().any(|&(a, b)| a <= c && c <= b) != *negated
            }
        }
    }
}

/// A parsed pattern element, before alternations are expanded.
#[derive(Debug, Clone, PartialEq)]
enum Node {
    Tok(Tok),
    /// `{a,b}`: its branches.
    Alt(Vec<Vec<Node>>),
    /// `**/` at the start of a branch: nothing, `/`, or anything ending in `/`.
    RecursivePrefix,
    /// `/**` at the end: `/` and anything.
    RecursiveSuffix,
    /// `/**/` inside: `/`, or `/` anything `/`.
    RecursiveZeroOrMore,
}

/// Alternatives a pattern may expand to (`{a,b}{c,d}` is four): a bound so
/// that a hostile manifest cannot make evalctl build millions.
const MAX_ALTERNATIVES: usize = 4096;
/// Nesting depth of `{…}` groups.
const MAX_DEPTH: usize = 32;

/// One compiled pattern: its alternatives, each a flat token list.
#[derive(Debug, Clone)]
pub struct Glob {
    alternatives: Vec<Vec<Tok>>,
}

impl Glob {
    /// Compile `pattern`; the error says what is wrong with it.
    pub fn new(pattern: &str) -> Result<Glob, String> {
        let chars: Vec<char> = pattern.chars().collect();
        // The branch being filled is the last; `groups` holds where each open
        // group's branches start in `branches`.
        let mut branches: Vec<Vec<Node>> = vec![Vec::new()];
        let mut groups: Vec<usize> = Vec::new();
        let mut i = 0;
        let mut prev: Option<char> = None;
        while i < chars.len() {
            let c = chars[i];
            i += 1;
            let cur = branches
                .last_mut()
                .expect("the top-level branch is never removed");
            match c {
                '?' => cur.push(Node::Tok(Tok::One)),
                '*' => {
                    if chars.get(i) != Some(&'*') {
                        cur.push(Node::Tok(Tok::Star));
                    } else {
                        i += 1;
                        let in_group = !groups.is_empty();
                        let next = chars.get(i).copied();
                        if cur.is_empty() {
                            match next {
                                Some(n) if n != '/' => cur.push(Node::Tok(Tok::Star)),
                                _ => {
                                    cur.push(Node::RecursivePrefix);
                                    if next == Some('/') {
                                        i += 1;
                                    }
                                }
                            }
                        } else if prev != Some('/')
                            && (!in_group || (prev != Some(',') && prev != Some('{')))
                        {
                            cur.push(Node::Tok(Tok::Star));
                        } else {
                            let suffix = match next {
                                None => Some(true),
                                Some(',' | '}') if in_group => Some(true),
                                Some('/') => {
                                    i += 1;
                                    Some(false)
                                }
                                _ => None,
                            };
                            match suffix {
                                None => cur.push(Node::Tok(Tok::Star)),
                                Some(suffix) => {
                                    let node = match cur.pop() {
                                        Some(Node::RecursivePrefix) => Node::RecursivePrefix,
                                        Some(Node::RecursiveSuffix) => Node::RecursiveSuffix,
                                        _ if suffix => Node::RecursiveSuffix,
                                        _ => Node::RecursiveZeroOrMore,
                                    };
                                    cur.push(node);
                                }
                            }
                        }
                    }
                }
                '[' => {
                    let (tok, next) = class(&chars, i)?;
                    i = next;
                    cur.push(Node::Tok(tok));
                }
                '{' => {
                    if groups.len() >= MAX_DEPTH {
                        return Err(format!("more than {MAX_DEPTH} nested {{…}} groups"));
                    }
                    groups.push(branches.len());
                    branches.push(Vec::new());
                }
                ',' if !groups.is_empty() => branches.push(Vec::new()),
                '}' => {
                    let Some(start) = groups.pop() else {
                        return Err("'}' without an opening '{'".into());
                    };
                    let alt: Vec<Vec<Node>> = branches.drain(start..).collect();
                    branches
                        .last_mut()
                        .expect("the enclosing branch")
                        .push(Node::Alt(alt));
                }
                '\\' => {
                    let Some(&e) = chars.get(i) else {
                        return Err("dangling '\\' at the end".into());
                    };
                    i += 1;
                    cur.push(Node::Tok(Tok::Lit(e)));
                }
                c => cur.push(Node::Tok(Tok::Lit(c))),
            }
            prev = chars.get(i - 1).copied();
        }
        if !groups.is_empty() {
            return Err("unclosed alternate group: '{' without '}'".into());
        }
        let top = branches.pop().expect("the top-level branch");
        // `**` alone (or `**/**`) is everything.
        if top == [Node::RecursivePrefix] {
            return Ok(Glob {
                alternatives: vec![vec![Tok::Star]],
            });
        }
        let mut alternatives = expand(&top)?;
        for a in &mut alternatives {
            a.dedup_by(|x, y| *x == Tok::Star && *y == Tok::Star);
        }
        Ok(Glob { alternatives })
    }

    /// Does the whole of `name` match?
    pub fn is_match(&self, name: &str) -> bool {
        let s: Vec<char> = name.chars().collect();
        self.alternatives.iter().any(|t| walk(t, &s))
    }
}

/// Every flat token list a branch stands for.
fn expand(nodes: &[Node]) -> Result<Vec<Vec<Tok>>, String> {
    let lit = |c| Tok::Lit(c);
    let mut out: Vec<Vec<Tok>> = vec![Vec::new()];
    for n in nodes {
        let choices: Vec<Vec<Tok>> = match n {
            Node::Tok(t) => vec![vec![t.clone()]],
            Node::RecursivePrefix => vec![vec![], vec![lit('/')], vec![Tok::Star, lit('/')]],
            Node::RecursiveSuffix => vec![vec![lit('/'), Tok::Star]],
            Node::RecursiveZeroOrMore => vec![vec![lit('/')], vec![lit('/'), Tok::Star, lit('/')]],
            Node::Alt(branches) => {
                // An empty branch is dropped (`{,a}` is `{a}`, globset's
                // default); a group of only empty branches matches nothing extra.
                let mut v = Vec::new();
                for b in branches {
                    for e in expand(b)? {
                        if !e.is_empty() {
                            v.push(e);
                        }
                    }
                }
                if v.is_empty() {
                    vec![vec![]]
                } else {
                    v
                }
            }
        };
        if out.len().saturating_mul(choices.len()) > MAX_ALTERNATIVES {
            return Err(format!(
                "more than {MAX_ALTERNATIVES} alternatives: use fewer {{…}} groups"
            ));
        }
        out = out
            .iter()
            .flat_map(|a| {
                choices.iter().map(move |b| {
                    let mut t = a.clone();
                    t.extend(b.iter().cloned());
                    t
                })
            })
            .collect();
    }
    Ok(out)
}

/// `[…]` starting after the `[` at `chars[i]`: the class and the index after
/// `]`. As globset: a `]` or `-` first is literal, `a-z` a range, a `-` last
/// literal, and a `-` right after a range extends it (`[a-c-e]` is `a`–`e`).
fn class(chars: &[char], mut i: usize) -> Result<(Tok, usize), String> {
    let mut negated = false;
    if matches!(chars.get(i), Some('!' | '^')) {
        negated = true;
        i += 1;
    }
    let mut ranges: Vec<(char, char)> = Vec::new();
    let mut first = true;
    let mut in_range = false;
    let extend = |r: &mut (char, char), c: char| {
        r.1 = c;
        if r.1 < r.0 {
            Err(format!(
                "invalid range '{}-{}' in a character class",
                r.0, r.1
            ))
        } else {
            Ok(())
        }
    };
    loop {
        let Some(&c) = chars.get(i) else {
            return Err("unclosed character class: '[' without ']'".into());
        };
        i += 1;
        match c {
            ']' if !first => break,
            '-' if !first => {
                if in_range {
                    extend(ranges.last_mut().expect("a range"), '-')?;
                    in_range = false;
                } else {
                    in_range = true;
                }
            }
            c => {
                if in_range {
                    extend(ranges.last_mut().expect("a range"), c)?;
                } else {
                    ranges.push((c, c));
                }
                in_range = false;
            }
        }
        first = false;
    }
    if in_range {
        ranges.push(('-', '-'));
    }
    Ok((Tok::Class { negated, ranges }, i))
}

/// The wildcard walk: advance on single-character steps; at a `*` remember
/// where it stood, and on a mismatch let the last `*` take one more
/// character. Correct because a later `*` can absorb whatever an earlier
/// backtrack would have tried.
fn walk(toks: &[Tok], s: &[char]) -> bool {
    let (mut p, mut i) = (0, 0);
    let mut star: Option<(usize, usize)> = None;
    while i < s.len() {
        match toks.get(p) {
            Some(Tok::Star) => {
                star = Some((p, i));
                p += 1;
                continue;
            }
            Some(t) if t.takes(s[i]) => {
                p += 1;
                i += 1;
                continue;
            }
            _ => {}
        }
        match star {
            Some((sp, si)) => {
                p = sp + 1;
                i = si + 1;
                star = Some((sp, si + 1));
            }
            None => return false,
        }
    }
    toks[p..].iter().all(|t| *t == Tok::Star)
}

/// Several patterns; a name matches the set when it matches any of them.
#[derive(Debug, Clone, Default)]
pub struct GlobSet {
    globs: Vec<Glob>,
}

impl GlobSet {
    /// Compile every pattern; the first bad one is the error, named.
    pub fn new(patterns: &[String]) -> Result<GlobSet, String> {
        GlobSet::with_error(patterns, |p, e| format!("bad glob {p:?}: {e}"))
    }

    /// [`GlobSet::new`] whose error for a bad pattern `p` (failing with `e`)
    /// is `error(p, e)`: for callers that word it for their users.
    pub fn with_error(
        patterns: &[String],
        error: impl Fn(&str, &str) -> String,
    ) -> Result<GlobSet, String> {
        let globs = patterns
            .iter()
            .map(|p| Glob::new(p).map_err(|e| error(p, &e)))
            .collect::<Result<_, _>>()?;
        Ok(GlobSet { globs })
    }

    pub fn is_empty(&self) -> bool {
        self.globs.is_empty()
    }

    pub fn is_match(&self, name: &str) -> bool {
        self.globs.iter().any(|g| g.is_match(name))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    fn m(p: &str, s: &str) -> bool {
        Glob::new(p)
            .unwrap_or_else(|e| panic!("{p}: {e}"))
            .is_match(s)
    }

    #[test]
    fn the_syntax_of_the_table() {
        let yes = [
            ("fr1_xyz", "fr1_xyz"),
            ("*", ""),
            ("*", "tum_rgbd/fr1_xyz"),
            ("tum_rgbd/*", "tum_rgbd/fr1_xyz"),
            ("*xyz", "tum_rgbd/fr1_xyz"),
            ("fr?_xyz", "fr2_xyz"),
            ("fr[12]_*", "fr1_desk"),
            ("fr[1-3]_*", "fr3_office"),
            ("fr[!1]_*", "fr2_xyz"),
            ("fr[^1]_*", "fr2_xyz"),
            ("[]a]", "]"),
            ("[a-]", "-"),
            ("[-a]", "-"),
            ("{fr1,fr2}_xyz", "fr2_xyz"),
            ("{fr1,}_xyz", "fr1_xyz"),
            ("{fr1,{fr2,fr3}}_xyz", "fr3_xyz"),
            ("**/fr1_xyz", "fr1_xyz"),
            ("**/fr1_xyz", "tum_rgbd/fr1_xyz"),
            ("tum_rgbd/**", "tum_rgbd/fr1_xyz"),
            ("a/**/b", "a/b"),
            ("a/**/b", "a/x/y/b"),
            ("[a-c-e]", "d"),
            ("{*xyz,*rpy}", "fr1_rpy"),
            ("a{b,c}d{e,f}", "acdf"),
            ("\\*", "*"),
            ("a\\{b", "a{b"),
            ("a,b", "a,b"),
            ("**", "x/y"),
            ("a*b*c", "aXbYbZc"),
            ("*a*a*a*b", "aaaaaaaaab"),
            ("é?", "éü"),
        ];
        for (p, s) in yes {
            assert!(m(p, s), "{p} should match {s}");
        }
        let no = [
            ("fr1_xyz", "fr1_xyz2"),
            ("fr1_xyz", "xfr1_xyz"),
            ("fr?_xyz", "fr_xyz"),
            ("fr[12]_*", "fr3_desk"),
            ("fr[!1]_*", "fr1_xyz"),
            ("{fr1,fr2}_xyz", "fr3_xyz"),
            ("a*b*c", "aXbYbZ"),
            ("*a*a*a*b", "aaaaaaaaaa"),
            ("", "a"),
            ("\\*", "a"),
            ("{fr1,}_xyz", "_xyz"),
            ("tum_rgbd/**", "tum_rgbd"),
            ("a/**/b", "ab"),
        ];
        for (p, s) in no {
            assert!(!m(p, s), "{p} should not match {s}");
        }
    }

    #[test]
    fn malformed_patterns_are_errors_that_say_why() {
        for (p, why) in [
            ("fr[12", "unclosed character class"),
            ("[]", "unclosed character class"),
            ("{a,b", "unclosed alternate group"),
            ("a}", "without an opening"),
            ("[z-a]", "invalid range"),
            ("ab\\", "dangling"),
        ] {
            let e = Glob::new(p).expect_err(p);
            assert!(e.contains(why), "{p}: {e}");
        }
        let e = GlobSet::new(&["ok".into(), "[x".into()]).expect_err("bad set");
        assert!(e.starts_with("bad glob \"[x\": unclosed"), "{e}");
        let deep = "{".repeat(40) + &"}".repeat(40);
        assert!(Glob::new(&deep).expect_err("deep").contains("nested"));
        let many = "{a,b,c,d}".repeat(7); // 4^7 = 16384 alternatives
        assert!(Glob::new(&many)
            .expect_err("too many")
            .contains("alternatives"));
    }

    /// The walk against a plain recursive matcher (the definition) on
    /// seeded random patterns and names over a small alphabet.
    #[test]
    fn the_walk_equals_the_recursive_definition() {
        fn def(t: &[Tok], s: &[char]) -> bool {
            match t.first() {
                None => s.is_empty(),
                Some(Tok::Star) => (0..=s.len()).any(|k| def(&t[1..], &s[k..])),
                Some(x) => !s.is_empty() && x.takes(s[0]) && def(&t[1..], &s[1..]),
            }
        }
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let atoms = ["a", "b", "*", "?", "[ab]", "[!a]", "{a,b*}", "{,b}"];
        for _ in 0..20_000 {
            let p: String = (0..rng.random_range(0..6))
                .map(|_| atoms[rng.random_range(0..atoms.len())])
                .collect();
            let s: String = (0..rng.random_range(0..7))
                .map(|_| ['a', 'b', 'c'][rng.random_range(0..3)])
                .collect();
            let g = Glob::new(&p).expect("generated patterns are valid");
            let chars: Vec<char> = s.chars().collect();
            let want = g.alternatives.iter().any(|t| def(t, &chars));
            assert_eq!(g.is_match(&s), want, "{p:?} on {s:?}");
        }
    }
}
