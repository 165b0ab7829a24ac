//! `risk_cells` and `cell_seed`: the risk analyses of a mobility map's cells
//! (`bekker_study::risk_cells`, each cell `bdtm risk --no-sobol` of its own scenario with its
//! own seed) over NumPy arrays, computed with the GIL released. The package's `bekker.maps`
//! lays the terrain's cells out as these arrays and the results back on the raster.

use bekker_study::{CellSpread, CellStatus, Cells, CellsError};
use numpy::{PyArray1, PyReadonlyArray1};
use pyo3::prelude::*;

use crate::error::{Failure, Result, raise};
use crate::pools::pool;
use crate::risk::risk_failure;
use crate::scenario::Scenario;

/// The seed of the cell whose index in the whole map is `index` (row-major, `iy * nx +
/// ix`), for a map of seed `seed` (`bekker_study::cell_seed`).
#[pyfunction]
pub fn cell_seed(seed: u64, index: u64) -> u64 {
    bekker_study::cell_seed(seed, index)
}

/// What `risk_cells` hands Python: the vehicles, each output of
/// `bekker_study::CellResults::OUTPUTS` (its name and its values, vehicle-major: vehicle v's
/// value at cell c at `v * cells + c`), each cell's status (0 analysed, 1 no data, 2
/// refused for its values, 3 failed in its run), the first refused cell with why and the
/// first failed cell with why.
type CellsOut<'py> = (
    Vec<String>,
    Vec<(&'static str, Bound<'py, PyArray1<f64>>)>,
    Bound<'py, PyArray1<u8>>,
    Option<(usize, String)>,
    Option<(usize, String)>,
);

/// What `check_cells` hands Python: the refused cells, the cells without data and the first
/// refused cell with why.
type CheckOut = (usize, usize, Option<(usize, String)>);

/// The cells' values and spreads, each (PATH, one number a cell), as `Python` hands them.
type CellArrays<'py> = (
    Vec<(String, PyReadonlyArray1<'py, f64>)>,
    Vec<(String, String, PyReadonlyArray1<'py, f64>)>,
);

/// The risk analyses of the cells: `values` each (PATH, one mean a cell), `spreads` each
/// (PATH, "sd" or "cv", one spread a cell), `indices` each cell's index in the whole map
/// (its seed `cell_seed(seed, index)`), every array C-contiguous, read without a copy.
/// `samples` samples a cell without Sobol indices, the cells on one thread (`threads`
/// None) or on a pool of `threads` workers (0: every core).
#[pyfunction]
#[pyo3(signature = (scenario, values, spreads, indices, samples, seed, threads))]
#[allow(clippy::too_many_arguments, reason = "the Python function's arguments")]
pub fn risk_cells<'py>(
    py: Python<'py>,
    scenario: &Scenario,
    values: Vec<(String, PyReadonlyArray1<'py, f64>)>,
    spreads: Vec<(String, String, PyReadonlyArray1<'py, f64>)>,
    indices: PyReadonlyArray1<'py, u64>,
    samples: u64,
    seed: u64,
    threads: Option<usize>,
) -> PyResult<CellsOut<'py>> {
    let arrays = (values, spreads);
    let cells = cells(py, &arrays, &indices)?;
    let results = py.detach(|| analyse(scenario, &cells, (samples, seed), threads));
    let results = raise(py, results)?;
    let status: Vec<u8> = results
        .status
        .iter()
        .map(|s| match s {
            CellStatus::Analysed => 0,
            CellStatus::NoData => 1,
            CellStatus::Refused => 2,
            CellStatus::Failed => 3,
        })
        .collect();
    let outputs = bekker_study::CellResults::OUTPUTS
        .into_iter()
        .zip(results.outputs)
        .map(|(name, values)| (name, PyArray1::from_vec(py, values)))
        .collect();
    Ok((
        results.vehicles,
        outputs,
        PyArray1::from_vec(py, status),
        results.first_refusal,
        results.first_failure,
    ))
}

/// The cells `risk_cells` would refuse for their values and those without data, found
/// without drawing a sample (`bekker_study::check_cells`), with the GIL released: the
/// refused cells, the cells without data and the first refused cell with why (the
/// arguments are `risk_cells`'s).
#[pyfunction]
#[pyo3(signature = (scenario, values, spreads, indices, samples))]
pub fn check_cells<'py>(
    py: Python<'py>,
    scenario: &Scenario,
    values: Vec<(String, PyReadonlyArray1<'py, f64>)>,
    spreads: Vec<(String, String, PyReadonlyArray1<'py, f64>)>,
    indices: PyReadonlyArray1<'py, u64>,
    samples: u64,
) -> PyResult<CheckOut> {
    let arrays = (values, spreads);
    let cells = cells(py, &arrays, &indices)?;
    let check = py.detach(|| {
        bekker_study::check_cells(&scenario.scenario, &scenario.uncertainty, &cells, samples)
            .map_err(cells_failure)
    });
    let check = raise(py, check)?;
    Ok((
        check.count(CellStatus::Refused),
        check.count(CellStatus::NoData),
        check.first_refusal,
    ))
}

/// The `Cells` of Python's arrays, read without a copy, else the error naming the array
/// that is not C-contiguous or the spread kind that is neither "sd" nor "cv".
fn cells<'a>(
    py: Python<'_>,
    (values, spreads): &'a CellArrays<'_>,
    indices: &'a PyReadonlyArray1<'_, u64>,
) -> PyResult<Cells<'a>> {
    let mut cell_values = Vec::with_capacity(values.len());
    for (key, array) in values {
        cell_values.push((key.as_str(), contiguous(py, key, array)?));
    }
    let mut cell_spreads = Vec::with_capacity(spreads.len());
    for (key, kind, array) in spreads {
        let kind = match kind.as_str() {
            "sd" => CellSpread::Sd,
            "cv" => CellSpread::Cv,
            other => {
                let message = format!("{key}: spread kind {other:?}: expected \"sd\" or \"cv\"");
                return Err(Failure::input(message, key.clone()).into_py_err(py));
            }
        };
        cell_spreads.push((key.as_str(), kind, contiguous(py, key, array)?));
    }
    let indices = raise(
        py,
        indices
            .as_slice()
            .map_err(|e| Failure::input(format!("indices: {e}"), "indices")),
    )?;
    Ok(Cells {
        values: cell_values,
        spreads: cell_spreads,
        indices,
    })
}

