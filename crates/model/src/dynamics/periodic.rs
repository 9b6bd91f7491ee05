//! Periodic steady state at a fixed operating point (docs/model.md §8) by two
//! independent methods: transient integration until the state repeats, and
//! shooting with the monodromy matrix. Both integrate with classical RK4 on the
//! event-aligned grid of [`super::grid`]; Fourier coefficients of every output
//! are integrated exactly per smooth segment with Simpson's rule.
//!
//! Linear models go through the exact one-cycle propagator
//! ([`super::propagator`], [`super::periodic_table`]): the same RK4 on the same
//! grid, integrated once per operating point for one mesh cycle and reused
//! for every cycle of the period; [`periodic_steady_state_rk4`] keeps the
//! step-by-step integration (nonlinear contact loss, measured per-tooth traces,
//! and a reference for tests).

use nalgebra::{DMatrix, DVector};
use rustfft::num_complex::Complex;

use super::coefficients::{dynamic_coefficients, mesh_coefficients};
use super::equations::{active_states, motion, outputs, Outputs, State, CHANNELS, DOF};
use super::grid::{cycle_events, period_steps, Step};
use super::periodic_table::PeriodMap;
use super::propagator::CycleTable;
use super::rk4::{rk4_step, StagePoint};
use super::system::GearSystem;
use crate::error::{Error, Result};
use crate::gear::rpm_to_rad_per_s;

/// A fixed operating point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OperatingPoint {
    /// Pinion speed, rpm (> 0).
    pub speed_rpm: f64,
    /// Pinion torque, N·m.
    pub torque_nm: f64,
}

/// How to find the periodic steady state.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// Integrate period after period until the state at the period start repeats.
    Transient,
    /// Solve x(0) = Φ x(0) + p with the monodromy matrix Φ of one period.
    Shooting,
}

/// Fourier coefficients of one period of every channel:
/// `coeffs[m][ch]` is the complex single-sided amplitude of harmonic m of the
/// period (m = 0 is the mean), so mesh harmonic n is m = n × cycles.
#[derive(Debug, Clone, PartialEq)]
pub struct PeriodSpectrum {
    pub coeffs: Vec<[Complex<f64>; CHANNELS]>,
}

/// The periodic steady state of one operating point.
#[derive(Debug, Clone, PartialEq)]
pub struct PeriodicSolution {
    /// Mesh cycles in one excitation period (1, or the hunting period).
    pub cycles: u64,
    /// Mesh frequency, Hz.
    pub mesh_frequency_hz: f64,
    /// State at phase 0 of the period.
    pub initial_state: State,
    pub spectrum: PeriodSpectrum,
    /// Largest Floquet multiplier modulus (shooting), or the observed
    /// per-period contraction of the transient (transient).
    pub floquet_max: f64,
    /// Periods integrated (transient) or 1 (shooting).
    pub periods: usize,
}

/// Settings of the steady-state solvers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolverSettings {
    /// Steps per mesh cycle besides events (`analysis.steps_per_cycle`).
    pub steps_per_cycle: usize,
    /// Highest harmonic of the period to keep (m).
    pub max_harmonic: usize,
    /// Relative change of the period-start state at which the transient stops.
    pub tolerance: f64,
    /// Most periods the transient may integrate.
    pub max_periods: usize,
}

impl SolverSettings {
    /// Defaults for `harmonics` mesh harmonics over a period of `cycles` cycles.
    pub fn new(steps_per_cycle: usize, harmonics: usize, cycles: u64) -> Self {
        SolverSettings {
            steps_per_cycle,
            max_harmonic: harmonics * cycles as usize,
            tolerance: 1e-10,
            max_periods: 20_000,
        }
    }
}

/// Integrates over one period on a fixed grid.
struct PeriodIntegrator<'a> {
    system: &'a GearSystem,
    steps: Vec<Step>,
    /// Mesh frequency f_m, Hz (dΦ/dt).
    mesh_frequency: f64,
    omega_p: f64,
    torque_nm: f64,
    cycles: u64,
}

