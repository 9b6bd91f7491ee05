//! `gearnoise report`: one self-contained HTML page summarising a recorded run
//! (docs/report.md): the speed and torque history, the sound pressure level per
//! mesh harmonic against speed (docs/model.md §9), the Campbell crossings the
//! run passed (§1, §7), the comparison with a measured stream when one is asked
//! for or was recorded, the parameters and the diagnostics.
//!
//! [`read`] gathers what the bag holds ([`RunData`]), [`crossings`] finds the
//! resonance speeds inside the run's speed range, [`html`] writes the page with
//! inline SVG charts ([`charts`]); every text from the bag is escaped and
//! bounded there.

pub mod charts;
pub mod crossings;
pub mod html;
pub mod read;
pub mod sections;

use std::path::{Path, PathBuf};

use crate::compare::CompareReport;
use crate::config::ParamSet;
use crate::dynamics::lti::natural_frequencies;
use crate::dynamics::GearSystem;
use crate::messages::{
    DiagnosticStatus, HarmonicComparison, HarmonicSpl, JointState, RosMessage, ShaftState,
};
use crate::recording::BagReader;
use crate::session::replay::replay_timed;
use crate::session::{InputKind, Output};
use gearnoise_session::error::{RecordingError, Result};

pub use crossings::{crossings, Crossing};
pub use read::{read, RunData};

/// Most points of one chart line (longer histories are thinned evenly).
pub const MAX_CHART_POINTS: usize = 2000;
/// Most diagnostic statuses listed (the latest of each name).
pub const MAX_STATUSES: usize = 40;
/// Most key/value pairs listed per diagnostic status.
pub const MAX_STATUS_VALUES: usize = 12;
/// Most topics listed.
pub const MAX_TOPICS: usize = 60;

/// One sample of the drive: pinion speed and torque at a time of the run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DrivePoint {
    /// Seconds since the bag's first message (log time).
    pub time_s: f64,
    /// Pinion speed, rpm.
    pub speed_rpm: f64,
    /// Pinion torque, N·m.
    pub torque_nm: f64,
}

/// Where the harmonic levels of the report come from.
#[derive(Debug, Clone, PartialEq)]
pub enum LevelSource {
    /// The bag's recorded `HarmonicSpl` topic.
    Recorded(String),
    /// A replay of the model on the bag's inputs (no harmonic reports recorded).
    Replayed {
        /// Rejected inputs per `kind.field` during the replay.
        rejected: Vec<(String, u64)>,
        /// Vibration blocks the replay produced.
        blocks: u64,
    },
}

/// The comparison section's content.
#[derive(Debug, Clone)]
pub enum Comparison {
    /// `gearnoise compare` run on the bag with these arguments.
    Engine {
        /// The arguments after `--`, as given.
        arguments: Vec<String>,
        /// Its report.
        report: Box<CompareReport>,
    },
    /// The node's live comparison recorded on this topic.
    Recorded {
        /// The topic.
        topic: String,
        /// Its messages, in log-time order.
        windows: Vec<HarmonicComparison>,
    },
    /// None made: the topics that could hold a measured stream (not written
    /// by gearnoise), with their types.
    None {
        /// (topic, type, messages).
        candidates: Vec<(String, String, u64)>,
    },
}

/// The last status of one diagnostic name, and how often each level occurred.
#[derive(Debug, Clone, PartialEq)]
pub struct StatusSummary {
    /// The latest status of this name.
    pub last: DiagnosticStatus,
    /// Seconds since the bag's first message at which it was recorded.
    pub time_s: f64,
    /// Messages per level OK, WARN, ERROR, STALE (other levels count as STALE).
    pub levels: [u64; 4],
}

