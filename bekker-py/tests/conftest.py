"""What the tests share: the repository, and the ``bdtm`` command they compare against.

The command's output is every test's oracle: the package must give what ``bdtm`` prints for
the same input, and ``bdtm`` itself is tested against the paper (``cargo xtask validate``),
hand derivations and ``docs/errors.md``. ``cargo xtask python-test`` builds it and sets
``BDTM_BIN``.
"""

import json
import os
import subprocess
from pathlib import Path
from typing import Any, Dict, List, Tuple

import pytest

import bekker

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "examples"

Tables = Tuple[Dict[str, Any], Dict[str, Any], Dict[str, Any]]


def tables_of(path: Path, index: int = 0) -> Tables:
    """The vehicle ``index``, the soil and the operating point of a scenario file, as dicts
    of its keys (its own units): what ``bekker.evaluate`` takes."""
    tree = json.loads(bekker.Scenario.from_file(path).to_json())
    return tree["vehicle"][index], tree["soil"], tree["operating"]


def bdtm_bin() -> str:
    """The ``bdtm`` binary the tests compare against (``BDTM_BIN``)."""
    path = os.environ.get("BDTM_BIN")
    if not path:
        pytest.fail("BDTM_BIN is not set: run the tests with `cargo xtask python-test`")
    return path


def bdtm(*args: str, check: bool = True) -> "subprocess.CompletedProcess[str]":
    """Runs ``bdtm ARGS`` in the repository's root and returns its output."""
    result = subprocess.run(
        [bdtm_bin(), *args], cwd=ROOT, capture_output=True, text=True, timeout=600
    )
    if check and result.returncode != 0:
        pytest.fail(f"bdtm {' '.join(args)} failed ({result.returncode}): {result.stderr}")
    return result


def bdtm_json(*args: str) -> Any:
    """``json.loads`` of what ``bdtm ARGS`` prints."""
    return json.loads(bdtm(*args).stdout)


def example_scenarios() -> List[Path]:
    """Every example scenario ``bdtm run`` reads (TOML and JSON)."""
    files = sorted(EXAMPLES.glob("*.toml")) + sorted(EXAMPLES.glob("*.json"))
    assert len(files) >= 10, files
    return files
