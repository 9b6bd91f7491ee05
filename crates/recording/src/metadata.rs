//! rosbag2 `metadata.yaml` (format version 8), as read by `ros2 bag info` and `rosbags`.
//!
//! The layout is that of rosbag2's `BagMetadata`: a top-level `rosbag2_bagfile_information`
//! map with `version`, `storage_identifier: mcap`, `duration.nanoseconds` (last minus first log
//! time), `starting_time.nanoseconds_since_epoch`, `message_count`, `topics_with_message_count`
//! (each a `topic_metadata` {name, type, serialization_format, offered_qos_profiles,
//! type_description_hash} plus `message_count`), `compression_format`, `compression_mode`,
//! `relative_file_paths`, `files` (path, starting_time, duration, message_count),
//! `custom_data` and `ros_distro`. `offered_qos_profiles` is a YAML string that must equal the
//! channel metadata of the MCAP files byte for byte: rosbags matches on it.

use std::collections::BTreeMap;
use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::error::{RecordingError, Result};

/// rosbag2 metadata format version written (rosbags accepts up to 9; 8 added `ros_distro`).
pub const FORMAT_VERSION: u32 = 8;

/// The whole `metadata.yaml` document.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MetadataFile {
    /// The single top-level key rosbag2 uses.
    pub rosbag2_bagfile_information: BagMetadata,
}

/// `rosbag2_bagfile_information`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BagMetadata {
    /// Format version ([`FORMAT_VERSION`] when written here).
    pub version: u32,
    /// Storage plugin: `mcap`.
    pub storage_identifier: String,
    /// Last minus first log time.
    pub duration: Nanoseconds,
    /// First log time.
    pub starting_time: NanosecondsSinceEpoch,
    /// Messages in all files.
    pub message_count: u64,
    /// One entry per topic.
    pub topics_with_message_count: Vec<TopicWithCount>,
    /// Empty: compression is per chunk inside MCAP, not rosbag2 file/message compression.
    #[serde(default)]
    pub compression_format: String,
    /// Empty, as `compression_format`.
    #[serde(default)]
    pub compression_mode: String,
    /// File names relative to the bag directory, in order.
    pub relative_file_paths: Vec<String>,
    /// Per-file information (format version ≥ 5).
    #[serde(default)]
    pub files: Vec<FileInfo>,
    /// Free-form data (format version ≥ 6); empty here (rosbags writes `null`).
    #[serde(default, deserialize_with = "null_as_default")]
    pub custom_data: BTreeMap<String, String>,
    /// ROS distribution (format version ≥ 8).
    #[serde(default)]
    pub ros_distro: String,
}

/// `{nanoseconds: N}`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Nanoseconds {
    /// Duration in ns.
    pub nanoseconds: u64,
}

/// `{nanoseconds_since_epoch: N}`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct NanosecondsSinceEpoch {
    /// Time in ns since the epoch of the log clock.
    pub nanoseconds_since_epoch: u64,
}

/// One entry of `topics_with_message_count`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TopicWithCount {
    /// The topic.
    pub topic_metadata: TopicMetadata,
    /// Messages on this topic in all files.
    pub message_count: u64,
}

/// `topic_metadata`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TopicMetadata {
    /// Topic name, e.g. `/gear/shaft_state`.
    pub name: String,
    /// ROS type name, e.g. `gearnoise_msgs/msg/ShaftState`.
    #[serde(rename = "type")]
    pub type_name: String,
    /// `cdr`.
    pub serialization_format: String,
    /// Offered QoS profiles as YAML text, identical to the MCAP channel metadata
    /// (read also from a YAML sequence, as rosbags writes for format version 9:
    /// an empty one is the empty string, others their YAML text).
    #[serde(default, deserialize_with = "yaml_text")]
    pub offered_qos_profiles: String,
    /// RIHS01 type hash (format version ≥ 7); empty when unknown.
    #[serde(default)]
    pub type_description_hash: String,
}

/// One entry of `files`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FileInfo {
    /// File name relative to the bag directory.
    pub path: String,
    /// First log time in this file.
    pub starting_time: NanosecondsSinceEpoch,
    /// Last minus first log time in this file.
    pub duration: Nanoseconds,
    /// Messages in this file.
    pub message_count: u64,
}

/// Log-time bounds and count of a set of messages, folded one message at a time.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Span {
    /// `(first, last)` log time, `None` before the first message.
    pub bounds: Option<(u64, u64)>,
    /// Messages folded in.
    pub count: u64,
}

impl Span {
    /// Adds `n` messages spanning `[start, end]`.
    pub fn add(&mut self, start: u64, end: u64, n: u64) {
        self.bounds = Some(match self.bounds {
            None => (start, end),
            Some((a, b)) => (a.min(start), b.max(end)),
        });
        self.count += n;
    }

    /// First log time (0 without messages).
    pub fn start(&self) -> u64 {
        self.bounds.map_or(0, |b| b.0)
    }

    /// Last minus first log time (0 without messages).
    pub fn duration(&self) -> u64 {
        self.bounds.map_or(0, |(a, b)| b - a)
    }
}

