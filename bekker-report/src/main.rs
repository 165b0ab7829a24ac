//! `bdtm`: prints the Bekker Derived Terramechanics Model report of the paper's spreadsheet
//! case.

use std::io::Write as _;
use std::process::ExitCode;

use bekker_report::{SPREADSHEET_PEAK_STEP, Scenario, evaluate};
use bekker_shear::PeakRule;
use clap::{Parser, ValueEnum};

/// Bekker's Derived Terramechanics Model (BDTM, TACOM 1999): soil thrust, sinkage, resistance,
/// drawbar pull and WES indexes of tracked and wheeled vehicles on soft soil.
///
/// With no arguments, prints the report of the paper's spreadsheet case.
#[derive(Debug, Parser)]
#[command(name = "bdtm", version)]
struct Cli {
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    format: Format,
    /// How y_max, the peak of the shear curve, is found: `analytic` (eq. 7, the model) or
    /// `spreadsheet` (the 1999 spreadsheet's 0.1 in grid, which matches its printed digits).
    #[arg(long, value_enum, default_value_t = Peak::Analytic)]
    peak: Peak,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum Format {
    /// The spreadsheet's aligned text table.
    Table,
    /// JSON: {"vehicles":[{"name","kind","rows":{...}}]}.
    Json,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum Peak {
    /// The analytic peak S_m of eq. 7.
    Analytic,
    /// The spreadsheet's grid of S in 0.1 in steps.
    Spreadsheet,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(&cli) {
        Ok(text) => {
            let mut stdout = std::io::stdout().lock();
            if stdout.write_all(text.as_bytes()).is_err() {
                return ExitCode::from(1);
            }
            ExitCode::SUCCESS
        }
        Err(message) => {
            eprintln!("bdtm: error: {message}");
            ExitCode::from(2)
        }
    }
}

fn run(cli: &Cli) -> Result<String, String> {
    let mut scenario = Scenario::spreadsheet().map_err(|e| e.to_string())?;
    if let Peak::Spreadsheet = cli.peak {
        scenario.operating = scenario.operating.with_peak_rule(PeakRule::Tabulated {
            step: SPREADSHEET_PEAK_STEP,
        });
    }
    let report = evaluate(&scenario).map_err(|e| e.to_string())?;
    Ok(match cli.format {
        Format::Table => report.render_text(),
        Format::Json => {
            let mut text = serde_json::to_string_pretty(&report.to_json())
                .map_err(|e| format!("cannot write JSON: {e}"))?;
            text.push('\n');
            text
        }
    })
}
