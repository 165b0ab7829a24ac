"""Errors against ``bdtm``'s: the same message as the command prints after ``bdtm: error:
FILE: ``, the field as the calculator names it, and never a panic."""

import re
from pathlib import Path
from typing import Callable, List, Tuple

import pytest

import bekker
from conftest import EXAMPLES, ROOT, bdtm


def test_a_negative_width_names_its_field_and_says_what_bdtm_says(tmp_path: Path) -> None:
    """The message is bdtm run's for the same file; the field is the key."""
    text = (EXAMPLES / "spreadsheet.toml").read_text()
    bad = re.sub(r"(?m)^width = [0-9.]+", "width = -3", text, count=1)
    assert bad != text
    path = tmp_path / "bad.toml"
    path.write_text(bad)
    printed = bdtm("run", str(path), check=False)
    assert printed.returncode == 2
    with pytest.raises(bekker.InputError) as raised:
        bekker.Scenario.from_file(path)
    assert raised.value.field == "vehicle[0].width"
    assert printed.stderr == f"bdtm: error: {path}: {raised.value}\n"
    with pytest.raises(ValueError):
        bekker.Scenario.from_toml(bad)


def test_a_missing_file_is_a_file_error(tmp_path: Path) -> None:
    """An unreadable file is an OSError with the command's message."""
    path = tmp_path / "missing.toml"
    printed = bdtm("run", str(path), check=False)
    assert printed.returncode == 1
    with pytest.raises(bekker.FileError) as raised:
        bekker.Scenario.from_file(path)
    assert isinstance(raised.value, OSError)
    assert printed.stderr == f"bdtm: error: {raised.value}\n"
    with pytest.raises(bekker.FileError):
        bekker.Scenario.from_file(tmp_path)


def documented_cases() -> List[Tuple[str, str, str, str]]:
    """docs/errors.md's cases of ``bdtm run scenario.toml`` (or ``.json``): (title, format,
    input, message after ``bdtm: error: scenario.FORMAT: ``)."""
    doc = (ROOT / "docs" / "errors.md").read_text()
    cases = []
    for section in doc.split("\n### ")[1:]:
        title = section.splitlines()[0]
        match = re.search(r"^Command: `bdtm run scenario\.(toml|json)` \(exit code 2\)$", section, re.M)
        if not match:
            continue
        form = match.group(1)
        blocks = section.split("```")[1::2]
        bodies = {b.split("\n", 1)[0]: b.split("\n", 1)[1] for b in blocks if "\n" in b}
        if form not in bodies or "text" not in bodies:
            continue
        message = bodies["text"].rstrip("\n")
        prefix = f"bdtm: error: scenario.{form}: "
        assert message.startswith(prefix), title
        cases.append((title, form, bodies[form], message[len(prefix):]))
    assert len(cases) >= 20, len(cases)
    return cases


@pytest.mark.parametrize("case", documented_cases(), ids=lambda c: c[0])
def test_every_documented_scenario_error_is_raised_with_its_message(case: Tuple[str, str, str, str]) -> None:
    """Each case of docs/errors.md (bdtm's tests hold the command to it) raises InputError
    with the documented message, whether the reader or the model refuses it."""
    _, form, text, message = case
    with pytest.raises(bekker.InputError) as raised:
        read = bekker.Scenario.from_toml if form == "toml" else bekker.Scenario.from_json
        bekker.run(read(text))
    assert str(raised.value) == message
    assert raised.value.field


def test_a_report_error_names_the_vehicles_field() -> None:
    """An error of the model (not of the reader) names the vehicle by its index."""
    text = (EXAMPLES / "spreadsheet.toml").read_text()
    scenario = bekker.Scenario.from_toml(text)
    assert bekker.run(scenario).vehicles == ["tracked", "wheeled"]
    for title, form, body, message in documented_cases():
        if message.startswith("vehicle 'rover': wheel_sinkage"):
            with pytest.raises(bekker.InputError) as raised:
                bekker.run(bekker.Scenario.from_toml(body))
            assert raised.value.field == "vehicle[1]"
            return
    pytest.fail("docs/errors.md has no wheel_sinkage case")


def test_whole_numbers_may_be_numpy_integers_and_are_held_to_their_range() -> None:
    # A NumPy integer is a whole number (arange and shape arithmetic give them), a flag is not,
    # and every count names its range when refused: evaluate's threads as risk's.
    import numpy as np

    scenario = bekker.Scenario.from_file(EXAMPLES / "uncertain-clay.toml")
    # The stubs ask for an int, which a NumPy integer is not to a type checker.
    with_numpy = bekker.risk(scenario, samples=np.int64(50), seed=np.uint64(3),  # type: ignore[arg-type]
                             threads=np.int32(1), sobol=False)  # type: ignore[arg-type]
    with_int = bekker.risk(scenario, samples=50, seed=3, threads=1, sobol=False)
    assert with_numpy["vehicles"] == with_int["vehicles"]
    vehicle = {"kind": "track", "weight": 900, "width": 3, "length": 25, "count": 2}
    soil = {"catalogue": "lete-sand"}
    calls: List[Callable[[], object]] = [
                 lambda: bekker.risk(scenario, samples=50, threads=True),
                 lambda: bekker.risk(scenario, samples=50, threads=257),
                 lambda: bekker.evaluate(vehicle, soil, {"slip": 0.2, "x": 9}, threads=257),
                 lambda: bekker.evaluate(vehicle, soil, {"slip": 0.2, "x": 9}, threads=-1),
                 lambda: bekker.evaluate(vehicle, soil, {"slip": 0.2, "x": 9},
                                         threads=1.0),  # type: ignore[arg-type]
                 ]
    for call in calls:
        with pytest.raises(bekker.InputError) as error:
            call()
        assert error.value.field == "threads"
        assert "[0, 256]" in str(error.value)
    out = bekker.evaluate(vehicle, soil, {"slip": 0.2, "x": 9}, units="imperial",
                          threads=np.int64(1))  # type: ignore[arg-type]
    assert out["sinkage"].shape == ()
