//! `[vehicle.damage]`: the crush profile and the stiffness of the face.

use crash_core::case::{CrushProfile, Damage, DamagePart, Face, Stiffness, StiffnessSource};
use crash_core::stiffness::from_barrier_line;
use crash_core::units::Dimension::{Force, ForcePerArea, ForcePerLength, Length, Speed, SpeedPerLength};
use crash_core::units::LengthKind::Vehicle as Body;
use crash_stiffness::classes::{default_test_width, rear_adjusted, rotated_class_stiffness, ClassFace};

use super::vehicle::{TRAJECTORY_KEYS, VEHICLE_KEYS};
use crate::fields::{Checked, Ctx, Quantity, Range, Section, TreeFields};
use crate::source;
use crate::tree::Node;

/// Keys of `[vehicle.damage]`.
pub(crate) const DAMAGE_KEYS: &[&str] = &[
    "face",
    "width",
    "crush",
    "segments",
    "offset",
    "pdof",
    "scrape",
    "stiffness",
    "corner",
];

/// Keys of `[vehicle.damage.corner]`: the part of a corner damage on the
/// adjoining face (the paper's Figure 2c), with that face's coefficients.
pub(crate) const CORNER_KEYS: &[&str] = &["face", "width", "crush", "segments", "offset", "stiffness"];

/// Keys of `stiffness = { ... }`, in four forms:
///
/// - `{ A, B, G }`: the coefficients (G optional, default A²/2B).
/// - `{ intercept, slope, test_width }`: a barrier line (eq. 3.1) with this
///   vehicle's mass; `test_width` w_T defaults to the vehicle's overall
///   width for every face (`crash_stiffness::classes::default_test_width`).
/// - `{ class = 1..5 }`: CRASH3 size class, the paper's Table 1 line of the
///   damaged face (side for left and right) turned into A, B, G by eq. 3.1
///   with this vehicle's mass and `test_width` (same default). With
///   `intercept = V_o'` the line is first rotated about its 30 mph point to
///   that intercept (0 ≤ V_o' < 30 mph; the paper's adjustment).
///   With `rear_adjusted = true` (rear face only, classes 4, 5 or 6 (the
///   paper's "5/6", also written "5/6"), 7, 8) it is the paper's tabulated
///   adjusted rear A', B', G' instead (per unit width: no mass, no
///   `test_width`, no `intercept`: their intercepts are the paper's 7.5,
///   7.5, 8.0 and 8.5 mph). `class` may be a number or a string ("4").
/// - `{ vehicle = "honda civic 2003" }`: the mean A and B (G = A²/2B) of the
///   bundled NHTSA full-width frontal barrier tests of that vehicle (front
///   face only), each test derived for an assumed intercept `intercept`
///   (default 5 mph). The query must name one vehicle and model year.
pub(crate) const STIFFNESS_KEYS: &[&str] = &[
    "A",
    "B",
    "G",
    "intercept",
    "slope",
    "test_width",
    "class",
    "rear_adjusted",
    "vehicle",
];
const CAMPBELL: &[&str] = &["A", "B", "G"];
const BARRIER_LINE: &[&str] = &["intercept", "slope", "test_width"];
const CLASS: &[&str] = &["class", "rear_adjusted"];
const NHTSA: &[&str] = &["vehicle"];

/// Relative agreement required between `width` and the sum of `segments`.
const WIDTH_AGREEMENT: f64 = 1e-6;

/// The intercept of a barrier speed–crush line (the speed below which no
/// crush remains): a speed ≥ 0.
const INTERCEPT: Quantity = Quantity::of(Speed, Range::NON_NEGATIVE);

/// What the damage needs to know of its vehicle (SI).
pub(crate) struct Outline {
    pub(crate) mass: Checked<f64>,
    pub(crate) length: Checked<f64>,
    pub(crate) width: Checked<f64>,
}

impl Outline {
    /// The length and width, for the shared rules.
    fn outline(&self) -> source::Outline<crate::fields::Reported> {
        source::Outline {
            length: self.length,
            width: self.width,
        }
    }
}

