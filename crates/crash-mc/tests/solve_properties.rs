//! The bounded Levenberg–Marquardt of `crash refine` (`crash_mc::solve`)
//! on problems whose answers are known from outside the code: the standard
//! test functions of Moré, Garbow & Hillstrom (ACM TOMS 7 (1981) 17) from
//! random starts, bounded problems whose optimum lies on a bound, and random
//! convex quadratics whose constrained minimiser is built to satisfy the
//! Karush–Kuhn–Tucker conditions (so it is the minimiser, inside or on the
//! bounds). Failing seeds are kept in `solve_properties.proptest-regressions`.

use crash_mc::solve::{solve, LeastSquares, SolveOptions};
use proptest::prelude::*;

const FREE: f64 = f64::INFINITY;

/// Residuals and an analytic Jacobian from two closures.
struct Problem<R, J> {
    r: R,
    j: J,
}

impl<R: FnMut(&[f64]) -> Vec<f64>, J: FnMut(&[f64]) -> Vec<Vec<f64>>> LeastSquares for Problem<R, J> {
    fn residuals(&mut self, x: &[f64]) -> Option<Vec<f64>> {
        Some((self.r)(x))
    }
    fn jacobian(&mut self, x: &[f64]) -> Vec<Vec<f64>> {
        (self.j)(x)
    }
}

/// A problem of plain functions.
type Fixed = Problem<fn(&[f64]) -> Vec<f64>, fn(&[f64]) -> Vec<Vec<f64>>>;

fn rosenbrock() -> Fixed {
    // MGH problem 1: r = (10 (x2 − x1²), 1 − x1), minimum Φ = 0 at (1, 1).
    Problem {
        r: |x: &[f64]| vec![10.0 * (x[1] - x[0] * x[0]), 1.0 - x[0]],
        j: |x: &[f64]| vec![vec![-20.0 * x[0], 10.0], vec![-1.0, 0.0]],
    }
}

fn powell() -> Fixed {
    // MGH problem 13, Powell singular: Φ = 0 at the origin, where J is singular.
    const S5: f64 = 2.236_067_977_499_79; // √5
    const S10: f64 = 3.162_277_660_168_379_5; // √10
    Problem {
        r: |x: &[f64]| {
            let (s5, s10) = (S5, S10);
            vec![
                x[0] + 10.0 * x[1],
                s5 * (x[2] - x[3]),
                (x[1] - 2.0 * x[2]).powi(2),
                s10 * (x[0] - x[3]).powi(2),
            ]
        },
        j: |x: &[f64]| {
            let (s5, s10) = (S5, S10);
            vec![
                vec![1.0, 10.0, 0.0, 0.0],
                vec![0.0, 0.0, s5, -s5],
                vec![0.0, 2.0 * (x[1] - 2.0 * x[2]), -4.0 * (x[1] - 2.0 * x[2]), 0.0],
                vec![2.0 * s10 * (x[0] - x[3]), 0.0, 0.0, -2.0 * s10 * (x[0] - x[3])],
            ]
        },
    }
}

/// Solve the n×n system M z = b by Gaussian elimination with partial
/// pivoting (the test's own, plain).
fn gauss(mut m: Vec<Vec<f64>>, mut b: Vec<f64>) -> Vec<f64> {
    let n = b.len();
    for col in 0..n {
        let p = (col..n)
            .max_by(|&i, &j| m[i][col].abs().total_cmp(&m[j][col].abs()))
            .unwrap();
        m.swap(col, p);
        b.swap(col, p);
        for row in col + 1..n {
            let f = m[row][col] / m[col][col];
            let pivot = m[col].clone();
            for (a, p) in m[row][col..].iter_mut().zip(&pivot[col..]) {
                *a -= f * p;
            }
            b[row] -= f * b[col];
        }
    }
    let mut z = vec![0.0; n];
    for i in (0..n).rev() {
        let s: f64 = (i + 1..n).map(|k| m[i][k] * z[k]).sum();
        z[i] = (b[i] - s) / m[i][i];
    }
    z
}

