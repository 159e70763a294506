//! Inputs given with their uncertainty: a table in place of a number,
//! `{ value = 0.7, sd = 0.05 }`, `{ min = 0.65, max = 0.8 }`,
//! `{ min, mode, max }` or `{ value, plus_minus }`, each member a quantity
//! like any other (a bare number in case units or a string with its unit).
//!
//! The case holds the nominal value as if it were written plainly; each
//! distribution (SI) goes to [`Case::uncertain`] with its field path and the
//! [`Target`] it varies. The rules are in `docs/uncertainty.md`.

use crash_core::case::Case;
use crash_core::uncertain::{Distribution, Target, Uncertain};
use crash_core::units::{Dimension, LengthKind};

use crate::fields::{Checked, Ctx, Range, Reported};
use crate::tree::Node;

/// Members of an uncertainty table.
pub(crate) const MEMBER_KEYS: &[&str] = &["value", "sd", "min", "max", "mode", "plus_minus"];

/// Other words for the members, for the suggestion of an unknown key.
const ALIASES: &[(&str, &str)] = &[
    ("mean", "value"),
    ("nominal", "value"),
    ("centre", "value"),
    ("center", "value"),
    ("std", "sd"),
    ("stdev", "sd"),
    ("stddev", "sd"),
    ("sigma", "sd"),
    ("standard_deviation", "sd"),
    ("pm", "plus_minus"),
    ("plusminus", "plus_minus"),
    ("tolerance", "plus_minus"),
    ("±", "plus_minus"),
    ("minimum", "min"),
    ("lo", "min"),
    ("low", "min"),
    ("lower", "min"),
    ("maximum", "max"),
    ("hi", "max"),
    ("high", "max"),
    ("upper", "max"),
    ("peak", "mode"),
    ("likely", "mode"),
    ("most_likely", "mode"),
];

/// The inputs that accept an uncertainty, in case-file terms.
pub const SUPPORTED: &str = "weight or mass, front_axle, rear_axle, yaw_radius, approach_course, \
    approach_sideslip, approach_yaw_rate, separation_course, separation_speed, separation_yaw_rate; \
    trajectory spin_angle, spin_distance, final_distance, friction, braking; damage width, crush[k], \
    offset, pdof, scrape, stiffness A, B, G; edr speed, impact_speed, delta_v_longitudinal, \
    delta_v_lateral; options vehicle_friction, restitution";

/// An uncertain input as read, before it is matched to the built case.
#[derive(Clone, Debug)]
pub(crate) struct Read {
    path: String,
    /// The table as written, for messages.
    written: String,
    target: Target,
    distribution: Distribution,
    /// SI, as the field was read (before any wrapping by its reader).
    nominal: f64,
    dimension: Dimension,
    kind: LengthKind,
}

