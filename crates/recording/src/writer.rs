//! [`BagWriter`]: records messages into a rosbag2 MCAP bag directory.

use std::collections::{BTreeMap, HashMap};
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;
use std::time::Duration;

use mcap::records::{MessageHeader, Metadata};

use super::metadata::{BagMetadata, Span, TopicMetadata, TopicWithCount};
pub(crate) use super::sink::payload_problem;
use super::sink::SizedFile;
use super::{
    MESSAGE_ENCODING, METADATA_FILE, PROFILE, QOS_KEY, ROSBAG2_METADATA_RECORD, ROS_DISTRO,
    ROS_DISTRO_KEY, SCHEMA_ENCODING, SERIALIZED_METADATA_KEY,
};
use crate::error::{RecordingError, Result};

/// A topic to record: everything the bag stores about it besides the messages.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TopicSpec {
    /// Topic name, e.g. `/gear/shaft_state`.
    pub topic: String,
    /// ROS type name, e.g. `gearnoise_msgs/msg/ShaftState`.
    pub type_name: String,
    /// `ros2msg` text, dependencies appended (80 `=`, `MSG: pkg/Type`, definition).
    pub schema_text: String,
    /// Offered QoS profiles as YAML text; stored verbatim in the channel and `metadata.yaml`.
    pub qos_profiles: String,
}

/// Handle of a topic added with [`BagWriter::add_topic`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct TopicId(usize);

/// When to start a new file (`<name>_1.mcap`, …). Both limits may be set; the first reached wins.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Split {
    /// Start a new file once the current one holds this many bytes.
    pub max_bytes: Option<u64>,
    /// Start a new file once the current one spans this much log time.
    pub max_duration: Option<Duration>,
}

/// Options of [`BagWriter`].
#[derive(Debug, Clone, PartialEq)]
pub struct WriterOptions {
    /// File name stem (`<name>_0.mcap`); by default the bag directory's name.
    pub name: Option<String>,
    /// zstd-compress chunks (default true).
    pub compress: bool,
    /// zstd level; 0 is zstd's default (3).
    pub compression_level: u32,
    /// zstd worker threads (default 1; 0 compresses on the writing thread). The mcap crate's
    /// own default is one per physical core, which would compete with real-time threads.
    pub compression_threads: u32,
    /// Target uncompressed chunk size in bytes (default 1 MiB).
    pub chunk_size: u64,
    /// Close the current chunk once it spans this much log time (default 1 s): a crash loses
    /// at most this much.
    pub flush_interval: Duration,
    /// File splitting (default: never).
    pub split: Split,
    /// MCAP metadata records (name, key → value) written at the start of every file, before
    /// any message, so that they survive a crash with the first chunk (default none).
    pub metadata_records: Vec<(String, BTreeMap<String, String>)>,
    /// Messages (topic, CDR payload) written at the start of every file, just before its
    /// first message and at that message's log time (as publish time too): the state of a
    /// transient-local topic, such as the recorded parameter set, which tools that drop
    /// metadata records keep (default none). Their topics are added by
    /// [`BagWriter::create`].
    pub opening_messages: Vec<(TopicSpec, Vec<u8>)>,
}

impl Default for WriterOptions {
    fn default() -> Self {
        WriterOptions {
            name: None,
            compress: true,
            compression_level: 0,
            compression_threads: 1,
            chunk_size: 1 << 20,
            flush_interval: Duration::from_secs(1),
            split: Split::default(),
            metadata_records: Vec::new(),
            opening_messages: Vec::new(),
        }
    }
}

/// Counters of a [`BagWriter`].
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct WriterStats {
    /// Messages accepted.
    pub messages: u64,
    /// Messages in closed chunks handed to the operating system (they survive a crash of
    /// this process).
    pub flushed_messages: u64,
    /// Explicit or interval flushes done.
    pub flushes: u64,
    /// Files started.
    pub files: usize,
}

/// What [`BagWriter::finish`] wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct BagSummary {
    /// The bag directory.
    pub dir: PathBuf,
    /// The MCAP files, in order.
    pub files: Vec<PathBuf>,
    /// The metadata written to `metadata.yaml`.
    pub metadata: BagMetadata,
}

