//! Mesh kinematics (docs/model.md §2): pair slots, tooth numbering, mesh phase under
//! varying speed.

use std::f64::consts::PI;

use gearnoise::config::ParamSet;
use gearnoise::gear::{pair_slots, rpm_to_rad_per_s, GearPair, MeshPhase, MeshPosition};

fn reference() -> GearPair {
    GearPair::from_params(&ParamSet::nasa_glenn().typed().gear).unwrap()
}

fn pair_with_teeth(zp: u32, zg: u32) -> GearPair {
    let m = 3.175;
    let mut p = ParamSet::nasa_glenn();
    for s in [
        format!("gear.pinion.teeth={zp}"),
        format!("gear.gear.teeth={zg}"),
        format!("gear.center_distance_mm={}", m * f64::from(zp + zg) / 2.0),
        format!("gear.pinion.outside_diameter_mm={}", m * f64::from(zp + 2)),
        format!("gear.gear.outside_diameter_mm={}", m * f64::from(zg + 2)),
        format!("gear.pinion.root_diameter_mm={}", m * (f64::from(zp) - 2.5)),
        format!("gear.gear.root_diameter_mm={}", m * (f64::from(zg) - 2.5)),
    ] {
        p.apply_set(&s).unwrap();
    }
    GearPair::from_params(&p.typed().gear).unwrap()
}

#[test]
fn slot_positions_follow_the_phase() {
    let g = reference();
    let n = g.max_slot();
    for phase in [0.0, 0.25, 0.5, 0.999, 3.3, 17.75, -0.4, -28.9] {
        let (slots, count) = pair_slots(&g, phase);
        assert_eq!(count, n + 1);
        let tau = phase - phase.floor();
        for (i, s) in slots[..count].iter().enumerate() {
            assert_eq!(s.index, i);
            let want = g.u_start + ((n - i) as f64 + tau) * g.base_pitch;
            assert!((s.u - want).abs() < 1e-12, "slot {i} at Φ = {phase}");
            assert!((s.ubar - ((n - i) as f64 + tau)).abs() < 1e-12);
            assert_eq!(
                s.in_contact,
                s.u >= g.u_start && s.u <= g.u_end,
                "slot {i} at Φ = {phase}"
            );
        }
    }
    // The newest pair is always in contact; exactly one or two pairs carry load.
    for k in 0..1000 {
        let (slots, count) = pair_slots(&g, f64::from(k) / 1000.0);
        assert!(slots[n].in_contact);
        let engaged = slots[..count].iter().filter(|s| s.in_contact).count();
        assert!(engaged == 1 || engaged == 2);
    }
}

#[test]
fn reference_events_sit_at_model_md_values() {
    let g = reference();
    // Slot 0 leaves at τ̄ = σ − 1 = 0.571.
    let leave = g.contact_ratio - 1.0;
    assert!((leave - 0.571).abs() < 5e-4, "σ − 1 = {leave}");
    assert!(pair_slots(&g, leave - 1e-9).0[0].in_contact);
    assert!(!pair_slots(&g, leave + 1e-9).0[0].in_contact);
    // Slot 1 passes the pitch point at τ̄ = (u_P − u_A)/p_b = 0.786.
    let pitch = g.ubar_pitch();
    assert!((pitch - 0.786).abs() < 5e-4, "pitch crossing at {pitch}");
    let slot1 = pair_slots(&g, pitch).0[1];
    assert!((slot1.u - g.u_pitch).abs() < 1e-12);
    assert!(pair_slots(&g, pitch - 1e-3).0[1].u < g.u_pitch);
    assert!(pair_slots(&g, pitch + 1e-3).0[1].u > g.u_pitch);
    // Φ = 0: pinion tooth 0 and gear tooth 0 enter at u_A.
    let enter = pair_slots(&g, 0.0).0[1];
    assert_eq!(
        (enter.engagement, enter.pinion_tooth, enter.gear_tooth),
        (0, 0, 0)
    );
    assert!((enter.u - g.u_start).abs() < 1e-15);
}

#[test]
fn engagement_and_tooth_numbering() {
    let g = pair_with_teeth(20, 31);
    assert_eq!(g.max_slot(), 1);
    let n = 1i64;
    let cases: [(f64, i64); 8] = [
        (0.3, 0),
        (1.0, 1),
        (19.5, 19),
        (20.2, 20),
        (31.7, 31),
        (-0.2, -1),
        (-1.0, -1),
        (-20.6, -21),
    ];
    for (phase, k) in cases {
        assert_eq!(MeshPosition::from_phase(phase).cycle, k, "k at Φ = {phase}");
        let (slots, count) = pair_slots(&g, phase);
        for (i, s) in slots[..count].iter().enumerate() {
            let e = k - (n - i as i64);
            assert_eq!(s.engagement, e, "e of slot {i} at Φ = {phase}");
            assert_eq!(i64::from(s.pinion_tooth), e.rem_euclid(20));
            assert_eq!(i64::from(s.gear_tooth), e.rem_euclid(31));
        }
    }
    // Spelled out for negative phase: Φ = −0.2 → k = −1; slot 1 holds e = −1
    // (pinion tooth 19, gear tooth 30), slot 0 holds e = −2 (18, 29).
    let (slots, _) = pair_slots(&g, -0.2);
    assert_eq!((slots[1].pinion_tooth, slots[1].gear_tooth), (19, 30));
    assert_eq!((slots[0].pinion_tooth, slots[0].gear_tooth), (18, 29));
    // A pair keeps its teeth while it moves through the mesh: the pair entering
    // at Φ = 5 is slot 1 during cycle 5 and slot 0 during cycle 6.
    let entering = pair_slots(&g, 5.1).0[1];
    let leaving = pair_slots(&g, 6.1).0[0];
    assert_eq!(entering.engagement, leaving.engagement);
    assert_eq!(entering.pinion_tooth, leaving.pinion_tooth);
    assert_eq!(entering.gear_tooth, leaving.gear_tooth);
    assert!((leaving.u - entering.u - g.base_pitch).abs() < 1e-12);
}