/// The field of the validated case that a case-file path names, if an
/// uncertainty may be given there. Paths are 1-based as in messages
/// (`vehicle[1].damage.crush[2]`); the target's indices are 0-based.
///
/// ```
/// use crash_case::uncertainty::target_of;
/// use crash_core::uncertain::Target;
/// assert_eq!(target_of("vehicle[2].trajectory.friction"), Some(Target::Friction(1)));
/// assert_eq!(target_of("vehicle[1].damage.crush[3]"), Some(Target::Crush(0, 2)));
/// assert_eq!(target_of("vehicle[1].damage.segments[1]"), None);
/// ```
pub fn target_of(path: &str) -> Option<Target> {
    use Target::*;
    match path {
        "options.vehicle_friction" => return Some(VehicleFriction),
        "options.restitution" => return Some(Restitution),
        _ => {}
    }
    let (n, rest) = path.strip_prefix("vehicle[")?.split_once("].")?;
    let i = match index(n)? {
        n @ 1..=2 => n - 1,
        _ => return None,
    };
    Some(match rest {
        "weight" | "mass" => Mass(i),
        "front_axle" => FrontAxle(i),
        "rear_axle" => RearAxle(i),
        "yaw_radius" => YawRadius(i),
        "approach_course" => ApproachCourse(i),
        "approach_sideslip" => ApproachSideslip(i),
        "approach_yaw_rate" => ApproachYawRate(i),
        "separation_course" => SeparationCourse(i),
        "separation_speed" => SeparationSpeed(i),
        "separation_yaw_rate" => SeparationYawRate(i),
        "trajectory.spin_angle" => SpinAngle(i),
        "trajectory.spin_distance" => SpinDistance(i),
        "trajectory.final_distance" => FinalDistance(i),
        "trajectory.friction" => Friction(i),
        "trajectory.braking" => Braking(i),
        "damage.width" => DamageWidth(i),
        "damage.offset" => DamageOffset(i),
        "damage.pdof" => Pdof(i),
        "damage.scrape" => Scrape(i),
        "damage.stiffness.A" => StiffnessA(i),
        "damage.stiffness.B" => StiffnessB(i),
        "damage.stiffness.G" => StiffnessG(i),
        "edr.speed" | "edr.impact_speed" => RecorderSpeed(i),
        "edr.delta_v_longitudinal" => RecorderLongitudinal(i),
        "edr.delta_v_lateral" => RecorderLateral(i),
        _ => {
            let k = index(rest.strip_prefix("damage.crush[")?.strip_suffix(']')?)?;
            Crush(i, k.checked_sub(1)?)
        }
    })
}

/// A 1-based index as a path writes it: digits only.
fn index(digits: &str) -> Option<usize> {
    if digits.is_empty() || !digits.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    digits.parse().ok()
}

/// Whether a table in place of a value is meant as an uncertainty: it has
/// one of the members (or a common other word for one).
pub(crate) fn looks_like_one(entries: &[(String, Node)]) -> bool {
    entries
        .iter()
        .any(|(k, _)| MEMBER_KEYS.contains(&k.as_str()) || ALIASES.iter().any(|(a, _)| a == k))
}

/// The rule for an uncertainty where none may be given.
pub(crate) fn not_supported(reason: &str) -> String {
    format!("an uncertainty is not supported here: {reason} (supported: {SUPPORTED})")
}

/// Why a path that is a quantity has no [`Target`].
fn reason(path: &str) -> &'static str {
    let last = path.rsplit('.').next().unwrap_or(path);
    if path.contains(".scene.") {
        "scene coordinates are fixed; give the run-out as spin_angle, spin_distance and final_distance to vary it"
    } else if path.contains(".corner.") {
        "the part of a corner damage on the adjoining face is fixed"
    } else if path.contains(".segments") {
        "the segment widths follow damage.width; give the width its uncertainty and they scale with it"
    } else if path.contains(".stiffness.") {
        "only A, B and G of stiffness = { A, B, G } can vary; a barrier line, class or vehicle is fixed"
    } else if path.starts_with("options.") {
        "of the options only vehicle_friction and restitution can vary"
    } else if last == "yaw_inertia" {
        "the yaw inertia is fixed; give yaw_radius (k = √(I/M)) with its uncertainty instead"
    } else if matches!(last, "length" | "width" | "front_overhang") && !path.contains(".damage") {
        "the body outline (length, width, front_overhang) is fixed"
    } else if path.contains(".surfaces") || path.contains(".wheels") || matches!(last, "grade" | "rolling_resistance") {
        "the run-out's surfaces, grade and wheels are fixed"
    } else {
        "this input is fixed"
    }
}

/// `path.key`, an empty key shown quoted.
fn member_path(path: &str, key: &str) -> String {
    if key.is_empty() {
        format!("{path}.\"\"")
    } else {
        format!("{path}.{key}")
    }
}

/// The members of an uncertainty table (SI), each optional.
#[derive(Clone, Copy, Debug, Default)]
struct Members {
    value: Option<f64>,
    sd: Option<f64>,
    min: Option<f64>,
    max: Option<f64>,
    mode: Option<f64>,
    plus_minus: Option<f64>,
}

