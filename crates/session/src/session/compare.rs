//! The live comparison as part of the session (`compare.*` parameters): measured
//! messages are session inputs ([`Measured`]), read as `gearnoise compare` reads a
//! recording ([`FieldReader`]), held against the session's own vibration blocks by
//! [`LiveComparison`], and a `HarmonicComparison` is a session output, due with each
//! HarmonicSpl. So a replay of a recording reproduces the live comparisons bit for bit.
//!
//! Time base (docs/compare-json.md, "Time base"): stamps, receive times and the starts
//! of headerless blocks ([`BlockCount`]) are integer ns; each block's start is turned
//! into seconds since the session's epoch once, and its samples follow it by k / rate.

use super::Session;
use crate::compare::blocks::samples_ns;
use crate::compare::signal::{log_time_ns, BlockCount, FieldReader, Piece, Request, Sampling};
use crate::compare::signal::{Scaling, StreamSpec};
use crate::compare::{LiveComparison, G};
use crate::config::choice::{AccelUnit, MeasuredType, PredictedField};
use crate::config::Params;
use crate::error::{Error, Result};
use crate::messages::{ros2msg_schema, HarmonicComparison, Header, Time};
use crate::pipeline::VibrationData;
use crate::snippet::{snippet, MAX_QUOTE_BYTES};

/// Measured samples waiting for the prediction to cover them are kept up to this many
/// (20 s at 51.2 kHz); older ones are dropped, so a prediction that stopped (stale
/// input) cannot make them pile up.
pub const MAX_PENDING_SAMPLES: usize = 1 << 20;

/// One measured message: its CDR payload, of `compare.measured_type`.
#[derive(Debug, Clone, PartialEq)]
pub struct Measured {
    /// The serialized message (CDR, with its 4-byte encapsulation header).
    pub payload: Vec<u8>,
    /// The publish time a recording files it under (None: its receive time): the node
    /// gives `header.stamp` (None for a headerless type), replay the recorded publish
    /// time. Not used by the comparison, which reads the stamp from the payload.
    pub stamp: Option<Time>,
}

/// The live comparison the `compare.*` parameters ask for.
#[derive(Debug, Clone)]
pub struct CompareConfig {
    /// Measured topic (before remapping).
    pub topic: String,
    /// Its type (`compare.measured_type`).
    pub measured_type: MeasuredType,
    /// Its type, `pkg/msg/Type` (the word of `measured_type`).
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
    pub fn from_params(params: &Params) -> Result<Option<CompareConfig>> {
        let c = &params.compare;
        let Some(topic) = c.measured_topic.clone() else {
            return Ok(None);
        };
        let type_name = c.measured_type.word().to_string();
        let field = c.measured_field.clone();
        let unit = match c.unit {
            AccelUnit::MetresPerSecondSquared => 1.0,
            AccelUnit::G => G,
        };
        let scale = unit / c.sensitivity;
        let rate = c.sample_rate_hz;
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
        // The LiveComparison channel order: a_px, a_py, a_gx, a_gy.
        let channel = match c.predicted_field {
            PredictedField::AccelPx => 0,
            PredictedField::AccelPy => 1,
            PredictedField::AccelGx => 2,
            PredictedField::AccelGy => 3,
        };
        Ok(Some(CompareConfig {
            topic,
            measured_type: c.measured_type,
            type_name,
            reader,
            channel,
            delay_s: c.delay_s,
        }))
    }
}

/// Counters of the measured stream since the start.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct MeasuredStats {
    /// Messages received (undecodable ones included).
    pub messages: u64,
    /// Messages rejected (undecodable, empty, non-finite, bad sample rate, not after
    /// the previous sample).
    pub bad: u64,
    /// Why the last one was rejected (a bounded snippet).
    pub last_bad: Option<String>,
    /// Comparisons output.
    pub comparisons: u64,
    /// Blocks whose own `sample_rate_hz` the given `compare.sample_rate_hz` replaced
    /// (levels and times follow the given rate).
    pub replaced_rate_blocks: u64,
    /// The last such block's own rate and the given rate, Hz.
    pub last_replaced_rate_hz: Option<(f64, f64)>,
}

/// The comparison's state in a session.
#[derive(Debug, Clone)]
pub(super) struct SessionComparison {
    config: CompareConfig,
    comparison: LiveComparison,
    /// Time of the last measured sample taken, ns.
    last: Option<i64>,
    /// Where headerless blocks start (node-clock ns).
    counted: BlockCount,
    stats: MeasuredStats,
}

