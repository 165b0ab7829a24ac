//! `bdtm chart`: BDTM's charts as SVG files, each with the CSV of its points.

use std::path::PathBuf;

use bekker_charts::{ChartError, ChartKind, chart};
use bekker_report::{Scenario, UnitSystem};

use super::args::ChartArgs;
use super::output::{Failure, emit, in_file, load, not_an_input};
use super::run::with_peak;

/// Why the chart `kind` could not be drawn, as the command line and the calculator say it:
/// a report's error in the scenario's units, led once by the chart's name.
pub(crate) fn chart_failure(kind: ChartKind, error: &ChartError, units: UnitSystem) -> String {
    let message = match error {
        ChartError::Report(e) => e.in_units(units),
        other => other.to_string(),
    };
    if message.starts_with(kind.name()) {
        message
    } else {
        format!("{}: {message}", kind.name())
    }
}

/// Draws the charts `args` asks for into `args.out`; the text is the list of files written.
pub(crate) fn charts(args: &ChartArgs) -> Result<(String, Option<PathBuf>), Failure> {
    let path = args.scenario.as_deref();
    let scenario = match path {
        Some(path) => load(path)?,
        None => Scenario::spreadsheet().map_err(|e| Failure::Input(e.to_string()))?,
    };
    let scenario = with_peak(scenario, args.peak);
    let out = &args.out;
    std::fs::create_dir_all(out)
        .map_err(|e| Failure::Io(format!("cannot create {}: {e}", out.display())))?;
    let mut written = String::new();
    let kinds = args.kind.kinds();
    let mut failed = Vec::new();
    for &kind in &kinds {
        let files = match chart(&scenario, kind) {
            Ok(files) => files,
            Err(e) => {
                let message = chart_failure(kind, &e, scenario.units);
                let failure = in_file(path, Failure::Input(message));
                if kinds.len() == 1 {
                    return Err(failure);
                }
                // One chart's trouble does not stop the others: it is reported, and the
                // command fails once they are drawn.
                if let Failure::Input(message) = &failure {
                    eprintln!("bdtm: error: {message}");
                }
                failed.push(kind.name());
                continue;
            }
        };
        if files.is_empty() && kind == ChartKind::WheelVsSlip {
            let why = "no wheeled vehicle with a diameter on a soil with shear_modulus_k, so no Wong-Reece wheel to draw";
            if kinds.len() == 1 {
                return Err(in_file(
                    path,
                    Failure::Input(format!("wheel-vs-slip: {why}")),
                ));
            }
            written.push_str(&format!("skipped wheel-vs-slip: {why}\n"));
        }
        for file in files {
            for (extension, text) in [("svg", &file.svg), ("csv", &file.csv)] {
                let target = out.join(format!("{}.{extension}", file.stem));
                if let Some(path) = path {
                    not_an_input(&target, &[path])?;
                }
                emit(text, Some(&target))?;
                written.push_str(&format!("wrote {}\n", target.display()));
            }
        }
    }
    if !failed.is_empty() {
        emit(&written, None)?;
        return Err(Failure::Input(format!(
            "{} of {} charts could not be drawn: {} (the others are written)",
            failed.len(),
            kinds.len(),
            failed.join(", ")
        )));
    }
    Ok((written, None))
}
