//! Sample topics with hand-built CDR payloads, sample bags, and the `bags/broken/` fixtures.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Duration;

use gearnoise::recording::{BagMessage, BagReader, BagWriter, TopicId, TopicSpec, WriterOptions};

/// Log time of the first sample message (a real epoch time: rosbags skips chunks starting at 0).
pub const T0: u64 = 1_765_000_000_000_000_000;

/// Offered QoS as rosbag2 (Jazzy) writes it: reliable, volatile, keep-last 10.
pub const QOS: &str = "- history: 1\n  depth: 10\n  reliability: 1\n  durability: 2\n  deadline:\n    sec: 9223372036\n    nsec: 854775807\n  lifespan:\n    sec: 9223372036\n    nsec: 854775807\n  liveliness: 1\n  liveliness_lease_duration:\n    sec: 9223372036\n    nsec: 854775807\n  avoid_ros_namespace_conventions: false\n";

/// Little-endian CDR body builder with the 4-byte encapsulation header `00 01 00 00`.
pub struct Cdr(Vec<u8>);

impl Cdr {
    /// Starts a payload with the CDR_LE encapsulation header.
    pub fn new() -> Self {
        Cdr(vec![0, 1, 0, 0])
    }
    fn align(&mut self, n: usize) {
        while !(self.0.len() - 4).is_multiple_of(n) {
            self.0.push(0);
        }
    }
    /// `uint32`.
    pub fn u32(mut self, v: u32) -> Self {
        self.align(4);
        self.0.extend_from_slice(&v.to_le_bytes());
        self
    }
    /// `int32`.
    pub fn i32(mut self, v: i32) -> Self {
        self.align(4);
        self.0.extend_from_slice(&v.to_le_bytes());
        self
    }
    /// `uint64`.
    pub fn u64(mut self, v: u64) -> Self {
        self.align(8);
        self.0.extend_from_slice(&v.to_le_bytes());
        self
    }
    /// `float64`.
    pub fn f64(mut self, v: f64) -> Self {
        self.align(8);
        self.0.extend_from_slice(&v.to_le_bytes());
        self
    }
    /// `string`: length including the NUL, bytes, NUL.
    pub fn string(mut self, s: &str) -> Self {
        self = self.u32(s.len() as u32 + 1);
        self.0.extend_from_slice(s.as_bytes());
        self.0.push(0);
        self
    }
    /// The payload.
    pub fn done(self) -> Vec<u8> {
        self.0
    }
}

/// `=` × 80, the separator before each appended dependency.
pub fn separator() -> String {
    "=".repeat(80)
}

/// Flat type: `/gear/shaft_state`.
pub fn shaft_state() -> TopicSpec {
    TopicSpec {
        topic: "/gear/shaft_state".into(),
        type_name: "gearnoise_test_msgs/msg/ShaftState".into(),
        schema_text: "float64 speed_rpm\nfloat64 torque_nm\nuint32 seq\n".into(),
        qos_profiles: QOS.into(),
    }
}

/// Nested type with its dependencies appended: `/gear/stamped_speed`.
pub fn stamped_speed() -> TopicSpec {
    let sep = separator();
    TopicSpec {
        topic: "/gear/stamped_speed".into(),
        type_name: "gearnoise_test_msgs/msg/StampedSpeed".into(),
        schema_text: format!(
            "std_msgs/Header header\nfloat64 speed_rpm\nuint32 seq\n{sep}\nMSG: std_msgs/Header\nbuiltin_interfaces/Time stamp\nstring frame_id\n{sep}\nMSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec\n"
        ),
        qos_profiles: QOS.into(),
    }
}

/// Small counter type: `/gear/counter` (also the throughput test's type).
pub fn counter(topic: &str) -> TopicSpec {
    TopicSpec {
        topic: topic.into(),
        type_name: "gearnoise_test_msgs/msg/Counter".into(),
        schema_text: "uint64 seq\n".into(),
        qos_profiles: QOS.into(),
    }
}

/// Payload of topic `k` (0: shaft_state, 1: stamped_speed, 2: counter), sequence `seq`, at `t`.
pub fn payload(k: usize, seq: u32, t: u64) -> Vec<u8> {
    match k {
        0 => Cdr::new()
            .f64(1500.0 + seq as f64)
            .f64(-20.5 * seq as f64)
            .u32(seq)
            .done(),
        1 => Cdr::new()
            .i32((t / 1_000_000_000) as i32)
            .u32((t % 1_000_000_000) as u32)
            .string("gear_mesh")
            .f64(0.25 * seq as f64)
            .u32(seq)
            .done(),
        _ => Cdr::new().u64(seq as u64).done(),
    }
}

/// One message as written: topic index, log time, publish time, payload.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Sent {
    pub topic: usize,
    pub log_time: u64,
    pub publish_time: u64,
    pub data: Vec<u8>,
}

