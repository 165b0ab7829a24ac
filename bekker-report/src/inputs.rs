//! The inputs a sweep or a risk analysis can vary, named by PATHs (`soil.kphi`,
//! `vehicle[rover].weight`), and the one place where a PATH's value, in a scenario's units,
//! is applied to the soil, the operating point or a vehicle. `bdtm sweep`'s axes and the
//! `[uncertainty]` table of a scenario file are keyed by these PATHs.

use bekker_shear::ShearInput;
use bekker_soil::{Soil, SoilError, SoilInput, SoilParams, WongReece};
use bekker_vehicle::{Gear, GearField, Vehicle, VehicleInput};

use crate::model::{Dimension, ModulusUnit, Operating, OperatingInput, Scenario, UnitSystem};

/// What a PATH's values measure: a dimension, or one of the Bevameter moduli, whose unit
/// depends on n.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// A dimension with a fixed conversion.
    Of(Dimension),
    /// kc or kφ.
    Modulus(ModulusUnit),
}

/// A soil input a sweep or a risk analysis can vary.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SoilField {
    /// c.
    Cohesion,
    /// φ, degrees.
    FrictionAngleDeg,
    /// kc.
    Kc,
    /// kφ.
    Kphi,
    /// n.
    N,
    /// K1.
    K1,
    /// K2.
    K2,
    /// Wong and Reece's a0.
    ThetaMA0,
    /// Wong and Reece's a1.
    ThetaMA1,
    /// Ding's slip-sinkage n1.
    SlipSinkageN1,
}

/// An operating input a sweep or a risk analysis can vary.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OperatingField {
    /// The slip.
    Slip,
    /// The operating x.
    X,
    /// The slope, degrees.
    SlopeDeg,
}

/// A vehicle input a sweep or a risk analysis can vary.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VehicleField {
    /// The gross weight.
    Weight,
    /// The track or tyre-print width.
    Width,
    /// The track length, or one tyre's print length.
    Length,
    /// The rigid-wheel diameter (wheeled vehicles).
    Diameter,
    /// The grouser or tread height.
    GrouserHeight,
    /// The internal resistance, a fraction of the weight.
    InternalResistance,
}

/// What an axis varies.
#[derive(Debug, Clone, PartialEq)]
pub enum SweepPath {
    /// A soil input.
    Soil(SoilField),
    /// An operating input.
    Operating(OperatingField),
    /// A vehicle input, of every vehicle (`None`) or of the one named.
    Vehicle(Option<String>, VehicleField),
}

/// The vehicle fields of `vehicle.FIELD` and `vehicle[NAME].FIELD`.
pub const VEHICLE_FIELDS: [&str; 6] = [
    "weight",
    "width",
    "length",
    "diameter",
    "grouser_height",
    "internal_resistance",
];

/// Every PATH of every vehicle and the soil and operating ones, for suggestions.
pub const PATH_NAMES: [&str; 19] = [
    "soil.cohesion",
    "soil.friction_angle_deg",
    "soil.kc",
    "soil.kphi",
    "soil.n",
    "soil.k1",
    "soil.k2",
    "soil.theta_m_a0",
    "soil.theta_m_a1",
    "soil.slip_sinkage_n1",
    "operating.slip",
    "operating.x",
    "operating.slope_deg",
    "vehicle.weight",
    "vehicle.width",
    "vehicle.length",
    "vehicle.diameter",
    "vehicle.grouser_height",
    "vehicle.internal_resistance",
];

/// Why a PATH could not be read; each says what is allowed, with a suggestion when a known
/// name is close.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum PathError {
    /// `vehicle[` not followed by `NAME].FIELD`.
    #[error("expected vehicle[NAME].FIELD, got {path:?}")]
    Malformed {
        /// The PATH as given.
        path: String,
    },
    /// `vehicle[NAME].FIELD` of a field no sweep varies.
    #[error("{field:?} is not a vehicle field a sweep can vary{}: {}", hint(.suggestion), vehicle_fields())]
    VehicleField {
        /// The field as given.
        field: String,
        /// The field it is close to, if one is.
        suggestion: Option<String>,
    },
    /// No PATH at all.
    #[error("unknown PATH {}", unknown(.path, .suggestion))]
    Unknown {
        /// The PATH as given.
        path: String,
        /// The PATH it is close to, if one is.
        suggestion: Option<String>,
    },
}

