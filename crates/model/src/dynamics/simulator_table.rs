//! The constant-speed path of [`Simulator::advance`]: the exact one-cycle
//! propagator of [`CycleTable`] (docs/model.md §6–§8).
//!
//! Within a block the state is known exactly (up to the RK4 discretisation of
//! the table's grid) at every grid node of every cycle: the node state is
//! `maps[s] · z_k`. An output sample at an arbitrary phase interpolates the
//! states of the two nodes around it (cubic Hermite with their one-sided
//! accelerations), and its outputs come from the rows of the table's stage
//! grid at its phase ([`StageGrid::rows_at`]): no mesh evaluation per sample
//! but ε and net Δh when reports are asked for. The block start, at an
//! arbitrary phase, is tied to the table by one short RK4 step to the next
//! node and, mid-cycle, a 10×10 solve for the "virtual" start state of its
//! cycle.

use std::sync::Arc;

use nalgebra::{SMatrix, SVector};

use super::coefficients::{dynamic_coefficients, mesh_coefficients};
use super::equations::{motion, outputs, Channel, Outputs, State, DOF};
use super::propagator::{CycleTable, ToothBasis, N};
use super::rk4::{rk4_step, StagePoint};
use super::simulator::{BuildCounts, DriveRamp, SimState, Simulator};
use super::stage_grid::StageGrid;
use super::stage_outputs::outputs_from_rows;
use crate::gear::rpm_to_rad_per_s;

/// Walks the nodes of a block at constant speed and torque.
struct Walker<'s, 'a> {
    sim: &'s Simulator<'a>,
    table: &'s CycleTable,
    /// The stage points the table was built from.
    grid: &'s StageGrid,
    omega_p: f64,
    torque_nm: f64,
    /// Ω_p / Ω_eval: the factor on the grid's φ_ė forcing.
    rate_scale: f64,
    /// The block-start state, its phase, cycle and step, and the forced
    /// entries (1, c_k) of its cycle's augmented vector.
    anchor: (State, f64, i64, usize),
    anchor_weights: Vec<f64>,
    /// The first node (cycle, node) whose state the table gives.
    valid_from: (i64, usize),
    /// The cycle whose augmented vector `z` holds.
    cycle: i64,
    z: Vec<f64>,
}

impl<'s, 'a> Walker<'s, 'a> {
    fn new(
        sim: &'s Simulator<'a>,
        table: &'s CycleTable,
        grid: &'s StageGrid,
        x0: State,
        phase0: f64,
    ) -> Self {
        let k0 = phase0.floor();
        let s0 = table.locate(phase0 - k0);
        let k0i = k0 as i64;
        let mut w = Walker {
            sim,
            table,
            grid,
            omega_p: table.omega_p,
            torque_nm: table.torque_nm,
            rate_scale: table.omega_p / grid.omega_eval,
            anchor: (x0, phase0, k0i, s0),
            anchor_weights: table.augmented(&[0.0; N], k0i)[N..].to_vec(),
            valid_from: (k0i, s0),
            cycle: k0i,
            z: Vec::new(),
        };
        let node_phase = k0 + table.node_phase(s0);
        let (node, x_node) = if node_phase == phase0 {
            (s0, x0)
        } else {
            let to = k0 + table.node_phase(s0 + 1);
            (s0 + 1, w.partial(&x0, phase0, to, k0, s0))
        };
        let last = table.nodes() - 1;
        if node == last {
            w.cycle = k0i + 1;
            w.valid_from = (k0i + 1, 0);
            w.z = table.augmented(&x_node.to_vec(), k0i + 1);
        } else if node == 0 {
            w.valid_from = (k0i, 0);
            w.z = table.augmented(&x_node.to_vec(), k0i);
        } else {
            // x_node = P_s x_v + (forced part): solve for the virtual start x_v.
            let forced = table.state_at(node, &table.augmented(&[0.0; N], k0i));
            let t = table.transition(node);
            let p = SMatrix::<f64, N, N>::from_fn(|r, c| t[r][c]);
            let v = x_node.to_vec();
            let rhs = SVector::<f64, N>::from_fn(|r, _| v[r] - forced[r]);
            let xv = p
                .lu()
                .solve(&rhs)
                .expect("a transition matrix is invertible");
            let mut x = [0.0; N];
            x.copy_from_slice(xv.as_slice());
            w.valid_from = (k0i, node);
            w.z = table.augmented(&x, k0i);
        }
        w
    }

    /// One RK4 step of `x` from phase `from` to `to`, both within step `step`
    /// of cycle `base`.
    fn partial(&self, x: &State, from: f64, to: f64, base: f64, step: usize) -> State {
        let st = &self.table.steps[step];
        let inside = |phase: f64| st.inside_cycle(base, phase);
        let dyn_point = |phase: f64| StagePoint {
            coeffs: dynamic_coefficients(
                self.sim.system,
                inside(phase),
                self.omega_p,
                self.torque_nm,
            ),
            torque_nm: self.torque_nm,
        };
        let h = (to - from) / self.table.mesh_frequency;
        if h <= 0.0 {
            return *x;
        }
        let (p0, p1, p2) = (dyn_point(from), dyn_point(0.5 * (from + to)), dyn_point(to));
        let mut cols = [*x];
        rk4_step(self.sim.system, [&p0, &p1, &p2], h, &mut cols, &[true]);
        cols[0]
    }

