//! The equations of motion of a linear model at the RK4 stage points of one
//! mesh cycle's grid, reduced to what stepping many columns at once needs
//! (MODEL.md §6). Without contact loss every mesh force is linear in the
//! mesh deflection δ = ξ + x_p − x_g and its rate δ̇, so at a stage point
//!
//! ```text
//!   z̈_r = α_r δ + β_r δ̇ + κ_r z_r + γ_r ż_r + φ_r        (r = y_p, x_p, ξ, x_g, y_g)
//! ```
//!
//! with κ_r, γ_r the constant bearing terms (−k/m, −c/m) and φ the forcing of
//! a column: the torque with the mesh-periodic excitation, or one unit basis
//! term of [`ToothBasis`]. α, β and the excitation e are independent of the
//! speed when the friction model is (none, Coulomb, smoothed Coulomb), and
//! every excitation rate ė is proportional to Ω_p, so one [`StageGrid`] per
//! torque serves every speed: φ(Ω_p) = φ_e + (Ω_p / Ω_eval) φ_ė.

use super::coefficients::MeshCoefficients;
use super::equations::{motion, State, DOF, XI, X_G, X_P};
use super::grid::{cycle_events, period_steps, Step};
use super::tooth_basis::ToothBasis;
use std::sync::Arc;

/// The homogeneous part of z̈ at one stage point: z̈_r = α_r δ + β_r δ̇ + (bearings).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct MeshRows {
    /// ∂z̈_r/∂δ, 1/s².
    alpha: [f64; DOF],
    /// ∂z̈_r/∂δ̇, 1/s.
    beta: [f64; DOF],
}

/// Everything the column stepper needs at the stage points of one cycle's
/// grid, at one torque.
#[derive(Debug, Clone)]
pub struct StageGrid {
    /// The system split the stage points were made of.
    pub basis: Arc<ToothBasis>,
    /// Pinion torque T_p, N·m.
    pub torque_nm: f64,
    /// The speed the stage points were evaluated at, rad/s (1 when nothing but
    /// the rates depends on it, so the grid serves every speed).
    pub omega_eval: f64,
    /// Steps per cycle besides events it was built with, and the steps of
    /// one cycle, phases in [0, 1].
    pub steps_per_cycle: usize,
    pub steps: Vec<Step>,
    /// Forced columns: the mesh-periodic one, then one per basis term.
    pub forced: usize,
    /// Bearing terms κ_r (1/s²) and γ_r (1/s).
    kappa: [f64; DOF],
    gamma: [f64; DOF],
    /// Per step: its start, middle and end stage points.
    rows: Vec<[MeshRows; 3]>,
    /// Forcing z̈ of every forced column at every stage point, m/s²: entry
    /// ((3s + q)·forced + f)·2 + part, part 0 φ_e and part 1 φ_ė (at Ω_eval).
    forcing: Vec<[f64; DOF]>,
}

/// z̈ with `coeffs` of the state whose only non-zero entry is `set`.
fn unit_response(
    basis: &ToothBasis,
    coeffs: &MeshCoefficients,
    set: impl Fn(&mut State),
) -> [f64; DOF] {
    let mut x = State::default();
    set(&mut x);
    motion(&basis.base, coeffs, &x, 0.0, false).acc
}

/// The forcing z̈ at zero state of `coeffs` split into the part of e (with
/// the torque `torque_nm`) and the part of ė.
fn forcing_parts(basis: &ToothBasis, coeffs: &MeshCoefficients, torque_nm: f64) -> [[f64; DOF]; 2] {
    let (mut of_e, mut of_rate) = (*coeffs, *coeffs);
    for (a, b) in of_e.pairs.iter_mut().zip(of_rate.pairs.iter_mut()) {
        a.e_rate = 0.0;
        b.e = 0.0;
    }
    let zero = State::default();
    [
        motion(&basis.base, &of_e, &zero, torque_nm, true).acc,
        motion(&basis.base, &of_rate, &zero, 0.0, true).acc,
    ]
}

impl StageGrid {
    /// The speed to evaluate the stage points of a table at Ω_p (rad/s) at:
    /// 1 rad/s when a grid evaluated at one speed serves every speed, else Ω_p.
    pub fn evaluation_speed(basis: &ToothBasis, omega_p: f64) -> f64 {
        if basis.base.mesh.friction.depends_on_speed() {
            omega_p
        } else {
            1.0
        }
    }

