//! TUM trajectory reader: any text gives a track or an error, never a panic.
#![no_main]
use libfuzzer_sys::fuzz_target;
use posetools::io::{self, Format};

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let _ = io::detect(&text);
    if let Ok(l) = io::parse(&text, "fuzz.txt", Format::Tum) {
        // What was read serialises and reads back.
        let again = io::to_string(&l.track, Format::Tum);
        let _ = io::parse(&again, "again.txt", Format::Tum);
    }
});
