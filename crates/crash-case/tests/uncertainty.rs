//! Inputs given with their uncertainty (docs/uncertainty.md): every form
//! parses to its distribution in SI with its target and path, the case
//! holds the nominal values exactly as if they were written plainly, and
//! every malformed table is refused by the path of its field.
//!
//! Reference values are hand conversions with the exact definitions
//! (1 in = 0.0254 m, 1 ft = 0.3048 m, 1 mph = 0.44704 m/s,
//! 1 lb = 0.453 592 37 kg, 1 lbf = 4.448 221 615 260 5 N), to 1e-12.

mod common;

use approx::assert_relative_eq;
use common::{assert_same_case, error_at, errors_at, field_errors, ok};
use crash_case::{parse_case, uncertainty::target_of, Format, TEMPLATE};
use crash_core::case::Case;
use crash_core::reconstruct::reconstruct;
use crash_core::uncertain::{Distribution, Target, Uncertain};
use crash_core::units::{Dimension, LengthKind, DEGREE, INCH, POUND_FORCE};
use proptest::prelude::*;

/// A complete case with every uncertain-able key given plainly, each line
/// unique so that a test can replace it.
const BASE: &str = include_str!("fixtures/uncertainty-base.toml");

/// BASE with the line `old` (exactly one) replaced by `new`.
fn with(old: &str, new: &str) -> String {
    with_in(BASE, old, new)
}

fn with_in(text: &str, old: &str, new: &str) -> String {
    let n = text.lines().filter(|l| *l == old).count();
    assert_eq!(n, 1, "line {old:?} found {n} times");
    text.lines()
        .map(|l| if l == old { new } else { l })
        .collect::<Vec<_>>()
        .join("\n")
}

/// The one uncertain input of a case.
fn only(case: &Case) -> &Uncertain {
    assert_eq!(case.uncertain.len(), 1, "{:?}", case.uncertain);
    &case.uncertain[0]
}

/// The one uncertain input of [`BASE`] with the line `old` replaced by `new`.
fn uncertain_of(old: &str, new: &str) -> Uncertain {
    only(&ok(&with(old, new))).clone()
}

/// Distributions alike to `rel`.
fn uniform(min: f64, max: f64) -> Distribution {
    Distribution::Uniform { min, max }
}

fn normal(mean: f64, sd: f64, min: f64, max: f64) -> Distribution {
    Distribution::Normal { mean, sd, min, max }
}

fn triangular(min: f64, mode: f64, max: f64) -> Distribution {
    Distribution::Triangular { min, mode, max }
}

fn same_distribution(got: Distribution, want: Distribution, rel: f64) {
    let close = |a: f64, b: f64| {
        if a.is_infinite() || b.is_infinite() {
            assert!(
                a.is_infinite() && b.is_infinite() && a.signum() * b.signum() > 0.0,
                "{got:?} vs {want:?}"
            );
        } else {
            assert_relative_eq!(a, b, max_relative = rel, epsilon = 1e-15);
        }
    };
    match (got, want) {
        (Distribution::Uniform { min: a, max: b }, Distribution::Uniform { min: c, max: d }) => {
            close(a, c);
            close(b, d);
        }
        (
            Distribution::Normal {
                mean: a,
                sd: b,
                min: c,
                max: d,
            },
            Distribution::Normal {
                mean: e,
                sd: f,
                min: g,
                max: h,
            },
        ) => {
            close(a, e);
            close(b, f);
            close(c, g);
            close(d, h);
        }
        (
            Distribution::Triangular {
                min: a,
                mode: b,
                max: c,
            },
            Distribution::Triangular {
                min: d,
                mode: e,
                max: f,
            },
        ) => {
            close(a, d);
            close(b, e);
            close(c, f);
        }
        _ => panic!("{got:?} is not the form of {want:?}"),
    }
}

// ---------------------------------------------------------------- forms

#[test]
fn normal_truncated_at_the_fields_bounds() {
    // Friction: 0 < μ ≤ 2, so the normal is cut to [0, 2].
    let c = ok(&with("friction = 0.7", "friction = { value = 0.75, sd = 0.05 }"));
    let u = only(&c);
    assert_eq!(u.path, "vehicle[1].trajectory.friction");
    assert_eq!(u.target, Target::Friction(0));
    assert_eq!((u.dimension, u.kind), (Dimension::Ratio, LengthKind::Vehicle));
    assert_relative_eq!(u.nominal, 0.75);
    same_distribution(u.distribution, normal(0.75, 0.05, 0.0, 2.0), 1e-15);
    assert_relative_eq!(c.vehicles[0].trajectory.as_ref().unwrap().friction, 0.75);
}

