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

use super::CompareError;

pub use super::blocks::{BlockCount, MAX_COUNT_DRIFT_NS};
pub use super::field::{FieldReader, Piece, RATE_FIELD};
pub use super::read::{log_time_ns, read_streams};
pub use super::tacho::tacho_speed;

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

/// The sample index (whole, as f64) of the stamp `t_ns` in a signal at `fs`
/// Hz whose sample 0 is at `t0_ns`: the integer ns difference, converted
/// once and rounded (exact for any stamp within half a sample of the grid
/// while the difference stays below 2^53 ns, 104 days).
pub fn sample_index(t_ns: i64, t0_ns: i64, fs: f64) -> f64 {
    (t_ns.saturating_sub(t0_ns) as f64 * fs / 1e9).round()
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
        let index = |t: i64| sample_index(t, t0, fs);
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
        let option = match given {
            Some(_) => "--sample-rate",
            None => "the blocks' sample_rate_hz",
        };
        if let (Some(given), None) = (given, block_rate) {
            let mut span = super::quality::Tally::default();
            for p in &pieces {
                span.add(1, p.0, p.0);
            }
            warnings
                .extend(stamp_rate(&pieces).and_then(|r| {
                    super::quality::rate_warning(&self.name, given, r, option, span)
                }));
        } else if block_rate.is_some() {
            warnings.extend(super::quality::block_rate_warning(
                &self.name, &pieces, fs, option,
            ));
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
