//! Recording: rosbag2 MCAP bags written, read back by our reader and by independent Python
//! readers (mcap + mcap-ros2-support, rosbags), crash recovery, throughput, broken fixtures.

mod common;
#[path = "recording/damage.rs"]
mod damage;

use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use common::bags::{self, Sent, T0};
use common::python::run_script;
use gearnoise::recording::RecordingError;
use gearnoise::recording::{
    recover, reindex, BagMetadata, BagReader, BagWriter, ReadOptions, Split, WriterOptions,
};

const TOLERANT: ReadOptions = ReadOptions { tolerant: true };

fn read_all(path: &Path, options: ReadOptions) -> Vec<gearnoise::recording::BagMessage> {
    let r = BagReader::open_with(path, options).expect("open");
    let v: Vec<_> = r.messages().collect::<Result<_, _>>().expect("read");
    v
}

fn check_same(sent: &[Sent], path: &Path) {
    let r = BagReader::open(path).expect("open");
    let specs = bags::sample_specs();
    let got: Vec<_> = r.messages().collect::<Result<_, _>>().expect("read");
    assert_eq!(got.len(), sent.len());
    for (i, (g, s)) in got.iter().zip(sent).enumerate() {
        assert_eq!(g.topic.topic, specs[s.topic].topic, "message {i}");
        assert_eq!(
            (g.log_time, g.publish_time),
            (s.log_time, s.publish_time),
            "message {i}"
        );
        assert_eq!(g.data, s.data, "message {i}");
    }
    for spec in &specs {
        let t = r
            .topics()
            .iter()
            .find(|t| t.topic == spec.topic)
            .expect("topic listed");
        assert_eq!(t.type_name, spec.type_name);
        assert_eq!(t.schema_text, spec.schema_text);
        assert_eq!(t.qos_profiles, spec.qos_profiles);
        assert_eq!(t.schema_encoding, "ros2msg");
    }
}

fn counts_of(sent: &[Sent]) -> serde_json::Value {
    let specs = bags::sample_specs();
    let mut m = serde_json::Map::new();
    for (k, s) in specs.iter().enumerate() {
        let n = sent.iter().filter(|x| x.topic == k).count();
        m.insert(s.topic.clone(), n.into());
    }
    serde_json::Value::Object(m)
}

fn one_line(e: &RecordingError, file: &str) -> String {
    let s = e.to_string();
    assert!(!s.contains('\n'), "multi-line error: {s}");
    assert!(s.contains(file), "error does not name {file}: {s}");
    assert!(
        s.contains("at offset "),
        "error does not name an offset: {s}"
    );
    println!("error: {s}");
    s
}

#[test]
fn roundtrip_three_topics_with_metadata() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("run1");
    let sent = bags::write_sample(&dir, 3000, WriterOptions::default());
    assert_eq!(sent.len(), 3000 + 1500 + 600);
    assert!(dir.join("run1_0.mcap").is_file());
    check_same(&sent, &dir);
    check_same(&sent, &dir.join("run1_0.mcap"));

    let r = BagReader::open(&dir).unwrap();
    assert!(r.read_through_summary());
    assert_eq!(r.message_count(), sent.len() as u64);
    let m = r.metadata().expect("metadata.yaml").clone();
    assert_eq!(m.version, 8);
    assert_eq!(m.storage_identifier, "mcap");
    assert_eq!(m.ros_distro, "jazzy");
    assert_eq!(m.message_count, sent.len() as u64);
    assert_eq!(m.starting_time.nanoseconds_since_epoch, T0);
    assert_eq!(m.duration.nanoseconds, 2999 * 1_000_000);
    assert_eq!(m.relative_file_paths, vec!["run1_0.mcap".to_string()]);
    assert_eq!(m.files[0].message_count, sent.len() as u64);
    for t in &m.topics_with_message_count {
        assert_eq!(t.topic_metadata.offered_qos_profiles, bags::QOS);
        assert_eq!(t.topic_metadata.serialization_format, "cdr");
    }
    // reindex regenerates the same metadata from the file.
    std::fs::remove_file(dir.join("metadata.yaml")).unwrap();
    let (again, damage) = reindex(&dir).unwrap();
    assert!(damage.is_empty());
    assert_eq!(again, m);
    assert_eq!(BagMetadata::read(&dir.join("metadata.yaml")).unwrap(), m);
}

