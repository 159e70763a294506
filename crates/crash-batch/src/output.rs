//! The output columns: every input column, then the result of the
//! contract's JSON flattened (`crash_outputs::quantities`, the lists the
//! JSON itself walks), then `warnings` and `error`.
//!
//! A result column is named like its JSON key, flattened with `_`, with its
//! unit: `vehicles[0].delta_v_damage` → `v1_delta_v_damage_mph`,
//! `restitution.damage` → `restitution_damage`, `vehicles[1].spin.rho_star`
//! → `v2_spin_rho_star`. Values are those of `crash run --json` for the
//! same case, in the results' unit system (`Out`'s conversion, the same
//! division), written in the shortest form that reads back to the same
//! double. Blank where the JSON has null.

use std::collections::HashSet;
use std::sync::OnceLock;

use crash_core::case::Case;
use crash_core::edr::{RecorderCheck, RecorderQuantity};
use crash_core::reconstruct::{PdofSource, Reconstruction};
use crash_core::spin::RunoutMethod;
use crash_core::units::{LengthKind, UnitSystem};
use crash_core::warning::Code;
use crash_outputs::quantities::{CASE, VEHICLE};
use crash_outputs::recorder::{
    RowFlag, RowNumber, SurplusFlag, SurplusNumber, ROW_FLAGS, ROW_NUMBERS, SEPARATION_FROM_MOMENTUM, SURPLUS_FLAGS,
    SURPLUS_NUMBERS,
};

use crate::error::RowError;
use crate::num::Digits;

/// Where a result column's value comes from.
#[derive(Clone, Copy)]
pub(crate) enum Source {
    /// The input line number.
    Line,
    /// A number of vehicle v (its place: [`ResultColumn::index`]).
    Vehicle(usize),
    /// A number of the case (its place: [`ResultColumn::index`]).
    Case,
    /// `pdof_source` of a vehicle (text).
    PdofFrom(usize),
    /// The run-out method of a vehicle (text).
    SpinMethod(usize),
    /// A number of vehicle v's recorder triple (`recorder_checks`).
    RecorderNumber(usize, RecorderQuantity, RowNumber),
    /// A flag of vehicle v's recorder triple (text: true or false).
    RecorderFlag(usize, RecorderQuantity, RowFlag),
    /// A number of vehicle v's recorded impact speed's momentum surplus
    /// (`recorder_surplus`).
    SurplusNumber(usize, SurplusNumber),
    /// A flag of that surplus (text: true or false).
    SurplusFlag(usize, SurplusFlag),
    /// `momentum_rejected` (text: true or false).
    MomentumRejected,
    /// The warning codes, `;`-separated.
    Warnings,
    /// The row's errors.
    Error,
}

/// One result column.
pub(crate) struct ResultColumn {
    pub(crate) name: String,
    pub(crate) source: Source,
    /// SI value of one output unit.
    factor: f64,
    /// A number of a vehicle or the case: its place in
    /// [`vehicle_numbers`]' or [`case_numbers`]' array (else 0).
    index: usize,
    /// On the first of a vehicle's consecutive recorder columns: how many
    /// there are (written blank at once when that vehicle has no recorder
    /// result); else 0.
    run: usize,
}

impl ResultColumn {
    #[cfg(feature = "parquet")]
    /// Whether the column holds numbers (else text; the line is an integer).
    pub(crate) fn is_number(&self) -> bool {
        self.source.is_number()
    }
}

impl Source {
    /// The vehicle of a recorder column (`recorder_checks`, `recorder_surplus`).
    fn recorder_vehicle(&self) -> Option<usize> {
        match *self {
            Source::RecorderNumber(v, ..)
            | Source::RecorderFlag(v, ..)
            | Source::SurplusNumber(v, _)
            | Source::SurplusFlag(v, _) => Some(v),
            _ => None,
        }
    }

    /// Whether the column holds numbers (else text; the line is an integer).
    pub(crate) fn is_number(&self) -> bool {
        matches!(
            self,
            Source::Vehicle(_) | Source::Case | Source::RecorderNumber(..) | Source::SurplusNumber(..)
        )
    }
}

