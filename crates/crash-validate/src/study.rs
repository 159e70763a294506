//! The study: for each synthetic case, the truth, the measured case, and
//! what the program makes of it.
//!
//! Per case (all deterministic in the seed and the case's index, whatever
//! the number of threads): the collision is drawn ([`crate::generate`]),
//! measured ([`crate::measure`]) and reconstructed; for the impact speed,
//! the delta-V and the PDOF of each vehicle it records
//!
//! - the site branch's value (2.1, 2.3, the momentum PDOF of 2.3),
//! - the damage branch's (5.1, 4.6a,b, the PDOF estimated on the vehicle),
//! - the combined estimate and its sd (`crash_mc::combine::combine`; the
//!   PDOF's through the force-angle pair 2.4/examination), with each
//!   branch's total sd and its model-error part,
//! - refine's refined values (`crash_mc::refine::refine`, then the refined
//!   case reconstructed: both branches),
//! - the 2.5 % and 97.5 % points of `crash mc` (`crash_mc::run`, one
//!   thread per case) for the site and damage impact speeds and delta-V and
//!   the site force angle,
//! - refine's verdict on the clean case and on planted copies: one
//!   separation course turned ±30°, ±60°, ±90° (6, 12, 18 sd), and one
//!   crush profile × 2, × 3, × 4 ([`PLANTED_COURSES`], [`PLANTED_FACTORS`]).

use crate::generate::{generate, GenOptions, Truth};
use crate::measure::{measure, measured_case, planted, Errors, Plant};
use crash_core::agreement::{AgreementOptions, PairKind};
use crash_core::angle::wrap;
use crash_core::case::Case;
use crash_core::reconstruct::reconstruct;
use crash_core::units::{Dimension, LengthKind, DEGREE};
use rand_core::{Rng, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use serde::Serialize;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

/// What to run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StudyOptions {
    /// Number of synthetic cases.
    pub cases: usize,
    pub seed: u64,
    /// Monte Carlo samples per case (`crash_mc::run`); 0: no Monte Carlo.
    pub mc_samples: u64,
    /// Worker threads over the cases; `None`: one per core.
    #[serde(skip)]
    pub threads: Option<usize>,
    /// Refine the planted copies too.
    pub planted: bool,
    pub generate: GenOptions,
    pub errors: Errors,
    /// The model-error priors given to every measured case (as a case
    /// file's `[options.model_error]` would); `None`: the program's
    /// defaults for class stiffness ([`crate::measure::agreement_options`]).
    #[serde(skip)]
    pub priors: Option<AgreementOptions>,
}

impl StudyOptions {
    /// The priors the measured cases get.
    pub fn agreement(&self) -> AgreementOptions {
        self.priors.clone().unwrap_or_else(crate::measure::agreement_options)
    }
}

impl Default for StudyOptions {
    fn default() -> Self {
        StudyOptions {
            cases: 400,
            seed: 1,
            mc_samples: 2000,
            threads: None,
            planted: true,
            generate: GenOptions::default(),
            errors: Errors::default(),
            priors: None,
        }
    }
}

/// A quantity of one vehicle.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Quantity {
    ImpactSpeed,
    DeltaV,
    Pdof,
}

impl Quantity {
    pub const ALL: [Quantity; 3] = [Quantity::ImpactSpeed, Quantity::DeltaV, Quantity::Pdof];

    /// "impact speed", "delta-V", "PDOF".
    pub fn name(self) -> &'static str {
        match self {
            Quantity::ImpactSpeed => "impact speed",
            Quantity::DeltaV => "delta-V",
            Quantity::Pdof => "PDOF",
        }
    }

    /// The pair that combines it.
    pub fn pair(self) -> PairKind {
        match self {
            Quantity::ImpactSpeed => PairKind::ImpactSpeed,
            Quantity::DeltaV => PairKind::DeltaV,
            Quantity::Pdof => PairKind::ForceAngle,
        }
    }

    /// An angle (errors in degrees, wrapped) rather than a speed (errors relative).
    pub fn is_angle(self) -> bool {
        self == Quantity::Pdof
    }

    fn index(self) -> usize {
        self as usize
    }
}

