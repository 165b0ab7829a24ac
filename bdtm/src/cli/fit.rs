//! `bdtm fit`: soil parameters fitted to field measurements.

use std::path::PathBuf;

use bekker_charts::fit_chart;
use bekker_files::fit_measurements_delimited;

use super::args::{FitArgs, FitFormat, figure_size};
use super::output::{Failure, emit, emit_bytes, json_text, not_an_input, read_text};

/// The fit of the measurements in `args.file`, and where it goes; the chart, when asked for,
/// is written first.
pub(crate) fn fit(args: &FitArgs) -> Result<(String, Option<PathBuf>), Failure> {
    let shown = args.file.display();
    args.resolved_format()?;
    let size = figure_size(&args.size)?;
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
        let chart = fit_chart(&report);
        let drawing = |e: bekker_charts::ChartError| Failure::Input(e.to_string());
        // A .png name asks for the PNG (twice the size in pixels); any other the SVG.
        let png = target
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("png"));
        if png {
            emit_bytes(&chart.to_png(size).map_err(drawing)?, target)?;
        } else {
            emit(&chart.to_svg_sized(size).map_err(drawing)?, Some(target))?;
        }
    }
    let format = args.resolved_format()?;
    let text = match format {
        FitFormat::Table => report.render_text(),
        FitFormat::Toml => report.render_toml(),
        FitFormat::Json => json_text(&report)?,
    };
    Ok((text, args.output.clone()))
}
