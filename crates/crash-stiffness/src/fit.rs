//! A and B by least squares from a user's own barrier tests.
//!
//! ## Model
//!
//! Campbell's line V = V_o + (dV/dC)·C with G = A²/(2B) (eq. 3.1). Its A, B,
//! G are per unit width and belong to the structure, while V_o and dV/dC
//! scale with √(w/M); so the fit is made in the two structural parameters
//!
//! b0 = √(2G) = A/√B  and  b1 = √B   (A = b0 b1, B = b1², G = ½ b0²),
//!
//! which are V_o √(M/w) and (dV/dC) √(M/w): tests of different masses and
//! widths share them.
//!
//! ## What is fitted
//!
//! For test i (mass M_i, speed V_i, its own profile of width w_i with mean
//! crush C̄_i and mean square crush C²‾_i), the crush energy of 3.2b with
//! (A, B, G = A²/2B) is E_i = ½ w_i (b0² + 2 b0 b1 C̄_i + b1² C²‾_i). The
//! model speed is the speed whose kinetic energy that is:
//!
//! V̂_i = √(2 E_i / M_i) = √(w_i/M_i) · √(b0² + 2 b0 b1 C̄_i + b1² C²‾_i),
//!
//! and the fit minimises Σ (V_i − V̂_i)², the test speeds' residuals. For
//! uniform profiles and one M/w this is exactly the ordinary regression of V
//! on C (V̂ = V_o + (dV/dC) C); for any profile V̂_i = V_o,i + (dV/dC)_i C_e,i
//! with C_e,i the profile's energy-equivalent uniform crush, reported.
//! Residuals in speed (not energy) keep the high-speed tests from dominating
//! and are what a barrier plot shows.
//!
//! The minimum is found by Gauss–Newton with Levenberg–Marquardt damping
//! from the linear regression on the mean crush. If the best fit would need
//! V_o < 0 (A < 0, no physical meaning), the fit is constrained to V_o = 0
//! (A = G = 0; B alone, in closed form) and says so. R² = 1 − SS_res/SS_tot
//! over the test speeds.

use crash_core::case::Stiffness;

use crate::derive::profile_moments;

/// One barrier test for the fit (SI).
#[derive(Clone, Debug, PartialEq)]
pub struct FitTest {
    /// A name for reports ("test 3", a test number).
    pub label: String,
    /// M (kg).
    pub mass: f64,
    /// V, impact speed (m/s).
    pub speed: f64,
    /// Widths of the profile's segments (m); they sum to the test width w.
    pub segment_widths: Vec<f64>,
    /// Crush depths at the segment ends (m), one more than the segments.
    pub crush: Vec<f64>,
}

/// Why a fit could not be made.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum FitError {
    /// Fewer than two tests.
    #[error("needs at least 2 usable tests at different crush, found {0}")]
    TooFewTests(usize),
    /// A test that is not a barrier test.
    #[error("{label}: {rule}")]
    InvalidTest {
        /// The test's label.
        label: String,
        /// What is wrong.
        rule: String,
    },
    /// The tests cannot separate the intercept from the slope.
    #[error("the tests do not determine both intercept and slope (their crush profiles are all alike); add tests at other speeds")]
    Degenerate,
    /// The iteration did not settle.
    #[error("the least-squares iteration did not converge")]
    NoConvergence,
}

/// A fitted test: what the line gives for it.
#[derive(Clone, Debug, PartialEq)]
pub struct FitResidual {
    pub label: String,
    /// M (kg).
    pub mass: f64,
    /// w, the test's width (m).
    pub width: f64,
    /// V (m/s), the test's speed.
    pub speed: f64,
    /// C_e, the uniform crush with the same energy as the test's profile
    /// under the fitted coefficients (m).
    pub equivalent_crush: f64,
    /// V̂ (m/s), the speed the fit gives for the test's profile.
    pub predicted: f64,
    /// V − V̂ (m/s).
    pub residual: f64,
}

/// The fitted line and coefficients.
#[derive(Clone, Debug, PartialEq)]
pub struct Fit {
    /// A, B, G per unit width (N/m, N/m², N), G = A²/(2B).
    pub stiffness: Stiffness,
    /// V_o at the tests' mean M/w (m/s).
    pub intercept: f64,
    /// dV/dC at the tests' mean M/w (1/s).
    pub slope: f64,
    /// The mean M/w of the tests (kg/m), where `intercept` and `slope` hold.
    pub mass_per_width: f64,
    pub residuals: Vec<FitResidual>,
    /// √(SS_res / n) (m/s).
    pub rms_residual: f64,
    /// 1 − SS_res / SS_tot over the test speeds (1 when all speeds are equal and fitted).
    pub r_squared: f64,
    /// True when the unconstrained optimum had V_o < 0 and V_o = 0 was imposed.
    pub intercept_constrained: bool,
    /// Gauss–Newton iterations taken.
    pub iterations: usize,
}

