//! The block loop shared by the live node, offline replay and the demo: stamped
//! inputs in, vibration blocks and order-tracked harmonic levels out. Model time
//! is passed in through the input stamps; nothing here reads a clock.

use super::clock::BlockClock;
use super::inputs::{DriveInputs, DriveSample, InputLimits, Interpolation, Rejection};
use super::order_tracking::{OrderTracker, PhaseSample};
use super::torque_history::TorqueHistory;
use crate::acoustics::{spl_at, SplLevels, TransferFunction};
use crate::config::Params;
use crate::dynamics::equations::{Channel, ALL_CHANNELS};
use crate::dynamics::simulator::{
    BuildClock, BuildCounts, DriveRamp, Integrator, PhaseLaw, PropagatorCache, SimState, Simulator,
    MAX_STEP_SECONDS,
};
use crate::dynamics::GearSystem;
use crate::excitation::{GearSide, ToothSurface};
use gearnoise_core::Result;

/// Settings of the block loop.
#[derive(Debug, Clone, PartialEq)]
pub struct PipelineSettings {
    /// Output samples per block.
    pub block_samples: usize,
    /// Output sample rate, Hz.
    pub sample_rate_hz: f64,
    /// Integration steps per mesh cycle.
    pub steps_per_cycle: usize,
    /// Longest integration step of the RK4 paths, s.
    pub max_step_seconds: f64,
    /// How the model advances (`analysis.integrator`).
    pub integrator: Integrator,
    /// Pinion revolutions of the order-tracking window.
    pub revolutions: usize,
    /// Mesh harmonics reported.
    pub harmonics: usize,
    /// Input older than this (s) makes the outputs stale and stops them.
    pub input_timeout_s: f64,
    pub interpolation: Interpolation,
    pub limits: InputLimits,
}

impl Default for PipelineSettings {
    /// 10 ms blocks at 51.2 kHz, 10-revolution order tracking, 5 harmonics.
    fn default() -> Self {
        PipelineSettings {
            block_samples: 512,
            sample_rate_hz: 51_200.0,
            steps_per_cycle: 256,
            max_step_seconds: MAX_STEP_SECONDS,
            integrator: Integrator::Taylor,
            revolutions: 10,
            harmonics: 5,
            input_timeout_s: 0.5,
            interpolation: Interpolation::Hold,
            limits: InputLimits::default(),
        }
    }
}

/// One block of output samples (what `VibrationBlock` carries).
#[derive(Debug, Clone, PartialEq)]
pub struct VibrationData {
    /// Model time of the first sample, s.
    pub start_time: f64,
    pub sample_rate_hz: f64,
    /// Mesh phase at the first sample, mesh cycles.
    pub mesh_phase: f64,
    /// Speed and torque in force at the block start, rpm and N·m.
    pub speed_rpm: f64,
    pub torque_nm: f64,
    /// Mesh-point accelerations px, py, gx, gy, m/s².
    pub accel: [Vec<f64>; 4],
    /// Bearing forces px, py, gx, gy, N.
    pub bearing_force: [Vec<f64>; 4],
    /// Dynamic transmission error, µm.
    pub dte_um: Vec<f64>,
}

/// Order-tracked levels of one mesh harmonic (what `HarmonicLevel` carries).
#[derive(Debug, Clone, PartialEq)]
pub struct HarmonicLevel {
    pub order: usize,
    pub frequency_hz: f64,
    pub spl: Option<SplLevels>,
    /// Amplitudes px, py, gx, gy: accelerations m/s², bearing forces N.
    pub accel: [f64; 4],
    pub bearing_force: [f64; 4],
}

/// Harmonic levels over the last order-tracking window.
#[derive(Debug, Clone, PartialEq)]
pub struct HarmonicReport {
    /// Model time at the window end, s.
    pub time: f64,
    /// Means over the window: pinion speed (its revolutions over its
    /// duration), rpm; torque (time average), N·m; mesh frequency, Hz.
    pub speed_rpm: f64,
    pub torque_nm: f64,
    pub mesh_frequency_hz: f64,
    pub revolutions: usize,
    pub harmonics: Vec<HarmonicLevel>,
}

/// What one call of [`Pipeline::step_block`] produced.
#[derive(Debug, Clone, PartialEq)]
pub enum BlockOutcome {
    /// A computed block.
    Block(Box<VibrationData>),
    /// No (fresh) input: the model time advanced, nothing was computed.
    Stale {
        /// Age of the input in force at the block start, s (∞ without any input).
        input_age_s: f64,
    },
}

