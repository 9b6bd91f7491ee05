//! Known-answer bags for every measured shape `compare` reads (issue 14):
//! the prediction is a sum of mesh harmonics on a slow run-up, the measured
//! stream g × the prediction delayed by d samples (evaluated exactly, so a
//! fractional d is exact too), recorded as headerless f32/f64 blocks, rated
//! blocks, Imu, AccelStamped or AccelWithCovarianceStamped, with receive-time
//! jitter, dropped blocks and a publisher restart, at any epoch and rate.

use std::f64::consts::TAU;
use std::path::Path;

use gearnoise::recording::{BagWriter, TopicSpec, WriterOptions};
use gearnoise::ros::{
    ros2msg_schema, to_cdr_payload, Accel, AccelStamped, Header, Imu, ShaftState, Time, Vector3,
    VibrationBlock,
};
use gearnoise::synthetic::{float32_multi_array_payload, float32_multi_array_schema};

use super::epoch::{float64_multi_array_payload, float64_multi_array_schema};

/// How the measured stream is recorded.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shape {
    /// `std_msgs/msg/Float32MultiArray` blocks, no header, no rate field.
    F32Blocks,
    /// `std_msgs/msg/Float64MultiArray` blocks, no header, no rate field.
    F64Blocks,
    /// VibrationBlock-typed blocks: `header.stamp` and `sample_rate_hz`.
    RatedBlocks,
    /// `sensor_msgs/msg/Imu`, one sample per message.
    Imu,
    /// `geometry_msgs/msg/AccelStamped`, one sample per message.
    AccelStamped,
    /// `geometry_msgs/msg/AccelWithCovarianceStamped`, one sample per message.
    AccelCov,
}

/// Where the speed comes from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Speed {
    /// ShaftState `speed_rpm` in rpm.
    Rpm,
    /// ShaftState `speed_rpm` carrying rev/s, read with `--speed-unit hz`.
    Hz,
    /// A sine tacho (headerless f32 blocks) with this many pulses per revolution.
    Tacho(u32),
}

/// One known-answer run.
#[derive(Debug, Clone)]
pub struct Case {
    pub shape: Shape,
    pub speed: Speed,
    /// Sample rate of both streams, Hz.
    pub fs: f64,
    /// Samples per block.
    pub block: usize,
    /// Order-tracking windows of 10 revolutions the run holds.
    pub windows: usize,
    /// Stamp of the first predicted sample, ns.
    pub epoch_ns: i64,
    /// Measured / predicted.
    pub gain: f64,
    /// Measured later than predicted, samples.
    pub delay: f64,
    /// White noise added to the measured stream, rms / the prediction's rms.
    pub noise: f64,
    /// Receive-time jitter of the measured messages, as a fraction of a
    /// block's duration (every 4th block is received on time).
    pub jitter: f64,
    /// Measured blocks not recorded.
    pub dropped: Vec<usize>,
    /// The publisher pauses after this block for this many blocks (their
    /// samples are lost) and restarts.
    pub restart: Option<(usize, usize)>,
    /// Measured blocks whose samples are NaN.
    pub nan_blocks: Vec<usize>,
    /// Measured blocks recorded twice.
    pub repeated: Vec<usize>,
    /// A measured block recorded after the next one.
    pub swapped: Option<usize>,
    /// The `sample_rate_hz` the measured rated blocks claim (None: `fs`).
    pub claimed_rate_hz: Option<f64>,
}

/// Pinion teeth of the preset.
const TEETH: f64 = 28.0;
/// Harmonic amplitudes, m/s², and phases, rad, of the prediction.
pub const HARMONICS: [(f64, f64); 5] = [(1.0, 0.0), (0.5, 1.0), (0.3, 2.0), (0.2, 3.0), (0.1, 4.0)];
/// 2026-01-01T00:00:00Z, ns.
pub const EPOCH_2026: i64 = 1_767_225_600_000_000_000;

