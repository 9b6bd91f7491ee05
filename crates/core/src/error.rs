//! The error of the bottom layer (configuration and the model): every failure
//! names what was wrong and what is accepted. The layers above wrap it in their
//! own errors (`gearnoise_session::SessionError`, `gearnoise_node::NodeError`);
//! a bag's failures are `gearnoise_recording::RecordingError`.

use thiserror::Error;

/// Errors raised by configuration, model construction and evaluation.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum Error {
    /// A parameter value is outside its accepted range or of the wrong type.
    #[error("invalid parameter `{name}` = {value}: accepted {accepted}")]
    InvalidParameter {
        /// Dotted parameter name, e.g. `gear.module_mm`.
        name: String,
        /// The offending value as the user wrote it.
        value: String,
        /// What would have been accepted.
        accepted: String,
    },
    /// A key in a configuration file or `--set` that no parameter has.
    #[error("unknown parameter `{name}`{value}{hint}")]
    UnknownParameter {
        /// The key as written.
        name: String,
        /// ` = <value>` as written, or empty when the key had no single value.
        value: String,
        /// A "did you mean" suffix, possibly empty.
        hint: String,
    },
    /// A file named by a parameter could not be read or parsed.
    #[error("parameter `{name}`: file {path}: {reason}")]
    File {
        /// Dotted parameter name that named the file (or `--config`).
        name: String,
        /// Path as given.
        path: String,
        /// What went wrong, including the line for CSV rows.
        reason: String,
    },
    /// The requested analysis cannot be carried out for these inputs.
    #[error("{0}")]
    Unsupported(String),
}

/// A number for an error line: as Rust prints it when that is short (`0.32`,
/// `65536`, `1e-6` as `0.000001`), else in exponent form with at most 5
/// significant digits (`1e308`, `5e-324`, `3.3941e144`, `4.3956e-4`), so
/// that no error line prints hundreds of digits.
pub fn compact(v: f64) -> String {
    let plain = v.to_string();
    if plain.len() <= 12 {
        return plain;
    }
    let s = format!("{v:.4e}");
    // 1.0000e308 → 1e308, 3.3940e147 → 3.394e147.
    match s.split_once('e') {
        Some((m, e)) => format!("{}e{e}", m.trim_end_matches('0').trim_end_matches('.')),
        None => s,
    }
}

impl Error {
    /// Shorthand for [`Error::InvalidParameter`].
    pub fn invalid(
        name: impl Into<String>,
        value: impl ToString,
        accepted: impl Into<String>,
    ) -> Self {
        Error::InvalidParameter {
            name: name.into(),
            value: value.to_string(),
            accepted: accepted.into(),
        }
    }

    /// `Ok` when `v` is finite and in [low, high], else [`Error::InvalidParameter`]
    /// naming `name` and the range.
    pub fn check_in_range(name: &str, v: f64, (low, high): (f64, f64)) -> Result<()> {
        if v.is_finite() && v >= low && v <= high {
            Ok(())
        } else {
            Err(Error::invalid(
                name,
                compact(v),
                format!("a number in [{}, {}]", compact(low), compact(high)),
            ))
        }
    }

    /// Shorthand for [`Error::File`].
    pub fn file(name: impl Into<String>, path: impl Into<String>, reason: impl ToString) -> Self {
        Error::File {
            name: name.into(),
            path: path.into(),
            reason: reason.to_string(),
        }
    }
}

impl Error {
    /// The parameter an [`Error::InvalidParameter`] names.
    pub fn parameter_name(&self) -> Option<&str> {
        match self {
            Error::InvalidParameter { name, .. } => Some(name),
            _ => None,
        }
    }
}

/// Result of configuration and the model.
pub type Result<T> = std::result::Result<T, Error>;
