//! A, B, G of one barrier test from its own crush profile and speed, for
//! an assumed intercept V_o.
//!
//! The test's line V = V_o + C·(dV/dC) gives, by eq. 3.1,
//! A = V_o s M/w, B = s² M/w, G = ½ V_o² M/w (s = dV/dC, w the test's
//! width). Its crush energy over its own profile (eq. 3.2b) is then
//!
//! E(s) = (M/w) [½ V_o² w + V_o s S1 + s² S2],
//! S1 = Σ w_j (C_{j−1} + C_j)/2,  S2 = Σ w_j (C_{j−1}² + C_{j−1}C_j + C_j²)/6,
//!
//! and s is chosen so that E(s) equals the test's kinetic energy ½ M V².
//! The mass cancels; with the profile's mean crush C̄ = S1/w and mean square
//! crush C²‾ = 2 S2/w this is the quadratic
//!
//! C²‾ s² + 2 V_o C̄ s − (V² − V_o²) = 0,
//!
//! whose positive root, written without cancellation, is
//! s = (V² − V_o²) / (V_o C̄ + √(V_o² C̄² + C²‾ (V² − V_o²))).
//! For a uniform profile it is the familiar s = (V − V_o)/C. A root s > 0
//! exists when V > V_o; otherwise the test is skipped
//! ([`SkipReason::SpeedNotAboveIntercept`]).

use crash_core::case::Stiffness;
use crash_core::stiffness::from_barrier_line;

use crate::records::{BarrierTest, SkipReason};

/// The default assumed intercept V_o: 5 mph (m/s).
pub const DEFAULT_INTERCEPT: f64 = 5.0 * crash_core::units::MPH;

/// Width and the first two moments of a crush profile.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ProfileMoments {
    /// w = Σ w_j (m).
    pub width: f64,
    /// C̄ = Σ w_j (C_{j−1} + C_j) / (2 w) (m).
    pub mean: f64,
    /// C²‾ = Σ w_j (C_{j−1}² + C_{j−1} C_j + C_j²) / (3 w) (m²): the width
    /// average of C² over the piecewise linear profile.
    pub mean_square: f64,
}

/// The moments of a piecewise linear profile.
///
/// Formula: C̄ = Σ w_j (C_{j−1} + C_j)/(2w); C²‾ = Σ w_j (C_{j−1}² + C_{j−1}C_j + C_j²)/(3w).
/// Units: m; returns m, m, m².
/// Reference: Fonda, CRASH Revisited, eq. 3.2b (the A and B terms).
pub fn profile_moments(widths: &[f64], crush: &[f64]) -> ProfileMoments {
    let width: f64 = widths.iter().sum();
    let (mut s1, mut s2) = (0.0, 0.0);
    for (&w, c) in widths.iter().zip(crush.windows(2)) {
        let (c0, c1) = (c[0], c[1]);
        s1 += w * (c0 + c1) / 2.0;
        s2 += w * (c0 * c0 + c0 * c1 + c1 * c1) / 3.0;
    }
    ProfileMoments {
        width,
        mean: s1 / width,
        mean_square: s2 / width,
    }
}

/// The slope dV/dC that makes a test's own crush energy equal its kinetic
/// energy, for an assumed intercept.
///
/// Formula: s = (V² − V_o²) / (V_o C̄ + √(V_o² C̄² + C²‾ (V² − V_o²))),
/// the positive root of C²‾ s² + 2 V_o C̄ s − (V² − V_o²) = 0.
/// Units: V, V_o in m/s, moments in m and m²; returns 1/s. `None` when
/// V ≤ V_o or the profile has no crush.
/// Reference: Fonda, CRASH Revisited, eqs. 3.1 and 3.2b.
pub fn slope_for_energy(speed: f64, intercept: f64, moments: ProfileMoments) -> Option<f64> {
    let excess = speed * speed - intercept * intercept;
    if !(speed > intercept && intercept >= 0.0 && moments.mean_square > 0.0 && excess > 0.0) {
        return None;
    }
    let p = intercept * moments.mean;
    let s = excess / (p + (p * p + moments.mean_square * excess).sqrt());
    (s.is_finite() && s > 0.0).then_some(s)
}

/// One test with its derived line and coefficients.
#[derive(Clone, Debug, PartialEq)]
pub struct DerivedTest {
    pub test: BarrierTest,
    /// V_o assumed (m/s).
    pub intercept: f64,
    /// dV/dC derived (1/s).
    pub slope: f64,
    /// A, B, G by eq. 3.1 with the test's M and w.
    pub stiffness: Stiffness,
    /// ½ M V² (J).
    pub kinetic_energy: f64,
}

