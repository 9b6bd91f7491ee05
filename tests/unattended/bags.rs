//! Hostile or damaged bags and bag directories: recover, an interrupted demo,
//! metadata.yaml minors, recorded parameters through other tools.

use super::*;

/// `recover` does not pass on a metadata record the data CRC no longer
/// vouches for: one flipped byte in the recorded `inertia.pinion.mass_kg`
/// (0.32 → 0.38) is dropped with the record, and said so; a replay of the
/// recovered bag does not run on the damaged value but on the
/// `/gearnoise/parameters` message, whose chunk CRC vouches for it.
#[test]
fn recover_drops_metadata_records_a_failed_crc_leaves_unverified() {
    let tmp = tempfile::tempdir().unwrap();
    let bag = tmp.path().join("flipped");
    std::fs::create_dir(&bag).unwrap();
    let mut bytes = std::fs::read("bags/runup/runup_0.mcap").unwrap();
    // The '2' of the value "0.32" after the name and its 4-byte length (byte
    // 1745 when the issue was filed; the record has grown since).
    let name = b"inertia.pinion.mass_kg";
    let at = bytes.windows(name.len()).position(|w| w == name).unwrap() + name.len() + 4 + 3;
    let text = String::from_utf8_lossy(&bytes[at - 40..at + 10]).into_owned();
    assert!(text.contains("inertia.pinion.mass_kg"), "{text}");
    assert_eq!(bytes[at], b'2');
    bytes[at] = b'8';
    std::fs::write(bag.join("runup_0.mcap"), bytes).unwrap();
    std::fs::copy("bags/runup/metadata.yaml", bag.join("metadata.yaml")).unwrap();
    let rec = tmp.path().join("rec");
    let o = run_within(&["recover", s(&bag), "-o", s(&rec)], 30).unwrap();
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{out}");
    assert!(
        out.contains("`gearnoise/parameters`") && out.contains("dropped"),
        "{out}"
    );
    assert!(BagReader::open(&rec)
        .unwrap()
        .metadata_record(gearnoise::session::recorded_params::PARAMETERS_RECORD)
        .is_none());
    let replayed = tmp.path().join("replayed");
    let o = run_within(&["replay", s(&rec), "-o", s(&replayed)], 30).unwrap();
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{out}");
    assert!(
        out.contains("from its /gearnoise/parameters topic"),
        "{out}"
    );
    let mut p = gearnoise::config::ParamSet::nasa_glenn();
    assert!(gearnoise::session::recorded_params::apply_recorded_from(&mut p, &rec).unwrap());
    assert_eq!(p.f64("inertia.pinion.mass_kg"), 0.32);
}

/// SIGINT and SIGTERM end a long `demo` (no DDS) with a finished bag: footer,
/// summary and metadata.yaml, read whole by the independent Python readers.
#[test]
fn an_interrupted_demo_leaves_a_finished_bag() {
    use std::process::{Command, Stdio};
    use std::time::{Duration, Instant};
    let tmp = tempfile::tempdir().unwrap();
    for signal in ["INT", "TERM"] {
        let out = tmp.path().join(format!("demo_{signal}"));
        let mut child = Command::new(env!("CARGO_BIN_EXE_gearnoise"))
            .args(["demo", "--seconds", "3600", "--out", s(&out)])
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        // Until the recording has flushed its first chunks.
        let file = out.join(format!("demo_{signal}_0.mcap"));
        let deadline = Instant::now() + Duration::from_secs(60);
        while std::fs::metadata(&file).map_or(0, |m| m.len()) < 100_000 {
            assert!(Instant::now() < deadline, "no recording after 60 s");
            std::thread::sleep(Duration::from_millis(100));
        }
        let kill = Command::new("kill")
            .args([format!("-{signal}"), child.id().to_string()])
            .status()
            .unwrap();
        assert!(kill.success());
        let deadline = Instant::now() + Duration::from_secs(60);
        while child.try_wait().unwrap().is_none() {
            assert!(
                Instant::now() < deadline,
                "demo did not stop on SIG{signal}"
            );
            std::thread::sleep(Duration::from_millis(50));
        }
        let o = child.wait_with_output().unwrap();
        let text = String::from_utf8_lossy(&o.stdout);
        assert!(
            o.status.success(),
            "SIG{signal}: {text} {}",
            String::from_utf8_lossy(&o.stderr)
        );
        assert!(text.contains("interrupted"), "{text}");
        assert!(out.join("metadata.yaml").is_file());
        // The strict reader checks the footer and summary; then the Python readers.
        let strict = gearnoise::recording::BagReader::open(&out).unwrap();
        let n = strict.message_count();
        assert!(n > 0);
        let m = common::python::run_script("read_mcap.py", &[&file]);
        let counted: u64 = m["counts"]
            .as_object()
            .unwrap()
            .values()
            .map(|v| v.as_u64().unwrap())
            .sum();
        assert_eq!(counted, n, "{m}");
        let r = common::python::run_script("read_rosbags.py", &[&out]);
        let counted: u64 = r["reader_counts"]
            .as_object()
            .unwrap()
            .values()
            .map(|v| v.as_u64().unwrap())
            .sum();
        assert_eq!(counted, n, "{r}");
    }
}

