//! Recording by the node: clean shutdown by signal, every input at 10 kHz and what a
//! SIGKILL leaves, playback (wall clock and /clock), `demo --dds`, and replay of a live
//! recording reproducing its outputs exactly.

use std::path::Path;
use std::time::Duration;

use super::scene::*;
use crate::common::bags::assert_replay_reproduces;
use crate::common::cli::succeeded;
use crate::common::netns::signal;
use gearnoise::recording::BagReader;
use gearnoise::ros::{from_cdr_payload, ShaftState, VibrationBlock};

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
        let err = stderr(dir, "node");
        // Count-based: every input the node received is in the bag. How many of the 150
        // arrive, and so how many blocks they drive, depends on when discovery completes
        // (inputs sent before are lost, volatile durability): floors of a quarter.
        assert_eq!(
            c["/drive/shaft_state"],
            inputs_received(&err) as u64,
            "SIG{sig}: {c:?}"
        );
        let floor = |hz| wall_floor(hz, 1.5) as u64;
        assert!(c["/drive/shaft_state"] >= floor(100.0), "SIG{sig}: {c:?}");
        assert!(c["/gearnoise/vibration"] >= floor(100.0), "SIG{sig}: {c:?}");
        assert!(c["/gearnoise/harmonics"] >= floor(10.0), "SIG{sig}: {c:?}");
        assert!(c["/diagnostics"] >= 1, "SIG{sig}: {c:?}");
        assert!(err.contains("recording:"), "SIG{sig}: {err}");
        independent_readers_agree(&bag, &c, &format!("SIG{sig}"));
    }
}

/// Recorded time of [`play_into_a_recording_node`]'s bag.
const PLAY_T0: u64 = 1_700_000_000_000_000_000;

/// A node recording to `rec` in the scene's folder (with `node_extra`) while `play` (with
/// `play_extra`) plays 1.5 s of [`input_bag`] at [`PLAY_T0`] into it; returns the folder
/// and the node's recording once both have finished.
fn play_into_a_recording_node(
    tag: &str,
    node_extra: &[&str],
    play_extra: &[&str],
) -> (Scene, std::path::PathBuf) {
    let scene = Scene::new(tag);
    let dir = scene.dir();
    let input = input_bag(dir, PLAY_T0, 1.5);
    let rec = dir.join("rec");
    let (input_s, rec_s) = (input.display().to_string(), rec.display().to_string());
    let mut node = scene.spawn(
        "node",
        &[&["node", "--record", &rec_s], node_extra].concat(),
    );
    let mut player = scene.spawn("play", &[&["play", &input_s], play_extra].concat());
    let s = wait(&mut player, 30, dir, "play");
    assert!(s.success(), "play: {}", stderr(dir, "play"));
    let said = std::fs::read_to_string(dir.join("play.out")).unwrap();
    assert!(said.contains("/drive/shaft_state: 150 messages"), "{said}");
    assert!(!stderr(dir, "play").contains("nobody subscribed"));
    std::thread::sleep(Duration::from_millis(800));
    stop(&mut node, "INT", dir);
    (scene, rec)
}

