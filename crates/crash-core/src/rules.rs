//! The rules a case's inputs keep, written once. The case files
//! (`crash-case`) and the batch rows (`crash-batch`) both check their
//! fields through these, so that a rule lives in one place and a CSV row and
//! a case file are refused with the same words (issue 11).

/// An interval a value must lie in (SI units; the bounds used are 0 and
/// pure numbers, so they read the same in every unit system).
#[derive(Clone, Copy, Debug)]
pub struct Interval {
    /// Lower bound and whether it is allowed.
    lo: Option<(f64, bool)>,
    /// Upper bound and whether it is allowed.
    hi: Option<(f64, bool)>,
}

impl Interval {
    /// Any number.
    pub const ANY: Interval = Interval { lo: None, hi: None };
    /// `x > 0`.
    pub const POSITIVE: Interval = Interval {
        lo: Some((0.0, false)),
        hi: None,
    };
    /// `x ≥ 0`.
    pub const NON_NEGATIVE: Interval = Interval {
        lo: Some((0.0, true)),
        hi: None,
    };

    /// `x ≥ lo`.
    pub const fn at_least(lo: f64) -> Interval {
        Interval {
            lo: Some((lo, true)),
            hi: None,
        }
    }

    /// `lo < x ≤ hi` or `lo ≤ x < hi` and so on: `(bound, allowed)`.
    pub const fn new(lo: (f64, bool), hi: (f64, bool)) -> Interval {
        Interval {
            lo: Some(lo),
            hi: Some(hi),
        }
    }

    /// Whether `x` keeps the rule.
    pub fn contains(self, x: f64) -> bool {
        let lo = match self.lo {
            None => true,
            Some((b, incl)) => x > b || (incl && x >= b),
        };
        let hi = match self.hi {
            None => true,
            Some((b, incl)) => x < b || (incl && x <= b),
        };
        lo && hi
    }

    /// The bounds as a closed interval, ±∞ where open: what a truncated
    /// distribution of the field is cut to (an excluded bound is taken as
    /// closed; a sample falls on it with probability zero).
    pub fn bounds(self) -> (f64, f64) {
        (
            self.lo.map_or(f64::NEG_INFINITY, |(b, _)| b),
            self.hi.map_or(f64::INFINITY, |(b, _)| b),
        )
    }

    /// "must be > 0 and ≤ 2".
    pub fn describe(self) -> String {
        let lo = self
            .lo
            .map(|(b, incl)| format!("{} {}", if incl { "≥" } else { ">" }, crate::format::shortest(b)));
        let hi = self
            .hi
            .map(|(b, incl)| format!("{} {}", if incl { "≤" } else { "<" }, crate::format::shortest(b)));
        let parts: Vec<String> = lo.into_iter().chain(hi).collect();
        format!("must be {}", parts.join(" and "))
    }
}

/// A choice written as a word in a case file (`mode = "crash3"`): each
/// enum lists its words once, so the case layers decode it by name, not by
/// position (issue 11).
pub trait Word: Copy + 'static {
    /// Every word and its value; the first is the default where there is one.
    const WORDS: &'static [(&'static str, Self)];

    /// The words alone, for messages.
    fn words() -> Vec<&'static str> {
        Self::WORDS.iter().map(|(w, _)| *w).collect()
    }

    /// The value of a word (already lower-cased), if it is one.
    fn from_word(word: &str) -> Option<Self> {
        Self::WORDS.iter().find(|(w, _)| *w == word).map(|(_, v)| *v)
    }
}

/// A yes/no field as a batch row writes it (`true`, `false`, `yes`, `no`).
impl Word for bool {
    const WORDS: &'static [(&'static str, Self)] = &[("true", true), ("false", false), ("yes", true), ("no", false)];
}

impl Word for crate::case::Mode {
    const WORDS: &'static [(&'static str, Self)] = &[("revised", Self::Revised), ("crash3", Self::Crash3)];
}

impl Word for crate::case::Face {
    const WORDS: &'static [(&'static str, Self)] = &[
        ("front", Self::Front),
        ("rear", Self::Rear),
        ("left", Self::Left),
        ("right", Self::Right),
    ];
}

