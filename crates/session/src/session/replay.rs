//! Offline replay: a recorded run's inputs through a fresh [`Session`], in
//! log-time order, on the recorded receive times (no DDS, no wall clock).
//!
//! The inputs are offered exactly as the live node offered them: each input
//! with log time L is queued after the session has been advanced to L − 1 ns,
//! so every block sees the same inputs it saw live (see the scheduling rule in
//! [`super`]), and the outputs are the same bits. With a live comparison
//! (`compare.measured_topic`), the measured topic's messages are inputs too and
//! the comparisons outputs: the same bits as `/gearnoise/harmonic_comparison` live.

use std::collections::BTreeMap;
use std::path::Path;

use super::compare::{CompareConfig, Measured};
use super::record::{RecordTap, SessionRecorder};
use super::recorded_params::recorded_node;
use super::topics::TopicNames;
use super::{Emitted, Input, InputKind, Received, Session};
use crate::compare::signal::log_time_ns;
use crate::config::ParamSet;
use crate::dynamics::simulator::BuildClock;
use crate::error::{RecordingError, Result, SessionError};
use crate::messages::{JointState, MsgSet, RosMessage, ShaftState, Time};
use crate::recording::{BagReader, BagSummary, ReadOptions};

/// What a replay did.
#[derive(Debug, Clone, PartialEq)]
pub struct ReplayReport {
    /// Input messages offered to the session, per topic.
    pub inputs: BTreeMap<String, u64>,
    /// Vibration blocks and harmonic reports produced.
    pub blocks: u64,
    pub harmonics: u64,
    /// Live comparisons produced (with `compare.measured_topic`).
    pub comparisons: u64,
    /// The measured topic replayed (None without a comparison, or when the bag
    /// has no topic of that name and type).
    pub measured_topic: Option<String>,
    /// Rejected inputs per `kind.field`.
    pub rejected: BTreeMap<String, u64>,
    /// Log-time span of the inputs, s.
    pub seconds: f64,
    /// Propagators and stage grids the model built (and, from
    /// [`replay_timed`], the time it took).
    pub builds: crate::dynamics::simulator::BuildCounts,
    /// The bag written, if any.
    pub bag: Option<BagSummary>,
}

/// The topic names of the replayed bag: the node's defaults, with the input
/// topics renamed to those the recording used.
fn names_of(reader: &BagReader) -> TopicNames {
    let mut names = TopicNames::default();
    for t in reader.topics() {
        let slot = match InputKind::of_type(&t.type_name) {
            Some(InputKind::Shaft) => &mut names.shaft_state,
            Some(InputKind::Joint) => &mut names.joint_states,
            Some(InputKind::Profile) => &mut names.surface_profile,
            Some(InputKind::Parameters) => &mut names.parameter_events,
            None => continue,
        };
        *slot = t.topic.clone();
    }
    names
}

/// The bag topic of the session's measured stream: `compare.measured_topic`
/// (a relative name resolved in the namespace of the recorded `node`) of type
/// `compare.measured_type`; None without a comparison or such a topic.
fn measured_topic_of(
    reader: &BagReader,
    compare: Option<&CompareConfig>,
    node: Option<&str>,
) -> Option<String> {
    let c = compare?;
    let name = if c.topic.starts_with('/') {
        c.topic.clone()
    } else {
        let ns = node
            .and_then(|n| n.rsplit_once('/'))
            .map_or("", |(ns, _)| ns);
        format!("{ns}/{}", c.topic.strip_prefix("~/").unwrap_or(&c.topic))
    };
    reader
        .topics()
        .iter()
        .any(|t| t.topic == name && t.type_name == c.type_name)
        .then_some(name)
}

