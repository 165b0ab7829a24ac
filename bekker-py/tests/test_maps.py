"""``bekker.maps`` against its oracles: each cell of a map is ``bekker.risk`` of that cell's
own scenario file with the cell's seed, number for number; the map is the same in one chunk,
in 64 x 64 chunks and on a two-process ``LocalCluster``; the slope of a plane is its known
gradient; routes are checked on rasters whose best path is derived by hand."""

import importlib
import json
import math
import subprocess
import sys
import warnings
from pathlib import Path
from typing import Any, Dict, Tuple

import numpy as np
import pytest
import xarray as xr

import bekker
import bekker.maps as maps
from conftest import EXAMPLES, ROOT

# rioxarray 0.19 multiplies affine transforms with `*`, which affine deprecates: its noise,
# not this package's.
pytestmark = pytest.mark.filterwarnings("ignore:Use `@` matmul:PendingDeprecationWarning")

HEAVY = EXAMPLES / "maps" / "heavy-golden.toml"
MASK = (1 << 64) - 1


def splitmix64(x: int) -> int:
    """One output of SplitMix64 seeded with ``x`` (Steele, Lea and Flood 2014: the state
    advanced by the golden gamma, then the two xor-shift-multiply rounds)."""
    z = (x + 0x9E3779B97F4A7C15) & MASK
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & MASK
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & MASK
    return z ^ (z >> 31)


def test_cell_seed_is_splitmix64_of_the_seed_plus_splitmix64_of_the_index() -> None:
    """The documented formula, written here from SplitMix64's definition."""
    for seed, index in [(0, 0), (1, 0), (0, 1), (2**64 - 1, 12345), (42, 2**40 + 7)]:
        expected = splitmix64((seed + splitmix64(index)) & MASK)
        assert maps.cell_seed(seed, index) == expected
    with pytest.raises(bekker.InputError) as error:
        maps.cell_seed(-1, 0)
    assert error.value.field == "seed"


def cell_scenario(scenario: bekker.Scenario, terrain: xr.Dataset, m: xr.Dataset,
                  iy: int, ix: int) -> bekker.Scenario:
    """The scenario file of cell (iy, ix) written afresh: the soil keys of the terrain at the
    cell, the map's slope there, and its spreads as [uncertainty] entries after the
    scenario's own, in the terrain's order (how the map adds them)."""
    tree: Dict[str, Any] = json.loads(scenario.to_json())
    for name, variable in terrain.data_vars.items():
        value = float(variable.values[iy, ix])
        key, _, kind = str(name).rpartition("_")
        if name in maps.SOIL_KEYS:
            tree["soil"][name] = value
        elif kind == "cv":
            tree["uncertainty"][f"soil.{key}"] = {"dist": "lognormal", "cv": value}
        elif kind == "sd":
            tree["uncertainty"][f"soil.{key}"] = {"dist": "normal", "sd": value}
    tree["operating"]["slope_deg"] = float(m["slope_deg"].values[iy, ix])
    return bekker.Scenario.from_json(json.dumps(tree))


def test_twenty_random_cells_are_bekker_risk_of_their_own_scenario() -> None:
    """Cell (iy, ix) is bekker.risk(its scenario, samples, cell_seed(seed, iy * nx + ix),
    sobol=False): P(GO), its Wilson interval, the 5/50/95 % quantiles of DP/W and P(VCI1)."""
    scenario = bekker.Scenario.from_file(HEAVY)
    terrain = maps.synthetic_terrain((9, 8), 40.0, seed=4)
    m = maps.mobility(terrain, scenario, samples=60, seed=11)
    ny, nx = 9, 8
    picks = np.random.default_rng(0).choice(ny * nx, size=20, replace=False)
    seen = set()
    for index in picks:
        iy, ix = divmod(int(index), nx)
        report = bekker.risk(cell_scenario(scenario, terrain, m, iy, ix), samples=60,
                             seed=maps.cell_seed(11, iy * nx + ix), sobol=False)
        for v, vehicle in enumerate(report["vehicles"]):
            q = vehicle["quantiles"]["dp_per_weight"]
            expected = {
                "p_go": vehicle["p_go"], "p_go_low": vehicle["p_go_interval"][0],
                "p_go_high": vehicle["p_go_interval"][1], "dp_per_weight_q05": q["5"],
                "dp_per_weight_q50": q["50"], "dp_per_weight_q95": q["95"],
                "p_vci1": vehicle["p_vci1"],
            }
            for name, value in expected.items():
                assert float(m[name].values[v, iy, ix]) == value, (iy, ix, name)
            seen.add(vehicle["p_go"])
    # The cells differ (a map of one number would not test the cells' own inputs).
    assert len(seen) > 3


