//! Outputs of `crash`: the JSON result of the public contract ([`json`]),
//! the readable report ([`text`]), the comparison of the two modes
//! ([`compare`]), the self-contained HTML report ([`html`]) with the
//! calculation written out ([`explain`]) and its diagrams ([`svg`]), and the
//! plain explanation of every warning ([`warnings`]), and the readable
//! reports of the Monte Carlo, sensitivity and refinement ([`analysis`]).
//! Values leave SI here, in the case's own unit system, through the output
//! catalogue of `crash-outputs`.
#![forbid(unsafe_code)]

pub mod agreement;
pub mod analysis;
pub mod compare;
pub mod explain;
pub mod formulas;
pub mod html;
mod inputs;
pub mod json;
pub mod quantities;
pub mod recorder;
pub mod svg;
pub mod text;
pub mod warnings;

pub use html::{html_report, ReportExtras};
pub use svg::{plot_svg, Plot};
