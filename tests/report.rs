//! End-to-end tests: report (drive the real `evalctl` binary).
