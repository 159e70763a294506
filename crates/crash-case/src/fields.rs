//! Reading fields out of the generic tree: path tracking, unit conversion,
//! range checks, and the collection of every error of a file.

use crash_core::units::{Dimension, LengthKind, UnitSystem};

use crate::quantity;
use crate::tree::Node;
use crate::FieldError;

/// Proof that an error has been recorded; only [`Ctx::error`] makes one.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Reported(());

/// A field's value, or the proof that its error is recorded already.
pub(crate) type Checked<T> = Result<T, Reported>;

/// An interval a value must lie in: the one rule type of both case layers
/// (`crash_core::rules`).
pub(crate) type Range = crash_core::rules::Interval;

/// What a quantity field holds: its dimension, the length kind of its case
/// unit, and the rule it keeps. A field reads as its key and one of these
/// (`ctx.quantity_or(&t, "grade", GRADE, 0.0)`); the ranges themselves are
/// those of `crash_core::rules` (or `Range`'s own), named, not copied.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Quantity {
    pub(crate) dim: Dimension,
    pub(crate) kind: LengthKind,
    pub(crate) range: Range,
}

impl Quantity {
    /// A quantity of `dim` in the unit of `kind`, in `range`.
    pub(crate) const fn new(dim: Dimension, kind: LengthKind, range: Range) -> Quantity {
        Quantity { dim, kind, range }
    }

    /// A quantity of the vehicle (or one that is not a length: the length
    /// kind then chooses nothing), in `range`.
    pub(crate) const fn of(dim: Dimension, range: Range) -> Quantity {
        Quantity::new(dim, LengthKind::Vehicle, range)
    }

    /// A pure number in `range`.
    pub(crate) const fn ratio(range: Range) -> Quantity {
        Quantity::of(Dimension::Ratio, range)
    }

    /// A length on the ground (the scene, the path), in `range`.
    pub(crate) const fn ground(range: Range) -> Quantity {
        Quantity::new(Dimension::Length, LengthKind::Ground, range)
    }

    /// An angle, any value (courses, headings, sideslips: full turns kept).
    pub(crate) const ANGLE: Quantity = Quantity::of(Dimension::Angle, Range::ANY);

    /// A tyre–road or vehicle–vehicle friction μ ([`crash_core::rules::FRICTION`]).
    pub(crate) const FRICTION: Quantity = Quantity::ratio(crash_core::rules::FRICTION);

    /// A fraction such as the braking θ ([`crash_core::rules::FRACTION`]).
    pub(crate) const FRACTION: Quantity = Quantity::ratio(crash_core::rules::FRACTION);

    /// A size of the vehicle or its damage: a length > 0.
    pub(crate) const SIZE: Quantity = Quantity::of(Dimension::Length, Range::POSITIVE);
}

/// A number as a message writes it: `2`, `0.5`, `1e-6`.
pub(crate) fn plain(x: f64) -> String {
    crash_core::format::shortest(x)
}

/// A table of the tree with its path.
#[derive(Clone, Copy)]
pub(crate) struct Section<'a> {
    pub(crate) path: &'a str,
    entries: &'a [(String, Node)],
}

impl<'a> Section<'a> {
    pub(crate) fn get(&self, key: &str) -> Option<&'a Node> {
        self.entries.iter().find(|(k, _)| k == key).map(|(_, v)| v)
    }

    pub(crate) fn has(&self, key: &str) -> bool {
        self.get(key).is_some()
    }

    /// Path of one of its keys: `vehicle[1]` + `weight`.
    pub(crate) fn path_of(&self, key: &str) -> String {
        // An empty key (possible in JSON and quoted TOML) is shown quoted,
        // so that every message still names a field.
        let key = if key.is_empty() { "\"\"" } else { key };
        if self.path.is_empty() {
            key.to_string()
        } else {
            format!("{}.{key}", self.path)
        }
    }
}

/// The nearest of `candidates` to a mistyped `word`, if any is near.
///
/// Near: the same but for letter case, or Damerau–Levenshtein distance ≤ 3
/// (and less than the longer word), or Jaro–Winkler similarity > 0.8.
pub(crate) fn suggest<'c>(word: &str, candidates: &[&'c str]) -> Option<&'c str> {
    if let Some(c) = candidates.iter().find(|c| c.eq_ignore_ascii_case(word)) {
        return Some(c);
    }
    candidates
        .iter()
        .map(|c| (*c, strsim::damerau_levenshtein(word, c), strsim::jaro_winkler(word, c)))
        .filter(|&(c, d, jw)| (d <= 3 && d < word.chars().count().max(c.chars().count())) || jw > 0.8)
        .min_by(|a, b| a.1.cmp(&b.1).then(b.2.total_cmp(&a.2)))
        .map(|(c, _, _)| c)
}

