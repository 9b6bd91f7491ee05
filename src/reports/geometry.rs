//! `gearnoise geometry`: the derived data an LDP user expects (docs/model.md §1–§4).

use serde::Serialize;

use crate::acoustics::spectrum::single_sided_spectrum;
use crate::config::ParamSet;
use crate::error::Result;
use crate::excitation::load_sharing::{effective_mesh_stiffness, ste_samples};
use crate::excitation::MeshModel;

/// A value for each gear of the pair.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct PerGear {
    pub pinion: f64,
    pub gear: f64,
}

/// Tooth counts of the pair (integers).
#[derive(Debug, Clone, Serialize, PartialEq, Eq)]
pub struct TeethPerGear {
    pub pinion: u32,
    pub gear: u32,
}

/// Roll angles (deg) at the characteristic points of one gear's active profile.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct RollAngles {
    /// Start of active profile.
    pub sap: f64,
    /// Lowest point of single tooth contact.
    pub lpstc: f64,
    /// Pitch point.
    pub pitch: f64,
    /// Highest point of single tooth contact.
    pub hpstc: f64,
    /// Tip (end of active profile).
    pub tip: f64,
}

/// Mesh stiffness summary.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct StiffnessSummary {
    /// `mesh.stiffness.model`.
    pub model: String,
    /// Mean mesh stiffness k̄ over a cycle, MN/m.
    pub mean_mn_per_m: f64,
    /// Peak amplitudes of Σk_i at mesh harmonics 1–5, divided by k̄.
    pub normalised_harmonics: Vec<f64>,
    /// Minimum and maximum of Σk_i over a cycle, MN/m.
    pub min_mn_per_m: f64,
    pub max_mn_per_m: f64,
    /// Mean tangent stiffness of the loaded pairs at the operating torque, MN/m.
    pub effective_mn_per_m: f64,
}

/// Static transmission error summary at the operating torque.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct SteSummary {
    pub torque_nm: f64,
    /// Mean ε, µm.
    pub mean_um: f64,
    /// Peak amplitudes of ε at mesh harmonics 1–5, µm.
    pub harmonics_um: Vec<f64>,
}

/// The whole `geometry` report. Lengths in mm, angles in degrees.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct GeometryReport {
    pub teeth: TeethPerGear,
    pub module_mm: f64,
    pub pitch_diameter_mm: PerGear,
    pub base_diameter_mm: PerGear,
    pub outside_diameter_mm: PerGear,
    pub root_diameter_mm: PerGear,
    pub operating_pressure_angle_deg: f64,
    /// T1T2, mm.
    pub line_of_action_mm: f64,
    pub base_pitch_mm: f64,
    pub contact_ratio: f64,
    /// Positions along the line of action from T1, mm.
    pub contact_start_mm: f64,
    pub pitch_point_mm: f64,
    pub contact_end_mm: f64,
    pub approach_length_mm: f64,
    pub recess_length_mm: f64,
    /// Approach length / total path of contact.
    pub approach_fraction: f64,
    /// Pinion diameters of the characteristic points, mm.
    pub sap_diameter_mm: f64,
    pub lpstc_diameter_mm: f64,
    pub hpstc_diameter_mm: f64,
    pub roll_angles_deg: RollAnglesPerGear,
    pub speed_rpm: f64,
    pub mesh_frequency_hz: f64,
    pub mesh_period_ms: f64,
    pub hunting_period_cycles: u64,
    pub mesh_stiffness: StiffnessSummary,
    pub static_transmission_error: SteSummary,
}

/// Roll angles of both gears.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct RollAnglesPerGear {
    pub pinion: RollAngles,
    pub gear: RollAngles,
}

/// Samples per mesh cycle for the stiffness and STE spectra.
const SAMPLES_PER_CYCLE: usize = 512;