#[test]
fn normal_with_units_in_si() {
    // 35 mph = 35 × 0.44704 = 15.6464 m/s; 2 mph = 0.89408 m/s; U_s ≥ 0, open above.
    let c = ok(&with(
        "separation_course = -52",
        "separation_course = -52\nseparation_speed = { value = \"35 mph\", sd = \"2 mph\" }",
    ));
    let u = only(&c);
    assert_eq!(u.path, "vehicle[1].separation_speed");
    assert_eq!(u.target, Target::SeparationSpeed(0));
    assert_eq!(u.dimension, Dimension::Speed);
    same_distribution(u.distribution, normal(15.6464, 0.89408, 0.0, f64::INFINITY), 1e-12);
    assert_relative_eq!(u.nominal, 15.6464, max_relative = 1e-12);
    assert_relative_eq!(c.vehicles[0].separation_speed.unwrap(), 15.6464, max_relative = 1e-12);
}

#[test]
fn weight_with_units_is_a_mass() {
    // 3300 lb = 1496.854 821 kg; 50 lb = 22.679 618 5 kg; bare numbers are lb too.
    for text in [
        "weight = { value = \"3300 lb\", sd = \"50 lb\" }",
        "weight = { value = 3300, sd = 50 }",
        "mass = { value = \"1496.854821 kg\", sd = \"22.6796185 kg\" }",
    ] {
        let c = ok(&with("weight = 3000", text));
        let u = only(&c);
        assert_eq!(u.target, Target::Mass(0), "{text}");
        assert_eq!(u.dimension, Dimension::Mass);
        same_distribution(
            u.distribution,
            normal(1496.854821, 22.6796185, 0.0, f64::INFINITY),
            1e-9,
        );
        assert_relative_eq!(c.vehicles[0].body.mass, 1496.854821, max_relative = 1e-9);
    }
}

#[test]
fn normal_truncated_to_its_own_bounds() {
    let c = ok(&with(
        "braking = 0.2",
        "braking = { value = 0.2, sd = 0.05, min = 0.1, max = 0.3 }",
    ));
    same_distribution(only(&c).distribution, normal(0.2, 0.05, 0.1, 0.3), 1e-15);
    // One bound given: the other is the field's (braking 0–1).
    let c = ok(&with(
        "braking = 0.2",
        "braking = { value = 0.2, sd = 0.05, min = 0.1 }",
    ));
    same_distribution(only(&c).distribution, normal(0.2, 0.05, 0.1, 1.0), 1e-15);
}

#[test]
fn uniform_nominal_is_the_midpoint_unless_given() {
    let c = ok(&with("friction = 0.7", "friction = { min = 0.7, max = 0.8 }"));
    let u = only(&c);
    same_distribution(u.distribution, uniform(0.7, 0.8), 1e-15);
    assert_relative_eq!(u.nominal, 0.75, max_relative = 1e-15);
    assert_relative_eq!(
        c.vehicles[0].trajectory.as_ref().unwrap().friction,
        0.75,
        max_relative = 1e-15
    );
    let c = ok(&with(
        "friction = 0.7",
        "friction = { value = 0.72, min = 0.7, max = 0.8 }",
    ));
    assert_relative_eq!(only(&c).nominal, 0.72);
    // Mixed units: 30 ft = 9.144 m to 10 m, nominal 9.572 m.
    let u = uncertain_of(
        "spin_distance = 45",
        "spin_distance = { min = \"30 ft\", max = \"10 m\" }",
    );
    assert_eq!(u.target, Target::SpinDistance(0));
    assert_eq!((u.dimension, u.kind), (Dimension::Length, LengthKind::Ground));
    same_distribution(u.distribution, uniform(9.144, 10.0), 1e-12);
    assert_relative_eq!(u.nominal, 9.572, max_relative = 1e-12);
}

#[test]
fn plus_minus_is_a_uniform() {
    // 45 ± 1.5 ft: 43.5 × 0.3048 = 13.2588 m to 46.5 × 0.3048 = 14.1732 m.
    let u = uncertain_of("spin_distance = 45", "spin_distance = { value = 45, plus_minus = 1.5 }");
    same_distribution(u.distribution, uniform(13.2588, 14.1732), 1e-12);
    assert_relative_eq!(u.nominal, 13.716, max_relative = 1e-12);
}

#[test]
fn triangular_nominal_is_the_mode_unless_given() {
    let u = uncertain_of("friction = 0.75", "friction = { min = 0.65, mode = 0.75, max = 0.85 }");
    assert_eq!(u.path, "vehicle[2].trajectory.friction");
    assert_eq!(u.target, Target::Friction(1));
    same_distribution(u.distribution, triangular(0.65, 0.75, 0.85), 1e-15);
    assert_relative_eq!(u.nominal, 0.75);
    let c = ok(&with(
        "friction = 0.75",
        "friction = { value = 0.7, min = 0.65, mode = 0.75, max = 0.85 }",
    ));
    assert_relative_eq!(only(&c).nominal, 0.7);
    assert_relative_eq!(c.vehicles[1].trajectory.as_ref().unwrap().friction, 0.7);
}