/// Sort block cuts by sample index and keep one per index, with the latest
/// lookup time.
fn sort_cuts(cuts: &mut Vec<(usize, f64)>) {
    cuts.sort_by(|x, y| x.0.cmp(&y.0).then(x.1.total_cmp(&y.1)));
    cuts.dedup_by(|later, earlier| {
        let same = later.0 == earlier.0;
        if same {
            earlier.1 = earlier.1.max(later.1);
        }
        same
    });
}

/// The order-tracked channels: accelerations px, py, gx, gy, then bearing
/// forces px, py, gx, gy (a contiguous run of the channel list).
fn tracked() -> &'static [Channel] {
    &ALL_CHANNELS[Channel::AccelPx as usize..=Channel::BearingGy as usize]
}

/// The model, its state and its inputs.
#[derive(Debug, Clone)]
pub struct Pipeline {
    system: GearSystem,
    settings: PipelineSettings,
    gamma: TransferFunction,
    sim: SimState,
    /// The block grid (from the first accepted drive input), integer ns.
    clock: BlockClock,
    inputs: DriveInputs,
    tracker: OrderTracker<8>,
    /// The torque over the tracker's samples (for the reports' mean).
    torque_history: TorqueHistory,
    pending: Vec<ToothSurface>,
    /// The simulator's propagator, kept across blocks of the same system.
    cache: PropagatorCache,
}

impl Pipeline {
    /// A pipeline for the system and acoustics described by `params`.
    pub fn new(params: &Params, settings: PipelineSettings) -> Result<Self> {
        let system = GearSystem::from_params(params)?;
        crate::dynamics::stability::check_max_step(
            &system,
            settings.max_step_seconds,
            "analysis.max_step_us",
        )?;
        let teeth = system.mesh.pair.spec.pinion.teeth;
        Ok(Pipeline {
            clock: BlockClock::new(settings.block_samples, settings.sample_rate_hz),
            tracker: OrderTracker::new(settings.revolutions, teeth, settings.harmonics),
            torque_history: TorqueHistory::default(),
            inputs: DriveInputs::new(settings.limits, settings.interpolation),
            gamma: TransferFunction::from_params(&params.acoustics)?,
            system,
            settings,
            sim: SimState::default(),
            pending: Vec::new(),
            cache: PropagatorCache::default(),
        })
    }

    /// The gear system the pipeline runs.
    pub fn system(&self) -> &GearSystem {
        &self.system
    }

    /// Propagators and stage grids built so far (see [`BuildCounts`]).
    pub fn propagator_builds(&self) -> BuildCounts {
        self.cache.builds()
    }

    /// Time the propagator builds from now on with `clock` (a benchmark's;
    /// results do not change).
    pub fn time_builds_with(&mut self, clock: BuildClock) {
        self.cache.time_builds_with(clock);
    }

    /// Model time of the next block start, s.
    pub fn time(&self) -> f64 {
        self.sim.time
    }

    /// Duration of one block, s.
    pub fn block_seconds(&self) -> f64 {
        self.clock.block_seconds()
    }

    /// The block grid: block times in integer ns since the inputs' epoch.
    pub fn clock(&self) -> &BlockClock {
        &self.clock
    }

    /// Replace the accepted input ranges (takes effect for the next sample offered).
    pub fn set_limits(&mut self, limits: InputLimits) {
        self.settings.limits = limits;
        self.inputs.set_limits(limits);
    }

    /// The newest accepted drive sample.
    pub fn latest_drive(&self) -> Option<&DriveSample> {
        self.inputs.latest()
    }

    /// Offer a drive sample; a rejected one (Err: the field and why) leaves
    /// the last good input in force. The session counts rejections.
    pub fn push_drive(&mut self, sample: DriveSample) -> std::result::Result<(), Rejection> {
        let r = self.inputs.push(sample);
        match &r {
            Ok(()) if !self.clock.started() => {
                self.clock.start(sample.time);
                self.sim.time = self.clock.boundary_s(0);
            }
            _ => {}
        }
        r
    }

    /// A new surface for one gear; it takes effect at the next tooth
    /// engagement (within one output sample after it).
    pub fn set_surface(&mut self, surface: ToothSurface) {
        self.pending.retain(|s| s.side() != surface.side());
        self.pending.push(surface);
    }

