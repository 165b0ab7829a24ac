//! The accuracy of the vector exp, ln, e^x − 1, ln(1 + x) and tan: at most 1 ulp (exp, ln) and 2
//! ulp (the other three) from the exact value at 10^7 arguments each, on every instruction set
//! this CPU has, measured against a double-double oracle (about 100 bits) that is itself
//! checked against mpmath at 5,000 arguments (`tests/reference/make_reference.py` writes
//! `mpmath.txt`).
//! Outside the fast range every lane is std's own value, bit for bit.

use bekker_batch::Isa;

/// A double-double number hi + lo with |lo| ≤ ulp(hi)/2.
#[derive(Debug, Clone, Copy)]
struct Dd(f64, f64);

fn two_sum(a: f64, b: f64) -> Dd {
    let s = a + b;
    let v = s - a;
    Dd(s, (a - (s - v)) + (b - v))
}

fn two_prod(a: f64, b: f64) -> Dd {
    let p = a * b;
    Dd(p, a.mul_add(b, -p))
}

impl Dd {
    fn add(self, o: Dd) -> Dd {
        let s = two_sum(self.0, o.0);
        let t = two_sum(self.1, o.1);
        let s = two_sum(s.0, s.1 + t.0);
        two_sum(s.0, s.1 + t.1)
    }

    fn mul(self, o: Dd) -> Dd {
        let p = two_prod(self.0, o.0);
        two_sum(p.0, p.1 + (self.0 * o.1 + self.1 * o.0))
    }

    /// Times a power of two (exact).
    fn scale(self, k: f64) -> Dd {
        Dd(self.0 * k, self.1 * k)
    }

    /// Over a double-double d: q = hi/d.hi, then the remainder's quotient added.
    fn over(self, d: Dd) -> Dd {
        let q = self.0 / d.0;
        let r = self.add(d.mul(Dd(-q, 0.0)));
        two_sum(q, r.0 / d.0)
    }

    /// Over a double d, to double-double precision (1/d itself is not exact).
    fn div(self, d: f64) -> Dd {
        let q = self.0 / d;
        let p = two_prod(q, d);
        two_sum(q, (((self.0 - p.0) - p.1) + self.1) / d)
    }
}

/// ln 2 to about 160 bits, in three parts.
const LN2: [f64; 3] = [
    std::f64::consts::LN_2,
    2.319_046_813_846_299_6e-17,
    5.707_708_438_416_212e-34,
];

/// e^x = (1 + y)·2^k with y a double-double of relative precision about 2^-100 (so that
/// e^x − 1 keeps it near x = 0): x − k·ln 2 in double-double, the series of e^r − 1 at
/// r/2^10, squared back ten times as (1 + y)² − 1 = 2y + y².
fn exp_parts(x: f64) -> (i32, Dd) {
    let k = (x / LN2[0]).round();
    let r = Dd(x, 0.0)
        .add(two_prod(-k, LN2[0]))
        .add(two_prod(-k, LN2[1]))
        .add(Dd(-k * LN2[2], 0.0));
    let t = r.scale(1.0 / 1024.0);
    // e^t − 1 = t + t²/2 + … : |t| < 3.4e-4, so 12 terms leave < 1e-45.
    let mut term = t;
    let mut sum = t;
    for n in 2..=12 {
        term = term.mul(t).div(f64::from(n));
        sum = sum.add(term);
    }
    for _ in 0..10 {
        sum = sum.scale(2.0).add(sum.mul(sum));
    }
    (k as i32, sum)
}

/// e^x = m·2^k, m a double-double near [0.7, 1.42].
fn exp_oracle(x: f64) -> (i32, Dd) {
    let (k, y) = exp_parts(x);
    (k, Dd(1.0, 0.0).add(y))
}

/// ln x by one Newton step from std's ln: y = y0 + (x·e^(−y0) − 1), whose error is the
/// square of y0's (below 1e-32). With e^(−y0) = (1 + s)·2^k and x' = x·2^k near 1,
/// x·e^(−y0) − 1 = (x' − 1) + x'·s: x' − 1 is exact, so nothing cancels near x = 1.
fn ln_oracle(x: f64) -> Dd {
    let y0 = x.ln();
    let (k, s) = exp_parts(-y0);
    // x·2^k in two exact steps (neither overflows nor underflows for a normal x).
    let half = f64::from(k / 2);
    let scaled = x * 2f64.powf(half) * 2f64.powf(f64::from(k) - half);
    let t = Dd(scaled - 1.0, 0.0).add(s.mul(Dd(scaled, 0.0)));
    Dd(y0, 0.0).add(t)
}

