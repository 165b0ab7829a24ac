//! exp, ln, e^x − 1, ln(1 + x) and tan φ over slices of `f64`, branch-free where the argument
//! is in the fast range (a loop LLVM vectorises to four lanes under AVX2), std's functions for
//! the values outside it.
//!
//! Each reduces the argument with the integer and bit operations AVX2 has (no conversion
//! between `f64` and `i64`, which needs AVX-512) and evaluates a Taylor series (tan: a
//! convergent of a continued fraction) whose truncation error is far below half an ulp, so
//! that the error is that of the rounding steps: at most 1 ulp for exp and ln and 2 ulp for
//! e^x − 1, ln(1 + x) and tan by the accuracy tests (`tests/math.rs`, 10^7 arguments each
//! against a double-double oracle).
//!
//! - exp: x = k·ln 2 + r with |r| ≤ ln 2 / 2 (Cody and Waite's two-part ln 2, whose high
//!   part has 32 significant bits so that k·ln2_hi is exact), e^r = 1 + r + r²·Σ r^j/(j+2)!
//!   to j = 11 (the first term left out, r^14/14!, is below 5·10^-18 at |r| = 0.35), 2^k
//!   built in the exponent bits. Fast range |x| ≤ 708, where 2^k and the result are normal.
//! - ln: x = 2^k·z with z in [√½, √2) (k from the exponent bits of x·√2, computed on the bit
//!   pattern), f = z − 1, s = f/(2 + f), ln z = 2·atanh s = f − (f²/2 − s·(f²/2 + R)) with
//!   R = Σ 2·s^(2j)/(2j + 1) to j = 10 (|s| ≤ 0.172, the first term left out is below
//!   10^-18 of the result). Fast range: the positive normal numbers.
//! - e^x − 1 and ln(1 + x): the same reductions, written so that no digit is lost near
//!   x = 0 (see [`expm1_fast`] and [`log1p_fast`]); fast ranges |x| ≤ 708 and x > −1.
//! - tan φ of an angle in degrees, of its radians x = φ·(π/180) as std's `to_radians`
//!   rounds them (the argument std's tan is given): for x ≤ π/4, tan x = x + x·w·D(w)/Q(w)
//!   with w = x², and for π/4 < x < π/2, tan x = cot y = 1/y − y·D(w)/P(w) at y = π/2 − x
//!   (w = y², π/2 in two parts so that y keeps its digits near π/2, and the rounding of y
//!   corrected by its first-order term). P/Q is the convergent of Lambert's continued
//!   fraction tan z = z/(1 − z²/(3 − z²/(5 − …))) of denominator 17 (integer
//!   coefficients, exact in `f64`; its truncation error is below 10^-18 of tan on
//!   [0, π/4]) and D = (P − Q)/w, so that the rounding errors enter only the smaller
//!   term. Fast range: 0 ≤ x < π/2 (φ in [0, 90)).

use crate::isa::mul_add;

/// ln 2's high part (32 significant bits, so that k·LN2_HI is exact for |k| < 2^21).
const LN2_HI: f64 = f64::from_bits(0x3FE6_2E42_FEE0_0000);
/// ln 2 − LN2_HI.
const LN2_LO: f64 = f64::from_bits(0x3DEA_39EF_3579_3C76);
/// 1.5·2^52: adding it to a number of magnitude below 2^51 rounds it to an integer held in
/// the low bits of the sum's bit pattern.
const SHIFT: f64 = 6_755_399_441_055_744.0;
/// The widest |x| whose exp is computed by the polynomial.
pub(crate) const EXP_FAST: f64 = 708.0;

/// 1/(j + 2)! for j = 0..=11, lowest first.
const EXP_COEFFICIENTS: [f64; 12] = {
    let mut c = [0.0; 12];
    let mut factorial = 1.0;
    let mut j = 1;
    while j <= 13 {
        factorial *= j as f64;
        if j >= 2 {
            c[j - 2] = 1.0 / factorial;
        }
        j += 1;
    }
    c
};

/// 2/(2j + 1) for j = 1..=10, lowest first.
const LN_COEFFICIENTS: [f64; 10] = {
    let mut c = [0.0; 10];
    let mut j = 1;
    while j <= 10 {
        c[j - 1] = 2.0 / (2 * j + 1) as f64;
        j += 1;
    }
    c
};

/// π/2 − `FRAC_PI_2` (the double nearest π/2), rounded: FRAC_PI_2 + PIO2_LO is π/2 within
/// 1.5·10^-33.
const PIO2_LO: f64 = 6.123_233_995_736_766e-17;

