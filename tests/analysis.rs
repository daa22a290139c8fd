//! End-to-end tests: analysis (drive the real `evalctl` binary).