/// The validation context: the case's unit system and the errors so far.
pub(crate) struct Ctx {
    pub(crate) units: UnitSystem,
    errors: Vec<FieldError>,
    /// Inputs derived on the way (scene reduction, stiffness tables…).
    pub(crate) derived: Vec<crash_core::case::Derived>,
    /// Inputs given with an uncertainty, as read (matched to the built case
    /// by [`crate::uncertainty::assemble`]).
    pub(crate) uncertain: Vec<crate::uncertainty::Read>,
    /// The vehicle being read (0 or 1), for `derive`.
    pub(crate) vehicle: Option<usize>,
    /// Each vehicle's `[vehicle.scene]` as surveyed (the diagrams draw it).
    pub(crate) scenes: [Option<crash_core::scene::Scene>; 2],
    /// The path of each vehicle's `[vehicle.trajectory]` `separation =
    /// "simulation"`, when given (`build::trajectory::simulated_separation`).
    pub(crate) simulate_separation: [Option<String>; 2],
}

impl Ctx {
    pub(crate) fn new() -> Ctx {
        Ctx {
            units: UnitSystem::Us,
            errors: Vec::new(),
            derived: Vec::new(),
            uncertain: Vec::new(),
            vehicle: None,
            scenes: [None, None],
            simulate_separation: [None, None],
        }
    }

    /// Record a broken rule.
    pub(crate) fn error(
        &mut self,
        path: impl Into<String>,
        value: impl Into<String>,
        rule: impl Into<String>,
    ) -> Reported {
        self.errors.push(FieldError {
            path: path.into(),
            value: value.into(),
            rule: rule.into(),
        });
        Reported(())
    }

    pub(crate) fn into_errors(self) -> Vec<FieldError> {
        self.errors
    }

    /// Record an input derived from what the case gave, for the report.
    #[allow(dead_code)] // the scene and stiffness readers call it
    pub(crate) fn derive(
        &mut self,
        quantity: impl Into<String>,
        value: f64,
        dimension: Dimension,
        kind: LengthKind,
        source: impl Into<String>,
    ) {
        self.derived.push(crash_core::case::Derived {
            vehicle: self.vehicle,
            quantity: quantity.into(),
            value,
            dimension,
            ground: kind == LengthKind::Ground,
            source: source.into(),
        });
    }

