//! The little linear algebra the refinement needs: a dense symmetric
//! positive-definite solve (Cholesky) for systems of a few dozen unknowns,
//! and the symmetric eigen-decomposition (cyclic Jacobi) of the verdict.
//! Both are checked over random matrices of known spectrum (proptest).

/// Solve A x = b for a symmetric positive-definite A (row-major, n × n).
/// `None` when A is not positive definite.
pub(crate) fn cholesky_solve(a: &[f64], b: &[f64]) -> Option<Vec<f64>> {
    let n = b.len();
    debug_assert_eq!(a.len(), n * n);
    // A = L Lᵀ, L lower triangular.
    let mut l = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..=i {
            let mut s = a[i * n + j];
            for k in 0..j {
                s -= l[i * n + k] * l[j * n + k];
            }
            if i == j {
                if s <= 0.0 || !s.is_finite() {
                    return None;
                }
                l[i * n + i] = s.sqrt();
            } else {
                l[i * n + j] = s / l[j * n + j];
            }
        }
    }
    // L y = b, then Lᵀ x = y.
    let mut y = vec![0.0; n];
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= l[i * n + k] * y[k];
        }
        y[i] = s / l[i * n + i];
    }
    let mut x = vec![0.0; n];
    for i in (0..n).rev() {
        let mut s = y[i];
        for k in i + 1..n {
            s -= l[k * n + i] * x[k];
        }
        x[i] = s / l[i * n + i];
    }
    Some(x)
}

