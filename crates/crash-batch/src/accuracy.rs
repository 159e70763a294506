//! How well crush predicts speed on real tests: the bundled NHTSA
//! full-width frontal rigid-barrier tests, each test's impact speed
//! predicted from its own crush profile with coefficients that did not see
//! it.
//!
//! For every vehicle (make, model, model year) with two or more usable
//! tests, each test is left out in turn and its coefficients come from the
//! vehicle's other tests: with one other test, that test's A and B for the
//! assumed intercept V_o (crash-stiffness `derive`); with several, the
//! least-squares fit of crash-stiffness (`fit`), or, when the fit cannot
//! be made (the tests are too alike), their mean A and B. Baselines for
//! comparison: the mean of the other tests' A and B (what a case file's
//! `stiffness = { vehicle = "…" }` gives), the median A and B of every
//! other vehicle's tests, and each CRASH3 class line of the paper's Table 1
//! at the test vehicle's own M/w.
//!
//! The prediction is the damage branch of the program for a centred
//! full-width frontal impact into a fixed barrier: crush energy E (3.2b)
//! over the test's profile, ε' from the mean crush (3.4), E* (4.3b),
//! ΔV (4.6a with the other mass infinite) and the approach speed
//! ΔV/(1 + ε) (4.3a), with γ = 1 (a full-width wall leaves the vehicle no
//! rotation). With the default (barrier) rebound reading ε cancels and the
//! prediction is √(2E/M); the full reading is reported beside it.

use std::collections::BTreeMap;
use std::fmt::Write;

use crash_core::case::{CrushProfile, ReboundFactor, Stiffness};
use crash_core::crush::{crush_energy, mean_crush_measured};
use crash_core::damage::{delta_v_from_energy, equivalent_energy, rebound_factor, restitution_from_crush};
use crash_core::units::{KMH, MPH};
use crash_stiffness::classes::{class_stiffness, ClassFace};
use crash_stiffness::dataset::{Dataset, Summary};
use crash_stiffness::derive::{DerivedTest, DEFAULT_INTERCEPT};
use crash_stiffness::fit::{fit, FitTest};
use crash_stiffness::records::{self, BarrierTest, VehicleKey};
use serde_json::{json, Value};

use crate::Error;

/// Options of [`accuracy_report`].
#[derive(Clone, Debug)]
pub struct AccuracyOptions {
    /// V_o assumed for a single test's coefficients and for the per-test
    /// A, B of the baselines (m/s). Default 5 mph.
    pub intercept: f64,
    /// How many worst predictions to list.
    pub worst: usize,
}

impl Default for AccuracyOptions {
    fn default() -> Self {
        AccuracyOptions {
            intercept: DEFAULT_INTERCEPT,
            worst: 10,
        }
    }
}

/// Approach speed into a fixed barrier from a test's crush profile (m/s).
///
/// Formula: E = 3.2b; ε' = 0.358 (1 − C̄/36.8 in) (3.4); E* = E f(ε) (4.3b);
/// ΔV = √(2 E*/M) (4.6a, other mass infinite, γ = 1); V̂ = ΔV/(1 + ε) (4.3a).
/// Units: SI; returns m/s.
/// Reference: Fonda, CRASH Revisited, eqs. 3.2b, 3.4, 4.3a,b, 4.6a.
pub(crate) fn barrier_speed(test: &BarrierTest, stiffness: Stiffness, reading: ReboundFactor) -> f64 {
    // A test's profile is checked when the records are read; one that is
    // not a profile has no energy.
    let energy = CrushProfile::new(test.segment_widths.clone(), test.crush.clone())
        .map_or(f64::NAN, |profile| crush_energy(stiffness, &profile));
    let eps = restitution_from_crush(mean_crush_measured(&test.segment_widths, &test.crush));
    let e_star = equivalent_energy(energy, 1.0, rebound_factor(eps, reading));
    let dv = delta_v_from_energy(e_star, test.mass, f64::INFINITY, [1.0, 1.0]);
    dv / (1.0 + eps)
}

/// How the leave-one-out coefficients of a test were found.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Source {
    /// One other test, its A and B at V_o.
    Single,
    /// The least-squares fit of the other tests.
    Fit,
    /// The fit with V_o held at 0 (its optimum had V_o < 0).
    FitConstrained,
    /// The fit could not be made: the mean of the others' A and B.
    MeanAfterFailedFit,
}

impl Source {
    fn describe(self) -> &'static str {
        match self {
            Source::Single => "one other test at V_o",
            Source::Fit => "fit of the other tests",
            Source::FitConstrained => "fit of the other tests, V_o held at 0",
            Source::MeanAfterFailedFit => "mean of the other tests (fit not possible)",
        }
    }
}

