//! A case's vehicle as the run-out simulation takes it: the body, the
//! tyres and ground from its `[vehicle.trajectory]`, the start pose from its
//! scene, and the separation state from the reconstruction; and the
//! separation state the simulation needs to reach the surveyed rest
//! (the simulation's half of the pair "spin analysis vs simulation",
//! `crate::agreement::judge_simulation`).

use super::{solve_separation, Body, Ground, InverseError, InverseOptions, InverseSolution, Tyres};
use crate::agreement::{judge_simulation, SimulationPair, SimulationQuantity};
use crate::case::Case;
use crate::reconstruct::Reconstruction;
use crate::scene::{Point, Pose, Scene};

/// What one vehicle's run-out simulation starts from.
#[derive(Clone, Debug, PartialEq)]
pub struct RunOut {
    /// Mass and geometry.
    pub body: Body,
    /// θ on every wheel ([`Tyres::from_case`]).
    pub tyres: Tyres,
    /// The trajectory's μ, level.
    pub ground: Ground,
    /// The scene's separation pose; without a scene the origin with the
    /// impact heading ψ_o = ν_o − β_o.
    pub start: Pose,
    /// The surveyed rest pose, when the scene has one.
    pub rest: Option<Pose>,
    /// U_s (m/s) from the reconstruction (the run-out solution or given).
    pub speed: f64,
    /// ν_s (rad).
    pub course: f64,
    /// ψ̇_s (rad/s); 0 when the reconstruction has none ([`RunOut::yaw_rate_assumed`]).
    pub yaw_rate: f64,
    /// True when no ψ̇_s was known and 0 was taken.
    pub yaw_rate_assumed: bool,
}

/// Why a vehicle cannot be simulated: what is missing, in words that name
/// the case's key.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct NotSimulated(pub String);

impl std::fmt::Display for NotSimulated {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

/// What the simulation needs of the case's vehicle `i` (0 or 1), except
/// the separation state: the body, the trajectory's μ and θ, and the
/// scene's poses. `Err` names what is missing.
///
/// Formula: [`Body::from_vehicle`], [`Tyres::from_case`] (θ, μ),
/// [`Ground::level`] (μ); start = the scene's separation pose, else the
/// origin with ψ_o = ν_o − β_o.
/// Units: SI.
/// Reference: docs/simulation.md, "The command".
pub fn vehicle_setup(
    case: &Case,
    i: usize,
    scene: Option<&Scene>,
) -> Result<(Body, Tyres, Ground, Pose, Option<Pose>), NotSimulated> {
    let v = &case.vehicles[i];
    let n = i + 1;
    if v.fixed {
        return Err(NotSimulated(format!(
            "vehicle {n} is a fixed object: nothing to simulate"
        )));
    }
    if case.together {
        return Err(NotSimulated(format!(
            "vehicle {n}: the vehicles did not separate; the simulation of the combined body is not implemented"
        )));
    }
    let Some(t) = &v.trajectory else {
        return Err(NotSimulated(format!(
            "vehicle {n}: no [vehicle.trajectory]: the simulation needs its friction and braking (and the run-out's separation state)"
        )));
    };
    let start = match scene {
        Some(s) => s.separation,
        None => Pose {
            at: Point::new(0.0, 0.0),
            heading: v.approach_course - v.approach_sideslip,
        },
    };
    Ok((
        Body::from_vehicle(v),
        Tyres::from_case(t.braking, t.friction),
        Ground::level(t.friction),
        start,
        scene.map(|s| s.rest),
    ))
}

/// Vehicle `i`'s run-out as the reconstruction leaves it: [`vehicle_setup`]
/// with the separation state of `rec.separation[i]`.
///
/// Formula, units, reference: as [`vehicle_setup`]; U_s, ν_s, ψ̇_s from
/// the reconstruction (1.6 or given).
pub fn setup(case: &Case, rec: &Reconstruction, i: usize, scene: Option<&Scene>) -> Result<RunOut, NotSimulated> {
    let (body, tyres, ground, start, rest) = vehicle_setup(case, i, scene)?;
    let n = i + 1;
    let sep = rec.separation[i];
    let Some(speed) = sep.speed else {
        return Err(NotSimulated(format!(
            "vehicle {n}: no separation speed: the run-out has no solution (see `crash run`'s warnings) and no separation_speed is given"
        )));
    };
    let Some(course) = sep.course else {
        return Err(NotSimulated(format!(
            "vehicle {n}: no separation course: give separation_course or a [vehicle.scene] with a path to rest"
        )));
    };
    Ok(RunOut {
        body,
        tyres,
        ground,
        start,
        rest,
        speed,
        course,
        yaw_rate: sep.yaw_rate.unwrap_or(0.0),
        yaw_rate_assumed: sep.yaw_rate.is_none(),
    })
}

/// The separation state that brings vehicle `i` from the scene's
/// separation pose to its surveyed rest pose ([`solve_separation`]),
/// started from `guess` (U_s, ν_s, ψ̇_s) when given.
///
/// Formula: as [`solve_separation`]; the tyres and ground of
/// [`vehicle_setup`].
/// Units: SI.
/// Reference: docs/simulation.md, "The inverse".
pub fn to_surveyed_rest(
    case: &Case,
    i: usize,
    scene: &Scene,
    guess: Option<(f64, f64, f64)>,
) -> Result<InverseSolution, NotSimulated> {
    let (body, tyres, ground, start, _) = vehicle_setup(case, i, Some(scene))?;
    solve_separation(
        &body,
        &tyres,
        &ground,
        start,
        scene.rest,
        guess,
        &InverseOptions::default(),
    )
    .map_err(|e: InverseError| {
        NotSimulated(format!(
            "vehicle {}: no separation state reaches the surveyed rest: {e}",
            i + 1
        ))
    })
}

/// The pair "spin analysis vs simulation" of a case: each row judged, and
/// for each vehicle that has none, why.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct SimulationCheck {
    /// U_s and ψ̇_s of each vehicle that has both halves, vehicle 1 first.
    pub pairs: Vec<SimulationPair>,
    /// Per vehicle (0, 1) that has a surveyed rest but no pair: why not.
    pub not_judged: Vec<(usize, String)>,
}

