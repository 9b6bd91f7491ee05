//! The dynamics hot paths: one 10 ms block (512 samples at 51.2 kHz) of the
//! transient simulator at 4875 rpm, one build of its one-cycle propagator
//! from the torque's stage grid (what every new speed of a run-up costs) and
//! one steady-state `analyze_system` call, for the reference gear and with
//! random-phase undulation.
//!
//! Run: `cargo bench --bench dynamics -- --warm-up-time 1 --measurement-time 3`

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use gearnoise::analysis::analyze_system;
use gearnoise::config::ParamSet;
use gearnoise::dynamics::propagator::{CycleTable, ToothBasis};
use gearnoise::dynamics::simulator::{DriveRamp, SimState, Simulator};
use gearnoise::dynamics::stage_grid::StageGrid;
use gearnoise::dynamics::{GearSystem, Method};
use gearnoise::gear::rpm_to_rad_per_s;

fn params(sets: &[&str]) -> ParamSet {
    let mut p = ParamSet::nasa_glenn();
    for s in sets {
        p.apply_set(s).expect("valid parameter");
    }
    p
}

fn bench(c: &mut Criterion) {
    let cases: [(&str, &[&str]); 2] = [
        ("reference", &[]),
        ("random_phase", &["undulation.pinion.kind=random_phase"]),
    ];
    let mut group = c.benchmark_group("dynamics");
    for (name, sets) in cases {
        let p = params(sets);
        let system = GearSystem::from_params(&p).expect("reference system");
        let sim = Simulator::new(&system, 256);
        let drive = DriveRamp::constant(4875.0, 22.6);
        let dt = 1.0 / 51_200.0;
        let mut state = SimState::default();
        // Settle and build the propagator of the operating point first.
        sim.advance(&mut state, &drive, dt, 512, |_| {});
        group.bench_function(format!("block_10ms_4875rpm/{name}"), |b| {
            b.iter(|| {
                let mut sum = 0.0;
                sim.advance(&mut state, &drive, dt, 512, |y| sum += y[3]);
                black_box(sum)
            })
        });
        let basis = std::sync::Arc::new(ToothBasis::new(&system));
        let omega = rpm_to_rad_per_s(4875.0);
        let omega_eval = StageGrid::evaluation_speed(&system, omega);
        let grid = StageGrid::build(basis, 22.6, omega_eval, 256);
        group.bench_function(format!("table_from_grid_4875rpm/{name}"), |b| {
            b.iter(|| black_box(CycleTable::from_grid(&grid, omega, true)))
        });
        group.bench_function(format!("analyze_system/{name}"), |b| {
            b.iter(|| {
                black_box(analyze_system(&system, &p, Method::Shooting).expect("steady state"))
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
