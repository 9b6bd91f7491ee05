//! [`BagReader`]: reads a bag directory or a single `.mcap` in log-time order.

use std::cmp::{Ordering, Reverse};
use std::collections::{BTreeMap, BinaryHeap, HashMap};
use std::fmt;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use super::mmap::Mmap;

use super::format::{self, ChunkRef, FileIndex};
use super::metadata::BagMetadata;
use super::scan;
use super::{ACCEPTED_SCHEMA_ENCODINGS, MESSAGE_ENCODING, QOS_KEY};
use crate::error::{RecordingError, Result};

/// How to treat damage.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct ReadOptions {
    /// false (default): any damage is an error. true: a truncated file is read up to its last
    /// complete record, chunks that fail their CRC or do not decompress are skipped, a missing
    /// or unreadable `metadata.yaml` falls back to the `*.mcap` files; each is noted as
    /// [`Damage`].
    pub tolerant: bool,
}

/// Something skipped in tolerant mode.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Damage {
    /// The file concerned.
    pub path: PathBuf,
    /// Byte offset, when there is one.
    pub offset: Option<u64>,
    /// What was wrong.
    pub reason: String,
}

impl Damage {
    /// The damage an error describes: its file, offset and reason.
    pub(crate) fn of_error(e: RecordingError) -> Self {
        Damage {
            path: e.path.into(),
            offset: e.offset,
            reason: e.reason,
        }
    }
}

impl fmt::Display for Damage {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.offset {
            Some(o) => write!(f, "{} at offset {o}: {}", self.path.display(), self.reason),
            None => write!(f, "{}: {}", self.path.display(), self.reason),
        }
    }
}

/// A topic of the bag, merged over its files.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TopicInfo {
    /// Topic name.
    pub topic: String,
    /// ROS type name (the schema name).
    pub type_name: String,
    /// Schema encoding (`ros2msg` or `ros2idl`).
    pub schema_encoding: String,
    /// Schema text.
    pub schema_text: String,
    /// `offered_qos_profiles` channel metadata (empty when absent).
    pub qos_profiles: String,
    /// Messages on this topic (readable ones, in tolerant mode).
    pub message_count: u64,
}

/// One message read back.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct BagMessage {
    /// Its topic.
    pub topic: Arc<TopicInfo>,
    /// Log (receive) time, ns.
    pub log_time: u64,
    /// Publish time, ns.
    pub publish_time: u64,
    /// MCAP sequence number.
    pub sequence: u32,
    /// CDR payload including the encapsulation header.
    pub data: Vec<u8>,
}

struct BagFile {
    path: PathBuf,
    map: Option<Mmap>,
    index: FileIndex,
    /// Channel id → topic index.
    channels: HashMap<u16, usize>,
}

impl BagFile {
    fn bytes(&self) -> &[u8] {
        self.map.as_deref().unwrap_or(&[])
    }

    /// Lets the pages of the record at `offset` leave the resident set once it
    /// has been decoded, so that reading a large bag keeps memory flat.
    fn release_block(&self, block: ChunkRef) {
        if let Some(map) = self.map.as_ref() {
            super::mmap::release(map, block.offset, block.len_in(map));
        }
    }
}

/// Reads a bag: a directory (through `metadata.yaml`, or all `*.mcap` in it when that is
/// missing) or a single `.mcap` file. Files are memory-mapped; see the [module docs](super).
pub struct BagReader {
    files: Vec<BagFile>,
    topics: Vec<Arc<TopicInfo>>,
    metadata: Option<BagMetadata>,
    damage: Vec<Damage>,
    tolerant: bool,
}

impl BagReader {
    /// Opens `path` strictly.
    pub fn open(path: impl AsRef<Path>) -> Result<Self> {
        Self::open_with(path, ReadOptions::default())
    }

