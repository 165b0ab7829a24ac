"""``mobility``: a terrain's cells laid out as arrays for the compiled ``risk_cells`` (each
cell ``bekker.risk`` of its own scenario with its own seed), block by block, and the results
laid back on the raster as an ``xarray.Dataset``."""

from __future__ import annotations

import functools
import importlib
import json
import warnings
from typing import Any, Dict, List, Optional, Sequence, Tuple

import numpy as np
import numpy.typing as npt

from bekker import _bekker
from bekker._bekker import Scenario
from bekker._errors import InputError
from bekker.maps import _classes, _grid

Floats = npt.NDArray[np.float64]

#: The soil keys of a scenario file that a terrain's variables may set per cell (each the
#: PATH ``soil.KEY``), in the scenario's units.
SOIL_KEYS = ("cohesion", "friction_angle_deg", "kc", "kphi", "n", "k1", "k2",
             "theta_m_a0", "theta_m_a1", "slip_sinkage_n1")

#: The outputs per vehicle, in the order the compiled module gives them.
OUTPUTS = ("p_go", "p_go_low", "p_go_high", "dp_per_weight_q05", "dp_per_weight_q50",
           "dp_per_weight_q95", "p_vci1")

#: A cell's status in a block's status layer: analysed, no data, refused (its values or
#: spreads out of range, found before any sample is drawn), failed (in range, but its samples
#: could not be drawn: found only by running it).
ANALYSED, NO_DATA, REFUSED, FAILED = 0, 1, 2, 3

#: A block's or a map's first refused or failed cell: its global index (iy * nx + ix, row
#: major) and why.
Named = Optional[Tuple[int, str]]


class Layout:
    """What every block of a map shares: the scenario (as TOML, so that a block sent to
    another process reads it there), the terrain's variables in the compiled module's order
    (values, then spreads, then the slope), the raster's width and the run's options."""

    def __init__(self, scenario: str, values: List[str], spreads: List[Tuple[str, str]],
                 slope: bool, nx: int, run: Tuple[int, int, int]) -> None:
        self.scenario = scenario
        self.values = values
        self.spreads = spreads
        self.slope = slope
        self.nx = nx
        self.samples, self.seed, self.vehicles = run

    @property
    def layers(self) -> int:
        """The layers of a block's result: each output of each vehicle, then the status."""
        return len(OUTPUTS) * self.vehicles + 1


@functools.lru_cache(maxsize=8)
def _scenario(text: str) -> Scenario:
    """The scenario of ``text``, read once a process (a worker runs many blocks of a map)."""
    return Scenario.from_toml(text)


def _arguments(layout: Layout, blocks: Sequence[Floats], offset: Tuple[int, int]
               ) -> Tuple[List[Any], List[Any], npt.NDArray[np.uint64], Tuple[int, int]]:
    """The compiled module's values, spreads and cell indices of one block (``blocks`` the
    terrain's variables over it in the layout's order, ``offset`` its first cell (iy, ix) in
    the raster), and the block's shape."""
    shape = np.shape(blocks[0]) if blocks else (0, 0)
    # C-contiguous and aligned: a block a distributed worker received may be neither.
    flat = [np.require(b, np.float64, ["C", "A"]).ravel() for b in blocks]
    n_values = len(layout.values)
    values: List[Any] = list(zip(layout.values, flat[:n_values]))
    spreads: List[Any] = [(path, kind, array) for (path, kind), array
                          in zip(layout.spreads, flat[n_values:n_values + len(layout.spreads)])]
    if layout.slope:
        values.append(("operating.slope_deg", flat[-1]))
    indices = _grid.cell_indices(offset, (shape[0], shape[1]), layout.nx)
    return values, spreads, indices, (int(shape[0]), int(shape[1]))


def _named(first: Optional[Tuple[int, str]], indices: npt.NDArray[np.uint64]) -> Named:
    """The cell at position ``first[0]`` of a block, by its global index, with why."""
    return None if first is None else (int(indices[first[0]]), first[1])


def cells(layout: Layout, blocks: Sequence[Floats], offset: Tuple[int, int]
          ) -> Tuple[Floats, Named, Named]:
    """One block's analyses: ``blocks`` the terrain's variables over the block (in the
    layout's order), ``offset`` its first cell (iy, ix) in the raster. Returns the stacked
    layers (each output of each vehicle, then the status), shape (layers, by, bx), the
    block's first refused cell (by its global index) with why, and its first failed one."""
    values, spreads, indices, (by, bx) = _arguments(layout, blocks, offset)
    _, outputs, status, refused, failed = _bekker.risk_cells(
        _scenario(layout.scenario), values, spreads, indices, layout.samples, layout.seed, None)
    layers = [array.reshape(layout.vehicles, by, bx) for _, array in outputs]
    stacked = np.concatenate(layers + [status.astype(np.float64).reshape(1, by, bx)])
    return stacked, _named(refused, indices), _named(failed, indices)


