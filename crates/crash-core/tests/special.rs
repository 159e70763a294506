//! Special impacts: a stopped vehicle, a fixed object, vehicles that do not
//! separate, a vehicle with no crush data, nearly axial impacts.

mod common;

use approx::assert_relative_eq;
use common::{case, into_stopped_car, steel, vehicle};
use crash_core::case::*;
use crash_core::reconstruct::reconstruct;
use crash_core::stiffness::{from_barrier_line, us};
use crash_core::units::{DEGREE, INCH, MPH, POUND_MASS};

fn damage(face: Face, crush_in: &[f64], stiffness: Stiffness) -> Damage {
    let width = 60.0 * INCH;
    let n = crush_in.len().max(2) - 1;
    Damage {
        face,
        profile: if crush_in.is_empty() {
            CrushProfile::unmeasured(width).unwrap()
        } else {
            CrushProfile::new(vec![width / n as f64; n], crush_in.iter().map(|c| c * INCH).collect()).unwrap()
        },
        offset: 0.0,
        pdof: None,
        stiffness,
        scrape: 0.0,
        corner: None,
        stiffness_source: Default::default(),
    }
}

#[test]
fn stopped_vehicle_rear_impact_by_momentum() {
    // Hand: a 4000 lb car at 30 mph into a stopped 3000 lb car, in line.
    // An impulse giving the struck car 20 mph: ΔV1 = 20 × 3000/4000 = 15 mph.
    // Separation: striking 15 mph, struck 20 mph, both course 0.
    // Momentum: U_o1 = (4000 × 15 + 3000 × 20)/4000 = 30 mph (axial: 2.1 has no solution).
    let (v1, v2) = into_stopped_car(0.0, 0.0);
    let r = reconstruct(&case(v1, v2));
    assert_relative_eq!(
        r.site.vehicles[0].impact_speed.unwrap() / MPH,
        30.0,
        max_relative = 1e-12
    );
    assert_eq!(r.site.vehicles[1].impact_speed, Some(0.0));
    assert_relative_eq!(r.site.vehicles[0].delta_v.unwrap() / MPH, 15.0, max_relative = 1e-12);
    assert_relative_eq!(r.site.vehicles[1].delta_v.unwrap() / MPH, 20.0, max_relative = 1e-12);
    assert!(!r.warnings.iter().any(|w| w.code == "axial_impact"), "{:?}", r.warnings);
}

#[test]
fn stopped_vehicle_with_crosswise_momentum_warns() {
    let (v1, v2) = into_stopped_car(0.0, 40.0); // thrown well off the line
    let r = reconstruct(&case(v1, v2));
    assert!(
        r.warnings.iter().any(|w| w.code == "stopped_residual"),
        "{:?}",
        r.warnings
    );
}

#[test]
fn barrier_impact_recovers_the_test_speed() {
    // A 3300 lb car into a rigid barrier, uniform crush 20 in over its full
    // 60 in front, stiffness from the barrier line V = 5 mph + 1.1 mph/in × C
    // for this car (w_T = 60 in): the impact speed is 5 + 22 = 27 mph.
    // With ε = 0 and the car at rest against the barrier, 5.1 returns it.
    let mass = 3300.0 * POUND_MASS;
    let stiffness = from_barrier_line(5.0 * MPH, 1.1 * MPH / INCH, mass, 60.0 * INCH);
    let mut v1 = vehicle(3300.0, 0.0);
    v1.damage = Some(damage(Face::Front, &[20.0, 20.0], stiffness));
    v1.separation_speed = Some(0.0);
    v1.separation_course = Some(0.0);
    let mut wall = vehicle(0.0, 0.0);
    wall.fixed = true;
    let mut c = case(v1, wall);
    c.options.restitution = Some(0.0);
    let r = reconstruct(&c);
    let v = &r.damage.vehicles[0];
    assert_relative_eq!(v.delta_v.unwrap() / MPH, 27.0, max_relative = 1e-9);
    assert_relative_eq!(v.impact_speed.unwrap() / MPH, 27.0, max_relative = 1e-9);
    assert_relative_eq!(r.damage.closing_speed.unwrap() / MPH, 27.0, max_relative = 1e-9);
    assert_eq!(r.damage.vehicles[1].delta_v, None);
    assert!(r.warnings.iter().any(|w| w.code == "fixed_object"));
    // The barrier's EES equals the impact speed: E = ½ M V².
    assert_relative_eq!(v.energy_equivalent_speed.unwrap() / MPH, 27.0, max_relative = 1e-9);
}

