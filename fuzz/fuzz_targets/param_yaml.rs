//! libFuzzer target of the `param_yaml` harness (tests/fuzz/harnesses.rs).
#![no_main]
gearnoise_fuzz::target!(param_yaml);