struct OpenFile {
    name: String,
    path: PathBuf,
    mcap: mcap::Writer<SizedFile>,
    len: Arc<AtomicU64>,
    /// Channel id per topic index, once registered in this file.
    channels: Vec<Option<u16>>,
    schemas: HashMap<String, u16>,
    span: Span,
    /// First log time of the open chunk.
    chunk_start: Option<u64>,
}

struct Topic {
    spec: TopicSpec,
    count: u64,
    sequence: u32,
}

/// Writes a rosbag2 bag: `<dir>/<name>_<i>.mcap` and, at [`finish`](Self::finish),
/// `<dir>/metadata.yaml`. See the [module docs](super) for the format.
///
/// Dropping the writer without `finish` finishes it on a best-effort basis, ignoring errors.
pub struct BagWriter {
    dir: PathBuf,
    name: String,
    options: WriterOptions,
    topics: Vec<Topic>,
    by_topic: HashMap<String, usize>,
    file: Option<OpenFile>,
    closed: Vec<(String, Span)>,
    stats: WriterStats,
    finished: bool,
    /// Topics of [`WriterOptions::opening_messages`], in order.
    opening: Vec<TopicId>,
}

impl BagWriter {
    /// Creates the bag directory `dir` (which must not exist, or be empty) and its first file.
    pub fn create(dir: impl AsRef<Path>, options: WriterOptions) -> Result<Self> {
        let dir = dir.as_ref().to_path_buf();
        if dir.exists() {
            let mut entries = std::fs::read_dir(&dir)
                .map_err(|e| RecordingError::new(&dir, None, format!("cannot list: {e}")))?;
            if entries.next().is_some() {
                return Err(RecordingError::new(
                    &dir,
                    None,
                    "bag directory exists and is not empty",
                ));
            }
        }
        std::fs::create_dir_all(&dir).map_err(|e| {
            RecordingError::new(&dir, None, format!("cannot create directory: {e}"))
        })?;
        let name = match &options.name {
            Some(n) => n.clone(),
            None => dir
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .filter(|n| !n.is_empty() && n != "..")
                .unwrap_or_else(|| "bag".into()),
        };
        let mut w = BagWriter {
            dir,
            name,
            options,
            topics: Vec::new(),
            by_topic: HashMap::new(),
            file: None,
            closed: Vec::new(),
            stats: WriterStats::default(),
            finished: false,
            opening: Vec::new(),
        };
        w.open_file()?;
        for (spec, payload) in w.options.opening_messages.clone() {
            if let Some(problem) = payload_problem(&payload) {
                return Err(w.err(format!("topic `{}`: {problem}", spec.topic)));
            }
            let id = w.add_topic(&spec)?;
            w.opening.push(id);
        }
        Ok(w)
    }

    /// The bag directory.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// Counters so far.
    pub fn stats(&self) -> WriterStats {
        self.stats
    }

    /// Registers a topic (idempotent for an identical spec). A topic name already used with a
    /// different type, schema or QoS, or a type already used with a different schema text, is
    /// an error.
    pub fn add_topic(&mut self, spec: &TopicSpec) -> Result<TopicId> {
        if let Some(&i) = self.by_topic.get(&spec.topic) {
            if self.topics[i].spec == *spec {
                return Ok(TopicId(i));
            }
            return Err(self.err(format!(
                "topic `{}` already added with another type, schema or QoS",
                spec.topic
            )));
        }
        if spec.topic.is_empty() || spec.type_name.is_empty() {
            return Err(self.err("topic and type name must not be empty"));
        }
        if let Some(t) = self
            .topics
            .iter()
            .find(|t| t.spec.type_name == spec.type_name)
        {
            if t.spec.schema_text != spec.schema_text {
                return Err(self.err(format!(
                    "type `{}` already added with another schema text (topic `{}`)",
                    spec.type_name, t.spec.topic
                )));
            }
        }
        let i = self.topics.len();
        self.topics.push(Topic {
            spec: spec.clone(),
            count: 0,
            sequence: 0,
        });
        self.by_topic.insert(spec.topic.clone(), i);
        if let Some(f) = &mut self.file {
            f.channels.push(None);
            Self::register(f, &self.topics[i].spec, i)?;
        }
        Ok(TopicId(i))
    }

