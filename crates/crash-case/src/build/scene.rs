//! `[vehicle.scene]`: mass-centre positions and headings on a scene frame,
//! reduced by [`crash_core::scene::reduce`] to the approach and separation
//! courses, the sideslip at impact and the run-out geometry, each recorded
//! as a derived input with its source. The keys and rules are in
//! `docs/scene.md`.

use crash_core::scene::{self, Point, Pose, Reduction, Scene, SceneError, Target};
use crash_core::units::Dimension::{Angle, Length};
use crash_core::units::LengthKind::{Ground, Vehicle as Body};

use super::trajectory::TRAJECTORY_KEYS;
use super::vehicle::VEHICLE_KEYS;
use crate::fields::{plain, Checked, Ctx, Quantity, Range, Section};
use crate::tree::Node;

/// Keys of `[vehicle.scene]`.
pub(crate) const SCENE_KEYS: &[&str] = &[
    "approach",
    "impact",
    "separation",
    "end_of_rotation",
    "rest",
    "path",
    "survey_uncertainty",
];

/// Keys of `survey_uncertainty`.
const SURVEY_KEYS: &[&str] = &["position", "heading"];

/// Keys of a position with its heading.
const POSE_KEYS: &[&str] = &["x", "y", "heading"];

/// Keys of a point (`approach`, a `path` point).
const POINT_KEYS: &[&str] = &["x", "y"];

/// A vehicle's scene data, read and reduced.
pub(crate) struct SceneRead {
    /// `vehicle[n].scene`.
    pub(crate) path: String,
    pub(crate) scene: Scene,
    pub(crate) reduction: Reduction,
    /// The separation heading was given (else it is the impact heading).
    separation_heading_given: bool,
}

/// `[vehicle.scene]`, read and reduced; every broken rule reported.
pub(crate) fn read(ctx: &mut Ctx, path: String, node: &Node, stopped: bool) -> Checked<SceneRead> {
    let elsewhere: &[(&[&str], &str)] = &[
        (POSE_KEYS, "a position such as impact = { x = 0, y = 0, heading = 0 }"),
        (VEHICLE_KEYS, "[[vehicle]]"),
        (TRAJECTORY_KEYS, "[vehicle.trajectory]"),
    ];
    let s = ctx.section(&path, node, SCENE_KEYS, elsewhere)?;

    let approach = match s.get("approach") {
        None => Ok(None),
        Some(node) => {
            let p = point_table(ctx, s.path_of("approach"), node);
            if stopped {
                Err(ctx.error(
                    s.path_of("approach"),
                    node.render(),
                    "a stopped vehicle (stopped = true) has no approach path; its course is its heading at impact, or approach_course",
                ))
            } else {
                p.map(Some)
            }
        }
    };
    let impact = required_pose(ctx, &s, "impact", true);
    let separation = optional_pose(ctx, &s, "separation", false);
    let end_of_rotation = optional_pose(ctx, &s, "end_of_rotation", true);
    let rest = required_pose(ctx, &s, "rest", !s.has("end_of_rotation"));
    let points = match ctx.opt_array(&s, "path") {
        Err(e) => Err(e),
        Ok(None) => Ok(Vec::new()),
        Ok(Some(items)) => {
            let base = s.path_of("path");
            let read: Vec<Checked<Point>> = items
                .iter()
                .enumerate()
                .map(|(i, item)| path_point(ctx, format!("{base}[{}]", i + 1), item))
                .collect();
            read.into_iter().collect()
        }
    };

    let survey = match s.get("survey_uncertainty") {
        None => Ok(scene::Survey::TYPICAL),
        Some(node) => survey_uncertainty(ctx, s.path_of("survey_uncertainty"), node),
    };

    let (approach, impact, separation, end_of_rotation, rest, points, survey) = (
        approach?,
        impact?,
        separation?,
        end_of_rotation?,
        rest?,
        points?,
        survey?,
    );
    let impact = Pose {
        at: impact.0,
        heading: impact.1.unwrap_or(0.0),
    };
    let separation_heading_given = matches!(separation, Some((_, Some(_))));
    let separation = separation.map_or(impact, |(at, heading)| Pose {
        at,
        heading: heading.unwrap_or(impact.heading),
    });
    let end_of_rotation = end_of_rotation.map(|(at, heading)| Pose {
        at,
        heading: heading.unwrap_or(0.0),
    });
    let rest = Pose {
        at: rest.0,
        heading: rest
            .1
            .or(end_of_rotation.map(|e| e.heading))
            .unwrap_or(separation.heading),
    };
    let data = Scene {
        approach,
        impact,
        separation,
        end_of_rotation,
        rest,
        path: points,
        survey,
    };
    match scene::reduce(&data) {
        Ok(reduction) => Ok(SceneRead {
            path,
            scene: data,
            reduction,
            separation_heading_given,
        }),
        Err(errors) => {
            let mut reported = None;
            for e in errors {
                reported = Some(report(ctx, &s, &data, e));
            }
            // `reduce` returns at least one error when it fails.
            Err(reported.unwrap_or_else(|| ctx.error(path.clone(), "", "invalid scene data")))
        }
    }
}

