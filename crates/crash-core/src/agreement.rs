//! Pair agreement: do the two halves of each paired output (site data,
//! eqs. 1–2, against damage data, eqs. 3–5) agree within what the two
//! branches' model errors — and, where it is known, the inputs' stated
//! uncertainty — let them differ?
//!
//! The paper leaves the expected agreement "to be found by experience"
//! (text after its six extra pairs). Here a pair disagrees when
//!
//! |damage − site| > k σ,  σ = √(σ_site² + σ_damage² + σ_inputs²),
//!
//! with each branch's model error σ_branch = max(relative × |its value|,
//! absolute) ([`ModelError`]), σ_inputs the first-order spread of the
//! difference propagated from the case's uncertain inputs (given by the
//! caller: `crash-mc` computes it; 0 here), and k = [`AgreementOptions::sigmas`]
//! (2 by default). Only the pairs with both halves count; angles are
//! compared wrapped to (−180°, 180°].
//!
//! [`check`] runs at the end of every reconstruction: it reads the pairs
//! straight from the result ([`pair_values`], no allocation) and adds one
//! `pairs_disagree` warning naming every pair that disagrees (allocating
//! only then). The default model errors and their sources are in
//! `docs/output.md` ([`DEFAULT_TOLERANCES`]); `[options]` `agreement_sigmas`
//! and `[options.model_error]` change them.

use crate::case::{Case, Mode, StiffnessSource, Vehicle};
use crate::reconstruct::Reconstruction;
use crate::trig;
use crate::units::{Dimension, LengthKind, UnitSystem, DEGREE, MPH, POUND_FORCE};
use crate::warning::Code;
use crate::warning::Warning;
use serde::Serialize;

/// The stable code of the warning [`check`] adds.
pub const CODE: Code = Code::PairsDisagree;

/// The kinds of paired output, one per family of rows of
/// [`Reconstruction::pairs`] (a per-vehicle kind has a row per vehicle).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PairKind {
    /// ψ̇_s from the run-out (1.6b) against ψ̇'_s from the damage (4.6c).
    SeparationYawRate,
    /// F, peak force from momentum (2.5), against F_c', crush force (3.5).
    ImpactForce,
    /// U_Δs (2.6) against U'_Δs (4.6d).
    CentroidSeparationSpeed,
    /// ε from the trajectories (2.7) against ε' from the crush (3.4).
    Restitution,
    /// U_o (2.1) against U'_o (5.1).
    ImpactSpeed,
    /// U_Δo (2.2) against 2.2 with the 5.1 speeds.
    ClosingSpeed,
    /// U_Δ (2.3) against U'_Δ (4.6a,b).
    DeltaV,
    /// ξ_r from the momentum PDOF (2.4) against the estimated PDOF.
    ForceAngle,
}

/// Number of [`PairKind`]s.
pub const KINDS: usize = 8;

/// The keys of `[options.model_error]`, in the order of [`PairKind::ALL`].
const KEYS: [&str; KINDS] = [
    "separation_yaw_rate",
    "impact_force",
    "centroid_separation_speed",
    "restitution",
    "impact_speed",
    "closing_speed",
    "delta_v",
    "force_angle",
];

/// Number of rows of [`Reconstruction::pairs`].
pub const PAIR_COUNT: usize = 13;

/// The rows of [`Reconstruction::pairs`], in the paper's order: each kind
/// and its vehicle (0, 1) or `None` for a quantity of the whole impact.
pub const PAIR_ROWS: [(PairKind, Option<usize>); PAIR_COUNT] = {
    use PairKind::*;
    [
        (SeparationYawRate, Some(0)),
        (SeparationYawRate, Some(1)),
        (ImpactForce, Some(0)),
        (ImpactForce, Some(1)),
        (CentroidSeparationSpeed, None),
        (Restitution, None),
        (ImpactSpeed, Some(0)),
        (ImpactSpeed, Some(1)),
        (ClosingSpeed, None),
        (DeltaV, Some(0)),
        (DeltaV, Some(1)),
        (ForceAngle, Some(0)),
        (ForceAngle, Some(1)),
    ]
};

impl PairKind {
    /// Every kind, in the order of [`PAIR_ROWS`].
    pub const ALL: [PairKind; KINDS] = [
        PairKind::SeparationYawRate,
        PairKind::ImpactForce,
        PairKind::CentroidSeparationSpeed,
        PairKind::Restitution,
        PairKind::ImpactSpeed,
        PairKind::ClosingSpeed,
        PairKind::DeltaV,
        PairKind::ForceAngle,
    ];

    /// Position in [`PairKind::ALL`] (and in [`AgreementOptions::tolerances`]).
    pub const fn index(self) -> usize {
        self as usize
    }

