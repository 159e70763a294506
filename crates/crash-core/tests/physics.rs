//! Properties of the physics over whole reconstructions.

use approx::assert_relative_eq;
use crash_core::case::*;
use crash_core::reconstruct::reconstruct;
use crash_core::stiffness::us;
use crash_core::units::{DEGREE, INCH, MPH, POUND_MASS};
use proptest::prelude::*;

fn vehicle(name: &str, weight_lb: f64, course_deg: f64) -> Vehicle {
    let body = Body {
        mass: weight_lb * POUND_MASS,
        front_axle: 42.0 * INCH,
        rear_axle: 60.0 * INCH,
        yaw_radius: 48.0 * INCH,
        length: 180.0 * INCH,
        width: 70.0 * INCH,
        front_overhang: 38.0 * INCH,
    };
    Vehicle::new(name, body, course_deg * DEGREE)
}

fn damage(face: Face, crush_in: &[f64], pdof_deg: Option<f64>) -> Damage {
    let stiffness = Stiffness {
        A: us::a(302.0),
        B: us::b(47.0),
        G: us::g(970.0),
    };
    let crush = crush_in.iter().map(|c| c * INCH).collect();
    let mut d = Damage::even(face, 60.0 * INCH, crush, stiffness).expect("a valid profile");
    d.pdof = pdof_deg.map(|p| p * DEGREE);
    d
}

fn case(v1: Vehicle, v2: Vehicle, mode: Mode) -> Case {
    Case::new([v1, v2], mode)
}

/// An intersection case: vehicle 1 east, vehicle 2 south into its right side.
fn intersection(mode: Mode) -> Case {
    let mut v1 = vehicle("car", 3000.0, 0.0);
    let mut v2 = vehicle("suv", 4200.0, 90.0);
    v1.separation_course = Some(40.0 * DEGREE);
    v2.separation_course = Some(60.0 * DEGREE);
    v1.trajectory = Some(Trajectory {
        spin_angle: 150.0 * DEGREE,
        spin_distance: 35.0 * 0.3048,
        final_distance: 5.0 * 0.3048,
        friction: 0.75,
        braking: 0.2,
        final_drag: None,
    });
    v2.trajectory = Some(Trajectory {
        spin_angle: -60.0 * DEGREE,
        spin_distance: 40.0 * 0.3048,
        final_distance: 8.0 * 0.3048,
        friction: 0.75,
        braking: 0.3,
        final_drag: None,
    });
    let mut d1 = damage(Face::Right, &[3.0, 8.0, 12.0, 12.0, 8.0, 3.0], Some(70.0));
    d1.offset = 10.0 * INCH;
    d1.stiffness = Stiffness {
        A: us::a(143.0),
        B: us::b(50.0),
        G: us::g(203.0),
    };
    v1.damage = Some(d1);
    v2.damage = Some(damage(Face::Front, &[10.0, 12.0, 13.0, 13.0, 12.0, 10.0], Some(-10.0)));
    case(v1, v2, mode)
}

#[test]
fn intersection_case_is_complete_in_both_modes() {
    for mode in [Mode::Revised, Mode::Crash3] {
        let r = reconstruct(&intersection(mode));
        for i in 0..2 {
            assert!(
                r.separation[i].speed.is_some() && r.damage.vehicles[i].delta_v.is_some(),
                "{mode:?}: {:?}",
                r.warnings
            );
        }
        if !r.site.momentum_rejected {
            assert!(r.site.vehicles[0].impact_speed.is_some());
        }
        assert!(r.damage.equivalent_energy.unwrap() > 0.0);
    }
}

#[test]
fn momentum_is_conserved_in_both_branches() {
    // ΔV1·M1 = ΔV2·M2 (4.6b and 2.3).
    let c = intersection(Mode::Revised);
    let r = reconstruct(&c);
    let (m1, m2) = (c.vehicles[0].body.mass, c.vehicles[1].body.mass);
    let (v, d) = (&r.site.vehicles, &r.damage.vehicles);
    assert_relative_eq!(
        v[0].delta_v.unwrap() * m1,
        v[1].delta_v.unwrap() * m2,
        max_relative = 1e-9
    );
    assert_relative_eq!(
        d[0].delta_v.unwrap() * m1,
        d[1].delta_v.unwrap() * m2,
        max_relative = 1e-12
    );
}

