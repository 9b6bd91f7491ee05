//! gearnoise-tables: results as Apache Arrow tables and Parquet files that
//! DuckDB, pandas and Spark read unchanged (docs/parquet.md).
//!
//! One row per (run, point, harmonic): typed columns, the unit in every
//! column name (`_hz`, `_um`, `_mps2`, `_n`, `_db`) and in the field
//! metadata key `unit`, and provenance columns on every row (the command,
//! bag path and start time where there is a bag, the parameter set's text and
//! hash, the gearnoise version), so that rows of many runs can be stacked and
//! still be told apart.
#![forbid(unsafe_code)]

mod columns;
pub mod comparison;
pub mod harmonics;
pub mod provenance;
pub mod replayed;
pub mod topics;
mod write;

pub use arrow_array::RecordBatch;
pub use comparison::comparison_table;
pub use harmonics::{analysis_table, sweep_table};
pub use provenance::{params_hash, Provenance};
pub use replayed::replay_table;
pub use topics::topic_table;
pub use write::{check_destination, ipc_stream, write_parquet};
