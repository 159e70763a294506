"""Type stubs of crash_revisited: two-vehicle collision reconstruction (CRASH Revisited).

Units: every number of a result is in the case's unit system, named by
``result["units"]`` (US: mph, in, ft, ft·lb, lb, deg, deg/s; metric: km/h, m,
m, J, N, deg, deg/s). Batch result columns carry their unit in their name.
"""

import os
from typing import Any, Dict, List, Literal, Mapping, Optional, Sequence, Tuple, TypedDict, Union

__version__: str

#: A case: the path of a .toml/.json case file, its TOML text, or a dict in
#: the case-file schema (``{"units": "us", "vehicle": [{"weight": "3300 lb", ...}, {...}]}``).
CaseLike = Union[str, os.PathLike[str], Mapping[str, Any]]
Mode = Literal["revised", "crash3"]
Units = Literal["us", "metric"]

class FieldError(TypedDict):
    """One broken rule: ``path`` like ``vehicle[2].damage.crush[3]`` (empty
    for the whole case), ``value`` as written (empty when missing), ``rule``."""

    path: str
    value: str
    rule: str

class CaseError(ValueError):
    """An invalid case (or batch columns): nothing was computed. The message
    is the command line's (``crash run`` prints it after ``error: ``, exit 2)."""

    errors: List[FieldError]

def run(case: CaseLike, mode: Optional[Mode] = None) -> Dict[str, Any]:
    """The contract's JSON result of one case, as ``crash run CASE --json [--mode MODE]``."""

def compare(case: CaseLike) -> Dict[str, Any]:
    """Both modes side by side, as ``crash compare CASE --json``."""

def mc(
    case: CaseLike,
    samples: int,
    seed: int = 1,
    outputs: Union[None, Literal["all"], str, Sequence[str]] = None,
    *,
    threads: Optional[int] = None,
    inputs_only: bool = False,
) -> Dict[str, Any]:
    """Monte Carlo over the uncertain inputs, as ``crash mc CASE --samples N --seed S --json``."""

def sensitivity(case: CaseLike) -> Dict[str, Any]:
    """Derivatives, variance shares and range extremes, as ``crash sensitivity CASE --json``."""

def refine(case: CaseLike) -> Tuple[Dict[str, Any], str]:
    """(report as ``crash refine CASE --json``, the refined case's text)."""

def stiffness(query: str, intercept: Optional[float] = None, limit: int = 10) -> Dict[str, Any]:
    """The NHTSA barrier tests of a vehicle, as ``crash stiffness QUERY --json``; intercept V_o in mph."""

def template() -> str:
    """The commented template case (TOML) of ``crash example``."""

def result_columns(units: Units = "us") -> List[str]:
    """The result columns of :func:`batch`, in order."""

def batch(
    table: Any,
    mode: Optional[Mode] = None,
    *,
    units: Optional[Units] = None,
    threads: Optional[int] = None,
    digits: Optional[int] = None,
) -> Any:
    """One case per row, as ``crash batch``.

    ``table``: a pandas DataFrame, a dict of columns or a pyarrow Table with
    the batch column names (docs/batch.md). Returns a pandas DataFrame (the
    input's index; every input column, then the results, ``warnings`` and
    ``error``), or a ``Dict[str, numpy.ndarray]`` when pandas is not installed.
    """