/// Build the report for a parameter set.
pub fn geometry_report(p: &ParamSet) -> Result<GeometryReport> {
    let typed = p.typed();
    let model = MeshModel::from_params(&typed)?;
    let g = &model.pair;
    let mm = 1e3;
    let per = |a: f64, b: f64| PerGear {
        pinion: a * mm,
        gear: b * mm,
    };
    let (speed, torque) = (typed.operating.speed_rpm, typed.operating.torque_nm);
    let f_m = g.mesh_frequency_hz(speed);
    let points = [
        g.u_start,
        g.u_end - g.base_pitch,
        g.u_pitch,
        g.u_start + g.base_pitch,
        g.u_end,
    ];
    let pinion_roll = points.map(|u| g.pinion_roll_angle(u).to_degrees());
    // The gear's profile runs the other way along the path: its SAP meets the
    // pinion tip at u_E and its tip meets the pinion SAP at u_A.
    let gear_points = [
        g.u_end,
        g.u_start + g.base_pitch,
        g.u_pitch,
        g.u_end - g.base_pitch,
        g.u_start,
    ];
    let gear_roll = gear_points.map(|u| g.gear_roll_angle(u).to_degrees());
    let roll = |r: [f64; 5]| RollAngles {
        sap: r[0],
        lpstc: r[1],
        pitch: r[2],
        hpstc: r[3],
        tip: r[4],
    };

    let k: Vec<f64> = (0..SAMPLES_PER_CYCLE)
        .map(|i| {
            model
                .evaluate(i as f64 / SAMPLES_PER_CYCLE as f64, 0.0, torque)
                .total_stiffness()
        })
        .collect();
    let k_spec = single_sided_spectrum(&k);
    let k_mean = model.mean_stiffness;
    let cycles = if model.pinion_surface.is_uniform() && model.gear_surface.is_uniform() {
        1
    } else {
        g.hunting_cycles()
    };
    let ste = ste_samples(&model, torque, SAMPLES_PER_CYCLE, cycles);
    let ste_spec = single_sided_spectrum(&ste);
    let c = cycles as usize;

    Ok(GeometryReport {
        teeth: TeethPerGear {
            pinion: g.spec.pinion.teeth,
            gear: g.spec.gear.teeth,
        },
        module_mm: g.spec.module * mm,
        pitch_diameter_mm: per(2.0 * g.pitch_radius_p, 2.0 * g.pitch_radius_g),
        base_diameter_mm: per(2.0 * g.base_radius_p, 2.0 * g.base_radius_g),
        outside_diameter_mm: per(
            2.0 * g.spec.pinion.outside_radius,
            2.0 * g.spec.gear.outside_radius,
        ),
        root_diameter_mm: per(
            2.0 * g.spec.pinion.root_radius,
            2.0 * g.spec.gear.root_radius,
        ),
        operating_pressure_angle_deg: g.operating_pressure_angle.to_degrees(),
        line_of_action_mm: g.line_of_action * mm,
        base_pitch_mm: g.base_pitch * mm,
        contact_ratio: g.contact_ratio,
        contact_start_mm: g.u_start * mm,
        pitch_point_mm: g.u_pitch * mm,
        contact_end_mm: g.u_end * mm,
        approach_length_mm: g.approach_length() * mm,
        recess_length_mm: g.recess_length() * mm,
        approach_fraction: g.approach_length() / (g.u_end - g.u_start),
        sap_diameter_mm: g.sap_diameter() * mm,
        lpstc_diameter_mm: g.lpstc_diameter() * mm,
        hpstc_diameter_mm: g.hpstc_diameter() * mm,
        roll_angles_deg: RollAnglesPerGear {
            pinion: roll(pinion_roll),
            gear: roll(gear_roll),
        },
        speed_rpm: speed,
        mesh_frequency_hz: f_m,
        mesh_period_ms: if f_m > 0.0 { 1e3 / f_m } else { f64::INFINITY },
        hunting_period_cycles: g.hunting_cycles(),
        mesh_stiffness: StiffnessSummary {
            model: typed.mesh.stiffness.model.word().to_string(),
            mean_mn_per_m: k_mean * 1e-6,
            normalised_harmonics: (1..=5).map(|n| k_spec[n].norm() / k_mean).collect(),
            min_mn_per_m: k.iter().copied().fold(f64::INFINITY, f64::min) * 1e-6,
            max_mn_per_m: k.iter().copied().fold(0.0, f64::max) * 1e-6,
            effective_mn_per_m: effective_mesh_stiffness(&model, torque, SAMPLES_PER_CYCLE) * 1e-6,
        },
        static_transmission_error: SteSummary {
            torque_nm: torque,
            mean_um: ste_spec[0].re * 1e6,
            harmonics_um: (1..=5).map(|n| ste_spec[n * c].norm() * 1e6).collect(),
        },
    })
}
