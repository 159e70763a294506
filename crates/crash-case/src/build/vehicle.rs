//! One `[[vehicle]]` table: a vehicle, or a barrier (`barrier = true`),
//! with its `[vehicle.scene]` and `[vehicle.trajectory]`.

use crash_core::case::{self, Vehicle};
use crash_core::units::Dimension::{self, Inertia, Length, Mass, YawRate};
use crash_core::units::LengthKind::Vehicle as Body;

use super::damage::{self, DAMAGE_KEYS, STIFFNESS_KEYS};
use crate::fields::{Checked, Ctx, Quantity, Range, Section, TreeFields};
use crate::source;
use crate::tree::Node;

// The scene and trajectory readers are children of this module, in files
// of their own beside it (build/mod.rs belongs to another change).
use super::{scene, trajectory};

use scene::SCENE_KEYS;
pub(crate) use trajectory::TRAJECTORY_KEYS;
use trajectory::{Geometry, WHEEL_KEYS};

/// Keys of a `[[vehicle]]` table: those of its size first, then those of
/// its motion and damage ([`NOT_FOR_A_BARRIER`]).
pub(crate) const VEHICLE_KEYS: &[&str] = &[
    "name",
    "barrier",
    "weight",
    "mass",
    "front_axle",
    "rear_axle",
    "yaw_radius",
    "yaw_inertia",
    "length",
    "width",
    "front_overhang",
    "approach_course",
    // A barrier may not have these.
    "stopped",
    "approach_sideslip",
    "approach_yaw_rate",
    "separation_course",
    "separation_speed",
    "separation_yaw_rate",
    "edr",
    "scene",
    "trajectory",
    "damage",
];

/// Keys a barrier (`barrier = true`) may not have: it does not move before
/// or after the impact, and it is not crushed. The vehicle's keys from
/// `stopped` on.
const NOT_FOR_A_BARRIER: &[&str] = VEHICLE_KEYS.split_at(12).1;

/// Vehicle number `n` (1-based) from its table.
pub(crate) fn vehicle(ctx: &mut Ctx, n: usize, node: &Node) -> Checked<Vehicle> {
    let path = format!("vehicle[{n}]");
    let elsewhere: &[(&[&str], &str)] = &[
        (TRAJECTORY_KEYS, "[vehicle.trajectory]"),
        (DAMAGE_KEYS, "[vehicle.damage]"),
        (STIFFNESS_KEYS, "[vehicle.damage] stiffness = { ... }"),
        (SCENE_KEYS, "[vehicle.scene]"),
        (WHEEL_KEYS, "[vehicle.trajectory] wheels = { ... }"),
        (super::edr::EDR_KEYS, "[vehicle.edr]"),
    ];
    let v = ctx.section(&path, node, VEHICLE_KEYS, elsewhere)?;
    let barrier = ctx.opt_bool(&v, "barrier");
    if let Ok(Some(true)) = barrier {
        return barrier_vehicle(ctx, n, &v);
    }
    let stopped = ctx.opt_bool(&v, "stopped").map(|b| b.unwrap_or(false));

    let name = ctx
        .opt_string(&v, "name")
        .map(|s| s.map_or_else(|| format!("Vehicle {n}"), str::to_string));
    let mass = one_of(ctx, &v, MASS_KEYS, "vehicle weight").map(|(_, m)| m);
    let (a, b) = source::axles(&mut TreeFields { ctx, section: &v });
    let yaw = one_of(ctx, &v, YAW_KEYS, "k, yaw radius of gyration");
    let yaw_radius = yaw.and_then(|yaw| radius_of_gyration(ctx, &v, yaw, mass));

    // The body outline: needed to place damage on a face.
    let (length, width, front_overhang) =
        source::outline(&mut TreeFields { ctx, section: &v }, v.has("damage"), (&a, &b));

    let is_stopped = stopped.unwrap_or(false);
    let scene = v
        .get("scene")
        .map(|node| scene::read(ctx, v.path_of("scene"), node, is_stopped));
    if let (Some(Ok(read)), Some(slot)) = (&scene, n.checked_sub(1).and_then(|i| ctx.scenes.get_mut(i))) {
        *slot = Some(read.scene.clone());
    }
    let courses = scene::courses(ctx, &v, scene.as_ref().map(|s| s.as_ref().map_err(|e| *e)), is_stopped);
    let approach_yaw_rate = ctx.quantity_or(&v, "approach_yaw_rate", Quantity::of(YawRate, Range::ANY), 0.0);
    let (separation_speed, separation_yaw_rate) = source::separation(&mut TreeFields { ctx, section: &v });

    let trajectory = match v.get("trajectory") {
        None => Ok(None),
        Some(node) => {
            let geometry = match &scene {
                None => Geometry::Keys,
                Some(Ok(scene)) => Geometry::Scene(scene),
                Some(Err(reported)) => Geometry::Failed(*reported),
            };
            let axles = a.and_then(|a| b.map(|b| (a, b)));
            trajectory::trajectory(ctx, &v.path_of("trajectory"), node, geometry, axles).map(Some)
        }
    };
    let damage = match v.get("damage") {
        None => Ok(None),
        Some(node) => {
            let body = damage::Outline {
                mass,
                length: length.map(Option::unwrap_or_default),
                width: width.map(Option::unwrap_or_default),
            };
            damage::damage(ctx, &v.path_of("damage"), node, body).map(Some)
        }
    };

    let recorder = v
        .get("edr")
        .map(|node| super::edr::recorder(ctx, &v.path_of("edr"), node))
        .transpose();

    barrier?;
    let body = case::Body {
        mass: mass?,
        front_axle: a?,
        rear_axle: b?,
        yaw_radius: yaw_radius?,
        length: length?.unwrap_or(0.0),
        width: width?.unwrap_or(0.0),
        front_overhang: front_overhang?.unwrap_or(0.0),
    };
    Ok(Vehicle {
        approach_sideslip: courses.approach_sideslip?,
        approach_yaw_rate: approach_yaw_rate?,
        separation_course: courses.separation_course?,
        separation_speed: separation_speed?,
        separation_yaw_rate: separation_yaw_rate?,
        trajectory: trajectory?,
        damage: damage?,
        stopped: stopped?,
        recorder: recorder?,
        ..Vehicle::new(name?, body, courses.approach_course?)
    })
}

