//! libFuzzer target of the `csv_traces` harness (tests/fuzz/harnesses.rs).
#![no_main]
gearnoise_fuzz::target!(csv_traces);
