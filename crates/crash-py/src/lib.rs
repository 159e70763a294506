//! Python bindings of `crash`: the extension module `crash_revisited._native`.
//!
//! Each function here does what the command of the same name does, with the
//! same library calls (`crates/crash-cli/src/commands/`), and returns the
//! same JSON text as `crash … --json` prints; the Python package
//! (`python/crash_revisited/__init__.py`) turns it into Python objects,
//! accepts a case as a path, TOML text or a dict, and a table as a pandas
//! DataFrame, a dict of columns or a pyarrow Table. Errors become Python
//! exceptions (`CaseError`, a `ValueError`, for every invalid case); a
//! panic is caught and raised as `RuntimeError`, never carried across.
//!
//! The work runs with the interpreter's lock released (`Python::detach`).

use std::panic::{catch_unwind, AssertUnwindSafe};

use crash_case::{CaseError as CaseFileError, Format};
use crash_core::case::{Case, Mode};
use crash_core::reconstruct::Reconstruction;
use crash_core::rules::Word;
use crash_core::units::UnitSystem;
use pyo3::exceptions::{PyFileNotFoundError, PyOSError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

mod table;

pyo3::create_exception!(
    crash_revisited,
    CaseError,
    PyValueError,
    "An invalid case (or batch header): nothing was computed. `errors` lists every broken rule as a dict with `path`, `value` and `rule`; the message is the command line's."
);

/// One broken rule for `CaseError.errors`.
struct Broken {
    path: String,
    value: String,
    rule: String,
}

impl Broken {
    fn whole(rule: impl Into<String>) -> Broken {
        Broken {
            path: String::new(),
            value: String::new(),
            rule: rule.into(),
        }
    }
}

/// A `CaseError` with its message and its list of broken rules.
fn case_error(py: Python<'_>, message: String, errors: Vec<Broken>) -> PyErr {
    let err = CaseError::new_err(message);
    let list = PyList::empty(py);
    for e in errors {
        let d = PyDict::new(py);
        let filled = d
            .set_item("path", e.path)
            .and_then(|_| d.set_item("value", e.value))
            .and_then(|_| d.set_item("rule", e.rule))
            .and_then(|_| list.append(d));
        if let Err(e) = filled {
            return e;
        }
    }
    if let Err(e) = err.value(py).setattr("errors", list) {
        return e;
    }
    err
}

/// Where a case comes from: the text of a case file, or a path.
enum Source {
    Text(String, Format),
    Path(String),
}

impl Source {
    fn new(source: String, kind: &str) -> PyResult<Source> {
        match kind {
            "toml" => Ok(Source::Text(source, Format::Toml)),
            "json" => Ok(Source::Text(source, Format::Json)),
            "path" => Ok(Source::Path(source)),
            other => Err(PyValueError::new_err(format!(
                "case kind {other:?}: expected toml, json or path"
            ))),
        }
    }

    /// The message prefix of the command line (`PATH: …`), none for text.
    fn prefix(&self) -> String {
        match self {
            Source::Path(p) => format!("{p}: "),
            Source::Text(..) => String::new(),
        }
    }
}

/// A parsed, validated case, with its text (for `refine`'s rewrite).
struct Loaded {
    case: Case,
    text: String,
    format: Format,
    prefix: String,
}

/// Read (a path) and validate a case as `crash run` does: `crash_case::parse_case`
/// on the file's text, the format from its extension.
fn load(py: Python<'_>, source: &Source) -> PyResult<Loaded> {
    let (text, format) = match source {
        Source::Text(t, f) => (t.clone(), *f),
        Source::Path(p) => {
            if p == "-" {
                return Err(PyValueError::new_err(
                    "'-' (standard input) is not a case here: give a path, the TOML text or a dict",
                ));
            }
            let text = std::fs::read_to_string(p).map_err(|e| {
                let msg = format!("{p}: cannot read: {e}");
                if e.kind() == std::io::ErrorKind::NotFound {
                    PyFileNotFoundError::new_err(msg)
                } else {
                    PyOSError::new_err(msg)
                }
            })?;
            (text, Format::from_path(std::path::Path::new(p)))
        }
    };
    let prefix = source.prefix();
    let case = py
        .detach(|| guarded(|| crash_case::parse_case(&text, format)))?
        .map_err(|e| file_error(py, &prefix, e))?;
    Ok(Loaded {
        case,
        text,
        format,
        prefix,
    })
}

/// A case file's error as a Python exception, with the command line's message.
fn file_error(py: Python<'_>, prefix: &str, e: CaseFileError) -> PyErr {
    let message = format!("{prefix}{e}");
    match e {
        CaseFileError::Io { .. } => PyOSError::new_err(message),
        CaseFileError::Syntax { .. } => case_error(py, message.clone(), vec![Broken::whole(e.to_string())]),
        CaseFileError::Invalid(list) => case_error(
            py,
            message,
            list.into_iter()
                .map(|f| Broken {
                    path: f.path,
                    value: f.value,
                    rule: f.rule,
                })
                .collect(),
        ),
    }
}

/// An uncertainty analysis's error: the case's fault is a `CaseError`, the
/// request's a `ValueError`, the rest a `RuntimeError`.
fn analysis_error(py: Python<'_>, prefix: &str, e: crash_mc::Error) -> PyErr {
    use crash_mc::Error as E;
    let message = format!("{prefix}{e}");
    match &e {
        E::NotInCase { path } => case_error(
            py,
            message,
            vec![Broken {
                path: path.clone(),
                value: String::new(),
                rule: "the case has no such input to vary".into(),
            }],
        ),
        E::BadDistribution { path, rule } => case_error(
            py,
            message,
            vec![Broken {
                path: path.clone(),
                value: String::new(),
                rule: rule.clone(),
            }],
        ),
        E::NoUncertainInputs | E::NoPairs => case_error(py, message, vec![Broken::whole(e.to_string())]),
        _ if e.is_invalid_input() => PyValueError::new_err(e.to_string()),
        _ => PyRuntimeError::new_err(message),
    }
}

/// Run `f`, a panic becoming a `RuntimeError` (a bug, reported as one).
fn guarded<T>(f: impl FnOnce() -> T) -> PyResult<T> {
    catch_unwind(AssertUnwindSafe(f)).map_err(|p| {
        let what = p
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| p.downcast_ref::<String>().cloned())
            .unwrap_or_default();
        PyRuntimeError::new_err(format!("internal error in crash (a bug, please report it): {what}"))
    })
}

