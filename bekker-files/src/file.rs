//! Scenario files: TOML or JSON text in imperial or SI units, read into a [`Scenario`].
//!
//! The file names its unit system once (`units = "imperial" | "si"`); every number is
//! checked in the file's own units, so that an error names the field by its path in the file
//! (`vehicle[1].width`), the value as written and the allowed range in the file's units, and
//! is then converted to the internal system. Unknown keys are errors, with a suggestion when a
//! known key is close.

use bekker_shear::ShearInput;
use bekker_soil::{
    CATALOGUE, CatalogueEntry, NGamma, PAPER_CONE_DEPTH, PAPER_K1, PAPER_K2, Soil, SoilError,
    SoilInput, SoilParams, WongReece,
};
use bekker_vehicle::{TrackSpec, Vehicle, VehicleError, VehicleInput, WesData, WheeledSpec};
use bekker_vehicle::{TrackWes, Transmission, WheelWes};
use serde_json::{Map, Value};
use thiserror::Error;

use bekker_report::inputs::SweepPath;
use bekker_report::suggestion;
use bekker_report::{
    Compaction, Dimension, ModulusUnit, Operating, OperatingInput, Scenario, UnitSystem,
    VciConvention,
};
use bekker_report::{Correlation, Distribution, Spread, Uncertain, Uncertainty};

mod convert;
mod schema;

pub use schema::scenario_schema;
use schema::{Kinds, Section};

pub use convert::{
    CONVERSION_TOLERANCE, convert_scenario, field_units, scenario_toml, scenario_tree,
};

/// Refuses a tyre deflection outside the range NRMM's deflection factor was fitted on
/// ([`bekker_wes::NRMM_DEFLECTION`]), which the file's `(0, 1)` admits.
fn nrmm_deflections(vehicles: &[Vehicle]) -> std::result::Result<(), ScenarioError> {
    let [low, high] = bekker_wes::NRMM_DEFLECTION;
    for (i, vehicle) in vehicles.iter().enumerate() {
        if let Some(WesData::Wheeled(tyres)) = vehicle.wes()
            && let Some(d) = tyres.deflection()
            && !(low..=high).contains(&d)
        {
            return Err(ScenarioError::OutOfRange {
                path: format!(
                    "{}.wes.deflection",
                    named_path(&format!("vehicle[{i}]"), vehicle.name())
                ),
                value: format!("{d:?}"),
                allowed: format!(
                    "[{low}, {high}] with vci = \"nrmm\" (a fraction of the section height: the range NRMM's deflection factor was fitted on)"
                ),
            });
        }
    }
    Ok(())
}

/// The syntax of a scenario file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FileFormat {
    /// TOML (the usual form).
    Toml,
    /// JSON with the same structure (`"vehicle"` is an array of objects).
    Json,
}

impl FileFormat {
    /// The format a file name implies: `.json` is JSON, anything else TOML.
    pub fn from_file_name(name: &str) -> FileFormat {
        if name.to_ascii_lowercase().ends_with(".json") {
            FileFormat::Json
        } else {
            FileFormat::Toml
        }
    }

    fn name(self) -> &'static str {
        match self {
            FileFormat::Toml => "TOML",
            FileFormat::Json => "JSON",
        }
    }
}

/// Why a scenario file was refused. Every variant names where in the file the problem is.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ScenarioError {
    /// The text is not valid TOML or JSON.
    #[error("{format} syntax error: {message}")]
    Syntax {
        /// `TOML` or `JSON`.
        format: &'static str,
        /// The parser's message, with its line and column.
        message: String,
    },
    /// A required key is absent.
    #[error("{path} is missing: expected {expected}")]
    Missing {
        /// The key's path in the file.
        path: String,
        /// What should be there.
        expected: String,
    },
    /// A value has the wrong type.
    #[error("{path}: expected {expected}, found {found}")]
    Type {
        /// The value's path in the file.
        path: String,
        /// What should be there.
        expected: String,
        /// What is there.
        found: &'static str,
    },
    /// A key that the format does not have.
    #[error("{path} is not a known key{hint}")]
    UnknownKey {
        /// The key's path in the file.
        path: String,
        /// A suggestion (`; did you mean …?`) or the list of valid keys.
        hint: String,
    },
    /// A value outside its allowed range or set.
    #[error("{path} = {value} is out of range: allowed {allowed}")]
    OutOfRange {
        /// The value's path in the file.
        path: String,
        /// The value as written.
        value: String,
        /// The allowed range or set, in the file's units.
        allowed: String,
    },
    /// A combination of values that the model cannot use.
    #[error("{path}: {message}")]
    Invalid {
        /// Where in the file.
        path: String,
        /// What is wrong.
        message: String,
    },
}

impl ScenarioError {
    /// The path in the file that the error is about (`(file)` for a syntax error), as a
    /// key: `vehicle[1].width`. The message names the vehicle too (`vehicle[1]
    /// ("wheeled").width`), since vehicles are numbered from zero and a reader knows them by
    /// name; the key leaves the name out.
    ///
    /// ```
    /// use bekker_files::{FileFormat, parse_scenario};
    /// let text = "units = \"si\"\n[soil]\ncatalogue = \"lete-sand\"\n[operating]\nslip = 0.2\n[[vehicle]]\nname = \"a \\\"b\\\" (c)\"\nkind = \"wheeled\"\nweight = 1500\nwidth = -3\nlength = 0.08\naxles = 3\n";
    /// let error = parse_scenario(text, FileFormat::Toml).unwrap_err();
    /// assert_eq!(error.path(), "vehicle[0].width");
    /// assert!(error.to_string().starts_with(r#"vehicle[0] ("a \"b\" (c)").width = -3 is out of range"#));
    /// ```
    pub fn path(&self) -> String {
        let path = match self {
            ScenarioError::Syntax { .. } => "(file)",
            ScenarioError::Missing { path, .. }
            | ScenarioError::Type { path, .. }
            | ScenarioError::UnknownKey { path, .. }
            | ScenarioError::OutOfRange { path, .. }
            | ScenarioError::Invalid { path, .. } => path,
        };
        without_name(path)
    }
}

/// A vehicle's path as a message shows it: `vehicle[1] ("wheeled")`, its name quoted as
/// Rust's `{:?}` quotes a string (so that a quote or a bracket in the name cannot end it).
fn named_path(path: &str, name: &str) -> String {
    format!("{path} ({name:?})")
}

