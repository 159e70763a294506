//! Crush: energy over any profile (3.2b), oblique conversion (3.2c,d), mean
//! crush (3.3), crush force (3.5) and the crush centroid.

use crate::case::{CrushProfile, Face, Stiffness, Vehicle};
use crate::trig::{self, Lane};

/// Crush energy over n trapezoidal segments of any widths.
///
/// Formula: E_c = Σ_j w_j { G + (A/2)(C_{j−1} + C_j) + (B/6)(C_{j−1}² + C_{j−1} C_j + C_j²) }.
/// Units: A in N/m, B in N/m², G in N, w and C in m; returns J.
/// Reference: Fonda, CRASH Revisited, eq. 3.2b.
///
/// # Examples
///
/// Six points C = 8, 12, 14, 13, 10, 6 in over five 12 in segments, with
/// A = 302 lb/in, B = 47 lb/in², G = 970 lb. By hand, each segment is
/// 12 {970 + 151 (C_{j−1} + C_j) + (47/6)(C_{j−1}² + C_{j−1} C_j + C_j²)}:
/// 12 × (6371.333 + 8875.333 + 9331.833 + 7568.5 + 4921.333) = 444 820 in·lb.
///
/// ```
/// use crash_core::case::{CrushProfile, Stiffness};
/// use crash_core::crush::crush_energy;
/// use crash_core::stiffness::us;
/// use crash_core::units::{FOOT_POUND, INCH};
///
/// let stiffness = Stiffness { A: us::a(302.0), B: us::b(47.0), G: us::g(970.0) };
/// let inches = |v: &[f64]| v.iter().map(|x| x * INCH).collect::<Vec<_>>();
/// let widths = inches(&[12.0; 5]);
/// let crush = inches(&[8.0, 12.0, 14.0, 13.0, 10.0, 6.0]);
/// let profile = CrushProfile::new(widths, crush).unwrap(); // 6 depths over 5 widths
/// let energy = crush_energy(stiffness, &profile); // J
/// let in_lb = energy / (FOOT_POUND / 12.0);
/// assert!((in_lb / 444_820.0 - 1.0).abs() < 1e-9);
/// ```
#[allow(non_snake_case)]
pub fn crush_energy(stiffness: Stiffness, profile: &CrushProfile) -> f64 {
    // n + 1 depths over n widths: the profile's invariant, so the pairing
    // below takes every segment.
    let Stiffness { A, B, G } = stiffness;
    profile
        .segment_widths()
        .iter()
        .zip(profile.depths().windows(2))
        .map(|(&w, c)| {
            let (c0, c1) = (c[0], c[1]);
            w * (G + 0.5 * A * (c0 + c1) + B / 6.0 * (c0 * c0 + c0 * c1 + c1 * c1))
        })
        .sum()
}

/// A profile converted to an oblique crush direction.
#[derive(Clone, Debug, PartialEq)]
pub struct ObliqueProfile {
    /// w_j' (m).
    pub widths: Vec<f64>,
    /// C_j' (m).
    pub crush: Vec<f64>,
}

/// Convert crush measured along a vehicle axis to the crush direction ξ_c.
///
/// Formula: C_j' = C_j / cos ξ_c (3.2c); w_j' = w_j cos ξ_c + (C_{j−1} − C_j) sin ξ_c (3.2d),
/// points ordered clockwise around the vehicle seen from above.
/// Units: m and rad; returns m. `Err(j)` (1-based segment) when some w_j' ≤ 0
/// (a profile too steep for that angle), or when |ξ_c| ≥ 90°.
/// Reference: Fonda, CRASH Revisited, eq. 3.2c,d.
///
/// # Examples
///
/// Two 20 in segments with C = 10, 6, 2 in, converted to ξ_c = 30°. By hand,
/// C' = C / cos 30° = 11.5470, 6.9282, 2.3094 in and
/// w' = 20 cos 30° + 4 sin 30° = 19.3205 in for both segments.
///
/// ```
/// use crash_core::crush::oblique_profile;
/// use crash_core::units::INCH;
///
/// let inches = |v: &[f64]| v.iter().map(|x| x * INCH).collect::<Vec<_>>();
/// let p = oblique_profile(&inches(&[20.0, 20.0]), &inches(&[10.0, 6.0, 2.0]), 30f64.to_radians()).unwrap();
/// assert!((p.widths[0] / INCH - 19.320_508).abs() < 1e-6);
/// assert!((p.crush[0] / INCH - 11.547_005).abs() < 1e-6);
///
/// // Too steep a profile for the angle: w' = 5 cos 60° − 10 sin 60° < 0 in segment 1.
/// assert_eq!(oblique_profile(&inches(&[5.0]), &inches(&[0.0, 10.0]), 60f64.to_radians()), Err(1));
/// ```
pub fn oblique_profile(widths: &[f64], crush: &[f64], crush_angle: f64) -> Result<ObliqueProfile, usize> {
    let (s, c) = trig::sin_cos(crush_angle);
    if c <= 1e-9 {
        return Err(1);
    }
    let mut out = Vec::with_capacity(widths.len());
    for (j, (&w, pair)) in widths.iter().zip(crush.windows(2)).enumerate() {
        let w_new = w * c + (pair[0] - pair[1]) * s;
        if w_new <= 0.0 {
            return Err(j + 1);
        }
        out.push(w_new);
    }
    Ok(ObliqueProfile {
        widths: out,
        crush: crush.iter().map(|&x| x / c).collect(),
    })
}

