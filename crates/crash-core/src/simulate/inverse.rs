//! The inverse of the run-out simulation: the separation state (U_s, ν_s,
//! ψ̇_s) that brings a vehicle from its separation pose to a surveyed rest
//! position and heading. Three unknowns, three measurements (X, Y, ψ at
//! rest): a small Levenberg–Marquardt on forward differences.

use super::{simulate_end, Body, End, Ground, Options, SimulateError, State, Tyres};
use crate::scene::Pose;
use crate::units::G;

/// The settings of the inverse solution.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InverseOptions {
    /// The simulation's own settings.
    pub simulation: Options,
    /// Accept when the residual norm is below this (m; the heading error
    /// counts as k × error). Default 1 mm.
    pub tolerance: f64,
    /// Give up after this many Levenberg–Marquardt rounds per start.
    /// Default 200 (a long run-out that ends rolling straight has a
    /// narrow curved valley: measured up to 250 rounds from near the answer).
    pub max_rounds: u32,
}

impl Default for InverseOptions {
    fn default() -> InverseOptions {
        InverseOptions {
            simulation: Options::default(),
            tolerance: 1e-3,
            max_rounds: 200,
        }
    }
}

/// The separation state found, with the simulated end and the residual.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InverseSolution {
    /// U_s (m/s).
    pub speed: f64,
    /// ν_s, direction of travel at separation (rad).
    pub course: f64,
    /// ψ̇_s (rad/s).
    pub yaw_rate: f64,
    /// The run-out simulated from it.
    pub end: End,
    /// Distance from the simulated to the surveyed rest position (m).
    pub residual_distance: f64,
    /// Simulated − surveyed rest heading (rad, full turns kept).
    pub residual_heading: f64,
    /// ∂(X, Y, ψ)_rest / ∂(U_s, ν_s, ψ̇_s) at the solution (rows X, Y, ψ),
    /// for the solution's sensitivity to the survey.
    pub jacobian: [[f64; 3]; 3],
    /// Levenberg–Marquardt rounds.
    pub rounds: u32,
    /// True when the residual norm fell below the tolerance.
    pub converged: bool,
}

impl InverseSolution {
    /// Standard deviations of (U_s, ν_s, ψ̇_s) from those of the survey
    /// (position σ_p on each of X and Y, heading σ_ψ), linearised.
    ///
    /// Formula: Σ_p = J⁻¹ diag(σ_p², σ_p², σ_ψ²) J⁻ᵀ; returns √ of its diagonal.
    /// Units: σ_p in m, σ_ψ in rad; returns (m/s, rad, rad/s), `None` when
    /// J is singular.
    /// Reference: first-order propagation of the survey's error.
    pub fn uncertainty(&self, sigma_position: f64, sigma_heading: f64) -> Option<[f64; 3]> {
        let inv = inverse3(&self.jacobian)?;
        let var = [sigma_position.powi(2), sigma_position.powi(2), sigma_heading.powi(2)];
        Some(std::array::from_fn(|i| {
            (0..3).map(|j| inv[i][j] * inv[i][j] * var[j]).sum::<f64>().sqrt()
        }))
    }

    /// The survey's errors as they move (U_s, ν_s, ψ̇_s): column j is the
    /// move of the solution for one sd of survey measurement j (the rest
    /// X, Y, ψ), so that Σ_p = C Cᵀ keeps the correlations that
    /// [`InverseSolution::uncertainty`] (√ of its diagonal) drops.
    ///
    /// Formula: C = J⁻¹ diag(σ_p, σ_p, σ_ψ).
    /// Units: σ_p in m, σ_ψ in rad; rows (m/s, rad, rad/s); `None` when J
    /// is singular.
    /// Reference: first-order propagation of the survey's error.
    pub fn survey_columns(&self, sigma_position: f64, sigma_heading: f64) -> Option<[[f64; 3]; 3]> {
        let inv = inverse3(&self.jacobian)?;
        let sd = [sigma_position, sigma_position, sigma_heading];
        Some(std::array::from_fn(|i| std::array::from_fn(|j| inv[i][j] * sd[j])))
    }
}

/// Why no separation state was found.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum InverseError {
    /// The simulation's inputs are not allowed.
    Simulate(SimulateError),
    /// The rest position is the separation position and the heading the
    /// same: nothing to find.
    NoMotion,
}

impl std::fmt::Display for InverseError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            InverseError::Simulate(e) => write!(f, "{e}"),
            InverseError::NoMotion => write!(f, "the rest pose is the separation pose: no run-out to fit"),
        }
    }
}

