//! The pair "spin analysis vs simulation" (issue 18) as evidence for the
//! refinement: each vehicle's separation speed and yaw rate from the spin
//! analysis (1.6) against those the run-out simulation needs to reach the
//! surveyed rest (`crash_core::simulate::case::simulation_pairs`).
//!
//! Each judged row of the pair becomes one more residual of the
//! refinement, r = sim(x) − spin(x), beside the site-against-damage pairs:
//!
//! - spin(x): 1.6a or 1.6b of the reconstruction at the inputs x (the
//!   run-out solution reads μ, θ, ψ_s, s_s, s_f, k, a, b…);
//! - sim(x): the inverse's answer at the nominal inputs, moved to first
//!   order with the inputs the simulation reads (the body and the
//!   trajectory's μ and θ): sim(x) = sim(x₀) + Σ_i S_i (x_i − x_i0), S_i by
//!   central differences of ± [`SLOPE_STEP`] sd, each side a fresh inverse
//!   started from the nominal answer. The inverse is not re-solved inside
//!   the iteration (1.4 ms each); an input it does not read has S_i = 0
//!   exactly. The surveyed poses are not inputs: their uncertainty is the
//!   survey's spread below.
//! - its spread: σ² = σ_inputs² (first order, as the other pairs) +
//!   σ_spin² + σ_sim² + σ_survey², the pair's stated spread (model priors
//!   `crash_core::agreement::SPIN_MODEL_ERROR`, `SIMULATION_MODEL_ERROR`,
//!   and the scene's `survey_uncertainty` through the inverse's Jacobian).
//!
//! In the verdict's test (C = J Jᵀ + M Mᵀ) the rows add: to J, their
//! response to the inputs; to M, one column per row for the two models'
//! priors, and for each vehicle three columns of the survey
//! (J_inv⁻¹ diag(σ_p, σ_p, σ_ψ), `InverseSolution::survey_columns`), so
//! that the survey's correlation of U_s and ψ̇_s is kept. The priors are
//! taken as independent of the site branch's (a choice: the spin analysis's
//! model error enters the site-against-damage yaw-rate pair through the
//! site branch's prior, drawn separately).
//!
//! A case without scene data has no rows, and its refinement is exactly
//! what it was before (the same arithmetic, bit for bit).

use super::{central_slopes, difference, Linearised, Problem};
use crate::inputs::Inputs;
use crash_core::agreement::{SimulationPair, SimulationQuantity};
use crash_core::case::Case;
use crash_core::reconstruct::Reconstruction;
use crash_core::scene::Scene;
use crash_core::simulate::case::{simulation_pairs, to_surveyed_rest, vehicle_setup};
use crash_core::units::Dimension;
use serde::Serialize;

/// Central-difference step of the simulation's slopes, in sd of the input:
/// large beside the inverse's own convergence (1 mm of residual, about
/// 10⁻³ of a typical slope's move), small beside the input's spread.
pub const SLOPE_STEP: f64 = 0.5;

/// One row of the pair as a residual of the refinement (SI).
#[derive(Clone, Debug)]
struct Row {
    pair: SimulationPair,
    /// ∂sim/∂x_i per unit of each input (SI), every input of the case.
    slope: Vec<f64>,
}

/// The simulation pair's rows of a refinement; empty without scene data.
#[derive(Clone, Debug, Default)]
pub(super) struct Rows {
    rows: Vec<Row>,
    /// Per vehicle with rows: the survey's columns (rows U_s, ψ̇_s).
    survey: Vec<(usize, [[f64; 3]; 2])>,
}

/// The value of the spin analysis's half at a reconstruction.
fn spin_value(rec: &Reconstruction, vehicle: usize, quantity: SimulationQuantity) -> Option<f64> {
    let r = rec.separation[vehicle].runout?;
    Some(match quantity {
        SimulationQuantity::SeparationSpeed => r.separation_speed,
        SimulationQuantity::SeparationYawRate => r.yaw_rate,
    })
}