/// One broken scene rule, at the key it concerns.
fn report(ctx: &mut Ctx, s: &Section, data: &Scene, e: SceneError) -> crate::fields::Reported {
    let value = |key: &str| s.get(key).map(Node::render).unwrap_or_default();
    match e {
        SceneError::ApproachAtImpact => ctx.error(
            s.path_of("approach"),
            value("approach"),
            "equals the impact position: no approach direction; give a point before impact, or approach_course",
        ),
        SceneError::EndOfRotationOffPath { off, tolerance } => {
            let rule = format!(
                "must lie on the path from separation{} to rest (within 1 % of its length, {}); it is {} off: add it to path, or correct it",
                if data.path.is_empty() { "" } else { " through the path points" },
                ctx.show(tolerance, Length, Ground),
                ctx.show(off, Length, Ground),
            );
            ctx.error(s.path_of("end_of_rotation"), value("end_of_rotation"), rule)
        }
        SceneError::SpinWithoutTravel {
            spin_angle,
            rest_at_separation,
        } => {
            let turn = ctx.show(spin_angle, Angle, Body);
            if rest_at_separation {
                ctx.error(
                    s.path_of("rest"),
                    value("rest"),
                    format!(
                        "the rest position equals the separation position, yet the heading changes by {turn}: a spin needs travel (spin distance 0); give the path, or correct the positions"
                    ),
                )
            } else {
                let key = if s.has("end_of_rotation") {
                    "end_of_rotation"
                } else {
                    "rest"
                };
                ctx.error(
                    s.path_of(key),
                    value(key),
                    format!(
                        "the heading changes by {turn} from separation, but the mass centre does not move meanwhile (spin distance 0): a spin needs travel"
                    ),
                )
            }
        }
        SceneError::RestHeadingDiffers { difference } => {
            let at = format!("{}.heading", s.path_of("rest"));
            let shown = match s.get("rest") {
                Some(Node::Table(e)) => e
                    .iter()
                    .find(|(k, _)| k == "heading")
                    .map(|(_, v)| v.render())
                    .unwrap_or_default(),
                _ => String::new(),
            };
            let rule = format!(
                "differs from end_of_rotation.heading by {}: the vehicle does not rotate after the end of rotation (tolerance 1 deg, full turns ignored); leave it out to take the end-of-rotation heading",
                ctx.show(difference, Angle, Body)
            );
            ctx.error(at, shown, rule)
        }
    }
}

/// The pose at `key` ("impact", "rest") of the scene, which must be given.
fn required_pose(ctx: &mut Ctx, s: &Section, key: &str, heading_required: bool) -> Checked<(Point, Option<f64>)> {
    match s.get(key) {
        None => Err(ctx.missing(
            s.path_of(key),
            &format!(
                "mass-centre position and heading at {key}, {{ x, y, heading }} in {} and deg",
                ctx.symbol(Length, Ground)
            ),
        )),
        Some(node) => pose(ctx, s.path_of(key), node, heading_required),
    }
}