/// Exactly one of two keys giving the same thing (the weight or the mass,
/// the yaw radius or the yaw inertia), each > 0: which one (0 or 1) and its
/// SI value.
fn one_of(ctx: &mut Ctx, v: &Section, keys: [(&str, Dimension); 2], what: &str) -> Checked<(usize, f64)> {
    let [(first, first_dim), (second, _)] = keys;
    match at_most_one_of(ctx, v, keys)? {
        Some(given) => Ok(given),
        None => {
            let what = format!("{}; or give {second}", ctx.with_unit(what, first_dim, Body));
            Err(ctx.missing(v.path_of(first), &what))
        }
    }
}

/// At most one of two keys giving the same thing, each > 0: which one (0
/// or 1) and its SI value, or `None` when neither is given.
fn at_most_one_of(
    ctx: &mut Ctx,
    v: &Section,
    [(first, first_dim), (second, second_dim)]: [(&str, Dimension); 2],
) -> Checked<Option<(usize, f64)>> {
    let x = ctx.opt_quantity(v, first, Quantity::of(first_dim, Range::POSITIVE));
    let y = ctx.opt_quantity(v, second, Quantity::of(second_dim, Range::POSITIVE));
    match (x?, y?) {
        (Some(x), None) => Ok(Some((0, x))),
        (None, Some(y)) => Ok(Some((1, y))),
        (Some(_), Some(_)) => {
            let value = v.get(second).map(Node::render).unwrap_or_default();
            Err(ctx.error(v.path_of(second), value, format!("give {first} or {second}, not both")))
        }
        (None, None) => Ok(None),
    }
}

/// The keys of the weight (or mass).
const MASS_KEYS: [(&str, Dimension); 2] = [("weight", Mass), ("mass", Mass)];

/// The keys of k, the yaw radius of gyration (or the yaw inertia).
const YAW_KEYS: [(&str, Dimension); 2] = [("yaw_radius", Length), ("yaw_inertia", Inertia)];

