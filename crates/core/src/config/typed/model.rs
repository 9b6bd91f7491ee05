//! The model's parameter groups (`gear`, `inertia`, `bearings`, `mesh`,
//! `friction`, `undulation`, `operating`, `acoustics`, `analysis`), one struct
//! per group, fields named (and in the units) of the parameters in the registry.

use std::path::PathBuf;

use serde::Deserialize;

use super::choice::{
    Coordinate, Damping, FreezeTarget, FrictionModel, Integrator, ModelKind, PhaseDistribution,
    StiffnessModel, UndulationKind,
};
use super::optional_path;

/// `gear.*`: the gear pair (docs/model.md §1).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GearParams {
    pub pinion: BlankParams,
    pub gear: BlankParams,
    /// Module m, mm.
    pub module_mm: f64,
    /// Standard pressure angle α, degrees.
    pub pressure_angle_deg: f64,
    /// Operating centre distance a, mm.
    pub center_distance_mm: f64,
    /// Face width b, mm.
    pub face_width_mm: f64,
    /// Young's modulus E of both gears, GPa.
    pub youngs_modulus_gpa: f64,
    /// Poisson's ratio ν of both gears.
    pub poisson_ratio: f64,
    pub tip_relief: TipReliefParams,
}

/// `gear.<pinion|gear>.*`: one gear blank.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BlankParams {
    /// Number of teeth z.
    pub teeth: u32,
    /// Outside (tip) diameter, mm.
    pub outside_diameter_mm: f64,
    /// Root diameter, mm.
    pub root_diameter_mm: f64,
}

/// `gear.tip_relief.*`: linear tip relief, the same on both gears (docs/model.md §3).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TipReliefParams {
    /// Roll angle where the relief starts, degrees.
    pub start_roll_angle_deg: f64,
    /// Relief at the tip, µm (0 = none).
    pub amount_um: f64,
}

/// `inertia.*`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InertiaParams {
    pub pinion: BodyParams,
    pub gear: BodyParams,
}

/// `inertia.<pinion|gear>.*`: one rigid body.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodyParams {
    /// Mass m, kg.
    pub mass_kg: f64,
    /// Polar inertia J, kg·m².
    pub polar_inertia_kg_m2: f64,
}

/// `bearings.*` (docs/model.md §6).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BearingsParams {
    pub pinion: BearingParams,
    pub gear: BearingParams,
    /// Bearing damping ratio ζ_b (c = 2ζ_b√(km)).
    pub damping_ratio: f64,
}

/// `bearings.<pinion|gear>.*`: stiffness along and off the line of action.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BearingParams {
    /// Along the line of action (X), MN/m.
    pub kx_mn_per_m: f64,
    /// Off the line of action (Y), MN/m.
    pub ky_mn_per_m: f64,
}

/// `mesh.*` (docs/model.md §3, §6).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MeshParams {
    pub stiffness: StiffnessParams,
    /// Mean mesh damping ratio ζ_m.
    pub damping_ratio: f64,
}

/// `mesh.stiffness.*` (docs/model.md §3).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StiffnessParams {
    pub model: StiffnessModel,
    /// Mean mesh stiffness k̄ of the simplified model, MN/m.
    pub mean_mn_per_m: f64,
    /// r = k_H/k_L of the simplified model.
    pub double_to_single_ratio: f64,
    /// Transition width w of the simplified model, mesh cycles.
    pub ramp_width: f64,
    /// CSV stiffness table (`None`: no file).
    #[serde(deserialize_with = "optional_path")]
    pub table_file: Option<PathBuf>,
}

/// `friction.*` (docs/model.md §5).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrictionParams {
    pub model: FrictionModel,
    /// Coulomb coefficient μ0 (also μ_avg of smoothed_coulomb).
    pub mu0: f64,
    /// Lubricant dynamic viscosity η, mPa·s.
    pub viscosity_mpa_s: f64,
    /// Average surface roughness H_avg, µm.
    pub roughness_um: f64,
    /// Regularising factor ψ of smoothed_coulomb, 1/m.
    pub smoothing_per_m: f64,
}

/// `undulation.*`: the surface of each gear's teeth (docs/model.md §4).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UndulationParams {
    pub pinion: SurfaceParams,
    pub gear: SurfaceParams,
}

/// `undulation.<pinion|gear>.*` (docs/model.md §4).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SurfaceParams {
    pub kind: UndulationKind,
    /// Amplitude H (mean height for random_height), µm.
    pub amplitude_um: f64,
    /// Mesh harmonic N of a sinusoidal undulation.
    pub harmonic: u32,
    /// κ/2π, cycles per metre (periodic, random_phase, random_height).
    pub wavenumber_per_m: f64,
    pub coordinate: Coordinate,
    /// Phase φ, rad (sinusoidal, periodic, random_height).
    pub phase_rad: f64,
    pub phase_distribution: PhaseDistribution,
    /// Seed of the per-tooth draws.
    pub seed: u64,
    /// Per-tooth phases φ_j, rad (empty: drawn).
    pub phases_rad: Vec<f64>,
    /// Per-tooth heights H_j, µm (empty: drawn).
    pub heights_um: Vec<f64>,
    /// Per-tooth measured traces, CSV (`None`: no file).
    #[serde(deserialize_with = "optional_path")]
    pub trace_file: Option<PathBuf>,
}

/// `operating.*`: the steady operating point.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OperatingParams {
    /// Pinion speed, rpm.
    pub speed_rpm: f64,
    /// Pinion torque T_p, N·m.
    pub torque_nm: f64,
}

/// `acoustics.*` (docs/model.md §9).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AcousticsParams {
    /// Constant transfer function Γ_x (line of action), Pa/g.
    pub gamma_x_pa_per_g: f64,
    /// Constant transfer function Γ_y (off the line of action), Pa/g.
    pub gamma_y_pa_per_g: f64,
    /// CSV of Γ(f) (`None`: the constants).
    #[serde(deserialize_with = "optional_path")]
    pub transfer_function_file: Option<PathBuf>,
}

/// `analysis.*` (docs/model.md §6–§9).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AnalysisParams {
    pub model: ModelKind,
    /// Time-varying parameters held at their mesh-cycle mean.
    pub freeze: Vec<FreezeTarget>,
    /// Allow tooth separation (N_i ≥ 0).
    pub contact_loss: bool,
    pub damping: Damping,
    /// ζ_r of every mode when `damping` is modal.
    pub modal_damping_ratio: f64,
    /// Number of mesh harmonics reported.
    pub harmonics: u32,
    /// Integration steps per mesh cycle.
    pub steps_per_cycle: u32,
    /// Longest integration step of the transient model's RK4 paths, µs.
    pub max_step_us: f64,
    /// How the transient model advances.
    pub integrator: Integrator,
}
