//! Sensitivities against analytic derivatives and against finite
//! differences computed here independently; the range method against
//! brute force.

mod common;

use crash_core::case::{Case, Trajectory};
use crash_core::reconstruct::reconstruct;
use crash_core::uncertain::{Distribution, Target};
use crash_core::units::{DEGREE, FOOT, G, MPH, POUND_MASS};
use crash_mc::sensitivity;

fn effect<'a>(s: &'a sensitivity::Sensitivity, output: &str, input: &str) -> &'a sensitivity::Effect {
    let o = s.outputs.iter().find(|o| o.name == output).unwrap();
    o.effects.iter().find(|e| e.path == input).unwrap()
}

#[test]
fn derivative_of_a_slide_speed_with_respect_to_friction_is_analytic() {
    // Pure slide (ψ_s = 0) with braking θ and no final translation:
    // U = √(2 θ μ g s) (1.1), so ∂U/∂μ = θ g s / U.
    let (theta, mu, s) = (0.8, 0.7, 40.0 * FOOT);
    let mut case: Case = common::intersection();
    case.vehicles[0].trajectory = Some(Trajectory {
        spin_angle: 0.0,
        spin_distance: s,
        final_distance: 0.0,
        friction: mu,
        braking: theta,
        final_drag: None,
    });
    let t = Target::Friction(0);
    let d = common::normal(&case, t, 0.05, 0.1, 1.5);
    common::give(&mut case, t, d);
    let sens = sensitivity(&case).unwrap();
    let e = effect(&sens, "vehicle[1].separation_speed", "vehicle[1].trajectory.friction");
    let u = (2.0 * theta * mu * G * s).sqrt();
    let exact = theta * G * s / u / MPH; // mph per unit of μ
    approx::assert_relative_eq!(e.derivative.unwrap(), exact, max_relative = 1e-6);
    assert_eq!(e.derivative_unit, "mph");
    approx::assert_relative_eq!(e.per_sd.unwrap(), exact * 0.05, max_relative = 1e-6);
    // The only input: all of the first-order variance.
    approx::assert_relative_eq!(e.share.unwrap(), 1.0);
}

#[test]
fn derivatives_match_independent_finite_differences() {
    let case = common::intersection_ten_inputs();
    let sens = sensitivity(&case).unwrap();
    // ∂(impact speed of vehicle 2)/∂(spin distance of vehicle 1) by a
    // central difference of ±0.001 m written into the case here.
    let h = 0.001;
    let at = |ds: f64| {
        let mut c = case.clone();
        c.vehicles[0].trajectory.as_mut().unwrap().spin_distance += ds;
        reconstruct(&c).site.vehicles[1].impact_speed.unwrap()
    };
    let d = (at(h) - at(-h)) / (2.0 * h) * FOOT / MPH; // mph/ft
    let e = effect(&sens, "vehicle[2].impact_speed", "vehicle[1].trajectory.spin_distance");
    assert_eq!(e.derivative_unit, "mph/ft");
    approx::assert_relative_eq!(e.derivative.unwrap(), d, max_relative = 1e-4);

    // ∂(damage delta-V of vehicle 1)/∂(weight of vehicle 1), mph/lb.
    let h = 0.01;
    let at = |dm: f64| {
        let mut c = case.clone();
        c.vehicles[0].body.mass += dm;
        reconstruct(&c).damage.vehicles[0].delta_v.unwrap()
    };
    let d = (at(h) - at(-h)) / (2.0 * h) * POUND_MASS / MPH;
    let e = effect(&sens, "vehicle[1].delta_v_damage", "vehicle[1].weight");
    assert_eq!(e.derivative_unit, "mph/lb");
    approx::assert_relative_eq!(e.derivative.unwrap(), d, max_relative = 1e-4);

    // Shares: a partition of the first-order variance, largest first.
    for o in sens.outputs.iter().filter(|o| o.linear_sd.is_some_and(|s| s > 0.0)) {
        let shares: Vec<f64> = o.effects.iter().filter_map(|e| e.share).collect();
        approx::assert_relative_eq!(shares.iter().sum::<f64>(), 1.0, max_relative = 1e-12);
        assert!(shares.windows(2).all(|w| w[0] >= w[1]), "{}", o.name);
        // linear sd² = Σ (per_sd)²
        let sum: f64 = o.effects.iter().filter_map(|e| e.per_sd).map(|x| x * x).sum();
        approx::assert_relative_eq!(o.linear_sd.unwrap().powi(2), sum, max_relative = 1e-9, epsilon = 1e-300);
    }
}

