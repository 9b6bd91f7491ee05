//! Analysis switches: contact loss, STE excitation, LTI modal damping, freeze.

use gearnoise::analysis::{analyze, AnalysisReport};
use gearnoise::config::ParamSet;
use gearnoise::dynamics::simulator::{DriveRamp, SimState, Simulator};
use gearnoise::dynamics::{Channel, GearSystem, Method};

fn params(sets: &[&str]) -> ParamSet {
    let mut p = ParamSet::nasa_glenn();
    for s in sets {
        p.apply_set(s).unwrap();
    }
    p
}

fn report(sets: &[&str]) -> AnalysisReport {
    analyze(&params(sets), Method::Shooting).unwrap()
}

fn max_db_gap(a: &AnalysisReport, b: &AnalysisReport) -> f64 {
    a.harmonics
        .iter()
        .zip(&b.harmonics)
        .flat_map(|(x, y)| {
            [
                (x.accel_mps2.px, y.accel_mps2.px),
                (x.accel_mps2.py, y.accel_mps2.py),
                (x.dte_um, y.dte_um),
            ]
        })
        .map(|(u, v)| (20.0 * (u / v).log10()).abs())
        .fold(0.0, f64::max)
}

/// Minimum of the mesh force over 20 steady mesh cycles, N.
fn min_mesh_force(sets: &[&str]) -> f64 {
    let p = params(sets);
    let system = GearSystem::from_params(&p.typed()).unwrap();
    let (rpm, torque) = (p.f64("operating.speed_rpm"), p.f64("operating.torque_nm"));
    let f_m = system.mesh.pair.mesh_frequency_hz(rpm);
    let sim = Simulator::new(&system, 256);
    let mut s = SimState::default();
    let drive = DriveRamp::constant(rpm, torque);
    let dt = 1.0 / (64.0 * f_m);
    sim.advance(&mut s, &drive, dt, 64 * 600, |_| {});
    let mut low = f64::INFINITY;
    sim.advance(&mut s, &drive, dt, 64 * 20, |y| {
        low = low.min(y[Channel::MeshForce as usize])
    });
    low
}

#[test]
fn contact_loss_changes_nothing_while_the_teeth_stay_in_contact() {
    let linear = report(&[]);
    let switched = report(&["analysis.contact_loss=true"]);
    assert!(max_db_gap(&linear, &switched) < 0.01);
    assert!(min_mesh_force(&[]) > 0.0);
}

#[test]
fn contact_loss_keeps_mesh_forces_non_negative_when_teeth_separate() {
    let rough = [
        "operating.torque_nm=2",
        "undulation.pinion.kind=sinusoidal",
        "undulation.pinion.harmonic=2",
        "undulation.pinion.amplitude_um=5",
    ];
    assert!(
        min_mesh_force(&rough) < 0.0,
        "the linear model should pull on the teeth here"
    );
    let mut with_loss = rough.to_vec();
    with_loss.push("analysis.contact_loss=true");
    assert!(min_mesh_force(&with_loss) >= 0.0);
    // Rattling teeth need not settle on a period-1 response: the steady-state
    // solver must then say so instead of returning a wrong table.
    match analyze(&params(&with_loss), Method::Shooting) {
        Ok(r) => assert!(max_db_gap(&report(&rough), &r) > 1.0),
        Err(e) => assert!(e.to_string().contains("did not settle"), "{e}"),
    }
}

#[test]
fn ste_excitation_equals_undulation_excitation_when_every_pair_sees_the_same_dh() {
    let base = [
        "undulation.pinion.kind=sinusoidal",
        "undulation.pinion.harmonic=3",
    ];
    let mut ste = base.to_vec();
    ste.push("excitation=ste");
    let gap = max_db_gap(&report(&base), &report(&ste));
    assert!(gap < 1e-4, "gap {gap} dB");
    // With tip relief the two excitations differ, and both stay finite.
    let relief = ["gear.tip_relief.amount_um=10", "excitation=ste"];
    let r = report(&relief);
    assert!(r
        .harmonics
        .iter()
        .all(|h| h.accel_mps2.px.is_finite() && h.accel_mps2.px > 0.0));
    assert!(max_db_gap(&r, &report(&relief[..1])) > 0.1);
    for model in ["analysis.model=6dof-lti", "analysis.model=1dof-lti"] {
        let lti = report(&[model, "excitation=ste"]);
        assert!(
            lti.harmonics.iter().all(|h| h.accel_mps2.px > 0.0),
            "{model}"
        );
    }
}

#[test]
fn modal_damping_matches_physical_damping_where_they_coincide() {
    // 1DOF LTI without friction: modal ζ_r = ζ_m is the physical mesh damping.
    let common = [
        "analysis.model=1dof-lti",
        "friction.model=none",
        "undulation.pinion.kind=periodic",
    ];
    let physical = report(&common);
    let mut modal_sets = common.to_vec();
    modal_sets.extend([
        "analysis.damping=modal",
        "analysis.modal_damping_ratio=0.05",
    ]);
    let modal = report(&modal_sets);
    assert!(max_db_gap(&physical, &modal) < 1e-3);
    // 6DOF: modal damping of 0.2 lowers the resonant response.
    let six = ["analysis.model=6dof-lti", "undulation.pinion.kind=periodic"];
    let light = report(&six);
    let mut heavy_sets = six.to_vec();
    heavy_sets.extend(["analysis.damping=modal", "analysis.modal_damping_ratio=0.2"]);
    let heavy = report(&heavy_sets);
    let peak = |r: &AnalysisReport| {
        r.harmonics
            .iter()
            .map(|h| h.accel_mps2.px)
            .fold(0.0, f64::max)
    };
    assert!(
        peak(&heavy) < peak(&light),
        "{} vs {}",
        peak(&heavy),
        peak(&light)
    );
}

#[test]
fn each_freeze_option_removes_part_of_the_parametric_excitation() {
    let full = report(&[]);
    for what in ["stiffness", "friction", "moment_arm"] {
        let f = format!("analysis.freeze=[{what}]");
        let frozen = report(&[&f]);
        assert!(
            max_db_gap(&full, &frozen) > 1e-3,
            "freezing {what} changed nothing"
        );
    }
    // Frozen stiffness leaves no parametric mesh excitation on the line of action:
    // with smooth surfaces and no friction the response is (almost) nothing.
    let quiet = report(&["analysis.freeze=[stiffness]", "friction.model=none"]);
    assert!(
        quiet.harmonics.iter().all(|h| h.dte_um < 1e-6),
        "{:?}",
        quiet.harmonics[0].dte_um
    );
}