/// The damage table at `path` of a vehicle.
pub(crate) fn damage(ctx: &mut Ctx, path: &str, node: &Node, body: Outline) -> Checked<Damage> {
    let elsewhere: &[(&[&str], &str)] = &[
        (STIFFNESS_KEYS, "stiffness = { ... }"),
        (TRAJECTORY_KEYS, "[vehicle.trajectory]"),
        (VEHICLE_KEYS, "[[vehicle]]"),
    ];
    let d = ctx.section(path, node, DAMAGE_KEYS, elsewhere)?;

    let face = source::face(&mut TreeFields { ctx, section: &d });
    let crush = crush(ctx, &d, true);
    let (width, segment_widths) = widths(ctx, &d, &crush);
    let (offset, pdof, scrape) = source::damage_values(&mut TreeFields { ctx, section: &d });
    let stiffness_source = match d.get("stiffness") {
        Some(Node::Table(keys)) if keys.iter().any(|(k, _)| CLASS.contains(&k.as_str())) => StiffnessSource::Class,
        Some(Node::Table(keys)) if keys.iter().any(|(k, _)| NHTSA.contains(&k.as_str())) => {
            StiffnessSource::VehicleTests
        }
        _ => StiffnessSource::Given,
    };
    let stiffness = match d.get("stiffness") {
        None => Err(ctx.missing(
            d.path_of("stiffness"),
            "{ A, B, G }, { intercept, slope, test_width }, { class } or { vehicle } of the damaged face",
        )),
        Some(node) => stiffness(ctx, &d.path_of("stiffness"), node, face, &body),
    };

    // The damage must fit on the face, its crush within the vehicle.
    let outline = body.outline();
    let mut fields = TreeFields { ctx, section: &d };
    source::placement_rule(&mut fields, &face, &outline, &width, &offset);
    if let (Ok(f), Ok(c)) = (&face, &crush) {
        source::depth_rule(&mut fields, *f, c, &outline);
    }
    let corner = match d.get("corner") {
        None => Ok(None),
        Some(node) => face.as_ref().ok().map_or(Ok(None), |f| {
            corner(ctx, &d.path_of("corner"), node, *f, &body).map(Some)
        }),
    };

    let damage = Damage {
        face: face?,
        profile: profile(ctx, &d, width?, segment_widths?, crush?)?,
        offset: offset?,
        pdof: pdof?,
        stiffness: stiffness?,
        scrape: scrape?,
        corner: corner?,
        stiffness_source,
    };
    pdof_rule(ctx, &d, &damage)?;
    Ok(damage)
}

/// The estimated PDOF on the damaged side (`crash_core::case::pdof_side_rule`):
/// the developed normal for a corner damage.
fn pdof_rule(ctx: &mut Ctx, d: &Section, damage: &Damage) -> Checked<()> {
    let Some(p) = damage.pdof else { return Ok(()) };
    let surface = if damage.corner.is_some() {
        "corner"
    } else {
        damage.face.name()
    };
    source::pdof_rule(&mut TreeFields { ctx, section: d }, p, damage.surface_normal(), surface)
}

/// `[vehicle.damage.corner]`: the part of a corner damage on the face
/// adjoining `main`, with its own profile and that face's coefficients.
/// Its offset defaults to the end of its face at the shared corner.
fn corner(ctx: &mut Ctx, path: &str, node: &Node, main: Face, body: &Outline) -> Checked<DamagePart> {
    let c = ctx.section(path, node, CORNER_KEYS, &[(STIFFNESS_KEYS, "stiffness = { ... }")])?;
    let face = match ctx.opt_enum::<Face>(&c, "face") {
        Ok(Some(f)) => {
            let adjoining = matches!(
                (main, f),
                (Face::Front | Face::Rear, Face::Left | Face::Right)
                    | (Face::Left | Face::Right, Face::Front | Face::Rear)
            );
            if adjoining {
                Ok(f)
            } else {
                let value = c.get("face").map(Node::render).unwrap_or_default();
                let rule = format!(
                    "a corner joins the {} face to a side it meets: {}",
                    main.name(),
                    match main {
                        Face::Front | Face::Rear => "\"left\" or \"right\"",
                        Face::Left | Face::Right => "\"front\" or \"rear\"",
                    }
                );
                Err(ctx.error(c.path_of("face"), value, rule))
            }
        }
        Ok(None) => Err(ctx.missing(c.path_of("face"), "the adjoining face of the corner")),
        Err(e) => Err(e),
    };
    let crush = crush(ctx, &c, false);
    let (width, segment_widths) = widths(ctx, &c, &crush);
    if let (Ok(f), Ok(cr)) = (&face, &crush) {
        source::depth_rule(&mut TreeFields { ctx, section: &c }, *f, cr, &body.outline());
    }
    let stiffness = match (c.get("stiffness"), &face) {
        (None, _) => Err(ctx.missing(c.path_of("stiffness"), "the coefficients of the adjoining face")),
        (Some(node), Ok(f)) => stiffness(ctx, &c.path_of("stiffness"), node, Ok(*f), body),
        (Some(_), Err(e)) => Err(*e),
    };
    // Default offset: this part ends at the corner it shares with `main`.
    let default = match (&face, &width, &body.length, &body.width) {
        (Ok(f), Ok(l), Ok(len), Ok(wid)) => {
            let half = match f {
                Face::Left | Face::Right => 0.5 * (len - l),
                Face::Front | Face::Rear => 0.5 * (wid - l),
            };
            // + forward on the sides, + to the right on the front and rear.
            match (main, f) {
                (Face::Front, Face::Left | Face::Right) => half,
                (Face::Rear, Face::Left | Face::Right) => -half,
                (Face::Right, Face::Front | Face::Rear) => half,
                (Face::Left, Face::Front | Face::Rear) => -half,
                _ => 0.0,
            }
        }
        _ => 0.0,
    };
    let offset = ctx.quantity_or(&c, "offset", Quantity::of(Length, Range::ANY), default);
    Ok(DamagePart {
        face: face?,
        profile: profile(ctx, &c, width?, segment_widths?, crush?)?,
        offset: offset?,
        stiffness: stiffness?,
    })
}

