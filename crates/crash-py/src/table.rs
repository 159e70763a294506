//! `batch`: a table of rows in the batch columns (`docs/batch.md`), one
//! case a row, through `crash_batch::run_table`, crash-batch's entry for
//! rows held in memory (the row computation of `crash batch` itself, so
//! the rules, results and errors are its own).
//!
//! Column-wise, without a copy where numpy allows it: a float64 column is
//! read in place, a text column comes as codes into its distinct values
//! (pandas' `factorize`) or as a list; the result numbers become numpy
//! arrays that own the vectors crash-batch filled. The interpreter's lock
//! is released while the rows are computed, on every core.

use crash_batch::{Column, TableOptions, Values};
use crash_core::case::Mode;
use crash_core::units::UnitSystem;
use numpy::{IntoPyArray, PyReadonlyArray1};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyList, PyString, PyTuple};
use rustc_hash::FxHashMap;

/// A text column as the module received it, owned until the batch is done.
struct Coded<'py> {
    /// Codes in place (pandas' factorize), or made here from a list.
    codes: CodesOf<'py>,
    values: Vec<String>,
}

enum CodesOf<'py> {
    Array(PyReadonlyArray1<'py, i64>),
    Owned(Vec<i64>),
}

/// One input column as received.
enum Given<'py> {
    Numbers(PyReadonlyArray1<'py, f64>),
    Texts(Coded<'py>),
    /// A column the batch does not read (`crash_batch::reads_column`).
    Unread,
}

/// A distinct text value: strings as they are, numbers as their shortest
/// text (integers without a fraction), None and NaN blank, anything else
/// its `str()`.
fn text_of(item: &Bound<'_, PyAny>) -> PyResult<String> {
    if item.is_none() {
        return Ok(String::new());
    }
    if let Ok(s) = item.cast::<PyString>() {
        return s.extract::<String>();
    }
    if let Ok(x) = item.extract::<i64>() {
        return Ok(itoa::Buffer::new().format(x).to_string());
    }
    if let Ok(x) = item.extract::<f64>() {
        return Ok(if x.is_nan() {
            String::new()
        } else if x.is_finite() && x.fract() == 0.0 && x.abs() < 1e15 {
            itoa::Buffer::new().format(x as i64).to_string()
        } else {
            ryu::Buffer::new().format(x).to_string()
        });
    }
    item.str()?.extract::<String>()
}

/// Texts as codes into their distinct values: each distinct object is
/// converted once (repeated texts are mostly the same objects; an object
/// stays alive while the column holds it, so its address is not reused).
fn coded<'py>(items: impl ExactSizeIterator<Item = Bound<'py, PyAny>>) -> PyResult<Coded<'py>> {
    let mut seen: FxHashMap<usize, i64> = FxHashMap::default();
    let mut values = Vec::new();
    let mut codes = Vec::with_capacity(items.len());
    for item in items {
        let key = item.as_ptr() as usize;
        let code = match seen.get(&key) {
            Some(&c) => c,
            None => {
                let text = text_of(&item)?;
                let c = if text.is_empty() {
                    -1
                } else {
                    values.push(text);
                    values.len() as i64 - 1
                };
                seen.insert(key, c);
                c
            }
        };
        codes.push(code);
    }
    Ok(Coded {
        codes: CodesOf::Owned(codes),
        values,
    })
}

/// A column: `None` (not read), a float64 array, an object array, `(codes,
/// values)` (int64 codes, -1 a blank), or a list of texts, numbers and None.
fn read_column<'py>(c: &Bound<'py, PyAny>) -> PyResult<Given<'py>> {
    if c.is_none() {
        return Ok(Given::Unread);
    }
    if let Ok(a) = c.extract::<PyReadonlyArray1<'py, f64>>() {
        return Ok(Given::Numbers(a));
    }
    if let Ok(a) = c.extract::<PyReadonlyArray1<'py, Py<PyAny>>>() {
        let py = c.py();
        let items = a.as_array();
        return Ok(Given::Texts(coded(items.iter().map(|o| o.bind(py).clone()))?));
    }
    if let Ok(t) = c.cast::<PyTuple>() {
        if t.len() == 2 {
            let codes = t.get_item(0)?.extract::<PyReadonlyArray1<'py, i64>>()?;
            let list = t.get_item(1)?;
            let values = list
                .try_iter()?
                .map(|v| text_of(&v?))
                .collect::<PyResult<Vec<String>>>()?;
            return Ok(Given::Texts(Coded {
                codes: CodesOf::Array(codes),
                values,
            }));
        }
    }
    let list = c.cast::<PyList>().map_err(|_| {
        PyValueError::new_err("a float64 array, an object array, a (codes, values) pair or a list of texts expected")
    })?;
    Ok(Given::Texts(coded(list.iter())?))
}