/// The unit of a JSON symbol as a name ending: `mph`, `kmh`, `deg_s`, `ft_lb`.
fn unit_ending(symbol: &str) -> String {
    match symbol {
        "" => String::new(),
        "km/h" => "kmh".into(),
        s => s
            .to_ascii_lowercase()
            .replace(['/', '·', '*', ' '], "_")
            .replace("^2", "2"),
    }
}

fn name(prefix: &str, group: Option<&str>, key: &str, symbol: &str) -> String {
    let mut out = prefix.to_string();
    if let Some(g) = group {
        out.push_str(g);
        out.push('_');
    }
    out.push_str(key);
    // A result with the name of an input quantity (pdof, separation_speed,
    // separation_yaw_rate) is told apart from the input column.
    let input = crate::columns::QUANTITIES.iter().any(|q| q.names.contains(&key));
    if group.is_none() && !prefix.is_empty() && input {
        out.push_str("_result");
    }
    let unit = unit_ending(symbol);
    if !unit.is_empty() {
        out.push('_');
        out.push_str(&unit);
    }
    out
}

/// The result columns in a unit system, in output order.
pub(crate) fn result_columns(system: UnitSystem) -> Vec<ResultColumn> {
    let k = LengthKind::Vehicle;
    let mut out = vec![ResultColumn {
        name: "input_line".into(),
        source: Source::Line,
        factor: 1.0,
        index: 0,
        run: 0,
    }];
    for v in 0..2 {
        let prefix = format!("v{}_", v + 1);
        for (index, f) in VEHICLE.iter().enumerate() {
            out.push(ResultColumn {
                name: name(&prefix, f.group, f.key, system.symbol(f.dim, k)),
                source: Source::Vehicle(v),
                factor: system.factor(f.dim, k),
                index,
                run: 0,
            });
        }
        // Issue 12: not in the catalogue's VEHICLE (docs/edr.md).
        let f = &SEPARATION_FROM_MOMENTUM;
        out.push(ResultColumn {
            name: name(&prefix, f.group, f.key, system.symbol(f.dim, k)),
            source: Source::Vehicle(v),
            factor: system.factor(f.dim, k),
            index: VEHICLE.len(),
            run: 0,
        });
        out.push(ResultColumn {
            name: format!("{prefix}pdof_source"),
            source: Source::PdofFrom(v),
            factor: 1.0,
            index: 0,
            run: 0,
        });
        out.push(ResultColumn {
            name: format!("{prefix}spin_method"),
            source: Source::SpinMethod(v),
            factor: 1.0,
            index: 0,
            run: 0,
        });
    }
    for (index, f) in CASE.iter().enumerate() {
        out.push(ResultColumn {
            name: name("", f.group, f.key, system.symbol(f.dim, k)),
            source: Source::Case,
            factor: system.factor(f.dim, k),
            index,
            run: 0,
        });
    }
    recorder_columns(system, &mut out);
    // Each vehicle's recorder columns follow each other: their run's length
    // on the first.
    let mut i = 0;
    while i < out.len() {
        match out[i].source.recorder_vehicle() {
            Some(v) => {
                let n = out[i..]
                    .iter()
                    .take_while(|c| c.source.recorder_vehicle() == Some(v))
                    .count();
                out[i].run = n;
                i += n;
            }
            None => i += 1,
        }
    }
    for (n, source) in [
        ("momentum_rejected", Source::MomentumRejected),
        ("warnings", Source::Warnings),
        ("error", Source::Error),
    ] {
        out.push(ResultColumn {
            name: n.into(),
            source,
            factor: 1.0,
            index: 0,
            run: 0,
        });
    }
    out
}

