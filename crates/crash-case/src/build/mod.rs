//! From the generic tree to the validated [`Case`]: units resolved,
//! defaults filled, every rule checked once, every error collected.

mod damage;
mod edr;
mod scene;
mod trajectory;
mod vehicle;

use crash_core::agreement::{AgreementOptions, PairKind};
use crash_core::case::{Case, Mode, Options};
use crash_core::units::{Dimension, UnitSystem};

use crate::fields::{Checked, Ctx, Quantity, Range, Section};
use crate::tree::Node;
use crate::FieldError;

/// Keys of the top level.
const TOP_KEYS: &[&str] = &["title", "units", "mode", "together", "vehicle", "options"];

/// Keys of `[options]`.
const OPTION_KEYS: &[&str] = &[
    "rebound_limit",
    "common_velocity_limit",
    "vehicle_friction",
    "rho_cap",
    "restitution",
    "oblique",
    "oblique_factor_cap",
    "rebound_factor",
    "lever_arm",
    "pdof_tolerance",
    "colinearity_tolerance",
    "axial_limit",
    "axial_simplification",
    "agreement_sigmas",
    "model_error",
];

/// Members of each pair's table in `[options.model_error]`.
const MODEL_ERROR_MEMBERS: &[&str] = &["site_relative", "site_absolute", "damage_relative", "damage_absolute"];

/// The keys of a case file's tables, each once: the top level,
/// `[[vehicle]]`, its trajectory, damage, stiffness and scene, `[options]`
/// and a pair's model error, and the members of a value given with its
/// uncertainty (in that order).
pub(crate) fn keys() -> Vec<&'static str> {
    let tables: [&[&str]; 9] = [
        TOP_KEYS,
        vehicle::VEHICLE_KEYS,
        vehicle::TRAJECTORY_KEYS,
        damage::DAMAGE_KEYS,
        damage::STIFFNESS_KEYS,
        scene::SCENE_KEYS,
        OPTION_KEYS,
        MODEL_ERROR_MEMBERS,
        crate::uncertainty::MEMBER_KEYS,
    ];
    let mut all: Vec<&'static str> = Vec::new();
    for key in tables.into_iter().flatten() {
        if !all.contains(key) {
            all.push(key);
        }
    }
    all
}

/// Build the validated case from a parsed file, or every error in it.
/// The surveyed scene data of vehicle 1 and 2, where the case gives it.
pub type Surveyed = [Option<crash_core::scene::Scene>; 2];

pub(crate) fn case(root: &Node) -> Result<Case, Vec<FieldError>> {
    case_with_scenes(root).map(|(case, _)| case)
}

/// [`case`], with each vehicle's `[vehicle.scene]` as surveyed.
pub(crate) fn case_with_scenes(root: &Node) -> Result<(Case, Surveyed), Vec<FieldError>> {
    let mut ctx = Ctx::new();
    let built = if matches!(root, Node::Table(_)) {
        build(&mut ctx, root)
    } else {
        Err(ctx.error(
            "(top level)",
            root.render(),
            format!("expected a table of keys, found {}", root.kind()),
        ))
    };
    let scenes = std::mem::take(&mut ctx.scenes);
    let errors = ctx.into_errors();
    match built {
        Ok(case) if errors.is_empty() => Ok((case, scenes)),
        _ => Err(errors),
    }
}

