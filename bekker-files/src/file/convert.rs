//! A scenario file's tree between unit systems and syntaxes, for a front end that edits
//! scenarios (the calculator page): its numbers converted from one unit system to the other,
//! a catalogue soil's values written out, and the tree as TOML text.
//!
//! The conversions are those of [`Dimension`] and
//! [`ModulusUnit`](bekker_report::ModulusUnit), the same that read a file; which key has
//! which unit is stated once per table below, and a test reads every example in both
//! systems to prove the table right (`tests/scenario_files.rs`).

use bekker_soil::{CatalogueEntry, PAPER_K1, PAPER_K2};
use serde_json::{Map, Value};

use super::de::type_name;
use super::schema::{self, Section, unit_label};
use super::{FileFormat, ScenarioError, Unit};
use bekker_report::inputs::{Quantity, SweepPath};
use bekker_report::{Dimension, UnitSystem};

type Result<T> = std::result::Result<T, ScenarioError>;

/// How far a converted number may lie from the exact conversion, relative: a converted number
/// is the shortest decimal that close, so that converting it back returns the number as it
/// was written (2 psi is 13789.5145863 Pa, which is 2 psi again), while no measured input
/// comes near this precision.
pub const CONVERSION_TOLERANCE: f64 = 5e-12;

/// The unit of every number key of a scenario file in `system`, by table: `{"soil":
/// {"cohesion": "psi", "kc": "lb/in^(n+1)", …}, "operating": {…}, "vehicle": {…}, "wes":
/// {…}}`, `-` for a pure number, for a front end to label its fields.
///
/// ```
/// use bekker_files::field_units;
/// use bekker_report::UnitSystem;
/// let units = field_units(UnitSystem::Si);
/// assert_eq!(units["vehicle"]["weight"], "N");
/// assert_eq!(units["soil"]["kphi"], "N/m^(n+2)");
/// ```
pub fn field_units(system: UnitSystem) -> Value {
    let table = |section: Section| {
        Value::Object(
            schema::units(section)
                .into_iter()
                .map(|(key, unit)| (key.to_owned(), Value::from(unit_label(unit, system))))
                .collect(),
        )
    };
    let mut out = Map::new();
    out.insert("soil".to_owned(), table(Section::Soil));
    out.insert("operating".to_owned(), table(Section::Operating));
    out.insert("vehicle".to_owned(), table(Section::Vehicle));
    out.insert("wes".to_owned(), table(Section::Wes));
    Value::Object(out)
}

/// The unit of an `[uncertainty]` entry's sd, low, mode and high: its input's.
fn path_unit(path: &SweepPath) -> Unit {
    match path.quantity() {
        Quantity::Of(dimension) => Unit::Of(dimension),
        Quantity::Modulus(modulus) => Unit::Modulus(modulus),
    }
}

/// Reads the tree of a scenario file (TOML or JSON) without checking its keys or values: a
/// front end that edits scenarios reads an uploaded file with it. Only the syntax is checked
/// and that the file is a table.
///
/// ```
/// use bekker_files::{FileFormat, scenario_tree};
/// let tree = scenario_tree("units = \"si\"\n[soil]\nn = 0.9\n", FileFormat::Toml)?;
/// assert_eq!(tree["soil"]["n"], 0.9);
/// # Ok::<(), bekker_files::ScenarioError>(())
/// ```
pub fn scenario_tree(text: &str, format: FileFormat) -> Result<Value> {
    let tree = super::read_tree(text, format)?;
    Table::new("", &tree)?;
    Ok(tree)
}

