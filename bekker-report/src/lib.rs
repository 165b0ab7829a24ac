//! # bekker-report
//!
//! One job: compose the soil, shear, vehicle and WES crates into the output of the Bekker
//! Derived Terramechanics Model (BDTM, Laughery, Gerhart and Goetz, TACOM 1999): every row of
//! the spreadsheet (soil thrust, ground pressure, soil strength, tractive force and effort,
//! sinkage, compaction resistance, the three drawbar pulls and their DP/W, cone index,
//! mobility index and vehicle cone indexes) for any number of vehicles on one soil and
//! operating point, rendered as the spreadsheet's text table, Markdown, CSV or JSON (serde).
//! The library does no IO.
//!
//! Its model ([`Scenario`], [`evaluate`], [`Report`], [`Row`]) holds the only composition of
//! the rows: a staged kernel (geometry, kinematics, load, pulls, and on demand the
//! gradeability, the optimum slip and the rigid wheel) that the report fills once per vehicle
//! and a sweep memoises.
//!
//! ## Features
//! All on by default; with `default-features = false` the crate is the model and its
//! renderings, with none of the dependencies below.
//! - `files`: scenario files in TOML or JSON (`parse_scenario`) and field measurements in
//!   CSV (`fit_measurements`); toml, serde_json.
//! - `charts`: BDTM's charts as SVG (`chart`); plotters.
//! - `sweep`: parallel design-space sweeps (`Sweep`); rayon.
//! - `risk`: Monte Carlo over soil uncertainty (`Risk`); nalgebra, rand (and `sweep`).
//!
//! The `bdtm` command is a crate of its own (`bdtm`), over this one.
//!
//! ## Units
//! Computed in inches, pounds-force, psi and degrees, the paper's system; each [`Row`] states
//! its unit, and a report prints in its scenario's [`UnitSystem`] (imperial or SI).
//!
//! ## Invariants
//! - Every row of a [`Report`] is finite; a row that would not be is a [`ReportError`]
//!   naming the vehicle and the row.
//! - Errors name the vehicle, the field and its allowed range; nothing panics.
//! - [`Scenario::spreadsheet`] is the paper's golden case; its rows reproduce the printed
//!   spreadsheet within 1e-4 relative except the rows the paper marks (*) and the grouser rows
//!   (validation/REPORT.md).
//!
//! ```
//! use bekker_report::{Row, Scenario, evaluate};
//!
//! let report = evaluate(&Scenario::spreadsheet()?)?;
//! let track = &report.vehicles[0];
//! let wheels = &report.vehicles[1];
//! // The track presses the soil less and so sinks less than the wheels.
//! assert!(track.rows.get(Row::Sinkage) < wheels.rows.get(Row::Sinkage));
//! let table = report.render_text();
//! assert!(table.contains("Drawbar-Pull"));
//! let json = serde_json::to_value(&report)?;
//! assert_eq!(json["vehicles"][1]["kind"], "wheeled");
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod model;
mod render;

#[cfg(feature = "charts")]
mod chart;
#[cfg(feature = "files")]
mod file;
#[cfg(any(feature = "files", feature = "sweep"))]
mod inputs;
#[cfg(feature = "files")]
mod measure;
#[cfg(feature = "risk")]
mod risk;
#[cfg(feature = "sweep")]
mod study;
#[cfg(any(feature = "files", feature = "sweep"))]
mod suggest;
#[cfg(feature = "sweep")]
mod sweep;
#[cfg(any(feature = "files", feature = "sweep"))]
mod uncertainty;

pub use model::{
    Compaction, Dimension, Go, ModulusUnit, Operating, OperatingInput, Report, ReportError, Row,
    Rows, SPREADSHEET_PEAK_STEP, Scenario, Section, UnitSystem, VciConvention, VehicleProblem,
    VehicleReport, Verdict, evaluate,
};
pub use render::{Catalogue, SIGNIFICANT_DIGITS, format_significant, render_catalogue};

#[cfg(feature = "charts")]
pub use chart::{
    ChartError, ChartFile, ChartKind, FORCE_SLIPS, LineChart, SHEAR_CHARACTERS, Series,
    SeriesStyle, chart,
};
#[cfg(all(feature = "charts", feature = "risk"))]
pub use chart::{risk_charts, risk_grid_chart};
#[cfg(feature = "files")]
pub use file::{
    CONVERSION_TOLERANCE, FileFormat, ScenarioError, convert_scenario, field_units, parse_scenario,
    parse_scenario_and_uncertainty, scenario_toml, scenario_tree,
};
#[cfg(any(feature = "files", feature = "sweep"))]
pub use inputs::{OperatingField, PathError, SoilField, SweepPath, VehicleField};
#[cfg(feature = "files")]
pub use measure::{FitKind, FitReport, FittedParameter, MeasurementError, fit_measurements};
#[cfg(feature = "risk")]
pub use risk::{
    Grid, GridPoint, Histogram, PointError, Quantiles, Risk, RiskError, RiskOption, RiskOptions,
    RiskReport, SobolIndex, Target, VehicleRisk,
};
#[cfg(feature = "sweep")]
pub use sweep::{Axis, CsvSink, Sweep, SweepError, SweepRun, SweepSummary, VehicleSummary};
#[cfg(any(feature = "files", feature = "sweep"))]
pub use uncertainty::{Correlation, Distribution, Spread, Uncertain, Uncertainty};
