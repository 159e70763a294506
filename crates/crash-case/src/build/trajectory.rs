//! `[vehicle.trajectory]`: the run-out from separation to rest, with the
//! friction along it (one μ, or several surfaces), a grade, and the braking
//! fraction (one θ, or the state of each wheel), reduced to the one μ and
//! one θ of the spin analysis and the exact drag of the final translation.
//! The reduction rules are in `docs/scene.md`.

use crash_core::case::Trajectory;
use crash_core::surface::{self, Braking, Stretch, Surface, WheelState, Wheels};
use crash_core::units::Dimension::{Angle, Length, Ratio};
use crash_core::units::LengthKind::{Ground, Vehicle as Body};

use super::scene::{SceneRead, SCENE_KEYS};
use super::vehicle::VEHICLE_KEYS;
use crate::build::damage::DAMAGE_KEYS;
use crate::fields::{plain, Checked, Ctx, Quantity, Range, Reported, Section, TreeFields};
use crate::source;
use crate::tree::Node;

/// Keys of `[vehicle.trajectory]`.
pub(crate) const TRAJECTORY_KEYS: &[&str] = &[
    "spin_angle",
    "spin_distance",
    "final_distance",
    "friction",
    "surfaces",
    "grade",
    "braking",
    "wheels",
    "rolling_resistance",
    "separation",
];

/// The words of `separation`: the separation state from the spin analysis
/// (1.6, the default) or from the run-out simulation to the surveyed rest.
const SEPARATION_WORDS: &[&str] = &["spin", "simulation"];

/// Keys of one entry of `surfaces`.
const SURFACE_KEYS: &[&str] = &["distance", "friction", "grade"];

/// Keys of `wheels`.
pub(crate) const WHEEL_KEYS: &[&str] = &["front_left", "front_right", "rear_left", "rear_right"];

/// Rolling resistance of a free wheel, as a fraction of its load, when
/// `rolling_resistance` is not given (DOMAIN.md: θ 0.01–0.02 free rolling).
pub(crate) const ROLLING_RESISTANCE: f64 = 0.015;

/// A grade: a ratio within [`rules::GRADE`](crash_core::rules::GRADE).
const GRADE: Quantity = Quantity::ratio(crash_core::rules::GRADE);

/// Where ψ_s, s_s and s_f come from.
pub(crate) enum Geometry<'a> {
    /// The `spin_angle`, `spin_distance`, `final_distance` keys.
    Keys,
    /// The vehicle's `[vehicle.scene]`.
    Scene(&'a SceneRead),
    /// The scene had errors (already reported).
    Failed(Reported),
}

/// Relative difference below which the final drag is θμ (no `final_drag`).
const SAME_DRAG: f64 = 1e-12;

/// `[vehicle.trajectory]`. `axles` are (a, b) of the vehicle, for `wheels`.
pub(crate) fn trajectory(
    ctx: &mut Ctx,
    path: &str,
    node: &Node,
    geometry: Geometry,
    axles: Checked<(f64, f64)>,
) -> Checked<Trajectory> {
    let elsewhere: &[(&[&str], &str)] = &[
        (VEHICLE_KEYS, "[[vehicle]]"),
        (DAMAGE_KEYS, "[vehicle.damage]"),
        (SCENE_KEYS, "[vehicle.scene]"),
        (WHEEL_KEYS, "wheels = { front_left = ..., ... }"),
        (&["distance"], "surfaces = [{ distance = ..., friction = ... }]"),
    ];
    let t = ctx.section(path, node, TRAJECTORY_KEYS, elsewhere)?;
    let (spin_angle, spin_distance, final_distance) = run_out(ctx, &t, geometry);

    let grade = ctx.quantity_or(&t, "grade", GRADE, 0.0);
    let surfaces = surfaces(ctx, &t, grade);
    let braking = braking(ctx, &t, axles);

    let separation = ctx.opt_word(&t, "separation", SEPARATION_WORDS);
    if let (Ok(Some(1)), Some(i)) = (&separation, ctx.vehicle) {
        ctx.simulate_separation[i] = Some(t.path_of("separation"));
    }

    let (s_s, s_f, psi) = (spin_distance?, final_distance?, spin_angle?);
    separation?;
    let (surfaces, braking, grade) = (surfaces?, braking?, grade?);
    let shares = axles.ok().map(|(a, b)| surface::axle_shares(a, b));
    let (friction, braking_fraction, final_drag) =
        reduce(ctx, &t, (psi, s_s, s_f), &surfaces, &braking, grade, shares)?;
    Ok(Trajectory {
        spin_angle: psi,
        spin_distance: s_s,
        final_distance: s_f,
        friction,
        braking: braking_fraction,
        final_drag,
    })
}

