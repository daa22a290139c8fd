//! Fetching from synchronous code: the fetchers build and block on their own
//! tokio runtime, which panics inside another runtime.

/// Run `run` (which builds and blocks on its own tokio runtime) here, or on a
/// scoped thread when the caller is already inside a runtime (where blocking
/// on a second one would panic).
pub(crate) fn off_runtime<T: Send>(
    run: impl FnOnce() -> anyhow::Result<T> + Send,
) -> anyhow::Result<T> {
    if tokio::runtime::Handle::try_current().is_ok() {
        std::thread::scope(|s| match s.spawn(run).join() {
            Ok(r) => r,
            Err(_) => Err(anyhow::anyhow!("the fetch thread panicked")),
        })
    } else {
        run()
    }
}
