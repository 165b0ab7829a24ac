//! The typed tables of a file (which serde has read, keys and types checked) read into the
//! model's validated types: each number range-checked in the file's units, then converted;
//! the model's constructors check what combines values.

use bekker_report::suggestion;
use bekker_report::{Compaction, Dimension, OperatingInput, UnitSystem, VciConvention};
use bekker_soil::{
    CATALOGUE, CatalogueEntry, NGamma, PAPER_CONE_DEPTH, PAPER_K1, PAPER_K2, Soil, SoilError,
    SoilParams, WongReece,
};
use bekker_vehicle::{TrackSpec, TrackWes, Transmission, Vehicle, VehicleError, WesData};
use bekker_vehicle::{WheelWes, WheeledSpec};

use super::schema::{self, OperatingTable, SoilTable, VehicleTable, Vehicles, WesTable};
use super::{Field, MAX_NAME, Result, ScenarioError, Unique, Unit, named_path, number_text};

/// The path of `key` in the table at `path`.
pub(crate) fn path_of(path: &str, key: &str) -> String {
    if path.is_empty() {
        key.to_owned()
    } else {
        format!("{path}.{key}")
    }
}

/// The operating point's options beyond the spreadsheet.
pub(crate) struct Extras {
    pub(crate) slope_deg: f64,
    pub(crate) bulldozing: bool,
    pub(crate) compaction: Compaction,
    pub(crate) vci: VciConvention,
    pub(crate) n_gamma: NGamma,
    pub(crate) bearing_capacity: bool,
}

/// Reads tables in the file's unit system.
pub(crate) struct Reader {
    pub(crate) units: UnitSystem,
}

impl Reader {
    /// A number of the table at `path`, in the file's units, checked, then converted to the
    /// internal system (kc and kφ need the soil's n for that).
    fn number(&self, path: &str, value: Option<f64>, spec: Field, n: f64) -> Result<Option<f64>> {
        let Some(value) = value else {
            return Ok(None);
        };
        // -0 is 0: it would print as -0 in CSV and JSON.
        let value = value + 0.0;
        if !spec.input.contains(value) {
            return Err(ScenarioError::OutOfRange {
                path: path_of(path, spec.key),
                value: number_text(value),
                allowed: format!("{} {}", spec.input.allowed(), spec.unit.label(self.units)),
            });
        }
        let internal = match spec.unit {
            Unit::Of(d) => d.to_internal(value, self.units),
            Unit::Modulus(m) => m.to_internal(value, n, self.units),
        };
        Ok(Some(internal))
    }

    fn required(&self, path: &str, value: Option<f64>, spec: Field) -> Result<f64> {
        self.number(path, value, spec, 0.0)?
            .ok_or_else(|| self.missing(path, spec))
    }

    fn missing(&self, path: &str, spec: Field) -> ScenarioError {
        ScenarioError::Missing {
            path: path_of(path, spec.key),
            expected: format!(
                "a number in {} {}",
                spec.input.allowed(),
                spec.unit.label(self.units)
            ),
        }
    }

