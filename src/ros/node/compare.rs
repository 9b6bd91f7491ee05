//! The node's live comparison (`compare.*` parameters): a measured accelerometer topic,
//! its field read as `gearnoise compare` reads a recording ([`FieldReader`]), held against
//! the node's own VibrationBlocks by [`LiveComparison`] and published as
//! `HarmonicComparison` each time HarmonicSpl is. Bad measured messages are counted and
//! reported on `/diagnostics`; they never stop the node.

use ros2_client::dds::rustdds::mio1::event::Source;
use ros2_client::{Node, Subscription};

use super::topics::subscription;
use crate::compare::signal::{
    log_time_ns, BlockCount, FieldReader, Piece, Request, Sampling, Scaling, StreamSpec,
};
use crate::compare::{unit_scale, LiveComparison};
use crate::config::ParamSet;
use crate::error::{Error, Result};
use crate::pipeline::VibrationData;
use crate::ros::{
    ros2msg_schema, to_cdr_payload, AccelStamped, DiagnosticArray, DiagnosticStatus,
    Float64MultiArray, HarmonicComparison, HarmonicSpl, Imu, KeyValue, RosMessage, Time,
    VibrationBlock,
};
use crate::session::topics::measured_qos;

/// The predicted channels `compare.predicted_field` may name, in [`LiveComparison`] order.
const CHANNELS: [&str; 4] = ["accel_px", "accel_py", "accel_gx", "accel_gy"];

/// The live comparison the `compare.*` parameters ask for.
#[derive(Debug, Clone)]
pub struct CompareConfig {
    /// Measured topic (before remapping).
    pub topic: String,
    /// Its type, `pkg/msg/Type` (one of the registry's `MEASURED_TYPES`).
    pub type_name: String,
    /// The field reader (validated against the type).
    pub reader: FieldReader,
    /// Predicted channel, 0 = a_px … 3 = a_gy.
    pub channel: usize,
    /// Delay removed from the measured stream, s.
    pub delay_s: f64,
}

impl CompareConfig {
    /// The comparison of `params`, None when `compare.measured_topic` is empty; an error
    /// naming the parameter when the field does not exist or is not numeric in the type.
    pub fn from_params(params: &ParamSet) -> Result<Option<CompareConfig>> {
        let topic = params.word("compare.measured_topic").to_string();
        if topic.is_empty() {
            return Ok(None);
        }
        let type_name = params.word("compare.measured_type").to_string();
        let field = params.word("compare.measured_field").to_string();
        let scale = unit_scale(params.word("compare.unit")).map_err(|e| {
            Error::invalid("compare.unit", params.word("compare.unit"), e.to_string())
        })? / params.f64("compare.sensitivity");
        let rate = params.f64("compare.sample_rate_hz");
        let request = Request {
            spec: StreamSpec {
                topic: topic.clone(),
                field: field.clone(),
            },
            scaling: Scaling { scale },
            sampling: Sampling {
                sample_rate_hz: (rate > 0.0).then_some(rate),
            },
        };
        let schema = ros2msg_schema(&type_name)
            .map_err(|e| Error::invalid("compare.measured_type", &type_name, e.to_string()))?;
        let reader = FieldReader::new(&type_name, &schema, &request, "compare.sample_rate_hz")
            .map_err(|e| {
                Error::invalid(
                    "compare.measured_field",
                    &field,
                    format!("a numeric field of {type_name}: {e}"),
                )
            })?;
        let predicted = params.word("compare.predicted_field");
        let channel = CHANNELS
            .iter()
            .position(|c| *c == predicted)
            .ok_or_else(|| {
                Error::invalid("compare.predicted_field", predicted, CHANNELS.join(" | "))
            })?;
        Ok(Some(CompareConfig {
            topic,
            type_name,
            reader,
            channel,
            delay_s: params.f64("compare.delay_s"),
        }))
    }
}

