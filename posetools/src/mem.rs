//! Memory hints for the large vectors of million-pose tracks.
//!
//! The large vectors of an evaluation are filled right after they are
//! allocated: the tracks as they are read, the two read buffers, the matched
//! index pairs, the error series and the median's working copy. On Linux they
//! are backed by transparent huge pages when the kernel agrees and when huge
//! pages are cheap on this machine — 2 MB per page fault instead of 4 KB, so
//! a million-pose evaluation takes a small fraction of the page faults.
//! Nothing else changes: contents, results and errors are the same either way.
//!
//! *Cheap* is measured, once per process, when a reader meets an input of
//! 32 MiB or more ([`expect_input`]; smaller runs keep the kernel's default
//! pages). On a virtual machine whose hypervisor takes back the guest's free
//! memory (virtio-balloon free page reporting), a fresh huge page costs
//! several times as much to fill as the 512 small pages it replaces once the
//! host has taken the memory back (the host faults it back in), and far less
//! while it has not (straight after another process freed its huge pages). So
//! whether huge pages pay depends on the moment, and the probe asks the
//! machine instead of guessing (the figures: docs/benchmarks.md, "Analysis
//! speed against evo").
//! `EVALCTL_HUGE_PAGES=always|never` skips the probe (to reproduce a
//! measurement).

use std::sync::OnceLock;
use std::time::{Duration, Instant};

/// Below this many bytes a vector's pages are left to the kernel's default.
const HUGE_PAGE_MIN_BYTES: usize = 4 << 20;

/// A hint to Linux to back a large fresh vector with transparent huge pages
/// (`madvise(MADV_HUGEPAGE)`; machines default to THP "madvise" only), given
/// when huge pages are known to pay on this machine ([`huge_pages_pay`]). A
/// million-pose track is ~64 MB: with 4 KB pages filling it costs 16 000 page
/// faults, each expensive on a virtual machine; its error series, 8 MB,
/// another 2 000. Only a hint: contents and behaviour are
/// unchanged, a refusal is ignored, and untouched capacity still costs no
/// memory beyond one 2 MB page. Give it a vector whose pages are not touched
/// yet (`Vec::with_capacity`, or `vec![0; n]`, which the allocator zeroes
/// lazily): pages already in place stay as they are.
pub(crate) fn advise_huge_pages<T>(v: &Vec<T>) {
    advise_huge_pages_if(v, huge_pages_known_to_pay());
}

/// [`advise_huge_pages`] with the machine's answer given.
fn advise_huge_pages_if<T>(v: &Vec<T>, pay: bool) {
    let bytes = v.capacity().saturating_mul(std::mem::size_of::<T>());
    if bytes >= HUGE_PAGE_MIN_BYTES && pay {
        advise(v.as_ptr() as usize, bytes);
    }
}

#[cfg(target_os = "linux")]
/// `madvise(MADV_HUGEPAGE)` on the whole pages of `[base, base + bytes)`, a
/// vector's allocation.
fn advise(base: usize, bytes: usize) {
    const PAGE: usize = 4096;
    let start = base.next_multiple_of(PAGE);
    let end = (base + bytes) & !(PAGE - 1);
    if end > start {
        // SAFETY: [start, end) lies inside the vector's own allocation, and
        // MADV_HUGEPAGE changes neither its contents nor its mapping's
        // validity — only how future faults are served.
        unsafe {
            libc::madvise(start as *mut libc::c_void, end - start, libc::MADV_HUGEPAGE);
        }
    }
}

#[cfg(not(target_os = "linux"))]
fn advise(_base: usize, _bytes: usize) {}

/// Inputs of at least this many bytes (a TUM file of ~400 000 poses) make
/// the process find out whether huge pages pay ([`expect_input`]): below, the
/// few thousand faults they save do not repay the probe's few milliseconds
/// and its transient 32 MB.
const PROBE_MIN_INPUT_BYTES: u64 = 32 << 20;

/// A reader about to size its vectors for an input of `bytes` bytes: from
/// [`PROBE_MIN_INPUT_BYTES`] on, decide now whether huge pages pay, so that
/// its vectors (and every later one of this process) get the answer.
pub(crate) fn expect_input(bytes: u64) {
    if bytes >= PROBE_MIN_INPUT_BYTES {
        huge_pages_pay();
    }
}