def chunked_maps(terrain: xr.Dataset, scenario: bekker.Scenario) -> Dict[str, xr.Dataset]:
    """The map of ``terrain`` computed at once, in one Dask chunk and in 64 x 64 chunks."""
    run = dict(samples=10, seed=5)
    return {
        "numpy": maps.mobility(terrain, scenario, **run),
        "one chunk": maps.mobility(terrain.chunk({"y": -1, "x": -1}), scenario, **run)
        .compute(scheduler="sync"),
        "64 x 64": maps.mobility(terrain.chunk({"y": 64, "x": 64}), scenario, **run)
        .compute(scheduler="threads"),
    }


def test_the_map_does_not_depend_on_the_chunks_or_the_scheduler() -> None:
    """One chunk, 64 x 64 chunks (four tasks over 70 x 68 cells) and a LocalCluster of two
    processes give the same arrays, to the bit (NaN where NaN)."""
    # dask.distributed is untyped: held as Any.
    distributed: Any = importlib.import_module("dask.distributed")
    scenario = bekker.Scenario.from_file(HEAVY)
    terrain = maps.synthetic_terrain((70, 68), 20.0, seed=2)
    results = chunked_maps(terrain, scenario)
    lazy = maps.mobility(terrain.chunk({"y": 64, "x": 64}), scenario, samples=10, seed=5)
    assert lazy["p_go"].data.npartitions == 4
    with distributed.LocalCluster(n_workers=2, processes=True, threads_per_worker=1,
                                  dashboard_address=None) as cluster, distributed.Client(cluster):
        results["cluster"] = lazy.compute()
    reference = results.pop("numpy")
    for how, result in results.items():
        for name in reference.data_vars:
            np.testing.assert_array_equal(result[name].values, reference[name].values,
                                          err_msg=f"{how}: {name}")
    assert np.isfinite(reference["p_go"].values).all()


def plane(shape: Tuple[int, int], step: Tuple[float, float], gradient: Tuple[float, float]
          ) -> xr.Dataset:
    """A terrain whose elevation is the plane z = a x + b y (a, b = ``gradient``), on a grid
    of ``step`` (dy, dx) metres, y decreasing as a north-up raster's does."""
    ny, nx = shape
    x = np.arange(nx) * step[1]
    y = 1000.0 - np.arange(ny) * step[0]
    z = gradient[0] * x[None, :] + gradient[1] * y[:, None]
    kphi = np.full(shape, 3.0)
    return xr.Dataset({"elevation": (("y", "x"), z), "kphi": (("y", "x"), kphi)},
                      coords={"y": y, "x": x})


