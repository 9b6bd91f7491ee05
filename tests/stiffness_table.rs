//! Tabulated pair stiffness (docs/model.md §3, source 2): CSV reading and writing,
//! interpolation in position and torque, rejection of bad files.

use std::io::Write;

use gearnoise::config::ParamSet;
use gearnoise::excitation::stiffness::{SimplifiedStiffness, StiffnessTable};
use gearnoise::excitation::{mean_mesh_stiffness, MeshModel, StiffnessSource};
use gearnoise::gear::GearPair;
use gearnoise::Error;

fn pair() -> GearPair {
    GearPair::from_params(&ParamSet::nasa_glenn().typed().gear).unwrap()
}

fn simplified(pair: &GearPair) -> SimplifiedStiffness {
    SimplifiedStiffness::new(64.2e6, 1.5, 0.02, pair.contact_ratio).unwrap()
}

/// The simplified k_pair sampled at 200 uniform positions plus its knots.
fn sampled_csv(pair: &GearPair) -> String {
    let s = simplified(pair);
    let mut u: Vec<f64> = (0..200)
        .map(|i| pair.contact_ratio * f64::from(i) / 199.0)
        .chain(s.breakpoints().iter().copied())
        .collect();
    u.sort_by(f64::total_cmp);
    u.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
    let mut out = String::from("roll_position,stiffness_n_per_m\n");
    for x in u {
        out.push_str(&format!("{x:?},{:?}\n", s.pair_stiffness(x)));
    }
    out
}

fn file_error(r: Result<StiffnessTable, Error>) -> (String, String, String) {
    match r {
        Err(Error::File { name, path, reason }) => (name, path, reason),
        other => panic!("expected a file error, got {other:?}"),
    }
}

#[test]
fn csv_round_trip() {
    let g = pair();
    let text = "# exported\nroll_position,stiffness_n_per_m,torque_nm\n\
                0.0,1.0e7,10.0\n0.8,3.3e7,10.0\n1.5710251866877494,2.0e7,10.0\n\
                0.0,2.0e7,40.0\n0.5,4.1e7,40.0\n1.2,3.9e7,40.0\n1.58,2.5e7,40.0\n";
    let table = StiffnessTable::from_csv_text(text, &g, "t.csv").unwrap();
    assert_eq!(table.curves.len(), 2);
    let again = StiffnessTable::from_csv_text(&table.to_csv(), &g, "again.csv").unwrap();
    assert_eq!(table, again);
    // Sampled simplified table: exact round trip too.
    let sampled = StiffnessTable::from_csv_text(&sampled_csv(&g), &g, "s.csv").unwrap();
    assert_eq!(
        StiffnessTable::from_csv_text(&sampled.to_csv(), &g, "s2.csv").unwrap(),
        sampled
    );
}

#[test]
fn sampled_table_reproduces_the_simplified_source() {
    let g = pair();
    let s = simplified(&g);
    let table = StiffnessTable::from_csv_text(&sampled_csv(&g), &g, "s.csv").unwrap();
    // The knots are rows, so linear interpolation is exact everywhere.
    for i in 0..=3000 {
        let u = g.contact_ratio * f64::from(i) / 3000.0;
        let (a, b) = (table.pair_stiffness(u, 22.6), s.pair_stiffness(u));
        assert!((a - b).abs() < 1e-6 * 64.2e6, "ū = {u}: {a} vs {b}");
    }
    assert_eq!(table.pair_stiffness(-0.01, 22.6), 0.0);
    assert_eq!(table.pair_stiffness(g.contact_ratio + 0.01, 22.6), 0.0);
    let source = StiffnessSource::Table(table);
    let mean = mean_mesh_stiffness(&source, &g, 22.6);
    assert!((mean - 64.2e6).abs() < 1e-6 * 64.2e6, "mean {mean}");
}

