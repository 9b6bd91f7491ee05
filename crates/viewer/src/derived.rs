//! Channels derived from the recorded CDR ones, for Foxglove panels that need no ROS
//! parser: the harmonic levels and the comparison as JSON (`<topic>/json`, JSON
//! schema), and each `/diagnostics` status as a `foxglove.Log` (`/gearnoise/log`).
//! Decoded on the sender thread, never on the session's.

use std::sync::Arc;

use foxglove::messages::{log::Level, Log, Timestamp};
use foxglove::{Channel, Context, PartialMetadata, RawChannel, Schema};
use serde::Serialize;

use crate::messages::{
    from_cdr_payload, DiagnosticArray, DiagnosticStatus, HarmonicComparison, HarmonicSpl,
    RosMessage,
};

/// Topic of the diagnostics log channel.
pub const LOG_TOPIC: &str = "/gearnoise/log";
/// Suffix of the JSON twin of a CDR topic.
pub const JSON_SUFFIX: &str = "/json";

/// A number in JSON: finite, or null (−∞ dB: no level; JSON has no infinities).
const NUMBER: &str = r#"{"type":["number","null"]}"#;
const STAMP: &str = r#"{"type":"object","properties":{"stamp":{"type":"object","properties":{"sec":{"type":"integer"},"nanosec":{"type":"integer"}}},"frame_id":{"type":"string"}}}"#;

/// The JSON schema of `HarmonicSpl` (fields and units as `msgs/msg/HarmonicSpl.msg`).
fn harmonics_schema() -> String {
    let level = [
        "frequency_hz",
        "spl_px_db",
        "spl_py_db",
        "spl_min_db",
        "spl_max_db",
        "accel_px",
        "accel_py",
        "accel_gx",
        "accel_gy",
        "bearing_force_px",
        "bearing_force_py",
        "bearing_force_gx",
        "bearing_force_gy",
    ]
    .map(|f| format!(r#""{f}":{NUMBER}"#))
    .join(",");
    format!(
        r#"{{"title":"gearnoise_msgs/msg/HarmonicSpl","type":"object","properties":{{"header":{STAMP},"speed_rpm":{NUMBER},"torque_nm":{NUMBER},"mesh_frequency_hz":{NUMBER},"revolutions":{{"type":"integer"}},"harmonics":{{"type":"array","items":{{"type":"object","properties":{{"order":{{"type":"integer"}},{level}}}}}}}}}}}"#
    )
}

/// The JSON schema of `HarmonicComparison` (as `msgs/msg/HarmonicComparison.msg`).
fn comparison_schema() -> String {
    let numbers = format!(r#"{{"type":"array","items":{NUMBER}}}"#);
    format!(
        r#"{{"title":"gearnoise_msgs/msg/HarmonicComparison","type":"object","properties":{{"header":{STAMP},"speed_rpm":{NUMBER},"torque_nm":{NUMBER},"mesh_frequency_hz":{NUMBER},"revolutions":{{"type":"integer"}},"delay_s":{NUMBER},"order":{{"type":"array","items":{{"type":"integer"}}}},"measured_db":{numbers},"predicted_db":{numbers},"difference_db":{numbers},"rms_difference_db":{NUMBER}}}}}"#
    )
}

/// What a recorded topic of type `type_name` (`pkg/msg/Type`) derives, if anything.
pub enum Derived {
    Json {
        channel: Arc<RawChannel>,
        to_json: fn(&[u8]) -> Option<Vec<u8>>,
    },
    Log(Channel<Log>),
}

fn json_of<T: RosMessage + Serialize>(payload: &[u8]) -> Option<Vec<u8>> {
    let m: T = from_cdr_payload(payload).ok()?;
    serde_json::to_vec(&m).ok()
}

impl Derived {
    /// The derived channel of `topic` of `type_name` in `ctx` (None: it has none).
    pub fn of(ctx: &Arc<Context>, topic: &str, type_name: &str) -> Option<Derived> {
        let json = |schema: String, to_json: fn(&[u8]) -> Option<Vec<u8>>| {
            let channel = ctx
                .channel_builder(format!("{topic}{JSON_SUFFIX}"))
                .message_encoding("json")
                .schema(Schema::new(type_name, "jsonschema", schema.into_bytes()))
                .build_raw()
                .ok()?;
            Some(Derived::Json { channel, to_json })
        };
        let is = |t: String| t == type_name;
        if is(HarmonicSpl::TYPE.ros2_name()) {
            json(harmonics_schema(), json_of::<HarmonicSpl>)
        } else if is(HarmonicComparison::TYPE.ros2_name()) {
            json(comparison_schema(), json_of::<HarmonicComparison>)
        } else if is(DiagnosticArray::TYPE.ros2_name()) {
            Some(Derived::Log(ctx.channel_builder(LOG_TOPIC).build::<Log>()))
        } else {
            None
        }
    }

    /// Logs what the CDR `payload`, logged at `log_ns`, derives (when anyone listens).
    pub fn log(&self, payload: &[u8], log_ns: u64) {
        let meta = PartialMetadata {
            log_time: Some(log_ns),
        };
        match self {
            Derived::Json { channel, to_json } => {
                if channel.has_sinks() {
                    if let Some(json) = to_json(payload) {
                        channel.log_with_meta(&json, meta);
                    }
                }
            }
            Derived::Log(channel) => {
                if !channel.has_sinks() {
                    return;
                }
                let Ok(d) = from_cdr_payload::<DiagnosticArray>(payload) else {
                    return;
                };
                let stamp = d.header.stamp;
                for s in &d.status {
                    channel.log_with_meta(&log_of(s, stamp.sec, stamp.nanosec), meta);
                }
            }
        }
    }
}

/// A diagnostic status as a log line: level, message, then its key/values.
fn log_of(s: &DiagnosticStatus, sec: i32, nanosec: u32) -> Log {
    let level = match s.level {
        DiagnosticStatus::OK => Level::Info,
        DiagnosticStatus::WARN | DiagnosticStatus::STALE => Level::Warning,
        _ => Level::Error,
    };
    let values: Vec<String> = s
        .values
        .iter()
        .map(|kv| format!("{}={}", kv.key, kv.value))
        .collect();
    Log {
        timestamp: Some(Timestamp::new(sec.max(0) as u32, nanosec)),
        level: level as i32,
        message: format!("{} ({})", s.message, values.join(", ")),
        name: s.name.clone(),
        file: String::new(),
        line: 0,
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn schemas_are_json() {
        for s in [super::harmonics_schema(), super::comparison_schema()] {
            let v: serde_json::Value = serde_json::from_str(&s).expect(&s);
            assert_eq!(v["type"], "object");
        }
    }
}
