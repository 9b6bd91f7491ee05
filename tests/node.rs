//! `gearnoise node` with real processes and real DDS, each test inside its own network
//! namespace: outputs, agreement with `analyze`, a speed ramp, bad input, clean shutdown with
//! the recording finished, ROS arguments and parameter services, playback of a bag (wall
//! clock and /clock), and interop with Cyclone DDS from Python.

mod common;

use std::path::Path;
use std::process::{Child, Command, ExitStatus};
use std::time::{Duration, Instant};

use common::netns::{signal, NetNs};
use gearnoise::recording::BagReader;
use serde_json::Value;

fn lines(dir: &Path, label: &str) -> Vec<Value> {
    let text = std::fs::read_to_string(dir.join(format!("{label}.out"))).unwrap_or_default();
    text.lines()
        .map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("{label}: bad line {l:?}: {e}")))
        .collect()
}

fn of<'a>(v: &'a [Value], kind: &str) -> Vec<&'a Value> {
    v.iter().filter(|x| x["kind"] == kind).collect()
}

fn stderr(dir: &Path, label: &str) -> String {
    std::fs::read_to_string(dir.join(format!("{label}.err"))).unwrap_or_default()
}

fn wait(child: &mut Child, secs: u64, dir: &Path, label: &str) -> ExitStatus {
    let t = Instant::now();
    loop {
        if let Some(s) = child.try_wait().unwrap() {
            return s;
        }
        if t.elapsed() > Duration::from_secs(secs) {
            let _ = child.kill();
            panic!(
                "{label} still running after {secs} s; stderr:\n{}",
                stderr(dir, label)
            );
        }
        std::thread::sleep(Duration::from_millis(50));
    }
}

/// Stops the node with `sig` and checks it exits cleanly.
fn stop(node: &mut Child, sig: &str, dir: &Path) {
    signal(node, sig);
    let s = wait(node, 15, dir, "node");
    assert!(
        s.success(),
        "node exit {s}; stderr:\n{}",
        stderr(dir, "node")
    );
}

/// Checks the node is still running, then stops it with SIGINT.
fn stop_running(node: &mut Child, dir: &Path) {
    assert!(
        node.try_wait().unwrap().is_none(),
        "node died: {}",
        stderr(dir, "node")
    );
    stop(node, "INT", dir);
}

/// A test's namespace and scratch folder (kept together so the namespace outlives the
/// processes writing there).
struct Scene {
    ns: NetNs,
    tmp: tempfile::TempDir,
}

impl Scene {
    fn new(tag: &str) -> Scene {
        Scene {
            ns: NetNs::new(tag),
            tmp: tempfile::tempdir().unwrap(),
        }
    }

    fn dir(&self) -> &Path {
        self.tmp.path()
    }

    fn spawn(&self, label: &str, args: &[&str]) -> Child {
        self.ns.spawn_gearnoise(self.dir(), label, args)
    }

    fn spawn_env(&self, label: &str, args: &[&str], env: &[(&str, &str)]) -> Child {
        self.ns.spawn_gearnoise_env(self.dir(), label, args, env)
    }

    /// A listener for `listen` s and a publisher `publish` (labels `listener<tag>`,
    /// `publisher<tag>`); waits for both and returns the listener's lines.
    fn peers(&self, tag: &str, listen: f64, publish: &[&str]) -> Vec<Value> {
        let (l, p) = (format!("listener{tag}"), format!("publisher{tag}"));
        let listen_s = listen.to_string();
        let mut listener = self.spawn(&l, &["probe", "--listen", &listen_s]);
        let mut publisher = self.spawn(&p, publish);
        for (child, label) in [(&mut publisher, &p), (&mut listener, &l)] {
            let s = wait(child, 30, self.dir(), label);
            assert!(s.success(), "{label}: {s}: {}", stderr(self.dir(), label));
        }
        lines(self.dir(), &l)
    }

    /// Starts the node with `node_args`, then [`Self::peers`].
    fn run(&self, node_args: &[&str], listen: f64, publish: &[&str]) -> (Child, Vec<Value>) {
        let node = self.spawn("node", node_args);
        let out = self.peers("", listen, publish);
        (node, out)
    }
}

fn analyze_spl(sets: &[&str]) -> (Vec<f64>, Vec<f64>) {
    let mut c = Command::new(env!("CARGO_BIN_EXE_gearnoise"));
    c.arg("analyze").arg("--json");
    for s in sets {
        c.args(["--set", s]);
    }
    let out = c.output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    let col = |k: &str| {
        v["harmonics"]
            .as_array()
            .unwrap()
            .iter()
            .map(|h| h["spl_db"][k].as_f64().unwrap())
            .collect()
    };
    (col("x"), col("y"))
}