    /// The key of `[options.model_error]`.
    pub const fn key(self) -> &'static str {
        KEYS[self as usize]
    }

    /// The kind whose [`PairKind::key`] is `key`.
    pub fn from_key(key: &str) -> Option<PairKind> {
        PairKind::ALL.into_iter().find(|k| k.key() == key)
    }

    /// The quantity's plain name, e.g. "impact speed" ([`row_name`] adds
    /// the vehicle).
    pub const fn name(self) -> &'static str {
        match self {
            PairKind::SeparationYawRate => "separation yaw rate",
            PairKind::ImpactForce => "impact force",
            PairKind::CentroidSeparationSpeed => "separation speed at the crush centroids",
            PairKind::Restitution => "coefficient of restitution",
            PairKind::ImpactSpeed => "impact speed",
            PairKind::ClosingSpeed => "closing speed",
            PairKind::DeltaV => "delta-V",
            PairKind::ForceAngle => "force angle from normal",
        }
    }

    /// The dimension of both halves.
    pub const fn dimension(self) -> Dimension {
        match self {
            PairKind::SeparationYawRate => Dimension::YawRate,
            PairKind::ImpactForce => Dimension::Force,
            PairKind::Restitution => Dimension::Ratio,
            PairKind::ForceAngle => Dimension::Angle,
            PairKind::CentroidSeparationSpeed | PairKind::ImpactSpeed | PairKind::ClosingSpeed | PairKind::DeltaV => {
                Dimension::Speed
            }
        }
    }

    /// The equation of the site half.
    pub const fn site_equation(self) -> &'static str {
        match self {
            PairKind::SeparationYawRate => "1.6b",
            PairKind::ImpactForce => "2.5",
            PairKind::CentroidSeparationSpeed => "2.6",
            PairKind::Restitution => "2.7",
            PairKind::ImpactSpeed => "2.1",
            PairKind::ClosingSpeed => "2.2",
            PairKind::DeltaV => "2.3",
            PairKind::ForceAngle => "2.4",
        }
    }

    /// The equation of the damage half (4.6a for vehicle 1's delta-V, 4.6b for 2's).
    pub const fn damage_equation(self, vehicle: Option<usize>) -> &'static str {
        match self {
            PairKind::SeparationYawRate => "4.6c",
            PairKind::ImpactForce => "3.5",
            PairKind::CentroidSeparationSpeed => "4.6d",
            PairKind::Restitution => "3.4",
            PairKind::ImpactSpeed => "5.1",
            PairKind::ClosingSpeed => "2.2+5.1",
            PairKind::DeltaV => match vehicle {
                Some(1) => "4.6b",
                _ => "4.6a",
            },
            PairKind::ForceAngle => "examination",
        }
    }
}

/// One row of the paired outputs without its name: which pair, and its two
/// halves (SI), `None` where the case does not allow the value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PairValues {
    /// Which pair.
    pub kind: PairKind,
    /// The vehicle (0, 1) of a per-vehicle pair; `None` for the whole impact.
    pub vehicle: Option<usize>,
    /// The half from site data (eqs. 1–2).
    pub site: Option<f64>,
    /// The half from damage data (eqs. 3–5).
    pub damage: Option<f64>,
}

/// The paired outputs of a result, in the order of [`PAIR_ROWS`], read
/// without allocating (the source of [`Reconstruction::pairs`]).
pub fn pair_values(rec: &Reconstruction) -> [PairValues; PAIR_COUNT] {
    PAIR_ROWS.map(|(kind, vehicle)| {
        let (site, damage) = halves(rec, kind, vehicle);
        PairValues {
            kind,
            vehicle,
            site,
            damage,
        }
    })
}

/// The site and damage halves of one row of [`PAIR_ROWS`].
#[inline(always)]
fn halves(rec: &Reconstruction, kind: PairKind, vehicle: Option<usize>) -> (Option<f64>, Option<f64>) {
    match (kind, vehicle) {
        (PairKind::SeparationYawRate, Some(i)) => (rec.separation[i].yaw_rate, rec.damage.vehicles[i].yaw_rate),
        (PairKind::ImpactForce, Some(i)) => (rec.site.vehicles[i].peak_force, rec.damage.vehicles[i].crush_force),
        (PairKind::ImpactSpeed, Some(i)) => (rec.site.vehicles[i].impact_speed, rec.damage.vehicles[i].impact_speed),
        (PairKind::DeltaV, Some(i)) => (rec.site.vehicles[i].delta_v, rec.damage.vehicles[i].delta_v),
        (PairKind::ForceAngle, Some(i)) => (
            rec.site.vehicles[i].force_angle_from_normal,
            rec.damage.vehicles[i].force_angle_estimated,
        ),
        (PairKind::CentroidSeparationSpeed, _) => (
            rec.site.separation_speed_at_centroid,
            rec.damage.separation_speed_at_centroid,
        ),
        (PairKind::Restitution, _) => (rec.site.restitution, rec.damage.restitution),
        (PairKind::ClosingSpeed, _) => (rec.site.closing_speed, rec.damage.closing_speed),
        // A per-vehicle kind always has its vehicle in PAIR_ROWS.
        _ => (None, None),
    }
}

/// One branch's model error for one kind of pair, as one standard
/// deviation: a relative part (of the branch's own value) and an absolute
/// floor (SI, in the pair's dimension).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ModelError {
    /// Fraction of |value| (0.15 = 15 %).
    pub relative: f64,
    /// SI, in the pair's dimension (m/s, rad/s, N, rad, or a pure number).
    pub absolute: f64,
}

impl ModelError {
    /// A model error from its two parts.
    pub const fn new(relative: f64, absolute: f64) -> ModelError {
        ModelError { relative, absolute }
    }

    /// The standard deviation of the branch's value.
    ///
    /// Formula: σ = max(relative × |value|, absolute)
    /// Units: value and result in the pair's SI unit.
    /// Reference: docs/output.md, "Pair agreement" (the paper leaves the
    /// expected agreement "to be found by experience").
    pub fn sigma(self, value: f64) -> f64 {
        (self.relative * value.abs()).max(self.absolute)
    }
}

/// The model errors of the two branches of one kind of pair.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct PairTolerance {
    /// The site branch (eqs. 1–2).
    pub site: ModelError,
    /// The damage branch (eqs. 3–5).
    pub damage: ModelError,
}

impl PairTolerance {
    /// The standard deviation of damage − site from the two model errors.
    ///
    /// Formula: σ_model = √(σ_site(site)² + σ_damage(damage)²)
    /// Units: the pair's SI unit.
    /// Reference: docs/output.md, "Pair agreement".
    pub fn sigma(self, site: f64, damage: f64) -> f64 {
        self.site.sigma(site).hypot(self.damage.sigma(damage))
    }
}

const fn tol(site: ModelError, damage: ModelError) -> PairTolerance {
    PairTolerance { site, damage }
}

