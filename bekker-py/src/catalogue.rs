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
/// scenario's units, led once by the chart's name. The one vehicle of a per-vehicle chart
/// is named as the caller's vehicle `index`.
fn chart_failure(
    kind: ChartKind,
    error: &ChartError,
    model: &bekker_report::Scenario,
    index: usize,
) -> Failure {
    let (message, field) = match error {
        ChartError::Report(e) => (e.in_units(model.units), e.field(model)),
        other => (other.to_string(), "vehicle".to_owned()),
    };
    let per_vehicle = matches!(kind, ChartKind::TractiveForce | ChartKind::WheelVsSlip);
    let field = match field.strip_prefix("vehicle[0]") {
        Some(rest) if per_vehicle => format!("vehicle[{index}]{rest}"),
        _ => field,
    };
    let message = if message.starts_with(kind.name()) {
        message
    } else {
        format!("{}: {message}", kind.name())
    };
    Failure::input(message, field)
}

/// The one-vehicle scenario of a chart with a file per vehicle (tractive-force,
/// wheel-vs-slip): the vehicle `index` alone, as the calculator draws it (a call pays for the
/// one chart it gets); for a chart of every vehicle, the scenario itself, `index` 0.
fn charted(
    kind: ChartKind,
    mut model: bekker_report::Scenario,
    index: usize,
) -> Result<bekker_report::Scenario> {
    let count = model.vehicles.len();
    if matches!(kind, ChartKind::TractiveForce | ChartKind::WheelVsSlip) {
        if index >= count {
            return Err(Failure::input(
                format!(
                    "index = {index} is out of range: {} draws a chart per vehicle, index 0 to {} for this scenario",
                    kind.name(),
                    count.saturating_sub(1)
                ),
                "index",
            ));
        }
        let vehicle = model.vehicles.swap_remove(index);
        model.vehicles = vec![vehicle];
    } else if index != 0 {
        return Err(Failure::input(
            format!(
                "index = {index} is out of range: {} is one chart of every vehicle, index 0",
                kind.name()
            ),
            "index",
        ));
    }
    Ok(model)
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
    let prepared = chart_kind(kind).and_then(|kind| {
        let model = charted(kind, with_peak(scenario, peak)?, index)?;
        Ok((kind, model))
    });
    let (kind, model) = raise(py, prepared)?;
    let result = py.detach(|| {
        let files = draw(&model, kind).map_err(|e| chart_failure(kind, &e, &model, index))?;
        files.into_iter().next().map(|file| file.svg).ok_or_else(|| {
            Failure::input(
                format!(
                    "{}: no chart to draw for vehicle {index} (wheel-vs-slip needs a wheeled vehicle with a diameter on a soil with shear_modulus_k)",
                    kind.name()
                ),
                format!("vehicle[{index}]"),
            )
        })
    });
    raise(py, result)
}