#[test]
fn steady_input_gives_outputs_and_harmonics_converge_to_analyze() {
    let scene = Scene::new("steady");
    let dir = scene.dir();
    let (mut node, out) = scene.run(
        &["node"],
        4.0,
        &[
            "probe",
            "--publish",
            "3",
            "--speed",
            "4875",
            "--torque",
            "45.2",
        ],
    );
    stop_running(&mut node, dir);
    let vib = of(&out, "vibration");
    assert!(
        vib.len() > 150,
        "{} vibration blocks in ~3 s of input",
        vib.len()
    );
    for v in &vib {
        assert_eq!(v["samples"], 512);
        assert_eq!(v["sample_rate_hz"], 51200.0);
        assert_eq!(v["finite"], true);
        assert_eq!(v["speed_rpm"], 4875.0);
    }
    // Consecutive blocks are 10 ms apart in stamp.
    let gaps: Vec<i64> = vib
        .windows(2)
        .map(|w| w[1]["stamp_ns"].as_i64().unwrap() - w[0]["stamp_ns"].as_i64().unwrap())
        .collect();
    assert!(
        gaps.iter().all(|g| (g - 10_000_000).abs() <= 1000),
        "{gaps:?}"
    );
    let harm = of(&out, "harmonics");
    assert!(
        harm.len() >= 20,
        "{} harmonic reports in ~3 s at 10 Hz",
        harm.len()
    );
    let (ax, ay) = analyze_spl(&["operating.speed_rpm=4875", "operating.torque_nm=45.2"]);
    let last = harm.last().unwrap();
    for (i, (x, y)) in ax.iter().zip(&ay).enumerate() {
        let lx = last["spl_px_db"][i].as_f64().unwrap();
        let ly = last["spl_py_db"][i].as_f64().unwrap();
        assert!(
            (lx - x).abs() < 0.5 && (ly - y).abs() < 0.5,
            "n={}: node {lx}/{ly} dB, analyze {x}/{y} dB",
            i + 1
        );
    }
    let diag = of(&out, "diagnostics");
    assert!(
        diag.iter()
            .any(|d| d["level"] == 0 && d["name"] == "gearnoise: virtual sensor"),
        "{diag:?}"
    );
    let d = diag.iter().find(|d| d["level"] == 0).unwrap();
    for key in [
        "real_time_factor",
        "undecodable_messages",
        "block_compute_ms_mean",
        "overruns",
        "input_age_s",
    ] {
        assert!(
            d["values"][key].is_string(),
            "diagnostics without {key}: {d}"
        );
    }
}

#[test]
fn a_speed_ramp_on_joint_states_is_tracked() {
    let scene = Scene::new("ramp");
    let dir = scene.dir();
    let (mut node, out) = scene.run(
        &["node"],
        3.5,
        &[
            "probe",
            "--publish",
            "2",
            "--speed",
            "1000",
            "--ramp-to",
            "3000",
            "--joint",
            "pinion_shaft",
            "--torque",
            "22.6",
        ],
    );
    stop(&mut node, "TERM", dir);
    let vib = of(&out, "vibration");
    assert!(vib.len() > 100, "{} blocks", vib.len());
    let speeds: Vec<f64> = vib
        .iter()
        .map(|v| v["speed_rpm"].as_f64().unwrap())
        .collect();
    assert!(
        speeds.windows(2).all(|w| w[1] >= w[0] - 1e-9),
        "speed not monotonic: {speeds:?}"
    );
    assert!(speeds[0] < 1200.0, "first block at {} rpm", speeds[0]);
    assert!(
        *speeds.last().unwrap() > 2800.0,
        "last block at {} rpm",
        speeds.last().unwrap()
    );
    // Speed follows the 1000 rpm/s ramp in time (stamps on the same wall clock).
    let t0 = vib[0]["stamp_ns"].as_f64().unwrap();
    for v in &vib {
        let t = (v["stamp_ns"].as_f64().unwrap() - t0) * 1e-9;
        let s = v["speed_rpm"].as_f64().unwrap();
        let expect = (speeds[0] + 1000.0 * t).min(3000.0);
        // Within 150 ms of the ramp: input transport and the node's own pacing on
        // a loaded 2-core machine (70 ms was seen in CI beside other node tests).
        assert!(
            (s - expect).abs() < 150.0,
            "at {t:.3} s: {s} rpm, ramp {expect}"
        );
    }
    for h in of(&out, "harmonics") {
        let (s, f) = (
            h["speed_rpm"].as_f64().unwrap(),
            h["mesh_frequency_hz"].as_f64().unwrap(),
        );
        assert!((f - 28.0 * s / 60.0).abs() < 1e-6, "{h}");
    }
}