/// The methods compared, in table order.
const METHODS: &[(&str, &str)] = &[
    (
        "loo",
        "same vehicle's other tests: one test at V_o, or the least-squares fit",
    ),
    ("loo_full_rebound", "the same, full rebound reading (1 + ε)²/(1 − ε²)"),
    (
        "loo_mean",
        "same vehicle's other tests: mean A, B at V_o (a case file's { vehicle })",
    ),
    ("median", "median A, B of all other vehicles' tests at V_o"),
    ("class1", "CRASH3 class 1, Table 1 front line"),
    ("class2", "CRASH3 class 2, Table 1 front line"),
    ("class3", "CRASH3 class 3, Table 1 front line"),
    ("class4", "CRASH3 class 4, Table 1 front line"),
    ("class5", "CRASH3 class 5, Table 1 front line"),
];

/// One test's predictions, by method (m/s).
struct Prediction<'d> {
    test: &'d DerivedTest,
    vehicle: &'d VehicleKey,
    tests_of_vehicle: usize,
    source: Source,
    predicted: Vec<f64>,
}

/// Error statistics of one method (mph and %).
struct Stats {
    n: usize,
    mean: f64,
    mean_abs: f64,
    median_abs: f64,
    p90_abs: f64,
    max_abs: f64,
    mean_pct: f64,
    mean_abs_pct: f64,
}

fn stats(errors_mph: &[f64], errors_pct: &[f64]) -> Stats {
    let n = errors_mph.len();
    let mut abs: Vec<f64> = errors_mph.iter().map(|e| e.abs()).collect();
    abs.sort_by(f64::total_cmp);
    let median = median_of_sorted(&abs);
    // Nearest rank: the smallest value with at least 90 % of the errors at or below it.
    let p90 = abs[(9 * n).div_ceil(10) - 1];
    let mean = |x: &[f64]| x.iter().sum::<f64>() / x.len() as f64;
    Stats {
        n,
        mean: mean(errors_mph),
        mean_abs: mean(&abs),
        median_abs: median,
        p90_abs: p90,
        max_abs: abs[n - 1],
        mean_pct: mean(errors_pct),
        mean_abs_pct: errors_pct.iter().map(|e| e.abs()).sum::<f64>() / n as f64,
    }
}

fn median(mut x: Vec<f64>) -> f64 {
    x.sort_by(f64::total_cmp);
    median_of_sorted(&x)
}

/// The median of values sorted ascending (the mean of the middle two for an
/// even count); not empty.
fn median_of_sorted(x: &[f64]) -> f64 {
    let n = x.len();
    if n % 2 == 1 {
        x[n / 2]
    } else {
        0.5 * (x[n / 2 - 1] + x[n / 2])
    }
}

/// The leave-one-out coefficients of a test from the vehicle's others.
fn leave_one_out(others: &[&DerivedTest]) -> (Stiffness, Source) {
    if let [one] = others {
        return (one.stiffness, Source::Single);
    }
    let tests: Vec<FitTest> = others
        .iter()
        .map(|d| FitTest {
            label: d.test.test_no.clone(),
            mass: d.test.mass,
            speed: d.test.speed,
            segment_widths: d.test.segment_widths.clone(),
            crush: d.test.crush.clone(),
        })
        .collect();
    match fit(&tests) {
        Ok(f) if f.intercept_constrained => (f.stiffness, Source::FitConstrained),
        Ok(f) => (f.stiffness, Source::Fit),
        Err(_) => (mean_of(others), Source::MeanAfterFailedFit),
    }
}

fn mean_of(tests: &[&DerivedTest]) -> Stiffness {
    let owned: Vec<DerivedTest> = tests.iter().map(|d| (*d).clone()).collect();
    Summary::of(&owned).map_or(
        Stiffness {
            A: f64::NAN,
            B: f64::NAN,
            G: f64::NAN,
        },
        |s| s.case_stiffness(),
    )
}

fn mph(x: f64) -> String {
    format!("{:.1}", x)
}

fn signed(x: f64) -> String {
    let s = format!("{x:.1}");
    if s == "-0.0" {
        "0.0".into()
    } else if x > 0.0 && s != "0.0" {
        format!("+{s}")
    } else {
        s.replace('-', "−")
    }
}

