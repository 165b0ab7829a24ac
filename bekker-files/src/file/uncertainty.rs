//! The `[uncertainty]` table: its typed form, which serde reads (each entry a PATH of `bdtm
//! sweep` with a distribution, or a list of correlations), and its numbers checked here, in
//! the file's units; `Risk::new` checks them against the scenario.

use std::fmt;

use bekker_report::inputs::SweepPath;
use bekker_report::{Correlation, Distribution, Spread, Uncertain, Uncertainty};
use serde::de::{self, Deserialize, Deserializer, IgnoredAny, MapAccess, SeqAccess, Visitor};
use serde_json::Value;

use super::de::{is_correlation, type_name};
use super::read::path_of;
use super::{Result, ScenarioError, number_text};

/// The `[uncertainty]` table as the file gives it, its entries in the file's order.
#[derive(Debug, Default)]
pub(crate) struct UncertaintyTable {
    entries: Vec<(String, Entry)>,
}

/// An entry of `[uncertainty]`.
#[derive(Debug)]
enum Entry {
    /// The distribution of an input that `key` names.
    Input(SweepPath, EntryTable),
    /// A key that names no input: its value is left unread, since the key is refused.
    Unknown,
    /// A list of correlations.
    Correlations(Vec<Triple>),
}

/// An input's distribution: the keys of every distribution, each checked against `dist`.
#[derive(Debug, Default, serde::Deserialize)]
#[cfg_attr(test, derive(serde::Serialize))]
#[serde(deny_unknown_fields, default)]
struct EntryTable {
    #[cfg_attr(test, serde(skip_serializing_if = "Option::is_none"))]
    dist: Option<String>,
    #[cfg_attr(test, serde(skip_serializing_if = "Option::is_none"))]
    sd: Option<f64>,
    #[cfg_attr(test, serde(skip_serializing_if = "Option::is_none"))]
    cv: Option<f64>,
    #[cfg_attr(test, serde(skip_serializing_if = "Option::is_none"))]
    low: Option<f64>,
    #[cfg_attr(test, serde(skip_serializing_if = "Option::is_none"))]
    high: Option<f64>,
    #[cfg_attr(test, serde(skip_serializing_if = "Option::is_none"))]
    mode: Option<f64>,
}

/// The table as it was read, for the tests' round trip (a key that names no input is left
/// out, as it was left unread).
#[cfg(test)]
impl serde::Serialize for UncertaintyTable {
    fn serialize<S: serde::Serializer>(
        &self,
        serializer: S,
    ) -> std::result::Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut map = serializer.serialize_map(Some(self.entries.len()))?;
        for (key, entry) in &self.entries {
            match entry {
                Entry::Input(_, table) => map.serialize_entry(key, table)?,
                Entry::Correlations(list) => {
                    let list: Vec<&[Value; 3]> = list.iter().map(|t| &t.0).collect();
                    map.serialize_entry(key, &list)?;
                }
                Entry::Unknown => {}
            }
        }
        map.end()
    }
}

/// A correlation `[PATH, PATH, rho]`, its items checked by the reader (whose messages name
/// the triple, not the item).
#[derive(Debug)]
struct Triple([Value; 3]);

impl<'de> Deserialize<'de> for UncertaintyTable {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> std::result::Result<Self, D::Error> {
        deserializer.deserialize_map(TableVisitor)
    }
}

/// Reads `[uncertainty]` entry by entry, each by its key's kind.
struct TableVisitor;

impl<'de> Visitor<'de> for TableVisitor {
    type Value = UncertaintyTable;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a table")
    }

    fn visit_map<A: MapAccess<'de>>(
        self,
        mut map: A,
    ) -> std::result::Result<Self::Value, A::Error> {
        let mut entries = Vec::new();
        while let Some(key) = map.next_key::<String>()? {
            let entry = if is_correlation(&key) {
                Entry::Correlations(map.next_value::<Correlations>()?.0)
            } else if let Ok(path) = SweepPath::parse(&key) {
                Entry::Input(path, map.next_value()?)
            } else {
                map.next_value::<IgnoredAny>()?;
                Entry::Unknown
            };
            entries.push((key, entry));
        }
        Ok(UncertaintyTable { entries })
    }
}

/// A list of correlations.
struct Correlations(Vec<Triple>);

impl<'de> Deserialize<'de> for Correlations {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> std::result::Result<Self, D::Error> {
        deserializer.deserialize_seq(CorrelationsVisitor)
    }
}

/// Reads a list of correlations.
struct CorrelationsVisitor;

