//! A batch of rows held in memory, column by column: [`run_table`].
//!
//! The rows are the same as a file's (the same column names, rules,
//! results and messages: each row goes through the one row computation of
//! the file path, `Engine::compute`), but the fields come from slices of
//! doubles and of texts, and the results go into columns (doubles, the
//! line numbers, texts as codes into a list of distinct values) instead of
//! CSV text: no parsing of numbers, no formatting of results. Rows are
//! computed in parallel (rayon), each task writing its own range of the
//! result columns.

use std::collections::HashMap;
use std::time::Instant;

use crash_core::case::Mode;
use crash_core::units::UnitSystem;
use rayon::prelude::*;

use crate::columns::{self, CaseColumn, Class, Role};
use crate::error::Error;
use crate::num::{self, Digits};
use crate::output::{self, encode_results, Sink, Source};
use crate::row::{number_text, Field, NhtsaCache};
use crate::run::{thread_pool, Engine, Scratch, Stats, Summary};

/// Rows computed by one task of the thread pool.
const TASK_ROWS: usize = 1024;
/// Entries of a task's dictionary searched before a text is added again
/// (a repeat is harmless: the merge maps both to one code).
const DICTIONARY_SEARCH: usize = 64;

/// One input column held in memory, one value a row.
#[derive(Clone, Copy, Debug)]
pub enum Column<'a> {
    /// Numbers; NaN is a blank. In a text column (`v1_face`, `v1_class`,
    /// `mode`…) a number is read as its text (`4`, `2.5`).
    Numbers(&'a [f64]),
    /// Texts; `None` is a blank. In a number column a text is read as a
    /// file's field is (`"12.5"`; `"12,5"` is refused with a hint).
    Texts(&'a [Option<&'a str>]),
    /// Texts as codes into `values` (a dictionary, as pandas' categories
    /// and Arrow's dictionary arrays hold them); a negative code is a blank.
    Coded { codes: &'a [i64], values: &'a [&'a str] },
}

impl Column<'_> {
    /// Rows of the column.
    pub fn len(&self) -> usize {
        match self {
            Column::Numbers(v) => v.len(),
            Column::Texts(v) => v.len(),
            Column::Coded { codes, .. } => codes.len(),
        }
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// Options of [`run_table`]; the default is what `crash batch` does
/// without flags, with every digit of the results.
#[derive(Clone, Debug)]
pub struct TableOptions {
    /// Unit system of the result columns. `None`: metric when every input
    /// column with a unit is metric, else US.
    pub units: Option<UnitSystem>,
    /// Mode of the rows whose `mode` column is blank (or that have none).
    pub mode: Mode,
    /// Threads computing. `None`: all cores.
    pub threads: Option<usize>,
    /// Significant digits of the result numbers (1–15): each result is the
    /// double that `crash batch`'s CSV text of it reads back as. `None`:
    /// every digit.
    pub digits: Option<u8>,
}

impl Default for TableOptions {
    fn default() -> Self {
        TableOptions {
            units: None,
            mode: Mode::Revised,
            threads: None,
            digits: None,
        }
    }
}

/// A text result column: the distinct texts (`values[0]` is `""`, a blank)
/// and each row's code into them.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct TextColumn {
    pub codes: Vec<u32>,
    pub values: Vec<String>,
}

impl TextColumn {
    /// The text of a row (`""` past the end).
    pub fn get(&self, row: usize) -> &str {
        self.codes
            .get(row)
            .and_then(|&c| self.values.get(c as usize))
            .map_or("", String::as_str)
    }
}

/// The values of one result column, one a row.
#[derive(Clone, Debug, PartialEq)]
pub enum Values {
    /// Result numbers in the column's unit; NaN where the JSON has null.
    Numbers(Vec<f64>),
    /// `input_line`: the row's line in a CSV file with a header (row + 2).
    Integers(Vec<i64>),
    /// `v1_pdof_source`, `v1_spin_method`, `momentum_rejected`, `warnings`, `error`.
    Texts(TextColumn),
}

/// What [`run_table`] gives: the result columns (as `crash batch` writes
/// them after the input columns, in order) and the summary.
#[derive(Debug)]
pub struct TableResults {
    pub columns: Vec<(String, Values)>,
    pub summary: Summary,
}

/// How a column's field of a row is read.
enum Reader<'a> {
    /// Not read by the computation (carried through, or a title).
    Skip,
    Numbers(&'a [f64]),
    Texts(&'a [Option<&'a str>]),
    Coded(&'a [i64], &'a [&'a str]),
    /// Numbers of a text column, as their texts.
    Words(Vec<i64>, Vec<String>),
}

impl<'a> Reader<'a> {
    #[inline]
    fn field(&'a self, row: usize) -> Field<'a> {
        let code = |codes: &[i64]| usize::try_from(codes.get(row).copied().unwrap_or(-1)).ok();
        match self {
            Reader::Skip => Field::Bytes(b""),
            Reader::Numbers(v) => Field::Number(v.get(row).copied().unwrap_or(f64::NAN)),
            Reader::Texts(v) => Field::Bytes(v.get(row).copied().flatten().map_or(b"", str::as_bytes)),
            Reader::Coded(codes, values) => {
                Field::Bytes(code(codes).and_then(|c| values.get(c)).map_or(b"", |s| s.as_bytes()))
            }
            Reader::Words(codes, values) => {
                Field::Bytes(code(codes).and_then(|c| values.get(c)).map_or(b"", |s| s.as_bytes()))
            }
        }
    }
}

/// Numbers given for a text column, as a dictionary of their texts.
fn words_of(numbers: &[f64]) -> Reader<'static> {
    let mut index: HashMap<u64, i64> = HashMap::new();
    let mut values = Vec::new();
    let codes = numbers
        .iter()
        .map(|&x| {
            if x.is_nan() {
                return -1;
            }
            *index.entry(x.to_bits()).or_insert_with(|| {
                values.push(number_text(x));
                values.len() as i64 - 1
            })
        })
        .collect();
    Reader::Words(codes, values)
}

/// Where a result column goes: its kind and its index among the columns of that kind.
#[derive(Clone, Copy)]
enum Kind {
    Number(usize),
    Integer(usize),
    Text(usize),
}

/// One task's rows of the result columns.
struct Slices<'o> {
    numbers: Vec<&'o mut [f64]>,
    integers: Vec<&'o mut [i64]>,
    codes: Vec<&'o mut [u32]>,
}

/// Rows into the result columns of one task.
struct SliceSink<'o> {
    kinds: &'o [Kind],
    out: Slices<'o>,
    /// Per text column, this task's distinct texts (`[0]` is the blank).
    dictionaries: Vec<Vec<String>>,
    digits: Option<Digits>,
    row: usize,
    at: usize,
}

