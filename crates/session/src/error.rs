//! The session layer's error: what a run of the model on streams can fail on.
//! The model's and a bag's errors are wrapped as they are (their messages
//! unchanged), and a comparison that cannot be made keeps its own kind.

use thiserror::Error;

pub use gearnoise_core::error::{compact, Error};
pub use gearnoise_recording::RecordingError;

use crate::compare::CompareError;

/// Why a live run, a replay, a demo or a comparison failed.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum SessionError {
    /// A parameter or an input the model refuses, or an analysis it cannot make.
    #[error(transparent)]
    Model(#[from] Error),
    /// A bag could not be written or read.
    #[error(transparent)]
    Recording(#[from] RecordingError),
    /// Measured and predicted streams cannot be compared.
    #[error(transparent)]
    Compare(CompareError),
}

impl From<CompareError> for SessionError {
    /// A comparison's error; its wrapped bag or model error as such.
    fn from(e: CompareError) -> Self {
        match e {
            CompareError::Bag(e) => SessionError::Recording(e),
            CompareError::Model(e) => SessionError::Model(e),
            other => SessionError::Compare(other),
        }
    }
}

impl SessionError {
    /// The parameter an invalid-parameter error names.
    pub fn parameter_name(&self) -> Option<&str> {
        match self {
            SessionError::Model(e) => e.parameter_name(),
            _ => None,
        }
    }
}

/// Result of the session layer.
pub type Result<T> = std::result::Result<T, SessionError>;
