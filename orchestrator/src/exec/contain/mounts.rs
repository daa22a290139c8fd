//! Where the cgroup hierarchies are mounted and where a process sits in
//! them, from `/proc/self/mountinfo` and `/proc/<pid>/cgroup`: a run's cgroup
//! is made under evalctl's own, and a container's is found from its init
//! process.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Where cgroup hierarchies are mounted and where evalctl sits in them.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CgroupMounts {
    /// The unified (v2) hierarchy: evalctl's own cgroup directory.
    pub v2: Option<PathBuf>,
    /// v1 controller name → evalctl's own cgroup directory in that hierarchy.
    pub v1: BTreeMap<String, PathBuf>,
}

impl CgroupMounts {
    /// From `/proc/self/mountinfo` and `/proc/self/cgroup`.
    pub fn of_self() -> CgroupMounts {
        let mountinfo = std::fs::read_to_string("/proc/self/mountinfo").unwrap_or_default();
        let cgroup = std::fs::read_to_string("/proc/self/cgroup").unwrap_or_default();
        CgroupMounts::parse(&mountinfo, &cgroup)
    }

    pub fn parse(mountinfo: &str, cgroup: &str) -> CgroupMounts {
        // Own path per hierarchy: "4:memory:/a/b", "0::/a" (v2).
        let mut own_v1: Vec<(Vec<String>, String)> = Vec::new();
        let mut own_v2: Option<String> = None;
        for line in cgroup.lines() {
            let mut it = line.splitn(3, ':');
            let (Some(id), Some(ctl), Some(path)) = (it.next(), it.next(), it.next()) else {
                continue;
            };
            if id == "0" && ctl.is_empty() {
                own_v2 = Some(path.to_string());
            } else {
                own_v1.push((
                    ctl.split(',').map(str::to_string).collect(),
                    path.to_string(),
                ));
            }
        }
        let mut out = CgroupMounts {
            v2: None,
            v1: BTreeMap::new(),
        };
        for line in mountinfo.lines() {
            // id parent maj:min root mountpoint opts [optional…] - fstype source superopts
            let Some((left, right)) = line.split_once(" - ") else {
                continue;
            };
            let l: Vec<&str> = left.split(' ').collect();
            let r: Vec<&str> = right.split(' ').collect();
            if l.len() < 5 || r.len() < 3 {
                continue;
            }
            let (root, mountpoint) = (l[3], unescape_mount(l[4]));
            let inside = |own: &str| -> Option<PathBuf> {
                let rel = if root == "/" {
                    own
                } else {
                    own.strip_prefix(root)?
                };
                Some(Path::new(&mountpoint).join(rel.trim_start_matches('/')))
            };
            match r[0] {
                "cgroup2" => {
                    if let Some(own) = &own_v2 {
                        out.v2 = inside(own).or(out.v2);
                    }
                }
                "cgroup" => {
                    for opt in r[2].split(',') {
                        if let Some((_, own)) = own_v1
                            .iter()
                            .find(|(ctls, _)| ctls.iter().any(|c| c == opt))
                        {
                            if let Some(dir) = inside(own) {
                                out.v1.insert(opt.to_string(), dir);
                            }
                        }
                    }
                }
                _ => {}
            }
        }
        out
    }
}

/// mountinfo escapes space, tab, newline and backslash as octal.
fn unescape_mount(s: &str) -> String {
    s.replace("\\040", " ")
        .replace("\\011", "\t")
        .replace("\\012", "\n")
        .replace("\\134", "\\")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mounts_and_own_paths() {
        let mountinfo = "\
32 23 0:29 / /sys/fs/cgroup rw,relatime - tmpfs tmpfs rw,mode=755
36 32 0:33 / /sys/fs/cgroup/memory rw,relatime - cgroup cgroup rw,memory
38 32 0:35 / /sys/fs/cgroup/freezer rw,relatime - cgroup cgroup rw,freezer
40 32 0:37 /outer /sys/fs/cgroup/pids rw,relatime - cgroup cgroup rw,pids
33 32 0:30 / /sys/fs/cgroup/cpu,cpuacct rw,relatime - cgroup cgroup rw,cpu,cpuacct
42 32 0:39 / /sys/fs/cgroup/unified rw,relatime - cgroup2 cgroup2 rw
";
        let cgroup = "\
8:pids:/outer/job
6:freezer:/
4:memory:/process_api/f6af
1:cpu,cpuacct:/x
0::/
";
        let m = CgroupMounts::parse(mountinfo, cgroup);
        assert_eq!(m.v2.as_deref(), Some(Path::new("/sys/fs/cgroup/unified")));
        assert_eq!(
            m.v1["memory"],
            PathBuf::from("/sys/fs/cgroup/memory/process_api/f6af")
        );
        assert_eq!(m.v1["freezer"], PathBuf::from("/sys/fs/cgroup/freezer"));
        // The mount's root is stripped from the own path.
        assert_eq!(m.v1["pids"], PathBuf::from("/sys/fs/cgroup/pids/job"));
        assert_eq!(
            m.v1["cpuacct"],
            PathBuf::from("/sys/fs/cgroup/cpu,cpuacct/x")
        );
        // No cgroup2 line for us: no v2.
        let m = CgroupMounts::parse(mountinfo, "4:memory:/\n");
        assert_eq!(m.v2, None);
        assert!(!m.v1.contains_key("pids"));
    }
}
