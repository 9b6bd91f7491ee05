//! The table of every public parameter: name, type, default, unit, accepted range.
//!
//! This table is the single source of truth: `docs/parameters.md` and
//! `launch-configs/nasa_glenn.yaml` are generated from it (`gearnoise params`)
//! and a test checks that the committed files match.

/// The type and accepted range of one parameter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Kind {
    /// Integer in `[min, max]`.
    Int { min: i64, max: i64 },
    /// Finite real in `[min, max]` (or `(min, max]` when `min_open`).
    Float { min: f64, max: f64, min_open: bool },
    /// One of a fixed set of words.
    Choice(&'static [&'static str]),
    /// A list of finite reals (possibly empty).
    FloatList,
    /// A list of words, each from a fixed set (possibly empty).
    ChoiceList(&'static [&'static str]),
    /// A file path; empty means "none".
    Path,
    /// `true` or `false`.
    Bool,
    /// Free text (a name), at most 256 characters, no control characters.
    Text,
}

/// A default value of a parameter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DefaultValue {
    Int(i64),
    Float(f64),
    Word(&'static str),
    EmptyList,
    Bool(bool),
}

/// One public parameter.
#[derive(Debug, Clone, Copy)]
pub struct ParamSpec {
    /// Dotted name, e.g. `gear.module_mm`.
    pub name: &'static str,
    /// Unit as printed in the docs (`-` for dimensionless).
    pub unit: &'static str,
    pub kind: Kind,
    pub default: DefaultValue,
    /// One-line description.
    pub doc: &'static str,
}

const fn float(min: f64, max: f64) -> Kind {
    Kind::Float {
        min,
        max,
        min_open: false,
    }
}

const fn positive(max: f64) -> Kind {
    Kind::Float {
        min: 0.0,
        max,
        min_open: true,
    }
}

const fn p(
    name: &'static str,
    unit: &'static str,
    kind: Kind,
    default: DefaultValue,
    doc: &'static str,
) -> ParamSpec {
    ParamSpec {
        name,
        unit,
        kind,
        default,
        doc,
    }
}

use super::typed::choice::{
    AccelUnit, Compression, Coordinate, Damping, Excitation, FreezeTarget, FrictionModel,
    Integrator, Interpolation, MeasuredType, ModelKind, PhaseDistribution, PredictedField,
    StiffnessModel, UndulationKind,
};
use DefaultValue::{EmptyList, Float as F, Int as I, Word as W};

/// Undulation kinds (docs/model.md §4).
pub const UNDULATION_KINDS: &[&str] = UndulationKind::WORDS;
/// Random phase distributions (docs/model.md §4).
pub const PHASE_DISTRIBUTIONS: &[&str] = PhaseDistribution::WORDS;

macro_rules! undulation_params {
    ($gear:literal) => {
        [
            p(concat!("undulation.", $gear, ".kind"), "-", Kind::Choice(UNDULATION_KINDS), W("smooth"),
              "surface undulation kind (docs/model.md §4)"),
            p(concat!("undulation.", $gear, ".amplitude_um"), "µm", float(0.0, 1000.0), F(1.0),
              "undulation amplitude H (mean height for random_height)"),
            p(concat!("undulation.", $gear, ".harmonic"), "-", Kind::Int { min: 1, max: 1000 }, I(1),
              "mesh harmonic N of a sinusoidal undulation (κ = 2πN/p_b, roll coordinate)"),
            p(concat!("undulation.", $gear, ".wavenumber_per_m"), "1/m", float(0.0, 1.0e7), F(800.0),
              "κ/2π in cycles per metre (periodic, random_phase, random_height)"),
            p(concat!("undulation.", $gear, ".coordinate"), "-", Kind::Choice(Coordinate::WORDS), W("arc"),
              "profile coordinate ζ: involute arc s from the base circle, or roll distance u − u_A"),
            p(concat!("undulation.", $gear, ".phase_rad"), "rad", float(-1000.0, 1000.0), F(0.5),
              "phase φ of the undulation (sinusoidal, periodic, random_height)"),
            p(concat!("undulation.", $gear, ".phase_distribution"), "-", Kind::Choice(PHASE_DISTRIBUTIONS),
              W("uniform"), "distribution of the per-tooth phases of random_phase"),
            p(concat!("undulation.", $gear, ".seed"), "-", Kind::Int { min: 0, max: 9_007_199_254_740_991 }, I(1),
              "seed of the portable random generator (random_phase, random_height)"),
            p(concat!("undulation.", $gear, ".phases_rad"), "rad", Kind::FloatList, EmptyList,
              "explicit per-tooth phases (one per tooth; empty = drawn from the seed)"),
            p(concat!("undulation.", $gear, ".heights_um"), "µm", Kind::FloatList, EmptyList,
              "explicit per-tooth heights of random_height (one per tooth; empty = drawn from the seed)"),
            p(concat!("undulation.", $gear, ".trace_file"), "path", Kind::Path, W(""),
              "CSV of measured traces (tooth, coordinate_mm, deviation_um) for kind measured"),
        ]
    };
}