#[test]
fn roll_angle_column_converts_to_contact_position() {
    let g = pair();
    let by_pos =
        "roll_position,stiffness_n_per_m\n0,1e7\n0.3,4e7\n1.0,3e7\n1.5710251866877494,1e7\n";
    let mut by_angle = String::from("roll_angle_deg,stiffness_n_per_m\n");
    for (u, k) in [(0.0, 1e7), (0.3, 4e7), (1.0, 3e7), (g.contact_ratio, 1e7)] {
        let deg = g.pinion_roll_angle(g.u_at(u)).to_degrees();
        by_angle.push_str(&format!("{deg:?},{k:?}\n"));
    }
    // The reference pinion rolls 10.75° (SAP) to 30.95° (tip).
    assert!(by_angle.contains("\n10.75"), "{by_angle}");
    let a = StiffnessTable::from_csv_text(by_pos, &g, "pos.csv").unwrap();
    let b = StiffnessTable::from_csv_text(&by_angle, &g, "angle.csv").unwrap();
    for i in 0..=100 {
        let u = g.contact_ratio * f64::from(i) / 100.0;
        let (ka, kb) = (a.pair_stiffness(u, 0.0), b.pair_stiffness(u, 0.0));
        assert!((ka - kb).abs() < 1e-3, "ū = {u}: {ka} vs {kb}");
    }
    assert!((b.pair_stiffness(0.15, 0.0) - 2.5e7).abs() < 1e-3);
}

#[test]
fn load_dependent_table_interpolates_in_torque() {
    let g = pair();
    let s = g.contact_ratio;
    let text = format!(
        "torque_nm,roll_position,stiffness_n_per_m\n\
         20,0,1e7\n20,1,3e7\n20,{s:?},1e7\n\
         60,0,3e7\n60,1,7e7\n60,{s:?},3e7\n"
    );
    let t = StiffnessTable::from_csv_text(&text, &g, "load.csv").unwrap();
    let k = |u: f64, torque: f64| t.pair_stiffness(u, torque);
    assert!((k(1.0, 20.0) - 3e7).abs() < 1e-3);
    assert!((k(1.0, 60.0) - 7e7).abs() < 1e-3);
    assert!((k(1.0, 40.0) - 5e7).abs() < 1e-3);
    assert!((k(1.0, 30.0) - 4e7).abs() < 1e-3);
    assert!((k(0.5, 30.0) - 0.75 * 2e7 - 0.25 * 5e7).abs() < 1e-3);
    // Clamped at the end levels.
    assert!((k(1.0, 5.0) - 3e7).abs() < 1e-3);
    assert!((k(1.0, 90.4) - 7e7).abs() < 1e-3);
    // The mean mesh stiffness follows the torque.
    let src = StiffnessSource::Table(t.clone());
    let (lo, hi) = (
        mean_mesh_stiffness(&src, &g, 20.0),
        mean_mesh_stiffness(&src, &g, 60.0),
    );
    let mid = mean_mesh_stiffness(&src, &g, 40.0);
    assert!(lo < mid && mid < hi);
    assert!((mid - 0.5 * (lo + hi)).abs() < 1e-6 * mid);
}

#[test]
fn malformed_files_are_rejected_with_file_and_line() {
    let g = pair();
    let s = g.contact_ratio;
    let header = "roll_position,stiffness_n_per_m\n";
    let cases = [
        (
            format!("{header}0,1e7\n0.5,abc\n{s},1e7\n"),
            "line 3",
            "abc",
        ),
        (
            format!("{header}0,1e7\n0.5,nan\n{s},1e7\n"),
            "line 3",
            "nan",
        ),
        (
            format!("{header}0,1e7\n0.5\n{s},1e7\n"),
            "line 3",
            "1 fields",
        ),
        (
            format!("{header}0,1e7\n0.5,2e7,9\n{s},1e7\n"),
            "line 3",
            "3 fields",
        ),
        (
            format!("{header}0,1e7\n\n0.5,-2e7\n{s},1e7\n"),
            "line 4",
            "negative",
        ),
        (
            format!("{header}0,1e7\n0.5,2e7\n0.5,2e7\n{s},1e7\n"),
            "line 4",
            "increas",
        ),
        (
            format!("roll_position,k\n0,1e7\n{s},1e7\n"),
            "line 1",
            "stiffness_n_per_m",
        ),
        (
            "# c\nstiffness_n_per_m\n1e7\n2e7\n".to_string(),
            "line 2",
            "roll_position",
        ),
        (
            format!("roll_position,roll_angle_deg,stiffness_n_per_m\n0,10,1e7\n{s},31,1e7\n"),
            "line 1",
            "exactly one",
        ),
    ];
    for (text, line, what) in cases {
        let (name, path, reason) =
            file_error(StiffnessTable::from_csv_text(&text, &g, "bad_table.csv"));
        assert_eq!(name, "mesh.stiffness.table_file");
        assert_eq!(path, "bad_table.csv");
        assert!(reason.contains(line), "{reason:?} should name {line}");
        assert!(reason.contains(what), "{reason:?} should mention {what}");
    }
    // Whole-table problems name the file.
    for (text, what) in [
        ("".to_string(), "empty"),
        (header.to_string(), "no data rows"),
        (format!("{header}0.3,1e7\n{s},1e7\n"), "cover"),
        (format!("{header}0,1e7\n1.0,1e7\n"), "cover"),
        (format!("{header}0,0\n{s},0\n"), "zero"),
    ] {
        let (_, path, reason) = file_error(StiffnessTable::from_csv_text(&text, &g, "t.csv"));
        assert_eq!(path, "t.csv");
        assert!(reason.contains(what), "{reason:?} should mention {what}");
    }
}

