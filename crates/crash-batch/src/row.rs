//! One row to a validated [`Case`]: the fields read in their columns'
//! units, defaults filled, every rule of the case file checked, every
//! broken rule of the row collected with its line, column and value.
//!
//! The rules are the case file's (`crash-case`), for the keys a row can
//! give; the batch's tests build the same row as a case file and check
//! that both accept and reject alike and give the same reconstruction.
//! Beyond them a row's crush profile is C1 … Cn without gaps, n = 2, 4 or
//! 6 (the NASS protocol), and its approach courses may be left out when it
//! has no site data (they are then derived so that the two estimated
//! forces are opposed: see `docs/batch.md`).

use std::collections::HashMap;
use std::f64::consts::{PI, TAU};
use std::sync::RwLock;

use crash_core::case::{Case, CrushProfile, Damage, Face, Mode, Stiffness, StiffnessSource, Trajectory, Vehicle};
use crash_core::units::{Dimension, LengthKind, UnitSystem};
use crash_stiffness::classes::default_test_width;
use crash_stiffness::dataset::Dataset;

use crate::columns::{CaseColumn, Class, Role, Schema, Slot, CRUSH, SLOTS};
use crate::error::{shorten, ErrorKind, RowError};

// Angles beyond MAX_TURNS turns and damage beyond the face by more than
// FACE_ALLOWANCE are refused, as in a case file: the same constants.
use crash_core::rules::{Interval, Word, MAX_TURNS};

// The rules a row shares with a case file are built once, in crash-case,
// over the row as a field source.
use crash_case::source::{self, Fault, Fields, Key};

/// Distinct NHTSA queries remembered per intercept (memory stays bounded).
const CACHE_LIMIT: usize = 100_000;

/// One field as read.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Val<'a> {
    Blank,
    /// A number, SI, with its column and its text.
    Num {
        si: f64,
        col: u32,
        raw: &'a [u8],
    },
    /// A text field, trimmed.
    Text {
        text: &'a str,
        col: u32,
    },
    /// Given but unreadable (reported): the rules that need it are skipped.
    Broken,
}

impl Val<'_> {
    fn present(&self) -> bool {
        !matches!(self, Val::Blank)
    }
}

/// The fields of a row by quantity.
pub(crate) struct Values<'a> {
    v: [[Val<'a>; SLOTS]; 2],
    mode: Val<'a>,
}

/// The NHTSA vehicles already looked up, per assumed intercept.
#[derive(Default)]
pub(crate) struct NhtsaCache {
    inner: RwLock<HashMap<u64, PerIntercept>>,
}

struct PerIntercept {
    dataset: Result<Dataset, String>,
    found: HashMap<String, Result<Stiffness, String>>,
}

impl NhtsaCache {
    /// The mean A, B (G = A²/2B) of a vehicle's tests, as a case file's
    /// `stiffness = { vehicle = "…" }` gives them, or why not.
    pub(crate) fn stiffness(&self, query: &str, intercept: f64) -> Result<Stiffness, String> {
        let key = intercept.to_bits();
        if let Ok(map) = self.inner.read() {
            if let Some(found) = map.get(&key).and_then(|p| p.found.get(query)) {
                return found.clone();
            }
        }
        let mut map = match self.inner.write() {
            Ok(map) => map,
            Err(poisoned) => poisoned.into_inner(),
        };
        let per = map.entry(key).or_insert_with(|| PerIntercept {
            dataset: Dataset::nhtsa(intercept).map_err(|e| e.to_string()),
            found: HashMap::new(),
        });
        let found = match &per.dataset {
            Err(e) => Err(e.clone()),
            Ok(d) => d.resolve(query).map_err(|e| e.to_string()).and_then(|v| {
                v.summary
                    .map(|s| s.case_stiffness())
                    .ok_or_else(|| "has no usable NHTSA test".to_string())
            }),
        };
        if per.found.len() < CACHE_LIMIT {
            per.found.insert(query.to_string(), found.clone());
        }
        found
    }
}

/// What every row shares.
pub(crate) struct Context<'s> {
    pub(crate) schema: &'s Schema,
    pub(crate) mode: Mode,
    pub(crate) nhtsa: &'s NhtsaCache,
}

/// Decode one field: trimmed text, or `None` when it is not UTF-8.
fn text(field: &[u8]) -> Option<&str> {
    std::str::from_utf8(field).ok().map(str::trim)
}