/// A broken rule of an uncertainty table: at one member, or the table.
#[derive(Debug)]
struct Fault {
    member: Option<&'static str>,
    rule: String,
}

fn fault(member: Option<&'static str>, rule: impl Into<String>) -> Fault {
    Fault {
        member,
        rule: rule.into(),
    }
}

/// The table at `path` in place of a quantity: its nominal value (SI),
/// checked against `range` as a plain value would be; the distribution is
/// recorded in `ctx` for [`assemble`].
pub(crate) fn read(
    ctx: &mut Ctx,
    path: String,
    node: &Node,
    entries: &[(String, Node)],
    dim: Dimension,
    kind: LengthKind,
    range: Range,
) -> Checked<f64> {
    let Some(target) = target_of(&path) else {
        return Err(ctx.error(&path, node.render(), not_supported(reason(&path))));
    };
    let mut m = Members::default();
    // An unknown key is reported and the rest still checked; a member that
    // is not a quantity stops the checks (its absence would mislead them).
    let mut unknown: Option<Reported> = None;
    let mut unreadable: Option<Reported> = None;
    for (key, member) in entries {
        let slot = match key.as_str() {
            "value" => &mut m.value,
            "sd" => &mut m.sd,
            "min" => &mut m.min,
            "max" => &mut m.max,
            "mode" => &mut m.mode,
            "plus_minus" => &mut m.plus_minus,
            _ => {
                unknown = Some(ctx.error(member_path(&path, key), "", unknown_member(key)));
                continue;
            }
        };
        match ctx.convert(member, dim, kind) {
            Ok(v) => *slot = Some(v),
            Err(rule) => unreadable = Some(ctx.error(member_path(&path, key), member.render(), rule)),
        }
    }
    if let Some(reported) = unreadable {
        return Err(reported);
    }
    let show = |x: f64| ctx.show(x, dim, kind).trim_end().to_string();
    let formed = form(m, range, show).and_then(finite);
    if let (Some(reported), Ok(_)) = (unknown, &formed) {
        return Err(reported);
    }
    match formed {
        Ok((nominal, distribution)) => {
            ctx.uncertain.retain(|r| r.path != path);
            ctx.uncertain.push(Read {
                path,
                written: node.render(),
                target,
                distribution,
                nominal,
                dimension: dim,
                kind,
            });
            Ok(nominal)
        }
        Err(Fault { member, rule }) => {
            let (at, value) = match member {
                Some(key) => {
                    let value = entries
                        .iter()
                        .find(|(k, _)| k == key)
                        .map(|(_, v)| v.render())
                        .unwrap_or_default();
                    (member_path(&path, key), value)
                }
                None => (path, node.render()),
            };
            Err(ctx.error(at, value, rule))
        }
    }
}

/// Record the uncertainty an input has by default (SI), unless the case
/// gave it one at `path`: a normal of standard deviation `sd` about the
/// value read, unbounded (a recorder's figures, 49 CFR § 563.8; issue 12).
pub(crate) fn by_default(ctx: &mut Ctx, path: String, nominal: f64, sd: f64, dim: Dimension) {
    let Some(target) = target_of(&path) else { return };
    if ctx.uncertain.iter().any(|r| r.path == path) {
        return;
    }
    let written = ctx.show(nominal, dim, LengthKind::Vehicle);
    ctx.uncertain.push(Read {
        path,
        written,
        target,
        distribution: Distribution::Normal {
            mean: nominal,
            sd,
            min: if matches!(target, Target::RecorderSpeed(_)) {
                0.0
            } else {
                f64::NEG_INFINITY
            },
            max: f64::INFINITY,
        },
        nominal,
        dimension: dim,
        kind: LengthKind::Vehicle,
    });
}

