//! Unattended on any input (issue 13): hostile bags, parameters and files
//! end in bounded time with a one-line error or a correct result.

mod common;

use std::path::Path;

use common::bags::edited_bag;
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
