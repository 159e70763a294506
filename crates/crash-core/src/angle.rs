//! Angles in the ground plane (SAE J670: clockwise positive seen from above).

use crate::trig::{self, Lane};
use std::f64::consts::{PI, TAU};

/// Wrap an angle into (−π, π].
#[inline]
pub fn wrap(angle: f64) -> f64 {
    if angle > -PI && angle <= PI {
        return angle; // the usual case, without the division of rem_euclid
    }
    wrap_euclid(angle)
}

/// [`wrap`] in every lane, bit for bit: the lanes already within
/// (−π, π] as they are, any other through [`wrap_euclid`] one by one.
///
/// Formula: as [`wrap`]. Units: rad.
#[inline(always)]
pub fn wrap_lanes<L: Lane>(angle: L) -> L {
    let inside = L::and(L::splat(-PI).lt(angle), angle.le(L::splat(PI)));
    if L::all(inside) {
        return angle;
    }
    angle.patch(L::not(inside), angle, wrap_euclid)
}

/// An angle into (−π, π] by whole turns: `angle.rem_euclid(2π)`, less 2π
/// above π. [`wrap`] of an angle outside (−π, π]; inside, a negative angle
/// comes back as (angle + 2π) − 2π, which can differ from it in the last
/// bits (the case builder reads a PDOF so). Not inlined: the rest of
/// `wrap` stays small enough to be inlined where it is called (crash-mc's
/// model error was not, with this body inlined: ≈ 50 instructions a sample
/// more).
#[inline(never)]
pub fn wrap_euclid(angle: f64) -> f64 {
    // Within one turn `rem_euclid` is `angle % TAU = angle`, plus TAU when
    // negative: the same operations without the library's fmod (≈ 35
    // instructions; the kernel wraps about two angles a sample here).
    let a = if angle.abs() < TAU {
        if angle < 0.0 {
            angle + TAU
        } else {
            angle
        }
    } else {
        angle.rem_euclid(TAU) // [0, 2π)
    };
    if a > PI {
        a - TAU
    } else {
        a
    }
}

/// Wrap an angle into [0, 2π).
pub fn wrap_positive(angle: f64) -> f64 {
    let a = angle.rem_euclid(TAU);
    if a >= TAU {
        0.0
    } else {
        a
    }
}

/// sin x and cos x together: [`crate::trig::sin_cos`], the program's own
/// trigonometry (the same bits on every platform and in SIMD lanes).
///
/// Kept as the name that the direction of ΔV from damage (ξ_Δ, 5.1), the
/// kernel and crash-mc's model error call, so that the three share one
/// function (the kernel oracle compares their sines and cosines bit for bit).
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    crate::trig::sin_cos(x)
}

/// Cartesian to polar: Pol[x, y] = (√(x² + y²), atan2(y, x)).
///
/// Formula: Pol[x, y] of eqs. 2.2 and 2.3.
/// Units: any; the angle is in rad, in (−π, π].
/// Reference: Fonda, CRASH Revisited, Figure 1b.
pub fn pol<L: Lane>(x: L, y: L) -> (L, L) {
    // √(x² + y²) rather than `hypot`: speeds and distances are far from
    // overflow, and the library's hypot costs ten times as much (issue 10).
    (norm(x, y), trig::atan2_lanes(y, x))
}

/// [`pol`] of two vectors, the arctangents in one two-lane call
/// ([`trig::pair_atan2`]): each `(x[k], y[k])`'s [`pol`], bit for bit.
///
/// Formula: Pol[x, y] = (√(x² + y²), atan2(y, x)), twice.
/// Units: any; the angles are in rad, in (−π, π].
/// Reference: Fonda, CRASH Revisited, Figure 1b.
#[inline]
pub fn pair_pol(x: [f64; 2], y: [f64; 2]) -> [(f64, f64); 2] {
    let angles = trig::pair_atan2(y, x);
    [(norm(x[0], y[0]), angles[0]), (norm(x[1], y[1]), angles[1])]
}

/// The length of (x, y), [`pol`]'s first half.
///
/// Formula: r = √(x² + y²) (not `hypot`: the values here are far from
/// overflow, and `hypot` costs ten times as much).
/// Units: any one unit; returns that unit.
/// Reference: the polar form of a plane vector (EQUATIONS.md, Conventions).
#[inline]
pub fn norm<L: Lane>(x: L, y: L) -> L {
    (x * x + y * y).sqrt()
}