fn not_utf8(schema: &Schema, i: usize, field: &[u8], line: u64) -> RowError {
    RowError {
        line,
        column: schema.names[i].clone(),
        value: shorten(&String::from_utf8_lossy(field)),
        rule: "not valid UTF-8 text".into(),
        kind: ErrorKind::Encoding,
    }
}

/// Read the fields of a row into their quantities (SI), with the errors of
/// single fields (not a number, NaN, a column given twice).
pub(crate) fn read_values<'a>(
    schema: &Schema,
    field_of: impl Fn(usize) -> &'a [u8],
    line: u64,
    errors: &mut Vec<RowError>,
) -> Values<'a> {
    let mut out = Values {
        v: [[Val::Blank; SLOTS]; 2],
        mode: Val::Blank,
    };
    for (i, role) in schema.roles.iter().enumerate() {
        let field = field_of(i).trim_ascii();
        if field.is_empty() {
            continue;
        }
        let col = i as u32;
        let (vehicle, slot, class, factor) = match *role {
            Role::Through | Role::Case(CaseColumn::Title) => continue,
            Role::Case(CaseColumn::Mode) => {
                match text(field) {
                    Some(t) => out.mode = Val::Text { text: t, col },
                    None => errors.push(not_utf8(schema, i, field, line)),
                }
                continue;
            }
            Role::Value {
                vehicle,
                slot,
                class,
                factor,
            } => (vehicle, slot, class, factor),
        };
        let cell = &mut out.v[vehicle][slot as usize];
        if let Val::Num { col: other, .. } | Val::Text { col: other, .. } = *cell {
            errors.push(RowError {
                line,
                column: schema.names[i].clone(),
                value: shorten(&String::from_utf8_lossy(field)),
                rule: format!(
                    "given twice: {} gives it too; leave one of the two blank",
                    schema.names[other as usize]
                ),
                kind: ErrorKind::Conflict,
            });
            continue;
        }
        if class == Class::Text {
            match text(field) {
                Some(t) => *cell = Val::Text { text: t, col },
                None => {
                    *cell = Val::Broken;
                    errors.push(not_utf8(schema, i, field, line));
                }
            }
            continue;
        }
        let fail = |rule: String, kind| RowError {
            line,
            column: schema.names[i].clone(),
            value: shorten(&String::from_utf8_lossy(field)),
            rule,
            kind,
        };
        match crate::num::parse(field) {
            None => {
                *cell = Val::Broken;
                let t = String::from_utf8_lossy(field);
                let rule = if t.contains(',') && t.replace(',', ".").parse::<f64>().is_ok() {
                    format!("not a number (a decimal comma? write {})", t.replace(',', "."))
                } else {
                    "not a number".to_string()
                };
                errors.push(fail(rule, ErrorKind::NotANumber));
            }
            Some(x) if !x.is_finite() => {
                *cell = Val::Broken;
                errors.push(fail("not a finite number".into(), ErrorKind::NotFinite));
            }
            Some(x) => {
                let si = x * factor;
                if !si.is_finite() {
                    *cell = Val::Broken;
                    errors.push(fail("too large".into(), ErrorKind::OutOfRange));
                } else if class == Class::Angle && si.abs() > MAX_TURNS * TAU {
                    *cell = Val::Broken;
                    errors.push(fail(
                        format!("an angle beyond ±{MAX_TURNS} turns is not meaningful"),
                        ErrorKind::OutOfRange,
                    ));
                } else {
                    *cell = Val::Num { si, col, raw: field };
                }
            }
        }
    }
    out
}

/// The slots whose presence means the vehicle has damage data.
const DAMAGE_SLOTS: &[Slot] = &[
    Slot::Face,
    Slot::DamageWidth,
    Slot::Offset,
    Slot::Pdof,
    Slot::Scrape,
    Slot::C1,
    Slot::C2,
    Slot::C3,
    Slot::C4,
    Slot::C5,
    Slot::C6,
    Slot::A,
    Slot::B,
    Slot::G,
    Slot::Class,
    Slot::NhtsaVehicle,
    Slot::NhtsaIntercept,
];

/// The slots whose presence means the vehicle has a run-out.
const TRAJECTORY_SLOTS: &[Slot] = &[
    Slot::SpinAngle,
    Slot::SpinDistance,
    Slot::FinalDistance,
    Slot::Friction,
    Slot::Braking,
];

