//! The one error type of this crate.

use thiserror::Error;

/// Why a WES conversion was refused.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum WesError {
    /// An input lies outside its allowed range (this includes NaN and infinities).
    #[error("{field} = {value} is out of range: allowed {allowed}")]
    OutOfRange {
        /// The input's name, as a user writes it (for example `clearance`).
        field: &'static str,
        /// The value that was given.
        value: f64,
        /// The allowed range, with its unit.
        allowed: &'static str,
    },
    /// The mobility index is below the domain of a VCI formula (its denominator would reach 0).
    #[error(
        "{formula} is undefined for a mobility index of {mobility_index}: it needs MI > {minimum} (NRMM's fit does not reach such a light, high-clearance vehicle)"
    )]
    VciDomain {
        /// Which formula (`vci_1` or `vci_50`).
        formula: &'static str,
        /// The mobility index given.
        mobility_index: f64,
        /// The formula's lower limit on MI.
        minimum: f64,
    },
    /// A result is too large for f64.
    #[error("{quantity} overflows f64 for these inputs (check their units)")]
    Overflow {
        /// The quantity that overflowed.
        quantity: &'static str,
    },
}

/// Checks that `value` is finite and ≥ `min` (> `min` when `open_min`).
pub(crate) fn check_min(
    field: &'static str,
    value: f64,
    min: f64,
    open_min: bool,
    allowed: &'static str,
) -> Result<f64, WesError> {
    let above = if open_min { value > min } else { value >= min };
    if value.is_finite() && above {
        Ok(value)
    } else {
        Err(WesError::OutOfRange {
            field,
            value,
            allowed,
        })
    }
}

/// Returns `value` when it is finite, else an overflow error for `quantity`.
pub(crate) fn finite(quantity: &'static str, value: f64) -> Result<f64, WesError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(WesError::Overflow { quantity })
    }
}
