//! The periodic steady state (docs/model.md §8) with the exact one-cycle
//! propagator of [`super::propagator`]: the period map over P mesh cycles is
//! x_{k+1} = M x_k + f_k (M the one-cycle transition, f_k the response to the
//! forcing of cycle k), so shooting costs a few 10×10 products per cycle, and
//! the Simpson Fourier sums of every output over the period factor into a
//! length-P DFT over the cycles per grid node times a twiddle per node.

use nalgebra::{DMatrix, DVector, SMatrix};
use rustfft::num_complex::Complex;
use rustfft::FftPlanner;

use super::coefficients::static_te;
use super::equations::{motion, outputs, State, CHANNELS};
use super::periodic::{fixed_point, PeriodSpectrum};
use super::propagator::{CycleTable, N};
use crate::error::Result;

type Mat = SMatrix<f64, N, N>;

/// The cycle-level recurrence of a table over a period of `cycles` cycles.
pub(super) struct PeriodMap<'t> {
    pub table: &'t CycleTable,
    /// One-cycle transition M.
    m: Mat,
    /// Forced response f_k of each cycle of the period.
    f: Vec<[f64; N]>,
}

impl<'t> PeriodMap<'t> {
    pub fn new(table: &'t CycleTable, cycles: u64) -> Self {
        let end = table.nodes() - 1;
        let t = table.transition(end);
        let m = Mat::from_fn(|r, c| t[r][c]);
        let f = (0..cycles as i64)
            .map(|k| table.state_at(end, &table.augmented(&[0.0; N], k)))
            .collect();
        PeriodMap { table, m, f }
    }

    /// Advance `x` by one cycle with the forcing of cycle k of the period.
    #[inline]
    pub fn cycle(&self, x: &[f64; N], k: usize) -> [f64; N] {
        let v = self.m * nalgebra::SVector::<f64, N>::from_column_slice(x);
        let mut out = [0.0; N];
        for i in 0..N {
            out[i] = v[i] + self.f[k][i];
        }
        out
    }

    /// Advance `state` by a whole period.
    pub fn period(&self, state: &mut State) {
        let mut x = state.to_vec();
        for k in 0..self.f.len() {
            x = self.cycle(&x, k);
        }
        *state = State::from_vec(&x);
    }

    /// Shooting: x0 = (I − Φ)⁻¹ p over the active states with the monodromy
    /// Φ = M^P; returns x0 and the largest Floquet multiplier modulus.
    pub fn shoot(&self, active: &[usize]) -> Result<(State, f64)> {
        let mut mono = Mat::identity();
        let (mut base, mut e) = (self.m, self.f.len());
        while e > 0 {
            if e & 1 == 1 {
                mono *= base;
            }
            base *= base;
            e >>= 1;
        }
        let mut p = State::default();
        self.period(&mut p);
        let pv = p.to_vec();
        let n = active.len();
        let monodromy = DMatrix::from_fn(n, n, |r, c| mono[(active[r], active[c])]);
        let particular = DVector::from_fn(n, |r, _| pv[active[r]]);
        fixed_point(monodromy, particular, active)
    }

    /// Fourier coefficients of every output over the period from the periodic
    /// start state `x0`, up to harmonic `max_m` of the period, with Simpson's
    /// rule per smooth segment on the table's grid (as the RK4 path).
    pub fn spectrum(&self, x0: &State, max_m: usize) -> PeriodSpectrum {
        let table = self.table;
        let period = self.f.len();
        // z_k of every cycle of the period.
        let mut zs: Vec<Vec<f64>> = Vec::with_capacity(period);
        let mut x = x0.to_vec();
        for k in 0..period {
            zs.push(table.augmented(&x, k as i64));
            x = self.cycle(&x, k);
        }
        let mut acc = vec![[Complex::new(0.0, 0.0); CHANNELS]; max_m + 1];
        let fft = FftPlanner::new().plan_fft_forward(period);
        let mut buf = vec![Complex::new(0.0, 0.0); CHANNELS * period];
        let mut scratch = vec![Complex::new(0.0, 0.0); fft.get_inplace_scratch_len()];
        let load = table.torque_nm / table.base().mesh.pair.base_radius_p;
        let mut node = |tau: f64, weight: f64, map: usize, at: f64| {
            let p = table.point(at);
            for (k, z) in zs.iter().enumerate() {
                let mut c = table.cycle_coefficients(&p, z);
                let mut inst = p.inst;
                for (t, term) in table.terms().iter().enumerate() {
                    inst.pairs[term.slot].dh += z[N + 1 + t] * p.basis_dh[t];
                }
                c.ste = static_te(&inst, load);
                let x = State::from_vec(&table.state_at(map, z));
                let m = motion(table.base(), &c, &x, table.torque_nm, true);
                let y = outputs(table.base(), &c, &x, &m);
                for (ch, &v) in y.iter().enumerate() {
                    buf[ch * period + k] = Complex::new(v, 0.0);
                }
            }
            if period > 1 {
                fft.process_with_scratch(&mut buf, &mut scratch);
            }
            let (s, c) = (-2.0 * std::f64::consts::PI * tau / period as f64).sin_cos();
            let base = Complex::new(c, s);
            let mut tw = Complex::new(weight, 0.0);
            for (m, row) in acc.iter_mut().enumerate() {
                let r = m % period;
                for (ch, a) in row.iter_mut().enumerate() {
                    *a += tw * buf[ch * period + r];
                }
                tw *= base;
            }
        };
        let mut panel_start = true;
        for (j, step) in table.steps.iter().enumerate() {
            if j > 0 && step.seg_start == step.start {
                panel_start = true;
            }
            // Simpson over pairs of steps: weights h/3·(1, 4, 1) on the panel.
            let h = step.end - step.start;
            if panel_start {
                node(step.start, h / 3.0, j, step.inside(step.start));
            }
            let w = if panel_start { 4.0 * h / 3.0 } else { h / 3.0 };
            node(step.end, w, j + 1, step.inside(step.end));
            panel_start = !panel_start;
        }
        // c_m = (2/P) ∫₀^P y e^{−2πi mΦ/P} dΦ; the mean has 1/P.
        let p = period as f64;
        for (m, row) in acc.iter_mut().enumerate() {
            let scale = if m == 0 { 1.0 / p } else { 2.0 / p };
            for a in row.iter_mut() {
                *a *= scale;
            }
        }
        PeriodSpectrum { coeffs: acc }
    }
}
