//! Containment of a local run: every process a runner starts belongs to the
//! run, whatever session or process group it moves to (`setsid`, a double
//! fork), so the ladder, the straggler kill and the memory measure reach all
//! of them.
//!
//! Two ways, chosen per run by [`ContainmentDecision::decide`]:
//!
//! - **A cgroup of its own** (`cgroup-v2` where the unified hierarchy has the
//!   memory and pids controllers, else `cgroup-v1` where the v1 memory,
//!   pids and freezer hierarchies are mounted; both need the right to create
//!   cgroups, i.e. root or a delegated subtree). The cgroup is made under the
//!   cgroup evalctl itself is in (so a Slurm job's or a container's limits
//!   still bound the run), named `evalctl-<evalctl pid>-<its start time>-<n>`
//!   (the cgroups of an evalctl that died without removing them are emptied
//!   with SIGKILL and removed by the next evalctl); the runner joins
//!   it between fork and exec (it writes `0` to `cgroup.procs`), so its first
//!   instruction already runs inside, and everything it forks inherits it —
//!   no process can leave a cgroup on its own. The kernel enforces
//!   `limits.memory` (`memory.limit_in_bytes` + `memory.memsw.limit_in_bytes`
//!   / `memory.max` + `memory.swap.max = 0`: no escape into swap) and
//!   `limits.pids` (`pids.max`). The members are `cgroup.procs`; the ladder
//!   freezes the cgroup, signals every member and thaws it (v2's SIGKILL is
//!   one write to `cgroup.kill`), so nothing forks between listing and
//!   signalling. Memory is the cgroup's charge (`memory.usage_in_bytes` /
//!   `memory.current`: resident memory + page cache of the run), the peak is
//!   the kernel's (`memory.max_usage_in_bytes` / `memory.peak`), and an OOM
//!   kill by the kernel (`oom_kill` in `memory.oom_control` /
//!   `memory.events`) stops the whole run at once (v2 also sets
//!   `memory.oom.group`). The cgroup is removed when the run has ended.
//! - **`subreaper`** when no cgroup can be made (not root, no controller,
//!   v2 without delegation) or `EVALCTL_CONTAINMENT=subreaper`: evalctl and
//!   the runner both become child subreapers (`PR_SET_CHILD_SUBREAPER`;
//!   evalctl's is set once, the runner's between fork and exec, kept across
//!   exec), so an orphaned descendant re-parents to the runner while it lives
//!   and to evalctl after, never to init. The run's members are found in a
//!   `/proc` scan: the runner, its process group, every known member's
//!   children (by `ppid`, repeatedly; a member stays known by pid + start
//!   time wherever it moves), and every child of evalctl whose environment
//!   carries this run's `EVALCTL_RUN_KEY`. The ladder signals the group and
//!   every member; SIGKILL is repeated over fresh scans until no member is
//!   left. Memory is the sum of the members' RSS (sampled), and the limit is
//!   enforced by evalctl from those samples. Limits: a process that
//!   clears its environment *and* is orphaned in the last scan interval before
//!   the runner exits is not seen; `limits.pids` is not enforced.
//!
//! **Reaping.** evalctl reaps only processes it knows are a run's members (by
//! pid and start time) and that are its own zombie children — never with
//! `waitpid(-1)` — so the statuses of children other code waits for
//! (`std::process::Child`, the runner leader's pidfd) are never taken.
//! An orphan adopted by evalctl that no run claims stays a zombie until
//! evalctl exits.
//!
//! The parts: [`decision`] (what `EVALCTL_CONTAINMENT` asks for and what a
//! run gets), [`cgroup`] (a run's cgroup: creation under evalctl's own,
//! limits, freeze-then-signal, removal, the sweep of dead evalctls' cgroups),
//! [`mounts`] (where the cgroup hierarchies are and where a process sits in
//! them), [`proc`] (the `/proc` process table), [`tree`] (a run's processes:
//! its members, their memory and CPU, reaping and signalling them), and
//! [`child`] (what the runner does between fork and exec). This file only
//! names them; none of them imports it.

pub mod cgroup;
pub mod child;
pub mod decision;
pub mod mounts;
pub mod proc;
pub mod tree;

pub use crate::store::Containment;
pub use cgroup::{Cgroup, CgroupLimits};
pub use child::{join_in_child, raw_fds};
pub use decision::{Choice, ContainmentDecision, CONTAINMENT_ENV};
pub use mounts::CgroupMounts;
pub use proc::{parse_stat, processes, processes_with_run_key, read_proc, ProcInfo};
pub use tree::{become_subreaper, Members, RunTree};
