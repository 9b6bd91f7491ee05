//! Fuzzing of every decoder and parser that takes outside bytes (harnesses in
//! [`harnesses`], the mutational driver in [`driver`]).
//!
//! `cargo test --release --test fuzz` is the fixed-seed smoke run (seed 13, 1,500 to
//! 20,000 mutants per harness, at most 7 s each: ~20 s in all on a free 2-core machine,
//! under 90 s on a loaded one). Longer runs use the same harnesses:
//!
//!     GEARNOISE_FUZZ_CASES=1000000 GEARNOISE_FUZZ_SEED=7 GEARNOISE_FUZZ_ONLY=cdr_typed \
//!         cargo test --release --test fuzz -- --nocapture
//!
//! Each harness prints its cases, corpus size, slowest case and crashes; a crash fails
//! the run with the minimised input (hex), to be kept as a regression test of the parser
//! once fixed. Kept crashers (this driver's or libFuzzer's, `fuzz/`) are files
//! `tests/fuzz/regressions/HARNESS/NAME`, each run through its harness by
//! [`every_kept_crasher_is_handled`].

mod driver;
mod harnesses;

/// The repository's root (where the harnesses' corpus files are).
const REPO_ROOT: &str = env!("CARGO_MANIFEST_DIR");

use std::path::Path;
use std::time::Duration;

/// Smoke-run mutants per harness (recovering writes a bag per case: fewer).
fn smoke_cases(name: &str) -> u64 {
    match name {
        "mcap_recover" => 1_500,
        "mcap_read" => 6_000,
        _ => 20_000,
    }
}

fn env_u64(key: &str) -> Option<u64> {
    std::env::var(key).ok().and_then(|v| v.trim().parse().ok())
}

fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

#[test]
fn every_harness_survives_its_mutants() {
    let seed = env_u64("GEARNOISE_FUZZ_SEED").unwrap_or(13);
    let only = std::env::var("GEARNOISE_FUZZ_ONLY").ok();
    // A wall-clock cap per harness, so that a loaded machine still ends the smoke run in
    // about a minute and a half (12 harnesses; ~20 s in all when the machine is free). The
    // cases done are printed: the same mutants, only fewer.
    let budget = Duration::from_secs(env_u64("GEARNOISE_FUZZ_SECONDS").unwrap_or(7));
    std::panic::set_hook(Box::new(|_| {}));
    let mut failures = Vec::new();
    for h in harnesses::all() {
        if only.as_deref().is_some_and(|o| o != h.name) {
            continue;
        }
        let cases = env_u64("GEARNOISE_FUZZ_CASES").unwrap_or_else(|| smoke_cases(h.name));
        let out = driver::fuzz(&h, cases, seed, budget);
        println!(
            "{:<14} {:>9} cases in {:>7.1} s, corpus {} ({} bytes), slowest {:.1} ms ({} bytes), {} crash(es)",
            h.name,
            out.cases,
            out.elapsed.as_secs_f64(),
            h.corpus.len(),
            h.corpus.iter().map(Vec::len).sum::<usize>(),
            out.slowest.0.as_secs_f64() * 1e3,
            out.slowest.1,
            out.crashes.len()
        );
        assert!(out.cases >= h.corpus.len() as u64);
        for (input, msg) in out.crashes {
            failures.push(format!(
                "{}: {msg}\n  input ({} bytes): {}",
                h.name,
                input.len(),
                hex(&input)
            ));
        }
    }
    let _ = std::panic::take_hook();
    assert!(failures.is_empty(), "crashes:\n{}", failures.join("\n"));
}

/// The kept crashers of harness `name`: `(file name, bytes)`, sorted by name.
fn regressions(name: &str) -> Vec<(String, Vec<u8>)> {
    let dir = Path::new(REPO_ROOT)
        .join("tests/fuzz/regressions")
        .join(name);
    let Ok(entries) = std::fs::read_dir(&dir) else {
        return Vec::new();
    };
    let mut out: Vec<(String, Vec<u8>)> = entries
        .map(|e| {
            let path = e.expect("regression entry").path();
            let bytes = std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            (
                path.file_name().unwrap().to_string_lossy().into_owned(),
                bytes,
            )
        })
        .collect();
    out.sort();
    out
}

#[test]
fn every_kept_crasher_is_handled() {
    let harnesses = harnesses::all();
    let dir = Path::new(REPO_ROOT).join("tests/fuzz/regressions");
    // Every folder names a harness (a misspelt one would keep its inputs from running).
    for e in std::fs::read_dir(&dir).expect("tests/fuzz/regressions") {
        let name = e.expect("entry").file_name().to_string_lossy().into_owned();
        assert!(
            harnesses.iter().any(|h| h.name == name),
            "no harness {name}"
        );
    }
    std::panic::set_hook(Box::new(|_| {}));
    let mut failures = Vec::new();
    let mut kept = 0;
    for h in &harnesses {
        for (file, input) in regressions(h.name) {
            kept += 1;
            if let Some(msg) = driver::panics(h, &input) {
                failures.push(format!("{}/{file}: {msg}", h.name));
            }
        }
    }
    let _ = std::panic::take_hook();
    assert!(kept > 0);
    assert!(failures.is_empty(), "crashes:\n{}", failures.join("\n"));
}

/// libFuzzer's `mcap_read` crasher (mcap 0.26 panicked slicing an attachment whose body ends
/// less than 4 bytes after its data_len field): now an error naming the field, from the
/// strict and the tolerant reader alike, and from `recover`.
#[test]
fn an_attachment_cut_before_its_crc_is_an_error() {
    use gearnoise_recording::{recover_with, BagReader, ReadOptions, WriterOptions};
    let (_, input) = regressions("mcap_read")
        .into_iter()
        .find(|(f, _)| f == "attachment_without_crc.mcap")
        .expect("kept crasher");
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("attachment_without_crc.mcap");
    std::fs::write(&path, &input).expect("write");
    for tolerant in [false, true] {
        let err = BagReader::open_with(&path, ReadOptions { tolerant })
            .err()
            .unwrap_or_else(|| panic!("tolerant={tolerant}: opened"))
            .to_string();
        assert!(
            err.contains(
                "attachment record: 1 byte(s) after its data_len field, at least 4 needed"
            ),
            "{err}"
        );
    }
    let err = recover_with(&path, dir.path().join("out"), WriterOptions::default())
        .err()
        .map(|e| e.to_string());
    assert!(
        err.as_deref().is_some_and(|e| e.contains("data_len")),
        "{err:?}"
    );
}
