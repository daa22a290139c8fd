//! End-to-end tests: demo (drive the real `evalctl` binary).
