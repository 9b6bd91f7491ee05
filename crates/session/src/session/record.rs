//! [`SessionRecorder`]: a session's inputs and outputs into a rosbag2 bag, with
//! the topic names, types, schemas and QoS of the live node, and the same messages
//! (the same CDR bytes, log times and schemas) to a [`RecordTap`], the live view.

use std::path::Path;
use std::time::Duration;

use super::recorded_params::parameter_copies;
use super::topics::{self, Topic, TopicNames, TopicQos};
use super::{Emitted, Input, Output, Received};
use crate::config::choice::Compression;
use crate::config::ParamSet;
use crate::error::{RecordingError, Result};
use crate::messages::{ros2msg_schema, to_cdr_payload, Clock, DiagnosticArray, RosMessage, Time};
use crate::recording::{BagSummary, BagWriter, Split, TopicId, TopicSpec, WriterOptions};

/// Where a session's recorded messages also go, as they are recorded (the live
/// view): every topic once, then every message with the bytes and log time the bag
/// gets. Called on the session's (real-time) thread: an implementation must never
/// block; it drops and counts instead.
pub trait RecordTap: Send {
    /// A new topic; topics are numbered from 0 in the order of these calls.
    fn topic(&mut self, spec: &TopicSpec);
    /// One message of topic `index`, logged at `log_ns` (ns since the Unix epoch):
    /// the CDR payload as recorded, its 4-byte encapsulation header included.
    fn message(&mut self, index: usize, log_ns: u64, payload: Vec<u8>);
    /// Counters so far (for `/diagnostics`).
    fn stats(&self) -> TapStats;
    /// Waits up to `timeout` for a reader of the topics (a viewer subscribed); true if
    /// one came. For runs that may wait before they start (`--wait`): call it after the
    /// topics, before the first message.
    fn wait_for_reader(&self, timeout: Duration) -> bool;
}

/// Counters of a [`RecordTap`].
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct TapStats {
    /// Messages handed on (to the live view's sender thread).
    pub forwarded: u64,
    /// Messages dropped because that hand-over queue was full.
    pub dropped: u64,
    /// Viewers connected now.
    pub clients: u64,
    /// Connections refused since the start (client limit reached, or a client that
    /// sent more than its byte budget).
    pub refused: u64,
}

/// One topic of the recording: its bag channel (with a bag) and its tap index.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Slot {
    bag: Option<TopicId>,
    tap: usize,
}

/// The bag of one session: every input as received (log time = receive time)
/// and every output (log time = when it was published, or its due time in
/// replay); publish time = the message's own header stamp. With a [`RecordTap`]
/// every message also goes there, bag or no bag.
pub struct SessionRecorder {
    writer: Option<BagWriter>,
    tap: Option<Box<dyn RecordTap>>,
    /// Topics so far (the next slot's tap index).
    topics: usize,
    /// The writer's opening messages (the parameter set), tapped before the first
    /// message as the writer writes them before a file's first message.
    opening: Vec<(Slot, Vec<u8>)>,
    shaft_state: Slot,
    joint_states: Slot,
    surface_profile: Slot,
    vibration: Slot,
    harmonics: Slot,
    diagnostics: Slot,
    parameter_events: Slot,
    comparison: Option<Slot>,
    measured: Option<Slot>,
    clock: Option<Slot>,
}

/// The writer options the `record.*` parameters describe, with the whole
/// parameter set (and the live node's name) as a metadata record and an
/// opening `/gearnoise/parameters` message ([`super::recorded_params`]).
pub fn writer_options(params: &ParamSet, node: Option<&str>) -> Result<WriterOptions> {
    let record = params.typed().record;
    let positive = |v: f64| Some(v).filter(|v| *v > 0.0);
    let (metadata_records, opening_messages) = parameter_copies(params, node)?;
    Ok(WriterOptions {
        compress: record.compression == Compression::Zstd,
        flush_interval: Duration::from_secs_f64(record.flush_interval_s),
        split: Split {
            max_bytes: positive(record.split_size_mb).map(|mb| (mb * 1e6) as u64),
            max_duration: positive(record.split_duration_s).map(Duration::from_secs_f64),
        },
        metadata_records,
        opening_messages,
        ..WriterOptions::default()
    })
}

/// The bag topic `topic` of type `type_name` (`pkg/msg/Type`) with its schema.
fn spec_of(type_name: &str, topic: &str, qos: TopicQos) -> Result<TopicSpec> {
    let schema_text = ros2msg_schema(type_name)
        .map_err(|e| RecordingError::new(topic, None, format!("schema of {type_name}: {e}")))?;
    Ok(TopicSpec {
        topic: topic.to_string(),
        type_name: type_name.to_string(),
        schema_text,
        qos_profiles: qos.rosbag2_yaml(),
    })
}

