//! `[vehicle.scene]`, friction along the run-out (`surfaces`, `grade`,
//! `wheels`) and the special vehicles (`stopped`, `barrier`): reduced inputs
//! from scene data give the same case as the same inputs given directly,
//! hand-worked values, and every broken rule named by its path.

mod common;

use approx::assert_relative_eq;
use common::{assert_same_case, error_at, errors_at, field_errors, ok};
use crash_core::case::Case;
use crash_core::reconstruct::reconstruct;
use crash_core::units::{DEGREE, FOOT, G, INCH};

/// A metric case: vehicle 1 from `v1` (its keys after the body, then its
/// tables), vehicle 2 with reduced inputs.
fn metric(v1: &str) -> String {
    format!(
        r#"
title = "scene"
units = "metric"

[[vehicle]]
name = "Car"
mass = 1400
front_axle = 1.0
rear_axle = 1.5
yaw_radius = 1.2
{v1}

[[vehicle]]
name = "Van"
mass = 1900
front_axle = 1.2
rear_axle = 1.6
yaw_radius = 1.35
approach_course = 90
separation_course = 60

[vehicle.trajectory]
spin_angle = 100
spin_distance = 8
final_distance = 2
friction = 0.75
braking = 0.3
"#
    )
}

/// The same case in US units.
fn us(v1: &str) -> String {
    metric(v1).replace("units = \"metric\"", "units = \"us\"")
}

/// `x` in SI as a string the case reads exactly: "0.9272952180016122 rad".
fn rad(x: f64) -> String {
    format!("\"{x:?} rad\"")
}
fn metres(x: f64) -> String {
    format!("\"{x:?} m\"")
}

/// The values a derived input of vehicle `i` was given, by its quantity's start.
fn derived(case: &Case, i: usize, quantity: &str) -> (f64, String) {
    let d = case
        .derived
        .iter()
        .find(|d| d.vehicle == Some(i) && d.quantity.starts_with(quantity))
        .unwrap_or_else(|| panic!("no derived {quantity} in {:#?}", case.derived));
    (d.value, d.source.clone())
}

const SCENE: &str = include_str!("fixtures/scene-intersection.toml");

#[test]
fn scene_gives_exactly_the_case_of_the_same_inputs_given_directly() {
    // Hand: approach (−10, 0) → impact (0, 0): ν_o = 0, β_o = 0 − 0 = 0;
    // separation = impact; end of rotation (6, 8): ν_s = atan2(8, 6) =
    // 53.130 102°, s_s = 10 m, ψ_s = 120° − 0° = 120°; rest (6, 20): s_f = 12 m.
    let scene = ok(&metric(SCENE));
    let direct = ok(&metric(&format!(
        r#"approach_course = 0
separation_course = {}

[vehicle.trajectory]
spin_angle = 120
spin_distance = 10
final_distance = 12
friction = 0.7
braking = 0.4
"#,
        rad(8f64.atan2(6.0))
    )));
    assert_eq!(scene.vehicles, direct.vehicles);
    assert_eq!(reconstruct(&scene), reconstruct(&direct));
    assert_relative_eq!(
        scene.vehicles[0].separation_course.unwrap() / DEGREE,
        53.130_102_354,
        max_relative = 1e-10
    );
    // Each reduced value is listed with its source; none for vehicle 2.
    let (nu, source) = derived(&scene, 0, "ν_s");
    assert_relative_eq!(nu, 8f64.atan2(6.0));
    assert_eq!(
        source,
        "direction from the separation position (0, 0) m to the end-of-rotation position (6, 8) m"
    );
    assert_eq!(
        derived(&scene, 0, "ψ_s").1,
        "end-of-rotation heading 120° − separation heading (the impact heading) 0° (signed, full turns kept)"
    );
    for q in ["ν_o", "β_o", "s_s", "s_f"] {
        derived(&scene, 0, q);
    }
    assert!(scene.derived.iter().all(|d| d.vehicle == Some(0)));
    assert!(direct.derived.is_empty());
}

#[test]
fn us_scene_in_feet_gives_the_same_case_as_typed_inputs() {
    // The same geometry in ft: s_s = 10 ft, s_f = 12 ft (to 1e-12).
    let scene = ok(&us(SCENE));
    let direct = ok(&us(&format!(
        "approach_course = 0\nseparation_course = {}\n\n[vehicle.trajectory]\nspin_angle = 120\nspin_distance = 10\nfinal_distance = 12\nfriction = 0.7\nbraking = 0.4\n",
        rad(8f64.atan2(6.0))
    )));
    let mut a = scene.clone();
    a.derived.clear();
    assert_same_case(&a, &direct, 1e-12);
    let t = scene.vehicles[0].trajectory.as_ref().unwrap();
    assert_relative_eq!(t.spin_distance, 10.0 * FOOT, max_relative = 1e-12);
    assert_relative_eq!(t.final_distance, 12.0 * FOOT, max_relative = 1e-12);
}

