//! The site branch: momentum (2.1–2.3), force angle (2.4), peak force
//! (2.5), separation at the crush centroids (2.6) and restitution (2.7).

use super::{Notes, Separation, SiteResult, SiteVehicle};
use crate::angle::wrap;
use crate::case::{Case, Mode, Vehicle};
use crate::trig;
use crate::units::DEGREE;
use crate::warning::Code;
use crate::{damage, momentum};
use std::f64::consts::PI;

/// Below this speed change (m/s, 0.1 mph) the momentum solution has no direction.
pub(super) const NO_SPEED_CHANGE: f64 = 0.1 * crate::units::MPH;

/// Impact speeds when one vehicle's is known: a stopped vehicle's 0, or a
/// recorder's when a run-out is missing (issue 12: the same solution with
/// another known speed). The other's from the total momentum along its own
/// course; any crosswise momentum left is a residual that the site data
/// should make small.
///
/// Formula: U_o,m = (M_a v_s,a + M_b v_s,b − M_k U_k e_k)·e_m / M_m, U_o,k = U_k,
/// e the unit vector of ν_o; residual the same with e_m⊥
/// ([`momentum::impact_speed_with_known`]).
/// Units: m/s, rad, kg.
/// Reference: conservation of linear momentum, as 2.1 (which it replaces
/// when one speed is known; it holds for axial impacts too).
fn known_solution(
    [v1, v2]: &[Vehicle; 2],
    separation: Velocities,
    known: Option<(usize, f64, usize)>,
    notes: &mut Notes,
) -> Option<(f64, f64)> {
    if v1.stopped && v2.stopped {
        notes.warn(Code::BothStopped, |_| {
            "both vehicles are marked stopped: there was no impact to reconstruct".into()
        });
        return None;
    }
    // k: the vehicle of known speed; a: the other, whose speed is found.
    let (k, u_k) = match known {
        Some((k, u, _)) => (k, u),
        None => (if v1.stopped { 0 } else { 1 }, 0.0),
    };
    let a = 1 - k;
    let courses = [v1.approach_course, v2.approach_course];
    let (along, across) = momentum::impact_speed_with_known(separation, courses, [v1.body.mass, v2.body.mass], k, u_k);
    if known.is_none() && across.abs() > STOPPED_RESIDUAL.max(0.1 * along.abs()) {
        notes.warn(
            Code::StoppedResidual,
            |show| format!(
                "vehicle {}: with vehicle {} stopped, the momentum across vehicle {}'s course is {} (as a speed), more than 10 % of its impact speed: the separation data and the approach course disagree",
                a + 1,
                2 - a,
                a + 1,
                show.speed(across.abs())
            ),
        );
    }
    let mut speeds = [0.0; 2];
    speeds[a] = along;
    speeds[k] = u_k;
    Some((speeds[0], speeds[1]))
}

/// A crosswise momentum residual below this (as a speed) is not reported.
const STOPPED_RESIDUAL: f64 = 2.0 * crate::units::MPH;

/// The separation velocities (U_s, ν_s) of both vehicles.
type Velocities = [(f64, f64); 2];

/// The site branch: momentum (2.1–2.3), force angle (2.4), peak force (2.5),
/// separation at the crush centroids (2.6) and restitution (2.7), in that
/// order; each step stops the branch when its result is missing. `solved`:
/// a missing separation speed solved from momentum with a recorded impact
/// speed, else `None`.
pub(super) fn site_branch(
    case: &Case,
    separation: &[Separation; 2],
    rec: &mut SiteResult,
    solved: &mut [Option<f64>; 2],
    notes: &mut Notes,
) {
    // In place: the sampler reuses one result (no copy of it a sample).
    *rec = SiteResult::default();
    *solved = [None; 2];
    // A recorded impact speed stands in for a missing run-out (issue 12).
    let known = crate::edr::site_known_speed(
        case,
        [separation[0].speed, separation[1].speed],
        [separation[0].course, separation[1].course],
    );
    let Some(velocities) = separation_state(case, separation, known, notes) else {
        return;
    };
    if let Some((_, _, j)) = known {
        solved[j] = Some(velocities[j].0);
    }
    let Some(speeds) = impact_speeds(case, velocities, known, notes) else {
        return;
    };
    let Some(force_space) = speed_changes(case, velocities, speeds, rec, notes) else {
        return;
    };
    if crash3_rejects(case, velocities, force_space, rec, notes) {
        return;
    }
    force_angles(case, &mut rec.vehicles, notes);
    centroids(case, velocities, separation, rec, notes);
}