#[test]
fn vehicles_that_do_not_separate() {
    // Perfectly plastic right-angle impact: 3000 lb east at 30 mph, 4000 lb
    // south at 20 mph: common velocity ((3000·30, 4000·20)/7000) =
    // (12.857, 11.429) mph = 17.203 mph at 41.63°. Given on vehicle 1 only.
    let vx = 3000.0 * 30.0 / 7000.0;
    let vy = 4000.0 * 20.0 / 7000.0;
    let mut v1 = vehicle(3000.0, 0.0);
    let v2 = vehicle(4000.0, 90.0);
    v1.separation_speed = Some(f64::hypot(vx, vy) * MPH);
    v1.separation_course = Some(vy.atan2(vx));
    v1.separation_yaw_rate = Some(0.0);
    let mut c = case(v1, v2);
    c.together = true;
    let r = reconstruct(&c);
    assert_relative_eq!(
        r.site.vehicles[0].impact_speed.unwrap() / MPH,
        30.0,
        max_relative = 1e-12
    );
    assert_relative_eq!(
        r.site.vehicles[1].impact_speed.unwrap() / MPH,
        20.0,
        max_relative = 1e-12
    );
    assert_eq!(r.separation[0].speed, r.separation[1].speed);
    assert!(r.warnings.iter().any(|w| w.code == "combined_runout"));
}

#[test]
fn together_means_no_rebound_in_the_damage_branch() {
    let mut v1 = vehicle(3000.0, 0.0);
    let mut v2 = vehicle(4000.0, 180.0);
    v1.damage = Some(damage(Face::Front, &[10.0, 12.0, 10.0], steel()));
    v2.damage = Some(damage(Face::Front, &[8.0, 9.0, 8.0], steel()));
    let mut c = case(v1, v2);
    c.together = true;
    let r = reconstruct(&c);
    assert_eq!(r.damage.restitution, Some(0.0));
}

#[test]
fn missing_crush_is_reconstructed_to_match_the_force() {
    // Head-on, both centred, same stiffness and width: the matching contour
    // is the other's profile reversed (clockwise order runs the other way).
    let mut v1 = vehicle(3000.0, 0.0);
    let mut v2 = vehicle(3500.0, 180.0);
    v1.damage = Some(damage(Face::Front, &[6.0, 10.0, 12.0, 9.0], steel()));
    v2.damage = Some(damage(Face::Front, &[], steel()));
    let r = reconstruct(&case(v1, v2));
    let rebuilt = r.damage.vehicles[1].reconstructed_crush.clone().expect("rebuilt");
    let inches: Vec<f64> = rebuilt.iter().map(|c| (c / INCH * 1e9).round() / 1e9).collect();
    assert_eq!(inches, vec![9.0, 12.0, 10.0, 6.0]);
    assert_relative_eq!(
        r.damage.vehicles[0].crush_force.unwrap(),
        r.damage.vehicles[1].crush_force.unwrap(),
        max_relative = 1e-12
    );
    assert!(r.damage.vehicles[1].delta_v.is_some());
    assert!(r.warnings.iter().any(|w| w.code == "contour_reconstructed"));
    // A softer vehicle 2 (half B, same A) crushes more to carry the same force:
    // L (A + B' C̄') = L (A + B C̄) → C̄' = 2 C̄ (ξ_c = 0).
    let mut v2 = vehicle(3500.0, 180.0);
    v2.damage = Some(damage(
        Face::Front,
        &[],
        Stiffness {
            B: us::b(23.5),
            ..steel()
        },
    ));
    let mut c = case(vehicle(3000.0, 0.0), v2);
    c.vehicles[0].damage = Some(damage(Face::Front, &[6.0, 10.0, 12.0, 9.0], steel()));
    let r = reconstruct(&c);
    assert_relative_eq!(
        r.damage.vehicles[1].mean_crush.unwrap(),
        2.0 * r.damage.vehicles[0].mean_crush.unwrap(),
        max_relative = 1e-12
    );
}