fn word<T: Word>(what: &str, value: Option<&str>) -> PyResult<Option<T>> {
    match value {
        None => Ok(None),
        Some(v) => T::from_word(&v.trim().to_ascii_lowercase())
            .map(Some)
            .ok_or_else(|| PyValueError::new_err(format!("{what} = {v:?}: expected one of {}", T::words().join(", ")))),
    }
}

fn json_text(value: &serde_json::Value) -> PyResult<String> {
    serde_json::to_string(value).map_err(|e| PyRuntimeError::new_err(e.to_string()))
}

/// One reconstruction with its pair check, as `crash run --json` makes it
/// (crash-mc's `reconstruct_judged`, the command's own, without drivers).
fn judged(case: &Case) -> Reconstruction {
    crash_mc::agreement::reconstruct_judged(case, false).0
}

/// `crash run CASE --json [--mode M]`: the contract's JSON result, as text.
#[pyfunction]
#[pyo3(signature = (source, kind, mode=None))]
fn run(py: Python<'_>, source: String, kind: &str, mode: Option<&str>) -> PyResult<String> {
    let mode = word::<Mode>("mode", mode)?;
    let mut loaded = load(py, &Source::new(source, kind)?)?;
    if let Some(m) = mode {
        loaded.case.mode = m;
    }
    // As `crash run --json`: with the simulation pairs of the case's scenes.
    let value = py.detach(|| {
        guarded(|| {
            let scenes =
                crash_case::parse_case_with_scenes(&loaded.text, loaded.format).map_or([None, None], |(_, s)| s);
            crash_report::json::result_surveyed(&loaded.case, &judged(&loaded.case), &scenes)
        })
    })?;
    json_text(&value)
}

/// `crash compare CASE --json`: both modes side by side.
#[pyfunction]
fn compare(py: Python<'_>, source: String, kind: &str) -> PyResult<String> {
    let loaded = load(py, &Source::new(source, kind)?)?;
    let value = py.detach(|| {
        guarded(|| {
            let case = &loaded.case;
            let (mut rev, mut c3) = (case.clone(), case.clone());
            rev.mode = Mode::Revised;
            c3.mode = Mode::Crash3;
            crash_report::compare::json(case, &judged(&rev), &judged(&c3))
        })
    })?;
    json_text(&value)
}

