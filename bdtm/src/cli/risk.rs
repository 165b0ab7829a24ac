//! `bdtm risk`: Monte Carlo over a scenario's `[uncertainty]` table, printed or written, with
//! its charts.

use std::path::PathBuf;

use bekker_charts::{ChartFile, FigureSize, risk_charts, risk_grid_chart};
use bekker_study::{Axis, Risk, RiskOptions};

use super::args::{RiskArgs, RiskFormat, figure_size};
use super::chart::ChartOutput;
use super::output::{
    Failure, json_text, load_uncertain, not_an_input, risk_message, sweep_message, thread_pool,
    with_progress,
};

/// Runs the analysis `args` describes; the text is the report (and the charts written).
pub(crate) fn risk(args: &RiskArgs) -> Result<(String, Option<PathBuf>), Failure> {
    let format = args.resolved_format()?;
    let size = figure_size(&args.size)?;
    let pool = thread_pool(args.threads)?;
    if let Some(output) = &args.output {
        not_an_input(output, &[&args.scenario])?;
    }
    // The charts' folder before the analysis, which a folder that cannot be made (a file,
    // /dev/null, a dangling link) would otherwise throw away after it ran.
    if let Some(dir) = &args.chart {
        std::fs::create_dir_all(dir)
            .map_err(|e| Failure::Io(format!("cannot create {}: {e}", dir.display())))?;
    }
    let (scenario, uncertainty) = load_uncertain(&args.scenario)?;
    let shown = args.scenario.display();
    let risk =
        Risk::new(scenario, &uncertainty).map_err(|e| Failure::Input(format!("{shown}: {e}")))?;
    let options = RiskOptions {
        samples: args.samples,
        seed: args.seed,
        sobol: !args.no_sobol,
        target_width: args.target_ci,
        max_redraws: None,
    };
    let axes = args
        .vary
        .iter()
        .map(|spec| Axis::parse(spec))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| Failure::Input(sweep_message(&e)))?;
    let charted = args.chart.is_some();
    let (text, charts) = if axes.is_empty() {
        one_point(&risk, &options, &pool, format, charted)?
    } else {
        design_grid(&risk, &axes, (&options, &pool), format, charted)?
    };
    if let Some(dir) = &args.chart {
        write_charts(args, dir, size, charts)?;
    }
    Ok((text, args.output.clone()))
}

/// The analysis at the scenario's own point: its text in `format`, and its charts where
/// `charted`.
fn one_point(
    risk: &Risk,
    options: &RiskOptions,
    pool: &rayon::ThreadPool,
    format: RiskFormat,
    charted: bool,
) -> Result<(String, Vec<ChartFile>), Failure> {
    let report = with_progress(options.samples, "samples", |progress| {
        risk.run_counted(options, Some(pool), progress)
    })
    .map_err(|e| Failure::Input(risk_message(&e)))?;
    let text = match format {
        RiskFormat::Table => report.render_text(),
        RiskFormat::Json => json_text(&report)?,
        RiskFormat::Csv => report.render_csv(),
    };
    let charts = if charted {
        risk_charts(&report).map_err(|e| Failure::Input(e.to_string()))?
    } else {
        Vec::new()
    };
    Ok((text, charts))
}

/// The analysis over the design grid of `axes`: its text in `format`, and its chart where
/// `charted`.
fn design_grid(
    risk: &Risk,
    axes: &[Axis],
    (options, pool): (&RiskOptions, &rayon::ThreadPool),
    format: RiskFormat,
    charted: bool,
) -> Result<(String, Vec<ChartFile>), Failure> {
    let units = risk.scenario().units;
    // Saturating: the grid's own check refuses a product this large.
    let points = axes
        .iter()
        .try_fold(1u64, |n, a| n.checked_mul(u64::from(a.count)))
        .unwrap_or(u64::MAX);
    let grid = with_progress(points, "points", |progress| {
        risk.run_grid(axes, options, Some(pool), progress)
    })
    .map_err(|e| Failure::Input(risk_message(&e)))?;
    let axis_units: Vec<&str> = axes.iter().map(|a| a.path.unit(units)).collect();
    let text = match format {
        RiskFormat::Table => grid.render_text(),
        RiskFormat::Json => json_text(&grid)?,
        RiskFormat::Csv => grid.render_csv(&axis_units),
    };
    let charts = if charted {
        vec![risk_grid_chart(&grid, axes, units).map_err(|e| Failure::Input(e.to_string()))?]
    } else {
        Vec::new()
    };
    Ok((text, charts))
}

/// Writes `charts` into the charts' folder `dir` and says on standard error what it wrote.
fn write_charts(
    args: &RiskArgs,
    dir: &std::path::Path,
    size: FigureSize,
    charts: Vec<ChartFile>,
) -> Result<(), Failure> {
    let mut written = String::new();
    let output = ChartOutput {
        dir,
        prefix: String::new(),
        format: args.chart_format,
        size,
        inputs: vec![&args.scenario],
    };
    for file in charts {
        output.write(&file, &mut written)?;
    }
    if !written.is_empty() {
        eprint!("{written}");
    }
    Ok(())
}
