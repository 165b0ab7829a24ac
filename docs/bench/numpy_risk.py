"""The NumPy baseline of `bdtm risk`: docs/bench/risk-track.toml (the golden case's tracked
vehicle, the seven soil parameters uncertain, kc and kphi correlated through a Gaussian copula)
sampled and evaluated as a straightforward vectorised NumPy program would: Saltelli's design
(A, B and the seven A_B^i, so 9 evaluations a sample), a draw outside a parameter's range
redrawn, every closed-form row of the vehicle evaluated for every sample (as
docs/bench/numpy_w.py evaluates them), then P(GO) with its Wilson interval, the quantiles of
DP/W, sinkage and drawbar pull, and Jansen's first-order and total indices of DP/W.

    python3 docs/bench/numpy_risk.py [SAMPLES]     # default 10^6; the README's figure: 10^7

Prints evaluations per second (one vehicle for one sample, the design's included): the
baseline of `bdtm risk`'s samples_per_second. Memory stays bounded: chunks of 10^5 samples.
"""

import sys
import time

import numpy as np

SAMPLES = int(float(sys.argv[1])) if len(sys.argv) > 1 else 1_000_000
CHUNK = 100_000
rng = np.random.default_rng(1)

# The scenario (docs/bench/risk-track.toml): nominal values and the vehicle.
C, PHI, KC, KPHI, N, K1, K2 = 0.2, 30.0, 20.0, 3.0, 0.9, 0.3, 2.0
Z, K = 1.0, 2.0                      # cone depth (in), Janosi's K (in)
W, B, L, COUNT, X, H, SLIP = 900.0, 3.0, 25.0, 2, 9.0, 2.0, 0.2
AREA = COUNT * B * L

# Marginals around the nominal values: (kind, a, b) with x = a + b*z (normal) or
# exp(a + b*z) (lognormal, mean = nominal).
def lognormal(nominal, cv):
    s2 = np.log1p(cv * cv)
    return ("lognormal", np.log(nominal) - s2 / 2, np.sqrt(s2))

MARGINALS = [
    ("normal", C, 0.2 * C),          # soil.cohesion, cv 0.2
    ("normal", PHI, 2.0),            # soil.friction_angle_deg, sd 2
    lognormal(KC, 0.25),             # soil.kc
    lognormal(KPHI, 0.3),            # soil.kphi
    ("normal", N, 0.05),             # soil.n
    lognormal(K1, 0.2),              # soil.k1
    ("normal", K2, 0.3),             # soil.k2
]
D = len(MARGINALS)
RHO = np.eye(D)
RHO[2, 3] = RHO[3, 2] = -0.7
CHOL = np.linalg.cholesky(RHO)
LOW = np.array([0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0])
HIGH = np.array([np.inf, 90.0, np.inf, np.inf, np.inf, np.inf, 1e12])


def values(latent):
    z = latent @ CHOL.T
    x = np.empty_like(z)
    for i, (kind, a, b) in enumerate(MARGINALS):
        x[:, i] = a + b * z[:, i] if kind == "normal" else np.exp(a + b * z[:, i])
    return x


def valid(x):
    ok = np.all(x >= LOW, axis=1) & np.all(x <= HIGH, axis=1)
    return ok & (x[:, 1] < 90.0) & (x[:, 4] > 0.0) & (x[:, 5] > 0.0)


def draw(n):
    """n latent rows whose values lie in range, redrawing the others; and the redraw count."""
    latent = rng.standard_normal((n, D))
    redrawn = 0
    while True:
        bad = ~valid(values(latent))
        count = int(np.count_nonzero(bad))
        if count == 0:
            return latent, redrawn
        redrawn += count
        latent[bad] = rng.standard_normal((count, D))


MI = (W / AREA * 1.0 / (3.0 / 100 * 1.1) + 0.0 - 0.5) * 1.0   # the vehicle's own
V1 = 7.0 + 0.2 * MI - 39.2 / (MI + 5.6)
V50 = 19.27 + 0.43 * MI - 125.79 / (MI + 7.08)


def rows(x):
    """Every closed-form row of the tracked vehicle for each sample (a row per column)."""
    c, phi, kc, kphi, n, k1, k2 = x.T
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
    return dp, dp / W, sinkage, (grouser, tractive, effort, ci - V1, ci - V50, janosi - rc)


start = time.perf_counter()
evaluations = 0
redrawn_total = 0
go = vci1 = vci50 = 0
kept = [[], [], []]
sums = np.zeros(5)
first = np.zeros(D)
total_sq = np.zeros(D)
done = 0
while done < SAMPLES:
    n = min(CHUNK, SAMPLES - done)
    la, ra = draw(n)
    lb, rb = draw(n)
    redrawn_total += ra + rb
    xa, xb = values(la), values(lb)
    dp_a, fa, sink_a, rest = rows(xa)
    _, fb, _, _ = rows(xb)
    evaluations += 2 * n
    go += int(np.count_nonzero(dp_a > 0))
    vci1 += int(np.count_nonzero(rest[3] > 0))
    vci50 += int(np.count_nonzero(rest[4] > 0))
    kept[0].append(fa.astype(np.float32))
    kept[1].append(sink_a.astype(np.float32))
    kept[2].append(dp_a.astype(np.float32))
    ok = np.ones(n, dtype=bool)
    fab = np.empty((D, n))
    for i in range(D):
        lab = la.copy()
        lab[:, i] = lb[:, i]
        xab = values(lab)
        ok &= valid(xab)
        fab[i] = rows(xab)[1]
        evaluations += n
    a, b = fa[ok], fb[ok]
    sums += [ok.sum(), a.sum() + b.sum(), (a * a).sum() + (b * b).sum(), 0, 0]
    first += ((b - fab[:, ok]) ** 2).sum(axis=1)
    total_sq += ((a - fab[:, ok]) ** 2).sum(axis=1)
    done += n

m = 2 * sums[0]
mean = sums[1] / m
var = (sums[2] / m - mean * mean) * m / (m - 1)
s_first = 1 - first / (2 * sums[0] * var)
s_total = total_sq / (2 * sums[0] * var)
z = 1.959963984540054
p = go / SAMPLES
den = 1 + z * z / SAMPLES
centre = (p + z * z / (2 * SAMPLES)) / den
half = z / den * np.sqrt(p * (1 - p) / SAMPLES + z * z / (4 * SAMPLES * SAMPLES))
quantiles = [np.quantile(np.concatenate(k), [0.05, 0.25, 0.5, 0.75, 0.95], method="inverted_cdf")
             for k in kept]
seconds = time.perf_counter() - start
print(f"{evaluations} evaluations in {seconds:.3f} s: {evaluations / seconds:.3e} evaluations per second")
print(f"P(GO) {p:.6f} [{centre - half:.6f}, {centre + half:.6f}]; P(VCI1) {vci1 / SAMPLES:.6f}; "
      f"P(VCI50) {vci50 / SAMPLES:.6f}; redrawn {redrawn_total}")
print("DP/W quantiles", np.round(quantiles[0], 5))
print("first", np.round(s_first, 4))
print("total", np.round(s_total, 4))