#[test]
fn range_method_equals_brute_force_on_three_inputs() {
    // Three inputs: friction of vehicle 1 (normal: mean ± 2 sd), spin
    // distance of vehicle 2 (uniform: its bounds), approach course of
    // vehicle 2 (triangular: its bounds); brute force over the 8 corners,
    // each field written directly into a copy of the case.
    let mut case = common::intersection();
    let f0 = 0.75;
    common::give(
        &mut case,
        Target::Friction(0),
        Distribution::Normal {
            mean: f0,
            sd: 0.04,
            min: 0.0,
            max: 0.8,
        },
    );
    let s0 = 27.0 * FOOT;
    common::give(
        &mut case,
        Target::SpinDistance(1),
        Distribution::Uniform {
            min: s0 - 2.0 * FOOT,
            max: s0 + 1.0 * FOOT,
        },
    );
    let c0 = -90.0 * DEGREE;
    common::give(
        &mut case,
        Target::ApproachCourse(1),
        Distribution::Triangular {
            min: c0 - 3.0 * DEGREE,
            mode: c0,
            max: c0 + 2.0 * DEGREE,
        },
    );
    let sens = sensitivity(&case).unwrap();
    assert_eq!(sens.corners, 8);
    assert!(!sens.corners_sampled);
    // Normal: mean ± 2 sd = [0.67, 0.83], clipped to its bound 0.8.
    let frictions = [f0 - 0.08, 0.8];
    let spins = [s0 - 2.0 * FOOT, s0 + 1.0 * FOOT];
    let courses = [c0 - 3.0 * DEGREE, c0 + 2.0 * DEGREE];
    for (name, get, factor) in [
        (
            "vehicle[1].impact_speed",
            (|r: &crash_core::reconstruct::Reconstruction| r.site.vehicles[0].impact_speed) as fn(&_) -> _,
            MPH,
        ),
        ("vehicle[2].delta_v", |r| r.site.vehicles[1].delta_v, MPH),
        ("restitution.site", |r| r.site.restitution, 1.0),
    ] {
        let mut lo = f64::INFINITY;
        let mut hi = f64::NEG_INFINITY;
        for f in frictions {
            for s in spins {
                for c in courses {
                    let mut x = case.clone();
                    x.vehicles[0].trajectory.as_mut().unwrap().friction = f;
                    x.vehicles[1].trajectory.as_mut().unwrap().spin_distance = s;
                    x.vehicles[1].approach_course = c;
                    let y = get(&reconstruct(&x)).unwrap() / factor;
                    lo = lo.min(y);
                    hi = hi.max(y);
                }
            }
        }
        let r = sens
            .outputs
            .iter()
            .find(|o| o.name == name)
            .unwrap()
            .range
            .as_ref()
            .unwrap();
        approx::assert_relative_eq!(r.min, lo, max_relative = 1e-12);
        approx::assert_relative_eq!(r.max, hi, max_relative = 1e-12);
        assert_eq!(r.corners_with_value, 8);
    }
}

#[test]
fn beyond_sixteen_ranged_inputs_corners_are_sampled() {
    // 12 crush points, 2 frictions, 2 spin distances, 2 weights: 18 inputs.
    let mut case = common::intersection();
    for i in 0..2 {
        for k in 0..6 {
            let t = Target::Crush(i, k);
            let d = common::normal(&case, t, 0.02, 0.0, f64::INFINITY);
            common::give(&mut case, t, d);
        }
        let t = Target::Friction(i);
        let d = common::normal(&case, t, 0.05, 0.1, 1.5);
        common::give(&mut case, t, d);
        let t = Target::SpinDistance(i);
        let d = common::normal(&case, t, 0.3, 0.0, f64::INFINITY);
        common::give(&mut case, t, d);
        let t = Target::Mass(i);
        let m = t.get(&case).unwrap();
        let d = Distribution::Uniform {
            min: 0.97 * m,
            max: 1.03 * m,
        };
        common::give(&mut case, t, d);
    }
    let sens = sensitivity(&case).unwrap();
    assert!(sens.corners_sampled);
    assert_eq!(sens.corners, sensitivity::SAMPLED_CORNERS);
    let note = sens.note.as_deref().unwrap();
    assert!(note.contains("18 ranged inputs"), "{note}");
    // Every sampled extreme lies within the corners' possible values: the
    // nominal impact speed is inside the range found.
    let o = sens
        .outputs
        .iter()
        .find(|o| o.name == "vehicle[1].impact_speed")
        .unwrap();
    let r = o.range.as_ref().unwrap();
    assert!(r.min < o.nominal.unwrap() && o.nominal.unwrap() < r.max);
}