/// Site data of a vehicle beyond its approach: separation and run-out.
const SITE_SLOTS: &[Slot] = &[
    Slot::SeparationCourse,
    Slot::SeparationSpeed,
    Slot::SeparationYawRate,
    Slot::SpinAngle,
    Slot::SpinDistance,
    Slot::FinalDistance,
    Slot::Friction,
    Slot::Braking,
];

/// The damage of one vehicle, checked, before it goes into the case.
struct DamageIn {
    face: Face,
    width: f64,
    crush: [f64; 6],
    points: usize,
    offset: f64,
    pdof: Option<f64>,
    scrape: f64,
    stiffness: Stiffness,
    stiffness_source: StiffnessSource,
}

/// One vehicle, checked.
struct VehicleIn {
    mass: f64,
    a: f64,
    b: f64,
    k: f64,
    length: f64,
    width: f64,
    overhang: f64,
    sideslip: f64,
    separation_course: Option<f64>,
    separation_speed: Option<f64>,
    separation_yaw_rate: Option<f64>,
    trajectory: Option<Trajectory>,
    damage: Option<DamageIn>,
}

/// The row being checked.
struct Check<'r, 'a> {
    schema: &'r Schema,
    values: &'r Values<'a>,
    line: u64,
    errors: &'r mut Vec<RowError>,
}

impl<'a> Check<'_, 'a> {
    fn val(&self, v: usize, slot: Slot) -> Val<'a> {
        self.values.v[v][slot as usize]
    }

    fn has(&self, v: usize, slot: Slot) -> bool {
        self.val(v, slot).present()
    }

    fn any(&self, v: usize, slots: &[Slot]) -> bool {
        slots.iter().any(|s| self.has(v, *s))
    }

    /// An error at the column of (v, slot): its value if given.
    fn error(&mut self, v: usize, slot: Slot, rule: impl Into<String>, kind: ErrorKind) {
        let (column, value) = match self.val(v, slot) {
            Val::Num { col, raw, .. } => (
                self.schema.names[col as usize].clone(),
                shorten(&String::from_utf8_lossy(raw)),
            ),
            Val::Text { text, col } => (self.schema.names[col as usize].clone(), shorten(text)),
            Val::Blank | Val::Broken => (self.schema.name_of(v, slot), String::new()),
        };
        self.errors.push(RowError {
            line: self.line,
            column,
            value,
            rule: rule.into(),
            kind,
        });
    }

    fn missing(&mut self, v: usize, slot: Slot, what: &str) {
        self.error(v, slot, format!("missing; required: {what}"), ErrorKind::Missing);
    }

    /// A number in `rule`, or `None` (blank, or broken and reported).
    fn opt(&mut self, v: usize, slot: Slot, rule: Interval) -> Result<Option<f64>, ()> {
        match self.val(v, slot) {
            Val::Blank => Ok(None),
            Val::Num { si, .. } if rule.contains(si) => Ok(Some(si)),
            Val::Num { .. } => {
                self.error(v, slot, rule.describe(), ErrorKind::OutOfRange);
                Err(())
            }
            Val::Broken => Err(()),
            Val::Text { .. } => unreachable!("a numeric column holds numbers"),
        }
    }

    fn or(&mut self, v: usize, slot: Slot, rule: Interval, default: f64) -> Result<f64, ()> {
        self.opt(v, slot, rule).map(|x| x.unwrap_or(default))
    }

    fn req(&mut self, v: usize, slot: Slot, rule: Interval, what: &str) -> Result<f64, ()> {
        match self.opt(v, slot, rule)? {
            Some(x) => Ok(x),
            None => {
                self.missing(v, slot, what);
                Err(())
            }
        }
    }

    fn word(&self, v: usize, slot: Slot) -> Option<&'a str> {
        match self.val(v, slot) {
            Val::Text { text, .. } => Some(text),
            _ => None,
        }
    }

    /// A value in the results' units, for messages: "12.0 in".
    fn show(&self, si: f64, dim: Dimension) -> String {
        let system: UnitSystem = self.schema.system;
        let x = system.from_si(si, dim, LengthKind::Vehicle);
        format!("{x:.1} {}", system.symbol(dim, LengthKind::Vehicle))
    }
}