/// Per test: √(w/M), C̄, C²‾, V.
struct Prepared {
    k: f64,
    mean: f64,
    mean_square: f64,
    speed: f64,
}

/// V̂ and its derivatives with respect to b0, b1.
fn model(p: &Prepared, b0: f64, b1: f64) -> (f64, f64, f64) {
    let q = (b0 * b0 + 2.0 * b0 * b1 * p.mean + b1 * b1 * p.mean_square).max(0.0);
    let root = q.sqrt();
    if root == 0.0 {
        return (0.0, p.k, p.k * p.mean_square.sqrt());
    }
    (
        p.k * root,
        p.k * (b0 + b1 * p.mean) / root,
        p.k * (b0 * p.mean + b1 * p.mean_square) / root,
    )
}

fn sum_squares(prep: &[Prepared], b0: f64, b1: f64) -> f64 {
    prep.iter().map(|p| (p.speed - model(p, b0, b1).0).powi(2)).sum()
}

/// Check one test and reduce it to what the fit needs.
fn prepare(t: &FitTest) -> Result<Prepared, FitError> {
    let bad = |rule: &str| FitError::InvalidTest {
        label: t.label.clone(),
        rule: rule.to_string(),
    };
    let finite = |xs: &[f64]| xs.iter().all(|x| x.is_finite());
    if !(t.mass.is_finite() && t.mass > 0.0) {
        return Err(bad("mass must be > 0"));
    }
    if !(t.speed.is_finite() && t.speed > 0.0) {
        return Err(bad("speed must be > 0"));
    }
    if t.crush.len() < 2 || t.segment_widths.len() + 1 != t.crush.len() {
        return Err(bad("needs 2 or more crush points and one fewer segment widths"));
    }
    if !finite(&t.crush) || t.crush.iter().any(|c| *c < 0.0) {
        return Err(bad("crush depths must be ≥ 0"));
    }
    if !finite(&t.segment_widths) || t.segment_widths.iter().any(|w| *w <= 0.0) {
        return Err(bad("segment widths must be > 0"));
    }
    let m = profile_moments(&t.segment_widths, &t.crush);
    if m.mean_square <= 0.0 {
        return Err(bad("has no crush"));
    }
    Ok(Prepared {
        k: (m.width / t.mass).sqrt(),
        mean: m.mean,
        mean_square: m.mean_square,
        speed: t.speed,
    })
}

