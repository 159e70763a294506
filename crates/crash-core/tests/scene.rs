//! Scene reduction and friction along the run-out, against hand-worked
//! geometry and sums written out in each test. Tolerances: 1e-12 relative
//! for exact arithmetic, 1e-6 where the hand value is rounded.

use approx::assert_relative_eq;
use crash_core::scene::{self, Point, Pose, Reduction, Scene, SceneError, Target};
use crash_core::spin::slide_speed;
use crash_core::surface::{self, Braking, Stretch, Surface, WheelState, Wheels};
use crash_core::units::{DEGREE, G, INCH};

fn pose(x: f64, y: f64, heading_deg: f64) -> Pose {
    Pose {
        at: Point::new(x, y),
        heading: heading_deg * DEGREE,
    }
}

/// A scene with separation at the impact (0, 0), heading `h0`.
fn scene(h0: f64, end: Option<Pose>, rest: Pose, path: &[(f64, f64)]) -> Scene {
    Scene {
        approach: None,
        impact: pose(0.0, 0.0, h0),
        separation: pose(0.0, 0.0, h0),
        end_of_rotation: end,
        rest,
        path: path.iter().map(|&(x, y)| Point::new(x, y)).collect(),
        survey: scene::Survey::TYPICAL,
    }
}

fn reduce(s: &Scene) -> Reduction {
    scene::reduce(s).unwrap_or_else(|e| panic!("{e:?}"))
}

#[test]
fn straight_path_to_rest() {
    // Separation (0, 0) heading 0°, rest (30, 40) m heading 90°, nothing
    // between: ν_s = atan2(40, 30) = 53.130 102°; s_s = √(30² + 40²) = 50 m;
    // ψ_s = 90° − 0° = 90°; s_f = 0.
    let r = reduce(&scene(0.0, None, pose(30.0, 40.0, 90.0), &[]));
    assert_relative_eq!(
        r.separation_course.unwrap() / DEGREE,
        53.130_102_354,
        max_relative = 1e-10
    );
    assert_relative_eq!(r.spin_distance, 50.0, max_relative = 1e-15);
    assert_relative_eq!(r.spin_angle, 90.0 * DEGREE, max_relative = 1e-15);
    assert_relative_eq!(r.final_distance, 0.0);
    assert_eq!(r.course_target, Some(Target::Rest));
    assert_eq!(r.approach_course, None);
}

#[test]
fn curved_path_through_intermediate_points() {
    // (0, 0) → (3, 4) → (3, 10) → rest (11, 16): 5 + 6 + 10 = 21 m; ν_s
    // towards the first path point, atan2(4, 3) = 53.130 102°; heading
    // 10° → 100°: ψ_s = 90°.
    let r = reduce(&scene(10.0, None, pose(11.0, 16.0, 100.0), &[(3.0, 4.0), (3.0, 10.0)]));
    assert_relative_eq!(r.spin_distance, 21.0, max_relative = 1e-15);
    assert_relative_eq!(
        r.separation_course.unwrap() / DEGREE,
        53.130_102_354,
        max_relative = 1e-10
    );
    assert_relative_eq!(r.spin_angle / DEGREE, 90.0, max_relative = 1e-12);
    assert_eq!(r.course_target, Some(Target::PathPoint(0)));
}

#[test]
fn repeated_separation_point_in_the_path_is_skipped() {
    // A path that repeats the separation position first: the course is
    // taken towards the next point (0, 5): +90°; the length is unchanged.
    let r = reduce(&scene(0.0, None, pose(0.0, 12.0, 30.0), &[(0.0, 0.0), (0.0, 5.0)]));
    assert_relative_eq!(r.separation_course.unwrap(), 90.0 * DEGREE, max_relative = 1e-15);
    assert_relative_eq!(r.spin_distance, 12.0, max_relative = 1e-15);
    assert_eq!(r.course_target, Some(Target::PathPoint(1)));
}

#[test]
fn full_turns_are_kept() {
    // A vehicle that spun 410° is written 410: ψ_s = 410° − 0° = 410°, not 50°.
    let r = reduce(&scene(0.0, None, pose(20.0, 0.0, 410.0), &[]));
    assert_relative_eq!(r.spin_angle / DEGREE, 410.0, max_relative = 1e-12);
    // And from −20° to 390°: 410° again.
    let r = reduce(&scene(-20.0, None, pose(20.0, 0.0, 390.0), &[]));
    assert_relative_eq!(r.spin_angle / DEGREE, 410.0, max_relative = 1e-12);
}