#[test]
fn split_bag_merges_files_in_log_time_order() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("split");
    let options = WriterOptions {
        split: Split {
            max_bytes: Some(16 * 1024),
            max_duration: Some(Duration::from_millis(700)),
        },
        flush_interval: Duration::from_millis(100),
        ..WriterOptions::default()
    };
    let sent = bags::write_sample(&dir, 3000, options);
    let r = BagReader::open(&dir).unwrap();
    assert!(r.files().len() >= 5, "files: {:?}", r.files());
    check_same(&sent, &dir);
    // Without metadata.yaml the *.mcap files are read in split order.
    std::fs::remove_file(dir.join("metadata.yaml")).unwrap();
    check_same(&sent, &dir);
}

#[test]
fn python_readers_decode_every_message() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("py");
    let sent = bags::write_sample(&dir, 2000, WriterOptions::default());
    let file = dir.join("py_0.mcap");
    let want = counts_of(&sent);

    let m = run_script("read_mcap.py", &[&file]);
    assert_eq!(m["counts"], want, "mcap + mcap-ros2-support: {m}");
    assert_eq!(m["profile"], "ros2");
    let rosbag2 = &m["metadata"]["rosbag2"];
    assert_eq!(
        rosbag2["keys"],
        serde_json::json!(["ROS_DISTRO", "serialized_metadata"])
    );
    assert_eq!(rosbag2["ros_distro"], "jazzy");
    // The inner map, as rosbag2 and rosbags write it (no `rosbag2_bagfile_information:`).
    assert_eq!(rosbag2["first_line"], "version: 8");
    let shaft = &m["first"]["/gear/shaft_state"];
    assert_eq!(shaft["speed_rpm"], 1500.0);
    assert_eq!(m["last"]["/gear/shaft_state"]["seq"], 1999);
    let stamped = &m["first"]["/gear/stamped_speed"];
    assert_eq!(stamped["header"]["frame_id"], "gear_mesh");
    assert_eq!(
        stamped["header"]["stamp"]["sec"],
        (T0 / 1_000_000_000) as i64
    );
    for t in ["/gear/shaft_state", "/gear/stamped_speed", "/gear/counter"] {
        assert_eq!(m["seq_contiguous"][t], true, "{t}");
    }

    for path in [&dir, &file] {
        let r = run_script("read_rosbags.py", &[path]);
        assert_eq!(r["reader_counts"], want, "rosbags Reader on {path:?}: {r}");
        assert_eq!(r["any_counts"], want, "rosbags AnyReader on {path:?}: {r}");
        assert_eq!(r["message_count"], sent.len());
    }
    let r = run_script("read_rosbags.py", &[&dir]);
    assert_eq!(r["ros_distro"], "jazzy");

    // A split bag: every file decodes, the directory reads as one bag.
    let split = tmp.path().join("pysplit");
    let options = WriterOptions {
        split: Split {
            max_bytes: Some(32 * 1024),
            max_duration: None,
        },
        ..WriterOptions::default()
    };
    let sent = bags::write_sample(&split, 2000, options);
    let files: Vec<PathBuf> = BagReader::open(&split)
        .unwrap()
        .files()
        .iter()
        .map(|p| p.to_path_buf())
        .collect();
    assert!(files.len() > 1);
    let refs: Vec<&Path> = files.iter().map(|p| p.as_path()).collect();
    let m = run_script("read_mcap.py", &refs);
    assert_eq!(m["counts"], counts_of(&sent));
    let r = run_script("read_rosbags.py", &[&split]);
    assert_eq!(r["any_counts"], counts_of(&sent), "{r}");
}

/// Child half of [`crash_loses_at_most_the_last_flush_interval`]: records until killed.
#[test]
#[ignore = "run as a child process by crash_loses_at_most_the_last_flush_interval"]
fn crash_child_records_until_killed() {
    let Ok(dir) = std::env::var("GEARNOISE_CRASH_CHILD_DIR") else {
        return;
    };
    let options = WriterOptions {
        flush_interval: Duration::from_millis(100),
        ..WriterOptions::default()
    };
    let (mut w, ids) = bags::sample_writer(Path::new(&dir), options);
    let mut flushed = 0;
    let start = Instant::now();
    let mut tick = 0u64;
    while start.elapsed() < Duration::from_secs(60) {
        let t = T0 + tick * 1_000_000;
        for (k, id) in ids.iter().enumerate() {
            w.write(*id, t, t, &bags::payload(k, tick as u32, t))
                .unwrap();
        }
        tick += 1;
        if w.stats().flushed_messages != flushed {
            flushed = w.stats().flushed_messages;
            println!("flushed {flushed}");
        }
        if tick.is_multiple_of(20) {
            std::thread::sleep(Duration::from_millis(1));
        }
    }
}

