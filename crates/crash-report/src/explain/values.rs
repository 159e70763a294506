//! Values as the substitutions write them: in the case's units, the
//! computed ones to four significant figures, with the unit conversions
//! written as numbers; and the damage profiles as the damage branch used
//! them.

use super::{Ctx, Fill};
use crate::text::{decimals, show, FIGURES};
use crash_core::case::{Case, Damage, Face, Mode, Oblique, Stiffness};
use crash_core::format::{significant, trim_zeros};
use crash_core::reconstruct::Reconstruction;
use crash_core::units::Dimension;

/// A computed value carried to four significant figures; "−" for negatives.
pub(super) fn n(x: f64) -> String {
    if !x.is_finite() {
        return "—".into();
    }
    let a = x.abs();
    if a < 5e-7 {
        return "0".into();
    }
    signed(x, significant(a, FIGURES))
}

/// An input as given: up to four decimals, trailing zeros dropped.
pub(super) fn g(x: f64) -> String {
    signed(x, trim_zeros(&format!("{:.4}", x.abs())).to_string())
}

/// A magnitude with the sign of `x`, a typographic minus, unless it reads 0.
fn signed(x: f64, magnitude: String) -> String {
    if x < 0.0 && magnitude.chars().any(|c| c.is_ascii_digit() && c != '0') {
        format!("−{magnitude}")
    } else {
        magnitude
    }
}

/// A value placed in an expression: negatives in parentheses.
pub(super) fn p(s: String) -> String {
    if s.starts_with('−') {
        format!("({s})")
    } else {
        s
    }
}

/// One part of a damage profile as used: face, widths, depths, coefficients.
pub(super) struct Part {
    pub face: Face,
    pub widths: Vec<f64>,
    pub crush: Vec<f64>,
    pub stiffness: Stiffness,
}

/// The main profile of vehicle i's damage as the damage branch used it:
/// (segment widths, depths), measured or reconstructed (m).
pub(crate) fn main_profile(case: &Case, rec: &Reconstruction, i: usize) -> Option<(Vec<f64>, Vec<f64>)> {
    let d = case.vehicles[i].damage.as_ref()?;
    if d.profile.is_measured() {
        return Some((d.segment_widths().to_vec(), d.crush().to_vec()));
    }
    let profile = rec.damage.vehicles[i].reconstructed_crush.clone()?;
    let other = case.vehicles[1 - i].damage.as_ref()?;
    // The matching contour's widths: the other's segments, reversed, over
    // this vehicle's damage width (its shape is the other's, reversed).
    let width = if d.width() > 0.0 { d.width() } else { other.width() };
    let widths = other
        .segment_widths()
        .iter()
        .rev()
        .map(|w| w * width / other.width())
        .collect();
    Some((widths, profile))
}

