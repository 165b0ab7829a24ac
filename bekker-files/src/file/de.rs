//! A serde `Deserializer` over a scenario file's tree (the `serde_json::Value` that both TOML
//! and JSON are read into), so that the typed tables of `schema` are read by
//! serde's derived code while every message keeps the reader's wording.
//!
//! The adapter's error type is the crate's own ([`DeError`]): serde's derived code reports an
//! unknown field, a wrong type or a refused value by calling its methods with their
//! arguments (`unknown_field(field, expected)`, `invalid_type(unexpected, expected)`), never
//! as text, so that "did you mean weight?" and "expected a number, found a string" are made
//! from the arguments. Each node of the tree knows its path, and an error that serde's code
//! makes without one is given the path of the nearest node it passes through, so no
//! separate path tracker (such as `serde_path_to_error`) is needed, and the path names a
//! vehicle as the messages do (`vehicle[0] ("tracked").weigth`), which a generic tracker
//! cannot.
//!
//! A table's entries are handed to serde in the order the reader checks them: first the keys
//! the table does not have for its vehicle kind, in the file's order (so the first of them is
//! the one refused, as a file lists them), then the table's fields in their declared order.

use std::fmt;

use serde::de::{self, DeserializeSeed, Expected, IntoDeserializer, Unexpected, Visitor};
use serde_json::Value;

use super::schema::{self, Kinds, Section};
use super::{ScenarioError, named_path, suggestion};

/// An error of reading the typed tables: finished (with its path) or, when serde's derived
/// code made it, waiting for the path of the node it passes through.
#[derive(Debug)]
pub(crate) enum DeError {
    /// A finished error.
    Done(ScenarioError),
    /// A key that the table's type does not have, with the keys it has.
    UnknownField {
        /// The key as written.
        field: String,
        /// The type's keys, in their declared order.
        expected: &'static [&'static str],
    },
    /// A value of the wrong type.
    Type {
        /// What should be there.
        expected: String,
        /// What is there.
        found: &'static str,
    },
    /// Anything else a type refused, with its message.
    Other(String),
}

impl DeError {
    /// The error as the reader reports it, with `path` where it has none of its own.
    fn at(self, path: &str) -> DeError {
        DeError::Done(self.finish_at(path))
    }

    /// The finished error, with `path` where it has none of its own.
    fn finish_at(self, path: &str) -> ScenarioError {
        match self {
            DeError::Done(error) => error,
            DeError::UnknownField { field, expected } => unknown_key(path, &field, expected, &[]),
            DeError::Type { expected, found } => ScenarioError::Type {
                path: shown(path),
                expected,
                found,
            },
            DeError::Other(message) => ScenarioError::Invalid {
                path: shown(path),
                message,
            },
        }
    }
}

impl fmt::Display for DeError {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        match self {
            DeError::Done(error) => error.fmt(f),
            DeError::UnknownField { field, .. } => write!(f, "{field} is not a known key"),
            DeError::Type { expected, found } => write!(f, "expected {expected}, found {found}"),
            DeError::Other(message) => f.write_str(message),
        }
    }
}

impl std::error::Error for DeError {}

impl de::Error for DeError {
    fn custom<T: fmt::Display>(message: T) -> DeError {
        DeError::Other(message.to_string())
    }

    fn invalid_type(unexpected: Unexpected, expected: &dyn Expected) -> DeError {
        DeError::Type {
            expected: expected.to_string(),
            found: found_name(&unexpected),
        }
    }

    fn invalid_length(_: usize, expected: &dyn Expected) -> DeError {
        DeError::Type {
            expected: expected.to_string(),
            found: "an array",
        }
    }

    fn unknown_field(field: &str, expected: &'static [&'static str]) -> DeError {
        DeError::UnknownField {
            field: field.to_owned(),
            expected,
        }
    }
}

/// A path as a message shows it: the file's root is `(file)`.
fn shown(path: &str) -> String {
    if path.is_empty() {
        "(file)".to_owned()
    } else {
        path.to_owned()
    }
}