/// The recorder's columns of both vehicles (issue 12), named like the keys
/// of `recorder_checks` and `recorder_surplus` flattened:
/// `v1_delta_v_longitudinal_damage_difference_mph`,
/// `v2_impact_speed_site_disagrees`, `v1_recorder_surplus_residual_mph`.
/// Blank where the vehicle has no recorder or the value is not computed.
fn recorder_columns(system: UnitSystem, out: &mut Vec<ResultColumn>) {
    let k = LengthKind::Vehicle;
    let dim = crash_core::edr::DIMENSION;
    let unit = unit_ending(system.symbol(dim, k));
    let factor = system.factor(dim, k);
    for v in 0..2 {
        let n = v + 1;
        for q in RecorderQuantity::ALL {
            let impact = q == RecorderQuantity::ImpactSpeed;
            for &(key, repeated, get) in ROW_NUMBERS {
                if impact && repeated {
                    continue;
                }
                out.push(ResultColumn {
                    name: format!("v{n}_{}_{key}_{unit}", q.key()),
                    source: Source::RecorderNumber(v, q, get),
                    factor,
                    index: 0,
                    run: 0,
                });
            }
            for &(key, impact_only, get) in ROW_FLAGS {
                if impact_only && !impact {
                    continue;
                }
                out.push(ResultColumn {
                    name: format!("v{n}_{}_{key}", q.key()),
                    source: Source::RecorderFlag(v, q, get),
                    factor: 1.0,
                    index: 0,
                    run: 0,
                });
            }
        }
        for &(key, get) in SURPLUS_NUMBERS {
            out.push(ResultColumn {
                name: format!("v{n}_recorder_surplus_{key}_{unit}"),
                source: Source::SurplusNumber(v, get),
                factor,
                index: 0,
                run: 0,
            });
        }
        for &(key, get) in SURPLUS_FLAGS {
            out.push(ResultColumn {
                name: format!("v{n}_recorder_surplus_{key}"),
                source: Source::SurplusFlag(v, get),
                factor: 1.0,
                index: 0,
                run: 0,
            });
        }
    }
}

fn flag(b: bool) -> &'static str {
    if b {
        "true"
    } else {
        "false"
    }
}

/// Whether a (lower-case) name is a result column in either unit system.
pub(crate) fn is_result_name(name: &str) -> bool {
    static NAMES: OnceLock<HashSet<String>> = OnceLock::new();
    NAMES
        .get_or_init(|| {
            [UnitSystem::Us, UnitSystem::Metric]
                .iter()
                .flat_map(|s| result_columns(*s))
                .map(|c| c.name.to_ascii_lowercase())
                .collect()
        })
        .contains(name)
}

/// `pdof_source` as the JSON writes it.
fn pdof_source(p: PdofSource) -> &'static str {
    match p {
        PdofSource::Momentum => "momentum",
        PdofSource::Estimated => "estimated",
        PdofSource::EstimatedLimited => "estimated_limited",
        PdofSource::Normal => "normal",
        PdofSource::Crash3Adjusted => "crash3_adjusted",
    }
}

fn method(m: RunoutMethod) -> &'static str {
    match m {
        RunoutMethod::Slide => "slide",
        RunoutMethod::Spin => "spin",
        RunoutMethod::Skid => "skid",
    }
}

/// Where encoded rows go: CSV bytes, or Parquet columns.
pub(crate) trait Sink: Send {
    /// An input field, as read (bytes; not UTF-8 is written lossily).
    /// `plain`: the field is known to be UTF-8 and (for CSV) to need no quotes.
    fn input(&mut self, field: &[u8], plain: bool);
    /// All the input fields at once: one piece of CSV, comma-separated,
    /// nothing to quote (the default splits it).
    fn inputs(&mut self, csv: &[u8]) {
        let mut start = 0;
        for i in memchr::memchr_iter(b',', csv) {
            self.input(&csv[start..i], true);
            start = i + 1;
        }
        self.input(&csv[start..], true);
    }
    /// The line number.
    fn line(&mut self, line: u64);
    /// A number, or blank.
    fn number(&mut self, x: Option<f64>);
    /// A text, or blank (`None`).
    fn text(&mut self, s: Option<&str>);
    /// A text known to need no CSV quotes (a fixed word of the program:
    /// `true`, `momentum`, `spin`, warning codes joined by `;`), or blank.
    fn word(&mut self, s: Option<&str>) {
        self.text(s);
    }
    /// Blank fields for these columns (numbers or texts as they hold).
    fn blanks(&mut self, columns: &[ResultColumn]) {
        for c in columns {
            if c.source.is_number() {
                self.number(None);
            } else {
                self.text(None);
            }
        }
    }
    /// The row is complete.
    fn end_row(&mut self);
}