/// The polynomials of tan z = z·P(w)/Q(w), w = z², from Lambert's continued fraction cut
/// after its denominator 17, lowest power first, and D(w) = (P(w) − Q(w))/w.
const TAN_P: [f64; 5] = [34_459_425.0, -4_729_725.0, 135_135.0, -990.0, 1.0];
const TAN_Q: [f64; 5] = [34_459_425.0, -16_216_200.0, 945_945.0, -13_860.0, 45.0];
const TAN_D: [f64; 4] = [11_486_475.0, -810_810.0, 12_870.0, -44.0];

/// Σ c\[i\]·x^i by Estrin's scheme: pairs c\[2i\] + c\[2i+1\]·x, then pairs of those in
/// x², and so on, so that the longest chain of dependent operations is log2(N) fused
/// multiply-adds instead of Horner's N (the loops over lanes are bound by that latency).
#[inline(always)]
fn polynomial<const FMA: bool, const N: usize>(x: f64, c: &[f64; N]) -> f64 {
    let mut terms = *c;
    let mut len = N;
    let mut power = x;
    while len > 1 {
        let half = len.div_ceil(2);
        for i in 0..half {
            terms[i] = if 2 * i + 1 < len {
                mul_add::<FMA>(terms[2 * i + 1], power, terms[2 * i])
            } else {
                terms[2 * i]
            };
        }
        len = half;
        power *= power;
    }
    terms[0]
}

/// The bits of √½ rounded down: x·2^-k lies in [√½, √2) for the k that the exponent bits of
/// x + (1.0 − √½) in bit-pattern arithmetic give.
const SQRT_HALF_BITS: u64 = 0x3FE6_A09E_667F_3BCD;
/// 2^52 as a bit pattern's exponent field: `from_bits(EXP52 | m) − 2^52` is m as `f64`.
const EXP52: u64 = 0x4330_0000_0000_0000;

/// e^x of one value in the fast range (|x| ≤ 708); any other value gives a wrong result,
/// which [`exp_into`] replaces.
#[inline(always)]
pub(crate) fn exp_fast<const FMA: bool>(x: f64) -> f64 {
    let t = mul_add::<FMA>(x, std::f64::consts::LOG2_E, SHIFT);
    let k = t - SHIFT;
    // k·LN2_HI is exact and close to x, so hi is exact.
    let hi = mul_add::<FMA>(-k, LN2_HI, x);
    let lo = k * LN2_LO;
    let r = hi - lo;
    let q = polynomial::<FMA, 12>(r, &EXP_COEFFICIENTS);
    // 1 + hi − lo + r²·q, with the exact hi added last but one.
    let er = 1.0 + (hi + mul_add::<FMA>(r * r, q, -lo));
    // k lies in [-1022, 1022]: the low bits of t hold it, offset by SHIFT's own bits.
    let biased = t.to_bits().wrapping_sub(SHIFT.to_bits()).wrapping_add(1023);
    er * f64::from_bits(biased << 52)
}

/// e^x − 1 of one value in the fast range (|x| ≤ 708); any other value gives a wrong result,
/// which [`expm1_one`] replaces. With x = k·ln 2 + r as in [`exp_fast`], p = e^r − 1 =
/// hi + (r²·q − lo) keeps its digits near r = 0, and e^x − 1 = 2^k·p + (2^k − 1) in fused
/// steps: 2^k − 1 is exact for −53 ≤ k ≤ 53 and below half an ulp of the result otherwise,
/// and at k = 0 the steps give p itself.
#[inline(always)]
pub(crate) fn expm1_fast<const FMA: bool>(x: f64) -> f64 {
    let t = mul_add::<FMA>(x, std::f64::consts::LOG2_E, SHIFT);
    let k = t - SHIFT;
    let hi = mul_add::<FMA>(-k, LN2_HI, x);
    let lo = k * LN2_LO;
    let r = hi - lo;
    let q = polynomial::<FMA, 12>(r, &EXP_COEFFICIENTS);
    let tail = mul_add::<FMA>(r * r, q, -lo);
    let p = hi + tail;
    // The rounding error of p, added back after the scaling, so that 2^k·p + (2^k − 1),
    // which cancels near |x| = ln 2 / 2, does not double p's rounding. It is exact where
    // |hi| ≥ |tail|, always at k = 0; at k ≠ 0 and r near 0 it may not be, but there
    // |2^k − 1| ≥ 1/2 and the error it leaves is far below an ulp of the result.
    let p_lo = tail - (p - hi);
    let biased = t.to_bits().wrapping_sub(SHIFT.to_bits()).wrapping_add(1023);
    let scale = f64::from_bits(biased << 52);
    let value = mul_add::<FMA>(scale, p_lo, mul_add::<FMA>(scale, p, scale - 1.0));
    // e^(−0) − 1 is −0, as std gives it (the steps above give +0).
    if x == 0.0 { x } else { value }
}

