//! A run's sampled resource use over time: `<run dir>/extra/resources.csv`
//! (header `elapsed_s,cpu_s,memory_bytes`: seconds since the run started, the
//! cumulative CPU seconds of the run's whole tree, its resident bytes; one row
//! per sampling period), read for the run page's memory and CPU charts.
//!
//! The file lies under a folder the run (a container) could write: it is
//! untrusted. It is opened without following a symbolic link and only when it
//! is a regular file (a FIFO would block the report), read up to
//! [`MAX_BYTES`], and every row must hold three finite, non-negative numbers
//! with `elapsed_s` strictly increasing. A file that breaks a rule is not
//! drawn: the run page says which file, which line and what is wrong.
//!
//! CPU use in cores over an interval is Δcpu_s / Δelapsed_s, placed at the
//! interval's middle. An interval over which the cumulative CPU time goes
//! down (a process of the tree ended and took its time with it, when the tree
//! is tracked through /proc) has no rate: the line breaks there rather than
//! showing a made-up value.

use std::io::Read;
use std::path::{Path, PathBuf};

/// The header line the sampler writes.
pub const HEADER: &str = "elapsed_s,cpu_s,memory_bytes";

/// The largest resources.csv read: 32 MiB, about a million rows (a day and a
/// half at 8 Hz).
pub const MAX_BYTES: u64 = 32 << 20;

/// The sampled series of one run (one entry per row).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Series {
    pub elapsed_s: Vec<f64>,
    pub cpu_s: Vec<f64>,
    pub memory_bytes: Vec<f64>,
}

/// Why a resources.csv is not drawn: the file, the line (1-based; None for
/// the file as a whole) and the fault.
#[derive(Debug, Clone, PartialEq)]
pub struct SeriesError {
    pub path: PathBuf,
    pub line: Option<usize>,
    pub message: String,
}

impl std::fmt::Display for SeriesError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.line {
            Some(l) => write!(f, "{}, line {l}: {}", self.path.display(), self.message),
            None => write!(f, "{}: {}", self.path.display(), self.message),
        }
    }
}

impl Series {
    /// Read `<run_dir>/extra/resources.csv`: `Ok(None)` when there is none.
    pub fn read(run_dir: &Path) -> Result<Option<Series>, SeriesError> {
        let path = run_dir
            .join(crate::store::EXTRA_DIR)
            .join(crate::store::resources::RESOURCES_CSV);
        let fail = |line: Option<usize>, message: String| SeriesError {
            path: path.clone(),
            line,
            message,
        };
        let bytes = match read_bounded(&path) {
            Ok(Some(b)) => b,
            Ok(None) => return Ok(None),
            Err(m) => return Err(fail(None, m)),
        };
        Series::parse(&bytes)
            .map(Some)
            .map_err(|(line, m)| fail(Some(line), m))
    }

    /// Parse the bytes of a resources.csv. `Err((line, fault))`.
    pub fn parse(bytes: &[u8]) -> Result<Series, (usize, String)> {
        let mut s = Series::default();
        let mut header = false;
        for (i, raw) in bytes.split(|&b| b == b'\n').enumerate() {
            let n = i + 1;
            let line =
                std::str::from_utf8(raw).map_err(|_| (n, "is not UTF-8 text".to_string()))?;
            let line = line.strip_suffix('\r').unwrap_or(line);
            if line.trim().is_empty() {
                continue;
            }
            if !header {
                if line.trim() != HEADER {
                    return Err((
                        n,
                        format!(
                            "the header is {:?}; expected {HEADER:?}",
                            shorten(line.trim())
                        ),
                    ));
                }
                header = true;
                continue;
            }
            let fields: Vec<&str> = line.split(',').map(str::trim).collect();
            if fields.len() != 3 {
                return Err((n, format!("{} fields; expected 3 ({HEADER})", fields.len())));
            }
            let mut v = [0.0; 3];
            for (k, (f, name)) in fields.iter().zip(HEADER.split(',')).enumerate() {
                let x: f64 = f
                    .parse()
                    .map_err(|_| (n, format!("{name} {:?} is not a number", shorten(f))))?;
                if !x.is_finite() || x < 0.0 {
                    return Err((n, format!("{name} {x} is not a finite non-negative number")));
                }
                v[k] = x;
            }
            if let Some(&prev) = s.elapsed_s.last() {
                if v[0] <= prev {
                    return Err((
                        n,
                        format!(
                            "elapsed_s {} does not come after the previous row's {prev}: the time must increase",
                            v[0]
                        ),
                    ));
                }
            }
            s.elapsed_s.push(v[0]);
            s.cpu_s.push(v[1]);
            s.memory_bytes.push(v[2]);
        }
        if !header {
            return Err((
                1,
                format!("the file is empty; expected the header {HEADER:?}"),
            ));
        }
        Ok(s)
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.elapsed_s.len()
    }

    pub fn is_empty(&self) -> bool {
        self.elapsed_s.is_empty()
    }

