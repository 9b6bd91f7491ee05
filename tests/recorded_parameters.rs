//! The parameter set a session ran with, kept in its bag (metadata record
//! `gearnoise/parameters`, and the `/gearnoise/parameters` topic): it reads
//! back to the same set, survives a crash and `recover`, and a damaged or
//! foreign record is refused with the bag and the parameter named.

use std::collections::BTreeMap;
use std::path::Path;

use gearnoise::config::ParamSet;
use gearnoise::recording::{recover, BagReader, BagWriter, ReadOptions, TopicSpec, WriterOptions};
use gearnoise::session::record::writer_options;
use gearnoise::session::recorded_params::{apply_recorded_from, recorded_node, PARAMETERS_RECORD};

/// A bag at `dir` with one topic, `messages` messages of 500 bytes 0.1 s apart
/// in uncompressed chunks closed every 0.5 s, and the given writer options.
fn write_bag(dir: &Path, mut options: WriterOptions, messages: u64) {
    options.flush_interval = std::time::Duration::from_millis(500);
    options.compress = false;
    let mut w = BagWriter::create(dir, options).unwrap();
    let topic = w
        .add_topic(&TopicSpec {
            topic: "/drive/shaft_state".into(),
            type_name: "gearnoise_msgs/msg/ShaftState".into(),
            schema_text: "float64 speed_rpm\n".into(),
            qos_profiles: String::new(),
        })
        .unwrap();
    for k in 0..messages {
        let t = k * 100_000_000;
        let mut payload = vec![0, 1, 0, 0];
        payload.resize(500, k as u8);
        w.write(topic, t, t, &payload).unwrap();
    }
    w.finish().unwrap();
}

/// A parameter set far from the defaults in every kind of value.
fn unusual() -> ParamSet {
    let mut p = ParamSet::nasa_glenn();
    for s in [
        "bearings.pinion.kx_mn_per_m=30.000000000000004",
        "analysis.max_step_us=12.5",
        "analysis.freeze=[stiffness, friction]",
        "analysis.contact_loss=true",
        "gear.pinion.teeth=31",
        "undulation.pinion.phases_rad=[0.1, 2.5, 1e-7]",
        "friction.model=xu_ehl",
        "node.joint_name=\"shaft: 1 #a\"",
    ] {
        p.apply_set(s).unwrap();
    }
    p
}

#[test]
fn the_recorded_set_reads_back_exactly_from_the_summary_and_after_a_crash() {
    let tmp = tempfile::tempdir().unwrap();
    let recorded = unusual();
    let bag = tmp.path().join("bag");
    write_bag(
        &bag,
        writer_options(&recorded, Some("/rig/gearnoise")).unwrap(),
        30,
    );
    let mut p = ParamSet::nasa_glenn();
    assert!(apply_recorded_from(&mut p, &bag).unwrap());
    assert_eq!(p, recorded);
    // The live node's name rides along (it is no parameter).
    let reader = BagReader::open(&bag).unwrap();
    assert_eq!(recorded_node(&reader).as_deref(), Some("/rig/gearnoise"));
    // The record is the first thing after the header: cut the file mid-way
    // (no summary, no footer) and it is still there, and `recover` keeps it.
    let file = bag.join("bag_0.mcap");
    let bytes = std::fs::read(&file).unwrap();
    std::fs::write(&file, &bytes[..bytes.len() / 2]).unwrap();
    let damaged = BagReader::open_with(&file, ReadOptions { tolerant: true }).unwrap();
    assert!(!damaged.damage().is_empty());
    assert!(damaged.metadata_record(PARAMETERS_RECORD).is_some());
    let salvaged = tmp.path().join("salvaged");
    let report = recover(&file, &salvaged).unwrap();
    assert!(report.messages > 0 && report.messages < 30, "{report:?}");
    let mut q = ParamSet::nasa_glenn();
    assert!(apply_recorded_from(&mut q, &salvaged).unwrap());
    assert_eq!(q, recorded);
    // A bag without the record leaves the parameters alone.
    let plain = tmp.path().join("plain");
    write_bag(&plain, WriterOptions::default(), 3);
    let mut r = ParamSet::nasa_glenn();
    assert!(!apply_recorded_from(&mut r, &plain).unwrap());
    assert_eq!(r, ParamSet::nasa_glenn());
}