/// The checked profile of a damage or corner part from its read width,
/// segments and depths: none measured when there are no depths. The rules
/// above have been checked, so [`CrushProfile::new`] agrees; its error is
/// reported at `crush` should it not.
fn profile(ctx: &mut Ctx, d: &Section, width: f64, segments: Vec<f64>, crush: Vec<f64>) -> Checked<CrushProfile> {
    let built = if crush.is_empty() {
        CrushProfile::unmeasured(width)
    } else {
        CrushProfile::spanning(width, segments, crush)
    };
    built.map_err(|e| {
        let value = d.get("crush").map(Node::render).unwrap_or_default();
        ctx.error(d.path_of("crush"), value, e.to_string())
    })
}

/// Every element of an array key as a vehicle length in `range`.
fn lengths(ctx: &mut Ctx, d: &Section, key: &str, items: &[Node], range: Range) -> Checked<Vec<f64>> {
    let q = Quantity::of(Length, range);
    let path = d.path_of(key);
    let values: Vec<Checked<f64>> = items
        .iter()
        .enumerate()
        .map(|(i, node)| ctx.node_quantity(format!("{path}[{}]", i + 1), node, q))
        .collect();
    values.into_iter().collect()
}

/// `crush`: two or more depths ≥ 0.
fn crush(ctx: &mut Ctx, d: &Section, optional: bool) -> Checked<Vec<f64>> {
    let Some(items) = ctx.opt_array(d, "crush")? else {
        if optional {
            return Ok(Vec::new()); // no crush measured: reconstructed to match the other vehicle
        }
        let what = ctx.with_unit("crush depths across the damage width, 2 or more", Length, Body);
        return Err(ctx.missing(d.path_of("crush"), &what));
    };
    let values = lengths(ctx, d, "crush", items, Range::NON_NEGATIVE);
    if items.len() < 2 {
        let value = d.get("crush").map(Node::render).unwrap_or_default();
        let n = items.len();
        return Err(ctx.error(
            d.path_of("crush"),
            value,
            format!("needs 2 or more crush points, found {n}"),
        ));
    }
    values
}

/// L and the segment widths of a damage or corner part (`width`,
/// `segments`), its segments checked against the number of crush points as
/// written, even if some are invalid.
fn widths(ctx: &mut Ctx, d: &Section, crush: &Checked<Vec<f64>>) -> (Checked<f64>, Checked<Vec<f64>>) {
    let points = match d.get("crush") {
        Some(Node::Array(items)) if items.len() >= 2 => Some(items.len()),
        _ => None,
    };
    let segments = segments(ctx, d, points);
    damage_width(ctx, d, crush, segments)
}

/// `segments`: optional widths > 0, one fewer than the crush points.
fn segments(ctx: &mut Ctx, d: &Section, points: Option<usize>) -> Checked<Option<Vec<f64>>> {
    let Some(items) = ctx.opt_array(d, "segments")? else {
        return Ok(None);
    };
    let values = lengths(ctx, d, "segments", items, Range::POSITIVE);
    if let Some(points) = points {
        if items.len() + 1 != points {
            let value = d.get("segments").map(Node::render).unwrap_or_default();
            let rule = format!(
                "{} segment widths for {points} crush points; need {} (one fewer than the crush points)",
                items.len(),
                points.saturating_sub(1)
            );
            return Err(ctx.error(d.path_of("segments"), value, rule));
        }
    }
    values.map(Some)
}

/// L and the segment widths, from `width`, `segments`, or both in agreement.
fn damage_width(
    ctx: &mut Ctx,
    d: &Section,
    crush: &Checked<Vec<f64>>,
    segments: Checked<Option<Vec<f64>>>,
) -> (Checked<f64>, Checked<Vec<f64>>) {
    let width = ctx.opt_quantity(d, "width", Quantity::SIZE);
    let no_crush = crush.as_ref().is_ok_and(|c| c.is_empty());
    match (width, segments) {
        (Err(e), _) | (_, Err(e)) => (Err(e), Err(e)),
        (Ok(_), Ok(Some(_))) if no_crush => {
            let value = d.get("segments").map(Node::render).unwrap_or_default();
            let e = ctx.error(d.path_of("segments"), value, "segment widths need crush points");
            (Err(e), Err(e))
        }
        // No crush: the width alone (0 = the other vehicle's damage width).
        (Ok(l), Ok(None)) if no_crush => (Ok(l.unwrap_or(0.0)), Ok(Vec::new())),
        (Ok(Some(l)), Ok(None)) => {
            // Equal segments across L.
            let n = crush.as_ref().map_or(1, |c| c.len().max(2) - 1);
            (Ok(l), Ok(vec![l / n as f64; n]))
        }
        (Ok(None), Ok(Some(segs))) => (Ok(segs.iter().sum()), Ok(segs)),
        (Ok(Some(l)), Ok(Some(segs))) => {
            let sum: f64 = segs.iter().sum();
            if (l - sum).abs() > WIDTH_AGREEMENT * l.max(sum) {
                let value = d.get("width").map(Node::render).unwrap_or_default();
                let rule = format!("differs from the sum of segments, {}", ctx.show(sum, Length, Body));
                let e = ctx.error(d.path_of("width"), value, rule);
                (Err(e), Err(e))
            } else {
                (Ok(l), Ok(segs))
            }
        }
        (Ok(None), Ok(None)) => {
            let what = ctx.with_unit("L, the damage width", Length, Body);
            let e = ctx.missing(d.path_of("width"), &format!("{what}; or give segments"));
            (Err(e), Err(e))
        }
    }
}