fn build(ctx: &mut Ctx, root: &Node) -> Checked<Case> {
    let elsewhere: &[(&[&str], &str)] = &[(vehicle::VEHICLE_KEYS, "[[vehicle]]"), (OPTION_KEYS, "[options]")];
    let top = ctx.section("", root, TOP_KEYS, elsewhere)?;

    // The unit system first: it gives bare numbers their meaning.
    let units = ctx.opt_enum::<UnitSystem>(&top, "units").map(Option::unwrap_or_default);
    ctx.units = units.unwrap_or_default();
    let mode = ctx.opt_enum::<Mode>(&top, "mode").map(Option::unwrap_or_default);
    let title = ctx.opt_string(&top, "title").map(|t| t.unwrap_or_default().to_string());
    // The vehicles did not separate: one combined run-out (vehicle 1's trajectory).
    let together = ctx.opt_bool(&top, "together").map(|b| b.unwrap_or(false));
    let vehicles = vehicles(ctx, &top);
    // The model-error priors follow the stiffness sources and the courses.
    let agreement = match (&vehicles, &together) {
        (Ok(vs), Ok(t)) => AgreementOptions::defaults_for(vs, *t),
        _ => AgreementOptions::default(),
    };
    let default = Options {
        agreement,
        ..Options::default()
    };
    let options = match top.get("options") {
        None => Ok(default),
        Some(node) => options(ctx, node, default),
    };
    let mut case = Case {
        title: title?,
        units: units?,
        mode: mode?,
        vehicles: vehicles?,
        options: options?,
        together: together?,
        derived: std::mem::take(&mut ctx.derived),
        uncertain: Vec::new(),
    };
    // `separation = "simulation"`: the separation state from the run-out
    // simulation to the surveyed rest, before the uncertain inputs are
    // matched (they vary the nominal case, not the simulation).
    if let Some(Node::Array(items)) = top.get("vehicle") {
        trajectory::simulated_separation(ctx, items, &mut case)?;
    }
    // The inputs given with an uncertainty, matched to the fields they vary.
    case.uncertain = crate::uncertainty::assemble(ctx, root, &case)?;
    Ok(case)
}

/// The `[[vehicle]]` array: exactly two tables.
fn vehicles(ctx: &mut Ctx, top: &Section) -> Checked<[crash_core::case::Vehicle; 2]> {
    let items = match top.get("vehicle") {
        None => return Err(ctx.error("vehicle", "", "missing; exactly two [[vehicle]] tables are required")),
        Some(Node::Array(items)) => items,
        Some(other) => {
            return Err(ctx.error(
                "vehicle",
                other.render(),
                format!(
                    "expected an array of two tables ([[vehicle]] twice), found {}",
                    other.kind()
                ),
            ))
        }
    };
    vehicle::barrier_pair(ctx, items);
    let built: Vec<Checked<_>> = items
        .iter()
        .enumerate()
        .map(|(i, node)| {
            ctx.vehicle = Some(i);
            let v = vehicle::vehicle(ctx, i + 1, node);
            ctx.vehicle = None;
            v
        })
        .collect();
    let count = match items.len() {
        2 => Ok(()),
        1 => Err(ctx.error("vehicle", "", "1 vehicle given; exactly two are required")),
        n => Err(ctx.error("vehicle", "", format!("{n} vehicles given; exactly two are required"))),
    };
    count?;
    let mut built = built.into_iter();
    match (built.next(), built.next()) {
        (Some(first), Some(second)) => Ok([first?, second?]),
        // unreachable: two items were counted
        _ => Err(ctx.error("vehicle", "", "exactly two are required")),
    }
}

