//! Hosts that cannot be reached at all, remembered for the rest of a batch.
//!
//! A name that does not resolve, or a host that refuses the TCP connection,
//! will not answer the next file either: after its first such failure the
//! host is marked (one line says so) and every later download of the batch
//! skips its mirrors instead of retrying them with back-off. Transient
//! errors — resets, stalls, timeouts, 5xx — are not marked: they keep the
//! per-file retries of [`super::download`].
//!
//! The registry lives in [`super::options::FetchOptions::hosts`] (an `Arc`), so every
//! clone of the options of one batch shares it.

use std::collections::BTreeMap;
use std::fmt;
use std::sync::Mutex;

/// Why a host cannot be reached.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Problem {
    /// The name does not resolve (DNS).
    DoesNotResolve,
    /// The TCP connection is refused (nothing listens on the port).
    RefusesConnections,
}

impl Problem {
    /// "does not resolve" / "refuses connections" (for one host).
    pub fn singular(self) -> &'static str {
        match self {
            Problem::DoesNotResolve => "does not resolve",
            Problem::RefusesConnections => "refuses connections",
        }
    }
    /// "do not resolve" / "refuse connections" (for several hosts).
    pub fn plural(self) -> &'static str {
        match self {
            Problem::DoesNotResolve => "do not resolve",
            Problem::RefusesConnections => "refuse connections",
        }
    }
}

/// A host marked unreachable: the name (for DNS) or `host:port` (for a
/// refused connection: another port of the same host may well answer).
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Unreachable {
    pub host: String,
    pub problem: Problem,
}

impl fmt::Display for Unreachable {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} {}", self.host, self.problem.singular())
    }
}

/// The hosts of one batch found unreachable so far.
#[derive(Debug, Default)]
pub struct Hosts {
    marked: Mutex<BTreeMap<String, Unreachable>>,
}

/// The registry key of `url` for `problem`.
fn key(url: &str, problem: Problem) -> Option<String> {
    let u = reqwest::Url::parse(url).ok()?;
    let host = u.host_str()?.to_string();
    Some(match problem {
        Problem::DoesNotResolve => host,
        Problem::RefusesConnections => format!("{host}:{}", u.port_or_known_default()?),
    })
}

impl Hosts {
    /// Is the host of `url` marked unreachable?
    pub fn check(&self, url: &str) -> Option<Unreachable> {
        let m = self.marked.lock().ok()?;
        [Problem::DoesNotResolve, Problem::RefusesConnections]
            .into_iter()
            .filter_map(|p| key(url, p))
            .find_map(|k| m.get(&k).cloned())
    }

    /// Mark the host of `url`; returns it when it was not marked before (the
    /// caller then says so, once).
    pub fn mark(&self, url: &str, problem: Problem) -> Option<Unreachable> {
        let k = key(url, problem)?;
        let mut m = self.marked.lock().ok()?;
        if m.contains_key(&k) {
            return None;
        }
        let u = Unreachable {
            host: k.clone(),
            problem,
        };
        m.insert(k, u.clone());
        Some(u)
    }
}

/// Is this request error a host that cannot be reached at all (as opposed to a
/// transient failure worth retrying)?
pub fn classify(e: &reqwest::Error) -> Option<Problem> {
    if !e.is_connect() {
        return None;
    }
    let mut cur: Option<&(dyn std::error::Error + 'static)> = Some(e);
    let mut text = String::new();
    while let Some(c) = cur {
        if let Some(io) = c.downcast_ref::<std::io::Error>() {
            if io.kind() == std::io::ErrorKind::ConnectionRefused {
                return Some(Problem::RefusesConnections);
            }
        }
        text.push_str(&c.to_string());
        text.push('\n');
        cur = c.source();
    }
    // hyper-util's resolver error ("dns error: failed to lookup address
    // information: Name or service not known", from getaddrinfo(3)).
    let t = text.to_ascii_lowercase();
    if t.contains("dns error") || t.contains("failed to lookup address") {
        return Some(Problem::DoesNotResolve);
    }
    if t.contains("connection refused") {
        return Some(Problem::RefusesConnections);
    }
    None
}

/// "a, b do not resolve; c refuses connections" for a set of hosts.
pub fn describe(hosts: &[Unreachable]) -> String {
    let mut by: BTreeMap<Problem, Vec<&str>> = BTreeMap::new();
    for h in hosts {
        let v = by.entry(h.problem).or_default();
        if !v.contains(&h.host.as_str()) {
            v.push(&h.host);
        }
    }
    by.into_iter()
        .map(|(p, mut hs)| {
            hs.sort();
            let verb = if hs.len() == 1 {
                p.singular()
            } else {
                p.plural()
            };
            format!("{} {verb}", hs.join(", "))
        })
        .collect::<Vec<_>>()
        .join("; ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn refused_is_per_port_and_dns_per_name() {
        let h = Hosts::default();
        assert!(h
            .mark("http://127.0.0.1:9/a", Problem::RefusesConnections)
            .is_some());
        assert!(h
            .mark("http://127.0.0.1:9/b", Problem::RefusesConnections)
            .is_none());
        assert!(h.check("http://127.0.0.1:9/c").is_some());
        assert!(h.check("http://127.0.0.1:10/c").is_none());
        h.mark("https://x.invalid/a", Problem::DoesNotResolve);
        assert_eq!(
            h.check("http://x.invalid:8080/z").map(|u| u.host),
            Some("x.invalid".to_string())
        );
        let d = describe(&[
            Unreachable {
                host: "b.invalid".into(),
                problem: Problem::DoesNotResolve,
            },
            Unreachable {
                host: "a.invalid".into(),
                problem: Problem::DoesNotResolve,
            },
            Unreachable {
                host: "127.0.0.1:9".into(),
                problem: Problem::RefusesConnections,
            },
        ]);
        assert_eq!(
            d,
            "a.invalid, b.invalid do not resolve; 127.0.0.1:9 refuses connections"
        );
    }
}