/// Everything the page shows.
#[derive(Debug, Clone)]
pub struct RunReport {
    /// What the bag holds.
    pub run: RunData,
    /// The harmonic level reports, in time order.
    pub levels: Vec<HarmonicSpl>,
    /// Where they come from.
    pub level_source: LevelSource,
    /// The parameters of the model (the bag's recorded ones unless told otherwise).
    pub params: ParamSet,
    /// Where they come from, as a sentence part.
    pub param_source: String,
    /// The natural frequencies the crossings are of, Hz (rigid-body mode left out).
    pub naturals_hz: Vec<f64>,
    /// Which model's natural frequencies: `6DOF LTI` or `1DOF LTI`.
    pub naturals_model: &'static str,
    /// The crossings inside the run's speed range.
    pub crossings: Vec<Crossing>,
    /// The comparison section.
    pub comparison: Comparison,
    /// Warnings (inapplicable parameters, comparison warnings), one line each.
    pub warnings: Vec<String>,
    /// The bag as named on the command line.
    pub input: PathBuf,
}

/// Gathers the page's content from the bag `reader` (opened from `input`):
/// the recorded harmonic reports, or with none a replay of the model with
/// `params` on the bag's inputs; `engine` is a comparison already made by
/// `gearnoise compare` with the given arguments. A bag with neither drive
/// input (ShaftState, JointState) nor harmonic reports is refused.
pub fn assemble(
    input: &Path,
    reader: &BagReader,
    params: ParamSet,
    param_source: String,
    engine: Option<(Vec<String>, CompareReport)>,
) -> Result<RunReport> {
    let run = read(reader, input)?;
    let drive_messages: u64 = reader
        .topics()
        .iter()
        .filter(|t| {
            matches!(
                InputKind::of_type(&t.type_name),
                Some(InputKind::Shaft | InputKind::Joint)
            )
        })
        .map(|t| t.message_count)
        .sum();
    if drive_messages == 0 && run.harmonics.is_empty() {
        return Err(RecordingError::new(
            input,
            None,
            format!(
                "nothing to report: no drive input ({} or {} messages) and no harmonic reports ({})",
                ShaftState::TYPE.ros2_name(),
                JointState::TYPE.ros2_name(),
                HarmonicSpl::TYPE.ros2_name()
            ),
        ).into());
    }
    let (levels, level_source) = match &run.harmonics_topic {
        Some(topic) => (run.harmonics.clone(), LevelSource::Recorded(topic.clone())),
        None => {
            let mut levels = Vec::new();
            let replay = replay_timed(
                reader,
                input,
                None,
                &params,
                None,
                |e| {
                    if let Output::Harmonics(h) = &e.output {
                        levels.push(h.clone());
                    }
                },
                |_, _| {},
            )?;
            let source = LevelSource::Replayed {
                rejected: replay.rejected.into_iter().collect(),
                blocks: replay.blocks,
            };
            (levels, source)
        }
    };
    let typed = params.typed();
    let modes = natural_frequencies(&GearSystem::from_params(&typed)?);
    let (naturals_hz, naturals_model) = if typed.analysis.model.is_six_dof() {
        (modes.six_dof_hz[1..].to_vec(), "6DOF LTI")
    } else {
        (modes.one_dof_hz.clone(), "1DOF LTI")
    };
    let teeth = typed.gear.pinion.teeth;
    let harmonics = typed.analysis.harmonics as usize;
    let found = match run.speed_range(&levels) {
        Some(range) => crossings(&naturals_hz, harmonics, teeth, range, &run.drive),
        None => Vec::new(),
    };
    let mut warnings = crate::analysis::inapplicable_parameters(&params);
    let comparison = match engine {
        Some((arguments, report)) => {
            warnings.extend(report.warnings.iter().cloned());
            Comparison::Engine {
                arguments,
                report: Box::new(report),
            }
        }
        None => match &run.comparison_topic {
            Some(topic) => Comparison::Recorded {
                topic: topic.clone(),
                windows: run.comparisons.clone(),
            },
            None => Comparison::None {
                candidates: run.candidate_streams(),
            },
        },
    };
    Ok(RunReport {
        run,
        levels,
        level_source,
        params,
        param_source,
        naturals_hz,
        naturals_model,
        crossings: found,
        comparison,
        warnings,
        input: input.to_path_buf(),
    })
}

/// The page of `report`: HTML with its charts inline.
pub fn render(report: &RunReport) -> Result<String> {
    let charts = charts::charts(report)?;
    Ok(html::page(report, &charts))
}
