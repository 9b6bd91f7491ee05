//! The dynamics hot paths: one 10 ms block (512 samples at 51.2 kHz) of the
//! transient simulator at 4875 rpm, one build of its one-cycle propagator
//! from the torque's stage grid (what every new speed of a run-up costs) and
//! one steady-state `analyze_system` call, for the reference gear and with
//! random-phase undulation.
//!
//! The `runup_1s` group times a 1 s run-up (the demo rig's 1000 → 5000 rpm with
//! torque steps, 100 Hz held inputs, 25.6 kHz outputs, the `bags/runup` drive)
//! through the block loop the node and replay run, and the RK4 peer
//! (`gearnoise::dynamics::peer`) on the same history: the ratio of the two is
//! issue 16's figure.
//!
//! Run: `cargo bench --bench dynamics -- --warm-up-time 1 --measurement-time 3`

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use gearnoise::analysis::analyze_system;
use gearnoise::config::ParamSet;
use gearnoise::demo::RunUp;
use gearnoise::dynamics::peer::{held_pieces, PeerState, Rk4Peer};
use gearnoise::dynamics::propagator::{CycleTable, ToothBasis};
use gearnoise::dynamics::simulator::{DriveRamp, SimState, Simulator};
use gearnoise::dynamics::stage_grid::StageGrid;
use gearnoise::dynamics::{GearSystem, Method};
use gearnoise::gear::rpm_to_rad_per_s;
use gearnoise::pipeline::{BlockOutcome, Pipeline, PipelineSettings};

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
        let system = GearSystem::from_params(&p.typed()).expect("reference system");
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
            b.iter(|| black_box(CycleTable::from_grid(&grid, omega)))
        });
        group.bench_function(format!("analyze_system/{name}"), |b| {
            b.iter(|| {
                black_box(analyze_system(&system, &p, Method::Shooting).expect("steady state"))
            })
        });
    }
    group.finish();
    runup(c);
}

/// The 1 s run-up through the pipeline and through the RK4 peer.
fn runup(c: &mut Criterion) {
    let rig = RunUp {
        duration_s: 1.0,
        ..RunUp::default()
    };
    let mut p = ParamSet::nasa_glenn();
    p.apply_set("node.sample_rate_hz=25600")
        .expect("valid parameter");
    let samples = rig.samples();
    let mut group = c.benchmark_group("runup_1s");
    group.sample_size(10);
    group.bench_function("pipeline", |b| {
        b.iter(|| {
            let settings = PipelineSettings {
                block_samples: 256,
                sample_rate_hz: 25_600.0,
                ..PipelineSettings::default()
            };
            let mut pipe = Pipeline::new(&p.typed(), settings).expect("reference pipeline");
            let mut sum = 0.0;
            // Each input is offered once the blocks ending at or before its
            // stamp are done (as the node schedules them).
            for s in &samples {
                while pipe.time_after_blocks(1) <= s.time + 1e-9 {
                    if let BlockOutcome::Block(d) = pipe.step_block() {
                        sum += d.accel[0][0];
                    }
                }
                pipe.push_drive(*s).expect("valid input");
            }
            black_box(sum)
        })
    });
    let system = GearSystem::from_params(&p.typed()).expect("reference system");
    let peer = Rk4Peer::new(&system, 128).expect("the peer runs the reference");
    let history: Vec<_> = samples
        .iter()
        .map(|s| (s.time, s.speed_rpm, s.torque_nm))
        .collect();
    let pieces = held_pieces(&history, rig.duration_s);
    group.bench_function("rk4_peer", |b| {
        b.iter(|| {
            let (mut x, mut phase) = (PeerState::zeros(), 0.0);
            peer.run(&mut x, &mut phase, &pieces);
            black_box(x)
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
