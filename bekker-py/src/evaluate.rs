//! `evaluate`: the closed-form rows of one vehicle over NumPy arrays broadcast together
//! (`bekker_study::evaluate_columns` on the batch kernel), computed with the GIL released.
//!
//! The package's Python side flattens the three dicts into a scenario file's tree of the
//! scalar values (`template`, JSON) and one column per array (its key, its values as a
//! C-contiguous float64 array, read here without a copy, and its strides over the broadcast
//! shape). An element's scenario is the template with the columns' values at that element
//! written in, read by the scenario reader of `bdtm run`; so a refused element's message is
//! the reader's (or the report's) for that element's scenario, with the element's index.

use bekker_files::{FileFormat, ScenarioError, parse_scenario};
use bekker_report::{Row, Scenario, SoilField, UnitSystem};
use bekker_study::{Column, Columns, ColumnsError, Part, Prepared, evaluate_columns_into, prepare};
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArrayDyn, PyUntypedArrayMethods};
use pyo3::prelude::*;
use std::sync::Mutex;

use serde_json::{Map, Value};

use crate::error::{Failure, Result, raise};

/// What a lane's key holds in an element's scenario while the lanes set their own values:
/// values every soil takes (kc and kφ not both 0, K2 ≥ 1), so that an element's own lane
/// values out of range refuse that element alone.
pub(crate) fn placeholder(field: &SoilField) -> f64 {
    match field {
        SoilField::Cohesion | SoilField::FrictionAngleDeg => 0.0,
        _ => 1.0,
    }
}

/// One input given as an array: its key (`soil.kphi`, `vehicle.wes.horsepower`), its
/// values and its strides over the broadcast shape, in elements.
struct Input<'a> {
    key: String,
    part: Part,
    values: &'a [f64],
    strides: Vec<usize>,
    /// The array's own shape, for an element's index in it.
    own_shape: Vec<usize>,
}

/// The scalar inputs as a scenario file's tree, the array inputs, and the broadcast shape.
struct Inputs<'a> {
    template: Value,
    inputs: Vec<Input<'a>>,
    /// The template's numbers that lanes or loadings set, taken out of it, with the part
    /// each plays.
    scalars: Vec<(String, Part, [f64; 1])>,
    shape: Vec<usize>,
    units: UnitSystem,
}

impl Inputs<'_> {
    /// The broadcast index of element `e` (C order).
    fn index(&self, mut e: usize) -> Vec<usize> {
        let mut index = vec![0; self.shape.len()];
        for (i, &d) in index.iter_mut().zip(&self.shape).rev() {
            *i = e % d.max(1);
            e /= d.max(1);
        }
        index
    }

    /// Input `c`'s value at the broadcast index `index`.
    fn value(&self, c: usize, index: &[usize]) -> f64 {
        let input = &self.inputs[c];
        let at: usize = index.iter().zip(&input.strides).map(|(i, s)| i * s).sum();
        input.values[at]
    }

    /// The scenario file's tree of element `e`: the template with every array's value
    /// there, the lanes' at a placeholder where `lanes` is false.
    fn tree(&self, e: usize, lanes: bool) -> Value {
        let index = self.index(e);
        let arrays =
            (self.inputs.iter().enumerate()).map(|(c, i)| (&i.key, &i.part, self.value(c, &index)));
        let scalars = (self.scalars.iter()).map(|(key, part, [value])| (key, part, *value));
        let mut tree = self.template.clone();
        for (key, part, value) in arrays.chain(scalars) {
            let value = match part {
                Part::Lane(field) if !lanes => placeholder(field),
                _ => value,
            };
            set(&mut tree, key, value);
        }
        tree
    }

    /// The scenario of element `e` as the reader reads it.
    fn scenario(&self, e: usize, lanes: bool) -> std::result::Result<Scenario, ScenarioError> {
        parse_scenario(&self.tree(e, lanes).to_string(), FileFormat::Json)
    }
}

/// Writes `value` at `key` (`soil.kphi`, `vehicle.wes.horsepower`: the vehicle is the tree's
/// one vehicle) into `tree`, making the tables on the way.
fn set(tree: &mut Value, key: &str, value: f64) {
    let mut parts = key.split('.');
    let Some(table) = parts.next() else {
        return;
    };
    let mut at = match (table, tree.get_mut(table)) {
        ("vehicle", Some(Value::Array(list))) => list.first_mut(),
        (_, Some(node)) => Some(node),
        _ => None,
    };
    let keys: Vec<&str> = parts.collect();
    for (i, part) in keys.iter().enumerate() {
        let Some(Value::Object(map)) = at else {
            return;
        };
        if i + 1 == keys.len() {
            map.insert((*part).to_owned(), Value::from(value));
            return;
        }
        at = Some(
            map.entry((*part).to_owned())
                .or_insert_with(|| Value::Object(Map::new())),
        );
    }
}