def test_the_slope_of_a_plane_is_its_gradient_everywhere() -> None:
    """z = 0.1 x - 0.05 y: the steepest slope is atan(hypot(0.1, 0.05)) = 6.3794°, at every
    cell, edges included; along the gradient's heading (atan2(0.1, -0.05) from north, the
    uphill direction) the same; the opposite way is downhill, which counts as level."""
    scenario = bekker.Scenario.from_file(HEAVY)
    terrain = plane((20, 24), (5.0, 4.0), (0.1, -0.05))
    expected = math.degrees(math.atan(math.hypot(0.1, 0.05)))
    for t in (terrain, terrain.chunk({"y": 7, "x": 5})):
        m = maps.mobility(t, scenario, samples=10)
        np.testing.assert_allclose(m["slope_deg"].values, expected, rtol=1e-12)
    uphill = math.degrees(math.atan2(0.1, -0.05))
    m = maps.mobility(terrain, scenario, samples=10, heading_deg=uphill)
    np.testing.assert_allclose(m["slope_deg"].values, expected, rtol=1e-12)
    m = maps.mobility(terrain, scenario, samples=10, heading_deg=uphill + 180.0)
    np.testing.assert_array_equal(m["slope_deg"].values, 0.0)
    # Downhill counts as level: the map of a flat terrain of the same cells, to the bit.
    flat = maps.mobility(plane((20, 24), (5.0, 4.0), (0.0, 0.0)), scenario, samples=10)
    for name in maps.OUTPUTS:
        np.testing.assert_array_equal(m[name].values, flat[name].values, err_msg=name)
    # The grade resistance W sin θ lowers each sample's DP/W, so every cell's median.
    steep = maps.mobility(terrain, scenario, samples=10)
    assert (steep["dp_per_weight_q50"].values < flat["dp_per_weight_q50"].values).all()


def test_no_data_and_out_of_range_cells_are_nan_and_counted() -> None:
    """A NaN kφ and the raster's no-data value (-9999) are cells without data; a kφ of -1 is
    out of range: NaN in every output, counted, the first refused cell named in a warning."""
    scenario = bekker.Scenario.from_file(HEAVY)
    terrain = maps.synthetic_terrain((5, 6), 10.0, seed=3)
    kphi = terrain["kphi"].values.copy()
    kphi[1, 1] = np.nan
    kphi[4, 0] = -9999.0
    kphi[2, 3] = -1.0
    terrain["kphi"] = (("y", "x"), kphi, {"_FillValue": -9999.0})
    with pytest.warns(RuntimeWarning, match=r"1 cell\(s\) refused.*y index 2, x index 3.*kphi"):
        m = maps.mobility(terrain, scenario, samples=10)
    assert m.attrs["refused_cells"] == 1 and m.attrs["no_data_cells"] == 2
    for iy, ix in [(1, 1), (4, 0), (2, 3)]:
        for name in list(maps.OUTPUTS) + ["slope_deg", "best_vehicle"]:
            assert np.isnan(m[name].values[..., iy, ix]).all(), (iy, ix, name)
    assert bool(m["refused"].values[2, 3]) and int(m["refused"].sum()) == 1
    assert np.isfinite(m["p_go"].values).sum() == 2 * (30 - 3)


def refusing_terrain() -> xr.Dataset:
    """A 70 x 68 synthetic terrain with cells the map cannot analyse, in three of the four
    64 x 64 chunks: kφ NaN at (1, 1) and at the raster's no-data value -9999 at (66, 2) (no
    data); kφ = -1 at (3, 65) and at (65, 10) and a friction angle of 95° at (69, 67), out of
    [0, 90] (refused). Row-major, (3, 65) comes first: index 3 · 68 + 65 = 269, before
    (65, 10)'s 4430 and (69, 67)'s 4759."""
    terrain: xr.Dataset = maps.synthetic_terrain((70, 68), 20.0, seed=2)
    kphi = terrain["kphi"].values.copy()
    kphi[1, 1] = np.nan
    kphi[66, 2] = -9999.0
    kphi[3, 65] = -1.0
    kphi[65, 10] = -1.0
    terrain["kphi"] = (("y", "x"), kphi, {"_FillValue": -9999.0})
    terrain["friction_angle_deg"].values[69, 67] = 95.0
    return terrain


