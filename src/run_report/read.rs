//! One pass over a bag: the drive history, the recorded harmonic reports,
//! comparisons and diagnostics, the surface-profile changes and the topic list.

use std::collections::BTreeMap;
use std::path::Path;

use serde::de::DeserializeOwned;

use super::{DrivePoint, StatusSummary};
use crate::messages::{
    from_cdr_payload, Clock, DiagnosticArray, HarmonicComparison, HarmonicSpl, JointState,
    RosMessage, ShaftState, SurfaceProfile, VibrationBlock,
};
use crate::recording::{BagMessage, BagReader};
use gearnoise_session::error::{RecordingError, Result};

/// One topic of the bag.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TopicRow {
    /// Topic name.
    pub topic: String,
    /// ROS type.
    pub type_name: String,
    /// Messages on it.
    pub messages: u64,
}

/// A surface-profile message of the run.
#[derive(Debug, Clone, PartialEq)]
pub struct ProfileChange {
    /// Seconds since the bag's first message.
    pub time_s: f64,
    /// `pinion` or `gear`.
    pub gear: &'static str,
    /// Undulation kind (bounded text from the bag).
    pub kind: String,
    /// Amplitude, µm.
    pub amplitude_um: f64,
}

/// What one pass over the bag found.
#[derive(Debug, Clone, Default)]
pub struct RunData {
    /// Log time of the first message, ns since the epoch of the bag's clock.
    pub start_ns: u64,
    /// Last minus first log time, s.
    pub duration_s: f64,
    /// Every topic.
    pub topics: Vec<TopicRow>,
    /// The ShaftState samples (empty when the drive came as JointState).
    pub drive: Vec<DrivePoint>,
    /// The ShaftState topic, if any.
    pub drive_topic: Option<String>,
    /// Surface-profile messages.
    pub profiles: Vec<ProfileChange>,
    /// Recorded HarmonicSpl reports, and their topic (the first such topic).
    pub harmonics: Vec<HarmonicSpl>,
    pub harmonics_topic: Option<String>,
    /// Recorded live comparisons, and their topic.
    pub comparisons: Vec<HarmonicComparison>,
    pub comparison_topic: Option<String>,
    /// The latest status of each diagnostic name (first [`super::MAX_STATUSES`] names).
    pub statuses: Vec<StatusSummary>,
    /// DiagnosticArray messages read.
    pub diagnostic_messages: u64,
    /// Names beyond [`super::MAX_STATUSES`], not listed.
    pub statuses_left_out: u64,
}

/// The types gearnoise reads or writes: a topic of any other type may hold a
/// measured stream.
fn is_gearnoise_type(type_name: &str) -> bool {
    let norm = type_name.replace("/msg/", "/");
    [
        ShaftState::TYPE,
        JointState::TYPE,
        SurfaceProfile::TYPE,
        VibrationBlock::TYPE,
        HarmonicSpl::TYPE,
        HarmonicComparison::TYPE,
        DiagnosticArray::TYPE,
        Clock::TYPE,
        crate::messages::ParameterEvent::TYPE,
    ]
    .iter()
    .any(|t| t.short_name() == norm)
        || norm == "rcl_interfaces/Log"
}

impl RunData {
    /// Topics with messages whose type gearnoise neither reads nor writes
    /// (its own recorded-parameters topic, a `std_msgs/msg/String`, is not one).
    pub fn candidate_streams(&self) -> Vec<(String, String, u64)> {
        self.topics
            .iter()
            .filter(|t| {
                t.messages > 0
                    && !is_gearnoise_type(&t.type_name)
                    && t.topic != crate::session::recorded_params::PARAMETERS_TOPIC
            })
            .map(|t| (t.topic.clone(), t.type_name.clone(), t.messages))
            .collect()
    }

    /// Lowest and highest pinion speed of the run, rpm: of the ShaftState
    /// samples, else of the harmonic reports.
    pub fn speed_range(&self, levels: &[HarmonicSpl]) -> Option<(f64, f64)> {
        let speeds: Vec<f64> = if self.drive.is_empty() {
            levels.iter().map(|r| r.speed_rpm).collect()
        } else {
            self.drive.iter().map(|d| d.speed_rpm).collect()
        };
        crate::plots::finite_range(speeds)
    }
}