impl PathError {
    /// For an unknown PATH, the PATH and what is allowed (the message without its
    /// "unknown PATH"), for a caller that words the start itself (a scenario file's reader:
    /// "an entry is a PATH of bdtm sweep or …"); for the others, the message.
    ///
    /// ```
    /// use bekker_report::SweepPath;
    /// let error = SweepPath::parse("speed").unwrap_err();
    /// assert!(error.allowed().starts_with("\"speed\": allowed soil.cohesion, "));
    /// ```
    pub fn allowed(&self) -> String {
        match self {
            PathError::Unknown { path, suggestion } => unknown(path, suggestion),
            other => other.to_string(),
        }
    }
}

/// " (did you mean …?)" where there is a suggestion.
fn hint(suggestion: &Option<String>) -> String {
    suggestion
        .as_ref()
        .map_or_else(String::new, |s| format!(" (did you mean {s:?}?)"))
}

/// The vehicle fields a sweep varies, in words.
fn vehicle_fields() -> String {
    let (last, rest) = VEHICLE_FIELDS.split_last().unwrap_or((&"", &[]));
    format!("{} or {last}", rest.join(", "))
}

/// An unknown PATH with its suggestion and the PATHs allowed.
fn unknown(path: &str, suggestion: &Option<String>) -> String {
    format!(
        "{path:?}{}: allowed {} or vehicle[NAME].FIELD",
        hint(suggestion),
        PATH_NAMES.join(", ")
    )
}

/// The PATH that `name` spells (`soil.kphi`, `vehicle[rover].weight`), or an error with the
/// paths allowed and the closest one.
pub fn parse_path(name: &str) -> Result<SweepPath, PathError> {
    let vehicle_field = |field: &str| match field {
        "weight" => Some(VehicleField::Weight),
        "width" => Some(VehicleField::Width),
        "length" => Some(VehicleField::Length),
        "diameter" => Some(VehicleField::Diameter),
        "grouser_height" => Some(VehicleField::GrouserHeight),
        "internal_resistance" => Some(VehicleField::InternalResistance),
        _ => None,
    };
    let path = match name {
        "soil.cohesion" => SweepPath::Soil(SoilField::Cohesion),
        "soil.friction_angle_deg" => SweepPath::Soil(SoilField::FrictionAngleDeg),
        "soil.kc" => SweepPath::Soil(SoilField::Kc),
        "soil.kphi" => SweepPath::Soil(SoilField::Kphi),
        "soil.n" => SweepPath::Soil(SoilField::N),
        "soil.k1" => SweepPath::Soil(SoilField::K1),
        "soil.k2" => SweepPath::Soil(SoilField::K2),
        "soil.theta_m_a0" => SweepPath::Soil(SoilField::ThetaMA0),
        "soil.theta_m_a1" => SweepPath::Soil(SoilField::ThetaMA1),
        "soil.slip_sinkage_n1" => SweepPath::Soil(SoilField::SlipSinkageN1),
        "operating.slip" => SweepPath::Operating(OperatingField::Slip),
        "operating.x" => SweepPath::Operating(OperatingField::X),
        "operating.slope_deg" => SweepPath::Operating(OperatingField::SlopeDeg),
        _ => {
            if let Some(field) = name.strip_prefix("vehicle.").and_then(vehicle_field) {
                SweepPath::Vehicle(None, field)
            } else if let Some(rest) = name.strip_prefix("vehicle[") {
                let (vehicle, field) =
                    rest.split_once("].").ok_or_else(|| PathError::Malformed {
                        path: name.to_owned(),
                    })?;
                let field = vehicle_field(field).ok_or_else(|| PathError::VehicleField {
                    field: field.to_owned(),
                    suggestion: crate::suggest::suggestion(field, &VEHICLE_FIELDS)
                        .map(str::to_owned),
                })?;
                SweepPath::Vehicle(Some(vehicle.to_owned()), field)
            } else {
                return Err(PathError::Unknown {
                    path: name.to_owned(),
                    suggestion: crate::suggest::suggestion(name, &PATH_NAMES).map(str::to_owned),
                });
            }
        }
    };
    Ok(path)
}

