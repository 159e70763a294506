//! Impulse (momentum) solution of angular impacts and the site-data
//! outputs built on it (eqs. 2.1–2.7).

use crate::angle::pol;
use crate::trig::{self, Lane};
use std::f64::consts::PI;

/// Impact speeds of both vehicles from conservation of linear momentum.
///
/// Formula: U_o1 = [U_s1 sin(ν_s1 − ν_o2) + R U_s2 sin(ν_s2 − ν_o2)] / sin(ν_o1 − ν_o2) (2.1a),
/// U_o2 = [U_s1 sin(ν_s1 − ν_o1) + R U_s2 sin(ν_s2 − ν_o1)] / (R sin(ν_o2 − ν_o1)) (2.1b).
/// Units: speeds in any one unit, angles in rad, R = M2/M1; returns speeds in that unit,
/// or `None` for parallel courses (sin(ν_o1 − ν_o2) = 0: axial impact, no solution).
/// Reference: Fonda, CRASH Revisited, eq. 2.1a,b.
///
/// # Examples
///
/// Vehicle 1 on 0° at 30 mph and vehicle 2 on 90° at 20 mph, equal masses,
/// leaving together (perfectly plastic): by hand both separate at
/// ((30, 0) + (0, 20)) / 2 = (15, 10), 18.0278 mph on 33.69°; 2.1 returns
/// 30 and 20 mph.
///
/// ```
/// use crash_core::momentum::impact_speeds;
/// use crash_core::units::DEGREE;
///
/// let (u_s, nu_s) = (15f64.hypot(10.0), 10f64.atan2(15.0));
/// let (u1, u2) = impact_speeds([(u_s, nu_s), (u_s, nu_s)], [0.0, 90.0 * DEGREE], 1.0).unwrap();
/// assert!((u1 - 30.0).abs() < 1e-9 && (u2 - 20.0).abs() < 1e-9);
///
/// // Opposed courses: no momentum solution (an axial impact).
/// assert!(impact_speeds([(5.0, 0.0), (5.0, 0.0)], [0.0, 180.0 * DEGREE], 1.0).is_none());
/// ```
pub fn impact_speeds(separation: [(f64, f64); 2], approach_courses: [f64; 2], mass_ratio: f64) -> Option<(f64, f64)> {
    let [(u_s1, nu_s1), (u_s2, nu_s2)] = separation;
    let [nu_o1, nu_o2] = approach_courses;
    let d = trig::sin(nu_o1 - nu_o2);
    if d.abs() < 1e-12 {
        return None;
    }
    let sines = [
        [trig::sin(nu_s1 - nu_o1), trig::sin(nu_s1 - nu_o2)],
        [trig::sin(nu_s2 - nu_o1), trig::sin(nu_s2 - nu_o2)],
    ];
    Some(impact_speeds_from_sines([u_s1, u_s2], sines, d, mass_ratio))
}

/// [`impact_speeds`] with its sines given, so that a caller that has them
/// (the samplers' fast path shares sin(ν_s,i − ν_o,i) with 2.3 and 5.1, and
/// computes sin(ν_o1 − ν_o2) once for fixed courses) does not compute them
/// twice; the same arithmetic, so the same bits.
///
/// Formula: U_o1 = (U_s1 s_12 + R U_s2 s_22) / d, U_o2 = (U_s1 s_11 + R U_s2 s_21) / (−R d),
/// s_ij = sin(ν_s,i − ν_o,j), d = sin(ν_o1 − ν_o2) (nonzero: the caller checks it).
/// Units: speeds in any one unit, R = M2/M1; returns speeds in that unit.
/// Reference: Fonda, CRASH Revisited, eq. 2.1a,b.
#[inline]
pub fn impact_speeds_from_sines<L: Lane>(separation_speeds: [L; 2], sines: [[L; 2]; 2], d: L, mass_ratio: L) -> (L, L) {
    let [u_s1, u_s2] = separation_speeds;
    let r = mass_ratio;
    let u_o1 = (u_s1 * sines[0][1] + r * u_s2 * sines[1][1]) / d;
    let u_o2 = (u_s1 * sines[0][0] + r * u_s2 * sines[1][0]) / (r * -d);
    (u_o1, u_o2)
}

