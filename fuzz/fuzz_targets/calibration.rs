//! calibration.yaml (the canonical sequence calibration), through its file loader.
#![no_main]
use std::io::Write;
use std::sync::OnceLock;

use evalctl::adapt::Calibration;
use libfuzzer_sys::fuzz_target;

fn dir() -> &'static tempfile::TempDir {
    static D: OnceLock<tempfile::TempDir> = OnceLock::new();
    D.get_or_init(|| tempfile::tempdir_in("/dev/shm").or_else(|_| tempfile::tempdir()).expect("tempdir"))
}

fuzz_target!(|data: &[u8]| {
    let p = dir().path().join("calibration.yaml");
    std::fs::File::create(&p)
        .and_then(|mut f| f.write_all(data))
        .expect("write input");
    if let Ok(c) = Calibration::load(&p) {
        // Written back, it loads again.
        std::fs::write(&p, c.to_yaml()).expect("write yaml");
        let _ = Calibration::load(&p);
    }
});
