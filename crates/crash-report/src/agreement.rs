//! The pair-agreement check as the reports show it: how each pair was
//! judged and, for the pairs that disagree, the inputs that would move them
//! most, with the suggestion to run `crash refine`.
//!
//! The data are `crash_outputs::agreement`'s (re-exported here): the
//! verdicts come from `crash_core::agreement`, the drivers from `crash-mc`'s
//! finite differences over the inputs; the command layer fills
//! [`AgreementNotes`] and passes it in.

use crate::text::{Style, FIGURES};
use crash_core::format::{significant, significant_signed, trim_zeros};
use std::fmt::Write;

pub use crash_outputs::agreement::{AgreementNotes, Basis, CombinedRow, Driver, PairNote};

/// The combined estimates as a text table.
pub fn combined_text(s: &mut String, notes: &AgreementNotes, style: Style) {
    if notes.combined.is_empty() {
        return;
    }
    let _ = writeln!(s);
    let _ = writeln!(
        s,
        "{}",
        style.heading("Combined estimates (each branch weighted by its total variance)")
    );
    let _ = writeln!(
        s,
        "  {}; docs/monte-carlo.md (combined estimates).",
        if notes.combined_inputs_exact {
            "Model-error priors only: the case states no uncertain input"
        } else {
            "Model-error priors and the stated inputs' spread"
        }
    );
    let _ = writeln!(
        s,
        "  {:<40} {:>17} {:>17} {:>6} {:>17} {:>17}",
        "quantity", "site ± sd", "damage ± sd", "w_site", "combined ± sd", "95 %"
    );
    for c in &notes.combined {
        let pm = |v: f64, sd: f64| format!("{} ± {}", num(v), num(sd));
        let _ = writeln!(
            s,
            "  {:<40} {:>17} {:>17} {:>6.2} {:>17} {:>17} {}",
            c.quantity,
            pm(c.site, c.site_sd),
            pm(c.damage, c.damage_sd),
            c.site_weight,
            pm(c.combined, c.sd),
            format!("{} – {}", num(c.low95), num(c.high95)),
            c.unit
        );
    }
}

/// What the drivers' numbers are, in words.
pub fn basis_text(notes: &AgreementNotes) -> &'static str {
    match notes.basis {
        Basis::Stated => "Change of damage − site for one stated sd of each uncertain input",
        Basis::Typical => {
            "Change of damage − site for one typical measurement uncertainty of each input, as docs/output.md lists them (the case states none)"
        }
    }
}

/// The suggestion that ends the section.
pub fn next_step(notes: &AgreementNotes) -> String {
    let case = notes.case_path.as_deref().unwrap_or("CASE");
    match notes.basis {
        Basis::Stated => format!(
            "Run `crash refine {case}` to adjust the uncertain inputs within their uncertainty so that the pairs agree, or to learn that they cannot."
        ),
        Basis::Typical => format!(
            "Give these inputs the uncertainty of their measurement (e.g. friction = {{ value = 0.7, sd = 0.05 }}, docs/uncertainty.md) and run `crash refine {case}` to reconcile the pairs within it."
        ),
    }
}

/// A number to four significant digits ("0.7512", "25.21", "33038").
pub(crate) fn num(x: f64) -> String {
    significant(x, FIGURES)
}

/// The same with a `+` before a positive number.
fn signed(x: f64) -> String {
    significant_signed(x, FIGURES)
}

/// Up to four significant digits without trailing zeros ("5", "2.7", "0.05").
pub(crate) fn short(x: f64) -> String {
    trim_zeros(&num(x)).to_string()
}

fn with_unit(x: String, unit: &str) -> String {
    if unit.is_empty() {
        x
    } else {
        format!("{x} {unit}")
    }
}

/// `vehicle[1].damage.stiffness.B (sd 6 lb/in^2): -4661 lb per sd`.
pub fn driver_text(d: &Driver, pair_unit: &str) -> String {
    format!(
        "{} (sd {}): {} per sd",
        d.input,
        with_unit(short(d.sd), &d.unit),
        with_unit(signed(d.effect), pair_unit)
    )
}

/// The section of the readable report that follows the warnings: for each
/// pair that disagrees, the inputs that would move it most; then the next step.
pub fn text_section(s: &mut String, notes: &AgreementNotes, style: Style) {
    if notes.disagreeing().next().is_none() {
        return;
    }
    let _ = writeln!(s);
    let _ = writeln!(
        s,
        "{}",
        style.heading("The inputs that would move the pairs that disagree most")
    );
    let _ = writeln!(s, "  {}.", basis_text(notes));
    for p in notes.disagreeing() {
        let _ = writeln!(
            s,
            "  {} (difference {}, ±{} allowed):",
            p.quantity,
            with_unit(signed(p.verdict.difference), &p.unit),
            with_unit(num(p.verdict.limit), &p.unit)
        );
        if p.drivers.is_empty() {
            let _ = writeln!(s, "    (no input of the case moves it)");
        }
        for d in &p.drivers {
            let _ = writeln!(s, "    {}", driver_text(d, &p.unit));
        }
    }
    let _ = writeln!(s, "  {}", next_step(notes));
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers() {
        assert_eq!(num(-4661.2), "-4661");
        assert_eq!(num(0.05), "0.05000");
        assert_eq!(signed(2.5), "+2.500");
        assert_eq!(
            (short(5.0), short(2.7), short(0.05), short(1200.0)),
            ("5".into(), "2.7".into(), "0.05".into(), "1200".into())
        );
        let d = Driver {
            input: "vehicle[1].trajectory.friction".into(),
            unit: String::new(),
            sd: 0.05,
            effect: -1.25,
        };
        assert_eq!(
            driver_text(&d, "mph"),
            "vehicle[1].trajectory.friction (sd 0.05): -1.250 mph per sd"
        );
    }
}
