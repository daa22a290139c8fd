//! Fork–join for the elementwise steps of a large evaluation.
//!
//! A million-pose `ape` spent a quarter of its time after the parse, on one
//! core: the association, the shape and the registration sums, the transform,
//! the error series and its statistics. Each of these is either two
//! independent computations ([`join`]) or the same computation on every
//! element or range of elements ([`fill`], [`for_each_mut`],
//! [`for_each_range`]), so they can share the cores without changing a single
//! bit of the result: every element is computed by exactly the code and in
//! exactly the floating-point order of the sequential loop, and no sum is
//! split. Below [`PAR_MIN`] elements everything runs on the calling thread (a
//! scoped thread costs tens of microseconds, and the same functions run
//! thousands of times on small tracks: the registration study, the reports).
//!
//! Scoped threads of `std` only: no pool outlives the call, and a thread that
//! cannot be started (a process limit) is not an error — its share runs on the
//! calling thread.

use std::num::NonZeroUsize;
use std::thread::Scope;

/// Elements from which a step is split over threads.
pub const PAR_MIN: usize = 1 << 16;

/// At most this many threads per step (the steps are memory-bound: more
/// threads than memory channels only add start-up cost).
const MAX_THREADS: usize = 8;

/// How many parts a step over `n` elements is cut into (1: sequential).
fn parts(n: usize) -> usize {
    if n < PAR_MIN {
        return 1;
    }
    let cores = std::thread::available_parallelism().map_or(1, NonZeroUsize::get);
    // n ≥ PAR_MIN, so every part has at least PAR_MIN / 2 elements.
    cores.min(MAX_THREADS).min(n / (PAR_MIN / 2))
}

/// Run `f` on a scoped thread, or here if no thread can be started; the
/// handle's `join` re-raises a panic of `f` in the caller.
fn spawn<'scope, 'env, T, F>(s: &'scope Scope<'scope, 'env>, f: F) -> Deferred<'scope, T, F>
where
    F: FnOnce() -> T + Send + 'scope,
    T: Send + 'scope,
{
    // `f` is moved into the thread only if it starts; on failure it is kept
    // to run inline (the closure is wrapped so a failed spawn hands it back).
    let slot = std::sync::Arc::new(std::sync::Mutex::new(Some(f)));
    let theirs = std::sync::Arc::clone(&slot);
    let started = std::thread::Builder::new().spawn_scoped(s, move || {
        let f = theirs
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
            .take();
        f.map(|f| f())
    });
    match started {
        Ok(h) => Deferred::Thread(h),
        Err(_) => Deferred::Here(slot),
    }
}

enum Deferred<'scope, T, F> {
    Thread(std::thread::ScopedJoinHandle<'scope, Option<T>>),
    Here(std::sync::Arc<std::sync::Mutex<Option<F>>>),
}

impl<T, F: FnOnce() -> T> Deferred<'_, T, F> {
    fn join(self) -> T {
        match self {
            Deferred::Thread(h) => match h.join() {
                Ok(Some(v)) => v,
                // The closure is taken by the thread that runs it, once.
                Ok(None) => unreachable!("a started thread found its closure taken"),
                Err(panic) => std::panic::resume_unwind(panic),
            },
            Deferred::Here(slot) => {
                let f = slot
                    .lock()
                    .unwrap_or_else(std::sync::PoisonError::into_inner)
                    .take();
                match f {
                    Some(f) => f(),
                    None => unreachable!("a closure that never started was taken"),
                }
            }
        }
    }
}

/// `(a(), b())`, on two threads when `parallel`, else one after the other.
pub fn join<A, B, RA, RB>(parallel: bool, a: A, b: B) -> (RA, RB)
where
    A: FnOnce() -> RA + Send,
    B: FnOnce() -> RB + Send,
    RA: Send,
    RB: Send,
{
    if !parallel || parts(PAR_MIN) < 2 {
        return (a(), b());
    }
    std::thread::scope(|s| {
        let hb = spawn(s, b);
        let ra = a();
        (ra, hb.join())
    })
}

/// `out[k] = f(k)` for every `k`, the index range cut into contiguous parts
/// computed on separate threads when `out` is large.
pub fn fill<T, F>(out: &mut [T], f: F)
where
    T: Send,
    F: Fn(usize) -> T + Sync,
{
    for_each_mut(out, |k, slot| *slot = f(k));
}

