//! Parameters set to a non-default value that the chosen model does not use
//! (issue 19): each gives a one-line warning instead of being silently
//! ignored.

use crate::config::ParamSet;

/// Which parameters a setting leaves unused: (parameter, applies?, to what).
fn rules(p: &ParamSet) -> Vec<(&'static str, bool, &'static str)> {
    let lti = p.word("analysis.model").ends_with("-lti");
    let friction = p.word("friction.model");
    let stiffness = p.word("mesh.stiffness.model");
    let simplified = stiffness == "simplified";
    let lubricated = matches!(friction, "benedict_kelley" | "xu_ehl");
    vec![
        (
            "analysis.freeze",
            !lti,
            "the LTV models (analysis.model = 6dof-ltv | 1dof-ltv)",
        ),
        (
            "analysis.modal_damping_ratio",
            p.word("analysis.damping") == "modal",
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
            stiffness == "table",
            "mesh.stiffness.model = table",
        ),
        (
            "friction.mu0",
            matches!(friction, "coulomb" | "smoothed_coulomb") || (lti && friction != "none"),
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
            friction == "smoothed_coulomb",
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
