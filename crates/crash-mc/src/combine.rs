//! Combined best estimates of the paired quantities (issue 15): each line
//! of evidence — the site branch (eqs. 1–2) and the damage branch
//! (eqs. 3–5) — weighted by its total variance.
//!
//! For each pair with both halves, with a = site value and b = damage value:
//!
//! - V_a = σ_model,a² + σ_inputs,a², V_b likewise: the branch's calibrated
//!   model error (`crash_core::agreement`, `[options.model_error]`, sources
//!   in `docs/validation.md`) and the first-order spread its value takes from
//!   the case's uncertain inputs, √Σ_i (∂a/∂x_i · sd_i)² (central
//!   differences of [`STEP`] sd, as the sensitivities);
//! - C = Σ_i ∂a/∂x_i ∂b/∂x_i sd_i², the covariance the two take from inputs
//!   they share (masses, courses, separation velocities in 5.1); the model
//!   errors are independent;
//! - the minimum-variance combination (the best linear unbiased estimate of
//!   two correlated estimates of one quantity):
//!   w = (V_b − C)/(V_a + V_b − 2C) clamped to [0, 1],
//!   x̂ = w a + (1 − w) b, V = w² V_a + (1 − w)² V_b + 2 w (1 − w) C.
//!
//! Angles are combined through their wrapped difference (x̂ = a + (1 − w)
//! (b − a)). A case without uncertain inputs has σ_inputs = 0: only the model
//! errors weigh, and [`Combination::inputs_exact`] says so.
//! Reference: A. C. Aitken, "On least squares and linear combination of
//! observations", Proc. R. Soc. Edinburgh 55 (1935) 42 (the generalised
//! least-squares weights); for two estimates, e.g. Bar-Shalom & Campo,
//! IEEE Trans. AES 22 (1986) 803.

use crate::inputs::Inputs;
use crate::sensitivity::{difference, Evaluator, STEP};
use crate::Error;
use crash_core::agreement::{pair_values, PairKind, PAIR_COUNT};
use crash_core::case::Case;
use crash_core::reconstruct::Reconstruction;
use crash_core::units::{LengthKind, UnitSystem};
use serde::Serialize;

/// The combined estimate of one paired quantity (SI).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Combined {
    pub kind: PairKind,
    /// 0 or 1; `None` for a quantity of the whole impact.
    pub vehicle: Option<usize>,
    /// Plain name, e.g. "impact speed, vehicle 1".
    pub quantity: String,
    pub site: f64,
    /// Total sd of the site value: model and inputs.
    pub site_sd: f64,
    pub damage: f64,
    pub damage_sd: f64,
    /// Correlation of the two from shared inputs, in [−1, 1].
    pub correlation: f64,
    /// Weight of the site value, in [0, 1].
    pub site_weight: f64,
    /// x̂, the combined estimate.
    pub value: f64,
    /// Its sd.
    pub sd: f64,
}

impl Combined {
    /// The combination's 95 % interval (normal: ± 1.96 sd).
    pub fn interval95(&self) -> (f64, f64) {
        (self.value - 1.96 * self.sd, self.value + 1.96 * self.sd)
    }
}

/// The combined estimates of a case, in the paper's order of the pairs.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Combination {
    pub estimates: Vec<Combined>,
    /// True when the case states no uncertain input: only model errors weigh.
    pub inputs_exact: bool,
    /// The case's unit system, for [`Combination::shown`].
    #[serde(skip)]
    pub units: UnitSystem,
}

/// One combined estimate in the case's units, for the reports and JSON.
pub use crash_outputs::agreement::CombinedRow as CombinedShown;

impl Combination {
    /// The estimates in the case's units, the paired quantities that answer
    /// the case first (impact speeds, delta-V, force angles), then the rest.
    pub fn shown(&self) -> Vec<CombinedShown> {
        let lead = |k: PairKind| match k {
            PairKind::ImpactSpeed => 0,
            PairKind::DeltaV => 1,
            PairKind::ForceAngle => 2,
            _ => 3,
        };
        let mut list: Vec<&Combined> = self.estimates.iter().collect();
        list.sort_by_key(|c| lead(c.kind)); // stable: the paper's order within
        list.into_iter()
            .map(|c| {
                let dim = c.kind.dimension();
                let v = |x: f64| self.units.from_si(x, dim, LengthKind::Vehicle);
                let (lo, hi) = c.interval95();
                CombinedShown {
                    quantity: c.quantity.clone(),
                    unit: self.units.symbol(dim, LengthKind::Vehicle),
                    site: v(c.site),
                    site_sd: v(c.site_sd),
                    damage: v(c.damage),
                    damage_sd: v(c.damage_sd),
                    site_weight: c.site_weight,
                    combined: v(c.value),
                    sd: v(c.sd),
                    low95: v(lo),
                    high95: v(hi),
                }
            })
            .collect()
    }