#[test]
fn nearly_axial_impacts_are_judged_by_their_conditioning() {
    // Issue 15: 8° from head-on used to have no momentum solution (a fixed
    // 10° cut-off). Now it is solved, flagged close, and its site priors
    // grow as 1/sin 8° = 7.19; within the 2° limit, or with the limit
    // raised, there is none.
    let mut v1 = vehicle(3000.0, 0.0);
    let mut v2 = vehicle(3000.0, 172.0); // 8° from head-on
    for v in [&mut v1, &mut v2] {
        v.separation_speed = Some(5.0 * MPH);
        v.separation_course = Some(90.0 * DEGREE);
    }
    let r = reconstruct(&case(v1.clone(), v2.clone()));
    assert!(r.warnings.iter().any(|w| w.code == "courses_close"), "{:?}", r.warnings);
    assert!(r.site.vehicles[0].impact_speed.is_some());
    assert_relative_eq!(
        crash_core::agreement::conditioning(v1.approach_course, v2.approach_course),
        1.0 / (8.0 * DEGREE).sin(),
        max_relative = 1e-12
    );
    let priors = crash_core::agreement::AgreementOptions::defaults_for(&[v1.clone(), v2.clone()], false);
    let dv = priors.tolerance(crash_core::agreement::PairKind::ImpactSpeed).site;
    assert_relative_eq!(dv.absolute, MPH / (8.0 * DEGREE).sin(), max_relative = 1e-12);
    // The option keeps the old cut-off.
    let mut c = case(v1.clone(), v2.clone());
    c.options.axial_limit = 10.0 * DEGREE;
    let r = reconstruct(&c);
    assert!(r.warnings.iter().any(|w| w.code == "axial_impact"));
    assert!(r.site.vehicles[0].impact_speed.is_none());
    // 1.5° from head-on is axial by default.
    v2.approach_course = 178.5 * DEGREE;
    let r = reconstruct(&case(v1, v2));
    assert!(r.warnings.iter().any(|w| w.code == "axial_impact"));
}

#[test]
fn axial_simplification_rounds_the_direction_in_5_1() {
    // Rear impact 4° off line, PDOFs estimated 4° off axis: with the
    // simplification 5.1 uses ξ_Δ = 180° and 0° exactly.
    let mut v1 = vehicle(3400.0, 0.0);
    let mut v2 = vehicle(2900.0, 4.0);
    let mut d1 = damage(Face::Front, &[9.0, 10.0, 9.0], steel());
    d1.pdof = Some(4.0 * DEGREE);
    let mut d2 = damage(Face::Rear, &[12.0, 13.0, 12.0], steel());
    d2.pdof = Some(176.0 * DEGREE);
    v1.damage = Some(d1);
    v2.damage = Some(d2);
    for (v, u) in [(&mut v1, 18.0), (&mut v2, 27.0)] {
        v.separation_speed = Some(u * MPH);
        v.separation_course = Some(2.0 * DEGREE);
    }
    let mut c = case(v1, v2);
    c.options.axial_simplification = true;
    c.options.axial_limit = 10.0 * DEGREE; // the simplification's range: the paper's ~10°
    let r = reconstruct(&c);
    assert!(
        r.warnings.iter().any(|w| w.code == "axial_simplification"),
        "{:?}",
        r.warnings
    );
    // Rounded: the crosswise residual is just U_s sin(ν_s − ν_o).
    let v = &r.damage.vehicles[0];
    assert_relative_eq!(
        v.crosswise_residual.unwrap(),
        18.0 * MPH * (2.0 * DEGREE).sin(),
        max_relative = 1e-9
    );
}

