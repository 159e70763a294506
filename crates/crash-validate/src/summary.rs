//! The study's numbers: errors of each estimator against the truth, the
//! coverage of the stated 95 % intervals, the calibration of the stated
//! sds, the model-error priors that would calibrate them, and refine's
//! verdicts — as one serialisable [`Summary`] and as markdown.
//!
//! Conventions: speeds' errors are relative, (estimate − truth)/truth in
//! %; the PDOF's are in degrees, wrapped. Both vehicles are pooled (two
//! values per case). "90th percentile" is the nearest rank. A rate's
//! standard error is the binomial √(p(1 − p)/n) at the observed p; the two
//! vehicles of a case are not independent, so it is a little optimistic.

use crate::population::Evidence;
use crate::study::{minus, CaseResult, Estimator, McOutput, Planted, Quantity, Row, Study, StudyOptions, Verdict};
use crash_core::units::{DEGREE, MPH};
use serde::Serialize;

/// Error statistics of one estimator of one quantity.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ErrorRow {
    pub quantity: &'static str,
    pub estimator: &'static str,
    /// "%" (relative) or "deg".
    pub unit: &'static str,
    /// Values with a truth to compare (both vehicles pooled).
    pub n: usize,
    /// Values the estimator did not give.
    pub missing: usize,
    /// Mean signed error.
    pub bias: f64,
    pub mean_abs: f64,
    /// Standard error of `mean_abs`.
    pub mean_abs_se: f64,
    pub median_abs: f64,
    pub p90_abs: f64,
    /// Mean |error| in mph (speeds) or deg.
    pub mean_abs_absolute: f64,
}

/// The combined estimate against the better branch, on the values where
/// both branches and the combination exist.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Comparison {
    pub quantity: &'static str,
    pub unit: &'static str,
    pub n: usize,
    pub site_mean_abs: f64,
    pub damage_mean_abs: f64,
    pub combined_mean_abs: f64,
    /// The branch with the smaller mean |error|.
    pub better_branch: &'static str,
    /// combined − better branch, mean of the paired |error| differences, and its se.
    pub difference: f64,
    pub difference_se: f64,
    /// difference ≤ 2 se: no worse within the noise of the sample.
    pub no_worse: bool,
    /// difference < 0.
    pub better: bool,
}

/// Coverage of one kind of stated 95 % interval.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CoverageRow {
    /// "crash mc 2.5–97.5 %" or "combined ± 1.96 sd" or a branch's.
    pub interval: &'static str,
    pub output: String,
    pub n: usize,
    pub covered: usize,
    pub rate: f64,
    pub se: f64,
}

/// How the stated sds of one estimator fare: z = error / sd.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Calibration {
    pub estimator: &'static str,
    pub quantity: &'static str,
    pub n: usize,
    /// sd of z (1 when calibrated).
    pub z_sd: f64,
    /// Share with |z| ≤ 1, ≤ 1.96, ≤ 2.576 (0.683, 0.95, 0.99 when calibrated).
    pub within_1: f64,
    pub within_196: f64,
    pub within_258: f64,
    /// Empirical coverage at nominal levels (for the figure): (nominal, empirical).
    #[serde(skip)]
    pub curve: Vec<(f64, f64)>,
}

/// The relative model-error prior of one branch and quantity that would
/// calibrate its total sd (the input spread the combination propagates,
/// plus the prior), with the present one.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PriorRow {
    pub branch: &'static str,
    pub quantity: &'static str,
    pub n: usize,
    /// The present relative prior (its absolute floor is kept in the fits).
    pub present: f64,
    /// Coverage of ± 1.96 sd with the present prior, and with the input spread alone.
    pub coverage_present: f64,
    pub coverage_inputs_only: f64,
    /// The relative prior giving 95 % coverage of ± 1.96 total sd.
    pub for_95_coverage: f64,
    /// The relative prior giving mean z² = 1.
    pub for_unit_z: f64,
}

/// The site branch and the combination by the angle between the course
/// lines (the conditioning of 2.1).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BandRow {
    pub quantity: &'static str,
    /// The band, deg: [from, to).
    pub from: f64,
    pub to: f64,
    /// Values (both vehicles) in the band.
    pub n: usize,
    /// Of them, with a site value.
    pub site_n: usize,
    pub site_mean_abs: f64,
    /// Median of the site branch's stated total sd over its value (%).
    pub site_stated_sd: f64,
    /// Coverage of the site value ± 1.96 total sd.
    pub site_coverage: f64,
    pub damage_mean_abs: f64,
    pub combined_n: usize,
    pub combined_mean_abs: f64,
    pub combined_coverage: f64,
    /// Median weight of the site value in the combination.
    pub site_weight: f64,
}

