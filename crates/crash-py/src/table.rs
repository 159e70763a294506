//! `batch`: a table of rows in the batch columns (`docs/batch.md`), one
//! case a row, through `crash_batch::run_batch`, the library call of
//! `crash batch`, so that the rules, the results and the errors are its own.
//!
//! `run_batch` reads and writes files (it is crash-batch's only public
//! entry to its rows), so the columns go through one: the input columns
//! are written as CSV (numbers in the shortest text that reads back to the
//! same double, integers without a fraction, as a CSV file would hold
//! them) to a private temporary directory (in memory, `/dev/shm`, where
//! there is one), the batch runs there with every digit of its results
//! (`digits: None`, unless fewer are asked for), and its result columns are read back into arrays.
//! Writing and reading are split across the cores; the interpreter's lock
//! is released throughout. When crash-batch offers rows from memory, only
//! [`compute`] changes.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use crash_batch::{BatchOptions, InputFormat, OutputFormat, Progress};
use crash_core::case::Mode;
use crash_core::units::UnitSystem;
use pyo3::exceptions::{PyOSError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyList, PyString};
use rayon::prelude::*;

/// One input column.
enum Column {
    /// Numbers; NaN is a blank.
    Num(Vec<f64>),
    /// Text; `None` is a blank.
    Text(Vec<Option<String>>),
}

/// One result column.
enum Out {
    Num(Vec<f64>),
    Line(Vec<i64>),
    Text(Vec<String>),
}

/// Result columns holding text (the rest hold numbers, `input_line` an integer).
fn is_text(name: &str) -> bool {
    name == "warnings"
        || name == "error"
        || name == "momentum_rejected"
        || name.ends_with("_pdof_source")
        || name.ends_with("_spin_method")
}

/// Rows a task writes or reads at a time.
const TASK_ROWS: usize = 4096;

/// The batch of `crash batch` over columns: `names[i]` holds `columns[i]`,
/// each either a `bytes` of native float64 (NaN: blank) or a list of `str`,
/// numbers or `None` (blank). Returns `(name, kind, data)` per result
/// column: kind `"f"` (bytes of float64, NaN where the result is null),
/// `"i"` (bytes of int64) or `"s"` (a list of str).
#[pyfunction]
#[pyo3(signature = (names, columns, rows, mode=None, units=None, threads=None, digits=None))]
#[allow(clippy::type_complexity, clippy::too_many_arguments)]
pub(crate) fn batch<'py>(
    py: Python<'py>,
    names: Vec<String>,
    columns: Vec<Bound<'py, PyAny>>,
    rows: usize,
    mode: Option<&str>,
    units: Option<&str>,
    threads: Option<usize>,
    digits: Option<u8>,
) -> PyResult<Vec<(String, &'static str, Bound<'py, PyAny>)>> {
    if names.len() != columns.len() {
        return Err(PyValueError::new_err("one name per column"));
    }
    if names.is_empty() {
        return Err(crate::case_error(
            py,
            "the columns cannot be used:\n  no columns".into(),
            vec![crate::Broken::whole("no columns")],
        ));
    }
    let mode = crate::word::<Mode>("mode", mode)?.unwrap_or(Mode::Revised);
    let units = crate::word::<UnitSystem>("units", units)?;
    if threads == Some(0) {
        return Err(PyValueError::new_err("threads must be at least 1"));
    }
    if let Some(d) = digits.filter(|d| !(1..=15).contains(d)) {
        return Err(PyValueError::new_err(format!(
            "digits = {d}: 1 to 15, or None for every digit"
        )));
    }
    let mut cols = Vec::with_capacity(columns.len());
    for (name, c) in names.iter().zip(&columns) {
        let col = read_column(c).map_err(|e| PyValueError::new_err(format!("column {name:?}: {e}")))?;
        let len = match &col {
            Column::Num(v) => v.len(),
            Column::Text(v) => v.len(),
        };
        if len != rows {
            return Err(PyValueError::new_err(format!(
                "column {name:?} has {len} values where the table has {rows} rows"
            )));
        }
        cols.push(col);
    }
    let options = BatchOptions {
        input_format: Some(InputFormat::Csv),
        output_format: Some(OutputFormat::Csv),
        units,
        mode,
        delimiter: Some(b','),
        threads,
        digits,
        progress: Progress::Never,
        ..Default::default()
    };
    let result = py.detach(|| crate::guarded(|| compute(&names, &cols, rows, &options)))?;
    drop(cols);
    let out = result.map_err(|e| match e {
        Failure::Invalid(problems) => crate::case_error(
            py,
            format!("the columns cannot be used:\n  {}", problems.join("\n  ")),
            problems.into_iter().map(crate::Broken::whole).collect(),
        ),
        Failure::Io(msg) => PyOSError::new_err(msg),
        Failure::Other(msg) => PyRuntimeError::new_err(msg),
    })?;
    let mut list = Vec::with_capacity(out.len());
    for (name, col) in out {
        let (kind, data) = match col {
            Out::Num(v) => ("f", f64_bytes(py, &v)?),
            Out::Line(v) => ("i", i64_bytes(py, &v)?),
            Out::Text(v) => ("s", text_list(py, &v)?),
        };
        list.push((name, kind, data));
    }
    Ok(list)
}

