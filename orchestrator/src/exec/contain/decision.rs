//! How one run is contained: what `EVALCTL_CONTAINMENT` asks for
//! ([`Choice`]) and what the run gets before its runner starts
//! ([`ContainmentDecision`]: a cgroup of its own, else subreaper tracking
//! with the reason no cgroup was made).

use super::cgroup::{Cgroup, CgroupLimits};
use super::mounts::CgroupMounts;
use crate::store::Containment;

/// `EVALCTL_CONTAINMENT`: `auto` (default: a cgroup where possible, else
/// subreaper), `cgroup` (a cgroup or the run fails to start), `subreaper`.
pub const CONTAINMENT_ENV: &str = "EVALCTL_CONTAINMENT";

/// What `EVALCTL_CONTAINMENT` asks for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Choice {
    Auto,
    Cgroup,
    Subreaper,
}

impl Choice {
    pub fn from_env() -> Result<Choice, String> {
        match std::env::var(CONTAINMENT_ENV).as_deref().map(str::trim) {
            Err(_) | Ok("") | Ok("auto") => Ok(Choice::Auto),
            Ok("cgroup") => Ok(Choice::Cgroup),
            Ok("subreaper") => Ok(Choice::Subreaper),
            Ok(other) => Err(format!(
                "{CONTAINMENT_ENV}={other:?} is not one of auto, cgroup, subreaper"
            )),
        }
    }
}

/// How a run is contained, decided before its runner starts.
pub enum ContainmentDecision {
    Cgroup(Cgroup),
    /// With why no cgroup was made (`None`: asked for by `EVALCTL_CONTAINMENT`).
    Subreaper(Option<String>),
}

impl ContainmentDecision {
    /// Decide how to contain a run with these limits.
    pub fn decide(choice: Choice, limits: CgroupLimits) -> Result<ContainmentDecision, String> {
        if choice == Choice::Subreaper {
            return Ok(ContainmentDecision::Subreaper(None));
        }
        match Cgroup::create(&CgroupMounts::of_self(), limits) {
            Ok(c) => Ok(ContainmentDecision::Cgroup(c)),
            Err(e) if choice == Choice::Cgroup => Err(format!(
                "{CONTAINMENT_ENV}=cgroup but no cgroup can be made: {e}"
            )),
            Err(e) => Ok(ContainmentDecision::Subreaper(Some(e))),
        }
    }

    pub fn containment(&self) -> Containment {
        match self {
            ContainmentDecision::Cgroup(c) => c.version,
            ContainmentDecision::Subreaper(_) => Containment::Subreaper,
        }
    }
}
