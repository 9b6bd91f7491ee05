//! The harmonic table of one operating point (`gearnoise analyze`).

use serde::Serialize;

use crate::acoustics::{spl_at, SplLevels, TransferFunction};
use crate::config::{ParamSet, Params};
use crate::dynamics::lti::{Complex, LtiModel};
use crate::dynamics::{
    periodic_steady_state, Channel, Excitation, GearSystem, LtiDamping, Method, OperatingPoint,
    PeriodicSolution, SolverSettings,
};
use crate::error::Result;

/// A value per mesh-point direction: pinion/gear, X (line of action) / Y.
#[derive(Debug, Clone, Copy, Serialize, PartialEq)]
pub struct Quad {
    pub px: f64,
    pub py: f64,
    pub gx: f64,
    pub gy: f64,
}

/// One row of the harmonic table: single-sided peak amplitudes (docs/model.md §8).
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct HarmonicRow {
    /// Mesh harmonic n (for `harmonics`) — absent for order rows.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub n: Option<usize>,
    /// Pinion shaft order (for `orders`) — absent for harmonic rows.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub order: Option<f64>,
    pub frequency_hz: f64,
    /// Net surface displacement Δh, µm.
    pub dh_um: f64,
    /// Loaded static transmission error ε, µm.
    pub ste_um: f64,
    /// Dynamic transmission error ξ, µm.
    pub dte_um: f64,
    /// Mesh-point accelerations, m/s².
    pub accel_mps2: Quad,
    /// Bearing forces, N.
    pub bearing_force_n: Quad,
    /// Sound pressure levels L_px, L_py and the range of the unknown relative
    /// phase, dB re 20 µPa (docs/model.md §9). Absent for an order whose frequency
    /// the transfer-function file does not cover.
    pub spl_db: Option<SplLevels>,
}

/// The result of `analyze`: JSON keys are a public interface.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct AnalysisReport {
    /// `analysis.model`.
    pub model: String,
    pub mesh_frequency_hz: f64,
    /// Every parameter, flat by dotted name.
    pub inputs: serde_json::Value,
    /// Mesh harmonics 1..=`analysis.harmonics`.
    pub harmonics: Vec<HarmonicRow>,
    /// Every order of the excitation period up to the highest harmonic, when the
    /// excitation is not mesh-periodic (empty otherwise).
    pub orders: Vec<HarmonicRow>,
    /// Mesh cycles in the excitation period (1 or the hunting period).
    pub period_cycles: u64,
    /// Largest Floquet multiplier modulus of the period (from the monodromy
    /// matrix, whichever method found the steady state); None for the
    /// nonlinear contact-loss model, which has no monodromy matrix.
    pub floquet_multiplier: Option<f64>,
    /// With the transient method: the last observed per-period contraction of
    /// the change of the period-start state (a convergence measure, not a
    /// Floquet multiplier: it falls below it once round-off dominates).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub transient_contraction: Option<f64>,
}

/// One table row for harmonic m of the period. SPL coverage errors are
/// returned for mesh harmonics and give `spl_db: None` for other orders.
fn row(
    sol: &PeriodicSolution,
    gamma: &TransferFunction,
    m: usize,
    n: Option<usize>,
    order: Option<f64>,
) -> Result<HarmonicRow> {
    let c = &sol.spectrum.coeffs[m];
    let amp = |ch: Channel| c[ch as usize].norm();
    let frequency_hz = sol.mesh_frequency_hz * m as f64 / sol.cycles as f64;
    let spl = spl_at(
        gamma,
        frequency_hz,
        amp(Channel::AccelPx),
        amp(Channel::AccelPy),
    );
    let spl_db = match (spl, n) {
        (Ok(levels), _) => Some(levels),
        (Err(e), Some(_)) => return Err(e),
        (Err(_), None) => None,
    };
    Ok(HarmonicRow {
        n,
        order,
        frequency_hz,
        dh_um: amp(Channel::Dh) * 1e6,
        ste_um: amp(Channel::Ste) * 1e6,
        dte_um: amp(Channel::Dte) * 1e6,
        accel_mps2: Quad {
            px: amp(Channel::AccelPx),
            py: amp(Channel::AccelPy),
            gx: amp(Channel::AccelGx),
            gy: amp(Channel::AccelGy),
        },
        bearing_force_n: Quad {
            px: amp(Channel::BearingPx),
            py: amp(Channel::BearingPy),
            gx: amp(Channel::BearingGx),
            gy: amp(Channel::BearingGy),
        },
        spl_db,
    })
}

/// Mesh cycles of the excitation period of a system: 1 when both surfaces are
/// the same on every tooth, else the hunting period.
pub fn excitation_cycles(system: &GearSystem) -> u64 {
    let mesh = &system.mesh;
    if mesh.pinion_surface.is_uniform() && mesh.gear_surface.is_uniform() {
        1
    } else {
        mesh.pair.hunting_cycles()
    }
}

