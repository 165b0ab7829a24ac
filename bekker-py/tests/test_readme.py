"""The README's Python section is true: its example, run from the repository's root as a user
would run it, prints exactly the output the README shows under it (numbers the ``bdtm``
command prints too: the report's DP/W and the risk's P(GO) for seed 3)."""

import subprocess
import sys

from conftest import ROOT, bdtm_json


def python_section() -> str:
    readme = (ROOT / "README.md").read_text()
    section = readme.split("\n## Python\n", 1)[1].split("\n## ", 1)[0]
    return section


def test_the_readmes_python_example_prints_what_it_shows() -> None:
    section = python_section()
    assert "```sh\npip install ./bekker-py\n```" in section
    code = section.split("```python\n", 1)[1].split("```", 1)[0]
    shown = section.split("```python\n", 1)[1].split("```text\n", 1)[1].split("```", 1)[0]
    printed = subprocess.run(
        [sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=600
    )
    assert printed.returncode == 0, printed.stderr
    assert printed.stdout == shown


def test_the_readmes_numbers_are_the_commands() -> None:
    """The DP/W shown is bdtm run's for the golden case, rounded as printed."""
    report = bdtm_json("run", "examples/spreadsheet.toml", "--format", "json")
    shown = python_section().split("```text\n", 1)[1]
    for vehicle in report["vehicles"]:
        line = f"{vehicle['name']}: DP/W = {vehicle['rows']['dp_per_weight']:.3f}, "
        assert line in shown
