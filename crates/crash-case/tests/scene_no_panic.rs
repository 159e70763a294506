//! Random `[vehicle.scene]` tables, run-out surfaces and wheel states never
//! make `parse_case` or the reconstruction panic; an accepted case holds
//! only finite numbers and a run-out the solvers can take (μ > 0,
//! 0 ≤ θ ≤ 1, distances ≥ 0), and every error names a path and a rule.

use crash_case::{parse_case, CaseError, Format};
use crash_core::reconstruct::reconstruct;
use proptest::prelude::*;

/// A number or quantity a user might write for a coordinate or heading.
fn number() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => (-60i32..60).prop_map(|i| i.to_string()),
        4 => (-100f64..100.0).prop_map(|x| format!("{x:.2}")),
        1 => (-800i32..800).prop_map(|i| i.to_string()),
        1 => Just("0".to_string()),
        1 => Just("1e300".to_string()),
        1 => Just("-1e308".to_string()),
        1 => Just("nan".to_string()),
        1 => Just("inf".to_string()),
        1 => Just("\"12 m\"".to_string()),
        1 => Just("\"3 furlongs\"".to_string()),
        1 => Just("\"90 deg\"".to_string()),
        1 => Just("true".to_string()),
        1 => Just("[1, 2]".to_string()),
        1 => Just("{}".to_string()),
    ]
}

/// `{ x = …, y = …, heading = … }` with keys sometimes missing or wrong.
fn pose() -> impl Strategy<Value = String> {
    (
        number(),
        number(),
        prop::option::of(number()),
        prop::sample::select(vec!["", ", headng = 3", ", z = 1"]),
    )
        .prop_map(|(x, y, h, junk)| {
            let h = h.map(|h| format!(", heading = {h}")).unwrap_or_default();
            format!("{{ x = {x}, y = {y}{h}{junk} }}")
        })
}

/// A path: points as arrays or tables, of the right or wrong size.
fn path() -> impl Strategy<Value = String> {
    let point = prop_oneof![
        4 => (number(), number()).prop_map(|(x, y)| format!("[{x}, {y}]")),
        1 => (number(), number()).prop_map(|(x, y)| format!("{{ x = {x}, y = {y} }}")),
        1 => Just("[1, 2, 3]".to_string()),
        1 => Just("[]".to_string()),
        1 => Just("\"here\"".to_string()),
    ];
    prop::collection::vec(point, 0..5).prop_map(|p| format!("[{}]", p.join(", ")))
}

/// A `[vehicle.scene]` table.
fn scene() -> impl Strategy<Value = String> {
    (
        prop::option::of(pose()),
        prop::option::of(pose()),
        prop::option::of(pose()),
        prop::option::of(pose()),
        prop::option::of(pose()),
        prop::option::of(path()),
        prop::sample::select(vec!["", "junk = 1\n", "heading = 4\n"]),
    )
        .prop_map(|(approach, impact, sep, end, rest, path, junk)| {
            let mut s = String::from("[vehicle.scene]\n");
            for (key, v) in [
                ("approach", approach),
                ("impact", impact),
                ("separation", sep),
                ("end_of_rotation", end),
                ("rest", rest),
                ("path", path),
            ] {
                if let Some(v) = v {
                    s.push_str(&format!("{key} = {v}\n"));
                }
            }
            s.push_str(junk);
            s
        })
}

/// A wheel state, good or bad.
fn wheel() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("\"locked\"".to_string()),
        Just("\"rolling\"".to_string()),
        Just("\"jammed\"".to_string()),
        (-0.5f64..1.5).prop_map(|x| format!("{x:.2}")),
        Just("\"50 %\"".to_string()),
        Just("false".to_string()),
    ]
}

/// A `[vehicle.trajectory]` with friction or surfaces, grade, braking or wheels.
fn trajectory() -> impl Strategy<Value = String> {
    let surface = (
        prop::option::of(-5f64..40.0),
        -0.5f64..1.5,
        prop::option::of(-0.5f64..0.5),
    )
        .prop_map(|(d, mu, g)| {
            let d = d.map(|d| format!("distance = {d:.1}, ")).unwrap_or_default();
            let g = g.map(|g| format!(", grade = {g:.3}")).unwrap_or_default();
            format!("{{ {d}friction = {mu:.2}{g} }}")
        });
    let friction = prop_oneof![
        (0.05f64..1.2).prop_map(|mu| format!("friction = {mu:.2}\n")),
        prop::collection::vec(surface, 0..4).prop_map(|s| format!("surfaces = [{}]\n", s.join(", "))),
        Just("friction = 0.7\nsurfaces = [{ friction = 0.5 }]\n".to_string()),
        Just(String::new()),
    ];
    let braking = prop_oneof![
        (0f64..1.0).prop_map(|t| format!("braking = {t:.2}\n")),
        (wheel(), wheel(), wheel(), wheel(), prop::option::of(0f64..0.2)).prop_map(|(a, b, c, d, rr)| {
            let rr = rr.map(|r| format!("rolling_resistance = {r:.3}\n")).unwrap_or_default();
            format!("wheels = {{ front_left = {a}, front_right = {b}, rear_left = {c}, rear_right = {d} }}\n{rr}")
        }),
        Just(String::new()),
    ];
    let grade = prop_oneof![
        Just(String::new()),
        (-1.2f64..1.2).prop_map(|g| format!("grade = {g:.3}\n")),
    ];
    let geometry = prop_oneof![
        3 => Just(String::new()),
        1 => (-720f64..720.0, 0f64..40.0, 0f64..10.0)
            .prop_map(|(a, s, f)| format!("spin_angle = {a:.0}\nspin_distance = {s:.1}\nfinal_distance = {f:.1}\n")),
    ];
    (friction, braking, grade, geometry).prop_map(|(f, b, g, geo)| format!("[vehicle.trajectory]\n{geo}{f}{b}{g}"))
}