#[test]
fn crash_loses_at_most_the_last_flush_interval() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("crashed");
    let mut child = Command::new(std::env::current_exe().unwrap())
        .args([
            "--exact",
            "crash_child_records_until_killed",
            "--ignored",
            "--nocapture",
            "--test-threads=1",
        ])
        .env("GEARNOISE_CRASH_CHILD_DIR", &dir)
        .stdout(Stdio::piped())
        .spawn()
        .expect("spawn child");
    let mut lines = BufReader::new(child.stdout.take().unwrap()).lines();
    let mut flushed = 0u64;
    let mut seen = 0;
    while seen < 8 {
        let line = lines.next().expect("child output").unwrap();
        if let Some(n) = line.strip_prefix("flushed ") {
            flushed = n.parse().unwrap();
            seen += 1;
        }
    }
    child.kill().unwrap(); // SIGKILL: no destructor, no summary
    child.wait().unwrap();
    assert!(!dir.join("metadata.yaml").exists());
    let file = dir.join("crashed_0.mcap");

    let e = BagReader::open(&dir)
        .err()
        .expect("strict open of a crashed bag fails");
    one_line(&e, "crashed_0.mcap");

    let got = read_all(&dir, TOLERANT);
    assert!(
        got.len() as u64 >= flushed,
        "read {} < flushed {flushed}",
        got.len()
    );
    // Every topic is an unbroken prefix of what was sent, in log-time order.
    for (k, spec) in bags::sample_specs().iter().enumerate() {
        let mine: Vec<_> = got.iter().filter(|m| m.topic.topic == spec.topic).collect();
        for (i, m) in mine.iter().enumerate() {
            let t = T0 + i as u64 * 1_000_000;
            assert_eq!(m.log_time, t);
            assert_eq!(m.data, bags::payload(k, i as u32, t));
        }
    }
    let r = BagReader::open_with(&file, TOLERANT).unwrap();
    assert!(
        !r.damage().is_empty(),
        "a crashed file has a truncated tail"
    );

    // recover → a valid bag the independent readers accept.
    let out = tmp.path().join("recovered");
    let report = recover(&dir, &out).unwrap();
    assert_eq!(report.messages, got.len() as u64);
    let again = read_all(&out, ReadOptions::default());
    assert_eq!(again.len(), got.len());
    assert!(again
        .iter()
        .zip(&got)
        .all(|(a, b)| a.data == b.data && a.log_time == b.log_time));
    let n = got.len();
    let r = run_script("read_rosbags.py", &[&out]);
    assert_eq!(r["message_count"], n);

    // reindex: on the crashed bag (for our reader), and on the recovered one (for rosbags).
    let (meta, damage) = reindex(&dir).unwrap();
    assert_eq!(meta.message_count, n as u64);
    assert!(!damage.is_empty());
    assert_eq!(
        BagReader::open_with(&dir, TOLERANT)
            .unwrap()
            .message_count(),
        n as u64
    );
    std::fs::remove_file(out.join("metadata.yaml")).unwrap();
    let (meta, damage) = reindex(&out).unwrap();
    assert!(damage.is_empty());
    assert_eq!(meta.message_count, n as u64);
    let r = run_script("read_rosbags.py", &[&out]);
    assert_eq!(r["message_count"], n);
    let total: u64 = r["any_counts"]
        .as_object()
        .unwrap()
        .values()
        .map(|v| v.as_u64().unwrap())
        .sum();
    assert_eq!(total, n as u64);
}

#[test]
fn half_a_million_small_messages_round_trip_in_order() {
    // Its write/read rate is a bench: `cargo bench --bench recording`.
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("bench");
    let n = 500_000u64;
    let mut w = BagWriter::create(&dir, WriterOptions::default()).unwrap();
    let id = w.add_topic(&bags::counter("/bench")).unwrap();
    let time = |seq: u64| T0 + seq * 100_000; // 10 kHz
    for seq in 0..n {
        let t = time(seq);
        w.write(id, t, t, &bags::payload(2, seq as u32, t)).unwrap();
    }
    w.finish().unwrap();
    let r = BagReader::open(&dir).unwrap();
    assert_eq!(r.message_count(), n);
    let mut next = 0u64;
    for m in r.messages() {
        let m = m.unwrap();
        let t = time(next);
        assert_eq!((m.log_time, m.publish_time), (t, t), "message {next}");
        assert_eq!(m.data, bags::payload(2, next as u32, t), "message {next}");
        next += 1;
    }
    assert_eq!(next, n);
}

