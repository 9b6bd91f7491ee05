//! The equations of motion of a linear model at the RK4 stage points of one
//! mesh cycle's grid, reduced to what stepping many columns at once needs
//! (docs/model.md §6). Without contact loss every mesh force is linear in the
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

use std::sync::Arc;

use super::coefficients::MeshCoefficients;
use super::equations::{motion, Motion, State, DOF, XI, X_G, X_P, Y_G, Y_P};
use super::grid::{cycle_events, period_steps, Step};
use super::propagator::N;
use super::system::GearSystem;
use super::tooth_basis::ToothBasis;

/// Rows of a stage point: z̈_r (r < DOF), then the output quantities
/// θ̈_p, θ̈_g (rad/s² per unit) and Σ N_i (N per unit) at [`THETA_P`],
/// [`THETA_G`] and [`MESH_FORCE`]; all linear in δ, δ̇ and the forcing.
pub(super) const ROWS: usize = DOF + 3;
/// Row of θ̈_p.
pub(super) const THETA_P: usize = DOF;
/// Row of θ̈_g.
pub(super) const THETA_G: usize = DOF + 1;
/// Row of the mesh force Σ N_i.
pub(super) const MESH_FORCE: usize = DOF + 2;

/// The homogeneous part of every row at one stage point: z̈_r = α_r δ +
/// β_r δ̇ + (bearings), and the output rows the same way (no bearing terms).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(super) struct MeshRows {
    /// ∂row/∂δ (z̈: 1/s²).
    pub(super) alpha: [f64; ROWS],
    /// ∂row/∂δ̇ (z̈: 1/s).
    pub(super) beta: [f64; ROWS],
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
    pub(super) kappa: [f64; DOF],
    pub(super) gamma: [f64; DOF],
    /// Per step: its start, middle and end stage points.
    pub(super) rows: Vec<[MeshRows; 3]>,
    /// Forcing of every row of every forced column at every stage point
    /// (z̈: m/s²): entry ((3s + q)·forced + f)·2 + part, part 0 φ_e and
    /// part 1 φ_ė (at Ω_eval).
    pub(super) forcing: Vec<[f64; ROWS]>,
    /// Per step: the rows at its quarter and three-quarter points, which
    /// only the dense output uses (with the three above they make the
    /// quartic of [`StageGrid::rows_at`]), and their forcing, entry
    /// ((2s + q)·forced + f)·2 + part.
    pub(super) quarter_rows: Vec<[MeshRows; 2]>,
    pub(super) quarter_forcing: Vec<[f64; ROWS]>,
    /// Per step: whether that quartic reproduces the stage rows inside the
    /// step (checked at one more point); where not (a coefficient with an
    /// unbounded slope, as the Xu EHL friction where a pair enters), the
    /// dense output evaluates the mesh at the sample instead.
    pub(super) smooth: Vec<bool>,
}

/// Every row of a motion: z̈, θ̈_p, θ̈_g, Σ N.
fn rows_of(m: &Motion) -> [f64; ROWS] {
    let mut out = [0.0; ROWS];
    out[..DOF].copy_from_slice(&m.acc);
    out[THETA_P] = m.theta_acc_p;
    out[THETA_G] = m.theta_acc_g;
    out[MESH_FORCE] = m.mesh_force;
    out
}

/// The rows with `coeffs` of the state whose only non-zero entry is `set`.
fn unit_response(
    basis: &ToothBasis,
    coeffs: &MeshCoefficients,
    set: impl Fn(&mut State),
) -> [f64; ROWS] {
    let mut x = State::default();
    set(&mut x);
    rows_of(&motion(&basis.base, coeffs, &x, 0.0, false))
}

/// The forcing z̈ at zero state of `coeffs` split into the part of e (with
/// the torque `torque_nm`) and the part of ė.
fn forcing_parts(
    basis: &ToothBasis,
    coeffs: &MeshCoefficients,
    torque_nm: f64,
) -> [[f64; ROWS]; 2] {
    let (mut of_e, mut of_rate) = (*coeffs, *coeffs);
    for (a, b) in of_e.pairs.iter_mut().zip(of_rate.pairs.iter_mut()) {
        a.e_rate = 0.0;
        b.e = 0.0;
    }
    let zero = State::default();
    [
        rows_of(&motion(&basis.base, &of_e, &zero, torque_nm, true)),
        rows_of(&motion(&basis.base, &of_rate, &zero, 0.0, true)),
    ]
}

