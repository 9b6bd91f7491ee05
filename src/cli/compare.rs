//! `gearnoise compare`: a recorded run's measured accelerometer stream
//! against the prediction, per mesh harmonic and operating segment.

use std::path::{Path, PathBuf};

use clap::Args;

use super::RecordedConfigArgs;
use crate::compare::{
    self, check_option, unit_scale, CompareError, CompareOptions, OrderSettings, Request, Sampling,
    Scaling, SegmentBins, StreamSpec, MAX_DELAY_RANGE_S, SAMPLE_RATE_RANGE_HZ, SENSITIVITY_RANGE,
    SPEED_BIN_RANGE_RPM, SPEED_VARIATION_RANGE, TACHO_PULSES_RANGE, TORQUE_BIN_RANGE_NM,
};
use crate::plots::compare::write_plots;
use crate::session::recorded_params::RecordSource;
use crate::tables::{check_destination, comparison_table, write_parquet, Provenance};

#[derive(Debug, Args)]
pub struct CompareArgs {
    #[command(flatten)]
    config: RecordedConfigArgs,
    /// The recorded run: a bag directory or an .mcap file (also right after a bare --replay).
    input: Option<PathBuf>,
    /// Measured stream, TOPIC:FIELD (e.g. /rig/accel_pinion:linear_acceleration.x).
    #[arg(long, value_name = "TOPIC:FIELD")]
    measured: String,
    /// Predicted stream, TOPIC:FIELD (default: /gearnoise/vibration:accel_px).
    #[arg(long, value_name = "TOPIC:FIELD", conflicts_with = "replay")]
    predicted: Option<String>,
    /// Predict by replaying the model on the recorded inputs (with the
    /// parameters recorded in the bag, then --config/--set); FIELD is the
    /// VibrationBlock array (default accel_px). `--replay BAG` with no other
    /// input reads BAG as the input, not as FIELD.
    #[arg(long, value_name = "FIELD", num_args = 0..=1, default_missing_value = "accel_px")]
    replay: Option<String>,
    /// Unit of the measured values: m/s2 or g.
    #[arg(long, default_value = "m/s2")]
    unit: String,
    /// Sensitivity of the measured values: recorded units per --unit (e.g. 0.1 for 100 mV/g).
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    sensitivity: f64,
    /// Sample rate of the measured stream, Hz (for blocks without a rate field; estimated from the stamps for scalar fields).
    #[arg(long = "sample-rate", value_name = "HZ", allow_negative_numbers = true)]
    sample_rate: Option<f64>,
    /// Sample rate of a predicted block array without a rate field, Hz.
    #[arg(long, value_name = "HZ", allow_negative_numbers = true)]
    predicted_sample_rate: Option<f64>,
    /// Pinion speed, TOPIC:FIELD (default: the first ShaftState topic's speed_rpm).
    #[arg(long, value_name = "TOPIC:FIELD")]
    speed: Option<String>,
    /// The speed is a tacho signal (TOPIC:FIELD of --speed) with this many pulses per pinion revolution.
    #[arg(long, value_name = "N", allow_negative_numbers = true)]
    tacho_pulses: Option<f64>,
    /// Sample rate of a tacho block array without a rate field, Hz.
    #[arg(long, value_name = "HZ", allow_negative_numbers = true)]
    tacho_sample_rate: Option<f64>,
    /// Unit of the speed: rpm, rad/s or hz.
    #[arg(long, default_value = "rpm")]
    speed_unit: String,
    /// Pinion torque (N·m), TOPIC:FIELD (default: the ShaftState's torque_nm; `none` for speed bins only).
    #[arg(long, value_name = "TOPIC:FIELD")]
    torque: Option<String>,
    /// Mesh harmonics compared.
    #[arg(long, default_value_t = 5, allow_negative_numbers = true)]
    harmonics: i64,
    /// Pinion revolutions per order-tracking window.
    #[arg(long, default_value_t = 10, allow_negative_numbers = true)]
    revolutions: i64,
    /// Largest (max − min)/mean of the speed within a window; unsteadier windows are skipped.
    #[arg(long, default_value_t = 0.1, allow_negative_numbers = true)]
    max_speed_variation: f64,
    /// Largest delay searched between the streams, ±s (0: no alignment).
    #[arg(long, default_value_t = 0.1, allow_negative_numbers = true)]
    max_delay: f64,
    /// Speed bin width of the segments, rpm.
    #[arg(long, default_value_t = 500.0, allow_negative_numbers = true)]
    speed_bin: f64,
    /// Torque bin width of the segments, N·m.
    #[arg(long, default_value_t = 10.0, allow_negative_numbers = true)]
    torque_bin: f64,
    /// Print the report as JSON (docs/compare-json.md).
    #[arg(long)]
    json: bool,
    /// Also write the segment table as CSV.
    #[arg(long, value_name = "FILE")]
    csv: Option<PathBuf>,
    /// Also write every run, segment and window level per harmonic to FILE
    /// as Apache Parquet (docs/parquet.md).
    #[arg(long, value_name = "FILE")]
    parquet: Option<PathBuf>,
    /// Write the charts (SVG and PNG) into this folder.
    #[arg(long, value_name = "DIR")]
    plots: Option<PathBuf>,
}

