"""Two-vehicle collision reconstruction (Fonda's CRASH Revisited) from Python.

The engine of the ``crash`` program, with its rules, results and errors:

- :func:`run` — one case, the contract's JSON result (``crash run CASE --json``)
- :func:`compare` — both modes side by side (``crash compare CASE --json``)
- :func:`batch` — one case per row of a table, in parallel (``crash batch``)
- :func:`mc` — Monte Carlo over the uncertain inputs (``crash mc --json``)
- :func:`sensitivity` — derivatives and variance shares (``crash sensitivity --json``)
- :func:`refine` — adjust the uncertain inputs so the paired outputs agree (``crash refine``)
- :func:`stiffness` — the bundled NHTSA barrier tests of a vehicle (``crash stiffness --json``)

A *case* is the path of a ``.toml`` or ``.json`` case file (``str`` or
``os.PathLike``), the TOML text of one, or a ``dict`` in the case-file
schema (the same keys and unit strings: ``{"weight": "3300 lb"}`` or a bare
number in the case's units; ``"vehicle": [{...}, {...}]``). Results are in
the case's unit system. An invalid case raises :class:`CaseError` (a
``ValueError``) whose ``errors`` lists every broken rule.
"""

from __future__ import annotations

import json as _json
import os as _os
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

from . import _native
from ._native import CaseError

__all__ = [
    "CaseError",
    "run",
    "compare",
    "batch",
    "mc",
    "sensitivity",
    "refine",
    "stiffness",
    "template",
    "result_columns",
    "__version__",
]

__version__: str = _native.__version__

CaseLike = Union[str, "_os.PathLike[str]", Mapping[str, Any]]


def _source(case: CaseLike) -> Tuple[str, str]:
    """The case as (text or path, kind) for the native module."""
    if isinstance(case, Mapping):
        try:
            text = _json.dumps(case, allow_nan=False)
        except (TypeError, ValueError) as e:
            raise TypeError(f"the case dict cannot be written as JSON: {e}") from None
        return text, "json"
    if isinstance(case, _os.PathLike):
        return _os.fspath(case), "path"
    if isinstance(case, bytes):
        case = case.decode("utf-8")
    if isinstance(case, str):
        # Case text has a line break or a key = value; a path has neither.
        if "\n" in case or "=" in case:
            return case, "toml"
        return case, "path"
    raise TypeError(f"a case is a path, TOML text or a dict, not {type(case).__name__}")


def run(case: CaseLike, mode: Optional[str] = None) -> Dict[str, Any]:
    """Reconstruct one case: the contract's JSON result as Python objects.

    Exactly what ``crash run CASE --json [--mode MODE]`` prints, parsed:
    ``title``, ``mode``, ``units``, ``vehicles`` (two dicts), the closing
    speeds, ``equivalent_energy``, ``restitution``, ``pairs``, ``warnings``
    and the program's further keys (``docs/output.md``). Numbers are in the
    case's units (``result["units"]`` names them); ``None`` where the case
    does not allow the value (``warnings`` says why).

    :param case: a path, TOML text, or a dict in the case-file schema.
    :param mode: ``"revised"`` or ``"crash3"``; overrides the case's ``mode``.
    :raises CaseError: the case breaks a rule (nothing computed).
    """
    text, kind = _source(case)
    return _json.loads(_native.run(text, kind, mode))


def compare(case: CaseLike) -> Dict[str, Any]:
    """Both modes (revised and CRASH3) side by side, as ``crash compare CASE --json``."""
    text, kind = _source(case)
    return _json.loads(_native.compare(text, kind))