/// The three sample topics.
pub fn sample_specs() -> Vec<TopicSpec> {
    vec![shaft_state(), stamped_speed(), counter("/gear/counter")]
}

/// A new bag at `dir` with the three sample topics added, and their ids.
pub fn sample_writer(dir: &Path, options: WriterOptions) -> (BagWriter, Vec<TopicId>) {
    let mut w = BagWriter::create(dir, options).expect("create bag");
    let ids = sample_specs()
        .iter()
        .map(|s| w.add_topic(s).unwrap())
        .collect();
    (w, ids)
}

/// Writes `ticks` ms of the three topics (1 kHz, 500 Hz, 200 Hz) into a new bag at `dir` and
/// returns what was sent, in log-time order.
pub fn write_sample(dir: &Path, ticks: u64, options: WriterOptions) -> Vec<Sent> {
    let (mut w, ids) = sample_writer(dir, options);
    let mut seq = [0u32; 3];
    let mut sent = Vec::new();
    for tick in 0..ticks {
        let t = T0 + tick * 1_000_000;
        for (k, every) in [(0usize, 1u64), (1, 2), (2, 5)] {
            if tick % every == 0 {
                let data = payload(k, seq[k], t);
                let publish = t - 50_000;
                w.write(ids[k], t, publish, &data).expect("write");
                sent.push(Sent {
                    topic: k,
                    log_time: t,
                    publish_time: publish,
                    data,
                });
                seq[k] += 1;
            }
        }
    }
    w.finish().expect("finish");
    sent
}

/// The records of an MCAP file's data section, by walking them: (opcode, offset, length with
/// the 9-byte opcode and length prefix), up to the data-end record (0x0f) included.
pub fn records(bytes: &[u8]) -> Vec<(u8, usize, usize)> {
    let mut at = 8;
    let mut out = Vec::new();
    while at + 9 <= bytes.len() {
        let op = bytes[at];
        let len = u64::from_le_bytes(bytes[at + 1..at + 9].try_into().unwrap()) as usize;
        out.push((op, at, 9 + len));
        if op == 0x0f {
            break;
        }
        at += 9 + len;
    }
    out
}

/// Offsets and lengths of the chunk records (opcode 0x06) of an MCAP file.
pub fn chunk_offsets(bytes: &[u8]) -> Vec<(usize, usize)> {
    records(bytes)
        .into_iter()
        .filter(|r| r.0 == 0x06)
        .map(|(_, at, len)| (at, len))
        .collect()
}

/// `(message_start_time, message_end_time)` of the chunk record at `at`, ns.
pub fn chunk_times(bytes: &[u8], at: usize) -> (u64, u64) {
    let field = |o: usize| u64::from_le_bytes(bytes[at + o..at + o + 8].try_into().unwrap());
    (field(9), field(17))
}

/// An MCAP file written with the mcap crate directly (not [`BagWriter`]), chunked or not
/// (as rosbag2's `fastwrite` preset writes it): the sample topics, and `messages` (topic index,
/// log time, payload) in the order given, without any payload check.
pub fn raw_mcap(chunked: bool, messages: &[(usize, u64, Vec<u8>)]) -> Vec<u8> {
    let mut out = std::io::Cursor::new(Vec::new());
    let all = messages.iter().map(|(k, t, d)| (*k, *t, d.as_slice()));
    write_raw_mcap(&mut out, chunked, all);
    out.into_inner()
}

/// [`raw_mcap`] into `sink`, the messages from an iterator.
pub fn write_raw_mcap<'a, W: std::io::Write + std::io::Seek>(
    sink: W,
    chunked: bool,
    messages: impl Iterator<Item = (usize, u64, &'a [u8])>,
) {
    let mut w = mcap::WriteOptions::new()
        .profile("ros2")
        .library("gearnoise-test")
        .use_chunks(chunked)
        .compression(None)
        .create(sink)
        .unwrap();
    let mut channels = Vec::new();
    for spec in sample_specs() {
        let text = spec.schema_text.as_bytes();
        let schema = w.add_schema(&spec.type_name, "ros2msg", text).unwrap();
        let qos = BTreeMap::from([("offered_qos_profiles".to_string(), spec.qos_profiles)]);
        channels.push(w.add_channel(schema, &spec.topic, "cdr", &qos).unwrap());
    }
    for (seq, (k, t, data)) in messages.enumerate() {
        let header = mcap::records::MessageHeader {
            channel_id: channels[k],
            sequence: seq as u32,
            log_time: t,
            publish_time: t,
        };
        w.write_to_known_channel(&header, data).unwrap();
    }
    w.finish().unwrap();
}