    /// The case unit of a dimension, for messages: "in", "mph".
    pub(crate) fn symbol(&self, dim: Dimension, kind: LengthKind) -> &'static str {
        self.units.symbol(dim, kind)
    }

    /// A value in SI units written back in the case unit with it: "140 in".
    pub(crate) fn show(&self, si: f64, dim: Dimension, kind: LengthKind) -> String {
        let v = self.units.from_si(si, dim, kind);
        let v = (v * 1e4).round() / 1e4;
        format!("{} {}", plain(v), self.symbol(dim, kind))
    }

    /// Open `node` as a section at `path`, reporting each key not in `keys`
    /// (with the nearest known key, or the section it belongs in).
    pub(crate) fn section<'a>(
        &mut self,
        path: &'a str,
        node: &'a Node,
        keys: &[&str],
        elsewhere: &[(&[&str], &str)],
    ) -> Checked<Section<'a>> {
        let Node::Table(entries) = node else {
            return Err(self.error(path, node.render(), format!("expected a table, found {}", node.kind())));
        };
        let section = Section { path, entries };
        for (key, _) in entries {
            if keys.contains(&key.as_str()) {
                continue;
            }
            let rule = if let Some((_, home)) = elsewhere.iter().find(|(ks, _)| ks.contains(&key.as_str())) {
                format!("unknown key here; it belongs in {home}")
            } else if let Some(near) = suggest(key, keys) {
                format!("unknown key; did you mean {near:?}?")
            } else {
                format!("unknown key; expected one of: {}", keys.join(", "))
            };
            self.error(section.path_of(key), "", rule);
        }
        Ok(section)
    }

    /// Record `path: missing; required (what)`.
    pub(crate) fn missing(&mut self, path: String, what: &str) -> Reported {
        self.error(path, "", format!("missing; required ({what})"))
    }

    /// The SI value of a quantity node, checked against its range.
    ///
    /// A table in its place is the quantity with its uncertainty
    /// (`{ value = 0.7, sd = 0.05 }`, docs/uncertainty.md): its nominal value
    /// is returned, checked like a plain one, and the distribution recorded.
    pub(crate) fn node_quantity(&mut self, path: String, node: &Node, q: Quantity) -> Checked<f64> {
        let Quantity { dim, kind, range } = q;
        if let Node::Table(entries) = node {
            if crate::uncertainty::looks_like_one(entries) || crate::uncertainty::target_of(&path).is_some() {
                return crate::uncertainty::read(self, path, node, entries, dim, kind, range);
            }
        }
        match self.convert(node, dim, kind) {
            Ok(v) if range.contains(v) => Ok(v),
            Ok(_) => Err(self.error(path, node.render(), range.describe())),
            Err(rule) => Err(self.error(path, node.render(), rule)),
        }
    }

    /// The SI value of a plain quantity node (a number in case units or a
    /// string with its unit), not yet checked against a range; the rule it
    /// breaks otherwise.
    pub(crate) fn convert(&self, node: &Node, dim: Dimension, kind: LengthKind) -> Result<f64, String> {
        let bare = self.units.factor(dim, kind);
        let value = match node {
            Node::Int(i) => Ok(*i as f64 * bare),
            Node::Float(x) if x.is_finite() => Ok(x * bare),
            Node::Float(_) => Err("not a finite number".to_string()),
            Node::Str(s) => quantity::parse(s, dim, bare),
            other => Err(if dim == Dimension::Ratio {
                format!("expected a number, found {}", other.kind())
            } else {
                format!(
                    "expected {}, as a number ({}) or a string like \"{}\"; found {}",
                    dim.describe(),
                    self.symbol(dim, kind),
                    example(dim),
                    other.kind()
                )
            }),
        };
        value
            .and_then(|v| crate::source::value_rule(v, dim == Dimension::Angle))
            .and_then(|v| {
                if v.abs() > MAX_MAGNITUDE {
                    Err(format!(
                        "beyond any physical value (more than {MAX_MAGNITUDE:e} in SI units)"
                    ))
                } else {
                    Ok(v)
                }
            })
    }

    /// An optional quantity: `None` when the key is absent.
    pub(crate) fn opt_quantity(&mut self, s: &Section, key: &str, q: Quantity) -> Checked<Option<f64>> {
        match s.get(key) {
            None => Ok(None),
            Some(node) => self.node_quantity(s.path_of(key), node, q).map(Some),
        }
    }

    /// A quantity with a default (SI) for when the key is absent.
    pub(crate) fn quantity_or(&mut self, s: &Section, key: &str, q: Quantity, default: f64) -> Checked<f64> {
        self.opt_quantity(s, key, q).map(|v| v.unwrap_or(default))
    }

    /// A required quantity; `what` says what it is in the missing message.
    pub(crate) fn req_quantity(&mut self, s: &Section, key: &str, q: Quantity, what: &str) -> Checked<f64> {
        match self.opt_quantity(s, key, q)? {
            Some(v) => Ok(v),
            None => Err(self.missing(s.path_of(key), &self.with_unit(what, q.dim, q.kind))),
        }
    }

    /// "direction of travel at impact, deg".
    pub(crate) fn with_unit(&self, what: &str, dim: Dimension, kind: LengthKind) -> String {
        if dim == Dimension::Ratio {
            what.to_string()
        } else {
            format!("{what}, {}", self.symbol(dim, kind))
        }
    }

    /// An optional `true` / `false`.
    pub(crate) fn opt_bool(&mut self, s: &Section, key: &str) -> Checked<Option<bool>> {
        match s.get(key) {
            None => Ok(None),
            Some(Node::Bool(b)) => Ok(Some(*b)),
            Some(other) => Err(self.wrong_kind(s, key, other, "true or false", "true or false")),
        }
    }

    /// An optional string.
    pub(crate) fn opt_string<'a>(&mut self, s: &Section<'a>, key: &str) -> Checked<Option<&'a str>> {
        match s.get(key) {
            None => Ok(None),
            Some(Node::Str(v)) => Ok(Some(v)),
            Some(other) => Err(self.wrong_kind(s, key, other, "a string", "text")),
        }
    }

    /// The error of `key`, a value that is not `expected` ("a string"):
    /// an uncertainty table is refused as not supported on a key that is
    /// no number ("it is `is`, not a number"), anything else by its kind.
    fn wrong_kind(&mut self, s: &Section, key: &str, node: &Node, expected: &str, is: &str) -> Reported {
        let message = match node {
            Node::Table(entries) if crate::uncertainty::looks_like_one(entries) => {
                crate::uncertainty::not_supported(&format!("it is {is}, not a number"))
            }
            other => format!("expected {expected}, found {}", other.kind()),
        };
        self.error(s.path_of(key), node.render(), message)
    }

    /// An optional word out of `choices` (letter case ignored): its index.
    pub(crate) fn opt_word(&mut self, s: &Section, key: &str, choices: &[&str]) -> Checked<Option<usize>> {
        let Some(word) = self.opt_string(s, key)? else {
            return Ok(None);
        };
        let lower = word.trim().to_lowercase();
        if let Some(i) = choices.iter().position(|c| *c == lower) {
            return Ok(Some(i));
        }
        let list = choices.iter().map(|c| format!("{c:?}")).collect::<Vec<_>>().join(", ");
        let rule = match suggest(&lower, choices) {
            Some(near) => format!("expected one of {list}; did you mean {near:?}?"),
            None => format!("expected one of {list}"),
        };
        Err(self.error(s.path_of(key), format!("{word:?}"), rule))
    }

    /// An optional word that names a value of `T` (`crash_core::rules::Word`).
    pub(crate) fn opt_enum<T: crash_core::rules::Word>(&mut self, s: &Section, key: &str) -> Checked<Option<T>> {
        let words = T::words();
        Ok(self.opt_word(s, key, &words)?.map(|i| T::WORDS[i].1))
    }

    /// An optional array.
    pub(crate) fn opt_array<'a>(&mut self, s: &Section<'a>, key: &str) -> Checked<Option<&'a [Node]>> {
        match s.get(key) {
            None => Ok(None),
            Some(Node::Array(items)) => Ok(Some(items)),
            Some(other) => Err(self.error(
                s.path_of(key),
                other.render(),
                format!("expected an array, found {}", other.kind()),
            )),
        }
    }
}