/// Who estimates it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Estimator {
    Site,
    Damage,
    Combined,
    RefinedSite,
    RefinedDamage,
}

impl Estimator {
    pub const ALL: [Estimator; 5] = [
        Estimator::Site,
        Estimator::Damage,
        Estimator::Combined,
        Estimator::RefinedSite,
        Estimator::RefinedDamage,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Estimator::Site => "site branch",
            Estimator::Damage => "damage branch",
            Estimator::Combined => "combined",
            Estimator::RefinedSite => "refined, site",
            Estimator::RefinedDamage => "refined, damage",
        }
    }

    fn index(self) -> usize {
        self as usize
    }
}

/// The Monte Carlo outputs whose 95 % intervals are checked.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum McOutput {
    ImpactSpeedSite,
    ImpactSpeedDamage,
    DeltaVSite,
    DeltaVDamage,
    ForceAngleSite,
}

impl McOutput {
    pub const ALL: [McOutput; 5] = [
        McOutput::ImpactSpeedSite,
        McOutput::ImpactSpeedDamage,
        McOutput::DeltaVSite,
        McOutput::DeltaVDamage,
        McOutput::ForceAngleSite,
    ];

    /// The key of the output in `crash mc`.
    pub fn key(self) -> &'static str {
        match self {
            McOutput::ImpactSpeedSite => "impact_speed",
            McOutput::ImpactSpeedDamage => "impact_speed_damage",
            McOutput::DeltaVSite => "delta_v",
            McOutput::DeltaVDamage => "delta_v_damage",
            McOutput::ForceAngleSite => "force_angle_from_normal",
        }
    }

    /// "impact speed (2.1)" …
    pub fn name(self) -> &'static str {
        match self {
            McOutput::ImpactSpeedSite => "impact speed, site (2.1)",
            McOutput::ImpactSpeedDamage => "impact speed, damage (5.1)",
            McOutput::DeltaVSite => "delta-V, site (2.3)",
            McOutput::DeltaVDamage => "delta-V, damage (4.6)",
            McOutput::ForceAngleSite => "force angle, site (2.4)",
        }
    }

    fn dimension(self) -> Dimension {
        match self {
            McOutput::ForceAngleSite => Dimension::Angle,
            _ => Dimension::Speed,
        }
    }
}

/// One Monte Carlo interval against the truth (SI).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct McInterval {
    pub output: McOutput,
    pub vehicle: usize,
    pub low: f64,
    pub high: f64,
    pub truth: f64,
}

impl McInterval {
    pub fn covers(&self) -> bool {
        self.low <= self.truth && self.truth <= self.high
    }
}

/// One quantity of one vehicle in one case (SI; angles in rad).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Row {
    pub truth: f64,
    /// By [`Estimator::ALL`].
    pub values: [Option<f64>; 5],
    /// The combined estimate's sd.
    pub combined_sd: Option<f64>,
    /// Each branch's total sd in the combination (model and inputs).
    pub site_sd: Option<f64>,
    pub damage_sd: Option<f64>,
    /// The model-error parts of those (the priors at the branch's value).
    pub site_model_sd: Option<f64>,
    pub damage_model_sd: Option<f64>,
    pub site_weight: Option<f64>,
}

impl Row {
    pub fn value(&self, e: Estimator) -> Option<f64> {
        self.values[e.index()]
    }
}

/// The planted separation-course errors (degrees, the sign drawn per case).
pub const PLANTED_COURSES: [f64; 3] = [30.0, 60.0, 90.0];
/// The planted crush-profile factors.
pub const PLANTED_FACTORS: [f64; 3] = [2.0, 3.0, 4.0];