#[test]
fn crush_points_inside_arrays() {
    // 12 in = 0.3048 m, 1 in = 0.0254 m; crush ≥ 0.
    let c = ok(&with(
        "crush = [2, 7, 12, 13, 9, 3]",
        "crush = [2, 7, { value = 12, sd = 1 }, 13, { min = \"8 in\", max = \"25 cm\" }, 3]",
    ));
    assert_eq!(c.uncertain.len(), 2);
    let (a, b) = (&c.uncertain[0], &c.uncertain[1]);
    assert_eq!(a.path, "vehicle[1].damage.crush[3]");
    assert_eq!(a.target, Target::Crush(0, 2));
    same_distribution(a.distribution, normal(0.3048, 0.0254, 0.0, f64::INFINITY), 1e-12);
    assert_eq!(b.path, "vehicle[1].damage.crush[5]");
    assert_eq!(b.target, Target::Crush(0, 4));
    same_distribution(b.distribution, uniform(0.2032, 0.25), 1e-12);
    // The nominal crush as if plain: the midpoint 0.2266 m.
    let crush = &c.vehicles[0].damage.as_ref().unwrap().crush();
    assert_relative_eq!(crush[2], 0.3048, max_relative = 1e-12);
    assert_relative_eq!(crush[4], 0.2266, max_relative = 1e-12);
}

#[test]
fn every_target_from_its_key() {
    use Target::*;
    let cases: &[(&str, &str, Target, &str)] = &[
        (
            "front_axle = 42",
            "front_axle = { value = 42, sd = 1 }",
            FrontAxle(0),
            "vehicle[1].front_axle",
        ),
        (
            "rear_axle = 64",
            "rear_axle = { value = 64, sd = 1 }",
            RearAxle(1),
            "vehicle[2].rear_axle",
        ),
        (
            "yaw_radius = 49",
            "yaw_radius = { value = 49, sd = 2 }",
            YawRadius(0),
            "vehicle[1].yaw_radius",
        ),
        (
            "approach_course = -90",
            "approach_course = { value = -90, sd = 3 }",
            ApproachCourse(1),
            "vehicle[2].approach_course",
        ),
        (
            "approach_sideslip = 0",
            "approach_sideslip = { value = 0, plus_minus = 2 }",
            ApproachSideslip(0),
            "vehicle[1].approach_sideslip",
        ),
        (
            "approach_yaw_rate = 0",
            "approach_yaw_rate = { min = -5, max = 5 }",
            ApproachYawRate(0),
            "vehicle[1].approach_yaw_rate",
        ),
        (
            "separation_course = -62",
            "separation_course = { value = -62, sd = 4 }",
            SeparationCourse(1),
            "vehicle[2].separation_course",
        ),
        (
            "spin_angle = 120",
            "spin_angle = { value = 120, sd = 10 }",
            SpinAngle(1),
            "vehicle[2].trajectory.spin_angle",
        ),
        (
            "final_distance = 9",
            "final_distance = { value = 9, sd = 1 }",
            FinalDistance(0),
            "vehicle[1].trajectory.final_distance",
        ),
        (
            "width = 72",
            "width = { value = 72, sd = 2 }",
            DamageWidth(0),
            "vehicle[1].damage.width",
        ),
        (
            "offset = -2",
            "offset = { value = -2, sd = 2 }",
            DamageOffset(1),
            "vehicle[2].damage.offset",
        ),
        (
            "pdof = 65",
            "pdof = { value = 65, sd = 5 }",
            Pdof(0),
            "vehicle[1].damage.pdof",
        ),
        (
            "scrape = 0",
            "scrape = { min = 0, max = 4 }",
            Scrape(0),
            "vehicle[1].damage.scrape",
        ),
        (
            "stiffness = { A = 300, B = 50, G = 900 }",
            "stiffness = { A = 300, B = 50, G = { value = 900, sd = 50 } }",
            StiffnessG(1),
            "vehicle[2].damage.stiffness.G",
        ),
        (
            "vehicle_friction = 0.55",
            "vehicle_friction = { min = 0.4, max = 0.7 }",
            VehicleFriction,
            "options.vehicle_friction",
        ),
        (
            "vehicle_friction = 0.55",
            "restitution = { value = 0.1, sd = 0.05 }",
            Restitution,
            "options.restitution",
        ),
    ];
    for (old, new, target, path) in cases {
        let c = ok(&with(old, new));
        let u = only(&c);
        assert_eq!((u.target, u.path.as_str()), (*target, *path), "{new}");
        assert_eq!(target_of(path), Some(*target));
        // The case holds the nominal value in that field.
        assert_relative_eq!(target.get(&c).unwrap(), u.nominal, max_relative = 1e-15);
    }
}

#[test]
fn stiffness_coefficients_in_si() {
    // A: 90 lb/in = 90 × 4.448 221 615 260 5 / 0.0254 N/m; sd 5 lb/in alike.
    // B given in N/m²: 40 lb/in² = 40 × 4.448 221 615 260 5 / 0.0254² = 275 790.3 N/m².
    let c = ok(&with(
        "stiffness = { A = 90, B = 40 }",
        "stiffness = { A = { value = 90, sd = 5 }, B = { min = \"250000 N/m^2\", max = \"300000 N/m^2\", value = 40 } }",
    ));
    assert_eq!(c.uncertain.len(), 2);
    let a = &c.uncertain[0];
    assert_eq!(
        (a.target, a.path.as_str()),
        (Target::StiffnessA(0), "vehicle[1].damage.stiffness.A")
    );
    let per_in = POUND_FORCE / INCH;
    same_distribution(
        a.distribution,
        normal(90.0 * per_in, 5.0 * per_in, 0.0, f64::INFINITY),
        1e-12,
    );
    let b = &c.uncertain[1];
    assert_eq!(b.target, Target::StiffnessB(0));
    assert_relative_eq!(b.nominal, 275_790.3, max_relative = 1e-6);
    // G defaults to A²/2B of the nominal values, as when written plainly.
    let plain = ok(BASE);
    assert_eq!(
        c.vehicles[0].damage.as_ref().unwrap().stiffness,
        plain.vehicles[0].damage.as_ref().unwrap().stiffness
    );
}