#[test]
fn negative_rotation() {
    // Heading 30° at separation, −100° at rest: ψ_s = −130° (anticlockwise).
    let r = reduce(&scene(30.0, None, pose(-8.0, 6.0, -100.0), &[]));
    assert_relative_eq!(r.spin_angle / DEGREE, -130.0, max_relative = 1e-12);
    // Course to (−8, 6): atan2(6, −8) = 143.130 102°; distance 10 m.
    assert_relative_eq!(
        r.separation_course.unwrap() / DEGREE,
        143.130_102_354,
        max_relative = 1e-10
    );
    assert_relative_eq!(r.spin_distance, 10.0, max_relative = 1e-15);
}

#[test]
fn rotation_ends_before_the_vehicle_stops() {
    // Without a path: separation (0, 0) → end of rotation (6, 8), heading
    // 0° → 120° → rest (6, 20): s_s = 10 m, s_f = 12 m, ψ_s = 120°, ν_s =
    // atan2(8, 6) = 53.130 102° towards the end of rotation.
    let r = reduce(&scene(0.0, Some(pose(6.0, 8.0, 120.0)), pose(6.0, 20.0, 120.0), &[]));
    assert_relative_eq!(r.spin_distance, 10.0, max_relative = 1e-15);
    assert_relative_eq!(r.final_distance, 12.0, max_relative = 1e-15);
    assert_relative_eq!(r.spin_angle / DEGREE, 120.0, max_relative = 1e-12);
    assert_eq!(r.course_target, Some(Target::EndOfRotation));
    // With a path (0, 10) → (10, 10) and the end of rotation on its second
    // segment at (5, 10.05): nearest point (5, 10), 0.05 m off (within 1 %
    // of the 10 + 10 + 10 = 30 m path): s_s = 10 + 5 = 15 m, s_f = 15 m.
    let r = reduce(&scene(
        0.0,
        Some(pose(5.0, 10.05, 200.0)),
        pose(10.0, 20.0, 200.0),
        &[(0.0, 10.0), (10.0, 10.0)],
    ));
    assert_relative_eq!(r.spin_distance, 15.0, max_relative = 1e-12);
    assert_relative_eq!(r.final_distance, 15.0, max_relative = 1e-12);
    assert_relative_eq!(r.spin_angle / DEGREE, 200.0, max_relative = 1e-12);
    // The rest heading may be written with other full turns: 200° − 360°.
    let r = reduce(&scene(0.0, Some(pose(6.0, 8.0, 200.0)), pose(6.0, 20.0, -160.0), &[]));
    assert_relative_eq!(r.spin_angle / DEGREE, 200.0, max_relative = 1e-12);
}

#[test]
fn approach_course_and_sideslip() {
    // Approach point (−10, 5) to the impact (0, 0): ν_o = atan2(−5, 10) =
    // −26.565 051°; heading at impact −20°: β_o = −6.565 051°.
    let mut s = scene(-20.0, None, pose(10.0, 0.0, 0.0), &[]);
    s.approach = Some(Point::new(-10.0, 5.0));
    let r = reduce(&s);
    let nu = r.approach_course.unwrap();
    assert_relative_eq!(nu / DEGREE, -26.565_051_177, max_relative = 1e-10);
    assert_relative_eq!(
        scene::sideslip(nu, s.impact.heading) / DEGREE,
        -6.565_051_177,
        max_relative = 1e-9
    );
    // Sideslip is wrapped: course 170°, heading −170° is β = −20°.
    assert_relative_eq!(
        scene::sideslip(170.0 * DEGREE, -170.0 * DEGREE) / DEGREE,
        -20.0,
        max_relative = 1e-12
    );
}

