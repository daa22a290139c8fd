//! # evalctl — an integral framework for evaluating visual SLAM algorithms
//!
//! The library behind the `evalctl` binary. It drives the evaluation pipeline of
//! docs/design.md — datasets ──► execution ──► analysis — over two manifests,
//! `datasets.yaml` and `algorithms.yaml`. The analysis itself is the `posetools`
//! crate; this crate owns everything that touches the outside world: files in
//! the canonical layout, the network, processes, containers, clusters, reports.
//!
//! One module per concept (see ARCHITECTURE.md at the repository root):
//! `cli` (argument types and dispatch), `manifest` (YAML loading with located
//! errors), and the pipeline modules added beside them.

pub mod adapt;
pub mod algo_setup;
pub mod algos;
pub mod analysis_bench;
pub mod archive;
pub mod batch;
pub mod builtin;
pub mod cache;
pub mod catalog;
pub mod cli;
pub mod config;
pub mod demo;
#[cfg(test)]
mod doc_links;
pub mod evaluate;
pub mod exec;
pub mod fetch;
pub mod fsutil;
#[cfg(feature = "docker")]
pub mod image_builds;
pub mod images;
pub mod manifest;
#[cfg(test)]
mod module_graph;
pub mod nightly;
pub mod plan;
pub mod report;
pub mod scoring;
pub mod signals;
pub mod store;
pub mod study;
pub mod track_file;
pub mod workspace;