    /// Opens `path` with `options`.
    pub fn open_with(path: impl AsRef<Path>, options: ReadOptions) -> Result<Self> {
        let path = path.as_ref();
        let tolerant = options.tolerant;
        let mut damage = Vec::new();
        let (paths, metadata) = super::listing::bag_files(path, tolerant, &mut damage)?;
        if paths.is_empty() {
            return Err(RecordingError::new(path, None, "no .mcap files in the bag"));
        }
        let mut reader = BagReader {
            files: Vec::new(),
            topics: Vec::new(),
            metadata,
            damage,
            tolerant,
        };
        let mut files = Vec::new();
        for p in paths {
            files.push(reader.index_file(p)?);
        }
        // Files overlapping an earlier one in log time: an error, or (tolerant) not read.
        loop {
            let spans: Vec<_> = files
                .iter()
                .map(|f| (f.path.as_path(), f.index.span))
                .collect();
            let Some((i, _, reason)) = super::listing::first_overlap(&spans) else {
                break;
            };
            let f = &files[i];
            if !tolerant {
                return Err(RecordingError::new(&f.path, None, reason));
            }
            reader.damage.push(Damage {
                path: f.path.clone(),
                offset: None,
                reason: format!("{reason}; not read"),
            });
            files.remove(i);
        }
        let mut by_topic: HashMap<String, usize> = HashMap::new();
        for f in files {
            reader.add_file(f, &mut by_topic)?;
        }
        Ok(reader)
    }

    /// Maps and indexes one file (its channels not yet registered).
    fn index_file(&mut self, path: PathBuf) -> Result<BagFile> {
        let map = super::mmap::map(&path)?;
        let buf = map.as_deref().unwrap_or(&[]);
        let err = |(o, r): format::Problem| RecordingError::new(&path, Some(o), r);
        let mut release = |o: usize, l: usize| {
            if let Some(m) = &map {
                super::mmap::release(m, o as u64, l as u64);
            }
        };
        let profile = format::read_header(buf).map_err(err)?;
        // Tolerant mode always scans: every chunk is decoded once up front, so the counts are
        // those of the readable messages and damage is known before iterating.
        let index = if self.tolerant {
            let mut idx = scan::scan(buf, profile, true, &mut release).map_err(err)?;
            // Schemas and channels live in the chunk where they were first used: when that
            // chunk is damaged, the summary (if intact) still defines them.
            match format::read_summary_section(buf) {
                Ok(Some((summary, _))) => {
                    for (id, s) in summary.schemas {
                        idx.schemas.entry(id).or_insert(s);
                    }
                    for (id, c) in summary.channels {
                        idx.channels.entry(id).or_insert(c);
                    }
                }
                Ok(None) => {}
                Err((o, r)) => idx.damage.push((o, format!("summary not used: {r}"))),
            }
            idx
        } else {
            match format::read_summary(buf).map_err(err)? {
                Some(mut idx) => {
                    idx.profile = profile;
                    scan::walk(buf, &mut idx, scan::Walk::CheckSummary, &mut release)
                        .map_err(err)?;
                    idx
                }
                None => scan::scan(buf, profile, false, &mut release).map_err(err)?,
            }
        };
        for (o, r) in &index.damage {
            self.damage.push(Damage {
                path: path.clone(),
                offset: Some(*o),
                reason: r.clone(),
            });
        }
        Ok(BagFile {
            path,
            map,
            index,
            channels: HashMap::new(),
        })
    }

