//! A transform followed through a recording's tf tree: the chain between two
//! frames composed through every intermediate frame, `/tf_static` links as
//! constants, moving links interpolated (linear position, slerp) at the stamps
//! of the others, never extrapolated.

use std::collections::{BTreeMap, HashMap};

use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};

use super::rosmsg::StampedPose;

/// Normalised frame name (tf2 drops a leading `/`).
fn frame(s: &str) -> &str {
    s.trim().trim_start_matches('/')
}

/// `a→b, c→d` of every link seen (for messages), at most 20.
pub(super) fn tf_links(transforms: &[Vec<(u64, StampedPose)>; 2]) -> String {
    let mut links: Vec<String> = transforms
        .iter()
        .flatten()
        .map(|(_, p)| format!("{}→{}", frame(&p.frame_id), frame(&p.child_frame_id)))
        .collect();
    links.sort();
    links.dedup();
    if links.is_empty() {
        return "none".into();
    }
    let more = links.len().saturating_sub(20);
    links.truncate(20);
    let mut s = links.join(", ");
    if more > 0 {
        s.push_str(&format!(" and {more} more"));
    }
    s
}

fn stamp_ns(p: &StampedPose) -> i128 {
    p.sec as i128 * 1_000_000_000 + p.nsec as i128
}

/// One link of the tf tree: constant, or samples sorted by stamp.
enum Link {
    Static(Isometry3<f64>),
    Dynamic(Vec<(i128, Isometry3<f64>)>),
}

fn to_iso(p: &StampedPose) -> Result<Isometry3<f64>, String> {
    let [x, y, z, w] = p.rotation;
    let q = Quaternion::new(w, x, y, z);
    let n = q.norm();
    if n.is_nan() || n <= 1e-12 {
        return Err(format!(
            "the transform {}→{} has a zero-norm rotation",
            frame(&p.frame_id),
            frame(&p.child_frame_id)
        ));
    }
    Ok(Isometry3::from_parts(
        Translation3::new(p.translation[0], p.translation[1], p.translation[2]),
        UnitQuaternion::new_unchecked(q / n),
    ))
}

/// Poses ready to build a track from: stamp (s), message number (for
/// errors), position and quaternion (any norm: the builder normalises).
pub(super) type Samples = Vec<(f64, usize, (Vector3<f64>, Quaternion<f64>))>;

