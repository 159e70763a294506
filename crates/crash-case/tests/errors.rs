//! Every rule of the case file: the error names the path, the value and
//! the rule, and all errors of a file are reported together.

mod common;

use common::{error_at, errors_at, field_errors, ok, template_with, template_with_all};
use crash_case::{parse_case, CaseError, Format};

/// The error at `path` of the template changed by `from` → `to`, displayed.
fn message(from: &str, to: &str, path: &str) -> String {
    error_at(&template_with(from, to), path).to_string()
}

/// Each edit of the template, `from` → `to`, gives exactly the `expected`
/// error at `path` (a table of [`message`] cases).
fn expect_messages(cases: &[(&str, &str, &str, &str)]) {
    for &(from, to, path, expected) in cases {
        assert_eq!(message(from, to, path), expected, "{from:?} → {to:?}");
    }
}

#[test]
fn unknown_keys_suggest_the_nearest() {
    expect_messages(&[
        (
            "weight = 3000 ",
            "wieght = 3000 ",
            "vehicle[1].wieght",
            "vehicle[1].wieght: unknown key; did you mean \"weight\"?",
        ),
        (
            "title = ",
            "titel = ",
            "titel",
            "titel: unknown key; did you mean \"title\"?",
        ),
        (
            "spin_angle = 90 ",
            "spin_angel = 90 ",
            "vehicle[1].trajectory.spin_angel",
            "vehicle[1].trajectory.spin_angel: unknown key; did you mean \"spin_angle\"?",
        ),
        (
            "face = \"right\"",
            "fase = \"right\"",
            "vehicle[1].damage.fase",
            "vehicle[1].damage.fase: unknown key; did you mean \"face\"?",
        ),
        (
            "{ A = 90, B = 40 }",
            "{ A = 90, b = 40 }",
            "vehicle[1].damage.stiffness.b",
            "vehicle[1].damage.stiffness.b: unknown key; did you mean \"B\"?",
        ),
        (
            "# rho_cap = 0.30 ",
            "rho_capp = 0.30 ",
            "options.rho_capp",
            "options.rho_capp: unknown key; did you mean \"rho_cap\"?",
        ),
        (
            "title = ",
            "vehicles = 2\ntitle = ",
            "vehicles",
            "vehicles: unknown key; did you mean \"vehicle\"?",
        ),
    ]);
}

#[test]
fn unknown_key_without_a_near_one_lists_the_known() {
    let m = message("# rho_cap = 0.30 ", "colour = 1 ", "options.colour");
    assert!(
        m.starts_with("options.colour: unknown key; expected one of: rebound_limit, "),
        "{m}"
    );
}

#[test]
fn a_key_in_the_wrong_table_says_where_it_belongs() {
    expect_messages(&[
        (
            "spin_angle = 90 ",
            "spin_angle = 90\nweight = 3",
            "vehicle[1].trajectory.weight",
            "vehicle[1].trajectory.weight: unknown key here; it belongs in [[vehicle]]",
        ),
        (
            "front_axle = 42 ",
            "front_axle = 42\nfriction = 0.7\n",
            "vehicle[1].friction",
            "vehicle[1].friction: unknown key here; it belongs in [vehicle.trajectory]",
        ),
        (
            "face = \"right\"",
            "face = \"right\"\nA = 90\n",
            "vehicle[1].damage.A",
            "vehicle[1].damage.A: unknown key here; it belongs in stiffness = { ... }",
        ),
        (
            "title = ",
            "rho_cap = 0.3\ntitle = ",
            "rho_cap",
            "rho_cap: unknown key here; it belongs in [options]",
        ),
    ]);
}

