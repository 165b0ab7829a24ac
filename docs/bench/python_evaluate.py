#!/usr/bin/env python3
"""`bekker.evaluate` against the same rows in plain NumPy and as one Numba loop, in one process.

The workload: the closed-form rows of the golden case's tracked vehicle (examples/
spreadsheet.toml, imperial units) for N random soils, c, phi, kc, kphi, n, K1 and K2 each an
array of N independent values, so that no element shares work with another. Every side
returns every row as a full array (the rows `bekker.evaluate` gives: thrusts, strength,
tractive force and effort, sinkage, compaction, the five drawbar pulls and their ratios, the
cone index, the WES rows and margins, Janosi's rows) and checks the inputs' ranges; the
rows of the three are compared (to 1e-9) before anything is timed.

    python3 docs/bench/python_evaluate.py [--n 1000000] [--rounds 5]

needs `bekker` (pip install ./bekker-py) and NumPy; the Numba loop runs where numba can be
imported (python3 -m venv target/numba-venv && target/numba-venv/bin/pip install numba numpy
./bekker-py), and is skipped otherwise. The VM's speed moves from run to run, so each round
runs every side once, in turn, the ratios are taken within a round, and the medians over the
rounds are printed (docs/bench/pairs.py does the same for bdtm). Also printed: a broadcast
grid of kphi x n (where NumPy computes a row that depends on neither axis once), and the
overhead of one scalar call (the median of 11 batches' means).
"""

import argparse
import math
import statistics
import time
from pathlib import Path
from typing import Any, Callable, Dict, List, Optional, Tuple

import numpy as np

import bekker

ROOT = Path(__file__).resolve().parents[2]

# The golden case's tracked vehicle and operating point (examples/spreadsheet.toml).
W, B, L, COUNT, X, H, SLIP = 900.0, 3.0, 25.0, 2, 9.0, 2.0, 0.2
Z, K = 1.0, 2.0  # the cone depth and Janosi's K, in
AREA = COUNT * B * L
# WES: no bogies, 12 in^2 shoes, 5 in clearance, 15 hp, automatic (the spreadsheet's MI).
MI = (W / AREA * 1.0 / (3.0 / 100 * 1.1) + 0.0 - 0.5) * 1.0
V1 = 7.0 + 0.2 * MI - 39.2 / (MI + 5.6)
V50 = 19.27 + 0.43 * MI - 125.79 / (MI + 7.08)

Soils = Dict[str, np.ndarray]


def random_soils(n: int, seed: int = 1) -> Soils:
    rng = np.random.default_rng(seed)
    return {
        "cohesion": rng.uniform(0.0, 1.0, n),
        "friction_angle_deg": rng.uniform(10.0, 40.0, n),
        "kc": rng.uniform(0.0, 50.0, n),
        "kphi": rng.uniform(0.5, 10.0, n),
        "n": rng.uniform(0.5, 1.3, n),
        "k1": rng.uniform(0.1, 1.0, n),
        "k2": rng.uniform(1.2, 3.0, n),
    }


def numpy_rows(s: Soils) -> Dict[str, np.ndarray]:
    """Every row as a straightforward NumPy program writes it (docs/bench/numpy_risk.py's
    formulas), each a full array, with the inputs' range check."""
    c, phi, kc, kphi, n, k1, k2 = (s[k] for k in ("cohesion", "friction_angle_deg", "kc",
                                                   "kphi", "n", "k1", "k2"))
    valid = ((c >= 0) & (phi >= 0) & (phi < 90) & (kc >= 0) & (kphi >= 0) & (n > 0)
             & (k1 > 0) & (k2 >= 1) & (k2 <= 1e12) & ((kc > 0) | (kphi > 0)))
    full = lambda v: np.full(c.shape, v)  # noqa: E731
    tan = np.tan(np.radians(phi))
    r = np.sqrt(k2 * k2 - 1.0)
    alpha, beta = -1.0 / (k2 + r), -(k2 + r)
    um = np.log1p(k2 - 1.0 + r) / r
    cohesion = AREA * c
    friction = W * tan
    total = cohesion + friction
    p = W / AREA
    tau = c + p * tan
    u = k1 * SLIP * X
    force = tau * np.exp(alpha * (u - um)) * np.expm1(-2.0 * r * u) / np.expm1(-2.0 * r * um)
    big_u = k1 * SLIP * L
    href = np.exp(alpha * um) * -np.expm1(-2.0 * r * um) / (2.0 * r)
    mean = (np.expm1(alpha * big_u) / alpha - np.expm1(beta * big_u) / beta) / (2.0 * r) / big_u
    effort = tau * mean / href
    sinkage = np.exp((np.log(p) - np.log(kc / B + kphi)) / n)
    rc = np.exp((n + 1) / n * (np.log(W) - np.log(L)) - np.log(kc + B * kphi) / n - np.log(n + 1))
    dp = total - rc
    hb = H / B
    grouser = cohesion * (1 + 2 * hb) + friction * (1 + 0.64 * hb * np.arctan2(B, H)) - rc
    tractive = force * AREA - rc
    zz = Z + 1.5
    ci = 1.625 * (kc / (n + 1) * (zz ** (n + 1) - Z ** (n + 1))
                  + 0.517 * kphi * (zz ** (n + 2) / ((n + 1) * (n + 2)) + Z ** (n + 2) / (n + 2)
                                    - zz * Z ** (n + 1) / (n + 1)))
    janosi = total * (1.0 + np.expm1(-SLIP * L / K) / (SLIP * L / K))
    return {
        "contact_area": full(AREA), "thrust_cohesion": cohesion, "thrust_friction": friction,
        "thrust_total": total, "ground_pressure": full(p), "soil_strength": tau,
        "tractive_force": force, "tractive_effort": effort, "sinkage": sinkage,
        "compaction_resistance": rc, "drawbar_pull": dp, "dp_per_weight": dp / W,
        "drawbar_pull_grouser": grouser, "dp_grouser_per_weight": grouser / W,
        "drawbar_pull_tractive": tractive, "dp_tractive_per_weight": tractive / W,
        "cone_index": ci, "mobility_index": full(MI), "vci_1": full(V1), "vci_50": full(V50),
        "ci_minus_vci_1": ci - V1, "ci_minus_vci_50": ci - V50, "grade_resistance": full(0.0),
        "thrust_janosi": janosi, "drawbar_pull_janosi": janosi - rc, "valid": valid,
    }