/// A count in [1, `max`] (the bounds of the node's `analysis.harmonics` and
/// `node.order_revolutions`).
fn count(name: &str, v: i64, max: i64) -> Result<usize, CompareError> {
    if (1..=max).contains(&v) {
        Ok(v as usize)
    } else {
        Err(CompareError::Option(format!(
            "{name} {v}: accepted an integer in [1, {max}]"
        )))
    }
}

fn request(text: &str, scale: f64, sample_rate_hz: Option<f64>) -> Result<Request, CompareError> {
    Ok(Request {
        spec: StreamSpec::parse(text)?,
        scaling: Scaling { scale },
        sampling: Sampling { sample_rate_hz },
    })
}

/// The bag and the replayed field: `--replay` followed by the bag and no
/// other input takes the bag as the input (the field is then accel_px).
fn resolve(args: &CompareArgs) -> crate::Result<(PathBuf, Option<String>)> {
    match (&args.input, &args.replay) {
        (Some(input), replay) => Ok((input.clone(), replay.clone())),
        (None, Some(bag)) => Ok((PathBuf::from(bag), Some(DEFAULT_REPLAY_FIELD.into()))),
        (None, None) => Err(crate::Error::Unsupported(
            "compare: the recorded run is missing: accepted `gearnoise compare BAG --measured TOPIC:FIELD`".into(),
        )),
    }
}

/// The replayed field when `--replay` names none.
const DEFAULT_REPLAY_FIELD: &str = "accel_px";