impl Case {
    /// A noiseless, undisturbed case of `shape` at `fs`.
    pub fn new(shape: Shape, fs: f64) -> Case {
        Case {
            shape,
            speed: Speed::Rpm,
            fs,
            block: if fs < 5000.0 { 64 } else { 512 },
            windows: 4,
            epoch_ns: EPOCH_2026 + 123_456_789,
            gain: 1.7,
            delay: 3.0,
            noise: 0.0,
            jitter: 0.3,
            dropped: Vec::new(),
            restart: None,
            nan_blocks: Vec::new(),
            repeated: Vec::new(),
            swapped: None,
            claimed_rate_hz: None,
        }
    }

    /// Start speed, rpm: mesh harmonic 5 at fs / 4.2 at the top speed.
    fn rpm0(&self) -> f64 {
        self.fs / 21.0 * 60.0 / TEETH / 1.04
    }

    /// Length of the run, s.
    fn seconds(&self) -> f64 {
        1.1 * self.windows as f64 * 10.0 * 60.0 / (1.02 * self.rpm0())
    }

    /// Speed at `t` s from the start, rpm: a 4 % run-up.
    fn rpm(&self, t: f64) -> f64 {
        self.rpm0() * (1.0 + 0.04 * t / self.seconds())
    }

    /// Mesh cycles at `t`.
    fn mesh_cycles(&self, t: f64) -> f64 {
        let r0 = self.rpm0() / 60.0;
        TEETH * r0 * (t + 0.02 * t * t / self.seconds())
    }

    /// The prediction at `t`, m/s².
    fn predicted(&self, t: f64) -> f64 {
        let c = self.mesh_cycles(t);
        HARMONICS
            .iter()
            .enumerate()
            .map(|(k, (a, ph))| a * (TAU * (k + 1) as f64 * c + ph).cos())
            .sum()
    }

    fn ns(&self, samples: f64) -> i64 {
        self.epoch_ns + (samples * 1e9 / self.fs).round() as i64
    }

    /// The compare arguments of this case's bag at `bag`.
    pub fn args(&self, bag: &str) -> Vec<String> {
        let mut a: Vec<String> = vec!["compare".into(), bag.into(), "--measured".into()];
        let fs = self.fs.to_string();
        a.push(
            match self.shape {
                Shape::F32Blocks | Shape::F64Blocks => "/rig/accel:data",
                Shape::RatedBlocks => "/rig/accel:accel_px",
                Shape::Imu => "/rig/accel:linear_acceleration.x",
                Shape::AccelStamped => "/rig/accel:accel.linear.x",
                Shape::AccelCov => "/rig/accel:accel.accel.linear.x",
            }
            .into(),
        );
        if matches!(self.shape, Shape::F32Blocks | Shape::F64Blocks) {
            a.extend(["--sample-rate".into(), fs.clone()]);
        }
        match self.speed {
            Speed::Rpm => {}
            Speed::Hz => a.extend(["--speed-unit".into(), "hz".into()]),
            Speed::Tacho(n) => a.extend([
                "--speed".into(),
                "/rig/tacho:data".into(),
                "--tacho-pulses".into(),
                n.to_string(),
                "--tacho-sample-rate".into(),
                fs,
            ]),
        }
        let max_delay = (self.seconds() / 8.0).min(0.1);
        a.extend(["--max-delay".into(), max_delay.to_string(), "--json".into()]);
        a
    }

