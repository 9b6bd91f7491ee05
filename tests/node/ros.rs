//! ROS conventions: `--ros-args` (name, namespace, remaps, parameters, parameter services),
//! ROS_DOMAIN_ID / ROS_LOCALHOST_ONLY, interop with Cyclone DDS, bad command lines.

use std::path::Path;

use super::scene::*;
use serde_json::Value;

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
    assert!(
        of(&out, "vibration").len() >= wall_floor(100.0, 2.5),
        "remapped input not used"
    );
    // 5 Hz in model time: consecutive reports 200 ms apart in stamp (10 Hz: 100 ms).
    assert!(harm.len() >= 2, "{} harmonic reports", harm.len());
    assert_stamped_every(&harm, 200_000_000);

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
    // Every input is now rejected: counted, and no output (the earlier input is long
    // stale), however many of the 150 arrive.
    let rejected = max_value(&of(&out, "diagnostics"), "rejected.shaft_state.speed_rpm");
    assert!(rejected >= 1, "no rejection counted");
    assert!(
        of(&out, "vibration").is_empty(),
        "speed above the new limit accepted ({rejected} rejections)"
    );
    stop(&mut node, "INT", dir);
}

#[test]
fn interop_with_cyclone_dds_from_python() {
    let python = crate::common::python::python();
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
    assert!(
        got["vibration"].as_u64().unwrap() >= wall_floor(100.0, 2.5) as u64,
        "{got}"
    );
    assert!(
        got["harmonics"].as_u64().unwrap() >= wall_floor(10.0, 2.5) as u64,
        "{got}"
    );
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
        of(&same, "vibration").len() >= wall_floor(100.0, 2.5),
        "domain 17 peer got {} blocks",
        of(&same, "vibration").len()
    );
    assert!(
        lines(dir, "other").is_empty(),
        "a domain 0 peer saw the node on domain 17"
    );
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
        // Negative numbers after a space reach the range checks; so do NaN and tiny rates.
        (vec!["play", &missing_s, "--rate", "-1"], "[0.001, 1000]"),
        (vec!["play", &missing_s, "--rate", "1e-12"], "[0.001, 1000]"),
        (vec!["play", &missing_s, "--wait", "-1"], "`--wait` = -1"),
        (vec!["play", &missing_s, "--wait=nan"], "[0, 600]"),
        (vec!["play", &missing_s, "--wait", "1e300"], "[0, 600]"),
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
