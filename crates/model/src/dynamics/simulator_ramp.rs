//! The speed-ramp path of [`Simulator::advance`]: a block whose pinion speed
//! changes linearly in time at constant torque, for a linear model whose
//! friction does not depend on the speed (docs/model.md §8.5).
//!
//! The coefficients of such a model are functions of the mesh phase alone
//! but for the excitation rates, which scale with Ω_p (see [`StageGrid`]), so
//! the one stage grid of the torque serves every speed of the ramp. With the
//! phase Φ as the independent variable,
//!
//! ```text
//!   dX/dΦ = [ż; z̈](Φ, X) / (dΦ/dt),   (dΦ/dt)² = (dΦ/dt)₀² + 2 (z_p/2π) α (Φ − Φ0)
//! ```
//!
//! and RK4 in Φ on the grid's steps puts every stage on a phase the grid
//! stores (start, middle, end of a step): one state column, no mesh
//! evaluation, no propagator. The first and last piece of a block, which
//! start or end inside a step, take their stage rows from the grid's quartic
//! ([`StageGrid::rows_at`]). Output samples interpolate the node states
//! (cubic Hermite in Φ with the one-sided derivatives at both ends) and take
//! their outputs from the rows at their phase, as on the constant-speed path.
//! Steps where the quartic does not fit the stored rows (not
//! [`StageGrid::smooth`]) evaluate the mesh instead.

use super::coefficients::dynamic_coefficients;
use super::equations::{motion, Outputs, State, DOF};
use super::propagator::N;
use super::simulator::{DriveRamp, PhaseLaw, SimState, Simulator};
use super::simulator_table::GridSample;
use super::stage_grid::{MeshRows, StageGrid, ROWS};
use crate::gear::rpm_to_rad_per_s;

/// RK4 in the mesh phase along one block of a speed ramp.
struct PhaseStepper<'g, 's, 'a> {
    sim: &'s Simulator<'a>,
    grid: &'g StageGrid,
    law: PhaseLaw,
    torque_nm: f64,
    /// The cycle whose forced entries (1, c_k) `weights` holds.
    cycle: i64,
    weights: Vec<f64>,
}

impl PhaseStepper<'_, '_, '_> {
    /// Make k the current cycle (its basis coefficients in `weights`).
    fn enter_cycle(&mut self, k: i64) {
        if k != self.cycle || self.weights.is_empty() {
            self.weights.clear();
            self.weights.push(1.0);
            self.grid.basis.push_coefficients(k, &mut self.weights);
            self.cycle = k;
        }
    }

    /// What dX/dΦ needs at fraction θ of step s of the current cycle, where
    /// the phase is `phase` (cycles).
    fn point(&self, s: usize, theta: f64, phase: f64) -> PhasePoint {
        let rate = self.law.mesh_rate_at(phase);
        let omega = rate / self.law.per_omega();
        let slope = if self.grid.smooth[s] {
            let scale = omega / self.grid.omega_eval;
            let (rows, phi) = self.grid.coefficients_at(s, theta, &self.weights, scale);
            Slope::Rows(rows, phi)
        } else {
            Slope::Mesh {
                inside: self.grid.steps[s].inside_cycle(self.cycle as f64, phase),
                omega,
            }
        };
        PhasePoint {
            slope,
            per_rate: 1.0 / rate,
        }
    }

    /// dX/dΦ (per mesh cycle) of the flat state `x` at point `p`.
    fn derivative(&self, p: &PhasePoint, x: &[f64; N]) -> [f64; N] {
        let acc = match &p.slope {
            Slope::Rows(rows, phi) => self.grid.acceleration(rows, phi, x),
            Slope::Mesh { inside, omega } => {
                let system = self.sim.system;
                let c = dynamic_coefficients(system, *inside, *omega, self.torque_nm);
                motion(system, &c, &State::from_vec(x), self.torque_nm, true).acc
            }
        };
        let mut d = [0.0; N];
        for i in 0..DOF {
            d[i] = x[DOF + i] * p.per_rate;
            d[DOF + i] = acc[i] * p.per_rate;
        }
        d
    }

    /// One RK4 step in Φ inside step s of the current cycle, from `from` to
    /// `to` (fractions θ_from, θ_to of the step) from `x`, whose derivative
    /// at `from` is `d0`: the state at `to` and the point there.
    fn step(
        &self,
        s: usize,
        (from, to): (f64, f64),
        (theta_from, theta_to): (f64, f64),
        x: &[f64; N],
        d0: &[f64; N],
    ) -> ([f64; N], PhasePoint) {
        let h = to - from;
        let middle = self.point(s, 0.5 * (theta_from + theta_to), from + 0.5 * h);
        let end = self.point(s, theta_to, to);
        let along = |d: &[f64; N], a: f64| std::array::from_fn(|i| x[i] + a * d[i]);
        let d2 = self.derivative(&middle, &along(d0, 0.5 * h));
        let d3 = self.derivative(&middle, &along(&d2, 0.5 * h));
        let d4 = self.derivative(&end, &along(&d3, h));
        let x_to =
            std::array::from_fn(|i| x[i] + h / 6.0 * (d0[i] + 2.0 * d2[i] + 2.0 * d3[i] + d4[i]));
        (x_to, end)
    }
}

/// How z̈ is had at one phase: from the grid's rows and forcing there, or,
/// in a step where they are not a polynomial, by evaluating the mesh at the
/// phase nudged into its segment at pinion speed Ω_p (rad/s).
enum Slope {
    Rows(MeshRows, [f64; ROWS]),
    Mesh { inside: f64, omega: f64 },
}

