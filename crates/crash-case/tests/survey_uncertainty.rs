//! `[vehicle.scene] survey_uncertainty` (issue 18): the survey's stated
//! uncertainty, read in the case's units, defaulting to the typical 0.15 m
//! and 2°, and every broken rule named by its path, value and rule.

mod common;

use approx::assert_relative_eq;
use common::{error_at, field_errors};
use crash_case::{parse_case_with_scenes, Format};
use crash_core::scene::Survey;
use crash_core::units::{DEGREE, FOOT};

/// examples/scene-intersection.toml with `extra` added to vehicle 1's scene.
fn case(extra: &str) -> String {
    include_str!("../../../examples/scene-intersection.toml").replacen(
        "rest = { x = 24.0, y = -28.1, heading = 61 }",
        &format!("rest = {{ x = 24.0, y = -28.1, heading = 61 }}\n{extra}"),
        1,
    )
}

fn survey(text: &str) -> [Survey; 2] {
    let (_, scenes) = parse_case_with_scenes(text, Format::Toml).unwrap_or_else(|e| panic!("{e}"));
    [0, 1].map(|i| scenes[i].as_ref().expect("a scene").survey)
}

#[test]
fn without_the_key_the_survey_is_the_typical_one() {
    let [s1, s2] = survey(&case(""));
    assert_eq!(s1, Survey::TYPICAL);
    assert_eq!(s2, Survey::TYPICAL);
    // The typical figures of docs/simulation.md: 0.15 m, 2°.
    assert_relative_eq!(Survey::TYPICAL.position, 0.15);
    assert_relative_eq!(Survey::TYPICAL.heading, 2.0 * DEGREE);
}

#[test]
fn stated_in_the_case_units_or_with_a_unit() {
    // US case: a bare number is ft (ground distance), degrees for the heading.
    let [s1, s2] = survey(&case("survey_uncertainty = { position = 0.25, heading = 1 }"));
    assert_relative_eq!(s1.position, 0.25 * FOOT, max_relative = 1e-15);
    assert_relative_eq!(s1.heading, DEGREE, max_relative = 1e-15);
    assert_eq!(s2, Survey::TYPICAL, "vehicle 2's scene states none");
    let [s1, _] = survey(&case(r#"survey_uncertainty = { position = "5 cm" }"#));
    assert_relative_eq!(s1.position, 0.05, max_relative = 1e-15);
    assert_relative_eq!(s1.heading, Survey::TYPICAL.heading); // not stated: typical
                                                              // 0 is allowed: the survey taken as exact (only the models' priors remain).
    let [s1, _] = survey(&case("survey_uncertainty = { position = 0, heading = 0 }"));
    assert_relative_eq!(s1.position, 0.0);
    assert_relative_eq!(s1.heading, 0.0);
}

#[test]
fn broken_rules_are_named() {
    let e = error_at(
        &case("survey_uncertainty = { position = -0.1 }"),
        "vehicle[1].scene.survey_uncertainty.position",
    );
    assert_eq!(e.value, "-0.1");
    assert!(e.rule.contains("≥ 0"), "{e}");
    let e = error_at(
        &case(r#"survey_uncertainty = { position = "12 m" }"#),
        "vehicle[1].scene.survey_uncertainty.position",
    );
    assert_eq!(e.value, "\"12 m\"");
    assert!(e.rule.contains("at most 32.8084 ft"), "{e}");
    let e = error_at(
        &case("survey_uncertainty = { heading = 50 }"),
        "vehicle[1].scene.survey_uncertainty.heading",
    );
    assert!(e.rule.contains("at most 45 deg"), "{e}");
    let e = error_at(
        &case("survey_uncertainty = { postion = 0.1 }"),
        "vehicle[1].scene.survey_uncertainty.postion",
    );
    assert!(e.rule.contains("position"), "the nearest key suggested: {e}");
    let e = error_at(&case("survey_uncertainty = 0.1"), "vehicle[1].scene.survey_uncertainty");
    assert!(e.rule.contains("expected a table"), "{e}");
    let errors = field_errors(&case(r#"survey_uncertainty = { position = "nan ft" }"#));
    assert!(
        errors
            .iter()
            .any(|e| e.path == "vehicle[1].scene.survey_uncertainty.position"),
        "{errors:?}"
    );
}

#[test]
fn the_pair_carries_the_stated_survey_spread() {
    // The survey's part of σ is linear in the survey's σ (first-order
    // propagation through the inverse's Jacobian): halving both the
    // position's and the heading's halves it; 0 leaves the models' priors.
    let pairs = |extra: &str| {
        let (case, scenes) = parse_case_with_scenes(&case(extra), Format::Toml).unwrap();
        let rec = crash_core::reconstruct::reconstruct(&case);
        let check = crash_core::simulate::case::simulation_pairs(&case, &rec, &scenes);
        check.pairs.into_iter().filter(|p| p.vehicle == 0).collect::<Vec<_>>()
    };
    let typical = pairs("");
    let half = pairs(r#"survey_uncertainty = { position = "0.075 m", heading = "1 deg" }"#);
    let exact = pairs("survey_uncertainty = { position = 0, heading = 0 }");
    assert_eq!(typical.len(), 2, "U_s and ψ̇_s of vehicle 1");
    for ((t, h), e) in typical.iter().zip(&half).zip(&exact) {
        let (t_s, h_s) = (t.survey_sigma.unwrap(), h.survey_sigma.unwrap());
        assert!(t_s > 0.0);
        assert_relative_eq!(h_s, 0.5 * t_s, max_relative = 1e-12);
        assert_relative_eq!(e.survey_sigma.unwrap(), 0.0);
        assert_relative_eq!(e.sigma, e.model_sigma, max_relative = 1e-15);
        assert_relative_eq!(t.sigma, t.model_sigma.hypot(t_s), max_relative = 1e-12);
        // The same fit: only the spread moves.
        assert_relative_eq!(t.simulation, h.simulation, max_relative = 1e-15);
    }
}
