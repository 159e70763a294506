//! Damage dynamics: restitution from crush (3.4), scraping and the
//! equivalent energy (4.3b), effective mass (4.5), speed change and yaw
//! rate from damage (4.6), approach speeds from damage (5.1).

use crate::case::ReboundFactor;
use crate::trig::{self, Lane};
use crate::units::INCH;

/// SMAC's restitution intercept ε0' = √(2 C0) with C0 = 0.064.
pub const RESTITUTION_INTERCEPT: f64 = 0.358;
/// SMAC's crush at which restitution vanishes, C_f = √(C0/C2) = 36.8 in (m).
pub const RESTITUTION_ZERO_CRUSH: f64 = 36.8 * INCH;

/// Coefficient of restitution from the mean crush of both vehicles.
///
/// Formula: ε' = 0.358 (1 − C**/36.8 in), 0 for C** ≥ 36.8 in; C** = ½ (C1* + C2*).
/// Units: C** in m; returns a pure number.
/// Reference: Fonda, CRASH Revisited, eq. 3.4 (cited as 3.3b in the pairs table).
///
/// # Examples
///
/// SMAC's line: 0.358 with no crush, 0 from 36.8 in on; at C** = 10 in, by
/// hand, 0.358 (1 − 10/36.8) = 0.26072.
///
/// ```
/// use crash_core::damage::restitution_from_crush;
/// use crash_core::units::INCH;
///
/// assert!((restitution_from_crush(0.0) - 0.358).abs() < 1e-12);
/// assert!((restitution_from_crush(10.0 * INCH) - 0.260_717).abs() < 1e-6);
/// assert_eq!(restitution_from_crush(50.0 * INCH), 0.0);
/// ```
pub fn restitution_from_crush<L: Lane>(mean_crush_both: L) -> L {
    let e = L::splat(RESTITUTION_INTERCEPT) * (L::splat(1.0) - mean_crush_both / L::splat(RESTITUTION_ZERO_CRUSH));
    // `f64::max(e, 0)`: e where e > 0 (a NaN e gives 0, as `max` does).
    L::select(L::splat(0.0).lt(e), e, L::splat(0.0))
}

/// Coefficient of restitution from SMAC's coefficient of recovery.
///
/// Formula: ε = √(2c − c²).
/// Units: pure numbers.
/// Reference: Fonda, CRASH Revisited, eq. 3.4a.
pub fn restitution_from_recovery(recovery: f64) -> f64 {
    (2.0 * recovery - recovery * recovery).sqrt()
}

/// Scraping (intervehicle sliding) factor.
///
/// Formula: R_s = 1 + z_s / z_c, z_s = Σ s_v μ_v / √(1 + μ_v²), z_c = Σ C_i*.
/// Units: lengths in m (any one unit), μ_v dimensionless; returns a pure
/// number (1 when there is no crush to compare with).
/// Reference: Fonda, CRASH Revisited, eq. 4.3b (\[OCR\] the root restored).
///
/// # Examples
///
/// s_v = 20 in of scrape, μ_v = 0.55, C1* + C2* = 8 + 10 = 18 in: by hand
/// z_s = 20 × 0.55 / √1.3025 = 9.63837 in and R_s = 1 + 9.63837/18 = 1.535465
/// (the paper's "≅ μ Σ s_v" would give 1.6111, 14 % high in z_s).
///
/// ```
/// let r_s = crash_core::damage::scraping_factor(20.0, 0.55, 18.0); // any one length unit
/// assert!((r_s - 1.535_465).abs() < 1e-6);
/// ```
pub fn scraping_factor<L: Lane>(total_scrape: L, vehicle_friction: L, total_mean_crush: L) -> L {
    let one = L::splat(1.0);
    L::pick(
        total_mean_crush.le(L::splat(0.0)),
        || one,
        || {
            let z_s = total_scrape * vehicle_friction / (one + vehicle_friction * vehicle_friction).sqrt();
            one + z_s / total_mean_crush
        },
    )
}