/// Solve a 3×3 linear system by Cramer's rule.
fn solve3(a: &[[f64; 3]; 3], b: &[f64; 3]) -> Option<[f64; 3]> {
    let det = |m: &[[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(a);
    if !d.is_finite() || d.abs() < 1e-300 {
        return None;
    }
    Some(std::array::from_fn(|k| {
        let mut m = *a;
        for (row, bi) in m.iter_mut().zip(b) {
            row[k] = *bi;
        }
        det(&m) / d
    }))
}

fn inverse3(a: &[[f64; 3]; 3]) -> Option<[[f64; 3]; 3]> {
    let cols: [[f64; 3]; 3] = [
        solve3(a, &[1.0, 0.0, 0.0])?,
        solve3(a, &[0.0, 1.0, 0.0])?,
        solve3(a, &[0.0, 0.0, 1.0])?,
    ];
    Some(std::array::from_fn(|i| std::array::from_fn(|j| cols[j][i])))
}

/// How far either way of the chord's course the further starts aim (rad):
/// the course at separation of a curved run-out is off its chord by up
/// to about a right angle, 0.6 rad leaves each start within reach of one.
const COURSE_OFFSET: f64 = 0.6;

/// The relative step of the forward-difference Jacobian.
const FD_STEP: f64 = 1e-4;

/// The residual of the unknowns and the run-out it simulated.
type Residual<'a> = dyn Fn(&[f64; 3]) -> Result<([f64; 3], End), InverseError> + 'a;

/// One Levenberg–Marquardt fit: the unknowns, the residual and its end.
struct Fit {
    x: [f64; 3],
    f: [f64; 3],
    end: End,
    cost: f64,
    jac: [[f64; 3]; 3],
    rounds: u32,
}

/// Levenberg–Marquardt on three unknowns with a forward-difference
/// Jacobian: (JᵀJ + λ diag JᵀJ) δ = −Jᵀ f, λ ÷ 3 on success, × 4 on failure;
/// x[0] (a speed) kept > 0.
fn levenberg_marquardt(residual: &Residual<'_>, x0: [f64; 3], max_rounds: u32, tol2: f64) -> Result<Fit, InverseError> {
    let norm2 = |f: &[f64; 3]| f.iter().map(|v| v * v).sum::<f64>();
    let mut x = x0;
    let (mut f, mut end) = residual(&x)?;
    let mut cost = norm2(&f);
    let mut lambda = 1e-3;
    let mut rounds = 0;
    let mut jac = [[0.0; 3]; 3];
    while rounds < max_rounds {
        rounds += 1;
        // Forward differences of 1e-4 relative: the error-controlled
        // integration is smooth far below that (its step decisions move
        // the rest pose by ~1e-7 m), and a 1e-3 step was measured to slow
        // the convergence on long run-outs tenfold (curvature).
        let hs = [FD_STEP * x[0].abs().max(1.0), FD_STEP, FD_STEP * x[2].abs().max(1.0)];
        for (j, h) in hs.iter().enumerate() {
            let mut xp = x;
            xp[j] += h;
            let (fp, _) = residual(&xp)?;
            for i in 0..3 {
                jac[i][j] = (fp[i] - f[i]) / h;
            }
        }
        if cost <= tol2 {
            break;
        }
        let jtj: [[f64; 3]; 3] =
            std::array::from_fn(|i| std::array::from_fn(|j| (0..3).map(|r| jac[r][i] * jac[r][j]).sum()));
        let jtf: [f64; 3] = std::array::from_fn(|i| (0..3).map(|r| jac[r][i] * f[r]).sum());
        let mut improved = false;
        for _ in 0..12 {
            let mut a = jtj;
            for (i, row) in a.iter_mut().enumerate() {
                row[i] += lambda * jtj[i][i].max(1e-12);
            }
            let Some(delta) = solve3(&a, &jtf.map(|v| -v)) else {
                lambda *= 4.0;
                continue;
            };
            let mut xn: [f64; 3] = std::array::from_fn(|i| x[i] + delta[i]);
            if xn[0] <= 0.0 {
                xn[0] = 0.5 * x[0];
            }
            let (fn_, en) = residual(&xn)?;
            let cn = norm2(&fn_);
            if cn < cost {
                (x, f, end, cost) = (xn, fn_, en, cn);
                lambda = (lambda / 3.0).max(1e-9);
                improved = true;
                break;
            }
            lambda *= 4.0;
        }
        if !improved {
            break;
        }
    }
    Ok(Fit {
        x,
        f,
        end,
        cost,
        jac,
        rounds,
    })
}

/// Find the separation state that brings the vehicle from `start` to `rest`.
///
/// Formula: unknowns p = (U_s, ν_s, ψ̇_s); residual
/// f(p) = (X_end − X_rest, Y_end − Y_rest, k (ψ_end − ψ_rest)) from
/// [`super::simulate_end`] at `State::at_separation(start, p)`; the
/// Levenberg–Marquardt step (JᵀJ + λ diag JᵀJ) δ = −Jᵀ f with J by forward
/// differences, λ divided by 3 on a step that lowers |f|, multiplied by 4
/// otherwise; U_s kept > 0. Without a `guess`, up to nine starts, one per
/// drag factor D ∈ {μ, (D_e + μ)/2, D_e}, D_e = θ̄ μ + (1 − θ̄) f_r the
/// endwise drag, and course ν ∈ {ν_c, ν_c − 0.6, ν_c + 0.6}, ν_c the course
/// from start to rest: U = √(2 D g d), ψ̇ = Δψ U / d (d the straight
/// distance, Δψ the rotation; the spin analysis's α1 = 2, T = 2d/U); the
/// first fit within the tolerance, else the best, is kept. `converged`
/// says which: a fit that is not within the tolerance is returned with
/// `converged` false and its residual, never as a solution.
/// Units: SI; the headings keep full turns, so a rotation of 410° is
/// asked for as 410°.
/// Reference: Levenberg (1944), Marquardt (1963); the forward model is
/// [`super::simulate`].
pub fn solve_separation(
    body: &Body,
    tyres: &Tyres,
    ground: &Ground,
    start: Pose,
    rest: Pose,
    guess: Option<(f64, f64, f64)>,
    options: &InverseOptions,
) -> Result<InverseSolution, InverseError> {
    let d = start.at.distance(rest.at);
    let turn = rest.heading - start.heading;
    if d < 1e-6 && turn.abs() < 1e-9 {
        return Err(InverseError::NoMotion);
    }
    let k = body.yaw_radius();
    let sim = &options.simulation;
    let residual = |p: &[f64; 3]| -> Result<([f64; 3], End), InverseError> {
        let state = State::at_separation(start, p[0], p[1], p[2]);
        let end = simulate_end(body, tyres, ground, state, sim).map_err(InverseError::Simulate)?;
        let r = end.rest;
        Ok(([r.x - rest.at.x, r.y - rest.at.y, k * (r.heading - rest.heading)], end))
    };
    let tol2 = options.tolerance * options.tolerance;
    // Starts: the given guess, else one per drag factor from the endwise
    // (θ̄ μ + (1 − θ̄) f_r) to the broadside μ; the best fit is kept.
    let starts: Vec<[f64; 3]> = match guess {
        Some(g) => vec![[g.0, g.1, g.2]],
        None => {
            let theta = tyres.braking.iter().sum::<f64>() / 4.0;
            let endwise = theta * ground.friction + (1.0 - theta) * tyres.rolling_resistance;
            let course = crate::scene::course(start.at, rest.at).unwrap_or(start.heading);
            let drags = [ground.friction, 0.5 * (endwise + ground.friction), endwise];
            // The straight course first; then, for a path that curves (the
            // course at separation differs from the chord's), the chord's
            // course turned either way by COURSE_OFFSET.
            [0.0, -COURSE_OFFSET, COURSE_OFFSET]
                .iter()
                .flat_map(|offset| drags.iter().map(move |drag| (*offset, *drag)))
                .filter(|(_, drag)| *drag > 0.0)
                .map(|(offset, drag)| {
                    let u = (2.0 * drag * G * d).sqrt().max(1.0);
                    [u, course + offset, if d > 0.0 { turn * u / d } else { turn }]
                })
                .collect()
        }
    };
    let mut best: Option<Fit> = None;
    for x0 in starts {
        let fit = levenberg_marquardt(&residual, x0, options.max_rounds, tol2)?;
        let better = best.as_ref().is_none_or(|b| fit.cost < b.cost);
        if better {
            best = Some(fit);
        }
        if best.as_ref().is_some_and(|b| b.cost <= tol2) {
            break;
        }
    }
    let Some(Fit {
        x,
        f,
        end,
        cost,
        mut jac,
        rounds,
    }) = best
    else {
        return Err(InverseError::NoMotion);
    };
    let p = (x[0], x[1], x[2]);
    // Convert the ψ row back to radians: the residual held k ψ.
    for v in &mut jac[2] {
        *v /= k;
    }
    Ok(InverseSolution {
        speed: p.0,
        course: p.1,
        yaw_rate: p.2,
        end,
        residual_distance: f[0].hypot(f[1]),
        residual_heading: f[2] / k,
        jacobian: jac,
        rounds,
        converged: cost <= tol2,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cramer_solves_a_known_system() {
        // x + y + z = 6, 2y + 5z = −4, 2x + 5y − z = 27: (5, 3, −2).
        let a = [[1.0, 1.0, 1.0], [0.0, 2.0, 5.0], [2.0, 5.0, -1.0]];
        let x = solve3(&a, &[6.0, -4.0, 27.0]).unwrap();
        for (v, e) in x.iter().zip([5.0, 3.0, -2.0]) {
            assert!((v - e).abs() < 1e-12);
        }
        let inv = inverse3(&a).unwrap();
        // A A⁻¹ = I.
        for (i, row) in a.iter().enumerate() {
            let product: [f64; 3] = std::array::from_fn(|j| row.iter().zip(&inv).map(|(r, col)| r * col[j]).sum());
            for (j, e) in product.iter().enumerate() {
                assert!((e - if i == j { 1.0 } else { 0.0 }).abs() < 1e-12);
            }
        }
    }
}
