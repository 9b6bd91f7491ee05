//! The ROS 2 message layer: the `gearnoise_msgs` messages (the package in
//! `msgs/` of the repository) and the standard types the node uses, mirrored
//! as serde types; their CDR payloads; the `ros2msg` schema text that MCAP
//! recordings carry; and a decoder of CDR payloads driven by parsed `.msg`
//! definitions, for reading any recorded stream.
//!
//! Nothing here opens DDS and nothing knows the model: publishing is left to
//! the node (`gearnoise::ros::node`), which passes these types to `ros2_client`
//! (with the `dds` feature every message implements `ros2_client::Message`;
//! without it this crate does not link the DDS stack); turning them into model
//! inputs is `gearnoise_session::pipeline::convert`'s. Recording, compare, the
//! session and the node all stand on this layer.

#![forbid(unsafe_code)]

pub mod cdr;
mod cdr_cursor;
pub mod cdr_decode;
pub mod cdr_extract;
pub mod msg_parse;
pub mod msg_schema;
pub mod parameter_event;
pub mod types;
pub mod value;

// The layer below, under the name the modules here use (`crate::config`).
use gearnoise_core::config;

pub use cdr::{from_cdr_payload, to_cdr_payload, CDR_BE_HEADER, CDR_LE_HEADER};
pub use cdr_decode::{decode_body, decode_payload};
pub use cdr_extract::{Extractor, Shape};
pub use msg_schema::{parse_msg, ros2msg_schema, MsgSet, MsgSpec};
pub use parameter_event::{Parameter, ParameterEvent, ParameterValue};
pub use types::{
    Accel, AccelStamped, Clock, DiagnosticArray, DiagnosticStatus, Float64MultiArray,
    HarmonicComparison, HarmonicLevel, HarmonicSpl, Header, Imu, JointState, KeyValue,
    MultiArrayDimension, MultiArrayLayout, Quaternion, RosMessage, RosTypeName, ShaftState,
    StringMsg, SurfaceProfile, Time, Vector3, VibrationBlock,
};
pub use value::{to_value, Value};

use thiserror::Error;

/// Errors of the ROS message layer: (de)serialisation, `.msg` parsing and
/// schema-driven decoding. Each names what was wrong and what is accepted.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum RosError {
    /// CDR (de)serialisation through serde failed.
    #[error("CDR: {0}")]
    Cdr(String),
    /// A payload does not start with a CDR encapsulation header.
    #[error("payload: {0}")]
    Payload(String),
    /// A `.msg` definition or an MCAP `ros2msg` schema text is malformed.
    #[error("{type_name}: line {line}: {reason}")]
    MsgParse {
        /// `pkg/Type` of the definition (or of the schema text's main type).
        type_name: String,
        /// 1-based line number within that definition's text.
        line: usize,
        /// What is wrong and what is accepted.
        reason: String,
    },
    /// A message type that is not among the known definitions.
    #[error(
        "unknown message type `{0}`: accepted `pkg/Type` or `pkg/msg/Type` of a known definition"
    )]
    UnknownType(String),
    /// A payload does not match the definition it is decoded with.
    #[error("decoding {type_name} at byte {offset} of the CDR body: {reason}")]
    Decode {
        /// `pkg/Type` being decoded (the outermost type).
        type_name: String,
        /// Offset in the CDR body (after the 4-byte encapsulation header).
        offset: usize,
        /// What is wrong.
        reason: String,
    },
    /// A value cannot be represented as a ROS message [`Value`].
    #[error("value: {0}")]
    Value(String),
}

impl serde::ser::Error for RosError {
    fn custom<T: std::fmt::Display>(msg: T) -> Self {
        RosError::Value(msg.to_string())
    }
}

/// Result of the ROS message layer.
pub type RosResult<T> = std::result::Result<T, RosError>;