/// Closing velocity: vehicle 2 as seen from vehicle 1 before impact.
///
/// Formula: U_Δo, ξ_Δo = Pol[U_o2 cos(ν_o1 − ν_o2) − U_o1, U_o2 sin(ν_o2 − ν_o1)].
/// Units: speeds in any unit, angles in rad; returns (speed, angle from ν_o1 in rad).
/// Reference: Fonda, CRASH Revisited, eq. 2.2.
///
/// # Examples
///
/// 30 mph on 0° against 20 mph on 90°: by hand
/// (20 cos(−90°) − 30, 20 sin 90°) = (−30, 20), 36.0555 mph.
///
/// ```
/// use crash_core::momentum::closing_velocity;
/// use crash_core::units::DEGREE;
///
/// let (speed, angle) = closing_velocity(30.0, 0.0, 20.0, 90.0 * DEGREE);
/// assert!((speed - 36.055_51).abs() < 1e-5);
/// assert!((angle / DEGREE - 146.309_93).abs() < 1e-5); // atan2(20, −30)
/// ```
pub fn closing_velocity(u_o1: f64, nu_o1: f64, u_o2: f64, nu_o2: f64) -> (f64, f64) {
    // cos is even: cos(ν_o1 − ν_o2) = c
    closing_velocity_from_trig(u_o1, u_o2, trig::sin_cos(nu_o2 - nu_o1))
}

/// [`closing_velocity`] with (sin, cos)(ν_o2 − ν_o1) given: computed once
/// per case when both courses are fixed; the same arithmetic, so the same bits.
///
/// Formula: U_Δo = |(U_o2 c − U_o1, U_o2 s)|, ξ_Δo its direction, (s, c) = (sin, cos)(ν_o2 − ν_o1).
/// Units: speeds in any one unit; returns (that unit, rad).
/// Reference: Fonda, CRASH Revisited, eq. 2.2.
#[inline]
pub fn closing_velocity_from_trig<L: Lane>(u_o1: L, u_o2: L, (s, c): (L, L)) -> (L, L) {
    pol(u_o2 * c - u_o1, u_o2 * s)
}

/// The closing speed alone, [`closing_velocity_from_trig`]'s first half
/// without the arctangent of its direction; the same bits.
///
/// Formula: U_Δo = √((U_o2 c − U_o1)² + (U_o2 s)²), (s, c) = (sin, cos)(ν_o2 − ν_o1).
/// Units: speeds in any one unit; returns that unit.
/// Reference: Fonda, CRASH Revisited, eq. 2.2.
#[inline]
pub fn closing_speed_from_trig<L: Lane>(u_o1: L, u_o2: L, (s, c): (L, L)) -> L {
    crate::angle::norm(u_o2 * c - u_o1, u_o2 * s)
}

/// Speed change of one vehicle, with its direction from its own approach course.
///
/// Formula: U_Δ, ξ_Δ = Pol[U_s cos(ν_s − ν_o) − U_o, U_s sin(ν_s − ν_o)].
/// Units: speeds in any unit, angles in rad; returns (speed, ξ_Δ in rad).
/// Reference: Fonda, CRASH Revisited, eq. 2.3.
///
/// # Examples
///
/// The right-angle impact of [`impact_speeds`]: vehicle 1 leaves at
/// 18.0278 mph on 33.69° after arriving at 30 mph on 0°; by hand its speed
/// change is (15 − 30, 10) = 18.0278 mph at atan2(10, −15) = 146.31° from its
/// course, and its PDOF 146.31° + 180° = −33.69°, from the front left.
///
/// ```
/// use crash_core::momentum::{pdof, speed_change};
/// use crash_core::units::DEGREE;
///
/// let (u_s, nu_s) = (15f64.hypot(10.0), 10f64.atan2(15.0));
/// let (dv, xi) = speed_change(u_s, nu_s, 30.0, 0.0);
/// assert!((dv - 18.027_756).abs() < 1e-6);
/// assert!((xi / DEGREE - 146.309_93).abs() < 1e-5);
/// assert!((pdof(0.0, xi) / DEGREE + 33.690_07).abs() < 1e-5);
/// ```
pub fn speed_change(u_s: f64, nu_s: f64, u_o: f64, nu_o: f64) -> (f64, f64) {
    speed_change_from_trig(u_s, trig::sin_cos(nu_s - nu_o), u_o)
}

