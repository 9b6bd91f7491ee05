//! The parameter registry, ROS 2 parameter YAML, `--set`, and the generated
//! reference files.

use std::collections::BTreeSet;
use std::path::Path;
use std::process::Command;

use gearnoise::config::{registry, ParamSet, Value};
use gearnoise::reports::parameters::{parameters_markdown, parameters_yaml};
use gearnoise::Error;

const BIN: &str = env!("CARGO_BIN_EXE_gearnoise");

fn repo_file(rel: &str) -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(rel);
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn gearnoise_stdout(args: &[&str]) -> String {
    let out = Command::new(BIN).args(args).output().unwrap();
    assert!(out.status.success(), "gearnoise {args:?}: {out:?}");
    assert!(out.stderr.is_empty());
    String::from_utf8(out.stdout).unwrap()
}

/// Every parameter the issue asks for, written out.
const ISSUE_NAMES: &[&str] = &[
    "gear.pinion.teeth",
    "gear.gear.teeth",
    "gear.module_mm",
    "gear.pressure_angle_deg",
    "gear.center_distance_mm",
    "gear.face_width_mm",
    "gear.pinion.outside_diameter_mm",
    "gear.gear.outside_diameter_mm",
    "gear.pinion.root_diameter_mm",
    "gear.gear.root_diameter_mm",
    "gear.youngs_modulus_gpa",
    "gear.poisson_ratio",
    "gear.tip_relief.start_roll_angle_deg",
    "gear.tip_relief.amount_um",
    "inertia.pinion.mass_kg",
    "inertia.pinion.polar_inertia_kg_m2",
    "inertia.gear.mass_kg",
    "inertia.gear.polar_inertia_kg_m2",
    "bearings.pinion.kx_mn_per_m",
    "bearings.pinion.ky_mn_per_m",
    "bearings.gear.kx_mn_per_m",
    "bearings.gear.ky_mn_per_m",
    "bearings.damping_ratio",
    "mesh.stiffness.model",
    "mesh.stiffness.mean_mn_per_m",
    "mesh.stiffness.double_to_single_ratio",
    "mesh.stiffness.ramp_width",
    "mesh.stiffness.table_file",
    "mesh.damping_ratio",
    "friction.model",
    "friction.mu0",
    "friction.viscosity_mpa_s",
    "friction.roughness_um",
    "friction.smoothing_per_m",
    "undulation.pinion.kind",
    "undulation.pinion.amplitude_um",
    "undulation.pinion.harmonic",
    "undulation.pinion.wavenumber_per_m",
    "undulation.pinion.coordinate",
    "undulation.pinion.phase_rad",
    "undulation.pinion.phase_distribution",
    "undulation.pinion.seed",
    "undulation.pinion.phases_rad",
    "undulation.pinion.heights_um",
    "undulation.pinion.trace_file",
    "undulation.gear.kind",
    "undulation.gear.amplitude_um",
    "undulation.gear.harmonic",
    "undulation.gear.wavenumber_per_m",
    "undulation.gear.coordinate",
    "undulation.gear.phase_rad",
    "undulation.gear.phase_distribution",
    "undulation.gear.seed",
    "undulation.gear.phases_rad",
    "undulation.gear.heights_um",
    "undulation.gear.trace_file",
    "excitation",
    "operating.speed_rpm",
    "operating.torque_nm",
    "acoustics.gamma_x_pa_per_g",
    "acoustics.gamma_y_pa_per_g",
    "acoustics.transfer_function_file",
];

/// Parameters added by the dynamics issue (analysis options).
const ANALYSIS_NAMES: &[&str] = &[
    "analysis.model",
    "analysis.freeze",
    "analysis.contact_loss",
    "analysis.damping",
    "analysis.modal_damping_ratio",
    "analysis.harmonics",
    "analysis.steps_per_cycle",
    // Added with the replay benchmark work (issue 5): the transient model's step cap.
    "analysis.max_step_us",
    // Added with the Taylor-series integrator (issue 16): taylor or rk4.
    "analysis.integrator",
];