/// Crush energy over a profile converted to the crush direction, without
/// building the converted profile.
///
/// Formula: 3.2b over C_j' = C_j / cos ξ_c and w_j' = w_j cos ξ_c + (C_{j−1} − C_j) sin ξ_c.
/// Units: as [`crush_energy`] and [`oblique_profile`]; returns J, or
/// `Err(j)` as [`oblique_profile`] does.
/// Reference: Fonda, CRASH Revisited, eqs. 3.2b–d.
#[allow(non_snake_case)]
pub fn oblique_crush_energy(
    stiffness: Stiffness,
    widths: &[f64],
    crush: &[f64],
    crush_angle: f64,
) -> Result<f64, usize> {
    oblique_crush_energy_from_trig(stiffness, widths, crush, trig::sin_cos(crush_angle))
}

/// [`oblique_crush_energy`] with (sin, cos) ξ_c given (the fast path
/// computes them once a vehicle for 3.2c,d, 3.3 and 3.5); the same
/// arithmetic, so the same bits.
///
/// Formula: as [`oblique_crush_energy`], (s, c) = (sin, cos) ξ_c.
/// Units: as [`oblique_crush_energy`].
/// Reference: Fonda, CRASH Revisited, eqs. 3.2b–d.
#[allow(non_snake_case)]
pub fn oblique_crush_energy_from_trig(
    stiffness: Stiffness,
    widths: &[f64],
    crush: &[f64],
    (s, c): (f64, f64),
) -> Result<f64, usize> {
    let Stiffness { A, B, G } = stiffness;
    if c <= 1e-9 {
        return Err(1);
    }
    let mut energy = 0.0;
    let Some(&first) = crush.first() else {
        return Ok(energy);
    };
    // Each point's C_j / cos ξ_c and its square once, for both segments it
    // bounds: the same operations on the same operands as segment by
    // segment, so the same bits.
    let (mut prev, mut c0) = (first, first / c);
    let mut sq0 = c0 * c0;
    for (j, (&w, &next)) in widths.iter().zip(&crush[1..]).enumerate() {
        let width = oblique_width(w, (prev, next), (s, c));
        if width <= 0.0 {
            return Err(j + 1);
        }
        let segment = oblique_segment([A, B, G], c, width, next, (c0, sq0));
        energy += segment.energy;
        (prev, c0, sq0) = (next, segment.depth, segment.depth_squared);
    }
    Ok(energy)
}

/// A segment's converted width w_j' = w_j cos ξ_c + (C_{j−1} − C_j) sin ξ_c
/// (3.2c) of width `w` from depth `prev` to `next` as measured, (s, c) =
/// (sin, cos) ξ_c: written once for a scalar and for lanes.
#[inline(always)]
fn oblique_width<L: Lane>(w: L, (prev, next): (L, L), (s, c): (L, L)) -> L {
    w * c + (prev - next) * s
}

/// The rest of one segment of [`oblique_crush_energy_from_trig`] (3.2d)
/// and its energy (3.2b), written once for a scalar and for lanes.
struct ObliqueSegment<L> {
    /// C_j' = C_j / cos ξ_c, the segment's far end.
    depth: L,
    /// C_j'².
    depth_squared: L,
    /// w_j' (G + A (C_{j−1}' + C_j')/2 + B (C_{j−1}'² + C_{j−1}' C_j' + C_j'²)/6).
    energy: L,
}

/// [`ObliqueSegment`] of the segment of converted width `width` (from
/// [`oblique_width`]) to depth `next` as measured, its near end converted
/// (`c0`, `sq0` = C_{j−1}', C_{j−1}'²), with `k` = [A, B, G] and c = cos ξ_c.
#[inline(always)]
fn oblique_segment<L: Lane>(k: [L; 3], c: L, width: L, next: L, (c0, sq0): (L, L)) -> ObliqueSegment<L> {
    let [a, b, g] = k;
    let c1 = next / c;
    let sq1 = c1 * c1;
    let energy = width * (g + L::splat(0.5) * a * (c0 + c1) + b / L::splat(6.0) * (sq0 + c0 * c1 + sq1));
    ObliqueSegment {
        depth: c1,
        depth_squared: sq1,
        energy,
    }
}