#[test]
fn missing_required_keys() {
    expect_messages(&[
        (
            "approach_course = -90 ",
            "# approach_course = -90 ",
            "vehicle[2].approach_course",
            "vehicle[2].approach_course: missing; required (direction of travel at impact, deg)",
        ),
        (
            "weight = 3000 ",
            "# weight = 3000 ",
            "vehicle[1].weight",
            "vehicle[1].weight: missing; required (vehicle weight, lb; or give mass)",
        ),
        (
            "yaw_radius = 49 ",
            "# yaw_radius = 49 ",
            "vehicle[1].yaw_radius",
            "vehicle[1].yaw_radius: missing; required (k, yaw radius of gyration, in; or give yaw_inertia)",
        ),
        (
            "front_axle = 48\n",
            "\n",
            "vehicle[2].front_axle",
            "vehicle[2].front_axle: missing; required (a, mass centre to front axle, in)",
        ),
        (
            "spin_distance = 45 ",
            "# spin_distance = 45 ",
            "vehicle[1].trajectory.spin_distance",
            "vehicle[1].trajectory.spin_distance: missing; required (travel of the mass centre while spinning, ft)",
        ),
    ]);
    assert!(
        message("friction = 0.7 ", "# friction = 0.7 ", "vehicle[1].trajectory.friction")
            .starts_with("vehicle[1].trajectory.friction: missing; required (tyre-road friction")
    );
    assert!(message("face = \"right\"", "", "vehicle[1].damage.face").contains("missing; required"));
    // An omitted crush is not an error: the contour is reconstructed to
    // match the other vehicle (tests/damage_forms.rs).
    assert!(message("stiffness = { A = 90, B = 40 }", "", "vehicle[1].damage.stiffness").contains("missing; required"));
    assert!(message("{ A = 90, B = 40 }", "{ A = 90 }", "vehicle[1].damage.stiffness.B").contains("missing; required"));
    assert!(message(
        "{ intercept = \"7.7 mph\", ",
        "{ ",
        "vehicle[2].damage.stiffness.intercept"
    )
    .contains("missing"));
    assert_eq!(
        message("width = 72 ", "# width = 72 ", "vehicle[1].damage.width"),
        "vehicle[1].damage.width: missing; required (L, the damage width, in; or give segments)"
    );
}

/// Each field keeps its own dimension, unit and rule as the readers name
/// them once (`fields::Quantity`): the range refused, and the unit named in
/// the missing message.
#[test]
fn each_quantity_keeps_its_rule_and_unit() {
    let wheels = "wheels = { front_left = \"locked\", front_right = \"locked\", rear_left = \"rolling\", rear_right = \"rolling\" }";
    let surfaces = |list: &str| template_with("friction = 0.7 ", &format!("surfaces = {list}\n#"));
    let line = "{ intercept = \"7.7 mph\", slope = \"1.2 mph/in\" }";
    let barrier_line = |to: &str| template_with(line, to);
    // (the edited case, the path, the whole message)
    let cases = [
        (template_with("braking = 0.2 ", "braking = 0.2\ngrade = 1.5 "), "vehicle[1].trajectory.grade", "vehicle[1].trajectory.grade = 1.5: must be ≥ -1 and ≤ 1"),
        (surfaces("[{ distance = 10, friction = 0.7, grade = -2 }, { friction = 0.5 }]"), "vehicle[1].trajectory.surfaces[1].grade", "vehicle[1].trajectory.surfaces[1].grade = -2: must be ≥ -1 and ≤ 1"),
        (surfaces("[{ distance = 10, friction = 0.7 }, { friction = 2.5 }]"), "vehicle[1].trajectory.surfaces[2].friction", "vehicle[1].trajectory.surfaces[2].friction = 2.5: must be > 0 and ≤ 2"),
        (surfaces("[{ distance = 10, friction = 0.7 }, { grade = 0.1 }]"), "vehicle[1].trajectory.surfaces[2].friction", "vehicle[1].trajectory.surfaces[2].friction: missing; required (tyre-road friction μ on this surface)"),
        (surfaces("[{ friction = 0.7 }, { friction = 0.5 }]"), "vehicle[1].trajectory.surfaces[1].distance", "vehicle[1].trajectory.surfaces[1].distance: missing; required (length of this surface along the path; only the last may run on to rest, ft)"),
        (surfaces("[{ distance = 0, friction = 0.7 }, { friction = 0.5 }]"), "vehicle[1].trajectory.surfaces[1].distance", "vehicle[1].trajectory.surfaces[1].distance = 0: must be > 0"),
        (template_with("braking = 0.2 ", &format!("{wheels}\nrolling_resistance = 0.2 ")), "vehicle[1].trajectory.rolling_resistance", "vehicle[1].trajectory.rolling_resistance = 0.2: must be ≥ 0 and ≤ 0.1"),
        (barrier_line("{ intercept = \"7.7 mph\" }"), "vehicle[2].damage.stiffness.slope", "vehicle[2].damage.stiffness.slope: missing; required (slope dV/dC of the barrier speed-crush line, mph/in)"),
        (barrier_line("{ slope = \"1.2 mph/in\" }"), "vehicle[2].damage.stiffness.intercept", "vehicle[2].damage.stiffness.intercept: missing; required (barrier speed with no residual crush, mph)"),
        (barrier_line("{ intercept = -1, slope = \"1.2 mph/in\" }"), "vehicle[2].damage.stiffness.intercept", "vehicle[2].damage.stiffness.intercept = -1: must be ≥ 0"),
        (barrier_line("{ intercept = 5, slope = 0 }"), "vehicle[2].damage.stiffness.slope", "vehicle[2].damage.stiffness.slope = 0: must be > 0"),
        (barrier_line("{ intercept = 5, slope = 1, test_width = 0 }"), "vehicle[2].damage.stiffness.test_width", "vehicle[2].damage.stiffness.test_width = 0: must be > 0"),
        (template_with("approach_yaw_rate = 0 ", "approach_yaw_rate = true "), "vehicle[1].approach_yaw_rate", "vehicle[1].approach_yaw_rate = true: expected a yaw rate, as a number (deg/s) or a string like \"90 deg/s\"; found a boolean"),
        (template_with("offset = -2", "offset = \"3 mph\""), "vehicle[2].damage.offset", "vehicle[2].damage.offset = \"3 mph\": mph is a speed; expected a length (in, ft, m, cm, mm)"),
    ];
    for (text, path, expected) in cases {
        assert_eq!(error_at(&text, path).to_string(), expected, "{path}");
    }
}

