//! The harnesses of `tests/fuzz` (one source, included here) as libFuzzer targets.

#![allow(dead_code)]

#[path = "../../tests/fuzz/harnesses.rs"]
pub mod harnesses;

/// The repository's root (where the harnesses' corpus files are).
pub const REPO_ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/..");

/// Writes the seed corpus of harness `name` into the folder named by
/// `GEARNOISE_FUZZ_SEEDS` (when set), as `seed-<i>` files. Runs once, before libFuzzer reads
/// its corpus folders, so that folder can be the run's corpus.
pub fn write_seeds(name: &str) {
    let Some(dir) = std::env::var_os("GEARNOISE_FUZZ_SEEDS") else {
        return;
    };
    let dir = std::path::PathBuf::from(dir);
    let h = harnesses::all()
        .into_iter()
        .find(|h| h.name == name)
        .unwrap_or_else(|| panic!("no harness {name}"));
    std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
    for (i, seed) in h.corpus.iter().enumerate() {
        let path = dir.join(format!("seed-{i}"));
        std::fs::write(&path, seed).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    }
}

/// A libFuzzer target running harness `$name`, its seeds written first (see [`write_seeds`]).
#[macro_export]
macro_rules! target {
    ($name:ident) => {
        libfuzzer_sys::fuzz_target!(
            init: $crate::write_seeds(stringify!($name)),
            |data: &[u8]| $crate::harnesses::$name(data)
        );
    };
}