/// Derive a test's slope and A, B, G for the assumed intercept V_o (m/s).
///
/// Formula: s from [`slope_for_energy`]; A = V_o s M/w, B = s² M/w, G = ½ V_o² M/w.
/// Units: V_o in m/s; the test in SI; returns SI.
/// Reference: Fonda, CRASH Revisited, eqs. 3.1b–d and 3.2b.
pub fn derive_test(test: &BarrierTest, intercept: f64) -> Result<DerivedTest, SkipReason> {
    let moments = profile_moments(&test.segment_widths, &test.crush);
    let slope = slope_for_energy(test.speed, intercept, moments).ok_or(SkipReason::SpeedNotAboveIntercept)?;
    Ok(DerivedTest {
        test: test.clone(),
        intercept,
        slope,
        stiffness: from_barrier_line(intercept, slope, test.mass, test.width),
        kinetic_energy: 0.5 * test.mass * test.speed * test.speed,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crash_core::crush::crush_energy;
    use crash_core::units::{INCH, MPH};

    fn close(x: f64, y: f64, rel: f64) -> bool {
        (x - y).abs() <= rel * y.abs()
    }

    #[test]
    fn uniform_profile_gives_the_familiar_slope() {
        // C = 20 in uniform, V = 35 mph, V_o = 5 mph: s = 30/20 = 1.5 mph/in.
        let m = profile_moments(&[1.6], &[20.0 * INCH, 20.0 * INCH]);
        let s = slope_for_energy(35.0 * MPH, 5.0 * MPH, m).unwrap();
        assert!(close(s * INCH / MPH, 1.5, 1e-12), "{s}");
    }

    #[test]
    fn moments_by_hand() {
        // Widths 10, 30, 20; crush 0, 6, 6, 2 (any unit):
        // S1 = 10·3 + 30·6 + 20·4 = 290 → C̄ = 290/60 = 4.8333;
        // 3·S2' = 10·36 + 30·108 + 20·52 = 360 + 3240 + 1040 = 4640 → C²‾ = 4640/(3·60) = 25.778.
        let m = profile_moments(&[10.0, 30.0, 20.0], &[0.0, 6.0, 6.0, 2.0]);
        assert!(close(m.width, 60.0, 1e-15));
        assert!(close(m.mean, 290.0 / 60.0, 1e-14));
        assert!(close(m.mean_square, 4640.0 / 180.0, 1e-14));
    }

    #[test]
    fn no_root_at_or_below_the_intercept() {
        let m = profile_moments(&[1.0], &[0.1, 0.1]);
        assert_eq!(slope_for_energy(5.0 * MPH, 5.0 * MPH, m), None);
        assert_eq!(slope_for_energy(3.0 * MPH, 5.0 * MPH, m), None);
        assert!(slope_for_energy(5.01 * MPH, 5.0 * MPH, m).is_some());
        // V_o = 0 is allowed: A = G = 0, s = V/√(C²‾).
        let s = slope_for_energy(10.0, 0.0, m).unwrap();
        assert!(close(s, 100.0, 1e-12));
    }

    #[test]
    fn the_root_reproduces_the_kinetic_energy() {
        // Non-uniform six-point profile, several speeds and intercepts.
        let widths = [0.3; 5];
        let crush = [0.30, 0.45, 0.52, 0.50, 0.41, 0.28];
        let (mass, w) = (1400.0, 1.5);
        for v_kmh in [16.0, 32.0, 48.0, 56.0, 64.0] {
            for v0_mph in [0.0, 2.0, 5.0, 8.0] {
                let (v, v0) = (v_kmh / 3.6, v0_mph * MPH);
                let s = slope_for_energy(v, v0, profile_moments(&widths, &crush)).unwrap();
                let e = crush_energy(
                    from_barrier_line(v0, s, mass, w),
                    &crash_core::case::CrushProfile::new(widths.to_vec(), crush.to_vec()).unwrap(),
                );
                assert!(close(e, 0.5 * mass * v * v, 1e-12), "{v_kmh} km/h, V_o {v0_mph} mph");
            }
        }
    }

    proptest::proptest! {
        #[test]
        fn any_profile_any_speed_reproduces_its_energy(
            crush in proptest::collection::vec(0.0f64..1.2, 2..8),
            widths_seed in proptest::collection::vec(0.05f64..0.6, 7),
            mass in 700.0f64..3500.0,
            v0 in 0.0f64..6.0,
            excess in 0.5f64..25.0,
        ) {
            let widths = &widths_seed[..crush.len() - 1];
            let m = profile_moments(widths, &crush);
            proptest::prop_assume!(m.mean_square > 1e-6);
            let v = v0 + excess;
            let s = slope_for_energy(v, v0, m).unwrap();
            let e = crush_energy(from_barrier_line(v0, s, mass, m.width), &crash_core::case::CrushProfile::new(widths.to_vec(), crush.clone()).unwrap());
            let ke = 0.5 * mass * v * v;
            proptest::prop_assert!((e - ke).abs() <= 1e-10 * ke, "{} vs {}", e, ke);
        }
    }
}
