//! Transient simulation under varying speed and torque (docs/model.md §2, §6):
//! the model state plus the mesh phase, advanced block by block with time
//! passed in. The same calls always give bit-identical outputs (no clocks, no
//! threads, no globals).
//!
//! With [`Integrator::Taylor`] (the default) every block of a model whose
//! coefficients are linear between events takes Taylor-series steps
//! (`simulator_taylor.rs`). Otherwise one of the RK4 paths, chosen by the
//! block's drive alone (so the choice never depends on history):
//! - constant speed and torque over the block, linear model, sine or uniform
//!   surfaces: the exact one-cycle propagator of [`CycleTable`] (built once per
//!   operating point and kept until a block at another one), with one short
//!   RK4 step from the grid node before each output sample;
//! - a speed ramp at constant torque of such a model: RK4 in the mesh phase on
//!   the propagator's stage grid (`simulator_ramp.rs`);
//! - otherwise (torque ramps, contact loss, measured per-tooth traces):
//!   RK4 whose steps land on every event phase, on a uniform phase grid of
//!   `steps_per_cycle` and on every output sample time ([`Simulator::advance_rk4`]).

use std::cell::{Cell, OnceCell, RefCell};

use super::coefficients::{dynamic_coefficients, mesh_coefficients};
use super::equations::{motion, outputs, Outputs, State};
use super::grid::cycle_events;
use super::propagator::CycleTable;
use super::rk4::{rk4_step, StagePoint};
use super::series::SeriesModel;
use super::stage_grid::StageGrid;
use super::system::GearSystem;
use crate::gear::rpm_to_rad_per_s;

/// The drive over one block: pinion speed and torque go linearly from their
/// start to their end values over the block (hold = equal start and end).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DriveRamp {
    /// Pinion speed at the block start and end, rpm.
    pub speed_start_rpm: f64,
    pub speed_end_rpm: f64,
    /// Pinion torque at the block start and end, N·m.
    pub torque_start_nm: f64,
    pub torque_end_nm: f64,
}

impl DriveRamp {
    /// Constant speed and torque.
    pub fn constant(speed_rpm: f64, torque_nm: f64) -> Self {
        DriveRamp {
            speed_start_rpm: speed_rpm,
            speed_end_rpm: speed_rpm,
            torque_start_nm: torque_nm,
            torque_end_nm: torque_nm,
        }
    }
}

/// Everything that evolves: elastic state, mesh phase and model time.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SimState {
    pub state: State,
    /// Mesh phase Φ, mesh cycles.
    pub phase: f64,
    /// Model time, s (passed in by the caller's block arithmetic, never read from a clock).
    pub time: f64,
}

/// Mesh phase and pinion speed along a block with linearly varying speed:
/// Φ(s) = Φ0 + z_p/2π ∫Ω, the closed form every caller uses, so the phases a
/// block's samples were computed at can be told exactly.
#[derive(Debug, Clone, Copy)]
pub struct PhaseLaw {
    phase0: f64,
    /// dΦ/dt per rad/s of pinion speed: z_p / 2π.
    per_omega: f64,
    omega0: f64,
    /// dΩ/dt, rad/s².
    alpha: f64,
    torque0: f64,
    torque_rate: f64,
}

impl PhaseLaw {
    /// The law of a block of `span` seconds from `phase0` (mesh cycles) under
    /// `drive`, for a `teeth`-tooth pinion.
    pub fn new(phase0: f64, teeth: u32, drive: &DriveRamp, span: f64) -> Self {
        let omega0 = rpm_to_rad_per_s(drive.speed_start_rpm);
        let omega1 = rpm_to_rad_per_s(drive.speed_end_rpm);
        PhaseLaw {
            phase0,
            per_omega: f64::from(teeth) / (2.0 * std::f64::consts::PI),
            omega0,
            alpha: if span > 0.0 {
                (omega1 - omega0) / span
            } else {
                0.0
            },
            torque0: drive.torque_start_nm,
            torque_rate: if span > 0.0 {
                (drive.torque_end_nm - drive.torque_start_nm) / span
            } else {
                0.0
            },
        }
    }

