//! The command-line interface: clap commands, each a few lines over the library.

mod analyze;
mod bench;
mod bench_compare;
mod bench_session;
mod compare;
mod demo;
mod geometry;
mod live;
mod modes;
mod node;
mod params;
mod progress;
mod replay;
mod report;
mod sweep;
mod validate;

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};

use crate::config::ParamSet;
use crate::recording::BagReader;
use crate::session::recorded_params::RecordSource;
use crate::session::replay::open_for_replay;
use gearnoise_commands::{RecordedSources, Sources};

/// Exit code for bad input (configuration, files, usage).
pub const EXIT_BAD_INPUT: u8 = 2;

#[derive(Debug, Parser)]
#[command(
    name = "gearnoise",
    version,
    about = "Spur-gear structure-borne noise: model, analysis and virtual sensor"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Derived gear geometry, kinematics, mesh stiffness and static transmission error.
    Geometry(geometry::GeometryArgs),
    /// Steady-state harmonic table of one operating point (docs/model.md §8–§9).
    Analyze(analyze::AnalyzeArgs),
    /// The built-in run-up through the node's pipeline, with summary and plots.
    Demo(demo::DemoArgs),
    /// Time the transient simulation and the steady-state analysis.
    Bench(bench::BenchArgs),
    /// A recorded run's measured accelerometer stream against the prediction, per mesh harmonic.
    Compare(Box<compare::CompareArgs>),
    /// Natural frequencies and mass-normalised mode shapes of the LTI models.
    Modes(modes::ModesArgs),
    /// Steady-state analysis over a 1-D or 2-D grid of parameter values.
    Sweep(sweep::SweepArgs),
    /// The ROS 2 node: real-time virtual sensor over DDS (`--ros-args` after the options).
    Node(node::NodeArgs),
    /// Republish a bag's recorded inputs on DDS with their original timing.
    Play(node::PlayArgs),
    /// Test and benchmark peer of the node (publisher/listener).
    #[command(hide = true)]
    Probe(node::ProbeArgs),
    /// Run the model on a recorded run's inputs (no DDS, no wall clock) into a new bag.
    Replay(replay::ReplayArgs),
    /// Salvage every complete chunk of a damaged bag into a new, valid bag.
    Recover(replay::RecoverArgs),
    /// Regenerate a bag directory's metadata.yaml from its .mcap files.
    Reindex(replay::ReindexArgs),
    /// Print the parameter reference (Markdown), the full default parameter file (YAML, --yaml)
    /// or the parameters a recorded bag was made with (--bag BAG).
    Params(params::ParamsArgs),
    /// The model against the thesis's published numbers; exit status 1 when a row leaves its tolerance.
    Validate(validate::ValidateArgs),
    /// One self-contained HTML page summarising a recorded run (docs/report.md).
    Report(report::ReportArgs),
}

/// Exit code of `validate` when a row leaves its stated tolerance.
pub const EXIT_VALIDATION_FAILED: u8 = 1;

/// Parameter sources shared by every command.
#[derive(Debug, Args, Clone)]
pub struct ConfigArgs {
    /// Built-in preset to start from.
    #[arg(long, default_value = "nasa-glenn")]
    pub preset: String,
    /// ROS 2 parameter YAML file(s), applied in order.
    #[arg(long = "config", value_name = "FILE")]
    pub config: Vec<PathBuf>,
    /// Override one parameter: dotted.name=value (YAML flow values for arrays).
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
}

impl ConfigArgs {
    /// The sources as the library takes them.
    pub fn sources(&self) -> Sources {
        Sources {
            preset: self.preset.clone(),
            config: self.config.clone(),
            set: self.set.clone(),
        }
    }

    /// The preset, overlaid by the config files, then by every `--set`.
    pub fn load(&self) -> anyhow::Result<ParamSet> {
        Ok(self.load_over_recording(None)?.0)
    }

    /// The preset, overlaid by the parameters recorded in `bag` (if it holds
    /// them), then by the config files, then by every `--set`; and whether the
    /// bag's parameters were applied.
    pub fn load_over_recording(&self, bag: Option<&Path>) -> anyhow::Result<(ParamSet, bool)> {
        match bag {
            Some(bag) => self.load_over(Some((&open_for_replay(bag)?, bag))),
            None => self.load_over(None),
        }
    }

    /// [`Self::load_over_recording`] of a bag already open (`path` names it).
    pub fn load_over(&self, bag: Option<(&BagReader, &Path)>) -> anyhow::Result<(ParamSet, bool)> {
        warned(|w| self.sources().load_over(bag, w))
    }
}

/// Runs `f`, printing the warnings it collects to stderr (also when it fails).
pub(crate) fn warned<T, E>(f: impl FnOnce(&mut Vec<String>) -> Result<T, E>) -> anyhow::Result<T>
where
    E: std::error::Error + Send + Sync + 'static,
{
    let mut warnings = Vec::new();
    let result = f(&mut warnings);
    for warning in warnings {
        eprintln!("gearnoise: warning: {warning}");
    }
    Ok(result?)
}

