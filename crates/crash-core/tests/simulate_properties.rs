//! The run-out simulation and its inverse over the accepted input ranges
//! (issue 18), against a deliberately plain reference written here from
//! docs/simulation.md's model, not from the library's code:
//!
//! - forward: the library's rest pose against a fixed 1 ms RK4 of the same
//!   equations (no step control, no cached sines), within the stated error
//!   of the step (1 cm, 0.01°, docs/simulation.md);
//! - energy: the work of the tyre forces equals the kinetic energy lost;
//! - inverse: from a random separation state's simulated rest pose,
//!   `solve_separation` either says it failed or gives a state that a fresh
//!   simulation brings to that rest pose within its tolerance; and where
//!   the problem is well posed (θ ≥ 0.2) it recovers the state.
//!
//! Failing seeds are kept in `proptest-regressions/simulate_properties.txt`.

use crash_core::scene::{Point, Pose};
use crash_core::simulate::{simulate_end, solve_separation, Body, Ground, InverseOptions, Options, State, Tyres};
use proptest::prelude::*;
use std::f64::consts::PI;

const G: f64 = 9.80665;

/// A plain transcription of the model of docs/simulation.md: four tyres at
/// (±a, ±t/2) with static loads, F = θ F_locked + (1 − θ) F_rolling,
/// Coulomb friction regularised at ε = 0.1 m/s, α_s = 0.1 rad, level ground,
/// no steer. State: [X, Y, ψ, u, v, r].
struct Plain {
    m: f64,
    i: f64,
    wheels: [(f64, f64, f64); 4],
    mu: f64,
    theta: f64,
    f_r: f64,
}

impl Plain {
    fn new(body: &Body, tyres: &Tyres, mu: f64) -> Plain {
        let l = body.front_axle + body.rear_axle;
        let nf = 0.5 * body.mass * G * body.rear_axle / l;
        let nr = 0.5 * body.mass * G * body.front_axle / l;
        let (a, b, h) = (body.front_axle, body.rear_axle, 0.5 * body.track);
        Plain {
            m: body.mass,
            i: body.yaw_inertia,
            wheels: [(a, h, nf), (a, -h, nf), (-b, h, nr), (-b, -h, nr)],
            mu,
            theta: tyres.braking[0],
            f_r: tyres.rolling_resistance,
        }
    }

    fn rates(&self, s: [f64; 6]) -> [f64; 6] {
        let [_, _, psi, u, v, r] = s;
        let eps = 0.1;
        let (mut fx, mut fy, mut mz) = (0.0, 0.0, 0.0);
        for &(x, y, n) in &self.wheels {
            // Contact point velocity in body axes: (u − r y, v + r x).
            let vl = u - r * y;
            let vt = v + r * x;
            let locked_l = -self.mu * n * vl / (vl * vl + vt * vt + eps * eps).sqrt();
            let locked_t = -self.mu * n * vt / (vl * vl + vt * vt + eps * eps).sqrt();
            let rolling_l = -self.f_r * n * vl / (vl * vl + eps * eps).sqrt();
            let rolling_t = -self.mu * n * vt / (vt * vt + (0.1 * vl).powi(2) + eps * eps).sqrt();
            let tx = self.theta * locked_l + (1.0 - self.theta) * rolling_l;
            let ty = self.theta * locked_t + (1.0 - self.theta) * rolling_t;
            fx += tx;
            fy += ty;
            mz += x * ty - y * tx;
        }
        [
            u * psi.cos() - v * psi.sin(),
            u * psi.sin() + v * psi.cos(),
            r,
            fx / self.m + r * v,
            fy / self.m - r * u,
            mz / self.i,
        ]
    }

    /// Fixed-step RK4 at 1 ms until speed and |r| k are below 5 mm/s.
    fn rest(&self, s0: [f64; 6], k: f64) -> ([f64; 6], f64) {
        let h = 1e-3;
        let mut s = s0;
        let mut t = 0.0;
        let add = |a: [f64; 6], d: [f64; 6], f: f64| -> [f64; 6] { std::array::from_fn(|j| a[j] + f * d[j]) };
        while (s[3].hypot(s[4]) >= 0.005 || s[5].abs() * k >= 0.005) && t < 600.0 {
            let k1 = self.rates(s);
            let k2 = self.rates(add(s, k1, h / 2.0));
            let k3 = self.rates(add(s, k2, h / 2.0));
            let k4 = self.rates(add(s, k3, h));
            s = std::array::from_fn(|j| s[j] + h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]));
            t += h;
        }
        (s, t)
    }
}