/// Whether e^x and e^x − 1 are computed by the polynomial: |x| ≤ 708 (not NaN).
#[inline(always)]
fn exp_inside(x: f64) -> bool {
    x.abs() <= EXP_FAST
}

/// Whether ln x is computed by [`ln_fast`]: x positive, normal and finite.
#[inline(always)]
fn ln_inside(x: f64) -> bool {
    (f64::MIN_POSITIVE..=f64::MAX).contains(&x)
}

/// Whether ln(1 + x) is computed by [`log1p_fast`]: x > −1 and finite.
#[inline(always)]
fn log1p_inside(x: f64) -> bool {
    x > -1.0 && x <= f64::MAX
}

/// ln(1 + x) of one value in the fast range (x > −1, finite); any other value gives a wrong
/// result, which [`log1p_one`] replaces. u = 1 + x rounded, c the rounding error of that sum
/// (exact: the two-sum of 1 and x, in the order of their magnitudes), and
/// ln(1 + x) = ln u + ln(1 + c/u) = ln u + c/u to far below an ulp (|c/u| ≤ 2^-53). u is a
/// positive normal number for every x > −1.
#[inline(always)]
pub(crate) fn log1p_fast<const FMA: bool>(x: f64) -> f64 {
    let u = 1.0 + x;
    let c = if x.abs() <= 1.0 {
        x - (u - 1.0)
    } else {
        1.0 - (u - x)
    };
    let value = ln_fast::<FMA>(u) + c / u;
    // ln(1 − 0) is −0, as std gives it (the sum above gives +0).
    if x == 0.0 { x } else { value }
}

/// ln x of one value in the fast range (positive, normal, finite); any other value gives a
/// wrong result, which [`ln_into`] replaces.
#[inline(always)]
fn ln_fast<const FMA: bool>(x: f64) -> f64 {
    let bits = x.to_bits();
    // The biased exponent of x/√½: k + 1023 with x = 2^k·z, z in [√½, √2).
    let biased = bits.wrapping_add(1.0f64.to_bits() - SQRT_HALF_BITS) >> 52;
    let z = f64::from_bits(bits.wrapping_sub(biased.wrapping_sub(1023) << 52));
    let k = f64::from_bits(EXP52 | biased) - (f64::from_bits(EXP52) + 1023.0);
    let f = z - 1.0;
    let s = f / (2.0 + f);
    let w = s * s;
    let r = polynomial::<FMA, 10>(w, &LN_COEFFICIENTS) * w;
    let half_square = 0.5 * f * f;
    mul_add::<FMA>(
        k,
        LN2_HI,
        f - (half_square - mul_add::<FMA>(s, half_square + r, k * LN2_LO)),
    )
}

/// Whether tan x is computed by [`tan_fast`]: 0 ≤ x < π/2.
#[inline(always)]
fn tan_inside(x: f64) -> bool {
    (0.0..std::f64::consts::FRAC_PI_2).contains(&x)
}

/// tan x of one value in the fast range (0 ≤ x < π/2, see the module's text); any other value
/// gives a wrong result, which [`tan_deg_into`] replaces. Branch-free: both forms are
/// computed and one is chosen, so that a loop over lanes vectorises.
#[inline(always)]
pub(crate) fn tan_fast<const FMA: bool>(x: f64) -> f64 {
    let near = x > std::f64::consts::FRAC_PI_4;
    // π/2 − x for x in (π/4, π/2): FRAC_PI_2 − x is exact (Sterbenz's lemma), the sum with
    // PIO2_LO rounds, and `rest` is what it rounded off (|difference| ≥ 2.2e-16 > PIO2_LO).
    let difference = std::f64::consts::FRAC_PI_2 - x;
    let y = difference + PIO2_LO;
    let rest = (difference - y) + PIO2_LO;
    let z = if near { y } else { x };
    let w = z * z;
    let d = polynomial::<FMA, 4>(w, &TAN_D);
    let ratio = d / if near {
        polynomial::<FMA, 5>(w, &TAN_P)
    } else {
        polynomial::<FMA, 5>(w, &TAN_Q)
    };
    let tan = mul_add::<FMA>(z * w, ratio, z);
    // cot(y + rest) = 1/y − y·D/P − rest·(1 + cot² y) to first order (rest is below an ulp
    // of y), its small terms summed before the one rounding of the difference. With FMA,
    // 1 − r·y is exact, and r·(1 − r·y) is most of the rounding error of r = 1/y.
    let r = 1.0 / z;
    let residual = if FMA {
        r * mul_add::<FMA>(-r, z, 1.0)
    } else {
        0.0
    };
    let tail = z * ratio;
    // cot² y from the uncorrected cotangent: 1/y² alone would be 2/3 too large at π/4.
    let cot = r - tail;
    let small = mul_add::<FMA>(rest, mul_add::<FMA>(cot, cot, 1.0), tail) - residual;
    let cot = r - small;
    if near { cot } else { tan }
}