/// ψ_s, s_s, s_f from the keys or from the scene.
fn run_out(ctx: &mut Ctx, t: &Section, geometry: Geometry) -> (Checked<f64>, Checked<f64>, Checked<f64>) {
    let keys = ["spin_angle", "spin_distance", "final_distance"];
    match geometry {
        Geometry::Keys => {
            let mut fields = TreeFields { ctx, section: t };
            crate::source::run_out(&mut fields, "travel of the mass centre while spinning")
        }
        Geometry::Failed(reported) => (Err(reported), Err(reported), Err(reported)),
        Geometry::Scene(scene) => {
            let r = &scene.reduction;
            let values = [r.spin_angle, r.spin_distance, r.final_distance];
            let dims = [(Angle, Body), (Length, Ground), (Length, Ground)];
            let mut out = [Ok(0.0); 3];
            for (i, key) in keys.iter().enumerate() {
                out[i] = match t.get(key) {
                    Some(node) => {
                        let derived = ctx.show(values[i], dims[i].0, dims[i].1);
                        Err(ctx.error(
                            t.path_of(key),
                            node.render(),
                            format!(
                                "given twice: {} gives it too ({derived}); give one of the two",
                                scene.path
                            ),
                        ))
                    }
                    None => Ok(values[i]),
                };
            }
            if out.iter().all(Result::is_ok) {
                scene.derive_run_out(ctx);
            }
            let [a, b, c] = out;
            (a, b, c)
        }
    }
}

/// `friction` or `surfaces`, as a list of surfaces (one open-ended for `friction`).
fn surfaces(ctx: &mut Ctx, t: &Section, grade: Checked<f64>) -> Checked<Vec<Surface>> {
    let friction = source::friction(&mut TreeFields { ctx, section: t });
    let list = ctx.opt_array(t, "surfaces");
    let grade_or = grade.unwrap_or(0.0);
    match (friction?, list?) {
        (Some(_), Some(_)) => {
            let value = t.get("surfaces").map(Node::render).unwrap_or_default();
            Err(ctx.error(
                t.path_of("surfaces"),
                value,
                "give friction (one surface) or surfaces, not both",
            ))
        }
        (None, None) => Err(ctx.missing(
            t.path_of("friction"),
            &format!(
                "{}; or surfaces = [{{ distance, friction }}, ...]",
                source::FRICTION_WHAT
            ),
        )),
        (Some(mu), None) => {
            grade?;
            Ok(vec![Surface {
                length: None,
                friction: mu,
                grade: grade_or,
            }])
        }
        (None, Some(items)) => {
            let path = t.path_of("surfaces");
            if items.is_empty() {
                return Err(ctx.error(path, "[]", "needs at least one surface { distance, friction }"));
            }
            let n = items.len();
            let read: Vec<Checked<Surface>> = items
                .iter()
                .enumerate()
                .map(|(k, item)| one_surface(ctx, &format!("{path}[{}]", k + 1), item, k + 1 == n, grade_or))
                .collect();
            grade?;
            read.into_iter().collect()
        }
    }
}

