//! evalctl's integration tests: one crate, a module per area, each driving
//! the real `evalctl` binary (`CARGO_BIN_EXE_evalctl`) or the library's public
//! API. `cargo test -p evalctl --test tests AREA::` runs one area.
//! Shared helpers live in `support/`, a file per idea (`support/mod.rs` lists them).

mod adapters;
mod analysis;
mod archive;
#[cfg(feature = "recordings")]
mod bags;
mod contain;
mod datasets;
mod demo;
#[cfg(feature = "docker")]
mod docker;
#[cfg(feature = "docker")]
mod images;
mod install;
mod pages;
mod python;
mod realdata;
mod report;
mod runs;
mod scoring;
mod slurm;
mod support;
