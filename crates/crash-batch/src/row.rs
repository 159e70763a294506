//! One row to a validated [`Case`]: the fields read from the bytes in
//! their columns' units (SI), then mapped onto crash-case's flat field
//! source ([`crash_case::row::Flat`]) and built by crash-case, which holds
//! every rule of a case ([`crash_case::row`] for the batch's own keys, the
//! C1 … C6 protocol, the stiffness forms and the derived courses;
//! [`crash_case::source`] for those a row shares with a case file). What is
//! left here is the batch's: reading a field (not a number, a decimal
//! comma, a column given twice), naming a key by its column, and the
//! NHTSA tests remembered across rows. Every broken rule of the row is
//! collected with its line, column and value.

use std::collections::HashMap;
use std::sync::RwLock;

use crash_case::row::Flat;
use crash_case::source::{self, Fault, Fields, Key};
use crash_core::case::{Case, Mode, Stiffness};
use crash_core::rules::{Interval, Word};
use crash_core::units::{Dimension, LengthKind, UnitSystem};
use crash_stiffness::dataset::Dataset;

pub(crate) use crash_case::row::{blank_case, Spare};

use crate::columns::{slot_index, Class, Schema, Slot, MODE, SLOTS};
use crate::error::{shorten, ErrorKind, RowError};

/// Distinct NHTSA queries remembered per intercept (memory stays bounded).
const CACHE_LIMIT: usize = 100_000;

/// One field of a row as given: bytes of a file (a CSV field, a JSON
/// Lines value's text, a text held in memory) or a double held in memory.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Field<'a> {
    Bytes(&'a [u8]),
    /// A double from a column of numbers (NaN: blank).
    Number(f64),
}

impl Field<'_> {
    /// The field as written, for a message: the text, or the number as a
    /// file would hold it ([`number_text`]).
    pub(crate) fn shown(self) -> String {
        match self {
            Field::Bytes(b) => shorten(&String::from_utf8_lossy(b.trim_ascii())),
            Field::Number(x) => number_text(x),
        }
    }
}

/// A double as a file would hold it: an integer without a fraction, else
/// the shortest text that reads back to the same double (`inf`, `NaN`).
pub(crate) fn number_text(x: f64) -> String {
    if x.is_finite() && x.fract() == 0.0 && x.abs() < 1e15 {
        itoa::Buffer::new().format(x as i64).to_string()
    } else {
        ryu::Buffer::new().format(x).to_string()
    }
}

/// One field as read.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Val<'a> {
    Blank,
    /// A number, SI, with its column (its text is asked for only by a
    /// message: [`Check::error`]).
    Num {
        si: f64,
        col: u32,
    },
    /// A text field, trimmed: valid UTF-8 (checked by [`text`]), kept as
    /// bytes (the words are matched on them; `str` is made when asked for).
    Text {
        text: &'a [u8],
        col: u32,
    },
    /// Given but unreadable (reported): the rules that need it are skipped.
    Broken,
}

impl Val<'_> {
    #[inline(always)]
    fn present(&self) -> bool {
        !matches!(self, Val::Blank)
    }
}