/// Vehicle 1 approaching on course 0 with the `[vehicle.scene]` lines
/// `scene`, its run-out at friction 0.7.
fn surveyed(scene: &str) -> Case {
    ok(&metric(&format!(
        "approach_course = 0\n[vehicle.scene]\n{scene}[vehicle.trajectory]\nfriction = 0.7\n"
    )))
}

#[test]
fn curved_path_full_turns_and_negative_rotation() {
    // (0, 0) → (3, 4) → (3, 10) → rest (11, 16) m: s_s = 5 + 6 + 10 = 21 m;
    // heading 0 → 410 (full turns kept): ψ_s = 410°; ν_s to (3, 4).
    let c = surveyed(
        r#"impact = { x = 0, y = 0, heading = 0 }
path = [[3, 4], [3, 10]]
rest = { x = 11, y = 16, heading = 410 }
"#,
    );
    let v = &c.vehicles[0];
    let t = v.trajectory.as_ref().unwrap();
    assert_relative_eq!(t.spin_distance, 21.0, max_relative = 1e-15);
    assert_relative_eq!(t.spin_angle / DEGREE, 410.0, max_relative = 1e-12);
    assert_relative_eq!(t.final_distance, 0.0);
    assert_relative_eq!(v.separation_course.unwrap(), 4f64.atan2(3.0), max_relative = 1e-15);
    assert!(derived(&c, 0, "s_s").1.ends_with("through 2 path points"));
    // The same path as tables, rotating anticlockwise: 30° → −100°, ψ_s = −130°;
    // the end of rotation at the second path point: s_s = 11 m, s_f = 10 m.
    let c = surveyed(
        r#"impact = { x = 0, y = 0, heading = 30 }
path = [{ x = 3, y = 4 }, { x = 3, y = 10 }]
end_of_rotation = { x = 3, y = 10, heading = -100 }
rest = { x = 11, y = 16, heading = -100 }
"#,
    );
    let t = c.vehicles[0].trajectory.as_ref().unwrap();
    assert_relative_eq!(t.spin_angle / DEGREE, -130.0, max_relative = 1e-12);
    assert_relative_eq!(t.spin_distance, 11.0, max_relative = 1e-15);
    assert_relative_eq!(t.final_distance, 10.0, max_relative = 1e-15);
    // Sideslip: course 0, heading 30: β_o = −30°.
    assert_relative_eq!(c.vehicles[0].approach_sideslip / DEGREE, -30.0, max_relative = 1e-12);
}

#[test]
fn separation_apart_from_impact() {
    // Separation at (1, 1) with heading 10° (impact heading 0): ν_s from (1, 1)
    // to rest (1, 11) is 90°, s_s = 10 m, ψ_s = 100° − 10° = 90°.
    let c = surveyed(
        r#"impact = { x = 0, y = 0, heading = 0 }
separation = { x = 1, y = 1, heading = 10 }
rest = { x = 1, y = 11, heading = 100 }
"#,
    );
    let v = &c.vehicles[0];
    let t = v.trajectory.as_ref().unwrap();
    assert_relative_eq!(v.separation_course.unwrap(), 90.0 * DEGREE, max_relative = 1e-15);
    assert_relative_eq!(t.spin_angle / DEGREE, 90.0, max_relative = 1e-12);
    assert_relative_eq!(t.spin_distance, 10.0, max_relative = 1e-15);
    assert_relative_eq!(v.approach_sideslip, 0.0);
}

#[test]
fn scene_without_a_trajectory_gives_the_courses_only() {
    let c = ok(&metric(
        "separation_speed = 20\n[vehicle.scene]\napproach = { x = 0, y = 10 }\nimpact = { x = 0, y = 0, heading = -80 }\nrest = { x = 3, y = -4, heading = 0 }\n",
    ));
    let v = &c.vehicles[0];
    assert!(v.trajectory.is_none());
    assert_relative_eq!(v.approach_course, -90.0 * DEGREE, max_relative = 1e-15);
    assert_relative_eq!(v.approach_sideslip / DEGREE, -10.0, max_relative = 1e-12);
    assert_relative_eq!(v.separation_course.unwrap(), (-4f64).atan2(3.0), max_relative = 1e-15);
    assert!(!c.derived.iter().any(|d| d.quantity.starts_with("s_s")));
}

