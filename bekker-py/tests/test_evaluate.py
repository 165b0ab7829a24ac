"""``bekker.evaluate`` against ``bekker.run`` element by element: each element of the broadcast
inputs is one scenario file, whose report (``bdtm run``'s JSON, which ``test_run.py`` holds
``bekker.run`` to) is the oracle for that element's rows, its refusal and its message."""

import json
import threading
import time
from pathlib import Path
from typing import Any, Dict, List, Mapping, Optional, Tuple

import numpy as np
import numpy.typing as npt
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import bekker
from conftest import EXAMPLES, Tables, tables_of

def units_of(path: Path) -> str:
    return bekker.Scenario.from_file(path).units


def element(tables: Tables, index: Tuple[int, ...]) -> Tables:
    """The scalar tables of element ``index`` of broadcast inputs."""

    def at(values: Mapping[str, Any]) -> Dict[str, Any]:
        out: Dict[str, Any] = {}
        for key, value in values.items():
            if isinstance(value, Mapping):
                out[key] = at(value)
            elif isinstance(value, (np.ndarray, list)):
                # NumPy's broadcasting: the array's axes are the index's last ones, and an
                # axis of length 1 repeats its one value.
                array = np.asarray(value, dtype=np.float64)
                tail = index[len(index) - array.ndim:] if array.ndim else ()
                own = tuple(0 if d == 1 else i for i, d in zip(tail, array.shape))
                out[key] = float(array[own])
            else:
                out[key] = value
        return out

    vehicle, soil, operating = tables
    return at(vehicle), at(soil), at(operating)


def report_rows(tables: Tables, units: str) -> Dict[str, float]:
    """``bekker.run``'s rows (and its rows beyond the spreadsheet) of one element's
    scenario; raises ``InputError`` where the report refuses it."""
    vehicle, soil, operating = tables
    vehicle = {"name": "vehicle", **vehicle}
    text = json.dumps({"units": units, "soil": soil, "operating": operating, "vehicle": [vehicle]})
    report = bekker.run(bekker.Scenario.from_json(text)).to_dict()
    rows = report["vehicles"][0]
    return {**rows["rows"], **rows["beyond"]}


def close(a: float, b: float) -> bool:
    return abs(a - b) <= 1e-12 * max(abs(a), abs(b), 1e-300)


def assert_elements(tables: Tables, units: str, out: Mapping[str, npt.NDArray[Any]],
                    indices: List[Tuple[int, ...]]) -> int:
    """Each element at ``indices`` of ``out`` is the report of its own scenario: every row
    to 1e-12, refused (NaN, not valid) exactly where the report refuses it. Returns how many
    the report took."""
    taken = 0
    for index in indices:
        try:
            expected: Optional[Dict[str, float]] = report_rows(element(tables, index), units)
        except bekker.InputError:
            expected = None
        if "valid" in out:
            assert bool(out["valid"][index]) == (expected is not None), index
        for key, values in out.items():
            if key == "valid":
                continue
            got = float(values[index])
            if expected is None:
                assert np.isnan(got), (index, key)
            else:
                assert close(got, expected[key]), (index, key, got, expected[key])
        taken += expected is not None
    return taken


def every_index(shape: Tuple[int, ...]) -> List[Tuple[int, ...]]:
    return [tuple(int(i) for i in ix) for ix in np.ndindex(*shape)]


@pytest.mark.parametrize("path", ["spreadsheet.toml", "spreadsheet-si.toml",
                                  "example2-sand-vehicles.toml", "rover-lete-sand.toml",
                                  "lrv-lunar.toml"])
def test_random_soils_are_the_report_of_each_element(path: str) -> None:
    """Seven soil values drawn independently for each of 40 elements, on every vehicle of
    the example: each element is its scenario's report, in its units."""
    file = EXAMPLES / path
    units = units_of(file)
    scenario = json.loads(bekker.Scenario.from_file(file).to_json())
    rng = np.random.default_rng(7)
    for index in range(len(scenario["vehicle"])):
        vehicle, soil, operating = tables_of(file, index)
        soil = dict(soil)
        for key in ("cohesion", "friction_angle_deg", "kc", "kphi", "k1", "k2"):
            if isinstance(soil.get(key), (int, float)) and soil[key] > 0:
                soil[key] = soil[key] * rng.uniform(0.5, 1.5, 40)
        soil["n"] = rng.uniform(0.5, 1.3, 40)
        out = bekker.evaluate(vehicle, soil, operating, units=units, errors="nan")
        taken = assert_elements((vehicle, soil, operating), units, out, every_index((40,)))
        assert taken > 30


