//! Streams with known answers, for the tests, the benchmark and the `bags/`
//! fixture: model runs through the node's block pipeline, a "measured" copy
//! with known gains per mesh harmonic, a known delay and added noise, and a
//! bag writer for them (`/rig/shaft_state` ShaftState, `/gearnoise/vibration`
//! VibrationBlock, the measured stream as a VibrationBlock-shaped or a
//! `std_msgs/msg/Float32MultiArray` block topic).

use std::path::Path;

use rustfft::num_complex::Complex;
use rustfft::FftPlanner;

use crate::config::ParamSet;
use crate::demo::RunUp;
use crate::error::Result;
use crate::excitation::undulation::rng::{ln, Xoshiro256StarStar};
use crate::messages::types::{SHAFT_STATE, VIBRATION_BLOCK};
use crate::messages::{ros2msg_schema, to_cdr_payload, CDR_LE_HEADER};
use crate::pipeline::convert::{shaft_state, vibration_block};
use crate::pipeline::{BlockOutcome, DriveSample, Pipeline, PipelineSettings, VibrationData};
use crate::recording::{BagSummary, BagWriter, TopicSpec, WriterOptions};
use crate::session::topics;

/// Topic of the recorded drive.
pub const SHAFT_TOPIC: &str = "/rig/shaft_state";
/// Topic of the predicted blocks.
pub const VIBRATION_TOPIC: &str = "/gearnoise/vibration";

/// `ros2msg` schema text of `std_msgs/msg/Float32MultiArray` with its dependencies.
pub fn float32_multi_array_schema() -> String {
    let sep = crate::messages::msg_schema::SCHEMA_SEPARATOR;
    format!(
        "MultiArrayLayout layout\nfloat32[] data\n{sep}\nMSG: std_msgs/MultiArrayLayout\nMultiArrayDimension[] dim\nuint32 data_offset\n{sep}\nMSG: std_msgs/MultiArrayDimension\nstring label\nuint32 size\nuint32 stride\n"
    )
}

/// CDR payload of a Float32MultiArray with no dimensions and `data`.
pub fn float32_multi_array_payload(data: &[f64]) -> Vec<u8> {
    let mut out = CDR_LE_HEADER.to_vec();
    out.extend(0u32.to_le_bytes()); // dim: empty
    out.extend(0u32.to_le_bytes()); // data_offset
    out.extend((data.len() as u32).to_le_bytes());
    for v in data {
        out.extend((*v as f32).to_le_bytes());
    }
    out
}

/// Runs the pipeline on `drive` (stamped from its first sample) until
/// `duration_s`; returns every computed block.
pub fn model_blocks(
    params: &ParamSet,
    drive: &[DriveSample],
    duration_s: f64,
    settings: PipelineSettings,
) -> Result<Vec<VibrationData>> {
    let mut pipe = Pipeline::new(params, settings)?;
    let mut next = 0;
    let mut out = Vec::new();
    if let Some(first) = drive.first() {
        pipe.push_drive(*first).ok();
        next = 1;
    }
    while pipe.time() + pipe.block_seconds() <= duration_s + 1e-12 {
        while next < drive.len() && drive[next].time <= pipe.time() + 1e-12 {
            pipe.push_drive(drive[next]).ok();
            next += 1;
        }
        if let BlockOutcome::Block(b) = pipe.step_block() {
            out.push(*b);
        }
    }
    Ok(out)
}

/// One channel of consecutive blocks as one sample vector.
pub fn concat(blocks: &[VibrationData], channel: usize) -> Vec<f64> {
    blocks
        .iter()
        .flat_map(|b| b.accel[channel].iter().copied())
        .collect()
}

/// Scales mesh harmonic n of `samples[span]` by `gain_db` for each
/// (n, gain_db): the span holds `cycles` whole mesh cycles at constant speed,
/// so harmonic n is exactly FFT bin n·cycles (and its mirror).
pub fn apply_harmonic_gains(
    samples: &mut [f64],
    span: std::ops::Range<usize>,
    cycles: usize,
    gains_db: &[(usize, f64)],
) {
    let n = span.len();
    let mut planner = FftPlanner::<f64>::new();
    let mut buf: Vec<Complex<f64>> = samples[span.clone()]
        .iter()
        .map(|&v| Complex::new(v, 0.0))
        .collect();
    planner.plan_fft_forward(n).process(&mut buf);
    for &(h, db) in gains_db {
        let g = 10f64.powf(db / 20.0);
        let k = h * cycles;
        if k > 0 && k < n / 2 {
            buf[k] *= g;
            buf[n - k] *= g;
        }
    }
    planner.plan_fft_inverse(n).process(&mut buf);
    for (s, c) in samples[span].iter_mut().zip(&buf) {
        *s = c.re / n as f64;
    }
}