/// The default model errors (1 sd) of each branch, by [`PairKind::index`].
/// Their sources are in `docs/output.md` ("Pair agreement"):
///
/// | pair | site | damage |
/// |---|---|---|
/// | separation yaw rate (1.6b / 4.6c) | 10 %, ≥ 5°/s | 50 %, ≥ 20°/s |
/// | impact force (2.5 / 3.5) | 20 %, ≥ 1000 lb | 20 %, ≥ 1000 lb |
/// | separation speed at the centroids (2.6 / 4.6d) | 10 %, ≥ 2 mph | 15 %, ≥ 1 mph |
/// | restitution (2.7 / 3.4) | 0.05 | 0.05 |
/// | impact speed, closing speed, delta-V (2.1, 2.2, 2.3 / 5.1, 4.6) | 5 %, ≥ 1 mph | 15 %, ≥ 1 mph |
/// | force angle (2.4 / examination) | 2° | 10° |
pub const DEFAULT_TOLERANCES: [PairTolerance; KINDS] = {
    let speed_site = ModelError::new(0.05, MPH);
    let speed_damage = ModelError::new(0.15, MPH);
    [
        // SeparationYawRate
        tol(
            ModelError::new(0.10, 5.0 * DEGREE),
            ModelError::new(0.50, 20.0 * DEGREE),
        ),
        // ImpactForce
        tol(
            ModelError::new(0.20, 1000.0 * POUND_FORCE),
            ModelError::new(0.20, 1000.0 * POUND_FORCE),
        ),
        // CentroidSeparationSpeed
        tol(ModelError::new(0.10, 2.0 * MPH), ModelError::new(0.15, MPH)),
        // Restitution
        tol(ModelError::new(0.0, 0.05), ModelError::new(0.0, 0.05)),
        // ImpactSpeed
        tol(speed_site, speed_damage),
        // ClosingSpeed
        tol(speed_site, speed_damage),
        // DeltaV
        tol(speed_site, speed_damage),
        // ForceAngle
        tol(ModelError::new(0.0, 2.0 * DEGREE), ModelError::new(0.0, 10.0 * DEGREE)),
    ]
};

/// How much the damage branch's relative model error changes with the
/// source of the stiffness (1 for coefficients given in the case, the
/// 15 % of [`DEFAULT_TOLERANCES`]).
///
/// | source | factor | ΔV / impact speed prior | evidence |
/// |---|---|---|---|
/// | given A, B (G) or barrier line | 1.0 | 15 % | Smith & Noga 1982: 95 % limits 9–25 % |
/// | the vehicle's own NHTSA tests | 0.73 | 11 % | `crash accuracy`: leave-one-out mean \|error\| 8.6 % (sd ≈ 1.25 × mean \|error\|) |
/// | a CRASH3 class (Table 1) | 1.47 | 22 % | `crash accuracy`: class lines 4.3–7.8 mph mean \|error\| at 35 mph (12–22 %, sd 15–28 %) |
pub const fn stiffness_prior_factor(source: StiffnessSource) -> f64 {
    match source {
        StiffnessSource::Given => 1.0,
        StiffnessSource::VehicleTests => 0.73,
        StiffnessSource::Class => 1.47,
    }
}

/// The damage force-angle prior (rad) when the estimated PDOF carries a
/// stated uncertainty: that uncertainty is the examination's error, so
/// the prior keeps only a floor (the synthetic-truth study calibrates it at
/// about 1°, docs/validation.md).
pub const STATED_PDOF_PRIOR: f64 = 2.0 * DEGREE;

/// The priors to weigh a case's pairs with where its stated uncertainties
/// are propagated with them (the combined estimates, refine, the pair check
/// with the inputs' spread): a prior stands for what the stated inputs do
/// not cover, so it must not count an uncertainty twice (issue 15, the
/// synthetic-truth study's finding 2):
///
/// - a vehicle whose A or B is stated uncertain: its stiffness source's
///   factor ([`stiffness_prior_factor`]) is not applied (the stated spread
///   is the stiffness's; the 15 % prior stays for the crush model);
/// - every estimated PDOF of the case stated uncertain: the damage
///   force-angle prior is [`STATED_PDOF_PRIOR`] (the prior is one for both
///   vehicles, so one PDOF given without its uncertainty keeps it).
///
/// Priors set in the case (`[options.model_error]`, i.e. tolerances other
/// than the defaults) are kept as given.
pub fn priors_with_stated(case: &Case) -> AgreementOptions {
    use crate::uncertain::Target;
    let given = &case.options.agreement;
    let defaults = AgreementOptions::defaults_for(&case.vehicles, case.together);
    if given.tolerances != defaults.tolerances || case.uncertain.is_empty() {
        return given.clone();
    }
    let stated = |t: Target| case.uncertain.iter().any(|u| u.target == t);
    let mut vehicles = case.vehicles.clone();
    for (i, v) in vehicles.iter_mut().enumerate() {
        if stated(Target::StiffnessA(i)) || stated(Target::StiffnessB(i)) {
            if let Some(d) = v.damage.as_mut() {
                d.stiffness_source = StiffnessSource::Given;
            }
        }
    }
    let mut out = AgreementOptions::defaults_for(&vehicles, case.together);
    out.sigmas = given.sigmas;
    // The force-angle prior is one for both vehicles: lowered only when
    // every estimated PDOF of the case is stated uncertain.
    let estimated: Vec<usize> = (0..2)
        .filter(|&i| case.vehicles[i].damage.as_ref().is_some_and(|d| d.pdof.is_some()))
        .collect();
    if !estimated.is_empty() && estimated.iter().all(|&i| stated(Target::Pdof(i))) {
        out.tolerance_mut(PairKind::ForceAngle).damage.absolute = STATED_PDOF_PRIOR;
    }
    out
}