/// The type of a value serde names, in the reader's words.
fn found_name(unexpected: &Unexpected) -> &'static str {
    match unexpected {
        Unexpected::Bool(_) => "a boolean",
        Unexpected::Unsigned(_) | Unexpected::Signed(_) | Unexpected::Float(_) => "a number",
        Unexpected::Char(_) | Unexpected::Str(_) => "a string",
        Unexpected::Unit | Unexpected::Option => "null",
        Unexpected::Seq => "an array",
        Unexpected::Map => "a table",
        _ => "another value",
    }
}

/// The type of a value of the tree, in the reader's words.
pub(crate) fn type_name(value: &Value) -> &'static str {
    match value {
        Value::Null => "null",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "an array",
        Value::Object(_) => "a table",
    }
}

/// The refusal of `key` in the table at `path` whose keys are `allowed`: the closest of them
/// when one is close, the advice of `advice` when the key belongs elsewhere, else the list.
fn unknown_key(path: &str, key: &str, allowed: &[&str], advice: &[(&str, &str)]) -> ScenarioError {
    let hint = if let Some((_, advice)) = advice.iter().find(|(k, _)| *k == key) {
        format!("; use {advice}")
    } else if let Some(close) = suggestion(key, allowed) {
        format!("; did you mean {close}?")
    } else {
        format!("; the keys here are {}", allowed.join(", "))
    };
    // A key is echoed whole up to 60 characters, then shortened with its length.
    let shown_key = if key.chars().count() > 60 {
        let start: String = key.chars().take(40).collect();
        format!("{start}… ({} characters)", key.chars().count())
    } else {
        key.to_owned()
    };
    ScenarioError::UnknownKey {
        path: child(path, &shown_key),
        hint,
    }
}

/// The refusal of `key` in the table at `path`: a table of `section` has the keys the schema
/// gives its vehicle kind (and their advice), a table of another type its `fields`.
fn refused(
    path: &str,
    key: &str,
    section: Option<Section>,
    kinds: Kinds,
    fields: &[&str],
) -> DeError {
    let (allowed, advice) = match section {
        Some(section) => (schema::keys(section, kinds), schema::advice(section, kinds)),
        None => (fields.to_vec(), Vec::new()),
    };
    DeError::Done(unknown_key(path, key, &allowed, &advice))
}

/// The path of `key` in the table at `path`.
fn child(path: &str, key: &str) -> String {
    if path.is_empty() {
        key.to_owned()
    } else {
        format!("{path}.{key}")
    }
}

/// Whether an `[uncertainty]` key is a list of correlations: `correlation`, or
/// `correlation-NAME` for a list that `bdtm fit` wrote (so that the lists of several fits can
/// stand in one table).
pub(crate) fn is_correlation(key: &str) -> bool {
    key == "correlation" || key.starts_with("correlation-")
}

/// Reads the typed table `T` from the tree of a file.
pub(crate) fn from_tree<'de, T: de::Deserialize<'de>>(
    tree: &'de Value,
) -> Result<T, ScenarioError> {
    T::deserialize(Node {
        value: tree,
        path: String::new(),
        kinds: Kinds::Both,
    })
    .map_err(|e| e.finish_at(""))
}

/// A node of the tree with its path (as messages show it) and the vehicle kind whose keys
/// its tables hold.
struct Node<'de> {
    value: &'de Value,
    path: String,
    kinds: Kinds,
}

impl<'de> Node<'de> {
    fn type_error(&self, expected: &str) -> DeError {
        DeError::Done(ScenarioError::Type {
            path: shown(&self.path),
            expected: expected.to_owned(),
            found: type_name(self.value),
        })
    }

