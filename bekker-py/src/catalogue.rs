//! `soils` and `chart`: the soil catalogue as `bdtm soils --format json` prints it, and a
//! chart as `bdtm chart KIND` draws it (`bdtm/src/cli/run.rs`, `bdtm/src/cli/chart.rs`).

use bekker_charts::{ChartError, ChartKind, chart as draw};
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

/// Why the chart could not be drawn, as `bdtm chart` says it: a report's error in the
/// scenario's units, led once by the chart's name.
fn chart_failure(kind: ChartKind, error: &ChartError, model: &bekker_report::Scenario) -> Failure {
    let (message, field) = match error {
        ChartError::Report(e) => (e.in_units(model.units), e.field(model)),
        other => (other.to_string(), "vehicle".to_owned()),
    };
    let message = if message.starts_with(kind.name()) {
        message
    } else {
        format!("{}: {message}", kind.name())
    };
    Failure::input(message, field)
}

/// The SVG of the chart `kind` (dpw-vs-k, tractive-force, tractive-effort-vs-slip,
/// dp-vs-slip, wheel-vs-slip) of `scenario`, as `bdtm chart KIND FILE --out DIR` writes it;
/// for a chart with a file per vehicle (tractive-force, wheel-vs-slip), the file `index`
/// in the order `bdtm chart` writes them (wheel-vs-slip draws only the wheeled vehicles
/// with a diameter, on a soil with Janosi's K). `peak` as for `run`.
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
        let files = draw(&model, kind).map_err(|e| chart_failure(kind, &e, &model))?;
        let count = files.len();
        files.into_iter().nth(index).map(|file| file.svg).ok_or_else(|| {
            let message = match count {
                0 => format!(
                    "{}: no chart to draw (wheel-vs-slip needs a wheeled vehicle with a diameter on a soil with shear_modulus_k)",
                    kind.name()
                ),
                1 => format!(
                    "index = {index} is out of range: {} draws one chart for this scenario, index 0",
                    kind.name()
                ),
                n => format!(
                    "index = {index} is out of range: {} draws {n} charts for this scenario, index 0 to {}",
                    kind.name(),
                    n - 1
                ),
            };
            Failure::input(message, "index")
        })
    });
    raise(py, result)
}