/// Rebound factor that turns crush energy into the equivalent energy.
///
/// Formula: (1 + ε)² (barrier-fitted stiffness) or (1 + ε)²/(1 − ε²) = (1 + ε)/(1 − ε).
/// Units: pure numbers.
/// Reference: Fonda, CRASH Revisited, eq. 4.3b; EQUATIONS.md \[CHOICE\].
pub fn rebound_factor<L: Lane>(restitution: L, reading: ReboundFactor) -> L {
    let (e, one) = (restitution, L::splat(1.0));
    match reading {
        ReboundFactor::Barrier => (one + e) * (one + e),
        ReboundFactor::Full => (one + e) / (one - e),
    }
}

/// Equivalent energy of deformation.
///
/// Formula: E* = R_s · Σ_i (E_ci / cos² α_i) · f(ε), f from [`rebound_factor`].
/// Units: energies in J (factors pure); returns J.
/// Reference: Fonda, CRASH Revisited, eq. 4.3b.
///
/// # Examples
///
/// E_c1 + E_c2 = 40 000 + 30 000 ft·lb, ε = 0.2, R_s = 1.1: by hand
/// E* = 1.1 × 70 000 × 1.2² = 110 880 ft·lb with barrier-fitted stiffness,
/// and 1.1 × 70 000 × 1.2/0.8 = 115 500 ft·lb with the full rebound factor.
///
/// ```
/// use crash_core::case::ReboundFactor;
/// use crash_core::damage::{equivalent_energy, rebound_factor};
///
/// let barrier = rebound_factor(0.2, ReboundFactor::Barrier);
/// let full = rebound_factor(0.2, ReboundFactor::Full);
/// assert!((equivalent_energy(70_000.0, 1.1, barrier) - 110_880.0).abs() < 1e-6);
/// assert!((equivalent_energy(70_000.0, 1.1, full) - 115_500.0).abs() < 1e-6);
/// ```
pub fn equivalent_energy<L: Lane>(factored_crush_energies: L, scraping: L, rebound: L) -> L {
    scraping * factored_crush_energies * rebound
}

/// Signed lever arm of the force line about the mass centre.
///
/// Formula: h = y cos φ − x sin φ, φ = β + ξ_Δ the force direction in body axes.
/// Units: x, y in m, φ in rad; returns m.
/// Reference: Fonda, CRASH Revisited, eq. 4.5a.
pub fn lever_arm(centroid: (f64, f64), force_direction: f64) -> f64 {
    lever_arm_from_trig(centroid, trig::sin_cos(force_direction))
}

/// [`lever_arm`] with (sin φ, cos φ) given (the fast path computes them
/// once for the lever arm and for 2.7 or 5.1 when the angles are the same
/// value); the same arithmetic, so the same bits.
///
/// Formula: h = y c − x s, (s, c) = (sin, cos) φ.
/// Units: x, y in m; returns m.
/// Reference: Fonda, CRASH Revisited, eq. 4.5a.
#[inline]
pub fn lever_arm_from_trig<L: Lane>(centroid: (L, L), (s, c): (L, L)) -> L {
    let (x, y) = centroid;
    y * c - x * s
}

/// Effective mass factor of an offset impact.
///
/// Formula: γ = k² / (h² + k²).
/// Units: k, h in m; returns a pure number in (0, 1].
/// Reference: Fonda, CRASH Revisited, eq. 4.5b.
pub fn effective_mass_factor<L: Lane>(lever_arm: L, yaw_radius: L) -> L {
    let k2 = yaw_radius * yaw_radius;
    k2 / (lever_arm * lever_arm + k2)
}