def test_a_lazy_map_counts_and_names_its_refusals_as_the_eager_map_does() -> None:
    """The eager map and the lazy ones (64 x 64 chunks, one chunk) have the same counts (3
    refused, 2 without data: `refusing_terrain`), the same one warning naming the first
    refused cell, given when the lazy map is made (before it is computed; computing it warns
    no more), and the same numbers."""
    scenario = bekker.Scenario.from_file(HEAVY)
    terrain = refusing_terrain()
    expected = r"3 cell\(s\) refused.*\(y index 3, x index 65\) at x = 1310 m, y = 1330 m:.*kphi"
    with pytest.warns(RuntimeWarning, match=expected) as eager_warnings:
        eager = maps.mobility(terrain, scenario, samples=10, seed=5)
    assert len(eager_warnings) == 1
    assert eager.attrs["refused_cells"] == 3 and eager.attrs["no_data_cells"] == 2
    assert int(eager["refused"].sum()) == 3 and not bool(eager["failed"].any())
    for chunks in ({"y": 64, "x": 64}, {"y": -1, "x": -1}):
        with pytest.warns(RuntimeWarning, match=expected) as lazy_warnings:
            lazy = maps.mobility(terrain.chunk(chunks), scenario, samples=10, seed=5)
        assert [str(w.message) for w in lazy_warnings] == [str(eager_warnings[0].message)]
        assert {k: lazy.attrs[k] for k in ("refused_cells", "no_data_cells")} == {
            "refused_cells": 3, "no_data_cells": 2}
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            computed = lazy.compute(scheduler="sync")
        for name in eager.data_vars:
            np.testing.assert_array_equal(computed[name].values, eager[name].values,
                                          err_msg=f"{chunks}: {name}")


def test_a_cell_whose_samples_cannot_be_drawn_is_failed_not_refused() -> None:
    """A friction angle normal with sd 12,000° (about 90 / (12,000 · sqrt(2π)) = 3.0e-3 of
    it in [0, 90]) and θm's a0 = 0.43 with sd 300 (about 1.3e-3 in (0, 1)): each alone is
    allowed (a distribution needs 1e-3 in range), so the cell is not refused, but a draw
    lands in both ranges with a chance of about 4e-6, so its samples cannot be drawn (10,000
    tries a sample): the run fails it. It is NaN, marked in ``failed``, named in a warning
    of its own, and counted in neither attribute."""
    scenario = bekker.Scenario.from_file(HEAVY)
    terrain = maps.synthetic_terrain((3, 4), 10.0, seed=3)
    friction_sd = np.full((3, 4), 2.0)
    friction_sd[1, 2] = 12_000.0
    a0_sd = np.full((3, 4), 0.01)
    a0_sd[1, 2] = 300.0
    terrain["friction_angle_deg_sd"] = (("y", "x"), friction_sd)
    terrain["theta_m_a0"] = (("y", "x"), np.full((3, 4), 0.43))
    terrain["theta_m_a0_sd"] = (("y", "x"), a0_sd)
    with pytest.warns(RuntimeWarning, match=r"1 cell\(s\) failed.*\(y index 1, x index 2\).*"
                      "no sample inside the allowed ranges"):
        m = maps.mobility(terrain, scenario, samples=10)
    assert m.attrs["refused_cells"] == 0 and m.attrs["no_data_cells"] == 0
    assert bool(m["failed"].values[1, 2]) and int(m["failed"].sum()) == 1
    assert not bool(m["refused"].any())
    assert np.isnan(m["p_go"].values[:, 1, 2]).all()
    assert np.isfinite(m["p_go"].values).sum() == 2 * (12 - 1)
    # A lazy map cannot know it when it is made (no warning then); its chunk's run names it.
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        lazy = maps.mobility(terrain.chunk({"y": 2, "x": 2}), scenario, samples=10)
    assert lazy.attrs["refused_cells"] == 0 and lazy.attrs["no_data_cells"] == 0
    with pytest.warns(RuntimeWarning, match=r"\(y index 1, x index 2\) failed"):
        computed = lazy.compute(scheduler="sync")
    for name in m.data_vars:
        np.testing.assert_array_equal(computed[name].values, m[name].values, err_msg=name)