#[test]
fn bad_input_is_rejected_and_reported_and_missing_input_goes_stale() {
    let scene = Scene::new("bad");
    let dir = scene.dir();
    let (mut node, out) = scene.run(&["node"], 5.0, &["probe", "--publish", "2.5", "--bad"]);
    stop_running(&mut node, dir);
    let diag = of(&out, "diagnostics");
    let count = |key: &str| {
        diag.iter()
            .filter_map(|d| d["values"][key].as_str()?.parse::<u64>().ok())
            .max()
            .unwrap_or(0)
    };
    for key in [
        "rejected.shaft_state.speed_rpm",
        "rejected.shaft_state.torque_nm",
        "rejected.shaft_state.header.stamp",
        "rejected.surface_profile.undulation.pinion.phases_rad",
    ] {
        assert!(count(key) >= 1, "no {key} in {diag:#?}");
    }
    assert!(
        diag.iter()
            .any(|d| d["level"] == 1 && d["values"]["last_rejection"].is_string()),
        "no WARN"
    );
    let logs = of(&out, "rosout");
    assert!(
        logs.iter().any(|l| l["level"] == 30
            && l["name"] == "gearnoise"
            && l["msg"]
                .as_str()
                .unwrap()
                .contains("rejected shaft_state input: speed_rpm")),
        "no rejection on /rosout: {logs:?}"
    );
    // The node kept running on the last good input...
    let vib = of(&out, "vibration");
    assert!(vib.len() > 150, "{} blocks", vib.len());
    assert!(vib
        .iter()
        .all(|v| v["finite"] == true && v["speed_rpm"] == 4875.0));
    // ...and went STALE with no outputs once the input stopped.
    let stale = diag
        .iter()
        .position(|d| d["level"] == 3)
        .expect("no STALE report");
    assert!(diag[stale]["message"]
        .as_str()
        .unwrap()
        .contains("outputs stopped"));
    let last_vib = vib.last().unwrap()["recv_ns"].as_u64().unwrap();
    let tail = out.iter().filter(|v| v["kind"] == "vibration").count();
    assert_eq!(tail, vib.len());
    let last_input_guess = vib.first().unwrap()["recv_ns"].as_u64().unwrap() + 2_500_000_000;
    assert!(
        last_vib < last_input_guess + 1_500_000_000,
        "outputs went on after the input stopped"
    );
}

/// The largest value of a diagnostics key (a counter) over the reports.
fn max_value(diagnostics: &[&Value], key: &str) -> u64 {
    diagnostics
        .iter()
        .filter_map(|d| d["values"][key].as_str()?.parse::<u64>().ok())
        .max()
        .unwrap_or(0)
}

fn counts(bag: &Path) -> std::collections::BTreeMap<String, u64> {
    let r = BagReader::open(bag).unwrap_or_else(|e| panic!("{}: {e}", bag.display()));
    r.topics()
        .iter()
        .map(|t| (t.topic.clone(), t.message_count))
        .collect()
}

#[test]
fn sigint_and_sigterm_finish_the_recording() {
    for sig in ["INT", "TERM"] {
        let scene = Scene::new("rec");
        let dir = scene.dir();
        let bag = dir.join("bag");
        let bag_s = bag.display().to_string();
        let mut node = scene.spawn("node", &["node", "--record", &bag_s]);
        let mut publisher = scene.spawn("publisher", &["probe", "--publish", "1.5"]);
        assert!(wait(&mut publisher, 30, dir, "publisher").success());
        std::thread::sleep(Duration::from_millis(1200));
        stop(&mut node, sig, dir);
        assert!(
            bag.join("metadata.yaml").is_file(),
            "SIG{sig}: no metadata.yaml"
        );
        let c = counts(&bag);
        assert!(c["/drive/shaft_state"] >= 140, "SIG{sig}: {c:?}");
        assert!(c["/gearnoise/vibration"] >= 140, "SIG{sig}: {c:?}");
        assert!(c["/gearnoise/harmonics"] >= 10, "SIG{sig}: {c:?}");
        assert!(c["/diagnostics"] >= 1, "SIG{sig}: {c:?}");
        let err = stderr(dir, "node");
        assert!(err.contains("recording:"), "SIG{sig}: {err}");
        independent_readers_agree(&bag, &c, &format!("SIG{sig}"));
    }
}

/// The Python `mcap` (+ `mcap-ros2-support`) and `rosbags` readers decode every
/// message of the bag directory `bag` (one file, `<dir name>_0.mcap`) and count `c`.
fn independent_readers_agree(bag: &Path, c: &std::collections::BTreeMap<String, u64>, label: &str) {
    let want: serde_json::Map<String, Value> = c
        .iter()
        .filter(|(_, n)| **n > 0)
        .map(|(t, n)| (t.clone(), (*n).into()))
        .collect();
    let name = bag.file_name().unwrap().to_string_lossy();
    let file = bag.join(format!("{name}_0.mcap"));
    let m = common::python::run_script("read_mcap.py", &[&file]);
    assert_eq!(m["counts"], Value::Object(want.clone()), "{label}: mcap");
    let r = common::python::run_script("read_rosbags.py", &[bag]);
    assert_eq!(r["any_counts"], Value::Object(want), "{label}: rosbags");
}