fn read_column(c: &Bound<'_, PyAny>) -> PyResult<Column> {
    if let Ok(b) = c.cast::<PyBytes>() {
        let bytes = b.as_bytes();
        if bytes.len() % 8 != 0 {
            return Err(PyValueError::new_err("bytes of float64 expected"));
        }
        return Ok(Column::Num(
            bytes
                .chunks_exact(8)
                .map(|c| f64::from_ne_bytes([c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]]))
                .collect(),
        ));
    }
    let list = c.cast::<PyList>()?;
    let mut out = Vec::with_capacity(list.len());
    for item in list.iter() {
        out.push(if item.is_none() {
            None
        } else if let Ok(s) = item.cast::<PyString>() {
            Some(s.extract::<String>()?)
        } else if let Ok(x) = item.extract::<i64>() {
            Some(itoa::Buffer::new().format(x).to_string())
        } else if let Ok(x) = item.extract::<f64>() {
            (!x.is_nan()).then(|| number_text(x))
        } else {
            Some(item.str()?.extract::<String>()?)
        });
    }
    Ok(Column::Text(out))
}

fn f64_bytes<'py>(py: Python<'py>, v: &[f64]) -> PyResult<Bound<'py, PyAny>> {
    Ok(PyBytes::new_with(py, v.len() * 8, |buf| {
        for (dst, x) in buf.chunks_exact_mut(8).zip(v) {
            dst.copy_from_slice(&x.to_ne_bytes());
        }
        Ok(())
    })?
    .into_any())
}

fn i64_bytes<'py>(py: Python<'py>, v: &[i64]) -> PyResult<Bound<'py, PyAny>> {
    Ok(PyBytes::new_with(py, v.len() * 8, |buf| {
        for (dst, x) in buf.chunks_exact_mut(8).zip(v) {
            dst.copy_from_slice(&x.to_ne_bytes());
        }
        Ok(())
    })?
    .into_any())
}

/// A list of str, each distinct text made once (most are blank or a few codes).
fn text_list<'py>(py: Python<'py>, v: &[String]) -> PyResult<Bound<'py, PyAny>> {
    let mut made: std::collections::HashMap<&str, Bound<'py, PyString>> = std::collections::HashMap::new();
    let mut items = Vec::with_capacity(v.len());
    for s in v {
        let item = made.entry(s.as_str()).or_insert_with(|| PyString::new(py, s)).clone();
        items.push(item);
    }
    Ok(PyList::new(py, items)?.into_any())
}

/// Why a batch could not run.
enum Failure {
    /// The columns cannot be used (crash-batch's header problems).
    Invalid(Vec<String>),
    Io(String),
    Other(String),
}

/// A private temporary directory, removed when dropped.
struct TempDir(PathBuf);

