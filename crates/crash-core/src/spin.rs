//! Speed at separation from the run-out: sliding (1.1) and spinning
//! (1.2–1.9), with the closed-loop iteration on ρ* (revised) or CRASH3's
//! locked polynomials, trial search and skid switch.

use crate::case::{LeverArm, Trajectory};
use crate::trig::Lane;
use crate::units::{DEGREE, G, INCH};

/// `x` in every lane (the constants of the equations below, written once
/// for a scalar and for SIMD lanes).
#[inline(always)]
fn c<L: Lane>(x: f64) -> L {
    L::splat(x)
}

/// Speed at the start of a uniformly decelerated slide.
///
/// Formula: U = √(U_e² + 2 θ μ g s).
/// Units: U_e in m/s, s in m, θ and μ dimensionless; returns m/s.
/// Reference: Fonda, CRASH Revisited, eq. 1.1.
///
/// # Examples
///
/// A locked slide (θ = 1) to rest over 50 ft at μ = 0.7, by hand:
/// U = √(2 × 0.7 × 9.80665 × 15.24) = √209.235 = 14.46495 m/s = 32.357 mph.
///
/// ```
/// use crash_core::spin::slide_speed;
/// use crash_core::units::{FOOT, MPH};
///
/// let u = slide_speed(0.0, 1.0, 0.7, 50.0 * FOOT);
/// assert!((u - 14.464_95).abs() < 1e-5);
/// assert!((u / MPH - 32.357).abs() < 1e-3);
/// ```
pub fn slide_speed(end_speed: f64, braking: f64, friction: f64, distance: f64) -> f64 {
    slide_speed_lanes(end_speed, braking, friction, distance)
}

/// [`slide_speed`] in lanes.
#[inline(always)]
fn slide_speed_lanes<L: Lane>(end_speed: L, braking: L, friction: L, distance: L) -> L {
    (end_speed * end_speed + c::<L>(2.0) * braking * friction * c(G) * distance).sqrt()
}

/// The five empirical coefficients of CRASH's spin-out fit (of one
/// run-out, `f64`, or of several in SIMD lanes, [`Lane`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Alphas<L = f64> {
    /// α1: rotation ψ_s = ψ̇_s T / α1 (1.2).
    pub a1: L,
    /// α2: angular impulse while endwise (1.4).
    pub a2: L,
    /// α3: braking impulse while endwise (1.5).
    pub a3: L,
    /// α4: impulse while broadside (1.5).
    pub a4: L,
    /// α5: travel s_s = (U_s + U_f) T / α5 (1.3).
    pub a5: L,
}

/// CRASH's polynomials in ρ*, the radius to the instant centre in kilo-inches.
///
/// Formula: α1 = 2.6 − 7.5ρ* + 15ρ*², α2 = 0.9 − 4ρ* + 8ρ*²,
/// α3 = 0.23 + 5ρ* − 10ρ*², α4 = 0.67 + 1.6ρ* − 5ρ*² + 6ρ*³,
/// α5 = 1.2 + 17ρ* − 99ρ*² + 181ρ*³.
/// Units: ρ* in thousands of inches (the fit's own unit); returns pure numbers.
/// Reference: Fonda, CRASH Revisited, polynomials after eq. 1.6.
///
/// # Examples
///
/// At ρ* = 0.25 (250 in), where CRASH3 locks them, the polynomials are
/// 1.6625, 0.4000, 0.8550, 0.85125 and 2.0906 (EQUATIONS.md 1.9; the paper
/// prints the roundings 1.66, 0.40, 0.85, 0.85 and 2.08, a misprint for 2.09).
/// By hand, α5 = 1.2 + 4.25 − 6.1875 + 2.828125 = 2.090625.
///
/// ```
/// let a = crash_core::spin::alphas(0.25);
/// let paper = [1.6625, 0.4000, 0.8550, 0.85125, 2.090625];
/// for (value, expected) in [a.a1, a.a2, a.a3, a.a4, a.a5].into_iter().zip(paper) {
///     assert!((value - expected).abs() < 1e-12);
/// }
/// ```
pub fn alphas(rho_star: f64) -> Alphas {
    alphas_lanes(rho_star)
}

/// [`alphas`] in lanes: each lane's the scalar's bit for bit.
#[inline(always)]
pub fn alphas_lanes<L: Lane>(rho_star: L) -> Alphas<L> {
    let r = rho_star;
    Alphas {
        a1: c::<L>(2.6) - c::<L>(7.5) * r + c::<L>(15.0) * r * r,
        a2: c::<L>(0.9) - c::<L>(4.0) * r + c::<L>(8.0) * r * r,
        a3: c::<L>(0.23) + c::<L>(5.0) * r - c::<L>(10.0) * r * r,
        a4: c::<L>(0.67) + c::<L>(1.6) * r - c::<L>(5.0) * r * r + c::<L>(6.0) * r * r * r,
        a5: c::<L>(1.2) + c::<L>(17.0) * r - c::<L>(99.0) * r * r + c::<L>(181.0) * r * r * r,
    }
}

/// Spin time from the quadratic T² + 2 B T − C = 0.
///
/// Formula: T = √(C + B²) − B, B = U_f / (α4 μ g),
/// C = { k² α1 ψ_s (1 − α3 θ/α4) / (α2 λ) + α5 s_s / α4 } / (μ g),
/// λ the lever arm of the tyre forces (0.5 l, or √(ab)).
/// Units: k, λ, s_s in m; ψ_s in rad (magnitude); U_f in m/s; returns s,
/// or `None` when C + B² < 0 or T ≤ 0 (no real, positive root).
/// Reference: Fonda, CRASH Revisited, eq. 1.6c (\[OCR\] α3, not α1, in C).
///
/// # Examples
///
/// One round of 1.6 by hand at ρ* = 0.1 (α1 = 2.0, α2 = 0.58, α3 = 0.63,
/// α4 = 0.786, α5 = 2.091), k = 1.2 m, λ = 1.3 m, ψ_s = π, s_s = 10 m,
/// U_f = 0, μ = 0.8, θ = 0.5: C = {1.44 · 2.0 · π · (1 − 0.315/0.786) /
/// (0.58 · 1.3) + 2.091 · 10 / 0.786} / (0.8 g) = (7.19067 + 26.60305) /
/// 7.84532 = 4.30750, B = 0, T = √C = 2.07545 s.
///
/// ```
/// use crash_core::spin::{alphas, spin_time};
///
/// let t = spin_time(alphas(0.1), 1.2, 1.3, std::f64::consts::PI, 10.0, 0.0, 0.8, 0.5).unwrap();
/// assert!((t - 2.07545).abs() < 5e-5);
/// ```
#[allow(clippy::too_many_arguments, non_snake_case)]
pub fn spin_time(
    al: Alphas,
    yaw_radius: f64,
    lever: f64,
    spin_angle: f64,
    spin_distance: f64,
    post_spin_speed: f64,
    friction: f64,
    braking: f64,
) -> Option<f64> {
    let run = Spin::new(
        spin_angle,
        spin_distance,
        friction,
        braking,
        yaw_radius,
        lever,
        post_spin_speed,
        0.0,
    );
    let ((T, _, _), root, _) = evaluate_lanes(al, &run);
    root.then_some(T)
}

/// The start of both spin iterations (the revised Newton walk and
/// CRASH3's trial walk): ρ* (1.9) at the paper's α1 = α5 = T = 2.0,
/// α2 = α3 = α4 = 0.
///
/// Units: as [`rho_star`]; `u_f` the post-spin speed (m/s), `psi` |ψ_s| (rad).
/// Reference: Fonda, CRASH Revisited, eq. 1.9 and the text after it.
fn start_rho(t: &Trajectory, u_f: f64, psi: f64) -> f64 {
    start_rho_lanes(t.spin_distance, u_f, psi)
}

/// [`start_rho`] in lanes.
#[inline(always)]
fn start_rho_lanes<L: Lane>(spin_distance: L, u_f: L, psi: L) -> L {
    let start = Alphas {
        a1: c(2.0),
        a2: c(0.0),
        a3: c(0.0),
        a4: c(0.0),
        a5: c(2.0),
    };
    const START_TIME: f64 = 2.0;
    rho_star_lanes(start, spin_distance, c(START_TIME), u_f, psi)
}

/// Radius to the instant centre at separation, in kilo-inches.
///
/// Formula: ρ* = 0.001 (α5 s_s − T U_f) / (α1 ψ_s) = 0.001 U_s / ψ̇_s.
/// Units: s_s in m, T in s, U_f in m/s, ψ_s in rad; returns thousands of inches.
/// Reference: Fonda, CRASH Revisited, eq. 1.9.
pub fn rho_star(al: Alphas, spin_distance: f64, spin_time: f64, post_spin_speed: f64, spin_angle: f64) -> f64 {
    rho_star_lanes(al, spin_distance, spin_time, post_spin_speed, spin_angle)
}

