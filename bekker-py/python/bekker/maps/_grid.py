"""The terrain's grid: its spacing, each cell's global index (the seed's), and the slope from
the elevation, computed the same way whatever the chunking.

The slope of a cell is that of central differences over its four neighbours. At the
raster's edges the missing neighbour is extrapolated linearly (``2 z[0] - z[1]``), which
makes the central difference there the one-sided one, ``(z[1] - z[0]) / d``; a chunk's edge
inside the raster takes its neighbour from the next chunk (a one-cell overlap), so that a
cell's slope is the same number in one chunk or in many.
"""

from __future__ import annotations

import importlib
from typing import Any, Optional, Sequence, Tuple

import numpy as np
import numpy.typing as npt

from bekker._errors import InputError

Floats = npt.NDArray[np.float64]


def spacing(coordinate: Any, name: str) -> float:
    """The signed spacing of the regular coordinate ``coordinate`` (metres), else an
    ``InputError`` naming ``terrain.NAME``."""
    values = np.asarray(coordinate, dtype=np.float64)
    field = f"terrain.{name}"
    if values.ndim != 1 or values.size < 2:
        raise InputError(f"{field}: a map needs at least 2 cells along {name}", field)
    steps = np.diff(values)
    step = float(steps[0])
    if not np.isfinite(step) or step == 0.0:
        raise InputError(f"{field}: the coordinates must be finite and distinct", field)
    if not np.allclose(steps, step, rtol=1e-9, atol=0.0):
        raise InputError(f"{field}: the grid is not regular (the spacing must be the same "
                         "everywhere, in metres)", field)
    return step


def dask_array() -> Any:
    """The module ``dask.array`` (untyped, so held as Any), or None without Dask."""
    try:
        return importlib.import_module("dask.array")
    except ImportError:  # pragma: no cover - the maps extra brings dask
        return None


def cell_indices(offset: Tuple[int, int], shape: Tuple[int, int], nx: int) -> npt.NDArray[np.uint64]:
    """The global row-major indices ``iy * nx + ix`` of a block of ``shape`` cells whose first
    cell is at ``offset`` (iy, ix) in a raster ``nx`` cells wide, in C order."""
    iy = np.arange(offset[0], offset[0] + shape[0], dtype=np.uint64)
    ix = np.arange(offset[1], offset[1] + shape[1], dtype=np.uint64)
    indices: npt.NDArray[np.uint64] = (iy[:, None] * np.uint64(nx) + ix[None, :]).ravel()
    return indices


def slope_block(z: Floats, edges: Sequence[bool], step: Tuple[float, float],
                heading_deg: Optional[float]) -> Floats:
    """The slope (degrees, in [0, 90)) of every cell of ``z`` that has its four neighbours in
    ``z`` or lies on a raster edge (``edges``: top, bottom, left, right), NaN elsewhere (a
    chunk's overlap, which Dask trims). ``step``: the signed spacing (dy, dx) in metres.

    The steepest slope is atan(|∇z|); along ``heading_deg`` (clockwise from north, +y) it is
    atan(∇z · (sin h, cos h)), and a downhill grade counts as level (0): the model's slope is
    grade resistance, in [0, 90), and a slope that would help is left out, which errs on the
    side of NO GO.
    """
    top, bottom, left, right = edges
    p = np.asarray(z, dtype=np.float64)
    if top:
        p = np.vstack([2.0 * p[:1] - p[1:2], p])
    if bottom:
        p = np.vstack([p, 2.0 * p[-1:] - p[-2:-1]])
    if left:
        p = np.hstack([2.0 * p[:, :1] - p[:, 1:2], p])
    if right:
        p = np.hstack([p, 2.0 * p[:, -1:] - p[:, -2:-1]])
    dy, dx = step
    gy = (p[2:, 1:-1] - p[:-2, 1:-1]) / (2.0 * dy)
    gx = (p[1:-1, 2:] - p[1:-1, :-2]) / (2.0 * dx)
    if heading_deg is None:
        grade = np.hypot(gx, gy)
    else:
        h = np.radians(heading_deg)
        grade = np.maximum(gx * np.sin(h) + gy * np.cos(h), 0.0)
    inner = np.degrees(np.arctan(grade))
    ny, nx = int(np.shape(z)[0]), int(np.shape(z)[1])
    out = np.full((ny, nx), np.nan)
    rows = slice(0 if top else 1, ny - (0 if bottom else 1))
    cols = slice(0 if left else 1, nx - (0 if right else 1))
    out[rows, cols] = inner
    result: Floats = out
    return result


def slope(elevation: Any, step: Tuple[float, float], heading_deg: Optional[float]) -> Any:
    """The slope of ``elevation`` (a NumPy or Dask array, metres) in degrees, the same
    array type; a Dask array's chunks are computed with a one-cell overlap."""
    da = dask_array()
    if da is not None and isinstance(elevation, da.Array):
        def block(z: Floats, block_info: Any = None) -> Floats:
            location = block_info[0]["array-location"]
            shape = block_info[0]["shape"]
            edges = (location[0][0] == 0, location[0][1] == shape[0],
                     location[1][0] == 0, location[1][1] == shape[1])
            return slope_block(z, edges, step, heading_deg)

        return elevation.astype(np.float64).map_overlap(
            block, depth=1, boundary="none", dtype=np.float64, meta=np.empty((0, 0)))
    return slope_block(np.asarray(elevation, dtype=np.float64), (True,) * 4, step, heading_deg)
