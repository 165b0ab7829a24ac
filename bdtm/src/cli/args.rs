//! The command line's arguments: every subcommand with its own options, the kinds of chart,
//! fit and format as clap value enums.

use std::path::PathBuf;

use bekker_charts::{ChartKind, FigureSize};
use bekker_files::FitKind;
use bekker_report::UnitSystem;
use clap::builder::PossibleValue;
use clap::{Args, Parser, Subcommand, ValueEnum};

use super::output::Failure;

const MAIN_EXAMPLES: &str = "\
Examples:
  bdtm                                   the paper's spreadsheet case as a table
  bdtm --format json                     the same as JSON
  bdtm run examples/spreadsheet.toml     a scenario file (TOML or JSON, imperial or SI)
  bdtm soils                             the soil catalogue
  bdtm chart all --out charts            BDTM's charts as SVG and CSV
  bdtm fit bevameter examples/measurements/plates.csv
                                         soil parameters from field measurements
  bdtm sweep examples/spreadsheet.toml --vary vehicle.weight=200..2000:10
                                         a design-space sweep
  bdtm risk examples/uncertain-clay.toml the probability of GO under soil uncertainty
  bdtm serve                             the calculator in the browser";

const RISK_EXAMPLES: &str = "\
Examples:
  bdtm risk examples/uncertain-clay.toml
  bdtm risk examples/uncertain-clay.toml --samples 1000000 --format json --chart risk
  bdtm risk examples/uncertain-clay.toml --target-ci 0.005
  bdtm risk examples/uncertain-clay.toml --vary vehicle.weight=5000..40000:8 --chart risk