    /// The stage points of `basis` at torque T_p (N·m) on the grid of
    /// `steps_per_cycle` steps per cycle besides events, evaluated at Ω_p =
    /// `omega_eval` (rad/s).
    pub fn build(
        basis: Arc<ToothBasis>,
        torque_nm: f64,
        omega_eval: f64,
        steps_per_cycle: usize,
    ) -> Self {
        let system = &basis.base;
        let steps = period_steps(&cycle_events(&system.mesh), 1, steps_per_cycle);
        let none = MeshCoefficients {
            pairs: Default::default(),
            count: 0,
            net_dh: 0.0,
            ste: 0.0,
        };
        let (mut kappa, mut gamma) = ([0.0; DOF], [0.0; DOF]);
        for r in 0..DOF {
            kappa[r] = unit_response(&basis, &none, |x| x.pos[r] = 1.0)[r];
            gamma[r] = unit_response(&basis, &none, |x| x.vel[r] = 1.0)[r];
        }
        let forced = 1 + basis.terms.len();
        let mut grid = StageGrid {
            basis,
            torque_nm,
            omega_eval,
            forced,
            kappa,
            gamma,
            rows: Vec::with_capacity(steps.len()),
            forcing: Vec::with_capacity(steps.len() * 3 * forced * 2),
            steps_per_cycle,
            steps,
        };
        let mut last: Option<(MeshRows, Vec<[f64; DOF]>)> = None;
        for j in 0..grid.steps.len() {
            let step = grid.steps[j];
            let new_segment = j == 0 || step.seg_start == step.start;
            let phases = [step.start, 0.5 * (step.start + step.end), step.end];
            let mut rows = [MeshRows::default(); 3];
            for (q, phase) in phases.into_iter().enumerate() {
                let (r, f) = match (q, last.take()) {
                    (0, Some(carried)) if !new_segment => carried,
                    _ => grid.stage(step.inside(phase)),
                };
                rows[q] = r;
                if q == 2 {
                    last = Some((r, f.clone()));
                }
                grid.forcing.extend(f);
            }
            grid.rows.push(rows);
        }
        grid
    }

    /// The homogeneous rows and the forcing parts at one phase.
    fn stage(&self, phase: f64) -> (MeshRows, Vec<[f64; DOF]>) {
        let basis = &self.basis;
        let p = basis.point(phase, self.omega_eval, self.torque_nm);
        let rows = MeshRows {
            alpha: unit_response(basis, &p.coeffs, |x| x.pos[XI] = 1.0),
            beta: unit_response(basis, &p.coeffs, |x| x.vel[XI] = 1.0),
        };
        let mut forcing = Vec::with_capacity(2 * self.forced);
        forcing.extend(forcing_parts(basis, &p.coeffs, self.torque_nm));
        for b in &p.basis {
            forcing.extend(forcing_parts(basis, b, 0.0));
        }
        (rows, forcing)
    }

    /// Whether this grid is the one [`Self::build`] would make for torque T_p
    /// (N·m), evaluation speed Ω_eval (rad/s) and `steps` steps per cycle.
    pub fn matches(&self, torque_nm: f64, omega_eval: f64, steps_per_cycle: usize) -> bool {
        self.torque_nm == torque_nm
            && self.omega_eval == omega_eval
            && self.steps_per_cycle == steps_per_cycle
    }
}

/// Columns of states in structure-of-arrays form: entry (r, j) at `r·cols + j`
/// for coordinate r of column j (positions and rates apart).
#[derive(Debug, Clone)]
pub(super) struct Columns {
    pub cols: usize,
    pub pos: Vec<f64>,
    pub vel: Vec<f64>,
}

impl Columns {
    fn zeros(cols: usize) -> Self {
        Columns {
            cols,
            pos: vec![0.0; DOF * cols],
            vel: vec![0.0; DOF * cols],
        }
    }

    /// Column j as a flat state [positions, rates].
    pub fn column(&self, j: usize) -> [f64; 2 * DOF] {
        let mut v = [0.0; 2 * DOF];
        for r in 0..DOF {
            v[r] = self.pos[r * self.cols + j];
            v[DOF + r] = self.vel[r * self.cols + j];
        }
        v
    }
}

/// z̈ of every column (positions `pos`, rates `vel`) at one stage point into
/// `out`; `phi` is the forcing of the forced columns there (DOF × forced).
#[allow(clippy::too_many_arguments)]
#[inline]
fn column_acc(
    grid: &StageGrid,
    rows: &MeshRows,
    phi: &[f64],
    cols: usize,
    pos: &[f64],
    vel: &[f64],
    delta: &mut [f64],
    out: &mut [f64],
) {
    let half = cols;
    let (d, dr) = delta.split_at_mut(half);
    for j in 0..cols {
        d[j] = pos[XI * cols + j] + pos[X_P * cols + j] - pos[X_G * cols + j];
        dr[j] = vel[XI * cols + j] + vel[X_P * cols + j] - vel[X_G * cols + j];
    }
    let forced = grid.forced;
    for r in 0..DOF {
        let (a, b, k, c) = (rows.alpha[r], rows.beta[r], grid.kappa[r], grid.gamma[r]);
        let row = r * cols;
        let (o, p, v) = (
            &mut out[row..row + cols],
            &pos[row..row + cols],
            &vel[row..row + cols],
        );
        for j in 0..cols {
            o[j] = a * d[j] + b * dr[j] + k * p[j] + c * v[j];
        }
        for (o, f) in o[2 * DOF..]
            .iter_mut()
            .zip(&phi[r * forced..(r + 1) * forced])
        {
            *o += f;
        }
    }
}

