//! The pair-agreement check with the inputs' spread, and the drivers
//! (issue 9, finding 3.9).

mod common;

use approx::assert_relative_eq;
use crash_core::agreement::CODE;
use crash_core::reconstruct::reconstruct;
use crash_mc::agreement::{assess, typical_uncertainties};
use crash_outputs::agreement::Basis;

const UNCERTAIN: &str = include_str!("../../../examples/uncertain-intersection.toml");

fn parse(text: &str) -> crash_core::case::Case {
    crash_case::parse_case(text, crash_case::Format::Toml).expect("the case parses")
}

#[test]
fn the_stated_spread_is_the_one_refine_propagates() {
    // examples/uncertain-intersection.toml: refine's σ_inputs of a pair is
    // the same first-order spread of damage − site (central differences of
    // 0.01 sd) as the check's σ_inputs, and its σ_model the same prior.
    let case = parse(UNCERTAIN);
    let rec = reconstruct(&case);
    let a = assess(&case, &rec, true);
    assert_eq!(a.notes.basis, Basis::Stated);
    let refined = crash_mc::refine(&case).unwrap();
    let mut compared = 0;
    for change in refined.pairs.iter() {
        let note = a.notes.pairs.iter().find(|p| p.quantity == change.quantity).unwrap();
        assert_relative_eq!(
            note.verdict.input_sigma.unwrap(),
            change.input_spread,
            max_relative = 1e-6
        );
        compared += 1;
    }
    assert!(compared >= 3, "{compared} pairs compared");
    for p in &a.notes.pairs {
        // σ = √(σ_model² + σ_inputs²), the tolerance k σ.
        let inputs = p
            .verdict
            .input_sigma
            .expect("every pair has a spread from the stated inputs");
        assert_relative_eq!(
            p.verdict.sigma,
            p.verdict.model_sigma.hypot(inputs),
            max_relative = 1e-12
        );
        assert_relative_eq!(p.verdict.limit, 2.0 * p.verdict.sigma, max_relative = 1e-12);
        assert!(p.drivers.len() <= 3);
        assert!(p.drivers.windows(2).all(|w| w[0].effect.abs() >= w[1].effect.abs()));
        for d in &p.drivers {
            assert!(
                case.uncertain.iter().any(|u| u.path == d.input),
                "{} is stated",
                d.input
            );
        }
    }
    // The core's verdict (model errors alone) warns on the separation speed
    // at the centroids; with the stated spread it agrees.
    assert!(rec.warnings.iter().any(|w| w.code == CODE));
    assert!(a.warning.is_none() && !a.any_disagree());
    let mut applied = rec.clone();
    a.apply(&mut applied);
    assert!(applied.warnings.iter().all(|w| w.code != CODE));
    assert_eq!(applied.warnings.len(), rec.warnings.len() - 1);
}

#[test]
fn a_case_without_uncertainty_gets_typical_drivers() {
    // The template of `crash example`: vehicle 1's impact force disagrees.
    let case = parse(crash_case::TEMPLATE);
    let rec = reconstruct(&case);
    let a = assess(&case, &rec, true);
    assert_eq!(a.notes.basis, Basis::Typical);
    assert_eq!(a.warning.as_ref(), rec.warnings.iter().find(|w| w.code == CODE));
    let bad: Vec<_> = a.notes.disagreeing().collect();
    assert_eq!(bad.len(), 1);
    assert_eq!(bad[0].quantity, "impact force, vehicle 1");
    assert_eq!(bad[0].drivers.len(), 3);
    assert!(bad[0].verdict.input_sigma.is_none(), "typical spreads do not widen σ");
    // Without drivers asked for, nothing is differentiated.
    let quick = assess(&case, &rec, false);
    assert!(quick.notes.pairs.iter().all(|p| p.drivers.is_empty()));
    assert_eq!(quick.verdicts, a.verdicts);
}

#[test]
fn the_typical_catalogue_names_fields_of_the_case() {
    let case = parse(crash_case::TEMPLATE);
    let list = typical_uncertainties(&case);
    // Per vehicle: weight, a, b, k, approach course and sideslip, separation
    // course, spin angle and distance, final distance, friction, braking,
    // damage width (13; no separation speed or yaw rate given), 6 crush
    // depths, offset, PDOF, A, B (no G, no zero scrape, no approach yaw
    // rate): 23; and μ_v (no restitution given): 47.
    assert_eq!(list.len(), 47, "{:?}", list.iter().map(|u| &u.path).collect::<Vec<_>>());
    for u in &list {
        assert_eq!(
            crash_case::uncertainty::target_of(&u.path),
            Some(u.target),
            "{}",
            u.path
        );
        assert_relative_eq!(u.nominal, u.target.get(&case).unwrap());
        assert!(u.distribution.sd() > 0.0);
    }
    assert!(list.iter().any(|u| u.path == "vehicle[2].damage.crush[6]"));
    assert!(!list
        .iter()
        .any(|u| u.path.ends_with("stiffness.G") || u.path.ends_with("scrape")));
    // A fixed object has none.
    let barrier = parse(include_str!("../../../examples/barrier.toml"));
    let fixed = barrier.vehicles.iter().position(|v| v.fixed).unwrap();
    let prefix = format!("vehicle[{}].", fixed + 1);
    assert!(!typical_uncertainties(&barrier)
        .iter()
        .any(|u| u.path.starts_with(&prefix)));
}