/// A subscription to the measured topic, of the configured type.
pub enum MeasuredSubscription {
    Imu(Subscription<Imu>),
    AccelStamped(Subscription<AccelStamped>),
    Float64MultiArray(Subscription<Float64MultiArray>),
    VibrationBlock(Subscription<VibrationBlock>),
}

/// A measured message as its CDR payload and its header stamp (None for a
/// headerless type), or why it could not be decoded.
pub type MeasuredPayload = std::result::Result<(Vec<u8>, Option<Time>), String>;

fn take_all<M: RosMessage + serde::Serialize + 'static>(
    sub: &Subscription<M>,
    stamp: fn(&M) -> Option<Time>,
    f: &mut impl FnMut(MeasuredPayload),
) {
    for _ in 0..100_000 {
        match sub.take() {
            Ok(Some((m, _))) => f(to_cdr_payload(&m)
                .map(|p| (p, stamp(&m)))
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

/// Counters of the measured stream since the start.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct MeasuredStats {
    /// Messages received.
    pub messages: u64,
    /// Messages rejected (undecodable, empty, non-finite, bad sample rate).
    pub bad: u64,
    /// Why the last one was rejected.
    pub last_bad: Option<String>,
    /// Comparisons published.
    pub comparisons: u64,
}

/// The live comparison's state in the node (no DDS: fed payloads and blocks).
pub struct LiveCompare {
    reader: FieldReader,
    comparison: LiveComparison,
    /// Node-clock ns that model seconds count from (the first predicted block, to the s).
    epoch_ns: Option<u64>,
    /// Time after the last measured sample taken, s since the epoch.
    last_t: f64,
    /// Where headerless blocks start (node-clock ns).
    counted: BlockCount,
    stats: MeasuredStats,
    /// `bad` at the last diagnostics report.
    bad_reported: u64,
}

impl LiveCompare {
    /// The comparison of `config` for a `teeth`-tooth pinion over windows of `revolutions`
    /// revolutions at `harmonics` mesh harmonics.
    pub fn new(config: &CompareConfig, teeth: u32, revolutions: usize, harmonics: usize) -> Self {
        LiveCompare {
            reader: config.reader.clone(),
            comparison: LiveComparison::new(
                teeth,
                revolutions,
                harmonics,
                config.channel,
                config.delay_s,
            ),
            epoch_ns: None,
            last_t: f64::NEG_INFINITY,
            counted: BlockCount::default(),
            stats: MeasuredStats::default(),
            bad_reported: 0,
        }
    }

    /// The counters so far.
    pub fn stats(&self) -> &MeasuredStats {
        &self.stats
    }

    fn rel_s(&self, ns: i64) -> Option<f64> {
        self.epoch_ns.map(|e| (ns - e as i64) as f64 * 1e-9)
    }

    fn reject(&mut self, why: String) {
        self.stats.bad += 1;
        self.stats.last_bad = Some(crate::snippet::snippet(
            &why,
            crate::snippet::MAX_QUOTE_BYTES,
        ));
    }

    /// One measured message (its CDR payload, or why it could not be decoded) received at
    /// `receive_ns` of the node clock.
    pub fn measured(&mut self, payload: std::result::Result<Vec<u8>, String>, receive_ns: u64) {
        self.stats.messages += 1;
        let piece = match payload.and_then(|p| self.reader.read(&p).map_err(|e| e.to_string())) {
            Ok(p) => p,
            Err(e) => return self.reject(e),
        };
        if let Err(e) = self.place(piece, receive_ns) {
            self.reject(e);
        }
    }

    fn place(&mut self, piece: Piece, receive_ns: u64) -> std::result::Result<(), String> {
        let Piece {
            stamp,
            rate,
            values,
        } = piece;
        if values.is_empty() {
            return Err("the field holds no samples".into());
        }
        if let Some(bad) = values.iter().find(|v| !v.is_finite()) {
            return Err(format!("sample {bad}: accepted finite numbers"));
        }
        // Before the first predicted block there is nothing to compare with.
        let Some(received) = self.rel_s(log_time_ns(receive_ns)) else {
            return Ok(());
        };
        let fs = rate.unwrap_or(1.0);
        let t0 = match stamp {
            Some(s) => self.rel_s(s).unwrap_or(received),
            None => {
                let start = self
                    .counted
                    .start(log_time_ns(receive_ns), values.len(), fs);
                self.rel_s(start).unwrap_or(received)
            }
        };
        // Keep time increasing: samples at or before the last one taken are dropped.
        let skip = if t0 > self.last_t - 0.5 / fs {
            0
        } else {
            (((self.last_t - t0) * fs).floor() as usize + 1).min(values.len())
        };
        if skip == values.len() {
            return Err(format!(
                "stamp {:.6} s is not after the previous measured sample: accepted increasing stamps",
                t0
            ));
        }
        let start = t0 + skip as f64 / fs;
        self.comparison.push_measured(start, fs, &values[skip..]);
        self.last_t = t0 + (values.len() - 1) as f64 / fs + 0.5 / fs;
        Ok(())
    }

    /// One predicted block as published.
    pub fn predicted(&mut self, b: &VibrationBlock) {
        let stamp = b.header.stamp.as_nanos().max(0) as u64;
        let epoch = *self.epoch_ns.get_or_insert(stamp - stamp % 1_000_000_000);
        let data = VibrationData {
            start_time: (stamp - epoch.min(stamp)) as f64 * 1e-9,
            sample_rate_hz: b.sample_rate_hz,
            mesh_phase: b.mesh_phase,
            speed_rpm: b.speed_rpm,
            torque_nm: b.torque_nm,
            accel: [
                b.accel_px.clone(),
                b.accel_py.clone(),
                b.accel_gx.clone(),
                b.accel_gy.clone(),
            ],
            bearing_force: Default::default(),
            dte_um: Vec::new(),
        };
        self.comparison.push_predicted(&data);
    }

    /// The comparison to publish with `spl` (its stamp and frame), once both streams fill
    /// a window.
    pub fn comparison(&mut self, spl: &HarmonicSpl) -> Option<HarmonicComparison> {
        let mut c = self.comparison.comparison()?;
        c.header = spl.header.clone();
        self.stats.comparisons += 1;
        Some(c)
    }

    /// Adds the counters to the node's status in `d`; bad messages since the last report
    /// raise an OK status to WARN.
    pub fn annotate(&mut self, d: &mut DiagnosticArray) {
        let Some(status) = d.status.first_mut() else {
            return;
        };
        let s = &self.stats;
        status.values.extend([
            KeyValue::new("compare.measured_messages", s.messages),
            KeyValue::new("compare.bad_measured_messages", s.bad),
            KeyValue::new("compare.comparisons", s.comparisons),
        ]);
        if let Some(why) = &s.last_bad {
            status
                .values
                .push(KeyValue::new("compare.last_bad_measured", why));
            if s.bad > self.bad_reported && status.level == DiagnosticStatus::OK {
                status.level = DiagnosticStatus::WARN;
                status.message = format!(
                    "{} bad measured message(s); last: {why}",
                    s.bad - self.bad_reported
                );
            }
        }
        self.bad_reported = s.bad;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ros::{Header, Shape, Time};

    fn params(sets: &[&str]) -> ParamSet {
        let mut p = ParamSet::nasa_glenn();
        for s in sets {
            p.apply_set(s).unwrap();
        }
        p
    }

    fn config(sets: &[&str]) -> Result<Option<CompareConfig>> {
        CompareConfig::from_params(&params(sets))
    }

    #[test]
    fn off_by_default_and_bad_fields_name_the_parameter() {
        assert!(config(&[]).unwrap().is_none());
        let ok = config(&["compare.measured_topic=/rig/accel"])
            .unwrap()
            .unwrap();
        assert_eq!(ok.type_name, "sensor_msgs/msg/Imu");
        assert!(ok.reader.shape() == Shape::Scalar);
        let cases: [(&str, &str, &str); 3] = [
            (
                "sensor_msgs/msg/Imu",
                "linear_acceleration.w",
                "compare.measured_field",
            ),
            (
                "sensor_msgs/msg/Imu",
                "header.frame_id",
                "compare.measured_field",
            ),
            // An array without a rate field needs compare.sample_rate_hz.
            (
                "std_msgs/msg/Float64MultiArray",
                "data",
                "compare.sample_rate_hz",
            ),
        ];
        for (ty, field, needle) in cases {
            let e = config(&[
                "compare.measured_topic=/rig/accel",
                &format!("compare.measured_type={ty}"),
                &format!("compare.measured_field={field}"),
            ])
            .unwrap_err()
            .to_string();
            assert!(e.contains(needle), "{ty} {field}: {e}");
        }
    }

    fn block(k: u64, n: usize, fs: f64, rpm: f64, teeth: f64, gain: f64) -> VibrationBlock {
        let t0 = 1_700_000_000.0 + k as f64 * n as f64 / fs;
        let rate = teeth * rpm / 60.0;
        let phase0 = (t0 - 1_700_000_000.0) * rate;
        let s: Vec<f64> = (0..n)
            .map(|i| {
                let ph = phase0 + rate * i as f64 / fs;
                gain * ((std::f64::consts::TAU * ph).sin()
                    + 0.5 * (2.0 * std::f64::consts::TAU * ph).cos())
            })
            .collect();
        VibrationBlock {
            header: Header::new(Time::from_secs_f64(t0), "gearbox"),
            sample_rate_hz: fs,
            mesh_phase: phase0,
            speed_rpm: rpm,
            accel_px: s,
            ..VibrationBlock::default()
        }
    }

    #[test]
    fn headerless_blocks_at_a_constant_lag_give_the_gain_and_bad_ones_are_counted() {
        let cfg = config(&[
            "compare.measured_topic=/rig/accel",
            "compare.measured_type=std_msgs/msg/Float64MultiArray",
            "compare.measured_field=data",
            "compare.sample_rate_hz=51200",
        ])
        .unwrap()
        .unwrap();
        let mut live = LiveCompare::new(&cfg, 28, 10, 2);
        let (n, fs) = (512, 51200.0);
        let mut last = None;
        for k in 0..60 {
            let b = block(k, n, fs, 4875.0, 28.0, 1.0);
            live.predicted(&b);
            let m = Float64MultiArray {
                data: b.accel_px.iter().map(|v| 2.0 * v).collect(),
                ..Float64MultiArray::default()
            };
            // Received 13 ms + jitter after the block's end.
            let end = b.header.stamp.as_nanos() as u64 + 10_000_000;
            let jitter = (k % 3) * 2_000_000;
            live.measured(Ok(to_cdr_payload(&m).unwrap()), end + 13_000_000 + jitter);
            let spl = HarmonicSpl::default();
            if let Some(c) = live.comparison(&spl) {
                last = Some(c);
            }
        }
        let c = last.expect("a comparison");
        for d in &c.difference_db {
            assert!((d - 6.0206).abs() < 0.05, "{:?}", c.difference_db);
        }
        live.measured(
            Ok(to_cdr_payload(&Float64MultiArray::default()).unwrap()),
            0,
        );
        live.measured(Err("undecodable".into()), 0);
        assert_eq!(live.stats().bad, 2);
        let mut d = DiagnosticArray {
            status: vec![DiagnosticStatus::default()],
            ..DiagnosticArray::default()
        };
        live.annotate(&mut d);
        assert_eq!(d.status[0].level, DiagnosticStatus::WARN);
    }
}