/// How much 2.1 amplifies an error of the separation velocities into the
/// impact speeds: 1/|sin(ν_o1 − ν_o2)|, 1 for a right-angle impact, capped
/// at 1/sin 1° (57).
///
/// Formula: f = 1 / max(|sin(ν_o1 − ν_o2)|, sin 1°).
/// Units: courses in rad; returns a pure number.
/// Reference: the denominators of eqs. 2.1a,b.
///
/// # Examples
///
/// 1 at a right angle; 1/sin 30° = 2 for courses 30° apart; 1/sin 2° = 28.65
/// at the default axial limit (the "29 times" of
/// [`Options::axial_limit`](crate::case::Options::axial_limit));
/// capped at 1/sin 1° = 57.3 for parallel or opposed courses.
///
/// ```
/// use crash_core::agreement::conditioning;
/// use crash_core::units::DEGREE;
///
/// assert!((conditioning(0.0, 90.0 * DEGREE) - 1.0).abs() < 1e-12);
/// assert!((conditioning(0.0, 30.0 * DEGREE) - 2.0).abs() < 1e-12);
/// assert!((conditioning(0.0, 2.0 * DEGREE) - 28.65).abs() < 0.01);
/// assert!((conditioning(0.0, 180.0 * DEGREE) - 57.30).abs() < 0.01);
/// ```
pub fn conditioning(course_1: f64, course_2: f64) -> f64 {
    1.0 / trig::sin(course_1 - course_2).abs().max(trig::sin(DEGREE))
}

/// Default k: a pair disagrees beyond 2 σ (about the two-sided 95 % limit
/// of one normal difference).
pub const DEFAULT_SIGMAS: f64 = 2.0;

/// How pairs are judged (`[options]` `agreement_sigmas` and `[options.model_error]`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct AgreementOptions {
    /// k: a pair disagrees when |damage − site| > k σ.
    pub sigmas: f64,
    /// The branches' model errors, by [`PairKind::index`].
    pub tolerances: [PairTolerance; KINDS],
}

impl Default for AgreementOptions {
    fn default() -> Self {
        AgreementOptions {
            sigmas: DEFAULT_SIGMAS,
            tolerances: DEFAULT_TOLERANCES,
        }
    }
}

impl AgreementOptions {
    /// Judging switched off: an infinite k, so that no pair can disagree and
    /// [`check`] does nothing (for the Monte Carlo's samples and the
    /// finite-difference evaluations, whose warnings nobody reads and whose
    /// messages would cost more than the reconstruction).
    pub fn off() -> AgreementOptions {
        AgreementOptions {
            sigmas: f64::INFINITY,
            ..Default::default()
        }
    }

    /// The defaults with the damage branch's relative priors scaled for the
    /// stiffness sources of the crushed vehicles: by the largest
    /// [`stiffness_prior_factor`] among them (ΔV, impact and closing speeds,
    /// the centroids' separation, the yaw rate and the crush force all scale
    /// with the crush energy; the restitution and the force angle do not).
    /// `[options.model_error]` set in a case file overrides the result.
    pub fn scaled_for(mut self, sources: impl IntoIterator<Item = StiffnessSource>) -> AgreementOptions {
        let factor = sources
            .into_iter()
            .map(stiffness_prior_factor)
            .fold(None, |m: Option<f64>, f| Some(m.map_or(f, |m| m.max(f))))
            .unwrap_or(1.0);
        for kind in PairKind::ALL {
            if !matches!(kind, PairKind::Restitution | PairKind::ForceAngle) {
                self.tolerance_mut(kind).damage.relative *= factor;
            }
        }
        self
    }

    /// The default priors for a case's vehicles: the damage branch's scaled
    /// for the stiffness sources ([`AgreementOptions::scaled_for`]), and the
    /// site branch's absolute floors of the impact speeds, the closing speed
    /// and delta-V divided by |sin(ν_o1 − ν_o2)|: 2.1 divides by it, so an
    /// error of the separation velocities (the tyre impulse, the run-out fit)
    /// grows as the approach courses close on parallel or opposed — the
    /// conditioning of 2.1, which judges a nearly axial momentum solution
    /// instead of a fixed cut-off angle (issue 15). A stopped vehicle, a fixed
    /// object or vehicles that stayed together do not use 2.1: no factor.
    pub fn defaults_for(vehicles: &[Vehicle; 2], together: bool) -> AgreementOptions {
        let sources = vehicles
            .iter()
            .filter_map(|v| v.damage.as_ref().map(|d| d.stiffness_source));
        let mut out = AgreementOptions::default().scaled_for(sources);
        let [v1, v2] = vehicles;
        if !(together || v1.stopped || v2.stopped || v1.fixed || v2.fixed) {
            let factor = conditioning(v1.approach_course, v2.approach_course);
            for kind in [PairKind::ImpactSpeed, PairKind::ClosingSpeed, PairKind::DeltaV] {
                out.tolerance_mut(kind).site.absolute *= factor;
            }
        }
        out
    }

    /// True when judging is switched off ([`AgreementOptions::off`]).
    pub fn is_off(&self) -> bool {
        self.sigmas.is_infinite()
    }

    /// The model errors of one kind of pair.
    pub fn tolerance(&self, kind: PairKind) -> PairTolerance {
        self.tolerances[kind.index()]
    }

    /// The model errors of one kind of pair, to change.
    pub fn tolerance_mut(&mut self, kind: PairKind) -> &mut PairTolerance {
        &mut self.tolerances[kind.index()]
    }
}

/// The verdict on one pair with both halves (SI here; in case units, with
/// [`Verdict::map`], it is the numbers of `crash-outputs`' `PairNote`).
///
/// Written (serde) as its numbers and flag alone: who writes a verdict
/// names its pair in the way of its output (the `PairNote`'s quantity and
/// unit).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Verdict {
    /// Which pair.
    #[serde(skip)]
    pub kind: PairKind,
    /// The vehicle (0, 1) of a per-vehicle pair; `None` for the whole impact.
    #[serde(skip)]
    pub vehicle: Option<usize>,
    /// The half from site data (eqs. 1–2).
    pub site: f64,
    /// The half from damage data (eqs. 3–5).
    pub damage: f64,
    /// damage − site (angles wrapped to (−π, π]).
    pub difference: f64,
    /// σ of the two branches' model errors.
    pub model_sigma: f64,
    /// σ of the difference propagated from the uncertain inputs, when given.
    pub input_sigma: Option<f64>,
    /// σ, the root-sum-square of the two.
    pub sigma: f64,
    /// The tolerance k σ.
    pub limit: f64,
    /// |difference| > limit.
    pub disagrees: bool,
}

