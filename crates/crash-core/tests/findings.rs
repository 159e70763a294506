//! The review's findings (issue 9 §3, issue 15's defects): each test failed
//! before its fix.

mod common;

use approx::assert_relative_eq;
use common::{case, into_stopped_car, steel, vehicle};
use crash_core::case::*;
use crash_core::reconstruct::{reconstruct, Reconstruction};

use crash_core::units::{DEGREE, FOOT, INCH, MPH};

fn damage(face: Face, crush_in: &[f64], stiffness: Stiffness) -> Damage {
    let crush = crush_in.iter().map(|c| c * INCH).collect();
    Damage::even(face, 60.0 * INCH, crush, stiffness).expect("a valid profile")
}

fn codes(r: &Reconstruction) -> Vec<&'static str> {
    r.warnings.iter().map(|w| w.code.as_str()).collect()
}

/// A right-angle impact: vehicle 1's front into vehicle 2's left side.
fn t_bone() -> Case {
    let mut v1 = vehicle(3000.0, 0.0);
    let mut v2 = vehicle(3500.0, 90.0);
    v1.damage = Some(damage(Face::Front, &[10.0, 12.0, 12.0, 10.0], steel()));
    v2.damage = Some(damage(Face::Left, &[9.0, 13.0, 13.0, 9.0], steel()));
    case(v1, v2)
}

#[test]
fn stopped_vehicle_checks_its_residual_once() {
    // Issue 9 §3.5 / issue 15 defect 4: with the stopped solution the
    // crosswise momentum is dropped, and the 2.3 check then warned
    // `momentum_inconsistent … from opposed` against the program itself.
    let (v1, mut v2) = into_stopped_car(5.0, 5.0);
    let r = reconstruct(&case(v1.clone(), v2.clone()));
    assert!(!codes(&r).contains(&"momentum_inconsistent"), "{:?}", r.warnings);
    // Thrown well off the line: the residual check, in its own words, alone.
    v2.separation_course = Some(40.0 * DEGREE);
    let r = reconstruct(&case(v1, v2));
    let c = codes(&r);
    assert!(
        c.contains(&"stopped_residual") && !c.contains(&"momentum_inconsistent"),
        "{c:?}"
    );
}

#[test]
fn oblique_factor_in_revised_mode_reports_the_angle() {
    // Issue 9 §3.6: with oblique = "factor" in revised mode ξ_c was
    // reported as 0 and the scrape warning fired whatever the angle.
    let mut c = t_bone();
    c.options.oblique = Oblique::Factor;
    for (i, p) in [(0, 30.0), (1, -120.0)] {
        let d = c.vehicles[i].damage.as_mut().unwrap();
        d.pdof = Some(p * DEGREE);
        d.scrape = 10.0 * INCH;
    }
    let r = reconstruct(&c);
    let xi = r.damage.vehicles[0].crush_angle.unwrap();
    assert!(xi.abs() > 25.0 * DEGREE, "ξ_c = {}°", xi.to_degrees());
    // arctan 0.55 = 28.8°: at 30° from the normal scraping is credible.
    assert!(
        !r.warnings
            .iter()
            .any(|w| w.code == "scrape_below_friction_limit" && w.message.starts_with("vehicle 1")),
        "{:?}",
        r.warnings
    );
}