def block(layout: Layout, *blocks: Floats, block_info: Any = None) -> Floats:
    """``cells`` of a Dask block, its offset from ``block_info``. Its refused cells were
    counted and named before it ran (``check_lazy``); a cell that failed (which only its run
    finds) is named in a warning on the worker that ran it."""
    location = block_info[0]["array-location"]
    stacked, _, failed = cells(layout, blocks, (location[0][0], location[1][0]))
    if failed is not None:
        (iy, ix), why = divmod(failed[0], layout.nx), failed[1]
        warnings.warn(f"mobility: cell (y index {iy}, x index {ix}) failed: {why}",
                      RuntimeWarning, stacklevel=2)
    return stacked


#: What ``check_block`` finds in a block or a map: its refused cells, its cells without data
#: and its first refused cell with why.
Checked = Tuple[int, int, Named]


def check_block(layout: Layout, offset: Tuple[int, int], *blocks: Floats) -> Checked:
    """The refused and no-data cells of one block, found without drawing a sample (the
    compiled ``check_cells``: the cells ``risk_cells`` refuses for their values, exactly)."""
    values, spreads, indices, _ = _arguments(layout, blocks, offset)
    refused, no_data, first = _bekker.check_cells(
        _scenario(layout.scenario), values, spreads, indices, layout.samples)
    return refused, no_data, _named(first, indices)


def combine(parts: Sequence[Checked]) -> Checked:
    """The blocks' checks as one: the counts summed, the first refused cell the one of the
    lowest global index (the first in row-major order, as in one block)."""
    named = [p[2] for p in parts if p[2] is not None]
    return (sum(p[0] for p in parts), sum(p[1] for p in parts),
            min(named, key=lambda n: n[0]) if named else None)


def check_lazy(layout: Layout, arrays: Sequence[Any]) -> Checked:
    """``check_block`` of every block of the Dask ``arrays`` (on the same chunks), computed
    at once on the active scheduler as one task a block and one that combines them: a map's
    refusals counted before the map is computed."""
    # Dask is untyped: its module is held as Any.
    dask: Any = importlib.import_module("dask")
    ys = np.cumsum((0,) + arrays[0].chunks[0])
    xs = np.cumsum((0,) + arrays[0].chunks[1])
    grids = [a.to_delayed() for a in arrays]
    check = dask.delayed(check_block)
    parts = [check(layout, (int(ys[i]), int(xs[j])), *[g[i, j] for g in grids])
             for i in range(len(ys) - 1) for j in range(len(xs) - 1)]
    checked: Checked = dask.delayed(combine)(parts).compute()
    return checked


def layout_of(terrain: Any, scenario: Scenario, run: Tuple[int, int]) -> Tuple[Layout, List[str]]:
    """The layout of ``terrain``'s variables for ``scenario`` and the names of the variables
    it reads in its order (the elevation last, for the slope), else an ``InputError`` naming
    the variable that is neither a soil key, a spread nor the elevation."""
    values: List[str] = []
    spreads: List[Tuple[str, str]] = []
    names: List[str] = []
    spread_names: List[str] = []
    for variable in terrain.data_vars:
        name = str(variable)
        key, _, kind = name.rpartition("_")
        if name in SOIL_KEYS:
            values.append(f"soil.{name}")
            names.append(name)
        elif kind in ("sd", "cv") and key in SOIL_KEYS:
            spreads.append((f"soil.{key}", kind))
            spread_names.append(name)
        elif name != "elevation":
            allowed = ", ".join(SOIL_KEYS)
            raise InputError(
                f"terrain.{name}: not a variable of a map: expected a soil key ({allowed}), "
                "KEY_sd or KEY_cv (its spread), soil_class or elevation (m)", f"terrain.{name}")
    slope = "elevation" in terrain.data_vars
    order = names + spread_names + (["elevation"] if slope else [])
    vehicles = len(scenario.vehicles)
    layout = Layout(scenario.to_toml(), values, spreads, slope, terrain.sizes["x"],
                    (run[0], run[1], vehicles))
    return layout, order


