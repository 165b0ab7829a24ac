"""``bekker.evaluate``: the closed-form rows of one vehicle over NumPy arrays broadcast
together, on the batch kernel (``bekker-study``'s columns, ``bekker-py/src/evaluate.rs``)."""

from __future__ import annotations

import collections.abc
import json
import numbers
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple

import numpy as np
import numpy.typing as npt

from bekker import _bekker
from bekker._errors import InputError, whole

__all__ = ["evaluate"]

_UNITS = ("si", "imperial")
# NumPy's broadcasting takes at most 32 arrays' dimensions (np.broadcast_shapes).
_MAX_DIMENSIONS = 32
_ERRORS = ("raise", "nan")


#: The types of a scenario file's values, checked first (an ``isinstance`` against the
#: abstract ``numbers.Number`` costs a microsecond a value).
_PLAIN = (float, int, str, bool)


def _is_scalar(value: object) -> bool:
    """Whether ``value`` is one value of a scenario file (a number, a string, a flag), not an
    array: a 0-d array and a NumPy scalar count as numbers."""
    if type(value) in _PLAIN:
        return True
    if isinstance(value, (str, bool, np.bool_)) or value is None:
        return True
    if isinstance(value, numbers.Number):
        return True
    return isinstance(value, np.ndarray) and value.ndim == 0


def _plain(key: str, value: object) -> Any:
    """A scalar as the JSON of a scenario file holds it."""
    if type(value) is float and value - value == 0.0:
        return value
    if isinstance(value, np.ndarray):
        value = value.item()
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and not np.isfinite(value):
        # JSON has no NaN or infinity: the reader's own message names the key.
        raise InputError(f"{key} = {value} is out of range: allowed a finite number", key)
    return value


#: How deep the dicts may nest (a scenario file nests a table or two, ``vehicle.wes``); the
#: walk of ``bekker-py/src/scalars.rs`` follows them as deep.
_MAX_DEPTH = 8


def _split(
    table: str, values: Mapping[str, object], template: Dict[str, Any], arrays: Dict[str, Any],
    depth: int = 0,
) -> None:
    """Puts ``values``' scalars into ``template`` and its arrays into ``arrays`` under their
    keys (``soil.kphi``, ``vehicle.wes.horsepower``)."""
    # collections.abc's Mapping, not typing's alias, whose isinstance costs microseconds.
    if type(values) is not dict and not isinstance(values, collections.abc.Mapping):
        raise InputError(f"{table}: expected a dict of the scenario file's keys, found "
                         f"{type(values).__name__}", table)
    if depth > _MAX_DEPTH:
        # A dict that holds itself would recurse for ever.
        name = table.split(".", 1)[0]
        raise InputError(f"{name}: its dicts nest deeper than {_MAX_DEPTH} tables (a scenario "
                         "file nests one or two, such as vehicle.wes)", name)
    for key, value in values.items():
        if type(value) in _PLAIN and type(key) is str:
            # The common case first: a plain number, string or flag.
            if type(value) is not float or value - value == 0.0:
                template[key] = value
                continue
        path = f"{table}.{key}"
        if not isinstance(key, str):
            raise InputError(f"{table}: a key must be a string, found {key!r}", table)
        if type(value) is dict or isinstance(value, collections.abc.Mapping):
            inner: Dict[str, Any] = {}
            template[key] = inner
            _split(path, value, inner, arrays, depth + 1)
        elif _is_scalar(value):
            template[key] = _plain(path, value)
        else:
            arrays[path] = _array(path, value)


def _array(path: str, value: object) -> npt.NDArray[np.float64]:
    """An array input as float64 (integers and flags converted as NumPy converts them);
    strings, complex numbers and ragged lists are refused, naming the key."""
    try:
        raw = np.asarray(value)
    except (TypeError, ValueError) as error:
        raise InputError(f"{path}: expected a number or an array of numbers ({error})",
                         path) from None
    kind = raw.dtype.kind
    if kind in "USO" and raw.size and all(isinstance(v, str) for v in raw.flat):
        raise InputError(f"{path}: only numbers may be arrays; give one string", path)
    if kind == "c" or (kind == "O" and any(isinstance(v, complex) for v in raw.flat)):
        raise InputError(f"{path}: expected real numbers, found complex ones", path)
    try:
        return np.asarray(raw, dtype=np.float64)
    except (TypeError, ValueError) as error:
        raise InputError(f"{path}: expected a number or an array of numbers ({error})",
                         path) from None


