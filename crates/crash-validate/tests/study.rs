//! The study's machinery: determinism, the measured case, planted errors,
//! the outputs.

use crash_core::case::Case;
use crash_core::reconstruct::reconstruct;
use crash_core::uncertain::Target;
use crash_validate::generate::{generate, GenOptions, Truth};
use crash_validate::measure::{measure, measured_case, planted, Errors, Plant};
use crash_validate::study::{case_rng, run, StudyOptions};

fn small(threads: usize) -> StudyOptions {
    StudyOptions {
        cases: 6,
        seed: 11,
        mc_samples: 0,
        threads: Some(threads),
        ..Default::default()
    }
}

/// Case `index` of seed 3, generated and measured with the default errors:
/// the truth, the errors and the measured case.
fn measured_default(index: usize) -> (Truth, Errors, Case) {
    let mut rng = case_rng(3, index);
    let truth = generate(&mut rng, &GenOptions::default());
    let e = Errors::default();
    let m = measure(&truth, &e, &mut rng);
    let case = measured_case(&truth, &m, &e, "t".into());
    (truth, e, case)
}

#[test]
fn the_study_does_not_depend_on_the_number_of_threads() {
    let (a, b) = (run(&small(1)), run(&small(2)));
    assert_eq!(a.cases.len(), 6);
    for (x, y) in a.cases.iter().zip(&b.cases) {
        assert_eq!(x.index, y.index);
        assert_eq!(x.truth, y.truth);
        assert_eq!(x.rows, y.rows);
        assert_eq!(x.clean, y.clean);
        assert_eq!(x.planted, y.planted);
    }
}

#[test]
fn the_measured_case_states_every_uncertainty_and_samples() {
    let (truth, _, case) = measured_default(0);
    // 2 × (mass, U_s, ν_s, ψ̇_s, 6 crush depths, PDOF, A, B) = 26.
    assert_eq!(case.uncertain.len(), 26);
    let inputs = crash_mc::inputs::Inputs::new(&case).expect("every stated input samples");
    assert_eq!(inputs.len(), 26);
    for u in &case.uncertain {
        assert_eq!(u.target.get(&case), Some(u.nominal), "{}", u.path);
    }
    // The class stiffness, not the true one.
    let d = case.vehicles[0].damage.as_ref().unwrap();
    assert!((d.stiffness.A - truth.vehicles[0].class_stiffness.A).abs() <= 0.05 * d.stiffness.A);
    let rec = reconstruct(&case);
    assert!((0..2).all(|i| rec.site.vehicles[i].delta_v.is_some() && rec.damage.vehicles[i].delta_v.is_some()));
}

#[test]
fn planted_errors_move_the_value_and_keep_the_spread() {
    let (_, e, case) = measured_default(1);
    let p = planted(
        &case,
        Plant::Crush {
            vehicle: 1,
            factor: 2.0,
        },
    );
    for k in 0..6 {
        let t = Target::Crush(1, k);
        assert!((t.get(&p).unwrap() - 2.0 * t.get(&case).unwrap()).abs() < 1e-12);
        let u = p.uncertain.iter().find(|u| u.target == t).unwrap();
        assert!((u.nominal - t.get(&p).unwrap()).abs() < 1e-12);
        assert!((u.distribution.sd() - e.crush).abs() < 1e-12);
    }
    let before = reconstruct(&case).damage.vehicles[1].crush_energy.unwrap();
    let after = reconstruct(&p).damage.vehicles[1].crush_energy.unwrap();
    assert!(after > 2.0 * before, "{before} → {after}");
    let p = planted(
        &case,
        Plant::SeparationCourse {
            vehicle: 0,
            offset: 30f64.to_radians(),
        },
    );
    let t = Target::SeparationCourse(0);
    let moved = crash_core::angle::wrap(t.get(&p).unwrap() - t.get(&case).unwrap());
    assert!((moved - 30f64.to_radians()).abs() < 1e-12);
}

#[test]
fn near_axial_cases_are_drawn_within_6_to_20_degrees() {
    let options = GenOptions {
        near_axial_share: 1.0,
        ..Default::default()
    };
    for index in 0..40 {
        let t = generate(&mut case_rng(5, index), &options);
        assert!(t.near_axial);
        let a = t.course_line_angle.to_degrees();
        assert!((6.0..=20.0).contains(&a), "{a}");
    }
}

#[test]
fn the_summary_writes_its_tables_and_figures() {
    let s = crash_validate::validate(&small(2));
    let md = s.to_markdown();
    for heading in ["### Errors against the truth", "### Coverage", "### Refine's verdict"] {
        assert!(md.contains(heading), "{heading}");
    }
    let json = s.to_json();
    assert_eq!(json["cases"], 6);
    let dir = std::env::temp_dir().join(format!("crash-validate-test-{}", std::process::id()));
    let written = crash_validate::figures::write_all(&s, &dir).unwrap();
    assert_eq!(written.len(), 8);
    for p in &written {
        let text = std::fs::read_to_string(p).unwrap();
        if p.extension().is_some_and(|e| e == "svg") {
            assert!(text.starts_with("<svg") && text.trim_end().ends_with("</svg>"), "{p:?}");
            assert!(text.len() < 60_000, "{p:?}: {} bytes", text.len());
        }
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn the_population_spread_is_the_nhtsa_evidence() {
    // The default σ of the true lines is the one the NHTSA tests give (to 0.01).
    let e = crash_validate::population::Evidence::compute();
    let d = crash_validate::population::StiffnessPopulation::DEFAULT_SIGMA;
    assert!(
        (e.line_sigma - d).abs() < 0.01,
        "evidence {:.4}, default {d}",
        e.line_sigma
    );
    assert!(e.tests > 700);
}