def mc(
    case: CaseLike,
    samples: int,
    seed: int = 1,
    outputs: Union[None, str, Sequence[str]] = None,
    *,
    threads: Optional[int] = None,
    inputs_only: bool = False,
) -> Dict[str, Any]:
    """Monte Carlo over the case's uncertain inputs, as ``crash mc CASE --samples N --seed S --json``.

    Each output's mean, sd, percentiles, histogram and the samples with no
    value. The same seed gives the same result whatever the thread count.

    :param samples: number of samples, at least 1.
    :param seed: seed of the random generator (the command's default, 1).
    :param outputs: ``None`` (the default outputs), ``"all"`` (every output)
        or names as in the JSON, e.g. ``["vehicle[1].impact_speed", "restitution.site"]``.
    :param threads: worker threads (default: one per core).
    :param inputs_only: the stated input uncertainties only (``--inputs-only``).
    :raises CaseError: an invalid case, or one with no uncertain input.
    :raises ValueError: ``samples`` < 1, an unknown output name.
    """
    text, kind = _source(case)
    if isinstance(samples, bool) or int(samples) != samples or samples < 1:
        raise ValueError(f"samples = {samples!r}: the number of samples must be at least 1")
    if isinstance(outputs, str):
        names = None if outputs == "all" else [n.strip() for n in outputs.split(",") if n.strip()]
        all_ = outputs == "all"
    else:
        names = None if outputs is None else [str(n) for n in outputs]
        all_ = False
    return _json.loads(
        _native.mc(text, kind, int(samples), int(seed), names, all_, threads, bool(inputs_only))
    )


def sensitivity(case: CaseLike) -> Dict[str, Any]:
    """Derivatives of every output with respect to every uncertain input, their
    variance shares and the range method's extremes (``crash sensitivity CASE --json``)."""
    text, kind = _source(case)
    return _json.loads(_native.sensitivity(text, kind))


def refine(case: CaseLike) -> Tuple[Dict[str, Any], str]:
    """Adjust the uncertain inputs within their uncertainty so that the paired
    outputs agree (``crash refine CASE --json -o OUT``).

    :returns: ``(report, refined_case_text)``: the report as ``crash refine
        --json`` prints it (``refined_case`` says whether the uncertainties were
        kept), and the case's own text (TOML, or JSON for a dict or a ``.json``
        file) with each uncertain value replaced by its refined value.
    """
    text, kind = _source(case)
    report, refined = _native.refine(text, kind)
    return _json.loads(report), refined


def stiffness(query: str, intercept: Optional[float] = None, limit: int = 10) -> Dict[str, Any]:
    """The bundled NHTSA barrier tests of a vehicle, as ``crash stiffness QUERY --json``.

    :param query: make, model and year (forgiving of case, spacing and small typos).
    :param intercept: V_o in mph assumed for every test (default 5).
    :param limit: list at most this many matching vehicles.
    :raises ValueError: nothing matches, or a bad intercept.
    """
    return _json.loads(_native.stiffness(str(query), intercept, int(limit)))


def template() -> str:
    """The commented template case (TOML) of ``crash example``."""
    return _native.template()


def result_columns(units: str = "us") -> List[str]:
    """The result columns of :func:`batch` in a unit system (``"us"`` or ``"metric"``), in order."""
    return list(_native.result_columns(units))


def _native_column(values: Any, np: Any, pd: Any) -> Any:
    """A column for the native module, without a copy where numpy allows it:
    numbers as a contiguous float64 array (NaN: blank); texts as an object
    array (str, numbers, None: blank), or as ``(codes, distinct values)``
    for pandas' categorical and string dtypes (code -1: blank)."""
    if pd is not None and isinstance(values, pd.Series):
        dtype = values.dtype
        if isinstance(dtype, pd.CategoricalDtype):
            codes = values.cat.codes.to_numpy()
            return (np.ascontiguousarray(codes, dtype=np.int64), list(dtype.categories))
        if dtype.kind in "fiub":
            return np.ascontiguousarray(values.to_numpy(dtype=np.float64, na_value=np.nan))
        if dtype == object:
            return values.to_numpy()
        codes, uniques = pd.factorize(values)
        return (np.ascontiguousarray(codes, dtype=np.int64), list(uniques))
    arr = np.asarray(values)
    if arr.dtype.kind in "fiub":
        return np.ascontiguousarray(arr, dtype=np.float64)
    return arr if arr.dtype == object else arr.astype(object)