/// What the stepper reports after step s: the columns at its start and end
/// and z̈ of every column there (DOF × cols, the [`Columns`] layout).
pub(super) struct StepRecord<'a> {
    pub start: &'a Columns,
    pub end: &'a Columns,
    pub acc_start: &'a [f64],
    pub acc_end: &'a [f64],
}

/// RK4 on the grid of a [`StageGrid`] at pinion speed Ω_p, every column at
/// once: the unit columns [I | 0] (the transition) and the forced columns
/// [0 | 1] (the mesh-periodic response and one per basis term).
pub(super) fn step_columns(
    grid: &StageGrid,
    omega_p: f64,
    mesh_frequency: f64,
    mut record: impl FnMut(usize, StepRecord<'_>),
) -> Columns {
    let forced = grid.forced;
    let cols = 2 * DOF + forced;
    let n = DOF * cols;
    let rate_scale = omega_p / grid.omega_eval;
    let mut x = Columns::zeros(cols);
    for r in 0..DOF {
        x.pos[r * cols + r] = 1.0;
        x.vel[r * cols + DOF + r] = 1.0;
    }
    let mut next = Columns::zeros(cols);
    let mut delta = vec![0.0; 2 * cols];
    let mut phi: [Vec<f64>; 3] = std::array::from_fn(|_| vec![0.0; DOF * forced]);
    let [mut a1, mut a2, mut a3, mut a4, mut a_end] = std::array::from_fn(|_| vec![0.0; n]);
    let [mut p_stage, mut v2, mut v3, mut v4] = std::array::from_fn(|_| vec![0.0; n]);
    for s in 0..grid.steps.len() {
        let step = grid.steps[s];
        for (q, phi) in phi.iter_mut().enumerate() {
            for f in 0..forced {
                let at = ((3 * s + q) * forced + f) * 2;
                let (e, rate) = (&grid.forcing[at], &grid.forcing[at + 1]);
                for r in 0..DOF {
                    phi[r * forced + f] = e[r] + rate_scale * rate[r];
                }
            }
        }
        let rows = &grid.rows[s];
        if s == 0 || step.seg_start == step.start {
            column_acc(
                grid, &rows[0], &phi[0], cols, &x.pos, &x.vel, &mut delta, &mut a1,
            );
        } else {
            std::mem::swap(&mut a1, &mut a_end);
        }
        let h = (step.end - step.start) / mesh_frequency;
        let half = 0.5 * h;
        for i in 0..n {
            p_stage[i] = x.pos[i] + half * x.vel[i];
            v2[i] = x.vel[i] + half * a1[i];
        }
        column_acc(
            grid, &rows[1], &phi[1], cols, &p_stage, &v2, &mut delta, &mut a2,
        );
        for i in 0..n {
            p_stage[i] = x.pos[i] + half * v2[i];
            v3[i] = x.vel[i] + half * a2[i];
        }
        column_acc(
            grid, &rows[1], &phi[1], cols, &p_stage, &v3, &mut delta, &mut a3,
        );
        for i in 0..n {
            p_stage[i] = x.pos[i] + h * v3[i];
            v4[i] = x.vel[i] + h * a3[i];
        }
        column_acc(
            grid, &rows[2], &phi[2], cols, &p_stage, &v4, &mut delta, &mut a4,
        );
        for i in 0..n {
            next.pos[i] = x.pos[i] + h / 6.0 * (x.vel[i] + 2.0 * v2[i] + 2.0 * v3[i] + v4[i]);
            next.vel[i] = x.vel[i] + h / 6.0 * (a1[i] + 2.0 * a2[i] + 2.0 * a3[i] + a4[i]);
        }
        column_acc(
            grid, &rows[2], &phi[2], cols, &next.pos, &next.vel, &mut delta, &mut a_end,
        );
        std::mem::swap(&mut x, &mut next);
        record(
            s,
            StepRecord {
                start: &next,
                end: &x,
                acc_start: &a1,
                acc_end: &a_end,
            },
        );
    }
    x
}