/// [`rho_star`] in lanes.
#[inline(always)]
fn rho_star_lanes<L: Lane>(al: Alphas<L>, spin_distance: L, spin_time: L, post_spin_speed: L, spin_angle: L) -> L {
    c::<L>(0.001) * (al.a5 * spin_distance - spin_time * post_spin_speed) / (al.a1 * spin_angle) / c(INCH)
}

/// How the separation speed was found.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum RunoutMethod {
    /// Pure slide, ψ_s = 0 (1.1).
    Slide,
    /// Spin solution (1.6).
    Spin,
    /// CRASH3's switch to the skid solution (ρ ≥ 500 in or ψ_s ≤ 20°).
    Skid,
}

/// The separation state found from a run-out.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Runout {
    /// Slide, spin or CRASH3's skid switch.
    pub method: RunoutMethod,
    /// U_s (m/s), eq. 1.6a (or 1.1).
    pub separation_speed: f64,
    /// ψ̇_s (rad/s), signed like ψ_s, eq. 1.6b.
    pub yaw_rate: f64,
    /// T, spin time (s), eq. 1.6c.
    pub spin_time: f64,
    /// U_f, speed at the end of rotation (m/s), eq. 1.1 over s_f.
    pub post_spin_speed: f64,
    /// U_f / (θ μ g), time of the final translation (s).
    pub post_spin_time: f64,
    /// ρ* used in the polynomials (kilo-inches).
    pub rho_star: f64,
    /// t1, the endwise time of 1.4 (s); t2 = T − t1.
    pub endwise_time: f64,
    /// Rounds of the ρ* iteration (or of CRASH3's trial search).
    pub iterations: u32,
    /// False when the iteration hit its round limit.
    pub converged: bool,
}

/// Why a run-out has no solution.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RunoutError {
    /// C + B² < 0 or T ≤ 0 in 1.6c.
    NoRealRoot,
    /// θ = 0 with s_f > 0: no deceleration over the final translation.
    NoFinalDeceleration,
    /// The solution gives U_s < 0: the spin distance is too short for the
    /// spin angle and final translation (outside the fit).
    NegativeSpeed,
}

impl std::fmt::Display for RunoutError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RunoutError::NoRealRoot => write!(f, "the spin quadratic (1.6c) has no real positive root"),
            RunoutError::NoFinalDeceleration => {
                write!(
                    f,
                    "braking θ = 0 with a final translation s_f > 0 has no solution (no deceleration)"
                )
            }
            RunoutError::NegativeSpeed => write!(
                f,
                "the spin solution (1.6a) gives a negative separation speed: the spin distance is too short for the spin angle and final translation"
            ),
        }
    }
}

/// The lever arm λ of the tyre forces in the spin analysis.
///
/// Formula: λ = 0.5 (a + b) = 0.5 l ([`LeverArm::Mean`]) or λ = √(ab)
/// ([`LeverArm::Geometric`]).
/// Units: a, b in m; returns m.
/// Reference: Fonda, CRASH Revisited, eq. 1.4 (the paper allows both forms;
/// EQUATIONS.md, Conventions).
pub fn lever_arm(form: LeverArm, front_axle: f64, rear_axle: f64) -> f64 {
    match form {
        LeverArm::Mean => 0.5 * (front_axle + rear_axle),
        LeverArm::Geometric => (front_axle * rear_axle).sqrt(),
    }
}

const MAX_ROUNDS: u32 = 200;
/// The fixed point is accepted when |clamp(g(ρ*)) − ρ*| is below this (kin).
const RHO_TOLERANCE: f64 = 1e-12;
/// A bracket narrower than this (kin) cannot be split further in f64.
const BRACKET_FLOOR: f64 = 1e-15;

/// One evaluation of 1.6: (T, U_s, |ψ̇_s|).
type State<L = f64> = (L, L, L);

/// One evaluation of 1.6 at given coefficients: (T, U_s, |ψ̇_s|).
fn evaluate(al: Alphas, t: &Trajectory, k: f64, lever: f64, u_f: f64) -> Option<State> {
    let run = Spin::new(
        t.spin_angle.abs(),
        t.spin_distance,
        t.friction,
        t.braking,
        k,
        lever,
        u_f,
        0.0,
    );
    let (state, root, _) = evaluate_lanes(al, &run);
    root.then_some(state)
}

/// What the evaluation of 1.6 and 1.9 reads of one run-out (or of several,
/// in lanes), with the terms that do not change from round to round
/// computed once: |ψ_s|, s_s, θ, U_f, the cap on ρ*, k² |ψ_s| / λ,
/// 1 / (μ g), U_f / (μ g) and 0.001 / (|ψ_s| · 1 in).
#[derive(Clone, Copy)]
struct Spin<L> {
    psi: L,
    spin_distance: L,
    braking: L,
    u_f: L,
    rho_cap: L,
    /// k² |ψ_s| / λ (m rad).
    turn: L,
    /// 1 / (μ g) (s²/m).
    per_mug: L,
    /// U_f / (μ g) (s).
    b_top: L,
    /// 0.001 / (|ψ_s| · 1 in): from U_s/ψ̇_s-like metres to kilo-inches.
    to_rho: L,
}

impl<L: Lane> Spin<L> {
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn new(psi: L, spin_distance: L, friction: L, braking: L, yaw_radius: L, lever: L, u_f: L, rho_cap: L) -> Self {
        let per_mug = c::<L>(1.0) / (friction * c(G));
        Spin {
            psi,
            spin_distance,
            braking,
            u_f,
            rho_cap,
            turn: yaw_radius * yaw_radius * psi / lever,
            per_mug,
            b_top: u_f * per_mug,
            to_rho: c::<L>(0.001 / INCH) / psi,
        }
    }
}

/// One round of 1.6 and 1.9 at coefficients α, in lanes: the state
/// (T, U_s, |ψ̇_s|), the mask of the lanes where 1.6c has its root
/// (elsewhere the state is not a solution), and g = ρ* of 1.9 at that T.
///
/// Formulas, as [`spin_time`] (1.6c), 1.6a, 1.6b and [`rho_star`] (1.9),
/// with one division for the three of α1, α2, α4 (d = 1/(α1 α2 α4), which
/// the polynomials keep ≥ 0.4³ on [0, 0.3]) and one for T:
/// B = U_f/(μg) · α1α2 d, C = α1 (k²ψ/λ · α1 (α4 − α3 θ) + α5 s_s α2) d/(μg),
/// T = √(C + B²) − B, U_s = α5 s_s/T − U_f, ψ̇_s = α1 ψ_s/T,
/// g = 0.001 (α5 s_s − T U_f) α2α4 d / (ψ_s · 1 in).
/// The rounds are a chain of dependent operations, so divisions on it are
/// what a round costs; the plain forms, each a division of its own, are
/// checked against these in the tests.
#[inline(always)]
fn evaluate_lanes<L: Lane>(al: Alphas<L>, r: &Spin<L>) -> (State<L>, L::Mask, L) {
    let a12 = al.a1 * al.a2;
    let d = c::<L>(1.0) / (a12 * al.a4);
    let a5s = al.a5 * r.spin_distance;
    let b = r.b_top * a12 * d;
    let top = al.a1 * (r.turn * al.a1 * (al.a4 - al.a3 * r.braking) + a5s * al.a2) * r.per_mug;
    let disc = top * d + b * b;
    let no_disc = L::or(disc.is_nan(), disc.lt(c(0.0)));
    let time = disc.sqrt() - b;
    let root = L::and(L::not(no_disc), c::<L>(0.0).lt(time));
    let per_time = c::<L>(1.0) / time;
    let u_s = a5s * per_time - r.u_f; // 1.6a
    let yaw = al.a1 * r.psi * per_time; // 1.6b
    let g = (a5s - time * r.u_f) * (al.a2 * al.a4 * r.to_rho * d); // 1.9
    ((time, u_s, yaw), root, g)
}

