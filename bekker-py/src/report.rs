//! `run`: a scenario's report, as `bdtm run` makes it (`bdtm/src/cli/run.rs`).

use bekker_report::{SPREADSHEET_PEAK_STEP, evaluate};
use bekker_shear::PeakRule;
use pyo3::prelude::*;

use crate::error::{Failure, Result, json_text, raise};
use crate::scenario::Scenario;

/// A scenario's report: per vehicle its rows (pressure, sinkage, resistances, pulls, DP/W,
/// the WES indices, …) and verdicts, with the scenario's notes. The package's `Report`
/// wraps it; its renderings are the command's own.
#[pyclass(frozen, module = "bekker._bekker")]
pub struct Report {
    report: bekker_report::Report,
}

#[pymethods]
impl Report {
    /// The report as `bdtm run FILE --format json` prints it.
    fn json(&self, py: Python<'_>) -> PyResult<String> {
        raise(py, json_text(&self.report))
    }

    /// The report as `bdtm run FILE` prints it: the spreadsheet's text table.
    fn table(&self) -> String {
        self.report.render_text()
    }

    /// The report as `bdtm run FILE --format markdown` prints it.
    fn markdown(&self) -> String {
        self.report.render_markdown()
    }

    /// The report as `bdtm run FILE --format csv` prints it.
    fn csv(&self) -> String {
        self.report.render_csv()
    }

    /// The report as the calculator page shows it: an HTML fragment (`POST
    /// /api/evaluate?format=html`).
    fn html(&self) -> String {
        self.report.render_html()
    }
}

/// The scenario with the peak rule `peak` names, as `bdtm run --peak` sets it: None or
/// "analytic" is the analytic peak S_m of eq. 7 (the model's), "spreadsheet" the tabulated
/// peak of the paper's spreadsheet (a step of [`SPREADSHEET_PEAK_STEP`]).
pub fn with_peak(scenario: &Scenario, peak: Option<&str>) -> Result<bekker_report::Scenario> {
    let mut model = scenario.scenario.clone();
    match peak.unwrap_or("analytic") {
        "analytic" => {}
        "spreadsheet" => {
            model.operating = model.operating.with_peak_rule(PeakRule::Tabulated {
                step: SPREADSHEET_PEAK_STEP,
            });
        }
        other => {
            return Err(Failure::input(
                format!(
                    "peak = {other:?} is out of range: allowed \"analytic\" or \"spreadsheet\""
                ),
                "peak",
            ));
        }
    }
    Ok(model)
}

/// Evaluates `scenario` (with the peak rule `peak`: None or "analytic", or "spreadsheet")
/// into its report. Raises `bekker.InputError` when the model refuses it, with the message
/// `bdtm run` prints (values in the scenario's units) and the field it is about.
#[pyfunction]
#[pyo3(signature = (scenario, peak = None))]
pub fn run(py: Python<'_>, scenario: &Scenario, peak: Option<&str>) -> PyResult<Report> {
    let model = raise(py, with_peak(scenario, peak))?;
    let result = py.detach(|| {
        evaluate(&model)
            .map(|report| Report { report })
            .map_err(|e| Failure::input(e.in_units(model.units), e.field(&model)))
    });
    raise(py, result)
}
