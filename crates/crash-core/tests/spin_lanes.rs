//! The revised spin solution in four SIMD lanes (`spin::solve_revised_x4`)
//! and in two (`spin::solve_revised_x2`, the same code in `f64x2`)
//! against scalar solves (`spin::solve_revised`): the same result bit
//! for bit in every lane (every field's `f64::to_bits`, the rounds, the
//! convergence flag, the error), over random run-outs across the accepted
//! ranges: spin angles from 0 to well over 360° of either sign, short and
//! long spin and final distances, friction, braking (0 included), a final
//! drag, caps up to and above the paper's.
//!
//! The lanes of one call are drawn independently, so that lanes finish at
//! very different rounds, error while others go on, or do not spin at
//! all; `lanes_cover_errors_slides_and_uneven_rounds` checks that the
//! random run-outs reach those situations (else the property would hold
//! trivially).

use crash_core::case::Trajectory;
use crash_core::spin::{solve_revised, solve_revised_x2, solve_revised_x4, RevisedRunout, Runout, RunoutError};
use crash_core::units::DEGREE;
use proptest::prelude::*;
use proptest::strategy::ValueTree;
use proptest::test_runner::TestRunner;

/// One run-out and the vehicle's k, λ, and the cap.
#[derive(Clone, Debug)]
struct Input {
    trajectory: Trajectory,
    yaw_radius: f64,
    lever: f64,
    rho_cap: f64,
}

fn log_uniform(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    (lo.ln()..hi.ln()).prop_map(f64::exp)
}

fn input() -> impl Strategy<Value = Input> {
    let angle = prop_oneof![
        1 => Just(0.0),
        6 => 0.5f64..1080.0,
        3 => log_uniform(0.01, 1080.0),
    ];
    let sign = prop_oneof![Just(1.0), Just(-1.0)];
    let spin_distance = prop_oneof![(0.05f64..80.0), log_uniform(0.01, 80.0)];
    let final_distance = prop_oneof![2 => Just(0.0), 5 => 0.0f64..25.0, 1 => log_uniform(1e-4, 1.0)];
    let braking = prop_oneof![1 => Just(0.0), 1 => Just(1.0), 8 => 0.01f64..1.0];
    let final_drag = prop_oneof![
        8 => Just(None),
        2 => (0.02f64..1.2).prop_map(Some),
        1 => Just(Some(0.0)),
    ];
    let rho_cap = prop_oneof![
        5 => Just(0.30),
        1 => Just(0.25),
        1 => Just(0.1),
        2 => 0.01f64..0.30,
        1 => 0.30f64..1.0,
    ];
    (
        (angle, sign, spin_distance, final_distance),
        (0.1f64..1.2, braking, final_drag),
        (0.8f64..1.8, 1.0f64..1.8, rho_cap),
    )
        .prop_map(
            |((angle, sign, spin_distance, final_distance), (friction, braking, final_drag), (k, lever, rho_cap))| {
                Input {
                    trajectory: Trajectory {
                        spin_angle: angle * DEGREE * sign,
                        spin_distance,
                        final_distance,
                        friction,
                        braking,
                        final_drag,
                    },
                    yaw_radius: k,
                    lever,
                    rho_cap,
                }
            },
        )
}

fn lane(x: &Input) -> RevisedRunout<'_> {
    RevisedRunout {
        trajectory: &x.trajectory,
        yaw_radius: x.yaw_radius,
        lever: x.lever,
        rho_cap: x.rho_cap,
    }
}

fn lanes(inputs: &[Input; 4]) -> [Result<Runout, RunoutError>; 4] {
    solve_revised_x4([lane(&inputs[0]), lane(&inputs[1]), lane(&inputs[2]), lane(&inputs[3])])
}

fn scalar(x: &Input) -> Result<Runout, RunoutError> {
    solve_revised(&x.trajectory, x.yaw_radius, x.lever, x.rho_cap)
}