impl<'a> PeriodIntegrator<'a> {
    fn new(
        system: &'a GearSystem,
        op: OperatingPoint,
        cycles: u64,
        steps_per_cycle: usize,
    ) -> Self {
        let events = cycle_events(&system.mesh);
        PeriodIntegrator {
            system,
            steps: period_steps(&events, cycles, steps_per_cycle),
            mesh_frequency: system.mesh.pair.mesh_frequency_hz(op.speed_rpm),
            omega_p: rpm_to_rad_per_s(op.speed_rpm),
            torque_nm: op.torque_nm,
            cycles,
        }
    }

    /// The stage point at `phase`; with `report`, the reporting quantities too
    /// (only needed where outputs are produced).
    fn point(&self, phase: f64, report: bool) -> StagePoint {
        let f = if report {
            mesh_coefficients
        } else {
            dynamic_coefficients
        };
        StagePoint {
            coeffs: f(self.system, phase, self.omega_p, self.torque_nm),
            torque_nm: self.torque_nm,
        }
    }

    /// One RK4 step of every column from the stage point `p0` at the step's
    /// start; returns the stage point at its end (with the reporting
    /// quantities when `report`).
    fn rk4(
        &self,
        step: &Step,
        cols: &mut [State],
        forced: &[bool],
        p0: &StagePoint,
        report: bool,
    ) -> StagePoint {
        let h = (step.end - step.start) / self.mesh_frequency;
        let p1 = self.point(step.inside(0.5 * (step.start + step.end)), false);
        let p2 = self.point(step.inside(step.end), report);
        rk4_step(self.system, [p0, &p1, &p2], h, cols, forced);
        p2
    }

    /// Propagate the columns over one period without outputs.
    fn propagate(&self, cols: &mut [State], forced: &[bool]) {
        let mut c0 = self.point(self.steps[0].inside(self.steps[0].start), false);
        for (j, step) in self.steps.iter().enumerate() {
            if j > 0 && step.seg_start == step.start {
                c0 = self.point(step.inside(step.start), false);
            }
            c0 = self.rk4(step, cols, forced, &c0, false);
        }
    }

    fn outputs_at(&self, p: &StagePoint, s: &State) -> Outputs {
        let m = motion(self.system, &p.coeffs, s, p.torque_nm, true);
        outputs(self.system, &p.coeffs, s, &m)
    }

    /// Integrate one forced period from `state`, accumulating the Fourier
    /// coefficients of every output up to harmonic `max_m` of the period.
    fn period_with_spectrum(&self, state: &mut State, max_m: usize) -> PeriodSpectrum {
        let period = self.cycles as f64;
        let mut acc = vec![[Complex::new(0.0, 0.0); CHANNELS]; max_m + 1];
        let mut add_sample = |phase: f64, weight: f64, y: &Outputs| {
            let (s, c) = (-2.0 * std::f64::consts::PI * phase / period).sin_cos();
            let base = Complex::new(c, s);
            let mut tw = Complex::new(1.0, 0.0);
            for row in acc.iter_mut() {
                for (a, &v) in row.iter_mut().zip(y.iter()) {
                    *a += tw * (weight * v);
                }
                tw *= base;
            }
        };
        let mut cols = [*state];
        let forced = [true];
        let mut c0 = self.point(self.steps[0].inside(self.steps[0].start), true);
        let mut panel_start = true;
        for (j, step) in self.steps.iter().enumerate() {
            if j > 0 && step.seg_start == step.start {
                c0 = self.point(step.inside(step.start), true);
                panel_start = true;
            }
            // Simpson over pairs of steps: weights h/3·(1, 4, 1) on the panel.
            let h = step.end - step.start;
            if panel_start {
                let y = self.outputs_at(&c0, &cols[0]);
                add_sample(step.start, h / 3.0, &y);
            }
            c0 = self.rk4(step, &mut cols, &forced, &c0, true);
            let y = self.outputs_at(&c0, &cols[0]);
            add_sample(
                step.end,
                if panel_start { 4.0 * h / 3.0 } else { h / 3.0 },
                &y,
            );
            panel_start = !panel_start;
        }
        *state = cols[0];
        // c_m = (2/P) ∫₀^P y e^{−2πi mΦ/P} dΦ; the mean has 1/P.
        for (m, row) in acc.iter_mut().enumerate() {
            let scale = if m == 0 { 1.0 / period } else { 2.0 / period };
            for a in row.iter_mut() {
                *a *= scale;
            }
        }
        PeriodSpectrum { coeffs: acc }
    }
}