/// [`speed_change`] with (sin, cos)(ν_s − ν_o) given (the fast path shares
/// them with 2.1 and 5.1); the same arithmetic, so the same bits.
///
/// Formula: U_Δ = |(U_s c − U_o, U_s s)|, ξ_Δ its direction, (s, c) = (sin, cos)(ν_s − ν_o).
/// Units: speeds in any one unit; returns (that unit, rad).
/// Reference: Fonda, CRASH Revisited, eq. 2.3.
#[inline]
pub fn speed_change_from_trig(u_s: f64, trig: (f64, f64), u_o: f64) -> (f64, f64) {
    let (x, y) = speed_change_components(u_s, trig, u_o);
    pol(x, y)
}

/// Both vehicles' [`speed_change_from_trig`], the two arctangents in one
/// two-lane call ([`crate::angle::pair_pol`]): the same bits.
///
/// Formula: U_Δi, ξ_Δi = Pol[U_si cos(ν_si − ν_oi) − U_oi, U_si sin(ν_si − ν_oi)].
/// Units: speeds in any one unit; returns (speed, ξ_Δ in rad) a vehicle.
/// Reference: Fonda, CRASH Revisited, eq. 2.3.
#[inline]
pub fn speed_changes_from_trig(u_s: [f64; 2], trig: [(f64, f64); 2], u_o: [f64; 2]) -> [(f64, f64); 2] {
    let (x1, y1) = speed_change_components(u_s[0], trig[0], u_o[0]);
    let (x2, y2) = speed_change_components(u_s[1], trig[1], u_o[1]);
    crate::angle::pair_pol([x1, x2], [y1, y2])
}

/// 2.3's vector before its polar form: (U_s cos(ν_s − ν_o) − U_o, U_s sin(ν_s − ν_o)).
#[inline(always)]
pub(crate) fn speed_change_components<L: Lane>(u_s: L, (s, c): (L, L), u_o: L) -> (L, L) {
    (u_s * c - u_o, u_s * s)
}

/// Principal direction of force in body axes (the direction it comes from).
///
/// Formula: PDOF = β + ξ_Δ + 180°, wrapped to (−180°, 180°].
/// Units: rad.
/// Reference: Fonda, CRASH Revisited, text after eq. 2.3.
pub fn pdof<L: Lane>(sideslip: L, delta_v_direction: L) -> L {
    crate::angle::wrap_lanes(sideslip + delta_v_direction + L::splat(PI))
}

/// Angle of the force from the outward normal of the damaged surface.
///
/// Formula: ξ_r = ξ_n − (β + ξ_Δ + 180°) = ξ_n − PDOF, wrapped to (−180°, 180°];
/// positive when the shear force turns the vehicle clockwise.
/// Units: rad.
/// Reference: Fonda, CRASH Revisited, eq. 2.4.
pub fn force_angle_from_normal<L: Lane>(surface_normal: L, pdof: L) -> L {
    crate::angle::wrap_lanes(surface_normal - pdof)
}

/// Coulomb's limit on the force angle: arctan μ_v.
///
/// Formula: |ξ_r| ≤ arctan μ_v.
/// Units: μ_v dimensionless; returns rad.
/// Reference: Fonda, CRASH Revisited, text after eq. 2.4.
pub fn coulomb_limit(vehicle_friction: f64) -> f64 {
    vehicle_friction.atan()
}

