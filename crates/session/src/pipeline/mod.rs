//! The block pipeline: stamped inputs → model → vibration blocks and harmonic
//! levels. Shared by the ROS node, replay and the demo, so that all three give
//! the same outputs for the same inputs.

pub mod clock;
pub mod convert;
mod harmonic_sums;
pub mod inputs;
pub mod order_tracking;
pub mod runner;
pub mod torque_history;

pub use clock::BlockClock;
pub use inputs::{DriveInputs, DriveSample, InputLimits, Interpolation, Rejection};
pub use order_tracking::{OrderTracker, PhaseSample};
pub use runner::{
    BlockOutcome, HarmonicLevel, HarmonicReport, Pipeline, PipelineSettings, VibrationData,
};
