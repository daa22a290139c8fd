//! The signal ladder: how every executor stops work (docs/design.md, "The signal ladder").
//!
//! A ladder is a list of rungs, each a signal and a grace period: send the
//! signal, wait up to the grace period for the run to end, climb to the next
//! rung. The default is `SIGINT 2 s → SIGTERM 5 s → SIGKILL 2 s`: SIGINT first
//! because SLAM systems (ORB-SLAM and friends) save their trajectory on Ctrl-C,
//! SIGTERM for well-behaved daemons, SIGKILL because it cannot be ignored. The
//! grace of the last rung is how long we wait for the kernel (or dockerd) to
//! reap the process after SIGKILL before reporting it as not stopped.
//!
//! The ladder is engine-neutral: [`SignalLadder::climb`] drives any
//! [`LadderTarget`] — a run's whole process tree for `local` (its cgroup, or its
//! tracked members: see [`crate::exec::contain`]), a container for `docker` (the kill API). It is used on a timeout, on the idle watchdog, and
//! when evalctl itself is interrupted (see [`crate::exec::supervise`]).
//!
//! In `algorithms.yaml` a ladder is written as a list:
//!
//! ```yaml
//! ladder:
//!   - { signal: SIGINT, grace: 2 }
//!   - { signal: SIGTERM, grace: 5 }
//!   - { signal: SIGKILL, grace: 2 }
//! ```

use std::fmt;
use std::str::FromStr;
use std::time::{Duration, Instant};

use chrono::{DateTime, Utc};
use nix::sys::signal::Signal;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// A POSIX signal by name, as written in `algorithms.yaml` and `run.json`
/// (`"SIGINT"`; `"INT"` and lower case are accepted on input).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct SignalName(pub Signal);

impl SignalName {
    /// The conventional name, e.g. `"SIGTERM"`.
    pub fn as_str(&self) -> &'static str {
        self.0.as_str()
    }

    /// The signal number (for engines that take a number, e.g. `kill -s`).
    pub fn number(&self) -> i32 {
        self.0 as i32
    }
}

impl fmt::Display for SignalName {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl FromStr for SignalName {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        let up = s.trim().to_ascii_uppercase();
        let full = if up.starts_with("SIG") {
            up
        } else {
            format!("SIG{up}")
        };
        Signal::from_str(&full).map(SignalName).map_err(|_| {
            format!("unknown signal {s:?} (expected a name such as SIGINT, SIGTERM, SIGKILL)")
        })
    }
}

impl Serialize for SignalName {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.as_str())
    }
}

impl<'de> Deserialize<'de> for SignalName {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let s = String::deserialize(d)?;
        s.parse().map_err(serde::de::Error::custom)
    }
}

/// One rung: a signal, then up to `grace` seconds of waiting for the run to end.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rung {
    pub signal: SignalName,
    /// Seconds to wait after sending `signal` before climbing further.
    #[serde(default = "default_grace")]
    pub grace: f64,
}

fn default_grace() -> f64 {
    2.0
}

/// The ladder: rungs climbed in order. Serialized as a plain list.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(transparent)]
pub struct SignalLadder {
    pub rungs: Vec<Rung>,
}

impl Default for SignalLadder {
    /// `SIGINT 2 s → SIGTERM 5 s → SIGKILL (2 s to reap)`.
    fn default() -> Self {
        SignalLadder {
            rungs: vec![
                Rung {
                    signal: SignalName(Signal::SIGINT),
                    grace: 2.0,
                },
                Rung {
                    signal: SignalName(Signal::SIGTERM),
                    grace: 5.0,
                },
                Rung {
                    signal: SignalName(Signal::SIGKILL),
                    grace: 2.0,
                },
            ],
        }
    }
}