/// Two profiles' [`oblique_crush_energy_from_trig`] in the two lanes of a
/// `wide::f64x2` (the two vehicles of the samplers' kernel), each lane the
/// scalar's bits. `None` unless both profiles have as many points and
/// segments as each other and both conversions succeed: then the scalar,
/// profile by profile, gives each result (and each error).
///
/// Formula: as [`oblique_crush_energy`], twice.
/// Units: as [`oblique_crush_energy`].
/// Reference: Fonda, CRASH Revisited, eqs. 3.2b–d.
pub fn pair_oblique_crush_energy_from_trig(
    stiffness: [Stiffness; 2],
    widths: [&[f64]; 2],
    crush: [&[f64]; 2],
    trig: [(f64, f64); 2],
) -> Option<[f64; 2]> {
    use wide::f64x2;
    let n = crush[0].len();
    if n == 0 || crush[1].len() != n || widths[0].len() != widths[1].len() {
        return None;
    }
    if trig[0].1 <= 1e-9 || trig[1].1 <= 1e-9 {
        return None;
    }
    let pair = |a: f64, b: f64| f64x2::from([a, b]);
    let [s1, s2] = stiffness;
    let k = [pair(s1.A, s2.A), pair(s1.B, s2.B), pair(s1.G, s2.G)];
    let (s, c) = (pair(trig[0].0, trig[1].0), pair(trig[0].1, trig[1].1));
    let (mut prev, mut energy) = (pair(crush[0][0], crush[1][0]), f64x2::splat(0.0));
    let mut c0 = prev / c;
    let mut sq0 = c0 * c0;
    let mut failed = f64x2::splat(0.0);
    // The scalar's segments: widths zipped with the points after the first.
    for j in 0..widths[0].len().min(n - 1) {
        let next = pair(crush[0][j + 1], crush[1][j + 1]);
        let width = oblique_width(pair(widths[0][j], widths[1][j]), (prev, next), (s, c));
        failed |= width.simd_le(f64x2::splat(0.0));
        let segment = oblique_segment(k, c, width, next, (c0, sq0));
        energy += segment.energy;
        (prev, c0, sq0) = (next, segment.depth, segment.depth_squared);
    }
    (!failed.any()).then(|| energy.to_array())
}

/// [`oblique_crush_energy_from_trig`] in lanes, one profile a lane
/// (`widths[j]`, `crush[j]` hold lane l's w_j, C_j in lane l): each lane's
/// energy, the scalar's bits, and the lanes where the conversion succeeds
/// (where the scalar gives `Ok`).
///
/// Formula: as [`oblique_crush_energy`], a profile a lane.
/// Units: as [`oblique_crush_energy`].
/// Reference: Fonda, CRASH Revisited, eqs. 3.2b–d.
#[inline(always)]
pub fn oblique_crush_energy_lanes<L: Lane>(
    stiffness: [L; 3],
    widths: &[L],
    crush: &[L],
    (s, c): (L, L),
) -> (L, L::Mask) {
    let [a, b, g] = stiffness;
    let converts = L::not(c.le(L::splat(1e-9)));
    let Some(&first) = crush.first() else {
        return (L::splat(0.0), converts);
    };
    let mut failed = L::mask(false);
    let mut energy = L::splat(0.0);
    let (mut prev, mut c0) = (first, first / c);
    let mut sq0 = c0 * c0;
    for (&w, &next) in widths.iter().zip(&crush[1..]) {
        let width = oblique_width(w, (prev, next), (s, c));
        failed = L::or(failed, width.le(L::splat(0.0)));
        let segment = oblique_segment([a, b, g], c, width, next, (c0, sq0));
        energy = energy + segment.energy;
        (prev, c0, sq0) = (next, segment.depth, segment.depth_squared);
    }
    (energy, L::and(converts, L::not(failed)))
}

/// Mean crush as measured: C̄ = Σ w_j (C_{j−1} + C_j) / (2 L).
///
/// Formula: C̄ = Σ_j w_j (C_{j−1} + C_j) / (2 Σ w_j).
/// Units: m; returns m.
/// Reference: Fonda, CRASH Revisited, eq. 3.3 (with ξ_c = 0) and 3.5.
pub fn mean_crush_measured(widths: &[f64], crush: &[f64]) -> f64 {
    let width: f64 = widths.iter().sum();
    let area: f64 = widths
        .iter()
        .zip(crush.windows(2))
        .map(|(&w, c)| w * (c[0] + c[1]))
        .sum();
    area / (2.0 * width)
}

/// Mean final crush depth along the crush direction.
///
/// Formula: C* = Σ w_j (C_{j−1} + C_j) / (2 L cos ξ_c).
/// Units: m, rad; returns m.
/// Reference: Fonda, CRASH Revisited, eq. 3.3.
pub fn mean_crush(widths: &[f64], crush: &[f64], crush_angle: f64) -> f64 {
    mean_crush_measured(widths, crush) / trig::cos(crush_angle)
}