impl Sink for SliceSink<'_> {
    /// The input columns are the caller's: not repeated.
    fn input(&mut self, _field: &[u8], _plain: bool) {}
    fn inputs(&mut self, _csv: &[u8]) {}
    fn line(&mut self, line: u64) {
        if let Some(Kind::Integer(j)) = self.kinds.get(self.at) {
            if let Some(slot) = self.out.integers.get_mut(*j).and_then(|c| c.get_mut(self.row)) {
                *slot = i64::try_from(line).unwrap_or(i64::MAX);
            }
        }
        self.at += 1;
    }
    fn number(&mut self, x: Option<f64>) {
        if let Some(Kind::Number(j)) = self.kinds.get(self.at) {
            let value = match (x, &mut self.digits) {
                (None, _) => f64::NAN,
                (Some(x), None) => x,
                // The double of crash batch's text of it.
                (Some(x), Some(d)) => num::parse(d.format(x)).unwrap_or(x),
            };
            if let Some(slot) = self.out.numbers.get_mut(*j).and_then(|c| c.get_mut(self.row)) {
                *slot = value;
            }
        }
        self.at += 1;
    }
    fn text(&mut self, s: Option<&str>) {
        if let Some(Kind::Text(j)) = self.kinds.get(self.at) {
            let code = match (s, self.dictionaries.get_mut(*j)) {
                (Some(s), Some(dict)) if !s.is_empty() => {
                    let from = dict.len().saturating_sub(DICTIONARY_SEARCH).max(1);
                    match dict[from..].iter().position(|d| d == s) {
                        Some(k) => from + k,
                        None => {
                            dict.push(s.to_string());
                            dict.len() - 1
                        }
                    }
                }
                _ => 0,
            };
            if let Some(slot) = self.out.codes.get_mut(*j).and_then(|c| c.get_mut(self.row)) {
                *slot = u32::try_from(code).unwrap_or(0);
            }
        }
        self.at += 1;
    }
    fn end_row(&mut self) {
        self.row += 1;
        self.at = 0;
    }
}

