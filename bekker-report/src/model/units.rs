//! Unit systems of scenario files and reports, and the dimension of every row.

use bekker_soil::units::{
    METRES_PER_INCH, NEWTONS_PER_POUND, PASCALS_PER_PSI, kc_from_si, kc_to_si, kphi_from_si,
    kphi_to_si,
};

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
    /// A torque: lb·in or N·m.
    Torque,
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
            Dimension::Torque => NEWTONS_PER_POUND * METRES_PER_INCH,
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
            Dimension::Torque => {
                if si {
                    "N.m"
                } else {
                    "lb.in"
                }
            }
            Dimension::Ratio => "-",
            Dimension::Angle => "deg",
            Dimension::Power => "hp",
            Dimension::ConeIndex => "psi",
        }
    }
}

/// One of the Bevameter moduli, whose dimension depends on the soil's n (kc in
/// force/length^(n+1), kφ in force/length^(n+2)), so that no fixed [`Dimension`] converts it:
/// its unit label and its conversion live here and nowhere else.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ModulusUnit {
    /// The cohesive modulus kc: lb/in^(n+1) or N/m^(n+1).
    Kc,
    /// The frictional modulus kφ: lb/in^(n+2) or N/m^(n+2).
    Kphi,
}

impl ModulusUnit {
    /// The unit's label in `system`, with the exponent written in terms of n.
    ///
    /// ```
    /// use bekker_report::{ModulusUnit, UnitSystem};
    /// assert_eq!(ModulusUnit::Kphi.unit(UnitSystem::Si), "N/m^(n+2)");
    /// assert_eq!(ModulusUnit::Kc.unit(UnitSystem::Imperial), "lb/in^(n+1)");
    /// ```
    pub fn unit(self, system: UnitSystem) -> &'static str {
        match (self, system) {
            (ModulusUnit::Kc, UnitSystem::Imperial) => "lb/in^(n+1)",
            (ModulusUnit::Kc, UnitSystem::Si) => "N/m^(n+1)",
            (ModulusUnit::Kphi, UnitSystem::Imperial) => "lb/in^(n+2)",
            (ModulusUnit::Kphi, UnitSystem::Si) => "N/m^(n+2)",
        }
    }

    /// The unit's label in `system` for a soil of exponent `n`, the exponent written by
    /// `show` (`lb/in^1.9`).
    ///
    /// ```
    /// use bekker_report::{ModulusUnit, UnitSystem};
    /// let label = ModulusUnit::Kphi.unit_with_exponent(UnitSystem::Si, 0.9, |e| e.to_string());
    /// assert_eq!(label, "N/m^2.9");
    /// ```
    pub fn unit_with_exponent(
        self,
        system: UnitSystem,
        n: f64,
        show: impl Fn(f64) -> String,
    ) -> String {
        let exponent = match self {
            ModulusUnit::Kc => n + 1.0,
            ModulusUnit::Kphi => n + 2.0,
        };
        format!(
            "{}/{}^{}",
            Dimension::Force.unit(system),
            Dimension::Length.unit(system),
            show(exponent)
        )
    }

    /// Converts an internal (imperial) value of a soil of exponent `n` to `system`.
    pub fn from_internal(self, value: f64, n: f64, system: UnitSystem) -> f64 {
        match (self, system) {
            (_, UnitSystem::Imperial) => value,
            (ModulusUnit::Kc, UnitSystem::Si) => kc_to_si(value, n),
            (ModulusUnit::Kphi, UnitSystem::Si) => kphi_to_si(value, n),
        }
    }

    /// Converts a value given in `system` for a soil of exponent `n` to the internal system.
    ///
    /// ```
    /// use bekker_report::{ModulusUnit, UnitSystem};
    /// let si = ModulusUnit::Kphi.from_internal(3.0, 0.9, UnitSystem::Si);
    /// assert!((ModulusUnit::Kphi.to_internal(si, 0.9, UnitSystem::Si) - 3.0).abs() < 1e-12);
    /// ```
    pub fn to_internal(self, value: f64, n: f64, system: UnitSystem) -> f64 {
        match (self, system) {
            (_, UnitSystem::Imperial) => value,
            (ModulusUnit::Kc, UnitSystem::Si) => kc_from_si(value, n),
            (ModulusUnit::Kphi, UnitSystem::Si) => kphi_from_si(value, n),
        }
    }
}