impl Ctx<'_> {
    // ---- values in case units, formatted ----

    pub(super) fn speed(&self, si: f64) -> f64 {
        self.o.dim(si, Dimension::Speed)
    }
    pub(super) fn len(&self, si: f64) -> f64 {
        self.o.dim(si, Dimension::Length)
    }
    pub(super) fn ground(&self, si: f64) -> f64 {
        self.o.distance(si)
    }
    pub(super) fn mass(&self, si: f64) -> f64 {
        self.o.dim(si, Dimension::Mass)
    }
    pub(super) fn energy(&self, si: f64) -> f64 {
        self.o.dim(si, Dimension::Energy)
    }
    /// A given angle: "−49°".
    pub(super) fn ga(&self, rad: f64) -> String {
        p(format!("{}°", g(rad.to_degrees())))
    }
    /// A computed angle: "−115.04°".
    pub(super) fn ca(&self, rad: f64) -> String {
        let d = rad.to_degrees();
        p(signed(d, format!("{:.2}°", d.abs())))
    }
    /// A computed yaw rate: "61.12°/s".
    pub(super) fn cy(&self, rad_s: f64) -> String {
        let d = rad_s.to_degrees();
        p(signed(d, format!("{:.2}°/s", d.abs())))
    }
    /// A result as the readable report prints it.
    pub(super) fn res(&self, si: f64, dim: Dimension) -> String {
        show(Some(self.o.dim(si, dim)), decimals(dim, self.o.0), self.o.display(dim))
    }
    pub(super) fn unit(&self, dim: Dimension) -> &'static str {
        self.o.display(dim)
    }
    /// Lengths in case units, as given, joined: "4, 10, 15".
    pub(super) fn given_lengths(&self, xs: &[f64]) -> String {
        xs.iter().map(|x| g(self.len(*x))).collect::<Vec<_>>().join(", ")
    }
    /// Lengths in case units, computed, joined.
    pub(super) fn computed_lengths(&self, xs: &[f64]) -> String {
        xs.iter().map(|x| n(self.len(*x))).collect::<Vec<_>>().join(", ")
    }

    // ---- unit conversions written into substitutions ----

    /// What the case's units write: `us` in US customary, `metric` in metric.
    pub(super) fn by_units<'t>(&self, us: &'t str, metric: &'t str) -> &'t str {
        if self.us {
            us
        } else {
            metric
        }
    }
    /// An expression `e` put into the conversion its units need (`{}` stands for `e`).
    fn convert(&self, e: &str, us: &str, metric: &str) -> String {
        self.by_units(us, metric).replace("{}", e)
    }
    /// A speed in case units as vehicle lengths per second (in/s, m/s).
    pub(super) fn to_vehicle_rate(&self, e: &str) -> String {
        self.convert(e, "17.6 × {}", "{} / 3.6")
    }
    /// Vehicle lengths per second back to the case's speed unit.
    pub(super) fn vehicle_rate_to_speed(&self, e: &str) -> String {
        self.convert(e, "{} / 17.6", "3.6 × {}")
    }
    /// A speed in case units as ground lengths per second (ft/s, m/s).
    pub(super) fn to_ground_rate(&self, e: &str) -> String {
        self.convert(e, "1.4667 × {}", "{} / 3.6")
    }
    pub(super) fn ground_rate_to_speed(&self, e: &str) -> String {
        self.convert(e, "{} / 1.4667", "3.6 × {}")
    }
    pub(super) fn g_ground(&self) -> &'static str {
        self.by_units("32.174", "9.8067")
    }
    /// A mass from the case's weight or mass: W / g in lb·s²/in (US), kg.
    pub(super) fn mass_expr(&self, si: f64) -> String {
        self.convert(&g(self.mass(si)), "{} / 386.09", "{}")
    }
    /// A vehicle length in ground units ("50 / 12" ft, or m).
    pub(super) fn vehicle_to_ground(&self, e: &str) -> String {
        self.convert(e, "({} / 12)", "{}")
    }
    /// Crush energy over lengths and A, B, G in case units to the energy unit.
    pub(super) fn energy_from_vehicle(&self, e: &str) -> String {
        self.convert(e, "{} / 12", "{}")
    }
    pub(super) fn energy_to_vehicle(&self, e: &str) -> String {
        self.convert(e, "12 × {}", "{}")
    }
    pub(super) fn note_speed_vehicle(&self) -> &'static str {
        self.by_units(
            "lengths in in, W in lb, g = 386.09 in/s², 1 mph = 17.6 in/s",
            "lengths in m, M in kg, 1 km/h = 1/3.6 m/s",
        )
    }
    pub(super) fn note_speed_ground(&self) -> &'static str {
        self.by_units(
            "distances in ft, g = 32.174 ft/s², 1 mph = 1.4667 ft/s",
            "distances in m, g = 9.8067 m/s², 1 km/h = 1/3.6 m/s",
        )
    }

    /// The step of a speed computed as `root` in vehicle lengths per second
    /// (√ of an energy over a mass), its result `si`.
    pub(super) fn vehicle_speed(&self, root: &str, si: f64) -> Fill {
        Fill::new(
            self.vehicle_rate_to_speed(root),
            self.res(si, Dimension::Speed),
            self.note_speed_vehicle(),
        )
    }

    /// The step of 4.5a, h = y cos φ − x sin φ, from the crush centroid
    /// (x, y) in body axes (m) and φ as substituted.
    pub(super) fn lever_arm(&self, centroid: (f64, f64), phi: &str, h: f64, note: impl Into<String>) -> Fill {
        let (x, y) = (p(n(self.len(centroid.0))), p(n(self.len(centroid.1))));
        Fill::new(
            format!("{y} cos{phi} − {x} sin{phi}"),
            self.res(h, Dimension::Length),
            note,
        )
    }

    // ---- the damage as used ----

    /// ξ_n of a damage: the face's normal, or the corner's mean direction.
    pub(super) fn normal_text(&self, d: &Damage) -> String {
        match &d.corner {
            None => self.ga(d.face.normal()),
            Some(_) => self.ca(d.surface_normal()),
        }
    }
    pub(super) fn a_value(&self, s: Stiffness) -> f64 {
        self.o.dim(s.A, Dimension::ForcePerLength)
    }
    pub(super) fn b_value(&self, s: Stiffness) -> f64 {
        self.o.dim(s.B, Dimension::ForcePerArea)
    }
    pub(super) fn g_value(&self, s: Stiffness) -> f64 {
        self.o.dim(s.G, Dimension::Force)
    }

    /// The parts of vehicle i's damage as the damage branch used them: the
    /// measured profile, or the contour reconstructed for it.
    pub(super) fn parts(&self, i: usize) -> Option<Vec<Part>> {
        let d = self.case.vehicles[i].damage.as_ref()?;
        let (widths, crush) = main_profile(self.case, self.rec, i)?;
        let mut parts = vec![Part {
            face: d.face,
            widths,
            crush,
            stiffness: d.stiffness,
        }];
        if let Some(c) = &d.corner {
            parts.push(Part {
                face: c.face,
                widths: c.segment_widths().to_vec(),
                crush: c.crush().to_vec(),
                stiffness: c.stiffness,
            });
        }
        Some(parts)
    }

    /// CRASH3's treatment of oblique force (the factor 1 + tan² α on the
    /// crush as measured) rather than the crush converted to the force.
    pub(super) fn factor_mode(&self) -> bool {
        self.rec.mode == Mode::Crash3 || self.case.options.oblique == Oblique::Factor
    }
}
