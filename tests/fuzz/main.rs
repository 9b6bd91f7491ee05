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
//! once fixed. (None so far: 10^6 mutants of every harness but `mcap_recover` with seed 7,
//! and the smoke run, found no panic.)

mod driver;
mod harnesses;

/// The repository's root (where the harnesses' corpus files are).
const REPO_ROOT: &str = env!("CARGO_MANIFEST_DIR");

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