/// Any quantity beyond this magnitude in SI units is refused as a typing
/// error or hostile input (the largest real inputs, stiffness B of stiff
/// structures, are below 1e8 N/m²; masses, energies and forces far below).
const MAX_MAGNITUDE: f64 = 1e12;

/// A string a user could write for `dim`, for messages.
fn example(dim: Dimension) -> &'static str {
    use Dimension::*;
    match dim {
        Mass => "1500 kg",
        Length => "12.5 in",
        Speed => "35 mph",
        Angle => "30 deg",
        YawRate => "90 deg/s",
        Energy => "5000 ft·lb",
        Force => "970 lb",
        ForcePerLength => "356 lb/in",
        ForcePerArea => "34 lb/in^2",
        Inertia => "1800 lb·ft·s^2",
        SpeedPerLength => "1.2 mph/in",
        Ratio => "0.7",
        Time => "1.5 s",
    }
}

/// A table of a case file as a field source of the shared rules
/// ([`crate::source`]): keys by their path in the table, values rendered as
/// written, quantities in the case's units.
pub(crate) struct TreeFields<'c, 'a> {
    pub(crate) ctx: &'c mut Ctx,
    pub(crate) section: &'c Section<'a>,
}

impl TreeFields<'_, '_> {
    /// The key's name in its table.
    fn name(&self, key: crate::source::Key) -> &'static str {
        use crate::source::Key::*;
        match key {
            FrontAxle => "front_axle",
            RearAxle => "rear_axle",
            Length => "length",
            Width => "width",
            FrontOverhang => "front_overhang",
            SpinAngle => "spin_angle",
            SpinDistance => "spin_distance",
            FinalDistance => "final_distance",
            // The damage width is `width`, or the `segments` it sums.
            DamageWidth if !self.section.has("width") && self.section.has("segments") => "segments",
            DamageWidth => "width",
            Offset => "offset",
            SeparationSpeed => "separation_speed",
            SeparationYawRate => "separation_yaw_rate",
            Pdof => "pdof",
            Scrape => "scrape",
            Crush(_) => "crush",
            StiffnessA => "A",
            StiffnessB => "B",
            StiffnessG => "G",
            TestsIntercept => "intercept",
            Friction => "friction",
            Braking => "braking",
            Face => "face",
            Class => "class",
            TestsVehicle => "vehicle",
            Stiffness => "",
            Mass => "mass",
            YawRadius => "yaw_radius",
            ApproachCourse => "approach_course",
            ApproachSideslip => "approach_sideslip",
            SeparationCourse => "separation_course",
            Name => "name",
            Mode => "mode",
            EdrSpeed => "speed",
            EdrTime => "time_before_impact",
            EdrDeceleration => "deceleration",
            EdrImpactSpeed => "impact_speed",
            EdrLongitudinal => "delta_v_longitudinal",
            EdrLateral => "delta_v_lateral",
            EdrWindow => "window",
            EdrRecordsLateral => "records_lateral",
            EdrComplete => "complete",
            Edr => "",
        }
    }

    /// The key's path and its value as written.
    fn locate(&self, key: crate::source::Key) -> (String, String) {
        let name = self.name(key);
        let path = self.section.path_of(name);
        let node = self.section.get(name);
        match key {
            // The stiffness table or the recorder's table itself.
            crate::source::Key::Stiffness | crate::source::Key::Edr => (
                self.section.path.to_string(),
                Node::Table(self.section.entries.to_vec()).render(),
            ),
            // The vehicle named in full.
            crate::source::Key::TestsVehicle => match node {
                Some(Node::Str(q)) => (path, format!("{q:?}")),
                other => (path, other.map(Node::render).unwrap_or_default()),
            },
            crate::source::Key::Crush(k) => {
                let value = match node {
                    Some(Node::Array(items)) => items.get(k).map(Node::render).unwrap_or_default(),
                    _ => String::new(),
                };
                (format!("{path}[{}]", k + 1), value)
            }
            _ => (path, node.map(Node::render).unwrap_or_default()),
        }
    }
}