/// Speed change of vehicle 1 from the equivalent energy.
///
/// Formula: U'_Δ1 = √(2 E* / [M1 (γ1⁻¹ + R⁻¹ γ2⁻¹)]), R = M2/M1; U'_Δ2 = U'_Δ1 / R (4.6b).
/// Units: E* in J, M1 in kg; returns m/s.
/// Reference: Fonda, CRASH Revisited, eq. 4.6a.
///
/// # Examples
///
/// E* = 110 880 ft·lb between W1 = 3000 lb and W2 = 4000 lb (R = 4/3) with
/// γ1 = 0.8, γ2 = 0.9. By hand: M1 = 3000/32.174 = 93.2427 slug,
/// 1/γ1 + 1/(R γ2) = 1.25 + 0.833333 = 2.083333, U'_Δ1 =
/// √(2 × 110 880 / (93.2427 × 2.083333)) = 33.7869 ft/s = 23.0365 mph; the
/// same as CRASH3's √(2 E γ1 γ2 M2 / (M1 (γ1 M1 + γ2 M2))).
///
/// ```
/// use crash_core::damage::delta_v_from_energy;
/// use crash_core::units::{FOOT_POUND, MPH, POUND_MASS};
///
/// let (m1, m2, e) = (3000.0 * POUND_MASS, 4000.0 * POUND_MASS, 110_880.0 * FOOT_POUND);
/// let dv1 = delta_v_from_energy(e, m1, m2 / m1, [0.8, 0.9]);
/// assert!((dv1 / MPH - 23.0365).abs() < 5e-4);
/// let crash3 = (2.0 * e * 0.8 * 0.9 * m2 / (m1 * (0.8 * m1 + 0.9 * m2))).sqrt();
/// assert!((dv1 - crash3).abs() < 1e-12 * dv1);
/// let dv2 = dv1 / (m2 / m1); // 4.6b
/// assert!((dv1 * m1 - dv2 * m2).abs() < 1e-9 * dv1 * m1);
/// ```
pub fn delta_v_from_energy<L: Lane>(equivalent_energy: L, mass_1: L, mass_ratio: L, gamma: [L; 2]) -> L {
    let one = L::splat(1.0);
    (L::splat(2.0) * equivalent_energy / (mass_1 * (one / gamma[0] + one / (mass_ratio * gamma[1])))).sqrt()
}

/// Separation yaw rate from damage.
///
/// Formula: ψ̇_s = −U'_Δ h / k² + ψ̇_o.
/// Units: m/s, m, m, rad/s; returns rad/s (clockwise positive).
/// Reference: Fonda, CRASH Revisited, eq. 4.6c (\[OCR\] square and sign restored).
///
/// # Examples
///
/// A frontal force (φ = 180° in body axes) on a crush centroid at the right
/// front, (x, y) = (2.0, 0.6) m, with k = 1.2 m and U'_Δ = 8 m/s. By hand:
/// h = 0.6 cos 180° − 2.0 sin 180° = −0.6 m (4.5a), γ = 1.44/(0.36 + 1.44)
/// = 0.8 (4.5b), ψ̇_s = −8 × (−0.6)/1.44 = +3.333 rad/s: clockwise, the nose
/// turns right.
///
/// ```
/// use crash_core::damage::{effective_mass_factor, lever_arm, yaw_rate_from_damage};
///
/// let h = lever_arm((2.0, 0.6), std::f64::consts::PI);
/// assert!((h + 0.6).abs() < 1e-12);
/// assert!((effective_mass_factor(h, 1.2) - 0.8).abs() < 1e-12);
/// assert!((yaw_rate_from_damage(8.0, h, 1.2, 0.0) - 3.333_333).abs() < 1e-6);
/// ```
pub fn yaw_rate_from_damage<L: Lane>(delta_v: L, lever_arm: L, yaw_radius: L, approach_yaw_rate: L) -> L {
    -delta_v * lever_arm / (yaw_radius * yaw_radius) + approach_yaw_rate
}

/// Separation speed at the crush centroids from damage.
///
/// Formula: U'_Δs = ε U'_Δ1 (γ1⁻¹ + R⁻¹ γ2⁻¹) / (1 + ε).
/// Units: m/s; returns m/s.
/// Reference: Fonda, CRASH Revisited, eq. 4.6d.
///
/// # Examples
///
/// ε = 0.25, U'_Δ1 = 10 m/s, R = 1, central (γ = 1): by hand
/// U'_Δs = 0.25 × 10 × 2 / 1.25 = 4 m/s.
///
/// ```
/// let u = crash_core::damage::centroid_separation_from_damage(0.25, 10.0, 1.0, [1.0, 1.0]);
/// assert!((u - 4.0).abs() < 1e-12);
/// ```
pub fn centroid_separation_from_damage(restitution: f64, delta_v_1: f64, mass_ratio: f64, gamma: [f64; 2]) -> f64 {
    restitution * delta_v_1 * (1.0 / gamma[0] + 1.0 / (mass_ratio * gamma[1])) / (1.0 + restitution)
}