#[test]
fn corner_damage_is_the_sum_of_its_parts() {
    // Right-front corner crushed diagonally, force from 45° right of ahead:
    // 30 in of front (C 0, 6, 12 in, front coefficients) and 20 in of the
    // right side (C 12, 5, 0 in, side coefficients). The corner's developed
    // normal lies between the two faces' (width-weighted: 33.7°), so the force
    // is 11.3° from it, within Coulomb's limit. Each part is converted along
    // its own face's normal (ξ_c = −45° and +45°) with its own A, B, G, and
    // the corner's energy is the sum of the two parts computed alone.
    let side = Stiffness {
        A: us::a(143.0),
        B: us::b(50.0),
        G: us::g(203.0),
    };
    let mut front = damage(Face::Front, &[0.0, 6.0, 12.0], steel());
    front.profile.set_span(30.0 * INCH, &[15.0 * INCH; 2]).unwrap();
    front.offset = 20.0 * INCH;
    front.pdof = Some(45.0 * DEGREE);
    let part = DamagePart {
        face: Face::Right,
        profile: CrushProfile::new(vec![10.0 * INCH; 2], vec![12.0 * INCH, 5.0 * INCH, 0.0]).unwrap(),
        offset: 80.0 * INCH,
        stiffness: side,
    };
    let mut corner = front.clone();
    corner.corner = Some(part.clone());
    // Hand: the unit normals 0° and 90° weighted 30 and 20: atan2(20, 30) = 33.69°.
    assert_relative_eq!(corner.surface_normal() / DEGREE, 33.690_07, max_relative = 1e-6);
    let energy = |d: &Damage, xi_c_deg: f64| -> f64 {
        crash_core::crush::oblique_crush_energy(d.stiffness, d.segment_widths(), d.crush(), xi_c_deg * DEGREE).unwrap()
    };
    let side_as_damage = Damage {
        face: Face::Right,
        profile: part.profile.clone(),
        offset: part.offset,
        pdof: Some(45.0 * DEGREE),
        stiffness: side,
        scrape: 0.0,
        corner: None,
        stiffness_source: Default::default(),
    };
    let expected = energy(&front, -45.0) + energy(&side_as_damage, 45.0);
    let mut v1 = vehicle(3000.0, 0.0);
    let mut v2 = vehicle(3000.0, -135.0); // its front meets the corner
    v1.damage = Some(corner);
    let mut d2 = damage(Face::Front, &[8.0, 8.0], steel());
    d2.pdof = Some(0.0);
    v2.damage = Some(d2);
    let r = reconstruct(&case(v1, v2));
    let v = &r.damage.vehicles[0];
    assert_eq!(
        v.pdof_source,
        Some(crash_core::reconstruct::PdofSource::Estimated),
        "{:?}",
        r.warnings
    );
    assert_relative_eq!(v.crush_energy.unwrap(), expected, max_relative = 1e-12);
    // The centroid lies between the two parts' (area-weighted).
    let (x, y) = v.crush_centroid.unwrap();
    assert!(y > 0.0 && x > 0.0, "({x}, {y})");
}

#[test]
fn implausible_inputs_and_results_are_flagged() {
    // Review findings: a yaw radius of 1 cm and a G far from A²/2B passed silently.
    let mut v1 = vehicle(3000.0, 0.0);
    v1.body.yaw_radius = 0.01;
    let mut d = damage(Face::Front, &[8.0, 8.0], steel());
    d.stiffness.G *= 100.0;
    v1.damage = Some(d);
    let mut v2 = vehicle(3000.0, 180.0);
    v2.damage = Some(damage(Face::Front, &[8.0, 8.0], steel()));
    let r = reconstruct(&case(v1, v2));
    let implausible: Vec<_> = r.warnings.iter().filter(|w| w.code == "implausible_input").collect();
    assert!(
        implausible.iter().any(|w| w.message.contains("yaw radius")),
        "{:?}",
        r.warnings
    );
    assert!(
        implausible.iter().any(|w| w.message.contains("A²/2B")),
        "{:?}",
        r.warnings
    );
    // The reconstruction is still computed.
    assert!(r.damage.vehicles[0].delta_v.is_some());
}

#[test]
fn reconstruct_into_reuses_the_result() {
    let mut v1 = vehicle(3000.0, 0.0);
    v1.damage = Some(damage(Face::Front, &[8.0, 10.0], steel()));
    let mut v2 = vehicle(3000.0, 180.0);
    v2.damage = Some(damage(Face::Front, &[8.0, 9.0], steel()));
    let c = case(v1, v2);
    let fresh = reconstruct(&c);
    let mut reused = crash_core::reconstruct::Reconstruction::blank(Mode::Crash3);
    for _ in 0..3 {
        crash_core::reconstruct::reconstruct_into(&c, &mut reused);
    }
    assert_eq!(fresh, reused);
}