#[test]
fn table_model_through_the_parameters() {
    let g = pair();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("k.csv");
    std::fs::File::create(&path)
        .unwrap()
        .write_all(sampled_csv(&g).as_bytes())
        .unwrap();
    let mut p = ParamSet::nasa_glenn();
    p.apply_set("mesh.stiffness.model=table").unwrap();
    p.apply_set(&format!("mesh.stiffness.table_file={}", path.display()))
        .unwrap();
    let table = MeshModel::from_params(&p.typed()).unwrap();
    assert!(matches!(table.stiffness, StiffnessSource::Table(_)));
    let reference = MeshModel::from_params(&ParamSet::nasa_glenn().typed()).unwrap();
    assert!((table.mean_stiffness - 64.2e6).abs() < 1e-6 * 64.2e6);
    for i in 0..500 {
        let phase = f64::from(i) / 500.0;
        let a = table.evaluate(phase, 510.5, 22.6).total_stiffness();
        let b = reference.evaluate(phase, 510.5, 22.6).total_stiffness();
        assert!((a - b).abs() < 1e-6 * b, "Φ = {phase}: {a} vs {b}");
    }
    // Without a file, or with a file that is not there, the model is refused.
    let mut q = ParamSet::nasa_glenn();
    q.apply_set("mesh.stiffness.model=table").unwrap();
    assert!(matches!(
        MeshModel::from_params(&q.typed()),
        Err(Error::InvalidParameter { ref name, .. }) if name == "mesh.stiffness.table_file"
    ));
    let missing = dir.path().join("missing.csv");
    q.apply_set(&format!("mesh.stiffness.table_file={}", missing.display()))
        .unwrap();
    match MeshModel::from_params(&q.typed()) {
        Err(Error::File { name, path, .. }) => {
            assert_eq!(name, "mesh.stiffness.table_file");
            assert!(path.ends_with("missing.csv"));
        }
        other => panic!("expected a file error, got {other:?}"),
    }
}

#[test]
fn table_file_in_yaml_resolves_against_the_yaml_folder() {
    let g = pair();
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("tables")).unwrap();
    std::fs::write(dir.path().join("tables/k.csv"), sampled_csv(&g)).unwrap();
    let yaml = dir.path().join("run.yaml");
    std::fs::write(
        &yaml,
        "/**:\n  ros__parameters:\n    mesh:\n      stiffness:\n        model: table\n        \
         table_file: tables/k.csv\n",
    )
    .unwrap();
    let mut p = ParamSet::nasa_glenn();
    p.apply_file(&yaml).unwrap();
    assert_eq!(
        std::path::Path::new(p.word("mesh.stiffness.table_file")),
        dir.path().join("tables/k.csv")
    );
    let m = MeshModel::from_params(&p.typed()).unwrap();
    assert!(matches!(m.stiffness, StiffnessSource::Table(_)));
}
