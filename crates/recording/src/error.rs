//! The recording layer's error: which file of a bag, where in it, and what was wrong.

use std::path::Path;

use thiserror::Error;

/// A bag (MCAP file, bag directory or `metadata.yaml`) could not be written or read.
#[derive(Debug, Error, Clone, PartialEq)]
#[error("{path}{}: {reason}", offset_suffix(.offset))]
pub struct RecordingError {
    /// The file or directory concerned.
    pub path: String,
    /// Byte offset in the file where the problem was found, when there is one.
    pub offset: Option<u64>,
    /// What went wrong, on one line.
    pub reason: String,
}

impl RecordingError {
    /// The error of `path` (at `offset`) for `reason`, its line breaks made spaces.
    pub fn new(path: impl AsRef<Path>, offset: Option<u64>, reason: impl ToString) -> Self {
        RecordingError {
            path: path.as_ref().display().to_string(),
            offset,
            reason: reason.to_string().replace('\n', " "),
        }
    }
}

/// ` at offset N`, empty without an offset.
fn offset_suffix(offset: &Option<u64>) -> String {
    offset
        .map(|o| format!(" at offset {o}"))
        .unwrap_or_default()
}

/// Result of the recording layer.
pub type Result<T> = std::result::Result<T, RecordingError>;