def nodata_as_nan(variable: Any) -> Any:
    """``variable`` as float64 with its no-data value (rioxarray's ``nodata``, else the
    ``_FillValue`` or ``nodata`` attribute or encoding) as NaN."""
    variable = variable.astype(np.float64)
    nodata = None
    for source in (variable.attrs, variable.encoding):
        for key in ("_FillValue", "nodata"):
            if nodata is None and source.get(key) is not None:
                nodata = source[key]
    try:
        nodata = variable.rio.nodata if nodata is None else nodata
    except AttributeError:
        pass
    if nodata is None or (isinstance(nodata, float) and np.isnan(nodata)):
        return variable
    return variable.where(variable != nodata)


def slope_layer(terrain: Any, heading_deg: Optional[float]) -> Any:
    """The slope (degrees) of the terrain's elevation, as the terrain's array type."""
    step = (_grid.spacing(terrain["y"], "y"), _grid.spacing(terrain["x"], "x"))
    elevation = nodata_as_nan(terrain["elevation"]).transpose("y", "x")
    return _grid.slope(elevation.data, step, heading_deg)


def scenario_slope(scenario: Scenario) -> float:
    """The scenario's own slope (degrees), for a terrain without elevation."""
    operating: Dict[str, Any] = json.loads(scenario.to_json()).get("operating", {})
    return float(operating.get("slope_deg", 0.0))


def _check(terrain: Any, heading_deg: Optional[float]) -> None:
    """An ``InputError`` unless ``terrain`` is a Dataset on ``y`` and ``x`` with a variable
    and ``heading_deg`` is None or a finite number of degrees."""
    import xarray as xr

    if not isinstance(terrain, xr.Dataset):
        raise InputError(f"terrain: expected an xarray.Dataset, got {type(terrain).__name__}",
                         "terrain")
    for name in ("y", "x"):
        if name not in terrain.dims or name not in terrain.coords:
            raise InputError(f"terrain: no {name} dimension with coordinates (metres)",
                             f"terrain.{name}")
    if not terrain.data_vars:
        raise InputError("terrain: no variable (a soil key, KEY_sd, KEY_cv or elevation)",
                         "terrain")
    for key, variable in terrain.data_vars.items():
        if set(variable.dims) != {"y", "x"}:
            raise InputError(f"terrain.{key}: dimensions {variable.dims}: expected (y, x)",
                             f"terrain.{key}")
    _grid.spacing(terrain["y"], "y")
    _grid.spacing(terrain["x"], "x")
    if heading_deg is not None and (isinstance(heading_deg, bool)
                                    or not isinstance(heading_deg, (int, float))
                                    or not np.isfinite(heading_deg)):
        raise InputError(f"heading_deg = {heading_deg!r}: expected None (the steepest slope) "
                         "or a finite number of degrees clockwise from north (+y)", "heading_deg")


def _layers(terrain: Any, order: List[str], heading_deg: Optional[float]) -> List[Any]:
    """The terrain's variables in ``order`` as NumPy or Dask arrays on (y, x), no-data values
    as NaN, the elevation replaced by its slope (degrees); Dask arrays on the chunks of the
    first."""
    arrays = [nodata_as_nan(terrain[name]).transpose("y", "x").data
              for name in order if name != "elevation"]
    if "elevation" in order:
        arrays.append(slope_layer(terrain, heading_deg))
    da = _grid.dask_array()
    if da is None:  # pragma: no cover - the maps extra brings dask
        return arrays
    lazy = [a for a in arrays if isinstance(a, da.Array)]
    if not lazy:
        return arrays
    chunks = lazy[0].chunks
    return [da.asarray(a).rechunk(chunks) for a in arrays]


def _dataset(terrain: Any, scenario: Scenario, layout: Layout, stacked: Any,
             slope: Optional[Any]) -> Any:
    """The map's Dataset from the stacked layers of its blocks."""
    import xarray as xr

    v = layout.vehicles
    status = xr.DataArray(stacked[len(OUTPUTS) * v], dims=("y", "x"))
    data: Dict[str, Any] = {
        name: (("vehicle", "y", "x"), stacked[k * v:(k + 1) * v]) for k, name in enumerate(OUTPUTS)
    }
    ds = xr.Dataset(data, coords={"vehicle": scenario.vehicles, "y": terrain["y"],
                                  "x": terrain["x"]})
    status = status.assign_coords(y=terrain["y"], x=terrain["x"])
    analysed = status == ANALYSED
    if slope is None:
        slope = xr.full_like(status, scenario_slope(scenario))
    else:
        slope = xr.DataArray(slope, dims=("y", "x"), coords=status.coords)
    ds["slope_deg"] = slope.where(analysed)
    p_go = ds["p_go"].fillna(-1.0)
    best = p_go.argmax("vehicle").astype(np.float64)
    ds["best_vehicle"] = best.where(analysed & (p_go.max("vehicle") > 0.0))
    ds["refused"] = status == REFUSED
    ds["failed"] = status == FAILED
    for name, coordinate in terrain.coords.items():
        if name not in ds.coords and not set(coordinate.dims) - {"y", "x"}:
            ds = ds.assign_coords({name: coordinate})
    return ds