/// The slope dg/dρ* of the closed loop's map g (1.9 after 1.6c at α(ρ*))
/// at ρ*, from the round's T and g: Newton's step on the residual.
///
/// Formula, with α′ the polynomials' derivatives (α1′ = −7.5 + 30ρ*,
/// α2′ = −4 + 16ρ*, α3′ = 5 − 20ρ*, α4′ = 1.6 − 10ρ* + 18ρ*²,
/// α5′ = 17 − 198ρ* + 543ρ*²), w = α4 − α3 θ, X = k²ψ/λ · α1 w/(α2 α4),
/// Y = α5 s_s/α4 (so C = (X + Y)/(μg), B = U_f/(α4 μg)):
/// B′ = −B α4′/α4, X′ = k²ψ/λ · [α1′ w + α1 w′ − α1 w (α2′/α2 + α4′/α4)]/(α2 α4),
/// Y′ = s_s (α5′ − α5 α4′/α4)/α4, C′ = (X′ + Y′)/(μg),
/// T′ = (C′ − 2 B′ T)/(2 (T + B)) (from T² + 2BT − C = 0),
/// g′ = 0.001 (α5′ s_s − T′ U_f)/(α1 ψ · 1 in) − g α1′/α1.
/// Units: ρ* in kilo-inches; returns kin/kin. Only the step uses it: a
/// wrong slope would slow the rounds, never move the root they stop at
/// (checked against central differences in the tests).
#[inline(always)]
fn slope_lanes<L: Lane>(rho: L, al: Alphas<L>, r: &Spin<L>, time: L, g: L) -> L {
    let [d1, d2, d3] = [
        c::<L>(-7.5) + c::<L>(30.0) * rho,
        c::<L>(-4.0) + c::<L>(16.0) * rho,
        c::<L>(5.0) - c::<L>(20.0) * rho,
    ];
    let d4 = c::<L>(1.6) - c::<L>(10.0) * rho + c::<L>(18.0) * rho * rho;
    let d5 = c::<L>(17.0) - c::<L>(198.0) * rho + c::<L>(543.0) * rho * rho;
    let d = c::<L>(1.0) / (al.a1 * al.a2 * al.a4);
    let (per1, per2, per4) = (al.a2 * al.a4 * d, al.a1 * al.a4 * d, al.a1 * al.a2 * d);
    let b = r.b_top * per4;
    let db = -b * d4 * per4;
    let w = al.a4 - al.a3 * r.braking;
    let dw = d4 - d3 * r.braking;
    let dx = r.turn * per2 * per4 * (d1 * w + al.a1 * dw - al.a1 * w * (d2 * per2 + d4 * per4));
    let dy = r.spin_distance * (d5 - al.a5 * d4 * per4) * per4;
    let dc = (dx + dy) * r.per_mug;
    let dt = (dc - c::<L>(2.0) * db * time) / (c::<L>(2.0) * (time + b));
    r.to_rho * (d5 * r.spin_distance - dt * r.u_f) * per1 - g * d1 * per1
}

/// Speed and time of the final translation, from rest back to the end of
/// rotation.
///
/// Formula: U_f = √(2 D_f g s_f), time U_f / (D_f g), with the drag factor
/// D_f = θμ (the paper) or the trajectory's `final_drag` when given (several
/// surfaces, a grade, rolling wheels: U_f² = Σ 2 D_k g s_k summed exactly by
/// `crate::surface`; the time is then that of the uniform deceleration with
/// the same U_f and s_f).
/// Units: s_f in m; returns (m/s, s); `NoFinalDeceleration` when s_f > 0 and
/// D_f ≤ 0.
/// Reference: Fonda, CRASH Revisited, eq. 1.1 and its sum form over several
/// surfaces (EQUATIONS.md 1.1, 1.6).
pub fn post_spin(t: &Trajectory) -> Result<(f64, f64), RunoutError> {
    let Some(drag) = t.final_drag else {
        if t.final_distance > 0.0 && t.braking <= 0.0 {
            return Err(RunoutError::NoFinalDeceleration);
        }
        return Ok(final_translation_lanes(t.braking, t.friction, t.final_distance));
    };
    if t.final_distance > 0.0 && (drag.is_nan() || drag <= 0.0) {
        return Err(RunoutError::NoFinalDeceleration);
    }
    let u_f = slide_speed(0.0, 1.0, drag, t.final_distance);
    let time = if u_f > 0.0 { u_f / (drag * G) } else { 0.0 };
    Ok((u_f, time))
}

/// [`post_spin`] at the paper's drag θμ (no `final_drag`), where s_f = 0 or
/// θ > 0 (else there is no deceleration), in lanes: (U_f, its time).
#[inline(always)]
fn final_translation_lanes<L: Lane>(braking: L, friction: L, final_distance: L) -> (L, L) {
    let zero = c::<L>(0.0);
    let u_f = slide_speed_lanes(zero, braking, friction, final_distance);
    let time = L::select(zero.lt(u_f), u_f / (braking * friction * c(G)), zero);
    (u_f, time)
}

/// t1 from 1.4, m k² ψ̇_s = α2 λ μ m g t1: the endwise time (s), from k and
/// λ (m), μ, α2 and |ψ̇_s| (rad/s); in lanes.
#[inline(always)]
fn endwise_time_lanes<L: Lane>(k: L, lever: L, friction: L, a2: L, yaw: L) -> L {
    k * k * yaw / (a2 * lever * friction * c(G))
}

fn pure_slide(t: &Trajectory, u_f: f64, u_f_time: f64) -> Runout {
    let u_s = slide_speed(u_f, t.braking, t.friction, t.spin_distance);
    let time = if u_s > u_f {
        (u_s - u_f) / (t.braking * t.friction * G)
    } else {
        0.0
    };
    Runout {
        method: RunoutMethod::Slide,
        separation_speed: u_s,
        yaw_rate: 0.0,
        spin_time: time,
        post_spin_speed: u_f,
        post_spin_time: u_f_time,
        rho_star: f64::INFINITY,
        endwise_time: time,
        iterations: 0,
        converged: true,
    }
}

#[allow(clippy::too_many_arguments)]
fn finish(
    method: RunoutMethod,
    t: &Trajectory,
    endwise_time: f64,
    rho: f64,
    (time, u_s, yaw): State,
    (u_f, u_f_time): (f64, f64),
    iterations: u32,
    converged: bool,
) -> Runout {
    Runout {
        method,
        separation_speed: u_s,
        yaw_rate: yaw.copysign(t.spin_angle),
        spin_time: time,
        post_spin_speed: u_f,
        post_spin_time: u_f_time,
        rho_star: rho,
        endwise_time,
        iterations,
        converged,
    }
}

/// The paper's closed-loop spin solution.
///
/// Formula: start α1 = α5 = T = 2.0; repeat ρ* = clamp(1.9, 0, cap),
/// α(ρ*), T from 1.6c, until ρ* converges; U_s = α5 s_s/T − U_f (1.6a),
/// ψ̇_s = α1 ψ_s / T (1.6b). Solved as the root of the residual
/// clamp(g(ρ*)) − ρ* in the bracket [0, cap] (Newton, plain step or
/// bisection, whichever stays inside), accepted on the residual; a round
/// limit reached is reported as `converged = false`.
/// Units: trajectory in SI, k and the axle distances in m; speeds in m/s;
/// `rho_cap` in (0, [`PAPER_RHO_CAP`]] (above it the loop can have several
/// fixed points, and which one is found is not the plain iteration's).
/// Reference: Fonda, CRASH Revisited, eqs. 1.6a–c and 1.9; cap 0.30 per the text.
///
/// # Examples
///
/// A slow spin over a long run-out (ψ_s = 40°, s_s = 120 ft, s_f = 0,
/// μ = 0.7, θ = 1), CRASH's anomaly: with the polynomials held at ρ* = 0.25
/// the solution gives only 0.94 of the slide speed √(2 μ g s_s); with the
/// paper's cap at 0.30 the loop settles on the cap and U_s reaches
/// 0.987–0.990 of it (EQUATIONS.md 1.9).
///
/// ```
/// use crash_core::case::Trajectory;
/// use crash_core::spin::{slide_speed, solve_revised, PAPER_RHO_CAP};
/// use crash_core::units::{DEGREE, FOOT};
///
/// let run_out = Trajectory {
///     spin_angle: 40.0 * DEGREE,
///     spin_distance: 120.0 * FOOT,
///     final_distance: 0.0,
///     friction: 0.7,
///     braking: 1.0,
///     final_drag: None,
/// };
/// let (yaw_radius, lever) = (1.2, 1.3); // k and λ, m
/// let r = solve_revised(&run_out, yaw_radius, lever, PAPER_RHO_CAP).unwrap();
/// assert!(r.converged);
/// assert!((r.rho_star - 0.30).abs() < 1e-12);
/// let slide = slide_speed(0.0, 1.0, run_out.friction, run_out.spin_distance);
/// let ratio = r.separation_speed / slide;
/// assert!((0.985..0.992).contains(&ratio), "{ratio}");
///
/// // Held at 0.25, the anomaly comes back: √(α4 α5 / 2) = 0.943.
/// let held = solve_revised(&run_out, yaw_radius, lever, 0.25).unwrap();
/// assert!((held.separation_speed / slide - 0.943).abs() < 0.003);
/// ```
pub fn solve_revised(t: &Trajectory, yaw_radius: f64, lever: f64, rho_cap: f64) -> Result<Runout, RunoutError> {
    positive(solve_revised_unchecked(t, yaw_radius, lever, rho_cap)?)
}

/// A solution with U_s < 0 is no solution.
fn positive(r: Runout) -> Result<Runout, RunoutError> {
    if r.separation_speed < 0.0 {
        Err(RunoutError::NegativeSpeed)
    } else {
        Ok(r)
    }
}