/// e^x − 1 = m·2^0: the series' y itself where the reduction's k is 0 (|x| < ln 2 / 2), else
/// (1 + y)·2^k − 1 in double-double, which cancels at most a bit there (|e^x − 1| > 0.29).
fn expm1_oracle(x: f64) -> (i32, Dd) {
    let (k, y) = exp_parts(x);
    if k == 0 {
        return (0, y);
    }
    (0, Dd(1.0, 0.0).add(y).scale(pow2(k)).add(Dd(-1.0, 0.0)))
}

/// ln(1 + x) by one Newton step from std's ln_1p, as [`ln_oracle`] does for ln: with
/// e^(−y0) = (1 + s)·2^k and u = 1 + x exactly (a two-sum), (1 + x)·e^(−y0) − 1 =
/// (u·2^k − 1) + u·2^k·s, in which u·2^k − 1 is exact in double-double, so nothing cancels
/// near x = 0. For x up to 1e300.
fn log1p_oracle(x: f64) -> (i32, Dd) {
    let y0 = x.ln_1p();
    let (k, s) = exp_parts(-y0);
    let scaled = two_sum(1.0, x).scale(pow2(k));
    let t = scaled.add(Dd(-1.0, 0.0)).add(scaled.mul(s));
    (0, Dd(y0, 0.0).add(t))
}

/// π/2 to about 160 bits, in three parts.
const PIO2: [f64; 3] = [
    std::f64::consts::FRAC_PI_2,
    6.123_233_995_736_766e-17,
    -1.497_384_904_859_169_8e-33,
];

/// sin y and cos y of a double-double y in [0, π/4 + 1e-16] by their Taylor series: y^31/31!
/// is below 10^-37 there, and no term cancels more than a bit of the sum.
fn sin_cos(y: Dd) -> (Dd, Dd) {
    let square = y.mul(y);
    let (mut sin, mut cos) = (y, Dd(1.0, 0.0));
    let (mut odd, mut even) = (y, Dd(1.0, 0.0));
    for k in 1..=16 {
        let k = f64::from(k);
        even = even.mul(square).div(-(2.0 * k - 1.0) * (2.0 * k));
        odd = odd.mul(square).div(-(2.0 * k) * (2.0 * k + 1.0));
        cos = cos.add(even);
        sin = sin.add(odd);
    }
    (sin, cos)
}

/// tan of the radians of `phi_deg` as `to_radians` rounds them (the argument the kernel and
/// std's tan are given): sin x / cos x up to π/4, cos y / sin y at y = π/2 − x in
/// double-double beyond, so that nothing cancels near π/2.
fn tan_oracle(phi_deg: f64) -> (i32, Dd) {
    tan_of_radians(phi_deg.to_radians())
}

fn tan_of_radians(x: f64) -> (i32, Dd) {
    if x <= std::f64::consts::FRAC_PI_4 {
        let (sin, cos) = sin_cos(Dd(x, 0.0));
        return (0, sin.over(cos));
    }
    let y = Dd(PIO2[0], PIO2[1]).add(Dd(-x, 0.0)).add(Dd(PIO2[2], 0.0));
    let (sin, cos) = sin_cos(y);
    (0, cos.over(sin))
}

fn pow2(e: i32) -> f64 {
    // 2^e for e in [-1022, 1023], exactly.
    f64::from_bits(((e + 1023) as u64) << 52)
}

/// The error of `got` in ulps of the exact value `exact · 2^e`, measured at the scale of
/// `exact` (so that no subnormal part loses the oracle's precision).
fn ulps(got: f64, e: i32, exact: Dd) -> f64 {
    // got·2^-e in two exact steps.
    let half = e / 2;
    let scaled = got * pow2(-half) * pow2(-(e - half));
    let ulp = {
        let a = exact.0.abs();
        f64::from_bits(a.to_bits() + 1) - a
    };
    ((scaled - exact.0) - exact.1) / ulp
}