const PINION_UNDULATION: [ParamSpec; 11] = undulation_params!("pinion");
const GEAR_UNDULATION: [ParamSpec; 11] = undulation_params!("gear");

/// Gear, inertia, bearing, mesh and friction parameters.
const HEAD: &[ParamSpec] = &[
    p("gear.pinion.teeth", "-", Kind::Int { min: 10, max: 1000 }, I(28), "number of pinion teeth z_p"),
    p("gear.gear.teeth", "-", Kind::Int { min: 10, max: 1000 }, I(28), "number of gear teeth z_g"),
    p("gear.module_mm", "mm", positive(100.0), F(3.175), "module m"),
    p("gear.pressure_angle_deg", "deg", float(10.0, 35.0), F(20.0), "standard pressure angle α"),
    p("gear.center_distance_mm", "mm", positive(10000.0), F(88.9), "operating centre distance a"),
    p("gear.face_width_mm", "mm", positive(1000.0), F(6.35), "face width b"),
    p("gear.pinion.outside_diameter_mm", "mm", positive(20000.0), F(94.95), "pinion outside (tip) diameter"),
    p("gear.gear.outside_diameter_mm", "mm", positive(20000.0), F(94.95), "gear outside (tip) diameter"),
    p("gear.pinion.root_diameter_mm", "mm", positive(20000.0), F(79.73), "pinion root diameter"),
    p("gear.gear.root_diameter_mm", "mm", positive(20000.0), F(79.73), "gear root diameter"),
    p("gear.youngs_modulus_gpa", "GPa", positive(1000.0), F(206.9), "Young's modulus E of both gears"),
    p("gear.poisson_ratio", "-", float(0.0, 0.49), F(0.3), "Poisson's ratio ν of both gears"),
    p("gear.tip_relief.start_roll_angle_deg", "deg", float(0.0, 90.0), F(25.0),
      "roll angle where linear tip relief starts (same on both gears)"),
    p("gear.tip_relief.amount_um", "µm", float(0.0, 1000.0), F(0.0), "tip relief at the tip (0 = none)"),
    p("inertia.pinion.mass_kg", "kg", positive(1.0e5), F(0.32), "pinion mass m_p"),
    p("inertia.pinion.polar_inertia_kg_m2", "kg·m²", positive(1.0e4), F(3.71e-4), "pinion polar inertia J_p"),
    p("inertia.gear.mass_kg", "kg", positive(1.0e5), F(0.32), "gear mass m_g"),
    p("inertia.gear.polar_inertia_kg_m2", "kg·m²", positive(1.0e4), F(3.71e-4), "gear polar inertia J_g"),
    p("bearings.pinion.kx_mn_per_m", "MN/m", positive(1.0e6), F(23.0), "pinion bearing stiffness along the line of action"),
    p("bearings.pinion.ky_mn_per_m", "MN/m", positive(1.0e6), F(11.5), "pinion bearing stiffness off the line of action"),
    p("bearings.gear.kx_mn_per_m", "MN/m", positive(1.0e6), F(6.9), "gear bearing stiffness along the line of action"),
    p("bearings.gear.ky_mn_per_m", "MN/m", positive(1.0e6), F(6.9), "gear bearing stiffness off the line of action"),
    p("bearings.damping_ratio", "-", float(0.0, 2.0), F(0.05), "bearing damping ratio ζ_b (c = 2ζ_b√(km))"),
    p("mesh.stiffness.model", "-", Kind::Choice(StiffnessModel::WORDS), W("simplified"),
      "source of the pair stiffness k_pair(ū) (docs/model.md §3)"),
    p("mesh.stiffness.mean_mn_per_m", "MN/m", positive(1.0e5), F(64.2), "mean mesh stiffness k̄ of the simplified model"),
    p("mesh.stiffness.double_to_single_ratio", "-", float(1.0, 4.0), F(1.5), "r = k_H/k_L of the simplified model"),
    p("mesh.stiffness.ramp_width", "mesh cycles", positive(0.5), F(0.02),
      "transition width w of the simplified model (< (σ−1)/2)"),
    p("mesh.stiffness.table_file", "path", Kind::Path, W(""),
      "CSV stiffness table: roll_position or roll_angle_deg, stiffness_n_per_m, optional torque_nm"),
    p("mesh.damping_ratio", "-", float(0.0, 2.0), F(0.05), "mean mesh damping ratio ζ_m"),
    p("friction.model", "-", Kind::Choice(FrictionModel::WORDS),
      W("coulomb"), "sliding friction model (docs/model.md §5)"),
    p("friction.mu0", "-", float(0.0, 1.0), F(0.04), "Coulomb coefficient μ0 (also μ_avg of smoothed_coulomb)"),
    p("friction.viscosity_mpa_s", "mPa·s", positive(1.0e5), F(15.0), "lubricant dynamic viscosity η"),
    p("friction.roughness_um", "µm", float(0.0, 1.1), F(0.4), "average surface roughness H_avg"),
    p("friction.smoothing_per_m", "1/m", positive(1.0e9), F(2000.0), "regularising factor ψ of smoothed_coulomb"),
];

