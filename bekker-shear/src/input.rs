//! The shear curve's inputs and the slip, each with its allowed range, stated once and
//! unit-free: this crate validates with it, and a front end checks a value in its own unit
//! system with it before converting (the bounds 0, 1, 1e12 and infinity need no unit).

use crate::curve::K2_MAX;
use crate::error::ShearError;

/// An input of the shear curve, or the slip.
///
/// ```
/// use bekker_shear::ShearInput;
/// assert_eq!(ShearInput::K2.allowed(), "[1, 1e12]");
/// assert!(ShearInput::Slip.contains(1.0) && !ShearInput::Slip.contains(20.0));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ShearInput {
    /// Bekker's slippage coefficient K1, 1/length, > 0.
    K1,
    /// Bekker's slippage coefficient K2, dimensionless, in [1, 1e12].
    K2,
    /// The slip i, a ratio in [0, 1].
    Slip,
}

impl ShearInput {
    /// The input's name as a user writes it (`k1`).
    pub fn name(self) -> &'static str {
        match self {
            ShearInput::K1 => "k1",
            ShearInput::K2 => "k2",
            ShearInput::Slip => "slip",
        }
    }

    /// The allowed range, unit-free: `(0, inf)`, `[1, 1e12]` or `[0, 1]`.
    pub fn allowed(self) -> &'static str {
        match self {
            ShearInput::K1 => "(0, inf)",
            ShearInput::K2 => "[1, 1e12]",
            ShearInput::Slip => "[0, 1]",
        }
    }

    /// Whether `value` lies in the allowed range (NaN and infinities never do).
    pub fn contains(self, value: f64) -> bool {
        value.is_finite()
            && match self {
                ShearInput::K1 => value > 0.0,
                ShearInput::K2 => (1.0..=K2_MAX).contains(&value),
                ShearInput::Slip => (0.0..=1.0).contains(&value),
            }
    }

    /// What the value is measured in, as this crate's errors say it (the crate works in any
    /// consistent length unit).
    pub fn unit(self) -> &'static str {
        match self {
            ShearInput::K1 => "1/length",
            ShearInput::K2 => "(dimensionless)",
            ShearInput::Slip => "(a ratio, not a percentage)",
        }
    }

    /// `value` when it lies in the allowed range, else the error that names the input.
    pub(crate) fn check(self, value: f64) -> Result<f64, ShearError> {
        if self.contains(value) {
            Ok(value)
        } else {
            Err(ShearError::OutOfRange {
                field: self.name(),
                value,
                allowed: self.allowed(),
                unit: self.unit(),
            })
        }
    }
}