#[test]
fn crash3_takes_g_from_a_and_b() {
    // Issue 9 §3.3: CRASH3 always took G = A²/(2B). With G given at twice
    // that, crash3 mode must give the same energy as with G = A²/2B, and say so.
    let mut c = t_bone();
    c.mode = Mode::Crash3;
    let square = |k: Stiffness| Stiffness {
        G: k.A * k.A / (2.0 * k.B),
        ..k
    };
    let mut reference = c.clone();
    for v in reference.vehicles.iter_mut() {
        let d = v.damage.as_mut().unwrap();
        d.stiffness = square(d.stiffness);
    }
    for v in c.vehicles.iter_mut() {
        let d = v.damage.as_mut().unwrap();
        d.stiffness.G = 2.0 * square(d.stiffness).G;
    }
    let (r, r0) = (reconstruct(&c), reconstruct(&reference));
    assert_relative_eq!(
        r.damage.vehicles[0].crush_energy.unwrap(),
        r0.damage.vehicles[0].crush_energy.unwrap(),
        max_relative = 1e-12
    );
    assert!(codes(&r).contains(&"crash3_g_replaced"));
    assert!(!codes(&r0).contains(&"crash3_g_replaced"));
    // Revised mode keeps the given G.
    c.mode = Mode::Revised;
    let rv = reconstruct(&c);
    assert!(rv.damage.vehicles[0].crush_energy.unwrap() > r0.damage.vehicles[0].crush_energy.unwrap() * 1.01);
}

#[test]
fn scraping_that_dominates_the_energy_is_reported() {
    // Issue 9 §3.4: a sideswipe with C* ≈ 1.3 in and s_v = 10 in on each:
    // z_s = 20 × 0.55/√1.3025 = 9.64 in, z_c ≈ 2.6 in, R_s ≈ 4.7 ≫ 2.
    let mut v1 = vehicle(3000.0, 0.0);
    let mut v2 = vehicle(3500.0, 170.0);
    let mut d1 = damage(Face::Left, &[1.2, 1.45, 1.2], steel());
    let mut d2 = damage(Face::Left, &[1.2, 1.45, 1.2], steel());
    d1.pdof = Some(-60.0 * DEGREE);
    d2.pdof = Some(-60.0 * DEGREE);
    d1.scrape = 10.0 * INCH;
    d2.scrape = 10.0 * INCH;
    v1.damage = Some(d1);
    v2.damage = Some(d2);
    let r = reconstruct(&case(v1.clone(), v2.clone()));
    assert!(
        r.damage.scraping_factor.unwrap() > 2.0,
        "R_s {:?}",
        r.damage.scraping_factor
    );
    assert!(codes(&r).contains(&"scrape_dominates"), "{:?}", r.warnings);
    // Deep crush with the same scrape: R_s < 2, no warning.
    for v in [&mut v1, &mut v2] {
        let d = v.damage.as_mut().unwrap();
        for (k, c) in [12.0, 14.0, 12.0].into_iter().enumerate() {
            d.profile.set_depth(k, c * INCH).unwrap();
        }
    }
    let r = reconstruct(&case(v1, v2));
    assert!(r.damage.scraping_factor.unwrap() < 2.0);
    assert!(!codes(&r).contains(&"scrape_dominates"));
}

#[test]
fn a_pdof_from_the_undamaged_side_is_reported_in_both_modes() {
    // Issue 9 §3.7: crash3 mode accepted a PDOF 120° from the damaged face's
    // normal (the force from inside the car) without a word.
    for mode in [Mode::Crash3, Mode::Revised] {
        let mut c = t_bone();
        c.mode = mode;
        c.vehicles[0].damage.as_mut().unwrap().pdof = Some(120.0 * DEGREE);
        let r = reconstruct(&c);
        assert!(
            codes(&r).contains(&"pdof_from_undamaged_side"),
            "{mode:?}: {:?}",
            r.warnings
        );
        c.vehicles[0].damage.as_mut().unwrap().pdof = Some(20.0 * DEGREE);
        assert!(!codes(&reconstruct(&c)).contains(&"pdof_from_undamaged_side"));
    }
}

#[test]
fn a_fixed_object_is_not_checked_as_a_vehicle() {
    // Issue 9 §3.8: the pier of examples/barrier.toml got "a mass of 0 kg"
    // and "the yaw radius 0.0 in is NaN × √(ab)".
    let mut v1 = vehicle(3150.0, 0.0);
    v1.damage = Some(damage(Face::Front, &[14.0, 22.0, 14.0], steel()));
    v1.separation_speed = Some(4.0 * MPH);
    v1.separation_course = Some(180.0 * DEGREE);
    let mut pier = vehicle(0.0, 0.0);
    pier.fixed = true;
    pier.body.front_axle = 0.0;
    pier.body.rear_axle = 0.0;
    pier.body.yaw_radius = 0.0;
    let r = reconstruct(&case(v1, pier));
    assert_eq!(codes(&r), vec!["fixed_object"], "{:?}", r.warnings);
}