/// Crush force in the direction of crush.
///
/// Formula: F_c' = L cos ξ_c (A + B C*) = L (A cos ξ_c + B C̄).
/// Units: A in N/m, B in N/m², L and C in m; returns N.
/// Reference: Fonda, CRASH Revisited, eq. 3.5 (\[PAPER\] the printed
/// w_t (A cos ξ_c + B C*) overstates the B term by 1/cos ξ_c).
///
/// # Examples
///
/// C = 8, 12, 14, 13, 10, 6 in over five 12 in segments: by hand the crushed
/// area is 12 (20 + 26 + 27 + 23 + 16) / 2 = 672 in², C̄ = 672/60 = 11.2 in,
/// and at ξ_c = 30° C* = 11.2 / cos 30° = 12.93265 in (3.3); with A = 302 lb/in
/// and B = 47 lb/in², F_c' = 60 (302 cos 30° + 47 × 11.2) = 47 276.4 lb.
///
/// ```
/// use crash_core::case::Stiffness;
/// use crash_core::crush::{crush_force, mean_crush};
/// use crash_core::stiffness::us;
/// use crash_core::units::{INCH, POUND_FORCE};
///
/// let inches = |v: &[f64]| v.iter().map(|x| x * INCH).collect::<Vec<_>>();
/// let (widths, crush) = (inches(&[12.0; 5]), inches(&[8.0, 12.0, 14.0, 13.0, 10.0, 6.0]));
/// let angle = 30f64.to_radians();
/// assert!((mean_crush(&widths, &crush, angle) / INCH - 12.932_65).abs() < 1e-5);
/// let stiffness = Stiffness { A: us::a(302.0), B: us::b(47.0), G: us::g(970.0) };
/// let f = crush_force(stiffness, &widths, &crush, angle) / POUND_FORCE;
/// assert!((f / 47_276.4 - 1.0).abs() < 1e-5);
/// ```
pub fn crush_force(stiffness: Stiffness, widths: &[f64], crush: &[f64], crush_angle: f64) -> f64 {
    crush_force_from_cos(stiffness, widths, crush, trig::cos(crush_angle))
}

/// [`crush_force`] with cos ξ_c given (shared with 3.2 and 3.3 by the fast
/// path); the same arithmetic, so the same bits.
///
/// Formula: F_c' = L (A cos ξ_c + B C̄), C̄ the measured mean crush.
/// Units: as [`crush_force`].
/// Reference: Fonda, CRASH Revisited, eq. 3.5.
pub fn crush_force_from_cos(stiffness: Stiffness, widths: &[f64], crush: &[f64], cos_crush_angle: f64) -> f64 {
    let width: f64 = widths.iter().sum();
    crush_force_from_sums(stiffness, width, mean_crush_measured(widths, crush), cos_crush_angle)
}

/// [`crush_force_from_cos`] with the profile's sums given: its width
/// `Σ w_j` and [`mean_crush_measured`] (the fast path computes them once
/// per case when the profile never varies); the same arithmetic, so the
/// same bits.
///
/// Formula: F_c' = L (A cos ξ_c + B C̄).
/// Units: A in N/m, B in N/m², L and C̄ in m; returns N.
/// Reference: Fonda, CRASH Revisited, eq. 3.5.
#[inline]
pub fn crush_force_from_sums(stiffness: Stiffness, width: f64, mean_measured: f64, cos_crush_angle: f64) -> f64 {
    crush_force_from_sums_lanes([stiffness.A, stiffness.B], width, mean_measured, cos_crush_angle)
}

/// [`crush_force_from_sums`] in lanes, `a_b` = [A, B]: each lane the
/// scalar's bits.
///
/// Formula: as [`crush_force_from_sums`]. Units: as it.
/// Reference: Fonda, CRASH Revisited, eq. 3.5.
#[inline(always)]
pub fn crush_force_from_sums_lanes<L: Lane>(a_b: [L; 2], width: L, mean_measured: L, cos_crush_angle: L) -> L {
    let [a, b] = a_b;
    width * (a * cos_crush_angle + b * mean_measured)
}

/// CRASH3's energy factor for oblique force, capped.
///
/// Formula: min(1 + tan² α, cap), α the PDOF's angle from the surface normal.
/// Units: α in rad; returns a pure number.
/// Reference: Fonda, CRASH Revisited, eq. 4.3b (1/cos² α) and the OBLIQUE IMPACT section.
pub fn crash3_oblique_factor(alpha: f64, cap: f64) -> f64 {
    let t = alpha.tan();
    (1.0 + t * t).min(cap)
}

/// Centroid of the crushed area in the face's own frame.
///
/// Formula: u = ∫ u C du / ∫ C du, c = ∫ ½ C² du / ∫ C du over the
/// piecewise linear profile, u measured clockwise from the damage centre,
/// c inward from the undamaged surface. With no crush, the damage centre on the surface.
/// Units: m; returns (u, c) in m.
/// Reference: CRASH3 computed it (EQUATIONS.md, "What the paper leaves to the program").
///
/// # Examples
///
/// A wedge 0 → 12 in over 60 in is a triangle: its centroid lies a sixth of
/// the width from the centre toward the deep end, u = +10 in, and a third of
/// the depth in, c = 4 in.
///
/// ```
/// use crash_core::crush::centroid_on_face;
/// use crash_core::units::INCH;
///
/// let (u, c) = centroid_on_face(&[60.0 * INCH], &[0.0, 12.0 * INCH]);
/// assert!((u / INCH - 10.0).abs() < 1e-9 && (c / INCH - 4.0).abs() < 1e-9);
/// ```
pub fn centroid_on_face(widths: &[f64], crush: &[f64]) -> (f64, f64) {
    let width: f64 = widths.iter().sum();
    let mut u0 = -0.5 * width;
    let (mut area, mut moment_u, mut moment_c) = (0.0, 0.0, 0.0);
    for (&w, c) in widths.iter().zip(crush.windows(2)) {
        let (c0, c1) = (c[0], c[1]);
        let dc = c1 - c0;
        area += w * (c0 + c1) / 2.0;
        // ∫ u C du over [u0, u0 + w] with C linear from c0 to c1.
        moment_u += w * (u0 * c0 + u0 * dc / 2.0 + w * c0 / 2.0 + w * dc / 3.0);
        // ∫ ½ C² du.
        moment_c += w * (c0 * c0 + c0 * c1 + c1 * c1) / 6.0;
        u0 += w;
    }
    if area <= 0.0 {
        return (0.0, 0.0);
    }
    (moment_u / area, moment_c / area)
}