/// `stiffness = { ... }` in one of its four forms (see [`STIFFNESS_KEYS`]).
fn stiffness(ctx: &mut Ctx, path: &str, node: &Node, face: Checked<Face>, body: &Outline) -> Checked<Stiffness> {
    let st = stiffness_form(ctx, path, node, face, body)?;
    // Anything but plain A, B, G was derived: record where it came from.
    let given = matches!(node, Node::Table(keys) if keys.iter().all(|(k, _)| CAMPBELL.contains(&k.as_str())));
    if !given {
        let has = |k: &str| matches!(node, Node::Table(keys) if keys.iter().any(|(key, _)| key == k));
        let how = if has("rear_adjusted") {
            "the paper's adjusted rear values (text after eq. 3.2b)"
        } else if has("class") && has("intercept") {
            "Table 1 class line rotated about 30 mph (eq. 3.1 with this mass and w_T)"
        } else if has("class") {
            "Table 1 class line through eq. 3.1 with this mass and w_T"
        } else if has("vehicle") {
            "mean of the bundled NHTSA barrier tests (see crash stiffness)"
        } else {
            "barrier line through eq. 3.1 with this mass and w_T"
        };
        let source = format!("{how}: {path} = {}", node.render());
        ctx.derive("A, stiffness", st.A, ForcePerLength, Body, source.clone());
        ctx.derive("B, stiffness", st.B, ForcePerArea, Body, source.clone());
        ctx.derive("G, stiffness", st.G, Force, Body, source);
    }
    Ok(st)
}

#[allow(non_snake_case)]
fn stiffness_form(ctx: &mut Ctx, path: &str, node: &Node, face: Checked<Face>, body: &Outline) -> Checked<Stiffness> {
    let s = ctx.section(path, node, STIFFNESS_KEYS, &[])?;
    let campbell = CAMPBELL.iter().any(|k| s.has(k));
    let class = CLASS.iter().any(|k| s.has(k));
    let nhtsa = NHTSA.iter().any(|k| s.has(k));
    // `intercept` and `test_width` belong to the class and vehicle forms too.
    let line = s.has("slope") || (!class && !nhtsa && BARRIER_LINE.iter().any(|k| s.has(k)));
    let forms: Vec<&str> = [
        (campbell, "{ A, B, G }"),
        (line, "{ intercept, slope, test_width }"),
        (class, "{ class, ... }"),
        (nhtsa, "{ vehicle, ... }"),
    ]
    .iter()
    .filter(|(on, _)| *on)
    .map(|(_, name)| *name)
    .collect();
    if forms.len() > 1 {
        let rule = if campbell && line && forms.len() == 2 {
            "give either { A, B, G } or { intercept, slope, test_width }, not both".to_string()
        } else {
            format!("give one form of the stiffness, not {}", forms.join(" and "))
        };
        return Err(ctx.error(path, node.render(), rule));
    }
    if class {
        return class_stiffness(ctx, &s, face, body);
    }
    if nhtsa {
        return vehicle_stiffness(ctx, &s, face);
    }
    let stiffness = match (campbell, line) {
        (true, true) => unreachable!("two forms are refused above"),
        (false, false) => {
            return Err(ctx.error(
                path,
                node.render(),
                "expected { A, B, G } or { intercept, slope, test_width }",
            ))
        }
        (true, false) => source::campbell(&mut TreeFields { ctx, section: &s })?,
        (false, true) => {
            let intercept_what = "barrier speed with no residual crush";
            let intercept = ctx.req_quantity(&s, "intercept", INTERCEPT, intercept_what);
            let slope_what = "slope dV/dC of the barrier speed-crush line";
            let slope = ctx.req_quantity(&s, "slope", Quantity::of(SpeedPerLength, Range::POSITIVE), slope_what);
            let test_width = test_width(ctx, &s, face, body);
            from_barrier_line(intercept?, slope?, body.mass?, test_width?)
        }
    };
    source::finite_stiffness(&mut TreeFields { ctx, section: &s }, stiffness)
}

/// The involved test width of a barrier line: `test_width`, or the face.
fn test_width(ctx: &mut Ctx, s: &Section, face: Checked<Face>, body: &Outline) -> Checked<f64> {
    match ctx.opt_quantity(s, "test_width", Quantity::SIZE) {
        Ok(Some(w)) => Ok(w),
        // The test is taken as having loaded the whole face.
        Ok(None) => {
            let f = face?;
            Ok(default_test_width(f, body.width?, body.length?))
        }
        Err(e) => Err(e),
    }
}

/// `class` as written: a whole number, or a string of one ("4"), or "5/6".
fn class_number(ctx: &mut Ctx, s: &Section) -> Checked<Option<u8>> {
    let Some(node) = s.get("class") else {
        return Ok(None);
    };
    let rule = "expected a CRASH3 size class: 1 to 5 (Table 1), or 4, 5/6, 7, 8 with rear_adjusted = true";
    let n = match node {
        Node::Int(i) => Some(*i),
        Node::Str(t) => {
            let t = t.trim();
            if t == "5/6" {
                Some(5)
            } else {
                t.parse::<i64>().ok()
            }
        }
        _ => None,
    };
    match n.and_then(|n| u8::try_from(n).ok()) {
        Some(n) => Ok(Some(n)),
        None => Err(ctx.error(s.path_of("class"), node.render(), rule)),
    }
}