/// Which of the named columns a batch reads (`crash_batch::reads_column`):
/// the others need not be converted.
#[pyfunction]
pub(crate) fn reads_columns(names: Vec<String>) -> Vec<bool> {
    names.iter().map(|n| crash_batch::reads_column(n)).collect()
}

/// The batch of `crash batch` over columns: `names[i]` holds `columns[i]`
/// (see [`read_column`]). Returns `(name, kind, data)` per result column:
/// kind `"f"` (a float64 array, NaN where the result is null), `"i"` (an
/// int64 array) or `"s"` (`(codes, values)`: a uint32 array of codes into
/// a list of str, `values[0] == ""`).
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
    let mut given = Vec::with_capacity(columns.len());
    for (name, c) in names.iter().zip(&columns) {
        given.push(read_column(c).map_err(|e| PyValueError::new_err(format!("column {name:?}: {e}")))?);
    }
    let values: Vec<Vec<&str>> = given
        .iter()
        .map(|g| match g {
            Given::Texts(t) => t.values.iter().map(String::as_str).collect(),
            Given::Numbers(_) | Given::Unread => Vec::new(),
        })
        .collect();
    // What a column that is not read holds: blanks.
    let blanks = if given.iter().any(|g| matches!(g, Given::Unread)) {
        vec![f64::NAN; rows]
    } else {
        Vec::new()
    };
    let mut table = Vec::with_capacity(given.len());
    for ((name, g), values) in names.iter().zip(&given).zip(&values) {
        let column = match g {
            Given::Unread => Column::Numbers(&blanks),
            Given::Numbers(a) => Column::Numbers(
                a.as_slice()
                    .map_err(|e| PyValueError::new_err(format!("column {name:?}: {e} (pass a contiguous array)")))?,
            ),
            Given::Texts(t) => Column::Coded {
                codes: match &t.codes {
                    CodesOf::Array(a) => a
                        .as_slice()
                        .map_err(|e| PyValueError::new_err(format!("column {name:?}: {e}")))?,
                    CodesOf::Owned(v) => v,
                },
                values,
            },
        };
        if column.len() != rows {
            return Err(PyValueError::new_err(format!(
                "column {name:?} has {} values where the table has {rows} rows",
                column.len()
            )));
        }
        table.push(column);
    }
    let options = TableOptions {
        units,
        mode,
        threads,
        digits,
    };
    let result = py.detach(|| crate::guarded(|| crash_batch::run_table(&names, &table, &options)))?;
    let out = result.map_err(|e| match e {
        crash_batch::Error::Header { problems, .. } => crate::case_error(
            py,
            format!("the columns cannot be used:\n  {}", problems.join("\n  ")),
            problems.into_iter().map(crate::Broken::whole).collect(),
        ),
        e if e.is_invalid_input() => PyValueError::new_err(e.to_string()),
        e => PyRuntimeError::new_err(e.to_string()),
    })?;
    let mut list = Vec::with_capacity(out.columns.len());
    for (name, values) in out.columns {
        let (kind, data) = match values {
            // The arrays own the vectors: no copy.
            Values::Numbers(v) => ("f", v.into_pyarray(py).into_any()),
            Values::Integers(v) => ("i", v.into_pyarray(py).into_any()),
            Values::Texts(t) => {
                let codes = t.codes.into_pyarray(py).into_any();
                let values = PyList::new(py, t.values)?.into_any();
                ("s", PyTuple::new(py, [codes, values])?.into_any())
            }
        };
        list.push((name, kind, data));
    }
    Ok(list)
}