/// "unknown key in an uncertainty; did you mean "sd"?".
fn unknown_member(key: &str) -> String {
    let lower = key.trim().to_lowercase();
    let near = ALIASES
        .iter()
        .find(|(a, _)| *a == lower)
        .map(|(_, k)| *k)
        .or_else(|| crate::fields::suggest(key, MEMBER_KEYS));
    match near {
        Some(near) => format!("unknown key in an uncertainty; did you mean {near:?}?"),
        None => format!("unknown key in an uncertainty; expected: {}", MEMBER_KEYS.join(", ")),
    }
}

/// The distribution the members describe and the nominal value, each rule
/// checked: the form (which members go together), a spread > 0, the
/// bounds in order, the mode and value within them, and every bound within
/// the field's `range` (a normal without bounds is truncated to it).
/// `show` writes an SI value in case units for messages.
fn form(m: Members, range: Range, show: impl Fn(f64) -> String) -> Result<(f64, Distribution), Fault> {
    check_bounds(&m, range, &show)?;
    if let (Some(_), Some(_)) = (m.sd, m.plus_minus) {
        return Err(fault(
            None,
            "give sd (a normal) or plus_minus (a uniform, value ± plus_minus), not both",
        ));
    }
    if let Some(sd) = m.sd {
        return normal(&m, sd, range, &show);
    }
    if let Some(pm) = m.plus_minus {
        return plus_minus(&m, pm, range, &show);
    }
    if let Some(c) = m.mode {
        return triangular(&m, c, &show);
    }
    match (m.min, m.max) {
        (Some(lo), Some(hi)) => {
            let nominal = m.value.unwrap_or(0.5 * (lo + hi));
            within("value", nominal, lo, hi, &show)?;
            Ok((nominal, Distribution::Uniform { min: lo, max: hi }))
        }
        (Some(_), None) => Err(fault(Some("max"), "missing; required (a uniform is { min, max })")),
        (None, Some(_)) => Err(fault(Some("min"), "missing; required (a uniform is { min, max })")),
        (None, None) if m.value.is_some() => Err(fault(
            None,
            "a value alone has no spread: give sd, plus_minus, or min and max (or write the number plainly)",
        )),
        (None, None) => Err(fault(
            None,
            "an empty uncertainty: give { value, sd }, { min, max }, { min, mode, max } or { value, plus_minus }",
        )),
    }
}

/// `x` within [lo, hi], or the fault of `key`.
fn within(key: &'static str, x: f64, lo: f64, hi: f64, show: &impl Fn(f64) -> String) -> Result<(), Fault> {
    if x < lo || x > hi {
        Err(fault(
            Some(key),
            format!("must lie within min {} and max {}", show(lo), show(hi)),
        ))
    } else {
        Ok(())
    }
}

/// The value and the given bounds keep the field's range, in order.
fn check_bounds(m: &Members, range: Range, show: &impl Fn(f64) -> String) -> Result<(), Fault> {
    // The nominal value first: the rule of a plain value.
    if let Some(v) = m.value {
        if !range.contains(v) {
            return Err(fault(Some("value"), range.describe()));
        }
    }
    // Given bounds must keep to the field's.
    for (key, x) in [("min", m.min), ("max", m.max), ("mode", m.mode)] {
        if let Some(x) = x {
            if !range.contains(x) {
                return Err(fault(
                    Some(key),
                    format!(
                        "{}: a distribution must stay within the field's bounds",
                        range.describe()
                    ),
                ));
            }
        }
    }
    if let (Some(lo), Some(hi)) = (m.min, m.max) {
        if lo >= hi {
            let rule = if lo > hi {
                format!("min {} must be below max {}", show(lo), show(hi))
            } else {
                format!(
                    "min = max = {}: a range of zero width; write the number plainly",
                    show(lo)
                )
            };
            return Err(fault(None, rule));
        }
    }
    Ok(())
}

/// The member `value`, which the form requires; `what` says what it is.
fn required_value(m: &Members, what: &str) -> Result<f64, Fault> {
    m.value
        .ok_or_else(|| fault(Some("value"), format!("missing; required ({what})")))
}

/// A spread member (`sd`, `plus_minus`), which must be > 0.
fn positive(member: &'static str, x: f64) -> Result<(), Fault> {
    if x <= 0.0 {
        Err(fault(Some(member), "must be > 0"))
    } else {
        Ok(())
    }
}

