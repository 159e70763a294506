//! Refinement recovers a planted error; the refined case file runs as it
//! is and gives the refined results.

mod common;

use crash_core::case::Case;
use crash_core::reconstruct::reconstruct;
use crash_core::uncertain::{Distribution, Target};
use crash_core::units::{DEGREE, FOOT, POUND_MASS};
use crash_mc::refine;

/// examples/intersection.toml with eight uncertain inputs: both frictions
/// (sd 0.05), both spin distances (sd 1 ft), both PDOFs (sd 5°), both
/// weights (± 100 lb, uniform).
fn eight_inputs(mut c: Case) -> Case {
    let inf = f64::INFINITY;
    for i in 0..2 {
        let t = Target::Friction(i);
        let d = common::normal(&c, t, 0.05, 0.1, 1.5);
        common::give(&mut c, t, d);
        let t = Target::SpinDistance(i);
        let d = common::normal(&c, t, 1.0 * FOOT, 0.0, inf);
        common::give(&mut c, t, d);
        let t = Target::Pdof(i);
        let d = common::normal(&c, t, 5.0 * DEGREE, -inf, inf);
        common::give(&mut c, t, d);
        let t = Target::Mass(i);
        let m = t.get(&c).unwrap();
        let d = Distribution::Uniform {
            min: m - 100.0 * POUND_MASS,
            max: m + 100.0 * POUND_MASS,
        };
        common::give(&mut c, t, d);
    }
    c
}

/// Move input `i`'s nominal (the case's value, the normal's mean) to `x`.
fn set_nominal(case: &mut Case, i: usize, x: f64) {
    let u = &mut case.uncertain[i];
    u.nominal = x;
    if let Distribution::Normal { ref mut mean, .. } = u.distribution {
        *mean = x;
    }
    let t = u.target;
    assert!(t.set(case, x));
}

#[test]
fn refinement_recovers_a_planted_friction_error() {
    // examples/intersection.toml was built from a forward impulse exchange:
    // its two branches agree to 1–3 mph. Planting an error that lowers μ1 by
    // 4 sd makes the disagreement larger; the refinement must move μ1 back
    // toward its true value 0.75 and report it as the input that moved most.
    // With the branches' model-error priors in each pair's σ (issue 15) the
    // damage evidence is looser than the stated friction, so it moves it by
    // about 1 sd, not all the way: the pairs cannot say more. (Before the
    // priors, a 2 sd error was taken more than half the way back, pulling
    // the good site evidence toward the damage branch's.)
    let truth = common::intersection_ten_inputs();
    let k = truth
        .uncertain
        .iter()
        .position(|u| u.path == "vehicle[1].trajectory.friction")
        .unwrap();
    let true_value = truth.uncertain[k].nominal;
    approx::assert_relative_eq!(true_value, 0.75);
    let sd = 0.05;
    let mut planted = truth.clone();
    set_nominal(&mut planted, k, true_value - 4.0 * sd);
    let r = refine(&planted).unwrap();
    let m = &r.inputs[k];
    assert!(
        m.refined > true_value - 4.0 * sd && m.refined < true_value,
        "refined {}",
        m.refined
    );
    assert!(m.moved_sd > 0.7, "moved {} sd", m.moved_sd);
    assert_eq!(r.most_moved, Some(k), "{r:#?}");
    assert!(r.objective_after < r.objective_before);
    assert!(r.converged);
    assert!(r.reconciled);
    // The combined estimates lead: the site branch weighs most in each speed.
    let dv = r
        .combined
        .get(crash_core::agreement::PairKind::DeltaV, Some(0))
        .unwrap();
    assert!(dv.site_weight > 0.5 && dv.sd < dv.site_sd.min(dv.damage_sd));
}

#[test]
fn an_input_that_cannot_explain_the_pairs_is_reported() {
    // Vehicle 1's friction 10 sd low with only frictions and spin distances
    // free, each tightly bounded: the pairs cannot be reconciled.
    let mut case = common::intersection();
    let inf = f64::INFINITY;
    for i in 0..2 {
        let t = Target::Friction(i);
        let lo = if i == 0 { 0.40 } else { 0.70 };
        let d = Distribution::Normal {
            mean: t.get(&case).unwrap(),
            sd: 0.02,
            min: lo,
            max: 0.80,
        };
        common::give(&mut case, t, d);
        let t = Target::SpinDistance(i);
        let d = common::normal(&case, t, 0.3 * FOOT, 0.0, inf);
        common::give(&mut case, t, d);
    }
    set_nominal(&mut case, 0, 0.45);
    // With the default model-error priors the damage evidence is too loose
    // to tell this error from the branches' own (see docs/validation.md for
    // how often refine flags planted errors). A user
    // who trusts both branches to a fifth of the default priors gets the
    // verdict.
    for t in case.options.agreement.tolerances.iter_mut() {
        for b in [&mut t.site, &mut t.damage] {
            b.relative *= 0.2;
            b.absolute *= 0.2;
        }
    }
    let r = refine(&case).unwrap();
    assert!(!r.reconciled, "{r:#?}");
    // The verdict's rule: T² above its limit, or one input's |w| above
    // Baarda's 3.29, or an input pinned at its bound.
    let t = r.test.as_ref().expect("the verdict's test");
    let single = t
        .suspects
        .first()
        .is_some_and(|s| s.w.abs() > crash_mc::refine::W_LIMIT);
    assert!(
        t.global_fails() || single || r.inputs.iter().any(|m| m.pinned),
        "{t:#?}"
    );
    assert!(r.findings[0].contains("cannot be reconciled"), "{:?}", r.findings);
}

