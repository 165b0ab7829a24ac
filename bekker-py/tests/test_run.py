"""``bekker.Scenario`` and ``bekker.run`` against ``bdtm run``: the command's output is the
oracle (the same reader, model and renderings, so every number and every line must agree)."""

import json
from pathlib import Path

import pytest

import bekker
from conftest import EXAMPLES, bdtm, bdtm_json, example_scenarios


@pytest.mark.parametrize("path", example_scenarios(), ids=lambda p: p.name)
def test_every_example_reports_what_bdtm_run_prints(path: Path) -> None:
    """to_dict() is json.loads(bdtm run FILE --format json); the text, Markdown and CSV are
    the command's, byte for byte."""
    report = bekker.run(bekker.Scenario.from_file(path))
    assert report.to_dict() == bdtm_json("run", str(path), "--format", "json")
    assert report.to_table() == bdtm("run", str(path)).stdout
    assert report.to_markdown() == bdtm("run", str(path), "--format", "markdown").stdout
    assert report.to_csv() == bdtm("run", str(path), "--format", "csv").stdout


@pytest.mark.parametrize("path", example_scenarios(), ids=lambda p: p.name)
def test_the_spreadsheet_peak_is_bdtm_run_peak_spreadsheet(path: Path) -> None:
    """peak="spreadsheet" is bdtm run --peak spreadsheet."""
    report = bekker.run(bekker.Scenario.from_file(path), peak="spreadsheet")
    expected = bdtm_json("run", str(path), "--peak", "spreadsheet", "--format", "json")
    assert report.to_dict() == expected


def test_the_accessors_read_the_json() -> None:
    """vehicles, rows, verdicts and notes are the JSON's parts, by vehicle name."""
    path = EXAMPLES / "spreadsheet.toml"
    expected = bdtm_json("run", str(path), "--format", "json")
    report = bekker.run(bekker.Scenario.from_file(path))
    assert report.vehicles == ["tracked", "wheeled"]
    for vehicle in expected["vehicles"]:
        assert report.rows(vehicle["name"]) == vehicle["rows"]
        assert report.verdicts[vehicle["name"]] == vehicle["verdict"]
    assert report.notes == expected["notes"]
    with pytest.raises(bekker.InputError) as raised:
        report.rows("nobody")
    assert raised.value.field == "name"
    # The dict handed out is a copy: changing it changes no later answer.
    report.to_dict()["vehicles"].clear()
    assert report.vehicles == ["tracked", "wheeled"]


def test_the_notebook_shows_the_calculators_html() -> None:
    """_repr_html_ is the calculator's report: its table, both vehicles named, and the
    spreadsheet's drawbar pull in it as the text table prints it."""
    report = bekker.run(bekker.Scenario.from_file(EXAMPLES / "spreadsheet.toml"))
    html = report._repr_html_()
    assert html.count("<table") == 1
    assert "tracked" in html and "wheeled" in html
    dp = report.to_table().split("DP/W")[1].split()[0]
    assert dp in html


@pytest.mark.parametrize("path", example_scenarios(), ids=lambda p: p.name)
def test_a_scenario_written_back_reads_as_the_same_scenario(path: Path) -> None:
    """from_toml(to_toml()) and from_json(to_json()) give the same report and the same tree
    (its [uncertainty] table too; TOML may write a table's keys in another order)."""
    scenario = bekker.Scenario.from_file(path)
    expected = bekker.run(scenario).to_dict()
    from_toml = bekker.Scenario.from_toml(scenario.to_toml())
    from_json = bekker.Scenario.from_json(scenario.to_json())
    for again in (from_toml, from_json):
        assert bekker.run(again).to_dict() == expected
        assert json.loads(again.to_json()) == json.loads(scenario.to_json())
        assert again.units == scenario.units
    assert scenario.units == expected["unit_system"]


def test_the_units_are_the_files() -> None:
    """units is the file's own system."""
    assert bekker.Scenario.from_file(EXAMPLES / "spreadsheet.toml").units == "imperial"
    assert bekker.Scenario.from_file(EXAMPLES / "spreadsheet-si.toml").units == "si"


def test_a_path_like_is_read_as_its_string() -> None:
    """from_file takes a str or a pathlib.Path."""
    path = EXAMPLES / "spreadsheet.toml"
    a = bekker.run(bekker.Scenario.from_file(path)).to_dict()
    b = bekker.run(bekker.Scenario.from_file(str(path))).to_dict()
    assert a == b


def test_a_bad_peak_names_the_argument() -> None:
    scenario = bekker.Scenario.from_file(EXAMPLES / "spreadsheet.toml")
    with pytest.raises(bekker.InputError) as raised:
        bekker.run(scenario, peak="tabulated")
    assert raised.value.field == "peak"
    assert "allowed \"analytic\" or \"spreadsheet\"" in str(raised.value)