/// Peak intervehicle force, barrier-like harmonic motion (A = G = 0).
///
/// Formula: F = U_Δ √(B L M) (= 0.802 (dV/dC) W U_Δ in lb, mph/in, lb, mph).
/// Units: U_Δ in m/s, B in N/m², L in m, M in kg; returns N.
/// Reference: Fonda, CRASH Revisited, eq. 2.5.
///
/// # Examples
///
/// In US units 2.5 reads F = 0.802 (dV/dC) W U_Δ (0.80230 = 17.6²/386.09):
/// W = 3000 lb, dV/dC = 1.2 mph/in over the damage width and U_Δ = 20 mph
/// give 0.80230 × 1.2 × 3000 × 20 = 57 766 lb.
///
/// ```
/// use crash_core::momentum::peak_force;
/// use crash_core::units::{INCH, MPH, POUND_FORCE, POUND_MASS};
///
/// let (mass, width) = (3000.0 * POUND_MASS, 60.0 * INCH);
/// let slope = 1.2 * MPH / INCH; // dV/dC, 1/s
/// let b = slope * slope * mass / width; // 3.1d with w_T = L
/// let f = peak_force(20.0 * MPH, b, width, mass) / POUND_FORCE;
/// assert!((f / 57_766.0 - 1.0).abs() < 1e-4);
/// ```
pub fn peak_force<L: Lane>(delta_v: L, stiffness_b: L, damage_width: L, mass: L) -> L {
    delta_v * (stiffness_b * damage_width * mass).sqrt()
}

/// Separation speed of one crush centroid along that vehicle's force line.
///
/// Formula: U_s cos(ν_s − (ν_o + ξ_Δ)) − h ψ̇_s; the sum over both vehicles is U_Δs.
/// Units: speeds in m/s, angles in rad, h in m, ψ̇ in rad/s; returns m/s.
/// Reference: Fonda, CRASH Revisited, eq. 2.6 (one term).
pub fn centroid_separation_term(u_s: f64, nu_s: f64, nu_o: f64, xi_delta: f64, h: f64, yaw_rate: f64) -> f64 {
    centroid_separation_term_from_cos(u_s, trig::cos(nu_s - (nu_o + xi_delta)), h, yaw_rate)
}

/// [`centroid_separation_term`] with cos(ν_s − (ν_o + ξ_Δ)) given (for
/// vehicle 1 the fast path shares it with CRASH3's common-velocity check);
/// the same arithmetic, so the same bits.
///
/// Formula: U_s c − h ψ̇_s, c = cos(ν_s − (ν_o + ξ_Δ)).
/// Units: speeds in m/s, h in m, ψ̇ in rad/s; returns m/s.
/// Reference: Fonda, CRASH Revisited, eq. 2.6 (one term).
#[inline]
pub fn centroid_separation_term_from_cos<L: Lane>(u_s: L, cos_to_force_line: L, h: L, yaw_rate: L) -> L {
    u_s * cos_to_force_line - h * yaw_rate
}

/// Approach speed of one crush centroid along that vehicle's force line.
///
/// Formula: U_o cos ξ_Δ − h ψ̇_o; the sum over both vehicles is negative.
/// Units: m/s, rad, m, rad/s; returns m/s.
/// Reference: Fonda, CRASH Revisited, eq. 2.7 (one term of the denominator).
pub fn centroid_approach_term(u_o: f64, xi_delta: f64, h: f64, approach_yaw_rate: f64) -> f64 {
    centroid_approach_term_from_cos(u_o, trig::cos(xi_delta), h, approach_yaw_rate)
}

