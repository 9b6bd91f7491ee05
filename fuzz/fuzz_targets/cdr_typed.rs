//! libFuzzer target of the `cdr_typed` harness (tests/fuzz/harnesses.rs).
#![no_main]
gearnoise_fuzz::target!(cdr_typed);