/// The pair "spin analysis vs simulation" for every vehicle with a
/// run-out solution (1.6) and a surveyed separation and rest pose: the
/// spin analysis's U_s and ψ̇_s against those [`to_surveyed_rest`] finds
/// (started from the spin analysis's), judged by
/// [`crate::agreement::judge_simulation`] with the survey's spread (the
/// scene's [`crate::scene::Survey`]: `survey_uncertainty`, else
/// [`crate::agreement::SURVEY_SIGMA`]) through the inverse's Jacobian and
/// the case's k.
/// A vehicle whose inverse does not reach the surveyed rest within its
/// tolerance is not judged (`not_judged` says so).
///
/// Formula: as [`crate::agreement::judge_simulation`].
/// Units: SI.
/// Reference: issue 18; docs/simulation.md, "The pair".
pub fn simulation_pairs(case: &Case, rec: &Reconstruction, scenes: &[Option<Scene>; 2]) -> SimulationCheck {
    let mut check = SimulationCheck::default();
    let sigmas = case.options.agreement.sigmas;
    for (i, scene) in scenes.iter().enumerate() {
        let Some(scene) = scene else { continue };
        let Some(runout) = rec.separation[i].runout else {
            if case.vehicles[i].trajectory.is_some() {
                check
                    .not_judged
                    .push((i, format!("vehicle {}: the run-out (1.6) has no solution", i + 1)));
            }
            continue;
        };
        let course = rec.separation[i].course.unwrap_or(scene.separation.heading);
        let guess = Some((runout.separation_speed, course, runout.yaw_rate));
        let fit = match to_surveyed_rest(case, i, scene, guess) {
            Ok(fit) if fit.converged => fit,
            Ok(fit) => {
                check.not_judged.push((
                    i,
                    format!(
                        "vehicle {}: no separation state brings the simulated vehicle to the surveyed rest (closest: {:.2} m, {:.1}° off)",
                        i + 1,
                        fit.residual_distance,
                        fit.residual_heading.to_degrees()
                    ),
                ));
                continue;
            }
            Err(why) => {
                check.not_judged.push((i, why.0));
                continue;
            }
        };
        let spread = fit.uncertainty(scene.survey.position, scene.survey.heading);
        for (quantity, spin, simulation, s) in [
            (
                SimulationQuantity::SeparationSpeed,
                runout.separation_speed,
                fit.speed,
                spread.map(|s| s[0]),
            ),
            (
                SimulationQuantity::SeparationYawRate,
                runout.yaw_rate,
                fit.yaw_rate,
                spread.map(|s| s[2]),
            ),
        ] {
            if let Some(p) = judge_simulation(i, quantity, spin, simulation, s, sigmas) {
                check.pairs.push(p);
            }
        }
    }
    check
}