/// [`centroid_approach_term`] with cos ξ_Δ given (the fast path shares it
/// with the lever arm's cos(β + ξ_Δ) when β + ξ_Δ is ξ_Δ, β = 0); the same
/// arithmetic, so the same bits.
///
/// Formula: U_o c − h ψ̇_o, c = cos ξ_Δ.
/// Units: m/s, m, rad/s; returns m/s.
/// Reference: Fonda, CRASH Revisited, eq. 2.7 (one term of the denominator).
#[inline]
pub fn centroid_approach_term_from_cos<L: Lane>(u_o: L, cos_delta_v_direction: L, h: L, approach_yaw_rate: L) -> L {
    u_o * cos_delta_v_direction - h * approach_yaw_rate
}

/// Coefficient of restitution from the trajectory data.
///
/// Formula: ε = −U_Δs / Σ_i [U_oi cos ξ_Δi − h_i ψ̇_oi].
/// Units: m/s; returns a pure number, `None` when the approach sum is 0.
/// Reference: Fonda, CRASH Revisited, eq. 2.7 (also cited as 2.8).
pub fn restitution_from_trajectories(separation_at_centroid: f64, approach_sum: f64) -> Option<f64> {
    (approach_sum.abs() > 1e-12).then(|| -separation_at_centroid / approach_sum)
}

/// [`restitution_from_trajectories`] in lanes: each lane's ε and whether it
/// has one (|approach| > 1e-12); where it has, the scalar's bits.
///
/// Formula: as [`restitution_from_trajectories`]. Units: pure number.
/// Reference: Fonda, CRASH Revisited, eq. 2.7.
#[inline(always)]
pub fn restitution_from_trajectories_lanes<L: Lane>(separation_at_centroid: L, approach_sum: L) -> (L, L::Mask) {
    (
        -separation_at_centroid / approach_sum,
        L::splat(1e-12).lt(approach_sum.abs()),
    )
}

/// The other vehicle's impact speed when one vehicle's is known (a
/// stopped vehicle's 0, or a recorder's): the momentum left for it, along
/// its own course, and the crosswise part that the known speed leaves over.
///
/// Formula: P = M_k v_s,k + M_m v_s,m (the separation momenta, vectors);
/// U_o,m = (P − M_k U_k e_k)·e_m / M_m, residual = (P − M_k U_k e_k)·e_m⊥ / M_m,
/// e the unit vector of an approach course ν_o, e⊥ it turned +90°.
/// Units: speeds m/s (any one unit), angles rad, masses kg (any one unit);
/// returns (U_o,m, residual) in the speeds' unit.
/// Reference: conservation of linear momentum, as Fonda's 2.1 (which it
/// replaces when one speed is known: 2.1's two unknowns become one, and
/// the second equation is left over as the residual).
///
/// # Examples
///
/// Equal masses, vehicle 1 known at 30 on 0°, vehicle 2 on 90°, both
/// leaving at (15, 10): P = (30, 20), so vehicle 2 gets (30, 20) − (30, 0)
/// = (0, 20): 20 along its course, no residual.
///
/// ```
/// use crash_core::momentum::impact_speed_with_known;
/// use crash_core::units::DEGREE;
///
/// let s = (15f64.hypot(10.0), 10f64.atan2(15.0));
/// let (u2, across) = impact_speed_with_known([s, s], [0.0, 90.0 * DEGREE], [1.0, 1.0], 0, 30.0);
/// assert!((u2 - 20.0).abs() < 1e-9 && across.abs() < 1e-9);
/// ```
pub fn impact_speed_with_known(
    separation: [(f64, f64); 2],
    approach_courses: [f64; 2],
    masses: [f64; 2],
    known: usize,
    known_speed: f64,
) -> (f64, f64) {
    let (k, m) = (known.min(1), 1 - known.min(1));
    let [(u1, n1), (u2, n2)] = separation;
    let px = masses[0] * u1 * trig::cos(n1) + masses[1] * u2 * trig::cos(n2)
        - masses[k] * known_speed * trig::cos(approach_courses[k]);
    let py = masses[0] * u1 * trig::sin(n1) + masses[1] * u2 * trig::sin(n2)
        - masses[k] * known_speed * trig::sin(approach_courses[k]);
    let (s, c) = trig::sin_cos(approach_courses[m]);
    ((px * c + py * s) / masses[m], (-px * s + py * c) / masses[m])
}