    pub(crate) fn soil(&self, table: &SoilTable, notes: &mut Vec<String>) -> Result<Soil> {
        let path = "soil";
        let entry = catalogue_entry(table.catalogue.as_deref())?;
        let base = entry.map(CatalogueEntry::params);
        let n = match self.number(path, table.n, schema::N, 0.0)? {
            Some(n) => n,
            None => base
                .map(|b| b.n)
                .ok_or_else(|| self.missing(path, schema::N))?,
        };
        let number = |value: Option<f64>, spec: Field| self.number(path, value, spec, n);
        let value = |given: Option<f64>, spec: Field, from_base: Option<f64>| -> Result<f64> {
            match number(given, spec)? {
                Some(v) => Ok(v),
                None => from_base.ok_or_else(|| self.missing(path, spec)),
            }
        };
        let cohesion = value(table.cohesion, schema::COHESION, base.map(|b| b.cohesion))?;
        let friction_angle_deg = value(
            table.friction_angle_deg,
            schema::FRICTION_ANGLE,
            base.map(|b| b.friction_angle_deg),
        )?;
        let kc = value(table.kc, schema::KC, base.map(|b| b.kc))?;
        let kphi = value(table.kphi, schema::KPHI, base.map(|b| b.kphi))?;
        let (k1, k2) = (number(table.k1, schema::K1)?, number(table.k2, schema::K2)?);
        let (k1, k2) = match (k1, k2, entry) {
            (Some(k1), Some(k2), _) => (k1, k2),
            (k1, k2, Some(entry)) => {
                notes.push(format!(
                    "K1 = 0.3 /in and K2 = 2 are the paper's values where not given: the catalogue soil {} has none.",
                    entry.name
                ));
                (k1.unwrap_or(PAPER_K1), k2.unwrap_or(PAPER_K2))
            }
            (None, _, None) => return Err(self.missing(path, schema::K1)),
            (_, None, None) => return Err(self.missing(path, schema::K2)),
        };
        if let Some(entry) = entry {
            notes.push(format!(
                "Soil from the catalogue: {} ({}); source: {}.",
                entry.name, entry.description, entry.source
            ));
        }
        let shear_modulus_k = number(table.shear_modulus_k, schema::SHEAR_MODULUS_K)?
            .or(base.and_then(|b| b.shear_modulus_k));
        let unit_weight = number(table.unit_weight, schema::UNIT_WEIGHT)?;
        let cone_depth = number(table.cone_depth, schema::CONE_DEPTH)?.unwrap_or(PAPER_CONE_DEPTH);
        let sand = WongReece::default();
        let wong_reece = WongReece::new(
            number(table.theta_m_a0, schema::THETA_M_A0)?.unwrap_or(sand.theta_m_a0()),
            number(table.theta_m_a1, schema::THETA_M_A1)?.unwrap_or(sand.theta_m_a1()),
            number(table.slip_sinkage_n1, schema::SLIP_SINKAGE_N1)?
                .unwrap_or(sand.slip_sinkage_n1()),
        )
        .map_err(|e| soil_error(path, e))?;
        Soil::new(SoilParams {
            cohesion,
            friction_angle_deg,
            kc,
            kphi,
            n,
            k1,
            k2,
            shear_modulus_k,
            unit_weight,
            cone_depth,
        })
        .map(|soil| soil.with_wong_reece(wong_reece))
        .map_err(|e| soil_error(path, e))
    }

    pub(crate) fn operating(&self, table: &OperatingTable) -> Result<(f64, Option<f64>, Extras)> {
        let path = "operating";
        let slip = self.required(path, table.slip, schema::SLIP)?;
        let x = self.number(path, table.x, schema::OPERATING_X, 0.0)?;
        let slope_deg = self
            .number(path, table.slope_deg, schema::SLOPE, 0.0)?
            .unwrap_or(0.0);
        let compaction = choice(
            path,
            "compaction",
            table.compaction.as_deref(),
            &[
                ("spreadsheet", Compaction::Spreadsheet),
                ("per-track", Compaction::PerTrack),
            ],
            "\"spreadsheet\" (eq. 23 as the spreadsheet has it) or \"per-track\" (Bekker's sum over the tracks)",
        )?;
        let vci = choice(
            path,
            "vci",
            table.vci.as_deref(),
            &[
                ("spreadsheet", VciConvention::Spreadsheet),
                ("nrmm", VciConvention::Nrmm),
            ],
            "\"spreadsheet\" (the spreadsheet's VCI formulas at every MI) or \"nrmm\" (Priddy and Willoughby's 4.1 MI^0.446 beyond MI = 115 and the tyre deflection factor)",
        )?;
        let n_gamma = choice(
            path,
            "n_gamma",
            table.n_gamma.as_deref(),
            &[("vesic", NGamma::Vesic), ("ltv", NGamma::Ltv)],
            "\"vesic\" (Vesic's 2 (N_q + 1) tan phi) or \"ltv\" (the LTV white paper's 2 (N_q + 1) tan phi / (1 + 0.4 sin 4 phi))",
        )?;
        let extras = Extras {
            slope_deg,
            bulldozing: table.bulldozing.unwrap_or(false),
            compaction: compaction.unwrap_or_default(),
            vci: vci.unwrap_or_default(),
            n_gamma: n_gamma.unwrap_or_default(),
            bearing_capacity: table.bearing_capacity.unwrap_or(false),
        };
        Ok((slip, x, extras))
    }

