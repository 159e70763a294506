//! The calculation written out: for every computed quantity, its equation
//! number, the formula, the formula with the case's values substituted (in
//! the case's units, with the unit conversions written as numbers) and the
//! result, as a reviewer would check it by hand against the paper.
//!
//! The results are the reconstruction's own (formatted as the readable
//! report formats them); the substituted values are the inputs as given and
//! the earlier results carried to four significant figures, so that
//! evaluating a substitution gives its printed result to within rounding
//! (a test evaluates every one). Angles in substitutions carry a `°`
//! (degrees, converted to radians inside the trigonometric functions);
//! yaw rates carry `°/s`. Substitutions use `×`, `/`, `+`, `−`, `²`, `√`,
//! `sin`, `cos`, `tan`, `atan2`, `max`, `min` and brackets `()`, `[]`, `{}`.
//!
//! Each step is data: a `Def` names its formula (from [`crate::formulas`])
//! and what it computes, and a small function fills in the substitution,
//! the result and the note from what that step reads, or says that the step
//! does not apply. The tables of each section, in the program's order:
//! `separation` (1.1–1.9), `momentum` (2.1–2.7), `crush` (the damage of
//! each vehicle, 3.2–4.5) and `dynamics` (3.4, 4.3–5.1).

mod crush;
mod dynamics;
mod momentum;
mod separation;
mod values;

use crate::formulas::{self, Formula};
use crate::quantities::{CASE, VEHICLE};
use crash_core::case::{Case, Vehicle};
use crash_core::reconstruct::{DamageVehicle, Reconstruction, Separation};
use crash_core::units::UnitSystem;
use crash_outputs::Out;

pub(crate) use values::main_profile;
use values::{g, n, p};

/// One line of the calculation: given / formula / substitution / result.
#[derive(Clone, Debug, PartialEq)]
pub struct Step {
    /// The paper's equation number ("2.1a"), or "" for a quantity it does not number.
    pub eq: &'static str,
    /// 0 or 1 for a vehicle's quantity.
    pub vehicle: Option<usize>,
    /// What is computed: the report's label, with the vehicle's name.
    pub quantity: String,
    /// The formula in the paper's symbols.
    pub formula: String,
    /// The formula with the values put in; empty when the value is taken
    /// (given in the case, or carried over) rather than computed.
    pub substitution: String,
    /// The result with its unit, as the readable report prints it.
    pub result: String,
    /// Units and constants of the substitution, or where a value came from.
    pub note: String,
}

/// Every step of the calculation of `rec` (in its own mode), in the order
/// the program computes them: separation, momentum, damage.
pub fn steps(case: &Case, rec: &Reconstruction) -> Vec<Step> {
    let x = Ctx {
        case,
        rec,
        o: Out(case.units),
        us: case.units == UnitSystem::Us,
    };
    let mut out = Vec::new();
    for i in 0..2 {
        separation::steps(&x, i, &mut out);
    }
    momentum::steps(&x, &mut out);
    dynamics::steps(&x, &mut out);
    out
}

/// The clock reading of a PDOF as the reports print it: "65° (2:10 o'clock)".
pub fn pdof_words(pdof: f64) -> String {
    format!("{:.0}° ({})", pdof.to_degrees(), crate::quantities::clock_words(pdof))
}

