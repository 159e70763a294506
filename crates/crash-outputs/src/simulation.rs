//! The pair "spin analysis vs simulation" (issue 18) as plain data in case
//! units: each vehicle's separation speed and yaw rate from the spin
//! analysis (1.6) against those the run-out simulation needs to reach the
//! surveyed rest, judged by `crash_core::agreement::judge_simulation`. The
//! JSON result writes it under `simulation_pairs` (beside the contract's
//! `pairs`, whose rows are site against damage), the reports as a table.

use crate::Out;
use crash_core::simulate::case::SimulationCheck;
use serde::Serialize;

/// One judged row, case units.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SimulationRow {
    /// The quantity and vehicle, e.g. "separation speed, vehicle 1".
    pub quantity: String,
    /// 1 or 2.
    pub vehicle: usize,
    /// "separation_speed" or "separation_yaw_rate".
    pub key: &'static str,
    /// The spin analysis's value (1.6a or 1.6b).
    pub spin: f64,
    /// The value the simulation needs to reach the surveyed rest.
    pub simulation: f64,
    /// simulation − spin.
    pub difference: f64,
    /// σ of the difference: the two models' priors and the survey's spread.
    pub sigma: f64,
    /// The survey's part of σ, when known.
    pub survey_sigma: Option<f64>,
    /// k σ.
    pub limit: f64,
    /// |difference| > limit.
    pub disagrees: bool,
    /// The case unit ("mph", "deg/s").
    pub unit: &'static str,
    /// The spin analysis's equation.
    pub spin_equation: &'static str,
}

/// A vehicle that has a surveyed rest but no judged row, and why.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct NotJudged {
    /// 1 or 2.
    pub vehicle: usize,
    /// Why not, naming what is missing.
    pub reason: String,
}

/// The rows of a [`SimulationCheck`] in case units, and the vehicles not judged.
pub fn rows(out: Out, check: &SimulationCheck) -> (Vec<SimulationRow>, Vec<NotJudged>) {
    let rows = check
        .pairs
        .iter()
        .map(|p| {
            let dim = p.quantity.dimension();
            let c = |x: f64| out.dim(x, dim);
            SimulationRow {
                quantity: format!("{}, vehicle {}", p.quantity.name(), p.vehicle + 1),
                vehicle: p.vehicle + 1,
                key: p.quantity.key(),
                spin: c(p.spin),
                simulation: c(p.simulation),
                difference: c(p.difference),
                sigma: c(p.sigma),
                survey_sigma: p.survey_sigma.map(c),
                limit: c(p.limit),
                disagrees: p.disagrees,
                unit: out.symbol(dim),
                spin_equation: p.quantity.spin_equation(),
            }
        })
        .collect();
    let not = check
        .not_judged
        .iter()
        .map(|(i, why)| NotJudged {
            vehicle: i + 1,
            reason: why.clone(),
        })
        .collect();
    (rows, not)
}