impl SessionComparison {
    /// The comparison of `config` with the pinion and windows of `params`.
    pub(super) fn new(config: CompareConfig, params: &Params) -> Self {
        SessionComparison {
            comparison: LiveComparison::new(
                params.gear.pinion.teeth,
                params.node.order_revolutions as usize,
                params.analysis.harmonics as usize,
                config.channel,
                config.delay_s,
            )
            .with_pending_limit(MAX_PENDING_SAMPLES),
            config,
            last: None,
            counted: BlockCount::default(),
            stats: MeasuredStats::default(),
        }
    }

    pub(super) fn config(&self) -> &CompareConfig {
        &self.config
    }

    pub(super) fn stats(&self) -> &MeasuredStats {
        &self.stats
    }

    /// Counts a measured message that was bad (`why`).
    pub(super) fn reject(&mut self, why: &str) {
        self.stats.bad += 1;
        self.stats.last_bad = Some(snippet(why, MAX_QUOTE_BYTES));
    }

    /// One measured message received at `receive_ns`; `epoch_ns` is the session's time
    /// origin (None before the first drive input: nothing to compare with yet).
    pub(super) fn measured(&mut self, m: &Measured, receive_ns: u64, epoch_ns: Option<u64>) {
        self.stats.messages += 1;
        let piece = match self.config.reader.read(&m.payload) {
            Ok(p) => p,
            Err(e) => return self.reject(&e.to_string()),
        };
        if let (Some(own), Some(given)) = (self.config.reader.replaced_rate(), piece.rate) {
            self.stats.replaced_rate_blocks += 1;
            self.stats.last_replaced_rate_hz = Some((own, given));
        }
        if let Err(e) = self.place(piece, receive_ns, epoch_ns) {
            self.reject(&e);
        }
    }

    fn place(
        &mut self,
        piece: Piece,
        receive_ns: u64,
        epoch_ns: Option<u64>,
    ) -> std::result::Result<(), String> {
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
        let Some(epoch) = epoch_ns else {
            return Ok(());
        };
        let fs = rate.unwrap_or(1.0);
        let t0 = match stamp {
            Some(s) => s,
            None => self
                .counted
                .start(log_time_ns(receive_ns), values.len(), fs),
        };
        // Keep time increasing: samples at or before the last one taken are dropped.
        let skip = match self.last {
            Some(last) if t0 <= last => {
                let behind = (last as i128 - t0 as i128) as f64 * 1e-9 * fs;
                ((behind + 0.5).floor() as usize)
                    .saturating_add(1)
                    .min(values.len())
            }
            _ => 0,
        };
        if skip == values.len() {
            return Err(format!(
                "stamp {:.6} s is not after the previous measured sample: accepted increasing stamps",
                t0 as f64 * 1e-9
            ));
        }
        // Seconds since the epoch, converted once per message.
        let start = (t0 as i128 - epoch as i128) as f64 * 1e-9 + skip as f64 / fs;
        self.comparison.push_measured(start, fs, &values[skip..]);
        self.last = Some(t0.saturating_add(samples_ns(values.len() as u64 - 1, fs)));
        Ok(())
    }

    /// One predicted block, as the session computed it.
    pub(super) fn predicted(&mut self, b: &VibrationData) {
        self.comparison.push_predicted(b);
    }

    /// The comparison due with a HarmonicSpl of `header` (its stamp and frame), once
    /// both streams fill a window.
    pub(super) fn comparison(&mut self, header: &Header) -> Option<HarmonicComparison> {
        let mut c = self.comparison.comparison()?;
        c.header = header.clone();
        self.stats.comparisons += 1;
        Some(c)
    }
}

impl Session {
    /// The live comparison the session makes (None without `compare.measured_topic`).
    pub fn compare_config(&self) -> Option<&CompareConfig> {
        self.compare.as_ref().map(SessionComparison::config)
    }

    /// Counts a measured message that could not even be taken as a payload (`why`):
    /// it is no input (nothing to queue or record), only a bad message.
    pub fn undecodable_measured(&mut self, why: &str) {
        if let Some(c) = self.compare.as_mut() {
            c.stats.messages += 1;
            c.reject(why);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::ParamSet;
    use crate::messages::Shape;

    fn config(sets: &[&str]) -> Result<Option<CompareConfig>> {
        let mut p = ParamSet::nasa_glenn();
        for s in sets {
            p.apply_set(s).unwrap();
        }
        CompareConfig::from_params(&p.typed())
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
}
