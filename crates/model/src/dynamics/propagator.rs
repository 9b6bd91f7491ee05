//! Exact one-cycle propagators of the linear models at constant speed and
//! torque (docs/model.md §2, §6–§8).
//!
//! Without contact loss the model is linear, ẋ = A(Φ) x + b(t), and at a fixed
//! operating point A(Φ) (k_i, c_i, μ_i, X_i) repeats every mesh cycle. The
//! forcing b splits into a mesh-periodic part (torque, tip relief, surfaces
//! that are the same on every tooth) and, for per-tooth sine undulations
//! h_j = H_j sin(κζ + φ_j) = H_j cos φ_j · sin κζ + H_j sin φ_j · cos κζ, a part
//! linear in the per-tooth coefficients (H_j cos φ_j, H_j sin φ_j) of the teeth
//! that the pair slots hold during the cycle (slot i holds engagement
//! k − (n − i) through the whole of cycle k, docs/model.md §2).
//!
//! [`CycleTable`] integrates, once, with classical RK4 on the event-aligned grid
//! of [`super::grid::period_steps`], the augmented columns
//! [10 unit states | mesh-periodic forcing | one column per basis coefficient]
//! over one mesh cycle, and stores them at every grid node: the state at node
//! s of cycle k is then `maps[s] · z_k` with z_k = [x_k; 1; c_k], x_k the state
//! at the cycle start and c_k the basis coefficients of the cycle. This is the
//! same discretisation as stepping RK4 cycle after cycle, at the cost of one
//! small matrix–vector product per node visited.

use std::sync::Arc;

use super::coefficients::MeshCoefficients;
use super::equations::DOF;
use super::grid::Step;
use super::stage_grid::{step_columns, StageGrid};
use super::system::GearSystem;
pub use super::tooth_basis::{BasisTerm, TablePoint, ToothBasis};

/// Number of state entries (positions and rates).
pub const N: usize = 2 * DOF;

/// One-cycle propagator of a linear gear model at a fixed operating point.
#[derive(Debug, Clone)]
pub struct CycleTable {
    /// Pinion speed Ω_p, rad/s, and torque T_p, N·m, it was built for.
    pub omega_p: f64,
    pub torque_nm: f64,
    /// Mesh frequency f_m = dΦ/dt, Hz.
    pub mesh_frequency: f64,
    /// The steps of one cycle, phases in [0, 1].
    pub steps: Vec<Step>,
    /// The mesh-periodic system and the basis of its per-tooth forcing.
    basis: Arc<ToothBasis>,
    /// Columns of the augmented vector z = [x; 1; c].
    pub cols: usize,
    /// Node maps, node-major: entry (s, j) at `s·cols + j` is column j of
    /// the map to node s (s = 0..=steps.len(); node s is the start of step s).
    maps: Vec<[f64; N]>,
    /// locate() buckets: `buckets[b]` is the step holding τ̄ = b / buckets.len().
    buckets: Vec<u32>,
}

impl CycleTable {
    /// Whether the exact propagator applies: a linear model (no contact loss)
    /// whose per-tooth forcing, if any, is a sine undulation under the Δh
    /// excitation.
    pub fn supports(system: &GearSystem) -> bool {
        ToothBasis::supports(system)
    }

    /// Build the table of `system` at pinion speed Ω_p (rad/s) and torque T_p
    /// (N·m) on the grid of `steps_per_cycle` steps per cycle besides events.
    /// `None` when [`Self::supports`] is false.
    pub fn build(
        system: &GearSystem,
        omega_p: f64,
        torque_nm: f64,
        steps_per_cycle: usize,
    ) -> Option<Self> {
        if !Self::supports(system) {
            return None;
        }
        let basis = Arc::new(ToothBasis::new(system));
        let omega_eval = StageGrid::evaluation_speed(system, omega_p);
        let grid = StageGrid::build(basis, torque_nm, omega_eval, steps_per_cycle);
        Some(Self::from_grid(&grid, omega_p))
    }

    /// Build the table at pinion speed Ω_p (rad/s) from the stage points of
    /// `grid` (its torque; evaluated at Ω_p, or speed-free).
    pub fn from_grid(grid: &StageGrid, omega_p: f64) -> Self {
        Self::from_grid_reusing(grid, omega_p, None)
    }