    /// A table's entries in the order the reader checks them (see the module's comment).
    fn struct_entries(
        &self,
        map: &'de serde_json::Map<String, Value>,
        fields: &'static [&'static str],
        section: Option<Section>,
    ) -> Result<Vec<(&'de str, &'de Value)>, DeError> {
        let allowed = match section {
            Some(section) => schema::keys(section, self.kinds),
            None => fields.to_vec(),
        };
        let mut entries: Vec<(&'de str, &'de Value)> = Vec::with_capacity(map.len());
        for (key, value) in map {
            if allowed.contains(&key.as_str()) {
                continue;
            }
            if fields.contains(&key.as_str()) {
                // A key of the type but of the other vehicle kind, which serde cannot tell.
                return Err(refused(&self.path, key, section, self.kinds, fields));
            }
            entries.push((key, value));
        }
        entries.extend(
            fields
                .iter()
                .filter_map(|field| map.get_key_value(*field))
                .map(|(key, value)| (key.as_str(), value)),
        );
        Ok(entries)
    }

    fn visit_number<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, DeError> {
        match self.value {
            Value::Number(n) => match (n.as_u64(), n.as_i64(), n.as_f64()) {
                (Some(u), _, _) => visitor.visit_u64(u),
                (None, Some(i), _) => visitor.visit_i64(i),
                (None, None, Some(f)) => visitor.visit_f64(f),
                (None, None, None) => Err(self.type_error("a number")),
            },
            _ => Err(self.type_error("a number")),
        }
        .map_err(|e: DeError| e.at(&self.path))
    }
}

/// The numbers' methods: each reads a number, whatever its type in Rust.
macro_rules! numbers {
    ($($method:ident)*) => {$(
        fn $method<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, DeError> {
            self.visit_number(visitor)
        }
    )*};
}

impl<'de> de::Deserializer<'de> for Node<'de> {
    type Error = DeError;

    fn deserialize_any<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, DeError> {
        let path = self.path.clone();
        match self.value {
            Value::Null => visitor.visit_unit(),
            Value::Bool(b) => visitor.visit_bool(*b),
            Value::Number(_) => return self.visit_number(visitor),
            Value::String(s) => visitor.visit_borrowed_str(s),
            Value::Array(_) => return self.deserialize_seq(visitor),
            Value::Object(_) => return self.deserialize_map(visitor),
        }
        .map_err(|e: DeError| e.at(&path))
    }

    numbers!(deserialize_f64 deserialize_f32 deserialize_i64 deserialize_i32 deserialize_i16
        deserialize_i8 deserialize_u64 deserialize_u32 deserialize_u16 deserialize_u8);

    fn deserialize_bool<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, DeError> {
        match self.value {
            Value::Bool(b) => visitor
                .visit_bool(*b)
                .map_err(|e: DeError| e.at(&self.path)),
            _ => Err(self.type_error("true or false")),
        }
    }

    fn deserialize_str<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, DeError> {
        match self.value {
            Value::String(s) => visitor
                .visit_borrowed_str(s)
                .map_err(|e: DeError| e.at(&self.path)),
            _ => Err(self.type_error("a string")),
        }
    }

    fn deserialize_string<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, DeError> {
        self.deserialize_str(visitor)
    }

    fn deserialize_option<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, DeError> {
        // A key that is given holds a value: `null` (JSON's) is not an absent key but a
        // value of the wrong type, which the inner type refuses.
        visitor.visit_some(self)
    }

    fn deserialize_seq<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, DeError> {
        let Value::Array(items) = self.value else {
            return Err(self.type_error(&(&visitor as &dyn Expected).to_string()));
        };
        let access = Items {
            items: items.iter().enumerate(),
            path: &self.path,
            kinds: self.kinds,
        };
        visitor
            .visit_seq(access)
            .map_err(|e: DeError| e.at(&self.path))
    }

    fn deserialize_tuple<V: Visitor<'de>>(self, _: usize, visitor: V) -> Result<V::Value, DeError> {
        self.deserialize_seq(visitor)
    }

    fn deserialize_map<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, DeError> {
        let Value::Object(map) = self.value else {
            return Err(self.type_error("a table"));
        };
        let access = Entries {
            entries: map.iter().map(|(k, v)| (k.as_str(), v)).collect(),
            at: 0,
            path: &self.path,
            kinds: self.kinds,
            section: None,
            dynamic: true,
        };
        visitor
            .visit_map(access)
            .map_err(|e: DeError| e.at(&self.path))
    }

    fn deserialize_struct<V: Visitor<'de>>(
        mut self,
        name: &'static str,
        fields: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, DeError> {
        let Value::Object(map) = self.value else {
            return Err(self.type_error("a table"));
        };
        let section = Section::of_table(name);
        if section == Some(Section::Vehicle) {
            // From here on, messages name the vehicle as well as its index (a name that the
            // reader will refuse is left out).
            if let Some(Value::String(name)) = map.get("name")
                && super::valid_name(name)
            {
                self.path = named_path(&self.path, name);
            }
            self.kinds = match map.get("kind").and_then(Value::as_str) {
                Some("track") => Kinds::Track,
                Some("wheeled") => Kinds::Wheeled,
                _ => Kinds::Both,
            };
        }
        let access = Entries {
            entries: self.struct_entries(map, fields, section)?,
            at: 0,
            path: &self.path,
            kinds: self.kinds,
            section,
            dynamic: false,
        };
        visitor
            .visit_map(access)
            .map_err(|e: DeError| e.at(&self.path))
    }

    fn deserialize_ignored_any<V: Visitor<'de>>(self, visitor: V) -> Result<V::Value, DeError> {
        visitor.visit_unit()
    }

    serde::forward_to_deserialize_any! {
        char bytes byte_buf unit unit_struct newtype_struct tuple_struct enum identifier
    }
}

