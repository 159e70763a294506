//! Errors of the stiffness crate: each names the broken rule and the value.

use crash_core::units::MPH;

use crate::fit::FitError;

/// Why a stiffness could not be given.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum Error {
    /// A CRASH3 size class that Table 1 does not have.
    #[error("CRASH3 size class {class} is not in the paper's Table 1 (classes 1 to 5)")]
    UnknownClass {
        /// The class as given.
        class: String,
    },
    /// A class without the paper's adjusted rear values.
    #[error("the paper adjusted the rear values of classes 4, 5/6, 7 and 8 only, not class {class}")]
    NoRearAdjustment {
        /// The class as given.
        class: String,
    },
    /// An intercept V_o outside what the computation allows.
    #[error("intercept {value_mph} mph {rule}")]
    BadIntercept {
        /// The intercept as given, mph (rounded for the message).
        value_mph: String,
        /// The rule it breaks, e.g. "must be ≥ 0 and below 30 mph".
        rule: &'static str,
    },
    /// No vehicle of the NHTSA tests is near the query.
    #[error("no vehicle matches '{query}'; closest: {closest}")]
    NoMatch {
        /// The query as given.
        query: String,
        /// The nearest vehicles, with their test counts.
        closest: String,
    },
    /// Several vehicles match the query equally well.
    #[error("'{query}' matches several vehicles: {candidates}; name the make, model and model year of one")]
    Ambiguous {
        /// The query as given.
        query: String,
        /// The equally good matches.
        candidates: String,
    },
    /// The make and model are there, but not in the model year asked for.
    #[error("no NHTSA test of a {year} {vehicle}; it was tested in: {years}")]
    NoSuchYear {
        /// The model year asked for.
        year: u16,
        /// Make and model.
        vehicle: String,
        /// The model years with tests, nearest first.
        years: String,
    },
    /// The vehicle is in the file but none of its rows can be used.
    #[error("the {vehicle} has no usable NHTSA test: {reasons}")]
    NoUsableTest {
        /// Year, make and model.
        vehicle: String,
        /// Why each of its rows was skipped.
        reasons: String,
    },
    /// The CSV text could not be read.
    #[error("CSV: {0}")]
    Csv(String),
    /// A column the tests need is not in the CSV header.
    #[error("CSV: no column '{column}' in the header (needed: {needed})")]
    MissingColumn {
        /// The missing column.
        column: &'static str,
        /// What the column gives.
        needed: &'static str,
    },
    /// The least-squares fit failed.
    #[error("fit: {0}")]
    Fit(#[from] FitError),
}

/// An intercept V_o (m/s) with 0 ≤ V_o < 30 mph, or [`Error::BadIntercept`]
/// with `rule`, the rule as the caller's users know it.
pub(crate) fn check_below_30_mph(intercept: f64, rule: &'static str) -> Result<(), Error> {
    if intercept.is_finite() && (0.0..30.0 * MPH).contains(&intercept) {
        Ok(())
    } else {
        Err(Error::BadIntercept {
            value_mph: format!("{:.4}", intercept / MPH)
                .trim_end_matches('0')
                .trim_end_matches('.')
                .to_string(),
            rule,
        })
    }
}