/// `crash mc CASE --samples N --seed S --json [--outputs …|--all] [--threads T] [--inputs-only]`.
#[pyfunction]
#[pyo3(signature = (source, kind, samples, seed=1, outputs=None, all=false, threads=None, inputs_only=false))]
#[allow(clippy::too_many_arguments)]
fn mc(
    py: Python<'_>,
    source: String,
    kind: &str,
    samples: u64,
    seed: u64,
    outputs: Option<Vec<String>>,
    all: bool,
    threads: Option<usize>,
    inputs_only: bool,
) -> PyResult<String> {
    let loaded = load(py, &Source::new(source, kind)?)?;
    let options = crash_mc::McOptions {
        samples,
        seed,
        threads,
        model_error: !inputs_only,
        outputs: match (outputs, all) {
            (_, true) => crash_mc::outputs::Selection::All,
            (Some(names), false) => crash_mc::outputs::Selection::Named(names),
            (None, false) => crash_mc::outputs::Selection::Default,
        },
    };
    let result = py.detach(|| guarded(|| crash_mc::run(&loaded.case, &options)))?;
    let mc = result.map_err(|e| analysis_error(py, &loaded.prefix, e))?;
    json_text(&serde_json::to_value(&mc).map_err(|e| PyRuntimeError::new_err(e.to_string()))?)
}

/// `crash sensitivity CASE --json`.
#[pyfunction]
fn sensitivity(py: Python<'_>, source: String, kind: &str) -> PyResult<String> {
    let loaded = load(py, &Source::new(source, kind)?)?;
    let result = py.detach(|| guarded(|| crash_mc::sensitivity(&loaded.case)))?;
    let sens = result.map_err(|e| analysis_error(py, &loaded.prefix, e))?;
    json_text(&serde_json::to_value(&sens).map_err(|e| PyRuntimeError::new_err(e.to_string()))?)
}

/// `crash refine CASE --json -o OUT`: the report (JSON text, with
/// `refined_case` as the command adds it, without a path) and the refined
/// case's text (the case's own text with each uncertain value replaced).
#[pyfunction]
fn refine(py: Python<'_>, source: String, kind: &str) -> PyResult<(String, String)> {
    let loaded = load(py, &Source::new(source, kind)?)?;
    let result = py.detach(|| {
        guarded(|| {
            // With the case's surveyed scenes, as `crash refine`.
            let scenes =
                crash_case::parse_case_with_scenes(&loaded.text, loaded.format).map_or([None, None], |(_, s)| s);
            crash_mc::refine_surveyed(&loaded.case, &scenes).map(|r| {
                let rewritten = crash_mc::rewrite::refined_text(&loaded.text, loaded.format, &loaded.case, &r);
                (r, rewritten)
            })
        })
    })?;
    let (refinement, rewritten) = result.map_err(|e| analysis_error(py, &loaded.prefix, e))?;
    let rewritten = rewritten.map_err(|e| PyRuntimeError::new_err(format!("cannot write the refined case: {e}")))?;
    let mut value = serde_json::to_value(&refinement).map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
    if let Some(obj) = value.as_object_mut() {
        obj.insert(
            "refined_case".into(),
            serde_json::json!({"path": null, "kept_uncertainty": rewritten.kept_uncertainty, "notes": rewritten.notes}),
        );
    }
    Ok((json_text(&value)?, rewritten.text))
}

/// `crash stiffness QUERY --json [--intercept MPH] [--limit N]`.
#[pyfunction]
#[pyo3(signature = (query, intercept=None, limit=10))]
fn stiffness(py: Python<'_>, query: &str, intercept: Option<f64>, limit: usize) -> PyResult<String> {
    if let Some(v) = intercept.filter(|v| !(v.is_finite() && *v >= 0.0)) {
        return Err(PyValueError::new_err(format!(
            "intercept = {v}: V_o is a speed ≥ 0 mph"
        )));
    }
    let opts = crash_stiffness::report::ReportOptions {
        intercept: intercept.unwrap_or(5.0) * crash_core::units::MPH,
        limit,
        json: true,
        ..Default::default()
    };
    let value = py
        .detach(|| guarded(|| crash_stiffness::report::stiffness_json(query, &opts)))?
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    json_text(&value)
}

/// The commented template case of `crash example`.
#[pyfunction]
fn template() -> &'static str {
    crash_case::TEMPLATE
}

/// The result column names of a batch in a unit system (`crash_batch::result_column_names`).
#[pyfunction]
fn result_columns(units: &str) -> PyResult<Vec<String>> {
    let units = word::<UnitSystem>("units", Some(units))?.unwrap_or(UnitSystem::Us);
    Ok(crash_batch::result_column_names(units))
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("CaseError", m.py().get_type::<CaseError>())?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(compare, m)?)?;
    m.add_function(wrap_pyfunction!(mc, m)?)?;
    m.add_function(wrap_pyfunction!(sensitivity, m)?)?;
    m.add_function(wrap_pyfunction!(refine, m)?)?;
    m.add_function(wrap_pyfunction!(stiffness, m)?)?;
    m.add_function(wrap_pyfunction!(template, m)?)?;
    m.add_function(wrap_pyfunction!(result_columns, m)?)?;
    m.add_function(wrap_pyfunction!(table::batch, m)?)?;
    m.add_function(wrap_pyfunction!(table::reads_columns, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