/// Fit A and B (G = A²/2B) to barrier tests by least squares in speed.
///
/// Formula: minimise Σ (V_i − √(w_i/M_i) √(b0² + 2 b0 b1 C̄_i + b1² C²‾_i))²;
/// A = b0 b1, B = b1², G = ½ b0² (module documentation).
/// Units: SI in, SI out.
/// Reference: Fonda, CRASH Revisited, eqs. 3.1 and 3.2b (Campbell's line).
pub fn fit(tests: &[FitTest]) -> Result<Fit, FitError> {
    let prep: Vec<Prepared> = tests.iter().map(prepare).collect::<Result<_, _>>()?;
    let n = prep.len();
    if n < 2 {
        return Err(FitError::TooFewTests(n));
    }

    // Start: linear regression of V/k = b0 + b1 C̄ (exact for uniform profiles).
    let (b0_start, b1_start) = linear_start(&prep)?;
    let (mut b0, mut b1) = (b0_start.max(0.0), b1_start);
    if b1 <= 0.0 || !b1.is_finite() {
        // A negative or flat slope: crush does not grow with speed.
        b1 = prep.iter().map(|p| p.speed / p.k / p.mean_square.sqrt()).sum::<f64>() / n as f64;
        b0 = 0.0;
    }
    let scale = prep.iter().map(|p| p.speed / p.k).fold(0.0, f64::max);
    let mut lambda = 1e-3;
    let mut ss = sum_squares(&prep, b0, b1);
    let mut iterations = 0;
    let mut converged = false;
    while iterations < 500 {
        iterations += 1;
        // Normal equations J^T J δ = J^T r.
        let (mut jj00, mut jj01, mut jj11, mut jr0, mut jr1) = (0.0, 0.0, 0.0, 0.0, 0.0);
        for p in &prep {
            let (v, d0, d1) = model(p, b0, b1);
            let r = p.speed - v;
            jj00 += d0 * d0;
            jj01 += d0 * d1;
            jj11 += d1 * d1;
            jr0 += d0 * r;
            jr1 += d1 * r;
        }
        let mut improved = false;
        for _ in 0..60 {
            let (a00, a11) = (jj00 * (1.0 + lambda), jj11 * (1.0 + lambda));
            let det = a00 * a11 - jj01 * jj01;
            if !(det.is_finite() && det.abs() > 0.0) {
                lambda *= 10.0;
                continue;
            }
            let d0 = (jr0 * a11 - jr1 * jj01) / det;
            let d1 = (a00 * jr1 - jj01 * jr0) / det;
            let (n0, n1) = (b0 + d0, b1 + d1);
            let trial = sum_squares(&prep, n0, n1);
            if trial <= ss {
                let step = d0.abs().max(d1.abs());
                let small = step <= 1e-13 * scale.max(b0.abs()).max(b1.abs());
                b0 = n0;
                b1 = n1;
                let gain = ss - trial;
                ss = trial;
                lambda = (lambda / 10.0).max(1e-12);
                improved = true;
                if small || gain <= 1e-30 * scale * scale {
                    converged = true;
                }
                break;
            }
            lambda *= 10.0;
        }
        if !improved {
            // No descent possible: at the minimum to machine precision.
            converged = true;
        }
        if converged {
            break;
        }
    }
    if !converged {
        return Err(FitError::NoConvergence);
    }

    let mut constrained = false;
    if b0 < 0.0 {
        // V_o ≥ 0: the optimum on the boundary, b0 = 0, V̂ = k b1 √(C²‾), linear in b1.
        constrained = true;
        b0 = 0.0;
        let num: f64 = prep.iter().map(|p| p.speed * p.k * p.mean_square.sqrt()).sum();
        let den: f64 = prep.iter().map(|p| p.k * p.k * p.mean_square).sum();
        b1 = num / den;
    }
    if !(b1 > 0.0 && b1.is_finite() && b0.is_finite()) {
        return Err(FitError::Degenerate);
    }

    let mass_per_width = tests
        .iter()
        .map(|t| t.mass / t.segment_widths.iter().sum::<f64>())
        .sum::<f64>()
        / n as f64;
    finish(tests, &prep, b0, b1, constrained, iterations, mass_per_width)
}

/// Fit B (and with it A, G) to barrier tests with the intercept held:
/// V_o = `intercept` (m/s, ≥ 0) at the tests' mean M/w, i.e. b0 = V_o √(M/w)
/// fixed and b1 alone fitted by least squares in speed (as [`fit`], one
/// parameter). `intercept_constrained` is false: the intercept is given.
///
/// Formula: minimise Σ (V_i − √(w_i/M_i) √(b0² + 2 b0 b1 C̄_i + b1² C²‾_i))² over b1.
/// Units: SI in, SI out.
/// Reference: Fonda, CRASH Revisited, eqs. 3.1 and 3.2b (Campbell's line).
pub fn fit_with_intercept(tests: &[FitTest], intercept: f64) -> Result<Fit, FitError> {
    let prep: Vec<Prepared> = tests.iter().map(prepare).collect::<Result<_, _>>()?;
    let n = prep.len();
    if n < 1 {
        return Err(FitError::TooFewTests(n));
    }
    if !(intercept.is_finite() && intercept >= 0.0) {
        return Err(FitError::InvalidTest {
            label: "intercept".into(),
            rule: "V_o must be ≥ 0".into(),
        });
    }
    let mass_per_width = tests
        .iter()
        .map(|t| t.mass / t.segment_widths.iter().sum::<f64>())
        .sum::<f64>()
        / n as f64;
    let root = mass_per_width.sqrt();
    let b0 = intercept * root;
    // Start from b0 = 0's closed form, then Gauss–Newton in b1 with halving.
    let num: f64 = prep.iter().map(|p| p.speed * p.k * p.mean_square.sqrt()).sum();
    let den: f64 = prep.iter().map(|p| p.k * p.k * p.mean_square).sum();
    let mut b1 = (num / den).max(1e-9);
    let mut ss = sum_squares(&prep, b0, b1);
    let mut iterations = 0;
    while iterations < 200 {
        iterations += 1;
        let (mut jj, mut jr) = (0.0, 0.0);
        for p in &prep {
            let (v, _, d1) = model(p, b0, b1);
            jj += d1 * d1;
            jr += d1 * (p.speed - v);
        }
        if jj <= 0.0 {
            break;
        }
        let mut step = jr / jj;
        let mut improved = false;
        for _ in 0..60 {
            let trial_b1 = b1 + step;
            if trial_b1 > 0.0 {
                let trial = sum_squares(&prep, b0, trial_b1);
                if trial <= ss {
                    b1 = trial_b1;
                    ss = trial;
                    improved = true;
                    break;
                }
            }
            step *= 0.5;
        }
        if !improved || step.abs() <= 1e-13 * b1 {
            break;
        }
    }
    if !(b1 > 0.0 && b1.is_finite()) {
        return Err(FitError::Degenerate);
    }
    finish(tests, &prep, b0, b1, false, iterations, mass_per_width)
}

