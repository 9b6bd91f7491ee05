//! libFuzzer target of the `metadata_yaml` harness (tests/fuzz/harnesses.rs).
#![no_main]
gearnoise_fuzz::target!(metadata_yaml);