/// Eigen-decomposition of a symmetric matrix (row-major, n × n) by cyclic
/// Jacobi rotations: the eigenvalues and the eigenvectors (`vectors[k]` the
/// k-th, unit length), unsorted. For the few-dozen-row matrices of the
/// verdict; converges quadratically.
/// Reference: G. H. Golub, C. F. Van Loan, Matrix Computations (4th ed.,
/// 2013), § 8.5 (the cyclic Jacobi method).
pub(crate) fn symmetric_eigen(a: &[f64], n: usize) -> (Vec<f64>, Vec<Vec<f64>>) {
    debug_assert_eq!(a.len(), n * n);
    let mut m = a.to_vec();
    let mut v = vec![0.0; n * n];
    for i in 0..n {
        v[i * n + i] = 1.0;
    }
    let norm: f64 = m.iter().map(|x| x * x).sum::<f64>().sqrt();
    for _sweep in 0..100 {
        let off: f64 = (0..n)
            .flat_map(|i| (0..n).filter(move |&j| j != i).map(move |j| (i, j)))
            .map(|(i, j)| m[i * n + j] * m[i * n + j])
            .sum::<f64>()
            .sqrt();
        if off <= 1e-15 * norm || off == 0.0 {
            break;
        }
        for p in 0..n {
            for q in p + 1..n {
                let apq = m[p * n + q];
                if apq == 0.0 {
                    continue;
                }
                let (app, aqq) = (m[p * n + p], m[q * n + q]);
                let theta = (aqq - app) / (2.0 * apq);
                let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                let t = if theta == 0.0 { 1.0 } else { t };
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                for k in 0..n {
                    let (mkp, mkq) = (m[k * n + p], m[k * n + q]);
                    m[k * n + p] = c * mkp - s * mkq;
                    m[k * n + q] = s * mkp + c * mkq;
                }
                for k in 0..n {
                    let (mpk, mqk) = (m[p * n + k], m[q * n + k]);
                    m[p * n + k] = c * mpk - s * mqk;
                    m[q * n + k] = s * mpk + c * mqk;
                }
                for k in 0..n {
                    let (vkp, vkq) = (v[k * n + p], v[k * n + q]);
                    v[k * n + p] = c * vkp - s * vkq;
                    v[k * n + q] = s * vkp + c * vkq;
                }
            }
        }
    }
    let values = (0..n).map(|i| m[i * n + i]).collect();
    let vectors = (0..n).map(|k| (0..n).map(|i| v[i * n + k]).collect()).collect();
    (values, vectors)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn solves_a_small_system() {
        // [[4, 2], [2, 3]] x = [2, 1] → x = [0.5, 0] (by hand: det 8;
        // x1 = (2·3 − 2·1)/8 = 0.5, x2 = (4·1 − 2·2)/8 = 0).
        let x = cholesky_solve(&[4.0, 2.0, 2.0, 3.0], &[2.0, 1.0]).unwrap();
        assert_relative_eq!(x[0], 0.5, epsilon = 1e-15);
        assert_relative_eq!(x[1], 0.0, epsilon = 1e-15);
        assert!(cholesky_solve(&[1.0, 2.0, 2.0, 1.0], &[1.0, 1.0]).is_none());
    }

    #[test]
    fn eigen_of_a_small_matrix() {
        // [[2, 1], [1, 2]]: eigenvalues 1 and 3, vectors (1, −1)/√2, (1, 1)/√2;
        // [[4, 1, 0], [1, 3, 1], [0, 1, 2]] rebuilt from its decomposition.
        let (l, v) = symmetric_eigen(&[2.0, 1.0, 1.0, 2.0], 2);
        let mut l2 = l.clone();
        l2.sort_by(f64::total_cmp);
        assert_relative_eq!(l2[0], 1.0, epsilon = 1e-12);
        assert_relative_eq!(l2[1], 3.0, epsilon = 1e-12);
        for (lk, vk) in l.iter().zip(&v) {
            assert_relative_eq!(2.0 * vk[0] + vk[1], lk * vk[0], epsilon = 1e-12);
        }
        let a = [4.0, 1.0, 0.0, 1.0, 3.0, 1.0, 0.0, 1.0, 2.0];
        let (l, v) = symmetric_eigen(&a, 3);
        for i in 0..3 {
            for j in 0..3 {
                let r: f64 = (0..3).map(|k| l[k] * v[k][i] * v[k][j]).sum();
                assert_relative_eq!(r, a[i * 3 + j], epsilon = 1e-12);
            }
        }
    }

    // ---- over random inputs (proptest) ----
    //
    // A matrix with a chosen spectrum, A = Q Λ Qᵀ with Q a product of
    // random plane rotations (orthogonal by construction, written here
    // separately from the solver's own rotations), so that the true
    // eigenvalues are known: distinct, repeated, zero (rank-deficient,
    // as the verdict's covariance of pair rows often is), negative, and
    // spread over many orders of magnitude.

    use proptest::prelude::*;

    fn rotations(n: usize, angles: &[(usize, usize, f64)]) -> Vec<f64> {
        let mut q = vec![0.0; n * n];
        for i in 0..n {
            q[i * n + i] = 1.0;
        }
        for &(i, j, t) in angles {
            let (i, j) = (i % n, j % n);
            if i == j {
                continue;
            }
            let (c, s) = (t.cos(), t.sin());
            for k in 0..n {
                let (a, b) = (q[k * n + i], q[k * n + j]);
                q[k * n + i] = c * a - s * b;
                q[k * n + j] = s * a + c * b;
            }
        }
        q
    }

    fn with_spectrum(q: &[f64], lambda: &[f64]) -> Vec<f64> {
        let n = lambda.len();
        let mut a = vec![0.0; n * n];
        for i in 0..n {
            for j in 0..n {
                a[i * n + j] = (0..n).map(|k| q[i * n + k] * lambda[k] * q[j * n + k]).sum();
            }
        }
        // Exactly symmetric, as the verdict's covariances are built.
        for i in 0..n {
            for j in 0..i {
                a[j * n + i] = a[i * n + j];
            }
        }
        a
    }

    /// Eigenvalues: from a few kinds of spectrum, scaled by 10^e.
    fn spectrum() -> impl Strategy<Value = Vec<f64>> {
        (1usize..=12, -6i32..=6, 0u8..4).prop_flat_map(|(n, e, kind)| {
            let scale = 10f64.powi(e);
            prop::collection::vec(-1.0f64..1.0, n).prop_map(move |u| {
                u.iter()
                    .enumerate()
                    .map(|(k, &x)| {
                        scale
                            * match kind {
                                0 => x,              // any sign
                                1 => x.abs() + 1e-3, // positive definite
                                2 => {
                                    if k % 3 == 0 {
                                        0.0
                                    } else {
                                        x.abs()
                                    }
                                } // rank-deficient
                                _ => {
                                    if k % 2 == 0 {
                                        0.5
                                    } else {
                                        x
                                    }
                                } // repeated values
                            }
                    })
                    .collect()
            })
        })
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(400))]

        #[test]
        fn eigen_recovers_a_known_spectrum(
            lambda in spectrum(),
            angles in prop::collection::vec((0usize..12, 0usize..12, -3.2f64..3.2), 0..40),
        ) {
            let n = lambda.len();
            let a = with_spectrum(&rotations(n, &angles), &lambda);
            let (values, vectors) = symmetric_eigen(&a, n);
            let big = lambda.iter().fold(0.0f64, |m, x| m.max(x.abs())).max(f64::MIN_POSITIVE);
            // The eigenvalues, sorted, are the chosen ones.
            let (mut got, mut want) = (values.clone(), lambda.clone());
            got.sort_by(f64::total_cmp);
            want.sort_by(f64::total_cmp);
            for (g, w) in got.iter().zip(&want) {
                prop_assert!((g - w).abs() <= 1e-12 * big * n as f64, "eigenvalue {g} for {w} (n {n})");
            }
            // The vectors are orthonormal and rebuild A.
            for k in 0..n {
                for l in 0..n {
                    let dot: f64 = (0..n).map(|i| vectors[k][i] * vectors[l][i]).sum();
                    let want = if k == l { 1.0 } else { 0.0 };
                    prop_assert!((dot - want).abs() <= 1e-12 * n as f64, "v{k}·v{l} = {dot}");
                }
            }
            for i in 0..n {
                for j in 0..n {
                    let r: f64 = (0..n).map(|k| values[k] * vectors[k][i] * vectors[k][j]).sum();
                    prop_assert!((r - a[i * n + j]).abs() <= 1e-12 * big * n as f64, "A[{i}][{j}] {} rebuilt as {r}", a[i * n + j]);
                }
            }
        }

        #[test]
        fn cholesky_solves_positive_definite_systems_and_refuses_the_rest(
            lambda in spectrum(),
            angles in prop::collection::vec((0usize..12, 0usize..12, -3.2f64..3.2), 0..40),
            b in prop::collection::vec(-10.0f64..10.0, 12),
        ) {
            let n = lambda.len();
            let a = with_spectrum(&rotations(n, &angles), &lambda);
            let b = &b[..n];
            let least = lambda.iter().fold(f64::INFINITY, |m, x| m.min(*x));
            let big = lambda.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            match cholesky_solve(&a, b) {
                Some(x) => {
                    // A x = b, to the conditioning of A.
                    prop_assert!(least > 0.0 || least.abs() <= 1e-12 * big, "solved an indefinite A (λ_min {least})");
                    let cond = big / least.max(f64::MIN_POSITIVE);
                    if cond < 1e8 {
                        for i in 0..n {
                            let r: f64 = (0..n).map(|j| a[i * n + j] * x[j]).sum();
                            prop_assert!((r - b[i]).abs() <= 1e-13 * cond * (1.0 + b[i].abs()) * n as f64, "row {i}: {r} for {}", b[i]);
                        }
                    }
                }
                // Refused only when A is not (numerically) positive definite.
                None => prop_assert!(least <= 1e-10 * big, "refused a positive-definite A (λ_min {least}, λ_max {big})"),
            }
        }
    }
}