/// The [`Fit`] of coefficients b0, b1: residuals, R², the line at the mean M/w.
fn finish(
    tests: &[FitTest],
    prep: &[Prepared],
    b0: f64,
    b1: f64,
    constrained: bool,
    iterations: usize,
    mass_per_width: f64,
) -> Result<Fit, FitError> {
    let n = prep.len();
    let residuals: Vec<FitResidual> = tests
        .iter()
        .zip(prep)
        .map(|(t, p)| {
            let v = model(p, b0, b1).0;
            let q = b0 * b0 + 2.0 * b0 * b1 * p.mean + b1 * b1 * p.mean_square;
            FitResidual {
                label: t.label.clone(),
                mass: t.mass,
                width: t.segment_widths.iter().sum(),
                speed: t.speed,
                equivalent_crush: (q.max(0.0).sqrt() - b0) / b1,
                predicted: v,
                residual: t.speed - v,
            }
        })
        .collect();
    let ss_res: f64 = residuals.iter().map(|r| r.residual * r.residual).sum();
    let mean_v = prep.iter().map(|p| p.speed).sum::<f64>() / n as f64;
    let ss_tot: f64 = prep.iter().map(|p| (p.speed - mean_v).powi(2)).sum();
    let r_squared = if ss_tot > 0.0 {
        1.0 - ss_res / ss_tot
    } else if ss_res <= 1e-24 * mean_v * mean_v {
        1.0
    } else {
        0.0
    };
    let root = mass_per_width.sqrt();
    Ok(Fit {
        stiffness: Stiffness {
            A: b0 * b1,
            B: b1 * b1,
            G: 0.5 * b0 * b0,
        },
        intercept: b0 / root,
        slope: b1 / root,
        mass_per_width,
        residuals,
        rms_residual: (ss_res / n as f64).sqrt(),
        r_squared,
        intercept_constrained: constrained,
        iterations,
    })
}

/// Ordinary least squares of V/k on C̄: the start (exact for uniform profiles).
fn linear_start(prep: &[Prepared]) -> Result<(f64, f64), FitError> {
    let n = prep.len() as f64;
    // Regress on the root mean square crush too when the means coincide.
    let xs: Vec<f64> = prep.iter().map(|p| p.mean).collect();
    let ys: Vec<f64> = prep.iter().map(|p| p.speed / p.k).collect();
    let mx = xs.iter().sum::<f64>() / n;
    let my = ys.iter().sum::<f64>() / n;
    let sxx: f64 = xs.iter().map(|x| (x - mx).powi(2)).sum();
    let sxy: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    if sxx <= 1e-12 * mx * mx {
        return Err(FitError::Degenerate);
    }
    let b1 = sxy / sxx;
    Ok((my - b1 * mx, b1))
}

#[cfg(test)]
#[allow(non_snake_case)]
mod tests {
    use super::*;
    use crash_core::crush::crush_energy;
    use crash_core::units::{INCH, KMH, MPH};

    /// The speed at which a profile's crush energy (3.2b) is the kinetic energy.
    fn speed_for(s: Stiffness, mass: f64, widths: &[f64], crush: &[f64]) -> f64 {
        (2.0 * crush_energy(
            s,
            &crash_core::case::CrushProfile::new(widths.to_vec(), crush.to_vec()).unwrap(),
        ) / mass)
            .sqrt()
    }

