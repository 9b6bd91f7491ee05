//! Signals picked out of a recording by `TOPIC:FIELD`: any message type whose
//! `ros2msg` schema the bag carries. A scalar field gives one sample per
//! message, stamped with the message's `header.stamp` (or its log time when
//! it has no header); a numeric array gives a block of samples, the first at
//! the stamp, spaced by the block's sample-rate field (`sample_rate_hz` when
//! the type has one) or by a given sample rate; blocks without a header are
//! placed by [`super::blocks::place`] (ending at their log time, then by
//! the count of samples, with lost blocks and restarts found from all the log
//! times; the node, which cannot look ahead, uses [`BlockCount`]).
//!
//! Time base: stamps and log times stay integer nanoseconds until a stream
//! becomes a [`Signal`]; sample indices come from integer differences of
//! them, and the seconds of a signal or track count from a whole-second
//! `origin_ns` near its start (never f64 seconds of Unix time, whose ulp is
//! 2.4e-7 s in 2026), so no rounding accumulates over blocks.

use std::collections::HashMap;
use std::path::Path;

use super::blocks::{Placement, Received};
use super::CompareError;
use crate::recording::BagReader;
use crate::ros::{Extractor, MsgSet, Shape};

/// Standard gravity, m/s² (docs/model.md §9).
pub const G: f64 = 9.80665;

/// A stream named on the command line: `TOPIC:FIELD`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct StreamSpec {
    /// Topic, e.g. `/rig/accel_pinion`.
    pub topic: String,
    /// Dotted field path, e.g. `linear_acceleration.x`.
    pub field: String,
}

impl StreamSpec {
    /// Parses `TOPIC:FIELD`.
    pub fn parse(text: &str) -> Result<StreamSpec, CompareError> {
        match text.split_once(':') {
            Some((topic, field)) if topic.starts_with('/') && !field.is_empty() => Ok(StreamSpec {
                topic: topic.to_owned(),
                field: field.to_owned(),
            }),
            _ => Err(CompareError::Field {
                stream: text.to_owned(),
                reason: "accepted TOPIC:FIELD, e.g. /rig/accel_pinion:linear_acceleration.x".into(),
            }),
        }
    }
}

impl std::fmt::Display for StreamSpec {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}:{}", self.topic, self.field)
    }
}

/// How a recorded number becomes the quantity compared: value × `scale`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scaling {
    /// Factor to m/s² (or to rpm for a speed), e.g. [`G`] for a stream in g.
    pub scale: f64,
}

impl Default for Scaling {
    fn default() -> Self {
        Scaling { scale: 1.0 }
    }
}

/// How a stream is sampled: a block rate field, a given rate, or neither.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Sampling {
    /// Sample rate, Hz, for block fields without a rate field and for scalar
    /// fields (otherwise estimated from the stamps).
    pub sample_rate_hz: Option<f64>,
}

/// A stream read from the bag: pieces (one per message) into one value list.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RawStream {
    /// What was asked for.
    pub name: String,
    /// Per message: stamp (ns), sample rate of its block (Hz, None for a
    /// scalar), first index into `values`, number of values.
    pub pieces: Vec<(i64, Option<f64>, usize, usize)>,
    /// Every value, already scaled.
    pub values: Vec<f64>,
    /// Headerless blocks inferred lost between received ones.
    pub lost_blocks: u64,
    /// Restarts of the count of a headerless stream.
    pub restarts: usize,
    /// Warnings found while reading (lost blocks, restarts).
    pub notes: Vec<String>,
}

/// Uniformly sampled signal, m/s².
#[derive(Debug, Clone, PartialEq)]
pub struct Signal {
    /// What it is (`TOPIC:FIELD`).
    pub name: String,
    /// Time of sample 0, s after `origin_ns`.
    pub t0: f64,
    /// What t = 0 is, ns (of the bag's clock, e.g. Unix time).
    pub origin_ns: i64,
    /// Bad input found in the stream, one line each (see [`super::quality`]).
    pub warnings: Vec<String>,
    /// Sample rate, Hz.
    pub fs: f64,
    /// Samples; NaN where the recording had a gap (for scalar streams, gaps
    /// of up to [`MAX_FILLED_GAP`] samples are interpolated).
    pub samples: Vec<f64>,
}

