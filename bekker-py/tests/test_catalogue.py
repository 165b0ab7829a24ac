"""The soil catalogue and the charts against ``bdtm soils --format json`` and the SVG files
``bdtm chart KIND FILE --out DIR`` writes: the command's output is the oracle."""

from pathlib import Path
from typing import List

import pytest

import bekker
from conftest import EXAMPLES, bdtm, bdtm_json

KINDS = ["dpw-vs-k", "tractive-force", "tractive-effort-vs-slip", "dp-vs-slip", "wheel-vs-slip"]


def test_soils_is_bdtm_soils() -> None:
    got = bekker.soils()
    assert got == bdtm_json("soils", "--format", "json")
    assert len(got) >= 5


def written_svgs(kind: str, scenario: Path, out: Path) -> List[str]:
    """The SVG files bdtm chart writes, in the order it writes them."""
    printed = bdtm("chart", kind, str(scenario), "--out", str(out), check=False)
    files = [line[len("wrote "):] for line in printed.stdout.splitlines() if line.startswith("wrote ")]
    return [Path(f).read_text() for f in files if f.endswith(".svg")]


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("name", ["spreadsheet.toml", "rover-lete-sand.toml", "spreadsheet-si.toml"])
def test_chart_is_the_file_bdtm_chart_writes(kind: str, name: str, tmp_path: Path) -> None:
    """chart(kind, scenario, index) is the index-th SVG file bdtm chart writes; past the
    last, an InputError naming the index (or, with none to draw, the command's reason)."""
    path = EXAMPLES / name
    scenario = bekker.Scenario.from_file(path)
    svgs = written_svgs(kind, path, tmp_path)
    for index, svg in enumerate(svgs):
        assert bekker.chart(kind, scenario, index=index) == svg
    with pytest.raises(bekker.InputError) as raised:
        bekker.chart(kind, scenario, index=len(svgs))
    assert raised.value.field == "index"
    if kind == "tractive-force":
        assert len(svgs) == len(scenario.vehicles)


def test_an_unknown_chart_names_the_kinds() -> None:
    scenario = bekker.Scenario.from_file(EXAMPLES / "spreadsheet.toml")
    with pytest.raises(bekker.InputError) as raised:
        bekker.chart("dpw", scenario)
    assert raised.value.field == "kind"
    assert "dpw-vs-k" in str(raised.value)
    with pytest.raises(bekker.InputError) as raised:
        bekker.chart("dpw-vs-k", scenario, index=-1)
    assert raised.value.field == "index"