#[test]
fn outline_is_required_with_damage_only() {
    assert_eq!(
        message("length = 180 ", "# length = 180 ", "vehicle[1].length"),
        "vehicle[1].length: missing; required (overall length, in; needed with [vehicle.damage])"
    );
    assert!(message("front_overhang = 40", "", "vehicle[2].front_overhang").contains("needed with [vehicle.damage]"));
    // Without damage, the outline may be left out (and is 0).
    let no_damage = template_with_all(&[
        ("length = 180 ", "# length = 180 "),
        ("width = 70 ", "# width = 70 "),
        ("front_overhang = 38 ", "# front_overhang = 38 "),
        ("[vehicle.damage]  ", "[vehicle.not_damage]  "),
    ]);
    let cut = no_damage.find("[vehicle.not_damage]").unwrap();
    let end = no_damage
        .find("# ---------------------------------------------------------------- vehicle 2")
        .unwrap();
    let text = format!("{}{}", &no_damage[..cut], &no_damage[end..]);
    let c = ok(&text);
    assert!(c.vehicles[0].damage.is_none());
    assert!(c.vehicles[0].body.length.abs() < 1e-300);
}

#[test]
fn wrong_types_name_the_expected_type() {
    expect_messages(&[
        ("weight = 3000 ", "weight = true ", "vehicle[1].weight", "vehicle[1].weight = true: expected a mass or weight, as a number (lb) or a string like \"1500 kg\"; found a boolean"),
        ("pdof = 65 ", "pdof = [65] ", "vehicle[1].damage.pdof", "vehicle[1].damage.pdof = [65]: expected an angle, as a number (deg) or a string like \"30 deg\"; found an array"),
        ("friction = 0.7 ", "friction = false ", "vehicle[1].trajectory.friction", "vehicle[1].trajectory.friction = false: expected a number, found a boolean"),
        ("name = \"Sedan\"", "name = 7", "vehicle[1].name", "vehicle[1].name = 7: expected a string, found an integer"),
        ("crush = [2, 7, 12, 13, 9, 3]", "crush = 12", "vehicle[1].damage.crush", "vehicle[1].damage.crush = 12: expected an array, found an integer"),
        ("[vehicle.trajectory]          #", "trajectory = 3\n[vehicle.x]  #", "vehicle[1].trajectory", "vehicle[1].trajectory = 3: expected a table, found an integer"),
    ]);
    assert!(message(
        "spin_distance = 45 ",
        "spin_distance = 1979-05-27 ",
        "vehicle[1].trajectory.spin_distance"
    )
    .contains("found a date/time"));
}