/// Refine's verdict on one kind of case.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct VerdictRow {
    pub cases: String,
    pub n: usize,
    /// "cannot be reconciled" (reconciled false).
    pub flagged: usize,
    pub rate: f64,
    pub se: f64,
    /// Refine could not run.
    pub failed: usize,
    /// Cases where some input moved more than 3 sd (another possible rule), and their share.
    pub moved_over_3sd: usize,
    pub moved_over_3sd_rate: f64,
    /// Median of the largest move (sd).
    pub median_largest_move: f64,
    /// Planted cases: the input that moved most is the planted one, and its share.
    pub planted_most_moved: Option<usize>,
    pub planted_most_moved_rate: Option<f64>,
    /// Φ after refinement: median, 95th and 99th percentiles; the median χ² limit.
    pub objective_median: f64,
    pub objective_p95: f64,
    pub objective_p99: f64,
    pub limit_median: f64,
    /// Share with Φ above the clean cases' 99th percentile of Φ (a limit
    /// with a 1 % false-alarm rate by construction).
    pub over_clean_p99: f64,
    /// Median of the largest |difference|/σ of a pair before refinement.
    pub median_pair_z: f64,
    /// Planted cases: the relative change of the planted vehicle's delta-V
    /// in the branch the plant acts on, |change| 10th, 50th, 90th percentiles (%).
    pub effect_abs_percentiles: Option<[f64; 3]>,
    /// Shares of the cases where the verdict's global test (T² above the
    /// 99 % point of χ²), a single input's w-test, or a pinned input fired.
    pub global_rate: f64,
    pub single_rate: f64,
    pub pinned_rate: f64,
    /// Medians of T²/limit and of the largest |w|.
    pub statistic_ratio_median: f64,
    pub largest_w_median: f64,
    /// Planted cases: the verdict named the plant (its share of all cases).
    pub named: Option<usize>,
    pub named_rate: Option<f64>,
    /// Planted cases: how many were larger than the test's minimal
    /// detectable bias for them, and the share of those flagged.
    pub detectable: Option<usize>,
    pub detectable_flagged_rate: Option<f64>,
}

/// Percentiles of the truth, for the method section.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TruthRanges {
    pub front_to_side: usize,
    pub front_to_front: usize,
    pub front_to_rear: usize,
    pub near_axial: usize,
    /// 5th, 50th, 95th percentiles.
    pub course_line_angle_deg: [f64; 3],
    pub impact_speed_mph: [f64; 3],
    pub delta_v_mph: [f64; 3],
    pub restitution: [f64; 3],
    /// True A and B over the class values (both vehicles), percentiles.
    pub a_over_class: [f64; 3],
    pub b_over_class: [f64; 3],
    /// Draws rejected per accepted case.
    pub rejected_per_case: f64,
}

/// One branch's prior for one pair, as the study's cases had it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PriorUsed {
    pub pair: &'static str,
    pub site_relative: f64,
    pub site_absolute: f64,
    pub damage_relative: f64,
    pub damage_absolute: f64,
    /// "mph" or "deg" for the absolute parts.
    pub unit: &'static str,
}

/// Everything the study found.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Summary {
    pub cases: usize,
    pub seed: u64,
    pub mc_samples: u64,
    pub near_axial_share: f64,
    pub restitution_sd: f64,
    pub stiffness_line_sigma: [f64; 2],
    pub evidence: Evidence,
    /// True when the cases had the program's default priors (for class stiffness).
    pub default_priors: bool,
    pub priors_used: Vec<PriorUsed>,
    pub truth: TruthRanges,
    pub errors: Vec<ErrorRow>,
    pub comparisons: Vec<Comparison>,
    pub coverage: Vec<CoverageRow>,
    pub calibration: Vec<Calibration>,
    pub priors: Vec<PriorRow>,
    pub verdicts: Vec<VerdictRow>,
    pub bands: Vec<BandRow>,
    /// Failures of combine, refine or the Monte Carlo, first few.
    pub failures: Vec<String>,
    pub failure_count: usize,
    pub seconds: f64,
    pub seconds_per_case: f64,
    pub threads: usize,
    /// Signed errors per estimator, for the histograms: (quantity, estimator) → values.
    #[serde(skip)]
    pub signed_errors: Vec<(Quantity, Estimator, Vec<f64>)>,
    /// Combined z-scores of the speeds (impact speed and delta-V), for the figure.
    #[serde(skip)]
    pub combined_z: Vec<f64>,
}

/// Mean.
pub fn mean(v: &[f64]) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.iter().sum::<f64>() / v.len() as f64
}

