//! A real HTTP/1.1 server on 127.0.0.1 for download tests, with fault injection.
//!
//! Std only (a thread per connection, `Connection: close`), so it is obvious
//! what goes on the wire. Supports GET/HEAD, `Range: bytes=a-` / `a-b`,
//! `If-Range` (strong ETag or Last-Modified), 206/200/416, and per resource:
//! connection cuts at given offsets (each once), ignoring Range, a version
//! change (new ETag and new bytes) at an offset, a corrupted byte, a fixed
//! status (404, 503 …), a stall, and throttling. Every body byte written is
//! counted, and every response is logged with the range it actually sent.
//!
//! Bodies are generated from a seed at any offset (splitmix64 per 8-byte
//! word), so a 1 GB file is streamed, never held in memory; or they are a file
//! on disk served with `sendfile(2)` (no copy through user space), which is what
//! the throughput benchmark uses so the server costs both clients as little CPU
//! as a real static-file server would.
//!
//! The server also tracks how many connections are open at once
//! ([`Server::max_concurrent`]), for the bounded-parallelism test.
#![allow(dead_code)]

use std::collections::HashMap;
use std::io::{BufRead, BufReader, Write};
use std::net::{TcpListener, TcpStream};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Duration;

/// Size of the server's writes; the unit of the "±1 chunk" tolerance.
pub const CHUNK: usize = 64 * 1024;

/// splitmix64 (Steele, Lea, Flood 2014): a fast, well-mixed function of the word index.
pub fn splitmix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Fill `buf` with the seeded content starting at byte `offset`.
pub fn fill(seed: u64, offset: u64, buf: &mut [u8]) {
    let mut pos = offset;
    let mut i = 0;
    while i < buf.len() {
        let word = splitmix64(seed ^ (pos / 8).wrapping_mul(0xD6E8_FEB8_6659_FD93));
        let bytes = word.to_le_bytes();
        let from = (pos % 8) as usize;
        let n = (8 - from).min(buf.len() - i);
        buf[i..i + n].copy_from_slice(&bytes[from..from + n]);
        i += n;
        pos += n as u64;
    }
}

/// sha256 (hex) of the seeded content of `size` bytes, streamed.
pub fn seeded_sha256(seed: u64, size: u64) -> String {
    use sha2::Digest;
    let mut h = sha2::Sha256::new();
    let mut buf = vec![0u8; 1 << 20];
    let mut off = 0;
    while off < size {
        let n = ((size - off) as usize).min(buf.len());
        fill(seed, off, &mut buf[..n]);
        h.update(&buf[..n]);
        off += n as u64;
    }
    hex::encode(h.finalize())
}

/// What a resource serves.
#[derive(Clone)]
pub enum Body {
    /// `size` bytes from `seed` (the seed changes with the version: `seed + version`).
    Seeded { seed: u64, size: u64 },
    /// Fixed bytes (generated archives).
    Bytes(Arc<Vec<u8>>),
    /// A file on disk, sent with `sendfile(2)` (a version change does not alter its bytes).
    File {
        path: Arc<std::path::PathBuf>,
        size: u64,
    },
}

/// Faults of one resource.
#[derive(Clone, Default)]
pub struct Faults {
    /// Answer every request with this status and a short body.
    pub status: Option<u16>,
    /// Answer Range requests with 200 and the whole body.
    pub ignore_range: bool,
    /// Offsets at which a response is cut (connection closed), each used once.
    pub cuts: Vec<u64>,
    /// At this offset: cut, and bump the version (new ETag, new bytes), once.
    pub change_at: Option<u64>,
    /// Flip every bit of the byte at this offset.
    pub corrupt_at: Option<u64>,
    /// At this offset, stop sending for this long, once.
    pub stall: Option<(u64, Duration)>,
    /// Limit each response to about this many bytes per second.
    pub bytes_per_sec: Option<u64>,
    /// Send no ETag and no Last-Modified (nothing to resume against).
    pub no_validators: bool,
    /// Sleep this long after each write (pacing in whole writes, unlike `bytes_per_sec`).
    pub pause_per_write: Option<Duration>,
    /// Size of each write (default [`CHUNK`]); every cut, stall and pause falls between writes.
    pub write_size: Option<usize>,
    /// `(first, growth)`: cut *every* response after `first + k·growth` body
    /// bytes, k = 0, 1, … counting this resource's responses (a link that
    /// breaks every few MB; with `ignore_range`, each retry restarts at 0).
    pub cut_each_response: Option<(u64, u64)>,
}