    /// Registers the channels of an indexed file as topics, merged by name over the files.
    fn add_file(&mut self, mut file: BagFile, by_topic: &mut HashMap<String, usize>) -> Result<()> {
        let (path, index) = (&file.path, &file.index);
        let mut channels = HashMap::new();
        for (&id, c) in &index.channels {
            let at = |r: String| {
                RecordingError::new(
                    path,
                    Some(c.offset),
                    format!("channel {id} `{}`: {r}", c.topic),
                )
            };
            if c.message_encoding != MESSAGE_ENCODING {
                return Err(at(format!(
                    "message encoding `{}`, accepted: {MESSAGE_ENCODING}",
                    c.message_encoding
                )));
            }
            let Some(s) = index.schemas.get(&c.schema_id) else {
                return Err(at(format!("unknown schema id {}", c.schema_id)));
            };
            if c.topic.is_empty() || s.name.is_empty() {
                // The output writer refuses these too: name the input channel here.
                return Err(RecordingError::new(
                    path,
                    Some(c.offset),
                    format!(
                        "channel {id} has an empty topic or type name (topic `{}`, type `{}`)",
                        c.topic, s.name
                    ),
                ));
            }
            if !ACCEPTED_SCHEMA_ENCODINGS.contains(&s.encoding.as_str()) {
                return Err(RecordingError::new(
                    path,
                    Some(s.offset),
                    format!(
                        "schema {} `{}` has encoding `{}`, accepted: {}",
                        c.schema_id,
                        s.name,
                        s.encoding,
                        ACCEPTED_SCHEMA_ENCODINGS.join(", ")
                    ),
                ));
            }
            let count = index.counts.get(&id).copied().unwrap_or(0);
            let qos = c.metadata.get(QOS_KEY).cloned().unwrap_or_default();
            let t = match by_topic.get(&c.topic) {
                Some(&t) => {
                    let info = Arc::make_mut(&mut self.topics[t]);
                    if info.type_name != s.name {
                        return Err(at(format!(
                            "type `{}` differs from `{}` in an earlier file",
                            s.name, info.type_name
                        )));
                    }
                    info.message_count += count;
                    t
                }
                None => {
                    self.topics.push(Arc::new(TopicInfo {
                        topic: c.topic.clone(),
                        type_name: s.name.clone(),
                        schema_encoding: s.encoding.clone(),
                        schema_text: s.text.clone(),
                        qos_profiles: qos,
                        message_count: count,
                    }));
                    by_topic.insert(c.topic.clone(), self.topics.len() - 1);
                    self.topics.len() - 1
                }
            };
            channels.insert(id, t);
        }
        file.channels = channels;
        self.files.push(file);
        Ok(())
    }

    /// The MCAP metadata record `name` of the first file that has one (key → value).
    pub fn metadata_record(&self, name: &str) -> Option<&BTreeMap<String, String>> {
        self.files.iter().find_map(|f| f.index.metadata.get(name))
    }

    /// Every MCAP metadata record by name (of the first file that has each).
    pub fn metadata_records(&self) -> BTreeMap<&str, &BTreeMap<String, String>> {
        let mut all = BTreeMap::new();
        for f in &self.files {
            for (name, record) in &f.index.metadata {
                all.entry(name.as_str()).or_insert(record);
            }
        }
        all
    }

    /// Topics, in order of first appearance.
    pub fn topics(&self) -> &[Arc<TopicInfo>] {
        &self.topics
    }

    /// Messages in the bag (readable ones, in tolerant mode).
    pub fn message_count(&self) -> u64 {
        self.topics.iter().map(|t| t.message_count).sum()
    }

    /// First and last log time, `None` for an empty bag.
    pub fn time_range(&self) -> Option<(u64, u64)> {
        let mut s = super::metadata::Span::default();
        for f in &self.files {
            if let Some((a, b)) = f.index.span.bounds {
                s.add(a, b, 0);
            }
        }
        s.bounds
    }

    /// The MCAP files read, in order.
    pub fn files(&self) -> Vec<&Path> {
        self.files.iter().map(|f| f.path.as_path()).collect()
    }

    /// The parsed `metadata.yaml`, when the bag was opened through one.
    pub fn metadata(&self) -> Option<&BagMetadata> {
        self.metadata.as_ref()
    }

    /// True when every file was indexed through its summary (no linear scan was needed).
    pub fn read_through_summary(&self) -> bool {
        self.files.iter().all(|f| f.index.from_summary)
    }

    /// What tolerant mode skipped while opening (empty in strict mode).
    pub fn damage(&self) -> &[Damage] {
        &self.damage
    }

    /// Per-file message count and log-time span (for `metadata.yaml`).
    pub(crate) fn file_spans(&self) -> Vec<(PathBuf, super::metadata::Span)> {
        self.files
            .iter()
            .map(|f| (f.path.clone(), f.index.span))
            .collect()
    }

    /// All messages, in log-time order over all files (ties: file order, then chunk order,
    /// then position in the chunk). One chunk per file is decompressed at a time, more only
    /// where chunks overlap in time.
    pub fn messages(&self) -> Messages<'_> {
        let mut chunks: Vec<(usize, ChunkRef)> = self
            .files
            .iter()
            .enumerate()
            .flat_map(|(i, f)| f.index.chunks.iter().map(move |c| (i, *c)))
            .collect();
        chunks.sort_by_key(|(i, c)| (c.start, *i, c.offset));
        Messages {
            reader: self,
            chunks,
            next_chunk: 0,
            heap: BinaryHeap::new(),
            loaded: 0,
            damage: Vec::new(),
            done: false,
            last: None,
        }
    }
}