/// `{ value, sd[, min, max] }`: a normal, truncated to the bounds given or the field's.
fn normal(m: &Members, sd: f64, range: Range, show: &impl Fn(f64) -> String) -> Result<(f64, Distribution), Fault> {
    if m.mode.is_some() {
        return Err(fault(
            Some("mode"),
            "a mode belongs to a triangular { min, mode, max }, not to a normal with sd",
        ));
    }
    let mean = required_value(m, "the mean of the normal whose standard deviation is sd")?;
    positive("sd", sd)?;
    let (field_lo, field_hi) = range.bounds();
    let (lo, hi) = (m.min.unwrap_or(field_lo), m.max.unwrap_or(field_hi));
    if lo >= hi {
        let key = if m.min.is_some() { "min" } else { "max" };
        return Err(fault(
            Some(key),
            format!(
                "leaves the normal no room: it is truncated to min {} and max {}",
                show(lo),
                show(hi)
            ),
        ));
    }
    within("value", mean, lo, hi, show)?;
    Ok((
        mean,
        Distribution::Normal {
            mean,
            sd,
            min: lo,
            max: hi,
        },
    ))
}

/// `{ value, plus_minus }`: a uniform over value ± plus_minus.
fn plus_minus(m: &Members, pm: f64, range: Range, show: &impl Fn(f64) -> String) -> Result<(f64, Distribution), Fault> {
    for (key, x) in [("min", m.min), ("max", m.max), ("mode", m.mode)] {
        if x.is_some() {
            return Err(fault(
                Some(key),
                "plus_minus gives the range itself (value ± plus_minus); give min and max or plus_minus, not both",
            ));
        }
    }
    let v = required_value(m, "the centre of value ± plus_minus")?;
    positive("plus_minus", pm)?;
    let (lo, hi) = (v - pm, v + pm);
    if lo >= hi {
        // So small beside the value that v ± pm rounds to v itself.
        return Err(fault(
            Some("plus_minus"),
            "too small beside the value: value ± plus_minus is one number in double precision",
        ));
    }
    if !(range.contains(lo) && range.contains(hi)) {
        return Err(fault(
            Some("plus_minus"),
            format!(
                "value ± plus_minus spans {} to {}, beyond the field's bounds: {}",
                show(lo),
                show(hi),
                range.describe()
            ),
        ));
    }
    Ok((v, Distribution::Uniform { min: lo, max: hi }))
}

/// `{ min, mode, max[, value] }`: a triangular.
fn triangular(m: &Members, c: f64, show: &impl Fn(f64) -> String) -> Result<(f64, Distribution), Fault> {
    let (Some(lo), Some(hi)) = (m.min, m.max) else {
        return Err(fault(
            Some("mode"),
            "a mode needs min and max: a triangular is { min, mode, max }",
        ));
    };
    within("mode", c, lo, hi, show)?;
    let nominal = m.value.unwrap_or(c);
    within("value", nominal, lo, hi, show)?;
    Ok((
        nominal,
        Distribution::Triangular {
            min: lo,
            mode: c,
            max: hi,
        },
    ))
}

/// A distribution a sampler can draw from: its spread finite (a normal's
/// bounds may be infinite, a uniform's or triangular's not).
fn finite((nominal, d): (f64, Distribution)) -> Result<(f64, Distribution), Fault> {
    let (lo, hi) = d.bounds();
    let bounded = matches!(d, Distribution::Normal { .. }) || (hi - lo).is_finite();
    if bounded && d.sd().is_finite() {
        Ok((nominal, d))
    } else {
        Err(fault(None, "too wide a range: its spread is not a finite number"))
    }
}

