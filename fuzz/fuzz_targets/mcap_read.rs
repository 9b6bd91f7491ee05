//! libFuzzer target of the `mcap_read` harness (tests/fuzz/harnesses.rs).
#![no_main]
gearnoise_fuzz::target!(mcap_read);