fn solve_revised_unchecked(t: &Trajectory, yaw_radius: f64, lever: f64, rho_cap: f64) -> Result<Runout, RunoutError> {
    let (u_f, u_f_time) = post_spin(t)?;
    if t.spin_angle == 0.0 {
        return Ok(pure_slide(t, u_f, u_f_time));
    }
    check_cap(rho_cap);
    let run = Spin::new(
        t.spin_angle.abs(),
        t.spin_distance,
        t.friction,
        t.braking,
        yaw_radius,
        lever,
        u_f,
        rho_cap,
    );
    let rounds = revised_rounds(&run, true);
    let endwise = endwise_time_lanes(yaw_radius, lever, t.friction, rounds.al.a2, rounds.state.2);
    rounds.runout(t, (u_f, u_f_time), endwise)
}

/// The cap must bound [0, cap] (as `f64::clamp(0, cap)` asserts, which the
/// scalar iteration called before it was written for lanes).
fn check_cap(rho_cap: f64) {
    assert!(
        0.0 <= rho_cap,
        "min > max, or either was NaN. min = 0.0, max = {rho_cap:?}"
    );
}

/// Where the revised iteration stopped, in each lane: the last round's
/// coefficients, ρ*, state and residual H, the rounds taken, and whether
/// 1.6c had no root at some round (then no solution).
#[derive(Clone, Copy)]
struct Rounds<L: Lane> {
    al: Alphas<L>,
    rho: L,
    state: State<L>,
    /// H = clamp(g(ρ*)) − ρ* at the last round: converged where
    /// |H| ≤ [`RHO_TOLERANCE`].
    h: L,
    /// Rounds taken (a whole number).
    rounds: L,
    no_root: L::Mask,
}

/// The revised solution's rounds on the lanes of `active` (the others are
/// not solved: their values are not read).
///
/// The fixed point ρ* = clamp(g(ρ*), 0, cap) is the root of the residual
/// H(ρ) = clamp(g(ρ)) − ρ. H(0) ≥ 0 and H(cap) ≤ 0 by construction, so
/// [0, cap] brackets it; each round narrows the bracket by the sign of H.
/// The step is Newton's, ρ − H/H′ with H′ = g′ − 1 ([`slope_lanes`];
/// −1 where clamp(g) is at a bound, which makes it the plain step), when
/// it falls strictly inside the bracket, else the paper's plain step
/// clamp(g(ρ)), else bisection (docs/decisions.md: Newton replaced the
/// secant through the last two rounds in the eleventh session). It stops on
/// the residual |H| ≤ tolerance, never on a small step: a step clamped to
/// a bound is small without being a solution (the defect of issue 9).
/// The bounds 0 and cap themselves are candidates until evaluated (the
/// fixed point is often the cap itself).
///
/// In lanes, every lane keeps its own bracket and step;
/// the rounds go on while any lane is unfinished, and a lane that has
/// finished (or met no root) keeps what it had then, so that each lane's
/// result is the scalar's (`f64`: one lane, the loop ends with it).
#[inline(always)]
fn revised_rounds<L: Lane>(r: &Spin<L>, active: L::Mask) -> Rounds<L> {
    let zero = c::<L>(0.0);
    let none = L::mask(false);
    let cap = r.rho_cap;
    // f64::clamp(x, 0, cap), as selects.
    let clamp = |x: L| {
        let x = L::select(x.lt(zero), zero, x);
        L::select(cap.lt(x), cap, x)
    };
    let (mut lo, mut hi) = (zero, cap);
    // Each bound a candidate itself until it has been evaluated.
    let (mut lo_open, mut hi_open) = (L::mask(true), L::mask(true));
    let mut rho = clamp(start_rho_lanes(r.spin_distance, r.u_f, r.psi));
    let mut active = active;
    let mut out = Rounds {
        al: alphas_lanes(zero),
        rho: zero,
        state: (zero, zero, zero),
        h: zero,
        rounds: zero,
        no_root: none,
    };
    let mut round: u32 = 0;
    loop {
        // g(ρ*): the radius that the solution at coefficients α(ρ*) implies (1.9).
        let al = alphas_lanes(rho);
        let (state, root, g) = evaluate_lanes(al, r);
        // Where clamp(g) is at a bound, H′ = −1 and Newton's step is the plain one.
        let free = L::and(zero.lt(g), g.lt(cap));
        let slope = L::select(free, slope_lanes(rho, al, r, state.0, g), zero) - c(1.0);
        round += 1;
        let plain = clamp(g);
        let h = plain - rho;
        let converged = h.abs().le(c(RHO_TOLERANCE));
        let limit = L::mask(round >= MAX_ROUNDS);
        let last = L::or_else(converged, || L::or(limit, (hi - lo).le(c(BRACKET_FLOOR))));
        let failed = L::and(active, L::not(root));
        let solved = L::and(active, root);
        let done = L::and(solved, last);
        let now = || Rounds {
            al,
            rho,
            state,
            h,
            rounds: c(f64::from(round)),
            no_root: failed,
        };
        if L::LANES == 1 {
            // One lane: it stops here or goes on; nothing to keep.
            if !L::any(solved) || L::any(done) {
                return now();
            }
        } else {
            // A lane that finishes keeps this round's values.
            out.no_root = L::or(out.no_root, failed);
            if L::any(done) {
                let new = now();
                let kept = [
                    out.al.a1,
                    out.al.a2,
                    out.al.a3,
                    out.al.a4,
                    out.al.a5,
                    out.rho,
                    out.state.0,
                    out.state.1,
                    out.state.2,
                    out.h,
                    out.rounds,
                ];
                let [a1, a2, a3, a4, a5, rho_k, time, u_s, yaw, h_k, rounds] = L::when(done, kept, || {
                    [
                        new.al.a1,
                        new.al.a2,
                        new.al.a3,
                        new.al.a4,
                        new.al.a5,
                        new.rho,
                        new.state.0,
                        new.state.1,
                        new.state.2,
                        new.h,
                        new.rounds,
                    ]
                });
                out = Rounds {
                    al: Alphas { a1, a2, a3, a4, a5 },
                    rho: rho_k,
                    state: (time, u_s, yaw),
                    h: h_k,
                    rounds,
                    no_root: out.no_root,
                };
            }
            active = L::and(solved, L::not(last));
            if !L::any(active) {
                return out;
            }
        }
        let up = zero.lt(h);
        lo = L::select(up, rho, lo);
        hi = L::select(up, hi, rho);
        lo_open = L::and(lo_open, L::not(up));
        hi_open = L::and(hi_open, up);
        let inside = |x: L| {
            L::and_then(L::or_else(lo.lt(x), || L::and(lo_open, lo.le(x))), || {
                L::or_else(x.lt(hi), || L::and(hi_open, x.le(hi)))
            })
        };
        let newton = rho - h / slope;
        let next = L::pick(
            inside(newton),
            || newton,
            || L::pick(inside(plain), || plain, || c::<L>(0.5) * (lo + hi)),
        );
        // A finished lane stays where it finished.
        rho = L::select(active, next, rho);
    }
}

impl Rounds<f64> {
    /// The run-out of one lane's rounds (before the check U_s ≥ 0).
    /// `endwise`: t1 ([`endwise_time_lanes`]) at this lane's α2 and ψ̇_s.
    fn runout(&self, t: &Trajectory, post: (f64, f64), endwise: f64) -> Result<Runout, RunoutError> {
        if self.no_root {
            return Err(RunoutError::NoRealRoot);
        }
        Ok(finish(
            RunoutMethod::Spin,
            t,
            endwise,
            self.rho,
            self.state,
            post,
            self.rounds as u32,
            self.h.abs() <= RHO_TOLERANCE,
        ))
    }
}

/// A SIMD type of `N` lanes: to and from arrays.
trait Lanes<const N: usize>: Lane {
    fn from_array(a: [f64; N]) -> Self;
    fn to_array(self) -> [f64; N];
    fn mask_from(a: [bool; N]) -> Self::Mask;
    fn mask_to(m: Self::Mask) -> [bool; N];
}

macro_rules! lanes {
    ($f:ty, $n:expr) => {
        impl Lanes<$n> for $f {
            #[inline(always)]
            fn from_array(a: [f64; $n]) -> Self {
                <$f>::from_array(a)
            }
            #[inline(always)]
            fn to_array(self) -> [f64; $n] {
                <$f>::to_array(self)
            }
            #[inline(always)]
            fn mask_from(a: [bool; $n]) -> Self {
                <$f>::from_array(a.map(|b| f64::from_bits(if b { u64::MAX } else { 0 })))
            }
            #[inline(always)]
            fn mask_to(m: Self) -> [bool; $n] {
                m.to_bits().to_array().map(|b| b != 0)
            }
        }
    };
}

lanes!(wide::f64x4, 4);
lanes!(wide::f64x2, 2);