/// The key of a path that [`named_path`] named: the ` ("…")` after `vehicle[i]` removed.
fn without_name(path: &str) -> String {
    let Some(start) = path.find("] (\"") else {
        return path.to_owned();
    };
    let quoted = &path[start + 3..];
    // The quoted name ends at the first quote that no backslash escapes.
    let mut escaped = false;
    for (at, c) in quoted.char_indices().skip(1) {
        match c {
            _ if escaped => escaped = false,
            '\\' => escaped = true,
            '"' if quoted[at + 1..].starts_with(')') => {
                return format!("{}{}", &path[..=start], &quoted[at + 2..]);
            }
            _ => {}
        }
    }
    path.to_owned()
}

type Result<T> = std::result::Result<T, ScenarioError>;

/// Reads a scenario from the text of a file.
///
/// ```
/// use bekker_files::{FileFormat, parse_scenario};
/// use bekker_report::evaluate;
/// let text = r#"
/// units = "si"
/// [soil]
/// catalogue = "lete-sand"
/// [operating]
/// slip = 0.2
/// [[vehicle]]
/// name = "rover"
/// kind = "wheeled"
/// weight = 1500      # N
/// width = 0.1        # m, tyre print width
/// length = 0.08      # m, print length of one tyre
/// axles = 3
/// "#;
/// let scenario = parse_scenario(text, FileFormat::Toml)?;
/// let report = evaluate(&scenario)?;
/// assert_eq!(report.vehicles[0].footprint.count, 2);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn parse_scenario(text: &str, format: FileFormat) -> Result<Scenario> {
    parse_scenario_and_uncertainty(text, format).map(|(scenario, _)| scenario)
}

/// Reads a scenario and its `[uncertainty]` table (empty when the file has none) from the
/// text of a file. Each entry is a PATH of `bdtm sweep` with a distribution around the
/// scenario's value, in the file's units:
///
/// ```
/// use bekker_files::{FileFormat, parse_scenario_and_uncertainty};
/// use bekker_report::{Distribution, Spread};
/// let text = r#"
/// units = "imperial"
/// [soil]
/// catalogue = "lete-sand"
/// [operating]
/// slip = 0.2
/// [[vehicle]]
/// name = "rover"
/// kind = "wheeled"
/// weight = 340
/// width = 4
/// length = 3
/// axles = 3
/// [uncertainty]
/// "soil.kphi" = { dist = "lognormal", cv = 0.25 }
/// "soil.friction_angle_deg" = { dist = "uniform", low = 28, high = 33 }
/// correlation = [["soil.kphi", "soil.friction_angle_deg", 0.5]]
/// "#;
/// let (_, uncertainty) = parse_scenario_and_uncertainty(text, FileFormat::Toml)?;
/// assert_eq!(uncertainty.inputs[0].distribution, Distribution::Lognormal(Spread::Cv(0.25)));
/// assert_eq!(uncertainty.correlations[0].rho, 0.5);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn parse_scenario_and_uncertainty(
    text: &str,
    format: FileFormat,
) -> Result<(Scenario, Uncertainty)> {
    let root = read_tree(text, format)?;
    let root = Table::new("", &root)?;
    root.check_keys(&schema::keys(Section::Root, Kinds::Both), &[])?;
    let units = unit_system(&root)?;
    let reader = Reader { units };
    let mut notes = Vec::new();
    let soil = reader.soil(&root.required_table("soil")?, &mut notes)?;
    let operating_table = root.required_table("operating")?;
    let (slip, operating_x, extras) = reader.operating(&operating_table)?;
    let vehicles = reader.vehicles(&root, operating_x)?;
    let operating = match operating_x {
        Some(x) => Operating::new(slip, x),
        None => Operating::without_x(slip),
    }
    .and_then(|o| o.with_slope(extras.slope_deg))
    .map_err(|e| invalid("operating", e))?
    .with_bulldozing(extras.bulldozing)
    .with_compaction(extras.compaction)
    .with_vci(extras.vci)
    .with_n_gamma(extras.n_gamma)
    .with_bearing_capacity(extras.bearing_capacity);
    if extras.vci != VciConvention::Nrmm
        && let Some(i) = vehicles.iter().position(
            |v| matches!(v.wes(), Some(WesData::Wheeled(tyres)) if tyres.deflection().is_some()),
        )
    {
        return Err(ScenarioError::Invalid {
            path: format!(
                "{}.wes.deflection",
                named_path(&format!("vehicle[{i}]"), vehicles[i].name())
            ),
            message: "the tyre deflection is read only by NRMM's VCI: set [operating] vci = \"nrmm\", or leave the deflection out".to_owned(),
        });
    }
    if extras.vci == VciConvention::Nrmm {
        nrmm_deflections(&vehicles)?;
    }
    let uncertainty = match root.optional_table("uncertainty")? {
        Some(table) => read_uncertainty(&table)?,
        None => Uncertainty::default(),
    };
    Ok((
        Scenario {
            soil,
            operating,
            vehicles,
            units,
            notes,
        },
        uncertainty,
    ))
}