#[test]
fn rosenbrock_and_powell_from_the_standard_starts() {
    // MGH: Rosenbrock from (−1.2, 1), Φ(start) = 24.2; Powell from
    // (3, −1, 0, 1), Φ(start) = 215.
    let s = solve(
        &mut rosenbrock(),
        &[-1.2, 1.0],
        &[-FREE; 2],
        &[FREE; 2],
        &SolveOptions::default(),
    )
    .unwrap();
    assert!((s.cost_before - 24.2).abs() < 1e-12);
    assert!(s.converged && s.cost < 1e-16, "{s:?}");
    // Φ < 1e-16 puts x1 within 1e-8 of 1; x2 = x1² to the stopping rule.
    assert!((s.x[0] - 1.0).abs() < 1e-6 && (s.x[1] - 1.0).abs() < 1e-6, "{:?}", s.x);
    let s = solve(
        &mut powell(),
        &[3.0, -1.0, 0.0, 1.0],
        &[-FREE; 4],
        &[FREE; 4],
        &SolveOptions::default(),
    )
    .unwrap();
    assert!((s.cost_before - 215.0).abs() < 1e-9);
    assert!(s.cost < 1e-10, "{s:?}");
}

#[test]
fn bounded_rosenbrock_with_the_optimum_on_a_lower_bound() {
    // x1 ≥ 1.5: Φ = 100 (x2 − x1²)² + (1 − x1)² is smallest on x1 = 1.5 at
    // x2 = 2.25, Φ = 0.25; there ∂Φ/∂x1 = −2 (1 − x1) = +1 > 0 pushes out.
    let (lo, hi) = ([1.5, -FREE], [FREE, FREE]);
    let s = solve(&mut rosenbrock(), &[3.0, 0.0], &lo, &hi, &SolveOptions::default()).unwrap();
    assert!(s.converged);
    assert!((s.x[0] - 1.5).abs() < 1e-12, "{s:?}");
    assert!((s.x[1] - 2.25).abs() < 1e-6, "{s:?}");
    assert!((s.cost - 0.25).abs() < 1e-9);
    assert!(s.pinned(0, &lo, &hi) && !s.pinned(1, &lo, &hi));
}

/// Where each unknown of a built quadratic's minimiser sits.
#[derive(Clone, Copy, Debug)]
enum Sits {
    Inside,
    AtLower,
    AtUpper,
}