/// The transform `parent → child` over time, composed through the tree.
pub(super) fn tf_chain(
    dynamic: &[(u64, StampedPose)],
    statics: &[(u64, StampedPose)],
    parent: &str,
    child: &str,
    record_time: bool,
) -> Result<Samples, String> {
    let (parent, child) = (frame(parent), frame(child));
    // child frame → (parent frame, link)
    let mut tree: HashMap<String, (String, Link)> = HashMap::new();
    for (is_static, list) in [(true, statics), (false, dynamic)] {
        for (ns, p) in list {
            let (c, par) = (frame(&p.child_frame_id), frame(&p.frame_id));
            if c == par {
                return Err(format!("a transform from {c} to itself"));
            }
            let iso = to_iso(p)?;
            let t = if record_time {
                *ns as i128
            } else {
                stamp_ns(p)
            };
            match tree.get_mut(c) {
                None => {
                    let link = if is_static {
                        Link::Static(iso)
                    } else {
                        Link::Dynamic(vec![(t, iso)])
                    };
                    tree.insert(c.to_string(), (par.to_string(), link));
                }
                Some((old_parent, link)) => {
                    if old_parent != par {
                        return Err(format!(
                            "frame {c} has two parents, {old_parent} and {par}: not a tf tree"
                        ));
                    }
                    match (link, is_static) {
                        (Link::Static(s), true) => *s = iso, // latest wins, as tf2
                        (Link::Dynamic(v), false) => v.push((t, iso)),
                        _ => {
                            return Err(format!(
                                "the link {par}→{c} is both static (/tf_static) and moving"
                            ))
                        }
                    }
                }
            }
        }
    }
    for (_, link) in tree.values_mut() {
        if let Link::Dynamic(v) = link {
            v.sort_by_key(|s| s.0);
            v.dedup_by_key(|s| s.0);
        }
    }
    let known = |f: &str| tree.contains_key(f) || tree.values().any(|(p, _)| p == f);
    for f in [parent, child] {
        if !known(f) {
            let mut frames: Vec<&str> = tree
                .iter()
                .flat_map(|(c, (p, _))| [c.as_str(), p.as_str()])
                .collect();
            frames.sort();
            frames.dedup();
            return Err(format!(
                "no frame {f:?} in the recording's tf (frames: {})",
                if frames.is_empty() {
                    "none".to_string()
                } else {
                    frames.join(", ")
                }
            ));
        }
    }
    // Ancestors (frame, link to its parent), up to the root; bounded by the tree size.
    let ancestors = |start: &str| -> Result<Vec<String>, String> {
        let mut v = vec![start.to_string()];
        while let Some((p, _)) = tree.get(v.last().expect("non-empty")) {
            if v.len() > tree.len() {
                return Err(format!("the tf tree has a loop through {p}"));
            }
            v.push(p.clone());
        }
        Ok(v)
    };
    let up_child = ancestors(child)?;
    let up_parent = ancestors(parent)?;
    let Some(lca) = up_child.iter().find(|f| up_parent.contains(f)).cloned() else {
        return Err(format!(
            "{parent} and {child} are in different tf trees (roots {} and {})",
            up_parent.last().map(String::as_str).unwrap_or("?"),
            up_child.last().map(String::as_str).unwrap_or("?")
        ));
    };
    // Links from lca down to child (applied as is) and down to parent (inverted).
    let down = |up: &[String]| -> Vec<&Link> {
        up.iter()
            .take_while(|f| **f != lca)
            .map(|f| &tree[f].1)
            .collect()
    };
    let to_child = down(&up_child);
    let to_parent = down(&up_parent);
    // Sample times: every stamp of a moving link.
    let mut times: BTreeMap<i128, ()> = BTreeMap::new();
    for l in to_child.iter().chain(&to_parent) {
        if let Link::Dynamic(v) = l {
            for (t, _) in v {
                times.insert(*t, ());
            }
        }
    }
    if times.is_empty() {
        // An all-static chain: one pose, at the latest static stamp (as evo).
        let t = statics
            .iter()
            .map(|(ns, p)| {
                if record_time {
                    *ns as i128
                } else {
                    stamp_ns(p)
                }
            })
            .max()
            .unwrap_or(0);
        times.insert(t, ());
    }
    let at = |l: &Link, t: i128| -> Option<Isometry3<f64>> {
        match l {
            Link::Static(s) => Some(*s),
            Link::Dynamic(v) => {
                let i = v.partition_point(|s| s.0 < t);
                if i < v.len() && v[i].0 == t {
                    return Some(v[i].1);
                }
                if i == 0 || i == v.len() {
                    return None;
                }
                let (t0, a) = &v[i - 1];
                let (t1, b) = &v[i];
                let f = (t - t0) as f64 / (t1 - t0) as f64;
                let p = a.translation.vector.lerp(&b.translation.vector, f);
                let q = crate::track::slerp(&a.rotation, &b.rotation, f);
                Some(Isometry3::from_parts(Translation3::from(p), q))
            }
        }
    };
    let compose = |links: &[&Link], t: i128| -> Option<Isometry3<f64>> {
        // `links` runs from the leaf up; lca→leaf = product from the top down.
        let mut iso = Isometry3::identity();
        for l in links.iter().rev() {
            iso *= at(l, t)?;
        }
        Some(iso)
    };
    let mut out = Vec::with_capacity(times.len());
    for (i, t) in times.keys().enumerate() {
        let (Some(c), Some(p)) = (compose(&to_child, *t), compose(&to_parent, *t)) else {
            continue;
        };
        let iso = p.inverse() * c;
        let s = (t.div_euclid(1_000_000_000)) as f64 + (t.rem_euclid(1_000_000_000)) as f64 * 1e-9;
        out.push((
            s,
            i + 1,
            (iso.translation.vector, *iso.rotation.quaternion()),
        ));
    }
    if out.is_empty() {
        return Err("the moving links of the chain were never published at common times".into());
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sp(sec: i64, parent: &str, child: &str, t: [f64; 3], q: [f64; 4]) -> StampedPose {
        StampedPose {
            sec,
            nsec: 0,
            frame_id: parent.into(),
            child_frame_id: child.into(),
            translation: t,
            rotation: q,
        }
    }

    #[test]
    fn a_chain_composes_static_and_moving_links_and_inverts_across_the_root() {
        let yaw90 = [
            0.0,
            0.0,
            std::f64::consts::FRAC_1_SQRT_2,
            std::f64::consts::FRAC_1_SQRT_2,
        ];
        let statics = vec![(0, sp(0, "/world", "odom", [1.0, 0.0, 0.0], yaw90))];
        let dynamic: Vec<(u64, StampedPose)> = (0..3)
            .map(|k| {
                (
                    0,
                    sp(
                        10 + k,
                        "odom",
                        "base_link",
                        [k as f64, 0.0, 0.0],
                        [0.0, 0.0, 0.0, 1.0],
                    ),
                )
            })
            .collect();
        let s = tf_chain(&dynamic, &statics, "world", "base_link", false).expect("chain");
        assert_eq!(s.len(), 3);
        // world→odom rotates x onto y: base at odom x = k is at world (1, k).
        for (k, (t, _, (p, _))) in s.iter().enumerate() {
            assert_eq!(*t, 10.0 + k as f64);
            assert!((p - Vector3::new(1.0, k as f64, 0.0)).norm() < 1e-12, "{p}");
        }
        // The inverse direction.
        let s = tf_chain(&dynamic, &statics, "base_link", "world", false).expect("inverse");
        assert!(
            (s[2].2 .0 - Vector3::new(-2.0, 1.0, 0.0)).norm() < 1e-12,
            "{}",
            s[2].2 .0
        );
        // Unknown frames and missing chains are named.
        let e = tf_chain(&dynamic, &statics, "map", "base_link", false).expect_err("map");
        assert!(e.contains("no frame \"map\"") && e.contains("odom"), "{e}");
        let mut two = dynamic.clone();
        two.push((
            0,
            sp(11, "map", "base_link", [0.0; 3], [0.0, 0.0, 0.0, 1.0]),
        ));
        let e = tf_chain(&two, &statics, "world", "base_link", false).expect_err("parents");
        assert!(e.contains("two parents"), "{e}");
    }

    #[test]
    fn a_second_moving_link_is_interpolated_at_the_first_ones_stamps() {
        let id = [0.0, 0.0, 0.0, 1.0];
        let dynamic = vec![
            (0, sp(0, "map", "odom", [0.0, 0.0, 0.0], id)),
            (0, sp(10, "map", "odom", [0.0, 10.0, 0.0], id)),
            (0, sp(5, "odom", "base", [1.0, 0.0, 0.0], id)),
            (0, sp(20, "odom", "base", [2.0, 0.0, 0.0], id)),
        ];
        let s = tf_chain(&dynamic, &[], "map", "base", false).expect("chain");
        // Stamps 0 (base not yet published), 5, 10 (base interpolated), 20 (odom past its span).
        let stamps: Vec<f64> = s.iter().map(|x| x.0).collect();
        assert_eq!(stamps, vec![5.0, 10.0]);
        assert!((s[0].2 .0 - Vector3::new(1.0, 5.0, 0.0)).norm() < 1e-12);
        assert!((s[1].2 .0 - Vector3::new(1.0 + 5.0 / 15.0, 10.0, 0.0)).norm() < 1e-12);
    }
}