/// Vehicle-level keys around a scene.
fn vehicle_keys() -> impl Strategy<Value = String> {
    prop::sample::select(vec![
        "",
        "approach_course = 0\n",
        "separation_course = 10\n",
        "approach_sideslip = 5\n",
        "stopped = true\n",
        "stopped = true\napproach_course = 0\n",
        "barrier = true\n",
        "separation_speed = 10\n",
    ])
    .prop_map(str::to_string)
}

fn case(keys: &str, scene: &str, trajectory: &str, second_barrier: bool) -> String {
    let second = if second_barrier {
        "[[vehicle]]\nname = \"Wall\"\nbarrier = true\n".to_string()
    } else {
        "[[vehicle]]\nname = \"Van\"\nweight = 4000\nfront_axle = 50\nrear_axle = 64\nyaw_radius = 56\napproach_course = -90\nseparation_course = -60\n[vehicle.trajectory]\nspin_angle = 100\nspin_distance = 20\nfinal_distance = 5\nfriction = 0.75\nbraking = 0.3\n".to_string()
    };
    format!(
        "title = \"random scene\"\n[[vehicle]]\nname = \"Car\"\nweight = 3000\nfront_axle = 42\nrear_axle = 60\nyaw_radius = 50\n{keys}{scene}{trajectory}\n{second}"
    )
}

fn check(text: &str) {
    match parse_case(text, Format::Toml) {
        Ok(case) => {
            for v in &case.vehicles {
                let mut numbers = vec![v.approach_course, v.approach_sideslip, v.body.mass, v.body.yaw_radius];
                numbers.extend(v.separation_course);
                if let Some(t) = &v.trajectory {
                    numbers.extend([t.spin_angle, t.spin_distance, t.final_distance, t.friction, t.braking]);
                    numbers.extend(t.final_drag);
                    assert!(t.friction > 0.0, "μ {} from\n{text}", t.friction);
                    assert!((0.0..=1.0).contains(&t.braking), "θ {} from\n{text}", t.braking);
                    assert!(t.spin_distance >= 0.0 && t.final_distance >= 0.0, "{text}");
                    assert!(t.spin_angle == 0.0 || t.spin_distance > 0.0, "{text}");
                }
                assert!(numbers.iter().all(|x| x.is_finite()), "non-finite value from\n{text}");
            }
            for d in &case.derived {
                assert!(d.value.is_finite() && !d.source.is_empty(), "{d:?} from\n{text}");
            }
            let _ = reconstruct(&case);
        }
        Err(CaseError::Invalid(errors)) => {
            assert!(!errors.is_empty());
            assert!(
                errors.iter().all(|e| !e.path.is_empty() && !e.rule.is_empty()),
                "{errors:?}"
            );
        }
        Err(CaseError::Syntax { message, .. }) => assert!(!message.is_empty()),
        Err(CaseError::Io { .. }) => panic!("no I/O in parse_case"),
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 1024, ..ProptestConfig::default() })]

    #[test]
    fn random_scene_tables_never_panic(
        keys in vehicle_keys(),
        scene in prop::option::of(scene()),
        trajectory in prop::option::of(trajectory()),
        second_barrier in any::<bool>(),
    ) {
        check(&case(&keys, &scene.unwrap_or_default(), &trajectory.unwrap_or_default(), second_barrier));
    }

    #[test]
    fn valid_scenes_reduce_and_reconstruct(
        points in prop::collection::vec((-30i32..30, -30i32..30), 0..4),
        rest in (-40i32..40, -40i32..40),
        headings in (-400i32..400, -400i32..400),
        end in prop::option::of(0usize..4),
        mu in 0.3f64..1.0,
        grade in -0.1f64..0.1,
    ) {
        // Scenes on a 1 ft grid, the end of rotation at one of the points.
        let path: Vec<String> = points.iter().map(|(x, y)| format!("[{x}, {y}]")).collect();
        let mut scene = format!(
            "[vehicle.scene]\napproach = {{ x = -50, y = 3 }}\nimpact = {{ x = 0, y = 0, heading = {} }}\npath = [{}]\nrest = {{ x = {}, y = {}, heading = {} }}\n",
            headings.0, path.join(", "), rest.0, rest.1, headings.1
        );
        if let Some(i) = end {
            if let Some((x, y)) = points.get(i) {
                scene.push_str(&format!("end_of_rotation = {{ x = {x}, y = {y}, heading = {} }}\n", headings.1));
            }
        }
        let trajectory = format!(
            "[vehicle.trajectory]\nsurfaces = [{{ distance = 10, friction = {mu:.2} }}, {{ friction = 0.4 }}]\ngrade = {grade:.3}\nwheels = {{ front_left = \"locked\", front_right = \"rolling\", rear_left = 0.5, rear_right = \"locked\" }}\n"
        );
        check(&case("", &scene, &trajectory, false));
    }
}