/// Encode one row's result columns (after its input fields).
pub(crate) fn encode_results<S: Sink>(
    sink: &mut S,
    columns: &[ResultColumn],
    line: u64,
    case: &Case,
    rec: Option<&Reconstruction>,
    errors: &[RowError],
    scratch: &mut String,
) {
    // A failed row: its line and errors, every other column blank (no
    // per-column test of the reconstruction in the loop below).
    let Some(r) = rec else {
        return encode_failed(sink, columns, line, errors, scratch);
    };
    // The recorder's triples (empty, without allocating, when no vehicle
    // has a recorder): the same `crash_core::edr::checks` as the JSON's.
    let check: RecorderCheck = crash_core::edr::checks(case, r);
    let row = |v: usize, q: RecorderQuantity| check.rows.iter().find(|r| r.vehicle == v && r.quantity == q);
    let surplus = |v: usize| check.surplus.iter().find(|s| s.known == v);
    // Whether vehicle v has any recorder result (else its recorder columns
    // are all blank): once a row, not once a column.
    let recorded =
        [0, 1].map(|v| check.rows.iter().any(|r| r.vehicle == v) || check.surplus.iter().any(|s| s.known == v));
    // A slice iterator (one pointer compared a column), advanced past a
    // blank run of recorder columns at once.
    let vehicles = [vehicle_numbers(r, 0), vehicle_numbers(r, 1)];
    let case_values = case_numbers(r);
    let mut rest = columns.iter();
    while let Some(c) = rest.next() {
        match c.source {
            Source::Vehicle(v) => sink.number(value(vehicles[v][c.index], c.factor)),
            Source::Case => sink.number(value(case_values[c.index], c.factor)),
            // The first of a vehicle's recorder columns, when it has no
            // recorder result: all its recorder columns blank at once.
            Source::RecorderNumber(v, ..)
            | Source::RecorderFlag(v, ..)
            | Source::SurplusNumber(v, _)
            | Source::SurplusFlag(v, _)
                if c.run > 0 && !recorded[v] =>
            {
                let (run, after) = rest.as_slice().split_at(c.run - 1);
                sink.blanks(std::slice::from_ref(c));
                sink.blanks(run);
                rest = after.iter();
            }
            Source::Line => sink.line(line),
            Source::PdofFrom(v) => sink.word(r.damage.vehicles[v].pdof_source.map(pdof_source)),
            Source::SpinMethod(v) => sink.word(r.separation[v].runout.map(|r| method(r.method))),
            Source::RecorderNumber(v, q, get) => sink.number(value(row(v, q).and_then(get), c.factor)),
            Source::RecorderFlag(v, q, get) => sink.word(row(v, q).and_then(get).map(flag)),
            Source::SurplusNumber(v, get) => sink.number(value(surplus(v).and_then(get), c.factor)),
            Source::SurplusFlag(v, get) => sink.word(surplus(v).and_then(get).map(flag)),
            Source::MomentumRejected => sink.word(Some(flag(r.site.momentum_rejected))),
            Source::Warnings => {
                scratch.clear();
                for w in reported_warnings(r) {
                    if !scratch.is_empty() {
                        scratch.push(';');
                    }
                    scratch.push_str(w.code.as_str());
                }
                sink.word((!scratch.is_empty()).then_some(scratch.as_str()));
            }
            Source::Error => error_text(sink, errors, scratch),
        }
    }
    sink.end_row();
}

/// How many numbers [`vehicle_numbers`] reads.
const VEHICLE_NUMBERS: usize = VEHICLE.len() + 1;

// The lists below name every getter by its place: a quantity added to the
// catalogue must be added there too.
const _: () = assert!(
    VEHICLE.len() == 31 && CASE.len() == 13,
    "update vehicle_numbers and case_numbers"
);

/// Vehicle i's numbers: the catalogue's [`VEHICLE`] in order, then the
/// separation speed from momentum (SI, as the getters give them).
///
/// Each getter named by its constant place, so that each call is direct
/// and inlined. Through the pointers held in the columns, a row made 62
/// indirect calls, each to another target, and how well the CPU predicted
/// them depended on where the code happened to lie in memory (a build of
/// the same code 16 bytes further on took 10 % more time a row).
#[inline(always)]
fn vehicle_numbers(r: &Reconstruction, i: usize) -> [Option<f64>; VEHICLE_NUMBERS] {
    macro_rules! read {
        ($($k:literal)*) => {
            [$((VEHICLE[$k].get)(r, i),)* (SEPARATION_FROM_MOMENTUM.get)(r, i)]
        };
    }
    read!(0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30)
}

