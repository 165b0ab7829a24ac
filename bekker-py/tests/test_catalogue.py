"""The soil catalogue and the charts against ``bdtm soils --format json`` and the SVG files
``bdtm chart KIND FILE --out DIR`` writes: the command's output is the oracle."""

from pathlib import Path
from typing import Dict

import pytest

import bekker
from conftest import EXAMPLES, bdtm, bdtm_json

KINDS = ["dpw-vs-k", "tractive-force", "tractive-effort-vs-slip", "dp-vs-slip", "wheel-vs-slip"]
PER_VEHICLE = ["tractive-force", "wheel-vs-slip"]


def test_soils_is_bdtm_soils() -> None:
    got = bekker.soils()
    assert got == bdtm_json("soils", "--format", "json")
    assert len(got) >= 5


def written_svgs(kind: str, scenario: Path, out: Path) -> Dict[str, str]:
    """The SVG files bdtm chart writes, by file name without the scenario's name (bdtm
    chart names a scenario file's charts SCENARIO.STEM.svg, so that one folder can hold the
    charts of several)."""
    printed = bdtm("chart", kind, str(scenario), "--out", str(out), check=False)
    files = [line[len("wrote "):] for line in printed.stdout.splitlines() if line.startswith("wrote ")]
    prefix = f"{scenario.stem}."
    return {
        Path(f).name.removeprefix(prefix): Path(f).read_text() for f in files if f.endswith(".svg")
    }


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("name", ["spreadsheet.toml", "rover-lete-sand.toml", "spreadsheet-si.toml"])
def test_chart_is_the_file_bdtm_chart_writes(kind: str, name: str, tmp_path: Path) -> None:
    """chart(kind, scenario) is the SVG file bdtm chart writes; for a chart per vehicle,
    chart(kind, scenario, index) is the file of the vehicle index (KIND-NAME.svg), and a
    vehicle it draws none for (wheel-vs-slip) is an InputError naming the vehicle."""
    path = EXAMPLES / name
    scenario = bekker.Scenario.from_file(path)
    svgs = written_svgs(kind, path, tmp_path)
    if kind in PER_VEHICLE:
        for index, vehicle in enumerate(scenario.vehicles):
            svg = svgs.get(f"{kind}-{vehicle}.svg")
            if svg is None:
                with pytest.raises(bekker.InputError) as raised:
                    bekker.chart(kind, scenario, index=index)
                assert raised.value.field == f"vehicle[{index}]"
            else:
                assert bekker.chart(kind, scenario, index=index) == svg
        assert kind == "wheel-vs-slip" or len(svgs) == len(scenario.vehicles)
        past = len(scenario.vehicles)
    else:
        assert list(svgs) == [f"{kind}.svg"]
        assert bekker.chart(kind, scenario) == svgs[f"{kind}.svg"]
        past = 1
    with pytest.raises(bekker.InputError) as raised:
        bekker.chart(kind, scenario, index=past)
    assert raised.value.field == "index"


def test_wheel_vs_slip_draws_the_rover() -> None:
    """The LETE-sand rover is a wheeled vehicle with a diameter on a soil with Janosi's K."""
    scenario = bekker.Scenario.from_file(EXAMPLES / "rover-lete-sand.toml")
    assert bekker.chart("wheel-vs-slip", scenario).startswith("<svg")


def test_an_unknown_chart_names_the_kinds() -> None:
    scenario = bekker.Scenario.from_file(EXAMPLES / "spreadsheet.toml")
    with pytest.raises(bekker.InputError) as raised:
        bekker.chart("dpw", scenario)
    assert raised.value.field == "kind"
    assert "dpw-vs-k" in str(raised.value)
    with pytest.raises(bekker.InputError) as raised:
        bekker.chart("dpw-vs-k", scenario, index=-1)
    assert raised.value.field == "index"
