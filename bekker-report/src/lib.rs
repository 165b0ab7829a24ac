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
//! ## Crates over this one
//! This crate is the model and its renderings, with no IO and no front-end dependency. Over it:
//! `bekker-files` reads scenario files and measurement CSVs, `bekker-study` runs sweeps and
//! Monte Carlo on the staged kernel ([`stages`]), `bekker-charts` draws BDTM's charts, and the
//! `bdtm` crate is the command and the browser calculator.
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

pub mod inputs;
mod suggest;
mod uncertainty;

pub use model::stages;
pub use model::{
    Compaction, Dimension, Go, ModulusUnit, Operating, OperatingInput, Report, ReportError, Row,
    Rows, SPREADSHEET_PEAK_STEP, Scenario, Section, UnitSystem, VciConvention, VehicleProblem,
    VehicleReport, Verdict, evaluate,
};
pub use render::{Catalogue, SIGNIFICANT_DIGITS, csv_field, format_significant, render_catalogue};

pub use inputs::{OperatingField, PathError, SoilField, SweepPath, VehicleField};
pub use suggest::suggestion;
pub use uncertainty::{Correlation, Distribution, Spread, Uncertain, Uncertainty};
