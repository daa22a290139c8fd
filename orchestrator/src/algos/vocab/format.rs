//! The DBoW2 text vocabulary format ORB-SLAM3 reads
//! (`TemplatedVocabulary::loadFromTextFile`): line 1 `k L scoring weighting`;
//! then one line per node except the root 0, the node id being the line
//! number, parents first: `parent is_leaf b0…b31 weight`. [`VocabInfo::parse`]
//! checks a file the way ORB-SLAM3's loader would read it, so a broken file is
//! refused with its line here instead of making ORB-SLAM3 `exit(-1)`.
//!
//! A leaf: it knows nothing about where a file comes from or where it is kept.

use std::path::Path;

use anyhow::{bail, Context};
use serde::{Deserialize, Serialize};

/// Branching factor and depth of the default vocabulary (the official ones).
pub const K: usize = 10;
pub const L: usize = 6;

/// What a vocabulary file holds, read back from the file itself.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct VocabInfo {
    pub k: usize,
    pub levels: usize,
    pub scoring: u32,
    pub weighting: u32,
    /// Nodes except the implicit root.
    pub nodes: usize,
    /// Leaves (words).
    pub words: usize,
    /// Depth of the deepest leaf (root = 0).
    pub depth: usize,
    /// Leaves of weight 0 (ignored by ORB-SLAM3's matching).
    pub zero_weight_words: usize,
}

impl VocabInfo {
    /// Parse and check a DBoW2 text vocabulary: header limits as ORB-SLAM3's
    /// loader checks them, 35 fields per node, parents before children, at most
    /// k children per node, no leaf deeper than L. Errors name the line.
    pub fn parse(path: &Path) -> anyhow::Result<VocabInfo> {
        let text = std::fs::read_to_string(path)
            .with_context(|| format!("cannot read vocabulary {}", path.display()))?;
        let mut lines = text.split('\n');
        let head: Vec<&str> = lines.next().unwrap_or("").split_whitespace().collect();
        let num = |i: usize| -> anyhow::Result<u64> {
            head.get(i)
                .and_then(|s| s.parse().ok())
                .with_context(|| format!("{}:1: expected 'k L scoring weighting'", path.display()))
        };
        let (k, levels, scoring, weighting) = (
            num(0)? as usize,
            num(1)? as usize,
            num(2)? as u32,
            num(3)? as u32,
        );
        if !(2..=20).contains(&k) || !(1..=10).contains(&levels) || scoring > 5 || weighting > 3 {
            bail!(
                "{}:1: header {k} {levels} {scoring} {weighting} is outside DBoW2's limits",
                path.display()
            );
        }
        let mut depth = vec![0usize]; // depth of node id (root 0)
        let mut children = vec![0usize];
        let (mut words, mut zero, mut max_depth) = (0, 0, 0);
        for (i, line) in lines.enumerate() {
            let lineno = i + 2;
            if line.trim().is_empty() {
                bail!(
                    "{}:{lineno}: empty line (ORB-SLAM3 would read it as a node)",
                    path.display()
                );
            }
            let f: Vec<&str> = line.split_whitespace().collect();
            if f.len() != 35 {
                bail!(
                    "{}:{lineno}: {} fields, expected 35 (parent is_leaf 32 bytes weight)",
                    path.display(),
                    f.len()
                );
            }
            let bad = |what: &str| anyhow::anyhow!("{}:{lineno}: bad {what}", path.display());
            let parent: usize = f[0].parse().map_err(|_| bad("parent id"))?;
            let id = depth.len();
            if parent >= id {
                bail!(
                    "{}:{lineno}: parent {parent} is not an earlier node (id {id})",
                    path.display()
                );
            }
            let leaf: u32 = f[1].parse().map_err(|_| bad("leaf flag"))?;
            for b in &f[2..34] {
                b.parse::<u8>().map_err(|_| bad("descriptor byte"))?;
            }
            let w: f64 = f[34].parse().map_err(|_| bad("weight"))?;
            children[parent] += 1;
            if children[parent] > k {
                bail!(
                    "{}:{lineno}: node {parent} has more than k = {k} children",
                    path.display()
                );
            }
            let d = depth[parent] + 1;
            if d > levels {
                bail!(
                    "{}:{lineno}: node at depth {d} > L = {levels}",
                    path.display()
                );
            }
            depth.push(d);
            children.push(0);
            if leaf > 0 {
                words += 1;
                max_depth = max_depth.max(d);
                if w <= 0.0 {
                    zero += 1;
                }
            }
        }
        Ok(VocabInfo {
            k,
            levels,
            scoring,
            weighting,
            nodes: depth.len() - 1,
            words,
            depth: max_depth,
            zero_weight_words: zero,
        })
    }
}

#[cfg(test)]
pub(super) mod tests {
    use super::*;

    /// One node line: `parent is_leaf` 32 descriptor bytes and the weight.
    pub(in crate::algos::vocab) fn node(parent: usize, leaf: bool, w: f64) -> String {
        format!("{parent} {} {} {w}", leaf as u8, vec!["7"; 32].join(" "))
    }

    #[test]
    fn parses_a_small_tree_and_rejects_broken_ones() {
        let d = tempfile::tempdir().expect("tempdir");
        let p = d.path().join("v.txt");
        // root → 1, 2 (inner) → leaves 3, 4 under 1 and 5 under 2
        let text = [
            "3 2  0 0".to_string(),
            node(0, false, 0.0),
            node(0, false, 0.0),
            node(1, true, 0.5),
            node(1, true, 0.0),
            node(2, true, 1.0),
        ]
        .join("\n");
        std::fs::write(&p, &text).expect("write");
        let info = VocabInfo::parse(&p).expect("parse");
        assert_eq!(
            (info.k, info.levels, info.nodes, info.words, info.depth),
            (3, 2, 5, 3, 2)
        );
        assert_eq!(info.zero_weight_words, 1);
        std::fs::write(&p, format!("{text}\n")).expect("write");
        let e = VocabInfo::parse(&p).expect_err("trailing newline");
        assert!(e.to_string().contains(":7:"), "{e}");
        std::fs::write(&p, ["3 2  0 0".to_string(), node(1, true, 1.0)].join("\n")).expect("write");
        assert!(VocabInfo::parse(&p).is_err(), "forward parent");
        std::fs::write(&p, "30 2 0 0\n").expect("write");
        assert!(VocabInfo::parse(&p).is_err(), "k > 20");
    }
}