    /// Mesh phase (cycles) at `s` seconds into the block.
    pub fn phase(&self, s: f64) -> f64 {
        self.phase0 + self.per_omega * (self.omega0 * s + 0.5 * self.alpha * s * s)
    }

    /// Pinion speed Ω_p (rad/s) at `s` seconds into the block.
    pub(super) fn omega(&self, s: f64) -> f64 {
        self.omega0 + self.alpha * s
    }

    /// dΩ_p/dt over the block, rad/s².
    pub(super) fn alpha(&self) -> f64 {
        self.alpha
    }

    /// dT_p/dt over the block, N·m/s.
    pub(super) fn torque_rate(&self) -> f64 {
        self.torque_rate
    }

    /// dΦ/dt per rad/s of pinion speed: z_p / 2π.
    pub(super) fn per_omega(&self) -> f64 {
        self.per_omega
    }

    /// The mesh frequency dΦ/dt (cycles/s) where the phase is `phase`
    /// (≥ Φ0), from (dΦ/dt)² = (dΦ/dt)₀² + 2 (z_p/2π) α (Φ − Φ0).
    pub(super) fn mesh_rate_at(&self, phase: f64) -> f64 {
        let f0 = self.per_omega * self.omega0;
        (f0 * f0 + 2.0 * self.per_omega * self.alpha * (phase - self.phase0))
            .max(0.0)
            .sqrt()
    }

    /// Pinion torque T_p (N·m) at `s` seconds into the block.
    pub(super) fn torque(&self, s: f64) -> f64 {
        self.torque0 + self.torque_rate * s
    }

    /// Time s ≥ 0 at which the phase reaches `target` (≥ phase(0)).
    pub(super) fn time_of(&self, target: f64) -> f64 {
        let d = (target - self.phase0) / self.per_omega;
        let disc = (self.omega0 * self.omega0 + 2.0 * self.alpha * d).max(0.0);
        2.0 * d / (self.omega0 + disc.sqrt())
    }
}

/// Shortest constant-speed stretch worth building a propagator for, s (the
/// build costs about as much as 5 ms of RK4 at the reference point).
pub(super) const MIN_TABLE_SECONDS: f64 = 5e-3;

/// Longest integration step by default, s (`analysis.max_step_us`): at low
/// speed, where `steps_per_cycle` alone would make long steps, this sets the
/// accuracy (the highest natural frequency of the reference gear, 5.1 kHz, is
/// then resolved at ω h ≤ 0.16).
pub const MAX_STEP_SECONDS: f64 = 5e-6;

/// The propagator of the last constant operating point a [`Simulator`] used
/// and the stage points it was built from (which serve every speed at that
/// torque when the friction model does not depend on speed), kept between
/// simulators of the same system (empty by default). A cache must be dropped
/// when the system changes (e.g. a new tooth surface).
#[derive(Debug, Clone, Default)]
pub struct PropagatorCache {
    table: Option<CycleTable>,
    stages: Option<StageGrid>,
    series: OnceCell<Option<SeriesModel>>,
    built: BuildCounts,
    clock: Option<BuildClock>,
}

/// How blocks are integrated (`analysis.integrator`): `Taylor`, Taylor-series
/// steps (`simulator_taylor.rs`) for every block of a model with linear
/// coefficient pieces and the RK4 paths for the rest; `Rk4`, the RK4 paths only.
pub use crate::config::choice::Integrator;

/// A clock the caller lends to time the builds with, s (any origin). The
/// model reads no clock of its own, and timing never changes results.
pub type BuildClock = fn() -> f64;

/// How many propagators and stage grids the simulators sharing a
/// [`PropagatorCache`] built (what a run-up costs: one table per new speed),
/// and, with a [`BuildClock`], how long they took.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct BuildCounts {
    pub tables: u64,
    pub stage_grids: u64,
    /// Time building tables and stage grids, s (0 without a clock).
    pub table_seconds: f64,
    pub grid_seconds: f64,
}

impl PropagatorCache {
    /// Drop the propagator and its stage points (the system changed); the
    /// counts stay.
    pub fn forget(&mut self) {
        self.table = None;
        self.stages = None;
        self.series = OnceCell::new();
    }

