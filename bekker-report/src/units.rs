//! Unit systems of scenario files and reports, and the dimension of every row.

use bekker_soil::units::{METRES_PER_INCH, NEWTONS_PER_POUND, PASCALS_PER_PSI};

/// The unit system a scenario file is written in and its report is printed in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum UnitSystem {
    /// Inches, pounds-force, psi, degrees: the paper's system and the internal one.
    #[default]
    Imperial,
    /// Metres, newtons, pascals, degrees.
    Si,
}

impl UnitSystem {
    /// The name used in scenario files: `imperial` or `si`.
    pub fn as_str(self) -> &'static str {
        match self {
            UnitSystem::Imperial => "imperial",
            UnitSystem::Si => "si",
        }
    }
}

/// The physical dimension of a quantity, which fixes its unit and its conversion.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dimension {
    /// in or m.
    Length,
    /// in² or m².
    Area,
    /// lb or N.
    Force,
    /// psi or Pa.
    Pressure,
    /// lb/in³ or N/m³.
    UnitWeight,
    /// 1/in or 1/m.
    InverseLength,
    /// A pure number.
    Ratio,
    /// Degrees in both systems.
    Angle,
    /// Horsepower in both systems (the WES engine factor is defined in hp per short ton).
    Power,
    /// A WES cone index: psi in both systems, since the WES formulas are imperial only.
    ConeIndex,
}

impl Dimension {
    /// How many SI units one internal (imperial) unit is.
    pub fn si_per_internal(self) -> f64 {
        match self {
            Dimension::Length => METRES_PER_INCH,
            Dimension::Area => METRES_PER_INCH * METRES_PER_INCH,
            Dimension::Force => NEWTONS_PER_POUND,
            Dimension::Pressure => PASCALS_PER_PSI,
            Dimension::UnitWeight => NEWTONS_PER_POUND / METRES_PER_INCH.powi(3),
            Dimension::InverseLength => 1.0 / METRES_PER_INCH,
            Dimension::Ratio | Dimension::Angle | Dimension::Power | Dimension::ConeIndex => 1.0,
        }
    }

    /// Converts an internal value to `system`.
    pub fn from_internal(self, value: f64, system: UnitSystem) -> f64 {
        match system {
            UnitSystem::Imperial => value,
            UnitSystem::Si => value * self.si_per_internal(),
        }
    }

    /// Converts a value given in `system` to the internal system.
    pub fn to_internal(self, value: f64, system: UnitSystem) -> f64 {
        match system {
            UnitSystem::Imperial => value,
            UnitSystem::Si => value / self.si_per_internal(),
        }
    }

    /// The unit's symbol in `system`; `-` for a pure number.
    pub fn unit(self, system: UnitSystem) -> &'static str {
        let si = system == UnitSystem::Si;
        match self {
            Dimension::Length => {
                if si {
                    "m"
                } else {
                    "in"
                }
            }
            Dimension::Area => {
                if si {
                    "m^2"
                } else {
                    "in^2"
                }
            }
            Dimension::Force => {
                if si {
                    "N"
                } else {
                    "lb"
                }
            }
            Dimension::Pressure => {
                if si {
                    "Pa"
                } else {
                    "psi"
                }
            }
            Dimension::UnitWeight => {
                if si {
                    "N/m^3"
                } else {
                    "lb/in^3"
                }
            }
            Dimension::InverseLength => {
                if si {
                    "1/m"
                } else {
                    "1/in"
                }
            }
            Dimension::Ratio => "-",
            Dimension::Angle => "deg",
            Dimension::Power => "hp",
            Dimension::ConeIndex => "psi",
        }
    }
}