#[test]
fn example_scene_intersection_reproduces_intersection() {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/");
    let read = |f: &str| std::fs::read_to_string(format!("{root}{f}")).unwrap();
    let scene = ok(&read("scene-intersection.toml"));
    let reduced = ok(&read("intersection.toml"));
    // Within what the file's comment says: 0.2° and 0.05 ft.
    for (s, r) in scene.vehicles.iter().zip(&reduced.vehicles) {
        let (ts, tr) = (s.trajectory.as_ref().unwrap(), r.trajectory.as_ref().unwrap());
        assert!((s.separation_course.unwrap() - r.separation_course.unwrap()).abs() < 0.2 * DEGREE);
        assert!((ts.spin_angle - tr.spin_angle).abs() < 1e-9);
        assert!((ts.spin_distance - tr.spin_distance).abs() < 0.05 * FOOT);
        assert!((ts.final_distance - tr.final_distance).abs() < 0.05 * FOOT);
        assert_relative_eq!(s.approach_course, r.approach_course, epsilon = 1e-12);
        assert_relative_eq!(s.approach_sideslip, r.approach_sideslip, epsilon = 1e-12);
    }
    // The reconstruction agrees to within 1 %.
    let (a, b) = (reconstruct(&scene), reconstruct(&reduced));
    for (x, y) in a.site.vehicles.iter().zip(&b.site.vehicles) {
        assert_relative_eq!(x.impact_speed.unwrap(), y.impact_speed.unwrap(), max_relative = 0.01);
        assert_relative_eq!(x.delta_v.unwrap(), y.delta_v.unwrap(), max_relative = 0.01);
    }
    // The run-out example parses and its derived inputs are listed.
    let runout = ok(&read("scene-runout.toml"));
    for q in ["μ", "θ", "D_f", "γ"] {
        derived(&runout, 0, q);
    }
}

#[test]
fn json_scene() {
    let toml_case = ok(&metric(SCENE));
    let value: toml::Value = toml::from_str(&metric(SCENE)).unwrap();
    let json = serde_json::to_string(&value).unwrap();
    let json_case = crash_case::parse_case(&json, crash_case::Format::Json).unwrap();
    assert_eq!(toml_case, json_case);
}

// ------------------------------------------------------------ conflicts

#[test]
fn a_key_the_scene_also_gives_is_an_error_naming_both() {
    let with = |key: &str| metric(&format!("{key}\n{SCENE}"));
    assert_eq!(
        error_at(&with("separation_course = 50"), "vehicle[1].separation_course").to_string(),
        "vehicle[1].separation_course = 50: given twice: vehicle[1].scene gives it too (53.1301 deg); give one of the two"
    );
    assert_eq!(
        error_at(&with("approach_course = 0"), "vehicle[1].approach_course").to_string(),
        "vehicle[1].approach_course = 0: given twice: vehicle[1].scene.approach gives it too (0 deg); give one of the two"
    );
    assert!(error_at(&with("approach_sideslip = 2"), "vehicle[1].approach_sideslip")
        .rule
        .starts_with("given twice: vehicle[1].scene gives it too"));
    let text = metric(SCENE).replace("friction = 0.7\n", "friction = 0.7\nspin_angle = 120\n");
    assert!(error_at(&text, "vehicle[1].trajectory.spin_angle")
        .rule
        .starts_with("given twice: vehicle[1].scene gives it too (120 deg)"));
}

#[test]
fn approach_course_is_required_without_an_approach_point() {
    let text = metric(SCENE).replace("approach = { x = -10, y = 0 }\n", "");
    assert_eq!(
        error_at(&text, "vehicle[1].approach_course").to_string(),
        "vehicle[1].approach_course: missing; required (direction of travel at impact, deg; or give vehicle[1].scene.approach, a point before impact)"
    );
}

// ------------------------------------------------------------ scene rules

/// The error at `path` after replacing `from` by `to` in [`SCENE`].
fn scene_error(from: &str, to: &str, path: &str) -> String {
    assert!(SCENE.contains(from), "{from}");
    error_at(&metric(&SCENE.replace(from, to)), path).to_string()
}

#[test]
fn spin_without_travel() {
    // The rest at the separation position, the heading changed, no path.
    assert_eq!(
        scene_error(
            "end_of_rotation = { x = 6, y = 8, heading = 120 }\nrest = { x = 6, y = 20 }",
            "rest = { x = 0, y = 0, heading = 90 }",
            "vehicle[1].scene.rest"
        ),
        "vehicle[1].scene.rest = { heading = 90, x = 0, y = 0 }: the rest position equals the separation position, yet the heading changes by 90 deg: a spin needs travel (spin distance 0); give the path, or correct the positions"
    );
    // An end of rotation at the separation position with a heading change.
    assert!(
        scene_error("x = 6, y = 8,", "x = 0, y = 0,", "vehicle[1].scene.end_of_rotation")
            .contains("does not move meanwhile (spin distance 0)")
    );
}

#[test]
fn end_of_rotation_must_lie_on_the_path() {
    let text = metric(&SCENE.replace("end_of_rotation", "path = [[0, 10]]\nend_of_rotation"));
    // Path (0,0) → (0,10) → (6,20): (6, 8) is 6 m off it (tolerance 1 % of 21.66 m).
    let e = error_at(&text, "vehicle[1].scene.end_of_rotation");
    assert!(e.rule.starts_with("must lie on the path from separation through the path points to rest (within 1 % of its length, 0.2166 m); it is 6 m off"), "{e}");
}