fn splitmix(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

fn uniform(state: &mut u64, lo: f64, hi: f64) -> f64 {
    lo + (hi - lo) * ((splitmix(state) >> 11) as f64 / (1u64 << 53) as f64)
}

/// ±10^e with e uniform in [lo, hi], the sign drawn too.
fn signed_log_uniform(state: &mut u64, lo: f64, hi: f64) -> f64 {
    let magnitude = 10f64.powf(uniform(state, lo, hi));
    if splitmix(state) & 1 == 0 {
        magnitude
    } else {
        -magnitude
    }
}

#[test]
fn the_oracle_agrees_with_mpmath() {
    let text = include_str!("reference/mpmath.txt");
    let bits = |s: &str| f64::from_bits(u64::from_str_radix(s, 16).expect("hex bits"));
    let mut count = 0;
    for line in text.lines() {
        let parts: Vec<&str> = line.split(' ').collect();
        let (x, e, hi, lo) = (
            bits(parts[1]),
            parts[2].parse::<i32>().expect("e"),
            bits(parts[3]),
            bits(parts[4]),
        );
        let (oracle_e, oracle) = match parts[0] {
            "exp" => exp_oracle(x),
            "expm1" => expm1_oracle(x),
            "log1p" => log1p_oracle(x),
            "tan" => tan_of_radians(x),
            _ => (0, ln_oracle(x)),
        };
        // The oracle's value scaled to the file's power: m·2^(k−e), exact.
        let shift = pow2(oracle_e - e);
        let (a, b) = (oracle.0 * shift, oracle.1 * shift);
        // hi lies in [1, 2): the error is relative, and 1e-28 is 10^-12 of an ulp (the ten
        // squarings multiply the series' double-double rounding, 2^-104, by about 2^10).
        let error = ((a - hi) + (b - lo)).abs();
        assert!(error <= 1e-28, "{line}: oracle off by {error:e}");
        count += 1;
    }
    assert_eq!(count, 4_999);
}

/// Runs `f` on batches of `count` arguments drawn by `draw` and returns the largest error in
/// ulps on each instruction set, with the argument where it occurs.
fn worst(
    count: usize,
    mut draw: impl FnMut(&mut u64) -> f64,
    f: fn(Isa, &mut [f64]),
    oracle: fn(f64) -> (i32, Dd),
) -> Vec<(Isa, f64, f64)> {
    let isas = Isa::all_available();
    let mut worst: Vec<(Isa, f64, f64)> = isas.iter().map(|&i| (i, 0.0, 0.0)).collect();
    let mut state = 0x5EED;
    let mut done = 0;
    let mut args = vec![0.0; 4093];
    let mut out = args.clone();
    while done < count {
        let len = args.len().min(count - done);
        for a in &mut args[..len] {
            *a = draw(&mut state);
        }
        let exact: Vec<(i32, Dd)> = args[..len].iter().map(|&x| oracle(x)).collect();
        for (slot, &isa) in worst.iter_mut().zip(&isas) {
            out[..len].copy_from_slice(&args[..len]);
            f(isa, &mut out[..len]);
            for ((&x, &got), &(e, m)) in args[..len].iter().zip(&out[..len]).zip(&exact) {
                let u = ulps(got, e, m).abs();
                if u.is_nan() || u > slot.1 {
                    *slot = (isa, if u.is_nan() { f64::INFINITY } else { u }, x);
                }
            }
        }
        done += len;
    }
    worst
}

/// Prints the worst error of each instruction set and asserts it is within `bound` ulps.
fn assert_within(name: &str, bound: f64, results: Vec<(Isa, f64, f64)>) {
    for (isa, ulp, x) in results {
        println!("{name} on {isa:?}: at most {ulp:.3} ulp (at x = {x:e})");
        assert!(ulp <= bound, "{name} on {isa:?}: {ulp} ulp at x = {x:e}");
    }
}

#[test]
fn exp_is_within_one_ulp_at_ten_million_arguments() {
    // 6·10^6 over the whole fast range, 3·10^6 over |x| ≤ 1 (the sinkage's and compaction's
    // usual exponents), 10^6 at |x| ≤ 1e-8, where e^x − 1 is about x.
    let mut n = 0u64;
    let results = worst(
        10_000_000,
        |s| {
            n += 1;
            match n % 10 {
                0 => uniform(s, -1e-8, 1e-8),
                1..=3 => uniform(s, -1.0, 1.0),
                _ => uniform(s, -708.0, 708.0),
            }
        },
        bekker_batch::exp,
        exp_oracle,
    );
    assert_within("exp", 1.0, results);
}

#[test]
fn ln_is_within_one_ulp_at_ten_million_arguments() {
    // 5·10^6 over every binade of the normal numbers, 3·10^6 over [0.5, 2] and 2·10^6 within
    // 1e-6 of 1 (where ln x is small and the reduction's cancellation would show).
    let mut n = 0u64;
    let results = worst(
        10_000_000,
        |s| {
            n += 1;
            match n % 10 {
                0 | 1 => 1.0 + uniform(s, -1e-6, 1e-6),
                2..=4 => uniform(s, 0.5, 2.0),
                _ => uniform(s, 1.0, 2.0) * 2f64.powi((splitmix(s) % 2046) as i32 - 1022),
            }
        },
        bekker_batch::ln,
        |x| (0, ln_oracle(x)),
    );
    assert_within("ln", 1.0, results);
}

#[test]
fn expm1_is_within_two_ulp_at_ten_million_arguments() {
    // 4·10^6 over the whole fast range, 2·10^6 over |x| ≤ 1 and 10^6 over the reduction's
    // k = 0 interval |x| ≤ 0.35 (the shear curve's arguments), 2·10^6 at |x| ≤ 1e-8 and 10^6
    // of magnitudes log-uniform from 1e-300 to 1, of either sign.
    let mut n = 0u64;
    let results = worst(
        10_000_000,
        |s| {
            n += 1;
            match n % 10 {
                0 | 1 => uniform(s, -1e-8, 1e-8),
                2 | 3 => uniform(s, -1.0, 1.0),
                4 => uniform(s, -0.35, 0.35),
                5 => signed_log_uniform(s, -300.0, 0.0),
                _ => uniform(s, -708.0, 708.0),
            }
        },
        bekker_batch::expm1,
        expm1_oracle,
    );
    assert_within("expm1", 2.0, results);
}

#[test]
fn log1p_is_within_two_ulp_at_ten_million_arguments() {
    // 10^6 at |x| ≤ 1e-8 and 10^6 of magnitudes log-uniform from 1e-300 to 1 (of either
    // sign, above −1), 3·10^6 over [−0.5, 1], 2·10^6 over (−1, −0.5) (1 + x near 0), 3·10^6
    // log-uniform over [1, 1e300].
    let mut n = 0u64;
    let results = worst(
        10_000_000,
        |s| {
            n += 1;
            match n % 10 {
                0 => uniform(s, -1e-8, 1e-8),
                1 => signed_log_uniform(s, -300.0, 0.0).max(-1.0 + f64::EPSILON),
                2..=4 => uniform(s, -0.5, 1.0),
                5 | 6 => uniform(s, -1.0, -0.5).max(-1.0 + f64::EPSILON),
                _ => 10f64.powf(uniform(s, 0.0, 300.0)),
            }
        },
        bekker_batch::log1p,
        log1p_oracle,
    );
    assert_within("log1p", 2.0, results);
}

#[test]
fn tan_is_within_two_ulp_at_ten_million_arguments() {
    // Angles in degrees: 5·10^6 over [0, 90), 2·10^6 within 10^-6 of 45 (where the kernel
    // changes from tan x to cot(π/2 − x)), 10^6 at 90 − 10^u for u in [−13, 0] (tan up to
    // 6·10^14) and 10^6 among the 4,096 doubles just below 90 (the last of which has radians
    // one ulp below π/2 and a tangent of 3.5·10^15), 5·10^5 of magnitudes log-uniform from
    // 1e-300 to 1 and 5·10^5 subnormal ones.
    let mut n = 0u64;
    let results = worst(
        10_000_000,
        |s| {
            n += 1;
            match n % 20 {
                0..=3 => 45.0 + uniform(s, -1e-6, 1e-6),
                4 | 5 => 90.0 - 10f64.powf(uniform(s, -13.0, 0.0)),
                6 | 7 => f64::from_bits(90f64.to_bits() - 1 - splitmix(s) % 4096),
                8 => 10f64.powf(uniform(s, -300.0, 0.0)),
                9 => f64::from_bits(1 + splitmix(s) % (f64::MIN_POSITIVE.to_bits() - 1)),
                _ => uniform(s, 0.0, 90.0),
            }
        },
        bekker_batch::tan_deg,
        tan_oracle,
    );
    assert_within("tan", 2.0, results);
}

#[test]
fn outside_the_fast_range_every_lane_is_std_s() {
    let exp_args = [
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
        708.000_000_000_1,
        709.78,
        710.0,
        -708.1,
        -745.0,
        -745.2,
        -1e300,
        1e300,
    ];
    let ln_args = [
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
        0.0,
        -0.0,
        -1.0,
        -f64::MIN_POSITIVE,
        5e-324,
        1e-310,
        f64::MIN_POSITIVE * 0.999,
    ];
    let log1p_args = [
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
        -1.0,
        -1.000_000_000_1,
        -2.0,
        -1e300,
    ];
    // Angles in degrees whose radians are not in [0, π/2): 90 itself (to_radians gives the
    // double nearest π/2), beyond it, below 0, not finite.
    let tan_args = [
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
        90.0,
        90.000_000_1,
        135.0,
        -f64::MIN_POSITIVE,
        -45.0,
        1e300,
    ];
    let tan_deg = |x: f64| x.to_radians().tan();
    for isa in Isa::all_available() {
        // Each special value in each lane position, beside ordinary lanes.
        for (args, f, reference) in [
            (
                &exp_args[..],
                bekker_batch::exp as fn(Isa, &mut [f64]),
                f64::exp as fn(f64) -> f64,
            ),
            (&ln_args[..], bekker_batch::ln, f64::ln),
            (&exp_args[..], bekker_batch::expm1, f64::exp_m1),
            (&log1p_args[..], bekker_batch::log1p, f64::ln_1p),
            (&tan_args[..], bekker_batch::tan_deg, tan_deg),
        ] {
            for &special in args {
                for position in 0..5 {
                    let mut lanes = [0.5, 1.5, 2.5, 3.5, 4.5];
                    lanes[position] = special;
                    let expected: Vec<f64> = lanes.iter().map(|&x| reference(x)).collect();
                    f(isa, &mut lanes);
                    let got = lanes[position];
                    let want = expected[position];
                    assert!(
                        got.to_bits() == want.to_bits() || (got.is_nan() && want.is_nan()),
                        "{isa:?} at {special:e}: {got:e} where std gives {want:e}"
                    );
                }
            }
        }
    }
}

#[test]
fn exact_points_are_exact() {
    // e^0 = 1 and ln 1 = 0 exactly (the reductions give r = 0 and f = 0), and ln 2^k = k·ln 2
    // to within an ulp.
    for isa in Isa::all_available() {
        let mut v = [0.0, -0.0];
        bekker_batch::exp(isa, &mut v);
        assert_eq!(v, [1.0, 1.0]);
        let mut v = [1.0];
        bekker_batch::ln(isa, &mut v);
        assert_eq!(v[0], 0.0);
        let mut powers: Vec<f64> = (-1022..=1023).map(pow2).collect();
        bekker_batch::ln(isa, &mut powers);
        for (k, got) in (-1022..=1023).zip(powers) {
            let exact = f64::from(k) * std::f64::consts::LN_2;
            assert!(
                (got - exact).abs() <= exact.abs() * f64::EPSILON,
                "ln 2^{k} = {got}"
            );
        }
    }
}

#[test]
fn every_length_is_covered_including_the_tail() {
    // Lengths 0 to 9 cover an empty slice, partial chunks and chunks plus a tail.
    for isa in Isa::all_available() {
        for len in 0..10 {
            let args: Vec<f64> = (0..len).map(|i| 0.3 * f64::from(i as u32) - 1.0).collect();
            let mut e = args.clone();
            bekker_batch::exp(isa, &mut e);
            let mut l: Vec<f64> = args.iter().map(|x| x.abs() + 0.1).collect();
            let l_args = l.clone();
            bekker_batch::ln(isa, &mut l);
            for i in 0..len {
                assert!((e[i] - args[i].exp()).abs() <= 2.0 * f64::EPSILON * e[i]);
                assert!(
                    (l[i] - l_args[i].ln()).abs() <= 2.0 * f64::EPSILON * l[i].abs().max(1e-300)
                );
            }
        }
    }
}