def batch(
    table: Any,
    mode: Optional[str] = None,
    *,
    units: Optional[str] = None,
    threads: Optional[int] = None,
    digits: Optional[int] = None,
) -> Any:
    """One case per row, as ``crash batch``: every input column, then the results,
    ``warnings`` and ``error``, one row per input row, none lost.

    :param table: a pandas DataFrame, a dict of columns (name → sequence or
        numpy array, all of one length) or a pyarrow Table, with the batch
        column names of ``docs/batch.md`` (``v1_weight_lb``, ``v2_c3_in``,
        ``v1_face``, ``case_id``…). Blanks are NaN or None.
    :param mode: ``"revised"`` (default) or ``"crash3"`` for rows whose ``mode``
        column is blank (or that have none).
    :param units: unit system of the result columns, ``"us"`` or ``"metric"``
        (default: metric when every input column with a unit is metric).
    :param threads: threads computing (default: all cores).
    :param digits: significant digits of the result numbers, 1-15, as
        ``crash batch`` rounds its CSV (it writes 6: each result is then the
        double that text reads back as); ``None`` (default): every digit,
        the doubles of :func:`run`.
    :returns: a pandas DataFrame with the input's index when pandas is
        installed, else a dict of numpy arrays. Result numbers are float64
        (NaN where the JSON has null), ``input_line`` int64 (the row's line in
        a CSV with a header: position + 2), the texts (``warnings``,
        ``error``, ``v1_pdof_source``…) str, ``""`` when empty. A row that
        breaks a rule has blank results and its errors in ``error``, as
        ``crash batch`` writes them.
    :raises CaseError: the columns cannot be used (an unknown ``v1_`` column,
        a missing unit, a required column missing…), each problem in ``errors``.
    """
    import numpy as np

    try:
        import pandas as pd
    except ImportError:
        pd = None

    index = None
    if pd is not None and isinstance(table, pd.DataFrame):
        frame = table
        index = table.index
        names = [str(c) for c in frame.columns]
        columns = [frame.iloc[:, i] for i in range(frame.shape[1])]
        rows = len(frame)
    elif hasattr(table, "column_names") and hasattr(table, "column") and hasattr(table, "num_rows"):
        # A pyarrow Table.
        names = [str(c) for c in table.column_names]
        if pd is not None:
            frame = table.to_pandas()
            columns = [frame.iloc[:, i] for i in range(frame.shape[1])]
        else:
            columns = [table.column(i).to_numpy(zero_copy_only=False) for i in range(len(names))]
        rows = table.num_rows
    elif isinstance(table, Mapping):
        names = [str(c) for c in table.keys()]
        columns = [np.asarray(v) if not (pd is not None and isinstance(v, pd.Series)) else v for v in table.values()]
        lengths = {len(c) for c in columns}
        if len(lengths) > 1:
            raise ValueError(f"the columns have different lengths: {sorted(lengths)}")
        rows = lengths.pop() if lengths else 0
    else:
        raise TypeError(
            f"a table is a pandas DataFrame, a dict of columns or a pyarrow Table, not {type(table).__name__}"
        )

    # Columns the batch does not read (case_id, notes…) are not converted.
    read = _native.reads_columns(names)
    native = [_native_column(c, np, pd) if r else None for c, r in zip(columns, read)]
    results = _native.batch(names, native, rows, mode, units, threads, digits)
    out: Dict[str, Any] = {}
    for name, kind, data in results:
        if kind == "s":
            codes, values = data
            out[name] = np.array(values, dtype=object)[codes]
        else:
            out[name] = data
    if pd is not None:
        if index is None:
            inputs = pd.DataFrame({n: c for n, c in zip(names, columns)})
        else:
            inputs = table
        res = pd.DataFrame(out, index=inputs.index, copy=False)
        return pd.concat([inputs, res], axis=1)
    full: Dict[str, Any] = {n: np.asarray(c) for n, c in zip(names, columns)}
    full.update(out)
    return full