/// The fields of a row by quantity.
pub(crate) struct Values<'a> {
    /// Both vehicles' fields by slot, then the mode (the first of a third
    /// row: one index for every field read).
    v: [[Val<'a>; SLOTS]; 3],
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
            Ok(d) => source::tests_of(d, query),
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

/// `trim_ascii`, the usual field (no blank at either end: every ASCII
/// blank is at most b' ') told in two compares.
#[inline(always)]
fn trim(field: &[u8]) -> &[u8] {
    match (field.first(), field.last()) {
        (Some(&first), Some(&last)) if first > b' ' && last > b' ' => field,
        _ => field.trim_ascii(),
    }
}

/// Check one field as text: its bytes trimmed as `str::trim` does, or
/// `None` when it is not UTF-8.
fn text(field: &[u8]) -> Option<&[u8]> {
    // An ASCII character above b' ' at each end is no white space: the
    // usual field, ASCII (no UTF-8 decoding to check), which `str::trim`
    // would give back unchanged.
    let kept = |b: Option<&u8>| b.is_some_and(|&b| b > b' ' && b.is_ascii());
    if kept(field.first()) && kept(field.last()) && field.is_ascii() {
        return Some(field);
    }
    let t = std::str::from_utf8(field).ok()?;
    Some(t.trim().as_bytes())
}

/// A text field's bytes as `str` (checked when read: [`text`]).
fn as_str(text: &[u8]) -> &str {
    std::str::from_utf8(text).unwrap_or_default()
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

impl Values<'_> {
    /// Every field blank.
    pub(crate) fn blank() -> Self {
        Values {
            v: [[Val::Blank; SLOTS]; 3],
        }
    }
}

/// Read the fields of a row into their quantities (SI), with the errors of
/// single fields (not a number, NaN, a column given twice). `out` must be
/// [`Values::blank`]: filled in place (returned, its 3 kB were copied).
#[inline]
pub(crate) fn read_values<'a>(
    schema: &Schema,
    field_of: impl Fn(usize) -> Field<'a>,
    line: u64,
    errors: &mut Vec<RowError>,
    out: &mut Values<'a>,
) {
    // The columns read, resolved once per file (`Schema::steps`).
    for step in &schema.steps {
        let (i, (class, factor)) = (step.col as usize, step.unit);
        let given = field_of(i);
        let field = match given {
            Field::Bytes(b) => trim(b),
            Field::Number(x) if x.is_nan() => continue,
            Field::Number(_) => b"",
        };
        if field.is_empty() && matches!(given, Field::Bytes(_)) {
            continue;
        }
        let col = step.col;
        let fail = |rule: String, kind| RowError {
            line,
            column: schema.names[i].clone(),
            value: given.shown(),
            rule,
            kind,
        };
        let (vehicle, slot) = step.cell;
        let mode = vehicle == MODE.0;
        let cell = &mut out.v[vehicle][slot];
        // Only a quantity with two columns can be given twice.
        if schema.twice {
            if let Val::Num { col: other, .. } | Val::Text { col: other, .. } = *cell {
                errors.push(fail(
                    format!(
                        "given twice: {} gives it too; leave one of the two blank",
                        schema.names[other as usize]
                    ),
                    ErrorKind::Conflict,
                ));
                continue;
            }
        }
        let x = match given {
            // A text column is given as text (the in-memory table turns
            // its numbers into their text first: crate::table).
            Field::Number(_) if class == Class::Text => {
                *cell = Val::Broken;
                errors.push(fail("a number where a word belongs".into(), ErrorKind::UnknownWord));
                continue;
            }
            Field::Number(x) => Some(x),
            Field::Bytes(_) if class == Class::Text => {
                match text(field) {
                    Some(t) => *cell = Val::Text { text: t, col },
                    None => {
                        // An unreadable mode leaves the row's default.
                        if !mode {
                            *cell = Val::Broken;
                        }
                        errors.push(not_utf8(schema, i, field, line));
                    }
                }
                continue;
            }
            Field::Bytes(_) => crate::num::parse(field),
        };
        match x {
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
            // Finite, an angle within its turns: as in a case file.
            Some(x) => match source::value_rule(x * factor, class == Class::Angle) {
                Ok(si) => *cell = Val::Num { si, col },
                Err(rule) => {
                    *cell = Val::Broken;
                    errors.push(fail(rule, ErrorKind::OutOfRange));
                }
            },
        }
    }
}

/// The row being checked: its fields, the vehicle read now, its errors.
struct Check<'r, 'a> {
    schema: &'r Schema,
    values: &'r Values<'a>,
    line: u64,
    errors: &'r mut Vec<RowError>,
    /// Errors before this row's rules.
    before: usize,
    /// The vehicle read now (0 or 1).
    v: usize,
    /// Its fields (`values.v[v]`, indexed once at [`Flat::select`]).
    cur: &'r [Val<'a>; SLOTS],
    /// A column's field of this row as written (for messages).
    shown: &'r dyn Fn(usize) -> String,
}