#[test]
fn ros_args_name_namespace_remap_parameters_and_parameter_services() {
    let scene = Scene::new("args");
    let dir = scene.dir();
    let file = dir.join("params.yaml");
    std::fs::write(
        &file,
        "/**:\n  ros__parameters:\n    node:\n      order_revolutions: 20\n",
    )
    .unwrap();
    let file_s = file.display().to_string();
    let mut node = scene.spawn(
        "node",
        &[
            "node",
            "--ros-args",
            "-r",
            "__node:=sensor",
            "-r",
            "__ns:=/rig",
            "-r",
            "/drive/shaft_state:=/rig/shaft",
            "-p",
            "node.harmonics_rate_hz:=5.0",
            "--params-file",
            &file_s,
        ],
    );
    let out = scene.peers(
        "",
        3.5,
        &["probe", "--publish", "2.5", "--shaft-topic", "/rig/shaft"],
    );
    let harm = of(&out, "harmonics");
    assert!(of(&out, "vibration").len() > 150, "remapped input not used");
    // 5 Hz over ~2.5 s of input (10 Hz would give ~25).
    assert!(
        (8..=16).contains(&harm.len()),
        "{} harmonic reports",
        harm.len()
    );

    let mut setter = scene.spawn(
        "setter",
        &[
            "probe",
            "--node",
            "/rig/sensor",
            "--set-param",
            "node.max_speed_rpm=3000.0",
            "--set-param",
            "gear.module_mm=4.0",
            "--set-param",
            "node.max_speed_rpm=-5.0",
            "--set-param",
            "node.min_torque_nm=20000.0",
        ],
    );
    assert!(
        wait(&mut setter, 60, dir, "setter").success(),
        "{}",
        stderr(dir, "setter")
    );
    let answers = lines(dir, "setter");
    assert_eq!(answers.len(), 4, "{answers:?}");
    assert_eq!(answers[0]["successful"], true, "{answers:?}");
    assert_eq!(answers[1]["successful"], false);
    assert!(
        answers[1]["reason"]
            .as_str()
            .unwrap()
            .contains("cannot change while the node is running"),
        "{answers:?}"
    );
    assert_eq!(answers[2]["successful"], false);
    assert!(
        answers[2]["reason"]
            .as_str()
            .unwrap()
            .contains("node.max_speed_rpm"),
        "{answers:?}"
    );
    assert_eq!(answers[3]["successful"], false);
    assert!(
        answers[3]["reason"].as_str().unwrap().contains("min ≤ max"),
        "{answers:?}"
    );

    // The new limit is in force: 4875 rpm is now rejected.
    let out = scene.peers(
        "2",
        3.0,
        &["probe", "--publish", "1.5", "--shaft-topic", "/rig/shaft"],
    );
    let rejected = max_value(&of(&out, "diagnostics"), "rejected.shaft_state.speed_rpm");
    assert!(
        rejected >= 100,
        "speed above the new limit accepted: {rejected} rejections"
    );
    stop(&mut node, "INT", dir);
}

/// A bag of ShaftState at 100 Hz for `seconds`, log time `t0` + k·10 ms, stamps 1 ms earlier.
fn input_bag(dir: &Path, t0: u64, seconds: f64) -> std::path::PathBuf {
    use gearnoise::recording::{BagWriter, TopicSpec, WriterOptions};
    use gearnoise::ros::{to_cdr_payload, Header, RosMessage, ShaftState, Time};
    use gearnoise::session::topics::shaft_state_qos;
    let bag = dir.join("input");
    let mut w = BagWriter::create(&bag, WriterOptions::default()).unwrap();
    let spec = TopicSpec {
        topic: "/drive/shaft_state".into(),
        type_name: ShaftState::TYPE.ros2_name(),
        schema_text: gearnoise::ros::ros2msg_schema(&ShaftState::TYPE.ros2_name()).unwrap(),
        qos_profiles: shaft_state_qos().rosbag2_yaml(),
    };
    let id = w.add_topic(&spec).unwrap();
    for k in 0..(seconds * 100.0) as u64 {
        let t = t0 + k * 10_000_000;
        let m = ShaftState {
            header: Header::new(Time::from_nanos(t as i64 - 1_000_000), "pinion_shaft"),
            speed_rpm: 2000.0 + k as f64,
            torque_nm: 45.2,
        };
        w.write(id, t, t - 1_000_000, &to_cdr_payload(&m).unwrap())
            .unwrap();
    }
    w.finish().unwrap();
    bag
}