#[test]
fn broken_fixtures_give_one_line_errors_with_file_and_offset() {
    let dir = bags::broken_dir();
    let e = BagReader::open(dir.join("not_mcap.mcap")).err().unwrap();
    assert!(one_line(&e, "not_mcap.mcap").contains("not an MCAP file"));
    assert!(BagReader::open_with(dir.join("not_mcap.mcap"), TOLERANT).is_err());

    let e = BagReader::open(dir.join("unknown_schema_encoding.mcap"))
        .err()
        .unwrap();
    assert!(one_line(&e, "unknown_schema_encoding.mcap").contains("`x-unknown`"));

    let e = BagReader::open(dir.join("truncated_mid_chunk.mcap"))
        .err()
        .unwrap();
    one_line(&e, "truncated_mid_chunk.mcap");
    let r = BagReader::open_with(dir.join("truncated_mid_chunk.mcap"), TOLERANT).unwrap();
    assert_eq!(r.message_count(), 40);
    assert_eq!(r.damage().len(), 1, "{:?}", r.damage());
    let got = read_all(&dir.join("truncated_mid_chunk.mcap"), TOLERANT);
    assert_eq!(got.len(), 40);

    // bad CRC: the summary is fine, but the data-section CRC fails when the file is opened
    // strictly, and the error names the chunk that fails its own CRC.
    let e = BagReader::open(dir.join("bad_crc.mcap")).err().unwrap();
    let chunk = bags::chunk_offsets(&bags::fixture_bad_crc())[1].0;
    let s = one_line(&e, "bad_crc.mcap");
    assert!(
        s.contains(&format!("at offset {chunk}: chunk: Chunk CRC failed")),
        "{s}"
    );
    assert!(
        s.contains("data section CRC mismatch") && s.contains("`recover`"),
        "{s}"
    );
    let r = BagReader::open_with(dir.join("bad_crc.mcap"), TOLERANT).unwrap();
    assert_eq!(r.message_count(), 40);
    let got = read_all(&dir.join("bad_crc.mcap"), TOLERANT);
    let seqs: Vec<u32> = got
        .iter()
        .map(|m| u32::from_le_bytes(m.data[20..24].try_into().unwrap()))
        .collect();
    assert_eq!(seqs, (0..20).chain(40..60).collect::<Vec<_>>());

    // recover salvages them into valid bags.
    let tmp = tempfile::tempdir().unwrap();
    for (name, n) in [("truncated_mid_chunk.mcap", 40), ("bad_crc.mcap", 40)] {
        let out = tmp.path().join(name.replace(".mcap", ""));
        let report = recover(dir.join(name), &out).unwrap();
        assert_eq!(report.messages, n);
        assert!(!report.damage.is_empty());
        assert_eq!(read_all(&out, ReadOptions::default()).len() as u64, n);
    }
}

#[test]
fn broken_fixtures_match_their_generators() {
    for (name, bytes) in bags::fixtures() {
        let path = bags::broken_dir().join(name);
        let stored =
            std::fs::read(&path).unwrap_or_else(|e| panic!("{path:?}: {e}; run the generator"));
        assert!(
            stored == bytes,
            "{name} differs from its generator: cargo test --release --test recording -- --ignored generate_broken_fixtures"
        );
        assert!(bytes.len() < 8 * 1024, "{name} is not small");
    }
}

/// Writes `bags/broken/` from the generators in `tests/common/bags.rs`.
#[test]
#[ignore = "regenerates bags/broken/"]
fn generate_broken_fixtures() {
    std::fs::create_dir_all(bags::broken_dir()).unwrap();
    for (name, bytes) in bags::fixtures() {
        std::fs::write(bags::broken_dir().join(name), bytes).unwrap();
    }
}