#[test]
fn the_refined_case_file_runs_and_gives_the_refined_results() {
    // The uncertainties are given in code here, so the case text has plain
    // numbers at those paths: the rewrite replaces them.
    let mut case = eight_inputs(common::intersection());
    set_nominal(&mut case, 0, 0.68);
    let r = refine(&case).unwrap();
    let out = crash_mc::rewrite::refined_text(common::INTERSECTION, crash_case::Format::Toml, &case, &r).unwrap();
    // Comments and layout kept.
    assert!(out.text.contains("# Intersection (angular) impact"));
    assert!(out.text.contains("stiffness = { A = 143, B = 50, G = 203 }"));
    let parsed = crash_case::parse_case(&out.text, crash_case::Format::Toml).unwrap();
    let expected = r.refined_case(&case).unwrap();
    for u in &case.uncertain {
        let (a, b) = (u.target.get(&parsed).unwrap(), u.target.get(&expected).unwrap());
        approx::assert_relative_eq!(a, b, max_relative = 1e-5);
    }
    // The refined reconstruction, to the 6 digits the file holds.
    let (got, want) = (reconstruct(&parsed), reconstruct(&expected));
    for i in 0..2 {
        approx::assert_relative_eq!(
            got.site.vehicles[i].impact_speed.unwrap(),
            want.site.vehicles[i].impact_speed.unwrap(),
            max_relative = 1e-4
        );
        approx::assert_relative_eq!(
            got.damage.vehicles[i].delta_v.unwrap(),
            want.damage.vehicles[i].delta_v.unwrap(),
            max_relative = 1e-4
        );
    }
    // The paired differences after refinement are the file's.
    for (p, q) in got.pairs().iter().zip(want.pairs()) {
        if let (Some(a), Some(b)) = (p.difference(), q.difference()) {
            approx::assert_relative_eq!(a, b, epsilon = 1e-3 * (1.0 + b.abs()));
        }
    }
}

#[test]
fn json_case_files_are_rewritten_too() {
    let mut case = eight_inputs(common::intersection());
    set_nominal(&mut case, 0, 0.68);
    let r = refine(&case).unwrap();
    // The same case as JSON (built from the TOML text).
    let value: toml_edit::DocumentMut = common::INTERSECTION.parse().unwrap();
    let json = serde_json::to_string(&toml_to_json(value.as_item())).unwrap();
    let case_json = crash_case::parse_case(&json, crash_case::Format::Json).unwrap();
    assert_eq!(reconstruct(&case_json), reconstruct(&common::intersection()));
    let out = crash_mc::rewrite::refined_text(&json, crash_case::Format::Json, &case, &r).unwrap();
    let parsed = crash_case::parse_case(&out.text, crash_case::Format::Json).unwrap();
    let expected = r.refined_case(&case).unwrap();
    for u in &case.uncertain {
        approx::assert_relative_eq!(
            u.target.get(&parsed).unwrap(),
            u.target.get(&expected).unwrap(),
            max_relative = 1e-5
        );
    }
}

fn toml_to_json(item: &toml_edit::Item) -> serde_json::Value {
    use serde_json::Value as J;
    fn value(v: &toml_edit::Value) -> J {
        match v {
            toml_edit::Value::String(s) => J::from(s.value().as_str()),
            toml_edit::Value::Integer(i) => J::from(*i.value()),
            toml_edit::Value::Float(f) => J::from(*f.value()),
            toml_edit::Value::Boolean(b) => J::from(*b.value()),
            toml_edit::Value::Array(a) => J::Array(a.iter().map(value).collect()),
            toml_edit::Value::InlineTable(t) => J::Object(t.iter().map(|(k, v)| (k.to_string(), value(v))).collect()),
            toml_edit::Value::Datetime(d) => J::from(d.to_string()),
        }
    }
    match item {
        toml_edit::Item::Value(v) => value(v),
        toml_edit::Item::Table(t) => J::Object(t.iter().map(|(k, v)| (k.to_string(), toml_to_json(v))).collect()),
        toml_edit::Item::ArrayOfTables(a) => J::Array(
            a.iter()
                .map(|t| toml_to_json(&toml_edit::Item::Table(t.clone())))
                .collect(),
        ),
        toml_edit::Item::None => J::Null,
    }
}

#[test]
fn a_refined_file_with_g_implicit_reproduces_refines_results() {
    // Issue 15, defect 1: with G left implicit, refine held G at A0²/(2B0)
    // while `crash run` of the written file took A²/(2B) of the refined A
    // and B (up to 2.5 % in delta-V). The file now states the G refine held.
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/uncertain-intersection.toml"
    ))
    .unwrap()
    .replace("B = { value = 34, sd = 4 }, G = 1874 }", "B = { value = 27, sd = 4 } }");
    assert!(text.contains("B = { value = 27, sd = 4 } }"));
    let case = crash_case::parse_case(&text, crash_case::Format::Toml).unwrap();
    let r = refine(&case).unwrap();
    let moved = |p: &str| r.inputs.iter().find(|m| m.path == p).unwrap().moved_sd.abs();
    assert!(moved("vehicle[2].damage.stiffness.B") > 0.01, "{r:#?}");
    let out = crash_mc::rewrite::refined_text(&text, crash_case::Format::Toml, &case, &r).unwrap();
    assert!(out.text.contains(", G = "), "{}", out.text);
    let parsed = crash_case::parse_case(&out.text, crash_case::Format::Toml).unwrap();
    let (got, want) = (reconstruct(&parsed), reconstruct(&r.refined_case(&case).unwrap()));
    for i in 0..2 {
        approx::assert_relative_eq!(
            got.damage.vehicles[i].delta_v.unwrap(),
            want.damage.vehicles[i].delta_v.unwrap(),
            max_relative = 1e-5
        );
    }
}
