//! Scenario files: TOML or JSON text in imperial or SI units, read into a [`Scenario`].
//!
//! The file names its unit system once (`units = "imperial" | "si"`); every number is
//! checked in the file's own units, so that an error names the field by its path in the file
//! (`vehicle[1].width`), the value as written and the allowed range in the file's units, and
//! is then converted to the internal system. Unknown keys are errors, with a suggestion when a
//! known key is close.
//!
//! Reading is two steps: serde reads the file's tree into the typed tables that
//! [`schema`]'s one declaration generates, through the tree's own `Deserializer`
//! ([`de`]: keys and types checked, each error with its path); then [`read`] and
//! [`uncertainty`] read the typed tables into the model's validated types.

use bekker_shear::ShearInput;
use bekker_soil::SoilInput;
use bekker_vehicle::{Vehicle, VehicleInput, WesData};
use serde_json::{Map, Value};
use thiserror::Error;

use bekker_report::Uncertainty;
use bekker_report::suggestion;
use bekker_report::{
    Dimension, ModulusUnit, Operating, OperatingInput, Scenario, UnitSystem, VciConvention,
};

mod convert;
mod de;
mod read;
mod schema;
mod uncertainty;

use read::{Reader, valid_name};
use schema::FileTable;
pub use schema::scenario_schema;
#[cfg(test)]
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
    let tree = read_tree(text, format)?;
    let file: FileTable = de::from_tree(&tree)?;
    let units = read::unit_system(file.units.as_deref())?;
    let reader = Reader { units };
    let mut notes = Vec::new();
    let missing = |key: &str| ScenarioError::Missing {
        path: key.to_owned(),
        expected: format!("a [{key}] table"),
    };
    let soil = reader.soil(
        file.soil.as_ref().ok_or_else(|| missing("soil"))?,
        &mut notes,
    )?;
    let operating_table = file
        .operating
        .as_ref()
        .ok_or_else(|| missing("operating"))?;
    let (slip, operating_x, extras) = reader.operating(operating_table)?;
    let vehicles = reader.vehicles(file.vehicle.as_ref(), operating_x)?;
    let operating = match operating_x {
        Some(x) => Operating::new(slip, x),
        None => Operating::without_x(slip),
    }
    .and_then(|o| o.with_slope(extras.slope_deg))
    .map_err(|e| read::invalid("operating", e))?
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
    let uncertainty = match &file.uncertainty {
        Some(table) => uncertainty::read_uncertainty(table)?,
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

/// A number as an error message shows it: as written for the usual magnitudes, in
/// scientific notation far from 1 (`1e-320`, not three hundred digits).
fn number_text(value: f64) -> String {
    if value != 0.0 && value.is_finite() && !(1e-5..1e15).contains(&value.abs()) {
        format!("{value:e}")
    } else {
        value.to_string()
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