/// One vehicle of a row as a field source of the shared rules
/// ([`crash_case::source`]): keys by their columns, numbers as read from
/// the bytes (SI, [`read_values`]), messages in the row's words.
struct RowFields<'c, 'r, 'a> {
    c: &'c mut Check<'r, 'a>,
    v: usize,
}

impl RowFields<'_, '_, '_> {
    /// The column of a shared key: the stiffness as a whole is its class,
    /// its NHTSA vehicle or its A, whichever form the row gives.
    fn slot(&self, key: Key) -> Slot {
        match key {
            Key::Stiffness if self.c.has(self.v, Slot::Class) => Slot::Class,
            Key::Stiffness if self.c.any(self.v, &[Slot::NhtsaVehicle, Slot::NhtsaIntercept]) => Slot::NhtsaVehicle,
            Key::Stiffness => Slot::A,
            _ => slot_of(key),
        }
    }
}

/// The column slot of a shared key (the stiffness as a whole: see
/// [`RowFields::slot`]).
#[inline]
fn slot_of(key: Key) -> Slot {
    match key {
        Key::FrontAxle => Slot::FrontAxle,
        Key::RearAxle => Slot::RearAxle,
        Key::Length => Slot::Length,
        Key::Width => Slot::Width,
        Key::FrontOverhang => Slot::FrontOverhang,
        Key::SpinAngle => Slot::SpinAngle,
        Key::SpinDistance => Slot::SpinDistance,
        Key::FinalDistance => Slot::FinalDistance,
        Key::DamageWidth => Slot::DamageWidth,
        Key::Offset => Slot::Offset,
        Key::SeparationSpeed => Slot::SeparationSpeed,
        Key::SeparationYawRate => Slot::SeparationYawRate,
        Key::Pdof => Slot::Pdof,
        Key::Scrape => Slot::Scrape,
        Key::Crush(k) => CRUSH[k],
        Key::StiffnessA => Slot::A,
        Key::StiffnessB => Slot::B,
        Key::StiffnessG => Slot::G,
        Key::TestsIntercept => Slot::NhtsaIntercept,
        Key::Friction => Slot::Friction,
        Key::Braking => Slot::Braking,
        Key::Face => Slot::Face,
        Key::Class => Slot::Class,
        Key::TestsVehicle | Key::Stiffness => Slot::NhtsaVehicle,
    }
}

impl Fields for RowFields<'_, '_, '_> {
    type Reported = ();

    #[inline]
    fn number(&mut self, key: Key, range: Interval) -> Result<Option<f64>, ()> {
        let slot = slot_of(key);
        match self.c.val(self.v, slot) {
            Val::Blank => Ok(None),
            Val::Num { si, .. } if range.contains(si) => Ok(Some(si)),
            Val::Num { .. } => {
                self.c.error(self.v, slot, range.describe(), ErrorKind::OutOfRange);
                Err(())
            }
            Val::Broken => Err(()),
            Val::Text { .. } => unreachable!("a numeric column holds numbers"),
        }
    }

    fn missing(&mut self, key: Key, what: &str) {
        // A row's run-out columns are optional together: say so; its
        // stiffness columns are named by their letter.
        let (name, when) = match key {
            Key::SpinAngle | Key::SpinDistance | Key::FinalDistance | Key::Friction => ("", " (with a run-out)"),
            Key::StiffnessA => ("stiffness A, ", ""),
            Key::StiffnessB => ("stiffness B, ", ""),
            _ => ("", ""),
        };
        self.c.missing(self.v, self.slot(key), &format!("{name}{what}{when}"));
    }

    #[inline]
    fn word<T: Word>(&mut self, key: Key) -> Result<Option<T>, ()> {
        let slot = slot_of(key);
        match self.c.val(self.v, slot) {
            Val::Blank | Val::Num { .. } => Ok(None),
            Val::Broken => Err(()),
            Val::Text { text, .. } => match T::WORDS.iter().find(|(w, _)| text.eq_ignore_ascii_case(w)) {
                Some((_, value)) => Ok(Some(*value)),
                None => {
                    let rule = format!("expected {}", self.alternatives(&T::words()));
                    self.c.error(self.v, slot, rule, ErrorKind::UnknownWord);
                    Err(())
                }
            },
        }
    }

    fn alternatives(&self, words: &[&str]) -> String {
        match words.split_last() {
            Some((last, [])) => last.to_string(),
            Some((last, rest)) => format!("{} or {last}", rest.join(", ")),
            None => String::new(),
        }
    }

    fn missing_with_damage(&mut self, key: Key, what: &str) {
        self.c
            .missing(self.v, self.slot(key), &format!("{what}; needed with damage"));
    }

    fn broken(&mut self, key: Key, rule: String, fault: Fault) {
        let kind = match fault {
            Fault::OutOfRange => ErrorKind::OutOfRange,
            Fault::Inconsistent => ErrorKind::Inconsistent,
            Fault::Unknown => ErrorKind::UnknownVehicle,
        };
        self.c.error(self.v, self.slot(key), rule, kind);
    }

    fn show(&self, si: f64, dim: Dimension) -> String {
        self.c.show(si, dim)
    }
}