/// The pose at `key` ("separation", "end_of_rotation") of the scene, if given.
fn optional_pose(
    ctx: &mut Ctx,
    s: &Section,
    key: &str,
    heading_required: bool,
) -> Checked<Option<(Point, Option<f64>)>> {
    match s.get(key) {
        None => Ok(None),
        Some(node) => pose(ctx, s.path_of(key), node, heading_required).map(Some),
    }
}

/// `{ x, y, heading }`: the point and the heading (required or optional).
fn pose(ctx: &mut Ctx, path: String, node: &Node, heading_required: bool) -> Checked<(Point, Option<f64>)> {
    let elsewhere: &[(&[&str], &str)] = &[(SCENE_KEYS, "[vehicle.scene]")];
    let t = ctx.section(&path, node, POSE_KEYS, elsewhere)?;
    let x = coordinate(ctx, &t, "x");
    let y = coordinate(ctx, &t, "y");
    let heading = if heading_required {
        let what = "heading, clockwise from the scene's X axis, full turns kept";
        ctx.req_quantity(&t, "heading", Quantity::ANGLE, what).map(Some)
    } else {
        ctx.opt_quantity(&t, "heading", Quantity::ANGLE)
    };
    Ok((Point::new(x?, y?), heading?))
}

/// `survey_uncertainty = { position, heading }`: the survey's σ of each
/// coordinate and of each heading, each optional (default
/// [`scene::Survey::TYPICAL`]), 0 up to [`scene::Survey::MAX_POSITION`] and
/// [`scene::Survey::MAX_HEADING`].
fn survey_uncertainty(ctx: &mut Ctx, path: String, node: &Node) -> Checked<scene::Survey> {
    let elsewhere: &[(&[&str], &str)] = &[(POSE_KEYS, "impact, separation, end_of_rotation or rest")];
    let t = ctx.section(&path, node, SURVEY_KEYS, elsewhere)?;
    let typical = scene::Survey::TYPICAL;
    let q = Quantity::ground(Range::NON_NEGATIVE);
    let position = ctx
        .quantity_or(&t, "position", q, typical.position)
        .and_then(|v| at_most(ctx, &t, "position", v, scene::Survey::MAX_POSITION, q));
    let q = Quantity::of(Angle, Range::NON_NEGATIVE);
    let heading = ctx
        .quantity_or(&t, "heading", q, typical.heading)
        .and_then(|v| at_most(ctx, &t, "heading", v, scene::Survey::MAX_HEADING, q));
    Ok(scene::Survey {
        position: position?,
        heading: heading?,
    })
}

/// `v` of `t.key`, a `q`, if at most `max` (SI), else an error naming the
/// bound in the case's unit.
fn at_most(ctx: &mut Ctx, t: &Section, key: &str, v: f64, max: f64, q: Quantity) -> Checked<f64> {
    if v <= max {
        return Ok(v);
    }
    let value = t.get(key).map(Node::render).unwrap_or_default();
    let rule = format!(
        "a survey's uncertainty (1 sd) must be at most {}: beyond it the survey does not locate the vehicle",
        ctx.show(max, q.dim, q.kind)
    );
    Err(ctx.error(t.path_of(key), value, rule))
}

/// `{ x, y }`: a point (the approach point).
fn point_table(ctx: &mut Ctx, path: String, node: &Node) -> Checked<Point> {
    let elsewhere: &[(&[&str], &str)] = &[(
        &["heading"],
        "impact, separation, end_of_rotation or rest (the approach point has no heading)",
    )];
    let t = ctx.section(&path, node, POINT_KEYS, elsewhere)?;
    let x = coordinate(ctx, &t, "x");
    let y = coordinate(ctx, &t, "y");
    Ok(Point::new(x?, y?))
}