/// `{ class, intercept, test_width }` or `{ class, rear_adjusted = true }`.
fn class_stiffness(ctx: &mut Ctx, s: &Section, face: Checked<Face>, body: &Outline) -> Checked<Stiffness> {
    let class = class_number(ctx, s);
    let adjusted = match s.get("rear_adjusted") {
        None => Ok(false),
        Some(Node::Bool(b)) => Ok(*b),
        Some(other) => Err(ctx.error(
            s.path_of("rear_adjusted"),
            other.render(),
            format!("expected true or false, found {}", other.kind()),
        )),
    };
    let (class, adjusted) = (class?, adjusted?);
    let Some(class) = class else {
        return Err(ctx.missing(
            s.path_of("class"),
            "the CRASH3 size class whose adjusted rear values are meant: 4, 5/6, 7 or 8",
        ));
    };
    let class_value = || s.get("class").map(Node::render).unwrap_or_default();

    if adjusted {
        // The paper's tabulated A', B', G': per unit width, their own intercepts.
        let mut refused = None;
        for (key, rule) in [
            (
                "intercept",
                "the adjusted rear values come with the paper's own intercepts (7.5, 7.5, 8.0, 8.5 mph); \
                 to rotate Table 1's line to another intercept give class and intercept without rear_adjusted",
            ),
            (
                "test_width",
                "the adjusted rear values are per unit width as the paper gives them; test_width does not apply",
            ),
        ] {
            if let Some(node) = s.get(key) {
                refused = Some(ctx.error(s.path_of(key), node.render(), rule));
            }
        }
        let values = match rear_adjusted(class) {
            Ok(r) => Ok(r),
            Err(e) => Err(ctx.error(s.path_of("class"), class_value(), e.to_string())),
        };
        let f = face?;
        if f != Face::Rear {
            return Err(ctx.error(
                s.path_of("rear_adjusted"),
                "true",
                format!(
                    "the paper's adjusted values are for the rear face; this damage is on the {} face",
                    f.name()
                ),
            ));
        }
        let values = values?;
        if let Some(reported) = refused {
            return Err(reported);
        }
        return Ok(values.stiffness());
    }

    if !(1..=5).contains(&class) {
        let rule = if (6..=8).contains(&class) {
            "Table 1 has classes 1 to 5; classes 4, 5/6, 7 and 8 have the paper's adjusted rear values with rear_adjusted = true"
        } else {
            "Table 1 has CRASH3 size classes 1 to 5"
        };
        return Err(ctx.error(s.path_of("class"), class_value(), rule));
    }
    if s.get("class")
        .is_some_and(|n| matches!(n, Node::Str(t) if t.trim() == "5/6"))
    {
        return Err(ctx.error(
            s.path_of("class"),
            class_value(),
            "\"5/6\" names the paper's adjusted rear values (rear_adjusted = true); Table 1 has classes 5 and 6 apart: 1 to 5",
        ));
    }
    let intercept = ctx.opt_quantity(s, "intercept", INTERCEPT);
    let width = test_width(ctx, s, face, body);
    let (intercept, f, width, mass) = (intercept?, face?, width?, body.mass?);
    let class_face = ClassFace::of(f);
    let result = match intercept {
        None => return source::class_line(&mut TreeFields { ctx, section: s }, class, f, mass, width),
        Some(v) => rotated_class_stiffness(class, class_face, v, mass, width),
    };
    match result {
        Ok(stiffness) => Ok(stiffness),
        Err(e) => {
            let key = if intercept.is_some() { "intercept" } else { "class" };
            let value = s.get(key).map(Node::render).unwrap_or_default();
            Err(ctx.error(s.path_of(key), value, e.to_string()))
        }
    }
}

/// `{ vehicle = "…", intercept }`: the mean of the vehicle's NHTSA tests.
fn vehicle_stiffness(ctx: &mut Ctx, s: &Section, face: Checked<Face>) -> Checked<Stiffness> {
    let query = match s.get("vehicle") {
        Some(Node::Str(q)) => Ok(q.as_str()),
        Some(other) => Err(ctx.error(
            s.path_of("vehicle"),
            other.render(),
            format!(
                "expected a string naming make, model and model year, like \"honda civic 2003\"; found {}",
                other.kind()
            ),
        )),
        None => unreachable!("the vehicle form has the vehicle key"),
    };
    let width = match s.get("test_width") {
        Some(node) => Err(ctx.error(
            s.path_of("test_width"),
            node.render(),
            "the NHTSA tests' own widths are used; test_width does not apply to { vehicle }",
        )),
        None => Ok(()),
    };
    let intercept = source::tests_intercept(&mut TreeFields { ctx, section: s });
    let (query, (), intercept) = (query?, width?, intercept?);
    let f = face?;
    source::vehicle_tests(
        &mut TreeFields { ctx, section: s },
        query,
        intercept,
        f,
        source::nhtsa_lookup,
    )
}