    /// The estimate of one kind of pair (and vehicle), if it has both halves.
    pub fn get(&self, kind: PairKind, vehicle: Option<usize>) -> Option<&Combined> {
        self.estimates.iter().find(|c| c.kind == kind && c.vehicle == vehicle)
    }
}

/// The two estimates a and b of one quantity with variances `va`, `vb` and
/// covariance `c`: (weight of a, combined value, its variance).
///
/// Formula: w = (V_b − C)/(V_a + V_b − 2C) clamped to [0, 1];
/// x̂ = w a + (1 − w) b; V = w² V_a + (1 − w)² V_b + 2 w (1 − w) C.
/// Units: a, b in one unit, variances in its square; an angle's b − a
/// is wrapped by the caller.
pub fn weigh(a: f64, va: f64, b: f64, vb: f64, c: f64) -> (f64, f64, f64) {
    let denominator = va + vb - 2.0 * c;
    let w = if denominator > 0.0 {
        ((vb - c) / denominator).clamp(0.0, 1.0)
    } else {
        0.5 // two exact or perfectly correlated estimates: their mean
    };
    let value = w * a + (1.0 - w) * b;
    let variance = (w * w * va + (1.0 - w) * (1.0 - w) * vb + 2.0 * w * (1.0 - w) * c).max(0.0);
    (w, value, variance)
}

/// Combined estimates of every pair with both halves at the nominal inputs.
pub fn combine(case: &Case) -> Result<Combination, Error> {
    // A case without uncertain inputs: the model errors alone weigh.
    let inputs = if case.uncertain.is_empty() {
        None
    } else {
        Some(Inputs::new(case)?)
    };
    let mut slopes: Vec<[Vec<f64>; 2]> = vec![[Vec::new(), Vec::new()]; PAIR_COUNT];
    let Some(inputs) = inputs else {
        let mut work = case.clone();
        work.options.agreement = crash_core::agreement::AgreementOptions::off();
        let nominal = crash_core::reconstruct::reconstruct(&work);
        return Ok(weigh_pairs(case, &nominal, &slopes, true));
    };
    let x0 = inputs.nominals();
    let mut ev = Evaluator::new(case, &inputs);
    let nominal = ev.eval(&x0);
    let rows = pair_values(&nominal);
    // ∂(site, damage)/∂x_i · sd_i per row and input.
    let free: Vec<usize> = (0..inputs.len()).filter(|&i| inputs.list[i].sd > 0.0).collect();
    for &i in &free {
        let input = &inputs.list[i];
        let h = STEP * input.sd;
        let (lo, hi) = ((x0[i] - h).max(input.min), (x0[i] + h).min(input.max));
        let at = |ev: &mut Evaluator, v: f64| -> Reconstruction {
            let mut x = x0.clone();
            x[i] = v;
            ev.eval(&x)
        };
        let (below, above) = (pair_values(&at(&mut ev, lo)), pair_values(&at(&mut ev, hi)));
        for k in 0..PAIR_COUNT {
            let dim = rows[k].kind.dimension();
            let slope = |y_lo: Option<f64>, y_hi: Option<f64>| match (y_lo, y_hi) {
                (Some(a), Some(b)) if hi > lo => difference(dim, b, a) / (hi - lo) * input.sd,
                _ => 0.0,
            };
            slopes[k][0].push(slope(below[k].site, above[k].site));
            slopes[k][1].push(slope(below[k].damage, above[k].damage));
        }
    }
    Ok(weigh_pairs(case, &nominal, &slopes, free.is_empty()))
}

