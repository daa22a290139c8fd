//! algorithms.yaml loader (parse + validation).
#![no_main]
use evalctl::manifest::algorithms::AlgorithmsManifest;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        let _ = AlgorithmsManifest::from_str_labeled(text, "algorithms.yaml");
    }
});
