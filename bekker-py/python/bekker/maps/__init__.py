"""Stochastic mobility maps: terrain rasters to maps of P(GO) per vehicle, on one machine or a
Dask cluster, and the routes that maximise the probability of crossing them.

Each cell of a map is ``bekker.risk`` of the scenario with the cell's soil values, spreads
and slope, with its own random stream (``cell_seed(seed, iy * nx + ix)``), so a map is the
same number for number in one chunk or many, on any scheduler and any number of workers.
The Rust library computes the cells (``bekker._bekker.risk_cells``); this package lays the
terrain out for it, block by block, and the results back on the raster.

Needs the ``maps`` extra: ``pip install "./bekker-py[maps]"`` (xarray, rioxarray, dask with
distributed, scikit-image, matplotlib, tqdm).

>>> import bekker, bekker.maps  # doctest: +SKIP
>>> terrain = bekker.maps.synthetic_terrain((128, 128), 10.0, seed=1)  # doctest: +SKIP
>>> scenario = bekker.Scenario.from_file("examples/spreadsheet.toml")  # doctest: +SKIP
>>> m = bekker.maps.mobility(terrain, scenario, samples=100)  # doctest: +SKIP
>>> bekker.maps.route(m, (100, 100), (1200, 1200), "tracked")  # doctest: +SKIP
"""

from __future__ import annotations

try:
    import xarray  # noqa: F401
    # rioxarray registers the .rio accessor, by which a map writes back to a GeoTIFF
    # (m.p_go.rio.to_raster(path)) and a terrain keeps its CRS.
    import rioxarray  # noqa: F401
except ImportError as missing:  # pragma: no cover - the tests run with the extra
    raise ImportError("bekker.maps needs the maps extra: pip install \"./bekker-py[maps]\" "
                      "(xarray, rioxarray, dask, distributed, scikit-image, matplotlib)"
                      ) from missing

from bekker import _bekker, _whole
from bekker.maps._mobility import OUTPUTS, SOIL_KEYS, mobility
from bekker.maps._route import Route, route
from bekker.maps._terrain import SYNTHETIC_SOILS, open_terrain, synthetic_terrain

__all__ = [
    "OUTPUTS",
    "Route",
    "SOIL_KEYS",
    "SYNTHETIC_SOILS",
    "cell_seed",
    "mobility",
    "open_terrain",
    "route",
    "synthetic_terrain",
]


def cell_seed(seed: int, index: int) -> int:
    """The seed (0 to 2^64 - 1) of the cell whose row-major index over the whole raster is
    ``index`` (``iy * nx + ix``) in a map of seed ``seed`` (both 0 to 2^64 - 1):
    SplitMix64's output for the seed plus SplitMix64's output for the index. Cell (iy, ix)
    of ``mobility(terrain, scenario, samples=S, seed=seed)`` is ``bekker.risk(its scenario,
    samples=S, seed=cell_seed(seed, iy * nx + ix), sobol=False)``."""
    seed = _whole("seed", seed, 0, 2**64 - 1, "[0, 2^64 - 1]")
    index = _whole("index", index, 0, 2**64 - 1, "[0, 2^64 - 1]")
    return _bekker.cell_seed(seed, index)