/// What a step computes, for its label.
#[derive(Clone, Copy, Debug)]
enum Quantity {
    /// A per-vehicle output, as [`VEHICLE`] labels it (by key).
    Vehicle(&'static str),
    /// A per-vehicle output for one part of a damage: its label, then `{part}`.
    Part(&'static str),
    /// A whole-case output, as [`CASE`] labels it (by group and key).
    Case(Option<&'static str>, &'static str),
    /// Words of the step's own, `{name}`s filled as in the formula.
    Words(&'static str),
}

/// One step of the calculation as data: its formula, what it computes, and
/// how it is filled in from what it reads (`None`: the step does not
/// apply). `F` is a function of the section's context, such as [`OnFill`].
struct Def<F> {
    formula: Formula,
    quantity: Quantity,
    fill: F,
}

/// How a step about one vehicle is filled in.
type OnFill = fn(&On<'_>) -> Option<Fill>;

/// What a [`Def`] needs from the case: the substitution ("" when the value
/// is taken, not computed), the result, the note, and the values of the
/// formula's `{name}`s beyond `{k}`.
struct Fill {
    substitution: String,
    result: String,
    note: String,
    vars: Vec<(&'static str, String)>,
}

impl Fill {
    fn new(substitution: impl Into<String>, result: String, note: impl Into<String>) -> Fill {
        Fill {
            substitution: substitution.into(),
            result,
            note: note.into(),
            vars: Vec::new(),
        }
    }
    /// A value taken rather than computed: no substitution.
    fn taken(result: String, note: impl Into<String>) -> Fill {
        Fill::new("", result, note)
    }
    /// The value of the formula's (and the label's) `{name}`.
    fn with(mut self, name: &'static str, value: impl Into<String>) -> Fill {
        self.vars.push((name, value.into()));
        self
    }
}

/// The label and equation of a per-vehicle output, from [`VEHICLE`].
fn vehicle_label(key: &str) -> (&'static str, &'static str) {
    VEHICLE
        .iter()
        .find(|f| f.key == key && (f.group.is_none() || f.group == Some("spin")))
        .map(|f| (f.label.trim(), f.eq))
        .unwrap_or((" ", ""))
}

/// The label of a whole-case output, from [`CASE`] (`group` for nested keys).
fn case_label(group: Option<&str>, key: &str) -> &'static str {
    CASE.iter()
        .find(|f| f.key == key && f.group == group)
        .map(|f| f.label)
        .unwrap_or("")
}

/// The case, its reconstruction and its units: what every step reads.
struct Ctx<'a> {
    case: &'a Case,
    rec: &'a Reconstruction,
    o: Out,
    us: bool,
}

/// One vehicle of the case, for the steps about it.
#[derive(Clone, Copy)]
struct On<'a> {
    x: &'a Ctx<'a>,
    i: usize,
}

impl<'a> On<'a> {
    fn v(&self) -> &'a Vehicle {
        &self.x.case.vehicles[self.i]
    }
    fn sep(&self) -> &'a Separation {
        &self.x.rec.separation[self.i]
    }
    fn dmg(&self) -> &'a DamageVehicle {
        &self.x.rec.damage.vehicles[self.i]
    }
}

impl Ctx<'_> {
    /// The steps of `defs` that apply to `c`, about `vehicle` (its number
    /// fills `{k}`, its name ends the label) or the whole case.
    fn walk<C, F: Fn(&C) -> Option<Fill>>(&self, out: &mut Vec<Step>, defs: &[Def<F>], vehicle: Option<usize>, c: &C) {
        for d in defs {
            if let Some(fill) = (d.fill)(c) {
                out.push(self.step(d, vehicle, fill));
            }
        }
    }

    fn step<F>(&self, d: &Def<F>, vehicle: Option<usize>, fill: Fill) -> Step {
        let mut vars = Vec::with_capacity(fill.vars.len() + 1);
        vars.extend(vehicle.map(|i| ("k", (i + 1).to_string())));
        vars.extend(fill.vars);
        let label = match d.quantity {
            Quantity::Vehicle(key) => vehicle_label(key).0.to_string(),
            Quantity::Part(key) => format!("{}{{part}}", vehicle_label(key).0),
            Quantity::Case(group, key) => case_label(group, key).to_string(),
            Quantity::Words(words) => words.to_string(),
        };
        let quantity = formulas::fill(&label, &vars);
        Step {
            eq: d.formula.eq,
            vehicle,
            quantity: match vehicle {
                Some(i) => format!("{quantity} — {}", self.case.vehicles[i].name),
                None => quantity,
            },
            formula: d.formula.fill(&vars),
            substitution: fill.substitution,
            result: fill.result,
            note: fill.note,
        }
    }
}