/// Both results of a check, or the first failure, keeping every error reported.
macro_rules! all {
    ($($x:expr),+ $(,)?) => {
        (|| Ok::<_, ()>(($($x?,)+)))()
    };
}

fn vehicle(c: &mut Check, v: usize, ctx: &Context) -> Result<VehicleIn, ()> {
    let mass = c.req(v, Slot::Mass, Interval::POSITIVE, "the vehicle's weight or mass");
    let (a, b) = source::axles(&mut RowFields { c, v });
    let k = c.req(v, Slot::YawRadius, Interval::POSITIVE, "k, yaw radius of gyration");
    let has_damage = c.any(v, DAMAGE_SLOTS);
    let (length, width, overhang) = source::outline(&mut RowFields { c, v }, has_damage, (&a, &b));
    let sideslip = c.or(v, Slot::ApproachSideslip, Interval::ANY, 0.0);
    let separation_course = c.opt(v, Slot::SeparationCourse, Interval::ANY);
    let (separation_speed, separation_yaw_rate) = source::separation(&mut RowFields { c, v });
    let trajectory = if c.any(v, TRAJECTORY_SLOTS) {
        trajectory(c, v).map(Some)
    } else {
        Ok(None)
    };
    let damage = if has_damage {
        let outline = (
            mass,
            length.map(Option::unwrap_or_default),
            width.map(Option::unwrap_or_default),
        );
        damage(c, v, outline, ctx).map(Some)
    } else {
        Ok(None)
    };
    let (mass, a, b, k, length, width, overhang) = all!(mass, a, b, k, length, width, overhang)?;
    let (sideslip, separation_course, separation_speed, separation_yaw_rate, trajectory, damage) = all!(
        sideslip,
        separation_course,
        separation_speed,
        separation_yaw_rate,
        trajectory,
        damage
    )?;
    Ok(VehicleIn {
        mass,
        a,
        b,
        k,
        length: length.unwrap_or(0.0),
        width: width.unwrap_or(0.0),
        overhang: overhang.unwrap_or(0.0),
        sideslip,
        separation_course,
        separation_speed,
        separation_yaw_rate,
        trajectory,
        damage,
    })
}

fn trajectory(c: &mut Check, v: usize) -> Result<Trajectory, ()> {
    let (spin_angle, spin_distance, final_distance) =
        source::run_out(&mut RowFields { c, v }, "travel of the mass centre while spinning");
    let mut f = RowFields { c, v };
    let friction = match source::friction(&mut f) {
        Ok(None) => {
            f.missing(Key::Friction, source::FRICTION_WHAT);
            Err(())
        }
        other => other.map(Option::unwrap_or_default),
    };
    let braking = source::braking(&mut f).map(|x| x.unwrap_or(1.0));
    let (spin_angle, spin_distance, final_distance, friction, braking) =
        all!(spin_angle, spin_distance, final_distance, friction, braking)?;
    Ok(Trajectory {
        spin_angle,
        spin_distance,
        final_distance,
        friction,
        braking,
        final_drag: None,
    })
}

fn face(c: &mut Check, v: usize) -> Result<Face, ()> {
    // The words of the case layer (`crash_core::rules::Word`).
    source::face(&mut RowFields { c, v })
}

