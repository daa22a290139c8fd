//! DBoW2 text vocabulary parser (orchestrator/src/algos/vocab.rs), through its file reader.
#![no_main]
use std::io::Write;
use std::sync::OnceLock;

use evalctl::algos::vocab::VocabInfo;
use libfuzzer_sys::fuzz_target;

fn dir() -> &'static tempfile::TempDir {
    static D: OnceLock<tempfile::TempDir> = OnceLock::new();
    D.get_or_init(|| tempfile::tempdir_in("/dev/shm").or_else(|_| tempfile::tempdir()).expect("tempdir"))
}

fuzz_target!(|data: &[u8]| {
    let p = dir().path().join("ORBvoc.txt");
    std::fs::File::create(&p)
        .and_then(|mut f| f.write_all(data))
        .expect("write input");
    let _ = VocabInfo::parse(&p);
});