impl Signal {
    /// Time of the last sample, s after `origin_ns`.
    pub fn end(&self) -> f64 {
        self.t0 + (self.samples.len().max(1) - 1) as f64 / self.fs
    }

    /// `t` (s after `origin_ns`) on the bag's clock, s: for messages only.
    pub fn clock_s(&self, t: f64) -> f64 {
        self.origin_ns as f64 * 1e-9 + t
    }
}

/// A slowly varying quantity (speed in rpm, torque in N·m) at its stamps.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Track {
    /// What it is (`TOPIC:FIELD`).
    pub name: String,
    /// Stamps, s after the origin of the signals it goes with, increasing.
    pub times: Vec<f64>,
    /// Values.
    pub values: Vec<f64>,
}

impl Track {
    /// Linear interpolation at `t`, held constant outside the stamps.
    pub fn at(&self, t: f64) -> f64 {
        let i = self.times.partition_point(|&s| s <= t);
        if i == 0 {
            return self.values.first().copied().unwrap_or(f64::NAN);
        }
        if i == self.times.len() {
            return self.values[i - 1];
        }
        let (t0, t1) = (self.times[i - 1], self.times[i]);
        let w = if t1 > t0 { (t - t0) / (t1 - t0) } else { 0.0 };
        self.values[i - 1] + w * (self.values[i] - self.values[i - 1])
    }
}

/// A request for one stream of the bag.
#[derive(Debug, Clone)]
pub struct Request {
    /// Which stream.
    pub spec: StreamSpec,
    /// Its scaling.
    pub scaling: Scaling,
    /// Its sampling.
    pub sampling: Sampling,
}

/// The field a block's sample rate is read from, when the type has it.
pub const RATE_FIELD: &str = "sample_rate_hz";

/// One numeric field read out of CDR payloads of one message type, with the
/// stamp and block sample rate that go with it (the same reading for a bag's
/// messages and for the node's live subscription).
#[derive(Debug, Clone)]
pub struct FieldReader {
    spec: StreamSpec,
    type_name: String,
    extractor: Extractor,
    has_stamp: bool,
    has_rate: bool,
    shape: Shape,
    scale: f64,
    sample_rate_hz: Option<f64>,
    scratch: Vec<Vec<f64>>,
}

/// What one message holds of a [`FieldReader`]'s field.
#[derive(Debug, Clone, PartialEq)]
pub struct Piece {
    /// `header.stamp`, ns (None when the type has no header).
    pub stamp: Option<i64>,
    /// Sample rate of the block, Hz (None for a scalar field).
    pub rate: Option<f64>,
    /// The values, already scaled.
    pub values: Vec<f64>,
}

fn field_error(spec: &StreamSpec, reason: impl Into<String>) -> CompareError {
    CompareError::Field {
        stream: spec.to_string(),
        reason: reason.into(),
    }
}

impl FieldReader {
    /// A reader of `req`'s field from messages of `type_name`, whose
    /// `ros2msg` schema text is `schema_text`. `rate_hint` names where a
    /// missing sample rate is given (an option or a parameter).
    pub fn new(
        type_name: &str,
        schema_text: &str,
        req: &Request,
        rate_hint: &str,
    ) -> Result<FieldReader, CompareError> {
        let set = MsgSet::from_ros2msg_schema(type_name, schema_text)
            .map_err(|e| field_error(&req.spec, format!("schema of {type_name}: {e}")))?;
        let spec = set
            .get(type_name)
            .ok_or_else(|| field_error(&req.spec, format!("no definition of {type_name}")))?;
        let has_stamp = spec.field("header").is_some_and(
            |f| matches!(&f.ty.base, crate::ros::msg_schema::BaseType::Msg(t) if t.name == "Header"),
        );
        let has_rate = spec.field(RATE_FIELD).is_some();
        let mut paths = vec![req.spec.field.as_str()];
        if has_stamp {
            paths.extend(["header.stamp.sec", "header.stamp.nanosec"]);
        }
        if has_rate {
            paths.push(RATE_FIELD);
        }
        let extractor = Extractor::new(&set, type_name, &paths)
            .map_err(|e| field_error(&req.spec, e.to_string()))?;
        let shape = extractor.shapes()[0];
        if shape == Shape::Array && !has_rate && req.sampling.sample_rate_hz.is_none() {
            return Err(field_error(
                &req.spec,
                format!(
                    "`{}` is an array and {type_name} has no `{RATE_FIELD}` field; give its sample rate ({rate_hint})",
                    req.spec.field
                ),
            ));
        }
        Ok(FieldReader {
            spec: req.spec.clone(),
            type_name: type_name.to_owned(),
            extractor,
            has_stamp,
            has_rate,
            shape,
            scale: req.scaling.scale,
            sample_rate_hz: req.sampling.sample_rate_hz,
            scratch: vec![Vec::new(); 4],
        })
    }

