//! `analyze`: the harmonic table of one operating point, and its JSON document
//! (docs/analyze-json.md).

use gearnoise_core::config::ParamSet;
use gearnoise_core::error::{Error, Result};
use gearnoise_model::analysis::{
    analyze, level_differences, AnalysisReport, NO_EXCITATION_FLOOR_MPS2,
    NO_EXCITATION_RELATIVE_FLOOR_DB,
};
use gearnoise_model::dynamics::Method;

/// A reference configuration for level differences (`--relative-to`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Reference {
    /// The same configuration with smooth surfaces on both gears.
    Smooth,
    /// The LTI counterpart of the chosen model.
    Lti,
}

impl Reference {
    /// The word of `--relative-to` (`smooth`, `lti`).
    pub fn word(self) -> &'static str {
        match self {
            Reference::Smooth => "smooth",
            Reference::Lti => "lti",
        }
    }

    /// `smooth` or `lti`; else the CLI's error naming `--relative-to`.
    pub fn parse(word: &str) -> Result<Reference> {
        match word {
            "smooth" => Ok(Reference::Smooth),
            "lti" => Ok(Reference::Lti),
            other => Err(Error::invalid("--relative-to", other, "smooth or lti")),
        }
    }
}

/// `shooting` or `transient` (`--method`); else an error naming `--method`.
pub fn parse_method(word: &str) -> Result<Method> {
    match word {
        "shooting" => Ok(Method::Shooting),
        "transient" => Ok(Method::Transient),
        other => Err(Error::invalid("--method", other, "shooting or transient")),
    }
}

/// The reference configuration of `params`.
pub fn reference_params(params: &ParamSet, reference: Reference) -> Result<ParamSet> {
    let mut p = params.clone();
    match reference {
        Reference::Smooth => {
            p.apply_set("undulation.pinion.kind=smooth")?;
            p.apply_set("undulation.gear.kind=smooth")?;
        }
        Reference::Lti => {
            let lti = if p.typed().analysis.model.is_six_dof() {
                "6dof-lti"
            } else {
                "1dof-lti"
            };
            p.apply_set(&format!("analysis.model={lti}"))?;
        }
    }
    Ok(p)
}

/// The analysis of one operating point and, with `relative_to`, of its reference.
#[derive(Debug, Clone)]
pub struct Analysis {
    /// The point's report.
    pub report: AnalysisReport,
    /// The reference's report and which reference it is.
    pub reference: Option<(Reference, AnalysisReport)>,
}

/// Analyses `params` (and the reference configuration, if asked for).
pub fn run(params: &ParamSet, method: Method, relative_to: Option<Reference>) -> Result<Analysis> {
    let report = analyze(params, method)?;
    let reference = match relative_to {
        Some(r) => Some((r, analyze(&reference_params(params, r)?, method)?)),
        None => None,
    };
    Ok(Analysis { report, reference })
}

impl Analysis {
    /// The document of `analyze --json` (docs/analyze-json.md).
    pub fn to_json(&self) -> serde_json::Value {
        let mut value = serde_json::to_value(&self.report).expect("report serialises");
        if let Some((kind, r)) = &self.reference {
            value["relative_to"] = serde_json::json!({
                "reference": kind.word(),
                "harmonics": r.harmonics,
                "no_excitation_floor_mps2": NO_EXCITATION_FLOOR_MPS2,
                "no_excitation_relative_floor_db": NO_EXCITATION_RELATIVE_FLOOR_DB,
                "delta_db": level_differences(&self.report, r),
            });
        }
        value
    }
}
