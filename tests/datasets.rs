//! End-to-end tests: datasets (drive the real `evalctl` binary).