/// Area between the undamaged face and the profile.
///
/// Formula: A_c = Σ_j w_j (C_{j−1} + C_j) / 2 (trapezoids).
/// Units: w and C in m; returns m².
/// Reference: the weights of the corner-damage centroid (the paper's
/// Figure 2c); L C̄ of eq. 3.3.
pub fn crushed_area(widths: &[f64], crush: &[f64]) -> f64 {
    widths
        .iter()
        .zip(crush.windows(2))
        .map(|(&w, c)| w * (c[0] + c[1]) / 2.0)
        .sum()
}

/// The crush centroid of a whole damage in body axes: its own profile's,
/// or for a corner damage the area-weighted centroid of its two parts.
///
/// Formula: x = (A1 x1 + A2 x2)/(A1 + A2), likewise y; A the crushed areas.
/// Units: m; returns (x, y) in m.
/// Reference: the paper's Figure 2c (corner damage divided along the corner trace).
pub fn damage_centroid(vehicle: &Vehicle, d: &crate::case::Damage) -> (f64, f64) {
    // The profiles' own moments: computed once while a profile is unchanged.
    let main = face_to_body(vehicle, d.face, d.offset, d.profile.face_centroid());
    let Some(c) = &d.corner else { return main };
    let corner = face_to_body(vehicle, c.face, c.offset, c.profile.face_centroid());
    let (a1, a2) = (d.profile.crushed_area(), c.profile.crushed_area());
    if a1 + a2 <= 0.0 {
        return main;
    }
    (
        (a1 * main.0 + a2 * corner.0) / (a1 + a2),
        (a1 * main.1 + a2 * corner.1) / (a1 + a2),
    )
}

/// The crush centroid in body axes (x forward, y right, from the mass centre).
///
/// Formula: [`face_to_body`] at the face centroid (u, c) of
/// [`centroid_on_face`].
/// Units: m; returns (x, y) in m.
/// Reference: EQUATIONS.md conventions (clockwise point order, offsets).
pub fn centroid_in_body(vehicle: &Vehicle, face: Face, offset: f64, widths: &[f64], crush: &[f64]) -> (f64, f64) {
    face_to_body(vehicle, face, offset, centroid_on_face(widths, crush))
}

/// A point of a damaged face in body axes (x forward, y right, from the
/// mass centre): u along the face, clockwise from the damage centre, and c
/// inward from the undamaged surface. [`centroid_in_body`] is this at the
/// face centroid; the reports draw the crushed contour with it.
///
/// Formula: front (x_f − c, D + u); right (x_m + D − u, W/2 − c);
/// rear (x_r + c, D − u); left (x_m + D + u, −W/2 + c); x_f, x_r the front
/// and rear faces, x_m their midpoint, D the damage offset.
/// Units: m; returns (x, y) in m.
/// Reference: EQUATIONS.md conventions (clockwise point order, offsets).
///
/// # Examples
///
/// A 4.5 m long, 1.8 m wide car whose front face is 2.1 m ahead of its mass
/// centre (rear face −2.4 m, midpoint −0.15 m): 0.3 m along and 0.1 m into
/// the front is (2.0, 0.3); into the right side, (−0.45, 0.8).
///
/// ```
/// use crash_core::case::{Body, Face, Vehicle};
/// use crash_core::crush::face_to_body;
///
/// let body = Body {
///     mass: 1500.0,
///     front_axle: 1.2,
///     rear_axle: 1.5,
///     yaw_radius: 1.3,
///     length: 4.5,
///     width: 1.8,
///     front_overhang: 0.9,
/// };
/// let car = Vehicle::new("car", body, 0.0);
/// let (x, y) = face_to_body(&car, Face::Front, 0.0, (0.3, 0.1));
/// assert!((x - 2.0).abs() < 1e-12 && (y - 0.3).abs() < 1e-12);
/// let (x, y) = face_to_body(&car, Face::Right, 0.0, (0.3, 0.1));
/// assert!((x + 0.45).abs() < 1e-12 && (y - 0.8).abs() < 1e-12);
/// ```
pub fn face_to_body(vehicle: &Vehicle, face: Face, offset: f64, (u, c): (f64, f64)) -> (f64, f64) {
    let x_front = vehicle.front_face_x();
    let x_rear = vehicle.rear_face_x();
    let x_mid = 0.5 * (x_front + x_rear);
    let half_width = 0.5 * vehicle.body.width;
    match face {
        Face::Front => (x_front - c, offset + u),
        Face::Right => (x_mid + offset - u, half_width - c),
        Face::Rear => (x_rear + c, offset - u),
        Face::Left => (x_mid + offset + u, -half_width + c),
    }
}