#[test]
fn rest_heading_after_the_end_of_rotation() {
    let e = scene_error(
        "rest = { x = 6, y = 20 }",
        "rest = { x = 6, y = 20, heading = 130 }",
        "vehicle[1].scene.rest.heading",
    );
    assert_eq!(e, "vehicle[1].scene.rest.heading = 130: differs from end_of_rotation.heading by 10 deg: the vehicle does not rotate after the end of rotation (tolerance 1 deg, full turns ignored); leave it out to take the end-of-rotation heading");
    // A full turn more is the same heading.
    ok(&metric(&SCENE.replace(
        "rest = { x = 6, y = 20 }",
        "rest = { x = 6, y = 20, heading = 480 }",
    )));
}

#[test]
fn scene_shapes_and_keys() {
    // (replace, with, the path of the error, its message)
    for (from, to, path, message) in [
        (
            "approach = { x = -10, y = 0 }",
            "approach = { x = 0, y = 0 }",
            "vehicle[1].scene.approach",
            "vehicle[1].scene.approach = { x = 0, y = 0 }: equals the impact position: no approach direction; give a point before impact, or approach_course",
        ),
        (
            "end_of_rotation",
            "end_of_rotaton",
            "vehicle[1].scene.end_of_rotaton",
            "vehicle[1].scene.end_of_rotaton: unknown key; did you mean \"end_of_rotation\"?",
        ),
        (
            "y = 0, heading = 0",
            "y = 0, headng = 0",
            "vehicle[1].scene.impact.headng",
            "vehicle[1].scene.impact.headng: unknown key; did you mean \"heading\"?",
        ),
        (
            "impact = { x = 0, y = 0, heading = 0 }\n",
            "",
            "vehicle[1].scene.impact",
            "vehicle[1].scene.impact: missing; required (mass-centre position and heading at impact, { x, y, heading } in m and deg)",
        ),
        (
            "x = -10, y = 0",
            "x = -10, y = 0, heading = 0",
            "vehicle[1].scene.approach.heading",
            "vehicle[1].scene.approach.heading: unknown key here; it belongs in impact, separation, end_of_rotation or rest (the approach point has no heading)",
        ),
        (
            "rest = { x = 6, y = 20 }",
            "rest = { x = 6, y = 20 }\npath = [[1, 2, 3]]",
            "vehicle[1].scene.path[1]",
            "vehicle[1].scene.path[1] = [1, 2, 3]: a path point is [x, y]: 2 coordinates, found 3",
        ),
        (
            "rest = { x = 6, y = 20 }",
            "rest = { x = 6, y = 20 }\npath = [[1, \"2 furlongs\"]]",
            "vehicle[1].scene.path[1][2]",
            "vehicle[1].scene.path[1][2] = \"2 furlongs\": unknown unit \"furlongs\"; expected a length (in, ft, m, cm, mm)",
        ),
        (
            "rest = { x = 6, y = 20 }",
            "rest = { x = 6, y = 20 }\npath = [5]",
            "vehicle[1].scene.path[1]",
            "vehicle[1].scene.path[1] = 5: expected a point [x, y] or { x, y }, found an integer",
        ),
    ] {
        assert_eq!(scene_error(from, to, path), message, "{from:?} → {to:?}");
    }
    // The rest heading is required without an end of rotation.
    assert!(scene_error(
        "end_of_rotation = { x = 6, y = 8, heading = 120 }\n",
        "",
        "vehicle[1].scene.rest.heading"
    )
    .contains("missing; required"));
    // A scene key in the vehicle table says where it belongs.
    let text = metric(&format!("path = [[1, 2]]\n{SCENE}"));
    assert_eq!(
        error_at(&text, "vehicle[1].path").to_string(),
        "vehicle[1].path: unknown key here; it belongs in [vehicle.scene]"
    );
    // Quantities with units work in positions.
    ok(&metric(&SCENE.replace("x = 6, y = 8,", "x = \"600 cm\", y = \"8 m\",")));
}

// ------------------------------------------------------------ friction along the run-out

const DIRECT: &str = "approach_course = 0\nseparation_course = 30\n";

/// A vehicle-1 trajectory with `extra` lines, over a 20 m spin and 5 m final translation.
fn run_out(extra: &str) -> String {
    metric(&format!(
        "{DIRECT}[vehicle.trajectory]\nspin_angle = 90\nspin_distance = 20\nfinal_distance = 5\n{extra}\n"
    ))
}

#[test]
fn a_single_surface_equals_the_plain_friction() {
    let plain = ok(&run_out("friction = 0.75\nbraking = 0.3"));
    let one = ok(&run_out("surfaces = [{ friction = 0.75 }]\nbraking = 0.3"));
    let covering = ok(&run_out(
        "surfaces = [{ distance = 25, friction = 0.75 }]\nbraking = 0.3",
    ));
    assert_eq!(plain.vehicles, one.vehicles);
    assert_eq!(plain.vehicles, covering.vehicles);
    assert_eq!(reconstruct(&plain), reconstruct(&one));
}