    /// The builds so far.
    pub fn builds(&self) -> BuildCounts {
        self.built
    }

    /// Time the builds from now on with `clock`.
    pub fn time_builds_with(&mut self, clock: BuildClock) {
        self.clock = Some(clock);
    }
}

/// Advances a [`SimState`] with a fixed system.
#[derive(Debug, Clone)]
pub struct Simulator<'a> {
    pub(super) system: &'a GearSystem,
    /// Event phases τ̄ of one mesh cycle.
    events: Vec<f64>,
    pub(super) steps_per_cycle: usize,
    /// Longest integration step, s (see [`MAX_STEP_SECONDS`]).
    pub(super) max_step_seconds: f64,
    /// The propagator of the last constant operating point and its stage
    /// points (pure functions of (Ω_p, T_p) and of (T_p, grid), so keeping
    /// them never changes results).
    pub(super) table: RefCell<Option<CycleTable>>,
    pub(super) stages: RefCell<Option<StageGrid>>,
    pub(super) built: Cell<BuildCounts>,
    /// The caller's clock the builds are timed with, if any.
    pub(super) clock: Option<BuildClock>,
    /// Whether the outputs carry ε and net Δh (channels Ste, Dh).
    pub(super) reports: bool,
    /// The system's Taylor-series model, made on first use (None inside:
    /// the system is not of its class).
    pub(super) series: OnceCell<Option<SeriesModel>>,
    pub(super) integrator: Integrator,
}

impl<'a> Simulator<'a> {
    /// A simulator taking at least `steps_per_cycle` steps per mesh cycle.
    pub fn new(system: &'a GearSystem, steps_per_cycle: usize) -> Self {
        Simulator {
            system,
            events: cycle_events(&system.mesh),
            steps_per_cycle,
            max_step_seconds: MAX_STEP_SECONDS,
            table: RefCell::new(None),
            stages: RefCell::new(None),
            built: Cell::new(BuildCounts::default()),
            clock: None,
            reports: true,
            series: OnceCell::new(),
            integrator: Integrator::Taylor,
        }
    }

    /// [`Self::new`] with the propagator kept by an earlier simulator of the
    /// *same* system (see [`Self::into_cache`]): a block loop keeps it across
    /// blocks, so a constant operating point builds it once.
    pub fn with_cache(
        system: &'a GearSystem,
        steps_per_cycle: usize,
        cache: PropagatorCache,
    ) -> Self {
        let mut sim = Self::new(system, steps_per_cycle);
        sim.table.replace(cache.table);
        sim.stages.replace(cache.stages);
        sim.series = cache.series;
        sim.built.set(cache.built);
        sim.clock = cache.clock;
        sim
    }

    /// Steps no longer than `seconds` (default [`MAX_STEP_SECONDS`]): the
    /// accuracy a long replay may trade for speed (RK4 errors scale as h⁴).
    pub fn with_max_step(mut self, seconds: f64) -> Self {
        self.max_step_seconds = seconds;
        self
    }

    /// Integrate with `integrator` (default [`Integrator::Taylor`]).
    pub fn with_integrator(mut self, integrator: Integrator) -> Self {
        self.integrator = integrator;
        self
    }

    /// Leave the reported quantities ε and net Δh (channels `Ste`, `Dh`) at 0
    /// in the outputs, for callers that do not use them (ε is a small
    /// load-sharing solve per sample); every other channel keeps its bits.
    pub fn without_reports(mut self) -> Self {
        self.reports = false;
        self
    }

    /// The propagator this simulator holds, for [`Self::with_cache`].
    pub fn into_cache(self) -> PropagatorCache {
        PropagatorCache {
            table: self.table.into_inner(),
            stages: self.stages.into_inner(),
            series: self.series,
            built: self.built.get(),
            clock: self.clock,
        }
    }