/// The table's shape and options checked: its number of rows.
fn check_shape<N: AsRef<str>>(names: &[N], columns: &[Column<'_>], options: &TableOptions) -> Result<usize, Error> {
    if names.len() != columns.len() {
        return Err(Error::Options(format!(
            "{} names for {} columns: one name per column",
            names.len(),
            columns.len()
        )));
    }
    if matches!(options.digits, Some(d) if !(1..=15).contains(&d)) {
        return Err(Error::Options("significant digits must be 1 to 15".into()));
    }
    let rows = columns.first().map_or(0, Column::len);
    for (name, c) in names.iter().zip(columns) {
        if c.len() != rows {
            return Err(Error::Options(format!(
                "column '{}' has {} values where the first column has {rows}",
                name.as_ref(),
                c.len()
            )));
        }
    }
    Ok(rows)
}

/// How each column is read: skipped (carried by the caller), as numbers,
/// as texts or as codes into its values (checked against them).
fn readers_of<'a>(schema: &columns::Schema, columns: &[Column<'a>]) -> Result<Vec<Reader<'a>>, Error> {
    let mut readers = Vec::with_capacity(columns.len());
    for ((role, name), column) in schema.roles.iter().zip(&schema.names).zip(columns) {
        let text = match role {
            Role::Through | Role::Case(CaseColumn::Title) => {
                readers.push(Reader::Skip);
                continue;
            }
            Role::Case(CaseColumn::Mode) => true,
            Role::Value { class, .. } => *class == Class::Text,
        };
        readers.push(match *column {
            Column::Numbers(v) if text => words_of(v),
            Column::Numbers(v) => Reader::Numbers(v),
            Column::Texts(v) => Reader::Texts(v),
            Column::Coded { codes, values } => {
                if let Some(bad) = codes.iter().find(|&&c| c >= values.len() as i64) {
                    return Err(Error::Options(format!(
                        "column '{name}': code {bad} where the column has {} values",
                        values.len()
                    )));
                }
                Reader::Coded(codes, values)
            }
        });
    }

    Ok(readers)
}

/// A text column's distinct values (`values[0]` is "") and their codes.
type Dictionary = (Vec<String>, HashMap<String, u32>);

/// One dictionary per text column, in row order: the tasks' own
/// dictionaries merged and their codes rewritten to the merged ones.
fn merge_dictionaries(
    done: Vec<(Vec<Vec<String>>, Stats)>,
    codes: &mut [Vec<u32>],
    rows: usize,
) -> (Stats, Vec<Dictionary>) {
    let texts = codes.len();
    let mut stats = Stats::default();
    let mut merged: Vec<Dictionary> = (0..texts).map(|_| (vec![String::new()], HashMap::new())).collect();
    for (t, (dictionaries, task_stats)) in done.into_iter().enumerate() {
        stats.merge(task_stats);
        let range = t * TASK_ROWS..((t + 1) * TASK_ROWS).min(rows);
        for ((dict, (values, index)), column) in dictionaries.into_iter().zip(&mut merged).zip(codes.iter_mut()) {
            if dict.len() == 1 {
                continue; // every row blank: code 0 in both
            }
            let map: Vec<u32> = dict
                .into_iter()
                .enumerate()
                .map(|(k, text)| {
                    if k == 0 {
                        return 0;
                    }
                    *index.entry(text).or_insert_with_key(|text| {
                        values.push(text.clone());
                        values.len() as u32 - 1
                    })
                })
                .collect();
            if let Some(part) = column.get_mut(range.clone()) {
                for c in part {
                    *c = map.get(*c as usize).copied().unwrap_or(0);
                }
            }
        }
    }
    (stats, merged)
}