#[cfg(test)]
mod tests {
    use crate::source::wrap_angle;
    use approx::assert_relative_eq;
    use std::f64::consts::PI;

    use crash_core::case::{Case, Stiffness};
    use crash_core::units::{INCH, MPH, POUND_FORCE, POUND_MASS};
    use crash_stiffness::classes::{class_stiffness, rear_adjusted, rotated_class_stiffness, ClassFace};
    use crash_stiffness::dataset::Dataset;

    use crate::{parse_case, CaseError, FieldError, Format, TEMPLATE};

    /// Vehicle 1 of the template: 3000 lb, 180 in long, 70 in wide, damage on
    /// the right side. Vehicle 2: 3800 lb, 195 in long, 74 in wide, front.
    const V1_STIFFNESS: &str = "stiffness = { A = 90, B = 40 }";
    const V2_STIFFNESS: &str = "stiffness = { intercept = \"7.7 mph\", slope = \"1.2 mph/in\" }";

    /// A PDOF on each face's side: its normal (degrees).
    fn face_pdof(face: &str) -> i32 {
        match face {
            "front" => 0,
            "right" => 90,
            "rear" => 180,
            _ => -90,
        }
    }

    /// The template with vehicle 1's and vehicle 2's stiffness replaced and,
    /// optionally, vehicle 2's face.
    fn case_text(v1: &str, v2: &str, face2: Option<&str>) -> String {
        assert!(TEMPLATE.contains(V1_STIFFNESS) && TEMPLATE.contains(V2_STIFFNESS));
        let mut t = TEMPLATE
            .replacen(V1_STIFFNESS, &format!("stiffness = {v1}"), 1)
            .replacen(V2_STIFFNESS, &format!("stiffness = {v2}"), 1);
        if let Some(f) = face2 {
            t = t.replacen("face = \"front\"", &format!("face = \"{f}\""), 1);
            // Vehicle 2's estimated PDOF must stay on the damaged side.
            let (at, pdof) = (t.rfind("pdof = ").expect("vehicle 2's pdof"), face_pdof(f));
            let end = at + t[at..].find('\n').unwrap_or(t.len() - at);
            t.replace_range(at..end, &format!("pdof = {pdof}"));
        }
        t
    }

    fn ok(v1: &str, v2: &str, face2: Option<&str>) -> Case {
        parse_case(&case_text(v1, v2, face2), Format::Toml).unwrap_or_else(|e| panic!("{e}"))
    }

    fn stiffness_of(c: &Case, vehicle: usize) -> Stiffness {
        c.vehicles[vehicle - 1].damage.as_ref().unwrap().stiffness
    }

    /// Vehicle 2's stiffness read from `v2` (vehicle 1's a plain A, B).
    fn v2_stiffness(v2: &str, face2: Option<&str>) -> Stiffness {
        stiffness_of(&ok("{ A = 90, B = 40 }", v2, face2), 2)
    }

    /// Vehicle 2's stiffness read from `v2` is `want` (to 1e-12).
    fn v2_gives(v2: &str, face2: Option<&str>, want: Stiffness) {
        same(v2_stiffness(v2, face2), want, 1e-12);
    }

    /// The one error at `path`.
    fn error_at(v1: &str, v2: &str, face2: Option<&str>, path: &str) -> FieldError {
        match parse_case(&case_text(v1, v2, face2), Format::Toml) {
            Err(CaseError::Invalid(errors)) => {
                let at: Vec<&FieldError> = errors.iter().filter(|e| e.path == path).collect();
                assert_eq!(at.len(), 1, "errors at {path}: {errors:?}");
                at[0].clone()
            }
            Err(other) => panic!("{other}"),
            Ok(_) => panic!("parsed: {v1} / {v2}"),
        }
    }

    /// The error of vehicle 2's stiffness at `key` (or the table for "").
    fn v2_error(v2: &str, face2: Option<&str>, key: &str) -> String {
        let path = if key.is_empty() {
            "vehicle[2].damage.stiffness".to_string()
        } else {
            format!("vehicle[2].damage.stiffness.{key}")
        };
        error_at("{ A = 90, B = 40 }", v2, face2, &path).to_string()
    }

    fn same(a: Stiffness, b: Stiffness, rel: f64) {
        assert_relative_eq!(a.A, b.A, max_relative = rel);
        assert_relative_eq!(a.B, b.B, max_relative = rel);
        assert_relative_eq!(a.G, b.G, max_relative = rel);
    }

    #[test]
    fn class_line_of_the_face_with_this_vehicle() {
        // Vehicle 1: right side → Table 1's side line; w_T = its width 70 in
        // (the default for every face, as CRASH3's side tables imply).
        let c = ok("{ class = 3 }", "{ class = \"4\" }", None);
        let side = class_stiffness(3, ClassFace::Side, 3000.0 * POUND_MASS, 70.0 * INCH).unwrap();
        same(stiffness_of(&c, 1), side, 1e-12);
        // Vehicle 2: front, w_T = its width 74 in; the class as a string.
        let front = class_stiffness(4, ClassFace::Front, 3800.0 * POUND_MASS, 74.0 * INCH).unwrap();
        same(stiffness_of(&c, 2), front, 1e-12);
        // Hand: class 4 front, W/w = 3800/74 = 51.35 lb/in: B = (0.87·17.6)² × 51.35/386.0886 = 31.19 lb/in².
        assert_relative_eq!(
            stiffness_of(&c, 2).B * INCH * INCH / POUND_FORCE,
            31.19,
            max_relative = 1e-3
        );
        // A given test width; a rear face takes the rear line.
        let rear = class_stiffness(4, ClassFace::Rear, 3800.0 * POUND_MASS, 60.0 * INCH).unwrap();
        v2_gives("{ class = 4, test_width = 60 }", Some("rear"), rear);
    }

