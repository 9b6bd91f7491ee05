//! Gear pair geometry (docs/model.md §1) on the reference "NASA Glenn" pair and on
//! a non-unity-ratio pair.

use gearnoise::config::ParamSet;
use gearnoise::gear::{rpm_to_rad_per_s, GearPair, PairSpec};
use gearnoise::Error;

fn reference() -> GearPair {
    GearPair::from_params(&ParamSet::nasa_glenn().typed().gear).expect("reference pair is valid")
}

/// A 20/40 pair of the same module, standard centre distance and proportions.
fn pair_20_40() -> GearPair {
    let mut p = ParamSet::nasa_glenn();
    for s in [
        "gear.pinion.teeth=20",
        "gear.gear.teeth=40",
        "gear.center_distance_mm=95.25",
        "gear.pinion.outside_diameter_mm=69.85",
        "gear.gear.outside_diameter_mm=133.35",
        "gear.pinion.root_diameter_mm=55.5625",
        "gear.gear.root_diameter_mm=119.0625",
    ] {
        p.apply_set(s).unwrap();
    }
    GearPair::from_params(&p.typed().gear).expect("20/40 pair is valid")
}

fn assert_close(what: &str, got: f64, want: f64, tol: f64) {
    assert!(
        (got - want).abs() <= tol,
        "{what}: got {got}, expected {want} ± {tol}"
    );
}

#[test]
fn reference_pair_matches_model_md_section_1() {
    let g = reference();
    let mm = 1e3;
    assert_close(
        "base diameter [mm]",
        2.0 * g.base_radius_p * mm,
        83.539,
        5e-4,
    );
    assert_close(
        "gear base diameter [mm]",
        2.0 * g.base_radius_g * mm,
        83.539,
        5e-4,
    );
    assert_close("contact ratio", g.contact_ratio, 1.57, 5e-3);
    assert_close("approach length [mm]", g.approach_length() * mm, 7.36, 5e-3);
    let fraction = g.approach_length() / (g.u_end - g.u_start);
    assert_close("approach fraction", fraction, 0.50, 5e-3);
    assert_close("SAP diameter [mm]", g.sap_diameter() * mm, 85.00, 5e-3);
    // docs/model.md prints 87.60 / 90.36; the code gives 87.606 / 90.354.
    assert_close("LPSTC diameter [mm]", g.lpstc_diameter() * mm, 87.60, 0.01);
    assert_close("HPSTC diameter [mm]", g.hpstc_diameter() * mm, 90.36, 0.01);
    assert_close(
        "mesh frequency [Hz]",
        g.mesh_frequency_hz(4875.0),
        2275.0,
        1e-9,
    );
    assert_close(
        "mesh period [ms]",
        1e3 / g.mesh_frequency_hz(4875.0),
        0.44,
        5e-3,
    );
    assert_eq!(g.max_slot(), 1);
    assert_eq!(g.hunting_cycles(), 28);
}

#[test]
fn derived_quantities_follow_their_definitions() {
    let g = reference();
    let s = &g.spec;
    // Standard centre distance: operating and standard pressure angles agree.
    assert_close(
        "operating pressure angle [deg]",
        g.operating_pressure_angle.to_degrees(),
        20.0,
        1e-9,
    );
    assert_close(
        "T1T2",
        g.line_of_action,
        s.center_distance * g.operating_pressure_angle.sin(),
        1e-15,
    );
    assert_close(
        "base pitch",
        g.base_pitch,
        std::f64::consts::PI * s.module * 20f64.to_radians().cos(),
        1e-15,
    );
    // The pitch point divides the centre distance in the ratio of the teeth:
    // the pinion diameter through u_P is the operating pitch diameter.
    assert_close(
        "pinion diameter at u_P",
        g.pinion_diameter_at(g.u_pitch),
        2.0 * s.center_distance * 28.0 / 56.0,
        1e-12,
    );
    // Start and end of contact lie on the tip circles of gear and pinion.
    let gear_tip = (g.base_radius_g.powi(2) + (g.line_of_action - g.u_start).powi(2)).sqrt();
    assert_close("gear tip radius", gear_tip, s.gear.outside_radius, 1e-12);
    assert_close(
        "pinion tip diameter",
        g.pinion_diameter_at(g.u_end),
        2.0 * s.pinion.outside_radius,
        1e-12,
    );
    // E* of two equal steels.
    assert_close(
        "E* [GPa]",
        g.effective_modulus() * 1e-9,
        206.9 / (2.0 * (1.0 - 0.09)),
        1e-9,
    );
}

