//! The run-out simulation (issue 18) against outside numbers: closed forms
//! by hand, the energy balance, symmetry, the step halved, and the inverse
//! recovering a known separation state.

use crash_core::scene::{Point, Pose};
use crash_core::simulate::{
    simulate, simulate_end, solve_separation, Body, Ground, InverseOptions, Options, SimulateError, State, Tyres,
};
use crash_core::units::G;

/// A midsize car: 1500 kg, a = 1.1 m, b = 1.6 m, k = 1.3 m, track 1.5 m.
fn car() -> Body {
    Body {
        mass: 1500.0,
        yaw_inertia: 1500.0 * 1.3 * 1.3,
        front_axle: 1.1,
        rear_axle: 1.6,
        track: 1.5,
    }
}

fn origin(heading: f64) -> Pose {
    Pose {
        at: Point::new(0.0, 0.0),
        heading,
    }
}

/// The lengthening of a locked slide by the creep regularisation, exactly:
/// ∫₀ᵁ √(v² + ε²) dv / (μ g) − U²/(2μg)
/// = [U √(U² + ε²) + ε² asinh(U/ε)] / (2 μ g) − U²/(2 μ g).
fn creep_lengthening(u: f64, mu: f64, eps: f64) -> f64 {
    (u * (u * u + eps * eps).sqrt() + eps * eps * (u / eps).asinh() - u * u) / (2.0 * mu * G)
}

#[test]
fn locked_slide_stops_after_u_squared_over_2_mu_g() {
    // Hand: U = 15 m/s, μ = 0.75: 225 / (2 × 0.75 × 9.80665) = 225 / 14.709975
    // = 15.29575 m, in a straight line, no rotation; time U/(μg) = 2.0394 s.
    let state = State::at_separation(origin(0.0), 15.0, 0.0, 0.0);
    let path = simulate(
        &car(),
        &Tyres::locked(),
        &Ground::level(0.75),
        state,
        &Options::default(),
    )
    .unwrap();
    let end = path.end;
    assert!(end.stopped);
    // The regularisation lengthens it by ε²(1 + 2 ln(2U/ε))/(4μg) ≈ 4.3 mm
    // (stated in the module doc): within 1 cm of the hand value …
    assert!((end.distance - 15.29575).abs() < 0.01, "{}", end.distance);
    assert!((end.rest.x - 15.29575).abs() < 0.01);
    // … and within 0.5 mm of it with the lengthening added exactly (the rest
    // is the stop criterion and the step).
    let exact = 15.29575 + creep_lengthening(15.0, 0.75, 0.1);
    assert!((end.distance - exact).abs() < 5e-4, "{} vs {exact}", end.distance);
    assert!(end.rest.y.abs() < 1e-12 && end.rotation.abs() < 1e-12);
    assert!((end.time - 2.0394).abs() < 0.05, "{}", end.time);
    // Backwards or sideways, all wheels locked: the same distance.
    for course in [std::f64::consts::PI, std::f64::consts::FRAC_PI_2] {
        let s = State::at_separation(origin(0.0), 15.0, course, 0.0);
        let e = simulate_end(&car(), &Tyres::locked(), &Ground::level(0.75), s, &Options::default()).unwrap();
        assert!((e.distance - exact).abs() < 5e-4, "course {course}: {}", e.distance);
        assert!(e.rotation.abs() < 1e-9);
    }
}

#[test]
fn rolling_vehicle_decelerates_at_its_rolling_resistance() {
    // θ = 0, f_r = 0.015, going straight at 10 m/s: deceleration f_r g =
    // 0.14710 m/s²; distance U²/(2 f_r g) = 100 / 0.29420 = 339.90 m,
    // time U/(f_r g) = 67.98 s. Checked at t = 10 s: speed 10 − 1.4710 = 8.5290 m/s.
    let state = State::at_separation(origin(0.0), 10.0, 0.0, 0.0);
    let options = Options {
        max_time: 200.0,
        ..Options::default()
    };
    let path = simulate(&car(), &Tyres::rolling(0.015), &Ground::level(0.75), state, &options).unwrap();
    // Stopped by the time limit at exactly 10 s, against 10 − 0.14710 × 10.
    let at_10 = simulate_end(
        &car(),
        &Tyres::rolling(0.015),
        &Ground::level(0.75),
        state,
        &Options {
            max_time: 10.0,
            ..Options::default()
        },
    )
    .unwrap();
    assert!(!at_10.stopped);
    assert!((at_10.time - 10.0).abs() < 1e-12);
    assert!(
        (at_10.rest.speed() - 8.5290).abs() < 1e-3,
        "{} vs 8.5290",
        at_10.rest.speed()
    );
    assert!((10.0 - 0.015 * G * 10.0 - 8.5290).abs() < 1e-4);
    let end = path.end;
    assert!(end.stopped);
    assert!((end.distance - 339.90).abs() < 0.2, "{}", end.distance);
    // Time to 0.1 m/s (the creep speed ε, below which the regularised
    // resistance fades): (10 − 0.1) / 0.14710 = 67.30 s.
    let slow = path.samples.iter().find(|s| s.state.speed() < 0.1).unwrap();
    assert!((slow.time - 67.30).abs() < 1.0, "{}", slow.time);
    // θ = 0.5 on every wheel and no rolling resistance: θμg, as 1.1.
    // Hand: 100 / (2 × 0.375 × 9.80665) = 13.5962 m.
    let e = simulate_end(
        &car(),
        &Tyres::uniform(0.5),
        &Ground::level(0.75),
        state,
        &Options::default(),
    )
    .unwrap();
    assert!((e.distance - 13.5962).abs() < 0.01, "{}", e.distance);
}

