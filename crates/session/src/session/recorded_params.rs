//! The parameter set a session ran with, kept in its bag, so that a replay runs
//! the recorded model without being told its configuration again.
//!
//! Format, version 1: a map with the key `format_version` = `1`, the key
//! `node` = the recording node's fully qualified name (live runs only: the
//! node whose `/parameter_events` replay applies), and one key per registered
//! parameter, whose value is written in the YAML flow syntax that `--set`
//! takes (so `name=value` applies it). Every bag keeps it three times, for
//! tools that drop one or the other (docs/recording.md):
//! 1. one MCAP metadata record named [`PARAMETERS_RECORD`] at the start of
//!    every file (preferred);
//! 2. `custom_data` of `metadata.yaml`, as `gearnoise/parameters/<key>`;
//! 3. one `std_msgs/msg/String` message on [`PARAMETERS_TOPIC`]
//!    (transient local) at the start of every file, before its first message
//!    and at its log time, holding the map as YAML text (every value a
//!    string): what `rosbags-convert`, which drops the other two, keeps.

use std::collections::BTreeMap;
use std::path::Path;

use crate::config::ParamSet;
use crate::error::{RecordingError, Result};
use crate::messages::{from_cdr_payload, ros2msg_schema, to_cdr_payload, StringMsg};
use crate::recording::{BagReader, ReadOptions, TopicSpec};

/// Name of the MCAP metadata record holding the parameters.
pub const PARAMETERS_RECORD: &str = "gearnoise/parameters";
/// The version of the record's format this build writes and reads.
pub const PARAMETERS_FORMAT_VERSION: &str = "1";
/// Topic of the `std_msgs/msg/String` copy of the parameters
/// ([`super::topics::PARAMETERS`]).
pub const PARAMETERS_TOPIC: &str = super::topics::PARAMETERS.default_name;
/// Longest YAML text accepted on [`PARAMETERS_TOPIC`], bytes (as
/// `metadata.yaml`).
pub const MAX_PARAMETERS_TEXT_BYTES: usize = 1 << 20;
const VERSION_KEY: &str = "format_version";
const NODE_KEY: &str = "node";

/// The metadata record of `params` (name, key → value), made by the node
/// `node` (fully qualified) if a live one.
pub fn parameters_record(
    params: &ParamSet,
    node: Option<&str>,
) -> (String, BTreeMap<String, String>) {
    let mut record: BTreeMap<String, String> = params
        .iter()
        .map(|(name, value)| (name.to_string(), value.to_yaml_flow()))
        .collect();
    record.insert(VERSION_KEY.into(), PARAMETERS_FORMAT_VERSION.into());
    if let Some(node) = node {
        record.insert(NODE_KEY.into(), node.into());
    }
    (PARAMETERS_RECORD.to_string(), record)
}

/// The [`PARAMETERS_TOPIC`] message holding `record` (a [`parameters_record`]
/// map): its topic and CDR payload.
pub fn parameters_message(record: &BTreeMap<String, String>) -> Result<(TopicSpec, Vec<u8>)> {
    let fail = |e: String| RecordingError::new(PARAMETERS_TOPIC, None, e);
    let data = serde_norway::to_string(record).map_err(|e| fail(e.to_string()))?;
    let type_name = super::topics::PARAMETERS.type_name();
    let spec = TopicSpec {
        topic: PARAMETERS_TOPIC.into(),
        schema_text: ros2msg_schema(&type_name).map_err(|e| fail(e.to_string()))?,
        type_name,
        qos_profiles: super::topics::PARAMETERS.qos.rosbag2_yaml(),
    };
    let payload = to_cdr_payload(&StringMsg { data }).map_err(|e| fail(e.to_string()))?;
    Ok((spec, payload))
}

/// Every copy a bag keeps of `params` (and the live node `node`): the
/// metadata records and the opening messages of [`crate::recording::WriterOptions`].
pub fn parameter_copies(params: &ParamSet, node: Option<&str>) -> Result<RecordedCopies> {
    let (name, record) = parameters_record(params, node);
    let message = parameters_message(&record)?;
    Ok((vec![(name, record)], vec![message]))
}