/// Combine every pair with both halves, given each half's input slopes.
fn weigh_pairs(case: &Case, nominal: &Reconstruction, slopes: &[[Vec<f64>; 2]], inputs_exact: bool) -> Combination {
    let rows = pair_values(nominal);
    let priors = crash_core::agreement::priors_with_stated(case);
    let options = &priors;
    let mut estimates = Vec::new();
    for (k, row) in rows.iter().enumerate() {
        let (Some(a), Some(b)) = (row.site, row.damage) else {
            continue;
        };
        let dim = row.kind.dimension();
        let tolerance = options.tolerance(row.kind);
        let [sa, sb] = &slopes[k];
        let dot = |u: &[f64], v: &[f64]| u.iter().zip(v).map(|(x, y)| x * y).sum::<f64>();
        let va = tolerance.site.sigma(a).powi(2) + dot(sa, sa);
        let vb = tolerance.damage.sigma(b).powi(2) + dot(sb, sb);
        let c = dot(sa, sb);
        // Angles: combine a and a + wrapped (b − a).
        let b_near = a + difference(dim, b, a);
        let (w, value, variance) = weigh(a, va, b_near, vb, c);
        let value = if dim == crash_core::units::Dimension::Angle {
            difference(dim, value, 0.0)
        } else {
            value
        };
        estimates.push(Combined {
            kind: row.kind,
            vehicle: row.vehicle,
            quantity: crash_outputs::pair_quantity(row.kind, row.vehicle),
            site: a,
            site_sd: va.sqrt(),
            damage: b,
            damage_sd: vb.sqrt(),
            correlation: if va > 0.0 && vb > 0.0 {
                (c / (va * vb).sqrt()).clamp(-1.0, 1.0)
            } else {
                0.0
            },
            site_weight: w,
            value,
            sd: variance.sqrt(),
        });
    }
    Combination {
        estimates,
        inputs_exact,
        units: case.units,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn independent_estimates_weigh_by_inverse_variance() {
        // Hand: a = 30 ± 1.5 (V 2.25), b = 34 ± 4.5 (V 20.25), C = 0:
        // w = 20.25/22.5 = 0.9; x̂ = 27 + 3.4 = 30.4; V = 0.81 × 2.25 +
        // 0.01 × 20.25 = 2.025 = 1/(1/2.25 + 1/20.25).
        let (w, x, v) = weigh(30.0, 2.25, 34.0, 20.25, 0.0);
        assert_relative_eq!(w, 0.9, max_relative = 1e-12);
        assert_relative_eq!(x, 30.4, max_relative = 1e-12);
        assert_relative_eq!(v, 2.025, max_relative = 1e-12);
        assert_relative_eq!(v, 1.0 / (1.0 / 2.25 + 1.0 / 20.25), max_relative = 1e-12);
    }

    #[test]
    fn the_combination_is_never_worse_than_the_better_estimate() {
        // For any variances and covariance the clamped BLUE has V ≤ min(V_a, V_b).
        for (va, vb, rho) in [
            (1.0, 1.0, 0.0),
            (1.0, 9.0, 0.5),
            (4.0, 1.0, 0.9),
            (1.0, 2.0, -0.7),
            (1.0, 1.0, 1.0),
        ] {
            let c = rho * f64::sqrt(va * vb);
            let (w, _, v) = weigh(0.0, va, 1.0, vb, c);
            assert!((0.0..=1.0).contains(&w));
            assert!(v <= va.min(vb) * (1.0 + 1e-12), "V {v} vs {va}, {vb} at ρ {rho}");
        }
    }

    #[test]
    fn the_weight_minimises_the_variance_over_random_inputs() {
        // A plain reference: the variance of w a + (1 − w) b written out,
        // Var = w² Va + (1 − w)² Vb + 2 w (1 − w) C, minimised by scanning
        // w over [0, 1] in steps of 1e-4; `weigh` must reach that minimum
        // (to the scan's resolution) for any variances and correlation.
        use rand_core::{Rng, SeedableRng};
        let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(15);
        let mut u = || (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        for _ in 0..2000 {
            let (sa, sb) = (0.01 + 10.0 * u(), 0.01 + 10.0 * u());
            let rho = 2.0 * u() - 1.0;
            let (va, vb, c) = (sa * sa, sb * sb, rho * sa * sb);
            let var = |w: f64| w * w * va + (1.0 - w) * (1.0 - w) * vb + 2.0 * w * (1.0 - w) * c;
            let best = (0..=10_000).map(|k| var(k as f64 * 1e-4)).fold(f64::INFINITY, f64::min);
            let (w, x, v) = weigh(1.0, va, 3.0, vb, c);
            assert!((0.0..=1.0).contains(&w));
            assert!((v - var(w)).abs() <= 1e-9 * v.max(1e-12), "variance formula");
            assert!(v <= best * (1.0 + 1e-6) + 1e-12, "w {w}: {v} > scanned minimum {best}");
            assert!((x - (w + 3.0 * (1.0 - w))).abs() < 1e-12);
        }
    }

    #[test]
    fn strongly_correlated_estimates_lean_on_the_better_one() {
        // Hand: V_a = 1, V_b = 4, C = 1.8 (ρ 0.9): V_b − C = 2.2,
        // V_a + V_b − 2C = 1.4, w = 1.571 → clamped to 1: x̂ = a, V = V_a.
        let (w, x, v) = weigh(10.0, 1.0, 12.0, 4.0, 1.8);
        assert_relative_eq!(w, 1.0);
        assert_relative_eq!(x, 10.0);
        assert_relative_eq!(v, 1.0, max_relative = 1e-12);
    }
}
