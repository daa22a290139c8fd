//! End-to-end tests: slurm (drive the real `evalctl` binary).
