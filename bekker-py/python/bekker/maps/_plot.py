"""The picture of a mobility map: P(GO) of each vehicle side by side, on one colour scale,
with each vehicle's route drawn on its panel."""

from __future__ import annotations

from typing import Any, Mapping, Optional

import numpy as np


def figure(mobility_map: Any, routes: Optional[Mapping[str, Any]] = None,
           title: Optional[str] = None) -> Any:
    """A matplotlib Figure of ``mobility_map``'s P(GO), a panel a vehicle (x and y in km, a
    colour bar of P(GO) from 0 to 1), with ``routes`` (vehicle name to ``Route``) drawn on
    their vehicle's panel with the route's probability in the legend."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = [str(v) for v in mobility_map["vehicle"].values]
    fig, axes = plt.subplots(1, len(names), figsize=(5.2 * len(names) + 1.2, 5.0),
                             sharey=True, constrained_layout=True, squeeze=False)
    x = np.asarray(mobility_map["x"], dtype=np.float64) / 1000.0
    y = np.asarray(mobility_map["y"], dtype=np.float64) / 1000.0
    image = None
    for ax, name in zip(axes[0], names):
        p = np.asarray(mobility_map["p_go"].sel(vehicle=name).transpose("y", "x").values)
        image = ax.pcolormesh(x, y, p, vmin=0.0, vmax=1.0, cmap="viridis", shading="nearest")
        route = (routes or {}).get(name)
        if route:
            ax.plot(route.path[:, 0] / 1000.0, route.path[:, 1] / 1000.0, color="#ff3b30",
                    linewidth=2.2, label=f"best route, P(cross) = {route.probability:.3g}")
            ax.plot(route.path[[0, -1], 0] / 1000.0, route.path[[0, -1], 1] / 1000.0, "o",
                    color="white", markeredgecolor="black", markersize=7, label="start and goal")
            ax.legend(loc="lower right", fontsize=10, framealpha=0.9)
        ax.set_title(name, fontsize=13)
        ax.set_xlabel("x (km)", fontsize=11)
        ax.set_aspect("equal")
    axes[0][0].set_ylabel("y (km)", fontsize=11)
    assert image is not None
    bar = fig.colorbar(image, ax=axes[0].tolist(), shrink=0.9)
    bar.set_label("P(GO): probability that DP > 0", fontsize=11)
    if title:
        fig.suptitle(title, fontsize=13)
    return fig
