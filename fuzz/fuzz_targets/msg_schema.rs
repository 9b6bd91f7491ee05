//! libFuzzer target of the `msg_schema` harness (tests/fuzz/harnesses.rs).
#![no_main]
gearnoise_fuzz::target!(msg_schema);
