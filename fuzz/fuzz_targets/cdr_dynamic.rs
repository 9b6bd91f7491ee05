//! libFuzzer target of the `cdr_dynamic` harness (tests/fuzz/harnesses.rs).
#![no_main]
gearnoise_fuzz::target!(cdr_dynamic);