/// k from `yaw_radius` (key 0) or from a yaw inertia I (key 1) as
/// k = √(I/M), which needs the mass M > 0.
fn radius_of_gyration(ctx: &mut Ctx, v: &Section, (key, x): (usize, f64), mass: Checked<f64>) -> Checked<f64> {
    match (key, mass) {
        (0, _) => Ok(x),
        (_, Ok(m)) if m > 0.0 => Ok((x / m).sqrt()),
        (_, Ok(_)) => {
            let value = v.get("yaw_inertia").map(Node::render).unwrap_or_default();
            Err(ctx.error(v.path_of("yaw_inertia"), value, "needs weight or mass (k = √(I/M))"))
        }
        (_, Err(e)) => Err(e),
    }
}

/// A barrier or fixed object (`barrier = true`): only `name` is expected;
/// `approach_course` (the direction its struck face points, for the record)
/// and the size keys are optional and checked like a vehicle's; the keys of
/// motion and damage are refused. Numbers not given are 0 ([`Vehicle::fixed`]
/// says what it is; the reconstruction uses none of them).
fn barrier_vehicle(ctx: &mut Ctx, n: usize, v: &Section) -> Checked<Vehicle> {
    let mut refused = Ok(());
    for key in NOT_FOR_A_BARRIER {
        if let Some(node) = v.get(key) {
            refused = Err(ctx.error(
                v.path_of(key),
                node.render(),
                "not for a barrier (barrier = true): a fixed object does not move and is not crushed; remove it",
            ));
        }
    }
    let name = ctx
        .opt_string(v, "name")
        .map(|s| s.map_or_else(|| format!("Barrier {n}"), str::to_string));
    let size = |ctx: &mut Ctx, key: &str, q: Quantity| ctx.opt_quantity(v, key, q).map(Option::unwrap_or_default);
    let mass = at_most_one_of(ctx, v, MASS_KEYS).map(|m| m.map_or(0.0, |(_, m)| m));
    let front_axle = size(ctx, "front_axle", Quantity::SIZE);
    let rear_axle = size(ctx, "rear_axle", Quantity::SIZE);
    let yaw_radius = match at_most_one_of(ctx, v, YAW_KEYS) {
        Ok(Some(yaw)) => radius_of_gyration(ctx, v, yaw, mass),
        Ok(None) => Ok(0.0),
        Err(e) => Err(e),
    };
    let length = size(ctx, "length", Quantity::SIZE);
    let width = size(ctx, "width", Quantity::SIZE);
    let front_overhang = size(ctx, "front_overhang", Quantity::of(Length, Range::NON_NEGATIVE));
    let approach_course = ctx.quantity_or(v, "approach_course", Quantity::ANGLE, 0.0);
    refused?;
    let body = case::Body {
        mass: mass?,
        front_axle: front_axle?,
        rear_axle: rear_axle?,
        yaw_radius: yaw_radius?,
        length: length?,
        width: width?,
        front_overhang: front_overhang?,
    };
    Ok(Vehicle {
        fixed: true,
        ..Vehicle::new(name?, body, approach_course?)
    })
}

/// Only one of the two vehicles may be a barrier: the error, at the second
/// one's `barrier` key. `items` are the `[[vehicle]]` tables as parsed.
///
/// Called by `build::vehicles` once both tables are read.
#[allow(dead_code)] // until build/mod.rs calls it (another change owns that file)
pub(crate) fn barrier_pair(ctx: &mut Ctx, items: &[Node]) {
    let is_barrier = |node: &Node| match node {
        Node::Table(entries) => entries
            .iter()
            .any(|(k, v)| k == "barrier" && matches!(v, Node::Bool(true))),
        _ => false,
    };
    let barriers: Vec<usize> = items
        .iter()
        .enumerate()
        .filter(|(_, node)| is_barrier(node))
        .map(|(i, _)| i + 1)
        .collect();
    if let [first, second, ..] = barriers.as_slice() {
        ctx.error(
            format!("vehicle[{second}].barrier"),
            "true",
            format!("only one of the two may be a barrier; vehicle[{first}] is one already"),
        );
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_barrier_has_no_motion_or_damage() {
        assert_eq!(super::NOT_FOR_A_BARRIER[0], "stopped");
        assert_eq!(super::NOT_FOR_A_BARRIER.last(), Some(&"damage"));
        assert!(!super::NOT_FOR_A_BARRIER.contains(&"approach_course"));
    }
}