impl Rows {
    /// The judged rows of the case's simulation pair at the nominal inputs,
    /// with the simulation's slopes over `inputs`.
    pub(super) fn new(case: &Case, inputs: &Inputs, scenes: &[Option<Scene>; 2]) -> Rows {
        if scenes.iter().all(Option::is_none) {
            return Rows::default();
        }
        let rec = crash_core::reconstruct::reconstruct(case);
        let check = simulation_pairs(case, &rec, scenes);
        let x0 = inputs.nominals();
        let mut out = Rows::default();
        for (vehicle, scene) in scenes.iter().enumerate() {
            let pairs: Vec<SimulationPair> = check.pairs.iter().filter(|p| p.vehicle == vehicle).copied().collect();
            let (Some(scene), false) = (scene, pairs.is_empty()) else {
                continue;
            };
            // The nominal answer, as `simulation_pairs` found it.
            let Some(runout) = rec.separation[vehicle].runout else {
                continue;
            };
            let course = rec.separation[vehicle].course.unwrap_or(scene.separation.heading);
            let guess = Some((runout.separation_speed, course, runout.yaw_rate));
            let Ok(fit) = to_surveyed_rest(case, vehicle, scene, guess) else {
                continue;
            };
            let setup = vehicle_setup(case, vehicle, Some(scene)).ok();
            let warm = Some((fit.speed, fit.course, fit.yaw_rate));
            let mut slopes = vec![[0.0; 2]; inputs.len()];
            for (i, input) in inputs.list.iter().enumerate() {
                if input.sd <= 0.0 {
                    continue;
                }
                let at = |x: f64| {
                    let mut c = case.clone();
                    let mut xs = x0.clone();
                    xs[i] = x;
                    inputs.set_all(&mut c, &xs);
                    c
                };
                let (a, b) = (
                    (x0[i] - SLOPE_STEP * input.sd).max(input.min),
                    (x0[i] + SLOPE_STEP * input.sd).min(input.max),
                );
                let (ca, cb) = (at(a), at(b));
                // An input the simulation does not read moves nothing.
                if vehicle_setup(&ca, vehicle, Some(scene)).ok() == setup
                    && vehicle_setup(&cb, vehicle, Some(scene)).ok() == setup
                {
                    continue;
                }
                let solved = |c: &Case| to_surveyed_rest(c, vehicle, scene, warm).ok().filter(|f| f.converged);
                if let (Some(fa), Some(fb), true) = (solved(&ca), solved(&cb), b > a) {
                    slopes[i] = [(fb.speed - fa.speed) / (b - a), (fb.yaw_rate - fa.yaw_rate) / (b - a)];
                }
            }
            for pair in pairs {
                let q = usize::from(pair.quantity == SimulationQuantity::SeparationYawRate);
                out.rows.push(Row {
                    pair,
                    slope: slopes.iter().map(|s| s[q]).collect(),
                });
            }
            let survey = &scene.survey;
            if let Some(c) = fit.survey_columns(survey.position, survey.heading) {
                out.survey.push((vehicle, [c[0], c[2]]));
            }
        }
        out
    }

    pub(super) fn len(&self) -> usize {
        self.rows.len()
    }

    pub(super) fn is_empty(&self) -> bool {
        self.rows.is_empty()
    }

    /// The dimension of row `k`.
    pub(super) fn dim(&self, k: usize) -> Dimension {
        self.rows[k].pair.quantity.dimension()
    }

    /// The pair's stated spread of row `k`, model priors ⊕ survey (SI).
    pub(super) fn stated(&self, k: usize) -> f64 {
        self.rows[k].pair.sigma
    }

    /// The simulation's value of row `k` at x, first order (SI).
    fn simulation(&self, k: usize, x: &[f64], x0: &[f64]) -> f64 {
        let row = &self.rows[k];
        let moved: f64 = row
            .slope
            .iter()
            .zip(x.iter().zip(x0))
            .map(|(s, (x, x0))| s * (x - x0))
            .sum();
        row.pair.simulation + moved
    }

    /// sim(x) − spin(x) of every row (SI); `None` where the spin analysis
    /// has no solution at x.
    pub(super) fn values(&self, x: &[f64], x0: &[f64], rec: &Reconstruction) -> Vec<Option<f64>> {
        (0..self.rows.len())
            .map(|k| {
                let p = &self.rows[k].pair;
                let spin = spin_value(rec, p.vehicle, p.quantity)?;
                Some(difference(self.dim(k), self.simulation(k, x, x0), spin))
            })
            .collect()
    }

    /// The rows' columns of the verdict's model-error matrix M: the two
    /// models' priors, one column per row, and the survey's three columns
    /// per vehicle; `pairs` rows of zeros (the other pairs) first.
    fn model_columns(&self, pairs: usize) -> Vec<Vec<f64>> {
        let m = pairs + self.rows.len();
        let mut out = Vec::new();
        for (k, row) in self.rows.iter().enumerate() {
            let mut col = vec![0.0; m];
            col[pairs + k] = row.pair.model_sigma;
            out.push(col);
        }
        for (vehicle, columns) in &self.survey {
            // Column j: one sd of survey measurement j (rest X, Y, ψ).
            for j in 0..3 {
                let mut col = vec![0.0; m];
                for (k, row) in self.rows.iter().enumerate() {
                    if row.pair.vehicle == *vehicle {
                        let q = usize::from(row.pair.quantity == SimulationQuantity::SeparationYawRate);
                        col[pairs + k] = columns[q].get(j).copied().unwrap_or(0.0);
                    }
                }
                if col.iter().any(|v| *v != 0.0) {
                    out.push(col);
                }
            }
        }
        out
    }