impl SweepPath {
    /// Reads a PATH (`soil.kphi`, `operating.slip`, `vehicle.weight`,
    /// `vehicle[rover].width`); the error says what is allowed, with a suggestion when a
    /// known PATH is close.
    ///
    /// ```
    /// use bekker_report::{SoilField, SweepPath};
    /// use bekker_report::PathError;
    /// assert_eq!(SweepPath::parse("soil.kphi"), Ok(SweepPath::Soil(SoilField::Kphi)));
    /// let error = SweepPath::parse("soil.kpi").unwrap_err();
    /// assert!(matches!(&error, PathError::Unknown { suggestion: Some(s), .. } if s == "soil.kphi"));
    /// assert!(error.to_string().starts_with("unknown PATH \"soil.kpi\" (did you mean \"soil.kphi\"?)"));
    /// ```
    pub fn parse(name: &str) -> Result<SweepPath, PathError> {
        parse_path(name)
    }

    /// The range a value of this input may take, unit-free (the bounds are 0, 1, 90° and
    /// infinity, which no unit changes): `(0, inf)`, `[0, 90)`, …, as the crate that
    /// validates the input states it.
    pub fn allowed(&self) -> &'static str {
        match self {
            SweepPath::Soil(field) => match field.input() {
                Ok(input) => input.allowed(),
                Err(input) => input.allowed(),
            },
            SweepPath::Operating(OperatingField::Slip) => "[0, 1]",
            SweepPath::Operating(OperatingField::X) => OperatingInput::X.allowed(),
            SweepPath::Operating(OperatingField::SlopeDeg) => OperatingInput::SlopeDeg.allowed(),
            SweepPath::Vehicle(_, field) => field.input().allowed(),
        }
    }

    /// Whether `value` lies in [`SweepPath::allowed`] (NaN and infinities never do). A value
    /// inside may still be refused in combination with others (an x beyond the track, kc and
    /// kφ both 0).
    pub fn contains(&self, value: f64) -> bool {
        match self {
            SweepPath::Soil(field) => match field.input() {
                Ok(input) => input.contains(value),
                Err(input) => input.contains(value),
            },
            SweepPath::Operating(OperatingField::Slip) => {
                value.is_finite() && (0.0..=1.0).contains(&value)
            }
            SweepPath::Operating(OperatingField::X) => OperatingInput::X.contains(value),
            SweepPath::Operating(OperatingField::SlopeDeg) => {
                OperatingInput::SlopeDeg.contains(value)
            }
            SweepPath::Vehicle(_, field) => field.input().contains(value),
        }
    }

    /// The numeric bounds of a soil input the model checks as `bekker_soil::SoilInput`s (all
    /// but K1 and K2, which are the shear curve's): what [`SweepPath::contains`] checks for
    /// them, for a caller that checks many values of one path.
    pub fn soil_bounds(&self) -> Option<bekker_soil::Bounds> {
        match self {
            SweepPath::Soil(field) => field.input().ok().map(SoilInput::bounds),
            _ => None,
        }
    }

    /// The ends of [`SweepPath::allowed`] as numbers (`inf` for an open top).
    pub fn bounds(&self) -> (f64, f64) {
        let allowed = self.allowed();
        let inner = allowed.trim_matches(|c| "[]()".contains(c));
        let mut ends = inner.split(',').map(|t| t.trim().parse::<f64>());
        match (ends.next(), ends.next()) {
            (Some(Ok(low)), Some(Ok(high))) => (low, high),
            _ => (f64::NEG_INFINITY, f64::INFINITY),
        }
    }

    /// The unit of the input's values in `units`.
    pub fn unit(&self, units: UnitSystem) -> &'static str {
        match self.quantity() {
            Quantity::Of(dimension) => dimension.unit(units),
            Quantity::Modulus(modulus) => modulus.unit(units),
        }
    }

    /// What the input's values measure, which sets their unit and conversion.
    pub fn quantity(&self) -> Quantity {
        match self {
            SweepPath::Soil(SoilField::Cohesion) => Quantity::Of(Dimension::Pressure),
            SweepPath::Soil(SoilField::FrictionAngleDeg)
            | SweepPath::Operating(OperatingField::SlopeDeg) => Quantity::Of(Dimension::Angle),
            SweepPath::Soil(SoilField::Kc) => Quantity::Modulus(ModulusUnit::Kc),
            SweepPath::Soil(SoilField::Kphi) => Quantity::Modulus(ModulusUnit::Kphi),
            SweepPath::Soil(
                SoilField::N
                | SoilField::K2
                | SoilField::ThetaMA0
                | SoilField::ThetaMA1
                | SoilField::SlipSinkageN1,
            )
            | SweepPath::Operating(OperatingField::Slip)
            | SweepPath::Vehicle(_, VehicleField::InternalResistance) => {
                Quantity::Of(Dimension::Ratio)
            }
            SweepPath::Soil(SoilField::K1) => Quantity::Of(Dimension::InverseLength),
            SweepPath::Operating(OperatingField::X) => Quantity::Of(Dimension::Length),
            SweepPath::Vehicle(_, VehicleField::Weight) => Quantity::Of(Dimension::Force),
            SweepPath::Vehicle(_, _) => Quantity::Of(Dimension::Length),
        }
    }

    /// Whether this input is a value of the vehicle named `name` (a vehicle PATH without a
    /// name is a value of every vehicle).
    pub fn touches(&self, name: &str) -> bool {
        match self {
            SweepPath::Vehicle(vehicle, _) => vehicle.as_deref().is_none_or(|n| n == name),
            _ => true,
        }
    }

    /// The scenario's value of this input, in the scenario's units: for a vehicle PATH the
    /// values of the vehicles it names, in their order; empty when the scenario has none (an
    /// operating x the vehicles take from themselves, a track's diameter).
    pub fn nominal(&self, scenario: &Scenario) -> Vec<f64> {
        let units = scenario.units;
        let soil = scenario.soil.params();
        let wheel = scenario.soil.wong_reece();
        let operating = &scenario.operating;
        let single = |v: Option<f64>| v.into_iter().collect::<Vec<f64>>();
        match self {
            SweepPath::Soil(field) => vec![match field {
                SoilField::Cohesion => Dimension::Pressure.from_internal(soil.cohesion, units),
                SoilField::FrictionAngleDeg => soil.friction_angle_deg,
                SoilField::Kc => ModulusUnit::Kc.from_internal(soil.kc, soil.n, units),
                SoilField::Kphi => ModulusUnit::Kphi.from_internal(soil.kphi, soil.n, units),
                SoilField::N => soil.n,
                SoilField::K1 => Dimension::InverseLength.from_internal(soil.k1, units),
                SoilField::K2 => soil.k2,
                SoilField::ThetaMA0 => wheel.theta_m_a0(),
                SoilField::ThetaMA1 => wheel.theta_m_a1(),
                SoilField::SlipSinkageN1 => wheel.slip_sinkage_n1(),
            }],
            SweepPath::Operating(OperatingField::Slip) => vec![operating.slip().get()],
            SweepPath::Operating(OperatingField::X) => single(
                operating
                    .x()
                    .map(|x| Dimension::Length.from_internal(x, units)),
            ),
            SweepPath::Operating(OperatingField::SlopeDeg) => vec![operating.slope_deg()],
            SweepPath::Vehicle(_, field) => scenario
                .vehicles
                .iter()
                .filter(|v| self.touches(v.name()))
                .filter_map(|v| {
                    let length = |x: f64| Dimension::Length.from_internal(x, units);
                    let footprint = v.footprint();
                    match field {
                        VehicleField::Weight => {
                            Some(Dimension::Force.from_internal(v.weight(), units))
                        }
                        VehicleField::Width => Some(length(footprint.width)),
                        VehicleField::Length => Some(length(match v.gear() {
                            Gear::Track { length, .. } => length,
                            Gear::Wheeled { print_length, .. } => print_length,
                        })),
                        VehicleField::Diameter => v.diameter().map(length),
                        VehicleField::GrouserHeight => Some(length(v.grouser_height())),
                        VehicleField::InternalResistance => {
                            Some(v.internal_resistance().unwrap_or(0.0))
                        }
                    }
                })
                .collect(),
        }
    }
}

