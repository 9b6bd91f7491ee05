//! [`SessionRecorder`]: a session's inputs and outputs into a rosbag2 bag, with
//! the topic names, types, schemas and QoS of the live node.

use std::path::Path;
use std::time::Duration;

use super::recorded_params::parameter_copies;
use super::topics::{self, Topic, TopicNames, TopicQos};
use super::{Emitted, Input, Output, Received};
use crate::config::choice::Compression;
use crate::config::ParamSet;
use crate::error::{Error, Result};
use crate::messages::{ros2msg_schema, to_cdr_payload, Clock, DiagnosticArray, RosMessage, Time};
use crate::recording::{BagSummary, BagWriter, Split, TopicId, TopicSpec, WriterOptions};

/// The bag of one session: every input as received (log time = receive time)
/// and every output (log time = when it was published, or its due time in
/// replay); publish time = the message's own header stamp.
pub struct SessionRecorder {
    writer: BagWriter,
    shaft_state: TopicId,
    joint_states: TopicId,
    surface_profile: TopicId,
    vibration: TopicId,
    harmonics: TopicId,
    diagnostics: TopicId,
    parameter_events: TopicId,
    comparison: Option<TopicId>,
    measured: Option<TopicId>,
    clock: Option<TopicId>,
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
        .map_err(|e| Error::recording(topic, None, format!("schema of {type_name}: {e}")))?;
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

impl SessionRecorder {
    /// Start a bag in `dir` (which must not exist yet) with the `record.*`
    /// options, for the live node `node` (fully qualified) if any.
    pub fn create(
        dir: &Path,
        params: &ParamSet,
        names: &TopicNames,
        node: Option<&str>,
    ) -> Result<Self> {
        let mut writer = BagWriter::create(dir, writer_options(params, node)?)?;
        let mut add = |s: Result<TopicSpec>| s.and_then(|s| writer.add_topic(&s));
        let shaft_state = add(spec(&names.shaft_state, &topics::SHAFT_STATE))?;
        let joint_states = add(spec(&names.joint_states, &topics::JOINT_STATES))?;
        let surface_profile = add(spec(&names.surface_profile, &topics::SURFACE_PROFILE))?;
        let vibration = add(spec(&names.vibration, &topics::VIBRATION))?;
        let harmonics = add(spec(&names.harmonics, &topics::HARMONICS))?;
        let diagnostics = add(spec(&names.diagnostics, &topics::DIAGNOSTICS))?;
        let parameter_events = add(spec(&names.parameter_events, &topics::PARAMETER_EVENTS))?;
        Ok(SessionRecorder {
            writer,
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

    /// Adds the HarmonicComparison output on `topic` (the node's live comparison).
    pub fn add_comparison(&mut self, topic: &str) -> Result<()> {
        let id = self.writer.add_topic(&spec(topic, &topics::COMPARISON)?)?;
        self.comparison = Some(id);
        Ok(())
    }

    /// Adds the live comparison's measured stream: `topic` of `type_name`
    /// (`pkg/msg/Type`), with the QoS of the node's reader.
    pub fn add_measured(&mut self, topic: &str, type_name: &str) -> Result<()> {
        let id = self
            .writer
            .add_topic(&spec_of(type_name, topic, topics::MEASURED_QOS)?)?;
        self.measured = Some(id);
        Ok(())
    }

    /// Adds `/clock` (`topic`), the node's time source under `use_sim_time`.
    pub fn add_clock(&mut self, topic: &str) -> Result<()> {
        self.clock = Some(self.writer.add_topic(&spec(topic, &topics::CLOCK)?)?);
        Ok(())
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
        topic: TopicId,
        log_ns: u64,
        stamp: Time,
        msg: &T,
    ) -> Result<()> {
        let payload = to_cdr_payload(msg)
            .map_err(|e| Error::recording(self.writer.dir(), None, e.to_string()))?;
        self.writer.write(topic, log_ns, stamp_ns(stamp), &payload)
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
                    self.writer.write(id, r.receive_ns, publish, &m.payload)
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
    pub fn flush_due(&mut self, now_ns: u64) -> Result<()> {
        self.writer.flush_due(now_ns)
    }

    /// The bag directory.
    pub fn dir(&self) -> &Path {
        self.writer.dir()
    }

    /// Finish the files and write `metadata.yaml`.
    pub fn finish(self) -> Result<BagSummary> {
        self.writer.finish()
    }
}
