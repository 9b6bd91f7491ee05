//! Typed parameters: the validated [`ParamSet`] as nested structs, made once
//! (serde, from the dotted names) so that code below the config layer reads
//! `params.gear.module_mm`, never a name in a string.
//!
//! The structs mirror the registry one to one: every struct denies unknown
//! fields and has no defaults, so a parameter the structs lack, or a field the
//! registry lacks, fails [`Params::from_set`] on the default set (a test).

pub mod choice;
mod model;
mod node;

use std::path::PathBuf;

use serde::{Deserialize, Deserializer};
use serde_json::{Map, Value as Json};

pub use model::{
    AcousticsParams, AnalysisParams, BearingParams, BearingsParams, BlankParams, BodyParams,
    FrictionParams, GearParams, InertiaParams, MeshParams, OperatingParams, StiffnessParams,
    SurfaceParams, TipReliefParams, UndulationParams,
};
pub use node::{CompareParams, LiveParams, NodeParams, RecordParams};

use super::ParamSet;

/// Every parameter, typed (units in the field names, as in the registry).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    pub gear: GearParams,
    pub inertia: InertiaParams,
    pub bearings: BearingsParams,
    pub mesh: MeshParams,
    pub friction: FrictionParams,
    pub undulation: UndulationParams,
    pub excitation: choice::Excitation,
    pub operating: OperatingParams,
    pub acoustics: AcousticsParams,
    pub analysis: AnalysisParams,
    /// Take time from /clock instead of the wall clock.
    pub use_sim_time: bool,
    pub node: NodeParams,
    pub record: RecordParams,
    pub compare: CompareParams,
    pub live: LiveParams,
}

impl Params {
    /// The typed view of a parameter set.
    pub fn from_set(set: &ParamSet) -> Result<Params, serde_json::Error> {
        serde_json::from_value(nested(set))
    }
}

impl ParamSet {
    /// The typed view of this set.
    ///
    /// # Panics
    /// Only if the registry and [`Params`] disagree (a programming error that
    /// this module's tests catch): the values themselves were validated when set.
    pub fn typed(&self) -> Params {
        Params::from_set(self)
            .unwrap_or_else(|e| panic!("the registry and the typed parameters disagree: {e}"))
    }
}

/// The set as nested JSON objects, one level per dot of the names.
fn nested(set: &ParamSet) -> Json {
    let mut root = Map::new();
    for (name, value) in set.iter() {
        let mut parts = name.split('.').peekable();
        let mut map = &mut root;
        while let Some(part) = parts.next() {
            if parts.peek().is_none() {
                map.insert(part.to_string(), value.to_json());
            } else {
                let child = map
                    .entry(part.to_string())
                    .or_insert_with(|| Json::Object(Map::new()));
                map = match child {
                    Json::Object(m) => m,
                    // A name that is also a group: left for serde to report.
                    _ => break,
                };
            }
        }
    }
    Json::Object(root)
}

/// A path parameter: the empty word means none.
fn optional_path<'de, D: Deserializer<'de>>(d: D) -> Result<Option<PathBuf>, D::Error> {
    Ok(optional_text(d)?.map(PathBuf::from))
}

/// A text parameter whose empty value means none.
fn optional_text<'de, D: Deserializer<'de>>(d: D) -> Result<Option<String>, D::Error> {
    let s = String::deserialize(d)?;
    Ok((!s.is_empty()).then_some(s))
}

#[cfg(test)]
mod tests;
