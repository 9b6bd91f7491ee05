//! libFuzzer target of the `mcap_recover` harness (tests/fuzz/harnesses.rs).
#![no_main]
gearnoise_fuzz::target!(mcap_recover);
