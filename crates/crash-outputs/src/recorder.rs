//! The recorder's triples (issue 12) as plain data in case units: each
//! recorded value against the site branch's (2.1, 2.3) and the damage
//! branch's (5.1, 4.6a,b), judged by `crash_core::edr::judge_recorder`
//! against the recorder's accuracy and the branch's model error, and the
//! momentum surplus of a recorded impact speed. The JSON result writes them
//! under `recorder_checks` and `recorder_surplus` (beside the contract's
//! `pairs`, whose rows are site against damage), the reports as a table.

use crate::quantities::{Field, Section, VehicleGet};
use crate::Out;
use crash_core::edr::{RecorderCheck, DIMENSION};
use serde::Serialize;

/// One row of a triple, case units.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RecorderRow {
    /// The quantity and vehicle, e.g. "impact speed, vehicle 1".
    pub quantity: String,
    /// 1 or 2.
    pub vehicle: usize,
    /// "impact_speed", "delta_v_longitudinal" or "delta_v_lateral".
    pub key: &'static str,
    /// The recorder's value.
    pub recorder: f64,
    /// Its standard uncertainty (Part 563's, or the case's).
    pub recorder_sigma: f64,
    /// The site branch's value.
    pub site: Option<f64>,
    /// The damage branch's value.
    pub damage: Option<f64>,
    /// site − recorder.
    pub site_difference: Option<f64>,
    /// k σ of the site check.
    pub site_limit: Option<f64>,
    /// |site − recorder| > its limit.
    pub site_disagrees: Option<bool>,
    /// damage − recorder.
    pub damage_difference: Option<f64>,
    /// k σ of the damage check.
    pub damage_limit: Option<f64>,
    /// |damage − recorder| > its limit.
    pub damage_disagrees: Option<bool>,
    /// The site value is the recorder's (a run-out was missing): not judged.
    pub site_from_recorder: bool,
    /// The site branch's equation.
    pub site_equation: &'static str,
    /// The damage branch's equation.
    pub damage_equation: &'static str,
    /// The case unit ("mph").
    pub unit: &'static str,
}

/// The momentum surplus of one recorded impact speed, case units.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SurplusRow {
    /// The vehicle whose impact speed is recorded (1 or 2).
    pub vehicle: usize,
    /// Its recorded impact speed.
    pub recorded_speed: f64,
    /// The other vehicle (2 or 1).
    pub other_vehicle: usize,
    /// The other's impact speed from momentum with the recorded one.
    pub other_speed: f64,
    /// The momentum left across the other's course, as a speed (0 when all agree).
    pub residual: f64,
    /// k σ of the residual.
    pub limit: Option<f64>,
    /// |residual| > limit.
    pub disagrees: Option<bool>,
    /// The case unit.
    pub unit: &'static str,
}

/// The rows of a [`RecorderCheck`] in case units.
pub fn rows(out: Out, check: &RecorderCheck) -> (Vec<RecorderRow>, Vec<SurplusRow>) {
    let c = |x: f64| out.dim(x, DIMENSION);
    let unit = out.symbol(DIMENSION);
    let rows = check
        .rows
        .iter()
        .map(|r| RecorderRow {
            quantity: format!("{}, vehicle {}", r.quantity.name(), r.vehicle + 1),
            vehicle: r.vehicle + 1,
            key: r.quantity.key(),
            recorder: c(r.recorder),
            recorder_sigma: c(r.recorder_sigma),
            site: r.site.map(c),
            damage: r.damage.map(c),
            site_difference: r.site_check.map(|j| c(j.difference)),
            site_limit: r.site_check.map(|j| c(j.limit)),
            site_disagrees: r.site_check.map(|j| j.disagrees),
            damage_difference: r.damage_check.map(|j| c(j.difference)),
            damage_limit: r.damage_check.map(|j| c(j.limit)),
            damage_disagrees: r.damage_check.map(|j| j.disagrees),
            site_from_recorder: r.site_from_recorder,
            site_equation: r.quantity.site_equation(),
            damage_equation: r.quantity.damage_equation(r.vehicle),
            unit,
        })
        .collect();
    let surplus = check
        .surplus
        .iter()
        .map(|s| SurplusRow {
            vehicle: s.known + 1,
            recorded_speed: c(s.known_speed),
            other_vehicle: 2 - s.known,
            other_speed: c(s.other_speed),
            residual: c(s.residual),
            limit: s.check.map(|j| c(j.limit)),
            disagrees: s.check.map(|j| j.disagrees),
            unit,
        })
        .collect();
    (rows, surplus)
}

