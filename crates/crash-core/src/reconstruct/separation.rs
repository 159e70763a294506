//! Separation state of each vehicle from its run-out (eqs. 1.1–1.9).

use super::{Notes, Separation};
use crate::case::{Case, Mode};
use crate::spin;
use crate::trig;
use crate::warning::Code;

/// Separation state of both vehicles: run-out solution, U_s, ψ̇_s, ν_s
/// (one combined run-out when they did not separate: see `together`).
pub(super) fn separation(case: &Case, out: &mut [Separation; 2], notes: &mut Notes) {
    *out = Default::default();
    for (i, o) in out.iter_mut().enumerate() {
        vehicle(case, i, o, notes);
    }
    if case.together {
        together(case, out, notes);
    }
}

/// Separation state of one vehicle: run-out solution, U_s, ψ̇_s.
fn vehicle(case: &Case, i: usize, out: &mut Separation, notes: &mut Notes) {
    let v = &case.vehicles[i];
    if v.fixed {
        return;
    }
    out.course = v.separation_course;
    if case.together {
        return; // one combined run-out: see `together`
    }
    let lever = spin::lever_arm(case.options.lever_arm, v.body.front_axle, v.body.rear_axle);
    runout(case, i, v.body.yaw_radius, lever, out, notes);
}

/// Solve vehicle i's trajectory with the given yaw radius and lever arm.
fn runout(case: &Case, i: usize, yaw_radius: f64, lever: f64, out: &mut Separation, notes: &mut Notes) {
    let v = &case.vehicles[i];
    let n = i + 1;
    if let Some(t) = &v.trajectory {
        let solved = match case.mode {
            Mode::Revised => spin::solve_revised(t, yaw_radius, lever, case.options.rho_cap),
            Mode::Crash3 => spin::solve_crash3(t, yaw_radius, lever),
        };
        match solved {
            Ok(r) => {
                if !r.converged {
                    notes.warn(Code::SpinNotConverged, |_| {
                        format!(
                            "vehicle {n}: the ρ* iteration did not converge in {} rounds; result kept",
                            r.iterations
                        )
                    });
                }
                if r.method == spin::RunoutMethod::Spin && r.spin_time < r.endwise_time {
                    notes.warn(
                        Code::SpinOutsideFit,
                        |_| format!(
                            "vehicle {n}: endwise time t1 = {:.2} s exceeds the spin time T = {:.2} s (t2 < 0): a large spin with heavy braking lies outside the SMAC fit (1.4–1.6)",
                            r.endwise_time, r.spin_time
                        ),
                    );
                }
                if r.method == spin::RunoutMethod::Spin
                    && t.spin_angle.abs() < spin::SPIN_FIT_MIN_ANGLE
                    && t.braking < 1.0
                {
                    // Below the fit's range the polynomials give about
                    // √(2μg s_s) whatever θ is, while ψ_s = 0 gives the
                    // θ-slide (issue 9, finding 2): say so, with both values.
                    let slide = spin::slide_speed(r.post_spin_speed, t.braking, t.friction, t.spin_distance);
                    notes.warn(
                        Code::SpinBelowFit,
                        |show| format!(
                            "vehicle {n}: a spin of only {} is below the range of the spin fit (20°–720°); with braking θ = {:.2} the spin solution gives {} but a slide at θμg over the same distance gives {}: the polynomials take the vehicle as sliding sideways whatever θ is. Check the spin angle and θ",
                            show.angle(t.spin_angle.abs()),
                            t.braking,
                            show.speed(r.separation_speed),
                            show.speed(slide)
                        ),
                    );
                }
                out.runout = Some(r);
            }
            Err(e) => notes.warn(
                match e {
                    spin::RunoutError::NoRealRoot | spin::RunoutError::NegativeSpeed => Code::NoSpinSolution,
                    spin::RunoutError::NoFinalDeceleration => Code::NoFinalDeceleration,
                },
                |_| format!("vehicle {n}: {e}; no separation speed from the trajectory"),
            ),
        }
    }
    out.speed = v.separation_speed.or(out.runout.map(|r| r.separation_speed));
    if let (Some(given), Some(r)) = (v.separation_speed, out.runout) {
        notes.warn(Code::SeparationSpeedGiven, |show| {
            format!(
                "vehicle {n}: the given separation speed {} is used; the trajectory gives {} (1.6a)",
                show.speed(given),
                show.speed(r.separation_speed)
            )
        });
    }
    out.yaw_rate = v.separation_yaw_rate.or(out.runout.map(|r| r.yaw_rate));
}

/// Vehicles that did not separate: one combined run-out, vehicle 1's
/// trajectory, solved for the combined body; both take its velocity.
///
/// Formula: combined yaw radius k² = Σ M_i (k_i² + d_i²) / ΣM, d_i the
/// distance of each mass centre from the combined one, placed by making the
/// two crush centroids meet at impact (headings ψ_o); lever arm the
/// mass-weighted mean of the two. Without both crush centroids, d_i = 0.
/// Reference: the paper names non-separation (Fonda's ref. 8 has its
/// auxiliary equations, not reproduced there); this is the rigid-body
/// combination of the two vehicles, an approximation stated in a warning.
fn together(case: &Case, out: &mut [Separation; 2], notes: &mut Notes) {
    let [v1, v2] = &case.vehicles;
    let m = v1.body.mass + v2.body.mass;
    let placed = |i: usize| {
        let v = &case.vehicles[i];
        super::located_centroid(case, i).map(|(x, y)| {
            let psi = super::heading(v);
            (
                x * trig::cos(psi) - y * trig::sin(psi),
                x * trig::sin(psi) + y * trig::cos(psi),
            )
        })
    };
    // Mass centre of vehicle 2 relative to vehicle 1's: c1 (in space) − c2 (in space).
    let offset = match (placed(0), placed(1)) {
        (Some(c1), Some(c2)) => Some((c1.0 - c2.0, c1.1 - c2.1)),
        _ => None,
    };
    let d = offset.map(|(x, y)| x.hypot(y)).unwrap_or(0.0);
    let (d1, d2) = (d * v2.body.mass / m, d * v1.body.mass / m);
    let k2 = (v1.body.mass * (v1.body.yaw_radius.powi(2) + d1 * d1)
        + v2.body.mass * (v2.body.yaw_radius.powi(2) + d2 * d2))
        / m;
    let lever = (v1.body.mass * spin::lever_arm(case.options.lever_arm, v1.body.front_axle, v1.body.rear_axle)
        + v2.body.mass * spin::lever_arm(case.options.lever_arm, v2.body.front_axle, v2.body.rear_axle))
        / m;
    notes.warn(
        Code::CombinedRunout,
        |show| format!(
            "the vehicles did not separate: vehicle 1's trajectory is solved for the combined body (yaw radius {}{}, lever arm {}), an approximation of the paper's non-separation case; both take its separation velocity, and 4.6c (each vehicle's own yaw rate) does not apply",
            show.length(k2.sqrt()),
            if offset.is_none() { ", mass centres taken as coincident for want of both crush centroids" } else { "" },
            show.length(lever)
        ),
    );
    if v2.trajectory.is_some() || v2.separation_speed.is_some() || v2.separation_course.is_some() {
        notes.warn(Code::SecondRunoutIgnored, |_| {
            "the vehicles did not separate: vehicle 2's own trajectory or separation data are not used".into()
        });
    }
    runout(case, 0, k2.sqrt(), lever, &mut out[0], notes);
    out[1] = out[0];
}
