//! Stamped drive inputs (shaft speed and torque): validation, ordering, and the
//! speed/torque ramp over a block (held or linearly interpolated).

use thiserror::Error;

use crate::dynamics::simulator::DriveRamp;

/// How inputs between stamped samples are turned into a drive.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Interpolation {
    /// Hold the last sample until the next one.
    Hold,
    /// Interpolate linearly between samples (hold after the last).
    Linear,
}

/// Accepted ranges of the drive inputs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InputLimits {
    /// Highest accepted pinion speed, rpm (speeds must be ≥ 0).
    pub max_speed_rpm: f64,
    /// Accepted pinion torque range, N·m.
    pub min_torque_nm: f64,
    pub max_torque_nm: f64,
    /// Largest accepted step back in time of a stamp, s (older samples are rejected).
    pub max_reorder_s: f64,
}

impl Default for InputLimits {
    fn default() -> Self {
        InputLimits {
            max_speed_rpm: 20_000.0,
            min_torque_nm: 0.0,
            max_torque_nm: 10_000.0,
            max_reorder_s: 0.0,
        }
    }
}

/// Smallest accepted non-zero magnitude of a speed (rpm) or torque (N·m). A float64 whose
/// 1–3 most significant bytes are zero is below it: what the last field of a message cut
/// by 1–3 bytes decodes to when the transport zero-pads it back to 4 bytes without saying
/// so (options 0, which no decoder can tell from valid data; see docs/threat-model.md).
pub const MIN_MAGNITUDE: f64 = 1e-300;

/// Why a drive sample was rejected (counted and reported, never fatal).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum Rejection {
    #[error("{field} = {value} is not a finite number")]
    NotFinite { field: &'static str, value: f64 },
    #[error("{field} = {value} outside the accepted range [{min}, {max}]")]
    OutOfRange {
        field: &'static str,
        value: f64,
        min: f64,
        max: f64,
    },
    #[error(
        "{field} = {value:e} is non-zero but below {MIN_MAGNITUDE:e} in magnitude: accepted 0 \
         or |{field}| ≥ {MIN_MAGNITUDE:e} (a message cut short and zero-padded decodes to such values)"
    )]
    Implausible { field: &'static str, value: f64 },
    #[error("stamp {stamp} s is older than the last accepted stamp {last} s")]
    OutOfOrder { stamp: f64, last: f64 },
}

impl Rejection {
    /// A short counter key: the field or `stamp`.
    pub fn field(&self) -> &'static str {
        match self {
            Rejection::NotFinite { field, .. }
            | Rejection::OutOfRange { field, .. }
            | Rejection::Implausible { field, .. } => field,
            Rejection::OutOfOrder { .. } => "stamp",
        }
    }
}

/// One accepted drive sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DriveSample {
    /// Stamp, s (model time).
    pub time: f64,
    pub speed_rpm: f64,
    pub torque_nm: f64,
}

/// The stamped drive samples received so far (only those still needed are kept).
#[derive(Debug, Clone)]
pub struct DriveInputs {
    limits: InputLimits,
    interpolation: Interpolation,
    samples: Vec<DriveSample>,
}

impl DriveInputs {
    pub fn new(limits: InputLimits, interpolation: Interpolation) -> Self {
        DriveInputs {
            limits,
            interpolation,
            samples: Vec::new(),
        }
    }

    /// Replace the accepted ranges (samples already accepted stay).
    pub fn set_limits(&mut self, limits: InputLimits) {
        self.limits = limits;
    }