#[test]
fn play_republishes_a_bag_into_the_node_on_the_wall_clock_and_on_clock() {
    for with_clock in [false, true] {
        let scene = Scene::new("play");
        let dir = scene.dir();
        let t0 = 1_700_000_000_000_000_000u64;
        let input = input_bag(dir, t0, 1.5);
        let rec = dir.join("rec");
        let (input_s, rec_s) = (input.display().to_string(), rec.display().to_string());
        let mut args = vec!["node", "--record", &rec_s];
        if with_clock {
            args.extend(["--ros-args", "-p", "use_sim_time:=true"]);
        }
        let mut node = scene.spawn("node", &args);
        let mut play_args = vec!["play", &input_s];
        if with_clock {
            play_args.push("--clock");
        }
        let mut player = scene.spawn("play", &play_args);
        let s = wait(&mut player, 30, dir, "play");
        assert!(s.success(), "play: {}", stderr(dir, "play"));
        let said = std::fs::read_to_string(dir.join("play.out")).unwrap();
        assert!(said.contains("/drive/shaft_state: 150 messages"), "{said}");
        std::thread::sleep(Duration::from_millis(800));
        stop(&mut node, "INT", dir);
        let r = BagReader::open(&rec).unwrap();
        let mut inputs = Vec::new();
        let mut blocks = Vec::new();
        let mut clocks = Vec::new();
        for m in r.messages() {
            let m = m.unwrap();
            match m.topic.topic.as_str() {
                "/drive/shaft_state" => inputs.push(m),
                "/gearnoise/vibration" => blocks.push(m),
                "/clock" => clocks.push(m),
                _ => {}
            }
        }
        // Under sim time /clock is an input too: recorded at the time it set
        // (play publishes it every 10 ms of wall time).
        if with_clock {
            assert!(clocks.len() >= 100, "{} /clock messages", clocks.len());
            assert!(clocks.iter().all(|m| m.log_time >= m.publish_time));
            assert!(clocks.windows(2).all(|w| w[0].log_time <= w[1].log_time));
            independent_readers_agree(&rec, &counts(&rec), "sim time");
        } else {
            assert!(clocks.is_empty());
        }
        assert!(
            inputs.len() >= 145,
            "clock {with_clock}: {} of 150 inputs",
            inputs.len()
        );
        assert!(
            blocks.len() >= 120,
            "clock {with_clock}: {} blocks",
            blocks.len()
        );
        // Original relative timing: receive times spaced like the recorded log times.
        let span = (inputs.last().unwrap().log_time - inputs[0].log_time) as f64 * 1e-9;
        assert!(
            (span - 1.49).abs() < 0.15,
            "clock {with_clock}: inputs spread over {span} s"
        );
        if with_clock {
            // Node time is the recorded time: receive times and stamps lie in the bag's span.
            for m in inputs.iter().chain(&blocks) {
                assert!(
                    m.log_time >= t0 && m.log_time <= t0 + 2_600_000_000,
                    "log time {} outside",
                    m.log_time
                );
                assert!(m.publish_time >= t0 - 1_000_000 && m.publish_time <= t0 + 2_600_000_000);
            }
        } else {
            // Stamps shifted onto the wall clock: within 1 s of the receive time.
            for m in &inputs {
                assert!((m.publish_time as i64 - m.log_time as i64).abs() < 1_000_000_000);
            }
            assert!(inputs[0].log_time > t0 + 1_000_000_000_000_000);
        }
    }
}

#[test]
fn interop_with_cyclone_dds_from_python() {
    let python = common::python::python();
    let scene = Scene::new("cyclone");
    let dir = scene.dir();
    let mut node = scene.spawn("node", &["node"]);
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/python/cyclone_peer.py");
    let out = scene
        .ns
        .command(
            &python,
            &[script.to_str().unwrap(), "2.5", "3.5", "3000", "30"],
        )
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "cyclone peer: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    stop(&mut node, "INT", dir);
    let got: Value = serde_json::from_slice(&out.stdout)
        .unwrap_or_else(|e| panic!("{e}: {}", String::from_utf8_lossy(&out.stdout)));
    assert!(got["vibration"].as_u64().unwrap() > 150, "{got}");
    assert!(got["harmonics"].as_u64().unwrap() > 15, "{got}");
    assert_eq!(got["samples"], serde_json::json!([512]), "{got}");
    assert_eq!(got["speeds"], serde_json::json!([3000.0]), "{got}");
    let spl = got["last_spl_px_db"].as_array().unwrap();
    assert_eq!(spl.len(), 5);
    assert!(spl.iter().all(|x| x.as_f64().unwrap().is_finite()), "{got}");
}