    #[test]
    fn class_line_rotated_to_an_intercept() {
        let want = rotated_class_stiffness(4, ClassFace::Rear, 7.5 * MPH, 3800.0 * POUND_MASS, 74.0 * INCH).unwrap();
        v2_gives("{ class = 4, intercept = \"7.5 mph\" }", Some("rear"), want);
        // In the case's units: a bare number is mph.
        v2_gives("{ class = 4, intercept = 7.5 }", Some("rear"), want);
    }

    #[test]
    fn the_papers_adjusted_rear_values() {
        // A' 309, B' 30.1, G' 1586 for class 8; "5/6" and 5 and 6 alike.
        let s = v2_stiffness("{ class = 8, rear_adjusted = true }", Some("rear"));
        assert_relative_eq!(s.A * INCH / POUND_FORCE, 309.0, max_relative = 2e-3);
        assert_relative_eq!(s.B * INCH * INCH / POUND_FORCE, 30.1, max_relative = 1e-12);
        assert_relative_eq!(s.G / POUND_FORCE, 1586.0, max_relative = 1e-12);
        for class in ["\"5/6\"", "5", "\"6\""] {
            let v2 = format!("{{ class = {class}, rear_adjusted = true }}");
            v2_gives(&v2, Some("rear"), rear_adjusted(5).unwrap().stiffness());
        }
        // rear_adjusted = false is the Table 1 line.
        let rear = class_stiffness(4, ClassFace::Rear, 3800.0 * POUND_MASS, 74.0 * INCH).unwrap();
        v2_gives("{ class = 4, rear_adjusted = false }", Some("rear"), rear);
    }

    #[test]
    fn the_mean_of_a_vehicles_nhtsa_tests() {
        let d = Dataset::nhtsa(5.0 * MPH).unwrap();
        let want = d.resolve("honda civic 2003").unwrap().summary.unwrap().case_stiffness();
        v2_gives("{ vehicle = \"honda civic 2003\" }", None, want);
        // Another assumed intercept changes the coefficients.
        let s8 = v2_stiffness("{ vehicle = \"HONDA CIVIC 2003\", intercept = \"8 mph\" }", None);
        let d8 = Dataset::nhtsa(8.0 * MPH).unwrap();
        let want8 = d8
            .resolve("honda civic 2003")
            .unwrap()
            .summary
            .unwrap()
            .case_stiffness();
        same(s8, want8, 1e-12);
        assert!((s8.G - want.G).abs() > 0.1 * want.G);
    }

    #[test]
    fn bad_classes() {
        assert_eq!(
            v2_error("{ class = 7 }", None, "class"),
            "vehicle[2].damage.stiffness.class = 7: Table 1 has classes 1 to 5; classes 4, 5/6, 7 and 8 \
             have the paper's adjusted rear values with rear_adjusted = true"
        );
        assert_eq!(
            v2_error("{ class = 0 }", None, "class"),
            "vehicle[2].damage.stiffness.class = 0: Table 1 has CRASH3 size classes 1 to 5"
        );
        for bad in ["\"four\"", "4.5", "-1", "[4]"] {
            let m = v2_error(&format!("{{ class = {bad} }}"), None, "class");
            assert!(
                m.ends_with(
                    "expected a CRASH3 size class: 1 to 5 (Table 1), or 4, 5/6, 7, 8 with rear_adjusted = true"
                ),
                "{m}"
            );
        }
        assert!(v2_error("{ class = \"5/6\" }", None, "class").contains("names the paper's adjusted rear values"));
        assert_eq!(
            v2_error("{ class = 4, intercept = \"30 mph\" }", None, "intercept"),
            "vehicle[2].damage.stiffness.intercept = \"30 mph\": intercept 30 mph must be ≥ 0 \
             and below the 30 mph speed the line is rotated about"
        );
        assert_eq!(
            v2_error("{ class = 4, intercept = -2 }", None, "intercept"),
            "vehicle[2].damage.stiffness.intercept = -2: must be ≥ 0"
        );
        assert_eq!(
            v2_error("{ class = 4, test_width = 0 }", None, "test_width"),
            "vehicle[2].damage.stiffness.test_width = 0: must be > 0"
        );
    }

