//! What a run costs while it runs: CPU and memory of its whole tree or
//! container, sampled by `supervision::supervise` every [`PERIOD`] into a
//! [`Series`] (written to `extra/resources.csv` with run.json `resources` by
//! `exec::resources`), and what an engine measured of a finished run
//! ([`Measured`]: its final CPU times, read by the engine once every member
//! has ended — docs/runner-api.md "Cost and provenance"). Where each engine's
//! numbers come from is in `exec::accounting`.
//!
//! The sampler measures itself: the wall time spent taking samples is summed
//! ([`Series::cost`]) and recorded per run (`resources.samples.cost_s`), and
//! `evalctl bench sampling` (`exec::sampling_bench`) measures what it costs a
//! CPU-bound runner.

use std::time::{Duration, Instant};

use super::accounting::CpuTimes;

/// The sampling period of the time series (4 Hz).
pub const PERIOD: Duration = Duration::from_millis(250);

/// The most rows a series keeps; beyond, every second row is dropped and the
/// period doubles (a 250 ms series reaches this after ~35 hours).
pub const MAX_ROWS: usize = 1 << 19;

/// One look at a running run.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Usage {
    /// Cumulative CPU seconds so far.
    pub cpu_s: Option<f64>,
    /// Resident memory now, bytes.
    pub memory_bytes: Option<u64>,
}

/// One row of resources.csv.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Seconds since the runner started.
    pub elapsed_s: f64,
    pub cpu_s: Option<f64>,
    pub memory_bytes: Option<u64>,
}

/// The time series of one run.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    start: Instant,
    period: Duration,
    next: Instant,
    rows: Vec<Sample>,
    cost: Duration,
}

impl Series {
    pub fn new(start: Instant, period: Duration) -> Series {
        Series {
            start,
            period,
            next: start,
            rows: Vec::new(),
            cost: Duration::ZERO,
        }
    }

    /// Is a sample due at `now`?
    pub fn due(&self, now: Instant) -> bool {
        now >= self.next
    }

    /// Take one sample with `look` (timed: its cost is the sampler's).
    pub fn take(&mut self, look: impl FnOnce() -> Usage) {
        let t0 = Instant::now();
        let u = look();
        let cpu_s = match (u.cpu_s, self.rows.iter().rev().find_map(|r| r.cpu_s)) {
            // Cumulative: never below an earlier reading (see the module docs).
            (Some(c), Some(prev)) => Some(c.max(prev)),
            (c, _) => c,
        };
        self.rows.push(Sample {
            elapsed_s: t0.duration_since(self.start).as_secs_f64(),
            cpu_s,
            memory_bytes: u.memory_bytes,
        });
        if self.rows.len() >= MAX_ROWS {
            let kept: Vec<Sample> = self.rows.iter().step_by(2).copied().collect();
            self.rows = kept;
            self.period *= 2;
        }
        // The next sample is due one period after this one was due, so the
        // rows keep their rhythm; after a late tick they do not bunch up.
        self.next += self.period;
        if self.next <= t0 {
            self.next = t0 + self.period;
        }
        self.cost += t0.elapsed();
    }

    pub fn rows(&self) -> &[Sample] {
        &self.rows
    }

    pub fn period(&self) -> Duration {
        self.period
    }

    /// Wall time spent taking samples.
    pub fn cost(&self) -> Duration {
        self.cost
    }

    /// The highest CPU use between two consecutive rows, in cores.
    pub fn cpu_peak_cores(&self) -> Option<f64> {
        let mut peak: Option<f64> = None;
        for w in self.rows.windows(2) {
            if let (Some(a), Some(b)) = (w[0].cpu_s, w[1].cpu_s) {
                let dt = w[1].elapsed_s - w[0].elapsed_s;
                if dt > 0.0 {
                    let c = (b - a) / dt;
                    peak = Some(peak.map_or(c, |p: f64| p.max(c)));
                }
            }
        }
        peak
    }

    /// resources.csv: `elapsed_s,cpu_s,memory_bytes`, an empty field where a
    /// value was not measured.
    pub fn csv(&self) -> String {
        let mut s = String::from("elapsed_s,cpu_s,memory_bytes\n");
        for r in &self.rows {
            s.push_str(&format!("{:.3},", r.elapsed_s));
            if let Some(c) = r.cpu_s {
                s.push_str(&format!("{c:.6}"));
            }
            s.push(',');
            if let Some(m) = r.memory_bytes {
                s.push_str(&m.to_string());
            }
            s.push('\n');
        }
        s
    }
}

/// What an engine measured of a run, beside the peak memory.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Measured {
    /// Final CPU times of the whole run (`None`: not measured).
    pub cpu: Option<CpuTimes>,
    /// Where `cpu` and the peak memory come from, in words.
    pub source: Option<String>,
    /// The time series, when sampled.
    pub series: Option<Series>,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn series_rows_csv_and_peak_cores() {
        let t0 = Instant::now();
        let mut s = Series::new(t0, PERIOD);
        assert!(s.due(t0));
        let looks = [
            Usage {
                cpu_s: Some(0.0),
                memory_bytes: Some(1000),
            },
            Usage {
                cpu_s: Some(0.5),
                memory_bytes: None,
            },
            // A reading below the last one (subreaper: a member ended) is held.
            Usage {
                cpu_s: Some(0.4),
                memory_bytes: Some(3000),
            },
        ];
        for u in looks {
            s.take(|| u);
        }
        let cpu: Vec<Option<f64>> = s.rows().iter().map(|r| r.cpu_s).collect();
        assert_eq!(cpu, [Some(0.0), Some(0.5), Some(0.5)]);
        let csv = s.csv();
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines[0], "elapsed_s,cpu_s,memory_bytes");
        assert_eq!(lines.len(), 4);
        assert!(lines[1].ends_with(",0.000000,1000"), "{csv}");
        assert!(lines[2].ends_with(",0.500000,"), "{csv}");
        // Peak cores from hand-made rows: 0.5 s of CPU in 0.25 s = 2 cores.
        let mut s = Series::new(t0, PERIOD);
        s.rows = vec![
            Sample {
                elapsed_s: 0.0,
                cpu_s: Some(0.0),
                memory_bytes: None,
            },
            Sample {
                elapsed_s: 0.25,
                cpu_s: Some(0.5),
                memory_bytes: None,
            },
            Sample {
                elapsed_s: 0.75,
                cpu_s: Some(1.0),
                memory_bytes: None,
            },
        ];
        assert_eq!(s.cpu_peak_cores(), Some(2.0));
        assert_eq!(Series::new(t0, PERIOD).cpu_peak_cores(), None);
    }

    #[test]
    fn a_long_series_halves_its_rate_instead_of_growing() {
        let t0 = Instant::now();
        let mut s = Series::new(t0, PERIOD);
        for _ in 0..MAX_ROWS {
            s.take(Usage::default);
        }
        assert_eq!(s.rows().len(), MAX_ROWS / 2);
        assert_eq!(s.period(), PERIOD * 2);
    }
}
