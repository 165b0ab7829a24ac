"""A stochastic mobility map: P(GO) of the golden case's tracked and wheeled vehicles at
3000 lb (examples/maps/heavy-golden.toml) over a synthetic 2 km x 2 km terrain (patches of
four catalogue soils, a fractal elevation), with each vehicle's likeliest route from near the
south-west corner to near the north-east one drawn on its map.

    python examples/python/mobility_map.py [docs/maps_pgo.png [CELLS]]

CELLS (default 200) cells a side of 2000 / CELLS metres; 100 samples a cell.
"""
import sys
from pathlib import Path

import bekker
import bekker.maps as maps
from bekker.maps._plot import figure

cells = int(sys.argv[2]) if len(sys.argv) > 2 else 200
resolution = 2000.0 / cells
scenario = bekker.Scenario.from_file(Path(__file__).parents[1] / "maps" / "heavy-golden.toml")
terrain = maps.synthetic_terrain((cells, cells), resolution, seed=4)
m = maps.mobility(terrain, scenario, samples=100, seed=1)
start, goal = (150.0, 150.0), (1850.0, 1850.0)  # metres, inside the corners
routes = {name: maps.route(m, start, goal, name) for name in scenario.vehicles}
for name, route in routes.items():
    print(f"{name}: mean P(GO) = {float(m['p_go'].sel(vehicle=name).mean()):.3f}, {route}")
title = (f"P(GO) at 3000 lb over a synthetic {cells} x {cells} terrain of {resolution:g} m cells "
         "(100 samples a cell)")
figure(m, routes, title).savefig(sys.argv[1] if len(sys.argv) > 1 else "maps_pgo.png", dpi=110)