impl<'a> Check<'_, 'a> {
    /// The field of a key for the vehicle read now: the mode is the row's.
    #[inline(always)]
    fn val(&self, key: Key) -> Val<'a> {
        match key {
            Key::Mode => self.values.v[MODE.0][MODE.1],
            _ => self.cur[slot_index(slot_of(key))],
        }
    }

    /// The column slot of a key; the stiffness as a whole is its class,
    /// its NHTSA vehicle or its A, whichever form the row gives.
    fn slot(&self, key: Key) -> Slot {
        let given = |slot: Slot| self.cur[slot_index(slot)].present();
        match key {
            Key::Stiffness if given(Key::Class) => Key::Class,
            Key::Stiffness if given(Key::TestsVehicle) || given(Key::TestsIntercept) => Key::TestsVehicle,
            Key::Stiffness => Key::StiffnessA,
            _ => slot_of(key),
        }
    }

    /// An error at the column of `key`: its value if given.
    #[cold]
    #[inline(never)]
    fn error(&mut self, key: Key, rule: impl Into<String>, kind: ErrorKind) {
        let at = match key {
            Key::Mode => self.values.v[MODE.0][MODE.1],
            _ => self.cur[slot_index(self.slot(key))],
        };
        let (column, value) = match at {
            Val::Num { col, .. } => (self.schema.names[col as usize].clone(), (self.shown)(col as usize)),
            Val::Text { text, col } => (self.schema.names[col as usize].clone(), shorten(as_str(text))),
            Val::Blank | Val::Broken => (self.schema.name_of(self.v, self.slot(key)), String::new()),
        };
        self.errors.push(RowError {
            line: self.line,
            column,
            value,
            rule: rule.into(),
            kind,
        });
    }
}

impl Check<'_, '_> {
    /// Report a number out of its range (kept out of the reading path).
    #[cold]
    #[inline(never)]
    fn out_of_range(&mut self, key: Key, range: Interval) {
        self.error(key, range.describe(), ErrorKind::OutOfRange);
    }
}

/// The column slot of a key (the stiffness as a whole: see [`Check::slot`];
/// the mode is a column of the row, not of a vehicle).
#[inline(always)]
fn slot_of(key: Key) -> Slot {
    match key {
        Key::Stiffness => Key::TestsVehicle,
        // The recorder as a whole: reported at its speed, the first value it lacks.
        Key::Edr => Key::EdrSpeed,
        Key::Mode => unreachable!("the mode is the row's (Check::val)"),
        _ => key,
    }
}

/// A row as the flat field source of crash-case's builder
/// ([`crash_case::row`]): keys by their columns, numbers as read from the
/// bytes (SI, [`read_values`]), messages in the row's words.
impl Fields for Check<'_, '_> {
    type Reported = ();