#[test]
fn swapping_the_vehicles_swaps_the_results() {
    for mode in [Mode::Revised, Mode::Crash3] {
        let c = intersection(mode);
        let mut swapped = c.clone();
        swapped.vehicles.swap(0, 1);
        let (a, b) = (reconstruct(&c), reconstruct(&swapped));
        let pick = |r: &crash_core::reconstruct::Reconstruction, i: usize| {
            let (v, d) = (&r.site.vehicles[i], &r.damage.vehicles[i]);
            [
                r.separation[i].speed,
                v.impact_speed,
                v.delta_v,
                d.delta_v,
                d.crush_energy,
                d.yaw_rate,
                d.impact_speed,
            ]
        };
        for i in 0..2 {
            for (x, y) in pick(&a, i).into_iter().zip(pick(&b, 1 - i)) {
                match (x, y) {
                    (Some(x), Some(y)) => assert_relative_eq!(x, y, max_relative = 1e-9, epsilon = 1e-12),
                    (None, None) => {}
                    other => panic!("{mode:?}: {other:?}"),
                }
            }
        }
        assert_relative_eq!(
            a.damage.equivalent_energy.unwrap(),
            b.damage.equivalent_energy.unwrap(),
            max_relative = 1e-12
        );
        for (x, y) in [
            (a.site.closing_speed, b.site.closing_speed),
            (a.site.restitution, b.site.restitution),
        ] {
            if let (Some(x), Some(y)) = (x, y) {
                assert_relative_eq!(x, y, max_relative = 1e-9);
            }
        }
    }
}

/// An axial rear impact with damage data and separation speeds: no momentum
/// solution, so both modes use the user's PDOF.
fn rear_impact(pdof1: f64, pdof2: f64) -> Case {
    let mut v1 = vehicle("striking", 3400.0, 0.0);
    let mut v2 = vehicle("struck", 2900.0, 0.0);
    v1.separation_course = Some(0.0);
    v2.separation_course = Some(0.0);
    v1.separation_speed = Some(18.0 * MPH);
    v2.separation_speed = Some(27.0 * MPH);
    v1.damage = Some(damage(Face::Front, &[9.0, 10.0, 11.0, 11.0, 10.0, 9.0], Some(pdof1)));
    let mut d2 = damage(Face::Rear, &[12.0, 13.0, 14.0, 14.0, 13.0, 12.0], Some(pdof2));
    d2.stiffness = Stiffness {
        A: us::a(268.0),
        B: us::b(28.9),
        G: us::g(1243.0),
    };
    v2.damage = Some(d2);
    case(v1, v2, Mode::Revised)
}

#[test]
fn revised_reduces_to_crash3_without_restitution_scrape_or_obliquity() {
    // EQUATIONS.md 4.3b: with ε = 0, R_s = 1 and α = 0 everything reduces to CRASH3.
    // CRASH3 takes G = A²/(2B) (issue 9 §3.3): so does the revised case here.
    let mut revised = rear_impact(0.0, 180.0);
    revised.options.restitution = Some(0.0);
    for v in revised.vehicles.iter_mut() {
        let k = &mut v.damage.as_mut().unwrap().stiffness;
        k.G = k.A * k.A / (2.0 * k.B);
    }
    let mut crash3 = revised.clone();
    crash3.mode = Mode::Crash3;
    let (a, b) = (reconstruct(&revised), reconstruct(&crash3));
    for i in 0..2 {
        assert_relative_eq!(
            a.damage.vehicles[i].crush_energy.unwrap(),
            b.damage.vehicles[i].crush_energy.unwrap(),
            max_relative = 1e-12
        );
        assert_relative_eq!(
            a.damage.vehicles[i].delta_v.unwrap(),
            b.damage.vehicles[i].delta_v.unwrap(),
            max_relative = 1e-12
        );
        assert_relative_eq!(
            a.damage.vehicles[i].impact_speed.unwrap(),
            b.damage.vehicles[i].impact_speed.unwrap(),
            max_relative = 1e-12
        );
    }
    assert_relative_eq!(
        a.damage.equivalent_energy.unwrap(),
        b.damage.equivalent_energy.unwrap(),
        max_relative = 1e-12
    );
    assert!(a.warnings.iter().any(|w| w.code == "axial_impact"));
}