/// Excitation, operating point and acoustics parameters.
const TAIL: &[ParamSpec] = &[
    p("excitation", "-", Kind::Choice(Excitation::WORDS), W("undulation"),
      "dynamic excitation: per-pair Δh_i(t), or the static transmission error ε(t)"),
    p("operating.speed_rpm", "rpm", float(0.0, 100000.0), F(4875.0), "pinion speed"),
    p("operating.torque_nm", "N·m", float(0.0, 100000.0), F(22.6), "pinion torque T_p"),
    p("acoustics.gamma_x_pa_per_g", "Pa/g", float(0.0, 1.0e6), F(0.4), "constant transfer function Γ_x (line of action)"),
    p("acoustics.gamma_y_pa_per_g", "Pa/g", float(0.0, 1.0e6), F(0.2), "constant transfer function Γ_y (off line of action)"),
    p("acoustics.transfer_function_file", "path", Kind::Path, W(""),
      "CSV of Γ(f): frequency_hz, magnitude_pa_per_g or magnitude_db (+ _x/_y), optional phase_deg"),
];

/// Analysis options of the dynamic models (docs/model.md §6–§9).
const ANALYSIS: &[ParamSpec] = &[
    p(
        "analysis.model",
        "-",
        Kind::Choice(ModelKind::WORDS),
        W("6dof-ltv"),
        "dynamic model (docs/model.md §6–§7)",
    ),
    p(
        "analysis.freeze",
        "-",
        Kind::ChoiceList(FreezeTarget::WORDS),
        EmptyList,
        "time-varying parameters held at their mesh-cycle mean in the LTV models",
    ),
    p(
        "analysis.contact_loss",
        "-",
        Kind::Bool,
        DefaultValue::Bool(false),
        "allow tooth separation (N_i ≥ 0); the model is then nonlinear",
    ),
    p(
        "analysis.damping",
        "-",
        Kind::Choice(Damping::WORDS),
        W("physical"),
        "damping: physical (bearing and mesh dampers) or modal (constant C from the mean-stiffness modes, thesis eq. 29; LTI and LTV)",
    ),
    p(
        "analysis.modal_damping_ratio",
        "-",
        float(0.0, 2.0),
        F(0.05),
        "ζ_r of every mode when analysis.damping = modal",
    ),
    p(
        "analysis.harmonics",
        "-",
        Kind::Int { min: 1, max: 200 },
        I(5),
        "number of mesh harmonics reported",
    ),
    p(
        "analysis.steps_per_cycle",
        "-",
        Kind::Int {
            min: 16,
            max: 65536,
        },
        I(256),
        "integration steps per mesh cycle (besides the event times the integrator steps onto)",
    ),
    p(
        "analysis.integrator",
        "-",
        Kind::Choice(Integrator::WORDS),
        W("taylor"),
        "transient integrator: taylor (Taylor-series steps of order 20 on the event segments where the model's coefficients are linear between events: simplified stiffness, coulomb or no friction, smooth or sinusoidal roll-coordinate flanks, physical damping, no contact loss, no freeze; rk4 elsewhere) or rk4 (the RK4 paths only, steps set by analysis.steps_per_cycle and analysis.max_step_us)",
    ),
    p(
        "analysis.max_step_us",
        "µs",
        float(0.1, 1000.0),
        F(5.0),
        "longest integration step of the transient model (node, replay, demo): sets the accuracy at low speed; longer is faster and less accurate",
    ),
];