def test_soil_classes_are_their_soils_laid_out_cell_by_cell() -> None:
    """A soil_class layer whose classes are a catalogue soil with a spread ({"catalogue":
    "dry-sand-lll", "kphi_cv": 0.3}: in an imperial scenario the catalogue's own values,
    bekker.soils(), with the paper's K1 = 0.3 1/in and K2 = 2 that the converter writes out
    with them) and a table gives the map of the terrain with those values written cell by
    cell, to the bit; a cell of a class the mapping leaves out (7) has no data."""
    scenario = bekker.Scenario.from_file(HEAVY)
    codes = np.array([[1, 1, 2], [2, 1, 7], [2, 2, 1]], dtype=float)
    sand = next(s for s in bekker.soils() if s["name"] == "dry-sand-lll")
    sand = {**{k: sand[k] for k in ("cohesion", "friction_angle_deg", "kc", "kphi", "n")},
            "k1": 0.3, "k2": 2.0, "kphi_cv": 0.3}
    clay = {"cohesion": 0.6, "friction_angle_deg": 13.0, "kc": 12.0, "kphi": 16.0, "n": 0.5,
            "k1": 0.3, "k2": 2.0, "kphi_cv": 0.3}
    coords = {"y": [20.0, 10.0, 0.0], "x": [0.0, 10.0, 20.0]}
    soils = {"1": {"catalogue": "dry-sand-lll", "kphi_cv": 0.3}, "2": clay}
    classed = xr.Dataset({"soil_class": (("y", "x"), codes, {"soils": json.dumps(soils)})},
                         coords=coords)
    written = {key: (("y", "x"), np.where(codes == 7, np.nan,
                                          np.where(codes == 1, sand[key], clay[key])))
               for key in sand}
    a = maps.mobility(classed, scenario, samples=10)
    b = maps.mobility(xr.Dataset(written, coords=coords), scenario, samples=10)
    for name in maps.OUTPUTS:
        np.testing.assert_array_equal(a[name].values, b[name].values, err_msg=name)
    assert np.isnan(a["p_go"].values[:, 1, 2]).all() and a.attrs["no_data_cells"] == 1
    # A class without the other's kφ cv is refused: every class gives the same keys.
    classed["soil_class"].attrs["soils"] = json.dumps({**soils, "1": "dry-sand-lll"})
    with pytest.raises(bekker.InputError, match="same keys"):
        maps.mobility(classed, scenario, samples=10)
    classed["soil_class"].attrs["soils"] = json.dumps({**soils, "1": "dry-sand"})
    with pytest.raises(bekker.InputError, match='no catalogue soil named "dry-sand"'):
        maps.mobility(classed, scenario, samples=10)


def test_a_terrain_the_map_cannot_read_is_an_input_error() -> None:
    scenario = bekker.Scenario.from_file(HEAVY)
    terrain = maps.synthetic_terrain((4, 4), 10.0, seed=3)
    with pytest.raises(bekker.InputError) as error:
        maps.mobility(terrain.assign(kpih=terrain["kphi"]), scenario)
    assert error.value.field == "terrain.kpih"
    si = bekker.Scenario.from_file(EXAMPLES / "spreadsheet-si.toml")
    with pytest.raises(bekker.InputError, match="imperial units"):
        maps.mobility(terrain, si)
    with pytest.raises(bekker.InputError) as error:
        maps.mobility(terrain.assign_coords(x=[0.0, 1.0, 3.0, 4.0]), scenario)
    assert error.value.field == "terrain.x"
    with pytest.raises(bekker.InputError) as error:
        maps.mobility(terrain, scenario, samples=5)
    assert error.value.field == "samples"
    # Variables laid out (x, y) are the same map as (y, x): each is read by its dimensions.
    np.testing.assert_array_equal(
        maps.mobility(terrain.transpose("x", "y"), scenario, samples=10)["p_go"].values,
        maps.mobility(terrain, scenario, samples=10)["p_go"].values)


