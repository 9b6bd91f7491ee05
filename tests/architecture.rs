//! The layers of docs/architecture.md hold: no crate depends on one of its
//! own layer or above, each lists only dependencies its code names, and the
//! lower layers build without the DDS stack, the charts or the CLI.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The workspace's crates from the ground up (docs/architecture.md): a crate
/// may depend only on crates of a lower layer. `core` is floor 1.
const LAYERS: [(&str, u32); 13] = [
    ("gearnoise-core", 1),
    ("gearnoise-model", 2),
    ("gearnoise-recording", 2),
    ("gearnoise-messages", 2),
    ("gearnoise-session", 3),
    ("gearnoise-tables", 4),
    ("gearnoise-fixtures", 4),
    ("gearnoise-node", 4),
    ("gearnoise-viewer", 4),
    ("gearnoise-commands", 5),
    ("gearnoise-probe", 5),
    ("gearnoise", 6),
    // The Python extension (python/): beside the application, never under it.
    ("gearnoise-python", 6),
];

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Directory of each crate of [`LAYERS`].
fn crate_dir(name: &str) -> PathBuf {
    match name.strip_prefix("gearnoise-") {
        Some("python") => root().join("python"),
        Some(short) => root().join("crates").join(short),
        None => root(),
    }
}

fn layer(name: &str) -> Option<u32> {
    LAYERS.iter().find(|(n, _)| *n == name).map(|&(_, l)| l)
}

/// The keys of the `[dependencies]` and `[dev-dependencies]` tables of a
/// Cargo.toml (the crate's names, as written there).
fn dependencies(manifest: &Path) -> BTreeMap<&'static str, Vec<String>> {
    let text = std::fs::read_to_string(manifest).unwrap();
    let mut tables: BTreeMap<&str, Vec<String>> = BTreeMap::new();
    let mut current: Option<&'static str> = None;
    for line in text.lines().map(str::trim) {
        if line.starts_with('[') {
            current = match line {
                "[dependencies]" => Some("dependencies"),
                "[dev-dependencies]" => Some("dev-dependencies"),
                _ => None,
            };
            continue;
        }
        let Some(table) = current else { continue };
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let key = line.split(['=', '.']).next().unwrap().trim().to_string();
        tables.entry(table).or_default().push(key);
    }
    tables
}

