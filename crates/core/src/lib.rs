//! gearnoise-core: what every layer of gearnoise stands on. The error type
//! ([`Error`]: each failure names the field and what is accepted), the
//! parameter registry and its values ([`config`]: names, units, ranges,
//! YAML), bounded file reads ([`files`]) and bounded quoting of user data in
//! messages ([`snippet`]). No model, no I/O beyond the files a caller names.
#![forbid(unsafe_code)]

pub mod config;
pub mod error;
pub mod files;
pub mod snippet;

pub use error::{Error, Result};