/// The node's block loop and recording parameters (issues 4 and 5 leave the names to us).
const NODE_NAMES: &[&str] = &[
    "use_sim_time",
    "node.block_duration_ms",
    "node.sample_rate_hz",
    "node.interpolation",
    "node.input_timeout_s",
    "node.max_stamp_skew_s",
    "node.harmonics_rate_hz",
    "node.order_revolutions",
    "node.max_speed_rpm",
    "node.min_torque_nm",
    "node.max_torque_nm",
    "node.joint_name",
    "record.dir",
    "record.compression",
    "record.flush_interval_s",
    "record.split_size_mb",
    "record.split_duration_s",
    "compare.measured_topic",
    "compare.measured_type",
    "compare.measured_field",
    "compare.unit",
    "compare.sensitivity",
    "compare.sample_rate_hz",
    "compare.delay_s",
    "compare.predicted_field",
    // The live view, named by issue 17.
    "live.enabled",
    "live.address",
    "live.port",
];

#[test]
fn every_issue_listed_parameter_exists() {
    let defaults = ParamSet::nasa_glenn();
    for name in ISSUE_NAMES {
        assert!(registry::find(name).is_some(), "`{name}` is not registered");
        let _ = defaults.get(name);
    }
    let registered: BTreeSet<&str> = registry::all().map(|s| s.name).collect();
    assert_eq!(registered.len(), registry::all().count(), "duplicate names");
    let listed: BTreeSet<&str> = ISSUE_NAMES
        .iter()
        .chain(ANALYSIS_NAMES)
        .chain(NODE_NAMES)
        .copied()
        .collect();
    assert_eq!(registered, listed, "registry and issue list differ");
}

#[test]
fn defaults_are_the_nasa_glenn_preset() {
    let p = ParamSet::nasa_glenn();
    let expect = [
        ("inertia.pinion.mass_kg", 0.32),
        ("inertia.gear.polar_inertia_kg_m2", 3.71e-4),
        ("bearings.pinion.kx_mn_per_m", 23.0),
        ("bearings.pinion.ky_mn_per_m", 11.5),
        ("bearings.gear.kx_mn_per_m", 6.9),
        ("bearings.gear.ky_mn_per_m", 6.9),
        ("mesh.stiffness.mean_mn_per_m", 64.2),
        ("mesh.stiffness.double_to_single_ratio", 1.5),
        ("mesh.stiffness.ramp_width", 0.02),
        ("mesh.damping_ratio", 0.05),
        ("bearings.damping_ratio", 0.05),
        ("friction.mu0", 0.04),
        ("operating.speed_rpm", 4875.0),
        ("operating.torque_nm", 22.6),
        ("acoustics.gamma_x_pa_per_g", 0.4),
        ("acoustics.gamma_y_pa_per_g", 0.2),
        ("gear.module_mm", 3.175),
        ("gear.center_distance_mm", 88.9),
        ("gear.face_width_mm", 6.35),
    ];
    for (name, v) in expect {
        assert_eq!(p.f64(name), v, "{name}");
    }
    assert_eq!(p.int("gear.pinion.teeth"), 28);
    assert_eq!(p.word("friction.model"), "coulomb");
    assert_eq!(p.word("mesh.stiffness.model"), "simplified");
    assert_eq!(p.word("undulation.pinion.kind"), "smooth");
    assert_eq!(ParamSet::preset("nasa-glenn").unwrap(), p);
    assert!(ParamSet::preset("nasa_glen").is_err());
}

/// The names in the first column of the Markdown table.
fn doc_names(md: &str) -> Vec<String> {
    md.lines()
        .filter_map(|l| l.strip_prefix("| `"))
        .map(|l| l.split('`').next().unwrap().to_string())
        .collect()
}

#[test]
fn parameters_doc_matches_the_registry_and_the_command() {
    let doc = repo_file("docs/parameters.md");
    let names = doc_names(&doc);
    let registered: Vec<String> = registry::all().map(|s| s.name.to_string()).collect();
    assert_eq!(names, registered, "docs/parameters.md rows vs registry");
    assert_eq!(
        doc,
        gearnoise_stdout(&["params"]),
        "regenerate with `gearnoise params`"
    );
    assert_eq!(doc, parameters_markdown());
    // Each row shows the accepted range of its parameter.
    for spec in registry::all() {
        let accepted = registry::accepted(&spec.kind).replace('|', "\\|");
        let row = doc
            .lines()
            .find(|l| l.starts_with(&format!("| `{}` |", spec.name)))
            .unwrap();
        assert!(row.contains(&accepted), "{row}");
    }
}

