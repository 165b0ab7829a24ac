//! The one error type of this crate.

use thiserror::Error;

/// Why a shear-curve computation was refused.
///
/// Every variant names the offending input and the range it must lie in, so that a caller can
/// show the message to a user unchanged.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ShearError {
    /// K1 is so small that the peak's displacement S_m = ln(K2 + r)/(K1·r) overflows.
    #[error(
        "k1 = {k1:e} is too small: the peak displacement S_m = ln(K2 + r)/(K1 r) overflows (K1 must be about 1e-300 or more)"
    )]
    PeakOverflow {
        /// The K1 that was given.
        k1: f64,
    },
    /// An input lies outside its allowed range (this includes NaN and infinities).
    #[error("{field} = {value} is out of range: allowed {allowed}{}{unit}", if unit.is_empty() { "" } else { " " })]
    OutOfRange {
        /// The input's name, as a user writes it (for example `k2`).
        field: &'static str,
        /// The value that was given.
        value: f64,
        /// The allowed range or set, unit-free (`[1, 1e12]`).
        allowed: &'static str,
        /// What the value is measured in (`length`), empty for nothing.
        unit: &'static str,
    },
    /// A numerical integration did not reach its tolerance or produced a non-finite value.
    #[error(transparent)]
    Quadrature(#[from] QuadratureError),
}

/// Why a numerical integration was refused or failed.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum QuadratureError {
    /// The interval's ends are not finite or are in the wrong order.
    #[error("integration interval [{a}, {b}] must have finite ends with a <= b")]
    Interval {
        /// The lower end.
        a: f64,
        /// The upper end.
        b: f64,
    },
    /// The requested tolerance is not a finite number > 0.
    #[error("integration tolerance = {0} is out of range: allowed (0, inf)")]
    Tolerance(f64),
    /// The integrand or the sum produced NaN or an infinity.
    #[error(
        "the integral over [{a}, {b}] is not finite (the integrand returned NaN or an infinity)"
    )]
    NotFinite {
        /// The lower end.
        a: f64,
        /// The upper end.
        b: f64,
    },
    /// The error estimate stayed above the tolerance within the evaluation budget.
    #[error(
        "the integral over [{a}, {b}] did not converge: error estimate {estimate:e} > tolerance {tolerance:e} after {evaluations} evaluations"
    )]
    NotConverged {
        /// The lower end.
        a: f64,
        /// The upper end.
        b: f64,
        /// The error estimate reached.
        estimate: f64,
        /// The tolerance asked for.
        tolerance: f64,
        /// How many times the integrand was called.
        evaluations: u32,
    },
}

/// Checks that `value` is finite and lies in `[min, max]` (or `(min, max]` when `open_min`);
/// the error states the range `allowed` and its `unit`.
pub(crate) fn check_range(
    field: &'static str,
    value: f64,
    min: f64,
    open_min: bool,
    max: f64,
    allowed: &'static str,
    unit: &'static str,
) -> Result<f64, ShearError> {
    let above_min = if open_min { value > min } else { value >= min };
    if value.is_finite() && above_min && value <= max {
        Ok(value)
    } else {
        Err(ShearError::OutOfRange {
            field,
            value,
            allowed,
            unit,
        })
    }
}
