//! A container's cgroup, found from its init process's `/proc/<pid>/cgroup`:
//! where its CPU and memory are accounted while it exists (the engine
//! removes it when the container ends).

use std::path::{Path, PathBuf};

use crate::exec::accounting::{cpu_v1, cpu_v2, read_text, CpuTimes};
use crate::exec::contain::CgroupMounts;

/// The cgroup directories of a process: where its CPU and memory are
/// accounted (v2: one directory; v1: the cpuacct and memory ones).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ProcessCgroup {
    pub cpu: Option<(bool, PathBuf)>,
    pub memory: Option<(bool, PathBuf)>,
}

impl ProcessCgroup {
    /// From `/proc/<pid>/cgroup` and evalctl's mount table; `v2` is true for
    /// a unified-hierarchy directory. On a hybrid host (v1 controllers plus an
    /// empty unified tree) the v1 directories are the ones with the numbers.
    pub fn of_pid(pid: u32) -> ProcessCgroup {
        let mountinfo = read_text(Path::new("/proc/self/mountinfo")).unwrap_or_default();
        let cgroup = read_text(Path::new(&format!("/proc/{pid}/cgroup"))).unwrap_or_default();
        let m = CgroupMounts::parse(&mountinfo, &cgroup);
        let v1_cpu = m.v1.get("cpuacct").cloned();
        let v1_mem = m.v1.get("memory").cloned();
        ProcessCgroup {
            cpu: v1_cpu
                .map(|d| (false, d))
                .or_else(|| m.v2.clone().map(|d| (true, d))),
            memory: v1_mem
                .map(|d| (false, d))
                .or_else(|| m.v2.map(|d| (true, d))),
        }
    }

    pub fn cpu_times(&self) -> Option<CpuTimes> {
        match &self.cpu {
            Some((true, d)) => cpu_v2(d),
            Some((false, d)) => cpu_v1(d),
            None => None,
        }
    }

    /// Current memory charge, bytes.
    pub fn memory_current(&self) -> Option<u64> {
        let (v2, d) = self.memory.as_ref()?;
        let f = if *v2 {
            "memory.current"
        } else {
            "memory.usage_in_bytes"
        };
        read_text(&d.join(f))?.trim().parse().ok()
    }

    /// The kernel's peak of the charge, bytes.
    pub fn memory_peak(&self) -> Option<u64> {
        let (v2, d) = self.memory.as_ref()?;
        let f = if *v2 {
            "memory.peak"
        } else {
            "memory.max_usage_in_bytes"
        };
        read_text(&d.join(f))?.trim().parse().ok()
    }
}
