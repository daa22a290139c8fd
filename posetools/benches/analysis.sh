#!/usr/bin/env bash
# Whole-process benchmark of the analysis commands beside evo 1.38.1.
# Generates 10k/100k/1M-pose TUM pairs (deterministic), times
#   evalctl ape --align sim3, rpe --delta 1 --delta-unit f, and (10k)
#   rpe --all-pairs --delta 10 --delta-unit deg
# against evo_ape/evo_rpe (installed into a venv with pip if missing), with
# peak RSS from /usr/bin/time -v, and the parse speed against a plain parse.
# Not part of the tests. Usage: posetools/benches/analysis.sh [evalctl bench args…]
set -euo pipefail
cd "$(dirname "$0")/../.."
cargo build --release -p evalctl
exec ./target/release/evalctl bench analysis "$@"
