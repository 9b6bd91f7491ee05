//! The constant-speed path of [`Simulator::advance`]: the exact one-cycle
//! propagator of [`CycleTable`] (docs/model.md §6–§8).
//!
//! Within a block the state is known exactly (up to the RK4 discretisation of
//! the table's grid) at every grid node of every cycle: the node state is
//! `maps[s] · z_k`. An output sample at an arbitrary phase takes one short RK4
//! step from the node before it, with coefficients evaluated at that step's
//! start, middle and end (the end point, with ε and net Δh, also gives the
//! outputs). The block start, at an arbitrary phase, is tied to the table by
//! one short step to the next node and, mid-cycle, a 10×10 solve for the
//! "virtual" start state of its cycle.

use std::sync::Arc;

use nalgebra::{SMatrix, SVector};

use super::coefficients::{dynamic_coefficients, mesh_coefficients};
use super::equations::{motion, outputs, Outputs, State, DOF};
use super::propagator::{CycleTable, ToothBasis, N};
use super::rk4::{rk4_step, StagePoint};
use super::simulator::{BuildCounts, DriveRamp, SimState, Simulator};
use super::stage_grid::StageGrid;
use crate::gear::rpm_to_rad_per_s;

/// Walks the nodes of a block at constant speed and torque.
struct Walker<'s, 'a> {
    sim: &'s Simulator<'a>,
    table: &'s CycleTable,
    omega_p: f64,
    torque_nm: f64,
    /// The block-start state, its phase, cycle and step.
    anchor: (State, f64, i64, usize),
    /// The first node (cycle, node) whose state the table gives.
    valid_from: (i64, usize),
    /// The cycle whose augmented vector `z` holds.
    cycle: i64,
    z: Vec<f64>,
}