    /// Writes one message: `payload` is the CDR bytes including the 4-byte encapsulation header.
    /// Closes the chunk when it spans [`WriterOptions::flush_interval`] of log time, and starts a
    /// new file first when a [`Split`] limit is reached.
    pub fn write(
        &mut self,
        topic: TopicId,
        log_time: u64,
        publish_time: u64,
        payload: &[u8],
    ) -> Result<()> {
        if self.finished {
            return Err(self.err("write after finish"));
        }
        let Some(t) = self.topics.get(topic.0) else {
            return Err(self.err(format!("unknown topic id {}", topic.0)));
        };
        if let Some(problem) = payload_problem(payload) {
            return Err(self.err(format!("topic `{}`: {problem}", t.spec.topic)));
        }
        self.maybe_split(log_time)?;
        if self.file.is_none() {
            self.open_file()?;
        }
        if self.file.as_ref().is_some_and(|f| f.span.bounds.is_none()) {
            for i in 0..self.opening.len() {
                let payload = self.options.opening_messages[i].1.clone();
                self.put(self.opening[i], log_time, log_time, &payload)?;
            }
        }
        self.put(topic, log_time, publish_time, payload)
    }

    /// Writes one checked message into the open file.
    fn put(
        &mut self,
        topic: TopicId,
        log_time: u64,
        publish_time: u64,
        payload: &[u8],
    ) -> Result<()> {
        // A chunk never spans more than the flush interval of log time, gaps included.
        let interval = self.flush_interval_ns();
        if self
            .file
            .as_ref()
            .and_then(|f| f.chunk_start)
            .is_some_and(|start| log_time.saturating_sub(start) > interval)
        {
            self.flush()?;
        }
        let f = self.file.as_mut().expect("a file is open");
        let channel = match f.channels[topic.0] {
            Some(c) => c,
            None => Self::register(f, &self.topics[topic.0].spec, topic.0)?,
        };
        let t = &mut self.topics[topic.0];
        let header = MessageHeader {
            channel_id: channel,
            sequence: t.sequence,
            log_time,
            publish_time,
        };
        f.mcap
            .write_to_known_channel(&header, payload)
            .map_err(|e| {
                RecordingError::new(
                    &f.path,
                    Some(f.len.load(Ordering::Relaxed)),
                    format!("cannot write message: {e}"),
                )
            })?;
        t.sequence = t.sequence.wrapping_add(1);
        t.count += 1;
        f.span.add(log_time, log_time, 1);
        self.stats.messages += 1;
        let start = *f.chunk_start.get_or_insert(log_time);
        if log_time.saturating_sub(start) >= interval {
            self.flush()?;
        }
        Ok(())
    }

    /// Writes a message given by value: the topic is added on first use (see
    /// [`add_topic`](Self::add_topic) for conflicts).
    pub fn write_message(
        &mut self,
        spec: &TopicSpec,
        log_time: u64,
        publish_time: u64,
        payload: &[u8],
    ) -> Result<()> {
        let id = match self.by_topic.get(&spec.topic) {
            Some(&i) if self.topics[i].spec == *spec => TopicId(i),
            _ => self.add_topic(spec)?,
        };
        self.write(id, log_time, publish_time, payload)
    }

    /// Flushes if the open chunk started at least one flush interval before `now` (log time):
    /// call it periodically so that a quiet recording is flushed too.
    pub fn flush_due(&mut self, now: u64) -> Result<()> {
        let interval = self.flush_interval_ns();
        match self.file.as_ref().and_then(|f| f.chunk_start) {
            Some(start) if now.saturating_sub(start) >= interval => self.flush(),
            _ => Ok(()),
        }
    }

