//! The crate's SHA-256: the streaming hash of downloads, and the lowercase-hex
//! digest of a file or of bytes (ORB vocabularies, wheels, build contexts).
//!
//! SHA-256 is a Merkle–Damgård chain: one stream cannot be hashed in parallel,
//! so the hash rate of one core bounds a verified download's rate. We use
//! `ring`'s implementation (BoringSSL's assembly: SHA-NI where the CPU has it,
//! else AVX/SSSE3 code paths; `ring` is already linked through rustls). With
//! SHA-NI, ring, the `sha2` crate and `openssl speed` all hash cache-hot data
//! at the same rate (docs/benchmarks.md); without SHA-NI, `sha2` (no `asm`
//! feature) falls back to portable code while ring keeps vectorised assembly.
//! The benchmark measures both side by side.

use std::io::Read;
use std::path::{Path, PathBuf};

/// An incremental SHA-256 (cheap to clone: the state is a few words).
#[derive(Clone)]
pub struct Sha256Stream(ring::digest::Context);

impl Default for Sha256Stream {
    fn default() -> Self {
        Self::new()
    }
}

impl Sha256Stream {
    pub fn new() -> Self {
        Self(ring::digest::Context::new(&ring::digest::SHA256))
    }

    pub fn update(&mut self, data: &[u8]) {
        self.0.update(data);
    }

    /// The digest in lowercase hex.
    pub fn finish_hex(self) -> String {
        hex::encode(self.0.finish().as_ref())
    }
}

/// Hash a file from disk (its first `limit` bytes when given); returns the
/// state and the number of bytes hashed.
pub fn hash_file(path: &Path, limit: Option<u64>) -> std::io::Result<(Sha256Stream, u64)> {
    let f = std::fs::File::open(path)?;
    let mut r: Box<dyn Read> = match limit {
        Some(n) => Box::new(f.take(n)),
        None => Box::new(f),
    };
    let mut h = Sha256Stream::new();
    let mut buf = vec![0u8; 1 << 20];
    let mut n_total = 0u64;
    loop {
        let n = match r.read(&mut buf) {
            Ok(0) => break,
            Ok(n) => n,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
            Err(e) => return Err(e),
        };
        h.update(&buf[..n]);
        n_total += n as u64;
    }
    Ok((h, n_total))
}

/// The sha256 of `data`, lowercase hex.
pub fn sha256_hex(data: &[u8]) -> String {
    let mut h = Sha256Stream::new();
    h.update(data);
    h.finish_hex()
}

/// The sha256 of the file at `path`, lowercase hex (read in 1 MiB blocks).
pub fn sha256_file(path: &Path) -> std::io::Result<String> {
    Ok(hash_file(path, None)?.0.finish_hex())
}

/// [`sha256_file`], remembered per process by (path, length, mtime): a plan
/// of many runs, or a check of the cache after installing, hashes a 145 MB
/// official ORB vocabulary once, not once per call.
pub fn sha256_file_memoized(path: &Path) -> std::io::Result<String> {
    use std::collections::HashMap;
    use std::sync::Mutex;
    type Key = (PathBuf, u64, Option<std::time::SystemTime>);
    static MEMO: Mutex<Option<HashMap<Key, String>>> = Mutex::new(None);
    let meta = std::fs::metadata(path)?;
    let key: Key = (path.to_path_buf(), meta.len(), meta.modified().ok());
    if let Ok(m) = MEMO.lock() {
        if let Some(d) = m.as_ref().and_then(|m| m.get(&key)) {
            return Ok(d.clone());
        }
    }
    let digest = sha256_file(path)?;
    if let Ok(mut m) = MEMO.lock() {
        m.get_or_insert_with(HashMap::new)
            .insert(key, digest.clone());
    }
    Ok(digest)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_digests() {
        // FIPS 180-2 appendix B.1 ("abc") and the empty string.
        let mut h = Sha256Stream::new();
        h.update(b"a");
        h.update(b"bc");
        assert_eq!(
            h.finish_hex(),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
        );
        assert_eq!(
            Sha256Stream::new().finish_hex(),
            "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855"
        );
    }

    #[test]
    fn file_prefix_hash_matches_the_stream() {
        let dir = tempfile::tempdir().expect("tempdir");
        let p = dir.path().join("f");
        let data: Vec<u8> = (0..3_000_000u32).map(|i| (i * 7 + i / 5) as u8).collect();
        std::fs::write(&p, &data).expect("write");
        let (h, n) = hash_file(&p, Some(1_234_567)).expect("hash");
        assert_eq!(n, 1_234_567);
        let mut s = Sha256Stream::new();
        s.update(&data[..1_234_567]);
        assert_eq!(h.finish_hex(), s.finish_hex());
        let (h, n) = hash_file(&p, None).expect("hash");
        assert_eq!(n, data.len() as u64);
        let want = hex::encode(ring::digest::digest(&ring::digest::SHA256, &data).as_ref());
        assert_eq!(h.finish_hex(), want);
    }

    #[test]
    fn file_and_bytes_digests_agree() {
        let dir = tempfile::tempdir().expect("tempdir");
        let p = dir.path().join("f");
        std::fs::write(&p, b"abc").expect("write");
        let abc = "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad";
        assert_eq!(sha256_hex(b"abc"), abc);
        assert_eq!(sha256_file(&p).expect("hash"), abc);
        assert_eq!(sha256_file_memoized(&p).expect("hash"), abc);
        // Another length is another key: the memo never answers for a changed file.
        std::fs::write(&p, b"abcd").expect("write");
        assert_eq!(sha256_file_memoized(&p).expect("hash"), sha256_hex(b"abcd"));
        assert!(sha256_file(&dir.path().join("missing")).is_err());
    }
}