impl crate::source::Fields for TreeFields<'_, '_> {
    type Reported = Reported;

    fn number(&mut self, key: crate::source::Key, range: Range) -> Checked<Option<f64>> {
        let (dim, kind) = key.dimension();
        self.ctx
            .opt_quantity(self.section, self.name(key), Quantity::new(dim, kind, range))
    }

    fn missing(&mut self, key: crate::source::Key, what: &str) -> Reported {
        let (dim, kind) = key.dimension();
        let what = self.ctx.with_unit(what, dim, kind);
        let path = self.section.path_of(self.name(key));
        self.ctx.missing(path, &what)
    }

    fn word<T: crash_core::rules::Word>(&mut self, key: crate::source::Key) -> Checked<Option<T>> {
        self.ctx.opt_enum::<T>(self.section, self.name(key))
    }

    fn alternatives(&self, words: &[&str]) -> String {
        let quoted: Vec<String> = words.iter().map(|w| format!("{w:?}")).collect();
        match quoted.split_last() {
            Some((last, [])) => last.clone(),
            Some((last, rest)) => format!("{} or {last}", rest.join(", ")),
            None => String::new(),
        }
    }

    fn missing_with_damage(&mut self, key: crate::source::Key, what: &str) -> Reported {
        let (dim, kind) = key.dimension();
        let what = format!("{}; needed with [vehicle.damage]", self.ctx.with_unit(what, dim, kind));
        let path = self.section.path_of(self.name(key));
        self.ctx.missing(path, &what)
    }

    fn broken(&mut self, key: crate::source::Key, rule: String, _: crate::source::Fault) -> Reported {
        let (path, value) = self.locate(key);
        self.ctx.error(path, value, rule)
    }

    fn show(&self, si: f64, dim: Dimension) -> String {
        self.ctx.show(si, dim, LengthKind::Vehicle)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn suggestions() {
        let keys = ["weight", "mass", "name", "front_axle", "rear_axle"];
        assert_eq!(suggest("wieght", &keys), Some("weight"));
        assert_eq!(suggest("front_axel", &keys), Some("front_axle"));
        assert_eq!(suggest("Mass", &keys), Some("mass"));
        assert_eq!(suggest("colour", &keys), None);
        assert_eq!(suggest("a", &["A", "B", "G"]), Some("A"));
        assert_eq!(suggest("foo", &["A", "B", "G"]), None);
    }

    #[test]
    fn range_messages() {
        assert_eq!(Range::POSITIVE.describe(), "must be > 0");
        assert_eq!(Range::NON_NEGATIVE.describe(), "must be ≥ 0");
        assert_eq!(Range::new((0.0, false), (2.0, true)).describe(), "must be > 0 and ≤ 2");
        assert_eq!(Range::new((0.0, true), (1.0, false)).describe(), "must be ≥ 0 and < 1");
        assert!(Range::new((0.0, false), (1.0, true)).contains(1.0));
        assert!(!Range::new((0.0, false), (1.0, true)).contains(0.0));
    }
}
