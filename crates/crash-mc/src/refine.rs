//! Refinement: adjust the uncertain inputs within their stated uncertainty
//! so that the paired outputs (site data against damage data) agree.
//!
//! Unknowns: z_i = (x_i − x_i0)/sd_i, each input's move in its own sd,
//! kept inside the input's bounds. Objective:
//!
//! Φ(z) = Σ_k (r_k(z)/σ_k)² + Σ_i z_i²
//!
//! where r_k = damage − site of the pairs of [`RECONCILED`] (separation
//! yaw rates 1.6b/4.6c, separation speed at the centroids 2.6/4.6d,
//! restitution 2.7/3.4, impact speeds 2.1/5.1, delta-V 2.3/4.6a,b, force
//! angle 2.4/examination) that have both halves at the nominal inputs, and
//! σ_k their expected spread: σ_k² = Σ_i (∂r_k/∂x_i · sd_i)² (first order,
//! at the nominal inputs) + σ_site,k² + σ_damage,k², the two branches'
//! model-error priors (`crash_core::agreement`, scaled for the stiffness
//! source, `[options.model_error]`): the branches are different models and
//! do not agree exactly even with exact inputs, and a branch whose model
//! error is large (the damage yaw rate 4.6c, a class stiffness) must not
//! pull good evidence toward it (issue 15).
//!
//! The answer is not the refined inputs but the combined estimates of the
//! paired quantities ([`crate::combine`]), which the refinement reports
//! first; the refined inputs are the means to reconcile the evidence.
//!
//! Method: the bounded Levenberg–Marquardt of [`crate::solve`] (damping
//! λ diag(JᵀJ), active set at the bounds, projected steps) on the scaled
//! residuals [r_k/σ_k; z_i]; the Jacobian by central differences of 0.01 sd
//! (one-sided at a bound).
//!
//! Verdict ([`PairTest`], issue 15 criterion (c)): the pairs cannot be
//! reconciled within the stated uncertainty when
//!
//! 1. T² = dᵀ C⁺ d, the pairs' differences d against their covariance
//!    C = J Jᵀ + M Mᵀ from the stated inputs (J, per sd) and the branches'
//!    model-error priors (M, one draw per branch and kind of pair as
//!    `crash mc` samples them, each prior taken at the combined estimate),
//!    exceeds the 99 % point of χ²(rank C) — the minimum of Σ z² + Σ w²
//!    over the input moves z and model errors w that reconcile the pairs,
//!    linearised and iterated (Gauss–Newton) to that minimum; or
//! 2. one input — or one vehicle's crush profile as a whole — stands out:
//!    Baarda's w-test, |w| = |aᵀC⁺d|/√(aᵀC⁺a) > 3.29 (α₀ = 0.1 %), a the
//!    pairs' response to that input; the largest |w| names the input most
//!    likely wrong, with the value the pairs would give it; or
//! 3. an input is pinned at its bound with the pairs pulling it further.
//!
//! Measured on the synthetic-truth study (docs/validation.md): false alarms
//! on clean cases, and the share of planted errors it flags.

mod recorder;

use crate::inputs::Inputs;
use crate::sensitivity::{difference, Evaluator};
use crate::solve::{solve, LeastSquares, SolveOptions};
use crate::Error;
use crash_core::agreement::{pair_values, PairKind};
use crash_core::case::Case;
use crash_core::reconstruct::Reconstruction;
use crash_core::uncertain::Distribution;
use crash_core::units::{Dimension, LengthKind};
use serde::Serialize;

mod simulation;
pub use simulation::{refine_surveyed, SimulationChange};

/// The kinds of pair that are reconciled (the impact force and the closing
/// speed are left out: the first is an idealisation "to assist in
/// refinement" only, the second follows from the impact speeds).
pub const RECONCILED: [PairKind; 6] = [
    PairKind::SeparationYawRate,
    PairKind::CentroidSeparationSpeed,
    PairKind::Restitution,
    PairKind::ImpactSpeed,
    PairKind::DeltaV,
    PairKind::ForceAngle,
];
/// Jacobian step, in sd.
const STEP: f64 = 0.01;
const MAX_ITERATIONS: usize = 200;
/// One-sided 99 % point of the standard normal.
const Z99: f64 = 2.326_347_874_040_841;

/// The kind of pair of row `idx` of `Reconstruction::pairs()`.
fn kind_of(idx: usize) -> PairKind {
    crash_core::agreement::PAIR_ROWS[idx].0
}

/// The 99 % point of χ² with m degrees of freedom (Wilson–Hilferty).
///
/// Formula: m (1 − 2/(9m) + z √(2/(9m)))³, z = 2.3263.
/// Reference: E. B. Wilson, M. M. Hilferty, PNAS 17 (1931) 684.
pub fn chi2_99(m: usize) -> f64 {
    let m = m as f64;
    let a = 2.0 / (9.0 * m);
    m * (1.0 - a + Z99 * a.sqrt()).powi(3)
}

/// The result of a refinement, in case units.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Refinement {
    pub inputs: Vec<InputMove>,
    /// Index into `inputs` of the one that moved most (in sd).
    pub most_moved: Option<usize>,
    pub pairs: Vec<PairChange>,
    /// The pair "spin analysis vs simulation" before and after, when the
    /// case has scene data ([`refine_surveyed`]; reconciled beside `pairs`).
    pub simulation_pairs: Vec<SimulationChange>,
    /// Φ at the nominal inputs and after refinement.
    pub objective_before: f64,
    pub objective_after: f64,
    /// Σ (r_k/σ_k)² alone, before and after.
    pub pairs_chi2_before: f64,
    pub pairs_chi2_after: f64,
    /// Σ z_i² after.
    pub penalty_after: f64,
    /// The verdict's degrees of freedom: the rank of the pairs' covariance
    /// ([`PairTest`]; the kinds of pair reconciled when the test could not
    /// be formed).
    pub degrees_of_freedom: usize,
    /// m, the number of pair rows reconciled.
    pub pairs_reconciled: usize,
    /// The 99 % point of χ²(degrees of freedom).
    pub chi2_limit: f64,
    /// The verdict's test ([`PairTest`]): T², its limit, and each input's w.
    pub test: Option<PairTest>,
    pub iterations: usize,
    pub converged: bool,
    /// The verdict: true unless the pairs' T² exceeds its limit, or one
    /// input's |w| exceeds [`W_LIMIT`], or an input is pinned at a bound
    /// (see [`PairTest`]).
    pub reconciled: bool,
    /// Plain sentences: the verdict, pinned inputs, large moves.
    pub findings: Vec<String>,
    /// The refined values, SI, one per input.
    #[serde(skip)]
    pub refined_si: Vec<f64>,
    /// The combined best estimates of the paired quantities at the nominal
    /// inputs, each line of evidence weighted by its total variance (SI).
    #[serde(skip)]
    pub combined: crate::combine::Combination,
    /// The same in the case's units, the answer first (JSON and reports).
    pub combined_estimates: Vec<crate::combine::CombinedShown>,
}