#[test]
fn a_small_spin_at_partial_braking_is_reported() {
    // Issue 9 §3.2: between ψ_s = 0° and 0.5° at θ = 0.3 the speed jumped
    // × 1.8 with no warning: the polynomials ignore θ below the fit's range.
    let mut c = t_bone();
    let run = |psi: f64| Trajectory {
        spin_angle: psi * DEGREE,
        spin_distance: 60.0 * FOOT,
        final_distance: 0.0,
        friction: 0.7,
        braking: 0.3,
        final_drag: None,
    };
    c.vehicles[0].trajectory = Some(run(0.5));
    let r = reconstruct(&c);
    assert!(codes(&r).contains(&"spin_below_fit"), "{:?}", r.warnings);
    let spin = r.separation[0].speed.unwrap();
    c.vehicles[0].trajectory = Some(run(0.0));
    let r = reconstruct(&c);
    assert!(!codes(&r).contains(&"spin_below_fit"));
    let slide = r.separation[0].speed.unwrap();
    assert!(spin / slide > 1.5, "{spin} vs {slide}");
    // Inside the fit's range, or at θ = 1, no warning.
    c.vehicles[0].trajectory = Some(run(45.0));
    assert!(!codes(&reconstruct(&c)).contains(&"spin_below_fit"));
    c.vehicles[0].trajectory = Some(Trajectory {
        braking: 1.0,
        ..run(5.0)
    });
    assert!(!codes(&reconstruct(&c)).contains(&"spin_below_fit"));
}

#[test]
fn a_negative_impact_speed_from_damage_is_reported() {
    // Issue 15 defect 2: a stopped vehicle got −3.75 m/s from 5.1 silently.
    // Struck car stopped; its separation speed far below its crush ΔV.
    let mut v1 = vehicle(4000.0, 0.0);
    let mut v2 = vehicle(3000.0, 0.0);
    v2.stopped = true;
    v1.damage = Some(damage(Face::Front, &[10.0, 12.0, 12.0, 10.0], steel()));
    let mut d2 = damage(Face::Rear, &[12.0, 14.0, 14.0, 12.0], steel());
    d2.pdof = Some(180.0 * DEGREE);
    v2.damage = Some(d2);
    v1.separation_speed = Some(15.0 * MPH);
    v1.separation_course = Some(0.0);
    v2.separation_speed = Some(5.0 * MPH);
    v2.separation_course = Some(0.0);
    let r = reconstruct(&case(v1, v2));
    let u = r.damage.vehicles[1].impact_speed.unwrap();
    assert!(u < 0.0, "{u}");
    assert!(
        r.warnings
            .iter()
            .any(|w| w.code == "negative_impact_speed" && w.message.contains("(5.1)")),
        "{:?}",
        r.warnings
    );
}

#[test]
fn pdofs_turned_apart_by_coulomb_limiting_say_so() {
    // Issue 15 defect 3: two estimated PDOFs exactly opposed in space, each
    // 45° from its front's normal, beyond arctan 0.55 = 28.8°: both are
    // limited, which turns them 32.4° apart, and `pdof_not_colinear` blamed
    // the estimates. Headings 0° and 90°: −45° − 90° − 45° − 180° = −360°.
    let mut v1 = vehicle(3000.0, 0.0);
    let mut v2 = vehicle(3500.0, 90.0);
    let mut d1 = damage(Face::Front, &[10.0, 12.0, 12.0, 10.0], steel());
    let mut d2 = damage(Face::Front, &[10.0, 12.0, 12.0, 10.0], steel());
    d1.pdof = Some(-45.0 * DEGREE);
    d2.pdof = Some(45.0 * DEGREE);
    v1.damage = Some(d1);
    v2.damage = Some(d2);
    let r = reconstruct(&case(v1, v2));
    let w = r
        .warnings
        .iter()
        .find(|w| w.code == "pdof_not_colinear")
        .expect("not colinear");
    assert!(
        w.message.contains("0.0° from opposed") && w.message.contains("limited to Coulomb's angle"),
        "{}",
        w.message
    );
}