    fn install_pending(&mut self) {
        // The propagator is one of the old surfaces.
        self.cache.forget();
        for s in self.pending.drain(..) {
            match s.side() {
                GearSide::Pinion => self.system.mesh.pinion_surface = s,
                GearSide::Gear => self.system.mesh.gear_surface = s,
            }
        }
    }

    /// Model time after `blocks` more blocks, s (the block grid from the
    /// first accepted input: [`Self::time`] for 0).
    pub fn time_after_blocks(&self, blocks: u64) -> f64 {
        if blocks == 0 {
            return self.sim.time;
        }
        self.clock.boundary_s(blocks)
    }

    /// Age of the drive input in force at model time t, s (∞ without one).
    fn input_age_at(&self, t: f64) -> f64 {
        self.inputs
            .in_force(t)
            .map_or(f64::INFINITY, |s| t - s.time)
    }

    /// Whether every block from the next one on is stale until a new drive
    /// input is offered: the newest is stamped at or before the model time
    /// and already older than the input timeout there, and its age only grows.
    pub fn stale_until_new_input(&self) -> bool {
        let t0 = self.sim.time;
        let age = self.input_age_at(t0);
        self.inputs.latest().is_none_or(|s| s.time <= t0)
            && (age > self.settings.input_timeout_s || age.is_nan())
    }

    /// `blocks` calls of [`Self::step_block`] that are all stale (the caller
    /// checked [`Self::stale_until_new_input`] and offers no input between),
    /// in constant time: a long gap in the input costs nothing. Returns the
    /// input age at the last block's start, s, as its `Stale` outcome would.
    pub fn skip_stale_blocks(&mut self, blocks: u64) -> f64 {
        if blocks == 0 {
            return self.input_age_at(self.sim.time);
        }
        let last_start = self.time_after_blocks(blocks - 1);
        let end = self.time_after_blocks(blocks);
        self.clock.advance(blocks);
        self.go_stale(end);
        self.input_age_at(last_start)
    }

    /// A stale block (or run of them) ends at model time `t1`, s: nothing was
    /// computed, and the order-tracking window starts afresh after the gap.
    fn go_stale(&mut self, t1: f64) {
        self.sim.time = t1;
        self.tracker.clear();
        self.torque_history.clear();
    }

    /// Advance the model by one block from [`Self::time`].
    pub fn step_block(&mut self) -> BlockOutcome {
        let t0 = self.sim.time;
        let n = self.settings.block_samples;
        let dt = 1.0 / self.settings.sample_rate_hz;
        let t1 = self.time_after_blocks(1);
        self.clock.advance(1);
        // The block is stale when the input in force at its start is: after
        // a gap, an input arriving inside a block takes over from the next.
        let age = self.input_age_at(t0);
        let ramp = match self.inputs.ramp(t0, t1) {
            Some(r) if age <= self.settings.input_timeout_s => r,
            _ => {
                self.go_stale(t1);
                return BlockOutcome::Stale { input_age_s: age };
            }
        };
        let mut data = VibrationData {
            start_time: t0,
            sample_rate_hz: self.settings.sample_rate_hz,
            mesh_phase: self.sim.phase,
            speed_rpm: ramp.speed_start_rpm,
            torque_nm: ramp.torque_start_nm,
            accel: std::array::from_fn(|_| Vec::with_capacity(n)),
            bearing_force: std::array::from_fn(|_| Vec::with_capacity(n)),
            dte_um: Vec::with_capacity(n),
        };
        // Pieces of constant course: cut at every input sample stamped inside
        // the block (from the first output sample at or after its stamp), so
        // an input takes effect in the block in which it arrives. Each cut
        // carries the time its drive is looked up at.
        let mut cuts: Vec<(usize, f64)> = vec![(0, t0), (n, t1)];
        // (A stamp within 1e-6 of a sample period after a sample time counts as on it.)
        for ts in self.inputs.changes_in(t0, t1) {
            let i = (((ts - t0) / dt - 1e-6).ceil().max(0.0) as usize).min(n);
            cuts.push((i, (t0 + i as f64 * dt).max(ts)));
        }
        sort_cuts(&mut cuts);
        // A pending profile switches at the first sample at or after the next
        // engagement: one more cut there.
        let split = if self.pending.is_empty() {
            n
        } else {
            self.first_sample_past(self.sim.phase.floor() + 1.0, &cuts, dt, ramp)
        };
        if split < n {
            cuts.push((split, t0 + split as f64 * dt));
            sort_cuts(&mut cuts);
        }
        for w in cuts.windows(2) {
            let ((a, at_a), (b, at_b)) = (w[0], w[1]);
            if a == split && split < n {
                self.install_pending();
            }
            let piece = self.inputs.ramp(at_a, at_b).unwrap_or(ramp);
            if a == 0 {
                data.speed_rpm = piece.speed_start_rpm;
                data.torque_nm = piece.torque_start_nm;
            }
            // (VibrationBlock carries no ε or net Δh.)
            let simulator = Simulator::with_cache(
                &self.system,
                self.settings.steps_per_cycle,
                std::mem::take(&mut self.cache),
            )
            .with_max_step(self.settings.max_step_seconds)
            .with_integrator(self.settings.integrator)
            .without_reports();
            // Each sample with the mesh phase the simulator computed it at.
            let (tracker, mut k) = (&mut self.tracker, a);
            simulator.advance_phased(&mut self.sim, &piece, dt, b - a, |phase, y| {
                let values: [f64; 8] = std::array::from_fn(|i| y[tracked()[i] as usize]);
                for i in 0..4 {
                    data.accel[i].push(values[i]);
                    data.bearing_force[i].push(values[4 + i]);
                }
                data.dte_um.push(y[Channel::Dte as usize] * 1e6);
                tracker.push(PhaseSample {
                    phase,
                    time: t0 + k as f64 * dt,
                    values,
                });
                k += 1;
            });
            self.cache = simulator.into_cache();
            self.torque_history.push(
                t0 + a as f64 * dt,
                t0 + b as f64 * dt,
                piece.torque_start_nm,
                piece.torque_end_nm,
            );
        }
        self.sim.time = t1;
        if let Some(oldest) = self.tracker.oldest_time() {
            self.torque_history.forget_before(oldest);
        }
        if self.pending.is_empty() {
            self.inputs.discard_before(t0);
        }
        BlockOutcome::Block(Box::new(data))
    }