/// How far one input moved.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct InputMove {
    pub path: String,
    pub unit: &'static str,
    pub nominal: f64,
    pub refined: f64,
    pub sd: f64,
    /// (refined − nominal)/sd.
    pub moved_sd: f64,
    /// "min" or "max" when the refined value is at that bound.
    pub at_bound: Option<&'static str>,
    /// At a bound with the pairs pulling it further out.
    pub pinned: bool,
}

/// One pair's difference before and after.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PairChange {
    pub quantity: String,
    pub unit: &'static str,
    pub site_equation: &'static str,
    pub damage_equation: &'static str,
    /// σ, the expected spread of the difference (case units): the root-sum-square of
    /// the two below.
    pub spread: f64,
    /// The part of σ from the two branches' model-error priors.
    pub model_spread: f64,
    /// The part of σ propagated from the stated inputs.
    pub input_spread: f64,
    pub site_before: f64,
    pub damage_before: f64,
    pub difference_before: f64,
    pub site_after: Option<f64>,
    pub damage_after: Option<f64>,
    pub difference_after: Option<f64>,
}

impl Refinement {
    /// The case with the refined inputs as its nominal values (each
    /// normal's mean moved with it; every spread kept).
    pub fn refined_case(&self, case: &Case) -> Result<Case, Error> {
        let inputs = Inputs::new(case)?;
        let mut out = case.clone();
        inputs.set_all(&mut out, &self.refined_si);
        for (u, &x) in out.uncertain.iter_mut().zip(&self.refined_si) {
            u.nominal = x;
            if let Distribution::Normal { ref mut mean, .. } = u.distribution {
                *mean = x;
            }
        }
        Ok(out)
    }
}

struct Problem<'a> {
    ev: Evaluator<'a>,
    x0: Vec<f64>,
    /// The inputs that vary (sd > 0): their indices.
    free: Vec<usize>,
    sd: Vec<f64>,
    lo: Vec<f64>,
    hi: Vec<f64>,
    /// Indices into `Reconstruction::pairs()` and their dimensions.
    pairs: Vec<(usize, Dimension)>,
    /// The rows of the pair "spin analysis vs simulation", after `pairs`.
    simulation: simulation::Rows,
    sigma: Vec<f64>,
    /// The event data recorders' rows, after the pairs' (issue 12).
    recorder: recorder::Evidence,
}

impl Problem<'_> {
    fn x(&self, z: &[f64]) -> Vec<f64> {
        let mut x = self.x0.clone();
        for (j, &i) in self.free.iter().enumerate() {
            x[i] = (self.x0[i] + self.sd[j] * z[j]).clamp(self.ev.inputs.list[i].min, self.ev.inputs.list[i].max);
        }
        x
    }

    /// The pairs' differences (SI) at z; `None` for a pair that has no value there.
    fn differences(&mut self, z: &[f64]) -> (Vec<Option<f64>>, Reconstruction) {
        let x = self.x(z);
        let rec = self.ev.eval(&x);
        let all = rec.pairs();
        let mut d: Vec<Option<f64>> = self
            .pairs
            .iter()
            .map(|&(k, dim)| Some(difference(dim, all[k].damage?, all[k].site?)))
            .collect();
        d.extend(self.simulation.values(&x, &self.x0, &rec));
        (d, rec)
    }

    /// Scaled residuals [r_k/σ_k; z_i]; `None` where a pair has no value.
    fn residuals(&mut self, z: &[f64]) -> Option<Vec<f64>> {
        let (d, rec) = self.differences(z);
        let mut r = Vec::with_capacity(d.len() + z.len());
        for (dk, s) in d.iter().zip(&self.sigma) {
            r.push((*dk)? / s);
        }
        r.extend(self.recorder.residuals(self.ev.case(), &rec)?);
        r.extend_from_slice(z);
        Some(r)
    }

    /// The scaled residuals' Jacobian: pair rows / σ, then the identity of
    /// the penalty.
    fn scaled_jacobian(&mut self, z: &[f64]) -> Vec<Vec<f64>> {
        let n = z.len();
        let jd = self.jacobian_differences(z);
        let mut jac: Vec<Vec<f64>> = jd
            .iter()
            .zip(&self.sigma)
            .map(|(row, s)| row.iter().map(|v| v / s).collect())
            .collect();
        jac.extend(recorder::jacobian(self, z));
        for j in 0..n {
            let mut row = vec![0.0; n];
            row[j] = 1.0;
            jac.push(row);
        }
        jac
    }

    /// ∂(pair differences)/∂z_j (SI per sd), central where possible.
    fn jacobian_differences(&mut self, z: &[f64]) -> Vec<Vec<f64>> {
        let n = z.len();
        let m = self.pairs.len() + self.simulation.len();
        let mut jac = vec![vec![0.0; n]; m];
        let (d0, _) = self.differences(z);
        for j in 0..n {
            let a = (z[j] - STEP).max(self.lo[j]);
            let b = (z[j] + STEP).min(self.hi[j]);
            let mut zz = z.to_vec();
            zz[j] = a;
            let (da, _) = self.differences(&zz);
            zz[j] = b;
            let (db, _) = self.differences(&zz);
            for k in 0..m {
                let dim = self
                    .pairs
                    .get(k)
                    .map_or_else(|| self.simulation.dim(k - self.pairs.len()), |p| p.1);
                jac[k][j] = match (da[k], d0[k], db[k]) {
                    (Some(ya), _, Some(yb)) if b > a => difference(dim, yb, ya) / (b - a),
                    (Some(ya), Some(y0), None) if z[j] > a => difference(dim, y0, ya) / (z[j] - a),
                    (None, Some(y0), Some(yb)) if b > z[j] => difference(dim, yb, y0) / (b - z[j]),
                    _ => 0.0,
                };
            }
        }
        jac
    }
}

impl LeastSquares for Problem<'_> {
    fn residuals(&mut self, z: &[f64]) -> Option<Vec<f64>> {
        Problem::residuals(self, z)
    }
    fn jacobian(&mut self, z: &[f64]) -> Vec<Vec<f64>> {
        self.scaled_jacobian(z)
    }
}

fn norm2(r: &[f64]) -> f64 {
    r.iter().map(|x| x * x).sum()
}

/// The refinement's problem, set up at the nominal inputs.
struct SetUp<'a> {
    pb: Problem<'a>,
    /// The reconstruction at the nominal inputs.
    nominal: Reconstruction,
    /// σ_model and σ_inputs of each reconciled pair (SI).
    model: Vec<f64>,
    propagated: Vec<f64>,
}

/// The unknowns' bounds in sd of each free input: [(min − x0)/sd, (max − x0)/sd],
/// always containing 0.
fn bounds(inputs: &Inputs, x0: &[f64], free: &[usize]) -> (Vec<f64>, Vec<f64>) {
    free.iter()
        .map(|&i| {
            let input = &inputs.list[i];
            (
                ((input.min - x0[i]) / input.sd).min(0.0),
                ((input.max - x0[i]) / input.sd).max(0.0),
            )
        })
        .unzip()
}

