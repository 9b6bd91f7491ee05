//! Transfer functions and sound pressure levels (docs/model.md §9).

use std::path::Path;

use gearnoise::acoustics::transfer::{db_to_pa_per_g, pa_per_g_to_db};
use gearnoise::acoustics::{harmonic_spl, spl_at, Axis, SplLevels, TransferFunction};
use gearnoise::config::ParamSet;
use gearnoise::Error;
use rustfft::num_complex::Complex;

const G: f64 = 9.80665;

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

fn file_reason(e: &Error) -> (&str, &str, &str) {
    match e {
        Error::File { name, path, reason } => (name, path, reason),
        other => panic!("expected a file error, got {other:?}"),
    }
}

#[test]
fn default_constants_are_86_and_80_db() {
    let tf = TransferFunction::from_params(&ParamSet::nasa_glenn().typed().acoustics).unwrap();
    let (lx, ly) = tf.magnitudes_db(2275.0).unwrap();
    assert!(close(lx, 86.0206, 1e-4), "{lx}");
    assert!(close(ly, 80.0000, 1e-4), "{ly}");
    assert!(close(pa_per_g_to_db(0.4), 86.0206, 1e-4));
    assert!(close(db_to_pa_per_g(pa_per_g_to_db(0.2)), 0.2, 1e-15));
    assert_eq!(tf.gamma(Axis::X, 1.0e5).unwrap(), Complex::new(0.4, 0.0));
    assert_eq!(tf.covered_range_hz(), None);
    // 1 g rms (√2 g peak) through 0.4 Pa/g gives 0.4 Pa rms = 86.02 dB.
    let s = spl_at(
        &tf,
        2275.0,
        std::f64::consts::SQRT_2 * G,
        std::f64::consts::SQRT_2 * G,
    )
    .unwrap();
    assert!(close(s.x, 86.0206, 1e-4), "{s:?}");
    assert!(close(s.y, 80.0000, 1e-4), "{s:?}");
}

#[test]
fn phase_range_of_85_and_80_db_is_83_3_to_86_2() {
    let s = SplLevels::from_levels(85.0, 80.0);
    assert_eq!((s.x, s.y), (85.0, 80.0));
    assert!(close(s.min, 83.3, 0.05), "{s:?}");
    assert!(close(s.max, 86.2, 0.05), "{s:?}");
    assert!(
        close(s.min, 83.3494, 1e-3) && close(s.max, 86.1933, 1e-3),
        "{s:?}"
    );
    // The same through pressures: Γ = 1 Pa/g both ways, accelerations chosen
    // so the path levels are 85 and 80 dB.
    let tf = TransferFunction::constant(1.0, 1.0).unwrap();
    let a_for = |l: f64| db_to_pa_per_g(l) * std::f64::consts::SQRT_2 * G;
    let p = spl_at(&tf, 1000.0, a_for(85.0), Complex::new(0.0, a_for(80.0))).unwrap();
    for (a, b) in [(p.x, 85.0), (p.y, 80.0), (p.min, s.min), (p.max, s.max)] {
        assert!(close(a, b, 1e-9), "{p:?} vs {s:?}");
    }
}

#[test]
fn doubling_acceleration_adds_6_02_db() {
    let tf = TransferFunction::constant(0.4, 0.2).unwrap();
    let one = spl_at(&tf, 500.0, Complex::new(3.0, 4.0), 2.0).unwrap();
    let two = spl_at(&tf, 500.0, Complex::new(6.0, 8.0), 4.0).unwrap();
    let six = 20.0 * 2f64.log10();
    for (a, b) in [
        (one.x, two.x),
        (one.y, two.y),
        (one.min, two.min),
        (one.max, two.max),
    ] {
        assert!(close(b - a, six, 1e-9), "{a} -> {b}");
    }
    assert!(close(six, 6.0206, 1e-4));
    // Magnitude and complex amplitudes of equal modulus give equal levels.
    let mag = spl_at(&tf, 500.0, 5.0, 2.0).unwrap();
    assert!(close(mag.x, one.x, 1e-12));
}

