//! The forward residual of the run-out simulation (issue 18): the run-out
//! simulated from the reconstruction's separation state against the
//! surveyed rest pose and end of rotation, checked on closed forms.

use crash_case::{parse_case_with_scenes, Format};
use crash_core::reconstruct::reconstruct;
use crash_core::scene::Point;
use crash_core::simulate::case::{forward_residuals, Residual};

const EXAMPLE: &str = include_str!("../../../examples/scene-intersection.toml");

/// The sedan's residual in examples/scene-intersection.toml with its
/// `[vehicle.scene]` lines and braking replaced as `changes` says, and the
/// residuals' count.
fn sedan(changes: &[(&str, &str)]) -> (Residual, usize) {
    let text = changes
        .iter()
        .fold(EXAMPLE.to_string(), |t, (a, b)| t.replacen(a, b, 1));
    let (c, scenes) = parse_case_with_scenes(&text, Format::Toml).unwrap();
    let all = forward_residuals(&c, &reconstruct(&c), &scenes);
    let n = all.len();
    (all.into_iter().next().unwrap().1.unwrap(), n)
}

#[test]
fn a_straight_locked_slide_comes_to_rest_where_surveyed() {
    // The sedan without rotation, θ = 1, μ = 0.75, a rest surveyed 20 m
    // straight ahead: the spin analysis is the slide of 1.1,
    // U_s = √(2 μ g s) = √(2 · 0.75 · 9.80665 · 20) = 17.153 m/s; the
    // simulation's locked slide from U_s stops after U²/(2 μ g) = 20 m plus
    // its regularisation ε²(1 + 2 ln(2U/ε))/(4 μ g) = 0.01 · (1 + 2 ln 343.1)
    // / 29.42 = 4.3 mm (docs/simulation.md), straight, heading unchanged.
    let (r, n) = sedan(&[
        ("end_of_rotation = { x = 21.6, y = -24.9, heading = 61 }", ""),
        (
            "rest = { x = 24.0, y = -28.1, heading = 61 }",
            r#"rest = { x = "20 m", y = 0, heading = 0 }"#,
        ),
        ("braking = 0.3", "braking = 1.0"),
    ]);
    assert_eq!(n, 2, "both vehicles are surveyed");
    assert!(r.stopped);
    assert!((r.rest_distance - 0.0043).abs() < 0.5e-3, "{}", r.rest_distance);
    assert!(r.rest.at.x > 20.0, "the regularisation lengthens the slide");
    assert!(r.rest_heading.abs() < 1e-9 && r.rest.at.y.abs() < 1e-9);
    assert_eq!(r.end_of_rotation, None, "no end of rotation surveyed");
}

#[test]
fn the_end_of_rotation_residual_where_surveyed() {
    // The example as it is: its residuals are the simulated poses' distance
    // and heading from the surveyed end of rotation (21.6, -24.9) ft, 61°,
    // and rest (24.0, -28.1) ft, 61°; docs/simulation.md gives 3.85 ft and
    // 7.23 ft, +23.9° both.
    let (r, _) = sedan(&[]);
    let ft = crash_core::units::FOOT;
    let (pose, distance, heading) = r.end_of_rotation.expect("surveyed and simulated");
    assert!((distance - pose.at.distance(Point::new(21.6 * ft, -24.9 * ft))).abs() < 1e-12);
    assert!((heading - (pose.heading - 61f64.to_radians())).abs() < 1e-12);
    assert!((r.rest_distance - r.rest.at.distance(Point::new(24.0 * ft, -28.1 * ft))).abs() < 1e-12);
    assert!((distance / ft - 3.85).abs() < 0.005 && (r.rest_distance / ft - 7.23).abs() < 0.005);
    assert!((r.rest_heading.to_degrees() - 23.9).abs() < 0.05);
}