impl<'de> Visitor<'de> for CorrelationsVisitor {
    type Value = Correlations;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("an array of [PATH, PATH, rho] triples")
    }

    fn visit_seq<A: SeqAccess<'de>>(
        self,
        mut seq: A,
    ) -> std::result::Result<Self::Value, A::Error> {
        let mut items = Vec::new();
        while let Some(item) = seq.next_element()? {
            items.push(item);
        }
        Ok(Correlations(items))
    }
}

impl<'de> Deserialize<'de> for Triple {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> std::result::Result<Self, D::Error> {
        deserializer.deserialize_seq(TripleVisitor)
    }
}

/// Reads a triple of any three values.
struct TripleVisitor;

impl<'de> Visitor<'de> for TripleVisitor {
    type Value = Triple;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("[PATH, PATH, rho]")
    }

    fn visit_seq<A: SeqAccess<'de>>(
        self,
        mut seq: A,
    ) -> std::result::Result<Self::Value, A::Error> {
        if seq.size_hint() != Some(3) {
            return Err(de::Error::invalid_length(
                seq.size_hint().unwrap_or(0),
                &self,
            ));
        }
        let mut item = || -> std::result::Result<Value, A::Error> {
            seq.next_element()?
                .ok_or_else(|| de::Error::invalid_length(0, &TripleVisitor))
        };
        Ok(Triple([item()?, item()?, item()?]))
    }
}

/// The distributions an `[uncertainty]` entry may name, with the keys each takes.
const DISTRIBUTIONS: &str = "\"normal\" (sd or cv), \"lognormal\" (cv or sd), \"uniform\" (low, high) or \"triangular\" (low, mode, high)";

/// Reads the `[uncertainty]` table: its inputs in the file's order, then its correlations.
pub(crate) fn read_uncertainty(table: &UncertaintyTable) -> Result<Uncertainty> {
    let mut uncertainty = Uncertainty::default();
    for (key, entry) in &table.entries {
        let (path, entry) = match entry {
            Entry::Correlations(_) => continue,
            Entry::Input(path, entry) => (path, entry),
            Entry::Unknown => {
                let error = SweepPath::parse(key).err();
                return Err(ScenarioError::UnknownKey {
                    path: format!("uncertainty.\"{key}\""),
                    hint: format!(
                        "; an entry is a PATH of bdtm sweep or \"correlation\": {}",
                        error.map_or_else(String::new, |e| e.allowed())
                    ),
                });
            }
        };
        uncertainty.inputs.push(Uncertain {
            path: path.clone(),
            name: key.clone(),
            distribution: distribution(&format!("uncertainty.\"{key}\""), entry)?,
        });
    }
    for (list, entry) in &table.entries {
        if let Entry::Correlations(items) = entry {
            for (k, triple) in items.iter().enumerate() {
                let path = format!("uncertainty.{list}[{k}]");
                let correlation = correlation(table, &path, triple)?;
                let (a, b) = (&correlation.a, &correlation.b);
                let same = |c: &Correlation| (&c.a == a && &c.b == b) || (&c.a == b && &c.b == a);
                if uncertainty.correlations.iter().any(same) {
                    return Err(ScenarioError::Invalid {
                        path,
                        message: format!(
                            "the pair {a:?}, {b:?} is correlated twice: give each pair one rho"
                        ),
                    });
                }
                uncertainty.correlations.push(correlation);
            }
        }
    }
    Ok(uncertainty)
}

/// The distribution of the entry at `path`, with only the keys of the one it names.
fn distribution(path: &str, entry: &EntryTable) -> Result<Distribution> {
    let dist = entry.dist.as_deref();
    // Only the keys of the named distribution.
    let only = |keys: &[&str]| -> Result<()> {
        let given = [
            ("sd", entry.sd),
            ("cv", entry.cv),
            ("low", entry.low),
            ("high", entry.high),
            ("mode", entry.mode),
        ];
        match given.iter().find(|(k, v)| v.is_some() && !keys.contains(k)) {
            Some((k, _)) => Err(ScenarioError::Invalid {
                path: path_of(path, k),
                message: format!(
                    "a {} distribution takes {}",
                    dist.unwrap_or("this"),
                    keys.join(", ")
                ),
            }),
            None => Ok(()),
        }
    };
    let Some(dist) = dist else {
        return Err(ScenarioError::Missing {
            path: path_of(path, "dist"),
            expected: DISTRIBUTIONS.to_owned(),
        });
    };
    Ok(match dist {
        "normal" => Distribution::Normal({
            only(&["sd", "cv"])?;
            spread(path, entry)?
        }),
        "lognormal" => Distribution::Lognormal({
            only(&["sd", "cv"])?;
            spread(path, entry)?
        }),
        "uniform" | "triangular" => bounded(path, dist, entry, &only)?,
        other => {
            return Err(ScenarioError::OutOfRange {
                path: path_of(path, "dist"),
                value: format!("{other:?}"),
                allowed: DISTRIBUTIONS.to_owned(),
            });
        }
    })
}

