//! Trajectory file formats: one file per format, and detection by content.