#[test]
fn a_foreign_or_damaged_record_is_refused_naming_the_bag_and_the_parameter() {
    let tmp = tempfile::tempdir().unwrap();
    let record = |pairs: &[(&str, &str)]| WriterOptions {
        metadata_records: vec![(
            PARAMETERS_RECORD.to_string(),
            pairs
                .iter()
                .map(|(k, v)| (k.to_string(), v.to_string()))
                .collect::<BTreeMap<_, _>>(),
        )],
        ..WriterOptions::default()
    };
    let cases = [
        (
            "future",
            record(&[("format_version", "2")]),
            "format_version Some(\"2\"), accepted: \"1\"",
        ),
        ("unversioned", record(&[]), "format_version None"),
        (
            "out_of_range",
            record(&[("format_version", "1"), ("analysis.max_step_us", "0")]),
            "analysis.max_step_us",
        ),
        (
            "unknown",
            record(&[("format_version", "1"), ("gear.pinion.colour", "red")]),
            "gear.pinion.colour",
        ),
    ];
    for (name, options, needle) in cases {
        let bag = tmp.path().join(name);
        write_bag(&bag, options, 2);
        let mut p = ParamSet::nasa_glenn();
        let err = apply_recorded_from(&mut p, &bag).unwrap_err().to_string();
        assert!(err.contains(needle), "{name}: {err}");
        assert!(err.contains(name), "{name}: the bag is not named: {err}");
        assert!(err.contains("--no-recorded-parameters"), "{name}: {err}");
        assert_eq!(err.lines().count(), 1, "{err}");
        // The command: the same line, exit code 2, no output bag.
        let out = tmp.path().join(format!("{name}_replayed"));
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_gearnoise"))
            .args(["replay", bag.to_str().unwrap(), "-o", out.to_str().unwrap()])
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{stderr}");
        assert_eq!(stderr.trim_end().lines().count(), 1, "{stderr}");
        assert!(stderr.contains(needle), "{stderr}");
        assert!(!out.exists(), "{name}: a bag was started");
    }
}

/// The `/gearnoise/parameters` copy alone (no metadata record, no
/// custom_data) reads back to the same set and node; it opens the file, at
/// the first message's log time. A text that is no YAML map of strings, or
/// too long, is a one-line error naming the topic.
#[test]
fn the_parameters_topic_alone_reads_back_and_bad_text_is_refused() {
    use gearnoise::ros::{to_cdr_payload, StringMsg};
    use gearnoise::session::recorded_params::{parameters_message, parameters_record};
    let tmp = tempfile::tempdir().unwrap();
    let recorded = unusual();
    let (_, record) = parameters_record(&recorded, Some("/rig/gearnoise"));
    let (spec, payload) = parameters_message(&record).unwrap();
    let with_message = |payload: Vec<u8>| WriterOptions {
        opening_messages: vec![(spec.clone(), payload)],
        ..WriterOptions::default()
    };
    let bag = tmp.path().join("topic_only");
    write_bag(&bag, with_message(payload), 5);
    let reader = BagReader::open(&bag).unwrap();
    assert!(reader.metadata_record(PARAMETERS_RECORD).is_none());
    assert!(reader.metadata().unwrap().custom_data.is_empty());
    let first = reader.messages().next().unwrap().unwrap();
    assert_eq!(
        (first.topic.topic.as_str(), first.log_time),
        ("/gearnoise/parameters", 0)
    );
    let mut p = ParamSet::nasa_glenn();
    assert!(apply_recorded_from(&mut p, &bag).unwrap());
    assert_eq!(p, recorded);
    assert_eq!(recorded_node(&reader).as_deref(), Some("/rig/gearnoise"));
    let long = format!("a: '{}'", "x".repeat(1 << 20));
    let deep = format!("a: {}", "[".repeat(100_000));
    for (name, text) in [
        ("list", "[1, 2]"),
        ("nested", "format_version: '1'\nnode: [a]"),
        ("broken", "format_version: '1'\nx: {"),
        ("long", long.as_str()),
        ("deep", deep.as_str()),
    ] {
        let bag = tmp.path().join(name);
        let payload = to_cdr_payload(&StringMsg { data: text.into() }).unwrap();
        write_bag(&bag, with_message(payload), 2);
        let mut p = ParamSet::nasa_glenn();
        let err = apply_recorded_from(&mut p, &bag).unwrap_err().to_string();
        assert!(err.contains("/gearnoise/parameters"), "{name}: {err}");
        assert!(err.contains(name), "{name}: the bag is not named: {err}");
        assert_eq!(err.lines().count(), 1, "{name}: {err}");
        assert!(err.len() < 400, "{name}: {err}");
    }
}