/// What `EVALCTL_HUGE_PAGES` says, read once.
fn env_policy() -> Option<bool> {
    static POLICY: OnceLock<Option<bool>> = OnceLock::new();
    *POLICY.get_or_init(|| policy(std::env::var("EVALCTL_HUGE_PAGES").ok().as_deref()))
}

static PAY: OnceLock<bool> = OnceLock::new();

/// Whether to use huge pages: `EVALCTL_HUGE_PAGES=always|never` decides;
/// otherwise (`auto`, unset) the first call of the process runs [`probe`]
/// (a few milliseconds, once) and huge pages are used when none of the fresh ones it
/// fills costs more than the 512 small pages it replaces.
fn huge_pages_pay() -> bool {
    env_policy().unwrap_or_else(|| *PAY.get_or_init(|| probe().is_none_or(|p| p.huge_pays())))
}

/// [`huge_pages_pay`] without running the probe: false until a large input
/// ran it (or the environment says `always`).
fn huge_pages_known_to_pay() -> bool {
    env_policy().unwrap_or_else(|| PAY.get().copied().unwrap_or(false))
}

/// The policy `EVALCTL_HUGE_PAGES` sets: `Some(true)` always, `Some(false)`
/// never, `None` to measure (`auto`, unset or anything else).
fn policy(var: Option<&str>) -> Option<bool> {
    match var.map(str::trim) {
        Some("always") => Some(true),
        Some("never") => Some(false),
        _ => None,
    }
}

/// What fresh 2 MB blocks of memory cost to fill: the slowest of up to
/// [`PROBE_HUGE_PAGES`] huge pages, and 512 small pages.
#[derive(Debug, Clone, Copy)]
struct Probe {
    huge: Duration,
    small: Duration,
}

impl Probe {
    fn huge_pays(&self) -> bool {
        self.huge <= self.small
    }
}

/// How many huge pages [`probe`] fills at most. On a virtual machine whose
/// hypervisor takes back free memory, the first few fresh huge pages can be
/// cheap (memory it has not taken back yet) while the later ones are dear,
/// so one page is not enough to tell; a million-pose evaluation needs ~85.
const PROBE_HUGE_PAGES: usize = 16;

/// Fill 2 MB of fresh memory with small pages, then up to
/// [`PROBE_HUGE_PAGES`] fresh huge pages one by one, stopping at the first
/// that costs more than the small pages did; each timed. One anonymous
/// mapping, 2 MB-aligned blocks advised `MADV_NOHUGEPAGE` and
/// `MADV_HUGEPAGE`, one write per 4 KB, unmapped before returning; it stops
/// at the first dear huge page, so it is shortest where they pay. `None` when the mapping
/// is refused (then the hint is given anyway: the kernel may still refuse
/// it).
#[cfg(target_os = "linux")]
fn probe() -> Option<Probe> {
    const HUGE: usize = 2 << 20;
    const LEN: usize = (PROBE_HUGE_PAGES + 2) * HUGE;
    let fill = |at: usize, len: usize| {
        let t = Instant::now();
        for off in (0..len).step_by(4096) {
            // SAFETY: [at, at + len) lies inside the mapping below.
            unsafe { std::ptr::write_volatile((at + off) as *mut u8, 1) };
        }
        t.elapsed()
    };
    // SAFETY: a fresh private anonymous mapping, written only inside
    // [base, base + LEN) and unmapped before returning; nothing else holds it.
    unsafe {
        let base = libc::mmap(
            std::ptr::null_mut(),
            LEN,
            libc::PROT_READ | libc::PROT_WRITE,
            libc::MAP_PRIVATE | libc::MAP_ANONYMOUS,
            -1,
            0,
        );
        if base == libc::MAP_FAILED {
            return None;
        }
        let small = (base as usize).next_multiple_of(HUGE);
        let huge = small + HUGE;
        libc::madvise(small as *mut libc::c_void, HUGE, libc::MADV_NOHUGEPAGE);
        libc::madvise(
            huge as *mut libc::c_void,
            PROBE_HUGE_PAGES * HUGE,
            libc::MADV_HUGEPAGE,
        );
        let mut p = Probe {
            huge: Duration::ZERO,
            small: fill(small, HUGE),
        };
        for k in 0..PROBE_HUGE_PAGES {
            p.huge = p.huge.max(fill(huge + k * HUGE, HUGE));
            if !p.huge_pays() {
                break;
            }
        }
        libc::munmap(base, LEN);
        Some(p)
    }
}