    /// [`Self::from_grid`] writing into the storage of a table no longer
    /// needed (a fresh ~1 MB allocation per build costs as much again in
    /// page faults).
    pub fn from_grid_reusing(grid: &StageGrid, omega_p: f64, recycled: Option<CycleTable>) -> Self {
        let mesh_frequency = grid.basis.base.mesh.pair.mesh_rate(omega_p);
        let steps = grid.steps.clone();
        let cols = N + grid.forced;
        let count = steps.len();
        let (mut maps, mut buckets) = match recycled {
            Some(t) => (t.maps, t.buckets),
            None => Default::default(),
        };
        maps.clear();
        buckets.clear();
        maps.reserve_exact((count + 1) * cols);
        // (Node 0's states are the identity [I | 0].)
        step_columns(grid, omega_p, mesh_frequency, &mut maps);
        // buckets[i]: the last step starting at or before τ̄ = i / b.
        let b = 4 * count;
        let mut idx = 0;
        buckets.extend((0..b).map(|i| {
            let tau = i as f64 / b as f64;
            while idx < count && steps[idx].start <= tau {
                idx += 1;
            }
            idx.saturating_sub(1) as u32
        }));
        CycleTable {
            omega_p,
            torque_nm: grid.torque_nm,
            mesh_frequency,
            steps,
            basis: Arc::clone(&grid.basis),
            cols,
            maps,
            buckets,
        }
    }

    /// The system without the per-tooth sine surfaces (the mesh-periodic part).
    pub fn base(&self) -> &GearSystem {
        &self.basis.base
    }

    /// The basis coefficients of the per-tooth forcing.
    pub fn terms(&self) -> &[BasisTerm] {
        &self.basis.terms
    }

    /// The forcing data at phase Φ (cycles; already nudged into its segment).
    pub fn point(&self, phase: f64) -> TablePoint {
        self.basis.point(phase, self.omega_p, self.torque_nm)
    }

    /// The coefficients of the real system at point `p` in the cycle whose
    /// augmented vector is `z` (with the reported net Δh; ε left at 0).
    pub fn cycle_coefficients(&self, p: &TablePoint, z: &[f64]) -> MeshCoefficients {
        let mut c = p.coeffs;
        c.net_dh = p.inst.net_dh();
        for (t, b) in p.basis.iter().enumerate() {
            let a = z[N + 1 + t];
            for (dst, src) in c.pairs.iter_mut().zip(&b.pairs) {
                dst.e += a * src.e;
                dst.e_rate += a * src.e_rate;
            }
            c.net_dh += a * p.basis_net_dh[t];
        }
        c
    }

    /// Column j of the map to node s.
    #[inline]
    pub fn column(&self, node: usize, j: usize) -> &[f64; N] {
        &self.maps[node * self.cols + j]
    }

    /// Number of nodes (steps + 1).
    pub fn nodes(&self) -> usize {
        self.steps.len() + 1
    }

    /// Phase τ̄ of node s within the cycle.
    pub fn node_phase(&self, node: usize) -> f64 {
        if node < self.steps.len() {
            self.steps[node].start
        } else {
            1.0
        }
    }

    /// The augmented vector z = [x; 1; c] of cycle `cycle` from its start state.
    pub fn augmented(&self, x: &[f64; N], cycle: i64) -> Vec<f64> {
        let mut z = Vec::with_capacity(self.cols);
        z.extend_from_slice(x);
        z.push(1.0);
        self.push_coefficients(cycle, &mut z);
        z
    }

    /// Append the basis coefficients c_k of cycle k to `out`.
    pub fn push_coefficients(&self, cycle: i64, out: &mut Vec<f64>) {
        self.basis.push_coefficients(cycle, out);
    }

    /// The state at node s of the cycle whose augmented vector is `z`.
    #[inline]
    pub fn state_at(&self, node: usize, z: &[f64]) -> [f64; N] {
        let columns = &self.maps[node * self.cols..(node + 1) * self.cols];
        let mut x = [0.0; N];
        for (column, &zj) in columns.iter().zip(z) {
            for (xi, ci) in x.iter_mut().zip(column) {
                *xi += ci * zj;
            }
        }
        x
    }

    /// The homogeneous 10×10 part of the map to node s (row-major).
    pub fn transition(&self, node: usize) -> [[f64; N]; N] {
        let mut m = [[0.0; N]; N];
        for j in 0..N {
            for (row, &v) in m.iter_mut().zip(self.column(node, j)) {
                row[j] = v;
            }
        }
        m
    }

    /// The step index holding cycle phase τ̄ ∈ [0, 1): the last step starting at or before it.
    #[inline]
    pub fn locate(&self, tau: f64) -> usize {
        let b = self.buckets.len();
        let mut s = if tau >= 0.0 {
            self.buckets[((tau * b as f64) as usize).min(b - 1)] as usize
        } else {
            0
        };
        while s + 1 < self.steps.len() && self.steps[s + 1].start <= tau {
            s += 1;
        }
        s
    }
}