#[test]
fn drop_without_finish_leaves_a_readable_bag() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("dropped");
    {
        let mut w = BagWriter::create(&dir, WriterOptions::default()).unwrap();
        let id = w.add_topic(&bags::shaft_state()).unwrap();
        for seq in 0..100 {
            let t = T0 + seq as u64;
            w.write(id, t, t, &bags::payload(0, seq, t)).unwrap();
        }
    }
    assert_eq!(read_all(&dir, ReadOptions::default()).len(), 100);
    // An empty bag is valid too.
    let empty = tmp.path().join("empty");
    BagWriter::create(&empty, WriterOptions::default())
        .unwrap()
        .finish()
        .unwrap();
    let r = BagReader::open(&empty).unwrap();
    assert_eq!(r.message_count(), 0);
    assert_eq!(r.messages().count(), 0);
}

#[test]
fn writer_rejects_bad_input_with_clear_errors() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("bad");
    let mut w = BagWriter::create(&dir, WriterOptions::default()).unwrap();
    let id = w.add_topic(&bags::shaft_state()).unwrap();
    let e = w.write(id, T0, T0, &[1, 2, 3]).unwrap_err().to_string();
    assert!(
        e.contains("encapsulation header") && e.contains("bad_0.mcap"),
        "{e}"
    );
    let mut other = bags::shaft_state();
    other.type_name = "other/msg/Type".into();
    assert!(w.add_topic(&other).is_err());
    let mut other = bags::counter("/x");
    other.type_name = bags::shaft_state().type_name;
    assert!(w
        .add_topic(&other)
        .unwrap_err()
        .to_string()
        .contains("another schema text"));
    w.finish().unwrap();
    let e = BagWriter::create(&dir, WriterOptions::default())
        .err()
        .unwrap();
    assert!(e.to_string().contains("not empty"), "{e}");
}

/// A message as read: topic, times, sequence and payload.
type Record = (String, u64, u64, u32, Vec<u8>);

fn record(m: &gearnoise::recording::BagMessage) -> Record {
    let t = &m.topic.topic;
    (
        t.clone(),
        m.log_time,
        m.publish_time,
        m.sequence,
        m.data.clone(),
    )
}

/// Opens and reads `path` strictly and tolerantly; errors are fine, panics are not, and
/// every message read as valid is one of `genuine` (the messages of the undamaged file):
/// a damaged file never yields a corrupt message as a good one. Returns how many were read.
fn read_any(path: &Path, genuine: &std::collections::HashSet<Record>) -> usize {
    let mut n = 0;
    for options in [ReadOptions::default(), TOLERANT] {
        if let Ok(r) = BagReader::open_with(path, options) {
            for m in r.messages() {
                match m {
                    Ok(m) => {
                        assert!(
                            genuine.contains(&record(&m)),
                            "{options:?}: a corrupt message read as valid: {} at {} ns",
                            m.topic.topic,
                            m.log_time
                        );
                        n += 1;
                    }
                    Err(e) => {
                        assert!(!e.to_string().contains('\n'));
                        break;
                    }
                }
            }
        }
    }
    n
}

#[test]
fn every_truncation_and_byte_flip_is_an_error_not_a_panic() {
    let tmp = tempfile::tempdir().unwrap();
    let valid = [
        bags::fixture_bad_crc(),
        std::fs::read(bags::broken_dir().join("truncated_mid_chunk.mcap")).unwrap(),
    ];
    let mut k = 0;
    // A fresh file per case: rewriting one truncated file makes ext4 flush it on every close.
    let mut check = |bytes: &[u8], genuine: &std::collections::HashSet<Record>| {
        let path = tmp.path().join(format!("fuzz{k}.mcap"));
        k += 1;
        std::fs::write(&path, bytes).unwrap();
        let n = read_any(&path, genuine);
        std::fs::remove_file(&path).unwrap();
        n
    };
    let mut read = 0;
    for bytes in &valid {
        let path = tmp.path().join("genuine.mcap");
        std::fs::write(&path, bytes).unwrap();
        let genuine: std::collections::HashSet<Record> = BagReader::open_with(&path, TOLERANT)
            .unwrap()
            .messages()
            .map_while(|m| m.ok())
            .map(|m| record(&m))
            .collect();
        assert!(genuine.len() >= 40, "{} genuine messages", genuine.len());
        for len in 0..bytes.len() {
            read += check(&bytes[..len], &genuine);
        }
        for i in 0..bytes.len() {
            let mut b = bytes.clone();
            b[i] ^= 0xff;
            read += check(&b, &genuine);
        }
    }
    // The mutants are read, not just rejected: most cut or flipped files still give
    // their undamaged messages.
    assert!(read > 100_000, "{read} messages read from all mutants");
}
