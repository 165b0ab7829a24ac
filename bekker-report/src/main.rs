//! `bdtm`: the Bekker Derived Terramechanics Model on the command line.
//!
//! The binary parses and checks its arguments, reads files and writes output; everything
//! else is the `bekker-report` library. Exit codes: 0 on success, 1 on an IO error (a file
//! that cannot be read or written), 2 on bad input (arguments, scenario files, values).

use std::io::{IsTerminal as _, Write as _};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::time::Instant;

use bekker_report::{
    Axis, ChartKind, FileFormat, FitKind, Report, SPREADSHEET_PEAK_STEP, Scenario, Sweep,
    SweepSummary, UnitSystem, chart, evaluate, fit_measurements, parse_scenario,
};
use bekker_shear::PeakRule;
use bekker_soil::{CATALOGUE, NativeUnits};
use clap::{Args, Parser, Subcommand, ValueEnum};

const MAIN_EXAMPLES: &str = "\
Examples:
  bdtm                                   the paper's spreadsheet case as a table
  bdtm --format json                     the same as JSON
  bdtm run examples/spreadsheet.toml     a scenario file (TOML or JSON, imperial or SI)
  bdtm soils                             the soil catalogue
  bdtm chart all --out charts            BDTM's charts as SVG and CSV
  bdtm fit bevameter plates.csv          soil parameters from field measurements
  bdtm sweep examples/spreadsheet.toml --vary vehicle.weight=200..2000:10
                                         a design-space sweep";

const RUN_EXAMPLES: &str = "\
Example:
  bdtm run examples/spreadsheet-si.toml --format csv --output report.csv

A scenario names its unit system once and holds one soil, one operating point and any number
of vehicles:

  units = \"imperial\"            # in, lb, psi, deg  |  \"si\": m, N, Pa, deg
  [soil]
  catalogue = \"dry-sand-lll\"    # optional (see `bdtm soils`); keys below override it
  k1 = 0.3                      # 1/in
  k2 = 2.0
  [operating]
  slip = 0.2
  x = 9                         # in behind the front of a track
  [[vehicle]]
  name = \"tracked\"
  kind = \"track\"                # or \"wheeled\" (then: axles, and width/length of one tyre print)
  weight = 900
  width = 3
  length = 25
  count = 2
  grouser_height = 2

examples/spreadsheet.toml shows every key, WES data included.";

const SWEEP_EXAMPLES: &str = "\
Examples:
  bdtm sweep examples/spreadsheet.toml --vary vehicle.weight=200..2000:10 --output sweep.csv
  bdtm sweep examples/spreadsheet.toml --vary vehicle.weight=200..2000:100 \\
      --vary operating.slip=0.01..1:100 --vary soil.kphi=0.5..10:100 \\
      --vary vehicle.length=10..30:10 --output none --summary json

PATH: soil.cohesion, soil.friction_angle_deg, soil.kc, soil.kphi, soil.n, soil.k1, soil.k2,
operating.slip, operating.x, operating.slope_deg, vehicle.weight, vehicle.width,
vehicle.length, vehicle.diameter, vehicle.grouser_height (every vehicle), or
vehicle[NAME].FIELD for one. Invalid configurations (x beyond the contact, say) are skipped
and counted. The summary gives each vehicle's share of GO configurations (DP > 0) and its
best DP/W.";

const FIT_EXAMPLES: &str = "\
Examples:
  bdtm fit bevameter examples/measurements/plates.csv
  bdtm fit mohr-coulomb examples/measurements/shear-box.csv --format toml
  bdtm fit shear examples/measurements/shear-curve.csv --chart shear-fit.svg
  bdtm fit bevameter plates-si.csv --units si --format json

bevameter: columns plate_width,sinkage,pressure with two or more plate widths; fits
p = (kc/b + kphi) z^n (n common to all plates). mohr-coulomb: normal_pressure,shear_strength;
fits tau = c + p tan(phi). shear: displacement,shear_stress at one normal pressure; fits
Bekker's K1, K2 (K2 >= 1) and Janosi's K. Lines starting with # are comments.";

const CHART_EXAMPLES: &str = "\
Examples:
  bdtm chart all --out charts                        every chart of the spreadsheet case
  bdtm chart dpw-vs-k examples/spreadsheet-si.toml   DP/W against kphi, in SI units