#[cfg(not(target_os = "linux"))]
fn probe() -> Option<Probe> {
    None
}

#[cfg(all(test, target_os = "linux"))]
mod tests {
    use super::*;

    /// The `VmFlags` line of the mapping of this process that holds `addr`
    /// (`/proc/self/smaps`; `hg` = advised for huge pages).
    fn vm_flags(addr: usize) -> String {
        let smaps = std::fs::read_to_string("/proc/self/smaps").expect("/proc/self/smaps");
        let mut inside = false;
        for line in smaps.lines() {
            let head = line.split_whitespace().next().unwrap_or("");
            if let Some((a, b)) = head.split_once('-') {
                if let (Ok(a), Ok(b)) = (usize::from_str_radix(a, 16), usize::from_str_radix(b, 16))
                {
                    inside = (a..b).contains(&addr);
                    continue;
                }
            }
            if inside {
                if let Some(flags) = line.strip_prefix("VmFlags:") {
                    return flags.trim().to_string();
                }
            }
        }
        panic!("no mapping holds {addr:#x}");
    }

    #[test]
    fn a_million_pose_error_series_is_advised_where_huge_pages_pay_and_keeps_its_contents() {
        if !std::path::Path::new("/sys/kernel/mm/transparent_hugepage").exists() {
            eprintln!("this kernel has no transparent huge pages: nothing to advise");
            return;
        }
        let hg = |v: &Vec<f64>| {
            let middle = v.as_ptr() as usize + 4_000_000;
            vm_flags(middle).split_whitespace().any(|f| f == "hg")
        };
        // A million f64 (8 000 000 bytes: the error series, the matched index
        // pairs and the median's copy of a million-pose evaluation): less than
        // 8 MiB, and above `HUGE_PAGE_MIN_BYTES`, so advised.
        let mut v: Vec<f64> = vec![0.0; 1_000_000];
        advise_huge_pages_if(&v, true);
        assert!(hg(&v), "{}", vm_flags(v.as_ptr() as usize + 4_000_000));
        for (i, x) in v.iter_mut().enumerate() {
            *x = i as f64;
        }
        assert_eq!(v[999_999], 999_999.0);
        // Where a huge page costs more than the small ones (a hypervisor that
        // took the free memory back), the vector is left to the default.
        let w: Vec<f64> = vec![0.0; 1_000_000];
        advise_huge_pages_if(&w, false);
        assert!(!hg(&w), "{}", vm_flags(w.as_ptr() as usize + 4_000_000));
        // Small, empty and zero-sized vectors are left alone (no panic).
        for pay in [true, false] {
            advise_huge_pages_if(&vec![1u8; 100], pay);
            advise_huge_pages_if(&Vec::<f64>::new(), pay);
            advise_huge_pages_if(&vec![(); 1 << 30], pay);
        }
        advise_huge_pages(&vec![0u8; 8 << 20]);
    }

    #[test]
    fn huge_pages_pay_when_one_costs_no_more_than_the_small_pages_it_replaces() {
        let us = Duration::from_micros;
        // Straight after another process freed its huge pages (a huge page
        // cheaper than its 512 small ones) …
        assert!(Probe {
            huge: us(100),
            small: us(1000)
        }
        .huge_pays());
        // … and after the hypervisor took the free memory back (dearer).
        assert!(!Probe {
            huge: us(5000),
            small: us(1000)
        }
        .huge_pays());
        assert!(Probe {
            huge: us(1000),
            small: us(1000)
        }
        .huge_pays());
        // The probe maps, fills and unmaps real memory: both fills take time,
        // and running it again works (the first mapping was given back).
        for _ in 0..3 {
            let p = probe().expect("a 36 MB anonymous mapping");
            assert!(p.small > Duration::ZERO && p.huge > Duration::ZERO, "{p:?}");
        }
    }

    #[test]
    fn evalctl_huge_pages_always_or_never_overrides_the_probe() {
        assert_eq!(policy(Some("always")), Some(true));
        assert_eq!(policy(Some("never")), Some(false));
        assert_eq!(policy(Some(" never\n")), Some(false));
        assert_eq!(policy(Some("auto")), None);
        assert_eq!(policy(Some("")), None);
        assert_eq!(policy(Some("Always")), None);
        assert_eq!(policy(None), None);
    }
}