def numba_side() -> Optional[Callable[[Soils], Dict[str, np.ndarray]]]:
    """The same rows as one compiled Numba loop that fills the output arrays, where numba
    can be imported."""
    try:
        import numba  # type: ignore[import-not-found]
    except ImportError:
        return None

    @numba.njit(cache=False)
    def fill(c, phi, kc, kphi, n, k1, k2, out):  # type: ignore[no-untyped-def]
        p = W / AREA
        hb = H / B
        grouser_angle = math.atan2(B, H)
        t = SLIP * L / K
        janosi_factor = 1.0 + math.expm1(-t) / t
        zz = Z + 1.5
        for i in range(c.shape[0]):
            ok = (c[i] >= 0 and 0 <= phi[i] < 90 and kc[i] >= 0 and kphi[i] >= 0 and n[i] > 0
                  and k1[i] > 0 and 1 <= k2[i] <= 1e12 and (kc[i] > 0 or kphi[i] > 0))
            tan = math.tan(math.radians(phi[i]))
            r = math.sqrt(k2[i] * k2[i] - 1.0)
            alpha, beta = -1.0 / (k2[i] + r), -(k2[i] + r)
            um = math.log1p(k2[i] - 1.0 + r) / r
            cohesion = AREA * c[i]
            friction = W * tan
            total = cohesion + friction
            tau = c[i] + p * tan
            u = k1[i] * SLIP * X
            e2 = math.expm1(-2.0 * r * um)
            force = tau * math.exp(alpha * (u - um)) * math.expm1(-2.0 * r * u) / e2
            big_u = k1[i] * SLIP * L
            href = math.exp(alpha * um) * -e2 / (2.0 * r)
            mean = (math.expm1(alpha * big_u) / alpha - math.expm1(beta * big_u) / beta) / (2.0 * r) / big_u
            ni = n[i]
            sinkage = math.exp((math.log(p) - math.log(kc[i] / B + kphi[i])) / ni)
            rc = math.exp((ni + 1) / ni * (math.log(W) - math.log(L)) - math.log(kc[i] + B * kphi[i]) / ni - math.log(ni + 1))
            grouser = cohesion * (1 + 2 * hb) + friction * (1 + 0.64 * hb * grouser_angle) - rc
            tractive = force * AREA - rc
            ci = 1.625 * (kc[i] / (ni + 1) * (zz ** (ni + 1) - Z ** (ni + 1))
                          + 0.517 * kphi[i] * (zz ** (ni + 2) / ((ni + 1) * (ni + 2)) + Z ** (ni + 2) / (ni + 2)
                                               - zz * Z ** (ni + 1) / (ni + 1)))
            janosi = total * janosi_factor
            row = (AREA, cohesion, friction, total, p, tau, force, tau * mean / href, sinkage, rc,
                   total - rc, (total - rc) / W, grouser, grouser / W, tractive, tractive / W, ci,
                   MI, V1, V50, ci - V1, ci - V50, 0.0, janosi, janosi - rc)
            for k in range(25):
                out[k, i] = row[k] if ok else math.nan

    keys = list(numpy_rows(random_soils(1)).keys())[:-1]

    def run(s: Soils) -> Dict[str, np.ndarray]:
        out = np.empty((len(keys), s["n"].shape[0]))
        fill(*(s[k] for k in ("cohesion", "friction_angle_deg", "kc", "kphi", "n", "k1", "k2")), out)
        return dict(zip(keys, out))

    run(random_soils(10))  # compiled here, not in a timed round
    return run


def bekker_side(threads: int) -> Callable[[Soils], Dict[str, np.ndarray]]:
    vehicle, soil, operating = tables()

    def run(s: Soils) -> Dict[str, np.ndarray]:
        return bekker.evaluate(vehicle, {**soil, **s}, operating, units="imperial",
                               threads=threads)

    return run


