//! `gearnoise modes`: natural frequencies and mode shapes of the LTI models
//! (docs/model.md §7). JSON keys are documented in `docs/modes-json.md`.

use clap::Args;
use serde::Serialize;

use super::ConfigArgs;
use crate::dynamics::lti::{natural_frequencies, Modes, COORDINATES, COORDINATE_UNITS};
use crate::dynamics::GearSystem;

#[derive(Debug, Args)]
pub struct ModesArgs {
    #[command(flatten)]
    config: ConfigArgs,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

/// The `--json` document (see `docs/modes-json.md`).
#[derive(Debug, Serialize)]
struct ModesJson {
    coordinates: [&'static str; 6],
    coordinate_units: [&'static str; 6],
    lti_6dof_hz: [f64; 6],
    lti_1dof_hz: Vec<f64>,
    mode_shapes: [[f64; 6]; 6],
    mode_shape_units: [&'static str; 6],
    energy_fractions: [[f64; 6]; 6],
    dominant_coordinates: Vec<&'static str>,
    rigid_body_mode: usize,
    mesh_stiffness_n_per_m: f64,
    equivalent_mass_kg: f64,
}

pub fn run(args: &ModesArgs) -> anyhow::Result<()> {
    let params = args.config.load()?;
    let system = GearSystem::from_params(&params.typed())?;
    let modes = natural_frequencies(&system);
    if args.json {
        let doc = ModesJson {
            coordinates: COORDINATES,
            coordinate_units: COORDINATE_UNITS,
            lti_6dof_hz: modes.six_dof_hz,
            lti_1dof_hz: modes.one_dof_hz.clone(),
            mode_shapes: modes.mode_shapes,
            mode_shape_units: COORDINATE_UNITS.map(|u| {
                if u == "rad" {
                    "kg^-1/2 m^-1"
                } else {
                    "kg^-1/2"
                }
            }),
            energy_fractions: modes.energy_fractions,
            dominant_coordinates: (0..6)
                .map(|r| COORDINATES[modes.dominant_coordinate(r)])
                .collect(),
            rigid_body_mode: 0,
            mesh_stiffness_n_per_m: system.mesh.mean_stiffness,
            equivalent_mass_kg: system.mesh.equivalent_mass,
        };
        println!(
            "{}",
            serde_json::to_string_pretty(&doc).expect("report serialises")
        );
    } else {
        print!("{}", table(&modes));
    }
    Ok(())
}

fn table(modes: &Modes) -> String {
    let mut s = String::from(
        "6DOF LTI natural frequencies (undamped, K_b + k̄ v vᵀ; docs/model.md §7)\n\
         mode  frequency [Hz]  dominant coordinate (kinetic-energy share)\n",
    );
    for (r, f) in modes.six_dof_hz.iter().enumerate() {
        let j = modes.dominant_coordinate(r);
        let note = if r == 0 { "  rigid-body torsion" } else { "" };
        s.push_str(&format!(
            "{:>4}  {:>14.2}  {:<8} {:>5.1} %{note}\n",
            r + 1,
            f,
            COORDINATES[j],
            100.0 * modes.energy_fractions[r][j]
        ));
    }
    let one: Vec<String> = modes.one_dof_hz.iter().map(|f| format!("{f:.2}")).collect();
    s.push_str(&format!(
        "1DOF LTI natural frequency [Hz]: {}\n",
        one.join(", ")
    ));
    s
}