impl SoilField {
    /// A value of this field given in `units` in the internal system, for a soil of
    /// exponent `n` (which converts kc and kφ from SI); n itself, the angle and the
    /// dimensionless values are the same in every system.
    ///
    /// ```
    /// use bekker_report::{SoilField, UnitSystem};
    /// // 1 psi is 6894.757 Pa; kφ's SI unit depends on n.
    /// let c = SoilField::Cohesion.to_internal(6894.757293168361, 0.9, UnitSystem::Si);
    /// assert!((c - 1.0).abs() < 1e-12);
    /// assert_eq!(SoilField::Kphi.to_internal(3.0, 0.9, UnitSystem::Imperial), 3.0);
    /// ```
    #[inline(always)]
    pub fn to_internal(self, value: f64, n: f64, units: UnitSystem) -> f64 {
        if units == UnitSystem::Imperial {
            return value;
        }
        match self {
            SoilField::Cohesion => Dimension::Pressure.to_internal(value, units),
            SoilField::Kc => ModulusUnit::Kc.to_internal(value, n, units),
            SoilField::Kphi => ModulusUnit::Kphi.to_internal(value, n, units),
            SoilField::K1 => Dimension::InverseLength.to_internal(value, units),
            _ => value,
        }
    }

    /// The crate input that validates this field's values.
    pub fn input(self) -> Result<SoilInput, ShearInput> {
        Ok(match self {
            SoilField::Cohesion => SoilInput::Cohesion,
            SoilField::FrictionAngleDeg => SoilInput::FrictionAngleDeg,
            SoilField::Kc => SoilInput::Kc,
            SoilField::Kphi => SoilInput::Kphi,
            SoilField::N => SoilInput::N,
            SoilField::K1 => return Err(ShearInput::K1),
            SoilField::K2 => return Err(ShearInput::K2),
            SoilField::ThetaMA0 => SoilInput::ThetaMA0,
            SoilField::ThetaMA1 => SoilInput::ThetaMA1,
            SoilField::SlipSinkageN1 => SoilInput::SlipSinkageN1,
        })
    }
}