def test_a_map_and_its_terrain_round_trip_through_geotiff(tmp_path: Path) -> None:
    """A terrain written as GeoTIFFs with a CRS reads back with that CRS, transform and
    values, and its map's P(GO) writes back with them (a band a vehicle)."""
    pytest.importorskip("rioxarray")
    scenario = bekker.Scenario.from_file(HEAVY)
    terrain = maps.synthetic_terrain((6, 5), 30.0, seed=8).drop_vars("soil_patch")
    terrain = terrain.rio.write_crs("EPSG:32633")
    files = []
    for name in terrain.data_vars:
        path = tmp_path / f"{name}.tif"
        terrain[name].rio.to_raster(path)
        files.append(path)
    opened = maps.open_terrain(files)
    assert opened.rio.crs == terrain.rio.crs
    assert opened.rio.transform() == terrain.rio.transform()
    for name in terrain.data_vars:
        np.testing.assert_array_equal(opened[name].values, terrain[name].values)
    # One multi-band file whose bands are named reads as the same variables.
    stack = terrain[["kc", "kphi", "elevation"]].to_array("band")
    stack.attrs["long_name"] = ("kc", "kphi", "elevation")
    stack.rio.to_raster(tmp_path / "stack.tif")
    bands = maps.open_terrain(tmp_path / "stack.tif")
    assert list(bands.data_vars) == ["kc", "kphi", "elevation"]
    for name in bands.data_vars:
        np.testing.assert_array_equal(bands[name].values, terrain[name].values)
    m = maps.mobility(opened, scenario, samples=10)
    out = tmp_path / "pgo.tif"
    m["p_go"].rio.to_raster(out)
    back = maps.open_terrain(out)
    assert back.rio.crs == terrain.rio.crs
    assert back.rio.transform() == terrain.rio.transform()
    np.testing.assert_array_equal(back[list(back.data_vars)[0]].values, m["p_go"].values[0])


def hand_map(p: Any) -> xr.Dataset:
    """A map of P(GO) ``p`` (one vehicle, "v") on a 1 m grid, as ``mobility`` lays one out."""
    p = np.asarray(p, dtype=np.float64)
    ny, nx = p.shape
    return xr.Dataset({"p_go": (("vehicle", "y", "x"), p[None])},
                      coords={"vehicle": ["v"], "y": np.arange(ny, dtype=float)[::-1],
                              "x": np.arange(nx, dtype=float)})


def test_route_takes_the_detour_whose_crossing_is_likeliest() -> None:
    """Row y = 1 is start (P = 1), a cell of P = 0.1, goal (P = 1); row y = 0 holds cells of
    0.95. MCP_Geometric's cost of a step is its length times the mean of its cells' −ln P:
    straight on, 1·(0 + 2.303)/2 + 1·(2.303 + 0)/2 = 2.303; by the middle cell below,
    √2·(0 + 0.0513)/2 twice = 0.0725; by the three cells below, more (each extra step adds
    0.0513). So the route is start, (row 1, col 1), goal, with P = 1 · 0.95 · 1 = 0.95."""
    m = hand_map([[1.0, 0.1, 1.0], [0.95, 0.95, 0.95]])
    r = maps.route(m, (0.0, 1.0), (2.0, 1.0), "v")
    assert r and r.cells == [(0, 0), (1, 1), (0, 2)]
    assert r.probability == pytest.approx(0.95, rel=1e-15)
    assert r.path is not None
    np.testing.assert_array_equal(r.path, [[0.0, 1.0], [1.0, 0.0], [2.0, 1.0]])


def test_route_is_none_with_a_reason_when_nothing_crosses() -> None:
    """With the middle column at P = 0 (impassable) no path joins the two sides; a start
    at P = 0 has no route either."""
    m = hand_map([[1.0, 0.0, 1.0], [0.95, 0.0, 0.95]])
    r = maps.route(m, (0.0, 1.0), (2.0, 1.0), "v")
    assert not r and r.path is None and r.probability == 0.0
    assert r.reason is not None and "no path" in r.reason
    r = maps.route(m, (1.0, 1.0), (2.0, 1.0), "v")
    assert not r and r.reason is not None and "start" in r.reason
    with pytest.raises(bekker.InputError) as error:
        maps.route(m, (0.0, 5.0), (2.0, 1.0), "v")
    assert error.value.field == "start"