    /// The message type read.
    pub fn type_name(&self) -> &str {
        &self.type_name
    }

    /// Whether the field is one value per message or a block.
    pub fn shape(&self) -> Shape {
        self.shape
    }

    /// Reads one CDR payload.
    pub fn read(&mut self, payload: &[u8]) -> Result<Piece, CompareError> {
        self.scratch.iter_mut().for_each(Vec::clear);
        self.extractor
            .extract(payload, &mut self.scratch)
            .map_err(|e| field_error(&self.spec, e.to_string()))?;
        // sec (int32) and nanosec (uint32) are exact in f64.
        let stamp = self
            .has_stamp
            .then(|| self.scratch[1][0] as i64 * 1_000_000_000 + self.scratch[2][0] as i64);
        let rate = match self.shape {
            Shape::Scalar => None,
            Shape::Array => {
                let rate_slot = if self.has_stamp { 3 } else { 1 };
                let own = self.has_rate.then(|| self.scratch[rate_slot][0]);
                let (low, high) = super::SAMPLE_RATE_RANGE_HZ;
                match self.sample_rate_hz.or(own) {
                    Some(r) if (low..=high).contains(&r) => Some(r),
                    r => {
                        let r = r.map_or("none".into(), super::short_number);
                        return Err(field_error(
                            &self.spec,
                            format!(
                                "block {RATE_FIELD} {r} Hz; accepted a number in [{}, {}] Hz",
                                super::short_number(low),
                                super::short_number(high)
                            ),
                        ));
                    }
                }
            }
        };
        let s = self.scale;
        Ok(Piece {
            stamp,
            rate,
            values: self.scratch[0].iter().map(|v| v * s).collect(),
        })
    }
}

/// A headerless block further than this from where the count of samples puts it
/// (a gap, a restart of the publisher) restarts the count at its receive time, ns.
pub const MAX_COUNT_DRIFT_NS: i64 = 250_000_000;

/// Nanoseconds of `samples` samples at `fs` Hz, rounded.
fn samples_ns(samples: u64, fs: f64) -> i64 {
    (samples as f64 * 1e9 / fs).round() as i64
}

/// Where the blocks of a stream without `header.stamp` start: a block ends
/// when it is received, and the next follows on by the count of samples
/// (exact spacing, whatever the receive jitter) while that stays within
/// [`MAX_COUNT_DRIFT_NS`] of its own receive time. The same rule live (the
/// node's comparison) and offline (`compare` on the recording). Integer
/// throughout: the start of block k is the anchor (ns) plus the samples
/// counted since it, converted once, so nothing accumulates in rounding.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct BlockCount {
    /// Start of the count (ns) and the rate it counts at (Hz).
    anchor: Option<(i64, f64)>,
    /// Samples counted since the anchor.
    counted: u64,
}

impl BlockCount {
    /// The start (ns) of a block of `samples` samples at `fs` Hz received at `received_ns`.
    pub fn start(&mut self, received_ns: i64, samples: usize, fs: f64) -> i64 {
        let n = samples as u64;
        let duration = samples_ns(n, fs);
        if let Some((anchor, rate)) = self.anchor {
            let start = anchor.saturating_add(samples_ns(self.counted, fs));
            let drift = start.saturating_add(duration).abs_diff(received_ns);
            if rate == fs && drift <= MAX_COUNT_DRIFT_NS as u64 {
                self.counted += n;
                return start;
            }
        }
        let start = received_ns.saturating_sub(duration);
        self.anchor = Some((start, fs));
        self.counted = n;
        start
    }
}