impl<L: Lane> Rounds<L> {
    /// The lanes apart.
    #[inline(always)]
    fn split<const N: usize>(&self) -> [Rounds<f64>; N]
    where
        L: Lanes<N>,
    {
        let a = |x: L| x.to_array();
        let (a1, a2, a3, a4, a5) = (
            a(self.al.a1),
            a(self.al.a2),
            a(self.al.a3),
            a(self.al.a4),
            a(self.al.a5),
        );
        let (rho, time, u_s, yaw) = (a(self.rho), a(self.state.0), a(self.state.1), a(self.state.2));
        let (h, rounds, no_root) = (a(self.h), a(self.rounds), L::mask_to(self.no_root));
        std::array::from_fn(|l| Rounds {
            al: Alphas {
                a1: a1[l],
                a2: a2[l],
                a3: a3[l],
                a4: a4[l],
                a5: a5[l],
            },
            rho: rho[l],
            state: (time[l], u_s[l], yaw[l]),
            h: h[l],
            rounds: rounds[l],
            no_root: no_root[l],
        })
    }
}

/// One run-out of [`solve_revised_x4`]: the arguments of [`solve_revised`].
#[derive(Clone, Copy, Debug)]
pub struct RevisedRunout<'a> {
    /// The run-out.
    pub trajectory: &'a Trajectory,
    /// k, m.
    pub yaw_radius: f64,
    /// λ, m ([`lever_arm`]).
    pub lever: f64,
    /// The cap on ρ* (kilo-inches).
    pub rho_cap: f64,
}