    /// The next phase boundary after `phase`: an event or a uniform grid point;
    /// and whether it is an event (where the coefficients may jump).
    fn next_boundary(&self, phase: f64) -> (f64, bool) {
        let k = phase.floor();
        let grid = 1.0 / self.steps_per_cycle as f64;
        let mut tau = phase - k;
        loop {
            let uniform = ((tau / grid + 1e-9).floor() + 1.0) * grid;
            let event = self
                .events
                .iter()
                .copied()
                .find(|&e| e > tau + 1e-12)
                .unwrap_or(1.0);
            let next = uniform.min(event).min(1.0);
            // Far into a run k + τ̄ holds τ̄ only to an ulp of k (1.5e-11
            // cycles at 10⁵): a boundary that rounds onto `phase` itself is
            // the one just reached, so look past it.
            if k + next > phase || next >= 1.0 {
                return (k + next, event <= next);
            }
            tau = next;
        }
    }

    /// Whether `phase` is (within 1e-12 cycles, or 2 ulps of Φ) an event phase.
    fn is_event(&self, phase: f64) -> bool {
        let tau = phase - phase.floor();
        // (τ̄ carries the rounding of Φ: half an ulp of it, far into a run.)
        let tol = 1e-12_f64.max(2.0 * f64::EPSILON * phase.abs());
        tau > 1.0 - tol || self.events.iter().any(|&e| (tau - e).abs() < tol)
    }

    /// The stage point at block time s, its phase nudged into the step's
    /// phase interval [lo, hi] so that discontinuities are seen from inside;
    /// with `report`, the reporting quantities (ε, net Δh) too.
    fn point(&self, law: &PhaseLaw, s: f64, lo: f64, hi: f64, report: bool) -> StagePoint {
        let torque_nm = law.torque(s);
        let eps = 1e-9 * (hi - lo);
        let phase = law.phase(s).clamp(lo + eps, hi - eps);
        let f = if report && self.reports {
            mesh_coefficients
        } else {
            dynamic_coefficients
        };
        StagePoint {
            coeffs: f(self.system, phase, law.omega(s), torque_nm),
            torque_nm,
        }
    }

    /// Advance by `samples` intervals of `dt` seconds under `drive` (linear over
    /// the whole span), calling `sink` with the outputs at the start of each
    /// interval: sample k is at `sim.time + k·dt`.
    ///
    /// With [`Integrator::Taylor`], a block of a model with linear coefficient
    /// pieces (see `series.rs`) takes Taylor-series steps. Otherwise a block at
    /// constant speed and torque of a linear model goes through the
    /// exact one-cycle propagator; a speed ramp at constant torque of such a
    /// model (friction independent of the speed) through RK4 in the mesh phase
    /// on the propagator's stage grid (`simulator_ramp.rs`); anything else
    /// through [`Self::advance_rk4`].
    /// Both integrate the same equations with RK4 on event-aligned grids of
    /// the same density (agreeing to ~4e-7 of each channel's peak at 4875 rpm).
    ///
    /// Rebuild criterion: the propagator is exact for the (Ω_p, T_p) it was
    /// built for and is reused only for blocks at exactly those values; any
    /// other held block rebuilds it (about one mesh cycle of RK4 work on
    /// 11 + 2·slots per per-tooth surface columns, ~1–2 ms), and a block whose
    /// torque ramps, or whose grid would exceed 8192 steps per cycle (below
    /// ~52 rpm for the reference gear), is integrated step by step.
    pub fn advance(
        &self,
        sim: &mut SimState,
        drive: &DriveRamp,
        dt: f64,
        samples: usize,
        mut sink: impl FnMut(&Outputs),
    ) {
        self.advance_phased(sim, drive, dt, samples, |_, y| sink(y));
    }