/// `samples` delayed by `delay` samples (the first `delay` repeat sample 0)
/// plus Gaussian noise of RMS `noise_rms` from `seed`.
pub fn delayed_with_noise(samples: &[f64], delay: usize, noise_rms: f64, seed: u64) -> Vec<f64> {
    let mut rng = Xoshiro256StarStar::seed_from_u64(seed);
    let mut gauss = move || {
        // Box–Muller with the portable logarithm.
        let u = rng.next_f64_open0();
        let v = rng.next_f64();
        (-2.0 * ln(u)).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
    };
    (0..samples.len())
        .map(|i| samples[i.saturating_sub(delay)] + noise_rms * gauss())
        .collect()
}

/// Empties every array of `msg` but `accel_px`.
fn keep_only_px(msg: &mut crate::messages::VibrationBlock) {
    for v in [
        &mut msg.accel_py,
        &mut msg.accel_gx,
        &mut msg.accel_gy,
        &mut msg.bearing_force_px,
        &mut msg.bearing_force_py,
        &mut msg.bearing_force_gx,
        &mut msg.bearing_force_gy,
        &mut msg.dte_um,
    ] {
        v.clear();
    }
}

/// How the measured stream is recorded.
#[derive(Debug, Clone, PartialEq)]
pub enum MeasuredTopic {
    /// A VibrationBlock-typed topic, the samples in `accel_px`.
    VibrationBlock(String),
    /// A Float32MultiArray topic of blocks (no rate field), samples / `scale`
    /// (e.g. [`super::G`] for a stream in g).
    Float32Blocks { topic: String, scale: f64 },
}

/// How [`write_bag`] writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BagStyle {
    /// Keep only `accel_px` of the predicted blocks.
    pub slim: bool,
    /// zstd level of the chunks.
    pub compression_level: u32,
}

impl Default for BagStyle {
    /// Slim, zstd level 19 (small fixtures).
    fn default() -> Self {
        BagStyle {
            slim: true,
            compression_level: 19,
        }
    }
}

/// Writes a comparison bag at `dir`: the drive, the predicted blocks (only
/// `accel_px` kept when `style.slim`), and the measured samples (one per predicted
/// sample, cut into blocks of the predicted block length and stamped
/// `offset_s` later than them).
pub fn write_bag(
    dir: &Path,
    drive: &[DriveSample],
    predicted: &[VibrationData],
    measured: (&[f64], &MeasuredTopic, f64),
    style: BagStyle,
) -> Result<BagSummary> {
    write_bag_recording(dir, drive, predicted, measured, style, None)
}

