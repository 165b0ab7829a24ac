"""Workload W of the sweep issue in NumPy: a straightforward vectorised evaluation of the same
rows as `bdtm sweep` computes by default (the spreadsheet's rows, grade resistance and Janosi's
thrust), for both vehicles of examples/spreadsheet.toml, over

    vehicle.weight = 200..2000:100, operating.slip = 0.01..1:100,
    soil.kphi = 0.5..10:100, vehicle.length = 10..30:10

(2e7 configurations), in chunks of one weight at a time so that memory stays bounded.
Prints configurations per second; the baseline of `bdtm sweep`'s performance figures.

    python3 docs/bench/numpy_w.py             # each row on the grid of the axes it depends on
    python3 docs/bench/numpy_w.py --full-grid # each row on the full grid of configurations

The first form lets broadcasting skip the work that an axis does not change (a tractive
force depends on the slip only, so it is computed 100 times, not 10^5 times per weight);
the second evaluates every row for every configuration, as a per-configuration model does.
"""

import sys
import time

import numpy as np

C, PHI, KC, N, K1, K2, Z, K = 0.2, np.radians(30.0), 20.0, 0.9, 0.3, 2.0, 1.0, 2.0
TAN = np.tan(PHI)
R = np.sqrt(K2 * K2 - 1.0)
ALPHA, BETA = -1.0 / (K2 + R), -(K2 + R)
UM = np.log1p(K2 - 1.0 + R) / R
HREF = np.exp(ALPHA * UM) * -np.expm1(-2.0 * R * UM) / (2.0 * R)

weights = np.linspace(200.0, 2000.0, 100)
slips = np.linspace(0.01, 1.0, 100)[:, None, None]
kphis = np.linspace(0.5, 10.0, 100)[None, :, None]
lengths = np.linspace(10.0, 30.0, 10)[None, None, :]
if "--full-grid" in sys.argv:
    slips, kphis, lengths = (np.ascontiguousarray(a) for a in np.broadcast_arrays(slips, kphis, lengths))


def cone_index(kphi):
    z = Z
    a = KC / (N + 1) * ((z + 1.5) ** (N + 1) - z ** (N + 1))
    b = 0.517 * kphi * ((z + 1.5) ** (N + 2) / ((N + 1) * (N + 2)) + z ** (N + 2) / (N + 2) - (z + 1.5) * z ** (N + 1) / (N + 1))
    return 1.625 * (a + b)


def mean_shape(u):
    ea = np.expm1(ALPHA * u) / ALPHA
    eb = np.expm1(BETA * u) / BETA
    return (ea - eb) / (2.0 * R) / u


def ratio(u):
    return np.exp(ALPHA * (u - UM)) * np.expm1(-2.0 * R * u) / np.expm1(-2.0 * R * UM)


def vehicle(w, b, side, count, x, h, mi_terms, kind):
    area = count * b * side
    cohesion = area * C
    friction = w * TAN
    total = cohesion + friction
    p = w / area
    tau = C + p * TAN
    force = tau * ratio(K1 * slips * x)
    effort = tau * mean_shape(K1 * slips * side)
    modulus = KC / b + kphis
    sinkage = np.exp((np.log(p) - np.log(modulus)) / N)
    rc = np.exp((N + 1) / N * (np.log(w) - np.log(side)) - np.log(KC + b * kphis) / N - np.log(N + 1))
    dp = total - rc
    ratio_hb = h / b
    grouser = cohesion * (1 + 2 * ratio_hb) + friction * (1 + 0.64 * ratio_hb * np.arctan2(b, h)) - rc
    tractive = force * area - rc
    ci = cone_index(kphis)
    mi = mi_terms(w, area)
    if kind == "track":
        v1 = 7.0 + 0.2 * mi - 39.2 / (mi + 5.6)
        v50 = 19.27 + 0.43 * mi - 125.79 / (mi + 7.08)
    else:
        v1 = 11.48 + 0.2 * mi - 39.2 / (mi + 3.74)
        v50 = 28.23 + 0.43 * mi - 92.67 / (mi + 3.67)
    janosi = total * (1.0 + np.expm1(-slips * side / K) / (slips * side / K))
    rows = [area, cohesion, friction, total, p, tau, force, effort, sinkage, rc, dp, dp / w,
            grouser, grouser / w, tractive, tractive / w, ci, mi, v1, v50, ci - v1, ci - v50,
            0.0 * w, janosi, janosi - rc]
    return [np.broadcast_to(r, (100, 100, 10)) for r in rows]


def tracked_mi(w, area):
    return (w / area * 1.0 / (3.0 / 100 * 1.1) + 0.0 - 0.5) * 1.0


def wheeled_mi(w, area):
    kips = w / 1000.0
    wf = 0.553 * kips / 2
    return (w / (4.0 * 10.0 * 4) * wf / ((10 + 4.0) / 100 * 1.05) + kips / 2 - 0.5) * 1.0


start = time.perf_counter()
go = [0, 0]
best = [-np.inf, -np.inf]
for w in weights:
    if "--full-grid" in sys.argv:
        w = np.full(slips.shape, w)
    track = vehicle(w, 3.0, lengths, 2, 9.0, 2.0, tracked_mi, "track")
    wheel = vehicle(w, 4.0, 2 * lengths, 2, 2 * lengths, 2.0, wheeled_mi, "wheeled")
    for i, rows in enumerate((track, wheel)):
        dp = rows[10]
        go[i] += int(np.count_nonzero(dp > 0))
        best[i] = max(best[i], float(np.max(rows[11])))
seconds = time.perf_counter() - start
configs = 2 * 100 * 100 * 100 * 10
print(f"{configs} configurations in {seconds:.3f} s: {configs / seconds:.3e} configurations per second")
print(f"GO share: {go[0] / 1e7:.5f} {go[1] / 1e7:.5f}; best DP/W {best[0]:.6f} {best[1]:.6f}")