/// Reconstruct every row of a table held in memory: `columns[i]` is the
/// column named `names[i]` (the batch columns of `docs/batch.md`; any
/// other name is carried by the caller, not read), all of one length.
/// Gives the result columns of `crash batch` (after its input columns),
/// one value a row, none lost: a row that breaks a rule has blank
/// results and its errors in `error`, with the line it would have in a CSV
/// file with a header (row + 2).
///
/// Errors: the names cannot be used ([`Error::Header`], every problem),
/// columns of different lengths, a code outside its dictionary, options
/// out of range ([`Error::Options`]).
pub fn run_table<N: AsRef<str>>(
    names: &[N],
    columns: &[Column<'_>],
    options: &TableOptions,
) -> Result<TableResults, Error> {
    let started = Instant::now();
    let rows = check_shape(names, columns, options)?;
    let header: Vec<String> = names.iter().map(|n| n.as_ref().trim().to_string()).collect();
    let schema = columns::schema(header, options.units, output::is_result_name).map_err(|problems| Error::Header {
        path: "the table".into(),
        problems,
    })?;
    let readers = readers_of(&schema, columns)?;

    let results = output::result_columns(schema.system);
    let mut counts = (0, 0, 0);
    let kinds: Vec<Kind> = results
        .iter()
        .map(|c| {
            let (n, i, t) = &mut counts;
            let (kind, k) = match c.source {
                Source::Line => (Kind::Integer(*i), i),
                _ if c.source.is_number() => (Kind::Number(*n), n),
                _ => (Kind::Text(*t), t),
            };
            *k += 1;
            kind
        })
        .collect();
    // Zeroed memory is mapped lazily: the pages are touched by the tasks
    // that fill them, in parallel, not here.
    let mut numbers: Vec<Vec<f64>> = (0..counts.0).map(|_| vec![0.0; rows]).collect();
    let mut integers: Vec<Vec<i64>> = (0..counts.1).map(|_| vec![0; rows]).collect();
    let mut codes: Vec<Vec<u32>> = (0..counts.2).map(|_| vec![0; rows]).collect();
    let tasks = rows.div_ceil(TASK_ROWS);
    let slices = {
        let mut n: Vec<_> = numbers.iter_mut().map(|c| c.chunks_mut(TASK_ROWS)).collect();
        let mut i: Vec<_> = integers.iter_mut().map(|c| c.chunks_mut(TASK_ROWS)).collect();
        let mut t: Vec<_> = codes.iter_mut().map(|c| c.chunks_mut(TASK_ROWS)).collect();
        (0..tasks)
            .map(|_| Slices {
                numbers: n.iter_mut().map(|c| c.next().unwrap_or_default()).collect(),
                integers: i.iter_mut().map(|c| c.next().unwrap_or_default()).collect(),
                codes: t.iter_mut().map(|c| c.next().unwrap_or_default()).collect(),
            })
            .collect::<Vec<_>>()
    };

    let nhtsa = NhtsaCache::default();
    let engine = Engine::new(&schema, options.mode, &nhtsa, &results, None);
    let (pool, threads) = thread_pool(options.threads)?;
    let units = schema.system;
    let texts = counts.2;
    let compute = || {
        slices
            .into_par_iter()
            .enumerate()
            .map_init(
                || Scratch::new(units, 0),
                |s, (t, out)| {
                    let mut sink = SliceSink {
                        kinds: &kinds,
                        out,
                        dictionaries: vec![vec![String::new()]; texts],
                        digits: options.digits.map(|d| Digits::new(Some(d))),
                        row: 0,
                        at: 0,
                    };
                    let mut stats = Stats::default();
                    for r in t * TASK_ROWS..((t + 1) * TASK_ROWS).min(rows) {
                        let line = r as u64 + 2;
                        s.errors.clear();
                        let ok = engine.compute(line, |i| readers.get(i).map_or(Field::Bytes(b""), |c| c.field(r)), s);
                        let rec = ok.then_some(&s.rec);
                        encode_results(&mut sink, &results, line, &s.case, rec, &s.errors, &mut s.text);
                        stats.row(&s.errors, rec);
                    }
                    (sink.dictionaries, stats)
                },
            )
            .collect::<Vec<_>>()
    };
    let done = match &pool {
        Some(p) => p.install(compute),
        None => compute(),
    };

    let (stats, merged) = merge_dictionaries(done, &mut codes, rows);
    let mut numbers = numbers.into_iter();
    let mut integers = integers.into_iter();
    let mut texts = codes.into_iter().zip(merged);
    let columns = results
        .iter()
        .zip(&kinds)
        .map(|(c, kind)| {
            let values = match kind {
                Kind::Number(_) => Values::Numbers(numbers.next().unwrap_or_default()),
                Kind::Integer(_) => Values::Integers(integers.next().unwrap_or_default()),
                Kind::Text(_) => {
                    let (codes, (values, _)) = texts.next().unwrap_or_default();
                    Values::Texts(TextColumn { codes, values })
                }
            };
            (c.name.clone(), values)
        })
        .collect();
    Ok(TableResults {
        columns,
        summary: stats.summary("the table".into(), "memory".into(), units, threads, started),
    })
}
