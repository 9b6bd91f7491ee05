//! libFuzzer target of the `csv_stiffness` harness (tests/fuzz/harnesses.rs).
#![no_main]
gearnoise_fuzz::target!(csv_stiffness);