    /// [`Self::advance`], handing `sink` each sample's mesh phase (cycles) with
    /// its outputs: the phase of the [`PhaseLaw`] the block ran on, as both
    /// paths compute it for the sample, so callers that track orders need not
    /// rebuild it.
    pub fn advance_phased(
        &self,
        sim: &mut SimState,
        drive: &DriveRamp,
        dt: f64,
        samples: usize,
        sink: impl FnMut(f64, &Outputs),
    ) {
        let constant = drive.speed_start_rpm == drive.speed_end_rpm
            && drive.torque_start_nm == drive.torque_end_nm
            && drive.speed_start_rpm > 0.0;
        let omega = rpm_to_rad_per_s(drive.speed_start_rpm);
        // A propagator pays off over a few milliseconds of output: a short
        // piece at a new operating point is cheaper by RK4 than by building one.
        let cached = self
            .table
            .borrow()
            .as_ref()
            .is_some_and(|t| t.omega_p == omega && t.torque_nm == drive.torque_start_nm);
        if samples > 0
            && dt > 0.0
            && self.integrator == Integrator::Taylor
            && self.series_applies(drive)
        {
            self.advance_series(sim, drive, dt, samples, sink);
        } else if constant
            && samples > 0
            && dt > 0.0
            && (cached || samples as f64 * dt >= MIN_TABLE_SECONDS)
            && CycleTable::supports(self.system)
            && self.table_steps(omega).is_some()
        {
            self.advance_table(sim, drive, dt, samples, sink);
        } else if samples > 0 && dt > 0.0 && self.ramp_applies(drive, samples as f64 * dt) {
            self.advance_ramp(sim, drive, dt, samples, sink);
        } else {
            self.advance_rk4(sim, drive, dt, samples, sink);
        }
    }

    /// The phase law of a block of `span` seconds from the state `sim`.
    pub(super) fn block_law(&self, sim: &SimState, drive: &DriveRamp, span: f64) -> PhaseLaw {
        PhaseLaw::new(
            sim.phase,
            self.system.mesh.pair.spec.pinion.teeth,
            drive,
            span,
        )
    }

    /// [`Self::advance`] by RK4 step by step: steps land on every event phase,
    /// on the uniform phase grid and on every output sample time. Coefficients
    /// are evaluated once per stage point (the end point of a step is the start
    /// of the next unless an event lies between), and ε and net Δh only where
    /// outputs are produced. `sink` gets each sample's mesh phase with its outputs.
    pub fn advance_rk4(
        &self,
        sim: &mut SimState,
        drive: &DriveRamp,
        dt: f64,
        samples: usize,
        mut sink: impl FnMut(f64, &Outputs),
    ) {
        let span = dt * samples as f64;
        let law = self.block_law(sim, drive, span);
        let forced = [true];
        let mut cols = [sim.state];
        // The stage point at the end of the last step, if it can start the next.
        let mut carry: Option<StagePoint> = None;
        for k in 0..samples {
            let (s_start, s_end) = (k as f64 * dt, (k + 1) as f64 * dt);
            let (phase_start, phase_end) = (law.phase(s_start), law.phase(s_end));
            // Output at the sample start, on the side of the coming step.
            let p = match carry.take() {
                Some(p) => p,
                None => {
                    let first_hi = self
                        .next_boundary(phase_start)
                        .0
                        .min(phase_end.max(phase_start));
                    self.point(&law, s_start, phase_start, first_hi, true)
                }
            };
            let m = motion(self.system, &p.coeffs, &cols[0], p.torque_nm, true);
            sink(phase_start, &outputs(self.system, &p.coeffs, &cols[0], &m));
            let (mut s, mut lo) = (s_start, phase_start);
            let mut p0 = Some(p);
            while s < s_end {
                let (boundary, event) = self.next_boundary(lo);
                let (mut s_next, mut hi, mut jump) = if boundary < phase_end {
                    (law.time_of(boundary).clamp(s, s_end), boundary, event)
                } else {
                    (s_end, phase_end, self.is_event(phase_end))
                };
                if s_next - s > self.max_step_seconds {
                    s_next = s + self.max_step_seconds;
                    hi = law.phase(s_next);
                    jump = false;
                }
                let h = s_next - s;
                if h > 0.0 {
                    let start = match p0.take() {
                        Some(p) => p,
                        None => self.point(&law, s, lo, hi, false),
                    };
                    let p1 = self.point(&law, s + 0.5 * h, lo, hi, false);
                    let last = s_next >= s_end;
                    let p2 = self.point(&law, s_next, lo, hi, last);
                    rk4_step(self.system, [&start, &p1, &p2], h, &mut cols, &forced);
                    if !jump {
                        if last {
                            carry = Some(p2);
                        } else {
                            p0 = Some(p2);
                        }
                    }
                } else {
                    p0 = None;
                }
                s = s_next;
                lo = hi;
            }
        }
        sim.state = cols[0];
        sim.phase = law.phase(span);
        sim.time += span;
    }
}
