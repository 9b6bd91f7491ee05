//! A recorded topic as a table (`gearnoise.read_bag`): the node's
//! `VibrationBlock` one row per sample, `HarmonicSpl` one row per (report,
//! harmonic), and any numeric field of any message type (`TOPIC:FIELD`, as
//! `compare --measured` reads it) one row per sample.

use std::path::Path;

use arrow_array::RecordBatch;
use gearnoise_messages::types::{HARMONIC_SPL, VIBRATION_BLOCK};
use gearnoise_messages::{from_cdr_payload, HarmonicSpl, VibrationBlock};
use gearnoise_recording::BagReader;
use gearnoise_session::compare::{read_streams, Request, Sampling, Scaling, StreamSpec};
use gearnoise_session::error::{Error, RecordingError, Result};

use crate::columns::Table;
use crate::harmonics::finish;
use crate::replayed::push_levels;

/// The table of `topic` in the bag (directory or `.mcap`) at `bag`: a
/// VibrationBlock or HarmonicSpl topic by name, or `TOPIC:FIELD` for the
/// samples of one numeric field (values as recorded, unscaled).
pub fn topic_table(bag: &Path, topic: &str) -> Result<RecordBatch> {
    let reader = BagReader::open(bag)?;
    let found = reader.topics().iter().find(|t| t.topic == topic).cloned();
    let Some(info) = found else {
        if topic.contains(':') {
            return field_table(bag, topic);
        }
        let names: Vec<&str> = reader.topics().iter().map(|t| t.topic.as_str()).collect();
        return Err(Error::Unsupported(format!(
            "{topic}: no such topic in {}; accepted one of [{}] or TOPIC:FIELD",
            bag.display(),
            names.join(", ")
        ))
        .into());
    };
    let decode_error = |log_time: u64, e: &dyn std::fmt::Display| {
        RecordingError::new(bag, None, format!("{topic} at log time {log_time} ns: {e}"))
    };
    let mut t = Table::default();
    let mut index = 0u32;
    let ty = info.type_name.as_str();
    if ty != VIBRATION_BLOCK.ros2_name() && ty != HARMONIC_SPL.ros2_name() {
        return Err(Error::Unsupported(format!(
            "{topic}: type {ty}: accepted {} or {} by topic name, any other type as TOPIC:FIELD",
            VIBRATION_BLOCK.ros2_name(),
            HARMONIC_SPL.ros2_name()
        ))
        .into());
    }
    for m in reader.messages() {
        let m = m?;
        if m.topic.topic != topic {
            continue;
        }
        if ty == VIBRATION_BLOCK.ros2_name() {
            let b: VibrationBlock =
                from_cdr_payload(&m.data).map_err(|e| decode_error(m.log_time, &e))?;
            push_block(&mut t, index, m.log_time, &b);
        } else {
            let h: HarmonicSpl =
                from_cdr_payload(&m.data).map_err(|e| decode_error(m.log_time, &e))?;
            push_report(&mut t, index, m.log_time, &h);
        }
        index += 1;
    }
    Ok(finish(t)?)
}

fn log_time(t: &mut Table, ns: u64) {
    t.time_ns("log_time", i64::try_from(ns).ok());
}

/// One row per sample: the block's fields, the sample's stamp (the block's
/// stamp plus k / sample rate, rounded to the ns) and its values (null where
/// the block left an array empty).
fn push_block(t: &mut Table, index: u32, log_ns: u64, b: &VibrationBlock) {
    let arrays: [(&str, &'static str, &[f64]); 9] = [
        ("a_px_mps2", "m/s²", &b.accel_px),
        ("a_py_mps2", "m/s²", &b.accel_py),
        ("a_gx_mps2", "m/s²", &b.accel_gx),
        ("a_gy_mps2", "m/s²", &b.accel_gy),
        ("f_px_n", "N", &b.bearing_force_px),
        ("f_py_n", "N", &b.bearing_force_py),
        ("f_gx_n", "N", &b.bearing_force_gx),
        ("f_gy_n", "N", &b.bearing_force_gy),
        ("dte_um", "µm", &b.dte_um),
    ];
    let len = arrays.iter().map(|a| a.2.len()).max().unwrap_or(0);
    let stamp = b.header.stamp.as_nanos();
    for k in 0..len {
        t.u32("block", "-", Some(index));
        t.u32("sample", "-", Some(k as u32));
        log_time(t, log_ns);
        let offset = (k as f64 * 1e9 / b.sample_rate_hz).round() as i64;
        t.time_ns("time", Some(stamp + offset));
        t.f64("sample_rate_hz", "Hz", Some(b.sample_rate_hz));
        t.f64("block_mesh_phase", "mesh cycles", Some(b.mesh_phase));
        t.f64("speed_rpm", "rpm", Some(b.speed_rpm));
        t.f64("torque_nm", "N·m", Some(b.torque_nm));
        for (name, unit, values) in arrays {
            t.f64(name, unit, values.get(k).copied());
        }
    }
}

/// One row per (report, harmonic), the columns of the replay table.
fn push_report(t: &mut Table, index: u32, log_ns: u64, r: &HarmonicSpl) {
    for h in &r.harmonics {
        t.u32("report", "-", Some(index));
        log_time(t, log_ns);
        t.time_ns("time", Some(r.header.stamp.as_nanos()));
        push_levels(t, r, h);
    }
}

/// `TOPIC:FIELD`: one row per sample, as `compare` reads the stream: the
/// message index, the sample's index in it, its time (the message's stamp,
/// plus k / the block's sample rate where the message gives one) and value.
fn field_table(bag: &Path, spec: &str) -> Result<RecordBatch> {
    let request = Request {
        spec: StreamSpec::parse(spec)?,
        scaling: Scaling { scale: 1.0 },
        sampling: Sampling::default(),
    };
    let streams = read_streams(bag, &[request])?;
    let mut t = Table::default();
    for stream in &streams {
        for (m, &(stamp, rate, first, count)) in stream.pieces.iter().enumerate() {
            for k in 0..count {
                t.u32("message", "-", Some(m as u32));
                t.u32("sample", "-", Some(k as u32));
                let offset = rate.map_or(0, |r| (k as f64 * 1e9 / r).round() as i64);
                t.time_ns("time", Some(stamp + offset));
                t.f64(
                    "value",
                    "as recorded",
                    stream.values.get(first + k).copied(),
                );
            }
        }
    }
    Ok(finish(t)?)
}