/// The scenario `tree` (a scenario file's tree, as [`scenario_tree`] reads it) in the unit
/// system `to`: every number with a unit converted, each to the shortest decimal within
/// [`CONVERSION_TOLERANCE`] of the exact value, and `units` set to `to`. With `expand_catalogue`, a `[soil]` that names a
/// catalogue entry also gets the entry's values (and the paper's K1 and K2) for the keys it
/// does not give, so that every field can be shown; the report is the same.
///
/// Keys the tree should not have and values of the wrong type are left as they are: reading
/// the result reports them. kc and kφ need the soil's n (given, or the catalogue entry's); an
/// uncertain kc or kφ is converted at the scenario's n.
///
/// ```
/// use bekker_files::{FileFormat, convert_scenario, scenario_tree};
/// use bekker_report::UnitSystem;
/// let text = "units = \"imperial\"\n[soil]\nn = 1\nkphi = 3\n[operating]\nslip = 0.2\nx = 10\n";
/// let tree = scenario_tree(text, FileFormat::Toml)?;
/// let si = convert_scenario(&tree, UnitSystem::Si, false)?;
/// assert_eq!(si["operating"]["x"], 0.254);
/// // 3 lb/in^3 = 3 x 4.4482216152605 N / (0.0254 m)^3 = 814341.4125789 N/m^3, the shortest
/// // decimal within 5e-12 of it: 814341.41258.
/// assert_eq!(si["soil"]["kphi"], 814341.41258);
/// let back = convert_scenario(&si, UnitSystem::Imperial, false)?;
/// assert_eq!(back, tree);
/// # Ok::<(), bekker_files::ScenarioError>(())
/// ```
pub fn convert_scenario(tree: &Value, to: UnitSystem, expand_catalogue: bool) -> Result<Value> {
    let root = Table::new("", tree)?;
    let from = super::read::unit_system(root.string("units")?)?;
    let mut out = root.map.clone();
    out.insert("units".to_owned(), Value::from(to.as_str()));
    let soil = root.optional_table("soil")?;
    let entry = match &soil {
        Some(soil) => catalogue_entry(soil)?,
        None => None,
    };
    // The soil's n, which kc and kφ are converted with.
    let n = match &soil {
        Some(soil) => soil.number("n")?.or(entry.map(|e| e.n)),
        None => None,
    };
    let converter = Converter { from, to, n };
    if let Some(soil) = &soil {
        let mut map = converter.table(soil.map, "soil", &schema::units(Section::Soil))?;
        if expand_catalogue && let Some(entry) = entry {
            converter.expand(&mut map, entry);
        }
        out.insert("soil".to_owned(), Value::Object(map));
    }
    if let Some(operating) = root.optional_table("operating")? {
        let units = schema::units(Section::Operating);
        let map = converter.table(operating.map, "operating", &units)?;
        out.insert("operating".to_owned(), Value::Object(map));
    }
    if let Some(Value::Array(vehicles)) = root.map.get("vehicle") {
        out.insert("vehicle".to_owned(), converter.vehicles(vehicles)?);
    }
    if let Some(Value::Object(uncertainty)) = root.map.get("uncertainty") {
        out.insert(
            "uncertainty".to_owned(),
            converter.uncertainty(uncertainty)?,
        );
    }
    Ok(Value::Object(out))
}

