//! gearnoise-node: the DDS edge of the virtual sensor, on ros2-client over RustDDS.
//! Only DDS in and out: the node's readers hand each message to a
//! [`gearnoise_session::session::Session`] and its writers publish what the session
//! returns; the model, the comparison and the recording are the session's.
//!
//! - [`dds`]: the DDS context from `ROS_DOMAIN_ID` / `ROS_LOCALHOST_ONLY` /
//!   `ROS_AUTOMATIC_DISCOVERY_RANGE`;
//! - [`ros_args`]: `--ros-args` (remaps, node name and namespace, parameters);
//! - [`params`]: the parameters as ROS 2 parameters, validated;
//! - [`topics`]: typed publishers and subscriptions with the QoS of the topic table
//!   (`gearnoise_session::session::topics`), the spinner thread, the one discovery wait;
//! - [`measured`]: the subscription to the measured topic of the live comparison;
//! - `endpoints`: the node's readers and writers;
//! - [`live`]: the loop of `gearnoise node`; [`play`]: republishing a bag (`gearnoise play`);
//! - [`outputs`]: publishing outputs outside the node loop (`demo --dds`).
//!
//! The DDS test peer (`gearnoise probe`) is the crate `gearnoise-probe`, test support on
//! top of this one.
#![forbid(unsafe_code)]

pub mod dds;
mod endpoints;
pub mod error;
pub mod live;
pub mod measured;
pub mod outputs;
pub mod params;
pub mod play;
pub mod ros_args;
pub mod topics;

pub use dds::DdsEnv;
pub use error::NodeError;
pub use live::{run, NodeSummary};
pub use ros_args::RosArgs;

// The layers below, under the names the modules here use (`crate::config`, …).
use gearnoise_core::config;
use gearnoise_messages as messages;
use gearnoise_recording as recording;
use gearnoise_session::{diagnostics, session};