#[test]
fn a_unit_of_the_wrong_dimension() {
    expect_messages(&[
        (
            "# separation_speed = 28 ",
            "separation_speed = \"30 kg\" ",
            "vehicle[1].separation_speed",
            "vehicle[1].separation_speed = \"30 kg\": kg is a mass; expected a speed (mph, km/h, m/s, ft/s, kn)",
        ),
        (
            "front_axle = 42 ",
            "front_axle = \"42 mph\" ",
            "vehicle[1].front_axle",
            "vehicle[1].front_axle = \"42 mph\": mph is a speed; expected a length (in, ft, m, cm, mm)",
        ),
    ]);
    assert_eq!(
        message(
            "{ A = 90, B = 40 }",
            "{ A = 90, B = \"40 lb/in\" }",
            "vehicle[1].damage.stiffness.B"
        ),
        "vehicle[1].damage.stiffness.B = \"40 lb/in\": lb/in is a force per length; \
         expected a force per unit area (stiffness B) (lb/in^2, N/m^2, kN/m^2)"
    );
}

#[test]
fn garbage_quantities() {
    assert_eq!(
        message(
            "# separation_speed = 28 ",
            "separation_speed = \"fast\" ",
            "vehicle[1].separation_speed"
        ),
        "vehicle[1].separation_speed = \"fast\": not a number with a unit; expected a speed (mph, km/h, m/s, ft/s, kn)"
    );
    assert_eq!(
        message(
            "# separation_speed = 28 ",
            "separation_speed = \"30 furlongs\" ",
            "vehicle[1].separation_speed"
        ),
        "vehicle[1].separation_speed = \"30 furlongs\": unknown unit \"furlongs\"; \
         expected a speed (mph, km/h, m/s, ft/s, kn)"
    );
}

#[test]
fn nan_and_infinity_are_refused() {
    expect_messages(&[
        (
            "weight = 3000 ",
            "weight = nan ",
            "vehicle[1].weight",
            "vehicle[1].weight = nan: not a finite number",
        ),
        (
            "friction = 0.7 ",
            "friction = inf ",
            "vehicle[1].trajectory.friction",
            "vehicle[1].trajectory.friction = inf: not a finite number",
        ),
        (
            "approach_course = 0 ",
            "approach_course = -inf ",
            "vehicle[1].approach_course",
            "vehicle[1].approach_course = -inf: not a finite number",
        ),
        (
            "offset = 10 ",
            "offset = \"NaN in\" ",
            "vehicle[1].damage.offset",
            "vehicle[1].damage.offset = \"NaN in\": not a finite number",
        ),
    ]);
    // Finite in the file, infinite in SI.
    assert_eq!(
        message(
            "{ A = 90, B = 40 }",
            "{ A = 1e307, B = 40 }",
            "vehicle[1].damage.stiffness.A"
        ),
        "vehicle[1].damage.stiffness.A = 1e307: too large"
    );
}

#[test]
fn zero_and_negative_values() {
    expect_messages(&[
        (
            "weight = 3000 ",
            "weight = 0 ",
            "vehicle[1].weight",
            "vehicle[1].weight = 0: must be > 0",
        ),
        (
            "weight = \"3800 lb\"",
            "weight = \"-3800 lb\"",
            "vehicle[2].weight",
            "vehicle[2].weight = \"-3800 lb\": must be > 0",
        ),
        (
            "width = 70 ",
            "width = 0 ",
            "vehicle[1].width",
            "vehicle[1].width = 0: must be > 0",
        ),
        (
            "width = 72 ",
            "width = -72 ",
            "vehicle[1].damage.width",
            "vehicle[1].damage.width = -72: must be > 0",
        ),
        (
            "friction = 0.7 ",
            "friction = 0 ",
            "vehicle[1].trajectory.friction",
            "vehicle[1].trajectory.friction = 0: must be > 0 and ≤ 2",
        ),
        (
            "friction = 0.7 ",
            "friction = 2.5 ",
            "vehicle[1].trajectory.friction",
            "vehicle[1].trajectory.friction = 2.5: must be > 0 and ≤ 2",
        ),
        (
            "braking = 0.2 ",
            "braking = 1.5 ",
            "vehicle[1].trajectory.braking",
            "vehicle[1].trajectory.braking = 1.5: must be ≥ 0 and ≤ 1",
        ),
        (
            "crush = [2, 7,",
            "crush = [2, -7,",
            "vehicle[1].damage.crush[2]",
            "vehicle[1].damage.crush[2] = -7: must be ≥ 0",
        ),
        (
            "scrape = 0 ",
            "scrape = -1 ",
            "vehicle[1].damage.scrape",
            "vehicle[1].damage.scrape = -1: must be ≥ 0",
        ),
        (
            "# separation_speed = 28 ",
            "separation_speed = -2 ",
            "vehicle[1].separation_speed",
            "vehicle[1].separation_speed = -2: must be ≥ 0",
        ),
        (
            "rear_axle = 60 ",
            "rear_axle = 0 ",
            "vehicle[1].rear_axle",
            "vehicle[1].rear_axle = 0: must be > 0",
        ),
    ]);
}

