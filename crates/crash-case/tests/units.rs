//! The same case in US units, in metric units and with unit strings gives
//! the same validated case; unit strings inside a case file.

mod common;

use approx::assert_relative_eq;
use common::{assert_same_case, error_at, ok, template_with, METRIC_CASE, STRINGS_CASE, US_CASE};
use crash_core::case::{Face, LeverArm, Mode, Oblique, ReboundFactor};
use crash_core::units::UnitSystem;

#[test]
fn us_and_metric_bare_numbers_give_the_same_case() {
    let us = ok(US_CASE);
    let metric = ok(METRIC_CASE);
    assert_eq!(us.units, UnitSystem::Us);
    assert_eq!(metric.units, UnitSystem::Metric);
    assert_same_case(&us, &metric, 1e-9);
}

#[test]
fn unit_strings_give_the_same_case() {
    assert_same_case(&ok(US_CASE), &ok(STRINGS_CASE), 1e-9);
}

#[test]
fn us_case_values_in_si() {
    // Hand conversions with the exact definitions (see METRIC_CASE).
    let c = ok(US_CASE);
    assert_eq!(c.mode, Mode::Crash3);
    let [v1, v2] = &c.vehicles;
    assert_relative_eq!(v1.body.mass, 1360.77711, max_relative = 1e-12);
    // k = √(I/M) = √(2108.2969 / 1360.77711) = 1.244 72 m.
    assert_relative_eq!(
        v1.body.yaw_radius,
        (2_108.296_909_655_327_6_f64 / 1360.77711).sqrt(),
        max_relative = 1e-12
    );
    assert_relative_eq!(v1.approach_sideslip, 2f64.to_radians(), max_relative = 1e-12);
    assert_relative_eq!(v1.separation_speed.unwrap(), 28.0 * 0.44704, max_relative = 1e-12);
    assert_relative_eq!(
        v1.separation_yaw_rate.unwrap(),
        75f64.to_radians(),
        max_relative = 1e-12
    );
    let t = v1.trajectory.as_ref().unwrap();
    assert_relative_eq!(t.spin_distance, 13.716, max_relative = 1e-12);
    let d = v1.damage.as_ref().unwrap();
    assert_eq!(d.face, Face::Right);
    // Width from the segments: 14 × 4 + 16 = 72 in = 1.8288 m.
    assert_relative_eq!(d.width(), 1.8288, max_relative = 1e-12);
    assert_eq!(d.segment_widths().len(), 5);
    assert_relative_eq!(d.scrape, 0.0762, max_relative = 1e-12);
    assert_relative_eq!(d.stiffness.G, 489.304_377_678_655, max_relative = 1e-12);
    // Equal segments from width: 66 in / 5 = 13.2 in = 0.335 28 m.
    let d2 = v2.damage.as_ref().unwrap();
    assert!(d2.segment_widths().iter().all(|w| (w - 0.33528).abs() < 1e-12));
    // Barrier line (3.1b–d): V_o = 7.7 mph = 3.442 208 m/s, dV/dC = 21.12 /s,
    // M/w_T = 1723.651 006 kg / 1.8796 m.
    let per_width = 1723.651006 / 1.8796;
    assert_relative_eq!(d2.stiffness.A, 3.442_208 * 21.12 * per_width, max_relative = 1e-12);
    assert_relative_eq!(d2.stiffness.B, 21.12 * 21.12 * per_width, max_relative = 1e-12);
    assert_relative_eq!(
        d2.stiffness.G,
        0.5 * 3.442_208 * 3.442_208 * per_width,
        max_relative = 1e-12
    );
    assert_relative_eq!(v2.approach_yaw_rate, 5f64.to_radians(), max_relative = 1e-12);
    let o = &c.options;
    assert_relative_eq!(o.rebound_limit, 12.0 * 0.44704, max_relative = 1e-12);
    assert_relative_eq!(o.common_velocity_limit, 5.0 * 0.44704, max_relative = 1e-12);
    assert_eq!(o.restitution, Some(0.1));
    assert_eq!(
        (o.oblique, o.rebound_factor, o.lever_arm),
        (Oblique::Factor, ReboundFactor::Full, LeverArm::Geometric)
    );
    assert_relative_eq!(o.colinearity_tolerance, 20f64.to_radians(), max_relative = 1e-12);
}

#[test]
fn contract_unit_strings_in_a_case() {
    // The contract's examples, each where it fits.
    for (from, to) in [
        ("weight = 3000 ", "weight = \"3300 lb\" "),
        ("weight = 3000 ", "mass = \"1500 kg\" "),
        ("# separation_speed = 28 ", "separation_speed = \"35 mph\" "),
        ("# separation_speed = 28 ", "separation_speed = \"56 km/h\" "),
        ("offset = 10 ", "offset = \"12.5 in\" "),
        ("crush = [2, 7,", "crush = [\"32 cm\", 7,"),
        ("spin_distance = 45 ", "spin_distance = \"40 ft\" "),
        ("spin_distance = 45 ", "spin_distance = \"12 m\" "),
        ("pdof = 65 ", "pdof = \"30 deg\" "),
        ("{ A = 90, B = 40 }", "{ A = \"356 lb/in\", B = \"34 lb/in^2\" }"),
        ("{ A = 90, B = 40 }", "{ A = \"62 kN/m\", B = \"770 kN/m²\" }"),
    ] {
        ok(&template_with(from, to));
    }
    let c = ok(&template_with(
        "{ A = 90, B = 40 }",
        "{ A = \"356 lb/in\", B = \"34 lb/in^2\" }",
    ));
    let s = c.vehicles[0].damage.as_ref().unwrap().stiffness;
    assert_relative_eq!(s.A, 62_345.153_348, max_relative = 1e-10);
    // G = A²/(2B) when not given.
    assert_relative_eq!(s.G, s.A * s.A / (2.0 * s.B), max_relative = 1e-14);
}

#[test]
fn metric_bare_numbers_use_metric_units() {
    let c = ok(&template_with("units = \"us\"        #", "units = \"metric\"    #")
        .replace("weight = \"3800 lb\"", "weight = 1723.651006"));
    // weight = 3000 now means 3000 kg, front_axle = 42 means 42 m.
    assert_relative_eq!(c.vehicles[0].body.mass, 3000.0);
    assert_relative_eq!(c.vehicles[0].body.front_axle, 42.0);
}

#[test]
fn wrong_dimension_in_a_case() {
    let text = template_with("# separation_speed = 28 ", "separation_speed = \"30 kg\" ");
    let e = error_at(&text, "vehicle[1].separation_speed");
    assert_eq!(
        e.to_string(),
        "vehicle[1].separation_speed = \"30 kg\": kg is a mass; expected a speed (mph, km/h, m/s, ft/s, kn)"
    );
}