/// One entry of `surfaces`.
fn one_surface(ctx: &mut Ctx, path: &str, node: &Node, last: bool, grade: f64) -> Checked<Surface> {
    let s = ctx.section(path, node, SURFACE_KEYS, &[])?;
    let length = ctx.opt_quantity(&s, "distance", Quantity::ground(Range::POSITIVE));
    let friction = ctx.req_quantity(
        &s,
        "friction",
        Quantity::FRICTION,
        "tyre-road friction μ on this surface",
    );
    let own_grade = ctx.quantity_or(&s, "grade", GRADE, grade);
    let length = match length? {
        None if !last => Err(ctx.missing(
            s.path_of("distance"),
            &ctx.with_unit(
                "length of this surface along the path; only the last may run on to rest",
                Length,
                Ground,
            ),
        )),
        given => Ok(given),
    };
    Ok(Surface {
        length: length?,
        friction: friction?,
        grade: own_grade?,
    })
}

/// `braking` or `wheels` (with `rolling_resistance`).
fn braking(ctx: &mut Ctx, t: &Section, axles: Checked<(f64, f64)>) -> Checked<Braking> {
    let theta = source::braking(&mut TreeFields { ctx, section: t });
    let rolling = ctx.opt_quantity(
        t,
        "rolling_resistance",
        Quantity::ratio(crash_core::rules::ROLLING_RESISTANCE),
    );
    let wheels = match t.get("wheels") {
        None => Ok(None),
        Some(node) => wheels(ctx, &t.path_of("wheels"), node).map(Some),
    };
    let (theta, rolling, wheels) = (theta?, rolling?, wheels?);
    match (theta, wheels) {
        (Some(_), Some(_)) => {
            let value = t.get("wheels").map(Node::render).unwrap_or_default();
            Err(ctx.error(t.path_of("wheels"), value, "give braking or wheels, not both"))
        }
        (theta, None) => {
            if rolling.is_some() {
                let value = t.get("rolling_resistance").map(Node::render).unwrap_or_default();
                return Err(ctx.error(
                    t.path_of("rolling_resistance"),
                    value,
                    "is used only with wheels = { ... } (rolling wheels); with braking it has no effect",
                ));
            }
            Ok(Braking::uniform(theta.unwrap_or(1.0)))
        }
        (None, Some(w)) => {
            let (a, b) = axles?;
            Ok(surface::wheel_braking(&w, a, b, rolling.unwrap_or(ROLLING_RESISTANCE)))
        }
    }
}

/// `wheels = { front_left = "locked", ... }`: every wheel's state.
fn wheels(ctx: &mut Ctx, path: &str, node: &Node) -> Checked<Wheels> {
    let w = ctx.section(path, node, WHEEL_KEYS, &[])?;
    let mut states = [Ok(WheelState::Locked); 4];
    for (i, key) in WHEEL_KEYS.iter().enumerate() {
        states[i] = match w.get(key) {
            None => Err(ctx.missing(w.path_of(key), "\"locked\", \"rolling\", or a braking fraction 0-1")),
            Some(node) => wheel(ctx, w.path_of(key), node),
        };
    }
    let [fl, fr, rl, rr] = states;
    Ok(Wheels {
        front_left: fl?,
        front_right: fr?,
        rear_left: rl?,
        rear_right: rr?,
    })
}

/// One wheel: "locked", "rolling", or a fraction 0–1 (a number or "50 %").
fn wheel(ctx: &mut Ctx, path: String, node: &Node) -> Checked<WheelState> {
    const RULE: &str = "expected \"locked\", \"rolling\", or a braking fraction from 0 to 1";
    if let Node::Str(s) = node {
        match s.trim().to_lowercase().as_str() {
            "locked" => return Ok(WheelState::Locked),
            "rolling" => return Ok(WheelState::Rolling),
            word if word.chars().next().is_some_and(char::is_alphabetic) => {
                let rule = match crate::fields::suggest(word, &["locked", "rolling"]) {
                    Some(near) => format!("{RULE}; did you mean {near:?}?"),
                    None => RULE.to_string(),
                };
                return Err(ctx.error(path, node.render(), rule));
            }
            _ => {}
        }
    }
    match node {
        Node::Int(_) | Node::Float(_) | Node::Str(_) => {
            let f = ctx.node_quantity(path, node, Quantity::FRACTION)?;
            Ok(WheelState::Braked(f))
        }
        other => Err(ctx.error(path, other.render(), format!("{RULE}; found {}", other.kind()))),
    }
}