/// Closing speed of the crush centroids along the force line, from damage.
///
/// Formula: ż_o = Δż / (1 + ε) = U'_Δ1 (γ1⁻¹ + R⁻¹ γ2⁻¹) / (1 + ε), Δż = √(2 E* Σ(γM)⁻¹).
/// Units: m/s; returns m/s.
/// Reference: Fonda, CRASH Revisited, eq. 4.3a with the effective masses of 4.6a.
pub fn centroid_closing_from_damage(restitution: f64, delta_v_1: f64, mass_ratio: f64, gamma: [f64; 2]) -> f64 {
    delta_v_1 * (1.0 / gamma[0] + 1.0 / (mass_ratio * gamma[1])) / (1.0 + restitution)
}

/// Approach speed from damage, and the crosswise residual.
///
/// Formula: U'_o = U_s cos(ν_s − ν_o) − U'_Δ cos ξ_Δ; residual U_s sin(ν_s − ν_o) − U'_Δ sin ξ_Δ.
/// Units: m/s, rad; returns (m/s, m/s).
/// Reference: Fonda, CRASH Revisited, eq. 5.1.
///
/// # Examples
///
/// The paper's in-lane rear impact (text after 5.1): the struck vehicle
/// (ξ_Δ = 0) leaves at 25 with U'_Δ = 10, so it arrived at 15; the striking
/// vehicle (ξ_Δ = 180°) leaves at 20 with U'_Δ = 10, so it arrived at 30.
///
/// ```
/// use crash_core::damage::approach_speed_from_damage;
///
/// let (struck, crosswise) = approach_speed_from_damage(25.0, 0.0, 0.0, 10.0, 0.0);
/// let (striking, _) = approach_speed_from_damage(20.0, 0.0, 0.0, 10.0, std::f64::consts::PI);
/// assert!((struck - 15.0).abs() < 1e-12 && (striking - 30.0).abs() < 1e-12);
/// assert!(crosswise.abs() < 1e-12);
/// ```
pub fn approach_speed_from_damage(u_s: f64, nu_s: f64, nu_o: f64, delta_v: f64, xi_delta: f64) -> (f64, f64) {
    // ξ_Δ's sine and cosine by `angle::sin_cos`, the function crash-mc's
    // model error moves this equation with.
    approach_speed_from_trig(
        u_s,
        trig::sin_cos(nu_s - nu_o),
        delta_v,
        crate::angle::sin_cos(xi_delta),
    )
}