/// A finished one-file bag of `chunks` chunks of 20 messages each (flushed explicitly), as bytes.
fn small_bag(compress: bool, chunks: u32) -> Vec<u8> {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("fixture");
    let options = WriterOptions {
        compress,
        compression_threads: 0,
        flush_interval: Duration::from_secs(3600),
        ..WriterOptions::default()
    };
    let mut w = BagWriter::create(&dir, options).unwrap();
    let id = w.add_topic(&shaft_state()).unwrap();
    for c in 0..chunks {
        for i in 0..20 {
            let seq = c * 20 + i;
            let t = T0 + seq as u64 * 1_000_000;
            w.write(id, t, t, &payload(0, seq, t)).unwrap();
        }
        w.flush().unwrap();
    }
    w.finish().unwrap();
    std::fs::read(dir.join("fixture_0.mcap")).unwrap()
}

/// `truncated_mid_chunk.mcap`: a 3-chunk zstd file cut in the middle of its third chunk, as a
/// crash leaves it (no summary, no footer). Chunks 1–2 (40 messages) are salvageable.
pub fn fixture_truncated_mid_chunk() -> Vec<u8> {
    let mut bytes = small_bag(true, 3);
    let (at, len) = chunk_offsets(&bytes)[2];
    bytes.truncate(at + len / 2);
    bytes
}

/// `bad_crc.mcap`: a 3-chunk uncompressed file whose second chunk has one payload byte flipped,
/// so that its CRC no longer matches; the summary is intact. 40 messages are salvageable.
pub fn fixture_bad_crc() -> Vec<u8> {
    let mut bytes = small_bag(false, 3);
    let (at, len) = chunk_offsets(&bytes)[1];
    bytes[at + len - 10] ^= 0x55;
    bytes
}

/// `unknown_schema_encoding.mcap`: a complete ros2-profile file whose schema encoding is
/// `x-unknown` (not ros2msg/ros2idl).
pub fn fixture_unknown_schema_encoding() -> Vec<u8> {
    let mut out = std::io::Cursor::new(Vec::new());
    {
        let mut w = mcap::WriteOptions::new()
            .profile("ros2")
            .library("gearnoise-fixture")
            .compression(None)
            .compression_threads(0)
            .create(&mut out)
            .unwrap();
        let schema = w
            .add_schema(
                "gearnoise_test_msgs/msg/Counter",
                "x-unknown",
                b"uint64 seq\n",
            )
            .unwrap();
        let meta = BTreeMap::from([("offered_qos_profiles".to_string(), QOS.to_string())]);
        let ch = w
            .add_channel(schema, "/gear/counter", "cdr", &meta)
            .unwrap();
        for seq in 0..3u32 {
            let t = T0 + seq as u64;
            let header = mcap::records::MessageHeader {
                channel_id: ch,
                sequence: seq,
                log_time: t,
                publish_time: t,
            };
            w.write_to_known_channel(&header, &payload(2, seq, t))
                .unwrap();
        }
        w.finish().unwrap();
    }
    out.into_inner()
}

/// `not_mcap.mcap`: a YAML text file with an `.mcap` name.
pub fn fixture_not_mcap() -> Vec<u8> {
    b"rosbag2_bagfile_information:\n  version: 8\n# this is YAML, not MCAP\n".to_vec()
}

/// All fixtures: file name and generator.
pub fn fixtures() -> Vec<(&'static str, Vec<u8>)> {
    vec![
        ("truncated_mid_chunk.mcap", fixture_truncated_mid_chunk()),
        ("bad_crc.mcap", fixture_bad_crc()),
        (
            "unknown_schema_encoding.mcap",
            fixture_unknown_schema_encoding(),
        ),
        ("not_mcap.mcap", fixture_not_mcap()),
    ]
}

/// `bags/broken/` in the source tree.
pub fn broken_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("bags")
        .join("broken")
}

/// A copy of the bag at `src` (e.g. `bags/runup`) at `dst` with its ShaftState schema text passed
/// through `schema` and each message's payload through `payload` (None drops
/// the message), written by the project's writer.
pub fn edited_runup(
    src: &Path,
    dst: &Path,
    schema: impl Fn(&str) -> String,
    payload: impl Fn(&BagMessage) -> Option<Vec<u8>>,
) {
    edited_bag(src, dst, schema, |m| payload(m).map(|d| (m.log_time, d)));
}

/// [`edited_runup`] whose `edit` gives each kept message's log time and payload
/// (no metadata records are copied).
pub fn edited_bag(
    src: &Path,
    dst: &Path,
    schema: impl Fn(&str) -> String,
    edit: impl Fn(&BagMessage) -> Option<(u64, Vec<u8>)>,
) {
    copy_bag(src, dst, WriterOptions::default(), schema, edit);
}