/// The accuracy report: markdown (for `docs/accuracy.md`) and the same
/// numbers as JSON, from the bundled NHTSA tests. Deterministic: the same
/// data and options give the same text.
pub fn accuracy_report(options: &AccuracyOptions) -> Result<(String, Value), Error> {
    let data = Dataset::nhtsa(options.intercept).map_err(|e| Error::Accuracy(e.to_string()))?;
    let parsed = records::nhtsa();
    let mut by_vehicle: BTreeMap<&VehicleKey, Vec<&DerivedTest>> = BTreeMap::new();
    for t in &data.tests {
        if let Some(v) = &t.test.vehicle {
            by_vehicle.entry(v).or_default().push(t);
        }
    }
    let repeated: Vec<(&VehicleKey, &Vec<&DerivedTest>)> = by_vehicle
        .iter()
        .filter(|(_, t)| t.len() >= 2)
        .map(|(v, t)| (*v, t))
        .collect();
    if repeated.is_empty() {
        return Err(Error::Accuracy("no vehicle has two usable tests".into()));
    }
    let predictions = predict_all(&data, &repeated)?;
    let (table, sources) = method_table(&predictions);
    let worst = worst_of(&predictions, options.worst);
    let counts = Counts {
        rows: parsed.rows,
        usable: parsed.tests.len(),
        above_intercept: data.tests.len(),
        vehicles: by_vehicle.len(),
        repeated: repeated.len(),
        intercept_mph: options.intercept / MPH,
    };
    let findings = Findings {
        counts: &counts,
        predictions: &predictions,
        table: &table,
        sources: &sources,
        worst: &worst,
    };
    Ok((markdown(&findings), json_report(&findings)))
}

/// What the study found, as both its reports give it.
struct Findings<'a, 'd> {
    counts: &'a Counts,
    predictions: &'a [Prediction<'d>],
    /// The statistics of each method.
    table: &'a [Stats],
    /// How many predictions each source of coefficients made.
    sources: &'a BTreeMap<Source, usize>,
    /// The largest errors.
    worst: &'a [&'a Prediction<'d>],
}

/// What the study read and used.
struct Counts {
    rows: usize,
    usable: usize,
    above_intercept: usize,
    vehicles: usize,
    repeated: usize,
    intercept_mph: f64,
}

/// Every test of a vehicle with repeat tests predicted from its own crush,
/// with each method's coefficients.
fn predict_all<'d>(
    data: &'d Dataset,
    repeated: &[(&'d VehicleKey, &Vec<&'d DerivedTest>)],
) -> Result<Vec<Prediction<'d>>, Error> {
    let mut predictions = Vec::new();
    for (vehicle, tests) in repeated {
        // The dataset-wide median of every other vehicle's tests.
        let others = || data.tests.iter().filter(|t| t.test.vehicle.as_ref() != Some(*vehicle));
        let a = median(others().map(|t| t.stiffness.A).collect());
        let b = median(others().map(|t| t.stiffness.B).collect());
        #[allow(non_snake_case)]
        let median_stiffness = Stiffness {
            A: a,
            B: b,
            G: crash_core::stiffness::square_completing_G(a, b),
        };
        for (i, test) in tests.iter().enumerate() {
            let others: Vec<&DerivedTest> = tests
                .iter()
                .enumerate()
                .filter(|(j, _)| *j != i)
                .map(|(_, t)| *t)
                .collect();
            let (loo, source) = leave_one_out(&others);
            let t = &test.test;
            let mut predicted = vec![
                barrier_speed(t, loo, ReboundFactor::Barrier),
                barrier_speed(t, loo, ReboundFactor::Full),
                barrier_speed(t, mean_of(&others), ReboundFactor::Barrier),
                barrier_speed(t, median_stiffness, ReboundFactor::Barrier),
            ];
            for class in 1..=5 {
                let s = class_stiffness(class, ClassFace::Front, t.mass, t.width)
                    .map_err(|e| Error::Accuracy(e.to_string()))?;
                predicted.push(barrier_speed(t, s, ReboundFactor::Barrier));
            }
            predictions.push(Prediction {
                test,
                vehicle,
                tests_of_vehicle: tests.len(),
                source,
                predicted,
            });
        }
    }

    Ok(predictions)
}

/// The error statistics of each method, and how many tests took their
/// leave-one-out coefficients from each source.
fn method_table(predictions: &[Prediction]) -> (Vec<Stats>, BTreeMap<Source, usize>) {
    let table: Vec<Stats> = (0..METHODS.len())
        .map(|m| {
            let e: Vec<f64> = predictions
                .iter()
                .map(|p| (p.predicted[m] - p.test.test.speed) / MPH)
                .collect();
            let pct: Vec<f64> = predictions
                .iter()
                .map(|p| 100.0 * (p.predicted[m] - p.test.test.speed) / p.test.test.speed)
                .collect();
            stats(&e, &pct)
        })
        .collect();
    let mut sources: BTreeMap<Source, usize> = BTreeMap::new();
    for p in predictions {
        *sources.entry(p.source).or_default() += 1;
    }
    (table, sources)
}