#[test]
fn crush_needs_two_points() {
    assert_eq!(
        message("crush = [2, 7, 12, 13, 9, 3]", "crush = [2]", "vehicle[1].damage.crush"),
        "vehicle[1].damage.crush = [2]: needs 2 or more crush points, found 1"
    );
    assert!(message("crush = [2, 7, 12, 13, 9, 3]", "crush = []", "vehicle[1].damage.crush").ends_with("found 0"));
    // Two points are enough.
    ok(&template_with("crush = [2, 7, 12, 13, 9, 3]", "crush = [2, 7]"));
}

#[test]
fn segments_must_match_the_crush_points() {
    expect_messages(&[
        ("# segments = [14, 14, 14, 14, 16]", "segments = [14, 14, 14, 30]", "vehicle[1].damage.segments", "vehicle[1].damage.segments = [14, 14, 14, 30]: 4 segment widths for 6 crush points; need 5 (one fewer than the crush points)"),
        ("# segments = [14, 14, 14, 14, 16]", "segments = [14, 14, 14, 14, 17]", "vehicle[1].damage.width", "vehicle[1].damage.width = 72: differs from the sum of segments, 73 in"),
        ("# segments = [14, 14, 14, 14, 16]", "segments = [14, 14, 0, 14, 16]", "vehicle[1].damage.segments[3]", "vehicle[1].damage.segments[3] = 0: must be > 0"),
    ]);
    // Segments alone give the width.
    let c = ok(&template_with_all(&[
        ("width = 72 ", "# width = 72 "),
        ("# segments = [14, 14, 14, 14, 16]", "segments = [10, 20, 20, 20, 10]"),
    ]));
    let d = c.vehicles[0].damage.as_ref().unwrap();
    assert!((d.width() - 80.0 * 0.0254).abs() < 1e-12);
    assert!((d.segment_widths()[1] - 20.0 * 0.0254).abs() < 1e-12);
}

/// The bytes of the template's second vehicle: from its heading to the
/// heading of the options.
fn second_vehicle() -> std::ops::Range<usize> {
    let heading = |name: &str| {
        crash_case::TEMPLATE
            .find(&format!(
                "# ---------------------------------------------------------------- {name}"
            ))
            .unwrap()
    };
    heading("vehicle 2")..heading("options")
}

#[test]
fn vehicle_count() {
    let (template, second) = (crash_case::TEMPLATE, second_vehicle());
    let one = format!("{}{}", &template[..second.start], &template[second.end..]);
    assert_eq!(
        error_at(&one, "vehicle").to_string(),
        "vehicle: 1 vehicle given; exactly two are required"
    );
    let three = format!(
        "{}{}{}",
        &template[..second.end],
        &template[second.clone()],
        &template[second.end..]
    );
    assert_eq!(field_errors(&three).len(), 1);
    assert_eq!(
        error_at(&three, "vehicle").to_string(),
        "vehicle: 3 vehicles given; exactly two are required"
    );
    assert_eq!(
        error_at("title = \"none\"", "vehicle").to_string(),
        "vehicle: missing; exactly two [[vehicle]] tables are required"
    );
    assert!(error_at("[vehicle]\nweight = 1", "vehicle")
        .rule
        .contains("expected an array of two tables"));
    assert_eq!(
        error_at("vehicle = [1, 2]", "vehicle[2]").to_string(),
        "vehicle[2] = 2: expected a table, found an integer"
    );
}