/// [`write_bag`], recording `params` as the parameters the prediction was
/// made with (the node's parameter record), when given.
pub fn write_bag_recording(
    dir: &Path,
    drive: &[DriveSample],
    predicted: &[VibrationData],
    (measured, topic, offset_s): (&[f64], &MeasuredTopic, f64),
    style: BagStyle,
    params: Option<&ParamSet>,
) -> Result<BagSummary> {
    let (metadata_records, opening_messages) = params
        .map(|p| crate::session::recorded_params::parameter_copies(p, None))
        .transpose()?
        .unwrap_or_default();
    let options = WriterOptions {
        compression_level: style.compression_level,
        metadata_records,
        opening_messages,
        ..WriterOptions::default()
    };
    let mut w = BagWriter::create(dir, options)?;
    // The QoS the node offers (and records) on these topics, in full.
    let spec = |topic: &str, type_name: String, schema_text: String| TopicSpec {
        qos_profiles: match type_name.as_str() {
            t if t == SHAFT_STATE.ros2_name() => topics::shaft_state_qos(),
            t if t == VIBRATION_BLOCK.ros2_name() && topic == VIBRATION_TOPIC => {
                topics::vibration_qos()
            }
            _ => topics::measured_qos(),
        }
        .rosbag2_yaml(),
        topic: topic.into(),
        type_name,
        schema_text,
    };
    let schema =
        |t: &crate::messages::RosTypeName| ros2msg_schema(&t.ros2_name()).unwrap_or_default();
    let shaft = w.add_topic(&spec(
        SHAFT_TOPIC,
        SHAFT_STATE.ros2_name(),
        schema(&SHAFT_STATE),
    ))?;
    let vib = w.add_topic(&spec(
        VIBRATION_TOPIC,
        VIBRATION_BLOCK.ros2_name(),
        schema(&VIBRATION_BLOCK),
    ))?;
    let meas = match topic {
        MeasuredTopic::VibrationBlock(t) => w.add_topic(&spec(
            t,
            VIBRATION_BLOCK.ros2_name(),
            schema(&VIBRATION_BLOCK),
        ))?,
        MeasuredTopic::Float32Blocks { topic, .. } => w.add_topic(&spec(
            topic,
            "std_msgs/msg/Float32MultiArray".into(),
            float32_multi_array_schema(),
        ))?,
    };
    let ns = |t: f64| (t.max(0.0) * 1e9).round() as u64;
    let cdr = |r: crate::messages::RosResult<Vec<u8>>| {
        r.map_err(|e| crate::Error::Unsupported(format!("CDR: {e}")))
    };
    let mut d = 0;
    let mut offset = 0;
    for b in predicted {
        while d < drive.len() && drive[d].time <= b.start_time + 1e-12 {
            let t = ns(drive[d].time);
            w.write(shaft, t, t, &cdr(to_cdr_payload(&shaft_state(&drive[d])))?)?;
            d += 1;
        }
        let mut msg = vibration_block(b);
        if style.slim {
            keep_only_px(&mut msg);
        }
        // Logged when the block is due (its end), published at its stamp (its start).
        let end = b.start_time + b.accel[0].len() as f64 / b.sample_rate_hz;
        w.write(vib, ns(end), ns(b.start_time), &cdr(to_cdr_payload(&msg))?)?;
        let len = b.accel[0].len();
        let chunk = &measured[offset.min(measured.len())..(offset + len).min(measured.len())];
        offset += len;
        let mut shifted = b.clone();
        shifted.start_time += offset_s;
        let payload = match topic {
            MeasuredTopic::VibrationBlock(_) => {
                let mut m = vibration_block(&shifted);
                m.accel_px = chunk.to_vec();
                keep_only_px(&mut m);
                cdr(to_cdr_payload(&m))?
            }
            MeasuredTopic::Float32Blocks { scale, .. } => {
                let scaled: Vec<f64> = chunk.iter().map(|v| v / scale).collect();
                float32_multi_array_payload(&scaled)
            }
        };
        // Logged when received, once its last sample is in: a block without a
        // header ends at its log time (publish time = the stamp, or the log time).
        let start = ns(shifted.start_time);
        let end = ns(shifted.start_time + len as f64 / b.sample_rate_hz);
        let publish = match topic {
            MeasuredTopic::VibrationBlock(_) => start,
            MeasuredTopic::Float32Blocks { .. } => end,
        };
        w.write(meas, end, publish, &payload)?;
    }
    w.finish()
}

/// A linear run-up `start_rpm` → `end_rpm` over `seconds` at one torque
/// (N·m), ShaftState at 100 Hz, no surface change.
pub fn run_up(seconds: f64, (start_rpm, end_rpm): (f64, f64), torque_nm: f64) -> RunUp {
    RunUp {
        duration_s: seconds,
        start_rpm,
        end_rpm,
        torque_steps_nm: vec![torque_nm],
        input_rate_hz: 100.0,
        profile_change_s: f64::INFINITY,
    }
}

/// A constant-speed, constant-torque stretch of a drive cycle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plateau {
    /// Pinion speed, rpm.
    pub speed_rpm: f64,
    /// Pinion torque, N·m.
    pub torque_nm: f64,
    /// Length, s.
    pub seconds: f64,
}

/// The speed (rpm) at which a mesh cycle of a `teeth`-tooth pinion lasts
/// exactly `samples` samples at `fs` Hz.
pub fn rpm_for_samples_per_cycle(samples: usize, fs: f64, teeth: u32) -> f64 {
    fs / samples as f64 * 60.0 / f64::from(teeth)
}

/// ShaftState samples at `rate_hz` holding each plateau in turn, with a
/// step between them, stamped from 0.
pub fn plateau_drive(plateaus: &[Plateau], rate_hz: f64) -> Vec<DriveSample> {
    let total: f64 = plateaus.iter().map(|p| p.seconds).sum();
    let n = (total * rate_hz).round() as usize;
    (0..=n)
        .map(|k| {
            let time = k as f64 / rate_hz;
            let mut start = 0.0;
            let mut p = plateaus.last().copied().unwrap_or(Plateau {
                speed_rpm: 0.0,
                torque_nm: 0.0,
                seconds: 0.0,
            });
            for q in plateaus {
                if time < start + q.seconds - 1e-9 {
                    p = *q;
                    break;
                }
                start += q.seconds;
            }
            DriveSample {
                time,
                speed_rpm: p.speed_rpm,
                torque_nm: p.torque_nm,
            }
        })
        .collect()
}