/// The unit system of the template's `units`.
fn units_of(template: &Value) -> UnitSystem {
    match template.get("units").and_then(Value::as_str) {
        Some("si") => UnitSystem::Si,
        _ => UnitSystem::Imperial,
    }
}

/// The rows asked for, by key.
pub(crate) fn rows_of(keys: &[String]) -> Result<Vec<Row>> {
    keys.iter()
        .map(|key| {
            Row::from_key(key).filter(|r| !r.is_iterative()).ok_or_else(|| {
                let names: Vec<&str> = Row::ALL.iter().map(|r| r.key()).collect();
                let hint = bekker_report::suggestion(key, &names)
                    .map_or_else(String::new, |s| format!("; did you mean {s:?}?"));
                Failure::input(
                    format!(
                        "rows: {key:?} is not a closed-form row{hint} (evaluate gives the batch kernel's rows; bekker.run gives every row)"
                    ),
                    "rows",
                )
            })
        })
        .collect()
}

/// The element's index in an input's own array (its axes aligned to the shape's last).
fn own_index(inputs: &Inputs<'_>, c: usize, index: &[usize]) -> Vec<usize> {
    let own = &inputs.inputs[c].own_shape;
    let tail = &index[index.len().saturating_sub(own.len())..];
    (tail.iter().zip(own))
        .map(|(&i, &d)| if d == 1 { 0 } else { i })
        .collect()
}

/// `index` as Python prints it: `[17]`, `[3, 4]`.
fn shown(index: &[usize]) -> String {
    let parts: Vec<String> = index.iter().map(usize::to_string).collect();
    format!("[{}]", parts.join(", "))
}

/// The first array input whose value at element `e` is NaN or infinite, as the reader words
/// one in a file (`soil.kphi = NaN is out of range: allowed a finite number`), with the
/// element's index in the input's own array: the element's scenario, as JSON, could only
/// hold it as null.
fn non_finite(inputs: &Inputs<'_>, e: usize) -> Option<Failure> {
    let index = inputs.index(e);
    let c = (0..inputs.inputs.len()).find(|&c| !inputs.value(c, &index).is_finite())?;
    let (key, value) = (&inputs.inputs[c].key, inputs.value(c, &index));
    let own = shown(&own_index(inputs, c, &index));
    let message = format!("{key}{own} = {value} is out of range: allowed a finite number");
    Some(Failure::input(message, key.clone()))
}

/// Why element `e` is refused: its scenario's error from the reader, or the report's; the
/// key named as the dicts name it (`vehicle.width`, not `vehicle[0]`) and the element's
/// index in the input's own array where the key is an array, else in the broadcast shape.
fn element_failure(inputs: &Inputs<'_>, e: usize) -> Failure {
    if let Some(failure) = non_finite(inputs, e) {
        return failure;
    }
    let (message, field, name) = match inputs.scenario(e, true) {
        Err(error) => {
            let name = vehicle_name(&inputs.template);
            (error.to_string(), error.path(), name)
        }
        Ok(scenario) => match bekker_report::evaluate(&scenario) {
            Err(error) => {
                let name = scenario.vehicles.first().map(|v| v.name().to_owned());
                (error.to_string(), error.field(&scenario), name)
            }
            Ok(_) => (
                "the batch kernel's rows refuse it where the report takes it".to_owned(),
                "(element)".to_owned(),
                None,
            ),
        },
    };
    let mut message = match name {
        Some(name) => message.replace(&format!("vehicle[0] ({name:?})"), "vehicle"),
        None => message,
    };
    let field = field.replacen("vehicle[0]", "vehicle", 1);
    let index = inputs.index(e);
    let column = inputs.inputs.iter().position(|i| i.key == field);
    match column {
        Some(c) if message.starts_with(&field) => {
            let own = shown(&own_index(inputs, c, &index));
            message.insert_str(field.len(), &own);
        }
        _ if !inputs.shape.is_empty() => {
            message.push_str(&format!(
                " (at {} of the inputs broadcast together)",
                shown(&index)
            ));
        }
        _ => {}
    }
    Failure::input(message, field)
}

/// The vehicle's name in the template, as the reader names it in messages.
fn vehicle_name(template: &Value) -> Option<String> {
    let vehicle = template.get("vehicle")?.get(0)?;
    vehicle.get("name")?.as_str().map(str::to_owned)
}

