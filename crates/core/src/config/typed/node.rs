//! The node's parameter groups (`node`, `record`, `compare`, `live`): the block loop,
//! recording, the live comparison (docs/node.md) and the live view (docs/live-view.md).

use std::path::PathBuf;

use serde::Deserialize;

use super::choice::{AccelUnit, Compression, Interpolation, MeasuredType, PredictedField};
use super::{optional_path, optional_text};

/// `node.*`: the block loop and input handling (also run by `demo` and `replay`).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NodeParams {
    /// Model time advanced per computed block, ms.
    pub block_duration_ms: f64,
    /// Output sample rate of VibrationBlock, Hz.
    pub sample_rate_hz: f64,
    pub interpolation: Interpolation,
    /// Longest gap in the speed input before outputs stop, s.
    pub input_timeout_s: f64,
    /// Largest accepted distance of an input stamp from the node clock, s.
    pub max_stamp_skew_s: f64,
    /// Publish rate of HarmonicSpl, Hz.
    pub harmonics_rate_hz: f64,
    /// Pinion revolutions of the order-tracking window, rev.
    pub order_revolutions: u32,
    /// Highest accepted pinion speed input, rpm.
    pub max_speed_rpm: f64,
    /// Lowest accepted pinion torque input, N·m.
    pub min_torque_nm: f64,
    /// Highest accepted pinion torque input, N·m.
    pub max_torque_nm: f64,
    /// Joint of JointState inputs that is the pinion shaft.
    pub joint_name: String,
}

/// `record.*`: recording to a rosbag2 MCAP directory.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RecordParams {
    /// Bag directory (`None`: no recording).
    #[serde(deserialize_with = "optional_path")]
    pub dir: Option<PathBuf>,
    pub compression: Compression,
    /// Chunks are written at least this often, s.
    pub flush_interval_s: f64,
    /// New .mcap file after this many MB (0 = never).
    pub split_size_mb: f64,
    /// New .mcap file after this much log time, s (0 = never).
    pub split_duration_s: f64,
}

/// `compare.*`: the live comparison with a measured accelerometer topic.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CompareParams {
    /// Measured topic (`None`: no comparison).
    #[serde(deserialize_with = "optional_text")]
    pub measured_topic: Option<String>,
    pub measured_type: MeasuredType,
    /// Numeric field of the measured messages (dotted path).
    pub measured_field: String,
    pub unit: AccelUnit,
    /// Measured values per `unit`.
    pub sensitivity: f64,
    /// Sample rate of measured blocks without a rate field, Hz (0 = from the message).
    pub sample_rate_hz: f64,
    /// Delay removed from the measured stream, s (positive = measured later).
    pub delay_s: f64,
    pub predicted_field: PredictedField,
}

/// `live.*`: the live view (a Foxglove WebSocket server).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LiveParams {
    /// Serve the recorded topics to Foxglove.
    pub enabled: bool,
    /// Address listened on (IP address or host name).
    pub address: String,
    /// TCP port.
    pub port: u16,
}