impl SignalLadder {
    /// Check the ladder can always stop a run: non-empty, finite non-negative
    /// graces, and SIGKILL as the last rung (the only signal nothing can ignore).
    pub fn validate(&self) -> Result<(), String> {
        let last = self.rungs.last().ok_or_else(|| {
            "the ladder has no rung; give at least [{ signal: SIGKILL }]".to_string()
        })?;
        if last.signal.0 != Signal::SIGKILL {
            return Err(format!(
                "the last rung of a ladder must be SIGKILL (it is {}), otherwise a runner that ignores it never stops",
                last.signal
            ));
        }
        for r in &self.rungs {
            if !r.grace.is_finite() || r.grace < 0.0 {
                return Err(format!(
                    "grace of {} must be a non-negative number of seconds, not {}",
                    r.signal, r.grace
                ));
            }
        }
        Ok(())
    }

    /// Sum of all grace periods: the longest a climb can take.
    pub fn total_grace(&self) -> Duration {
        Duration::from_secs_f64(self.rungs.iter().map(|r| r.grace.max(0.0)).sum::<f64>())
    }

    /// Climb the ladder on `target` until it ends or the rungs run out.
    ///
    /// Each rung: send the signal (a target that is already gone ends the climb
    /// as stopped), then wait up to the grace period. Returns the signals sent,
    /// with their times, and whether the target ended.
    pub fn climb(&self, target: &mut dyn LadderTarget) -> Climb {
        let start = Instant::now();
        let mut sent = Vec::new();
        for rung in &self.rungs {
            match target.signal(rung.signal.0) {
                Ok(true) => sent.push(SignalSent {
                    signal: rung.signal,
                    at: Utc::now(),
                    after_s: start.elapsed().as_secs_f64(),
                }),
                // Nothing left to signal: the run ended between two checks.
                Ok(false) => {
                    return Climb {
                        sent,
                        stopped: true,
                    }
                }
                // Could not signal (permission, engine error): still wait the
                // grace, the next rung may work.
                Err(_) => {}
            }
            if target.wait_stopped(Duration::from_secs_f64(rung.grace.max(0.0))) {
                return Climb {
                    sent,
                    stopped: true,
                };
            }
        }
        Climb {
            sent,
            stopped: false,
        }
    }
}

/// Something the ladder can stop: a process group, a container.
pub trait LadderTarget {
    /// Send `signal` to the whole run (every process of it). `Ok(false)` when
    /// nothing is left to signal (the run already ended).
    fn signal(&mut self, signal: Signal) -> std::io::Result<bool>;
    /// Wait up to `timeout` for the run to end; true when it has ended.
    fn wait_stopped(&mut self, timeout: Duration) -> bool;
}

/// One signal the ladder sent (recorded in run.json, `signals_sent`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SignalSent {
    pub signal: SignalName,
    /// Wall-clock time it was sent.
    pub at: DateTime<Utc>,
    /// Seconds since the ladder started climbing.
    pub after_s: f64,
}

/// The result of [`SignalLadder::climb`].
#[derive(Debug, Clone, PartialEq)]
pub struct Climb {
    pub sent: Vec<SignalSent>,
    /// True when the target ended during the climb.
    pub stopped: bool,
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A fake target that ends after receiving a given signal.
    struct Stubborn {
        dies_on: Signal,
        received: Vec<Signal>,
        dead: bool,
    }

    impl LadderTarget for Stubborn {
        fn signal(&mut self, signal: Signal) -> std::io::Result<bool> {
            if self.dead {
                return Ok(false);
            }
            self.received.push(signal);
            if signal == self.dies_on {
                self.dead = true;
            }
            Ok(true)
        }
        fn wait_stopped(&mut self, _timeout: Duration) -> bool {
            self.dead
        }
    }

    #[test]
    fn climbs_until_the_target_stops() {
        let ladder = SignalLadder::default();
        let mut t = Stubborn {
            dies_on: Signal::SIGTERM,
            received: vec![],
            dead: false,
        };
        let c = ladder.climb(&mut t);
        assert!(c.stopped);
        assert_eq!(t.received, vec![Signal::SIGINT, Signal::SIGTERM]);
        assert_eq!(c.sent.len(), 2);
        assert_eq!(c.sent[1].signal.as_str(), "SIGTERM");
    }
}