/// The separation velocities (U_s, ν_s) of both vehicles, or why the
/// momentum solution cannot be had (a fixed object, missing site data).
/// With a `known` impact speed (vehicle, speed, vehicle whose separation
/// speed is missing) the missing speed is solved from momentum
/// ([`momentum::speeds_with_known_and_course`]).
fn separation_state(
    case: &Case,
    out: &[Separation; 2],
    known: Option<(usize, f64, usize)>,
    notes: &mut Notes,
) -> Option<Velocities> {
    if let Some(j) = case.vehicles.iter().position(|v| v.fixed) {
        notes.warn(
            Code::FixedObject,
            |_| format!(
                "vehicle {} is a fixed object: momentum is not conserved between the two, so there is no momentum solution; the impact speed comes from the damage (5.1)",
                j + 1
            ),
        );
        return None;
    }
    if let Some((k, u_k, j)) = known {
        return solved_separation(case, out, (k, u_k, j), notes);
    }
    let (Some(u_s1), Some(u_s2)) = (out[0].speed, out[1].speed) else {
        notes.warn(Code::NoSiteData, |_| "the momentum solution needs the separation speed of both vehicles (separation_speed or [vehicle.trajectory])".into());
        return None;
    };
    let (Some(nu_s1), Some(nu_s2)) = (out[0].course, out[1].course) else {
        notes.warn(Code::NoSiteData, |_| {
            "the momentum solution needs the separation course of both vehicles".into()
        });
        return None;
    };
    Some([(u_s1, nu_s1), (u_s2, nu_s2)])
}

/// The separation velocities when vehicle `j`'s separation speed is
/// missing and vehicle `k`'s impact speed `u_k` is recorded: U_s,j from
/// momentum with the known speed, along the known separation course.
fn solved_separation(
    case: &Case,
    out: &[Separation; 2],
    (k, u_k, j): (usize, f64, usize),
    notes: &mut Notes,
) -> Option<Velocities> {
    let [v1, v2] = &case.vehicles;
    let o = 1 - j;
    let (Some(nu_j), Some(u_o), Some(nu_o)) = (out[j].course, out[o].speed, out[o].course) else {
        return None;
    };
    let mut separation = [(0.0, 0.0); 2];
    separation[o] = (u_o, nu_o);
    separation[j] = (f64::NAN, nu_j);
    let courses = [v1.approach_course, v2.approach_course];
    let Some((_, u_sj)) =
        momentum::speeds_with_known_and_course(separation, courses, [v1.body.mass, v2.body.mass], k, u_k, j)
    else {
        notes.warn(Code::NoSiteData, |_| format!(
            "vehicle {}'s separation speed is missing and its separation course is parallel to vehicle {}'s approach course: momentum with vehicle {}'s recorded impact speed cannot give it",
            j + 1, 2 - k, k + 1
        ));
        return None;
    };
    notes.warn(Code::SiteFromRecorder, |show| format!(
        "vehicle {}'s separation speed is not given: momentum with vehicle {}'s recorded impact speed {} gives it as {}; vehicle {}'s site impact speed is the recorder's, not independent evidence",
        j + 1, k + 1, show.speed(u_k), show.speed(u_sj), k + 1
    ));
    separation[j].0 = u_sj;
    Some(separation)
}

/// Impact speeds U_o1, U_o2 from the separation velocities (2.1, or the
/// solution with one known speed: a stopped vehicle's or a recorder's), with
/// the checks of the approach courses.
fn impact_speeds(
    case: &Case,
    separation: Velocities,
    known: Option<(usize, f64, usize)>,
    notes: &mut Notes,
) -> Option<(f64, f64)> {
    let [v1, v2] = &case.vehicles;
    let r = v2.body.mass / v1.body.mass;
    let (u_o1, u_o2) = if v1.stopped || v2.stopped || known.is_some() {
        known_solution(&case.vehicles, separation, known, notes)?
    } else {
        let between = wrap(v1.approach_course - v2.approach_course).abs();
        let apart = between.min(PI - between); // angle between the course lines
        if apart < case.options.axial_limit {
            notes.warn(
                Code::AxialImpact,
                |show| format!(
                    "approach courses within {} of parallel or opposed (the axial limit is {}): an axial impact has no momentum solution (2.1); the damage solution (5.1) applies",
                    show.angle(apart.max(0.05 * DEGREE)),
                    show.angle(case.options.axial_limit)
                ),
            );
            return None;
        }
        if apart < 20.0 * DEGREE {
            notes.warn(
                Code::CoursesClose,
                |show| format!(
                    "approach courses only {} from parallel or opposed (less than 20°): the momentum solution (2.1) is a ratio of small quantities, and errors of the separation velocities reach the impact speeds {:.1} times larger (1/sin); the pairs and the combined estimates weigh it accordingly",
                    show.angle(apart),
                    crate::agreement::conditioning(v1.approach_course, v2.approach_course)
                ),
            );
        }
        momentum::impact_speeds(separation, [v1.approach_course, v2.approach_course], r)?
    };
    for (n, u) in [(1, u_o1), (2, u_o2)] {
        if u < 0.0 {
            notes.warn(
                Code::NegativeImpactSpeed,
                |show| format!("vehicle {n}: the momentum solution gives a negative impact speed ({}): the site data are inconsistent with the approach courses", show.speed(u)),
            );
        }
    }
    Some((u_o1, u_o2))
}