/// `f(k, &mut items[k])` for every `k`, in contiguous parts on separate
/// threads when `items` is large.
pub fn for_each_mut<T, F>(items: &mut [T], f: F)
where
    T: Send,
    F: Fn(usize, &mut T) + Sync,
{
    // for_each_range with a second slice of zero-sized elements (no memory).
    let mut none = vec![(); items.len()];
    for_each_range(items, &mut none, |r, part, _| {
        for (k, x) in part.iter_mut().enumerate() {
            f(r.start + k, x);
        }
    });
}

/// `f(range, &mut a[range], &mut b[range])` for contiguous ranges covering
/// `0..a.len()` (`a` and `b` of one length), each on its own thread when the
/// slices are large; the results in the order of the ranges.
pub fn for_each_range<A, B, T, F>(a: &mut [A], b: &mut [B], f: F) -> Vec<T>
where
    A: Send,
    B: Send,
    T: Send,
    F: Fn(std::ops::Range<usize>, &mut [A], &mut [B]) -> T + Sync,
{
    assert_eq!(
        a.len(),
        b.len(),
        "par::for_each_range: slices of one length"
    );
    let n = a.len();
    let p = parts(n);
    if p < 2 {
        return vec![f(0..n, a, b)];
    }
    let size = n.div_ceil(p);
    let f = &f;
    std::thread::scope(|s| {
        let mut pieces = a.chunks_mut(size).zip(b.chunks_mut(size)).enumerate();
        let first = pieces.next();
        let handles: Vec<_> = pieces
            .map(|(c, (pa, pb))| {
                let r = c * size..c * size + pa.len();
                spawn(s, move || f(r, pa, pb))
            })
            .collect();
        let mut out = Vec::with_capacity(p);
        if let Some((_, (pa, pb))) = first {
            out.push(f(0..pa.len(), pa, pb));
        }
        out.extend(handles.into_iter().map(Deferred::join));
        out
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fill_and_for_each_mut_visit_every_index_once_in_place() {
        for n in [0, 1, 7, PAR_MIN - 1, PAR_MIN, PAR_MIN + 1, 3 * PAR_MIN + 5] {
            let mut v = vec![0usize; n];
            fill(&mut v, |k| k * 3 + 1);
            assert!(
                v.iter().enumerate().all(|(k, &x)| x == k * 3 + 1),
                "n = {n}"
            );
            for_each_mut(&mut v, |k, x| *x -= k);
            assert!(
                v.iter().enumerate().all(|(k, &x)| x == 2 * k + 1),
                "n = {n}"
            );
        }
    }

    #[test]
    fn for_each_range_covers_zero_to_n_in_order_with_its_own_pieces() {
        for n in [0, 1, PAR_MIN, 4 * PAR_MIN + 3] {
            let (mut a, mut b) = (vec![0usize; n], vec![0u8; n]);
            let parts = for_each_range(&mut a, &mut b, |r, pa, pb| {
                assert_eq!((pa.len(), pb.len()), (r.len(), r.len()));
                for (k, x) in pa.iter_mut().enumerate() {
                    *x = r.start + k;
                }
                pb.fill(1);
                r
            });
            let mut next = 0;
            for r in &parts {
                assert_eq!(r.start, next, "n = {n}: {parts:?}");
                next = r.end;
            }
            assert_eq!(next, n, "n = {n}: {parts:?}");
            assert!(a.iter().enumerate().all(|(k, &x)| x == k) && b.iter().all(|&x| x == 1));
        }
    }

    #[test]
    fn join_returns_both_results_and_reraises_a_panic() {
        assert_eq!(join(true, || 1, || "b"), (1, "b"));
        assert_eq!(join(false, || 1, || "b"), (1, "b"));
        let r = std::panic::catch_unwind(|| join(true, || 1, || -> i32 { panic!("in b") }));
        assert!(r.is_err());
        let mut big = vec![0u8; 2 * PAR_MIN];
        let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            for_each_mut(&mut big, |k, _| assert!(k < PAR_MIN, "second half"))
        }));
        assert!(r.is_err(), "a panic in a part reaches the caller");
    }
}