/// The problem: the reconciled pairs present at the nominal inputs, each
/// with σ² = σ_inputs² + σ_model² (see the module's doc).
fn set_up<'a>(
    case: &Case,
    inputs: &'a Inputs,
    free: Vec<usize>,
    lo: Vec<f64>,
    hi: Vec<f64>,
    simulation: simulation::Rows,
) -> Result<SetUp<'a>, Error> {
    let x0 = inputs.nominals();
    let sd: Vec<f64> = free.iter().map(|&i| inputs.list[i].sd).collect();
    let mut ev = Evaluator::new(case, inputs);
    let nominal = ev.eval(&x0);
    let rows = pair_values(&nominal);
    let pairs: Vec<(usize, Dimension)> = rows
        .iter()
        .enumerate()
        .filter(|(_, p)| RECONCILED.contains(&p.kind) && p.site.is_some() && p.damage.is_some())
        .map(|(k, p)| (k, p.kind.dimension()))
        .collect();
    if pairs.is_empty() {
        return Err(Error::NoPairs);
    }
    let m = pairs.len() + simulation.len();
    let n = free.len();
    let mut pb = Problem {
        ev,
        x0,
        free,
        sd,
        lo,
        hi,
        pairs,
        simulation,
        sigma: vec![1.0; m],
        recorder: recorder::Evidence::new(case, &nominal),
    };
    let jac0 = pb.jacobian_differences(&vec![0.0; n]);
    let priors = crash_core::agreement::priors_with_stated(case);
    let mut model = vec![0.0; m];
    let mut propagated = vec![0.0; m];
    for k in 0..m {
        model[k] = match pb.pairs.get(k) {
            Some(&(idx, _)) => {
                let p = &rows[idx];
                let tolerance = priors.tolerance(p.kind);
                tolerance.sigma(p.site.unwrap_or(0.0), p.damage.unwrap_or(0.0))
            }
            None => pb.simulation.stated(k - pb.pairs.len()),
        };
        propagated[k] = norm2(&jac0[k]).sqrt();
        pb.sigma[k] = propagated[k].hypot(model[k]);
    }
    Ok(SetUp {
        pb,
        nominal,
        model,
        propagated,
    })
}

/// Which bound, if any, the unknown sits at ("min", "max"), counting only
/// bounds away from the nominal value.
fn bound_of(z: f64, lo: f64, hi: f64) -> Option<&'static str> {
    if z <= lo + 1e-9 && lo < 0.0 {
        Some("min")
    } else if z >= hi - 1e-9 && hi > 0.0 {
        Some("max")
    } else {
        None
    }
}

/// Each input's move, in case units.
fn input_moves(inputs: &Inputs, pb: &Problem, x: &[f64], z: &[f64], pinned: &[bool]) -> Vec<InputMove> {
    inputs
        .list
        .iter()
        .enumerate()
        .map(|(i, input)| {
            let j = pb.free.iter().position(|&f| f == i);
            InputMove {
                path: input.uncertain.path.clone(),
                unit: input.unit,
                nominal: input.to_case(pb.x0[i]),
                refined: input.to_case(x[i]),
                sd: input.to_case(input.sd),
                moved_sd: j.map_or(0.0, |j| z[j]),
                at_bound: j.and_then(|j| bound_of(z[j], pb.lo[j], pb.hi[j])),
                pinned: j.is_some_and(|j| pinned[j]),
            }
        })
        .collect()
}

/// Each reconciled pair before and after, in case units.
fn pair_changes(case: &Case, s: &SetUp, after: &Reconstruction, d_after: &[Option<f64>]) -> Vec<PairChange> {
    let (all, pairs_after, units) = (s.nominal.pairs(), after.pairs(), case.units);
    s.pb.pairs
        .iter()
        .enumerate()
        .map(|(k, &(idx, dim))| {
            let (before, later) = (&all[idx], &pairs_after[idx]);
            let c = |v: f64| units.from_si(v, dim, LengthKind::Vehicle);
            let (site, damage) = (before.site.unwrap_or(f64::NAN), before.damage.unwrap_or(f64::NAN));
            PairChange {
                quantity: crash_outputs::pair_quantity(before.kind, before.vehicle),
                unit: units.symbol(dim, LengthKind::Vehicle),
                site_equation: before.site_equation,
                damage_equation: before.damage_equation,
                spread: c(s.pb.sigma[k]),
                model_spread: c(s.model[k]),
                input_spread: c(s.propagated[k]),
                site_before: c(site),
                damage_before: c(damage),
                difference_before: c(difference(dim, damage, site)),
                site_after: later.site.map(c),
                damage_after: later.damage.map(c),
                difference_after: d_after[k].map(c),
            }
        })
        .collect()
}

/// One hypothesis in words: what the pairs would have the input be.
fn describe(sp: &Suspect, moves: &[InputMove]) -> String {
    let num = crate::num;
    if sp.profile {
        format!(
            "{} as a whole (w = {:+.1}): the pairs would have every depth × {}",
            sp.path,
            sp.w,
            num(1.0 + sp.moved)
        )
    } else if let Some(mv) = moves.iter().find(|mv| mv.path == sp.path) {
        format!(
            "{} (w = {:+.1}): the pairs would have it at {} {}, {:+.1} sd from the stated {}",
            sp.path,
            sp.w,
            num(mv.nominal + sp.moved * mv.sd),
            mv.unit,
            sp.moved,
            num(mv.nominal)
        )
    } else {
        format!("{} (w = {:+.1}, {:+.1} sd)", sp.path, sp.w, sp.moved)
    }
}

