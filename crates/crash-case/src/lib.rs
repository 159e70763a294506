//! Case files of `crash`: TOML or JSON in, a validated
//! [`crash_core::case::Case`] (SI units) out.
//!
//! The text is parsed into one generic tree for both formats, then walked
//! by hand: every quantity is converted from the case's unit system or from
//! its own `"value unit"` string, defaults are filled, and every rule is
//! checked once. All broken rules of a file are reported together, each
//! naming the field's path (`vehicle[2].damage.crush[3]`), the value as
//! written and the rule.
//!
//! Beyond the contract's keys: `mass` (instead of `weight`), `yaw_inertia`
//! (instead of `yaw_radius`, k = √(I/M)), `approach_yaw_rate`,
//! `separation_yaw_rate`, `damage.segments` (unequal segment widths),
//! `stiffness = { intercept, slope, test_width }` (a barrier line, eq. 3.1),
//! and `[options]`. Words (`face`, `units`, …) ignore letter case; a JSON
//! `null` entry counts as absent; a force given for a weight or mass is
//! divided by g; an angle may be a clock direction (`"3 o'clock"` = 90°).
//!
//! A number may be given with its uncertainty, `{ value = 0.7, sd = 0.05 }`
//! and the other forms of [`uncertainty`]: the case holds the nominal value
//! and [`Case::uncertain`](crash_core::case::Case::uncertain) the
//! distribution (`docs/uncertainty.md`).
//!
//! ```
//! let case = crash_case::parse_case(crash_case::TEMPLATE, crash_case::Format::Toml).unwrap();
//! assert_eq!(case.vehicles[0].name, "Sedan");
//! ```
#![forbid(unsafe_code)]

mod build;
mod error;
mod fields;
mod quantity;
pub mod row;
pub mod source;
pub mod text;
mod tree;
pub mod uncertainty;

use std::fmt;
use std::io::Read;
use std::path::Path;

use crash_core::case::Case;

pub use build::Surveyed;
pub use error::{CaseError, FieldError};

/// The commented template case printed by `crash example`: an intersection
/// collision in US units with every key documented.
pub const TEMPLATE: &str = include_str!("template.toml");

/// The syntax of a case file.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    Toml,
    Json,
}

impl Format {
    /// `.json` (any letter case) is JSON; everything else, `-` included, TOML.
    pub fn from_path(path: &Path) -> Format {
        match path.extension() {
            Some(ext) if ext.eq_ignore_ascii_case("json") => Format::Json,
            _ => Format::Toml,
        }
    }
}

impl fmt::Display for Format {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Format::Toml => "TOML",
            Format::Json => "JSON",
        })
    }
}

/// The keys of a case file's tables (the top level, `[[vehicle]]`, its
/// trajectory, damage, stiffness and scene, `[options]`), each once: for
/// editors, completion and tests.
///
/// ```
/// let keys = crash_case::keys();
/// assert!(keys.contains(&"friction") && keys.contains(&"approach_course"));
/// ```
pub fn keys() -> Vec<&'static str> {
    build::keys()
}

/// Parse and validate the text of a case file.
pub fn parse_case(text: &str, format: Format) -> Result<Case, CaseError> {
    let root = tree::parse(text, format)?;
    build::case(&root).map_err(CaseError::Invalid)
}

/// [`parse_case`], with each vehicle's `[vehicle.scene]` as surveyed (the
/// case holds only what was reduced from it; the scene diagram draws the
/// survey).
pub fn parse_case_with_scenes(text: &str, format: Format) -> Result<(Case, build::Surveyed), CaseError> {
    let root = tree::parse(text, format)?;
    build::case_with_scenes(&root).map_err(CaseError::Invalid)
}

/// [`load_case`], with each vehicle's `[vehicle.scene]` as surveyed.
pub fn load_case_with_scenes(path: &str) -> Result<(Case, build::Surveyed), CaseError> {
    let (text, format) = read_case_text(path)?;
    parse_case_with_scenes(&text, format)
}

/// Read, parse and validate a case file; `-` reads standard input as TOML.
pub fn load_case(path: &str) -> Result<Case, CaseError> {
    let (text, format) = read_case_text(path)?;
    parse_case(&text, format)
}

/// The text of a case file and its format; `-` is standard input, TOML.
/// UTF-8 with or without a byte-order mark and UTF-16 with one are read
/// ([`text::decode`]: files saved by Windows' Notepad).
pub fn read_case_text(path: &str) -> Result<(String, Format), CaseError> {
    fn io(path: &str) -> impl Fn(std::io::Error) -> CaseError + '_ {
        move |source| CaseError::Io {
            path: path.into(),
            source,
        }
    }
    if path == "-" {
        let mut bytes = Vec::new();
        std::io::stdin().read_to_end(&mut bytes).map_err(io("standard input"))?;
        return Ok((text::decode(bytes).map_err(io("standard input"))?, Format::Toml));
    }
    let bytes = std::fs::read(path).map_err(io(path))?;
    Ok((
        text::decode(bytes).map_err(io(path))?,
        Format::from_path(Path::new(path)),
    ))
}