impl Word for crate::units::UnitSystem {
    const WORDS: &'static [(&'static str, Self)] = &[("us", Self::Us), ("metric", Self::Metric)];
}

impl Word for crate::case::Oblique {
    const WORDS: &'static [(&'static str, Self)] = &[("convert", Self::Convert), ("factor", Self::Factor)];
}

impl Word for crate::case::ReboundFactor {
    const WORDS: &'static [(&'static str, Self)] = &[("barrier", Self::Barrier), ("full", Self::Full)];
}

impl Word for crate::case::LeverArm {
    const WORDS: &'static [(&'static str, Self)] = &[("mean", Self::Mean), ("geometric", Self::Geometric)];
}

/// Tyre–road friction μ: (0, 2] (dry asphalt 0.7–0.9; above 1.2 is
/// flagged as implausible, not refused).
pub const FRICTION: Interval = Interval::new((0.0, false), (2.0, true));

/// A fraction such as the braking θ: [0, 1].
pub const FRACTION: Interval = Interval::new((0.0, true), (1.0, true));

/// A road's grade (rise over run): [−1, 1], i.e. within ±45°; beyond it
/// is a typing error for a road.
pub const GRADE: Interval = Interval::new((-1.0, true), (1.0, true));

/// A free wheel's rolling resistance as a fraction of its load: [0, 0.1]
/// (DOMAIN.md: 0.01–0.02 free rolling; 0.1 is already a dragging wheel).
pub const ROLLING_RESISTANCE: Interval = Interval::new((0.0, true), (0.1, true));

/// A coefficient of restitution given as an option: [0, 1) (1 would be a
/// perfectly elastic impact, which crush cannot give).
pub const RESTITUTION: Interval = Interval::new((0.0, true), (1.0, false));

/// The cap on ρ* of the revised spin solution (1.9): (0, 0.30]. Above the
/// paper's 0.30 the α5 cubic grows fast and the closed loop can have
/// several fixed points (the differential tests found the solver and the
/// plain iteration choosing different ones).
pub const RHO_CAP: Interval = Interval::new((0.0, false), (crate::spin::PAPER_RHO_CAP, true));

/// How far from the axis an impact may be and still be taken as axial
/// (rad): [0, 45°].
pub const AXIAL_LIMIT: Interval = Interval::new((0.0, true), (45.0 * crate::units::DEGREE, true));

/// The cap on the oblique factor 1 + tan²α (3.2e): at least 1, its value at
/// α = 0.
pub const OBLIQUE_FACTOR_CAP: Interval = Interval::at_least(1.0);

/// Angles beyond this many turns are refused (a vehicle that spun 410° is
/// fine; 1e20 degrees is a typing error).
pub const MAX_TURNS: f64 = 20.0;

/// Allowance on the face size for the damage width and extent (1 %): a
/// damage as wide as the face, measured to the nearest inch, may read a
/// little wider.
pub const FACE_ALLOWANCE: f64 = 1.01;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rules_read_as_they_are_written() {
        assert_eq!(FRICTION.describe(), "must be > 0 and ≤ 2");
        assert!(!FRICTION.contains(0.0) && FRICTION.contains(2.0) && !FRICTION.contains(2.000_001));
        assert_eq!(FRACTION.describe(), "must be ≥ 0 and ≤ 1");
        assert_eq!(Interval::POSITIVE.describe(), "must be > 0");
        assert_eq!(Interval::at_least(1e-6).describe(), "must be ≥ 1e-6");
        assert_eq!(GRADE.describe(), "must be ≥ -1 and ≤ 1");
        assert_eq!(ROLLING_RESISTANCE.describe(), "must be ≥ 0 and ≤ 0.1");
        assert_eq!(RESTITUTION.describe(), "must be ≥ 0 and < 1");
        assert!(RESTITUTION.contains(0.0) && !RESTITUTION.contains(1.0));
        assert_eq!(RHO_CAP.describe(), "must be > 0 and ≤ 0.3");
        assert!(AXIAL_LIMIT.contains(std::f64::consts::FRAC_PI_4) && !AXIAL_LIMIT.contains(0.786));
        assert_eq!(OBLIQUE_FACTOR_CAP.describe(), "must be ≥ 1");
    }
}