/// The verdict and the plain sentences of the findings: the rule of
/// [`Refinement::reconciled`]. `fallback` is the old limit (Φ against χ²₉₉ of the kinds of pair)
/// for a case whose test could not be formed.
fn findings(
    phi: f64,
    test: Option<&PairTest>,
    fallback: (f64, usize),
    m: usize,
    worst: &[(String, f64)],
    moves: &[InputMove],
) -> (bool, Vec<String>) {
    let num = crate::num;
    let pinned = moves.iter().any(|mv| mv.pinned);
    let top = test.and_then(|t| t.suspects.first());
    let (global, single) = match test {
        Some(t) => (t.global_fails(), top.is_some_and(|sp| sp.w.abs() > W_LIMIT)),
        None => (phi > fallback.0, false),
    };
    let reconciled = !(global || single || pinned);
    let mut out = Vec::new();
    let furthest: Vec<String> = worst.iter().take(3).map(|(q, t)| format!("{q} ({t:.1} σ)")).collect();
    match test {
        Some(t) if reconciled => out.push(format!(
            "The pairs agree within the stated uncertainty and the branches' model errors: T² = {} for {} \
             independent differences of {m} pairs (99 % point of χ²({}): {}), and no single input stands out \
             (largest |w| {:.1}, limit {:.2}).",
            num(t.statistic),
            t.degrees_of_freedom,
            t.degrees_of_freedom,
            num(t.limit),
            top.map_or(0.0, |sp| sp.w.abs()),
            W_LIMIT
        )),
        None if reconciled => out.push(format!(
            "The pairs agree within the stated uncertainty after refinement: Φ = {} for {m} pairs \
             (99 % point of χ²({}): {}).",
            num(phi),
            fallback.1,
            num(fallback.0)
        )),
        _ => {
            let mut why = Vec::new();
            if let (true, Some(t)) = (global, test) {
                why.push(format!(
                    "T² = {} for {} independent differences, above the 99 % point of χ²({}), {}",
                    num(t.statistic),
                    t.degrees_of_freedom,
                    t.degrees_of_freedom,
                    num(t.limit)
                ));
            } else if global {
                why.push(format!(
                    "Φ = {} after refinement, above the 99 % point of χ²({}), {}",
                    num(phi),
                    fallback.1,
                    num(fallback.0)
                ));
            }
            if let (true, Some(sp)) = (single, top) {
                why.push(format!("one input stands out (|w| {:.1} > {:.2})", sp.w.abs(), W_LIMIT));
            }
            if pinned {
                why.push("an input is pinned at its bound".to_string());
            }
            out.push(format!(
                "The pairs cannot be reconciled within the stated uncertainty: {}. An input is wrong or its \
                 uncertainty understated; furthest apart still after refinement: {}.",
                why.join("; "),
                furthest.join(", ")
            ));
        }
    }
    if let (Some(t), Some(sp)) = (test, top) {
        if single {
            let alike: Vec<String> = t.suspects[1..]
                .iter()
                .filter(|o| o.alike.abs() >= ALIKE && o.w.abs() > W_LIMIT)
                .take(4)
                .map(|o| format!("{} (w = {:+.1})", o.path, o.w))
                .collect();
            let mut sentence = format!("Most likely wrong (Baarda's w-test): {}.", describe(sp, moves));
            if !alike.is_empty() {
                sentence.push_str(&format!(
                    " These pairs cannot tell it from: {} (correlation ≥ {ALIKE}).",
                    alike.join(", ")
                ));
            }
            out.push(sentence);
        } else if global {
            out.push(format!(
                "No single input explains the disagreement (largest |w| {:.1}: {}): several inputs are off, \
                 or a model error is beyond its prior.",
                sp.w.abs(),
                sp.path
            ));
        }
    }
    for mv in moves {
        if mv.pinned {
            let which = if mv.at_bound == Some("min") {
                "minimum"
            } else {
                "maximum"
            };
            out.push(format!(
                "{} is pinned at its {which} ({} {}): the pairs would take it further. Check it.",
                mv.path,
                num(mv.refined),
                mv.unit
            ));
        } else if mv.moved_sd.abs() > 2.0 {
            out.push(format!(
                "{} moved {:+.1} sd, from {} to {} {}: check it.",
                mv.path,
                mv.moved_sd,
                num(mv.nominal),
                num(mv.refined),
                mv.unit
            ));
        }
    }
    (reconciled, out)
}

/// Baarda's critical value for one input's test: the two-sided 0.1 % point
/// of the standard normal (α₀ = 0.001, the geodetic convention for data
/// snooping).
/// Reference: W. Baarda, "A testing procedure for use in geodetic networks",
/// Netherlands Geodetic Commission, Publications on Geodesy 2(5), 1968.
pub const W_LIMIT: f64 = 3.290_526_731_491_926;
/// The standard normal's 80 % point: the power of Baarda's minimal
/// detectable bias.
const Z80: f64 = 0.841_621_233_572_914_3;
/// Eigenvalues of the pairs' correlation matrix below this fraction of the
/// largest are taken as exact identities (e.g. m₁ΔV₁ = m₂ΔV₂ in both
/// branches): those directions are left out of the test and its degrees of
/// freedom.
const RANK_TOLERANCE: f64 = 1e-6;
/// Two hypotheses whose w correlate at least this much are reported as
/// not separable by the pairs.
pub const ALIKE: f64 = 0.9;
/// Gauss–Newton steps of the verdict's linearisation (it stops earlier when
/// converged).
const VERDICT_ITERATIONS: usize = 10;
/// Model-error draw for the columns of M (central differences, in sd).
const MODEL_STEP: f64 = 0.1;

/// One hypothesis of the verdict: a single input (or one vehicle's crush
/// profile as a whole) wrong by more than its stated uncertainty.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Suspect {
    /// The input's path, or "vehicle[i].damage.crush" for a whole profile.
    pub path: String,
    /// Baarda's w: the standardised correction the pairs ask of it (N(0, 1)
    /// when the inputs are right).
    pub w: f64,
    /// The move that would explain the pairs (first order): in the input's
    /// sd; for a profile, the relative change of every depth (−0.5: halved).
    pub moved: f64,
    /// True for a whole crush profile (`moved` relative), false for one input (`moved` in sd).
    pub profile: bool,
    /// The smallest error of it the test finds with 80 % probability
    /// (Baarda's minimal detectable bias, ∇ = (W_LIMIT + 0.84)/√(aᵀ C⁺ a)),
    /// in the units of `moved`.
    pub detectable: f64,
    /// The correlation of its w with the top suspect's (1 for the top one):
    /// near ±1, the pairs cannot tell the two apart.
    pub alike: f64,
}

/// The verdict's test of the pairs (linear-Gaussian, iterated to the
/// reconciliation): the rule is in the module's documentation.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PairTest {
    /// T² = dᵀ C⁺ d, the pairs' Mahalanobis distance.
    pub statistic: f64,
    /// The rank of C: the independent differences.
    pub degrees_of_freedom: usize,
    /// The 99 % point of χ²(rank).
    pub limit: f64,
    /// Every hypothesis, largest |w| first.
    pub suspects: Vec<Suspect>,
    /// Each pair's difference d_k and its sd √C_kk (SI), and the part of
    /// C_kk from the stated inputs, in the order of the reconciled pairs.
    pub differences: Vec<(f64, f64, f64)>,
}

impl PairTest {
    /// The global test fails: T² above its limit.
    pub fn global_fails(&self) -> bool {
        self.statistic > self.limit
    }

    /// The hypotheses whose |w| exceeds [`W_LIMIT`].
    pub fn failing(&self) -> impl Iterator<Item = &Suspect> {
        self.suspects.iter().filter(|s| s.w.abs() > W_LIMIT)
    }
}

/// One row of the verdict's test: a reconciled pair's difference
/// (damage − site), by its index in `Reconstruction::pairs()`.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Row {
    index: usize,
    dim: Dimension,
}

impl Row {
    fn value(self, all: &[crash_core::agreement::PairValues]) -> Option<f64> {
        let p = &all[self.index];
        Some(difference(self.dim, p.damage?, p.site?))
    }

