//! Memory hints for the large vectors of million-pose tracks.
//!
//! The large vectors of an evaluation are filled right after they are
//! allocated: the tracks as they are read, the two read buffers, the matched
//! index pairs, the error series and the median's working copy. On Linux they
//! are backed by transparent huge pages when the kernel agrees — 2 MB per page
//! fault instead of 4 KB. Nothing else changes. For a 1M-pose `ape --align
//! sim3` this takes the page faults from ~12 000 to ~5 000 (`perf stat`): the
//! 8 MB vectors of a million `f64`/`usize` (pairs, errors, the median's copy)
//! were below the old 8 MiB bound.

/// Below this many bytes a vector's pages are left to the kernel's default.
const HUGE_PAGE_MIN_BYTES: usize = 4 << 20;

/// A hint to Linux to back a large fresh vector with transparent huge pages
/// (`madvise(MADV_HUGEPAGE)`; machines default to THP "madvise" only). A
/// million-pose track is ~64 MB: with 4 KB pages filling it costs 16 000 page
/// faults, which on a virtual machine were a fifth of a 1M-pose `ape`'s CPU
/// time; its error series, 8 MB, another 2 000. Only a hint: contents and behaviour are unchanged, a refusal is
/// ignored, and untouched capacity still costs no memory beyond one 2 MB page.
/// Give it a vector whose pages are not touched yet (`Vec::with_capacity`, or
/// `vec![0; n]`, which the allocator zeroes lazily): pages already in place stay
/// as they are.
#[cfg(target_os = "linux")]
pub(crate) fn advise_huge_pages<T>(v: &Vec<T>) {
    let bytes = v.capacity().saturating_mul(std::mem::size_of::<T>());
    if bytes < HUGE_PAGE_MIN_BYTES {
        return;
    }
    const PAGE: usize = 4096;
    let base = v.as_ptr() as usize;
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
pub(crate) fn advise_huge_pages<T>(_v: &Vec<T>) {}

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
    fn a_million_pose_error_series_is_advised_and_keeps_its_contents() {
        if !std::path::Path::new("/sys/kernel/mm/transparent_hugepage").exists() {
            eprintln!("this kernel has no transparent huge pages: nothing to advise");
            return;
        }
        // A million f64 (8 000 000 bytes: the error series, the matched index
        // pairs and the median's copy of a million-pose evaluation), below the
        // 8 MiB the hint used to start at.
        let mut v: Vec<f64> = vec![0.0; 1_000_000];
        advise_huge_pages(&v);
        let middle = v.as_ptr() as usize + 4_000_000;
        assert!(
            vm_flags(middle).split_whitespace().any(|f| f == "hg"),
            "{}",
            vm_flags(middle)
        );
        for (i, x) in v.iter_mut().enumerate() {
            *x = i as f64;
        }
        assert_eq!(v[999_999], 999_999.0);
        // Small, empty and zero-sized vectors are left alone (no panic).
        advise_huge_pages(&vec![1u8; 100]);
        advise_huge_pages(&Vec::<f64>::new());
        advise_huge_pages(&vec![(); 1 << 30]);
    }
}