/// Impact speed of one vehicle and separation speed of one vehicle when the
/// other impact speed is known and that separation speed is not (its
/// run-out was not measured; its separation course was): 2.1's two
/// equations with two other unknowns.
///
/// Formula: M_k U_k e_k + M_m U_m e_m = M_o v_s,o + M_j U_s,j e_s,j, with k
/// the vehicle of known speed U_k, m the other, j the vehicle whose
/// separation speed is unknown and o the one whose is known; that is
/// U_m e_m − q U_s,j e_s,j = c, q = M_j / M_m, c = (M_o v_s,o − M_k U_k e_k) / M_m,
/// solved by Cramer's rule with D = e_m × (−q e_s,j) = −q sin(ν_s,j − ν_o,m):
/// U_m = (c × (−q e_s,j)) / D, U_s,j = (e_m × c) / D (× the plane cross
/// product). `None` when e_m and e_s,j are parallel (|D| < 1e-9 q).
/// Units: speeds m/s, angles rad, masses kg; returns (U_o,m, U_s,j).
/// Reference: conservation of linear momentum, as Fonda's 2.1.
///
/// # Examples
///
/// Equal masses, vehicle 1 known at 30 on 0° leaving at (15, 10);
/// vehicle 2 on 90° leaving on the same course atan2(10, 15) at unknown
/// speed: (30, 0) + U_2 (0, 1) = (15, 10) + U_s2 (15, 10)/18.03, so
/// U_s2 = 18.03 (the common velocity) and U_2 = 20.
///
/// ```
/// use crash_core::momentum::speeds_with_known_and_course;
/// use crash_core::units::DEGREE;
///
/// let nu = 10f64.atan2(15.0);
/// let (u2, u_s2) = speeds_with_known_and_course(
///     [(15f64.hypot(10.0), nu), (f64::NAN, nu)], [0.0, 90.0 * DEGREE], [1.0, 1.0], 0, 30.0, 1,
/// ).unwrap();
/// assert!((u2 - 20.0).abs() < 1e-9 && (u_s2 - 15f64.hypot(10.0)).abs() < 1e-9);
/// ```
pub fn speeds_with_known_and_course(
    separation: [(f64, f64); 2],
    approach_courses: [f64; 2],
    masses: [f64; 2],
    known: usize,
    known_speed: f64,
    unknown_separation: usize,
) -> Option<(f64, f64)> {
    let (k, m) = (known.min(1), 1 - known.min(1));
    let j = unknown_separation.min(1);
    let o = 1 - j;
    // The known momenta, over M_m: the other separation and −M_k U_k e_k.
    let (uo, no) = separation[o];
    let cx = (masses[o] * uo * trig::cos(no) - masses[k] * known_speed * trig::cos(approach_courses[k])) / masses[m];
    let cy = (masses[o] * uo * trig::sin(no) - masses[k] * known_speed * trig::sin(approach_courses[k])) / masses[m];
    let q = masses[j] / masses[m];
    let (em_y, em_x) = trig::sin_cos(approach_courses[m]);
    let (es_y, es_x) = trig::sin_cos(separation[j].1);
    // Columns: U_m → e_m, U_s,j → −q e_s,j.
    let (bx, by) = (-q * es_x, -q * es_y);
    let det = em_x * by - em_y * bx;
    if det.abs() < 1e-9 * q.max(1e-300) {
        return None;
    }
    let u_m = (cx * by - cy * bx) / det;
    let u_sj = (em_x * cy - em_y * cx) / det;
    Some((u_m, u_sj))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::units::DEGREE;
    use approx::assert_relative_eq;

    #[test]
    fn right_angle_hand_calculation() {
        // Vehicle 1 east (0°) at 30 mph, vehicle 2 south (90°) at 20 mph,
        // equal masses, common velocity after (perfectly plastic):
        // v = ((30, 0) + (0, 20))/2 = (15, 10): 18.0278 mph at 33.69°.
        let v = 15f64.hypot(10.0);
        let nu = 10f64.atan2(15.0);
        let (u1, u2) = impact_speeds([(v, nu), (v, nu)], [0.0, 90.0 * DEGREE], 1.0).unwrap();
        assert_relative_eq!(u1, 30.0, max_relative = 1e-12);
        assert_relative_eq!(u2, 20.0, max_relative = 1e-12);
        // ΔV1 = (15 − 30, 10) = 18.0278 mph at atan2(10, −15) = 146.31°.
        let (dv1, xi1) = speed_change(v, nu, 30.0, 0.0);
        assert_relative_eq!(dv1, 18.027_756, max_relative = 1e-7);
        assert_relative_eq!(xi1 / DEGREE, 146.309_93, max_relative = 1e-7);
        // PDOF = 146.31 + 180 = 326.31° = −33.69°: from the front left, 11 o'clock.
        assert_relative_eq!(pdof(0.0, xi1) / DEGREE, -33.690_07, max_relative = 1e-6);
        // Closing velocity: (20 cos(−90°) − 30, 20 sin 90°) = (−30, 20): 36.06 mph.
        let (uc, _) = closing_velocity(30.0, 0.0, 20.0, 90.0 * DEGREE);
        assert_relative_eq!(uc, 36.055_51, max_relative = 1e-6);
    }

    #[test]
    fn parallel_courses_have_no_solution() {
        assert!(impact_speeds([(10.0, 0.0), (5.0, 0.0)], [0.0, PI], 1.0).is_none());
    }

    #[test]
    fn peak_force_in_us_units_is_0_802_dvdc_w_dv() {
        // 2.5: F = 0.802 (dV/dC) W U_Δ. W = 3000 lb, dV/dC = 1.2 mph/in,
        // U_Δ = 20 mph: F = 0.80230 × 1.2 × 3000 × 20 = 57 766 lb.
        use crate::units::{INCH, MPH, POUND_FORCE, POUND_MASS};
        let m = 3000.0 * POUND_MASS;
        let l = 60.0 * INCH;
        let slope = 1.2 * MPH / INCH; // 1/s
        let b = slope * slope * m / l; // 3.1d with w_T = L
        let f = peak_force(20.0 * MPH, b, l, m) / POUND_FORCE;
        assert_relative_eq!(f, 0.802_30 * 1.2 * 3000.0 * 20.0, max_relative = 1e-4);
    }

    #[test]
    fn both_speed_changes_are_each_ones_bits() {
        // Speeds and angles of every sign and quadrant, a zero change among them.
        let mut k = 0u32;
        for u_s in [0.0, 3.7, 12.5, 40.0] {
            for u_o in [0.0, 3.7, 9.1, 31.0] {
                for deg in [-170.0, -95.0, -49.0, -1e-9, 0.0, 21.0, 44.0, 90.0, 179.0] {
                    k += 1;
                    let trig = [
                        crate::trig::sin_cos(deg * DEGREE),
                        crate::trig::sin_cos(f64::from(k) * 0.37),
                    ];
                    let (u_s2, u_o2) = (u_o * 0.9, u_s + 1.0);
                    let both = speed_changes_from_trig([u_s, u_s2], trig, [u_o, u_o2]);
                    let each = [
                        speed_change_from_trig(u_s, trig[0], u_o),
                        speed_change_from_trig(u_s2, trig[1], u_o2),
                    ];
                    for i in 0..2 {
                        assert_eq!(both[i].0.to_bits(), each[i].0.to_bits(), "{u_s} {u_o} {deg}");
                        assert_eq!(both[i].1.to_bits(), each[i].1.to_bits(), "{u_s} {u_o} {deg}");
                    }
                }
            }
        }
    }
}