    /// The vehicle the row belongs to.
    fn vehicle(self) -> Option<usize> {
        kind_row_vehicle(self.index)
    }
}

/// The values of `rows` in `rec`; `None` if one is missing or not finite.
fn row_values(rows: &[Row], rec: &Reconstruction) -> Option<Vec<f64>> {
    let all = pair_values(rec);
    rows.iter().map(|r| r.value(&all).filter(|v| v.is_finite())).collect()
}

/// The columns of M: how one standard normal model-error draw of each
/// branch and kind of pair moves the pairs' differences, as
/// [`ModelErrors::apply`](crate::model_error::ModelErrors::apply) moves
/// `crash mc`'s samples (one draw per branch and kind, shared by the two
/// vehicles; the damage ΔV error passed on to 5.1), but with each prior
/// taken at the quantity's best estimate `base(kind, vehicle)` (the
/// combination) instead of at the branch's own value: a model error is a
/// fraction of the true value, and a branch made wrong by a wrong input
/// must not widen its own tolerance (a doubled crush profile doubles the
/// damage ΔV's 15 %). Zero columns dropped.
fn model_columns(
    case: &Case,
    rec: &Reconstruction,
    pairs: &[Row],
    base: &dyn Fn(PairKind, Option<usize>) -> Option<f64>,
) -> Vec<Vec<f64>> {
    use crate::model_error::{Draws, ModelErrors};
    let priors = crash_core::agreement::priors_with_stated(case);
    let errors = ModelErrors::new(&priors);
    let rows = pair_values(rec);
    let diffs = |draws: &Draws| -> Option<Vec<f64>> {
        let mut r = rec.clone();
        errors.apply(draws, &mut r);
        row_values(pairs, &r)
    };
    let mut out = Vec::new();
    for branch in 0..2 {
        for kind in PairKind::ALL {
            let at = |z: f64| {
                let mut d = Draws::default();
                let slot = if branch == 0 { &mut d.site } else { &mut d.damage };
                slot[kind.index()] = z;
                diffs(&d)
            };
            let (Some(a), Some(b)) = (at(-MODEL_STEP), at(MODEL_STEP)) else {
                continue;
            };
            // σ(best estimate)/σ(own value) of this kind for a vehicle (or the impact).
            let ratio = |vehicle: Option<usize>| -> f64 {
                let Some(row) = rows.iter().find(|r| r.kind == kind && r.vehicle == vehicle) else {
                    return 1.0;
                };
                let tolerance = priors.tolerance(kind);
                let e = if branch == 0 { tolerance.site } else { tolerance.damage };
                let own = if branch == 0 { row.site } else { row.damage };
                match (own, base(kind, vehicle)) {
                    (Some(own), Some(best)) if e.sigma(own) > 0.0 && best.is_finite() => e.sigma(best) / e.sigma(own),
                    _ => 1.0,
                }
            };
            let per_vehicle = crash_core::agreement::PAIR_ROWS
                .iter()
                .any(|&(k, v)| k == kind && v.is_some());
            let col: Vec<f64> = pairs
                .iter()
                .zip(a.iter().zip(&b))
                .map(|(&row, (ya, yb))| {
                    let vehicle = if per_vehicle { row.vehicle() } else { None };
                    difference(row.dim, *yb, *ya) / (2.0 * MODEL_STEP) * ratio(vehicle)
                })
                .collect();
            // One draw for both vehicles where one quantity makes both rows
            // (E* gives both ΔV in the mass ratio, in both branches, and 5.1
            // passes them on); one per vehicle where each vehicle's own
            // geometry enters (4.6c's moment arm, each PDOF estimate).
            let split = matches!(kind, PairKind::SeparationYawRate | PairKind::ForceAngle);
            let parts: Vec<Vec<f64>> = if split {
                (0..2)
                    .map(|v| {
                        pairs
                            .iter()
                            .zip(&col)
                            .map(|(&row, x)| if row.vehicle() == Some(v) { *x } else { 0.0 })
                            .collect()
                    })
                    .collect()
            } else {
                vec![col]
            };
            out.extend(parts.into_iter().filter(|c| c.iter().any(|v| *v != 0.0)));
        }
    }
    out
}

/// The vehicle of row `idx` of `Reconstruction::pairs()`.
fn kind_row_vehicle(idx: usize) -> Option<usize> {
    crash_core::agreement::PAIR_ROWS[idx].1
}

/// The pairs' covariance under the stated inputs and the model-error
/// priors, C = J Jᵀ + M Mᵀ, as its pseudo-inverse applied to vectors.
struct Covariance {
    /// √C_kk.
    scale: Vec<f64>,
    /// The kept eigenpairs of the correlation matrix D⁻¹ C D⁻¹.
    values: Vec<f64>,
    vectors: Vec<Vec<f64>>,
}

impl Covariance {
    fn new(jac: &[Vec<f64>], model: &[Vec<f64>]) -> Option<Covariance> {
        let m = jac.len();
        let mut c = vec![0.0; m * m];
        for a in 0..m {
            for b in 0..m {
                let inputs: f64 = jac[a].iter().zip(&jac[b]).map(|(x, y)| x * y).sum();
                let models: f64 = model.iter().map(|col| col[a] * col[b]).sum();
                c[a * m + b] = inputs + models;
            }
        }
        let scale: Vec<f64> = (0..m).map(|k| c[k * m + k].sqrt()).collect();
        if scale.iter().any(|s| !(s.is_finite() && *s > 0.0)) {
            return None;
        }
        for a in 0..m {
            for b in 0..m {
                c[a * m + b] /= scale[a] * scale[b];
            }
        }
        let (values, vectors) = crate::linalg::symmetric_eigen(&c, m);
        let top = values.iter().copied().fold(0.0, f64::max);
        let (values, vectors) = values
            .into_iter()
            .zip(vectors)
            .filter(|(l, _)| *l > RANK_TOLERANCE * top)
            .unzip();
        Some(Covariance { scale, values, vectors })
    }

    fn rank(&self) -> usize {
        self.values.len()
    }

    /// C⁺ b.
    fn solve(&self, b: &[f64]) -> Vec<f64> {
        let bs: Vec<f64> = b.iter().zip(&self.scale).map(|(x, s)| x / s).collect();
        let mut out = vec![0.0; b.len()];
        for (l, v) in self.values.iter().zip(&self.vectors) {
            let p: f64 = v.iter().zip(&bs).map(|(x, y)| x * y).sum::<f64>() / l;
            for (o, vi) in out.iter_mut().zip(v) {
                *o += p * vi;
            }
        }
        out.iter_mut().zip(&self.scale).for_each(|(o, s)| *o /= s);
        out
    }

    /// aᵀ C⁺ b.
    fn inner(&self, a: &[f64], b: &[f64]) -> f64 {
        let (a, b): (Vec<f64>, Vec<f64>) = a
            .iter()
            .zip(b)
            .zip(&self.scale)
            .map(|((x, y), s)| (x / s, y / s))
            .unzip();
        self.values
            .iter()
            .zip(&self.vectors)
            .map(|(l, v)| {
                let pa: f64 = v.iter().zip(&a).map(|(x, y)| x * y).sum();
                let pb: f64 = v.iter().zip(&b).map(|(x, y)| x * y).sum();
                pa * pb / l
            })
            .sum()
    }
}