#[test]
fn ros_domain_id_and_localhost_only_are_honoured() {
    let scene = Scene::new("domain");
    let dir = scene.dir();
    let env = [("ROS_DOMAIN_ID", "17"), ("ROS_LOCALHOST_ONLY", "1")];
    let mut node = scene.spawn_env("node", &["node"], &env);
    // A listener on domain 0 and one on domain 17 (loopback only, as the node).
    let mut other = scene.spawn("other", &["probe", "--listen", "3.5"]);
    let mut same = scene.spawn_env("same", &["probe", "--listen", "3.5"], &env);
    let mut publisher = scene.spawn_env("publisher", &["probe", "--publish", "2.5"], &env);
    for (c, label) in [
        (&mut publisher, "publisher"),
        (&mut same, "same"),
        (&mut other, "other"),
    ] {
        let s = wait(c, 30, dir, label);
        assert!(s.success(), "{label}: {}", stderr(dir, label));
    }
    stop(&mut node, "TERM", dir);
    let same = lines(dir, "same");
    assert!(
        of(&same, "vibration").len() > 150,
        "domain 17 peer got {} blocks",
        of(&same, "vibration").len()
    );
    assert!(
        lines(dir, "other").is_empty(),
        "a domain 0 peer saw the node on domain 17"
    );
}

#[test]
fn a_late_starting_node_gets_the_transient_local_surface_profile() {
    let scene = Scene::new("profile");
    let dir = scene.dir();
    // The profile is published before the node exists; the publisher keeps it.
    let mut publisher = scene.spawn(
        "publisher",
        &[
            "probe",
            "--profile-harmonic",
            "3",
            "--publish",
            "3",
            "--torque",
            "45.2",
        ],
    );
    std::thread::sleep(Duration::from_millis(1500));
    let mut node = scene.spawn("node", &["node"]);
    let mut listener = scene.spawn("listener", &["probe", "--listen", "4.5"]);
    for (c, label) in [(&mut publisher, "publisher"), (&mut listener, "listener")] {
        let s = wait(c, 30, dir, label);
        assert!(s.success(), "{label}: {}", stderr(dir, label));
    }
    stop(&mut node, "INT", dir);
    let out = lines(dir, "listener");
    let harm = of(&out, "harmonics");
    let last = harm.last().expect("no harmonics");
    let op = ["operating.speed_rpm=4875", "operating.torque_nm=45.2"];
    let (smooth, _) = analyze_spl(&op);
    let (wavy, _) = analyze_spl(&[
        op[0],
        op[1],
        "undulation.pinion.kind=sinusoidal",
        "undulation.pinion.harmonic=3",
        "undulation.pinion.coordinate=roll",
    ]);
    assert!(
        (wavy[2] - smooth[2]).abs() > 1.0,
        "the profile should matter: {wavy:?} vs {smooth:?}"
    );
    for (i, w) in wavy.iter().enumerate() {
        let l = last["spl_px_db"][i].as_f64().unwrap();
        assert!(
            (l - w).abs() < 0.5,
            "n={}: node {l} dB, analyze with the profile {w} dB",
            i + 1
        );
    }
}

#[test]
fn bad_command_lines_exit_2_with_one_line() {
    // Inside a namespace although none of these should get as far as opening DDS.
    let scene = Scene::new("cli");
    let missing = scene.dir().join("missing_bag");
    let missing_s = missing.display().to_string();
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (
            vec!["node", "--ros-args", "-p", "gear.module_mm:=-1.0"],
            "gear.module_mm",
        ),
        (vec!["node", "--ros-args", "-p", "nonsense"], "name:=value"),
        (
            vec!["node", "--ros-args", "--params-file", &missing_s],
            "missing_bag",
        ),
        (
            vec!["geometry", "--ros-args", "-p", "a:=1"],
            "only by `gearnoise node`",
        ),
        (vec!["play", &missing_s], "missing_bag"),
        (vec!["play", &missing_s, "--rate", "0"], "--rate"),
    ];
    // The live comparison's field and type are checked against each other at start.
    let compare = [
        (
            "compare.measured_field:=linear_acceleration.w",
            "compare.measured_field",
        ),
        (
            "compare.measured_field:=header.frame_id",
            "compare.measured_field",
        ),
        (
            "compare.measured_type:=sensor_msgs/msg/Temperature",
            "compare.measured_type",
        ),
    ];
    let topic = "compare.measured_topic:=/rig/accel";
    let cases = cases.into_iter().chain(
        compare.map(|(p, needle)| (vec!["node", "--ros-args", "-p", topic, "-p", p], needle)),
    );
    for (args, needle) in cases {
        let out = scene
            .ns
            .command(env!("CARGO_BIN_EXE_gearnoise"), &args)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
    }
}

/// Shaft-state messages in a bag, in log order, read tolerantly (damage allowed).
fn shaft_messages(bag: &Path) -> Vec<gearnoise::recording::BagMessage> {
    let options = gearnoise::recording::ReadOptions { tolerant: true };
    let r = BagReader::open_with(bag, options).unwrap_or_else(|e| panic!("{e}"));
    r.messages()
        .map(|m| m.unwrap())
        .filter(|m| m.topic.topic == "/drive/shaft_state")
        .collect()
}