fn sits() -> impl Strategy<Value = Sits> {
    prop_oneof![Just(Sits::Inside), Just(Sits::AtLower), Just(Sits::AtUpper)]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    /// Rosenbrock from random starts in [−2, 2]²: the one minimum (1, 1).
    #[test]
    fn rosenbrock_from_random_starts(x0 in -2.0..2.0f64, y0 in -2.0..2.0f64) {
        let s = solve(&mut rosenbrock(), &[x0, y0], &[-FREE; 2], &[FREE; 2], &SolveOptions::default()).unwrap();
        prop_assert!(s.cost < 1e-12, "Φ {} at {:?}", s.cost, s.x);
        prop_assert!((s.x[0] - 1.0).abs() < 1e-5 && (s.x[1] - 1.0).abs() < 1e-5, "{:?}", s.x);
    }

    /// Powell singular from random starts: Φ to 1e-8, never up.
    #[test]
    fn powell_from_random_starts(x0 in prop::array::uniform4(-3.0..3.0f64)) {
        let s = solve(&mut powell(), &x0, &[-FREE; 4], &[FREE; 4], &SolveOptions::default()).unwrap();
        prop_assert!(s.cost <= s.cost_before);
        prop_assert!(s.cost < 1e-8, "Φ {} at {:?} from {x0:?}", s.cost, s.x);
    }

    /// A random convex quadratic r(x) = A (x − c), A (n + extra) × n of full
    /// rank, in a random box, its minimiser x* built first: each unknown
    /// inside, on its lower or on its upper bound, with the gradient
    /// g = AᵀA (x* − c) zero on the free ones and pointing out of the box on
    /// the bound ones (KKT; convex, so x* is the minimiser), c = x* − (AᵀA)⁻¹ g.
    /// The columns of A are scaled by 10^(−2…2) (unknowns of very
    /// different sizes, as refine's are).
    #[test]
    fn convex_quadratic_with_a_known_minimiser_in_or_on_the_box(
        n in 1usize..=4,
        extra in 0usize..=2,
        entries in prop::collection::vec(-0.4..0.4f64, 24),
        diagonal in prop::collection::vec(1.0..3.0f64, 4),
        centre in prop::collection::vec(-5.0..5.0f64, 4),
        width in prop::collection::vec(0.5..4.0f64, 4),
        place in prop::collection::vec(0.05..0.95f64, 4),
        pull in prop::collection::vec(0.1..3.0f64, 4),
        where_ in prop::collection::vec(sits(), 4),
        scale in prop::collection::vec(-2.0..2.0f64, 4),
        start in prop::collection::vec(prop_oneof![Just(0.0), Just(1.0), 0.0..1.0f64, -1.0..2.0f64], 4),
    ) {
        let m = n + extra;
        let a: Vec<Vec<f64>> = (0..m)
            .map(|i| (0..n).map(|j| (entries[i * 4 + j] + if i == j { diagonal[j] } else { 0.0 }) * 10f64.powf(scale[j])).collect())
            .collect();
        let lo: Vec<f64> = (0..n).map(|j| centre[j] - 0.5 * width[j]).collect();
        let hi: Vec<f64> = (0..n).map(|j| centre[j] + 0.5 * width[j]).collect();
        let mut x_star = vec![0.0; n];
        let mut g = vec![0.0; n];
        for j in 0..n {
            match where_[j] {
                Sits::Inside => x_star[j] = lo[j] + place[j] * (hi[j] - lo[j]),
                Sits::AtLower => {
                    x_star[j] = lo[j];
                    g[j] = pull[j];
                }
                Sits::AtUpper => {
                    x_star[j] = hi[j];
                    g[j] = -pull[j];
                }
            }
        }
        let h: Vec<Vec<f64>> = (0..n)
            .map(|i| (0..n).map(|j| (0..m).map(|k| a[k][i] * a[k][j]).sum()).collect())
            .collect();
        let shift = gauss(h, g.clone());
        let c: Vec<f64> = (0..n).map(|j| x_star[j] - shift[j]).collect();
        let phi = |x: &[f64]| -> f64 {
            (0..m).map(|k| (0..n).map(|j| a[k][j] * (x[j] - c[j])).sum::<f64>().powi(2)).sum()
        };
        let (a_r, c_r, a_j) = (a.clone(), c.clone(), a.clone());
        let mut problem = Problem {
            r: move |x: &[f64]| (0..m).map(|k| (0..n).map(|j| a_r[k][j] * (x[j] - c_r[j])).sum()).collect(),
            j: move |_: &[f64]| a_j.clone(),
        };
        // Starts inside, on either bound, or outside the box (projected in).
        let x0: Vec<f64> = (0..n).map(|j| lo[j] + start[j] * (hi[j] - lo[j])).collect();
        let s = solve(&mut problem, &x0, &lo, &hi, &SolveOptions::default()).unwrap();
        prop_assert!(s.converged, "{s:?}");
        for j in 0..n {
            prop_assert!(s.x[j] >= lo[j] && s.x[j] <= hi[j], "x{j} {} outside [{}, {}]", s.x[j], lo[j], hi[j]);
            // In the residuals' own measure: column j of A is 10^scale_j, so
            // an unknown that moves r little is found to less. The stopping
            // rule is on Φ, not on x: it stops when a step lowers Φ by less
            // than 1e-10 (1 + Φ), and the Φ check below allows an excess of
            // 1e-9 (1 + Φ*), which leaves |Δx| in that measure up to about
            // √1e-9 ≈ 3e-5 (seed 2fd82ec4…: 1.8e-5 off with Φ 5e-10 above
            // its minimum). Hence 1e-4, not 1e-5.
            let measure = 10f64.powf(scale[j]);
            prop_assert!((s.x[j] - x_star[j]).abs() * measure < 1e-4 * (1.0 + measure * x_star[j].abs()), "x{j} {} vs {} ({:?})", s.x[j], x_star[j], where_[j]);
            let on_bound = !matches!(where_[j], Sits::Inside);
            prop_assert_eq!(s.pinned(j, &lo, &hi), on_bound, "x{} pinned? {:?}", j, where_[j]);
        }
        let best = phi(&x_star);
        prop_assert!((s.cost - best).abs() <= 1e-9 * (1.0 + best), "Φ {} vs {best}", s.cost);
    }
}
