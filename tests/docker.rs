//! End-to-end tests: docker (drive the real `evalctl` binary).