/// A uniform or triangular distribution (`dist`) of the entry at `path`: low < high, and the
/// mode between them; `only` refuses the keys of other distributions.
fn bounded(
    path: &str,
    dist: &str,
    entry: &EntryTable,
    only: &dyn Fn(&[&str]) -> Result<()>,
) -> Result<Distribution> {
    let finite = |name: &str, value: Option<f64>| -> Result<f64> {
        match value {
            Some(v) if v.is_finite() => Ok(v),
            Some(v) => Err(ScenarioError::OutOfRange {
                path: path_of(path, name),
                value: number_text(v),
                allowed: "a finite number".to_owned(),
            }),
            None => Err(ScenarioError::Missing {
                path: path_of(path, name),
                expected: "a number".to_owned(),
            }),
        }
    };
    let (low, high) = (finite("low", entry.low)?, finite("high", entry.high)?);
    if low >= high {
        return Err(ScenarioError::OutOfRange {
            path: path_of(path, "high"),
            value: number_text(high),
            allowed: format!("> low = {}", number_text(low)),
        });
    }
    if dist == "uniform" {
        only(&["low", "high"])?;
        return Ok(Distribution::Uniform { low, high });
    }
    only(&["low", "mode", "high"])?;
    let mode = finite("mode", entry.mode)?;
    if !(low..=high).contains(&mode) {
        return Err(ScenarioError::OutOfRange {
            path: path_of(path, "mode"),
            value: number_text(mode),
            allowed: format!(
                "[low, high] = [{}, {}]",
                number_text(low),
                number_text(high)
            ),
        });
    }
    Ok(Distribution::Triangular { low, mode, high })
}

/// The spread of a normal or lognormal entry: one of sd and cv, positive.
fn spread(path: &str, entry: &EntryTable) -> Result<Spread> {
    let positive = |name: &str, value: Option<f64>| -> Result<Option<f64>> {
        match value {
            Some(v) if !(v > 0.0 && v.is_finite()) => Err(ScenarioError::OutOfRange {
                path: path_of(path, name),
                value: number_text(v),
                allowed: "a number > 0".to_owned(),
            }),
            other => Ok(other),
        }
    };
    match (positive("sd", entry.sd)?, positive("cv", entry.cv)?) {
        (Some(sd), None) => Ok(Spread::Sd(sd)),
        (None, Some(cv)) => Ok(Spread::Cv(cv)),
        _ => Err(ScenarioError::Invalid {
            path: path.to_owned(),
            message:
                "give one of sd (in the input's unit) and cv (a fraction of the scenario's value)"
                    .to_owned(),
        }),
    }
}

/// The correlation of the triple at `path`: two entries of `table` and a rho in (-1, 1).
fn correlation(table: &UncertaintyTable, path: &str, triple: &Triple) -> Result<Correlation> {
    let name = |v: &Value| match v {
        Value::String(s)
            if table
                .entries
                .iter()
                .any(|(key, entry)| key == s && !matches!(entry, Entry::Correlations(_))) =>
        {
            Ok(s.clone())
        }
        Value::String(s) => Err(ScenarioError::Invalid {
            path: path.to_owned(),
            message: format!(
                "{s:?} is not an entry of [uncertainty]: a correlation pairs two of its entries"
            ),
        }),
        other => Err(ScenarioError::Type {
            path: path.to_owned(),
            expected: "a PATH string".to_owned(),
            found: type_name(other),
        }),
    };
    let [first, second, rho] = &triple.0;
    let (a, b) = (name(first)?, name(second)?);
    let rho = match rho {
        Value::Number(n) => n.as_f64().unwrap_or(f64::NAN),
        other => {
            return Err(ScenarioError::Type {
                path: path.to_owned(),
                expected: "rho, a number in (-1, 1)".to_owned(),
                found: type_name(other),
            });
        }
    };
    // At ±1 two inputs are one, whose scores no positive definite matrix correlates.
    if rho.is_nan() || rho.abs() >= 1.0 {
        return Err(ScenarioError::OutOfRange {
            path: path.to_owned(),
            value: number_text(rho),
            allowed: "(-1, 1): at ±1 the two inputs are one; keep one of them".to_owned(),
        });
    }
    if a == b {
        return Err(ScenarioError::Invalid {
            path: path.to_owned(),
            message: format!("{a:?} is paired with itself"),
        });
    }
    Ok(Correlation { a, b, rho })
}