fn relative_change(a: &State, b: &State) -> f64 {
    let (va, vb) = (a.to_vec(), b.to_vec());
    let scale = va.iter().map(|x| x.abs()).fold(0.0, f64::max).max(1e-300);
    va.iter()
        .zip(&vb)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
        / scale
}

/// The periodic steady state at `op` over `cycles` mesh cycles.
///
/// Linear models (no contact loss) whose per-tooth excitation, if any, is a
/// sine undulation use the exact one-cycle propagator of
/// [`super::propagator::CycleTable`]; the others, and
/// [`periodic_steady_state_rk4`], integrate RK4 step by step over the period.
/// Both use the same grid and the same RK4 discretisation.
pub fn periodic_steady_state(
    system: &GearSystem,
    op: OperatingPoint,
    cycles: u64,
    settings: &SolverSettings,
    method: Method,
) -> Result<PeriodicSolution> {
    check_operating_point(system, op, method)?;
    let omega = rpm_to_rad_per_s(op.speed_rpm);
    let Some(table) = CycleTable::build(system, omega, op.torque_nm, settings.steps_per_cycle)
    else {
        return periodic_steady_state_rk4(system, op, cycles, settings, method);
    };
    let map = PeriodMap::new(&table, cycles);
    let (initial, floquet_max, periods) = match method {
        Method::Shooting => {
            let (x0, rho) = map.shoot(&active_states(system.model.is_six_dof()))?;
            (x0, rho, 1)
        }
        Method::Transient => transient(|s| map.period(s), settings)?,
    };
    let spectrum = map.spectrum(&initial, settings.max_harmonic);
    Ok(PeriodicSolution {
        cycles,
        mesh_frequency_hz: system.mesh.pair.mesh_frequency_hz(op.speed_rpm),
        initial_state: initial,
        spectrum,
        floquet_max,
        periods,
    })
}

fn check_operating_point(system: &GearSystem, op: OperatingPoint, method: Method) -> Result<()> {
    if op.speed_rpm.is_nan() || op.speed_rpm <= 0.0 {
        return Err(Error::invalid(
            "operating.speed_rpm",
            crate::error::compact(op.speed_rpm),
            "> 0 rpm for a steady state",
        ));
    }
    if method == Method::Shooting && system.contact_loss {
        return Err(Error::Unsupported(
            "shooting needs a linear model: analysis.contact_loss = true makes it \
             nonlinear; use the transient method"
                .into(),
        ));
    }
    Ok(())
}

/// The periodic steady state by RK4 step by step over the period (the
/// reference path, and the path of nonlinear models and measured per-tooth traces).
pub fn periodic_steady_state_rk4(
    system: &GearSystem,
    op: OperatingPoint,
    cycles: u64,
    settings: &SolverSettings,
    method: Method,
) -> Result<PeriodicSolution> {
    check_operating_point(system, op, method)?;
    let integ = PeriodIntegrator::new(system, op, cycles, settings.steps_per_cycle);
    let (initial, floquet_max, periods) = match method {
        Method::Shooting => {
            let (x0, rho) = shoot(&integ, system.model.is_six_dof())?;
            (x0, rho, 1)
        }
        Method::Transient => {
            let forced = [true];
            transient(
                |s| {
                    let mut cols = [*s];
                    integ.propagate(&mut cols, &forced);
                    *s = cols[0];
                },
                settings,
            )?
        }
    };
    let mut state = initial;
    let spectrum = integ.period_with_spectrum(&mut state, settings.max_harmonic);
    Ok(PeriodicSolution {
        cycles,
        mesh_frequency_hz: integ.mesh_frequency,
        initial_state: initial,
        spectrum,
        floquet_max,
        periods,
    })
}