/// A warning for headerless blocks `received` as `placed` when blocks were
/// lost, the count restarted, or the samples arrived at a rate more than
/// [`super::quality::RATE_TOLERANCE`] off their given one.
fn headerless_note(name: &str, received: &[Received], placed: &Placement) -> Option<String> {
    let (first, last) = (received.first()?, received.last()?);
    let (t0, t1) = (first.received_ns, last.received_ns);
    let samples: usize = received.iter().skip(1).map(|r| r.samples).sum();
    let arrived_hz = samples as f64 * 1e9 / (t1 - t0).max(1) as f64;
    let off = (arrived_hz / first.fs - 1.0).abs() > super::quality::RATE_TOLERANCE;
    (placed.lost_blocks > 0 || placed.restarts > 0 || (off && received.len() > 10)).then(|| {
        format!(
            "{name}: {} headerless blocks lost (gaps), {} restarts of the count, samples arriving at {arrived_hz:.1} Hz for a given {} Hz, in {:.3}–{:.3} s (lost blocks, a publisher restart or a wrong rate)",
            placed.lost_blocks,
            placed.restarts,
            first.fs,
            t0 as f64 * 1e-9,
            t1 as f64 * 1e-9
        )
    })
}

/// A log time (ns, unsigned) as signed ns; past 2262 it saturates.
pub fn log_time_ns(log_time: u64) -> i64 {
    i64::try_from(log_time).unwrap_or(i64::MAX)
}

/// Reads every requested stream in one pass over the bag at `path`.
pub fn read_streams(path: &Path, requests: &[Request]) -> Result<Vec<RawStream>, CompareError> {
    let reader = BagReader::open(path).map_err(CompareError::Bag)?;
    let mut jobs: HashMap<String, Vec<(usize, FieldReader)>> = HashMap::new();
    for (slot, req) in requests.iter().enumerate() {
        let topic = reader
            .topics()
            .iter()
            .find(|t| t.topic == req.spec.topic)
            .ok_or_else(|| {
                let names: Vec<&str> = reader.topics().iter().map(|t| t.topic.as_str()).collect();
                CompareError::Topic {
                    stream: req.spec.to_string(),
                    reason: format!(
                        "no topic {} in {}; it has: {}",
                        req.spec.topic,
                        path.display(),
                        names.join(", ")
                    ),
                }
            })?;
        let field = FieldReader::new(
            &topic.type_name,
            &topic.schema_text,
            req,
            "--sample-rate, --predicted-sample-rate or --tacho-sample-rate",
        )?;
        jobs.entry(topic.topic.clone())
            .or_default()
            .push((slot, field));
    }
    let mut out: Vec<RawStream> = requests
        .iter()
        .map(|r| RawStream {
            name: r.spec.to_string(),
            ..RawStream::default()
        })
        .collect();
    // Headerless blocks per stream: (piece index, as received), placed at the end.
    let mut headerless: Vec<Vec<(usize, Received)>> = vec![Vec::new(); requests.len()];
    for msg in reader.messages() {
        let msg = msg.map_err(CompareError::Bag)?;
        let Some(topic_jobs) = jobs.get_mut(&msg.topic.topic) else {
            continue;
        };
        for (slot, field) in topic_jobs.iter_mut() {
            let piece = field.read(&msg.data)?;
            let received = log_time_ns(msg.log_time);
            let stamp = match (piece.stamp, piece.rate) {
                (Some(s), _) => s,
                (None, Some(fs)) => {
                    headerless[*slot].push((
                        out[*slot].pieces.len(),
                        Received {
                            received_ns: received,
                            samples: piece.values.len(),
                            fs,
                        },
                    ));
                    received
                }
                (None, None) => received,
            };
            let stream = &mut out[*slot];
            let start = stream.values.len();
            stream.values.extend_from_slice(&piece.values);
            stream
                .pieces
                .push((stamp, piece.rate, start, piece.values.len()));
        }
    }
    for (stream, blocks) in out.iter_mut().zip(&headerless) {
        let received: Vec<Received> = blocks.iter().map(|b| b.1).collect();
        let placed = super::blocks::place(&received);
        for ((piece, _), start) in blocks.iter().zip(&placed.starts) {
            stream.pieces[*piece].0 = *start;
        }
        stream.lost_blocks = placed.lost_blocks;
        stream.restarts = placed.restarts;
        stream
            .notes
            .extend(headerless_note(&stream.name, &received, &placed));
    }
    for (stream, req) in out.iter().zip(requests) {
        if stream.values.is_empty() {
            return Err(CompareError::Topic {
                stream: req.spec.to_string(),
                reason: "the topic has no samples".into(),
            });
        }
    }
    Ok(out)
}

