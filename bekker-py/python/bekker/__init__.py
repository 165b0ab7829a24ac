"""Bekker's Derived Terramechanics Model (BDTM, TACOM 1999) from Python.

A thin layer over the bekker Rust crates: the same scenario files, reports, Monte Carlo risk,
soil fits, soil catalogue and charts as the ``bdtm`` command, number for number (each call
returns what the command prints, parsed). Numbers are in the unit system of their scenario or
measurements: imperial (in, lb, psi, deg) or SI (m, N, Pa, deg).

>>> import bekker
>>> scenario = bekker.Scenario.from_file("examples/spreadsheet.toml")  # doctest: +SKIP
>>> report = bekker.run(scenario)  # doctest: +SKIP
>>> {name: report.rows(name)["dp_per_weight"] for name in report.vehicles}  # doctest: +SKIP

``bekker.evaluate`` computes the closed-form rows of one vehicle over NumPy arrays of inputs
broadcast together (a study of a million soils is one call), on the batch kernel.

Errors are ``bekker.InputError`` (a ``ValueError`` with the ``field`` it is about) for bad
input and ``bekker.FileError`` (an ``OSError``) for a file that cannot be read.
"""

from __future__ import annotations

import json
from typing import Any, Dict, Iterable, List, Mapping, Optional, Sequence, Tuple

import numpy as np

from bekker import _errors
from bekker._errors import FileError, InputError
from bekker import _bekker
from bekker._bekker import Scenario
from bekker._evaluate import evaluate

__all__ = [
    "FileError",
    "InputError",
    "Report",
    "Scenario",
    "chart",
    "evaluate",
    "fit_bevameter",
    "fit_mohr_coulomb",
    "fit_shear_curve",
    "risk",
    "run",
    "soils",
]

#: Whole-number arguments checked against their range (shared with bekker.maps).
_whole = _errors.whole

#: One axis of a design grid: (START, END, COUNT), COUNT values from START to END, ends
#: included, in the scenario's units (``bdtm risk --vary PATH=START..END:COUNT``).
Axis = Tuple[float, float, int]


class Report:
    """A scenario's report, as ``bdtm run`` makes it.

    ``to_dict()`` is ``json.loads`` of ``bdtm run FILE --format json``; ``to_table()``,
    ``to_markdown()`` and ``to_csv()`` its other formats; in a notebook the report shows as
    the calculator page's HTML tables. Values are in the scenario's unit system (the
    ``"units"`` entry of ``to_dict()`` gives each row's unit).
    """

    def __init__(self, inner: _bekker.Report) -> None:
        self._inner = inner
        self._dict: Optional[Dict[str, Any]] = None

    def to_dict(self) -> Dict[str, Any]:
        """The report as ``bdtm run FILE --format json`` prints it, parsed (a new copy on
        each call, so that changing it changes no later answer)."""
        if self._dict is None:
            self._dict = json.loads(self._inner.json())
        copy: Dict[str, Any] = json.loads(json.dumps(self._dict))
        return copy

    def _vehicles(self) -> List[Dict[str, Any]]:
        return list(self.to_dict()["vehicles"])

    @property
    def vehicles(self) -> List[str]:
        """The vehicles' names, in the scenario's order."""
        return [v["name"] for v in self._vehicles()]

    def rows(self, name: str) -> Dict[str, Any]:
        """The rows of the vehicle ``name`` as the JSON's ``"rows"`` holds them: row key
        (``"sinkage"``, ``"dp_per_weight"``, …) to its value in the scenario's units (each
        unit in ``to_dict()["units"]``). The rows beyond the spreadsheet (gradeability,
        Janosi's thrust, the rigid wheels, …) are the vehicle's ``"beyond"`` in
        ``to_dict()``. Raises ``InputError`` for an unknown name."""
        for vehicle in self._vehicles():
            if vehicle["name"] == name:
                return dict(vehicle["rows"])
        known = ", ".join(repr(n) for n in self.vehicles)
        raise InputError(f"no vehicle named {name!r}: the report has {known}", "name")

    @property
    def verdicts(self) -> Dict[str, Dict[str, Any]]:
        """Each vehicle's verdicts (``"drawbar_pull"``, ``"one_pass"``, ``"fifty_passes"``:
        ``"GO"`` or ``"NO-GO"``; the gradeability in words; per wheel model where the vehicle
        has one), by vehicle name."""
        return {v["name"]: dict(v["verdict"]) for v in self._vehicles()}

    @property
    def notes(self) -> List[str]:
        """The report's notes: how the model read the scenario."""
        return list(self.to_dict()["notes"])

    def to_table(self) -> str:
        """The spreadsheet's text table: what ``bdtm run FILE`` prints."""
        return self._inner.table()

    def to_markdown(self) -> str:
        """The report as ``bdtm run FILE --format markdown`` prints it."""
        return self._inner.markdown()

    def to_csv(self) -> str:
        """The report as ``bdtm run FILE --format csv`` prints it."""
        return self._inner.csv()

    def _repr_html_(self) -> str:
        """The HTML tables of the calculator page (``bdtm serve``), for notebooks."""
        return self._inner.html()

    def __repr__(self) -> str:
        return f"Report(vehicles={self.vehicles!r})"


