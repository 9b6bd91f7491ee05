//! libFuzzer target of the `param_set` harness (tests/fuzz/harnesses.rs).
#![no_main]
gearnoise_fuzz::target!(param_set);