/// μ and θ of the spin analysis and the final drag, with their derivations.
fn reduce(
    ctx: &mut Ctx,
    t: &Section,
    (psi, s_s, s_f): (f64, f64, f64),
    surfaces: &[Surface],
    braking: &Braking,
    grade: f64,
    shares: Option<(f64, f64)>,
) -> Checked<(f64, f64, Option<f64>)> {
    let several = t.has("surfaces");
    // Coverage: the surfaces must reach the rest position.
    let spin = surface::stretches(surfaces, 0.0, s_s);
    let last = surface::stretches(surfaces, s_s, s_s + s_f);
    let (spin, last) = match (spin, last) {
        (Ok(a), Ok(b)) => (a, b),
        (Err(covered), _) | (_, Err(covered)) => {
            let path = format!("{}[{}].distance", t.path_of("surfaces"), surfaces.len());
            let value = t
                .get("surfaces")
                .and_then(|n| match n {
                    Node::Array(items) => items.last(),
                    _ => None,
                })
                .and_then(|n| match n {
                    Node::Table(e) => e.iter().find(|(k, _)| k == "distance").map(|(_, v)| v.render()),
                    _ => None,
                })
                .unwrap_or_default();
            let rule = format!(
                "the surfaces cover {} of the {} run-out (spin {} + final {}); leave out the last distance to run it on to rest",
                ctx.show(covered, Length, Ground),
                ctx.show(s_s + s_f, Length, Ground),
                ctx.show(s_s, Length, Ground),
                ctx.show(s_f, Length, Ground),
            );
            return Err(ctx.error(path, value, rule));
        }
    };

    // The spin's μ: the distance-weighted mean of μ cos γ + sin γ.
    let at_start = surface::surface_at(surfaces, 0.0);
    let mean = surface::effective_friction(&spin)
        .or_else(|| at_start.and_then(|s| surface::effective_friction(&[s])))
        .unwrap_or(f64::NAN);
    if mean.is_nan() || mean <= 0.0 {
        let rule = format!(
            "over the spin the drag factor μ cos γ + sin γ is {} ≤ 0: the vehicle could not slow down on this grade",
            plain((mean * 1e4).round() / 1e4)
        );
        return Err(grade_error(ctx, t, rule));
    }
    let theta = braking.fraction(mean);
    if theta > 1.0 {
        let value = t.get("wheels").map(Node::render).unwrap_or_default();
        let rule = format!(
            "gives θ = {} > 1: the rolling resistance exceeds the friction μ = {}",
            plain((theta * 1e4).round() / 1e4),
            plain((mean * 1e4).round() / 1e4)
        );
        return Err(ctx.error(t.path_of("wheels"), value, rule));
    }
    // No rotation: 1.1 takes only θμ; μ = D̄/θ makes it exact on a grade.
    let graded_spin = spin.iter().any(|s| s.grade != 0.0);
    let slide = psi == 0.0 && theta > 0.0 && graded_spin;
    let friction = if slide {
        let d = surface::mean_drag(&spin, braking).unwrap_or(mean);
        if d <= 0.0 {
            let rule = format!(
                "over the slide the drag factor θ μ cos γ + sin γ is {} ≤ 0: the vehicle could not slow down on this grade",
                plain((d * 1e4).round() / 1e4)
            );
            return Err(grade_error(ctx, t, rule));
        }
        d / theta
    } else {
        mean
    };

    // The final translation: its own surfaces, summed exactly.
    if let Err(k) = surface::speed_before(0.0, &last, braking) {
        let rule = format!(
            "the vehicle would speed up down this grade over the final translation ({} at μ {}): it could not have come to rest there",
            ctx.show(last[k].length, Length, Ground),
            plain(last[k].friction)
        );
        return Err(grade_error(ctx, t, rule));
    }
    let final_drag = surface::mean_drag(&last, braking).filter(|d| {
        let plain_drag = theta * friction;
        s_f > 0.0 && (d - plain_drag).abs() > SAME_DRAG * d.abs().max(plain_drag.abs())
    });

    // What was derived, and from what.
    let graded = grade != 0.0 || surfaces.iter().any(|s| s.grade != 0.0);
    if grade != 0.0 {
        ctx.derive(
            "γ, grade angle",
            grade.atan(),
            Angle,
            Body,
            format!("atan of the grade {} (rise over run, + uphill)", percent(grade)),
        );
    }
    if several || graded {
        let source = if slide {
            format!(
                "no rotation: the mean drag θ μ cos γ + sin γ over the {} slide ({}) divided by θ = {}, so that 1.1 is exact",
                ground(ctx, s_s),
                stretch_list(ctx, &spin),
                plain((theta * 1e4).round() / 1e4)
            )
        } else if spin.is_empty() {
            "μ cos γ + sin γ where the run-out begins (no spin distance)".to_string()
        } else {
            format!(
                "distance-weighted mean of μ cos γ + sin γ over the {} spin distance: {}",
                ground(ctx, s_s),
                stretch_list(ctx, &spin)
            )
        };
        ctx.derive("μ, tyre–road friction", friction, Ratio, Body, source);
    }
    if let (true, Some(shares)) = (t.has("wheels"), shares) {
        ctx.derive(
            "θ, braking fraction",
            theta,
            Ratio,
            Body,
            wheel_source(t, braking, shares, mean),
        );
    }
    if let Some(d) = final_drag {
        ctx.derive(
            "D_f, final drag factor",
            d,
            Ratio,
            Body,
            format!(
                "U_f² = Σ 2 g s_k (θ μ_k cos γ_k + sin γ_k) over the {} final translation: {}",
                ground(ctx, s_f),
                stretch_list(ctx, &last)
            ),
        );
    }
    Ok((friction, theta, final_drag))
}

