//! The parameter set a session ran with, kept in its bag, so that a replay runs
//! the recorded model without being told its configuration again.
//!
//! Format, version 1: one MCAP metadata record named [`PARAMETERS_RECORD`] at
//! the start of every file of the bag, with the key `format_version` = `1`,
//! the key `node` = the recording node's fully qualified name (live runs
//! only: the node whose `/parameter_events` replay applies), and one key per
//! registered parameter, whose value is written in the YAML flow syntax that
//! `--set` takes (so `name=value` applies it).

use std::collections::BTreeMap;
use std::path::Path;

use crate::config::ParamSet;
use crate::error::{Error, Result};
use crate::recording::{BagReader, ReadOptions};

/// Name of the MCAP metadata record holding the parameters.
pub const PARAMETERS_RECORD: &str = "gearnoise/parameters";
/// The version of the record's format this build writes and reads.
pub const PARAMETERS_FORMAT_VERSION: &str = "1";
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

/// Where a bag's recorded parameters were found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RecordSource {
    /// The MCAP metadata record (preferred).
    Mcap,
    /// `custom_data` of `metadata.yaml` (the MCAP record is missing, e.g.
    /// after `rosbags-convert`).
    CustomData,
}

impl RecordSource {
    /// How the CLI names it.
    pub fn describe(self) -> &'static str {
        match self {
            RecordSource::Mcap => "its MCAP metadata record",
            RecordSource::CustomData => {
                "custom_data of its metadata.yaml (no MCAP metadata record: a converted bag?)"
            }
        }
    }
}

/// The recorded parameter record of `reader`'s bag: the MCAP metadata record
/// if there is one, else the copy in `metadata.yaml`'s `custom_data`.
pub fn recorded_record(reader: &BagReader) -> Option<(BTreeMap<String, String>, RecordSource)> {
    if let Some(r) = reader.metadata_record(PARAMETERS_RECORD) {
        return Some((r.clone(), RecordSource::Mcap));
    }
    let r = reader.metadata()?.custom_record(PARAMETERS_RECORD)?;
    Some((r, RecordSource::CustomData))
}

/// The fully qualified name of the node that recorded `reader`'s bag live.
pub fn recorded_node(reader: &BagReader) -> Option<String> {
    recorded_record(reader)?.0.get(NODE_KEY).cloned()
}

/// Apply the parameters recorded in `reader`'s bag (opened from `input`) over
/// `params`; false when the bag holds none (recorded elsewhere, or before the
/// record existed). A record of another format version, an unknown parameter
/// or a value out of range is an error naming the bag and the parameter.
pub fn apply_recorded(params: &mut ParamSet, reader: &BagReader, input: &Path) -> Result<bool> {
    let Some((record, _)) = recorded_record(reader) else {
        return Ok(false);
    };
    let fail = |reason: String| {
        Error::recording(
            input,
            None,
            format!(
                "recorded parameters ({PARAMETERS_RECORD}): {reason}; \
                 --no-recorded-parameters starts from the preset instead"
            ),
        )
    };
    match record.get(VERSION_KEY).map(String::as_str) {
        Some(PARAMETERS_FORMAT_VERSION) => {}
        other => {
            return Err(fail(format!(
                "{VERSION_KEY} {other:?}, accepted: {PARAMETERS_FORMAT_VERSION:?}"
            )))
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
    let Some(record) = reader
        .metadata_record(PARAMETERS_RECORD)
        .filter(|_| !allowed)
    else {
        return Ok(());
    };
    for (name, value) in record {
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
        return Err(Error::recording(
            input,
            None,
            format!(
                "recorded parameter `{name}` names a file ({}): files a bag names are read only \
                 with --allow-recorded-files (or give `{name}` with --set or --config)",
                crate::files::snippet(value)
            ),
        ));
    }
    Ok(())
}

/// [`apply_recorded`] on the bag directory or `.mcap` file at `input`.
pub fn apply_recorded_from(params: &mut ParamSet, input: &Path) -> Result<bool> {
    let reader = BagReader::open_with(input, ReadOptions { tolerant: false })?;
    apply_recorded(params, &reader, input)
}