/// The verdict's test of the pairs' differences `d` (SI) at the nominal
/// inputs, with `jac` their derivatives per sd of each free input and
/// `model` the model-error columns ([`model_columns`]).
///
/// In the linearised problem d = J z + M w + (the pairs' true agreement,
/// 0), with the inputs' moves z and the model errors w standard normal,
/// d ~ N(0, C), C = J Jᵀ + M Mᵀ: the covariance `crash mc` would give the
/// differences to first order (its samples draw the inputs and one model
/// error per branch and kind of pair, shared by the two vehicles' rows).
///
/// - Global: T² = dᵀ C⁺ d ~ χ²(rank C) — the minimum over z, w of
///   Σ z² + Σ w² that reconciles the pairs exactly, refine's objective with
///   the model errors as unknowns and their correlations kept (the old
///   limit counted correlated rows as independent).
/// - Each input j (Baarda's data snooping): with a = J e_j, the pairs'
///   response to it, w_j = aᵀ C⁺ d / √(aᵀ C⁺ a) ~ N(0, 1), the most
///   powerful test of "input j is off by more than its sd", and
///   b̂_j = aᵀ C⁺ d / aᵀ C⁺ a the error it would have (in sd). One vehicle's
///   crush profile as a whole (a = J g, g_k = c_k/sd_k over its depths: all
///   depths scaled together, a wrong reference line or unit) is tested the
///   same way.
///
/// Reference: W. Baarda (1968), see [`W_LIMIT`]; P. J. G. Teunissen,
/// Testing Theory (Delft, 2000), ch. 3–4.
fn pair_test(
    d: &[f64],
    jac: &[Vec<f64>],
    model: &[Vec<f64>],
    hypotheses: &[(String, Vec<f64>, bool)],
) -> Option<(PairTest, Vec<f64>)> {
    let cov = Covariance::new(jac, model)?;
    let rank = cov.rank();
    if rank == 0 {
        return None;
    }
    let statistic = cov.inner(d, d);
    let mut found: Vec<(Suspect, Vec<f64>, f64)> = hypotheses
        .iter()
        .filter_map(|(path, g, profile)| {
            let a: Vec<f64> = jac
                .iter()
                .map(|row| row.iter().zip(g).map(|(x, y)| x * y).sum())
                .collect();
            let aa = cov.inner(&a, &a);
            if aa.is_nan() || aa <= 1e-12 {
                return None;
            }
            let ad = cov.inner(&a, d);
            let suspect = Suspect {
                path: path.clone(),
                w: ad / aa.sqrt(),
                // The stated value is b̂ off: the move back is −b̂.
                moved: -ad / aa,
                profile: *profile,
                detectable: (W_LIMIT + Z80) / aa.sqrt(),
                alike: 1.0,
            };
            Some((suspect, a, aa))
        })
        .collect();
    found.sort_by(|a, b| b.0.w.abs().total_cmp(&a.0.w.abs()));
    // How alike each hypothesis's signature is to the top one's: the
    // correlation of their w statistics.
    if let Some((_, top, top_aa)) = found.first().cloned() {
        for (suspect, a, aa) in &mut found {
            suspect.alike = cov.inner(a, &top) / (*aa * top_aa).sqrt();
        }
    }
    let suspects: Vec<Suspect> = found.into_iter().map(|(s, _, _)| s).collect();
    let differences = d
        .iter()
        .zip(&cov.scale)
        .zip(jac)
        .map(|((d, s), row)| (*d, *s, row.iter().map(|x| x * x).sum::<f64>().sqrt()))
        .collect();
    Some((
        PairTest {
            differences,
            statistic,
            degrees_of_freedom: rank,
            limit: chi2_99(rank),
            suspects,
        },
        cov.solve(d),
    ))
}

/// The hypotheses of the verdict over the free inputs: each input alone
/// (g = e_j), and each vehicle's crush profile as a whole when it has
/// two or more uncertain depths (g_k = c_k/sd_k).
fn hypotheses(inputs: &Inputs, free: &[usize], x0: &[f64]) -> Vec<(String, Vec<f64>, bool)> {
    use crash_core::uncertain::Target;
    let n = free.len();
    let mut out: Vec<(String, Vec<f64>, bool)> = (0..n)
        .map(|j| {
            let mut g = vec![0.0; n];
            g[j] = 1.0;
            (inputs.list[free[j]].uncertain.path.clone(), g, false)
        })
        .collect();
    for vehicle in 0..2 {
        let mut g = vec![0.0; n];
        let mut count = 0;
        for (j, &i) in free.iter().enumerate() {
            if let Target::Crush(v, _) = inputs.list[i].uncertain.target {
                if v == vehicle {
                    g[j] = x0[i] / inputs.list[i].sd;
                    count += 1;
                }
            }
        }
        if count >= 2 && g.iter().any(|v| *v != 0.0) {
            out.push((format!("vehicle[{}].damage.crush", vehicle + 1), g, true));
        }
    }
    out
}

/// Gauss–Newton iterations of the verdict's linearisation: from z = 0,
/// the test linearised at z_k (y = r(z_k) − J_k z_k, the rows the
/// linearisation predicts at the nominal inputs), then z_{k+1} = −J_kᵀ C_k⁺ y,
/// the inputs' part of the minimum-norm reconciliation; at most
/// `iterations` steps (0: the test at the nominal inputs).
fn verdict_test(
    s: &mut SetUp,
    case: &Case,
    combination: &crate::combine::Combination,
    iterations: usize,
) -> Option<PairTest> {
    let base = |kind: PairKind, vehicle: Option<usize>| combination.get(kind, vehicle).map(|c| c.value);
    let rows: Vec<Row> = s.pb.pairs.iter().map(|&(index, dim)| Row { index, dim }).collect();
    let hyps = hypotheses(s.pb.ev.inputs, &s.pb.free, &s.pb.x0);
    let n = s.pb.free.len();
    let mut z = vec![0.0; n];
    let mut last = None;
    let linearise = |pb: &mut Problem, z: &[f64], partial: bool| -> Option<Linearised> {
        let x = pb.x(z);
        let rec = pb.ev.eval(&x);
        let r = row_values(&rows, &rec)?;
        let jac = row_jacobian(pb, &rows, z, &r);
        let columns = model_columns(case, &rec, &rows, &base);
        let mut test = Linearised { r, jac, columns };
        // A row set without a value at z fails the whole, or with
        // `partial` is left out.
        if simulation::extend_test(pb, z, &mut test).is_none() && !partial {
            return None;
        }
        if recorder::extend_test(pb, z, &mut test).is_none() && !partial {
            return None;
        }
        Some(test)
    };
    for k in 0..=iterations + 1 {
        let Some(t) = linearise(&mut s.pb, &z, false) else {
            return last;
        };
        let Some((test, cy)) = pair_test(&t.at_nominal(&z), &t.jac, &t.columns, &hyps) else {
            return last;
        };
        last = Some(test);
        if k >= iterations {
            break;
        }
        let next: Vec<f64> = (0..n)
            .map(|j| {
                let v = -t.jac.iter().zip(&cy).map(|(row, c)| row[j] * c).sum::<f64>();
                v.clamp(s.pb.lo[j], s.pb.hi[j])
            })
            .collect();
        let step = next.iter().zip(&z).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        z = next;
        if step < 1e-4 {
            // Converged: one more linearisation, at the fixed point.
            if let Some(t) = linearise(&mut s.pb, &z, true) {
                if let Some((test, _)) = pair_test(&t.at_nominal(&z), &t.jac, &t.columns, &hyps) {
                    last = Some(test);
                }
            }
            break;
        }
    }
    last
}

