//! Uncertainty for `crash`: what the stated uncertainties of a case's
//! inputs (`Case::uncertain`) do to every output.
//!
//! - [`mc`]: Monte Carlo over the whole reconstruction. Deterministic for a
//!   seed whatever the number of threads, constant memory whatever the
//!   number of samples (streaming moments, fixed-bin histograms over ranges
//!   set by a pilot run).
//! - [`sensitivity`]: the derivative of every output with respect to every
//!   uncertain input (central differences), its first-order share of the
//!   output's variance, and the range method's extremes over the corners of
//!   the inputs' box.
//! - [`agreement`]: the pair-agreement check with the inputs' spread and
//!   the inputs that would move each pair most (the reports' drivers).
//! - [`refine`]: adjust the uncertain inputs within their uncertainty so
//!   that the paired outputs (site data against damage data) agree:
//!   weighted least squares with a penalty, Levenberg–Marquardt inside the
//!   inputs' bounds; [`rewrite`] writes the refined case file.
//!
//! The per-sample path does not allocate, parse or format: one [`Case`] per
//! worker is cloned once, the sampled values are written into it with
//! [`crash_core::uncertain::Target::set`], it is reconstructed, and the
//! outputs are read through the getter fn pointers of
//! [`crash_outputs::quantities`] into the accumulators of [`stats`].
//!
//! [`Case`]: crash_core::case::Case
#![forbid(unsafe_code)]
#![deny(clippy::float_cmp)]

pub mod agreement;
pub mod combine;
pub mod error;
pub mod inputs;
mod linalg;
pub mod mc;
pub mod model_error;
pub mod normal;
pub mod outputs;
pub mod refine;
pub mod rewrite;
pub mod sensitivity;
pub mod solve;
pub mod stats;
pub mod streams;
pub mod ziggurat;

pub use error::Error;
pub use mc::{run, McOptions, MonteCarlo};
pub use refine::{refine, refine_surveyed, Refinement};
pub use sensitivity::{sensitivity, Sensitivity};

/// A number to four significant digits ("0.7512", "25.21", "33038"):
/// [`crash_core::format::significant`], as the reports write numbers.
pub(crate) fn num(x: f64) -> String {
    crash_core::format::significant(x, 4)
}
