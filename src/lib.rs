//! gearnoise: a virtual sensor for spur-gear structure-borne noise.
//!
//! This crate is the application layer: the CLI ([`cli`]), the ROS 2 node
//! ([`ros`]), charts ([`plots`]), reports and the thesis validation. It
//! stands on the workspace crates under `crates/` (docs/architecture.md
//! shows the layers), whose modules it re-exports under their old names, so
//! `gearnoise::dynamics`, `gearnoise::session`, … are the paths to use.
//!
//! The physics is described in `docs/model.md` (section numbers are cited in
//! the docs of each item).
#![forbid(unsafe_code)]

pub use gearnoise_core::{config, error, files, snippet, Error, Result};
pub use gearnoise_fixtures as synthetic;
pub use gearnoise_messages as messages;
pub use gearnoise_model::{acoustics, analysis, dynamics, excitation, gear};
pub use gearnoise_recording as recording;
pub use gearnoise_session::{compare, demo, pipeline, session};
pub use gearnoise_tables as tables;

pub mod cli;
pub mod plots;
pub mod reports;
pub mod ros;
pub mod run_report;
pub mod validation;