def run(scenario: Scenario, peak: Optional[str] = None) -> Report:
    """The report of ``scenario``, as ``bdtm run FILE`` makes it.

    ``peak`` is how y_max, the peak of the shear curve, is found (``bdtm run --peak``):
    None or ``"analytic"``, the analytic peak S_m of the paper's eq. 7 (the model); or
    ``"spreadsheet"``, the 1999 spreadsheet's tabulated search (step 0.1). Raises
    ``InputError`` when the model refuses the scenario (the message ``bdtm run`` prints).
    """
    return Report(_bekker.run(scenario, peak))


def _axis(path: str, axis: object) -> Tuple[str, float, float, int]:
    """One axis of ``vary``: the tuple ``(START, END, COUNT)``, or a list or an array of evenly
    spaced values (``np.linspace(START, END, COUNT)``, read back as its ends and count: the
    design grid's axes are ``START..END:COUNT``)."""
    expected = (f"vary[{path!r}] = {axis!r}: expected (START, END, COUNT), as bdtm risk "
                "--vary PATH=START..END:COUNT, or an array of evenly spaced values")
    if isinstance(axis, tuple):
        # A tuple is (START, END, COUNT) and nothing else; a list or an array holds values.
        if len(axis) != 3:
            raise InputError(expected, "vary")
        try:
            start, end, count = axis
            return (path, float(start), float(end), int(count))
        except (TypeError, ValueError):
            raise InputError(expected, "vary") from None
    try:
        values = np.asarray(axis, dtype=np.float64)
    except (TypeError, ValueError):
        raise InputError(expected, "vary") from None
    if values.ndim != 1 or values.size == 0:
        raise InputError(expected, "vary")
    even = np.linspace(values[0], values[-1], values.size)
    if not np.allclose(values, even, rtol=1e-12, atol=0.0):
        raise InputError(f"vary[{path!r}]: the values are not evenly spaced (the design "
                         "grid's axes are START..END:COUNT); give (START, END, COUNT)", "vary")
    return (path, float(values[0]), float(values[-1]), int(values.size))


def _axes(vary: Optional[Mapping[str, object]]) -> List[Tuple[str, float, float, int]]:
    """The design axes of ``vary`` as the compiled module takes them."""
    if vary is None:
        return []
    if not isinstance(vary, Mapping):
        raise InputError("vary: expected a dict PATH -> (START, END, COUNT) or values", "vary")
    return [_axis(str(path), axis) for path, axis in vary.items()]


def risk(
    scenario: Scenario,
    samples: int = 100_000,
    seed: int = 0,
    threads: Optional[int] = None,
    vary: Optional[Mapping[str, object]] = None,
    sobol: bool = True,
) -> Dict[str, Any]:
    """The Monte Carlo analysis of the scenario's ``[uncertainty]`` table: ``json.loads`` of
    ``bdtm risk FILE --samples SAMPLES --seed SEED --format json``.

    ``samples``: 10 to 10^8 (rows of Saltelli's design); ``seed``: 0 to 2^64 - 1 (one seed
    gives the same numbers on any number of threads); ``threads``: None for rayon's global
    pool, 0 for every core, else 1 to 256 workers; ``sobol=False`` leaves out the Sobol
    indices (``--no-sobol``: one evaluation a sample instead of inputs + 2). ``vary`` maps a
    PATH of ``bdtm sweep`` (``"vehicle.weight"``, ``"soil.kphi"``, …) to ``(START, END,
    COUNT)`` or to an array of evenly spaced values (``np.linspace(START, END, COUNT)``):
    the analysis at every point of that design grid (``--vary PATH=START..END:COUNT``, in
    the scenario's units, the last axis fastest), whose JSON is then the grid's. The GIL is
    released while it computes.
    """
    samples = _whole("samples", samples, 0, 2**64 - 1, "[10, 100000000]")
    seed = _whole("seed", seed, 0, 2**64 - 1, "[0, 2^64 - 1]")
    if threads is not None:
        threads = _whole("threads", threads, 0, 256, "[0, 256] (0 takes every core, None the global pool)")
    if not isinstance(sobol, bool):
        raise InputError(f"sobol = {sobol!r}: expected True or False", "sobol")
    text = _bekker.risk(scenario, samples, seed, threads, _axes(vary), sobol)
    result: Dict[str, Any] = json.loads(text)
    return result