def test_mixed_shapes_broadcast_as_numpy_broadcasts() -> None:
    """kphi (3, 1), the weight (4,), the slip (2, 1, 1) and a scalar n: shape (2, 3, 4), and
    every element is its own scenario's report."""
    vehicle, soil, operating = tables_of(EXAMPLES / "spreadsheet.toml")
    vehicle = {**vehicle, "weight": np.array([300.0, 600.0, 900.0, 1200.0])}
    soil = {**soil, "kphi": np.array([[1.0], [3.0], [9.0]])}
    operating = {**operating, "slip": np.array([[[0.1]], [[0.3]]])}
    out = bekker.evaluate(vehicle, soil, operating, units="imperial")
    assert all(v.shape == (2, 3, 4) for v in out.values())
    taken = assert_elements((vehicle, soil, operating), "imperial", out, every_index((2, 3, 4)))
    assert taken == 24
    # The spreadsheet's printed element: kphi 3, 900 lb, slip 0.2 is not in this grid, but
    # kphi 3 at 900 lb has the spreadsheet's sinkage (eq. 22: slip does not enter).
    assert close(float(out["sinkage"][0, 1, 2]), 0.5886546290452669)


def test_a_scalar_call_is_the_report_of_its_scenario() -> None:
    vehicle, soil, operating = tables_of(EXAMPLES / "spreadsheet.toml")
    out = bekker.evaluate(vehicle, soil, operating, units="imperial")
    assert all(v.shape == () for v in out.values())
    assert assert_elements((vehicle, soil, operating), "imperial", out, [()]) == 1


def test_wes_values_and_janosi_k_as_arrays_rebuild_the_scenario() -> None:
    """Keys that are neither soil lanes nor PATHs (a WES value, Janosi's K, the cone depth)
    may be arrays too: each element is still its own scenario."""
    vehicle, soil, operating = tables_of(EXAMPLES / "spreadsheet.toml")
    vehicle = {**vehicle, "wes": {**vehicle["wes"], "horsepower": np.array([5.0, 15.0, 40.0])}}
    soil = {**soil, "shear_modulus_k": np.array([[1.0], [2.0]]), "cone_depth": 2.0}
    out = bekker.evaluate(vehicle, soil, operating, units="imperial")
    assert out["vci_1"].shape == (2, 3)
    assert assert_elements((vehicle, soil, operating), "imperial", out, every_index((2, 3))) == 6


def test_calls_in_turn_are_each_their_own_scenario() -> None:
    """The package keeps the scenarios it read last (by their text): calls in turn with
    another WES value, another kphi or another weight are each their own scenario's report,
    whatever was read before."""
    vehicle, soil, operating = tables_of(EXAMPLES / "spreadsheet.toml")
    for hp, kphi, weight in [(15.0, 3.0, 900.0), (40.0, 3.0, 900.0), (15.0, 5.0, 900.0),
                             (15.0, 3.0, 700.0), (15.0, 3.0, 900.0)]:
        tables = ({**vehicle, "weight": weight, "wes": {**vehicle["wes"], "horsepower": hp}},
                  {**soil, "kphi": kphi}, operating)
        out = bekker.evaluate(*tables, units="imperial")
        assert assert_elements(tables, "imperial", out, [()]) == 1


def test_si_and_imperial_give_the_same_configuration() -> None:
    """The SI example is the imperial spreadsheet converted: the same rows, converted."""
    imperial = bekker.evaluate(*tables_of(EXAMPLES / "spreadsheet.toml"), units="imperial")
    si = bekker.evaluate(*tables_of(EXAMPLES / "spreadsheet-si.toml"), units="si")
    # 1 lb = 4.4482216152605 N (exact by definition of the pound-force).
    assert abs(float(si["drawbar_pull"]) / float(imperial["drawbar_pull"]) - 4.4482216152605) < 1e-6
    assert abs(float(si["dp_per_weight"]) - float(imperial["dp_per_weight"])) < 1e-9


def test_a_bad_element_is_named_with_its_index() -> None:
    vehicle, soil, operating = tables_of(EXAMPLES / "spreadsheet.toml")
    kphi = np.full(20, 3.0)
    kphi[17] = -1.0
    with pytest.raises(bekker.InputError) as error:
        bekker.evaluate(vehicle, {**soil, "kphi": kphi}, operating, units="imperial")
    assert str(error.value).startswith("soil.kphi[17] = -1 is out of range: allowed [0, inf)")
    assert error.value.field == "soil.kphi"
    width = np.full((2, 3), 3.0)
    width[1, 2] = -3.0
    with pytest.raises(bekker.InputError) as error:
        bekker.evaluate({**vehicle, "width": width}, soil, operating, units="imperial")
    assert str(error.value).startswith("vehicle.width[1, 2] = -3 is out of range: allowed (0, inf)")
    assert error.value.field == "vehicle.width"