/// Steady state and harmonic table of an already built system.
pub fn analyze_system(
    system: &GearSystem,
    params: &ParamSet,
    method: Method,
) -> Result<AnalysisReport> {
    analyze_typed(system, params, &params.typed(), method)
}

/// [`analyze_system`] with the typed form of `params` already converted.
fn analyze_typed(
    system: &GearSystem,
    params: &ParamSet,
    typed: &Params,
    method: Method,
) -> Result<AnalysisReport> {
    let harmonics = typed.analysis.harmonics as usize;
    let cycles = excitation_cycles(system);
    let op = OperatingPoint {
        speed_rpm: typed.operating.speed_rpm,
        torque_nm: typed.operating.torque_nm,
    };
    let steps = typed.analysis.steps_per_cycle as usize;
    if 2 * harmonics >= steps {
        return Err(crate::error::Error::invalid(
            "analysis.harmonics",
            harmonics,
            format!(
                "fewer than half of analysis.steps_per_cycle = {steps} (the resolution of one mesh cycle)"
            ),
        ));
    }
    // Steps that resolve the highest natural frequency (a bound on the work).
    let cycle_s = 1.0 / system.mesh.pair.mesh_frequency_hz(op.speed_rpm);
    let steps = crate::dynamics::stability::steps_per_cycle(system, cycle_s, steps)?;
    let settings = SolverSettings::new(steps, harmonics, cycles);
    let gamma = TransferFunction::from_params(&typed.acoustics)?;
    let method = if system.contact_loss {
        Method::Transient // contact loss makes the model nonlinear: no monodromy
    } else {
        method
    };
    let mut sol = periodic_steady_state(system, op, cycles, &settings, method)?;
    let (floquet_multiplier, transient_contraction) = match method {
        Method::Shooting => (Some(sol.floquet_max), None),
        Method::Transient if system.contact_loss => (None, Some(sol.floquet_max)),
        Method::Transient => {
            let shot = periodic_steady_state(system, op, cycles, &settings, Method::Shooting)?;
            (Some(shot.floquet_max), Some(sol.floquet_max))
        }
    };
    if let (true, LtiDamping::Modal { .. }) = (system.model.is_lti(), system.lti_damping) {
        apply_modal_frequency_response(system, &mut sol);
    }
    let c = cycles as usize;
    let zp = f64::from(system.mesh.pair.spec.pinion.teeth);
    Ok(AnalysisReport {
        model: system.model.name().to_string(),
        mesh_frequency_hz: sol.mesh_frequency_hz,
        inputs: params.to_json(),
        harmonics: (1..=harmonics)
            .map(|n| row(&sol, &gamma, n * c, Some(n), None))
            .collect::<Result<_>>()?,
        orders: if c > 1 {
            (1..=harmonics * c)
                .map(|m| row(&sol, &gamma, m, None, Some(m as f64 * zp / c as f64)))
                .collect::<Result<_>>()?
        } else {
            Vec::new()
        },
        period_cycles: cycles,
        floquet_multiplier,
        transient_contraction,
    })
}

/// Replace the dynamic channels of an LTI solution by the frequency response
/// with modal damping (docs/model.md §7), driven by the excitation harmonics of the
/// same period. (The time integration uses physical damping.)
fn apply_modal_frequency_response(system: &GearSystem, sol: &mut PeriodicSolution) {
    let model = LtiModel::new(system, system.model.is_six_dof());
    let omega_period = 2.0 * std::f64::consts::PI * sol.mesh_frequency_hz / sol.cycles as f64;
    for (m, row) in sol.spectrum.coeffs.iter_mut().enumerate().skip(1) {
        let drive = match system.excitation {
            Excitation::Undulation => row[Channel::Dh as usize],
            Excitation::Ste => row[Channel::Ste as usize],
        };
        let r = model.response(m as f64 * omega_period, drive);
        let zero = Complex::new(0.0, 0.0);
        let b = r.bearing_forces;
        row[Channel::Dte as usize] = r.dte;
        row[Channel::MeshForce as usize] = r.mesh_force;
        row[Channel::AccelPx as usize] = r.accel_px;
        row[Channel::AccelGx as usize] = r.accel_gx;
        row[Channel::AccelPy as usize] = r.accel_py.unwrap_or(zero);
        row[Channel::AccelGy as usize] = r.accel_gy.unwrap_or(zero);
        row[Channel::BearingPx as usize] = b.as_ref().map_or(zero, |f| f.px);
        row[Channel::BearingPy as usize] = b.as_ref().map_or(zero, |f| f.py);
        row[Channel::BearingGx as usize] = b.as_ref().map_or(zero, |f| f.gx);
        row[Channel::BearingGy as usize] = b.as_ref().map_or(zero, |f| f.gy);
    }
}

/// Build the system from `params` and analyze its operating point.
pub fn analyze(params: &ParamSet, method: Method) -> Result<AnalysisReport> {
    let typed = params.typed();
    let system = GearSystem::from_params(&typed)?;
    analyze_typed(&system, params, &typed, method)
}