/// An error about the grade: at `grade` if given, else at `surfaces`.
fn grade_error(ctx: &mut Ctx, t: &Section, rule: String) -> crate::fields::Reported {
    let key = if t.has("grade") || !t.has("surfaces") {
        "grade"
    } else {
        "surfaces"
    };
    let value = t.get(key).map(Node::render).unwrap_or_default();
    ctx.error(t.path_of(key), value, rule)
}

/// "+5 %".
fn percent(grade: f64) -> String {
    let p = (grade * 1e4).round() / 1e2;
    if p > 0.0 {
        format!("+{} %", plain(p))
    } else {
        format!("{} %", plain(p))
    }
}

/// "20 ft at μ 0.75, 13 ft at μ 0.4 on +3 %".
fn stretch_list(ctx: &Ctx, stretches: &[Stretch]) -> String {
    stretches
        .iter()
        .map(|s| {
            let on = if s.grade != 0.0 {
                format!(" on {}", percent(s.grade))
            } else {
                String::new()
            };
            format!("{} at μ {}{on}", ground(ctx, s.length), plain(s.friction))
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// "static load shares ...: front_left locked, ...".
fn wheel_source(t: &Section, braking: &Braking, (front, rear): (f64, f64), friction: f64) -> String {
    let states: Vec<String> = WHEEL_KEYS
        .iter()
        .filter_map(|k| {
            let node = match t.get("wheels")? {
                Node::Table(e) => e.iter().find(|(key, _)| key == k).map(|(_, v)| v)?,
                _ => return None,
            };
            let state = match node {
                Node::Str(s) => s.trim().to_lowercase(),
                other => other.render(),
            };
            Some(format!("{k} {state}"))
        })
        .collect();
    let mut source = format!(
        "Σ load share × state, each wheel half its axle's static share (front b/(a+b) = {} %, rear a/(a+b) = {} %): {}; braked {}",
        plain((front * 1e4).round() / 1e2),
        plain((rear * 1e4).round() / 1e2),
        states.join(", "),
        plain((braking.braked * 1e4).round() / 1e4)
    );
    if braking.rolling > 0.0 {
        source.push_str(&format!(
            " + rolling {} × {} / μ {}",
            plain((braking.rolling * 1e4).round() / 1e4),
            plain(braking.rolling_resistance),
            plain((friction * 1e4).round() / 1e4)
        ));
    }
    source
}

/// A ground distance for a source text, to 0.01 of the case unit: "37.97 ft".
fn ground(ctx: &Ctx, si: f64) -> String {
    let v = ctx.units.from_si(si, Length, Ground);
    format!("{} {}", plain((v * 100.0).round() / 100.0), ctx.symbol(Length, Ground))
}

/// `separation = "simulation"`: each such vehicle's U_s, ν_s and ψ̇_s set
/// to the separation state that the run-out simulation needs to bring it
/// from the scene's separation pose to the surveyed rest
/// (`crash_core::simulate::case::to_surveyed_rest`, started from the spin
/// analysis's), so that the momentum solution uses them; each recorded as
/// derived. An error names the key when the vehicle has no
/// `[vehicle.scene]`, when it gives its separation state directly, or when
/// no separation state reaches the surveyed rest.
pub(crate) fn simulated_separation(
    ctx: &mut Ctx,
    vehicle_nodes: &[Node],
    case: &mut crash_core::case::Case,
) -> Checked<()> {
    use crash_core::units::Dimension::{Speed, YawRate};
    let mut failed = None;
    for i in 0..2 {
        let Some(path) = ctx.simulate_separation[i].clone() else {
            continue;
        };
        let value = "\"simulation\"";
        let Some(scene) = ctx.scenes[i].clone() else {
            failed = Some(ctx.error(
                &path,
                value,
                format!(
                    "the simulation needs vehicle {}'s [vehicle.scene] with its separation and rest positions and headings",
                    i + 1
                ),
            ));
            continue;
        };
        let given: Vec<&str> = ["separation_speed", "separation_yaw_rate", "separation_course"]
            .into_iter()
            .filter(|k| match vehicle_nodes.get(i) {
                Some(Node::Table(entries)) => entries.iter().any(|(key, _)| key == k),
                _ => false,
            })
            .collect();
        if !given.is_empty() {
            failed = Some(ctx.error(
                &path,
                value,
                format!(
                    "the separation state comes from the simulation, but vehicle {} also gives {}: give one or the other",
                    i + 1,
                    given.join(", ")
                ),
            ));
            continue;
        }
        // Start from the spin analysis's separation state (1.6).
        let rec = crash_core::reconstruct::reconstruct(case);
        let guess = rec.separation[i].runout.map(|r| {
            (
                r.separation_speed,
                rec.separation[i].course.unwrap_or(scene.separation.heading),
                r.yaw_rate,
            )
        });
        let fit = match crash_core::simulate::case::to_surveyed_rest(case, i, &scene, guess) {
            Ok(fit) if fit.converged => fit,
            Ok(fit) => {
                let (d, unit) = (
                    ctx.units.from_si(fit.residual_distance, Length, Ground),
                    ctx.symbol(Length, Ground),
                );
                failed = Some(ctx.error(
                    &path,
                    value,
                    format!(
                        "no separation state brings vehicle {} from its separation pose to the surveyed rest (closest: {d:.2} {unit} and {:.1}° off)",
                        i + 1,
                        fit.residual_heading.to_degrees()
                    ),
                ));
                continue;
            }
            Err(why) => {
                failed = Some(ctx.error(&path, value, why.0));
                continue;
            }
        };
        let v = &mut case.vehicles[i];
        v.separation_speed = Some(fit.speed);
        v.separation_yaw_rate = Some(fit.yaw_rate);
        v.separation_course = Some(fit.course);
        // The scene's ν_s is replaced: its record goes.
        case.derived
            .retain(|d| !(d.vehicle == Some(i) && d.quantity.starts_with("ν_s")));
        let source = "the run-out simulation from the scene's separation pose to the surveyed rest ([vehicle.trajectory] separation = \"simulation\"; docs/simulation.md)";
        for (quantity, value, dim) in [
            ("U_s, separation speed", fit.speed, Speed),
            ("ν_s, separation course", fit.course, Angle),
            ("ψ̇_s, separation yaw rate", fit.yaw_rate, YawRate),
        ] {
            case.derived.push(crash_core::case::Derived {
                vehicle: Some(i),
                quantity: quantity.to_string(),
                value,
                dimension: dim,
                ground: false,
                source: source.to_string(),
            });
        }
    }
    failed.map_or(Ok(()), Err)
}
