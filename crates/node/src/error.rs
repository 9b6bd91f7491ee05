//! The DDS edge's error: DDS itself (ros2-client / RustDDS) could not be set up
//! or used, or the session below failed (its error wrapped as it is).

use thiserror::Error;

use gearnoise_core::error::Error as ModelError;
use gearnoise_recording::RecordingError;
use gearnoise_session::SessionError;

/// Why the node, `play` or publishing a session's outputs failed.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum NodeError {
    /// DDS could not be set up or used: what was being done and DDS's own error.
    #[error("DDS: {0}")]
    Dds(String),
    /// The session (parameters, the model, the recording) failed.
    #[error(transparent)]
    Session(#[from] SessionError),
}

impl NodeError {
    /// The DDS error of doing `what`, from anything printable, on one line.
    pub fn dds(what: &str, e: impl std::fmt::Debug) -> Self {
        NodeError::Dds(format!("{what}: {e:?}").replace('\n', " "))
    }
}

impl From<ModelError> for NodeError {
    fn from(e: ModelError) -> Self {
        NodeError::Session(e.into())
    }
}

impl From<RecordingError> for NodeError {
    fn from(e: RecordingError) -> Self {
        NodeError::Session(e.into())
    }
}

/// Result of the DDS edge.
pub type Result<T> = std::result::Result<T, NodeError>;
