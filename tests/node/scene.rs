//! The tests' scaffolding: a network namespace and a scratch folder per test, the
//! spawned processes' output lines, shutdown by signal, and bag helpers.

use std::path::Path;
use std::process::{Child, ExitStatus};
use std::time::{Duration, Instant};

use crate::common::netns::{signal, NetNs};
use gearnoise::recording::BagReader;
use serde_json::Value;

pub fn lines(dir: &Path, label: &str) -> Vec<Value> {
    let text = std::fs::read_to_string(dir.join(format!("{label}.out"))).unwrap_or_default();
    text.lines()
        .map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("{label}: bad line {l:?}: {e}")))
        .collect()
}

pub fn of<'a>(v: &'a [Value], kind: &str) -> Vec<&'a Value> {
    v.iter().filter(|x| x["kind"] == kind).collect()
}

pub fn stderr(dir: &Path, label: &str) -> String {
    std::fs::read_to_string(dir.join(format!("{label}.err"))).unwrap_or_default()
}

pub fn wait(child: &mut Child, secs: u64, dir: &Path, label: &str) -> ExitStatus {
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
pub fn stop(node: &mut Child, sig: &str, dir: &Path) {
    signal(node, sig);
    let s = wait(node, 15, dir, "node");
    assert!(
        s.success(),
        "node exit {s}; stderr:\n{}",
        stderr(dir, "node")
    );
}

/// Checks the node is still running, then stops it with SIGINT.
pub fn stop_running(node: &mut Child, dir: &Path) {
    assert!(
        node.try_wait().unwrap().is_none(),
        "node died: {}",
        stderr(dir, "node")
    );
    stop(node, "INT", dir);
}

/// A test's namespace and scratch folder (kept together so the namespace outlives the
/// processes writing there).
pub struct Scene {
    pub ns: NetNs,
    pub tmp: tempfile::TempDir,
}

impl Scene {
    pub fn new(tag: &str) -> Scene {
        Scene {
            ns: NetNs::new(tag),
            tmp: tempfile::tempdir().unwrap(),
        }
    }

    pub fn dir(&self) -> &Path {
        self.tmp.path()
    }

    pub fn spawn(&self, label: &str, args: &[&str]) -> Child {
        self.ns.spawn_gearnoise(self.dir(), label, args)
    }

    pub fn spawn_env(&self, label: &str, args: &[&str], env: &[(&str, &str)]) -> Child {
        self.ns.spawn_gearnoise_env(self.dir(), label, args, env)
    }

    /// A listener for `listen` s and a publisher `publish` (labels `listener<tag>`,
    /// `publisher<tag>`); waits for both and returns the listener's lines.
    pub fn peers(&self, tag: &str, listen: f64, publish: &[&str]) -> Vec<Value> {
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
    pub fn run(&self, node_args: &[&str], listen: f64, publish: &[&str]) -> (Child, Vec<Value>) {
        let node = self.spawn("node", node_args);
        let out = self.peers("", listen, publish);
        (node, out)
    }
}

pub fn analyze_spl(sets: &[&str]) -> (Vec<f64>, Vec<f64>) {
    let mut args = vec!["analyze", "--json"];
    for s in sets {
        args.extend(["--set", s]);
    }
    let out = crate::common::cli::succeeded(&args);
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

/// The largest value of a diagnostics key (a counter) over the reports.
pub fn max_value(diagnostics: &[&Value], key: &str) -> u64 {
    diagnostics
        .iter()
        .filter_map(|d| d["values"][key].as_str()?.parse::<u64>().ok())
        .max()
        .unwrap_or(0)
}

pub fn counts(bag: &Path) -> std::collections::BTreeMap<String, u64> {
    let r = BagReader::open(bag).unwrap_or_else(|e| panic!("{}: {e}", bag.display()));
    r.topics()
        .iter()
        .map(|t| (t.topic.clone(), t.message_count))
        .collect()
}

/// The Python `mcap` (+ `mcap-ros2-support`) and `rosbags` readers decode every
/// message of the bag directory `bag` (one file, `<dir name>_0.mcap`) and count `c`.
pub fn independent_readers_agree(
    bag: &Path,
    c: &std::collections::BTreeMap<String, u64>,
    label: &str,
) {
    let want: serde_json::Map<String, Value> = c
        .iter()
        .filter(|(_, n)| **n > 0)
        .map(|(t, n)| (t.clone(), (*n).into()))
        .collect();
    let name = bag.file_name().unwrap().to_string_lossy();
    let file = bag.join(format!("{name}_0.mcap"));
    let m = crate::common::python::run_script("read_mcap.py", &[&file]);
    assert_eq!(m["counts"], Value::Object(want.clone()), "{label}: mcap");
    let r = crate::common::python::run_script("read_rosbags.py", &[bag]);
    assert_eq!(r["any_counts"], Value::Object(want), "{label}: rosbags");
}

/// A bag of ShaftState at 100 Hz for `seconds`, log time `t0` + k·10 ms, stamps 1 ms earlier.
pub fn input_bag(dir: &Path, t0: u64, seconds: f64) -> std::path::PathBuf {
    use gearnoise::recording::{BagWriter, TopicSpec, WriterOptions};
    use gearnoise::ros::{to_cdr_payload, Header, RosMessage, ShaftState, Time};
    use gearnoise::session::topics::SHAFT_STATE;
    let bag = dir.join("input");
    let mut w = BagWriter::create(&bag, WriterOptions::default()).unwrap();
    let spec = TopicSpec {
        topic: "/drive/shaft_state".into(),
        type_name: ShaftState::TYPE.ros2_name(),
        schema_text: gearnoise::ros::ros2msg_schema(&ShaftState::TYPE.ros2_name()).unwrap(),
        qos_profiles: SHAFT_STATE.qos.rosbag2_yaml(),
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

/// Shaft-state messages in a bag, in log order, read tolerantly (damage allowed).
pub fn shaft_messages(bag: &Path) -> Vec<gearnoise::recording::BagMessage> {
    let options = gearnoise::recording::ReadOptions { tolerant: true };
    let r = BagReader::open_with(bag, options).unwrap_or_else(|e| panic!("{e}"));
    r.messages()
        .map(|m| m.unwrap())
        .filter(|m| m.topic.topic == "/drive/shaft_state")
        .collect()
}

/// The fewest outputs a test asks for from `seconds` of input at `rate_hz`: a quarter of
/// what a free machine gives. The node's block clock runs on the wall clock, so the count
/// in a fixed window falls when discovery or scheduling is slow (a loaded 2-core CI
/// machine has lost up to a second of a 3 s window); a quarter keeps the test red for a
/// node that stops or stalls, and the stamp checks beside it are count-based.
pub fn wall_floor(rate_hz: f64, seconds: f64) -> usize {
    (rate_hz * seconds / 4.0) as usize
}

/// Gaps between consecutive stamps (`stamp_ns`) of `v`, ns.
pub fn stamp_gaps(v: &[&Value]) -> Vec<i64> {
    v.windows(2)
        .map(|w| w[1]["stamp_ns"].as_i64().unwrap() - w[0]["stamp_ns"].as_i64().unwrap())
        .collect()
}

/// Asserts that consecutive stamps of `v` are `period_ns` apart, within 1 µs.
pub fn assert_stamped_every(v: &[&Value], period_ns: i64) {
    let gaps = stamp_gaps(v);
    assert!(
        gaps.iter().all(|g| (g - period_ns).abs() <= 1000),
        "stamp gaps, want {period_ns} ns: {gaps:?}"
    );
}

/// The inputs the node says it received, from its stderr ("stopped after N blocks; M
/// inputs received").
pub fn inputs_received(node_stderr: &str) -> usize {
    node_stderr
        .split_whitespace()
        .collect::<Vec<_>>()
        .windows(2)
        .find(|w| w[1] == "inputs")
        .and_then(|w| w[0].trim_end_matches(';').parse().ok())
        .unwrap_or_else(|| panic!("no input count in {node_stderr}"))
}