/// Metadata records and opening messages ([`parameter_copies`]).
pub type RecordedCopies = (
    Vec<(String, BTreeMap<String, String>)>,
    Vec<(TopicSpec, Vec<u8>)>,
);

/// Where a bag's recorded parameters were found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RecordSource {
    /// The MCAP metadata record (preferred).
    Mcap,
    /// `custom_data` of `metadata.yaml` (the MCAP record is missing, e.g.
    /// after a tool that drops metadata records).
    CustomData,
    /// The [`PARAMETERS_TOPIC`] message (both others are missing, e.g. after
    /// `rosbags-convert`).
    Topic,
}

impl RecordSource {
    /// How the CLI names it.
    pub fn describe(self) -> &'static str {
        match self {
            RecordSource::Mcap => "its MCAP metadata record",
            RecordSource::CustomData => {
                "custom_data of its metadata.yaml (no MCAP metadata record: a converted bag?)"
            }
            RecordSource::Topic => {
                "its /gearnoise/parameters topic (no MCAP metadata record, no custom_data: a converted bag?)"
            }
        }
    }
}

/// The recorded parameter record of `reader`'s bag: the MCAP metadata record
/// if there is one, else the copy in `metadata.yaml`'s `custom_data`, else
/// the first [`PARAMETERS_TOPIC`] message. A topic message that is not a
/// map of strings in YAML (or is longer than [`MAX_PARAMETERS_TEXT_BYTES`])
/// is an error naming the topic.
pub fn recorded_record(
    reader: &BagReader,
) -> Result<Option<(BTreeMap<String, String>, RecordSource)>> {
    if let Some(r) = reader.metadata_record(PARAMETERS_RECORD) {
        return Ok(Some((r.clone(), RecordSource::Mcap)));
    }
    if let Some(r) = reader
        .metadata()
        .and_then(|m| m.custom_record(PARAMETERS_RECORD))
    {
        return Ok(Some((r, RecordSource::CustomData)));
    }
    Ok(topic_record(reader)?.map(|r| (r, RecordSource::Topic)))
}

/// The record on [`PARAMETERS_TOPIC`] (a `std_msgs/msg/String`), if the bag has one.
fn topic_record(reader: &BagReader) -> Result<Option<BTreeMap<String, String>>> {
    let type_name = super::topics::PARAMETERS.type_name();
    let is_topic =
        |t: &crate::recording::TopicInfo| t.topic == PARAMETERS_TOPIC && t.type_name == type_name;
    if !reader
        .topics()
        .iter()
        .any(|t| is_topic(t) && t.message_count > 0)
    {
        return Ok(None);
    }
    let bag = reader.files().first().map(|p| p.to_path_buf());
    let fail = |reason: String| {
        RecordingError::new(
            bag.as_deref().unwrap_or(Path::new(PARAMETERS_TOPIC)),
            None,
            format!(
                "recorded parameters on {PARAMETERS_TOPIC}: {reason}; accepted a YAML map of \
                 strings of at most {MAX_PARAMETERS_TEXT_BYTES} bytes"
            ),
        )
    };
    for m in reader.messages() {
        let m = m?;
        if !is_topic(&m.topic) {
            continue;
        }
        if m.data.len() > MAX_PARAMETERS_TEXT_BYTES + 16 {
            return Err(fail(format!("a message of {} bytes", m.data.len())).into());
        }
        let text: StringMsg = from_cdr_payload(&m.data).map_err(|e| fail(e.to_string()))?;
        return Ok(record_of_text(&text.data).map(Some).map_err(fail)?);
    }
    Ok(None)
}