#[test]
fn rear_impact_speeds_from_damage_by_hand() {
    // Damage-only axial impact, both centred (γ = 1), ε from 3.4.
    let c = rear_impact(0.0, 180.0);
    let r = reconstruct(&c);
    let v = &r.damage.vehicles;
    let (m1, m2) = (c.vehicles[0].body.mass, c.vehicles[1].body.mass);
    // Vehicle 1 front: C = 9,10,11,11,10,9 in, w = 12 in, A 302, B 47, G 970 (B/6 = 7.8333):
    //   (9,10): 970 + 151·19 + 7.8333·271 = 5961.83;  (10,11): 970 + 151·21 + 7.8333·331 = 6733.83
    //   (11,11): 970 + 151·22 + 7.8333·363 = 7135.50; then 6733.83 and 5961.83 again.
    //   Sum 32 526.83 × 12 = 390 322 in·lb.
    let in_lb = crash_core::units::FOOT_POUND / 12.0;
    assert_relative_eq!(v[0].crush_energy.unwrap() / in_lb, 390_322.0, max_relative = 1e-5);
    // Mean crush: (19 + 21 + 22 + 21 + 19)/10 = 10.2 in; vehicle 2 (25+27+28+27+25)/10 = 13.2 in.
    // C** = 11.7 in: ε = 0.358 (1 − 11.7/36.8) = 0.358 × 0.682065 = 0.244179.
    assert_relative_eq!(v[0].mean_crush.unwrap() / INCH, 10.2, max_relative = 1e-12);
    assert_relative_eq!(v[1].mean_crush.unwrap() / INCH, 13.2, max_relative = 1e-12);
    assert_relative_eq!(r.damage.restitution.unwrap(), 0.244_179, max_relative = 1e-5);
    let eps = r.damage.restitution.unwrap();
    // E* = (E1 + E2)(1 + ε)² (barrier reading), ΔV1 = √(2 E* M2 / (M1 (M1 + M2))).
    let e = (v[0].crush_energy.unwrap() + v[1].crush_energy.unwrap()) * (1.0 + eps).powi(2);
    assert_relative_eq!(r.damage.equivalent_energy.unwrap(), e, max_relative = 1e-12);
    let dv1 = (2.0 * e * m2 / (m1 * (m1 + m2))).sqrt();
    assert_relative_eq!(v[0].delta_v.unwrap(), dv1, max_relative = 1e-12);
    // 5.1: striking U'_o = U_s + ΔV (ξ_Δ = 180°), struck U'_o = U_s − ΔV.
    assert_relative_eq!(v[0].impact_speed.unwrap(), 18.0 * MPH + dv1, max_relative = 1e-12);
    assert_relative_eq!(
        v[1].impact_speed.unwrap(),
        27.0 * MPH - dv1 * m1 / m2,
        max_relative = 1e-12
    );
    // Centred: no yaw from damage.
    assert!(v[0].yaw_rate.unwrap().abs() < 1e-12);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// A forward impulse exchange, fed back as separation data, returns the
    /// impact speeds and the impulse direction (2.1, 2.3) to 1e-9.
    #[test]
    fn momentum_round_trip(
        w1 in 1500.0..7000.0f64, w2 in 1500.0..7000.0f64,
        nu1 in -180.0..180.0f64, gap in 25.0..155.0f64, side in prop::bool::ANY,
        u1 in 5.0..70.0f64, u2 in 5.0..70.0f64,
        impulse_dir in -180.0..180.0f64, impulse in 0.2..1.0f64,
    ) {
        let nu2 = nu1 + if side { gap } else { -gap };
        let mut v1 = vehicle("1", w1, nu1);
        let mut v2 = vehicle("2", w2, nu2);
        let (m1, m2) = (v1.body.mass, v2.body.mass);
        let (u1, u2) = (u1 * MPH, u2 * MPH);
        let phi = impulse_dir * DEGREE;
        // An impulse of up to the reduced mass times the larger speed.
        let p = impulse * m1 * m2 / (m1 + m2) * u1.max(u2);
        let vo1 = (u1 * (nu1 * DEGREE).cos(), u1 * (nu1 * DEGREE).sin());
        let vo2 = (u2 * (nu2 * DEGREE).cos(), u2 * (nu2 * DEGREE).sin());
        let vs1 = (vo1.0 + p / m1 * phi.cos(), vo1.1 + p / m1 * phi.sin());
        let vs2 = (vo2.0 - p / m2 * phi.cos(), vo2.1 - p / m2 * phi.sin());
        v1.separation_speed = Some(vs1.0.hypot(vs1.1));
        v1.separation_course = Some(vs1.1.atan2(vs1.0));
        v2.separation_speed = Some(vs2.0.hypot(vs2.1));
        v2.separation_course = Some(vs2.1.atan2(vs2.0));
        let r = reconstruct(&case(v1, v2, Mode::Revised));
        let v = &r.site.vehicles;
        prop_assert!((v[0].impact_speed.unwrap() - u1).abs() < 1e-9 * u1.max(1.0));
        prop_assert!((v[1].impact_speed.unwrap() - u2).abs() < 1e-9 * u2.max(1.0));
        // The impulse direction in space: ν_o1 + ξ_Δ1 = φ; on vehicle 2, φ + 180°.
        let d1 = crash_core::angle::wrap(nu1 * DEGREE + v[0].delta_v_direction.unwrap() - phi);
        let d2 = crash_core::angle::wrap(nu2 * DEGREE + v[1].delta_v_direction.unwrap() - phi - std::f64::consts::PI);
        prop_assert!(d1.abs() < 1e-9 && d2.abs() < 1e-9, "{d1} {d2}");
        prop_assert!((v[0].delta_v.unwrap() - p / m1).abs() < 1e-9 * (p / m1));
        prop_assert!((v[0].delta_v.unwrap() * m1 - v[1].delta_v.unwrap() * m2).abs() < 1e-9 * p);
    }

    /// Crush energy is never negative and ΔV from damage conserves momentum.
    #[test]
    fn damage_branch_properties(
        c in prop::collection::vec(0.0..30.0f64, 2..8),
        pdof in -25.0..25.0f64, eps in 0.0..0.5f64, scrape in 0.0..30.0f64,
    ) {
        let mut rc = rear_impact(pdof, 180.0 - pdof);
        rc.options.restitution = Some(eps);
        if let Some(d) = rc.vehicles[0].damage.as_mut() {
            d.profile = CrushProfile::even(d.width(), c.iter().map(|x| x * INCH).collect()).unwrap();
            d.scrape = scrape * INCH;
        }
        let r = reconstruct(&rc);
        let v = &r.damage.vehicles;
        if let (Some(e1), Some(dv1), Some(dv2)) = (v[0].crush_energy, v[0].delta_v, v[1].delta_v) {
            prop_assert!(e1 >= 0.0);
            let (m1, m2) = (rc.vehicles[0].body.mass, rc.vehicles[1].body.mass);
            prop_assert!((dv1 * m1 - dv2 * m2).abs() < 1e-9 * dv1 * m1);
            prop_assert!(r.damage.scraping_factor.unwrap() >= 1.0);
        } else {
            prop_assert!(r.warnings.iter().any(|w| w.code == "oblique_profile_invalid"));
        }
    }
}

#[test]
fn momentum_pdofs_are_adopted_together_or_not_at_all() {
    use crash_core::reconstruct::PdofSource;
    // Default μ_v = 0.55: whatever the case gives, the two sources agree.
    let r = reconstruct(&intersection(Mode::Revised));
    let momentum = |r: &crash_core::reconstruct::Reconstruction, i: usize| {
        r.damage.vehicles[i].pdof_source == Some(PdofSource::Momentum)
    };
    assert_eq!(momentum(&r, 0), momentum(&r, 1));
    // A tiny intervehicle friction (limit 5.7°) makes the momentum PDOFs
    // incredible: both vehicles fall back on their estimates, limited.
    let mut c = intersection(Mode::Revised);
    c.options.vehicle_friction = 0.1;
    let r = reconstruct(&c);
    assert!(!momentum(&r, 0) && !momentum(&r, 1));
    for v in &r.damage.vehicles {
        assert!(v.crush_angle.unwrap().abs() <= 0.1f64.atan() + 1e-12);
    }
}
