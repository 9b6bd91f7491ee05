//! gearnoise-session: the model run on streams. [`pipeline`] turns message
//! inputs into model inputs and advances the model block by block,
//! [`session`] is the one loop that live runs, replay and the demo share
//! (inputs in, outputs recorded and returned), [`compare`] sets measured
//! streams against predicted ones, [`demo`] drives a built-in rig, and
//! [`diagnostics`] composes the node's `/diagnostics` report from the session's health.
//! No DDS and no plotting: the node and the charts stand on this layer.
#![forbid(unsafe_code)]

pub mod compare;
pub mod demo;
pub mod diagnostics;
pub mod error;
pub mod pipeline;
pub mod session;

// The layers below, under the names the modules here use (`crate::config`, …).
use gearnoise_core::{config, files, snippet};
use gearnoise_messages as messages;
use gearnoise_model::{acoustics, dynamics, excitation, gear};
use gearnoise_recording as recording;

pub use error::SessionError;