def test_synthetic_terrain_is_deterministic_for_a_seed() -> None:
    """The same seed gives the same terrain, another seed another; the elevation's RMS slope
    (by np.gradient) is tan 6°, as it is scaled to be."""
    a = maps.synthetic_terrain((32, 40), 25.0, seed=9)
    b = maps.synthetic_terrain((32, 40), 25.0, seed=9)
    c = maps.synthetic_terrain((32, 40), 25.0, seed=10)
    xr.testing.assert_identical(a, b)
    assert not np.array_equal(a["elevation"].values, c["elevation"].values)
    gy, gx = np.gradient(a["elevation"].values, 25.0)
    assert math.sqrt(float(np.mean(gx**2 + gy**2))) == pytest.approx(math.tan(math.radians(6)))
    assert set(np.unique(a["soil_patch"].values)) <= {0, 1, 2, 3}
    assert len(np.unique(a["soil_patch"].values)) > 1


def test_the_command_writes_the_map_as_a_geotiff_and_a_picture(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """python -m bekker.maps writes P(GO), a band a vehicle, equal to mobility() of the same
    terrain; it refuses to write over an input."""
    pytest.importorskip("rioxarray")
    terrain = maps.synthetic_terrain((6, 7), 30.0, seed=1).drop_vars("soil_patch")
    terrain = terrain.rio.write_crs("EPSG:32633")
    files = []
    for name in ("kphi", "kc", "elevation"):
        files.append(str(tmp_path / f"{name}.tif"))
        terrain[name].rio.to_raster(files[-1])
    out, png = tmp_path / "pgo.tif", tmp_path / "map.png"
    command = [sys.executable, "-m", "bekker.maps", *files, "--scenario", str(HEAVY),
               "--out", str(out), "--png", str(png), "--samples", "10", "--chunk", "4"]
    result = subprocess.run(command, capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    expected = maps.mobility(terrain[["kphi", "kc", "elevation"]],
                             bekker.Scenario.from_file(HEAVY), samples=10)
    written = maps.open_terrain(out)
    bands = [written[name].values for name in written.data_vars]
    np.testing.assert_array_equal(np.stack(bands), expected["p_go"].values)
    # In this process (the command's own main), which saves a second start of Python.
    from bekker.maps.__main__ import main

    assert main(command[3:-6] + ["--out", files[0]]) == 2
    assert "it is an input" in capsys.readouterr().err


def test_the_mobility_map_example_draws_its_figure(tmp_path: Path) -> None:
    """examples/python/mobility_map.py (the README's picture) runs, at 16 cells a side, and
    writes its PNG; each vehicle's line names its route."""
    figure = tmp_path / "maps.png"
    script = EXAMPLES / "python" / "mobility_map.py"
    done = subprocess.run([sys.executable, str(script), str(figure), "16"], capture_output=True,
                          text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    assert figure.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    lines = done.stdout.splitlines()
    assert [line.split(":")[0] for line in lines] == ["tracked", "wheeled"]
    assert all("Route(" in line for line in lines)


def test_the_readmes_maps_example_prints_what_it_shows() -> None:
    """The README's Mobility maps example, run from the repository's root, prints exactly
    what the README shows under it."""
    readme = (ROOT / "README.md").read_text()
    section = readme.split("\n## Mobility maps\n", 1)[1].split("\n## ", 1)[0]
    assert '```sh\npip install "./bekker-py[maps]"\n```' in section
    code = section.split("```python\n", 1)[1].split("```", 1)[0]
    shown = section.split("```python\n", 1)[1].split("```text\n", 1)[1].split("```", 1)[0]
    printed = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True,
                             text=True, timeout=600)
    assert printed.returncode == 0, printed.stderr
    assert printed.stdout == shown


def test_import_bekker_imports_none_of_the_maps_extra() -> None:
    """``import bekker`` must work without the extra: it loads none of its packages."""
    code = ("import sys, bekker; heavy = ['xarray', 'dask', 'rioxarray', 'skimage']; "
            "print([m for m in heavy if m in sys.modules])")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                            check=True)
    assert result.stdout.strip() == "[]"
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert maps.mobility.__doc__ and "cell_seed" in maps.mobility.__doc__