#[test]
fn a_wrapped_angle_shifts_its_distribution_with_it() {
    // pdof is held in (−180°, 180°]: 440° is 80° (vehicle 1's damage is on
    // its right side, so the PDOF must stay within 90° of +90°), and so is
    // the distribution's centre.
    let c = ok(&with("pdof = 65", "pdof = { value = 440, sd = 5, min = 430 }"));
    let u = only(&c);
    assert_relative_eq!(u.nominal, 80.0 * DEGREE, max_relative = 1e-12);
    assert_relative_eq!(c.vehicles[0].damage.as_ref().unwrap().pdof.unwrap(), u.nominal);
    same_distribution(
        u.distribution,
        normal(80.0 * DEGREE, 5.0 * DEGREE, 70.0 * DEGREE, f64::INFINITY),
        1e-12,
    );
}

#[test]
fn damage_width_scales_its_segments() {
    let c = ok(&with("width = 72", "width = { value = 72, sd = 2 }"));
    let mut sampled = c.clone();
    assert!(Target::DamageWidth(0).set(&mut sampled, 80.0 * INCH));
    let d = sampled.vehicles[0].damage.as_ref().unwrap();
    assert_relative_eq!(
        d.segment_widths().iter().sum::<f64>(),
        80.0 * INCH,
        max_relative = 1e-12
    );
}

#[test]
fn metric_bare_numbers_are_in_metric_units() {
    // 56 km/h = 15.5556 m/s; 3 km/h = 0.83333 m/s. (BASE's other numbers,
    // read in metric, make an odd but valid case.)
    let text = with(
        "separation_course = -52",
        "separation_course = -52\nseparation_speed = { value = 56, sd = 3 }",
    )
    .replacen("units = \"us\"", "units = \"metric\"", 1);
    same_distribution(
        only(&ok(&text)).distribution,
        normal(56.0 / 3.6, 3.0 / 3.6, 0.0, f64::INFINITY),
        1e-12,
    );
}

#[test]
fn json_objects_too() {
    let toml_case = ok(&with("friction = 0.7", "friction = { value = 0.75, sd = 0.05 }"));
    let json = serde_json::to_string(&toml_of(&with(
        "friction = 0.7",
        "friction = { value = 0.75, sd = 0.05 }",
    )))
    .unwrap();
    let json_case = parse_case(&json, Format::Json).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(json_case.uncertain, toml_case.uncertain);
}

/// TOML text as a JSON value with the same structure.
fn toml_of(text: &str) -> serde_json::Value {
    let table: toml::Table = toml::from_str(text).unwrap();
    serde_json::to_value(table).unwrap()
}

// ------------------------------------------------------- nominal = plain

/// BASE with an uncertainty on many inputs, each nominal the plain value
/// (given, or a mode), so that the two cases are equal to the last bit.
fn uncertain_everywhere() -> String {
    let mut t = BASE.to_string();
    for (old, new) in [
        ("weight = 3000", "weight = { value = \"3000 lb\", sd = \"50 lb\" }"),
        ("front_axle = 42", "front_axle = { value = 42, plus_minus = 1 }"),
        (
            "approach_course = -90",
            "approach_course = { min = -95, mode = -90, max = -84 }",
        ),
        (
            "spin_distance = 21",
            "spin_distance = { value = \"21 ft\", min = \"20 ft\", max = \"22 ft\" }",
        ),
        ("friction = 0.7", "friction = { value = 0.7, sd = 0.05 }"),
        ("braking = 0.3", "braking = { value = 0.3, min = 0.2, max = 0.5 }"),
        (
            "crush = [10, 12, 13, 12, 10, 7]",
            "crush = [10, { value = 12, sd = 1 }, 13, 12, 10, 7]",
        ),
        ("width = 72", "width = { value = \"72 in\", sd = \"5 cm\" }"),
        ("pdof = -25", "pdof = { value = -25, sd = 5 }"),
        (
            "stiffness = { A = 90, B = 40 }",
            "stiffness = { A = { value = 90, sd = 5 }, B = 40 }",
        ),
        (
            "vehicle_friction = 0.55",
            "vehicle_friction = { value = 0.55, min = 0.45, max = 0.65 }",
        ),
    ] {
        t = with_in(&t, old, new);
    }
    t
}