/// The verdict's test linearised at z: the rows' values `r` (SI), their
/// slopes in the free inputs `jac` (per sd), and the model-error columns,
/// each as long as `r`.
struct Linearised {
    r: Vec<f64>,
    jac: Vec<Vec<f64>>,
    columns: Vec<Vec<f64>>,
}

impl Linearised {
    /// Add rows: their values, their slopes, and model-error columns of
    /// their own (as long as all the rows with these); the existing columns
    /// padded with zeros.
    fn extend(&mut self, r: Vec<f64>, jac: Vec<Vec<f64>>, columns: impl IntoIterator<Item = Vec<f64>>) {
        let len = self.r.len() + r.len();
        for col in self.columns.iter_mut() {
            col.resize(len, 0.0);
        }
        self.columns.extend(columns);
        self.r.extend(r);
        self.jac.extend(jac);
    }

    /// y = r(z) − J z: the rows the linearisation predicts at the nominal inputs.
    fn at_nominal(&self, z: &[f64]) -> Vec<f64> {
        self.r
            .iter()
            .zip(&self.jac)
            .map(|(rk, row)| rk - row.iter().zip(z).map(|(a, b)| a * b).sum::<f64>())
            .collect()
    }
}

/// ∂(rows)/∂z_j (SI per sd) at z, central where possible; `r0` the rows at z.
fn row_jacobian(pb: &mut Problem, rows: &[Row], z: &[f64], r0: &[f64]) -> Vec<Vec<f64>> {
    let y0: Vec<Option<f64>> = r0.iter().copied().map(Some).collect();
    let at = |pb: &mut Problem, zz: &[f64]| {
        let all = pair_values(&pb.ev.eval(&pb.x(zz)));
        rows.iter().map(|r| r.value(&all).filter(|v| v.is_finite())).collect()
    };
    central_slopes(pb, z, &y0, at, |k, hi, lo| difference(rows[k].dim, hi, lo))
}

/// ∂y_k/∂z_j of the rows y = `at(pb, z)` (`None` where a row has no value
/// there): central differences of [`STEP`] clipped to the bounds; one-sided
/// from y0 = y(z) where one side has no value; 0 where neither has, or the
/// input is pinned. `diff(k, hi, lo)` is row k's difference (angles
/// wrapped). The one finite-difference rule of the pairs' rows, the
/// simulation pair's and the recorder's.
fn central_slopes(
    pb: &mut Problem,
    z: &[f64],
    y0: &[Option<f64>],
    mut at: impl FnMut(&mut Problem, &[f64]) -> Vec<Option<f64>>,
    diff: impl Fn(usize, f64, f64) -> f64,
) -> Vec<Vec<f64>> {
    let n = z.len();
    let mut jac = vec![vec![0.0; n]; y0.len()];
    for j in 0..n {
        let a = (z[j] - STEP).max(pb.lo[j]);
        let b = (z[j] + STEP).min(pb.hi[j]);
        let mut zz = z.to_vec();
        zz[j] = a;
        let ya = at(pb, &zz);
        zz[j] = b;
        let yb = at(pb, &zz);
        for (k, row) in jac.iter_mut().enumerate() {
            row[j] = match (ya[k], y0[k], yb[k]) {
                (Some(lo), _, Some(hi)) if b > a => diff(k, hi, lo) / (b - a),
                (Some(lo), Some(mid), None) if z[j] > a => diff(k, mid, lo) / (z[j] - a),
                (None, Some(mid), Some(hi)) if b > z[j] => diff(k, hi, mid) / (b - z[j]),
                _ => 0.0,
            };
        }
    }
    jac
}

/// The verdict's test of a case (no refinement), linearised at the nominal
/// inputs and then `iterations` Gauss–Newton steps on.
pub fn test(case: &Case, iterations: usize) -> Result<PairTest, Error> {
    let inputs = Inputs::new(case)?;
    let x0 = inputs.nominals();
    let free: Vec<usize> = (0..inputs.len()).filter(|&i| inputs.list[i].sd > 0.0).collect();
    let (lo, hi) = bounds(&inputs, &x0, &free);
    let mut s = set_up(case, &inputs, free.clone(), lo, hi, simulation::Rows::default())?;
    let combination = crate::combine::combine(case)?;
    verdict_test(&mut s, case, &combination, iterations).ok_or(Error::NoPairs)
}

/// Refine the case's uncertain inputs so that its paired outputs agree.
pub fn refine(case: &Case) -> Result<Refinement, Error> {
    refine_with(case, &[None, None])
}