    #[inline]
    fn number(&mut self, key: Key, range: Interval) -> Result<Option<f64>, ()> {
        match self.val(key) {
            Val::Blank => Ok(None),
            Val::Num { si, .. } if range.contains(si) => Ok(Some(si)),
            Val::Num { .. } => {
                self.out_of_range(key, range);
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
        self.error(
            key,
            format!("missing; required: {name}{what}{when}"),
            ErrorKind::Missing,
        );
    }

    #[inline]
    fn word<T: Word>(&mut self, key: Key) -> Result<Option<T>, ()> {
        match self.val(key) {
            Val::Blank | Val::Num { .. } => Ok(None),
            Val::Broken => Err(()),
            Val::Text { text, .. } => match T::WORDS.iter().find(|(w, _)| text.eq_ignore_ascii_case(w.as_bytes())) {
                Some((_, value)) => Ok(Some(*value)),
                None => {
                    let rule = format!("expected {}", self.alternatives(&T::words()));
                    self.error(key, rule, ErrorKind::UnknownWord);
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
        self.missing(key, &format!("{what}; needed with damage"));
    }

    fn broken(&mut self, key: Key, rule: String, fault: Fault) {
        let kind = match fault {
            Fault::OutOfRange => ErrorKind::OutOfRange,
            Fault::Inconsistent => ErrorKind::Inconsistent,
            Fault::Unknown => ErrorKind::UnknownVehicle,
            Fault::Conflict => ErrorKind::Conflict,
            Fault::UnknownWord => ErrorKind::UnknownWord,
        };
        self.error(key, rule, kind);
    }

    fn show(&self, si: f64, dim: Dimension) -> String {
        let system: UnitSystem = self.schema.system;
        let x = system.from_si(si, dim, LengthKind::Vehicle);
        format!("{x:.1} {}", system.symbol(dim, LengthKind::Vehicle))
    }
}

impl Flat for Check<'_, '_> {
    #[inline]
    fn select(&mut self, v: usize) {
        self.v = v;
        self.cur = &self.values.v[v];
    }

    #[inline(always)]
    fn given(&self, key: Key) -> bool {
        self.val(key).present()
    }

    fn unreadable(&self, key: Key) -> Option<()> {
        matches!(self.val(key), Val::Broken).then_some(())
    }

    fn text(&self, key: Key) -> Option<&str> {
        match self.val(key) {
            Val::Text { text, .. } => Some(as_str(text)),
            _ => None,
        }
    }

    fn label(&self, key: Key) -> String {
        self.schema.name_of(self.v, self.slot(key))
    }

    fn reported(&self) -> bool {
        self.errors.len() > self.before
    }
}

/// Check a row and fill `case` with it (crash-case's builder,
/// [`crash_case::row::case`]); `false` (and `errors`) when it breaks a
/// rule. `case` must come from [`blank_case`] (or a previous call);
/// `shown` gives a column's field as written, for the messages.
pub(crate) fn build(
    ctx: &Context,
    values: &Values,
    line: u64,
    errors: &mut Vec<RowError>,
    case: &mut Case,
    spare: &mut Spare,
    shown: &dyn Fn(usize) -> String,
) -> bool {
    let mut check = Check {
        schema: ctx.schema,
        values,
        line,
        before: errors.len(),
        errors,
        v: 0,
        cur: &values.v[0],
        shown,
    };
    let lookup = |query: &str, intercept: f64| ctx.nhtsa.stiffness(query, intercept);
    crash_case::row::case(&mut check, ctx.schema.system, ctx.mode, &lookup, case, spare)
}

#[cfg(test)]
mod tests {
    #[test]
    fn text_is_trimmed_utf8() {
        let alphabet: [&[u8]; 10] = [
            b" ",
            b"\t",
            b"\x0b",
            b"\x1f",
            b"a",
            b"!",
            b"\x7f",
            "\u{a0}".as_bytes(),
            "é".as_bytes(),
            b"\xff",
        ];
        let mut rng = crate::sample::Rng::new(13);
        for _ in 0..50_000 {
            let len = rng.pick(5);
            let field: Vec<u8> = (0..len)
                .flat_map(|_| alphabet[rng.pick(alphabet.len())].iter().copied())
                .collect();
            let want = std::str::from_utf8(&field).ok().map(|t| t.trim().as_bytes());
            assert_eq!(super::text(&field), want, "{field:?}");
            // What is kept is text: its `str` is the trimmed one.
            if let Some(kept) = super::text(&field) {
                assert_eq!(
                    Some(super::as_str(kept)),
                    std::str::from_utf8(&field).ok().map(str::trim)
                );
            }
        }
    }

    #[test]
    fn trim_is_trim_ascii() {
        let alphabet = b" \t\n\x0b\x0c\r!a0\x80\xff";
        let mut rng = crate::sample::Rng::new(11);
        for _ in 0..50_000 {
            let len = rng.pick(6);
            let field: Vec<u8> = (0..len).map(|_| alphabet[rng.pick(alphabet.len())]).collect();
            assert_eq!(super::trim(&field), field.trim_ascii(), "{field:?}");
        }
    }
}