impl BagMetadata {
    /// Metadata for `files` (name and span each) and `topics` (metadata and count each).
    pub fn new(files: &[(String, Span)], topics: Vec<TopicWithCount>) -> Self {
        let mut total = Span::default();
        for (_, s) in files {
            if let Some((a, b)) = s.bounds {
                total.add(a, b, s.count);
            }
        }
        BagMetadata {
            version: FORMAT_VERSION,
            storage_identifier: "mcap".into(),
            duration: Nanoseconds {
                nanoseconds: total.duration(),
            },
            starting_time: NanosecondsSinceEpoch {
                nanoseconds_since_epoch: total.start(),
            },
            message_count: topics.iter().map(|t| t.message_count).sum(),
            topics_with_message_count: topics,
            compression_format: String::new(),
            compression_mode: String::new(),
            relative_file_paths: files.iter().map(|(n, _)| n.clone()).collect(),
            files: files
                .iter()
                .map(|(n, s)| FileInfo {
                    path: n.clone(),
                    starting_time: NanosecondsSinceEpoch {
                        nanoseconds_since_epoch: s.start(),
                    },
                    duration: Nanoseconds {
                        nanoseconds: s.duration(),
                    },
                    message_count: s.count,
                })
                .collect(),
            custom_data: BTreeMap::new(),
            ros_distro: super::ROS_DISTRO.into(),
        }
    }

    /// The `metadata.yaml` text.
    pub fn to_yaml(&self) -> String {
        let doc = MetadataFile {
            rosbag2_bagfile_information: self.clone(),
        };
        // Plain data (strings, integers, maps): serialization cannot fail.
        serde_norway::to_string(&doc).unwrap_or_default()
    }

    /// The YAML of this map alone (without the `rosbag2_bagfile_information` key), as the
    /// `serialized_metadata` of the rosbag2 MCAP metadata record holds it.
    pub fn to_inner_yaml(&self) -> String {
        // Plain data, as in `to_yaml`.
        serde_norway::to_string(self).unwrap_or_default()
    }

    /// Parses `metadata.yaml` text; `path` names the file in errors.
    pub fn from_yaml(text: &str, path: &Path) -> Result<Self> {
        crate::files::check_yaml_depth(text).map_err(|e| {
            RecordingError::new(path, None, format!("not a rosbag2 metadata file: {e}"))
        })?;
        let doc: MetadataFile = serde_norway::from_str(text).map_err(|e| {
            RecordingError::new(path, None, format!("not a rosbag2 metadata file: {e}"))
        })?;
        let info = doc.rosbag2_bagfile_information;
        if !(1..=9).contains(&info.version) {
            return Err(RecordingError::new(
                path,
                None,
                format!("version {}: accepted 1 to 9 (rosbag2)", info.version),
            ));
        }
        if info.storage_identifier != "mcap" {
            return Err(RecordingError::new(
                path,
                None,
                format!(
                    "storage_identifier `{}`: accepted `mcap` (gearnoise reads MCAP bags only)",
                    crate::files::snippet(&info.storage_identifier)
                ),
            ));
        }
        Ok(info)
    }

    /// Reads and parses `<dir>/metadata.yaml`.
    pub fn read(path: &Path) -> Result<Self> {
        let text = crate::files::read_text(path, MAX_METADATA_BYTES)
            .map_err(|e| RecordingError::new(path, None, format!("cannot read: {e}")))?;
        Self::from_yaml(&text, path)
    }

    /// Writes `metadata.yaml` at `path` (through a temporary file and a rename, so a crash
    /// never leaves half a file).
    pub fn write(&self, path: &Path) -> Result<()> {
        let tmp = path.with_extension("yaml.tmp");
        std::fs::write(&tmp, self.to_yaml())
            .and_then(|_| std::fs::rename(&tmp, path))
            .map_err(|e| {
                // A failed rename (e.g. metadata.yaml is a directory) leaves no temporary behind.
                let _ = std::fs::remove_file(&tmp);
                RecordingError::new(path, None, format!("cannot write: {e}"))
            })
    }
}

impl BagMetadata {
    /// These metadata with every MCAP metadata record (name, key → value)
    /// but rosbag2's also kept in `custom_data`, as `name/key` → value:
    /// rosbag2 tools keep `custom_data` where they drop MCAP metadata records
    /// (e.g. `rosbags-convert`).
    pub fn with_custom_data(mut self, records: &[(String, BTreeMap<String, String>)]) -> Self {
        for (name, record) in records {
            if name == super::ROSBAG2_METADATA_RECORD {
                continue;
            }
            for (k, v) in record {
                self.custom_data.insert(format!("{name}/{k}"), v.clone());
            }
        }
        self
    }

    /// The record `name` as kept in `custom_data` by [`Self::with_custom_data`]
    /// (None when no key has the prefix `name/`).
    pub fn custom_record(&self, name: &str) -> Option<BTreeMap<String, String>> {
        let prefix = format!("{name}/");
        let record: BTreeMap<String, String> = self
            .custom_data
            .iter()
            .filter_map(|(k, v)| Some((k.strip_prefix(&prefix)?.to_string(), v.clone())))
            .collect();
        (!record.is_empty()).then_some(record)
    }
}

/// Largest `metadata.yaml` read, bytes (rosbag2 writes a few kB per topic).
pub const MAX_METADATA_BYTES: u64 = 1 << 20;

/// A missing or `null` value as the type's default.
fn null_as_default<'de, D, T>(d: D) -> std::result::Result<T, D::Error>
where
    D: serde::Deserializer<'de>,
    T: Default + Deserialize<'de>,
{
    Option::<T>::deserialize(d).map(Option::unwrap_or_default)
}

/// A string, or any other YAML value as its YAML text (`null` and empty
/// sequences as the empty string).
fn yaml_text<'de, D>(d: D) -> std::result::Result<String, D::Error>
where
    D: serde::Deserializer<'de>,
{
    use serde_norway::Value;
    match Value::deserialize(d)? {
        Value::String(s) => Ok(s),
        Value::Null => Ok(String::new()),
        Value::Sequence(v) if v.is_empty() => Ok(String::new()),
        other => serde_norway::to_string(&other).map_err(serde::de::Error::custom),
    }
}