/// C1 … Cn, no gaps, n = 2, 4 or 6.
fn crush(c: &mut Check, v: usize) -> Result<([f64; 6], usize), ()> {
    let mut depths = [0.0; 6];
    let mut ok = true;
    let last = CRUSH.iter().rposition(|s| c.has(v, *s));
    let Some(last) = last else {
        c.missing(v, Slot::C1, "crush depths C1 … Cn, 2, 4 or 6 points");
        return Err(());
    };
    for (k, slot) in CRUSH.iter().enumerate().take(last + 1) {
        match c.opt(v, *slot, Interval::NON_NEGATIVE) {
            Ok(Some(x)) => depths[k] = x,
            Ok(None) => {
                let rule = format!(
                    "blank before {} is given: a gap in the crush profile (give C1 … Cn without gaps; 0 is a measured depth)",
                    c.schema.name_of(v, CRUSH[last])
                );
                c.error(v, *slot, rule, ErrorKind::Inconsistent);
                ok = false;
            }
            Err(()) => ok = false,
        }
    }
    let n = last + 1;
    if ok && !matches!(n, 2 | 4 | 6) {
        let rule = format!(
            "{n} crush point{}: give 2, 4 or 6 (C1 … Cn, equally spaced across the damage width)",
            if n == 1 { "" } else { "s" }
        );
        c.error(v, CRUSH[last], rule, ErrorKind::Inconsistent);
        ok = false;
    }
    if ok {
        Ok((depths, n))
    } else {
        Err(())
    }
}

#[allow(non_snake_case)]
fn stiffness(
    c: &mut Check,
    v: usize,
    face: Result<Face, ()>,
    mass: Result<f64, ()>,
    width: Result<f64, ()>,
    length: Result<f64, ()>,
    ctx: &Context,
) -> Result<Stiffness, ()> {
    let campbell = c.any(v, &[Slot::A, Slot::B, Slot::G]);
    let class = c.has(v, Slot::Class);
    let nhtsa = c.any(v, &[Slot::NhtsaVehicle, Slot::NhtsaIntercept]);
    let forms = [campbell, class, nhtsa].iter().filter(|x| **x).count();
    if forms > 1 {
        let at = if class && campbell {
            Slot::Class
        } else {
            Slot::NhtsaVehicle
        };
        c.error(
            v,
            at,
            "give one form of the stiffness: A and B (G optional), or class, or nhtsa_vehicle",
            ErrorKind::Conflict,
        );
        return Err(());
    }
    if [Slot::Class, Slot::NhtsaVehicle]
        .iter()
        .any(|s| matches!(c.val(v, *s), Val::Broken))
    {
        return Err(());
    }
    let found = if campbell {
        source::campbell(&mut RowFields { c, v })?
    } else if class {
        let word = c.word(v, Slot::Class).unwrap_or_default();
        let number = match word.parse::<i64>() {
            Ok(n) if (1..=5).contains(&n) => Ok(n as u8),
            Ok(_) => {
                c.error(
                    v,
                    Slot::Class,
                    "Table 1 has CRASH3 size classes 1 to 5",
                    ErrorKind::OutOfRange,
                );
                Err(())
            }
            Err(_) => {
                c.error(
                    v,
                    Slot::Class,
                    "expected a CRASH3 size class: 1 to 5 (Table 1)",
                    ErrorKind::UnknownWord,
                );
                Err(())
            }
        };
        let (number, f, mass, width, length) = all!(number, face, mass, width, length)?;
        let w = default_test_width(f, width, length);
        source::class_line(&mut RowFields { c, v }, number, f, mass, w)?
    } else if nhtsa {
        let intercept = source::tests_intercept(&mut RowFields { c, v });
        let query = match c.word(v, Slot::NhtsaVehicle) {
            Some(q) => Ok(q),
            None => {
                c.missing(
                    v,
                    Slot::NhtsaVehicle,
                    "the NHTSA vehicle (make model year) that nhtsa_intercept is for",
                );
                Err(())
            }
        };
        let (intercept, query, f) = all!(intercept, query, face)?;
        // The same tests as a case file's, remembered across rows.
        source::vehicle_tests(&mut RowFields { c, v }, query, intercept, f, |q, i| {
            ctx.nhtsa.stiffness(q, i)
        })?
    } else {
        c.missing(
            v,
            Slot::A,
            "the stiffness of the damaged face: A and B (G optional), or class, or nhtsa_vehicle",
        );
        return Err(());
    };
    source::finite_stiffness(&mut RowFields { c, v }, found)
}