fn of_type(type_name: &str, t: &crate::messages::RosTypeName) -> bool {
    type_name.replace("/msg/", "/") == t.short_name()
}

fn decode<T: DeserializeOwned>(input: &Path, msg: &BagMessage) -> Result<T> {
    from_cdr_payload(&msg.data).map_err(|e| {
        RecordingError::new(
            input,
            None,
            format!(
                "topic {} at log time {} ns: {e}",
                crate::snippet::snippet(&msg.topic.topic, crate::snippet::MAX_NAME_BYTES),
                msg.log_time
            ),
        )
        .into()
    })
}

/// Reads `reader` (opened from `input`) once.
pub fn read(reader: &BagReader, input: &Path) -> Result<RunData> {
    let (start_ns, end_ns) = reader.time_range().unwrap_or((0, 0));
    let mut run = RunData {
        start_ns,
        duration_s: (end_ns.saturating_sub(start_ns)) as f64 * 1e-9,
        topics: reader
            .topics()
            .iter()
            .map(|t| TopicRow {
                topic: t.topic.clone(),
                type_name: t.type_name.clone(),
                messages: t.message_count,
            })
            .collect(),
        ..RunData::default()
    };
    let first_of = |t: &crate::messages::RosTypeName| {
        reader
            .topics()
            .iter()
            .find(|i| of_type(&i.type_name, t) && i.message_count > 0)
            .map(|i| i.topic.clone())
    };
    run.drive_topic = first_of(&ShaftState::TYPE);
    run.harmonics_topic = first_of(&HarmonicSpl::TYPE);
    run.comparison_topic = first_of(&HarmonicComparison::TYPE);
    let mut statuses: BTreeMap<String, usize> = BTreeMap::new();
    for msg in reader.messages() {
        let msg = msg?;
        let time_s = msg.log_time.saturating_sub(start_ns) as f64 * 1e-9;
        let topic = msg.topic.topic.as_str();
        let ty = msg.topic.type_name.as_str();
        if run.drive_topic.as_deref() == Some(topic) {
            let s: ShaftState = decode(input, &msg)?;
            run.drive.push(DrivePoint {
                time_s,
                speed_rpm: s.speed_rpm,
                torque_nm: s.torque_nm,
            });
        } else if run.harmonics_topic.as_deref() == Some(topic) {
            run.harmonics.push(decode(input, &msg)?);
        } else if run.comparison_topic.as_deref() == Some(topic) {
            run.comparisons.push(decode(input, &msg)?);
        } else if of_type(ty, &SurfaceProfile::TYPE) {
            let p: SurfaceProfile = decode(input, &msg)?;
            run.profiles.push(ProfileChange {
                time_s,
                gear: if p.gear == SurfaceProfile::GEAR {
                    "gear"
                } else {
                    "pinion"
                },
                kind: crate::snippet::snippet(&p.kind, crate::snippet::MAX_NAME_BYTES),
                amplitude_um: p.amplitude_um,
            });
        } else if of_type(ty, &DiagnosticArray::TYPE) {
            let a: DiagnosticArray = decode(input, &msg)?;
            run.diagnostic_messages += 1;
            for status in a.status {
                add_status(&mut run, &mut statuses, status, time_s);
            }
        }
    }
    Ok(run)
}

/// Keeps the latest status of each name and counts its levels.
fn add_status(
    run: &mut RunData,
    index: &mut BTreeMap<String, usize>,
    status: crate::messages::DiagnosticStatus,
    time_s: f64,
) {
    let level = usize::from(status.level.min(3));
    let slot = match index.get(&status.name) {
        Some(&i) => i,
        None if run.statuses.len() < super::MAX_STATUSES => {
            index.insert(status.name.clone(), run.statuses.len());
            run.statuses.push(StatusSummary {
                last: status.clone(),
                time_s,
                levels: [0; 4],
            });
            run.statuses.len() - 1
        }
        None => {
            run.statuses_left_out += 1;
            return;
        }
    };
    let s = &mut run.statuses[slot];
    s.levels[level] += 1;
    s.last = status;
    s.time_s = time_s;
}