/// The file's `units`: `imperial` or `si`, required.
fn unit_system(root: &Table) -> Result<UnitSystem> {
    let allowed = "\"imperial\" (in, lb, psi, deg) or \"si\" (m, N, Pa, deg)";
    match root.string("units")? {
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

/// The tree of a file's text: TOML converted to the JSON tree both formats are read from.
fn read_tree(text: &str, format: FileFormat) -> Result<Value> {
    Ok(match format {
        FileFormat::Toml => {
            let table: toml::Table =
                text.parse()
                    .map_err(|e: toml::de::Error| ScenarioError::Syntax {
                        format: format.name(),
                        message: e.to_string().trim_end().to_owned(),
                    })?;
            toml_to_json(toml::Value::Table(table), "")?
        }
        FileFormat::Json => {
            serde_json::from_str::<Strict>(text)
                .map_err(|e| ScenarioError::Syntax {
                    format: format.name(),
                    message: e.to_string(),
                })?
                .0
        }
    })
}

/// A JSON tree read like `serde_json::Value`, but refusing an object that gives a key twice
/// (`{"weight": 900, "weight": 450}`), which `Value` reads as its last value: JSON leaves it
/// undefined, and TOML, the other format a scenario may take, refuses it.
struct Strict(Value);

impl<'de> serde::Deserialize<'de> for Strict {
    fn deserialize<D: serde::Deserializer<'de>>(
        deserializer: D,
    ) -> std::result::Result<Strict, D::Error> {
        deserializer.deserialize_any(StrictVisitor).map(Strict)
    }
}

/// Builds a [`Strict`] tree value by value.
struct StrictVisitor;

impl<'de> serde::de::Visitor<'de> for StrictVisitor {
    type Value = Value;

    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("a JSON value")
    }

    fn visit_bool<E>(self, v: bool) -> std::result::Result<Value, E> {
        Ok(Value::Bool(v))
    }

    fn visit_i64<E>(self, v: i64) -> std::result::Result<Value, E> {
        Ok(Value::from(v))
    }

    fn visit_u64<E>(self, v: u64) -> std::result::Result<Value, E> {
        Ok(Value::from(v))
    }

    fn visit_f64<E>(self, v: f64) -> std::result::Result<Value, E> {
        // JSON's numbers are finite; serde_json refuses 1e400 before it gets here.
        Ok(serde_json::Number::from_f64(v).map_or(Value::Null, Value::Number))
    }

    fn visit_str<E>(self, v: &str) -> std::result::Result<Value, E> {
        Ok(Value::String(v.to_owned()))
    }

    fn visit_string<E>(self, v: String) -> std::result::Result<Value, E> {
        Ok(Value::String(v))
    }

    fn visit_unit<E>(self) -> std::result::Result<Value, E> {
        Ok(Value::Null)
    }

    fn visit_seq<A: serde::de::SeqAccess<'de>>(
        self,
        mut seq: A,
    ) -> std::result::Result<Value, A::Error> {
        let mut items = Vec::new();
        while let Some(Strict(item)) = seq.next_element()? {
            items.push(item);
        }
        Ok(Value::Array(items))
    }

    fn visit_map<A: serde::de::MapAccess<'de>>(
        self,
        mut map: A,
    ) -> std::result::Result<Value, A::Error> {
        let mut object = Map::new();
        while let Some(key) = map.next_key::<String>()? {
            let Strict(value) = map.next_value()?;
            if object.contains_key(&key) {
                return Err(serde::de::Error::custom(format!(
                    "the key {key:?} is given twice in one object"
                )));
            }
            object.insert(key, value);
        }
        Ok(Value::Object(object))
    }
}

/// The distributions an `[uncertainty]` entry may name, with the keys each takes.
const DISTRIBUTIONS: &str = "\"normal\" (sd or cv), \"lognormal\" (cv or sd), \"uniform\" (low, high) or \"triangular\" (low, mode, high)";

/// Reads the `[uncertainty]` table: its numbers checked here, in the file's units, against
/// the scenario by `Risk::new`.
fn read_uncertainty(table: &Table) -> Result<Uncertainty> {
    let mut uncertainty = Uncertainty::default();
    // `correlation`, or `correlation-NAME` for a list that `bdtm fit` wrote (so that the
    // lists of several fits can stand in one table).
    let is_correlation = |key: &str| key == "correlation" || key.starts_with("correlation-");
    for (key, value) in table.map {
        if is_correlation(key) {
            continue;
        }
        let entry_path = format!("uncertainty.\"{key}\"");
        let path = SweepPath::parse(key).map_err(|error| ScenarioError::UnknownKey {
            path: entry_path.clone(),
            hint: format!(
                "; an entry is a PATH of bdtm sweep or \"correlation\": {}",
                error.allowed()
            ),
        })?;
        let entry = Table::new(&entry_path, value)?;
        entry.check_keys(&["dist", "sd", "cv", "low", "high", "mode"], &[])?;
        let positive = |name: &str| -> Result<Option<f64>> {
            match entry.number(name)? {
                Some(v) if !(v > 0.0 && v.is_finite()) => Err(ScenarioError::OutOfRange {
                    path: entry.path_of(name),
                    value: number_text(v),
                    allowed: "a number > 0".to_owned(),
                }),
                other => Ok(other),
            }
        };
        let finite = |name: &str| -> Result<f64> {
            match entry.number(name)? {
                Some(v) if v.is_finite() => Ok(v),
                Some(v) => Err(ScenarioError::OutOfRange {
                    path: entry.path_of(name),
                    value: number_text(v),
                    allowed: "a finite number".to_owned(),
                }),
                None => Err(ScenarioError::Missing {
                    path: entry.path_of(name),
                    expected: "a number".to_owned(),
                }),
            }
        };
        // Only the keys of the named distribution.
        let only = |keys: &[&str]| -> Result<()> {
            match entry
                .map
                .keys()
                .find(|k| k.as_str() != "dist" && !keys.contains(&k.as_str()))
            {
                Some(k) => Err(ScenarioError::Invalid {
                    path: entry.path_of(k),
                    message: format!(
                        "a {} distribution takes {}",
                        entry.string("dist").ok().flatten().unwrap_or("this"),
                        keys.join(", ")
                    ),
                }),
                None => Ok(()),
            }
        };
        let spread = || -> Result<Spread> {
            only(&["sd", "cv"])?;
            match (positive("sd")?, positive("cv")?) {
                (Some(sd), None) => Ok(Spread::Sd(sd)),
                (None, Some(cv)) => Ok(Spread::Cv(cv)),
                _ => Err(ScenarioError::Invalid {
                    path: entry_path.clone(),
                    message: "give one of sd (in the input's unit) and cv (a fraction of the scenario's value)".to_owned(),
                }),
            }
        };
        let dist = entry
            .string("dist")?
            .ok_or_else(|| ScenarioError::Missing {
                path: entry.path_of("dist"),
                expected: DISTRIBUTIONS.to_owned(),
            })?;
        let distribution = match dist {
            "normal" => Distribution::Normal(spread()?),
            "lognormal" => Distribution::Lognormal(spread()?),
            "uniform" | "triangular" => {
                let (low, high) = (finite("low")?, finite("high")?);
                if low >= high {
                    return Err(ScenarioError::OutOfRange {
                        path: entry.path_of("high"),
                        value: number_text(high),
                        allowed: format!("> low = {}", number_text(low)),
                    });
                }
                if dist == "uniform" {
                    only(&["low", "high"])?;
                    Distribution::Uniform { low, high }
                } else {
                    only(&["low", "mode", "high"])?;
                    let mode = finite("mode")?;
                    if !(low..=high).contains(&mode) {
                        return Err(ScenarioError::OutOfRange {
                            path: entry.path_of("mode"),
                            value: number_text(mode),
                            allowed: format!(
                                "[low, high] = [{}, {}]",
                                number_text(low),
                                number_text(high)
                            ),
                        });
                    }
                    Distribution::Triangular { low, mode, high }
                }
            }
            other => {
                return Err(ScenarioError::OutOfRange {
                    path: entry.path_of("dist"),
                    value: format!("{other:?}"),
                    allowed: DISTRIBUTIONS.to_owned(),
                });
            }
        };
        uncertainty.inputs.push(Uncertain {
            path,
            name: key.clone(),
            distribution,
        });
    }
    for (list, value) in table.map.iter().filter(|(k, _)| is_correlation(k)) {
        let expected = "an array of [PATH, PATH, rho] triples";
        let Value::Array(items) = value else {
            return Err(table.type_error(list, expected, value));
        };
        for (k, item) in items.iter().enumerate() {
            let path = format!("uncertainty.{list}[{k}]");
            let triple = match item {
                Value::Array(t) if t.len() == 3 => t,
                other => {
                    return Err(ScenarioError::Type {
                        path,
                        expected: "[PATH, PATH, rho]".to_owned(),
                        found: type_name(other),
                    });
                }
            };
            let name = |v: &Value| match v {
                Value::String(s) if table.map.contains_key(s) && !is_correlation(s) => {
                    Ok(s.clone())
                }
                Value::String(s) => Err(ScenarioError::Invalid {
                    path: path.clone(),
                    message: format!(
                        "{s:?} is not an entry of [uncertainty]: a correlation pairs two of its entries"
                    ),
                }),
                other => Err(ScenarioError::Type {
                    path: path.clone(),
                    expected: "a PATH string".to_owned(),
                    found: type_name(other),
                }),
            };
            let (a, b) = (name(&triple[0])?, name(&triple[1])?);
            let rho = match &triple[2] {
                Value::Number(n) => n.as_f64().unwrap_or(f64::NAN),
                other => {
                    return Err(ScenarioError::Type {
                        path,
                        expected: "rho, a number in (-1, 1)".to_owned(),
                        found: type_name(other),
                    });
                }
            };
            // At ±1 two inputs are one, whose scores no positive definite matrix correlates.
            if rho.is_nan() || rho.abs() >= 1.0 {
                return Err(ScenarioError::OutOfRange {
                    path,
                    value: number_text(rho),
                    allowed: "(-1, 1): at ±1 the two inputs are one; keep one of them".to_owned(),
                });
            }
            if a == b {
                return Err(ScenarioError::Invalid {
                    path,
                    message: format!("{a:?} is paired with itself"),
                });
            }
            let same = |c: &Correlation| (c.a == a && c.b == b) || (c.a == b && c.b == a);
            if uncertainty.correlations.iter().any(same) {
                return Err(ScenarioError::Invalid {
                    path,
                    message: format!(
                        "the pair {a:?}, {b:?} is correlated twice: give each pair one rho"
                    ),
                });
            }
            uncertainty.correlations.push(Correlation { a, b, rho });
        }
    }
    Ok(uncertainty)
}

