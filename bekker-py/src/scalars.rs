//! `evaluate_scalars`: [`evaluate`](crate::evaluate::evaluate) where every input is one
//! value, the call a study makes again and again. The three dicts are walked here, not
//! turned into JSON in Python and read back as a tree: the walk writes the element's
//! scenario text (the key of the scenarios read lately, `PARSED`) and takes out the numbers
//! the lanes and the loadings set, as `evaluate`'s template does; the rows are then the same
//! columns' rows, on one element.
//!
//! Anything the walk does not take as it is (a NumPy array or a NumPy integer, a number that
//! is not finite, a key that is not a string, an element the model refuses while errors
//! are raised) hands the call back to the package's general path, which converts, checks
//! and words the error as it does for arrays: this path only ever gives what that one gives.

use bekker_report::{Row, UnitSystem};
use bekker_study::{Column, Columns, Part, evaluate_columns_into, prepare};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyString};
use rustc_hash::FxHashMap;
use std::io::Write;
use std::sync::Mutex;

use crate::error::raise;
use crate::evaluate::{columns_failure, parsed, placeholder, rows_of};

/// What the walk knows of a key it has met: the key itself (held, so that its address is
/// no other object's while it is kept), its JSON text and its name, and the part it plays
/// at the top of each of the three tables (soil, operating, vehicle), found once.
struct Key {
    _object: Py<PyString>,
    json: Box<str>,
    name: Box<str>,
    parts: [Option<Part>; 3],
}

/// The keys met lately, by the address of the key object: a study passes the same dict
/// literals' keys (interned strings) call after call, and abi3 for Python 3.9 reads a str's
/// UTF-8 only through a copy.
static KEYS: Mutex<Option<FxHashMap<usize, Key>>> = Mutex::new(None);

/// How many keys `KEYS` keeps before it starts again.
const KEYS_KEPT: usize = 512;

/// How deep the walk follows nested dicts (the top tables at 0).
const MAX_DEPTH: usize = 8;

/// The longest key the walk keeps (in bytes); a call with a longer one is handed back.
const KEY_KEPT_BYTES: usize = 64;

/// The three tables, in the order a scenario file's template has them.
const TABLES: [&str; 3] = ["soil", "operating", "vehicle"];

/// The scalar inputs walked: the JSON text of the element's scenario file (a lane's number
/// at its placeholder, every other number at its value) and the numbers lanes and loadings
/// set, with their parts.
struct Walked<'k> {
    keys: &'k mut FxHashMap<usize, Key>,
    text: Vec<u8>,
    scalars: Scalars,
}