#[cfg(test)]
#[allow(non_snake_case)]
mod tests {
    use super::*;
    use crate::case::Face;
    use crate::stiffness::us;
    use crate::units::{FOOT_POUND, INCH};
    use approx::assert_relative_eq;

    fn stiff(A: f64, B: f64, G: f64) -> Stiffness {
        Stiffness {
            A: us::a(A),
            B: us::b(B),
            G: us::g(G),
        }
    }

    fn inches(v: &[f64]) -> Vec<f64> {
        v.iter().map(|x| x * INCH).collect()
    }

    /// Energy in in·lb from US-unit inputs.
    fn profile(widths: &[f64], crush: &[f64]) -> CrushProfile {
        CrushProfile::new(widths.to_vec(), crush.to_vec()).unwrap()
    }

    fn energy_in_lb(s: Stiffness, w: &[f64], c: &[f64]) -> f64 {
        crush_energy(s, &profile(&inches(w), &inches(c))) / (FOOT_POUND / 12.0)
    }

    #[test]
    fn two_point_energy_by_hand() {
        // Uniform crush 10 in over 60 in, A = 300 lb/in, B = 50 lb/in², G = 900 lb:
        // E = 60 (900 + 300·10 + 0.5·50·100) = 60 × 6400 = 384 000 in·lb.
        let e = energy_in_lb(stiff(300.0, 50.0, 900.0), &[60.0], &[10.0, 10.0]);
        assert_relative_eq!(e, 384_000.0, max_relative = 1e-12);
        // Wedge 0 → 12 in over 60 in: 60 (900 + 150·12 + (50/6)·144) = 60 × 3900 = 234 000.
        let e = energy_in_lb(stiff(300.0, 50.0, 900.0), &[60.0], &[0.0, 12.0]);
        assert_relative_eq!(e, 234_000.0, max_relative = 1e-12);
    }

    #[test]
    fn six_point_energy_by_hand() {
        // C = 8, 12, 14, 13, 10, 6 in over L = 60 in (w = 12), A = 302, B = 47, G = 970.
        // Per segment: 12 {970 + 151 (C0 + C1) + (47/6)(C0² + C0C1 + C1²)}:
        //  8,12: 970 + 3020 + 7.8333·(64+96+144=304) = 6371.333
        // 12,14: 970 + 3926 + 7.8333·(144+168+196=508) = 8875.333
        // 14,13: 970 + 4077 + 7.8333·(196+182+169=547) = 9331.833
        // 13,10: 970 + 3473 + 7.8333·(169+130+100=399) = 7568.5
        // 10, 6: 970 + 2416 + 7.8333·(100+60+36=196)  = 4921.333
        // Sum 37068.333 × 12 = 444 820 in·lb = 37 068.3 ft·lb.
        let e = energy_in_lb(
            stiff(302.0, 47.0, 970.0),
            &[12.0; 5],
            &[8.0, 12.0, 14.0, 13.0, 10.0, 6.0],
        );
        assert_relative_eq!(e, 444_820.0, max_relative = 1e-9);
    }

    #[test]
    fn uneven_segments_by_hand() {
        // Widths 10, 30, 20 in; crush 0, 6, 6, 2 in; A = 200, B = 40, G = 500:
        // 10 {500 + 100·6 + (40/6)·36} = 10 × 1340 = 13 400
        // 30 {500 + 100·12 + (40/6)·108} = 30 × 2420 = 72 600
        // 20 {500 + 100·8 + (40/6)·52} = 20 × 1646.667 = 32 933.33
        // Sum 118 933.33 in·lb.
        let e = energy_in_lb(stiff(200.0, 40.0, 500.0), &[10.0, 30.0, 20.0], &[0.0, 6.0, 6.0, 2.0]);
        assert_relative_eq!(e, 118_933.333_333, max_relative = 1e-9);
    }

    #[test]
    fn uneven_segments_equal_a_refined_even_profile() {
        // A straight segment split in two gives the same energy (the integral is exact).
        let s = stiff(250.0, 60.0, 520.0);
        let one = energy_in_lb(s, &[40.0], &[4.0, 12.0]);
        let two = energy_in_lb(s, &[10.0, 30.0], &[4.0, 6.0, 12.0]);
        assert_relative_eq!(one, two, max_relative = 1e-12);
    }