#[test]
fn exclusive_keys() {
    expect_messages(&[
        (
            "# mass = \"1361 kg\"",
            "mass = \"1361 kg\"",
            "vehicle[1].mass",
            "vehicle[1].mass = \"1361 kg\": give weight or mass, not both",
        ),
        (
            "# yaw_inertia = 1555",
            "yaw_inertia = 1555",
            "vehicle[1].yaw_inertia",
            "vehicle[1].yaw_inertia = 1555: give yaw_radius or yaw_inertia, not both",
        ),
    ]);
    assert_eq!(
        message(
            "{ A = 90, B = 40 }",
            "{ A = 90, B = 40, slope = 1.2 }",
            "vehicle[1].damage.stiffness"
        ),
        "vehicle[1].damage.stiffness = { A = 90, B = 40, slope = 1.2 }: \
         give either { A, B, G } or { intercept, slope, test_width }, not both"
    );
    assert_eq!(
        message("{ A = 90, B = 40 }", "{ }", "vehicle[1].damage.stiffness"),
        "vehicle[1].damage.stiffness = {  }: expected { A, B, G } or { intercept, slope, test_width }"
    );
}

#[test]
fn a_spin_needs_a_distance() {
    assert_eq!(
        message(
            "spin_distance = 45 ",
            "spin_distance = 0 ",
            "vehicle[1].trajectory.spin_distance"
        ),
        "vehicle[1].trajectory.spin_distance = 0: a spin needs a spin distance > 0"
    );
    // No spin, no spin distance: a straight slide is fine.
    ok(&template_with_all(&[
        ("spin_angle = 90 ", "spin_angle = 0 "),
        ("spin_distance = 45 ", "spin_distance = 0 "),
    ]));
}

#[test]
fn the_outline_must_hold_the_axles() {
    assert_eq!(
        message("length = 180 ", "length = 140 ", "vehicle[1].length"),
        "vehicle[1].length = 140: must exceed front_overhang + front_axle + rear_axle = 140 in"
    );
    assert!(message(
        "front_overhang = 38 ",
        "front_overhang = -1 ",
        "vehicle[1].front_overhang"
    )
    .ends_with("must be ≥ 0"));
}

#[test]
fn damage_must_fit_on_the_face() {
    // Right side of a 180 in car: up to 181.8 in wide.
    assert_eq!(
        message("width = 72 ", "width = 190 ", "vehicle[1].damage.width"),
        "vehicle[1].damage.width = 190: the damage is wider than the right face: vehicle length is 180 in"
    );
    ok(&template_with_all(&[
        ("width = 72 ", "width = 181 "),
        ("offset = 10 ", "offset = 0 "),
    ]));
    // 66 in centred 6 in off on a 74 in front: 39 in > 37.37 in.
    assert_eq!(
        message("offset = -2", "offset = 6", "vehicle[2].damage.offset"),
        "vehicle[2].damage.offset = 6: the damage reaches past the end of the front face: \
         |offset| + width/2 = 39 in exceeds half the vehicle width (37 in)"
    );
    ok(&template_with("offset = -2", "offset = 4"));
}

#[test]
fn word_values() {
    expect_messages(&[
        ("face = \"right\"", "face = \"rigth\"", "vehicle[1].damage.face", "vehicle[1].damage.face = \"rigth\": expected one of \"front\", \"rear\", \"left\", \"right\"; did you mean \"right\"?"),
        ("units = \"us\"        #", "units = \"imperial\"  #", "units", "units = \"imperial\": expected one of \"us\", \"metric\""),
        ("mode = \"revised\"", "mode = \"crash\"", "mode", "mode = \"crash\": expected one of \"revised\", \"crash3\"; did you mean \"crash3\"?"),
    ]);
    assert!(
        message("# lever_arm = \"mean\"", "lever_arm = \"median\"", "options.lever_arm")
            .contains("\"mean\", \"geometric\"")
    );
    // Letter case is ignored in words.
    ok(&template_with("face = \"right\"", "face = \"Right\""));
}

#[test]
fn options_ranges() {
    for (from, to, path, rule) in [
        (
            "# rho_cap = 0.30 ",
            "rho_cap = 0 ",
            "options.rho_cap",
            "must be > 0 and ≤ 0.3",
        ),
        (
            "# rho_cap = 0.30 ",
            "rho_cap = 0.31 ",
            "options.rho_cap",
            "must be > 0 and ≤ 0.3",
        ),
        (
            "# restitution = 0.1 ",
            "restitution = 1 ",
            "options.restitution",
            "must be ≥ 0 and < 1",
        ),
        (
            "# oblique_factor_cap = 2 ",
            "oblique_factor_cap = 0.5 ",
            "options.oblique_factor_cap",
            "must be ≥ 1",
        ),
        (
            "# vehicle_friction = 0.55 ",
            "vehicle_friction = 3 ",
            "options.vehicle_friction",
            "must be > 0 and ≤ 2",
        ),
        (
            "# rebound_limit = \"15 mph\" ",
            "rebound_limit = 0 ",
            "options.rebound_limit",
            "must be > 0",
        ),
        (
            "# pdof_tolerance = 15 ",
            "pdof_tolerance = -1 ",
            "options.pdof_tolerance",
            "must be > 0",
        ),
    ] {
        assert_eq!(error_at(&template_with(from, to), path).rule, rule, "{path}");
    }
    let c = ok(&template_with("# restitution = 0.1 ", "restitution = 0 "));
    assert_eq!(c.options.restitution, Some(0.0));
}