/// The case's numbers: the catalogue's [`CASE`] in order (as
/// [`vehicle_numbers`], each getter a direct call).
#[inline(always)]
fn case_numbers(r: &Reconstruction) -> [Option<f64>; CASE.len()] {
    macro_rules! read {
        ($($k:literal)*) => {
            [$((CASE[$k].get)(r),)*]
        };
    }
    read!(0 1 2 3 4 5 6 7 8 9 10 11 12)
}

/// A result in its column's unit (`x / factor`, the JSON's division), or
/// blank when it is absent or not finite; rounding noise as 0.
#[inline]
fn value(x: Option<f64>, factor: f64) -> Option<f64> {
    match x {
        Some(x) => {
            let y = x / factor;
            if y.is_finite() {
                Some(denoise(y))
            } else {
                None
            }
        }
        None => None,
    }
}

/// The row's errors, ` | `-separated, or blank.
fn error_text<S: Sink>(sink: &mut S, errors: &[RowError], scratch: &mut String) {
    scratch.clear();
    for (i, e) in errors.iter().enumerate() {
        use std::fmt::Write;
        if i > 0 {
            scratch.push_str(" | ");
        }
        let _ = write!(scratch, "{e}");
    }
    sink.text((!scratch.is_empty()).then_some(scratch.as_str()));
}

/// A row with no reconstruction: its line, its errors, all else blank.
#[cold]
fn encode_failed<S: Sink>(
    sink: &mut S,
    columns: &[ResultColumn],
    line: u64,
    errors: &[RowError],
    scratch: &mut String,
) {
    for c in columns {
        match c.source {
            Source::Line => sink.line(line),
            Source::Error => error_text(sink, errors, scratch),
            _ if c.source.is_number() => sink.number(None),
            _ => sink.text(None),
        }
    }
    sink.end_row();
}

/// Below this magnitude, in the column's own unit (mph, deg, in, ft·lb, N,
/// or none), a result is the rounding noise of a value that is 0
/// (`-2.27654e-15`) and is written as 0. The smallest meaningful value of
/// any result column, in any of its units, is many orders above it, while
/// the noise of a value near 10⁷ (an energy in J) stays below it.
pub(crate) const NOISE: f64 = 1e-8;

/// `x`, or 0 when it is rounding noise (|x| < [`NOISE`]).
pub(crate) fn denoise(x: f64) -> f64 {
    if x.abs() < NOISE {
        0.0
    } else {
        x
    }
}

/// A damage-only row: neither vehicle has a separation speed, so the
/// missing momentum solution (`no_site_data`) is the expected condition,
/// not a warning worth the column (docs/batch.md).
pub(crate) fn damage_only(r: &Reconstruction) -> bool {
    r.separation.iter().all(|s| s.speed.is_none())
}

/// The warnings of a row that the `warnings` column and the summary give:
/// all of them but `no_site_data` on a damage-only row.
fn reported_warnings(r: &Reconstruction) -> impl Iterator<Item = &crash_core::warning::Warning> {
    let damage_only = damage_only(r);
    r.warnings
        .iter()
        .filter(move |w| !(damage_only && w.code == Code::NoSiteData))
}

/// Whether a CSV field must be quoted: it holds a comma, a quote or a line break.
pub(crate) fn needs_quotes(field: &[u8]) -> bool {
    if field.len() < 64 {
        // Short fields: a plain loop beats the set-up of a vector search.
        field.iter().any(|&b| matches!(b, b',' | b'"' | b'\n' | b'\r'))
    } else {
        memchr::memchr3(b',', b'"', b'\n', field).is_some() || memchr::memchr(b'\r', field).is_some()
    }
}

/// CSV rows into a byte buffer (comma-separated, `\n`-terminated, fields
/// quoted when they hold a comma, a quote or a line break).
pub(crate) struct CsvSink {
    pub(crate) bytes: Vec<u8>,
    numbers: Digits,
    integers: itoa::Buffer,
}

