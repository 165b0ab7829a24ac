"""``bekker.evaluate`` where every input is one value: the dicts are walked in Rust
(``bekker-py/src/scalars.rs``), not turned into JSON. That path must give exactly what the
general path gives for the same inputs, which is held to ``bekker.run`` element by element
in ``test_evaluate.py``: the oracle here is the general path itself, reached by giving one
of the values as a 0-d NumPy array (which the walk hands back)."""

import collections
import json
import math
from typing import Any, Dict, Optional, Tuple

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import bekker
from bekker import _bekker
from conftest import EXAMPLES

Tables = Tuple[Dict[str, Any], Dict[str, Any], Dict[str, Any]]

FILES = ["spreadsheet.toml", "spreadsheet-si.toml", "example2-sand-vehicles.toml",
         "rover-lete-sand.toml", "lrv-lunar.toml", "every-key.toml"]


def tables_of(name: str, index: int = 0) -> Tuple[Tables, str]:
    scenario = bekker.Scenario.from_file(EXAMPLES / name)
    tree = json.loads(scenario.to_json())
    return (tree["vehicle"][index], tree["soil"], tree["operating"]), scenario.units


def general(tables: Tables) -> Tables:
    """The same inputs with the slip as a 0-d array: the walk hands the call to the general
    path, whose broadcast shape is still ()."""
    vehicle, soil, operating = tables
    return vehicle, soil, {**operating, "slip": np.array(operating["slip"])}


def outcome(tables: Tables, units: str, errors: str) -> Tuple[Optional[Dict[str, Any]],
                                                              Optional[Tuple[str, str]]]:
    """The rows of a call, or the message and field it raised."""
    try:
        return bekker.evaluate(*tables, units=units, errors=errors), None
    except bekker.InputError as error:
        return None, (str(error), error.field)


def assert_same(fast: Dict[str, Any], slow: Dict[str, Any]) -> None:
    """The same keys in the same order, every value the same bits (NaN where refused)."""
    assert list(fast) == list(slow)
    for key in fast:
        assert type(fast[key]) is type(slow[key]), key
        assert np.asarray(fast[key]).tobytes() == np.asarray(slow[key]).tobytes(), key


def scaled(values: Dict[str, Any], keys: Tuple[str, ...], factors: Any) -> Dict[str, Any]:
    out = dict(values)
    for key, factor in zip(keys, factors):
        if isinstance(out.get(key), (int, float)) and not isinstance(out[key], bool):
            out[key] = out[key] * factor
    return out


@settings(max_examples=40, deadline=None)
@given(name=st.sampled_from(FILES), errors=st.sampled_from(["raise", "nan"]),
       factors=st.lists(st.floats(-0.5, 2.5), min_size=12, max_size=12),
       whole=st.booleans())
def test_a_scalar_call_is_the_general_paths_to_the_bit(
    name: str, errors: str, factors: Any, whole: bool
) -> None:
    """Soil, operating and vehicle values scaled across and beyond their ranges (negative
    ones too), some given as integers: the walk's rows, refusals and messages are the
    general path's, bit for bit."""
    (vehicle, soil, operating), units = tables_of(name)
    soil = scaled(soil, ("cohesion", "friction_angle_deg", "kc", "kphi", "n", "k1", "k2",
                         "shear_modulus_k", "cone_depth"), factors[:9])
    operating = scaled(operating, ("slip", "x"), factors[9:11])
    vehicle = scaled(vehicle, ("weight",), factors[11:])
    if whole:
        # Integers where the scenario file has numbers: the walk writes them as the
        # general path's JSON does.
        soil = {k: int(round(v)) if isinstance(v, float) and k != "n" else v
                for k, v in soil.items()}
    tables = (vehicle, soil, operating)
    fast, slow = outcome(tables, units, errors), outcome(general(tables), units, errors)
    if fast[0] is not None and slow[0] is not None:
        assert_same(fast[0], slow[0])
    else:
        assert fast == slow


def test_the_walk_takes_plain_values_and_hands_back_the_rest() -> None:
    """The walk takes Python's numbers, strings, flags and nested dicts and NumPy's float64
    scalars; it hands anything else back to the general path (None), which converts or
    refuses it, and an element it would refuse while errors are raised."""
    (vehicle, soil, operating), units = tables_of("spreadsheet.toml")

    def walked(v: Any = vehicle, s: Any = soil, o: Any = operating, nan: bool = False) -> bool:
        return _bekker.evaluate_scalars(v, s, o, units, None, nan) is not None

    assert walked()
    assert walked(s={**soil, "kphi": np.float64(3.0)})
    assert walked(v={**vehicle, "wes": {**vehicle["wes"], "horsepower": 15}})
    for hand_back in [np.array([3.0]), np.array(3.0), np.int64(3), math.nan, math.inf,
                      None, 2**60, [3.0]]:
        assert not walked(s={**soil, "kphi": hand_back}), hand_back
    assert not walked(s={**soil, 1: 2.0})
    assert not walked(s=collections.OrderedDict(soil))
    assert not walked(s=None)
    assert _bekker.evaluate_scalars(vehicle, soil, operating, "metric", None, False) is None
    refused = {**soil, "kphi": -1.0}
    assert not walked(s=refused)
    assert walked(s=refused, nan=True)
    with pytest.raises(bekker.InputError) as error:
        bekker.evaluate(vehicle, refused, operating, units=units)
    assert error.value.field == "soil.kphi"


