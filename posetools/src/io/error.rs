//! Why a trajectory file, or one row of it, could not be read. Every error
//! names the file, and the line (text) or byte offset (recording) where known.

use std::path::PathBuf;

use thiserror::Error;

/// Why one row of a file was refused.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum RowError {
    #[error("found {found} columns, expected {expected}")]
    ColumnCount {
        expected: &'static str,
        found: usize,
    },
    #[error("column {column}: {text:?} is not a number")]
    NotANumber { column: usize, text: String },
    #[error("column {column}: {text:?} is not finite (NaN or infinity are not allowed)")]
    NonFinite { column: usize, text: String },
    #[error("zero-norm quaternion: the orientation is undefined (fix or drop this row)")]
    ZeroQuaternion,
    #[error(
        "timestamp {stamp} is earlier than {previous} on line {previous_line}: \
         timestamps must not go backwards (sort the file by time)"
    )]
    TimeBackwards {
        stamp: f64,
        previous: f64,
        previous_line: usize,
    },
    #[error("the file is not UTF-8 text")]
    NotUtf8,
    #[error(
        "{text:?} is not a timestamp: a frame list has a finite number of seconds first on \
         every line (`timestamp path`, as rgb.txt)"
    )]
    NotAFrameStamp { text: String },
    #[error(
        "no comma in this row: EuRoC csv is comma-separated with integer nanosecond stamps; \
         this looks like a TUM trajectory (space-separated, seconds, `t x y z qx qy qz qw`): \
         use --format tum"
    )]
    NotCsv,
    #[error(
        "timestamp {text:?} is not an integer number of nanoseconds (EuRoC csv stamps are \
         integers, e.g. 1403636579758555392); a decimal stamp in seconds is a TUM trajectory: \
         use --format tum"
    )]
    StampNotInteger { text: String },
    #[error("KITTI times file has {times} entries but the poses file has {poses} rows")]
    TimesMismatch { times: usize, poses: usize },
    #[error(
        "column {column}: {value} cannot be a rotation matrix entry (|r| <= 1): \
         the 3x3 block of a KITTI pose is a rotation"
    )]
    NotARotation { column: usize, value: f64 },
}

/// Why a trajectory file could not be read.
#[derive(Debug, Error)]
pub enum ReadError {
    #[error("cannot read {}: {source}", path.display())]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("{file}:{line}: {kind}")]
    Row {
        file: String,
        line: usize,
        kind: RowError,
    },
    #[error("{file}: {reason}")]
    Format { file: String, reason: String },
    /// A damaged or truncated recording: where, and what was found there.
    #[error("{file}: at byte {offset}: {reason}")]
    Corrupt {
        file: String,
        offset: u64,
        reason: String,
    },
}