    /// Cycle k and step s of `phase`.
    #[inline]
    fn locate(&self, phase: f64) -> (f64, usize) {
        // ⌊Φ⌋ without a libm call (equal to f64::floor for |Φ| < 2⁶³).
        let t = phase as i64 as f64;
        let k = if t > phase { t - 1.0 } else { t };
        (k, self.table.locate(phase - k))
    }

    /// The state at `phase` (≥ the block start) in step s of cycle k, and
    /// the forced entries (1, c_k) of its cycle's augmented vector.
    fn state_at(&mut self, phase: f64, k: f64, s: usize) -> ([f64; N], &[f64]) {
        let ki = k as i64;
        if (ki, s) < self.valid_from {
            let (x0, phase0, k0, s0) = self.anchor;
            let x = self.partial(&x0, phase0, phase, k0 as f64, s0).to_vec();
            return (x, &self.anchor_weights);
        }
        let last = self.table.nodes() - 1;
        while self.cycle < ki {
            let end = self.table.state_at(last, &self.z);
            self.cycle += 1;
            self.z = self.table.augmented(&end, self.cycle);
        }
        // Cubic Hermite between the two nodes of the step, with the
        // one-sided accelerations at each (exact node states; z̈ from the
        // step's own start and end stage points).
        let t = self.table;
        let st = &t.steps[s];
        let theta = st.fraction(k, phase);
        let h = (st.end - st.start) / t.mesh_frequency;
        let (x0, x1) = (t.state_at(s, &self.z), t.state_at(s + 1, &self.z));
        let weights = &self.z[N..];
        let a0 = self.grid.rows_at(s, 0.0, &x0, weights, self.rate_scale);
        let a1 = self.grid.rows_at(s, 1.0, &x1, weights, self.rate_scale);
        let (t2, t3) = (theta * theta, theta * theta * theta);
        let h00 = 2.0 * t3 - 3.0 * t2 + 1.0;
        let h10 = (t3 - 2.0 * t2 + theta) * h;
        let h01 = -2.0 * t3 + 3.0 * t2;
        let h11 = (t3 - t2) * h;
        let mut out = [0.0; N];
        for i in 0..DOF {
            out[i] = h00 * x0[i] + h10 * x0[DOF + i] + h01 * x1[i] + h11 * x1[DOF + i];
            out[DOF + i] = h00 * x0[DOF + i] + h10 * a0[i] + h01 * x1[DOF + i] + h11 * a1[i];
        }
        (out, weights)
    }

    /// The outputs at `phase` in step s of cycle k (with ε and net Δh
    /// unless the simulator goes without reports).
    fn outputs_at(&mut self, phase: f64, k: f64, s: usize) -> Outputs {
        let (sim, grid, rate_scale) = (self.sim, self.grid, self.rate_scale);
        let st = self.table.steps[s];
        let theta = st.fraction(k, phase);
        let sample = GridSample {
            step: s,
            theta,
            phase,
            cycle: k,
            omega_p: self.omega_p,
            torque_nm: self.torque_nm,
            rate_scale,
        };
        let (x, weights) = self.state_at(phase, k, s);
        sample.outputs(sim, grid, &x, weights)
    }
}

/// Where an output sample lies on a [`StageGrid`]: step `step` of cycle
/// `cycle` at fraction `theta`, mesh phase `phase` (cycles), at pinion speed
/// Ω_p (rad/s) and torque T_p (N·m), with `rate_scale` = Ω_p / Ω_eval.
pub(super) struct GridSample {
    pub(super) step: usize,
    pub(super) theta: f64,
    pub(super) phase: f64,
    pub(super) cycle: f64,
    pub(super) omega_p: f64,
    pub(super) torque_nm: f64,
    pub(super) rate_scale: f64,
}

impl GridSample {
    /// The outputs of state `x` here (with ε and net Δh unless `sim` goes
    /// without reports): from the grid's rows where the step is smooth, else
    /// from the mesh evaluated at the sample; `weights` are the cycle's
    /// forced entries (1, c_k).
    pub(super) fn outputs(
        &self,
        sim: &Simulator<'_>,
        grid: &StageGrid,
        x: &[f64; N],
        weights: &[f64],
    ) -> Outputs {
        let (s, k, phase) = (self.step, self.cycle, self.phase);
        let inside = grid.steps[s].inside_cycle(k, phase);
        let mut out = if grid.smooth[s] {
            let rows = grid.rows_at(s, self.theta, x, weights, self.rate_scale);
            outputs_from_rows(sim.system, &rows, x)
        } else {
            // (The rows are not a polynomial here: evaluate the mesh.)
            let c = dynamic_coefficients(sim.system, inside, self.omega_p, self.torque_nm);
            let state = State::from_vec(x);
            let m = motion(sim.system, &c, &state, self.torque_nm, true);
            outputs(sim.system, &c, &state, &m)
        };
        if sim.reports {
            let c = mesh_coefficients(sim.system, inside, self.omega_p, self.torque_nm);
            out[Channel::Dh as usize] = c.net_dh;
            out[Channel::Ste as usize] = c.ste;
        }
        out
    }
}