    /// Closes the current chunk and hands everything written so far to the operating system.
    pub fn flush(&mut self) -> Result<()> {
        if let Some(f) = &mut self.file {
            f.mcap.flush().map_err(|e| {
                RecordingError::new(
                    &f.path,
                    Some(f.len.load(Ordering::Relaxed)),
                    format!("cannot flush: {e}"),
                )
            })?;
            f.chunk_start = None;
            self.stats.flushed_messages = self.stats.messages;
            self.stats.flushes += 1;
        }
        Ok(())
    }

    /// Finishes the open file (summary, footer) and writes `metadata.yaml`.
    pub fn finish(mut self) -> Result<BagSummary> {
        self.finish_inner()
    }

    fn finish_inner(&mut self) -> Result<BagSummary> {
        self.finished = true;
        self.close_file()?;
        let metadata = self.metadata();
        let path = self.dir.join(METADATA_FILE);
        metadata.write(&path)?;
        Ok(BagSummary {
            dir: self.dir.clone(),
            files: self.closed.iter().map(|(n, _)| self.dir.join(n)).collect(),
            metadata,
        })
    }

    /// The bag's metadata over the closed files (and the open one, if any).
    fn metadata(&self) -> BagMetadata {
        let mut files = self.closed.clone();
        if let Some(f) = &self.file {
            files.push((f.name.clone(), f.span));
        }
        let topics = self
            .topics
            .iter()
            .map(|t| TopicWithCount {
                topic_metadata: TopicMetadata {
                    name: t.spec.topic.clone(),
                    type_name: t.spec.type_name.clone(),
                    serialization_format: MESSAGE_ENCODING.into(),
                    offered_qos_profiles: t.spec.qos_profiles.clone(),
                    type_description_hash: String::new(),
                },
                message_count: t.count,
            })
            .collect();
        BagMetadata::new(&files, topics).with_custom_data(&self.options.metadata_records)
    }

    /// [`WriterOptions::flush_interval`] in ns.
    fn flush_interval_ns(&self) -> u64 {
        self.options.flush_interval.as_nanos().min(u64::MAX as u128) as u64
    }

    fn err(&self, reason: impl ToString) -> RecordingError {
        match &self.file {
            Some(f) => RecordingError::new(&f.path, Some(f.len.load(Ordering::Relaxed)), reason),
            None => RecordingError::new(&self.dir, None, reason),
        }
    }

    fn maybe_split(&mut self, log_time: u64) -> Result<()> {
        let Some(f) = &self.file else { return Ok(()) };
        let Some((start, _)) = f.span.bounds else {
            return Ok(());
        };
        let split = self.options.split;
        let by_size = split
            .max_bytes
            .is_some_and(|m| f.len.load(Ordering::Relaxed) >= m);
        let by_time = split
            .max_duration
            .is_some_and(|d| u128::from(log_time.saturating_sub(start)) >= d.as_nanos());
        if by_size || by_time {
            self.close_file()?;
        }
        Ok(())
    }