#[test]
fn every_received_input_is_recorded_at_10_khz_and_a_killed_node_leaves_its_chunks() {
    // 10 kHz for 60 s: every input the node received is in the file, in order, once.
    let scene = Scene::new("10khz");
    let dir = scene.dir();
    let bag = dir.join("fast");
    let bag_s = bag.display().to_string();
    let mut node = scene.spawn("node", &["node", "--record", &bag_s]);
    let mut publisher = scene.spawn(
        "publisher",
        &["probe", "--publish", "60", "--rate", "10000"],
    );
    assert!(wait(&mut publisher, 120, dir, "publisher").success());
    std::thread::sleep(Duration::from_millis(500));
    stop(&mut node, "INT", dir);
    let err = stderr(dir, "node");
    let received: usize = err
        .split_whitespace()
        .collect::<Vec<_>>()
        .windows(2)
        .find(|w| w[1] == "inputs")
        .and_then(|w| w[0].trim_end_matches(';').parse().ok())
        .unwrap_or_else(|| panic!("no input count in {err}"));
    let msgs = shaft_messages(&bag);
    assert_eq!(msgs.len(), received, "recorded vs received");
    let sent = lines(dir, "publisher")[0]["count"].as_u64().unwrap() as usize;
    // The probe aims at 10 kHz; on a loaded 2-core machine (other node tests run
    // beside this one) it manages less, which changes nothing about what is checked:
    // every received message recorded, once, in order.
    assert!(sent >= 180_000, "the probe published only {sent} in 60 s");
    assert!(
        received * 100 >= sent * 90,
        "{received} of {sent} sent arrived"
    );
    // Publish times (the probe's stamps, one per message) strictly increase.
    assert!(msgs
        .windows(2)
        .all(|w| w[1].publish_time > w[0].publish_time));
    assert!(msgs.windows(2).all(|w| w[1].sequence == w[0].sequence + 1));

    // SIGKILL mid-run: the chunks closed before (flushed at least every second) survive.
    let bag = dir.join("killed");
    let bag_s = bag.display().to_string();
    let mut node = scene.spawn("node2", &["node", "--record", &bag_s]);
    let mut publisher = scene.spawn("publisher2", &["probe", "--publish", "6"]);
    std::thread::sleep(Duration::from_millis(5000));
    signal(&node, "KILL");
    let _ = wait(&mut node, 10, dir, "node2");
    assert!(wait(&mut publisher, 30, dir, "publisher2").success());
    let msgs = shaft_messages(&bag);
    // About 4 s of 100 Hz input were received before the kill; at most ~1 s is lost.
    assert!(msgs.len() >= 200, "{} inputs salvaged", msgs.len());
    let out = scene
        .ns
        .command(
            env!("CARGO_BIN_EXE_gearnoise"),
            &[
                "recover",
                &bag_s,
                "-o",
                dir.join("salvaged").to_str().unwrap(),
            ],
        )
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let c = counts(&dir.join("salvaged"));
    assert_eq!(c["/drive/shaft_state"] as usize, msgs.len(), "{c:?}");
    assert!(c["/gearnoise/vibration"] >= 200, "{c:?}");
}

#[test]
fn demo_with_dds_publishes_what_it_records() {
    let scene = Scene::new("demo");
    let dir = scene.dir();
    let bag = dir.join("bag");
    let mut listener = scene.spawn("listener", &["probe", "--listen", "6"]);
    let mut demo = scene.spawn(
        "demo",
        &[
            "demo",
            "--seconds",
            "1.2",
            "--dds",
            "--wait",
            "10",
            "--out",
            bag.to_str().unwrap(),
        ],
    );
    let s = wait(&mut demo, 30, dir, "demo");
    assert!(s.success(), "demo: {s}: {}", stderr(dir, "demo"));
    let s = wait(&mut listener, 30, dir, "listener");
    assert!(s.success(), "listener: {s}: {}", stderr(dir, "listener"));
    let out = lines(dir, "listener");
    let got: Vec<i64> = of(&out, "vibration")
        .iter()
        .map(|v| v["stamp_ns"].as_i64().unwrap())
        .collect();
    let recorded: Vec<i64> = BagReader::open(&bag)
        .unwrap()
        .messages()
        .map(|m| m.unwrap())
        .filter(|m| m.topic.topic == "/gearnoise/vibration")
        .map(|m| m.publish_time as i64)
        .collect();
    assert_eq!(recorded.len(), 120);
    assert_eq!(got, recorded, "DDS stream differs from the recording");
    assert!(!of(&out, "harmonics").is_empty(), "no HarmonicSpl received");
}