def _keys(rows: object) -> Optional[List[str]]:
    """The row keys asked for: None for every row, one key, or a sequence of keys (each
    checked against the rows the vehicle gives by the compiled module)."""
    if rows is None:
        return None
    if isinstance(rows, str):
        return [rows]
    keys = list(rows) if isinstance(rows, collections.abc.Iterable) else None
    if keys is not None and all(isinstance(r, str) for r in keys):
        return [str(r) for r in keys]
    raise InputError(f"rows = {rows!r} is out of range: allowed a row key or a list of row "
                     "keys (None for every row)", "rows")


def _shape(arrays: Mapping[str, npt.NDArray[np.float64]]) -> Tuple[int, ...]:
    key = next((k for k, a in arrays.items() if a.ndim > _MAX_DIMENSIONS), None)
    if key is not None:
        raise InputError(f"{key} has {arrays[key].ndim} dimensions: allowed at most "
                         f"{_MAX_DIMENSIONS}, as NumPy broadcasts", key)
    try:
        return tuple(np.broadcast_shapes(*(a.shape for a in arrays.values())))
    except ValueError:
        shapes = ", ".join(f"{k} {a.shape}" for k, a in arrays.items())
        raise InputError(f"the arrays cannot be broadcast together: {shapes}",
                         next(iter(arrays), "(arrays)")) from None


