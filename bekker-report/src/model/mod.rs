//! The model: a scenario (one soil, one operating point, any number of vehicles), the rows of
//! BDTM with their units, the verdicts, and the staged kernel that composes the rows.
//!
//! This module is the only place where rows are composed: [`stages`] holds the one
//! composition, [`evaluate()`] fills its stages once per vehicle, and every front end (the text
//! and JSON rendering, scenario files, charts, sweeps, the `bdtm` binary) calls it. The module
//! imports no front end; `xtask`'s tidy tests check both.

mod error;
mod evaluate;
mod number;
mod rows;
mod scenario;
pub mod stages;
mod units;
mod verdict;

pub use error::{ReportError, VehicleProblem};
pub use evaluate::{Report, VehicleReport, evaluate};
pub use number::{SIGNIFICANT_DIGITS, format_significant};
pub use rows::{Row, Rows, Section};
pub use scenario::{
    Compaction, Operating, OperatingInput, SPREADSHEET_PEAK_STEP, Scenario, VciConvention,
};
pub use units::{Dimension, ModulusUnit, UnitSystem};
pub use verdict::{Go, Verdict};