def _describe(ds: Any, scenario: Scenario, layout: Layout, heading_deg: Optional[float]) -> None:
    """The map's attributes and each variable's, with units and ranges."""
    ds.attrs.update({
        "samples": layout.samples, "seed": layout.seed, "scenario": layout.scenario,
        "units": scenario.units,
        "heading_deg": "steepest" if heading_deg is None else float(heading_deg),
        "vehicles": json.dumps(list(scenario.vehicles)),
    })
    texts = {
        "p_go": "P(GO): the share of samples with DP > 0, in [0, 1]",
        "p_go_low": "the lower end of P(GO)'s 95 % Wilson interval",
        "p_go_high": "the upper end of P(GO)'s 95 % Wilson interval",
        "dp_per_weight_q05": "the 5 % quantile of DP/W (dimensionless)",
        "dp_per_weight_q50": "the median of DP/W (dimensionless)",
        "dp_per_weight_q95": "the 95 % quantile of DP/W (dimensionless)",
        "p_vci1": "P(CI > VCI1), in [0, 1] (NaN without the vehicle's WES data)",
        "slope_deg": "the slope the model took, degrees in [0, 90)",
        "best_vehicle": "the index in `vehicle` of the highest P(GO) (the first of equals; "
                        "NaN where no vehicle has P(GO) > 0)",
        "refused": "whether the cell's values or spreads are out of range, found before any "
                   "sample is drawn (its outputs NaN)",
        "failed": "whether the cell's samples could not be drawn, its values in range (its "
                  "outputs NaN)",
    }
    for name, text in texts.items():
        ds[name].attrs["description"] = text


def _refusals(ds: Any, checked: Checked) -> None:
    """The map's refused and no-data cells counted in its attributes and the first refused
    cell named in a warning."""
    refused, no_data, first = checked
    ds.attrs["refused_cells"] = refused
    ds.attrs["no_data_cells"] = no_data
    if first is not None:
        (iy, ix), why = divmod(first[0], ds.sizes["x"]), first[1]
        x, y = float(ds["x"][ix]), float(ds["y"][iy])
        warnings.warn(f"mobility: {refused} cell(s) refused, their outputs NaN; the first, "
                      f"(y index {iy}, x index {ix}) at x = {x:g} m, y = {y:g} m: {why}",
                      RuntimeWarning, stacklevel=3)


def _failures(ds: Any, first: Named) -> None:
    """A computed map's failed cells (in range, but their samples could not be drawn)
    counted and the first named in a warning."""
    if first is not None:
        (iy, ix), why = divmod(first[0], ds.sizes["x"]), first[1]
        warnings.warn(f"mobility: {int(ds['failed'].sum())} cell(s) failed, their outputs "
                      f"NaN; the first, (y index {iy}, x index {ix}): {why}",
                      RuntimeWarning, stacklevel=3)