/// Every field's bits (a NaN's too), the method, rounds and convergence.
fn bits(r: &Result<Runout, RunoutError>) -> Result<(String, [u64; 8], u32, bool), RunoutError> {
    r.as_ref().map_err(|e| *e).map(|r| {
        (
            format!("{:?}", r.method),
            [
                r.separation_speed,
                r.yaw_rate,
                r.spin_time,
                r.post_spin_speed,
                r.post_spin_time,
                r.rho_star,
                r.endwise_time,
                0.0,
            ]
            .map(f64::to_bits),
            r.iterations,
            r.converged,
        )
    })
}

/// The lanes' results (four lanes, and two and two) against the scalar's;
/// `Err` names the first lane that differs.
fn compare(inputs: &[Input; 4]) -> Result<[Result<Runout, RunoutError>; 4], String> {
    let four = lanes(inputs);
    let [a, b] = solve_revised_x2([lane(&inputs[0]), lane(&inputs[1])]);
    let [c, d] = solve_revised_x2([lane(&inputs[2]), lane(&inputs[3])]);
    let pairs = [a, b, c, d];
    for (l, x) in inputs.iter().enumerate() {
        let want = scalar(x);
        for (kind, got) in [("four", &four[l]), ("two", &pairs[l])] {
            if bits(got) != bits(&want) {
                return Err(format!(
                    "lane {l} of {kind} of {inputs:?}: lanes {got:?}, scalar {want:?}"
                ));
            }
        }
    }
    Ok(four)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(20_000))]

    #[test]
    fn four_lanes_equal_four_scalar_solves(a in input(), b in input(), c in input(), d in input()) {
        let inputs = [a, b, c, d];
        if let Err(message) = compare(&inputs) {
            prop_assert!(false, "{}", message);
        }
    }

    /// The same run-out in every lane, and with one lane changed.
    #[test]
    fn repeated_lanes_equal_the_scalar(a in input(), b in input(), lane in 0usize..4) {
        let mut inputs = [a.clone(), a.clone(), a.clone(), a];
        if let Err(message) = compare(&inputs) {
            prop_assert!(false, "{}", message);
        }
        inputs[lane] = b;
        if let Err(message) = compare(&inputs) {
            prop_assert!(false, "{}", message);
        }
    }
}

#[test]
fn lanes_cover_errors_slides_and_uneven_rounds() {
    let mut runner = TestRunner::deterministic();
    let strategy = [input(), input(), input(), input()];
    let (mut no_root, mut negative, mut no_deceleration, mut slides, mut unconverged) = (0, 0, 0, 0, 0);
    let (mut uneven, mut error_beside_rounds, mut many_rounds) = (0, 0, 0);
    for _ in 0..50_000 {
        let inputs = strategy.new_tree(&mut runner).unwrap().current();
        let four = compare(&inputs).unwrap_or_else(|m| panic!("{m}"));
        let rounds: Vec<u32> = four
            .iter()
            .filter_map(|r| r.as_ref().ok())
            .map(|r| r.iterations)
            .collect();
        for r in &four {
            match r {
                Err(RunoutError::NoRealRoot) => no_root += 1,
                Err(RunoutError::NegativeSpeed) => negative += 1,
                Err(RunoutError::NoFinalDeceleration) => no_deceleration += 1,
                Ok(r) if r.iterations == 0 => slides += 1,
                Ok(r) if !r.converged => unconverged += 1,
                Ok(_) => {}
            }
        }
        let (lo, hi) = (rounds.iter().min(), rounds.iter().max());
        if let (Some(lo), Some(hi)) = (lo, hi) {
            if hi - lo >= 5 {
                uneven += 1;
            }
            if *hi >= 10 {
                many_rounds += 1;
            }
            if four.iter().any(Result::is_err) && *hi >= 3 {
                error_beside_rounds += 1;
            }
        }
    }
    println!(
        "no root {no_root}, negative speed {negative}, no deceleration {no_deceleration}, slides {slides}, \
         unconverged {unconverged}; calls with rounds 5 or more apart {uneven}, with a lane of 10 rounds or \
         more {many_rounds}, with an error beside a lane of 3 rounds or more {error_beside_rounds}"
    );
    assert!(
        negative > 100 && no_deceleration > 100 && slides > 100,
        "errors and slides are reached"
    );
    assert!(
        uneven > 1000 && many_rounds > 10 && error_beside_rounds > 1000,
        "uneven lanes are reached"
    );
}
