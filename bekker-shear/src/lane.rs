//! The shear curve's formulas on plain numbers, one lane of them at a time: what
//! [`ShearCurve`](crate::ShearCurve)'s methods compute, written once here so that a batch
//! kernel can run them over arrays of curves (structure of arrays, a loop a formula, which a
//! compiler vectorises when the elementary functions are branch-free) and get the curve's own
//! bits. Each function is the curve's formula without its checks: the caller passes values a
//! valid curve holds (K2 in [1, 10^12], r, α and β from [`shape`], u ≥ 0).
//!
//! Notation as in the curve: u = K1·S, r = √(K2² − 1), α = −K2 + r, β = −K2 − r, the scaled
//! bracket h(u) = e^(α·u)·(1 − e^(−2r·u))/(2r) (eq. 6 divided by 2r).

use crate::Elementary;

/// r, α and β of K2 (eq. 6): r = √(K2 − 1)·√(K2 + 1), which neither overflows nor loses
/// digits near K2 = 1; α = −1/(K2 + r), the same as −K2 + r without its cancellation at
/// large K2; β = −(K2 + r).
#[inline(always)]
pub fn shape(k2: f64) -> [f64; 3] {
    let r = (k2 - 1.0).sqrt() * (k2 + 1.0).sqrt();
    [r, -1.0 / (k2 + r), -(k2 + r)]
}

/// u_m = K1·S_m, the peak of the bracket (eq. 7): S_m = ln((K2 + r)/(K2 − r))/(2·K1·r) =
/// ln(K2 + r)/(K1·r), since (K2 + r)(K2 − r) = 1. ln(K2 + r) = ln(1 + (K2 − 1) + r) keeps the
/// digits near K2 = 1, where the limit is 1.
#[inline(always)]
pub fn peak<M: Elementary>(k2: f64, r: f64) -> f64 {
    let log = M::ln_1p((k2 - 1.0) + r) / r;
    if r > 0.0 { log } else { 1.0 }
}

/// h(u) and e^(−2r·u) − 1 (0 at r = 0, where h = u·e^(α·u), the critically damped limit).
#[inline(always)]
pub fn h_and_growth<M: Elementary>(r: f64, alpha: f64, u: f64) -> [f64; 2] {
    if r > 0.0 {
        let growth = M::exp_m1(-2.0 * r * u);
        [M::exp(alpha * u) * (-growth / (2.0 * r)), growth]
    } else {
        [M::exp(alpha * u) * u, 0.0]
    }
}

/// h(u)/h(u_ref) for u ≥ 0, written as a product of two ratios that neither underflows nor
/// overflows: e^(α·(u − u_ref)) times (e^(−2r·u) − 1)/`growth_ref` (u/u_ref at r = 0), with
/// `growth_ref` = e^(−2r·u_ref) − 1 from [`h_and_growth`]. 0 at u = 0 and where the decay
/// underflows (u = ∞ among them).
#[inline(always)]
pub fn ratio<M: Elementary>(r: f64, alpha: f64, [u_ref, growth_ref]: [f64; 2], u: f64) -> f64 {
    let decay = M::exp(alpha * (u - u_ref));
    let growth = if r > 0.0 {
        M::exp_m1(-2.0 * r * u) / growth_ref
    } else {
        u / u_ref
    };
    if u == 0.0 || decay == 0.0 {
        0.0
    } else {
        decay * growth
    }
}

/// The difference form of ∫₀^U h(u) du: (E(α) − E(β))/(2r) with E(c) = (e^(c·U) − 1)/c,
/// and its condition number E(α)/(E(α) − E(β)) (it is well conditioned unless r·U is small).
/// Also e^(α·U) − 1 and e^(β·U) − 1, which the complement form reuses. Returns
/// `[e^(αU) − 1, e^(βU) − 1, integral, condition]`; the integral is meaningless at r = 0.
#[inline(always)]
pub fn difference<M: Elementary>(alpha: f64, beta: f64, r: f64, big_u: f64) -> [f64; 4] {
    let ma = M::exp_m1(alpha * big_u);
    let mb = M::exp_m1(beta * big_u);
    let (ea, eb) = (ma / alpha, mb / beta);
    [ma, mb, (ea - eb) / (2.0 * r), ea / (ea - eb)]
}

/// The largest condition number at which the difference form is taken without comparing it
/// with the complement form.
pub const DIFFERENCE_CONDITION: f64 = 4.0;

/// Whether the mean over [0, U] is the power series' (K2 + r)·U ≤ 1: a short contact or a
/// small slip, where both closed forms cancel.
#[inline(always)]
pub fn takes_series(beta: f64, big_u: f64) -> bool {
    -beta * big_u <= 1.0
}