impl StageGrid {
    /// The speed to evaluate the stage points of a table of `system` at Ω_p
    /// (rad/s) at: 1 rad/s when a grid evaluated at one speed serves every
    /// speed, else Ω_p.
    pub fn evaluation_speed(system: &GearSystem, omega_p: f64) -> f64 {
        if system.mesh.friction.depends_on_speed() {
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
            quarter_rows: Vec::with_capacity(steps.len()),
            quarter_forcing: Vec::with_capacity(steps.len() * 2 * forced * 2),
            smooth: Vec::new(),
            steps_per_cycle,
            steps,
        };
        let mut last: Option<(MeshRows, Vec<[f64; ROWS]>)> = None;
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
            let mut quarters = [MeshRows::default(); 2];
            for (q, at) in [0.25, 0.75].into_iter().enumerate() {
                let (r, f) = grid.stage(step.inside(step.start + at * (step.end - step.start)));
                quarters[q] = r;
                grid.quarter_forcing.extend(f);
            }
            grid.quarter_rows.push(quarters);
        }
        grid.smooth = grid.check_smooth();
        grid
    }

    /// The homogeneous rows and the forcing parts at one phase.
    pub(super) fn stage(&self, phase: f64) -> (MeshRows, Vec<[f64; ROWS]>) {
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

/// One coordinate's entries across the columns, padded to C (the padding
/// columns stay zero).
type Row<const C: usize> = [f64; C];

/// Columns of states in structure-of-arrays form: `pos[r][j]`, `vel[r][j]`
/// for coordinate r of column j. Fixed sizes let the compiler vectorise the
/// column loops without bounds checks or remainders.
#[derive(Debug, Clone, Copy)]
struct Columns<const C: usize> {
    pos: [Row<C>; DOF],
    vel: [Row<C>; DOF],
}

/// z̈ of every column at one stage point; `phi` is each column's forcing
/// (zero but for the forced columns).
#[inline(always)]
fn column_acc<const C: usize>(
    grid: &StageGrid,
    rows: &MeshRows,
    phi: &[Row<C>; DOF],
    pos: &[Row<C>; DOF],
    vel: &[Row<C>; DOF],
) -> [Row<C>; DOF] {
    let (mut d, mut dr) = ([0.0; C], [0.0; C]);
    for j in 0..C {
        d[j] = pos[XI][j] + pos[X_P][j] - pos[X_G][j];
        dr[j] = vel[XI][j] + vel[X_P][j] - vel[X_G][j];
    }
    let mut out = [[0.0; C]; DOF];
    for r in 0..DOF {
        let (a, b, k, c) = (rows.alpha[r], rows.beta[r], grid.kappa[r], grid.gamma[r]);
        for j in 0..C {
            out[r][j] = a * d[j] + b * dr[j] + k * pos[r][j] + c * vel[r][j] + phi[r][j];
        }
    }
    out
}

/// `x + a·d`, entry by entry.
#[inline(always)]
fn axpy<const C: usize>(x: &[Row<C>; DOF], a: f64, d: &[Row<C>; DOF]) -> [Row<C>; DOF] {
    let mut out = [[0.0; C]; DOF];
    for r in 0..DOF {
        for j in 0..C {
            out[r][j] = x[r][j] + a * d[r][j];
        }
    }
    out
}

/// The four unit columns of y_p and y_g (columns of z). They never see the
/// mesh: y is no part of δ, and only the friction force (a function of δ)
/// reaches y, so such a column stays zero outside its own y row, where it
/// moves as the bearing oscillator z̈ = κ z + γ ż. [`step_columns`] steps
/// them as such (the same RK4 values for a third of the work).
const Y_COLUMNS: [usize; 4] = [Y_P, Y_G, DOF + Y_P, DOF + Y_G];

/// RK4 of one y unit column: (z, ż) of its row and z̈ at the step start.
#[derive(Debug, Clone, Copy)]
struct Oscillator {
    row: usize,
    z: f64,
    rate: f64,
    acc: f64,
}

impl Oscillator {
    fn acc_of(grid: &StageGrid, row: usize, z: f64, rate: f64) -> f64 {
        grid.kappa[row] * z + grid.gamma[row] * rate
    }

    /// One RK4 step of h seconds; returns the end state and z̈ there.
    fn step(&self, grid: &StageGrid, h: f64) -> Oscillator {
        let (k, z, v, a1) = (self.row, self.z, self.rate, self.acc);
        let half = 0.5 * h;
        let v2 = v + half * a1;
        let a2 = Self::acc_of(grid, k, z + half * v, v2);
        let v3 = v + half * a2;
        let a3 = Self::acc_of(grid, k, z + half * v2, v3);
        let v4 = v + h * a3;
        let a4 = Self::acc_of(grid, k, z + h * v3, v4);
        let z1 = z + h / 6.0 * (v + 2.0 * v2 + 2.0 * v3 + v4);
        let v1 = v + h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
        Oscillator {
            row: k,
            z: z1,
            rate: v1,
            acc: Self::acc_of(grid, k, z1, v1),
        }
    }

    /// Its entries of a node state (the others stay zero).
    fn write(&self, state: &mut [f64; N]) {
        state[self.row] = self.z;
        state[DOF + self.row] = self.rate;
    }
}

/// RK4 on the grid of a [`StageGrid`] at pinion speed Ω_p, every column of
/// z at once: the unit columns [I | 0] (the transition) and the forced
/// columns [0 | 1] (the mesh-periodic response and one per basis term).
/// At every node s = 0..=steps (node s is the start of step s) the state of
/// every column of z is appended to `maps`, node-major.
pub(super) fn step_columns(
    grid: &StageGrid,
    omega_p: f64,
    mesh_frequency: f64,
    maps: &mut Vec<[f64; N]>,
) {
    let f = omega_p / grid.omega_eval;
    // Six unit columns of ξ, x_p, x_g and the forced ones, at most
    // 6 + 1 + 4 slots × 2 surfaces × 2 = 23.
    let full = 2 * DOF - Y_COLUMNS.len() + grid.forced;
    match full.next_multiple_of(4) {
        8 => step_padded::<8>(grid, f, mesh_frequency, maps),
        12 => step_padded::<12>(grid, f, mesh_frequency, maps),
        16 => step_padded::<16>(grid, f, mesh_frequency, maps),
        20 => step_padded::<20>(grid, f, mesh_frequency, maps),
        24 => step_padded::<24>(grid, f, mesh_frequency, maps),
        _ => panic!("{full} columns: more basis terms than pair slots allow"),
    }
}

/// [`step_columns`] with the columns but the y ones padded to C; `rate_scale`
/// is Ω_p / Ω_eval, the factor on the φ_ė forcing.
fn step_padded<const C: usize>(
    grid: &StageGrid,
    rate_scale: f64,
    mesh_frequency: f64,
    maps: &mut Vec<[f64; N]>,
) {
    let forced = grid.forced;
    let cols = N + forced;
    // Column i of the padded set is column full[i] of z.
    let full: Vec<usize> = (0..cols).filter(|j| !Y_COLUMNS.contains(j)).collect();
    let first_forced = full.len() - forced;
    let mut x = Columns::<C> {
        pos: [[0.0; C]; DOF],
        vel: [[0.0; C]; DOF],
    };
    for (i, &j) in full.iter().enumerate().take(first_forced) {
        if j < DOF {
            x.pos[j][i] = 1.0;
        } else {
            x.vel[j - DOF][i] = 1.0;
        }
    }
    let mut ys = Y_COLUMNS.map(|j| {
        let row = j % DOF;
        let (z, rate) = if j < DOF { (1.0, 0.0) } else { (0.0, 1.0) };
        Oscillator {
            row,
            z,
            rate,
            acc: Oscillator::acc_of(grid, row, z, rate),
        }
    });
    let mut phi = [[[0.0; C]; DOF]; 3];
    let mut a_end = [[0.0; C]; DOF];
    // Append the node's states: column full[i] from padded column i, the y
    // columns from their oscillators (zero but for their own row).
    let write = |maps: &mut Vec<[f64; N]>, x: &Columns<C>, ys: &[Oscillator; 4]| {
        let base = maps.len();
        maps.resize(base + cols, [0.0; N]);
        let node = &mut maps[base..];
        for (i, &j) in full.iter().enumerate() {
            for r in 0..DOF {
                node[j][r] = x.pos[r][i];
                node[j][DOF + r] = x.vel[r][i];
            }
        }
        for (y, &j) in ys.iter().zip(&Y_COLUMNS) {
            y.write(&mut node[j]);
        }
    };
    for s in 0..grid.steps.len() {
        let step = grid.steps[s];
        for (q, phi) in phi.iter_mut().enumerate() {
            for f in 0..forced {
                let at = ((3 * s + q) * forced + f) * 2;
                let (e, rate) = (&grid.forcing[at], &grid.forcing[at + 1]);
                for r in 0..DOF {
                    phi[r][first_forced + f] = e[r] + rate_scale * rate[r];
                }
            }
        }
        let rows = &grid.rows[s];
        let a1 = if s == 0 || step.seg_start == step.start {
            column_acc(grid, &rows[0], &phi[0], &x.pos, &x.vel)
        } else {
            a_end
        };
        let h = (step.end - step.start) / mesh_frequency;
        let half = 0.5 * h;
        let v2 = axpy(&x.vel, half, &a1);
        let a2 = column_acc(grid, &rows[1], &phi[1], &axpy(&x.pos, half, &x.vel), &v2);
        let v3 = axpy(&x.vel, half, &a2);
        let a3 = column_acc(grid, &rows[1], &phi[1], &axpy(&x.pos, half, &v2), &v3);
        let v4 = axpy(&x.vel, h, &a3);
        let a4 = column_acc(grid, &rows[2], &phi[2], &axpy(&x.pos, h, &v3), &v4);
        let mut next = x;
        for r in 0..DOF {
            for j in 0..C {
                next.pos[r][j] = x.pos[r][j]
                    + h / 6.0 * (x.vel[r][j] + 2.0 * v2[r][j] + 2.0 * v3[r][j] + v4[r][j]);
                next.vel[r][j] =
                    x.vel[r][j] + h / 6.0 * (a1[r][j] + 2.0 * a2[r][j] + 2.0 * a3[r][j] + a4[r][j]);
            }
        }
        write(maps, &x, &ys);
        a_end = column_acc(grid, &rows[2], &phi[2], &next.pos, &next.vel);
        for y in ys.iter_mut() {
            *y = y.step(grid, h);
        }
        x = next;
    }
    write(maps, &x, &ys);
}