    /// A profile of a given shape scaled so that its energy under `s`
    /// equals ½ M V² (inverting 3.2b for the scale by bisection).
    fn profile_for_speed(s: Stiffness, mass: f64, widths: &[f64], shape: &[f64], speed: f64) -> Vec<f64> {
        let (mut lo, mut hi) = (0.0, 10.0);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            let c: Vec<f64> = shape.iter().map(|x| x * mid).collect();
            if speed_for(s, mass, widths, &c) < speed {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        shape.iter().map(|x| x * 0.5 * (lo + hi)).collect()
    }

    fn truth() -> Stiffness {
        // A 302 lb/in, B 47 lb/in² in SI, G = A²/2B.
        let A = crash_core::stiffness::us::a(302.0);
        let B = crash_core::stiffness::us::b(47.0);
        Stiffness {
            A,
            B,
            G: A * A / (2.0 * B),
        }
    }

    fn synthetic(shapes: &[(&[f64], f64, f64)]) -> Vec<FitTest> {
        // (shape, mass kg, speed km/h), 1.6 m wide.
        shapes
            .iter()
            .enumerate()
            .map(|(i, (shape, mass, v))| {
                let n = shape.len() - 1;
                let widths = vec![1.6 / n as f64; n];
                let crush = profile_for_speed(truth(), *mass, &widths, shape, v * KMH);
                FitTest {
                    label: format!("test {}", i + 1),
                    mass: *mass,
                    speed: v * KMH,
                    segment_widths: widths,
                    crush,
                }
            })
            .collect()
    }

    /// Uniform profiles of one 1500 kg vehicle at 32, 48 and 56 km/h.
    fn uniform_one_mass() -> Vec<FitTest> {
        synthetic(&[
            (&[1.0, 1.0], 1500.0, 32.0),
            (&[1.0, 1.0], 1500.0, 48.0),
            (&[1.0, 1.0], 1500.0, 56.0),
        ])
    }

    fn close(x: f64, y: f64, rel: f64) -> bool {
        (x - y).abs() <= rel * y.abs()
    }

    #[test]
    fn uniform_profiles_one_mass_recover_a_and_b() {
        let tests = uniform_one_mass();
        let f = fit(&tests).unwrap();
        let t = truth();
        assert!(close(f.stiffness.A, t.A, 1e-6), "{} vs {}", f.stiffness.A, t.A);
        assert!(close(f.stiffness.B, t.B, 1e-6));
        assert!(close(f.stiffness.G, t.G, 1e-6));
        assert!(f.r_squared > 1.0 - 1e-9);
        assert!(!f.intercept_constrained);
        // The line at M/w: V_o = A/√(B M/w)… i.e. (A/B)·(dV/dC).
        assert!(close(f.intercept / f.slope, t.A / t.B, 1e-6));
        for r in &f.residuals {
            assert!(r.residual.abs() < 1e-9, "{}", r.residual);
        }
    }

    #[test]
    fn a_held_intercept_is_kept_and_moves_b() {
        let tests = uniform_one_mass();
        let free = fit(&tests).unwrap();
        // Held at the free fit's own V_o: the same line.
        let same = fit_with_intercept(&tests, free.intercept).unwrap();
        assert!(close(same.stiffness.B, free.stiffness.B, 1e-6));
        assert!(close(same.intercept, free.intercept, 1e-12));
        // Held lower: V_o is what was asked, the line steeper (B larger).
        let low = fit_with_intercept(&tests, 0.5 * free.intercept).unwrap();
        assert!(close(low.intercept, 0.5 * free.intercept, 1e-12));
        assert!(low.stiffness.B > free.stiffness.B);
        assert!(close(
            low.stiffness.G,
            0.5 * low.stiffness.A.powi(2) / low.stiffness.B,
            1e-9
        ));
        assert!(fit_with_intercept(&tests, -1.0).is_err());
    }

    #[test]
    fn non_uniform_profiles_several_masses_recover_a_and_b() {
        let tests = synthetic(&[
            (&[0.6, 0.9, 1.0, 1.0, 0.8, 0.5], 1300.0, 40.0),
            (&[0.7, 1.0, 1.0, 0.9], 1500.0, 48.0),
            (&[1.0, 0.4], 1750.0, 56.0),
            (&[0.2, 0.8, 1.0, 1.0, 0.9, 0.7], 1500.0, 64.0),
            (&[1.0, 1.0], 1600.0, 24.0),
        ]);
        let f = fit(&tests).unwrap();
        let t = truth();
        assert!(close(f.stiffness.A, t.A, 1e-6), "{} vs {}", f.stiffness.A, t.A);
        assert!(close(f.stiffness.B, t.B, 1e-6), "{} vs {}", f.stiffness.B, t.B);
        assert!(close(f.stiffness.G, t.G, 1e-6));
        assert!(f.rms_residual < 1e-9);
        // Each test's own energy is reproduced by the fitted coefficients.
        for (test, r) in tests.iter().zip(&f.residuals) {
            let e = crush_energy(
                f.stiffness,
                &crash_core::case::CrushProfile::new(test.segment_widths.clone(), test.crush.clone()).unwrap(),
            );
            assert!(close(e, 0.5 * test.mass * test.speed * test.speed, 1e-9), "{}", r.label);
        }
    }

    #[test]
    fn two_tests_fit_exactly() {
        let tests = synthetic(&[(&[0.8, 1.0, 0.7], 1400.0, 35.0), (&[0.8, 1.0, 0.7], 1400.0, 56.0)]);
        let f = fit(&tests).unwrap();
        assert!(close(f.stiffness.A, truth().A, 1e-6));
        assert!(close(f.stiffness.B, truth().B, 1e-6));
    }

    #[test]
    fn noisy_tests_give_sensible_results() {
        // Eight tests, 24–64 km/h, with ±4 % crush errors of a fixed pattern:
        // A and B within 15 %, R² high, residuals of a few km/h at most.
        let noise = [0.03, -0.04, 0.02, -0.01, 0.04, -0.03, 0.01, -0.02];
        let speeds = [24.0, 30.0, 36.0, 42.0, 48.0, 54.0, 60.0, 64.0];
        let mut tests = Vec::new();
        for (i, (v, e)) in speeds.iter().zip(noise).enumerate() {
            let mut t = synthetic(&[(&[0.7, 0.9, 1.0, 1.0, 0.9, 0.6], 1450.0 + 20.0 * i as f64, *v)]).remove(0);
            t.label = format!("test {}", i + 1);
            for c in &mut t.crush {
                *c *= 1.0 + e;
            }
            tests.push(t);
        }
        let f = fit(&tests).unwrap();
        let t = truth();
        assert!(close(f.stiffness.A, t.A, 0.15), "A {} vs {}", f.stiffness.A, t.A);
        assert!(close(f.stiffness.B, t.B, 0.15), "B {} vs {}", f.stiffness.B, t.B);
        assert!(f.r_squared > 0.98, "{}", f.r_squared);
        assert!(f.rms_residual < 2.0 * KMH, "{}", f.rms_residual);
        let sum: f64 = f.residuals.iter().map(|r| r.residual).sum();
        assert!(sum.abs() < 1.0 * KMH);
        // The fitted line through (C_e, V) at equal M/w is straight: V̂ = V_o + s C_e.
        let r0 = &f.residuals[0];
        let k_ratio = (r0.width / r0.mass).sqrt() / (1.0 / f.mass_per_width).sqrt();
        let line = (f.intercept + f.slope * r0.equivalent_crush) * k_ratio;
        assert!(close(line, r0.predicted, 1e-9));
    }

    #[test]
    fn a_negative_intercept_is_constrained_to_zero() {
        // Crush proportional to speed squared over the origin: V = √(B w/M)·C
        // with A = G = 0, plus tests that tilt the line below the origin.
        let mk = |v_mph: f64, c_in: f64| FitTest {
            label: format!("{v_mph} mph"),
            mass: 1500.0,
            speed: v_mph * MPH,
            segment_widths: vec![1.6],
            crush: vec![c_in * INCH, c_in * INCH],
        };
        let tests = vec![mk(20.0, 18.0), mk(30.0, 24.0), mk(40.0, 30.0)];
        let f = fit(&tests).unwrap();
        assert!(f.intercept_constrained);
        assert!(f.stiffness.A.abs() < 1e-9 && f.stiffness.G.abs() < 1e-9);
        assert!(f.stiffness.B > 0.0);
    }

    #[test]
    fn refusals() {
        let one = synthetic(&[(&[1.0, 1.0], 1500.0, 48.0)]);
        assert_eq!(fit(&one).unwrap_err(), FitError::TooFewTests(1));
        let same = synthetic(&[(&[1.0, 1.0], 1500.0, 48.0), (&[1.0, 1.0], 1500.0, 48.0)]);
        assert_eq!(fit(&same).unwrap_err(), FitError::Degenerate);
        let mut bad = synthetic(&[(&[1.0, 1.0], 1500.0, 48.0), (&[1.0, 1.0], 1500.0, 56.0)]);
        bad[1].mass = -1.0;
        assert_eq!(fit(&bad).unwrap_err().to_string(), "test 2: mass must be > 0");
    }
}