/// A phase's [`Slope`] and 1 / (dΦ/dt) there (s per cycle).
struct PhasePoint {
    slope: Slope,
    per_rate: f64,
}

/// The cubic Hermite at fraction u of a piece of length h (in Φ) between
/// states x0, x1 with derivatives d0, d1 (per cycle).
fn hermite(
    u: f64,
    h: f64,
    (x0, d0): (&[f64; N], &[f64; N]),
    (x1, d1): (&[f64; N], &[f64; N]),
) -> [f64; N] {
    let (u2, u3) = (u * u, u * u * u);
    let h00 = 2.0 * u3 - 3.0 * u2 + 1.0;
    let h10 = (u3 - 2.0 * u2 + u) * h;
    let h01 = -2.0 * u3 + 3.0 * u2;
    let h11 = (u3 - u2) * h;
    std::array::from_fn(|i| h00 * x0[i] + h10 * d0[i] + h01 * x1[i] + h11 * d1[i])
}

impl Simulator<'_> {
    /// Whether [`Self::advance_ramp`] serves a block under `drive` lasting
    /// `span` seconds: the speed ramps (both ends > 0) at constant torque,
    /// the model has stage grids, its friction does not depend on the speed
    /// and the grid of the slowest speed is small enough; and the grid is at
    /// hand or the block long enough to pay for building it.
    pub(super) fn ramp_applies(&self, drive: &DriveRamp, span: f64) -> bool {
        let d = drive;
        if !(d.speed_start_rpm > 0.0
            && d.speed_end_rpm > 0.0
            && d.speed_start_rpm != d.speed_end_rpm
            && d.torque_start_nm == d.torque_end_nm
            && span > 0.0
            && super::propagator::CycleTable::supports(self.system)
            && !self.system.mesh.friction.depends_on_speed())
        {
            return false;
        }
        let slowest = rpm_to_rad_per_s(d.speed_start_rpm.min(d.speed_end_rpm));
        let Some(steps) = self.table_steps(slowest) else {
            return false;
        };
        let cached = self.stages.borrow().as_ref().is_some_and(|g| {
            g.matches(
                d.torque_start_nm,
                StageGrid::evaluation_speed(self.system, slowest),
                steps,
            )
        });
        cached || span >= super::simulator::MIN_TABLE_SECONDS
    }

    /// [`Simulator::advance`] for a block that [`Self::ramp_applies`] to;
    /// `sink` gets each sample's mesh phase with its outputs.
    pub(super) fn advance_ramp(
        &self,
        sim: &mut SimState,
        drive: &DriveRamp,
        dt: f64,
        samples: usize,
        mut sink: impl FnMut(f64, &Outputs),
    ) {
        let span = dt * samples as f64;
        let law = self.block_law(sim, drive, span);
        let torque = drive.torque_start_nm;
        let slowest = rpm_to_rad_per_s(drive.speed_start_rpm.min(drive.speed_end_rpm));
        let steps = self
            .table_steps(slowest)
            .expect("the caller checked the grid size");
        let grid = self.stage_grid(
            torque,
            StageGrid::evaluation_speed(self.system, slowest),
            steps,
        );
        let mut stepper = PhaseStepper {
            sim: self,
            grid: &grid,
            law,
            torque_nm: torque,
            cycle: 0,
            weights: Vec::new(),
        };
        let fraction = |phase: f64, k: f64, s: usize| grid.steps[s].fraction(k, phase);
        let end = law.phase(span);
        let mut phase = sim.phase;
        let mut x = sim.state.to_vec();
        let mut k = phase.floor();
        let mut s = grid
            .steps
            .partition_point(|st| st.start <= phase - k)
            .saturating_sub(1);
        stepper.enter_cycle(k as i64);
        let mut theta = fraction(phase, k, s);
        let mut d = stepper.derivative(&stepper.point(s, theta, phase), &x);
        let (mut j, mut next) = (0, law.phase(0.0));
        loop {
            let node = k + grid.steps[s].end;
            let last = node >= end;
            let (to, theta_to) = if last {
                (end, fraction(end, k, s))
            } else {
                (node, 1.0)
            };
            let (x_to, at_to) = stepper.step(s, (phase, to), (theta, theta_to), &x, &d);
            let d_to = stepper.derivative(&at_to, &x_to);
            let h = to - phase;
            while j < samples && (next < to || (last && next <= to)) {
                let u = if h > 0.0 {
                    ((next - phase) / h).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                let xs = hermite(u, h, (&x, &d), (&x_to, &d_to));
                let omega = law.omega(j as f64 * dt);
                let sample = GridSample {
                    step: s,
                    theta: fraction(next, k, s),
                    phase: next,
                    cycle: k,
                    omega_p: omega,
                    torque_nm: torque,
                    rate_scale: omega / grid.omega_eval,
                };
                sink(next, &sample.outputs(self, &grid, &xs, &stepper.weights));
                j += 1;
                next = law.phase(j as f64 * dt);
            }
            (x, phase) = (x_to, to);
            if last {
                break;
            }
            s += 1;
            if s == grid.steps.len() {
                (s, k) = (0, k + 1.0);
                stepper.enter_cycle(k as i64);
            }
            theta = 0.0;
            let st = grid.steps[s];
            // Inside a segment the rows at a node are the same from both
            // sides (the grid stores one point), so the end derivative
            // carries over; at an event they jump.
            d = if s == 0 || st.seg_start == st.start {
                stepper.derivative(&stepper.point(s, 0.0, phase), &x)
            } else {
                d_to
            };
        }
        sim.state = State::from_vec(&x);
        sim.phase = end;
        sim.time += span;
        self.stages.replace(Some(grid));
    }
}