/// The channel of the table's `topic` on `name` (its default name or a remap).
fn spec<T: RosMessage>(name: &str, topic: &Topic<T>) -> Result<TopicSpec> {
    spec_of(&topic.type_name(), name, topic.qos)
}

fn stamp_ns(t: Time) -> u64 {
    t.as_nanos().max(0) as u64
}

/// A topic of the recorder's bag (if any) and tap (if any).
fn add_slot(
    writer: &mut Option<BagWriter>,
    tap: &mut Option<Box<dyn RecordTap>>,
    topics: &mut usize,
    spec: &TopicSpec,
) -> Result<Slot> {
    let bag = writer.as_mut().map(|w| w.add_topic(spec)).transpose()?;
    if let Some(t) = tap.as_mut() {
        t.topic(spec);
    }
    *topics += 1;
    Ok(Slot {
        bag,
        tap: *topics - 1,
    })
}

impl SessionRecorder {
    /// Start a bag in `dir` (which must not exist yet) with the `record.*`
    /// options, for the live node `node` (fully qualified) if any.
    pub fn create(
        dir: &Path,
        params: &ParamSet,
        names: &TopicNames,
        node: Option<&str>,
    ) -> Result<Self> {
        Self::open(Some(dir), None, params, names, node)
    }

    /// [`Self::create`] with a bag in `dir` if given, and with every message also
    /// handed to `tap` if given (a tap without a bag: the live view of a session
    /// that records nothing).
    pub fn open(
        dir: Option<&Path>,
        mut tap: Option<Box<dyn RecordTap>>,
        params: &ParamSet,
        names: &TopicNames,
        node: Option<&str>,
    ) -> Result<Self> {
        let options = writer_options(params, node)?;
        let opening_specs = options.opening_messages.clone();
        let mut writer = dir.map(|dir| BagWriter::create(dir, options)).transpose()?;
        let mut topics = 0;
        // The writer added its opening messages' topics first: so does the tap.
        let mut opening = Vec::new();
        for (spec, payload) in opening_specs {
            if let Some(t) = tap.as_mut() {
                t.topic(&spec);
            }
            topics += 1;
            let bag = writer.as_mut().map(|w| w.add_topic(&spec)).transpose()?;
            opening.push((
                Slot {
                    bag,
                    tap: topics - 1,
                },
                payload,
            ));
        }
        let mut add =
            |s: Result<TopicSpec>| s.and_then(|s| add_slot(&mut writer, &mut tap, &mut topics, &s));
        let shaft_state = add(spec(&names.shaft_state, &topics::SHAFT_STATE))?;
        let joint_states = add(spec(&names.joint_states, &topics::JOINT_STATES))?;
        let surface_profile = add(spec(&names.surface_profile, &topics::SURFACE_PROFILE))?;
        let vibration = add(spec(&names.vibration, &topics::VIBRATION))?;
        let harmonics = add(spec(&names.harmonics, &topics::HARMONICS))?;
        let diagnostics = add(spec(&names.diagnostics, &topics::DIAGNOSTICS))?;
        let parameter_events = add(spec(&names.parameter_events, &topics::PARAMETER_EVENTS))?;
        Ok(SessionRecorder {
            writer,
            tap,
            topics,
            opening,
            shaft_state,
            joint_states,
            surface_profile,
            vibration,
            harmonics,
            diagnostics,
            parameter_events,
            comparison: None,
            measured: None,
            clock: None,
        })
    }

    fn add(&mut self, spec: &TopicSpec) -> Result<Slot> {
        add_slot(&mut self.writer, &mut self.tap, &mut self.topics, spec)
    }

    /// Adds the HarmonicComparison output on `topic` (the node's live comparison).
    pub fn add_comparison(&mut self, topic: &str) -> Result<()> {
        self.comparison = Some(self.add(&spec(topic, &topics::COMPARISON)?)?);
        Ok(())
    }

    /// Adds the live comparison's measured stream: `topic` of `type_name`
    /// (`pkg/msg/Type`), with the QoS of the node's reader.
    pub fn add_measured(&mut self, topic: &str, type_name: &str) -> Result<()> {
        self.measured = Some(self.add(&spec_of(type_name, topic, topics::MEASURED_QOS)?)?);
        Ok(())
    }

    /// Adds `/clock` (`topic`), the node's time source under `use_sim_time`.
    pub fn add_clock(&mut self, topic: &str) -> Result<()> {
        self.clock = Some(self.add(&spec(topic, &topics::CLOCK)?)?);
        Ok(())
    }

    /// [`RecordTap::wait_for_reader`] of the tap (None without a tap).
    pub fn wait_for_tap_reader(&self, timeout: Duration) -> Option<bool> {
        self.tap.as_ref().map(|t| t.wait_for_reader(timeout))
    }

