//! gearnoise: a virtual sensor for spur-gear structure-borne noise.
//!
//! The physics is described in `docs/model.md` (section numbers are cited in
//! the docs of each item). The model is pure: explicit state and parameters in,
//! results out; no I/O, clocks or globals inside `gear`, `excitation` and
//! `acoustics`.
#![forbid(unsafe_code)]

pub mod acoustics;
pub mod analysis;
pub mod cli;
pub mod compare;
pub mod config;
pub mod demo;
pub mod dynamics;
pub mod error;
pub mod excitation;
pub mod files;
pub mod gear;
pub mod messages;
pub mod pipeline;
pub mod plots;
pub mod recording;
pub mod reports;
pub mod ros;
pub mod run_report;
pub mod session;
pub mod snippet;
pub mod validation;

pub use error::{Error, Result};
