//! Building a [`ToothSurface`] from the `undulation.<pinion|gear>.*`
//! parameters (docs/model.md §4).

use std::f64::consts::PI;
use std::path::Path;

use super::rng::{draw_heights, draw_phases, PhaseDistribution};
use super::traces::{ToothTraces, COORDINATE_COLUMN, DEVIATION_COLUMN, TOOTH_COLUMN};
use super::{Coordinate, GearSide, ToothSurface};
use crate::config::ParamSet;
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
    pub fn from_params(p: &ParamSet, side: GearSide, pair: &GearPair) -> Result<Self> {
        let key = |k: &str| format!("undulation.{}.{k}", side.name());
        let teeth = side.teeth(pair);
        let amplitude = p.f64(&key("amplitude_um")) * 1e-6;
        let phase = p.f64(&key("phase_rad"));
        let coordinate_word = p.word(&key("coordinate"));
        let coordinate = Coordinate::from_word(coordinate_word)
            .ok_or_else(|| Error::invalid(key("coordinate"), coordinate_word, "arc | roll"))?;
        let wavenumber = 2.0 * PI * p.f64(&key("wavenumber_per_m"));
        let seed = || {
            let s = p.int(&key("seed"));
            u64::try_from(s).map_err(|_| Error::invalid(key("seed"), s, "an integer ≥ 0"))
        };
        let z = teeth as usize;
        match p.word(&key("kind")) {
            "smooth" => Ok(Self::smooth(side)),
            "sinusoidal" => {
                let n = p.int(&key("harmonic")) as f64;
                let kappa = 2.0 * PI * n / pair.base_pitch;
                Ok(Self::uniform_sine(
                    side,
                    teeth,
                    Coordinate::Roll,
                    amplitude,
                    kappa,
                    phase,
                ))
            }
            "periodic" => Ok(Self::uniform_sine(
                side, teeth, coordinate, amplitude, wavenumber, phase,
            )),
            "random_phase" => {
                let phases = match per_tooth_list(p, &key("phases_rad"), teeth)? {
                    Some(given) => given.to_vec(),
                    None => {
                        let word = p.word(&key("phase_distribution"));
                        let dist = PhaseDistribution::from_word(word).ok_or_else(|| {
                            Error::invalid(
                                key("phase_distribution"),
                                word,
                                "uniform | exponential | chi_square | poisson | rayleigh",
                            )
                        })?;
                        draw_phases(dist, seed()?, teeth)
                    }
                };
                Ok(Self::per_tooth_sine(
                    side,
                    coordinate,
                    wavenumber,
                    vec![amplitude; z],
                    phases,
                ))
            }
            "random_height" => {
                let name = key("heights_um");
                let heights = match per_tooth_list(p, &name, teeth)? {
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
                    None => draw_heights(amplitude, seed()?, teeth),
                };
                Ok(Self::per_tooth_sine(
                    side,
                    coordinate,
                    wavenumber,
                    heights,
                    vec![phase; z],
                ))
            }
            "measured" => {
                let name = key("trace_file");
                let path = p.word(&name);
                if path.is_empty() {
                    return Err(Error::invalid(
                        name,
                        "\"\" (no file)",
                        format!(
                            "the path of a CSV file with columns {TOOTH_COLUMN}, \
                             {COORDINATE_COLUMN}, {DEVIATION_COLUMN} (needed for kind measured)"
                        ),
                    ));
                }
                let traces = ToothTraces::from_csv_file(Path::new(path), teeth, &name)?;
                Ok(Self::measured(side, coordinate, traces))
            }
            other => Err(Error::invalid(
                key("kind"),
                other,
                "smooth | sinusoidal | periodic | random_phase | random_height | measured",
            )),
        }
    }
}

/// An explicit per-tooth list: `None` when empty, else exactly `teeth` values.
fn per_tooth_list<'a>(p: &'a ParamSet, name: &str, teeth: u32) -> Result<Option<&'a [f64]>> {
    let list = p.floats(name);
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
