"""``bekker.risk`` against ``bdtm risk``: the command's JSON is the oracle, every number but
the run's timing (``seconds``, ``samples_per_second``), which no two runs share."""

import threading
import time
from typing import Any, Dict, List

import numpy as np
import pytest

import bekker
from conftest import EXAMPLES, bdtm, bdtm_json

UNCERTAIN = EXAMPLES / "uncertain-clay.toml"
TIMING = ("seconds", "samples_per_second")


def untimed(value: Any) -> Any:
    """``value`` without its timing entries, at any depth."""
    if isinstance(value, dict):
        return {k: untimed(v) for k, v in value.items() if k not in TIMING}
    if isinstance(value, list):
        return [untimed(v) for v in value]
    return value


def test_risk_is_bdtm_risk() -> None:
    """risk(samples=2000, seed=3) is bdtm risk --samples 2000 --seed 3 --format json."""
    expected = bdtm_json("risk", str(UNCERTAIN), "--samples", "2000", "--seed", "3", "--format", "json")
    got = bekker.risk(bekker.Scenario.from_file(UNCERTAIN), samples=2000, seed=3)
    assert set(TIMING) <= set(got)
    assert untimed(got) == untimed(expected)
    assert got["vehicles"] and got["evaluations"] > 0


def test_without_sobol_and_on_one_thread_it_is_bdtm_risk_no_sobol() -> None:
    """sobol=False is --no-sobol; one thread gives the numbers of the global pool."""
    scenario = bekker.Scenario.from_file(UNCERTAIN)
    expected = bdtm_json(
        "risk", str(UNCERTAIN), "--samples", "500", "--seed", "7", "--no-sobol", "--format", "json"
    )
    for threads in (None, 1, 0):
        got = bekker.risk(scenario, samples=500, seed=7, sobol=False, threads=threads)
        assert untimed(got) == untimed(expected), threads


def test_a_design_grid_is_bdtm_risk_vary() -> None:
    """vary={PATH: (START, END, COUNT)} is --vary PATH=START..END:COUNT, the last axis fastest."""
    expected = bdtm_json(
        "risk", str(UNCERTAIN), "--samples", "200", "--seed", "3",
        "--vary", "vehicle.weight=5000..40000:3", "--vary", "operating.slip=0.1..0.3:2",
        "--format", "json",
    )
    vary = {"vehicle.weight": (5000, 40000, 3), "operating.slip": (0.1, 0.3, 2)}
    got = bekker.risk(bekker.Scenario.from_file(UNCERTAIN), samples=200, seed=3, vary=vary)
    assert len(got["grid"]) == 6
    assert untimed(got) == untimed(expected)


def test_a_design_grid_takes_arrays_of_evenly_spaced_values() -> None:
    """vary={PATH: np.linspace(START, END, COUNT)} is the grid of (START, END, COUNT); values
    that are not evenly spaced are refused (the grid's axes are START..END:COUNT)."""
    scenario = bekker.Scenario.from_file(UNCERTAIN)
    tuples = {"vehicle.weight": (5000, 40000, 3), "operating.slip": (0.1, 0.3, 2)}
    arrays = {"vehicle.weight": np.linspace(5000, 40000, 3), "operating.slip": [0.1, 0.3]}
    by_tuple = bekker.risk(scenario, samples=100, seed=5, vary=tuples)
    by_array = bekker.risk(scenario, samples=100, seed=5, vary=arrays)
    assert untimed(by_array) == untimed(by_tuple)
    with pytest.raises(bekker.InputError) as error:
        bekker.risk(scenario, samples=100, seed=5, vary={"vehicle.weight": [5000, 6000, 9000]})
    assert "not evenly spaced" in str(error.value) and error.value.field == "vary"


def cli_error(*args: str) -> str:
    """What bdtm risk prints after ``bdtm: error: ``."""
    printed = bdtm("risk", *args, check=False)
    assert printed.returncode == 2
    prefix = "bdtm: error: "
    assert printed.stderr.startswith(prefix)
    return printed.stderr[len(prefix):].rstrip("\n")


def test_errors_say_what_bdtm_risk_says_of_the_same_input() -> None:
    """The option is named as an argument (samples, not --samples; vary["PATH"], not --vary
    "SPEC"), the rest of the message is the command's."""
    scenario = bekker.Scenario.from_file(UNCERTAIN)
    with pytest.raises(bekker.InputError) as raised:
        bekker.risk(scenario, samples=5)
    assert raised.value.field == "samples"
    assert "--" + str(raised.value) == cli_error(str(UNCERTAIN), "--samples", "5")
    with pytest.raises(bekker.InputError) as raised:
        bekker.risk(scenario, samples=-5)
    assert raised.value.field == "samples"
    for spec, axis in [("vehicle.wieght=1..2:2", (1, 2, 2)), ("vehicle.weight=1..2:0", (1, 2, 0))]:
        path = spec.split("=")[0]
        with pytest.raises(bekker.InputError) as raised:
            bekker.risk(scenario, samples=100, vary={path: axis})
        assert raised.value.field == "vary"
        cli = cli_error(str(UNCERTAIN), "--samples", "100", "--vary", spec)
        assert str(raised.value).split(": ", 1)[1] == cli.split(": ", 1)[1]
        assert str(raised.value).startswith(f'vary["{path}"]: ')
    certain = EXAMPLES / "spreadsheet.toml"
    with pytest.raises(bekker.InputError) as raised:
        bekker.risk(bekker.Scenario.from_file(certain), samples=100)
    assert f"{certain}: {raised.value}" == cli_error(str(certain), "--samples", "100")
    for threads in (257, -1, 1.5):
        with pytest.raises(bekker.InputError) as raised:
            bekker.risk(scenario, samples=100, threads=threads)  # type: ignore[arg-type]
        assert raised.value.field == "threads"
    with pytest.raises(bekker.InputError):
        bekker.risk(scenario, samples=100, vary={"vehicle.weight": (1, 2)})


def test_the_gil_is_released_while_it_computes() -> None:
    """A Python thread counts while a long analysis runs on another: it makes progress
    during the call (with the GIL held it could not run at all)."""
    scenario = bekker.Scenario.from_file(UNCERTAIN)
    count = [0]
    during: List[int] = []
    results: List[Dict[str, Any]] = []
    stop = threading.Event()

    def counter() -> None:
        while not stop.is_set():
            count[0] += 1

    def analysis() -> None:
        before = count[0]
        started = time.perf_counter()
        results.append(bekker.risk(scenario, samples=200_000, seed=1, threads=1))
        during.append(count[0] - before)
        during.append(int((time.perf_counter() - started) * 1000))

    # The counter's own pace first, so that its progress is judged in milliseconds of it.
    counting = threading.Thread(target=counter)
    counting.start()
    time.sleep(0.2)
    per_millisecond = count[0] / 200
    try:
        work = threading.Thread(target=analysis)
        work.start()
        work.join(timeout=300)
    finally:
        stop.set()
        counting.join()
    assert results and results[0]["samples"] == 200_000
    counted, milliseconds = during
    # With the GIL held, the counter would run only until the call takes it (one switch
    # interval, 5 ms of its pace): here it counts for many times that (the call takes some
    # 0.2 s of a thread at the least; no duration is asserted, only the counter's progress).
    assert counted > per_millisecond * 25, (counted, per_millisecond, milliseconds)