#[derive(Clone)]
pub struct Resource {
    pub body: Body,
    pub version: u64,
    pub faults: Faults,
    /// Body responses begun so far (for [`Faults::cut_each_response`]).
    pub responses: u64,
}

impl Resource {
    pub fn seeded(seed: u64, size: u64) -> Self {
        Self {
            body: Body::Seeded { seed, size },
            version: 0,
            faults: Faults::default(),
            responses: 0,
        }
    }
    pub fn bytes(b: Vec<u8>) -> Self {
        Self {
            body: Body::Bytes(Arc::new(b)),
            version: 0,
            faults: Faults::default(),
            responses: 0,
        }
    }
    /// The seeded content written to `path` once, then served from disk with `sendfile(2)`.
    pub fn seeded_file(seed: u64, size: u64, path: &std::path::Path) -> Self {
        let mut f = std::io::BufWriter::with_capacity(
            1 << 20,
            std::fs::File::create(path).expect("create body file"),
        );
        let mut buf = vec![0u8; 1 << 20];
        let mut off = 0;
        while off < size {
            let n = ((size - off) as usize).min(buf.len());
            fill(seed, off, &mut buf[..n]);
            f.write_all(&buf[..n]).expect("write body file");
            off += n as u64;
        }
        f.flush().expect("flush body file");
        Self {
            body: Body::File {
                path: Arc::new(path.to_path_buf()),
                size,
            },
            version: 0,
            faults: Faults::default(),
            responses: 0,
        }
    }
    fn size(&self) -> u64 {
        match &self.body {
            Body::Seeded { size, .. } => *size,
            Body::Bytes(b) => b.len() as u64,
            Body::File { size, .. } => *size,
        }
    }
    fn etag(&self) -> String {
        format!("\"v{}\"", self.version)
    }
    fn last_modified(&self) -> String {
        // A distinct, valid HTTP date per version.
        format!("Sun, 0{} Jan 2023 00:00:00 GMT", 1 + (self.version % 9))
    }
    fn fill(&self, offset: u64, buf: &mut [u8]) {
        match &self.body {
            Body::Seeded { seed, .. } => fill(seed.wrapping_add(self.version), offset, buf),
            Body::Bytes(b) => {
                let s = offset as usize;
                buf.copy_from_slice(&b[s..s + buf.len()]);
            }
            Body::File { path, .. } => {
                use std::os::unix::fs::FileExt;
                let f = std::fs::File::open(path.as_path()).expect("open body file");
                f.read_exact_at(buf, offset).expect("read body file");
            }
        }
        if let Some(c) = self.faults.corrupt_at {
            if c >= offset && c < offset + buf.len() as u64 {
                buf[(c - offset) as usize] ^= 0xFF;
            }
        }
    }
}

/// One response as it went out.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Served {
    pub path: String,
    pub status: u16,
    pub version: u64,
    pub range_header: Option<String>,
    pub if_range: Option<String>,
    /// Body bytes [start, end) actually written.
    pub start: u64,
    pub end: u64,
}

#[derive(Default)]
struct State {
    resources: Mutex<HashMap<String, Resource>>,
    log: Mutex<Vec<Served>>,
    bytes: AtomicU64,
    stop: AtomicBool,
    /// Connections being handled now, and the most ever at once.
    active: AtomicU64,
    max_active: AtomicU64,
}

/// The server; stops when dropped.
pub struct Server {
    pub addr: std::net::SocketAddr,
    state: Arc<State>,
    accept: Option<std::thread::JoinHandle<()>>,
}