def _floats(name: str, values: Iterable[float]) -> List[float]:
    """``values`` (a list, tuple or 1-D numpy array of numbers) as floats."""
    if isinstance(values, (str, bytes)):
        raise InputError(f"{name}: expected a sequence of numbers, found a string", name)
    try:
        return [float(v) for v in values]
    except (TypeError, ValueError) as error:
        raise InputError(f"{name}: expected a sequence of numbers ({error})", name) from None


def _fit(kind: str, columns: Sequence[Tuple[str, Iterable[float]]], units: str) -> Dict[str, Any]:
    names = [name for name, _ in columns]
    values = [_floats(name, column) for name, column in columns]
    result: Dict[str, Any] = json.loads(_bekker.fit(kind, values, names, units))
    return result


def fit_bevameter(
    width: Iterable[float],
    pressure: Iterable[float],
    sinkage: Iterable[float],
    units: str = "si",
) -> Dict[str, Any]:
    """Bekker's kc, kφ and n fitted to Bevameter plate tests, p = (kc/b + kφ)·zⁿ: one point
    per reading, the plate ``width`` b, the ``pressure`` p and the ``sinkage`` z, all > 0,
    two or more plate widths. ``units`` ``"si"`` (m, Pa) or ``"imperial"`` (in, psi).
    ``json.loads`` of ``bdtm fit bevameter FILE --units UNITS --format json`` for a file of
    the same points."""
    columns = [("width", width), ("sinkage", sinkage), ("pressure", pressure)]
    return _fit("bevameter", columns, units)


def fit_mohr_coulomb(
    normal_stress: Iterable[float],
    shear_strength: Iterable[float],
    units: str = "si",
) -> Dict[str, Any]:
    """Cohesion c and friction angle φ fitted to shear-box failures, τ = c + p·tan φ: one
    point per test, the ``normal_stress`` p and the ``shear_strength`` τ (≥ 0). ``units``
    ``"si"`` (Pa) or ``"imperial"`` (psi). ``json.loads`` of ``bdtm fit mohr-coulomb FILE
    --units UNITS --format json`` for a file of the same points."""
    columns = [("normal_stress", normal_stress), ("shear_strength", shear_strength)]
    return _fit("mohr-coulomb", columns, units)


def fit_shear_curve(
    displacement: Iterable[float],
    shear_stress: Iterable[float],
    units: str = "si",
) -> Dict[str, Any]:
    """Bekker's K1 and K2 (K2 ≥ 1) fitted to one shear-displacement curve, with Janosi's K
    for comparison: one point per reading, the ``displacement`` j and the ``shear_stress`` τ
    (≥ 0). ``units`` ``"si"`` (m, Pa) or ``"imperial"`` (in, psi). ``json.loads`` of ``bdtm
    fit shear FILE --units UNITS --format json`` for a file of the same points."""
    columns = [("displacement", displacement), ("shear_stress", shear_stress)]
    return _fit("shear", columns, units)


def soils() -> List[Dict[str, Any]]:
    """The soil catalogue, ``json.loads`` of ``bdtm soils --format json``: each entry's
    name, values in their published units, those units and its source."""
    result: List[Dict[str, Any]] = json.loads(_bekker.soils())
    return result


def chart(kind: str, scenario: Scenario, index: int = 0, peak: Optional[str] = None) -> str:
    """The SVG of the chart ``kind`` of ``scenario``, the file ``bdtm chart KIND FILE --out
    DIR`` writes: ``"dpw-vs-k"`` (the paper's Figure 5), ``"tractive-force"`` (Figure 6, a
    chart per vehicle: that of the vehicle ``index``, from 0), ``"tractive-effort-vs-slip"``
    (Figure 7), ``"dp-vs-slip"`` or ``"wheel-vs-slip"`` (Wong and Reece's wheel, a chart per
    wheeled vehicle with a diameter on a soil with Janosi's K: that of the vehicle
    ``index``). ``index`` is 0 for a chart of every vehicle; ``peak`` as for ``run``."""
    index = _whole("index", index, 0, 2**63 - 1, "[0, vehicles - 1]")
    return _bekker.chart(kind, scenario, index, peak)