/// Whether tan φ of an angle in degrees is computed by [`tan_fast`]: its radians, as std's
/// `to_radians` rounds them, in [0, π/2).
#[inline(always)]
fn tan_deg_inside(phi_deg: f64) -> bool {
    tan_inside(phi_deg.to_radians())
}

/// [`tan_fast`] of an angle in degrees (of its radians as `to_radians` rounds them).
#[inline(always)]
fn tan_deg_fast<const FMA: bool>(phi_deg: f64) -> f64 {
    tan_fast::<FMA>(phi_deg.to_radians())
}

/// std's tan of an angle in degrees, of the same radians.
fn tan_deg_std(phi_deg: f64) -> f64 {
    phi_deg.to_radians().tan()
}

/// tan φ of every angle of `phi_deg` (degrees) into `out` (of the same length), of its
/// radians as std's `to_radians` rounds them: [`tan_fast`] in one loop, then std's tan where
/// an angle is outside [0, 90) (negative, 90 or more, infinite, NaN).
#[inline(always)]
pub(crate) fn tan_deg_into<const FMA: bool>(phi_deg: &[f64], out: &mut [f64]) {
    map_into(
        phi_deg,
        out,
        tan_deg_inside,
        tan_deg_fast::<FMA>,
        tan_deg_std,
    );
}

/// tan φ of one angle in degrees: the bits of a lane of [`tan_deg_into`].
#[inline(always)]
pub(crate) fn tan_deg_one<const FMA: bool>(phi_deg: f64) -> f64 {
    if tan_deg_inside(phi_deg) {
        tan_deg_fast::<FMA>(phi_deg)
    } else {
        tan_deg_std(phi_deg)
    }
}

/// e^x of every value of `x` into `out` (of the same length): the polynomial in one loop
/// (which LLVM vectorises), then std's exp where a value is outside the fast range (large
/// magnitudes, infinities, NaN).
#[inline(always)]
pub(crate) fn exp_into<const FMA: bool>(x: &[f64], out: &mut [f64]) {
    map_into(x, out, exp_inside, exp_fast::<FMA>, f64::exp);
}

/// ln x of every value of `x` into `out` (of the same length): the polynomial in one loop,
/// then std's ln where a value is not a positive normal number (zero, subnormals, negative
/// numbers, infinities, NaN).
#[inline(always)]
pub(crate) fn ln_into<const FMA: bool>(x: &[f64], out: &mut [f64]) {
    map_into(x, out, ln_inside, ln_fast::<FMA>, f64::ln);
}

/// ln(x + 1) of every value of `x` into `out` (of the same length), x + 1 rounded first:
/// [`ln_into`]'s lanes of the rounded sums, bit for bit, without a buffer for the sums.
#[inline(always)]
pub(crate) fn ln_plus_one_into<const FMA: bool>(x: &[f64], out: &mut [f64]) {
    map_into(
        x,
        out,
        ln_plus_one_inside,
        ln_plus_one_fast::<FMA>,
        ln_plus_one_std,
    );
}

/// Whether ln(x + 1) (x + 1 rounded first) is computed by [`ln_fast`].
#[inline(always)]
fn ln_plus_one_inside(x: f64) -> bool {
    ln_inside(x + 1.0)
}

/// [`ln_fast`] of x + 1, rounded first.
#[inline(always)]
fn ln_plus_one_fast<const FMA: bool>(x: f64) -> f64 {
    ln_fast::<FMA>(x + 1.0)
}

/// std's ln of x + 1, rounded first.
fn ln_plus_one_std(x: f64) -> f64 {
    (x + 1.0).ln()
}