impl Server {
    pub fn start() -> Self {
        let listener = TcpListener::bind("127.0.0.1:0").expect("bind 127.0.0.1:0");
        let addr = listener.local_addr().expect("local addr");
        let state = Arc::new(State::default());
        let st = state.clone();
        let accept = std::thread::spawn(move || {
            for conn in listener.incoming() {
                if st.stop.load(Ordering::SeqCst) {
                    break;
                }
                let Ok(conn) = conn else { continue };
                let st = st.clone();
                let active = Active::new(st.clone());
                std::thread::spawn(move || {
                    let _ = handle(conn, &st, active);
                });
            }
        });
        Self {
            addr,
            state,
            accept: Some(accept),
        }
    }

    pub fn url(&self, path: &str) -> String {
        format!("http://{}{}", self.addr, path)
    }

    pub fn put(&self, path: &str, r: Resource) {
        self.state
            .resources
            .lock()
            .expect("lock")
            .insert(path.to_string(), r);
    }

    /// Change a resource in place (e.g. lift a throttle, bump a version).
    pub fn update(&self, path: &str, f: impl FnOnce(&mut Resource)) {
        let mut m = self.state.resources.lock().expect("lock");
        f(m.get_mut(path).expect("resource exists"));
    }

    /// Body bytes written so far, over all responses.
    pub fn bytes_served(&self) -> u64 {
        self.state.bytes.load(Ordering::SeqCst)
    }

    /// The most connections that were open at the same time.
    pub fn max_concurrent(&self) -> u64 {
        self.state.max_active.load(Ordering::SeqCst)
    }

    pub fn log(&self) -> Vec<Served> {
        self.state.log.lock().expect("lock").clone()
    }
}

impl Drop for Server {
    fn drop(&mut self) {
        self.state.stop.store(true, Ordering::SeqCst);
        let _ = TcpStream::connect(self.addr);
        if let Some(h) = self.accept.take() {
            let _ = h.join();
        }
    }
}

fn parse_range(v: &str, size: u64) -> Option<(u64, u64)> {
    let r = v.trim().strip_prefix("bytes=")?;
    let (a, b) = r.split_once('-')?;
    let a: u64 = a.trim().parse().ok()?;
    let b: u64 = if b.trim().is_empty() {
        size.saturating_sub(1)
    } else {
        b.trim().parse::<u64>().ok()?.min(size.saturating_sub(1))
    };
    Some((a, b + 1))
}

/// One connection counted in [`State::active`]: from `accept` (the client has
/// connected) until just *before* the response's last write (after it the client
/// may have everything and start its next connection). So the interval counted
/// lies inside the client's own, and [`Server::max_concurrent`] never exceeds the
/// client's real parallelism.
struct Active(Option<Arc<State>>);

impl Active {
    fn new(st: Arc<State>) -> Self {
        let now = st.active.fetch_add(1, Ordering::SeqCst) + 1;
        st.max_active.fetch_max(now, Ordering::SeqCst);
        Self(Some(st))
    }
    fn release(&mut self) {
        if let Some(st) = self.0.take() {
            st.active.fetch_sub(1, Ordering::SeqCst);
        }
    }
}

impl Drop for Active {
    fn drop(&mut self) {
        self.release();
    }
}

/// Has the client closed its end? (It sends nothing after its request, so a
/// readable socket with nothing to read is its FIN.) Bytes written after that
/// are never received by anyone; the server stops instead of counting them.
fn peer_closed(s: &TcpStream) -> bool {
    use std::os::fd::AsRawFd;
    let mut b = [0u8; 1];
    // SAFETY: a valid descriptor and a 1-byte buffer we own.
    let r = unsafe {
        libc::recv(
            s.as_raw_fd(),
            b.as_mut_ptr().cast(),
            1,
            libc::MSG_PEEK | libc::MSG_DONTWAIT,
        )
    };
    r == 0
        || (r < 0 && std::io::Error::last_os_error().kind() == std::io::ErrorKind::ConnectionReset)
}