    /// "separation speed, vehicle 1 (spin analysis vs simulation)".
    pub(super) fn names(&self) -> Vec<String> {
        self.rows
            .iter()
            .map(|r| {
                format!(
                    "{}, vehicle {} (spin analysis vs simulation)",
                    r.pair.quantity.name(),
                    r.pair.vehicle + 1
                )
            })
            .collect()
    }
}

/// Extend the verdict's linearised rows at z with the simulation pair's:
/// their values `r`, their response to the inputs `jac` (per sd, by the
/// other rows' finite-difference rule, `super::central_slopes`), and the
/// model-error columns (the existing ones padded with zeros). `None` when
/// a row has no value at z. Nothing changes without rows.
pub(super) fn extend_test(pb: &mut Problem, z: &[f64], test: &mut Linearised) -> Option<()> {
    if pb.simulation.is_empty() {
        return Some(());
    }
    let at = |pb: &mut Problem, z: &[f64]| -> Vec<Option<f64>> {
        let x = pb.x(z);
        let rec = pb.ev.eval(&x);
        pb.simulation
            .values(&x, &pb.x0, &rec)
            .into_iter()
            .map(|v| v.filter(|v| v.is_finite()))
            .collect()
    };
    let y0 = at(pb, z);
    let r0: Vec<f64> = y0.iter().copied().collect::<Option<_>>()?;
    let dims: Vec<Dimension> = (0..y0.len()).map(|k| pb.simulation.dim(k)).collect();
    let rows = central_slopes(pb, z, &y0, at, |k, hi, lo| difference(dims[k], hi, lo));
    let own = pb.simulation.model_columns(test.r.len());
    test.extend(r0, rows, own);
    Some(())
}

/// One row of the simulation pair before and after the refinement, in case
/// units: `nominal`, the judged row at the nominal inputs as `crash run
/// --json` writes it (its `sigma` the pair's stated spread: both models'
/// priors and the survey's); `input_spread`, the part of σ propagated from
/// the stated inputs (first order); `spread`, the refinement's σ,
/// √(sigma² + input_spread²); `after`, the row at the refined inputs.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SimulationChange {
    pub nominal: crash_outputs::simulation::SimulationRow,
    pub input_spread: f64,
    pub spread: f64,
    pub after: Halves,
}

/// The halves of a row at the refined inputs and their difference,
/// simulation − spin analysis (the simulation moved to first order);
/// `None` where the spin analysis has no solution there.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Halves {
    pub spin: Option<f64>,
    pub simulation: f64,
    pub difference: Option<f64>,
}

impl Rows {
    /// Each row before and after (`x`, `rec` the refined inputs and their
    /// reconstruction; `sigma`, `propagated` the rows' spreads, SI).
    pub(super) fn changes(
        &self,
        case: &Case,
        (x, x0, rec): (&[f64], &[f64], &Reconstruction),
        sigma: &[f64],
        propagated: &[f64],
    ) -> Vec<SimulationChange> {
        let out = crash_outputs::Out(case.units);
        let after = self.values(x, x0, rec);
        let check = crash_core::simulate::case::SimulationCheck {
            pairs: self.rows.iter().map(|r| r.pair).collect(),
            not_judged: Vec::new(),
        };
        let (nominal, _) = crash_outputs::simulation::rows(out, &check);
        nominal
            .into_iter()
            .enumerate()
            .map(|(k, nominal)| {
                let p = &self.rows[k].pair;
                let c = |v: f64| out.dim(v, p.quantity.dimension());
                SimulationChange {
                    nominal,
                    input_spread: c(propagated[k]),
                    spread: c(sigma[k]),
                    after: Halves {
                        spin: spin_value(rec, p.vehicle, p.quantity).map(c),
                        simulation: c(self.simulation(k, x, x0)),
                        difference: after[k].map(c),
                    },
                }
            })
            .collect()
    }
}

/// [`super::refine`] with the case's surveyed scenes: the refined inputs
/// reconcile the pair "spin analysis vs simulation" too, with its stated
/// spread. Without scene data (`[None, None]`) it is [`super::refine`],
/// bit for bit.
pub fn refine_surveyed(case: &Case, scenes: &[Option<Scene>; 2]) -> Result<super::Refinement, crate::Error> {
    super::refine_with(case, scenes)
}