/// The input of a model crate that a number of the file gives: the crate that validates it
/// states its range, unit-free, and this boundary formats it in the file's units.
#[derive(Debug, Clone, Copy)]
enum Input {
    Soil(SoilInput),
    Shear(ShearInput),
    Operating(OperatingInput),
    Vehicle(VehicleInput),
}

impl Input {
    fn contains(self, value: f64) -> bool {
        match self {
            Input::Soil(i) => i.contains(value),
            Input::Shear(i) => i.contains(value),
            Input::Operating(i) => i.contains(value),
            Input::Vehicle(i) => i.contains(value),
        }
    }

    fn allowed(self) -> &'static str {
        match self {
            Input::Soil(i) => i.allowed(),
            Input::Shear(i) => i.allowed(),
            Input::Operating(i) => i.allowed(),
            Input::Vehicle(i) => i.allowed(),
        }
    }
}

/// The unit of a field, which sets its label and its conversion.
#[derive(Debug, Clone, Copy)]
enum Unit {
    /// A dimension with a fixed conversion.
    Of(Dimension),
    /// kc or kφ, whose dimension depends on n.
    Modulus(ModulusUnit),
}

impl Unit {
    fn label(self, system: UnitSystem) -> &'static str {
        match self {
            Unit::Of(Dimension::Ratio) => "(dimensionless)",
            Unit::Of(d) => d.unit(system),
            Unit::Modulus(m) => m.unit(system),
        }
    }
}

/// A number field: its key, the input it gives (and so its range) and its unit in the file
/// (declared in [`schema`]).
#[derive(Debug, Clone, Copy)]
struct Field {
    key: &'static str,
    input: Input,
    unit: Unit,
}

/// The longest vehicle name a scenario may give, in characters.
pub(crate) const MAX_NAME: usize = 200;

/// The operating point's options beyond the spreadsheet.
struct Extras {
    slope_deg: f64,
    bulldozing: bool,
    compaction: Compaction,
    vci: VciConvention,
    n_gamma: NGamma,
    bearing_capacity: bool,
}

/// Reads tables in the file's unit system.
struct Reader {
    units: UnitSystem,
}