/// Match every uncertainty read to the built case: the field it varies
/// must hold the value read (give or take whole turns of an angle, which
/// shift the distribution with it), and the run-out inputs may vary only
/// when the run-out is one surface, flat, braked by one fraction (else μ, θ
/// and the distances enter derived values that would not vary with them).
pub(crate) fn assemble(ctx: &mut Ctx, root: &Node, case: &Case) -> Checked<Vec<Uncertain>> {
    let read = std::mem::take(&mut ctx.uncertain);
    let mut out = Vec::with_capacity(read.len());
    let mut broken = None;
    for r in read {
        match matched(ctx, root, case, r) {
            Ok(u) => out.push(u),
            Err(reported) => broken = Some(reported),
        }
    }
    match broken {
        Some(reported) => Err(reported),
        None => Ok(out),
    }
}

/// Relative agreement between the value read and the value the case holds.
const SAME_VALUE: f64 = 1e-9;

fn matched(ctx: &mut Ctx, root: &Node, case: &Case, r: Read) -> Checked<Uncertain> {
    use Target::*;
    let refuse = |ctx: &mut Ctx, reason: String| Err(ctx.error(&r.path, &r.written, not_supported(&reason)));
    if let SpinAngle(i) | SpinDistance(i) | FinalDistance(i) | Friction(i) | Braking(i) = r.target {
        if let Some(key) = reduced_run_out(root, i) {
            return refuse(
                ctx,
                format!(
                    "the run-out of vehicle[{}] is reduced with {key}, which the derived friction, braking \
                     and drag depend on; vary the run-out inputs of one surface, no grade, braking as a fraction",
                    i + 1
                ),
            );
        }
    }
    if let ApproachCourse(i) = r.target {
        if vehicle_member(root, i, "scene").is_some() {
            return refuse(
                ctx,
                format!(
                    "vehicle[{}].scene gives the heading at impact, from which the approach sideslip is \
                     derived with this course; it would not vary with it",
                    i + 1
                ),
            );
        }
    }
    let Some(held) = r.target.get(case) else {
        return refuse(
            ctx,
            "the reconstruction does not use this input in this case".to_string(),
        );
    };
    let shift = held - r.nominal;
    let same = shift.abs() <= SAME_VALUE * r.nominal.abs().max(held.abs()).max(f64::MIN_POSITIVE);
    let turns = shift / std::f64::consts::TAU;
    let whole_turns = r.dimension == Dimension::Angle && (turns - turns.round()).abs() < 1e-9;
    let distribution = if same {
        r.distribution
    } else if whole_turns {
        shifted(r.distribution, shift)
    } else {
        return refuse(
            ctx,
            "the case derives the value it uses from this one, so varying it would not reach the reconstruction"
                .to_string(),
        );
    };
    Ok(Uncertain {
        path: r.path,
        target: r.target,
        distribution,
        nominal: held,
        dimension: r.dimension,
        kind: r.kind,
    })
}

/// The key of vehicle `i`'s trajectory (0-based) that makes its run-out a
/// reduction rather than the paper's one μ and one θ, if any.
fn reduced_run_out(root: &Node, i: usize) -> Option<&'static str> {
    let trajectory = vehicle_member(root, i, "trajectory")?;
    ["surfaces", "grade", "wheels"]
        .into_iter()
        .find(|k| member(trajectory, k).is_some())
}

/// `key` of vehicle `i`'s table (0-based) as parsed.
fn vehicle_member<'a>(root: &'a Node, i: usize, key: &str) -> Option<&'a Node> {
    let Node::Array(items) = member(root, "vehicle")? else {
        return None;
    };
    member(items.get(i)?, key)
}

/// `key` of a table node.
fn member<'a>(node: &'a Node, key: &str) -> Option<&'a Node> {
    match node {
        Node::Table(entries) => entries.iter().find(|(k, _)| k == key).map(|(_, v)| v),
        _ => None,
    }
}