    /// Writes the bag into `dir`; returns its path.
    pub fn write(&self, dir: &Path) -> String {
        let path = dir.join("known");
        let mut w = BagWriter::create(&path, WriterOptions::default()).unwrap();
        let mut topic = |name: &str, type_name: &str, schema_text: String| {
            let spec = TopicSpec {
                topic: name.into(),
                type_name: type_name.into(),
                schema_text,
                qos_profiles: String::new(),
            };
            w.add_topic(&spec).unwrap()
        };
        let schema = |t: &str| ros2msg_schema(t).unwrap();
        let shaft_t = topic(
            "/rig/shaft_state",
            "gearnoise_msgs/msg/ShaftState",
            schema("gearnoise_msgs/msg/ShaftState"),
        );
        let vib = "gearnoise_msgs/msg/VibrationBlock";
        let pred_t = topic("/gearnoise/vibration", vib, schema(vib));
        let (meas_type, meas_schema) = match self.shape {
            Shape::F32Blocks => (
                "std_msgs/msg/Float32MultiArray",
                float32_multi_array_schema(),
            ),
            Shape::F64Blocks => (
                "std_msgs/msg/Float64MultiArray",
                float64_multi_array_schema(),
            ),
            Shape::RatedBlocks => (vib, schema(vib)),
            Shape::Imu => ("sensor_msgs/msg/Imu", schema("sensor_msgs/msg/Imu")),
            Shape::AccelStamped => (
                "geometry_msgs/msg/AccelStamped",
                schema("geometry_msgs/msg/AccelStamped"),
            ),
            Shape::AccelCov => (
                "geometry_msgs/msg/AccelWithCovarianceStamped",
                accel_cov_schema(),
            ),
        };
        let meas_t = topic("/rig/accel", meas_type, meas_schema);
        let tacho_t = topic(
            "/rig/tacho",
            "std_msgs/msg/Float32MultiArray",
            float32_multi_array_schema(),
        );
        let mut out: Vec<(i64, gearnoise::recording::TopicId, Vec<u8>)> = Vec::new();
        let seconds = self.seconds();
        let header = |ns: i64| Header::new(Time::from_nanos(ns), "gearbox");
        let torque_nm = 45.2;
        let shaft_dt = (seconds / 200.0).min(0.01);
        for k in 0..=((seconds / shaft_dt).ceil() as usize + 1) {
            let t = k as f64 * shaft_dt;
            let ns = self.epoch_ns + (t * 1e9).round() as i64;
            let rpm = self.rpm(t);
            let speed = if self.speed == Speed::Hz {
                rpm / 60.0
            } else {
                rpm
            };
            let msg = ShaftState {
                header: header(ns),
                speed_rpm: speed,
                torque_nm,
            };
            out.push((ns, shaft_t, to_cdr_payload(&msg).unwrap()));
        }
        let blocks = (seconds * self.fs / self.block as f64).ceil() as usize;
        let mut rng = 0x9e37_79b9_7f4a_7c15u64;
        let mut uniform = move || {
            rng ^= rng << 13;
            rng ^= rng >> 7;
            rng ^= rng << 17;
            (rng >> 11) as f64 / (1u64 << 53) as f64
        };
        let rms = (HARMONICS.iter().map(|h| h.0 * h.0).sum::<f64>() / 2.0).sqrt();
        let block_ns = self.block as f64 * 1e9 / self.fs;
        for b in 0..blocks {
            let first = (b * self.block) as f64;
            let t = |i: usize| (first + i as f64) / self.fs;
            let (start_ns, end_ns) = (self.ns(first), self.ns(first + self.block as f64));
            let predicted = VibrationBlock {
                header: header(start_ns),
                sample_rate_hz: self.fs,
                mesh_phase: self.mesh_cycles(t(0)),
                speed_rpm: self.rpm(t(0)),
                torque_nm,
                accel_px: (0..self.block).map(|i| self.predicted(t(i))).collect(),
                ..VibrationBlock::default()
            };
            out.push((end_ns, pred_t, to_cdr_payload(&predicted).unwrap()));
            if let Speed::Tacho(n) = self.speed {
                let tacho: Vec<f64> = (0..self.block)
                    .map(|i| 0.5 + 0.5 * (TAU * n as f64 * self.mesh_cycles(t(i)) / TEETH).sin())
                    .collect();
                out.push((end_ns, tacho_t, float32_multi_array_payload(&tacho)));
            }
            let paused = self
                .restart
                .is_some_and(|(after, n)| b > after && b <= after + n);
            if self.dropped.contains(&b) || paused {
                continue;
            }
            let nan = self.nan_blocks.contains(&b);
            let measured: Vec<f64> = (0..self.block)
                .map(|i| {
                    if nan {
                        return f64::NAN;
                    }
                    let noise = self.noise * rms * 3f64.sqrt() * (2.0 * uniform() - 1.0);
                    self.gain * self.predicted(t(i) - self.delay / self.fs) + noise
                })
                .collect();
            let late = if b % 4 == 0 {
                0
            } else {
                (self.jitter * block_ns * uniform()) as i64
            };
            // A swapped block is received after the next one (its jitter < a block).
            let swapped = self.swapped == Some(b);
            let received = end_ns + late + if swapped { 2 * block_ns as i64 } else { 0 };
            let copies = if self.repeated.contains(&b) { 2 } else { 1 };
            for _ in 0..copies {
                match self.shape {
                    Shape::F32Blocks => {
                        out.push((received, meas_t, float32_multi_array_payload(&measured)))
                    }
                    Shape::F64Blocks => {
                        out.push((received, meas_t, float64_multi_array_payload(&measured)))
                    }
                    Shape::RatedBlocks => {
                        let msg = VibrationBlock {
                            accel_px: measured.clone(),
                            sample_rate_hz: self.claimed_rate_hz.unwrap_or(self.fs),
                            ..predicted.clone()
                        };
                        out.push((received, meas_t, to_cdr_payload(&msg).unwrap()));
                    }
                    Shape::Imu | Shape::AccelStamped | Shape::AccelCov => {
                        for (i, v) in measured.iter().enumerate() {
                            let ns = self.ns(first + i as f64);
                            let payload = scalar_payload(self.shape, header(ns), *v);
                            out.push((received.max(ns), meas_t, payload));
                        }
                    }
                }
            }
        }
        out.sort_by_key(|m| m.0);
        for (ns, t, payload) in out {
            w.write(t, ns as u64, ns as u64, &payload).unwrap();
        }
        w.finish().unwrap();
        path.display().to_string()
    }
}