impl Walked<'_> {
    /// The address of the key `key` in `keys`, met now or before; None where it is no str
    /// or longer than [`KEY_KEPT_BYTES`].
    fn key(&mut self, key: &Bound<'_, PyAny>) -> Option<usize> {
        let address = key.as_ptr() as usize;
        if self.keys.contains_key(&address) {
            return Some(address);
        }
        let object = key.cast_exact::<PyString>().ok()?;
        let name = object.to_cow().ok()?.into_owned();
        if name.len() > KEY_KEPT_BYTES {
            return None;
        }
        if self.keys.len() >= KEYS_KEPT {
            self.keys.clear();
        }
        let parts = TABLES.map(|table| Some(Part::of(&format!("{table}.{name}"))));
        let entry = Key {
            _object: object.clone().unbind(),
            json: serde_json::Value::from(name.as_str()).to_string().into(),
            name: name.into(),
            parts,
        };
        self.keys.insert(address, entry);
        Some(address)
    }

    /// Writes table `table`'s dict `values` into the text as a JSON object (`table` the
    /// index of a top-level table, None for a nested one): its top-level numbers a lane or
    /// a loading sets taken out as well (as `evaluate`'s template takes them, nested
    /// tables' numbers never), the vehicle named `vehicle` where it has no name. False
    /// where a value is not one the walk takes.
    fn table(&mut self, table: Option<usize>, values: &Bound<'_, PyAny>, depth: usize) -> bool {
        // A scenario file nests a table or two (`vehicle.wes`): a deeper dict, or one that
        // holds itself, is handed back, whose reader refuses it.
        let Ok(values) = values.cast_exact::<PyDict>() else {
            return false;
        };
        if depth > MAX_DEPTH {
            return false;
        }
        self.text.push(b'{');
        let mut named = false;
        for (i, (key, value)) in values.iter().enumerate() {
            let Some(k) = self.key(&key) else {
                return false;
            };
            if i > 0 {
                self.text.push(b',');
            }
            let entry = &self.keys[&k];
            named |= &*entry.name == "name";
            self.text.extend_from_slice(entry.json.as_bytes());
            self.text.push(b':');
            let part = table.and_then(|t| entry.parts[t].clone());
            if !self.value(part.unwrap_or(Part::Scenario), &value, depth) {
                return false;
            }
        }
        if table == Some(2) && !named {
            let comma = if values.is_empty() { "" } else { "," };
            self.text.extend_from_slice(comma.as_bytes());
            self.text.extend_from_slice(b"\"name\":\"vehicle\"");
        }
        self.text.push(b'}');
        true
    }

    /// Writes one value playing `part`; false where it is not one the walk takes.
    fn value(&mut self, part: Part, value: &Bound<'_, PyAny>, depth: usize) -> bool {
        if let Ok(flag) = value.cast_exact::<PyBool>() {
            let text = if flag.is_true() { "true" } else { "false" };
            self.text.extend_from_slice(text.as_bytes());
            return true;
        }
        if let Ok(text) = value.cast_exact::<PyString>() {
            let Ok(text) = text.to_cow() else {
                return false;
            };
            return serde_json::to_writer(&mut self.text, &*text).is_ok();
        }
        if value.is_exact_instance_of::<PyDict>() {
            return self.table(None, value, depth + 1);
        }
        // A NumPy float64 is a float: it is taken with Python's floats.
        let (number, integer) = if let Ok(float) = value.cast::<PyFloat>() {
            (float.value(), false)
        } else if let Ok(int) = value.cast_exact::<PyInt>() {
            match int.extract::<i64>() {
                // Exactly an f64: the general path's JSON reads it as this same number.
                Ok(i) if i.unsigned_abs() <= 1 << 53 => (i as f64, true),
                _ => return false,
            }
        } else {
            return false;
        };
        if !number.is_finite() {
            return false;
        }
        let written = match &part {
            Part::Lane(field) => placeholder(field),
            _ => number,
        };
        // An integer of the scenario file stays one (a count, a bogie number); a number the
        // lanes or the loadings set is written as the template writes it, a float (serde's
        // JSON writes 3 as 3.0 and keeps every bit).
        let written = match (&part, integer) {
            (Part::Scenario, true) => serde_json::to_writer(&mut self.text, &(number as i64)),
            _ => serde_json::to_writer(&mut self.text, &written),
        };
        if !matches!(part, Part::Scenario) {
            self.scalars.push((part, [number]));
        }
        written.is_ok()
    }
}

/// The numbers the lanes and the loadings set, each with its part, as one-value columns.
type Scalars = Vec<(Part, [f64; 1])>;