impl VehicleField {
    /// The vehicle input that validates this field's values.
    fn input(self) -> VehicleInput {
        match self {
            VehicleField::Weight => VehicleInput::Weight,
            VehicleField::Width => VehicleInput::Width,
            VehicleField::Length => VehicleInput::Length,
            VehicleField::Diameter => VehicleInput::Diameter,
            VehicleField::GrouserHeight => VehicleInput::GrouserHeight,
            VehicleField::InternalResistance => VehicleInput::InternalResistance,
        }
    }
}

/// Which of a list of PATHs set soil values, resolved once so that setting them for each
/// configuration or sample is a match on the field, not on the PATH.
#[derive(Debug, Clone)]
pub struct SoilFields {
    units: UnitSystem,
    /// The soil fields and the index of the value that sets each, in the PATHs' order.
    fields: Vec<(SoilField, usize)>,
    /// The index of the value that sets n, if one does.
    n: Option<usize>,
}

impl SoilFields {
    /// The soil fields among `paths`, whose values are given in `units`.
    pub fn new(units: UnitSystem, paths: &[SweepPath]) -> SoilFields {
        let fields: Vec<(SoilField, usize)> = paths
            .iter()
            .enumerate()
            .filter_map(|(i, path)| match path {
                SweepPath::Soil(field) => Some((*field, i)),
                _ => None,
            })
            .collect();
        let n = fields
            .iter()
            .rev()
            .find(|(f, _)| *f == SoilField::N)
            .map(|&(_, i)| i);
        SoilFields { units, fields, n }
    }

    /// Whether any PATH sets a soil value.
    pub fn any(&self) -> bool {
        !self.fields.is_empty()
    }

    /// The unit system of the values.
    pub fn units(&self) -> UnitSystem {
        self.units
    }

    /// The soil's parameters `base` with the PATHs' `values`, converted to the internal
    /// system; n first, since kc and kφ convert from SI with the configuration's n.
    ///
    /// # Panics
    /// Where `values` holds fewer values than the PATHs this was made from: one a PATH, in
    /// their order, is its contract (a study's inner loop, which checks it once).
    #[inline]
    pub fn params(&self, base: SoilParams, values: &[f64]) -> SoilParams {
        let mut p = base;
        if let Some(i) = self.n {
            p.n = values[i];
        }
        let units = self.units;
        if units == UnitSystem::Imperial {
            // The internal system: no conversion (and none of the SI moduli's powers of n,
            // which the compiler would otherwise compute ahead of the loop for every sample).
            for &(field, i) in &self.fields {
                let v = values[i];
                match field {
                    SoilField::Cohesion => p.cohesion = v,
                    SoilField::FrictionAngleDeg => p.friction_angle_deg = v,
                    SoilField::Kc => p.kc = v,
                    SoilField::Kphi => p.kphi = v,
                    SoilField::K1 => p.k1 = v,
                    SoilField::K2 => p.k2 = v,
                    _ => {}
                }
            }
            return p;
        }
        for &(field, i) in &self.fields {
            let v = field.to_internal(values[i], p.n, units);
            match field {
                SoilField::Cohesion => p.cohesion = v,
                SoilField::FrictionAngleDeg => p.friction_angle_deg = v,
                SoilField::Kc => p.kc = v,
                SoilField::Kphi => p.kphi = v,
                SoilField::K1 => p.k1 = v,
                SoilField::K2 => p.k2 = v,
                _ => {}
            }
        }
        p
    }

