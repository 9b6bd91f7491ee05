//! The node's side of the live comparison (`compare.*` parameters): the subscription to
//! the measured topic, whose messages go to the session as inputs
//! ([`crate::session::compare`] compares them and outputs `HarmonicComparison`), and the
//! measured stream's counters on `/diagnostics`. Bad measured messages are counted and
//! reported; they never stop the node.

use ros2_client::dds::rustdds::mio1::event::Source;
use ros2_client::{Node, Subscription};

use super::topics::subscription;
use crate::compare::short_number;
use crate::compare::signal::RATE_FIELD;
use crate::error::{Error, Result};
use crate::messages::{
    to_cdr_payload, AccelStamped, DiagnosticArray, DiagnosticStatus, Float64MultiArray, Imu,
    KeyValue, RosMessage, Time, VibrationBlock,
};
use crate::session::compare::{CompareConfig, Measured, MeasuredStats};
use crate::session::topics::measured_qos;

/// A subscription to the measured topic, of the configured type.
pub enum MeasuredSubscription {
    Imu(Subscription<Imu>),
    AccelStamped(Subscription<AccelStamped>),
    Float64MultiArray(Subscription<Float64MultiArray>),
    VibrationBlock(Subscription<VibrationBlock>),
}

/// A measured message as a session input (its CDR payload and header stamp, None for
/// a headerless type), or why it could not be decoded.
pub type MeasuredPayload = std::result::Result<Measured, String>;

fn take_all<M: RosMessage + serde::Serialize + 'static>(
    sub: &Subscription<M>,
    stamp: fn(&M) -> Option<Time>,
    f: &mut impl FnMut(MeasuredPayload),
) {
    for _ in 0..100_000 {
        match sub.take() {
            Ok(Some((m, _))) => f(to_cdr_payload(&m)
                .map(|payload| Measured {
                    payload,
                    stamp: stamp(&m),
                })
                .map_err(|e| e.to_string())),
            Ok(None) => return,
            Err(e) => f(Err(format!("undecodable message: {e:?}"))),
        }
    }
}

impl MeasuredSubscription {
    /// Subscribes to `name` with the type of `config`.
    pub fn new(node: &mut Node, name: &str, config: &CompareConfig) -> Result<Self> {
        let q = measured_qos();
        Ok(match config.type_name.as_str() {
            "sensor_msgs/msg/Imu" => Self::Imu(subscription(node, name, q)?),
            "geometry_msgs/msg/AccelStamped" => Self::AccelStamped(subscription(node, name, q)?),
            "std_msgs/msg/Float64MultiArray" => {
                Self::Float64MultiArray(subscription(node, name, q)?)
            }
            "gearnoise_msgs/msg/VibrationBlock" => {
                Self::VibrationBlock(subscription(node, name, q)?)
            }
            other => {
                return Err(Error::invalid(
                    "compare.measured_type",
                    other,
                    crate::config::registry::MEASURED_TYPES.join(" | "),
                ))
            }
        })
    }

    /// Every waiting message as its CDR payload and stamp (or why it could not be decoded).
    pub fn drain(&self, mut f: impl FnMut(MeasuredPayload)) {
        match self {
            Self::Imu(s) => take_all(s, |m| Some(m.header.stamp), &mut f),
            Self::AccelStamped(s) => take_all(s, |m| Some(m.header.stamp), &mut f),
            Self::Float64MultiArray(s) => take_all(s, |_| None, &mut f),
            Self::VibrationBlock(s) => take_all(s, |m| Some(m.header.stamp), &mut f),
        }
    }

    /// The reader, to register with the poll.
    pub fn source(&mut self) -> &mut dyn Source {
        match self {
            Self::Imu(s) => s,
            Self::AccelStamped(s) => s,
            Self::Float64MultiArray(s) => s,
            Self::VibrationBlock(s) => s,
        }
    }
}