/// Refuse a bag the session cannot replay: without drive input (ShaftState
/// or JointState messages), or whose input topics carry a schema that does
/// not encode like gearnoise's (the payloads would be misread).
fn check_inputs(reader: &BagReader, input: &Path, measured: Option<&str>) -> Result<()> {
    let fail = |reason: String| Err(RecordingError::new(input, None, reason).into());
    let drive = reader.topics().iter().any(|t| {
        matches!(
            InputKind::of_type(&t.type_name),
            Some(InputKind::Shaft | InputKind::Joint)
        ) && t.message_count > 0
    });
    if !drive {
        return fail(format!(
            "no drive input to replay: expected messages of {} or {}",
            ShaftState::TYPE.ros2_name(),
            JointState::TYPE.ros2_name()
        ));
    }
    let ours = MsgSet::embedded().map_err(|e| RecordingError::new(input, None, e.to_string()))?;
    for t in reader.topics() {
        let is_input =
            InputKind::of_type(&t.type_name).is_some() || measured == Some(t.topic.as_str());
        if !is_input || t.message_count == 0 {
            continue;
        }
        if t.schema_encoding != "ros2msg" {
            return fail(format!(
                "topic {}: schema encoding `{}`, accepted `ros2msg`",
                t.topic, t.schema_encoding
            ));
        }
        let difference = match MsgSet::from_ros2msg_schema(&t.type_name, &t.schema_text) {
            Ok(theirs) => theirs.layout_difference(ours, &t.type_name),
            Err(e) => Some(e.to_string()),
        };
        if let Some(d) = difference {
            return fail(format!(
                "topic {}: its {} schema does not match gearnoise's: {d}",
                t.topic, t.type_name
            ));
        }
    }
    Ok(())
}

/// Runs `session` offline on `inputs` (in receive order), as the live node
/// would have: each input is queued once the session has been advanced to just
/// before its receive time, and at the end the session is advanced to the
/// later of the last input and `until_ns`. `recorder` (if any) gets every input
/// and every output (log time = its due time); `on_output` sees every output.
/// Returns the receive-time span of the inputs.
pub fn feed(
    session: &mut Session,
    inputs: impl IntoIterator<Item = Result<Received>>,
    mut recorder: Option<&mut SessionRecorder>,
    until_ns: u64,
    mut on_output: impl FnMut(&Emitted),
) -> Result<Option<(u64, u64)>> {
    let mut failed: Option<SessionError> = None;
    let mut sink = |e: Emitted, rec: &mut Option<&mut SessionRecorder>| {
        if let Some(r) = rec.as_mut() {
            if let Err(err) = r.output(&e, e.at_ns) {
                failed.get_or_insert(err);
            }
        }
        on_output(&e);
    };
    let mut span: Option<(u64, u64)> = None;
    for r in inputs {
        let r = r?;
        session.advance_to(r.receive_ns.saturating_sub(1), |e| sink(e, &mut recorder));
        if let Some(rec) = recorder.as_mut() {
            rec.input(&r)?;
        }
        span = Some(span.map_or((r.receive_ns, r.receive_ns), |(a, _)| (a, r.receive_ns)));
        session.receive(r);
    }
    if let Some((_, last)) = span {
        session.advance_to(last.max(until_ns), |e| sink(e, &mut recorder));
    }
    match failed {
        Some(e) => Err(e),
        None => Ok(span),
    }
}

/// Opens a bag (directory or `.mcap`) for replay: strictly, so that damage is
/// an error naming the file and offset (`recover` salvages a damaged bag).
pub fn open_for_replay(input: &Path) -> Result<BagReader> {
    Ok(BagReader::open_with(
        input,
        ReadOptions { tolerant: false },
    )?)
}

/// Replay the bag (directory or `.mcap`) at `input` with `params`; every output
/// goes to `on_output`, and with `out` to a new bag holding the inputs and the
/// fresh outputs. `progress(done, total)` is called every 64 messages.
pub fn replay_bag(
    input: &Path,
    out: Option<&Path>,
    params: &ParamSet,
    on_output: impl FnMut(&Emitted),
    progress: impl FnMut(u64, u64),
) -> Result<ReplayReport> {
    let reader = open_for_replay(input)?;
    replay_timed(&reader, input, out, params, None, on_output, progress)
}

