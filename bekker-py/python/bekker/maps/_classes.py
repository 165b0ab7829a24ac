"""A terrain's ``soil_class``: an integer layer and a mapping from each class to a catalogue
soil (by name, its values written out in the scenario's units by the scenario converter) or
to a table of soil keys and spreads, laid out as one layer a key before the map reads it."""

from __future__ import annotations

import json
from typing import Any, Dict, List, Mapping

import numpy as np
import numpy.typing as npt

from bekker import _bekker
from bekker._bekker import Scenario
from bekker._errors import InputError

Floats = npt.NDArray[np.float64]
FIELD = "terrain.soil_class"


def _table(soil: object, scenario: Scenario, keys: Any) -> Dict[str, float]:
    """The soil keys and spreads of one class: a catalogue soil's values in the scenario's
    units (its keys among ``keys``), or a table's own, where ``"catalogue": NAME`` gives the
    values of the keys the table leaves out (a catalogue soil with its spreads)."""
    if isinstance(soil, str):
        soil = {"catalogue": soil}
    if not isinstance(soil, Mapping):
        raise InputError(f"{FIELD}: a class is a catalogue soil's name or a table of soil keys, "
                         f"got {soil!r}", FIELD)
    table: Dict[str, float] = {}
    name = soil.get("catalogue")
    if name is not None:
        values = json.loads(_bekker.catalogue_soil(str(name), scenario))
        table.update({k: float(v) for k, v in values.items() if k in keys})
    for key, value in soil.items():
        if key == "catalogue":
            continue
        base, _, kind = str(key).rpartition("_")
        if not (key in keys or (kind in ("sd", "cv") and base in keys)):
            raise InputError(f"{FIELD}: {key!r} is not a soil key ({', '.join(keys)}), "
                             "KEY_sd or KEY_cv", FIELD)
        table[str(key)] = float(value)
    return table


def _tables(soils: object, scenario: Scenario, keys: Any) -> Dict[int, Dict[str, float]]:
    """Each class's table, every class giving the same keys."""
    if isinstance(soils, str):
        soils = json.loads(soils)
    if not isinstance(soils, Mapping) or not soils:
        raise InputError(f"{FIELD}: its attrs['soils'] must map each class (an integer) to a "
                         "catalogue soil's name or a table of soil keys", FIELD)
    tables: Dict[int, Dict[str, float]] = {}
    for code, soil in soils.items():
        try:
            number = int(code)
        except (TypeError, ValueError):
            raise InputError(f"{FIELD}: class {code!r} is not an integer", FIELD) from None
        tables[number] = _table(soil, scenario, keys)
    first = next(iter(tables))
    for code, table in tables.items():
        if set(table) != set(tables[first]):
            raise InputError(f"{FIELD}: class {code} gives {sorted(table)} and class {first} "
                             f"{sorted(tables[first])}: give every class the same keys", FIELD)
    return tables


def lookup(codes: Floats, classes: List[int], values: List[float]) -> Floats:
    """The value of each cell's class in ``codes`` (NaN for a class not in ``classes``, or no
    class)."""
    c = np.asarray(codes, dtype=np.float64)
    out = np.full(c.shape, np.nan)
    for code, value in zip(classes, values):
        out[c == code] = value
    return out


def expand(terrain: Any, scenario: Scenario, nodata_as_nan: Any, keys: Any) -> Any:
    """``terrain`` with ``soil_class`` replaced by a layer for each key its classes give
    (appended after the terrain's own layers, in the first class's order), the terrain's own
    layer of a key kept where it has one; a cell of no class, or of a class the mapping
    leaves out, has no data."""
    if "soil_class" not in terrain.data_vars:
        return terrain
    classes = nodata_as_nan(terrain["soil_class"])
    soils = terrain["soil_class"].attrs.get("soils", terrain.attrs.get("soils"))
    tables = _tables(soils, scenario, keys)
    codes = list(tables)
    out = terrain.drop_vars("soil_class")
    for key in tables[codes[0]]:
        if key in out.data_vars:
            continue
        values = [tables[c][key] for c in codes]
        data = classes.data
        if isinstance(data, np.ndarray):
            layer = lookup(data, codes, values)
        else:
            layer = data.map_blocks(lookup, codes, values, dtype=np.float64,
                                    meta=np.empty((0, 0)))
        out[key] = classes.copy(data=layer)
        # Not the class layer's no-data value or mapping: the layer's values are the soil's.
        out[key].attrs = {}
        out[key].encoding = {}
    return out