Charts: dpw-vs-k (paper Figure 5), tractive-force (Figure 6, one per vehicle),
tractive-effort-vs-slip (Figure 7), dp-vs-slip (drawbar pull from tractive force against
slip). Each is written as NAME.svg with NAME.csv, the plotted points.";

const SOILS_EXAMPLES: &str = "\
Example:
  bdtm soils
Use an entry in a scenario with  [soil] catalogue = \"NAME\"; keys given beside it override
the entry's values, and K1, K2 default to the paper's 0.3 /in and 2.";

/// Bekker's Derived Terramechanics Model (BDTM, TACOM 1999): soil thrust, sinkage,
/// resistance, drawbar pull and WES indexes of tracked and wheeled vehicles on soft soil.
///
/// With no subcommand, prints the report of the paper's spreadsheet case.
#[derive(Debug, Parser)]
#[command(name = "bdtm", version, after_help = MAIN_EXAMPLES)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
    #[command(flatten)]
    output: OutputArgs,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Evaluate a scenario file and print or write its report.
    #[command(after_help = RUN_EXAMPLES)]
    Run {
        /// The scenario file: TOML, or JSON when its name ends in .json.
        scenario: PathBuf,
        #[command(flatten)]
        output: OutputArgs,
    },
    /// List the soil catalogue: name, values in their published units, source.
    #[command(after_help = SOILS_EXAMPLES)]
    Soils,
    /// Fit soil parameters to field measurements in a CSV file.
    #[command(after_help = FIT_EXAMPLES)]
    Fit {
        /// What the file holds: bevameter (plate_width,sinkage,pressure), mohr-coulomb
        /// (normal_pressure,shear_strength) or shear (displacement,shear_stress).
        #[arg(value_parser = ["bevameter", "mohr-coulomb", "shear"])]
        kind: String,
        /// The CSV file of measurements.
        file: PathBuf,
        /// The unit system of the file's values (and of the fitted parameters).
        #[arg(long, value_enum, default_value_t = Units::Imperial)]
        units: Units,
        /// Output: a table, a ready [soil] TOML fragment, or JSON keyed by scenario field.
        #[arg(long, value_enum, default_value_t = FitFormat::Table)]
        format: FitFormat,
        /// Also draw the data and the fitted curve to this SVG file.
        #[arg(long, value_name = "FILE.svg")]
        chart: Option<PathBuf>,
        /// Write the result to FILE instead of standard output.
        #[arg(long, value_name = "FILE")]
        output: Option<PathBuf>,
    },
    /// Sweep a design space: every combination of the --vary axes, for every vehicle.
    #[command(after_help = SWEEP_EXAMPLES)]
    Sweep {
        /// The scenario whose values the axes vary.
        scenario: PathBuf,
        /// An axis: PATH=START..END:COUNT (COUNT values, ends included, in the scenario's
        /// units). Repeat for a Cartesian product; the last axis varies fastest.
        #[arg(long = "vary", value_name = "PATH=START..END:COUNT", required = true)]
        vary: Vec<String>,
        /// Worker threads (0: all cores).
        #[arg(long, default_value_t = 0)]
        threads: usize,
        /// Where the CSV goes: a file (written whole or not at all), `-` for standard output
        /// (then the summary goes to standard error), or `none` for the summary alone.
        /// Standard output when omitted.
        #[arg(long, value_name = "FILE.csv|-|none")]
        output: Option<String>,
        /// The summary's format.
        #[arg(long, value_enum, default_value_t = SummaryFormat::Text)]
        summary: SummaryFormat,
        /// Also compute the iterative rows (gradeability, optimum slip): many times slower.
        #[arg(long)]
        all_rows: bool,
    },
    /// Draw BDTM's charts as SVG files, each with a CSV of its points.
    #[command(after_help = CHART_EXAMPLES)]
    Chart {
        /// Which chart: dpw-vs-k, tractive-force, tractive-effort-vs-slip, dp-vs-slip or all.
        #[arg(value_parser = ["dpw-vs-k", "tractive-force", "tractive-effort-vs-slip", "dp-vs-slip", "all"])]
        kind: String,
        /// The scenario file (the paper's spreadsheet case when omitted).
        scenario: Option<PathBuf>,
        /// The folder to write the files to (created if missing).
        #[arg(long, value_name = "DIR", default_value = ".")]
        out: PathBuf,
        /// How y_max is found, as for `run`.
        #[arg(long, value_enum, default_value_t = Peak::Analytic)]
        peak: Peak,
    },
}

