//! Helpers shared by the integration tests: sample messages and bags, broken fixtures, the
//! Python virtualenv with the independent readers and writers, running the binary, and the
//! shared solver test models (`test_models`, run by `tests/test_models.rs`).
#![allow(dead_code)]

pub mod bags;
pub mod cli;
pub mod foxglove;
pub mod netns;
pub mod python;
pub mod test_models;
