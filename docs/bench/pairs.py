#!/usr/bin/env python3
"""Runs bdtm and its baselines in turns and prints each side's rate and the median ratio.

This VM's speed moves by tens of per cent from run to run, so a ratio means something only
between runs made side by side: each round runs every command of a workload once, in turn,
and the ratio of a round is taken within it; the median over the rounds is reported.

    python3 docs/bench/pairs.py [--rounds 5] [--bdtm target/release/bdtm] [--python PY]
        [--numba PY] [WORKLOAD ...]

WORKLOAD is soil (the soil-axis sweep), w (workload W) or risk (10^6 samples); all three by
default. The NumPy baselines run with --python (python3 by default, OPENBLAS_NUM_THREADS=1);
the Numba loops of ../shared/bench/ with --numba (skipped when not given or not found;
NUMBA_NUM_THREADS=1), a Python with numba installed:

    python3 -m venv target/numba-venv && target/numba-venv/bin/pip install numba numpy
"""
import argparse
import json
import os
import re
import statistics
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
SHARED = ROOT.parent / "shared" / "bench"

WORKLOADS = {
    "soil": (
        ["sweep", "examples/spreadsheet.toml", "--vary", "soil.kphi=0.5..10:100",
         "--vary", "soil.kc=1..40:100", "--vary", "soil.n=0.5..1.5:50",
         "--threads", "1", "--output", "none", "--summary", "json"],
        "configs_per_second", "numpy_soil.py", "numba_soil.py", []),
    "w": (
        ["sweep", "examples/spreadsheet.toml", "--vary", "vehicle.weight=200..2000:100",
         "--vary", "operating.slip=0.01..1:100", "--vary", "soil.kphi=0.5..10:100",
         "--vary", "vehicle.length=10..30:10", "--threads", "1", "--output", "none",
         "--summary", "json"],
        "configs_per_second", "numpy_w.py", "numba_w.py", []),
    "risk": (
        ["risk", "docs/bench/risk-track.toml", "--samples", "1000000", "--threads", "1",
         "--format", "json"],
        "samples_per_second", "numpy_risk.py", "numba_risk.py", ["1000000"]),
}

RATE = re.compile(r"([0-9.]+e[+-]?[0-9]+) (?:configurations|evaluations) per second")


def run(command, env=None):
    out = subprocess.run(command, cwd=ROOT, capture_output=True, text=True, env=env, check=True)
    return out.stdout


def bdtm_rate(binary, args, key):
    document = json.loads(run([binary, *args]))
    # A risk run's "samples_per_second" is its evaluations (9 a sample, Saltelli's rows) per
    # second, the unit of the baselines' rates.
    return document[key]


def script_rate(python, script, extra):
    env = dict(os.environ, OPENBLAS_NUM_THREADS="1", NUMBA_NUM_THREADS="1")
    match = RATE.search(run([python, str(script), *extra], env=env))
    if not match:
        sys.exit(f"{script}: no rate in its output")
    return float(match.group(1))


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("workloads", nargs="*", default=list(WORKLOADS))
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--bdtm", default=str(ROOT / "target" / "release" / "bdtm"))
    parser.add_argument("--python", default="python3")
    parser.add_argument("--numba")
    options = parser.parse_args()
    for name in options.workloads:
        args, key, numpy_script, numba_script, extra = WORKLOADS[name]
        sides = {"bdtm": lambda: bdtm_rate(options.bdtm, args, key)}
        sides["numpy"] = lambda: script_rate(options.python, ROOT / "docs" / "bench" / numpy_script, extra)
        if options.numba and (SHARED / numba_script).exists():
            sides["numba"] = lambda: script_rate(options.numba, SHARED / numba_script, extra)
        rates = {side: [] for side in sides}
        for _ in range(options.rounds):
            for side, measure in sides.items():
                rates[side].append(measure())
        print(f"{name}: per second, {options.rounds} rounds in turns")
        for side, values in rates.items():
            print(f"  {side:6} " + " ".join(f"{v:.3g}" for v in values))
        for side in [s for s in sides if s != "bdtm"]:
            ratios = [b / o for b, o in zip(rates["bdtm"], rates[side])]
            print(f"  bdtm / {side}: median {statistics.median(ratios):.2f} "
                  f"(rounds {' '.join(f'{r:.2f}' for r in ratios)})")


if __name__ == "__main__":
    main()
