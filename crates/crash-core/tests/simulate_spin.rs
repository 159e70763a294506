//! The run-out simulation against the spin analysis (issue 18): over the
//! range of 1.2–1.9 (ψ_s 30–720°, θ 0–1, two frictions, two spin
//! distances), simulate from the separation state that `spin::solve_revised`
//! finds and compare the simulated rotation and distance with the ψ_s and
//! s_s it was given. Neither model is the truth: the table says where they
//! agree. `cargo test -p crash-core --test simulate_spin -- --nocapture`
//! prints the table that docs/simulation.md shows.

use crash_core::case::{LeverArm, Trajectory};
use crash_core::scene::{Point, Pose};
use crash_core::simulate::{simulate_end, Body, Ground, Options, State, Tyres, TRACK_ALLOWANCE};
use crash_core::spin::{lever_arm, solve_revised, PAPER_RHO_CAP};
use crash_core::units::{DEGREE, INCH, POUND_MASS};

/// The sedan of examples/intersection.toml: 3000 lb, a = 42 in, b = 62 in,
/// k = 50 in, 70 in wide.
fn sedan() -> (Body, f64, f64) {
    let (mass, a, b, k, width) = (3000.0 * POUND_MASS, 42.0 * INCH, 62.0 * INCH, 50.0 * INCH, 70.0 * INCH);
    let body = Body {
        mass,
        yaw_inertia: mass * k * k,
        front_axle: a,
        rear_axle: b,
        track: width - TRACK_ALLOWANCE,
    };
    (body, k, lever_arm(LeverArm::Mean, a, b))
}

/// One row: the spin analysis's answer and what the simulation makes of it.
struct Row {
    psi: f64,
    theta: f64,
    mu: f64,
    s_s: f64,
    u_s: f64,
    yaw: f64,
    rot_ratio: [f64; 2],
    dist_ratio: [f64; 2],
}

fn rows() -> Vec<Row> {
    let (body, k, lever) = sedan();
    let mut out = Vec::new();
    for mu in [0.4, 0.75] {
        for s_s in [10.0, 25.0] {
            for psi in [30.0, 90.0, 180.0, 360.0, 540.0, 720.0] {
                for theta in [0.0, 0.25, 0.5, 1.0] {
                    let t = Trajectory {
                        spin_angle: psi * DEGREE,
                        spin_distance: s_s,
                        final_distance: 0.0,
                        friction: mu,
                        braking: theta,
                        final_drag: None,
                    };
                    let Ok(r) = solve_revised(&t, k, lever, PAPER_RHO_CAP) else {
                        continue;
                    };
                    let tyres = Tyres::from_case(theta, mu);
                    let mut rot_ratio = [0.0; 2];
                    let mut dist_ratio = [0.0; 2];
                    // Sideslip at separation 0 (moving endwise) and 90°
                    // (broadside): the spin analysis does not say which.
                    for (j, beta) in [0.0, 90.0 * DEGREE].into_iter().enumerate() {
                        let start = Pose {
                            at: Point::new(0.0, 0.0),
                            heading: 0.0,
                        };
                        let state = State::at_separation(start, r.separation_speed, beta, r.yaw_rate);
                        let end = simulate_end(&body, &tyres, &Ground::level(mu), state, &Options::default()).unwrap();
                        assert!(end.stopped, "ψ {psi} θ {theta} μ {mu}: not at rest");
                        rot_ratio[j] = end.rotation / t.spin_angle;
                        dist_ratio[j] = end.distance / s_s;
                    }
                    out.push(Row {
                        psi,
                        theta,
                        mu,
                        s_s,
                        u_s: r.separation_speed,
                        yaw: r.yaw_rate,
                        rot_ratio,
                        dist_ratio,
                    });
                }
            }
        }
    }
    out
}

#[test]
fn agreement_table_over_the_spin_fit_range() {
    let rows = rows();
    println!("| μ | s_s (m) | ψ_s (°) | θ | U_s (m/s) | ψ̇_s (°/s) | rotation sim/ψ_s, β 0° | β 90° | distance sim/s_s, β 0° | β 90° |");
    println!("|---|---|---|---|---|---|---|---|---|---|");
    for r in &rows {
        println!(
            "| {} | {} | {} | {} | {:.1} | {:.0} | {:.2} | {:.2} | {:.2} | {:.2} |",
            r.mu,
            r.s_s,
            r.psi,
            r.theta,
            r.u_s,
            r.yaw.to_degrees(),
            r.rot_ratio[0],
            r.rot_ratio[1],
            r.dist_ratio[0],
            r.dist_ratio[1]
        );
    }
    // Every solvable spin of the range simulates to rest and spins the same
    // way; the comparison itself is reported, not asserted (neither is the truth).
    assert!(rows.len() >= 80, "{} rows", rows.len());
    for r in &rows {
        assert!(r.rot_ratio.iter().all(|x| x.is_finite() && *x > 0.0));
        assert!(r.dist_ratio.iter().all(|x| x.is_finite() && *x > 0.0));
    }
}