/// A copy of the bag at `src` at `dst` with its recorded parameters (the
/// `gearnoise/parameters` metadata record, and its `/gearnoise/parameters`
/// message) passed through `edit`.
pub fn with_edited_parameters(
    src: &Path,
    dst: &Path,
    edit: impl Fn(&mut BTreeMap<String, String>),
) {
    const RECORD: &str = gearnoise::session::recorded_params::PARAMETERS_RECORD;
    let mut record = BagReader::open(src)
        .unwrap()
        .metadata_record(RECORD)
        .cloned()
        .unwrap_or_default();
    edit(&mut record);
    // The /gearnoise/parameters copy says the same.
    let (_, message) = gearnoise::session::recorded_params::parameters_message(&record).unwrap();
    let options = WriterOptions {
        metadata_records: vec![(RECORD.to_string(), record)],
        ..WriterOptions::default()
    };
    copy_bag(
        src,
        dst,
        options,
        |t| t.to_owned(),
        |m| match m.topic.topic == gearnoise::session::recorded_params::PARAMETERS_TOPIC {
            true => Some((m.log_time, message.clone())),
            false => Some((m.log_time, m.data.clone())),
        },
    );
}

fn copy_bag(
    src: &Path,
    dst: &Path,
    options: WriterOptions,
    schema: impl Fn(&str) -> String,
    edit: impl Fn(&BagMessage) -> Option<(u64, Vec<u8>)>,
) {
    let reader = BagReader::open(src).unwrap();
    let mut w = BagWriter::create(dst, options).unwrap();
    let mut ids = BTreeMap::new();
    for t in reader.topics() {
        let mut text = t.schema_text.clone();
        if t.type_name.ends_with("/ShaftState") {
            text = schema(&text);
        }
        let spec = TopicSpec {
            topic: t.topic.clone(),
            type_name: t.type_name.clone(),
            schema_text: text,
            qos_profiles: t.qos_profiles.clone(),
        };
        ids.insert(t.topic.clone(), w.add_topic(&spec).unwrap());
    }
    for m in reader.messages() {
        let m = m.unwrap();
        if let Some((log_time, data)) = edit(&m) {
            w.write(ids[&m.topic.topic], log_time, m.publish_time, &data)
                .unwrap();
        }
    }
    w.finish().unwrap();
}

/// A one-file copy of the bag at `src` at `dst` (an `.mcap` path) written with the mcap crate
/// directly (the project's writer refuses an empty topic), each channel's topic passed through
/// `topic`.
pub fn with_renamed_topics(src: &Path, dst: &Path, topic: impl Fn(&str) -> String) {
    let reader = BagReader::open(src).unwrap();
    let sink = std::io::BufWriter::new(std::fs::File::create(dst).unwrap());
    let mut w = mcap::WriteOptions::new()
        .profile("ros2")
        .create(sink)
        .unwrap();
    let mut ids = BTreeMap::new();
    for t in reader.topics() {
        let text = t.schema_text.as_bytes();
        let schema = w.add_schema(&t.type_name, "ros2msg", text).unwrap();
        let qos = BTreeMap::from([("offered_qos_profiles".to_string(), t.qos_profiles.clone())]);
        let id = w
            .add_channel(schema, &topic(&t.topic), "cdr", &qos)
            .unwrap();
        ids.insert(t.topic.clone(), id);
    }
    for (seq, m) in reader.messages().enumerate() {
        let m = m.unwrap();
        let header = mcap::records::MessageHeader {
            channel_id: ids[&m.topic.topic],
            sequence: seq as u32,
            log_time: m.log_time,
            publish_time: m.publish_time,
        };
        w.write_to_known_channel(&header, &m.data).unwrap();
    }
    w.finish().unwrap();
}

/// The payloads of `topic` in the bag at `path`, in log order.
pub fn topic_payloads(path: &Path, topic: &str) -> Vec<Vec<u8>> {
    BagReader::open(path)
        .unwrap()
        .messages()
        .map(|m| m.unwrap())
        .filter(|m| m.topic.topic == topic)
        .map(|m| m.data)
        .collect()
}

/// Asserts that the bag `replayed` (a replay of `live`) holds every payload of `topic`
/// that `live` holds, bit for bit and in order, and returns how many `live` holds (at
/// least one). The live run may have stopped with inputs queued for a block it never
/// computed; replay computes that one too, so the replay may hold one more.
pub fn assert_replay_reproduces(live: &Path, replayed: &Path, topic: &str) -> usize {
    let (live, again) = (topic_payloads(live, topic), topic_payloads(replayed, topic));
    assert!(!live.is_empty(), "{topic}: nothing recorded live");
    assert!(
        again.len() >= live.len() && again.len() <= live.len() + 1,
        "{topic}: {} replayed vs {} live",
        again.len(),
        live.len()
    );
    let same = live.iter().zip(&again).filter(|(a, b)| a == b).count();
    assert_eq!(
        same,
        live.len(),
        "{topic}: {same} of {} payloads identical",
        live.len()
    );
    live.len()
}
