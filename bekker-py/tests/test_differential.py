"""The package and the command on the same generated inputs: the golden case with one value
replaced by any number (NaN, infinities, negatives, extremes among them) gives, through
``bekker``, the report ``bdtm run`` prints or the error it prints, and never a panic. The
command is the oracle."""

import json
import math
import re
from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import bekker
from conftest import EXAMPLES, bdtm

GOLDEN = (EXAMPLES / "spreadsheet.toml").read_text()
KEYS = ["weight", "width", "kphi", "slip", "cohesion", "n", "k2"]


def toml_number(value: float) -> str:
    """``value`` as a TOML float (``nan``, ``inf`` and ``-inf`` as TOML spells them)."""
    if math.isnan(value):
        return "nan"
    if math.isinf(value):
        return "inf" if value > 0 else "-inf"
    return repr(value)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.sampled_from(KEYS), st.floats())
def test_a_changed_value_gives_what_bdtm_run_gives(tmp_path: Path, key: str, value: float) -> None:
    text, replaced = re.subn(rf"(?m)^{key} = [^ \n]+", f"{key} = {toml_number(value)}", GOLDEN, count=1)
    assert replaced == 1, key
    path = tmp_path / "scenario.toml"
    path.write_text(text)
    printed = bdtm("run", str(path), "--format", "json", check=False)
    try:
        report = bekker.run(bekker.Scenario.from_toml(text))
    except bekker.InputError as error:
        assert printed.returncode == 2, printed.stdout
        assert printed.stderr == f"bdtm: error: {path}: {error}\n"
        assert error.field
        return
    assert printed.returncode == 0, printed.stderr
    assert report.to_dict() == json.loads(printed.stdout)