/// Four revised spin solutions at once, in `wide::f64x4` lanes: each
/// result is [`solve_revised`]'s for that run-out, bit for bit (the same
/// value, rounds, convergence and error).
///
/// The final translation (1.1) is computed in lanes where every run-out
/// spins with the paper's drag θμ (else it and a pure slide, ψ_s = 0, per
/// run-out); the rounds of 1.6–1.9 of the spinning ones run together, each
/// lane with its own bracket and step, until the last has finished (the
/// one piece of code of [`solve_revised`], generic over [`Lane`]).
/// Units and reference: as [`solve_revised`].
///
/// # Examples
///
/// ```
/// use crash_core::case::Trajectory;
/// use crash_core::spin::{solve_revised, solve_revised_x4, RevisedRunout, PAPER_RHO_CAP};
/// use crash_core::units::DEGREE;
///
/// let run_out = |degrees: f64, s_s: f64| Trajectory {
///     spin_angle: degrees * DEGREE,
///     spin_distance: s_s,
///     final_distance: 2.0,
///     friction: 0.7,
///     braking: 0.3,
///     final_drag: None,
/// };
/// let t = [run_out(40.0, 30.0), run_out(0.0, 10.0), run_out(720.0, 0.1), run_out(200.0, 12.0)];
/// let lane = |t| RevisedRunout { trajectory: t, yaw_radius: 1.2, lever: 1.3, rho_cap: PAPER_RHO_CAP };
/// let four = solve_revised_x4([lane(&t[0]), lane(&t[1]), lane(&t[2]), lane(&t[3])]);
/// for (r, t) in four.iter().zip(&t) {
///     assert_eq!(*r, solve_revised(t, 1.2, 1.3, PAPER_RHO_CAP));
/// }
/// assert!(four[2].is_err()); // 720° in 0.1 m: a negative speed
/// ```
pub fn solve_revised_x4(runs: [RevisedRunout<'_>; 4]) -> [Result<Runout, RunoutError>; 4] {
    solve_revised_lanes::<wide::f64x4, 4>(runs)
}

/// [`solve_revised_x4`] for two run-outs, in `wide::f64x2` lanes (one SSE2
/// register): the same code, bit for bit [`solve_revised`]'s.
///
/// On the baseline x86-64 target an `f64x4` is two SSE2 registers, so
/// four lanes cost as many instructions as two pairs, and every lane of a
/// call runs as many rounds as the slowest: two lanes whose run-outs
/// take alike numbers of rounds (the same vehicle in two samples) waste
/// fewer.
pub fn solve_revised_x2(runs: [RevisedRunout<'_>; 2]) -> [Result<Runout, RunoutError>; 2] {
    solve_revised_lanes::<wide::f64x2, 2>(runs)
}

#[inline(always)]
fn solve_revised_lanes<L: Lanes<N>, const N: usize>(runs: [RevisedRunout<'_>; N]) -> [Result<Runout, RunoutError>; N] {
    // Filled lane by lane (a lane not spinning has its answer here; a
    // spinning one after the rounds); no `Option` to unwrap and copy after.
    let mut results = [Err(RunoutError::NoRealRoot); N];
    let mut post = [(0.0, 0.0); N];
    let mut spinning = [false; N];
    // The common case: every run-out spinning, with its final translation
    // at θμ and decelerating, 1.1 for all in lanes.
    let common = runs.iter().all(|r| {
        let t = r.trajectory;
        t.final_drag.is_none() && t.spin_angle != 0.0 && !(t.final_distance > 0.0 && t.braking <= 0.0)
    });
    if common {
        let field = |f: fn(&Trajectory) -> f64| L::from_array(std::array::from_fn(|l| f(runs[l].trajectory)));
        let (u_f, time) =
            final_translation_lanes(field(|t| t.braking), field(|t| t.friction), field(|t| t.final_distance));
        let (u_f, time) = (u_f.to_array(), time.to_array());
        for l in 0..N {
            check_cap(runs[l].rho_cap);
            post[l] = (u_f[l], time[l]);
            spinning[l] = true;
        }
    } else {
        for l in 0..N {
            let t = runs[l].trajectory;
            match post_spin(t) {
                Err(e) => results[l] = Err(e),
                Ok((u_f, u_f_time)) if t.spin_angle == 0.0 => results[l] = positive(pure_slide(t, u_f, u_f_time)),
                Ok(p) => {
                    check_cap(runs[l].rho_cap);
                    post[l] = p;
                    spinning[l] = true;
                }
            }
        }
    }
    if let Some(first) = spinning.iter().position(|&s| s) {
        // The lanes not solved take the first solved lane's run-out (their
        // values are not read).
        let mut fields = [[0.0; N]; 8];
        for l in 0..N {
            let s = if spinning[l] { l } else { first };
            let (run, t) = (&runs[s], runs[s].trajectory);
            let lane = [
                t.spin_angle.abs(),
                t.spin_distance,
                t.friction,
                t.braking,
                run.yaw_radius,
                run.lever,
                post[s].0,
                run.rho_cap,
            ];
            for (field, x) in fields.iter_mut().zip(lane) {
                field[l] = x;
            }
        }
        let [psi, spin_distance, friction, braking, yaw_radius, lever, u_f, rho_cap] = fields.map(L::from_array);
        let run = Spin::new(psi, spin_distance, friction, braking, yaw_radius, lever, u_f, rho_cap);
        let active = L::mask_from(spinning);
        let rounds = revised_rounds(&run, active);
        let endwise = endwise_time_lanes(yaw_radius, lever, friction, rounds.al.a2, rounds.state.2).to_array();
        let lanes = rounds.split();
        for l in 0..N {
            if spinning[l] {
                let run = &runs[l];
                results[l] = lanes[l].runout(run.trajectory, post[l], endwise[l]).and_then(positive);
            }
        }
    }
    results
}

/// The paper's cap on ρ* in the revised solution, and the largest accepted:
/// up to it the closed loop ρ* = clamp(g(ρ*)) has one fixed point (checked
/// by the differential tests on 4 M random run-outs); above it the α5 cubic
/// grows fast and there can be several.
pub const PAPER_RHO_CAP: f64 = 0.30;

/// The smallest spin angle inside the range of CRASH's spin fit: CRASH3
/// switches to the skid solution at and below it, and the revised solution
/// warns below it when θ < 1 (the polynomials then ignore θ).
pub const SPIN_FIT_MIN_ANGLE: f64 = 20.0 * DEGREE;

/// CRASH3's limit on ρ*: the polynomials are locked at their ρ = 250 in values.
pub const CRASH3_RHO_LOCK: f64 = 0.25;
/// CRASH3 switches to the skid solution at ρ ≥ 500 in …
pub const CRASH3_SKID_RHO: f64 = 500.0 * INCH;
/// … or ψ_s ≤ 20°.
pub const CRASH3_SKID_ANGLE: f64 = SPIN_FIT_MIN_ANGLE;

/// CRASH3's spin solution.
///
/// Formula: polynomials evaluated at min(ρ*, 0.25); from a trial ρ the
/// five trials ρ × (0.70, 0.85, 1, 1.15, 1.30) are solved and the one with
/// the least radius error |ρ ψ̇_s / U_s − 1| kept, re-centring until the
/// centre trial is best; then the skid solution U_s = √(2 μ g s_s + U_f²)
/// replaces it when ρ = U_s/|ψ̇_s| of the kept trial's solution is ≥ 500 in,
/// or |ψ_s| ≤ 20°: U_s = √(2 θ μ g s_s + U_f²),
/// the slide over s_s at the deceleration θμg of 1.1 (EQUATIONS.md 1.9: a
/// rolling vehicle does not slow at μg).
/// Units: as [`solve_revised`].
/// Reference: Fonda, CRASH Revisited, text after the polynomials (CRASH3
/// User's Manual §9.2 as the paper describes it). \[CHOICE\] the re-centring
/// walk is how this program reads "a trial value flanked by variations";
/// it leaves CRASH3's residual radius error of up to ~7.5 %.
///
/// # Examples
///
/// At a spin angle of 15° (≤ 20°) CRASH3 switches to the skid solution. By
/// hand, over 60 ft with θ = 0.2 and μ = 0.7:
/// U_s = √(2 × 0.2 × 0.7 × 9.80665 × 18.288) = √50.2166 = 7.08637 m/s.
///
/// ```
/// use crash_core::case::Trajectory;
/// use crash_core::spin::{solve_crash3, RunoutMethod};
/// use crash_core::units::{DEGREE, FOOT};
///
/// let run_out = Trajectory {
///     spin_angle: 15.0 * DEGREE,
///     spin_distance: 60.0 * FOOT,
///     final_distance: 0.0,
///     friction: 0.7,
///     braking: 0.2,
///     final_drag: None,
/// };
/// let r = solve_crash3(&run_out, 1.2, 1.3).unwrap();
/// assert_eq!(r.method, RunoutMethod::Skid);
/// assert!((r.separation_speed - 7.086_37).abs() < 1e-4);
/// ```
pub fn solve_crash3(t: &Trajectory, yaw_radius: f64, lever: f64) -> Result<Runout, RunoutError> {
    positive(solve_crash3_unchecked(t, yaw_radius, lever)?)
}

fn solve_crash3_unchecked(t: &Trajectory, yaw_radius: f64, lever: f64) -> Result<Runout, RunoutError> {
    let (u_f, u_f_time) = post_spin(t)?;
    let psi = t.spin_angle.abs();
    let skid = |runout: Runout| Runout {
        method: RunoutMethod::Skid,
        separation_speed: slide_speed(u_f, t.braking, t.friction, t.spin_distance),
        ..runout
    };
    if psi == 0.0 {
        return Ok(skid(pure_slide(t, u_f, u_f_time)));
    }
    let mut trial = start_rho(t, u_f, psi).max(1e-6);
    let mut rounds = 0;
    let (al, state, converged) = loop {
        rounds += 1;
        let mut best: Option<(f64, f64, Alphas, State)> = None;
        for factor in [1.0, 0.85, 1.15, 0.70, 1.30] {
            let candidate = trial * factor;
            let al = alphas(candidate.min(CRASH3_RHO_LOCK));
            let Some(state) = evaluate(al, t, yaw_radius, lever, u_f) else {
                continue;
            };
            // Radius error |ρ ψ̇_s / U_s − 1|, ρ in m.
            let error = (candidate * 1000.0 * INCH * state.2 / state.1 - 1.0).abs();
            if best.as_ref().is_none_or(|b| error < b.1) {
                best = Some((candidate, error, al, state));
            }
        }
        let (candidate, _, al, state) = best.ok_or(RunoutError::NoRealRoot)?;
        // The centre trial (factor 1) is tried first, so ties keep it.
        #[allow(clippy::float_cmp)]
        let centred = candidate == trial;
        if centred || rounds >= MAX_ROUNDS {
            break (al, state, centred);
        }
        trial = candidate;
    };
    let runout = finish(
        RunoutMethod::Spin,
        t,
        endwise_time_lanes(yaw_radius, lever, t.friction, al.a2, state.2),
        trial.min(CRASH3_RHO_LOCK),
        state,
        (u_f, u_f_time),
        rounds,
        converged,
    );
    let radius = runout.separation_speed / runout.yaw_rate.abs();
    if radius >= CRASH3_SKID_RHO || psi <= CRASH3_SKID_ANGLE {
        Ok(skid(runout))
    } else {
        Ok(runout)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::LeverArm;
    use crate::units::{FOOT, MPH};
    use approx::assert_relative_eq;

    fn traj(psi_deg: f64, s_s_ft: f64, s_f_ft: f64, mu: f64, theta: f64) -> Trajectory {
        Trajectory {
            spin_angle: psi_deg * DEGREE,
            spin_distance: s_s_ft * FOOT,
            final_distance: s_f_ft * FOOT,
            friction: mu,
            braking: theta,
            final_drag: None,
        }
    }

    #[test]
    fn polynomials_at_rho_250_in() {
        // EQUATIONS.md 1.9: the values at ρ* = 0.25 are 1.6625, 0.4000,
        // 0.8550, 0.85125, 2.0906 (the paper prints 1.66, 0.40, 0.85, 0.85, 2.08).
        // Hand: α5 = 1.2 + 4.25 − 6.1875 + 2.828125 = 2.090625.
        let a = alphas(0.25);
        assert_relative_eq!(a.a1, 1.6625, epsilon = 1e-12);
        assert_relative_eq!(a.a2, 0.4000, epsilon = 1e-12);
        assert_relative_eq!(a.a3, 0.8550, epsilon = 1e-12);
        assert_relative_eq!(a.a4, 0.85125, epsilon = 1e-12);
        assert_relative_eq!(a.a5, 2.090625, epsilon = 1e-12);
        // The paper's roundings to two places (its 2.08 is a misprint for 2.09).
        for (v, p) in [(a.a1, 1.66), (a.a2, 0.40), (a.a3, 0.85), (a.a4, 0.85), (a.a5, 2.09)] {
            assert!((v - p).abs() < 0.006, "{v} vs {p}");
        }
    }

    #[test]
    fn slide_speed_hand_calculation() {
        // 1.1: μ = 0.7, θ = 1, s = 50 ft = 15.24 m:
        // U = √(2 × 0.7 × 9.80665 × 15.24) = √209.235 = 14.46495 m/s = 32.357 mph.
        let u = slide_speed(0.0, 1.0, 0.7, 50.0 * FOOT);
        assert_relative_eq!(u, 14.464_95, max_relative = 1e-6);
        assert_relative_eq!(u / MPH, 32.357, max_relative = 1e-4);
    }

    /// Anomaly case of the paper: large ρ, s_f = 0, θ = 1 (α3 ≈ α4):
    /// a slow spin over a long distance.
    fn anomaly() -> Trajectory {
        traj(40.0, 120.0, 0.0, 0.7, 1.0)
    }

    #[test]
    fn crash3_anomaly_is_0_94_of_the_skid_speed() {
        // EQUATIONS.md 1.9: at ρ* ≥ 0.25 with s_f = 0, θ = 1, U_s →
        // √(α4 α5 μ g s_s) = 0.940 √(2 μ g s_s) (without the skid switch).
        // √(0.85125 × 2.090625 / 2) = 0.94330.
        let t = anomaly();
        let al = alphas(0.25);
        let (time, u_s, _) = evaluate(al, &t, 1.2, 1.3, 0.0).unwrap();
        let skid = slide_speed(0.0, 1.0, t.friction, t.spin_distance);
        let ratio = u_s / skid;
        // The (1 − α3/α4) term is tiny (α3 = 0.855 ≈ α4): ratio ≈ 0.943.
        assert!((ratio - 0.9433).abs() < 0.003, "ratio {ratio}");
        assert!(time > 0.0);
    }

    #[test]
    fn revised_cap_removes_the_anomaly() {
        // EQUATIONS.md 1.9: with ρ* ≤ 0.30, U_s reaches 0.987–0.990 √(2μgs) at θ = 1.
        let t = anomaly();
        let r = solve_revised(&t, 1.2, 1.3, 0.30).unwrap();
        assert!(r.converged);
        assert_relative_eq!(r.rho_star, 0.30, epsilon = 1e-12);
        let ratio = r.separation_speed / slide_speed(0.0, 1.0, t.friction, t.spin_distance);
        assert!((0.985..0.992).contains(&ratio), "ratio {ratio}");
        // Without the cap raised (held at 0.25) the anomaly comes back.
        let r25 = solve_revised(&t, 1.2, 1.3, 0.25).unwrap();
        let ratio25 = r25.separation_speed / slide_speed(0.0, 1.0, t.friction, t.spin_distance);
        assert!((ratio25 - 0.9433).abs() < 0.003, "ratio {ratio25}");
    }

    #[test]
    fn crash3_switches_to_skid_at_small_angles() {
        let t = traj(15.0, 60.0, 0.0, 0.7, 0.2);
        let r = solve_crash3(&t, 1.2, 1.3).unwrap();
        assert_eq!(r.method, RunoutMethod::Skid);
        // Hand: √(2 × 0.2 × 0.7 × 9.80665 × 18.288) = √50.2166 = 7.08637 m/s.
        assert_relative_eq!(r.separation_speed, 7.086_37, max_relative = 1e-5);
        assert_relative_eq!(
            r.separation_speed,
            slide_speed(0.0, 0.2, 0.7, 60.0 * FOOT),
            max_relative = 1e-12
        );
    }

    #[test]
    fn crash3_skid_decelerates_at_theta_mu() {
        // Issue 9 finding 1: θ = 0.25 over 84 ft gave 42.0 mph (θ = 1 over
        // s_s) against 21.0 mph in revised. Hand: √(2 × 0.25 × 0.7 × 9.80665
        // × 25.6032) = √87.876 = 9.3742 m/s = 20.97 mph.
        let t = traj(10.0, 84.0, 0.0, 0.7, 0.25);
        let r = solve_crash3(&t, 1.2, 1.3).unwrap();
        assert_eq!(r.method, RunoutMethod::Skid);
        assert_relative_eq!(r.separation_speed / MPH, 20.97, max_relative = 1e-3);
        let slide = solve_crash3(&traj(0.0, 84.0, 0.0, 0.7, 0.25), 1.2, 1.3).unwrap();
        assert_relative_eq!(slide.separation_speed, r.separation_speed, max_relative = 1e-12);
    }

    #[test]
    fn iteration_converges_over_the_paper_range() {
        // EQUATIONS.md 1.9: converges in 2–30 rounds over ψ_s = 30°–720°, θ = 0–1.
        for psi in [30.0, 90.0, 180.0, 360.0, 540.0, 720.0] {
            for theta in [0.0, 0.25, 0.5, 1.0] {
                for (s_s, s_f) in [(20.0, 0.0), (40.0, 10.0), (80.0, 0.0)] {
                    let s_f = if theta == 0.0 { 0.0 } else { s_f };
                    let t = traj(psi, s_s, s_f, 0.7, theta);
                    let r = solve_revised(&t, 1.25, 1.35, 0.30).unwrap();
                    assert!(
                        r.converged && r.iterations <= 30,
                        "ψ {psi} θ {theta}: {} rounds",
                        r.iterations
                    );
                    // Closure of the loop: ρ = U_s / ψ̇_s equals ρ* unless capped.
                    let rho = r.separation_speed / r.yaw_rate.abs() / INCH / 1000.0;
                    if r.rho_star < 0.30 && r.rho_star > 0.0 {
                        assert_relative_eq!(rho, r.rho_star, max_relative = 1e-9);
                    }
                    // 1.3 holds: s_s = (U_s + U_f) T / α5.
                    let al = alphas(r.rho_star);
                    assert_relative_eq!(
                        (r.separation_speed + r.post_spin_speed) * r.spin_time / al.a5,
                        t.spin_distance,
                        max_relative = 1e-9
                    );
                }
            }
        }
    }

    #[test]
    fn newtons_rounds_are_few() {
        // Newton's step on the residual (its slope checked against the map's
        // differences below) takes 4–5 rounds for most spinning run-outs
        // where the secant it replaced took 5–7, and 1–2 at the cap: 3.7 on
        // average against the secant's 4.9 over these ranges. Over 20 000
        // random run-outs across the accepted ranges: every solution
        // converged, in at most 15 rounds, 4.5 on average at most.
        use rand_core::{Rng, SeedableRng};
        let mut g = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(5);
        let mut u = |a: f64, b: f64| a + (b - a) * ((g.next_u64() >> 11) as f64 / (1u64 << 53) as f64);
        let (mut rounds, mut solved) = (0u64, 0u64);
        for _ in 0..20_000 {
            let t = Trajectory {
                spin_angle: u(0.2, 12.0),
                spin_distance: u(1.0, 40.0),
                final_distance: u(0.0, 10.0),
                friction: u(0.3, 1.0),
                braking: u(0.1, 1.0),
                final_drag: None,
            };
            if let Ok(r) = solve_revised(&t, u(0.9, 1.6), u(1.0, 1.7), PAPER_RHO_CAP) {
                assert!(r.converged && r.iterations <= 15, "{t:?}: {r:?}");
                rounds += u64::from(r.iterations);
                solved += 1;
            }
        }
        assert!(solved > 15_000);
        let mean = rounds as f64 / solved as f64;
        assert!(mean <= 4.5, "{mean} rounds on average");
    }

    #[test]
    fn spin_hand_calculation_one_round() {
        // Hand calculation of 1.6 at ρ* = 0.1: α1 = 2.6 − 0.75 + 0.15 = 2.0,
        // α2 = 0.9 − 0.4 + 0.08 = 0.58, α3 = 0.23 + 0.5 − 0.1 = 0.63,
        // α4 = 0.67 + 0.16 − 0.05 + 0.006 = 0.786, α5 = 1.2 + 1.7 − 0.99 + 0.181 = 2.091.
        // k = 1.2 m, λ = 1.3 m, ψ = π rad, s_s = 10 m, U_f = 0, μ = 0.8, θ = 0.5; μg = 7.84532.
        // First term: 1.44·2.0·π·(1 − 0.315/0.786)/(0.58·1.3) = 5.42177/0.754 = 7.19067;
        // second: 2.091·10/0.786 = 26.60305; C = 33.79372/7.84532 = 4.30750;
        // T = √C = 2.07545 s; U_s = 20.91/T = 10.07491 m/s; ψ̇ = 2π/T = 3.02738 rad/s.
        let al = alphas(0.1);
        assert_relative_eq!(al.a5, 2.091, epsilon = 1e-12);
        assert_relative_eq!(al.a4, 0.786, epsilon = 1e-12);
        let t = Trajectory {
            spin_angle: std::f64::consts::PI,
            spin_distance: 10.0,
            final_distance: 0.0,
            friction: 0.8,
            braking: 0.5,
            final_drag: None,
        };
        let (time, u_s, yaw) = evaluate(al, &t, 1.2, 1.3, 0.0).unwrap();
        assert_relative_eq!(time, 2.07545, max_relative = 2e-5);
        assert_relative_eq!(u_s, 10.07491, max_relative = 2e-5);
        assert_relative_eq!(yaw, 3.02738, max_relative = 2e-5);
    }

    /// 1.6 and 1.9 as printed, each quotient a division of its own: the
    /// plain form of `evaluate_lanes`' one-division round.
    fn plain_round(
        al: Alphas,
        (k, lever, psi, s, u_f, mu, theta): (f64, f64, f64, f64, f64, f64, f64),
    ) -> (f64, f64, f64, f64, f64) {
        let mug = mu * G;
        let b = u_f / (al.a4 * mug);
        let c = (k * k * al.a1 * psi * (1.0 - al.a3 * theta / al.a4) / (al.a2 * lever) + al.a5 * s / al.a4) / mug;
        let time = (c + b * b).sqrt() - b;
        let u_s = al.a5 * s / time - u_f;
        let yaw = al.a1 * psi / time;
        let g = 0.001 * (al.a5 * s - time * u_f) / (al.a1 * psi) / INCH;
        (time, u_s, yaw, g, (c + b * b).sqrt() + b)
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(20_000))]

        /// The round with one division for α1, α2, α4 is the printed
        /// round to rounding, over the accepted ranges: ρ* in [0, 0.3],
        /// |ψ_s| to 4π, s_s to 100 m, U_f to 30 m/s, μ 0.1–1.2, θ 0–1, k
        /// and λ 0.5–2.5 m. The allowance is 1e-13 of the magnitudes of the
        /// terms that T and g are differences of (√(C+B²) + B, α5 s_s + T U_f).
        #[test]
        fn one_division_round_is_the_printed_round(
            rho in 0.0..=0.3f64, psi in 1e-3..12.6f64, s in 0.01..100.0f64, u_f in 0.0..30.0f64,
            mu in 0.1..1.2f64, theta in 0.0..=1.0f64, k in 0.5..2.5f64, lever in 0.5..2.5f64,
        ) {
            let al = alphas(rho);
            let (time, u_s, yaw, g, time_scale) = plain_round(al, (k, lever, psi, s, u_f, mu, theta));
            let run = Spin::new(psi, s, mu, theta, k, lever, u_f, 0.3);
            let ((t2, u2, y2), root, g2) = evaluate_lanes(al, &run);
            proptest::prop_assert!(root && time > 0.0);
            let close = |a: f64, b: f64, scale: f64| (a - b).abs() <= 1e-13 * scale;
            proptest::prop_assert!(close(t2, time, time_scale), "T {t2} vs {time}");
            let speed_scale = (al.a5 * s / time + u_f) * time_scale / time;
            proptest::prop_assert!(close(u2, u_s, speed_scale), "U_s {u2} vs {u_s}");
            proptest::prop_assert!(close(y2, yaw, yaw * time_scale / time), "yaw {y2} vs {yaw}");
            let g_scale = 0.001 * (al.a5 * s + time * u_f) * time_scale / time / (al.a1 * psi) / INCH;
            proptest::prop_assert!(close(g2, g, g_scale), "g {g2} vs {g}");
            // And the public 1.6c and 1.9 are that round.
            proptest::prop_assert_eq!(spin_time(al, k, lever, psi, s, u_f, mu, theta), Some(t2));
            proptest::prop_assert!(close(rho_star(al, s, t2, u_f, psi), g2, g_scale));
        }

        /// Newton's slope is the map's: g′(ρ*) against the central
        /// difference (g(ρ* + δ) − g(ρ* − δ))/2δ, δ = 1e-6 kin, to 1e-6 of
        /// the map's scale (the difference's own error is ~δ² g‴ and
        /// 1e-16 g/δ), where 1.6c has its root on both sides.
        #[test]
        fn newtons_slope_is_the_maps(
            rho in 1e-5..0.3f64, psi in 0.2..12.6f64, s in 0.5..100.0f64, u_f in 0.0..30.0f64,
            mu in 0.1..1.2f64, theta in 0.0..=1.0f64, k in 0.5..2.5f64, lever in 0.5..2.5f64,
        ) {
            let run = Spin::new(psi, s, mu, theta, k, lever, u_f, 0.3);
            let at = |x: f64| evaluate_lanes(alphas(x), &run);
            let delta = 1e-6;
            let ((time, _, _), root, g) = at(rho);
            let ((_, _, _), root_up, up) = at(rho + delta);
            let ((_, _, _), root_down, down) = at(rho - delta);
            proptest::prop_assume!(root && root_up && root_down);
            let difference = (up - down) / (2.0 * delta);
            let slope = slope_lanes(rho, alphas(rho), &run, time, g);
            let scale = 1.0 + g.abs() + difference.abs();
            proptest::prop_assert!((slope - difference).abs() <= 1e-6 * scale, "g′ {slope} vs difference {difference}");
        }
    }

    /// The paper's plain iteration, the slow oracle of the bracketed Newton solver.
    fn plain_iteration(t: &Trajectory, k: f64, lever: f64, cap: f64) -> (f64, u32) {
        let (u_f, _) = post_spin(t).unwrap();
        let psi = t.spin_angle.abs();
        let mut rho = start_rho(t, u_f, psi).clamp(0.0, cap);
        for round in 1..10_000 {
            let al = alphas(rho);
            let (time, u_s, _) = evaluate(al, t, k, lever, u_f).unwrap();
            let next = rho_star(al, t.spin_distance, time, u_f, psi).clamp(0.0, cap);
            if (next - rho).abs() < 1e-15 {
                return (u_s, round);
            }
            rho = next;
        }
        panic!("plain iteration did not converge");
    }

    #[test]
    fn newton_solver_finds_the_plain_iterations_root() {
        for psi in [25.0, 60.0, 180.0, 400.0, 720.0] {
            for theta in [0.05, 0.5, 1.0] {
                for (s_s, s_f) in [(15.0, 0.0), (45.0, 12.0), (100.0, 0.0)] {
                    let t = traj(psi, s_s, s_f, 0.75, theta);
                    let (oracle, plain_rounds) = plain_iteration(&t, 1.25, 1.35, 0.30);
                    let fast = solve_revised(&t, 1.25, 1.35, 0.30).unwrap();
                    assert_relative_eq!(fast.separation_speed, oracle, max_relative = 1e-10);
                    assert!(
                        fast.iterations <= plain_rounds.max(12),
                        "{} vs {plain_rounds}",
                        fast.iterations
                    );
                }
            }
        }
    }

    #[test]
    fn short_runout_with_final_translation_is_not_stopped_at_zero() {
        // Issue 9: a = 50 in, b = 64 in, k = 56 in, ψ_s = 30°, s_s = 10 ft,
        // s_f = 3 ft, μ = 0.75, θ = 1. The old secant landed below 0 twice,
        // was clamped to 0 and stopped there "converged" with U_s = 9.05 mph;
        // the paper's plain iteration gives 16.07 mph, 87.7 °/s, ρ* = 0.185.
        let t = traj(30.0, 10.0, 3.0, 0.75, 1.0);
        let lever = lever_arm(LeverArm::Mean, 50.0 * INCH, 64.0 * INCH);
        let r = solve_revised(&t, 56.0 * INCH, lever, 0.30).unwrap();
        assert!(r.converged);
        assert_relative_eq!(r.separation_speed / MPH, 16.07, max_relative = 5e-4);
        assert_relative_eq!(r.yaw_rate.to_degrees(), 87.7, max_relative = 1e-3);
        assert_relative_eq!(r.rho_star, 0.185, max_relative = 2e-3);
        let (oracle, _) = plain_iteration(&t, 56.0 * INCH, lever, 0.30);
        assert_relative_eq!(r.separation_speed, oracle, max_relative = 1e-10);
    }

    #[test]
    fn converged_means_the_residual_is_small() {
        // Whatever the path, a solution reported converged closes the loop:
        // clamp(g(ρ*)) = ρ* to the tolerance.
        for psi in [1.0, 5.0, 30.0, 60.0, 200.0, 720.0] {
            for (s_s, s_f) in [(5.0, 0.0), (5.0, 3.0), (10.0, 10.0), (40.0, 3.0), (80.0, 10.0)] {
                for theta in [0.1, 0.5, 1.0] {
                    let t = traj(psi, s_s, s_f, 0.75, theta);
                    let Ok(r) = solve_revised(&t, 1.4, 1.45, 0.30) else {
                        continue;
                    };
                    assert!(r.converged, "ψ {psi} s_s {s_s} s_f {s_f} θ {theta}");
                    let (u_f, _) = post_spin(&t).unwrap();
                    let al = alphas(r.rho_star);
                    let g = rho_star(al, t.spin_distance, r.spin_time, u_f, psi * DEGREE).clamp(0.0, 0.30);
                    assert!((g - r.rho_star).abs() <= 1e-12, "residual {}", g - r.rho_star);
                }
            }
        }
    }

    #[test]
    fn no_final_deceleration_is_an_error() {
        let t = traj(90.0, 30.0, 10.0, 0.7, 0.0);
        assert_eq!(solve_revised(&t, 1.2, 1.3, 0.3), Err(RunoutError::NoFinalDeceleration));
    }

    #[test]
    fn too_short_a_spin_distance_is_no_solution() {
        // Review finding: 720° in 0.1 m with 2 m of final translation gave U_s < 0.
        let t = Trajectory {
            spin_angle: 720.0 * DEGREE,
            spin_distance: 0.1,
            final_distance: 2.0,
            friction: 0.75,
            braking: 0.3,
            final_drag: None,
        };
        assert_eq!(solve_revised(&t, 1.2, 1.3, 0.3), Err(RunoutError::NegativeSpeed));
        assert_eq!(
            solve_crash3(&t, 1.2, 1.3).map(|r| r.method),
            Err(RunoutError::NegativeSpeed)
        );
    }

    #[test]
    fn final_drag_replaces_theta_mu_over_the_final_translation() {
        // θμ = 0.3 × 0.75 = 0.225 given as the final drag: the same U_f and
        // the same solution as without it.
        let plain = traj(120.0, 30.0, 6.0, 0.75, 0.3);
        let same = Trajectory {
            final_drag: Some(0.3 * 0.75),
            ..plain.clone()
        };
        let (a, b) = (post_spin(&plain).unwrap(), post_spin(&same).unwrap());
        assert_relative_eq!(a.0, b.0, max_relative = 1e-15);
        assert_relative_eq!(a.1, b.1, max_relative = 1e-15);
        let (ra, rb) = (
            solve_revised(&plain, 1.2, 1.3, 0.3).unwrap(),
            solve_revised(&same, 1.2, 1.3, 0.3).unwrap(),
        );
        assert_relative_eq!(ra.separation_speed, rb.separation_speed, max_relative = 1e-12);
        // Two surfaces by hand: 2 m at D = 0.3 × 0.4 = 0.12 and 1 m at
        // D = 0.3 × 0.75 = 0.225: U_f² = 2 g (0.12 × 2 + 0.225 × 1)
        // = 2 × 9.80665 × 0.465 = 9.1201845, U_f = 3.019964 m/s; the
        // mean drag D_f = 0.465 / 3 = 0.155 gives it by 1.1.
        let t = Trajectory {
            final_distance: 3.0,
            final_drag: Some(0.465 / 3.0),
            ..plain
        };
        let (u_f, time) = post_spin(&t).unwrap();
        assert_relative_eq!(u_f, 9.120_184_5f64.sqrt(), max_relative = 1e-12);
        assert_relative_eq!(u_f, 3.019_964, max_relative = 1e-6);
        assert_relative_eq!(time, u_f / (0.155 * G), max_relative = 1e-12);
        // No deceleration: no solution.
        let flat = Trajectory {
            final_drag: Some(0.0),
            ..t
        };
        assert_eq!(post_spin(&flat), Err(RunoutError::NoFinalDeceleration));
    }

    #[test]
    fn yaw_rate_takes_the_sign_of_the_spin() {
        let cw = solve_revised(&traj(120.0, 30.0, 5.0, 0.7, 0.3), 1.2, 1.3, 0.3).unwrap();
        let ccw = solve_revised(&traj(-120.0, 30.0, 5.0, 0.7, 0.3), 1.2, 1.3, 0.3).unwrap();
        assert!(cw.yaw_rate > 0.0);
        assert_relative_eq!(cw.yaw_rate, -ccw.yaw_rate, max_relative = 1e-12);
        assert_relative_eq!(cw.separation_speed, ccw.separation_speed, max_relative = 1e-12);
    }
}