#[test]
fn the_nominal_case_is_the_plain_case() {
    let mut c = ok(&uncertain_everywhere());
    assert_eq!(c.uncertain.len(), 11);
    // Each nominal is the value the case holds.
    for u in &c.uncertain {
        assert_relative_eq!(u.target.get(&c).unwrap(), u.nominal);
        let (lo, hi) = u.distribution.bounds();
        assert!(lo <= u.nominal && u.nominal <= hi, "{u:?}");
    }
    let plain = ok(BASE);
    // Reconstruction is unchanged: the same numbers from the same inputs.
    let (a, b) = (reconstruct(&c), reconstruct(&plain));
    assert_eq!(serde_json::to_value(&a).unwrap(), serde_json::to_value(&b).unwrap());
    c.uncertain.clear();
    assert_eq!(c, plain);
}

#[test]
fn a_midpoint_nominal_is_the_plain_value_to_rounding() {
    // (20 ft + 22 ft)/2 in SI may differ from 21 ft in the last bit.
    let c = ok(&with(
        "spin_distance = 21",
        "spin_distance = { min = \"20 ft\", max = \"22 ft\" }",
    ));
    let plain = ok(BASE);
    let mut nominal = c.clone();
    nominal.uncertain.clear();
    assert_same_case(&nominal, &plain, 1e-15);
    let (a, b) = (reconstruct(&c), reconstruct(&plain));
    assert_relative_eq!(
        a.site.closing_speed.unwrap(),
        b.site.closing_speed.unwrap(),
        max_relative = 1e-12
    );
}

// ---------------------------------------------------------------- errors

/// The one error at `path`, as printed, when BASE's `old` line becomes
/// `new`. (A table is quoted with its keys sorted, as the TOML reader
/// gives them.)
fn rule_at(old: &str, new: &str, path: &str) -> String {
    error_at(&with(old, new), path).to_string()
}

/// Vehicle 1's friction line in BASE, and the friction's path.
const FRICTION: &str = "friction = 0.7";
const FRICTION_PATH: &str = "vehicle[1].trajectory.friction";

/// Each `(new, member, expected)`: BASE's friction line written `new`
/// gives exactly `expected` (where `{p}` stands for the friction's path)
/// at the friction's path followed by `member`.
fn expect_friction_errors(cases: &[(&str, &str, &str)]) {
    for (new, member, expected) in cases {
        let got = rule_at(FRICTION, new, &format!("{FRICTION_PATH}{member}"));
        assert_eq!(got, expected.replace("{p}", FRICTION_PATH), "{new}");
    }
}

/// As [`expect_friction_errors`], an error that holds the words given.
fn expect_friction_errors_holding(cases: &[(&str, &str, &str)]) {
    for (new, member, words) in cases {
        let got = rule_at(FRICTION, new, &format!("{FRICTION_PATH}{member}"));
        assert!(got.contains(words), "{new}: {got}");
    }
}

#[test]
fn bad_ranges_and_spreads() {
    expect_friction_errors(&[
        ("friction = { min = 0.8, max = 0.7 }", "", "{p} = { max = 0.7, min = 0.8 }: min 0.8 must be below max 0.7"),
        ("friction = { min = 0.7, max = 0.7 }", "", "{p} = { max = 0.7, min = 0.7 }: min = max = 0.7: a range of zero width; write the number plainly"),
        ("friction = { value = 0.7, sd = -0.05 }", ".sd", "{p}.sd = -0.05: must be > 0"),
        ("friction = { value = 0.7, sd = 0 }", ".sd", "{p}.sd = 0: must be > 0"),
        ("friction = { value = 0.7, plus_minus = 0 }", ".plus_minus", "{p}.plus_minus = 0: must be > 0"),
        ("friction = { min = 0.6, mode = 0.9, max = 0.8 }", ".mode", "{p}.mode = 0.9: must lie within min 0.6 and max 0.8"),
        ("friction = { value = 0.5, min = 0.6, max = 0.8 }", ".value", "{p}.value = 0.5: must lie within min 0.6 and max 0.8"),
        ("friction = { value = 0.5, sd = 0.1, min = 0.6 }", ".value", "{p}.value = 0.5: must lie within min 0.6 and max 2"),
        ("friction = { value = 0.7, sd = 0.05, plus_minus = 0.1 }", "", "{p} = { plus_minus = 0.1, sd = 0.05, value = 0.7 }: give sd (a normal) or plus_minus (a uniform, value ± plus_minus), not both"),
        ("friction = { value = 0.7, mode = 0.7 }", ".mode", "{p}.mode = 0.7: a mode needs min and max: a triangular is { min, mode, max }"),
    ]);
    expect_friction_errors_holding(&[
        ("friction = { sd = 0.05 }", ".value", "missing; required"),
        ("friction = { value = 0.7 }", "", "a value alone has no spread"),
        ("friction = { min = 0.6 }", ".max", "missing; required"),
        ("friction = {}", "", "an empty uncertainty"),
        (
            "friction = { value = 0.7, plus_minus = 0.1, min = 0.5 }",
            ".min",
            "plus_minus gives the range itself",
        ),
        (
            "friction = { value = 0.7, sd = 0.1, mode = 0.7 }",
            ".mode",
            "not to a normal with sd",
        ),
    ]);
}