/// A model run on plateaus and its "measured" copy with known answers.
#[derive(Debug, Clone)]
pub struct KnownAnswer {
    /// The drive (ShaftState samples).
    pub drive: Vec<DriveSample>,
    /// The predicted blocks.
    pub blocks: Vec<VibrationData>,
    /// The measured a_px, one sample per predicted sample, m/s².
    pub measured: Vec<f64>,
}

/// Runs the model on `plateaus` (each a whole number of mesh cycles at the
/// output rate long, e.g. from [`rpm_for_samples_per_cycle`]) and makes the
/// measured stream: on each plateau mesh harmonic n scaled by its gain (dB),
/// then delayed by `delay` samples, plus white noise of RMS `noise_fraction`
/// times the RMS of the predicted a_px.
pub fn known_answer(
    params: &ParamSet,
    plateaus: &[Plateau],
    gains_db: &[(usize, f64)],
    delay: usize,
    noise_fraction: f64,
    seed: u64,
) -> Result<KnownAnswer> {
    let settings = PipelineSettings::default();
    let fs = settings.sample_rate_hz;
    let teeth = params.int("gear.pinion.teeth") as u32;
    let drive = plateau_drive(plateaus, 100.0);
    let total: f64 = plateaus.iter().map(|p| p.seconds).sum();
    let blocks = model_blocks(params, &drive, total, settings)?;
    let mut clean = concat(&blocks, 0);
    let rms = (clean.iter().map(|v| v * v).sum::<f64>() / clean.len().max(1) as f64).sqrt();
    let mut start = 0usize;
    for p in plateaus {
        let len = (p.seconds * fs).round() as usize;
        let per_cycle = fs * 60.0 / (p.speed_rpm * f64::from(teeth));
        let cycles = (len as f64 / per_cycle).floor() as usize;
        let span_len = (cycles as f64 * per_cycle).round() as usize;
        let end = (start + span_len).min(clean.len());
        if end > start {
            apply_harmonic_gains(&mut clean, start..end, cycles, gains_db);
        }
        start += len;
    }
    let measured = delayed_with_noise(&clean, delay, noise_fraction * rms, seed);
    Ok(KnownAnswer {
        drive,
        blocks,
        measured,
    })
}

/// A long run without the model, for the benchmark: the speed ramps
/// linearly from `start_rpm` to `end_rpm` over `seconds` (ShaftState at
/// 100 Hz); the predicted a_px is Σ_n A_n cos(2π n Φ(t)) at the exact mesh
/// phase Φ of a `teeth`-tooth pinion, A_n = 10 / n m/s², in blocks of 512
/// samples at `fs`; the measured copy has harmonic n scaled by 1 + 0.1 n and
/// 5 % noise. Returns (drive, predicted blocks, measured samples).
pub fn harmonic_run(
    seconds: f64,
    fs: f64,
    (start_rpm, end_rpm): (f64, f64),
    teeth: u32,
    harmonics: usize,
) -> (Vec<DriveSample>, Vec<VibrationData>, Vec<f64>) {
    let rig = run_up(seconds, (start_rpm, end_rpm), 45.2);
    let drive = rig.samples();
    let z = f64::from(teeth);
    let slope = (end_rpm - start_rpm) / seconds;
    // Φ(t) = z (start t + slope t²/2) / 60.
    let phase = |t: f64| z * (start_rpm * t + 0.5 * slope * t * t) / 60.0;
    let total = (seconds * fs).floor() as usize;
    let block = 512;
    let mut blocks = Vec::with_capacity(total / block);
    let mut measured = Vec::with_capacity(total);
    let mut k = 0;
    while k + block <= total {
        let start_time = k as f64 / fs;
        let mut a = Vec::with_capacity(block);
        for j in 0..block {
            let p = phase((k + j) as f64 / fs);
            let (mut pred, mut meas) = (0.0, 0.0);
            for n in 1..=harmonics {
                let c = (2.0 * std::f64::consts::PI * n as f64 * p).cos() * 10.0 / n as f64;
                pred += c;
                meas += c * (1.0 + 0.1 * n as f64);
            }
            a.push(pred);
            measured.push(meas);
        }
        let (speed_rpm, torque_nm) = rig.drive_at(start_time);
        blocks.push(VibrationData {
            start_time,
            sample_rate_hz: fs,
            mesh_phase: phase(start_time),
            speed_rpm,
            torque_nm,
            accel: [a, Vec::new(), Vec::new(), Vec::new()],
            bearing_force: Default::default(),
            dte_um: Vec::new(),
        });
        k += block;
    }
    let rms = (measured.iter().map(|v| v * v).sum::<f64>() / measured.len().max(1) as f64).sqrt();
    let measured = delayed_with_noise(&measured, 0, 0.05 * rms, 1);
    (drive, blocks, measured)
}

