//! The recorder's equations (issue 12) over random inputs, against plain
//! references written here, not from the library's code:
//!
//! - `impact_speed_from_recorded`: the recorded speed is the impact speed
//!   plus what the deceleration took off in the time (v = U + a t);
//! - `body_components`: rotating the components back to space gives the
//!   speed change vector a force from the PDOF makes;
//! - `impact_speed_with_known` and `speeds_with_known_and_course`: a
//!   collision made forward (random speeds, courses, masses and an impulse
//!   that conserves momentum) is recovered, with no residual.
//!
//! Failing seeds would be kept in `edr_properties.proptest-regressions`.

use crash_core::edr::{body_components, impact_speed_from_recorded};
use crash_core::momentum::{impact_speed_with_known, speeds_with_known_and_course};
use proptest::prelude::*;

/// A speed change made by a plain impulse exchange: both vehicles'
/// momentum before, an impulse J (vector) on vehicle 1 and −J on vehicle 2.
#[derive(Debug)]
struct Forward {
    masses: [f64; 2],
    courses: [f64; 2],
    speeds: [f64; 2],
    separation: [(f64, f64); 2],
}

fn forward(masses: [f64; 2], courses: [f64; 2], speeds: [f64; 2], impulse: (f64, f64)) -> Forward {
    let v = |i: usize| (speeds[i] * courses[i].cos(), speeds[i] * courses[i].sin());
    let (v1, v2) = (v(0), v(1));
    let after1 = (v1.0 + impulse.0 / masses[0], v1.1 + impulse.1 / masses[0]);
    let after2 = (v2.0 - impulse.0 / masses[1], v2.1 - impulse.1 / masses[1]);
    let polar = |(x, y): (f64, f64)| (x.hypot(y), y.atan2(x));
    Forward {
        masses,
        courses,
        speeds,
        separation: [polar(after1), polar(after2)],
    }
}

fn collision() -> impl Strategy<Value = Forward> {
    (
        (700.0..3200.0f64, 700.0..3200.0f64),
        (-3.1..3.1f64, 0.35..2.8f64),
        (0.0..35.0f64, 0.0..35.0f64),
        (-40_000.0..40_000.0f64, -40_000.0..40_000.0f64),
    )
        .prop_map(|((m1, m2), (c1, apart), (u1, u2), j)| forward([m1, m2], [c1, c1 + apart], [u1, u2], j))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn a_recorded_speed_is_the_impact_speed_plus_the_braking(
        u in 0.0..60.0f64, t in 0.0..5.0f64, a in 0.0..19.6f64,
    ) {
        // Forward: a vehicle at U at impact was at U + a t, t seconds before.
        let recorded = u + a * t;
        let back = impact_speed_from_recorded(recorded, t, a);
        prop_assert!((back - u).abs() <= 1e-12 * recorded.max(1.0), "{back} vs {u}");
        // Never negative: a recording that would have stopped first gives 0.
        prop_assert!(impact_speed_from_recorded(u, t, a) >= 0.0);
    }

    #[test]
    fn body_components_rotate_back_to_the_force(dv in 0.0..40.0f64, pdof in -3.0..3.0f64, heading in -3.0..3.0f64) {
        // The force comes from `pdof` (body axes, clockwise from ahead), so
        // the velocity change in space points to heading + pdof + π.
        let (x, y) = body_components(dv, pdof);
        let to = heading + pdof + std::f64::consts::PI;
        let space = (dv * to.cos(), dv * to.sin());
        // Body axes in space: x along the heading, y 90° clockwise of it.
        let back = (
            x * heading.cos() - y * heading.sin(),
            x * heading.sin() + y * heading.cos(),
        );
        prop_assert!((back.0 - space.0).abs() < 1e-9 && (back.1 - space.1).abs() < 1e-9);
        prop_assert!((x.hypot(y) - dv).abs() < 1e-9);
    }

    #[test]
    fn momentum_with_a_known_speed_recovers_the_other(f in collision(), known in 0usize..2) {
        let (u, residual) = impact_speed_with_known(f.separation, f.courses, f.masses, known, f.speeds[known]);
        let scale = 1e-9 * (1.0 + f.speeds[0] + f.speeds[1] + f.separation[0].0 + f.separation[1].0);
        prop_assert!((u - f.speeds[1 - known]).abs() < scale, "{u} vs {}", f.speeds[1 - known]);
        prop_assert!(residual.abs() < scale, "residual {residual}");
        // A known speed wrong by δ leaves δ (M_k/M_m) |sin(ν_k − ν_m)| across.
        let delta = 1.5;
        let (_, off) = impact_speed_with_known(f.separation, f.courses, f.masses, known, f.speeds[known] + delta);
        let expect = delta * f.masses[known] / f.masses[1 - known] * (f.courses[0] - f.courses[1]).sin().abs();
        prop_assert!((off.abs() - expect).abs() < 1e-9 * (1.0 + expect) + scale, "{off} vs {expect}");
    }

    #[test]
    fn a_missing_separation_speed_follows_from_a_known_impact_speed(
        f in collision(), known in 0usize..2, missing in 0usize..2,
    ) {
        let m = 1 - known;
        let mut sep = f.separation;
        let truth = sep[missing].0;
        sep[missing].0 = f64::NAN;
        // Ill-posed when the missing separation is along the other's
        // approach: then there is no answer, or a poorly conditioned one.
        let sine = (f.separation[missing].1 - f.courses[m]).sin().abs();
        prop_assume!(truth > 0.5 && sine > 0.05);
        let (u_m, u_s) = speeds_with_known_and_course(sep, f.courses, f.masses, known, f.speeds[known], missing)
            .expect("a solution");
        let scale = 1e-8 * (1.0 + f.speeds[0] + f.speeds[1] + truth) / sine;
        prop_assert!((u_m - f.speeds[m]).abs() < scale, "U_o {u_m} vs {}", f.speeds[m]);
        prop_assert!((u_s - truth).abs() < scale, "U_s {u_s} vs {truth}");
    }
}

#[test]
fn a_missing_separation_along_the_other_approach_has_no_solution() {
    // Vehicle 2 (course 90°) separating on 90° too: e_m ∥ e_s,2.
    let sep = [(10.0, 0.5), (f64::NAN, std::f64::consts::FRAC_PI_2)];
    let courses = [0.0, std::f64::consts::FRAC_PI_2];
    assert!(speeds_with_known_and_course(sep, courses, [1000.0, 1500.0], 0, 12.0, 1).is_none());
}