def test_a_scalar_call_gives_numpy_scalars() -> None:
    """Every input one value: each row a NumPy float64 and ``valid`` a NumPy bool, as a
    NumPy ufunc gives for scalars; the spreadsheet's sinkage (its printed 0.5887 in, eq. 22)
    and the general path's rows."""
    (vehicle, soil, operating), units = tables_of("spreadsheet.toml")
    out = bekker.evaluate(vehicle, soil, operating, units=units, errors="nan")
    assert all(type(v) is np.float64 for k, v in out.items() if k != "valid")
    assert type(out["valid"]) is np.bool_ and out["valid"]
    assert abs(out["sinkage"] - 0.5886546290452669) < 1e-12
    assert_same(out, bekker.evaluate(*general((vehicle, soil, operating)), units=units,
                                     errors="nan"))


def test_keys_made_afresh_on_every_call_are_each_their_own() -> None:
    """A caller whose keys are new string objects on every call (built, not literals), with
    names of the same length taking turns at the same positions, more calls than the walk
    keeps keys for: every call is the general path's for its own keys."""
    (vehicle, soil, operating), units = tables_of("spreadsheet.toml")

    def built(name: str) -> str:
        return "".join(list(name))

    for turn in range(300):
        # kc, k1 and k2 (and x and n) change places: a stale key would give another row.
        a, b, c = [("kc", "k1", "k2"), ("k1", "k2", "kc"), ("k2", "kc", "k1")][turn % 3]
        values = {a: 20.0 + turn % 5, b: 0.3 + 0.01 * (turn % 7), c: 2.0 + 0.1 * (turn % 3)}
        fresh_soil = {built(k): v for k, v in soil.items() if k not in ("kc", "k1", "k2")}
        fresh_soil.update({built(k): v for k, v in values.items()})
        tables = (vehicle, fresh_soil, {built(k): v for k, v in operating.items()})
        fast, slow = outcome(tables, units, "nan"), outcome(general(tables), units, "nan")
        assert fast[0] is not None and slow[0] is not None
        assert_same(fast[0], slow[0])


def nested(depth: int) -> Dict[str, Any]:
    value: Any = 1.0
    for _ in range(depth):
        value = {"a": value}
    return {"horsepower": 15, "deep": value}


@pytest.mark.parametrize("errors", ["raise", "nan"])
def test_unusual_plain_values_are_the_general_paths(errors: str) -> None:
    """What a caller may well give, each against the general path: integers where the
    operating point, the vehicle and its WES data have numbers, -0.0, a flag where a number
    belongs, unicode and quoted keys and strings, a vehicle with no name and an empty one, a
    string the reader refuses, more keys than the walk keeps, a key longer than it keeps,
    dicts nested deeper than any table and one that holds itself, units that are no str."""
    (vehicle, soil, operating), units = tables_of("spreadsheet.toml")
    unnamed = {k: v for k, v in vehicle.items() if k != "name"}
    many = {**soil, **{f"extra_{i}": float(i) for i in range(600)}}
    selfish: Dict[str, Any] = {**vehicle}
    selfish["wes"] = selfish
    cases = [
        ({**vehicle, "weight": 900, "wes": {**vehicle["wes"], "horsepower": 15}}, soil,
         {"slip": 0.2, "x": 9}),
        (vehicle, {**soil, "cohesion": -0.0}, operating),
        (vehicle, {**soil, "kphi": True}, operating),
        ({**vehicle, "name": "tr\u00e4ck \"1\"\n"}, soil, operating),
        (vehicle, {**soil, "k\u00e9y": 1.0}, operating),
        (unnamed, soil, operating),
        ({}, soil, operating),
        ({**vehicle, "kind": "hovercraft"}, soil, operating),
        (vehicle, many, operating),
        (vehicle, {**soil, "k" * 100: 1.0}, operating),
        ({**vehicle, "wes": nested(5)}, soil, operating),
        ({**vehicle, "wes": nested(200)}, soil, operating),
        (selfish, soil, operating),
    ]
    for tables in cases:
        fast, slow = outcome(tables, units, errors), outcome(general(tables), units, errors)
        if fast[0] is not None and slow[0] is not None:
            assert_same(fast[0], slow[0])
        else:
            assert fast == slow, tables[0].get("name")
    for bad in [None, 1, b"si", "metric"]:
        with pytest.raises(bekker.InputError) as error:
            bekker.evaluate(vehicle, soil, operating, units=bad)  # type: ignore[arg-type]
        assert error.value.field == "units"


def test_a_bad_dict_is_named_before_a_bad_thread_count() -> None:
    (vehicle, soil, operating), units = tables_of("spreadsheet.toml")
    with pytest.raises(bekker.InputError) as error:
        bekker.evaluate(vehicle, {1: 2.0}, operating, units=units,  # type: ignore[dict-item]
                        threads=-1)
    assert error.value.field == "soil"
    with pytest.raises(bekker.InputError) as error:
        bekker.evaluate(vehicle, soil, operating, units=units, threads=-1)
    assert error.value.field == "threads"
