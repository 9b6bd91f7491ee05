//! Unattended on any input (issue 13): hostile bags, parameters and files
//! end in bounded time with a one-line error or a correct result.

mod common;

use std::path::Path;

use common::bags::{edited_bag, with_edited_parameters, with_renamed_topics};
use common::cli::run_within;
use gearnoise::recording::BagReader;

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// A bag whose last message is logged at the end of the u64 nanosecond
/// range (CRCs valid) replays in bounded time: the session does not step
/// past the representable clock.
#[test]
fn a_last_log_time_at_the_end_of_the_clock_replays_in_bounded_time() {
    let tmp = tempfile::tempdir().unwrap();
    let src = Path::new("bags/runup");
    let last = BagReader::open(src).unwrap().time_range().unwrap().1;
    for late in [u64::MAX, 17_000_000_000_000_000_000] {
        let bag = tmp.path().join(format!("late_{late}"));
        edited_bag(
            src,
            &bag,
            |t| t.to_owned(),
            |m| {
                let t = if m.log_time == last { late } else { m.log_time };
                Some((t, m.data.clone()))
            },
        );
        let out = tmp.path().join(format!("out_{late}"));
        let o = run_within(&["replay", s(&bag), "-o", s(&out)], 60)
            .unwrap_or_else(|| panic!("replay of a message at {late} ns did not end in 60 s"));
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(o.status.success(), "{late}: {err}");
        let replayed = BagReader::open(&out).unwrap();
        assert_eq!(replayed.time_range().unwrap().1, late);
    }
}

/// The bad-input contract for a command that must end within `secs`:
/// exit 2, one stderr line mentioning every `needle`, no NaN or parameter
/// blamed for a computed value, and no number printed with more than 12 digits.
fn refused_within(args: &[&str], secs: u64, needles: &[&str]) -> String {
    let o = run_within(args, secs).unwrap_or_else(|| panic!("{args:?} did not end in {secs} s"));
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
    for n in needles {
        assert!(err.contains(n), "{args:?}: `{n}` in {err}");
    }
    assert!(!err.contains("NaN"), "{args:?}: {err}");
    let longest = err
        .split(|c: char| !c.is_ascii_digit())
        .map(str::len)
        .max()
        .unwrap_or(0);
    assert!(longest <= 12, "{args:?}: a {longest}-digit number in {err}");
    err
}

/// Masses and inertias the parameter ranges accept but no step size can
/// resolve end in a bounded time with an error naming the parameter, for
/// both steady-state methods, the sweep and the transient pipeline (replay).
#[test]
fn unresolvable_inertias_are_refused_in_bounded_time() {
    for set in [
        "inertia.pinion.mass_kg=1e-6",
        "inertia.pinion.mass_kg=3e-5",
        "inertia.pinion.mass_kg=5e-324",
        "inertia.pinion.polar_inertia_kg_m2=1e-300",
    ] {
        let name = set.split('=').next().unwrap();
        for method in ["shooting", "transient"] {
            let args = ["analyze", "--method", method, "--set", set];
            let o = run_within(&args, 30).unwrap_or_else(|| panic!("{args:?} hung"));
            if o.status.success() {
                // Resolvable with more steps: a finite table, no error.
                let out = String::from_utf8_lossy(&o.stdout);
                assert!(
                    !out.contains("NaN") && !out.contains("inf"),
                    "{args:?}: {out}"
                );
                continue;
            }
            refused_within(&args, 30, &[name]);
        }
    }
    refused_within(
        &["analyze", "--set", "inertia.pinion.mass_kg=1e-6"],
        30,
        &["inertia.pinion.mass_kg", "steps per mesh cycle"],
    );
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    refused_within(
        &[
            "replay",
            "bags/runup",
            "-o",
            s(&out),
            "--set",
            "inertia.pinion.mass_kg=1e-6",
        ],
        30,
        &["inertia.pinion.mass_kg", "analysis.max_step_us"],
    );
    // A sweep reports the point as failed, in bounded time.
    let o = run_within(
        &[
            "sweep",
            "--over",
            "inertia.pinion.polar_inertia_kg_m2=1e-300:2e-300:1e-300",
        ],
        30,
    )
    .expect("the sweep ended");
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.contains("inertia.pinion.polar_inertia_kg_m2 ="),
        "{text}"
    );
}

/// Error lines print large and tiny numbers compactly.
#[test]
fn error_lines_print_numbers_compactly() {
    refused_within(&["demo", "--wait", "1e308"], 10, &["--wait", "1e308"]);
    refused_within(
        &[
            "analyze",
            "--set",
            "inertia.pinion.polar_inertia_kg_m2=1e-300",
        ],
        30,
        &["= 1e-300", "e152 rad/s"],
    );
}