struct Pending {
    log_time: u64,
    chunk: usize,
    pos: usize,
    /// The file and the offset of the block the message came from.
    source: (usize, u64),
    msg: BagMessage,
}

impl Pending {
    fn key(&self) -> (u64, usize, usize) {
        (self.log_time, self.chunk, self.pos)
    }
}
impl PartialEq for Pending {
    fn eq(&self, o: &Self) -> bool {
        self.key() == o.key()
    }
}
impl Eq for Pending {}
impl PartialOrd for Pending {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Pending {
    fn cmp(&self, o: &Self) -> Ordering {
        self.key().cmp(&o.key())
    }
}

/// Iterator over a bag's messages in log-time order; see [`BagReader::messages`].
pub struct Messages<'r> {
    reader: &'r BagReader,
    /// (file, chunk), sorted by first log time.
    chunks: Vec<(usize, ChunkRef)>,
    next_chunk: usize,
    heap: BinaryHeap<Reverse<Pending>>,
    loaded: usize,
    damage: Vec<Damage>,
    done: bool,
    /// Source of the message returned last (see [`Messages::source`]).
    last: Option<(usize, u64)>,
}

impl Messages<'_> {
    /// Chunks skipped while iterating (tolerant mode only).
    pub fn damage(&self) -> &[Damage] {
        &self.damage
    }

    /// The file and byte offset of the block (the chunk record, or the first of a run of
    /// message records outside chunks) holding the message returned last.
    pub fn source(&self) -> Option<(&Path, u64)> {
        self.last
            .map(|(f, o)| (self.reader.files[f].path.as_path(), o))
    }

    fn load(&mut self, file: usize, chunk: ChunkRef) -> Result<()> {
        let f = &self.reader.files[file];
        let order = self.loaded;
        self.loaded += 1;
        let decoded = match format::decode_block(f.bytes(), chunk) {
            Ok(d) => d,
            Err((o, r)) if self.reader.tolerant => {
                self.damage.push(Damage {
                    path: f.path.clone(),
                    offset: Some(o),
                    reason: r,
                });
                return Ok(());
            }
            Err((o, r)) => return Err(RecordingError::new(&f.path, Some(o), r)),
        };
        // The messages are copies: the chunk's pages of the map are no longer needed.
        f.release_block(chunk);
        for (pos, (h, data)) in decoded.messages.into_iter().enumerate() {
            let Some(&t) = f.channels.get(&h.channel_id) else {
                let reason = format!("message on unknown channel {}", h.channel_id);
                if self.reader.tolerant {
                    self.damage.push(Damage {
                        path: f.path.clone(),
                        offset: Some(chunk.offset),
                        reason,
                    });
                    continue;
                }
                return Err(RecordingError::new(&f.path, Some(chunk.offset), reason));
            };
            self.heap.push(Reverse(Pending {
                log_time: h.log_time,
                chunk: order,
                pos,
                source: (file, chunk.offset),
                msg: BagMessage {
                    topic: self.reader.topics[t].clone(),
                    log_time: h.log_time,
                    publish_time: h.publish_time,
                    sequence: h.sequence,
                    data,
                },
            }));
        }
        Ok(())
    }
}

impl Iterator for Messages<'_> {
    type Item = Result<BagMessage>;

    fn next(&mut self) -> Option<Result<BagMessage>> {
        if self.done {
            return None;
        }
        loop {
            let head = self.heap.peek().map(|p| p.0.log_time);
            match self.chunks.get(self.next_chunk) {
                Some(&(file, c)) if head.is_none_or(|t| c.start <= t) => {
                    self.next_chunk += 1;
                    if let Err(e) = self.load(file, c) {
                        self.done = true;
                        return Some(Err(e));
                    }
                }
                _ => {
                    let p = self.heap.pop()?.0;
                    self.last = Some(p.source);
                    return Some(Ok(p.msg));
                }
            }
        }
    }
}