/// Refine's verdict on one case.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Verdict {
    /// `None` when refine could not run (its error is in `CaseResult::failures`).
    pub reconciled: Option<bool>,
    pub objective_after: Option<f64>,
    pub chi2_limit: Option<f64>,
    /// The largest |move| of an input, in its sd, and that input's path.
    pub largest_move: Option<f64>,
    pub most_moved: Option<String>,
    /// The largest |difference|/σ of a reconciled pair before refinement.
    pub largest_pair_z: Option<f64>,
    /// The verdict's test: T² and its limit, the largest |w| and its
    /// hypothesis (`crash_mc::refine::PairTest`).
    pub statistic: Option<f64>,
    pub statistic_limit: Option<f64>,
    pub largest_w: Option<f64>,
    pub suspect: Option<String>,
    /// Why it fired: the global test, a single input's w, a pinned input.
    pub global_fails: bool,
    pub single_fails: bool,
    pub pinned: bool,
}

impl Verdict {
    fn of(r: &crash_mc::Refinement) -> Verdict {
        let most = r.most_moved.map(|k| &r.inputs[k]);
        let top = r.test.as_ref().and_then(|t| t.suspects.first());
        Verdict {
            statistic: r.test.as_ref().map(|t| t.statistic),
            statistic_limit: r.test.as_ref().map(|t| t.limit),
            largest_w: top.map(|s| s.w.abs()),
            suspect: top.map(|s| s.path.clone()),
            global_fails: r.test.as_ref().is_some_and(|t| t.global_fails()),
            single_fails: top.is_some_and(|s| s.w.abs() > crash_mc::refine::W_LIMIT),
            pinned: r.inputs.iter().any(|m| m.pinned),
            reconciled: Some(r.reconciled),
            objective_after: Some(r.objective_after),
            chi2_limit: Some(r.chi2_limit),
            largest_move: Some(most.map_or(0.0, |m| m.moved_sd.abs())),
            most_moved: most.map(|m| m.path.clone()),
            largest_pair_z: Some(
                r.pairs
                    .iter()
                    .filter(|p| p.spread > 0.0)
                    .map(|p| (p.difference_before / p.spread).abs())
                    .fold(0.0, f64::max),
            ),
        }
    }

    fn failed() -> Verdict {
        Verdict {
            reconciled: None,
            objective_after: None,
            chi2_limit: None,
            largest_move: None,
            most_moved: None,
            largest_pair_z: None,
            statistic: None,
            statistic_limit: None,
            largest_w: None,
            suspect: None,
            global_fails: false,
            single_fails: false,
            pinned: false,
        }
    }
}

/// A planted copy of a case: what was planted, what it did, refine's verdict.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Planted {
    pub plant: Plant,
    /// The relative change of the planted vehicle's delta-V in the branch
    /// the plant acts on (the site's for a course, the damage's for crush).
    pub effect: Option<f64>,
    pub verdict: Verdict,
    /// The verdict named the plant: its hypothesis (the planted course, the
    /// planted vehicle's profile as a whole, or one of its depths) is the
    /// top suspect or cannot be told from it (|correlation| ≥ 0.9) and fails too.
    pub named: bool,
    /// The plant is larger than the test's minimal detectable bias for it
    /// (80 % power at α₀ = 0.1 %, in the test at the planted case).
    pub detectable: Option<bool>,
}

/// Everything recorded for one case.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CaseResult {
    pub index: usize,
    pub truth: Truth,
    /// rows[quantity][vehicle].
    pub rows: [[Row; 2]; 3],
    pub mc: Vec<McInterval>,
    pub clean: Verdict,
    pub planted: Vec<Planted>,
    /// Errors of combine, refine or the Monte Carlo (the case still counts where it can).
    pub failures: Vec<String>,
    pub seconds: f64,
}

impl CaseResult {
    pub fn row(&self, q: Quantity, vehicle: usize) -> &Row {
        &self.rows[q.index()][vehicle]
    }
}