/// Sample sd (n − 1).
pub fn sd(v: &[f64]) -> f64 {
    if v.len() < 2 {
        return f64::NAN;
    }
    let m = mean(v);
    (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (v.len() - 1) as f64).sqrt()
}

/// The nearest-rank percentile p (0–100) of v.
pub fn percentile(v: &[f64], p: f64) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    let rank = ((p / 100.0) * s.len() as f64).ceil().max(1.0) as usize;
    s[rank.min(s.len()) - 1]
}

/// The median (mean of the middle two for an even count).
pub fn median(v: &[f64]) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    let n = s.len();
    if n % 2 == 1 {
        s[n / 2]
    } else {
        0.5 * (s[n / 2 - 1] + s[n / 2])
    }
}

fn rate(k: usize, n: usize) -> (f64, f64) {
    if n == 0 {
        return (f64::NAN, f64::NAN);
    }
    let p = k as f64 / n as f64;
    (p, (p * (1.0 - p) / n as f64).sqrt())
}

/// The error of an estimate in the quantity's reporting unit: % of the
/// truth for a speed, degrees for the PDOF.
pub fn reported_error(q: Quantity, estimate: f64, truth: f64) -> f64 {
    if q.is_angle() {
        minus(q, estimate, truth) / DEGREE
    } else {
        100.0 * (estimate - truth) / truth
    }
}

fn unit_of(q: Quantity) -> &'static str {
    if q.is_angle() {
        "deg"
    } else {
        "%"
    }
}