fn handle(conn: TcpStream, st: &State, mut active: Active) -> std::io::Result<()> {
    conn.set_nodelay(true)?;
    let mut reader = BufReader::new(conn.try_clone()?);
    let mut line = String::new();
    reader.read_line(&mut line)?;
    let mut parts = line.split_whitespace();
    let method = parts.next().unwrap_or("").to_string();
    let path = parts.next().unwrap_or("").to_string();
    let mut range = None;
    let mut if_range = None;
    loop {
        let mut h = String::new();
        if reader.read_line(&mut h)? == 0 || h == "\r\n" || h == "\n" {
            break;
        }
        if let Some((k, v)) = h.split_once(':') {
            let v = v.trim().to_string();
            match k.trim().to_ascii_lowercase().as_str() {
                "range" => range = Some(v),
                "if-range" => if_range = Some(v),
                _ => {}
            }
        }
    }
    let mut w = conn;
    let res = st.resources.lock().expect("lock").get(&path).cloned();
    let Some(res) = res else {
        active.release();
        return simple(&mut w, st, &path, 404, "not found");
    };
    if let Some(s) = res.faults.status {
        active.release();
        return simple(&mut w, st, &path, s, "injected status");
    }
    let size = res.size();
    let validators_match = match &if_range {
        None => true,
        Some(v) => *v == res.etag() || *v == res.last_modified(),
    };
    let want = match (&range, res.faults.ignore_range, validators_match) {
        (Some(r), false, true) => parse_range(r, size).map(Some).unwrap_or(None),
        _ => None,
    };
    let mut head = String::new();
    let (status, start, end) = match want {
        Some((a, _)) if a >= size => {
            let msg = format!(
                "HTTP/1.1 416 Range Not Satisfiable\r\nContent-Range: bytes */{size}\r\nContent-Length: 0\r\nConnection: close\r\n\r\n"
            );
            active.release();
            w.write_all(msg.as_bytes())?;
            log(st, &path, 416, &res, &range, &if_range, 0, 0);
            return Ok(());
        }
        Some((a, b)) => {
            head.push_str("HTTP/1.1 206 Partial Content\r\n");
            head.push_str(&format!("Content-Range: bytes {a}-{}/{size}\r\n", b - 1));
            (206, a, b)
        }
        None => {
            head.push_str("HTTP/1.1 200 OK\r\n");
            (200, 0, size)
        }
    };
    head.push_str(&format!("Content-Length: {}\r\n", end - start));
    head.push_str(
        "Content-Type: application/octet-stream\r\nAccept-Ranges: bytes\r\nConnection: close\r\n",
    );
    if !res.faults.no_validators {
        head.push_str(&format!(
            "ETag: {}\r\nLast-Modified: {}\r\n",
            res.etag(),
            res.last_modified()
        ));
    }
    head.push_str("\r\n");
    if method == "HEAD" || start == end {
        active.release();
    }
    w.write_all(head.as_bytes())?;
    if method == "HEAD" {
        log(st, &path, status, &res, &range, &if_range, start, start);
        return Ok(());
    }
    let mut pos = start;
    // This response's own cut (Faults::cut_each_response).
    let response_cut = res.faults.cut_each_response.map(|(first, growth)| {
        let k = {
            let mut m = st.resources.lock().expect("lock");
            let r = m.get_mut(&path).expect("resource exists");
            r.responses += 1;
            r.responses - 1
        };
        start + first + k * growth
    });
    let write_size = res.faults.write_size.unwrap_or(CHUNK).max(1);
    let mut buf = vec![0u8; write_size];
    // The body file stays open for the whole response (sendfile reads it in the kernel).
    let file = match &res.body {
        Body::File { path, .. } => Some(std::fs::File::open(path.as_path())?),
        _ => None,
    };
    let t0 = std::time::Instant::now();
    let result = loop {
        if pos >= end {
            break Ok(());
        }
        // The next fault boundary in this response (faults may change while it runs).
        let (cut, change, stall, rate, pause) = {
            let m = st.resources.lock().expect("lock");
            let f = m.get(&path).map(|r| &r.faults);
            (
                f.and_then(|f| {
                    f.cuts
                        .iter()
                        .copied()
                        .filter(|c| *c > pos && *c < end)
                        .min()
                }),
                f.and_then(|f| f.change_at.filter(|c| *c > pos && *c < end)),
                f.and_then(|f| f.stall.filter(|(s, _)| *s >= pos && *s < end)),
                f.and_then(|f| f.bytes_per_sec),
                f.and_then(|f| f.pause_per_write),
            )
        };
        let mut stop = end.min(pos + write_size as u64);
        for b in [cut, change, stall.map(|s| s.0), response_cut]
            .into_iter()
            .flatten()
        {
            if b > pos {
                stop = stop.min(b);
            }
        }
        if let Some((s, d)) = stall {
            if s == pos {
                if let Some(r) = st.resources.lock().expect("lock").get_mut(&path) {
                    r.faults.stall = None;
                }
                std::thread::sleep(d);
                continue;
            }
        }
        let n = (stop - pos) as usize;
        let corrupt_here = res.faults.corrupt_at.is_some_and(|c| c >= pos && c < stop);
        if peer_closed(&w) {
            break Err(std::io::Error::new(
                std::io::ErrorKind::ConnectionAborted,
                "the client closed the connection",
            ));
        }
        if stop == end {
            active.release();
        }
        let written = match &file {
            Some(f) if !corrupt_here => send_file(&w, f, pos, n),
            _ => {
                res.fill(pos, &mut buf[..n]);
                w.write_all(&buf[..n])
            }
        };
        if let Err(e) = written {
            break Err(e);
        }
        pos += n as u64;
        st.bytes.fetch_add(n as u64, Ordering::SeqCst);
        if let Some(rate) = rate {
            let due = Duration::from_secs_f64((pos - start) as f64 / rate as f64);
            if let Some(wait) = due.checked_sub(t0.elapsed()) {
                std::thread::sleep(wait);
            }
        }
        if let Some(d) = pause {
            std::thread::sleep(d);
        }
        if Some(pos) == response_cut && pos < end {
            break Ok(());
        }
        if Some(pos) == cut {
            if let Some(r) = st.resources.lock().expect("lock").get_mut(&path) {
                r.faults.cuts.retain(|c| *c != pos);
            }
            break Ok(());
        }
        if Some(pos) == change {
            if let Some(r) = st.resources.lock().expect("lock").get_mut(&path) {
                r.faults.change_at = None;
                r.version += 1;
            }
            break Ok(());
        }
    };
    let _ = w.flush();
    log(st, &path, status, &res, &range, &if_range, start, pos);
    // Dropping the socket after a cut sends FIN: the client sees a short body.
    let _ = w.shutdown(std::net::Shutdown::Write);
    result
}