    pub(crate) fn vehicles(
        &self,
        list: Option<&Vehicles>,
        operating_x: Option<f64>,
    ) -> Result<Vec<Vehicle>> {
        let Some(Vehicles(list)) = list else {
            return Err(ScenarioError::Missing {
                path: "vehicle".to_owned(),
                expected: "one or more [[vehicle]] tables".to_owned(),
            });
        };
        if list.is_empty() {
            return Err(ScenarioError::Invalid {
                path: "vehicle".to_owned(),
                message: "needs at least one [[vehicle]]".to_owned(),
            });
        }
        let mut vehicles: Vec<Vehicle> = Vec::with_capacity(list.len());
        let mut names = Unique::with_capacity(list.len());
        for (i, table) in list.iter().enumerate() {
            let index = format!("vehicle[{i}]");
            let name = vehicle_name(&index, table.name.as_deref())?;
            // From here on, messages name the vehicle as well as its index (but for a name
            // that an earlier vehicle has, which would name two).
            let vehicle = self.vehicle(&named_path(&index, name), name, table, operating_x)?;
            if !names.fresh(vehicle.name().to_owned()) {
                return Err(ScenarioError::Invalid {
                    path: path_of(&index, "name"),
                    message: format!(
                        "the name {:?} is used by an earlier vehicle: names must be unique",
                        vehicle.name()
                    ),
                });
            }
            vehicles.push(vehicle);
        }
        Ok(vehicles)
    }

    /// The vehicle of the table at `path` (its name already checked): its running gear, its
    /// WES data, its options and its x.
    fn vehicle(
        &self,
        path: &str,
        name: &str,
        table: &VehicleTable,
        operating_x: Option<f64>,
    ) -> Result<Vehicle> {
        let wrap = |e: VehicleError| vehicle_error(path, e);
        let vehicle = match vehicle_kind(path, table.kind.as_deref())? {
            bekker_vehicle::Kind::Track => self.track(path, name, table)?,
            bekker_vehicle::Kind::Wheeled => self.wheeled(path, name, table)?,
        };
        let vehicle = match self.number(
            path,
            table.internal_resistance,
            schema::INTERNAL_RESISTANCE,
            0.0,
        )? {
            Some(f) => vehicle.with_internal_resistance(f).map_err(wrap)?,
            None => vehicle,
        };
        let length = vehicle.footprint().length;
        let vehicle = match self.number(path, table.x, schema::VEHICLE_X, 0.0)? {
            Some(x) if x > length => return Err(self.beyond(path_of(path, "x"), x, length, "")),
            Some(x) => vehicle.with_x(x).map_err(wrap)?,
            None => vehicle,
        };
        if vehicle.x().is_none() && vehicle.kind() == bekker_vehicle::Kind::Track {
            match operating_x {
                None => {
                    return Err(ScenarioError::Missing {
                        path: "operating.x".to_owned(),
                        expected: format!(
                            "a number in {} {}: the distance behind the front of the track at which the tractive force is read (track {path} has no x of its own)",
                            OperatingInput::X.allowed(),
                            Dimension::Length.unit(self.units),
                        ),
                    });
                }
                Some(x) if x > length => {
                    let whose = format!(" of {path}");
                    return Err(self.beyond("operating.x".to_owned(), x, length, &whose));
                }
                Some(_) => {}
            }
        }
        Ok(vehicle)
    }

    /// An x beyond the contact length `length` (of the vehicle `whose`).
    fn beyond(&self, path: String, x: f64, length: f64, whose: &str) -> ScenarioError {
        let shown = |v: f64| Dimension::Length.from_internal(v, self.units);
        ScenarioError::OutOfRange {
            path,
            value: number_text(shown(x)),
            allowed: format!(
                "[0, {}] {} (the contact length l{whose})",
                shown(length),
                Dimension::Length.unit(self.units)
            ),
        }
    }

    fn track(&self, path: &str, name: &str, table: &VehicleTable) -> Result<Vehicle> {
        let wrap = |e: VehicleError| vehicle_error(path, e);
        let count = whole(path, "count", table.count, 1)?.unwrap_or(2);
        let vehicle = Vehicle::track(
            name,
            TrackSpec {
                width: self.required(path, table.width, schema::WIDTH)?,
                length: self.required(path, table.length, schema::LENGTH)?,
                count,
                weight: self.required(path, table.weight, schema::WEIGHT)?,
                grouser_height: self
                    .number(path, table.grouser_height, schema::GROUSER_HEIGHT, 0.0)?
                    .unwrap_or(0.0),
            },
        )
        .map_err(wrap)?;
        match &table.wes {
            None => Ok(vehicle),
            Some(wes) => {
                let wes = self.track_wes(&path_of(path, "wes"), wes)?;
                vehicle.with_wes(WesData::Track(wes)).map_err(wrap)
            }
        }
    }

