//! Predictions against measured accelerometer streams (`gearnoise compare`):
//! read any recorded stream by `TOPIC:FIELD` ([`signal`]), estimate and
//! remove the time offset ([`align`]), order-analyse both on the mesh phase
//! from the recorded speed ([`order`]), and report per mesh harmonic and per
//! operating segment ([`report`]; the charts are the application's,
//! `gearnoise::plots::compare`). [`live`] does the same per
//! order-tracking window inside the node. Streams with known answers for
//! tests, benchmarks and the `bags/` fixture are the crate gearnoise-fixtures.

pub mod align;
pub mod blocks;
pub mod field;
pub mod live;
pub mod order;
pub mod quality;
pub mod read;
pub mod report;
pub mod signal;
pub mod tacho;

use std::path::{Path, PathBuf};

use thiserror::Error;

pub use align::{estimate_delay, Alignment};
pub use live::LiveComparison;
pub use order::{analyse, OrderAnalysis, OrderSettings, Window};
pub use report::{CompareReport, SegmentBins};
pub use signal::{
    read_streams, RawStream, Request, Sampling, Scaling, Signal, StreamSpec, Track, G,
};

/// Why a comparison cannot be made. Each message names the stream and says
/// what was wrong and what is accepted.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum CompareError {
    /// A topic is missing or holds no samples.
    #[error("{stream}: {reason}")]
    Topic {
        /// The stream as given (`TOPIC:FIELD`).
        stream: String,
        /// Why.
        reason: String,
    },
    /// A field path does not exist in the message type or is not numeric.
    #[error("{stream}: {reason}")]
    Field {
        /// The stream as given.
        stream: String,
        /// Why.
        reason: String,
    },
    /// A stream's samples cannot be used (sampling, length).
    #[error("{stream}: {reason}")]
    Signal {
        /// The stream.
        stream: String,
        /// Why.
        reason: String,
    },
    /// A sample rate too low for the requested harmonics.
    #[error("{stream}: sample rate {reason}")]
    SampleRate {
        /// The stream.
        stream: String,
        /// Why.
        reason: String,
    },
    /// The speed is missing, not positive, or too unsteady for order tracking.
    #[error("speed: {0}")]
    Speed(String),
    /// The measured and predicted streams do not overlap in time.
    #[error("streams do not overlap: {0}")]
    Overlap(String),
    /// A bad option value.
    #[error("{0}")]
    Option(String),
    /// The bag could not be read.
    #[error(transparent)]
    Bag(#[from] crate::error::RecordingError),
    /// The model refused the parameters of the replayed prediction.
    #[error(transparent)]
    Model(#[from] crate::error::Error),
}

impl From<crate::SessionError> for CompareError {
    /// A replay's error (`compare --replay`) as the comparison's.
    fn from(e: crate::SessionError) -> Self {
        match e {
            crate::SessionError::Model(e) => CompareError::Model(e),
            crate::SessionError::Recording(e) => CompareError::Bag(e),
            crate::SessionError::Compare(e) => e,
        }
    }
}

/// Factor from a unit word to m/s² (`m/s2`, `m/s^2`, `g`) or to rpm (`rpm`,
/// `rad/s`, `hz`).
pub fn unit_scale(word: &str) -> Result<f64, CompareError> {
    Ok(match word.to_ascii_lowercase().as_str() {
        "m/s2" | "m/s^2" | "m/s²" | "rpm" => 1.0,
        "g" => G,
        "rad/s" => 60.0 / (2.0 * std::f64::consts::PI),
        "hz" | "rev/s" => 60.0,
        _ => {
            return Err(CompareError::Option(format!(
                "unit `{word}`: accepted m/s2 or g (accelerations), rpm, rad/s or hz (speeds)"
            )))
        }
    })
}

/// Accepted sample rates of every stream, Hz (`--sample-rate`, the other
/// rate options and a block's `sample_rate_hz` field).
pub const SAMPLE_RATE_RANGE_HZ: (f64, f64) = (1.0, 1e7);
/// Accepted `--sensitivity`, recorded units per `--unit`.
pub const SENSITIVITY_RANGE: (f64, f64) = (1e-6, 1e6);
/// Accepted `--max-delay`, s.
pub const MAX_DELAY_RANGE_S: (f64, f64) = (0.0, 10.0);
/// Accepted `--max-speed-variation`, (max − min) / mean.
pub const SPEED_VARIATION_RANGE: (f64, f64) = (0.001, 2.0);
/// Accepted `--speed-bin`, rpm.
pub const SPEED_BIN_RANGE_RPM: (f64, f64) = (1.0, 1e5);
/// Accepted `--torque-bin`, N·m.
pub const TORQUE_BIN_RANGE_NM: (f64, f64) = (0.01, 1e6);
/// Accepted `--tacho-pulses`, pulses per pinion revolution.
pub const TACHO_PULSES_RANGE: (f64, f64) = (0.01, 1e5);

/// A number as an error line shows it: plain when short, else in exponent
/// form (1e308 rather than 309 digits).
pub fn short_number(v: f64) -> String {
    if v != 0.0 && v.is_finite() && !(1e-3..1e5).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// `Ok(v)` when `v` is finite and in [low, high], else an error naming the
/// option `name`, the value and the range (in `unit`, may be empty).
pub fn check_option(
    name: &str,
    v: f64,
    (low, high): (f64, f64),
    unit: &str,
) -> Result<f64, CompareError> {
    if v.is_finite() && (low..=high).contains(&v) {
        return Ok(v);
    }
    Err(CompareError::Option(format!(
        "{name} {}: {}",
        short_number(v),
        accepted_range((low, high), unit)
    )))
}

/// `accepted a number in [low, high]`, then ` unit` unless `unit` is empty:
/// how every range error of a comparison ends.
pub(crate) fn accepted_range((low, high): (f64, f64), unit: &str) -> String {
    let unit = if unit.is_empty() {
        String::new()
    } else {
        format!(" {unit}")
    };
    format!(
        "accepted a number in [{}, {}]{unit}",
        short_number(low),
        short_number(high)
    )
}

/// Where the predicted stream comes from by default.
pub const DEFAULT_PREDICTED: &str = "/gearnoise/vibration:accel_px";
/// The ShaftState field giving the speed, rpm, and the torque, N·m.
pub const SHAFT_STATE_TYPE: &str = "gearnoise_msgs/msg/ShaftState";

/// Everything `compare` needs besides the bag.
#[derive(Debug, Clone)]
pub struct CompareOptions {
    /// The measured stream.
    pub measured: Request,
    /// The predicted stream.
    pub predicted: Request,
    /// Pinion speed (scaled to rpm), or a tacho signal (see `tacho_pulses_per_rev`).
    pub speed: Request,
    /// With a tacho signal as `speed`: its pulses per pinion revolution.
    pub tacho_pulses_per_rev: Option<f64>,
    /// Pinion torque, N·m (None: segments by speed only).
    pub torque: Option<Request>,
    /// Order analysis settings.
    pub order: OrderSettings,
    /// Segment bins.
    pub bins: SegmentBins,
    /// Lags searched for the offset, ±s (0: no alignment).
    pub max_delay_s: f64,
    /// Predict by replaying the model on the run instead of reading the
    /// recorded `predicted` stream.
    pub replay: Option<Replay>,
}

/// The prediction of `compare --replay`.
#[derive(Debug, Clone)]
pub struct Replay {
    /// The parameters the model runs on.
    pub params: crate::config::ParamSet,
    /// Replays the bag at the path with the parameters and returns the named
    /// field of every vibration block (the field of `predicted`, e.g. `accel_px`):
    /// `crate::session::replayed::replayed_stream`, from the layer above.
    pub predict: fn(&Path, &crate::config::ParamSet, &str) -> Result<RawStream, CompareError>,
}

/// The first topic of the bag of type `type_name`, if any.
pub fn topic_of_type(path: &Path, type_name: &str) -> Result<Option<String>, CompareError> {
    let reader = crate::recording::BagReader::open(path)?;
    Ok(reader
        .topics()
        .iter()
        .find(|t| t.type_name == type_name || t.type_name.replace("/msg/", "/") == type_name)
        .map(|t| t.topic.clone()))
}

/// Runs the whole comparison of the bag at `path`.
pub fn compare(path: &Path, options: &CompareOptions) -> Result<CompareReport, CompareError> {
    compare_warned(path, options, &mut Vec::new())
}

/// [`compare`], with the warnings about the streams (bad input, one line
/// each; also in the report) put into `warnings` as soon as they are found,
/// so that a comparison failing afterwards still has them.
pub fn compare_warned(
    path: &Path,
    options: &CompareOptions,
    warnings: &mut Vec<String>,
) -> Result<CompareReport, CompareError> {
    let mut requests = vec![options.measured.clone(), options.speed.clone()];
    requests.extend(options.torque.clone());
    if options.replay.is_none() {
        requests.push(options.predicted.clone());
    }
    let mut raw = read_streams(path, &requests)?;
    let predicted_raw = match &options.replay {
        Some(r) => (r.predict)(path, &r.params, &options.predicted.spec.field)?,
        None => raw.pop().unwrap_or_default(),
    };
    // Seconds count from the whole second at or before the first stamp.
    let first = raw
        .iter()
        .chain([&predicted_raw])
        .filter_map(signal::RawStream::first_ns)
        .min()
        .unwrap_or(0);
    let origin = first - first.rem_euclid(1_000_000_000);
    let mut signal_of = |raw: &signal::RawStream, fs: Option<f64>| {
        let s = raw.to_signal(fs, origin)?;
        warnings.extend(s.warnings.iter().cloned());
        Ok::<_, CompareError>(s)
    };
    // Each raw stream is dropped once it is a signal: at most three streams of
    // samples are held at a time (two raw, one placed; then one raw, two placed).
    let measured = signal_of(
        &std::mem::take(&mut raw[0]),
        options.measured.sampling.sample_rate_hz,
    )?;
    let predicted = signal_of(&predicted_raw, options.predicted.sampling.sample_rate_hz)?;
    drop(predicted_raw);
    let speed = match options.tacho_pulses_per_rev {
        Some(n) => signal::tacho_speed(
            &signal_of(&raw[1], options.speed.sampling.sample_rate_hz)?,
            n,
        )?,
        None => raw[1].to_track(origin),
    };
    let torque = raw.get(2).map(|r| r.to_track(origin));
    compare_signals(
        path.to_path_buf(),
        measured,
        predicted,
        &speed,
        torque.as_ref(),
        options,
    )
}

/// The comparison of signals already read. Times of both signals, the
/// speed and the torque count from the same origin (`measured.origin_ns`;
/// the predicted signal is moved onto it when its own differs).
pub fn compare_signals(
    input: PathBuf,
    mut measured: Signal,
    mut predicted: Signal,
    speed: &Track,
    torque: Option<&Track>,
    options: &CompareOptions,
) -> Result<CompareReport, CompareError> {
    if predicted.origin_ns != measured.origin_ns {
        predicted.t0 += (predicted.origin_ns - measured.origin_ns) as f64 * 1e-9;
        predicted.origin_ns = measured.origin_ns;
    }
    let alignment = if options.max_delay_s > 0.0 {
        estimate_delay(&measured, &predicted, options.max_delay_s)?
    } else {
        let start = measured.t0.max(predicted.t0);
        let end = measured.end().min(predicted.end());
        if end <= start {
            return Err(CompareError::Overlap(format!(
                "{}, {}",
                align::span(&measured),
                align::span(&predicted)
            )));
        }
        Alignment {
            delay_s: 0.0,
            delay_samples: 0.0,
            correlation: f64::NAN,
        }
    };
    measured.t0 -= alignment.delay_s;
    let start = measured.t0.max(predicted.t0);
    let end = measured.end().min(predicted.end());
    let map = order::PhaseMap::new(speed)?;
    let (_, max_rpm) = map.speed_range(start, end);
    order::check_sample_rates([&measured, &predicted], &options.order, max_rpm)?;
    let mut analysis = analyse(&measured, &predicted, speed, torque, &options.order)?;
    if analysis.windows.is_empty() {
        let total = analysis.skipped_unsteady + analysis.skipped_gaps;
        return Err(if analysis.skipped_unsteady > 0 {
            CompareError::Speed(format!(
                "too unsteady for order tracking: in all {total} windows of {} revolutions the speed varies by more than {:.0} % (accepted up to --max-speed-variation)",
                options.order.revolutions,
                100.0 * options.order.max_speed_variation
            ))
        } else if total > 0 {
            CompareError::Signal {
                stream: measured.name.clone(),
                reason: format!("every one of the {total} windows has a gap in a stream"),
            }
        } else {
            CompareError::Overlap(format!(
                "the common span {:.3}–{:.3} s holds no whole window of {} revolutions",
                measured.clock_s(start),
                measured.clock_s(end),
                options.order.revolutions
            ))
        });
    }
    // Window times as the bag's clock shows them.
    for w in &mut analysis.windows {
        w.start_s = measured.clock_s(w.start_s);
        w.end_s = measured.clock_s(w.end_s);
    }
    let mut report = CompareReport::new(
        input,
        [&measured.name, &predicted.name],
        [&speed.name, torque.map_or("", |t| t.name.as_str())],
        [measured.fs, predicted.fs],
        alignment,
        &analysis,
        options,
    );
    report.warnings = [&measured, &predicted]
        .iter()
        .flat_map(|s| s.warnings.iter().cloned())
        .collect();
    Ok(report)
}
