#!/usr/bin/env python3
"""Writes mpmath.txt: exp and ln at 2,000 arguments, e^x − 1 and ln(1 + x) at 2,000 more, tan
at 1,000 more, to 200 bits, as double-double pairs.

The accuracy test of the vector math (tests/math.rs) measures its error at 10^7 arguments
against a double-double oracle written in the test; this file checks that oracle against
mpmath, an independent arbitrary-precision library, so that the oracle itself is proven.
Each line: the function, the bit pattern (16 hex digits) of the argument x, a power e, and
the bit patterns of hi and lo, where f(x) = (hi + lo)·2^e with hi in [1, 2) the nearest double
to f(x)·2^-e and lo the nearest double to the rest (scaled so that lo is never subnormal:
e^x reaches 1e-307).

Run from this folder: python3 make_reference.py > mpmath.txt (mpmath 1.3 from PyPI).
"""
import math
import random
import struct

import mpmath

mpmath.mp.prec = 200


def bits(x: float) -> str:
    return struct.pack(">d", x).hex()


def arguments(rng: random.Random):
    """Arguments spanning the domains the rows use, for each function."""
    exp_args = [rng.uniform(-708.0, 708.0) for _ in range(600)]
    exp_args += [rng.uniform(-1.0, 1.0) for _ in range(200)]
    exp_args += [rng.uniform(-1e-8, 1e-8) for _ in range(100)]
    exp_args += [(k + 0.5) * 0.6931471805599453 for k in range(-50, 50)]
    ln_args = [rng.uniform(0.0, 1.0) * 2.0 ** rng.randint(-1021, 1023) for _ in range(600)]
    ln_args += [rng.uniform(0.5, 2.0) for _ in range(200)]
    ln_args += [1.0 + rng.uniform(-1e-6, 1e-6) for _ in range(100)]
    ln_args += [rng.uniform(0.7, 1.42) for _ in range(100)]
    return exp_args, [x for x in ln_args if x >= 2.0 ** -1022]


def arguments_1p(rng: random.Random):
    """Arguments of e^x − 1 and ln(1 + x), near 0 above all (where they keep their digits)."""
    expm1_args = [rng.uniform(-708.0, 708.0) for _ in range(300)]
    expm1_args += [rng.uniform(-1.0, 1.0) for _ in range(300)]
    expm1_args += [rng.uniform(-1e-8, 1e-8) for _ in range(200)]
    expm1_args += [rng.uniform(-0.35, 0.35) for _ in range(200)]
    log1p_args = [rng.uniform(-1e-8, 1e-8) for _ in range(200)]
    log1p_args += [rng.uniform(-0.5, 1.0) for _ in range(300)]
    log1p_args += [rng.uniform(-1.0, -0.5) for _ in range(200)]
    log1p_args += [10.0 ** rng.uniform(0.0, 300.0) for _ in range(300)]
    return expm1_args, [x for x in log1p_args if x > -1.0]


def arguments_tan(rng: random.Random):
    """Arguments of tan: the radians of angles in degrees as `to_radians` rounds them
    (Python's math.radians multiplies by the same rounded pi/180), over [0, 90), near 45
    (where the kernel changes its form) and near 90 (where tan grows without bound)."""
    degrees = [rng.uniform(0.0, 90.0) for _ in range(500)]
    degrees += [45.0 + rng.uniform(-1e-6, 1e-6) for _ in range(200)]
    degrees += [90.0 - 10.0 ** rng.uniform(-13.0, 0.0) for _ in range(200)]
    degrees += [10.0 ** rng.uniform(-300.0, 0.0) for _ in range(100)]
    return [math.radians(d) for d in degrees if 0.0 < d < 90.0]


def write(name, f, args):
    for x in args:
        exact = f(mpmath.mpf(x))
        if exact == 0:
            continue
        e = int(mpmath.floor(mpmath.log(abs(exact), 2)))
        scaled = exact / mpmath.mpf(2) ** e
        if abs(scaled) >= 2:
            e, scaled = e + 1, scaled / 2
        elif abs(scaled) < 1:
            e, scaled = e - 1, scaled * 2
        hi = float(scaled)
        lo = float(scaled - mpmath.mpf(hi))
        print(name, bits(x), e, bits(hi), bits(lo))


def main() -> None:
    exp_args, ln_args = arguments(random.Random(20261216))
    write("exp", mpmath.exp, exp_args)
    write("ln", mpmath.log, ln_args)
    expm1_args, log1p_args = arguments_1p(random.Random(20261217))
    write("expm1", mpmath.expm1, expm1_args)
    write("log1p", mpmath.log1p, log1p_args)
    write("tan", mpmath.tan, arguments_tan(random.Random(20261218)))


if __name__ == "__main__":
    main()