/// A copy of `bags/runup` at `dst` whose metadata.yaml is passed through `edit`.
fn runup_with_metadata(dst: &Path, edit: impl Fn(&str) -> String) {
    std::fs::create_dir(dst).unwrap();
    std::fs::copy("bags/runup/runup_0.mcap", dst.join("runup_0.mcap")).unwrap();
    let meta = std::fs::read_to_string("bags/runup/metadata.yaml").unwrap();
    std::fs::write(dst.join("metadata.yaml"), edit(&meta)).unwrap();
}

/// metadata.yaml values gearnoise cannot stand behind are refused, a failed
/// reindex leaves no temporary file, and a recovery that salvages nothing is
/// an error, not an empty bag.
#[test]
fn bag_directory_minors() {
    let tmp = tempfile::tempdir().unwrap();
    for (name, from, to, needle) in [
        ("v99", "version: 8", "version: 99", "accepted 1 to 9"),
        (
            "sqlite",
            "storage_identifier: mcap",
            "storage_identifier: sqlite3",
            "accepted `mcap`",
        ),
    ] {
        let bag = tmp.path().join(name);
        runup_with_metadata(&bag, |m| m.replacen(from, to, 1));
        let out = tmp.path().join(format!("{name}.out"));
        refused_within(
            &["replay", s(&bag), "-o", s(&out)],
            30,
            &["metadata.yaml", needle],
        );
    }
    let bag = tmp.path().join("dir_meta");
    std::fs::create_dir(&bag).unwrap();
    std::fs::copy("bags/runup/runup_0.mcap", bag.join("runup_0.mcap")).unwrap();
    std::fs::create_dir(bag.join("metadata.yaml")).unwrap();
    refused_within(&["reindex", s(&bag)], 30, &["metadata.yaml"]);
    assert!(
        !bag.join("metadata.yaml.tmp").exists(),
        "reindex left metadata.yaml.tmp"
    );
    // Only the magic and the header record survive: nothing to salvage.
    let cut = tmp.path().join("cut.mcap");
    let bytes = std::fs::read("bags/runup/runup_0.mcap").unwrap();
    std::fs::write(&cut, &bytes[..60]).unwrap();
    let rec = tmp.path().join("rec");
    refused_within(
        &["recover", s(&cut), "-o", s(&rec)],
        30,
        &["nothing salvageable"],
    );
    assert!(!rec.exists());
}

/// The recorded parameters are also kept in metadata.yaml's custom_data: a
/// bag that lost its MCAP metadata record (simulated here: rosbags-convert
/// 0.11 drops custom_data as well, see the report) replays on its own
/// parameters from custom_data and says so; with both, the MCAP record wins.
#[test]
fn recorded_parameters_survive_in_custom_data() {
    let tmp = tempfile::tempdir().unwrap();
    let a = tmp.path().join("a");
    std::fs::create_dir(&a).unwrap();
    let bag = a.join("run");
    with_edited_parameters(Path::new("bags/runup"), &bag, |r| {
        r.insert("inertia.pinion.mass_kg".into(), "0.5".into());
    });
    let meta = std::fs::read_to_string(bag.join("metadata.yaml")).unwrap();
    assert!(
        meta.contains("gearnoise/parameters/inertia.pinion.mass_kg: '0.5'")
            || meta.contains("gearnoise/parameters/inertia.pinion.mass_kg: \"0.5\"")
            || meta.contains("gearnoise/parameters/inertia.pinion.mass_kg: 0.5"),
        "{meta}"
    );
    // The same messages without the MCAP record, under the old metadata.yaml.
    let b = tmp.path().join("b");
    std::fs::create_dir(&b).unwrap();
    let stripped = b.join("run");
    edited_bag(
        &bag,
        &stripped,
        |t| t.to_owned(),
        |m| Some((m.log_time, m.data.clone())),
    );
    std::fs::write(stripped.join("metadata.yaml"), &meta).unwrap();
    let reader = BagReader::open(&stripped).unwrap();
    assert!(reader
        .metadata_record(gearnoise::session::recorded_params::PARAMETERS_RECORD)
        .is_none());
    let mut outputs = Vec::new();
    for (input, source) in [(&bag, "MCAP metadata record"), (&stripped, "custom_data")] {
        let out = tmp.path().join(format!("out_{}", outputs.len()));
        let o = run_within(&["replay", s(input), "-o", s(&out)], 60).unwrap();
        let text = String::from_utf8_lossy(&o.stdout);
        assert!(o.status.success(), "{text}");
        assert!(
            text.contains("parameters: as recorded in the bag, from") && text.contains(source),
            "{text}"
        );
        let r = BagReader::open(&out).unwrap();
        let vib: Vec<Vec<u8>> = r
            .messages()
            .map(|m| m.unwrap())
            .filter(|m| m.topic.topic == "/gearnoise/vibration")
            .map(|m| m.data)
            .collect();
        outputs.push(vib);
    }
    assert!(!outputs[0].is_empty());
    assert_eq!(
        outputs[0], outputs[1],
        "custom_data replay differs from the MCAP-record replay"
    );
    // And on 0.5 kg, not the preset: the preset's outputs differ.
    let out = tmp.path().join("preset");
    let o = run_within(
        &[
            "replay",
            s(&stripped),
            "-o",
            s(&out),
            "--no-recorded-parameters",
        ],
        60,
    )
    .unwrap();
    assert!(o.status.success());
    let preset: Vec<Vec<u8>> = BagReader::open(&out)
        .unwrap()
        .messages()
        .map(|m| m.unwrap())
        .filter(|m| m.topic.topic == "/gearnoise/vibration")
        .map(|m| m.data)
        .collect();
    assert_ne!(preset, outputs[1]);
}