    /// Wong and Reece's coefficients [a0, a1, n1] of `base` with the PATHs' `values`
    /// (validated when the soil is built, by [`soil`]).
    #[inline]
    pub fn wong_reece(&self, base: WongReece, values: &[f64]) -> [f64; 3] {
        let mut w = [base.theta_m_a0(), base.theta_m_a1(), base.slip_sinkage_n1()];
        for &(field, i) in &self.fields {
            match field {
                SoilField::ThetaMA0 => w[0] = values[i],
                SoilField::ThetaMA1 => w[1] = values[i],
                SoilField::SlipSinkageN1 => w[2] = values[i],
                _ => {}
            }
        }
        w
    }
}

/// Why `path` cannot apply to `scenario`: it names a vehicle the scenario does not have.
pub fn unknown_vehicle(path: &SweepPath, scenario: &Scenario) -> Option<String> {
    let SweepPath::Vehicle(Some(name), _) = path else {
        return None;
    };
    if scenario.vehicles.iter().any(|v| v.name() == name) {
        return None;
    }
    let names: Vec<&str> = scenario.vehicles.iter().map(Vehicle::name).collect();
    Some(format!(
        "no vehicle named {name:?}: the scenario has {}",
        names.join(", ")
    ))
}

/// The soil of `params` with Wong and Reece's coefficients [a0, a1, n1] (the results of
/// [`SoilFields::params`] and [`SoilFields::wong_reece`]), validated.
pub fn soil(params: SoilParams, [a0, a1, n1]: [f64; 3]) -> Result<Soil, SoilError> {
    Ok(Soil::new(params)?.with_wong_reece(WongReece::new(a0, a1, n1)?))
}

/// The operating point with the operating PATHs' `values` (in `units`); `None` when one is
/// invalid.
pub fn operating(
    units: UnitSystem,
    base: Operating,
    paths: &[SweepPath],
    values: &[f64],
) -> Option<Operating> {
    let mut operating = base;
    for (path, &v) in paths.iter().zip(values) {
        operating = match path {
            SweepPath::Operating(OperatingField::Slip) => operating.with_slip(v).ok()?,
            SweepPath::Operating(OperatingField::X) => operating
                .with_x(Dimension::Length.to_internal(v, units))
                .ok()?,
            SweepPath::Operating(OperatingField::SlopeDeg) => operating.with_slope(v).ok()?,
            _ => operating,
        };
    }
    Some(operating)
}

/// Sets, in place, the values of the vehicle PATHs that apply to `vehicle`, skipping the
/// PATHs whose index `skip` picks; false when one is invalid for it (the configuration is
/// then refused, and the vehicle may be left partly changed).
pub fn apply_vehicle(
    units: UnitSystem,
    vehicle: &mut Vehicle,
    paths: &[SweepPath],
    values: &[f64],
    skip: impl Fn(usize) -> bool,
) -> bool {
    for (a, (path, &v)) in paths.iter().zip(values).enumerate() {
        let SweepPath::Vehicle(name, field) = path else {
            continue;
        };
        if skip(a) || name.as_deref().is_some_and(|n| n != vehicle.name()) {
            continue;
        }
        let length = Dimension::Length.to_internal(v, units);
        let applied = match field {
            VehicleField::Weight => vehicle.set_weight(Dimension::Force.to_internal(v, units)),
            VehicleField::Width => vehicle.set_gear_value(GearField::Width, length),
            VehicleField::Length => vehicle.set_gear_value(GearField::Length, length),
            VehicleField::GrouserHeight => vehicle.set_gear_value(GearField::GrouserHeight, length),
            VehicleField::InternalResistance => vehicle.set_internal_resistance(v),
            // A track has no wheel diameter: the PATH applies to wheeled vehicles only.
            VehicleField::Diameter => match vehicle.kind() {
                bekker_vehicle::Kind::Wheeled => vehicle.set_diameter(length),
                bekker_vehicle::Kind::Track => Ok(()),
            },
        };
        if applied.is_err() {
            return false;
        }
    }
    true
}