/// Adds the measured stream's counters `s` to the node's status in `d`; bad messages,
/// and blocks whose own sample rate `compare.sample_rate_hz` replaced, since the last
/// report (`reported`: the counters then) raise an OK status to WARN.
pub fn annotate(d: &mut DiagnosticArray, s: &MeasuredStats, reported: &mut MeasuredStats) {
    let Some(status) = d.status.first_mut() else {
        return;
    };
    status.values.extend([
        KeyValue::new("compare.measured_messages", s.messages),
        KeyValue::new("compare.bad_measured_messages", s.bad),
        KeyValue::new("compare.comparisons", s.comparisons),
        KeyValue::new("compare.replaced_rate_blocks", s.replaced_rate_blocks),
    ]);
    let mut warnings = Vec::new();
    if let Some(why) = &s.last_bad {
        status
            .values
            .push(KeyValue::new("compare.last_bad_measured", why));
        if s.bad > reported.bad {
            warnings.push(format!(
                "{} bad measured message(s); last: {why}",
                s.bad - reported.bad
            ));
        }
    }
    if let Some((own, given)) = s.last_replaced_rate_hz {
        if s.replaced_rate_blocks > reported.replaced_rate_blocks {
            warnings.push(format!(
                "{} measured block(s) whose own {RATE_FIELD} ({} Hz) compare.sample_rate_hz {} Hz replaces (levels and times follow compare.sample_rate_hz)",
                s.replaced_rate_blocks - reported.replaced_rate_blocks,
                short_number(own),
                short_number(given)
            ));
        }
    }
    if !warnings.is_empty() && status.level == DiagnosticStatus::OK {
        status.level = DiagnosticStatus::WARN;
        status.message = warnings.join("; ");
    }
    *reported = s.clone();
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An OK status annotated with `stats`.
    fn annotated(stats: &MeasuredStats, reported: &mut MeasuredStats) -> DiagnosticStatus {
        let mut d = DiagnosticArray {
            status: vec![DiagnosticStatus::default()],
            ..DiagnosticArray::default()
        };
        annotate(&mut d, stats, reported);
        d.status.remove(0)
    }

    #[test]
    fn bad_measured_messages_turn_an_ok_status_warn_once() {
        let mut stats = MeasuredStats {
            messages: 12,
            bad: 2,
            last_bad: Some("the field holds no samples".into()),
            comparisons: 3,
            ..MeasuredStats::default()
        };
        let mut reported = MeasuredStats::default();
        let s = &annotated(&stats, &mut reported);
        assert_eq!(s.level, DiagnosticStatus::WARN);
        assert!(s
            .message
            .starts_with("2 bad measured message(s); last: the field"));
        let value = |k: &str| {
            s.values
                .iter()
                .find(|v| v.key == k)
                .map(|v| v.value.clone())
        };
        assert_eq!(value("compare.measured_messages").as_deref(), Some("12"));
        assert_eq!(value("compare.comparisons").as_deref(), Some("3"));
        // No new bad message: OK again, the counters stay.
        assert_eq!(annotated(&stats, &mut reported).level, DiagnosticStatus::OK);
        stats.bad += 1;
        assert!(annotated(&stats, &mut reported)
            .message
            .starts_with("1 bad"));
    }

    #[test]
    fn a_replaced_block_rate_turns_an_ok_status_warn_once() {
        let mut stats = MeasuredStats {
            messages: 5,
            replaced_rate_blocks: 5,
            last_replaced_rate_hz: Some((25_600.0, 51_200.0)),
            ..MeasuredStats::default()
        };
        let mut reported = MeasuredStats::default();
        let s = &annotated(&stats, &mut reported);
        assert_eq!(s.level, DiagnosticStatus::WARN);
        assert_eq!(
            s.message,
            "5 measured block(s) whose own sample_rate_hz (25600 Hz) compare.sample_rate_hz 51200 Hz replaces (levels and times follow compare.sample_rate_hz)"
        );
        assert!(s
            .values
            .iter()
            .any(|v| v.key == "compare.replaced_rate_blocks" && v.value == "5"));
        assert_eq!(annotated(&stats, &mut reported).level, DiagnosticStatus::OK);
        stats.replaced_rate_blocks += 2;
        assert!(annotated(&stats, &mut reported)
            .message
            .starts_with("2 measured block(s)"));
    }
}