/// The entries of a table, handed to serde one by one.
struct Entries<'de, 'p> {
    entries: Vec<(&'de str, &'de Value)>,
    at: usize,
    path: &'p str,
    kinds: Kinds,
    /// A typed table's section, whose keys word a refused one (`None`: a table of another
    /// type, whose fields serde gives).
    section: Option<Section>,
    /// A map of any keys (the `[uncertainty]` table), whose entries are quoted in a path
    /// (`uncertainty."soil.kc"`) but for the correlation lists.
    dynamic: bool,
}

impl<'de> Entries<'de, '_> {
    fn key_path(&self, key: &str) -> String {
        if self.dynamic && !is_correlation(key) {
            child(self.path, &format!("\"{key}\""))
        } else {
            child(self.path, key)
        }
    }
}

impl<'de> de::MapAccess<'de> for Entries<'de, '_> {
    type Error = DeError;

    fn next_key_seed<K: DeserializeSeed<'de>>(
        &mut self,
        seed: K,
    ) -> Result<Option<K::Value>, DeError> {
        let Some(&(key, _)) = self.entries.get(self.at) else {
            return Ok(None);
        };
        match seed.deserialize(key.into_deserializer()) {
            Ok(key) => Ok(Some(key)),
            Err(DeError::UnknownField { field, expected }) => Err(refused(
                self.path,
                &field,
                self.section,
                self.kinds,
                expected,
            )),
            Err(other) => Err(other.at(&self.key_path(key))),
        }
    }

    fn next_value_seed<V: DeserializeSeed<'de>>(&mut self, seed: V) -> Result<V::Value, DeError> {
        let Some(&(key, value)) = self.entries.get(self.at) else {
            return Err(DeError::Other("a value without its key".to_owned()));
        };
        self.at += 1;
        let path = self.key_path(key);
        seed.deserialize(Node {
            value,
            path: path.clone(),
            kinds: self.kinds,
        })
        .map_err(|e: DeError| e.at(&path))
    }
}

/// The items of an array, handed to serde one by one.
struct Items<'de, 'p> {
    items: std::iter::Enumerate<std::slice::Iter<'de, Value>>,
    path: &'p str,
    kinds: Kinds,
}

impl<'de> de::SeqAccess<'de> for Items<'de, '_> {
    type Error = DeError;

