//! End-to-end tests: runs (drive the real `evalctl` binary).