/// `fast` of every value of `x` into `out` (of the same length) in one loop (which LLVM
/// vectorises: `fast` is a branch-free polynomial, inlined), then `fallback` (std's function)
/// where a value is not `inside` the fast range. Each argument is a function item, compiled
/// into the kernel that calls this (a closure's body could be compiled outside it, without
/// the kernel's instruction set).
#[inline(always)]
fn map_into(
    x: &[f64],
    out: &mut [f64],
    inside: impl Fn(f64) -> bool + Copy,
    fast: impl Fn(f64) -> f64,
    fallback: fn(f64) -> f64,
) {
    let out = &mut out[..x.len()];
    for (o, &v) in out.iter_mut().zip(x) {
        *o = fast(v);
    }
    let mut all = true;
    for &v in x {
        all &= inside(v);
    }
    if !all {
        outside(x, out, inside, fallback);
    }
}

/// e^x − 1 of one value: the polynomial in its fast range, std's `exp_m1` outside it.
#[inline(always)]
pub(crate) fn expm1_one<const FMA: bool>(x: f64) -> f64 {
    if exp_inside(x) {
        expm1_fast::<FMA>(x)
    } else {
        x.exp_m1()
    }
}

/// ln(1 + x) of one value: the polynomial in its fast range, std's `ln_1p` outside it.
#[inline(always)]
pub(crate) fn log1p_one<const FMA: bool>(x: f64) -> f64 {
    if log1p_inside(x) {
        log1p_fast::<FMA>(x)
    } else {
        x.ln_1p()
    }
}

/// e^x of one value: the polynomial of [`exp_into`] in its fast range, std's exp outside it
/// (the same bits as a lane of [`exp_into`]).
#[inline(always)]
pub(crate) fn exp_one<const FMA: bool>(x: f64) -> f64 {
    if exp_inside(x) {
        exp_fast::<FMA>(x)
    } else {
        x.exp()
    }
}

/// ln x of one value: the polynomial of [`ln_into`] in its fast range, std's ln outside it
/// (the same bits as a lane of [`ln_into`]).
#[inline(always)]
pub(crate) fn ln_one<const FMA: bool>(x: f64) -> f64 {
    if ln_inside(x) {
        ln_fast::<FMA>(x)
    } else {
        x.ln()
    }
}

/// Replaces the values outside a function's fast range (not `inside` it) by std's `f`.
#[cold]
#[inline(never)]
fn outside(x: &[f64], out: &mut [f64], inside: impl Fn(f64) -> bool, f: fn(f64) -> f64) {
    for (o, &v) in out.iter_mut().zip(x) {
        if !inside(v) {
            *o = f(v);
        }
    }
}

/// How many values a kernel keeps on the stack at once: large enough that a loop over them
/// runs at full vector speed, small enough for the first-level cache.
pub(crate) const BLOCK: usize = 256;

/// Applies a fast function in place where every value of a block is in its fast range (one
/// pass to tell, one to compute, no copy), else value by value with the fallback.
#[inline(always)]
fn in_place(
    values: &mut [f64],
    inside: impl Fn(f64) -> bool,
    fast: impl Fn(f64) -> f64,
    one: impl Fn(f64) -> f64,
) {
    for block in values.chunks_mut(BLOCK) {
        let all = block.iter().fold(true, |all, &v| all & inside(v));
        if all {
            for v in block.iter_mut() {
                *v = fast(*v);
            }
        } else {
            for v in block.iter_mut() {
                *v = one(*v);
            }
        }
    }
}

/// A function of [`in_place`]'s kernel.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Function {
    Exp,
    Ln,
    Expm1,
    Log1p,
    TanDeg,
}

/// The kernel of [`crate::exp`], [`crate::ln`], [`crate::expm1`], [`crate::log1p`] and
/// [`crate::tan_deg`]: the
/// function applied in place to every value.
pub(crate) struct InPlace<'a>(pub(crate) Function, pub(crate) &'a mut [f64]);

impl crate::isa::Kernel for InPlace<'_> {
    type Output = ();

    #[inline(always)]
    fn run<const FMA: bool>(self) {
        let InPlace(function, values) = self;
        match function {
            Function::Exp => in_place(values, exp_inside, exp_fast::<FMA>, exp_one::<FMA>),
            Function::Ln => in_place(values, ln_inside, ln_fast::<FMA>, ln_one::<FMA>),
            Function::Expm1 => in_place(values, exp_inside, expm1_fast::<FMA>, expm1_one::<FMA>),
            Function::Log1p => in_place(values, log1p_inside, log1p_fast::<FMA>, log1p_one::<FMA>),
            Function::TanDeg => in_place(
                values,
                tan_deg_inside,
                tan_deg_fast::<FMA>,
                tan_deg_one::<FMA>,
            ),
        }
    }
}
