//! `gearnoise bench --session` and `--replay BAG`: the node's session and
//! offline replay, timed as real-time factors (wall and CPU).

use std::path::Path;

use super::bench::Clock;
use super::RecordedConfigArgs;
use crate::config::ParamSet;
use crate::dynamics::peer::{held_pieces, PeerPiece, PeerState, Rk4Peer};
use crate::messages::{Header, ShaftState, Time};
use crate::recording::BagReader;
use crate::session::replay::{open_for_replay, replay_timed};
use crate::session::{Input, InputKind, Output, Received, Session};

/// The session at a constant operating point: per-block cost of what the node runs.
pub fn bench_session(params: &ParamSet, seconds: f64) -> anyhow::Result<()> {
    let mut session = Session::new(params)?;
    let operating = params.typed().operating;
    let (rpm, torque) = (operating.speed_rpm, operating.torque_nm);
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
/// second, and the share of the wall time the propagator builds took. With
/// `peer`, the RK4 peer ([`crate::dynamics::peer`]) runs the bag's drive
/// history too, interleaved with the replay over [`PEER_ROUNDS`] rounds, and
/// both real-time factors (medians) and their ratio are printed.
pub fn bench_replay(bag: &Path, config: &RecordedConfigArgs, peer: bool) -> anyhow::Result<()> {
    let rounds = if peer { PEER_ROUNDS } else { 1 };
    let (mut replay_times, mut peer_times) = (Vec::new(), Vec::new());
    let mut peer_run = None;
    for _ in 0..rounds {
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
        replay_times.push((wall, cpu));
        if peer {
            let history = drive_history(&reader, bag)?;
            peer_times.push(time_peer(&params, &history, &mut peer_run)?);
        }
        if replay_times.len() < rounds {
            continue;
        }
        let (wall, cpu) = medians(&replay_times);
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
        let analysis = params.typed().analysis;
        println!(
            "grid: analysis.steps_per_cycle = {}, analysis.max_step_us = {}",
            analysis.steps_per_cycle, analysis.max_step_us
        );
        // (The grid applies to the RK4 paths; the Taylor-series steps are the model's own.)
        println!(
            "integrator: analysis.integrator = {}",
            analysis.integrator.word()
        );
        if let Some((seconds, steps)) = peer_run {
            print_peer(
                rounds,
                report.seconds,
                (wall, cpu),
                seconds,
                steps,
                medians(&peer_times),
            );
        }
    }
    Ok(())
}

/// Rounds of `bench --replay BAG --peer` (medians are printed).
pub const PEER_ROUNDS: usize = 5;

/// Median wall and CPU seconds of timed runs.
pub(super) fn medians(times: &[(f64, Option<f64>)]) -> (f64, Option<f64>) {
    let median = |mut v: Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let wall = median(times.iter().map(|t| t.0).collect());
    let cpu: Option<Vec<f64>> = times.iter().map(|t| t.1).collect();
    (wall, cpu.map(median))
}

/// The peer's line and the ratio of the real-time factors, ours over the peer's.
pub(super) fn print_peer(
    rounds: usize,
    ours_seconds: f64,
    ours: (f64, Option<f64>),
    peer_seconds: f64,
    peer_steps: u64,
    peer: (f64, Option<f64>),
) {
    let rt = |s: f64, t: f64| s / t;
    println!(
        "RK4 peer ({} steps per mesh cycle, event-aligned, states only): {peer_seconds:.2} s in {:.3} s wall = {:.1}x real time{} ({peer_steps} steps)",
        PEER_STEPS_PER_CYCLE,
        peer.0,
        rt(peer_seconds, peer.0),
        peer.1
            .map(|c| format!(", {:.1}x on CPU time", rt(peer_seconds, c)))
            .unwrap_or_default(),
    );
    println!(
        "gearnoise / peer real-time factor: {:.2} wall{} (medians of {rounds} interleaved rounds)",
        rt(ours_seconds, ours.0) / rt(peer_seconds, peer.0),
        match (ours.1, peer.1) {
            (Some(a), Some(b)) => format!(", {:.2} CPU", rt(ours_seconds, a) / rt(peer_seconds, b)),
            _ => String::new(),
        },
    );
}

/// Steps per mesh cycle of the peer (issue 16).
pub const PEER_STEPS_PER_CYCLE: usize = 128;

/// Time the peer over held `history` (log time s, rpm, N·m; the last entry
/// is the end of the run); `run` gets (simulated s, steps).
fn time_peer(
    params: &ParamSet,
    history: &[(f64, f64, f64)],
    run: &mut Option<(f64, u64)>,
) -> anyhow::Result<(f64, Option<f64>)> {
    let system = crate::dynamics::GearSystem::from_params(&params.typed())?;
    let (&(end, _, _), samples) = history.split_last().unwrap_or((&(0.0, 0.0, 0.0), &[]));
    let pieces = held_pieces(samples, end);
    time_pieces(&system, &pieces, run)
}

/// Time the peer of `system` over `pieces` from rest; `run` gets (simulated s, steps).
pub(super) fn time_pieces(
    system: &crate::dynamics::GearSystem,
    pieces: &[PeerPiece],
    run: &mut Option<(f64, u64)>,
) -> anyhow::Result<(f64, Option<f64>)> {
    let peer = Rk4Peer::new(system, PEER_STEPS_PER_CYCLE)
        .map_err(|e| crate::Error::invalid("--peer", "set", e.to_string()))?;
    let (mut x, mut phase) = (PeerState::zeros(), 0.0);
    let clock = Clock::start();
    let steps = peer.run(&mut x, &mut phase, pieces);
    let times = clock.elapsed();
    // (The state is used, so the loop is not optimised away.)
    std::hint::black_box(x);
    *run = Some((pieces.iter().map(|p| p.seconds).sum(), steps));
    Ok(times)
}

/// The held drive history of a bag's `ShaftState` inputs: (log time s from
/// the first, rpm, N·m), then (end of the recording, 0, 0).
fn drive_history(reader: &BagReader, bag: &Path) -> anyhow::Result<Vec<(f64, f64, f64)>> {
    let mut raw = Vec::new();
    for msg in reader.messages() {
        let msg = msg?;
        if InputKind::of_type(&msg.topic.type_name) != Some(InputKind::Shaft) {
            continue;
        }
        if let Ok(Input::Shaft(s)) = InputKind::Shaft.decode(&msg.data) {
            raw.push((msg.log_time, s.speed_rpm, s.torque_nm));
        }
    }
    let Some(&(first, _, _)) = raw.first() else {
        return Err(crate::recording::RecordingError::new(
            bag,
            None,
            "the RK4 peer needs ShaftState inputs".to_string(),
        )
        .into());
    };
    let end = reader.time_range().map_or(first, |(_, e)| e);
    let s = |ns: u64| ns.saturating_sub(first) as f64 * 1e-9;
    let mut out: Vec<_> = raw.iter().map(|&(t, r, q)| (s(t), r, q)).collect();
    out.push((s(end), 0.0, 0.0));
    Ok(out)
}
