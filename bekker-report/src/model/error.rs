//! The model's errors: why a report could not be made, and what went wrong with one vehicle.

use bekker_batch::BatchError;
use bekker_shear::ShearError;
use bekker_soil::SoilError;
use bekker_vehicle::VehicleError;
use bekker_wes::WesError;
use thiserror::Error;

use super::scenario::Scenario;
use super::units::{Dimension, UnitSystem};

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
    /// The batch kernel refused the vehicle's loading.
    #[error(transparent)]
    Batch(#[from] BatchError),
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

impl ReportError {
    /// The message, with every value that carries an internal unit (in, lb, psi, …)
    /// converted to `system` and labelled with its unit there: what a front end shows for a
    /// scenario written in `system`. A computed value (a sinkage the model refuses, say) is
    /// then in the file's units, like the inputs' own range errors.
    ///
    /// ```
    /// use bekker_report::{ReportError, UnitSystem, VehicleProblem};
    /// use bekker_soil::SoilError;
    /// let error = ReportError::Vehicle {
    ///     vehicle: "rover".into(),
    ///     problem: VehicleProblem::Soil(SoilError::OutOfRange {
    ///         field: "wheel_sinkage", value: 10.0, allowed: "at most D/2", unit: "in",
    ///     }),
    /// };
    /// assert_eq!(
    ///     error.in_units(UnitSystem::Si),
    ///     "vehicle 'rover': wheel_sinkage = 0.254 m is out of range: allowed at most D/2"
    /// );
    /// ```
    pub fn in_units(&self, system: UnitSystem) -> String {
        match self {
            ReportError::Vehicle { vehicle, problem } => {
                let problem = match problem {
                    VehicleProblem::Soil(SoilError::OutOfRange {
                        field,
                        value,
                        allowed,
                        unit,
                    })
                    | VehicleProblem::Vehicle(VehicleError::OutOfRange {
                        field,
                        value,
                        allowed,
                        unit,
                    }) => out_of_range(field, *value, allowed, unit, system),
                    _ => None,
                }
                .unwrap_or_else(|| problem.to_string());
                format!("vehicle '{vehicle}': {problem}")
            }
            ReportError::Soil(SoilError::OutOfRange {
                field,
                value,
                allowed,
                unit,
            }) => out_of_range(field, *value, allowed, unit, system)
                .map_or_else(|| self.to_string(), |m| format!("soil: {m}")),
            other => other.to_string(),
        }
    }

    /// The path of the field the error is about, as a scenario file names it
    /// (`vehicle[1].width`, `soil.kphi`, `operating.x`; `vehicle[i]` for a problem of the
    /// whole vehicle): what a front end shows beside the message so that its reader finds the
    /// input, as `ScenarioError::path` does for a file's own errors. A vehicle is found in
    /// `scenario` by its name.
    ///
    /// ```
    /// use bekker_report::{ReportError, Scenario, VehicleProblem};
    /// use bekker_vehicle::VehicleError;
    /// let scenario = Scenario::spreadsheet()?;
    /// let name = scenario.vehicles[1].name().to_owned();
    /// let error = ReportError::Vehicle {
    ///     vehicle: name,
    ///     problem: VehicleProblem::Vehicle(VehicleError::OutOfRange {
    ///         field: "width", value: -1.0, allowed: "(0, inf)", unit: "in",
    ///     }),
    /// };
    /// assert_eq!(error.field(&scenario), "vehicle[1].width");
    /// assert_eq!(ReportError::NoVehicles.field(&scenario), "vehicle");
    /// # Ok::<(), bekker_report::ReportError>(())
    /// ```
    pub fn field(&self, scenario: &Scenario) -> String {
        match self {
            ReportError::NoVehicles => "vehicle".to_owned(),
            ReportError::OutOfRange { field, .. } => format!("operating.{field}"),
            ReportError::Soil(SoilError::OutOfRange { field, .. }) => format!("soil.{field}"),
            ReportError::Soil(_) => "soil".to_owned(),
            ReportError::Shear(_) => "operating.slip".to_owned(),
            ReportError::Vehicle { vehicle, problem } => {
                let index = scenario
                    .vehicles
                    .iter()
                    .position(|v| v.name() == vehicle)
                    .unwrap_or(0);
                match problem {
                    VehicleProblem::Vehicle(VehicleError::OutOfRange { field, .. }) => {
                        format!("vehicle[{index}].{field}")
                    }
                    VehicleProblem::Missing { field, .. } => format!("soil.{field}"),
                    _ => format!("vehicle[{index}]"),
                }
            }
        }
    }
}

/// An out-of-range message with the value (and a range written in numbers) in `system`, when
/// `unit` is one of the internal system's.
fn out_of_range(
    field: &str,
    value: f64,
    allowed: &str,
    unit: &str,
    system: UnitSystem,
) -> Option<String> {
    let dimension = [
        Dimension::Length,
        Dimension::Area,
        Dimension::Force,
        Dimension::Pressure,
        Dimension::UnitWeight,
        Dimension::InverseLength,
    ]
    .into_iter()
    .find(|d| d.unit(UnitSystem::Imperial) == unit)?;
    let shown = dimension.unit(system);
    let value = dimension.from_internal(value, system);
    // A range in numbers ("(0, inf)") takes the unit after it; a range in words does not.
    let range_unit = if allowed.starts_with(['(', '[']) {
        format!(" {shown}")
    } else {
        String::new()
    };
    Some(format!(
        "{field} = {value} {shown} is out of range: allowed {allowed}{range_unit}"
    ))
}