#[test]
fn pdof_is_wrapped() {
    // Vehicle 1's damage is on its right side: 450° is 90°, from the right.
    let c = ok(&template_with("pdof = 65 ", "pdof = 450 "));
    let pdof = c.vehicles[0].damage.as_ref().unwrap().pdof.unwrap();
    assert!((pdof - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
    // Courses are kept as given.
    let c = ok(&template_with("approach_course = 0 ", "approach_course = 360 "));
    assert!((c.vehicles[0].approach_course - std::f64::consts::TAU).abs() < 1e-12);
}

#[test]
fn pdof_from_the_undamaged_side_is_refused() {
    // Issue 9, finding 7: vehicle 1 is damaged on its right side (normal
    // +90°); a PDOF of 270° = −90° (from the left) would push from the
    // undamaged side. 180° + 1° past the limit is refused, 180° (the rear
    // corner of the right side, 90° from the normal) is accepted.
    let e = error_at(&template_with("pdof = 65 ", "pdof = 270 "), "vehicle[1].damage.pdof");
    assert_eq!(e.value, "270");
    assert!(
        e.rule.contains("180.0° from the outward normal of the damaged right"),
        "{}",
        e.rule
    );
    let e = error_at(&template_with("pdof = 65 ", "pdof = 181 "), "vehicle[1].damage.pdof");
    assert!(e.rule.contains("91.0°"), "{}", e.rule);
    ok(&template_with("pdof = 65 ", "pdof = 180 "));
}

#[test]
fn all_errors_of_a_file_are_reported_together() {
    let text = template_with_all(&[
        ("weight = 3000 ", "wieght = 3000 "),
        ("friction = 0.7 ", "friction = 0 "),
        ("approach_course = -90 ", "# approach_course = -90 "),
        (
            "crush = [10, 12, 13, 12, 10, 7]",
            "crush = [10, 12, \"1 kg\", 12, 10, 7]",
        ),
        ("# rho_cap = 0.30 ", "rho_cap = nan "),
    ]);
    let errors = errors_at(
        &text,
        &[
            "vehicle[1].wieght",
            "vehicle[1].weight",
            "vehicle[1].trajectory.friction",
            "vehicle[2].approach_course",
            "vehicle[2].damage.crush[3]",
            "options.rho_cap",
        ],
    );
    // The display lists every error on its own line.
    let shown = CaseError::Invalid(errors).to_string();
    let lines: Vec<&str> = shown.lines().collect();
    assert_eq!(lines[0], "invalid case, 6 errors:");
    assert_eq!(lines.len(), 7);
    assert_eq!(lines[3], "  vehicle[1].trajectory.friction = 0: must be > 0 and ≤ 2");
}

#[test]
fn syntax_errors_give_line_and_column() {
    let text = template_with("weight = 3000 ", "weight = = 3000 ");
    let Err(CaseError::Syntax { format, message }) = parse_case(&text, Format::Toml) else {
        panic!("expected a syntax error");
    };
    assert_eq!(format, Format::Toml);
    let line = text.lines().position(|l| l.starts_with("weight = = ")).unwrap() + 1;
    assert!(message.starts_with(&format!("line {line}, column 10: ")), "{message}");
    assert!(!message.contains('\n'));

    let Err(e) = parse_case("{\"title\": \"x\",\n \"units\": }", Format::Json) else {
        panic!()
    };
    assert_eq!(e.to_string(), "JSON syntax error: line 2, column 11: expected value");
}

#[test]
fn io_errors_name_the_path() {
    let e = crash_case::load_case("/nonexistent/case.toml").unwrap_err();
    assert!(matches!(e, CaseError::Io { .. }));
    assert!(e.to_string().starts_with("cannot read /nonexistent/case.toml: "), "{e}");
}
