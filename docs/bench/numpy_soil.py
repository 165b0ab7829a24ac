"""The soil-axis sweep of the risk issue in NumPy: a straightforward vectorised evaluation of
the rows `bdtm sweep` computes by default (the spreadsheet's rows, grade resistance and
Janosi's thrust, as docs/bench/numpy_w.py evaluates them) for both vehicles of
examples/spreadsheet.toml over

    soil.kphi = 0.5..10:100, soil.kc = 1..40:100, soil.n = 0.5..1.5:50

(10^6 configurations: 5·10^5 soils times two vehicles), every row on the grid of
configurations, in chunks of one n at a time. Prints configurations per second: the baseline
of

    bdtm sweep examples/spreadsheet.toml --vary soil.kphi=0.5..10:100 \\
        --vary soil.kc=1..40:100 --vary soil.n=0.5..1.5:50 --threads 1 --output none

    python3 docs/bench/numpy_soil.py
"""

import time

import numpy as np

C, PHI, K1, K2, Z, K, SLIP = 0.2, np.radians(30.0), 0.3, 2.0, 1.0, 2.0, 0.2
TAN = np.tan(PHI)
R = np.sqrt(K2 * K2 - 1.0)
ALPHA, BETA = -1.0 / (K2 + R), -(K2 + R)
UM = np.log1p(K2 - 1.0 + R) / R
HREF = np.exp(ALPHA * UM) * -np.expm1(-2.0 * R * UM) / (2.0 * R)
W = 900.0

ns = np.linspace(0.5, 1.5, 50)
kcs = np.linspace(1.0, 40.0, 100)[:, None]
kphis = np.linspace(0.5, 10.0, 100)[None, :]
kcs, kphis = (np.ascontiguousarray(a) for a in np.broadcast_arrays(kcs, kphis))
ONES = np.ones_like(kcs)


def cone_index(kc, kphi, n):
    z = Z
    a = kc / (n + 1) * ((z + 1.5) ** (n + 1) - z ** (n + 1))
    b = 0.517 * kphi * ((z + 1.5) ** (n + 2) / ((n + 1) * (n + 2)) + z ** (n + 2) / (n + 2)
                        - (z + 1.5) * z ** (n + 1) / (n + 1))
    return 1.625 * (a + b)


def vehicle(kc, kphi, n, b, side, count, x, h, mi, kind):
    area = count * b * side
    cohesion = area * C * ONES
    friction = W * TAN * ONES
    total = cohesion + friction
    p = W / area * ONES
    tau = C + p * TAN
    u = K1 * SLIP * x * ONES
    force = tau * np.exp(ALPHA * (u - UM)) * np.expm1(-2.0 * R * u) / np.expm1(-2.0 * R * UM)
    big_u = K1 * SLIP * side * ONES
    mean = (np.expm1(ALPHA * big_u) / ALPHA - np.expm1(BETA * big_u) / BETA) / (2.0 * R) / big_u
    effort = tau * mean / HREF
    sinkage = np.exp((np.log(p) - np.log(kc / b + kphi)) / n)
    rc = np.exp((n + 1) / n * (np.log(W) - np.log(side)) - np.log(kc + b * kphi) / n - np.log(n + 1))
    dp = total - rc
    hb = h / b
    grouser = cohesion * (1 + 2 * hb) + friction * (1 + 0.64 * hb * np.arctan2(b, h)) - rc
    tractive = force * area - rc
    ci = cone_index(kc, kphi, n)
    if kind == "track":
        v1 = 7.0 + 0.2 * mi - 39.2 / (mi + 5.6)
        v50 = 19.27 + 0.43 * mi - 125.79 / (mi + 7.08)
    else:
        v1 = 11.48 + 0.2 * mi - 39.2 / (mi + 3.74)
        v50 = 28.23 + 0.43 * mi - 92.67 / (mi + 3.67)
    janosi = total * (1.0 + np.expm1(-SLIP * side / K) / (SLIP * side / K))
    return [area * ONES, cohesion, friction, total, p, tau, force, effort, sinkage, rc, dp, dp / W,
            grouser, grouser / W, tractive, tractive / W, ci, mi * ONES, v1 * ONES, v50 * ONES,
            ci - v1, ci - v50, 0.0 * ONES, janosi, janosi - rc]


TRACK_MI = (W / (2 * 3.0 * 25.0) * 1.0 / (3.0 / 100 * 1.1) + 0.0 - 0.5) * 1.0
KIPS = W / 1000.0
WHEEL_MI = (W / (4.0 * 10.0 * 4) * (0.553 * KIPS / 2) / ((10 + 4.0) / 100 * 1.05) + KIPS / 2 - 0.5) * 1.0

start = time.perf_counter()
go = [0, 0]
best = [-np.inf, -np.inf]
for n in ns:
    track = vehicle(kcs, kphis, n, 3.0, 25.0, 2, 9.0, 2.0, TRACK_MI, "track")
    wheel = vehicle(kcs, kphis, n, 4.0, 12.0, 2, 12.0, 2.0, WHEEL_MI, "wheeled")
    for i, rows in enumerate((track, wheel)):
        go[i] += int(np.count_nonzero(rows[10] > 0))
        best[i] = max(best[i], float(np.max(rows[11])))
seconds = time.perf_counter() - start
configs = 2 * len(ns) * kcs.size
print(f"{configs} configurations in {seconds:.3f} s: {configs / seconds:.3e} configurations per second")
print(f"GO share: {go[0] / (configs / 2):.5f} {go[1] / (configs / 2):.5f}; "
      f"best DP/W {best[0]:.6f} {best[1]:.6f}")
