//! The varying-speed integration (issue 16): the RK4 benchmark peer integrates
//! the same model as the simulator.

use gearnoise::config::ParamSet;
use gearnoise::dynamics::equations::{XI, X_G, X_P, Y_G, Y_P};
use gearnoise::dynamics::peer::{PeerPiece, PeerState, Rk4Peer};
use gearnoise::dynamics::simulator::{DriveRamp, SimState, Simulator};
use gearnoise::dynamics::GearSystem;

/// The elastic state [y_p, x_p, ξ, x_g, y_g] of a peer state.
fn elastic(system: &GearSystem, x: &PeerState) -> [f64; 5] {
    let pair = &system.mesh.pair;
    let xi = pair.base_radius_p * x[2] - pair.base_radius_g * x[3];
    [x[0], x[1], xi, x[4], x[5]]
}

/// Simulator and peer from rest over the same drive (`seconds` at a linear
/// course), then the largest difference of the elastic coordinates relative
/// to the largest coordinate.
fn peer_vs_simulator(drive: DriveRamp, seconds: f64, peer_steps: usize) -> f64 {
    let system = GearSystem::from_params(&ParamSet::nasa_glenn()).unwrap();
    let sim = Simulator::new(&system, 256);
    let mut state = SimState::default();
    let dt = 1.0 / 51_200.0;
    let samples = (seconds / dt).round() as usize;
    sim.advance(&mut state, &drive, dt, samples, |_| {});
    let peer = Rk4Peer::new(&system, peer_steps).unwrap();
    let (mut x, mut phase) = (PeerState::zeros(), 0.0);
    let piece = PeerPiece {
        seconds: samples as f64 * dt,
        speed_start_rpm: drive.speed_start_rpm,
        speed_end_rpm: drive.speed_end_rpm,
        torque_start_nm: drive.torque_start_nm,
        torque_end_nm: drive.torque_end_nm,
    };
    peer.run(&mut x, &mut phase, &[piece]);
    assert!(
        (phase - state.phase).abs() < 1e-9,
        "{phase} vs {}",
        state.phase
    );
    let ours = state.state.pos;
    let theirs = elastic(&system, &x);
    let scale = ours.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    [Y_P, X_P, XI, X_G, Y_G]
        .iter()
        .map(|&r| (ours[r] - theirs[r]).abs() / scale)
        .fold(0.0, f64::max)
}

#[test]
fn rk4_peer_integrates_the_simulators_model_at_held_speed() {
    let err = peer_vs_simulator(DriveRamp::constant(4875.0, 22.6), 0.03, 256);
    assert!(err < 1e-6, "relative difference {err:e}");
}

#[test]
fn rk4_peer_integrates_the_simulators_model_on_a_ramp() {
    let drive = DriveRamp {
        speed_start_rpm: 1000.0,
        speed_end_rpm: 3000.0,
        torque_start_nm: 22.6,
        torque_end_nm: 45.2,
    };
    let err = peer_vs_simulator(drive, 0.03, 256);
    assert!(err < 1e-5, "relative difference {err:e}");
}

#[test]
fn rk4_peer_refuses_what_it_does_not_model() {
    let mut p = ParamSet::nasa_glenn();
    p.apply_set("mesh.stiffness.model=analytical").unwrap();
    let system = GearSystem::from_params(&p).unwrap();
    let e = Rk4Peer::new(&system, 128).unwrap_err();
    assert!(e.to_string().contains("mesh.stiffness.model"), "{e}");
}
