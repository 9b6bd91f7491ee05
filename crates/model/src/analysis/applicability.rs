//! Parameters set to a non-default value that the chosen model does not use
//! (issue 19): each gives a one-line warning instead of being silently
//! ignored.

use crate::config::choice::{Damping, FrictionModel, StiffnessModel};
use crate::config::ParamSet;

/// Which parameters a setting leaves unused: (parameter, applies?, to what).
fn rules(p: &ParamSet) -> Vec<(&'static str, bool, &'static str)> {
    let p = p.typed();
    let lti = p.analysis.model.is_lti();
    let friction = p.friction.model;
    let stiffness = p.mesh.stiffness.model;
    let simplified = stiffness == StiffnessModel::Simplified;
    let lubricated = matches!(
        friction,
        FrictionModel::BenedictKelley | FrictionModel::XuEhl
    );
    vec![
        (
            "analysis.freeze",
            !lti,
            "the LTV models (analysis.model = 6dof-ltv | 1dof-ltv)",
        ),
        (
            "analysis.modal_damping_ratio",
            p.analysis.damping == Damping::Modal,
            "analysis.damping = modal",
        ),
        (
            "mesh.stiffness.mean_mn_per_m",
            simplified,
            "mesh.stiffness.model = simplified",
        ),
        (
            "mesh.stiffness.double_to_single_ratio",
            simplified,
            "mesh.stiffness.model = simplified",
        ),
        (
            "mesh.stiffness.ramp_width",
            simplified,
            "mesh.stiffness.model = simplified",
        ),
        (
            "mesh.stiffness.table_file",
            stiffness == StiffnessModel::Table,
            "mesh.stiffness.model = table",
        ),
        (
            "friction.mu0",
            matches!(
                friction,
                FrictionModel::Coulomb | FrictionModel::SmoothedCoulomb
            ) || (lti && friction != FrictionModel::None),
            "friction.model = coulomb | smoothed_coulomb (and the LTI models)",
        ),
        (
            "friction.viscosity_mpa_s",
            lubricated,
            "friction.model = benedict_kelley | xu_ehl",
        ),
        (
            "friction.roughness_um",
            lubricated,
            "friction.model = benedict_kelley | xu_ehl",
        ),
        (
            "friction.smoothing_per_m",
            friction == FrictionModel::SmoothedCoulomb,
            "friction.model = smoothed_coulomb",
        ),
    ]
}

/// One line per parameter whose value differs from the default but which the
/// chosen model does not use, e.g. "analysis.freeze = [stiffness] has no
/// effect: it applies only to the LTV models (…)".
pub fn inapplicable_parameters(params: &ParamSet) -> Vec<String> {
    let defaults = ParamSet::nasa_glenn();
    rules(params)
        .into_iter()
        .filter(|(name, applies, _)| !applies && params.get(name) != defaults.get(name))
        .map(|(name, _, scope)| {
            format!(
                "{name} = {} has no effect: it applies only to {scope}",
                params.get(name).to_yaml_flow()
            )
        })
        .collect()
}