#[test]
fn a_stated_uncertainty_is_not_counted_twice_in_the_priors() {
    // Issue 15 (the synthetic-truth study's finding 2): a class stiffness
    // whose A, B are stated uncertain had the class factor 1.47 on top of the
    // stated spread, and a stated PDOF a 10° force-angle prior on top of it.
    use crash_core::agreement::{priors_with_stated, AgreementOptions, PairKind, STATED_PDOF_PRIOR};
    use crash_core::uncertain::{Distribution, Target, Uncertain};
    let mut c = t_bone();
    for v in c.vehicles.iter_mut() {
        v.damage.as_mut().unwrap().stiffness_source = StiffnessSource::Class;
    }
    c.options.agreement = AgreementOptions::defaults_for(&c.vehicles, false);
    let class = c.options.agreement.tolerance(PairKind::DeltaV).damage.relative;
    assert!((class - 0.15 * 1.47).abs() < 1e-12);
    // Nothing stated: the priors as built.
    assert_eq!(priors_with_stated(&c), c.options.agreement);
    let stated = |target: Target, nominal: f64, sd: f64| Uncertain {
        path: String::new(),
        target,
        distribution: Distribution::Normal {
            mean: nominal,
            sd,
            min: f64::NEG_INFINITY,
            max: f64::INFINITY,
        },
        nominal,
        dimension: crash_core::units::Dimension::Ratio,
        kind: crash_core::units::LengthKind::Vehicle,
    };
    let a = c.vehicles[0].damage.as_ref().unwrap().stiffness.A;
    c.uncertain.push(stated(Target::StiffnessA(0), a, 0.15 * a));
    let p = priors_with_stated(&c);
    // Vehicle 2 keeps its class factor: the largest of the two still rules.
    assert!((p.tolerance(PairKind::DeltaV).damage.relative - class).abs() < 1e-12);
    let b = c.vehicles[1].damage.as_ref().unwrap().stiffness.B;
    c.uncertain.push(stated(Target::StiffnessB(1), b, 0.15 * b));
    let p = priors_with_stated(&c);
    assert!((p.tolerance(PairKind::DeltaV).damage.relative - 0.15).abs() < 1e-12);
    assert!((p.tolerance(PairKind::ForceAngle).damage.absolute - 10.0 * DEGREE).abs() < 1e-12);
    // One of two estimated PDOFs stated: the shared prior stays.
    for (i, p) in [(0, 20.0), (1, -70.0)] {
        c.vehicles[i].damage.as_mut().unwrap().pdof = Some(p * DEGREE);
    }
    c.uncertain.push(stated(Target::Pdof(0), 20.0 * DEGREE, 10.0 * DEGREE));
    let p = priors_with_stated(&c);
    assert!((p.tolerance(PairKind::ForceAngle).damage.absolute - 10.0 * DEGREE).abs() < 1e-12);
    // Both stated: the floor.
    c.uncertain.push(stated(Target::Pdof(1), -70.0 * DEGREE, 10.0 * DEGREE));
    let p = priors_with_stated(&c);
    assert!((p.tolerance(PairKind::ForceAngle).damage.absolute - STATED_PDOF_PRIOR).abs() < 1e-15);
    // Priors the user set are kept as given.
    c.options.agreement.tolerance_mut(PairKind::DeltaV).damage.relative = 0.3;
    assert_eq!(priors_with_stated(&c), c.options.agreement);
}
