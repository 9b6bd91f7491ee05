//! The DDS edge of the virtual sensor: the ROS 2 node ([`node`]: subscriptions
//! in, a [`crate::session::Session`], publications out), the bag player and the
//! test probe. The message types and their CDR live one layer down, in
//! [`crate::messages`]; they are re-exported here under their old paths
//! (`gearnoise::ros::VibrationBlock`, `gearnoise::ros::cdr`, …), which scripts
//! and tests use.

pub mod node;

pub use crate::messages::*;
pub use crate::messages::{
    cdr, cdr_decode, cdr_extract, msg_parse, msg_schema, parameter_event, types as messages, value,
};
pub use crate::pipeline::convert;
