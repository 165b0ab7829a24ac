//! `bdtm fit`: soil parameters fitted to field measurements.

use std::path::PathBuf;

use bekker_charts::fit_chart;
use bekker_files::fit_measurements_delimited;

use super::args::{FitArgs, FitFormat};
use super::output::{Failure, emit, json_text, not_an_input, read_text};

/// The fit of the measurements in `args.file`, and where it goes; the chart, when asked for,
/// is written first.
pub(crate) fn fit(args: &FitArgs) -> Result<(String, Option<PathBuf>), Failure> {
    let shown = args.file.display();
    args.resolved_format()?;
    if let Some(chart) = &args.chart {
        not_an_input(chart, &[&args.file])?;
    }
    if let Some(output) = &args.output {
        let chart = args.chart.as_deref();
        not_an_input(
            output,
            &[Some(args.file.as_path()), chart]
                .into_iter()
                .flatten()
                .collect::<Vec<_>>(),
        )?;
        if chart.is_some_and(|c| c == output) {
            return Err(Failure::Input(format!(
                "--output and --chart are both {}: give each its own file",
                output.display()
            )));
        }
    }
    let text = read_text(&args.file, "a CSV file")?;
    let delimiter = args.delimiter.map(|d| d.byte());
    let report = fit_measurements_delimited(args.kind.0, &text, args.units.system(), delimiter)
        .map_err(|e| Failure::Input(format!("{shown}: {e}")))?;
    if let Some(target) = &args.chart {
        let svg = fit_chart(&report)
            .to_svg()
            .map_err(|e| Failure::Input(e.to_string()))?;
        emit(&svg, Some(target))?;
    }
    let format = args.resolved_format()?;
    let text = match format {
        FitFormat::Table => report.render_text(),
        FitFormat::Toml => report.render_toml(),
        FitFormat::Json => json_text(&report)?,
    };
    Ok((text, args.output.clone()))
}
