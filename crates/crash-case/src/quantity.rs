//! Quantities written as `"value unit"` strings: `"35 mph"`, `"12.5 in"`.
//!
//! Every factor is built from the exact constants of
//! [`crash_core::units`]; the result is always SI.

use crash_core::units::{Dimension, DEGREE, FOOT, G, INCH, KMH, MILE, MPH, POUND_FORCE, POUND_MASS};

/// The knot: 1852 m per hour exactly (international nautical mile, 1929).
const KNOT: f64 = 1852.0 / 3600.0;
/// The slug: 1 lbf·s²/ft.
const SLUG: f64 = POUND_FORCE / FOOT;

/// Known units by normalized spelling (see [`normalize`]): dimension and
/// SI value of one unit. One spelling may have several dimensions (`lb`).
const UNITS: &[(&str, Dimension, f64)] = {
    use Dimension::*;
    &[
        // mass; a pound in a weight or mass key is a pound mass
        ("kg", Mass, 1.0),
        ("g", Mass, 1e-3),
        ("t", Mass, 1e3),
        ("tonne", Mass, 1e3),
        ("lb", Mass, POUND_MASS),
        ("lbm", Mass, POUND_MASS),
        ("lbs", Mass, POUND_MASS),
        ("slug", Mass, SLUG),
        // length
        ("m", Length, 1.0),
        ("cm", Length, 0.01),
        ("mm", Length, 1e-3),
        ("km", Length, 1e3),
        ("in", Length, INCH),
        ("inch", Length, INCH),
        ("inches", Length, INCH),
        ("ft", Length, FOOT),
        ("foot", Length, FOOT),
        ("feet", Length, FOOT),
        ("yd", Length, 3.0 * FOOT),
        ("mi", Length, MILE),
        // speed
        ("m/s", Speed, 1.0),
        ("km/h", Speed, KMH),
        ("km/hr", Speed, KMH),
        ("kph", Speed, KMH),
        ("kmh", Speed, KMH),
        ("mph", Speed, MPH),
        ("mi/h", Speed, MPH),
        ("ft/s", Speed, FOOT),
        ("fps", Speed, FOOT),
        ("kn", Speed, KNOT),
        ("kt", Speed, KNOT),
        ("knot", Speed, KNOT),
        ("knots", Speed, KNOT),
        // angle; a clock direction is 30° an hour (12 o'clock = 0°)
        ("deg", Angle, DEGREE),
        ("°", Angle, DEGREE),
        ("degree", Angle, DEGREE),
        ("degrees", Angle, DEGREE),
        ("rad", Angle, 1.0),
        ("oclock", Angle, 30.0 * DEGREE),
        // yaw rate
        ("deg/s", YawRate, DEGREE),
        ("°/s", YawRate, DEGREE),
        ("rad/s", YawRate, 1.0),
        ("rpm", YawRate, std::f64::consts::TAU / 60.0),
        // energy
        ("J", Energy, 1.0),
        ("kJ", Energy, 1e3),
        ("N·m", Energy, 1.0),
        ("Nm", Energy, 1.0),
        ("ft·lb", Energy, FOOT * POUND_FORCE),
        ("ft·lbf", Energy, FOOT * POUND_FORCE),
        ("ftlb", Energy, FOOT * POUND_FORCE),
        ("ftlbf", Energy, FOOT * POUND_FORCE),
        ("lb·ft", Energy, FOOT * POUND_FORCE),
        ("lbf·ft", Energy, FOOT * POUND_FORCE),
        ("in·lb", Energy, INCH * POUND_FORCE),
        ("in·lbf", Energy, INCH * POUND_FORCE),
        ("lb·in", Energy, INCH * POUND_FORCE),
        ("lbf·in", Energy, INCH * POUND_FORCE),
        // force; a pound in a force key is a pound force
        ("N", Force, 1.0),
        ("kN", Force, 1e3),
        ("lb", Force, POUND_FORCE),
        ("lbf", Force, POUND_FORCE),
        ("kgf", Force, G),
        // stiffness A: force per unit width
        ("N/m", ForcePerLength, 1.0),
        ("kN/m", ForcePerLength, 1e3),
        ("N/cm", ForcePerLength, 1e2),
        ("N/mm", ForcePerLength, 1e3),
        ("lb/in", ForcePerLength, POUND_FORCE / INCH),
        ("lbf/in", ForcePerLength, POUND_FORCE / INCH),
        // stiffness B: force per unit width per unit crush
        ("N/m^2", ForcePerArea, 1.0),
        ("kN/m^2", ForcePerArea, 1e3),
        ("MN/m^2", ForcePerArea, 1e6),
        ("N/cm^2", ForcePerArea, 1e4),
        ("N/mm^2", ForcePerArea, 1e6),
        ("lb/in^2", ForcePerArea, POUND_FORCE / (INCH * INCH)),
        ("lbf/in^2", ForcePerArea, POUND_FORCE / (INCH * INCH)),
        // yaw moment of inertia
        ("kg·m^2", Inertia, 1.0),
        ("N·m·s^2", Inertia, 1.0),
        ("lb·ft·s^2", Inertia, POUND_FORCE * FOOT),
        ("lbf·ft·s^2", Inertia, POUND_FORCE * FOOT),
        ("ft·lb·s^2", Inertia, POUND_FORCE * FOOT),
        ("ft·lbf·s^2", Inertia, POUND_FORCE * FOOT),
        ("slug·ft^2", Inertia, SLUG * FOOT * FOOT),
        ("lb·in·s^2", Inertia, POUND_FORCE * INCH),
        ("lbf·in·s^2", Inertia, POUND_FORCE * INCH),
        ("in·lb·s^2", Inertia, POUND_FORCE * INCH),
        // slope of the barrier line dV/dC: speed per unit crush
        ("mph/in", SpeedPerLength, MPH / INCH),
        ("mph/ft", SpeedPerLength, MPH / FOOT),
        ("ft/s/in", SpeedPerLength, FOOT / INCH),
        ("km/h/cm", SpeedPerLength, KMH / 0.01),
        ("kph/cm", SpeedPerLength, KMH / 0.01),
        ("km/h/m", SpeedPerLength, KMH),
        ("kph/m", SpeedPerLength, KMH),
        ("m/s/m", SpeedPerLength, 1.0),
        ("m/s/cm", SpeedPerLength, 100.0),
        ("1/s", SpeedPerLength, 1.0),
        ("/s", SpeedPerLength, 1.0),
        ("s^-1", SpeedPerLength, 1.0),
        // times (an event data recorder's, issue 12)
        ("s", Time, 1.0),
        ("ms", Time, 0.001),
        // pure numbers
        ("%", Ratio, 0.01),
    ]
};