impl Verdict {
    /// The same verdict with every number (the halves, the difference, the
    /// σs and the limit) through `f`, e.g. SI to case units; the pair and
    /// the verdict kept.
    pub fn map(&self, f: impl Fn(f64) -> f64) -> Verdict {
        Verdict {
            site: f(self.site),
            damage: f(self.damage),
            difference: f(self.difference),
            model_sigma: f(self.model_sigma),
            input_sigma: self.input_sigma.map(&f),
            sigma: f(self.sigma),
            limit: f(self.limit),
            ..*self
        }
    }

    /// |difference| / σ (∞ when σ is 0 and the halves differ).
    pub fn z(&self) -> f64 {
        if self.sigma > 0.0 {
            self.difference.abs() / self.sigma
        } else if self.difference == 0.0 {
            0.0
        } else {
            f64::INFINITY
        }
    }
}

/// damage − site, angles wrapped to (−π, π].
pub fn difference(dim: Dimension, site: f64, damage: f64) -> f64 {
    let d = damage - site;
    if dim == Dimension::Angle {
        crate::angle::wrap(d)
    } else {
        d
    }
}

/// Judge one pair: `None` unless both halves are finite numbers.
///
/// Formula: disagrees ⇔ |damage − site| > k √(σ_site² + σ_damage² + σ_inputs²),
/// σ_branch = max(relative |value|, absolute).
/// Units: SI, in the pair's dimension.
/// Reference: the paper leaves the expected agreement of its pairs "to be
/// found by experience"; the model errors are documented in docs/output.md.
pub fn judge(pair: &PairValues, tolerance: PairTolerance, sigmas: f64, input_sigma: Option<f64>) -> Option<Verdict> {
    let (site, damage) = (pair.site?, pair.damage?);
    if !(site.is_finite() && damage.is_finite()) {
        return None;
    }
    let diff = difference(pair.kind.dimension(), site, damage);
    let model_sigma = tolerance.sigma(site, damage);
    let input_sigma = input_sigma.filter(|s| s.is_finite() && *s >= 0.0);
    let sigma = model_sigma.hypot(input_sigma.unwrap_or(0.0));
    let limit = sigmas * sigma;
    Some(Verdict {
        kind: pair.kind,
        vehicle: pair.vehicle,
        site,
        damage,
        difference: diff,
        model_sigma,
        input_sigma,
        sigma,
        limit,
        disagrees: diff.abs() > limit,
    })
}

/// Whether a pair is judged in this mode. In crash3 mode the damage halves
/// of the restitution and of the separation speed at the centroids are
/// CRASH3's assumption ε = 0, not an estimate (its common-velocity check
/// judges the separation instead), so those two pairs are not judged.
pub fn judged_in(mode: Mode, kind: PairKind) -> bool {
    !(mode == Mode::Crash3 && matches!(kind, PairKind::Restitution | PairKind::CentroidSeparationSpeed))
}

/// The verdicts on every pair of a result, in the order of [`PAIR_ROWS`]
/// (`None` for a pair without both halves, or not judged in the mode);
/// `input_sigmas` (SI, same order) are the propagated spreads, if known.
pub fn verdicts(
    rec: &Reconstruction,
    options: &AgreementOptions,
    input_sigmas: Option<&[Option<f64>; PAIR_COUNT]>,
) -> [Option<Verdict>; PAIR_COUNT] {
    let values = pair_values(rec);
    let mut out = [None; PAIR_COUNT];
    for (k, v) in values.iter().enumerate() {
        if judged_in(rec.mode, v.kind) {
            let s = input_sigmas.and_then(|s| s[k]);
            out[k] = judge(v, options.tolerance(v.kind), options.sigmas, s);
        }
    }
    out
}

/// A value of a pair in case units with its unit: "61344 lb", "74.1°/s".
fn show(units: UnitSystem, dim: Dimension, si: f64) -> String {
    match dim {
        Dimension::Angle => format!("{:.1}°", si / DEGREE),
        Dimension::YawRate => format!("{:.1}°/s", si / DEGREE),
        Dimension::Ratio => format!("{si:.3}"),
        Dimension::Force => format!(
            "{:.0} {}",
            units.from_si(si, dim, LengthKind::Vehicle),
            units.symbol(dim, LengthKind::Vehicle)
        ),
        _ => format!(
            "{:.1} {}",
            units.from_si(si, dim, LengthKind::Vehicle),
            units.symbol(dim, LengthKind::Vehicle)
        ),
    }
}

/// The plain name of a row of the paired outputs ([`PAIR_ROWS`]), e.g.
/// "impact speed, vehicle 1": the `pairs_disagree` message's, and through
/// `crash_outputs::pair_quantity` the JSON's `pairs[].quantity`, the
/// reports' pair rows, refine's and combine's rows.
pub fn row_name(kind: PairKind, vehicle: Option<usize>) -> String {
    let name = kind.name();
    match vehicle {
        Some(i) => format!("{name}, vehicle {}", i + 1),
        None => name.to_string(),
    }
}

/// One disagreeing pair in words: "impact force, vehicle 1: 61344 lb (2.5)
/// against 31130 lb (3.5), difference -30214 lb beyond ±27516 lb (2.2 σ)".
fn describe(units: UnitSystem, v: &Verdict) -> String {
    let dim = v.kind.dimension();
    let s = |x: f64| show(units, dim, x);
    format!(
        "{}: {} ({}) against {} ({}), difference {} beyond ±{} ({:.1} σ)",
        row_name(v.kind, v.vehicle),
        s(v.site),
        v.kind.site_equation(),
        s(v.damage),
        v.kind.damage_equation(v.vehicle),
        s(v.difference),
        s(v.limit),
        v.z()
    )
}