def test_the_first_bad_element_is_named_wherever_it_is() -> None:
    """The first refused element in C order, among 5,000 (three tasks of 2,048), wherever
    it falls against the blocks of 256 the search goes by, with later ones refused too, each
    alone in its block (so that a search that missed one would name a later one)."""
    vehicle, soil, operating = tables_of(EXAMPLES / "spreadsheet.toml")
    for first in (0, 255, 256, 257, 2047, 2048, 4999):
        kphi = np.full(5000, 3.0)
        kphi[first] = -1.0
        kphi[first + 300::300] = -2.0
        with pytest.raises(bekker.InputError) as error:
            bekker.evaluate(vehicle, {**soil, "kphi": kphi}, operating, units="imperial")
        assert str(error.value).startswith(f"soil.kphi[{first}] = -1 is out of range"), first


def test_arguments_of_the_wrong_kind_and_sizes_past_memory_are_named() -> None:
    vehicle, soil, operating = tables_of(EXAMPLES / "spreadsheet.toml")
    cases: List[Tuple[Dict[str, Any], str, str]] = [
        ({"rows": 5}, "rows", "rows = 5 is out of range: allowed a row key or a list"),
        ({"units": np.array("si")}, "units", "units = array('si'"),
        ({"errors": np.array("nan")}, "errors", "errors = array('nan'"),
    ]
    for options, field, start in cases:
        with pytest.raises(bekker.InputError) as error:
            bekker.evaluate(vehicle, soil, operating, **{"units": "imperial", **options})
        assert error.value.field == field and str(error.value).startswith(start), options
    # NaN and infinities in an array, named as the reader names one in a file.
    kphi = np.array([1.0, np.nan, 3.0])
    with pytest.raises(bekker.InputError) as error:
        bekker.evaluate(vehicle, {**soil, "kphi": kphi}, operating, units="imperial")
    assert str(error.value) == "soil.kphi[1] = NaN is out of range: allowed a finite number"
    slip = np.array([[0.2], [np.inf]])
    with pytest.raises(bekker.InputError) as error:
        bekker.evaluate(vehicle, {**soil, "kphi": np.array([1.0, 2.0])},
                        {**operating, "slip": slip}, units="imperial")
    assert str(error.value) == "operating.slip[1, 0] = inf is out of range: allowed a finite number"
    with pytest.raises(bekker.InputError) as error:
        bekker.evaluate(vehicle, {**soil, "kphi": np.ones((1,) * 33)}, operating, units="imperial")
    assert error.value.field == "soil.kphi" and "allowed at most 32" in str(error.value)
    # 2^40 elements of 25 rows: 200 TiB, more than any address space holds. NumPy's own
    # MemoryError, as np.zeros raises it, and no panic.
    with pytest.raises(MemoryError):
        bekker.evaluate(vehicle, {**soil, "kphi": np.ones((2**20, 1))},
                        {**operating, "slip": np.full((1, 2**20), 0.2)}, units="imperial")


def test_errors_nan_marks_the_refused_elements() -> None:
    vehicle, soil, operating = tables_of(EXAMPLES / "spreadsheet.toml")
    kphi = np.array([3.0, -1.0, 0.0, 2.0])
    kc = np.array([20.0, 20.0, 0.0, 20.0])
    out = bekker.evaluate(vehicle, {**soil, "kphi": kphi, "kc": kc}, operating,
                          units="imperial", errors="nan")
    assert out["valid"].tolist() == [True, False, False, True]
    assert np.isnan(out["sinkage"][1]) and np.isnan(out["drawbar_pull"][2])
    assert_elements((vehicle, {**soil, "kphi": kphi, "kc": kc}, operating), "imperial", out,
                    every_index((4,)))