/// Clock direction of a PDOF: PDOF°/30, read on a clock face from 1 to 12.
///
/// Formula: h = (PDOF° mod 360) / 30; h < 1 is shown as 12 + h (5° is 12.17,
/// just past 12 o'clock), so that the result lies in [1, 13).
/// Units: PDOF in rad (body axes, direction the force comes from); returns hours.
/// Reference: Fonda, CRASH Revisited, text after eq. 2.3.
///
/// # Examples
///
/// A frontal impact is 12 o'clock, a force from the right 3 o'clock, from the
/// left 9 o'clock; 5° is just past 12.
///
/// ```
/// use crash_core::angle::clock;
/// use crash_core::units::DEGREE;
///
/// assert!((clock(0.0) - 12.0).abs() < 1e-12);
/// assert!((clock(90.0 * DEGREE) - 3.0).abs() < 1e-12);
/// assert!((clock(-90.0 * DEGREE) - 9.0).abs() < 1e-12);
/// assert!((clock(5.0 * DEGREE) - 12.1667).abs() < 1e-4);
/// ```
pub fn clock(pdof: f64) -> f64 {
    let hours = wrap_positive(pdof).to_degrees() / 30.0;
    if hours < 1.0 - 1e-9 {
        hours + 12.0
    } else {
        hours
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn wrap_into_half_open_interval() {
        assert_relative_eq!(wrap(3.0 * PI), PI, epsilon = 1e-12);
        assert_relative_eq!(wrap(-PI), PI, epsilon = 1e-12);
        assert_relative_eq!(wrap(410f64.to_radians()), 50f64.to_radians(), epsilon = 1e-12);
        assert_relative_eq!(wrap(-190f64.to_radians()), 170f64.to_radians(), epsilon = 1e-12);
    }

    /// [`wrap_euclid`]'s definition: the library's `rem_euclid` to
    /// [0, 2π), then down by a turn above π.
    fn by_definition(angle: f64) -> f64 {
        let a = angle.rem_euclid(TAU);
        if a > PI {
            a - TAU
        } else {
            a
        }
    }

    /// `wrap` as it was, by the library's `rem_euclid` alone.
    fn wrap_by_rem_euclid(angle: f64) -> f64 {
        if angle > -PI && angle <= PI {
            return angle;
        }
        by_definition(angle)
    }

    /// The wraps against their definitions, bit for bit: `wrap`,
    /// `wrap_euclid`, and `wrap_lanes` as a scalar and in each lane of an
    /// `f64x4` (beside lanes that take the other path).
    fn check(x: f64) {
        let want = wrap_by_rem_euclid(x).to_bits();
        assert_eq!(wrap(x).to_bits(), want, "wrap {x:e}");
        assert_eq!(wrap_lanes(x).to_bits(), want, "wrap_lanes {x:e}");
        let lanes = [x, 0.5, 4.0, -x];
        let got = wrap_lanes(wide::f64x4::from(lanes)).to_array();
        for (l, (g, a)) in got.iter().zip(lanes).enumerate() {
            assert_eq!(
                g.to_bits(),
                wrap_by_rem_euclid(a).to_bits(),
                "wrap_lanes lane {l} of {lanes:?}"
            );
        }
        assert_eq!(
            wrap_euclid(x).to_bits(),
            by_definition(x).to_bits(),
            "wrap_euclid {x:e}"
        );
    }

    #[test]
    fn wrap_within_one_turn_is_rem_euclids_bit_for_bit() {
        use rand_core::{Rng, SeedableRng};
        let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(10);
        let next = |k: &mut rand_xoshiro::Xoshiro256PlusPlus| f64::from_bits(k.next_u64());
        let mut edges = vec![
            PI,
            -PI,
            TAU,
            -TAU,
            3.0 * PI,
            -3.0 * PI,
            0.0,
            -0.0,
            f64::NAN,
            f64::INFINITY,
            -f64::INFINITY,
            1e-300,
            -1e-300,
            -1e-20,
            5e-324,
            -5e-324,
            1e300,
            -7.0 * TAU,
        ];
        for x in [PI, TAU, 3.0 * PI, 2.0 * TAU] {
            for k in -4i64..=4 {
                let near = f64::from_bits((x.to_bits() as i64 + k) as u64);
                edges.extend([near, -near]);
            }
        }
        for x in edges {
            check(x);
        }
        for _ in 0..200_000 {
            let u = (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
            check((u - 0.5) * 6.0 * TAU);
            check(next(&mut rng));
        }
    }

    #[test]
    fn clock_directions() {
        // EQUATIONS.md conventions: frontal = 12 o'clock, from the right = 3.
        assert_relative_eq!(clock(0.0), 12.0);
        assert_relative_eq!(clock(90f64.to_radians()), 3.0, epsilon = 1e-12);
        assert_relative_eq!(clock(-90f64.to_radians()), 9.0, epsilon = 1e-12);
        assert_relative_eq!(clock(180f64.to_radians()), 6.0, epsilon = 1e-12);
        // Review finding: 5° is just past 12 o'clock, not 0.17.
        assert_relative_eq!(clock(5f64.to_radians()), 12.0 + 1.0 / 6.0, epsilon = 1e-12);
        assert_relative_eq!(clock(-5f64.to_radians()), 12.0 - 1.0 / 6.0, epsilon = 1e-12);
        assert_relative_eq!(clock(30f64.to_radians()), 1.0, epsilon = 1e-12);
    }

    #[test]
    fn polar_of_components() {
        let (r, a) = pol(-3.0, 4.0);
        assert_relative_eq!(r, 5.0);
        assert_relative_eq!(a, (4.0f64).atan2(-3.0));
    }
}
