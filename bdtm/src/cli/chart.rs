//! `bdtm chart`: BDTM's charts as SVG files, each with the CSV of its points.

use std::path::{Path, PathBuf};

use bekker_charts::{ChartError, ChartFile, ChartKind, FigureSize, chart};
use bekker_report::Scenario;

use super::args::{ChartArgs, ChartFormat, figure_size};
use super::output::{Failure, emit, emit_bytes, in_file, load, not_an_input};

/// How a command writes its charts: into which folder, named how, in which forms and size.
pub(crate) struct ChartOutput<'a> {
    /// The folder.
    pub(crate) dir: &'a Path,
    /// What every file name starts with (`rover-lete-sand.` for a scenario file's charts).
    pub(crate) prefix: String,
    /// The pictures' forms.
    pub(crate) format: ChartFormat,
    /// The figures' shown size.
    pub(crate) size: FigureSize,
    /// The inputs, which no chart may overwrite.
    pub(crate) inputs: Vec<&'a Path>,
}

impl ChartOutput<'_> {
    /// Writes `file`'s pictures and its CSV, and adds a `wrote PATH` line for each to
    /// `written`. The SVG at the default size is the one the library drew; another size or a
    /// PNG is drawn here from the chart's description.
    pub(crate) fn write(&self, file: &ChartFile, written: &mut String) -> Result<(), Failure> {
        let drawing = |e: ChartError| Failure::Input(e.to_string());
        let mut targets = Vec::new();
        for &extension in self.format.extensions().iter().chain(&["csv"]) {
            let target = self
                .dir
                .join(format!("{}{}.{extension}", self.prefix, file.stem));
            not_an_input(&target, &self.inputs)?;
            targets.push((extension, target));
        }
        for (extension, target) in targets {
            match extension {
                "csv" => emit(&file.csv, Some(&target))?,
                "png" => emit_bytes(&file.chart.to_png(self.size).map_err(drawing)?, &target)?,
                _ if self.size == FigureSize::DEFAULT => emit(&file.svg, Some(&target))?,
                _ => emit(
                    &file.chart.to_svg_sized(self.size).map_err(drawing)?,
                    Some(&target),
                )?,
            }
            written.push_str(&format!("wrote {}\n", target.display()));
        }
        Ok(())
    }
}

/// What the file names of a scenario's charts start with: the scenario file's name without
/// its extension and a dot (`rover-lete-sand.` for `examples/rover-lete-sand.toml`), nothing
/// for the spreadsheet case, so that the charts of several scenarios written into one
/// folder neither overwrite nor mix with each other's.
pub(crate) fn scenario_prefix(path: Option<&Path>) -> String {
    path.and_then(Path::file_stem)
        .map(|stem| format!("{}.", stem.to_string_lossy()))
        .unwrap_or_default()
}
use super::run::with_peak;

/// Draws the charts `args` asks for into `args.out`; the text is the list of files written.
pub(crate) fn charts(args: &ChartArgs) -> Result<(String, Option<PathBuf>), Failure> {
    let path = args.scenario.as_deref();
    let scenario = match path {
        Some(path) => load(path)?,
        None => Scenario::spreadsheet().map_err(|e| Failure::Input(e.to_string()))?,
    };
    let scenario = with_peak(scenario, args.peak);
    let output = ChartOutput {
        dir: &args.out,
        prefix: scenario_prefix(path),
        format: args.format,
        size: figure_size(&args.size)?,
        inputs: path.into_iter().collect(),
    };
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
                let message = e.message(kind, scenario.units);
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
            output.write(&file, &mut written)?;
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
