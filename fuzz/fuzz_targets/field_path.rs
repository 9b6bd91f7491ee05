//! libFuzzer target of the `field_path` harness (tests/fuzz/harnesses.rs).
#![no_main]
gearnoise_fuzz::target!(field_path);