/// The worst predictions with the vehicle's own coefficients, worst first.
fn worst_of<'p, 'd>(predictions: &'p [Prediction<'d>], n: usize) -> Vec<&'p Prediction<'d>> {
    let mut worst: Vec<&Prediction> = predictions.iter().collect();
    worst.sort_by(|x, y| {
        let e = |p: &Prediction| (p.predicted[0] - p.test.test.speed).abs();
        e(y).total_cmp(&e(x))
            .then_with(|| x.test.test.line.cmp(&y.test.test.line))
    });
    worst.truncate(n);
    worst
}

/// The study as Markdown (docs/accuracy.md's tables).
fn markdown(f: &Findings) -> String {
    let (v0, usable, vehicles, n_tests) = (
        f.counts.intercept_mph,
        f.counts.usable,
        f.counts.vehicles,
        f.predictions.len(),
    );
    let mut md = String::new();
    let _ = writeln!(md, "### Data\n");
    let _ = writeln!(
        md,
        "- `crates/crash-stiffness/data/nhtsa-frontal-barrier.csv`: {} rows, {usable} usable tests \
         (the rules of docs/accuracy.md, Method), {} with a speed above V_o = {v0} mph.",
        f.counts.rows, f.counts.above_intercept
    );
    let _ = writeln!(
        md,
        "- {vehicles} vehicles (make, model, model year); {} of them have two or more usable tests: \
         their {n_tests} tests are the test set.",
        f.counts.repeated
    );
    let _ = writeln!(
        md,
        "- Leave-one-out coefficients: {}.\n",
        f.sources
            .iter()
            .map(|(s, n)| format!("{n} from {}", s.describe()))
            .collect::<Vec<_>>()
            .join(", ")
    );
    let _ = writeln!(md, "### Error of the predicted impact speed (predicted − measured)\n");
    let _ = writeln!(
        md,
        "| coefficients | tests | mean error | mean \\|error\\| | median \\|error\\| | 90th percentile \\|error\\| | worst \\|error\\| |"
    );
    let _ = writeln!(md, "|---|---:|---:|---:|---:|---:|---:|");
    for ((_, label), s) in METHODS.iter().zip(f.table) {
        let _ = writeln!(
            md,
            "| {label} | {} | {} mph ({} %) | {} mph ({} %) | {} mph | {} mph | {} mph |",
            s.n,
            signed(s.mean),
            signed(s.mean_pct),
            mph(s.mean_abs),
            mph(s.mean_abs_pct),
            mph(s.median_abs),
            mph(s.p90_abs),
            mph(s.max_abs)
        );
    }
    let _ = writeln!(
        md,
        "\n### The {} worst predictions with the vehicle's other tests\n",
        f.worst.len()
    );
    let _ = writeln!(
        md,
        "| NHTSA test | vehicle | its tests | mass kg | measured km/h (mph) | predicted km/h (mph) | error mph | coefficients |"
    );
    let _ = writeln!(md, "|---|---|---:|---:|---:|---:|---:|---|");
    for p in f.worst {
        let t = &p.test.test;
        let _ = writeln!(
            md,
            "| {} | {} | {} | {:.0} | {:.1} ({:.1}) | {:.1} ({:.1}) | {} | {} |",
            t.test_no,
            p.vehicle,
            p.tests_of_vehicle,
            t.mass,
            t.speed / KMH,
            t.speed / MPH,
            p.predicted[0] / KMH,
            p.predicted[0] / MPH,
            signed((p.predicted[0] - t.speed) / MPH),
            p.source.describe()
        );
    }

    md
}