/// Parameter sources of a command that runs the model on a recorded bag: by
/// default the parameters the bag was recorded with come between the preset
/// and the config files.
#[derive(Debug, Args, Clone)]
pub struct RecordedConfigArgs {
    #[command(flatten)]
    pub config: ConfigArgs,
    /// Ignore the parameters recorded in the bag: start from --preset.
    #[arg(long)]
    pub no_recorded_parameters: bool,
    /// Read the files the bag's recorded parameters name (traces, stiffness
    /// table, transfer function); without it such a bag is refused unless
    /// --set/--config gives those parameters.
    #[arg(long)]
    pub allow_recorded_files: bool,
}

impl RecordedConfigArgs {
    /// The sources as the library takes them.
    pub fn sources(&self) -> RecordedSources {
        RecordedSources {
            sources: self.config.sources(),
            no_recorded_parameters: self.no_recorded_parameters,
            allow_recorded_files: self.allow_recorded_files,
        }
    }

    /// [`ConfigArgs::load_over_recording`] of `bag`, unless told to ignore it.
    pub fn load_for(&self, bag: Option<&Path>) -> anyhow::Result<(ParamSet, Option<RecordSource>)> {
        warned(|w| self.sources().load_for(bag, w))
    }

    /// [`Self::load_for`] of a bag already open (`path` names it).
    pub fn load_for_open(
        &self,
        reader: &BagReader,
        path: &Path,
    ) -> anyhow::Result<(ParamSet, Option<RecordSource>)> {
        warned(|w| self.sources().load_for_open(reader, path, w))
    }
}

/// Exit status of a process whose output pipe was closed (as if by SIGPIPE).
const EXIT_BROKEN_PIPE: i32 = 128 + 13;

/// A range of levels, dB: `min-max`, or `min to max` when an end is −inf dB
/// (zero pressure, docs/model.md §9), which a dash would make read as `--inf`.
pub(crate) fn level_range(min: f64, max: f64) -> String {
    if min.is_finite() && max.is_finite() {
        format!("{min:.2}-{max:.2}")
    } else {
        format!("{min:.2} to {max:.2}")
    }
}

/// `gearnoise … | head` closes stdout early. Rust ignores SIGPIPE, so the next
/// print panics ("failed printing to stdout: Broken pipe"); exit quietly with
/// the shell's SIGPIPE status instead, as Unix tools do. Every other panic
/// keeps the default report.
fn exit_quietly_on_broken_pipe() {
    let default = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let payload = info.payload();
        let message = payload
            .downcast_ref::<String>()
            .map(String::as_str)
            .or_else(|| payload.downcast_ref::<&str>().copied())
            .unwrap_or("");
        if message.starts_with("failed printing to stdout") && message.contains("Broken pipe") {
            std::process::exit(EXIT_BROKEN_PIPE);
        }
        default(info);
    }));
}

/// Run the CLI; errors print one line and give exit code 2 for bad input.
pub fn main() -> ExitCode {
    exit_quietly_on_broken_pipe();
    let args: Vec<String> = std::env::args().collect();
    let (ros, rest) = match crate::ros::node::RosArgs::split(&args) {
        Ok(split) => split,
        Err(e) => {
            eprintln!("gearnoise: error: {e}");
            return ExitCode::from(EXIT_BAD_INPUT);
        }
    };
    let cli = Cli::parse_from(rest);
    if ros != crate::ros::node::RosArgs::default() && !matches!(cli.command, Command::Node(_)) {
        eprintln!("gearnoise: error: --ros-args: accepted only by `gearnoise node`");
        return ExitCode::from(EXIT_BAD_INPUT);
    }
    if let Command::Validate(args) = &cli.command {
        return match validate::run(args) {
            Ok(report) if report.pass => ExitCode::SUCCESS,
            Ok(_) => ExitCode::from(EXIT_VALIDATION_FAILED),
            Err(e) => {
                eprintln!("gearnoise: error: {e}");
                ExitCode::from(EXIT_BAD_INPUT)
            }
        };
    }
    let result = match cli.command {
        Command::Node(args) => node::run_node(&args, &ros),
        Command::Play(args) => node::run_play(&args),
        Command::Probe(args) => node::run_probe(&args),
        Command::Geometry(args) => geometry::run(&args),
        Command::Modes(args) => modes::run(&args),
        Command::Params(args) => params::run(&args),
        Command::Analyze(args) => analyze::run(&args),
        Command::Bench(args) => bench::run(&args),
        Command::Compare(args) => compare::run(&args),
        Command::Demo(args) => demo::run(&args),
        Command::Sweep(args) => sweep::run(&args),
        Command::Replay(args) => replay::replay(&args),
        Command::Recover(args) => replay::recover_bag(&args),
        Command::Reindex(args) => replay::reindex_bag(&args),
        Command::Report(args) => report::run(&args),
        Command::Validate(_) => Ok(()), // handled above
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("gearnoise: error: {e}");
            ExitCode::from(EXIT_BAD_INPUT)
        }
    }
}