/// The options, and with `--replay` which copy of the bag's recorded parameters
/// was used (None: the preset).
fn options(
    args: &CompareArgs,
    input: &Path,
    replay: Option<&str>,
) -> crate::Result<(CompareOptions, Option<RecordSource>)> {
    let bag = replay.is_some().then_some(input);
    let (params, recorded) = args.config.load_for(bag)?;
    let shaft = || -> Result<String, CompareError> {
        compare::topic_of_type(input, compare::SHAFT_STATE_TYPE)?.ok_or_else(|| {
            CompareError::Speed(format!(
                "{} has no {} topic; name the speed with --speed TOPIC:FIELD",
                input.display(),
                compare::SHAFT_STATE_TYPE
            ))
        })
    };
    let speed = match &args.speed {
        Some(s) => s.clone(),
        None => format!("{}:speed_rpm", shaft()?),
    };
    let torque = match args.torque.as_deref() {
        Some("none") => None,
        Some(t) => Some(t.to_owned()),
        None => compare::topic_of_type(input, compare::SHAFT_STATE_TYPE)?
            .map(|t| format!("{t}:torque_nm")),
    };
    for (name, rate) in [
        ("--sample-rate", args.sample_rate),
        ("--predicted-sample-rate", args.predicted_sample_rate),
        ("--tacho-sample-rate", args.tacho_sample_rate),
    ] {
        if let Some(r) = rate {
            check_option(name, r, SAMPLE_RATE_RANGE_HZ, "Hz")?;
        }
    }
    let scale = unit_scale(&args.unit)?
        / check_option("--sensitivity", args.sensitivity, SENSITIVITY_RANGE, "")?;
    let order = OrderSettings {
        teeth: params.int("gear.pinion.teeth") as u32,
        revolutions: count("--revolutions", args.revolutions, 1000)?,
        harmonics: count("--harmonics", args.harmonics, 200)?,
        max_speed_variation: check_option(
            "--max-speed-variation",
            args.max_speed_variation,
            SPEED_VARIATION_RANGE,
            "",
        )?,
    };
    let options = CompareOptions {
        measured: request(&args.measured, scale, args.sample_rate)?,
        predicted: match replay {
            Some(field) => request(&format!("/replay:{field}"), 1.0, None)?,
            None => request(
                args.predicted
                    .as_deref()
                    .unwrap_or(compare::DEFAULT_PREDICTED),
                1.0,
                args.predicted_sample_rate,
            )?,
        },
        speed: request(
            &speed,
            unit_scale(&args.speed_unit)?,
            args.tacho_sample_rate,
        )?,
        tacho_pulses_per_rev: args
            .tacho_pulses
            .map(|n| check_option("--tacho-pulses", n, TACHO_PULSES_RANGE, ""))
            .transpose()?,
        torque: torque.map(|t| request(&t, 1.0, None)).transpose()?,
        order,
        bins: SegmentBins {
            speed_rpm: check_option("--speed-bin", args.speed_bin, SPEED_BIN_RANGE_RPM, "rpm")?,
            torque_nm: check_option("--torque-bin", args.torque_bin, TORQUE_BIN_RANGE_NM, "N·m")?,
        },
        max_delay_s: check_option(
            "--max-delay",
            args.max_delay,
            MAX_DELAY_RANGE_S,
            "s (0: no alignment)",
        )?,
        replay: replay.is_some().then_some(compare::Replay {
            params,
            predict: crate::session::replayed::replayed_stream,
        }),
    };
    Ok((options, recorded))
}

/// The report of the comparison `args` ask for (also `gearnoise report BAG -- ARGS`).
pub(super) fn report_of(args: &CompareArgs) -> crate::Result<compare::CompareReport> {
    let (input, replay) = resolve(args)?;
    Ok(compare::compare(
        &input,
        &options(args, &input, replay.as_deref())?.0,
    )?)
}

pub fn run(args: &CompareArgs) -> crate::Result<()> {
    let (input, replay) = resolve(args)?;
    let (options, recorded) = options(args, &input, replay.as_deref())?;
    if let Some(path) = &args.parquet {
        check_destination("--parquet", path)?;
    }
    // The warnings come first, also when the comparison then fails.
    let mut warnings = Vec::new();
    let result = compare::compare_warned(&input, &options, &mut warnings);
    for w in &warnings {
        eprintln!("gearnoise: warning: {w}");
    }
    let report = result?;
    // With --json stdout stays pure JSON: the notes go to stderr.
    let note = |line: String| {
        if args.json {
            eprintln!("{line}");
        } else {
            println!("{line}");
        }
    };
    if replay.is_some() {
        note(format!(
            "parameters: {}",
            super::replay::parameter_sources(&args.config, recorded)
        ));
    }
    let mut written = Vec::new();
    if let Some(path) = &args.csv {
        std::fs::write(path, report.to_csv())
            .map_err(|e| crate::Error::file("--csv", path.display().to_string(), e))?;
        written.push(path.clone());
    }
    if let Some(dir) = &args.plots {
        written.extend(write_plots(&report, dir)?);
    }
    if let Some(path) = &args.parquet {
        // The parameters the prediction ran on: the replay's, else the configuration.
        let params = match &options.replay {
            Some(r) => r.params.clone(),
            None => args.config.load_for(None)?.0,
        };
        let provenance = Provenance::of_bag("compare", &input)?;
        write_parquet(
            "--parquet",
            path,
            &comparison_table(&report, &params, &provenance)?,
        )?;
        written.push(path.clone());
    }
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&report.to_json()).unwrap_or_default()
        );
    } else {
        print!("{}", report.to_table());
    }
    for path in written {
        note(format!("wrote {}", path.display()));
    }
    Ok(())
}