impl TempDir {
    fn new() -> std::io::Result<TempDir> {
        static COUNT: AtomicU64 = AtomicU64::new(0);
        let shm = Path::new("/dev/shm");
        let base = if shm.is_dir() {
            shm.to_path_buf()
        } else {
            std::env::temp_dir()
        };
        let nanos = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_nanos());
        let dir = base.join(format!(
            "crash-py-{}-{nanos}-{}",
            std::process::id(),
            COUNT.fetch_add(1, Ordering::Relaxed)
        ));
        std::fs::create_dir(&dir)?;
        Ok(TempDir(dir))
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// The batch itself: the columns as CSV, `crash_batch::run_batch`, the
/// result columns read back.
fn compute(
    names: &[String],
    cols: &[Column],
    rows: usize,
    options: &BatchOptions,
) -> Result<Vec<(String, Out)>, Failure> {
    let dir = TempDir::new().map_err(|e| Failure::Io(format!("cannot make a temporary directory: {e}")))?;
    let input = dir.0.join("rows.csv");
    let output = dir.0.join("results.csv");
    // CRASH_PY_TIMING=1: the time of each step on standard error.
    let timing = std::env::var_os("CRASH_PY_TIMING").is_some();
    let start = std::time::Instant::now();
    let step = |what: &str| {
        if timing {
            eprintln!(
                "crash_revisited.batch: {what} at {:.3} s",
                start.elapsed().as_secs_f64()
            );
        }
    };
    write_input(&input, names, cols, rows).map_err(|e| Failure::Io(format!("cannot write the rows: {e}")))?;
    step("rows written");
    let run = crash_batch::run_batch(&input, &output, options);
    step("crash_batch::run_batch done");
    if let Err(e) = run {
        return Err(match e {
            crash_batch::Error::Header { problems, .. } => Failure::Invalid(problems),
            crash_batch::Error::Empty { .. } => Failure::Invalid(vec!["no columns".into()]),
            e if e.is_invalid_input() => Failure::Invalid(vec![e.to_string()]),
            crash_batch::Error::Read { source, .. } | crash_batch::Error::Write { source, .. } => {
                Failure::Io(source.to_string())
            }
            e => Failure::Other(e.to_string()),
        });
    }
    let _ = std::fs::remove_file(&input);
    let data = std::fs::read(&output).map_err(|e| Failure::Io(format!("cannot read the results: {e}")))?;
    let _ = std::fs::remove_file(&output);
    let out = read_output(&data, names.len(), rows).map_err(Failure::Other);
    step("results read");
    out
}

/// A number as a CSV file would hold it: integers without a fraction, the
/// rest in the shortest text that reads back to the same double.
fn number_text(x: f64) -> String {
    let mut s = String::new();
    push_number(&mut s, x);
    s
}

fn push_number(out: &mut String, x: f64) {
    if x.is_finite() && x.fract() == 0.0 && x.abs() < 1e15 {
        out.push_str(itoa::Buffer::new().format(x as i64));
    } else {
        out.push_str(ryu::Buffer::new().format(x));
    }
}

fn push_text(out: &mut String, s: &str) {
    if s.contains([',', '"', '\n', '\r']) {
        out.push('"');
        out.push_str(&s.replace('"', "\"\""));
        out.push('"');
    } else {
        out.push_str(s);
    }
}

fn write_input(path: &Path, names: &[String], cols: &[Column], rows: usize) -> std::io::Result<()> {
    let mut file = std::io::BufWriter::with_capacity(1 << 20, std::fs::File::create(path)?);
    let mut header = String::new();
    for (i, n) in names.iter().enumerate() {
        if i > 0 {
            header.push(',');
        }
        push_text(&mut header, n);
    }
    header.push('\n');
    file.write_all(header.as_bytes())?;
    let tasks = rows.div_ceil(TASK_ROWS);
    // A few tasks' text at a time, in order.
    let step = rayon::current_num_threads().max(1) * 4;
    for first in (0..tasks).step_by(step) {
        let parts: Vec<String> = (first..(first + step).min(tasks))
            .into_par_iter()
            .map(|t| {
                let mut out = String::with_capacity(TASK_ROWS * cols.len() * 6);
                for r in t * TASK_ROWS..((t + 1) * TASK_ROWS).min(rows) {
                    for (i, c) in cols.iter().enumerate() {
                        if i > 0 {
                            out.push(',');
                        }
                        match c {
                            Column::Num(v) if !v[r].is_nan() => push_number(&mut out, v[r]),
                            Column::Text(v) => {
                                if let Some(s) = &v[r] {
                                    push_text(&mut out, s)
                                }
                            }
                            Column::Num(_) => {}
                        }
                    }
                    out.push('\n');
                }
                out
            })
            .collect();
        for p in parts {
            file.write_all(p.as_bytes())?;
        }
    }
    file.flush()
}

/// The result columns of `crash batch`'s output (after `inputs` input columns).
fn read_output(data: &[u8], inputs: usize, rows: usize) -> Result<Vec<(String, Out)>, String> {
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .from_reader(data);
    let mut header = csv::StringRecord::new();
    if !reader.read_record(&mut header).map_err(|e| e.to_string())? {
        return Err("the batch wrote no header".into());
    }
    let start = reader.position().byte() as usize;
    let names: Vec<String> = header.iter().skip(inputs).map(str::to_string).collect();
    let body = &data[start.min(data.len())..];
    let bounds = record_bounds(body, rayon::current_num_threads().max(1) * 8);
    let parts: Vec<Result<Vec<Out>, String>> = bounds
        .par_windows(2)
        .map(|w| read_part(&body[w[0]..w[1]], inputs, &names))
        .collect();
    let mut out: Vec<Out> = names
        .iter()
        .map(|n| match n.as_str() {
            "input_line" => Out::Line(Vec::with_capacity(rows)),
            n if is_text(n) => Out::Text(Vec::with_capacity(rows)),
            _ => Out::Num(Vec::with_capacity(rows)),
        })
        .collect();
    for part in parts {
        for (all, p) in out.iter_mut().zip(part?) {
            match (all, p) {
                (Out::Num(a), Out::Num(p)) => a.extend(p),
                (Out::Line(a), Out::Line(p)) => a.extend(p),
                (Out::Text(a), Out::Text(mut p)) => a.append(&mut p),
                _ => return Err("mismatched column kinds".into()),
            }
        }
    }
    let got = match out.first() {
        Some(Out::Line(v)) => v.len(),
        _ => return Err("the batch's output has no input_line column".into()),
    };
    if got != rows {
        return Err(format!("the batch wrote {got} rows of {rows}"));
    }
    Ok(names.into_iter().zip(out).collect())
}

/// Byte offsets in `body` where records start, about `parts` pieces: a
/// line break outside quotes (the quote count's parity says which).
fn record_bounds(body: &[u8], parts: usize) -> Vec<usize> {
    let size = body.len().div_ceil(parts).max(1 << 16);
    let starts: Vec<usize> = (0..body.len()).step_by(size).collect();
    let quotes: Vec<usize> = starts
        .par_iter()
        .map(|&s| memchr::memchr_iter(b'"', &body[s..(s + size).min(body.len())]).count())
        .collect();
    let mut bounds = vec![0];
    let mut odd = false;
    for (k, &s) in starts.iter().enumerate() {
        if k > 0 {
            // The first line break outside quotes at or after s.
            let mut quoted = odd;
            let mut at = None;
            for i in memchr::memchr2_iter(b'"', b'\n', &body[s..]) {
                if body[s + i] == b'"' {
                    quoted = !quoted;
                } else if !quoted {
                    at = Some(s + i + 1);
                    break;
                }
            }
            let b = at.unwrap_or(body.len());
            if b > *bounds.last().unwrap_or(&0) {
                bounds.push(b);
            }
        }
        odd ^= quotes[k] % 2 == 1;
    }
    if *bounds.last().unwrap_or(&0) < body.len() {
        bounds.push(body.len());
    }
    bounds
}

fn read_part(part: &[u8], inputs: usize, names: &[String]) -> Result<Vec<Out>, String> {
    let mut out: Vec<Out> = names
        .iter()
        .map(|n| match n.as_str() {
            "input_line" => Out::Line(Vec::new()),
            n if is_text(n) => Out::Text(Vec::new()),
            _ => Out::Num(Vec::new()),
        })
        .collect();
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .from_reader(part);
    let mut record = csv::ByteRecord::new();
    while reader.read_byte_record(&mut record).map_err(|e| e.to_string())? {
        for (j, o) in out.iter_mut().enumerate() {
            let field = record.get(inputs + j).unwrap_or(b"");
            match o {
                Out::Num(v) => v.push(if field.is_empty() {
                    f64::NAN
                } else {
                    std::str::from_utf8(field)
                        .ok()
                        .and_then(|t| t.parse().ok())
                        .ok_or_else(|| format!("{}: not a number: {}", names[j], String::from_utf8_lossy(field)))?
                }),
                Out::Line(v) => v.push(
                    std::str::from_utf8(field)
                        .ok()
                        .and_then(|t| t.parse().ok())
                        .ok_or_else(|| format!("input_line: not a number: {}", String::from_utf8_lossy(field)))?,
                ),
                Out::Text(v) => v.push(if field.is_empty() {
                    String::new()
                } else {
                    String::from_utf8_lossy(field).into_owned()
                }),
            }
        }
    }
    Ok(out)
}
