//! The pair-agreement check as plain data, case units: how each pair was
//! judged and, for the pairs that disagree, the inputs that would move them
//! most; the combined best estimates of the paired quantities.
//!
//! The verdicts come from `crash_core::agreement`; the drivers need finite
//! differences over the inputs, which `crash-mc` computes: the command
//! layer fills [`AgreementNotes`] and passes it to the reports
//! (`crash-report` writes it as text and HTML).

use crash_core::agreement::{verdicts, Verdict};
use crash_core::case::Case;
use crash_core::reconstruct::Reconstruction;
use crash_core::units::{LengthKind, UnitSystem};
use serde::Serialize;

/// Which spreads the drivers are scaled by.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Basis {
    /// The case's stated uncertainties (which also widen each pair's σ).
    Stated,
    /// Typical measurement uncertainties: the case states none (docs/output.md).
    #[default]
    Typical,
}

/// The judged pairs of one reconstruction and what would move them.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct AgreementNotes {
    /// Which spreads the drivers are scaled by.
    pub basis: Basis,
    /// k: a pair disagrees beyond k σ.
    pub sigmas: f64,
    /// Every pair with both halves, in the order of `Reconstruction::pairs()`.
    pub pairs: Vec<PairNote>,
    /// The case file as the user named it, for the `crash refine` suggestion
    /// (`None`: "CASE").
    pub case_path: Option<String>,
    /// The combined best estimates of the paired quantities (crash-mc's
    /// `combine`), the answer first; empty when not computed.
    pub combined: Vec<CombinedRow>,
    /// True when the case states no uncertain input: the combined
    /// estimates weigh the model-error priors alone.
    pub combined_inputs_exact: bool,
}

/// One combined best estimate, case units: each line of evidence with its
/// total sd (model-error prior and the stated inputs' spread), the site
/// branch's weight, the combination with its sd and 95 % interval.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct CombinedRow {
    /// The pair's plain name, e.g. "impact speed, vehicle 1".
    pub quantity: String,
    /// The case unit ("mph", "deg", "" for a pure number).
    pub unit: &'static str,
    /// The site branch's value.
    pub site: f64,
    /// Its total sd.
    pub site_sd: f64,
    /// The damage branch's value.
    pub damage: f64,
    /// Its total sd.
    pub damage_sd: f64,
    /// Weight of the site value, in [0, 1].
    pub site_weight: f64,
    /// The combined estimate.
    pub combined: f64,
    /// Its sd.
    pub sd: f64,
    /// The 95 % interval's low end, combined − 1.96 sd.
    pub low95: f64,
    /// The 95 % interval's high end, combined + 1.96 sd.
    pub high95: f64,
}

/// One judged pair, case units: its name, its unit and the verdict in
/// that unit (written flat: `site`, `damage`, `difference`, `model_sigma`,
/// `input_sigma`, `sigma`, `limit`, `disagrees`), and what would move it.
/// Readers name the verdict (`note.verdict.limit`): no `Deref`, so that a
/// field's owner shows where it is read.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PairNote {
    /// As `Reconstruction::pairs()` names it.
    pub quantity: String,
    /// The case unit of both halves.
    pub unit: String,
    /// The verdict in the case unit ([`Verdict::map`]).
    #[serde(flatten)]
    pub verdict: Verdict,
    /// The inputs that would move damage − site most, largest first.
    pub drivers: Vec<Driver>,
}

/// One input's pull on a pair's difference.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Driver {
    /// The case-file path, e.g. `vehicle[1].damage.stiffness.B`.
    pub input: String,
    /// The input's case unit ("" for a pure number).
    pub unit: String,
    /// The spread used: the stated sd, or the typical measurement uncertainty.
    pub sd: f64,
    /// The change of damage − site for +1 sd of the input (pair unit).
    pub effect: f64,
}

impl PairNote {
    /// A judged pair from its verdict, without drivers.
    pub fn from_verdict(units: UnitSystem, v: &Verdict) -> PairNote {
        let dim = v.kind.dimension();
        PairNote {
            quantity: crate::pair_quantity(v.kind, v.vehicle),
            unit: units.symbol(dim, LengthKind::Vehicle).to_string(),
            verdict: v.map(|x| units.from_si(x, dim, LengthKind::Vehicle)),
            drivers: Vec::new(),
        }
    }
}

impl AgreementNotes {
    /// The verdicts of a reconstruction against the model errors alone (what
    /// `crash-core`'s warning says), without drivers.
    pub fn of(case: &Case, rec: &Reconstruction) -> AgreementNotes {
        let options = &case.options.agreement;
        AgreementNotes {
            basis: Basis::Typical,
            sigmas: options.sigmas,
            pairs: verdicts(rec, options, None)
                .iter()
                .flatten()
                .map(|v| PairNote::from_verdict(case.units, v))
                .collect(),
            case_path: None,
            combined: Vec::new(),
            combined_inputs_exact: true,
        }
    }

    /// The pairs that disagree.
    pub fn disagreeing(&self) -> impl Iterator<Item = &PairNote> {
        self.pairs.iter().filter(|p| p.verdict.disagrees)
    }
}