/// The study as JSON (`crash accuracy --json`).
fn json_report(f: &Findings) -> Value {
    let methods: Vec<Value> = METHODS
        .iter()
        .zip(f.table)
        .map(|((key, label), s)| {
            json!({
                "key": key, "label": label, "tests": s.n,
                "mean_error_mph": s.mean, "mean_abs_error_mph": s.mean_abs,
                "median_abs_error_mph": s.median_abs, "p90_abs_error_mph": s.p90_abs,
                "max_abs_error_mph": s.max_abs,
                "mean_error_percent": s.mean_pct, "mean_abs_error_percent": s.mean_abs_pct,
            })
        })
        .collect();
    let per_test: Vec<Value> = f
        .predictions
        .iter()
        .map(|p| {
            let t = &p.test.test;
            let mut by = serde_json::Map::new();
            for ((key, _), v) in METHODS.iter().zip(&p.predicted) {
                by.insert((*key).into(), json!(v / MPH));
            }
            json!({
                "test_no": t.test_no, "line": t.line, "vehicle": p.vehicle.to_string(),
                "tests_of_vehicle": p.tests_of_vehicle, "mass_kg": t.mass,
                "speed_mph": t.speed / MPH, "coefficients": p.source.describe(),
                "predicted_mph": Value::Object(by),
            })
        })
        .collect();
    json!({
        "data": "crates/crash-stiffness/data/nhtsa-frontal-barrier.csv",
        "intercept_mph": f.counts.intercept_mph,
        "rows": f.counts.rows,
        "usable_tests": f.counts.usable,
        "tests_above_intercept": f.counts.above_intercept,
        "vehicles": f.counts.vehicles,
        "vehicles_with_repeat_tests": f.counts.repeated,
        "tests": f.predictions.len(),
        "coefficients": f.sources.iter().map(|(s, n)| json!({"from": s.describe(), "tests": n})).collect::<Vec<_>>(),
        "methods": methods,
        "worst": f.worst.iter().map(|p| json!({
            "test_no": p.test.test.test_no, "vehicle": p.vehicle.to_string(),
            "speed_mph": p.test.test.speed / MPH, "predicted_mph": p.predicted[0] / MPH,
        })).collect::<Vec<_>>(),
        "predictions": per_test,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crash_core::case::{Damage, Face};
    use crash_core::reconstruct::reconstruct;

    /// The prediction is the program's own damage branch: a symmetric
    /// full-width profile into a fixed barrier, through `reconstruct`
    /// (where γ = 1 exactly), gives the same speed.
    #[test]
    fn barrier_speed_is_the_damage_branch() {
        let t = records::nhtsa()
            .tests
            .iter()
            .find(|t| t.crush.len() == 2 && (t.crush[0] - t.crush[1]).abs() < 1e-12)
            .expect("a uniform 2-point test")
            .clone();
        let s = class_stiffness(3, ClassFace::Front, t.mass, t.width).unwrap();
        for reading in [ReboundFactor::Barrier, ReboundFactor::Full] {
            let mut case = crate::row::blank_case(crash_core::units::UnitSystem::Metric);
            case.options.rebound_factor = reading;
            let v = &mut case.vehicles[0];
            v.body.mass = t.mass;
            v.body.front_axle = 1.0;
            v.body.rear_axle = 1.6;
            v.body.yaw_radius = 1.2;
            v.body.length = 4.6;
            v.body.width = t.width;
            v.body.front_overhang = 0.9;
            v.damage = Some(Damage {
                face: Face::Front,
                profile: CrushProfile::new(t.segment_widths.clone(), t.crush.clone()).unwrap(),
                offset: 0.0,
                pdof: Some(0.0),
                stiffness: s,
                scrape: 0.0,
                corner: None,
                stiffness_source: crash_core::case::StiffnessSource::VehicleTests,
            });
            case.vehicles[1].fixed = true;
            let rec = reconstruct(&case);
            let via = rec.damage.closing_speed_at_centroid.unwrap();
            let direct = barrier_speed(&t, s, reading);
            assert!((via - direct).abs() < 1e-9 * direct, "{via} vs {direct}");
        }
        // With the barrier reading ε cancels: √(2E/M).
        let e = crush_energy(
            s,
            &CrushProfile::new(t.segment_widths.clone(), t.crush.clone()).unwrap(),
        );
        let direct = barrier_speed(&t, s, ReboundFactor::Barrier);
        assert!(((2.0 * e / t.mass).sqrt() - direct).abs() < 1e-9 * direct);
    }

    #[test]
    fn percentiles_by_nearest_rank() {
        let e: Vec<f64> = (1..=10).map(f64::from).collect();
        let s = stats(&e, &e);
        assert!((s.p90_abs - 9.0).abs() < 1e-12);
        assert!((s.median_abs - 5.5).abs() < 1e-12);
        assert!((s.max_abs - 10.0).abs() < 1e-12);
        let s = stats(&[-2.0, 1.0, 3.0], &[0.0; 3]);
        assert!((s.mean - 2.0 / 3.0).abs() < 1e-12);
        assert!((s.median_abs - 2.0).abs() < 1e-12);
        assert!((s.p90_abs - 3.0).abs() < 1e-12);
    }
}