impl CsvSink {
    /// `digits`: significant digits of the numbers (`None`: all).
    pub(crate) fn new(capacity: usize, digits: Option<u8>) -> CsvSink {
        CsvSink {
            bytes: Vec::with_capacity(capacity),
            numbers: Digits::new(digits),
            integers: itoa::Buffer::new(),
        }
    }

    fn escaped(&mut self, field: &[u8]) {
        if needs_quotes(field) {
            self.bytes.push(b'"');
            for &b in field {
                if b == b'"' {
                    self.bytes.push(b'"');
                }
                self.bytes.push(b);
            }
            self.bytes.push(b'"');
        } else {
            self.bytes.extend_from_slice(field);
        }
    }

    /// Rows into a buffer already allocated (emptied).
    pub(crate) fn with_buffer(mut bytes: Vec<u8>, digits: Option<u8>) -> CsvSink {
        bytes.clear();
        CsvSink {
            bytes,
            numbers: Digits::new(digits),
            integers: itoa::Buffer::new(),
        }
    }

    /// A header line.
    pub(crate) fn header(names: impl IntoIterator<Item = impl AsRef<str>>) -> Vec<u8> {
        let mut s = CsvSink::new(4096, None);
        for n in names {
            s.escaped(n.as_ref().as_bytes());
            s.bytes.push(b',');
        }
        s.end_row();
        s.bytes
    }
}

