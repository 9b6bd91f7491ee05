//! The ROS side of the application under its old paths: the DDS edge ([`node`], the
//! crate `gearnoise-node`: subscriptions in, a [`crate::session::Session`], publications
//! out; bag playback) and the message types with their CDR, which live one layer down in
//! [`crate::messages`] and are re-exported here (`gearnoise::ros::VibrationBlock`,
//! `gearnoise::ros::cdr`, …), which scripts and tests use. The DDS test peer
//! (`gearnoise probe`) is the test-support crate `gearnoise-probe`.

pub use gearnoise_node as node;

pub use crate::messages::*;
pub use crate::messages::{
    cdr, cdr_decode, cdr_extract, msg_parse, msg_schema, parameter_event, types as messages, value,
};
pub use crate::pipeline::convert;
