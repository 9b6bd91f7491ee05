//! `gearnoise node` with real processes and real DDS, each test inside its own network
//! namespace: outputs, agreement with `analyze`, a speed ramp, bad input, clean shutdown with
//! the recording finished, ROS arguments and parameter services, playback of a bag (wall
//! clock and /clock), interop with Cyclone DDS from Python, the live comparison and the
//! Foxglove live view of node and play. One test binary; a module per concern, the
//! scaffolding in `scene`.

#[path = "../common/mod.rs"]
mod common;

mod compare;
mod live;
mod malformed;
mod outputs;
mod recording;
mod ros;
mod scene;