/// The `pairs_disagree` warning for a set of verdicts, or `None` when every
/// judged pair agrees. The message says when the tolerances include the
/// uncertain inputs' propagated spread.
pub fn warning(units: UnitSystem, options: &AgreementOptions, verdicts: &[Option<Verdict>]) -> Option<Warning> {
    let bad: Vec<&Verdict> = verdicts.iter().flatten().filter(|v| v.disagrees).collect();
    if bad.is_empty() {
        return None;
    }
    let with_inputs = bad.iter().any(|v| v.input_sigma.is_some());
    let list: Vec<String> = bad.iter().map(|v| describe(units, v)).collect();
    Some(Warning {
        code: CODE,
        message: format!(
            "{} disagree{} beyond {} σ of the two branches' model error{}: {}",
            if bad.len() == 1 {
                "1 pair".to_string()
            } else {
                format!("{} pairs", bad.len())
            },
            if bad.len() == 1 { "s" } else { "" },
            trim_number(options.sigmas),
            if with_inputs {
                " and the uncertain inputs' spread"
            } else {
                ""
            },
            list.join("; ")
        ),
    })
}

/// 2 → "2", 2.5 → "2.5".
fn trim_number(x: f64) -> String {
    let s = format!("{x:.2}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// Judge the pairs of a finished result against the model errors alone and
/// add the `pairs_disagree` warning to `list` when any disagrees. Allocates
/// nothing when every pair agrees (the Monte Carlo's per-sample path).
pub fn check(case: &Case, rec: &Reconstruction, list: &mut Vec<Warning>) {
    let options = &case.options.agreement;
    if options.is_off() {
        return;
    }
    let found = verdicts(rec, options, None);
    if found.iter().flatten().any(|v| v.disagrees) {
        list.extend(warning(case.units, options, &found));
    }
}

/// Whether one row of [`PAIR_ROWS`] has both halves and [`judge`] finds
/// them disagreeing (inlined: with a constant row, its halves are two loads).
#[inline(always)]
fn row_disagrees(rec: &Reconstruction, options: &AgreementOptions, kind: PairKind, vehicle: Option<usize>) -> bool {
    let (Some(site), Some(damage)) = halves(rec, kind, vehicle) else {
        return false;
    };
    let pair = PairValues {
        kind,
        vehicle,
        site: Some(site),
        damage: Some(damage),
    };
    judged_in(rec.mode, kind)
        && judge(&pair, options.tolerance(kind), options.sigmas, None).is_some_and(|v| v.disagrees)
}

/// True when [`check`] would raise its warning (nothing formatted): the
/// same [`judge`] of the same pairs, stopping at the first that disagrees,
/// without the table of verdicts (a batch row's path, where most pairs
/// lack a half).
pub(crate) fn any_disagree(case: &Case, rec: &Reconstruction) -> bool {
    let options = &case.options.agreement;
    if options.is_off() {
        return false;
    }
    // Row by row with constant indices, so that each row's halves are two
    // loads (no loop over the table, no match a row).
    macro_rules! rows {
        ($($k:literal)+) => { $(row_disagrees(rec, options, PAIR_ROWS[$k].0, PAIR_ROWS[$k].1))||+ };
    }
    const _: () = assert!(PAIR_COUNT == 13, "any_disagree lists every row of PAIR_ROWS");
    rows!(0 1 2 3 4 5 6 7 8 9 10 11 12)
}

// ---------------------------------------------------------------------
// Spin analysis against the run-out simulation (issue 18).
// ---------------------------------------------------------------------

/// The quantities of the pair "spin analysis vs simulation": each
/// vehicle's separation state from 1.6 against the one the run-out
/// simulation needs to reach the surveyed rest (`crate::simulate`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SimulationQuantity {
    /// U_s: 1.6a against the simulation's.
    SeparationSpeed,
    /// ψ̇_s: 1.6b against the simulation's.
    SeparationYawRate,
}

impl SimulationQuantity {
    /// Both, in the order the outputs list them.
    pub const ALL: [SimulationQuantity; 2] = [
        SimulationQuantity::SeparationSpeed,
        SimulationQuantity::SeparationYawRate,
    ];

    /// The plain name, e.g. "separation speed".
    pub const fn name(self) -> &'static str {
        match self {
            SimulationQuantity::SeparationSpeed => "separation speed",
            SimulationQuantity::SeparationYawRate => "separation yaw rate",
        }
    }

    /// The JSON key of the quantity.
    pub const fn key(self) -> &'static str {
        match self {
            SimulationQuantity::SeparationSpeed => "separation_speed",
            SimulationQuantity::SeparationYawRate => "separation_yaw_rate",
        }
    }

    /// The dimension of both halves.
    pub const fn dimension(self) -> Dimension {
        match self {
            SimulationQuantity::SeparationSpeed => Dimension::Speed,
            SimulationQuantity::SeparationYawRate => Dimension::YawRate,
        }
    }

    /// The spin analysis's equation.
    pub const fn spin_equation(self) -> &'static str {
        match self {
            SimulationQuantity::SeparationSpeed => "1.6a",
            SimulationQuantity::SeparationYawRate => "1.6b",
        }
    }

    /// [`SPIN_MODEL_ERROR`] or [`SIMULATION_MODEL_ERROR`] of this quantity.
    const fn index(self) -> usize {
        self as usize
    }
}

/// The spin analysis's model error for (U_s, ψ̇_s): U_s as the site
/// branch's other speeds (5 %, at least 1 mph; [`DEFAULT_TOLERANCES`]),
/// ψ̇_s as the site half of the separation-yaw-rate pair (10 %, 5°/s).
pub const SPIN_MODEL_ERROR: [ModelError; 2] = [ModelError::new(0.05, MPH), ModelError::new(0.10, 5.0 * DEGREE)];

/// The run-out simulation's model error for (U_s, ψ̇_s): 10 % (at least
/// 1 mph) and 20 % (at least 10°/s).
///
/// Where it comes from: docs/simulation.md's table of the simulation run
/// from 1.6's separation state over 1.6's range (spins 90–720°, θ 0.25–1):
/// its distance is 0.77–1.38 of the spin analysis's (so its U_s, as
/// √distance, 0.88–1.17) and its rotation 0.68–0.95 of ψ_s; that spread,
/// less the spin analysis's own prior ([`SPIN_MODEL_ERROR`]), left to the
/// simulation's simplifications (static loads, one μ, constant wheel
/// states, a tyre with no peak; docs/simulation.md, Limits). \[CHOICE\]
/// until reconstructed crash tests give better numbers.
pub const SIMULATION_MODEL_ERROR: [ModelError; 2] = [ModelError::new(0.10, MPH), ModelError::new(0.20, 10.0 * DEGREE)];