/// The study's raw results.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Study {
    pub options: StudyOptions,
    pub cases: Vec<CaseResult>,
    /// Wall time (s).
    pub seconds: f64,
    pub threads: usize,
}

/// The generator of case `index` of a study with `seed`: Xoshiro256++
/// seeded from the seed, jumped by index · 2^128 draws.
pub fn case_rng(seed: u64, index: usize) -> Xoshiro256PlusPlus {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    rng.jump_ce(index as u64, 128);
    rng
}

/// Site and damage values of one quantity of a reconstruction of `case` (SI).
fn branch_values_of(
    case: &Case,
    rec: &crash_core::reconstruct::Reconstruction,
    q: Quantity,
    i: usize,
) -> (Option<f64>, Option<f64>) {
    let (v, d) = (&rec.site.vehicles[i], &rec.damage.vehicles[i]);
    match q {
        Quantity::ImpactSpeed => (v.impact_speed, d.impact_speed),
        Quantity::DeltaV => (v.delta_v, d.delta_v),
        Quantity::Pdof => (v.pdof, case.vehicles[i].damage.as_ref().and_then(|d| d.pdof)),
    }
}

/// The difference a − b of a quantity (angles wrapped).
pub fn minus(q: Quantity, a: f64, b: f64) -> f64 {
    if q.is_angle() {
        wrap(a - b)
    } else {
        a - b
    }
}

/// Run one case.
pub fn run_case(options: &StudyOptions, index: usize) -> CaseResult {
    let start = Instant::now();
    let mut rng = case_rng(options.seed, index);
    let truth = generate(&mut rng, &options.generate);
    let measured = measure(&truth, &options.errors, &mut rng);
    let mut case = measured_case(&truth, &measured, &options.errors, format!("synthetic case {index}"));
    if let Some(p) = &options.priors {
        case.options.agreement = p.clone();
    }
    let course_vehicle = (rng.next_u64() & 1) as usize;
    let sign = if rng.next_u64() & 1 == 0 { 1.0 } else { -1.0 };
    let crush_vehicle = (rng.next_u64() & 1) as usize;
    let plants = PLANTED_COURSES
        .map(|deg| Plant::SeparationCourse {
            vehicle: course_vehicle,
            offset: sign * deg * DEGREE,
        })
        .into_iter()
        .chain(PLANTED_FACTORS.map(|factor| Plant::Crush {
            vehicle: crush_vehicle,
            factor,
        }));
    let mc_seed = rng.next_u64();
    let mut failures = Vec::new();

    let rec = reconstruct(&case);
    let combination = match crash_mc::combine::combine(&case) {
        Ok(c) => Some(c),
        Err(e) => {
            failures.push(format!("combine: {e}"));
            None
        }
    };
    let refinement = match crash_mc::refine(&case) {
        Ok(r) => Some(r),
        Err(e) => {
            failures.push(format!("refine: {e}"));
            None
        }
    };
    let refined_case = refinement.as_ref().and_then(|r| match r.refined_case(&case) {
        Ok(c) => Some(c),
        Err(e) => {
            failures.push(format!("refined case: {e}"));
            None
        }
    });
    let refined = refined_case.map(|c| {
        let r = reconstruct(&c);
        (c, r)
    });
    let rows = rows_of(&case, &truth, &rec, combination.as_ref(), refined.as_ref());

    let clean = refinement.as_ref().map_or_else(Verdict::failed, Verdict::of);
    let mut planted_verdicts = Vec::new();
    if options.planted {
        for p in plants {
            planted_verdicts.push(planted_verdict(&case, &rec, p, &mut failures));
        }
    }
    let mc = if options.mc_samples > 0 {
        mc_intervals(options, &case, &truth, mc_seed, &mut failures)
    } else {
        Vec::new()
    };
    CaseResult {
        index,
        truth,
        rows,
        mc,
        clean,
        planted: planted_verdicts,
        failures,
        seconds: start.elapsed().as_secs_f64(),
    }
}

