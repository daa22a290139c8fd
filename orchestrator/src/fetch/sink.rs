//! The receiving end of one download attempt: the buffers the receive loop
//! gets go to a hashing thread and a writing thread through bounded channels
//! (`Bytes` is reference-counted: no copy). Hashing gets its own thread
//! because in the receive loop it would make that thread the bottleneck (it
//! does not find the data cache-hot there either). The writer never waits for
//! more data: it writes whatever is queued — one buffer when the network is
//! the bottleneck, a `writev` of up to [`MAX_WRITE`] when the disk is — so
//! every byte the process received is in the `.part` within one buffer's
//! time, which bounds a SIGKILL's loss to what the kernel had accepted but not
//! yet delivered (no user-space write buffer holds data back). Large files are written behind (`WriteBehind`): the page
//! cache they occupy stays bounded. Figures: docs/benchmarks.md, "Dataset
//! download throughput".

use std::io::{IoSlice, Write};

use super::hash::Sha256Stream;

/// Largest single `writev` of the writing thread.
pub const MAX_WRITE: usize = 4 << 20;
/// Buffers queued towards the writing thread.
const QUEUE: usize = 64;

/// The hashing and writing threads of one attempt.
pub(super) struct Sink {
    to_writer: tokio::sync::mpsc::Sender<bytes::Bytes>,
    to_hasher: tokio::sync::mpsc::Sender<bytes::Bytes>,
    writer: tokio::task::JoinHandle<(u64, std::io::Result<()>)>,
    hasher: tokio::task::JoinHandle<(Sha256Stream, u64)>,
}

impl Sink {
    /// Start both threads; `file` is positioned at `offset`, the end of the
    /// bytes `hasher` covers, where the bytes sent will go.
    pub(super) fn start(file: std::fs::File, offset: u64, hasher: Sha256Stream) -> Self {
        let (to_writer, mut wrx) = tokio::sync::mpsc::channel::<bytes::Bytes>(QUEUE);
        let (to_hasher, mut hrx) = tokio::sync::mpsc::channel::<bytes::Bytes>(QUEUE);
        let writer = tokio::task::spawn_blocking(move || {
            let mut file = file;
            let mut behind = WriteBehind::new(&file, offset);
            let mut written = 0u64;
            let mut batch: Vec<bytes::Bytes> = Vec::new();
            while let Some(first) = wrx.blocking_recv() {
                // Take what is already queued, never wait for more.
                let mut size = first.len();
                batch.push(first);
                while size < MAX_WRITE {
                    match wrx.try_recv() {
                        Ok(b) => {
                            size += b.len();
                            batch.push(b);
                        }
                        Err(_) => break,
                    }
                }
                if let Err(e) = write_all_vectored(&mut file, &batch) {
                    return (written, Err(e));
                }
                written += size as u64;
                batch.clear();
                behind.advance(offset + written);
            }
            // No fsync: a file that a crash left short or garbled is caught by
            // the digest check every reuse performs.
            (written, Ok(()))
        });
        let hasher = tokio::task::spawn_blocking(move || {
            let mut h = hasher;
            let mut n = 0u64;
            while let Some(b) = hrx.blocking_recv() {
                h.update(&b);
                n += b.len() as u64;
            }
            (h, n)
        });
        Self {
            to_writer,
            to_hasher,
            writer,
            hasher,
        }
    }

    /// Queue one received buffer for both threads; false when the writer has stopped.
    pub(super) async fn send(&self, b: bytes::Bytes) -> bool {
        // The writer first: it is what a SIGKILL's loss depends on.
        self.to_writer.send(b.clone()).await.is_ok() && self.to_hasher.send(b).await.is_ok()
    }

    /// Drain both threads; the hasher's state then covers exactly the bytes
    /// written. Returns it and the number of bytes written.
    pub(super) async fn finish(self) -> std::io::Result<(Sha256Stream, u64)> {
        drop(self.to_writer);
        drop(self.to_hasher);
        let failed =
            |e: tokio::task::JoinError| std::io::Error::other(format!("sink thread failed: {e}"));
        let (written, result) = self.writer.await.map_err(failed)?;
        let (hasher, hashed) = self.hasher.await.map_err(failed)?;
        result?;
        if hashed != written {
            return Err(std::io::Error::other(format!(
                "internal: hashed {hashed} bytes but wrote {written}"
            )));
        }
        Ok((hasher, written))
    }
}

/// Streaming write-behind: once a [`WRITE_BEHIND`] window of the file is
/// complete, its writeback is started, and the window before it — by then
/// written back — is dropped from the page cache. A download then occupies
/// two windows of page cache instead of its whole size, and it writes into
/// pages it has just released, which a hypervisor that takes back freed guest
/// memory does not have to back again (docs/benchmarks.md, "Dataset download
/// throughput"). The same pattern as
/// `dd oflag=nocache`; the calls are advisory, so their errors are ignored.
/// The cost: whoever reads the file next (extraction) reads it from disk.
struct WriteBehind {
    fd: std::os::fd::RawFd,
    /// End of the window whose completion triggers the next step.
    next: u64,
}

/// Window of [`WriteBehind`].
const WRITE_BEHIND: u64 = 16 << 20;

impl WriteBehind {
    fn new(file: &std::fs::File, offset: u64) -> Self {
        use std::os::fd::AsRawFd;
        Self {
            fd: file.as_raw_fd(),
            next: (offset / WRITE_BEHIND + 1) * WRITE_BEHIND,
        }
    }

    /// The file now holds `pos` bytes.
    fn advance(&mut self, pos: u64) {
        while pos >= self.next {
            let done = self.next - WRITE_BEHIND;
            // SAFETY: plain syscalls on a descriptor the writer owns for the
            // lifetime of this struct; no memory is passed.
            unsafe {
                libc::sync_file_range(
                    self.fd,
                    done as libc::off64_t,
                    WRITE_BEHIND as libc::off64_t,
                    libc::SYNC_FILE_RANGE_WRITE,
                );
                if let Some(prev) = done.checked_sub(WRITE_BEHIND) {
                    libc::sync_file_range(
                        self.fd,
                        prev as libc::off64_t,
                        WRITE_BEHIND as libc::off64_t,
                        libc::SYNC_FILE_RANGE_WAIT_BEFORE
                            | libc::SYNC_FILE_RANGE_WRITE
                            | libc::SYNC_FILE_RANGE_WAIT_AFTER,
                    );
                    libc::posix_fadvise(
                        self.fd,
                        prev as libc::off_t,
                        WRITE_BEHIND as libc::off_t,
                        libc::POSIX_FADV_DONTNEED,
                    );
                }
            }
            self.next += WRITE_BEHIND;
        }
    }
}

/// `write_all` over several buffers with `writev` (one syscall for the batch,
/// no copy into a staging buffer).
fn write_all_vectored(file: &mut std::fs::File, bufs: &[bytes::Bytes]) -> std::io::Result<()> {
    let mut slices: Vec<IoSlice<'_>> = bufs.iter().map(|b| IoSlice::new(b)).collect();
    let mut rest = &mut slices[..];
    while !rest.is_empty() {
        match file.write_vectored(rest) {
            Ok(0) => {
                return Err(std::io::Error::new(
                    std::io::ErrorKind::WriteZero,
                    "failed to write the whole buffer",
                ))
            }
            Ok(n) => IoSlice::advance_slices(&mut rest, n),
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
            Err(e) => return Err(e),
        }
    }
    Ok(())
}