/// [`replay_bag`] of a bag already open (`input` names it in errors), whose
/// report also gives the time the model spent building propagators on the
/// caller's `clock`, if any (a benchmark's; the outputs are the same).
pub fn replay_timed(
    reader: &BagReader,
    input: &Path,
    out: Option<&Path>,
    params: &ParamSet,
    clock: Option<BuildClock>,
    on_output: impl FnMut(&Emitted),
    progress: impl FnMut(u64, u64),
) -> Result<ReplayReport> {
    let options = ReplayOptions {
        out,
        clock,
        live: None,
    };
    replay_with(reader, input, params, options, on_output, progress)
}

/// A replay shown live: every message it records also goes to `tap` (the live
/// view), which is given up to `wait` to find a reader once it has the topics, and
/// `pace` is called with each input's receive time, ns, before the input is fed
/// (where a paced replay waits: the session itself knows no clock).
pub struct LiveReplay<'a> {
    pub tap: Box<dyn RecordTap>,
    pub wait: std::time::Duration,
    pub pace: &'a mut dyn FnMut(u64),
}

/// Where a replay goes besides its outputs: a bag of its own, a benchmark's
/// propagator-build clock, a live view.
#[derive(Default)]
pub struct ReplayOptions<'a> {
    /// New bag directory for the inputs and the fresh outputs.
    pub out: Option<&'a Path>,
    pub clock: Option<BuildClock>,
    pub live: Option<LiveReplay<'a>>,
}

/// [`replay_timed`] with [`ReplayOptions`].
pub fn replay_with(
    reader: &BagReader,
    input: &Path,
    params: &ParamSet,
    options: ReplayOptions<'_>,
    on_output: impl FnMut(&Emitted),
    progress: impl FnMut(u64, u64),
) -> Result<ReplayReport> {
    let ReplayOptions { out, clock, live } = options;
    let (tap, wait, pace) = match live {
        Some(LiveReplay { tap, wait, pace }) => (Some(tap), wait, Some(pace)),
        None => (None, std::time::Duration::ZERO, None),
    };
    let names = names_of(reader);
    let node = recorded_node(reader);
    let compare = CompareConfig::from_params(&params.typed())?;
    let measured = measured_topic_of(reader, compare.as_ref(), node.as_deref());
    check_inputs(reader, input, measured.as_deref())?;
    let mut session = Session::new(params)?;
    if let Some(clock) = clock {
        session.time_builds_with(clock);
    }
    // The recorded node's parameter changes apply as they did live.
    session.set_node_name(node.clone());
    let mut recorder = (out.is_some() || tap.is_some())
        .then(|| {
            let mut rec = SessionRecorder::open(out, tap, params, &names, node.as_deref())?;
            if let Some(c) = &compare {
                rec.add_comparison(&names.comparison)?;
                let topic = measured.as_deref().unwrap_or(&c.topic);
                rec.add_measured(topic, &c.type_name)?;
            }
            Ok::<_, SessionError>(rec)
        })
        .transpose()?;
    if let Some(rec) = recorder.as_ref().filter(|_| !wait.is_zero()) {
        rec.wait_for_tap_reader(wait);
    }
    // A replay that fails leaves no output bag behind (it would look
    // finished): the one it created is removed again.
    let mut no_pace = |_: u64| {};
    let sinks = Sinks {
        recorder: recorder.as_mut(),
        pace: pace.unwrap_or(&mut no_pace),
    };
    let outcome = run_inputs(
        reader,
        input,
        measured.as_deref(),
        &mut session,
        sinks,
        on_output,
        progress,
    )
    .and_then(|run| {
        Ok((
            run,
            recorder.take().map(SessionRecorder::close).transpose()?,
        ))
    });
    let (run, bag) = match outcome {
        Ok(done) => done,
        Err(e) => {
            drop(recorder);
            if let Some(dir) = out {
                let _ = std::fs::remove_dir_all(dir);
            }
            return Err(e);
        }
    };
    Ok(ReplayReport {
        inputs: run.inputs,
        blocks: run.blocks,
        harmonics: run.harmonics,
        comparisons: run.comparisons,
        measured_topic: measured,
        rejected: session.health().rejected,
        seconds: run.span.map_or(0.0, |(a, b)| (b - a) as f64 * 1e-9),
        builds: session.propagator_builds(),
        bag: bag.flatten(),
    })
}