/// Common units of a dimension, for messages.
fn hint(dim: Dimension) -> &'static str {
    use Dimension::*;
    match dim {
        Mass => "lb, kg",
        Length => "in, ft, m, cm, mm",
        Speed => "mph, km/h, m/s, ft/s, kn",
        Angle => "deg, rad",
        YawRate => "deg/s, rad/s, rpm",
        Energy => "ft·lb, J, kJ",
        Force => "lb, N, kN",
        ForcePerLength => "lb/in, N/m, kN/m",
        ForcePerArea => "lb/in^2, N/m^2, kN/m^2",
        Inertia => "lb·ft·s^2, kg·m^2",
        SpeedPerLength => "mph/in, km/h/cm, m/s/m, 1/s",
        Ratio => "a bare number, or %",
        Time => "s, ms",
    }
}

/// What a unit of `dim` measures, as in "kg is a mass".
fn noun(dim: Dimension) -> &'static str {
    use Dimension::*;
    match dim {
        Mass => "a mass",
        Length => "a length",
        Speed => "a speed",
        Angle => "an angle",
        YawRate => "a yaw rate",
        Energy => "an energy",
        Force => "a force",
        ForcePerLength => "a force per length",
        ForcePerArea => "a force per area",
        Inertia => "a moment of inertia",
        SpeedPerLength => "a speed per length",
        Ratio => "a fraction",
        Time => "a time",
    }
}