/// The walk of the three dicts (soil, operating, vehicle) in `units`: the element's scenario
/// text and its scalars, or None where a value is not one it takes.
fn walk(tables: [&Bound<'_, PyAny>; 3], units: &str) -> Option<(String, Scalars)> {
    let mut keys = KEYS.lock().ok()?;
    let mut walked = Walked {
        keys: keys.get_or_insert_with(FxHashMap::default),
        text: Vec::with_capacity(1024),
        scalars: Vec::with_capacity(16),
    };
    write!(walked.text, "{{\"units\":\"{units}\"").ok()?;
    for (t, values) in tables.into_iter().enumerate() {
        let vehicle = t == 2;
        write!(
            walked.text,
            ",\"{}\":{}",
            TABLES[t],
            if vehicle { "[" } else { "" }
        )
        .ok()?;
        if !walked.table(Some(t), values, 0) {
            return None;
        }
        walked
            .text
            .extend_from_slice(if vehicle { b"]" } else { b"" });
    }
    walked.text.push(b'}');
    let Walked { text, scalars, .. } = walked;
    Some((String::from_utf8(text).ok()?, scalars))
}

/// What `evaluate_scalars` hands Python: the rows' keys, their values (one a row) and
/// whether the element was taken.
type Rows<'py> = (Vec<Bound<'py, PyString>>, Bound<'py, PyArray1<f64>>, bool);

/// The rows' keys as Python strings, made once (by [`Row::index`]).
static ROW_KEYS: PyOnceLock<Vec<Py<PyString>>> = PyOnceLock::new();

/// The keys of `rows` as Python strings.
fn row_keys<'py>(py: Python<'py>, rows: &[Row]) -> Vec<Bound<'py, PyString>> {
    let keys = ROW_KEYS.get_or_init(py, || {
        let keys = Row::ALL
            .iter()
            .map(|r| PyString::intern(py, r.key()).unbind());
        keys.collect()
    });
    (rows.iter())
        .map(|r| match keys.get(r.index()) {
            Some(key) => key.bind(py).clone(),
            None => PyString::intern(py, r.key()),
        })
        .collect()
}

/// The closed-form rows of one vehicle where every input of the dicts `vehicle`, `soil` and
/// `operating` (in `units`, `"si"` or `"imperial"`; anything else is handed back) is one
/// value: the rows' keys, their values (NaN where refused) and whether the element was
/// taken; `rows` the row keys asked for (None: every row the vehicle gives). None where the
/// general path must take the call: a value this walk does not take, or an element refused
/// while `nan` is false (the general path words its error). Computed with the GIL held: the
/// call takes microseconds.
#[pyfunction]
#[pyo3(signature = (vehicle, soil, operating, units, rows, nan))]
pub fn evaluate_scalars<'py>(
    py: Python<'py>,
    vehicle: &Bound<'py, PyAny>,
    soil: &Bound<'py, PyAny>,
    operating: &Bound<'py, PyAny>,
    units: &Bound<'py, PyAny>,
    rows: Option<Vec<String>>,
    nan: bool,
) -> PyResult<Option<Rows<'py>>> {
    let units = units.cast_exact::<PyString>().ok().map(|u| u.to_cow());
    let (units, system) = match units.as_ref().and_then(|u| u.as_deref().ok()) {
        Some("si") => ("si", UnitSystem::Si),
        Some("imperial") => ("imperial", UnitSystem::Imperial),
        _ => return Ok(None),
    };
    let Some((text, scalars)) = walk([soil, operating, vehicle], units) else {
        return Ok(None);
    };
    let rows = raise(py, rows.as_deref().map(rows_of).transpose())?;
    let columns = (scalars.iter())
        .map(|(part, value)| {
            let column = Column {
                values: value,
                strides: &[],
            };
            (part.clone(), column)
        })
        .collect();
    let scenario_at = |_| parsed(text.clone());
    let columns = Columns {
        shape: &[],
        columns,
        units: system,
        scenario_at: &scenario_at,
    };
    let prepared = prepare(&columns, rows.as_deref()).map_err(|e| columns_failure(&e));
    let prepared = raise(py, prepared)?;
    let given = prepared.rows().to_vec();
    let mut values = vec![0.0; given.len()];
    let mut valid = [false];
    let mut out: Vec<&mut [f64]> = values.chunks_mut(1).collect();
    let done = evaluate_columns_into(prepared, (&mut out, &mut valid), None);
    raise(py, done.map_err(|e| columns_failure(&e)))?;
    if !valid[0] && !nan {
        return Ok(None);
    }
    Ok(Some((
        row_keys(py, &given),
        PyArray1::from_vec(py, values),
        valid[0],
    )))
}