    /// The tap's counters (None without a tap).
    pub fn tap_stats(&self) -> Option<TapStats> {
        self.tap.as_ref().map(|t| t.stats())
    }

    /// Record a `/clock` message received when the node clock read `log_ns`
    /// (after [`Self::add_clock`]); publish time = the time it carries.
    pub fn clock(&mut self, m: &Clock, log_ns: u64) -> Result<()> {
        match self.clock {
            Some(id) => self.put(id, log_ns, m.clock, m),
            None => Ok(()),
        }
    }

    fn put<T: serde::Serialize>(
        &mut self,
        topic: Slot,
        log_ns: u64,
        stamp: Time,
        msg: &T,
    ) -> Result<()> {
        let payload = to_cdr_payload(msg).map_err(|e| {
            let dir = self
                .writer
                .as_ref()
                .map_or(Path::new("live view"), |w| w.dir());
            RecordingError::new(dir, None, e.to_string())
        })?;
        self.write(topic, log_ns, stamp_ns(stamp), payload)
    }

    /// Writes one payload to the bag, then hands it to the tap (after the opening
    /// messages, before the first message: as the bag has them).
    fn write(&mut self, topic: Slot, log_ns: u64, publish_ns: u64, payload: Vec<u8>) -> Result<()> {
        if let (Some(w), Some(id)) = (self.writer.as_mut(), topic.bag) {
            w.write(id, log_ns, publish_ns, &payload)?;
        }
        if let Some(t) = self.tap.as_mut() {
            for (slot, opening) in std::mem::take(&mut self.opening) {
                t.message(slot.tap, log_ns, opening);
            }
            t.message(topic.tap, log_ns, payload);
        }
        Ok(())
    }

    /// Record a received input (log time = receive time). A measured message goes
    /// on the topic of [`Self::add_measured`] as received (publish time = its
    /// `header.stamp`, or the receive time without a header); without one, nowhere.
    pub fn input(&mut self, r: &Received) -> Result<()> {
        let stamp = r.input.stamp();
        match &r.input {
            Input::Shaft(m) => self.put(self.shaft_state, r.receive_ns, stamp, m),
            Input::Joint(m) => self.put(self.joint_states, r.receive_ns, stamp, m),
            Input::Profile(m) => self.put(self.surface_profile, r.receive_ns, stamp, m),
            Input::Parameters(m) => self.put(self.parameter_events, r.receive_ns, stamp, m),
            Input::Measured(m) => match self.measured {
                Some(id) => {
                    let publish = m.stamp.map_or(r.receive_ns, stamp_ns);
                    self.write(id, r.receive_ns, publish, m.payload.clone())
                }
                None => Ok(()),
            },
        }
    }

    /// Record an output published at `log_ns` (a comparison after
    /// [`Self::add_comparison`]; without it, nowhere).
    pub fn output(&mut self, e: &Emitted, log_ns: u64) -> Result<()> {
        match &e.output {
            Output::Vibration(m) => self.put(self.vibration, log_ns, m.header.stamp, m),
            Output::Harmonics(m) => self.put(self.harmonics, log_ns, m.header.stamp, m),
            Output::Comparison(m) => match self.comparison {
                Some(id) => self.put(id, log_ns, m.header.stamp, m),
                None => Ok(()),
            },
        }
    }

    /// Record a diagnostics report published at `log_ns`.
    pub fn diagnostics(&mut self, d: &DiagnosticArray, log_ns: u64) -> Result<()> {
        self.put(self.diagnostics, log_ns, d.header.stamp, d)
    }

    /// Close the open chunk if it is older than the flush interval at `now_ns`
    /// (call it periodically, so that a quiet recording is flushed too).
    pub fn flush_due(&mut self, now_ns: u64) -> std::result::Result<(), RecordingError> {
        match self.writer.as_mut() {
            Some(w) => w.flush_due(now_ns),
            None => Ok(()),
        }
    }

    /// The bag directory (None: a tap without a bag).
    pub fn dir(&self) -> Option<&Path> {
        self.writer.as_ref().map(|w| w.dir())
    }

    /// Finish the files and write `metadata.yaml` (None without a bag); the tap
    /// is dropped, which ends its stream.
    pub fn close(self) -> std::result::Result<Option<BagSummary>, RecordingError> {
        self.writer.map(BagWriter::finish).transpose()
    }

    /// [`Self::close`] of a recorder made with a bag.
    pub fn finish(self) -> std::result::Result<BagSummary, RecordingError> {
        let Some(writer) = self.writer else {
            return Err(RecordingError::new("live view", None, "no bag to finish"));
        };
        writer.finish()
    }
}