    #[test]
    fn bad_adjusted_rear_values() {
        assert_eq!(
            v2_error("{ class = 4, rear_adjusted = true }", None, "rear_adjusted"),
            "vehicle[2].damage.stiffness.rear_adjusted = true: the paper's adjusted values are for \
             the rear face; this damage is on the front face"
        );
        assert_eq!(
            v2_error("{ class = 2, rear_adjusted = true }", Some("rear"), "class"),
            "vehicle[2].damage.stiffness.class = 2: the paper adjusted the rear values of classes \
             4, 5/6, 7 and 8 only, not class 2"
        );
        assert_eq!(
            v2_error("{ class = 4, rear_adjusted = \"yes\" }", Some("rear"), "rear_adjusted"),
            "vehicle[2].damage.stiffness.rear_adjusted = \"yes\": expected true or false, found a string"
        );
        assert!(v2_error(
            "{ class = 4, rear_adjusted = true, intercept = 7 }",
            Some("rear"),
            "intercept"
        )
        .contains("the adjusted rear values come with the paper's own intercepts"));
        assert!(v2_error(
            "{ class = 4, rear_adjusted = true, test_width = 60 }",
            Some("rear"),
            "test_width"
        )
        .contains("test_width does not apply"));
        assert!(v2_error("{ rear_adjusted = true }", Some("rear"), "class").contains("missing; required"));
    }

    #[test]
    fn bad_vehicles() {
        // Another face.
        let e = error_at(
            "{ vehicle = \"honda civic 2003\" }",
            "{ class = 1 }",
            None,
            "vehicle[1].damage.stiffness.vehicle",
        );
        assert_eq!(
            e.to_string(),
            "vehicle[1].damage.stiffness.vehicle = \"honda civic 2003\": the NHTSA tests are full-width \
             frontal: they give the front face only; this damage is on the right face"
        );
        // Ambiguous, unknown, not that year.
        let m = v2_error("{ vehicle = \"honda civic\" }", None, "vehicle");
        assert!(
            m.starts_with(
                "vehicle[2].damage.stiffness.vehicle = \"honda civic\": 'honda civic' matches several vehicles: "
            ),
            "{m}"
        );
        assert!(m.contains("2003 HONDA CIVIC (4 tests)"), "{m}");
        let m = v2_error("{ vehicle = \"xyzzy plugh\" }", None, "vehicle");
        assert!(
            m.starts_with(
                "vehicle[2].damage.stiffness.vehicle = \"xyzzy plugh\": no vehicle matches 'xyzzy plugh'; closest: "
            ),
            "{m}"
        );
        let m = v2_error("{ vehicle = \"honda civic 2005\" }", None, "vehicle");
        assert!(
            m.contains("no NHTSA test of a 2005 HONDA CIVIC; it was tested in: 2003 (4 usable tests)"),
            "{m}"
        );
        let m = v2_error("{ vehicle = \"mazda rx 1978\" }", None, "vehicle");
        assert!(m.contains("has no usable NHTSA test"), "{m}");
        // Wrong types and keys.
        assert_eq!(
            v2_error("{ vehicle = 42 }", None, "vehicle"),
            "vehicle[2].damage.stiffness.vehicle = 42: expected a string naming make, model and model year, \
             like \"honda civic 2003\"; found an integer"
        );
        assert!(v2_error(
            "{ vehicle = \"honda civic 2003\", test_width = 60 }",
            None,
            "test_width"
        )
        .contains("the NHTSA tests' own widths are used"));
        assert_eq!(
            v2_error(
                "{ vehicle = \"honda civic 2003\", intercept = \"35 mph\" }",
                None,
                "intercept"
            ),
            "vehicle[2].damage.stiffness.intercept = \"35 mph\": intercept 35 mph must be ≥ 0 and below \
             30 mph (an assumed barrier speed with no residual crush)"
        );
    }

    #[test]
    fn one_form_at_a_time() {
        assert_eq!(
            v2_error("{ class = 4, A = 90, B = 40 }", None, ""),
            "vehicle[2].damage.stiffness = { A = 90, B = 40, class = 4 }: give one form of the stiffness, \
             not { A, B, G } and { class, ... }"
        );
        assert_eq!(
            v2_error("{ class = 4, slope = 1.2 }", None, ""),
            "vehicle[2].damage.stiffness = { class = 4, slope = 1.2 }: give one form of the stiffness, \
             not { intercept, slope, test_width } and { class, ... }"
        );
        assert!(v2_error("{ vehicle = \"honda civic 2003\", class = 4 }", None, "")
            .ends_with("not { class, ... } and { vehicle, ... }"));
        // The two original forms keep their message.
        assert_eq!(
            v2_error("{ A = 90, B = 40, slope = 1.2 }", None, ""),
            "vehicle[2].damage.stiffness = { A = 90, B = 40, slope = 1.2 }: \
             give either { A, B, G } or { intercept, slope, test_width }, not both"
        );
        // An unknown key suggests the nearest.
        assert_eq!(
            v2_error("{ clas = 4 }", None, "clas"),
            "vehicle[2].damage.stiffness.clas: unknown key; did you mean \"class\"?"
        );
    }

    #[test]
    fn angles_wrap_to_minus_pi_exclusive_pi_inclusive() {
        assert_relative_eq!(wrap_angle(PI), PI);
        assert_relative_eq!(wrap_angle(-PI), PI);
        assert_relative_eq!(wrap_angle(1.5 * PI), -0.5 * PI, max_relative = 1e-15);
        assert_relative_eq!(wrap_angle(-0.25), -0.25, max_relative = 1e-15);
        assert_relative_eq!(wrap_angle(4.0 * PI + 0.1), 0.1, max_relative = 1e-12);
    }
}