    fn open_file(&mut self) -> Result<()> {
        let index = self.closed.len();
        let name = format!("{}_{index}.mcap", self.name);
        let path = self.dir.join(&name);
        // Never truncate a file: two recorders given the same new directory
        // at once would otherwise write over each other's bag.
        let file = File::options()
            .write(true)
            .create_new(true)
            .open(&path)
            .map_err(|e| {
                let why = match e.kind() {
                    std::io::ErrorKind::AlreadyExists => {
                        "exists (another recording into the same directory?)".to_string()
                    }
                    _ => e.to_string(),
                };
                RecordingError::new(&path, None, format!("cannot create: {why}"))
            })?;
        let len = Arc::new(AtomicU64::new(0));
        let sink = SizedFile {
            inner: BufWriter::with_capacity(1 << 16, file),
            pos: 0,
            len: len.clone(),
        };
        let o = &self.options;
        let opts = mcap::WriteOptions::new()
            .profile(PROFILE)
            .library(concat!(
                "gearnoise/",
                env!("CARGO_PKG_VERSION"),
                " ",
                "mcap-rust"
            ))
            .compression(o.compress.then_some(mcap::Compression::Zstd))
            .compression_level(o.compression_level)
            .compression_threads(o.compression_threads)
            .chunk_size(Some(o.chunk_size.max(1)));
        let mcap = opts.create(sink).map_err(|e| {
            RecordingError::new(&path, Some(0), format!("cannot start MCAP file: {e}"))
        })?;
        let mut f = OpenFile {
            name,
            path,
            mcap,
            len,
            channels: vec![None; self.topics.len()],
            schemas: HashMap::new(),
            span: Span::default(),
            chunk_start: None,
        };
        // Every file alike: the metadata records, then the chunks (the first one opening with
        // the schemas and channels).
        for (name, metadata) in &self.options.metadata_records {
            let record = Metadata {
                name: name.clone(),
                metadata: metadata.clone(),
            };
            f.mcap.write_metadata(&record).map_err(|e| {
                RecordingError::new(
                    &f.path,
                    Some(f.len.load(Ordering::Relaxed)),
                    format!("cannot write metadata record `{name}`: {e}"),
                )
            })?;
        }
        for (i, t) in self.topics.iter().enumerate() {
            Self::register(&mut f, &t.spec, i)?;
        }
        self.file = Some(f);
        self.stats.files += 1;
        Ok(())
    }

    /// Adds the schema (once per type) and channel of topic `i` to file `f`.
    fn register(f: &mut OpenFile, spec: &TopicSpec, i: usize) -> Result<u16> {
        let at = Some(f.len.load(Ordering::Relaxed));
        let schema = match f.schemas.get(&spec.type_name) {
            Some(&s) => s,
            None => {
                let s = f
                    .mcap
                    .add_schema(
                        &spec.type_name,
                        SCHEMA_ENCODING,
                        spec.schema_text.as_bytes(),
                    )
                    .map_err(|e| {
                        RecordingError::new(
                            &f.path,
                            at,
                            format!("cannot add schema `{}`: {e}", spec.type_name),
                        )
                    })?;
                f.schemas.insert(spec.type_name.clone(), s);
                s
            }
        };
        let metadata = BTreeMap::from([(QOS_KEY.to_string(), spec.qos_profiles.clone())]);
        let c = f
            .mcap
            .add_channel(schema, &spec.topic, MESSAGE_ENCODING, &metadata)
            .map_err(|e| {
                RecordingError::new(
                    &f.path,
                    at,
                    format!("cannot add channel `{}`: {e}", spec.topic),
                )
            })?;
        f.channels[i] = Some(c);
        Ok(c)
    }

    /// Writes the rosbag2 metadata record, the summary and the footer of the open file.
    fn close_file(&mut self) -> Result<()> {
        let serialized = self.metadata().to_inner_yaml();
        let Some(mut f) = self.file.take() else {
            return Ok(());
        };
        let at = |f: &OpenFile| Some(f.len.load(Ordering::Relaxed));
        let record = Metadata {
            name: ROSBAG2_METADATA_RECORD.into(),
            metadata: BTreeMap::from([
                (SERIALIZED_METADATA_KEY.to_string(), serialized),
                (ROS_DISTRO_KEY.to_string(), ROS_DISTRO.to_string()),
            ]),
        };
        f.mcap.write_metadata(&record).map_err(|e| {
            RecordingError::new(
                &f.path,
                at(&f),
                format!("cannot write rosbag2 metadata record: {e}"),
            )
        })?;
        f.mcap.finish().map_err(|e| {
            RecordingError::new(&f.path, at(&f), format!("cannot write summary: {e}"))
        })?;
        let mut sink = f.mcap.into_inner();
        sink.flush().map_err(|e| {
            RecordingError::new(&f.path, Some(sink.pos), format!("cannot flush: {e}"))
        })?;
        self.stats.flushed_messages = self.stats.messages;
        self.closed.push((f.name, f.span));
        Ok(())
    }
}

impl Drop for BagWriter {
    fn drop(&mut self) {
        if !self.finished {
            // Best effort, like a recorder shutting down: errors cannot be reported from Drop.
            let _ = self.finish_inner();
        }
    }
}