/// `array`'s values, read without a copy, or the error naming `key` of an array that is not
/// C-contiguous.
fn contiguous<'a>(
    py: Python<'_>,
    key: &str,
    array: &'a PyReadonlyArray1<'_, f64>,
) -> PyResult<&'a [f64]> {
    raise(
        py,
        array
            .as_slice()
            .map_err(|e| Failure::input(format!("{key}: {e}"), key.to_owned())),
    )
}

/// The cells' analyses on one thread of their own (`threads` None) or on the pool of
/// `threads` workers.
fn analyse(
    scenario: &Scenario,
    cells: &Cells<'_>,
    run: (u64, u64),
    threads: Option<usize>,
) -> Result<bekker_study::CellResults> {
    let pool = match threads {
        Some(_) => pool(threads)?,
        // A pool of one for this call alone: a call from each of several Python threads (a
        // Dask worker's) runs on its own thread, where a shared pool of one would queue them.
        None => rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .map(std::sync::Arc::new)
            .map(Some)
            .map_err(|e| Failure::input(format!("cannot start a thread: {e}"), "threads"))?,
    };
    bekker_study::risk_cells(
        &scenario.scenario,
        &scenario.uncertainty,
        cells,
        run,
        pool.as_deref(),
    )
    .map_err(cells_failure)
}

/// The failure of a map's cells that no cell can run: the input it names, or the risk
/// analysis's own.
fn cells_failure(e: CellsError) -> Failure {
    match e {
        CellsError::Length { ref input, .. } | CellsError::Input { ref input, .. } => {
            Failure::input(e.to_string(), input.clone())
        }
        CellsError::Risk(e) => risk_failure(&e),
        other => Failure::input(other.to_string(), "terrain"),
    }
}

/// The catalogue soil `name`'s values in the unit system of `scenario`, as the JSON object of
/// a scenario file's `[soil]` table (bekker-files' `convert_scenario`, which writes a
/// catalogue entry's values out, the paper's K1 and K2 with them, each converted number the
/// shortest decimal within its tolerance of the exact conversion): what a map's soil class
/// that names a catalogue soil sets.
#[pyfunction]
pub fn catalogue_soil(py: Python<'_>, name: &str, scenario: &Scenario) -> PyResult<String> {
    let units = scenario.scenario.units;
    let tree = serde_json::json!({ "units": units.as_str(), "soil": { "catalogue": name } });
    // The catalogue's names, from its JSON (`bdtm soils --format json`'s entries).
    let names: Vec<String> = serde_json::to_value(bekker_report::Catalogue)
        .ok()
        .and_then(|v| v.as_array().cloned())
        .unwrap_or_default()
        .iter()
        .filter_map(|e| e["name"].as_str().map(str::to_owned))
        .collect();
    let soil = if names.iter().any(|n| n == name) {
        bekker_files::convert_scenario(&tree, units, true)
            .map_err(|e| Failure::input(e.to_string(), "soil_class"))
            .map(|mut tree| {
                if let Some(soil) = tree["soil"].as_object_mut() {
                    soil.remove("catalogue");
                }
                tree["soil"].to_string()
            })
    } else {
        Err(Failure::input(
            format!(
                "no catalogue soil named {name:?}: the catalogue has {}",
                names.join(", ")
            ),
            "soil_class",
        ))
    };
    raise(py, soil)
}