    /// Check and store a sample; the last good input stays in force on rejection.
    pub fn push(&mut self, sample: DriveSample) -> Result<(), Rejection> {
        let l = &self.limits;
        for (field, value) in [
            ("stamp", sample.time),
            ("speed_rpm", sample.speed_rpm),
            ("torque_nm", sample.torque_nm),
        ] {
            if !value.is_finite() {
                return Err(Rejection::NotFinite { field, value });
            }
        }
        for (field, value) in [
            ("speed_rpm", sample.speed_rpm),
            ("torque_nm", sample.torque_nm),
        ] {
            if value != 0.0 && value.abs() < MIN_MAGNITUDE {
                return Err(Rejection::Implausible { field, value });
            }
        }
        if !(0.0..=l.max_speed_rpm).contains(&sample.speed_rpm) {
            return Err(Rejection::OutOfRange {
                field: "speed_rpm",
                value: sample.speed_rpm,
                min: 0.0,
                max: l.max_speed_rpm,
            });
        }
        if !(l.min_torque_nm..=l.max_torque_nm).contains(&sample.torque_nm) {
            return Err(Rejection::OutOfRange {
                field: "torque_nm",
                value: sample.torque_nm,
                min: l.min_torque_nm,
                max: l.max_torque_nm,
            });
        }
        if let Some(last) = self.samples.last() {
            if sample.time < last.time - l.max_reorder_s {
                return Err(Rejection::OutOfOrder {
                    stamp: sample.time,
                    last: last.time,
                });
            }
        }
        let at = self.samples.partition_point(|s| s.time <= sample.time);
        self.samples.insert(at, sample);
        Ok(())
    }

    /// The newest accepted sample.
    pub fn latest(&self) -> Option<&DriveSample> {
        self.samples.last()
    }

    /// Index of the sample in force at time t: the last one stamped at or before it.
    fn index_in_force(&self, t: f64) -> Option<usize> {
        self.samples.partition_point(|x| x.time <= t).checked_sub(1)
    }

    /// The sample in force at time t.
    pub fn in_force(&self, t: f64) -> Option<&DriveSample> {
        self.index_in_force(t).map(|j| &self.samples[j])
    }

    /// Speed and torque at time t (None before the first sample).
    pub fn at(&self, t: f64) -> Option<(f64, f64)> {
        let j = self.index_in_force(t)?;
        let a = &self.samples[j];
        match (self.interpolation, self.samples.get(j + 1)) {
            (Interpolation::Linear, Some(b)) if b.time > a.time => {
                let w = (t - a.time) / (b.time - a.time);
                Some((
                    a.speed_rpm + w * (b.speed_rpm - a.speed_rpm),
                    a.torque_nm + w * (b.torque_nm - a.torque_nm),
                ))
            }
            _ => Some((a.speed_rpm, a.torque_nm)),
        }
    }

    /// The drive ramp from t0 to t1: held at the value in force at t0, or
    /// linear between the interpolated values at both ends.
    pub fn ramp(&self, t0: f64, t1: f64) -> Option<DriveRamp> {
        let (s0, q0) = self.at(t0)?;
        let (s1, q1) = match self.interpolation {
            Interpolation::Hold => (s0, q0),
            Interpolation::Linear => self.at(t1).unwrap_or((s0, q0)),
        };
        Some(DriveRamp {
            speed_start_rpm: s0,
            speed_end_rpm: s1,
            torque_start_nm: q0,
            torque_end_nm: q1,
        })
    }

    /// Stamps of the samples strictly inside (t0, t1) at which the drive
    /// changes course: every sample when interpolating, and with hold only
    /// those whose speed or torque differ from the sample before.
    pub fn changes_in(&self, t0: f64, t1: f64) -> Vec<f64> {
        let s = &self.samples;
        let from = s.partition_point(|x| x.time <= t0);
        (from..s.len())
            .take_while(|&j| s[j].time < t1)
            .filter(|&j| match self.interpolation {
                Interpolation::Linear => true,
                Interpolation::Hold => {
                    j == 0
                        || s[j].speed_rpm != s[j - 1].speed_rpm
                        || s[j].torque_nm != s[j - 1].torque_nm
                }
            })
            .map(|j| s[j].time)
            .collect()
    }

    /// Forget samples no longer needed before time t (keeps the one in force).
    pub fn discard_before(&mut self, t: f64) {
        let j = self.samples.partition_point(|x| x.time <= t);
        if j > 1 {
            self.samples.drain(..j - 1);
        }
    }
}
