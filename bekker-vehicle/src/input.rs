//! The numbers a vehicle is given, each with its allowed range, stated once and unit-free: this
//! crate validates with it, and a front end checks a value in its own unit system with it
//! before converting (the bounds are 0 and infinity, which no unit changes).

use crate::VehicleError;

/// A number a vehicle is given.
///
/// ```
/// use bekker_vehicle::VehicleInput;
/// assert_eq!(VehicleInput::Width.allowed(), "(0, inf)");
/// assert!(!VehicleInput::Width.contains(0.0) && VehicleInput::GrouserHeight.contains(0.0));
/// assert_eq!(VehicleInput::Weight.unit(), "lb");
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VehicleInput {
    /// The gross weight W, lb, > 0.
    Weight,
    /// The width of a track or of a tyre print, in, > 0.
    Width,
    /// The contact length of a track or of one tyre print, in, > 0.
    Length,
    /// The grouser or tread height, in, ≥ 0.
    GrouserHeight,
    /// The vehicle's own evaluation distance x, in, ≥ 0 (and at most the contact length).
    X,
    /// The rigid-wheel diameter, in, > 0.
    Diameter,
    /// The area of one track shoe (WES), in², > 0.
    ShoeArea,
    /// The ground clearance (WES), in, ≥ 0.
    Clearance,
    /// The engine power (WES), hp, ≥ 0.
    Horsepower,
    /// The outside tyre radius (WES), in, > 0.
    Radius,
    /// The running gear's internal (rolling) resistance as a fraction of the weight W, in
    /// [0, 1).
    InternalResistance,
    /// The tyre deflection (WES, NRMM's VCI) as a fraction of the section height, in (0, 1).
    Deflection,
}

impl VehicleInput {
    /// The input's name as a user writes it (`grouser_height`).
    pub fn name(self) -> &'static str {
        match self {
            VehicleInput::Weight => "weight",
            VehicleInput::Width => "width",
            VehicleInput::Length => "length",
            VehicleInput::GrouserHeight => "grouser_height",
            VehicleInput::X => "x",
            VehicleInput::Diameter => "diameter",
            VehicleInput::ShoeArea => "shoe_area",
            VehicleInput::Clearance => "clearance",
            VehicleInput::Horsepower => "horsepower",
            VehicleInput::Radius => "radius",
            VehicleInput::InternalResistance => "internal_resistance",
            VehicleInput::Deflection => "deflection",
        }
    }

    /// The allowed range, unit-free: `(0, inf)`, `[0, inf)`, `[0, 1)` or `(0, 1)`.
    pub fn allowed(self) -> &'static str {
        match self {
            VehicleInput::Weight
            | VehicleInput::Width
            | VehicleInput::Length
            | VehicleInput::Diameter
            | VehicleInput::ShoeArea
            | VehicleInput::Radius => "(0, inf)",
            VehicleInput::GrouserHeight
            | VehicleInput::X
            | VehicleInput::Clearance
            | VehicleInput::Horsepower => "[0, inf)",
            VehicleInput::InternalResistance => "[0, 1)",
            VehicleInput::Deflection => "(0, 1)",
        }
    }

    /// Whether `value` lies in the allowed range (NaN and infinities never do).
    pub fn contains(self, value: f64) -> bool {
        value.is_finite()
            && match self.allowed() {
                "(0, inf)" => value > 0.0,
                "[0, inf)" => value >= 0.0,
                "[0, 1)" => (0.0..1.0).contains(&value),
                _ => value > 0.0 && value < 1.0,
            }
    }

    /// The unit of this crate's system: `lb`, `in`, `in^2`, `hp` or a fraction.
    pub fn unit(self) -> &'static str {
        match self {
            VehicleInput::Weight => "lb",
            VehicleInput::ShoeArea => "in^2",
            VehicleInput::Horsepower => "hp",
            VehicleInput::InternalResistance => "(fraction of the weight)",
            VehicleInput::Deflection => "(fraction of the section height)",
            VehicleInput::Width
            | VehicleInput::Length
            | VehicleInput::GrouserHeight
            | VehicleInput::X
            | VehicleInput::Diameter
            | VehicleInput::Clearance
            | VehicleInput::Radius => "in",
        }
    }

    /// `value` when it lies in the allowed range, else the error that names the input.
    pub(crate) fn check(self, value: f64) -> Result<f64, VehicleError> {
        if self.contains(value) {
            Ok(value)
        } else {
            Err(VehicleError::OutOfRange {
                field: self.name(),
                value,
                allowed: self.allowed(),
                unit: self.unit(),
            })
        }
    }
}
