//! `compare`: the options of a comparison from their plain values (the CLI's
//! flags, the Python keywords), checked with the CLI's messages, and the run.

use std::path::{Path, PathBuf};

use gearnoise_core::config::ParamSet;
use gearnoise_session::compare::{
    self, check_option, unit_scale, CompareError, CompareOptions, CompareReport, OrderSettings,
    Request, Sampling, Scaling, SegmentBins, StreamSpec, MAX_DELAY_RANGE_S, SAMPLE_RATE_RANGE_HZ,
    SENSITIVITY_RANGE, SPEED_BIN_RANGE_RPM, SPEED_VARIATION_RANGE, TACHO_PULSES_RANGE,
    TORQUE_BIN_RANGE_NM,
};
use gearnoise_session::error::{Error, Result};
use gearnoise_session::session::recorded_params::RecordSource;

use crate::sources::RecordedSources;

/// The replayed field when `--replay` names none.
pub const DEFAULT_REPLAY_FIELD: &str = "accel_px";
/// `--unit` by default.
pub const DEFAULT_UNIT: &str = "m/s2";
/// `--speed-unit` by default.
pub const DEFAULT_SPEED_UNIT: &str = "rpm";
/// `--harmonics` by default.
pub const DEFAULT_HARMONICS: i64 = 5;
/// `--revolutions` by default.
pub const DEFAULT_REVOLUTIONS: i64 = 10;
/// `--max-speed-variation` by default, (max − min)/mean.
pub const DEFAULT_MAX_SPEED_VARIATION: f64 = 0.1;
/// `--max-delay` by default, s.
pub const DEFAULT_MAX_DELAY_S: f64 = 0.1;
/// `--speed-bin` by default, rpm.
pub const DEFAULT_SPEED_BIN_RPM: f64 = 500.0;
/// `--torque-bin` by default, N·m.
pub const DEFAULT_TORQUE_BIN_NM: f64 = 10.0;

/// A comparison's settings as the user gives them (the flags of `gearnoise
/// compare`, unchecked); [`Settings::new`] has the CLI's defaults.
#[derive(Debug, Clone, PartialEq)]
pub struct Settings {
    /// Measured stream, `TOPIC:FIELD`.
    pub measured: String,
    /// Predicted stream, `TOPIC:FIELD` (None: `/gearnoise/vibration:accel_px`).
    pub predicted: Option<String>,
    /// Predict by replaying the model; the VibrationBlock array replayed.
    pub replay: Option<String>,
    /// Unit of the measured values: `m/s2` or `g`.
    pub unit: String,
    /// Recorded units per `unit`.
    pub sensitivity: f64,
    /// Sample rate of the measured stream, Hz.
    pub sample_rate: Option<f64>,
    /// Sample rate of a predicted block array without a rate field, Hz.
    pub predicted_sample_rate: Option<f64>,
    /// Pinion speed, `TOPIC:FIELD` (None: the first ShaftState's speed_rpm).
    pub speed: Option<String>,
    /// Tacho pulses per pinion revolution (the speed is a tacho signal).
    pub tacho_pulses: Option<f64>,
    /// Sample rate of a tacho block array without a rate field, Hz.
    pub tacho_sample_rate: Option<f64>,
    /// Unit of the speed: `rpm`, `rad/s` or `hz`.
    pub speed_unit: String,
    /// Pinion torque, `TOPIC:FIELD` (`none`: speed bins only; None: the ShaftState's).
    pub torque: Option<String>,
    /// Mesh harmonics compared.
    pub harmonics: i64,
    /// Pinion revolutions per order-tracking window.
    pub revolutions: i64,
    /// Largest (max − min)/mean of the speed within a window.
    pub max_speed_variation: f64,
    /// Largest delay searched, ±s (0: no alignment).
    pub max_delay: f64,
    /// Speed bin width of the segments, rpm.
    pub speed_bin: f64,
    /// Torque bin width of the segments, N·m.
    pub torque_bin: f64,
}

impl Settings {
    /// The CLI's defaults, comparing `measured` (`TOPIC:FIELD`).
    pub fn new(measured: impl Into<String>) -> Self {
        Settings {
            measured: measured.into(),
            predicted: None,
            replay: None,
            unit: DEFAULT_UNIT.into(),
            sensitivity: 1.0,
            sample_rate: None,
            predicted_sample_rate: None,
            speed: None,
            tacho_pulses: None,
            tacho_sample_rate: None,
            speed_unit: DEFAULT_SPEED_UNIT.into(),
            torque: None,
            harmonics: DEFAULT_HARMONICS,
            revolutions: DEFAULT_REVOLUTIONS,
            max_speed_variation: DEFAULT_MAX_SPEED_VARIATION,
            max_delay: DEFAULT_MAX_DELAY_S,
            speed_bin: DEFAULT_SPEED_BIN_RPM,
            torque_bin: DEFAULT_TORQUE_BIN_NM,
        }
    }
}

/// A count in [1, `max`] (the bounds of the node's `analysis.harmonics` and
/// `node.order_revolutions`).
fn count(name: &str, v: i64, max: i64) -> std::result::Result<usize, CompareError> {
    if (1..=max).contains(&v) {
        Ok(v as usize)
    } else {
        Err(CompareError::Option(format!(
            "{name} {v}: accepted an integer in [1, {max}]"
        )))
    }
}

fn request(
    text: &str,
    scale: f64,
    sample_rate_hz: Option<f64>,
) -> std::result::Result<Request, CompareError> {
    Ok(Request {
        spec: StreamSpec::parse(text)?,
        scaling: Scaling { scale },
        sampling: Sampling { sample_rate_hz },
    })
}

