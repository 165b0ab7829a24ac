//! `bdtm risk`: Monte Carlo over a scenario's `[uncertainty]` table, printed or written, with
//! its charts.

use std::path::PathBuf;

use bekker_charts::{risk_charts, risk_grid_chart};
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
    let input = |e: &dyn std::fmt::Display| Failure::Input(e.to_string());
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
    let units = risk.scenario().units;
    let (text, charts) = if axes.is_empty() {
        let report = with_progress(options.samples, "samples", |progress| {
            risk.run_counted(&options, Some(&pool), progress)
        })
        .map_err(|e| Failure::Input(risk_message(&e)))?;
        let text = match format {
            RiskFormat::Table => report.render_text(),
            RiskFormat::Json => json_text(&report)?,
            RiskFormat::Csv => report.render_csv(),
        };
        let charts = match &args.chart {
            Some(_) => risk_charts(&report).map_err(|e| input(&e))?,
            None => Vec::new(),
        };
        (text, charts)
    } else {
        // Saturating: the grid's own check refuses a product this large.
        let points = axes
            .iter()
            .try_fold(1u64, |n, a| n.checked_mul(u64::from(a.count)))
            .unwrap_or(u64::MAX);
        let grid = with_progress(points, "points", |progress| {
            risk.run_grid(&axes, &options, Some(&pool), progress)
        })
        .map_err(|e| Failure::Input(risk_message(&e)))?;
        let axis_units: Vec<&str> = axes.iter().map(|a| a.path.unit(units)).collect();
        let text = match format {
            RiskFormat::Table => grid.render_text(),
            RiskFormat::Json => json_text(&grid)?,
            RiskFormat::Csv => grid.render_csv(&axis_units),
        };
        let charts = match &args.chart {
            Some(_) => vec![risk_grid_chart(&grid, &axes, units).map_err(|e| input(&e))?],
            None => Vec::new(),
        };
        (text, charts)
    };
    let mut written = String::new();
    if let Some(dir) = &args.chart {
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
    }
    if !written.is_empty() {
        eprint!("{written}");
    }
    Ok((text, args.output.clone()))
}