fn coordinate(ctx: &mut Ctx, t: &Section, key: &str) -> Checked<f64> {
    let what = "scene coordinate of the mass centre";
    let v = ctx.req_quantity(t, key, COORDINATE, what)?;
    within_scene(ctx, t.path_of(key), t.get(key), v)
}

/// A scene coordinate: a length on the ground, any value as read (then
/// within [`MAX_COORDINATE`]).
const COORDINATE: Quantity = Quantity::ground(Range::ANY);

/// Scene coordinates beyond ±1000 km (in any unit) are typing errors, and
/// their differences could overflow.
const MAX_COORDINATE: f64 = 1e6;

fn within_scene(ctx: &mut Ctx, path: String, node: Option<&Node>, v: f64) -> Checked<f64> {
    if v.abs() <= MAX_COORDINATE {
        Ok(v)
    } else {
        let value = node.map(Node::render).unwrap_or_default();
        Err(ctx.error(path, value, "a scene coordinate beyond ±1000 km is not meaningful"))
    }
}

/// A `path` point: `[x, y]` or `{ x, y }`.
fn path_point(ctx: &mut Ctx, path: String, node: &Node) -> Checked<Point> {
    match node {
        Node::Array(items) if items.len() == 2 => {
            let mut xy = [Ok(0.0); 2];
            for (i, item) in items.iter().enumerate() {
                let at = format!("{path}[{}]", i + 1);
                xy[i] = ctx
                    .node_quantity(at.clone(), item, COORDINATE)
                    .and_then(|v| within_scene(ctx, at, Some(item), v));
            }
            let [x, y] = xy;
            Ok(Point::new(x?, y?))
        }
        Node::Array(items) => Err(ctx.error(
            path,
            node.render(),
            format!("a path point is [x, y]: 2 coordinates, found {}", items.len()),
        )),
        Node::Table(_) => point_table(ctx, path, node),
        other => Err(ctx.error(
            path,
            other.render(),
            format!("expected a point [x, y] or {{ x, y }}, found {}", other.kind()),
        )),
    }
}

impl SceneRead {
    /// "(12, -3) ft".
    fn at(&self, ctx: &Ctx, p: Point) -> String {
        let c = |v: f64| plain((ctx.units.from_si(v, Length, Ground) * 100.0).round() / 100.0);
        format!("({}, {}) {}", c(p.x), c(p.y), ctx.symbol(Length, Ground))
    }

    /// "61°", "-90°" (the report's way of writing angles).
    fn angle(ctx: &Ctx, a: f64) -> String {
        let deg = ctx.units.from_si(a, Angle, Body);
        format!("{}°", plain((deg * 100.0).round() / 100.0))
    }

    /// Record ν_o (when from the approach point).
    pub(crate) fn derive_approach_course(&self, ctx: &mut Ctx, course: f64) {
        let source = match self.scene.approach {
            Some(p) => format!(
                "direction from the approach point {} to the impact position {}",
                self.at(ctx, p),
                self.at(ctx, self.scene.impact.at)
            ),
            None => "stopped: its heading at impact".to_string(),
        };
        ctx.derive("ν_o, approach course", course, Angle, Body, source);
    }

    /// Record β_o.
    pub(crate) fn derive_sideslip(&self, ctx: &mut Ctx, course: f64, sideslip: f64) {
        let source = format!(
            "approach course {} − heading at impact {}, wrapped to ±180°",
            Self::angle(ctx, course),
            Self::angle(ctx, self.scene.impact.heading)
        );
        ctx.derive("β_o, approach sideslip", sideslip, Angle, Body, source);
    }

    /// The separation course used: the reduction's, or the heading when the
    /// vehicle did not move after separation (U_s = 0: any course will do).
    pub(crate) fn separation_course(&self) -> f64 {
        self.reduction
            .separation_course
            .unwrap_or(self.scene.separation.heading)
    }