#[test]
fn broken_scene_rules() {
    // A spin with the rest at the separation position and no path.
    let e = scene::reduce(&scene(0.0, None, pose(0.0, 0.0, 90.0), &[])).unwrap_err();
    assert_eq!(
        e,
        vec![SceneError::SpinWithoutTravel {
            spin_angle: 90.0 * DEGREE,
            rest_at_separation: true
        }]
    );
    // A spin that ends where it began, then a final translation.
    let e = scene::reduce(&scene(0.0, Some(pose(0.0, 0.0, 90.0)), pose(5.0, 0.0, 90.0), &[])).unwrap_err();
    assert!(matches!(
        e[..],
        [SceneError::SpinWithoutTravel {
            rest_at_separation: false,
            ..
        }]
    ));
    // The end of rotation 1 m off a 10 m path (tolerance 0.1 m).
    let e = scene::reduce(&scene(
        0.0,
        Some(pose(5.0, 1.0, 90.0)),
        pose(10.0, 0.0, 90.0),
        &[(5.0, 0.0)],
    ))
    .unwrap_err();
    assert!(matches!(e[..], [SceneError::EndOfRotationOffPath { off, .. }] if (off - 1.0).abs() < 1e-12));
    // The rest heading turned after the end of rotation.
    let e = scene::reduce(&scene(0.0, Some(pose(6.0, 8.0, 90.0)), pose(6.0, 20.0, 95.0), &[])).unwrap_err();
    assert!(matches!(e[..], [SceneError::RestHeadingDiffers { .. }]));
    // The approach point at the impact position.
    let mut s = scene(0.0, None, pose(10.0, 0.0, 0.0), &[]);
    s.approach = Some(Point::new(0.0, 0.0));
    assert_eq!(scene::reduce(&s).unwrap_err(), vec![SceneError::ApproachAtImpact]);
    // No movement and no rotation is not an error: no separation course.
    let r = reduce(&scene(0.0, None, pose(0.0, 0.0, 0.0), &[]));
    assert_eq!(r.separation_course, None);
    assert_relative_eq!(r.spin_distance, 0.0);
}

fn stretch(length: f64, friction: f64, grade: f64) -> Stretch {
    Stretch {
        length,
        friction,
        grade,
    }
}

#[test]
fn one_surface_equals_the_plain_friction() {
    let one = [Surface {
        length: None,
        friction: 0.75,
        grade: 0.0,
    }];
    let st = surface::stretches(&one, 0.0, 12.3).unwrap();
    assert_eq!(surface::effective_friction(&st), Some(0.75));
    let braking = Braking::uniform(0.3);
    assert_relative_eq!(
        surface::speed_before(0.0, &st, &braking).unwrap(),
        slide_speed(0.0, 0.3, 0.75, 12.3),
        max_relative = 1e-15
    );
}

#[test]
fn two_surfaces_by_hand() {
    // 20 m at μ 0.75 then 15 m at μ 0.4, θ = 1:
    // U² = 2 g (0.75 × 20 + 0.4 × 15) = 2 × 9.80665 × 21 = 411.8793 m²/s²,
    // U = 20.294 810 m/s; the mean μ = 21/35 = 0.6 gives the same by 1.1.
    let s = [
        Surface {
            length: Some(20.0),
            friction: 0.75,
            grade: 0.0,
        },
        Surface {
            length: None,
            friction: 0.4,
            grade: 0.0,
        },
    ];
    let st = surface::stretches(&s, 0.0, 35.0).unwrap();
    let u = surface::speed_before(0.0, &st, &Braking::uniform(1.0)).unwrap();
    assert_relative_eq!(u * u, 411.8793, max_relative = 1e-12);
    assert_relative_eq!(u, 20.294_809_6, max_relative = 1e-8);
    let mu = surface::effective_friction(&st).unwrap();
    assert_relative_eq!(mu, 0.6, max_relative = 1e-15);
    assert_relative_eq!(slide_speed(0.0, 1.0, mu, 35.0), u, max_relative = 1e-14);
    // From an end speed of 3 m/s: U² = 9 + 411.8793.
    let u = surface::speed_before(3.0, &st, &Braking::uniform(1.0)).unwrap();
    assert_relative_eq!(u * u, 420.8793, max_relative = 1e-12);
    // θ = 0.4 over the second surface only (the final translation of a
    // spin ending at 20 m): D_f = 0.4 × 0.4 = 0.16, U_f² = 2 g × 0.16 × 15.
    let last = surface::stretches(&s, 20.0, 35.0).unwrap();
    assert_eq!(last, vec![stretch(15.0, 0.4, 0.0)]);
    assert_relative_eq!(
        surface::mean_drag(&last, &Braking::uniform(0.4)).unwrap(),
        0.16,
        max_relative = 1e-15
    );
}