#[test]
fn zero_amplitudes_give_negative_infinity_and_json_null() {
    let tf = TransferFunction::constant(0.4, 0.2).unwrap();
    let s = spl_at(&tf, 100.0, 1.0, 0.0).unwrap();
    assert!(s.x.is_finite());
    assert_eq!(s.y, f64::NEG_INFINITY);
    assert_eq!((s.min, s.max), (s.x, s.x));
    let z = spl_at(&tf, 100.0, 0.0, 0.0).unwrap();
    for v in [z.x, z.y, z.min, z.max] {
        assert_eq!(v, f64::NEG_INFINITY);
    }
    // Equal path pressures can cancel completely: L_min = -inf, never NaN.
    let eq = SplLevels::from_levels(80.0, 80.0);
    assert_eq!(eq.min, f64::NEG_INFINITY);
    let json = serde_json::to_string(&s).unwrap();
    assert!(json.contains("\"y\":null"), "{json}");
    let back: SplLevels = serde_json::from_str(&json).unwrap();
    assert_eq!(back, s);
    assert_eq!(s.to_json()["y"], serde_json::Value::Null);
    assert!(spl_at(&tf, 100.0, f64::NAN, 0.0).is_err());
}

#[test]
fn harmonic_spl_uses_n_times_mesh_frequency() {
    let tf = TransferFunction::from_csv_text(
        "frequency_hz,magnitude_db\n100,80\n200,90\n300,100\n",
        "t.csv",
    )
    .unwrap();
    let a = [Complex::new(G * std::f64::consts::SQRT_2 * 20e-6, 0.0); 3];
    // |Γ| at n·100 Hz is 80/90/100 dB re 20 µPa/g; a = √2·g·2e-5 (peak) gives
    // p_rms = Γ·2e-5 Pa, so L = |Γ|_dB + 20 log10(2e-5).
    let levels = harmonic_spl(&tf, 100.0, &a, &[]).unwrap();
    let offset = 20.0 * 20e-6f64.log10();
    for (n, s) in levels.iter().enumerate() {
        assert!(close(s.x, 80.0 + 10.0 * n as f64 + offset, 1e-9), "{s:?}");
        assert_eq!(s.y, f64::NEG_INFINITY);
    }
    assert!(harmonic_spl(&tf, 100.0, &[a[0]; 4], &[]).is_err());
}

#[test]
fn csv_magnitude_pa_per_g_applies_to_both_directions() {
    let tf = TransferFunction::from_csv_text(
        "frequency_hz,magnitude_pa_per_g\n1000,0.2\n2000,2.0\n",
        "pa.csv",
    )
    .unwrap();
    let (x, y) = tf.gammas(1000.0).unwrap();
    assert!(close(x.norm(), 0.2, 1e-12) && close(y.norm(), 0.2, 1e-12));
    // Interpolation is linear in dB: half-way between 0.2 and 2.0 Pa/g is +10 dB.
    let (lx, _) = tf.magnitudes_db(1500.0).unwrap();
    assert!(close(lx, pa_per_g_to_db(0.2) + 10.0, 1e-9), "{lx}");
    assert_eq!(tf.covered_range_hz(), Some((1000.0, 2000.0)));
    assert_eq!(tf.source_file(), Some("pa.csv"));
}