    /// The first sample of the block whose mesh phase reaches `target`
    /// (cycles), walking the pieces `cuts` as [`Self::step_block`] will run
    /// them; the block length if none does.
    fn first_sample_past(
        &self,
        target: f64,
        cuts: &[(usize, f64)],
        dt: f64,
        ramp: DriveRamp,
    ) -> usize {
        let teeth = self.system.mesh.pair.spec.pinion.teeth;
        let mut phase = self.sim.phase;
        for w in cuts.windows(2) {
            let ((a, at_a), (b, at_b)) = (w[0], w[1]);
            let piece = self.inputs.ramp(at_a, at_b).unwrap_or(ramp);
            let law = PhaseLaw::new(phase, teeth, &piece, (b - a) as f64 * dt);
            if let Some(k) = (0..b - a).find(|&k| law.phase(k as f64 * dt) >= target) {
                return a + k;
            }
            phase = law.phase((b - a) as f64 * dt);
        }
        cuts.last().map_or(0, |c| c.0)
    }

    /// Order-tracked harmonic levels over the last window (None until full).
    pub fn harmonics(&self) -> Option<HarmonicReport> {
        let amps = self.tracker.mesh_harmonics(self.settings.harmonics)?;
        // Means over the window: its mesh cycles over its duration, and the
        // time average of the torque the model ran on.
        let (start, end) = self.tracker.window_times()?;
        let mesh_frequency_hz = self.tracker.cycles() as f64 / (end - start);
        let speed_rpm =
            60.0 * mesh_frequency_hz / f64::from(self.system.mesh.pair.spec.pinion.teeth);
        let torque_nm = self.torque_history.mean(start, end)?;
        let harmonics = amps
            .iter()
            .enumerate()
            .map(|(i, row)| {
                let f = (i + 1) as f64 * mesh_frequency_hz;
                let a = |k: usize| row[k].norm();
                HarmonicLevel {
                    order: i + 1,
                    frequency_hz: f,
                    spl: spl_at(&self.gamma, f, a(0), a(1)).ok(),
                    accel: [a(0), a(1), a(2), a(3)],
                    bearing_force: [a(4), a(5), a(6), a(7)],
                }
            })
            .collect();
        Some(HarmonicReport {
            time: self.sim.time,
            speed_rpm,
            torque_nm,
            mesh_frequency_hz,
            revolutions: self.settings.revolutions,
            harmonics,
        })
    }
}