    /// Record ν_s.
    pub(crate) fn derive_separation_course(&self, ctx: &mut Ctx) {
        let sep = self.scene.separation.at;
        let source = match self.reduction.course_target {
            None => "the vehicle does not move after separation (rest = separation), so U_s = 0 and ν_s does not matter: taken as the separation heading".to_string(),
            Some(target) => {
                let (what, p) = match target {
                    Target::PathPoint(0) => ("the first path point".to_string(), self.scene.path[0]),
                    Target::PathPoint(i) => (
                        format!("path point {} (the first away from the separation position)", i + 1),
                        self.scene.path[i],
                    ),
                    Target::EndOfRotation => (
                        "the end-of-rotation position".to_string(),
                        self.scene.end_of_rotation.map_or(self.scene.rest.at, |e| e.at),
                    ),
                    Target::Rest => ("the rest position".to_string(), self.scene.rest.at),
                };
                format!(
                    "direction from the separation position {} to {what} {}",
                    self.at(ctx, sep),
                    self.at(ctx, p)
                )
            }
        };
        ctx.derive("ν_s, separation course", self.separation_course(), Angle, Body, source);
    }

    /// Record ψ_s, s_s, s_f.
    pub(crate) fn derive_run_out(&self, ctx: &mut Ctx) {
        let r = &self.reduction;
        let sc = &self.scene;
        let sep_heading = if self.separation_heading_given {
            format!("separation heading {}", Self::angle(ctx, sc.separation.heading))
        } else {
            format!(
                "separation heading (the impact heading) {}",
                Self::angle(ctx, sc.separation.heading)
            )
        };
        let (end, end_heading) = match sc.end_of_rotation {
            Some(e) => ("end-of-rotation heading", e.heading),
            None => ("rest heading", sc.rest.heading),
        };
        ctx.derive(
            "ψ_s, spin angle",
            r.spin_angle,
            Angle,
            Body,
            format!(
                "{end} {} − {sep_heading} (signed, full turns kept)",
                Self::angle(ctx, end_heading)
            ),
        );
        let through = match sc.path.len() {
            0 => String::new(),
            1 => " through 1 path point".to_string(),
            n => format!(" through {n} path points"),
        };
        let from = format!(
            "path length from the separation position {}",
            self.at(ctx, sc.separation.at)
        );
        match sc.end_of_rotation {
            Some(e) => {
                let on = scene::locate(&scene::polyline(sc), e.at).map_or(0.0, |o| o.off);
                let near = if on > scene::SAME_POINT {
                    format!(" (its nearest point on the path, {} off)", ctx.show(on, Length, Ground))
                } else {
                    String::new()
                };
                ctx.derive(
                    "s_s, spin distance",
                    r.spin_distance,
                    Length,
                    Ground,
                    format!("{from} to the end of rotation {}{near}{through}", self.at(ctx, e.at)),
                );
                ctx.derive(
                    "s_f, final translation",
                    r.final_distance,
                    Length,
                    Ground,
                    format!(
                        "path length from the end of rotation {} to the rest position {}",
                        self.at(ctx, e.at),
                        self.at(ctx, sc.rest.at)
                    ),
                );
            }
            None => {
                ctx.derive(
                    "s_s, spin distance",
                    r.spin_distance,
                    Length,
                    Ground,
                    format!("{from} to the rest position {}{through}", self.at(ctx, sc.rest.at)),
                );
                ctx.derive(
                    "s_f, final translation",
                    r.final_distance,
                    Length,
                    Ground,
                    "no end_of_rotation: the rotation lasts to rest".to_string(),
                );
            }
        }
    }
}

/// ν_o, β_o and ν_s of a vehicle: from its keys, or from its scene (a key
/// that the scene also gives is an error naming both).
pub(crate) struct Courses {
    pub(crate) approach_course: Checked<f64>,
    pub(crate) approach_sideslip: Checked<f64>,
    pub(crate) separation_course: Checked<Option<f64>>,
}

