//! `docs/model.md` is the model's documentation inside the repository: it keeps
//! the section numbers the code comments cite and names every model parameter
//! next to its symbol. These checks fail when the document drifts from the
//! registry or loses a section.

use std::path::Path;

use gearnoise::config::registry;

fn model_doc() -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/model.md");
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The parameter groups that configure the physics (the rest configure the
/// node, recording and comparison, documented in node.md and compare-json.md).
const MODEL_GROUPS: [&str; 10] = [
    "acoustics",
    "analysis",
    "bearings",
    "excitation",
    "friction",
    "gear",
    "inertia",
    "mesh",
    "operating",
    "undulation",
];

/// The name as the document may write it: per-gear undulation parameters are
/// written once for both gears as `undulation.<gear>.…`.
fn documented_forms(name: &str) -> Vec<String> {
    let mut forms = vec![name.to_string()];
    for gear in ["pinion", "gear"] {
        let prefix = format!("undulation.{gear}.");
        if let Some(rest) = name.strip_prefix(&prefix) {
            forms.push(format!("undulation.<gear>.{rest}"));
        }
    }
    forms
}

#[test]
fn every_model_parameter_is_named_in_the_model_doc() {
    let doc = model_doc();
    let missing: Vec<&str> = registry::all()
        .map(|spec| spec.name)
        .filter(|name| MODEL_GROUPS.contains(&name.split('.').next().unwrap_or_default()))
        .filter(|name| {
            !documented_forms(name)
                .iter()
                .any(|f| doc.contains(f.as_str()))
        })
        .collect();
    assert!(
        missing.is_empty(),
        "docs/model.md does not name {missing:?}"
    );
}

#[test]
fn the_model_doc_keeps_the_section_numbers_the_code_cites() {
    let doc = model_doc();
    for section in 1..=10 {
        let heading = format!("\n## {section}. ");
        assert!(
            doc.contains(&heading),
            "docs/model.md lost section §{section}"
        );
    }
}

#[test]
fn the_readme_points_only_inside_the_repository() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("README.md");
    let readme = std::fs::read_to_string(path).unwrap();
    assert!(
        !readme.contains("../shared"),
        "README points outside the repository"
    );
    assert!(readme.contains("docs/model.md"));
}