/// The rows of every quantity and vehicle: the truth, the branches' values
/// before and after refinement (`refined`, the refined case and its
/// reconstruction), the combination's value and sds.
fn rows_of(
    case: &Case,
    truth: &Truth,
    rec: &crash_core::reconstruct::Reconstruction,
    combination: Option<&crash_mc::combine::Combination>,
    refined: Option<&(Case, crash_core::reconstruct::Reconstruction)>,
) -> [[Row; 2]; 3] {
    // The priors the combination and refine weigh with (crash-mc).
    let priors = crash_core::agreement::priors_with_stated(case);
    let mut rows = [[Row::default(); 2]; 3];
    for q in Quantity::ALL {
        for (i, t) in truth.vehicles.iter().enumerate() {
            let (site, damage) = branch_values_of(case, rec, q, i);
            let (rsite, rdamage) = match refined {
                Some((c, r)) => branch_values_of(c, r, q, i),
                _ => (None, None),
            };
            let combined = combination.and_then(|c| c.get(q.pair(), Some(i)));
            let normal = t.face.normal();
            // The force-angle pair is ξ_n − PDOF: back to a PDOF.
            let to_q = |x: f64| if q.is_angle() { wrap(normal - x) } else { x };
            let tolerance = priors.tolerance(q.pair());
            rows[q.index()][i] = Row {
                truth: match q {
                    Quantity::ImpactSpeed => t.impact_speed,
                    Quantity::DeltaV => t.delta_v,
                    Quantity::Pdof => t.pdof,
                },
                values: [site, damage, combined.map(|c| to_q(c.value)), rsite, rdamage],
                combined_sd: combined.map(|c| c.sd),
                site_sd: combined.map(|c| c.site_sd),
                damage_sd: combined.map(|c| c.damage_sd),
                site_model_sd: combined.map(|c| tolerance.site.sigma(c.site)),
                damage_model_sd: combined.map(|c| tolerance.damage.sigma(c.damage)),
                site_weight: combined.map(|c| c.site_weight),
            };
        }
    }
    rows
}

/// Refine's verdict on the case with plant `p`, and the plant's effect on
/// the planted vehicle's delta-V in the branch it acts on.
fn planted_verdict(
    case: &Case,
    rec: &crash_core::reconstruct::Reconstruction,
    p: Plant,
    failures: &mut Vec<String>,
) -> Planted {
    let c = planted(case, p);
    let (v, named, detectable) = match crash_mc::refine(&c) {
        Ok(r) => (Verdict::of(&r), named(&r, &c, p), detectable(&r, &c, p)),
        Err(e) => {
            failures.push(format!("refine, {}: {e}", p.name()));
            (Verdict::failed(), false, None)
        }
    };
    let (vehicle, site) = match p {
        Plant::SeparationCourse { vehicle, .. } => (vehicle, true),
        Plant::Crush { vehicle, .. } => (vehicle, false),
    };
    let dv = |r: &crash_core::reconstruct::Reconstruction| {
        if site {
            r.site.vehicles[vehicle].delta_v
        } else {
            r.damage.vehicles[vehicle].delta_v
        }
    };
    let effect = match (dv(rec), dv(&reconstruct(&c))) {
        (Some(a), Some(b)) if a > 0.0 => Some(b / a - 1.0),
        _ => None,
    };
    Planted {
        plant: p,
        effect,
        verdict: v,
        named,
        detectable,
    }
}

/// The plant's hypothesis in the refinement's test, or one of its inputs
/// (a depth of the planted profile).
fn is_plant(p: Plant, path: &str, case: &Case) -> bool {
    p.is_hypothesis(path, case.units) || p.moved(path, case.units)
}