/// "given twice" at `key` of the vehicle; `derived` is the scene's value
/// when it could be found.
fn twice(ctx: &mut Ctx, v: &Section, key: &str, from: &str, derived: Option<String>) -> crate::fields::Reported {
    let value = v.get(key).map(Node::render).unwrap_or_default();
    let derived = derived.map(|d| format!(" ({d})")).unwrap_or_default();
    ctx.error(
        v.path_of(key),
        value,
        format!("given twice: {from} gives it too{derived}; give one of the two"),
    )
}

/// The courses of vehicle `v`, with `scene` when it has one.
pub(crate) fn courses(ctx: &mut Ctx, v: &Section, scene: Option<Checked<&SceneRead>>, stopped: bool) -> Courses {
    let read_course =
        |ctx: &mut Ctx| ctx.req_quantity(v, "approach_course", Quantity::ANGLE, "direction of travel at impact");
    let scene = match scene {
        None => {
            return Courses {
                approach_course: read_course(ctx),
                approach_sideslip: ctx.quantity_or(v, "approach_sideslip", Quantity::ANGLE, 0.0),
                separation_course: ctx.opt_quantity(v, "separation_course", Quantity::ANGLE),
            }
        }
        Some(Err(reported)) => {
            // The scene's own errors are reported; a key it would give too
            // is still given twice.
            let from = v.path_of("scene");
            let has_approach = matches!(v.get("scene"), Some(Node::Table(e)) if e.iter().any(|(k, _)| k == "approach"));
            for key in ["approach_course", "approach_sideslip", "separation_course"] {
                let conflict = key != "approach_course" || has_approach;
                if conflict && v.has(key) {
                    let from = if key == "approach_course" {
                        format!("{from}.approach")
                    } else {
                        from.clone()
                    };
                    twice(ctx, v, key, &from, None);
                } else {
                    let _ = ctx.opt_quantity(v, key, Quantity::ANGLE);
                }
            }
            return Courses {
                approach_course: Err(reported),
                approach_sideslip: Err(reported),
                separation_course: Err(reported),
            };
        }
        Some(Ok(scene)) => scene,
    };

    let heading = scene.scene.impact.heading;
    let approach_course = match (scene.reduction.approach_course, v.has("approach_course")) {
        (Some(nu), true) => {
            let from = format!("{}.approach", scene.path);
            let shown = ctx.show(nu, Angle, Body);
            Err(twice(ctx, v, "approach_course", &from, Some(shown)))
        }
        (Some(nu), false) => {
            scene.derive_approach_course(ctx, nu);
            Ok(nu)
        }
        (None, true) => read_course(ctx),
        (None, false) if stopped => {
            scene.derive_approach_course(ctx, heading);
            Ok(heading)
        }
        (None, false) => {
            let what = format!(
                "{}; or give {}.approach, a point before impact",
                ctx.with_unit("direction of travel at impact", Angle, Body),
                scene.path
            );
            Err(ctx.missing(v.path_of("approach_course"), &what))
        }
    };
    let approach_sideslip = match approach_course {
        Err(e) => {
            let _ = ctx.opt_quantity(v, "approach_sideslip", Quantity::ANGLE);
            Err(e)
        }
        Ok(nu) => {
            let beta = scene::sideslip(nu, heading);
            if v.has("approach_sideslip") {
                let shown = format!("course − heading at impact = {}", ctx.show(beta, Angle, Body));
                Err(twice(ctx, v, "approach_sideslip", &scene.path, Some(shown)))
            } else {
                scene.derive_sideslip(ctx, nu, beta);
                Ok(beta)
            }
        }
    };
    let separation_course = if v.has("separation_course") {
        let shown = ctx.show(scene.separation_course(), Angle, Body);
        Err(twice(ctx, v, "separation_course", &scene.path, Some(shown)))
    } else {
        scene.derive_separation_course(ctx);
        Ok(Some(scene.separation_course()))
    };
    Courses {
        approach_course,
        approach_sideslip,
        separation_course,
    }
}
