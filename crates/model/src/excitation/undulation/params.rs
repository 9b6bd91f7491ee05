//! Building a [`ToothSurface`] from the `undulation.<pinion|gear>.*`
//! parameters (docs/model.md §4).

use std::f64::consts::PI;

use super::rng::{draw_heights, draw_phases};
use super::traces::{ToothTraces, COORDINATE_COLUMN, DEVIATION_COLUMN, TOOTH_COLUMN};
use super::{Coordinate, GearSide, ToothSurface};
use crate::config::choice::UndulationKind;
use crate::config::typed::SurfaceParams;
use crate::error::{Error, Result};
use crate::gear::GearPair;

impl ToothSurface {
    /// Build from the `undulation.<side>.*` parameters (docs/model.md §4):
    ///
    /// - `smooth`: H = 0.
    /// - `sinusoidal`: roll coordinate, κ = 2πN/p_b (N = `harmonic`), H =
    ///   `amplitude_um`, φ = `phase_rad`, the same on every tooth.
    /// - `periodic`: κ = 2π·`wavenumber_per_m`, `coordinate` (default arc), H, φ
    ///   the same on every tooth.
    /// - `random_phase`: as `periodic` but φ_j per tooth, from `phases_rad` (one
    ///   per tooth) or drawn from `phase_distribution` with `seed`.
    /// - `random_height`: as `periodic` but H_j per tooth, from `heights_um` (one
    ///   per tooth, ≥ 0) or drawn uniform on [0, 2H) with `seed`.
    /// - `measured`: per-tooth traces from the CSV `trace_file` along `coordinate`.
    pub fn from_params(s: &SurfaceParams, side: GearSide, pair: &GearPair) -> Result<Self> {
        let key = |k: &str| format!("undulation.{}.{k}", side.name());
        let teeth = side.teeth(pair);
        let amplitude = s.amplitude_um * 1e-6;
        let phase = s.phase_rad;
        let coordinate = Coordinate::from(s.coordinate);
        let wavenumber = 2.0 * PI * s.wavenumber_per_m;
        let z = teeth as usize;
        match s.kind {
            UndulationKind::Smooth => Ok(Self::smooth(side)),
            UndulationKind::Sinusoidal => {
                let kappa = 2.0 * PI * f64::from(s.harmonic) / pair.base_pitch;
                Ok(Self::uniform_sine(
                    side,
                    teeth,
                    Coordinate::Roll,
                    amplitude,
                    kappa,
                    phase,
                ))
            }
            UndulationKind::Periodic => Ok(Self::uniform_sine(
                side, teeth, coordinate, amplitude, wavenumber, phase,
            )),
            UndulationKind::RandomPhase => {
                let phases = match per_tooth_list(&s.phases_rad, &key("phases_rad"), teeth)? {
                    Some(given) => given.to_vec(),
                    None => draw_phases(s.phase_distribution.into(), s.seed, teeth),
                };
                Ok(Self::per_tooth_sine(
                    side,
                    coordinate,
                    wavenumber,
                    vec![amplitude; z],
                    phases,
                ))
            }
            UndulationKind::RandomHeight => {
                let name = key("heights_um");
                let heights = match per_tooth_list(&s.heights_um, &name, teeth)? {
                    Some(given) => {
                        if let Some((j, h)) = given.iter().enumerate().find(|(_, h)| **h < 0.0) {
                            return Err(Error::invalid(
                                name,
                                format!("{h} (tooth {j})"),
                                "heights ≥ 0 µm, one per tooth",
                            ));
                        }
                        given.iter().map(|h| h * 1e-6).collect()
                    }
                    None => draw_heights(amplitude, s.seed, teeth),
                };
                Ok(Self::per_tooth_sine(
                    side,
                    coordinate,
                    wavenumber,
                    heights,
                    vec![phase; z],
                ))
            }
            UndulationKind::Measured => {
                let name = key("trace_file");
                let Some(path) = &s.trace_file else {
                    return Err(Error::invalid(
                        name,
                        "\"\" (no file)",
                        format!(
                            "the path of a CSV file with columns {TOOTH_COLUMN}, \
                             {COORDINATE_COLUMN}, {DEVIATION_COLUMN} (needed for kind measured)"
                        ),
                    ));
                };
                let traces = ToothTraces::from_csv_file(path, teeth, &name)?;
                Ok(Self::measured(side, coordinate, traces))
            }
        }
    }
}

/// An explicit per-tooth list: `None` when empty, else exactly `teeth` values.
fn per_tooth_list<'a>(list: &'a [f64], name: &str, teeth: u32) -> Result<Option<&'a [f64]>> {
    match list.len() {
        0 => Ok(None),
        n if n == teeth as usize => Ok(Some(list)),
        n => Err(Error::invalid(
            name,
            format!("{n} values"),
            format!("exactly {teeth} values (one per tooth)"),
        )),
    }
}