#[derive(Debug, Args)]
struct OutputArgs {
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    format: Format,
    /// Write the report to FILE (whole or not at all) instead of standard output.
    #[arg(long, value_name = "FILE")]
    output: Option<PathBuf>,
    /// How y_max, the peak of the shear curve, is found: `analytic` (eq. 7, the model) or
    /// `spreadsheet` (the 1999 spreadsheet's 0.1 in grid, which matches its printed digits).
    #[arg(long, value_enum, default_value_t = Peak::Analytic)]
    peak: Peak,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum Format {
    /// The spreadsheet's aligned text table.
    Table,
    /// A Markdown table.
    Markdown,
    /// JSON, every row with its unit.
    Json,
    /// CSV, one line per vehicle and row, with units.
    Csv,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum SummaryFormat {
    /// Lines of text.
    Text,
    /// One JSON object.
    Json,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum Units {
    /// in, lb, psi, deg.
    Imperial,
    /// m, N, Pa, deg.
    Si,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum FitFormat {
    /// A table with standard errors, R^2 and RMS.
    Table,
    /// A [soil] fragment to paste into a scenario file.
    Toml,
    /// JSON keyed by scenario field names.
    Json,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum Peak {
    /// The analytic peak S_m of eq. 7.
    Analytic,
    /// The spreadsheet's grid of S in 0.1 in steps.
    Spreadsheet,
}

/// A failure and its exit code.
enum Failure {
    /// Bad input: exit 2.
    Input(String),
    /// A file could not be read or written: exit 1.
    Io(String),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match &cli.command {
        None => golden(&cli.output),
        Some(Command::Run { scenario, output }) => run(scenario, output),
        Some(Command::Soils) => Ok(soils()),
        Some(Command::Chart {
            kind,
            scenario,
            out,
            peak,
        }) => charts(kind, scenario.as_deref(), out, *peak),
        Some(Command::Fit {
            kind,
            file,
            units,
            format,
            chart,
            ..
        }) => fit(kind, file, *units, *format, chart.as_deref()),
        Some(Command::Sweep {
            scenario,
            vary,
            threads,
            output,
            summary,
            all_rows,
        }) => sweep(
            scenario,
            vary,
            *threads,
            output.as_deref(),
            *summary,
            *all_rows,
        ),
    }
    .and_then(|text| emit(&text, cli_output(&cli)));
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure::Input(message)) => {
            eprintln!("bdtm: error: {message}");
            ExitCode::from(2)
        }
        Err(Failure::Io(message)) => {
            eprintln!("bdtm: error: {message}");
            ExitCode::from(1)
        }
    }
}

fn cli_output(cli: &Cli) -> Option<&Path> {
    match &cli.command {
        Some(Command::Run { output, .. }) => output.output.as_deref(),
        Some(Command::Fit { output, .. }) => output.as_deref(),
        Some(Command::Soils | Command::Chart { .. } | Command::Sweep { .. }) => None,
        None => cli.output.output.as_deref(),
    }
}

fn golden(args: &OutputArgs) -> Result<String, Failure> {
    let scenario = Scenario::spreadsheet().map_err(|e| Failure::Input(e.to_string()))?;
    report(scenario, args)
}

fn fit(
    kind: &str,
    path: &Path,
    units: Units,
    format: FitFormat,
    chart: Option<&Path>,
) -> Result<String, Failure> {
    let kind = match kind {
        "bevameter" => FitKind::Bevameter,
        "mohr-coulomb" => FitKind::MohrCoulomb,
        _ => FitKind::Shear,
    };
    let units = match units {
        Units::Imperial => UnitSystem::Imperial,
        Units::Si => UnitSystem::Si,
    };
    let shown = path.display();
    let text = read_text(path, "a CSV file")?;
    let report = fit_measurements(kind, &text, units)
        .map_err(|e| Failure::Input(format!("{shown}: {e}")))?;
    if let Some(target) = chart {
        let svg = report
            .chart()
            .to_svg()
            .map_err(|e| Failure::Input(e.to_string()))?;
        emit(&svg, Some(target))?;
    }
    Ok(match format {
        FitFormat::Table => report.render_text(),
        FitFormat::Toml => report.render_toml(),
        FitFormat::Json => {
            let mut text = serde_json::to_string_pretty(&report.to_json())
                .map_err(|e| Failure::Input(format!("cannot write JSON: {e}")))?;
            text.push('\n');
            text
        }
    })
}

fn sweep(
    path: &Path,
    vary: &[String],
    threads: usize,
    output: Option<&str>,
    summary_format: SummaryFormat,
    all_rows: bool,
) -> Result<String, Failure> {
    let scenario = load(path)?;
    // `-` is standard output, as when the option is omitted.
    let output = output.filter(|&o| o != "-");
    let axes = vary
        .iter()
        .map(|spec| Axis::parse(spec))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| Failure::Input(e.to_string()))?;
    let plan =
        Sweep::new(scenario, axes.clone(), all_rows).map_err(|e| Failure::Input(e.to_string()))?;
    let progress = AtomicU64::new(0);
    let done = AtomicBool::new(false);
    let started = Instant::now();
    let threads_used = if threads == 0 {
        std::thread::available_parallelism().map_or(1, |n| n.get())
    } else {
        threads
    };
    let outcome = std::thread::scope(|scope| {
        if std::io::stderr().is_terminal() {
            scope.spawn(|| show_progress(&progress, &done, plan.configs(), started));
        }
        let pool = |e: rayon::ThreadPoolBuildError| {
            std::io::Error::other(format!("cannot start {threads_used} threads: {e}"))
        };
        let result: Result<SweepSummary, Failure> = match output {
            Some("none") => plan
                .run::<std::io::Error>(threads_used, None, &progress)
                .map_err(pool)
                .and_then(|inner| inner)
                .map_err(|e| Failure::Io(e.to_string())),
            Some(file) => write_whole(Path::new(file), |writer| {
                writer.write_all(plan.csv_header().as_bytes())?;
                let mut sink = |text: &str| writer.write_all(text.as_bytes());
                plan.run(threads_used, Some(&mut sink), &progress)
                    .map_err(pool)?
            }),
            None => {
                let mut stdout = std::io::BufWriter::new(std::io::stdout().lock());
                let run = stdout
                    .write_all(plan.csv_header().as_bytes())
                    .and_then(|()| {
                        let mut sink = |text: &str| stdout.write_all(text.as_bytes());
                        plan.run(threads_used, Some(&mut sink), &progress)
                            .map_err(pool)?
                    });
                run.and_then(|summary| stdout.flush().map(|()| summary))
                    .map_err(|e| Failure::Io(format!("cannot write the sweep's CSV: {e}")))
            }
        };
        done.store(true, Ordering::Relaxed);
        result
    });
    let seconds = started.elapsed().as_secs_f64();
    let summary = outcome?;
    let text = render_summary(&summary, &axes, seconds, threads_used, summary_format);
    if output.is_none() {
        // The CSV went to standard output: the summary goes to standard error.
        eprint!("{text}");
        Ok(String::new())
    } else {
        Ok(text)
    }
}

fn render_summary(
    summary: &SweepSummary,
    axes: &[Axis],
    seconds: f64,
    threads: usize,
    format: SummaryFormat,
) -> String {
    let rate = if seconds > 0.0 {
        summary.configs as f64 / seconds
    } else {
        0.0
    };
    match format {
        SummaryFormat::Json => {
            let vehicles: Vec<serde_json::Value> = summary
                .vehicles
                .iter()
                .map(|v| {
                    let best = v.best.as_ref().map(|(dpw, at)| {
                        let at: serde_json::Map<String, serde_json::Value> = axes
                            .iter()
                            .zip(at)
                            .map(|(a, x)| (a.name.clone(), serde_json::json!(x)))
                            .collect();
                        serde_json::json!({ "dp_per_weight": dpw, "at": at })
                    });
                    serde_json::json!({
                        "name": v.name,
                        "evaluated": v.evaluated,
                        "skipped": v.skipped,
                        "go_share": v.go_share(),
                        "best": best,
                    })
                })
                .collect();
            let object = serde_json::json!({
                "configs": summary.configs,
                "skipped": summary.skipped,
                "seconds": seconds,
                "configs_per_second": rate,
                "threads": threads,
                "vehicles": vehicles,
            });
            format!("{object}\n")
        }
        SummaryFormat::Text => {
            let mut out = format!(
                "{} configurations ({} skipped) in {seconds:.3} s on {threads} threads: {:.3e} configurations per second\n",
                summary.configs, summary.skipped, rate
            );
            for v in &summary.vehicles {
                out.push_str(&format!(
                    "{}: {} evaluated, {} skipped, GO in {:.2} %",
                    v.name,
                    v.evaluated,
                    v.skipped,
                    100.0 * v.go_share()
                ));
                if let Some((dpw, at)) = &v.best {
                    let at: Vec<String> = axes
                        .iter()
                        .zip(at)
                        .map(|(a, x)| format!("{} = {x}", a.name))
                        .collect();
                    out.push_str(&format!("; best DP/W {dpw:.6} at {}", at.join(", ")));
                }
                out.push('\n');
            }
            out
        }
    }
}

/// A progress bar on standard error, once the sweep has run for a second.
fn show_progress(progress: &AtomicU64, done: &AtomicBool, total: u64, started: Instant) {
    let mut shown = false;
    while !done.load(Ordering::Relaxed) {
        std::thread::sleep(std::time::Duration::from_millis(200));
        let elapsed = started.elapsed().as_secs_f64();
        if elapsed < 1.0 {
            continue;
        }
        let count = progress.load(Ordering::Relaxed);
        let fraction = if total > 0 {
            count as f64 / total as f64
        } else {
            1.0
        };
        let filled = (fraction * 40.0) as usize;
        eprint!(
            "\r[{}{}] {:5.1} % {:.2e} configs/s",
            "#".repeat(filled.min(40)),
            " ".repeat(40 - filled.min(40)),
            100.0 * fraction,
            count as f64 / elapsed
        );
        shown = true;
    }
    if shown {
        eprintln!();
    }
}

/// Writes a file through a temporary file beside it, renamed into place on success (so a
/// failure leaves no half-written file). Through a symbolic link, the file it points to is
/// replaced, not the link; a device such as /dev/null or a FIFO is written in place.
fn write_whole<T>(
    path: &Path,
    write: impl FnOnce(&mut std::io::BufWriter<std::fs::File>) -> std::io::Result<T>,
) -> Result<T, Failure> {
    let shown = path.display();
    let fail = |e: std::io::Error| Failure::Io(format!("cannot write {shown}: {e}"));
    let fill = |file: std::fs::File| {
        let mut writer = std::io::BufWriter::with_capacity(1 << 20, file);
        let value = write(&mut writer)?;
        writer.flush()?;
        Ok(value)
    };
    // What the path names, following symbolic links.
    let real = match std::fs::metadata(path) {
        // A device (/dev/null, a terminal) or a FIFO is written in place: renaming a file
        // over it would replace it.
        Ok(meta) if !meta.is_file() && !meta.is_dir() => {
            return std::fs::OpenOptions::new()
                .write(true)
                .open(path)
                .and_then(fill)
                .map_err(fail);
        }
        // A regular file, perhaps through a link: the file is replaced, not the link.
        Ok(_) => std::fs::canonicalize(path).map_err(fail)?,
        Err(_) => path.to_owned(),
    };
    let path = real.as_path();
    let file_name = path
        .file_name()
        .ok_or_else(|| Failure::Io(format!("cannot write {shown}: not a file name")))?;
    let mut temporary_name = std::ffi::OsString::from(".");
    temporary_name.push(file_name);
    temporary_name.push(format!(".{}.tmp", std::process::id()));
    let temporary = path.with_file_name(temporary_name);
    std::fs::File::create(&temporary)
        .and_then(fill)
        .and_then(|value| std::fs::rename(&temporary, path).map(|()| value))
        .map_err(|e| {
            let _ = std::fs::remove_file(&temporary);
            fail(e)
        })
}

/// A file's text: an IO failure when it cannot be read, an input failure when it is not text
/// (`what` says what it should have been).
fn read_text(path: &Path, what: &str) -> Result<String, Failure> {
    let shown = path.display();
    let bytes =
        std::fs::read(path).map_err(|e| Failure::Io(format!("cannot read {shown}: {e}")))?;
    String::from_utf8(bytes)
        .map_err(|_| Failure::Input(format!("{shown}: not UTF-8 text, so not {what}")))
}

/// Reads and checks a scenario file.
fn load(path: &Path) -> Result<Scenario, Failure> {
    let shown = path.display();
    let text = read_text(path, "a TOML or JSON scenario")?;
    let format = FileFormat::from_file_name(&path.to_string_lossy());
    parse_scenario(&text, format).map_err(|e| Failure::Input(format!("{shown}: {e}")))
}

/// Prefixes an input failure with the file it came from.
fn in_file(path: Option<&Path>, failure: Failure) -> Failure {
    match (path, failure) {
        (Some(path), Failure::Input(message)) => {
            Failure::Input(format!("{}: {message}", path.display()))
        }
        (_, failure) => failure,
    }
}

fn run(path: &Path, args: &OutputArgs) -> Result<String, Failure> {
    report(load(path)?, args).map_err(|f| in_file(Some(path), f))
}

fn with_peak(mut scenario: Scenario, peak: Peak) -> Scenario {
    if let Peak::Spreadsheet = peak {
        scenario.operating = scenario.operating.with_peak_rule(PeakRule::Tabulated {
            step: SPREADSHEET_PEAK_STEP,
        });
    }
    scenario
}

fn charts(kind: &str, path: Option<&Path>, out: &Path, peak: Peak) -> Result<String, Failure> {
    let scenario = match path {
        Some(path) => load(path)?,
        None => Scenario::spreadsheet().map_err(|e| Failure::Input(e.to_string()))?,
    };
    let scenario = with_peak(scenario, peak);
    let kinds: Vec<ChartKind> = match ChartKind::from_name(kind) {
        Some(kind) => vec![kind],
        None => ChartKind::ALL.to_vec(),
    };
    std::fs::create_dir_all(out)
        .map_err(|e| Failure::Io(format!("cannot create {}: {e}", out.display())))?;
    let mut written = String::new();
    for kind in kinds {
        let files =
            chart(&scenario, kind).map_err(|e| in_file(path, Failure::Input(e.to_string())))?;
        for file in files {
            for (extension, text) in [("svg", &file.svg), ("csv", &file.csv)] {
                let target = out.join(format!("{}.{extension}", file.stem));
                emit(text, Some(&target))?;
                written.push_str(&format!("wrote {}\n", target.display()));
            }
        }
    }
    Ok(written)
}

fn report(scenario: Scenario, args: &OutputArgs) -> Result<String, Failure> {
    let scenario = with_peak(scenario, args.peak);
    let report = evaluate(&scenario).map_err(|e| Failure::Input(e.to_string()))?;
    render(&report, args.format)
}

fn render(report: &Report, format: Format) -> Result<String, Failure> {
    Ok(match format {
        Format::Table => report.render_text(),
        Format::Markdown => report.render_markdown(),
        Format::Csv => report.render_csv(),
        Format::Json => {
            let mut text = serde_json::to_string_pretty(&report.to_json())
                .map_err(|e| Failure::Input(format!("cannot write JSON: {e}")))?;
            text.push('\n');
            text
        }
    })
}

fn soils() -> String {
    let mut out = String::from(
        "Soil catalogue (Bekker values as tabulated by Wong; K1, K2 not tabulated: the paper's 0.3 /in and 2 apply)\n\n",
    );
    out.push_str(&format!(
        "{:<22}{:>6}{:>9}{:>9}{:>7}{:>7}{:>6}  {}\n",
        "name", "n", "kc", "kphi", "c", "phi", "K", "units (kc, kphi, c, K)"
    ));
    for entry in CATALOGUE {
        let [kc, kphi, c, k] = entry.native_units();
        let k_value = entry
            .shear_modulus_k
            .map_or_else(|| "-".to_owned(), |k| k.to_string());
        out.push_str(&format!(
            "{:<22}{:>6}{:>9}{:>9}{:>7}{:>7}{:>6}  {kc}, {kphi}, {c}, {k}\n",
            entry.name,
            entry.n,
            entry.kc,
            entry.kphi,
            entry.cohesion,
            entry.friction_angle_deg,
            k_value
        ));
        let native = match entry.native {
            NativeUnits::Imperial => "imperial",
            NativeUnits::Si => "SI",
        };
        out.push_str(&format!(
            "{:<22}{} ({native}); {}\n",
            "", entry.description, entry.source
        ));
    }
    out
}

/// Prints `text`, or writes it to `path` through a temporary file renamed into place, so
/// that the file is written whole or not at all.
fn emit(text: &str, path: Option<&Path>) -> Result<(), Failure> {
    let Some(path) = path else {
        let mut stdout = std::io::stdout().lock();
        return stdout
            .write_all(text.as_bytes())
            .and_then(|()| stdout.flush())
            .map_err(|e| Failure::Io(format!("cannot write to standard output: {e}")));
    };
    write_whole(path, |writer| writer.write_all(text.as_bytes()))
}