#[test]
fn locked_slide_up_a_grade() {
    // 5 % up along X: γ = atan 0.05, cos γ = 0.998752, sin γ = 0.049938;
    // drag μ cos γ + sin γ = 0.75 × 0.998752 + 0.049938 = 0.799002;
    // U = 15: 225 / (2 × 0.799002 × 9.80665) = 14.35804 m (crash_core::surface's drag).
    let ground = Ground {
        friction: 0.75,
        slope: [0.05, 0.0],
    };
    let state = State::at_separation(origin(0.0), 15.0, 0.0, 0.0);
    let e = simulate_end(&car(), &Tyres::locked(), &ground, state, &Options::default()).unwrap();
    assert!(e.stopped);
    assert!((e.distance - 14.35804).abs() < 0.01, "{}", e.distance);
    // Down the same grade: μ cos γ − sin γ = 0.699126: 16.40915 m.
    let down = State::at_separation(origin(0.0), 15.0, std::f64::consts::PI, 0.0);
    let e = simulate_end(&car(), &Tyres::locked(), &ground, down, &Options::default()).unwrap();
    assert!((e.distance - 16.40915).abs() < 0.01, "{}", e.distance);
}

#[test]
fn dissipated_work_equals_the_kinetic_energy_lost() {
    // A spin with partial braking: the work of the tyre forces, integrated
    // with the motion, against ½MU² + ½Iψ̇² lost: within 1e-6 of it here
    // (stated: 1e-5 over the accepted ranges, tests/simulate_properties.rs).
    for (theta, yaw) in [(0.0, 2.0), (0.3, 3.0), (1.0, -4.0), (0.6, 0.5)] {
        let state = State::at_separation(origin(0.3), 14.0, 0.8, yaw);
        let tyres = Tyres {
            rolling_resistance: 0.015,
            ..Tyres::uniform(theta)
        };
        let e = simulate_end(&car(), &tyres, &Ground::level(0.7), state, &Options::default()).unwrap();
        let lost = e.initial_energy - e.final_energy;
        assert!(e.stopped);
        println!("θ {theta}: work {} vs {lost}, {} steps, {} s", e.work, e.steps, e.time);
        assert!(
            (e.work - lost).abs() < 1e-5 * e.initial_energy,
            "θ {theta}: {} vs {lost}",
            e.work
        );
    }
}

#[test]
fn mirrored_yaw_rate_gives_the_mirrored_path() {
    // Mirror in the X axis: Y → −Y, ψ → −ψ, ν → −ν, ψ̇ → −ψ̇ (left and
    // right wheels swap; here all four alike).
    let a = State::at_separation(origin(0.2), 13.0, 0.5, 2.5);
    let b = State::at_separation(origin(-0.2), 13.0, -0.5, -2.5);
    let o = Options::default();
    let pa = simulate(&car(), &Tyres::uniform(0.2), &Ground::level(0.75), a, &o).unwrap();
    let pb = simulate(&car(), &Tyres::uniform(0.2), &Ground::level(0.75), b, &o).unwrap();
    assert_eq!(pa.samples.len(), pb.samples.len());
    for (sa, sb) in pa.samples.iter().zip(&pb.samples) {
        let (x, y) = (sa.state, sb.state);
        assert!((x.x - y.x).abs() < 1e-9 && (x.y + y.y).abs() < 1e-9);
        assert!(
            (x.heading + y.heading).abs() < 1e-9 && (x.yaw_rate + y.yaw_rate).abs() < 1e-9,
            "{} {} {} {}",
            x.heading,
            y.heading,
            x.yaw_rate,
            y.yaw_rate
        );
    }
    assert!(pa.end.rotation > 0.5, "it spins: {}", pa.end.rotation);
}

