use super::*;
use crate::config::registry::{self, Kind};

#[test]
fn the_default_set_is_typed_with_its_values() {
    let p = ParamSet::nasa_glenn().typed();
    assert_eq!(p.gear.pinion.teeth, 28);
    assert_eq!(p.gear.module_mm, 3.175);
    assert_eq!(p.inertia.pinion.polar_inertia_kg_m2, 3.71e-4);
    assert_eq!(p.operating.speed_rpm, 4875.0);
    assert_eq!(p.mesh.stiffness.table_file, None);
    assert_eq!(p.analysis.model, choice::ModelKind::SixDofLtv);
    assert!(p.analysis.freeze.is_empty());
    assert_eq!(p.node.joint_name, "pinion_shaft");
    assert_eq!(p.compare.measured_topic, None);
}

/// Every registered parameter is read by a typed field: setting it to a value
/// other than its default changes the typed view.
#[test]
fn every_registered_parameter_reaches_a_typed_field() {
    let base = ParamSet::nasa_glenn();
    let typed = base.typed();
    for spec in registry::all() {
        let text = match spec.kind {
            Kind::Int { min, max } => {
                let d = base.int(spec.name);
                (if d < max { d + 1 } else { min }).to_string()
            }
            Kind::Float { min, max, .. } => {
                let d = base.f64(spec.name);
                let v = if d < max {
                    (d + max) / 2.0
                } else {
                    (min + max) / 2.0
                };
                format!("{v:e}")
            }
            Kind::Choice(words) => {
                let d = base.word(spec.name);
                words
                    .iter()
                    .find(|w| **w != d)
                    .expect("two choices")
                    .to_string()
            }
            Kind::ChoiceList(words) => format!("[{}]", words[0]),
            Kind::FloatList => "[0.25]".to_string(),
            Kind::Path => "some_file.csv".to_string(),
            Kind::Bool => (!base.flag(spec.name)).to_string(),
            Kind::Text => "other_name".to_string(),
        };
        let mut set = base.clone();
        set.apply_set(&format!("{}={text}", spec.name))
            .unwrap_or_else(|e| panic!("{}={text}: {e}", spec.name));
        assert_ne!(set.typed(), typed, "{} does not reach Params", spec.name);
    }
}

/// Every word of every choice parameter deserialises, and prints back as itself.
#[test]
fn every_choice_word_is_a_variant() {
    for spec in registry::all() {
        let (Kind::Choice(words) | Kind::ChoiceList(words)) = spec.kind else {
            continue;
        };
        for word in words {
            let mut set = ParamSet::nasa_glenn();
            let text = match spec.kind {
                Kind::ChoiceList(_) => format!("[{word}]"),
                _ => format!("\"{word}\""),
            };
            set.apply_set(&format!("{}={text}", spec.name))
                .expect("accepted word");
            assert!(Params::from_set(&set).is_ok(), "{} = {word}", spec.name);
        }
    }
    let p = ParamSet::nasa_glenn().typed();
    assert_eq!(p.friction.model.word(), "coulomb");
    assert_eq!(p.compare.unit.word(), "m/s2");
}

#[test]
fn a_field_the_registry_lacks_is_an_error() {
    #[derive(Debug, Deserialize)]
    #[serde(deny_unknown_fields)]
    #[allow(dead_code)]
    struct Wrong {
        speed_rpm: f64,
        torque_nm: f64,
        misspelt_nm: f64,
    }
    let Json::Object(root) = nested(&ParamSet::nasa_glenn()) else {
        panic!("an object")
    };
    let err = serde_json::from_value::<Wrong>(root["operating"].clone()).unwrap_err();
    assert!(err.to_string().contains("misspelt_nm"), "{err}");
}