/// A distribution moved by `by` (an angle by whole turns).
fn shifted(d: Distribution, by: f64) -> Distribution {
    match d {
        Distribution::Uniform { min, max } => Distribution::Uniform {
            min: min + by,
            max: max + by,
        },
        Distribution::Normal { mean, sd, min, max } => Distribution::Normal {
            mean: mean + by,
            sd,
            min: min + by,
            max: max + by,
        },
        Distribution::Triangular { min, mode, max } => Distribution::Triangular {
            min: min + by,
            mode: mode + by,
            max: max + by,
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn members(value: Option<f64>, sd: Option<f64>, min: Option<f64>, max: Option<f64>) -> Members {
        Members {
            value,
            sd,
            min,
            max,
            ..Members::default()
        }
    }

    fn show(x: f64) -> String {
        crate::fields::plain(x)
    }

    #[test]
    fn paths_to_targets() {
        use Target::*;
        assert_eq!(target_of("vehicle[1].weight"), Some(Mass(0)));
        assert_eq!(target_of("vehicle[2].mass"), Some(Mass(1)));
        assert_eq!(target_of("vehicle[2].damage.crush[1]"), Some(Crush(1, 0)));
        assert_eq!(target_of("vehicle[1].damage.stiffness.B"), Some(StiffnessB(0)));
        assert_eq!(target_of("options.restitution"), Some(Restitution));
        for none in [
            "vehicle[3].weight",
            "vehicle[0].weight",
            "vehicle[+1].weight",
            "vehicle[1].damage.crush[0]",
            "vehicle[1].damage.crush[x]",
            "vehicle[1].damage.crush[1",
            "vehicle[1].damage.stiffness.intercept",
            "vehicle[1].damage.corner.crush[1]",
            "vehicle[1].length",
            "vehicle[1].scene.rest.x",
            "options.rho_cap",
            "weight",
            "",
        ] {
            assert_eq!(target_of(none), None, "{none}");
        }
    }

    #[test]
    fn a_normal_without_bounds_is_cut_at_the_fields() {
        let friction = crash_core::rules::FRICTION;
        let (nominal, d) = form(members(Some(0.75), Some(0.05), None, None), friction, show).unwrap();
        assert_relative_eq!(nominal, 0.75);
        assert_eq!(
            d,
            Distribution::Normal {
                mean: 0.75,
                sd: 0.05,
                min: 0.0,
                max: 2.0
            }
        );
        let (_, d) = form(members(Some(1.0), Some(0.5), None, None), Range::ANY, show).unwrap();
        assert_eq!(d.bounds(), (f64::NEG_INFINITY, f64::INFINITY));
        // One bound given: the other is the field's.
        let (_, d) = form(members(Some(0.75), Some(0.05), Some(0.6), None), friction, show).unwrap();
        assert_eq!(d.bounds(), (0.6, 2.0));
    }

    #[test]
    fn faults_name_the_member() {
        let friction = crash_core::rules::FRICTION;
        let f = form(members(Some(0.75), Some(0.05), Some(-0.1), None), friction, show).unwrap_err();
        assert_eq!(f.member, Some("min"));
        assert_eq!(
            f.rule,
            "must be > 0 and ≤ 2: a distribution must stay within the field's bounds"
        );
        let f = form(members(Some(0.75), Some(0.0), None, None), friction, show).unwrap_err();
        assert_eq!((f.member, f.rule.as_str()), (Some("sd"), "must be > 0"));
        let f = form(members(None, None, Some(0.8), Some(0.7)), friction, show).unwrap_err();
        assert_eq!((f.member, f.rule.as_str()), (None, "min 0.8 must be below max 0.7"));
        // A normal cut by min at the field's upper bound has no room.
        let braking = crash_core::rules::FRACTION;
        let f = form(members(Some(1.0), Some(0.1), Some(1.0), None), braking, show).unwrap_err();
        assert_eq!(f.member, Some("min"));
    }

    #[test]
    fn angles_shift_by_whole_turns() {
        let d = shifted(
            Distribution::Triangular {
                min: 1.0,
                mode: 2.0,
                max: 3.0,
            },
            -1.0,
        );
        assert_eq!(
            d,
            Distribution::Triangular {
                min: 0.0,
                mode: 1.0,
                max: 2.0
            }
        );
    }
}
