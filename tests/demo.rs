//! The demo drive cycle through the pipeline, and the `demo` command.

use gearnoise::config::ParamSet;
use gearnoise::demo::{run_demo, RunUp};
use gearnoise::session::Output;

#[test]
fn the_rig_runs_up_with_three_torque_steps() {
    let rig = RunUp::default();
    let s = rig.samples();
    assert_eq!(s.first().unwrap().speed_rpm, 1000.0);
    assert!((s.last().unwrap().speed_rpm - 5000.0).abs() < 1e-9);
    assert_eq!(rig.drive_at(0.5).1, 22.6);
    assert_eq!(rig.drive_at(6.0).1, 45.2);
    assert_eq!(rig.drive_at(11.9).1, 90.4);
    assert!(s
        .windows(2)
        .all(|w| w[1].time > w[0].time && w[1].speed_rpm >= w[0].speed_rpm));
}

#[test]
fn the_demo_reports_every_load_step_and_is_repeatable() {
    let rig = RunUp {
        duration_s: 2.4,
        profile_change_s: 1.2,
        ..RunUp::default()
    };
    let p = ParamSet::nasa_glenn();
    let mut blocks = Vec::new();
    let a = run_demo(&p, &rig, None, |e| {
        if let Output::Vibration(b) = &e.output {
            blocks.push(b.clone())
        }
    })
    .unwrap();
    assert_eq!(a.blocks, 240);
    assert_eq!(blocks.len(), 240);
    for step in 0..3 {
        assert!(
            a.reports.iter().any(|(k, _)| *k == step),
            "no report in step {step}"
        );
    }
    // Blocks are contiguous in model time and phase.
    for w in blocks.windows(2) {
        let dt = w[1].header.stamp.as_nanos() - w[0].header.stamp.as_nanos();
        assert_eq!(dt, 10_000_000);
        assert!(w[1].mesh_phase > w[0].mesh_phase);
    }
    let b = run_demo(&p, &rig, None, |_| {}).unwrap();
    assert_eq!(a, b, "same inputs, same outputs");
}

#[test]
fn the_demo_command_prints_a_summary_and_writes_plots() {
    let dir = tempfile::tempdir().unwrap();
    let out = short_demo(dir.path());
    let text = String::from_utf8(out.stdout).unwrap();
    for needle in [
        "load step 1",
        "load step 2",
        "load step 3",
        "L_px [dB]",
        "plot: ",
    ] {
        assert!(text.contains(needle), "missing {needle}: {text}");
    }
    for f in [
        "spl_l_px_vs_rpm.png",
        "spl_l_px_vs_rpm.svg",
        "spl_l_py_vs_rpm.png",
    ] {
        let bytes = std::fs::read(dir.path().join("bag/plots").join(f)).unwrap();
        assert!(bytes.len() > 5_000, "{f} is tiny");
    }
    // The torque steps and the surface change are marked on the rpm axis.
    let svg = std::fs::read_to_string(dir.path().join("bag/plots/spl_l_px_vs_rpm.svg")).unwrap();
    for label in ["45.2 N·m", "90.4 N·m", "undulation"] {
        assert!(svg.contains(label), "no marker {label}");
    }
}

/// Demos started together never share a bag: without `--out` each gets its
/// own `bags/demo-<UTC second>[-n]`, and given one `--out` exactly one of
/// them records into it (the others refuse), and that bag reads back whole.
#[test]
fn demos_started_together_never_share_a_bag() {
    use std::process::{Command, Stdio};
    let tmp = tempfile::tempdir().unwrap();
    let demo = |extra: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_gearnoise"))
            .args(["demo", "--seconds", "0.3"])
            .args(extra)
            .current_dir(tmp.path())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap()
    };
    let outputs: Vec<_> = (0..3).map(|_| demo(&[])).collect();
    let mut bags: Vec<String> = outputs
        .into_iter()
        .map(|c| {
            let o = c.wait_with_output().unwrap();
            assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
            let text = String::from_utf8(o.stdout).unwrap();
            text.lines()
                .find_map(|l| l.strip_prefix("bag: "))
                .unwrap()
                .split(' ')
                .next()
                .unwrap()
                .to_owned()
        })
        .collect();
    bags.sort();
    bags.dedup();
    assert_eq!(bags.len(), 3, "{bags:?}");
    for round in 0..3 {
        let out = format!("shared{round}");
        let runs: Vec<_> = (0..3).map(|_| demo(&["--out", &out])).collect();
        let ok = runs
            .into_iter()
            .map(|c| c.wait_with_output().unwrap().status.success())
            .filter(|&s| s)
            .count();
        assert_eq!(ok, 1, "round {round}: {ok} demos recorded into {out}");
        let reader = gearnoise::recording::BagReader::open(tmp.path().join(&out)).unwrap();
        let read = reader
            .messages()
            .inspect(|m| assert!(m.is_ok(), "{m:?}"))
            .count() as u64;
        assert_eq!(read, reader.message_count());
    }
}

#[path = "common/svg.rs"]
mod svg;

#[allow(dead_code)]
#[path = "common/cli.rs"]
mod cli;

/// `demo --seconds 1.5 --out DIR/bag`, asserted to succeed.
fn short_demo(dir: &std::path::Path) -> std::process::Output {
    let bag = dir.join("bag");
    cli::succeeded(&["demo", "--seconds", "1.5", "--out", bag.to_str().unwrap()])
}

/// The demo's SPL-vs-rpm charts: every torque step is labelled (the first at
/// the start), the surface-change label says what changed, the levels fill
/// the y axis, windows that straddle a torque step are shown apart (grey
/// circles with a legend entry), and the frame reads cleanly.
#[test]
fn the_demo_charts_label_every_event_and_set_mixed_windows_apart() {
    use svg::{y_fill, Faults, Svg};
    let mut f = Faults::default();
    let dir = tempfile::tempdir().unwrap();
    short_demo(dir.path());
    for name in ["spl_l_px_vs_rpm", "spl_l_py_vs_rpm"] {
        let path = dir.path().join(format!("bag/plots/{name}.svg"));
        f.frame(&path);
        let chart = Svg::read(&path);
        for label in ["22.6 N·m", "45.2 N·m", "90.4 N·m"] {
            f.check(chart.text(label).is_some(), || {
                format!("{name}: no label {label}")
            });
        }
        let undulation = chart.text("undulation").expect("the surface change");
        f.check(
            undulation.text.contains("1 µm") && undulation.text.contains("harmonic 2"),
            || format!("{name}: {:?} does not say what changed", undulation.text),
        );
        let fill = y_fill(&chart, 3);
        f.check(fill > 0.8, || {
            format!("{name}: levels span {:.0} % of the y axis", 100.0 * fill)
        });
        let mixed = chart.texts.iter().find(|t| t.text.contains("torque step"));
        f.check(
            mixed.is_some_and(|t| chart.legend_circles(&t.text) == 1),
            || format!("{name}: no legend entry for the mixed-torque windows"),
        );
        let grey_rings = chart
            .circles
            .iter()
            .filter(|c| !c.filled && c.rgb.0 == c.rgb.1 && c.rgb.1 == c.rgb.2)
            .count();
        f.check(grey_rings > 1, || {
            format!("{name}: {grey_rings} grey circles")
        });
    }
    f.finish();
}