    fn next_element_seed<T: DeserializeSeed<'de>>(
        &mut self,
        seed: T,
    ) -> Result<Option<T::Value>, DeError> {
        let Some((i, value)) = self.items.next() else {
            return Ok(None);
        };
        let path = format!("{}[{i}]", self.path);
        seed.deserialize(Node {
            value,
            path: path.clone(),
            kinds: self.kinds,
        })
        .map(Some)
        .map_err(|e: DeError| e.at(&path))
    }

    fn size_hint(&self) -> Option<usize> {
        Some(self.items.len())
    }
}

#[cfg(test)]
mod tests {
    use super::super::schema::{FileTable, Holds, KEYS, OperatingTable, SoilTable};
    use super::super::schema::{VehicleTable, WesTable};
    use super::super::{FileFormat, parse_scenario, parse_scenario_and_uncertainty};
    use super::*;

    /// A deserializer that answers a typed table's request with its name and fields, which
    /// serde's derived code passes to `deserialize_struct`.
    struct Probe;

    impl<'de> de::Deserializer<'de> for Probe {
        type Error = DeError;

        fn deserialize_any<V: Visitor<'de>>(self, _: V) -> Result<V::Value, DeError> {
            Err(DeError::Other("not a table".to_owned()))
        }

        fn deserialize_struct<V: Visitor<'de>>(
            self,
            name: &'static str,
            fields: &'static [&'static str],
            _: V,
        ) -> Result<V::Value, DeError> {
            Err(DeError::UnknownField {
                field: name.to_owned(),
                expected: fields,
            })
        }

        serde::forward_to_deserialize_any! {
            bool i8 i16 i32 i64 u8 u16 u32 u64 f32 f64 char str string bytes byte_buf option
            unit unit_struct newtype_struct seq tuple tuple_struct map enum identifier
            ignored_any
        }
    }

    /// The name and fields of the typed table `T`.
    fn fields_of<T: for<'de> de::Deserialize<'de>>() -> (String, Vec<&'static str>) {
        match T::deserialize(Probe) {
            Err(DeError::UnknownField { field, expected }) => (field, expected.to_vec()),
            Err(other) => panic!("not a typed table: {other}"),
            Ok(_) => panic!("the probe read a value"),
        }
    }

    /// Each typed table's fields are its section's keys in [`KEYS`], in their order, and each
    /// key is a field of its section's table: the struct serde reads and the schema are one
    /// declaration, which this would catch if they were ever written apart. A number key's
    /// field (its range and unit) is declared under the key's own name.
    #[test]
    fn the_typed_tables_are_the_schemas_keys() {
        let tables = [
            fields_of::<FileTable>(),
            fields_of::<SoilTable>(),
            fields_of::<OperatingTable>(),
            fields_of::<VehicleTable>(),
            fields_of::<WesTable>(),
        ];
        let sections = [
            Section::Root,
            Section::Soil,
            Section::Operating,
            Section::Vehicle,
            Section::Wes,
        ];
        for ((name, fields), section) in tables.iter().zip(sections) {
            assert_eq!(Section::of_table(name), Some(section), "{name}");
            assert_eq!(*fields, schema::keys(section, Kinds::Both), "{name}");
        }
        for key in KEYS {
            let table = sections.iter().position(|s| *s == key.section).unwrap();
            assert!(tables[table].1.contains(&key.name), "{}", key.name);
            if let Holds::Number(field) = key.holds {
                assert_eq!(field.key, key.name);
            }
        }
    }

    /// The golden case as TOML text with `find` (once) replaced by `replace`.
    fn golden_with(find: &str, replace: &str) -> String {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../examples/spreadsheet.toml");
        let text = std::fs::read_to_string(path).unwrap();
        assert_eq!(text.matches(find).count(), 1, "{find}");
        text.replace(find, replace)
    }

    /// The message the reader gives for `text`.
    fn message(text: &str, format: FileFormat) -> String {
        parse_scenario_and_uncertainty(text, format)
            .unwrap_err()
            .to_string()
    }

    /// A misspelt key is refused at every level of the file with the closest key, and one of
    /// the other vehicle kind (which the typed vehicle table has) with the advice for it.
    #[test]
    fn an_unknown_key_at_each_level_names_the_closest() {
        let cases = [
            (
                "units = \"imperial\"",
                "unitz = \"imperial\"\nunits = \"imperial\"",
                "unitz is not a known key; did you mean units?",
            ),
            (
                "kphi = 3 ",
                "kphii = 3 ",
                "soil.kphii is not a known key; did you mean kphi?",
            ),
            (
                "slip = 0.2",
                "slipp = 0.2",
                "operating.slipp is not a known key; did you mean slip?",
            ),
            (
                "weight = 900                  # lb\nwidth = 3 ",
                "weigth = 900\nwidth = 3 ",
                "vehicle[0] (\"tracked\").weigth is not a known key; did you mean weight?",
            ),
            (
                "shoe_area = 12                # in^2\nclearance",
                "shoe_area = 12\nclearanse",
                "vehicle[0] (\"tracked\").wes.clearanse is not a known key; did you mean clearance?",
            ),
            (
                "count = 2",
                "axles = 2",
                "vehicle[0] (\"tracked\").axles is not a known key; use count (a track vehicle has tracks, not axles)",
            ),
            (
                "axles = 2\n",
                "count = 2\n",
                "vehicle[1] (\"wheeled\").count is not a known key; use axles (a wheeled vehicle has 2 tyres per axle)",
            ),
            (
                "chains = false",
                "bogies = 2",
                "vehicle[1] (\"wheeled\").wes.bogies is not a known key; use radius (bogies are for tracks)",
            ),
            (
                "[soil]",
                "[soil]\nphi = 3",
                "soil.phi is not a known key; use friction_angle_deg",
            ),
        ];
        for (find, replace, expected) in cases {
            let text = golden_with(find, replace);
            assert_eq!(message(&text, FileFormat::Toml), expected);
        }
        let text = golden_with(
            "[operating]",
            "[uncertainty]\n\"soil.kc\" = { distt = \"normal\", cv = 0.1 }\n[operating]",
        );
        assert_eq!(
            message(&text, FileFormat::Toml),
            "uncertainty.\"soil.kc\".distt is not a known key; did you mean dist?"
        );
        let text = golden_with(
            "[operating]",
            "[uncertainty]\n\"soil.kc\" = { dist = \"normal\", zz = 1 }\n[operating]",
        );
        assert_eq!(
            message(&text, FileFormat::Toml),
            "uncertainty.\"soil.kc\".zz is not a known key; the keys here are dist, sd, cv, low, high, mode"
        );
    }

    /// A value of the wrong type names what the key holds and what the file gives, at every
    /// level, in TOML and in JSON (whose `null` is a value, not an absent key).
    #[test]
    fn a_wrong_type_names_the_expected_and_the_found() {
        let cases = [
            (
                "weight = 900                  # lb\nwidth = 3 ",
                "weight = \"900\"\nwidth = 3 ",
                "vehicle[0] (\"tracked\").weight: expected a number, found a string",
            ),
            (
                "kc = 20 ",
                "kc = [20] ",
                "soil.kc: expected a number, found an array",
            ),
            (
                "chains = false",
                "chains = 0",
                "vehicle[1] (\"wheeled\").wes.chains: expected true or false, found a number",
            ),
            (
                "units = \"imperial\"",
                "units = 1",
                "units: expected a string, found a number",
            ),
            (
                "transmission = \"automatic\"\n\n",
                "transmission = 1\n\n",
                "vehicle[0] (\"tracked\").wes.transmission: expected a string, found a number",
            ),
        ];
        for (find, replace, expected) in cases {
            let text = golden_with(find, replace);
            assert_eq!(message(&text, FileFormat::Toml), expected);
        }
        let json = |vehicle: &str| {
            format!(
                r#"{{"units": "si", "soil": {{"catalogue": "lete-sand"}}, "operating": {{"slip": 0.2}}, "vehicle": {vehicle}}}"#
            )
        };
        let wheeled = r#"{"name": "r", "kind": "wheeled", "weight": 1500, "width": 0.1, "length": 0.08, "axles": 3}"#;
        assert!(parse_scenario(&json(&format!("[{wheeled}]")), FileFormat::Json).is_ok());
        let cases = [
            (
                json("3"),
                "vehicle: expected an array of [[vehicle]] tables, found a number",
            ),
            (json("[3]"), "vehicle[0]: expected a table, found a number"),
            (
                json(&format!("[{}]", wheeled.replace("1500", "null"))),
                "vehicle[0] (\"r\").weight: expected a number, found null",
            ),
            ("[1]".to_owned(), "(file): expected a table, found an array"),
            (
                json("[]").replace(r#"{"catalogue": "lete-sand"}"#, "true"),
                "soil: expected a table, found a boolean",
            ),
        ];
        for (text, expected) in cases {
            assert_eq!(message(&text, FileFormat::Json), expected);
        }
        let text = golden_with(
            "[operating]",
            "[uncertainty]\n\"soil.kc\" = { dist = \"normal\", cv = 0.1 }\ncorrelation = [[\"soil.kc\", 1]]\n[operating]",
        );
        assert_eq!(
            message(&text, FileFormat::Toml),
            "uncertainty.correlation[0]: expected [PATH, PATH, rho], found an array"
        );
        let text = golden_with("[operating]", "[uncertainty]\n\"soil.kc\" = 5\n[operating]");
        assert_eq!(
            message(&text, FileFormat::Toml),
            "uncertainty.\"soil.kc\": expected a table, found a number"
        );
    }

    /// A JSON object that gives a key twice is refused, as TOML refuses it, and never read as
    /// its last value.
    #[test]
    fn a_key_given_twice_in_json_is_refused() {
        let text = r#"{"units": "si", "units": "imperial"}"#;
        assert_eq!(
            message(text, FileFormat::Json),
            "JSON syntax error: the key \"units\" is given twice in one object at line 1 column 36"
        );
    }

    /// A typed number is refused, when out of its input's range, with the range in the file's
    /// units, and its path names the vehicle; the value itself is not converted first.
    #[test]
    fn a_number_out_of_range_is_refused_with_its_range() {
        let text = golden_with(
            "weight = 900                  # lb\nwidth = 3 ",
            "weight = -5\nwidth = 3 ",
        );
        assert_eq!(
            message(&text, FileFormat::Toml),
            format!(
                "vehicle[0] (\"tracked\").weight = -5 is out of range: allowed {} lb",
                bekker_vehicle::VehicleInput::Weight.allowed()
            )
        );
    }

    /// Every number of a tree as a float, so that a file's `2` and a typed field's `2.0`
    /// compare equal.
    fn floats(value: Value) -> Value {
        match value {
            Value::Number(n) => n.as_f64().map_or(Value::Null, Value::from),
            Value::Array(items) => Value::Array(items.into_iter().map(floats).collect()),
            Value::Object(map) => {
                Value::Object(map.into_iter().map(|(k, v)| (k, floats(v))).collect())
            }
            other => other,
        }
    }

    /// The every-key example (every key of every table, for both vehicle kinds, and an
    /// `[uncertainty]` table) read into the typed tables and written back is the file's tree:
    /// no key is dropped or renamed on the way in.
    #[test]
    fn the_every_key_file_reads_into_the_typed_tables_and_back() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../examples/every-key.toml");
        let text = std::fs::read_to_string(path).unwrap();
        let tree = super::super::read_tree(&text, FileFormat::Toml).unwrap();
        let file: FileTable = from_tree(&tree).unwrap();
        let back = serde_json::to_value(&file).unwrap();
        assert_eq!(floats(back), floats(tree));
        let vehicles = file.vehicle.unwrap().0;
        assert!(vehicles.iter().any(|v| v.kind.as_deref() == Some("track")));
        assert!(
            vehicles
                .iter()
                .any(|v| v.kind.as_deref() == Some("wheeled"))
        );
    }
}