impl<'s, 'a> Walker<'s, 'a> {
    fn new(sim: &'s Simulator<'a>, table: &'s CycleTable, x0: State, phase0: f64) -> Self {
        let k0 = phase0.floor();
        let s0 = table.locate(phase0 - k0);
        let k0i = k0 as i64;
        let mut w = Walker {
            sim,
            table,
            omega_p: table.omega_p,
            torque_nm: table.torque_nm,
            anchor: (x0, phase0, k0i, s0),
            valid_from: (k0i, s0),
            cycle: k0i,
            z: Vec::new(),
        };
        let node_phase = k0 + table.node_phase(s0);
        let (node, x_node) = if node_phase == phase0 {
            (s0, x0)
        } else {
            let to = k0 + table.node_phase(s0 + 1);
            (s0 + 1, w.partial(&x0, phase0, to, k0, s0, None))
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
    /// of cycle `base`; the end stage point is `end` or evaluated here.
    fn partial(
        &self,
        x: &State,
        from: f64,
        to: f64,
        base: f64,
        step: usize,
        end: Option<&StagePoint>,
    ) -> State {
        let st = &self.table.steps[step];
        let (lo, hi) = (base + st.seg_start, base + st.seg_end);
        let eps = 1e-9 * (hi - lo);
        let inside = |phase: f64| phase.clamp(lo + eps, hi - eps);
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
        let p0 = dyn_point(from);
        let p1 = dyn_point(0.5 * (from + to));
        let own;
        let p2 = match end {
            Some(p) => p,
            None => {
                own = dyn_point(to);
                &own
            }
        };
        let mut cols = [*x];
        rk4_step(self.sim.system, [&p0, &p1, p2], h, &mut cols, &[true]);
        cols[0]
    }

    /// The stage point at `phase` in step s of cycle k, with ε and net Δh
    /// unless the simulator goes without reports.
    #[inline]
    fn output_point(&self, phase: f64, k: f64, s: usize) -> StagePoint {
        let st = &self.table.steps[s];
        let (lo, hi) = (k + st.seg_start, k + st.seg_end);
        let eps = 1e-9 * (hi - lo);
        let f = if self.sim.reports {
            mesh_coefficients
        } else {
            dynamic_coefficients
        };
        StagePoint {
            coeffs: f(
                self.sim.system,
                phase.clamp(lo + eps, hi - eps),
                self.omega_p,
                self.torque_nm,
            ),
            torque_nm: self.torque_nm,
        }
    }

    /// Cycle k and step s of `phase`.
    #[inline]
    fn locate(&self, phase: f64) -> (f64, usize) {
        // ⌊Φ⌋ without a libm call (equal to f64::floor for |Φ| < 2⁶³).
        let t = phase as i64 as f64;
        let k = if t > phase { t - 1.0 } else { t };
        (k, self.table.locate(phase - k))
    }

    /// The state at `phase` (≥ the block start) in step s of cycle k; `end` is
    /// the stage point there if the caller has it.
    fn state_at(&mut self, phase: f64, k: f64, s: usize, end: Option<&StagePoint>) -> State {
        let ki = k as i64;
        if (ki, s) < self.valid_from {
            let (x0, phase0, k0, s0) = self.anchor;
            return self.partial(&x0, phase0, phase, k0 as f64, s0, end);
        }
        let last = self.table.nodes() - 1;
        while self.cycle < ki {
            let end = self.table.state_at(last, &self.z);
            self.cycle += 1;
            self.z = self.table.augmented(&end, self.cycle);
        }
        // Cubic Hermite between the two nodes of the step, with the
        // one-sided derivatives at each (exact node states and rates).
        let t = self.table;
        let st = &t.steps[s];
        let theta = ((phase - k - st.start) / (st.end - st.start)).clamp(0.0, 1.0);
        let h = (st.end - st.start) / t.mesh_frequency;
        let b = t.hermite_at(s, &self.z);
        let (x0, x1) = (&b[..N], &b[N..2 * N]);
        let (a0, a1) = (&b[2 * N..2 * N + DOF], &b[2 * N + DOF..]);
        let (t2, t3) = (theta * theta, theta * theta * theta);
        let h00 = 2.0 * t3 - 3.0 * t2 + 1.0;
        let h10 = (t3 - 2.0 * t2 + theta) * h;
        let h01 = -2.0 * t3 + 3.0 * t2;
        let h11 = (t3 - t2) * h;
        let mut out = State::default();
        for i in 0..DOF {
            out.pos[i] = h00 * x0[i] + h10 * x0[DOF + i] + h01 * x1[i] + h11 * x1[DOF + i];
            out.vel[i] = h00 * x0[DOF + i] + h10 * a0[i] + h01 * x1[DOF + i] + h11 * a1[i];
        }
        out
    }
}

/// Most steps per cycle a dense table may have (memory ≈ 320 B × steps ×
/// columns; 8192 steps hold 11 columns in 29 MB); beyond, RK4 step by step.
pub(super) const MAX_TABLE_STEPS: usize = 8192;

impl Simulator<'_> {
    /// Steps per cycle of the table at pinion speed Ω_p (rad/s): the grid of the
    /// RK4 path, `steps_per_cycle`, refined by whole multiples so that no step
    /// is longer than the simulator's longest step
    /// ([`super::simulator::MAX_STEP_SECONDS`] by default) at low speed; `None` beyond
    /// [`MAX_TABLE_STEPS`].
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
        let cached = self.table.take();
        let table = match cached {
            Some(t) if t.omega_p == omega && t.torque_nm == torque => t,
            recycled => {
                let steps = self
                    .table_steps(omega)
                    .expect("the caller checked the grid size");
                let omega_eval = StageGrid::evaluation_speed(self.system, omega);
                let cached = self.stages.take();
                let grid = match cached {
                    Some(g) if g.matches(torque, omega_eval, steps) => g,
                    _ => {
                        let (grid, seconds) = self.timed(|| {
                            let basis = Arc::new(ToothBasis::new(self.system));
                            StageGrid::build(basis, torque, omega_eval, steps)
                        });
                        self.count(|b| {
                            b.stage_grids += 1;
                            b.grid_seconds += seconds;
                        });
                        grid
                    }
                };
                let (table, seconds) =
                    self.timed(|| CycleTable::from_grid_reusing(&grid, omega, true, recycled));
                self.count(|b| {
                    b.tables += 1;
                    b.table_seconds += seconds;
                });
                self.stages.replace(Some(grid));
                table
            }
        };
        let mut walker = Walker::new(self, &table, sim.state, sim.phase);
        for j in 0..samples {
            let phase = law.phase(j as f64 * dt);
            let (k, s) = walker.locate(phase);
            let p = walker.output_point(phase, k, s);
            let x = walker.state_at(phase, k, s, Some(&p));
            let m = motion(self.system, &p.coeffs, &x, p.torque_nm, true);
            sink(phase, &outputs(self.system, &p.coeffs, &x, &m));
        }
        let end = law.phase(span);
        let (k, s) = walker.locate(end);
        sim.state = walker.state_at(end, k, s, None);
        sim.phase = end;
        sim.time += span;
        self.table.replace(Some(table));
    }
}