#[test]
fn unknown_members_with_a_suggestion() {
    expect_friction_errors(&[
        (
            "friction = { value = 0.7, sigma = 0.05 }",
            ".sigma",
            "{p}.sigma: unknown key in an uncertainty; did you mean \"sd\"?",
        ),
        (
            "friction = { mean = 0.7, sd = 0.05 }",
            ".mean",
            "{p}.mean: unknown key in an uncertainty; did you mean \"value\"?",
        ),
        (
            "friction = { value = 0.7, plus_minis = 0.05 }",
            ".plus_minis",
            "{p}.plus_minis: unknown key in an uncertainty; did you mean \"plus_minus\"?",
        ),
        (
            "friction = { value = 0.7, colour = 1 }",
            ".colour",
            "{p}.colour: unknown key in an uncertainty; expected: value, sd, min, max, mode, plus_minus",
        ),
    ]);
}

#[test]
fn distributions_stay_within_the_fields_bounds() {
    expect_friction_errors(&[
        (
            "friction = { min = -0.1, max = 0.8 }",
            ".min",
            "{p}.min = -0.1: must be > 0 and ≤ 2: a distribution must stay within the field's bounds",
        ),
        // The nominal value keeps the rule of a plain value.
        (
            "friction = { value = 2.5, sd = 0.1 }",
            ".value",
            "{p}.value = 2.5: must be > 0 and ≤ 2",
        ),
    ]);
    expect_friction_errors_holding(&[
        // The exclusive bound itself is outside too.
        ("friction = { min = 0, max = 0.8 }", ".min", "must be > 0"),
        (
            "friction = { value = 0.7, sd = 0.1, max = 2.5 }",
            ".max",
            "must be > 0 and ≤ 2",
        ),
        (
            "friction = { min = 0.6, mode = 2.1, max = 0.8 }",
            ".mode",
            "must be > 0 and ≤ 2",
        ),
    ]);
    assert_eq!(
        rule_at(
            "braking = 0.2",
            "braking = { value = 0.9, plus_minus = 0.2 }",
            "vehicle[1].trajectory.braking.plus_minus"
        ),
        "vehicle[1].trajectory.braking.plus_minus = 0.2: value ± plus_minus spans 0.7 to 1.1, beyond the \
         field's bounds: must be ≥ 0 and ≤ 1"
    );
    assert_eq!(
        rule_at(
            "weight = 3000",
            "weight = { value = -3000, sd = 50 }",
            "vehicle[1].weight.value"
        ),
        "vehicle[1].weight.value = -3000: must be > 0"
    );
}

#[test]
fn members_of_the_wrong_dimension_or_type() {
    let p = "vehicle[1].separation_speed";
    let text = |spec: &str| {
        with(
            "separation_course = -52",
            &format!("separation_course = -52\nseparation_speed = {spec}"),
        )
    };
    let e = error_at(&text("{ min = \"30 kg\", max = \"40 mph\" }"), &format!("{p}.min"));
    assert_eq!(e.value, "\"30 kg\"");
    assert!(e.rule.contains("speed"), "{e}");
    let e = error_at(&text("{ value = 30, sd = \"2 ft\" }"), &format!("{p}.sd"));
    assert!(e.rule.contains("speed"), "{e}");
    let e = error_at(&text("{ value = true, sd = 2 }"), &format!("{p}.value"));
    assert!(e.rule.ends_with("found a boolean"), "{e}");
    let e = error_at(&text("{ value = [30], sd = 2 }"), &format!("{p}.value"));
    assert!(e.rule.ends_with("found an array"), "{e}");
    let e = error_at(&text("{ value = { value = 30 }, sd = 2 }"), &format!("{p}.value"));
    assert!(e.rule.ends_with("found a table"), "{e}");
    let e = error_at(&text("{ value = nan, sd = 2 }"), &format!("{p}.value"));
    assert_eq!(e.rule, "not a finite number");
    let e = error_at(
        &with("friction = 0.7", "friction = { value = \"fast\", sd = 0.1 }"),
        "vehicle[1].trajectory.friction.value",
    );
    assert_eq!(e.value, "\"fast\"");
}