def test_the_rows_do_not_depend_on_which_elements_are_refused() -> None:
    """The first element refused (its weight, then its kphi, out of range): the rows are
    still every row the vehicle gives; every element refused: only "valid", and NaN rows
    where rows are asked for."""
    vehicle, soil, operating = tables_of(EXAMPLES / "spreadsheet.toml")
    whole = bekker.evaluate(vehicle, soil, operating, units="imperial")
    weights = {**vehicle, "weight": np.array([-5.0, 900.0])}
    out = bekker.evaluate(weights, soil, operating, units="imperial", errors="nan")
    assert list(out) == [*whole, "valid"] and out["valid"].tolist() == [False, True]
    kphi = {**soil, "kphi": np.array([-1.0, 3.0])}
    out = bekker.evaluate(vehicle, kphi, operating, units="imperial", errors="nan")
    assert list(out) == [*whole, "valid"] and out["valid"].tolist() == [False, True]
    nothing = {**vehicle, "weight": np.array([-5.0, -1.0])}
    out = bekker.evaluate(nothing, soil, operating, units="imperial", errors="nan")
    assert list(out) == ["valid"] and not out["valid"].any()
    out = bekker.evaluate(nothing, soil, operating, units="imperial", errors="nan",
                          rows=["sinkage"])
    assert np.isnan(out["sinkage"]).all()


def test_nan_in_an_array_is_a_refused_element() -> None:
    vehicle, soil, operating = tables_of(EXAMPLES / "spreadsheet.toml")
    out = bekker.evaluate(vehicle, {**soil, "kphi": np.array([3.0, np.nan])}, operating,
                          units="imperial", errors="nan")
    assert out["valid"].tolist() == [True, False]
    with pytest.raises(bekker.InputError) as error:
        bekker.evaluate({**vehicle, "weight": np.array([900.0, np.inf])}, soil, operating,
                        units="imperial")
    assert error.value.field == "vehicle.weight"
    assert "vehicle.weight[1]" in str(error.value)


def test_unknown_keys_rows_and_shapes_are_refused() -> None:
    vehicle, soil, operating = tables_of(EXAMPLES / "spreadsheet.toml")
    with pytest.raises(bekker.InputError) as error:
        bekker.evaluate({**vehicle, "weigth": 900}, soil, operating, units="imperial")
    assert "weigth is not a known key; did you mean weight?" in str(error.value)
    with pytest.raises(bekker.InputError) as error:
        bekker.evaluate(vehicle, soil, operating, units="imperial", rows=["sinkag"])
    assert 'did you mean "sinkage"?' in str(error.value) and error.value.field == "rows"
    with pytest.raises(bekker.InputError) as error:
        bekker.evaluate(vehicle, soil, operating, units="imperial", rows=["max_slope_deg"])
    assert "bekker.run gives every row" in str(error.value)
    with pytest.raises(bekker.InputError) as error:
        bekker.evaluate({**vehicle, "weight": np.ones(3) * 900}, {**soil, "kphi": np.ones(4)},
                        operating, units="imperial")
    assert "cannot be broadcast" in str(error.value)
    with pytest.raises(bekker.InputError) as error:
        bekker.evaluate(vehicle, soil, operating, units="metric")
    assert error.value.field == "units"
    with pytest.raises(bekker.InputError) as error:
        bekker.evaluate(vehicle, soil, operating, units="imperial", errors="ignore")
    assert error.value.field == "errors"


def test_arrays_of_strings_or_complex_numbers_are_refused() -> None:
    vehicle, soil, operating = tables_of(EXAMPLES / "spreadsheet.toml")
    with pytest.raises(bekker.InputError) as error:
        bekker.evaluate({**vehicle, "kind": ["track", "wheeled"]}, soil, operating,
                        units="imperial")
    assert "only numbers may be arrays" in str(error.value) and error.value.field == "vehicle.kind"
    with pytest.raises(bekker.InputError) as error:
        bekker.evaluate(vehicle, {**soil, "kphi": np.array([1 + 2j])}, operating,
                        units="imperial")
    assert "complex" in str(error.value) and error.value.field == "soil.kphi"
    one = bekker.evaluate(vehicle, soil, operating, units="imperial", rows="sinkage")
    assert list(one) == ["sinkage"]


def test_rows_selects_and_empty_arrays_give_empty_rows() -> None:
    vehicle, soil, operating = tables_of(EXAMPLES / "spreadsheet.toml")
    out = bekker.evaluate(vehicle, {**soil, "kphi": np.linspace(1, 5, 5)}, operating,
                          units="imperial", rows=["sinkage", "dp_per_weight"])
    assert list(out) == ["sinkage", "dp_per_weight"]
    empty = bekker.evaluate(vehicle, {**soil, "kphi": np.zeros((0, 3))}, operating,
                            units="imperial", rows=["sinkage"])
    assert empty["sinkage"].shape == (0, 3)


