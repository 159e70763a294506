//! Differential tests of the numerical parts of crash-core.
//!
//! Every test draws random inputs from a seeded generator (Xoshiro256++),
//! runs the production function and a deliberately plain, slow reference
//! written here from EQUATIONS.md (no production function is called inside
//! a reference; the constants g, inch, foot are restated), and compares them
//! to 1e-9 relative, with an absolute floor near zero justified at each
//! comparison. A failure prints the seed and the exact inputs (Rust `{:?}`
//! of f64 round-trips); failing inputs found so far are kept below as
//! explicit regression cases.
//!
//! Environment (optional): `CRASH_DIFF_SEED` replaces every test's seed,
//! `CRASH_DIFF_MESSAGES` the number of failures printed (25),
//! `CRASH_DIFF_SCALE` multiplies the number of random inputs (for a deep
//! run in release: `CRASH_DIFF_SCALE=100 cargo test --release -p crash-core
//! --test differential`).
//!
//! Random inputs per test (scale 1): revised spin 40 000, CRASH3 spin
//! 20 000, momentum 20 000, site terms 2.6 / 5.1 10 000, oblique conversion
//! 15 000, crush centroid 15 000, corner centroid 5 000, lever arm 20 000,
//! crush energy 15 000, effective mass and 4.6a–d 20 000, small damage
//! formulas 10 000 (190 000 in all); plus the 1 152 run-outs of the issue 9
//! grid in each mode and the issue 9 case. Ignored (a disagreement kept for
//! the record): revised spin with ρ* caps above 0.30, 10 000, and its
//! regression case.

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use crash_core::case::{
    CrushProfile, Damage, DamagePart, Face, LeverArm, ReboundFactor, Stiffness, Trajectory, Vehicle,
};
use crash_core::spin::{Runout, RunoutError, RunoutMethod};
use crash_core::{crush, damage, momentum, spin};
use rand_core::{Rng, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

// ---------------------------------------------------------------------------
// Constants of the references, restated from EQUATIONS.md (not imported, so
// that a wrong production constant shows as a disagreement).

/// g = 9.806 65 m/s².
const G: f64 = 9.806_65;
/// 1 in = 0.0254 m.
const INCH: f64 = 0.0254;
/// 1 ft = 0.3048 m.
const FOOT: f64 = 0.3048;
/// 1 mph = 17.6 in/s.
const MPH: f64 = 17.6 * INCH;
/// 1 lbf = 0.453 592 37 kg × g.
const LBF: f64 = 0.453_592_37 * G;
const DEG: f64 = PI / 180.0;

// ---------------------------------------------------------------------------
// Harness: the generator and the comparison bookkeeping.

fn scale() -> u64 {
    std::env::var("CRASH_DIFF_SCALE")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1)
}

struct Gen {
    rng: Xoshiro256PlusPlus,
    seed: u64,
}

impl Gen {
    fn new(test: &str, default_seed: u64) -> Gen {
        let seed = std::env::var("CRASH_DIFF_SEED")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(default_seed);
        println!("{test}: seed {seed} (set CRASH_DIFF_SEED to change it)");
        Gen {
            rng: Xoshiro256PlusPlus::seed_from_u64(seed),
            seed,
        }
    }
    /// Uniform in [0, 1).
    fn unit(&mut self) -> f64 {
        (self.rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
    fn log_uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.uniform(lo.ln(), hi.ln()).exp()
    }
    fn chance(&mut self, p: f64) -> bool {
        self.unit() < p
    }
    fn index(&mut self, n: usize) -> usize {
        ((self.unit() * n as f64) as usize).min(n - 1)
    }
    fn sign(&mut self) -> f64 {
        if self.chance(0.5) {
            1.0
        } else {
            -1.0
        }
    }
}

/// A sampled comparison named `test`: its generator (seeded by `seed`
/// unless `CRASH_DIFF_SEED` says otherwise), its checker and the number
/// of cases to draw, `cases` × `CRASH_DIFF_SCALE`.
fn start(test: &'static str, seed: u64, cases: u64) -> (Gen, Checker, u64) {
    let g = Gen::new(test, seed);
    let c = Checker::new(test, g.seed);
    (g, c, cases * scale())
}

/// Counts cases and collects failures; panics at the end when any failed.
struct Checker {
    test: &'static str,
    seed: u64,
    cases: u64,
    failed_cases: u64,
    messages: Vec<String>,
    case_failed: bool,
}

impl Checker {
    fn new(test: &'static str, seed: u64) -> Checker {
        Checker {
            test,
            seed,
            cases: 0,
            failed_cases: 0,
            messages: Vec::new(),
            case_failed: false,
        }
    }

    /// Start a new case.
    fn case(&mut self) {
        self.cases += 1;
        self.case_failed = false;
    }

    fn fail(&mut self, message: String) {
        if !self.case_failed {
            self.failed_cases += 1;
            self.case_failed = true;
        }
        let limit = std::env::var("CRASH_DIFF_MESSAGES")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(25);
        if self.messages.len() < limit {
            self.messages.push(message);
        }
    }

    /// |p − r| ≤ rel · max(|p|, |r|) + abs; NaN fails.
    fn close(&mut self, what: &str, inputs: &dyn Fn() -> String, prod: f64, reference: f64, rel: f64, abs: f64) {
        let ok = (prod - reference).abs() <= rel * prod.abs().max(reference.abs()) + abs;
        if !ok {
            self.fail(format!(
                "{what}: production {prod:?}, reference {reference:?} (diff {:e}) at {}",
                prod - reference,
                inputs()
            ));
        }
    }

    /// [`Self::close`] at the usual 1e-9 relative, no absolute allowance.
    fn near(&mut self, what: &str, inputs: &dyn Fn() -> String, prod: f64, reference: f64) {
        self.close(what, inputs, prod, reference, 1e-9, 0.0);
    }

    /// Angles equal modulo 2π within `tol` rad.
    fn same_angle(&mut self, what: &str, inputs: &dyn Fn() -> String, prod: f64, reference: f64, tol: f64) {
        let d = ref_wrap(prod - reference);
        if d.is_nan() || d.abs() > tol {
            self.fail(format!(
                "{what}: production {prod:?}, reference {reference:?} (diff {d:e} rad) at {}",
                inputs()
            ));
        }
    }