#[test]
fn fields_without_a_target_are_named() {
    let supported = "(supported: weight or mass,";
    for (old, new, path) in [
        ("length = 180", "length = { value = 180, sd = 2 }", "vehicle[1].length"),
        (
            "stiffness = { A = 90, B = 40 }",
            "stiffness = { intercept = { value = 7.7, sd = 1 }, slope = 1.2 }",
            "vehicle[1].damage.stiffness.intercept",
        ),
        (
            "width = 72",
            "segments = [{ value = 14, sd = 1 }, 14, 14, 14, 16]",
            "vehicle[1].damage.segments[1]",
        ),
        (
            "vehicle_friction = 0.55",
            "rho_cap = { min = 0.2, max = 0.3 }",
            "options.rho_cap",
        ),
        (
            "face = \"right\"",
            "face = { value = \"right\", sd = 1 }",
            "vehicle[1].damage.face",
        ),
        ("name = \"Sedan\"", "name = { value = 1, sd = 1 }", "vehicle[1].name"),
        (
            "vehicle_friction = 0.55",
            "axial_simplification = { value = 1, sd = 1 }",
            "options.axial_simplification",
        ),
        (
            "yaw_radius = 49",
            "yaw_inertia = { value = 1555, sd = 50 }",
            "vehicle[1].yaw_inertia",
        ),
    ] {
        let e = error_at(&with(old, new), path);
        assert!(
            e.rule.starts_with("an uncertainty is not supported here: ") && e.rule.contains(supported),
            "{e}"
        );
        assert!(!e.value.is_empty(), "{e}");
    }
    // Scene coordinates.
    let scene = with(
        "separation_course = -52",
        "[vehicle.scene]\nimpact = { x = 0, y = 0, heading = 0 }\nrest = { x = { value = 40, sd = 1 }, y = -37.8 }",
    )
    .replace("spin_angle = 90\nspin_distance = 45\nfinal_distance = 9\n", "");
    let errors = field_errors(&scene);
    let e = errors
        .iter()
        .find(|e| e.path == "vehicle[1].scene.rest.x")
        .unwrap_or_else(|| panic!("{errors:?}"));
    assert!(e.rule.contains("scene coordinates are fixed"), "{e}");
}

#[test]
fn run_out_inputs_vary_only_on_one_flat_surface() {
    let text = with("friction = 0.7", "friction = { value = 0.7, sd = 0.05 }").replacen(
        "braking = 0.2",
        "braking = 0.2\ngrade = 0.05",
        1,
    );
    let e = error_at(&text, "vehicle[1].trajectory.friction");
    assert!(e.rule.contains("reduced with grade"), "{e}");
    let text = with("braking = 0.2", "braking = { value = 0.2, sd = 0.05 }").replacen(
        "friction = 0.7",
        "surfaces = [{ distance = 20, friction = 0.75 }, { friction = 0.4 }]",
        1,
    );
    let e = error_at(&text, "vehicle[1].trajectory.braking");
    assert!(e.rule.contains("reduced with surfaces"), "{e}");
    // Vehicle 2's run-out is unaffected by vehicle 1's grade.
    let text = with("friction = 0.75", "friction = { value = 0.75, sd = 0.05 }").replacen(
        "braking = 0.2",
        "braking = 0.2\ngrade = 0.05",
        1,
    );
    assert_eq!(only(&ok(&text)).target, Target::Friction(1));
}

#[test]
fn an_approach_course_beside_a_scene_heading_is_fixed() {
    // β_o = ν_o − ψ_o with ψ_o from the scene: varying ν_o alone would turn the heading.
    let text = with(
        "approach_course = 0",
        "approach_course = { value = 0, sd = 2 }\n\n[vehicle.scene]\nimpact = { x = 0, y = 0, heading = 0 }\n\
         separation = { x = 1, y = -1 }\nrest = { x = 40, y = -37.8, heading = 90 }",
    )
    .replace("approach_sideslip = 0\n", "")
    .replace("approach_yaw_rate = 0\nseparation_course = -52\n", "")
    .replace("spin_angle = 90\nspin_distance = 45\nfinal_distance = 9\n", "");
    let text = text.replacen("[vehicle.scene]", "approach_yaw_rate = 0\n\n[vehicle.scene]", 1);
    ok(&text.replace("{ value = 0, sd = 2 }", "0"));
    let e = error_at(&text, "vehicle[1].approach_course");
    assert!(e.rule.contains("scene gives the heading at impact"), "{e}");
}

#[test]
fn an_unknown_member_does_not_hide_the_other_rules() {
    errors_at(
        &with("friction = 0.7", "friction = { value = 0.7, sd = -0.05, colour = 3 }"),
        &[
            "vehicle[1].trajectory.friction.colour",
            "vehicle[1].trajectory.friction.sd",
        ],
    );
}

#[test]
fn every_error_of_a_file_together() {
    let text = with_in(
        &with("friction = 0.7", "friction = { min = 0.8, max = 0.7 }"),
        "weight = 3800",
        "weight = { value = 3800, sd = -1 }",
    );
    let errors = field_errors(&text);
    let paths: Vec<&str> = errors.iter().map(|e| e.path.as_str()).collect();
    assert!(paths.contains(&"vehicle[1].trajectory.friction"), "{paths:?}");
    assert!(paths.contains(&"vehicle[2].weight.sd"), "{paths:?}");
}

// -------------------------------------------------------------- template

#[test]
fn the_templates_commented_examples_parse() {
    // Every `# key = { ... }` line of the template's uncertainty block,
    // made active in place of its plain line, parses with an uncertainty.
    let lines: Vec<&str> = TEMPLATE.lines().collect();
    let examples: Vec<(usize, &str)> = lines
        .iter()
        .enumerate()
        .filter_map(|(i, l)| l.strip_prefix("# ").map(|b| (i, b)))
        .filter(|(_, b)| b.contains("= { value") || b.contains("= { min") || b.contains(", { value"))
        .collect();
    assert!(examples.len() >= 4, "{examples:?}");
    for (i, body) in examples {
        let key = body.split(" = ").next().unwrap();
        // The active line of the same key just above it.
        let active = (0..i)
            .rev()
            .find(|&j| lines[j].starts_with(&format!("{key} = ")))
            .unwrap_or_else(|| panic!("no active {key} above line {}", i + 1));
        let text: Vec<&str> = lines
            .iter()
            .enumerate()
            .map(|(j, l)| if j == active { body } else { *l })
            .collect();
        let c = ok(&text.join("\n"));
        assert_eq!(c.uncertain.len(), 1, "{body}");
    }
    assert!(ok(TEMPLATE).uncertain.is_empty());
}

