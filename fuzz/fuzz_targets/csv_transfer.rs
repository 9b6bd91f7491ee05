//! libFuzzer target of the `csv_transfer` harness (tests/fuzz/harnesses.rs).
#![no_main]
gearnoise_fuzz::target!(csv_transfer);