#[test]
fn non_unity_ratio_pair() {
    let g = pair_20_40();
    assert_close(
        "base radius ratio",
        g.base_radius_g / g.base_radius_p,
        2.0,
        1e-12,
    );
    assert_close(
        "pitch point splits T1T2 1:2",
        (g.line_of_action - g.u_pitch) / g.u_pitch,
        2.0,
        1e-9,
    );
    assert!(
        g.contact_ratio > 1.4 && g.contact_ratio < 1.8,
        "σ = {}",
        g.contact_ratio
    );
    assert_close("gear speed", g.gear_speed(100.0), 50.0, 1e-12);
    assert_eq!(g.hunting_cycles(), 40);
}

#[test]
fn sliding_velocity_vanishes_at_the_pitch_point_and_changes_sign() {
    for g in [reference(), pair_20_40()] {
        let omega = rpm_to_rad_per_s(4875.0);
        let at_pitch = g.contact_velocities(g.u_pitch, omega);
        let scale = omega * g.line_of_action;
        assert!(
            at_pitch.sliding.abs() < 1e-12 * scale,
            "v_s(u_P) = {}",
            at_pitch.sliding
        );
        for i in 0..=200 {
            let u = g.u_start + (g.u_end - g.u_start) * f64::from(i) / 200.0;
            let v = g.contact_velocities(u, omega);
            let omega_g = g.gear_speed(omega);
            assert_close("v_p", v.rolling_p, omega * u, 1e-12);
            assert_close("v_g", v.rolling_g, omega_g * (g.line_of_action - u), 1e-12);
            assert_close("v_s", v.sliding, v.rolling_p - v.rolling_g, 1e-12);
            assert_close(
                "v_e",
                v.entraining,
                0.5 * (v.rolling_p + v.rolling_g),
                1e-12,
            );
            assert_close("SR", v.slide_to_roll, v.sliding / v.entraining, 1e-12);
            let d = u - g.u_pitch;
            if d.abs() > 1e-9 {
                // Approach: the pinion surface is the slower one.
                assert_eq!(
                    v.sliding.signum(),
                    d.signum(),
                    "v_s sign at u = {u} (u_P = {})",
                    g.u_pitch
                );
            }
        }
    }
}

#[test]
fn moment_arms_sum_to_the_line_of_action() {
    let g = pair_20_40();
    for i in 0..=50 {
        let u = g.u_start + (g.u_end - g.u_start) * f64::from(i) / 50.0;
        let (xp, xg) = g.moment_arms(u);
        assert_close("X_p", xp, u, 0.0);
        assert_close("X_p + X_g", xp + xg, g.line_of_action, 1e-15);
    }
}

/// Arc length of the involute of a circle of radius `rb` from the base circle
/// to roll angle `theta`, by Simpson's rule on the parametric curve.
fn involute_arc(rb: f64, theta: f64) -> f64 {
    let n = 2000;
    let h = theta / n as f64;
    let speed = |t: f64| {
        // x = rb (cos t + t sin t), y = rb (sin t − t cos t)
        let dx = rb * t * t.cos();
        let dy = rb * t * t.sin();
        (dx * dx + dy * dy).sqrt()
    };
    let mut sum = speed(0.0) + speed(theta);
    for k in 1..n {
        sum += speed(k as f64 * h) * if k % 2 == 1 { 4.0 } else { 2.0 };
    }
    sum * h / 3.0
}