/// `[options]`, defaults from [`Options::default`].
fn options(ctx: &mut Ctx, node: &Node, d: Options) -> Checked<Options> {
    use crash_core::rules::{AXIAL_LIMIT, OBLIQUE_FACTOR_CAP, RESTITUTION, RHO_CAP};
    use Dimension::*;
    let o = ctx.section("options", node, OPTION_KEYS, &[])?;
    // Each option quantity: its key, dimension, range and default.
    let q = |ctx: &mut Ctx, key: &str, dim: Dimension, range: Range, default: f64| {
        ctx.quantity_or(&o, key, Quantity::of(dim, range), default)
    };
    let pos = Range::POSITIVE;
    let rebound_limit = q(ctx, "rebound_limit", Speed, pos, d.rebound_limit);
    let common_velocity_limit = q(ctx, "common_velocity_limit", Speed, pos, d.common_velocity_limit);
    let vehicle_friction = ctx.quantity_or(&o, "vehicle_friction", Quantity::FRICTION, d.vehicle_friction);
    let rho_cap = q(ctx, "rho_cap", Ratio, RHO_CAP, d.rho_cap);
    let restitution = ctx.opt_quantity(&o, "restitution", Quantity::ratio(RESTITUTION));
    let oblique = ctx.opt_enum(&o, "oblique").map(|w| w.unwrap_or(d.oblique));
    let oblique_factor_cap = q(
        ctx,
        "oblique_factor_cap",
        Ratio,
        OBLIQUE_FACTOR_CAP,
        d.oblique_factor_cap,
    );
    let rebound_factor = ctx
        .opt_enum(&o, "rebound_factor")
        .map(|w| w.unwrap_or(d.rebound_factor));
    let lever_arm = ctx.opt_enum(&o, "lever_arm").map(|w| w.unwrap_or(d.lever_arm));
    let pdof_tolerance = q(ctx, "pdof_tolerance", Angle, pos, d.pdof_tolerance);
    let colinearity_tolerance = q(ctx, "colinearity_tolerance", Angle, pos, d.colinearity_tolerance);
    let axial_limit = q(ctx, "axial_limit", Angle, AXIAL_LIMIT, d.axial_limit);
    let axial_simplification = ctx
        .opt_bool(&o, "axial_simplification")
        .map(|b| b.unwrap_or(d.axial_simplification));
    let agreement = agreement(ctx, &o, d.agreement);
    Ok(Options {
        rebound_limit: rebound_limit?,
        common_velocity_limit: common_velocity_limit?,
        vehicle_friction: vehicle_friction?,
        rho_cap: rho_cap?,
        restitution: restitution?,
        oblique: oblique?,
        oblique_factor_cap: oblique_factor_cap?,
        rebound_factor: rebound_factor?,
        lever_arm: lever_arm?,
        pdof_tolerance: pdof_tolerance?,
        colinearity_tolerance: colinearity_tolerance?,
        axial_limit: axial_limit?,
        axial_simplification: axial_simplification?,
        agreement: agreement?,
    })
}

/// `agreement_sigmas` and `[options.model_error]`: how the paired outputs
/// are judged (`crash_core::agreement`). Each pair's table may set any of
/// the two branches' relative (a number or "15 %") and absolute parts (a
/// quantity in the pair's unit); what it leaves out keeps its default.
fn agreement(ctx: &mut Ctx, o: &Section, default: AgreementOptions) -> Checked<AgreementOptions> {
    let mut out = default;
    let sigmas = ctx.quantity_or(o, "agreement_sigmas", Quantity::ratio(Range::POSITIVE), out.sigmas);
    let mut failure = sigmas.err();
    if let Some(node) = o.get("model_error") {
        let path = o.path_of("model_error");
        let keys: Vec<&str> = PairKind::ALL.iter().map(|k| k.key()).collect();
        match ctx.section(&path, node, &keys, &[]) {
            Err(e) => failure = Some(e),
            Ok(table) => {
                for kind in PairKind::ALL {
                    let Some(node) = table.get(kind.key()) else { continue };
                    let path = table.path_of(kind.key());
                    let s = match ctx.section(&path, node, MODEL_ERROR_MEMBERS, &[]) {
                        Ok(s) => s,
                        Err(e) => {
                            failure = Some(e);
                            continue;
                        }
                    };
                    let t = out.tolerance_mut(kind);
                    for (branch, relative, absolute) in [
                        (&mut t.site, "site_relative", "site_absolute"),
                        (&mut t.damage, "damage_relative", "damage_absolute"),
                    ] {
                        match ctx.opt_quantity(&s, relative, Quantity::ratio(Range::NON_NEGATIVE)) {
                            Ok(x) => branch.relative = x.unwrap_or(branch.relative),
                            Err(e) => failure = Some(e),
                        }
                        match ctx.opt_quantity(&s, absolute, Quantity::of(kind.dimension(), Range::NON_NEGATIVE)) {
                            Ok(x) => branch.absolute = x.unwrap_or(branch.absolute),
                            Err(e) => failure = Some(e),
                        }
                    }
                }
            }
        }
    }
    match failure {
        Some(e) => Err(e),
        None => {
            out.sigmas = sigmas?;
            Ok(out)
        }
    }
}
