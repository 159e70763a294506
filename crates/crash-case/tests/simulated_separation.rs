//! `[vehicle.trajectory]` `separation = "simulation"` (issue 18): the
//! separation state that the run-out simulation needs to reach the surveyed
//! rest, used by the momentum solution; and its errors, each naming the key.

use crash_case::{parse_case, parse_case_with_scenes, Format};
use crash_core::simulate::case::vehicle_setup;
use crash_core::simulate::{simulate_end, Options, State};

fn example(name: &str) -> String {
    std::fs::read_to_string(format!("{}/../../examples/{name}", env!("CARGO_MANIFEST_DIR"))).unwrap()
}

/// The example with `line` added after the first `[vehicle.trajectory]`.
fn with_key(name: &str, line: &str) -> String {
    let text = example(name);
    let at = text.find("[vehicle.trajectory]").unwrap();
    let end = at + text[at..].find('\n').unwrap() + 1;
    format!("{}{line}\n{}", &text[..end], &text[end..])
}

fn error_of(text: &str) -> String {
    parse_case(text, Format::Toml).unwrap_err().to_string()
}

#[test]
fn the_simulated_state_brings_the_vehicle_to_its_surveyed_rest() {
    let (case, scenes) = parse_case_with_scenes(
        &with_key("scene-intersection.toml", "separation = \"simulation\""),
        Format::Toml,
    )
    .unwrap();
    let (plain, _) = parse_case_with_scenes(&example("scene-intersection.toml"), Format::Toml).unwrap();
    let v = &case.vehicles[0];
    let (speed, course, yaw) = (
        v.separation_speed.unwrap(),
        v.separation_course.unwrap(),
        v.separation_yaw_rate.unwrap(),
    );
    // Checked by a fresh simulation from it: at rest within the inverse's
    // tolerance (1 mm, with k Δψ) of the surveyed rest.
    let scene = scenes[0].as_ref().unwrap();
    let (body, tyres, ground, start, rest) = vehicle_setup(&case, 0, Some(scene)).unwrap();
    let end = simulate_end(
        &body,
        &tyres,
        &ground,
        State::at_separation(start, speed, course, yaw),
        &Options::default(),
    )
    .unwrap();
    let rest = rest.unwrap();
    let k = body.yaw_radius();
    let miss = (end.rest.x - rest.at.x)
        .hypot(end.rest.y - rest.at.y)
        .hypot(k * (end.rest.heading - rest.heading));
    assert!(end.stopped && miss < 1e-3, "{miss} m");
    // docs/simulation.md: the simulation needs 28.0 mph where 1.6 gives 25.0.
    assert!(
        (speed / crash_core::units::MPH - 28.0).abs() < 0.05,
        "{}",
        speed / crash_core::units::MPH
    );
    // Vehicle 2 untouched; vehicle 1's ν_s and the derived records replaced.
    assert_eq!(case.vehicles[1], plain.vehicles[1]);
    let derived: Vec<_> = case
        .derived
        .iter()
        .filter(|d| d.vehicle == Some(0) && d.source.contains("simulation"))
        .collect();
    assert_eq!(derived.len(), 3);
    assert_eq!(
        case.derived
            .iter()
            .filter(|d| d.vehicle == Some(0) && d.quantity.starts_with("ν_s"))
            .count(),
        1
    );
    // And the momentum solution uses it: vehicle 1's impact speed moves.
    let (a, b) = (
        crash_core::reconstruct::reconstruct(&case),
        crash_core::reconstruct::reconstruct(&plain),
    );
    assert!((a.separation[0].speed.unwrap() - speed).abs() < 1e-12);
    let (ua, ub) = (
        a.site.vehicles[0].impact_speed.unwrap(),
        b.site.vehicles[0].impact_speed.unwrap(),
    );
    assert!((ua - ub).abs() > 0.1, "{ua} vs {ub}");
}

#[test]
fn spin_is_the_default_and_changes_nothing() {
    let a = parse_case(
        &with_key("scene-intersection.toml", "separation = \"spin\""),
        Format::Toml,
    )
    .unwrap();
    let b = parse_case(&example("scene-intersection.toml"), Format::Toml).unwrap();
    assert_eq!(a, b);
}

#[test]
fn without_a_scene_the_key_is_an_error_naming_it() {
    let e = error_of(&with_key("intersection.toml", "separation = \"simulation\""));
    assert!(e.contains("vehicle[1].trajectory.separation = \"simulation\""), "{e}");
    assert!(e.contains("needs vehicle 1's [vehicle.scene]"), "{e}");
}

#[test]
fn a_separation_state_given_as_well_is_an_error_naming_both() {
    let text = with_key("scene-intersection.toml", "separation = \"simulation\"").replacen(
        "[[vehicle]]\n",
        "[[vehicle]]\nseparation_speed = \"20 mph\"\n",
        1,
    );
    let e = error_of(&text);
    assert!(
        e.contains("trajectory.separation") && e.contains("also gives separation_speed"),
        "{e}"
    );
}

#[test]
fn a_misspelt_word_is_an_error_with_a_suggestion() {
    let e = error_of(&with_key("scene-intersection.toml", "separation = \"simulated\""));
    assert!(
        e.contains("expected one of \"spin\", \"simulation\"; did you mean \"simulation\"?"),
        "{e}"
    );
}
