//! The equations of motion anywhere inside a step of a [`StageGrid`], from
//! its stored stage points alone (docs/model.md §6): what the constant-speed
//! path of the simulator evaluates at every output sample and at the nodes
//! its dense output interpolates between, instead of evaluating the mesh
//! (stiffness, friction, surfaces) again at each of them.
//!
//! Within a step the coefficients are smooth (steps end on every event), and
//! each row α, β, φ is taken as the quartic through five stage points of the
//! step: its start, middle and end (RK4's) and its quarter points (stored for
//! this). That is exact wherever the coefficients are polynomials of degree
//! ≤ 4 in phase within the step (the simplified stiffness and the moment arms
//! are linear in τ̄, friction is constant per segment) and otherwise off by
//! O(Δτ̄⁵) of the coefficient's fifth derivative (Δτ̄ ≤ 1/`steps_per_cycle`),
//! an order above the RK4 error of the states.

use super::equations::{Channel, Outputs, CHANNELS, DOF, XI, X_G, X_P, Y_G, Y_P};
use super::propagator::N;
use super::stage_grid::{MeshRows, StageGrid, MESH_FORCE, ROWS, THETA_G, THETA_P};
use super::system::GearSystem;

/// The mesh deflection δ = ξ + x_p − x_g (m) and its rate (m/s) of a flat state.
#[inline(always)]
fn deflection(x: &[f64; N]) -> (f64, f64) {
    (
        x[XI] + x[X_P] - x[X_G],
        x[DOF + XI] + x[DOF + X_P] - x[DOF + X_G],
    )
}

/// The Lagrange weights at θ of the nodes 0, ¼, ½, ¾, 1 (exactly one
/// non-zero, 1, at a node).
#[inline(always)]
fn lagrange_quarters(theta: f64) -> [f64; 5] {
    if theta == 0.0 {
        return [1.0, 0.0, 0.0, 0.0, 0.0];
    }
    if theta == 1.0 {
        return [0.0, 0.0, 0.0, 0.0, 1.0];
    }
    // θ − t_j for the nodes t_j, and the products of all but one.
    let (a, b, c, d, e) = (theta, theta - 0.25, theta - 0.5, theta - 0.75, theta - 1.0);
    let (ab, de) = (a * b, d * e);
    [
        b * c * de * (32.0 / 3.0),
        a * c * de * (-128.0 / 3.0),
        ab * de * 64.0,
        ab * c * e * (-128.0 / 3.0),
        ab * c * d * (32.0 / 3.0),
    ]
}

/// Relative size of the quartic's misfit, against the largest value of the
/// same row over the cycle, beyond which a step is not [`StageGrid::smooth`].
const MISFIT: f64 = 1e-7;

impl StageGrid {
    /// The stored rows of point i of step s (i: 0 start, 1 quarter, 2
    /// middle, 3 three-quarter, 4 end) and its forcing parts (φ_e, φ_ė per
    /// forced column).
    #[inline(always)]
    fn stored(&self, s: usize, i: usize) -> (&MeshRows, &[[f64; ROWS]]) {
        let parts = 2 * self.forced;
        let (rows, forcing, first) = match i {
            1 | 3 => (
                &self.quarter_rows[s][i / 2],
                &self.quarter_forcing,
                (2 * s + i / 2) * parts,
            ),
            _ => (&self.rows[s][i / 2], &self.forcing, (3 * s + i / 2) * parts),
        };
        (rows, &forcing[first..first + parts])
    }

    /// The quartic's rows and forcing at fraction θ of step s, entry by entry
    /// (the homogeneous rows, then the forcing parts as stored).
    fn interpolated(&self, s: usize, theta: f64) -> Vec<[f64; ROWS]> {
        let parts = 2 * self.forced;
        let mut out = vec![[0.0; ROWS]; 2 + parts];
        for (i, li) in lagrange_quarters(theta).into_iter().enumerate() {
            let (rows, forcing) = self.stored(s, i);
            let sources = [&rows.alpha, &rows.beta].into_iter().chain(forcing);
            for (o, src) in out.iter_mut().zip(sources) {
                for r in 0..ROWS {
                    o[r] += li * src[r];
                }
            }
        }
        out
    }

    /// Per step, whether the quartic matches the stage rows at θ = 3/8
    /// within [`MISFIT`] of each row's largest value over the cycle.
    pub(super) fn check_smooth(&self) -> Vec<bool> {
        let parts = 2 * self.forced;
        let mut scale = vec![[0.0_f64; ROWS]; 2 + parts];
        for s in 0..self.steps.len() {
            for i in [0, 2, 4] {
                let (r, forcing) = self.stored(s, i);
                let sources = [&r.alpha, &r.beta].into_iter().chain(forcing);
                for (sc, src) in scale.iter_mut().zip(sources) {
                    for i in 0..ROWS {
                        sc[i] = sc[i].max(src[i].abs());
                    }
                }
            }
        }
        (0..self.steps.len())
            .map(|s| {
                let st = self.steps[s];
                let theta = 0.375;
                let (rows, forcing) = self.stage(st.inside(st.start + theta * (st.end - st.start)));
                let exact = [rows.alpha, rows.beta].into_iter().chain(forcing);
                let fit = self.interpolated(s, theta);
                exact
                    .zip(&fit)
                    .zip(&scale)
                    .all(|((e, f), sc)| (0..ROWS).all(|i| (e[i] - f[i]).abs() <= MISFIT * sc[i]))
            })
            .collect()
    }

