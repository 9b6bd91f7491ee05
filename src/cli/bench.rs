//! `gearnoise bench`: wall-clock figures of the hot paths, printed as ratios
//! (simulated seconds per wall second) so runs compare side by side.
//!
//! Besides wall time it prints the CPU time of the thread where the OS tells
//! it (Linux `/proc/thread-self/schedstat`), which is what a loaded, shared
//! machine still measures fairly. The model itself never reads a clock.

use std::time::Instant;

use clap::Args;

use super::bench_session::{bench_replay, bench_session, print_peer, time_pieces};
use super::RecordedConfigArgs;
use crate::analysis::analyze_system;
use crate::dynamics::peer::PeerPiece;
use crate::dynamics::simulator::{DriveRamp, SimState, Simulator};
use crate::dynamics::{GearSystem, Method};

#[derive(Debug, Args)]
pub struct BenchArgs {
    #[command(flatten)]
    config: RecordedConfigArgs,
    /// Simulated seconds of the transient run, at least two blocks, at most 3600 (the
    /// first block, which builds the propagator, is timed apart: the real-time factor is
    /// over the rest), or of the session run (at least 0.02).
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    seconds: f64,
    /// Output sample rate of the transient run, Hz, in (0, 1e6].
    #[arg(long, default_value_t = 51_200.0, allow_negative_numbers = true)]
    sample_rate_hz: f64,
    /// Samples per `Simulator::advance` block of the transient run (512 = 10 ms at 51.2 kHz),
    /// in [1, 1048576].
    #[arg(long, default_value_t = 512, allow_negative_numbers = true)]
    block: i64,
    /// Run the transient as a run-up: the speed ramps linearly block by block
    /// from `operating.speed_rpm` to this value (rpm) over the run (the
    /// speed-ramp path: RK4 in the mesh phase on the stage grid, or the
    /// time-domain RK4 where that does not apply; without it the speed is
    /// held and the propagator path runs).
    #[arg(long, allow_negative_numbers = true)]
    ramp_to_rpm: Option<f64>,
    /// Steady-state analyses to time, in [1, 1000000].
    #[arg(long, default_value_t = 50, allow_negative_numbers = true)]
    repeats: i64,
    /// Instead: time the node's session (10 ms blocks by default) at the
    /// operating point, fed 100 Hz `ShaftState` inputs for `--seconds`.
    #[arg(long)]
    session: bool,
    /// Instead: time `gearnoise replay` of this bag (no output bag written).
    #[arg(long, value_name = "BAG")]
    replay: Option<std::path::PathBuf>,
    /// Instead, time `compare` on a synthetic run of this many seconds at
    /// --sample-rate-hz (a 1000 → 5000 rpm run-up, measured and predicted
    /// streams as VibrationBlocks, written to a temporary bag first), in (0, 3600].
    #[arg(long, value_name = "SECONDS", allow_negative_numbers = true)]
    compare_seconds: Option<f64>,
    /// Also time the plain event-aligned RK4 peer (128 steps per mesh cycle,
    /// states only) on the same speed/torque history (the transient run's, or
    /// with --replay the bag's), and print both real-time factors and their ratio.
    #[arg(long)]
    peer: bool,
}

/// CPU time of this thread, s, where the OS reports it.
fn cpu_seconds() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let ns: f64 = text.split_whitespace().next()?.parse().ok()?;
    Some(ns * 1e-9)
}

/// Wall and CPU time since a start point.
pub(super) struct Clock {
    wall: Instant,
    cpu: Option<f64>,
}

impl Clock {
    pub(super) fn start() -> Self {
        Clock {
            wall: Instant::now(),
            cpu: cpu_seconds(),
        }
    }

    /// (wall s, CPU s if known).
    pub(super) fn elapsed(&self) -> (f64, Option<f64>) {
        let wall = self.wall.elapsed().as_secs_f64();
        let cpu = match (self.cpu, cpu_seconds()) {
            (Some(a), Some(b)) => Some(b - a),
            _ => None,
        };
        (wall, cpu)
    }
}

pub(super) fn cpu_note(cpu: Option<f64>, scale: f64, unit: &str) -> String {
    cpu.map(|c| format!(" ({:.3} {unit} CPU)", c * scale))
        .unwrap_or_default()
}

/// The run's sizes: (samples per block, steady-state repeats), or the option out of range.
fn checked(args: &BenchArgs) -> anyhow::Result<(usize, usize)> {
    use crate::Error;
    let within = |v: f64, low: f64, low_open: bool, high: f64| {
        v.is_finite() && (if low_open { v > low } else { v >= low }) && v <= high
    };
    if let Some(s) = args.compare_seconds {
        if !within(s, 0.0, true, 3600.0) {
            return Err(Error::invalid(
                "--compare-seconds",
                crate::error::compact(s),
                "a number in (0, 3600]",
            )
            .into());
        }
    }
    if !within(args.sample_rate_hz, 0.0, true, 1e6) {
        let accepted = "a number in (0, 1000000]";
        return Err(Error::invalid(
            "--sample-rate-hz",
            crate::error::compact(args.sample_rate_hz),
            accepted,
        )
        .into());
    }
    if !(1..=1 << 20).contains(&args.block) {
        let accepted = "an integer in [1, 1048576]";
        return Err(Error::invalid("--block", args.block, accepted).into());
    }
    if !(1..=1_000_000).contains(&args.repeats) {
        let accepted = "an integer in [1, 1000000]";
        return Err(Error::invalid("--repeats", args.repeats, accepted).into());
    }
    // The transient times the blocks after the first: at least one more.
    let (min_s, why) = if args.session {
        (0.02, "two 10 ms inputs".to_string())
    } else {
        // Rounded up to the µs so that the bound reads well and still holds two blocks.
        let s = (2e6 * args.block as f64 / args.sample_rate_hz).ceil() * 1e-6;
        (
            s,
            format!(
                "two blocks of {} samples at {} Hz",
                args.block, args.sample_rate_hz
            ),
        )
    };
    if !within(args.seconds, min_s, false, 3600.0) {
        let accepted = format!("a number in [{min_s}, 3600] ({why})");
        return Err(Error::invalid("--seconds", args.seconds, accepted).into());
    }
    Ok((args.block as usize, args.repeats as usize))
}