/// [`approach_speed_from_damage`] with its sines and cosines given (the fast
/// path shares (sin, cos)(ν_s − ν_o) with 2.1 and 2.3); the same
/// arithmetic, so the same bits.
///
/// Formula: U'_o = U_s c − U'_Δ c_Δ, residual = U_s s − U'_Δ s_Δ,
/// (s, c) = (sin, cos)(ν_s − ν_o), (s_Δ, c_Δ) = (sin, cos) ξ_Δ.
/// Units: speeds in any one unit; returns that unit.
/// Reference: Fonda, CRASH Revisited, eq. 5.1.
#[inline]
pub fn approach_speed_from_trig<L: Lane>(u_s: L, (s, c): (L, L), delta_v: L, (sx, cx): (L, L)) -> (L, L) {
    (u_s * c - delta_v * cx, u_s * s - delta_v * sx)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::units::{FOOT_POUND, MPH, POUND_MASS};
    use approx::assert_relative_eq;

    /// 3.4 as it was written before it served lanes: `f64::max`.
    fn restitution_by_max(c: f64) -> f64 {
        (RESTITUTION_INTERCEPT * (1.0 - c / RESTITUTION_ZERO_CRUSH)).max(0.0)
    }

    #[test]
    fn restitution_from_crush_is_the_max_form_bit_for_bit() {
        // Edges (zero, the zero-crush point, signed zeros, infinities,
        // NaN) and 100 000 random crushes over [−1, 3] m, as a scalar and
        // in the lanes of an f64x4.
        use rand_core::{Rng, SeedableRng};
        let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(34);
        let mut xs = vec![
            0.0,
            -0.0,
            RESTITUTION_ZERO_CRUSH,
            f64::from_bits(RESTITUTION_ZERO_CRUSH.to_bits() - 1),
            f64::from_bits(RESTITUTION_ZERO_CRUSH.to_bits() + 1),
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            1e-300,
        ];
        xs.extend((0..100_000).map(|_| -1.0 + 4.0 * ((rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64)));
        for chunk in xs.chunks(4) {
            let mut lanes = [0.1; 4];
            lanes[..chunk.len()].copy_from_slice(chunk);
            let got = restitution_from_crush(wide::f64x4::from(lanes)).to_array();
            for (g, c) in got.iter().zip(lanes) {
                assert_eq!(
                    restitution_from_crush(c).to_bits(),
                    restitution_by_max(c).to_bits(),
                    "{c:e}"
                );
                assert_eq!(g.to_bits(), restitution_by_max(c).to_bits(), "lane of {c:e}");
            }
        }
    }

    #[test]
    fn smac_restitution_line() {
        // 3.4: ε' = 0.358 at zero crush, 0 at 36.8 in; 10 in → 0.358 (1 − 10/36.8) = 0.26072.
        assert_relative_eq!(restitution_from_crush(0.0), 0.358);
        assert_relative_eq!(restitution_from_crush(36.8 * INCH), 0.0, epsilon = 1e-15);
        assert_relative_eq!(restitution_from_crush(50.0 * INCH), 0.0);
        assert_relative_eq!(restitution_from_crush(10.0 * INCH), 0.260_717, max_relative = 1e-5);
        // ε0' = √(2 C0) with C0 = 0.064 (3.4a with c² neglected): 0.35777.
        assert_relative_eq!((2.0f64 * 0.064).sqrt(), RESTITUTION_INTERCEPT, max_relative = 0.001);
        // 3.4a exact at c = 0.064: √(0.128 − 0.004096) = 0.35200.
        assert_relative_eq!(restitution_from_recovery(0.064), 0.352_000, max_relative = 1e-5);
    }

    #[test]
    fn scraping_factor_by_hand() {
        // s_v = 20 in, μ_v = 0.55, z_c = 8 + 10 = 18 in:
        // z_s = 20 × 0.55 / √1.3025 = 11 / 1.141271 = 9.63836; R_s = 1 + 9.63836/18 = 1.535464.
        assert_relative_eq!(scraping_factor(20.0, 0.55, 18.0), 1.535_464, max_relative = 1e-6);
        // The paper's "≅ μ Σ s_v" would give 1 + 11/18 = 1.6111, 14 % high in z_s.
        assert_relative_eq!(scraping_factor(0.0, 0.55, 18.0), 1.0);
    }

    #[test]
    fn equivalent_energy_and_delta_v_by_hand() {
        // E_c1 = 40 000 ft·lb, E_c2 = 30 000 ft·lb, ε = 0.2, R_s = 1.1, barrier reading:
        // E* = 1.1 × 70 000 × 1.44 = 110 880 ft·lb. Full reading: × 1.2/0.8 → 115 500.
        let rb = rebound_factor(0.2, ReboundFactor::Barrier);
        let rf = rebound_factor(0.2, ReboundFactor::Full);
        assert_relative_eq!(equivalent_energy(70_000.0, 1.1, rb), 110_880.0, max_relative = 1e-12);
        assert_relative_eq!(equivalent_energy(70_000.0, 1.1, rf), 115_500.0, max_relative = 1e-12);
        // ΔV with γ: W1 = 3000 lb, W2 = 4000 lb (R = 4/3), γ1 = 0.8, γ2 = 0.9, E* = 110 880 ft·lb.
        // M1 = 3000/32.174 = 93.2427 slug; 1/γ1 + 1/(R γ2) = 1.25 + 0.833333 = 2.083333.
        // ΔV1 = √(2 × 110 880 / (93.2427 × 2.083333)) = √1141.555 = 33.7869 ft/s = 23.0365 mph.
        let m1 = 3000.0 * POUND_MASS;
        let dv1 = delta_v_from_energy(110_880.0 * FOOT_POUND, m1, 4.0 / 3.0, [0.8, 0.9]);
        assert_relative_eq!(dv1 / MPH, 23.0365, max_relative = 2e-5);
        // Same as CRASH3's √(2 E γ1 γ2 M2 / (M1 (γ1 M1 + γ2 M2))).
        let m2 = 4000.0 * POUND_MASS;
        let e = 110_880.0 * FOOT_POUND;
        let crash3 = (2.0 * e * 0.8 * 0.9 * m2 / (m1 * (0.8 * m1 + 0.9 * m2))).sqrt();
        assert_relative_eq!(dv1, crash3, max_relative = 1e-12);
    }

    #[test]
    fn lever_arm_and_yaw_for_right_front_corner() {
        // Centroid at (2.0, 0.6) m, frontal force (φ = 180°): h = 0.6·(−1) − 2.0·0 = −0.6 m.
        let h = lever_arm((2.0, 0.6), std::f64::consts::PI);
        assert_relative_eq!(h, -0.6, epsilon = 1e-12);
        // k = 1.2: γ = 1.44/(0.36 + 1.44) = 0.8.
        assert_relative_eq!(effective_mass_factor(h, 1.2), 0.8, max_relative = 1e-12);
        // ΔV = 8 m/s: ψ̇ = −8 × (−0.6)/1.44 = +3.333 rad/s, clockwise: the nose turns right.
        assert_relative_eq!(yaw_rate_from_damage(8.0, h, 1.2, 0.0), 3.333_333, max_relative = 1e-6);
    }

    #[test]
    fn centroid_separation_from_damage_by_hand() {
        // ε = 0.25, ΔV1 = 10 m/s, R = 1, γ = 1: U'_Δs = 0.25 × 10 × 2 / 1.25 = 4 m/s.
        assert_relative_eq!(
            centroid_separation_from_damage(0.25, 10.0, 1.0, [1.0, 1.0]),
            4.0,
            max_relative = 1e-12
        );
    }

    #[test]
    fn closing_speed_from_energy_by_hand() {
        // Two 1500 kg cars, central (γ = 1), E* = 100 kJ, ε = 0.2:
        // Δż = √(2 × 100 000 × (2/1500)) = √266.667 = 16.3299 m/s; ż_o = 16.3299/1.2 = 13.6083 m/s.
        let dv1 = delta_v_from_energy(100_000.0, 1500.0, 1.0, [1.0, 1.0]);
        assert_relative_eq!(
            centroid_closing_from_damage(0.2, dv1, 1.0, [1.0, 1.0]),
            13.608_28,
            max_relative = 1e-6
        );
        // And 4.6d is ε times it.
        assert_relative_eq!(
            centroid_separation_from_damage(0.2, dv1, 1.0, [1.0, 1.0]),
            0.2 * centroid_closing_from_damage(0.2, dv1, 1.0, [1.0, 1.0]),
            max_relative = 1e-12
        );
    }

    #[test]
    fn rear_impact_approach_speeds() {
        // The paper's in-lane rear impact (text after 5.1): struck vehicle ξ_Δ = 0,
        // U_s = 25, U'_Δ = 10 → U'_o = 15; striking ξ_Δ = 180°, U_s = 20, U'_Δ = 10 → 30.
        let (u2, r2) = approach_speed_from_damage(25.0, 0.0, 0.0, 10.0, 0.0);
        let (u1, r1) = approach_speed_from_damage(20.0, 0.0, 0.0, 10.0, std::f64::consts::PI);
        assert_relative_eq!(u2, 15.0, max_relative = 1e-12);
        assert_relative_eq!(u1, 30.0, max_relative = 1e-12);
        assert!(r1.abs() < 1e-12 && r2.abs() < 1e-12);
    }
}