def test_non_contiguous_and_integer_arrays_read_as_floats() -> None:
    vehicle, soil, operating = tables_of(EXAMPLES / "spreadsheet.toml")
    wide = np.linspace(1.0, 10.0, 20)
    strided = bekker.evaluate(vehicle, {**soil, "kphi": wide[::2]}, operating, units="imperial")
    copied = bekker.evaluate(vehicle, {**soil, "kphi": wide[::2].copy()}, operating,
                             units="imperial")
    assert all(np.array_equal(strided[k], copied[k]) for k in copied)
    whole = bekker.evaluate(vehicle, {**soil, "kphi": np.array([1, 3])}, operating,
                            units="imperial")
    assert close(float(whole["sinkage"][1]), 0.5886546290452669)


def test_threads_give_the_numbers_of_one_thread() -> None:
    vehicle, soil, operating = tables_of(EXAMPLES / "spreadsheet.toml")
    rng = np.random.default_rng(3)
    soil = {**soil, "kphi": rng.uniform(0.5, 9.0, 20_000), "k1": rng.uniform(0.1, 1.0, 20_000)}
    one = bekker.evaluate(vehicle, soil, operating, units="imperial", threads=1)
    two = bekker.evaluate(vehicle, soil, operating, units="imperial", threads=2)
    every = bekker.evaluate(vehicle, soil, operating, units="imperial")
    for key in one:
        assert np.array_equal(one[key], two[key]) and np.array_equal(one[key], every[key])
    with pytest.raises(bekker.InputError) as error:
        bekker.evaluate(vehicle, soil, operating, units="imperial", threads=-1)
    assert error.value.field == "threads"


def test_the_gil_is_released_while_it_computes() -> None:
    """A Python thread counts while one long evaluate runs: it could not if the call held
    the GIL. Judged by the counter's progress during the call, not by the call's time."""
    vehicle, soil, operating = tables_of(EXAMPLES / "spreadsheet.toml")
    rng = np.random.default_rng(1)
    n = 2_000_000
    soil = {**soil, "kphi": rng.uniform(0.5, 9.0, n), "n": rng.uniform(0.5, 1.2, n),
            "k1": rng.uniform(0.1, 1.0, n)}
    count = [0]
    done = threading.Event()

    def counter() -> None:
        while not done.is_set():
            count[0] += 1
            time.sleep(0)

    thread = threading.Thread(target=counter)
    thread.start()
    try:
        time.sleep(0.05)
        before = count[0]
        bekker.evaluate(vehicle, soil, operating, units="imperial", threads=1)
        during = count[0] - before
    finally:
        done.set()
        thread.join()
    assert during > 100, during


vary = st.sampled_from(["scalar", "row", "column"])


@settings(max_examples=25, deadline=None)
@given(kphi=vary, weight=vary, slip=vary, n=vary, seed=st.integers(0, 2**32 - 1))
def test_any_broadcast_of_the_golden_case_is_the_report_of_each_element(
    kphi: str, weight: str, slip: str, n: str, seed: int
) -> None:
    """Each of four inputs a scalar, a (1, 3) row or a (2, 1) column, values drawn across
    and beyond their ranges: every element is its scenario's report or its refusal."""
    rng = np.random.default_rng(seed)
    vehicle, soil, operating = tables_of(EXAMPLES / "spreadsheet.toml")

    def value(how: str, low: float, high: float) -> Any:
        if how == "scalar":
            return float(rng.uniform(low, high))
        return rng.uniform(low, high, (1, 3) if how == "row" else (2, 1))

    soil = {**soil, "kphi": value(kphi, -0.5, 10.0), "n": value(n, 0.01, 1.5)}
    vehicle = {**vehicle, "weight": value(weight, -50.0, 3000.0)}
    operating = {**operating, "slip": value(slip, -0.1, 1.0)}
    out = bekker.evaluate(vehicle, soil, operating, units="imperial", errors="nan")
    shape = out["valid"].shape
    assert_elements((vehicle, soil, operating), "imperial", out, every_index(shape))


def test_the_payload_study_example_draws_its_figure(tmp_path: Path) -> None:
    """examples/python/payload_study.py runs as the README shows it and writes its PNG."""
    import os
    import subprocess
    import sys

    figure = tmp_path / "payload.png"
    script = EXAMPLES / "python" / "payload_study.py"
    done = subprocess.run([sys.executable, str(script), str(figure)], capture_output=True,
                          text=True, timeout=600, env={**os.environ, "MPLBACKEND": "Agg"})
    assert done.returncode == 0, done.stderr
    assert figure.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
