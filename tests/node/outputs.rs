//! What the node publishes: outputs that agree with `analyze`, a speed ramp tracked, bad
//! and missing input reported on `/diagnostics`, a late joiner's surface profile.

use std::time::Duration;

use super::scene::*;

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
        vib.len() >= wall_floor(100.0, 3.0),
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
    let gaps = stamp_gaps(&vib);
    assert!(
        gaps.iter().all(|g| (g - 10_000_000).abs() <= 1000),
        "{gaps:?}"
    );
    let harm = of(&out, "harmonics");
    assert!(
        harm.len() >= wall_floor(10.0, 3.0),
        "{} harmonic reports in ~3 s at 10 Hz",
        harm.len()
    );
    // 10 Hz in model time: consecutive reports 100 ms apart in stamp.
    assert_stamped_every(&harm, 100_000_000);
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
    // The listener starts before the publisher and listens 6 s: the 2 s ramp's end must
    // fall in its window however late the publisher starts (3.5 s missed the last 1.4 s of
    // the ramp at a load average of 13; this test sees the end of the ramp or fails).
    let (mut node, out) = scene.run(
        &["node"],
        6.0,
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
    assert!(vib.len() >= wall_floor(100.0, 2.0), "{} blocks", vib.len());
    let speeds: Vec<f64> = vib
        .iter()
        .map(|v| v["speed_rpm"].as_f64().unwrap())
        .collect();
    assert!(
        speeds.windows(2).all(|w| w[1] >= w[0] - 1e-9),
        "speed not monotonic: {speeds:?}"
    );
    // The first inputs may be lost to discovery (volatile durability): the first block
    // is in the first half of the ramp, the last one at its end (reliable delivery).
    assert!(speeds[0] < 2000.0, "first block at {} rpm", speeds[0]);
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
        // Within 500 ms of the ramp: input transport and the node's own pacing (70 ms
        // was seen in CI beside other node tests; a margin of 7x that for a loaded
        // machine). A node that ignored the ramp would be off by up to 2000 rpm.
        assert!(
            (s - expect).abs() < 500.0,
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
    assert!(vib.len() >= wall_floor(100.0, 2.5), "{} blocks", vib.len());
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
    // The first block comes after the first input, so the last input was sent at most
    // 2.5 s after it; outputs stop node.input_timeout_s (0.5 s) after that. The margin
    // of 3 s covers delivery and scheduling delays on a loaded machine: a node that went
    // on publishing would do so for the rest of the 5 s listen.
    let last_input_guess = vib.first().unwrap()["recv_ns"].as_u64().unwrap() + 2_500_000_000;
    assert!(
        last_vib < last_input_guess + 3_000_000_000,
        "outputs went on after the input stopped"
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
