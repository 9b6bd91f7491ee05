//! [`recover`] a damaged bag into a new one; [`reindex`] a bag's `metadata.yaml`.

use std::path::{Path, PathBuf};

use super::metadata::{BagMetadata, TopicMetadata, TopicWithCount};
use super::reader::{BagReader, Damage, ReadOptions};
use super::writer::{payload_problem, BagWriter, TopicSpec, WriterOptions};
use super::{MESSAGE_ENCODING, METADATA_FILE, ROSBAG2_METADATA_RECORD};
use crate::error::{RecordingError, Result};

/// What [`recover`] salvaged.
#[derive(Debug, Clone, PartialEq)]
pub struct RecoveryReport {
    /// The new bag directory.
    pub output: PathBuf,
    /// Messages written to it.
    pub messages: u64,
    /// Topics written to it (including those without messages).
    pub topics: usize,
    /// What could not be salvaged (truncated tails, chunks failing their CRC, …).
    pub damage: Vec<Damage>,
}

/// Salvages every complete chunk of the bag directory or `.mcap` file `input` into a new,
/// valid bag directory `output` (which must not exist, or be empty), in log-time order, with
/// default [`WriterOptions`]. What cannot be salvaged is listed in the report's damage: chunks
/// failing their CRC or cut off, messages on channels no readable record defines, messages
/// the writer refuses (a payload without CDR header), a stale `metadata.yaml` listing (the
/// directory's files are read instead), files overlapping another in log time, bytes after
/// the end of a file. The metadata records found (but the rosbag2 one, which is
/// written afresh) are carried over.
pub fn recover(input: impl AsRef<Path>, output: impl AsRef<Path>) -> Result<RecoveryReport> {
    recover_with(input, output, WriterOptions::default())
}

/// [`recover`] with the given writer options.
pub fn recover_with(
    input: impl AsRef<Path>,
    output: impl AsRef<Path>,
    mut options: WriterOptions,
) -> Result<RecoveryReport> {
    let (input, output) = (input.as_ref(), output.as_ref());
    let reader = BagReader::open_with(input, ReadOptions { tolerant: true })?;
    for (name, record) in reader.metadata_records() {
        let known = options.metadata_records.iter().any(|(n, _)| n == name);
        if name != ROSBAG2_METADATA_RECORD && !known {
            options
                .metadata_records
                .push((name.to_string(), record.clone()));
        }
    }
    let mut writer = BagWriter::create(output, options)?;
    let ids = reader
        .topics()
        .iter()
        .map(|t| {
            writer.add_topic(&TopicSpec {
                topic: t.topic.clone(),
                type_name: t.type_name.clone(),
                schema_text: t.schema_text.clone(),
                qos_profiles: t.qos_profiles.clone(),
            })
        })
        .collect::<Result<Vec<_>>>()?;
    let mut messages = 0;
    let mut refused = Vec::new();
    let mut iter = reader.messages();
    while let Some(m) = iter.next() {
        let m = m?;
        let i = reader
            .topics()
            .iter()
            .position(|t| std::sync::Arc::ptr_eq(t, &m.topic))
            .ok_or_else(|| RecordingError::new(input, None, "message of an unlisted topic"))?;
        // A message the writer would refuse is lost, not the end of the recovery.
        if let Some(problem) = payload_problem(&m.data) {
            let (path, offset) = iter.source().map_or((input, None), |(p, o)| (p, Some(o)));
            refused.push(Damage {
                path: path.to_path_buf(),
                offset,
                reason: format!(
                    "message on `{}` logged at {} ns: {problem}",
                    m.topic.topic, m.log_time
                ),
            });
            continue;
        }
        writer.write(ids[i], m.log_time, m.publish_time, &m.data)?;
        messages += 1;
    }
    let mut damage = reader.damage().to_vec();
    damage.extend_from_slice(iter.damage());
    damage.extend(refused);
    writer.finish()?;
    Ok(RecoveryReport {
        output: output.to_path_buf(),
        messages,
        topics: ids.len(),
        damage,
    })
}

/// Regenerates `<dir>/metadata.yaml` from the `*.mcap` files in `dir` (ignoring any existing
/// `metadata.yaml`) and returns it. Damaged files are indexed tolerantly: the counts are those
/// of the readable messages, and the damage is returned too. rosbags and rosbag2 need complete
/// files (with a footer): for a crashed recording, [`recover`] it first.
pub fn reindex(dir: impl AsRef<Path>) -> Result<(BagMetadata, Vec<Damage>)> {
    let dir = dir.as_ref();
    if !dir.is_dir() {
        return Err(RecordingError::new(dir, None, "not a bag directory"));
    }
    let files = super::listing::mcap_files(dir)?;
    if files.is_empty() {
        return Err(RecordingError::new(dir, None, "no .mcap files to index"));
    }
    let mut spans = Vec::new();
    let mut topics: Vec<TopicWithCount> = Vec::new();
    let mut damage = Vec::new();
    for f in &files {
        let r = BagReader::open_with(f, ReadOptions { tolerant: true })?;
        damage.extend_from_slice(r.damage());
        for (_, span) in r.file_spans() {
            let name = f
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default();
            spans.push((name, span));
        }
        for t in r.topics() {
            match topics.iter_mut().find(|x| x.topic_metadata.name == t.topic) {
                Some(x) => x.message_count += t.message_count,
                None => topics.push(TopicWithCount {
                    topic_metadata: TopicMetadata {
                        name: t.topic.clone(),
                        type_name: t.type_name.clone(),
                        serialization_format: MESSAGE_ENCODING.into(),
                        offered_qos_profiles: t.qos_profiles.clone(),
                        type_description_hash: String::new(),
                    },
                    message_count: t.message_count,
                }),
            }
        }
    }
    let metadata = BagMetadata::new(&spans, topics);
    metadata.write(&dir.join(METADATA_FILE))?;
    Ok((metadata, damage))
}