    fn wheeled(&self, path: &str, name: &str, table: &VehicleTable) -> Result<Vehicle> {
        let wrap = |e: VehicleError| vehicle_error(path, e);
        let axles =
            whole(path, "axles", table.axles, 1)?.ok_or_else(|| ScenarioError::Missing {
                path: path_of(path, "axles"),
                expected: "a whole number >= 1 (two tyres per axle)".to_owned(),
            })?;
        let vehicle = Vehicle::wheeled(
            name,
            WheeledSpec {
                tyre_width: self.required(path, table.width, schema::WIDTH)?,
                print_length: self.required(path, table.length, schema::LENGTH)?,
                axles,
                weight: self.required(path, table.weight, schema::WEIGHT)?,
                tread_height: self
                    .number(path, table.grouser_height, schema::GROUSER_HEIGHT, 0.0)?
                    .unwrap_or(0.0),
            },
        )
        .map_err(wrap)?;
        let vehicle = match self.number(path, table.diameter, schema::DIAMETER, 0.0)? {
            Some(d) => vehicle.with_diameter(d).map_err(wrap)?,
            None => vehicle,
        };
        match &table.wes {
            None => Ok(vehicle),
            Some(wes) => {
                let wes = self.wheel_wes(&path_of(path, "wes"), wes)?;
                vehicle.with_wes(WesData::Wheeled(wes)).map_err(wrap)
            }
        }
    }

    fn track_wes(&self, path: &str, table: &WesTable) -> Result<TrackWes> {
        let bogies =
            whole(path, "bogies", table.bogies, 0)?.ok_or_else(|| ScenarioError::Missing {
                path: path_of(path, "bogies"),
                expected: "a whole number >= 0 (bogies in contact with the ground)".to_owned(),
            })?;
        TrackWes::new(
            bogies,
            self.required(path, table.shoe_area, schema::SHOE_AREA)?,
            self.required(path, table.clearance, schema::CLEARANCE)?,
            self.required(path, table.horsepower, schema::HORSEPOWER)?,
            transmission(path, table.transmission.as_deref())?,
        )
        .map_err(|e| vehicle_error(path, e))
    }

    fn wheel_wes(&self, path: &str, table: &WesTable) -> Result<WheelWes> {
        let deflection = self.number(path, table.deflection, schema::DEFLECTION, 0.0)?;
        WheelWes::new(
            self.required(path, table.radius, schema::RADIUS)?,
            self.required(path, table.clearance, schema::CLEARANCE)?,
            self.required(path, table.horsepower, schema::HORSEPOWER)?,
            transmission(path, table.transmission.as_deref())?,
            table.chains.unwrap_or(false),
        )
        .and_then(|tyres| match deflection {
            Some(d) => tyres.with_deflection(d),
            None => Ok(tyres),
        })
        .map_err(|e| vehicle_error(path, e))
    }
}

/// The file's `units`: `imperial` or `si`, required.
pub(crate) fn unit_system(units: Option<&str>) -> Result<UnitSystem> {
    let allowed = "\"imperial\" (in, lb, psi, deg) or \"si\" (m, N, Pa, deg)";
    match units {
        Some("imperial") => Ok(UnitSystem::Imperial),
        Some("si") => Ok(UnitSystem::Si),
        Some(other) => Err(ScenarioError::OutOfRange {
            path: "units".to_owned(),
            value: format!("{other:?}"),
            allowed: allowed.to_owned(),
        }),
        None => Err(ScenarioError::Missing {
            path: "units".to_owned(),
            expected: allowed.to_owned(),
        }),
    }
}

/// The catalogue soil `[soil]` names, if it names one.
fn catalogue_entry(name: Option<&str>) -> Result<Option<&'static CatalogueEntry>> {
    let Some(name) = name else {
        return Ok(None);
    };
    CatalogueEntry::find(name).map(Some).ok_or_else(|| {
        let names: Vec<&str> = CATALOGUE.iter().map(|e| e.name).collect();
        ScenarioError::OutOfRange {
            path: "soil.catalogue".to_owned(),
            value: format!("{name:?}"),
            allowed: format!(
                "one of {}{} (bdtm soils lists them)",
                names.join(", "),
                suggestion(name, &names)
                    .map_or_else(String::new, |s| format!("; did you mean {s:?}?"))
            ),
        }
    })
}