/// Writes the benchmark's bag at `dir` ([`harmonic_run`], 1000 → 5000 rpm,
/// 5 harmonics, zstd level 1) and returns the options to compare it.
pub fn bench_bag(dir: &Path, seconds: f64, fs: f64) -> Result<super::CompareOptions> {
    let (drive, blocks, measured) = harmonic_run(seconds, fs, (1000.0, 5000.0), 28, 5);
    let topic = MeasuredTopic::VibrationBlock("/rig/accel".into());
    let style = BagStyle {
        slim: true,
        compression_level: 1,
    };
    write_bag(dir, &drive, &blocks, (&measured, &topic, 0.0), style)?;
    let request = |topic: &str, field: &str| super::Request {
        spec: super::StreamSpec {
            topic: topic.into(),
            field: field.into(),
        },
        scaling: super::Scaling::default(),
        sampling: super::Sampling::default(),
    };
    Ok(super::CompareOptions {
        measured: request("/rig/accel", "accel_px"),
        predicted: request(VIBRATION_TOPIC, "accel_px"),
        speed: request(SHAFT_TOPIC, "speed_rpm"),
        tacho_pulses_per_rev: None,
        torque: Some(request(SHAFT_TOPIC, "torque_nm")),
        order: super::OrderSettings::default(),
        bins: super::SegmentBins::default(),
        max_delay_s: 0.1,
        replay: None,
    })
}

/// Topic of the fixture's measured stream.
pub const FIXTURE_MEASURED_TOPIC: &str = "/rig/accel_pinion";

/// Writes the `bags/compare_demo` fixture at `dir`: a 3 s run-up
/// 2500 → 4000 rpm at 45.2 N·m through the pipeline at 25.6 kHz
/// (`/gearnoise/vibration`, a_px only, and `/rig/shaft_state`), and a
/// measured-style stream `/rig/accel_pinion` (std_msgs/msg/Float32MultiArray
/// blocks of 256 samples, in g, no rate field: `--sample-rate 25600 --unit g`)
/// made by the model with a stiffer pinion bearing
/// (`bearings.pinion.kx_mn_per_m` = 30 instead of 23), 64 samples (2.5 ms)
/// late, with noise of 5 % of its RMS.
pub fn write_demo_fixture(dir: &Path) -> Result<BagSummary> {
    let rig = run_up(3.0, (2500.0, 4000.0), 45.2);
    let settings = PipelineSettings {
        block_samples: 256,
        sample_rate_hz: 25_600.0,
        ..PipelineSettings::default()
    };
    let drive = rig.samples();
    // The node's parameters that give these settings, recorded in the bag.
    let mut reference = ParamSet::nasa_glenn();
    reference.apply_set("node.sample_rate_hz=25600")?;
    reference.apply_set("node.block_duration_ms=10")?;
    let mut stiffer = reference.clone();
    stiffer.apply_set("bearings.pinion.kx_mn_per_m=30")?;
    let predicted = model_blocks(&reference, &drive, rig.duration_s, settings.clone())?;
    let rig_blocks = model_blocks(&stiffer, &drive, rig.duration_s, settings)?;
    let clean = concat(&rig_blocks, 0);
    let rms = (clean.iter().map(|v| v * v).sum::<f64>() / clean.len().max(1) as f64).sqrt();
    let measured = delayed_with_noise(&clean, 64, 0.05 * rms, 2026);
    let topic = MeasuredTopic::Float32Blocks {
        topic: FIXTURE_MEASURED_TOPIC.into(),
        scale: super::G,
    };
    write_bag_recording(
        dir,
        &drive,
        &predicted,
        (&measured, &topic, 0.0),
        BagStyle::default(),
        Some(&reference),
    )
}