    fn finish(self) {
        println!(
            "{}: {} cases, {} failed (seed {})",
            self.test, self.cases, self.failed_cases, self.seed
        );
        if self.failed_cases > 0 {
            panic!(
                "{}: {} of {} cases disagree (seed {}); first ones:\n{}",
                self.test,
                self.failed_cases,
                self.cases,
                self.seed,
                self.messages.join("\n")
            );
        }
    }
}

/// Reference wrap into (−π, π], by repeated subtraction (slow, plain).
fn ref_wrap(a: f64) -> f64 {
    if !a.is_finite() {
        return f64::NAN;
    }
    let mut a = a;
    while a > PI {
        a -= TAU;
    }
    while a <= -PI {
        a += TAU;
    }
    a
}

fn unit_vector(angle: f64) -> [f64; 2] {
    [angle.cos(), angle.sin()]
}

fn dot(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

/// z-component of a × b in the ground plane (x forward/X, y right/Y, z
/// down): positive clockwise seen from above, as SAE J670.
fn cross(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

// ===========================================================================
// 1–2. Spin (1.2–1.9): the paper's plain iteration, and CRASH3's trial walk.

#[derive(Clone, Copy, Debug)]
struct SpinIn {
    /// ψ_s (rad), signed.
    psi: f64,
    /// s_s (m).
    s_s: f64,
    /// s_f (m).
    s_f: f64,
    mu: f64,
    theta: f64,
    /// Drag factor over s_f, when not θμ.
    drag: Option<f64>,
    /// k (m).
    k: f64,
    /// λ = 0.5 l (m), the lever arm of the tyre forces in 1.4.
    lever: f64,
    /// Cap on ρ* (kin), revised mode.
    cap: f64,
}

impl SpinIn {
    fn trajectory(&self) -> Trajectory {
        Trajectory {
            spin_angle: self.psi,
            spin_distance: self.s_s,
            final_distance: self.s_f,
            friction: self.mu,
            braking: self.theta,
            final_drag: self.drag,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum RefMethod {
    Slide,
    Spin,
    Skid,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum RefErr {
    NoFinalDeceleration,
    NoRealRoot,
    NegativeSpeed,
    /// The plain iteration did not settle in 10^5 rounds.
    NotConverged,
}

#[derive(Clone, Copy, Debug)]
struct RefRunout {
    method: RefMethod,
    u_s: f64,
    yaw: f64,
    time: f64,
    u_f: f64,
    t_f: f64,
    rho: f64,
    t1: f64,
    rounds: u32,
    converged: bool,
}

/// U_f and its time over the final translation (1.1): U_f = √(2 D g s_f),
/// D = θμ or the given drag; time U_f / (D g).
fn ref_final(x: &SpinIn) -> Result<(f64, f64), RefErr> {
    let drag = x.drag.unwrap_or(x.theta * x.mu);
    if x.s_f > 0.0 && drag <= 0.0 {
        return Err(RefErr::NoFinalDeceleration);
    }
    let u_f = (2.0 * drag * G * x.s_f).sqrt();
    let t_f = if u_f > 0.0 { u_f / (drag * G) } else { 0.0 };
    Ok((u_f, t_f))
}

/// The five polynomials in ρ* (kin), written out term by term.
fn ref_alphas(r: f64) -> [f64; 5] {
    [
        2.6 - 7.5 * r + 15.0 * r.powi(2),
        0.9 - 4.0 * r + 8.0 * r.powi(2),
        0.23 + 5.0 * r - 10.0 * r.powi(2),
        0.67 + 1.6 * r - 5.0 * r.powi(2) + 6.0 * r.powi(3),
        1.2 + 17.0 * r - 99.0 * r.powi(2) + 181.0 * r.powi(3),
    ]
}

/// 1.6a–c at given coefficients, in the guide's form with l = 2λ:
/// B = U_f / (α4 μ g), C = {2 k² α1 |ψ_s| (1 − α3 θ/α4) / (α2 l) + α5 s_s/α4} / (μ g),
/// T = √(C + B²) − B, U_s = α5 s_s / T − U_f, |ψ̇_s| = α1 |ψ_s| / T.
/// `None` when C + B² < 0 or T ≤ 0.
fn ref_quadratic(a: [f64; 5], x: &SpinIn, u_f: f64) -> Option<(f64, f64, f64)> {
    let [a1, a2, a3, a4, a5] = a;
    let psi = x.psi.abs();
    let l = 2.0 * x.lever;
    let b = u_f / (a4 * x.mu * G);
    let c = (2.0 * x.k * x.k * a1 * psi * (1.0 - a3 * x.theta / a4) / (a2 * l) + a5 * x.s_s / a4) / (x.mu * G);
    if c + b * b < 0.0 {
        return None;
    }
    let t = (c + b * b).sqrt() - b;
    if t <= 0.0 {
        return None;
    }
    Some((t, a5 * x.s_s / t - u_f, a1 * psi / t))
}

/// 1.9 in the fit's own units: ρ* = 0.001 (α5 s_s − T U_f) / (α1 ψ_s),
/// s_s in inches, U_f in in/s.
fn ref_rho_star(a1: f64, a5: f64, t: f64, x: &SpinIn, u_f: f64) -> f64 {
    let s_s_in = x.s_s / INCH;
    let u_f_in = u_f / INCH;
    0.001 * (a5 * s_s_in - t * u_f_in) / (a1 * x.psi.abs())
}

/// t1 from 1.4: m k² ψ̇_s = α2 (0.5 l μ m g) t1.
fn ref_endwise(a2: f64, yaw: f64, x: &SpinIn) -> f64 {
    x.k * x.k * yaw / (a2 * x.lever * x.mu * G)
}

/// 1.1 with ψ_s = 0: U_s = √(U_f² + 2 θ μ g s_s), time (U_s − U_f)/(θμg).
fn ref_slide(x: &SpinIn, u_f: f64, t_f: f64, method: RefMethod) -> RefRunout {
    let u_s = (u_f * u_f + 2.0 * x.theta * x.mu * G * x.s_s).sqrt();
    let time = if u_s > u_f {
        (u_s - u_f) / (x.theta * x.mu * G)
    } else {
        0.0
    };
    RefRunout {
        method,
        u_s,
        yaw: 0.0,
        time,
        u_f,
        t_f,
        rho: f64::INFINITY,
        t1: time,
        rounds: 0,
        converged: true,
    }
}

/// A spin result from the quadratic's (T, U_s, |ψ̇_s|), α1, the final
/// translation (U_f, T_f) and ρ*.
fn ref_spin(
    x: &SpinIn,
    (time, u_s, yaw): (f64, f64, f64),
    alpha1: f64,
    (u_f, t_f): (f64, f64),
    rho: f64,
    rounds: u32,
    converged: bool,
) -> RefRunout {
    RefRunout {
        method: RefMethod::Spin,
        u_s,
        yaw: yaw.copysign(x.psi),
        time,
        u_f,
        t_f,
        rho,
        t1: ref_endwise(alpha1, yaw, x),
        rounds,
        converged,
    }
}

const PLAIN_ROUNDS: u32 = 100_000;

/// The paper's plain fixed-point iteration (revised mode): start α1 = α5 =
/// T = 2, ρ* = clamp(1.9, 0, cap), polynomials, T from 1.6c, recompute ρ*,
/// until |Δρ*| < 1e-15 (or 10^5 rounds).
fn ref_revised(x: &SpinIn) -> Result<RefRunout, RefErr> {
    let (u_f, t_f) = ref_final(x)?;
    if x.psi == 0.0 {
        return Ok(ref_slide(x, u_f, t_f, RefMethod::Slide));
    }
    let mut rho = ref_rho_star(2.0, 2.0, 2.0, x, u_f).max(0.0).min(x.cap);
    let mut last_step = f64::INFINITY;
    for round in 1..=PLAIN_ROUNDS {
        let a = ref_alphas(rho);
        let (t, u_s, yaw) = ref_quadratic(a, x, u_f).ok_or(RefErr::NoRealRoot)?;
        let next = ref_rho_star(a[0], a[4], t, x, u_f).max(0.0).min(x.cap);
        let step = (next - rho).abs();
        // Settled: |Δρ*| < 1e-15, or stalled in rounding noise (a step
        // below 1e-12 kin that no longer shrinks: an ulp-level cycle, seen
        // where 1.9's α5 s_s − T U_f cancels heavily, e.g. s_f ≫ s_s).
        if step < 1e-15 || (step < 1e-12 && step >= last_step) {
            if u_s < 0.0 {
                return Err(RefErr::NegativeSpeed);
            }
            return Ok(ref_spin(x, (t, u_s, yaw), a[1], (u_f, t_f), rho, round, true));
        }
        rho = next;
        last_step = step;
    }
    Err(RefErr::NotConverged)
}

/// CRASH3 as spin.rs documents it: polynomials at min(ρ, 0.25); five trials
/// ρ × (0.70, 0.85, 1, 1.15, 1.30) from the paper's start (floored at 1e-6
/// kin so the multiplicative walk can move; production's floor), the one
/// with the least radius error |ρ ψ̇_s / U_s − 1| kept (ties keep the
/// centre), re-centred until the centre is best (at most 200 walks, as
/// production); then the skid solution U_s = √(2 θ μ g s_s + U_f²) when
/// ρ = U_s/ψ̇_s ≥ 500 in or |ψ_s| ≤ 20°. [CHOICE] ρ of the switch is the
/// radius of the kept solution, U_s/|ψ̇_s| (the paper's definition of ρ),
/// not the trial value; `ambiguous` tells when the two readings differ.
/// `near_tie` tells that some walk chose between radius errors within
/// 1e-12 of each other (then the walk's path, though not its values, may
/// differ by rounding: it happens where U_s < 0 drives ρ → 0 and every
/// error tends to 1).
struct Crash3Ref {
    result: Result<RefRunout, RefErr>,
    ambiguous: bool,
    near_tie: bool,
}

fn ref_crash3(x: &SpinIn) -> Crash3Ref {
    let done = |result, ambiguous, near_tie| Crash3Ref {
        result,
        ambiguous,
        near_tie,
    };
    let (u_f, t_f) = match ref_final(x) {
        Ok(v) => v,
        Err(e) => return done(Err(e), false, false),
    };
    let skid_speed = (2.0 * x.theta * x.mu * G * x.s_s + u_f * u_f).sqrt();
    if x.psi == 0.0 {
        let mut r = ref_slide(x, u_f, t_f, RefMethod::Skid);
        r.u_s = skid_speed;
        return done(Ok(r), false, false);
    }
    let factors = [0.70, 0.85, 1.0, 1.15, 1.30];
    let mut trial = ref_rho_star(2.0, 2.0, 2.0, x, u_f).max(1e-6);
    let mut walks = 0;
    let mut near_tie = false;
    let (kept, a, (t, u_s, yaw), converged) = loop {
        walks += 1;
        let mut trials = Vec::new();
        for f in factors {
            let candidate = trial * f;
            let a = ref_alphas(candidate.min(0.25));
            if let Some((t, u_s, yaw)) = ref_quadratic(a, x, u_f) {
                let rho_in = candidate * 1000.0;
                let u_s_in = u_s / INCH;
                let error = (rho_in * yaw / u_s_in - 1.0).abs();
                trials.push((f, candidate, error, a, (t, u_s, yaw)));
            }
        }
        if trials.is_empty() {
            return done(Err(RefErr::NoRealRoot), false, near_tie);
        }
        let least = trials.iter().map(|c| c.2).fold(f64::INFINITY, f64::min);
        near_tie |= trials.iter().filter(|c| c.2 - least <= 1e-12 * least).count() > 1;
        let centre = trials.iter().find(|c| (c.0 - 1.0).abs() < 1e-12 && c.2 <= least);
        let best = *centre.unwrap_or_else(|| trials.iter().find(|c| c.2 <= least).unwrap());
        if centre.is_some() || walks >= 200 {
            break (trial, best.3, best.4, centre.is_some());
        }
        trial = best.1;
    };
    let rho = kept.min(0.25);
    let radius_in = (u_s / INCH) / yaw;
    let by_radius = radius_in >= 500.0;
    let by_trial = kept * 1000.0 >= 500.0;
    let small_angle = x.psi.abs() <= 20.0 * DEG;
    let ambiguous = !small_angle && by_radius != by_trial;
    let spin_result = ref_spin(x, (t, u_s, yaw), a[1], (u_f, t_f), rho, walks, converged);
    if by_radius || small_angle {
        let skid = RefRunout {
            method: RefMethod::Skid,
            u_s: skid_speed,
            ..spin_result
        };
        return done(Ok(skid), ambiguous, near_tie);
    }
    if u_s < 0.0 {
        return done(Err(RefErr::NegativeSpeed), ambiguous, near_tie);
    }
    done(Ok(spin_result), ambiguous, near_tie)
}

fn method_of(m: RunoutMethod) -> RefMethod {
    match m {
        RunoutMethod::Slide => RefMethod::Slide,
        RunoutMethod::Spin => RefMethod::Spin,
        RunoutMethod::Skid => RefMethod::Skid,
    }
}

fn err_of(e: RunoutError) -> RefErr {
    match e {
        RunoutError::NoRealRoot => RefErr::NoRealRoot,
        RunoutError::NoFinalDeceleration => RefErr::NoFinalDeceleration,
        RunoutError::NegativeSpeed => RefErr::NegativeSpeed,
    }
}

/// Tally of existence disagreements (one solver finds a solution, the other
/// an error, or different errors), reported and counted as failures.
#[derive(Default)]
struct Existence {
    counts: std::collections::BTreeMap<String, u64>,
}

impl Existence {
    fn note(&mut self, key: String) {
        *self.counts.entry(key).or_default() += 1;
    }
    fn print(&self, test: &str) {
        for (k, n) in &self.counts {
            println!("{test}: {n} × {k}");
        }
    }
}

/// Absolute floor for ρ* (kin). Production accepts its fixed point when the
/// residual |clamp(g(ρ*)) − ρ*| ≤ 1e-12 kin, so its ρ* is known only to
/// about 1e-12 / (1 − g'), g' the slope of the map (≤ 0.9 where it
/// converges at a useful rate): 1e-11 kin = 0.25 nm. Relative 1e-9 governs
/// for ρ* > 0.01 kin (10 in).
const RHO_FLOOR: f64 = 1e-11;
/// Absolute floor for speeds (m/s): U_s = α5 s_s / T − U_f is a difference
/// of terms up to ~40 m/s; rounding in it and the ρ* tolerance above leave
/// ~1e-12 m/s. 1e-9 m/s is the relative tolerance at 1 m/s.
const SPEED_FLOOR: f64 = 1e-9;
/// Absolute floor for times (s) and yaw rates (rad/s): as for speeds.
const TIME_FLOOR: f64 = 1e-9;

/// Compare one production run-out with the reference; returns whether an
/// existence disagreement was found.
fn compare_runout(
    c: &mut Checker,
    existence: &mut Existence,
    x: &SpinIn,
    prod: Result<Runout, RunoutError>,
    reference: Result<RefRunout, RefErr>,
    compare_rounds: bool,
) {
    let inputs = || format!("{x:?}");
    match (prod, reference) {
        (Ok(p), Ok(r)) => {
            let pm = method_of(p.method);
            if pm != r.method {
                existence.note(format!("method production {pm:?} / reference {:?}", r.method));
                c.fail(format!(
                    "method: production {pm:?}, reference {:?} at {}",
                    r.method,
                    inputs()
                ));
                return;
            }
            c.close("U_s (m/s)", &inputs, p.separation_speed, r.u_s, 1e-9, SPEED_FLOOR);
            c.close("U_f (m/s)", &inputs, p.post_spin_speed, r.u_f, 1e-9, SPEED_FLOOR);
            c.close("U_f time (s)", &inputs, p.post_spin_time, r.t_f, 1e-9, TIME_FLOOR);
            if r.method == RefMethod::Slide || (r.method == RefMethod::Skid && x.psi == 0.0) {
                if r.method == RefMethod::Slide {
                    c.close("slide time (s)", &inputs, p.spin_time, r.time, 1e-9, TIME_FLOOR);
                }
                return;
            }
            c.close("yaw rate (rad/s)", &inputs, p.yaw_rate, r.yaw, 1e-9, TIME_FLOOR);
            c.close("T (s)", &inputs, p.spin_time, r.time, 1e-9, TIME_FLOOR);
            c.close("rho* (kin)", &inputs, p.rho_star, r.rho, 1e-9, RHO_FLOOR);
            c.close("t1 (s)", &inputs, p.endwise_time, r.t1, 1e-9, TIME_FLOOR);
            if p.converged != r.converged {
                c.fail(format!(
                    "converged: production {}, reference {} at {}",
                    p.converged,
                    r.converged,
                    inputs()
                ));
            }
            if compare_rounds && p.iterations != r.rounds {
                c.fail(format!(
                    "walks: production {}, reference {} at {}",
                    p.iterations,
                    r.rounds,
                    inputs()
                ));
            }
        }
        (Err(pe), Err(re)) => {
            if err_of(pe) != re {
                existence.note(format!("production Err({:?}) / reference Err({re:?})", err_of(pe)));
                c.fail(format!("errors: production {pe:?}, reference {re:?} at {}", inputs()));
            }
        }
        (Ok(p), Err(re)) => {
            existence.note(format!("production Ok({:?}) / reference Err({re:?})", p.method));
            c.fail(format!(
                "existence: production Ok(U_s {:?} m/s, rho* {:?}, converged {}), reference {re:?} at {}",
                p.separation_speed,
                p.rho_star,
                p.converged,
                inputs()
            ));
        }
        (Err(pe), Ok(r)) => {
            existence.note(format!(
                "production Err({:?}) / reference Ok({:?})",
                err_of(pe),
                r.method
            ));
            c.fail(format!(
                "existence: production {pe:?}, reference Ok(U_s {:?} m/s, rho* {:?}) at {}",
                r.u_s,
                r.rho,
                inputs()
            ));
        }
    }
}

/// Which ρ* caps to draw: up to the paper's 0.30, or above it (the case
/// file accepts (0, 1]).
#[derive(Clone, Copy, PartialEq, Eq)]
enum Caps {
    Paper,
    Above,
}

/// The `known` run-outs, then `n` × [`scale`] random ones ([`random_runout`]).
fn runouts(g: &mut Gen, known: &[SpinIn], n: u64, caps: Caps) -> Vec<SpinIn> {
    let random = (0..n * scale()).map(|_| random_runout(g, caps));
    known.iter().copied().chain(random).collect()
}

/// Random run-outs over the whole accepted range.
fn random_runout(g: &mut Gen, caps: Caps) -> SpinIn {
    // ψ_s: uniform or log-uniform over 0.5°–720°, either sign; 2 % exactly 0.
    let psi = if g.chance(0.02) {
        0.0
    } else if g.chance(0.5) {
        g.uniform(0.5, 720.0) * DEG * g.sign()
    } else {
        g.log_uniform(0.5, 720.0) * DEG * g.sign()
    };
    let s_s = if g.chance(0.5) {
        g.uniform(0.3, 60.0)
    } else {
        g.log_uniform(0.3, 60.0)
    };
    let s_f = if g.chance(0.3) { 0.0 } else { g.uniform(0.0, 20.0) };
    let theta = if g.chance(0.02) {
        0.0 // no solution with s_f > 0; fine with s_f = 0
    } else if g.chance(0.05) {
        1.0
    } else {
        g.uniform(0.05, 1.0)
    };
    let drag = g.chance(0.1).then(|| g.uniform(0.05, 1.2));
    let cap = match caps {
        Caps::Paper => {
            if g.chance(0.8) {
                0.30
            } else if g.chance(0.5) {
                [0.25, 0.2, 0.1][g.index(3)]
            } else {
                g.uniform(0.05, 0.30)
            }
        }
        Caps::Above => {
            if g.chance(0.3) {
                [0.35, 0.4, 0.5, 0.75, 1.0][g.index(5)]
            } else {
                g.uniform(0.30, 1.0)
            }
        }
    };
    SpinIn {
        psi,
        s_s,
        s_f,
        mu: g.uniform(0.1, 1.2),
        theta,
        drag,
        k: g.uniform(0.8, 1.8),
        lever: g.uniform(1.0, 1.8),
        cap,
    }
}

/// Failing inputs found by the random search, kept as regression cases
/// (run first by the random test). None so far with caps ≤ 0.30 beyond the
/// issue 9 case, which has its own test; see `REVISED_ABOVE_CAP` below.
const REVISED_REGRESSIONS: &[SpinIn] = &[];

/// The residual of the reference map at a production ρ*: clamp(g(ρ*)) − ρ*.
fn ref_residual(x: &SpinIn, rho: f64) -> Option<f64> {
    let (u_f, _) = ref_final(x).ok()?;
    let a = ref_alphas(rho);
    let (t, _, _) = ref_quadratic(a, x, u_f)?;
    Some(ref_rho_star(a[0], a[4], t, x, u_f).max(0.0).min(x.cap) - rho)
}

/// Run the revised comparison over `inputs`; returns the checker.
fn run_revised(test: &'static str, seed: u64, inputs: &[SpinIn]) -> Checker {
    let mut c = Checker::new(test, seed);
    let mut existence = Existence::default();
    let mut kinds = std::collections::BTreeMap::<String, u64>::new();
    let mut max_rounds = 0;
    let mut fixed_points = 0;
    for x in inputs {
        c.case();
        let reference = ref_revised(x);
        let prod = spin::solve_revised(&x.trajectory(), x.k, x.lever, x.cap);
        let kind = match &reference {
            Ok(r) => {
                max_rounds = max_rounds.max(r.rounds);
                format!("{:?}", r.method)
            }
            Err(e) => format!("Err({e:?})"),
        };
        *kinds.entry(kind).or_default() += 1;
        // Where the plain iteration does not settle, the paper gives no
        // answer; production's ρ* is then checked as a fixed point of the
        // reference map (counted and printed, not hidden).
        if let (Ok(p), Err(RefErr::NotConverged)) = (&prod, &reference) {
            let residual = ref_residual(x, p.rho_star);
            if residual.is_some_and(|r| r.abs() <= 1e-11) && p.converged {
                fixed_points += 1;
                println!(
                    "{test}: plain iteration unsettled; production ρ* {:?} is a fixed point (residual {:e}) at {x:?}",
                    p.rho_star,
                    residual.unwrap()
                );
                continue;
            }
        }
        compare_runout(&mut c, &mut existence, x, prod, reference, false);
    }
    for (k, n) in &kinds {
        println!("{test}: reference {k}: {n}");
    }
    println!("{test}: most plain rounds {max_rounds}");
    println!("{test}: {fixed_points} × plain iteration unsettled, production's ρ* a fixed point of the reference map");
    existence.print(test);
    c
}

#[test]
fn revised_spin_matches_the_plain_iteration() {
    let mut g = Gen::new("revised_spin", 0x5eed_0001);
    let inputs = runouts(&mut g, REVISED_REGRESSIONS, 40_000, Caps::Paper);
    run_revised("revised_spin", g.seed, &inputs).finish();
}

/// Failing inputs with caps above 0.30 (found by the random search: the
/// first five with seed 0x5eed_0001 when it still drew caps up to 1, the
/// rest with seed 0x5eed_000c). Production values as of the bracketing
/// solver in the working tree.
const REVISED_ABOVE_CAP: &[SpinIn] = &[
    // production 111.469 m/s, ρ* = cap; reference 13.186 m/s, ρ* 0.308
    SpinIn {
        psi: 0.8447989840773501,
        s_s: 9.131402900002625,
        s_f: 18.804216798599327,
        mu: 0.43576378684343064,
        theta: 0.8412003703025778,
        drag: None,
        k: 1.6459240459164253,
        lever: 1.1483272547927479,
        cap: 1.0,
    },
    // production 58.985 m/s; reference 11.595 m/s, ρ* 0.247
    SpinIn {
        psi: 0.9536295326984406,
        s_s: 7.132972074088766,
        s_f: 6.598831530311166,
        mu: 1.1899401890827077,
        theta: 0.21310928153284603,
        drag: None,
        k: 1.1486678269241941,
        lever: 1.526733626517645,
        cap: 0.7158027275007524,
    },
    // production 68.232 m/s; reference 4.875 m/s, ρ* 0.132
    SpinIn {
        psi: -0.24871534285291577,
        s_s: 1.393697914811978,
        s_f: 3.1312317188509886,
        mu: 1.0619514668118093,
        theta: 0.29659471436902,
        drag: None,
        k: 1.368131570306813,
        lever: 1.422250891143471,
        cap: 1.0,
    },
    // production 19.457 m/s; reference 12.759 m/s, ρ* 0.157
    SpinIn {
        psi: 0.0825056785824149,
        s_s: 0.5544118713206644,
        s_f: 12.401472551911663,
        mu: 0.7201717395240103,
        theta: 0.9316715363504866,
        drag: None,
        k: 0.8263678390029366,
        lever: 1.719877099300082,
        cap: 0.7572757484962247,
    },
    // production 63.349 m/s; reference 16.508 m/s, ρ* 0.182
    SpinIn {
        psi: -1.9303983500976214,
        s_s: 11.905056851443629,
        s_f: 6.081980644804654,
        mu: 0.935881005581777,
        theta: 0.9415445874411862,
        drag: None,
        k: 1.426494194074039,
        lever: 1.3007621827979943,
        cap: 0.7040485015316224,
    },
    // production 82.432 m/s; reference 8.157 m/s
    SpinIn {
        psi: -0.7728879248261571,
        s_s: 4.234762562858766,
        s_f: 14.699190919707139,
        mu: 0.6759158928535413,
        theta: 0.19064527368917317,
        drag: None,
        k: 0.8363546578352893,
        lever: 1.570105309561396,
        cap: 0.9549764183804104,
    },
    // production 73.595 m/s; reference 7.043 m/s
    SpinIn {
        psi: -0.8354388993422742,
        s_s: 6.824150088093764,
        s_f: 16.137541121633838,
        mu: 0.2903534186364439,
        theta: 0.3924916040485891,
        drag: None,
        k: 1.0926430822842823,
        lever: 1.227490375504285,
        cap: 0.9767849637429169,
    },
    // production 75.273 m/s; reference 13.898 m/s
    SpinIn {
        psi: 0.8619793800944798,
        s_s: 9.125368430707153,
        s_f: 16.890619067063874,
        mu: 0.39888765910698476,
        theta: 1.0,
        drag: None,
        k: 1.6741448409611221,
        lever: 1.1759543154443426,
        cap: 0.8977981143549492,
    },
    // production 31.661 m/s; reference 5.033 m/s
    SpinIn {
        psi: -0.45300163085105555,
        s_s: 4.233274704451999,
        s_f: 14.789585722214705,
        mu: 0.23518468277529198,
        theta: 0.1801392568892377,
        drag: None,
        k: 0.8870453377473319,
        lever: 1.5699367410253342,
        cap: 0.8323006392010448,
    },
];

/// The first of them alone, with its numbers: ψ_s = 48.40°, s_s = 9.131 m,
/// s_f = 18.80 m, μ = 0.4358, θ = 0.8412, k = 1.646 m, λ = 1.148 m, cap 1.
/// clamp(g(ρ*)) − ρ* is +0.0025 at 0.30, 0 near 0.308 (stable), −0.0023 at
/// 0.325, 0 near 0.343 (unstable), > 0 above up to the cap, where
/// clamp(g(1)) = 1. The plain iteration settles on 0.308: U_s = 13.186 m/s
/// (29.5 mph). Production returns ρ* = 1.0 and U_s = 111.47 m/s (249 mph).
#[test]
#[ignore = "outside the accepted range: options.rho_cap > 0.30 is refused by the case layer since this finding; production converges on the cap (U_s 111.47 m/s), the plain iteration on ρ* = 0.308 (13.19 m/s)"]
fn regression_cap_above_paper_lands_on_the_cap() {
    let x = REVISED_ABOVE_CAP[0];
    let r = ref_revised(&x).unwrap();
    assert!((r.u_s - 13.186).abs() < 0.001 && (r.rho - 0.308).abs() < 0.001, "{r:?}");
    let p = spin::solve_revised(&x.trajectory(), x.k, x.lever, x.cap).unwrap();
    println!(
        "cap 1.0: production U_s {:?} m/s ρ* {:?}; reference U_s {:?} m/s ρ* {:?}",
        p.separation_speed, p.rho_star, r.u_s, r.rho
    );
    let mut c = Checker::new("cap_above_paper", 0);
    c.case();
    compare_runout(&mut c, &mut Existence::default(), &x, Ok(p), Ok(r), false);
    c.finish();
}

/// Caps above the paper's 0.30 (the case file accepted up to 1 until this
/// finding; it now refuses them, `options.rho_cap`): beyond
/// ρ* ≈ 0.3 the cubic α5 grows fast, so clamp(g(ρ*)) has further fixed
/// points, an unstable one and the cap itself. The plain iteration from the
/// paper's start stays on the first (stable) one; production's bracket
/// [0, cap] can land on the cap (U_s up to 250 mph where the plain
/// iteration gives 30 mph). Kept, ignored, to show why the range is closed.
#[test]
#[ignore = "outside the accepted range: options.rho_cap > 0.30 is refused by the case layer since this finding (several fixed points; see REVISED_ABOVE_CAP)"]
fn revised_spin_above_the_paper_cap_matches_the_plain_iteration() {
    let mut g = Gen::new("revised_spin_above_cap", 0x5eed_000c);
    let inputs = runouts(&mut g, REVISED_ABOVE_CAP, 10_000, Caps::Above);
    let c = run_revised("revised_spin_above_cap", g.seed, &inputs);
    let mut bins = [(0u64, 0u64); 7];
    // Tally by cap for the report (re-run per case is cheap).
    for x in &inputs {
        let bin = (((x.cap - 0.30) / 0.1) as usize).min(6);
        bins[bin].0 += 1;
        let p = spin::solve_revised(&x.trajectory(), x.k, x.lever, x.cap);
        let r = ref_revised(x);
        let differ = match (p, r) {
            (Ok(p), Ok(r)) => (p.separation_speed - r.u_s).abs() > 1e-6 * r.u_s.abs().max(1.0),
            (Err(pe), Err(re)) => err_of(pe) != re,
            _ => true,
        };
        bins[bin].1 += u64::from(differ);
    }
    for (i, (n, d)) in bins.iter().enumerate() {
        println!(
            "revised_spin_above_cap: cap {:.1}–{:.1}: {d} of {n} differ",
            0.3 + 0.1 * i as f64,
            0.4 + 0.1 * i as f64
        );
    }
    c.finish();
}

#[test]
fn crash3_spin_matches_the_documented_trial_walk() {
    let (mut g, mut c, n) = start("crash3_spin", 0x5eed_0002, 20_000);
    let mut existence = Existence::default();
    let mut kinds = std::collections::BTreeMap::<String, u64>::new();
    let (mut ambiguous, mut near_ties) = (0, 0);
    for _ in 0..n {
        let x = random_runout(&mut g, Caps::Paper);
        c.case();
        let Crash3Ref {
            result: reference,
            ambiguous: amb,
            near_tie,
        } = ref_crash3(&x);
        ambiguous += u64::from(amb);
        near_ties += u64::from(near_tie);
        let kind = match &reference {
            Ok(r) => format!("{:?}", r.method),
            Err(e) => format!("Err({e:?})"),
        };
        *kinds.entry(kind).or_default() += 1;
        let prod = spin::solve_crash3(&x.trajectory(), x.k, x.lever);
        compare_runout(&mut c, &mut existence, &x, prod, reference, !near_tie);
    }
    for (k, n) in &kinds {
        println!("crash3_spin: reference {k}: {n}");
    }
    println!("crash3_spin: {near_ties} walks through a near-tie of radius errors (walk count not compared)");
    println!(
        "crash3_spin: {ambiguous} run-outs where the skid switch depends on reading ρ as the trial value or as U_s/ψ̇_s"
    );
    existence.print("crash3_spin");
    c.finish();
}

/// The run-out of issue 9: a = 50 in, b = 64 in, λ = 0.5 (a + b) = 57 in,
/// k = 56 in, ψ_s = 30°, s_s = 10 ft, s_f = 3 ft, μ = 0.75, θ = 1.
fn issue_9() -> SpinIn {
    SpinIn {
        psi: 30.0 * DEG,
        s_s: 10.0 * FOOT,
        s_f: 3.0 * FOOT,
        mu: 0.75,
        theta: 1.0,
        drag: None,
        k: 56.0 * INCH,
        lever: 0.5 * (50.0 + 64.0) * INCH,
        cap: 0.30,
    }
}

#[test]
fn regression_issue_9_short_runout_with_final_translation() {
    // The plain iteration: ρ* = 0 (the start is negative: 2 s_s < 2 U_f),
    // 0.0555, 0.118, 0.165, 0.181, … → 0.18485 in 19 rounds; U_s = 16.07 mph.
    // The old production secant stopped at ρ* = 0 with 9.05 mph.
    let x = issue_9();
    let r = ref_revised(&x).unwrap();
    assert!((r.u_s / MPH - 16.07).abs() < 0.005, "reference {} mph", r.u_s / MPH);
    assert!((r.rho - 0.185).abs() < 0.0005, "reference ρ* {}", r.rho);
    let lever = spin::lever_arm(LeverArm::Mean, 50.0 * INCH, 64.0 * INCH);
    assert!((lever - x.lever).abs() < 1e-15);
    let p = spin::solve_revised(&x.trajectory(), x.k, lever, x.cap).unwrap();
    println!(
        "issue 9: production {:.4} mph ρ* {:.6}, reference {:.4} mph ρ* {:.6}",
        p.separation_speed / MPH,
        p.rho_star,
        r.u_s / MPH,
        r.rho
    );
    let mut c = Checker::new("issue_9", 0);
    let mut existence = Existence::default();
    c.case();
    compare_runout(&mut c, &mut existence, &x, Ok(p), Ok(r), false);
    c.finish();
}

/// The grid of the issue 9 report: ψ_s 1–720°, s_s 5–80 ft, s_f 0/3/10 ft,
/// θ 0.1–1, on the issue's vehicle (μ = 0.75): 12 × 8 × 3 × 4 = 1 152 run-outs.
fn issue_9_grid() -> Vec<SpinIn> {
    let mut out = Vec::new();
    for psi in [1.0, 5.0, 10.0, 20.0, 30.0, 45.0, 60.0, 90.0, 180.0, 360.0, 540.0, 720.0] {
        for s_s in [5.0, 10.0, 15.0, 20.0, 30.0, 40.0, 60.0, 80.0] {
            for s_f in [0.0, 3.0, 10.0] {
                for theta in [0.1, 0.4, 0.7, 1.0] {
                    out.push(SpinIn {
                        psi: psi * DEG,
                        s_s: s_s * FOOT,
                        s_f: s_f * FOOT,
                        theta,
                        ..issue_9()
                    });
                }
            }
        }
    }
    out
}

#[test]
fn revised_spin_on_the_issue_9_grid() {
    let mut c = Checker::new("issue_9_grid_revised", 0);
    let mut existence = Existence::default();
    for x in issue_9_grid() {
        c.case();
        let prod = spin::solve_revised(&x.trajectory(), x.k, x.lever, x.cap);
        compare_runout(&mut c, &mut existence, &x, prod, ref_revised(&x), false);
    }
    existence.print("issue_9_grid_revised");
    c.finish();
}

#[test]
fn crash3_spin_on_the_issue_9_grid() {
    let mut c = Checker::new("issue_9_grid_crash3", 0);
    let mut existence = Existence::default();
    for x in issue_9_grid() {
        c.case();
        let prod = spin::solve_crash3(&x.trajectory(), x.k, x.lever);
        let r = ref_crash3(&x);
        compare_runout(&mut c, &mut existence, &x, prod, r.result, !r.near_tie);
    }
    existence.print("issue_9_grid_crash3");
    c.finish();
}

// ===========================================================================
// 3. Momentum 2.1–2.3 by a forward impulse exchange, and the site terms.

#[derive(Clone, Copy, Debug)]
struct Exchange {
    m1: f64,
    m2: f64,
    nu_o1: f64,
    nu_o2: f64,
    u_o1: f64,
    u_o2: f64,
    /// Impulse on vehicle 1 (N·s), earth axes; vehicle 2 receives −P.
    p: [f64; 2],
}

fn random_exchange(g: &mut Gen) -> Exchange {
    let m1 = g.log_uniform(300.0, 40_000.0);
    let m2 = g.log_uniform(300.0, 40_000.0);
    let nu_o1 = g.uniform(-PI, PI);
    // More than 15° from parallel or opposed.
    let nu_o2 = nu_o1 + g.sign() * g.uniform(15.0, 165.0) * DEG + if g.chance(0.2) { TAU } else { 0.0 };
    let speed = |g: &mut Gen| if g.chance(0.02) { 0.0 } else { g.uniform(0.0, 45.0) };
    let u_o1 = speed(g);
    let u_o2 = speed(g);
    let magnitude = g.unit() * m1.min(m2) * 40.0;
    let p = unit_vector(g.uniform(-PI, PI)).map(|v| v * magnitude);
    Exchange {
        m1,
        m2,
        nu_o1,
        nu_o2,
        u_o1,
        u_o2,
        p,
    }
}

#[test]
fn momentum_recovers_a_forward_impulse_exchange() {
    let (mut g, mut c, n) = start("momentum", 0x5eed_0003, 20_000);
    for _ in 0..n {
        let x = random_exchange(&mut g);
        c.case();
        let inputs = || format!("{x:?}");
        // Forward: v_s1 = v_o1 + P/M1, v_s2 = v_o2 − P/M2.
        let v_o1 = unit_vector(x.nu_o1).map(|v| v * x.u_o1);
        let v_o2 = unit_vector(x.nu_o2).map(|v| v * x.u_o2);
        let v_s1 = [v_o1[0] + x.p[0] / x.m1, v_o1[1] + x.p[1] / x.m1];
        let v_s2 = [v_o2[0] - x.p[0] / x.m2, v_o2[1] - x.p[1] / x.m2];
        let (u_s1, nu_s1) = (v_s1[0].hypot(v_s1[1]), v_s1[1].atan2(v_s1[0]));
        let (u_s2, nu_s2) = (v_s2[0].hypot(v_s2[1]), v_s2[1].atan2(v_s2[0]));
        let r = x.m2 / x.m1;

        // 2.1: the impact speeds. The floor: the production sums terms of
        // size U_s1 + R U_s2 and divides by sin(ν_o1 − ν_o2) (≥ sin 15°),
        // so its rounding, and that of building U_s, ν_s here, is ~1e-16 of
        // (U_s1 + R U_s2)/|sin|: floor 1e-12 of it (≤ 4e-10 m/s).
        let sin_d = (x.nu_o1 - x.nu_o2).sin().abs();
        let floor1 = 1e-12 * (u_s1 + r * u_s2) / sin_d;
        match momentum::impact_speeds([(u_s1, nu_s1), (u_s2, nu_s2)], [x.nu_o1, x.nu_o2], r) {
            Some((a, b)) => {
                c.close("U_o1 (2.1a)", &inputs, a, x.u_o1, 1e-9, floor1);
                c.close("U_o2 (2.1b)", &inputs, b, x.u_o2, 1e-9, floor1 / r);
            }
            None => c.fail(format!("2.1 gave no solution at {}", inputs())),
        }

        // 2.3: the speed changes are |P|/M_i, along P for vehicle 1 and −P
        // for vehicle 2, angles from each approach course. Floor as above:
        // U_s cos(…) − U_o cancels terms of size U_s + U_o.
        let p_mag = x.p[0].hypot(x.p[1]);
        let p_dir = x.p[1].atan2(x.p[0]);
        let (dv1, xi1) = momentum::speed_change(u_s1, nu_s1, x.u_o1, x.nu_o1);
        let (dv2, xi2) = momentum::speed_change(u_s2, nu_s2, x.u_o2, x.nu_o2);
        let f1 = 1e-12 * (u_s1 + x.u_o1);
        let f2 = 1e-12 * (u_s2 + x.u_o2);
        c.close("U_Δ1 (2.3)", &inputs, dv1, p_mag / x.m1, 1e-9, f1);
        c.close("U_Δ2 (2.3)", &inputs, dv2, p_mag / x.m2, 1e-9, f2);
        // The direction is ill-conditioned as |ΔV| → 0: tolerance f/|ΔV|.
        if p_mag / x.m1 > 1e-6 && p_mag / x.m2 > 1e-6 {
            c.same_angle("ξ_Δ1 (2.3)", &inputs, xi1, p_dir - x.nu_o1, 1e-9 + f1 / (p_mag / x.m1));
            c.same_angle(
                "ξ_Δ2 (2.3)",
                &inputs,
                xi2,
                p_dir + PI - x.nu_o2,
                1e-9 + f2 / (p_mag / x.m2),
            );
            // The checks of the arithmetic the guide gives: 180° apart in
            // space, U_Δ1 = R U_Δ2.
            c.same_angle(
                "ξ_Δ1, ξ_Δ2 180° apart",
                &inputs,
                (x.nu_o1 + xi1) - (x.nu_o2 + xi2),
                PI,
                1e-9 + f1 / (p_mag / x.m1) + f2 / (p_mag / x.m2),
            );
            c.close("U_Δ1 = R U_Δ2", &inputs, dv1, r * dv2, 1e-9, f1 + r * f2);
        }

        // 2.2: the closing velocity by explicit vector subtraction v_o2 − v_o1,
        // angle from ν_o1.
        let rel = [v_o2[0] - v_o1[0], v_o2[1] - v_o1[1]];
        let (uc, xic) = momentum::closing_velocity(x.u_o1, x.nu_o1, x.u_o2, x.nu_o2);
        let fc = 1e-12 * (x.u_o1 + x.u_o2);
        let rel_mag = rel[0].hypot(rel[1]);
        c.close("U_Δo (2.2)", &inputs, uc, rel_mag, 1e-9, fc);
        if rel_mag > 1e-6 {
            c.same_angle(
                "ξ_Δo (2.2)",
                &inputs,
                xic,
                rel[1].atan2(rel[0]) - x.nu_o1,
                1e-9 + fc / rel_mag,
            );
        }

        // PDOF (text after 2.3): the force on vehicle 1 acts along β + ξ_Δ in
        // body axes; the PDOF is where it comes from, 180° away, in (−π, π].
        let beta = g.uniform(-PI, PI);
        let pd = momentum::pdof(beta, xi1);
        if !(pd > -PI && pd <= PI) {
            c.fail(format!("PDOF {pd} outside (−π, π] at β {beta:?}, {}", inputs()));
        }
        c.same_angle("PDOF", &inputs, pd, beta + xi1 + PI, 1e-12);
        // 2.4: ξ_r = ξ_n − PDOF, in (−π, π].
        let normal = [0.0, FRAC_PI_2, PI, -FRAC_PI_2][g.index(4)];
        let xr = momentum::force_angle_from_normal(normal, pd);
        if !(xr > -PI && xr <= PI) {
            c.fail(format!("ξ_r {xr} outside (−π, π] at {}", inputs()));
        }
        c.same_angle("ξ_r (2.4)", &inputs, xr, normal - pd, 1e-12);
    }
    c.finish();
}

#[derive(Clone, Copy, Debug)]
struct SiteTerms {
    /// Heading at impact ψ_o, sideslip β_o (rad).
    heading: f64,
    sideslip: f64,
    u_s: f64,
    nu_s: f64,
    /// ξ_Δ (rad) and U'_Δ (m/s).
    xi: f64,
    dv: f64,
    /// Crush centroid in body axes (m), separation yaw rate (rad/s).
    r: [f64; 2],
    yaw: f64,
}

#[test]
fn centroid_separation_and_approach_from_damage_by_vectors() {
    let (mut g, mut c, n) = start("site_terms", 0x5eed_0004, 10_000);
    for _ in 0..n {
        let x = SiteTerms {
            heading: g.uniform(-PI, PI),
            sideslip: g.uniform(-PI / 4.0, PI / 4.0),
            u_s: g.uniform(0.0, 40.0),
            nu_s: g.uniform(-PI, PI),
            xi: g.uniform(-PI, PI),
            dv: g.uniform(0.0, 30.0),
            r: [g.uniform(-3.0, 3.0), g.uniform(-1.3, 1.3)],
            yaw: g.uniform(-6.0, 6.0),
        };
        c.case();
        let inputs = || format!("{x:?}");
        let nu_o = x.heading + x.sideslip;
        // 2.6, one vehicle: the velocity of the crush centroid at separation,
        // v_s + ω × r (earth axes, z down: ω × r = ω (−r_Y, r_X)), along the
        // force on the vehicle, at ν_o + ξ_Δ in space.
        let (sh, ch) = x.heading.sin_cos();
        let r_earth = [x.r[0] * ch - x.r[1] * sh, x.r[0] * sh + x.r[1] * ch];
        let v_s = unit_vector(x.nu_s).map(|v| v * x.u_s);
        let v_point = [v_s[0] - x.yaw * r_earth[1], v_s[1] + x.yaw * r_earth[0]];
        let force = unit_vector(nu_o + x.xi);
        let reference = dot(v_point, force);
        let h = damage::lever_arm((x.r[0], x.r[1]), x.sideslip + x.xi);
        let prod = momentum::centroid_separation_term(x.u_s, x.nu_s, nu_o, x.xi, h, x.yaw);
        // Floor: a sum of terms of size U_s + |ψ̇| |r|.
        let floor = 1e-13 * (x.u_s + x.yaw.abs() * x.r[0].hypot(x.r[1]));
        c.close("U_Δs term (2.6)", &inputs, prod, reference, 1e-9, floor);

        // 5.1: v_o = v_s − ΔV (ΔV at ν_o + ξ_Δ), along ν_o and the
        // crosswise residual at ν_o + 90°.
        let dv = force.map(|v| v * x.dv);
        let v_o = [v_s[0] - dv[0], v_s[1] - dv[1]];
        let (u_o, residual) = damage::approach_speed_from_damage(x.u_s, x.nu_s, nu_o, x.dv, x.xi);
        let floor = 1e-13 * (x.u_s + x.dv);
        c.close("U'_o (5.1)", &inputs, u_o, dot(v_o, unit_vector(nu_o)), 1e-9, floor);
        c.close(
            "5.1 crosswise residual",
            &inputs,
            residual,
            dot(v_o, unit_vector(nu_o + FRAC_PI_2)),
            1e-9,
            floor,
        );
    }
    c.finish();
}

// ===========================================================================
// 4–7. Crush: oblique conversion, centroid, lever arm, energy.

#[derive(Clone, Copy, Debug)]
struct Body {
    /// a, b, front overhang, length, width (m).
    a: f64,
    b: f64,
    overhang: f64,
    length: f64,
    width: f64,
    k: f64,
}

fn random_body(g: &mut Gen) -> Body {
    let a = g.uniform(0.8, 1.8);
    let b = g.uniform(1.0, 2.0);
    let overhang = g.uniform(0.5, 1.2);
    let rear = g.uniform(0.5, 1.3);
    Body {
        a,
        b,
        overhang,
        length: overhang + a + b + rear,
        width: g.uniform(1.5, 2.6),
        k: g.uniform(0.8, 2.0),
    }
}

fn vehicle(v: &Body) -> Vehicle {
    let body = crash_core::case::Body {
        mass: 1500.0,
        front_axle: v.a,
        rear_axle: v.b,
        yaw_radius: v.k,
        length: v.length,
        width: v.width,
        front_overhang: v.overhang,
    };
    Vehicle::new("", body, 0.0)
}

const FACES: [Face; 4] = [Face::Front, Face::Right, Face::Rear, Face::Left];

/// The outward normal of a face as an angle in body axes (EQUATIONS.md:
/// front 0, right +90°, rear 180°, left −90°).
fn ref_normal(face: Face) -> f64 {
    match face {
        Face::Front => 0.0,
        Face::Right => 90.0 * DEG,
        Face::Rear => 180.0 * DEG,
        Face::Left => -90.0 * DEG,
    }
}

/// The damage centre on the undamaged face, in body axes: the face centre
/// (front x = a + overhang, rear x = front − length, sides y = ±W/2 at the
/// middle of the length) moved by the offset D, + right on the front and
/// rear faces, + forward on the sides.
fn ref_damage_centre(v: &Body, face: Face, offset: f64) -> [f64; 2] {
    let x_front = v.a + v.overhang;
    let x_rear = x_front - v.length;
    let x_mid = 0.5 * (x_front + x_rear);
    match face {
        Face::Front => [x_front, offset],
        Face::Rear => [x_rear, offset],
        Face::Right => [x_mid + offset, 0.5 * v.width],
        Face::Left => [x_mid + offset, -0.5 * v.width],
    }
}

/// The crushed points of a profile in body axes: points ordered clockwise
/// seen from above, i.e. along the normal turned +90°; crush C_j inward.
fn ref_profile_points(
    v: &Body,
    face: Face,
    offset: f64,
    widths: &[f64],
    crush: &[f64],
) -> (Vec<[f64; 2]>, [f64; 2], [f64; 2]) {
    let centre = ref_damage_centre(v, face, offset);
    let n = unit_vector(ref_normal(face));
    let t = unit_vector(ref_normal(face) + 90.0 * DEG);
    let total: f64 = widths.iter().sum();
    let mut s = -0.5 * total;
    let mut out = Vec::new();
    for (j, &cj) in crush.iter().enumerate() {
        if j > 0 {
            s += widths[j - 1];
        }
        out.push([centre[0] + s * t[0] - cj * n[0], centre[1] + s * t[1] - cj * n[1]]);
    }
    let first = [centre[0] - 0.5 * total * t[0], centre[1] - 0.5 * total * t[1]];
    let last = [centre[0] + 0.5 * total * t[0], centre[1] + 0.5 * total * t[1]];
    let mut polygon = vec![first, last];
    polygon.extend(out.iter().rev());
    (polygon, centre, n)
}

/// Shoelace: (signed area, first moments ∫x dA, ∫y dA) of a polygon, with
/// coordinates taken about `origin` to keep the rounding small.
fn shoelace(polygon: &[[f64; 2]], origin: [f64; 2]) -> (f64, f64, f64) {
    let (mut area2, mut mx6, mut my6) = (0.0, 0.0, 0.0);
    for i in 0..polygon.len() {
        let p = polygon[i];
        let q = polygon[(i + 1) % polygon.len()];
        let (x0, y0) = (p[0] - origin[0], p[1] - origin[1]);
        let (x1, y1) = (q[0] - origin[0], q[1] - origin[1]);
        let cr = x0 * y1 - x1 * y0;
        area2 += cr;
        mx6 += (x0 + x1) * cr;
        my6 += (y0 + y1) * cr;
    }
    let area = 0.5 * area2;
    // ∫ x dA = Σ (x0 + x1) cr / 6 about the origin; shift back.
    (area, mx6 / 6.0 + origin[0] * area, my6 / 6.0 + origin[1] * area)
}

#[derive(Clone, Debug)]
struct ProfileIn {
    body: Body,
    face: Face,
    offset: f64,
    widths: Vec<f64>,
    crush: Vec<f64>,
}

fn random_profile(g: &mut Gen) -> ProfileIn {
    let body = random_body(g);
    let face = FACES[g.index(4)];
    let face_length = match face {
        Face::Front | Face::Rear => body.width,
        Face::Left | Face::Right => body.length,
    };
    let points = 2 + g.index(9); // 2–10 points
    let total = g.uniform(0.1, face_length);
    // Widths: equal, or random positive parts of the total.
    let widths: Vec<f64> = if g.chance(0.3) {
        vec![total / (points - 1) as f64; points - 1]
    } else {
        let parts: Vec<f64> = (0..points - 1).map(|_| g.uniform(0.05, 1.0)).collect();
        let sum: f64 = parts.iter().sum();
        parts.iter().map(|p| p * total / sum).collect()
    };
    let depth = if g.chance(0.5) {
        g.uniform(0.0, 1.0)
    } else {
        g.log_uniform(1e-3, 1.0)
    };
    let crush = (0..points)
        .map(|_| if g.chance(0.15) { 0.0 } else { g.uniform(0.0, depth) })
        .collect();
    let room = (face_length - total).max(0.0);
    ProfileIn {
        body,
        face,
        offset: g.uniform(-0.5 * room, 0.5 * room),
        widths,
        crush,
    }
}

/// A polygon area at the shoelace's own rounding level (coordinates of the
/// damage width L about the damage centre: ~1e-16 L²) is no crush: a
/// profile of zero crush gives 0 in exact arithmetic, a few 1e-17 m² here.
/// The generator's non-zero profiles have areas orders of magnitude above.
fn empty_area(area: f64, width: f64) -> bool {
    area.abs() <= 1e-13 * width * width
}

/// Positions (m) are compared to 1e-9 relative with a floor of 1e-10 m: a
/// coordinate near the vehicle axis cannot be judged relative to itself;
/// the geometry is of metres, so 1e-10 m is 1e-10 of the vehicle scale.
const POSITION_FLOOR: f64 = 1e-10;

#[test]
fn crush_centroid_matches_polygon_integration() {
    let (mut g, mut c, n) = start("centroid", 0x5eed_0005, 15_000);
    for _ in 0..n {
        let x = random_profile(&mut g);
        c.case();
        let inputs = || format!("{x:?}");
        let (polygon, centre, _) = ref_profile_points(&x.body, x.face, x.offset, &x.widths, &x.crush);
        let (area, mx, my) = shoelace(&polygon, centre);
        let total: f64 = x.widths.iter().sum();
        let (rx, ry) = if !empty_area(area, total) {
            (mx / area, my / area)
        } else {
            (centre[0], centre[1])
        };
        let v = vehicle(&x.body);
        let (px, py) = crush::centroid_in_body(&v, x.face, x.offset, &x.widths, &x.crush);
        c.close("centroid x (m)", &inputs, px, rx, 1e-9, POSITION_FLOOR);
        c.close("centroid y (m)", &inputs, py, ry, 1e-9, POSITION_FLOOR);
        // The crushed area Σ w (C0 + C1)/2 against the polygon's (positive:
        // the area is all on the inner side of the face). Floor: the
        // shoelace's rounding on coordinates of the face size, 1e-15 m² × L².
        c.close(
            "crushed area (m²)",
            &inputs,
            crush::crushed_area(&x.widths, &x.crush),
            area.abs(),
            1e-9,
            1e-14 * total * total,
        );
        // 3.3 as measured: C̄ = area / L.
        c.close(
            "mean crush (m)",
            &inputs,
            crush::mean_crush_measured(&x.widths, &x.crush),
            area.abs() / total,
            1e-9,
            1e-14 * total,
        );
    }
    c.finish();
}

#[test]
fn corner_damage_centroid_matches_polygon_integration() {
    let (mut g, mut c, n) = start("corner_centroid", 0x5eed_0006, 5_000);
    let stiffness = Stiffness {
        A: 50_000.0,
        B: 1.0e6,
        G: 1_000.0,
    };
    for _ in 0..n {
        let main = random_profile(&mut g);
        // The corner part on an adjoining face of the same vehicle.
        let mut corner = random_profile(&mut g);
        corner.body = main.body;
        let adjoining = match main.face {
            Face::Front | Face::Rear => [Face::Left, Face::Right],
            Face::Left | Face::Right => [Face::Front, Face::Rear],
        };
        corner.face = adjoining[g.index(2)];
        let with_corner = g.chance(0.9);
        c.case();
        let inputs = || format!("main {main:?}, corner {corner:?} (used: {with_corner})");
        let d = Damage {
            face: main.face,
            profile: CrushProfile::new(main.widths.clone(), main.crush.clone()).unwrap(),
            offset: main.offset,
            pdof: None,
            stiffness,
            scrape: 0.0,
            corner: with_corner.then(|| DamagePart {
                face: corner.face,
                profile: CrushProfile::new(corner.widths.clone(), corner.crush.clone()).unwrap(),
                offset: corner.offset,
                stiffness,
            }),
            stiffness_source: Default::default(),
        };
        let (p1, o1, _) = ref_profile_points(&main.body, main.face, main.offset, &main.widths, &main.crush);
        let (a1, mx1, my1) = shoelace(&p1, o1);
        let (mut area, mut mx, mut my) = (0.0, 0.0, 0.0);
        if !empty_area(a1, main.widths.iter().sum()) {
            (area, mx, my) = (a1.abs(), mx1 * a1.signum(), my1 * a1.signum());
        }
        if with_corner {
            let (p2, o2, _) =
                ref_profile_points(&corner.body, corner.face, corner.offset, &corner.widths, &corner.crush);
            let (a2, mx2, my2) = shoelace(&p2, o2);
            if !empty_area(a2, corner.widths.iter().sum()) {
                area += a2.abs();
                mx += mx2 * a2.signum();
                my += my2 * a2.signum();
            }
        }
        let (rx, ry) = if area > 0.0 {
            (mx / area, my / area)
        } else {
            (o1[0], o1[1])
        };
        let (px, py) = crush::damage_centroid(&vehicle(&main.body), &d);
        c.close("corner centroid x (m)", &inputs, px, rx, 1e-9, POSITION_FLOOR);
        c.close("corner centroid y (m)", &inputs, py, ry, 1e-9, POSITION_FLOOR);
    }
    c.finish();
}

#[test]
fn lever_arm_is_the_moment_of_the_unit_force() {
    let (mut g, mut c, n) = start("lever_arm", 0x5eed_0007, 20_000);
    for _ in 0..n {
        let r = [g.uniform(-3.5, 3.5), g.uniform(-1.5, 1.5)];
        let phi = g.uniform(-TAU, TAU);
        let k = g.uniform(0.8, 2.0);
        c.case();
        let inputs = || format!("r {r:?}, φ {phi:?}, k {k:?}");
        // The moment of a unit force along φ applied at r, clockwise
        // positive: r × f̂. 4.6c, ψ̇_s = −U_Δ h / k², makes h = −(r × f̂).
        let f = unit_vector(phi);
        let reference = -cross(r, f);
        let h = damage::lever_arm((r[0], r[1]), phi);
        // Floor: two products of size |r| cancel: rounding ~2e-16 |r|.
        let floor = 1e-13 * r[0].hypot(r[1]);
        c.close("h (4.5a)", &inputs, h, reference, 1e-9, floor);
        // And |h| is the distance from the mass centre to the force line
        // through r: |r − (r·f̂) f̂|.
        let along = dot(r, f);
        let foot = [r[0] - along * f[0], r[1] - along * f[1]];
        c.close(
            "|h| = distance to the force line",
            &inputs,
            h.abs(),
            foot[0].hypot(foot[1]),
            1e-9,
            floor,
        );
    }
    c.finish();
}

#[derive(Clone, Debug)]
struct ObliqueIn {
    profile: ProfileIn,
    /// PDOF in body axes (rad): where the force comes from.
    pdof: f64,
    /// A, B, G (N/m, N/m², N).
    stiffness: [f64; 3],
}

fn random_stiffness(g: &mut Gen) -> [f64; 3] {
    // In US units: A 20–600 lb/in, B 5–400 lb/in², G 0–6000 lb (or A²/2B).
    let a = g.uniform(20.0, 600.0);
    let b = g.uniform(5.0, 400.0);
    let gg = if g.chance(0.5) {
        a * a / (2.0 * b)
    } else {
        g.uniform(0.0, 6000.0)
    };
    [a * LBF / INCH, b * LBF / (INCH * INCH), gg * LBF]
}

/// Energy of a profile by exact piecewise-quadratic integration: the
/// density G + A c + B c²/2 per unit width is a quadratic in u over each
/// segment (c linear), so Simpson's rule on the segment is exact:
/// ∫ = w/6 (e(c0) + 4 e((c0 + c1)/2) + e(c1)).
fn ref_energy(s: [f64; 3], widths: &[f64], crush: &[f64]) -> f64 {
    let [a, b, g] = s;
    let e = |c: f64| g + a * c + 0.5 * b * c * c;
    let mut total = 0.0;
    for (j, &w) in widths.iter().enumerate() {
        let (c0, c1) = (crush[j], crush[j + 1]);
        total += w / 6.0 * (e(c0) + 4.0 * e(0.5 * (c0 + c1)) + e(c1));
    }
    total
}

/// The same energy by a plain composite trapezoid over the whole profile,
/// with `n` panels per segment and a Richardson step (exact for quadratics
/// up to rounding): (4 T(2n) − T(n)) / 3.
fn ref_energy_trapezoid(s: [f64; 3], widths: &[f64], crush: &[f64], n: usize) -> f64 {
    let [a, b, g] = s;
    let e = |c: f64| g + a * c + 0.5 * b * c * c;
    let trap = |panels: usize| -> f64 {
        let mut total = 0.0;
        for (j, &w) in widths.iter().enumerate() {
            let (c0, c1) = (crush[j], crush[j + 1]);
            let h = w / panels as f64;
            for i in 0..panels {
                let u0 = i as f64 / panels as f64;
                let u1 = (i + 1) as f64 / panels as f64;
                total += 0.5 * h * (e(c0 + (c1 - c0) * u0) + e(c0 + (c1 - c0) * u1));
            }
        }
        total
    };
    (4.0 * trap(2 * n) - trap(n)) / 3.0
}

#[test]
fn crush_energy_matches_quadrature() {
    let (mut g, mut c, n) = start("crush_energy", 0x5eed_0008, 15_000);
    for i in 0..n {
        let x = random_profile(&mut g);
        let s = random_stiffness(&mut g);
        c.case();
        let inputs = || format!("A, B, G {s:?}, {x:?}");
        let stiffness = Stiffness {
            A: s[0],
            B: s[1],
            G: s[2],
        };
        let prod = crush::crush_energy(
            stiffness,
            &CrushProfile::new(x.widths.clone(), x.crush.clone()).unwrap(),
        );
        // All terms are positive (A, B, G, c ≥ 0): no cancellation, pure
        // relative comparison.
        c.near(
            "E_c (3.2b) vs Simpson",
            &inputs,
            prod,
            ref_energy(s, &x.widths, &x.crush),
        );
        if i % 10 == 0 {
            let trap = ref_energy_trapezoid(s, &x.widths, &x.crush, 8);
            c.close("E_c (3.2b) vs trapezoid", &inputs, prod, trap, 1e-9, 0.0);
        }
        // 3.5: F_c' = L (A cos ξ_c + B C̄) along the face normal (ξ_c = 0):
        // the force of the linear model A + B c integrated over the width.
        let force_ref: f64 = x
            .widths
            .iter()
            .enumerate()
            .map(|(j, &w)| w * (s[0] + s[1] * 0.5 * (x.crush[j] + x.crush[j + 1])))
            .sum();
        c.near(
            "F_c' (3.5, ξ_c = 0)",
            &inputs,
            crush::crush_force(stiffness, &x.widths, &x.crush, 0.0),
            force_ref,
        );
    }
    c.finish();
}

/// A profile: (segment widths, crush depths), m.
type Profile = (Vec<f64>, Vec<f64>);

/// The oblique profile by explicit vector projection, in body axes: the
/// force comes from the PDOF, so it pushes along d̂ at PDOF + 180°; ê is d̂
/// turned −90° (= the clockwise tangent when the force is normal). The
/// crushed points P_j (body axes) give w_j' = (P_j − P_{j−1})·ê, and C_j'
/// is the distance along d̂ from the undamaged face line to P_j:
/// C_j / (d̂ · n̂_in). Returns Err(j) (1-based) at the first w_j' ≤ 0, or
/// Err(1) when the force does not push into the face. The third value says
/// whether some w_j' is too close to 0 to judge its sign.
fn ref_oblique(x: &ObliqueIn) -> (Result<Profile, usize>, bool) {
    let p = &x.profile;
    let (polygon, _, n_out) = ref_profile_points(&p.body, p.face, p.offset, &p.widths, &p.crush);
    // polygon = [first surface, last surface, P_n, …, P_0]
    let points: Vec<[f64; 2]> = polygon[2..].iter().rev().copied().collect();
    let d = unit_vector(x.pdof + PI);
    let e = unit_vector(x.pdof + PI - 90.0 * DEG);
    let inward = dot(d, [-n_out[0], -n_out[1]]);
    if inward <= 1e-9 {
        return (Err(1), false);
    }
    let mut widths = Vec::new();
    let mut ambiguous = false;
    for j in 1..points.len() {
        let step = [points[j][0] - points[j - 1][0], points[j][1] - points[j - 1][1]];
        let w = dot(step, e);
        let size = p.widths[j - 1] + (p.crush[j] - p.crush[j - 1]).abs();
        if w.abs() <= 1e-12 * size {
            ambiguous = true;
        }
        if w <= 0.0 {
            return (Err(j), ambiguous);
        }
        widths.push(w);
    }
    (Ok((widths, p.crush.iter().map(|&cj| cj / inward).collect())), ambiguous)
}

#[test]
fn oblique_conversion_matches_vector_projection() {
    let (mut g, mut c, n) = start("oblique", 0x5eed_0009, 15_000);
    let (mut ok, mut errors, mut ambiguous) = (0, 0, 0);
    for _ in 0..n {
        let profile = random_profile(&mut g);
        // ξ_c: 60 % within ±45° (the Coulomb range and a margin), 35 %
        // within ±85° (many refused: steep profiles), 5 % beyond 90°.
        let xi_c = if g.chance(0.05) {
            g.uniform(90.5, 179.0) * DEG * g.sign()
        } else if g.chance(0.63) {
            g.uniform(-45.0, 45.0) * DEG
        } else {
            g.uniform(-85.0, 85.0) * DEG
        };
        // The PDOF the force comes from: ξ_c = ξ_n − PDOF (2.4).
        let pdof = ref_normal(profile.face) - xi_c;
        let x = ObliqueIn {
            profile,
            pdof,
            stiffness: random_stiffness(&mut g),
        };
        let p = &x.profile;
        c.case();
        let inputs = || format!("ξ_c {xi_c:?}, {x:?}");
        let (reference, amb) = ref_oblique(&x);
        if amb {
            ambiguous += 1;
            continue;
        }
        let stiffness = Stiffness {
            A: x.stiffness[0],
            B: x.stiffness[1],
            G: x.stiffness[2],
        };
        let prod = crush::oblique_profile(&p.widths, &p.crush, xi_c);
        let prod_energy = crush::oblique_crush_energy(stiffness, &p.widths, &p.crush, xi_c);
        match (prod, reference) {
            (Ok(pp), Ok((rw, rc))) => {
                ok += 1;
                // Floors: w' = w cos ξ + (C0 − C1) sin ξ cancels terms of
                // size w + |ΔC| (≤ 3 m), and the projection here rounds on
                // body coordinates of ≤ 4 m: 1e-13 m.
                if pp.widths.len() != rw.len() || pp.crush.len() != rc.len() {
                    c.fail(format!("oblique profile lengths differ at {}", inputs()));
                }
                for (j, (&pw, &w)) in pp.widths.iter().zip(&rw).enumerate() {
                    c.close(&format!("w'_{} (3.2d)", j + 1), &inputs, pw, w, 1e-9, 1e-13);
                }
                for (j, (&pc, &cj)) in pp.crush.iter().zip(&rc).enumerate() {
                    c.close(&format!("C'_{j} (3.2c)"), &inputs, pc, cj, 1e-9, 1e-13);
                }
                // 3.2b over the projected profile (all terms positive).
                let e_ref = ref_energy(x.stiffness, &rw, &rc);
                match prod_energy {
                    Ok(e) => c.close("oblique E_c (3.2b–d)", &inputs, e, e_ref, 1e-9, 0.0),
                    Err(j) => c.fail(format!("oblique energy Err({j}), reference Ok at {}", inputs())),
                }
                // 3.3: C* = area / (L cos ξ_c): the crushed area over the
                // width normal to the crush direction.
                let (polygon, centre, _) = ref_profile_points(&p.body, p.face, p.offset, &p.widths, &p.crush);
                let area = shoelace(&polygon, centre).0.abs();
                let total: f64 = p.widths.iter().sum();
                let inward = xi_c.cos();
                c.close(
                    "C* (3.3)",
                    &inputs,
                    crush::mean_crush(&p.widths, &p.crush, xi_c),
                    area / (total * inward),
                    1e-9,
                    1e-14 * total / inward,
                );
                // 3.5: F_c' = L cos ξ_c (A + B C*).
                let c_star = area / (total * inward);
                c.close(
                    "F_c' (3.5)",
                    &inputs,
                    crush::crush_force(stiffness, &p.widths, &p.crush, xi_c),
                    total * inward * (x.stiffness[0] + x.stiffness[1] * c_star),
                    1e-9,
                    1e-14 * total * x.stiffness[1],
                );
            }
            (Err(pj), Err(rj)) => {
                errors += 1;
                if pj != rj {
                    c.fail(format!(
                        "oblique error segment: production {pj}, reference {rj} at {}",
                        inputs()
                    ));
                }
                if prod_energy != Err(rj) {
                    c.fail(format!(
                        "oblique energy: production {prod_energy:?}, reference Err({rj}) at {}",
                        inputs()
                    ));
                }
            }
            (Ok(_), Err(rj)) => c.fail(format!("production converts, reference Err({rj}) at {}", inputs())),
            (Err(pj), Ok(_)) => c.fail(format!("production Err({pj}), reference converts at {}", inputs())),
        }
        // CRASH3's factor min(1 + tan² α, cap) = min(1/cos² α, cap).
        let cap = [2.0, 3.0, 10.0][g.index(3)];
        let alpha = xi_c.clamp(-89.0 * DEG, 89.0 * DEG);
        c.near(
            "CRASH3 oblique factor",
            &inputs,
            crush::crash3_oblique_factor(alpha, cap),
            (1.0 / alpha.cos().powi(2)).min(cap),
        );
    }
    println!("oblique: {ok} converted, {errors} refused (both), {ambiguous} skipped (w' within 1e-12 of 0)");
    c.finish();
}

// ===========================================================================
// 8. Effective mass (4.5b) and the damage speed change (4.6a–d) by an
//    explicit impulse exchange between two rigid bodies in the plane.

#[derive(Clone, Copy, Debug)]
struct ImpulseIn {
    m: [f64; 2],
    k: [f64; 2],
    /// Crush centroids (m) and force directions φ = β + ξ_Δ (rad), body axes.
    r: [[f64; 2]; 2],
    phi: [f64; 2],
    /// E* (J), ε, approach yaw rates (rad/s).
    energy: f64,
    restitution: f64,
    yaw_o: [f64; 2],
}

#[test]
fn effective_mass_and_damage_speed_change_by_impulse() {
    let (mut g, mut c, n) = start("impulse", 0x5eed_000a, 20_000);
    for _ in 0..n {
        let mut pick = || (g.log_uniform(300.0, 40_000.0), g.uniform(0.8, 2.5));
        let ((m1, k1), (m2, k2)) = (pick(), pick());
        let x = ImpulseIn {
            m: [m1, m2],
            k: [k1, k2],
            r: [
                [g.uniform(-3.5, 3.5), g.uniform(-1.5, 1.5)],
                [g.uniform(-3.5, 3.5), g.uniform(-1.5, 1.5)],
            ],
            phi: [g.uniform(-PI, PI), g.uniform(-PI, PI)],
            energy: g.log_uniform(10.0, 2e6),
            restitution: if g.chance(0.1) { 0.0 } else { g.uniform(0.0, 0.9) },
            yaw_o: if g.chance(0.7) {
                [0.0, 0.0]
            } else {
                [g.uniform(-2.0, 2.0), g.uniform(-2.0, 2.0)]
            },
        };
        c.case();
        let inputs = || format!("{x:?}");
        let r_ratio = x.m[1] / x.m[0];
        // A unit impulse along f̂ at r changes the mass-centre velocity by
        // f̂/M and the yaw rate by (r × f̂)/(M k²); the contact point's
        // velocity along f̂ changes by 1/M + (ω × r)·f̂ with ω × r =
        // ω (−y, x): 1/M + (r × f̂)²/(M k²). The effective mass is its
        // inverse, γ M.
        let mut gamma_ref = [0.0; 2];
        let mut gamma = [0.0; 2];
        let mut h = [0.0; 2];
        let mut compliance = [0.0; 2]; // contact velocity per unit impulse
        for i in 0..2 {
            let f = unit_vector(x.phi[i]);
            let moment = cross(x.r[i], f);
            let dw = moment / (x.m[i] * x.k[i] * x.k[i]);
            let point = [-dw * x.r[i][1], dw * x.r[i][0]];
            compliance[i] = 1.0 / x.m[i] + dot(point, f);
            gamma_ref[i] = 1.0 / (x.m[i] * compliance[i]);
            h[i] = damage::lever_arm((x.r[i][0], x.r[i][1]), x.phi[i]);
            gamma[i] = damage::effective_mass_factor(h[i], x.k[i]);
            // γ ∈ (0, 1], no cancellation: relative only.
            c.near(&format!("γ{} (4.5b)", i + 1), &inputs, gamma[i], gamma_ref[i]);
        }
        // Plastic-plus-restitution exchange along the force line: the
        // closing speed of the contact points changes by Δż = P Σ compliance;
        // the energy E* = ½ P Δż (the equivalent energy of 4.3), so
        // P = √(2 E* / Σ compliance), ΔV_i = P / M_i.
        let sum = compliance[0] + compliance[1];
        let p = (2.0 * x.energy / sum).sqrt();
        let dv1 = damage::delta_v_from_energy(x.energy, x.m[0], r_ratio, gamma);
        c.close("U'_Δ1 (4.6a)", &inputs, dv1, p / x.m[0], 1e-9, 0.0);
        // 4.6b by symmetry: vehicle 2's own 4.6a, and U'_Δ1 / R.
        let dv2 = damage::delta_v_from_energy(x.energy, x.m[1], 1.0 / r_ratio, [gamma[1], gamma[0]]);
        c.close("U'_Δ2 (4.6a for vehicle 2)", &inputs, dv2, p / x.m[1], 1e-9, 0.0);
        c.near("U'_Δ2 = U'_Δ1 / R (4.6b)", &inputs, dv1 / r_ratio, p / x.m[1]);
        // CRASH3's form of 4.6a (the guide's identity), from production γ.
        let crash3 =
            (2.0 * x.energy * gamma[0] * gamma[1] * x.m[1] / (x.m[0] * (gamma[0] * x.m[0] + gamma[1] * x.m[1]))).sqrt();
        c.close("4.6a = CRASH3's form", &inputs, dv1, crash3, 1e-9, 0.0);
        // 4.6c: ψ̇_s = ψ̇_o + ΔV (r × f̂)/k² (the yaw change of the impulse M ΔV).
        for (i, &h_i) in h.iter().enumerate() {
            let dv = p / x.m[i];
            let moment = cross(x.r[i], unit_vector(x.phi[i]));
            let reference = x.yaw_o[i] + x.m[i] * dv * moment / (x.m[i] * x.k[i] * x.k[i]);
            let prod = damage::yaw_rate_from_damage(dv, h_i, x.k[i], x.yaw_o[i]);
            // Floor: a sum of ψ̇_o and a term of size ΔV |r| / k².
            let floor = 1e-13 * (x.yaw_o[i].abs() + dv * x.r[i][0].hypot(x.r[i][1]) / (x.k[i] * x.k[i]));
            c.close(&format!("ψ̇_s{} (4.6c)", i + 1), &inputs, prod, reference, 1e-9, floor);
        }
        // 4.3a / 4.6d: Δż = (1 + ε) ż_o, separation ε ż_o.
        let dz = p * sum;
        let e = x.restitution;
        c.near(
            "ż_o from damage (4.3a)",
            &inputs,
            damage::centroid_closing_from_damage(e, dv1, r_ratio, gamma),
            dz / (1.0 + e),
        );
        c.near(
            "U'_Δs (4.6d)",
            &inputs,
            damage::centroid_separation_from_damage(e, dv1, r_ratio, gamma),
            e * dz / (1.0 + e),
        );
    }
    c.finish();
}

#[test]
fn small_damage_formulas_by_their_definitions() {
    let (mut g, mut c, n) = start("damage_formulas", 0x5eed_000b, 10_000);
    for _ in 0..n {
        let crush_both = g.uniform(0.0, 1.5);
        let scrape = if g.chance(0.2) { 0.0 } else { g.uniform(0.0, 2.0) };
        let mu_v = g.uniform(0.0, 1.2);
        let z_c = if g.chance(0.05) { 0.0 } else { g.uniform(0.0, 2.0) };
        let e = g.uniform(0.0, 0.95);
        let recovery = g.uniform(0.0, 1.0);
        c.case();
        let inputs =
            || format!("C** {crush_both:?}, s_v {scrape:?}, μ_v {mu_v:?}, z_c {z_c:?}, ε {e:?}, c {recovery:?}");
        // 3.4: ε' = 0.358 (1 − C**/36.8 in), 0 beyond. Floor: the line
        // crosses zero at 36.8 in, where 1 − C/C_f cancels: 1e-15.
        let line = 0.358 * (1.0 - crush_both / (36.8 * INCH));
        c.close(
            "ε' (3.4)",
            &inputs,
            damage::restitution_from_crush(crush_both),
            if line > 0.0 { line } else { 0.0 },
            1e-9,
            1e-15,
        );
        // 3.4a: ε = √(2c − c²).
        c.near(
            "ε (3.4a)",
            &inputs,
            damage::restitution_from_recovery(recovery),
            (recovery * (2.0 - recovery)).sqrt(),
        );
        // 4.3b: R_s = 1 + z_s / z_c, z_s = s_v sin(arctan μ_v); 1 without crush.
        let reference = if z_c > 0.0 {
            1.0 + scrape * mu_v.atan().sin() / z_c
        } else {
            1.0
        };
        c.near(
            "R_s (4.3b)",
            &inputs,
            damage::scraping_factor(scrape, mu_v, z_c),
            reference,
        );
        // 4.3b rebound factors: (1 + ε)² and (1 + ε)² / (1 − ε²).
        c.near(
            "rebound, barrier",
            &inputs,
            damage::rebound_factor(e, ReboundFactor::Barrier),
            (1.0 + e).powi(2),
        );
        c.near(
            "rebound, full",
            &inputs,
            damage::rebound_factor(e, ReboundFactor::Full),
            (1.0 + e).powi(2) / (1.0 - e * e),
        );
        // 1.1 directly: U = √(U_e² + 2 θ μ g s).
        let (u_e, th, mu, s) = (
            g.uniform(0.0, 20.0),
            g.uniform(0.0, 1.0),
            g.uniform(0.1, 1.2),
            g.uniform(0.0, 80.0),
        );
        c.near(
            "slide speed (1.1)",
            &|| format!("U_e {u_e:?}, θ {th:?}, μ {mu:?}, s {s:?}"),
            spin::slide_speed(u_e, th, mu, s),
            (u_e * u_e + 2.0 * th * mu * G * s).sqrt(),
        );
    }
    // 1.4's lever arm: 0.5 (a + b) or √(ab).
    let (a, b) = (g.uniform(0.7, 2.0), g.uniform(0.7, 2.2));
    let lever_inputs = || format!("a {a:?}, b {b:?}");
    c.near(
        "λ = 0.5 (a + b)",
        &lever_inputs,
        spin::lever_arm(LeverArm::Mean, a, b),
        0.5 * (a + b),
    );
    c.near(
        "λ = √(ab)",
        &lever_inputs,
        spin::lever_arm(LeverArm::Geometric, a, b),
        (a * b).sqrt(),
    );
    // 2.5 by the harmonic barrier motion it assumes: a spring of
    // stiffness B L stops the mass M from U_Δ; ½ M U_Δ² = ½ (B L) x², so
    // the peak force (B L) x = U_Δ √(B L M).
    let (dv, bb, l, m) = (
        g.uniform(0.0, 30.0),
        g.uniform(3e4, 3e6),
        g.uniform(0.1, 2.5),
        g.log_uniform(300.0, 40_000.0),
    );
    let spring = bb * l;
    let x_max = (m * dv * dv / spring).sqrt();
    c.near(
        "F (2.5)",
        &|| format!("U_Δ {dv:?}, B {bb:?}, L {l:?}, M {m:?}"),
        momentum::peak_force(dv, bb, l, m),
        spring * x_max,
    );
    c.finish();
}