def _columns(
    arrays: Mapping[str, npt.NDArray[np.float64]], shape: Tuple[int, ...]
) -> List[Tuple[str, npt.NDArray[np.float64], List[int]]]:
    """Each array as a C-contiguous float64 array (the same array where it is one already:
    no copy) and its strides over ``shape`` in elements, 0 along the axes it is broadcast
    along."""
    columns = []
    for key, array in arrays.items():
        contiguous = np.ascontiguousarray(array, dtype=np.float64)
        view = np.broadcast_to(contiguous, shape)
        strides = [s // contiguous.itemsize for s in view.strides]
        columns.append((key, contiguous, strides))
    return columns


def _threads(threads: Optional[int]) -> Optional[int]:
    if threads is None:
        return None
    return whole("threads", threads, 0, 256,
                 "a whole number in [0, 256] (0 takes every core, None the global pool)")


def _template(
    vehicle: Mapping[str, object], soil: Mapping[str, object],
    operating: Mapping[str, object], units: str,
) -> Tuple[Dict[str, Any], Dict[str, npt.NDArray[np.float64]]]:
    # A str alone: a 0-d array "si" compares equal to one and would pass.
    if not isinstance(units, str) or units not in _UNITS:
        raise InputError(f'units = {units!r} is out of range: allowed "imperial" (in, lb, psi, '
                         'deg) or "si" (m, N, Pa, deg)', "units")
    arrays: Dict[str, npt.NDArray[np.float64]] = {}
    tables: Dict[str, Dict[str, Any]] = {"soil": {}, "operating": {}, "vehicle": {}}
    for table, values in (("soil", soil), ("operating", operating), ("vehicle", vehicle)):
        _split(table, values, tables[table], arrays)
    tables["vehicle"].setdefault("name", "vehicle")
    template = {"units": units, "soil": tables["soil"], "operating": tables["operating"],
                "vehicle": [tables["vehicle"]]}
    return template, arrays


def evaluate(
    vehicle: Mapping[str, object],
    soil: Mapping[str, object],
    operating: Mapping[str, object],
    units: str = "si",
    rows: Optional[Sequence[str]] = None,
    threads: Optional[int] = None,
    errors: str = "raise",
) -> Dict[str, Any]:
    """The closed-form rows of one vehicle over arrays of inputs, broadcast as NumPy
    broadcasts them.

    ``vehicle``, ``soil`` and ``operating`` are dicts with the scenario file's keys (the
    ``[[vehicle]]`` table with its ``wes`` dict, ``[soil]``, which may name a
    ``catalogue`` soil, and ``[operating]``), in ``units``: ``"si"`` (m, N, Pa, deg; kc in
    N/m^(n+1), kphi in N/m^(n+2), K1 in 1/m) or ``"imperial"`` (in, lb, psi, deg). **Every
    number may be a scalar or an array**; all arrays are broadcast together, and each
    element of the broadcast shape is one configuration, checked as ``bdtm run`` checks a
    scenario. The keys studies vary most, with their units (SI / imperial) and ranges:

    - soil: ``cohesion`` c (Pa / psi, >= 0), ``friction_angle_deg`` phi (deg, [0, 90)),
      ``kc`` (N/m^(n+1) / lb/in^(n+1), >= 0), ``kphi`` (N/m^(n+2) / lb/in^(n+2), >= 0; kc
      and kphi not both 0), ``n`` (> 0), ``k1`` K1 (1/m / 1/in, > 0), ``k2`` K2 ([1, 1e12]),
      ``shear_modulus_k`` Janosi's K (m / in, > 0), ``cone_depth`` (m / in, >= 0);
    - operating: ``slip`` ([0, 1]), ``x`` (m / in, on the contact), ``slope_deg`` (deg,
      [0, 90));
    - vehicle: ``weight`` (N / lb, > 0), ``width``, ``length`` (m / in, > 0),
      ``grouser_height`` (m / in, >= 0), ``internal_resistance`` (a fraction of the
      weight, >= 0), and any ``wes`` value.

    Every other key of the scenario file is accepted too, with the ranges of
    ``docs/errors.md``.

    Returns a dict from row key to a float64 array of the broadcast shape, in ``units`` (a
    NumPy float64 scalar where every input is one value, as a NumPy ufunc gives for scalars):
    the rows ``bekker.run`` gives in closed form (``contact_area``, ``thrust_total``,
    ``soil_strength``, ``tractive_force``, ``sinkage``, ``compaction_resistance``,
    ``drawbar_pull``, ``dp_per_weight``, ``cone_index``, the WES rows where the vehicle has
    ``wes`` data, Janosi's where the soil has a ``shear_modulus_k``, ...); each element equals
    ``bekker.run`` of that element's scenario (to 1e-12 relative). ``rows`` selects some of
    them (a list of keys, or one key). Where no element is taken (or there is none: an
    axis of length 0), the result holds the rows asked for, all NaN, and no others. Not
    given: the iterative rows (gradeability, optimum slip, Wong and Reece's wheel),
    Bekker's rigid wheel and Terzaghi's bearing capacity (``bekker.run`` has them); an
    element is refused where these closed-form rows are.

    Float64 C-contiguous arrays are read without a copy. The GIL is released while it
    computes, on ``threads`` cores (None: all of them; 0: every core in a pool of its own);
    a call where every input is one value takes microseconds, with the GIL held.

    The rows of one call are views of one block (rows x elements). Once nothing holds a
    large block (2^17 to 2^27 values: 1 MiB to 1 GiB) any longer, it is kept for the next
    call with as many rows and elements, which writes every element into it again: a loop of
    calls then writes into memory the process already holds, without the kernel clearing new
    pages each time. A block that a result, a row or any view of one still holds is never
    written into (a raw pointer to its memory, such as ``row.ctypes.data``, or a weak
    reference to the block does not hold it). A call in that range with other dimensions
    frees the kept block, so the process holds one such block beyond its results at most,
    until then.

    Errors: ``errors="raise"`` raises ``bekker.InputError`` for the first element (in C
    order) the model refuses, naming the key and the element's index in that key's array
    (``soil.kphi[17] = -1 is out of range: allowed [0, inf) N/m^(n+2)``); ``errors="nan"``
    gives NaN in every row there instead, and the result's boolean array ``"valid"`` says
    which elements were taken.

    >>> import numpy as np, bekker
    >>> rover = {"kind": "wheeled", "weight": 1500, "width": 0.1, "length": 0.08, "axles": 3}
    >>> out = bekker.evaluate(rover, {"catalogue": "lete-sand", "kphi": np.linspace(1e5, 1e6, 4)},
    ...                       {"slip": 0.2})
    >>> out["dp_per_weight"].shape
    (4,)
    """
    if not isinstance(errors, str) or errors not in _ERRORS:
        raise InputError(f'errors = {errors!r} is out of range: allowed "raise" or "nan"',
                         "errors")
    keys = _keys(rows)
    try:
        pool = _threads(threads)
    except InputError:
        # The dicts' own errors are raised first, as the general path raises them.
        _template(vehicle, soil, operating, units)
        raise
    nan = errors == "nan"
    # Every input one value: the dicts are walked in Rust (None where it hands the call to
    # the general path below, which converts, checks and words errors).
    scalar = _bekker.evaluate_scalars(vehicle, soil, operating, units, keys, nan)
    if scalar is not None:
        names, row_values, taken = scalar
        # Iterating a 1-d array gives NumPy float64 scalars, as a ufunc gives for scalars.
        result: Dict[str, Any] = dict(zip(names, row_values))
        if nan:
            result["valid"] = np.bool_(taken)
        return result
    template, arrays = _template(vehicle, soil, operating, units)
    shape = _shape(arrays) if arrays else ()
    columns = _columns(arrays, shape)
    names, values, valid = _bekker.evaluate(json.dumps(template), columns, list(shape), keys,
                                            pool, nan)
    # One block, a row an index of its first axis: each row a view of it (a NumPy scalar
    # where the shape is ()).
    result = dict(zip(names, values.reshape((len(names), *shape))))
    if nan:
        result["valid"] = valid.reshape(shape)[()]
    return result