/// The simulated pose at the end of rotation: the last recorded state at
/// which the yaw rate still moved the body's radius of gyration by at
/// least `stop_speed` (|ψ̇| k ≥ 5 mm/s by default), as `End::rotation_distance`
/// counts it; `None` when it never did.
///
/// Formula: the last sample with |r| k ≥ v_stop.
/// Units: k in m, v_stop in m/s; the pose in m, rad.
/// Reference: docs/simulation.md, "The model" (at rest).
pub fn end_of_rotation(path: &super::Path, yaw_radius: f64, stop_speed: f64) -> Option<Pose> {
    path.samples
        .iter()
        .rev()
        .find(|s| s.state.yaw_rate.abs() * yaw_radius >= stop_speed)
        .map(|s| s.state.pose())
}

/// A vehicle's run-out simulated from the reconstruction's separation
/// state against its surveyed poses: the residual at rest, and at the end
/// of rotation where the scene surveys one.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Residual {
    /// The vehicle (0 or 1).
    pub vehicle: usize,
    /// The simulated rest pose (m, rad).
    pub rest: Pose,
    /// Distance from the simulated to the surveyed rest position (m).
    pub rest_distance: f64,
    /// Simulated − surveyed rest heading (rad, full turns kept).
    pub rest_heading: f64,
    /// Where the scene surveys the end of rotation: the simulated pose
    /// there ([`end_of_rotation`]), its distance from the surveyed position
    /// (m) and its heading error (rad); `None` when not surveyed or the
    /// simulated vehicle never rotated.
    pub end_of_rotation: Option<(Pose, f64, f64)>,
    /// False when the simulation reached its time limit before rest.
    pub stopped: bool,
}

/// The forward residuals of every vehicle with a surveyed scene: the
/// run-out simulated from `rec`'s separation state ([`setup`]) against the
/// surveyed rest pose and end of rotation; for a vehicle that cannot be
/// simulated, why not.
///
/// Formula: residual distance = |P_sim − P_surveyed|, heading ψ_sim −
/// ψ_surveyed (full turns kept), at rest and at the end of rotation.
/// Units: SI.
/// Reference: issue 18 ("Forward: … the residual (distance and heading
/// error at rest, and at the end of rotation where surveyed)").
pub fn forward_residuals(
    case: &Case,
    rec: &Reconstruction,
    scenes: &[Option<Scene>; 2],
) -> Vec<(usize, Result<Residual, NotSimulated>)> {
    let options = super::Options {
        record_every: 1,
        ..super::Options::default()
    };
    let mut out = Vec::new();
    for (i, scene) in scenes.iter().enumerate() {
        let Some(scene) = scene else { continue };
        let residual = setup(case, rec, i, Some(scene)).and_then(|r| {
            let initial = super::State::at_separation(r.start, r.speed, r.course, r.yaw_rate);
            let path = super::simulate(&r.body, &r.tyres, &r.ground, initial, &options)
                .map_err(|e| NotSimulated(format!("vehicle {}: {e}", i + 1)))?;
            let rest = path.end.rest.pose();
            let end_of_rotation = scene.end_of_rotation.and_then(|surveyed| {
                let sim = end_of_rotation(&path, r.body.yaw_radius(), options.stop_speed)?;
                Some((sim, sim.at.distance(surveyed.at), sim.heading - surveyed.heading))
            });
            Ok(Residual {
                vehicle: i,
                rest,
                rest_distance: rest.at.distance(scene.rest.at),
                rest_heading: rest.heading - scene.rest.heading,
                end_of_rotation,
                stopped: path.end.stopped,
            })
        });
        out.push((i, residual));
    }
    out
}
