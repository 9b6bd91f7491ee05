//! `gearnoise compare`: a recorded run's measured accelerometer stream
//! against the prediction, per mesh harmonic and operating segment.

use std::path::PathBuf;

use clap::Args;

use super::RecordedConfigArgs;
use crate::compare;
use crate::plots::compare::write_plots;
use crate::tables::{check_destination, write_parquet};
use gearnoise_commands::compare::{self as commands, Settings};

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
    #[arg(long, value_name = "FIELD", num_args = 0..=1, default_missing_value = commands::DEFAULT_REPLAY_FIELD)]
    replay: Option<String>,
    /// Unit of the measured values: m/s2 or g.
    #[arg(long, default_value = commands::DEFAULT_UNIT)]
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
    #[arg(long, default_value = commands::DEFAULT_SPEED_UNIT)]
    speed_unit: String,
    /// Pinion torque (N·m), TOPIC:FIELD (default: the ShaftState's torque_nm; `none` for speed bins only).
    #[arg(long, value_name = "TOPIC:FIELD")]
    torque: Option<String>,
    /// Mesh harmonics compared.
    #[arg(long, default_value_t = commands::DEFAULT_HARMONICS, allow_negative_numbers = true)]
    harmonics: i64,
    /// Pinion revolutions per order-tracking window.
    #[arg(long, default_value_t = commands::DEFAULT_REVOLUTIONS, allow_negative_numbers = true)]
    revolutions: i64,
    /// Largest (max − min)/mean of the speed within a window; unsteadier windows are skipped.
    #[arg(long, default_value_t = commands::DEFAULT_MAX_SPEED_VARIATION, allow_negative_numbers = true)]
    max_speed_variation: f64,
    /// Largest delay searched between the streams, ±s (0: no alignment).
    #[arg(long, default_value_t = commands::DEFAULT_MAX_DELAY_S, allow_negative_numbers = true)]
    max_delay: f64,
    /// Speed bin width of the segments, rpm.
    #[arg(long, default_value_t = commands::DEFAULT_SPEED_BIN_RPM, allow_negative_numbers = true)]
    speed_bin: f64,
    /// Torque bin width of the segments, N·m.
    #[arg(long, default_value_t = commands::DEFAULT_TORQUE_BIN_NM, allow_negative_numbers = true)]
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

impl CompareArgs {
    /// The settings as the library takes them.
    fn settings(&self, replay: Option<String>) -> Settings {
        Settings {
            measured: self.measured.clone(),
            predicted: self.predicted.clone(),
            replay,
            unit: self.unit.clone(),
            sensitivity: self.sensitivity,
            sample_rate: self.sample_rate,
            predicted_sample_rate: self.predicted_sample_rate,
            speed: self.speed.clone(),
            tacho_pulses: self.tacho_pulses,
            tacho_sample_rate: self.tacho_sample_rate,
            speed_unit: self.speed_unit.clone(),
            torque: self.torque.clone(),
            harmonics: self.harmonics,
            revolutions: self.revolutions,
            max_speed_variation: self.max_speed_variation,
            max_delay: self.max_delay,
            speed_bin: self.speed_bin,
            torque_bin: self.torque_bin,
        }
    }
}

/// The bag and the settings of `args`.
fn resolve(args: &CompareArgs) -> anyhow::Result<(PathBuf, Settings)> {
    let (input, replay) = commands::resolve(args.input.as_deref(), args.replay.as_deref())?;
    Ok((input, args.settings(replay)))
}

/// The report of the comparison `args` ask for (also `gearnoise report BAG -- ARGS`).
pub(super) fn report_of(args: &CompareArgs) -> anyhow::Result<compare::CompareReport> {
    let (input, settings) = resolve(args)?;
    let (options, _) =
        super::warned(|w| commands::options(&settings, &args.config.sources(), &input, w))?;
    Ok(compare::compare(&input, &options)?)
}

pub fn run(args: &CompareArgs) -> anyhow::Result<()> {
    let (input, settings) = resolve(args)?;
    let sources = args.config.sources();
    let mut warnings = Vec::new();
    let options = commands::options(&settings, &sources, &input, &mut warnings);
    let checked = options.and_then(|(options, recorded)| {
        if let Some(path) = &args.parquet {
            check_destination("--parquet", path)?;
        }
        Ok((options, recorded))
    });
    let (options, recorded) = match checked {
        Ok(o) => o,
        Err(e) => {
            print_warnings(&warnings);
            return Err(e.into());
        }
    };
    // The warnings come first, also when the comparison then fails.
    let result = compare::compare_warned(&input, &options, &mut warnings);
    print_warnings(&warnings);
    let report = result?;
    // With --json stdout stays pure JSON: the notes go to stderr.
    let note = |line: String| {
        if args.json {
            eprintln!("{line}");
        } else {
            println!("{line}");
        }
    };
    if settings.replay.is_some() {
        note(format!("parameters: {}", sources.describe(recorded)));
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
    let report = match &args.parquet {
        Some(path) => {
            // The parameters the prediction ran on: the replay's, else the configuration.
            let params = match options.replay {
                Some(r) => r.params,
                None => args.config.load_for(None)?.0,
            };
            let comparison = commands::Comparison {
                report,
                params,
                recorded,
            };
            write_parquet("--parquet", path, &commands::table(&comparison, &input)?)?;
            written.push(path.clone());
            comparison.report
        }
        None => report,
    };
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

fn print_warnings(warnings: &[String]) {
    for w in warnings {
        eprintln!("gearnoise: warning: {w}");
    }
}