/// A bag channel whose topic is empty is refused with an error naming the
/// input file and the channel (its type), not the output file replay writes.
#[test]
fn an_empty_channel_topic_is_reported_against_the_input() {
    let tmp = tempfile::tempdir().unwrap();
    let bag = tmp.path().join("empty_topic.mcap");
    with_renamed_topics(Path::new("bags/runup"), &bag, |t| {
        if t == "/drive/shaft_state" {
            String::new()
        } else {
            t.to_owned()
        }
    });
    let out = tmp.path().join("out");
    let err = refused_within(
        &["replay", s(&bag), "-o", s(&out)],
        30,
        &["empty_topic.mcap", "ShaftState", "empty topic"],
    );
    assert!(!err.contains(s(&out)), "{err}");
}

/// The vibration payloads of the bag at `bag`.
fn vibration_payloads(bag: &Path) -> Vec<Vec<u8>> {
    BagReader::open(bag)
        .unwrap()
        .messages()
        .map(|m| m.unwrap())
        .filter(|m| m.topic.topic == "/gearnoise/vibration")
        .map(|m| m.data)
        .collect()
}

/// A real `rosbags-convert` (0.11.9, mcap → mcap) drops the MCAP metadata
/// records and custom_data, but keeps the `/gearnoise/parameters` message: a
/// bag recorded on inertia.pinion.mass_kg = 0.5 replays after conversion on
/// its own parameters, to the same vibration payloads as the original, and
/// says it took them from the topic.
#[test]
fn recorded_parameters_survive_rosbags_convert() {
    let tmp = tempfile::tempdir().unwrap();
    let bag = tmp.path().join("run");
    let o = run_within(
        &[
            "demo",
            "--seconds",
            "0.3",
            "--inputs-only",
            "--set",
            "inertia.pinion.mass_kg=0.5",
            "--out",
            s(&bag),
        ],
        60,
    )
    .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let converted = tmp.path().join("converted");
    let o = std::process::Command::new(common::python::python())
        .args([
            "-m",
            "rosbags.convert",
            "--src",
            s(&bag),
            "--dst",
            s(&converted),
        ])
        .args(["--dst-storage", "mcap"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // What the converter dropped and kept.
    let reader = BagReader::open(&converted).unwrap();
    let record = gearnoise::session::recorded_params::PARAMETERS_RECORD;
    assert!(reader.metadata_record(record).is_none());
    assert!(reader.metadata().unwrap().custom_data.is_empty());
    let topic = gearnoise::session::recorded_params::PARAMETERS_TOPIC;
    assert!(reader.topics().iter().any(|t| t.topic == topic));
    let mut outputs = Vec::new();
    for (input, source) in [
        (&bag, "its MCAP metadata record"),
        (&converted, "its /gearnoise/parameters topic"),
    ] {
        let out = tmp.path().join(format!("out_{}", outputs.len()));
        let o = run_within(&["replay", s(input), "-o", s(&out)], 60).unwrap();
        let text = String::from_utf8_lossy(&o.stdout);
        assert!(o.status.success(), "{text}");
        assert!(
            text.contains(&format!(
                "parameters: as recorded in the bag, from {source}"
            )),
            "{text}"
        );
        outputs.push(vibration_payloads(&out));
    }
    assert!(!outputs[0].is_empty());
    assert!(
        outputs[0] == outputs[1],
        "the converted bag replays differently"
    );
    // And on 0.5 kg, not the preset.
    let out = tmp.path().join("preset");
    let args = [
        "replay",
        s(&converted),
        "-o",
        s(&out),
        "--no-recorded-parameters",
    ];
    assert!(run_within(&args, 60).unwrap().status.success());
    assert!(vibration_payloads(&out) != outputs[1]);
}