impl Reader {
    /// A number in the file's units, checked, then converted to the internal system (kc and
    /// kφ need the soil's n for that).
    fn number(&self, table: &Table, spec: Field, n: f64) -> Result<Option<f64>> {
        let key = spec.key;
        let Some(value) = table.number(key)? else {
            return Ok(None);
        };
        // -0 is 0: it would print as -0 in CSV and JSON.
        let value = value + 0.0;
        if !spec.input.contains(value) {
            return Err(ScenarioError::OutOfRange {
                path: table.path_of(key),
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

    fn required(&self, table: &Table, spec: Field, n: f64) -> Result<f64> {
        self.number(table, spec, n)?
            .ok_or_else(|| self.missing(table, spec))
    }

    fn missing(&self, table: &Table, spec: Field) -> ScenarioError {
        ScenarioError::Missing {
            path: table.path_of(spec.key),
            expected: format!(
                "a number in {} {}",
                spec.input.allowed(),
                spec.unit.label(self.units)
            ),
        }
    }

    fn soil(&self, table: &Table, notes: &mut Vec<String>) -> Result<Soil> {
        table.check_keys(
            &schema::keys(Section::Soil, Kinds::Both),
            &[("phi", "friction_angle_deg"), ("c", "cohesion")],
        )?;
        let entry = match table.string("catalogue")? {
            None => None,
            Some(name) => Some(CatalogueEntry::find(name).ok_or_else(|| {
                let names: Vec<&str> = CATALOGUE.iter().map(|e| e.name).collect();
                ScenarioError::OutOfRange {
                    path: table.path_of("catalogue"),
                    value: format!("{name:?}"),
                    allowed: format!(
                        "one of {}{} (bdtm soils lists them)",
                        names.join(", "),
                        suggestion(name, &names)
                            .map_or_else(String::new, |s| format!("; did you mean {s:?}?"))
                    ),
                }
            })?),
        };
        let base = entry.map(CatalogueEntry::params);
        let n = match self.number(table, schema::N, 0.0)? {
            Some(n) => n,
            None => base
                .map(|b| b.n)
                .ok_or_else(|| self.missing(table, schema::N))?,
        };
        let value = |spec: Field, from_base: Option<f64>| -> Result<f64> {
            match self.number(table, spec, n)? {
                Some(v) => Ok(v),
                None => from_base.ok_or_else(|| self.missing(table, spec)),
            }
        };
        let cohesion = value(schema::COHESION, base.map(|b| b.cohesion))?;
        let friction_angle_deg = value(schema::FRICTION_ANGLE, base.map(|b| b.friction_angle_deg))?;
        let kc = value(schema::KC, base.map(|b| b.kc))?;
        let kphi = value(schema::KPHI, base.map(|b| b.kphi))?;
        let (k1, k2) = (
            self.number(table, schema::K1, n)?,
            self.number(table, schema::K2, n)?,
        );
        let (k1, k2) = match (k1, k2, entry) {
            (Some(k1), Some(k2), _) => (k1, k2),
            (k1, k2, Some(entry)) => {
                notes.push(format!(
                    "K1 = 0.3 /in and K2 = 2 are the paper's values where not given: the catalogue soil {} has none.",
                    entry.name
                ));
                (k1.unwrap_or(PAPER_K1), k2.unwrap_or(PAPER_K2))
            }
            (None, _, None) => return Err(self.missing(table, schema::K1)),
            (_, None, None) => return Err(self.missing(table, schema::K2)),
        };
        if let Some(entry) = entry {
            notes.push(format!(
                "Soil from the catalogue: {} ({}); source: {}.",
                entry.name, entry.description, entry.source
            ));
        }
        let shear_modulus_k = self
            .number(table, schema::SHEAR_MODULUS_K, n)?
            .or(base.and_then(|b| b.shear_modulus_k));
        let unit_weight = self.number(table, schema::UNIT_WEIGHT, n)?;
        let cone_depth = self
            .number(table, schema::CONE_DEPTH, n)?
            .unwrap_or(PAPER_CONE_DEPTH);
        let sand = WongReece::default();
        let ratio = |spec: Field, default: f64| -> Result<f64> {
            Ok(self.number(table, spec, n)?.unwrap_or(default))
        };
        let wong_reece = WongReece::new(
            ratio(schema::THETA_M_A0, sand.theta_m_a0())?,
            ratio(schema::THETA_M_A1, sand.theta_m_a1())?,
            ratio(schema::SLIP_SINKAGE_N1, sand.slip_sinkage_n1())?,
        )
        .map_err(|e| soil_error(table, e))?;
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
        .map_err(|e| soil_error(table, e))
    }

    fn operating(&self, table: &Table) -> Result<(f64, Option<f64>, Extras)> {
        table.check_keys(&schema::keys(Section::Operating, Kinds::Both), &[])?;
        let slip = self.required(table, schema::SLIP, 0.0)?;
        let x = self.number(table, schema::OPERATING_X, 0.0)?;
        let slope_deg = self.number(table, schema::SLOPE, 0.0)?.unwrap_or(0.0);
        let bulldozing = table.boolean("bulldozing")?.unwrap_or(false);
        let compaction = table
            .choice(
                "compaction",
                &[
                    ("spreadsheet", Compaction::Spreadsheet),
                    ("per-track", Compaction::PerTrack),
                ],
                "\"spreadsheet\" (eq. 23 as the spreadsheet has it) or \"per-track\" (Bekker's sum over the tracks)",
            )?
            .unwrap_or_default();
        let vci = table
            .choice(
                "vci",
                &[
                    ("spreadsheet", VciConvention::Spreadsheet),
                    ("nrmm", VciConvention::Nrmm),
                ],
                "\"spreadsheet\" (the spreadsheet's VCI formulas at every MI) or \"nrmm\" (Priddy and Willoughby's 4.1 MI^0.446 beyond MI = 115 and the tyre deflection factor)",
            )?
            .unwrap_or_default();
        let n_gamma = table
            .choice(
                "n_gamma",
                &[("vesic", NGamma::Vesic), ("ltv", NGamma::Ltv)],
                "\"vesic\" (Vesic's 2 (N_q + 1) tan phi) or \"ltv\" (the LTV white paper's 2 (N_q + 1) tan phi / (1 + 0.4 sin 4 phi))",
            )?
            .unwrap_or_default();
        let bearing_capacity = table.boolean("bearing_capacity")?.unwrap_or(false);
        Ok((
            slip,
            x,
            Extras {
                slope_deg,
                bulldozing,
                compaction,
                vci,
                n_gamma,
                bearing_capacity,
            },
        ))
    }

    fn vehicles(&self, root: &Table, operating_x: Option<f64>) -> Result<Vec<Vehicle>> {
        let list = root.required_array("vehicle")?;
        if list.is_empty() {
            return Err(ScenarioError::Invalid {
                path: "vehicle".to_owned(),
                message: "needs at least one [[vehicle]]".to_owned(),
            });
        }
        let mut vehicles: Vec<Vehicle> = Vec::with_capacity(list.len());
        let mut names = Unique::with_capacity(list.len());
        for (i, value) in list.iter().enumerate() {
            let table = Table::new(&format!("vehicle[{i}]"), value)?;
            let vehicle = self.vehicle(&table, operating_x)?;
            if !names.fresh(vehicle.name().to_owned()) {
                return Err(ScenarioError::Invalid {
                    path: table.path_of("name"),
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

    fn vehicle(&self, table: &Table, operating_x: Option<f64>) -> Result<Vehicle> {
        let name = table
            .string("name")?
            .ok_or_else(|| ScenarioError::Missing {
                path: table.path_of("name"),
                expected: "a string naming the vehicle".to_owned(),
            })?;
        let length = name.chars().count();
        if length == 0 || length > MAX_NAME || name.chars().any(char::is_control) {
            let shown: String = name.chars().take(40).collect();
            return Err(ScenarioError::OutOfRange {
                path: table.path_of("name"),
                value: if length > 40 {
                    format!("{shown:?}… ({length} characters)")
                } else {
                    format!("{name:?}")
                },
                allowed: format!(
                    "1 to {MAX_NAME} characters, none of them a control character (tab, line break, escape, …)"
                ),
            });
        }
        // From here on, messages name the vehicle as well as its index.
        let named = Table {
            path: named_path(&table.path, name),
            map: table.map,
        };
        let table = &named;
        let kind = table
            .string("kind")?
            .ok_or_else(|| ScenarioError::Missing {
                path: table.path_of("kind"),
                expected: "\"track\" or \"wheeled\"".to_owned(),
            })?;
        let weight_of = |t: &Table| self.required(t, schema::WEIGHT, 0.0);
        let wrap = |e: VehicleError| vehicle_error(table, e);
        let vehicle = match kind {
            "track" => {
                table.check_keys(
                    &schema::keys(Section::Vehicle, Kinds::Track),
                    &[
                        ("axles", "count (a track vehicle has tracks, not axles)"),
                        (
                            "diameter",
                            "a wheeled vehicle for rigid wheels (a track has no diameter)",
                        ),
                    ],
                )?;
                let count = table.integer("count", 1)?.unwrap_or(2);
                let vehicle = Vehicle::track(
                    name,
                    TrackSpec {
                        width: self.required(table, schema::WIDTH, 0.0)?,
                        length: self.required(table, schema::LENGTH, 0.0)?,
                        count,
                        weight: weight_of(table)?,
                        grouser_height: self
                            .number(table, schema::GROUSER_HEIGHT, 0.0)?
                            .unwrap_or(0.0),
                    },
                )
                .map_err(wrap)?;
                match table.optional_table("wes")? {
                    None => vehicle,
                    Some(wes) => vehicle
                        .with_wes(WesData::Track(self.track_wes(&wes)?))
                        .map_err(wrap)?,
                }
            }
            "wheeled" => {
                table.check_keys(
                    &schema::keys(Section::Vehicle, Kinds::Wheeled),
                    &[("count", "axles (a wheeled vehicle has 2 tyres per axle)")],
                )?;
                let axles = table
                    .integer("axles", 1)?
                    .ok_or_else(|| ScenarioError::Missing {
                        path: table.path_of("axles"),
                        expected: "a whole number >= 1 (two tyres per axle)".to_owned(),
                    })?;
                let vehicle = Vehicle::wheeled(
                    name,
                    WheeledSpec {
                        tyre_width: self.required(table, schema::WIDTH, 0.0)?,
                        print_length: self.required(table, schema::LENGTH, 0.0)?,
                        axles,
                        weight: weight_of(table)?,
                        tread_height: self
                            .number(table, schema::GROUSER_HEIGHT, 0.0)?
                            .unwrap_or(0.0),
                    },
                )
                .map_err(wrap)?;
                let vehicle = match self.number(table, schema::DIAMETER, 0.0)? {
                    Some(d) => vehicle.with_diameter(d).map_err(wrap)?,
                    None => vehicle,
                };
                match table.optional_table("wes")? {
                    None => vehicle,
                    Some(wes) => vehicle
                        .with_wes(WesData::Wheeled(self.wheel_wes(&wes)?))
                        .map_err(wrap)?,
                }
            }
            other => {
                return Err(ScenarioError::OutOfRange {
                    path: table.path_of("kind"),
                    value: format!("{other:?}"),
                    allowed: format!(
                        "\"track\" or \"wheeled\"{}",
                        suggestion(other, &["track", "wheeled"])
                            .map_or_else(String::new, |s| format!("; did you mean {s:?}?"))
                    ),
                });
            }
        };
        let vehicle = match self.number(table, schema::INTERNAL_RESISTANCE, 0.0)? {
            Some(f) => vehicle.with_internal_resistance(f).map_err(wrap)?,
            None => vehicle,
        };
        let length = vehicle.footprint().length;
        let shown = |v: f64| Dimension::Length.from_internal(v, self.units);
        let beyond = |path: String, x: f64, whose: &str| ScenarioError::OutOfRange {
            path,
            value: number_text(shown(x)),
            allowed: format!(
                "[0, {}] {} (the contact length l{whose})",
                shown(length),
                Dimension::Length.unit(self.units)
            ),
        };
        let vehicle = match self.number(table, schema::VEHICLE_X, 0.0)? {
            Some(x) if x > length => return Err(beyond(table.path_of("x"), x, "")),
            Some(x) => vehicle.with_x(x).map_err(wrap)?,
            None => vehicle,
        };
        if vehicle.x().is_none() && vehicle.kind() == bekker_vehicle::Kind::Track {
            match operating_x {
                None => {
                    return Err(ScenarioError::Missing {
                        path: "operating.x".to_owned(),
                        expected: format!(
                            "a number in {} {}: the distance behind the front of the track at which the tractive force is read (track {} has no x of its own)",
                            OperatingInput::X.allowed(),
                            Dimension::Length.unit(self.units),
                            table.path
                        ),
                    });
                }
                Some(x) if x > length => {
                    return Err(beyond(
                        "operating.x".to_owned(),
                        x,
                        &format!(" of {}", table.path),
                    ));
                }
                Some(_) => {}
            }
        }
        Ok(vehicle)
    }

    fn transmission(&self, table: &Table) -> Result<Transmission> {
        match table.string("transmission")? {
            Some("automatic") => Ok(Transmission::Automatic),
            Some("manual") => Ok(Transmission::Manual),
            Some(other) => Err(ScenarioError::OutOfRange {
                path: table.path_of("transmission"),
                value: format!("{other:?}"),
                allowed: "\"automatic\" or \"manual\"".to_owned(),
            }),
            None => Err(ScenarioError::Missing {
                path: table.path_of("transmission"),
                expected: "\"automatic\" or \"manual\"".to_owned(),
            }),
        }
    }

    fn track_wes(&self, table: &Table) -> Result<TrackWes> {
        table.check_keys(
            &schema::keys(Section::Wes, Kinds::Track),
            &[("radius", "shoe_area (radius is for wheels)")],
        )?;
        let bogies = table
            .integer("bogies", 0)?
            .ok_or_else(|| ScenarioError::Missing {
                path: table.path_of("bogies"),
                expected: "a whole number >= 0 (bogies in contact with the ground)".to_owned(),
            })?;
        TrackWes::new(
            bogies,
            self.required(table, schema::SHOE_AREA, 0.0)?,
            self.required(table, schema::CLEARANCE, 0.0)?,
            self.required(table, schema::HORSEPOWER, 0.0)?,
            self.transmission(table)?,
        )
        .map_err(|e| vehicle_error(table, e))
    }

    fn wheel_wes(&self, table: &Table) -> Result<WheelWes> {
        table.check_keys(
            &schema::keys(Section::Wes, Kinds::Wheeled),
            &[("bogies", "radius (bogies are for tracks)")],
        )?;
        let deflection = self.number(table, schema::DEFLECTION, 0.0)?;
        WheelWes::new(
            self.required(table, schema::RADIUS, 0.0)?,
            self.required(table, schema::CLEARANCE, 0.0)?,
            self.required(table, schema::HORSEPOWER, 0.0)?,
            self.transmission(table)?,
            table.boolean("chains")?.unwrap_or(false),
        )
        .and_then(|tyres| match deflection {
            Some(d) => tyres.with_deflection(d),
            None => Ok(tyres),
        })
        .map_err(|e| vehicle_error(table, e))
    }
}

/// A number as an error message shows it: as written for the usual magnitudes, in
/// scientific notation far from 1 (`1e-320`, not three hundred digits).
fn number_text(value: f64) -> String {
    if value != 0.0 && value.is_finite() && !(1e-5..1e15).contains(&value.abs()) {
        format!("{value:e}")
    } else {
        value.to_string()
    }
}

fn invalid(path: &str, error: impl std::fmt::Display) -> ScenarioError {
    ScenarioError::Invalid {
        path: path.to_owned(),
        message: error.to_string(),
    }
}

fn soil_error(table: &Table, error: SoilError) -> ScenarioError {
    match error {
        SoilError::OutOfRange { field, .. } => invalid(&table.path_of(field), error),
        other => invalid(&table.path, other),
    }
}

fn vehicle_error(table: &Table, error: VehicleError) -> ScenarioError {
    match error {
        VehicleError::OutOfRange { field, .. } => invalid(&table.path_of(field), error),
        other => invalid(&table.path, other),
    }
}

/// A table of the file, with its path.
struct Table<'a> {
    path: String,
    map: &'a Map<String, Value>,
}

impl<'a> Table<'a> {
    fn new(path: &str, value: &'a Value) -> Result<Table<'a>> {
        match value {
            Value::Object(map) => Ok(Table {
                path: path.to_owned(),
                map,
            }),
            other => Err(ScenarioError::Type {
                path: if path.is_empty() {
                    "(file)".to_owned()
                } else {
                    path.to_owned()
                },
                expected: "a table".to_owned(),
                found: type_name(other),
            }),
        }
    }

    fn path_of(&self, key: &str) -> String {
        if self.path.is_empty() {
            key.to_owned()
        } else {
            format!("{}.{key}", self.path)
        }
    }

    /// Fails on the first key not in `allowed`, suggesting a close one; `hints` map keys that
    /// belong elsewhere to advice.
    fn check_keys(&self, allowed: &[&str], hints: &[(&str, &str)]) -> Result<()> {
        for key in self.map.keys() {
            if allowed.contains(&key.as_str()) {
                continue;
            }
            let hint = if let Some((_, advice)) = hints.iter().find(|(k, _)| k == key) {
                format!("; use {advice}")
            } else if let Some(close) = suggestion(key, allowed) {
                format!("; did you mean {close}?")
            } else {
                format!("; the keys here are {}", allowed.join(", "))
            };
            // A key is echoed whole up to 60 characters, then shortened with its length.
            let shown = if key.chars().count() > 60 {
                let start: String = key.chars().take(40).collect();
                format!("{start}… ({} characters)", key.chars().count())
            } else {
                key.clone()
            };
            return Err(ScenarioError::UnknownKey {
                path: self.path_of(&shown),
                hint,
            });
        }
        Ok(())
    }

    fn get(&self, key: &str) -> Option<&'a Value> {
        self.map.get(key)
    }

    /// One of the named `options` for the string at `key`, `None` when it is absent; another
    /// string is out of range, with the options described by `allowed`.
    fn choice<T: Copy>(
        &self,
        key: &str,
        options: &[(&str, T)],
        allowed: &str,
    ) -> Result<Option<T>> {
        let Some(given) = self.string(key)? else {
            return Ok(None);
        };
        match options.iter().find(|(name, _)| *name == given) {
            Some(&(_, value)) => Ok(Some(value)),
            None => Err(ScenarioError::OutOfRange {
                path: self.path_of(key),
                value: format!("{given:?}"),
                allowed: allowed.to_owned(),
            }),
        }
    }

    fn type_error(&self, key: &str, expected: &str, found: &Value) -> ScenarioError {
        ScenarioError::Type {
            path: self.path_of(key),
            expected: expected.to_owned(),
            found: type_name(found),
        }
    }

    fn number(&self, key: &str) -> Result<Option<f64>> {
        match self.get(key) {
            None => Ok(None),
            Some(Value::Number(n)) => Ok(n.as_f64()),
            // Non-finite TOML floats (nan, inf) arrive as strings tagged by `toml_to_json`.
            Some(other) => Err(self.type_error(key, "a number", other)),
        }
    }

    fn integer(&self, key: &str, min: u32) -> Result<Option<u32>> {
        let Some(value) = self.number(key)? else {
            return Ok(None);
        };
        if value.fract() == 0.0 && value >= f64::from(min) && value <= f64::from(u32::MAX) {
            Ok(Some(value as u32))
        } else {
            Err(ScenarioError::OutOfRange {
                path: self.path_of(key),
                value: number_text(value),
                allowed: format!("a whole number >= {min}"),
            })
        }
    }

    fn string(&self, key: &str) -> Result<Option<&'a str>> {
        match self.get(key) {
            None => Ok(None),
            Some(Value::String(s)) => Ok(Some(s)),
            Some(other) => Err(self.type_error(key, "a string", other)),
        }
    }

    fn boolean(&self, key: &str) -> Result<Option<bool>> {
        match self.get(key) {
            None => Ok(None),
            Some(Value::Bool(b)) => Ok(Some(*b)),
            Some(other) => Err(self.type_error(key, "true or false", other)),
        }
    }

    fn optional_table(&self, key: &str) -> Result<Option<Table<'a>>> {
        self.get(key)
            .map(|value| Table::new(&self.path_of(key), value))
            .transpose()
    }

    fn required_table(&self, key: &str) -> Result<Table<'a>> {
        self.optional_table(key)?
            .ok_or_else(|| ScenarioError::Missing {
                path: self.path_of(key),
                expected: format!("a [{key}] table"),
            })
    }

    fn required_array(&self, key: &str) -> Result<&'a Vec<Value>> {
        match self.get(key) {
            None => Err(ScenarioError::Missing {
                path: self.path_of(key),
                expected: format!("one or more [[{key}]] tables"),
            }),
            Some(Value::Array(items)) => Ok(items),
            Some(other) => {
                Err(self.type_error(key, &format!("an array of [[{key}]] tables"), other))
            }
        }
    }
}

fn type_name(value: &Value) -> &'static str {
    match value {
        Value::Null => "null",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "an array",
        Value::Object(_) => "a table",
    }
}

/// Converts a TOML value to the JSON tree both formats are read from.
fn toml_to_json(value: toml::Value, path: &str) -> Result<Value> {
    Ok(match value {
        toml::Value::String(s) => Value::String(s),
        toml::Value::Integer(i) => Value::from(i),
        toml::Value::Float(f) => match serde_json::Number::from_f64(f) {
            Some(n) => Value::Number(n),
            None => {
                return Err(ScenarioError::OutOfRange {
                    path: path.to_owned(),
                    value: f.to_string(),
                    allowed: "a finite number".to_owned(),
                });
            }
        },
        toml::Value::Boolean(b) => Value::Bool(b),
        toml::Value::Datetime(_) => {
            return Err(ScenarioError::Type {
                path: path.to_owned(),
                expected: "a number, string, boolean or table".to_owned(),
                found: "a date-time",
            });
        }
        toml::Value::Array(items) => Value::Array(
            items
                .into_iter()
                .enumerate()
                .map(|(i, item)| toml_to_json(item, &format!("{path}[{i}]")))
                .collect::<Result<_>>()?,
        ),
        toml::Value::Table(table) => Value::Object(
            table
                .into_iter()
                .map(|(key, item)| {
                    let child = if path.is_empty() {
                        key.clone()
                    } else {
                        format!("{path}.{key}")
                    };
                    Ok((key, toml_to_json(item, &child)?))
                })
                .collect::<Result<_>>()?,
        ),
    })
}

/// The items seen so far, to tell whether the next one is new: one hash an item, so that a
/// scenario's vehicle names are checked in time linear in their number (a check against each
/// earlier name, as the reader once made, is quadratic: 6,000 vehicles cost 18 million
/// comparisons).
struct Unique<T>(std::collections::HashSet<T>);

impl<T: std::hash::Hash + Eq> Unique<T> {
    fn with_capacity(capacity: usize) -> Unique<T> {
        Unique(std::collections::HashSet::with_capacity(capacity))
    }

    /// Whether `item` is none of the earlier ones; it is one of them from now on.
    fn fresh(&mut self, item: T) -> bool {
        self.0.insert(item)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Checking n distinct names hashes each once and compares few: counted on a key that
    /// counts its hashes and comparisons, 6,000 names take 6,000 hashes and under 6,000
    /// comparisons (a check against every earlier name would take 18 million), and a repeat
    /// is found.
    #[test]
    fn checking_names_is_linear_in_their_number() {
        use std::cell::Cell;
        use std::hash::{Hash, Hasher};
        thread_local! {
            static HASHES: Cell<usize> = const { Cell::new(0) };
            static COMPARISONS: Cell<usize> = const { Cell::new(0) };
        }
        #[derive(Debug)]
        struct Counted(String);
        impl Hash for Counted {
            fn hash<H: Hasher>(&self, state: &mut H) {
                HASHES.with(|h| h.set(h.get() + 1));
                self.0.hash(state);
            }
        }
        impl PartialEq for Counted {
            fn eq(&self, other: &Counted) -> bool {
                COMPARISONS.with(|c| c.set(c.get() + 1));
                self.0 == other.0
            }
        }
        impl Eq for Counted {}
        let n = 6000;
        let mut seen = Unique::with_capacity(n);
        assert!((0..n).all(|i| seen.fresh(Counted(format!("v{i}")))));
        assert_eq!(HASHES.with(Cell::get), n);
        assert!(
            COMPARISONS.with(Cell::get) < n,
            "{}",
            COMPARISONS.with(Cell::get)
        );
        assert!(!seen.fresh(Counted("v17".to_owned())));
    }

    /// examples/every-key.toml uses every key of every table, so that a key added to the
    /// parser without a place in it fails here; and it is a valid scenario.
    #[test]
    fn the_every_key_example_has_every_key() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../examples/every-key.toml");
        let text = std::fs::read_to_string(path).unwrap();
        let root: toml::Table = text.parse().unwrap();
        let keys = |table: &toml::Table, expected: &[&str], what: &str| {
            for key in expected {
                assert!(table.contains_key(*key), "{what} lacks {key}");
            }
        };
        keys(&root, &schema::keys(Section::Root, Kinds::Both), "the file");
        keys(
            root["soil"].as_table().unwrap(),
            &schema::keys(Section::Soil, Kinds::Both),
            "[soil]",
        );
        keys(
            root["operating"].as_table().unwrap(),
            &schema::keys(Section::Operating, Kinds::Both),
            "[operating]",
        );
        let vehicles = root["vehicle"].as_array().unwrap();
        let of_kind = |kind: &str| {
            vehicles
                .iter()
                .map(|v| v.as_table().unwrap())
                .find(|v| v["kind"].as_str() == Some(kind))
                .unwrap()
        };
        let (track, wheeled) = (of_kind("track"), of_kind("wheeled"));
        keys(
            track,
            &schema::keys(Section::Vehicle, Kinds::Track),
            "the track",
        );
        keys(
            wheeled,
            &schema::keys(Section::Vehicle, Kinds::Wheeled),
            "the wheeled vehicle",
        );
        keys(
            track["wes"].as_table().unwrap(),
            &schema::keys(Section::Wes, Kinds::Track),
            "the track's wes",
        );
        keys(
            wheeled["wes"].as_table().unwrap(),
            &schema::keys(Section::Wes, Kinds::Wheeled),
            "the wheeled vehicle's wes",
        );
        let scenario = parse_scenario(&text, FileFormat::Toml).unwrap();
        bekker_report::evaluate(&scenario).unwrap();
    }
}