/// A number of a triple's row (SI), read from `crash_core::edr::RecorderRow`.
pub type RowNumber = fn(&crash_core::edr::RecorderRow) -> Option<f64>;
/// A flag of a triple's row.
pub type RowFlag = fn(&crash_core::edr::RecorderRow) -> Option<bool>;
/// A number of a momentum surplus (SI).
pub type SurplusNumber = fn(&crash_core::edr::MomentumSurplus) -> Option<f64>;
/// A flag of a momentum surplus.
pub type SurplusFlag = fn(&crash_core::edr::MomentumSurplus) -> Option<bool>;

/// The numbers of a triple's row, by their `recorder_checks` key: the
/// batch's columns `v1_impact_speed_recorder_mph`, … (`site` and `damage`
/// of the impact speed are the columns `impact_speed` and
/// `impact_speed_damage` already: `repeated` is true for them).
/// (key, repeated for the impact speed, getter.)
#[rustfmt::skip]
pub const ROW_NUMBERS: &[(&str, bool, RowNumber)] = &[
    ("recorder", false, |r| Some(r.recorder)),
    ("recorder_sigma", false, |r| Some(r.recorder_sigma)),
    ("site", true, |r| r.site),
    ("damage", true, |r| r.damage),
    ("site_difference", false, |r| r.site_check.map(|j| j.difference)),
    ("site_limit", false, |r| r.site_check.map(|j| j.limit)),
    ("damage_difference", false, |r| r.damage_check.map(|j| j.difference)),
    ("damage_limit", false, |r| r.damage_check.map(|j| j.limit)),
];

/// The flags of a triple's row, by their `recorder_checks` key (`true` /
/// `false`); `site_from_recorder` only for the impact speed (the only
/// quantity it can be true of): (key, impact speed only, getter).
#[rustfmt::skip]
pub const ROW_FLAGS: &[(&str, bool, RowFlag)] = &[
    ("site_disagrees", false, |r| r.site_check.map(|j| j.disagrees)),
    ("damage_disagrees", false, |r| r.damage_check.map(|j| j.disagrees)),
    ("site_from_recorder", true, |r| Some(r.site_from_recorder)),
];

/// The numbers of a recorded impact speed's momentum surplus, by their
/// `recorder_surplus` key (`recorded_speed` is the row's `recorder`).
#[rustfmt::skip]
pub const SURPLUS_NUMBERS: &[(&str, SurplusNumber)] = &[
    ("other_speed", |s| Some(s.other_speed)),
    ("residual", |s| Some(s.residual)),
    ("limit", |s| s.check.map(|j| j.limit)),
];

/// The flags of a momentum surplus, by their `recorder_surplus` key.
#[rustfmt::skip]
pub const SURPLUS_FLAGS: &[(&str, SurplusFlag)] = &[
    ("disagrees", |s| s.check.map(|j| j.disagrees)),
];

/// U_s of a vehicle whose separation speed was missing, solved from
/// momentum with the other's recorded impact speed
/// (`Reconstruction::separation_speed_from_momentum`): the JSON's
/// `vehicles[].separation_speed_from_momentum` and the batch's
/// `v1_separation_speed_from_momentum_mph`, null without a recorder.
///
/// Not a row of [`crate::quantities::VEHICLE`]: that list is also the Monte
/// Carlo's outputs, and this value exists only for a recorder case with a
/// missing run-out (the reports show it in the recorder's section).
pub static SEPARATION_FROM_MOMENTUM: Field<VehicleGet> = Field {
    key: "separation_speed_from_momentum",
    label: "U_s, separation speed from momentum with the recorded impact speed",
    eq: "2.1",
    dim: DIMENSION,
    section: Section::None,
    group: None,
    get: |r, i| r.separation_speed_from_momentum[i],
};