#[test]
fn two_surfaces_by_hand() {
    // Spin 20 m: 12 m at 0.8, 8 m at 0.5: μ = (9.6 + 4) / 20 = 0.68;
    // final 5 m at 0.5 with θ = 0.3: D_f = 0.15 (≠ θμ = 0.204),
    // U_f² = 2 g × 0.15 × 5 = 14.709 975, U_f = 3.835 358 m/s.
    let c = ok(&run_out(
        "surfaces = [{ distance = 12, friction = 0.8 }, { friction = 0.5 }]\nbraking = 0.3",
    ));
    let t = c.vehicles[0].trajectory.as_ref().unwrap();
    assert_relative_eq!(t.friction, 0.68, max_relative = 1e-14);
    assert_relative_eq!(t.braking, 0.3);
    assert_relative_eq!(t.final_drag.unwrap(), 0.15, max_relative = 1e-14);
    let r = reconstruct(&c);
    let u_f = r.separation[0].runout.unwrap().post_spin_speed;
    assert_relative_eq!(u_f * u_f, 2.0 * G * 0.15 * 5.0, max_relative = 1e-12);
    assert_relative_eq!(u_f, 3.835_358, max_relative = 1e-6);
    assert!(derived(&c, 0, "μ").1.contains("12 m at μ 0.8, 8 m at μ 0.5"));
    // Pure slide (no rotation) over 20 m at 0.8 then 15 m at 0.4, θ = 1:
    // U² = 2 g (16 + 6) = 431.4926, U = 20.772 40 m/s.
    let c = ok(&metric(&format!(
        "{DIRECT}[vehicle.trajectory]\nspin_distance = 35\nsurfaces = [{{ distance = 20, friction = 0.8 }}, {{ distance = 15, friction = 0.4 }}]\n"
    )));
    let u = reconstruct(&c).separation[0].runout.unwrap().separation_speed;
    assert_relative_eq!(u * u, 2.0 * G * 22.0, max_relative = 1e-12);
    assert_relative_eq!(u, 20.772_40, max_relative = 1e-6);
}

#[test]
fn grade_by_hand() {
    // μ 0.7 on +5 %: cos γ = 0.998 752 34, sin γ = 0.049 937 62.
    // The spin takes μ = 0.7 cos γ + sin γ = 0.749 064 25; the final
    // translation D_f = 0.3 × 0.7 × cos γ + sin γ = 0.259 675 61.
    let c = ok(&run_out("friction = 0.7\nbraking = 0.3\ngrade = 0.05"));
    let t = c.vehicles[0].trajectory.as_ref().unwrap();
    assert_relative_eq!(t.friction, 0.749_064_25, max_relative = 1e-8);
    assert_relative_eq!(t.final_drag.unwrap(), 0.259_675_61, max_relative = 1e-8);
    assert_relative_eq!(derived(&c, 0, "γ").0, 0.05f64.atan(), max_relative = 1e-15);
    // A pure slide with θ = 0.5 on −5 % over 20 m is exact:
    // U² = 2 g (0.5 × 0.7 × 0.998 752 34 − 0.049 937 62) × 20 = 2 g × 5.992 514
    // = 117.532 98, U = 10.841 26 m/s.
    let c = ok(&metric(&format!(
        "{DIRECT}[vehicle.trajectory]\nspin_distance = 20\nfriction = 0.7\nbraking = 0.5\ngrade = \"-5 %\"\n"
    )));
    let u = reconstruct(&c).separation[0].runout.unwrap().separation_speed;
    assert_relative_eq!(u * u, 117.532_98, max_relative = 1e-7);
    assert_relative_eq!(u, 10.841_26, max_relative = 1e-6);
    assert!(derived(&c, 0, "μ").1.starts_with("no rotation"));
    // Per-surface grades: the second surface is level.
    let c = ok(&run_out(
        "surfaces = [{ distance = 20, friction = 0.7, grade = 0.05 }, { friction = 0.7, grade = 0 }]\nbraking = 0.3",
    ));
    let t = c.vehicles[0].trajectory.as_ref().unwrap();
    assert_relative_eq!(t.friction, 0.749_064_25, max_relative = 1e-8);
    assert_relative_eq!(t.final_drag.unwrap(), 0.21, max_relative = 1e-14);
}