#[test]
fn tightening_the_tolerance_moves_the_rest_pose_by_less_than_the_stated_error() {
    // The stated error at the default tolerance (module doc): rest position
    // < 1 cm and heading < 0.01° against the longest step halved and the
    // tolerance divided by 32 (2⁵: the fifth-order step's error halved), over slow and fast spins
    // (up to 570°/s), θ 0–1.
    let cases = [
        (0.0, 3.0, 0.9),
        (0.25, 4.0, 1.2),
        (1.0, 2.0, 0.0),
        (0.5, -6.0, 2.0),
        (0.5, 10.0, 1.5),
        (1.0, 5.0, 1.5),
    ];
    for (theta, yaw, course) in cases {
        let state = State::at_separation(origin(0.0), 16.0, course, yaw);
        let run = |h: f64| {
            let d = Options::default();
            let o = Options {
                step: h * d.step,
                tolerance: h.powi(5) * d.tolerance,
                ..d
            };
            simulate_end(&car(), &Tyres::from_case(theta, 0.75), &Ground::level(0.75), state, &o).unwrap()
        };
        let (a, b) = (run(1.0), run(0.5));
        let moved = (a.rest.x - b.rest.x).hypot(a.rest.y - b.rest.y);
        let turned = (a.rest.heading - b.rest.heading).to_degrees().abs();
        println!("θ {theta} ψ̇ {yaw}: moved {moved:.2e} m, turned {turned:.2e}°");
        assert!(moved < 1e-2, "θ {theta}: moved {moved} m");
        assert!(turned < 1e-2, "θ {theta}: turned {turned}°");
    }
}

#[test]
fn inverse_recovers_a_known_separation_state() {
    // Simulate from a known state, then find it again from the rest pose.
    // (A free-rolling vehicle, θ = 0, is left out: it aligns with its course
    // and rolls on for hundreds of metres, and its rest pose hardly tells the
    // separation course from the yaw rate; docs/simulation.md, Limits.)
    let body = car();
    let ground = Ground::level(0.75);
    for (theta, speed, course, yaw) in [(0.2, 14.0, 0.6, 2.5), (1.0, 11.0, -0.4, -3.5), (0.5, 9.0, 0.3, 1.5)] {
        let tyres = Tyres::from_case(theta, 0.75);
        let start = origin(0.1);
        let truth = State::at_separation(start, speed, course, yaw);
        let end = simulate_end(&body, &tyres, &ground, truth, &Options::default()).unwrap();
        let rest = end.rest.pose();
        let sol = solve_separation(&body, &tyres, &ground, start, rest, None, &InverseOptions::default()).unwrap();
        assert!(
            sol.converged,
            "θ {theta}: residual {} m, {} rad, {:?}",
            sol.residual_distance, sol.residual_heading, sol
        );
        assert!(sol.residual_distance < 1e-3 && sol.residual_heading.abs() < 1e-3);
        assert!(
            (sol.speed - speed).abs() < 0.01 * speed,
            "θ {theta}: U {} vs {speed}",
            sol.speed
        );
        assert!((sol.course - course).abs() < 0.01, "ν {} vs {course}", sol.course);
        assert!(
            (sol.yaw_rate - yaw).abs() < 0.02 * yaw.abs(),
            "ψ̇ {} vs {yaw}",
            sol.yaw_rate
        );
        let sigma = sol.uncertainty(0.1, 1f64.to_radians()).unwrap();
        assert!(sigma.iter().all(|s| s.is_finite() && *s > 0.0));
    }
}

#[test]
fn invalid_inputs_are_named() {
    let state = State::at_separation(origin(0.0), 10.0, 0.0, 0.0);
    let bad = Tyres::uniform(1.5);
    assert!(matches!(
        simulate_end(&car(), &bad, &Ground::level(0.7), state, &Options::default()),
        Err(SimulateError::Tyres(_))
    ));
    assert!(matches!(
        simulate_end(
            &car(),
            &Tyres::locked(),
            &Ground::level(0.0),
            state,
            &Options::default()
        ),
        Err(SimulateError::Ground(_))
    ));
    let o = Options {
        step: 0.0,
        ..Options::default()
    };
    assert!(matches!(
        simulate_end(&car(), &Tyres::locked(), &Ground::level(0.7), state, &o),
        Err(SimulateError::Options(_))
    ));
}

#[test]
fn steered_rolling_vehicle_turns_at_the_kinematic_yaw_rate() {
    // Rolling wheels (f_r = 0.015), front wheels steered δ = 0.05 rad to the
    // right, 5 m/s: at low lateral acceleration the path is the kinematic
    // circle R = l / tan δ = 2.7 / 0.050042 = 53.95 m, ψ̇ = U / R = 0.0927
    // rad/s (clockwise: positive). The tyres' slip (α_s = 0.1 rad for μN)
    // lets the vehicle understeer a little: within 5 %.
    let tyres = Tyres {
        steer: 0.05,
        ..Tyres::rolling(0.015)
    };
    let state = State::at_separation(origin(0.0), 5.0, 0.0, 0.0);
    let options = Options {
        max_time: 3.0,
        ..Options::default()
    };
    let path = simulate(&car(), &tyres, &Ground::level(0.75), state, &options).unwrap();
    let end = path.end;
    let expected = end.rest.speed() * 0.05f64.tan() / 2.7;
    assert!(end.rest.yaw_rate > 0.0);
    assert!(
        (end.rest.yaw_rate - expected).abs() < 0.05 * expected,
        "{} vs {expected}",
        end.rest.yaw_rate
    );
    // It turned right: Y grew (Y is 90° clockwise from X).
    assert!(end.rest.y > 0.0);
}
