//! End-to-end tests: scoring commands (kitti, metrics, register, bench-registration).