/// `ros2msg` schema text of `geometry_msgs/msg/AccelWithCovarianceStamped`.
fn accel_cov_schema() -> String {
    let stamped = ros2msg_schema("geometry_msgs/msg/AccelStamped").unwrap();
    let sep = gearnoise::ros::msg_schema::SCHEMA_SEPARATOR;
    let root: Vec<String> = stamped
        .lines()
        .take_while(|l| l.trim_end() != sep)
        .map(|l| {
            let t = l.trim();
            if !t.starts_with('#') && t.split_whitespace().nth(1) == Some("accel") {
                "AccelWithCovariance accel".to_owned()
            } else {
                l.to_owned()
            }
        })
        .collect();
    let deps = &stamped[stamped.find(sep).unwrap()..];
    format!(
        "{}\n{sep}\nMSG: geometry_msgs/AccelWithCovariance\nAccel accel\nfloat64[36] covariance\n{deps}",
        root.join("\n")
    )
}

/// One sample as an Imu, AccelStamped or AccelWithCovarianceStamped payload.
fn scalar_payload(shape: Shape, header: Header, v: f64) -> Vec<u8> {
    let linear = Vector3 {
        x: v,
        ..Vector3::default()
    };
    match shape {
        Shape::Imu => to_cdr_payload(&Imu {
            header,
            linear_acceleration: linear,
            ..Imu::default()
        })
        .unwrap(),
        _ => {
            let mut p = to_cdr_payload(&AccelStamped {
                header,
                accel: Accel {
                    linear,
                    ..Accel::default()
                },
            })
            .unwrap();
            if shape == Shape::AccelCov {
                // AccelWithCovariance: the Accel, then float64[36] (aligned already).
                p.extend([0u8; 288]);
            }
            p
        }
    }
}
