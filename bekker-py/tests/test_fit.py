"""The soil fits against ``bdtm fit KIND FILE --format json`` for the example measurement
files: the command's JSON is the oracle, the points handed over as arrays."""

import csv
import math
from pathlib import Path
from typing import Any, Dict, List

import numpy
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import bekker
from conftest import EXAMPLES, bdtm_json

MEASUREMENTS = EXAMPLES / "measurements"


def columns(path: Path) -> Dict[str, List[float]]:
    """The file's columns by header name (its `#` comment lines left out)."""
    lines = [line for line in path.read_text().splitlines() if line and not line.startswith("#")]
    rows = list(csv.DictReader(lines))
    assert rows, path
    return {name: [float(row[name]) for row in rows] for name in rows[0]}


def expected(kind: str, path: Path, units: str) -> Any:
    return bdtm_json("fit", kind, str(path), "--units", units, "--format", "json")


@pytest.mark.parametrize(
    ("name", "units"), [("plates.csv", "imperial"), ("plates-si.csv", "si")]
)
def test_fit_bevameter_is_bdtm_fit_bevameter(name: str, units: str) -> None:
    path = MEASUREMENTS / name
    c = columns(path)
    got = bekker.fit_bevameter(c["plate_width"], c["pressure"], c["sinkage"], units=units)
    assert got == expected("bevameter", path, units)
    # numpy arrays are read as the lists are.
    width, pressure, sinkage = (numpy.array(c[k]) for k in ("plate_width", "pressure", "sinkage"))
    assert bekker.fit_bevameter(width, pressure, sinkage, units=units) == got


def test_fit_mohr_coulomb_is_bdtm_fit_mohr_coulomb() -> None:
    path = MEASUREMENTS / "shear-box.csv"
    c = columns(path)
    got = bekker.fit_mohr_coulomb(c["normal_pressure"], c["shear_strength"], units="imperial")
    assert got == expected("mohr-coulomb", path, "imperial")
    assert 29 < got["friction_angle_deg"] < 31


def test_fit_shear_curve_is_bdtm_fit_shear() -> None:
    path = MEASUREMENTS / "shear-curve.csv"
    c = columns(path)
    got = bekker.fit_shear_curve(c["displacement"], c["shear_stress"], units="imperial")
    assert got == expected("shear", path, "imperial")
    # The same numbers read as SI are another fit, as bdtm fit --units si reads them.
    assert bekker.fit_shear_curve(c["displacement"], c["shear_stress"]) == expected("shear", path, "si")


def test_a_bad_point_is_named_by_its_argument_and_index() -> None:
    c = columns(MEASUREMENTS / "plates.csv")
    sinkage = list(c["sinkage"])
    sinkage[3] = -1.0
    with pytest.raises(bekker.InputError) as raised:
        bekker.fit_bevameter(c["plate_width"], c["pressure"], sinkage, units="imperial")
    assert raised.value.field == "sinkage[3]"
    assert str(raised.value).startswith("sinkage[3] = -1 is out of range: allowed (0, inf)")
    with pytest.raises(bekker.InputError) as raised:
        bekker.fit_bevameter(c["plate_width"], c["pressure"], sinkage[:-1], units="imperial")
    assert raised.value.field == "sinkage"
    with pytest.raises(bekker.InputError) as raised:
        bekker.fit_mohr_coulomb([], [])
    assert raised.value.field == "normal_stress"
    with pytest.raises(bekker.InputError) as raised:
        bekker.fit_mohr_coulomb("123", [1.0, 2.0, 3.0])  # type: ignore[arg-type]
    assert raised.value.field == "normal_stress"
    with pytest.raises(bekker.InputError) as raised:
        bekker.fit_mohr_coulomb([1.0, 2.0], [1.0, 2.0], units="metric")
    assert raised.value.field == "units"


def numbers(value: Any) -> List[float]:
    """Every number in a fit's JSON."""
    if isinstance(value, dict):
        return [n for v in value.values() for n in numbers(v)]
    if isinstance(value, list):
        return [n for v in value for n in numbers(v)]
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        return [float(value)]
    return []


points = st.lists(
    st.tuples(st.floats(allow_nan=True, allow_infinity=True), st.floats(allow_nan=True, allow_infinity=True)),
    max_size=12,
)


@settings(max_examples=200, deadline=None)
@given(points)
def test_any_points_give_a_finite_fit_or_an_input_error(data: List[Any]) -> None:
    """Whatever the numbers (NaN, infinities, negatives, none), a fit is finite or refused
    with InputError: never another exception, never a panic."""
    x = [p[0] for p in data]
    y = [p[1] for p in data]
    for fit in (bekker.fit_mohr_coulomb, bekker.fit_shear_curve):
        try:
            result = fit(x, y)
        except bekker.InputError as error:
            assert error.field
            continue
        assert all(math.isfinite(n) for n in numbers(result)), result