/// Shooting: x0 = (I − Φ)⁻¹ p over the active states; reject if unstable.
fn shoot(integ: &PeriodIntegrator, six_dof: bool) -> Result<(State, f64)> {
    let active = active_states(six_dof);
    let n = active.len();
    let mut cols = vec![State::default(); n + 1];
    let mut forced = vec![false; n + 1];
    forced[n] = true;
    for (j, &idx) in active.iter().enumerate() {
        let mut v = [0.0; 2 * DOF];
        v[idx] = 1.0;
        cols[j] = State::from_vec(&v);
    }
    integ.propagate(&mut cols, &forced);
    let monodromy = DMatrix::from_fn(n, n, |r, c| cols[c].to_vec()[active[r]]);
    let particular = DVector::from_fn(n, |r, _| cols[n].to_vec()[active[r]]);
    fixed_point(monodromy, particular, &active)
}

/// The periodic initial state x0 = (I − Φ)⁻¹ p over the `active` states, from
/// the monodromy Φ and the particular (zero-start) period response p; with the
/// largest Floquet multiplier modulus. Rejects an unstable configuration.
pub(super) fn fixed_point(
    monodromy: DMatrix<f64>,
    particular: DVector<f64>,
    active: &[usize],
) -> Result<(State, f64)> {
    let n = active.len();
    if monodromy
        .iter()
        .chain(particular.iter())
        .any(|x| !x.is_finite())
    {
        return Err(diverged());
    }
    // A bounded Schur iteration (nalgebra's default has no limit).
    let rho = nalgebra::linalg::Schur::try_new(monodromy.clone(), f64::EPSILON, 1000 * n.max(1))
        .ok_or_else(|| {
            Error::Unsupported(
                "no periodic steady state: the Floquet multipliers did not converge".into(),
            )
        })?
        .complex_eigenvalues()
        .iter()
        .map(|z| z.norm())
        .fold(0.0, f64::max);
    if rho >= 1.0 {
        return Err(Error::Unsupported(format!(
            "no periodic steady state: the configuration is unstable (largest Floquet \
             multiplier |λ| = {} ≥ 1)",
            crate::error::compact(rho)
        )));
    }
    let lhs = DMatrix::identity(n, n) - monodromy;
    let x = lhs
        .lu()
        .solve(&particular)
        .ok_or_else(|| Error::Unsupported("singular I − Φ in the shooting solve".into()))?;
    let mut v = [0.0; 2 * DOF];
    for (r, &idx) in active.iter().enumerate() {
        v[idx] = x[r];
    }
    Ok((State::from_vec(&v), rho))
}

/// The error of an integration that left the finite numbers.
fn diverged() -> Error {
    Error::Unsupported(
        "no periodic steady state: the integration diverged (non-finite state)".into(),
    )
}

/// Transient: integrate periods until the period-start state repeats.
/// Returns the state, the last observed per-period contraction of the change,
/// and the number of periods integrated.
fn transient(
    mut period_map: impl FnMut(&mut State),
    settings: &SolverSettings,
) -> Result<(State, f64, usize)> {
    let mut cols = [State::default()];
    let norm = |s: &State| s.to_vec().iter().map(|x| x.abs()).fold(0.0, f64::max);
    let mut first_norm = 0.0;
    let mut prev_change = f64::INFINITY;
    let mut contraction: f64 = 0.0;
    for period in 1..=settings.max_periods {
        let before = cols[0];
        period_map(&mut cols[0]);
        let change = relative_change(&cols[0], &before);
        if cols[0].to_vec().iter().any(|x| !x.is_finite()) {
            return Err(diverged());
        }
        if period == 1 {
            first_norm = norm(&cols[0]);
        } else if norm(&cols[0]) > 1e6 * first_norm.max(1e-300) || !change.is_finite() {
            return Err(Error::Unsupported(format!(
                "no periodic steady state: the transient grows without bound \
                 (state ×{:.3e} after {period} periods)",
                norm(&cols[0]) / first_norm
            )));
        }
        if prev_change.is_finite() && prev_change > 0.0 {
            contraction = change / prev_change;
        }
        if change < settings.tolerance {
            return Ok((cols[0], contraction, period));
        }
        prev_change = change;
    }
    Err(Error::Unsupported(format!(
        "the transient did not settle within {} periods (relative change {prev_change:.3e})",
        settings.max_periods
    )))
}
