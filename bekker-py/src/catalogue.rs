//! `soils` and `chart`: the soil catalogue as `bdtm soils --format json` prints it, and a
//! chart as `bdtm chart KIND` draws it (`bdtm/src/cli/run.rs`, `bdtm/src/cli/chart.rs`).

use bekker_charts::{ChartKind, chart_of_vehicle};
use pyo3::prelude::*;

use crate::error::{Failure, Result, json_text, raise};
use crate::report::with_peak;
use crate::scenario::Scenario;

/// The soil catalogue: the JSON of `bdtm soils --format json` (each entry's values in their
/// published units, with those units and the source).
#[pyfunction]
pub fn soils(py: Python<'_>) -> PyResult<String> {
    raise(py, json_text(&bekker_report::Catalogue))
}

/// The chart kind a `kind` argument names (`bdtm chart`'s names).
fn chart_kind(kind: &str) -> Result<ChartKind> {
    ChartKind::from_name(kind).ok_or_else(|| {
        let names: Vec<&str> = ChartKind::ALL.iter().map(|k| k.name()).collect();
        Failure::input(
            format!(
                "kind = {kind:?} is out of range: allowed {}",
                names.join(", ")
            ),
            "kind",
        )
    })
}

/// The SVG of the chart `kind` (dpw-vs-k, tractive-force, tractive-effort-vs-slip,
/// dp-vs-slip, wheel-vs-slip) of `scenario`, the file `bdtm chart KIND FILE --out DIR`
/// writes; for a chart with a file per vehicle (tractive-force, wheel-vs-slip), that of the
/// vehicle `index` (wheel-vs-slip draws only a wheeled vehicle with a diameter, on a soil
/// with Janosi's K). `peak` as for `run`.
#[pyfunction]
#[pyo3(signature = (kind, scenario, index = 0, peak = None))]
pub fn chart(
    py: Python<'_>,
    kind: &str,
    scenario: &Scenario,
    index: usize,
    peak: Option<&str>,
) -> PyResult<String> {
    let prepared = chart_kind(kind).and_then(|kind| Ok((kind, with_peak(scenario, peak)?)));
    let (kind, model) = raise(py, prepared)?;
    let result = py.detach(|| {
        chart_of_vehicle(&model, kind, index)
            .map(|file| file.svg)
            .map_err(|e| Failure::input(e.message(kind, model.units), e.field(&model)))
    });
    raise(py, result)
}