/// The virtual-sensor node's block loop and input handling (also used by
/// `demo` and `replay`, so that they run exactly what the node runs).
const NODE: &[ParamSpec] = &[
    p("use_sim_time", "-", Kind::Bool, DefaultValue::Bool(false),
      "take time from /clock (rosgraph_msgs/msg/Clock) instead of the wall clock"),
    p("node.block_duration_ms", "ms", positive(1000.0), F(10.0),
      "model time advanced per computed block"),
    p("node.sample_rate_hz", "Hz", float(1000.0, 1.0e6), F(51_200.0),
      "output sample rate of VibrationBlock"),
    p("node.interpolation", "-", Kind::Choice(Interpolation::WORDS), W("hold"),
      "speed/torque between stamped input samples: held, or linearly interpolated"),
    p("node.input_timeout_s", "s", positive(60.0), F(0.5),
      "no speed input for longer than this: diagnostics STALE, outputs stop until input returns"),
    p("node.max_stamp_skew_s", "s", positive(3600.0), F(1.0),
      "inputs stamped further than this from the node clock are rejected (field header.stamp)"),
    p("node.harmonics_rate_hz", "Hz", positive(1000.0), F(10.0),
      "publish rate of HarmonicSpl"),
    p("node.order_revolutions", "rev", Kind::Int { min: 1, max: 1000 }, I(10),
      "pinion revolutions of the order-tracking window of HarmonicSpl"),
    p("node.max_speed_rpm", "rpm", positive(100_000.0), F(20_000.0),
      "highest accepted pinion speed input (speeds must be ≥ 0)"),
    p("node.min_torque_nm", "N·m", float(0.0, 100_000.0), F(0.0),
      "lowest accepted pinion torque input"),
    p("node.max_torque_nm", "N·m", positive(100_000.0), F(10_000.0),
      "highest accepted pinion torque input"),
    p("node.joint_name", "-", Kind::Text, W("pinion_shaft"),
      "joint of sensor_msgs/msg/JointState inputs that is the pinion shaft (velocity rad/s, effort N·m)"),
];

/// Recording of everything the node receives and publishes (rosbag2 MCAP).
const RECORD: &[ParamSpec] = &[
    p(
        "record.dir",
        "path",
        Kind::Path,
        W(""),
        "bag directory to record to (empty = no recording; `--record DIR` sets it)",
    ),
    p(
        "record.compression",
        "-",
        Kind::Choice(Compression::WORDS),
        W("zstd"),
        "chunk compression",
    ),
    p(
        "record.flush_interval_s",
        "s",
        positive(60.0),
        F(1.0),
        "chunks are closed and written at least this often: a crash loses at most this much",
    ),
    p(
        "record.split_size_mb",
        "MB",
        float(0.0, 1.0e6),
        F(0.0),
        "start a new .mcap file after this many MB (0 = never)",
    ),
    p(
        "record.split_duration_s",
        "s",
        float(0.0, 1.0e7),
        F(0.0),
        "start a new .mcap file after this much log time (0 = never)",
    ),
];

/// The live view: a Foxglove WebSocket server beside the node (docs/live-view.md).
const LIVE: &[ParamSpec] = &[
    p(
        "live.enabled",
        "-",
        Kind::Bool,
        DefaultValue::Bool(false),
        "serve the recorded topics to Foxglove over WebSocket (`--live [ADDR:]PORT` sets it)",
    ),
    p(
        "live.address",
        "-",
        Kind::Text,
        W("127.0.0.1"),
        "address the live view listens on (an IP address or host name; loopback = nothing exposed beyond the machine, any other is warned about)",
    ),
    p(
        "live.port",
        "-",
        Kind::Int { min: 1, max: 65535 },
        I(8765),
        "TCP port of the live view (ws://live.address:live.port)",
    ),
];

/// Message types a measured stream of the live comparison may have.
pub const MEASURED_TYPES: &[&str] = MeasuredType::WORDS;