/// "expected a speed (mph, km/h, m/s, ft/s, kn)".
pub(crate) fn expected(dim: Dimension) -> String {
    format!("expected {} ({})", dim.describe(), hint(dim))
}

/// Spelling-tolerant form of a unit: `²` → `^2`; spaces, `*`, `·`, `⋅`,
/// `×` and `-` between factors → `·`; no parentheses or apostrophes.
fn normalize(unit: &str) -> String {
    let unit = unit.replace('²', "^2").replace('³', "^3").replace("^-", "^\u{0}");
    let mut out = String::with_capacity(unit.len());
    for c in unit.chars() {
        match c {
            ' ' | '\t' | '*' | '·' | '⋅' | '×' | '-' | '\u{2009}' | '\u{a0}' => {
                if !out.is_empty() && !out.ends_with(['·', '/', '^']) {
                    out.push('·');
                }
            }
            '(' | ')' | '\'' | '’' => {}
            '/' | '^' => {
                if out.ends_with('·') {
                    out.pop();
                }
                out.push(c);
            }
            '\u{0}' => out.push('-'),
            c => out.push(c),
        }
    }
    while out.ends_with('·') {
        out.pop();
    }
    out
}

/// The SI value of one `unit` of dimension `dim`, or why not.
///
/// An exact spelling wins; otherwise a case-insensitive match is used when
/// it is unambiguous (`MPH`, `Kg`; but `KN` could be kN or kn). A force
/// given for a mass is a weight: it is divided by standard gravity.
fn unit_factor(unit: &str, dim: Dimension) -> Result<f64, String> {
    let norm = normalize(unit);
    let exact: Vec<_> = UNITS.iter().filter(|(s, _, _)| *s == norm).collect();
    let candidates = if exact.is_empty() {
        let folded: Vec<_> = UNITS
            .iter()
            .filter(|(s, _, _)| s.to_lowercase() == norm.to_lowercase())
            .collect();
        let of_dim: Vec<_> = folded.iter().copied().filter(|(_, d, _)| *d == dim).collect();
        if of_dim.len() == 1 {
            of_dim
        } else {
            folded
        }
    } else {
        exact
    };
    if let Some((_, _, f)) = candidates.iter().find(|(_, d, _)| *d == dim) {
        return Ok(*f);
    }
    if dim == Dimension::Mass {
        if let Some((_, _, f)) = candidates.iter().find(|(_, d, _)| *d == Dimension::Force) {
            return Ok(f / G);
        }
    }
    let mut dims: Vec<Dimension> = Vec::new();
    for (_, d, _) in &candidates {
        if !dims.contains(d) {
            dims.push(*d);
        }
    }
    match dims.as_slice() {
        [] => Err(format!("unknown unit {unit:?}; {}", expected(dim))),
        [d] => Err(format!("{unit} is {}; {}", noun(*d), expected(dim))),
        _ => Err(format!("{unit} is ambiguous here; {}", expected(dim))),
    }
}

/// Split `"35 mph"` into the number and the unit text (trimmed).
fn split_number(text: &str) -> Option<(f64, &str)> {
    let text = text.trim();
    let numeric = text
        .char_indices()
        .take_while(|(_, c)| c.is_ascii_digit() || matches!(c, '+' | '-' | '.' | 'e' | 'E'))
        .map(|(i, c)| i + c.len_utf8())
        .last()?;
    // The longest prefix that is a number ("3e3 lb", but "2 em" stops at 2).
    (1..=numeric)
        .rev()
        .filter(|&end| text.is_char_boundary(end))
        .find_map(|end| text[..end].parse::<f64>().ok().map(|x| (x, text[end..].trim())))
}