    #[test]
    fn oblique_conversion_by_hand() {
        // ξ_c = 30°: C' = C/cos 30° ; w' = w cos 30° + (C_{j−1} − C_j) sin 30°.
        // w = 20, 20 in; C = 10, 6, 2 in: w1' = 17.3205 + 2 = 19.3205, w2' = 19.3205;
        // C' = 11.5470, 6.9282, 2.3094 in.
        let p = oblique_profile(&inches(&[20.0, 20.0]), &inches(&[10.0, 6.0, 2.0]), 30f64.to_radians()).unwrap();
        assert_relative_eq!(p.widths[0] / INCH, 19.320_508, max_relative = 1e-7);
        assert_relative_eq!(p.widths[1] / INCH, 19.320_508, max_relative = 1e-7);
        assert_relative_eq!(p.crush[0] / INCH, 11.547_005, max_relative = 1e-7);
        assert_relative_eq!(p.crush[2] / INCH, 2.309_401, max_relative = 1e-6);
        // Energy with A = 300, B = 50, G = 900 over the converted profile, by hand:
        // seg 1: 19.320508 {900 + 150·18.475209 + (50/6)(133.3333 + 80 + 48)}
        //      = 19.320508 {900 + 2771.2813 + 2177.7778} = 19.320508 × 5849.0591 = 113 006.8
        // seg 2: 19.320508 {900 + 150·9.237604 + (50/6)(48 + 16 + 5.3333)}
        //      = 19.320508 {900 + 1385.6406 + 577.7778} = 19.320508 × 2863.4184 = 55 322.7
        // Sum 168 329.5 in·lb.
        let e = crush_energy(stiff(300.0, 50.0, 900.0), &profile(&p.widths, &p.crush)) / (FOOT_POUND / 12.0);
        assert_relative_eq!(e, 168_329.5, max_relative = 1e-6);
        // A steep profile against the angle fails: w' = 5 cos 60° + (0 − 10) sin 60° < 0.
        assert_eq!(
            oblique_profile(&inches(&[5.0]), &inches(&[0.0, 10.0]), 60f64.to_radians()),
            Err(1)
        );
    }

    #[test]
    fn streamed_oblique_energy_equals_the_converted_profile() {
        let s = stiff(302.0, 47.0, 970.0);
        let w = inches(&[10.0, 14.0, 12.0, 12.0, 12.0]);
        let c = inches(&[8.0, 12.0, 14.0, 13.0, 10.0, 6.0]);
        for deg in [-40.0f64, -25.0, -5.0, 0.0, 10.0, 28.8, 45.0] {
            let p = oblique_profile(&w, &c, deg.to_radians()).unwrap();
            let slow = crush_energy(s, &profile(&p.widths, &p.crush));
            let fast = oblique_crush_energy(s, &w, &c, deg.to_radians()).unwrap();
            assert_relative_eq!(fast, slow, max_relative = 1e-14);
        }
        assert_eq!(
            oblique_crush_energy(s, &inches(&[5.0]), &inches(&[0.0, 10.0]), 60f64.to_radians()),
            Err(1)
        );
    }

    #[test]
    fn zero_angle_conversion_is_identity() {
        let w = inches(&[12.0; 5]);
        let c = inches(&[8.0, 12.0, 14.0, 13.0, 10.0, 6.0]);
        let p = oblique_profile(&w, &c, 0.0).unwrap();
        assert_eq!(p.widths, w);
        assert_eq!(p.crush, c);
    }

    #[test]
    fn mean_crush_and_force_by_hand() {
        // C = 8, 12, 14, 13, 10, 6 over 60 in: area = 12 (20+26+27+23+16)/2 = 672 in²; C̄ = 11.2 in.
        let w = inches(&[12.0; 5]);
        let c = inches(&[8.0, 12.0, 14.0, 13.0, 10.0, 6.0]);
        assert_relative_eq!(mean_crush_measured(&w, &c) / INCH, 11.2, max_relative = 1e-12);
        // At 30°: C* = 11.2 / 0.8660254 = 12.93265 in.
        assert_relative_eq!(
            mean_crush(&w, &c, 30f64.to_radians()) / INCH,
            12.932_65,
            max_relative = 1e-6
        );
        // F = 60 (302 cos 30° + 47 × 11.2) = 60 (261.540 + 526.4) = 47 276.4 lb.
        let f = crush_force(stiff(302.0, 47.0, 970.0), &w, &c, 30f64.to_radians()) / crate::units::POUND_FORCE;
        assert_relative_eq!(f, 47_276.4, max_relative = 1e-5);
    }

    #[test]
    fn crash3_factor_capped_at_two() {
        assert_relative_eq!(
            crash3_oblique_factor(30f64.to_radians(), 2.0),
            4.0 / 3.0,
            max_relative = 1e-12
        );
        assert_relative_eq!(crash3_oblique_factor(60f64.to_radians(), 2.0), 2.0);
        assert_relative_eq!(
            crash3_oblique_factor(60f64.to_radians(), 10.0),
            4.0,
            max_relative = 1e-12
        );
    }