    /// CPU use in cores per interval, at the interval's middle: (time, cores),
    /// None where the cumulative CPU time went down.
    pub fn cpu_cores(&self) -> Vec<(f64, Option<f64>)> {
        (1..self.len())
            .map(|i| {
                let dt = self.elapsed_s[i] - self.elapsed_s[i - 1];
                let dc = self.cpu_s[i] - self.cpu_s[i - 1];
                let mid = 0.5 * (self.elapsed_s[i] + self.elapsed_s[i - 1]);
                (mid, (dc >= 0.0).then_some(dc / dt))
            })
            .collect()
    }

    /// At most about `max_rows` rows for drawing: the first row, then every
    /// k-th. Each kept row keeps its own time and cumulative CPU (so the CPU
    /// rate between kept rows is the mean over the rows in between) and takes
    /// the largest memory of the rows since the previous kept one (so no peak
    /// is lost). The series itself when it is short enough.
    pub fn decimated(&self, max_rows: usize) -> (Series, usize) {
        let n = self.len();
        if n <= max_rows.max(2) {
            return (self.clone(), 1);
        }
        let k = (n - 1).div_ceil(max_rows.max(2) - 1);
        let mut out = Series::default();
        let mut keep = |i: usize, mem: f64| {
            out.elapsed_s.push(self.elapsed_s[i]);
            out.cpu_s.push(self.cpu_s[i]);
            out.memory_bytes.push(mem);
        };
        keep(0, self.memory_bytes[0]);
        let mut from = 1;
        while from < n {
            let to = (from + k).min(n);
            let mem = self.memory_bytes[from..to]
                .iter()
                .copied()
                .fold(f64::NEG_INFINITY, f64::max);
            keep(to - 1, mem);
            from = to;
        }
        (out, k)
    }

    /// CPU time over the whole series divided by its duration: the mean
    /// number of cores busy (None for fewer than two rows).
    pub fn mean_cores(&self) -> Option<f64> {
        let n = self.len();
        (n >= 2).then(|| {
            (self.cpu_s[n - 1] - self.cpu_s[0]) / (self.elapsed_s[n - 1] - self.elapsed_s[0])
        })
    }

    /// The largest resident memory sampled, bytes.
    pub fn peak_memory_bytes(&self) -> Option<f64> {
        self.memory_bytes.iter().copied().reduce(f64::max)
    }

    /// The largest CPU use over one interval, cores.
    pub fn peak_cores(&self) -> Option<f64> {
        self.cpu_cores()
            .into_iter()
            .filter_map(|(_, c)| c)
            .reduce(f64::max)
    }
}

/// The first 48 characters of a text for an error message.
fn shorten(s: &str) -> String {
    let mut o: String = s.chars().take(48).collect();
    if o.len() < s.len() {
        o.push('…');
    }
    o
}