/// The survey's uncertainty that the simulation's half carries when the
/// case gives none: 0.15 m (about half a foot) on each coordinate of the
/// separation and rest positions, 2° on the headings. \[CHOICE\] typical
/// of a tape-and-wheel survey of tyre marks (docs/simulation.md).
pub const SURVEY_SIGMA: (f64, f64) = (0.15, 2.0 * DEGREE);

/// One judged row of the pair "spin analysis vs simulation".
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SimulationPair {
    /// The vehicle (0 or 1).
    pub vehicle: usize,
    /// Which quantity.
    pub quantity: SimulationQuantity,
    /// The spin analysis's value (1.6), SI.
    pub spin: f64,
    /// The value the simulation needs to reach the surveyed rest, SI.
    pub simulation: f64,
    /// simulation − spin.
    pub difference: f64,
    /// √(σ_spin² + σ_simulation²) of the two models' errors.
    pub model_sigma: f64,
    /// σ of the simulation's value from the survey's uncertainty
    /// (linearised through the inverse), when it could be computed.
    pub survey_sigma: Option<f64>,
    /// σ, the root-sum-square of the two.
    pub sigma: f64,
    /// k σ.
    pub limit: f64,
    /// |difference| > limit.
    pub disagrees: bool,
}

/// Judge one row of the pair "spin analysis vs simulation"; `None` unless
/// both halves are finite.
///
/// Formula: disagrees ⇔ |sim − spin| > k √(σ_spin² + σ_sim² + σ_survey²),
/// σ_spin, σ_sim = max(relative |value|, absolute) of [`SPIN_MODEL_ERROR`]
/// and [`SIMULATION_MODEL_ERROR`]; σ_survey given (the survey's spread
/// through the inverse's Jacobian, `InverseSolution::uncertainty`).
/// Units: SI (m/s or rad/s).
/// Reference: as [`judge`]; the priors' sources at [`SIMULATION_MODEL_ERROR`].
pub fn judge_simulation(
    vehicle: usize,
    quantity: SimulationQuantity,
    spin: f64,
    simulation: f64,
    survey_sigma: Option<f64>,
    sigmas: f64,
) -> Option<SimulationPair> {
    if !(spin.is_finite() && simulation.is_finite()) {
        return None;
    }
    let q = quantity.index();
    let model_sigma = SPIN_MODEL_ERROR[q]
        .sigma(spin)
        .hypot(SIMULATION_MODEL_ERROR[q].sigma(simulation));
    let survey_sigma = survey_sigma.filter(|s| s.is_finite() && *s >= 0.0);
    let sigma = model_sigma.hypot(survey_sigma.unwrap_or(0.0));
    let difference = simulation - spin;
    let limit = sigmas * sigma;
    Some(SimulationPair {
        vehicle,
        quantity,
        spin,
        simulation,
        difference,
        model_sigma,
        survey_sigma,
        sigma,
        limit,
        disagrees: difference.abs() > limit,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn pair(kind: PairKind, site: f64, damage: f64) -> PairValues {
        PairValues {
            kind,
            vehicle: Some(0),
            site: Some(site),
            damage: Some(damage),
        }
    }

    #[test]
    fn model_error_is_the_larger_part() {
        // Hand numbers: 15 % of 20 m/s = 3 m/s > 1 m/s; 15 % of 4 m/s = 0.6 < 1.
        let e = ModelError::new(0.15, 1.0);
        assert_relative_eq!(e.sigma(20.0), 3.0);
        assert_relative_eq!(e.sigma(-20.0), 3.0);
        assert_relative_eq!(e.sigma(4.0), 1.0);
    }

    #[test]
    fn the_template_impact_force_disagrees() {
        // `crash example`: F = 61344 lb (2.5), F_c' = 31130 lb (3.5).
        // σ_site = 0.20 × 61344 = 12268.8 lb, σ_damage = 0.20 × 31130 = 6226 lb,
        // σ = √(12268.8² + 6226²) = 13758.2 lb, 2σ = 27516.4 lb < 30214 lb: disagrees, z = 2.196.
        let lb = POUND_FORCE;
        let p = pair(PairKind::ImpactForce, 61344.0 * lb, 31130.0 * lb);
        let v = judge(&p, DEFAULT_TOLERANCES[PairKind::ImpactForce.index()], 2.0, None).unwrap();
        assert_relative_eq!(v.sigma / lb, 13758.2, max_relative = 1e-5);
        assert_relative_eq!(v.limit / lb, 27516.4, max_relative = 1e-5);
        assert_relative_eq!(v.difference / lb, -30214.0, max_relative = 1e-12);
        assert_relative_eq!(v.z(), 2.19606, max_relative = 1e-4);
        assert!(v.disagrees);
        // Vehicle 2: 63554 against 67015 lb: σ = √(12710.8² + 13403²) = 18471.8, agrees.
        let p = pair(PairKind::ImpactForce, 63554.0 * lb, 67015.0 * lb);
        let v = judge(&p, DEFAULT_TOLERANCES[PairKind::ImpactForce.index()], 2.0, None).unwrap();
        assert_relative_eq!(v.sigma / lb, 18471.8, max_relative = 1e-5);
        assert!(!v.disagrees);
    }

    #[test]
    fn propagated_spread_is_added_in_quadrature() {
        // Restitution 0.10 against 0.25: σ_model = √(0.05² + 0.05²) = 0.070711;
        // 0.15 > 2 × 0.070711 = 0.141421: disagrees. With an input spread of
        // 0.05: σ = √(0.005 + 0.0025) = 0.086603, 2σ = 0.173205 > 0.15: agrees.
        let t = DEFAULT_TOLERANCES[PairKind::Restitution.index()];
        let p = pair(PairKind::Restitution, 0.10, 0.25);
        let alone = judge(&p, t, 2.0, None).unwrap();
        assert_relative_eq!(alone.sigma, 0.070_710_7, max_relative = 1e-6);
        assert!(alone.disagrees);
        let with = judge(&p, t, 2.0, Some(0.05)).unwrap();
        assert_relative_eq!(with.sigma, 0.086_602_5, max_relative = 1e-6);
        assert_relative_eq!(with.model_sigma, alone.sigma);
        assert_eq!(with.input_sigma, Some(0.05));
        assert!(!with.disagrees);
        // k = 1.5 makes it disagree again: 1.5 × 0.086603 = 0.1299 < 0.15.
        assert!(judge(&p, t, 1.5, Some(0.05)).unwrap().disagrees);
    }

    #[test]
    fn a_missing_half_is_not_judged() {
        let t = DEFAULT_TOLERANCES[0];
        let mut p = pair(PairKind::SeparationYawRate, 1.0, 2.0);
        p.damage = None;
        assert!(judge(&p, t, 2.0, None).is_none());
        p.damage = Some(f64::NAN);
        assert!(judge(&p, t, 2.0, None).is_none());
    }

    #[test]
    fn angles_are_compared_wrapped() {
        // 179° against −179°: 2° apart, not 358°.
        let d = difference(Dimension::Angle, 179.0 * DEGREE, -179.0 * DEGREE);
        assert_relative_eq!(d, 2.0 * DEGREE, max_relative = 1e-9);
        let p = pair(PairKind::ForceAngle, 179.0 * DEGREE, -179.0 * DEGREE);
        assert!(
            !judge(&p, DEFAULT_TOLERANCES[PairKind::ForceAngle.index()], 2.0, None)
                .unwrap()
                .disagrees
        );
        // Speeds are not wrapped.
        assert_relative_eq!(difference(Dimension::Speed, 10.0, 4.0), -6.0);
    }

    #[test]
    fn zero_sigma() {
        let t = tol(ModelError::new(0.0, 0.0), ModelError::new(0.0, 0.0));
        let same = judge(&pair(PairKind::DeltaV, 5.0, 5.0), t, 2.0, None).unwrap();
        assert!(!same.disagrees);
        assert_relative_eq!(same.z(), 0.0);
        let apart = judge(&pair(PairKind::DeltaV, 5.0, 5.1), t, 2.0, None).unwrap();
        assert!(apart.disagrees && apart.z().is_infinite());
    }

    #[test]
    fn switched_off_nothing_disagrees() {
        let off = AgreementOptions::off();
        assert!(off.is_off() && !AgreementOptions::default().is_off());
        let p = pair(PairKind::DeltaV, 1.0, 100.0);
        assert!(
            !judge(&p, off.tolerance(PairKind::DeltaV), off.sigmas, None)
                .unwrap()
                .disagrees
        );
        // Even a zero σ (∞ × 0 is NaN): no verdict of disagreement.
        let zero = tol(ModelError::new(0.0, 0.0), ModelError::new(0.0, 0.0));
        assert!(!judge(&p, zero, off.sigmas, None).unwrap().disagrees);
    }

    #[test]
    fn keys_and_rows() {
        for k in PairKind::ALL {
            assert_eq!(PairKind::from_key(k.key()), Some(k));
            assert_eq!(PairKind::ALL[k.index()], k);
        }
        assert_eq!(PairKind::from_key("delta-v"), None);
        assert_eq!(PAIR_ROWS.iter().filter(|(_, v)| v.is_none()).count(), 3);
        assert_eq!(PairKind::DeltaV.damage_equation(Some(1)), "4.6b");
        assert_eq!(row_name(PairKind::ImpactSpeed, Some(1)), "impact speed, vehicle 2");
    }

    #[test]
    fn message_names_values_difference_and_tolerance() {
        let lb = POUND_FORCE;
        let p = pair(PairKind::ImpactForce, 61344.0 * lb, 31130.0 * lb);
        let opts = AgreementOptions::default();
        let v = judge(&p, opts.tolerance(PairKind::ImpactForce), 2.0, None);
        let w = warning(UnitSystem::Us, &opts, &[v, None]).unwrap();
        assert_eq!(w.code, CODE);
        assert_eq!(
            w.message,
            "1 pair disagrees beyond 2 σ of the two branches' model error: impact force, vehicle 1: \
             61344 lb (2.5) against 31130 lb (3.5), difference -30214 lb beyond ±27516 lb (2.2 σ)"
        );
        assert!(warning(UnitSystem::Us, &opts, &[None]).is_none());
    }

    #[test]
    fn simulation_pair_by_hand() {
        // U_s 10 m/s (spin) vs 12 m/s (simulation): σ_spin = max(0.5, 0.447)
        // = 0.5, σ_sim = max(1.2, 0.447) = 1.2, survey 0.3:
        // σ = √(0.25 + 1.44 + 0.09) = √1.78 = 1.33417; 2σ = 2.66833 > 2: agrees.
        let p = judge_simulation(0, SimulationQuantity::SeparationSpeed, 10.0, 12.0, Some(0.3), 2.0).unwrap();
        assert!((p.sigma - 1.78f64.sqrt()).abs() < 1e-12);
        assert!((p.difference - 2.0).abs() < 1e-12 && !p.disagrees);
        // 15 m/s: σ_sim = 1.5, σ = √(0.25 + 2.25 + 0.09) = 1.60935, 2σ = 3.2187 < 5: disagrees.
        let p = judge_simulation(0, SimulationQuantity::SeparationSpeed, 10.0, 15.0, Some(0.3), 2.0).unwrap();
        assert!((p.sigma - 2.59f64.sqrt()).abs() < 1e-12 && p.disagrees);
        assert!(judge_simulation(1, SimulationQuantity::SeparationYawRate, f64::NAN, 1.0, None, 2.0).is_none());
    }
}
