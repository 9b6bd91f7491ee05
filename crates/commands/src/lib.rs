//! gearnoise-commands: what `analyze`, `sweep`, `compare` and `replay`
//! compute from their options, as a library: the parameter sources (preset,
//! files, `--set`, the bag's recorded set), the comparison's options and
//! their checks, the JSON documents and the tables. The CLI (`src/cli/`)
//! parses arguments into these types and prints; the Python package
//! (`python/`) converts keyword arguments into them. One implementation, so
//! both give the same numbers and the same one-line error messages.
#![forbid(unsafe_code)]

pub mod analyze;
pub mod compare;
pub mod replay;
pub mod sources;
pub mod sweep;

pub use sources::{RecordedSources, Sources};
