//! The output catalogue of `crash`, below the presentation: every output
//! quantity once ([`quantities`]: its JSON key, label, equation, dimension
//! and getter), the conversion of SI values to the case's units ([`Out`]),
//! and the pair-agreement data the reports show ([`agreement`], and the
//! pair spin analysis vs simulation, [`simulation`]).
//!
//! The JSON result, the readable and HTML reports (`crash-report`), the
//! Monte Carlo (`crash-mc`) and the batch columns (`crash-batch`) all read
//! these lists, so a quantity cannot be named one way in one output and
//! another in the next. Nothing here formats a report.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod agreement;
pub mod quantities;
pub mod recorder;
pub mod simulation;
pub mod units;

pub use quantities::pair_quantity;
pub use units::Out;