/// Speed changes and PDOFs of both vehicles (2.3) and the closing velocity
/// (2.2); the force direction of each in space, or `None` when there is no
/// speed change to give one.
fn speed_changes(
    case: &Case,
    separation: Velocities,
    (u_o1, u_o2): (f64, f64),
    rec: &mut SiteResult,
    notes: &mut Notes,
) -> Option<[f64; 2]> {
    let out = &mut rec.vehicles;
    let [v1, v2] = &case.vehicles;
    let r = v2.body.mass / v1.body.mass;
    let [(u_s1, nu_s1), (u_s2, nu_s2)] = separation;
    let speeds = [(u_s1, nu_s1, u_o1), (u_s2, nu_s2, u_o2)];
    let change_1 = momentum::speed_change(u_s1, nu_s1, u_o1, v1.approach_course);
    if change_1.0 < NO_SPEED_CHANGE {
        notes.warn(
            Code::NoSpeedChange,
            |_| "the momentum solution gives no speed change (the separation velocities equal the approach velocities): no force direction can be found".into(),
        );
        out[0].impact_speed = Some(u_o1);
        out[1].impact_speed = Some(u_o2);
        return None;
    }
    let mut force_space = [0.0; 2];
    for i in 0..2 {
        let v = &case.vehicles[i];
        let (u_s, nu_s, u_o) = speeds[i];
        let (dv, xi) = if i == 0 {
            change_1
        } else {
            momentum::speed_change(u_s, nu_s, u_o, v.approach_course)
        };
        let o = &mut out[i];
        o.impact_speed = Some(u_o);
        o.delta_v = Some(dv);
        o.delta_v_direction = Some(xi);
        o.pdof = Some(momentum::pdof(v.approach_sideslip, xi));
        force_space[i] = v.approach_course + xi;
    }
    // Arithmetic checks of 2.1–2.3: the two vectors 180° apart, U_Δ1 = R U_Δ2.
    // With a stopped vehicle 2.1 is not used: the momentum along the
    // course is conserved and the crosswise residual is `stopped_residual`'s
    // to judge (the two vectors then differ by exactly that residual).
    let misalign = wrap(force_space[0] - force_space[1] - PI).abs();
    let (dv1, dv2) = (out[0].delta_v.unwrap_or(0.0), out[1].delta_v.unwrap_or(0.0));
    let stopped = v1.stopped || v2.stopped;
    if !stopped && (misalign > 1e-6 || (dv1 - r * dv2).abs() > 1e-9 * dv1.max(1.0)) {
        notes.warn(Code::MomentumInconsistent, |show| {
            format!(
                "the speed-change vectors are {} from opposed or not in the mass ratio",
                show.angle(misalign.abs())
            )
        });
    }
    let (closing, closing_dir) = momentum::closing_velocity(u_o1, v1.approach_course, u_o2, v2.approach_course);
    rec.closing_speed = Some(closing);
    rec.closing_direction = Some(closing_dir);
    Some(force_space)
}

/// CRASH3's common-velocity check: the separation of the mass centres along
/// the force line; in crash3 mode above its limit the momentum solution is
/// set aside (true).
fn crash3_rejects(
    case: &Case,
    separation: Velocities,
    force_space: [f64; 2],
    rec: &mut SiteResult,
    notes: &mut Notes,
) -> bool {
    let [(u_s1, nu_s1), (u_s2, nu_s2)] = separation;
    let e1 = force_space[0];
    let sep_cm = u_s1 * trig::cos(nu_s1 - e1) - u_s2 * trig::cos(nu_s2 - e1);
    rec.common_velocity_check = Some(sep_cm);
    if case.mode == Mode::Crash3 && sep_cm.abs() > case.options.common_velocity_limit {
        notes.warn(
            Code::MomentumRejected,
            |show| format!(
                "CRASH3's common-velocity check: the mass centres {} {} along the force line, more than {}; CRASH3 rejects the momentum solution",
                if sep_cm >= 0.0 { "separate at" } else { "are still closing at" },
                show.speed(sep_cm.abs()),
                show.speed(case.options.common_velocity_limit)
            ),
        );
        rec.momentum_rejected = true;
        for o in rec.vehicles.iter_mut() {
            o.impact_speed = None;
            o.delta_v = None;
            o.delta_v_direction = None;
            o.pdof = None;
        }
        rec.closing_speed = None;
        rec.closing_direction = None;
        return true;
    }
    false
}