#[test]
fn braking_fraction_from_the_wheels_by_hand() {
    // a = 40 in, b = 60 in (given in m here: 1.016, 1.524): front 60 %, rear 40 %.
    let theta = |wheels: &str| {
        let text = metric(&format!(
            "{DIRECT}[vehicle.trajectory]\nspin_angle = 90\nspin_distance = 20\nfriction = 0.75\nwheels = {wheels}\n"
        ))
        .replacen(
            "front_axle = 1.0\nrear_axle = 1.5",
            "front_axle = \"40 in\"\nrear_axle = \"60 in\"",
            1,
        );
        let c = ok(&text);
        c.vehicles[0].trajectory.as_ref().unwrap().braking
    };
    let all = |s: &str| format!("{{ front_left = {s}, front_right = {s}, rear_left = {s}, rear_right = {s} }}");
    assert_relative_eq!(theta(&all("\"locked\"")), 1.0, max_relative = 1e-15);
    assert_relative_eq!(
        theta("{ front_left = \"locked\", front_right = \"locked\", rear_left = 0, rear_right = 0 }"),
        0.6,
        max_relative = 1e-15
    );
    // Fronts locked, rears rolling: 0.6 + 0.4 × 0.015 / 0.75 = 0.608.
    assert_relative_eq!(
        theta(
            "{ front_left = \"locked\", front_right = \"Locked\", rear_left = \"rolling\", rear_right = \"rolling\" }"
        ),
        0.608,
        max_relative = 1e-14
    );
    // One front locked, one rear half, two rolling: 0.3 + 0.1 + 0.5 × 0.02 = 0.41.
    assert_relative_eq!(
        theta("{ front_left = \"locked\", front_right = \"rolling\", rear_left = \"50 %\", rear_right = \"rolling\" }"),
        0.41,
        max_relative = 1e-14
    );
    // All rolling with rolling_resistance 0.0225: 0.0225 / 0.75 = 0.03.
    let c = ok(&metric(&format!(
        "{DIRECT}[vehicle.trajectory]\nspin_angle = 90\nspin_distance = 20\nfriction = 0.75\nrolling_resistance = 0.0225\nwheels = {}\n",
        all("\"rolling\"")
    )));
    assert_relative_eq!(
        c.vehicles[0].trajectory.as_ref().unwrap().braking,
        0.03,
        max_relative = 1e-14
    );
    assert!(derived(&c, 0, "θ").1.contains("rolling 1 × 0.0225 / μ 0.75"));
    let _ = INCH;
}

#[test]
fn friction_rules() {
    let path = "vehicle[1].trajectory";
    let e = |extra: &str, at: &str| error_at(&run_out(extra), &format!("{path}.{at}")).to_string();
    assert_eq!(
        e(
            "surfaces = [{ distance = 0, friction = 0.7 }, { friction = 0.5 }]",
            "surfaces[1].distance"
        ),
        "vehicle[1].trajectory.surfaces[1].distance = 0: must be > 0"
    );
    assert_eq!(
        e(
            "surfaces = [{ distance = 10, friction = -0.7 }, { friction = 0.5 }]",
            "surfaces[1].friction"
        ),
        "vehicle[1].trajectory.surfaces[1].friction = -0.7: must be > 0 and ≤ 2"
    );
    assert_eq!(
        e("surfaces = [{ friction = 0.7 }, { friction = 0.5 }]", "surfaces[1].distance"),
        "vehicle[1].trajectory.surfaces[1].distance: missing; required (length of this surface along the path; only the last may run on to rest, m)"
    );
    assert_eq!(
        e("surfaces = [{ distance = 10, friction = 0.7 }, { distance = 5, friction = 0.5 }]", "surfaces[2].distance"),
        "vehicle[1].trajectory.surfaces[2].distance = 5: the surfaces cover 15 m of the 25 m run-out (spin 20 m + final 5 m); leave out the last distance to run it on to rest"
    );
    assert_eq!(
        e("surfaces = []", "surfaces"),
        "vehicle[1].trajectory.surfaces = []: needs at least one surface { distance, friction }"
    );
    assert_eq!(
        e("friction = 0.7\nsurfaces = [{ friction = 0.5 }]", "surfaces"),
        "vehicle[1].trajectory.surfaces = [{ friction = 0.5 }]: give friction (one surface) or surfaces, not both"
    );
    assert_eq!(
        e("surfaces = [{ friction = 0.5, distanse = 3 }]", "surfaces[1].distanse"),
        "vehicle[1].trajectory.surfaces[1].distanse: unknown key; did you mean \"distance\"?"
    );
    assert_eq!(
        e("friction = 0.7\ngrade = 1.5", "grade"),
        "vehicle[1].trajectory.grade = 1.5: must be ≥ -1 and ≤ 1"
    );
    // Downhill steeper than the friction over the spin.
    assert!(e("friction = 0.3\ngrade = -0.5", "grade").contains("could not slow down"));
    // Rolling to rest down a grade is impossible.
    let rolling =
        "{ front_left = \"rolling\", front_right = \"rolling\", rear_left = \"rolling\", rear_right = \"rolling\" }";
    assert!(
        e(&format!("friction = 0.7\ngrade = -0.05\nwheels = {rolling}"), "grade")
            .contains("could not have come to rest")
    );
}

