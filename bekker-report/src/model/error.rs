//! The model's errors: why a report could not be made, and what went wrong with one vehicle.

use bekker_shear::ShearError;
use bekker_soil::SoilError;
use bekker_vehicle::VehicleError;
use bekker_wes::WesError;
use thiserror::Error;

/// Why a report could not be made.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ReportError {
    /// The scenario has no vehicle.
    #[error("the scenario has no vehicle: add at least one")]
    NoVehicles,
    /// An operating-point input lies outside its allowed range.
    #[error("{field} = {value} is out of range: allowed {allowed} {unit}")]
    OutOfRange {
        /// The input's name (for example `x`).
        field: &'static str,
        /// The value that was given.
        value: f64,
        /// The allowed range, unit-free.
        allowed: &'static str,
        /// The unit of the value and the range.
        unit: &'static str,
    },
    /// The soil is invalid.
    #[error("soil: {0}")]
    Soil(#[from] SoilError),
    /// The operating point's slip or peak rule is invalid.
    #[error("operating point: {0}")]
    Shear(#[from] ShearError),
    /// One vehicle could not be evaluated.
    #[error("vehicle '{vehicle}': {problem}")]
    Vehicle {
        /// The vehicle's name.
        vehicle: String,
        /// What went wrong.
        #[source]
        problem: VehicleProblem,
    },
}

/// What went wrong with one vehicle.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum VehicleProblem {
    /// Its inputs are invalid.
    #[error(transparent)]
    Vehicle(#[from] VehicleError),
    /// A soil computation refused its footprint.
    #[error(transparent)]
    Soil(#[from] SoilError),
    /// The shear kernel refused its inputs.
    #[error(transparent)]
    Shear(#[from] ShearError),
    /// A WES conversion refused its inputs.
    #[error(transparent)]
    Wes(#[from] WesError),
    /// An input that this vehicle's rows need is not given.
    #[error("{field} is missing: {reason}")]
    Missing {
        /// The input (for example `unit_weight`).
        field: &'static str,
        /// Why it is needed.
        reason: &'static str,
    },
    /// A row came out NaN or infinite (inputs too extreme for f64).
    #[error("row {row} is not finite for these inputs (check their units)")]
    NotFinite {
        /// The row's JSON key.
        row: &'static str,
    },
}