/// Longest run of missing samples of a scalar stream filled by linear
/// interpolation (stamp jitter leaves single empty slots); longer gaps stay NaN.
pub const MAX_FILLED_GAP: usize = 2;

/// Fills runs of at most `max` NaN samples between finite neighbours linearly.
pub fn fill_short_gaps(samples: &mut [f64], max: usize) {
    let mut i = 1;
    while i < samples.len() {
        if samples[i].is_nan() && samples[i - 1].is_finite() {
            let start = i;
            while i < samples.len() && samples[i].is_nan() {
                i += 1;
            }
            if i < samples.len() && i - start <= max {
                let (a, b) = (samples[start - 1], samples[i]);
                let n = (i - start + 1) as f64;
                for (k, s) in samples[start..i].iter_mut().enumerate() {
                    *s = a + (b - a) * (k + 1) as f64 / n;
                }
            }
        } else {
            i += 1;
        }
    }
}

/// The rate (Hz) of scalar stamps `pieces` (sorted): 1 / the median
/// spacing, refined over the whole span; None with fewer than two distinct stamps.
fn stamp_rate(pieces: &[(i64, Option<f64>, usize, usize)]) -> Option<f64> {
    let mut dt: Vec<i64> = pieces.windows(2).map(|w| w[1].0 - w[0].0).collect();
    dt.retain(|d| *d > 0);
    dt.sort_unstable();
    let median = *dt.get(dt.len() / 2)?;
    Some(1e9 / refined_period(pieces, median as f64))
}

/// The sample period (ns) of stamps `pieces` (sorted) whose median spacing
/// is `median` ns: refined over spans growing 1000-fold, each counted in
/// whole periods of the previous estimate (ns stamps round a non-integer
/// period either way; the count stays exact while span × error < ½ period).
fn refined_period(pieces: &[(i64, Option<f64>, usize, usize)], median: f64) -> f64 {
    let mut period = median;
    let mut j = 0;
    while j + 1 < pieces.len() {
        j = (j.max(1) * 1000).min(pieces.len() - 1);
        let span = (pieces[j].0 - pieces[0].0) as f64;
        let steps = (span / period).round();
        if steps >= 1.0 {
            period = span / steps;
        }
    }
    period
}

impl RawStream {
    /// The first stamp, ns (None without samples).
    pub fn first_ns(&self) -> Option<i64> {
        self.pieces.iter().map(|p| p.0).min()
    }

