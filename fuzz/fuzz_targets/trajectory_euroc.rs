//! EuRoC csv trajectory reader.
#![no_main]
use libfuzzer_sys::fuzz_target;
use posetools::io::{self, Format};

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let _ = io::detect(&text);
    if let Ok(l) = io::parse(&text, "fuzz.csv", Format::Euroc) {
        let again = io::to_string(&l.track, Format::Euroc);
        let _ = io::parse(&again, "again.csv", Format::Euroc);
    }
});
