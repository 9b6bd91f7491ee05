//! The block loop's two entry points, one block at a time at a held
//! 4875 rpm and 45.2 N·m (the reference gear, 512 samples at 51.2 kHz, a
//! 10 ms block): `Pipeline::step_block` with one drive sample per block, and
//! `Session::advance_to` with one received `ShaftState` per block (what the
//! node and replay run: input validation, block, order tracking, outputs as
//! messages).
//!
//! Run: `cargo bench --bench session -- --warm-up-time 1 --measurement-time 3`

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use gearnoise::config::ParamSet;
use gearnoise::messages::{Header, ShaftState, Time};
use gearnoise::pipeline::{BlockOutcome, DriveSample, Pipeline, PipelineSettings};
use gearnoise::session::{Input, Received, Session};

const SPEED_RPM: f64 = 4875.0;
const TORQUE_NM: f64 = 45.2;
/// 2027-01-01 in Unix ns: a live-run epoch.
const T0_NS: u64 = 1_798_761_600_000_000_000;

fn shaft(t_ns: u64) -> Received {
    Received {
        receive_ns: t_ns,
        input: Input::Shaft(ShaftState {
            header: Header::new(Time::from_nanos(t_ns as i64), "pinion"),
            speed_rpm: SPEED_RPM,
            torque_nm: TORQUE_NM,
        }),
    }
}

fn step_block(c: &mut Criterion) {
    let settings = PipelineSettings::default();
    let mut pipe = Pipeline::new(&ParamSet::nasa_glenn().typed(), settings).expect("reference");
    let block_s = pipe.block_seconds();
    let push = |pipe: &mut Pipeline| {
        let time = pipe.time_after_blocks(1);
        pipe.push_drive(DriveSample {
            time,
            speed_rpm: SPEED_RPM,
            torque_nm: TORQUE_NM,
        })
        .expect("valid input");
    };
    // Settle past the start (the first blocks build the propagator).
    for _ in 0..20 {
        push(&mut pipe);
        pipe.step_block();
    }
    c.bench_function("pipeline/step_block_4875rpm", |b| {
        b.iter(|| {
            push(&mut pipe);
            match pipe.step_block() {
                BlockOutcome::Block(d) => black_box(d.accel[0][0]),
                _ => black_box(block_s),
            }
        })
    });
}

fn advance_to(c: &mut Criterion) {
    let mut session = Session::new(&ParamSet::nasa_glenn()).expect("reference");
    let block_ns = 10_000_000;
    let mut now = T0_NS;
    for _ in 0..20 {
        session.receive(shaft(now));
        now += block_ns;
        session.advance_to(now, |e| {
            black_box(e);
        });
    }
    c.bench_function("session/advance_to_one_block_4875rpm", |b| {
        b.iter(|| {
            session.receive(shaft(now));
            now += block_ns;
            let mut outputs = 0;
            session.advance_to(now, |_| outputs += 1);
            black_box(outputs)
        })
    });
}

criterion_group!(benches, step_block, advance_to);
criterion_main!(benches);