/// The verdict named the plant ([`Planted::named`]).
fn named(r: &crash_mc::Refinement, case: &Case, p: Plant) -> bool {
    let Some(t) = &r.test else { return false };
    let limit = crash_mc::refine::W_LIMIT;
    let Some(top) = t.suspects.first().filter(|s| s.w.abs() > limit) else {
        return false;
    };
    is_plant(p, &top.path, case)
        || t.suspects
            .iter()
            .any(|s| s.w.abs() > limit && s.alike.abs() >= crash_mc::refine::ALIKE && is_plant(p, &s.path, case))
}

/// The plant against the test's minimal detectable bias ([`Planted::detectable`]).
fn detectable(r: &crash_mc::Refinement, case: &Case, p: Plant) -> Option<bool> {
    let t = r.test.as_ref()?;
    let s = t.suspects.iter().find(|s| p.is_hypothesis(&s.path, case.units))?;
    let sd = match p {
        Plant::SeparationCourse { vehicle, .. } => case
            .uncertain
            .iter()
            .find(|u| u.target == crash_core::uncertain::Target::SeparationCourse(vehicle))
            .map(|u| u.distribution.sd())?,
        Plant::Crush { .. } => 1.0,
    };
    Some(p.size(sd) > s.detectable)
}

/// crash mc's 2.5–97.5 % intervals of the case against the truth.
fn mc_intervals(
    options: &StudyOptions,
    case: &Case,
    truth: &Truth,
    mc_seed: u64,
    failures: &mut Vec<String>,
) -> Vec<McInterval> {
    let mut mc = Vec::new();
    let run = crash_mc::run(
        case,
        &crash_mc::McOptions {
            samples: options.mc_samples,
            seed: mc_seed,
            threads: Some(1),
            model_error: true,
            outputs: crash_mc::outputs::Selection::Default,
        },
    );
    let result = match run {
        Ok(result) => result,
        Err(e) => {
            failures.push(format!("mc: {e}"));
            return mc;
        }
    };
    for i in 0..2 {
        let t = &truth.vehicles[i];
        for o in McOutput::ALL {
            let name = format!("vehicle[{}].{}", i + 1, o.key());
            let Some(summary) = result.output(&name) else { continue };
            let (Some(lo), Some(hi)) = (summary.percentile(2.5), summary.percentile(97.5)) else {
                continue;
            };
            let factor = case.units.factor(o.dimension(), LengthKind::Vehicle);
            let truth_value = match o {
                McOutput::ImpactSpeedSite | McOutput::ImpactSpeedDamage => t.impact_speed,
                McOutput::DeltaVSite | McOutput::DeltaVDamage => t.delta_v,
                McOutput::ForceAngleSite => t.force_angle,
            };
            mc.push(McInterval {
                output: o,
                vehicle: i,
                low: lo.value * factor,
                high: hi.value * factor,
                truth: truth_value,
            });
        }
    }
    mc
}

/// Run the study: every case, in parallel over `threads` (plain threads
/// taking the next index: `crash_mc::run` starts its own pool, and waiting
/// for it from inside another rayon pool's worker costs idle time), the
/// results in index order.
pub fn run(options: &StudyOptions) -> Study {
    let start = Instant::now();
    let threads = options
        .threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
        .clamp(1, options.cases.max(1));
    let next = AtomicUsize::new(0);
    let mut cases: Vec<CaseResult> = std::thread::scope(|scope| {
        let workers: Vec<_> = (0..threads)
            .map(|_| {
                scope.spawn(|| {
                    let mut done = Vec::new();
                    loop {
                        let i = next.fetch_add(1, Ordering::Relaxed);
                        if i >= options.cases {
                            break done;
                        }
                        done.push(run_case(options, i));
                    }
                })
            })
            .collect();
        workers
            .into_iter()
            .flat_map(|w| w.join().expect("a study worker panicked"))
            .collect()
    });
    cases.sort_by_key(|c| c.index);
    Study {
        options: options.clone(),
        cases,
        seconds: start.elapsed().as_secs_f64(),
        threads,
    }
}
