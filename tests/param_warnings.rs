//! A parameter set to a non-default value that the chosen model does not use
//! gives a one-line warning on stderr (issue 19); the command still runs.

use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_gearnoise");

fn stderr_of(sets: &[&str]) -> String {
    let mut cmd = Command::new(BIN);
    cmd.arg("analyze");
    for s in sets {
        cmd.args(["--set", s]);
    }
    let out = cmd.output().unwrap();
    assert!(out.status.success(), "{out:?}");
    String::from_utf8(out.stderr).unwrap()
}

#[test]
fn inapplicable_parameters_warn_in_one_line_each() {
    let err = stderr_of(&["analysis.model=6dof-lti", "analysis.freeze=[stiffness]"]);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.starts_with("gearnoise: warning: analysis.freeze = [stiffness] has no effect")
            && err.contains("LTV models"),
        "{err}"
    );
    let err = stderr_of(&["analysis.modal_damping_ratio=0.1"]);
    assert!(
        err.contains("analysis.modal_damping_ratio") && err.contains("analysis.damping = modal"),
        "{err}"
    );
    let err = stderr_of(&[
        "mesh.stiffness.model=analytical",
        "mesh.stiffness.ramp_width=0.05",
    ]);
    assert!(err.contains("mesh.stiffness.ramp_width"), "{err}");
    let err = stderr_of(&["friction.viscosity_mpa_s=30"]);
    assert!(err.contains("friction.viscosity_mpa_s"), "{err}");
}

#[test]
fn applicable_parameters_are_silent() {
    assert_eq!(stderr_of(&[]), "");
    // Modal damping now applies to the default 6DOF LTV.
    assert_eq!(
        stderr_of(&["analysis.damping=modal", "analysis.modal_damping_ratio=0.1"]),
        ""
    );
    assert_eq!(stderr_of(&["analysis.freeze=[friction]"]), "");
    assert_eq!(
        stderr_of(&[
            "friction.model=benedict_kelley",
            "friction.viscosity_mpa_s=30"
        ]),
        ""
    );
}