The scenario's [uncertainty] table gives a distribution around the scenario's value for each
uncertain input, keyed by the PATHs of bdtm sweep, in the file's units:

  [uncertainty]
  \"soil.kphi\" = { dist = \"normal\", sd = 0.3 }
  \"soil.kc\" = { dist = \"lognormal\", cv = 0.2 }
  \"soil.friction_angle_deg\" = { dist = \"uniform\", low = 28, high = 32 }
  \"soil.cohesion\" = { dist = \"triangular\", low = 0.1, mode = 0.2, high = 0.4 }
  correlation = [[\"soil.kc\", \"soil.kphi\", -0.8]]

A draw outside an input's allowed range is drawn again (and counted). `bdtm fit ... --format
toml` writes such a table from the fit's standard errors and correlations. Per vehicle: P(GO)
(DP > 0) with its 95 % Wilson interval, P(CI > VCI1) and P(CI > VCI50) with WES data, the
5/25/50/75/95 % quantiles of DP/W, sinkage and drawbar pull, and the first-order and total
Sobol indices of DP/W (Saltelli's design, Jansen's estimators, bootstrap intervals): the input
with the largest total index is the one to measure better.";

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

examples/every-key.toml shows every key a scenario takes, WES data included.";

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
  bdtm fit bevameter examples/measurements/plates-si.csv --units si --format json

bevameter: columns plate_width,sinkage,pressure with two or more plate widths; fits
p = (kc/b + kphi) z^n (n common to all plates). mohr-coulomb: normal_pressure,shear_strength;
fits tau = c + p tan(phi). shear: displacement,shear_stress at one normal pressure; fits
Bekker's K1, K2 (K2 >= 1) and Janosi's K. Lines starting with # are comments.";

const CHART_EXAMPLES: &str = "\
Examples:
  bdtm chart all --out charts                        every chart of the spreadsheet case
  bdtm chart dpw-vs-k examples/spreadsheet-si.toml   DP/W against kphi, in SI units
  bdtm chart all --format both --size 1200x750       SVG and PNG, larger

Charts: dpw-vs-k (paper Figure 5), tractive-force (Figure 6, one per vehicle),
tractive-effort-vs-slip (Figure 7), dp-vs-slip (drawbar pull from tractive force against
slip), wheel-vs-slip (Wong and Reece's wheel, one per wheeled vehicle). Each is written as
NAME.svg (or .png, --format) with NAME.csv, the plotted points, every one 960x600 shown
pixels unless --size says otherwise. The charts of a scenario file are named after it:
`bdtm chart all examples/lrv-lunar.toml` writes lrv-lunar.dpw-vs-k.svg and so on, so that
several scenarios' charts can share a folder; those of the spreadsheet case (no file) are
dpw-vs-k.svg and so on.";

const SERVE_EXAMPLES: &str = "\
Examples:
  bdtm serve                      the calculator at http://127.0.0.1:8080/
  bdtm serve --port 0 --open      any free port, opened in the browser

The page evaluates the scenario as you type (the report, the four charts, P(GO) under the
uncertainty entered beside the soil fields) and downloads it as a TOML file that bdtm run
reads. The JSON API: POST /api/evaluate, /api/chart/KIND, /api/risk, /api/scenario; GET
/api/soils, /api/units. Everything runs on this machine; nothing is fetched from the
internet.";

const SOILS_EXAMPLES: &str = "\
Examples:
  bdtm soils
  bdtm soils --format json
Use an entry in a scenario with  [soil] catalogue = \"NAME\"; keys given beside it override
the entry's values, and K1, K2 default to the paper's 0.3 /in and 2.";

/// Bekker's Derived Terramechanics Model (BDTM, TACOM 1999): soil thrust, sinkage,
/// resistance, drawbar pull and WES indexes of tracked and wheeled vehicles on soft soil.
///
/// With no subcommand, prints the report of the paper's spreadsheet case; the options below
/// apply to it alone (each subcommand takes its own).
#[derive(Debug, Parser)]
#[command(
    name = "bdtm",
    version,
    after_help = MAIN_EXAMPLES,
    args_conflicts_with_subcommands = true
)]
pub(crate) struct Cli {
    #[command(subcommand)]
    pub(crate) command: Option<Command>,
    #[command(flatten)]
    pub(crate) output: OutputArgs,
}

#[derive(Debug, Subcommand)]
pub(crate) enum Command {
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
    Soils {
        /// Output: the table, or JSON (each entry's values in their published units, with
        /// those units).
        #[arg(long, value_enum, default_value_t = CatalogueFormat::Table)]
        format: CatalogueFormat,
    },
    /// Fit soil parameters to field measurements in a CSV file.
    #[command(after_help = FIT_EXAMPLES)]
    Fit(FitArgs),
    /// Sweep a design space: every combination of the --vary axes, for every vehicle.
    #[command(after_help = SWEEP_EXAMPLES)]
    Sweep(SweepArgs),
    /// Monte Carlo over the scenario's `[uncertainty]` table: P(GO), quantiles, Sobol indices.
    #[command(after_help = RISK_EXAMPLES)]
    Risk(RiskArgs),
    /// Draw BDTM's charts as SVG files, each with a CSV of its points.
    #[command(after_help = CHART_EXAMPLES)]
    Chart(ChartArgs),
    /// The calculator in the browser: a page and a JSON API on this machine, until Ctrl-C.
    #[command(after_help = SERVE_EXAMPLES)]
    Serve(ServeArgs),
}

/// The options of `bdtm serve`.
#[derive(Debug, Args)]
pub(crate) struct ServeArgs {
    /// The TCP port to listen on (0: any free port, printed at start).
    #[arg(long, default_value_t = 8080)]
    pub(crate) port: u16,
    /// The address to listen on. The calculator has no authentication: any other address
    /// than the loopback one lets every machine that reaches it use it.
    #[arg(long, default_value = "127.0.0.1")]
    pub(crate) host: String,
    /// Open the page in the desktop's browser once the server listens.
    #[arg(long)]
    pub(crate) open: bool,
}

/// The options of `bdtm fit`.
#[derive(Debug, Args)]
pub(crate) struct FitArgs {
    /// What the file holds: bevameter (plate_width,sinkage,pressure), mohr-coulomb
    /// (normal_pressure,shear_strength) or shear (displacement,shear_stress).
    #[arg(value_enum)]
    pub(crate) kind: Fits,
    /// The CSV file of measurements.
    pub(crate) file: PathBuf,
    /// The unit system of the file's values (and of the fitted parameters).
    #[arg(long, value_enum, default_value_t = Units::Imperial)]
    pub(crate) units: Units,
    /// The field separator: comma, semicolon (then with decimal commas, as spreadsheets in
    /// many locales write CSV) or tab [default: `;` or a tab where the header has one, else
    /// `,`].
    #[arg(long, value_enum)]
    pub(crate) delimiter: Option<Delimiter>,
    /// The output's form (`[soil]` in the help is the scenario file's table, not a link).
    #[arg(
        long,
        value_enum,
        help = "Output: a table, a ready [soil] TOML fragment, or JSON keyed by scenario field [default: from the --output file's extension (.toml, .json), else table]"
    )]
    pub(crate) format: Option<FitFormat>,
    /// Also draw the data and the fitted curve to this file: SVG, or PNG (twice --size in
    /// pixels, the bundled font) when its name ends in .png.
    #[arg(long, value_name = "FILE.svg|FILE.png")]
    pub(crate) chart: Option<PathBuf>,
    /// The chart's shown size in pixels, WIDTHxHEIGHT: the width 480 to 3840, the height 300
    /// to 2400.
    #[arg(long, value_name = "WxH", default_value = "960x600")]
    pub(crate) size: String,
    /// Write the result to FILE instead of standard output.
    #[arg(long, value_name = "FILE")]
    pub(crate) output: Option<PathBuf>,
}

/// A measurement CSV's field separator.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum Delimiter {
    /// `,`
    Comma,
    /// `;` (a decimal comma then reads as a decimal point)
    Semicolon,
    /// A tab.
    Tab,
}

impl Delimiter {
    /// The separator's byte.
    pub(crate) fn byte(self) -> u8 {
        match self {
            Delimiter::Comma => b',',
            Delimiter::Semicolon => b';',
            Delimiter::Tab => b'\t',
        }
    }
}

/// The options of `bdtm sweep`.
#[derive(Debug, Args)]
pub(crate) struct SweepArgs {
    /// The scenario whose values the axes vary.
    pub(crate) scenario: PathBuf,
    /// An axis: PATH=START..END:COUNT (COUNT values, ends included, in the scenario's
    /// units). Repeat for a Cartesian product; the last axis varies fastest.
    #[arg(long = "vary", value_name = "PATH=START..END:COUNT", required = true)]
    pub(crate) vary: Vec<String>,
    /// Worker threads (0: all cores).
    #[arg(long, default_value_t = 0)]
    pub(crate) threads: usize,
    /// Where the CSV goes: a file (written whole or not at all), `-` for standard output
    /// (then the summary goes to standard error), or `none` for the summary alone.
    /// Standard output when omitted.
    #[arg(long, value_name = "FILE.csv|-|none")]
    pub(crate) output: Option<String>,
    /// The summary's format.
    #[arg(long, value_enum, default_value_t = SummaryFormat::Text)]
    pub(crate) summary: SummaryFormat,
    /// Also compute the iterative rows (gradeability, optimum slip): many times slower.
    #[arg(long)]
    pub(crate) all_rows: bool,
}

/// The options of `bdtm risk`.
#[derive(Debug, Args)]
pub(crate) struct RiskArgs {
    /// The scenario, with an `[uncertainty]` table.
    pub(crate) scenario: PathBuf,
    /// The number of samples (rows of Saltelli's design), 10 to 10^8.
    #[arg(long, default_value_t = 100_000)]
    pub(crate) samples: u64,
    /// The seed: one seed gives the same numbers on any number of threads.
    #[arg(long, default_value_t = 1)]
    pub(crate) seed: u64,
    /// Worker threads (0: all cores).
    #[arg(long, default_value_t = 0)]
    pub(crate) threads: usize,
    /// Grow the samples until every P(GO) interval is narrower than W (in (0, 1)).
    #[arg(long, value_name = "W")]
    pub(crate) target_ci: Option<f64>,
    /// Leave out the Sobol indices: one evaluation a sample instead of (inputs + 2).
    #[arg(long)]
    pub(crate) no_sobol: bool,
    /// An axis of a design grid, PATH=START..END:COUNT as for bdtm sweep: the analysis at
    /// every point. Repeat for a Cartesian product; the last axis varies fastest.
    #[arg(long = "vary", value_name = "PATH=START..END:COUNT")]
    pub(crate) vary: Vec<String>,
    /// Output [default: from the --output file's extension (.json, .csv), else table].
    #[arg(long, value_enum)]
    pub(crate) format: Option<RiskFormat>,
    /// Write the result to FILE instead of standard output.
    #[arg(long, value_name = "FILE")]
    pub(crate) output: Option<PathBuf>,
    /// Also draw the charts to this folder (created if missing): per vehicle a histogram of
    /// DP/W and a bar chart of the Sobol indices; with --vary, P(GO) against the first axis
    /// with the P(GO) = 0.9 line.
    #[arg(long, value_name = "DIR")]
    pub(crate) chart: Option<PathBuf>,
    /// The charts' form, with --chart: SVG, PNG (twice --size in pixels) or both; the CSV of
    /// their points is written beside them either way.
    #[arg(long, value_enum, default_value_t = ChartFormat::Svg)]
    pub(crate) chart_format: ChartFormat,
    /// The charts' shown size in pixels, WIDTHxHEIGHT: the width 480 to 3840, the height 300
    /// to 2400.
    #[arg(long, value_name = "WxH", default_value = "960x600")]
    pub(crate) size: String,
}

impl RiskArgs {
    /// The format asked for, or the one the output file's extension implies.
    pub(crate) fn resolved_format(&self) -> Result<RiskFormat, Failure> {
        resolve_format(
            self.format,
            self.output.as_deref(),
            |e| match e {
                "json" => Some(RiskFormat::Json),
                "csv" => Some(RiskFormat::Csv),
                "txt" => Some(RiskFormat::Table),
                _ => None,
            },
            RiskFormat::Table,
        )
    }
}

/// The output forms of `bdtm risk`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum RiskFormat {
    /// A text table.
    Table,
    /// JSON.
    Json,
    /// CSV, one line per vehicle (and grid point).
    Csv,
}

/// The options of `bdtm chart`.
#[derive(Debug, Args)]
pub(crate) struct ChartArgs {
    /// Which chart: dpw-vs-k, tractive-force, tractive-effort-vs-slip, dp-vs-slip,
    /// wheel-vs-slip or all.
    #[arg(value_enum)]
    pub(crate) kind: Charts,
    /// The scenario file (the paper's spreadsheet case when omitted).
    pub(crate) scenario: Option<PathBuf>,
    /// The folder to write the files to (created if missing). The files of a scenario file's
    /// charts are named after it (SCENARIO.NAME.svg for SCENARIO.toml), so that the charts of
    /// several scenarios can share a folder; the spreadsheet case's are NAME.svg.
    #[arg(long, value_name = "DIR", default_value = ".")]
    pub(crate) out: PathBuf,
    /// The pictures' form: SVG, PNG (twice --size in pixels, drawn with the bundled DejaVu Sans)
    /// or both; the CSV of the points is written beside them either way.
    #[arg(long, value_enum, default_value_t = ChartFormat::Svg)]
    pub(crate) format: ChartFormat,
    /// The charts' shown size in pixels, WIDTHxHEIGHT: the width 480 to 3840, the height 300
    /// to 2400.
    #[arg(long, value_name = "WxH", default_value = "960x600")]
    pub(crate) size: String,
    /// How y_max is found, as for `run`.
    #[arg(long, value_enum, default_value_t = Peak::Analytic)]
    pub(crate) peak: Peak,
}

/// The form of a chart's picture.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum ChartFormat {
    /// SVG, shown at --size.
    Svg,
    /// PNG of twice --size in pixels (1920x1200 by default: 300 dpi at 16 cm).
    Png,
    /// Both, side by side.
    Both,
}

impl ChartFormat {
    /// The extensions of the pictures written.
    pub(crate) fn extensions(self) -> &'static [&'static str] {
        match self {
            ChartFormat::Svg => &["svg"],
            ChartFormat::Png => &["png"],
            ChartFormat::Both => &["svg", "png"],
        }
    }
}

/// The figure size of a `--size` option, or the error that names it and its ranges.
pub(crate) fn figure_size(size: &str) -> Result<FigureSize, Failure> {
    FigureSize::parse(size).map_err(|e| Failure::Input(format!("--size {e}")))
}

/// The options of a report: `bdtm` alone and `bdtm run`.
#[derive(Debug, Args)]
pub(crate) struct OutputArgs {
    /// Output format [default: from the --output file's extension (.json, .csv, .md),
    /// else table].
    #[arg(long, value_enum)]
    pub(crate) format: Option<Format>,
    /// Write the report to FILE (whole or not at all) instead of standard output.
    #[arg(long, value_name = "FILE")]
    pub(crate) output: Option<PathBuf>,
    /// How y_max, the peak of the shear curve, is found: `analytic` (eq. 7, the model) or
    /// `spreadsheet` (the 1999 spreadsheet's 0.1 in grid, which matches its printed digits).
    #[arg(long, value_enum, default_value_t = Peak::Analytic)]
    pub(crate) peak: Peak,
}

/// The charts a `bdtm chart` call draws: one kind, or all of them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Charts {
    /// Every chart.
    All,
    /// One kind.
    One(ChartKind),
}

impl Charts {
    /// Every kind of [`ChartKind::ALL`], then `all`.
    const CHOICES: [Charts; ChartKind::ALL.len() + 1] = {
        let mut choices = [Charts::All; ChartKind::ALL.len() + 1];
        let mut i = 0;
        while i < ChartKind::ALL.len() {
            choices[i] = Charts::One(ChartKind::ALL[i]);
            i += 1;
        }
        choices
    };

    /// The kinds to draw.
    pub(crate) fn kinds(self) -> Vec<ChartKind> {
        match self {
            Charts::All => ChartKind::ALL.to_vec(),
            Charts::One(kind) => vec![kind],
        }
    }
}

impl ValueEnum for Charts {
    fn value_variants<'a>() -> &'a [Self] {
        &Charts::CHOICES
    }

    fn to_possible_value(&self) -> Option<PossibleValue> {
        match self {
            Charts::All => {
                Some(PossibleValue::new("all").help("Every chart, in the paper's order"))
            }
            Charts::One(kind) => Some(PossibleValue::new(kind.name()).help(kind.summary())),
        }
    }
}

/// The measurements `bdtm fit` reads: the library's kinds, named and described by it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Fits(pub(crate) FitKind);

impl Fits {
    /// Every kind of [`FitKind::ALL`].
    const CHOICES: [Fits; FitKind::ALL.len()] = {
        let mut choices = [Fits(FitKind::ALL[0]); FitKind::ALL.len()];
        let mut i = 0;
        while i < FitKind::ALL.len() {
            choices[i] = Fits(FitKind::ALL[i]);
            i += 1;
        }
        choices
    };
}

impl ValueEnum for Fits {
    fn value_variants<'a>() -> &'a [Self] {
        &Fits::CHOICES
    }

    fn to_possible_value(&self) -> Option<PossibleValue> {
        Some(PossibleValue::new(self.0.name()).help(self.0.summary()))
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum Format {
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
pub(crate) enum CatalogueFormat {
    /// The catalogue's table.
    Table,
    /// A JSON list of the entries.
    Json,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum SummaryFormat {
    /// Lines of text.
    Text,
    /// One JSON object.
    Json,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum Units {
    /// in, lb, psi, deg.
    Imperial,
    /// m, N, Pa, deg.
    Si,
}

impl Units {
    /// The library's unit system.
    pub(crate) fn system(self) -> UnitSystem {
        match self {
            Units::Imperial => UnitSystem::Imperial,
            Units::Si => UnitSystem::Si,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum FitFormat {
    /// A table with standard errors, R^2 and RMS.
    Table,
    /// A fragment of the scenario file's soil table.
    #[value(help = "A [soil] fragment to paste into a scenario file")]
    Toml,
    /// JSON keyed by scenario field names.
    Json,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum Peak {
    /// The analytic peak S_m of eq. 7.
    Analytic,
    /// The spreadsheet's grid of S in 0.1 in steps.
    Spreadsheet,
}

/// The output format: the one asked for, else the one the output file's extension names, else
/// `default`; an extension that names another format than the one asked for is refused.
/// `by_extension` maps a lower-case extension to its format.
pub(crate) fn resolve_format<F: ValueEnum + Copy + PartialEq>(
    asked: Option<F>,
    output: Option<&std::path::Path>,
    by_extension: impl Fn(&str) -> Option<F>,
    default: F,
) -> Result<F, Failure> {
    let name = |f: F| {
        f.to_possible_value()
            .map_or_else(String::new, |v| v.get_name().to_owned())
    };
    let extension = output
        .and_then(|p| p.extension())
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let implied = extension.as_deref().and_then(&by_extension);
    match (asked, implied) {
        (Some(asked), Some(implied)) if asked != implied => Err(Failure::Input(format!(
            "--output {} names a {} file, but --format {} was asked: give matching ones, or leave out --format to take it from the extension",
            output.map_or_else(String::new, |p| p.display().to_string()),
            name(implied),
            name(asked)
        ))),
        (Some(asked), _) => Ok(asked),
        (None, Some(implied)) => Ok(implied),
        (None, None) => Ok(default),
    }
}

impl OutputArgs {
    /// The report's format (see [`resolve_format`]).
    pub(crate) fn resolved_format(&self) -> Result<Format, Failure> {
        resolve_format(
            self.format,
            self.output.as_deref(),
            |e| match e {
                "json" => Some(Format::Json),
                "csv" => Some(Format::Csv),
                "md" | "markdown" => Some(Format::Markdown),
                "txt" => Some(Format::Table),
                _ => None,
            },
            Format::Table,
        )
    }
}

impl FitArgs {
    /// The fit's format (see [`resolve_format`]).
    pub(crate) fn resolved_format(&self) -> Result<FitFormat, Failure> {
        resolve_format(
            self.format,
            self.output.as_deref(),
            |e| match e {
                "toml" => Some(FitFormat::Toml),
                "json" => Some(FitFormat::Json),
                "txt" => Some(FitFormat::Table),
                _ => None,
            },
            FitFormat::Table,
        )
    }
}
