//! Rejected inputs: why one input was not applied ([`InputRejection`], the
//! error of validating it) and the record kept of it ([`Rejected`]).

use crate::error::Error;

/// Why an input was not applied: the message field at fault and the reason,
/// with the accepted range. The input has no effect on the model.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{field}: {reason}")]
pub struct InputRejection {
    /// The offending field (e.g. `speed_rpm`, `header.stamp`,
    /// `undulation.pinion.phases_rad`).
    pub field: String,
    /// Why, with the accepted range.
    pub reason: String,
}

impl InputRejection {
    /// A rejection of `field` for `reason`.
    pub fn new(field: impl Into<String>, reason: impl Into<String>) -> Self {
        InputRejection {
            field: field.into(),
            reason: reason.into(),
        }
    }

    /// A rejection for a model error: the field is the parameter the error
    /// names, else `fallback`.
    pub fn of(e: &Error, fallback: &str) -> Self {
        InputRejection::new(e.parameter_name().unwrap_or(fallback), e.to_string())
    }
}

/// A rejected input: counted, reported, and without effect on the model.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Rejected {
    /// Receive time of the message, ns.
    pub receive_ns: u64,
    /// `shaft_state`, `joint_states` or `surface_profile`.
    pub topic_kind: &'static str,
    /// The offending field (e.g. `speed_rpm`, `header.stamp`, `undulation.pinion.phases_rad`).
    pub field: String,
    /// Why, with the accepted range.
    pub reason: String,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_model_error_is_blamed_on_the_parameter_it_names() {
        let bad = Error::invalid("undulation.pinion.phases_rad", "x", "numbers");
        let r = InputRejection::of(&bad, "profile");
        assert_eq!(r.field, "undulation.pinion.phases_rad");
        assert_eq!(r.reason, bad.to_string());
        let other = InputRejection::of(&Error::Unsupported("no".into()), "profile");
        assert_eq!(other.field, "profile");
        assert_eq!(other.to_string(), "profile: no");
    }
}
