//! How far an algorithm tracked, as its runner reports it: the optional
//! `<run dir>/extra/tracking.json` (docs/runner-api.md), copied into run.json
//! `tracking` after the run.
//!
//! The file is written by a runner inside a container from what the algorithm
//! printed: untrusted. It is read only up to [`MAX_BYTES`], must be one JSON
//! object of the known fields (unknown ones are refused, so a typo is seen),
//! numbers in range, texts short and free of control characters. A file that
//! breaks these rules does not enter run.json; the reason does
//! (`tracking_error`), naming the file and what to fix. It never changes the
//! run's state or its numbers: the analysis counts tracked frames from
//! poses.txt itself.

use std::io::Read;
use std::path::Path;

use serde::{Deserialize, Serialize};

/// File name under the run's `extra/` folder.
pub const TRACKING_JSON: &str = "tracking.json";

/// The largest tracking.json read (a report is a few hundred bytes).
pub const MAX_BYTES: u64 = 64 * 1024;

/// The longest `reason` or `stage` text kept.
pub const MAX_TEXT: usize = 200;

/// A runner's account of the algorithm's tracking (every field optional).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrackingReport {
    /// Whether the algorithm initialised (gave any pose).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub initialised: Option<bool>,
    /// Why tracking ended or never began: "not initialised", "tracking lost", ….
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
    /// The algorithm's own state at the end or at the loss ("STAGE_RELOCALIZING").
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stage: Option<String>,
    /// Frames in the sequence as the runner fed them.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub frames: Option<u64>,
    /// Frames that got a pose.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tracked_frames: Option<u64>,
    /// Index (0-based, rgb.txt order) of the first frame with a pose.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub first_tracked_frame: Option<u64>,
    /// Index of the first frame after the first tracked one without a pose.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub first_lost_frame: Option<u64>,
    /// That frame's timestamp.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub first_lost_stamp: Option<f64>,
}

impl TrackingReport {
    /// One line for people: "not initialised (0 of 150 frames)".
    pub fn summary(&self) -> String {
        let mut s = self.reason.clone().unwrap_or_else(|| "tracked".to_string());
        if let Some(f) = self.first_lost_frame {
            s.push_str(&format!(" at frame {f}"));
        }
        if let Some(st) = &self.stage {
            s.push_str(&format!(" [{st}]"));
        }
        match (self.tracked_frames, self.frames) {
            (Some(t), Some(n)) => s.push_str(&format!(" ({t} of {n} frames)")),
            (Some(t), None) => s.push_str(&format!(" ({t} frames)")),
            _ => {}
        }
        s
    }

    fn check(&self) -> Result<(), String> {
        for (name, text) in [("reason", &self.reason), ("stage", &self.stage)] {
            if let Some(t) = text {
                if t.chars().count() > MAX_TEXT {
                    return Err(format!("`{name}` is longer than {MAX_TEXT} characters"));
                }
                if t.chars().any(char::is_control) {
                    return Err(format!("`{name}` holds a control character"));
                }
            }
        }
        if let (Some(t), Some(n)) = (self.tracked_frames, self.frames) {
            if t > n {
                return Err(format!("`tracked_frames` {t} exceeds `frames` {n}"));
            }
        }
        for (name, idx) in [
            ("first_tracked_frame", self.first_tracked_frame),
            ("first_lost_frame", self.first_lost_frame),
        ] {
            if let (Some(i), Some(n)) = (idx, self.frames) {
                if i >= n {
                    return Err(format!(
                        "`{name}` {i} is not a frame index below `frames` {n}"
                    ));
                }
            }
        }
        if let Some(t) = self.first_lost_stamp {
            if !t.is_finite() {
                return Err("`first_lost_stamp` is not a finite number".into());
            }
        }
        Ok(())
    }
}