/// The numbers of the template that the lanes or a loading set (a soil value the kernel
/// reads, an operating or vehicle PATH), taken out of it as columns of one value: an
/// element's scenario is then the same whatever those values are, so that calls that
/// change only them read it once (`PARSED`), and kc and kφ given in SI convert with each
/// element's n where n is a column.
fn scalar_columns(template: &mut Value) -> Vec<(String, Part, [f64; 1])> {
    let mut taken = Vec::new();
    for table in ["soil", "operating"] {
        if let Some(Value::Object(map)) = template.get_mut(table) {
            take_numbers(table, map, &mut taken);
        }
    }
    let vehicle = template.get_mut("vehicle").and_then(|v| v.get_mut(0));
    if let Some(Value::Object(map)) = vehicle {
        take_numbers("vehicle", map, &mut taken);
    }
    taken
}

/// The numbers of `map` (the table `table`) whose key a lane or a loading sets, removed.
fn take_numbers(
    table: &str,
    map: &mut Map<String, Value>,
    taken: &mut Vec<(String, Part, [f64; 1])>,
) {
    let keys: Vec<String> = map.keys().cloned().collect();
    for key in keys {
        let path = format!("{table}.{key}");
        let number = map.get(&key).and_then(Value::as_f64);
        let part = Part::of(&path);
        if let (Some(v), Part::Lane(_) | Part::Path(_)) = (number, &part) {
            map.remove(&key);
            taken.push((path, part, [v]));
        }
    }
}

/// The scenarios read last, by the text of their tree: the reader is most of a call on a
/// few elements, and a study calls again and again with the same scenario.
static PARSED: Mutex<Vec<(String, Scenario)>> = Mutex::new(Vec::new());

/// How many scenarios `PARSED` keeps.
const PARSED_KEPT: usize = 8;

/// The scenario of the text `text` (a scenario file's JSON), from `PARSED` where it was read
/// lately; None where the reader refuses it.
pub(crate) fn parsed(text: String) -> Option<Scenario> {
    if let Ok(kept) = PARSED.lock()
        && let Some((_, scenario)) = kept.iter().find(|(t, _)| *t == text)
    {
        return Some(scenario.clone());
    }
    let scenario = parse_scenario(&text, FileFormat::Json).ok()?;
    if let Ok(mut kept) = PARSED.lock() {
        kept.insert(0, (text, scenario.clone()));
        kept.truncate(PARSED_KEPT);
    }
    Some(scenario)
}

/// A layout or set-up error of the columns, as the package raises it.
pub(crate) fn columns_failure(error: &ColumnsError) -> Failure {
    match error {
        ColumnsError::BearingCapacity => {
            Failure::input(error.to_string(), "operating.bearing_capacity")
        }
        ColumnsError::NotGiven { .. } => Failure::input(error.to_string(), "rows"),
        other => Failure::input(other.to_string(), "(arrays)"),
    }
}

/// The columns of the inputs: each array's, and a one-value column of each number a lane
/// or a loading sets.
fn columns_of<'a>(inputs: &'a Inputs<'_>, zeros: &'a [usize]) -> Vec<(Part, Column<'a>)> {
    let arrays = inputs.inputs.iter().map(|i| {
        let column = Column {
            values: i.values,
            strides: &i.strides,
        };
        (i.part.clone(), column)
    });
    let scalars = inputs.scalars.iter().map(|(_, part, value)| {
        let column = Column {
            values: value,
            strides: zeros,
        };
        (part.clone(), column)
    });
    arrays.chain(scalars).collect()
}

/// The rows of every element into `out` (a row a slice) and `valid`, or the first refused
/// element's error where `nan` is false.
fn compute(
    inputs: &Inputs<'_>,
    prepared: Prepared<'_, '_>,
    (out, valid): (&mut [&mut [f64]], &mut [bool]),
    (threads, nan): (Option<usize>, bool),
) -> Result<()> {
    // A pool only where there is more than one task's work (a scalar call stays cheap).
    let pool = if valid.len() > 2048 {
        crate::pools::pool(threads)?
    } else {
        None
    };
    evaluate_columns_into(prepared, (out, valid), pool.as_deref())
        .map_err(|e| columns_failure(&e))?;
    if !nan && let Some(e) = first_refused(valid) {
        // The first refused element's own scenario says why (the reader's or the report's
        // message), built with its lane values, which the columns' scenarios leave out.
        return Err(element_failure(inputs, e));
    }
    Ok(())
}