#[test]
fn mesh_position_splits_the_phase() {
    for (phase, k, f) in [
        (0.0, 0, 0.0),
        (2.75, 2, 0.75),
        (-0.25, -1, 0.75),
        (-3.0, -3, 0.0),
    ] {
        let pos = MeshPosition::from_phase(phase);
        assert_eq!(pos.cycle, k);
        assert!((pos.fraction - f).abs() < 1e-15, "{phase}: {pos:?}");
        assert!((0.0..1.0).contains(&pos.fraction));
    }
}

#[test]
fn mesh_phase_under_a_linear_speed_ramp_is_the_analytic_integral() {
    // 0 → 4875 rpm in 0.5 s, 28 teeth.
    let z = 28;
    let w1 = rpm_to_rad_per_s(4875.0);
    let t_end = 0.5;
    let a = w1 / t_end;
    for steps in [1usize, 7, 1000] {
        let dt = t_end / steps as f64;
        let mut phase = MeshPhase::default();
        for s in 0..steps {
            let t0 = s as f64 * dt;
            phase.advance(z, a * t0, a * (t0 + dt), dt);
        }
        let exact = f64::from(z) * 0.5 * a * t_end * t_end / (2.0 * PI);
        assert!(
            (phase.phase - exact).abs() < 1e-10 * exact,
            "{steps} steps: {} vs {exact}",
            phase.phase
        );
    }
    // Constant speed: f_m t cycles.
    let mut phase = MeshPhase { phase: 2.5 };
    phase.advance(z, w1, w1, 0.01);
    assert!((phase.phase - 2.5 - 2275.0 * 0.01).abs() < 1e-9);
}

/// A piecewise-linear speed profile: (time s, pinion speed rpm) knots.
const PROFILE: [(f64, f64); 5] = [
    (0.0, 2044.0),
    (0.05, 4875.0),
    (0.08, 4875.0),
    (0.2, 2604.0),
    (0.23, 3857.0),
];

fn speed_at(t: f64) -> f64 {
    let j = PROFILE.iter().rposition(|&(tk, _)| tk <= t).unwrap().min(3);
    let ((t0, w0), (t1, w1)) = (PROFILE[j], PROFILE[j + 1]);
    rpm_to_rad_per_s(w0 + (w1 - w0) * (t - t0) / (t1 - t0))
}

/// ∫ z Ω/2π dt up to t, segment by segment.
fn exact_phase(z: u32, t: f64) -> f64 {
    let mut sum = 0.0;
    for w in PROFILE.windows(2) {
        let (t0, t1) = (w[0].0, w[1].0.min(t));
        if t1 > t0 {
            sum += 0.5 * (speed_at(t0) + speed_at(t1)) * (t1 - t0);
        }
    }
    f64::from(z) * sum / (2.0 * PI)
}

#[test]
fn mesh_phase_under_a_piecewise_speed_profile() {
    let z = 28;
    let t_end = PROFILE[4].0;
    // Steps that land on every knot: exact.
    let dt = 1e-4;
    let steps = (t_end / dt).round() as usize;
    let mut phase = MeshPhase::default();
    for s in 0..steps {
        let t0 = s as f64 * dt;
        phase.advance(z, speed_at(t0), speed_at(t0 + dt), dt);
        if s % 97 == 0 {
            let want = exact_phase(z, t0 + dt);
            assert!(
                (phase.phase - want).abs() < 1e-9 * want.max(1.0),
                "t = {}",
                t0 + dt
            );
        }
    }
    let want = exact_phase(z, t_end);
    assert!(
        (phase.phase - want).abs() < 1e-9 * want,
        "{} vs {want}",
        phase.phase
    );
    // Cross-check the closed form: segment means times durations.
    let by_hand = 28.0 / 60.0
        * (0.05 * (2044.0 + 4875.0) / 2.0
            + 0.03 * 4875.0
            + 0.12 * (4875.0 + 2604.0) / 2.0
            + 0.03 * (2604.0 + 3857.0) / 2.0);
    assert!((want - by_hand).abs() < 1e-9 * by_hand);

    // Steps that straddle the knots converge to the same integral.
    let mut phase = MeshPhase::default();
    let dt = t_end / 3001.0;
    for s in 0..3001 {
        let t0 = s as f64 * dt;
        phase.advance(z, speed_at(t0), speed_at(t0 + dt), dt);
    }
    assert!((phase.phase - want).abs() < 1e-5 * want);
}