#[test]
fn wheel_rules() {
    let e = |wheels: &str, at: &str| {
        let text = run_out(&format!("friction = 0.7\nwheels = {wheels}"));
        error_at(&text, &format!("vehicle[1].trajectory.wheels{at}")).to_string()
    };
    let w = |fl: &str| {
        format!("{{ front_left = {fl}, front_right = \"locked\", rear_left = \"locked\", rear_right = \"locked\" }}")
    };
    // (wheels, the key of the error, its message)
    for (wheels, at, message) in [
        (
            w("\"jammed\""),
            ".front_left",
            "vehicle[1].trajectory.wheels.front_left = \"jammed\": expected \"locked\", \"rolling\", or a braking fraction from 0 to 1",
        ),
        (
            w("\"lockd\""),
            ".front_left",
            "vehicle[1].trajectory.wheels.front_left = \"lockd\": expected \"locked\", \"rolling\", or a braking fraction from 0 to 1; did you mean \"locked\"?",
        ),
        (
            w("1.5"),
            ".front_left",
            "vehicle[1].trajectory.wheels.front_left = 1.5: must be ≥ 0 and ≤ 1",
        ),
        (
            w("true"),
            ".front_left",
            "vehicle[1].trajectory.wheels.front_left = true: expected \"locked\", \"rolling\", or a braking fraction from 0 to 1; found a boolean",
        ),
        (
            "{ front_left = \"locked\", front_right = \"locked\", rear_left = \"locked\" }".to_string(),
            ".rear_right",
            "vehicle[1].trajectory.wheels.rear_right: missing; required (\"locked\", \"rolling\", or a braking fraction 0-1)",
        ),
        (
            "{ front_lef = \"locked\" }".to_string(),
            ".front_lef",
            "vehicle[1].trajectory.wheels.front_lef: unknown key; did you mean \"front_left\"?",
        ),
    ] {
        assert_eq!(e(&wheels, at), message, "{wheels}");
    }
    let both = run_out(&format!("friction = 0.7\nbraking = 0.3\nwheels = {}", w("\"locked\"")));
    assert_eq!(
        error_at(&both, "vehicle[1].trajectory.wheels").rule,
        "give braking or wheels, not both"
    );
    let alone = run_out("friction = 0.7\nrolling_resistance = 0.01");
    assert!(error_at(&alone, "vehicle[1].trajectory.rolling_resistance")
        .rule
        .starts_with("is used only with wheels"));
}

// ------------------------------------------------------------ special vehicles

const BARRIER: &str = include_str!("fixtures/barrier-scene.toml");

#[test]
fn a_barrier_needs_only_a_name() {
    let c = ok(BARRIER);
    let w = &c.vehicles[1];
    assert!(w.fixed && !w.stopped);
    assert_eq!(w.name, "Wall");
    for x in [
        w.body.mass,
        w.body.front_axle,
        w.body.rear_axle,
        w.body.yaw_radius,
        w.body.length,
        w.body.width,
        w.approach_course,
    ] {
        assert_relative_eq!(x, 0.0);
    }
    assert!(w.trajectory.is_none() && w.damage.is_none() && w.separation_course.is_none());
    // Its face direction and size may be given.
    let c = ok(&format!("{BARRIER}approach_course = 180\nwidth = 10\n"));
    assert_relative_eq!(c.vehicles[1].approach_course, 180.0 * DEGREE, max_relative = 1e-15);
    assert_relative_eq!(c.vehicles[1].body.width, 10.0);
    // barrier = false is an ordinary vehicle, with its required keys.
    let errors = field_errors(&BARRIER.replace("barrier = true", "barrier = false"));
    assert!(errors.iter().any(|e| e.path == "vehicle[2].front_axle"));
}

#[test]
fn a_barrier_cannot_move_or_crush() {
    for (extra, key) in [
        ("stopped = true\n", "stopped"),
        ("separation_speed = 0\n", "separation_speed"),
        (
            "[vehicle.trajectory]\nspin_distance = 1\nfriction = 0.7\n",
            "trajectory",
        ),
        (
            "[vehicle.damage]\nface = \"front\"\ncrush = [1, 1]\nwidth = 1\nstiffness = { A = 1, B = 1 }\n",
            "damage",
        ),
        ("[vehicle.scene]\nimpact = { x = 0, y = 0, heading = 0 }\n", "scene"),
    ] {
        let e = error_at(&format!("{BARRIER}{extra}"), &format!("vehicle[2].{key}"));
        assert!(e.rule.starts_with("not for a barrier (barrier = true)"), "{e}");
    }
    assert_eq!(
        error_at(&BARRIER.replace("barrier = true", "barrier = 1"), "vehicle[2].barrier").to_string(),
        "vehicle[2].barrier = 1: expected true or false, found an integer"
    );
}

#[test]
fn only_one_vehicle_may_be_a_barrier() {
    let text = BARRIER.replacen(
        "name = \"Car\"\nmass = 1400",
        "name = \"Car\"\nbarrier = true\nmass = 1400",
        1,
    );
    let text = text.replace("front_axle = 1.0\nrear_axle = 1.5\nyaw_radius = 1.2\napproach_course = 0\nseparation_speed = 0\nseparation_course = 0\n", "");
    assert_eq!(
        error_at(&text, "vehicle[2].barrier").to_string(),
        "vehicle[2].barrier = true: only one of the two may be a barrier; vehicle[1] is one already"
    );
}

