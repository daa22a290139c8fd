//! datasets.yaml loader (parse + validation).
#![no_main]
use evalctl::manifest::datasets::DatasetsManifest;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        let _ = DatasetsManifest::from_str_labelled(text, "datasets.yaml");
    }
});