/// Relative prior r for which a branch's total sd √(V_in + σ(r)²), σ(r) =
/// max(r |value|, floor), meets `target` (coverage of ± 1.96 sd, or mean
/// z² = 1), by bisection on [0, 3].
fn fit_prior(samples: &[(f64, f64, f64, f64)], unit_z: bool) -> f64 {
    // (error, input variance, |value|, floor)
    let measure = |r: f64| -> f64 {
        if unit_z {
            mean(
                &samples
                    .iter()
                    .map(|&(e, vin, v, f)| e * e / (vin + (r * v).max(f).powi(2)))
                    .collect::<Vec<_>>(),
            )
        } else {
            // Under-coverage as a positive number to drive down.
            let c = samples
                .iter()
                .filter(|&&(e, vin, v, f)| e.abs() <= 1.96 * (vin + (r * v).max(f).powi(2)).sqrt())
                .count() as f64
                / samples.len() as f64;
            1.0 / c.max(1e-9)
        }
    };
    // Both measures fall as r grows; find where they reach 1 (z²) or 1/0.95.
    let target = if unit_z { 1.0 } else { 1.0 / 0.95 };
    if measure(0.0) <= target {
        return 0.0;
    }
    let (mut lo, mut hi) = (0.0, 3.0);
    if measure(hi) > target {
        return f64::INFINITY;
    }
    for _ in 0..50 {
        let mid = 0.5 * (lo + hi);
        if measure(mid) > target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    hi
}

/// Two-sided normal quantile of the central level p (the z with
/// P(|Z| ≤ z) = p), by bisection on the error function's series.
fn z_of_level(p: f64) -> f64 {
    let (mut lo, mut hi) = (0.0, 6.0);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if erf(mid / std::f64::consts::SQRT_2) < p {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// erf(x), Abramowitz & Stegun 7.1.26 refined by one Newton-free series
/// for small x; |error| < 1.5e-7, ample for a figure and a table.
pub fn erf(x: f64) -> f64 {
    let t = 1.0 / (1.0 + 0.327_591_1 * x.abs());
    let y = 1.0
        - (((((1.061_405_429 * t - 1.453_152_027) * t) + 1.421_413_741) * t - 0.284_496_736) * t + 0.254_829_592)
            * t
            * (-x * x).exp();
    y.copysign(x)
}

/// Percentiles of the truth over the cases.
fn truth_ranges(cases: &[CaseResult]) -> TruthRanges {
    let mut angles = Vec::new();
    let mut speeds = Vec::new();
    let mut dvs = Vec::new();
    let mut eps = Vec::new();
    let mut a_ratio = Vec::new();
    let mut b_ratio = Vec::new();
    let (mut side, mut front, mut rear, mut axial, mut rejected) = (0, 0, 0, 0, 0usize);
    for c in cases {
        let t = &c.truth;
        angles.push(t.course_line_angle / DEGREE);
        eps.push(t.restitution);
        rejected += t.rejected;
        match t.configuration {
            crate::generate::Configuration::FrontToSide => side += 1,
            crate::generate::Configuration::FrontToFront => front += 1,
            crate::generate::Configuration::FrontToRear => rear += 1,
        }
        axial += usize::from(t.near_axial);
        for v in &t.vehicles {
            speeds.push(v.impact_speed / MPH);
            dvs.push(v.delta_v / MPH);
            a_ratio.push(v.stiffness.A / v.class_stiffness.A);
            b_ratio.push(v.stiffness.B / v.class_stiffness.B);
        }
    }
    let p3 = |v: &[f64]| [percentile(v, 5.0), percentile(v, 50.0), percentile(v, 95.0)];
    TruthRanges {
        front_to_side: side,
        front_to_front: front,
        front_to_rear: rear,
        near_axial: axial,
        course_line_angle_deg: p3(&angles),
        impact_speed_mph: p3(&speeds),
        delta_v_mph: p3(&dvs),
        restitution: p3(&eps),
        a_over_class: p3(&a_ratio),
        b_over_class: p3(&b_ratio),
        rejected_per_case: rejected as f64 / cases.len().max(1) as f64,
    }
}

/// The error rows of every quantity and estimator, with the signed errors
/// for the histograms.
#[allow(clippy::type_complexity)]
fn errors_of(cases: &[CaseResult]) -> (Vec<ErrorRow>, Vec<(Quantity, Estimator, Vec<f64>)>) {
    let mut errors = Vec::new();
    let mut signed_errors = Vec::new();
    for q in Quantity::ALL {
        for e in Estimator::ALL {
            let (row, signed) = error_row(cases, q, e);
            errors.push(row);
            signed_errors.push((q, e, signed));
        }
    }
    (errors, signed_errors)
}

/// The error row of one quantity and estimator, and its signed errors.
fn error_row(cases: &[CaseResult], q: Quantity, e: Estimator) -> (ErrorRow, Vec<f64>) {
    let mut signed = Vec::new();
    let mut absolute = Vec::new();
    let mut missing = 0;
    for c in cases {
        for i in 0..2 {
            let row = c.row(q, i);
            match row.value(e) {
                Some(x) if x.is_finite() => {
                    signed.push(reported_error(q, x, row.truth));
                    absolute.push(if q.is_angle() {
                        minus(q, x, row.truth).abs() / DEGREE
                    } else {
                        (x - row.truth).abs() / MPH
                    });
                }
                _ => missing += 1,
            }
        }
    }
    let abs: Vec<f64> = signed.iter().map(|x| x.abs()).collect();
    let row = ErrorRow {
        quantity: q.name(),
        estimator: e.name(),
        unit: unit_of(q),
        n: signed.len(),
        missing,
        bias: mean(&signed),
        mean_abs: mean(&abs),
        mean_abs_se: sd(&abs) / (abs.len() as f64).sqrt(),
        median_abs: median(&abs),
        p90_abs: percentile(&abs, 90.0),
        mean_abs_absolute: mean(&absolute),
    };
    (row, signed)
}

/// The combined estimate against the better branch, on common values.
fn comparisons_of(cases: &[CaseResult]) -> Vec<Comparison> {
    let mut comparisons = Vec::new();
    for q in Quantity::ALL {
        let mut trip = Vec::new();
        for c in cases {
            for i in 0..2 {
                let row = c.row(q, i);
                if let (Some(s), Some(d), Some(k)) = (
                    row.value(Estimator::Site),
                    row.value(Estimator::Damage),
                    row.value(Estimator::Combined),
                ) {
                    let err = |x: f64| reported_error(q, x, row.truth).abs();
                    trip.push((err(s), err(d), err(k)));
                }
            }
        }
        let site: Vec<f64> = trip.iter().map(|t| t.0).collect();
        let damage: Vec<f64> = trip.iter().map(|t| t.1).collect();
        let combined: Vec<f64> = trip.iter().map(|t| t.2).collect();
        let site_better = mean(&site) <= mean(&damage);
        let diffs: Vec<f64> = trip.iter().map(|t| t.2 - if site_better { t.0 } else { t.1 }).collect();
        let d = mean(&diffs);
        let se = sd(&diffs) / (diffs.len() as f64).sqrt();
        comparisons.push(Comparison {
            quantity: q.name(),
            unit: unit_of(q),
            n: trip.len(),
            site_mean_abs: mean(&site),
            damage_mean_abs: mean(&damage),
            combined_mean_abs: mean(&combined),
            better_branch: if site_better { "site" } else { "damage" },
            difference: d,
            difference_se: se,
            no_worse: d <= 2.0 * se,
            better: d < 0.0,
        });
    }
    comparisons
}

/// Coverage of crash mc's 2.5–97.5 % intervals (none without samples).
fn mc_coverage(o: &StudyOptions, cases: &[CaseResult]) -> Vec<CoverageRow> {
    let mut coverage = Vec::new();
    if o.mc_samples > 0 {
        for out in McOutput::ALL {
            let ivs: Vec<_> = cases
                .iter()
                .flat_map(|c| c.mc.iter().filter(|m| m.output == out))
                .collect();
            let covered = ivs.iter().filter(|m| m.covers()).count();
            let (r, se) = rate(covered, ivs.len());
            coverage.push(CoverageRow {
                interval: "crash mc 2.5–97.5 %",
                output: out.name().to_string(),
                n: ivs.len(),
                covered,
                rate: r,
                se,
            });
        }
    }
    coverage
}

/// Coverage and calibration of the combined estimate's sd and of each
/// branch's total sd, with the combined speeds' z-scores for the figure.
fn calibration_of(cases: &[CaseResult]) -> (Vec<CoverageRow>, Vec<Calibration>, Vec<f64>) {
    let mut coverage = Vec::new();
    let mut calibration = Vec::new();
    let mut combined_z = Vec::new();
    for (label, estimator) in [
        ("combined ± 1.96 sd", Estimator::Combined),
        ("site ± 1.96 total sd", Estimator::Site),
        ("damage ± 1.96 total sd", Estimator::Damage),
    ] {
        for q in Quantity::ALL {
            let z = z_scores(cases, q, estimator);
            let covered = z.iter().filter(|z| z.abs() <= 1.96).count();
            let (r, se) = rate(covered, z.len());
            coverage.push(CoverageRow {
                interval: label,
                output: q.name().to_string(),
                n: z.len(),
                covered,
                rate: r,
                se,
            });
            let share = |k: f64| z.iter().filter(|z| z.abs() <= k).count() as f64 / z.len().max(1) as f64;
            let curve = (1..=99)
                .map(|p| {
                    let level = p as f64 / 100.0;
                    (level, share(z_of_level(level)))
                })
                .collect();
            if estimator == Estimator::Combined && !q.is_angle() {
                combined_z.extend(z.iter().copied());
            }
            calibration.push(Calibration {
                estimator: estimator.name(),
                quantity: q.name(),
                n: z.len(),
                z_sd: (mean(&z.iter().map(|z| z * z).collect::<Vec<_>>())).sqrt(),
                within_1: share(1.0),
                within_196: share(1.96),
                within_258: share(2.576),
                curve,
            });
        }
    }
    (coverage, calibration, combined_z)
}

/// z = error / stated sd of one estimator of one quantity, both vehicles.
fn z_scores(cases: &[CaseResult], q: Quantity, estimator: Estimator) -> Vec<f64> {
    let mut z = Vec::new();
    for c in cases {
        for i in 0..2 {
            let row = c.row(q, i);
            let sd = match estimator {
                Estimator::Combined => row.combined_sd,
                Estimator::Site => row.site_sd,
                _ => row.damage_sd,
            };
            // The branch's value in the combination: the force
            // angle pair's damage half is the examination PDOF.
            if let (Some(x), Some(s)) = (row.value(estimator), sd) {
                if s > 0.0 && x.is_finite() {
                    z.push(minus(q, x, row.truth) / s);
                }
            }
        }
    }
    z
}

/// Priors that would calibrate each branch's total sd: samples of
/// (error, input variance, scale, floor), σ_model(r) = max(r · scale, floor):
/// a speed's prior is relative with an absolute floor (scale |value|),
/// an angle's absolute (scale 1, no floor).
fn priors_of(o: &StudyOptions, cases: &[CaseResult]) -> Vec<PriorRow> {
    let agreement = o.agreement();
    let mut priors = Vec::new();
    for (branch, estimator) in [("site", Estimator::Site), ("damage", Estimator::Damage)] {
        for q in Quantity::ALL {
            let tolerance = agreement.tolerance(q.pair());
            let m = if estimator == Estimator::Site {
                tolerance.site
            } else {
                tolerance.damage
            };
            let (present, floor) = if q.is_angle() {
                (m.absolute, 0.0)
            } else {
                (m.relative, m.absolute)
            };
            let samples = prior_samples(cases, q, estimator, floor);
            if samples.is_empty() {
                continue;
            }
            let covered = |r: f64, floor_on: bool| {
                samples
                    .iter()
                    .filter(|&&(e, vin, v, f)| {
                        let model = if floor_on { (r * v).max(f) } else { r * v };
                        e.abs() <= 1.96 * (vin + model * model).sqrt()
                    })
                    .count() as f64
                    / samples.len() as f64
            };
            let unit = if q.is_angle() { 1.0 / DEGREE } else { 1.0 };
            priors.push(PriorRow {
                branch,
                quantity: q.name(),
                n: samples.len(),
                present: present * unit,
                coverage_present: covered(present, true),
                coverage_inputs_only: covered(0.0, false),
                for_95_coverage: fit_prior(&samples, false) * unit,
                for_unit_z: fit_prior(&samples, true) * unit,
            });
        }
    }
    priors
}

/// The (error, input variance, scale, floor) samples of one branch and
/// quantity for [`fit_prior`].
fn prior_samples(cases: &[CaseResult], q: Quantity, estimator: Estimator, floor: f64) -> Vec<(f64, f64, f64, f64)> {
    let mut samples = Vec::new();
    for c in cases {
        for i in 0..2 {
            let row = c.row(q, i);
            let (sd, model) = if estimator == Estimator::Site {
                (row.site_sd, row.site_model_sd)
            } else {
                (row.damage_sd, row.damage_model_sd)
            };
            let (Some(x), Some(sd), Some(model)) = (row.value(estimator), sd, model) else {
                continue;
            };
            let vin = (sd * sd - model * model).max(0.0);
            let scale = if q.is_angle() { 1.0 } else { x.abs() };
            samples.push((minus(q, x, row.truth), vin, scale, floor));
        }
    }
    samples
}

/// Refine's verdicts on the clean cases and on each kind of planted case.
fn verdicts_of(o: &StudyOptions, cases: &[CaseResult]) -> Vec<VerdictRow> {
    let clean_phi: Vec<f64> = cases.iter().filter_map(|c| c.clean.objective_after).collect();
    let clean_p99 = percentile(&clean_phi, 99.0);
    let mut verdicts = Vec::new();
    let clean: Vec<(Option<&Planted>, &Verdict)> = cases.iter().map(|c| (None, &c.clean)).collect();
    verdicts.push(verdict_row("clean (false alarm)".into(), &clean, clean_p99));
    if o.planted {
        let kinds = cases.first().map_or(0, |c| c.planted.len());
        for k in 0..kinds {
            let name = cases[0].planted[k].plant.name();
            let effects: Vec<f64> = cases
                .iter()
                .filter_map(|c| c.planted.get(k).and_then(|p| p.effect))
                .map(|e| 100.0 * e.abs())
                .collect();
            let v: Vec<(Option<&Planted>, &Verdict)> = cases
                .iter()
                .filter_map(|c| c.planted.get(k).map(|p| (Some(p), &p.verdict)))
                .collect();
            let mut row = verdict_row(name, &v, clean_p99);
            if !effects.is_empty() {
                row.effect_abs_percentiles = Some([
                    percentile(&effects, 10.0),
                    percentile(&effects, 50.0),
                    percentile(&effects, 90.0),
                ]);
            }
            verdicts.push(row);
        }
    }
    verdicts
}

/// The verdict row of one kind of case; `clean_p99` is the clean cases'
/// 99th percentile of Φ.
fn verdict_row(name: String, v: &[(Option<&Planted>, &Verdict)], clean_p99: f64) -> VerdictRow {
    let units = crash_core::units::UnitSystem::Us;
    let ran: Vec<&(Option<&Planted>, &Verdict)> = v.iter().filter(|(_, v)| v.reconciled.is_some()).collect();
    let n = ran.len();
    let flagged = ran.iter().filter(|(_, v)| v.reconciled == Some(false)).count();
    let (r, se) = rate(flagged, n);
    let moves: Vec<f64> = ran.iter().filter_map(|(_, v)| v.largest_move).collect();
    let over = moves.iter().filter(|m| **m > 3.0).count();
    let is_planted = v.first().is_some_and(|(p, _)| p.is_some());
    let found = is_planted.then(|| {
        ran.iter()
            .filter(|(p, v)| match (p, &v.most_moved) {
                (Some(p), Some(path)) => p.plant.moved(path, units),
                _ => false,
            })
            .count()
    });
    let named = is_planted.then(|| ran.iter().filter(|(p, _)| p.is_some_and(|p| p.named)).count());
    let detectable: Vec<&&(Option<&Planted>, &Verdict)> = ran
        .iter()
        .filter(|(p, _)| p.is_some_and(|p| p.detectable == Some(true)))
        .collect();
    let detectable_flagged = detectable.iter().filter(|(_, v)| v.reconciled == Some(false)).count();
    let phi: Vec<f64> = ran.iter().filter_map(|(_, v)| v.objective_after).collect();
    let limits: Vec<f64> = ran
        .iter()
        .filter_map(|(_, v)| v.statistic_limit.or(v.chi2_limit))
        .collect();
    let pair_z: Vec<f64> = ran.iter().filter_map(|(_, v)| v.largest_pair_z).collect();
    let ratios: Vec<f64> = ran
        .iter()
        .filter_map(|(_, v)| Some(v.statistic? / v.statistic_limit?))
        .collect();
    let ws: Vec<f64> = ran.iter().filter_map(|(_, v)| v.largest_w).collect();
    let share = |f: &dyn Fn(&Verdict) -> bool| rate(ran.iter().filter(|(_, v)| f(v)).count(), n).0;
    VerdictRow {
        objective_median: median(&phi),
        objective_p95: percentile(&phi, 95.0),
        objective_p99: percentile(&phi, 99.0),
        limit_median: median(&limits),
        over_clean_p99: phi.iter().filter(|x| **x > clean_p99).count() as f64 / phi.len().max(1) as f64,
        median_pair_z: median(&pair_z),
        effect_abs_percentiles: None,
        cases: name,
        n,
        flagged,
        rate: r,
        se,
        failed: v.len() - n,
        moved_over_3sd: over,
        moved_over_3sd_rate: rate(over, n).0,
        median_largest_move: median(&moves),
        planted_most_moved: found,
        planted_most_moved_rate: found.map(|k| rate(k, n).0),
        global_rate: share(&|v| v.global_fails),
        single_rate: share(&|v| v.single_fails),
        pinned_rate: share(&|v| v.pinned),
        statistic_ratio_median: median(&ratios),
        largest_w_median: median(&ws),
        named,
        named_rate: named.map(|k| rate(k, n).0),
        detectable: is_planted.then_some(detectable.len()),
        detectable_flagged_rate: is_planted.then(|| rate(detectable_flagged, detectable.len()).0),
    }
}

/// The site branch and the combination by the angle between the course lines.
fn bands_of(cases: &[CaseResult]) -> Vec<BandRow> {
    let mut bands = Vec::new();
    for q in [Quantity::ImpactSpeed, Quantity::DeltaV] {
        for (from, to) in [(0.0, 10.0), (10.0, 20.0), (20.0, 40.0), (40.0, 90.1)] {
            let rows: Vec<_> = cases
                .iter()
                .filter(|c| {
                    let a = c.truth.course_line_angle / DEGREE;
                    a >= from && a < to
                })
                .flat_map(|c| (0..2).map(move |i| *c.row(q, i)))
                .collect();
            if rows.is_empty() {
                continue;
            }
            bands.push(band_row(q, from, to, &rows));
        }
    }
    bands
}

/// The band row of one quantity over the rows with a course-line angle in [from, to).
fn band_row(q: Quantity, from: f64, to: f64, rows: &[Row]) -> BandRow {
    let err = |r: &Row, e: Estimator| r.value(e).map(|x| reported_error(q, x, r.truth).abs());
    let site: Vec<f64> = rows.iter().filter_map(|r| err(r, Estimator::Site)).collect();
    let damage: Vec<f64> = rows.iter().filter_map(|r| err(r, Estimator::Damage)).collect();
    let combined: Vec<f64> = rows.iter().filter_map(|r| err(r, Estimator::Combined)).collect();
    let stated: Vec<f64> = rows
        .iter()
        .filter_map(|r| Some(100.0 * r.site_sd? / r.value(Estimator::Site)?.abs()))
        .collect();
    let covered = |e: Estimator| {
        let z: Vec<bool> = rows
            .iter()
            .filter_map(|r| {
                let sd = if e == Estimator::Site { r.site_sd } else { r.combined_sd }?;
                Some((r.value(e)? - r.truth).abs() <= 1.96 * sd)
            })
            .collect();
        z.iter().filter(|c| **c).count() as f64 / z.len().max(1) as f64
    };
    let weights: Vec<f64> = rows.iter().filter_map(|r| r.site_weight).collect();
    BandRow {
        quantity: q.name(),
        from,
        to: to.min(90.0),
        n: rows.len(),
        site_n: site.len(),
        site_mean_abs: mean(&site),
        site_stated_sd: median(&stated),
        site_coverage: covered(Estimator::Site),
        damage_mean_abs: mean(&damage),
        combined_n: combined.len(),
        combined_mean_abs: mean(&combined),
        combined_coverage: covered(Estimator::Combined),
        site_weight: median(&weights),
    }
}

/// The priors the study's cases had, for the impact-speed, delta-V and
/// force-angle pairs.
fn priors_used(o: &StudyOptions) -> Vec<PriorUsed> {
    let used = o.agreement();
    [
        crash_core::agreement::PairKind::ImpactSpeed,
        crash_core::agreement::PairKind::DeltaV,
        crash_core::agreement::PairKind::ForceAngle,
    ]
    .into_iter()
    .map(|k| {
        let t = used.tolerance(k);
        let (f, unit) = if k == crash_core::agreement::PairKind::ForceAngle {
            (DEGREE, "deg")
        } else {
            (MPH, "mph")
        };
        PriorUsed {
            pair: k.key(),
            site_relative: t.site.relative,
            site_absolute: t.site.absolute / f,
            damage_relative: t.damage.relative,
            damage_absolute: t.damage.absolute / f,
            unit,
        }
    })
    .collect()
}

impl Summary {
    /// Compute the summary of a study.
    pub fn of(study: &Study, evidence: Evidence) -> Summary {
        let o = &study.options;
        let cases = &study.cases;
        let (errors, signed_errors) = errors_of(cases);
        let mut coverage = mc_coverage(o, cases);
        let (interval_coverage, calibration, combined_z) = calibration_of(cases);
        coverage.extend(interval_coverage);
        let failures: Vec<String> = cases
            .iter()
            .flat_map(|c| c.failures.iter().map(move |f| format!("case {}: {f}", c.index)))
            .collect();
        Summary {
            default_priors: o.priors.is_none(),
            priors_used: priors_used(o),
            cases: cases.len(),
            seed: o.seed,
            mc_samples: o.mc_samples,
            near_axial_share: o.generate.near_axial_share,
            restitution_sd: o.generate.restitution_sd,
            stiffness_line_sigma: [o.generate.population.intercept_sigma, o.generate.population.slope_sigma],
            evidence,
            truth: truth_ranges(cases),
            errors,
            comparisons: comparisons_of(cases),
            coverage,
            calibration,
            priors: priors_of(o, cases),
            verdicts: verdicts_of(o, cases),
            bands: bands_of(cases),
            failure_count: failures.len(),
            failures: failures.into_iter().take(10).collect(),
            seconds: study.seconds,
            seconds_per_case: cases.iter().map(|c| c.seconds).sum::<f64>() / cases.len().max(1) as f64,
            threads: study.threads,
            signed_errors,
            combined_z,
        }
    }

    /// The program's priors with the impact-speed, delta-V and force-angle
    /// priors replaced by the ones this study fits for 95 % coverage
    /// ([`PriorRow::for_95_coverage`]; the closing speed takes the impact
    /// speed's); the absolute floors and every other pair kept.
    pub fn calibrated_priors(
        &self,
        mut base: crash_core::agreement::AgreementOptions,
    ) -> crash_core::agreement::AgreementOptions {
        use crash_core::agreement::PairKind;
        let fit = |branch: &str, q: Quantity| {
            self.priors
                .iter()
                .find(|r| r.branch == branch && r.quantity == q.name())
                .map(|r| r.for_95_coverage)
                .filter(|x| x.is_finite())
        };
        for (kind, q) in [
            (PairKind::ImpactSpeed, Quantity::ImpactSpeed),
            (PairKind::ClosingSpeed, Quantity::ImpactSpeed),
            (PairKind::DeltaV, Quantity::DeltaV),
        ] {
            let t = base.tolerance_mut(kind);
            if let Some(r) = fit("site", q) {
                t.site.relative = r;
            }
            if let Some(r) = fit("damage", q) {
                t.damage.relative = r;
            }
        }
        let t = base.tolerance_mut(PairKind::ForceAngle);
        if let Some(a) = fit("site", Quantity::Pdof) {
            t.site.absolute = a * DEGREE;
        }
        if let Some(a) = fit("damage", Quantity::Pdof) {
            t.damage.absolute = a * DEGREE;
        }
        base
    }

    /// The error row of a quantity and estimator.
    pub fn error(&self, q: Quantity, e: Estimator) -> Option<&ErrorRow> {
        self.errors
            .iter()
            .find(|r| r.quantity == q.name() && r.estimator == e.name())
    }

    /// The coverage row of an interval kind and output.
    pub fn coverage_of(&self, interval: &str, output: &str) -> Option<&CoverageRow> {
        self.coverage
            .iter()
            .find(|r| r.interval == interval && r.output == output)
    }

    /// The JSON value of the summary.
    pub fn to_json(&self) -> serde_json::Value {
        serde_json::to_value(self).unwrap_or(serde_json::Value::Null)
    }

    /// The summary as markdown (the docs' tables).
    pub fn to_markdown(&self) -> String {
        crate::figures::markdown(self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percentiles_and_levels() {
        let v: Vec<f64> = (1..=10).map(f64::from).collect();
        assert!((percentile(&v, 90.0) - 9.0).abs() < 1e-12);
        assert!((median(&v) - 5.5).abs() < 1e-12);
        assert!((z_of_level(0.95) - 1.959_964).abs() < 1e-4);
        assert!((erf(1.0) - 0.842_700_79).abs() < 2e-7);
    }
}