#[test]
fn arc_coordinates_are_involute_arc_lengths() {
    for g in [reference(), pair_20_40()] {
        for i in 0..=10 {
            let u = g.u_start + (g.u_end - g.u_start) * f64::from(i) / 10.0;
            let sp = involute_arc(g.base_radius_p, g.pinion_roll_angle(u));
            let sg = involute_arc(g.base_radius_g, g.gear_roll_angle(u));
            assert_close("s_p", g.arc_pinion(u), sp, 1e-12);
            assert_close("s_g", g.arc_gear(u), sg, 1e-12);
        }
    }
}

#[test]
fn roll_angles_match_the_report() {
    let g = reference();
    // tan α_w in degrees at the pitch point, for both gears.
    let pitch = g.operating_pressure_angle.tan().to_degrees();
    assert_close(
        "pinion roll at P",
        g.pinion_roll_angle(g.u_pitch).to_degrees(),
        pitch,
        1e-9,
    );
    assert_close(
        "gear roll at P",
        g.gear_roll_angle(g.u_pitch).to_degrees(),
        pitch,
        1e-9,
    );
}

fn invalid_name(spec: PairSpec) -> String {
    match GearPair::new(spec) {
        Err(Error::InvalidParameter { name, .. }) => name,
        other => panic!("expected InvalidParameter, got {other:?}"),
    }
}

#[test]
fn impossible_pairs_are_rejected() {
    let base = PairSpec::nasa_glenn();

    let mut s = base;
    s.pinion.outside_radius = 45.0e-3; // σ < 1
    assert_eq!(invalid_name(s), "gear.pinion.outside_diameter_mm");

    let mut s = base;
    s.gear.outside_radius = 52.0e-3; // gear tip reaches past T1
    assert_eq!(invalid_name(s), "gear.gear.outside_diameter_mm");

    let mut s = base;
    s.center_distance = 83.0e-3; // below r_bp + r_bg
    assert_eq!(invalid_name(s), "gear.center_distance_mm");

    let mut s = base;
    s.pinion.root_radius = 42.6e-3; // above the pinion SAP (42.50 mm)
    assert_eq!(invalid_name(s), "gear.pinion.root_diameter_mm");

    let mut s = base;
    s.gear.outside_radius = 44.0e-3; // below the pitch circle
    assert_eq!(invalid_name(s), "gear.gear.outside_diameter_mm");
}

#[test]
fn contact_ratios_beyond_the_slot_arrays_are_rejected() {
    // 200/200 teeth, α = 10°, long addenda: σ ≈ 5 without interference.
    let mut p = ParamSet::nasa_glenn();
    for s in [
        "gear.pinion.teeth=200",
        "gear.gear.teeth=200",
        "gear.module_mm=1.0",
        "gear.pressure_angle_deg=10.0",
        "gear.center_distance_mm=200.0",
        "gear.pinion.outside_diameter_mm=203.3",
        "gear.gear.outside_diameter_mm=203.3",
        "gear.pinion.root_diameter_mm=196.0",
        "gear.gear.root_diameter_mm=196.0",
    ] {
        p.apply_set(s).unwrap();
    }
    match GearPair::from_params(&p.typed().gear) {
        Err(Error::InvalidParameter { name, accepted, .. }) => {
            assert_eq!(name, "gear.pinion.outside_diameter_mm");
            assert!(accepted.contains("contact ratio < 4"), "{accepted}");
        }
        other => panic!("σ ≈ 5 must be rejected, got {other:?}"),
    }
    // The same pair with shorter addenda (σ ≈ 3.8) is accepted and uses 4 slots.
    p.apply_set("gear.pinion.outside_diameter_mm=202.4")
        .unwrap();
    p.apply_set("gear.gear.outside_diameter_mm=202.4").unwrap();
    let g = GearPair::from_params(&p.typed().gear).expect("σ ≈ 3.8 is valid");
    assert!(
        g.contact_ratio > 3.0 && g.contact_ratio < 4.0,
        "σ = {}",
        g.contact_ratio
    );
    assert_eq!(g.max_slot(), 3);
}