/// The bag and the replayed field: `--replay` followed by the bag and no
/// other input takes the bag as the input (the field is then accel_px).
pub fn resolve(input: Option<&Path>, replay: Option<&str>) -> Result<(PathBuf, Option<String>)> {
    match (input, replay) {
        (Some(input), replay) => Ok((input.to_path_buf(), replay.map(str::to_string))),
        (None, Some(bag)) => Ok((PathBuf::from(bag), Some(DEFAULT_REPLAY_FIELD.into()))),
        (None, None) => Err(Error::Unsupported(
            "compare: the recorded run is missing: accepted `gearnoise compare BAG --measured TOPIC:FIELD`".into(),
        ).into()),
    }
}

/// The checked options of comparing the bag at `input`, and with
/// `settings.replay` which copy of the bag's recorded parameters was used
/// (None: the preset).
pub fn options(
    settings: &Settings,
    sources: &RecordedSources,
    input: &Path,
    warnings: &mut Vec<String>,
) -> Result<(CompareOptions, Option<RecordSource>)> {
    let s = settings;
    let replay = s.replay.as_deref();
    let bag = replay.is_some().then_some(input);
    let (params, recorded) = sources.load_for(bag, warnings)?;
    let shaft = || -> std::result::Result<String, CompareError> {
        compare::topic_of_type(input, compare::SHAFT_STATE_TYPE)?.ok_or_else(|| {
            CompareError::Speed(format!(
                "{} has no {} topic; name the speed with --speed TOPIC:FIELD",
                input.display(),
                compare::SHAFT_STATE_TYPE
            ))
        })
    };
    let speed = match &s.speed {
        Some(s) => s.clone(),
        None => format!("{}:speed_rpm", shaft()?),
    };
    let torque = match s.torque.as_deref() {
        Some("none") => None,
        Some(t) => Some(t.to_owned()),
        None => compare::topic_of_type(input, compare::SHAFT_STATE_TYPE)?
            .map(|t| format!("{t}:torque_nm")),
    };
    for (name, rate) in [
        ("--sample-rate", s.sample_rate),
        ("--predicted-sample-rate", s.predicted_sample_rate),
        ("--tacho-sample-rate", s.tacho_sample_rate),
    ] {
        if let Some(r) = rate {
            check_option(name, r, SAMPLE_RATE_RANGE_HZ, "Hz")?;
        }
    }
    let scale =
        unit_scale(&s.unit)? / check_option("--sensitivity", s.sensitivity, SENSITIVITY_RANGE, "")?;
    let order = OrderSettings {
        teeth: params.typed().gear.pinion.teeth,
        revolutions: count("--revolutions", s.revolutions, 1000)?,
        harmonics: count("--harmonics", s.harmonics, 200)?,
        max_speed_variation: check_option(
            "--max-speed-variation",
            s.max_speed_variation,
            SPEED_VARIATION_RANGE,
            "",
        )?,
    };
    let options = CompareOptions {
        measured: request(&s.measured, scale, s.sample_rate)?,
        predicted: match replay {
            Some(field) => request(&format!("/replay:{field}"), 1.0, None)?,
            None => request(
                s.predicted.as_deref().unwrap_or(compare::DEFAULT_PREDICTED),
                1.0,
                s.predicted_sample_rate,
            )?,
        },
        speed: request(&speed, unit_scale(&s.speed_unit)?, s.tacho_sample_rate)?,
        tacho_pulses_per_rev: s
            .tacho_pulses
            .map(|n| check_option("--tacho-pulses", n, TACHO_PULSES_RANGE, ""))
            .transpose()?,
        torque: torque.map(|t| request(&t, 1.0, None)).transpose()?,
        order,
        bins: SegmentBins {
            speed_rpm: check_option("--speed-bin", s.speed_bin, SPEED_BIN_RANGE_RPM, "rpm")?,
            torque_nm: check_option("--torque-bin", s.torque_bin, TORQUE_BIN_RANGE_NM, "N·m")?,
        },
        max_delay_s: check_option(
            "--max-delay",
            s.max_delay,
            MAX_DELAY_RANGE_S,
            "s (0: no alignment)",
        )?,
        replay: replay.is_some().then_some(compare::Replay {
            params,
            predict: gearnoise_session::session::replayed::replayed_stream,
        }),
    };
    Ok((options, recorded))
}

/// A finished comparison.
#[derive(Debug, Clone)]
pub struct Comparison {
    /// The report (`compare --json` is its [`CompareReport::to_json`]).
    pub report: CompareReport,
    /// The parameters the prediction ran on: the replay's, else the sources'.
    pub params: ParamSet,
    /// Which copy of the bag's record the replay used (None: the preset).
    pub recorded: Option<RecordSource>,
}

/// Compares the bag at `input` as `settings` ask. `warnings` receives the
/// parameter warnings and the comparison's own (also when it then fails).
pub fn run(
    input: &Path,
    settings: &Settings,
    sources: &RecordedSources,
    warnings: &mut Vec<String>,
) -> Result<Comparison> {
    let (options, recorded) = options(settings, sources, input, warnings)?;
    let report = compare::compare_warned(input, &options, warnings)?;
    let params = match options.replay {
        Some(r) => r.params,
        None => sources.load_for(None, &mut Vec::new())?.0,
    };
    Ok(Comparison {
        report,
        params,
        recorded,
    })
}

/// The table of `compare --parquet` (docs/parquet.md) of a comparison of `input`.
pub fn table(comparison: &Comparison, input: &Path) -> Result<gearnoise_tables::RecordBatch> {
    let provenance = gearnoise_tables::Provenance::of_bag("compare", input)?;
    Ok(gearnoise_tables::comparison_table(
        &comparison.report,
        &comparison.params,
        &provenance,
    )?)
}