// -------------------------------------------------------------- no panic

/// Where a random uncertainty table goes: (BASE line, key).
const SPOTS: &[(&str, &str)] = &[
    ("weight = 3000", "weight"),
    ("front_axle = 42", "front_axle"),
    ("approach_course = 0", "approach_course"),
    ("separation_course = -52", "separation_course"),
    ("spin_angle = 90", "spin_angle"),
    ("spin_distance = 45", "spin_distance"),
    ("friction = 0.7", "friction"),
    ("braking = 0.2", "braking"),
    ("width = 72", "width"),
    ("offset = 10", "offset"),
    ("pdof = 65", "pdof"),
    ("scrape = 0", "scrape"),
    ("length = 180", "length"),
    ("face = \"right\"", "face"),
    ("vehicle_friction = 0.55", "vehicle_friction"),
    ("vehicle_friction = 0.55", "restitution"),
    ("vehicle_friction = 0.55", "rho_cap"),
];

/// A member value a user might write, good and bad.
fn member_value() -> impl Strategy<Value = String> {
    prop_oneof![
        (-2.0f64..200.0).prop_map(|x| format!("{x}")),
        (-5i64..500).prop_map(|i| i.to_string()),
        any::<f64>().prop_map(|x| format!("{x:?}").replace("NaN", "nan")),
        Just("0".to_string()),
        Just("-inf".to_string()),
        Just("\"35 mph\"".to_string()),
        Just("\"2 ft\"".to_string()),
        Just("\"30 kg\"".to_string()),
        Just("\"12 in\"".to_string()),
        Just("\"3 o'clock\"".to_string()),
        Just("\"50 %\"".to_string()),
        Just("true".to_string()),
        Just("[1, 2]".to_string()),
        Just("{ value = 1 }".to_string()),
    ]
}

fn member_key() -> impl Strategy<Value = &'static str> {
    prop::sample::select(vec!["value", "sd", "min", "max", "mode", "plus_minus", "sigma", ""])
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

    #[test]
    fn random_uncertainty_tables_never_panic(
        spot in 0..SPOTS.len(),
        crush_point in prop::option::of(0usize..6),
        members in prop::collection::vec((member_key(), member_value()), 0..5),
    ) {
        let mut seen = Vec::new();
        let body: Vec<String> = members
            .iter()
            .filter(|(k, _)| {
                let fresh = !seen.contains(k);
                seen.push(*k);
                fresh
            })
            .map(|(k, v)| if k.is_empty() { format!("\"\" = {v}") } else { format!("{k} = {v}") })
            .collect();
        let table = format!("{{ {} }}", body.join(", "));
        let text = match crush_point {
            Some(k) => {
                let mut points: Vec<String> = ["2", "7", "12", "13", "9", "3"].iter().map(|s| s.to_string()).collect();
                points[k] = table.clone();
                with("crush = [2, 7, 12, 13, 9, 3]", &format!("crush = [{}]", points.join(", ")))
            }
            None => {
                let (line, key) = SPOTS[spot];
                with(line, &format!("{key} = {table}"))
            }
        };
        for format in [Format::Toml, Format::Json] {
            let input = match format {
                Format::Toml => text.clone(),
                Format::Json => match toml::from_str::<toml::Table>(&text) {
                    Ok(t) => match serde_json::to_string(&t) {
                        Ok(s) => s,
                        Err(_) => continue,
                    },
                    Err(_) => continue,
                },
            };
            match parse_case(&input, format) {
                Ok(case) => {
                    for u in &case.uncertain {
                        let (lo, hi) = u.distribution.bounds();
                        prop_assert!(lo < hi, "{u:?}");
                        prop_assert!(u.nominal.is_finite() && lo <= u.nominal && u.nominal <= hi, "{u:?}");
                        let sd = u.distribution.sd();
                        prop_assert!(sd > 0.0 && sd.is_finite(), "{u:?}");
                        let held = u.target.get(&case).unwrap();
                        prop_assert!((held - u.nominal).abs() <= 1e-9 * held.abs().max(1e-300), "{u:?}");
                        prop_assert_eq!(target_of(&u.path), Some(u.target));
                    }
                }
                Err(crash_case::CaseError::Invalid(errors)) => {
                    prop_assert!(!errors.is_empty());
                    prop_assert!(errors.iter().all(|e| !e.path.is_empty() && !e.rule.is_empty()));
                }
                Err(crash_case::CaseError::Syntax { .. }) => {}
                Err(other) => prop_assert!(false, "{other}"),
            }
        }
    }
}