/// The SI value of a quantity string of dimension `dim`.
///
/// A string holding a bare number (`"35"`) is in the case's units: one of
/// those is worth `bare` SI units.
pub(crate) fn parse(text: &str, dim: Dimension, bare: f64) -> Result<f64, String> {
    let lower = text.trim().to_ascii_lowercase();
    let lower = lower.trim_start_matches(['+', '-']);
    if lower.starts_with("nan") || lower.starts_with("inf") {
        return Err("not a finite number".into());
    }
    let Some((number, unit)) = split_number(text) else {
        return Err(format!("not a number with a unit; {}", expected(dim)));
    };
    let factor = if unit.is_empty() { bare } else { unit_factor(unit, dim)? };
    if dim == Dimension::Angle && normalize(unit) == "oclock" {
        // A clock direction: 12 is dead ahead, 1 to under 13 (12.5 = 15°).
        if !(1.0..13.0).contains(&number) {
            return Err("a clock direction is from 1 to 12 o'clock".into());
        }
        return Ok((number % 12.0) * factor);
    }
    let value = number * factor;
    if value.is_finite() {
        Ok(value)
    } else {
        Err("not a finite number".into())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use crash_core::units::FOOT_POUND;
    use Dimension::*;

    /// SI value of `text`, with bare numbers marked as 1 SI unit.
    fn si(text: &str, dim: Dimension) -> f64 {
        parse(text, dim, 1.0).unwrap_or_else(|e| panic!("{text}: {e}"))
    }

    #[test]
    fn normalized_spellings() {
        assert_eq!(normalize("kg m^2"), "kg·m^2");
        assert_eq!(normalize("kg*m²"), "kg·m^2");
        assert_eq!(normalize("lb-ft-s^2"), "lb·ft·s^2");
        assert_eq!(normalize("km / h"), "km/h");
        assert_eq!(normalize("s^-1"), "s^-1");
        assert_eq!(normalize("(m/s)/m"), "m/s/m");
        assert_eq!(normalize("o'clock"), "oclock");
    }

    #[test]
    fn masses() {
        // 1 lb = 0.453 592 37 kg exactly.
        assert_relative_eq!(si("3300 lb", Mass), 1496.854821, max_relative = 1e-12);
        assert_relative_eq!(si("3300 lbm", Mass), 3300.0 * 0.453_592_37, max_relative = 1e-15);
        assert_relative_eq!(si("1500 kg", Mass), 1500.0);
        assert_relative_eq!(si("1500000 g", Mass), 1500.0, max_relative = 1e-15);
        assert_relative_eq!(si("1.5 t", Mass), 1500.0);
        // A weight in lbf or N is a mass times g.
        assert_relative_eq!(si("3300 lbf", Mass), 3300.0 * 0.453_592_37, max_relative = 1e-15);
        assert_relative_eq!(si("9806.65 N", Mass), 1000.0, max_relative = 1e-15);
    }

    #[test]
    fn lengths() {
        assert_relative_eq!(si("12.5 in", Length), 0.3175, max_relative = 1e-15);
        assert_relative_eq!(si("32 cm", Length), 0.32, max_relative = 1e-15);
        assert_relative_eq!(si("320 mm", Length), 0.32, max_relative = 1e-15);
        assert_relative_eq!(si("40 ft", Length), 12.192, max_relative = 1e-15);
        assert_relative_eq!(si("12 m", Length), 12.0);
        assert_relative_eq!(si("0.5 km", Length), 500.0);
        assert_relative_eq!(si("2 yd", Length), 1.8288, max_relative = 1e-15);
        assert_relative_eq!(si("1 mi", Length), 1609.344, max_relative = 1e-15);
    }

    #[test]
    fn speeds() {
        // 35 mph = 35 × 1609.344 / 3600 m/s.
        assert_relative_eq!(si("35 mph", Speed), 15.6464, max_relative = 1e-12);
        assert_relative_eq!(si("56 km/h", Speed), 15.555_555_555_555_555, max_relative = 1e-15);
        assert_relative_eq!(si("56 kph", Speed), 56.0 / 3.6, max_relative = 1e-15);
        assert_relative_eq!(si("10 m/s", Speed), 10.0);
        assert_relative_eq!(si("10 ft/s", Speed), 3.048, max_relative = 1e-15);
        assert_relative_eq!(si("10 fps", Speed), 3.048, max_relative = 1e-15);
        assert_relative_eq!(si("10 kn", Speed), 18520.0 / 3600.0, max_relative = 1e-15);
        assert_relative_eq!(si("35MPH", Speed), 15.6464, max_relative = 1e-12);
    }

    #[test]
    fn angles_and_yaw_rates() {
        assert_relative_eq!(si("30 deg", Angle), std::f64::consts::PI / 6.0, max_relative = 1e-15);
        assert_relative_eq!(si("30°", Angle), std::f64::consts::PI / 6.0, max_relative = 1e-15);
        assert_relative_eq!(si("0.5 rad", Angle), 0.5);
        assert_relative_eq!(
            si("3 o'clock", Angle),
            std::f64::consts::FRAC_PI_2,
            max_relative = 1e-15
        );
        assert_relative_eq!(
            si("90 deg/s", YawRate),
            std::f64::consts::FRAC_PI_2,
            max_relative = 1e-15
        );
        assert_relative_eq!(si("2 rad/s", YawRate), 2.0);
        assert_relative_eq!(si("60 rpm", YawRate), std::f64::consts::TAU, max_relative = 1e-15);
    }

    #[test]
    fn energies_and_forces() {
        // 1 ft·lbf = 0.3048 m × 4.448 221 615 260 5 N = 1.355 817 948 331 4 J.
        let ftlb = 1.355_817_948_331_400_4;
        for spelling in ["ft·lb", "ft-lb", "ft*lb", "ftlb", "lb·ft", "ft lb", "ft·lbf"] {
            assert_relative_eq!(
                si(&format!("1000 {spelling}"), Energy),
                1000.0 * ftlb,
                max_relative = 1e-14
            );
        }
        assert_relative_eq!(si("12 in·lb", Energy), ftlb, max_relative = 1e-14);
        assert_relative_eq!(si("5 kJ", Energy), 5000.0);
        assert_relative_eq!(si("5 J", Energy), 5.0);
        assert_relative_eq!(FOOT_POUND, ftlb, max_relative = 1e-15);
        // 1 lbf = 0.453 592 37 kg × 9.806 65 m/s² = 4.448 221 615 260 5 N.
        assert_relative_eq!(si("100 lb", Force), 444.822_161_526_05, max_relative = 1e-14);
        assert_relative_eq!(si("100 lbf", Force), 444.822_161_526_05, max_relative = 1e-14);
        assert_relative_eq!(si("3 kN", Force), 3000.0);
        assert_relative_eq!(si("3 N", Force), 3.0);
    }

    #[test]
    fn stiffness_units() {
        // 356 lb/in = 356 × 4.448 221 615 260 5 N / 0.0254 m = 1583.566 895 03 N / 0.0254 m.
        assert_relative_eq!(si("356 lb/in", ForcePerLength), 62_345.153_348, max_relative = 1e-11);
        assert_relative_eq!(si("62 kN/m", ForcePerLength), 62_000.0);
        assert_relative_eq!(si("62 N/m", ForcePerLength), 62.0);
        // 34 lb/in² = 34 × 4.448 221 615 260 5 / 0.0254² = 151.239 534 9 / 0.000 645 16 = 234 421.748 N/m².
        let b = 34.0 * 4.448_221_615_260_5 / (0.0254 * 0.0254);
        for spelling in ["lb/in^2", "lb/in²", "lbf/in^2"] {
            assert_relative_eq!(si(&format!("34 {spelling}"), ForcePerArea), b, max_relative = 1e-14);
        }
        assert_relative_eq!(b, 234_421.748, max_relative = 1e-8);
        for spelling in ["kN/m^2", "kN/m²"] {
            assert_relative_eq!(si(&format!("770 {spelling}"), ForcePerArea), 770_000.0);
        }
        for spelling in ["N/m^2", "N/m²"] {
            assert_relative_eq!(si(&format!("770 {spelling}"), ForcePerArea), 770.0);
        }
        // G is a force: lb or N.
        assert_relative_eq!(si("970 lb", Force), 970.0 * 4.448_221_615_260_5, max_relative = 1e-14);
    }

    #[test]
    fn inertias_and_slopes() {
        // 1 lb·ft·s² (lbf) = 1 slug·ft² = 1.355 817 948 kg·m² (NIST SP 811).
        for spelling in ["lb·ft·s^2", "lb ft s^2", "lb-ft-s²", "lb*ft*s^2", "slug ft^2"] {
            assert_relative_eq!(
                si(&format!("2 {spelling}"), Inertia),
                2.0 * 1.355_817_948_331_4,
                max_relative = 1e-12
            );
        }
        for spelling in ["kg·m^2", "kg*m^2", "kg m^2", "kg m²", "kg·m²"] {
            assert_relative_eq!(si(&format!("2500 {spelling}"), Inertia), 2500.0);
        }
        // 1.2 mph/in = 1.2 × 0.44704 / 0.0254 = 21.12 /s.
        assert_relative_eq!(si("1.2 mph/in", SpeedPerLength), 21.12, max_relative = 1e-14);
        assert_relative_eq!(si("2 km/h/cm", SpeedPerLength), 2.0 / 3.6 / 0.01, max_relative = 1e-14);
        assert_relative_eq!(si("200 km/h/m", SpeedPerLength), 200.0 / 3.6, max_relative = 1e-14);
        assert_relative_eq!(si("20 m/s/m", SpeedPerLength), 20.0);
        assert_relative_eq!(si("20 1/s", SpeedPerLength), 20.0);
    }

    #[test]
    fn ratios() {
        assert_relative_eq!(si("25 %", Ratio), 0.25);
        assert_relative_eq!(si("0.7", Ratio), 0.7);
    }

    #[test]
    fn bare_number_string_uses_the_case_unit() {
        assert_relative_eq!(parse("35", Speed, MPH).unwrap(), 15.6464, max_relative = 1e-12);
        assert_relative_eq!(parse(" -2.5e1 ", Angle, DEGREE).unwrap(), -25.0 * DEGREE);
    }

    #[test]
    fn wrong_dimension_is_refused() {
        assert_eq!(
            parse("30 kg", Speed, 1.0).unwrap_err(),
            "kg is a mass; expected a speed (mph, km/h, m/s, ft/s, kn)"
        );
        assert_eq!(
            parse("12 in", Speed, 1.0).unwrap_err(),
            "in is a length; expected a speed (mph, km/h, m/s, ft/s, kn)"
        );
        assert!(parse("30 mph", Length, 1.0).unwrap_err().starts_with("mph is a speed;"));
        assert!(parse("30 J", Force, 1.0).unwrap_err().starts_with("J is an energy;"));
    }

    #[test]
    fn ambiguous_case_fold_is_refused() {
        // kN (force) or kn (knot): "KN" is neither exactly.
        assert!(parse("3 KN", Energy, 1.0).unwrap_err().contains("ambiguous"));
        // but the dimension decides when only one fits.
        assert_relative_eq!(parse("3 KN", Force, 1.0).unwrap(), 3000.0);
        assert_relative_eq!(parse("3 KN", Speed, 1.0).unwrap(), 3.0 * KNOT);
    }

    #[test]
    fn garbage_is_refused() {
        for text in [
            "fast",
            "",
            "mph",
            "30 furlongs",
            ". mph",
            "e3 mph",
            "1..2 mph",
            "35 mph mph",
        ] {
            assert!(parse(text, Speed, 1.0).is_err(), "{text}");
        }
        assert_eq!(
            parse("30 furlongs", Speed, 1.0).unwrap_err(),
            "unknown unit \"furlongs\"; expected a speed (mph, km/h, m/s, ft/s, kn)"
        );
    }

    #[test]
    fn nan_and_infinity_are_refused() {
        for text in ["nan", "NaN mph", "inf", "-inf mph", "+infinity", "1e400 mph"] {
            assert_eq!(parse(text, Speed, 1.0).unwrap_err(), "not a finite number", "{text}");
        }
        assert_eq!(parse("1e308 mi", Length, 1.0).unwrap_err(), "not a finite number");
    }
}