/// The record in the YAML `text` of a [`PARAMETERS_TOPIC`] message: a map
/// whose values are strings (numbers and booleans are taken as written).
pub fn record_of_text(text: &str) -> std::result::Result<BTreeMap<String, String>, String> {
    use serde_norway::Value;
    if text.len() > MAX_PARAMETERS_TEXT_BYTES {
        return Err(format!("{} bytes of text", text.len()));
    }
    crate::files::check_yaml_depth(text)?;
    let map: BTreeMap<String, Value> = serde_norway::from_str(text).map_err(|e| e.to_string())?;
    map.into_iter()
        .map(|(k, v)| match v {
            Value::String(s) => Ok((k, s)),
            Value::Number(n) => Ok((k, n.to_string())),
            Value::Bool(b) => Ok((k, b.to_string())),
            _ => Err(format!(
                "the value of `{}` is not a string",
                crate::snippet::snippet(&k, crate::snippet::MAX_NAME_BYTES)
            )),
        })
        .collect()
}

/// The fully qualified name of the node that recorded `reader`'s bag live.
pub fn recorded_node(reader: &BagReader) -> Option<String> {
    recorded_record(reader).ok()??.0.get(NODE_KEY).cloned()
}

/// Apply the parameters recorded in `reader`'s bag (opened from `input`) over
/// `params`; false when the bag holds none (recorded elsewhere, or before the
/// record existed). A record of another format version, an unknown parameter
/// or a value out of range is an error naming the bag and the parameter.
pub fn apply_recorded(params: &mut ParamSet, reader: &BagReader, input: &Path) -> Result<bool> {
    let Some((record, source)) = recorded_record(reader)? else {
        return Ok(false);
    };
    let fail = |reason: String| {
        RecordingError::new(
            input,
            None,
            format!(
                "recorded parameters ({PARAMETERS_RECORD}, from {}): {reason}; \
                 --no-recorded-parameters starts from the preset instead",
                source.describe()
            ),
        )
    };
    match record.get(VERSION_KEY).map(String::as_str) {
        Some(PARAMETERS_FORMAT_VERSION) => {}
        other => {
            return Err(fail(format!(
                "{VERSION_KEY} {other:?}, accepted: {PARAMETERS_FORMAT_VERSION:?}"
            ))
            .into())
        }
    }
    for (name, value) in record
        .iter()
        .filter(|(k, _)| *k != VERSION_KEY && *k != NODE_KEY)
    {
        params
            .apply_set(&format!("{name}={value}"))
            .map_err(|e| fail(e.to_string()))?;
    }
    Ok(true)
}

/// Refuse a run on files the bag names: every input-file parameter recorded
/// in `reader`'s bag (opened from `input`) with a non-empty value that
/// `params` still holds is an error (a bag from elsewhere may name
/// `/dev/zero` or `/etc/passwd`), unless the user overrode it (`--set`,
/// `--config`) or allowed it (`--allow-recorded-files`, `allowed`).
pub fn check_recorded_files(
    params: &ParamSet,
    reader: &BagReader,
    input: &Path,
    allowed: bool,
) -> Result<()> {
    if allowed {
        return Ok(());
    }
    let Some((record, _)) = recorded_record(reader)? else {
        return Ok(());
    };
    for (name, value) in &record {
        // Input files (`*_file`), not where a run wrote (`record.dir`).
        let is_path = name.ends_with("_file")
            && crate::config::registry::find(name)
                .is_some_and(|s| matches!(s.kind, crate::config::Kind::Path));
        if !is_path || params.get(name).to_yaml_flow() != *value {
            continue;
        }
        if let crate::config::Value::Word(path) = params.get(name) {
            if path.is_empty() {
                continue;
            }
        }
        return Err(RecordingError::new(
            input,
            None,
            format!(
                "recorded parameter `{name}` names a file ({}): files a bag names are read only \
                 with --allow-recorded-files (or give `{name}` with --set or --config)",
                crate::files::snippet(value)
            ),
        )
        .into());
    }
    Ok(())
}

/// [`apply_recorded`] on the bag directory or `.mcap` file at `input`.
pub fn apply_recorded_from(params: &mut ParamSet, input: &Path) -> Result<bool> {
    let reader = BagReader::open_with(input, ReadOptions { tolerant: false })?;
    apply_recorded(params, &reader, input)
}