#[test]
fn play_republishes_a_bag_into_the_node_on_the_wall_clock_and_on_clock() {
    let t0 = PLAY_T0;
    for with_clock in [false, true] {
        let (node_extra, play_extra): (&[&str], &[&str]) = if with_clock {
            (&["--ros-args", "-p", "use_sim_time:=true"], &["--clock"])
        } else {
            (&[], &[])
        };
        let (_scene, rec) = play_into_a_recording_node("play", node_extra, play_extra);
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
        // Original relative timing: play paces the 150 inputs by their recorded log times
        // (1.49 s from first to last). Unpaced they would all arrive within milliseconds;
        // a span of 1.0 to 3.0 s shows the pacing and leaves a loaded machine's
        // scheduling delays (up to 1.5 s in all) their margin.
        let span = (inputs.last().unwrap().log_time - inputs[0].log_time) as f64 * 1e-9;
        assert!(
            (1.0..=3.0).contains(&span),
            "clock {with_clock}: inputs spread over {span} s (recorded: 1.49 s)"
        );
        // The stamps the node received: the recorded ones with --clock, else all shifted
        // by one constant (the recorded spacing to the ns, whatever the send jitter).
        let offsets = stamp_offsets(&rec, t0, 1);
        let want = if with_clock { 0 } else { offsets[0] };
        assert!(
            offsets.iter().all(|&d| d == want),
            "clock {with_clock}: stamp offsets {:?}",
            &offsets[..10]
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

/// For each ShaftState the node recorded from [`input_bag`]'s run at `t0` played at `rate`:
/// its received stamp minus where the recorded one falls at that rate,
/// (t0 − 1 ms + k·10 ms) ÷ rate (constant for an exact playback; 0 for one with the
/// recorded stamps at rate 1).
fn stamp_offsets(rec: &Path, t0: u64, rate: i64) -> Vec<i64> {
    let r = BagReader::open(rec).unwrap();
    r.messages()
        .map(|m| m.unwrap())
        .filter(|m| m.topic.topic == "/drive/shaft_state")
        .map(|m| {
            let v: ShaftState = from_cdr_payload(&m.data).unwrap();
            let k = (v.speed_rpm - 2000.0) as i64;
            let recorded = t0 as i64 - 1_000_000 + k * 10_000_000;
            v.header.stamp.as_nanos() - recorded / rate
        })
        .collect()
}

#[test]
fn play_at_twice_the_rate_halves_the_stamp_spacing_exactly() {
    let (_scene, rec) = play_into_a_recording_node("play2", &[], &["--rate", "2"]);
    let offsets = stamp_offsets(&rec, PLAY_T0, 2);
    assert!(offsets.len() >= 145, "{} of 150 inputs", offsets.len());
    assert!(
        offsets.iter().all(|&d| d == offsets[0]),
        "stamp offsets {:?}",
        &offsets[..10]
    );
}

#[test]
fn play_without_a_subscriber_warns_that_the_messages_went_nowhere() {
    let scene = Scene::new("playnone");
    let dir = scene.dir();
    let input = input_bag(dir, 1_700_000_000_000_000_000, 0.3);
    let input_s = input.display().to_string();
    let mut player = scene.spawn("play", &["play", &input_s, "--wait", "0.2"]);
    let s = wait(&mut player, 30, dir, "play");
    let err = stderr(dir, "play");
    assert!(s.success(), "play: {err}");
    let said = std::fs::read_to_string(dir.join("play.out")).unwrap();
    assert!(said.contains("/drive/shaft_state: 30 messages"), "{said}");
    assert!(
        err.contains(
            "warning: nobody subscribed to /drive/shaft_state (waited 0.2 s): its 30 messages went nowhere"
        ),
        "{err}"
    );
}

#[test]
fn every_received_input_is_recorded_at_10_khz_and_a_killed_node_leaves_its_chunks() {
    // 600,000 inputs at 10 kHz (60 s when the probe keeps up; longer on a loaded
    // machine, which changes nothing about what is checked): every input the node
    // received is in the file, in order, once.
    let scene = Scene::new("10khz");
    let dir = scene.dir();
    let bag = dir.join("fast");
    let bag_s = bag.display().to_string();
    let mut node = scene.spawn("node", &["node", "--record", &bag_s]);
    let mut publisher = scene.spawn(
        "publisher",
        &["probe", "--count", "600000", "--rate", "10000"],
    );
    assert!(wait(&mut publisher, 900, dir, "publisher").success());
    std::thread::sleep(Duration::from_millis(500));
    stop(&mut node, "INT", dir);
    let received = inputs_received(&stderr(dir, "node"));
    let msgs = shaft_messages(&bag);
    assert_eq!(msgs.len(), received, "recorded vs received");
    let sent = lines(dir, "publisher")[0]["count"].as_u64().unwrap() as usize;
    assert_eq!(sent, 600_000);
    // Best effort: the node's reader drops samples only when its loop stalls longer than
    // its history holds (1000 samples = 100 ms at 10 kHz); losing half would take stalls
    // over half the run, far beyond a loaded CI machine's scheduling delays.
    assert!(received * 2 >= sent, "{received} of {sent} sent arrived");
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
    // About 4 s of 100 Hz input were received before the kill (less when the node starts
    // slowly on a loaded machine); at most ~1 s is lost: a floor of a quarter of 4 s.
    assert!(
        msgs.len() >= wall_floor(100.0, 4.0),
        "{} inputs salvaged",
        msgs.len()
    );
    succeeded(&[
        "recover",
        &bag_s,
        "-o",
        dir.join("salvaged").to_str().unwrap(),
    ]);
    let c = counts(&dir.join("salvaged"));
    assert_eq!(c["/drive/shaft_state"] as usize, msgs.len(), "{c:?}");
    assert!(
        c["/gearnoise/vibration"] as usize >= wall_floor(100.0, 4.0),
        "{c:?}"
    );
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
    // A configuration of its own, which the replay is not told: it comes from
    // the parameters the bag records.
    let mut node = scene.spawn(
        "node",
        &[
            "node",
            "--record",
            &bag_s,
            "--ros-args",
            "-p",
            "node.sample_rate_hz:=25600.0",
            "-p",
            "bearings.pinion.kx_mn_per_m:=30.0",
        ],
    );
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
    // Mid-run the speed limit drops to 3000 rpm (the ramp passes it at 1.5 s).
    std::thread::sleep(Duration::from_millis(800));
    let mut setter = scene.spawn(
        "setter",
        &["probe", "--set-param", "node.max_speed_rpm=3000.0"],
    );
    assert!(wait(&mut setter, 30, dir, "setter").success());
    assert!(wait(&mut publisher, 30, dir, "publisher").success());
    std::thread::sleep(Duration::from_millis(300));
    stop(&mut node, "INT", dir);
    let replayed = dir.join("replayed");
    let out = succeeded(&["replay", &bag_s, "-o", replayed.to_str().unwrap()]);
    // The change is in the bag, and the replay applied it when the node did.
    let events = BagReader::open(&bag)
        .unwrap()
        .messages()
        .filter(|m| m.as_ref().unwrap().topic.topic == "/parameter_events")
        .count();
    assert_eq!(events, 1);
    // The Python readers decode it too (the rcl_interfaces schema included).
    let mut counts = std::collections::BTreeMap::new();
    for m in BagReader::open(&bag).unwrap().messages() {
        *counts.entry(m.unwrap().topic.topic.clone()).or_insert(0) += 1;
    }
    independent_readers_agree(&bag, &counts, "live bag with a parameter event");
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("rejected shaft_state.speed_rpm: "), "{text}");
    let first_block: VibrationBlock = from_cdr_payload(
        &BagReader::open(&bag)
            .unwrap()
            .messages()
            .map(|m| m.unwrap())
            .find(|m| m.topic.topic == "/gearnoise/vibration")
            .unwrap()
            .data,
    )
    .unwrap();
    assert_eq!(first_block.sample_rate_hz, 25_600.0);
    for topic in ["/gearnoise/vibration", "/gearnoise/harmonics"] {
        let live = assert_replay_reproduces(&bag, &replayed, topic);
        assert!(live > 50 || topic.ends_with("harmonics"), "{topic}: {live}");
    }
}
