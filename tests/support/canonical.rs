//! Reading what an adapter wrote: a canonical sequence folder's text files,
//! its `sequence.json` and its `calibration.yaml`.

use std::path::Path;

/// A text file, or a failure naming it.
pub fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// The sequence folder's `sequence.json`.
pub fn seq_json(dir: &Path) -> serde_json::Value {
    serde_json::from_str(&read(&dir.join("sequence.json"))).expect("sequence.json")
}

/// The sequence folder's `calibration.yaml`, through evalctl's own reader.
pub fn calib(dir: &Path) -> evalctl::adapt::Calibration {
    evalctl::adapt::Calibration::load(&dir.join("calibration.yaml")).expect("calibration.yaml")
}