#[test]
fn launch_config_matches_the_command_and_loads_to_the_preset() {
    let yaml = repo_file("launch-configs/nasa_glenn.yaml");
    assert_eq!(
        yaml,
        gearnoise_stdout(&["params", "--yaml"]),
        "regenerate with `gearnoise params --yaml`"
    );
    let mut p = ParamSet::nasa_glenn();
    // Start from something else so that every value must come from the file.
    for s in [
        "operating.speed_rpm=1000",
        "gear.pinion.teeth=31",
        "friction.model=xu_ehl",
        "undulation.gear.phases_rad=[1.0]",
    ] {
        p.apply_set(s).unwrap();
    }
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("launch-configs/nasa_glenn.yaml");
    p.apply_file(&path).unwrap();
    assert_eq!(p, ParamSet::nasa_glenn());
    // Every parameter is spelled out in the file.
    for spec in registry::all() {
        let leaf = spec.name.rsplit('.').next().unwrap();
        assert!(yaml.contains(&format!("{leaf}: ")), "{} missing", spec.name);
    }
}

#[test]
fn yaml_writer_round_trips() {
    let mut p = ParamSet::nasa_glenn();
    for s in [
        "gear.pinion.teeth=23",
        "gear.module_mm=0.1",
        "gear.youngs_modulus_gpa=1e-7",
        "operating.torque_nm=0.30000000000000004",
        "operating.speed_rpm=99999.99999",
        "acoustics.gamma_x_pa_per_g=1.0e6",
        "friction.smoothing_per_m=123456789.0",
        "friction.model=none",
        "excitation=ste",
        "undulation.pinion.kind=random_phase",
        "undulation.pinion.phases_rad=[0.1, -2.5, 3.0e-9, 7]",
        "undulation.gear.heights_um=[]",
        "undulation.gear.seed=9007199254740991",
        "undulation.gear.phase_rad=-1000",
        "mesh.stiffness.table_file=/data/k tables/pair 1.csv",
    ] {
        p.apply_set(s).unwrap_or_else(|e| panic!("{s}: {e}"));
    }
    let text = parameters_yaml(&p);
    let mut q = ParamSet::nasa_glenn();
    q.apply_yaml_text(&text, "round.yaml", None).unwrap();
    assert_eq!(q, p, "{text}");
    assert_eq!(q.f64("gear.youngs_modulus_gpa"), 1e-7);
    // Paths that YAML would misread if written plain.
    for path in [
        "123",
        "true",
        "/d/x: y.csv",
        "/d/a #b.csv",
        "[k].csv",
        "'q'.csv",
        "~",
    ] {
        let mut p = ParamSet::nasa_glenn();
        let quoted = format!("{path:?}");
        let body = format!("acoustics:\n  transfer_function_file: {quoted}\n");
        p.apply_yaml_text(&yaml_doc("/**", &body), "p.yaml", None)
            .unwrap_or_else(|e| panic!("{path}: {e}"));
        assert_eq!(p.word("acoustics.transfer_function_file"), path);
        let text = parameters_yaml(&p);
        let mut q = ParamSet::nasa_glenn();
        q.apply_yaml_text(&text, "round.yaml", None)
            .unwrap_or_else(|e| panic!("{path}: {e}\n{text}"));
        assert_eq!(q, p, "{path}");
    }
    assert_eq!(
        q.floats("undulation.pinion.phases_rad"),
        &[0.1, -2.5, 3.0e-9, 7.0]
    );
    assert_eq!(q.f64("operating.torque_nm"), 0.30000000000000004);
}

fn yaml_doc(node: &str, body: &str) -> String {
    let mut out = format!("{node}:\n  ros__parameters:\n");
    for line in body.lines() {
        out.push_str("    ");
        out.push_str(line);
        out.push('\n');
    }
    out
}

const BODY: &str = "operating:\n  speed_rpm: 3000\n  torque_nm: 45.2\n\
                    gear:\n  pinion:\n    teeth: 30\n  tip_relief:\n    amount_um: 5.0\n\
                    undulation:\n  pinion:\n    phases_rad: [0.1, 0.2]\n\
                    friction:\n  model: xu_ehl\n";

const SETS: [&str; 6] = [
    "operating.speed_rpm=3000",
    "operating.torque_nm=45.2",
    "gear.pinion.teeth=30",
    "gear.tip_relief.amount_um=5.0",
    "undulation.pinion.phases_rad=[0.1, 0.2]",
    "friction.model=xu_ehl",
];