/// A bag whose recorded parameters name files is refused by replay and
/// compare --replay unless --allow-recorded-files is given (or the user gives
/// the parameter); no file content is echoed.
#[test]
fn files_a_bag_names_are_read_only_when_allowed() {
    let tmp = tempfile::tempdir().unwrap();
    let cases = [
        (
            "undulation.pinion.trace_file",
            Some(("undulation.pinion.kind", "measured")),
        ),
        (
            "mesh.stiffness.table_file",
            Some(("mesh.stiffness.model", "table")),
        ),
        ("acoustics.transfer_function_file", None),
    ];
    for (param, companion) in cases {
        let bag = tmp.path().join(param);
        with_edited_parameters(Path::new("bags/runup"), &bag, |r| {
            r.insert(param.into(), "/etc/passwd".into());
            if let Some((k, v)) = companion {
                r.insert(k.into(), v.into());
            }
        });
        let out = tmp.path().join(format!("{param}.out"));
        let err = refused_within(
            &["replay", s(&bag), "-o", s(&out)],
            30,
            &[param, "--allow-recorded-files"],
        );
        assert!(!out.exists());
        // The same with only the /gearnoise/parameters copy left (as after
        // rosbags-convert): the check covers every copy.
        let stripped = tmp.path().join(format!("{param}.stripped"));
        edited_bag(
            &bag,
            &stripped,
            |t| t.to_owned(),
            |m| Some((m.log_time, m.data.clone())),
        );
        refused_within(
            &["replay", s(&stripped), "-o", s(&out)],
            30,
            &[param, "--allow-recorded-files"],
        );
        assert!(!out.exists());
        assert!(!err.contains("root:"), "{err}");
        // Allowed, the file is read: its content is not a valid table, and the
        // error quotes at most a short escaped snippet of it.
        let args = ["replay", s(&bag), "-o", s(&out), "--allow-recorded-files"];
        let err = refused_within(&args, 30, &[param]);
        // (No line of it whole: at most 16 characters of a cell.)
        assert!(!err.contains("root:x:0:0:root:/"), "{err}");
        assert!(!err.contains("daemon:x:1:1:daemon"), "{err}");
        // compare --replay is refused the same way.
        refused_within(
            &[
                "compare",
                s(&bag),
                "--measured",
                "/rig/accel_pinion:data",
                "--sample-rate",
                "25600",
                "--unit",
                "g",
                "--replay",
            ],
            30,
            &[param, "--allow-recorded-files"],
        );
    }
}

/// Every file read is capped: /dev/zero as a parameter file, a trace, or a
/// bag's metadata.yaml is a one-line error, in bounded time and memory.
#[test]
fn file_reads_are_capped() {
    let tmp = tempfile::tempdir().unwrap();
    refused_within(
        &["analyze", "--config", "/dev/zero"],
        30,
        &["/dev/zero", "MiB"],
    );
    refused_within(
        &[
            "analyze",
            "--set",
            "undulation.pinion.kind=measured",
            "--set",
            "undulation.pinion.trace_file=/dev/zero",
        ],
        30,
        &["undulation.pinion.trace_file", "MiB"],
    );
    refused_within(
        &[
            "analyze",
            "--set",
            "acoustics.transfer_function_file=/dev/zero",
        ],
        30,
        &["acoustics.transfer_function_file", "MiB"],
    );
    let bag = tmp.path().join("bag");
    std::fs::create_dir(&bag).unwrap();
    std::fs::copy("bags/runup/runup_0.mcap", bag.join("runup_0.mcap")).unwrap();
    std::os::unix::fs::symlink("/dev/zero", bag.join("metadata.yaml")).unwrap();
    let out = tmp.path().join("out");
    refused_within(
        &["replay", s(&bag), "-o", s(&out)],
        30,
        &["metadata.yaml", "MiB"],
    );
}

/// 100,000 nested `[` in a parameter file, a `--set` value or a bag's
/// metadata.yaml fail with a one-line depth error (checked before parsing).
#[test]
fn deeply_nested_yaml_is_refused_before_parsing() {
    let tmp = tempfile::tempdir().unwrap();
    let deep = "[".repeat(100_000);
    let config = tmp.path().join("deep.yaml");
    std::fs::write(
        &config,
        format!("/**:\n  ros__parameters:\n    x: {deep}\n"),
    )
    .unwrap();
    refused_within(
        &["analyze", "--config", s(&config)],
        30,
        &["deep.yaml", "nested deeper than 64"],
    );
    refused_within(
        &["geometry", "--config", s(&config)],
        30,
        &["nested deeper than 64"],
    );
    let set = format!("gear.module_mm={deep}");
    let err = refused_within(
        &["analyze", "--set", &set],
        30,
        &["gear.module_mm", "nested deeper than 64"],
    );
    assert!(err.len() < 400, "{err}");
    let bag = tmp.path().join("bag");
    std::fs::create_dir(&bag).unwrap();
    std::fs::copy("bags/runup/runup_0.mcap", bag.join("runup_0.mcap")).unwrap();
    let meta = std::fs::read_to_string("bags/runup/metadata.yaml").unwrap();
    std::fs::write(
        bag.join("metadata.yaml"),
        format!("{meta}  custom: {deep}\n"),
    )
    .unwrap();
    let out = tmp.path().join("out");
    refused_within(
        &["replay", s(&bag), "-o", s(&out)],
        30,
        &["metadata.yaml", "nested deeper than 64"],
    );
}

#[path = "unattended/bags.rs"]
mod bags;