/// [`refine`], with the pair "spin analysis vs simulation" of `scenes`
/// reconciled too ([`refine_surveyed`]).
fn refine_with(case: &Case, scenes: &[Option<crash_core::scene::Scene>; 2]) -> Result<Refinement, Error> {
    let inputs = Inputs::new(case)?;
    let x0 = inputs.nominals();
    let free: Vec<usize> = (0..inputs.len()).filter(|&i| inputs.list[i].sd > 0.0).collect();
    let (lo, hi) = bounds(&inputs, &x0, &free);
    let rows = simulation::Rows::new(case, &inputs, scenes);
    let mut s = set_up(case, &inputs, free.clone(), lo.clone(), hi.clone(), rows)?;
    let (m, n) = (s.pb.pairs.len() + s.pb.simulation.len(), free.len());
    let combined = crate::combine::combine(case)?;
    let test = verdict_test(&mut s, case, &combined, VERDICT_ITERATIONS);
    let z0 = vec![0.0; n];
    let r0 = s.pb.residuals(&z0).ok_or(Error::NoPairs)?;
    let options = SolveOptions {
        max_iterations: MAX_ITERATIONS,
        ..SolveOptions::default()
    };
    let solution = solve(&mut s.pb, &z0, &lo, &hi, &options).ok_or(Error::NoPairs)?;
    let z = &solution.x;
    let grad = &solution.gradient;
    // Pinned: at a bound away from the nominal value, the gradient pointing out.
    let pinned: Vec<bool> = (0..n)
        .map(|j| match bound_of(z[j], lo[j], hi[j]) {
            Some("min") => grad[j] > 1e-9,
            Some(_) => grad[j] < -1e-9,
            None => false,
        })
        .collect();
    let x = s.pb.x(z);
    let (d_after, rec_after) = s.pb.differences(z);
    let moves = input_moves(&inputs, &s.pb, &x, z, &pinned);
    let most_moved = (0..moves.len())
        .filter(|&i| moves[i].moved_sd.abs() > 0.0)
        .max_by(|&a, &b| moves[a].moved_sd.abs().total_cmp(&moves[b].moved_sd.abs()));
    let changes = pair_changes(case, &s, &rec_after, &d_after);
    let p = s.pb.pairs.len();
    let simulation_pairs =
        s.pb.simulation
            .changes(case, (&x, &s.pb.x0, &rec_after), &s.pb.sigma[p..], &s.propagated[p..]);
    let names: Vec<String> = changes
        .iter()
        .map(|c| c.quantity.clone())
        .chain(s.pb.simulation.names())
        .collect();
    let mut worst: Vec<(String, f64)> = d_after
        .iter()
        .zip(&s.pb.sigma)
        .enumerate()
        .filter_map(|(k, (d, sg))| d.map(|d| (names[k].clone(), (d / sg).abs())))
        .collect();
    worst.sort_by(|a, b| b.1.total_cmp(&a.1));
    // The verdict's degrees of freedom: each kind of pair once. The two
    // vehicles' rows of one kind share their model error (one E* gives both
    // ΔV, in the mass ratio in both branches; one force line both force
    // angles), so m rows carry about as many independent differences as
    // kinds: with m the χ² limit was twice the clean cases' own 99th
    // percentile of Φ in the synthetic-truth study (docs/validation.md).
    let kinds = {
        let mut k: Vec<PairKind> = s.pb.pairs.iter().map(|&(idx, _)| crate::refine::kind_of(idx)).collect();
        k.sort_by_key(|x| x.index());
        k.dedup();
        // Each recorder row is one more independent difference (issue 12).
        k.len() + s.pb.recorder.len()
    };
    let (reconciled, mut notes) = findings(solution.cost, test.as_ref(), (chi2_99(kinds), kinds), m, &worst, &moves);
    let (dof, limit) = test
        .as_ref()
        .map_or((kinds, chi2_99(kinds)), |t| (t.degrees_of_freedom, t.limit));
    if !solution.converged {
        notes.push(format!(
            "The iteration stopped after {} rounds without converging.",
            solution.iterations
        ));
    }
    Ok(Refinement {
        inputs: moves,
        most_moved,
        pairs: changes,
        simulation_pairs,
        objective_before: solution.cost_before,
        objective_after: solution.cost,
        pairs_chi2_before: norm2(&r0[..m]),
        pairs_chi2_after: norm2(&solution.residuals[..m]),
        penalty_after: norm2(z),
        degrees_of_freedom: dof,
        pairs_reconciled: m,
        chi2_limit: limit,
        test,
        iterations: solution.iterations,
        converged: solution.converged,
        reconciled,
        findings: notes,
        refined_si: x,
        combined_estimates: combined.shown(),
        combined,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn unit(n: usize, j: usize) -> Vec<f64> {
        let mut g = vec![0.0; n];
        g[j] = 1.0;
        g
    }

    #[test]
    fn the_test_of_independent_pairs_is_their_sum_of_squares() {
        // Two pairs, each moved by one input of sd 1 alone, no model error:
        // C = I. d = (3, 0): T² = 9 on 2 degrees of freedom; input 1's
        // w = 3 (its response a = e₁, aᵀC⁺d = 3, aᵀC⁺a = 1), it would move
        // −3 sd, and an error of 3.29 + 0.84 = 4.13 sd is detectable;
        // input 2's w is 0.
        let jac = vec![vec![1.0, 0.0], vec![0.0, 1.0]];
        let hyps = vec![
            ("a".to_string(), unit(2, 0), false),
            ("b".to_string(), unit(2, 1), false),
        ];
        let (t, _) = pair_test(&[3.0, 0.0], &jac, &[], &hyps).unwrap();
        assert_relative_eq!(t.statistic, 9.0, epsilon = 1e-12);
        assert_eq!(t.degrees_of_freedom, 2);
        assert_eq!(t.suspects[0].path, "a");
        assert_relative_eq!(t.suspects[0].w, 3.0, epsilon = 1e-12);
        assert_relative_eq!(t.suspects[0].moved, -3.0, epsilon = 1e-12);
        assert_relative_eq!(t.suspects[0].detectable, W_LIMIT + Z80, epsilon = 1e-12);
        assert_relative_eq!(t.suspects[1].w, 0.0, epsilon = 1e-12);
        assert_relative_eq!(t.suspects[1].alike, 0.0, epsilon = 1e-12);
        assert!(!t.global_fails());
    }

    #[test]
    fn a_shared_model_error_makes_opposite_differences_significant() {
        // Two rows with one shared model error of sd 1 and small independent
        // input spreads (0.1): the same difference on both rows is ordinary
        // (T² ≈ 2·1²/(2 + 0.01) < 1), opposite ones are not (T² = 2/0.01 = 200).
        let jac = vec![vec![0.1, 0.0], vec![0.0, 0.1]];
        let model = vec![vec![1.0, 1.0]];
        let same = pair_test(&[1.0, 1.0], &jac, &model, &[]).unwrap().0;
        let opposite = pair_test(&[1.0, -1.0], &jac, &model, &[]).unwrap().0;
        assert_relative_eq!(same.statistic, 2.0 / 2.01, max_relative = 1e-9);
        assert_relative_eq!(opposite.statistic, 200.0, max_relative = 1e-9);
        assert!(opposite.global_fails() && !same.global_fails());
    }

    #[test]
    fn an_exact_identity_between_rows_is_left_out() {
        // Both rows move together only (C = [[1, 1], [1, 1]], rank 1): the
        // test has 1 degree of freedom and d = (1, 1) gives T² = 1.
        let jac = vec![vec![1.0], vec![1.0]];
        let (t, _) = pair_test(&[1.0, 1.0], &jac, &[], &[]).unwrap();
        assert_eq!(t.degrees_of_freedom, 1);
        assert_relative_eq!(t.statistic, 1.0, epsilon = 1e-9);
    }

    #[test]
    fn chi2_points() {
        // Tables of χ² (Abramowitz & Stegun 26.8): 99 % points 6.635 (1),
        // 16.812 (6), 23.209 (10); Wilson–Hilferty is within 2 % at 1, 0.2 % at 10.
        assert_relative_eq!(chi2_99(1), 6.635, max_relative = 0.02);
        assert_relative_eq!(chi2_99(6), 16.812, max_relative = 3e-3);
        assert_relative_eq!(chi2_99(10), 23.209, max_relative = 2e-3);
    }
}
