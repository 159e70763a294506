//! The report's words around the output catalogue: the catalogue itself
//! (every output quantity once, with its JSON key, label, equation,
//! dimension and getter) lives in `crash_outputs::quantities` and is
//! re-exported here; this module adds the headings, the input labels and
//! the phrases the readable and HTML reports share.

use crash_core::reconstruct::PdofSource;

pub use crash_outputs::quantities::{CaseGet, Field, Section, VehicleGet, CASE, VEHICLE};

/// The mode in a few words, as the reports print it.
pub fn mode_text(mode: crash_core::case::Mode) -> &'static str {
    match mode {
        crash_core::case::Mode::Revised => "revised (Fonda, CRASH Revisited)",
        crash_core::case::Mode::Crash3 => "crash3 (CRASH3's assumptions reinstated)",
    }
}

/// A PDOF (rad) as a clock position, to the minute: 65° is "2:10 o'clock",
/// 0° "12:00 o'clock", 90° "3:00 o'clock" (30° an hour, 12 o'clock dead
/// ahead). Printed as a clock so that it cannot be read as an equation
/// number; the JSON's `pdof_clock` stays the decimal hour.
pub fn clock_words(pdof: f64) -> String {
    if !pdof.is_finite() {
        return "—".into();
    }
    let minutes = (crash_core::angle::clock(pdof) * 60.0).round() as i64;
    let minutes = minutes.rem_euclid(720);
    let hour = match minutes / 60 {
        0 => 12,
        h => h,
    };
    format!("{hour}:{:02} o'clock", minutes % 60)
}

/// Where the damage branch's PDOF came from, in a few words for a table column.
pub fn pdof_source_short(source: PdofSource) -> &'static str {
    match source {
        PdofSource::Momentum => "momentum",
        PdofSource::Estimated => "estimate",
        PdofSource::EstimatedLimited => "limited estimate",
        PdofSource::Normal => "face normal",
        PdofSource::Crash3Adjusted => "CRASH3 adjusted",
    }
}

/// Where the damage branch's PDOF came from, in plain words for the report.
pub fn pdof_source_words(source: PdofSource) -> &'static str {
    match source {
        PdofSource::Momentum => "momentum (2.3)",
        PdofSource::Estimated => "estimated on the vehicle",
        PdofSource::EstimatedLimited => "estimated, limited by Coulomb",
        PdofSource::Normal => "face normal (no estimate given)",
        PdofSource::Crash3Adjusted => "user's PDOF, CRASH3 colinearity adjustment",
    }
}

/// The unit system in words, as the reports print it.
pub fn units_text(units: crash_core::units::UnitSystem) -> &'static str {
    match units {
        crash_core::units::UnitSystem::Us => "US customary",
        crash_core::units::UnitSystem::Metric => "metric",
    }
}

/// Headings shared by the readable and the HTML report.
pub mod heading {
    pub const INPUTS: &str = "Inputs";
    pub const DERIVED: &str = "Derived inputs";
    pub const PAIRS: &str = "Paired outputs";
    pub const WARNINGS: &str = "Warnings";
    pub const NO_WARNINGS: &str = "No warnings";
    /// The closing line on equation numbers.
    pub const EQUATIONS_NOTE: &str = "Equation numbers are those of Fonda, \"CRASH Revisited\"";
}

/// Labels of the inputs and of the rows that are not [`Field`]s, as both
/// reports print them (the readable report pads them to its column).
pub mod input {
    pub const MASS: &str = "weight / mass";
    pub const FRONT_AXLE: &str = "a, mass centre to front axle";
    pub const REAR_AXLE: &str = "b, mass centre to rear axle";
    pub const YAW_RADIUS: &str = "k, yaw radius of gyration";
    pub const APPROACH_COURSE: &str = "ν_o, approach course";
    pub const APPROACH_SIDESLIP: &str = "β_o, approach sideslip";
    pub const SEPARATION_COURSE: &str = "ν_s, separation course";
    pub const SEPARATION_SPEED: &str = "U_s, separation speed (given)";
    pub const SPIN_ANGLE: &str = "ψ_s, spin angle";
    pub const SPIN_DISTANCE: &str = "s_s, spin distance";
    pub const FINAL_DISTANCE: &str = "s_f, final translation";
    pub const FRICTION: &str = "μ, tyre–road friction";
    pub const BRAKING: &str = "θ, braking fraction";
    pub const FACE: &str = "damaged face";
    pub const DAMAGE_WIDTH: &str = "L, damage width";
    pub const CRUSH_POINTS: &str = "crush points";
    pub const CRUSH: &str = "C, crush depths";
    pub const OFFSET: &str = "D, damage offset";
    pub const PDOF: &str = "PDOF estimated on the vehicle";
    pub const STIFFNESS_A: &str = "A, stiffness";
    pub const STIFFNESS_B: &str = "B, stiffness";
    pub const STIFFNESS_G: &str = "G, stiffness";
    pub const SCRAPE: &str = "s_v, scrape length";
    pub const CORNER_FACE: &str = "corner part: face";
    /// Rows of the result sections that are not fields.
    pub const RUNOUT_METHOD: &str = "run-out method";
    pub const PDOF_CLOCK: &str = "PDOF (clock)";
    pub const PDOF_USED: &str = "PDOF used (clock)";
    pub const PDOF_SOURCE: &str = "  taken from";
    pub const RECONSTRUCTED_CRUSH: &str = "C, reconstructed crush";
}

#[cfg(test)]
mod tests {
    use super::clock_words;

    #[test]
    fn clock_positions_read_as_clocks() {
        for (deg, words) in [
            (65.0, "2:10 o'clock"),
            (0.0, "12:00 o'clock"),
            (90.0, "3:00 o'clock"),
            (-90.0, "9:00 o'clock"),
            (-5.0, "11:50 o'clock"),
            (5.0, "12:10 o'clock"),
            // Just under 1 o'clock rounds to 1:00, not 13:00; just under 12 to 12:00.
            (29.999, "1:00 o'clock"),
            (359.999, "12:00 o'clock"),
        ] {
            assert_eq!(clock_words(f64::to_radians(deg)), words, "{deg} deg");
        }
    }
}
