//! The one error type of this crate.

use thiserror::Error;

/// Why a batch was refused. Every input is checked in one pass before anything is computed,
/// and the error names the first bad lane (its index in the input slices) and field.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum BatchError {
    /// A lane's input lies outside its allowed range (NaN and infinities included).
    #[error("{field}[{lane}] = {value} is out of range: allowed {allowed}{}{unit}", if unit.is_empty() { "" } else { " " })]
    OutOfRange {
        /// The input's name as a scenario file writes it (`soil.kphi`).
        field: &'static str,
        /// The lane's index in the batch.
        lane: usize,
        /// The value given.
        value: f64,
        /// The allowed range, unit-free (`[0, inf)`).
        allowed: &'static str,
        /// The unit of the value and the range, empty for none.
        unit: &'static str,
    },
    /// A lane's kc and kφ are both zero: that soil carries no load.
    #[error(
        "soil.kc[{lane}] and soil.kphi[{lane}] are both 0: the soil would have no bearing strength (at least one must be > 0)"
    )]
    NoBearingStrength {
        /// The lane's index in the batch.
        lane: usize,
    },
    /// An input slice is not as long as the batch.
    #[error("{field} has {len} values where the batch has {lanes} lanes")]
    Length {
        /// The input's name.
        field: &'static str,
        /// The slice's length.
        len: usize,
        /// The batch's length (that of its first input).
        lanes: usize,
    },
    /// A value the same for every lane (the vehicle's, the operating point's, the soil's
    /// cone depth) lies outside its allowed range.
    #[error("{field} = {value} is out of range: allowed {allowed}")]
    Shared {
        /// The value's name (`vehicle.width`).
        field: &'static str,
        /// The value given.
        value: f64,
        /// The allowed range, with its unit.
        allowed: &'static str,
    },
}