/// Where [`run_inputs`] hands what it feeds: the recorder, and the pacing.
struct Sinks<'a, 'p> {
    recorder: Option<&'a mut SessionRecorder>,
    pace: &'p mut dyn FnMut(u64),
}

/// What [`run_inputs`] fed and got.
struct Run {
    inputs: BTreeMap<String, u64>,
    blocks: u64,
    harmonics: u64,
    comparisons: u64,
    span: Option<(u64, u64)>,
}

/// Every input message of `reader` (those of the `measured` topic too) through
/// `session` (and into `recorder`), in log-time order, then the blocks up to the
/// recording's last message.
fn run_inputs(
    reader: &BagReader,
    input: &Path,
    measured: Option<&str>,
    session: &mut Session,
    sinks: Sinks<'_, '_>,
    mut on_output: impl FnMut(&Emitted),
    mut progress: impl FnMut(u64, u64),
) -> Result<Run> {
    let Sinks { recorder, pace } = sinks;
    let total = reader.message_count();
    let mut inputs: BTreeMap<String, u64> = BTreeMap::new();
    let (mut blocks, mut harmonics, mut comparisons) = (0, 0, 0);
    let messages = reader.messages().enumerate().filter_map(|(done, msg)| {
        // (The bar redraws at most ten times a second.)
        if done % 64 == 0 {
            progress(done as u64, total);
        }
        let msg = match msg {
            Ok(m) => m,
            Err(e) => return Some(Err(e.into())),
        };
        pace(msg.log_time);
        if measured == Some(msg.topic.topic.as_str()) {
            *inputs.entry(msg.topic.topic.clone()).or_insert(0) += 1;
            // Read by the comparison's field reader when applied; recorded again
            // under the publish time it had.
            let stamp = Some(Time::from_nanos(log_time_ns(msg.publish_time)));
            return Some(Ok(Received {
                receive_ns: msg.log_time,
                input: Input::Measured(Measured {
                    payload: msg.data,
                    stamp,
                }),
            }));
        }
        let kind = InputKind::of_type(&msg.topic.type_name)?;
        *inputs.entry(msg.topic.topic.clone()).or_insert(0) += 1;
        Some(
            kind.decode(&msg.data)
                .map(|input| Received {
                    receive_ns: msg.log_time,
                    input,
                })
                .map_err(|e| {
                    RecordingError::new(
                        input,
                        None,
                        format!(
                            "topic {} at log time {} ns: {e}",
                            msg.topic.topic, msg.log_time
                        ),
                    )
                    .into()
                }),
        )
    });
    // Run out the blocks the recording covers: up to its last message of any
    // topic (a live node went on computing blocks after its last input).
    let until = reader.time_range().map_or(0, |(_, e)| e);
    let span = feed(session, messages, recorder, until, |e| {
        match e.output {
            super::Output::Vibration(_) => blocks += 1,
            super::Output::Harmonics(_) => harmonics += 1,
            super::Output::Comparison(_) => comparisons += 1,
        }
        on_output(e);
    })?;
    progress(total, total);
    Ok(Run {
        inputs,
        blocks,
        harmonics,
        comparisons,
        span,
    })
}
