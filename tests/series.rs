//! The Taylor-series integrator (`analysis.integrator = taylor`, docs/model.md
//! §8.5) against the RK4 paths at a fine grid: held speed, speed and torque
//! ramps, smooth and sinusoidal flanks, every output channel; and the models
//! it does not take fall back to the RK4 paths bit for bit.

mod common;

use common::test_models::worst_relative_to_peak as worst;
use gearnoise::config::ParamSet;
use gearnoise::dynamics::equations::CHANNELS;
use gearnoise::dynamics::simulator::{DriveRamp, Integrator, SimState, Simulator};
use gearnoise::dynamics::GearSystem;

const DT: f64 = 1.0 / 51_200.0;

/// The drive of block k.
type Drive = dyn Fn(usize) -> DriveRamp;

fn system(sets: &[&str]) -> GearSystem {
    let mut p = ParamSet::nasa_glenn();
    for s in sets {
        p.apply_set(s).expect("valid parameter");
    }
    GearSystem::from_params(&p.typed()).expect("valid system")
}

/// Outputs of `blocks` blocks of 512 samples from rest, each under `drive(k)`.
fn run(
    sim: &Simulator,
    blocks: usize,
    drive: impl Fn(usize) -> DriveRamp,
) -> (Vec<[f64; CHANNELS]>, SimState) {
    let mut s = SimState::default();
    let mut out = Vec::new();
    for k in 0..blocks {
        sim.advance(&mut s, &drive(k), DT, 512, |y| out.push(*y));
    }
    (out, s)
}

fn ramp(
    from_rpm: f64,
    to_rpm: f64,
    from_nm: f64,
    to_nm: f64,
    blocks: usize,
) -> impl Fn(usize) -> DriveRamp {
    move |k| {
        let at = |v0: f64, v1: f64, i: usize| v0 + (v1 - v0) * i as f64 / blocks as f64;
        DriveRamp {
            speed_start_rpm: at(from_rpm, to_rpm, k),
            speed_end_rpm: at(from_rpm, to_rpm, k + 1),
            torque_start_nm: at(from_nm, to_nm, k),
            torque_end_nm: at(from_nm, to_nm, k + 1),
        }
    }
}

#[test]
fn taylor_series_steps_match_a_fine_rk4_on_every_channel() {
    let flanks: [&[&str]; 2] = [
        &[],
        &[
            "undulation.pinion.kind=sinusoidal",
            "undulation.pinion.amplitude_um=1",
            "undulation.pinion.harmonic=2",
            "undulation.pinion.coordinate=roll",
        ],
    ];
    for sets in flanks {
        let system = system(sets);
        let taylor = Simulator::new(&system, 256);
        let rk4 = Simulator::new(&system, 1024)
            .with_max_step(0.5e-6)
            .with_integrator(Integrator::Rk4);
        let cases: [(&str, Box<Drive>); 5] = [
            (
                "held 4875 rpm",
                Box::new(|_| DriveRamp::constant(4875.0, 22.6)),
            ),
            (
                "held 1000 rpm, 90.4 N·m",
                Box::new(|_| DriveRamp::constant(1000.0, 90.4)),
            ),
            ("speed ramp", Box::new(ramp(1000.0, 5000.0, 45.2, 45.2, 6))),
            ("torque ramp", Box::new(ramp(3000.0, 3000.0, 22.6, 90.4, 6))),
            ("both ramps", Box::new(ramp(4000.0, 2000.0, 90.4, 22.6, 6))),
        ];
        for (name, drive) in cases {
            let (a, sa) = run(&taylor, 6, &drive);
            let (b, sb) = run(&rk4, 6, &drive);
            assert!(a.iter().flatten().all(|v| v.is_finite()));
            let err = worst(&a, &b);
            println!("{sets:?} {name}: {err:.2e} of each channel's peak");
            assert!(err < 1e-6, "{sets:?} {name}: off by {err:e} of the peak");
            assert!((sa.phase - sb.phase).abs() < 1e-9, "{name}: phase");
            assert!((sa.time - sb.time).abs() < 1e-15, "{name}: time");
        }
    }
}

#[test]
fn models_the_series_does_not_take_run_on_the_rk4_paths_bit_for_bit() {
    for sets in [
        &["analysis.contact_loss=true"][..],
        &["mesh.stiffness.model=analytical"],
        &["friction.model=benedict_kelley"],
        &["analysis.damping=modal"],
        &["analysis.model=1dof-ltv"],
        &[
            "undulation.pinion.kind=periodic",
            "undulation.pinion.amplitude_um=1",
        ],
    ] {
        let system = system(sets);
        let drive = ramp(2000.0, 3000.0, 45.2, 45.2, 3);
        let (a, sa) = run(&Simulator::new(&system, 256), 3, &drive);
        let (b, sb) = run(
            &Simulator::new(&system, 256).with_integrator(Integrator::Rk4),
            3,
            &drive,
        );
        assert_eq!(sa, sb, "{sets:?}");
        assert_eq!(a, b, "{sets:?}");
    }
}