#[test]
fn nested_keys_are_dotted_names_for_any_node() {
    let mut by_set = ParamSet::nasa_glenn();
    for s in SETS {
        by_set.apply_set(s).unwrap();
    }
    assert_ne!(by_set, ParamSet::nasa_glenn());
    for node in ["/**", "gearnoise", "/gearnoise_node", "\"/rig/gearnoise\""] {
        let mut p = ParamSet::nasa_glenn();
        p.apply_yaml_text(&yaml_doc(node, BODY), "n.yaml", None)
            .unwrap_or_else(|e| panic!("node {node}: {e}"));
        assert_eq!(p, by_set, "node {node}");
    }
    // Flow maps and dotted keys inside the file mean the same.
    let mut p = ParamSet::nasa_glenn();
    let flow = "operating: {speed_rpm: 3000, torque_nm: 45.2}\ngear.pinion.teeth: 30\n\
                gear: {tip_relief: {amount_um: 5.0}}\nundulation.pinion.phases_rad: [0.1, 0.2]\n\
                friction: {model: xu_ehl}\n";
    p.apply_yaml_text(&yaml_doc("/**", flow), "f.yaml", None)
        .unwrap();
    assert_eq!(p, by_set);
    // Later files override earlier ones, --set overrides files.
    let mut p = ParamSet::nasa_glenn();
    p.apply_yaml_text(&yaml_doc("/**", BODY), "1.yaml", None)
        .unwrap();
    p.apply_yaml_text(
        &yaml_doc("/**", "operating:\n  speed_rpm: 2044\n"),
        "2.yaml",
        None,
    )
    .unwrap();
    assert_eq!(p.f64("operating.speed_rpm"), 2044.0);
    assert_eq!(p.f64("operating.torque_nm"), 45.2);
    p.apply_set("operating.speed_rpm=2604").unwrap();
    assert_eq!(p.f64("operating.speed_rpm"), 2604.0);
}

#[test]
fn set_takes_yaml_flow_arrays() {
    let mut p = ParamSet::nasa_glenn();
    p.apply_set("undulation.pinion.phases_rad=[0.1,0.2, 3]")
        .unwrap();
    assert_eq!(p.floats("undulation.pinion.phases_rad"), &[0.1, 0.2, 3.0]);
    assert_eq!(
        p.get("undulation.pinion.phases_rad"),
        &Value::FloatList(vec![0.1, 0.2, 3.0])
    );
    p.apply_set("undulation.pinion.phases_rad=[]").unwrap();
    assert!(p.floats("undulation.pinion.phases_rad").is_empty());
    p.apply_set("undulation.gear.heights_um=[1.5e0, 2]")
        .unwrap();
    assert_eq!(p.floats("undulation.gear.heights_um"), &[1.5, 2.0]);
    for bad in [
        "undulation.pinion.phases_rad=[0.1, abc]",
        "undulation.pinion.phases_rad=[0.1, .nan]",
        "undulation.pinion.phases_rad=[[0.1]]",
        "undulation.pinion.phases_rad=0.1",
        "undulation.pinion.phases_rad=[0.1",
    ] {
        match p.apply_set(bad) {
            Err(Error::InvalidParameter { name, value, .. }) => {
                assert_eq!(name, "undulation.pinion.phases_rad");
                let written = bad.split_once('=').unwrap().1;
                let plain = |s: &str| s.replace([' ', '"'], "");
                assert_eq!(plain(&value), plain(written), "{bad}");
            }
            other => panic!("{bad}: expected InvalidParameter, got {other:?}"),
        }
    }
    // A failed --set leaves the value alone.
    assert_eq!(p.floats("undulation.gear.heights_um"), &[1.5, 2.0]);
}

fn unknown_name(r: Result<(), Error>) -> (String, String) {
    match r {
        Err(Error::UnknownParameter { name, hint, .. }) => (name, hint),
        other => panic!("expected UnknownParameter, got {other:?}"),
    }
}

#[test]
fn unknown_names_never_fall_back_to_defaults() {
    let mut p = ParamSet::nasa_glenn();
    let (name, hint) = unknown_name(p.apply_set("operating.sped_rpm=3000"));
    assert_eq!(name, "operating.sped_rpm");
    assert!(hint.contains("operating.speed_rpm"), "{hint}");
    for (body, key) in [
        ("operating:\n  sped_rpm: 3000\n", "operating.sped_rpm"),
        ("opertaing:\n  speed_rpm: 3000\n", "opertaing.speed_rpm"),
        ("opertaing: {}\n", "opertaing"),
        ("operating:\n  speed_rpm: 3000\n  x: {}\n", "operating.x"),
        ("operating:\n", "operating"),
        (
            "gear:\n  pinion:\n    teeth: 30\n    tooth: 31\n",
            "gear.pinion.tooth",
        ),
        ("speed_rpm: 3000\n", "speed_rpm"),
        ("operating.speed_rpm.x: 3\n", "operating.speed_rpm.x"),
    ] {
        let mut q = ParamSet::nasa_glenn();
        let (name, _) = unknown_name(q.apply_yaml_text(&yaml_doc("/**", body), "u.yaml", None));
        assert_eq!(name, key, "{body}");
    }
    // Empty groups of real parameters are fine.
    let mut q = ParamSet::nasa_glenn();
    q.apply_yaml_text(
        &yaml_doc("/**", "operating: {}\ngear:\n  pinion: {}\n"),
        "e.yaml",
        None,
    )
    .unwrap();
    assert_eq!(q, ParamSet::nasa_glenn());
}