/// Every `.rs` file under `dir`, recursively.
fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.map(Result::unwrap) {
        let p = e.path();
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// The Rust source of a crate's `subdirs`, all files in one string.
fn source_of(dir: &Path, subdirs: &[&str]) -> String {
    let mut files = Vec::new();
    for s in subdirs {
        rust_files(&dir.join(s), &mut files);
    }
    files
        .iter()
        .map(|f| std::fs::read_to_string(f).unwrap())
        .collect::<Vec<_>>()
        .join("\n")
}

/// Whether `source` names the crate `dep` (a Cargo name, `-` as `_` in Rust).
fn names(source: &str, dep: &str) -> bool {
    let rust = dep.replace('-', "_");
    [
        format!("{rust}::"),
        format!("use {rust}"),
        format!("{rust} as "),
    ]
    .iter()
    .any(|p| source.contains(p.as_str()))
}

#[test]
fn every_workspace_crate_has_a_layer() {
    for e in std::fs::read_dir(root().join("crates")).unwrap() {
        let dir = e.unwrap().path();
        let short = dir.file_name().unwrap().to_str().unwrap().to_string();
        if short == "mapped_file" {
            continue; // layer 0: no gearnoise crate, only memmap2
        }
        let name = format!("gearnoise-{short}");
        assert!(
            layer(&name).is_some(),
            "crates/{short} is not in LAYERS (and docs/architecture.md)"
        );
    }
}

#[test]
fn every_crate_depends_only_on_lower_layers() {
    for (name, own) in LAYERS {
        let deps = dependencies(&crate_dir(name).join("Cargo.toml"));
        for dep in deps.values().flatten() {
            if let Some(theirs) = layer(dep) {
                assert!(
                    theirs < own,
                    "{name} (layer {own}) depends on {dep} (layer {theirs}): \
                     only lower layers may be imported (docs/architecture.md)"
                );
            }
        }
    }
}

#[test]
fn every_listed_dependency_is_used_by_the_crate() {
    for (name, _) in LAYERS {
        let dir = crate_dir(name);
        let deps = dependencies(&dir.join("Cargo.toml"));
        let code = source_of(&dir, &["src"]);
        let tests = format!("{code}\n{}", source_of(&dir, &["tests", "benches"]));
        for dep in deps.get("dependencies").into_iter().flatten() {
            assert!(
                names(&code, dep),
                "{name} lists {dep} but its src/ never names it"
            );
        }
        for dep in deps.get("dev-dependencies").into_iter().flatten() {
            assert!(
                names(&tests, dep),
                "{name} lists {dep} as a dev-dependency but no test or bench names it"
            );
        }
    }
}

/// The crates `cargo tree` resolves for `package` alone (normal dependencies,
/// the features that package asks for).
fn resolved(package: &str) -> Vec<String> {
    let out = Command::new(env!("CARGO"))
        .current_dir(root())
        .args(["tree", "-e", "normal", "--prefix", "none", "-p", package])
        .output()
        .expect("cargo tree runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let mut names: Vec<String> = String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .filter_map(|l| l.split_whitespace().next().map(str::to_string))
        .collect();
    names.sort();
    names.dedup();
    names
}

#[test]
fn the_lower_layers_build_without_dds_charts_or_cli() {
    let heavy = ["ros2-client", "rustdds", "plotters", "clap", "signal-hook"];
    let cases: [(&str, &[&str]); 10] = [
        ("gearnoise-core", &["mcap", "nalgebra"]),
        (
            "gearnoise-model",
            &["mcap", "gearnoise-recording", "gearnoise-messages"],
        ),
        ("gearnoise-recording", &["nalgebra", "gearnoise-model"]),
        (
            "gearnoise-messages",
            &["mcap", "nalgebra", "gearnoise-model"],
        ),
        ("gearnoise-session", &["gearnoise-fixtures"]),
        ("gearnoise-fixtures", &[]),
        ("gearnoise-tables", &["gearnoise-fixtures"]),
        ("gearnoise-commands", &["gearnoise-fixtures"]),
        // The live view: an edge beside the DDS node, which it does not know; no TLS.
        (
            "gearnoise-viewer",
            &[
                "gearnoise-node",
                "gearnoise-fixtures",
                "rustls",
                "aws-lc-rs",
                "tokio-rustls",
            ],
        ),
        // The Python extension links neither the DDS stack nor the application.
        ("gearnoise-python", &["gearnoise"]),
    ];
    for (package, also_absent) in cases {
        let tree = resolved(package);
        assert!(tree.iter().any(|c| c == package), "{package}: {tree:?}");
        for absent in heavy.iter().chain(also_absent) {
            assert!(
                !tree.iter().any(|c| c == absent),
                "{package} pulls in {absent}: {tree:?}"
            );
        }
    }
    // The DDS edge pulls the DDS stack (and the clap RustDDS builds), but no test
    // support, charts or signal handling.
    let node = resolved("gearnoise-node");
    assert!(node.iter().any(|c| c == "ros2-client"), "{node:?}");
    for absent in [
        "gearnoise-probe",
        "gearnoise-fixtures",
        "gearnoise-viewer",
        "foxglove",
        "plotters",
        "signal-hook",
    ] {
        assert!(
            !node.iter().any(|c| c == absent),
            "gearnoise-node pulls in {absent}: {node:?}"
        );
    }
    // The check can fail: the application does pull the DDS stack and the charts.
    let app = resolved("gearnoise");
    for present in ["ros2-client", "plotters", "clap", "gearnoise-session"] {
        assert!(
            app.iter().any(|c| c == present),
            "gearnoise lacks {present}"
        );
    }
}