/// Send `n` bytes of `file` from `offset` with `sendfile(2)`: page-cache pages go to
/// the socket without a copy through user space.
fn send_file(sock: &TcpStream, file: &std::fs::File, offset: u64, n: usize) -> std::io::Result<()> {
    use std::os::fd::AsRawFd;
    let mut off = offset as libc::off_t;
    let mut left = n;
    while left > 0 {
        // SAFETY: both descriptors are open for the duration of the call and
        // `off` is a valid, exclusively borrowed off_t.
        let r = unsafe { libc::sendfile(sock.as_raw_fd(), file.as_raw_fd(), &mut off, left) };
        if r < 0 {
            let e = std::io::Error::last_os_error();
            if e.kind() == std::io::ErrorKind::Interrupted {
                continue;
            }
            return Err(e);
        }
        if r == 0 {
            return Err(std::io::Error::new(
                std::io::ErrorKind::UnexpectedEof,
                "body file shorter than announced",
            ));
        }
        left -= r as usize;
    }
    Ok(())
}

#[allow(clippy::too_many_arguments)]
fn log(
    st: &State,
    path: &str,
    status: u16,
    res: &Resource,
    range: &Option<String>,
    if_range: &Option<String>,
    start: u64,
    end: u64,
) {
    st.log.lock().expect("lock").push(Served {
        path: path.to_string(),
        status,
        version: res.version,
        range_header: range.clone(),
        if_range: if_range.clone(),
        start,
        end,
    });
}

fn simple(
    w: &mut TcpStream,
    st: &State,
    path: &str,
    status: u16,
    body: &str,
) -> std::io::Result<()> {
    let msg = format!(
        "HTTP/1.1 {status} Injected\r\nContent-Length: {}\r\nConnection: close\r\n\r\n{body}",
        body.len()
    );
    w.write_all(msg.as_bytes())?;
    st.log.lock().expect("lock").push(Served {
        path: path.to_string(),
        status,
        version: 0,
        range_header: None,
        if_range: None,
        start: 0,
        end: 0,
    });
    Ok(())
}