/// The bytes of `path` when it is a regular file of at most [`MAX_BYTES`]
/// (opened without following a symbolic link, non-blocking so a FIFO cannot
/// stall the report); `Ok(None)` when it does not exist.
fn read_bounded(path: &Path) -> Result<Option<Vec<u8>>, String> {
    use std::os::unix::fs::OpenOptionsExt;
    let file = match std::fs::OpenOptions::new()
        .read(true)
        .custom_flags(libc::O_NOFOLLOW | libc::O_NONBLOCK)
        .open(path)
    {
        Ok(f) => f,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) if e.raw_os_error() == Some(libc::ELOOP) => {
            return Err("is a symbolic link; the sampler writes a regular file".into())
        }
        Err(e) => return Err(format!("cannot be opened: {e}")),
    };
    let meta = file
        .metadata()
        .map_err(|e| format!("cannot be read: {e}"))?;
    if !meta.is_file() {
        return Err("is not a regular file".into());
    }
    if meta.len() > MAX_BYTES {
        return Err(format!(
            "is {} bytes, more than the {} MiB evalctl reads of a resource series",
            meta.len(),
            MAX_BYTES >> 20
        ));
    }
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    file.take(MAX_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| format!("cannot be read: {e}"))?;
    if bytes.len() as u64 > MAX_BYTES {
        return Err(format!(
            "grew beyond the {} MiB evalctl reads of a resource series",
            MAX_BYTES >> 20
        ));
    }
    Ok(Some(bytes))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run_dir_with(bytes: &[u8]) -> tempfile::TempDir {
        let d = tempfile::tempdir().expect("tmp");
        std::fs::create_dir_all(d.path().join("extra")).expect("mkdir");
        std::fs::write(d.path().join("extra/resources.csv"), bytes).expect("write");
        d
    }

    #[test]
    fn a_good_file_gives_memory_and_cpu_in_cores() {
        let text = "elapsed_s,cpu_s,memory_bytes\n0.0,0.0,1000\n0.5,0.25,3000\n1.0,1.25,2000\n1.5,1.0,2500\n";
        let d = run_dir_with(text.as_bytes());
        let s = Series::read(d.path()).expect("read").expect("some");
        assert_eq!(s.len(), 4);
        assert_eq!(s.memory_bytes, vec![1000.0, 3000.0, 2000.0, 2500.0]);
        // 0.25 s of CPU in 0.5 s: half a core; then 1 s in 0.5 s: two cores;
        // then the CPU time went down: no rate.
        assert_eq!(
            s.cpu_cores(),
            vec![(0.25, Some(0.5)), (0.75, Some(2.0)), (1.25, None)]
        );
        assert_eq!(s.peak_memory_bytes(), Some(3000.0));
        assert_eq!(s.peak_cores(), Some(2.0));
        // CRLF line ends and a missing final newline are fine.
        let s2 = Series::parse(b"elapsed_s,cpu_s,memory_bytes\r\n0,0,1\r\n1,1,2").expect("parse");
        assert_eq!(s2.elapsed_s, vec![0.0, 1.0]);
        assert_eq!(
            Series::read(tempfile::tempdir().expect("tmp").path()),
            Ok(None)
        );
    }

    #[test]
    fn decimation_keeps_peaks_and_mean_rates() {
        let mut s = Series::default();
        for i in 0..1001 {
            s.elapsed_s.push(i as f64 * 0.5);
            s.cpu_s
                .push(i as f64 * 0.25 + if i % 2 == 1 { 0.1 } else { 0.0 });
            s.memory_bytes
                .push(if i == 333 { 9e9 } else { 1e6 + i as f64 });
        }
        let (d, k) = s.decimated(101);
        assert_eq!(k, 10);
        assert_eq!(d.len(), 101);
        assert_eq!((d.elapsed_s[0], d.elapsed_s[100]), (0.0, 500.0));
        assert_eq!(d.peak_memory_bytes(), Some(9e9), "the peak survives");
        // Every kept interval spans ten samples of half a core on average.
        for (_, c) in d.cpu_cores() {
            assert!((c.expect("rate") - 0.5).abs() < 0.05);
        }
        assert_eq!(s.mean_cores(), Some(0.5));
        assert_eq!(s.decimated(5000).0, s);
    }

    #[test]
    fn a_hostile_file_is_refused_naming_the_line() {
        let h = "elapsed_s,cpu_s,memory_bytes\n";
        let cases: Vec<(String, usize, &str)> = vec![
            ("elapsed,cpu,mem\n0,0,1\n".into(), 1, "header"),
            ("".into(), 1, "empty"),
            (format!("{h}0,0,1\n0.5,NaN,1\n"), 3, "finite"),
            (format!("{h}0,0,1\n0.5,inf,1\n"), 3, "finite"),
            (format!("{h}0,0,1\n0.5,0.1,-4\n"), 3, "non-negative"),
            (
                format!("{h}0,0,1\n1,0.1,1\n0.5,0.2,1\n"),
                4,
                "must increase",
            ),
            (format!("{h}0,0,1\n0,0.1,1\n"), 3, "must increase"),
            (format!("{h}0,0,1\n1,2\n"), 3, "2 fields"),
            (format!("{h}0,0,1\n1,2,3,4\n"), 3, "4 fields"),
            (
                format!("{h}0,0,1\n1,x,3\n"),
                3,
                "cpu_s \"x\" is not a number",
            ),
        ];
        for (text, line, what) in cases {
            let d = run_dir_with(text.as_bytes());
            let e = Series::read(d.path()).expect_err(&text);
            assert_eq!(e.line, Some(line), "{text:?}: {e}");
            assert!(e.message.contains(what), "{text:?}: {e}");
            let shown = e.to_string();
            assert!(shown.contains("extra/resources.csv, line"), "{shown}");
        }
        let mut bad_utf8 = h.as_bytes().to_vec();
        bad_utf8.extend_from_slice(b"0,0,\xff\n");
        assert_eq!(Series::parse(&bad_utf8).map_err(|e| e.0), Err(2));
    }

    #[test]
    fn a_huge_file_a_link_or_a_fifo_is_not_read() {
        // Sparse: MAX_BYTES + 1 bytes that take no disk space.
        let d = run_dir_with(HEADER.as_bytes());
        let f = std::fs::OpenOptions::new()
            .write(true)
            .open(d.path().join("extra/resources.csv"))
            .expect("open");
        f.set_len(MAX_BYTES + 1).expect("grow");
        let e = Series::read(d.path()).expect_err("huge");
        assert_eq!(e.line, None);
        assert!(e.message.contains("more than the 32 MiB"), "{e}");

        let d = tempfile::tempdir().expect("tmp");
        std::fs::create_dir_all(d.path().join("extra")).expect("mkdir");
        let target = d.path().join("secret");
        std::fs::write(&target, format!("{HEADER}\n0,0,1\n")).expect("write");
        std::os::unix::fs::symlink(&target, d.path().join("extra/resources.csv")).expect("link");
        let e = Series::read(d.path()).expect_err("link");
        assert!(e.message.contains("symbolic link"), "{e}");

        let d = tempfile::tempdir().expect("tmp");
        std::fs::create_dir_all(d.path().join("extra")).expect("mkdir");
        let fifo = d.path().join("extra/resources.csv");
        nix::unistd::mkfifo(&fifo, nix::sys::stat::Mode::S_IRWXU).expect("mkfifo");
        let e = Series::read(d.path()).expect_err("fifo");
        assert!(e.message.contains("not a regular file"), "{e}");
    }
}