    /// The rows and the forcing of point i of step s (i: 0 start, 1 quarter,
    /// 2 middle, 3 three-quarter, 4 end): the forcing Σ_f w_f (φ_e +
    /// `rate_scale` φ_ė) over the forced columns, with `weights` the cycle's
    /// forced entries of the augmented vector (1, then the basis
    /// coefficients c_k) and `rate_scale` = Ω_p / Ω_eval.
    #[inline(always)]
    fn point(
        &self,
        s: usize,
        i: usize,
        weights: &[f64],
        rate_scale: f64,
    ) -> (&MeshRows, [f64; ROWS]) {
        let (rows, forcing) = self.stored(s, i);
        let mut phi = [0.0; ROWS];
        for (parts, &w) in forcing.chunks_exact(2).zip(weights) {
            let (e, rate) = (&parts[0], &parts[1]);
            for r in 0..ROWS {
                phi[r] += w * (e[r] + rate_scale * rate[r]);
            }
        }
        (rows, phi)
    }

    /// The homogeneous rows and the forcing (as [`Self::point`] combines it)
    /// at fraction θ ∈ [0, 1] of step s: those of the stored point at θ = 0,
    /// ½ or 1, else the quartic through the step's five points.
    pub(super) fn coefficients_at(
        &self,
        s: usize,
        theta: f64,
        weights: &[f64],
        rate_scale: f64,
    ) -> (MeshRows, [f64; ROWS]) {
        let stored = [(0.0, 0), (0.5, 2), (1.0, 4)];
        if let Some(&(_, i)) = stored.iter().find(|(t, _)| *t == theta) {
            let (rows, phi) = self.point(s, i, weights, rate_scale);
            return (*rows, phi);
        }
        let (mut rows, mut phi) = (MeshRows::default(), [0.0; ROWS]);
        for (i, li) in lagrange_quarters(theta).into_iter().enumerate() {
            let (r, f) = self.point(s, i, weights, rate_scale);
            for q in 0..ROWS {
                rows.alpha[q] += li * r.alpha[q];
                rows.beta[q] += li * r.beta[q];
                phi[q] += li * f[q];
            }
        }
        (rows, phi)
    }

    /// z̈ (m/s²) of the flat state `x` with the rows and forcing `phi` of
    /// one phase ([`Self::coefficients_at`]).
    #[inline(always)]
    pub(super) fn acceleration(
        &self,
        rows: &MeshRows,
        phi: &[f64; ROWS],
        x: &[f64; N],
    ) -> [f64; DOF] {
        let (d, dr) = deflection(x);
        std::array::from_fn(|r| {
            rows.alpha[r] * d
                + rows.beta[r] * dr
                + self.kappa[r] * x[r]
                + self.gamma[r] * x[DOF + r]
                + phi[r]
        })
    }

    /// Every row (z̈, θ̈_p, θ̈_g, Σ N) of state `x` at fraction θ ∈ [0, 1] of
    /// step s: the rows of the quartic through the step's five points
    /// (θ = 0 and 1 give the one-sided values at its nodes).
    #[inline]
    pub(super) fn rows_at(
        &self,
        s: usize,
        theta: f64,
        x: &[f64; N],
        weights: &[f64],
        rate_scale: f64,
    ) -> [f64; ROWS] {
        let (d, dr) = deflection(x);
        let mut out = [0.0; ROWS];
        for (i, li) in lagrange_quarters(theta).into_iter().enumerate() {
            if li == 0.0 {
                continue;
            }
            let (rows, phi) = self.point(s, i, weights, rate_scale);
            for r in 0..ROWS {
                out[r] += li * (rows.alpha[r] * d + rows.beta[r] * dr + phi[r]);
            }
        }
        for r in 0..DOF {
            out[r] += self.kappa[r] * x[r] + self.gamma[r] * x[DOF + r];
        }
        out
    }
}

/// The output channels of state `x` with its rows (see [`StageGrid::rows_at`]);
/// net Δh and ε (the reports) are left at 0.
#[inline]
pub(super) fn outputs_from_rows(system: &GearSystem, rows: &[f64; ROWS], x: &[f64; N]) -> Outputs {
    let pair = &system.mesh.pair;
    let b = &system.bearings;
    let mut out = [0.0; CHANNELS];
    out[Channel::Dte as usize] = deflection(x).0;
    out[Channel::AccelPx as usize] = rows[X_P] + pair.base_radius_p * rows[THETA_P];
    out[Channel::AccelPy as usize] = rows[Y_P];
    out[Channel::AccelGx as usize] = rows[X_G] + pair.base_radius_g * rows[THETA_G];
    out[Channel::AccelGy as usize] = rows[Y_G];
    out[Channel::BearingPx as usize] = b.kx_p * x[X_P] + b.cx_p * x[DOF + X_P];
    out[Channel::BearingPy as usize] = b.ky_p * x[Y_P] + b.cy_p * x[DOF + Y_P];
    out[Channel::BearingGx as usize] = b.kx_g * x[X_G] + b.cx_g * x[DOF + X_G];
    out[Channel::BearingGy as usize] = b.ky_g * x[Y_G] + b.cy_g * x[DOF + Y_G];
    out[Channel::MeshForce as usize] = rows[MESH_FORCE];
    out
}
