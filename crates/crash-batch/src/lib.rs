//! Batches of cases for `crash`, and the program's accuracy on real tests.
//!
//! - [`run_batch`]: one case per row of a CSV file (or JSON Lines, one
//!   object a line with the same keys); the output is every input column,
//!   then the results of the contract's JSON flattened into columns with
//!   their units, then `warnings` (codes) and `error`. A row that breaks a
//!   rule keeps its place with its errors (line, column, value, rule); all
//!   others are computed. Chunks of rows are read, computed in parallel on
//!   every core and written in order, so memory does not grow with the
//!   file; the output appears (by rename) only when complete. The columns
//!   are in `docs/batch.md`.
//! - [`run_table`]: the same rows held in memory, column by column
//!   (slices of doubles and of texts in, result columns of doubles and
//!   texts out), with the same rules, results and messages (one row
//!   computation serves both); no text is parsed or written.
//! - [`accuracy_report`]: the bundled NHTSA full-width rigid-barrier tests,
//!   each test's impact speed predicted from its crush with coefficients
//!   from that vehicle's other tests (leave one out), against generic
//!   coefficients; markdown and JSON (`docs/accuracy.md`).
//!
//! Rows become validated [`crash_core::case::Case`]s directly, by the case
//! file's rules (its tests check both agree): building a case file's text
//! for each row and parsing it would cost about 50 µs a row.
#![forbid(unsafe_code)]

mod accuracy;
/// The pieces of a row for the benchmarks.
#[doc(hidden)]
pub mod bench;
mod columns;
mod csvread;
mod error;
mod input;
mod num;
mod output;
#[cfg(feature = "parquet")]
mod parquet;
mod row;
mod run;
/// Generated inputs for benchmarks and tests.
#[doc(hidden)]
pub mod sample;
mod table;

pub use accuracy::{accuracy_report, AccuracyOptions};
pub use error::{Error, ErrorKind, RowError};
pub use run::{run_batch, BatchOptions, InputFormat, OutputFormat, Progress, Summary, DEFAULT_DIGITS, KEPT_ERRORS};
pub use table::{run_table, Column, TableOptions, TableResults, TextColumn, Values};

/// The per-vehicle input columns as a markdown table (docs/batch.md has it).
pub fn column_reference() -> String {
    columns::reference_table()
}

/// Whether a batch reads the values of a column of this name: a
/// per-vehicle column (`v1_…`, `v2_…`, known or not: an unknown one is an
/// error of the header) or `mode`. Any other column is carried through
/// untouched, so a caller holding the values need not convert them.
pub fn reads_column(name: &str) -> bool {
    columns::reads(name)
}

/// The result column names in a unit system, in output order (after the
/// input columns).
pub fn result_column_names(units: crash_core::units::UnitSystem) -> Vec<String> {
    output::result_columns(units).into_iter().map(|c| c.name).collect()
}