    #[test]
    fn centroid_in_body_axes_on_every_face_by_hand() {
        // a = 40, overhang 35, length 180, width 70 in: front face x = 75,
        // rear face x = −105, middle of the sides x = −15; half width 35.
        let body = crate::case::Body {
            mass: 1500.0,
            front_axle: 40.0 * INCH,
            rear_axle: 60.0 * INCH,
            yaw_radius: 50.0 * INCH,
            length: 180.0 * INCH,
            width: 70.0 * INCH,
            front_overhang: 35.0 * INCH,
        };
        let v = Vehicle::new("", body, 0.0);
        let w = inches(&[60.0]);
        let uniform = inches(&[10.0, 10.0]);
        // Uniform 10 in (c = 5 in), offset D = 5 in:
        for (face, x, y) in [
            (Face::Front, 70.0, 5.0),   // (75 − 5, D)
            (Face::Right, -10.0, 30.0), // (−15 + D, 35 − 5)
            (Face::Rear, -100.0, 5.0),  // (−105 + 5, D)
            (Face::Left, -10.0, -30.0), // (−15 + D, −35 + 5)
        ] {
            let (cx, cy) = centroid_in_body(&v, face, 5.0 * INCH, &w, &uniform);
            assert_relative_eq!(cx / INCH, x, epsilon = 1e-9);
            assert_relative_eq!(cy / INCH, y, epsilon = 1e-9);
        }
        // A wedge 0 → 12 in along the right side (front to rear, clockwise):
        // u = +10 in toward the rear, c = 4 in: (−15 + 5 − 10, 35 − 4) = (−20, 31).
        let (cx, cy) = centroid_in_body(&v, Face::Right, 5.0 * INCH, &w, &inches(&[0.0, 12.0]));
        assert_relative_eq!(cx / INCH, -20.0, epsilon = 1e-9);
        assert_relative_eq!(cy / INCH, 31.0, epsilon = 1e-9);
        // Force from the right (PDOF 90°, force direction −90° in body):
        // h = y cos(−90°) − x sin(−90°) = x = −20 in; γ = 50²/(20² + 50²) = 0.86207.
        let h = crate::damage::lever_arm((cx, cy), -std::f64::consts::FRAC_PI_2);
        assert_relative_eq!(h / INCH, -20.0, epsilon = 1e-9);
        assert_relative_eq!(
            crate::damage::effective_mass_factor(h, 50.0 * INCH),
            2500.0 / 2900.0,
            max_relative = 1e-12
        );
    }

    #[test]
    fn centroid_of_uniform_and_wedge_profiles() {
        // Uniform 10 in over 60 in: u = 0, c = 5 in.
        let (u, c) = centroid_on_face(&inches(&[60.0]), &inches(&[10.0, 10.0]));
        assert_relative_eq!(u, 0.0, epsilon = 1e-12);
        assert_relative_eq!(c / INCH, 5.0, max_relative = 1e-12);
        // Wedge 0 → 12 over 60 in (triangle): u = +60/6 = 10 in from centre, c = 12/3 = 4 in.
        let (u, c) = centroid_on_face(&inches(&[60.0]), &inches(&[0.0, 12.0]));
        assert_relative_eq!(u / INCH, 10.0, max_relative = 1e-12);
        assert_relative_eq!(c / INCH, 4.0, max_relative = 1e-12);
    }

    #[test]
    fn paired_oblique_energies_are_each_ones_bits() {
        // Profiles in SI units, angles on both sides of the normal, small
        // and large; a conversion that fails in one lane gives `None`.
        let (w6, w5) = ([0.3, 0.3, 0.3, 0.3, 0.3], [0.25, 0.25, 0.25, 0.25]);
        let c6a = [0.1, 0.25, 0.38, 0.4, 0.28, 0.13];
        let c6b = [0.23, 0.28, 0.3, 0.3, 0.28, 0.0];
        let k = [stiff(25_000.0, 330_000.0, 950.0), stiff(62_000.0, 234_000.0, 8_200.0)];
        let mut checked = 0;
        for (i, deg) in [-80.0, -44.9, -25.0, -3.0, 0.0, 7.0, 25.0, 44.9, 60.0, 89.0]
            .iter()
            .enumerate()
        {
            let t = [
                trig::sin_cos(deg * crate::units::DEGREE),
                trig::sin_cos((i as f64 * 17.0 - 70.0) * crate::units::DEGREE),
            ];
            let each = [
                oblique_crush_energy_from_trig(k[0], &w6, &c6a, t[0]),
                oblique_crush_energy_from_trig(k[1], &w6, &c6b, t[1]),
            ];
            let both = pair_oblique_crush_energy_from_trig(k, [&w6, &w6], [&c6a, &c6b], t);
            match (each, both) {
                ([Ok(a), Ok(b)], Some([x, y])) => {
                    assert_eq!((a.to_bits(), b.to_bits()), (x.to_bits(), y.to_bits()), "{deg}");
                    checked += 1;
                }
                ([Ok(_), Ok(_)], None) => panic!("both convert at {deg}, the pair did not"),
                (_, both) => assert_eq!(both, None, "{deg}"),
            }
        }
        assert!(checked >= 5, "{checked}");
        // Profiles of different lengths: left to the scalar.
        let c5 = [0.1, 0.2, 0.2, 0.2, 0.1];
        let t = [trig::sin_cos(0.2), trig::sin_cos(0.3)];
        assert_eq!(pair_oblique_crush_energy_from_trig(k, [&w6, &w5], [&c6a, &c5], t), None);
    }
}