#[test]
fn csv_magnitude_db_and_per_direction_columns() {
    let tf = TransferFunction::from_csv_text(
        "# comment\nfrequency_hz,magnitude_db\n\n10,60\n20,70\n",
        "db.csv",
    )
    .unwrap();
    assert_eq!(tf.magnitudes_db(10.0).unwrap(), (60.0, 60.0));
    assert!(close(tf.magnitudes_db(12.5).unwrap().0, 62.5, 1e-12));

    let tf = TransferFunction::from_csv_text(
        "frequency_hz,magnitude_x_pa_per_g,magnitude_y_db\n10,0.4,50\n20,0.4,70\n",
        "dir.csv",
    )
    .unwrap();
    let (lx, ly) = tf.magnitudes_db(15.0).unwrap();
    assert!(close(lx, pa_per_g_to_db(0.4), 1e-12) && close(ly, 60.0, 1e-12));

    let tf = TransferFunction::from_csv_text(
        "frequency_hz,magnitude_x_db,magnitude_y_db\n10,60,40\n20,70,50\n",
        "dir2.csv",
    )
    .unwrap();
    assert_eq!(tf.magnitudes_db(20.0).unwrap(), (70.0, 50.0));
}

#[test]
fn csv_phase_columns() {
    let tf = TransferFunction::from_csv_text(
        "frequency_hz,magnitude_db,phase_deg\n100,80,0\n200,80,90\n",
        "ph.csv",
    )
    .unwrap();
    let (m, p) = tf.magnitude_db_phase_deg(Axis::Y, 150.0).unwrap();
    assert!(close(m, 80.0, 1e-12) && close(p, 45.0, 1e-12));
    let g = tf.gamma(Axis::X, 200.0).unwrap();
    assert!(
        close(g.re, 0.0, 1e-12) && close(g.im, db_to_pa_per_g(80.0), 1e-12),
        "{g}"
    );

    let tf = TransferFunction::from_csv_text(
        "frequency_hz,magnitude_db,phase_x_deg,phase_y_deg\n100,80,-30,180\n200,80,-90,0\n",
        "ph2.csv",
    )
    .unwrap();
    assert_eq!(tf.magnitude_db_phase_deg(Axis::X, 200.0).unwrap().1, -90.0);
    assert!(close(
        tf.magnitude_db_phase_deg(Axis::Y, 125.0).unwrap().1,
        135.0,
        1e-12
    ));
    // The relative phase of Γ does not change the min–max range: the same magnitudes
    // without phases (Γ real) give the same path levels and the same range.
    let no_phase = TransferFunction::from_csv_text(
        "frequency_hz,magnitude_db\n100,80\n200,80\n",
        "no_phase.csv",
    )
    .unwrap();
    for (ax, ay) in [
        (Complex::new(1.0, 0.0), Complex::new(1.0, 0.0)),
        (Complex::new(0.3, -2.0), Complex::new(0.0, 0.7)),
    ] {
        let a = spl_at(&tf, 150.0, ax, ay).unwrap();
        let b = spl_at(&no_phase, 150.0, ax, ay).unwrap();
        assert!(a.min < a.max, "{a:?}");
        for (u, v) in [(a.x, b.x), (a.y, b.y), (a.min, b.min), (a.max, b.max)] {
            // (equal path levels give a range down to −∞ dB)
            assert!(
                u == v || close(u, v, 1e-9),
                "with phases {a:?}, without {b:?}"
            );
        }
    }
}

#[test]
fn malformed_csv_row_names_file_and_line() {
    let e = TransferFunction::from_csv_text(
        "frequency_hz,magnitude_db\n100,80\n200,eighty\n",
        "bad.csv",
    )
    .unwrap_err();
    let (name, path, reason) = file_reason(&e);
    assert_eq!(
        (name, path),
        ("acoustics.transfer_function_file", "bad.csv")
    );
    assert!(
        reason.contains("line 3") && reason.contains("magnitude_db"),
        "{reason}"
    );
    let shown = e.to_string();
    assert!(
        shown.contains("bad.csv") && shown.contains("line 3"),
        "{shown}"
    );

    let e = TransferFunction::from_csv_text("frequency_hz,magnitude_db\n100,80,1\n", "short.csv")
        .unwrap_err();
    assert!(file_reason(&e).2.contains("line 2"), "{e}");

    for (text, wanted) in [
        (
            "frequency_hz,magnitude_dB\n1,2\n",
            "unknown column `magnitude_dB`",
        ),
        (
            "frequency_hz,phase_deg\n1,2\n",
            "no magnitude column for direction x",
        ),
        (
            "frequency_hz,magnitude_db,magnitude_x_db\n1,2,3\n",
            "ambiguous magnitude for direction x",
        ),
        (
            "frequency_hz,magnitude_db,phase_deg,phase_y_deg\n1,2,3,4\n",
            "ambiguous phase for direction y",
        ),
        ("frequency_hz,magnitude_pa_per_g\n1,0\n", "must be > 0"),
        ("magnitude_db\n1\n", "missing column `frequency_hz`"),
    ] {
        let e = TransferFunction::from_csv_text(text, "c.csv").unwrap_err();
        assert!(file_reason(&e).2.contains(wanted), "{e} / {wanted}");
    }
}