    /// The samples as a uniform signal, its times in s after `origin_ns`.
    /// Blocks are placed at their stamps (gaps become NaN); scalar samples
    /// at `fs` (given, or 1 / the median stamp spacing). Sample indices come
    /// from integer ns differences to the first stamp.
    pub fn to_signal(&self, fs: Option<f64>, origin_ns: i64) -> Result<Signal, CompareError> {
        let mut pieces = self.pieces.clone();
        pieces.sort_by_key(|p| p.0);
        let block_rate = pieces.iter().find_map(|p| p.1);
        let given = fs;
        let fs = match (fs, block_rate) {
            (_, Some(r)) => r,
            (Some(r), None) => r,
            (None, None) => {
                match stamp_rate(&pieces) {
                    Some(r) => r,
                    None => {
                        return Err(CompareError::Signal {
                            stream: self.name.clone(),
                            reason: "cannot tell the sample rate from fewer than two distinct stamps; give --sample-rate".into(),
                        })
                    }
                }
            }
        };
        let t0 = pieces.first().map_or(0, |p| p.0);
        let index = |t: i64| (t.saturating_sub(t0) as f64 * fs / 1e9).round();
        let span = index(pieces.last().map_or(t0, |p| p.0));
        let tail = pieces.last().map_or(0, |p| p.3);
        let len = if span < (1u64 << 31) as f64 {
            span as usize + tail.max(1)
        } else {
            usize::MAX
        };
        if len > 1 << 31 {
            return Err(CompareError::Signal {
                stream: self.name.clone(),
                reason: format!(
                    "{} samples at {} Hz; accepted at most 2^31 samples",
                    super::short_number(span + tail as f64),
                    super::short_number(fs)
                ),
            });
        }
        let (mut samples, mut warnings) = super::quality::place(
            &self.name,
            (&pieces, &self.pieces),
            &self.values,
            (fs, t0, len),
            index,
        )?;
        if let (Some(given), None) = (given, block_rate) {
            let from_stamps = stamp_rate(&pieces);
            let option = "--sample-rate";
            warnings.extend(
                from_stamps
                    .and_then(|r| super::quality::rate_warning(&self.name, given, r, option)),
            );
        }
        warnings.extend(self.notes.iter().cloned());
        if block_rate.is_none() {
            fill_short_gaps(&mut samples, MAX_FILLED_GAP);
        }
        Ok(Signal {
            name: self.name.clone(),
            t0: t0.saturating_sub(origin_ns) as f64 * 1e-9,
            origin_ns,
            fs,
            samples,
            warnings,
        })
    }

    /// The samples as a track (time in s after `origin_ns`, value), sorted by time.
    pub fn to_track(&self, origin_ns: i64) -> Track {
        let mut points: Vec<(f64, f64)> = Vec::with_capacity(self.values.len());
        for &(t, rate, start, n) in &self.pieces {
            let t = t.saturating_sub(origin_ns) as f64 * 1e-9;
            for k in 0..n {
                let dt = rate.map_or(0.0, |r| k as f64 / r);
                points.push((t + dt, self.values[start + k]));
            }
        }
        points.sort_by(|a, b| a.0.total_cmp(&b.0));
        points.dedup_by(|b, a| b.0 == a.0);
        Track {
            name: self.name.clone(),
            times: points.iter().map(|p| p.0).collect(),
            values: points.iter().map(|p| p.1).collect(),
        }
    }
}

/// The pinion speed (rpm) from a tacho signal with `pulses_per_rev` pulses
/// per pinion revolution: rising crossings of the level half-way between the
/// signal's 1st and 99th percentile, timed by linear interpolation; the speed
/// of each interval between pulses is stamped at its middle.
pub fn tacho_speed(signal: &Signal, pulses_per_rev: f64) -> Result<Track, CompareError> {
    let mut finite: Vec<f64> = signal
        .samples
        .iter()
        .copied()
        .filter(|v| v.is_finite())
        .collect();
    finite.sort_by(f64::total_cmp);
    let pick = |q: f64| {
        finite
            .get(((finite.len().max(1) - 1) as f64 * q) as usize)
            .copied()
    };
    let (Some(lo), Some(hi)) = (pick(0.01), pick(0.99)) else {
        return Err(CompareError::Speed(format!(
            "{}: the tacho signal is empty",
            signal.name
        )));
    };
    let level = 0.5 * (lo + hi);
    let mut edges = Vec::new();
    for (i, w) in signal.samples.windows(2).enumerate() {
        if w[0] < level && w[1] >= level {
            let frac = (level - w[0]) / (w[1] - w[0]);
            edges.push(signal.t0 + (i as f64 + frac) / signal.fs);
        }
    }
    if edges.len() < 3 || hi <= lo {
        return Err(CompareError::Speed(format!(
            "{}: {} pulse(s) found (level {level:.3}); accepted a pulse train with at least 3 rising edges",
            signal.name,
            edges.len()
        )));
    }
    let (times, values) = edges
        .windows(2)
        .map(|e| (0.5 * (e[0] + e[1]), 60.0 / (pulses_per_rev * (e[1] - e[0]))))
        .unzip();
    Ok(Track {
        name: signal.name.clone(),
        times,
        values,
    })
}
