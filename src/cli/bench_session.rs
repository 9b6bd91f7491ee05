//! `gearnoise bench --session` and `--replay BAG`: the node's session and
//! offline replay, timed as real-time factors (wall and CPU).

use std::path::Path;

use super::bench::Clock;
use super::RecordedConfigArgs;
use crate::config::ParamSet;
use crate::ros::{Header, ShaftState, Time};
use crate::session::replay::{open_for_replay, replay_timed};
use crate::session::{Input, Output, Received, Session};

/// The session at a constant operating point: per-block cost of what the node runs.
pub fn bench_session(params: &ParamSet, seconds: f64) -> crate::Result<()> {
    let mut session = Session::new(params)?;
    let (rpm, torque) = (
        params.f64("operating.speed_rpm"),
        params.f64("operating.torque_nm"),
    );
    const T0: u64 = 1_800_000_000_000_000_000;
    const INPUT_NS: u64 = 10_000_000;
    let inputs = (seconds * 100.0).round() as u64;
    let (mut blocks, mut reports, mut worst) = (0u64, 0u64, 0.0_f64);
    let clock = Clock::start();
    for k in 0..=inputs {
        let t = T0 + k * INPUT_NS;
        session.receive(Received {
            receive_ns: t,
            input: Input::Shaft(ShaftState {
                header: Header::new(Time::from_nanos(t as i64), "pinion"),
                speed_rpm: rpm,
                torque_nm: torque,
            }),
        });
        let start = std::time::Instant::now();
        session.advance_to(t, |e| match e.output {
            Output::Vibration(_) => blocks += 1,
            Output::Harmonics(_) => reports += 1,
            Output::Comparison(_) => {}
        });
        worst = worst.max(start.elapsed().as_secs_f64());
    }
    let (wall, cpu) = clock.elapsed();
    let simulated = inputs as f64 * INPUT_NS as f64 * 1e-9;
    println!(
        "session at {rpm} rpm, {torque} N·m: {simulated:.2} simulated s in {wall:.3} s wall = {:.1}x real time{}; \
         {blocks} blocks ({:.3} ms mean per block{}, {:.3} ms worst wall incl. the propagator build), {reports} harmonic reports",
        simulated / wall,
        cpu.map(|c| format!(", {:.1}x on CPU time", simulated / c)).unwrap_or_default(),
        wall / blocks.max(1) as f64 * 1e3,
        cpu.map(|c| format!(" wall, {:.3} ms CPU", c / blocks.max(1) as f64 * 1e3)).unwrap_or_default(),
        worst * 1e3,
    );
    Ok(())
}

/// Seconds since the first call (the clock lent to the model to time its builds).
fn seconds_since_start() -> f64 {
    static START: std::sync::OnceLock<std::time::Instant> = std::sync::OnceLock::new();
    START
        .get_or_init(std::time::Instant::now)
        .elapsed()
        .as_secs_f64()
}

/// Replay of a recorded bag without writing one: the run's seconds per wall
/// second, and the share of the wall time the propagator builds took.
pub fn bench_replay(bag: &Path, config: &RecordedConfigArgs) -> crate::Result<()> {
    let clock = Clock::start();
    let reader = open_for_replay(bag)?;
    let (params, _) = config.load_for_open(&reader, bag)?;
    let report = replay_timed(
        &reader,
        bag,
        None,
        &params,
        Some(seconds_since_start),
        |_| {},
        |_, _| {},
    )?;
    let (wall, cpu) = clock.elapsed();
    let b = report.builds;
    println!(
        "replay of {}: {:.2} recorded s in {wall:.3} s wall = {:.1}x real time{} ({} blocks, {} harmonic reports; {} propagators built in {:.1} ms and {} stage grids in {:.1} ms of the wall time)",
        bag.display(),
        report.seconds,
        report.seconds / wall,
        cpu.map(|c| format!(", {:.1}x on CPU time", report.seconds / c)).unwrap_or_default(),
        report.blocks,
        report.harmonics,
        b.tables,
        b.table_seconds * 1e3,
        b.stage_grids,
        b.grid_seconds * 1e3
    );
    // The grid sets both the accuracy and the speed (docs/recording.md).
    println!(
        "grid: analysis.steps_per_cycle = {}, analysis.max_step_us = {}",
        params.int("analysis.steps_per_cycle"),
        params.f64("analysis.max_step_us")
    );
    Ok(())
}