/// Read `<run_dir>/extra/tracking.json`: `Ok(None)` when the runner wrote none,
/// `Err` with a sentence naming the file and the fault.
pub fn read(run_dir: &Path) -> Result<Option<TrackingReport>, String> {
    let path = run_dir.join(super::EXTRA_DIR).join(TRACKING_JSON);
    let file = match std::fs::File::open(&path) {
        Ok(f) => f,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(format!("{}: {e}", path.display())),
    };
    let mut bytes = Vec::new();
    file.take(MAX_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| format!("{}: {e}", path.display()))?;
    if bytes.len() as u64 > MAX_BYTES {
        return Err(format!(
            "{}: larger than {MAX_BYTES} bytes; a runner's tracking report is one small JSON object",
            path.display()
        ));
    }
    let rep: TrackingReport = serde_json::from_slice(&bytes).map_err(|e| {
        format!(
            "{}: line {}, column {}: {e} (expected one JSON object of the fields in docs/runner-api.md)",
            path.display(),
            e.line(),
            e.column()
        )
    })?;
    rep.check()
        .map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(Some(rep))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dir_with(text: &[u8]) -> tempfile::TempDir {
        let d = tempfile::tempdir().unwrap();
        std::fs::create_dir_all(d.path().join("extra")).unwrap();
        std::fs::write(d.path().join("extra").join(TRACKING_JSON), text).unwrap();
        d
    }

    #[test]
    fn absent_is_none_and_a_good_report_is_read() {
        let d = tempfile::tempdir().unwrap();
        assert_eq!(read(d.path()), Ok(None));
        let d = dir_with(
            br#"{"frames": 150, "tracked_frames": 0, "initialised": false, "reason": "not initialised"}"#,
        );
        let r = read(d.path()).unwrap().unwrap();
        assert_eq!(r.initialised, Some(false));
        assert_eq!(r.summary(), "not initialised (0 of 150 frames)");
        let d = dir_with(
            br#"{"frames": 798, "tracked_frames": 131, "first_tracked_frame": 2, "first_lost_frame": 133,
                "first_lost_stamp": 1305031106.9, "reason": "tracking lost", "stage": "STAGE_RELOCALIZING"}"#,
        );
        let r = read(d.path()).unwrap().unwrap();
        assert_eq!(
            r.summary(),
            "tracking lost at frame 133 [STAGE_RELOCALIZING] (131 of 798 frames)"
        );
    }

    /// The class of hostile or broken reports: each is refused with the file's
    /// name and a reason, none panics.
    #[test]
    fn hostile_reports_are_refused_naming_the_file() {
        let long = format!(r#"{{"reason": "{}"}}"#, "x".repeat(MAX_TEXT + 1));
        let huge = format!(r#"{{"reason": "x", "stage": "{}"}}"#, " ".repeat(70_000));
        let cases: Vec<(Vec<u8>, &str)> = vec![
            (b"".to_vec(), "line"),
            (b"[1, 2]".to_vec(), "line"),
            (b"{\"reason\": \"x\"".to_vec(), "line"),
            (br#"{"reasn": "typo"}"#.to_vec(), "unknown field"),
            (br#"{"frames": -1}"#.to_vec(), "line"),
            (br#"{"frames": 1e400}"#.to_vec(), "line"),
            (
                br#"{"frames": 10, "tracked_frames": 11}"#.to_vec(),
                "exceeds",
            ),
            (
                br#"{"frames": 10, "first_lost_frame": 10}"#.to_vec(),
                "frame index",
            ),
            (
                br#"{"reason": "a\u001b[31mred"}"#.to_vec(),
                "control character",
            ),
            (br#"{"reason": "two\nlines"}"#.to_vec(), "control character"),
            (long.into_bytes(), "longer than"),
            (huge.into_bytes(), "larger than"),
            (vec![0xff, 0xfe, 0x00], "line"),
        ];
        for (bytes, want) in cases {
            let d = dir_with(&bytes);
            let e = read(d.path()).expect_err(&String::from_utf8_lossy(&bytes));
            assert!(e.contains("tracking.json"), "{e}");
            assert!(e.contains(want), "{want:?} not in {e}");
        }
    }

    #[test]
    fn a_folder_in_place_of_the_file_is_an_error_not_a_panic() {
        let d = tempfile::tempdir().unwrap();
        std::fs::create_dir_all(d.path().join("extra").join(TRACKING_JSON)).unwrap();
        let e = read(d.path()).unwrap_err();
        assert!(e.contains("tracking.json"), "{e}");
    }
}