def tables() -> Tuple[Dict[str, Any], Dict[str, Any], Dict[str, Any]]:
    import json
    tree = json.loads(bekker.Scenario.from_file(ROOT / "examples/spreadsheet.toml").to_json())
    return tree["vehicle"][0], tree["soil"], tree["operating"]


def check(reference: Dict[str, np.ndarray], other: Dict[str, np.ndarray], name: str) -> None:
    for key, values in other.items():
        if key == "valid":
            continue
        ref = reference[key]
        err = np.max(np.abs(values - ref) / np.maximum(np.abs(ref), 1e-300))
        assert err < 1e-9, f"{name}: {key} differs from bekker.evaluate by {err:.2e}"


def timed(run: Callable[[Soils], Any], soils: Soils) -> float:
    start = time.perf_counter()
    run(soils)
    return time.perf_counter() - start


def rounds(sides: Dict[str, Callable[[Soils], Any]], soils: Soils, count: int) -> Dict[str, List[float]]:
    times: Dict[str, List[float]] = {name: [] for name in sides}
    for _ in range(count):
        for name, run in sides.items():
            times[name].append(timed(run, soils))
    return times


def report(times: Dict[str, List[float]], n: int, base: str) -> None:
    for name, t in times.items():
        print(f"  {name:<22} {n / statistics.median(t):.3e} elements/s (median of {len(t)})")
    for name in times:
        if name != base:
            ratios = [b / o for b, o in zip(times[base], times[name])]
            print(f"  {name} / {base}: median ratio {statistics.median(ratios):.2f}x "
                  f"(rounds: {', '.join(f'{r:.2f}' for r in ratios)})")


def scalar_overhead(batches: int = 11) -> List[float]:
    """The time of one call with scalars: a batch of 2,000 calls' mean, for each of
    `batches` batches (the VM's speed moves from batch to batch)."""
    vehicle, soil, operating = tables()
    for _ in range(100):
        bekker.evaluate(vehicle, soil, operating, units="imperial")
    calls = 2000
    means = []
    for _ in range(batches):
        start = time.perf_counter()
        for _ in range(calls):
            bekker.evaluate(vehicle, soil, operating, units="imperial")
        means.append((time.perf_counter() - start) / calls)
    return means


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=float, default=1e6)
    parser.add_argument("--rounds", type=int, default=5)
    args = parser.parse_args()
    n = int(args.n)
    soils = random_soils(n)
    sides: Dict[str, Callable[[Soils], Any]] = {
        "bekker.evaluate 1 thread": bekker_side(1),
        "NumPy": numpy_rows,
        "bekker.evaluate 2 threads": bekker_side(2),
    }
    numba_run = numba_side()
    if numba_run is not None:
        sides["Numba loop"] = numba_run
    reference = sides["bekker.evaluate 1 thread"](soils)
    for name, run in sides.items():
        check(reference, run(soils), name)
    print(f"{n} random soils, the tracked vehicle's {len(reference)} rows, every side checked "
          "against bekker.evaluate to 1e-9:")
    times = rounds(sides, soils, args.rounds)
    report({k: times[k] for k in times if k != "bekker.evaluate 2 threads"},
           n, "NumPy")
    two = [a / b for a, b in zip(times["bekker.evaluate 1 thread"], times["bekker.evaluate 2 threads"])]
    print(f"  2 threads / 1 thread: median {statistics.median(two):.2f}x "
          f"(rounds: {', '.join(f'{r:.2f}' for r in two)})")
    if numba_run is not None:
        vs = [b / a for a, b in zip(times["bekker.evaluate 1 thread"], times["Numba loop"])]
        print(f"  bekker.evaluate 1 thread / Numba loop: median {statistics.median(vs):.2f}x")
    side = int(math.isqrt(n))
    grid = {"kphi": np.linspace(0.5, 10.0, side)[:, None], "n": np.linspace(0.5, 1.3, side)[None, :]}
    vehicle, soil, operating = tables()
    grid_sides: Dict[str, Callable[[Soils], Any]] = {
        "bekker.evaluate 1 thread": lambda g: bekker.evaluate(vehicle, {**soil, **g}, operating,
                                                             units="imperial", threads=1),
        "NumPy": lambda g: numpy_rows({**{k: np.float64(soil[k]) for k in
                                          ("cohesion", "friction_angle_deg", "kc", "k1", "k2")},
                                       **g}),
    }
    print(f"a broadcast grid of kphi ({side}, 1) x n (1, {side}), the rest scalars "
          "(NumPy computes a row that depends on neither axis once):")
    report(rounds(grid_sides, grid, args.rounds), side * side, "NumPy")
    means = scalar_overhead()
    print(f"one scalar call: median {statistics.median(means) * 1e6:.1f} us over {len(means)} "
          f"batches of 2000 calls (fastest {min(means) * 1e6:.1f}, slowest {max(means) * 1e6:.1f})")


if __name__ == "__main__":
    main()