#[test]
fn grade_by_hand() {
    // μ 0.7 on a 5 % climb: cos γ = 1/√1.0025 = 0.998 752 34, sin γ =
    // 0.05/√1.0025 = 0.049 937 62; sliding (θ = 1): D = 0.7 × 0.998 752 34 +
    // 0.049 937 62 = 0.749 064 25. Over 20 m: U² = 2 × 9.80665 × 0.749 064 26
    // × 20 = 293.832 44, U = 17.141 54 m/s.
    let st = [stretch(20.0, 0.7, 0.05)];
    let d = surface::mean_drag(&st, &Braking::uniform(1.0)).unwrap();
    assert_relative_eq!(d, 0.749_064_26, max_relative = 1e-8);
    assert_relative_eq!(surface::effective_friction(&st).unwrap(), d, max_relative = 1e-15);
    let u = surface::speed_before(0.0, &st, &Braking::uniform(1.0)).unwrap();
    assert_relative_eq!(u * u, 293.832_44, max_relative = 1e-7);
    assert_relative_eq!(u, 17.141_54, max_relative = 1e-6);
    // Braking θ = 0.5 downhill (−5 %): D = 0.5 × 0.7 × 0.998 752 34 −
    // 0.049 937 62 = 0.299 625 70.
    let down = [stretch(20.0, 0.7, -0.05)];
    assert_relative_eq!(
        surface::mean_drag(&down, &Braking::uniform(0.5)).unwrap(),
        0.299_625_70,
        max_relative = 1e-8
    );
    // Rolling down a 5 % slope (θ = 0.02): D = 0.014 × 0.998 752 − 0.049 938
    // < 0: speeding up, the vehicle could not have come to rest there.
    assert_eq!(surface::speed_before(0.0, &down, &Braking::uniform(0.02)), Err(0));
    // But a slight downhill stretch followed by a long flat one is possible.
    let mixed = [stretch(2.0, 0.7, -0.05), stretch(20.0, 0.7, 0.0)];
    assert!(surface::speed_before(0.0, &mixed, &Braking::uniform(0.02)).is_ok());
}

#[test]
fn braking_fraction_from_the_wheels_by_hand() {
    use WheelState::*;
    // a = 40 in, b = 60 in: the front axle carries b/(a+b) = 60 %, the rear 40 %.
    let (a, b) = (40.0 * INCH, 60.0 * INCH);
    let (front, rear) = surface::axle_shares(a, b);
    assert_relative_eq!(front, 0.6, max_relative = 1e-15);
    assert_relative_eq!(rear, 0.4, max_relative = 1e-15);
    let theta = |w: [WheelState; 4], mu: f64| {
        let w = Wheels {
            front_left: w[0],
            front_right: w[1],
            rear_left: w[2],
            rear_right: w[3],
        };
        surface::wheel_braking(&w, a, b, 0.015).fraction(mu)
    };
    // Four locked: 1.
    assert_relative_eq!(theta([Locked; 4], 0.75), 1.0, max_relative = 1e-15);
    // Fronts locked, rears braked to 0: 0.6.
    assert_relative_eq!(
        theta([Locked, Locked, Braked(0.0), Braked(0.0)], 0.75),
        0.6,
        max_relative = 1e-15
    );
    // Fronts locked, rears rolling at μ 0.75: 0.6 + 0.4 × 0.015/0.75 = 0.608.
    assert_relative_eq!(
        theta([Locked, Locked, Rolling, Rolling], 0.75),
        0.608,
        max_relative = 1e-14
    );
    // One front locked, one rear at half: 0.3 + 0.2 × 0.5 = 0.4, the other
    // two rolling: + 0.5 × 0.015/0.75 = 0.01 → 0.41.
    assert_relative_eq!(
        theta([Locked, Rolling, Braked(0.5), Rolling], 0.75),
        0.41,
        max_relative = 1e-14
    );
    // All rolling: 0.015/0.75 = 0.02 (DOMAIN.md: 0.01–0.02 free rolling).
    assert_relative_eq!(theta([Rolling; 4], 0.75), 0.02, max_relative = 1e-14);
    // The drag of the rolling wheels does not depend on μ: D = θ_b μ + r f_r.
    let w = Wheels {
        front_left: Locked,
        front_right: Locked,
        rear_left: Rolling,
        rear_right: Rolling,
    };
    let br = surface::wheel_braking(&w, a, b, 0.015);
    assert_relative_eq!(
        br.drag(&stretch(1.0, 0.4, 0.0)),
        0.6 * 0.4 + 0.4 * 0.015,
        max_relative = 1e-15
    );
}

#[test]
fn slide_speed_constant_is_standard_gravity() {
    // The sum form uses g = 9.806 65 m/s² like 1.1.
    let u = surface::speed_before(0.0, &[stretch(1.0, 1.0, 0.0)], &Braking::uniform(1.0)).unwrap();
    assert_relative_eq!(u * u, 2.0 * G, max_relative = 1e-15);
}
