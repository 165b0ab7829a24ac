//! The formulas of one lane, each written once: the batch's loops call them for every lane
//! of a block (inlined, so that the loops vectorise) and [`crate::evaluate_one`] for its one.

use crate::{Compaction, Loading};

/// Eq. 19 and 8 for cohesion `c` (psi) and `tan` φ: the soil thrust from cohesion A·c, from
/// friction W·cos θ·tan φ and their sum H (lb), and the soil strength τmax = c + p·tan φ
/// (psi).
#[inline(always)]
pub(crate) fn thrust(loading: &Loading, c: f64, tan: f64) -> [f64; 4] {
    let cohesion = loading.area * c;
    let friction = loading.soil_weight * tan;
    [
        cohesion,
        friction,
        cohesion + friction,
        c + loading.pressure * tan,
    ]
}

/// The plate modulus kc/b + kφ of eq. 22.
#[inline(always)]
pub(crate) fn modulus(loading: &Loading, kc: f64, kphi: f64) -> f64 {
    kc / loading.spec.width + kphi
}

/// The exponents of the sinkage and of the compaction resistance from ln(kc/b + kφ) and
/// ln(n + 1): eq. 22, z = exp((ln p − ln(kc/b + kφ))/n), and eq. 23 with its exponent
/// restored, (load/l)^((n+1)/n) / ((n+1)·(kc + b·kφ)^(1/n)), in logarithms, with
/// ln(kc + b·kφ) = ln b + ln(kc/b + kφ).
#[inline(always)]
pub(crate) fn exponents(loading: &Loading, n: f64, ln_modulus: f64, ln_n1: f64) -> [f64; 2] {
    let ln_per_length = loading.ln_load - loading.ln_length;
    let ln_stiffness = loading.ln_width + ln_modulus;
    [
        (loading.ln_pressure - ln_modulus) / n,
        (n + 1.0) / n * ln_per_length - ln_stiffness / n - ln_n1,
    ]
}

/// The sinkage (in) from its exponential: 0 for a vehicle the soil does not carry.
#[inline(always)]
pub(crate) fn sinkage(loading: &Loading, exponential: f64) -> f64 {
    if loading.pressure == 0.0 {
        0.0
    } else {
        exponential
    }
}

/// The compaction resistance Rc (lb) from its exponential, in the loading's form: the
/// spreadsheet's, or N times one print's under W·cos θ/N; 0 for a vehicle the soil does not
/// carry.
#[inline(always)]
pub(crate) fn resistance(loading: &Loading, exponential: f64) -> f64 {
    match (loading.soil_weight != 0.0, loading.spec.compaction) {
        (false, _) => 0.0,
        (true, Compaction::Spreadsheet) => exponential,
        (true, Compaction::PerTrack) => f64::from(loading.spec.count) * exponential,
    }
}

/// A drawbar pull: a thrust less the compaction resistance, the grade and the internal
/// resistance (lb).
#[inline(always)]
pub(crate) fn pull(loading: &Loading, thrust: f64, resistance: f64) -> f64 {
    thrust - resistance - loading.losses
}

/// The drawbar pull from eq. 24's grouser thrust (lb).
#[inline(always)]
pub(crate) fn grouser_pull(loading: &Loading, thrust: [f64; 3], resistance: f64) -> f64 {
    pull(loading, loading.grouser_thrust(thrust), resistance)
}

/// The drawbar pull from the tractive force τmax·f (psi) over the contact area (lb).
#[inline(always)]
pub(crate) fn tractive_pull(loading: &Loading, force: f64, resistance: f64) -> f64 {
    pull(loading, force * loading.area, resistance)
}