#[test]
fn wrong_values_are_rejected_with_name_value_and_range() {
    let cases = [
        (
            "operating.speed_rpm=abc",
            "operating.speed_rpm",
            "\"abc\"",
            "[0, 100000]",
        ),
        (
            "operating.speed_rpm=.nan",
            "operating.speed_rpm",
            ".nan",
            "[0, 100000]",
        ),
        (
            "operating.speed_rpm=.inf",
            "operating.speed_rpm",
            ".inf",
            "[0, 100000]",
        ),
        (
            "operating.speed_rpm=-1",
            "operating.speed_rpm",
            "-1",
            "[0, 100000]",
        ),
        (
            "gear.pinion.teeth=9",
            "gear.pinion.teeth",
            "9",
            "[10, 1000]",
        ),
        (
            "gear.pinion.teeth=28.5",
            "gear.pinion.teeth",
            "28.5",
            "[10, 1000]",
        ),
        ("gear.module_mm=0", "gear.module_mm", "0", "(0, 100]"),
        (
            "friction.model=Coulomb",
            "friction.model",
            "\"Coulomb\"",
            "coulomb",
        ),
        ("friction.model=1", "friction.model", "1", "coulomb"),
        (
            "mesh.stiffness.table_file=[a]",
            "mesh.stiffness.table_file",
            "[\"a\"]",
            "path",
        ),
        (
            "gear.poisson_ratio=0.5",
            "gear.poisson_ratio",
            "0.5",
            "[0, 0.49]",
        ),
        (
            "undulation.gear.seed=-1",
            "undulation.gear.seed",
            "-1",
            "integer",
        ),
        // Integers beyond 64 bits: the parameter's range, not the YAML parser's type.
        (
            "analysis.steps_per_cycle=99999999999999999999",
            "analysis.steps_per_cycle",
            "99999999999999999999",
            "an integer in [16, 65536]",
        ),
        (
            "analysis.steps_per_cycle=-99999999999999999999",
            "analysis.steps_per_cycle",
            "-99999999999999999999",
            "an integer in [16, 65536]",
        ),
        (
            "operating.speed_rpm=99999999999999999999",
            "operating.speed_rpm",
            "99999999999999999999",
            "[0, 100000]",
        ),
    ];
    for (set, want_name, want_value, want_accepted) in cases {
        let mut p = ParamSet::nasa_glenn();
        match p.apply_set(set) {
            Err(Error::InvalidParameter {
                name,
                value,
                accepted,
            }) => {
                assert_eq!(name, want_name, "{set}");
                assert_eq!(value, want_value, "{set}");
                assert!(accepted.contains(want_accepted), "{set}: {accepted}");
            }
            other => panic!("{set}: expected InvalidParameter, got {other:?}"),
        }
        assert_eq!(p, ParamSet::nasa_glenn(), "{set} changed the set");
    }
    // The same through a YAML file.
    let mut p = ParamSet::nasa_glenn();
    let r = p.apply_yaml_text(
        &yaml_doc("/**", "operating:\n  torque_nm: .nan\n"),
        "x",
        None,
    );
    assert!(
        matches!(r, Err(Error::InvalidParameter { ref name, .. }) if name == "operating.torque_nm")
    );
    let r = p.apply_yaml_text(
        &yaml_doc(
            "/**",
            "analysis:\n  steps_per_cycle: 99999999999999999999\n",
        ),
        "x",
        None,
    );
    assert!(
        matches!(r, Err(Error::InvalidParameter { ref name, ref accepted, .. })
            if name == "analysis.steps_per_cycle" && accepted == "an integer in [16, 65536]"),
        "{r:?}"
    );
    for bad in [
        "",
        "just text",
        "/**:\n  params: {}\n",
        "/**: 3\n",
        "/**:\n  ros__parameters: 3\n",
    ] {
        assert!(p.apply_yaml_text(bad, "bad.yaml", None).is_err(), "{bad:?}");
    }
}
