//! The one error type of this crate.

use bekker_shear::ShearError;
use thiserror::Error;

/// Why a soil computation was refused.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum SoilError {
    /// An input lies outside its allowed range (this includes NaN and infinities).
    #[error("{field} = {value} is out of range: allowed {allowed}{}{unit}", if unit.is_empty() { "" } else { " " })]
    OutOfRange {
        /// The input's name, as a user writes it (for example `friction_angle_deg`).
        field: &'static str,
        /// The value that was given.
        value: f64,
        /// The allowed range or set, unit-free (`[0, inf)`).
        allowed: &'static str,
        /// The unit of the value and the range (`psi`), empty for none.
        unit: &'static str,
    },
    /// kc and kφ are both zero, so the soil carries no load and sinkage is unbounded.
    #[error(
        "kc and kphi are both 0: the soil would have no bearing strength (at least one must be > 0)"
    )]
    NoBearingStrength,
    /// A result is too large for f64 (for example a sinkage with a very small n).
    #[error("{quantity} overflows f64 for these inputs (check their units)")]
    Overflow {
        /// The quantity that overflowed.
        quantity: &'static str,
    },
    /// Terzaghi's bearing-capacity factors exceed f64 at this angle of internal friction
    /// (N_q grows as e^(π tan φ)): a property of φ alone, whatever the units.
    #[error(
        "Terzaghi's bearing-capacity factors exceed f64 at friction_angle_deg = {phi_deg} (N_q grows as e^(pi tan phi); they are finite up to about 89.74 degrees)"
    )]
    BearingFactorsUndefined {
        /// The angle of internal friction, degrees.
        phi_deg: f64,
    },
    /// A driven rigid wheel would sink past its axle: no entry angle up to 90° carries its
    /// load.
    #[error(
        "the wheel would sink past its axle under Wong and Reece's stresses (even an entry angle of 90 degrees does not carry its load): a larger or wider wheel, or a lighter load, is needed"
    )]
    SinksPastAxle,
    /// The K1/K2 shear coefficients are invalid.
    #[error(transparent)]
    Shear(#[from] ShearError),
}

/// Checks that `value` is finite and ≥ `min` (> `min` when `open_min`); the error states the
/// range `allowed` and its `unit`.
pub(crate) fn check_min(
    field: &'static str,
    value: f64,
    min: f64,
    open_min: bool,
    allowed: &'static str,
    unit: &'static str,
) -> Result<f64, SoilError> {
    let above = if open_min { value > min } else { value >= min };
    if value.is_finite() && above {
        Ok(value)
    } else {
        Err(SoilError::OutOfRange {
            field,
            value,
            allowed,
            unit,
        })
    }
}

/// Returns `value` when it is finite, else an overflow error for `quantity`.
pub(crate) fn finite(quantity: &'static str, value: f64) -> Result<f64, SoilError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(SoilError::Overflow { quantity })
    }
}