/// The node's live comparison with a measured accelerometer topic (as
/// `gearnoise compare` on a recording; docs/node.md).
const COMPARE: &[ParamSpec] = &[
    p("compare.measured_topic", "-", Kind::Text, W(""),
      "measured accelerometer topic to compare with the prediction on /gearnoise/harmonic_comparison (empty = no comparison)"),
    p("compare.measured_type", "-", Kind::Choice(MEASURED_TYPES), W("sensor_msgs/msg/Imu"),
      "message type of compare.measured_topic"),
    p("compare.measured_field", "-", Kind::Text, W("linear_acceleration.x"),
      "numeric field of the measured messages (dotted path; a scalar = one sample per message, an array = a block)"),
    p("compare.unit", "-", Kind::Choice(AccelUnit::WORDS), W("m/s2"),
      "unit of the measured values"),
    p("compare.sensitivity", "-", positive(1.0e6), F(1.0),
      "measured values per compare.unit (e.g. 0.1 for 100 mV/g recorded in V)"),
    p("compare.sample_rate_hz", "Hz", float(0.0, 1.0e7), F(0.0),
      "sample rate of measured blocks without a sample_rate_hz field, e.g. Float64MultiArray (0 = from the message)"),
    p("compare.delay_s", "s", float(-10.0, 10.0), F(0.0),
      "delay removed from the measured stream before comparing (positive = measured later)"),
    p("compare.predicted_field", "-", Kind::Choice(PredictedField::WORDS), W("accel_px"),
      "predicted acceleration compared with the measured stream"),
];

/// Every public parameter, in documentation order.
pub fn all() -> impl Iterator<Item = &'static ParamSpec> {
    HEAD.iter()
        .chain(PINION_UNDULATION.iter())
        .chain(GEAR_UNDULATION.iter())
        .chain(TAIL.iter())
        .chain(ANALYSIS.iter())
        .chain(NODE.iter())
        .chain(RECORD.iter())
        .chain(COMPARE.iter())
        .chain(LIVE.iter())
}

/// Look a parameter up by its dotted name.
pub fn find(name: &str) -> Option<&'static ParamSpec> {
    all().find(|s| s.name == name)
}

/// The accepted range of a parameter, as shown in errors and docs.
pub fn accepted(kind: &Kind) -> String {
    match kind {
        Kind::Int { min, max } => format!("an integer in [{min}, {max}]"),
        Kind::Float { min, max, min_open } => {
            format!(
                "a number in {}{}, {}]",
                if *min_open { "(" } else { "[" },
                crate::error::compact(*min),
                crate::error::compact(*max)
            )
        }
        Kind::Choice(words) => format!("one of {}", words.join(" | ")),
        Kind::FloatList => "a list of numbers, e.g. [0.1, 0.2]".to_string(),
        Kind::ChoiceList(words) => format!("a list of {}", words.join(" | ")),
        Kind::Path => "a file path (empty = none)".to_string(),
        Kind::Bool => "true | false".to_string(),
        Kind::Text => "a name of at most 256 printable characters".to_string(),
    }
}