fn damage(
    c: &mut Check,
    v: usize,
    (mass, length, width): (Result<f64, ()>, Result<f64, ()>, Result<f64, ()>),
    ctx: &Context,
) -> Result<DamageIn, ()> {
    let face = face(c, v);
    let crush = crush(c, v);
    let l = c.req(v, Slot::DamageWidth, Interval::POSITIVE, "L, the damage width");
    let (offset, pdof, scrape) = source::damage_values(&mut RowFields { c, v });
    let stiffness_source = if c.has(v, Slot::Class) {
        StiffnessSource::Class
    } else if c.any(v, &[Slot::NhtsaVehicle, Slot::NhtsaIntercept]) {
        StiffnessSource::VehicleTests
    } else {
        StiffnessSource::Given
    };
    let stiffness = stiffness(c, v, face, mass, width, length, ctx);

    // The damage on its face, its crush within the vehicle and its force
    // from the damaged side: the case file's rules (`crash_case::source`).
    let outline = source::Outline { length, width };
    let mut fields = RowFields { c, v };
    source::placement_rule(&mut fields, &face, &outline, &l, &offset);
    if let (Ok(f), Ok((depths, n))) = (face, crush) {
        source::depth_rule(&mut fields, f, &depths[..n], &outline);
    }
    if let (Ok(f), Ok(Some(p))) = (face, pdof) {
        let _ = source::pdof_rule(&mut fields, p, f.normal(), f.name());
    }
    let (face, (crush, points), width, offset, pdof, scrape, stiffness) =
        all!(face, crush, l, offset, pdof, scrape, stiffness)?;
    Ok(DamageIn {
        face,
        width,
        crush,
        points,
        offset,
        pdof,
        scrape,
        stiffness,
        stiffness_source,
    })
}

/// The approach courses: given, or, in a row without site data, derived so
/// that the two estimated forces are opposed (vehicle 1's course 0 when
/// neither is given).
fn courses(c: &mut Check, vehicles: &[Result<VehicleIn, ()>; 2]) -> Result<[f64; 2], ()> {
    let given = [0, 1].map(|v| c.opt(v, Slot::ApproachCourse, Interval::ANY));
    let site = (0..2).any(|v| c.any(v, SITE_SLOTS));
    let mut out = [None, None];
    let mut ok = true;
    for v in 0..2 {
        match given[v] {
            Ok(x) => out[v] = x,
            Err(()) => ok = false,
        }
    }
    if site {
        for (v, course) in out.iter().enumerate() {
            if course.is_none() && given[v].is_ok() {
                c.missing(
                    v,
                    Slot::ApproachCourse,
                    "direction of travel at impact (the row has site data)",
                );
                ok = false;
            }
        }
        return match (ok, out) {
            (true, [Some(a), Some(b)]) => Ok([a, b]),
            _ => Err(()),
        };
    }
    if !ok {
        return Err(());
    }
    if let [Some(a), Some(b)] = out {
        return Ok([a, b]);
    }
    // Derive the missing one (vehicle 2's when neither is given).
    let (known, unknown) = match out {
        [Some(_), None] => (0, 1),
        [None, Some(_)] => (1, 0),
        _ => (0, 1),
    };
    let known_course = out[known].unwrap_or(0.0);
    let (Ok(vk), Ok(vu)) = (&vehicles[known], &vehicles[unknown]) else {
        return Err(()); // the vehicles' own errors are reported
    };
    let (Some(dk), Some(du)) = (&vk.damage, &vu.damage) else {
        c.missing(
            unknown,
            Slot::ApproachCourse,
            "direction of travel at impact (it is derived only when both vehicles have damage and the row has no site data)",
        );
        return Err(());
    };
    // Force on vehicle i in space: heading ψ_i + PDOF_i + 180°; opposed
    // forces: ψ_u = ψ_k + PDOF_k − PDOF_u + 180°, ν = ψ + β.
    let pdof = |d: &DamageIn| d.pdof.unwrap_or_else(|| d.face.normal());
    let heading = known_course - vk.sideslip + pdof(dk) - pdof(du) + PI;
    let derived = crash_core::angle::wrap(heading + vu.sideslip);
    let mut both = [0.0; 2];
    both[known] = known_course;
    both[unknown] = derived;
    Ok(both)
}

/// Spare damage storage of a reused case, so that a row without damage
/// does not drop the vectors of the next row with damage.
#[derive(Default)]
pub(crate) struct Spare {
    damage: [Option<Damage>; 2],
}

