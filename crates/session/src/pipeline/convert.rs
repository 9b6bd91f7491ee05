//! Pipeline data ↔ ROS messages. Pure conversions shared by the node, the
//! recorder, replay and the demo.

use crate::messages::{
    HarmonicLevel as HarmonicLevelMsg, HarmonicSpl, Header, ShaftState, Time, VibrationBlock,
};
use crate::pipeline::{DriveSample, HarmonicReport, VibrationData};

/// Frame id of every gearnoise output (the gear pair's mesh).
pub const FRAME_ID: &str = "gear_mesh";

fn header(time_s: f64) -> Header {
    Header::new(Time::from_secs_f64(time_s), FRAME_ID)
}

/// A drive sample as the rig's `ShaftState`.
pub fn shaft_state(sample: &DriveSample) -> ShaftState {
    ShaftState {
        header: header(sample.time),
        speed_rpm: sample.speed_rpm,
        torque_nm: sample.torque_nm,
    }
}

/// A `ShaftState` as a drive sample (stamp in seconds).
pub fn drive_sample(msg: &ShaftState) -> DriveSample {
    DriveSample {
        time: msg.header.stamp.as_secs_f64(),
        speed_rpm: msg.speed_rpm,
        torque_nm: msg.torque_nm,
    }
}

/// A block of output samples as `VibrationBlock` (stamp = first sample).
pub fn vibration_block(b: &VibrationData) -> VibrationBlock {
    let [apx, apy, agx, agy] = b.accel.clone();
    let [fpx, fpy, fgx, fgy] = b.bearing_force.clone();
    VibrationBlock {
        header: header(b.start_time),
        sample_rate_hz: b.sample_rate_hz,
        mesh_phase: b.mesh_phase,
        speed_rpm: b.speed_rpm,
        torque_nm: b.torque_nm,
        accel_px: apx,
        accel_py: apy,
        accel_gx: agx,
        accel_gy: agy,
        bearing_force_px: fpx,
        bearing_force_py: fpy,
        bearing_force_gx: fgx,
        bearing_force_gy: fgy,
        dte_um: b.dte_um.clone(),
    }
}

/// Order-tracked levels as `HarmonicSpl` (stamp = window end). Levels without
/// a transfer function, or of zero pressure, are sent as −∞ dB.
pub fn harmonic_spl(r: &HarmonicReport) -> HarmonicSpl {
    HarmonicSpl {
        header: header(r.time),
        speed_rpm: r.speed_rpm,
        torque_nm: r.torque_nm,
        mesh_frequency_hz: r.mesh_frequency_hz,
        revolutions: r.revolutions as u32,
        harmonics: r
            .harmonics
            .iter()
            .map(|h| {
                let l = h.spl;
                let db = |f: fn(&crate::acoustics::SplLevels) -> f64| {
                    l.as_ref().map_or(f64::NEG_INFINITY, f)
                };
                HarmonicLevelMsg {
                    order: h.order as u32,
                    frequency_hz: h.frequency_hz,
                    spl_px_db: db(|l| l.x),
                    spl_py_db: db(|l| l.y),
                    spl_min_db: db(|l| l.min),
                    spl_max_db: db(|l| l.max),
                    accel_px: h.accel[0],
                    accel_py: h.accel[1],
                    accel_gx: h.accel[2],
                    accel_gy: h.accel[3],
                    bearing_force_px: h.bearing_force[0],
                    bearing_force_py: h.bearing_force[1],
                    bearing_force_gx: h.bearing_force[2],
                    bearing_force_gy: h.bearing_force[3],
                }
            })
            .collect(),
    }
}

/// The surface a `SurfaceProfile` message describes, validated exactly like the
/// `undulation.<gear>.*` parameters (same ranges, same per-tooth array lengths);
/// errors name the parameter, e.g. `undulation.pinion.phases_rad`.
pub fn surface_from_profile(
    base: &crate::config::ParamSet,
    msg: &crate::messages::SurfaceProfile,
) -> gearnoise_core::Result<crate::excitation::ToothSurface> {
    use crate::excitation::undulation::ToothTraces;
    use crate::excitation::{Coordinate, GearSide, ToothSurface};
    let side = match msg.gear {
        crate::messages::SurfaceProfile::PINION => GearSide::Pinion,
        crate::messages::SurfaceProfile::GEAR => GearSide::Gear,
        other => {
            return Err(crate::error::Error::invalid(
                "gear",
                other,
                "0 (pinion) or 1 (gear)",
            ))
        }
    };
    let g = side.name();
    let list = |v: &[f64]| {
        format!(
            "[{}]",
            v.iter()
                .map(|x| format!("{x:?}"))
                .collect::<Vec<_>>()
                .join(", ")
        )
    };
    let mut p = base.clone();
    for (key, value) in [
        ("kind", msg.kind.clone()),
        ("amplitude_um", format!("{:?}", msg.amplitude_um)),
        ("harmonic", msg.harmonic.to_string()),
        ("wavenumber_per_m", format!("{:?}", msg.wavenumber_per_m)),
        ("coordinate", msg.coordinate.clone()),
        ("phase_rad", format!("{:?}", msg.phase_rad)),
        ("phase_distribution", msg.phase_distribution.clone()),
        ("seed", msg.seed.to_string()),
        ("phases_rad", list(&msg.phases_rad)),
        ("heights_um", list(&msg.heights_um)),
    ] {
        p.apply_set(&format!("undulation.{g}.{key}={value}"))?;
    }
    let typed = p.typed();
    let pair = crate::gear::GearPair::from_params(&typed.gear)?;
    if msg.kind != "measured" {
        let surface = match side {
            GearSide::Pinion => &typed.undulation.pinion,
            GearSide::Gear => &typed.undulation.gear,
        };
        return ToothSurface::from_params(surface, side, &pair);
    }
    let teeth = match side {
        GearSide::Pinion => pair.spec.pinion.teeth,
        GearSide::Gear => pair.spec.gear.teeth,
    } as usize;
    let n = msg.trace_tooth.len();
    let param = format!("undulation.{g}.trace_file");
    if msg.trace_coordinate_mm.len() != n || msg.trace_deviation_um.len() != n {
        return Err(crate::error::Error::invalid(
            "trace_coordinate_mm/trace_deviation_um",
            format!(
                "{}/{} values",
                msg.trace_coordinate_mm.len(),
                msg.trace_deviation_um.len()
            ),
            format!("as many as trace_tooth ({n})"),
        ));
    }
    let mut per_tooth = vec![Vec::new(); teeth];
    for i in 0..n {
        let tooth = msg.trace_tooth[i] as usize;
        let slot = per_tooth.get_mut(tooth).ok_or_else(|| {
            crate::error::Error::invalid(
                "trace_tooth",
                tooth,
                format!("a tooth index in [0, {})", teeth),
            )
        })?;
        slot.push((
            msg.trace_coordinate_mm[i] * 1e-3,
            msg.trace_deviation_um[i] * 1e-6,
        ));
    }
    let traces = ToothTraces::new(&per_tooth, &param, "SurfaceProfile message")?;
    let coordinate = if msg.coordinate == "roll" {
        Coordinate::Roll
    } else {
        Coordinate::Arc
    };
    Ok(ToothSurface::measured(side, coordinate, traces))
}
