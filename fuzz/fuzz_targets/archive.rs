//! The archive extractor on hostile bytes: a tar, a tar.gz (the input gzip'd, so
//! the fuzzer works on tar structure), a raw .tar.gz, a zip, and a zip inside a
//! zip. Whatever the input, nothing may be created outside the target: every
//! run extracts into `T/data/ds/target` in a fresh temporary folder `T`, and `T`
//! must afterwards hold only the archive, `data/ds` and (on success) the
//! target, whose every link resolves inside it or nowhere.
#![no_main]
use std::io::Write;
use std::path::{Path, PathBuf};

use evalctl::archive::{extract, Limits};
use libfuzzer_sys::fuzz_target;

fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

fn walk(p: &Path, out: &mut Vec<PathBuf>) {
    if let Ok(rd) = std::fs::read_dir(p) {
        for e in rd.flatten() {
            out.push(e.path());
            if e.file_type().map(|t| t.is_dir()).unwrap_or(false) {
                walk(&e.path(), out);
            }
        }
    }
}

fn zip_holding(name: &str, bytes: &[u8]) -> Vec<u8> {
    let mut z = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    let opt = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Stored);
    z.start_file(name, opt).expect("zip entry");
    z.write_all(bytes).expect("zip data");
    z.finish().expect("zip").into_inner()
}

fuzz_target!(|data: &[u8]| {
    let Some((&mode, body)) = data.split_first() else {
        return;
    };
    let (name, bytes) = match mode % 5 {
        0 => ("a.tar", body.to_vec()),
        1 => {
            let mut gz =
                flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::fast());
            gz.write_all(body).expect("gz");
            ("a.tar.gz", gz.finish().expect("gz"))
        }
        2 => ("a.tgz", body.to_vec()),
        3 => ("a.zip", body.to_vec()),
        _ => ("outer.zip", zip_holding("inner/x.zip", body)),
    };
    let t = tempfile::Builder::new()
        .prefix("fuzz-archive-")
        .tempdir_in("/dev/shm")
        .or_else(|_| tempfile::tempdir())
        .expect("tempdir");
    std::fs::create_dir_all(t.path().join("in")).expect("in");
    std::fs::create_dir_all(t.path().join("data/ds")).expect("data");
    let archive = t.path().join("in").join(name);
    std::fs::write(&archive, &bytes).expect("archive");
    let target = t.path().join("data/ds/target");
    let limits = Limits {
        max_total_bytes: 8 << 20,
        max_entries: 2000,
        max_ratio: 100.0,
        ratio_floor: 1 << 20,
    };
    let r = extract(&archive, &target, &[], &limits);

    assert_eq!(names(t.path()), ["data", "in"], "written outside: {r:?}");
    assert_eq!(names(&t.path().join("in")), [name], "written beside the archive");
    assert_eq!(names(&t.path().join("data")), ["ds"], "written in the data root");
    let ds = names(&t.path().join("data/ds"));
    match &r {
        Ok(_) => assert_eq!(ds, ["target"], "left a staging folder"),
        Err(_) => assert!(ds.is_empty(), "a failed extraction left {ds:?}"),
    }
    if r.is_ok() {
        let root = std::fs::canonicalize(&target).expect("target");
        let mut all = Vec::new();
        walk(&target, &mut all);
        for p in all {
            let m = std::fs::symlink_metadata(&p).expect("lstat");
            let ft = m.file_type();
            assert!(ft.is_file() || ft.is_dir() || ft.is_symlink(), "{}: special file", p.display());
            if ft.is_symlink() {
                if let Ok(c) = std::fs::canonicalize(&p) {
                    assert!(c.starts_with(&root), "{} resolves to {}", p.display(), c.display());
                }
            }
        }
    }
});
