//! The subscription to the measured topic of the live comparison (`compare.measured_topic`
//! of `compare.measured_type`): its messages go to the session as inputs
//! ([`crate::session::compare`] compares them and outputs `HarmonicComparison`; the
//! measured stream's counters reach `/diagnostics` through
//! [`gearnoise_session::diagnostics::annotate`]). Bad measured messages are counted and
//! reported; they never stop the node.

use ros2_client::dds::rustdds::mio1::event::Source;
use ros2_client::{Node, Subscription};

use super::topics::subscription;
use crate::config::choice::MeasuredType;
use crate::error::Result;
use crate::messages::{
    to_cdr_payload, AccelStamped, Float64MultiArray, Imu, RosMessage, Time, VibrationBlock,
};
use crate::session::compare::{CompareConfig, Measured};
use crate::session::topics::MEASURED_QOS;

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
        let q = MEASURED_QOS;
        Ok(match config.measured_type {
            MeasuredType::Imu => Self::Imu(subscription(node, name, q)?),
            MeasuredType::AccelStamped => Self::AccelStamped(subscription(node, name, q)?),
            MeasuredType::Float64MultiArray => {
                Self::Float64MultiArray(subscription(node, name, q)?)
            }
            MeasuredType::VibrationBlock => Self::VibrationBlock(subscription(node, name, q)?),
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