fn body_strategy() -> impl Strategy<Value = Body> {
    // Passenger cars to light trucks: 800–3000 kg, a 0.9–1.6 m, b 1.1–1.9 m,
    // k 0.9–1.6 m, track 1.3–1.75 m.
    (800.0..3000.0f64, 0.9..1.6f64, 1.1..1.9f64, 0.9..1.6f64, 1.3..1.75f64).prop_map(|(m, a, b, k, t)| Body {
        mass: m,
        yaw_inertia: m * k * k,
        front_axle: a,
        rear_axle: b,
        track: t,
    })
}

fn origin(heading: f64) -> Pose {
    Pose {
        at: Point::new(0.0, 0.0),
        heading,
    }
}

/// A run-out of the forward properties: the body, U 1–25 m/s, the sideslip
/// (any), ψ̇ ±8 rad/s, θ 0–1, μ 0.3–1.
fn run_out_strategy() -> impl Strategy<Value = (Body, f64, f64, f64, f64, f64)> {
    (
        body_strategy(),
        1.0..25.0f64,
        -PI..PI,
        -8.0..8.0f64,
        0.0..=1.0f64,
        0.3..1.0f64,
    )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    /// The library's rest pose against the plain fixed-step reference, over
    /// separation speeds 1–25 m/s, any sideslip, yaw rates ±8 rad/s, θ 0–1,
    /// μ 0.3–1: within the stated error (1 cm or 1e-4 of the distance, 0.01°).
    #[test]
    fn forward_matches_a_plain_small_step_reference((body, speed, slip, yaw, theta, mu) in run_out_strategy()) {
        let tyres = Tyres::from_case(theta, mu);
        let start = State::at_separation(origin(0.0), speed, slip, yaw);
        let end = simulate_end(&body, &tyres, &Ground::level(mu), start, &Options::default()).unwrap();
        prop_assert!(end.stopped);
        let k = body.yaw_radius();
        let plain = Plain::new(&body, &tyres, mu);
        let (rest, _) = plain.rest([0.0, 0.0, 0.0, start.u, start.v, start.yaw_rate], k);
        let moved = (end.rest.x - rest[0]).hypot(end.rest.y - rest[1]);
        let turned = (end.rest.heading - rest[2]).to_degrees().abs();
        // Stated: 1 cm, or 1e-4 of the distance for the long free rolls
        // (a free-rolling car after 480 m: 3 cm).
        let allowed = 0.01f64.max(1e-4 * end.distance);
        prop_assert!(moved < allowed, "rest position {moved} m from the reference ({:?} vs {:?})", end.rest, rest);
        prop_assert!(turned < 0.01, "rest heading {turned}° from the reference");
    }

    /// Energy: the work of the tyre forces equals the kinetic energy lost, to
    /// 1e-5 of the initial energy (the stated error; the work is integrated
    /// with the motion but not error-controlled, and slow run-outs, whose
    /// energy is small beside the tolerance in metres, come nearest).
    #[test]
    fn work_equals_the_kinetic_energy_lost((body, speed, slip, yaw, theta, mu) in run_out_strategy()) {
        let tyres = Tyres::from_case(theta, mu);
        let start = State::at_separation(origin(0.4), speed, 0.4 + slip, yaw);
        let e = simulate_end(&body, &tyres, &Ground::level(mu), start, &Options::default()).unwrap();
        let lost = e.initial_energy - e.final_energy;
        prop_assert!((e.work - lost).abs() < 1e-5 * e.initial_energy, "work {} vs {lost}", e.work);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// The inverse from a simulated rest pose: when it claims success, a
    /// fresh simulation from its answer stops within its tolerance of the
    /// rest pose; when it says it failed, the problem is ill posed (a
    /// survey to 1 cm and 0.1° would not pin the state); when it succeeds it
    /// recovers the state to what its tolerance allows.
    #[test]
    fn inverse_recovers_the_separation_state_it_was_simulated_from(
        body in body_strategy(),
        speed in 4.0..22.0f64,
        slip in -3.1..3.1f64,
        yaw in -5.0..5.0f64,
        theta in 0.2..=1.0f64,
        mu in 0.4..1.0f64,
        heading in -3.1..3.1f64,
    ) {
        let tyres = Tyres::from_case(theta, mu);
        let ground = Ground::level(mu);
        let start = origin(heading);
        let truth = State::at_separation(start, speed, heading + slip, yaw);
        let end = simulate_end(&body, &tyres, &ground, truth, &Options::default()).unwrap();
        let rest = end.rest.pose();
        let o = InverseOptions::default();
        let sol = solve_separation(&body, &tyres, &ground, start, rest, None, &o).unwrap();
        // Its claim, checked by a fresh simulation from its answer.
        let again = simulate_end(
            &body,
            &tyres,
            &ground,
            State::at_separation(start, sol.speed, sol.course, sol.yaw_rate),
            &Options::default(),
        )
        .unwrap();
        let k = body.yaw_radius();
        let dx = again.rest.x - rest.at.x;
        let dy = again.rest.y - rest.at.y;
        let dpsi = again.rest.heading - rest.heading;
        let residual = (dx * dx + dy * dy + (k * dpsi).powi(2)).sqrt();
        prop_assert!((sol.residual_distance - dx.hypot(dy)).abs() < 1e-9, "reported residual is the real one");
        if sol.converged {
            prop_assert!(again.stopped);
            prop_assert!(residual <= o.tolerance, "claims success at a residual of {residual} m");
        }
        // Where a survey to 1 cm and 0.1° would pin the state to within the
        // recovery tolerances below, the problem is well posed: it must
        // succeed there. Elsewhere (long run-outs that end rolling straight,
        // whose rest pose hardly tells course from yaw rate) it may say it
        // failed, as checked above.
        let sigma = sol.uncertainty(0.01, 0.1f64.to_radians()).unwrap_or([f64::INFINITY; 3]);
        let well_posed = sigma[0] < 0.002 * speed && sigma[1] < 0.002 && sigma[2] < 0.004 * yaw.abs().max(0.5);
        if !sol.converged {
            prop_assert!(!well_posed, "no solution to a well-posed problem (σ {sigma:?}): residual {} m, {} rad after {} rounds", sol.residual_distance, sol.residual_heading, sol.rounds);
            return Ok(());
        }
        // Recovered to within what its tolerance allows: 1 %, 0.01 rad, 2 %,
        // or three times the spread a survey as close as the tolerance
        // leaves.
        let at_tol = sol.uncertainty(o.tolerance, o.tolerance / k).unwrap_or([f64::INFINITY; 3]);
        prop_assert!((sol.speed - speed).abs() < (0.01 * speed).max(3.0 * at_tol[0]), "U {} vs {speed}", sol.speed);
        let dnu = (sol.course - truth.course()).rem_euclid(std::f64::consts::TAU);
        let dnu = dnu.min(std::f64::consts::TAU - dnu);
        prop_assert!(dnu < 0.01f64.max(3.0 * at_tol[1]), "ν {} vs {}", sol.course, truth.course());
        prop_assert!((sol.yaw_rate - yaw).abs() < (0.02 * yaw.abs().max(0.5)).max(3.0 * at_tol[2]), "ψ̇ {} vs {yaw}", sol.yaw_rate);
    }
}

/// The forward property's sweep at scale, for the figure docs/simulation.md
/// states: N run-outs (default 100 000, about five minutes) drawn from the
/// property's own strategy by proptest's deterministic runner (a fixed
/// seed), against the plain reference; prints the largest heading and
/// position errors at the default tolerance.
/// `N=100000 cargo test -p crash-core --test simulate_properties -- --ignored --nocapture`
#[test]
#[ignore = "a sweep for the documented figure, minutes long"]
fn forward_error_over_many_run_outs() {
    use proptest::strategy::ValueTree;
    use proptest::test_runner::TestRunner;
    let n: usize = std::env::var("N").ok().and_then(|v| v.parse().ok()).unwrap_or(100_000);
    let (strategy, mut runner) = (run_out_strategy(), TestRunner::deterministic());
    let (mut worst_moved, mut worst_turned) = (0.0f64, 0.0f64);
    for _ in 0..n {
        let (body, speed, slip, yaw, theta, mu) = strategy.new_tree(&mut runner).expect("a run-out").current();
        let tyres = Tyres::from_case(theta, mu);
        let start = State::at_separation(origin(0.0), speed, slip, yaw);
        let end = simulate_end(&body, &tyres, &Ground::level(mu), start, &Options::default()).unwrap();
        let (rest, _) =
            Plain::new(&body, &tyres, mu).rest([0.0, 0.0, 0.0, start.u, start.v, start.yaw_rate], body.yaw_radius());
        let moved = (end.rest.x - rest[0]).hypot(end.rest.y - rest[1]);
        worst_moved = worst_moved.max(moved / 0.01f64.max(1e-4 * end.distance));
        worst_turned = worst_turned.max((end.rest.heading - rest[2]).to_degrees().abs());
    }
    println!("{n} run-outs: largest heading error {worst_turned:.5}°, largest position error {worst_moved:.3} of the allowed");
    assert!(worst_turned < 0.01 && worst_moved < 1.0);
}