impl Sink for CsvSink {
    fn input(&mut self, field: &[u8], plain: bool) {
        if plain {
            self.bytes.extend_from_slice(field);
        } else {
            match std::str::from_utf8(field) {
                Ok(_) => self.escaped(field),
                Err(_) => {
                    let lossy = String::from_utf8_lossy(field).into_owned();
                    self.escaped(lossy.as_bytes());
                }
            }
        }
        self.bytes.push(b',');
    }
    fn inputs(&mut self, csv: &[u8]) {
        self.bytes.extend_from_slice(csv);
        self.bytes.push(b',');
    }
    #[inline]
    fn line(&mut self, line: u64) {
        let s = self.integers.format(line);
        self.bytes.extend_from_slice(s.as_bytes());
        self.bytes.push(b',');
    }
    #[inline]
    fn number(&mut self, x: Option<f64>) {
        match x {
            Some(x) => self.numbers.write(x, b',', &mut self.bytes),
            None => self.bytes.push(b','),
        }
    }
    #[inline]
    fn text(&mut self, s: Option<&str>) {
        if let Some(s) = s {
            self.escaped(s.as_bytes());
        }
        self.bytes.push(b',');
    }
    /// Copied without the search for characters to quote.
    #[inline]
    fn word(&mut self, s: Option<&str>) {
        if let Some(s) = s {
            debug_assert!(!needs_quotes(s.as_bytes()), "{s}");
            self.bytes.extend_from_slice(s.as_bytes());
        }
        self.bytes.push(b',');
    }
    #[inline]
    fn blanks(&mut self, columns: &[ResultColumn]) {
        self.bytes.resize(self.bytes.len() + columns.len(), b',');
    }
    /// Every field is followed by a comma; the row's last becomes the line end.
    fn end_row(&mut self) {
        match self.bytes.last_mut() {
            Some(b @ b',') => *b = b'\n',
            _ => self.bytes.push(b'\n'),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn result_names_follow_the_json_keys() {
        let has_all = |names: &[String], wanted: &[&str]| {
            for want in wanted {
                assert!(names.iter().any(|n| n == want), "{want} not in {names:?}");
            }
        };
        let us: Vec<String> = result_columns(UnitSystem::Us).into_iter().map(|c| c.name).collect();
        has_all(
            &us,
            &[
                "input_line",
                "v1_delta_v_damage_mph",
                "v2_impact_speed_mph",
                "v1_crush_energy_ft_lb",
                "v1_crush_centroid_x_in",
                "v2_spin_rho_star",
                "v1_pdof_clock",
                "v1_pdof_result_deg",
                "v2_separation_speed_result_mph",
                "v1_separation_yaw_rate_result_deg_s",
                "v1_peak_force_lb",
                "closing_speed_mph",
                "restitution_damage",
                "separation_speed_at_centroid_site_mph",
                "equivalent_energy_ft_lb",
                "warnings",
                "error",
            ],
        );
        let metric: Vec<String> = result_columns(UnitSystem::Metric).into_iter().map(|c| c.name).collect();
        has_all(
            &metric,
            &[
                "v1_delta_v_damage_kmh",
                "v1_crush_energy_j",
                "v2_crush_force_n",
                "v1_mean_crush_m",
            ],
        );
        let unique: HashSet<&String> = us.iter().collect();
        assert_eq!(unique.len(), us.len());
        assert!(is_result_name("closing_speed_kmh"));
        assert!(!is_result_name("v1_weight_lb"));
        // No result column has an input column's name.
        for name in &us {
            let n = name.to_ascii_lowercase();
            if let Some(rest) = n.strip_prefix("v1_") {
                assert!(
                    crate::columns::QUANTITIES.iter().all(|q| q.names.iter().all(|b| {
                        q.class.units().iter().all(|u| rest != format!("{b}_{}", u.suffix)) && rest != *b
                    })),
                    "{name}"
                );
            }
        }
    }

    /// Each number column's place in [`vehicle_numbers`]' or
    /// [`case_numbers`]' array is that of its own quantity (its name is
    /// made from the quantity at that place; the names are unique).
    #[test]
    fn number_columns_know_their_place() {
        let k = LengthKind::Vehicle;
        for system in [UnitSystem::Us, UnitSystem::Metric] {
            let (mut vehicle, mut case) = (0, 0);
            for c in result_columns(system) {
                let want = match c.source {
                    Source::Vehicle(v) => {
                        vehicle += 1;
                        let f = VEHICLE.get(c.index).unwrap_or(&SEPARATION_FROM_MOMENTUM);
                        assert!(c.index < VEHICLE_NUMBERS, "{}", c.name);
                        name(&format!("v{}_", v + 1), f.group, f.key, system.symbol(f.dim, k))
                    }
                    Source::Case => {
                        case += 1;
                        let f = &CASE[c.index];
                        name("", f.group, f.key, system.symbol(f.dim, k))
                    }
                    _ => {
                        assert_eq!(c.index, 0, "{}", c.name);
                        continue;
                    }
                };
                assert_eq!(c.name, want);
            }
            assert_eq!((vehicle, case), (2 * VEHICLE_NUMBERS, CASE.len()));
        }
    }

    #[test]
    fn rounding_noise_is_written_as_zero() {
        assert_eq!(denoise(-2.27654e-15).to_bits(), 0f64.to_bits());
        assert_eq!(denoise(1.28041e-14).to_bits(), 0f64.to_bits());
        assert_eq!(denoise(1e-6).to_bits(), 1e-6f64.to_bits());
        assert_eq!(denoise(-0.25).to_bits(), (-0.25f64).to_bits());
        let mut d = Digits::new(Some(6));
        assert_eq!(d.format(denoise(-2.27654e-15)), b"0");
    }

    /// The texts written by [`Sink::word`] (no quote search) need none.
    #[test]
    fn words_need_no_quotes() {
        use PdofSource::*;
        let mut words: Vec<&str> = [Momentum, Estimated, EstimatedLimited, Normal, Crash3Adjusted]
            .into_iter()
            .map(pdof_source)
            .collect();
        words.extend([RunoutMethod::Slide, RunoutMethod::Spin, RunoutMethod::Skid].map(method));
        words.extend([flag(true), flag(false), ";"]);
        words.extend(Code::ALL.iter().map(|c| c.as_str()));
        for w in words {
            assert!(!w.is_empty() && !needs_quotes(w.as_bytes()), "{w:?}");
        }
        let mut s = CsvSink::new(64, None);
        s.word(Some("momentum"));
        s.word(None);
        s.text(Some("a,b"));
        s.end_row();
        assert_eq!(String::from_utf8(s.bytes).unwrap(), "momentum,,\"a,b\"\n");
    }

    #[test]
    fn csv_quoting() {
        let mut s = CsvSink::new(64, None);
        s.input(b"plain", true);
        s.input(b"a,b", false);
        s.input(b"say \"hi\"", false);
        s.number(Some(0.1));
        s.number(None);
        s.line(12);
        s.end_row();
        assert_eq!(
            String::from_utf8(s.bytes).unwrap(),
            "plain,\"a,b\",\"say \"\"hi\"\"\",0.1,,12\n"
        );
    }
}