/// The catalogue soil the `[soil]` table names, if it names one.
fn catalogue_entry(soil: &Table<'_>) -> Result<Option<&'static CatalogueEntry>> {
    let Some(name) = soil.string("catalogue")? else {
        return Ok(None);
    };
    let entry = CatalogueEntry::find(name).ok_or_else(|| ScenarioError::OutOfRange {
        path: soil.path_of("catalogue"),
        value: format!("{name:?}"),
        allowed: "a soil of the catalogue (bdtm soils lists them)".to_owned(),
    })?;
    Ok(Some(entry))
}

/// The conversion of a scenario's numbers from one unit system to another, kc and kφ with
/// the soil's n (None where the scenario gives none).
struct Converter {
    from: UnitSystem,
    to: UnitSystem,
    n: Option<f64>,
}

impl Converter {
    /// `value` of `unit` (at `path`, for the error) in the other system, rounded to the
    /// shortest decimal within 5e-12 of it.
    fn value(&self, value: f64, unit: Unit, path: &str) -> Result<f64> {
        let (from, to) = (self.from, self.to);
        let converted = match unit {
            Unit::Of(d) => d.from_internal(d.to_internal(value, from), to),
            Unit::Modulus(m) => {
                let n = self.n.ok_or_else(|| ScenarioError::Missing {
                    path: "soil.n".to_owned(),
                    expected: format!(
                        "a number: {path} is converted between unit systems with the soil's n"
                    ),
                })?;
                m.from_internal(m.to_internal(value, n, from), n, to)
            }
        };
        Ok(rounded(converted))
    }

    /// The table `map` (at `path`) with each number of a key of `units` converted.
    fn table(
        &self,
        map: &Map<String, Value>,
        path: &str,
        units: &[(&str, Unit)],
    ) -> Result<Map<String, Value>> {
        let mut map = map.clone();
        for (key, unit) in units {
            if let Some(Value::Number(number)) = map.get(*key)
                && let Some(value) = number.as_f64()
                && !matches!(unit, Unit::Of(Dimension::Ratio))
            {
                let converted = self.value(value, *unit, &format!("{path}.{key}"))?;
                map.insert((*key).to_owned(), number_value(converted));
            }
        }
        Ok(map)
    }

    /// The catalogue soil's values that the `[soil]` table `map` leaves out, written into it
    /// in the target system.
    fn expand(&self, map: &mut Map<String, Value>, entry: &CatalogueEntry) {
        let base = entry.params();
        let internal = [
            ("cohesion", Some(base.cohesion)),
            ("friction_angle_deg", Some(base.friction_angle_deg)),
            ("n", Some(base.n)),
            ("kc", Some(base.kc)),
            ("kphi", Some(base.kphi)),
            ("k1", Some(PAPER_K1)),
            ("k2", Some(PAPER_K2)),
            ("shear_modulus_k", base.shear_modulus_k),
        ];
        let soil_units = schema::units(Section::Soil);
        for (key, value) in internal {
            let Some(value) = value else { continue };
            if map.contains_key(key) {
                continue;
            }
            let unit = soil_units
                .iter()
                .find(|(k, _)| *k == key)
                .map_or(Unit::Of(Dimension::Ratio), |(_, unit)| *unit);
            let shown = match unit {
                Unit::Of(d) => d.from_internal(value, self.to),
                Unit::Modulus(m) => m.from_internal(value, self.n.unwrap_or(base.n), self.to),
            };
            map.insert(key.to_owned(), number_value(rounded(shown)));
        }
    }

    /// The `[[vehicle]]` list with each vehicle's numbers (and its `wes` table's) converted.
    fn vehicles(&self, vehicles: &[Value]) -> Result<Value> {
        let mut list = Vec::with_capacity(vehicles.len());
        for (i, vehicle) in vehicles.iter().enumerate() {
            let Value::Object(map) = vehicle else {
                list.push(vehicle.clone());
                continue;
            };
            let path = format!("vehicle[{i}]");
            let mut converted = self.table(map, &path, &schema::units(Section::Vehicle))?;
            if let Some(Value::Object(wes)) = map.get("wes") {
                let units = schema::units(Section::Wes);
                let wes = self.table(wes, &format!("{path}.wes"), &units)?;
                converted.insert("wes".to_owned(), Value::Object(wes));
            }
            list.push(Value::Object(converted));
        }
        Ok(Value::Array(list))
    }

    /// The `[uncertainty]` table with each entry's sd, low, mode and high converted in its
    /// input's unit.
    fn uncertainty(&self, uncertainty: &Map<String, Value>) -> Result<Value> {
        let mut converted = uncertainty.clone();
        for (key, entry) in uncertainty {
            let (Ok(path), Value::Object(entry)) = (SweepPath::parse(key), entry) else {
                continue;
            };
            let unit = path_unit(&path);
            let mut entry = entry.clone();
            for name in ["sd", "low", "mode", "high"] {
                if let Some(Value::Number(number)) = entry.get(name)
                    && let Some(value) = number.as_f64()
                {
                    let path = format!("uncertainty.\"{key}\".{name}");
                    // A spread converts as a difference: without an offset, which no unit
                    // here has.
                    let converted = self.value(value, unit, &path)?;
                    entry.insert(name.to_owned(), number_value(converted));
                }
            }
            converted.insert(key.clone(), Value::Object(entry));
        }
        Ok(Value::Object(converted))
    }
}

/// The scenario `tree` as the text of a TOML scenario file: `units` first, then `[soil]`,
/// `[operating]`, each `[[vehicle]]` and `[uncertainty]`; whole numbers are written without a
/// fraction (`count = 2`), so that reading the text back gives the same tree.
///
/// Each number of a known key is followed by a comment naming its unit in the file's system
/// (`width = 0.1  # m`), as a scenario written by hand would be.
///
/// ```
/// use bekker_files::{FileFormat, scenario_toml, scenario_tree};
/// let text = "units = \"si\"\n\n[soil]\nn = 1.1\ncohesion = 800\n\n[[vehicle]]\nname = \"a\"\ncount = 2\nwidth = 0.1\n";
/// let tree = scenario_tree(text, FileFormat::Toml)?;
/// let written = scenario_toml(&tree)?;
/// assert!(written.starts_with("units = \"si\"  # m, N, Pa, deg\n"));
/// assert!(written.contains("\ncohesion = 800  # Pa\n") && written.contains("\nwidth = 0.1  # m\n"));
/// assert!(written.contains("\nn = 1.1\n") && written.contains("\ncount = 2\n"));
/// assert_eq!(scenario_tree(&written, FileFormat::Toml)?, tree);
/// # Ok::<(), bekker_files::ScenarioError>(())
/// ```
pub fn scenario_toml(tree: &Value) -> Result<String> {
    let root = Table::new("", tree)?;
    let value = json_to_toml(&Value::Object(root.map.clone()), "")?;
    let text = toml::to_string(&value).map_err(|e| ScenarioError::Invalid {
        path: "(file)".to_owned(),
        message: format!("cannot be written as TOML: {e}"),
    })?;
    let system = match tree.get("units").and_then(Value::as_str) {
        Some("si") => UnitSystem::Si,
        _ => UnitSystem::Imperial,
    };
    Ok(with_unit_comments(&text, system))
}

/// The table an item holds, if it is one (a `[table]` or an inline one).
fn table_like(item: Option<&mut toml_edit::Item>) -> Option<&mut dyn toml_edit::TableLike> {
    item.and_then(toml_edit::Item::as_table_like_mut)
}

/// `text` (TOML that `toml` wrote) with a comment after each number of a known key naming
/// its unit in `system`, and the unit system's units after `units`. Dimensionless keys get
/// none. The comments are trailing decor of toml_edit's document, so the values, and the
/// tree read back, are untouched.
fn with_unit_comments(text: &str, system: UnitSystem) -> String {
    let Ok(mut document) = text.parse::<toml_edit::DocumentMut>() else {
        return text.to_owned();
    };
    if let Some(units) = document
        .get_mut("units")
        .and_then(toml_edit::Item::as_value_mut)
    {
        let all = match system {
            UnitSystem::Imperial => "in, lb, psi, deg",
            UnitSystem::Si => "m, N, Pa, deg",
        };
        units.decor_mut().set_suffix(format!("  # {all}"));
    }
    let annotate = |table: Option<&mut dyn toml_edit::TableLike>, units: &[(&str, Unit)]| {
        let Some(table) = table else { return };
        for (key, unit) in units {
            let value = table.get_mut(key).and_then(toml_edit::Item::as_value_mut);
            if let Some(value) = value.filter(|v| v.is_integer() || v.is_float())
                && !matches!(unit, Unit::Of(Dimension::Ratio))
            {
                value
                    .decor_mut()
                    .set_suffix(format!("  # {}", unit.label(system)));
            }
        }
    };
    annotate(
        table_like(document.get_mut("soil")),
        &schema::units(Section::Soil),
    );
    annotate(
        table_like(document.get_mut("operating")),
        &schema::units(Section::Operating),
    );
    if let Some(vehicles) = document
        .get_mut("vehicle")
        .and_then(toml_edit::Item::as_array_of_tables_mut)
    {
        for vehicle in vehicles.iter_mut() {
            annotate(
                table_like(vehicle.get_mut("wes")),
                &schema::units(Section::Wes),
            );
            annotate(Some(vehicle), &schema::units(Section::Vehicle));
        }
    }
    document.to_string()
}

/// A JSON value as TOML: integers stay integers, `null` (which TOML lacks) is an error.
fn json_to_toml(value: &Value, path: &str) -> Result<toml::Value> {
    Ok(match value {
        Value::Null => {
            return Err(ScenarioError::Type {
                path: if path.is_empty() {
                    "(file)".to_owned()
                } else {
                    path.to_owned()
                },
                expected: "a number, string, boolean, array or table".to_owned(),
                found: "null",
            });
        }
        Value::Bool(b) => toml::Value::Boolean(*b),
        Value::Number(n) => match (n.as_i64(), n.as_f64()) {
            (Some(i), _) => toml::Value::Integer(i),
            (None, Some(f)) => toml::Value::Float(f),
            (None, None) => toml::Value::Float(f64::NAN),
        },
        Value::String(s) => toml::Value::String(s.clone()),
        Value::Array(items) => toml::Value::Array(
            items
                .iter()
                .enumerate()
                .map(|(i, item)| json_to_toml(item, &format!("{path}[{i}]")))
                .collect::<Result<_>>()?,
        ),
        Value::Object(map) => {
            let mut table = toml::Table::new();
            for (key, item) in map {
                let child = if path.is_empty() {
                    key.clone()
                } else {
                    format!("{path}.{key}")
                };
                table.insert(key.clone(), json_to_toml(item, &child)?);
            }
            toml::Value::Table(table)
        }
    })
}

/// The shortest decimal within [`CONVERSION_TOLERANCE`] of `value`, relative.
fn rounded(value: f64) -> f64 {
    if !value.is_finite() || value == 0.0 {
        return value;
    }
    for digits in 1..17 {
        let candidate: f64 = format!("{value:.prec$e}", prec = digits - 1)
            .parse()
            .unwrap_or(value);
        if (candidate - value).abs() <= CONVERSION_TOLERANCE * value.abs() {
            return candidate;
        }
    }
    value
}

/// A number as the tree holds it: a whole number as an integer (as a file writes `x = 9`).
fn number_value(value: f64) -> Value {
    if value.fract() == 0.0 && value.abs() < 9.0e15 {
        Value::from(value as i64)
    } else {
        serde_json::Number::from_f64(value).map_or(Value::Null, Value::Number)
    }
}

/// A table of the file's tree, with its path: the converter reads the tree as it is, keys and
/// types unchecked but for the values it converts.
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

    fn get(&self, key: &str) -> Option<&'a Value> {
        self.map.get(key)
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

    fn string(&self, key: &str) -> Result<Option<&'a str>> {
        match self.get(key) {
            None => Ok(None),
            Some(Value::String(s)) => Ok(Some(s)),
            Some(other) => Err(self.type_error(key, "a string", other)),
        }
    }

    fn optional_table(&self, key: &str) -> Result<Option<Table<'a>>> {
        self.get(key)
            .map(|value| Table::new(&self.path_of(key), value))
            .transpose()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// TOML's round trip keeps a tree's integers and floats apart.
    #[test]
    fn toml_text_reads_back_as_the_same_tree() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../examples/every-key.toml");
        let text = std::fs::read_to_string(path).unwrap();
        let tree = scenario_tree(&text, FileFormat::Toml).unwrap();
        let written = scenario_toml(&tree).unwrap();
        assert_eq!(scenario_tree(&written, FileFormat::Toml).unwrap(), tree);
    }

    /// Rounding removes the last bits of a product and keeps a short number.
    #[test]
    fn rounding_keeps_what_was_written() {
        assert_eq!(rounded(0.1 + 0.2), 0.3);
        // 2 psi = 2 x 6894.757293168 Pa = 13789.514586336 Pa, shortest within 5e-12:
        // 13789.5145863 (3.6e-8 away, the tolerance is 6.9e-8).
        assert_eq!(rounded(2.0 * 6894.757293168), 13789.5145863);
        assert_eq!(rounded(3.0), 3.0);
        assert_eq!(rounded(-2.5e-7), -2.5e-7);
        assert_eq!(number_value(2.0), Value::from(2));
    }
}