/// Most steps per cycle a table may have (memory ≈ 80 B × steps ×
/// columns; 8192 steps hold 11 columns in 7 MB); beyond, RK4 step by step.
pub(super) const MAX_TABLE_STEPS: usize = 8192;

impl Simulator<'_> {
    /// Steps per cycle of the table at pinion speed Ω_p (rad/s): the grid of the
    /// RK4 path, `steps_per_cycle`, refined by whole multiples so that no step
    /// is longer than the simulator's longest step
    /// ([`super::simulator::MAX_STEP_SECONDS`] by default) at low speed; `None`
    /// beyond [`MAX_TABLE_STEPS`].
    pub(super) fn table_steps(&self, omega_p: f64) -> Option<usize> {
        let f_m = self.system.mesh.pair.mesh_rate(omega_p);
        let cap = (1.0 / (f_m * self.max_step_seconds)).ceil();
        if !cap.is_finite() || cap > MAX_TABLE_STEPS as f64 {
            return None;
        }
        // A multiple of the grid's steps per cycle, so that the stage points
        // of one grid serve a range of low speeds.
        let per = self.steps_per_cycle.max(1);
        let steps = per * (cap as usize).div_ceil(per).max(1);
        (steps <= MAX_TABLE_STEPS).then_some(steps)
    }

    /// `build()` and the seconds it took on the caller's clock (0 without one).
    fn timed<T>(&self, build: impl FnOnce() -> T) -> (T, f64) {
        match self.clock {
            Some(clock) => {
                let start = clock();
                let built = build();
                (built, clock() - start)
            }
            None => (build(), 0.0),
        }
    }

    fn count(&self, f: impl FnOnce(&mut BuildCounts)) {
        let mut b = self.built.get();
        f(&mut b);
        self.built.set(b);
    }

    /// The stage grid for torque T_p (N·m), evaluation speed Ω_eval (rad/s)
    /// and `steps` steps per cycle: the cached one if it matches, else a new
    /// one (counted). Taken out of the cache: the caller puts it back.
    pub(super) fn stage_grid(&self, torque_nm: f64, omega_eval: f64, steps: usize) -> StageGrid {
        match self.stages.take() {
            Some(g) if g.matches(torque_nm, omega_eval, steps) => g,
            _ => {
                let (grid, seconds) = self.timed(|| {
                    let basis = Arc::new(ToothBasis::new(self.system));
                    StageGrid::build(basis, torque_nm, omega_eval, steps)
                });
                self.count(|b| {
                    b.stage_grids += 1;
                    b.grid_seconds += seconds;
                });
                grid
            }
        }
    }

    /// [`Simulator::advance`] for a block at constant speed and torque through
    /// the exact one-cycle propagator (the caller checked that it applies);
    /// `sink` gets each sample's mesh phase with its outputs.
    pub(super) fn advance_table(
        &self,
        sim: &mut SimState,
        drive: &DriveRamp,
        dt: f64,
        samples: usize,
        mut sink: impl FnMut(f64, &Outputs),
    ) {
        let span = dt * samples as f64;
        let law = self.block_law(sim, drive, span);
        let omega = rpm_to_rad_per_s(drive.speed_start_rpm);
        let torque = drive.torque_start_nm;
        // Taken out of the cache for the block (so a sink that re-enters the
        // simulator finds it empty instead of borrowed) and put back after.
        let steps = self
            .table_steps(omega)
            .expect("the caller checked the grid size");
        let omega_eval = StageGrid::evaluation_speed(self.system, omega);
        let grid = self.stage_grid(torque, omega_eval, steps);
        let table = match self.table.take() {
            Some(t) if t.omega_p == omega && t.torque_nm == torque => t,
            recycled => {
                let (table, seconds) =
                    self.timed(|| CycleTable::from_grid_reusing(&grid, omega, recycled));
                self.count(|b| {
                    b.tables += 1;
                    b.table_seconds += seconds;
                });
                table
            }
        };
        let mut walker = Walker::new(self, &table, &grid, sim.state, sim.phase);
        for j in 0..samples {
            let phase = law.phase(j as f64 * dt);
            let (k, s) = walker.locate(phase);
            sink(phase, &walker.outputs_at(phase, k, s));
        }
        let end = law.phase(span);
        let (k, s) = walker.locate(end);
        sim.state = State::from_vec(&walker.state_at(end, k, s).0);
        sim.phase = end;
        sim.time += span;
        self.stages.replace(Some(grid));
        self.table.replace(Some(table));
    }
}