#[test]
fn replaying_a_node_recording_reproduces_its_outputs_exactly() {
    let scene = Scene::new("replaylive");
    let dir = scene.dir();
    let bag = dir.join("live");
    let bag_s = bag.display().to_string();
    let mut node = scene.spawn("node", &["node", "--record", &bag_s]);
    let mut publisher = scene.spawn(
        "publisher",
        &[
            "probe",
            "--publish",
            "3",
            "--speed",
            "2000",
            "--ramp-to",
            "4000",
        ],
    );
    assert!(wait(&mut publisher, 30, dir, "publisher").success());
    std::thread::sleep(Duration::from_millis(300));
    stop(&mut node, "INT", dir);
    let replayed = dir.join("replayed");
    let out = Command::new(env!("CARGO_BIN_EXE_gearnoise"))
        .args(["replay", &bag_s, "-o", replayed.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let payloads = |path: &Path, topic: &str| -> Vec<Vec<u8>> {
        BagReader::open(path)
            .unwrap()
            .messages()
            .map(|m| m.unwrap())
            .filter(|m| m.topic.topic == topic)
            .map(|m| m.data)
            .collect()
    };
    for topic in ["/gearnoise/vibration", "/gearnoise/harmonics"] {
        let (live, again) = (payloads(&bag, topic), payloads(&replayed, topic));
        assert!(
            live.len() > 50 || topic.ends_with("harmonics"),
            "{topic}: {}",
            live.len()
        );
        assert!(!live.is_empty(), "{topic}: nothing recorded live");
        // The live run may have stopped with inputs queued for a block it never
        // computed; replay computes that one too, so it may have one more.
        assert!(
            again.len() >= live.len() && again.len() <= live.len() + 1,
            "{topic}: {} vs {}",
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
    }
}

/// The `--ros-args` of a node comparing with the probe's echo on `/rig/accel`.
const COMPARE_ARGS: [&str; 8] = [
    "-p",
    "compare.measured_topic:=/rig/accel",
    "-p",
    "compare.measured_type:=std_msgs/msg/Float64MultiArray",
    "-p",
    "compare.measured_field:=data",
    "-p",
    "compare.sample_rate_hz:=51200.0",
];

#[test]
fn live_comparison_recovers_a_known_gain_and_counts_bad_measured_messages() {
    let scene = Scene::new("cmp");
    let dir = scene.dir();
    let bag = dir.join("bag");
    let bag_s = bag.display().to_string();
    let mut args = vec!["node", "--record", &bag_s, "--ros-args"];
    args.extend(COMPARE_ARGS);
    // The probe republishes the node's own a_px × 2 (+6.02 dB), with an empty block after
    // every 10th.
    let (mut node, out) = scene.run(
        &args,
        4.0,
        &[
            "probe",
            "--publish",
            "3",
            "--echo",
            "/rig/accel",
            "--echo-gain",
            "2",
            "--echo-bad",
        ],
    );
    stop_running(&mut node, dir);
    let cmp = of(&out, "comparison");
    assert!(cmp.len() >= 10, "{} comparisons: {out:?}", cmp.len());
    let harm = of(&out, "harmonics");
    let want = 20.0 * 2f64.log10();
    // Past the start-up transient every comparison sees the gain at every harmonic.
    for c in &cmp[cmp.len() - 5..] {
        let diffs: Vec<f64> = c["difference_db"]
            .as_array()
            .unwrap()
            .iter()
            .map(|d| d.as_f64().unwrap())
            .collect();
        assert!(!diffs.is_empty());
        assert!(
            diffs.iter().all(|d| (d - want).abs() < 0.5),
            "differences {diffs:?}, want {want:.2} dB"
        );
        assert_eq!(c["speed_rpm"], 4875.0);
        assert_eq!(c["order"][0], 1);
        // Published with a HarmonicSpl of the same stamp.
        assert!(
            harm.iter().any(|h| h["stamp_ns"] == c["stamp_ns"]),
            "no HarmonicSpl at {}",
            c["stamp_ns"]
        );
    }
    let diag = of(&out, "diagnostics");
    let bad = max_value(&diag, "compare.bad_measured_messages");
    assert!(bad >= 5, "bad measured messages {bad}: {diag:#?}");
    assert!(
        diag.iter().any(|d| d["level"] == 1
            && d["message"]
                .as_str()
                .unwrap()
                .contains("bad measured message")),
        "no WARN: {diag:#?}"
    );
    let c = counts(&bag);
    assert!(
        c["/gearnoise/harmonic_comparison"] as usize >= cmp.len() / 2,
        "{c:?}"
    );
    // The measured stream is recorded as received (the empty blocks too) ...
    let received = max_value(&diag, "compare.measured_messages");
    assert!(
        received > 20 && c["/rig/accel"] >= received,
        "{received} received: {c:?}"
    );
    independent_readers_agree(&bag, &c, "live comparison");
    // ... so the run compares offline, measured against the recorded prediction.
    let out = Command::new(env!("CARGO_BIN_EXE_gearnoise"))
        .args(["compare", &bag_s, "--measured", "/rig/accel:data"])
        .args(["--sample-rate", "51200", "--json"])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    let offline: Value = serde_json::from_slice(&out.stdout).unwrap();
    for h in offline["harmonics"].as_array().unwrap() {
        let d = h["difference_db"].as_f64().unwrap();
        assert!((d - want).abs() < 0.5, "offline {h}, want {want:.2} dB");
    }
}