#[test]
fn a_stopped_vehicle() {
    let c = ok(&metric("stopped = true\napproach_course = 0\nseparation_course = 30\n"));
    assert!(c.vehicles[0].stopped && !c.vehicles[0].fixed);
    assert!(!c.vehicles[1].stopped);
    // With a scene its course is its heading at impact.
    let c = ok(&metric(
        "stopped = true\n[vehicle.scene]\nimpact = { x = 0, y = 0, heading = 30 }\nrest = { x = 0, y = 5, heading = 30 }\n",
    ));
    assert_relative_eq!(c.vehicles[0].approach_course, 30.0 * DEGREE, max_relative = 1e-15);
    assert_relative_eq!(c.vehicles[0].approach_sideslip, 0.0);
    assert_eq!(derived(&c, 0, "ν_o").1, "stopped: its heading at impact");
    // It has no approach path.
    let text = metric(
        "stopped = true\n[vehicle.scene]\napproach = { x = -5, y = 0 }\nimpact = { x = 0, y = 0, heading = 30 }\nrest = { x = 0, y = 5, heading = 30 }\n",
    );
    assert!(error_at(&text, "vehicle[1].scene.approach")
        .rule
        .starts_with("a stopped vehicle (stopped = true) has no approach path"));
    // Without a scene approach_course stays required.
    assert!(field_errors(&metric("stopped = true\n"))
        .iter()
        .any(|e| e.path == "vehicle[1].approach_course"));
}

#[test]
fn every_scene_error_of_a_file_is_reported() {
    // Three broken rules at once: all three reported, no cascade.
    let text = metric(
        r#"separation_course = 10
[vehicle.scene]
approach = { x = 0, y = 0 }
impact = { x = 0, y = 0, heading = 0 }
rest = { x = 0, y = 0, heading = 45 }
[vehicle.trajectory]
friction = 0.7
"#,
    );
    errors_at(
        &text,
        &[
            "vehicle[1].scene.approach",
            "vehicle[1].scene.rest",
            "vehicle[1].separation_course",
        ],
    );
    let _ = metres(0.0);
}

#[test]
fn template_scene_block_restates_the_template_inputs() {
    // The template's commented [vehicle.scene] for vehicle 1, made active
    // (and the keys it replaces commented out), gives its inputs closely:
    // ν_s -52.1° (-52), ψ_s 90°, s_s 44.9 ft (45), s_f 9.04 ft (9).
    let mut text = String::new();
    for line in crash_case::TEMPLATE.lines() {
        let keys = ["approach", "impact", "separation", "path", "end_of_rotation", "rest"];
        if line.starts_with("# [vehicle.scene]") {
            text.push_str("[vehicle.scene]\n");
        } else if let Some(body) = line
            .strip_prefix("#   ")
            .filter(|b| keys.iter().any(|k| b.starts_with(&format!("{k} ="))))
        {
            text.push_str(body);
            text.push('\n');
        } else {
            text.push_str(line);
            text.push('\n');
        }
    }
    for key in [
        "separation_course = -52",
        "spin_angle = 90 ",
        "spin_distance = 45 ",
        "final_distance = 9 ",
        "approach_course = 0 ",
        "approach_sideslip = 0 ",
    ] {
        text = text.replacen(key, &format!("# {key}"), 1);
    }
    let scene = ok(&text);
    let base = ok(crash_case::TEMPLATE);
    let (s, b) = (&scene.vehicles[0], &base.vehicles[0]);
    let (ts, tb) = (s.trajectory.as_ref().unwrap(), b.trajectory.as_ref().unwrap());
    assert!((s.separation_course.unwrap() - b.separation_course.unwrap()).abs() < 0.2 * DEGREE);
    assert_relative_eq!(ts.spin_angle, tb.spin_angle, max_relative = 1e-12);
    assert!((ts.spin_distance - tb.spin_distance).abs() < 0.2 * FOOT);
    assert!((ts.final_distance - tb.final_distance).abs() < 0.1 * FOOT);
    assert_relative_eq!(s.approach_course, b.approach_course, epsilon = 1e-12);
}

#[test]
fn the_survey_is_kept_for_the_scene_diagram() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/scene-intersection.toml");
    let (case, scenes) = crash_case::load_case_with_scenes(path).unwrap();
    assert_eq!(case, crash_case::load_case(path).unwrap());
    let [Some(s1), Some(s2)] = &scenes else {
        panic!("both vehicles have [vehicle.scene]: {scenes:?}")
    };
    // The survey's own positions, not the reduced courses.
    assert!(s1.rest.at != s1.impact.at && s2.rest.at != s2.impact.at);
    let plain =
        crash_case::load_case_with_scenes(concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/intersection.toml"))
            .unwrap()
            .1;
    assert_eq!(plain, [None, None]);
}