def mobility(terrain: Any, scenario: Scenario, samples: int = 200, seed: int = 0,
             heading_deg: Optional[float] = None) -> Any:
    """The stochastic mobility map of ``scenario``'s vehicles over ``terrain``.

    ``terrain``: an ``xarray.Dataset`` on a regular grid (``y``, ``x`` coordinates in metres;
    a CRS where rioxarray finds one is kept) whose variables are soil keys of the scenario
    file (``cohesion``, ``friction_angle_deg``, ``kc``, ``kphi``, ``n``, ``k1``, ``k2``,
    ``theta_m_a0``, ``theta_m_a1``, ``slip_sinkage_n1``, in the scenario's units,
    ``scenario.units``), per-cell spreads ``KEY_sd`` (a standard deviation in the key's
    unit) or ``KEY_cv`` (a coefficient of variation, a fraction), ``elevation`` (m) and
    ``soil_class``: integers whose ``attrs["soils"]`` (or the terrain's) maps each class to
    a catalogue soil's name (``bekker.soils()``; its values in the scenario's units) or to a
    table of soil keys and spreads (in the scenario's units; ``"catalogue": NAME`` in it
    gives the keys it leaves out), every class the same keys,
    each laid out as a layer after the terrain's own (a layer the terrain has wins; a cell
    of no listed class has no data). Values the terrain leaves out come from the scenario,
    uncertain as its
    ``[uncertainty]`` table says; a spread keeps the table's kind of distribution (normal or
    lognormal) for its key, or, for a key the table leaves out, makes it normal (``_sd``) or
    lognormal (``_cv``), an entry after the table's own in the terrain's order. The slope (degrees) from the elevation, steepest or along
    ``heading_deg`` (clockwise from north, +y; a downhill grade counts as level), is the
    model's ``operating.slope_deg``; without an elevation the scenario's slope holds.

    Cell (iy, ix) is ``bekker.risk(its scenario, samples=samples, seed=cell_seed(seed, iy *
    nx + ix), sobol=False)``, number for number: the map does not depend on its chunks or
    its scheduler. ``samples``: 10 to 10^8 a cell; ``seed``: 0 to 2^64 - 1.

    Returns an ``xarray.Dataset``: ``p_go``, ``p_go_low``, ``p_go_high`` (95 % Wilson),
    ``dp_per_weight_q05``, ``_q50``, ``_q95`` and ``p_vci1`` on (vehicle, y, x);
    ``slope_deg``, ``best_vehicle``, ``refused`` and ``failed`` on (y, x); attributes
    ``samples``, ``seed``, ``scenario`` (TOML), ``units``, ``refused_cells`` and
    ``no_data_cells``. A NumPy terrain gives a computed map, a Dask-backed one a lazy map,
    one task per chunk, with the same numbers and the same attributes and warning.

    A cell is NaN in every output, never an error, when it has no data, is refused or
    fails. No data: a NaN (or the raster's no-data value) among its values or spreads, or
    in its slope; ``no_data_cells`` counts them. Refused: a value or spread out of range
    (the scenario or its ``[uncertainty]`` table cannot be made with it), found before any
    sample is drawn; ``refused`` marks them, ``refused_cells`` counts them and a
    ``RuntimeWarning`` names the first (row-major) with why, when the map is made: for a lazy
    map a check that draws no sample runs over every chunk on the active scheduler at once
    (reading the terrain once more; the map itself stays lazy). Failed: values and spreads in
    range whose samples could not be drawn (the distributions leave the allowed ranges so
    often together that a sample's 10,000 draws all miss), which only the cell's run finds;
    ``failed`` marks them, no attribute counts them (``int(m.failed.sum())`` does, once
    computed), and the run names the first of each chunk in a warning (a lazy map's on the
    worker that ran the chunk).
    """
    from bekker import _whole

    _check(terrain, heading_deg)
    units = terrain.attrs.get("units")
    if units is not None and str(units) != scenario.units:
        raise InputError(f"terrain: its values are in {units} units (attrs['units']) and the "
                         f"scenario's in {scenario.units}: give them in one system", "terrain")
    terrain = _classes.expand(terrain, scenario, nodata_as_nan, SOIL_KEYS)
    samples = _whole("samples", samples, 0, 2**64 - 1, "[10, 100000000]")
    seed = _whole("seed", seed, 0, 2**64 - 1, "[0, 2^64 - 1]")
    layout, order = layout_of(terrain, scenario, (samples, seed))
    arrays = _layers(terrain, order, heading_deg)
    slope = arrays[-1] if layout.slope else None
    failed: Named = None
    if all(isinstance(a, np.ndarray) for a in arrays):
        stacked, refused, failed = cells(layout, arrays, (0, 0))
        status = stacked[-1]
        checked: Checked = (int((status == REFUSED).sum()), int((status == NO_DATA).sum()),
                            refused)
    else:
        # The refusals are counted before the map runs, so that a lazy map has them as
        # attributes as an eager one does; the check draws no sample, a few % of the map's work.
        checked = check_lazy(layout, arrays)
        stacked = _grid.dask_array().map_blocks(
            functools.partial(block, layout), *arrays, dtype=np.float64, new_axis=0,
            chunks=((layout.layers,),) + arrays[0].chunks, meta=np.empty((0, 0, 0)))
    ds = _dataset(terrain, scenario, layout, stacked, slope)
    _describe(ds, scenario, layout, heading_deg)
    _refusals(ds, checked)
    _failures(ds, failed)
    return ds
