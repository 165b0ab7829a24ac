"""``route``: the path across a mobility map that maximises the probability of crossing."""

from __future__ import annotations

from typing import Any, List, Optional, Tuple

import numpy as np
import numpy.typing as npt

from bekker._errors import InputError
from bekker.maps import _grid


class Route:
    """A route across a mobility map, or why there is none.

    ``path``: the cells' centres ``(x, y)`` in metres from the start to the goal (an array of
    shape (cells, 2)), None where there is no route; ``cells``: their (y index, x index);
    ``probability``: the product of the cells' P(GO) along the path, in [0, 1] (0 without a
    route); ``reason``: why there is no route (None where there is one). A Route is true
    where it has a path.
    """

    def __init__(self, path: Optional[npt.NDArray[np.float64]], cells: List[Tuple[int, int]],
                 probability: float, reason: Optional[str]) -> None:
        self.path = path
        self.cells = cells
        self.probability = probability
        self.reason = reason

    def __bool__(self) -> bool:
        return self.path is not None

    def __repr__(self) -> str:
        if self.path is None:
            return f"Route(None, reason={self.reason!r})"
        return f"Route({len(self.cells)} cells, probability={self.probability:.6g})"


def _cell(ds: Any, point: Tuple[float, float], name: str) -> Tuple[int, int]:
    """The (y index, x index) of the cell whose centre is nearest ``point`` (x, y) in metres,
    else an ``InputError`` for a point off the map by more than half a cell."""
    try:
        x, y = float(point[0]), float(point[1])
    except (TypeError, ValueError, IndexError):
        raise InputError(f"{name} = {point!r}: expected (x, y) in metres", name) from None
    index = []
    for value, axis in ((y, "y"), (x, "x")):
        coordinate = np.asarray(ds[axis], dtype=np.float64)
        step = abs(_grid.spacing(coordinate, axis))
        i = int(np.argmin(np.abs(coordinate - value)))
        if not abs(coordinate[i] - value) <= step / 2:
            raise InputError(f"{name} = {point!r}: {axis} = {value:g} m lies off the map "
                             f"([{coordinate.min():g}, {coordinate.max():g}] m)", name)
        index.append(i)
    return index[0], index[1]


def route(mobility_map: Any, start: Tuple[float, float], goal: Tuple[float, float],
          vehicle: str) -> Route:
    """The path from ``start`` to ``goal`` (each ``(x, y)`` in metres, the nearest cell's
    centre taken) across ``mobility_map`` (a result of ``mobility``) that maximises the
    probability of crossing for ``vehicle``: the least sum of −ln P(GO) weighted by the step
    length (scikit-image's ``graph.MCP_Geometric``, eight neighbours, the grid's spacing),
    with the product of the P(GO) of the path's cells recomputed from the path. Cells with
    P(GO) = 0 or no value are impassable; a cell with P(GO) = 1 costs only a floor of 1e-9 a
    cell's length, which makes the shortest of equally likely paths the one returned. A
    Route without a path, with its reason, when the start or the goal is impassable or no
    path has P > 0.
    """
    from skimage.graph import MCP_Geometric

    if "p_go" not in getattr(mobility_map, "data_vars", ()):
        raise InputError("mobility_map: expected a result of bekker.maps.mobility", "mobility_map")
    names = [str(v) for v in mobility_map["vehicle"].values]
    if vehicle not in names:
        raise InputError(f"vehicle = {vehicle!r}: the map has {', '.join(names)}", "vehicle")
    p = np.asarray(mobility_map["p_go"].sel(vehicle=vehicle).transpose("y", "x").values,
                   dtype=np.float64)
    a, b = _cell(mobility_map, start, "start"), _cell(mobility_map, goal, "goal")
    passable = np.isfinite(p) & (p > 0.0)
    for name, at in (("start", a), ("goal", b)):
        if not passable[at]:
            return Route(None, [], 0.0, f"the {name} cell {at} has P(GO) = {p[at]:g}")
    sampling = (abs(_grid.spacing(mobility_map["y"], "y")),
                abs(_grid.spacing(mobility_map["x"], "x")))
    # −ln P ≥ 0, plus a floor of 1e-9 a cell's length: without it every path through cells of
    # P(GO) = 1 costs 0, and the search may return one that wanders across them. The floor
    # prefers the shortest of equally likely paths, and moves a path's cost by 1e-9 a step (a
    # path of 10^5 steps by 1e-4 of −ln P), too little to trade probability for length.
    # Impassable cells get −1, which MCP_Geometric never enters.
    costs = np.full(p.shape, -1.0)
    costs[passable] = -np.log(p[passable]) + 1e-9 / min(sampling)
    graph = MCP_Geometric(costs, fully_connected=True, sampling=sampling)
    cumulative, _ = graph.find_costs([a], [b])
    if not np.isfinite(cumulative[b]):
        return Route(None, [], 0.0, f"no path of P(GO) > 0 joins {a} to {b}")
    cells = [(int(i), int(j)) for i, j in graph.traceback(b)]
    x = np.asarray(mobility_map["x"], dtype=np.float64)
    y = np.asarray(mobility_map["y"], dtype=np.float64)
    path = np.array([[x[j], y[i]] for i, j in cells])
    probability = float(np.prod([p[c] for c in cells]))
    return Route(path, cells, probability, None)
