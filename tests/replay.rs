//! Offline replay and the demo's recording: determinism (two replays, and a
//! replay of a recorded session, give the same message bytes), independent
//! readers, what-if overrides, the run-up fixtures, and bad input.

mod common;

use std::collections::BTreeMap;
use std::path::Path;
use std::process::{Command, Output};

use common::bags::edited_runup;
use common::python::run_script;
use gearnoise::recording::BagReader;
use gearnoise::ros::{from_cdr_payload, HarmonicSpl, VibrationBlock};
use gearnoise::session::recorded_params::PARAMETERS_RECORD;

fn gearnoise(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_gearnoise"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("gearnoise runs")
}

fn ok(args: &[&str]) -> String {
    let out = gearnoise(args);
    assert!(
        out.status.success(),
        "gearnoise {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

/// Every message of a bag as (topic, log time, publish time, payload), in log-time order.
type Rows = Vec<(String, u64, u64, Vec<u8>)>;

fn rows(path: &Path) -> Rows {
    BagReader::open(path)
        .unwrap()
        .messages()
        .map(|m| {
            let m = m.unwrap();
            (m.topic.topic.clone(), m.log_time, m.publish_time, m.data)
        })
        .collect()
}

fn on_topic(rows: &Rows, topic: &str) -> Rows {
    rows.iter().filter(|r| r.0 == topic).cloned().collect()
}

fn counts(rows: &Rows) -> BTreeMap<String, u64> {
    let mut c = BTreeMap::new();
    for r in rows {
        *c.entry(r.0.clone()).or_insert(0) += 1;
    }
    c
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn replaying_the_demo_recording_reproduces_its_outputs_bit_for_bit() {
    let tmp = tempfile::tempdir().unwrap();
    let (demo, r1, r2) = (
        tmp.path().join("demo"),
        tmp.path().join("r1"),
        tmp.path().join("r2"),
    );
    let text = ok(&["demo", "--seconds", "1.5", "--out", s(&demo)]);
    assert!(text.contains("bag: "), "{text}");
    ok(&["replay", s(&demo), "-o", s(&r1)]);
    // From the single .mcap file too.
    let file = demo.join("demo_0.mcap");
    ok(&["replay", s(&file), "-o", s(&r2)]);
    let (d, a, b) = (rows(&demo), rows(&r1), rows(&r2));
    assert_eq!(a, b, "two replays differ");
    assert_eq!(d, a, "replay differs from the recorded session");
    let c = counts(&d);
    assert_eq!(c["/gearnoise/vibration"], 150, "{c:?}");
    assert!(c["/gearnoise/harmonics"] >= 5, "{c:?}");
    assert_eq!(c["/drive/shaft_state"], 151, "{c:?}");
    assert_eq!(c["/gear/surface_profile"], 1, "{c:?}");
    // The outputs decode and are contiguous 10 ms blocks of 512 samples.
    let blocks: Vec<VibrationBlock> = on_topic(&d, "/gearnoise/vibration")
        .iter()
        .map(|r| from_cdr_payload(&r.3).unwrap())
        .collect();
    for w in blocks.windows(2) {
        let dt = w[1].header.stamp.as_nanos() - w[0].header.stamp.as_nanos();
        assert_eq!(dt, 10_000_000);
        assert_eq!(w[1].accel_px.len(), 512);
        assert!(w[1].mesh_phase > w[0].mesh_phase);
    }
    let h: HarmonicSpl = from_cdr_payload(&on_topic(&d, "/gearnoise/harmonics")[0].3).unwrap();
    assert_eq!(h.harmonics.len(), 5);
    assert!(h.harmonics.iter().all(|l| l.spl_px_db.is_finite()));
}

#[test]
fn a_replay_runs_on_the_parameters_the_run_was_recorded_with() {
    let tmp = tempfile::tempdir().unwrap();
    let run = tmp.path().join("run");
    // A run on a configuration of its own: 25.6 kHz, a stiffer pinion bearing.
    ok(&[
        "demo",
        "--seconds",
        "0.3",
        "--config",
        "bags/runup.yaml",
        "--set",
        "bearings.pinion.kx_mn_per_m=30",
        "--out",
        s(&run),
    ]);
    // Replayed with no configuration given: the same outputs, bit for bit.
    let again = tmp.path().join("again");
    let text = ok(&["replay", s(&run), "-o", s(&again)]);
    assert!(
        text.contains("parameters: as recorded in the bag"),
        "{text}"
    );
    let (recorded, replayed) = (rows(&run), rows(&again));
    assert_eq!(
        recorded, replayed,
        "replay on the recorded parameters differs"
    );
    // Told to ignore them, it runs the preset (51.2 kHz) and says so; --set
    // still overrides the recorded ones.
    let preset = tmp.path().join("preset");
    let text = ok(&[
        "replay",
        s(&run),
        "-o",
        s(&preset),
        "--no-recorded-parameters",
    ]);
    assert!(text.contains("the recorded ones ignored"), "{text}");
    let first = |rows: &Rows| -> VibrationBlock {
        from_cdr_payload(&on_topic(rows, "/gearnoise/vibration")[0].3).unwrap()
    };
    assert_eq!(first(&recorded).sample_rate_hz, 25_600.0);
    assert_eq!(first(&rows(&preset)).sample_rate_hz, 51_200.0);
    let over = tmp.path().join("over");
    ok(&[
        "replay",
        s(&run),
        "-o",
        s(&over),
        "--set",
        "bearings.pinion.kx_mn_per_m=23",
    ]);
    let o = first(&rows(&over));
    assert_eq!(o.sample_rate_hz, 25_600.0);
    assert_ne!(o.accel_px, first(&recorded).accel_px);
    // `params --bag` prints them as a parameter file: as --config over the
    // preset, it reproduces the run too.
    let yaml = ok(&["params", "--bag", s(&run)]);
    assert!(yaml.contains("kx_mn_per_m: 30.0"), "{yaml}");
    let config = tmp.path().join("recorded.yaml");
    std::fs::write(&config, &yaml).unwrap();
    let from_file = tmp.path().join("from_file");
    ok(&[
        "replay",
        s(&run),
        "-o",
        s(&from_file),
        "--no-recorded-parameters",
        "--config",
        s(&config),
    ]);
    assert_eq!(
        rows(&from_file),
        recorded,
        "the printed parameter file differs"
    );
    // A bag made elsewhere holds none: one line, exit code 2.
    let (_dir, elsewhere) = tmp_bag_without_parameters();
    let o = gearnoise(&["params", "--bag", s(&elsewhere)]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("holds no recorded parameters"), "{err}");
}

#[test]
fn independent_readers_decode_every_message_of_a_replayed_bag() {
    let tmp = tempfile::tempdir().unwrap();
    let (demo, out) = (tmp.path().join("demo"), tmp.path().join("out"));
    ok(&["demo", "--seconds", "0.6", "--out", s(&demo)]);
    ok(&["replay", s(&demo), "-o", s(&out)]);
    for bag in [&demo, &out] {
        let want = serde_json::to_value(counts(&rows(bag))).unwrap();
        let file = std::fs::read_dir(bag)
            .unwrap()
            .map(|e| e.unwrap().path())
            .find(|p| p.extension().is_some_and(|e| e == "mcap"))
            .unwrap();
        let m = run_script("read_mcap.py", &[&file]);
        assert_eq!(
            m["counts"], want,
            "mcap + mcap-ros2-support on {file:?}: {m}"
        );
        let first = &m["first"]["/gearnoise/vibration"];
        assert_eq!(first["accel_px"].as_array().unwrap().len(), 512);
        // The parameters the run was made with, every one as `--set` takes it.
        let recorded = &m["metadata"]["gearnoise/parameters"]["values"];
        assert_eq!(recorded["format_version"], "1", "{m}");
        let mut p = gearnoise::config::ParamSet::preset("nasa-glenn").unwrap();
        p.apply_set("gear.pinion.teeth=31").unwrap();
        for (name, value) in recorded.as_object().unwrap() {
            if name != "format_version" {
                p.apply_set(&format!("{name}={}", value.as_str().unwrap()))
                    .unwrap();
            }
        }
        assert_eq!(p, gearnoise::config::ParamSet::nasa_glenn(), "{recorded}");
        for path in [bag.as_path(), file.as_path()] {
            let r = run_script("read_rosbags.py", &[path]);
            assert_eq!(r["reader_counts"], want, "rosbags Reader on {path:?}: {r}");
            assert_eq!(r["any_counts"], want, "rosbags AnyReader on {path:?}: {r}");
        }
    }
}

#[test]
fn what_if_overrides_change_the_outputs_not_the_inputs() {
    let tmp = tempfile::tempdir().unwrap();
    let (base, stiff) = (tmp.path().join("base"), tmp.path().join("stiff"));
    ok(&[
        "replay",
        "bags/runup",
        "-o",
        s(&base),
        "--config",
        "bags/runup.yaml",
    ]);
    let text = ok(&[
        "replay",
        "bags/runup",
        "-o",
        s(&stiff),
        "--config",
        "bags/runup.yaml",
        "--set",
        "bearings.pinion.kx_mn_per_m=2000",
    ]);
    // The summary names what the what-if ran on, in the order applied.
    assert!(
        text.contains(
            "parameters: as recorded in the bag, from its MCAP metadata record, then --config bags/runup.yaml, \
             then --set bearings.pinion.kx_mn_per_m=2000"
        ),
        "{text}"
    );
    let (a, b) = (rows(&base), rows(&stiff));
    for topic in ["/drive/shaft_state", "/gear/surface_profile"] {
        assert_eq!(on_topic(&a, topic), on_topic(&b, topic), "{topic}");
    }
    let (va, vb) = (
        on_topic(&a, "/gearnoise/vibration"),
        on_topic(&b, "/gearnoise/vibration"),
    );
    assert_eq!(va.len(), vb.len());
    let differing = va.iter().zip(&vb).filter(|(x, y)| x.3 != y.3).count();
    assert!(differing > va.len() / 2, "only {differing} blocks changed");
}

/// Every harmonic level (L_px, L_py) of a bag, report after report.
fn levels(rows: &Rows) -> Vec<(f64, f64)> {
    on_topic(rows, "/gearnoise/harmonics")
        .iter()
        .flat_map(|r| from_cdr_payload::<HarmonicSpl>(&r.3).unwrap().harmonics)
        .map(|l| (l.spl_px_db, l.spl_py_db))
        .collect()
}

#[test]
fn a_coarser_grid_trades_a_stated_accuracy_for_replay_speed() {
    let tmp = tempfile::tempdir().unwrap();
    let replay = |name: &str, sets: &[&str]| {
        let out = tmp.path().join(name);
        let mut args = vec!["replay", "bags/runup", "-o", s(&out)];
        args.extend(["--config", "bags/runup.yaml"]);
        for set in sets {
            args.extend(["--set", set]);
        }
        ok(&args);
        rows(&out)
    };
    let fine = replay("fine", &[]);
    let coarse = replay(
        "coarse",
        &[
            "analysis.max_step_us=20",
            "analysis.steps_per_cycle=64",
            "analysis.integrator=rk4",
        ],
    );
    let (a, b) = (levels(&fine), levels(&coarse));
    assert_eq!(a.len(), 35);
    assert_eq!(a.len(), b.len());
    // (measured: 0.026 dB at most, against a 0.5 µs / 1024-step reference)
    let worst = a
        .iter()
        .zip(&b)
        .map(|(x, y)| (x.0 - y.0).abs().max((x.1 - y.1).abs()))
        .fold(0.0, f64::max);
    assert!(
        worst > 0.0 && worst < 0.1,
        "largest level change {worst} dB"
    );
    // Out of range: one line naming the parameter and what it accepts.
    let o = gearnoise(&[
        "replay",
        "bags/runup",
        "-o",
        s(&tmp.path().join("bad")),
        "--set",
        "analysis.max_step_us=0",
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(
        err.contains("analysis.max_step_us") && err.contains("[0.1, 1000]"),
        "{err}"
    );
}

#[test]
fn run_up_fixtures_match_their_generating_commands() {
    let tmp = tempfile::tempdir().unwrap();
    let (inputs, replayed) = (tmp.path().join("runup"), tmp.path().join("replayed"));
    ok(&[
        "demo",
        "--seconds",
        "1.0",
        "--config",
        "bags/runup.yaml",
        "--inputs-only",
        "--out",
        s(&inputs),
    ]);
    ok(&[
        "replay",
        s(&inputs),
        "-o",
        s(&replayed),
        "--config",
        "bags/runup.yaml",
    ]);
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("bags");
    assert!(
        rows(&root.join("runup")) == rows(&inputs),
        "bags/runup drifted: run bash bags/regenerate.sh"
    );
    assert!(
        rows(&root.join("runup_replayed")) == rows(&replayed),
        "bags/runup_replayed drifted: run bash bags/regenerate.sh"
    );
    // And the parameters they record (a new parameter changes the record).
    let parameters = |bag: &Path| {
        BagReader::open(bag)
            .unwrap()
            .metadata_record(PARAMETERS_RECORD)
            .cloned()
    };
    for (bag, fresh) in [("runup", &inputs), ("runup_replayed", &replayed)] {
        let committed = parameters(&root.join(bag));
        assert!(committed.is_some(), "bags/{bag} records no parameters");
        assert!(
            committed == parameters(fresh),
            "bags/{bag}'s parameters drifted: run bash bags/regenerate.sh"
        );
    }
    for bag in ["runup", "runup_replayed"] {
        let size: u64 = std::fs::read_dir(root.join(bag))
            .unwrap()
            .map(|e| e.unwrap().metadata().unwrap().len())
            .sum();
        assert!(size <= 2 << 20, "bags/{bag} is {size} bytes (> 2 MB)");
    }
    // The fixture is the run-up the issue describes.
    let r = rows(&root.join("runup"));
    let shaft: Vec<gearnoise::ros::ShaftState> = on_topic(&r, "/drive/shaft_state")
        .iter()
        .map(|m| from_cdr_payload(&m.3).unwrap())
        .collect();
    assert_eq!(shaft.first().unwrap().speed_rpm, 1000.0);
    assert!((shaft.last().unwrap().speed_rpm - 5000.0).abs() < 1e-9);
    let mut torques: Vec<f64> = shaft.iter().map(|m| m.torque_nm).collect();
    torques.dedup();
    assert_eq!(torques, vec![22.6, 45.2, 90.4]);
    assert_eq!(on_topic(&r, "/gear/surface_profile").len(), 1);
}

#[test]
fn bad_bags_give_one_line_errors_and_exit_code_2() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("bags/broken");
    let cases = [
        (root.join("not_mcap.mcap"), "not an MCAP file"),
        (root.join("truncated_mid_chunk.mcap"), "offset"),
        (root.join("unknown_schema_encoding.mcap"), "x-unknown"),
        (root.join("bad_crc.mcap"), "Chunk CRC failed"),
        (tmp.path().join("missing"), "no such bag"),
    ];
    for (input, needle) in cases {
        let o = gearnoise(&["replay", s(&input), "-o", s(&out)]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{input:?}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{input:?}: {err}");
        assert!(err.contains(needle), "{input:?}: {err}");
        assert!(
            err.contains(input.file_name().unwrap().to_str().unwrap()),
            "{err}"
        );
    }
    // recover salvages what can be salvaged; reindex rewrites metadata.yaml.
    let rec = tmp.path().join("rec");
    let text = ok(&[
        "recover",
        s(&root.join("truncated_mid_chunk.mcap")),
        "-o",
        s(&rec),
    ]);
    assert!(text.contains("recovered 40 messages"), "{text}");
    std::fs::remove_file(rec.join("metadata.yaml")).unwrap();
    let text = ok(&["reindex", s(&rec)]);
    assert!(text.contains("40 messages"), "{text}");
    assert!(rec.join("metadata.yaml").exists());
}

/// How a copy of the fixture is made: a name, the ShaftState schema edit, the
/// payload edit, and what the error must name.
type Case<'a> = (
    &'a str,
    &'a dyn Fn(&str) -> String,
    &'a dyn Fn(&gearnoise::recording::BagMessage) -> Option<Vec<u8>>,
    &'a [&'a str],
);

/// Bags replay cannot run on are refused with one line naming what is
/// wrong, and a replay that fails midway leaves no finished-looking bag.
#[test]
fn bags_replay_cannot_run_on_are_refused_and_leave_no_output() {
    let tmp = tempfile::tempdir().unwrap();
    let same = |t: &str| t.to_owned();
    let is_shaft =
        |m: &gearnoise::recording::BagMessage| m.topic.type_name.ends_with("/ShaftState");
    let swapped = |t: &str| {
        t.replacen("float64 speed_rpm", "float64 tmp_x", 1)
            .replacen("float64 torque_nm", "float64 speed_rpm", 1)
            .replacen("float64 tmp_x", "float64 torque_nm", 1)
    };
    let cases: [Case; 4] = [
        (
            "no_drive",
            &same,
            &|m| (!is_shaft(m)).then(|| m.data.clone()),
            &["no drive input", "ShaftState"],
        ),
        (
            "swapped",
            &swapped,
            &|m| Some(m.data.clone()),
            &["/drive/shaft_state", "torque_nm", "speed_rpm"],
        ),
        (
            "float32",
            &|t: &str| t.replacen("float64 speed_rpm", "float32 speed_rpm", 1),
            &|m| Some(m.data.clone()),
            &["float32 speed_rpm"],
        ),
        // Half-way through the run one ShaftState is cut short.
        (
            "bad_payload",
            &same,
            &|m| {
                let cut = is_shaft(m) && m.log_time % 1_000_000_000 == 500_000_000;
                Some(if cut {
                    m.data[..6].to_vec()
                } else {
                    m.data.clone()
                })
            },
            &["/drive/shaft_state", "log time"],
        ),
    ];
    for (name, schema, payload, needles) in cases {
        let bag = tmp.path().join(name);
        edited_runup(Path::new("bags/runup"), &bag, schema, payload);
        let out = tmp.path().join(format!("{name}.out"));
        let o = gearnoise(&["replay", s(&bag), "-o", s(&out)]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{name}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{name}: {err}");
        for n in needles {
            assert!(err.contains(n), "{name}: `{n}` in {err}");
        }
        assert!(!out.exists(), "{name}: a failed replay left {out:?}");
    }
    // An output directory that was there already is left alone.
    let bag = tmp.path().join("no_drive");
    let taken = tmp.path().join("taken");
    std::fs::create_dir(&taken).unwrap();
    std::fs::write(taken.join("keep.txt"), "mine").unwrap();
    let o = gearnoise(&["replay", "bags/runup", "-o", s(&taken)]);
    assert_eq!(o.status.code(), Some(2));
    assert!(taken.join("keep.txt").exists());
    assert!(bag.exists());
}

#[test]
fn the_replay_benchmark_reports_the_builds_and_their_time() {
    let text = ok(&[
        "bench",
        "--replay",
        "bags/runup",
        "--config",
        "bags/runup.yaml",
        "--set",
        "analysis.integrator=rk4",
    ]);
    // (The RK4 paths build propagators; the Taylor-series integrator none.)
    // "… 100 propagators built in X ms and 5 stage grids in Y ms of the wall time)"
    let after = |key: &str| -> f64 {
        let rest = &text[text.find(key).unwrap_or_else(|| panic!("{key}: {text}")) + key.len()..];
        rest.split_whitespace().next().unwrap().parse().unwrap()
    };
    assert!(text.contains("100 blocks"), "{text}");
    assert!(text.contains("100 propagators built in"), "{text}");
    assert!(text.contains("5 stage grids in"), "{text}");
    let (tables_ms, grids_ms) = (after("propagators built in "), after("stage grids in "));
    let wall_ms = 1e3 * after("recorded s in ");
    assert!(tables_ms > 0.0 && grids_ms > 0.0, "{text}");
    assert!(tables_ms + grids_ms < wall_ms, "{text}");
    assert!(
        text.contains("grid: analysis.steps_per_cycle = 256, analysis.max_step_us = 5\n"),
        "{text}"
    );
    // On a coarser grid the line says which grid ran.
    let coarse = ok(&[
        "bench",
        "--replay",
        "bags/runup",
        "--config",
        "bags/runup.yaml",
        "--set",
        "analysis.max_step_us=20",
        "--set",
        "analysis.steps_per_cycle=64",
        "--set",
        "analysis.integrator=rk4",
    ]);
    assert!(
        coarse.contains("integrator: analysis.integrator = rk4\n"),
        "{coarse}"
    );
    assert!(
        coarse.contains("grid: analysis.steps_per_cycle = 64, analysis.max_step_us = 20\n"),
        "{coarse}"
    );
    assert!(coarse.contains("100 propagators built in"), "{coarse}");
}

/// A bag written without a parameter record (as another recorder would):
/// one ShaftState message.
fn tmp_bag_without_parameters() -> (tempfile::TempDir, std::path::PathBuf) {
    use gearnoise::recording::{BagWriter, TopicSpec, WriterOptions};
    use gearnoise::ros::{ros2msg_schema, to_cdr_payload, ShaftState};
    let dir = tempfile::tempdir().unwrap();
    let bag = dir.path().join("elsewhere");
    let mut w = BagWriter::create(&bag, WriterOptions::default()).unwrap();
    let ty = "gearnoise_msgs/msg/ShaftState";
    let t = w
        .add_topic(&TopicSpec {
            topic: "/drive/shaft_state".into(),
            type_name: ty.into(),
            schema_text: ros2msg_schema(ty).unwrap(),
            qos_profiles: String::new(),
        })
        .unwrap();
    let payload = to_cdr_payload(&ShaftState::default()).unwrap();
    w.write(t, 1, 1, &payload).unwrap();
    w.finish().unwrap();
    (dir, bag)
}