/// Whether `name` may name a vehicle: 1 to [`MAX_NAME`] characters, no control character.
pub(crate) fn valid_name(name: &str) -> bool {
    let length = name.chars().count();
    length != 0 && length <= MAX_NAME && !name.chars().any(char::is_control)
}

/// The name of the vehicle at `path`, checked.
fn vehicle_name<'t>(path: &str, name: Option<&'t str>) -> Result<&'t str> {
    let name = name.ok_or_else(|| ScenarioError::Missing {
        path: path_of(path, "name"),
        expected: "a string naming the vehicle".to_owned(),
    })?;
    if valid_name(name) {
        return Ok(name);
    }
    let length = name.chars().count();
    let shown: String = name.chars().take(40).collect();
    Err(ScenarioError::OutOfRange {
        path: path_of(path, "name"),
        value: if length > 40 {
            format!("{shown:?}… ({length} characters)")
        } else {
            format!("{name:?}")
        },
        allowed: format!(
            "1 to {MAX_NAME} characters, none of them a control character (tab, line break, escape, …)"
        ),
    })
}

/// The kind of the vehicle at `path`, required.
fn vehicle_kind(path: &str, kind: Option<&str>) -> Result<bekker_vehicle::Kind> {
    match kind {
        Some("track") => Ok(bekker_vehicle::Kind::Track),
        Some("wheeled") => Ok(bekker_vehicle::Kind::Wheeled),
        None => Err(ScenarioError::Missing {
            path: path_of(path, "kind"),
            expected: "\"track\" or \"wheeled\"".to_owned(),
        }),
        Some(other) => Err(ScenarioError::OutOfRange {
            path: path_of(path, "kind"),
            value: format!("{other:?}"),
            allowed: format!(
                "\"track\" or \"wheeled\"{}",
                suggestion(other, &["track", "wheeled"])
                    .map_or_else(String::new, |s| format!("; did you mean {s:?}?"))
            ),
        }),
    }
}

/// A WES table's transmission, required.
fn transmission(path: &str, given: Option<&str>) -> Result<Transmission> {
    let allowed = "\"automatic\" or \"manual\"";
    let options = [
        ("automatic", Transmission::Automatic),
        ("manual", Transmission::Manual),
    ];
    choice(path, "transmission", given, &options, allowed)?.ok_or_else(|| ScenarioError::Missing {
        path: path_of(path, "transmission"),
        expected: allowed.to_owned(),
    })
}

/// One of the named `options` for the string `given` at `key`, `None` when it is absent;
/// another string is out of range, with the options described by `allowed`.
fn choice<T: Copy>(
    path: &str,
    key: &str,
    given: Option<&str>,
    options: &[(&str, T)],
    allowed: &str,
) -> Result<Option<T>> {
    let Some(given) = given else {
        return Ok(None);
    };
    match options.iter().find(|(name, _)| *name == given) {
        Some(&(_, value)) => Ok(Some(value)),
        None => Err(ScenarioError::OutOfRange {
            path: path_of(path, key),
            value: format!("{given:?}"),
            allowed: allowed.to_owned(),
        }),
    }
}

/// A whole number of at least `min` at `key`, `None` when it is absent.
fn whole(path: &str, key: &str, value: Option<f64>, min: u32) -> Result<Option<u32>> {
    let Some(value) = value else {
        return Ok(None);
    };
    if value.fract() == 0.0 && value >= f64::from(min) && value <= f64::from(u32::MAX) {
        Ok(Some(value as u32))
    } else {
        Err(ScenarioError::OutOfRange {
            path: path_of(path, key),
            value: number_text(value),
            allowed: format!("a whole number >= {min}"),
        })
    }
}

/// The model's refusal `error` of the values at `path`.
pub(crate) fn invalid(path: &str, error: impl std::fmt::Display) -> ScenarioError {
    ScenarioError::Invalid {
        path: path.to_owned(),
        message: error.to_string(),
    }
}

fn soil_error(path: &str, error: SoilError) -> ScenarioError {
    match error {
        SoilError::OutOfRange { field, .. } => invalid(&path_of(path, field), error),
        other => invalid(path, other),
    }
}

fn vehicle_error(path: &str, error: VehicleError) -> ScenarioError {
    match error {
        VehicleError::OutOfRange { field, .. } => invalid(&path_of(path, field), error),
        other => invalid(path, other),
    }
}