/// The force angle from the normal (2.4) with Coulomb's and the estimated
/// PDOF's checks, the peak force (2.5) and the site lever arm of each
/// damaged vehicle.
fn force_angles(case: &Case, out: &mut [SiteVehicle; 2], notes: &mut Notes) {
    let limit = momentum::coulomb_limit(case.options.vehicle_friction);
    for (i, (v, o)) in case.vehicles.iter().zip(out.iter_mut()).enumerate() {
        let (Some(d), Some(pdof), Some(xi)) = (&v.damage, o.pdof, o.delta_v_direction) else {
            continue;
        };
        let xi_r = momentum::force_angle_from_normal(d.surface_normal(), pdof);
        o.force_angle_from_normal = Some(xi_r);
        if xi_r.abs() > limit {
            notes.warn(
                Code::CoulombExceeded,
                |show| format!(
                    "vehicle {}: the momentum PDOF is {} from the normal of the {} face, beyond Coulomb's limit arctan {:.2} = {}: reconsider the inputs (courses, separation speeds, masses)",
                    i + 1,
                    show.angle(xi_r),
                    d.face.name(),
                    case.options.vehicle_friction,
                    show.angle(limit)
                ),
            );
        }
        if let Some(est) = d.pdof {
            let diff = wrap(pdof - est);
            if diff.abs() > case.options.pdof_tolerance {
                notes.warn(Code::PdofDisagrees, |show| {
                    format!(
                        "vehicle {}: the momentum PDOF {} differs from the PDOF estimated on the vehicle {} by {}",
                        i + 1,
                        show.angle(pdof),
                        show.angle(est),
                        show.angle(diff)
                    )
                });
            }
        }
        o.peak_force = o
            .delta_v
            .map(|dv| momentum::peak_force(dv, d.stiffness_width(), 1.0, v.body.mass));
        // The site lever arm, with the momentum force direction.
        o.lever_arm = super::located_centroid(case, i).map(|c| damage::lever_arm(c, v.approach_sideslip + xi));
    }
}

/// The separation speed at the crush centroids (2.6) and the restitution
/// from the trajectories (2.7), with the rebound check.
fn centroids(case: &Case, separation: Velocities, state: &[Separation; 2], rec: &mut SiteResult, notes: &mut Notes) {
    let out = &rec.vehicles;
    let (Some(h1), Some(h2)) = (out[0].lever_arm, out[1].lever_arm) else {
        notes.warn(Code::NoCentroid, |_| {
            "2.6 and 2.7 need the crush centroid (damage location) of both vehicles".into()
        });
        return;
    };
    let hs = [h1, h2];
    let mut sep = 0.0;
    let mut approach = 0.0;
    for i in 0..2 {
        let v = &case.vehicles[i];
        let o = &out[i];
        let yaw = match state[i].yaw_rate {
            Some(y) => y,
            None => {
                notes.warn(
                    Code::YawRateAssumedZero,
                    |_| format!("vehicle {}: no trajectory or separation_yaw_rate; its separation yaw rate is taken as 0 in 2.6", i + 1),
                );
                0.0
            }
        };
        let (u_s, nu_s) = separation[i];
        let u_o = o.impact_speed.unwrap_or(0.0);
        let xi = o.delta_v_direction.unwrap_or(0.0);
        sep += momentum::centroid_separation_term(u_s, nu_s, v.approach_course, xi, hs[i], yaw);
        approach += momentum::centroid_approach_term(u_o, xi, hs[i], v.approach_yaw_rate);
    }
    if case.together {
        // Vehicles that stayed together do not separate at the contact: 0 by
        // definition (each mass centre's own velocity on a rotating combined
        // body is not what the run-out gives, so 2.6 does not apply).
        rec.separation_speed_at_centroid = Some(0.0);
        rec.restitution = Some(0.0);
        return;
    }
    rec.separation_speed_at_centroid = Some(sep);
    rec.restitution = momentum::restitution_from_trajectories(sep, approach);
    if case.mode == Mode::Revised && sep > case.options.rebound_limit {
        notes.warn(
            Code::ReboundExceeded,
            |show| format!(
                "the crush centroids separate at {} (2.6), above the rebound limit {}: check the separation speeds and courses",
                show.speed(sep),
                show.speed(case.options.rebound_limit)
            ),
        );
    }
    if let Some(e) = rec.restitution {
        if !(-0.005..=1.005).contains(&e) {
            notes.warn(Code::RestitutionImplausible, |_| format!("the restitution from the trajectories (2.7) is {e:.3}, outside 0 to 1: the site data are inconsistent"));
        }
    }
}