/// A case to be filled by [`build`] row after row.
pub(crate) fn blank_case(units: UnitSystem) -> Case {
    let body = crash_core::case::Body {
        mass: 0.0,
        front_axle: 0.0,
        rear_axle: 0.0,
        yaw_radius: 0.0,
        length: 0.0,
        width: 0.0,
        front_overhang: 0.0,
    };
    let vehicle = || Vehicle::new(String::new(), body, 0.0);
    Case {
        units,
        ..Case::new([vehicle(), vehicle()], Mode::Revised)
    }
}

/// Check a row and fill `case` with it; `false` (and `errors`) when it
/// breaks a rule. `case` must come from [`blank_case`] (or a previous
/// call): every field is overwritten.
pub(crate) fn build(
    ctx: &Context,
    values: &Values,
    line: u64,
    errors: &mut Vec<RowError>,
    case: &mut Case,
    spare: &mut Spare,
) -> bool {
    let before = errors.len();
    let mut c = Check {
        schema: ctx.schema,
        values,
        line,
        errors,
    };
    let mode = match values.mode {
        Val::Text { text, col } => {
            if let Some((_, m)) = Mode::WORDS.iter().find(|(w, _)| text.eq_ignore_ascii_case(w)) {
                Some(*m)
            } else {
                c.errors.push(RowError {
                    line,
                    column: c.schema.names[col as usize].clone(),
                    value: shorten(text),
                    rule: "expected revised or crash3".into(),
                    kind: ErrorKind::UnknownWord,
                });
                None
            }
        }
        _ => Some(ctx.mode),
    };
    let vehicles = [vehicle(&mut c, 0, ctx), vehicle(&mut c, 1, ctx)];
    let courses = courses(&mut c, &vehicles);
    if c.errors.len() > before {
        return false;
    }
    let (Some(mode), Ok(courses), [Ok(v1), Ok(v2)]) = (mode, courses, vehicles) else {
        return false;
    };
    case.units = ctx.schema.system;
    case.mode = mode;

    for (i, (given, course)) in [v1, v2].into_iter().zip(courses).enumerate() {
        let v = &mut case.vehicles[i];
        v.name.clear();
        match values.v[i][Slot::Name as usize] {
            Val::Text { text, .. } => v.name.push_str(text),
            _ => {
                use std::fmt::Write;
                let _ = write!(v.name, "Vehicle {}", i + 1);
            }
        }
        v.mass = given.mass;
        v.front_axle = given.a;
        v.rear_axle = given.b;
        v.yaw_radius = given.k;
        v.length = given.length;
        v.width = given.width;
        v.front_overhang = given.overhang;
        v.approach_course = course;
        v.approach_sideslip = given.sideslip;
        v.approach_yaw_rate = 0.0;
        v.separation_course = given.separation_course;
        v.separation_speed = given.separation_speed;
        v.separation_yaw_rate = given.separation_yaw_rate;
        v.trajectory = given.trajectory;
        v.stopped = false;
        v.fixed = false;
        match given.damage {
            None => {
                if let Some(d) = v.damage.take() {
                    spare.damage[i] = Some(d);
                }
            }
            Some(d) => {
                let mut out = v
                    .damage
                    .take()
                    .or_else(|| spare.damage[i].take())
                    .unwrap_or_else(|| Damage {
                        face: Face::Front,
                        profile: CrushProfile::unmeasured(0.0).expect("0 is a width"),
                        offset: 0.0,
                        pdof: None,
                        stiffness: d.stiffness,
                        scrape: 0.0,
                        corner: None,
                        stiffness_source: d.stiffness_source,
                    });
                out.face = d.face;
                // Checked above: 2, 4 or 6 depths ≥ 0 over a width > 0.
                if out.profile.refill_even(d.width, &d.crush[..d.points]).is_err() {
                    return false;
                }
                out.offset = d.offset;
                out.pdof = d.pdof;
                out.stiffness = d.stiffness;
                out.stiffness_source = d.stiffness_source;
                out.scrape = d.scrape;
                out.corner = None;
                v.damage = Some(out);
            }
        }
    }
    // The model-error priors follow the stiffness sources and the courses,
    // as crash-case sets them.
    case.options.agreement = crash_core::agreement::AgreementOptions::defaults_for(&case.vehicles, case.together);
    true
}