pub fn run(args: &BenchArgs) -> anyhow::Result<()> {
    let (block, repeats) = checked(args)?;
    if let Some(seconds) = args.compare_seconds {
        return super::bench_compare::bench_compare(seconds, args.sample_rate_hz);
    }
    if let Some(bag) = &args.replay {
        return bench_replay(bag, &args.config, args.peer);
    }
    let (params, _) = args.config.load_for(None)?;
    if args.session {
        return bench_session(&params, args.seconds);
    }
    let typed = params.typed();
    let system = GearSystem::from_params(&typed)?;
    let (rpm, torque) = (typed.operating.speed_rpm, typed.operating.torque_nm);
    let steps = typed.analysis.steps_per_cycle as usize;
    let sim = Simulator::new(&system, steps)
        .with_max_step(typed.analysis.max_step_us * 1e-6)
        .with_integrator(typed.analysis.integrator);
    let dt = 1.0 / args.sample_rate_hz;
    let samples = (args.seconds * args.sample_rate_hz).round() as usize;
    let total = samples.max(1) as f64;
    let speed_at = |k: usize| match args.ramp_to_rpm {
        Some(end) => rpm + (end - rpm) * (k as f64 / total).min(1.0),
        None => rpm,
    };
    let drive_at = |k: usize, n: usize| DriveRamp {
        speed_start_rpm: speed_at(k),
        speed_end_rpm: speed_at(k + n),
        torque_start_nm: torque,
        torque_end_nm: torque,
    };
    let mut state = SimState::default();
    let mut checksum = 0.0;
    // The first block builds the propagator of the operating point.
    let first = Clock::start();
    sim.advance(&mut state, &drive_at(0, block), dt, block, |y| {
        checksum += y[3]
    });
    let (first_wall, _) = first.elapsed();
    let clock = Clock::start();
    let mut pieces = Vec::new();
    let mut done = block;
    let (mut worst_wall, mut blocks) = (0.0_f64, 0usize);
    while done < samples {
        let n = block.min(samples - done);
        let d = drive_at(done, n);
        pieces.push(PeerPiece {
            seconds: n as f64 * dt,
            speed_start_rpm: d.speed_start_rpm,
            speed_end_rpm: d.speed_end_rpm,
            torque_start_nm: d.torque_start_nm,
            torque_end_nm: d.torque_end_nm,
        });
        let t = Instant::now();
        sim.advance(&mut state, &drive_at(done, n), dt, n, |y| checksum += y[3]);
        worst_wall = worst_wall.max(t.elapsed().as_secs_f64());
        done += n;
        blocks += 1;
    }
    let (wall, cpu) = clock.elapsed();
    let simulated = (samples - block) as f64 * dt;
    println!(
        "transient {}: {:.3} simulated s; after the first block: {:.3} s in {:.3} s wall = {:.1}x real time{} \
         ({rpm} rpm{}, {steps} steps/cycle, outputs at {} Hz, blocks of {block}; checksum {checksum:.6e})",
        system.model.name(),
        samples as f64 * dt,
        simulated,
        wall,
        simulated / wall,
        cpu.map(|c| format!(", {:.1}x on CPU time", simulated / c))
            .unwrap_or_default(),
        args.ramp_to_rpm
            .map(|r| format!(" ramping to {r} rpm"))
            .unwrap_or_default(),
        args.sample_rate_hz
    );
    if blocks > 0 {
        println!(
            "block of {block} samples ({:.2} ms simulated): {:.3} ms mean{}, {:.3} ms worst wall; \
             first block (builds the propagator if held): {:.3} ms wall",
            block as f64 * dt * 1e3,
            wall / blocks as f64 * 1e3,
            cpu_note(cpu.map(|c| c / blocks as f64), 1e3, "ms"),
            worst_wall * 1e3,
            first_wall * 1e3,
        );
    }
    if args.peer && !pieces.is_empty() {
        let mut run = None;
        let times = time_pieces(&system, &pieces, &mut run)?;
        if let Some((seconds, steps)) = run {
            print_peer(1, simulated, (wall, cpu), seconds, steps, times);
        }
    }
    let clock = Clock::start();
    for _ in 0..repeats {
        analyze_system(&system, &params, Method::Shooting)?;
    }
    let (wall, cpu) = clock.elapsed();
    let per = repeats as f64;
    println!(
        "analyze (shooting): {:.3} ms per operating point{} ({} runs)",
        wall / per * 1e3,
        cpu_note(cpu.map(|c| c / per), 1e3, "ms"),
        repeats
    );
    Ok(())
}
