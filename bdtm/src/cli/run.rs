//! `bdtm` and `bdtm run`: a scenario's report in one of the four formats.

use std::path::{Path, PathBuf};

use bekker_report::{Report, SPREADSHEET_PEAK_STEP, Scenario, evaluate};
use bekker_shear::PeakRule;

use super::args::{CatalogueFormat, Format, OutputArgs, Peak};
use super::output::{Failure, in_file, json_text, load, not_an_input};

/// The report of the paper's spreadsheet case, and where it goes.
pub(crate) fn golden(args: &OutputArgs) -> Result<(String, Option<PathBuf>), Failure> {
    let scenario = Scenario::spreadsheet().map_err(|e| Failure::Input(e.to_string()))?;
    Ok((report(scenario, args)?, args.output.clone()))
}

/// The report of the scenario file at `path`, and where it goes.
pub(crate) fn run(path: &Path, args: &OutputArgs) -> Result<(String, Option<PathBuf>), Failure> {
    if let Some(output) = &args.output {
        not_an_input(output, &[path])?;
    }
    let text = report(load(path)?, args).map_err(|f| in_file(Some(path), f))?;
    Ok((text, args.output.clone()))
}

/// The soil catalogue as a table or as JSON.
pub(crate) fn soils(format: CatalogueFormat) -> Result<(String, Option<PathBuf>), Failure> {
    let text = match format {
        CatalogueFormat::Table => bekker_report::render_catalogue(),
        CatalogueFormat::Json => json_text(&bekker_report::Catalogue)?,
    };
    Ok((text, None))
}

/// The scenario with the peak rule `peak` asks for.
pub(crate) fn with_peak(mut scenario: Scenario, peak: Peak) -> Scenario {
    if peak == Peak::Spreadsheet {
        scenario.operating = scenario.operating.with_peak_rule(PeakRule::Tabulated {
            step: SPREADSHEET_PEAK_STEP,
        });
    }
    scenario
}

fn report(scenario: Scenario, args: &OutputArgs) -> Result<String, Failure> {
    let scenario = with_peak(scenario, args.peak);
    let report = evaluate(&scenario).map_err(|e| Failure::Input(e.in_units(scenario.units)))?;
    render(&report, args.resolved_format()?)
}

fn render(report: &Report, format: Format) -> Result<String, Failure> {
    Ok(match format {
        Format::Table => report.render_text(),
        Format::Markdown => report.render_markdown(),
        Format::Csv => report.render_csv(),
        Format::Json => json_text(report)?,
    })
}