#[test]
fn non_increasing_frequency_is_rejected() {
    for text in [
        "frequency_hz,magnitude_db\n100,80\n100,81\n",
        "frequency_hz,magnitude_db\n100,80\n200,81\n150,82\n",
    ] {
        let e = TransferFunction::from_csv_text(text, "order.csv").unwrap_err();
        let (_, path, reason) = file_reason(&e);
        assert_eq!(path, "order.csv");
        assert!(reason.contains("increase strictly"), "{reason}");
        assert!(
            reason.contains("line 3") || reason.contains("line 4"),
            "{reason}"
        );
    }
}

#[test]
fn missing_file_is_a_file_error() {
    let mut p = ParamSet::nasa_glenn();
    p.apply_set("acoustics.transfer_function_file=/nonexistent/gamma.csv")
        .unwrap();
    let e = TransferFunction::from_params(&p.typed().acoustics).unwrap_err();
    assert_eq!(file_reason(&e).1, "/nonexistent/gamma.csv");
}

fn nasa_rig() -> TransferFunction {
    let yaml = Path::new(env!("CARGO_MANIFEST_DIR")).join("launch-configs/nasa_rig_transfer.yaml");
    let mut params = ParamSet::nasa_glenn();
    params.apply_file(&yaml).unwrap();
    TransferFunction::from_params(&params.typed().acoustics).unwrap()
}

#[test]
fn nasa_rig_example_gives_the_measured_values() {
    let tf = nasa_rig();
    let gx = [62.0, 77.0, 71.0, 70.0, 65.0];
    let gy = [72.0, 85.0, 91.0, 56.0, 51.0];
    // f_m = z_p·rpm/60 = 28·4875/60 = 2275 Hz.
    let f_m = 28.0 * 4875.0 / 60.0;
    assert_eq!(f_m, 2275.0);
    for n in 0..5 {
        let f = (n + 1) as f64 * f_m;
        assert_eq!(
            tf.magnitudes_db(f).unwrap(),
            (gx[n], gy[n]),
            "harmonic {}",
            n + 1
        );
        assert!(close(
            tf.gamma(Axis::X, f).unwrap().norm(),
            db_to_pa_per_g(gx[n]),
            1e-15
        ));
    }
    assert_eq!(tf.covered_range_hz(), Some((2275.0, 11375.0)));
    assert!(tf.source_file().unwrap().ends_with("nasa_rig_transfer.csv"));
}

#[test]
fn nasa_rig_example_rejects_uncovered_frequencies() {
    let tf = nasa_rig();
    for f in [2000.0, 12000.0] {
        let e = tf.magnitudes_db(f).unwrap_err();
        let (name, path, reason) = file_reason(&e);
        assert_eq!(name, "acoustics.transfer_function_file");
        assert!(path.ends_with("nasa_rig_transfer.csv"), "{path}");
        assert!(
            reason.contains("Γ file not covering the needed frequencies"),
            "{reason}"
        );
        assert!(reason.contains(&format!("{f} Hz")), "{reason}");
        assert!(reason.contains("2275–11375 Hz"), "{reason}");
        assert!(spl_at(&tf, f, 1.0, 1.0).is_err());
    }
}