/// The first element not taken, found 256 elements at a time by a fold without an early
/// exit, which the compiler vectorises (a plain `position` took 0.33 ms of a 42 ms call on
/// 10^6 elements, on the calling thread after the others had ended).
fn first_refused(valid: &[bool]) -> Option<usize> {
    const BLOCK: usize = 256;
    let block = (valid.chunks(BLOCK)).position(|c| !c.iter().fold(true, |all, &v| all & v))?;
    let start = block * BLOCK;
    valid[start..].iter().position(|v| !v).map(|i| start + i)
}

/// What `evaluate` hands Python: the rows' keys, their values (one block: a row an index of
/// its first axis) and whether each element was taken.
type Rows<'py> = (
    Vec<&'static str>,
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray1<bool>>,
);

/// The closed-form rows of one vehicle over the broadcast inputs: `template` the JSON of a
/// one-vehicle scenario file of the scalar inputs, `columns` each array input's key, values
/// (C-contiguous float64) and strides (elements, 0 along broadcast axes) over `shape`;
/// `rows` the row keys asked for (None: every row the vehicle gives). Returns the rows'
/// keys, their values in C order, a row after another (NaN where refused), and whether each
/// element was taken; where `nan` is
/// false, the first refused element's error is raised instead. The GIL is released while it
/// computes, on `threads` workers (None: rayon's global pool; 0: every core).
#[pyfunction]
#[pyo3(signature = (template, columns, shape, rows, threads, nan))]
pub fn evaluate<'py>(
    py: Python<'py>,
    template: &str,
    columns: Vec<(String, PyReadonlyArrayDyn<'py, f64>, Vec<usize>)>,
    shape: Vec<usize>,
    rows: Option<Vec<String>>,
    threads: Option<usize>,
    nan: bool,
) -> PyResult<Rows<'py>> {
    let template: Value = raise(
        py,
        serde_json::from_str(template).map_err(|e| Failure::input(e.to_string(), "(inputs)")),
    )?;
    let mut inputs = Vec::with_capacity(columns.len());
    for (key, array, strides) in &columns {
        let values = array
            .as_slice()
            .map_err(|e| Failure::input(format!("{key}: {e}"), key.clone()).into_py_err(py))?;
        inputs.push(Input {
            part: Part::of(key),
            key: key.clone(),
            values,
            strides: strides.clone(),
            own_shape: array.shape().to_vec(),
        });
    }
    let rows = raise(py, rows.as_deref().map(rows_of).transpose())?;
    let mut template = template;
    let scalars = scalar_columns(&mut template);
    let inputs = Inputs {
        units: units_of(&template),
        template,
        inputs,
        scalars,
        shape,
    };
    let zeros = vec![0; inputs.shape.len()];
    let scenario_at = |e: usize| parsed(inputs.tree(e, false).to_string());
    let columns = Columns {
        shape: &inputs.shape,
        columns: columns_of(&inputs, &zeros),
        units: inputs.units,
        scenario_at: &scenario_at,
    };
    let prepared = py.detach(|| prepare(&columns, rows.as_deref()));
    let prepared = raise(py, prepared.map_err(|e| columns_failure(&e)))?;
    let given = prepared.rows().to_vec();
    let n: usize = inputs.shape.iter().product();
    // NumPy's own allocator (which maps large arrays in huge pages) holds the rows: one
    // block, a row an index of its first axis, the spare of an earlier call where there is
    // one of these dimensions that nothing else holds.
    let block = crate::spare::block(py, given.len(), n)?;
    let flags = crate::spare::zeros::<bool, numpy::Ix1>(py, &[n])?;
    {
        // Both arrays are new or checked by `spare::block`, so neither borrow can fail; were
        // one to, the call says so rather than panic.
        let unwritable = || Failure::input("cannot write the rows' arrays", "(output)");
        let (Ok(mut values), Ok(mut valid)) = (block.try_readwrite(), flags.try_readwrite()) else {
            return Err(unwritable().into_py_err(py));
        };
        let (Ok(values), Ok(valid)) = (values.as_slice_mut(), valid.as_slice_mut()) else {
            return Err(unwritable().into_py_err(py));
        };
        let mut out: Vec<&mut [f64]> = values.chunks_mut(n.max(1)).collect();
        // With no element there are no chunks: each row is then empty.
        out.resize_with(given.len(), Default::default);
        let done = py.detach(|| compute(&inputs, prepared, (&mut out, valid), (threads, nan)));
        raise(py, done)?;
    }
    let keys: Vec<&'static str> = given.iter().map(|r| r.key()).collect();
    Ok((keys, block, flags))
}