/// Short human names of the numeric parameters (every one can be a sweep axis),
/// for plot axes and titles; the undulation ones are in [`UNDULATION_LABELS`].
const LABELS: &[(&str, &str)] = &[
    ("gear.pinion.teeth", "pinion teeth z_p"),
    ("gear.gear.teeth", "gear teeth z_g"),
    ("gear.module_mm", "module m"),
    ("gear.pressure_angle_deg", "pressure angle α"),
    ("gear.center_distance_mm", "centre distance a"),
    ("gear.face_width_mm", "face width b"),
    ("gear.pinion.outside_diameter_mm", "pinion tip diameter"),
    ("gear.gear.outside_diameter_mm", "gear tip diameter"),
    ("gear.pinion.root_diameter_mm", "pinion root diameter"),
    ("gear.gear.root_diameter_mm", "gear root diameter"),
    ("gear.youngs_modulus_gpa", "Young's modulus E"),
    ("gear.poisson_ratio", "Poisson's ratio ν"),
    (
        "gear.tip_relief.start_roll_angle_deg",
        "tip relief start roll angle",
    ),
    ("gear.tip_relief.amount_um", "tip relief"),
    ("inertia.pinion.mass_kg", "pinion mass m_p"),
    (
        "inertia.pinion.polar_inertia_kg_m2",
        "pinion polar inertia J_p",
    ),
    ("inertia.gear.mass_kg", "gear mass m_g"),
    ("inertia.gear.polar_inertia_kg_m2", "gear polar inertia J_g"),
    (
        "bearings.pinion.kx_mn_per_m",
        "pinion bearing stiffness k_x",
    ),
    (
        "bearings.pinion.ky_mn_per_m",
        "pinion bearing stiffness k_y",
    ),
    ("bearings.gear.kx_mn_per_m", "gear bearing stiffness k_x"),
    ("bearings.gear.ky_mn_per_m", "gear bearing stiffness k_y"),
    ("bearings.damping_ratio", "bearing damping ratio ζ_b"),
    ("mesh.stiffness.mean_mn_per_m", "mean mesh stiffness k̄"),
    (
        "mesh.stiffness.double_to_single_ratio",
        "stiffness ratio k_H/k_L",
    ),
    ("mesh.stiffness.ramp_width", "stiffness transition width w"),
    ("mesh.damping_ratio", "mesh damping ratio ζ_m"),
    ("friction.mu0", "friction coefficient μ0"),
    ("friction.viscosity_mpa_s", "lubricant viscosity η"),
    ("friction.roughness_um", "surface roughness H_avg"),
    ("friction.smoothing_per_m", "friction smoothing ψ"),
    ("operating.speed_rpm", "pinion speed"),
    ("operating.torque_nm", "pinion torque"),
    ("acoustics.gamma_x_pa_per_g", "transfer function Γ_x"),
    ("acoustics.gamma_y_pa_per_g", "transfer function Γ_y"),
    ("analysis.modal_damping_ratio", "modal damping ratio ζ_r"),
    ("analysis.harmonics", "mesh harmonics reported"),
    ("analysis.steps_per_cycle", "steps per mesh cycle"),
    ("analysis.max_step_us", "longest integration step"),
    ("node.block_duration_ms", "block duration"),
    ("node.sample_rate_hz", "output sample rate"),
    ("node.input_timeout_s", "input timeout"),
    ("node.max_stamp_skew_s", "largest stamp skew"),
    ("node.harmonics_rate_hz", "harmonics publish rate"),
    ("node.order_revolutions", "order-tracking window"),
    ("node.max_speed_rpm", "highest accepted speed"),
    ("node.min_torque_nm", "lowest accepted torque"),
    ("node.max_torque_nm", "highest accepted torque"),
    ("record.flush_interval_s", "flush interval"),
    ("record.split_size_mb", "split size"),
    ("record.split_duration_s", "split duration"),
    ("compare.sensitivity", "measured sensitivity"),
    ("compare.sample_rate_hz", "measured sample rate"),
    ("compare.delay_s", "measured delay"),
];

/// Human names of the numeric `undulation.<gear>.*` parameters, after the gear's name.
const UNDULATION_LABELS: &[(&str, &str)] = &[
    ("amplitude_um", "undulation amplitude H"),
    ("harmonic", "undulation harmonic N"),
    ("wavenumber_per_m", "undulation wavenumber κ/2π"),
    ("phase_rad", "undulation phase φ"),
    ("seed", "undulation seed"),
];

/// The short human name of a parameter for plot axes and titles, e.g.
/// "pinion speed" for `operating.speed_rpm`; `None` for an unknown name or a
/// parameter without one (words, paths, lists).
pub fn human_name(name: &str) -> Option<String> {
    let found = |table: &[(&str, &'static str)], key: &str| {
        table.iter().find(|(k, _)| *k == key).map(|(_, v)| *v)
    };
    if let Some(label) = found(LABELS, name) {
        return Some(label.to_string());
    }
    let (gear, rest) = name.strip_prefix("undulation.")?.split_once('.')?;
    let label = found(UNDULATION_LABELS, rest)?;
    find(name).map(|_| format!("{gear} {label}"))
}

/// An axis label of a parameter: its human name and unit in brackets, e.g.
/// "pinion speed [rpm]" (no brackets when dimensionless; the dotted name when
/// it has no human name).
pub fn axis_label(name: &str) -> String {
    let text = human_name(name).unwrap_or_else(|| name.to_string());
    match find(name).map(|p| p.unit) {
        Some(unit) if unit != "-" => format!("{text} [{unit}]"),
        _ => text,
    }
}
